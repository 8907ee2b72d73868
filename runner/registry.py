"""Models that users define: derive, generate and compile once, cached by a hash.

:func:`register` takes a :class:`derive.spec.ModelDefinition` written with the
public derive API. The first time, it derives the equations, generates the C
with CasADi (the same templates as ``generated/``) and compiles it into a
shared library, in a folder of the user cache named by the SHA-256 of the
definition's content, the tool versions, the derive sources and the compiler
flags; later (in any process) the same definition loads that library at once.
The model is then known by name to every runner function and to
``runner.fmu.build``. Nothing is written inside the package.

The cache folder is ``$QUARTERCAR_CACHE``, else ``$XDG_CACHE_HOME/quartercar``,
else ``~/.cache/quartercar``.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
import sysconfig
import tempfile
from pathlib import Path

from derive import models
from derive.spec import ModelDefinition

from ._library import SHIPPED, add_library, load

#: flags of the compiled user models (those of the package's library, setup.py)
CFLAGS = ("-std=c99", "-O3", "-fno-math-errno", "-ffp-contract=off", "-fPIC", "-shared")
_LIBRARY = "model.so"

#: registered model name -> its definition
_DEFINITIONS: dict[str, ModelDefinition] = {}


def cache_root() -> Path:
    """The folder of the compiled user models (see the module docstring)."""
    if os.environ.get("QUARTERCAR_CACHE"):
        return Path(os.environ["QUARTERCAR_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "quartercar"


def _compiler() -> list[str]:
    """The C compiler command: ``$CC``, else the one Python was built with, else cc."""
    cc = os.environ.get("CC") or sysconfig.get_config_var("CC") or "cc"
    return cc.split()


def cache_key(definition: ModelDefinition) -> str:
    """SHA-256 of what the compiled model depends on: the definition, the pinned tools,
    the derive sources and templates, the compiler and its flags."""
    from derive.codegen import PINNED_TOOLS, inputs_sha256

    digest = hashlib.sha256()
    for part in (definition.fingerprint(), repr(sorted(PINNED_TOOLS.items())), inputs_sha256(),
                 " ".join(_compiler()), " ".join(CFLAGS)):
        digest.update(part.encode() + b"\0")
    return digest.hexdigest()


def definition(model: str) -> ModelDefinition:
    """The definition of a shipped or registered model."""
    if model in _DEFINITIONS:
        return _DEFINITIONS[model]
    return models.BY_NAME[model]


def _build(definition: ModelDefinition, folder: Path) -> None:
    """Generate and compile ``definition`` into ``folder`` (made whole or not at all)."""
    from derive.codegen import render_sources

    folder.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{folder.name}.", dir=folder.parent))
    try:
        sources = render_sources((definition,))
        for name, text in sources.items():
            (tmp / name).write_text(text)
        c_files = sorted(str(tmp / n) for n in sources if n.endswith(".c"))
        if shutil.which(_compiler()[0]) is None:
            raise RuntimeError(f"register: no C compiler {_compiler()[0]!r} to compile "
                               f"{definition.name!r} (set CC)")
        done = subprocess.run([*_compiler(), *CFLAGS, "-I", str(tmp), *c_files, "-lm",
                               "-o", str(tmp / _LIBRARY)], capture_output=True, text=True)
        if done.returncode:
            raise RuntimeError(f"register: compiling {definition.name!r} failed:\n"
                               f"{done.stderr[-2000:]}")
        try:
            os.rename(tmp, folder)
        except OSError:  # another process built it first: use theirs
            if not (folder / _LIBRARY).exists():
                raise
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)


def register(definition: ModelDefinition, *, progress: bool | None = None) -> str:
    """Derive, generate and compile a user model (cached by hash); returns its name.

    Parameters
    ----------
    definition : derive.spec.ModelDefinition
        The model, written with the public derive API (see ``examples/user_model.py``).
    progress : bool, optional
        Say on stderr that a model is being compiled (by default when stderr is a
        terminal).

    Returns
    -------
    str
        The model's name, usable everywhere a model name is.

    Raises
    ------
    ValueError
        Not a definition, or its name is a shipped model's or another registered
        definition's. (A definition that is wrong in itself raises when it is
        made: a body without mass, a force on an unknown body, a parameter
        without a default.)
    """
    if not isinstance(definition, ModelDefinition):
        raise ValueError(f"definition: expected a derive.spec.ModelDefinition, got "
                         f"{definition!r}")
    name = definition.name
    if name in SHIPPED:
        raise ValueError(f"definition: the name {name!r} is taken by a shipped model; "
                         "choose another")
    known = _DEFINITIONS.get(name)
    if known is not None:
        if known.fingerprint() == definition.fingerprint():
            return name
        raise ValueError(f"definition: the name {name!r} is taken by another registered "
                         "model; choose another")
    folder = cache_root() / "models" / cache_key(definition)[:32]
    if not (folder / _LIBRARY).exists():
        if progress if progress is not None else sys.stderr.isatty():
            print(f"register: compiling {name} into {folder}", file=sys.stderr)
        _build(definition, folder)
    lib, manifest = load(folder / _LIBRARY)
    (entry,) = manifest["models"]
    if entry["fingerprint"] != definition.fingerprint():
        raise RuntimeError(f"register: {folder} holds another model; remove it")
    add_library(lib, manifest)
    _DEFINITIONS[name] = definition
    return name

