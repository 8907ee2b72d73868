"""Issue 24, items 5 (S1) and 6 (S2): the user-model cache, and user text in generated C.

The model is the README's one-mass oscillator, its names and texts overridden.
A planted library announces that it ran by writing a marker file from its
constructor: the marker must never appear.
"""

from __future__ import annotations

import fcntl
import json
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import runner
from derive import ctext
from derive.freebody import Body, Frame, LinearDamper, LinearSpring, force_on
from derive.parameters import Parameter
from derive.spec import Input, ModelDefinition, Output, acceleration
from runner import registry
from runner._library import MODEL_INFO

ROOT = Path(__file__).resolve().parents[2]


def oscillator(name: str = "my_oscillator",
               description: str = "a mass on a spring on the road, damped to the sky", *,
               state: str = "z", parameter: str = "m", input_name: str = "zr",
               output: str = "acc", input_unit: str = "m",
               unit: str = "m/s^2") -> ModelDefinition:
    """The README's oscillator with its names and texts overridden."""
    m, k, c = (Parameter(parameter, "kg", "mass", 300.0), Parameter("k", "N/m", "stiffness", 2e4),
               Parameter("c", "N s/m", "damping", 1e3, minimum_inclusive=True))
    mass, road_input = Body("mass", m.symbol, state, "v"), Input(input_name, input_unit)
    road, sky = Frame("road", road_input.symbol, None), Frame("sky", 0, 0)
    spring = LinearSpring("spring", k.symbol, mass, road)
    return ModelDefinition(
        name, description, bodies=(mass,), frames=(road, sky),
        elements=(spring, LinearDamper("damper", c.symbol, mass, sky)),
        inputs=(road_input,), parameters=(m, k, c),
        outputs=(Output(output, unit, "acceleration", acceleration(mass), "comfort"),
                 Output("force", "N", "spring force", force_on(spring, mass))))


def _assert_is_the_oscillator(name: str) -> None:
    """The registered model's right-hand side is the oscillator's, written out here."""
    x = np.array([[0.01, -0.2], [0.03, 0.5]])
    u = np.array([[0.02], [-0.01]])
    p = np.array([300.0, 2e4, 1e3])
    xdot = runner.rhs(name)(x, u, p)
    expected = np.column_stack([x[:, 1], (2e4 * (u[:, 0] - x[:, 0]) - 1e3 * x[:, 1]) / 300.0])
    np.testing.assert_allclose(xdot, expected, rtol=1e-14, atol=0)


def _plant(cache: Path, library: Path, definition: ModelDefinition) -> Path:
    """Copy ``library`` to where the cache keeps ``definition``'s; returns its entry folder."""
    folder = cache / "models" / registry.cache_key(definition)[:32]
    folder.mkdir(mode=0o700, exist_ok=True)
    shutil.copy(library, folder / "model.so")
    return folder


@pytest.mark.slow
def test_s1_a_planted_library_is_not_run_and_the_model_is_rebuilt(cache, planted):
    library, marker = planted
    definition = oscillator("my_planted")
    folder = _plant(cache, library, definition)
    key = registry.cache_key(definition)[:32]
    # a killed build's folder, and one whose builder is still at work (it holds the lock)
    stale, busy = cache / "models" / f".{key}.killed1", cache / "models" / f".{key}.inwork"
    for path in (stale, busy):
        path.mkdir(mode=0o700)
        (path / "quartercar.h").write_text("/* half-written */\n")
        os.utime(path, (time.time() - 3600,) * 2)
    builder = os.open(busy, os.O_RDONLY | os.O_DIRECTORY)
    try:
        fcntl.flock(builder, fcntl.LOCK_EX)
        assert runner.register(definition) == "my_planted"
    finally:
        os.close(builder)
    assert not marker.exists()
    _assert_is_the_oscillator("my_planted")
    entry = json.loads((folder / "entry.json").read_text())
    assert entry["key"] == registry.cache_key(definition)
    assert not stale.exists() and (busy / "quartercar.h").exists()


@pytest.mark.parametrize("where", ["root", "models", "entry", "library"])
@pytest.mark.parametrize("how", ["group-writable", "world-writable", "another owner"])
def test_s1_a_cache_folder_others_can_write_is_refused(cache, planted, where, how):
    library, marker = planted
    definition = oscillator("my_unsafe")
    folder = _plant(cache, library, definition)
    if where == "library":  # an entry that names the planted library as its build
        digest = registry.hashlib.sha256((folder / "model.so").read_bytes()).hexdigest()
        (folder / "entry.json").write_text(json.dumps(
            {"key": registry.cache_key(definition), "sha256": digest}))
    target = {"root": cache, "models": cache / "models", "entry": folder,
              "library": folder / "model.so"}[where]
    if how == "another owner":
        if os.geteuid() != 0:
            pytest.skip("only root can give a folder to another user")
        os.chown(target, 65534, 65534)
        message = r"owned by another user \(uid 65534\)"
    else:
        target.chmod(target.stat().st_mode | (0o020 if how == "group-writable" else 0o002))
        message = "writable by others"
    with pytest.raises(RuntimeError, match=f"^register: {re.escape(str(target))} is {message}"
                                           "[^;]*; libraries are loaded only from a cache "
                                           "that no one else can write"):
        runner.register(definition)
    assert not marker.exists()
    assert "my_unsafe" not in MODEL_INFO


@pytest.mark.slow
def test_s1_a_truncated_library_is_rebuilt_in_a_new_process(cache):
    assert runner.register(oscillator("my_truncated")) == "my_truncated"
    (folder,) = (cache / "models").iterdir()
    library = folder / "model.so"
    whole = library.read_bytes()
    cut = folder / "cut.so"  # (a new file: this process maps the old one, which must stay whole)
    cut.write_bytes(whole[:len(whole) // 2])
    os.replace(cut, library)
    script = ("from tests.hostile.test_register import oscillator, _assert_is_the_oscillator; "
              "import runner; runner.register(oscillator('my_truncated')); "
              "_assert_is_the_oscillator('my_truncated')")
    done = subprocess.run([sys.executable, "-c", script], cwd=ROOT, capture_output=True,
                          text=True, env=os.environ | {"QUARTERCAR_CACHE": str(cache)})
    assert done.returncode == 0, done.stderr[-2000:]
    entry = json.loads((folder / "entry.json").read_text())
    assert entry["sha256"] == registry.hashlib.sha256(library.read_bytes()).hexdigest()
    assert library.stat().st_size > len(whole) // 2
    assert [p.name for p in (cache / "models").iterdir()] == [folder.name]


@pytest.mark.parametrize(("overrides", "message"), [
    ({"name": "model_"}, "model name"),
    ({"name": "my__model"}, "model name"),
    ({"name": "int"}, "model name"),
    ({"name": "a b"}, "model name"),
    ({"state": "int"}, "model 'my_oscillator': state name"),
    ({"state": "z__1"}, "model 'my_oscillator': state name"),
    ({"parameter": "double"}, "model 'my_oscillator': parameter name"),
    ({"input_name": "zr_"}, "input name"),
    ({"output": "char"}, "output name"),
])
def test_s2_names_are_c_identifiers_and_casadi_names(overrides, message):
    value = next(iter(overrides.values()))
    with pytest.raises(ValueError, match=f"^{message}: expected a C identifier .* "
                                         f"not a C keyword\\), got '{value}'$"):
        oscillator(**overrides)


INJECTION = ('x */\n#include <stdlib.h>\n__attribute__((constructor)) static void f(void) '
             '{ system("touch PWNED"); } /*')


@pytest.mark.parametrize(("overrides", "message"), [
    ({"description": INJECTION}, "model 'my_oscillator': description"),
    ({"description": "uses a/b */ ratio"}, "model 'my_oscillator': description"),
    ({"input_unit": "m */"}, "input 'zr': unit"),
    ({"unit": "m/s*/s"}, "output 'acc': unit"),
])
def test_s2_text_that_would_end_a_c_comment_is_refused_naming_the_field(overrides, message):
    with pytest.raises(ValueError, match=f"^{message}: expected text without '\\*/'"):
        oscillator(**overrides)
    with pytest.raises(ValueError, match=r"^a field: expected text without"):
        ctext.c_comment("a */ b", "a field")


@pytest.mark.slow
def test_s2_quotes_backslashes_and_newlines_reach_the_c_escaped(cache):
    description = 'line one\nline two, "quoted" \\ and ??/ too'
    unit = 'm "really" \\ ??/'
    name = runner.register(oscillator("my_texts", description, input_unit=unit, unit=unit))
    spec = MODEL_INFO[name]
    assert (spec["description"], spec["inputs"][0]["unit"], spec["outputs"][0]["unit"]) == (
        description, unit, unit)
    (folder,) = (cache / "models").iterdir()
    header = (folder / "quartercar.h").read_text()
    assert '/* Model my_texts: line one line two, "quoted" \\ and ??/ too.\n' in header
    assert "\nline two" not in header
    _assert_is_the_oscillator(name)
