"""The closed-form roads: Step, Pothole, Bump and Sine, exact in time.

Each is defined once, as segments between its breakpoints (jumps or kinks,
which the runner lands on exactly): on each segment a constant, plus for the
Bump and the Sine one cosine ``amp cos(omega t + phase)`` [m]. As pieces
(:mod:`runner.roads.pieces`) each segment is one piece in time, so the
numpy evaluation and the C kernels compute exactly these formulas.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from .base import Road, Value
from .pieces import RoadPieces

#: One segment: (offset, (amp, omega, phase) or None), numbers or per-lane arrays.
Segment = tuple[Value, tuple[Value, Value, Value] | None]

_TWO_PI = 2.0 * np.pi


@dataclass(frozen=True)
class AnalyticRoad(Road):
    """A road of closed-form segments in time; subclasses define ``_segments()``."""

    def _segments(self) -> tuple[tuple[Value, ...], list[Segment]]:
        raise NotImplementedError

    def _build_pieces(self) -> RoadPieces:
        breaks, segments = self._segments()
        n, s = self.n_lanes, len(segments)

        def lanes(v: Value) -> np.ndarray:
            return np.broadcast_to(np.asarray(v, dtype=float), (n,))

        breaks_l = np.column_stack([lanes(b) for b in breaks]) if breaks else np.empty((n, 0))
        # piece (lane l, segment j) is row l * s + j; it starts at the segment's start
        knots = np.column_stack([np.minimum(breaks_l[:, 0], 0.0) if breaks else lanes(0.0),
                                 breaks_l]).ravel()
        coef = np.zeros((n * s, 4))
        coef[:, 0] = np.column_stack([lanes(off) for off, _ in segments]).ravel()
        wave = None
        if any(w is not None for _, w in segments):
            zero = (0.0, 0.0, 0.0)
            wave = np.stack([np.column_stack([lanes(x) for x in (w or zero)])
                             for _, w in segments], axis=1).reshape(n * s, 3)
        first = (np.arange(n) * s)[:, None] + np.arange(s)
        ones, zeros = np.ones(n), np.zeros(n)
        return RoadPieces(knots=knots, coef=coef, wave=wave, breaks=breaks_l, seg_lo=first,
                          seg_hi=first, scale=ones, shift=zeros, period=zeros, level=zeros)


@dataclass(frozen=True)
class Step(AnalyticRoad):
    """A step of ``height`` [m] at time ``t0`` [s]: the paper's road displacement Xr."""

    height: Value
    t0: Value = 0.0
    units: ClassVar[dict[str, str]] = {"height": "m", "t0": "s"}

    def _segments(self) -> tuple[tuple[Value, ...], list[Segment]]:
        return (self.t0,), [(0.0, None), (self.height, None)]


@dataclass(frozen=True)
class Pothole(AnalyticRoad):
    """A rectangular dip of ``depth`` [m] (> 0 goes down) and ``length`` [m],
    driven over at ``speed`` [m/s] from time ``t0`` [s]: the wheel drops into
    it at ``t0`` and climbs out at ``t0 + length / speed``."""

    depth: Value
    length: Value
    speed: Value
    t0: Value = 0.0
    positive_fields: ClassVar[tuple[str, ...]] = ("length", "speed")
    units: ClassVar[dict[str, str]] = {"depth": "m", "length": "m", "speed": "m/s", "t0": "s"}

    def _segments(self) -> tuple[tuple[Value, ...], list[Segment]]:
        return (self.t0, self.t0 + self.length / self.speed), \
            [(0.0, None), (-self.depth, None), (0.0, None)]


@dataclass(frozen=True)
class Bump(AnalyticRoad):
    """A 1-cos bump of ``height`` [m] and ``length`` [m] driven over at
    ``speed`` [m/s] from ``t0`` [s]: xr = height/2 (1 - cos(2 pi v (t - t0) / length))."""

    height: Value
    length: Value
    speed: Value
    t0: Value = 0.0
    positive_fields: ClassVar[tuple[str, ...]] = ("length", "speed")
    units: ClassVar[dict[str, str]] = {"height": "m", "length": "m", "speed": "m/s", "t0": "s"}

    def _segments(self) -> tuple[tuple[Value, ...], list[Segment]]:
        omega = _TWO_PI * self.speed / self.length
        bump = (self.height / 2, (-self.height / 2, omega, -omega * self.t0))
        return (self.t0, self.t0 + self.length / self.speed), [(0.0, None), bump, (0.0, None)]


@dataclass(frozen=True)
class Sine(AnalyticRoad):
    """A sine of ``amplitude`` [m] and ``frequency`` [Hz] starting at ``t0`` [s]
    (zero before): xr = amplitude sin(2 pi f (t - t0))."""

    amplitude: Value
    frequency: Value
    t0: Value = 0.0
    positive_fields: ClassVar[tuple[str, ...]] = ("frequency",)
    units: ClassVar[dict[str, str]] = {"amplitude": "m", "frequency": "Hz", "t0": "s"}

    def _segments(self) -> tuple[tuple[Value, ...], list[Segment]]:
        omega = _TWO_PI * self.frequency
        return (self.t0,), [(0.0, None),
                            (0.0, (self.amplitude, omega, -omega * self.t0 - np.pi / 2))]
