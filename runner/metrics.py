"""Ride, road-holding and validity metrics of a simulated trajectory."""

from __future__ import annotations

import numpy as np

from ._library import OUTPUT_NAMES
from .comfort import weighted_rms
from .compiled import outputs_by_mode
from .params import parameter_matrix
from .roads import Road
from .simulation import Solution

G = 9.81  # m/s^2, for the static wheel load (Ms + Mu) g


def settling_time(t: np.ndarray, excursion: np.ndarray, band: np.ndarray | float) -> np.ndarray:
    """When a sampled excursion settles: the first time after which it stays within the band.

    Parameters
    ----------
    t : ndarray, shape (n,)
        Sample times [s].
    excursion : ndarray, shape (n,) or (L, n)
        The quantity's distance from its final value, per lane.
    band : float or ndarray, shape (L,)
        Half-width of the band, in the units of ``excursion``.

    Returns
    -------
    ndarray, shape () or (L,)
        The settling time [s]: ``t[0]`` if the excursion never leaves the band,
        ``inf`` if it is outside at the last sample.
    """
    excursion = np.asarray(excursion)
    outside = np.abs(excursion) > np.expand_dims(band, -1)
    last = np.where(outside.any(axis=-1),
                    outside.shape[-1] - 1 - np.argmax(outside[..., ::-1], axis=-1), -1)
    return np.where(last + 1 < len(t), t[np.minimum(last + 1, len(t) - 1)], np.inf)


def metrics(solution: Solution, *, sample_rate: float = 1000.0,
            settle_band: float = 0.02) -> dict[str, float]:
    """Metrics of a :func:`runner.simulate` solution, from its dense output.

    The run is sampled uniformly at ``sample_rate`` [Hz] over its whole span.

    Returns
    -------
    dict
        ``peak_xs``, ``peak_xu``, ``max_deflection`` [m] (peaks of absolute
        values); ``rms_body_acc`` and ``rms_body_acc_wk`` [m/s^2] (ISO 2631-1
        Wk weighted); ``rms_deflection``, ``rms_tire_deflection`` [m] and
        ``rms_dynamic_tire_load`` [N] (Kt times the tyre deflection);
        ``travel_exceeded`` [m] (how far the deflection goes beyond
        ``x_def_max``, 0 if it stays within); ``lift_off`` (1.0 when the dynamic
        tyre force falls below minus the static load (Ms + Mu) g, else 0.0);
        ``min_tire_force`` and ``static_load`` [N]; ``settling_time`` [s]
        (when xs stays within ``settle_band`` of its largest excursion around
        the final road displacement; inf if it has not by the end).
    """
    if not isinstance(solution, Solution) or solution.road is None:
        raise ValueError("solution: expected the result of runner.simulate")
    if not (np.isfinite(sample_rate) and sample_rate > 0):
        raise ValueError(f"sample_rate: expected a value > 0 [Hz], got {sample_rate}")
    t0, t1 = float(solution.sol.t_min), float(solution.sol.t_max)
    n = max(round((t1 - t0) * sample_rate) + 1, 2)
    t = np.linspace(t0, t1, n)
    return sampled_metrics(solution.model, solution.params, solution.road, t,
                           solution.sol(t).T, solution.sol.mode(t), settle_band=settle_band)


def sampled_metrics(model: str, params: dict, road: Road, t: np.ndarray, x: np.ndarray,
                    mode: np.ndarray | None = None, *,
                    settle_band: float = 0.02) -> dict[str, float]:
    """The metrics of :func:`metrics` from states ``x`` (n, 4) sampled uniformly at
    ``t`` (n,), each in its integration ``mode`` (n,) (:attr:`runner.Solution.mode`;
    by default the outputs of the law itself)."""
    n = len(t)
    x = np.ascontiguousarray(x)
    xr = road.displacement(t)
    p = parameter_matrix(model, params, 1)
    y = outputs_by_mode(model, x, xr[:, None], np.repeat(p, n, axis=0), mode)
    out = dict(zip(OUTPUT_NAMES, y.T))
    values = params
    static = (values["Ms"] + values["Mu"]) * G
    deflection = out["deflection"]
    excursion = x[:, 0] - xr[-1]
    return {
        "peak_xs": float(np.max(np.abs(x[:, 0]))),
        "peak_xu": float(np.max(np.abs(x[:, 1]))),
        "max_deflection": float(np.max(np.abs(deflection))),
        "rms_body_acc": float(np.sqrt(np.mean(out["body_acc"] ** 2))),
        "rms_body_acc_wk": weighted_rms(out["body_acc"], t[1] - t[0]),
        "rms_deflection": float(np.sqrt(np.mean(deflection**2))),
        "rms_tire_deflection": float(np.sqrt(np.mean(out["tire_deflection"] ** 2))),
        "rms_dynamic_tire_load": float(np.sqrt(np.mean(out["tire_force"] ** 2))),
        "travel_exceeded": float(max(0.0, np.max(np.abs(deflection)) - values["x_def_max"])),
        "lift_off": float(np.min(out["tire_force"]) < -static),
        "min_tire_force": float(np.min(out["tire_force"])),
        "static_load": float(static),
        "settling_time": float(settling_time(
            t, excursion, settle_band * np.max(np.abs(excursion)))),
    }
