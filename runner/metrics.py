"""Ride, road-holding and validity metrics of simulated trajectories, vectorised over lanes."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ._library import OUTPUT_NAMES
from .checks import positive_number
from .comfort import weighted_rms
from .compiled import outputs_by_mode
from .params import parameter_matrix
from .results import Solution
from .roads import Road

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


def settled_after(t: np.ndarray, excursion: np.ndarray, fraction: float) -> np.ndarray:
    """The settling time [s]: when the excursion stays within ``fraction`` of its largest
    absolute value for good (:func:`settling_time` with that band; per lane, last axis).

    The one settling definition of the metrics and the report.
    """
    excursion = np.asarray(excursion)
    return settling_time(t, excursion, fraction * np.max(np.abs(excursion), axis=-1))


def sample_window(t0: float, t1: float, sample_rate: object, t_start: object = None
                  ) -> tuple[float, float, int]:
    """The window [start, t1] [s] and the number of uniform samples at ``sample_rate`` [Hz]
    of the metrics of a run of [t0, t1] (start = ``t_start``, t0 by default)."""
    sample_rate = positive_number("sample_rate", sample_rate, "Hz")
    if t_start is not None:
        try:
            start = float(t_start)
        except (TypeError, ValueError):
            raise ValueError(f"t_start: expected a time [s], got {t_start!r}") from None
        if not t0 <= start < t1:
            raise ValueError(f"t_start: expected a time in [{t0:g}, {t1:g}) s, the span of "
                             f"the run, got {t_start!r}")
        t0 = start
    return t0, t1, max(round((t1 - t0) * sample_rate) + 1, 2)


def metric_samples(t0: float, t1: float, sample_rate: object, t_start: object = None
                   ) -> np.ndarray:
    """The uniform sample times [s] of :func:`sample_window`: those of :func:`metrics` and
    of ``sweep(metrics=True)``."""
    return np.linspace(*sample_window(t0, t1, sample_rate, t_start))


def metrics(solution: object, *, sample_rate: float = 1000.0, settle_band: float = 0.02,
            t_start: float | None = None, partial: bool = False) -> dict[str, float]:
    """Metrics of a :func:`runner.simulate` solution, from its dense output.

    The run is sampled uniformly at ``sample_rate`` [Hz] from ``t_start`` to
    its end.

    Parameters
    ----------
    solution : runner.Solution
    sample_rate : float
        [Hz], > 0.
    settle_band : float
        Half-width of the settling band, a fraction (> 0) of the largest excursion.
    t_start : float, optional
        Start of the window [s] (default: the start of the run): leaves out
        the start-up transient, so that on a random road the RMS values
        estimate the stationary ones (:func:`runner.stationary_metrics`).
    partial : bool
        A run that did not reach its end (``solution.status`` != 0) is a
        ValueError, unless ``partial``: then the metrics of what it covered.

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
    if not solution.success and not partial:
        raise ValueError(f"solution: the run did not reach its end (status {solution.status}: "
                         f"{solution.message}); pass partial=True for the metrics of what it "
                         "covered")
    settle_band = positive_number("settle_band", settle_band, "-")
    t = metric_samples(float(solution.sol.t_min), float(solution.sol.t_max), sample_rate,
                       t_start)
    values = lanes_metrics(solution.model, solution.params, solution.road, t,
                           solution.sol(t)[None], solution.sol.mode(t)[None],
                           settle_band=settle_band)
    return {name: float(value[0]) for name, value in values.items()}


#: the metrics of :func:`metrics` and :func:`lanes_metrics`, in order
METRIC_NAMES = ("peak_xs", "peak_xu", "max_deflection", "rms_body_acc", "rms_body_acc_wk",
                "rms_deflection", "rms_tire_deflection", "rms_dynamic_tire_load",
                "travel_exceeded", "lift_off", "min_tire_force", "static_load", "settling_time")
#: working memory [bytes] of one chunk of lanes in :func:`lanes_metrics` (the Wk
#: weighting is one pass over all of them: :data:`PASS_BYTES_PER_SAMPLE` a sample)
CHUNK_BYTES = 32 * 2**20
#: memory [bytes] of each lane's sample in the Wk pass: the signal, its spectrum
PASS_BYTES_PER_SAMPLE = 32


def _chunk_lane_bytes(n_samples: int, n_states: int, n_params: int) -> int:
    """Memory [bytes] of one lane in a chunk of :func:`lanes_metrics`: the states (twice),
    road, parameters and outputs (twice) of every sample."""
    return n_samples * 8 * (2 * n_states + 2 + n_params + 2 * len(OUTPUT_NAMES))


def chunk_memory(n_samples: int, n_states: int, n_params: int) -> int:
    """The most memory [bytes] a chunk of :func:`lanes_metrics` takes (at least one lane)."""
    return max(CHUNK_BYTES, _chunk_lane_bytes(n_samples, n_states, n_params))


def lanes_metrics(model: str, params: Mapping[str, object], road: Road, t: np.ndarray,
                  x: np.ndarray, mode: np.ndarray | None = None, *,
                  settle_band: float = 0.02) -> dict[str, np.ndarray]:
    """The metrics of :func:`metrics` of L lanes, vectorised over them.

    Parameters
    ----------
    model : str
    params : dict
        Merged parameter values: numbers, or arrays of shape (L,) per lane.
    road : Road
        Of one lane, or of the L lanes.
    t : ndarray, shape (n,)
        Uniform sample times [s].
    x : ndarray, shape (L, 4, n)
        The states at ``t``.
    mode : ndarray of int, shape (L, n), optional
        The integration mode at each sample (:attr:`runner.Solution.mode`); by
        default the outputs of the law itself.
    settle_band : float

    Returns
    -------
    dict of name -> ndarray, shape (L,)
        :data:`METRIC_NAMES`.
    """
    n_lanes, n_states, n = x.shape
    p = parameter_matrix(model, params, n_lanes)
    lane_values = {name: np.broadcast_to(np.asarray(params[name], dtype=float), (n_lanes,))
                   for name in ("Ms", "Mu", "x_def_max")}
    static = (lane_values["Ms"] + lane_values["Mu"]) * G
    out = {name: np.empty(n_lanes) for name in METRIC_NAMES}
    body_acc = np.empty((n_lanes, n))  # weighted in one pass over every lane, at the end
    chunk = max(1, CHUNK_BYTES // _chunk_lane_bytes(n, n_states, p.shape[1]))
    road_rows = np.arange(n_lanes) if road.n_lanes > 1 else np.zeros(n_lanes, dtype=np.int64)
    for first in range(0, n_lanes, chunk):
        rows = np.arange(first, min(first + chunk, n_lanes))
        xr = road.pieces.evaluate(np.broadcast_to(t, (len(rows), n)), road_rows[rows])
        states = np.ascontiguousarray(x[rows].transpose(0, 2, 1)).reshape(-1, n_states)
        y = outputs_by_mode(model, states, xr.reshape(-1, 1), np.repeat(p[rows], n, axis=0),
                            None if mode is None else mode[rows].reshape(-1))
        y = y.reshape(len(rows), n, len(OUTPUT_NAMES))
        o = {name: y[:, :, i] for i, name in enumerate(OUTPUT_NAMES)}
        body_acc[rows] = o["body_acc"]
        xs, deflection, tire_force = x[rows, 0], o["deflection"], o["tire_force"]
        excursion = xs - xr[:, -1:]
        values = {
            "peak_xs": np.max(np.abs(xs), axis=1),
            "peak_xu": np.max(np.abs(x[rows, 1]), axis=1),
            "max_deflection": np.max(np.abs(deflection), axis=1),
            "rms_body_acc": np.sqrt(np.mean(o["body_acc"] ** 2, axis=1)),
            "rms_deflection": np.sqrt(np.mean(deflection**2, axis=1)),
            "rms_tire_deflection": np.sqrt(np.mean(o["tire_deflection"] ** 2, axis=1)),
            "rms_dynamic_tire_load": np.sqrt(np.mean(tire_force**2, axis=1)),
            "min_tire_force": np.min(tire_force, axis=1),
            "settling_time": settled_after(t, excursion, settle_band),
        }
        values["travel_exceeded"] = np.maximum(
            0.0, values["max_deflection"] - lane_values["x_def_max"][rows])
        values["lift_off"] = (values["min_tire_force"] < -static[rows]).astype(float)
        values["static_load"] = static[rows]
        for name, value in values.items():
            out[name][rows] = value
    out["rms_body_acc_wk"] = np.atleast_1d(weighted_rms(body_acc, t[1] - t[0]))
    return out
