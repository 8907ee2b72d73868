"""Road profiles under the tyre, as functions of time, vectorised over lanes.

Every road is a frozen dataclass whose numeric fields are either numbers or
1-D arrays with one value per lane (a sweep over road height, say). A road is
defined once, as pieces: its breakpoints (jumps or kinks, which the runner
lands on exactly) and, on each segment between them, a constant plus a sum
of cosines ``xr(t) = offset + sum_k amp_k cos(omega_k t + phase_k)`` [m].
From that one definition come the numpy evaluation here (right-continuous,
or the left limit) and the road the compiled step kernels evaluate at every
stage time in C.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import cached_property
from typing import ClassVar

import numpy as np

Value = float | np.ndarray
#: One segment: (offset, ((amp, omega, phase), ...)), numbers or per-lane arrays.
Segment = tuple[Value, tuple[tuple[Value, Value, Value], ...]]


def _field_value(name: str, value: object, *, positive: bool = False) -> Value:
    """A validated road field: a finite float or a finite 1-D float array."""
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a number or a 1-D array of numbers, got {value!r}") \
            from None
    if array.ndim > 1 or array.size == 0:
        raise ValueError(f"{name}: expected a number or a 1-D array of numbers, got {value!r}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: expected finite values, got {value!r}")
    if positive and np.any(array <= 0):
        raise ValueError(f"{name}: expected values > 0, got {value!r}")
    return float(array) if array.ndim == 0 else array


@dataclass(frozen=True)
class RoadTable:
    """A road as arrays, lanes first: S breakpoints, S + 1 segments, K cosines.

    Attributes
    ----------
    breaks : ndarray, shape (L, S)
    offset : ndarray, shape (L, S + 1)
    amp, omega, phase : ndarray, shape (L, S + 1, K)
    """

    breaks: np.ndarray
    offset: np.ndarray
    amp: np.ndarray
    omega: np.ndarray
    phase: np.ndarray

    def segment_index(self, t: np.ndarray, left: bool = False) -> np.ndarray:
        """Segment of each time: t (L, k) -> (L, k) indices (the one ending at t if ``left``)."""
        below = self.breaks[:, None, :] < t[:, :, None] if left else \
            self.breaks[:, None, :] <= t[:, :, None]
        return below.sum(axis=-1)


@dataclass(frozen=True)
class Road:
    """Base class: subclasses define ``_pieces()`` -> (breakpoints, segments)."""

    positive_fields: ClassVar[tuple[str, ...]] = ()
    #: fields that are not numbers (and so not per-lane nor sweepable)
    other_fields: ClassVar[tuple[str, ...]] = ()

    def __post_init__(self) -> None:
        numeric = [f for f in dataclasses.fields(self) if f.name not in self.other_fields]
        for f in numeric:
            value = _field_value(f.name, getattr(self, f.name),
                                 positive=f.name in self.positive_fields)
            object.__setattr__(self, f.name, value)
        values = {f.name: getattr(self, f.name) for f in numeric}
        sizes = {np.size(v) for v in values.values()} - {1}
        if len(sizes) > 1:
            raise ValueError(
                f"{type(self).__name__}: per-lane fields must have one length, got {sorted(sizes)}"
            )
        object.__setattr__(self, "_values", values)

    @property
    def n_lanes(self) -> int:
        """Number of lanes the per-lane fields describe (1 when all are numbers)."""
        return max(np.size(v) for v in self._values.values())

    @property
    def field_names(self) -> tuple[str, ...]:
        """Names of the numeric fields (the ones a sweep grid may vary)."""
        return tuple(self._values)

    def take(self, lanes: np.ndarray) -> Road:
        """The road restricted to ``lanes`` (indices); number fields stay numbers."""
        if self.n_lanes == 1:
            return self
        return dataclasses.replace(self, **{
            k: v[lanes] if isinstance(v, np.ndarray) else v for k, v in self._values.items()
        })

    @cached_property
    def table(self) -> RoadTable:
        """The pieces as arrays (:class:`RoadTable`), one row per lane."""
        breaks, segments = self._pieces()
        n = self.n_lanes

        def lanes(v: Value) -> np.ndarray:
            return np.broadcast_to(np.asarray(v, dtype=float), (n,))

        terms = [[[lanes(x) for x in term] for term in cosines] for _, cosines in segments]
        k = len(terms[0])
        if any(len(t) != k for t in terms):
            raise ValueError(f"{type(self).__name__}: every segment needs {k} cosine terms")

        def stack(i: int) -> np.ndarray:
            return np.array([[term[i] for term in seg] for seg in terms]).reshape(
                len(segments), k, n).transpose(2, 0, 1)

        return RoadTable(
            breaks=np.column_stack([lanes(b) for b in breaks]) if breaks else np.empty((n, 0)),
            offset=np.column_stack([lanes(off) for off, _ in segments]),
            amp=stack(0), omega=stack(1), phase=stack(2),
        )

    def displacement(self, t: Value, *, left: bool = False) -> np.ndarray:
        """Road displacement xr [m] at times ``t`` [s].

        Parameters
        ----------
        t : float or ndarray, shape (L,) or (L, k)
            Times; with per-lane fields the first axis runs over the lanes.
        left : bool
            Left limit instead of the (right-continuous) value; they differ
            only at a jump.
        """
        t = np.asarray(t, dtype=float)
        tab = self.table
        rows = tab.breaks.shape[0]
        t2 = t.reshape(rows, -1) if rows > 1 else t.reshape(1, -1)
        j = tab.segment_index(t2, left)
        lane = np.arange(rows)[:, None]
        value = tab.offset[lane, j]
        if tab.amp.shape[-1]:
            value = value + np.sum(tab.amp[lane, j] * np.cos(
                tab.omega[lane, j] * t2[:, :, None] + tab.phase[lane, j]), axis=-1)
        return value.reshape(t.shape) if t.ndim else np.asarray(value.reshape(-1)[0])

    def __call__(self, t: Value) -> np.ndarray:
        return self.displacement(t)

    def breakpoints(self) -> np.ndarray:
        """Jumps and kinks [s]: shape (S,), or (L, S) with per-lane fields."""
        breaks = self.table.breaks
        return breaks if self.n_lanes > 1 else breaks[0]

    def _pieces(self) -> tuple[tuple[Value, ...], list[Segment]]:
        raise NotImplementedError


_TWO_PI = 2.0 * np.pi


@dataclass(frozen=True)
class Step(Road):
    """A step of ``height`` [m] at time ``t0`` [s]: the paper's road displacement Xr."""

    height: Value
    t0: Value = 0.0

    def _pieces(self) -> tuple[tuple[Value, ...], list[Segment]]:
        return (self.t0,), [(0.0, ()), (self.height, ())]


@dataclass(frozen=True)
class Pothole(Road):
    """A rectangular dip of ``depth`` [m] (> 0 goes down) and ``length`` [m],
    driven over at ``speed`` [m/s] from time ``t0`` [s]: the wheel drops into
    it at ``t0`` and climbs out at ``t0 + length / speed``."""

    depth: Value
    length: Value
    speed: Value
    t0: Value = 0.0
    positive_fields: ClassVar[tuple[str, ...]] = ("length", "speed")

    def _pieces(self) -> tuple[tuple[Value, ...], list[Segment]]:
        return (self.t0, self.t0 + self.length / self.speed), \
            [(0.0, ()), (-self.depth, ()), (0.0, ())]


@dataclass(frozen=True)
class Bump(Road):
    """A 1-cos bump of ``height`` [m] and ``length`` [m] driven over at
    ``speed`` [m/s] from ``t0`` [s]: xr = height/2 (1 - cos(2 pi v (t - t0) / length))."""

    height: Value
    length: Value
    speed: Value
    t0: Value = 0.0
    positive_fields: ClassVar[tuple[str, ...]] = ("length", "speed")

    def _pieces(self) -> tuple[tuple[Value, ...], list[Segment]]:
        omega = _TWO_PI * self.speed / self.length
        flat = (0.0, ((0.0, 0.0, 0.0),))
        bump = (self.height / 2, ((-self.height / 2, omega, -omega * self.t0),))
        return (self.t0, self.t0 + self.length / self.speed), [flat, bump, flat]


@dataclass(frozen=True)
class Sine(Road):
    """A sine of ``amplitude`` [m] and ``frequency`` [Hz] starting at ``t0`` [s]
    (zero before): xr = amplitude sin(2 pi f (t - t0))."""

    amplitude: Value
    frequency: Value
    t0: Value = 0.0
    positive_fields: ClassVar[tuple[str, ...]] = ("frequency",)

    def _pieces(self) -> tuple[tuple[Value, ...], list[Segment]]:
        omega = _TWO_PI * self.frequency
        wave = (0.0, ((self.amplitude, omega, -omega * self.t0 - np.pi / 2),))
        return (self.t0,), [(0.0, ((0.0, 0.0, 0.0),)), wave]


#: ISO 8608 geometric class means of Gd(n0) [m^3], n0 = 0.1 cycles/m.
ISO8608_GD0: dict[str, float] = {c: 16e-6 * 4**i for i, c in enumerate("ABCDEFGH")}
ISO8608_N0 = 0.1  # cycles/m
ISO8608_BAND = (0.011, 2.83)  # cycles/m


@dataclass(frozen=True)
class ISO8608(Road):
    """A random road of ISO 8608 class ``road_class`` ("A".."H") driven at ``speed`` [m/s].

    Displacement PSD ``Gd(n) = Gd(n0) (n / n0)^-2`` with the class's geometric
    mean Gd(n0) and n0 = 0.1 cycles/m, on the band 0.011-2.83 cycles/m, as a sum
    of cosines with random phases (seeded: the same seed gives the same road)
    at the spatial frequencies ``n_k = k / length``, amplitudes
    ``sqrt(2 Gd(n_k) / length)``. The profile is ``length`` [m] long and
    repeats after it; it is shifted so that xr(0) = 0 (the car starts level),
    and it is smooth in time (no breakpoints).
    """

    road_class: str
    speed: Value
    length: Value
    seed: Value = 0
    positive_fields: ClassVar[tuple[str, ...]] = ("speed", "length")
    other_fields: ClassVar[tuple[str, ...]] = ("road_class",)

    def __post_init__(self) -> None:
        if not isinstance(self.road_class, str) or self.road_class.upper() not in ISO8608_GD0:
            raise ValueError(f"road_class: expected one of {', '.join(ISO8608_GD0)}, "
                             f"got {self.road_class!r}")
        object.__setattr__(self, "road_class", self.road_class.upper())
        super().__post_init__()
        if self.n_lanes > 1:
            raise ValueError("ISO8608: expected numbers for speed, length and seed")
        if self.seed != int(self.seed) or self.seed < 0:
            raise ValueError(f"seed: expected an integer >= 0, got {self.seed!r}")
        if int(ISO8608_BAND[1] * self.length) < int(np.ceil(ISO8608_BAND[0] * self.length)):
            raise ValueError(f"length: expected a profile long enough to hold a frequency of "
                             f"the band, got {self.length!r} m")

    def spectrum(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Spatial frequencies n_k [cycles/m], amplitudes [m] and phases [rad]."""
        k = np.arange(int(np.ceil(ISO8608_BAND[0] * self.length)),
                      int(np.floor(ISO8608_BAND[1] * self.length)) + 1)
        n = k / self.length
        gd = ISO8608_GD0[self.road_class] * (n / ISO8608_N0) ** -2.0
        amp = np.sqrt(2.0 * gd / self.length)
        phase = np.random.default_rng(int(self.seed)).uniform(0.0, 2 * np.pi, len(n))
        return n, amp, phase

    def _pieces(self) -> tuple[tuple[Value, ...], list[Segment]]:
        n, amp, phase = self.spectrum()
        omega = 2 * np.pi * n * self.speed
        offset = -float(np.sum(amp * np.cos(phase)))
        return (), [(offset, tuple(zip(amp, omega, phase)))]


ROADS: dict[str, type[Road]] = {"step": Step, "pothole": Pothole, "bump": Bump, "sine": Sine}

__all__ = ["ISO8608", "ISO8608_GD0", "ROADS", "Bump", "Pothole", "Road", "RoadTable", "Sine",
           "Step"]
