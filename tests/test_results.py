"""Results in the ecosystem's shapes (pandas, xarray, grids), short reprs, and the plots."""

import sys

import matplotlib

matplotlib.use("Agg")
import numpy as np
import pytest

import runner
from runner.roads import ISO8608, Step

GRID = {"Csky": np.linspace(500.0, 10000.0, 4), "alpha": np.array([0.0, 0.5, 1.0])}


@pytest.fixture(scope="module")
def res():
    return runner.sweep("skyhook", Step(0.1), 2.0, GRID, t_eval=np.linspace(0, 2, 5))


@pytest.fixture(scope="module")
def sol():
    return runner.simulate("skyhook", Step(0.3), 2.0)


def test_grid_is_each_column_shaped_like_the_grid(res):
    assert res.shape == (4, 3)
    csky, alpha = res.grid("Csky"), res.grid("alpha")
    assert np.all(csky == GRID["Csky"][:, None]) and np.all(alpha == GRID["alpha"][None, :])
    flat = res["peak_xs"]
    assert res.grid("peak_xs")[2, 1] == flat[2 * 3 + 1]


def test_to_xarray_has_the_grid_as_dimensions_units_and_attributes(res):
    ds = res.to_xarray()
    assert ds["peak_xs"].dims == ("Csky", "alpha")
    np.testing.assert_array_equal(ds["Csky"].values, GRID["Csky"])
    assert ds["peak_xs"].attrs["units"] == "m" and ds["Csky"].attrs["units"] == "N s/m"
    for i, csky in enumerate(GRID["Csky"]):
        for j, alpha in enumerate(GRID["alpha"]):
            picked = ds["peak_xs"].sel(Csky=csky, alpha=alpha).item()
            assert picked == res["peak_xs"][i * 3 + j]
    assert ds["xs"].dims == ("Csky", "alpha", "t")
    np.testing.assert_array_equal(ds["xs"].sel(Csky=GRID["Csky"][3], alpha=1.0).values,
                                  res.y[3 * 3 + 2, 0])
    assert ds.attrs["model"] == "skyhook" and ds.attrs["rtol"] == 1e-6
    assert ds.attrs["road"] == "Step(height=0.1, t0=0.0)" and ds.attrs["param_Ms"] == 315.0
    assert "param_Csky" not in ds.attrs  # a grid name, not a fixed parameter


def test_to_xarray_of_a_road_field_grid_and_of_metrics():
    res = runner.sweep("passive", ISO8608("C", 20.0, 100.0), 2.0,
                       {"speed": [10.0, 20.0], "seed": [1, 2, 3]}, metrics=True)
    ds = res.to_xarray()
    assert ds["rms_body_acc_wk"].dims == ("speed", "seed")
    assert ds["speed"].attrs["units"] == "m/s" and ds["rms_dynamic_tire_load"].attrs["units"] == "N"
    assert ds["rms_deflection"].sel(speed=20.0, seed=2).item() == res["rms_deflection"][4]


def test_to_pandas_one_row_per_point_and_time_indexed_solutions(res, sol):
    frame = res.to_pandas()
    assert len(frame) == 12 and list(frame.columns) == list(res.names)
    assert frame["peak_xs"].tolist() == res["peak_xs"].tolist()
    assert frame.attrs["units"]["peak_xs"] == "m"
    df = sol.to_pandas()
    assert df.index.name == "t" and len(df) == len(sol.t)
    np.testing.assert_array_equal(df["xs"].values, sol["xs"])
    np.testing.assert_array_equal(df["tire_force"].values, sol.outputs["tire_force"])
    assert df.attrs["units"]["body_acc"] == "m/s^2"
    ds = sol.to_xarray()
    assert ds["xu"].dims == ("t",) and ds["xu"].attrs["units"] == "m"
    np.testing.assert_array_equal(ds["xr"].values, 0.3)
    assert ds.attrs["param_alpha"] == 0.5 and ds.attrs["status"] == 0


@pytest.mark.parametrize("module", ["pandas", "xarray"])
def test_without_the_extra_an_import_error_names_it(res, monkeypatch, module):
    monkeypatch.setitem(sys.modules, module, None)  # (import fails)
    with pytest.raises(ImportError, match=r"quartercar\[data\]"):
        res.to_pandas() if module == "pandas" else res.to_xarray()


def test_reprs_are_short_summaries(res, sol):
    assert len(repr(sol)) < 200 and "skyhook" in repr(sol) and "status 0" in repr(sol)
    assert len(repr(res)) < 300 and "Csky (4) x alpha (3) = 12 points" in repr(res)


def test_solution_plot_labels_its_axes_with_units(sol):
    ax = sol.plot(["xs", "xu"])
    assert ax.get_xlabel() == "time t [s]" and ax.get_ylabel() == "xs, xu [m]"
    assert len(ax.get_lines()) == 2
    ax = sol.plot(["body_acc", "deflection"])
    assert ax.get_ylabel() == "body_acc [m/s^2], deflection [m]"


def test_sweep_plot_is_a_heat_map_over_two_names_or_a_line_over_one(res):
    ax = res.plot("max_deflection", x="Csky", y="alpha")
    assert ax.get_xlabel() == "Csky [N s/m]" and ax.get_ylabel() == "alpha [-]"
    colorbar = ax.figure.axes[-1]
    assert colorbar.get_ylabel() == "max_deflection [m]"
    mesh = ax.collections[0]
    np.testing.assert_array_equal(np.asarray(mesh.get_array()).reshape(3, 4),
                                  res.grid("max_deflection").T)
    line = runner.sweep("passive", Step(0.1), 1.0, {"height": [0.05, 0.1, 0.2]})
    ax = line.plot("peak_xs")
    assert ax.get_xlabel() == "height [m]" and ax.get_ylabel() == "peak_xs [m]"
    np.testing.assert_array_equal(ax.get_lines()[0].get_ydata(), line["peak_xs"])
    with pytest.raises(ValueError, match="x, y: expected grid names"):
        res.plot("peak_xs", x="nosuch")
    with pytest.raises(ValueError, match="the grid name 'Csky' has 4 values"):
        res.plot("peak_xs", x="alpha")  # a line over alpha, but Csky varies too
