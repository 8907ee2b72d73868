"""The report's output folder: written only where nothing else is lost, and swapped in whole.

A report folder carries a marker file of its own (:data:`MARKER`) that lists
every file the report wrote. :func:`check_target` accepts a target that is
missing, an empty folder, or such a report holding nothing but its listed
files; anything else is a ValueError before any work is done. The report is
built in a staging folder beside the target (``.NAME.building.PID.*``) and
then put in place: renamed to a missing target, moved into an empty one, or
exchanged atomically with a previous report (``renameat2(RENAME_EXCHANGE)``
on Linux; elsewhere two renames, the previous report kept as
``.NAME.old.PID`` in between). The previous report is then removed file by
file, only what its marker lists. Leftovers of a run that was killed are
cleaned at the next run (a staging folder) or put back (a previous report
whose target is missing). Folders and files follow the umask.
"""

from __future__ import annotations

import contextlib
import ctypes
import json
import os
import re
import shutil
import stat
import tempfile
from pathlib import Path

from ..files import umask

#: the marker file of a report folder: JSON {"report": "quartercar", "files": [...]}
MARKER = ".quartercar-report"
_KIND = "quartercar"
_RENAME_EXCHANGE = 2  # linux/fs.h


def _listed(folder: Path) -> set[str] | None:
    """The files the marker of ``folder`` lists (relative paths), or None if it has none."""
    try:
        data = json.loads((folder / MARKER).read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("report") != _KIND:
        return None
    files = data.get("files", [])
    return {str(f) for f in files} if isinstance(files, list) else None


def _contents(folder: Path) -> tuple[set[str], set[str]]:
    """The files and the folders below ``folder``, as paths relative to it."""
    files, folders = set(), set()
    for root, dirs, names in os.walk(folder):
        base = Path(root).relative_to(folder)
        folders.update((base / d).as_posix() for d in dirs)
        files.update((base / n).as_posix() for n in names)
    return files, folders


def _is_report(folder: Path) -> bool:
    """True when ``folder`` holds a report's listed files and folders, and nothing else."""
    listed = _listed(folder)
    if listed is None:
        return False
    files, folders = _contents(folder)
    parents = {p.as_posix() for f in listed for p in Path(f).parents if p != Path(".")}
    return files <= listed | {MARKER} and folders <= parents


def check_target(target: Path) -> None:
    """Refuse (ValueError) a target the report must not write: a file or a link, a folder
    that holds anything but a previous report, a read-only one."""
    if target.is_symlink():
        raise ValueError(f"{target} is a symbolic link; choose a new or empty folder")
    if target.exists() and not target.is_dir():
        raise ValueError(f"{target} is a file, not a folder; choose a new or empty folder")
    if target.is_dir():
        if any(target.iterdir()) and not _is_report(target):
            raise ValueError(f"{target} holds files that are not a report; choose a new or "
                             "empty folder")
        if not target.stat().st_mode & stat.S_IWUSR or not os.access(target, os.W_OK):
            raise ValueError(f"{target} is read-only; choose a new or empty folder")
    parent = _existing_parent(target)
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ValueError(f"{parent} is not writable: the report cannot be written in it")


def _existing_parent(target: Path) -> Path:
    parent = target.parent
    while not parent.exists():
        parent = parent.parent
    return parent


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return pid > 0
    return True


def _leftovers(target: Path, kind: str) -> list[tuple[Path, int]]:
    """This target's ``.NAME.<kind>.PID...`` folders beside it, with their PID."""
    pattern = re.compile(rf"\.{re.escape(target.name)}\.{kind}\.(\d+)(\..*)?")
    found = []
    if target.parent.is_dir():
        for path in target.parent.iterdir():
            match = pattern.fullmatch(path.name)
            if match and path.is_dir() and not path.is_symlink():
                found.append((path, int(match.group(1))))
    return found


def _restore_interrupted(target: Path) -> None:
    """Put back a previous report that a killed run left as ``.NAME.old.PID`` while the
    target is missing; remove the staging folders of runs that are no longer alive."""
    for path, pid in _leftovers(target, "old"):
        if _pid_alive(pid):  # (this process's own too: a build still going on)
            continue
        if not target.exists() and _is_report(path):
            path.rename(target)
        elif _is_report(path):
            _remove_report(path)
    for path, pid in _leftovers(target, "building"):
        if not _pid_alive(pid) and _listed(path) is not None:
            shutil.rmtree(path, ignore_errors=True)


def _write_marker(folder: Path, files: list[str]) -> None:
    (folder / MARKER).write_text(json.dumps({"report": _KIND, "files": files}, indent=1) + "\n")


def stage(target: Path) -> Path:
    """A new staging folder beside ``target``, marked as the report's, once the leftovers
    of killed runs are cleaned and ``target`` passed :func:`check_target`."""
    _restore_interrupted(target)
    check_target(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(dir=target.parent,
                                 prefix=f".{target.name}.building.{os.getpid()}."))
    work.chmod(0o777 & ~umask())
    _write_marker(work, [])
    return work


def _set_permissions(folder: Path) -> None:
    """Folders and files as the umask makes them (mkdtemp and mkstemp make them private)."""
    mask = umask()
    for root, dirs, names in os.walk(folder):
        Path(root).chmod(0o777 & ~mask)
        for d in dirs:
            (Path(root) / d).chmod(0o777 & ~mask)
        for n in names:
            (Path(root) / n).chmod(0o666 & ~mask)


def _exchange(a: Path, b: Path) -> bool:
    """Swap ``a`` and ``b`` atomically (Linux renameat2); False where it is not available."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    renameat2.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p,
                          ctypes.c_uint]
    at_cwd = -100
    done = renameat2(at_cwd, os.fsencode(a), at_cwd, os.fsencode(b), _RENAME_EXCHANGE)
    return done == 0


def _remove_report(folder: Path) -> None:
    """Remove a report's listed files, then its folders where they are empty."""
    for name in [*sorted(_listed(folder) or ()), MARKER]:
        (folder / name).unlink(missing_ok=True)
    for root, _, _ in sorted(os.walk(folder), key=lambda entry: -len(entry[0])):
        with contextlib.suppress(OSError):  # not empty: what is left is not the report's
            Path(root).rmdir()


def commit(work: Path, target: Path) -> None:
    """Put the staged report in place of ``target`` (see the module docstring)."""
    files, _ = _contents(work)
    _write_marker(work, sorted(files - {MARKER}))
    _set_permissions(work)
    if not target.exists():
        work.rename(target)
    elif not any(target.iterdir()):  # an empty folder of the user's: fill it
        for path in sorted(work.iterdir(), key=lambda p: p.name != MARKER):
            path.rename(target / path.name)
        work.rmdir()
    elif _exchange(work, target):
        _remove_report(work)  # now the previous report
    else:
        old = target.with_name(f".{target.name}.old.{os.getpid()}")
        target.rename(old)
        work.rename(target)
        _remove_report(old)


def discard(work: Path) -> None:
    """Remove a staging folder (the run failed)."""
    shutil.rmtree(work, ignore_errors=True)
