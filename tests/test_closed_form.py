"""The closed-form step response of Appendix C, checked against its ODE and the full simulation.

Reference: ``smoothride.simulate`` with RK4 at dt = 1e-5 s (its first jerk peak agrees with
dt = 2e-6 s and with the adaptive solver to 1e-8), for the thesis car whose valve is re-tuned as
the thesis's program does: mass and Av_max kept, zeta = 0.25, r_max = A2 / wn^2.

Measured on this car (each tolerance below leaves a margin of about 2-3x):

    valve natural frequency [rad/s]                 20         60
    first jerk peak, value                        -0.12 %    +0.37 %
    first jerk peak, time                        +0.01 ms   +0.04 ms
    max |jerk error| before the peak / peak        0.12 %     0.36 %
    max |jerk error| over the first lobe / peak     39 %       1.9 %

(the first lobe runs up to the simulated jerk's first zero crossing, about 17 ms).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import smoothride as sr
from smoothride.design.closed_form import (
    VALIDITY_WINDOW,
    closed_form_step,
    decay_constant,
    first_jerk_peak,
    valve_opening,
    valve_too_fast,
)
from smoothride.errors import ParameterError
from smoothride.thesis.presets import thesis_car
from tests.conftest import INCH

#: first-peak jerk error of the closed form at 60 rad/s, relative (measured 0.37 %)
PEAK_TOLERANCE = 0.01
#: time of the first peak (measured 0.04 ms; the peak is 3.5 ms after the step) [s]
PEAK_TIME_TOLERANCE = 1e-4
#: largest jerk error before the first peak, relative to the peak (measured 0.36 %)
BEFORE_PEAK_TOLERANCE = 0.01


def _wheel_acceleration(car) -> float:
    """A2 = Kt s_t / m2 for the design step of 1 in (eq. 2.15) [m/s^2]."""
    return car.tire_rate * INCH / car.unsprung_mass


def _car_at(natural_frequency: float, **valve_options) -> sr.QuarterCar:
    """The thesis car with its valve re-tuned to ``natural_frequency`` [rad/s] as in Appendix F."""
    car = thesis_car(1)
    valve = car.damper.valve
    retuned = sr.Valve(  # K = M omega_n^2, C = 2 zeta M omega_n with zeta = 0.25, written out independently
        mass=valve.mass,
        spring_rate=valve.mass * natural_frequency**2,
        damping=2.0 * 0.25 * valve.mass * natural_frequency,
        max_area=valve.max_area,
        max_opening=_wheel_acceleration(car) / natural_frequency**2,
        flow_coefficient=valve.flow_coefficient,
        **valve_options,
    )
    return car.with_damper(dataclasses.replace(car.damper, valve=retuned))


def _both(natural_frequency: float):
    """Simulated and closed-form jerk over the thesis's window, on the simulation's samples."""
    car = _car_at(natural_frequency)
    res = sr.simulate(car, sr.Step(INCH), 0.05, sr.RK4(dt=1e-5))
    window = res.time <= VALIDITY_WINDOW + 1e-12
    t = res.time[window]
    return t, res["body_jerk"][window], closed_form_step(car, INCH, t).body_jerk


@pytest.fixture(scope="module")
def jerk_at():
    cache = {}

    def get(natural_frequency):
        if natural_frequency not in cache:
            cache[natural_frequency] = _both(natural_frequency)
        return cache[natural_frequency]

    return get


# --- eqs. C.3-C.4: the constants C2..C8 --------------------------------------------------------


@pytest.mark.parametrize(
    ("natural_frequency", "flow_ratio", "threshold"),
    [(60.0, None, 0.0), (20.0, None, 0.0), (120.0, 50.0, 0.0), (60.0, 50.0, 30.0)],
    ids=["60-thesis-flow", "20-thesis-flow", "120-strong-flow", "60-strong-flow-threshold"],
)
def test_valve_constants_solve_the_valve_equation(natural_frequency, flow_ratio, threshold):
    """r(t) of C.3 satisfies eq. 2.8 with the forcing of C.1-C.2, r(0) = r'(0) = 0, and r' is C.4."""
    car = _car_at(natural_frequency)
    valve = car.damper.valve
    a2 = _wheel_acceleration(car)
    c1 = float(decay_constant(car.tire_rate, car.suspension_rate, car.unsprung_mass))
    q = valve.flow_coefficient / valve.mass if flow_ratio is None else flow_ratio
    zeta, wn = valve.damping_ratio, valve.natural_frequency
    args = (a2, c1, wn, zeta, q, threshold)

    t = np.linspace(1e-3, VALIDITY_WINDOW, 50)
    h = 1e-6  # truncation ~ h^2 r''' / 6, roundoff ~ 1e-16 r / h^2: both far below the bounds
    r_minus, _ = valve_opening(t - h, *args)
    r, r_dot = valve_opening(t, *args)
    r_plus, _ = valve_opening(t + h, *args)
    r_ddot = (r_plus - 2.0 * r + r_minus) / h**2
    forcing = a2 * (1.0 - c1 * t) - threshold + q * (a2 * (t - c1 * t**2 / 2.0)) ** 2
    residual = r_ddot + 2.0 * zeta * wn * r_dot + wn**2 * r - forcing
    assert np.max(np.abs(residual)) < 1e-5 * a2
    np.testing.assert_allclose(r_dot, (r_plus - r_minus) / (2.0 * h), rtol=1e-6)

    r0, r_dot0 = valve_opening(0.0, *args)
    assert abs(r0) < 1e-12 * a2 / wn**2
    assert abs(r_dot0) < 1e-12 * a2 / wn


# --- against the full simulation ------------------------------------------------------------------


def test_closed_form_matches_simulation_before_first_peak_at_60_rad_s(jerk_at):
    t, sim, closed = jerk_at(60.0)
    peak_sim, peak_closed = first_jerk_peak(t, sim), first_jerk_peak(t, closed)
    assert peak_closed.value == pytest.approx(peak_sim.value, rel=PEAK_TOLERANCE)
    assert peak_closed.time == pytest.approx(peak_sim.time, abs=PEAK_TIME_TOLERANCE)
    before = t <= peak_sim.time
    assert np.max(np.abs(closed - sim)[before]) < BEFORE_PEAK_TOLERANCE * peak_sim.value


#: largest error before the first jerk peak at 60 rad/s, relative to the signal's largest value
#: there (measured value in the comment): r lags by C.1's straight-line y''; x' and x by
#: holding m at its current value in the integrals C.11 and C.14
SIGNAL_TOLERANCES = {
    "valve_opening": 0.04,  # 2.0 %
    "body_displacement": 0.02,  # 0.87 %
    "body_velocity": 0.03,  # 1.6 %
    "body_acceleration": 1e-3,  # 0.012 %
    "wheel_displacement": 1e-3,  # 0.018 %
    "wheel_velocity": 2e-3,  # 0.097 %
    "wheel_acceleration": 1e-4,  # 0.001 %
}


def test_closed_form_signals_match_simulation_before_first_peak_at_60_rad_s():
    car = _car_at(60.0)
    res = sr.simulate(car, sr.Step(INCH), 0.01, sr.RK4(dt=1e-5))
    before = res.time <= first_jerk_peak(res.time, res["body_jerk"]).time
    closed = closed_form_step(car, INCH, res.time[before])
    for name, tolerance in SIGNAL_TOLERANCES.items():
        sim = res[name][before]
        err = np.max(np.abs(getattr(closed, name) - sim)) / np.max(np.abs(sim))
        assert err < tolerance, f"{name}: {err:.3%}"


def test_figure_28_closed_form_deviates_most_at_20_rad_s(jerk_at):
    """Figure 28: the closed form's jerk deviates far more at 20 rad/s than at 60 rad/s.

    The deviation is after the peak, not at it: both first peaks are matched to within
    ``PEAK_TOLERANCE``; over the simulated jerk's first positive lobe the largest error is 1.9 %
    of the peak at 60 rad/s and 39 % at 20 rad/s, where the first pass, which neglects the
    damper's effect on the wheel, is worst (the valve stays nearly shut).
    """
    deviation = {}
    for wn in (20.0, 60.0):
        t, sim, closed = jerk_at(wn)
        peak_sim = first_jerk_peak(t, sim)
        assert first_jerk_peak(t, closed).value == pytest.approx(peak_sim.value, rel=PEAK_TOLERANCE)
        lobe = t <= peak_sim.end
        deviation[wn] = np.max(np.abs(closed - sim)[lobe]) / peak_sim.value
    assert deviation[60.0] < 0.04
    assert deviation[20.0] > 0.2
    assert deviation[20.0] > 5.0 * deviation[60.0]


# --- the too-fast rule (Chapter II, "Natural Frequency of Valve") ----------------------------------


def test_simulated_valve_is_too_fast_at_120_not_at_20_or_60_rad_s(jerk_at):
    """Figure 10: 120 rad/s opens too fast (second jerk peak), 20 and 60 rad/s do not."""
    assert valve_too_fast(*jerk_at(120.0)[:2])
    assert not valve_too_fast(*jerk_at(60.0)[:2])
    assert not valve_too_fast(*jerk_at(20.0)[:2])


def test_closed_form_too_fast_rule_agrees_at_60_and_120_rad_s(jerk_at):
    t, _, closed_120 = jerk_at(120.0)
    assert valve_too_fast(t, closed_120)
    t, _, closed_60 = jerk_at(60.0)
    assert not valve_too_fast(t, closed_60)


def test_closed_form_jerk_does_not_turn_negative_at_20_rad_s(jerk_at):
    """The 20 rad/s deviation matters: the closed-form jerk stays positive over the window, so
    the rule applied to it calls the slow valve too fast (the simulated jerk turns negative at
    about 18 ms)."""
    t, sim, closed = jerk_at(20.0)
    assert np.isnan(first_jerk_peak(t, closed).end)
    assert valve_too_fast(t, closed)
    assert first_jerk_peak(t, sim).end == pytest.approx(0.0178, abs=5e-4)


def test_first_jerk_peak_of_a_sine():
    period = 0.02
    t = np.linspace(0.0, period, 2001)
    peak = first_jerk_peak(t, np.sin(2.0 * np.pi * t / period))
    assert peak.value == pytest.approx(1.0)
    assert peak.time == pytest.approx(period / 4.0)
    assert peak.start == 0.0
    assert peak.end == pytest.approx(period / 2.0)
    assert peak.width == pytest.approx(period / 2.0)


def test_first_jerk_peak_lobe_starts_at_the_record_when_jerk_starts_positive():
    t = np.linspace(0.0, 0.02, 2001)
    jerk = 1.0 + np.sin(2.0 * np.pi * t / 0.02 * 0.75)  # starts at 1, peaks, crosses zero once
    peak = first_jerk_peak(t, jerk)
    assert peak.start == 0.0
    assert peak.end == pytest.approx(0.02, abs=1e-4)


@pytest.mark.parametrize(
    ("negative_fraction", "too_fast"),
    [(0.6, False), (0.4, True)],
)
def test_valve_too_fast_needs_half_the_width_negative(negative_fraction, too_fast):
    """A positive lobe of width 10 ms, then a negative one of 6 ms (enough) or 4 ms (not)."""
    t = np.linspace(0.0, 0.03, 3001)
    width, negative = 0.01, negative_fraction * 0.01
    jerk = np.where(t <= width, np.sin(np.pi * t / width), -np.sin(np.pi * (t - width) / negative))
    jerk = np.where(t > width + negative, 1.0, jerk)
    assert valve_too_fast(t, jerk) is too_fast


def test_valve_too_fast_when_jerk_rises_again_before_turning_negative():
    t = np.linspace(0.0, 0.03, 3001)
    jerk = 2.0 + np.cos(2.0 * np.pi * t / 0.01) - t / 0.03  # peaks at t = 0, then ripples, > 0
    assert valve_too_fast(t, jerk)


@pytest.mark.parametrize("end", [0.008, 0.012], ids=["still-falling", "negative-too-briefly"])
def test_valve_too_fast_refuses_a_record_too_short_to_decide(end):
    t = np.linspace(0.0, end, 1201)
    jerk = np.where(t <= 0.01, np.sin(np.pi * t / 0.01), -1.0)
    with pytest.raises(ParameterError, match="extend the record"):
        valve_too_fast(t, jerk)


def test_closed_form_threshold_follows_the_valve_preload(jerk_at):
    """A preload above M g (a_th = 30 m/s^2, as the kernel packs it) delays the opening in both
    models alike, so the first jerk peak rises and still matches."""
    base = _car_at(60.0)
    car = _car_at(60.0, preload_force=base.damper.valve.mass * (base.gravity + 30.0))
    res = sr.simulate(car, sr.Step(INCH), 0.01, sr.RK4(dt=1e-5))
    peak_sim = first_jerk_peak(res.time, res["body_jerk"])
    peak_closed = first_jerk_peak(res.time, closed_form_step(car, INCH, res.time).body_jerk)
    assert peak_closed.value == pytest.approx(peak_sim.value, rel=PEAK_TOLERANCE)
    t, sim_without_preload, _ = jerk_at(60.0)
    assert peak_sim.value > 1.05 * first_jerk_peak(t, sim_without_preload).value


# --- what the closed form refuses -------------------------------------------------------------------


@pytest.mark.parametrize(
    ("make_car", "height", "message"),
    [
        (lambda: thesis_car(2), INCH, "InertialValveDamper"),
        (lambda: _car_at(60.0, preload_force=1.0e3), INCH, "does not open at t = 0"),
        (lambda: _car_at(60.0), -INCH, "step_height"),
        (
            lambda: _car_at(60.0).with_damper(
                dataclasses.replace(_car_at(60.0).damper, down_valve=_car_at(60.0).damper.valve)
            ),
            INCH,
            "down_valve",
        ),
    ],
    ids=["no-valve", "preload-too-high", "step-down", "second-valve"],
)
def test_closed_form_refuses_cars_it_does_not_describe(make_car, height, message):
    with pytest.raises(ParameterError, match=message):
        closed_form_step(make_car(), height, np.linspace(0.0, VALIDITY_WINDOW, 11))
