"""The runner against scipy's solve_ivp(RK45) on the paper's sky-hook step response.

Printed side by side from one run (``make bench``):

1. one trajectory: ``runner.simulate`` against scipy RK45 with the paper's
   equations written as plain Python (what a scipy user writes), same
   tolerances, alternating repeats, median ratio;
2. a 64 x 64 sweep (Csky 500-10000 N s/m, alpha 0-1), Step(0.1), 0-3 s, with
   ``runner.sweep`` (one thread, and the default threads) against scipy RK45
   on a sample of the same points, per trajectory;
3. peak memory (max RSS) of a 10^5-lane sweep, in a fresh process.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

import runner
from runner.roads import Step

T_END, HEIGHT, RTOL, ATOL = 3.0, 0.1, 1e-6, 1e-9


def paper_skyhook(params: dict):
    """Paper eqs. 3-4 as a plain Python right-hand side for scipy."""
    Ms, Mu, Ks, Kt = params["Ms"], params["Mu"], params["Ks"], params["Kt"]
    Csky, alpha = params["Csky"], params["alpha"]

    def f(t, y):
        xs, xu, vs, vu = y
        xr = HEIGHT
        return [vs, vu,
                (-(1 - alpha) * Csky * vs - Ks * (xs - xu) - alpha * Csky * (vs - vu)) / Ms,
                (alpha * Csky * (vs - vu) + Ks * (xs - xu) + Kt * (xr - xu)) / Mu]
    return f


def _time(call) -> float:
    start = time.perf_counter()
    call()
    return time.perf_counter() - start


def single_trajectory(repeats: int = 21) -> None:
    f = paper_skyhook(runner.PAPER_PARAMS)
    road = Step(HEIGHT)
    ours, theirs = [], []
    for _ in range(repeats):  # alternating, so drifts of the machine hit both
        ours.append(_time(lambda: runner.simulate("skyhook", road, T_END, rtol=RTOL, atol=ATOL)))
        theirs.append(_time(lambda: solve_ivp(f, (0, T_END), np.zeros(4), method="RK45",
                                              rtol=RTOL, atol=ATOL)))
    sol = runner.simulate("skyhook", road, T_END, rtol=RTOL, atol=ATOL)
    ref = solve_ivp(f, (0, T_END), np.zeros(4), method="RK45", rtol=RTOL, atol=ATOL)
    ratios = [t / o for o, t in zip(ours, theirs)]
    print("1. one trajectory, sky-hook Step(0.1), 0-3 s, rtol 1e-6, atol 1e-9 "
          f"(median of {repeats} alternating repeats)")
    print(f"   runner.simulate  {statistics.median(ours) * 1e3:8.2f} ms   nfev {sol.nfev}")
    print(f"   scipy RK45       {statistics.median(theirs) * 1e3:8.2f} ms   nfev {ref.nfev}")
    print(f"   ratio scipy/runner (median of per-repeat ratios): {statistics.median(ratios):.1f}x")
    print(f"   end states differ by {np.max(np.abs(sol.y[:, -1] - ref.y[:, -1])):.1e}")


def sweep(sample: int = 16, rounds: int = 5) -> None:
    grid = {"Csky": np.linspace(500, 10000, 64), "alpha": np.linspace(0, 1, 64)}
    road = Step(HEIGHT)
    runner.sweep("skyhook", road, T_END, {"Csky": [1500.0]}, progress=False)  # warm up
    res = runner.sweep("skyhook", road, T_END, grid, progress=False)
    picks = np.random.default_rng(0).choice(4096, size=sample, replace=False)
    problems = [paper_skyhook({**runner.PAPER_PARAMS, "Csky": res["Csky"][i],
                               "alpha": res["alpha"][i]}) for i in picks]
    worst = 0.0
    for i, f in zip(picks, problems):
        ref = solve_ivp(f, (0, T_END), np.zeros(4), method="RK45", rtol=RTOL, atol=ATOL,
                        dense_output=True)
        dense = ref.sol(np.linspace(0, T_END, 30001))
        worst = max(worst, abs(np.max(np.abs(dense[0])) - res["peak_xs"][i]))
    # rounds alternate the runner's sweeps and scipy on the sample, so that drifts of
    # the machine hit both; the ratio is the median of the rounds' ratios
    times = {1: [], None: [], "scipy": []}
    for _ in range(rounds):
        for threads in (1, None):
            elapsed = _time(lambda th=threads: runner.sweep(
                "skyhook", road, T_END, grid, rtol=RTOL, atol=ATOL, threads=th, progress=False))
            times[threads].append(elapsed / 4096)
        times["scipy"].append(statistics.median(
            _time(lambda f=f: solve_ivp(f, (0, T_END), np.zeros(4), method="RK45", rtol=RTOL,
                                        atol=ATOL)) for f in problems))
    print("2. sweep 64 x 64 (Csky 500-10000, alpha 0-1), sky-hook Step(0.1), 0-3 s "
          f"({rounds} alternating rounds)")
    print(f"   scipy RK45 (median of {sample} sampled points)  "
          f"{statistics.median(times['scipy']) * 1e3:8.2f} ms/trajectory")
    for threads in (1, None):
        label = "1 thread" if threads == 1 else "default threads"
        ratios = [s / o for s, o in zip(times["scipy"], times[threads])]
        print(f"   runner.sweep, {label:<16} {statistics.median(times[threads]) * 1e6:8.1f} "
              f"us/trajectory   ratio {statistics.median(ratios):5.0f}x "
              f"(rounds: {min(ratios):.0f}-{max(ratios):.0f}x)")
    print(f"   peak_xs vs scipy's dense output on the sample: max difference {worst:.1e} m")


MEMORY_SCRIPT = """
import numpy as np, runner
from runner.roads import Step

def high_water_mb():  # VmHWM: peak resident memory of this process (reset by exec)
    with open("/proc/self/status") as status:
        line = next(l for l in status if l.startswith("VmHWM:"))
    return int(line.split()[1]) / 1024

base = high_water_mb()
n = 100_000
grid = {"Csky": np.linspace(500, 10000, 400), "alpha": np.linspace(0, 1, n // 400)}
res = runner.sweep("skyhook", Step(0.1), 3.0, grid, progress=False)
assert len(res) == n and np.all(res["status"] == 0)
print(base, high_water_mb())
"""


def memory() -> None:
    start = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", MEMORY_SCRIPT], check=True, capture_output=True,
                         text=True).stdout.split()
    base, peak = map(float, out)
    print(f"3. 10^5-lane sweep (sky-hook, Step(0.1), 0-3 s): peak RSS {peak:.0f} MB "
          f"(of which {base:.0f} MB after import), {time.perf_counter() - start:.1f} s")


def main() -> None:
    single_trajectory()
    sweep()
    memory()


if __name__ == "__main__":
    main()
