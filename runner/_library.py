"""The compiled generated C (built at install time) and its manifest.

The shared library ``runner/_quartercar*.so`` is compiled from ``generated/``
when the package is installed; it is loaded with ctypes, so importing needs
no compiler. Its manifest is read from the library itself
(``quartercar_manifest()``), so names and orders always match the code.
"""

from __future__ import annotations

import ctypes
import importlib.machinery
import json
from pathlib import Path
from typing import Any

#: Status codes of the generated ``*_eval``/``*_batch`` functions (quartercar.h).
STATUS_NONFINITE = {2: "x", 3: "u", 4: "p"}


def _library_path() -> Path:
    here = Path(__file__).resolve().parent
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        path = here / f"_quartercar{suffix}"
        if path.exists():
            return path
    raise ImportError(
        f"the compiled quarter-car library is missing from {here}: "
        "install the package (make venv, or pip install -e .) to compile generated/"
    )


LIB = ctypes.CDLL(str(_library_path()))
LIB.quartercar_manifest.restype = ctypes.c_char_p
LIB.quartercar_manifest.argtypes = []
MANIFEST: dict[str, Any] = json.loads(LIB.quartercar_manifest().decode())

MODEL_INFO: dict[str, dict[str, Any]] = {m["name"]: m for m in MANIFEST["models"]}
STATE_NAMES: tuple[str, ...] = tuple(s["name"] for s in MANIFEST["states"])
INPUT_NAMES: tuple[str, ...] = tuple(s["name"] for s in MANIFEST["inputs"])
OUTPUT_NAMES: tuple[str, ...] = tuple(o["name"] for o in MANIFEST["outputs"])
PARAMETER_INFO: dict[str, dict[str, Any]] = {p["name"]: p for p in MANIFEST["parameters"]}


def c_function(name: str, n_arrays: int = 4) -> Any:
    """The generated batched ``int name(int64_t n, x, u, p, out)`` (``n_arrays`` pointers)."""
    function = getattr(LIB, name)
    function.argtypes = [ctypes.c_int64] + [ctypes.c_void_p] * n_arrays
    function.restype = ctypes.c_int
    return function
