"""The models beyond the quarter car: sweep speed per lane-step, and ``register``'s cost.

Printed side by side from one run (``make bench``):

1. ns per lane-step (attempted steps of all lanes) of single-threaded 64 x 64
   sweeps: the sky-hook on Step(0.1) (the quarter car's reference) and the half
   car on a bump at 10 m/s (Csf x Csr), best of the rounds;
2. the 64 x 64 half-car sweep against scipy RK45 on a sample of the same points,
   the equations written as a scipy user would (the rear road delayed), per
   trajectory, with the default threads;
3. ``runner.register`` of examples/user_model.py's model: cold (an empty cache:
   derive, generate, compile) and cached (a fresh process loading the library).
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from dopri5_vs_scipy import _time
from scipy.integrate import solve_ivp

import runner
from runner.roads import Bump, Step

T_END, RTOL, ATOL = 3.0, 1e-6, 1e-9
BUMP = (0.05, 1.0, 10.0)  # height [m], length [m], speed [m/s]
HALF_GRID = {"Csf": np.linspace(500, 5000, 64), "Csr": np.linspace(500, 5000, 64)}
SKY_GRID = {"Csky": np.linspace(500, 10000, 64), "alpha": np.linspace(0, 1, 64)}
ROOT = Path(__file__).resolve().parents[1]


def bump(t: float) -> float:
    """The 1-cos bump of :data:`BUMP` at time t [s], written out."""
    height, length, speed = BUMP
    return 0.5 * height * (1 - np.cos(2 * np.pi * speed * t / length)) \
        if 0 <= t <= length / speed else 0.0


def half_car(p: dict):
    """The half car as a scipy user writes it: small angles, the rear road delayed."""
    delay = (p["lf"] + p["lr"]) / BUMP[2]

    def f(t, x):
        zb, th, xuf, xur, vb, om, vuf, vur = x
        ff = -p["Ksf"] * (zb + p["lf"] * th - xuf) - p["Csf"] * (vb + p["lf"] * om - vuf)
        fr = -p["Ksr"] * (zb - p["lr"] * th - xur) - p["Csr"] * (vb - p["lr"] * om - vur)
        return [vb, om, vuf, vur, (ff + fr) / p["Mb"], (p["lf"] * ff - p["lr"] * fr) / p["Iy"],
                (-ff + p["Ktf"] * (bump(t) - xuf)) / p["Muf"],
                (-fr + p["Ktr"] * (bump(t - delay) - xur)) / p["Mur"]]
    return f


def ns_per_lane_step(model: str, road, grid: dict, rounds: int = 5) -> float:
    """Best single-threaded time of a sweep over its attempted lane-steps [ns]."""
    res = runner.sweep(model, road, T_END, grid, threads=1, progress=False)
    steps = float(np.sum(res["naccept"] + res["nreject"]))
    best = min(_time(lambda: runner.sweep(model, road, T_END, grid, threads=1,
                                          progress=False)) for _ in range(rounds))
    return best / steps * 1e9


def lane_steps() -> None:
    print("1. single-threaded 64 x 64 sweeps, ns per attempted lane-step (best of 5)")
    for label, model, road, grid in (
            ("skyhook, Step(0.1)", "skyhook", Step(0.1), SKY_GRID),
            ("half_car, Bump(0.05, 1, 10 m/s)", "half_car", Bump(*BUMP), HALF_GRID)):
        print(f"   {label:34s} {ns_per_lane_step(model, road, grid):6.1f} ns")


def half_car_against_scipy(sample: int = 8, rounds: int = 3) -> None:
    road = Bump(*BUMP)
    res = runner.sweep("half_car", road, T_END, HALF_GRID, progress=False)
    picks = np.random.default_rng(0).choice(len(res), size=sample, replace=False)
    base = runner.default_params("half_car")
    problems = [half_car({**base, "Csf": res["Csf"][i], "Csr": res["Csr"][i]}) for i in picks]

    def peak_pitch(f, **tolerances) -> float:
        sol = solve_ivp(f, (0, T_END), np.zeros(8), dense_output=True, **tolerances)
        return float(np.max(np.abs(sol.sol(np.linspace(0, T_END, 30001))[1])))

    exact = [peak_pitch(f, rtol=1e-10, atol=1e-12, max_step=0.01) for f in problems]
    ours_error = max(abs(e - res["peak_theta"][i]) for e, i in zip(exact, picks))
    theirs_error = max(abs(e - peak_pitch(f, rtol=RTOL, atol=ATOL))
                       for e, f in zip(exact, problems))
    ours, theirs = [], []
    for _ in range(rounds):
        ours.append(_time(lambda: runner.sweep("half_car", road, T_END, HALF_GRID,
                                               progress=False)) / len(res))
        theirs.append(statistics.median(_time(lambda f=f: solve_ivp(
            f, (0, T_END), np.zeros(8), method="RK45", rtol=RTOL, atol=ATOL))
            for f in problems))
    ratios = [t / o for o, t in zip(ours, theirs)]
    print(f"2. half_car 64 x 64 (Csf x Csr 500-5000 N s/m), Bump(0.05, 1, 10 m/s), 0-3 s "
          f"({rounds} alternating rounds)")
    print(f"   scipy RK45 (median of {sample} points)   "
          f"{statistics.median(theirs) * 1e3:8.2f} ms/trajectory")
    print(f"   runner.sweep, default threads {statistics.median(ours) * 1e6:8.1f} us/trajectory"
          f"   ratio {statistics.median(ratios):5.0f}x (rounds: {min(ratios):.0f}-"
          f"{max(ratios):.0f}x)")
    print(f"   peak pitch against a tight scipy run on the sample: runner {ours_error:.1e}, "
          f"scipy RK45 {theirs_error:.1e} rad")


REGISTER = """
import sys, time
sys.path.insert(0, {examples!r})
import user_model, runner
start = time.perf_counter()
runner.register(user_model.definition("bench_quarter_seat"))
print(time.perf_counter() - start)
"""


def register() -> None:
    script = REGISTER.format(examples=str(ROOT / "examples"))
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "QUARTERCAR_CACHE": cache}
        times = [float(subprocess.run([sys.executable, "-c", script], env=env, check=True,
                                      capture_output=True, text=True).stdout)
                 for _ in range(2)]
    print(f"3. runner.register(examples/user_model.py's model): cold {times[0]:.2f} s "
          f"(derive, generate, compile), cached {times[1] * 1e3:.1f} ms (a fresh process)")


def main() -> None:
    lane_steps()
    half_car_against_scipy()
    register()


if __name__ == "__main__":
    main()
