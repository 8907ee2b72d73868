"""The report's design section: optimal dampers and gains, Pareto fronts, the LQR bound.

On ISO 8608 class C at 20 m/s (the trade-off study's road):

* the comfort-optimal passive Cs and sky-hook (Csky, alpha) under an RMS
  suspension-travel limit, from the exact stationary metrics
  (:func:`runner.optimize`);
* the optimal gain of each semi-active law under the same limit, in the time
  domain on one realisation of the road (common random numbers);
* the Pareto fronts of comfort (RMS body acceleration) against road holding
  (RMS dynamic tyre load) of each family (:func:`runner.pareto`), and the
  LQR-optimal active suspension's frontier (:func:`runner.active_bound`),
  which none can beat; and where the paper's choices sit.

The fronts use the unweighted body acceleration: that is what the LQR bound
minimises, so that it is a bound in the figure's own metrics. The bound covers
every suspension whose force acts between the masses (passive, semi-active,
active); the ideal sky-hook's damper pushes against the sky, so it is outside
that class and its front can dip below the bound.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np

from ..active import active_bound
from ..design import non_dominated, optimize, pareto
from ..roads import ISO8608
from ..stationary import stationary_metrics

#: (label, model, bounds) of the semi-active laws' designs, in the time domain
SEMI_ACTIVE = (
    ("on-off sky-hook", "skyhook_onoff", {"cmax": (1000.0, 10000.0)}),
    ("clipped sky-hook", "skyhook_clipped", {"Csky": (500.0, 10000.0)}),
    ("ground-hook", "groundhook", {"Cgnd": (500.0, 10000.0)}),
    ("hybrid", "hybrid", {"alpha": (0.0, 1.0)}),
)
#: the paper's choices (label, model, params)
PAPER_CHOICES = (
    ("paper: passive Cs = 1500", "passive", {"Cs": 1500.0}),
    ("paper: sky-hook Csky = 1500, alpha = 0.5", "skyhook", {"Csky": 1500.0, "alpha": 0.5}),
    ("paper: sky-hook Csky = 10000, alpha = 0.5", "skyhook", {"Csky": 10000.0, "alpha": 0.5}),
)
COMFORT, HOLDING, TRAVEL = "rms_body_acc", "rms_dynamic_tire_load", "rms_deflection"
#: the LQR bound of the figure: a negligible weight on the deflection (the frontier of
#: comfort against road holding whatever the travel), the tyre weights it spans
LQR_DEFLECTION_WEIGHT, LQR_TIRE_WEIGHTS = 1e-2, (1e-1, 1e9)
#: the LQR front's label (the figure's legend, pareto.csv): a bound of the suspensions whose
#: force acts between the masses only (the ideal sky-hook's front can cross below it)
BOUND = "LQR active: the bound of suspensions whose force acts between the masses"
#: the columns of optimal_designs.csv beside the model and the values
DESIGN_METRICS = ("rms_body_acc_wk", COMFORT, TRAVEL, HOLDING)


@dataclass(frozen=True)
class DesignConfig:
    """Settings of the design study (the defaults are the report's)."""

    road_class: str = "C"
    speed: float = 20.0  # m/s
    length: float = 400.0  # m of the time-domain road: 20 s
    travel_limit: float = 0.012  # m, RMS suspension deflection
    front_points: int = 17  # per parameter, of the Pareto fronts
    lqr_points: int = 60  # tyre-deflection weights of the LQR bound

    @classmethod
    def quick(cls) -> DesignConfig:
        """Small grids and a short road, for tests."""
        return cls(length=100.0, front_points=5, lqr_points=15)


@dataclass
class DesignStudy:
    """The design section's numbers: optimal designs (rows), fronts by family (label ->
    {"x": comfort, "y": road holding, "values": the designs' parameters}), the paper's
    choices (label -> (x, y))."""

    config: DesignConfig
    road: str
    designs: list[dict]
    fronts: dict[str, dict]
    paper: dict[str, tuple[float, float]]


def _row(label: str, model: str, domain: str, result: object) -> dict:
    return {"label": label, "model": model, "domain": domain, "x": result.x,
            "metrics": {k: result.metrics[k] for k in DESIGN_METRICS},
            "nsim": result.nsim, "success": result.success}


def _fixed(params: Mapping[str, float] | None, bounds: Iterable[str]) -> dict[str, float]:
    """``params`` without the names a design study varies (its ``bounds``)."""
    return {k: v for k, v in (params or {}).items() if k not in set(bounds)}


def run_design(config: DesignConfig | None = None,
               params: Mapping[str, float] | None = None) -> DesignStudy:
    """Run the design study with ``params`` over the paper values."""
    c = config or DesignConfig()
    stationary_road = ISO8608(c.road_class, c.speed, 1000.0)
    road = ISO8608(c.road_class, c.speed, c.length, seed=1)
    t_end = c.length / c.speed
    limit = {TRAVEL: c.travel_limit}
    designs = [
        _row("passive", "passive", "stationary",
             optimize("passive", stationary_road, objective="rms_body_acc_wk",
                      bounds={"Cs": (100.0, 10000.0)}, constraints=limit,
                      params=_fixed(params, {"Cs"}), strict=False, progress=False)),
        _row("ideal sky-hook", "skyhook", "stationary",
             optimize("skyhook", stationary_road, objective="rms_body_acc_wk",
                      bounds={"Csky": (500.0, 10000.0), "alpha": (0.0, 1.0)},
                      constraints=limit, params=_fixed(params, {"Csky", "alpha"}),
                      strict=False, progress=False)),
    ]
    designs += [_row(label, model, "time domain",
                     optimize(model, road, t_end, objective="rms_body_acc_wk", bounds=bounds,
                              constraints=limit, params=_fixed(params, bounds), strict=False,
                              progress=False))
                for label, model, bounds in SEMI_ACTIVE]
    objectives = (COMFORT, HOLDING)
    fronts = {}
    for label, model, bounds, domain_road, length in (
            ("passive", "passive", {"Cs": (100.0, 10000.0)}, stationary_road, None),
            ("ideal sky-hook", "skyhook", {"Csky": (500.0, 10000.0), "alpha": (0.0, 1.0)},
             stationary_road, None),
            *((label, model, bounds, road, t_end) for label, model, bounds in SEMI_ACTIVE)):
        front = pareto(model, domain_road, length, objectives=objectives, bounds=bounds,
                       params=_fixed(params, bounds), n=c.front_points, strict=False,
                       progress=False)
        fronts[label] = {"x": front[COMFORT], "y": front[HOLDING],
                         "values": {k: front[k] for k in bounds}}
    # the bound in the figure's plane, whatever the travel: a negligible deflection weight
    bound = active_bound(stationary_road, params=params, strict=False,
                         weights=[(LQR_DEFLECTION_WEIGHT, q)
                                  for q in np.geomspace(*LQR_TIRE_WEIGHTS, c.lqr_points)])
    keep = non_dominated(bound[COMFORT], bound["rms_dynamic_tire_load"])
    fronts[BOUND] = {
        "x": bound[COMFORT][keep], "y": bound["rms_dynamic_tire_load"][keep],
        "values": {"q_deflection": bound["q_deflection"][keep],
                   "q_tire": bound["q_tire"][keep]}}
    paper = {}
    for label, model, values in PAPER_CHOICES:
        m = stationary_metrics(model, stationary_road, params={**(params or {}), **values},
                               strict=False)
        paper[label] = (m[COMFORT], m[HOLDING])
    return DesignStudy(c, f"ISO 8608 class {c.road_class} at {c.speed:g} m/s", designs,
                       fronts, paper)


def bound_gap(study: DesignStudy, x: float, y: float) -> float:
    """How much more comfort-RMS a design (x, y) has than the LQR frontier at its road
    holding y (the frontier interpolated; NaN outside it), as a fraction."""
    front = study.fronts[BOUND]
    order = np.argsort(front["y"])
    ys, xs = front["y"][order], front["x"][order]
    if not ys[0] <= y <= ys[-1]:
        return float("nan")
    return float(x / np.interp(y, ys, xs) - 1.0)
