"""simulate and sweep against exact solutions, scipy, CasADi's integrators and themselves."""

import itertools
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

import runner
from runner import dopri5
from runner.reference import casadi_simulate
from runner.roads import Bump, Pothole, Sine, Step

from .conftest import paper_vector

MODELS = ("passive", "skyhook")  # the linear models: exact solutions exist
T = np.linspace(0.01, 3.0, 300)


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize(("rtol", "atol", "bound"), [(1e-10, 1e-13, 2e-8), (1e-6, 1e-9, 1e-4)])
def test_step_response_equals_the_matrix_exponential(model, exact, rtol, atol, bound):
    # bound: max error over the states relative to each state's largest magnitude
    sol = runner.simulate(model, Step(0.3), 3.0, rtol=rtol, atol=atol, t_eval=T)
    reference = exact(model, 0.3, T)
    scale = np.abs(reference).max(axis=1, keepdims=True)
    assert np.max(np.abs(sol.y - reference) / scale) < bound
    assert sol.success and sol.t.tolist() == T.tolist()


@pytest.mark.parametrize("model", MODELS)
def test_dense_output_and_step_points_equal_the_matrix_exponential(model, exact):
    sol = runner.simulate(model, Step(0.1), 3.0, rtol=1e-10, atol=1e-13)
    t = np.linspace(0, 3, 777)
    reference = exact(model, 0.1, t)
    scale = np.abs(reference).max(axis=1, keepdims=True)
    assert np.max(np.abs(sol.sol(t) - reference) / scale) < 1e-8
    assert sol.y.shape == (4, len(sol.t)) and sol.t[0] == 0 and sol.t[-1] == 3.0


@pytest.mark.parametrize("model", MODELS)
def test_compiled_kernels_take_the_steps_of_the_numpy_path(model):
    """The generated C stages and the numpy stages over the same compiled rhs take
    the same steps. (The stages multiply by the reciprocal masses where the rhs
    divides: rounding differs by an ulp, and the error estimate, a difference of
    nearly equal sums, turns that into step sizes 1e-8 apart, relatively.)"""
    p = paper_vector(model)
    f = runner.rhs(model)
    compiled = runner.simulate(model, Step(0.1), 3.0)
    numpy_path = dopri5.solve(lambda t, y: f(y, np.array([0.1]), p), (0, 3.0), np.zeros(4))
    assert (compiled.nfev, compiled.naccept, compiled.nreject) == \
        (numpy_path.nfev, numpy_path.naccept, numpy_path.nreject)
    np.testing.assert_allclose(compiled.t, numpy_path.t, rtol=1e-6, atol=0)
    scale = np.abs(numpy_path.y).max(axis=1, keepdims=True)
    assert np.max(np.abs(compiled.y - numpy_path.y) / scale) < 1e-6  # the tolerance


@pytest.mark.parametrize("name, rhs", [(m, "rhs") for m in ("passive", "skyhook", "hybrid")]
                         + [("skyhook_onoff", "rhs_slide0"), ("skyhook_onoff", "rhs_mode"),
                            ("passive_limits", "rhs_mode")])
def test_stage_functions_are_one_dormand_prince_step_of_the_model(name, rhs):
    """M_dp5_stages against the tableau applied in numpy to the model's rhs."""
    rng_bits = np.random.default_rng(5)
    from derive.tableau import DOPRI5
    from derive.to_casadi import casadi_functions, dp5_stages_function, reciprocal_parameters

    stages = dp5_stages_function(name, rhs)
    f = casadi_functions(name)[rhs]
    names = runner.rhs(name).parameter_names
    p = paper_vector(name)
    q = [1 / p[names.index(s.name)] for s in reciprocal_parameters(name)]
    # a hybrid model's stages take the mode's bits: every combination
    extra = [rng_bits.integers(0, 2, len(runner.MANIFEST["models"][runner.MODELS.index(name)]
                                         ["switches"])).astype(float)] if rhs != "rhs" else []
    rng = np.random.default_rng(3)
    a, h = DOPRI5.a_, 2e-3
    for _ in range(20):
        y, road = rng.normal(0, 0.05, 4), rng.normal(0, 0.05, 7)
        k = [np.array(f(y, road[0], p, *extra)).ravel()]
        for j in range(1, DOPRI5.stages):
            y_stage = y + h * sum(a[j, m] * k[m] for m in range(j))
            k.append(np.array(f(y_stage, road[j], p, *extra)).ravel())
        y_new, k_out, err, d5 = (np.array(v).ravel()
                                 for v in stages(y, k[0], h, road[1:], p, q, *extra))
        size = np.abs(np.array(k)).max(axis=0)  # rounding is relative to the stages
        np.testing.assert_allclose(y_new, y_stage, rtol=0, atol=1e-14 * (np.abs(y).max() + 1))
        np.testing.assert_allclose(k_out.reshape(6, 4), k[1:], rtol=1e-12, atol=1e-13 * size.max())
        for out, weights in ((err, DOPRI5.e_), (d5, DOPRI5.d_)):
            expected = h * sum(w * kj for w, kj in zip(weights, k))
            assert np.all(np.abs(out - expected) <= 1e-13 * h * size)


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("road", [Step(0.3), Bump(0.05, 2.0, 10.0, t0=0.2),
                                  Pothole(0.05, 1.0, 10.0, t0=0.5), Sine(0.02, 1.5, t0=0.1)])
def test_agrees_with_scipy_and_casadi_integrators(model, road):
    t = np.linspace(0.05, 3.0, 60)
    sol = runner.simulate(model, road, 3.0, rtol=1e-10, atol=1e-13, t_eval=t)
    cvodes = casadi_simulate(model, road, t)
    rk = casadi_simulate(model, road, t, plugin="rk", rk_steps_per_output=200)
    scipy = _scipy_piecewise(model, road, t)
    scale = np.abs(sol.y).max(axis=1, keepdims=True)
    assert np.max(np.abs(sol.y - cvodes) / scale) < 1e-7
    assert np.max(np.abs(sol.y - rk) / scale) < 1e-5
    assert np.max(np.abs(sol.y - scipy) / scale) < 1e-7


def _scipy_piecewise(model, road, t):
    """scipy RK45 restarted at each breakpoint of the road (it cannot see the jumps)."""
    f, p = runner.rhs(model), paper_vector(model)
    edges = [0.0, *[b for b in road.breakpoints() if 0 < b < t[-1]], t[-1]]
    state, out = np.zeros(4), np.empty((4, len(t)))
    for a, b in itertools.pairwise(edges):
        inside = (t > a) & (t <= b)
        last = np.nextafter(b, a)  # the road of this segment, also at its end

        def rhs(ti, y, a=a, last=last):
            return f(y, road.displacement(np.array([min(max(ti, a), last)])), p)

        segment = solve_ivp(rhs,
                            (a, b), state, method="RK45", rtol=1e-11, atol=1e-14,
                            t_eval=t[inside], dense_output=True)
        out[:, inside] = segment.y
        state = segment.sol(b)
    return out


def test_outputs_are_the_generated_output_function_at_the_solution():
    sol = runner.simulate("skyhook", Step(0.1), 2.0)
    x = sol.y.T
    u = np.full((len(sol.t), 1), 0.1)
    expected = runner.outputs("skyhook")(x, u, paper_vector("skyhook"))
    for i, name in enumerate(runner.OUTPUT_NAMES):
        np.testing.assert_array_equal(sol.outputs[name], expected[:, i])
    np.testing.assert_array_equal(sol["deflection"], sol["xs"] - sol["xu"])
    assert sol.state_names == ("xs", "xu", "vs", "vu")
    with pytest.raises(KeyError):
        sol["nosuch"]


def test_params_override_and_unused_names_are_refused_unless_not_strict():
    with pytest.raises(ValueError, match="params: 'passive' does not use 'Csky', 'alpha'"):
        runner.simulate("passive", Step(0.1), 1.0, params={"Csky": 9999.0, "alpha": 0.1})
    a = runner.simulate("passive", Step(0.1), 1.0, params={"Csky": 9999.0, "alpha": 0.1},
                        strict=False)
    b = runner.simulate("passive", Step(0.1), 1.0)
    np.testing.assert_array_equal(a.y, b.y)  # Csky and alpha are not passive parameters
    c = runner.simulate("passive", Step(0.1), 1.0, params={"Cs": 3000.0})
    assert not np.array_equal(c.y[:, -1], b.y[:, -1]) and c.params["Cs"] == 3000.0


GRID = {"Csky": [500.0, 1500.0, 6000.0], "alpha": [0.0, 0.3, 1.0]}


def test_sweep_lanes_equal_single_runs_and_peaks_are_found_on_the_dense_output():
    res = runner.sweep("skyhook", Step(0.1), 3.0, GRID, threads=1)
    assert len(res) == 9 and res["Csky"].tolist() == [500.0] * 3 + [1500.0] * 3 + [6000.0] * 3
    t = np.linspace(0, 3, 30001)
    for i in range(9):
        params = {"Csky": res["Csky"][i], "alpha": res["alpha"][i]}
        single = runner.simulate("skyhook", Step(0.1), 3.0, params=params)
        assert (res["nfev"][i], res["naccept"][i], res["nreject"][i]) == \
            (single.nfev, single.naccept, single.nreject)
        weights = {"peak_xs": [1, 0, 0, 0], "peak_xu": [0, 1, 0, 0],
                   "max_deflection": [1, -1, 0, 0]}
        for name, w in weights.items():
            def value(ti, w=w, single=single):
                return abs(np.dot(w, single.sol(ti)))

            sampled = np.abs(np.dot(w, single.sol(t)))
            k = int(np.argmax(sampled))
            best = minimize_scalar(lambda ti, v=value: -v(ti), method="bounded",
                                   bounds=(t[max(k - 1, 0)], t[min(k + 1, len(t) - 1)]),
                                   options={"xatol": 1e-12})
            assert res[name][i] == pytest.approx(max(-best.fun, sampled[k]), abs=1e-12), name


def test_sweep_over_a_road_field_and_with_t_eval():
    t = np.array([0.5, 1.0, 2.0])
    res = runner.sweep("passive", Step(0.1), 2.0, {"height": [0.05, 0.1, 0.3]}, t_eval=t,
                       threads=1)
    for i, h in enumerate([0.05, 0.1, 0.3]):
        single = runner.simulate("passive", Step(h), 2.0, t_eval=t)
        np.testing.assert_array_equal(res.y[i], single.y)
    assert res.t.tolist() == t.tolist()
    # linear model: peaks scale with the height
    np.testing.assert_allclose(res["peak_xs"] / res["height"], res["peak_xs"][0] / 0.05, rtol=1e-5)


def test_sweep_results_do_not_depend_on_the_executor():
    grid = {"Csky": np.linspace(500, 8000, 6), "alpha": [0.2, 0.8]}
    serial = runner.sweep("skyhook", Step(0.1), 2.0, grid, threads=1)
    threaded = runner.sweep("skyhook", Step(0.1), 2.0, grid, threads=2, batch_size=5)
    with ProcessPoolExecutor(max_workers=2) as pool:
        processes = runner.sweep("skyhook", Step(0.1), 2.0, grid, executor=pool, batch_size=4)
    for name in serial.names:
        np.testing.assert_array_equal(serial[name], threaded[name])
        np.testing.assert_array_equal(serial[name], processes[name])


def test_sweep_on_a_dask_cluster_gives_the_same_results():
    distributed = pytest.importorskip("dask.distributed")
    grid = {"Csky": [1000.0, 3000.0, 9000.0], "alpha": [0.5]}
    serial = runner.sweep("skyhook", Step(0.1), 2.0, grid, threads=1)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        remote = runner.sweep("skyhook", Step(0.1), 2.0, grid, executor=client.get_executor(),
                              batch_size=1)
    for name in serial.names:
        np.testing.assert_array_equal(serial[name], remote[name])


def test_sweep_table_and_csv(tmp_path):
    res = runner.sweep("passive", Step(0.1), 1.0, {"Cs": [1000.0, 2000.0]}, threads=1)
    rows = res.table()
    assert [r["Cs"] for r in rows] == [1000.0, 2000.0]
    assert set(rows[0]) == {"Cs", "peak_xs", "peak_xu", "max_deflection", "nfev", "naccept",
                            "nreject", "nslide", "status"}
    path = tmp_path / "sweep.csv"
    res.to_csv(path)
    lines = path.read_text().splitlines()
    assert lines[0].split(",") == list(res.names)
    assert float(lines[2].split(",")[1]) == res["peak_xs"][1]
    assert list(tmp_path.iterdir()) == [path]  # no temporary file left


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: runner.simulate("nosuch", Step(0.1), 1.0), "model: expected one of"),
        (lambda: runner.simulate("passive", Step(0.1), 0.0), "t_end: expected a finite value > 0"),
        (lambda: runner.simulate("passive", Step(0.1), "x"), "t_end: expected a number"),
        (lambda: runner.simulate("passive", 0.1, 1.0), "road: expected a runner.roads road"),
        (lambda: runner.simulate("passive", Step(0.1), 1.0, params={"Ms": -1}),
         r"Ms: expected a finite value in \(0, inf\) \[kg\], got -1"),
        (lambda: runner.simulate("passive", Step(0.1), 1.0, params={"Kt": 0}), "Kt: expected"),
        (lambda: runner.simulate("skyhook", Step(0.1), 1.0, params={"alpha": 1.5}),
         r"alpha: expected a finite value in \[0, 1\]"),
        (lambda: runner.simulate("skyhook", Step(0.1), 1.0, params={"Csky": np.nan}), "Csky"),
        (lambda: runner.simulate("skyhook", Step(0.1), 1.0, params={"nosuch": 1}),
         "params: unknown parameter 'nosuch'"),
        (lambda: runner.simulate("skyhook", Step(0.1), 1.0, rtol=0), "rtol: expected"),
        (lambda: runner.sweep("skyhook", Step(0.1), 1.0, {"nosuch": [1]}),
         "grid: 'nosuch': expected a parameter of 'skyhook'"),
        (lambda: runner.sweep("skyhook", Step(0.1), 1.0, {}), "grid: expected a non-empty dict"),
        (lambda: runner.sweep("skyhook", Step(0.1), 1.0, {"alpha": [0.5, 2.0]}), "alpha"),
        (lambda: runner.sweep("skyhook", Bump(0.1, 1.0, 10.0), 1.0, {"speed": [1.0, -1.0]}),
         "speed: expected values > 0"),
        (lambda: runner.sweep("skyhook", Step(0.1), 1.0, {"alpha": [0.5]}, threads=0),
         "threads: expected an integer >= 1"),
    ],
)
def test_bad_input_is_refused_with_the_argument_named(call, message):
    with pytest.raises(ValueError, match=message):
        call()
