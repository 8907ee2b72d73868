"""The Dormand-Prince tableau: exact order conditions and observed convergence order."""

import itertools
from fractions import Fraction

import numpy as np
import pytest

from derive.tableau import DOPRI5, HAIRER, ButcherTableau, Controller


def _trees_conditions(a, b, c, order):
    """All order conditions of a Runge-Kutta method up to ``order`` (the
    elementary weights of the rooted trees, Hairer-Norsett-Wanner Table II.2.2)."""
    s = len(c)
    A = [[Fraction(x) for x in row] for row in a]
    C = [Fraction(x) for x in c]
    B = [Fraction(x) for x in b]

    def dot(u, v):
        return sum(x * y for x, y in zip(u, v))

    def Amul(v):
        return [dot(A[i], v) for i in range(s)]

    def cpow(k):
        return [ci**k for ci in C]

    def had(*vs):
        return [np.prod([v[i] for v in vs]) for i in range(s)]

    one = [Fraction(1)] * s
    conds = {
        1: [(dot(B, one), Fraction(1))],
        2: [(dot(B, C), Fraction(1, 2))],
        3: [(dot(B, cpow(2)), Fraction(1, 3)), (dot(B, Amul(C)), Fraction(1, 6))],
        4: [(dot(B, cpow(3)), Fraction(1, 4)), (dot(B, had(C, Amul(C))), Fraction(1, 8)),
            (dot(B, Amul(cpow(2))), Fraction(1, 12)), (dot(B, Amul(Amul(C))), Fraction(1, 24))],
        5: [(dot(B, cpow(4)), Fraction(1, 5)), (dot(B, had(cpow(2), Amul(C))), Fraction(1, 10)),
            (dot(B, had(C, Amul(cpow(2)))), Fraction(1, 15)),
            (dot(B, had(C, Amul(Amul(C)))), Fraction(1, 30)),
            (dot(B, had(Amul(C), Amul(C))), Fraction(1, 20)),
            (dot(B, Amul(cpow(3))), Fraction(1, 20)),
            (dot(B, Amul(had(C, Amul(C)))), Fraction(1, 40)),
            (dot(B, Amul(Amul(cpow(2)))), Fraction(1, 60)),
            (dot(B, Amul(Amul(Amul(C)))), Fraction(1, 120))],
    }
    return [cond for k in range(1, order + 1) for cond in conds[k]]


def test_fifth_order_solution_satisfies_all_17_conditions_exactly():
    conditions = _trees_conditions(DOPRI5.a, DOPRI5.b, DOPRI5.c, 5)
    assert len(conditions) == 17
    for got, expected in conditions:
        assert got == expected


def test_embedded_solution_is_of_order_four_and_not_five():
    b_hat = [b - e for b, e in zip(DOPRI5.b, DOPRI5.e)]
    for got, expected in _trees_conditions(DOPRI5.a, b_hat, DOPRI5.c, 4):
        assert got == expected
    fifth = _trees_conditions(DOPRI5.a, b_hat, DOPRI5.c, 5)[8:]
    assert any(got != expected for got, expected in fifth)
    assert sum(DOPRI5.e) == 0


def test_dense_output_is_continuous_and_of_order_four_at_the_midpoint():
    # CONTD5's weights at theta = 1/2 (r2 = b, r3 = e1 - b, r4 = 2b - e1 - e7, r5 = d)
    # satisfy the order conditions up to 4 for a step of theta h.
    n = DOPRI5.stages
    b = np.array(DOPRI5.b_, dtype=float)
    d = np.array(DOPRI5.d_, dtype=float)
    e7 = np.eye(n)[n - 1]
    e1 = np.eye(n)[0]
    theta = 0.5  # CONTD5 weights: y + h * w . k
    w = (theta * b + theta * (1 - theta) * (e1 - b)
         + theta**2 * (1 - theta) * (2 * b - e1 - e7) + theta**2 * (1 - theta) ** 2 * d)
    c = DOPRI5.c_
    a = DOPRI5.a_
    assert np.isclose(w.sum(), theta)
    assert np.isclose(w @ c, theta**2 / 2)
    assert np.isclose(w @ c**2, theta**3 / 3)
    assert np.isclose(w @ (a @ c), theta**3 / 6)
    assert np.isclose(w @ c**3, theta**4 / 4)
    assert np.isclose(w @ (c * (a @ c)), theta**4 / 8)
    assert np.isclose(w @ (a @ c**2), theta**4 / 12)
    assert np.isclose(w @ (a @ (a @ c)), theta**4 / 24)


def _fixed_step(f, y0, t1, steps):
    h = t1 / steps
    y, t = np.array(y0, float), 0.0
    a, b, c = DOPRI5.a_, DOPRI5.b_, DOPRI5.c_
    for _ in range(steps):
        k = np.zeros((DOPRI5.stages, len(y)))
        for i in range(DOPRI5.stages):
            k[i] = f(t + c[i] * h, y + h * a[i, :i] @ k[:i])
        y, t = y + h * b @ k, t + h
    return y


def test_fixed_step_convergence_is_fifth_order():
    def f(t, y):  # a damped oscillator with a forcing term
        return np.array([y[1], -4 * y[0] - 0.5 * y[1] + np.cos(t)])

    reference = _fixed_step(f, [1.0, 0.0], 2.0, 4096)
    errors = [np.abs(_fixed_step(f, [1.0, 0.0], 2.0, n) - reference).max() for n in (16, 32, 64)]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders > 4.7) and np.all(orders < 5.6), orders


def test_tableau_validation():
    good = dict(c=DOPRI5.c, a=DOPRI5.a, b=DOPRI5.b, e=DOPRI5.e, d=DOPRI5.d, order=5)
    with pytest.raises(ValueError, match="length 7"):
        ButcherTableau(**{**good, "b": DOPRI5.b[:-1]})
    bad_rows = [list(r) for r in DOPRI5.a]
    bad_rows[2][1] += Fraction(1, 10)
    with pytest.raises(ValueError, match="row 2 of a sums to"):
        ButcherTableau(**{**good, "a": tuple(map(tuple, bad_rows))})
    upper = [list(r) for r in DOPRI5.a]
    upper[1][3] = Fraction(1)
    with pytest.raises(ValueError, match="not strictly lower triangular"):
        ButcherTableau(**{**good, "a": tuple(map(tuple, upper))})
    with pytest.raises(ValueError, match="FSAL"):
        ButcherTableau(**{**good, "b": tuple(itertools.chain(DOPRI5.b[:-2], [Fraction(0)] * 2))})


def test_controller_constants_are_hairers():
    assert (HAIRER.safety, HAIRER.fac_min, HAIRER.fac_max, HAIRER.beta) == (0.9, 0.2, 10.0, 0.04)
    assert HAIRER.expo1 == pytest.approx(0.17)
    with pytest.raises(ValueError, match="beta"):
        Controller(beta=0.3)
