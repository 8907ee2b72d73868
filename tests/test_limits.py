"""The limit models: bump stops and a tyre that leaves the road, integrated mode by mode.

References: an event-driven scipy DOP853 with the equations written here, the energy
balance, FMPy's CVode on the FMUs, and the base models they reduce to.
"""

from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import simpson, solve_ivp

import runner
import runner.fmu
from runner.roads import Sine, Step

LIMITS = ("passive_limits", "skyhook_limits")
ROOT = Path(__file__).resolve().parents[1]
#: the switches' orientation (derive.switches): set while the upper stop is engaged, the
#: lower stop is engaged, the wheel flies
UPPER, LOWER, FLYING = 1, 2, 4


def _switch_bits(model):
    """Which mode bit is which switch of ``model``, from its indicators in the manifest."""
    info = runner.MANIFEST["models"][runner.MODELS.index(model)]
    bits = {}
    for k, s in enumerate(info["switches"]):
        g = s["indicator"].replace(" ", "")
        name = ("upper" if g.startswith("-x_def_max+xs") else "lower" if
                g.startswith("-x_def_max-xs") else "flying" if "Kt*xu" in g else None)
        bits[name] = 1 << k
    return bits


def test_the_switches_are_the_stops_and_the_tyre():
    info = runner.MANIFEST["models"][runner.MODELS.index("skyhook_onoff_limits")]
    assert [s["discontinuous"] for s in info["switches"]] == [False, False, True, False]
    assert info["sliding"] == [2] and info["n_indicators"] == 6
    for model in LIMITS:
        assert _switch_bits(model) == {"upper": UPPER, "lower": LOWER, "flying": FLYING}
        info = runner.MANIFEST["models"][runner.MODELS.index(model)]
        assert not any(s["discontinuous"] for s in info["switches"])  # continuous forces


def _hand_written(model, p, xr):
    """The limit model's equations, written here, in a mode given by its flags."""
    Ms, Mu, Ks, Kt, X, Kbs, g = (p[k] for k in ("Ms", "Mu", "Ks", "Kt", "x_def_max", "Kbs", "g"))
    W = (Ms + Mu) * g  # the static tyre load

    def f(x, upper, lower, flying):
        xs, xu, vs, vu = x
        d = xs - xu
        stop = -Kbs * ((d - X) * upper + (d + X) * lower)  # on the sprung mass
        tyre = -W if flying else Kt * (xr - xu)  # dynamic tyre force on the wheel
        if model == "passive_limits":
            damper, sky = -p["Cs"] * (vs - vu), 0.0
        else:
            damper, sky = -p["alpha"] * p["Csky"] * (vs - vu), -(1 - p["alpha"]) * p["Csky"] * vs
        spring = -Ks * d
        return [vs, vu, (spring + damper + sky + stop) / Ms, (-spring - damper - stop + tyre) / Mu]

    surfaces = [lambda x: x[0] - x[1] - X, lambda x: -(x[0] - x[1]) - X,
                lambda x: -(Kt * (xr - x[1]) + W)]  # each > 0 while its flag is set
    return f, surfaces


def _event_driven(model, xr, t_end, t_eval):
    """scipy DOP853 mode by mode, terminal events at the three surfaces."""
    p = runner.default_params(model)
    f, surfaces = _hand_written(model, p, xr)
    flags, x, t = [False, False, False], np.zeros(4), 0.0
    switches, out = [], np.empty((4, len(t_eval)))
    while t < t_end:
        events = []
        for k, s in enumerate(surfaces):
            def event(_, y, s=s, k=k):
                return s(y) if flags[k] else -s(y)  # leaves the mode through zero
            event.terminal, event.direction = True, -1
            events.append(event)
        sol = solve_ivp(lambda _, y: f(y, *flags), (t, t_end), x, method="DOP853", rtol=1e-12,
                        atol=1e-14, events=events, dense_output=True)
        inside = (t_eval >= t) & (t_eval <= sol.t[-1])
        if inside.any():
            out[:, inside] = sol.sol(t_eval[inside])
        t, x = sol.t[-1], sol.y[:, -1]
        if sol.status == 1:
            crossed = [len(e) > 0 for e in sol.t_events].index(True)
            flags[crossed] = not flags[crossed]
            switches.append((t, crossed))
    return out, switches


@pytest.mark.parametrize("model", LIMITS)
def test_agrees_with_an_event_driven_scipy_reference_on_a_step(model):
    t = np.linspace(0.01, 3.0, 300)
    reference, switches = _event_driven(model, 0.3, 3.0, t)
    crossed = {k for _, k in switches}
    assert {0, 2} <= crossed  # the upper stop engages and the wheel flies
    sol = runner.simulate(model, Step(0.3), 3.0, t_eval=t, rtol=1e-11, atol=1e-14)
    scale = np.abs(reference).max(axis=1, keepdims=True)
    assert np.max(np.abs(sol.y - reference) / scale) < 1e-8  # measured: 3e-11
    dense = runner.simulate(model, Step(0.3), 3.0, rtol=1e-11, atol=1e-14).sol
    changes = dense.t_old[1:][np.diff(dense.modes) != 0]
    assert len(changes) == len(switches) >= 10
    # the switch instants (measured: within 4e-12 s)
    np.testing.assert_allclose(changes, [s for s, _ in switches], rtol=0, atol=1e-9)
    m = runner.metrics(runner.simulate(model, Step(0.3), 3.0))
    assert m["airborne_time"] > 0.1 and m["bump_stop_impacts"] >= 1 and m["lift_off"] == 1.0
    assert m["min_tire_force"] == pytest.approx(-m["static_load"], rel=1e-12)  # >= -(Ms+Mu) g


def _energy(model, sol, p, xr):
    """Stored energy (springs, stops, tyre) + dissipated energy, along a run [J]."""
    Ms, Mu, Ks, Kt, X, Kbs, g = (p[k] for k in ("Ms", "Mu", "Ks", "Kt", "x_def_max", "Kbs", "g"))
    W = (Ms + Mu) * g
    t = np.linspace(0.0, sol.t[-1], 200001)
    xs, xu, vs, vu = sol.sol(t)
    d = xs - xu
    over = np.maximum(np.abs(d) - X, 0.0)
    squeeze = xr - xu  # tyre compression from static equilibrium
    # the tyre's potential: 1/2 Kt s^2 while it pushes, then linear (the wheel's weight
    # share lifted: the dynamic force -W is constant while it flies)
    limit = -W / Kt
    tyre = np.where(squeeze >= limit, 0.5 * Kt * squeeze**2, 0.5 * Kt * limit**2
                    + W * (limit - squeeze))
    stored = 0.5 * Ms * vs**2 + 0.5 * Mu * vu**2 + 0.5 * Ks * d**2 + 0.5 * Kbs * over**2 + tyre
    if model == "passive_limits":
        power = p["Cs"] * (vs - vu) ** 2
    else:
        power = p["alpha"] * p["Csky"] * (vs - vu) ** 2 + (1 - p["alpha"]) * p["Csky"] * vs**2
    dissipated = np.concatenate([[0.0], [simpson(power[: i + 1], x=t[: i + 1])
                                         for i in range(2000, len(t), 2000)]])
    return stored[::2000], dissipated


@pytest.mark.parametrize("model", LIMITS)
def test_the_energy_balance_closes_along_a_run(model):
    # on a step the road is still after t = 0: the tyre's energy at the start (9450 J)
    # is stored in the springs, stops and tyre or dissipated by the dampers
    p = runner.default_params(model)
    sol = runner.simulate(model, Step(0.3), 3.0, rtol=1e-11, atol=1e-14)
    assert sol.nfev > 0 and runner.metrics(sol)["bump_stop_impacts"] >= 1
    stored, dissipated = _energy(model, sol, p, 0.3)
    start = 0.5 * p["Kt"] * 0.3**2
    assert stored[0] == pytest.approx(start)
    balance = stored + dissipated - start
    assert np.max(np.abs(balance)) < 1e-8 * start  # measured: 2e-11 of it
    assert dissipated[-1] > 0.5 * start  # most of it is gone after 3 s


@pytest.mark.parametrize("model", LIMITS)
def test_without_stops_or_lift_off_the_limit_model_is_its_base_model(model):
    base = model.removesuffix("_limits")
    t = np.linspace(0.01, 3.0, 200)
    for road in (Step(0.3), Sine(0.05, 8.0)):
        ours = runner.simulate(model, road, 3.0, t_eval=t, params={"Kbs": 0.0, "g": 1e6},
                               rtol=1e-10, atol=1e-13)
        theirs = runner.simulate(base, road, 3.0, t_eval=t, rtol=1e-10, atol=1e-13)
        scale = np.abs(theirs.y).max(axis=1, keepdims=True)
        assert np.max(np.abs(ours.y - theirs.y) / scale) < 1e-8  # measured: 2e-11
        assert np.all(ours.outputs["tire_contact"] == 1.0)
        np.testing.assert_allclose(ours.outputs["tire_force"], theirs.outputs["tire_force"],
                                   rtol=0, atol=1e-8 * np.abs(theirs.outputs["tire_force"]).max())


def test_the_on_off_law_with_limits_slides_and_reduces_to_the_on_off_law():
    # four switches, one of them (the law's) discontinuous: without stops or lift-off the
    # stops' and tyre's switches never change, and the motion is the on-off law's
    t = np.linspace(0.01, 2.0, 200)
    road = Sine(0.05, 2.0)
    ours = runner.simulate("skyhook_onoff_limits", road, 2.0, t_eval=t,
                           params={"Kbs": 0.0, "g": 1e6}, rtol=1e-10, atol=1e-13)
    theirs = runner.simulate("skyhook_onoff", road, 2.0, t_eval=t, rtol=1e-10, atol=1e-13)
    assert ours.nslide == theirs.nslide >= 1
    # (its law is switch 2: set 1 << 2, sliding 3 << 8; the on-off law's 1 and 1 << 8)
    law = ((ours.mode >> 2) & 1) | (((ours.mode >> 8) == 3) << 8)
    np.testing.assert_array_equal(law, theirs.mode)
    assert np.all((ours.mode & 0b1011) == 0)  # the stops free, the tyre on the road
    scale = np.abs(theirs.y).max(axis=1, keepdims=True)
    assert np.max(np.abs(ours.y - theirs.y) / scale) < 1e-8
    # with them, on the paper's 0.3 m step: it slides, hits the stops and flies
    sol = runner.simulate("skyhook_onoff_limits", Step(0.3), 3.0)
    m = runner.metrics(sol)
    assert sol.nslide >= 1 and m["bump_stop_impacts"] >= 1 and m["airborne_time"] > 0


@pytest.mark.slow
def test_a_users_piecewise_model_is_hybrid_with_no_code_of_its_own(tmp_path, monkeypatch):
    """A registered definition with a bump stop and a unilateral tyre (the derive API,
    nothing else) gets its switches, modes and events derived: it runs as passive_limits."""
    import dataclasses

    from derive import models

    monkeypatch.setenv("QUARTERCAR_CACHE", str(tmp_path))
    name = runner.register(dataclasses.replace(models.PASSIVE_LIMITS, name="my_limits"))
    from runner.compiled import check_model

    info = check_model(name)
    assert info["hybrid"] and runner.registry.definition(name).name == "my_limits"
    t = np.linspace(0.01, 3.0, 100)
    a = runner.simulate(name, Step(0.3), 3.0, t_eval=t)
    b = runner.simulate("passive_limits", Step(0.3), 3.0, t_eval=t)
    np.testing.assert_array_equal(a.y, b.y)
    np.testing.assert_array_equal(a.mode, b.mode)
    assert runner.metrics(a) == runner.metrics(b)
    assert info["switches"] == check_model("passive_limits")["switches"]


def test_a_grazing_stop_changes_nothing_and_a_short_contact_inside_a_step_is_found():
    road = Sine(0.03, 1.5)
    base = runner.sweep("passive", road, 4.0, {"Cs": [1500.0]}, threads=1)
    peak = float(base["max_deflection"][0])  # exact, over the dense output
    # tangent to the stop: it touches the surface, never crosses it; no event, same run
    t = np.linspace(0.01, 4.0, 100)
    touching = runner.simulate("passive_limits", road, 4.0, params={"x_def_max": peak},
                               t_eval=t, rtol=1e-10, atol=1e-13)
    plain = runner.simulate("passive", road, 4.0, t_eval=t, rtol=1e-10, atol=1e-13)
    np.testing.assert_allclose(touching.y, plain.y, rtol=0, atol=1e-9)
    assert np.all(touching.mode == 0)
    # a contact that begins and ends inside one step, between its check points: at a
    # coarse tolerance (steps of ~19 ms), the limit 1e-6 below the peak of the coarse
    # run's own dense output, the stops without force (Kbs = 0: the run is the passive
    # one up to the event). The deflection over the step is its dense output's quartic,
    # so the quartic through the indicator's five values finds the dip (without it, the
    # four check points miss it: measured), and the contact is located where the coarse
    # run's dense output crosses the limit
    from scipy.optimize import brentq

    tolerances = {"rtol": 1e-3, "atol": 1e-6}
    coarse_base = runner.simulate("passive", road, 4.0, **tolerances)
    coarse_peak = float(runner.sweep("passive", road, 4.0, {"Cs": [1500.0]}, threads=1,
                                     **tolerances)["max_deflection"][0])
    limit = (1 - 1e-6) * coarse_peak
    coarse = runner.simulate("passive_limits", road, 4.0, params={"x_def_max": limit,
                             "Kbs": 0.0, "g": 1e6}, **tolerances)
    engaged = np.flatnonzero((coarse.sol.modes & (UPPER | LOWER)) != 0)
    spans = np.diff(np.append(coarse.sol.t_old, 4.0))  # (steps cut at events end there)
    assert len(engaged) == 1 and spans[engaged[0]] < np.median(spans) / 50  # measured 1/117
    entry = coarse.sol.t_old[engaged[0]]
    k = np.searchsorted(coarse_base.sol.t_old, entry) - 1  # the base run's step holding it
    a = coarse_base.sol.t_old[k]

    def over(t):
        x = coarse_base.sol(t)
        return abs(x[0] - x[1]) - limit

    crossing = brentq(over, a, entry + 1e-5, xtol=1e-14)
    assert abs(entry - crossing) < 1e-9

@pytest.mark.slow
@pytest.mark.parametrize("model", LIMITS)
def test_fmpy_cvode_finds_the_events_at_the_same_times(tmp_path, model):
    fmpy = pytest.importorskip("fmpy")
    fmu = runner.fmu.build(model, tmp_path)
    signal = np.array([(0.0, 0.3), (3.0, 0.3)], dtype=[("time", float), ("xr", float)])
    res = fmpy.simulate_fmu(str(fmu), stop_time=3.0, input=signal, solver="CVode",
                            output=["xs", "xu", "tire_contact", "bump_stop_force"],
                            relative_tolerance=1e-11, output_interval=0.01)
    t = res["time"]
    events = t[1:][np.diff(t) == 0]  # FMPy records an event time before and after it
    dense = runner.simulate(model, Step(0.3), 3.0, rtol=1e-11, atol=1e-14).sol
    changes = dense.t_old[1:][np.diff(dense.modes) != 0]
    assert len(events) == len(changes) >= 10
    np.testing.assert_allclose(events, changes, rtol=0, atol=1e-8)  # measured: 6e-10 s
    assert set(res["tire_contact"]) == {0.0, 1.0} and np.any(res["bump_stop_force"] != 0)
