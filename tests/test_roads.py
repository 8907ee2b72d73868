"""Roads: values against their closed forms, breakpoints, lanes, bad parameters."""

import numpy as np
import pytest

from runner.roads import Bump, Pothole, Sine, Step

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
    assert sub.height.tolist() == [0.3] and sub.t0.tolist() == [2.0]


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
