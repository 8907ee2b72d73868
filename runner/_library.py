"""The compiled generated C and the models' specifications, by model name.

The shipped models live in ``runner/_quartercar*.so``, compiled from
``generated/`` when the package is installed; a model a user registers
(:func:`runner.register`) lives in its own library in the user cache. Each
library is loaded with ctypes, so importing needs no compiler, and carries its
manifest (``quartercar_manifest()``), so names and orders always match the
code. :data:`MODEL_INFO` maps every known model to its specification (its
manifest entry, see :mod:`derive.spec`); :func:`model_library` to its library.
"""

from __future__ import annotations

import ctypes
import importlib.machinery
import json
from pathlib import Path
from typing import Any

from derive.kernels import LANES_FIELDS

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


class _LanesStruct(ctypes.Structure):
    """ctypes mirror of ``qc_dp5_lanes`` (the field list the C header is written from)."""

    _fields_ = [(name, {"int64_t": ctypes.c_int64, "double": ctypes.c_double}.get(
        ctype, ctypes.c_void_p)) for name, ctype, _ in LANES_FIELDS]


def load(path: str | Path) -> tuple[ctypes.CDLL, dict[str, Any]]:
    """A generated library and its manifest; ImportError if it does not match this runner."""
    lib = ctypes.CDLL(str(path))
    lib.quartercar_manifest.restype = ctypes.c_char_p
    lib.quartercar_manifest.argtypes = []
    lib.quartercar_dp5_lanes_size.restype = ctypes.c_int64
    if lib.quartercar_dp5_lanes_size() != ctypes.sizeof(_LanesStruct):
        raise ImportError(f"{path} does not match derive/kernels.py: run make derive "
                          "(or reinstall)")
    for name in ("quartercar_dp5_prepare", "quartercar_dp5_finish"):
        getattr(lib, name).argtypes = [ctypes.c_void_p]
        getattr(lib, name).restype = ctypes.c_int64
    return lib, json.loads(lib.quartercar_manifest().decode())


LIB, MANIFEST = load(_library_path())

#: every known model (shipped, then registered) -> its specification
MODEL_INFO: dict[str, dict[str, Any]] = {m["name"]: m for m in MANIFEST["models"]}
_LIBRARIES: dict[str, ctypes.CDLL] = dict.fromkeys(MODEL_INFO, LIB)
#: the shipped models' names
SHIPPED: tuple[str, ...] = tuple(MODEL_INFO)

#: the quarter car's states, input and outputs (``passive`` and the laws)
STATE_NAMES: tuple[str, ...] = tuple(s["name"] for s in MODEL_INFO["passive"]["states"])
INPUT_NAMES: tuple[str, ...] = tuple(s["name"] for s in MODEL_INFO["passive"]["inputs"])
OUTPUT_NAMES: tuple[str, ...] = tuple(o["name"] for o in MODEL_INFO["passive"]["outputs"])
#: the shipped parameter catalogue: name -> entry (unit, range, default, paper)
PARAMETER_INFO: dict[str, dict[str, Any]] = {p["name"]: p for p in MANIFEST["parameters"]}


def add_library(lib: ctypes.CDLL, manifest: dict[str, Any]) -> list[str]:
    """Make the models of a loaded user library known by name; returns their names."""
    names = []
    for entry in manifest["models"]:
        MODEL_INFO[entry["name"]] = entry
        _LIBRARIES[entry["name"]] = lib
        names.append(entry["name"])
    return names


def model_info(model: object) -> dict[str, Any] | None:
    """The specification of the model named ``model``: a shipped one, one registered in this
    process, or one registered in an earlier one (loaded now from the cache's index, see
    :func:`runner.registry.load_registered`); None if no model has that name."""
    if not isinstance(model, str):
        return None
    if model not in MODEL_INFO:
        from .registry import load_registered  # (registry imports this module)

        if not load_registered(model):
            return None
    return MODEL_INFO[model]


def model_library(model: str) -> ctypes.CDLL:
    """The library that holds ``model``'s functions."""
    return _LIBRARIES[model]


def c_function(model: str, name: str, n_arrays: int = 4) -> Any:
    """``model``'s generated batched ``int name(int64_t n, ...)`` (``n_arrays`` pointers)."""
    function = getattr(model_library(model), name)
    function.argtypes = [ctypes.c_int64] + [ctypes.c_void_p] * n_arrays
    function.restype = ctypes.c_int
    return function
