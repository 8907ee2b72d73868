"""Files the project writes: CSV written to a path the way the path asks (a regular file
replaced atomically, keeping its mode; a device, a FIFO or a process's stream written in
place), with the permissions the umask gives a new file."""

from __future__ import annotations

import os
import stat
import tempfile
from collections.abc import Callable, Iterable, Iterator, Sequence
from pathlib import Path
from typing import TextIO

import numpy as np

Rows = np.ndarray | Iterable[np.ndarray]

#: rows of a block of :func:`column_blocks` (what memory holds as Python objects at once)
_BLOCK_ROWS = 65536
#: links followed at most (as the kernel's ELOOP limit)
_MAX_LINKS = 40


def write_csv(path: str | os.PathLike, header: Sequence[str], rows: Rows) -> None:
    """Write ``rows`` with ``header`` to ``path`` (see :func:`write_text`).

    ``rows`` is an array (n, len(header)), or an iterable of such blocks
    written one after the other (so that memory holds one block); cells as
    :func:`write_rows` writes them.
    """
    write_text(path, lambda handle: write_rows(handle, header, rows))


def write_text(path: str | os.PathLike, write: Callable[[TextIO], object]) -> None:
    """Write a text file to ``path``: ``write(handle)`` writes its content.

    A link is followed, not replaced. A regular file (or a new one) is
    written atomically: a temporary file beside it, then a rename; an
    existing file keeps its mode, a new one has the umask's. Anything else
    (a character device such as ``/dev/null``, a FIFO, a socket, or a
    process's stream such as ``/dev/stdout``) is opened and written in place,
    at its end, never replaced. A failure leaves no partial regular file
    behind, and an OSError names ``path``.
    """
    tmp = None
    try:
        target, in_place = _destination(Path(path))
        if in_place:
            with open(os.open(target, os.O_WRONLY | os.O_APPEND), "w", newline="") as handle:
                write(handle)
            return
        try:
            mode = stat.S_IMODE(target.stat().st_mode)
        except FileNotFoundError:
            mode = 0o666 & ~umask()
        fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
        os.fchmod(fd, mode)  # (mkstemp makes it private)
        with os.fdopen(fd, "w", newline="") as handle:
            write(handle)
        os.replace(tmp, target)
    except OSError as error:
        raise OSError(f"cannot write {path}: {error.strerror or error}") from None
    finally:
        if tmp is not None and os.path.lexists(tmp):
            os.unlink(tmp)


def _destination(path: Path) -> tuple[Path, bool]:
    """Where writing ``path`` goes, following its links, and whether it is written in place
    (anything but a regular file, or a link of /proc such as /dev/stdout's)."""
    for _ in range(_MAX_LINKS):
        if not path.is_symlink():
            break
        folder = Path(os.path.realpath(path.parent))
        if folder == Path("/proc") or Path("/proc") in folder.parents:
            return path, True  # a process's descriptor: its target is no path to replace
        path = folder / os.readlink(path)
    else:
        raise OSError(f"more than {_MAX_LINKS} links")
    try:
        mode = path.stat().st_mode
    except FileNotFoundError:
        return Path(os.path.realpath(path.parent)) / path.name, False
    if stat.S_ISDIR(mode):
        raise IsADirectoryError(f"{path} is a folder")
    if not stat.S_ISREG(mode):
        return path, True
    return Path(os.path.realpath(path.parent)) / path.name, False


def _cell(value: object) -> str:
    """A CSV cell as the value is: a boolean ``True`` or ``False``, an integer its digits, a
    float its shortest round-trip repr (``-0.0`` as ``0.0``), text quoted where it must be."""
    if isinstance(value, str):
        return f'"{value.replace(chr(34), chr(34) * 2)}"' if any(c in value for c in ',"\n') \
            else value
    if isinstance(value, bool | np.bool_):
        return str(bool(value))
    if isinstance(value, int | np.integer):
        return str(int(value))
    return repr(float(value) + 0.0)  # (+ 0.0: no negative zero)


def write_rows(handle: TextIO, header: Sequence[str], rows: Rows) -> None:
    """Write ``header`` and ``rows`` (see :func:`write_csv`) as CSV to an open text ``handle``.

    Cells are numbers, booleans, or text (an object array's items; see
    :func:`column_blocks` for columns of several types).
    """
    handle.write(",".join(header) + "\n")
    for block in [rows] if isinstance(rows, np.ndarray) else rows:
        handle.writelines(",".join(map(_cell, row)) + "\n"
                          for row in np.atleast_2d(block).tolist())


def column_blocks(columns: Sequence[np.ndarray]) -> Iterator[np.ndarray]:
    """The rows of ``columns`` (1-D arrays of one length), in blocks for :func:`write_csv`,
    each column keeping its type: integers and booleans are written as such, not as floats."""
    n = len(columns[0]) if columns else 0
    for first in range(0, n, _BLOCK_ROWS):
        last = min(first + _BLOCK_ROWS, n)
        block = np.empty((last - first, len(columns)), dtype=object)
        for j, column in enumerate(columns):
            block[:, j] = np.asarray(column)[first:last].tolist()
        yield block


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
