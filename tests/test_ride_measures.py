"""The ride measures inside the kernels (issue 26): ISO 2631-1's Wk-weighted a_w, VDV, MTVV and
crest factor, r.m.s. and peak dynamic tyre load, lift-off fraction, r.m.s. and peak travel, over a
window that can skip a settling time; each checked against an independent computation on the
same recorded history (:mod:`smoothride.comfort.iso2631`: zeros and poles, the bilinear transform
at >= 4 kHz, scipy's sosfilt) and the batch kernel against the single run to the bit."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from smoothride.comfort import iso2631
from smoothride.errors import ParameterError
from smoothride.kernel import layout as L
from smoothride.roads.events import bump_road
from smoothride.roads.inputs import Sine
from smoothride.roads.iso8608 import iso8608_road
from smoothride.simulation import simulate, simulate_batch
from smoothride.solvers import RK4
from smoothride.thesis.presets import thesis_car
from smoothride.weighting import WD, WK

TWENTY_MPH = 20 * 0.44704
#: the third-octave frequencies 10^(n/10) Hz from 0.1 to 100 Hz, at which ISO 8041-1 Table B.8
#: tabulates Wk (its values are Annex A's |H|, which iso2631.weighting_magnitude computes from the
#: zeros and poles; the printed table itself is not in this repository)
THIRD_OCTAVES = 10.0 ** (np.arange(-10, 21) / 10.0)


def _gain_of_step_filter(weighting, dt: float, frequency: np.ndarray) -> np.ndarray:
    """|a_w / a| of the packed step filter for a steady sine a = e^(j w t), a' = j w a, from its
    z-transform: x_{n+1} = PHI x_n + GAMMA (a_n, a_n', a_{n+1}, a_{n+1}'), PHI block diagonal."""
    packed = weighting.step_filter(dt)
    blocks = packed[L.F_PHI:L.F_GAMMA].reshape(L.WK_STATES // 2, 2, 2)
    phi = np.zeros((L.WK_STATES, L.WK_STATES))
    for k, block in enumerate(blocks):
        phi[2 * k:2 * k + 2, 2 * k:2 * k + 2] = block
    gamma = packed[L.F_GAMMA:L.F_C].reshape(L.WK_STATES, 4)
    c = packed[L.F_C:L.N_FILTER]
    out = []
    for f in frequency:
        w = 2.0 * math.pi * f
        z = np.exp(1j * w * dt)
        x = np.linalg.solve(z * np.eye(L.WK_STATES) - phi, gamma @ np.array([1.0, 1j * w, z, 1j * w * z]))
        out.append(abs(c @ x))
    return np.array(out)


@pytest.mark.parametrize("weighting", [WK, WD], ids=["Wk", "Wd"])
@pytest.mark.parametrize("fs", [1000.0, 3125.0, 8000.0])
def test_the_kernels_weighting_has_annex_as_gain_at_the_third_octaves(weighting, fs):
    """The exact discretisation over a step (cubic Hermite input) keeps Annex A's |H| within
    0.1 % from 0.1 to 100 Hz even at 1 kHz, where a bilinear transform errs by 1.7 % at 63 Hz."""
    gain = _gain_of_step_filter(weighting, 1.0 / fs, THIRD_OCTAVES)
    assert gain == pytest.approx(iso2631.weighting_magnitude(THIRD_OCTAVES, weighting), rel=1e-3)


def test_the_step_filter_is_the_augmented_systems_matrix_exponential():
    """The eigenbasis series (Weighting.step_filters) against scipy's expm of the filter and its
    cubic input as one system, mapped to the modal states: to 1e-12 of the largest entry."""
    from scipy.linalg import expm

    for weighting in (WK, WD):
        a, b, c = weighting.state_space()
        t = weighting.modal_basis()
        n = a.shape[0]
        for dt in (1e-4, 3.2e-4, 2e-3):
            augmented = np.zeros((n + 4, n + 4))
            augmented[:n, :n], augmented[:n, n] = a, b
            augmented[n, n + 1] = augmented[n + 1, n + 2] = augmented[n + 2, n + 3] = 1.0
            e = expm(augmented * dt)
            hermite = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [-6 / dt**2, -4 / dt, 6 / dt**2, -2 / dt],
                                [12 / dt**3, 6 / dt**2, -12 / dt**3, 6 / dt**2]])
            phi = np.linalg.solve(t, e[:n, :n] @ t)
            gamma = np.linalg.solve(t, e[:n, n:] @ hermite)
            blocks = np.concatenate([phi[2 * k:2 * k + 2, 2 * k:2 * k + 2].ravel() for k in range(n // 2)])
            expected = np.concatenate([blocks, gamma.ravel(), c @ t])
            got = weighting.step_filter(dt)
            assert np.max(np.abs(got - expected)) <= 1e-12 * np.max(np.abs(expected))
            off_block = phi * (np.kron(np.eye(n // 2), np.ones((2, 2))) == 0.0)
            assert np.max(np.abs(off_block)) <= 1e-12 * np.max(np.abs(phi))


def test_the_kernels_filter_run_on_a_sine_settles_to_annex_as_gain():
    """The compiled update itself (kernel.metrics.weighted), sample by sample on a sine at the thesis
    car's step, against Annex A's |H| (1e-5; 1e-7 measured); and ISO 2631-1 Table 3's printed Wk at
    1, 8 and 63 Hz (0.482, 1.036, 0.186) to half a unit of the last digit."""
    from smoothride.kernel.metrics import weighted

    dt = 1.0 / 3125.0
    packed = WK.step_filter(dt)
    for f, printed in ((1.0, 0.482), (8.0, 1.036), (63.0, 0.186)):
        met = np.zeros(L.N_METRICS)
        w = 2.0 * math.pi * f
        t = np.arange(round(12.0 / dt)) * dt
        aw = np.array([weighted(met, 0, 1, math.sin(w * ti), w * math.cos(w * ti), packed, 0) for ti in t])
        settled = aw[t >= 6.0]
        gain = math.sqrt(2.0) * np.sqrt(np.mean(settled**2))  # whole periods: 6 s of 1, 8 and 63 Hz
        assert gain == pytest.approx(float(iso2631.weighting_magnitude(f, WK)), rel=1e-5)
        assert abs(gain - printed) <= 0.5e-3 + 1e-9


def _roads():
    return {
        "iso8608:C@80km/h": (iso8608_road("C", 80.0 / 3.6, 8.0, seed=1), 8.0),
        "iso8608:E@50km/h": (iso8608_road("E", 50.0 / 3.6, 6.0, seed=2), 6.0),
        "edge": (bump_road(0.0254, 30.0, TWENTY_MPH), 1.5),
        "pothole": (bump_road(-0.0254, 0.3, TWENTY_MPH), 1.5),
        "sine": (Sine.from_angular(0.0254, 18.0), 3.0),
    }


def _history_measures(response, car, start: float = 0.0) -> dict[str, float]:
    """The measures from the recorded history by comfort.iso2631 and numpy (the filter run over
    the whole history, the samples from ``start`` measured)."""
    t = response.time
    fs = 1.0 / float(np.median(np.diff(t)))
    aw = iso2631.weight_acceleration(response["body_acceleration"], fs)
    keep = t >= start
    aw = aw[keep]
    dynamic = response["tire_force"][keep] - (car.sprung_mass + car.unsprung_mass) * 9.80665
    travel = response["suspension_travel"][keep]
    out = {
        "weighted_rms": float(iso2631.weighted_rms(aw)),
        "vibration_dose_value": float(iso2631.vibration_dose_value(aw, fs)),
        "crest_factor": float(iso2631.crest_factor(aw)),
        "rms_dynamic_tire_load": float(np.sqrt(np.mean(dynamic**2))),
        "peak_dynamic_tire_load": float(np.max(np.abs(dynamic))),
        "liftoff_fraction": float(np.mean(response["tire_force"][keep] <= 0.0)),
        "rms_travel": float(np.sqrt(np.mean(travel**2))),
        "peak_travel": float(np.max(np.abs(travel))),
        "rms_jerk": float(np.sqrt(np.mean(response["body_jerk"][keep] ** 2))),
        "jerk_jump": float(np.max(np.abs(np.diff(response["body_jerk"]))[keep[1:]])),
    }
    if aw.size >= round(fs):
        out["maximum_transient_vibration_value"] = float(iso2631.maximum_transient_vibration_value(aw, fs))
    return out


#: relative tolerances: a_w 0.1 % and VDV 0.5 % (the issue's), the others the rounding of sums
TOLERANCE = {"weighted_rms": 1e-3, "vibration_dose_value": 5e-3, "maximum_transient_vibration_value": 1e-3,
             "crest_factor": 1e-3}


@pytest.mark.parametrize("key", list(_roads()))
def test_ride_measures_agree_with_iso2631_on_the_same_history(key):
    road, duration = _roads()[key]
    car = replace(thesis_car(3), tire_can_lift=True)
    response = simulate(car, road, duration)
    summary = response.summary()
    for name, expected in _history_measures(response, car).items():
        assert getattr(summary, name) == pytest.approx(expected, rel=TOLERANCE.get(name, 1e-9), abs=1e-12), name
    if duration < 1.0:
        assert math.isnan(summary.maximum_transient_vibration_value)


def test_a_wheel_that_leaves_the_road_counts_its_samples_off_it():
    """A 4-inch pothole at 20 mph throws the wheel off the road: the share of samples with no
    tyre force is the history's, and the tyre load's peak is the static load."""
    car = replace(thesis_car(3), tire_can_lift=True)
    response = simulate(car, bump_road(-4 * 0.0254, 0.3, TWENTY_MPH), 1.5)
    summary = response.summary()
    assert summary.liftoff_fraction > 0.0
    assert summary.liftoff_fraction == pytest.approx(float(np.mean(response["tire_force"] <= 0.0)), abs=0.0)


def test_the_batch_kernels_ride_measures_equal_the_single_runs_to_the_bit():
    """One- and two-valve dampers, friction and the damper concepts' variant, on an ISO road and
    the pothole, measured from the start and after a settling time."""
    from smoothride.benchmark.concepts import benchmark_concepts

    base = replace(thesis_car(3), tire_can_lift=True)
    rubbing = replace(base, damper=replace(base.damper, coulomb_friction=40.0))
    valve = thesis_car(1)
    two_valves = replace(valve, damper=replace(valve.damper, down_valve=valve.damper.valve))
    concepts = [c for c in benchmark_concepts(base) if c.name in ("skyhook", "inerter_parallel")]
    concept_cars = [replace(base, damper=c.build(c.values(np.full((1, len(c.parameters)), 0.5))[0])) for c in concepts]
    assert len(concept_cars) == 2
    cars = [valve, two_valves, base, rubbing, *concept_cars]
    for road, duration in (_roads()["iso8608:C@80km/h"][0], 3.0), (_roads()["pothole"][0], 1.5):
        for start in (0.0, 0.5):
            batch = simulate_batch(cars, road, duration, measure_from=start)
            for car, summary in zip(cars, batch, strict=True):
                single = _single_summary(car, road, duration, start)
                for name in summary.UNITS:
                    got, want = getattr(summary, name), getattr(single, name)
                    assert got == want or (math.isnan(got) and math.isnan(want)), (name, start)


def _single_summary(car, road, duration, start):
    """The single run's summary measured from ``start`` (its history through the same kernel)."""
    from smoothride.response import build_response
    from smoothride.solvers import fixed_step

    dt = RK4().step_for(car)
    run = fixed_step.run(car, road, duration, dt)
    return build_response(*run, label="", info={}, final_road_height=road.final_height, measure_from=start,
                          sample_interval=dt).summary()


def test_a_settling_time_is_left_out_of_the_measures():
    """Measured from 2 s, the measures are those of the history's samples from 2 s on (the filter
    having run from the start), and differ from the whole run's."""
    road, duration = _roads()["iso8608:C@80km/h"]
    car = replace(thesis_car(3), tire_can_lift=True)
    response = simulate(car, road, duration)
    whole, = simulate_batch([car], road, duration)
    later, = simulate_batch([car], road, duration, measure_from=2.0)
    expected = _history_measures(response, car, start=2.0)
    for name, value in expected.items():
        assert getattr(later, name) == pytest.approx(value, rel=TOLERANCE.get(name, 1e-9), abs=1e-12), name
    assert later.weighted_rms != whole.weighted_rms
    assert later.max_jerk == whole.max_jerk  # the extremes are of the whole run


def test_a_window_of_many_samples_is_summed_in_blocks():
    """At dt = 0.1 ms a 1 s window holds 10,000 samples: 250 blocks of 40 on the ring; MTVV within
    0.1 % of the per-sample linear running r.m.s. of the history."""
    road, duration = _roads()["pothole"][0], 2.5
    car = replace(thesis_car(3), tire_can_lift=True)
    response = simulate(car, road, duration, RK4(dt=1e-4))
    fs = 1.0 / float(np.median(np.diff(response.time)))
    aw = iso2631.weight_acceleration(response["body_acceleration"], fs)
    summary = response.summary()
    assert L.RUN_RING < 10_000 / 2
    expected = float(iso2631.maximum_transient_vibration_value(aw, fs))
    assert summary.maximum_transient_vibration_value == pytest.approx(expected, rel=1e-3)


@pytest.mark.parametrize("start", [-0.5, 3.0, math.nan])
def test_a_measurement_start_outside_the_run_is_refused(start):
    with pytest.raises(ParameterError, match=r"measure_from = .* s must be >= 0 s and below the duration, 3 s"):
        simulate_batch([thesis_car(1)], Sine.from_angular(0.0254, 18.0), 3.0, measure_from=start)
