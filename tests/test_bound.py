"""The bound no suspension can beat (issue 25, section 3): the LQ-optimal active quarter car on a
white road velocity, and the exact r.m.s. values of a linear suspension, checked against long
simulated runs and against the passive dampers the LQ family contains."""

from __future__ import annotations

import numpy as np
import pytest

from smoothride.benchmark import bound
from smoothride.dampers import LinearDamper
from smoothride.errors import ParameterError
from smoothride.roads.iso8608 import iso8608_road
from smoothride.simulation import simulate_batch
from smoothride.thesis.presets import thesis_car

SPEED = 80.0 / 3.6


@pytest.fixture(scope="module")
def car():
    return bound.LinearQuarterCar.of(thesis_car(3))


def test_a_linear_dampers_lyapunov_rms_values_are_those_of_long_iso_8608_runs(car):
    """Shock #3's car with F = 1500 V on ISO 8608 C at 80 km/h, four 200 s runs measured after 10 s
    (the kernel's ride measures): a_w and travel within three standard errors of the seeds (plus
    0.5 %) of the Lyapunov values; the tyre load 1-4 % below them, the power the white road velocity
    has beyond the generated band (2.83 cycle/m, 63 Hz here) and which only the tyre feels."""
    exact = bound.passive_rms(car, 1500.0, bound.road_velocity_intensity("C", SPEED))
    quarter = thesis_car(3).with_damper(LinearDamper(1500.0))
    runs = np.array([[s.weighted_rms, s.rms_dynamic_tire_load / car.static_tire_load, s.rms_travel]
                     for seed in range(4)
                     for s in simulate_batch([quarter], iso8608_road("C", SPEED, 200.0, seed=seed), 200.0,
                                             measure_from=10.0)])
    mean, error = runs.mean(axis=0), runs.std(axis=0, ddof=1) / 2.0
    for i, name in ((0, "weighted_rms"), (2, "rms_travel")):
        assert abs(mean[i] - exact[name]) <= 3.0 * error[i] + 0.005 * exact[name], name
    assert 0.96 * exact["tire_load_ratio"] <= mean[1] <= 0.99 * exact["tire_load_ratio"]


@pytest.mark.parametrize("coefficient", [500.0, 1500.0, 4000.0])
def test_the_bound_lies_below_each_passive_damper_at_its_own_tyre_load_and_travel(car, coefficient):
    """The LQ family holds every linear damper (a fixed gain), so its optimum at a damper's r.m.s.
    tyre load and travel can be no worse: here 14-40 % lower a_w, both constraints met."""
    intensity = bound.road_velocity_intensity("C", SPEED)
    passive = bound.passive_rms(car, coefficient, intensity)
    best = bound.lq_at(car, intensity, passive["tire_load_ratio"], passive["rms_travel"])
    assert best["converged"] == 1.0
    assert best["tire_load_ratio"] == pytest.approx(passive["tire_load_ratio"], rel=1e-6)
    assert best["rms_travel"] == pytest.approx(passive["rms_travel"], rel=1e-6)
    assert best["weighted_rms"] < passive["weighted_rms"]


def test_halving_the_regulariser_lowers_the_bound_by_less_than_a_thousandth(car, monkeypatch):
    """The singular problem's bound at fixed constraints falls as the regulariser does, slowly:
    halving it moves a_w by less than 0.1 % (0.065 % measured), the error bound._REGULARISER states."""
    intensity = bound.road_velocity_intensity("C", SPEED)
    passive = bound.passive_rms(car, 1500.0, intensity)
    before = bound.lq_at(car, intensity, passive["tire_load_ratio"], passive["rms_travel"])
    monkeypatch.setattr(bound, "_REGULARISER", bound._REGULARISER / 2.0)
    after = bound.lq_at(car, intensity, passive["tire_load_ratio"], passive["rms_travel"])
    assert before["converged"] == after["converged"] == 1.0
    assert 0.999 * before["weighted_rms"] < after["weighted_rms"] <= before["weighted_rms"]


def test_road_velocity_intensity_scales_with_class_and_speed():
    w = bound.road_velocity_intensity("C", 20.0)
    assert w == pytest.approx((2 * np.pi * 0.1) ** 2 * 256e-6 * 20.0 / 2.0)
    assert bound.road_velocity_intensity("D", 40.0) == pytest.approx(8.0 * w)
    with pytest.raises(ParameterError, match="speed"):
        bound.road_velocity_intensity("C", -1.0)
