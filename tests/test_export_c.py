"""Issue 22, item 10: ``runner.export_c`` writes a model's C as a standalone folder that the
README's ``cc`` line compiles, and the generated C is warning-free under the flags the
README states."""

from __future__ import annotations

import json
import re
import shlex
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import runner
from runner.compiled import check_model
from tests.hostile.test_register import oscillator

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")
COMPILER = shutil.which("cc")

pytestmark = pytest.mark.skipif(COMPILER is None, reason="no C compiler on this machine")


def readme_cc_line(folder: Path, program: Path, exe: Path) -> list[str]:
    """The README's ``cc`` line for ``my_sim.c``, with ``folder`` for ``generated``."""
    line = re.search(r"^    (cc .*?)\n    \./my_sim", README, re.S | re.M)[1]
    words = shlex.split(line.replace("\\\n", " "))
    assert words[-2:] == ["-o", "my_sim"] and "my_sim.c" in words
    words = [w.replace("generated", str(folder)) for w in words]
    return [{"my_sim.c": str(program), "my_sim": str(exe)}.get(w, w) for w in words]


def readme_warning_flags() -> list[str]:
    """The flags the README says the generated C compiles warning-free under."""
    return shlex.split(re.search(r"compiles warning-free under\s+`cc ([^`]+)`", README)[1])


def compiled_rhs(model: str, folder: Path, x, u, p) -> np.ndarray:
    """``<model>_rhs_eval(x, u, p)`` printed by a small program compiled from ``folder``."""
    literal = ", ".join(map(repr, map(float, [*x, *u, *p])))
    n, m = len(x), len(u)
    program = folder.parent / f"{model}_main.c"
    program.write_text(
        "#include <stdio.h>\n#include \"quartercar.h\"\n"
        f"int main(void) {{\n    const double v[] = {{{literal}}};\n"
        f"    double xdot[{n}];\n"
        f"    int status = {model}_rhs_eval(v, v + {n}, v + {n + m}, xdot);\n"
        "    if (status != QUARTERCAR_OK) return 1;\n"
        f"    for (int i = 0; i < {n}; ++i) printf(\"%.17g\\n\", xdot[i]);\n"
        "    return 0;\n}\n")
    exe = folder.parent / f"{model}_main"
    subprocess.run(readme_cc_line(folder, program, exe), check=True, capture_output=True,
                   text=True)
    out = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout
    return np.array(out.split(), dtype=float)


def assert_exported_rhs_is_the_library_one(model: str, folder: Path) -> None:
    f, info = runner.rhs(model), check_model(model)
    rng = np.random.default_rng(22)
    x = rng.normal(scale=0.1, size=len(info["states"]))
    u = rng.normal(scale=0.05, size=len(info["inputs"]))
    defaults = runner.default_params(model)
    p = np.array([defaults[name] for name in f.parameter_names])
    printed = compiled_rhs(model, folder, x, u, p)
    expected = f(x, u, p)
    assert np.any(expected != 0)
    np.testing.assert_allclose(printed, expected, rtol=1e-12, atol=0)


def test_a_shipped_model_exports_a_folder_the_readme_cc_line_compiles(tmp_path):
    folder = runner.export_c("passive", tmp_path / "out" / "passive_c")
    assert folder == tmp_path / "out" / "passive_c"
    assert {"quartercar.h", "quartercar_casadi.c", "quartercar_wrappers.c",
            "manifest.json"} <= {p.name for p in folder.iterdir()}
    assert [p.name for p in (tmp_path / "out").iterdir()] == ["passive_c"]  # no staging left
    manifest = (folder / "manifest.json").read_text()
    assert [m["name"] for m in json.loads(manifest)["models"]] == ["passive"]
    assert_exported_rhs_is_the_library_one("passive", folder)


def test_a_registered_model_exports_a_folder_the_readme_cc_line_compiles(tmp_path, cache):
    name = runner.register(oscillator("exported_oscillator"), progress=False)
    folder = runner.export_c(name, tmp_path / "oscillator_c")
    assert_exported_rhs_is_the_library_one(name, folder)


def test_an_empty_folder_is_filled(tmp_path):
    (tmp_path / "empty").mkdir()
    folder = runner.export_c("skyhook", tmp_path / "empty")
    assert (folder / "quartercar.h").is_file()


def test_a_folder_that_is_not_empty_is_refused_and_left_untouched(tmp_path):
    folder = tmp_path / "mine"
    folder.mkdir()
    (folder / "notes.txt").write_text("keep me")
    with pytest.raises(ValueError, match=r"^folder: .*mine exists and is not empty"):
        runner.export_c("passive", folder)
    assert [p.name for p in folder.iterdir()] == ["notes.txt"]
    assert (folder / "notes.txt").read_text() == "keep me"
    assert [p.name for p in tmp_path.iterdir()] == ["mine"]  # no staging left
    (tmp_path / "file").write_text("x")
    with pytest.raises(ValueError, match=r"^folder: .* is not a folder"):
        runner.export_c("passive", tmp_path / "file")
    assert (tmp_path / "file").read_text() == "x"


def test_an_unknown_model_or_a_non_path_is_refused(tmp_path):
    with pytest.raises(ValueError, match=r"^model: "):
        runner.export_c("no_such_model", tmp_path / "x")
    with pytest.raises(ValueError, match=r"^folder: expected a path"):
        runner.export_c("passive", 3)
    assert list(tmp_path.iterdir()) == []


def test_the_generated_c_is_warning_free_under_the_readme_flags():
    flags = readme_warning_flags()
    assert {"-Wall", "-Wextra"} <= set(flags)
    for source in sorted((ROOT / "generated").glob("*.c")):
        done = subprocess.run([COMPILER, *flags, "-Werror", "-fdiagnostics-show-option",
                               f"-I{ROOT / 'generated'}", "-c", str(source), "-o", "/dev/null"],
                              capture_output=True, text=True)
        assert done.returncode == 0 and done.stderr == "", (source.name, done.stderr[-2000:])
