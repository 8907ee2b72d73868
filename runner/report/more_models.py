"""The models beyond the quarter car in the report: a seat, and a half car.

* Seat comfort: the quarter car with a seat-and-driver mass (``quarter_seat``)
  on ISO 8608 class C, the exact stationary ISO 2631-1 Wk-weighted RMS
  acceleration at the seat and at the body for a few seat dampings Ch.
* Wheelbase filtering: the half car (``half_car``) driven over a 1-cos bump at
  a few speeds. The rear wheel meets the bump (lf + lr) / speed after the front
  one, so heave and pitch depend on the speed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..roads import ISO8608, Bump
from ..simulation import sweep
from ..stationary import stationary_metrics

#: the seat study's metrics: the seat's and the body's (Wk-weighted) RMS accelerations
SEAT_METRICS = ("rms_seat_acc_wk", "rms_body_acc_wk", "rms_seat_acc", "rms_body_acc")
#: the half-car study's metrics
HALF_CAR_METRICS = ("peak_zb", "peak_theta", "max_deflection_front", "max_deflection_rear")


@dataclass
class SeatStudy:
    """Stationary RMS accelerations of ``quarter_seat`` per seat damping ``Ch`` [N s/m]."""

    road: str
    dampings: np.ndarray
    metrics: dict[str, np.ndarray]


@dataclass
class HalfCarStudy:
    """The half car over a bump at several speeds: heave zb [m] and pitch theta [rad] at
    ``t`` (shape (speeds, n)) and the peaks per speed."""

    road: str
    speeds: np.ndarray
    delays: np.ndarray
    t: np.ndarray
    zb: np.ndarray
    theta: np.ndarray
    metrics: dict[str, np.ndarray]


def seat_study(road_class: str, speed: float, dampings: tuple[float, ...],
               params: dict) -> SeatStudy:
    """:class:`SeatStudy` on ISO 8608 ``road_class`` at ``speed`` [m/s] (exact, stationary)."""
    road = ISO8608(road_class, speed, 1000.0)
    rows = [stationary_metrics("quarter_seat", road, params={**params, "Ch": c},
                               strict=False)
            for c in dampings]
    return SeatStudy(f"ISO 8608 class {road_class} at {speed:g} m/s",
                     np.asarray(dampings, dtype=float),
                     {k: np.array([r[k] for r in rows]) for k in SEAT_METRICS})


def half_car_study(height: float, length: float, speeds: tuple[float, ...], t_end: float,
                   samples: int, params: dict) -> HalfCarStudy:
    """:class:`HalfCarStudy`: the bump ``height`` x ``length`` [m] at each of ``speeds``."""
    t = np.linspace(0.0, t_end, samples)
    res = sweep("half_car", Bump(height, length, speeds[0]), t_end, {"speed": speeds},
                params=params, strict=False, t_eval=t, progress=False)
    if np.any(res["status"] != 0):
        raise RuntimeError("half-car study: an integration failed")
    speeds = np.asarray(speeds, dtype=float)
    wheelbase = params["lf"] + params["lr"]
    return HalfCarStudy(f"a 1-cos bump {height:g} m high and {length:g} m long", speeds,
                        wheelbase / speeds, t, res.y[:, 0], res.y[:, 1],
                        {k: res[k] for k in HALF_CAR_METRICS})
