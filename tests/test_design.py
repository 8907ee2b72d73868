"""runner.optimize: stationary and time-domain designs against searches written here."""

import re

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

import runner
from runner.roads import ISO8608, Step

ROAD = ISO8608("C", 20.0, 1000.0)


def test_stationary_optimum_of_the_passive_damper_is_the_scalar_search():
    result = runner.optimize("passive", ROAD, objective="rms_body_acc_wk",
                             bounds={"Cs": (100.0, 10000.0)})

    def comfort(cs):
        return runner.stationary_metrics("passive", ROAD, params={"Cs": cs})["rms_body_acc_wk"]

    reference = minimize_scalar(comfort, bounds=(100.0, 10000.0), method="bounded",
                                options={"xatol": 1e-6})
    assert result.success
    assert result.x["Cs"] == pytest.approx(reference.x, rel=1e-3)
    assert result.fun <= reference.fun * (1 + 1e-9)
    assert result.metrics == runner.stationary_metrics("passive", ROAD, params=result.x)
    assert result.nsim == len(result.history) and result.nsim < 100


def test_constrained_optimum_is_feasible_and_beats_a_dense_grid():
    bounds = {"Csky": (500.0, 10000.0), "alpha": (0.0, 1.0)}
    limit = 0.012
    result = runner.optimize("skyhook", ROAD, objective="rms_body_acc_wk", bounds=bounds,
                             constraints={"rms_deflection": limit})
    assert result.success and result.metrics["rms_deflection"] <= limit
    best = np.inf
    for csky in np.linspace(500.0, 10000.0, 61):
        for alpha in np.linspace(0.0, 1.0, 41):
            m = runner.stationary_metrics("skyhook", ROAD, params={"Csky": csky, "alpha": alpha})
            if m["rms_deflection"] <= limit:
                best = min(best, m["rms_body_acc_wk"])
    assert np.isfinite(best) and result.fun <= best
    # every candidate is in the history, the optimum among the feasible ones
    h = result.history
    feasible = h["feasible"] == 1.0
    assert result.fun == h["rms_body_acc_wk"][feasible].min()
    assert np.all(h["rms_deflection"][feasible] <= limit)


@pytest.mark.slow
def test_time_domain_optimum_of_a_switching_law_beats_a_coarse_sweep():
    road = ISO8608("C", 20.0, 400.0, seed=3)
    bounds = {"cmax": (1000.0, 10000.0)}
    constraints = {"rms_deflection": 0.011}
    result = runner.optimize("skyhook_onoff", road, 20.0, objective="rms_body_acc_wk",
                             bounds=bounds, constraints=constraints)
    coarse = runner.sweep("skyhook_onoff", road, 20.0, {"cmax": np.linspace(1000, 10000, 10)},
                          metrics=True, rtol=1e-8, atol=1e-11)
    ok = coarse["rms_deflection"] <= 0.011
    assert ok.any() and result.success
    assert result.fun <= coarse["rms_body_acc_wk"][ok].min() * (1 + 1e-9)
    assert result.metrics["rms_deflection"] <= 0.011
    # the same realisation for every candidate: the optimum's own run gives its numbers
    again = runner.metrics(runner.simulate("skyhook_onoff", road, 20.0, params=result.x,
                                           rtol=1e-8, atol=1e-11))
    assert again["rms_body_acc_wk"] == pytest.approx(result.fun, rel=1e-9)


def test_bad_objectives_constraints_and_bounds_are_value_errors_naming_them():
    cases = [
        ({"objective": "comfort", "bounds": {"Cs": (100, 1000)}}, "objective: expected a metric"),
        ({"objective": "rms_body_acc", "bounds": {"Cs": (1000, 100)}}, r"bounds\['Cs'\]: expected"
                                                                       " finite low < high"),
        ({"objective": "rms_body_acc", "bounds": {"Cs": (-1, 100)}}, r"bounds\['Cs'\]: .* leaves "
                                                                     "the parameter's valid range"),
        ({"objective": "rms_body_acc", "bounds": {"Csky": (1, 100)}}, "bounds: 'Csky' is not a "
                                                                      "parameter of passive"),
        ({"objective": "rms_body_acc", "bounds": {}}, "bounds: expected a non-empty dict"),
        ({"objective": "rms_body_acc", "bounds": {"Cs": (100, 1000)},
          "constraints": {"peak_xs": 0.1}}, "constraints: 'peak_xs' is not a metric"),
        ({"objective": "rms_body_acc", "bounds": {"Cs": (100, 1000)},
          "constraints": {"rms_deflection": float("nan")}}, "constraints.* finite upper bound"),
        ({"objective": "rms_body_acc", "bounds": {"Cs": (100, 1000)}, "method": "newton"},
         "method: expected one of"),
    ]
    for kwargs, message in cases:
        with pytest.raises(ValueError, match=message):
            runner.optimize("passive", ROAD, **kwargs)
    with pytest.raises(ValueError, match="t_end: expected a simulation length"):
        runner.optimize("passive", Step(0.1), objective="rms_body_acc", bounds={"Cs": (1, 9)})
    with pytest.raises(ValueError, match=r"t_end: expected a simulation length .* not linear"):
        runner.optimize("skyhook_onoff", ROAD, objective="rms_body_acc",
                        bounds={"cmax": (1000, 9000)})
    with pytest.raises(ValueError, match="model: expected one of"):
        runner.optimize("nosuch", ROAD, objective="rms_body_acc", bounds={"Cs": (1, 9)})


def test_command_line_optimize_prints_the_optimum_and_writes_the_history(tmp_path, capsys):
    from runner.cli import main

    out = tmp_path / "history.csv"
    argv = ["optimize", "--model", "skyhook", "--road", "iso8608", "--road-class", "C",
            "--speed", "20", "--length", "1000", "--objective", "rms_body_acc_wk",
            "--bound", "Csky=500:10000", "--bound", "alpha=0:1",
            "--constraint", "rms_deflection=0.012"]
    assert main([*argv, "-o", str(out)]) == 0
    printed = capsys.readouterr().out.splitlines()
    result = runner.optimize("skyhook", ROAD, objective="rms_body_acc_wk",
                             bounds={"Csky": (500, 10000), "alpha": (0, 1)},
                             constraints={"rms_deflection": 0.012})
    assert printed[0] == (f"optimum: Csky = {result.x['Csky']:.6g}, "
                          f"alpha = {result.x['alpha']:.6g}")
    rows = np.genfromtxt(out, delimiter=",", names=True)
    assert rows.dtype.names == ("Csky", "alpha", "rms_body_acc_wk", "rms_deflection",
                                "feasible", "stage")
    assert len(rows) == result.nsim
    road = argv[:11]
    good = ["--objective", "rms_body_acc_wk", "--bound", "Csky=500:10000"]
    for tail, message in (
            (["--objective", "nope", "--bound", "Csky=500:10000"], "objective: expected a metric"),
            (["--objective", "rms_body_acc_wk", "--bound", "Cs=1:2"],
             "--bound Cs: the model skyhook does not use it"),
            (["--objective", "rms_body_acc_wk", "--bound", "Csky=500"], "expected NAME=LO:HI"),
            (["--objective", "rms_body_acc_wk", "--bound", "Csky=600:500"],
             r"bounds\['Csky'\]: expected finite low < high"),
            ([*good, "--t-end", "-1"], "--t-end: expected a value > 0"),
            (["--objective", "rms_body_acc_wk"], "--bound: expected at least one")):
        target = tmp_path / "bad.csv"
        assert main([*road, *tail, "-o", str(target)]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and re.search(message, err[0]), err
        assert not target.exists()


def test_pareto_front_is_the_non_dominated_feasible_grid_points():
    bounds = {"Csky": (500.0, 10000.0), "alpha": (0.0, 1.0)}
    objectives = ("rms_body_acc_wk", "rms_dynamic_tire_load")
    front = runner.pareto("skyhook", ROAD, objectives=objectives, bounds=bounds,
                          constraints={"rms_deflection": 0.012}, n=9)
    assert front.nsim == 81 and 2 <= len(front) <= 81
    # the same grid, evaluated and filtered here
    points = []
    for csky in np.linspace(500.0, 10000.0, 9):
        for alpha in np.linspace(0.0, 1.0, 9):
            m = runner.stationary_metrics("skyhook", ROAD, params={"Csky": csky, "alpha": alpha})
            if m["rms_deflection"] <= 0.012:
                points.append((csky, alpha, m[objectives[0]], m[objectives[1]]))
    points = np.array(points)
    ours = np.column_stack([front["Csky"], front["alpha"], front[objectives[0]],
                            front[objectives[1]]])

    def dominated(p, by):
        return np.any((by[:, 2] <= p[2]) & (by[:, 3] <= p[3]) & ((by[:, 2] < p[2])
                                                                  | (by[:, 3] < p[3])))

    assert not any(dominated(p, points) for p in ours)  # nothing feasible beats them
    others = [p for p in points if not np.any(np.all(np.isclose(ours[:, :2], p[:2]), axis=1))]
    assert all(dominated(p, ours) for p in others)  # and they beat everything else
    assert np.all(np.diff(front[objectives[0]]) > 0) and np.all(np.diff(front[objectives[1]]) < 0)
    assert list(front.to_pandas().columns) == ["Csky", "alpha", *objectives, "rms_deflection"]
    xarray = pytest.importorskip("xarray")
    assert isinstance(front.to_xarray(), xarray.Dataset)
    for kwargs, message in (({"objectives": ("rms_body_acc", "rms_body_acc")},
                             "objectives: expected two different metrics"),
                            ({"objectives": ("rms_body_acc", "nope")}, "objective: expected"),
                            ({"objectives": objectives, "n": 1}, "n: expected an integer >= 2")):
        with pytest.raises(ValueError, match=message):
            runner.pareto("skyhook", ROAD, bounds=bounds, **kwargs)


def test_the_lqr_frontier_lies_below_every_passive_design():
    # the LQR minimises E[acc^2] + q_d E[defl^2] + q_t E[tyre^2] over every linear feedback of
    # the state, passive dampers included: its cost is below each passive design's, for
    # every pair of weights (over all frequencies, where the optimality is exact)
    from runner.compiled import output_names
    from runner.frequency import state_space
    from runner.params import merged
    from runner.stationary import band_rms

    bound = runner.active_bound(ROAD, n=7, band=False)
    assert len(bound) == 49

    def cost(acc, defl, tyre):
        return acc**2 + bound["q_deflection"] * defl**2 + bound["q_tire"] * tyre**2

    lqr = cost(bound["rms_body_acc"], bound["rms_deflection"], bound["rms_tire_deflection"])
    for cs in np.geomspace(100.0, 20000.0, 25):
        for ks in (15000.0, 29500.0, 60000.0):
            A, B, C, _ = state_space("passive", merged("passive", {"Cs": cs, "Ks": ks}))
            rows = dict(zip(output_names("passive"), C, strict=True))
            r = band_rms(A, np.linalg.solve(A, B), rows, [], ROAD, band=False)
            passive = cost(r["body_acc"], r["deflection"], r["tire_deflection"])
            assert np.all(lqr <= passive * (1 + 1e-9))
    # in the stationary metrics' band, the LQR designs keep their order: the tyre weight
    # trades comfort for road holding
    banded = runner.active_bound(ROAD, weights=[(1e4, 1e3), (1e4, 1e7)])
    assert banded["rms_body_acc"][0] < banded["rms_body_acc"][1]
    assert banded["rms_dynamic_tire_load"][0] > banded["rms_dynamic_tire_load"][1]


def test_with_a_weight_on_body_acceleration_only_the_lqr_beats_the_skyhook():
    lqr = runner.active_bound(ROAD, weights=[(1e-2, 1e-2)])  # (tiny deflection weights)
    skyhook = runner.stationary_metrics("skyhook", ROAD)
    assert lqr["rms_body_acc"][0] < skyhook["rms_body_acc"] / 10
    assert lqr["rms_body_acc_wk"][0] < skyhook["rms_body_acc_wk"] / 10
    for kwargs, message in (({"weights": [(1.0, -1.0)]}, "weights: expected pairs of finite"),
                            ({"weights": "ab"}, "weights: expected pairs"),
                            ({"n": 1}, r"n: expected an integer in \[2, 100\]")):
        with pytest.raises(ValueError, match=message):
            runner.active_bound(ROAD, **kwargs)
    with pytest.raises(ValueError, match="road: expected an ISO8608 road"):
        runner.active_bound(Step(0.1))
