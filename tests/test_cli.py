"""python -m runner simulate: CSV output, exit status 2 and one line for bad input."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import runner
from runner.cli import main
from runner.roads import ISO8608, Step


def test_simulate_writes_the_csv_of_runner_simulate(tmp_path):
    out = tmp_path / "out.csv"
    status = main(["simulate", "--model", "skyhook", "--road", "step", "--height", "0.3",
                   "--t-end", "3", "--set", "Csky=1500", "--set", "alpha=0.5", "-o", str(out)])
    assert status == 0
    header, *rows = out.read_text().splitlines()
    assert header.split(",") == ["t", "xs", "xu", "vs", "vu", "xr", *runner.OUTPUT_NAMES]
    data = np.array([[float(v) for v in r.split(",")] for r in rows])
    sol = runner.simulate("skyhook", Step(0.3), 3.0, params={"Csky": 1500, "alpha": 0.5})
    np.testing.assert_array_equal(data[:, 0], sol.t)
    np.testing.assert_array_equal(data[:, 1:5], sol.y.T)
    np.testing.assert_array_equal(data[:, -1], sol.outputs["tire_force"])
    assert [p.name for p in tmp_path.iterdir()] == ["out.csv"]


def test_output_interval(tmp_path):
    out = tmp_path / "out.csv"
    assert main(["simulate", "--model", "passive", "--road", "bump", "--height", "0.05",
                 "--length", "1", "--speed", "10", "--t-end", "1", "--dt", "0.1",
                 "-o", str(out)]) == 0
    t = [float(r.split(",")[0]) for r in out.read_text().splitlines()[1:]]
    np.testing.assert_allclose(t, np.linspace(0, 1, 11))


BAD = [
    (["--model", "nosuch"], "--model: expected one of passive, .*, got 'nosuch'; nor is it"),
    (["--height", "abc"], "--height: expected a number, got 'abc'"),
    (["--t-end", "0"], "--t-end: expected a value > 0"),
    (["--t-end", "-1"], "--t-end: expected a value > 0"),
    (["--set", "alpha=2"], r"alpha: expected a finite value in \[0, 1\]"),
    (["--set", "Ms=-3"], r"Ms: expected a finite value in \(0, inf\)"),
    (["--set", "nosuch=1"], "unknown parameter 'nosuch'"),
    (["--set", "alpha"], "expected NAME=VALUE"),
    (["--road", "bump"], "--road bump needs --length --speed"),
    (["--road", "step", "--speed", "3"], "--road step does not take --speed"),
    (["--rtol", "0"], r"rtol: expected a finite value in \(0, 1\)"),
    (["--rtol", "1e10"], r"rtol: expected a finite value in \(0, 1\)"),
    (["--height", "nan"], "expected a finite number"),
    (["--road", "iso8608", "--road-class", "C", "--speed", "20", "--length", "100"],
     "--road iso8608 does not take --height"),
    (["--road", "iso8608", "--height", None, "--speed", "20"],
     "--road iso8608 needs --road-class --length"),
    (["--road", "iso8608", "--height", None, "--road-class", "Q", "--speed", "20", "--length",
      "100"], "road_class: expected one of A, B"),
    (["--road", "iso8608", "--height", None, "--road-class", "C", "--speed", "20", "--length",
      "1e9"], "needs about 1.34e.03 GiB"),
    (["--road", "iso8608", "--height", None, "--road-class", "C", "--speed", "20", "--length",
      "100", "--seed", "-1"], "--seed: expected an integer >= 0"),
    (["--road", "profile", "--height", None, "--speed", "20"], "--road profile needs --profile"),
    (["--road", "profile", "--height", None, "--profile", "/no/such.csv", "--speed", "20"],
     "--profile: cannot read '/no/such.csv'"),
    (["--max-steps", "0"], "--max-steps: expected an integer >= 1"),
    (["--max-steps", "2.5"], "--max-steps: expected an integer >= 1, got .2.5."),
    (["--set", "Cs=1000"], "--set Cs: the model skyhook does not use it"),
]


@pytest.mark.parametrize(("change", "message"), BAD)
def test_bad_input_exits_2_with_one_line_and_no_file(tmp_path, capsys, change, message):
    args = {"--model": "skyhook", "--road": "step", "--height": "0.3", "--t-end": "3"}
    extra = []
    i = 0
    while i < len(change):
        if change[i] == "--set":
            extra += change[i:i + 2]
        elif change[i + 1] is None:
            del args[change[i]]
        else:
            args[change[i]] = change[i + 1]
        i += 2
    out = tmp_path / "out.csv"
    argv = ["simulate", *[x for kv in args.items() for x in kv], *extra, "-o", str(out)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert __import__("re").search(message, err), err
    assert list(tmp_path.iterdir()) == []


def test_existing_output_survives_a_failed_run(tmp_path):
    out = tmp_path / "out.csv"
    out.write_text("previous\n")
    assert main(["simulate", "--model", "skyhook", "--road", "step", "--height", "0.3",
                 "--t-end", "3", "--set", "alpha=9", "-o", str(out)]) == 2
    assert out.read_text() == "previous\n"


def test_module_entry_point_and_usage_errors_in_one_line(tmp_path):
    run = subprocess.run([sys.executable, "-m", "runner", "simulate"], capture_output=True,
                         text=True, cwd=tmp_path)
    assert run.returncode == 2
    assert run.stderr.count("\n") == 1 and "required" in run.stderr
    run = subprocess.run([sys.executable, "-m", "runner"], capture_output=True, text=True)
    assert run.returncode == 2 and run.stderr.count("\n") == 1
    run = subprocess.run([sys.executable, "-m", "runner", "simulate", "--model", "passive",
                          "--road", "step", "--height", "0.1", "--t-end", "1",
                          "-o", str(tmp_path / "no" / "x.csv")], capture_output=True, text=True)
    assert run.returncode == 2 and "does not exist" in run.stderr


def test_iso8608_road_and_max_steps(tmp_path, capsys):
    out = tmp_path / "iso.csv"
    argv = ["simulate", "--model", "passive", "--road", "iso8608", "--road-class", "C",
            "--speed", "20", "--length", "1200", "--seed", "1", "--t-end", "2", "--dt", "0.5"]
    assert main([*argv, "-o", str(out)]) == 0
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    road = ISO8608("C", 20.0, 1200.0, seed=1)
    sol = runner.simulate("passive", road, 2.0, t_eval=[0.0, 0.5, 1.0, 1.5, 2.0])
    np.testing.assert_array_equal(data[:, 1:5], sol.y.T)
    np.testing.assert_array_equal(data[:, 5], road(sol.t))
    assert main([*argv, "--max-steps", "5", "-o", str(out)]) == 1
    assert "Reached max_steps" in capsys.readouterr().err


def test_profile_road_from_a_file_and_csv_to_stdout(tmp_path, capsys):
    profile = tmp_path / "road.csv"
    x = np.linspace(0.0, 50.0, 501)
    profile.write_text("distance,elevation\n" + "".join(
        f"{a!r},{0.01 * float(np.sin(a))!r}\n" for a in x.tolist()))
    argv = ["simulate", "--model", "skyhook", "--road", "profile", "--profile", str(profile),
            "--speed", "20", "--start", "5", "--t-end", "2", "--dt", "0.25", "-o", "-"]
    assert main(argv) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("t,xs,xu") and len(lines) == 1 + 9
    road = runner.roads.Profile.from_csv(profile, 20.0, start=5.0)
    sol = runner.simulate("skyhook", road, 2.0, t_eval=np.arange(9) * 0.25)
    np.testing.assert_array_equal([float(v) for v in lines[-1].split(",")[1:5]], sol.y[:, -1])
    argv[argv.index("--t-end") + 1] = "3"  # 5 m + 20 m/s x 3 s = 65 m > 50 m
    assert main(argv) == 2
    assert "needs the profile up to 65 m" in capsys.readouterr().err


@pytest.mark.parametrize(("dt", "times"), [("2", [0.0, 2.0, 3.0]), ("10", [0.0, 3.0]),
                                           ("1", [0.0, 1.0, 2.0, 3.0])])
def test_output_rows_at_multiples_of_dt_and_the_end(tmp_path, dt, times):
    out = tmp_path / "out.csv"
    assert main(["simulate", "--model", "passive", "--road", "step", "--height", "0.1",
                 "--t-end", "3", "--dt", dt, "-o", str(out)]) == 0
    assert np.loadtxt(out, delimiter=",", skiprows=1, ndmin=2)[:, 0].tolist() == times


def test_rows_are_written_in_blocks(tmp_path, monkeypatch):
    from runner import cli

    monkeypatch.setattr(cli, "_CHUNK_ROWS", 7)  # 31 rows: blocks of 7, the last of 3
    out = tmp_path / "out.csv"
    assert main(["simulate", "--model", "skyhook_onoff", "--road", "step", "--height", "0.1",
                 "--t-end", "3", "--dt", "0.1", "-o", str(out)]) == 0
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    sol = runner.simulate("skyhook_onoff", Step(0.1), 3.0, t_eval=np.arange(31) * 0.1)
    np.testing.assert_allclose(data[:, 0], sol.t, rtol=0, atol=1e-15)
    np.testing.assert_allclose(data[:, 1:5], sol.y.T, rtol=0, atol=1e-15)
    np.testing.assert_allclose(data[:, -1], sol.outputs["tire_force"], rtol=1e-12, atol=1e-9)
    steps = tmp_path / "steps.csv"
    assert main(["simulate", "--model", "passive", "--road", "step", "--height", "0.1",
                 "--t-end", "3", "-o", str(steps)]) == 0
    assert len(np.loadtxt(steps, delimiter=",", skiprows=1)) == \
        len(runner.simulate("passive", Step(0.1), 3.0).t)


@pytest.mark.parametrize(("output", "message"), [
    ("", "-o: expected a file name"),
    (".", "is a folder"),
])
def test_bad_output_exits_2_before_any_work(tmp_path, capsys, monkeypatch, output, message):
    monkeypatch.chdir(tmp_path)
    started = []
    monkeypatch.setattr("runner.cli.simulate", lambda *a, **k: started.append(1))
    assert main(["simulate", "--model", "passive", "--road", "step", "--height", "0.1",
                 "--t-end", "3", "-o", output]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and not started


def test_absurd_row_counts_exit_2_at_once(capsys):
    assert main(["simulate", "--model", "passive", "--road", "step", "--height", "0.1",
                 "--t-end", "3", "--dt", "1e-10", "-o", "-"]) == 2
    assert "--dt: 3e+10 rows (t-end / dt); expected at most 1e+08" in capsys.readouterr().err


def test_an_os_error_names_the_target_not_the_temporary_file(capsys):
    target = "/sys/out.csv"  # a folder no one can write in, root included
    if not Path("/sys").is_dir():
        pytest.skip("no /sys")
    status = main(["simulate", "--model", "passive", "--road", "step", "--height", "0.1",
                   "--t-end", "1", "-o", target])
    err = capsys.readouterr().err
    assert status == 1 and f"cannot write {target}" in err and ".tmp" not in err
    assert err.count("\n") == 1


def test_an_overflowing_road_names_the_road(capsys):
    assert main(["simulate", "--model", "passive", "--road", "step", "--height", "1e307",
                 "--t-end", "1", "-o", "-"]) == 1
    err = capsys.readouterr().err
    assert "Step(height=1e+307" in err and err.count("\n") == 1 and " x:" not in err


def test_no_warning_lines_for_a_tiny_mass(capsys):
    main(["simulate", "--model", "passive", "--road", "step", "--height", "0.1",
          "--set", "Ms=1e-300", "--t-end", "1", "-o", "-"])
    assert capsys.readouterr().err.count("\n") == 1
