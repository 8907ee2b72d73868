"""Roads: closed forms, breakpoints, lanes, profiles (arrays and CSV), bad input."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline

import runner
from runner.roads import Bump, Pothole, Profile, Sine, Step
from tests.conftest import paper_vector

T = np.linspace(-0.5, 2.0, 2501)


def test_step():
    road = Step(0.3, t0=0.5)
    np.testing.assert_array_equal(road(T), np.where(T >= 0.5, 0.3, 0.0))
    assert road.displacement(np.array([0.5]), left=True)[0] == 0.0
    assert road.breakpoints().tolist() == [0.5]


def test_pothole_is_a_rectangular_dip():
    road = Pothole(depth=0.05, length=0.5, speed=2.0, t0=0.25)
    expected = np.where((T >= 0.25) & (T < 0.5), -0.05, 0.0)
    inner = np.abs(T - 0.5) > 1e-12
    np.testing.assert_array_equal(road(T)[inner], expected[inner])
    assert road.breakpoints().tolist() == [0.25, 0.5]
    assert road.displacement(np.array([0.25]), left=True)[0] == 0.0


def test_bump_is_one_minus_cosine():
    road = Bump(height=0.1, length=2.0, speed=4.0, t0=0.2)
    tau = T - 0.2
    expected = np.where((tau > 0) & (tau < 0.5), 0.05 * (1 - np.cos(2 * np.pi * tau / 0.5)), 0.0)
    np.testing.assert_allclose(road(T), expected, atol=1e-15)
    assert road(np.array([0.45]))[0] == pytest.approx(0.1)
    assert road.breakpoints().tolist() == [0.2, 0.7]


def test_sine_starts_at_t0():
    road = Sine(amplitude=0.02, frequency=1.5, t0=0.1)
    expected = np.where(T >= 0.1, 0.02 * np.sin(2 * np.pi * 1.5 * (T - 0.1)), 0.0)
    np.testing.assert_allclose(road(T), expected, atol=1e-15)


def test_per_lane_fields_and_take():
    road = Step(np.array([0.1, 0.2, 0.3]), t0=np.array([0.0, 1.0, 2.0]))
    assert road.n_lanes == 3
    t = np.array([[0.5, 1.5], [0.5, 1.5], [0.5, 2.5]])
    np.testing.assert_array_equal(road.displacement(t), [[0.1, 0.1], [0.0, 0.2], [0.0, 0.3]])
    assert road.breakpoints().tolist() == [[0.0], [1.0], [2.0]]
    sub = road.take(np.array([2]))
    assert sub.height == 0.3 and sub.t0 == 2.0  # one lane: numbers
    assert road.take(np.array([0, 2])).height.tolist() == [0.1, 0.3]


def test_a_one_element_array_field_is_a_number():
    road = Step(np.array([0.05]))
    assert road.height == 0.05 and road.n_lanes == 1
    res = runner.sweep("passive", road, 1.0, {"t0": [0.0, 0.5]})
    assert np.all(res["status"] == 0) and res["peak_xs"][0] > 0


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: Step("high"), "height: expected a number"),
        (lambda: Step(np.inf), "height: expected finite values"),
        (lambda: Step([[0.1]]), "height: expected a number or a 1-D array"),
        (lambda: Pothole(0.05, 0.0, 10.0), "length: expected values > 0"),
        (lambda: Bump(0.05, 1.0, -3.0), "speed: expected values > 0"),
        (lambda: Sine(0.01, 0.0), "frequency: expected values > 0"),
        (lambda: Step(np.array([0.1, 0.2]), t0=np.array([0.0, 1.0, 2.0])), "one length"),
    ],
)
def test_bad_road_parameters_name_the_argument(make, message):
    with pytest.raises(ValueError, match=message):
        make()


# ---- roads as pieces: the numpy evaluation, and the C kernels' through simulate ----

def test_analytic_roads_are_one_piece_per_segment():
    pieces = Bump(0.1, 2.0, 4.0, t0=0.2).pieces
    assert pieces.breaks.tolist() == [[0.2, 0.7]]
    np.testing.assert_array_equal(pieces.seg_lo, pieces.seg_hi)
    assert pieces.wave is not None and Step(0.1).pieces.wave is None


def test_a_step_landing_on_its_jump_sees_the_left_piece():
    road = Step(0.3, t0=0.5)
    assert road.displacement(np.array([0.5]), left=True)[0] == 0.0
    assert road.displacement(np.array([0.5]))[0] == 0.3


# ---- Profile ----

SPACING, WAVELENGTH, AMPLITUDE, SPEED = 0.02, 2.0, 0.01, 10.0


def _sine_profile(length=40.0):
    x = np.arange(0.0, length + SPACING / 2, SPACING)
    return x, AMPLITUDE * np.sin(2 * np.pi * x / WAVELENGTH)


def test_profile_is_the_spline_through_its_samples_started_level():
    x, z = _sine_profile()
    road = Profile(x, z, SPEED, start=1.3)
    t = np.linspace(0.0, 3.0, 3001)
    expected = AMPLITUDE * (np.sin(2 * np.pi * (1.3 + SPEED * t) / WAVELENGTH)
                            - np.sin(2 * np.pi * 1.3 / WAVELENGTH))
    # a cubic spline of 100 samples per wavelength: (5/384) (2 pi dx / lambda)^4 of the amplitude
    np.testing.assert_allclose(road(t), expected, rtol=0, atol=3e-9)
    assert road(np.array([0.0]))[0] == 0.0
    # the same spline as scipy's, evaluated independently
    spline = CubicSpline(x, z)
    np.testing.assert_allclose(road(t), spline(1.3 + SPEED * t) - spline(1.3), rtol=0,
                               atol=1e-15)


def test_a_sampled_sine_profile_gives_the_response_of_the_sine_road():
    x, z = _sine_profile()
    t = np.linspace(0.0, 3.0, 301)
    profile = runner.simulate("passive", Profile(x, z, SPEED), 3.0, t_eval=t, rtol=1e-10,
                              atol=1e-13)
    sine = runner.simulate("passive", Sine(AMPLITUDE, SPEED / WAVELENGTH), 3.0, t_eval=t,
                           rtol=1e-10, atol=1e-13)
    scale = np.abs(sine.y).max(axis=1, keepdims=True)
    assert np.max(np.abs(profile.y - sine.y) / scale) < 1e-6
    np.testing.assert_allclose(profile.outputs["tire_force"], sine.outputs["tire_force"],
                               rtol=0, atol=1e-6 * np.abs(sine.outputs["tire_force"]).max())


@pytest.mark.parametrize(("spacing", "rough", "rtol"), [((0.01, 0.3), True, 1e-10),
                                                      ((0.0005, 0.002), False, 1e-8)],
                         ids=["cursor-walks", "steps-over-many-pieces"])
def test_the_c_road_of_a_profile_equals_scipy_with_scipys_spline(spacing, rough, rtol):
    # irregular samples: a step spans a few of them (the cursor walks), or dozens (it
    # bisects); scipy integrates the same road through scipy's own CubicSpline
    rng = np.random.default_rng(4)
    x = np.cumsum(rng.uniform(*spacing, round(15.0 / np.mean(spacing))))
    if rough:
        z = 0.02 * np.cumsum(rng.normal(size=len(x))) * np.sqrt(np.diff(x, prepend=0))
    else:
        z = 0.01 * np.sin(2 * np.pi * x / 1.3) + 0.005 * np.sin(2 * np.pi * x / 0.4 + 1.0)
    road = Profile(x, z, 15.0, start=x[3])
    spline = CubicSpline(x, z)
    end = (x[-1] - x[3]) / 15.0
    t = np.linspace(0.0, end, 101)
    sol = runner.simulate("skyhook", road, end, t_eval=t, rtol=rtol, atol=1e-3 * rtol)
    f, p = runner.rhs("skyhook"), paper_vector("skyhook")

    def fun(ti, y):
        return f(y, [spline(x[3] + 15.0 * ti) - spline(x[3])], p)

    ref = solve_ivp(fun, (0.0, end), np.zeros(4), method="DOP853", t_eval=t, rtol=1e-11,
                    atol=1e-14)
    scale = np.abs(ref.y).max(axis=1, keepdims=True)
    assert np.max(np.abs(sol.y - ref.y) / scale) < 100 * rtol


def test_profile_from_csv_round_trip(tmp_path):
    x, z = _sine_profile(20.0)
    path = tmp_path / "profile.csv"
    rows = "".join(f"{a!r},{b!r}\n" for a, b in zip(x.tolist(), z.tolist()))
    path.write_text("distance_m,elevation_m\n" + rows)
    t = np.linspace(0.0, 1.5, 151)
    from_file = runner.simulate("passive", Profile.from_csv(path, SPEED, start=0.5), 1.5,
                                t_eval=t)
    from_arrays = runner.simulate("passive", Profile(x, z, SPEED, start=0.5), 1.5, t_eval=t)
    np.testing.assert_array_equal(from_file.y, from_arrays.y)
    headless = tmp_path / "bare.csv"
    headless.write_text(rows + "\n")
    np.testing.assert_array_equal(Profile.from_csv(headless, SPEED)(t),
                                  Profile(x, z, SPEED)(t))


def test_a_run_past_the_end_of_the_profile_is_refused():
    x, z = _sine_profile(20.0)
    with pytest.raises(ValueError, match=r"needs the profile up to 25 m .* it has 0 to 20 m"):
        runner.simulate("passive", Profile(x, z, SPEED, start=5.0), 2.0)
    with pytest.raises(ValueError, match="needs the profile up to 30 m"):
        runner.sweep("passive", Profile(x, z, SPEED), 2.0, {"speed": [5.0, 15.0]})
    with pytest.raises(ValueError, match="t: expected times within the profile"):
        Profile(x, z, SPEED)(np.array([2.5]))
    assert runner.simulate("passive", Profile(x, z, SPEED), 2.0).success  # to the last sample


def test_profile_speed_and_start_are_grid_names():
    x, z = _sine_profile(40.0)
    road = Profile(x, z, SPEED)
    res = runner.sweep("passive", road, 1.0, {"speed": [5.0, 10.0], "start": [0.0, 0.7]})
    for i in range(len(res)):
        single = runner.simulate("passive", Profile(x, z, res["speed"][i], res["start"][i]), 1.0)
        assert res["peak_xs"][i] == pytest.approx(np.max(np.abs(single.y[0])), rel=1e-3)


@pytest.mark.parametrize(
    ("distance", "elevation", "message"),
    [
        ([0.0, 1.0, 1.0, 2.0], [0, 0, 0, 0], "distance: expected strictly increasing values, "
                                             "got 1 m at index 2 after 1 m"),
        ([0.0, 1.0, 2.0, 3.0], [0, np.nan, 0, 0], "elevation: expected finite values, got nan "
                                                  "at index 1"),
        ([0.0, 1.0, 2.0], [0, 0, 0], "distance: expected at least 4 samples, got 3"),
        ([0.0, 1.0, 2.0, 3.0], [0, 0, 0], "expected arrays of one length"),
        ([[0.0, 1.0, 2.0, 3.0]], [0, 0, 0, 0], "distance: expected a 1-D array"),
        (["a", 1, 2, 3], [0, 0, 0, 0], "distance: expected a 1-D array of numbers"),
    ],
)
def test_bad_profile_arrays_name_the_argument(distance, elevation, message):
    with pytest.raises(ValueError, match=message):
        Profile(distance, elevation, 10.0)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("d,z\n0,0\n1,0\n0.5,0\n2,0\n3,0\n", r"line 4: expected distances that increase, got "
                                            r"0\.5 m after 1 m"),
        ("0,0\n1,nan\n2,0\n3,0\n", "line 2: expected finite numbers"),
        ("0,0\n1,x\n2,0\n3,0\n", "line 2: expected two numbers"),
        ("d,z\n0,0\n1,0,5\n2,0\n3,0\n", "line 3: expected two numbers"),
        ("d,z\n0,0\n1,0\n2,0\n", "expected at least 4 samples of distance, elevation; found 3"),
        ("0,0,0\n1,0\n2,0\n3,0\n4,0\n", "line 1: expected two numbers"),  # not a header
        ("d,z\n" + "0," + "1" * 200000 + "\n", "expected a CSV text file"),
        ("", "found 0"),
    ],
)
def test_bad_profile_files_name_the_line(tmp_path, text, message):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ValueError, match=message) as error:
        Profile.from_csv(path, 10.0)
    assert str(error.value).startswith(f"{path}")


def test_a_byte_order_mark_is_not_a_header(tmp_path):
    path = tmp_path / "excel.csv"
    path.write_bytes("\ufeff0,0\n1,0.5\n2,0\n3,0.5\n4,0\n".encode())
    road = Profile.from_csv(path, 1.0)
    assert road.distance.tolist() == [0.0, 1.0, 2.0, 3.0, 4.0]


def test_lanes_taken_from_a_profile_share_its_spline():
    x, z = _sine_profile(20.0)
    road = Profile(x, z, np.array([5.0, 10.0, 15.0]))
    taken = road.take(np.array([0, 2]))
    assert taken._spline is road._spline and taken.distance is road.distance


def test_profile_start_must_lie_on_the_profile():
    x, z = _sine_profile(10.0)
    with pytest.raises(ValueError, match=r"start: expected a distance within the profile"):
        Profile(x, z, 10.0, start=-1.0)
