"""Bad input and failures: a ValueError naming the argument, never a silent wrong answer,
one bad lane never loses the others, bounded memory, and Ctrl-C stops a sweep."""

import signal
import subprocess
import sys
import textwrap
import time
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import runner
from runner.roads import ISO8608, Step
from runner.simulation import LaneFailureWarning


def test_per_lane_road_fields_must_match_the_grid():
    with pytest.raises(ValueError, match=r"road: per-lane fields must have one value per grid "
                                         r"point \(2\), got 3; make them grid names"):
        runner.sweep("skyhook", Step(np.array([0.1, 0.2, 0.3])), 1.0, {"Csky": [1000, 2000]})


def test_metrics_of_a_run_that_did_not_finish_need_partial():
    sol = runner.simulate("passive", Step(0.1), 3.0, max_steps=50)
    assert sol.status == -2
    with pytest.raises(ValueError, match=r"solution: the run did not reach its end \(status -2"):
        runner.metrics(sol)
    assert runner.metrics(sol, partial=True)["peak_xs"] < 0.159  # of what it covered


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"rtol": 1e10}, r"rtol: expected a finite value in \(0, 1\)"),
    ({"rtol": None}, "rtol: expected a number"),
    ({"max_steps": 2**64 + 5}, r"max_steps: expected an integer <= 2\^63 - 1"),
    ({"max_steps": float("nan")}, "max_steps: expected an integer >= 1"),
    ({"params": {1: 2, "a": 3}}, r"params: expected parameter names \(str\), got 1"),
    ({"params": {"Ms": [300, 400]}}, "Ms: expected a number, got 2 values"),
    ({"t_eval": np.linspace(0, 1, 10**8)}, r"max_steps, t_eval: the solution could need"),
    ({"max_steps": 10**8}, "the solution could need 22.4 GiB"),
])
def test_simulate_refuses_with_the_argument_named(kwargs, message):
    with pytest.raises(ValueError, match=message):
        runner.simulate("passive", Step(0.1), 1.0, **kwargs)


@pytest.mark.parametrize("band", [-1.0, float("nan"), 0.0, "x"])
def test_settle_band_must_be_a_positive_fraction(band):
    sol = runner.simulate("passive", Step(0.1), 1.0)
    with pytest.raises(ValueError, match="settle_band: expected"):
        runner.metrics(sol, settle_band=band)


def test_the_compiled_rhs_refuses_a_zero_mass():
    f = runner.rhs("passive")
    p = [0.0, 37.5, 29500.0, 1500.0, 210000.0]
    with pytest.raises(ValueError, match=r"Ms: expected a finite value in \(0, inf\) \[kg\]"):
        f(np.zeros(4), [0.1], p)
    with pytest.raises(ValueError, match="x, u: the rhs of passive is not finite"):
        f(np.zeros(4), [1e308], [315.0, *p[1:]])  # Kt xr overflows


def test_an_overflowing_lane_fails_alone():
    with pytest.warns(LaneFailureWarning, match="1 of 2 points"):
        res = runner.sweep("skyhook", Step(0.1), 1.0, {"height": [0.1, 1e307]})
    assert res["status"].tolist() == [0, -3]
    assert res["peak_xs"][0] == pytest.approx(
        np.max(np.abs(runner.simulate("skyhook", Step(0.1), 1.0).y[0])), rel=1e-3)


def test_sweep_refuses_results_that_would_not_fit():
    grid = {"Csky": np.linspace(500, 10000, 100), "alpha": np.linspace(0, 1, 100)}
    start = time.perf_counter()
    with pytest.raises(ValueError, match=r"t_eval: the states of 10000 points at 10000 output "
                                         r"times need about 3.35 GiB; expected at most 2 GiB"):
        runner.sweep("skyhook", Step(0.1), 1.0, grid, t_eval=np.linspace(0, 1, 10**4))
    assert time.perf_counter() - start < 1.0  # before any work
    with pytest.raises(ValueError, match=r"the metrics' 1000000001 samples of each lane"):
        runner.sweep("passive", Step(0.1), 1e6, {"Cs": [1000.0]}, metrics=True)
    with pytest.raises(ValueError, match="max_memory"):
        runner.sweep("passive", Step(0.1), 1.0, {"Cs": [1000.0]}, t_eval=[0.5], max_memory=10)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"executor": "x"}, r"executor: expected a concurrent.futures.Executor \(an object with "
                        r"submit\), got 'x'"),
    ({"threads": 0}, "threads: expected an integer >= 1"),
    ({"threads": 1.5}, "threads: expected an integer"),
])
def test_sweep_arguments_are_checked(kwargs, message):
    with pytest.raises(ValueError, match=message):
        runner.sweep("passive", Step(0.1), 1.0, {"Cs": [1000.0]}, **kwargs)


SIGINT_SCRIPT = textwrap.dedent("""
    import faulthandler, signal, sys, numpy as np, runner
    faulthandler.register(signal.SIGUSR1)  # (the test asks for the stacks of a run that hangs)
    from runner.roads import ISO8608
    grid = {"Csky": np.linspace(500, 10000, 64), "alpha": np.linspace(0, 1, 64)}
    print("started", flush=True)
    try:
        runner.sweep("hybrid", ISO8608("C", 20.0, 6000.0), 300.0, grid, threads=2,
                     progress=False)
    except KeyboardInterrupt:
        print("interrupted", flush=True)
        sys.exit(130)
    print("finished", flush=True)
""")


def _sigint_as_in_a_terminal() -> None:
    """The child's SIGINT as a program started from a terminal has it (a suite run in the
    background inherits it ignored, and Python then installs no KeyboardInterrupt)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_ctrl_c_stops_a_threaded_sweep_within_a_second():
    run = subprocess.Popen([sys.executable, "-c", SIGINT_SCRIPT], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True,
                           preexec_fn=_sigint_as_in_a_terminal)
    assert run.stdout.readline().strip() == "started"
    time.sleep(1.5)  # well inside the sweep (it takes minutes)
    sent = time.perf_counter()
    run.send_signal(signal.SIGINT)
    try:
        out, err = run.communicate(timeout=10)
    except subprocess.TimeoutExpired:
        run.send_signal(signal.SIGUSR1)  # every thread's stack on stderr, then the failure
        time.sleep(1.0)
        run.kill()
        out, err = run.communicate()
        raise AssertionError(f"the run did not stop; its threads:\n{err}") from None
    finally:
        run.kill()
    assert time.perf_counter() - sent < 3.0, "took too long to stop"
    assert run.returncode == 130 and "interrupted" in out, err


# ---- property: every outcome is a result or a ValueError naming an argument ----

NAMES = ("model", "road", "t_end", "rtol", "atol", "params", "max_steps", "max_step",
         "t_eval", "grid", "first_step", "height", "t0", "speed", "length", "seed", "threads",
         *runner.PAPER_PARAMS, "cmin, cmax", "max_memory", "batch_size")
junk = st.one_of(st.none(), st.text(max_size=3), st.just([1, 2]), st.just({"a": 1}))
numbers = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-5, 5), junk)


@st.composite
def arguments(draw):
    kwargs = {"max_steps": draw(st.one_of(st.integers(1, 3000), numbers))}  # (bounded runs)
    if draw(st.booleans()):
        kwargs["rtol"] = draw(st.one_of(st.floats(1e-10, 1e-3), numbers))
    if draw(st.booleans()):
        kwargs["atol"] = draw(st.one_of(st.floats(1e-12, 1e-6), numbers))
    if draw(st.booleans()):
        kwargs["max_step"] = draw(st.one_of(st.floats(1e-3, 1.0), numbers))
    if draw(st.booleans()):
        names = st.one_of(st.sampled_from(sorted(runner.PAPER_PARAMS)), st.text(max_size=3),
                          st.integers(0, 3))
        kwargs["params"] = draw(st.one_of(
            st.dictionaries(names, st.one_of(st.floats(-1e3, 1e5), numbers), max_size=3), junk))
    return kwargs


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(model=st.one_of(st.sampled_from(runner.MODELS), junk),
       height=st.one_of(st.floats(-1.0, 1.0), numbers),
       t_end=st.one_of(st.floats(0.01, 2.0), numbers),
       kwargs=arguments(), many=st.booleans())
def test_fuzz_every_outcome_is_a_result_or_a_value_error_naming_an_argument(model, height,
                                                                         t_end, kwargs, many):
    try:
        road = Step(height)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", LaneFailureWarning)  # failed lanes: a result
            if many:
                res = runner.sweep(model, road, t_end, {"t0": [0.0, 0.1]}, threads=1,
                                   progress=False, **kwargs)
                assert len(res) == 2 and set(res["status"]) <= {0, -1, -2, -3}
            else:
                sol = runner.simulate(model, road, t_end, **kwargs)
                assert sol.status in (0, -1, -2, -3)
    except ValueError as error:
        assert str(error).startswith(NAMES), error


def test_an_iso_road_of_absurd_length_is_refused_at_once():
    start = time.perf_counter()
    with pytest.raises(ValueError, match=r"length: a profile of 1e\+300 m"):
        ISO8608("C", 20.0, 1e300)
    assert time.perf_counter() - start < 0.5
