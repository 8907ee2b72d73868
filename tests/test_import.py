"""A fast start: ``import runner``, a simulation and the command line load neither SymPy,
CasADi nor matplotlib; ``runner.fmu`` and ``runner.__version__`` are read when first used.

Each check runs in a fresh interpreter, since this one has imported everything."""

import importlib.metadata
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
HEAVY = ("sympy", "casadi", "matplotlib")
SHOW_HEAVY = f"import sys; print(sorted(m for m in {HEAVY!r} if m in sys.modules))"


def fresh(code: str) -> str:
    """The standard output of ``code`` run in a fresh interpreter."""
    return subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                          text=True).stdout


def test_import_runner_loads_no_sympy_casadi_or_matplotlib():
    assert fresh(f"import runner; {SHOW_HEAVY}") == "[]\n"


def test_a_simulation_loads_no_sympy_casadi_or_matplotlib():
    out = fresh("import runner; sol = runner.simulate('passive', runner.roads.Step(0.1), 1.0); "
                f"print(sol.y.shape[0]); {SHOW_HEAVY}")
    assert out == "4\n[]\n"


def test_the_command_line_simulation_loads_no_sympy_casadi_or_matplotlib():
    # -X importtime lists every module the command imports, on stderr
    run = subprocess.run([sys.executable, "-X", "importtime", "-m", "runner", "simulate",
                          "--model", "passive", "--road", "step", "--height", "0.1",
                          "--t-end", "1", "-o", "-"], check=True, capture_output=True,
                         text=True)
    assert run.stdout.startswith("t,xs,xu,vs,vu,xr,")
    imported = {line.rsplit("|", 1)[1].strip() for line in run.stderr.splitlines()
                if line.startswith("import time:")}
    assert "runner.simulation" in imported
    assert {m.split(".")[0] for m in imported} & set(HEAVY) == set()


def test_runner_fmu_is_an_attribute_imported_on_first_use():
    out = fresh("import sys, runner; print('runner.fmu' in sys.modules, 'jinja2' in sys.modules); "
                "fmu = runner.fmu; "
                "print(fmu is sys.modules['runner.fmu'], callable(fmu.build_all)); "
                "print(hasattr(runner, 'no_such_name'))")
    assert out == "False False\nTrue True\nFalse\n"


def test_version_is_the_installed_distributions():
    import runner

    name = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["name"]
    assert runner.__version__ == importlib.metadata.version(name)
    assert fresh(f"import runner; runner.__version__; {SHOW_HEAVY}") == "[]\n"
