"""Files the project writes: CSV written atomically (a temporary file beside the target,
then a rename), with the permissions the umask gives."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import TextIO

import numpy as np


def write_csv(path: str | os.PathLike, header: Sequence[str], rows: np.ndarray) -> None:
    """Write ``rows`` (n, len(header)) with ``header`` to ``path``, atomically.

    Numbers are written as Python's shortest round-trip repr. A failure
    leaves no partial file behind.
    """
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.fchmod(fd, 0o666 & ~umask())  # (mkstemp makes it private)
        with os.fdopen(fd, "w", newline="") as handle:
            write_rows(handle, header, rows)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_rows(handle: TextIO, header: Sequence[str], rows: np.ndarray) -> None:
    """Write ``header`` and ``rows`` (n, len(header)) as CSV to an open text ``handle``."""
    handle.write(",".join(header) + "\n")
    for row in np.atleast_2d(rows).tolist():
        handle.write(",".join(map(repr, row)) + "\n")


def umask() -> int:
    """The process's umask (read from /proc on Linux, so that no thread sees it change)."""
    try:
        with open("/proc/self/status") as status:
            for line in status:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except OSError:
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask
