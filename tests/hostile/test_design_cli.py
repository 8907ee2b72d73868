"""Issue 24, design and command line: W4, W6, W7 and C2, U1, U5/U6, U8 of item 22."""

import numpy as np
import pytest

import runner
from runner.cli import main
from runner.roads import ISO8608, Step
from tests.test_stationary import _band_rms

ROAD = ISO8608("C", 20.0, 1000.0)
#: the arguments of ``optimize`` over the passive damper on ROAD
OPTIMIZE = ["optimize", "--model", "passive", "--road", "iso8608", "--road-class", "C",
            "--speed", "20", "--length", "1000", "--objective", "rms_body_acc"]


def _one_error_line(capsys) -> str:
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    return err


@pytest.mark.parametrize("pair", ["19", ("1", "9"), {1, 9}, (1, 5, 9), 19, b"19"])
def test_w4_a_string_or_anything_but_two_numbers_is_not_a_pair_of_bounds(pair):
    with pytest.raises(ValueError, match=r"bounds\['Cs'\]: expected \(low, high\), two numbers"):
        runner.optimize("passive", ROAD, objective="rms_body_acc", bounds={"Cs": pair})


def test_w4_a_string_is_not_a_pair_of_weights():
    with pytest.raises(ValueError, match=r"weights: expected pairs \(q_deflection, q_tire\)"):
        runner.active_bound(ROAD, weights=["19"])
    # an array pair is a pair
    result = runner.optimize("passive", ROAD, objective="rms_body_acc",
                             bounds={"Cs": np.array([500.0, 5000.0])}, method="grid")
    assert 500.0 <= result.x["Cs"] <= 5000.0


@pytest.mark.parametrize(("extra", "message"), [
    (["--bound", "Cs=100:5000", "--bound", "Cs=200:300"], "--bound 'Cs': given twice"),
    (["--bound", "Cs=100:5000", "--set", "Cs=1000"],
     "--set 'Cs': also given a range by --bound"),
    (["--bound", "Cs=100:5000", "--set", "Ks=2e4", "--set", "Ks=3e4"], "--set 'Ks': given twice"),
    (["--bound", "Cs=100:5000", "--constraint", "rms_deflection=0.02",
      "--constraint", "rms_deflection=0.01"], "--constraint 'rms_deflection': given twice"),
])
def test_w6_optimize_refuses_options_it_would_drop(tmp_path, capsys, extra, message):
    out = tmp_path / "history.csv"
    assert main([*OPTIMIZE, *extra, "-o", str(out)]) == 2
    assert message in _one_error_line(capsys)
    assert not out.exists()


def test_w6_simulate_refuses_a_parameter_set_twice(tmp_path, capsys):
    out = tmp_path / "out.csv"
    assert main(["simulate", "--model", "passive", "--road", "step", "--height", "0.1",
                 "--t-end", "1", "--set", "Cs=1000", "--set", "Cs=2000", "-o", str(out)]) == 2
    assert "--set 'Cs': given twice" in _one_error_line(capsys)
    assert not out.exists()


def test_w6_an_infeasible_optimum_exits_3_and_still_writes_the_history(tmp_path, capsys):
    out = tmp_path / "history.csv"
    status = main([*OPTIMIZE, "--bound", "Cs=100:5000", "--constraint",
                   "rms_deflection=0.0001", "-o", str(out)])
    assert status == 3
    captured = capsys.readouterr()
    assert captured.err == ("python -m runner: infeasible: no feasible design in the bounds "
                            "(the one printed is not)\n")
    assert captured.out.startswith("no feasible design: Cs = ")
    rows = np.genfromtxt(out, delimiter=",", names=True)
    assert len(rows) > 17 and np.all(rows["feasible"] == 0.0)
    # and a feasible one exits 0
    assert main([*OPTIMIZE, "--bound", "Cs=100:5000", "--constraint",
                 "rms_deflection=0.02"]) == 0


@pytest.mark.parametrize("speed", [1e-3, 0.099, 1001.0, 1e6])
def test_w7_stationary_metrics_refuse_speeds_where_they_lose_their_digits(speed):
    road = ISO8608("C", speed, 1000.0)
    with pytest.raises(ValueError, match=r"road: expected a speed in \[0.1, 1000\] m/s .* got"):
        runner.stationary_metrics("passive", road)
    with pytest.raises(ValueError, match=r"road: expected a speed in \[0.1, 1000\] m/s"):
        runner.active_bound(road, n=2)
    # over all frequencies no digits are lost: any speed serves
    assert np.all(runner.active_bound(road, n=2, band=False)["rms_deflection"] > 0)


def test_w7_a_variance_lost_to_rounding_is_an_error_not_zero():
    extreme = {"Ms": 1e-3, "Mu": 1e-3, "Ks": 1.0, "Kt": 1e10, "Cs": 1500.0}
    with pytest.raises(ValueError, match=r"road, params: the stationary variance of .* is lost "
                                         "to rounding"):
        runner.stationary_metrics("passive", ISO8608("C", 0.1, 100.0), params=extreme)
    # at the ends of the speed range, the values are the quadrature's
    for speed in (0.1, 1000.0):
        values = runner.stationary_metrics("passive", ISO8608("C", speed, 1000.0))
        for metric, value in values.items():
            assert value == pytest.approx(_band_rms("passive", {}, "C", speed, metric),
                                          rel=1e-7), (speed, metric)


def test_c2_a_subnormal_output_interval_is_a_usage_error(tmp_path, capsys):
    out = tmp_path / "out.csv"
    assert main(["simulate", "--model", "passive", "--road", "step", "--height", "0.1",
                 "--t-end", "1", "--dt", "1e-320", "-o", str(out)]) == 2
    assert "--dt: inf rows (t-end / dt); expected at most 1e+08" in _one_error_line(capsys)
    assert not out.exists()


@pytest.mark.parametrize(("kwargs", "blame"), [
    ({"params": {"Ms": 1e-200}, "n": 2}, "params"),  # was ZeroDivisionError
    ({"params": {"Ms": 1e200}, "n": 2}, "params"),  # was OverflowError
    ({"params": {"Mu": 1e-300}, "n": 2}, "params"),  # was LinAlgError
    ({"params": {"Ms": 1e10}, "n": 2}, "params"),  # was LinAlgError
    ({"weights": [(1e-300, 1e-300)]}, "weights, params"),  # was LinAlgError
    ({"weights": [(1.0, 1e200)]}, "weights, params"),  # was scipy's own ValueError
    # were silent inaccurate answers: 1e-4 and 1e-3 off their own optimal cost
    ({"weights": [(1e-30, 1e-30)]}, "weights, params"),
    ({"params": {"Ms": 1e-5}, "weights": [(100.0, 100.0)]}, "weights, params"),
])
def test_u1_an_lqr_with_no_accurate_solution_is_a_value_error_naming_the_argument(kwargs,
                                                                                     blame):
    with pytest.raises(ValueError, match=rf"^{blame}: the LQR for \(q_deflection, q_tire\) = "
                                         r".* has no accurate solution"):
        runner.active_bound(ROAD, **kwargs)


def test_u5_u6_candidates_with_cmin_above_cmax_are_infeasible_not_an_abort():
    result = runner.optimize("skyhook_onoff", Step(0.1), 1.0, objective="rms_body_acc",
                             bounds={"cmin": (100.0, 5000.0), "cmax": (1000.0, 10000.0)},
                             method="grid")
    assert result.success and result.x["cmin"] <= result.x["cmax"]
    h = result.history
    invalid = h["cmin"] > h["cmax"]
    expected = np.sum(np.linspace(100, 5000, 9)[:, None] > np.linspace(1000, 10000, 9))
    assert invalid.sum() == expected == 17 and len(h) == 81 and result.nsim == 81 - 17
    assert np.all(np.isnan(h["rms_body_acc"][invalid])) and np.all(h["feasible"][invalid] == 0)
    assert np.all(h["feasible"][~invalid] == 1)
    assert "candidates that are no valid design count as infeasible (cmin, cmax" in \
        result.message
    # a box of no valid design says so (not "no candidate met the constraints")
    none = runner.optimize("skyhook_onoff", Step(0.1), 1.0, objective="rms_body_acc",
                           bounds={"cmin": (6000.0, 9000.0)}, params={"cmax": 5500.0},
                           method="grid")
    assert not none.success and none.nsim == 0
    assert none.message.startswith("no candidate is a valid design (cmin, cmax: expected "
                                   "cmin <= cmax")
    with pytest.raises(ValueError, match="params: 'cmin' is also in bounds"):
        runner.optimize("skyhook_onoff", Step(0.1), 1.0, objective="rms_body_acc",
                        bounds={"cmin": (100.0, 900.0)}, params={"cmin": 500.0})


@pytest.mark.parametrize(("option", "digits", "expected"), [
    ("--max-steps", 300, "an integer <= 2^63 - 1"),
    ("--height", 400, "a finite number"),  # (400 digits: inf)
])
def test_u8_a_300_digit_number_is_shortened_in_the_message(tmp_path, capsys, option, digits,
                                                          expected):
    argv = {"--model": "passive", "--road": "step", "--height": "0.1", "--t-end": "1",
            option: "1" + "0" * digits}
    assert main(["simulate", *[x for kv in argv.items() for x in kv],
                 "-o", str(tmp_path / "out.csv")]) == 2
    err = _one_error_line(capsys)
    shown = f"expected {expected}, got '1{'0' * 29}'... ({digits + 1} characters)"
    assert shown in err and len(err) < 150, err


def test_item16_optimize_pareto_and_active_bound_refuse_unused_names_unless_not_strict():
    road = ROAD
    design = {"objective": "rms_body_acc_wk", "bounds": {"Cs": (500.0, 3000.0)}}
    with pytest.raises(ValueError, match="params: 'passive' does not use 'Csky'"):
        runner.optimize("passive", road, params={"Csky": 1000.0}, **design)
    loose = runner.optimize("passive", road, params={"Csky": 1000.0, "Ms": 300.0},
                            strict=False, **design)
    assert loose.x == runner.optimize("passive", road, params={"Ms": 300.0}, **design).x
    front = {"objectives": ("rms_body_acc_wk", "rms_dynamic_tire_load"),
             "bounds": {"Cs": (500.0, 3000.0)}, "n": 5}
    with pytest.raises(ValueError, match="does not use 'Csky'"):
        runner.pareto("passive", road, params={"Csky": 1000.0}, **front)
    np.testing.assert_array_equal(
        runner.pareto("passive", road, params={"Csky": 1.0}, strict=False, **front)["Cs"],
        runner.pareto("passive", road, **front)["Cs"])
    with pytest.raises(ValueError, match="plant does not use 'Cs'"):
        runner.active_bound(road, params={"Cs": 1000.0}, n=2)
    np.testing.assert_array_equal(
        runner.active_bound(road, params={"Cs": 1.0, "Ms": 300.0}, n=2,
                            strict=False)["rms_body_acc_wk"],
        runner.active_bound(road, params={"Ms": 300.0}, n=2)["rms_body_acc_wk"])


@pytest.mark.parametrize("text", ["1_0", "0x10", "\u0661\u0660", "1e400"])
def test_w5_command_line_numbers_are_read_strictly(text, capsys):
    """As a CSV profile's cells (item 13): Python's float reads '1_0' as 10."""
    assert main(["simulate", "--model", "passive", "--road", "step", "--height", "0.1",
                 "--t-end", text, "-o", "-"]) == 2
    assert "--t-end" in _one_error_line(capsys)
