"""Atomic CSV output: written to a temporary file beside the target, then renamed."""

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
