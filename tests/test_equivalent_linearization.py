"""The two transmissibility estimates of a nonlinear damper, each against its own linearisation
(issue 16, section 2: "must agree where both apply"): the stepped sine against the describing
function, Welch's H1 on an ISO 8608 road against the statistical (Gaussian) linearisation, and
both against the closed form in every nonlinear damper type's linear limit."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy import integrate

from smoothride.dampers import (
    AccelerationDrivenDamper,
    GroundhookDamper,
    InertialValveDamper,
    LinearDamper,
    MixedSkyhookADDDamper,
    SkyhookDamper,
)
from smoothride.frequency.equivalent import (
    DESCRIBING_FUNCTION_FACTOR,
    GAUSSIAN_FACTOR,
    describing_function_equivalent,
    quadratic_law,
    relative_velocity_rms,
    statistical_linearization_equivalent,
)
from smoothride.frequency.transmissibility import (
    OUTPUTS,
    RandomRoadTest,
    closed_form,
    iso_road_velocity,
    iso_road_velocity_psd,
    random_road_estimate,
    stepped_sine,
)
from smoothride.thesis.presets import thesis_car, thesis_shock

C = 1266.6
F_CHECK = np.array([1.5, 3.0, 6.0, 12.0, 25.0])
#: the random road of the nonlinear checks: class C at 20 m/s over 0.25-30 Hz
ROAD = RandomRoadTest(road_class="C", speed=20.0, segment=20.0, segments=48, settle=5.0)
BAND = (0.25, 30.0)
PSD = iso_road_velocity_psd(ROAD.road_class, ROAD.speed)
#: the stepped sine carries the random road's r.m.s. road velocity
V_ROAD = math.sqrt(2.0) * iso_road_velocity(ROAD.road_class, ROAD.speed, BAND)


def test_the_two_factors_are_the_fundamental_and_the_gaussian_mean_of_v_abs_v():
    theta = np.linspace(0.0, 2.0 * math.pi, 4096, endpoint=False)
    v = np.cos(theta)
    assert 2.0 * np.mean(v * np.abs(v) * v) == pytest.approx(DESCRIBING_FUNCTION_FACTOR, rel=1e-12)
    third, _ = integrate.quad(lambda x: abs(x) ** 3 * math.exp(-0.5 * x * x) / math.sqrt(2 * math.pi), -40, 40)
    assert third == pytest.approx(GAUSSIAN_FACTOR, rel=1e-10)


def _orifice_car(number, **changes):
    car = thesis_car(number)
    return car.with_damper(dataclasses.replace(car.damper, **changes))


def test_the_equivalents_are_self_consistent_fixed_points():
    car = thesis_car(2)
    law = quadratic_law(car.damper)
    f = np.geomspace(0.3, 30.0, 9)
    df = describing_function_equivalent(car, f, 0.4)
    for fi, c, v0 in zip(f, df.damping, df.velocity):
        travel = closed_form(car.with_damper(LinearDamper(c)), fi)["travel"]
        assert v0 == pytest.approx(abs(travel) * 0.4, rel=1e-12)
        assert c == pytest.approx(law.linear_coefficient + DESCRIBING_FUNCTION_FACTOR * law.quadratic_coefficient
                                  * v0, rel=1e-12)
    sl = statistical_linearization_equivalent(car, f, PSD, BAND)
    # sigma_V by adaptive quadrature of the equivalent car's closed form (independent of the grid)
    equivalent = car.with_damper(LinearDamper(sl.damping))
    var, _ = integrate.quad(lambda x: abs(closed_form(equivalent, x)["travel"]) ** 2, *BAND, limit=400)
    assert sl.velocity == pytest.approx(math.sqrt(PSD * var), rel=1e-6)
    assert relative_velocity_rms(car, sl.damping, PSD, BAND) == pytest.approx(sl.velocity, rel=1e-12)
    assert sl.damping == pytest.approx(law.linear_coefficient + GAUSSIAN_FACTOR * law.quadratic_coefficient
                                       * sl.velocity, rel=1e-12)


def test_without_the_bernoulli_term_both_equivalents_are_the_viscous_damper():
    car = _orifice_car(2, bernoulli_coefficient=0.0)
    linear = car.with_damper(LinearDamper(quadratic_law(car.damper).linear_coefficient))
    want = closed_form(linear, F_CHECK)
    for eq in (describing_function_equivalent(car, F_CHECK, 0.4),
               statistical_linearization_equivalent(car, F_CHECK, PSD, BAND)):
        for name in OUTPUTS:
            np.testing.assert_allclose(eq.gains[name], want[name], rtol=1e-12)


def _locked_valve(down: bool):
    """Shock #1 without its Bernoulli term and with a preload no wheel acceleration here
    overcomes: the valves stay shut, the damper is shock #1's viscous orifice."""
    shock = thesis_shock(1)
    valve = dataclasses.replace(shock.valve, preload_force=1e6)
    down_valve = valve if down else None  # its threshold (preload + Mg) / M, mirrored
    orifice = dataclasses.replace(shock.orifice, bernoulli_coefficient=0.0)
    return InertialValveDamper(orifice=orifice, valve=valve, down_valve=down_valve)


#: every nonlinear damper type in its linear limit, with the linear coefficient it becomes
LINEAR_LIMITS = {
    "orifice_without_bernoulli": lambda: _orifice_car(2, bernoulli_coefficient=0.0).damper,
    "inertial_valve_locked": lambda: _locked_valve(False),
    "inertial_valve_double_locked": lambda: _locked_valve(True),
    "skyhook_two_state": lambda: SkyhookDamper(C, C),
    "skyhook_continuous": lambda: SkyhookDamper(C, C, sky_coefficient=3000.0),
    "groundhook": lambda: GroundhookDamper(C, C),
    "add": lambda: AccelerationDrivenDamper(C, C),
    "sh_add": lambda: MixedSkyhookADDDamper(C, C, crossover_frequency=2.0 * math.pi * 1.5),
}


def _viscous(damper) -> float:
    orifice = getattr(damper, "orifice", damper)
    law = quadratic_law(orifice)
    return law.linear_coefficient if law is not None else damper.min_coefficient


@pytest.mark.parametrize("name", list(LINEAR_LIMITS))
def test_both_estimates_match_the_closed_form_in_the_linear_limit(name):
    damper = LINEAR_LIMITS[name]()
    car = thesis_car(3).with_damper(damper)
    want = closed_form(car.with_damper(LinearDamper(_viscous(damper))), F_CHECK)
    sine = stepped_sine(car, F_CHECK, road_velocity=0.3)
    road = random_road_estimate(car, F_CHECK, RandomRoadTest(segment=8.0, segments=12, settle=5.0))
    assert sine["converged"].all()
    for name_ in OUTPUTS:
        np.testing.assert_allclose(np.abs(sine[name_]), np.abs(want[name_]), rtol=0.02)
        np.testing.assert_allclose(np.abs(road[name_]), np.abs(want[name_]), rtol=0.02)
        assert np.all(road[f"coherence_{name_}"] > 0.99)


#: frequencies of the nonlinear checks: below, at and above the body mode, the region of the
#: largest disagreement (2-4 Hz), the wheel hop and above it [Hz]
F_NONLINEAR = np.array([0.45, 1.1, 1.5, 2.7, 3.7, 5.0, 9.0, 16.5])


@pytest.fixture(scope="module")
def bernoulli_sines():
    """Shocks #2 (symmetric) and #3 (R = 0.5), stepped sine and describing function."""
    out = {}
    for number in (2, 3):
        car = thesis_car(number)
        out[number] = (stepped_sine(car, F_NONLINEAR, V_ROAD), describing_function_equivalent(car, F_NONLINEAR, V_ROAD),
                       statistical_linearization_equivalent(car, F_NONLINEAR, PSD, BAND))
    return out


@pytest.mark.parametrize("number", [2, 3])
def test_stepped_sine_of_a_bernoulli_damper_is_its_describing_function(bernoulli_sines, number):
    """The describing function neglects the relative velocity's harmonics (V |V| has a third
    harmonic a fifth of its fundamental, shock #3's asymmetry a second): its error at the
    fundamental is of first order in them, so each gain lies within the velocity's measured
    harmonic distortion (up to 11 % here; the errors found are at most 3.0 %, 0.2 to 0.9 times
    it), and where the two linearisations differ by more than 10 % the stepped sine is the
    describing function's, not the statistical linearisation's."""
    sine, df, sl = bernoulli_sines[number]
    assert sine["converged"].all()
    for name in OUTPUTS:
        error = np.abs(np.abs(sine[name]) / np.abs(df.gains[name]) - 1.0)
        assert np.all(error <= sine["distortion"]), (name, error, sine["distortion"])
        apart = np.abs(np.abs(sl.gains[name]) / np.abs(df.gains[name]) - 1.0) > 0.1
        other = np.abs(np.abs(sine[name]) / np.abs(sl.gains[name]) - 1.0)
        assert np.all(error[apart] < 0.25 * other[apart])
    assert np.any(np.abs(np.abs(sl.gains["body_acceleration"]) / np.abs(df.gains["body_acceleration"]) - 1) > 0.1)


@pytest.fixture(scope="module")
def bernoulli_road():
    car = thesis_car(2)
    return (random_road_estimate(car, F_NONLINEAR, ROAD, BAND), statistical_linearization_equivalent(
        car, F_NONLINEAR, PSD, BAND), describing_function_equivalent(car, F_NONLINEAR, V_ROAD))


def test_welch_on_the_iso_road_is_the_statistical_linearization(bernoulli_road):
    """Shock #2 on a class C road, 48 segments of 20 s: where the coherence is at least 0.95,
    H1 lies within 5 % of the Gaussian statistical linearisation.  Found over seeds 0-3: at most
    3.7 %, of which up to 3.5 % is the closure's own error (the same sign for every seed: the
    Bernoulli force clips the large velocities, so V is not Gaussian (excess kurtosis -0.7) and
    the simulated sigma_V lies 2-3 % above the closure's) and the rest H1's random error,
    sqrt(1 - g^2) / (g sqrt(2 n)) = 1 % at g^2 = 0.98 over n = 95 segments.  Where the two
    linearisations differ by more than 10 %, H1 is the statistical linearisation's."""
    road, sl, df = bernoulli_road
    assert 0.0 < float(road["relative_velocity_rms"]) / sl.velocity - 1.0 < 0.03
    for name in OUTPUTS:
        high = road[f"coherence_{name}"] >= 0.95
        error = np.abs(np.abs(road[name]) / np.abs(sl.gains[name]) - 1.0)
        assert np.all(error[high] < 0.05), (name, error, road[f"coherence_{name}"])
        apart = high & (np.abs(np.abs(sl.gains[name]) / np.abs(df.gains[name]) - 1.0) > 0.1)
        other = np.abs(np.abs(road[name]) / np.abs(df.gains[name]) - 1.0)
        assert np.all(error[apart] < 0.5 * other[apart])
    assert np.count_nonzero(road["coherence_body_acceleration"] >= 0.95) >= 6
