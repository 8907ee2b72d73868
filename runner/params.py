"""Model parameters: merging overrides over the paper values, and validation.

Ranges and units come from the manifest of the compiled library (the
parameter catalogue of ``derive/parameters.py``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from ._library import PARAMETER_INFO
from .compiled import check_model

PAPER_PARAMS: dict[str, float] = {n: p["paper_value"] for n, p in PARAMETER_INFO.items()}


def range_text(info: dict) -> str:
    """The range of a manifest parameter entry as text: ``(0, inf)``, ``[0, 1]``."""
    low = "[" if info["minimum_inclusive"] else "("
    high = "inf)" if info["maximum"] is None else f"{info['maximum']:g}]"
    return f"{low}{info['minimum']:g}, {high}"


def check_value(name: str, value: object) -> np.ndarray:
    """``value`` (a number or an array) as floats, checked against the range of ``name``."""
    info = PARAMETER_INFO[name]
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a number, got {value!r}") from None
    low, high = info["minimum"], info["maximum"]
    high = math.inf if high is None else high
    ok = np.isfinite(array) & (array <= high)
    ok &= (array >= low) if info["minimum_inclusive"] else (array > low)
    if not np.all(ok):
        bad = array[~ok] if array.ndim else array
        shown = float(np.ravel(bad)[0])
        raise ValueError(
            f"{name}: expected a finite value in {range_text(info)} "
            f"[{info['unit']}], got {shown:g}"
        )
    return array


def merged(params: Mapping[str, object] | None) -> dict[str, object]:
    """``params`` over :data:`PAPER_PARAMS`, every value checked; unknown names refused."""
    if params is None:
        return dict(PAPER_PARAMS)
    if not isinstance(params, Mapping):
        raise ValueError(f"params: expected a dict of parameter values, got {params!r}")
    names = [name for name in params if not isinstance(name, str)]
    if names:
        raise ValueError(f"params: expected parameter names (str), got {names[0]!r}")
    unknown = sorted(set(params) - set(PAPER_PARAMS))
    if unknown:
        raise ValueError(
            f"params: unknown parameter {', '.join(map(repr, unknown))}; "
            f"expected names among {', '.join(PAPER_PARAMS)}"
        )
    out: dict[str, object] = dict(PAPER_PARAMS)
    for name, value in params.items():
        checked = check_value(name, value)
        out[name] = float(checked) if checked.ndim == 0 else checked
    if np.any(np.asarray(out["cmin"]) > np.asarray(out["cmax"])):
        raise ValueError(
            f"cmin, cmax: expected cmin <= cmax [N s/m], got cmin = {np.max(out['cmin']):g} "
            f"and cmax = {np.min(out['cmax']):g}"
        )
    return out


def parameter_matrix(model: str, values: Mapping[str, object], n_lanes: int) -> np.ndarray:
    """The ``p`` argument of ``model`` for ``n_lanes`` lanes: shape (L, n_params), C order.

    A value is a number, or an array of one value per lane (ValueError otherwise).
    """
    names = check_model(model)["parameters"]
    columns = []
    for name in names:
        value = np.asarray(values[name], dtype=float)
        if value.ndim > 1 or value.size not in (1, n_lanes):
            lanes = "a number" if n_lanes == 1 else f"a number or {n_lanes} values, one a lane"
            raise ValueError(f"{name}: expected {lanes}, got {value.size} values "
                             f"(a sweep varies a parameter through its grid)")
        columns.append(np.broadcast_to(value.reshape(-1), (n_lanes,)))
    return np.ascontiguousarray(np.column_stack(columns))
