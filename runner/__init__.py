"""Quarter-car suspension models: compiled right-hand sides and simulation.

``runner.MODELS`` names the models, ``runner.PAPER_PARAMS`` holds the paper's
parameter values, ``runner.rhs(model)`` evaluates a model's generated C
right-hand side over many lanes at once, ``runner.simulate`` and
``runner.sweep`` integrate them with the Dormand-Prince runner
(:mod:`runner.dopri5`) over the roads of :mod:`runner.roads`, ``runner.metrics``
reduces a run to ride and road-holding metrics, ``runner.stationary_metrics``
gives the exact stationary values of the linear models on an ISO 8608 road, and
``runner.optimize`` and ``runner.pareto`` find the best designs under constraints
(:mod:`runner.design`), and ``runner.active_bound`` the frontier no suspension can
beat (:mod:`runner.active`).
"""

from . import dopri5, roads
from ._library import MANIFEST, OUTPUT_NAMES, STATE_NAMES
from .active import ActiveBound, active_bound
from .compiled import jacobian, outputs, rhs
from .design import OptimizeResult, ParetoResult, optimize, pareto
from .frequency import frequency_response
from .metrics import metrics
from .params import PAPER_PARAMS, default_params
from .registry import register
from .results import Solution, SweepResult
from .simulation import simulate, sweep
from .stationary import stationary_metrics

MODELS: tuple[str, ...] = tuple(m["name"] for m in MANIFEST["models"])

__all__ = [
    "MANIFEST",
    "MODELS",
    "OUTPUT_NAMES",
    "PAPER_PARAMS",
    "STATE_NAMES",
    "ActiveBound",
    "OptimizeResult",
    "ParetoResult",
    "Solution",
    "SweepResult",
    "active_bound",
    "default_params",
    "dopri5",
    "frequency_response",
    "jacobian",
    "metrics",
    "optimize",
    "outputs",
    "pareto",
    "register",
    "rhs",
    "roads",
    "simulate",
    "stationary_metrics",
    "sweep",
]
