"""``python -m runner sweep`` (a grid to CSV or netCDF) and ``python -m runner fmu``."""

import io

import numpy as np
import pytest

import runner
from runner.cli import main
from runner.roads import Step

SWEEP = ["sweep", "--model", "passive", "--road", "step", "--t-end", "1",
         "--grid", "Cs=500:2000:2", "--grid", "height=0.01:0.05:3"]
GRID = {"Cs": np.linspace(500, 2000, 2), "height": np.linspace(0.01, 0.05, 3)}


@pytest.fixture(scope="module")
def expected():
    return runner.sweep("passive", Step(height=0.01), 1.0, GRID, metrics=True)


def _read(text):
    """The CSV ``text`` as (header, rows of floats)."""
    lines = text.splitlines()
    return lines[0].split(","), np.loadtxt(io.StringIO("\n".join(lines[1:])), delimiter=",",
                                           ndmin=2)


def _check_table(text, expected):
    header, rows = _read(text)
    assert tuple(header) == expected.names
    assert rows.shape == (6, len(header))
    for j, name in enumerate(header):  # the shortest repr: read back to the last digit
        np.testing.assert_array_equal(rows[:, j], expected[name], err_msg=name)


def test_a_grid_to_csv_is_runner_sweep_to_the_last_digit(tmp_path, capsys, expected):
    out = tmp_path / "grid.csv"
    assert main([*SWEEP, "-o", str(out)]) == 0
    assert capsys.readouterr().out == ""
    _check_table(out.read_text(), expected)


def test_csv_to_stdout(capsys, expected):
    assert main([*SWEEP, "-o", "-"]) == 0
    _check_table(capsys.readouterr().out, expected)


def test_netcdf_round_trip(tmp_path, expected):
    xr = pytest.importorskip("xarray")
    pytest.importorskip("scipy.io")
    out = tmp_path / "grid.nc"
    assert main([*SWEEP, "-o", str(out)]) == 0
    with xr.open_dataset(out, engine="scipy") as data:
        assert data["rms_body_acc"].dims == ("Cs", "height")
        np.testing.assert_array_equal(data["Cs"], GRID["Cs"])
        np.testing.assert_array_equal(data["height"], GRID["height"])
        for name in ("peak_xs", "rms_body_acc", "min_tire_force", "nfev", "status"):
            np.testing.assert_array_equal(data[name].values, expected.grid(name), err_msg=name)
        assert data.attrs["model"] == "passive"


def test_geometric_spacing_and_prefixed_names(capsys):
    assert main(["sweep", "--model", "passive", "--road", "step", "--height", "0.02",
                 "--t-end", "0.5", "--grid", "params.Cs=100:10000:3", "--geom", "params.Cs",
                 "-o", "-"]) == 0
    header, rows = _read(capsys.readouterr().out)
    assert header[0] == "params.Cs"
    np.testing.assert_allclose(rows[:, 0], [100, 1000, 10000], rtol=1e-12)


@pytest.mark.parametrize("grid, message", [
    (["--grid", "Cs=500:2000"], "argument --grid: expected NAME=START:STOP:N, got 'Cs=500:2000'"),
    (["--grid", "Cs500:2000:3"], "expected NAME=START:STOP:N"),
    (["--grid", "Cs=500:2000:0"], "'Cs': expected N an integer >= 1, got '0'"),
    (["--grid", "Cs=500:2000:1_0"], "expected N an integer >= 1, got '1_0'"),
    (["--grid", "Cs=1_0:2000:3"], "expected a number, got '1_0'"),
    (["--grid", "Cs=500:2000:2.0"], "expected N an integer >= 1"),
    (["--grid", "Cs=500:2000:2", "--grid", "Cs=1:2:2"], "--grid 'Cs': given twice"),
    (["--grid", "Csky=500:2000:2"], "grid: 'Csky': expected a parameter of 'passive'"),
    (["--grid", "Cs=500:2000:2", "--geom", "Ks"], "--geom 'Ks': expected a --grid name (Cs)"),
    (["--grid", "Cs=0:2000:2", "--geom", "Cs"], "--geom 'Cs': expected START and STOP of one"),
    (["--grid", "Cs=1:2:100000", "--grid", "Ks=1:2:100000"], "grid: 100000 x 100000 = "),
    ([], "--grid: expected at least one NAME=START:STOP:N"),
])
def test_grid_errors_exit_2_in_one_line_and_write_nothing(tmp_path, capsys, grid, message):
    out = tmp_path / "grid.csv"
    assert main(["sweep", "--model", "passive", "--road", "step", "--height", "0.1",
                 "--t-end", "1", *grid, "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("python -m runner: error: ")
    assert message in err
    assert list(tmp_path.iterdir()) == []


def test_netcdf_without_xarray_exits_2(tmp_path, capsys, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "xarray", None)  # (an import of it fails)
    out = tmp_path / "grid.nc"
    assert main([*SWEEP, "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "xarray is needed" in err
    assert not out.exists()


def test_fmu_of_a_shipped_model_validates(tmp_path, capsys):
    validation = pytest.importorskip("fmpy.validation")
    out = tmp_path / "x.fmu"
    assert main(["fmu", "passive", "-o", str(out)]) == 0
    assert capsys.readouterr().out == f"fmu: wrote {out}\n"
    assert validation.validate_fmu(str(out)) == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.fmu"]  # (no temporary left)


def test_fmu_into_a_folder(tmp_path, capsys):
    assert main(["fmu", "passive", "-o", str(tmp_path / "fmus")]) == 0
    assert (tmp_path / "fmus" / "passive.fmu").is_file()


@pytest.mark.parametrize("args, message", [
    (["passive", "-o", "{file}/x.fmu"], "expected a file that can be written"),
    (["passive", "-o", "{file}"], "exists and is not a folder"),
    (["passive", "-o", "{folder}"], "is a folder; expected a .fmu file name"),
    (["-o", "{tmp}/x.fmu"], "expected MODEL or --model-file PATH.py"),
    (["nope", "-o", "{tmp}/x.fmu"], "got 'nope'"),
])
def test_fmu_errors_exit_2_in_one_line(tmp_path, capsys, args, message):
    (tmp_path / "file").write_text("")
    (tmp_path / "d.fmu").mkdir()
    args = [a.format(file=tmp_path / "file", folder=tmp_path / "d.fmu", tmp=tmp_path)
            for a in args]
    assert main(["fmu", *args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("python -m runner: error: ")
    assert message in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d.fmu", "file"]
    assert list((tmp_path / "d.fmu").iterdir()) == []
