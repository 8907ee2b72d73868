"""The command line as Unix tools behave: ``--version``, the ``quartercar`` console script,
and a reader that closes stdout early (``... -o - | head -1``)."""

from __future__ import annotations

import re
import subprocess
import sys
from importlib.metadata import version
from pathlib import Path

#: the console script of the environment running the tests (pyproject's [project.scripts])
SCRIPT = Path(sys.executable).parent / "quartercar"
#: a run whose CSV (2 MB) is far longer than a pipe's buffer (64 KiB)
LONG_RUN = ["simulate", "--model", "passive", "--road", "step", "--height", "0.05",
            "--t-end", "2", "--dt", "1e-4", "-o", "-"]


def _run(*command: str) -> subprocess.CompletedProcess:
    return subprocess.run(command, capture_output=True, text=True, timeout=120)


def test_version_prints_the_installed_distributions_version():
    done = _run(sys.executable, "-m", "runner", "--version")
    assert (done.returncode, done.stderr) == (0, "")
    assert done.stdout == f"quartercar {version('quartercar')}\n"
    assert re.fullmatch(r"quartercar \d+\.\d+\.\d+\S*\n", done.stdout)


def test_the_console_script_is_python_m_runner():
    for arguments in (["--version"], ["simulate", "--model", "passive", "--road", "step",
                                      "--height", "0.05", "--t-end", "0.5", "--dt", "0.1",
                                      "-o", "-"],
                      ["simulate", "--model", "passive", "--road", "step", "--t-end", "1",
                       "-o", "-"]):  # (a usage error: status 2, one line)
        script = _run(str(SCRIPT), *arguments)
        module = _run(sys.executable, "-m", "runner", *arguments)
        assert (script.returncode, script.stdout, script.stderr) == (
            module.returncode, module.stdout, module.stderr), arguments
    assert script.returncode == 2 and script.stderr.count("\n") == 1


def test_a_reader_that_closes_stdout_early_ends_the_run_quietly_with_status_0():
    for command in ([sys.executable, "-m", "runner"], [str(SCRIPT)]):
        with subprocess.Popen([*command, *LONG_RUN], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True) as run:
            assert run.stdout.readline().startswith("t,xs,")  # head -1
            run.stdout.close()
            err = run.stderr.read()
            assert run.wait(timeout=120) == 0, err
        assert err == "", command  # no "Broken pipe", no "Exception ignored"
