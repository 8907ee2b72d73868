"""``python -m derive [OUTDIR]``: write the generated C, header and manifest."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from .codegen import write


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m derive", description=__doc__)
    parser.add_argument("outdir", nargs="?", default="generated", type=Path,
                        help="folder to write (default: generated)")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    try:
        changed = write(args.outdir)
    except RuntimeError as error:
        print(f"derive: {error}", file=sys.stderr)
        return 2
    elapsed = time.perf_counter() - start
    what = ", ".join(p.name for p in changed) if changed else "nothing changed"
    print(f"derive: {args.outdir}/ in {elapsed:.1f} s ({what})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
