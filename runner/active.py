"""The active-suspension bound: LQR-optimal full-state feedback on an ISO 8608 road.

On an ISO 8608 road (w = 2) the road velocity is white noise, so the best any
suspension of the quarter car can do is a linear-quadratic regulator (Hrovat,
*Survey of advanced suspension developments and related optimal control
applications*, Automatica 33, 1997): a force u between the masses from the
full state

    x = (xs - xu, vs, xu - xr, vu),   Ms vs' = u,   Mu vu' = -u - Kt (xu - xr),

minimising ``E[(u / Ms)^2] + q_d E[(xs - xu)^2] + q_t E[(xu - xr)^2]``: body
acceleration, suspension deflection and tyre deflection. Every passive or
semi-active design is a feedback of the same state, so for its weights none
has a lower cost: over the weights, the LQR designs are the frontier no
suspension can beat. Their metrics are those of
:func:`runner.stationary_metrics` (the same band and Wk filter,
:func:`runner.stationary.band_rms`).
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from .checks import floats
from .design import DesignTable
from .params import merged
from .roads import ISO8608
from .stationary import band_rms

#: the frontier's metrics, as runner.stationary_metrics names them
METRICS = ("rms_body_acc", "rms_body_acc_wk", "rms_deflection", "rms_tire_deflection",
           "rms_dynamic_tire_load")
#: the parameters of the bound's plant (the active force replaces the spring and damper)
PLANT_PARAMETERS = ("Ms", "Mu", "Kt")
#: default weight ranges [1/s^4 per m^2]: suspension deflection, tyre deflection
DEFLECTION_WEIGHTS = (1e2, 1e7)
TIRE_WEIGHTS = (1e2, 1e8)
#: largest relative difference of an LQR's optimal cost and its loop's (see _lqr)
LQR_COST_AGREEMENT = 1e-7


@dataclass(frozen=True)
class ActiveBound(DesignTable):
    """The LQR designs of :func:`active_bound`, one per pair of weights: ``q_deflection``,
    ``q_tire`` and the metrics of :data:`METRICS`; ``gains`` (len, 4): each design's K
    (u = -K x)."""

    gains: np.ndarray = field(default=None, repr=False)


def quarter_car_plant(values: Mapping[str, float]) -> tuple[np.ndarray, ...]:
    """A, B (the body acceleration u / Ms), G (the road velocity) of the state of the
    module docstring."""
    Ms, Mu, Kt = (float(values[k]) for k in ("Ms", "Mu", "Kt"))
    A = np.array([[0.0, 1.0, 0.0, -1.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0],
                  [0.0, 0.0, -Kt / Mu, 0.0]])
    B = np.array([[0.0], [1.0], [0.0], [-Ms / Mu]])
    G = np.array([[0.0], [0.0], [-1.0], [0.0]])
    return A, B, G


def _lqr(A: np.ndarray, B: np.ndarray, G: np.ndarray, qd: float, qt: float, blame: str,
         values: Mapping[str, float]) -> np.ndarray:
    """The LQR gain (1, 4) of the body acceleration for the weights ``qd``, ``qt`` (cost
    weight 1 on the acceleration), or a ValueError naming ``blame`` where it has no
    accurate solution (weights or masses of extreme ratios): where the Riccati solver
    fails, the loop is unstable, or the optimal cost per unit road intensity, G' P G, and
    that of the loop's covariance (a Lyapunov equation) differ by more than
    :data:`LQR_COST_AGREEMENT`."""
    from scipy.linalg import solve_continuous_are, solve_continuous_lyapunov

    Q = np.diag([qd, 0.0, qt, 0.0])
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # (the check below judges it)
        try:
            P = solve_continuous_are(A, B, Q, np.eye(1))
            K = B.T @ P
            X = solve_continuous_lyapunov(A - B @ K, -G @ G.T)
            cost, optimal = np.trace((Q + K.T @ K) @ X), (G.T @ P @ G)[0, 0]
            accurate = bool(np.all(np.linalg.eigvals(A - B @ K).real < 0)
                            and abs(cost - optimal) <= LQR_COST_AGREEMENT * abs(optimal))
        except (np.linalg.LinAlgError, ValueError):
            accurate = False
    if not accurate:
        masses = ", ".join(f"{k} = {float(values[k]):g}" for k in ("Ms", "Mu", "Kt"))
        raise ValueError(f"{blame}: the LQR for (q_deflection, q_tire) = ({qd:g}, {qt:g}) with "
                         f"{masses} has no accurate solution (too ill-conditioned); expected "
                         "weights and masses of less extreme ratios")
    return K


def _weights(weights: object, n: object) -> list[tuple[float, float]]:
    if weights is not None:
        expected = "pairs (q_deflection, q_tire) of numbers"
        if isinstance(weights, str | bytes):
            raise ValueError(f"weights: expected {expected}, got {weights!r}")
        try:
            arrays = [floats("weights", pair, expected) for pair in weights]
        except TypeError:
            raise ValueError(f"weights: expected {expected}, got {weights!r}") from None
        if not all(a.shape == (2,) for a in arrays):
            raise ValueError(f"weights: expected {expected}, got {weights!r}")
        pairs = [(float(a[0]), float(a[1])) for a in arrays]
        if not pairs or not all(np.isfinite(p).all() and min(p) > 0 for p in pairs):
            raise ValueError(f"weights: expected pairs of finite weights > 0, got {weights!r}")
        return pairs
    if not (isinstance(n, int | np.integer) and 2 <= n <= 100):
        raise ValueError(f"n: expected an integer in [2, 100], got {n!r}")
    qd = np.geomspace(*DEFLECTION_WEIGHTS, int(n))
    qt = np.geomspace(*TIRE_WEIGHTS, int(n))
    return [(a, b) for a in qd for b in qt]


def active_bound(road: ISO8608, *, params: Mapping | None = None, n: int = 9,
                 weights: Sequence[tuple[float, float]] | None = None,
                 band: bool = True, strict: bool = True) -> ActiveBound:
    """The LQR-optimal active quarter car on ``road``, over weights (module docstring).

    Parameters
    ----------
    road : ISO8608
        Its class and speed (w = 2: a white road velocity).
    params : dict, optional
        Ms, Mu, Kt over the paper values (the plant has no other parameter).
    n : int
        Weights per axis: ``q_deflection`` over 1e2-1e7 and ``q_tire`` over
        1e2-1e8 [1/s^4 per m^2], geometric, every pair (n^2 designs).
    weights : sequence of (q_deflection, q_tire), optional
        These pairs instead of the grid.
    band : bool
        Metrics over the ISO 8608 band (as :func:`runner.stationary_metrics`);
        False: over all frequencies, where the LQR's optimality is exact.
    strict : bool
        Another name in ``params`` is a ValueError; False: it is ignored.

    Returns
    -------
    ActiveBound

    Raises
    ------
    ValueError
        For bad arguments, and for weights or masses of such extreme ratios that
        the LQR has no accurate solution (naming ``weights`` or ``params``).
    """
    if not isinstance(road, ISO8608) or road.n_lanes > 1:
        raise ValueError(f"road: expected an ISO8608 road of one lane, got {road!r}")
    values = merged("passive", params, strict=False)
    unused = [name for name in params or {} if name not in PLANT_PARAMETERS]
    if strict and unused:
        raise ValueError(f"params: the active bound's plant does not use "
                         f"{', '.join(map(repr, unused))}; expected names among "
                         f"{', '.join(PLANT_PARAMETERS)} (strict=False ignores the others)")
    pairs = _weights(weights, n)
    blame = "params" if weights is None else "weights, params"
    A, B, G = quarter_car_plant(values)
    Ms, Kt = float(values["Ms"]), float(values["Kt"])
    out = {k: [] for k in ("q_deflection", "q_tire", *METRICS)}
    gains = []
    for qd, qt in pairs:
        K = _lqr(A, B, G, qd, qt, blame, values)  # u / Ms = -K x
        rows = {"body_acc": -K[0], "deflection": np.eye(4)[0],
                "tire_deflection": np.eye(4)[2], "tire_force": -Kt * np.eye(4)[2]}
        rms = band_rms(A - B @ K, G, rows, ["body_acc"], road, band=band)
        out["q_deflection"].append(qd)
        out["q_tire"].append(qt)
        for metric, name in zip(METRICS, ("body_acc", "body_acc_wk", "deflection",
                                          "tire_deflection", "tire_force"), strict=True):
            out[metric].append(rms[name])
        gains.append(Ms * K[0])
    return ActiveBound(tuple(out), {k: np.array(v) for k, v in out.items()}, np.array(gains))
