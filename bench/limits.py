"""The limit models (bump stops, a tyre that leaves the road): sweeps against scipy.

Printed side by side from one run (``make bench``): a 64 x 64 sweep of
``skyhook_limits`` (Csky x alpha) on the paper's Step(0.3), where the wheel
flies and the stops engage, against scipy on a sample of the same points, the
equations written as a scipy user would:

- RK45 over the whole run, max/min in the right-hand side (the kinks left to
  its step-size control);
- RK45 mode by mode, with terminal events at the three switching surfaces
  (a contact, a lift-off), restarted at each.

Each with the peak sprung displacement's error against a tight event-driven
DOP853 run of the same point.
"""

from __future__ import annotations

import statistics

import numpy as np
from dopri5_vs_scipy import _time
from scipy.integrate import solve_ivp

import runner
from runner.roads import Step

T_END, RTOL, ATOL, HEIGHT = 3.0, 1e-6, 1e-9, 0.3
GRID = {"Csky": np.linspace(500, 10000, 64), "alpha": np.linspace(0, 1, 64)}


def skyhook_limits(p: dict):
    """(f(x, flags), surfaces, f_max(t, x)): the model in a mode (the upper stop, the
    lower stop, the wheel flying), its three switching functions (each > 0 while its
    flag is set), and the whole model with max/min."""
    Ms, Mu, Ks, Kt, X, Kbs = (p[k] for k in ("Ms", "Mu", "Ks", "Kt", "x_def_max", "Kbs"))
    W, c_rel, c_sky = (Ms + Mu) * p["g"], p["alpha"] * p["Csky"], (1 - p["alpha"]) * p["Csky"]

    def accelerations(x, stop, tyre):
        xs, xu, vs, vu = x
        inner = -Ks * (xs - xu) - c_rel * (vs - vu) + stop
        return [vs, vu, (inner - c_sky * vs) / Ms, (-inner + tyre) / Mu]

    def f(x, upper, lower, flying):
        d = x[0] - x[1]
        stop = -Kbs * ((d - X) * upper + (d + X) * lower)
        return accelerations(x, stop, -W if flying else Kt * (HEIGHT - x[1]))

    def f_max(t, x):
        d = x[0] - x[1]
        stop = -Kbs * (max(d - X, 0.0) + min(d + X, 0.0))
        return accelerations(x, stop, max(Kt * (HEIGHT - x[1]), -W))

    surfaces = (lambda x: x[0] - x[1] - X, lambda x: x[1] - x[0] - X,
                lambda x: -(Kt * (HEIGHT - x[1]) + W))
    return f, surfaces, f_max


def event_driven(p: dict, method: str, rtol: float, atol: float) -> float:
    """Peak |xs| of a mode-by-mode run with terminal events."""
    f, surfaces, _ = skyhook_limits(p)
    flags, x, t, peak = [False, False, False], np.zeros(4), 0.0, 0.0
    while t < T_END:
        events = []
        for k, s in enumerate(surfaces):
            def event(_, y, s=s, k=k):
                return s(y) if flags[k] else -s(y)
            event.terminal, event.direction = True, -1
            events.append(event)
        sol = solve_ivp(lambda _, y: f(y, *flags), (t, T_END), x, method=method, rtol=rtol,
                        atol=atol, events=events, dense_output=True)
        if sol.t[-1] > t:
            peak = max(peak, np.max(np.abs(sol.sol(np.linspace(t, sol.t[-1], 2001))[0])))
        t, x = sol.t[-1], sol.y[:, -1]
        if sol.status == 1:
            k = [len(e) > 0 for e in sol.t_events].index(True)
            flags[k] = not flags[k]
    return peak


def with_max(p: dict) -> float:
    """Peak |xs| of one RK45 run over the whole interval, max/min in the right-hand side."""
    *_, f_max = skyhook_limits(p)
    sol = solve_ivp(f_max, (0, T_END), np.zeros(4), method="RK45", rtol=RTOL, atol=ATOL,
                    dense_output=True)
    return float(np.max(np.abs(sol.sol(np.linspace(0, T_END, 30001))[0])))


def main(sample: int = 8, rounds: int = 3) -> None:
    road = Step(HEIGHT)
    res = runner.sweep("skyhook_limits", road, T_END, GRID, metrics=True, progress=False)
    picks = np.random.default_rng(0).choice(len(res), size=sample, replace=False)
    base = runner.default_params("skyhook_limits")
    points = [{**base, "Csky": res["Csky"][i], "alpha": res["alpha"][i]} for i in picks]
    exact = [event_driven(p, "DOP853", 1e-12, 1e-14) for p in points]
    errors = {
        "runner": max(abs(e - res["peak_xs"][i]) for e, i in zip(exact, picks)),
        "RK45, max/min": max(abs(e - with_max(p)) for e, p in zip(exact, points)),
        "RK45, events": max(abs(e - event_driven(p, "RK45", RTOL, ATOL))
                            for e, p in zip(exact, points)),
    }
    ours, naive, evented = [], [], []
    for _ in range(rounds):  # alternating, so drifts of the machine hit all three
        ours.append(_time(lambda: runner.sweep("skyhook_limits", road, T_END, GRID,
                                               progress=False)) / len(res))
        naive.append(statistics.median(_time(lambda p=p: with_max(p)) for p in points))
        evented.append(statistics.median(_time(lambda p=p: event_driven(p, "RK45", RTOL, ATOL))
                                         for p in points))
    flying = np.mean(res["airborne_time"] > 0)
    stops = np.mean(res["bump_stop_impacts"] > 0)
    print(f"skyhook_limits 64 x 64 (Csky 500-10000 N s/m x alpha 0-1), Step({HEIGHT}), "
          f"0-{T_END:g} s: the wheel flies in {flying:.0%} of the points, the stops engage "
          f"in {stops:.0%} ({rounds} alternating rounds, median of {sample} scipy points)")
    o = statistics.median(ours)
    print(f"   runner.sweep, default threads      {o * 1e6:8.1f} us/trajectory"
          f"   peak xs error {errors['runner']:.1e} m")
    for label, times in (("RK45, max/min", naive), ("RK45, events", evented)):
        t = statistics.median(times)
        ratios = [a / b for a, b in zip(times, ours)]
        print(f"   scipy {label:28s} {t * 1e3:8.2f} ms/trajectory   ratio "
              f"{statistics.median(ratios):5.0f}x (rounds {min(ratios):.0f}-"
              f"{max(ratios):.0f}x)   peak xs error {errors[label]:.1e} m")


if __name__ == "__main__":
    main()
