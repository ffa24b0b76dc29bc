"""Ride comfort: ISO 2631-1 weighting and evaluation, jerk estimation, the thesis's Chapter I
indices, the Appendix A jerk meter and the Appendix B cams (Table 5)."""

from __future__ import annotations

import csv
import doctest
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import integrate

import smoothride.comfort
from smoothride.comfort import cams, indices, iso2631, jerk, jerk_meter
from smoothride.errors import ParameterError
from smoothride.weighting import WD, WK
from tests.conftest import INCH

DATA = Path(__file__).parent / "data"


def test_comfort_docstring_example_runs():
    result = doctest.testmod(smoothride.comfort, verbose=False)
    assert result.attempted > 0 and result.failed == 0


# --------------------------------------------------------------------------------------------
# ISO 2631-1 weightings
# --------------------------------------------------------------------------------------------

# ISO 2631-1:1997 Table 3, weighting factors x 1000 at the nominal one-third-octave band centres
# (only rows we are sure of).  Each is checked to half a unit of its last printed digit.
TABLE3_WK = [(0.5, 418), (1.0, 482), (2.0, 531), (4.0, 967), (5.0, 1039), (6.3, 1054), (8.0, 1036),
             (10.0, 988), (12.5, 902), (20.0, 636), (31.5, 405), (63.0, 186), (80.0, 132)]
TABLE3_WD = [(0.5, 853), (1.0, 1011), (2.0, 890), (4.0, 512), (8.0, 253), (16.0, 125), (31.5, 63.2),
             (80.0, 21.1)]


def _half_unit(value_x1000: float) -> float:
    """Half a unit of the last printed digit (three significant figures), x 1000."""
    return 0.5 * 10.0 ** (math.floor(math.log10(value_x1000)) - 2)


@pytest.mark.parametrize(("frequency", "value"), TABLE3_WK)
def test_wk_matches_iso2631_table3(frequency, value):
    computed = 1000.0 * iso2631.weighting_magnitude(frequency, WK)
    assert abs(computed - value) <= _half_unit(value) + 1e-9


@pytest.mark.parametrize(("frequency", "value"), TABLE3_WD)
def test_wd_matches_iso2631_table3(frequency, value):
    computed = 1000.0 * iso2631.weighting_magnitude(frequency, WD)
    assert abs(computed - value) <= _half_unit(value) + 1e-9


def test_wk_at_exact_band_centres_gives_the_rounded_up_values():
    """At the exact centres 10^(n/10) Hz (0.501, 7.94, 19.95 Hz) instead of the nominal ones the
    formula gives 0.419, 1.037, 0.637 (Table 3 prints 0.418, 1.036, 0.636 at 0.5, 8, 20 Hz);
    6.3 Hz gives 1.054 either way."""
    exact = 10.0 ** (np.array([-3, 8, 9, 13]) / 10.0)
    assert np.round(iso2631.weighting_magnitude(exact, WK), 3) == pytest.approx([0.419, 1.054, 1.037, 0.637])


def test_upward_step_sets_the_low_frequency_plateau():
    """Wk / Wd -> (f5/f6)^2 = (2.37/3.35)^2 = 0.5005 where the other factors cancel."""
    f = np.array([0.05, 0.5, 1.0])
    ratio = iso2631.weighting_magnitude(f, WK) / iso2631.weighting_magnitude(f, WD)
    assert ratio[0] == pytest.approx((2.37 / 3.35) ** 2, rel=1e-3)


def _sine_weighted_rms_ratio(frequency: float, fs: float) -> float:
    """a_w of a unit sine over |W(f)| / sqrt 2, measured over whole periods after 8 s."""
    t = np.arange(round(20.0 * fs)) / fs
    aw = iso2631.weight_acceleration(np.sin(2 * np.pi * frequency * t), fs, WK)
    start = round(8.0 * fs)
    periods = math.floor((t.size - start) / fs * frequency)
    steady = aw[start:start + round(periods / frequency * fs)]
    return float(iso2631.weighted_rms(steady) / (iso2631.weighting_magnitude(frequency, WK) / math.sqrt(2)))


@pytest.mark.parametrize("fs", [250.0, 1000.0, 5000.0])
@pytest.mark.parametrize("frequency", [0.5, 1.0, 6.3, 20.0, 80.0])
def test_filtered_sine_rms_is_weighting_times_sine_rms(frequency, fs):
    """Within 0.5 % from 0.5 to 80 Hz at every accepted rate (about 0.2 % is seen: bilinear
    warping at 80 Hz and the interpolation filter's ripple)."""
    assert _sine_weighted_rms_ratio(frequency, fs) == pytest.approx(1.0, abs=5e-3)


def test_weighting_filter_is_causal_when_not_resampled():
    fs = 4000.0
    pulse = np.zeros(4000)
    pulse[1000] = 1.0
    out = iso2631.weight_acceleration(pulse, fs)
    assert np.all(out[:1000] == 0.0) and np.max(np.abs(out[1000:])) > 0.0


def test_weighting_of_a_batch_equals_each_record():
    fs = 500.0
    rng = np.random.default_rng(3)
    batch = rng.normal(size=(3, 2000))
    together = iso2631.weight_acceleration(batch, fs, WD)
    assert np.allclose(together[1], iso2631.weight_acceleration(batch[1], fs, WD))


def test_sampling_rate_below_250_hz_is_refused():
    with pytest.raises(ParameterError, match=r"sampling_rate = 200 Hz.*250 Hz"):
        iso2631.weight_acceleration(np.zeros(1000), 200.0)


def test_vdv_of_sine_matches_the_fourth_power_integral():
    """a = 0.8 sin(2 pi 3 t) over T = 10 s: int a^4 dt = 3 A^4 T / 8, so VDV = A (3T/8)^(1/4)
    = 0.8 x 3.75^0.25 = 1.11326 m/s^1.75; also by adaptive quadrature, independently."""
    fs, amplitude, f, duration = 1000.0, 0.8, 3.0, 10.0
    t = np.arange(round(duration * fs)) / fs
    vdv = iso2631.vibration_dose_value(amplitude * np.sin(2 * np.pi * f * t), fs)
    quadrature = integrate.quad(lambda s: (amplitude * math.sin(2 * math.pi * f * s)) ** 4, 0.0, duration,
                                limit=500)[0] ** 0.25
    assert vdv == pytest.approx(quadrature, rel=1e-9)
    assert vdv == pytest.approx(amplitude * (3 * duration / 8) ** 0.25, rel=1e-9)


def test_mtvv_is_at_least_aw_for_stationary_signals():
    fs = 500.0
    t = np.arange(round(30 * fs)) / fs
    rng = np.random.default_rng(11)
    for aw in (np.sin(2 * np.pi * 1.3 * t), rng.normal(size=t.size)):
        assert iso2631.maximum_transient_vibration_value(aw, fs) >= iso2631.weighted_rms(aw)
    # a sine with whole periods in every 1 s window: every window has the sine's r.m.s.
    sine = np.sin(2 * np.pi * 2.0 * t)
    assert iso2631.maximum_transient_vibration_value(sine, fs) == pytest.approx(1 / math.sqrt(2), rel=1e-9)


def test_mtvv_below_aw_is_possible_at_the_record_ends():
    """Squares 1, 0, 1 with two-sample windows: window means 0.5, 0.5 against a_w^2 = 2/3."""
    a = np.array([1.0, 0.0, 1.0])
    assert iso2631.maximum_transient_vibration_value(a, 2.0, 1.0) ** 2 == pytest.approx(0.5)
    assert iso2631.weighted_rms(a) ** 2 == pytest.approx(2 / 3)


def test_mtvv_of_a_one_second_burst_is_the_burst_rms():
    """1 s of sine in 20 s: MTVV = 1/sqrt 2, a_w = 1/sqrt(2 x 20), MTVV/a_w = sqrt 20 = 4.47."""
    fs = 500.0
    t = np.arange(round(20 * fs)) / fs
    burst = np.where((t >= 5.0) & (t < 6.0), np.sin(2 * np.pi * 4.0 * t), 0.0)
    mtvv = iso2631.maximum_transient_vibration_value(burst, fs)
    aw = iso2631.weighted_rms(burst)
    assert mtvv == pytest.approx(1 / math.sqrt(2), rel=1e-6)
    assert mtvv / aw == pytest.approx(math.sqrt(20), rel=1e-6)
    reasons = iso2631.additional_methods_needed(aw, iso2631.crest_factor(burst), mtvv,
                                                iso2631.vibration_dose_value(burst, fs), 20.0)
    assert any(r.startswith("MTVV/a_w") for r in reasons)


def test_running_rms_needs_a_full_window():
    with pytest.raises(ParameterError, match="shorter than integration_time"):
        iso2631.running_rms(np.ones(100), 200.0, 1.0)


def test_basic_method_suffices_for_a_sine_but_not_for_shocks():
    """A sine: crest sqrt 2, MTVV/a_w = 1, VDV/(a_w T^0.25) = sqrt(2) (3/8)^0.25 = 1.107: no
    reason.  Add five 30 m/s^2 spikes to 60 s of 0.3 m/s^2 vibration: crest factor > 9."""
    fs = 500.0
    t = np.arange(round(60 * fs)) / fs
    sine = iso2631.evaluate_vibration(0.4 * np.sin(2 * np.pi * 5.0 * t), fs)
    assert sine.additional_methods == ()
    assert sine.vibration_dose_value / (sine.weighted_rms * 60.0**0.25) == pytest.approx(
        math.sqrt(2) * 0.375**0.25, rel=2e-3)
    rng = np.random.default_rng(5)
    shocks = 0.3 * rng.standard_normal(t.size)
    shocks[rng.choice(t.size, 5, replace=False)] += 30.0
    result = iso2631.evaluate_vibration(shocks, fs)
    assert result.crest_factor > iso2631.CREST_FACTOR_LIMIT
    assert any(r.startswith("crest factor") for r in result.additional_methods)


@pytest.mark.parametrize(("value", "labels"), [
    (0.2, ("not uncomfortable",)),
    (0.315, ("a little uncomfortable",)),
    (0.55, ("a little uncomfortable", "fairly uncomfortable")),
    (0.7, ("fairly uncomfortable",)),
    (0.9, ("fairly uncomfortable", "uncomfortable")),
    (1.3, ("uncomfortable", "very uncomfortable")),
    (2.2, ("very uncomfortable", "extremely uncomfortable")),
    (3.0, ("extremely uncomfortable",)),
])
def test_annex_c_reactions_report_every_overlapping_band(value, labels):
    assert iso2631.comfort_reactions(value) == labels


# --------------------------------------------------------------------------------------------
# Jerk
# --------------------------------------------------------------------------------------------

def test_savgol_jerk_of_noisy_sine_is_within_its_predicted_error():
    """a = sin(2 pi 2 t) [m/s^2] + white noise sigma = 0.01 m/s^2 at 1 kHz for 5 s; exact jerk
    4 pi cos(4 pi t), amplitude 12.57 m/s^3.  Default filter (0.05 s, order 3): bias at 2 Hz
    2e-5, noise gain 23.8 /s, so the predicted interior r.m.s. error is 0.238 m/s^3 (1.9 % of
    the amplitude).  Asserted: within 15 % of that prediction and below 2.5 % of the amplitude."""
    fs, sigma = 1000.0, 0.01
    t = np.arange(round(5 * fs)) / fs
    rng = np.random.default_rng(2024)
    a = np.sin(2 * np.pi * 2 * t) + sigma * rng.standard_normal(t.size)
    exact = 4 * np.pi * np.cos(4 * np.pi * t)
    estimate = jerk.jerk_from_acceleration(a, fs)
    interior = slice(25, -25)  # the 51-sample window's half-width at each end
    error = jerk.rms_jerk(estimate[interior] - exact[interior])
    predicted = sigma * jerk.savgol_noise_gain(fs)
    assert predicted == pytest.approx(0.238, abs=1e-3)
    assert error == pytest.approx(predicted, rel=0.15)
    assert error < 0.025 * 4 * np.pi


def test_savgol_default_passband():
    """Flat to 1 % at 9.5 Hz, -3 dB at 24.5 Hz; the filter applied to a 20 Hz sine gives the
    gain the closed form predicts."""
    fs = 1000.0
    gain = jerk.savgol_derivative_gain(np.array([9.5, 24.5]), fs)
    assert gain[0] == pytest.approx(0.99, abs=1e-3)
    assert gain[1] == pytest.approx(1 / math.sqrt(2), abs=2e-3)
    t = np.arange(2000) / fs
    estimate = jerk.jerk_from_acceleration(np.sin(2 * np.pi * 20.0 * t), fs)
    exact_amplitude = 2 * np.pi * 20.0
    assert jerk.peak_jerk(estimate[100:-100]) / exact_amplitude == pytest.approx(
        jerk.savgol_derivative_gain(20.0, fs), rel=1e-3)


def test_peak_and_rms_jerk_of_a_sine():
    t = np.arange(10000) / 1000.0
    j = 3.0 * np.sin(2 * np.pi * 5.0 * t)
    assert jerk.peak_jerk(j) == pytest.approx(3.0, rel=1e-6)
    assert jerk.rms_jerk(j) == pytest.approx(3.0 / math.sqrt(2), rel=1e-9)


def test_jerk_spectrum_integrates_to_the_variance_and_peaks_at_the_tone():
    fs = 500.0
    t = np.arange(round(40 * fs)) / fs
    rng = np.random.default_rng(9)
    j = 2.0 * np.sin(2 * np.pi * 7.0 * t) + 0.5 * rng.standard_normal(t.size)
    f, psd = jerk.jerk_spectrum(j, fs, segment_duration=4.0)
    assert np.trapezoid(psd, f) == pytest.approx(np.var(j), rel=0.02)
    assert f[np.argmax(psd)] == pytest.approx(7.0, abs=0.25)


def test_savgol_window_shorter_than_polyorder_is_refused():
    with pytest.raises(ParameterError, match="polyorder = 3 needs at least 5"):
        jerk.jerk_from_acceleration(np.zeros(100), 50.0, window=0.05, polyorder=3)


# --------------------------------------------------------------------------------------------
# Chapter I comfort indices
# --------------------------------------------------------------------------------------------

def test_jacklin_liddell_by_hand():
    """A = 1 m/s^2 = 39.370 in/s^2, f = 2 cps: 39.370 e^1.2 = 39.370 x 3.32012 = 130.71."""
    assert indices.jacklin_liddell_index(1.0, 2.0) == pytest.approx(130.713, rel=1e-5)


def test_janeway_by_hand_in_each_band():
    """a f^x with a in inches: 0.01 in at 3 cps -> 0.01 x 27 = 0.27; 0.002 in at 10 cps ->
    0.002 x 100 = 0.2; 0.0005 in at 30 cps -> 0.0005 x 30 = 0.015."""
    a = np.array([0.01, 0.002, 0.0005]) * INCH
    assert indices.janeway_index(a, [3.0, 10.0, 30.0]) == pytest.approx([0.27, 0.2, 0.015], rel=1e-12)


def test_janeway_limit_is_12_6_m_s3_of_jerk_below_6_cps():
    """Limit 2 in cps^3 = 2 (2 pi)^3 in/s^3 = 12.601 m/s^3; 12.6 m/s^3 at 3 Hz is amplitude
    12.6 / (6 pi)^3 = 1.8813e-3 m = 0.074067 in, so a f^3 / 2 = 0.074067 x 27 / 2 = 0.99992."""
    amplitude = 12.6 / (2 * np.pi * 3.0) ** 3
    assert indices.janeway_limit_ratio(amplitude, 3.0) == pytest.approx(0.99992, abs=1e-5)


def test_janeway_limit_ratio_is_continuous_across_bands():
    for edge in (6.0, 20.0):
        below, above = indices.janeway_limit_ratio(1e-3, [edge * (1 - 1e-9), edge])
        assert below == pytest.approx(above, rel=1e-6)


def test_janeway_is_undefined_outside_1_to_60_cps():
    with pytest.raises(ParameterError, match=r"0\.5 Hz is outside 1-60 Hz"):
        indices.janeway_index(1e-3, 0.5)


def test_sperling_by_hand():
    """A = 1 m/s^2 = 100 cm/s^2, f = 4 Hz: tenth root (1e6/4)^0.1 = 250000^0.1 = 3.46572;
    printed 10/sqrt(250000) = 0.02; Wz: F(4) = 0.325 x 16 = 5.2, 0.896 (1e6 x 5.2/4)^0.1 =
    0.896 x 4.08690 = 3.66187."""
    assert indices.sperling_index(1.0, 4.0) == pytest.approx(3.465724, rel=1e-6)
    assert indices.sperling_index_as_printed(1.0, 4.0) == pytest.approx(0.02, rel=1e-12)
    assert indices.sperling_ride_index(1.0, 4.0) == pytest.approx(3.661865, rel=1e-6)


def test_printed_sperling_falls_as_acceleration_rises():
    """Against "a low index implies a comfortable ride": the printed form is not the index."""
    printed = indices.sperling_index_as_printed([0.5, 1.0, 2.0], 4.0)
    tenth_root = indices.sperling_index([0.5, 1.0, 2.0], 4.0)
    assert np.all(np.diff(printed) < 0) and np.all(np.diff(tenth_root) > 0)


def test_sperling_frequency_factor_bands():
    """0.325 f^2 below 5.9 Hz, 400/f^2 to 20 Hz (= 1 at 20 Hz), then 1."""
    factor = indices.sperling_frequency_factor([2.0, 10.0, 20.0, 40.0])
    assert factor == pytest.approx([1.3, 4.0, 1.0, 1.0])


def test_chapter1_indices_rank_the_same_motions_differently():
    """The thesis: "for equal values of acceleration and frequency, the various comfort indices
    may yield widely differing index values".  On the default motions, Jacklin-Liddell ranks
    the 1.5 Hz, 1.5 m/s^2 motion most comfortable and Sperling least; ISO 2631-1 puts the 40 Hz
    motion first, Jacklin-Liddell last."""
    table = indices.compare_comfort_indices()
    assert not table.rankings_agree
    assert table.ranks["Jacklin-Liddell"].tolist() == [1, 2, 3, 4, 5]
    assert table.ranks["Sperling"][0] == 5
    assert table.ranks["ISO 2631-1 a_w"][4] == 1
    assert len({tuple(r) for r in table.ranks.values()}) == len(table.ranks)  # all five differ
    assert table.to_pandas().shape == (5, 12)


# --------------------------------------------------------------------------------------------
# Appendix A: jerk meter and slider-crank calibration
# --------------------------------------------------------------------------------------------

@pytest.mark.parametrize(("meter", "amplitude_error", "phase_deg", "vector_error"), [
    (jerk_meter.THESIS_JERK_METER, 0.010068, -0.4630, 0.012935),
    (jerk_meter.RECOMMENDED_JERK_METER, 0.009278, -2.3137, 0.041614),
])
def test_meter_error_below_a_tenth_of_its_natural_frequency(meter, amplitude_error, phase_deg, vector_error):
    """Closed form H = 1/(1 - r^2 + 2j zeta r): the largest errors for r <= 0.1 are at r = 0.1:
    4 %: |H| = 1/sqrt(0.99^2 + 0.008^2) = 1.01007; 20 %: 1/sqrt(0.99^2 + 0.04^2) = 1.00928,
    with phase lags 0.46 and 2.31 degrees.  The amplitude reads within 1.01 % either way; the
    complex error |H - 1| (amplitude and phase) is 1.3 % and 4.2 %."""
    r = np.linspace(0.0, 0.1, 1001)
    w = r * meter.natural_frequency
    h = meter.response(w)
    err = jerk_meter.jerk_meter_amplitude_error(w, meter.natural_frequency, meter.damping_ratio)
    assert np.max(np.abs(err)) == pytest.approx(amplitude_error, abs=1e-6)
    assert np.max(np.abs(err)) < 0.0101
    assert np.degrees(np.angle(h[-1])) == pytest.approx(phase_deg, abs=1e-4)
    assert np.max(np.abs(h - 1)) == pytest.approx(vector_error, abs=1e-6)


@pytest.mark.parametrize("meter", [jerk_meter.THESIS_JERK_METER, jerk_meter.RECOMMENDED_JERK_METER])
@pytest.mark.parametrize("ratio", [0.1, 1 / 30])
def test_meter_reading_converges_to_true_jerk(meter, ratio):
    """a = A sin(w t) from rest: after the meter's transient has died (0.6 s is 15 time constants
    1/(zeta w_n) of the 4 % meter), the lsim reading equals the closed-form steady state within
    0.1 % of the jerk amplitude, and true jerk within |H - 1| (<= 1.3 % and 4.2 %)."""
    w = ratio * meter.natural_frequency
    t = np.arange(0.0, 0.6, 2e-5)
    a = 2.0 * np.sin(w * t)
    reading = meter.measure(t, a)
    h = meter.response(w)
    steady = 2.0 * w * np.abs(h) * np.cos(w * t + np.angle(h))
    true_jerk = 2.0 * w * np.cos(w * t)
    last = t > 0.4
    assert np.max(np.abs(reading[last] - steady[last])) < 1e-3 * 2.0 * w
    assert np.max(np.abs(reading[last] - true_jerk[last])) <= (abs(h - 1) + 1e-3) * 2.0 * w


def test_calibration_low_pass_attenuates_as_a_single_pole():
    """|1/(1 + j w/14.2)| = 1/sqrt 2 at 14.2 rad/s; the filtered reading of a 10 rad/s sine
    settles to |H_meter H_lp| = 0.8177 of the jerk."""
    assert abs(jerk_meter.low_pass_response(14.2)) == pytest.approx(1 / math.sqrt(2), rel=1e-12)
    meter, w = jerk_meter.RECOMMENDED_JERK_METER, 10.0
    t = np.arange(0.0, 2.0, 1e-4)
    reading = meter.measure(t, np.sin(w * t), filter_break_frequency=jerk_meter.CALIBRATION_FILTER_BREAK)
    expected = abs(meter.response(w) * jerk_meter.low_pass_response(w))
    assert expected == pytest.approx(0.8177, abs=1e-4)
    assert np.max(np.abs(reading[t > 1.3])) / w == pytest.approx(expected, rel=2e-3)


def test_meter_needs_equal_time_steps():
    with pytest.raises(ParameterError, match="equal steps"):
        jerk_meter.THESIS_JERK_METER.measure([0.0, 0.1, 0.3], [0.0, 1.0, 0.0])


def test_slider_crank_jerk_matches_finite_differences_of_its_position():
    """Central third difference [x(th+2h) - 2x(th+h) + 2x(th-h) - x(th-2h)] / (2h^3), h = 1e-3
    rad, truncation error ~ h^2 x^(5)/4 ~ 1e-7 of the peak."""
    theta = np.linspace(0.0, 2 * np.pi, 73)
    h = 1e-3
    x = jerk_meter.slider_crank_position
    fd = (x(theta + 2 * h) - 2 * x(theta + h) + 2 * x(theta - h) - x(theta - 2 * h)) / (2 * h**3)
    exact = jerk_meter.slider_crank_jerk(theta, 1.0)
    assert np.max(np.abs(fd - exact)) < 1e-5 * np.max(np.abs(exact))


def test_slider_crank_calibration_range_against_the_thesis():
    """Crank 2.45 in, rod 22.2 in: max |x'''| = 2.6542 in/rad^3 (at 70.1 degrees), so the peak
    jerk is 119.80 in/s^3 at 34 rpm and 29,455 in/s^3 at 213 rpm.  The thesis prints 119 and
    29,300: 0.7 % and 0.5 % lower (both imply about 2.64 in/rad^3, as if from an approximation)."""
    low, high = jerk_meter.slider_crank_peak_jerk(np.array(jerk_meter.CALIBRATION_CRANK_SPEEDS)) / INCH
    assert low == pytest.approx(119.80, abs=0.01)
    assert high == pytest.approx(29455.0, abs=1.0)
    assert low == pytest.approx(119.0, rel=0.01)
    assert high == pytest.approx(29300.0, rel=0.01)


# --------------------------------------------------------------------------------------------
# Appendix B: cams and Table 5
# --------------------------------------------------------------------------------------------

def _table5() -> list[dict[str, float]]:
    with (DATA / "table5.csv").open() as fh:
        rows = csv.DictReader(line for line in fh if not line.startswith("#"))
        return [{k: float(v) for k, v in row.items()} for row in rows]


def _computed(row: dict[str, float]) -> np.ndarray:
    """(jerk, acceleration, velocity) of the cycloidal cam [in/s^3, in/s^2, in/s]."""
    maxima = cams.cycloidal_cam_maxima(row["frequency_cpm"] / 60.0, row["stroke_in"] * INCH)
    return np.array(maxima) / INCH


def _printed(row: dict[str, float]) -> np.ndarray:
    return np.array([row["max_jerk_in_s3"], row["max_acceleration_in_s2"], row["max_velocity_in_s"]])


def test_table5_transcription_matches_the_printed_totals():
    """Column sums 19, 12, 70, 16, 10 (printed), 127 tests; "over 75 per cent" chose the smaller
    jerk (96/127 = 75.6 %); "15 per cent" the larger (19/127); "92 per cent" chose the smaller
    where the cycloidal jerk was >= 750 in/s^3 (46/50)."""
    rows = _table5()
    totals = [sum(r[c] for r in rows) for c in "ABCDE"]
    assert totals == [19, 12, 70, 16, 10] and sum(totals) == 127
    assert (totals[2] + totals[3] + totals[4]) / 127 == pytest.approx(0.756, abs=1e-3)
    high = [r for r in rows if r["max_jerk_in_s3"] >= 750]
    chose_smaller = sum(r["C"] + r["D"] + r["E"] for r in high)
    assert chose_smaller / sum(sum(r[c] for c in "ABCDE") for r in high) == pytest.approx(0.92, abs=1e-9)


CONSISTENT_ROWS = [i for i in range(14) if i != 12]  # all but the 150 cpm row


@pytest.mark.parametrize("index", CONSISTENT_ROWS)
def test_table5_row_matches_cycloidal_rise_over_half_a_revolution(index):
    """13 of the 14 rows agree within 4 % (the 175 cpm row with NOTES.md's 63.3 for its 633).
    Printed values scatter about the kinematics by up to 3.6 % (the 50 cpm, 0.56 in row's jerk:
    106 vs 102.4), more than three-figure rounding: slide-rule arithmetic, or speeds a little off
    the nominal cpm (that row's own jerk implies 50.6 cpm)."""
    row = _table5()[index]
    printed = _printed(row)
    if row["frequency_cpm"] == 175:
        printed[1] = 63.3
    assert _computed(row) == pytest.approx(printed, rel=0.04)


def test_table5_long_stroke_rows_agree_within_one_percent():
    """The 0.80 and 1.25 in rows (six) agree within 0.6 %."""
    for row in _table5():
        if row["stroke_in"] >= 0.8:
            assert _computed(row) == pytest.approx(_printed(row), rel=0.006)


def test_table5_175_cpm_acceleration_633_is_a_misprint_of_63_3():
    """175 cpm, 0.30 in: 8 pi h f^2 = 64.14 in/s^2; 633 is 9.87 times that, 63.3 1.3 % below."""
    row = next(r for r in _table5() if r["frequency_cpm"] == 175)
    acceleration = _computed(row)[1]
    assert acceleration == pytest.approx(64.14, abs=0.01)
    assert row["max_acceleration_in_s2"] / acceleration == pytest.approx(9.87, abs=0.01)
    assert acceleration == pytest.approx(63.3, rel=0.015)


def test_table5_150_cpm_row_repeats_the_120_cpm_maxima():
    """At 150 cpm a 0.30 in cycloidal stroke gives 1480 in/s^3, 47.1 in/s^2, 3.00 in/s; the row
    prints 750, 29.8, 2.38, which is 120 cpm (758, 30.2, 2.40) within 1.3 %: the row's frequency
    or its maxima are misprinted, and no single stroke at 150 cpm fits (jerk 750 needs 0.152 in,
    which gives 23.9 in/s^2)."""
    row = next(r for r in _table5() if r["frequency_cpm"] == 150)
    at_150 = _computed(row)
    assert np.all(np.abs(_printed(row) / at_150 - 1) > 0.2)
    at_120 = _computed(dict(row, frequency_cpm=120.0))
    assert at_120 == pytest.approx(_printed(row), rel=0.013)


@pytest.mark.parametrize(("motion", "events"), [
    (cams.cycloidal_rise_return, (0.0, 0.5)),  # jerk jumps at the bottom and top
    (cams.parabolic_rise_return, (0.25, 0.75)),  # acceleration steps at mid-rise and mid-return
])
def test_cam_derivatives_are_consistent(motion, events):
    """Velocity, acceleration (and the cycloidal jerk) are the time derivatives of displacement,
    velocity (and acceleration) by central differences, except within two samples of the
    motion's discontinuities; the rise is the stroke."""
    f, h = 1.2, 0.02
    t = np.linspace(0.0, 1 / f, 20001)
    m = motion(t, f, h)
    dt = t[1] - t[0]
    assert np.max(m.displacement) == pytest.approx(h, rel=1e-6) and m.displacement[0] == 0.0
    phase = t[1:-1] * f
    smooth = np.all([np.abs(phase - e) > 2 * dt * f for e in events + (1.0,)], axis=0)

    def derivative(x):
        return ((x[2:] - x[:-2]) / (2 * dt))[smooth]

    for y, dy in ((m.displacement, m.velocity), (m.velocity, m.acceleration), (m.acceleration, m.jerk)):
        if motion is cams.parabolic_rise_return and y is m.acceleration:
            assert np.all(m.jerk == 0.0)  # zero between the steps (Dirac impulses at them)
            continue
        assert np.max(np.abs(derivative(y) - dy[1:-1][smooth])) < 1e-5 * np.max(np.abs(dy))


def test_cams_have_equal_rise_and_velocity_but_not_acceleration():
    """Equal rise over equal angles: same peak velocity 4 h f; the parabolic cam's acceleration
    4h/T^2 is 2/pi of the cycloidal 2 pi h/T^2; the cycloidal jerk jumps from +max to -max at
    the top of the stroke."""
    f, h = 2.0, 0.02
    t = np.linspace(0.0, 1 / f, 40001)
    cyc, par = cams.cycloidal_rise_return(t, f, h), cams.parabolic_rise_return(t, f, h)
    j_max, a_max, v_max = cams.cycloidal_cam_maxima(f, h)
    assert np.max(cyc.velocity) == pytest.approx(v_max, rel=1e-6)
    assert np.max(par.velocity) == pytest.approx(v_max, rel=1e-3)
    assert np.max(cyc.acceleration) == pytest.approx(a_max, rel=1e-6)
    assert np.max(par.acceleration) / a_max == pytest.approx(2 / np.pi, rel=1e-12)
    top = 1 / (2 * f)
    before, after = cams.cycloidal_rise_return([top - 1e-9, top + 1e-9], f, h).jerk
    assert before == pytest.approx(j_max, rel=1e-6) and after == pytest.approx(-j_max, rel=1e-6)


def test_cam_maxima_reject_non_positive_input():
    with pytest.raises(ParameterError, match="stroke = 0 m must be finite and > 0"):
        cams.cycloidal_cam_maxima(1.0, [0.01, 0.0])


def test_meter_reading_of_the_cycloidal_cam_converges_to_its_jerk():
    """Cross-check of the two appendices: the 20 % meter on the 120 cpm, 0.80 in cam reads the
    cam's jerk (max 2021 in/s^3, fundamental 12.6 rad/s = w_n/51) within 2 % once 0.05 s (6.4
    time constants 1/(zeta w_n)) have passed since a jerk jump (+-max to -+max at the top and
    bottom of the stroke), after which the meter rings."""
    f, h = 2.0, 0.80 * INCH
    t = np.arange(0.0, 2.0, 5e-5)
    cam = cams.cycloidal_rise_return(t, f, h)
    reading = jerk_meter.RECOMMENDED_JERK_METER.measure(t, cam.acceleration)
    phase = np.mod(t * f, 0.5)
    away = (t > 1.0) & (phase > 0.1) & (phase < 0.4)
    j_max = cams.cycloidal_cam_maxima(f, h)[0]
    assert np.max(np.abs(reading[away] - cam.jerk[away])) < 0.02 * j_max

