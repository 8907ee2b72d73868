"""Random and measured roads at constant cost, against scipy on the same problems.

Printed side by side from one run (``make bench``):

1. passive, 250 s on ``ISO8608("C", 20.0, 5000.0, seed=11)``: ``runner.simulate``,
   its cost per right-hand-side evaluation against a ``Sine`` road's in the
   same run, and scipy RK45 on the same road (scipy's CubicSpline through the
   same samples, the paper's equations in Python) over its first 25 s;
2. a 16 x 16 sky-hook grid (Csky 500-10000 N s/m, alpha 0-1) with
   ``metrics=True`` on ``ISO8608("C", 20.0, 1200.0, seed=1)``, 60 s, against
   scipy RK45 plus the same metrics on two of its points;
3. ``runner.stationary_metrics`` against the 200 s time-domain run whose RMS
   values approach it.
"""

from __future__ import annotations

import statistics
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline

import runner
from runner.comfort import weighted_rms
from runner.roads import ISO8608, Sine

RTOL, ATOL = 1e-6, 1e-9


def _time(call) -> float:
    start = time.perf_counter()
    call()
    return time.perf_counter() - start


def _paper_rhs(model: str, params: dict, road) -> callable:
    """Paper eqs. 1-2 or 3-4 in plain Python, the road from scipy's spline of the samples."""
    p = {**runner.PAPER_PARAMS, **params}
    knots = road.pieces.knots
    x = np.append(knots, road.length)
    z = np.append(road.pieces.coef[:, 0], road.pieces.coef[0, 0])
    spline = CubicSpline(x, z, bc_type="periodic")
    level = float(spline(0.0))
    Ms, Mu, Ks, Kt = p["Ms"], p["Mu"], p["Ks"], p["Kt"]
    c_between = p["Cs"] if model == "passive" else p["alpha"] * p["Csky"]
    c_sky = 0.0 if model == "passive" else (1 - p["alpha"]) * p["Csky"]
    speed, length = road.speed, road.length

    def f(t, y):  # (also over arrays: t (n,), y (4, n))
        xs, xu, vs, vu = y
        xr = spline((speed * t) % length) - level
        between = Ks * (xs - xu) + c_between * (vs - vu)
        return np.array([vs, vu, (-c_sky * vs - between) / Ms, (between + Kt * (xr - xu)) / Mu])
    return f


def long_road(repeats: int = 5, scipy_span: float = 25.0) -> None:
    iso = ISO8608("C", 20.0, 5000.0, seed=11)
    sine = Sine(0.01, 1.5)
    runner.simulate("passive", iso, 1.0)  # builds (and caches) the realisation
    times = {"iso": [], "sine": []}
    for _ in range(repeats):  # alternating, so drifts of the machine hit both
        times["iso"].append(_time(lambda: runner.simulate("passive", iso, 250.0)))
        times["sine"].append(_time(lambda: runner.simulate("passive", sine, 250.0)))
    sol_iso = runner.simulate("passive", iso, 250.0)
    sol_sine = runner.simulate("passive", sine, 250.0)
    per_fev = {k: statistics.median(v) / s.nfev
               for (k, v), s in zip(times.items(), (sol_iso, sol_sine))}
    f = _paper_rhs("passive", {}, iso)
    scipy_time = _time(lambda: solve_ivp(f, (0, scipy_span), np.zeros(4), rtol=RTOL, atol=ATOL))
    ref = solve_ivp(f, (0, scipy_span), np.zeros(4), rtol=RTOL, atol=ATOL, dense_output=True)
    t = np.linspace(0.0, scipy_span, 2501)
    ours = runner.simulate("passive", iso, scipy_span, t_eval=t, rtol=1e-10, atol=1e-13)
    iso_s = statistics.median(times["iso"])
    print("1. passive, 250 s on ISO8608('C', 20.0, 5000.0, seed=11) (14 096 lines), "
          f"rtol {RTOL:g} (median of {repeats})")
    print(f"   runner.simulate       {iso_s:8.3f} s   status {sol_iso.status}, nfev "
          f"{sol_iso.nfev}, {per_fev['iso'] * 1e9:.0f} ns per evaluation")
    print(f"   same run on Sine      {statistics.median(times['sine']):8.3f} s   nfev "
          f"{sol_sine.nfev}, {per_fev['sine'] * 1e9:.0f} ns per evaluation: ISO/Sine "
          f"{per_fev['iso'] / per_fev['sine']:.2f}x")
    scaled = scipy_time * 250.0 / scipy_span
    print(f"   scipy RK45, same road {scaled:8.1f} s   (its first {scipy_span:g} s took "
          f"{scipy_time:.1f} s, scaled): ratio scipy/runner {scaled / iso_s:.0f}x; states "
          f"agree to {np.max(np.abs(ref.sol(t) - ours.y)) / np.max(np.abs(ours.y)):.1e}")


def grid_metrics(repeats: int = 3, sample: int = 2) -> None:
    road = ISO8608("C", 20.0, 1200.0, seed=1)
    grid = {"Csky": np.linspace(500, 10000, 16), "alpha": np.linspace(0, 1, 16)}
    runner.sweep("skyhook", road, 1.0, {"Csky": [1500.0]}, metrics=True, progress=False)
    times = {None: [], 1: []}
    for _ in range(repeats):
        for threads in (None, 1):
            times[threads].append(_time(lambda th=threads: runner.sweep(
                "skyhook", road, 60.0, grid, metrics=True, threads=th, progress=False)))
    res = runner.sweep("skyhook", road, 60.0, grid, metrics=True, progress=False)
    picks = np.random.default_rng(0).choice(len(res), size=sample, replace=False)
    scipy_times, worst = [], 0.0
    t = np.linspace(0.0, 60.0, 60001)  # 1 kHz, as the runner's metrics
    for i in picks:  # what a scipy user writes: solve_ivp at 1 kHz, then numpy
        f = _paper_rhs("skyhook", {"Csky": res["Csky"][i], "alpha": res["alpha"][i]}, road)
        start = time.perf_counter()
        ref = solve_ivp(f, (0, 60.0), np.zeros(4), rtol=RTOL, atol=ATOL, t_eval=t)
        acc = f(t, ref.y)[2]
        values = {"rms_deflection": np.sqrt(np.mean((ref.y[0] - ref.y[1]) ** 2)),
                  "rms_body_acc_wk": weighted_rms(acc, t[1] - t[0])}
        scipy_times.append(time.perf_counter() - start)
        worst = max(worst, *(abs(v / res[k][i] - 1) for k, v in values.items()))
    ours = statistics.median(times[None])
    per_point = statistics.median(scipy_times)
    print(f"2. 16 x 16 sky-hook grid, metrics=True, ISO8608('C', 20.0, 1200.0, seed=1), 60 s "
          f"(median of {repeats})")
    print(f"   runner.sweep, default threads {ours:7.2f} s   "
          f"({ours / len(res) * 1e3:.1f} ms/point)")
    print(f"   runner.sweep, 1 thread        {statistics.median(times[1]):7.2f} s")
    print(f"   scipy RK45 at 1 kHz + numpy   {per_point * len(res):7.1f} s   (from {sample} "
          f"points, {per_point:.1f} s each): ratio scipy/runner {per_point * len(res) / ours:.0f}x;"
          f" metrics agree to {worst:.1e}")


def stationary(repeats: int = 200) -> None:
    road = ISO8608("C", 20.0, 4000.0, seed=1)
    runner.stationary_metrics("skyhook", road)
    call = statistics.median(_time(lambda: runner.stationary_metrics("skyhook", road))
                             for _ in range(repeats))
    start = time.perf_counter()
    measured = runner.metrics(runner.simulate("skyhook", road, 200.0), t_start=10.0)
    run = time.perf_counter() - start
    exact = runner.stationary_metrics("skyhook", road)
    gap = max(abs(measured[k] / v - 1) for k, v in exact.items())
    print("3. stationary RMS of the sky-hook on ISO 8608 class C at 20 m/s")
    print(f"   runner.stationary_metrics      {call * 1e3:7.3f} ms per call (median of {repeats})")
    print(f"   200 s run + runner.metrics     {run * 1e3:7.1f} ms: ratio {run / call:.0f}x; "
          f"its RMS values within {gap:.2%} of the exact ones")


def main() -> None:
    long_road()
    grid_metrics()
    stationary()


if __name__ == "__main__":
    main()
