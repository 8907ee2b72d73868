"""A model's generated C as a standalone folder: :func:`export_c`.

The folder holds what ``generated/`` holds, for the one model: its CasADi C
and header, the wrappers and ``quartercar.h``, the Dormand-Prince kernels and
``manifest.json`` (the model's manifest entry), rendered from the model's
definition by :func:`derive.codegen.render_sources`, as :func:`runner.register`
renders a registered model's. It compiles with the README's ``cc`` line
(section "Reusing the generated C") with the folder in place of ``generated/``.
"""

from __future__ import annotations

import errno
import os
import shutil
import tempfile
from pathlib import Path

from .compiled import check_model
from .files import umask
from .registry import definition


def export_c(model: str, folder: str | os.PathLike) -> Path:
    """Write the generated C, header and manifest of ``model`` into a new ``folder``.

    The folder is written whole or not at all: the files go into a temporary
    folder beside it, which is then renamed to ``folder``. Nothing that is
    already there is overwritten or removed.

    Parameters
    ----------
    model : str
        A shipped model (:data:`runner.MODELS`) or a registered one
        (:func:`runner.register`, in this process or an earlier one).
    folder : str or os.PathLike
        The folder to write: it must not exist, or be an empty folder. Missing
        parent folders are made.

    Returns
    -------
    pathlib.Path
        ``folder``, holding ``quartercar.h``, ``quartercar_casadi.c``,
        ``quartercar_wrappers.c``, ``manifest.json`` and the rest of a
        ``generated/`` folder for ``model``.

    Raises
    ------
    ValueError
        An unknown model, a model registered in another process (its equations
        are not cached: register it in this one), or a ``folder`` that is not a
        path, is a file or is a folder that is not empty.
    OSError
        The folder cannot be written.
    """
    check_model(model)
    if not isinstance(folder, (str, os.PathLike)):
        raise ValueError(f"folder: expected a path, got {folder!r}")
    target = Path(folder)
    _check_free(target)
    from derive.codegen import render_sources  # SymPy and CasADi: only when C is written

    sources = render_sources((definition(model),))
    target.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
    try:
        for name, text in sources.items():
            (staging / name).write_text(text)
        staging.chmod(0o777 & ~umask())  # (mkdtemp makes it private)
        try:
            os.rename(staging, target)  # (replaces an empty folder only, atomically)
        except OSError as error:
            if error.errno in (errno.EEXIST, errno.ENOTEMPTY, errno.ENOTDIR, errno.EISDIR):
                _check_free(target)  # (filled meanwhile)
            raise
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return target


def _check_free(target: Path) -> None:
    """ValueError naming ``folder`` unless ``target`` is missing or an empty folder."""
    if not os.path.lexists(target):
        return
    if target.is_symlink() or not target.is_dir():
        raise ValueError(f"folder: {target} exists and is not a folder; name a new folder")
    if any(target.iterdir()):
        raise ValueError(f"folder: {target} exists and is not empty; name a new or empty "
                         "folder (nothing in it is overwritten)")
