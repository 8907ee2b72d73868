"""``python -m runner.fmu [OUTDIR]``: FMI 2.0 Model Exchange FMUs of every model."""

import sys

from . import build_all

if __name__ == "__main__":
    try:
        paths = build_all(sys.argv[1] if len(sys.argv) > 1 else "fmu")
    except RuntimeError as error:
        print(f"fmu: {error}", file=sys.stderr)
        sys.exit(1)
    print("fmu: wrote " + ", ".join(str(p) for p in paths))
