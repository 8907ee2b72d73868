"""The README does what it says: its C program compiles and prints what it claims, its
Python snippets run (the Dask one on a real two-process cluster), and every path it
names exists in the repository."""

import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import runner

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")
FENCED = re.compile(r"^```(\w*)\n(.*?)^```$", re.S | re.M)
COMPILER = shutil.which("cc") or shutil.which("gcc")

#: what the Makefile's targets write, named by the README but not in a clone
OUTPUTS = (".venv", "report/", "fmu/", "docs/_build/", "docs/api/", "docs/auto_examples/",
           "examples/c/step_response")


def code_blocks(language: str) -> list[str]:
    """The README's fenced code blocks of ``language``, in order."""
    return [code for lang, code in FENCED.findall(README) if lang == language]


def test_the_readme_has_the_blocks_these_tests_run():
    assert len(code_blocks("c")) == 1
    python = code_blocks("python")
    assert len(python) >= 3
    assert sum("LocalCluster" in code for code in python) == 1


def test_c_program_compiles_and_prints_the_right_hand_side(tmp_path):
    if COMPILER is None:
        pytest.skip("no C compiler on this machine")
    (source,) = code_blocks("c")
    (tmp_path / "my_sim.c").write_text(source)
    exe = tmp_path / "my_sim"
    generated = ROOT / "generated"
    subprocess.run(
        [COMPILER, "-std=c99", "-Wall", "-Werror", "-pedantic", f"-I{generated}",
         str(tmp_path / "my_sim.c"), str(generated / "quartercar_casadi.c"),
         str(generated / "quartercar_wrappers.c"), "-lm", "-o", str(exe)],
        check=True, capture_output=True, text=True)
    out = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout
    stated = re.search(r"\./my_sim +# (xdot = [^:]+):", README)[1]  # the README's comment
    assert out == stated + "\n"
    f = runner.rhs("skyhook")
    expected = f(np.zeros(4), np.array([0.1]),
                 np.array([runner.PAPER_PARAMS[n] for n in f.parameter_names]))
    printed = np.array(out.split(" = ")[1].split(), dtype=float)
    np.testing.assert_allclose(printed, expected, rtol=1e-6)  # %g: six digits


def test_python_snippets_run_in_order(tmp_path, monkeypatch):
    """Every Python block but the Dask one (the next test), in one namespace, from an
    empty folder (they write sweep.csv and profile.csv there)."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("QUARTERCAR_CACHE", str(tmp_path / "cache"))  # (its registered model)
    namespace = {"__name__": "__main__"}
    for code in code_blocks("python"):
        if "LocalCluster" not in code:
            exec(compile(code, "README.md", "exec"), namespace)
    assert (tmp_path / "sweep.csv").is_file()
    assert namespace["sol"].success
    assert namespace["name"] == "my_oscillator" and namespace["half"].success


def test_dask_snippet_gives_the_threads_1_results(monkeypatch, tmp_path):
    pytest.importorskip("dask.distributed")
    monkeypatch.chdir(tmp_path)
    (code,) = [code for code in code_blocks("python") if "LocalCluster" in code]
    namespace = {"__name__": "__main__"}
    exec(compile(code, "README.md", "exec"), namespace)
    remote = namespace["res"]
    serial = runner.sweep("skyhook", namespace["road"], 3.0, namespace["grid"], threads=1)
    assert len(remote) == 64 and remote.names == serial.names
    for name in serial.names:
        np.testing.assert_array_equal(remote[name], serial[name])


def _suffixes() -> set[str]:
    """The file suffixes of the repository's own files (.py, .md, .c, ...)."""
    tracked = subprocess.run(["git", "ls-files"], cwd=ROOT, check=True, capture_output=True,
                             text=True).stdout.split()
    return {Path(name).suffix for name in tracked} - {""}


def named_paths() -> list[str]:
    """The relative paths the README names: link targets, and code spans outside the code
    blocks that hold a slash or end in a suffix of the repository's files; and the
    entries of the Layout section's tree."""
    prose = FENCED.sub("", README)
    suffixes = _suffixes()
    paths = [t for t in re.findall(r"\]\(([^)\s]+)\)", prose) if "://" not in t]
    for span in re.findall(r"`([^`\n]+)`", prose):
        if re.fullmatch(r"[\w.*/<>-]+", span) and not span.startswith("-") and (
                "/" in span or Path(span).suffix in suffixes):
            paths.append(span)
    layout = README.split("## Layout", 1)[1].split("\n## ", 1)[0]
    folder = ""
    for line in layout.splitlines():
        if m := re.match(r"    (\S+/)(?:\s|$)", line):
            folder = m[1]
            paths.append(folder)
        elif m := re.match(r"      (\S+)\s", line):
            paths.append(folder + m[1])
    return paths


def _exists(path: str) -> bool:
    return any(ROOT.glob(path)) if "*" in path else (ROOT / path).exists()


def test_every_path_the_readme_names_exists():
    paths = named_paths()
    for expected in ("runner/roads/pieces.py", "docs/paper.md", "docs/interface.md",
                     "generated/", "derive/freebody.py", "runner/roads/"):
        assert expected in paths
    assert [p for p in paths if not p.startswith(OUTPUTS) and not _exists(p)] == []


def test_readme_points_inside_the_repository():
    assert "../shared" not in README and "INTERFACE.md" not in README
