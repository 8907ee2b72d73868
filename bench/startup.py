"""Start-up cost: ``import runner``, and one short command-line simulation.

Printed from one run (``make bench``), each the best of 5 fresh processes:

1. ``python -X importtime -c "import runner"``: the cumulative import time of
   ``runner`` (target <= 0.3 s; it loads neither SymPy, CasADi nor matplotlib);
2. the wall time of ``python -m runner simulate --model passive --road step
   --height 0.1 --t-end 1 -o -`` (target <= 0.8 s), the interpreter's start included.
"""

from __future__ import annotations

import subprocess
import sys

from dopri5_vs_scipy import _time

IMPORT_TARGET, CLI_TARGET = 0.3, 0.8  # [s]
CLI = ("simulate", "--model", "passive", "--road", "step", "--height", "0.1", "--t-end", "1",
       "-o", "-")


def import_seconds() -> float:
    """The cumulative time of ``import runner`` that ``-X importtime`` reports [s]."""
    err = subprocess.run([sys.executable, "-X", "importtime", "-c", "import runner"],
                         check=True, capture_output=True, text=True).stderr
    (line,) = (row for row in err.splitlines() if row.rstrip().endswith("| runner"))
    return int(line.split("|")[1]) * 1e-6


def cli_seconds() -> float:
    """The wall time of the :data:`CLI` call, its output discarded [s]."""
    return _time(lambda: subprocess.run([sys.executable, "-m", "runner", *CLI], check=True,
                                        stdout=subprocess.DEVNULL))


def main(rounds: int = 5) -> None:
    imports = min(import_seconds() for _ in range(rounds))
    cli = min(cli_seconds() for _ in range(rounds))
    print(f"start-up (best of {rounds} fresh processes)")
    print(f"   import runner (python -X importtime, cumulative)   {imports:6.3f} s"
          f"   target <= {IMPORT_TARGET} s")
    print(f"   python -m runner {' '.join(CLI)}")
    print(f"      wall time                                       {cli:6.3f} s"
          f"   target <= {CLI_TARGET} s")


if __name__ == "__main__":
    main()
