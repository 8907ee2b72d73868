"""Issue 24, the FMUs: user text in the C wrapper and the XML (C1, X1), results that are
not finite (W3), FMPy's state restore (23) and the command line's output folder (C3)."""

import ctypes
import json
import os
import subprocess
import sys
import zipfile
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pytest

import runner
from runner.fmu import build_fmu

fmpy = pytest.importorskip("fmpy")
from tests.test_fmu_checks import COMPILER, Instance  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
pytestmark = [pytest.mark.slow, pytest.mark.skipif(COMPILER is None, reason="no C compiler")]

#: legitimate free-text units: printf conversions (one writes through a pointer), quotes,
#: XML's markup characters and an attribute of its own
UNITS = {"m": "kg<&'", "k": "%s%s%s%n N/m", "c": 'm/s^2" injected="yes'}
NAME = "hostile_fmu_units"


@pytest.fixture(scope="module")
def hostile(tmp_path_factory):
    """The FMU of README's one-mass oscillator with the units of :data:`UNITS`."""
    from derive.freebody import Body, Frame, LinearDamper, LinearSpring, force_on
    from derive.parameters import Parameter
    from derive.spec import Input, ModelDefinition, Output, acceleration

    m, k, c = (Parameter("m", UNITS["m"], "mass", 300.0),
               Parameter("k", UNITS["k"], "stiffness", 2e4),
               Parameter("c", UNITS["c"], "damping", 1e3, minimum_inclusive=True))
    mass, road_input = Body("mass", m.symbol, "z", "v"), Input("zr")
    road, sky = Frame("road", road_input.symbol, None), Frame("sky", 0, 0)
    spring = LinearSpring("spring", k.symbol, mass, road)
    definition = ModelDefinition(
        NAME, "a mass <on> a spring & \"damped\" to the sky", bodies=(mass,),
        frames=(road, sky), elements=(spring, LinearDamper("damper", c.symbol, mass, sky)),
        inputs=(road_input,), parameters=(m, k, c),
        outputs=(Output("acc", "m/s^2", "acceleration", acceleration(mass), "comfort"),
                 Output("force", "N", "spring force", force_on(spring, mass))))
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("QUARTERCAR_CACHE", str(tmp_path_factory.mktemp("cache")))
        if NAME not in runner.MODELS:
            runner.register(definition)
        return build_fmu(NAME, tmp_path_factory.mktemp("fmu"))


_CHILD = """
import json, sys
import fmpy
messages = []
try:
    fmpy.simulate_fmu(sys.argv[1], stop_time=0.1, start_values={"k": -1.0},
                      logger=lambda env, name, status, category, message:
                      messages.append(message.decode()))
    outcome = "ran"
except Exception as error:
    outcome = type(error).__name__
print(json.dumps({"outcome": outcome, "messages": messages}))
"""


def test_c1_a_percent_in_a_unit_is_text_not_a_printf_format(hostile):
    # a host of its own: before the fix, %n wrote through a stray pointer (rc 139)
    run = subprocess.run([sys.executable, "-c", _CHILD, str(hostile)], capture_output=True,
                         text=True, timeout=120, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    assert run.returncode == 0, (run.returncode, run.stderr[-2000:])
    result = json.loads(run.stdout.splitlines()[-1])
    assert result["outcome"] == "FMICallException"
    assert result["messages"] == ["fmi2ExitInitializationMode: k = -1: expected a finite "
                                  f"value in (0, inf) [{UNITS['k']}]"]


def test_x1_units_and_descriptions_are_escaped_in_the_model_description(hostile):
    with zipfile.ZipFile(hostile) as archive:
        root = ElementTree.fromstring(archive.read("modelDescription.xml"))
    assert root.get("description") == "a mass <on> a spring & \"damped\" to the sky"
    variables = {v.get("name"): v for v in root.iter("ScalarVariable")}
    for name, unit in UNITS.items():
        real = variables[name].find("Real")
        assert real.get("unit") == unit
        assert set(real.attrib) == {"unit", "start"}  # no attribute injected
    assert set(UNITS.values()) <= {u.get("name") for u in root.iter("Unit")}
    md = fmpy.read_model_description(str(hostile))  # FMPy's schema validation
    assert {v.name: v.unit for v in md.modelVariables if v.name in UNITS} == UNITS


@pytest.mark.parametrize(("values", "expected"), [
    ({"lf": 1e300}, "der(omega) = "),
    ({"Mb": 5e-324}, "der(vb) = "),
])
def test_w3_derivatives_that_are_not_finite_are_an_error(tmp_path, values, expected):
    inst = Instance(build_fmu("half_car", tmp_path), tmp_path)
    try:
        inst.set(**values)  # in the ranges: (0, inf)
        inst.to_continuous_time_mode()
        n = inst.md.numberOfContinuousStates
        x = np.full(n, 0.01)
        inst.fmu.setContinuousStates(x.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), n)
        message = inst.refused(inst.fmu.getDerivatives, (ctypes.c_double * n)(), n)
        assert message.startswith(f"fmi2GetDerivatives: {expected}")
        assert "inf: expected a finite value" in message
        assert "beyond the model's arithmetic" in message
        assert "not allowed in the error state" in inst.refused(inst.fmu.setTime, 0.1)
        # the outputs, read alone, are checked as well
        inst.fmu.reset()
        inst.set(**values)
        inst.to_continuous_time_mode()
        inst.fmu.setContinuousStates(x.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), n)
        message = inst.refused(inst.get, "body_acc")
        assert message.startswith("fmi2GetReal: ") and "expected a finite value" in message
    finally:
        inst.close()


def test_w3_in_range_values_still_evaluate(tmp_path):
    inst = Instance(build_fmu("half_car", tmp_path), tmp_path)
    try:
        inst.set(lf=1.2, Mb=600.0)
        inst.to_continuous_time_mode()
        inst.set(xrf=0.01)
        n = inst.md.numberOfContinuousStates
        dx = (ctypes.c_double * n)()
        inst.fmu.getDerivatives(dx, n)
        assert np.all(np.isfinite(dx)) and any(dx)
    finally:
        inst.close()


@pytest.mark.parametrize("model", ["passive", "skyhook_onoff"])
def test_23_fmpy_simulates_from_a_state_saved_after_initialisation(tmp_path, model):
    path = build_fmu(model, tmp_path)
    start = {"xs": 0.02, "vs": 0.3, "vu": -0.1, "Ks": 35000.0}
    inst = Instance(path, tmp_path)
    try:
        inst.fmu.setupExperiment(startTime=0.0)
        inst.set(Ks=start["Ks"])
        inst.fmu.enterInitializationMode()
        inst.set(**{n: start[n] for n in ("xs", "vs", "vu")})
        inst.fmu.exitInitializationMode()
        inst.fmu.newDiscreteStates()
        inst.fmu.enterContinuousTimeMode()
        state = inst.fmu.getFMUState()
        saved = inst.fmu.serializeFMUState(state)
        inst.fmu.freeFMUState(state)
    finally:
        inst.close()
    outputs = ["xs", "xu", "vs", "vu", "body_acc"]
    restored = fmpy.simulate_fmu(str(path), stop_time=1.0, fmu_state=saved, output=outputs)
    fresh = fmpy.simulate_fmu(str(path), stop_time=1.0, start_values=start, output=outputs)
    assert restored["xs"][0] == pytest.approx(0.02)
    for name in outputs:
        np.testing.assert_allclose(restored[name], fresh[name], rtol=1e-9, atol=1e-12)
    assert np.ptp(restored["xs"]) > 0.01  # it moved: a simulation, not the start alone


def test_23_the_state_machine_still_refuses_calls_out_of_order_after_a_restore(tmp_path):
    inst = Instance(build_fmu("passive", tmp_path), tmp_path)
    try:
        inst.to_continuous_time_mode()
        state = inst.fmu.getFMUState()
        inst.fmu.terminate()
        inst.fmu.setFMUState(state)  # an initialized instance: back to continuous-time mode
        assert "not allowed in continuous-time mode" in inst.refused(
            inst.fmu.setupExperiment, startTime=0.0)
        inst.fmu.completedIntegratorStep()
        inst.fmu.reset()
        inst.fmu.setFMUState(state)  # instantiated: the values only, initialized next
        assert "not allowed in the instantiated state" in inst.refused(
            inst.fmu.completedIntegratorStep)
        inst.fmu.freeFMUState(state)
    finally:
        inst.close()


def test_c3_an_output_folder_that_cannot_be_made_is_one_line_before_any_build(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    for folder in ("/proc/x", "/proc", "/dev/null/x"):
        run = subprocess.run([sys.executable, "-m", "runner.fmu", folder], cwd=tmp_path,
                             env=env, capture_output=True, text=True, timeout=600)
        assert run.returncode == 2, run.stderr[-2000:]
        lines = run.stderr.splitlines()
        assert len(lines) == 1 and lines[0].startswith(
            f"python -m runner.fmu: error: {folder}: expected a folder the FMUs can be "
            "written to ("), run.stderr[-2000:]
        assert run.stdout == ""
