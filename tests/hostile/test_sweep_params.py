"""Issue 24, items 9 (W1), 16, 17, 18 (H1), 20 (M1) and U7 (item 22): what a sweep's grid
names, which parameters a model takes, what counts as a number, tolerances and sample
rates that control nothing, Ctrl-C during a sweep's metrics, and a grid too large.
"""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap
import time
import tracemalloc
import warnings

import numpy as np
import pytest

import runner
from derive.freebody import Body, Frame, LinearDamper, LinearSpring
from derive.parameters import Parameter
from derive.spec import Input, ModelDefinition, Output, acceleration
from runner.roads import ISO8608, Profile, Step
from runner.units import label, unit

LINEAR = ISO8608("C", 20.0, 1000.0)


@pytest.fixture(scope="module")
def height_model(tmp_path_factory):
    """The README's oscillator, its damping named ``height`` (a field of ``Step``)."""
    patch = pytest.MonkeyPatch()
    patch.setenv("QUARTERCAR_CACHE", str(tmp_path_factory.mktemp("cache")))
    m, k, c = (Parameter("m", "kg", "mass", 300.0), Parameter("k", "N/m", "stiffness", 2e4),
               Parameter("height", "N s/m", "damping", 1e3, minimum_inclusive=True))
    mass, road_input = Body("mass", m.symbol, "z", "v"), Input("zr")
    road, sky = Frame("road", road_input.symbol, None), Frame("sky", 0, 0)
    try:
        yield runner.register(ModelDefinition(
            "my_height_damped", "a mass on a spring on the road, damped to the sky",
            bodies=(mass,), frames=(road, sky),
            elements=(LinearSpring("spring", k.symbol, mass, road),
                      LinearDamper("damper", c.symbol, mass, sky)),
            inputs=(road_input,), parameters=(m, k, c),
            outputs=(Output("acc", "m/s^2", "acceleration", acceleration(mass), "comfort"),)))
    finally:
        patch.undo()


# ---- W1: a grid name that is both a parameter and a road field ----

def test_w1_a_grid_name_both_a_parameter_and_a_road_field_is_refused(height_model):
    with pytest.raises(ValueError, match=r"grid: 'height' is both a parameter of "
                                         r"'my_height_damped' and a field of the road Step; "
                                         r"expected 'road\.height' .* or 'params\.height'"):
        runner.sweep(height_model, Step(0.1), 2.0, {"height": [10.0, 5000.0]})


def test_w1_road_and_params_prefixes_say_what_a_grid_name_varies(height_model):
    t = np.linspace(0.0, 2.0, 20001)
    damped = runner.sweep(height_model, Step(0.1), 2.0, {"params.height": [10.0, 5000.0]})
    for damping, peak in zip([10.0, 5000.0], damped["peak_z"], strict=True):
        alone = runner.simulate(height_model, Step(0.1), 2.0, params={"height": damping})
        np.testing.assert_allclose(peak, np.max(np.abs(alone.sol(t)[0])), rtol=1e-4)
    assert np.all(damped["peak_z"] < 0.25)  # (the step height, swept, gave 15 m and 7597 m)
    raised = runner.sweep(height_model, Step(0.1), 2.0, {"road.height": [0.1, 0.2]})
    np.testing.assert_allclose(raised["peak_z"][1], 2 * raised["peak_z"][0], rtol=1e-6)
    at_default = runner.simulate(height_model, Step(0.1), 2.0).sol(t)[0]
    np.testing.assert_allclose(raised["peak_z"][0], np.max(np.abs(at_default)), rtol=1e-4)
    # a prefix on a model without the clash: the same as the bare name
    bare = runner.sweep("passive", Step(0.1), 1.0, {"height": [0.1, 0.2], "Cs": [900.0]})
    named = runner.sweep("passive", Step(0.1), 1.0,
                         {"road.height": [0.1, 0.2], "params.Cs": [900.0]})
    np.testing.assert_array_equal(bare["peak_xs"], named["peak_xs"])


@pytest.mark.parametrize("grid, message", [
    ({"road.Cs": [1.0]}, r"grid: 'road\.Cs': expected a field of the road after 'road\.' "
                         r"\(height, t0\)"),
    ({"params.t0": [1.0]}, r"grid: 'params\.t0': expected a parameter of 'passive' after"),
    ({"height": [0.1], "road.height": [0.2]}, r"grid: 'height' and 'road\.height' name the "
                                              r"same field of the road"),
    ({"Csky": [1.0]}, r"grid: 'Csky': expected a parameter of 'passive' \(Ms, Mu, Ks, Cs, "
                      r"Kt, x_def_max\) or a field of the road \(height, t0\)"),
])
def test_w1_grid_names_that_name_nothing_or_one_thing_twice_are_refused(grid, message):
    with pytest.raises(ValueError, match=message):
        runner.sweep("passive", Step(0.1), 1.0, grid)


# ---- item 16: parameters a model does not use ----

CALLS = {
    "simulate": lambda **kw: runner.simulate("skyhook", Step(0.1), 1.0, **kw),
    "sweep": lambda **kw: runner.sweep("skyhook", Step(0.1), 1.0, {"alpha": [0.5]}, **kw),
    "sweep_points": lambda **kw: runner.simulation.sweep_points(
        "skyhook", Step(0.1), 1.0, {"alpha": np.array([0.5])}, **kw),
    "stationary_metrics": lambda **kw: runner.stationary_metrics("skyhook", LINEAR, **kw),
    "frequency_response": lambda **kw: runner.frequency_response("skyhook", [1.0, 2.0], **kw),
}


def _value(result: object) -> object:
    if isinstance(result, runner.Solution):
        return result.y
    if isinstance(result, runner.SweepResult):
        return result["peak_xs"]
    return result


@pytest.mark.parametrize("call", CALLS)
def test_item16_a_parameter_the_model_does_not_use_is_refused_unless_not_strict(call):
    with pytest.raises(ValueError, match=r"params: 'skyhook' does not use 'Cs'; expected "
                                         r"names among Ms, Mu, Ks, Kt, Csky, alpha, x_def_max "
                                         r"\(strict=False ignores"):
        CALLS[call](params={"Cs": 3000.0})
    ignored = _value(CALLS[call](params={"Cs": 3000.0, "Csky": 2000.0}, strict=False))
    alone = _value(CALLS[call](params={"Csky": 2000.0}))
    if isinstance(ignored, dict):
        assert ignored == alone
    else:
        np.testing.assert_array_equal(ignored, alone)


# ---- item 17: text and booleans are not numbers; controls that control nothing ----

@pytest.mark.parametrize("call, message", [
    (lambda: runner.simulate("passive", Step(0.1), "3"), r"t_end: expected a number \[s\], "
                                                         r"got '3'"),
    (lambda: runner.simulate("passive", Step(0.1), True), r"t_end: expected a number \[s\], "
                                                          r"got True"),
    (lambda: runner.simulate("passive", Step(0.1), 1.0, rtol="1e-6"), "rtol: expected a number"),
    (lambda: runner.simulate("passive", Step(0.1), 1.0, params={"Cs": "1500"}),
     "Cs: expected a number, got '1500'"),
    (lambda: runner.sweep("passive", Step(0.1), 1.0, {"Cs": [True, False]}),
     r"grid\['Cs'\]: expected a non-empty 1-D sequence of numbers"),
    (lambda: runner.sweep("passive", Step(0.1), 1.0, {"Cs": [1500.0]}, threads=True),
     "threads: expected an integer"),
    (lambda: runner.metrics(runner.simulate("passive", Step(0.1), 3.0), t_start="1"),
     r"t_start: expected a time \[s\], got '1'"),
    (lambda: Profile(np.arange(5.0), np.zeros(5), speed="10"),
     "speed: expected a number or a 1-D array of numbers, got '10'"),
])
def test_item17_text_and_booleans_are_not_numbers(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_item17_metrics_from_too_few_samples_are_refused():
    sol = runner.simulate("passive", Step(0.1), 3.0)
    with pytest.raises(ValueError, match=r"sample_rate: 0\.001 Hz gives 1 sample\(s\) of the "
                                         r"window \[0, 3\] s; expected at least 10"):
        runner.metrics(sol, sample_rate=0.001)
    with pytest.raises(ValueError, match="sample_rate: 1 Hz gives 4 sample"):
        runner.sweep("passive", Step(0.1), 3.0, {"Cs": [1500.0]}, metrics=True, sample_rate=1)
    assert runner.metrics(sol, sample_rate=3.0)["rms_body_acc"] > 0  # 10 samples: enough


def test_item17_an_atol_not_below_the_states_size_warns():
    with pytest.warns(RuntimeWarning, match=r"atol: 1e\+300 is not below the size the states "
                                            r"reach .*, so it controls no error"):
        runner.simulate("passive", Step(0.1), 3.0, atol=1e300)
    with pytest.warns(RuntimeWarning, match=r"atol: 1 is not below the size"):
        runner.sweep("passive", Step(0.1), 3.0, {"Cs": [1500.0, 3000.0]}, atol=1.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        runner.simulate("passive", Step(0.1), 3.0, atol=1e-6)
        runner.simulate("passive", Step(0.0), 3.0)  # (nothing moves: nothing to control)


def test_item17_a_frequency_response_that_overflows_is_refused():
    with pytest.raises(ValueError, match=r"freqs_hz: the response is not finite at 1e\+300 Hz"):
        runner.frequency_response("passive", [1.0, 1e300])
    assert np.all(np.isfinite(runner.frequency_response("passive", [0.0, 1.0, 1e70])))


# ---- H1: Ctrl-C during the metrics of a threaded sweep ----

SIGINT_SCRIPT = textwrap.dedent("""
    import faulthandler, signal, sys, numpy as np, runner
    faulthandler.register(signal.SIGUSR1)
    from runner.roads import Bump
    grid = {"Csf": np.linspace(500, 5000, 256)}
    print("started", flush=True)
    try:  # (one bump: the integration is short, the metrics of 60001 samples long)
        runner.sweep("half_car", Bump(0.05, 1.0, 10.0), 60.0, grid, threads=2, metrics=True,
                     progress=False)
    except KeyboardInterrupt:
        print("interrupted", flush=True)
        sys.exit(130)
    print("finished", flush=True)
""")


def test_h1_ctrl_c_during_a_sweeps_metrics_stops_within_a_second():
    run = subprocess.Popen([sys.executable, "-c", SIGINT_SCRIPT], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True,
                           preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        assert run.stdout.readline().strip() == "started"
        time.sleep(4.0)  # the batches' integration is over: their metrics are running
        sent = time.perf_counter()
        run.send_signal(signal.SIGINT)
        try:
            out, err = run.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            run.send_signal(signal.SIGUSR1)
            time.sleep(1.0)
            run.kill()
            raise AssertionError(f"the run did not stop; its threads:\n{run.communicate()[1]}") \
                from None
        took = time.perf_counter() - sent
    finally:
        run.kill()
    assert run.returncode == 130 and "interrupted" in out, err
    assert took < 1.0, f"took {took:.2f} s to stop"


# ---- M1: a grid too large, refused by arithmetic; U7: a grid value that is no number ----

@pytest.mark.parametrize("sizes", [(6000, 6000), (1000, 1000, 1000)])
def test_m1_a_grid_too_large_is_refused_before_it_is_built(sizes):
    grid = dict(zip(("Cs", "Ms", "Ks"), (np.linspace(1000.0, 2000.0, n) for n in sizes)))
    tracemalloc.start()
    try:
        with pytest.raises(ValueError, match=r"^grid: " + " x ".join(map(str, sizes))
                           + r" = \d+ points need about .* GiB .*expected at most 2 GiB "
                             r"\(max_memory\)"):
            runner.sweep("passive", Step(0.1), 1.0, grid)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 20 * 2**20, f"{peak / 2**20:.0f} MiB used before the refusal"


def test_u7_a_grid_value_that_is_no_number_names_the_grid():
    with pytest.raises(ValueError, match=r"grid\['seed'\]: expected a non-empty 1-D sequence "
                                         r"of numbers, got \['a'\]"):
        runner.sweep("passive", ISO8608("C", 20.0, 100.0), 1.0, {"seed": ["a"]})


def test_w1_prefixed_grid_names_keep_their_units():
    """Axis labels and xarray attributes of ``road.height`` and ``params.Cs``."""
    assert unit("road.height", Step(0.1)) == "m" and unit("params.Cs", Step(0.1)) == "N s/m"
    assert label("road.height", Step(0.1)) == "road.height [m]"
    assert unit("road.Cs", Step(0.1)) == ""  # no such field of the road
