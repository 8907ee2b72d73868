"""The report's output folder: written only where nothing else is lost, and swapped in whole.

A report folder carries a marker file of its own (:data:`MARKER`) that lists
every file the report wrote. The marker only recognises a previous report; it
never decides what is deleted. :func:`check_target` accepts a target that is
missing, an empty folder, or a previous report: a real folder holding nothing
but the regular files its marker lists, each by a plain name (a file name, or
one inside the report's own sub-folders :data:`SUBFOLDERS`), and no link or
other kind of file; anything else is a ValueError before any work is done.

The report is built in a staging folder beside the target
(``.NAME.building.PID.*``) and then put in place: renamed to a missing target,
its entries moved into an empty one (never over a name that appeared
meanwhile), or exchanged atomically with a previous report
(``renameat2(RENAME_EXCHANGE)`` on Linux; elsewhere two renames, the previous
report kept as ``.NAME.old.PID`` in between). The target is checked again
just before, and the previous report once more after the exchange: if a file
appeared in it during the build, the previous report is put back as it was,
the new one removed, and the run refused (ValueError). Then the previous
report, staged aside by the exchange, is removed as a whole: the tree this
program moved there, not names read from disk. Leftovers of a run that was
killed are cleaned at the next run (a staging folder) or put back (a previous
report whose target is missing). Folders and files follow the umask.
"""

from __future__ import annotations

import ctypes
import errno
import json
import os
import re
import shutil
import stat
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from ..files import umask

#: the marker file of a report folder: JSON {"report": "quartercar", "files": [...]}
MARKER = ".quartercar-report"
#: the report's own sub-folders (its files are top-level or in one of these)
SUBFOLDERS = frozenset({"data", "figures"})
_KIND = "quartercar"
_RENAME_NOREPLACE, _RENAME_EXCHANGE = 1, 2  # linux/fs.h


@dataclass
class _Tree:
    """What is below a folder, as paths relative to it; links are not followed."""

    files: set[str] = field(default_factory=set)
    folders: set[str] = field(default_factory=set)
    links: list[str] = field(default_factory=list)
    others: list[str] = field(default_factory=list)  # FIFOs, sockets, devices


def _scan(folder: Path) -> _Tree:
    tree = _Tree()

    def walk(path: str, base: str) -> None:
        with os.scandir(path) as entries:
            for entry in entries:
                name = base + entry.name
                if entry.is_symlink():
                    tree.links.append(name)
                elif entry.is_dir(follow_symlinks=False):
                    tree.folders.add(name)
                    walk(entry.path, name + "/")
                elif entry.is_file(follow_symlinks=False):
                    tree.files.add(name)
                else:
                    tree.others.append(name)

    walk(os.fspath(folder), "")
    return tree


def _plain(name: str) -> bool:
    """True for a file name of the report: ``NAME`` or ``SUBFOLDER/NAME``, no ``..``."""
    if "\\" in name or "\0" in name:
        return False
    parts = name.split("/")
    if len(parts) > 2 or (len(parts) == 2 and parts[0] not in SUBFOLDERS):
        return False
    return all(part not in ("", ".", "..") for part in parts)


def _listed(folder: Path) -> set[str] | None:
    """The names the marker of ``folder`` lists (not yet checked), or None if it has no
    marker of ours."""
    try:
        data = json.loads((folder / MARKER).read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("report") != _KIND:
        return None
    files = data.get("files", [])
    if not isinstance(files, list) or not all(isinstance(f, str) for f in files):
        return None
    return set(files)


def _problem(folder: Path, *, staging: bool = False) -> str | None:
    """Why ``folder`` is not a report that may be replaced, or None when it is one.

    With ``staging``, a staging folder of a killed run: its files need not be listed,
    but they must be plain names of the report's.
    """
    listed = _listed(folder)
    if listed is None:
        return "holds files that are not a report"
    bad = min((name for name in listed if not _plain(name)), default=None)
    if bad is not None:
        return f"has a marker ({MARKER}) that lists {bad!r}, not a file name of a report"
    tree = _scan(folder)
    if tree.links:
        return f"holds a symbolic link ({min(tree.links)})"
    if tree.others:
        return f"holds {min(tree.others)}, which is not a regular file"
    unknown = sorted(name for name in tree.files - {MARKER}
                     if not _plain(name) or not (staging or name in listed))
    folders = SUBFOLDERS if staging else {name.split("/")[0] for name in listed if "/" in name}
    unknown += sorted(f"{name}/" for name in tree.folders - folders)
    if unknown:
        return f"holds files that are not a report ({unknown[0]})"
    return None


def _target_problem(target: Path) -> str | None:
    """Why the report must not be put at ``target``, or None (missing, empty, a report)."""
    if target.is_symlink():
        return "is a symbolic link"
    if not target.exists():
        return None
    if not target.is_dir():
        return "is a file, not a folder"
    if any(target.iterdir()):
        return _problem(target)
    return None


def check_target(target: Path) -> None:
    """Refuse (ValueError) a target the report must not write: a file or a link, a folder
    that holds anything but a previous report, a read-only one."""
    problem = _target_problem(target)
    if problem is not None:
        raise ValueError(f"{target} {problem}; choose a new or empty folder")
    if target.is_dir() and (not target.stat().st_mode & stat.S_IWUSR
                            or not os.access(target, os.W_OK)):
        raise ValueError(f"{target} is read-only; choose a new or empty folder")
    parent = _existing_parent(target)
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ValueError(f"{parent} is not writable: the report cannot be written in it")


def _changed(target: Path, problem: str) -> ValueError:
    """The refusal of a target that changed while the report was built."""
    return ValueError(f"{target} {problem}, since the report's build began: it is left as "
                      "it was, and the new report was not put in place")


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
    target is missing; remove the staging folders of runs that are no longer alive. Only
    folders that are a report (or a staging folder), with no link in them, are touched."""
    for path, pid in _leftovers(target, "old"):
        if _pid_alive(pid) or _problem(path) is not None:  # (a build still going on)
            continue
        try:
            _rename_new(path, target)
        except FileExistsError:
            shutil.rmtree(path)
    for path, pid in _leftovers(target, "building"):
        if not _pid_alive(pid) and _problem(path, staging=True) is None:
            shutil.rmtree(path)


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


def _renameat2(a: Path, b: Path, flags: int) -> bool:
    """Linux's renameat2 of ``a`` to ``b``; False where it is not available (another
    system, or a file system without ``flags``), an OSError where it fails."""
    try:
        renameat2 = ctypes.CDLL(None, use_errno=True).renameat2
    except (OSError, AttributeError):
        return False
    renameat2.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p,
                          ctypes.c_uint]
    at_cwd = -100
    if renameat2(at_cwd, os.fsencode(a), at_cwd, os.fsencode(b), flags) == 0:
        return True
    code = ctypes.get_errno()
    if code in (errno.ENOSYS, errno.EINVAL):
        return False
    raise OSError(code, os.strerror(code), os.fspath(a), None, os.fspath(b))


def _exchange(a: Path, b: Path) -> bool:
    """Swap ``a`` and ``b`` atomically; False where it is not available."""
    return _renameat2(a, b, _RENAME_EXCHANGE)


def _rename_new(a: Path, b: Path) -> None:
    """Rename ``a`` to ``b``, never over something at ``b`` (FileExistsError)."""
    if _renameat2(a, b, _RENAME_NOREPLACE):
        return
    if os.path.lexists(b):  # (where renameat2 is missing: checked, then renamed)
        raise FileExistsError(errno.EEXIST, os.strerror(errno.EEXIST), os.fspath(b))
    a.rename(b)


def _fill(work: Path, target: Path) -> None:
    """Move the staged report's entries into the empty folder ``target``, the marker first;
    if a name appeared in it meanwhile, move them back and refuse."""
    moved = []
    for name in sorted((p.name for p in work.iterdir()), key=lambda n: n != MARKER):
        try:
            _rename_new(work / name, target / name)
        except FileExistsError:
            for back in reversed(moved):
                _rename_new(target / back, work / back)
            raise _changed(target, f"holds {name}") from None
        moved.append(name)
    work.rmdir()


def _swap(work: Path, target: Path) -> None:
    """Exchange the staged report with the previous one at ``target``, then remove the
    previous report, now staged aside; put it back and refuse if it holds anything else."""
    if _exchange(work, target):
        old = work
    else:
        old = target.with_name(f".{target.name}.old.{os.getpid()}")
        target.rename(old)
        work.rename(target)
    try:
        problem = _problem(old)
    except OSError as error:
        problem = f"cannot be read ({error.strerror or error})"
    if problem is not None:  # (a file written in the moment between the check and the swap)
        if old != work:
            target.rename(work)
            old.rename(target)
        else:
            _exchange(work, target)
        raise _changed(target, problem)
    shutil.rmtree(old)


def commit(work: Path, target: Path) -> None:
    """Put the staged report in place of ``target`` (see the module docstring)."""
    _write_marker(work, sorted(_scan(work).files - {MARKER}))
    _set_permissions(work)
    try:
        _rename_new(work, target)
        return
    except FileExistsError:
        pass  # a folder, empty or a previous report: checked again first
    problem = _target_problem(target)
    if problem is not None:
        raise _changed(target, problem)
    if any(target.iterdir()):
        _swap(work, target)
    else:  # an empty folder of the user's: fill it
        _fill(work, target)


def discard(work: Path) -> None:
    """Remove a staging folder (the run failed)."""
    shutil.rmtree(work, ignore_errors=True)
