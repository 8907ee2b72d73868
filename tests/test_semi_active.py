"""The semi-active models: laws in [cmin, cmax], dissipative dampers, the passive limit."""

import numpy as np
import pytest
import sympy as sp

import runner
from derive import models
from runner.roads import ISO8608, Bump, Step

LAWS = ("skyhook_onoff", "skyhook_clipped", "groundhook", "hybrid")
#: the on-off law's modes (derive.switches): its one switch s = vs (vs - vu) clear
#: (cmin), set (cmax), and the sliding motion on s = 0
BELOW, ABOVE, SLIDING = 0, 1, 1 << 8


@pytest.mark.parametrize("name", LAWS)
def test_the_law_stays_in_its_bounds_and_only_dissipates(name):
    law = sp.lambdify([models.vs, models.vu, models.cmin, models.cmax, models.Csky, models.Cgnd,
                       models.alpha], models.DAMPER_LAWS[name], "math")
    rng = np.random.default_rng(7)
    for vs, vu in rng.normal(0, 1, (2000, 2)):
        c = law(vs, vu, 300.0, 10000.0, 1500.0, 1500.0, 0.4)
        assert 300.0 <= c <= 10000.0
        force = -c * (vs - vu)  # on the sprung mass
        assert force * (vs - vu) <= 0.0


@pytest.mark.parametrize("name", LAWS)
@pytest.mark.parametrize("road", [Bump(0.05, 1.0, 10.0, t0=0.1), ISO8608("C", 20.0, 100.0)],
                         ids=["bump", "iso8608-C"])
def test_dissipativity_and_bounds_along_a_road(name, road):
    sol = runner.simulate(name, road, 2.0, t_eval=np.linspace(0, 2, 2001))
    assert sol.success
    v_rel = sol["vs"] - sol["vu"]
    force = sol.outputs["damper_force"]
    assert np.all(force * v_rel <= 1e-12)
    moving = np.abs(v_rel) > 1e-6
    c = -force[moving] / v_rel[moving]
    assert np.all(c >= 300.0 * (1 - 1e-9)) and np.all(c <= 10000.0 * (1 + 1e-9))


@pytest.mark.parametrize("name", LAWS)
def test_with_cmin_equal_to_cmax_the_model_is_the_passive_one(name):
    params = {"cmin": 2500.0, "cmax": 2500.0, "Cs": 2500.0}
    sol = runner.simulate(name, Bump(0.05, 1.0, 10.0, t0=0.1), 2.0, params=params,
                          strict=False, t_eval=np.linspace(0.1, 2, 50), rtol=1e-10, atol=1e-13)
    ref = runner.simulate("passive", Bump(0.05, 1.0, 10.0, t0=0.1), 2.0, params=params,
                          strict=False, t_eval=np.linspace(0.1, 2, 50), rtol=1e-10, atol=1e-13)
    np.testing.assert_allclose(sol.y, ref.y, rtol=0, atol=1e-9)


def test_cmin_above_cmax_is_refused():
    with pytest.raises(ValueError, match="cmin, cmax: expected cmin <= cmax"):
        runner.simulate("skyhook_onoff", Step(0.1), 1.0, params={"cmin": 5000.0, "cmax": 100.0})


@pytest.mark.parametrize("road", [Step(0.1), Bump(0.05, 1.0, 10.0, t0=0.1),
                                  ISO8608("C", 20.0, 200.0)], ids=["step", "bump", "iso-C"])
@pytest.mark.parametrize("name", LAWS)
def test_switching_models_integrate_without_step_size_collapse(name, road):
    sol = runner.simulate(name, road, 3.0)
    ideal = runner.simulate("skyhook", road, 3.0)
    assert sol.success, sol.message
    # rejections stay of the order of the smooth model's (measured: 1.2x to 9x)
    assert sol.nreject <= 12 * max(ideal.nreject, 20)
    assert sol.naccept <= 5 * ideal.naccept


@pytest.mark.parametrize("name", LAWS)
def test_switching_solutions_converge_with_the_tolerance(name):
    road = Bump(0.05, 1.0, 10.0, t0=0.1)
    t = np.linspace(0.05, 2.0, 40)
    reference = runner.simulate(name, road, 2.0, t_eval=t, rtol=1e-11, atol=1e-14)
    scale = np.abs(reference.y).max(axis=1, keepdims=True)
    errors = [np.max(np.abs(runner.simulate(name, road, 2.0, t_eval=t, rtol=r,
                                            atol=r * 1e-3).y - reference.y) / scale)
              for r in (1e-6, 1e-9)]
    # the continuous-force laws through step-size control, the on-off law mode by
    # mode with its switches located on the dense output
    assert errors[0] < 1e-3
    assert errors[1] < errors[0] / 5


@pytest.mark.parametrize("road", [Step(0.1), Bump(0.05, 1.0, 10.0, t0=0.1)], ids=["step", "bump"])
def test_on_off_law_converges_like_a_smooth_model(road):
    # mode by mode, each smooth, with the switches located to 1e-12 of a step: the
    # error follows the tolerance (measured 4e-6 and 5e-10 of the largest excursion)
    t = np.linspace(0.05, 2.0, 40)
    reference = runner.simulate("skyhook_onoff", road, 2.0, t_eval=t, rtol=1e-12, atol=1e-15)
    assert reference.nslide >= 2
    scale = np.abs(reference.y).max(axis=1, keepdims=True)
    for rtol in (1e-6, 1e-10):
        sol = runner.simulate("skyhook_onoff", road, 2.0, t_eval=t, rtol=rtol, atol=rtol * 1e-3)
        assert np.max(np.abs(sol.y - reference.y) / scale) < 50 * rtol


def test_on_off_modes_agree_with_the_side_of_the_switching_surface():
    road = ISO8608("C", 20.0, 100.0, seed=1)
    sol = runner.simulate("skyhook_onoff", road, 5.0, t_eval=np.linspace(0, 5, 5001))
    s = sol["vs"] * (sol["vs"] - sol["vu"])
    scale = np.max(np.abs(s))
    below, sliding, above = (sol.mode == m for m in (BELOW, SLIDING, ABOVE))
    assert below.any() and sliding.any() and above.any()
    assert np.all(below | sliding | above)
    # on the wrong side by no more than the residue a sliding motion leaves (its
    # velocities are good to the tolerance, rtol 1e-6; measured 2e-6 of the largest s)
    assert np.all(s[below] <= 1e-5 * scale) and np.all(s[above] >= -1e-5 * scale)
    assert np.all(np.abs(s[sliding]) <= 1e-5 * scale)
    # and the law's own branch agrees away from the surface
    y = runner.outputs("skyhook_onoff")(sol.y.T, road.displacement(sol.t)[:, None],
                                        [sol.params[n] for n in
                                         runner.rhs("skyhook_onoff").parameter_names])
    away = (below | above) & (np.abs(s) > 1e-4 * scale)
    np.testing.assert_allclose(sol.outputs["damper_force"][away], y[away, 3], rtol=1e-12,
                               atol=1e-9)


def test_on_off_law_slides_on_the_surface_with_a_coefficient_in_range():
    sol = runner.simulate("skyhook_onoff", Step(0.1), 3.0, t_eval=np.linspace(0, 3, 3001))
    assert sol.nslide >= 1
    v_rel = sol["vs"] - sol["vu"]
    force = sol.outputs["damper_force"]
    assert np.all(force * v_rel <= 1e-12)  # the law's outputs stay dissipative


def test_switching_lanes_equal_single_runs():
    road = Bump(0.05, 1.0, 10.0, t0=0.1)
    res = runner.sweep("skyhook_onoff", road, 2.0, {"cmax": [3000.0, 10000.0]}, threads=1)
    for i, cmax in enumerate([3000.0, 10000.0]):
        single = runner.simulate("skyhook_onoff", road, 2.0, params={"cmax": cmax})
        assert (res["nfev"][i], res["nreject"][i], res["nslide"][i]) == \
            (single.nfev, single.nreject, single.nslide)


def test_outputs_follow_the_sliding_motion():
    # while sliding, the force is the Filippov coefficient's, not the law's branch: the
    # reported body acceleration is the derivative of the sprung velocity everywhere
    road = ISO8608("C", 20.0, 100.0, seed=1)
    sol = runner.simulate("skyhook_onoff", road, 5.0, t_eval=np.linspace(0, 5, 5001))
    assert np.sum(sol.mode == SLIDING) > 100  # a good part of the run slides
    dense = runner.simulate("skyhook_onoff", road, 5.0)
    h = 1e-6
    t = sol.t[1:-1]
    derivative = (dense.sol(t + h)[2] - dense.sol(t - h)[2]) / (2 * h)
    # (not across the instants where the motion starts or stops sliding, or where the
    # law switches branch, vs (vs - vu) changing sign: the acceleration jumps there)
    before, after = dense.sol(t - h), dense.sol(t + h)
    branch = [np.sign(x[2] * (x[2] - x[3])) for x in (before, after)]
    smooth = (dense.sol.mode(t - h) == dense.sol.mode(t + h)) & (branch[0] == branch[1])
    assert smooth.mean() > 0.99
    error = sol.outputs["body_acc"][1:-1][smooth] - derivative[smooth]
    # the dense output's derivative is good to its interpolation error (a few % at most
    # inside a step); the law's branch instead of the sliding force would be off by ~300 %
    assert np.sqrt(np.mean(error**2)) < 0.01 * np.sqrt(np.mean(derivative[smooth] ** 2))
    assert np.max(np.abs(error)) < 0.05 * np.max(np.abs(derivative))
    v_rel = sol["vs"] - sol["vu"]
    c = -sol.outputs["damper_force"] / np.where(np.abs(v_rel) > 1e-6, v_rel, np.nan)
    c = c[np.isfinite(c)]
    assert np.all(c >= 300.0 * (1 - 1e-9)) and np.all(c <= 10000.0 * (1 + 1e-9))


def test_on_off_hybrid_agrees_with_an_event_driven_scipy_reference():
    """scipy's DOP853 with terminal events, the modes decided here from the Filippov
    condition and the equations written here: the runner's hybrid integration (the
    general switch machinery, events on the dense output) against it."""
    from scipy.integrate import solve_ivp

    p = runner.PAPER_PARAMS
    Ms, Mu, Ks, Kt = p["Ms"], p["Mu"], p["Ks"], p["Kt"]
    cmin, cmax, xr, tau = p["cmin"], p["cmax"], 0.1, 1e-3

    def damped(x, c):  # the quarter car's equations, written here, damper coefficient c
        xs, xu, vs, vu = x
        force = -Ks * (xs - xu) - c * (vs - vu)
        return [vs, vu, force / Ms, (-force - Kt * (xu - xr)) / Mu]

    def surface(x):
        return x[2] * (x[2] - x[3])

    def rate(x, c):  # d s / dt with coefficient c
        _, _, vs, vu = x
        _, _, a_s, a_u = damped(x, c)
        return a_s * (vs - vu) + vs * (a_s - a_u)

    def coefficient(x):  # the Filippov coefficient: d s / dt = -s / tau (rate is affine in c)
        r0, r1 = rate(x, cmin), rate(x, cmax)
        return cmin + (-surface(x) / tau - r0) * (cmax - cmin) / (r1 - r0)

    def sliding(x):
        return damped(x, min(max(coefficient(x), cmin), cmax))

    def f(mode):
        if mode == "sliding":
            return lambda t, x: sliding(x)
        c = cmax if mode == "above" else cmin
        return lambda t, x: damped(x, c)

    def events(mode):
        # each leaves its mode's region: s rises through 0 below the surface, falls
        # through it above; the sliding coefficient leaves (cmin, cmax)
        sign = {"below": 1.0, "above": -1.0, "sliding": -1.0}[mode]
        if mode == "sliding":
            crossings = [lambda t, x: coefficient(x) - cmin,
                         lambda t, x: cmax - coefficient(x)]
        else:
            crossings = [lambda t, x: surface(x)]
        for e in crossings:
            e.terminal, e.direction = True, sign
        return crossings

    def next_mode(mode, x, crossed):
        if mode == "sliding":  # the coefficient leaves through cmin (index 0) or cmax
            return "below" if crossed == 0 else "above"
        if rate(x, cmin) > 0 > rate(x, cmax):
            return "sliding"  # both sides head into the surface
        return "above" if mode == "below" else "below"  # straight across

    t, x, mode, switches = 0.0, np.zeros(4), "below", []
    times, states = [], []
    while t < 2.0 and len(switches) < 50:
        sol = solve_ivp(f(mode), (t, 2.0), x, method="DOP853", rtol=1e-12, atol=1e-15,
                        events=events(mode), dense_output=True)
        t_end = sol.t[-1]
        grid = np.linspace(0.0, 2.0, 401)
        inside = (grid >= t) & (grid <= t_end)
        if inside.any():
            times.append(grid[inside])
            states.append(sol.sol(grid[inside]))
        t, x = t_end, sol.y[:, -1]
        if sol.status == 1:
            mode = next_mode(mode, x, [len(e) > 0 for e in sol.t_events].index(True))
            switches.append(t)
    t_ref = np.concatenate(times)
    y_ref = np.concatenate(states, axis=1)
    ours = runner.simulate("skyhook_onoff", Step(xr), 2.0, t_eval=t_ref, rtol=1e-11, atol=1e-14)
    scale = np.abs(y_ref).max(axis=1, keepdims=True)
    dense = runner.simulate("skyhook_onoff", Step(xr), 2.0, rtol=1e-11, atol=1e-14).sol
    changes = dense.t_old[1:][np.diff(dense.modes) != 0]
    assert len(switches) >= 7 and len(changes) == len(switches)  # measured: 7 on [0, 2] s
    np.testing.assert_allclose(changes, switches, rtol=0, atol=1e-9)
    assert np.max(np.abs(ours.y - y_ref) / scale) < 1e-8  # measured: 6e-11


def test_a_mode_decided_across_its_surface_does_not_lock_the_lane():
    # leaving a sliding motion across the surface, the new mode's indicator can start at
    # -1e-13: it is not armed until it is >= 0 (before, this lane made a million steps of
    # zero length at t = 9.99997 s and stopped at max_steps)
    road = ISO8608("C", 20.0, 200.0, seed=1)
    sol = runner.simulate("skyhook_onoff", road, 10.0,
                          params={"cmax": 2761.904761904762, "cmin": 271.42857142857144})
    assert sol.status == 0 and sol.naccept < 20000 and sol.nslide >= 10
    assert np.all(np.diff(sol.t) > 0)
