"""The Dormand-Prince 5(4) scheme, defined once: tableau and controller constants.

The coefficients are those of Hairer's ``dopri5.f`` (subroutine CDOPRI):
the 7-stage FSAL pair of Dormand and Prince (1980) with the error weights
``e = b - b_hat`` and Shampine's (1986) dense-output coefficients ``d``.
The controller constants are dopri5.f's defaults. Both the numpy stages of
:mod:`runner.dopri5` and the C step kernels that ``make derive`` renders
(``derive/templates/quartercar_dopri5.c.j2``) take their numbers from here.
It lives in ``derive`` because the generated C is written from it; it needs
nothing but numpy, so the runner imports it at no cost.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np


@dataclass(frozen=True)
class ButcherTableau:
    """An explicit Runge-Kutta pair with dense output, exact (rational) coefficients.

    Parameters
    ----------
    c : tuple of Fraction, shape (s,)
        Nodes.
    a : tuple of tuple of Fraction, shape (s, s)
        Strictly lower-triangular stage matrix.
    b : tuple of Fraction, shape (s,)
        Weights of the propagated (higher-order) solution.
    e : tuple of Fraction, shape (s,)
        Error weights, ``b - b_hat``.
    d : tuple of Fraction, shape (s,)
        Shampine's dense-output weights (the fifth coefficient row of CONTD5).
    order : int
        Order of ``b``.

    Raises
    ------
    ValueError
        If the shapes disagree, ``a`` is not strictly lower triangular, the
        row sums of ``a`` differ from ``c``, or the pair is not FSAL.
    """

    c: tuple[Fraction, ...]
    a: tuple[tuple[Fraction, ...], ...]
    b: tuple[Fraction, ...]
    e: tuple[Fraction, ...]
    d: tuple[Fraction, ...]
    order: int
    # float64 views, built once
    c_: np.ndarray = field(init=False, repr=False, compare=False)
    a_: np.ndarray = field(init=False, repr=False, compare=False)
    b_: np.ndarray = field(init=False, repr=False, compare=False)
    e_: np.ndarray = field(init=False, repr=False, compare=False)
    d_: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        s = len(self.c)
        if any(len(v) != s for v in (self.a, self.b, self.e, self.d)) or any(
            len(row) != s for row in self.a
        ):
            raise ValueError(f"tableau: expected c, a rows, b, e, d of length {s}")
        for i, row in enumerate(self.a):
            if any(row[j] != 0 for j in range(i, s)):
                raise ValueError(f"tableau: row {i} of a is not strictly lower triangular")
            if sum(row) != self.c[i]:
                raise ValueError(
                    f"tableau: row {i} of a sums to {sum(row)}, expected c = {self.c[i]}"
                )
        if tuple(self.a[-1]) != tuple(self.b) or self.c[-1] != 1:
            raise ValueError("tableau: expected FSAL (last row of a equal to b, last node 1)")
        for name in ("c", "a", "b", "e", "d"):
            object.__setattr__(self, name + "_", np.array(getattr(self, name), dtype=float))

    @property
    def stages(self) -> int:
        """Number of stages s."""
        return len(self.c)


def _f(*values: int | str) -> tuple[Fraction, ...]:
    return tuple(Fraction(v) for v in values)


DOPRI5 = ButcherTableau(
    c=_f(0, "1/5", "3/10", "4/5", "8/9", 1, 1),
    a=(
        _f(0, 0, 0, 0, 0, 0, 0),
        _f("1/5", 0, 0, 0, 0, 0, 0),
        _f("3/40", "9/40", 0, 0, 0, 0, 0),
        _f("44/45", "-56/15", "32/9", 0, 0, 0, 0),
        _f("19372/6561", "-25360/2187", "64448/6561", "-212/729", 0, 0, 0),
        _f("9017/3168", "-355/33", "46732/5247", "49/176", "-5103/18656", 0, 0),
        _f("35/384", 0, "500/1113", "125/192", "-2187/6784", "11/84", 0),
    ),
    b=_f("35/384", 0, "500/1113", "125/192", "-2187/6784", "11/84", 0),
    e=_f("71/57600", 0, "-71/16695", "71/1920", "-17253/339200", "22/525", "-1/40"),
    d=_f(
        "-12715105075/11282082432", 0, "87487479700/32700410799", "-10690763975/1880347072",
        "701980252875/199316789632", "-1453857185/822651844", "69997945/29380423",
    ),
    order=5,
)


@dataclass(frozen=True)
class Controller:
    """Step-size controller constants of Hairer's DOPRI5 (``DOPCOR``), his defaults.

    The new step is ``h / fac`` with ``fac = clip(err**expo1 / facold**beta / safety,
    1/fac_max, 1/fac_min)`` (PI, or Lund, stabilisation), ``expo1 = 1/5 - 0.75 beta``.

    Parameters
    ----------
    safety : float
        Safety factor SAFE.
    fac_min, fac_max : float
        Bounds FAC1 <= h_new / h <= FAC2.
    beta : float
        Stabilisation exponent BETA.
    facold_initial : float
        Initial FACOLD, also the floor of FACOLD after an accepted step.
    uround : float
        Rounding unit UROUND; a step with ``0.1 |h| <= |t| uround`` fails.
    last_step_stretch : float
        A step that would end within this factor of the stop is stretched onto it.
    """

    safety: float = 0.9
    fac_min: float = 0.2
    fac_max: float = 10.0
    beta: float = 0.04
    facold_initial: float = 1e-4
    uround: float = 2.3e-16
    last_step_stretch: float = 1.01

    def __post_init__(self) -> None:
        if not 1e-4 < self.safety < 1:
            raise ValueError(f"safety: expected a value in (1e-4, 1), got {self.safety}")
        if not 0 < self.fac_min < 1 < self.fac_max:
            raise ValueError("fac_min, fac_max: expected 0 < fac_min < 1 < fac_max")
        if not 0 <= self.beta <= 0.2:
            raise ValueError(f"beta: expected a value in [0, 0.2], got {self.beta}")

    @property
    def expo1(self) -> float:
        """The error exponent ``1/5 - 0.75 beta``."""
        return 0.2 - 0.75 * self.beta


HAIRER = Controller()
