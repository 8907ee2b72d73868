"""Files the project writes: CSV written atomically (a temporary file beside the target,
then a rename), with the permissions the umask gives."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import TextIO

import numpy as np

Rows = np.ndarray | Iterable[np.ndarray]


def write_csv(path: str | os.PathLike, header: Sequence[str], rows: Rows) -> None:
    """Write ``rows`` with ``header`` to ``path``, atomically.

    ``rows`` is an array (n, len(header)), or an iterable of such blocks
    written one after the other (so that memory holds one block). Numbers
    are written as Python's shortest round-trip repr. A failure leaves no
    partial file behind, and an OSError names ``path``.
    """
    path = Path(path)
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        os.fchmod(fd, 0o666 & ~umask())  # (mkstemp makes it private)
        with os.fdopen(fd, "w", newline="") as handle:
            write_rows(handle, header, rows)
        os.replace(tmp, path)
    except OSError as error:
        raise OSError(f"cannot write {path}: {error.strerror or error}") from None
    finally:
        if tmp is not None and Path(tmp).exists():
            Path(tmp).unlink()


def _cell(value: object) -> str:
    """A CSV cell: a number as its shortest round-trip repr, text quoted where it must be."""
    if isinstance(value, str):
        return f'"{value.replace(chr(34), chr(34) * 2)}"' if any(c in value for c in ',"\n') \
            else value
    return repr(float(value))


def write_rows(handle: TextIO, header: Sequence[str], rows: Rows) -> None:
    """Write ``header`` and ``rows`` (see :func:`write_csv`) as CSV to an open text ``handle``.

    Cells are numbers, or text (an object array's strings).
    """
    handle.write(",".join(header) + "\n")
    for block in [rows] if isinstance(rows, np.ndarray) else rows:
        handle.writelines(",".join(map(_cell, row)) + "\n"
                          for row in np.atleast_2d(block).tolist())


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
