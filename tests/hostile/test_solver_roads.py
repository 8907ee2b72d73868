"""Issue 24, the solver and the roads: many stops (H2), event location (25), profiles far
along a road (W2) or at extreme scales (U4), strict CSV numbers (W5), a CSV profile's start
(26), the memory of an ISO 8608 realisation (M2) and the seed in a road's repr (27)."""

import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import runner
from runner import dopri5
from runner.roads import ISO8608, Profile, Step, iso8608

from ..test_limits import _event_driven, _hand_written


def _cpu_seconds(run, repeats=3):
    """The least CPU time [s] of this process over ``repeats`` calls of ``run``."""
    best = np.inf
    for _ in range(repeats):
        start = time.process_time()
        run()
        best = min(best, time.process_time() - start)
    return best


def test_h2_many_stops_are_each_landed_on_and_cost_one_step_not_the_whole_table():
    stops = np.linspace(0.0, 1.0, 5002)[1:-1]
    sol = dopri5.solve(lambda t, y: -y, (0.0, 1.0), [1.0], tstops=stops, max_steps=10**6)
    assert sol.success and np.all(np.isin(stops, sol.t))  # lands on every stop exactly
    assert sol.y[0, -1] == pytest.approx(np.exp(-1.0), rel=1e-9)
    # stops outside the interval pad every lane's table (as t1): with the next stop searched
    # along the whole table at each stop, 500 stops in a table of 1 000 501 took 15-35x the
    # time of the table of 501 (500 x 1e6 comparisons and 8 MB row copies); now 1.3x
    inside = np.linspace(0.0, 1.0, 502)[1:-1]
    outside = np.linspace(2.0, 3.0, 1_000_000)

    def run(tstops):
        return lambda: dopri5.solve(lambda t, y: -y, (0.0, 1.0), [1.0], tstops=tstops)

    alone = _cpu_seconds(run(inside))
    padded = _cpu_seconds(run(np.concatenate([inside, outside])), repeats=2)
    assert padded < 3.0 * alone + 0.1


@pytest.mark.parametrize("model", ["passive_limits", "skyhook_limits"])
def test_25_every_switch_is_located_to_the_tolerance_at_rtol_1e_10(model):
    _, switches = _event_driven(model, 0.3, 3.0, np.linspace(0.01, 3.0, 30))
    sol = runner.simulate(model, Step(0.3), 3.0, rtol=1e-10, atol=1e-14)
    dense = sol.sol
    changed = np.diff(dense.modes) != 0
    changes = dense.t_old[1:][changed]
    assert len(changes) == len(switches) >= 10
    # measured: within 7e-11 s (the touchdown at 0.937744 s of passive_limits was 8e-8 late,
    # located on the smallest indicator, a stop's 4e-4 m against the tyre's thousands of N)
    np.testing.assert_allclose(changes, [s for s, _ in switches], rtol=0, atol=5e-9)
    # each switch's indicator where it switches: zero to rounding (in m for the stops, N for
    # the tyre); measured: within 5e-15 m and 2e-11 N (the touchdown's was 0.066 N)
    p = runner.default_params(model)
    _, surfaces = _hand_written(model, p, 0.3)
    flipped = (dense.modes[:-1] ^ dense.modes[1:])[changed]
    for t, bits in zip(changes, flipped):
        (k,) = [k for k in range(3) if bits >> k & 1]
        assert abs(surfaces[k](dense(t))) < (1e-6 if k == 2 else 1e-12), (t, k)


def _wavy(x0):
    x = x0 + np.arange(6) * 16.0
    return Profile(x, 0.01 * np.sin(np.arange(6.0)), 16.0, start=x[0])


@pytest.mark.parametrize("x0", [1e15, 1e17, -1e17])
def test_w2_a_profile_far_along_a_road_keeps_its_spacing(x0):
    t = np.linspace(0.0, 4.9, 491)
    near = _wavy(0.0)(t)
    far = _wavy(x0)(t)
    np.testing.assert_allclose(far, near, rtol=0, atol=1e-15)  # it was a staircase
    sol = runner.simulate("passive", _wavy(x0), 4.9, t_eval=t)
    np.testing.assert_allclose(sol.y, runner.simulate("passive", _wavy(0.0), 4.9, t_eval=t).y,
                               rtol=0, atol=1e-15)


@pytest.mark.parametrize("distance", [
    [0.0, 5e-324, 1e-323, 1.5e-323, 2e-323],  # the slopes overflow
    [0.0, 1e-200, 2e-200, 3e-200, 4e-200],  # (this one gave NaN roads)
    [-1e308, 0.0, 1e308, 1.5e308, 1.7e308],  # the span overflows
])
def test_u4_extreme_distances_are_refused_naming_the_samples(distance):
    with pytest.raises(ValueError, match=r"^distance"):
        Profile(distance, [0.0, 0.01, -0.01, 0.02, 0.0], 1.0, start=distance[0])


def test_u4_large_distances_and_elevations():
    z = [0.0, 0.01, -0.01, 0.02, 0.0]
    for x, zs in [(np.arange(5.0), [0.0, 1e308, -1e308, 1e308, 0.0]),  # overflows
                  (np.arange(5) * 1e300, z)]:  # its c2 and c3 [m^-1, m^-2] underflow to 0
        with pytest.raises(ValueError, match=r"^distance, elevation: the cubic spline"):
            Profile(x, zs, 1.0)
    # spans of 4e-60 to 4e60 m: the road in time as that of a span of 4 m
    t = np.linspace(0.0, 3.9, 40)
    unit = Profile(np.arange(5.0), z, 1.0)(t)
    for scale in (1e-60, 1e60):
        np.testing.assert_allclose(Profile(np.arange(5) * scale, z, scale)(t), unit,
                                   rtol=0, atol=1e-16)


@pytest.mark.parametrize("cell", ["1_0", "\u0661\u0660", "\uff11\uff10", "0x10", "1e", "."])
def test_w5_csv_numbers_are_read_strictly(tmp_path, cell):
    path = tmp_path / "road.csv"
    path.write_text(f"x,z\n0,0\n1,0.01\n2,0\n{cell},0.02\n20,0\n", encoding="utf-8")
    with pytest.raises(ValueError, match=r"line 5: expected two numbers"):
        Profile.from_csv(path, 10.0)


def test_w5_csv_numbers_as_written_are_read(tmp_path):
    path = tmp_path / "road.csv"
    path.write_text("0, 0\n+1.5,1E-2\n.5e1,-0.\n1e1 ,0\n", encoding="utf-8")
    road = Profile.from_csv(path, 10.0)
    np.testing.assert_array_equal(road.distance, [0.0, 1.5, 5.0, 10.0])
    np.testing.assert_array_equal(road.elevation, [0.0, 0.01, 0.0, 0.0])


def test_26_a_csv_profile_starts_at_its_first_sample(tmp_path):
    x = 0.113696 + np.arange(40) * 0.25
    z = 0.01 * np.sin(x)
    path = tmp_path / "road.csv"
    path.write_text("".join(f"{a!r},{b!r}\n" for a, b in zip(x.tolist(), z.tolist())),
                    encoding="utf-8")
    road = Profile.from_csv(path, 2.0)
    assert road.start == x[0]
    t = np.linspace(0.0, 4.0, 9)
    np.testing.assert_array_equal(road(t), Profile(x, z, 2.0, start=x[0])(t))
    assert Profile.from_csv(path, 2.0, start=1.0).start == 1.0


def _traced_peak(code):
    """tracemalloc's peak [bytes] at the end of ``code`` (which starts it), in a new process."""
    script = textwrap.dedent("""
        import tracemalloc
        import numpy as np
        from runner.roads import iso8608
        {code}
        print(tracemalloc.get_traced_memory()[1])
    """).format(code=textwrap.dedent(code).strip())
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         check=True, timeout=300)
    return int(out.stdout.split()[-1])


def test_m2_a_realisation_is_built_within_its_stated_memory():
    length = 5e4
    n = iso8608.n_samples(length)
    peak = _traced_peak(f"""
        tracemalloc.start()
        iso8608._realisation("C", {length}, 1)  # (kept in the cache)
        iso8608.CACHE_BYTES = 1  # the next build cuts the cache first: nothing kept
        tracemalloc.reset_peak()
        iso8608._realisation("C", {length}, 2)
    """)
    # measured: 56 bytes per sample (65 in resident memory); it was 205, on top of the 40 of
    # the one kept (a length sweep at 655 km peaked at 3.07 GiB, now 0.89 GiB)
    assert peak <= iso8608.BUILD_BYTES_PER_SAMPLE * n
    assert iso8608.MAX_REALISATION_BYTES <= 2**30  # a road fits in a sweep batch's memory
    with pytest.raises(ValueError, match=r"expected at most 7.46e\+05 m \(1 GiB\)"):
        ISO8608("C", 20.0, 7.5e5)


def test_m2_the_realisation_is_the_periodic_spline_through_the_exact_samples():
    from scipy.interpolate import CubicSpline

    road = ISO8608("C", 20.0, 300.0, seed=4)
    n, amp, phase = road.spectrum()
    x = np.linspace(0.0, 300.0, iso8608.n_samples(300.0) + 1)
    exact = (amp * np.cos(2 * np.pi * np.outer(x, n) + phase)).sum(axis=1)
    spline = CubicSpline(x, np.append(exact[:-1], exact[0]), bc_type="periodic")
    t = np.linspace(0.0, 15.0, 4001)
    np.testing.assert_allclose(road(t), spline(20.0 * t) - spline(0.0), rtol=0, atol=1e-14)


def test_27_a_seed_is_shown_as_the_integer_it_is():
    assert repr(ISO8608("C", 20.0, 200.0, seed=1.0)).endswith("seed=1)")
    lanes = ISO8608("C", 20.0, 200.0, seed=np.array([1.0, 2.0]))
    assert repr(lanes).endswith("seed=array([1, 2]))")
    assert repr(lanes.take(np.array([1]))).endswith("seed=2)")
    np.testing.assert_array_equal(lanes(np.zeros((2, 1))), 0.0)


def test_w2_read_only_samples_are_checked_like_any_others():
    """A read-only array (np.load's memory map, a frozen DataFrame) is no profile's own."""
    elevation = np.zeros(50)
    elevation[10] = np.nan
    elevation.flags.writeable = False
    with pytest.raises(ValueError, match="elevation: expected finite values, got nan at index 10"):
        Profile(np.linspace(0.0, 100.0, 50), elevation, 10.0)
