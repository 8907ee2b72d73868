"""Plots of results, with matplotlib: the one plotting code path of ``Solution.plot``,
``SweepResult.plot``, the report's figures and the gallery.

Every axis is labelled with its quantity and unit (:mod:`runner.units`).
Results drawn on one axes, one call after the other, are told apart: each
line is labelled with its model (and its road, where the roads differ), and
the title names them all.
matplotlib is imported when a plot is asked for, not with ``import runner``.
"""

from __future__ import annotations

import weakref
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .roads import Road
from .units import label, unit

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from .results import Solution, SweepResult


@dataclass(frozen=True)
class _Drawn:
    """What one plot call drew on an axes: whose result, and its lines with their labels."""

    kind: str  # "solution" or "sweep"
    model: str
    road: str
    quantities: tuple[str, ...]
    x: str  # the quantity on the x axis
    lines: tuple[tuple[Any, str], ...]  # (line, what it shows)


#: what each axes shows, call by call (so that overlays are labelled by model)
_DRAWN: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _overlay(ax: Axes, drawn: _Drawn) -> list[_Drawn]:
    """Record ``drawn`` on ``ax`` and label the lines of every result drawn there: by what
    tells the results apart (their model, their road) and what each line shows. Returns
    the results drawn on ``ax`` of the same kind, in order, and shows a legend when they
    have more than one line."""
    entries = [d for d in _DRAWN.get(ax, []) if d.kind == drawn.kind
               and all(line.axes is ax for line, _ in d.lines)] + [drawn]
    _DRAWN[ax] = entries
    models = {d.model for d in entries}
    roads = {d.road for d in entries}
    quantities = {q for d in entries for q in d.quantities}
    for d in entries:
        who = " on ".join(part for part, differ in ((d.model, len(models) > 1),
                                                     (d.road, len(roads) > 1)) if differ)
        for line, shows in d.lines:
            shows = shows if drawn.kind == "solution" or len(quantities) > 1 else ""
            line.set_label(f"{who}: {shows}" if who and shows else who or shows)
    if sum(len(d.lines) for d in entries) > 1:
        ax.legend()
    return entries


def _whose(entries: list[_Drawn], roads: bool) -> str:
    """``a, b on road`` (``roads``) or ``a, b``; each with its road where the roads differ."""
    pairs = dict.fromkeys((d.model, d.road) for d in entries)
    if len({road for _, road in pairs}) > 1:
        return "; ".join(f"{model} on {road}" for model, road in pairs)
    models = ", ".join(dict.fromkeys(model for model, _ in pairs))
    return f"{models} on {entries[0].road}" if roads else models


def _axes(ax: Axes | None) -> Axes:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    return plt.subplots(figsize=(6.4, 3.6), layout="constrained")[1]


def _shared_label(names: Sequence[str], road: Road | None = None) -> str:
    """``a, b [unit]`` when the quantities share a unit, else each with its own."""
    units = {unit(n, road) for n in names}
    if len(units) == 1 and units != {""}:
        return f"{', '.join(names)} [{units.pop()}]"
    return ", ".join(label(n, road) for n in names)


def time_history(ax: Axes, t: np.ndarray, values: np.ndarray, name: str, **style: Any) -> Any:
    """Plot ``values`` (n,) of the quantity ``name`` against ``t`` (n,) [s] on ``ax``.

    Returns the line; the axes are labelled ``time t [s]`` and ``name [unit]``.
    """
    (line,) = ax.plot(t, values, **style)
    ax.set_xlabel("time t [s]")
    if not ax.get_ylabel():
        ax.set_ylabel(label(name))
    ax.grid(alpha=0.3)
    return line


def metric_line(ax: Axes, x: np.ndarray, values: np.ndarray, x_name: str, metric: str,
                road: Road | None = None, **style: Any) -> Any:
    """Plot a metric's ``values`` against a grid name's values ``x`` on ``ax``; returns the
    line. The axes are labelled with both quantities and units."""
    (line,) = ax.plot(x, values, **style)
    ax.set_xlabel(label(x_name, road))
    ax.set_ylabel(label(metric))
    ax.grid(alpha=0.3)
    return line


def metric_map(ax: Axes, x: np.ndarray, y: np.ndarray, values: np.ndarray, x_name: str,
               y_name: str, metric: str, road: Road | None = None) -> Any:
    """A heat map of ``values`` (len(x), len(y)) over two grid names, with a colorbar
    labelled with the metric and its unit; returns the mesh."""
    mesh = ax.pcolormesh(x, y, np.asarray(values).T, shading="auto")
    ax.figure.colorbar(mesh, ax=ax, label=label(metric))
    ax.set_xlabel(label(x_name, road))
    ax.set_ylabel(label(y_name, road))
    return mesh


def plot_solution(sol: Solution, names: Sequence[str] = ("xs", "xu"),
                  ax: Axes | None = None) -> Axes:
    """Time histories of states or outputs of a solution (see :meth:`Solution.plot`)."""
    ax = _axes(ax)
    lines = tuple((time_history(ax, sol.t, sol[name], name), name) for name in names)
    entries = _overlay(ax, _Drawn("solution", sol.model, repr(sol.road), tuple(names), "t",
                                  lines))
    ax.set_ylabel(_shared_label(list(dict.fromkeys(n for d in entries for n in d.quantities))))
    ax.set_title(_whose(entries, roads=True), fontsize=9)
    return ax


def plot_sweep(res: SweepResult, metric: str, x: str | None = None, y: str | None = None,
               ax: Axes | None = None) -> Axes:
    """A metric over one grid name (a line) or two (a heat map): see :meth:`SweepResult.plot`."""
    names = res.grid_names
    x = x or names[0]
    if y is None and len(names) > 1 and x == names[0]:
        y = names[1]
    for name in (x, y):
        if name is not None and name not in names:
            raise ValueError(f"x, y: expected grid names among {', '.join(names)}, "
                             f"got {name!r}")
    others = [n for n in names if n not in (x, y) and len(res.axes[n]) > 1]
    if others:
        raise ValueError(f"x, y: the grid name {others[0]!r} has {len(res.axes[others[0]])} "
                         "values; plot over it too, or sweep one value of it")
    ax = _axes(ax)
    values = res.grid(metric)
    order = [names.index(n) for n in (x, y) if n is not None]
    values = np.transpose(values, order + [i for i in range(len(names)) if i not in order])
    values = values.reshape(values.shape[:len(order)])
    if y is not None:
        metric_map(ax, res.axes[x], res.axes[y], values, x, y, metric, res.road)
        ax.set_title(f"{metric} of {res.model}", fontsize=9)
        return ax
    line = metric_line(ax, res.axes[x], values, x, metric, res.road, marker="o", ms=3)
    entries = _overlay(ax, _Drawn("sweep", res.model, repr(res.road), (metric,), x,
                                  ((line, metric),)))
    metrics = list(dict.fromkeys(m for d in entries for m in d.quantities))
    ax.set_xlabel(_shared_label(list(dict.fromkeys(d.x for d in entries)), res.road))
    ax.set_ylabel(_shared_label(metrics))
    ax.set_title(f"{', '.join(metrics)} of {_whose(entries, roads=False)}", fontsize=9)
    return ax
