"""``python -m runner.fmu [OUTDIR]``: FMI 2.0 Model Exchange FMUs of every model.

Exit status: 0 on success, 1 when the FMUs cannot be built (no C compiler, not
linux64, a compiler error), 2 on a usage error (reported in one line on stderr),
the output folder's included: checked before any FMU is built.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

from . import build_all, writable_folder

PROG = "python -m runner.fmu"


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line on stderr and exit status 2."""

    def error(self, message: str) -> None:
        """Print ``message`` as ``PROG: error: message`` and exit with status 2.

        Parameters
        ----------
        message : str
            The usage error, as argparse words it.
        """
        self.exit(2, f"{self.prog}: error: {message}\n")


def _parser() -> _Parser:
    parser = _Parser(prog=PROG, description="Build one FMI 2.0 Model Exchange FMU per model "
                     "(OUTDIR/<model>.fmu) from the generated C.")
    parser.add_argument("outdir", nargs="?", default="fmu", metavar="OUTDIR",
                        help="folder of the FMUs, created if missing (default: fmu)")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments after the program name; ``sys.argv[1:]`` when None.

    Returns
    -------
    int
        The exit status: 0 when the FMUs were written, 1 when they cannot be built
        (no C compiler, not linux64, a compiler error, a write that failed).
        A usage error (a bad option, more than one folder, an ``OUTDIR`` that is an
        existing file or a folder that cannot be made or written to) exits with status 2
        instead, before any FMU is built.
    """
    parser = _parser()
    args = parser.parse_args(argv)
    outdir = Path(args.outdir)
    if outdir.exists() and not outdir.is_dir():
        parser.error(f"{args.outdir}: exists and is not a folder")
    try:  # the folder first, before the compiler runs
        writable_folder(outdir)
    except OSError as error:
        parser.error(f"{args.outdir}: expected a folder the FMUs can be written to "
                     f"({error.strerror or error})")
    try:
        paths = build_all(outdir)
    except (OSError, RuntimeError) as error:  # OSError: a write that failed after all
        print(f"fmu: {error}", file=sys.stderr)
        return 1
    except subprocess.CalledProcessError as error:  # the C compiler's message
        print(f"fmu: {error.cmd[0]} failed:\n{error.stderr}", file=sys.stderr)
        return 1
    print("fmu: wrote " + ", ".join(str(p) for p in paths))
    return 0


if __name__ == "__main__":
    sys.exit(main())
