"""Cost of ``runner.rhs``: nanoseconds per lane on 10^4 lanes, and one single-lane call.

Run with ``make bench`` (or ``python bench/rhs.py``). Medians over repeats;
CasADi's own Python call of the same function is printed for comparison.
"""

from __future__ import annotations

import statistics
import time
import timeit

import numpy as np

import runner
from derive.to_casadi import casadi_functions


def _median_seconds(call, number: int, repeat: int = 15) -> float:
    return statistics.median(timeit.repeat(call, number=number, repeat=repeat)) / number


def _model_row(model: str) -> str:
    f = runner.rhs(model)
    info = runner.MANIFEST["models"][runner.MODELS.index(model)]
    p = np.array([runner.default_params(model)[n] for n in f.parameter_names])
    rng = np.random.default_rng(0)
    lanes = 10_000
    x = rng.normal(size=(lanes, len(info["states"])))
    u = rng.normal(size=(lanes, len(info["inputs"])))
    pl = np.tile(p, (lanes, 1))
    f(x, u, pl)  # warm up
    per_lane = _median_seconds(lambda: f(x, u, pl), number=200) / lanes
    x1, u1 = x[0].copy(), u[0].copy()
    single = _median_seconds(lambda: f(x1, u1, p), number=20_000)
    cf = casadi_functions(model)["rhs"]
    casadi_call = _median_seconds(lambda: cf(x1, u1, p), number=2_000)
    return f"{model:<22}{per_lane * 1e9:>20.1f}{single * 1e6:>18.2f}{casadi_call * 1e6:>28.1f}"


def warm_up(seconds: float = 0.5) -> None:
    """Spin the CPU so that the first measurement does not pay for its clock ramp."""
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        sum(range(1000))


def main() -> None:
    warm_up()
    print("runner.rhs: generated C through ctypes (median of 15 repeats)")
    print(f"{'model':<22}{'ns/lane (1e4 lanes)':>20}{'single call [us]':>18}"
          f"{'casadi.Function call [us]':>28}")
    for model in runner.MODELS:
        print(_model_row(model))


if __name__ == "__main__":
    main()
