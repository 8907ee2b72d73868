"""ISO 8608 roads, ISO 2631-1 Wk, runner.metrics and runner.frequency_response."""

import numpy as np
import pytest

import runner
from runner.comfort import weighted_rms, wk
from runner.metrics import sampled_metrics
from runner.roads import ISO8608, ISO8608_GD0, ProfileRepeatsWarning, Sine, Step
from runner.simulation import LaneFailureWarning

SAMPLED_METRICS = sampled_metrics("passive")

# ISO 2631-1:1997, table 3: Wk at the one-third-octave centre frequencies (factor x 1000),
# 0.1 to 160 Hz (above, the table's band-limiting is steeper than the second-order
# sections of the definition we implement; the quarter-car's content is below 50 Hz)
WK_TABLE = {
    0.1: 31.2, 0.125: 48.6, 0.16: 79.0, 0.2: 121, 0.25: 182, 0.315: 263, 0.4: 352, 0.5: 418,
    0.63: 459, 0.8: 477, 1.0: 482, 1.25: 484, 1.6: 494, 2.0: 531, 2.5: 631, 3.15: 804,
    4.0: 967, 5.0: 1039, 6.3: 1054, 8.0: 1036, 10.0: 988, 12.5: 902, 16.0: 768, 20.0: 636,
    25.0: 513, 31.5: 405, 40.0: 314, 50.0: 246, 63.0: 186, 80.0: 132, 100.0: 88.7,
    125.0: 54.0, 160.0: 28.5,
}


def test_wk_magnitude_at_the_standards_table():
    f = np.array(list(WK_TABLE))
    expected = np.array(list(WK_TABLE.values())) / 1000
    np.testing.assert_allclose(np.abs(wk(f)), expected, rtol=0.012)


def test_weighted_rms_of_a_sine_is_its_rms_times_the_weighting():
    dt, f = 1e-3, 4.0
    t = np.arange(0, 10, dt)
    assert weighted_rms(3 * np.sin(2 * np.pi * f * t), dt) == \
        pytest.approx(3 / np.sqrt(2) * abs(wk(f)), rel=1e-9)


def test_iso8608_profile_has_the_standards_psd():
    road = ISO8608("D", speed=20.0, length=400.0, seed=3)
    n, _, _ = road.spectrum()
    assert n[0] >= 0.011 and n[-1] <= 2.83
    # the profile over one period, sampled finely: its periodogram at n_k is Gd(n_k)
    x = np.arange(0, 400.0, 0.05)
    h = road.displacement(x / 20.0)
    spectrum = np.fft.rfft(h - h.mean()) / len(x)
    freqs = np.fft.rfftfreq(len(x), 0.05)
    k = np.searchsorted(freqs, n)
    measured = 2 * np.abs(spectrum[k]) ** 2 * 400.0  # one-sided PSD, dn = 1/length
    expected = ISO8608_GD0["D"] * (n / 0.1) ** -2
    np.testing.assert_allclose(measured, expected, rtol=1e-6)
    # band-averaged in octaves, the class mean within the class bounds (factor 2)
    for lo in (0.011, 0.05, 0.2, 0.8):
        band = (n >= lo) & (n < 2 * lo)
        fit = np.mean(measured[band] * (n[band] / 0.1) ** 2)
        assert ISO8608_GD0["D"] / 2 < fit < ISO8608_GD0["D"] * 2


def test_iso8608_is_reproducible_smooth_and_starts_level():
    a = ISO8608("C", 20.0, 200.0, seed=1)
    t = np.linspace(0, 10, 20001)
    np.testing.assert_array_equal(a(t), ISO8608("C", 20.0, 200.0, seed=1)(t))
    assert not np.array_equal(a(t), ISO8608("C", 20.0, 200.0, seed=2)(t))
    assert a(np.array([0.0]))[0] == pytest.approx(0, abs=1e-15)
    assert np.max(np.abs(np.diff(a(t)))) < 2e-3  # no jumps at 0.5 ms sampling
    assert a.breakpoints().size == 0
    # class E is four times rougher in amplitude than class C (16x in PSD)
    ratio = np.std(ISO8608("E", 20.0, 200.0, seed=1)(t)) / np.std(a(t))
    assert ratio == pytest.approx(4.0, rel=1e-9)


def _exact_sum(road, t):
    """The definition, summed line by line: sum_k amp_k cos(2 pi n_k v t + phase_k) - h(0)."""
    n, amp, phase = road.spectrum()
    x = np.asarray(t) * road.speed
    return np.cos(2 * np.pi * np.outer(x, n) + phase) @ amp - np.sum(amp * np.cos(phase))


@pytest.mark.parametrize(("road_class", "length", "seed"),
                         [("A", 100.0, 0), ("C", 1200.0, 1), ("F", 333.3, 7), ("H", 5000.0, 11)])
def test_iso8608_realisation_is_the_exact_sum_within_the_stated_bound(road_class, length, seed):
    road = ISO8608(road_class, 20.0, length, seed=seed)
    _, amp, _ = road.spectrum()
    rms = np.sqrt(np.sum(amp**2) / 2)
    # between the samples (every 0.05 m at most), over more than one period (wrapped)
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0.0, 1.3 * length / 20.0, 3000))
    t = np.concatenate([t, (np.arange(1000) + 0.5) * road.pieces.knots[1] / 20.0])
    error = np.max(np.abs(road(t) - _exact_sum(road, t))) / rms
    assert error < 1e-3  # measured: at most 1.9e-4 over classes, lengths and seeds
    assert road.pieces.knots[1] <= 0.05  # the spacing


def test_iso8608_realisation_has_the_standards_slope_and_the_discrete_rms():
    from scipy.signal import welch

    road = ISO8608("D", speed=1.0, length=2000.0, seed=4)
    dx = 0.01
    h = road(np.arange(0.0, 2000.0, dx))  # one period, at speed 1 m/s: t is the distance
    _, amp, _ = road.spectrum()
    assert np.sqrt(np.mean((h - h.mean()) ** 2)) == pytest.approx(np.sqrt(np.sum(amp**2) / 2),
                                                                  rel=1e-5)
    freqs, psd = welch(h, fs=1 / dx, nperseg=2**14)
    band = (freqs >= 0.05) & (freqs <= 2.0)
    slope = np.polyfit(np.log(freqs[band]), np.log(psd[band]), 1)[0]
    assert slope == pytest.approx(-2.0, abs=0.1)


def test_iso8608_speed_seed_and_length_per_lane():
    lanes = ISO8608("C", np.array([10.0, 20.0, 20.0]), np.array([200.0, 200.0, 300.0]),
                    seed=np.array([1, 1, 2]))
    t = np.tile(np.linspace(0.0, 9.0, 50), (3, 1))
    for i, (v, length, seed) in enumerate([(10.0, 200.0, 1), (20.0, 200.0, 1),
                                           (20.0, 300.0, 2)]):
        np.testing.assert_array_equal(lanes(t)[i], ISO8608("C", v, length, seed)(t[i]))
    assert len(lanes.pieces.knots) == 4000 + 6000  # one realisation per (length, seed)


def test_a_run_longer_than_the_profile_warns_and_one_period_does_not(recwarn):
    road = ISO8608("C", 20.0, 100.0, seed=1)
    runner.simulate("passive", road, 5.0)
    assert not [w for w in recwarn if issubclass(w.category, ProfileRepeatsWarning)]
    with pytest.warns(ProfileRepeatsWarning, match="covers 110 m"):
        runner.sweep("passive", ISO8608("C", 20.0, 100.0), 5.0, {"speed": [10.0, 22.0]})


def test_an_absurd_length_is_refused_at_once_with_the_memory_it_needs():
    with pytest.raises(ValueError, match=r"length: a profile of 1e\+09 m, sampled every 0.05 "
                                         r"m, needs about 1.34e\+03 GiB; expected at most"):
        ISO8608("C", 20.0, 1e9)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"road_class": "Z"}, "road_class: expected one of A, B"),
        ({"road_class": 3}, "road_class: expected one of"),
        ({"speed": 0.0}, "speed: expected values > 0"),
        ({"speed": -20.0}, "speed: expected values > 0"),
        ({"length": 0.3}, "length: expected a profile long enough"),
        ({"seed": 1.5}, "seed: expected an integer >= 0"),
        ({"seed": 2**53}, "seed: expected an integer >= 0 .* below 2.53"),
        ({"length": 1e308}, "length: a profile of 1e.308 m"),
    ],
)
def test_iso8608_bad_input(kwargs, message):
    args = {"road_class": "C", "speed": 20.0, "length": 200.0, **kwargs}
    with pytest.raises(ValueError, match=message):
        ISO8608(**args)


def test_random_road_rms_matches_the_spectral_integral_of_the_transfer_function():
    road = ISO8608("C", speed=20.0, length=200.0, seed=5)
    n, amp, _ = road.spectrum()
    t_end = 30.0  # the profile repeats every 10 s: transients die in the first period
    with pytest.warns(ProfileRepeatsWarning, match="covers 600 m of a profile that repeats "
                                                   r"every 200 m \(10 s at 20 m/s\)"):
        sol = runner.simulate("passive", road, t_end, t_eval=np.linspace(10.0, t_end, 20001),
                              rtol=1e-8, atol=1e-11)
    for output, series in (("deflection", sol["xs"] - sol["xu"]),
                           ("tire_deflection", sol["xu"] - road(sol.t))):
        h = runner.frequency_response("passive", n * 20.0, output=output)
        predicted = np.sqrt(np.sum(np.abs(h) ** 2 * amp**2 / 2))
        assert np.sqrt(np.mean(series**2)) == pytest.approx(predicted, rel=0.01), output


@pytest.mark.parametrize("model", ["passive", "skyhook"])
@pytest.mark.parametrize("output", ["body_acc", "deflection", "tire_deflection"])
def test_frequency_response_equals_the_simulated_steady_state(model, output):
    f, amplitude = 1.7, 0.01
    t = np.linspace(16.0, 20.0, 4001)  # whole periods after the transient
    sol = runner.simulate(model, Sine(amplitude, f), 20.0, t_eval=t, rtol=1e-10, atol=1e-13)
    signal = {"body_acc": sol.outputs["body_acc"], "deflection": sol["xs"] - sol["xu"],
              "tire_deflection": sol["xu"] - Sine(amplitude, f)(t)}[output]
    # fit a cos + b sin at the road frequency: the complex gain against the road's sine
    basis = np.column_stack([np.sin(2 * np.pi * f * t), np.cos(2 * np.pi * f * t)])
    (s_coef, c_coef), *_ = np.linalg.lstsq(basis, signal, rcond=None)
    measured = complex(s_coef, c_coef) / amplitude
    h = runner.frequency_response(model, [f], output=output)[0]
    assert abs(measured - h) <= 1e-6 * abs(h)


def test_frequency_response_physics():
    p = runner.PAPER_PARAMS
    zero = runner.frequency_response("passive", [0.0, 1e-4], output="deflection")
    assert abs(zero[0]) == 0 and abs(zero[1]) < 1e-6
    assert abs(runner.frequency_response("passive", [0.0], output="body_acc")[0]) == 0
    high = runner.frequency_response("skyhook", [1e4], output="tire_deflection")[0]
    assert high == pytest.approx(-1, abs=1e-3)  # the wheel no longer follows the road
    # undamped: at sqrt(Ks/Ms) the sprung mass is a perfect vibration absorber for the
    # wheel, which stands still: tyre deflection = -xr
    absorber = np.sqrt(p["Ks"] / p["Ms"]) / (2 * np.pi)
    h = runner.frequency_response("passive", [absorber], params={"Cs": 0.0},
                                  output="tire_deflection")[0]
    assert h == pytest.approx(-1, abs=1e-9)
    # the ideal sky-hook with alpha = 1 is the passive suspension with Cs = Csky
    f = np.linspace(0.1, 30, 50)
    np.testing.assert_allclose(
        runner.frequency_response("skyhook", f, params={"alpha": 1.0, "Csky": 2000.0}),
        runner.frequency_response("passive", f, params={"Cs": 2000.0}), rtol=1e-12)


def test_frequency_response_bad_input():
    with pytest.raises(ValueError, match="expected a linear model"):
        runner.frequency_response("hybrid", [1.0])
    with pytest.raises(ValueError, match="output: expected one of"):
        runner.frequency_response("passive", [1.0], output="nosuch")
    with pytest.raises(ValueError, match="freqs_hz: expected finite frequencies"):
        runner.frequency_response("passive", [-1.0])
    with pytest.raises(ValueError, match="model: expected one of"):
        runner.frequency_response("nosuch", [1.0])


def test_metrics_of_a_step_and_a_random_road():
    step = runner.metrics(runner.simulate("skyhook", Step(0.1), 3.0))
    res = runner.sweep("skyhook", Step(0.1), 3.0, {"alpha": [0.5]})
    assert step["peak_xs"] == pytest.approx(res["peak_xs"][0], rel=1e-6)
    # metrics sample the dense output at 1 kHz; the sweep's peaks are exact
    assert step["max_deflection"] == pytest.approx(res["max_deflection"][0], rel=1e-3)
    assert step["max_deflection"] <= res["max_deflection"][0]
    assert step["travel_exceeded"] == pytest.approx(step["max_deflection"] - 0.1)
    assert 0 < step["rms_body_acc_wk"] < step["rms_body_acc"]
    assert step["lift_off"] == 1.0 and step["static_load"] == pytest.approx(352.5 * 9.81)
    assert 0 < step["settling_time"] < 3.0
    smooth = runner.metrics(runner.simulate("passive", ISO8608("B", 20.0, 200.0), 10.0))
    assert smooth["lift_off"] == 0.0 and smooth["travel_exceeded"] == 0.0
    assert smooth["rms_dynamic_tire_load"] == pytest.approx(
        runner.PAPER_PARAMS["Kt"] * smooth["rms_tire_deflection"], rel=1e-3)
    with pytest.raises(ValueError, match=r"solution: expected the result of runner\.simulate"):
        runner.metrics("nope")


def test_sweeps_report_the_metrics_of_each_point():
    road = ISO8608("C", 20.0, 60.0, seed=2)
    res = runner.sweep("hybrid", road, 3.0, {"Csky": [1000.0, 5000.0]}, metrics=True)
    for i, csky in enumerate([1000.0, 5000.0]):
        single = runner.metrics(runner.simulate("hybrid", road, 3.0, params={"Csky": csky}))
        for name in ("rms_body_acc_wk", "rms_deflection", "rms_dynamic_tire_load", "lift_off",
                     "travel_exceeded"):
            assert res[name][i] == pytest.approx(single[name], rel=1e-9, abs=1e-12), name
    with pytest.raises(ValueError, match="t_eval: expected None with metrics=True"):
        runner.sweep("hybrid", road, 3.0, {"Csky": [1000.0]}, metrics=True, t_eval=[1.0])


def test_sweep_metrics_over_a_grid_of_the_travel_limit():
    limits = [0.05, 0.2]
    res = runner.sweep("passive", Step(0.1), 1.0, {"x_def_max": limits, "Cs": [1500.0, 3000.0]},
                       metrics=True)
    for i in range(len(res)):
        params = {"x_def_max": res["x_def_max"][i], "Cs": res["Cs"][i]}
        single = runner.metrics(runner.simulate("passive", Step(0.1), 1.0, params=params))
        assert res["travel_exceeded"][i] == pytest.approx(single["travel_exceeded"], abs=1e-12)
    assert np.all(res["travel_exceeded"][res["x_def_max"] == 0.2] == 0)
    assert np.all(res["travel_exceeded"][res["x_def_max"] == 0.05] > 0)


def test_settling_time_is_the_first_sample_after_which_the_excursion_stays_in_band():
    from runner.metrics import settling_time

    t = np.linspace(0.0, 10.0, 10001)
    decay = np.exp(-t) * np.cos(3 * t)  # last outside 2 %: a little before -ln(0.02) = 3.91 s
    lanes = np.stack([decay, np.full_like(t, 0.01), np.sin(t)])
    settled = settling_time(t, lanes, np.array([0.02, 0.02, 0.02]))
    outside = np.flatnonzero(np.abs(decay) > 0.02)
    assert settled[0] == t[outside[-1] + 1] and 3.0 < settled[0] < 3.91
    assert settled[1] == 0.0  # never leaves the band
    assert settled[2] == np.inf  # still outside at the end
    assert settling_time(t, decay, 0.02) == settled[0]


def test_sweep_metrics_over_seeds_and_speeds_equal_single_runs_lane_by_lane():
    road = ISO8608("C", 20.0, 200.0)
    grid = {"seed": [1, 2, 3], "speed": [10.0, 20.0], "Csky": [800.0, 4000.0]}
    res = runner.sweep("skyhook", road, 6.0, grid, metrics=True, t_start=1.0, threads=2)
    assert len(res) == 12 and np.all(res["status"] == 0)
    for i in range(len(res)):
        lane_road = ISO8608("C", res["speed"][i], 200.0, seed=int(res["seed"][i]))
        single = runner.metrics(runner.simulate("skyhook", lane_road, 6.0,
                                                params={"Csky": res["Csky"][i]}), t_start=1.0)
        for name in SAMPLED_METRICS:
            assert res[name][i] == pytest.approx(single[name], rel=1e-9, abs=1e-12), name


def test_a_batch_whose_lanes_all_fail_keeps_the_sweep():
    with pytest.warns(LaneFailureWarning, match="2 of 2 points did not reach t_end"):
        res = runner.sweep("passive", Step(0.05), 1.0, {"height": [0.05, 0.1]}, metrics=True,
                           max_steps=5, threads=1)
    assert np.all(res["status"] == -2) and np.all(np.isnan(res["rms_deflection"]))


def test_the_spectrum_of_one_lane_given_as_arrays():
    road = ISO8608("C", np.array([20.0]), np.array([200.0]), np.array([1]))
    phase = road.spectrum()[2]
    np.testing.assert_array_equal(phase, ISO8608("C", 20.0, 200.0, 1).spectrum()[2])


def test_a_failed_lane_keeps_the_others_and_has_nan_metrics():
    with pytest.warns(LaneFailureWarning, match=r"1 of 2 points .*status -1.*metrics are NaN"):
        res = runner.sweep("passive", Step(0.1), 1.0, {"Ms": [315.0, 1e-300]}, metrics=True)
    assert res["status"][0] == 0 and res["status"][1] < 0
    single = runner.metrics(runner.simulate("passive", Step(0.1), 1.0))
    assert res["rms_deflection"][0] == pytest.approx(single["rms_deflection"], rel=1e-12)
    assert all(np.isnan(res[name][1]) for name in SAMPLED_METRICS)


def test_batches_are_sized_by_memory_and_keep_every_thread_busy():
    from runner.simulation import BATCH_MEMORY, _batch_size

    assert _batch_size(16, 1000, 8192, 2) == 8  # a small grid: one batch per thread
    assert _batch_size(1000, 1000, 8192, 1) == 1000
    assert _batch_size(1000, 1000, 300, 1) == 250  # at most 300, of equal sizes
    per_lane = BATCH_MEMORY // 40
    size = _batch_size(256, per_lane, 8192, 2)
    assert size * per_lane <= BATCH_MEMORY // 2 and -(-256 // size) % 2 == 0


def test_monte_carlo_memory_is_bounded_by_the_batch_not_the_number_of_seeds(monkeypatch):
    from runner import simulation

    seeds = np.arange(24)
    expected = runner.sweep("passive", ISO8608("C", 20.0, 300.0), 2.0, {"seed": seeds},
                            metrics=True, threads=1)
    realisations = []
    batch = simulation._sweep_batch

    def spy(model, road, *args):
        out = batch(model, road, *args)
        realisations.append(road.pieces.nbytes)
        return out

    # room for a few lanes' samples and realisations per batch
    monkeypatch.setattr(simulation, "BATCH_MEMORY",
                        5 * (2000 * 36 + road_bytes(300.0)))
    monkeypatch.setattr(simulation, "_sweep_batch", spy)
    res = runner.sweep("passive", ISO8608("C", 20.0, 300.0), 2.0, {"seed": seeds}, metrics=True,
                       threads=1)
    assert len(realisations) >= 5
    assert max(realisations) <= 6 * road_bytes(300.0)
    for name in ("rms_body_acc_wk", "peak_xs"):
        np.testing.assert_array_equal(res[name], expected[name])


def road_bytes(length):
    """The pieces of one ISO 8608 realisation [bytes]."""
    return ISO8608("C", 20.0, length).pieces.nbytes
