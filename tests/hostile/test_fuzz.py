"""Fuzzing the public surface (hypothesis): every input either works or is refused with a
ValueError; nothing else escapes, and what works is finite.

The example counts are bounded by the hypothesis profile of tests/conftest.py
(``ci``, derandomised, under CI; ``dev`` otherwise; ``HYPOTHESIS_PROFILE=fuzz``
runs many more).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import runner
from derive import ctext
from runner import roads
from runner._library import MODEL_INFO
from runner.cli import main
from tests.hostile.test_register import oscillator

#: tiny roads are valid input, and runs on them rightly warn that atol is loose; extreme
#: parameters are valid input, and a sweep rightly warns of the points they stop early
pytestmark = [pytest.mark.filterwarnings("ignore:atol:RuntimeWarning"),
              pytest.mark.filterwarnings("ignore::runner.simulation.LaneFailureWarning")]

#: numbers, and the values that are not numbers
NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(-1e4, 1e4),
    st.integers(-10**30, 10**30),
    st.text(max_size=6),
    st.booleans(),
    st.none(),
    st.lists(st.floats(-10, 10), max_size=3),
)

#: a road's class and its arguments (built in the test: a refusal is an outcome)
ROADS = st.one_of(
    st.tuples(st.just(roads.Step), st.tuples(NUMBERS, NUMBERS)),
    st.tuples(st.just(roads.Bump), st.tuples(NUMBERS, NUMBERS, NUMBERS)),
    st.tuples(st.just(roads.Pothole), st.tuples(NUMBERS, NUMBERS, NUMBERS)),
    st.tuples(st.just(roads.Sine), st.tuples(NUMBERS, NUMBERS)),
    st.tuples(st.just(roads.Step), st.tuples(st.floats(-0.3, 0.3))),
)


def _refused_or_done(call):
    """``call()``, or None where it raised a ValueError (which must say why)."""
    try:
        return call()
    except ValueError as error:
        assert str(error), "a refusal says why"
        return None


@settings(suppress_health_check=[HealthCheck.too_slow], deadline=None)
@given(model=st.sampled_from((*runner.MODELS, "nope", "")), height=st.floats(-0.3, 0.3),
       t_end=NUMBERS, rtol=NUMBERS, params=st.dictionaries(
           st.sampled_from(["Cs", "Ms", "Csky", "alpha", "road.height", "x", "height"]),
           NUMBERS, max_size=2))
def test_simulate_works_or_refuses(model, height, t_end, rtol, params):
    if isinstance(t_end, (int, float)) and not isinstance(t_end, bool) and t_end > 5:
        t_end = 5.0  # keep runs short: a large t_end is valid and only costs time
    solution = _refused_or_done(lambda: runner.simulate(
        model, roads.Step(height), t_end, params=params, rtol=rtol))
    if solution is not None and solution.status == 0:
        assert np.all(np.isfinite(solution.y))
        assert solution.t[-1] == pytest.approx(float(t_end))
    elif solution is not None:
        assert solution.message


@settings(suppress_health_check=[HealthCheck.too_slow], deadline=None)
@given(road=ROADS, t_end=st.floats(0.01, 2.0))
def test_roads_work_or_refuse(road, t_end):
    kind, args = road
    road = _refused_or_done(lambda: kind(*args))
    if road is None:
        return
    solution = _refused_or_done(lambda: runner.simulate("passive", road, t_end))
    if solution is not None:  # done, or stopped with a reason (too many steps)
        assert np.all(np.isfinite(solution.y)) if solution.status == 0 else solution.message


@settings(suppress_health_check=[HealthCheck.too_slow], deadline=None)
@given(grid=st.dictionaries(
    st.sampled_from(["Csky", "alpha", "Cs", "height", "road.height", "seed", "bogus"]),
    st.one_of(st.lists(NUMBERS, max_size=3), NUMBERS), max_size=2))
def test_sweep_works_or_refuses(grid):
    result = _refused_or_done(lambda: runner.sweep("skyhook", roads.Step(0.1), 0.5, grid))
    if result is not None:  # the points that reached t_end are finite (the others warn)
        done = result["status"] == 0
        assert np.all(np.isfinite(result["peak_xs"][done]))


finite = st.floats(-1e6, 1e6, allow_nan=False)


@settings(suppress_health_check=[HealthCheck.too_slow], deadline=None)
@given(distance=st.lists(st.one_of(finite, st.floats()), min_size=0, max_size=8),
       offset=st.sampled_from([0.0, 1e3, 1e9, 1e15, 1e17, -1e12]),
       speed=NUMBERS)
def test_profile_works_or_refuses(distance, offset, speed):
    d = np.asarray(distance, dtype=float) + offset
    z = np.linspace(0, 0.01, d.size)
    profile = _refused_or_done(lambda: roads.Profile(d, z, speed))
    if profile is None:
        return
    span = (profile.distance[-1] - profile.distance[0]) / profile.speed
    if not 0 < span < 1e3:
        return
    solution = _refused_or_done(lambda: runner.simulate("passive", profile, min(span, 1.0)))
    if solution is not None:
        assert np.all(np.isfinite(solution.y)) if solution.status == 0 else solution.message


@settings(deadline=None)
@given(text=st.text(max_size=40))
def test_c_string_is_a_literal_of_the_same_bytes(text):
    literal = ctext.c_string(text)
    assert literal.startswith('"') and literal.endswith('"')
    body = literal[1:-1]
    assert all(0x20 <= ord(c) < 0x7F for c in body)
    # no unescaped quote, backslash or trigraph lead-in
    assert re.fullmatch(r'(?:[^"\\?]|\\[0-7]{3})*', body)
    decoded = re.sub(r"\\([0-7]{3})", lambda m: chr(int(m.group(1), 8)), body)
    assert decoded.encode("latin-1") == text.encode("utf-8")


@settings(deadline=None)
@given(text=st.text(max_size=40))
def test_c_comment_never_closes(text):
    try:
        inside = ctext.c_comment(text)
    except ValueError:
        assert "*/" in text
        return
    assert "*/" not in inside and "\n" not in inside


@settings(deadline=None)
@given(name=st.one_of(st.text(max_size=12), st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,8}",
                                                          fullmatch=True)))
def test_identifiers_are_c_identifiers(name):
    try:
        ctext.check_identifier("model name", name)
    except ValueError as error:
        assert "model name" in str(error)
        return
    assert re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", name)
    assert "__" not in name and not name.endswith("_") and name not in ctext.C_KEYWORDS


@settings(deadline=None)
@given(text=st.text(max_size=30))
def test_format_literal_holds_no_conversion(text):
    literal = ctext.format_literal(text)
    assert "%" not in literal.replace("%%", "")


#: hostile values, and ordinary ones
CLI_VALUES = st.sampled_from([
    "passive", "skyhook", "half_car", "nope", "step", "iso8608", "profile", "bump", "Z", "C",
    "Cs=1e400", "Cs=x", "alpha=2", "Csky=1500", "Cs=1500", "1e-320", "nan", "inf", "-1", "0",
    "3", "0.5", "0.01", "9" * 300, "/proc/x", "/nonexistent.csv", "Cs=1:2", "Cs=19",
    "Cs=2:1", "peak_xs", "rms_body_acc_wk", "peak_xs=0.01", "out.csv", "-", "",
])
#: a command and the options it takes
CLI_COMMANDS = {
    "simulate": ["--model", "--road", "--height", "--t-end", "--dt", "--set", "-o", "--speed",
                 "--length", "--road-class", "--seed", "--profile", "--max-steps"],
    "optimize": ["--model", "--road", "--height", "--t-end", "--objective", "--bound",
                 "--constraint", "--set", "-o", "--speed", "--length", "--road-class"],
}


@st.composite
def command_lines(draw):
    """A working simulate or optimize command line with some options replaced or added."""
    command = draw(st.sampled_from(sorted(CLI_COMMANDS)))
    argv = {"simulate": ["--model", "passive", "--road", "step", "--height", "0.1",
                         "--t-end", "0.5", "-o", "out.csv"],
            "optimize": ["--model", "passive", "--road", "step", "--height", "0.1",
                         "--t-end", "0.5", "--objective", "peak_xs", "--bound", "Cs=500:3000",
                         "-o", "out.csv"]}[command]
    for _ in range(draw(st.integers(0, 3))):
        option, value = draw(st.sampled_from(CLI_COMMANDS[command])), draw(CLI_VALUES)
        if option in argv and draw(st.booleans()):
            argv[argv.index(option) + 1] = value
        else:
            argv += [option, value]
    return [command, *argv]


@settings(suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
          deadline=None)
@given(argv=command_lines())
def test_cli_exits_cleanly(argv, capsys, monkeypatch):
    with tempfile.TemporaryDirectory() as folder:  # each example's own
        monkeypatch.chdir(folder)
        status = main(argv)
        err = capsys.readouterr().err
        # 0 done, 1 a run that failed (said why), 2 a usage error, 3 infeasible
        assert status in (0, 1, 2, 3), err
        assert "Traceback" not in err, err
        if status in (1, 2):  # one line, nothing written
            assert err.count("\n") == 1, err
            assert not os.path.exists("out.csv")


def test_cli_fuzz_runs_as_a_program():
    """One hostile command line as a user types it: one line on stderr, status 2."""
    run = subprocess.run([sys.executable, "-m", "runner", "simulate", "--model", "passive",
                          "--road", "step", "--height", "0.1", "--t-end", "9" * 300,
                          "--dt", "1e-320", "-o", "-"], capture_output=True, text=True,
                         timeout=120)
    assert run.returncode == 2 and run.stderr.count("\n") == 1, run.stderr
    assert len(run.stderr) < 300 and run.stdout == ""


#: free text as users write units and descriptions, with what C, XML and printf treat
#: specially; register compiles a model per example, so a handful (more under "fuzz")
TEXT = st.text(st.sampled_from('ab %"\'\\?<>&/*\n\t{}#;\u00b2\u03bc'), max_size=12)


@pytest.mark.slow
@settings(settings.default, max_examples=max(5, settings.default.max_examples // 50),
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(description=TEXT, unit=TEXT)
def test_register_takes_free_text_to_the_manifest_unchanged(description, unit, cache):
    """A description and a unit either are refused (text that would end a C comment) or
    reach the compiled model's manifest byte for byte, and the model runs."""
    try:
        definition = oscillator(f"fuzz_{abs(hash((description, unit))) % 10**8}",
                                description, unit=unit, input_unit=unit)
    except ValueError as error:
        assert "*/" in description + unit and "*/" in str(error)
        return
    name = runner.register(definition, progress=False)
    info = MODEL_INFO[name]
    assert info["description"] == description
    assert info["outputs"][0]["unit"] == unit
    assert info["inputs"][0]["unit"] == unit
    assert runner.simulate(name, roads.Step(0.1), 0.5).status == 0
