"""The package as a user installs it: sdist, then a wheel built from it, installed into a
fresh virtual environment outside the checkout and used from another folder.

From there a model is registered (``examples/user_model.py``), exported as an FMU that
FMPy validates and simulates, a quick report is written with ``python -m runner report``
and the ``quartercar`` console script simulates. Each step reads only what the wheel
installed (derive/c, the templates, the compiled library), which the tests run from the
checkout cannot see. The dependencies come from the package index with
``-c constraints.txt``; without a reachable index the test is skipped.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tarfile
import tomllib
import venv
from pathlib import Path

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")
from fmpy.validation import validate_fmu  # noqa: E402

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[1]
#: no step of an install or a run takes longer
TIMEOUT = 600
#: pip's words when it cannot reach a package index or the index lacks a package
NO_INDEX = ("NewConnectionError", "Failed to establish a new connection",
            "Temporary failure in name resolution", "No matching distribution found",
            "Could not find a version that satisfies")
#: the sdist's files that the build and make derive read, beside the packages
SDIST_FILES = ("LICENSE", "Makefile", "constraints.txt", "pyproject.toml", "setup.py",
               "derive/c/qc_dp5.c", "derive/c/qc_dp5_core.h", "generated/manifest.json",
               "generated/quartercar.h", "derive/templates/quartercar.h.j2",
               "runner/fmu/templates/fmi2_model.c.j2",
               "runner/report/templates/report.md.j2")

#: run in the fresh environment: register the user model (its example's main()), then
#: build its FMU; report where the packages came from and the runner's trajectory
USE = """
import importlib.util, json, sys
import numpy as np
import derive, runner, runner.fmu
from derive.codegen import inputs_sha256

spec = importlib.util.spec_from_file_location("user_model", sys.argv[1])
user_model = importlib.util.module_from_spec(spec)
spec.loader.exec_module(user_model)
worst = user_model.main()
name = user_model.definition().name
fmu = runner.fmu.build(name, "fmus")
t = np.linspace(0.0, 3.0, 31)
sol = runner.simulate(name, runner.roads.Step(0.1), 3.0, t_eval=t, rtol=1e-10, atol=1e-13)
print(json.dumps({"worst": worst, "fmu": str(fmu.resolve()), "t": t.tolist(),
                  "xs": sol["xs"].tolist(), "runner": runner.__file__,
                  "derive": derive.__file__, "inputs_sha256": inputs_sha256(),
                  "version": runner.__version__}))
"""


def _check(done: subprocess.CompletedProcess, what: str) -> str:
    """The stdout of a finished step; the step's output in the failure if it failed."""
    assert done.returncode == 0, f"{what} failed ({done.returncode}):\n{done.stdout}\n{done.stderr}"
    return done.stdout


def _pip_install(python: Path, *requirements: str) -> None:
    """Install into the environment of ``python`` with the checkout's pip (no pip of its
    own, no byte-compiling: faster); skip the test if no package index answers."""
    done = subprocess.run([sys.executable, "-m", "pip", "--python", str(python), "install",
                           "-q", "--no-compile", "--disable-pip-version-check",
                           "-c", str(ROOT / "constraints.txt"), *requirements],
                          capture_output=True, text=True, timeout=TIMEOUT)
    if done.returncode != 0 and any(word in done.stdout + done.stderr for word in NO_INDEX):
        lines = (done.stderr or done.stdout).strip().splitlines()
        pytest.skip(f"no package index to install the dependencies from: {lines[-1]}")
    _check(done, f"pip install {' '.join(requirements)}")


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """The sdist, and a fresh environment with the wheel built from it installed; a folder
    outside the checkout to work in and the environment's variables (a fresh cache);
    the environment is removed afterwards."""
    tmp = tmp_path_factory.mktemp("install")
    _check(subprocess.run([sys.executable, "-c", "import sys\nfrom setuptools import build_meta\n"
                           "build_meta.build_sdist(sys.argv[1])", str(tmp / "sdist")],
                          cwd=ROOT, capture_output=True, text=True, timeout=TIMEOUT), "the sdist")
    (sdist,) = (tmp / "sdist").glob("quartercar-*.tar.gz")
    # the wheel compiles generated/ (half a minute): meanwhile the dependencies install
    wheel_build = subprocess.Popen(
        [sys.executable, "-m", "pip", "wheel", str(sdist), "--no-deps", "--no-build-isolation",
         "-q", "--disable-pip-version-check", "-w", str(tmp / "wheel")],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        venv.create(tmp / "env", with_pip=False)
        python = tmp / "env" / "bin" / "python"
        project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
        _pip_install(python, *project["dependencies"])
        out, _ = wheel_build.communicate(timeout=TIMEOUT)
    finally:
        if wheel_build.poll() is None:
            wheel_build.kill()
            wheel_build.wait()
    assert wheel_build.returncode == 0, f"pip wheel failed:\n{out}"
    (wheel,) = (tmp / "wheel").glob("quartercar-*.whl")
    _pip_install(python, str(wheel))  # (its dependencies, as its metadata states them)
    work = tmp / "elsewhere"
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in {"PYTHONPATH", "VIRTUAL_ENV"}}
    env |= {"QUARTERCAR_CACHE": str(tmp / "cache"), "MPLBACKEND": "Agg"}
    yield {"sdist": sdist, "python": python, "bin": python.parent, "work": work, "env": env}
    shutil.rmtree(tmp / "env")  # (half a gigabyte)


def test_the_sdist_carries_what_the_build_and_make_derive_read(installed):
    with tarfile.open(installed["sdist"]) as archive:
        names = {name.partition("/")[2] for name in archive.getnames()}
    assert set(SDIST_FILES) <= names, sorted(set(SDIST_FILES) - names)
    generated = {p.relative_to(ROOT).as_posix() for p in (ROOT / "generated").iterdir()}
    assert generated <= names, sorted(generated - names)


def test_a_wheel_install_registers_exports_reports_and_simulates_from_elsewhere(installed):
    python, work, env = installed["python"], installed["work"], installed["env"]
    run = {"cwd": work, "env": env, "capture_output": True, "text": True, "timeout": TIMEOUT}
    # the quick report (the longest step) runs beside the model's steps
    log = work.parent / "report.log"
    with log.open("w") as out:
        report = subprocess.Popen([str(python), "-m", "runner", "report", "--quick",
                                   "--no-pdf", "-o", "report"], cwd=work, env=env,
                                  stdout=out, stderr=subprocess.STDOUT)
    try:
        used = json.loads(_check(subprocess.run(
            [str(python), "-c", USE, str(ROOT / "examples" / "user_model.py")], **run),
            "registering the user model and building its FMU").splitlines()[-1])
        simulated = _check(subprocess.run(
            [str(installed["bin"] / "quartercar"), "simulate", "--model", "passive", "--road",
             "step", "--height", "0.05", "--t-end", "1", "--dt", "0.1", "-o", "-"], **run),
            "quartercar simulate")
        version = _check(subprocess.run([str(installed["bin"] / "quartercar"), "--version"],
                                        **run), "quartercar --version")
        report.wait(timeout=TIMEOUT)
    finally:
        if report.poll() is None:
            report.kill()
            report.wait()
    site = python.parents[1]
    for package in ("runner", "derive"):  # the installed packages, not the checkout's
        assert Path(used[package]).is_relative_to(site), used[package]
    from derive.codegen import inputs_sha256

    assert used["inputs_sha256"] == inputs_sha256()  # every derive input installed
    assert used["worst"] <= 1e-9  # the registered model is the shipped quarter_seat
    path = used["fmu"]
    assert validate_fmu(path) == []
    signal = np.array([(0.0, 0.1), (3.0, 0.1)], dtype=[("time", float), ("xr", float)])
    res = fmpy.simulate_fmu(path, stop_time=3.0, input=signal, output=["xs"], solver="CVode",
                            relative_tolerance=1e-10, output_interval=0.01)
    assert np.max(np.abs(np.interp(used["t"], res["time"], res["xs"]) - used["xs"])) < 1e-6
    rows = simulated.splitlines()
    assert rows[0].startswith("t,xs,") and len(rows) == 12  # t = 0, 0.1, ..., 1
    assert np.all(np.isfinite(np.array([r.split(",") for r in rows[1:]], dtype=float)))
    assert version == f"quartercar {used['version']}\n"
    assert report.returncode == 0, f"report failed:\n{log.read_text()}"
    assert (work / "report" / "report.md").is_file()
    assert any((work / "report" / "figures").glob("*.png"))
