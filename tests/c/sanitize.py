"""``make sanitize``: the C-level tests rebuilt with AddressSanitizer and UBSan, and run.

Rebuilds, with ``-fsanitize=address,undefined -fno-sanitize-recover=all``:

- ``plain_c99.c`` (this folder) and ``examples/c/step_response.c`` against the
  generated C of ``generated/`` alone (the models' functions and the runner's
  Dormand-Prince kernels);
- ``fmu_host.c`` (this folder) against the sources of each quarter-car FMU (the
  generated C of the model and its FMI 2.0 wrapper, as ``runner.fmu`` writes them),

and runs each program ``--iterations`` times (leak detection on). Any sanitizer
report, a non-zero exit or a wrong answer fails the run. With ``--pytest N`` it
also runs the FMU and generated-code tests N times in a Python with the sanitizer
runtimes preloaded, the FMUs' binaries and the tests' C hosts built with the same
flags (a ``cc`` first on ``PATH`` that adds them). Leak detection is off there (the
interpreter's own allocations), and ``no_deepbind.c`` is preloaded first: CasADi,
which renders the FMUs' sources, loads its plugins with ``RTLD_DEEPBIND``, which the
sanitizer runtimes refuse.

Exit status 0 when every run was clean, 1 otherwise; a summary on stdout.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import zipfile
from collections.abc import Sequence
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
FLAGS = ["-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-fno-omit-frame-pointer",
         "-g"]
#: what a sanitizer prints when it finds something
REPORTS = ("AddressSanitizer", "LeakSanitizer", "runtime error:", "UndefinedBehaviorSanitizer")
#: the tests of the FMUs and of the generated C, for --pytest
PYTEST_FILES = ["tests/test_fmu.py", "tests/test_fmu_checks.py", "tests/test_generated.py",
                "tests/hostile/test_fmu_hostile.py"]
#: left out of --pytest: the first builds examples/c in the checkout (run sanitized here
#: anyway); the second compares builds byte for byte (a sanitized binary names its sources'
#: temporary folder)
DESELECTED = ("tests/test_fmu.py::test_plain_c_example_matches_runner_simulate",
              "tests/test_fmu.py::test_fmu_archives_are_reproducible")


def _compile(compiler: str, out: Path, sources: Sequence[Path], include: Path) -> Path:
    """Compile and link ``sources`` (C files or objects) into the program ``out``."""
    subprocess.run([compiler, "-std=c99", *FLAGS, "-I", str(include), *map(str, sources), "-lm",
                    "-o", str(out)], check=True, capture_output=True, text=True)
    return out


def _objects(compiler: str, folder: Path, sources: Sequence[Path], include: Path) -> list[Path]:
    """The object files of ``sources`` in ``folder``, compiled once for several programs."""
    folder.mkdir()
    for source in sources:
        subprocess.run([compiler, "-std=c99", *FLAGS, "-I", str(include), "-c", str(source),
                        "-o", str(folder / f"{source.stem}.o")], check=True,
                       capture_output=True, text=True)
    return [folder / f"{source.stem}.o" for source in sources]


def _fmu_host(compiler: str, model: str, folder: Path) -> Path:
    """``fmu_host.c`` built against the sources of ``model``'s FMU."""
    import fmpy

    from runner.fmu import build_fmu

    path = build_fmu(model, folder)
    md = fmpy.read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    sources = folder / model
    with zipfile.ZipFile(path) as archive:
        for entry in archive.namelist():
            if entry.startswith("sources/"):
                archive.extract(entry, sources)
    defines = {"NAME": f'"sanitized-{model}"', "GUID": f'"{md.guid}"', "VR_XR": vr["xr"],
               "VR_MS": vr["Ms"], "VR_BODY_ACC": vr["body_acc"], "VR_DER_VS": vr["der(vs)"],
               "N_Z": md.numberOfEventIndicators}
    host = sources / "host.c"
    host.write_text("".join(f"#define {k} {v}\n" for k, v in defines.items())
                    + (HERE / "fmu_host.c").read_text())
    return _compile(compiler, folder / f"host_{model}", [host, *sorted(
        (sources / "sources").glob("*.c"))], sources / "sources")


def _quarter_car_models() -> list[str]:
    """The shipped models fmu_host.c can drive: four states, the input xr, Ms, body_acc."""
    import runner
    from runner.compiled import check_model
    from runner.fmu import fmu_output_names

    return [m for m in runner.MODELS
            if [s["name"] for s in check_model(m)["states"]] == ["xs", "xu", "vs", "vu"]
            and [i["name"] for i in check_model(m)["inputs"]] == ["xr"]
            and "Ms" in check_model(m)["parameters"] and "body_acc" in fmu_output_names(m)]


def build(compiler: str, folder: Path) -> list[Path]:
    """The sanitized programs: the generated C's two, then one FMU host per model."""
    generated = _objects(compiler, folder / "generated", sorted((ROOT / "generated").glob("*.c")),
                         ROOT / "generated")
    programs = [
        _compile(compiler, folder / "plain_c99", [HERE / "plain_c99.c", *generated],
                 ROOT / "generated"),
        _compile(compiler, folder / "step_response",
                 [ROOT / "examples" / "c" / "step_response.c", *generated], ROOT / "generated"),
    ]
    return programs + [_fmu_host(compiler, m, folder) for m in _quarter_car_models()]


def _clean(run: subprocess.CompletedProcess) -> bool:
    return run.returncode == 0 and not any(r in run.stderr for r in REPORTS)


def run_programs(programs: Sequence[Path], iterations: int) -> int:
    """Run each program ``iterations`` times; the number of iterations with every run clean."""
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1:abort_on_error=0",
               UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1")
    clean = 0
    for i in range(iterations):
        failed = []
        for program in programs:
            run = subprocess.run([str(program)], capture_output=True, text=True, env=env,
                                 timeout=120)
            if not _clean(run) or (program.name.startswith("host_")
                                   and "done allocated=" not in run.stdout):
                failed.append(program.name)
                print(f"sanitize: {program.name} (iteration {i + 1}): exit {run.returncode}\n"
                      f"{run.stdout[-2000:]}{run.stderr[-4000:]}", file=sys.stderr)
        clean += not failed
    return clean


def run_pytest(compiler: str, folder: Path, iterations: int) -> int:
    """The FMU and generated-code tests ``iterations`` times in a sanitized Python; the
    number of clean iterations."""
    runtimes = [subprocess.run([compiler, f"-print-file-name={lib}"], capture_output=True,
                               text=True, check=True).stdout.strip()
                for lib in ("libasan.so", "libubsan.so")]
    shim = folder / "no_deepbind.so"
    subprocess.run([compiler, "-shared", "-fPIC", "-O2", str(HERE / "no_deepbind.c"), "-ldl",
                    "-o", str(shim)], check=True, capture_output=True, text=True)
    wrapper = folder / "bin" / "cc"
    wrapper.parent.mkdir()
    wrapper.write_text(f"#!/bin/sh\nexec {compiler} {' '.join(FLAGS)} \"$@\"\n")
    wrapper.chmod(0o755)
    env = dict(os.environ, LD_PRELOAD=" ".join([str(shim), *runtimes]),
               SANITIZE_CHILD_PRELOAD=" ".join(runtimes),
               PATH=f"{wrapper.parent}{os.pathsep}{os.environ.get('PATH', '')}",
               ASAN_OPTIONS="detect_leaks=0:abort_on_error=0:verify_asan_link_order=0",
               UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1")
    clean = 0
    for i in range(iterations):
        run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                              *PYTEST_FILES, *(f"--deselect={t}" for t in DESELECTED)],
                             cwd=ROOT, env=env, capture_output=True, text=True)
        ok = _clean(run) and not any(r in run.stdout for r in REPORTS)
        clean += ok
        summary = (run.stdout.strip().splitlines() or [""])[-1]
        print(f"sanitize: pytest iteration {i + 1}: exit {run.returncode}, {summary}")
        if not ok:
            print(run.stdout[-4000:] + run.stderr[-4000:], file=sys.stderr)
    return clean


def main(argv: Sequence[str] | None = None) -> int:
    """Build, run and summarise; the exit status (0: every run clean)."""
    parser = argparse.ArgumentParser(prog="tests/c/sanitize.py", description=__doc__.split(
        "\n\n")[0])
    parser.add_argument("--iterations", type=int, default=3, metavar="N",
                        help="runs of each sanitized C program (default: 3)")
    parser.add_argument("--pytest", type=int, default=0, metavar="N",
                        help="runs of the FMU and generated-code tests in a sanitized Python "
                        "(default: 0)")
    args = parser.parse_args(argv)
    if args.iterations < 1 or args.pytest < 0:
        parser.error("--iterations: expected at least 1; --pytest: expected at least 0")
    compiler = shutil.which("cc") or shutil.which("gcc")
    if compiler is None:
        parser.error("no C compiler (cc or gcc)")
    with tempfile.TemporaryDirectory(prefix="sanitize-") as tmp:
        try:
            programs = build(compiler, Path(tmp))
        except subprocess.CalledProcessError as error:
            print(f"sanitize: {error.cmd[0]} failed:\n{error.stderr}", file=sys.stderr)
            return 1
        clean = run_programs(programs, args.iterations)
        print(f"sanitize: {len(programs)} programs ({', '.join(p.name for p in programs)}), "
              f"{clean} of {args.iterations} iterations clean")
        clean_pytest = run_pytest(compiler, Path(tmp), args.pytest) if args.pytest else 0
        if args.pytest:
            print(f"sanitize: the FMU and generated-code tests, {clean_pytest} of "
                  f"{args.pytest} iterations clean")
    return 0 if clean == args.iterations and clean_pytest == args.pytest else 1


if __name__ == "__main__":
    sys.exit(main())
