"""The FMUs' checks: copied instance data (ASan host), value ranges, the FMI 2.0 state
machine, deserialized states, and the ``python -m runner.fmu`` command line."""

import ctypes
import math
import os
import shutil
import struct
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

import runner
from runner.fmu import build_fmu

fmpy = pytest.importorskip("fmpy")
from fmpy import calloc, free  # noqa: E402
from fmpy.fmi1 import FMICallException  # noqa: E402
from fmpy.fmi2 import (  # noqa: E402
    FMU2Model,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy  # noqa: E402

#: the on-off law's modes (derive.switches): its switch s = vs (vs - vu) clear
#: (cmin), set (cmax)
BELOW, ABOVE = 0, 1

ROOT = Path(__file__).resolve().parents[1]
COMPILER = shutil.which("cc") or shutil.which("gcc")
pytestmark = [pytest.mark.slow, pytest.mark.skipif(COMPILER is None, reason="no C compiler")]
STATES = ("xs", "xu", "vs", "vu")


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """Builds a model's FMU (once per module) and returns its archive."""
    folder = tmp_path_factory.mktemp("fmu")
    cache: dict[str, Path] = {}

    def get(model: str) -> Path:
        if model not in cache:
            cache[model] = build_fmu(model, folder)
        return cache[model]

    return get


class Instance:
    """An FMU instantiated with FMPy's low-level API and a logger that keeps the messages."""

    def __init__(self, path: Path, folder: Path, name: str = "checked"):
        self.md = fmpy.read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.messages: list[tuple[str, int, str]] = []

        def logger(env, instance, status, category, message):
            self.messages.append((instance.decode(), status, message.decode()))

        callbacks = fmi2CallbackFunctions()
        callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(ctypes.byref(callbacks))
        unzipped = folder / path.stem
        if not unzipped.exists():
            fmpy.extract(str(path), str(unzipped))
        self.fmu = FMU2Model(guid=self.md.guid, unzipDirectory=str(unzipped),
                             modelIdentifier=self.md.modelExchange.modelIdentifier,
                             instanceName=name)
        self.fmu.instantiate(callbacks=callbacks)

    def set(self, **values: float) -> None:
        self.fmu.setReal([self.vr[n] for n in values], list(values.values()))

    def get(self, *names: str) -> list[float]:
        return self.fmu.getReal([self.vr[n] for n in names])

    def derivatives(self) -> np.ndarray:
        dx = np.empty(4)
        self.fmu.getDerivatives(dx.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), 4)
        return dx

    def to_continuous_time_mode(self) -> None:
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.fmu.newDiscreteStates()
        self.fmu.enterContinuousTimeMode()

    def refused(self, call, *args, **kwargs) -> str:
        """``call(*args, **kwargs)`` returns fmi2Error: the one message it logged."""
        before = len(self.messages)
        with pytest.raises(FMICallException) as info:
            call(*args, **kwargs)
        assert info.value.status == 3  # fmi2Error
        logged = self.messages[before:]
        assert len(logged) == 1 and logged[0][1] == 3, logged
        return logged[0][2]

    def close(self) -> None:
        self.fmu.freeInstance()


@pytest.fixture
def instance(built, tmp_path):
    """``instance(model)``: an :class:`Instance` of ``model``, freed after the test."""
    made: list[Instance] = []

    def make(model: str, name: str = "checked") -> Instance:
        made.append(Instance(built(model), tmp_path, name))
        return made[-1]

    yield make
    for inst in made:
        inst.close()


# ---- parameters ----

def test_zero_sprung_mass_is_refused_when_initialization_ends(instance):
    inst = instance("passive")
    inst.set(Ms=0.0)  # before initialization: checked when it ends
    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    message = inst.refused(inst.fmu.exitInitializationMode)
    assert message.startswith("fmi2ExitInitializationMode: Ms = 0")
    assert "(0, inf) [kg]" in message
    # now in the error state: the values can be read, the simulation cannot go on
    assert inst.get("Ms") == [0.0]
    assert "not allowed in the error state" in inst.refused(inst.fmu.enterContinuousTimeMode)
    inst.fmu.reset()  # back to the instantiated state and the start values
    inst.to_continuous_time_mode()
    assert inst.get("Ms") == [runner.PAPER_PARAMS["Ms"]]


def test_fmpy_simulation_with_a_negative_mass_raises(built, tmp_path):
    folder = tmp_path / "passive"
    fmpy.extract(str(built("passive")), str(folder))
    messages = []
    with pytest.raises(FMICallException) as info:
        fmpy.simulate_fmu(str(folder), stop_time=1.0, start_values={"Ms": -315.0, "xr": 0.1},
                          logger=lambda env, name, status, category, message:
                          messages.append(message.decode()))
    assert info.value.function == "fmi2ExitInitializationMode"
    assert messages == ["fmi2ExitInitializationMode: Ms = -315: expected a finite value "
                        "in (0, inf) [kg]"]


@pytest.mark.parametrize(("model", "values", "expected"), [
    ("skyhook", {"alpha": 7.0}, "alpha = 7: expected a finite value in [0, 1] [-]"),
    ("skyhook", {"Csky": math.nan}, "Csky = nan: expected a finite value in [0, inf)"),
    ("hybrid", {"Mu": -1.0}, "Mu = -1: expected a finite value in (0, inf) [kg]"),
    ("groundhook", {"Cgnd": -1e-9}, "Cgnd = -1e-09: expected a finite value in [0, inf)"),
    ("skyhook_clipped", {"cmin": 20000.0},
     "cmin = 20000, cmax = 10000: expected cmin <= cmax [N s/m]"),
    ("skyhook_onoff", {"cmin": 5000.0, "cmax": 4000.0},
     "cmin = 5000, cmax = 4000: expected cmin <= cmax"),
])
def test_values_out_of_the_manifest_ranges_are_refused(instance, model, values, expected):
    inst = instance(model)
    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    inst.set(**values)  # in initialization mode, the same
    assert expected in inst.refused(inst.fmu.exitInitializationMode)


def test_evaluations_in_initialization_mode_check_the_parameters(instance):
    inst = instance("skyhook")
    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    inst.set(alpha=7.0)
    assert inst.get("alpha", "xs") == [7.0, 0.0]  # no evaluation: no check yet
    message = inst.refused(inst.get, "body_acc")
    assert message == "fmi2GetReal: alpha = 7: expected a finite value in [0, 1] [-]"
    assert "not allowed in the error state" in inst.refused(inst.set, alpha=0.5)


def test_boundary_values_of_the_ranges_are_accepted(instance):
    inst = instance("hybrid")
    inst.set(alpha=1.0, Csky=0.0, Cgnd=0.0, cmin=2000.0, cmax=2000.0)
    inst.to_continuous_time_mode()
    assert np.all(np.isfinite(inst.derivatives()))
    inst.set(xr=0.1)
    assert inst.derivatives()[3] > 0


@pytest.mark.parametrize("model", ["passive", "skyhook_onoff"])
def test_every_evaluation_checks_the_states_and_input(instance, model):
    names = ["body_acc", "der(vs)"]
    calls = {
        "fmi2GetDerivatives": lambda inst: inst.derivatives(),
        "fmi2GetReal": lambda inst: inst.get(*names),
        "fmi2GetEventIndicators": lambda inst: inst.fmu.getEventIndicators(
            (ctypes.c_double * 3)(), inst.md.numberOfEventIndicators),
    }
    for function, call in calls.items():
        inst = instance(model)
        inst.to_continuous_time_mode()
        x = np.array([0.0, 0.0, math.inf, 0.0])
        inst.fmu.setContinuousStates(x.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), 4)
        message = inst.refused(call, inst)
        assert message == f"{function}: state vs = inf: expected a finite value"
    inst = instance(model)
    inst.to_continuous_time_mode()
    inst.set(xr=math.nan)
    inst.fmu.enterEventMode()
    message = inst.refused(inst.fmu.newDiscreteStates)
    assert message == "fmi2NewDiscreteStates: input xr = nan: expected a finite value"


# ---- the state machine ----

def test_derivatives_before_initialization_are_refused(instance):
    inst = instance("skyhook")
    dx = (ctypes.c_double * 4)()
    message = inst.refused(inst.fmu.getDerivatives, dx, 4)
    assert message.startswith("fmi2GetDerivatives: not allowed in the instantiated state")
    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    message = inst.refused(inst.fmu.getDerivatives, dx, 4)
    assert message == ("fmi2GetDerivatives: not allowed in initialization mode (only in event "
                       "mode, continuous-time mode, the terminated state, the error state)")
    inst.fmu.exitInitializationMode()
    inst.fmu.getDerivatives(dx, 4)  # event mode


def test_fixed_parameters_and_states_are_set_before_initialization_ends(instance):
    inst = instance("skyhook_onoff")
    inst.to_continuous_time_mode()
    message = inst.refused(inst.set, Ms=400.0)
    assert message == ("fmi2SetReal of the fixed parameter Ms: not allowed in continuous-time "
                       "mode (only in the instantiated state, initialization mode)")
    assert "fmi2SetReal of the state xs: not allowed" in inst.refused(inst.set, xs=0.1)
    # a refused call changes nothing: not even the valid references before the refused one
    assert "fixed parameter cmax" in inst.refused(inst.set, xr=0.2, cmax=1.0)
    assert inst.get("Ms", "cmax", "xr") == [315.0, 10000.0, 0.0]
    inst.set(xr=0.1)  # the input: in any mode before the end
    assert inst.get("xr") == [0.1]
    assert "cannot be set" in inst.refused(inst.set, body_acc=1.0)
    inst.fmu.enterEventMode()
    inst.set(xr=0.05)
    inst.fmu.terminate()
    assert "not allowed in the terminated state" in inst.refused(inst.set, xr=0.0)
    assert inst.get("xr") == [0.05]


@pytest.mark.parametrize(("call", "args", "state"), [
    ("setupExperiment", (), "initialization mode"),
    ("enterInitializationMode", (), "initialization mode"),
    ("enterEventMode", (), "initialization mode"),
    ("newDiscreteStates", (), "initialization mode"),
    ("enterContinuousTimeMode", (), "initialization mode"),
    ("completedIntegratorStep", (), "initialization mode"),
    ("setTime", (0.5,), "initialization mode"),
    ("terminate", (), "initialization mode"),
])
def test_calls_out_of_order_are_refused(instance, call, args, state):
    inst = instance("passive")
    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    message = inst.refused(getattr(inst.fmu, call), *args)
    assert f": not allowed in {state} (only in " in message
    inst.fmu.exitInitializationMode()  # the refused call changed nothing


def test_getters_run_in_initialization_mode_and_after_termination(instance):
    inst = instance("skyhook_onoff")
    z = (ctypes.c_double * 3)()
    inst.fmu.setupExperiment(startTime=0.0)
    assert "fmi2GetReal: not allowed in the instantiated state" in inst.refused(inst.get, "xs")
    inst.fmu.enterInitializationMode()
    inst.set(vs=0.5, vu=0.2)
    assert inst.get("vs") == [0.5]
    inst.fmu.getEventIndicators(z, 3)
    assert z[0] == pytest.approx(0.5 * 0.3)
    nominals = (ctypes.c_double * 4)()
    assert "GetNominals" in inst.refused(inst.fmu.getNominalsOfContinuousStates, nominals, 4)
    inst.fmu.exitInitializationMode()
    inst.fmu.getNominalsOfContinuousStates(nominals, 4)
    inst.fmu.newDiscreteStates()
    inst.fmu.enterContinuousTimeMode()
    inst.fmu.terminate()
    assert inst.fmu.getInteger([inst.vr["mode"]]) == [ABOVE]
    assert len(inst.derivatives()) == 4
    assert "fmi2Terminate: not allowed" in inst.refused(inst.fmu.terminate)


def test_null_arrays_and_wrong_sizes_are_refused(instance):
    inst = instance("skyhook_onoff")
    inst.to_continuous_time_mode()
    null = ctypes.POINTER(ctypes.c_double)()
    assert inst.refused(inst.fmu.getDerivatives, null, 4) == "fmi2GetDerivatives: NULL array"
    assert "NULL array" in inst.refused(inst.fmu.getEventIndicators, null, 3)
    assert "NULL array" in inst.refused(inst.fmu.setContinuousStates, null, 4)
    assert "NULL array" in inst.refused(inst.fmu.getContinuousStates, null, 4)
    assert "NULL array" in inst.refused(inst.fmu.fmi2GetReal, inst.fmu.component, None, 2, None)
    assert "NULL argument" in inst.refused(inst.fmu.fmi2SerializedFMUstateSize,
                                           inst.fmu.component, None, None)
    message = inst.refused(inst.fmu.getDerivatives, (ctypes.c_double * 4)(), 3)
    assert message == "fmi2GetDerivatives: 3 derivatives: expected 4"
    inst.fmu.fmi2GetReal(inst.fmu.component, None, 0, None)  # nothing asked: no array needed
    assert len(inst.derivatives()) == 4  # still in continuous-time mode


# ---- FMU states ----

def _serialized_index(inst: Instance, entry: str) -> int:
    """Index of ``entry`` among the doubles of a serialized state (time x xr p mode state)."""
    n_params = sum(v.causality == "parameter" for v in inst.md.modelVariables)
    return {"time": 0, "mode": 2 + 4 + n_params, "state": 3 + 4 + n_params}[entry]


@pytest.mark.parametrize(("entry", "value", "expected"), [
    ("mode", math.nan, "mode nan: expected -1 (not decided) or a mode of the model"),
    ("mode", 17.0, "mode 17: expected -1"),
    ("mode", 1.5, "mode 1.5: expected -1"),
    ("mode", 1e300, "mode 1e+300: expected -1"),
    ("state", 6.0, "state 6: expected an integer in [0, 5]"),
    ("state", math.nan, "state nan: expected an integer"),
    ("time", math.inf, "time inf: expected a finite value"),
])
def test_invalid_serialized_states_are_refused(instance, entry, value, expected):
    inst = instance("skyhook_onoff")
    inst.to_continuous_time_mode()
    state = inst.fmu.getFMUState()
    data = bytearray(inst.fmu.serializeFMUState(state))
    inst.fmu.freeFMUState(state)
    struct.pack_into("d", data, 8 * _serialized_index(inst, entry), value)
    message = inst.refused(inst.fmu.deSerializeFMUstate, bytes(data))
    assert message.startswith(f"fmi2DeSerializeFMUstate: {expected}")
    assert "bytes: expected" in inst.refused(inst.fmu.deSerializeFMUstate, bytes(data[:-8]))


def test_serialized_states_are_checked_as_the_instance_values(instance):
    inst = instance("skyhook_onoff")
    inst.to_continuous_time_mode()
    data = bytearray(inst.fmu.serializeFMUState(inst.fmu.getFMUState()))
    ms = 1 + 4 + 1  # time, x, xr, then p: Ms first
    struct.pack_into("d", data, 8 * ms, 0.0)
    message = inst.refused(inst.fmu.deSerializeFMUstate, bytes(data))
    assert message == "fmi2DeSerializeFMUstate: Ms = 0: expected a finite value in (0, inf) [kg]"
    struct.pack_into("d", data, 8 * ms, 315.0)
    struct.pack_into("d", data, 8, math.nan)  # xs
    assert "state xs = nan" in inst.refused(inst.fmu.deSerializeFMUstate, bytes(data))


def test_valid_serialized_state_round_trips_with_its_mode_and_state(instance):
    inst = instance("skyhook_onoff")
    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    inst.set(xs=0.01, vs=0.5, vu=0.2)  # above the switching surface
    inst.fmu.exitInitializationMode()
    inst.fmu.newDiscreteStates()
    inst.fmu.enterContinuousTimeMode()
    inst.fmu.setTime(0.25)
    before = inst.derivatives()
    taken = inst.fmu.getFMUState()
    data = inst.fmu.serializeFMUState(taken)
    inst.fmu.freeFMUState(taken)
    values = struct.unpack(f"{len(data) // 8}d", data)
    assert values[0] == 0.25 and values[1:5] == (0.01, 0.0, 0.5, 0.2)
    assert values[_serialized_index(inst, "mode")] == ABOVE
    assert values[_serialized_index(inst, "state")] == 3  # continuous-time mode
    assert len(values) == _serialized_index(inst, "state") + 1
    inst.fmu.terminate()
    restored = inst.fmu.deSerializeFMUstate(data)
    inst.fmu.setFMUState(restored)
    assert inst.fmu.getInteger([inst.vr["mode"]]) == [ABOVE]
    np.testing.assert_array_equal(inst.derivatives(), before)
    inst.fmu.completedIntegratorStep()  # continuous-time mode again, as when it was taken
    inst.fmu.reset()  # set on an instantiated instance: its values, initialized from them
    inst.fmu.setFMUState(restored)
    inst.fmu.setupExperiment(startTime=0.25)
    inst.fmu.enterInitializationMode()
    inst.fmu.exitInitializationMode()
    inst.fmu.newDiscreteStates()
    inst.fmu.enterContinuousTimeMode()
    assert inst.fmu.getInteger([inst.vr["mode"]]) == [ABOVE]
    np.testing.assert_array_equal(inst.derivatives(), before)
    inst.fmu.fmi2GetFMUstate(inst.fmu.component, ctypes.byref(restored))  # reused
    assert inst.fmu.serializeFMUState(restored) == data
    inst.fmu.freeFMUState(restored)


def test_a_stored_state_restarts_an_instance_in_the_error_state(instance):
    inst = instance("passive")
    inst.to_continuous_time_mode()
    state = inst.fmu.getFMUState()
    x = np.array([0.0, math.nan, 0.0, 0.0])
    inst.fmu.setContinuousStates(x.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), 4)
    assert "state xu = nan" in inst.refused(inst.derivatives)
    assert "not allowed in the error state" in inst.refused(inst.fmu.setTime, 0.1)
    inst.fmu.setFMUState(state)
    inst.fmu.setTime(0.1)
    np.testing.assert_array_equal(inst.derivatives(), np.zeros(4))
    inst.fmu.freeFMUState(state)


# ---- the instance name and callbacks: copied (a C host under AddressSanitizer) ----

HOST = (Path(__file__).parent / "c" / "fmu_host.c").read_text()


def _sanitized(folder: Path) -> list[str] | None:
    """The flags of an AddressSanitizer build, or None when the compiler cannot build one."""
    flags = ["-fsanitize=address", "-fno-omit-frame-pointer", "-g"]
    probe = folder / "probe.c"
    probe.write_text("int main(void) { return 0; }\n")
    built = subprocess.run([COMPILER, *flags, str(probe), "-o", str(folder / "probe")],
                           capture_output=True)
    return flags if built.returncode == 0 else None


@pytest.mark.parametrize("model", ["passive", "skyhook_onoff"])
def test_a_host_may_free_the_name_guid_and_callbacks_after_instantiation(built, tmp_path, model):
    flags = _sanitized(tmp_path)
    if flags is None:
        pytest.skip("the C compiler cannot build with -fsanitize=address")
    path = built(model)
    md = fmpy.read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    sources = tmp_path / "sources"
    with zipfile.ZipFile(path) as archive:
        for entry in archive.namelist():
            if entry.startswith("sources/"):
                archive.extract(entry, tmp_path)
    name = f"host-{model}-instance"
    defines = {"NAME": f'"{name}"', "GUID": f'"{md.guid}"', "VR_XR": vr["xr"],
               "VR_MS": vr["Ms"], "VR_BODY_ACC": vr["body_acc"], "VR_DER_VS": vr["der(vs)"],
               "N_Z": md.numberOfEventIndicators}
    host = tmp_path / "host.c"
    host.write_text("".join(f"#define {k} {v}\n" for k, v in defines.items()) + HOST)
    program = tmp_path / "host"
    build = subprocess.run([COMPILER, "-std=c99", *flags, "-I", str(sources), str(host),
                            *sorted(str(p) for p in sources.glob("*.c")), "-lm",
                            "-o", str(program)], capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1:abort_on_error=0")
    run = subprocess.run([str(program)], capture_output=True, text=True, env=env, timeout=60)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "AddressSanitizer" not in run.stderr and "LeakSanitizer" not in run.stderr
    logs = [line for line in run.stdout.splitlines() if line.startswith("log ")]
    assert len(logs) == 4, run.stdout
    assert all(line.startswith(f"log name=[{name}] status=3 message=[fmi2") for line in logs)
    assert "fmi2GetDerivatives: 3 derivatives: expected 4" in logs[0]
    assert "fixed parameter Ms" in logs[1] and "state vs = nan" in logs[2]
    assert "fmi2SetTime: not allowed in the error state" in logs[3]
    assert run.stdout.splitlines()[-1].startswith("done allocated=")


# ---- python -m runner.fmu ----

def _fmu_cli(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "runner.fmu", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=600)


def test_fmu_command_line_help_and_usage_errors(tmp_path):
    shown = _fmu_cli("--help", cwd=tmp_path)
    assert shown.returncode == 0 and shown.stdout.startswith("usage:"), shown.stderr
    assert "OUTDIR" in shown.stdout
    assert list(tmp_path.iterdir()) == []  # no folder named --help
    for args in (("--bogus",), ("a", "b")):
        bad = _fmu_cli(*args, cwd=tmp_path)
        assert bad.returncode == 2
        assert len(bad.stderr.splitlines()) == 1 and "Traceback" not in bad.stderr, bad.stderr
    (tmp_path / "taken").write_text("a file")
    taken = _fmu_cli("taken", cwd=tmp_path)
    assert taken.returncode == 2 and "Traceback" not in taken.stderr
    assert taken.stderr.splitlines() == ["python -m runner.fmu: error: taken: exists and is "
                                         "not a folder"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["taken"]
