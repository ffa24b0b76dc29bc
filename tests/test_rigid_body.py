"""Half and full car (rigid body on corners): reductions to simpler models, energy, geometry."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

import smoothride as sr
from smoothride.dampers import OrificeDamper
from smoothride.thesis.presets import thesis_car, thesis_full_car, thesis_half_car
from smoothride.vehicles import Corner, RigidBodyVehicle, full_car, half_car
from tests.conftest import INCH


def _corner(car, **extra):
    return dict(unsprung_mass=car.unsprung_mass, suspension_rate=car.suspension_rate, tire_rate=car.tire_rate,
                damper=car.damper, **extra)


@pytest.mark.parametrize("shock", [1, 3])
def test_one_corner_is_the_quarter_car(shock):
    qc = thesis_car(shock)
    vehicle = RigidBodyVehicle(qc.sprung_mass, 0.0, 0.0, (Corner("c", **_corner(qc)),))
    dt = sr.RK4().step_for(qc)
    r = sr.simulate(vehicle, sr.Step(INCH), 0.8, sr.RK4(dt=dt))
    q = sr.simulate(qc, sr.Step(INCH), 0.8, sr.RK4(dt=dt))
    scale = np.max(np.abs(q["body_jerk"]))
    assert np.max(np.abs(r["heave_jerk"] - q["body_jerk"])) < 1e-12 * scale
    np.testing.assert_allclose(r["heave_displacement"], q["body_displacement"], rtol=0, atol=1e-14)


def test_half_car_at_infinite_speed_does_not_pitch():
    """Equal front and rear inputs at once: no pitch, and the heave of a quarter car with half the body."""
    qc = thesis_car(1)
    hc = half_car(body_mass=2 * qc.sprung_mass, pitch_inertia=3000.0, front_distance=1.6, rear_distance=1.6,
                  front=_corner(qc), rear=_corner(qc))
    dt = sr.RK4().step_for(qc)
    r = sr.simulate(hc, sr.Step(INCH), 0.8, sr.RK4(dt=dt), speed=None)
    q = sr.simulate(qc, sr.Step(INCH), 0.8, sr.RK4(dt=dt))
    assert np.max(np.abs(r["pitch"])) < 1e-15 and np.max(np.abs(r["pitch_jerk"])) < 1e-9
    np.testing.assert_allclose(r["heave_jerk"], q["body_jerk"], rtol=0, atol=1e-10 * np.max(np.abs(q["body_jerk"])))


def test_full_car_with_equal_tracks_reduces_to_the_half_car():
    """Left and right see the same road: no roll, and heave and pitch are the half car's."""
    qc = thesis_car(2)
    fc = full_car(body_mass=1200.0, pitch_inertia=1800.0, roll_inertia=450.0, front_distance=1.2, rear_distance=1.5,
                  front_track=1.5, rear_track=1.5, front=_corner(qc), rear=_corner(qc))
    doubled = {**_corner(qc), "suspension_rate": 2 * qc.suspension_rate, "tire_rate": 2 * qc.tire_rate,
               "unsprung_mass": 2 * qc.unsprung_mass,
               "damper": replace(qc.damper, viscous_coefficient=2 * qc.damper.viscous_coefficient,
                                 bernoulli_coefficient=2 * qc.damper.bernoulli_coefficient)}
    hc = half_car(body_mass=1200.0, pitch_inertia=1800.0, front_distance=1.2, rear_distance=1.5, front=doubled,
                  rear=doubled)
    a = sr.simulate(fc, sr.Step(INCH), 1.0, sr.RK4(dt=2e-4), speed=15.0)
    b = sr.simulate(hc, sr.Step(INCH), 1.0, sr.RK4(dt=2e-4), speed=15.0)
    assert np.max(np.abs(a["roll"])) < 1e-15
    for name in ("heave_displacement", "pitch", "heave_jerk", "pitch_jerk"):
        np.testing.assert_allclose(a[name], b[name], rtol=0, atol=1e-9 * np.max(np.abs(b[name])))


def test_undamped_half_car_conserves_energy():
    qc = thesis_car(2)
    none = OrificeDamper(qc.damper.piston_area, qc.damper.orifice_area, 0.0, 0.0)
    corner = {**_corner(qc), "damper": none}
    hc = half_car(body_mass=1000.0, pitch_inertia=1500.0, front_distance=1.1, rear_distance=1.6, front=corner,
                  rear=corner)
    r = sr.simulate(hc, sr.Step(INCH), 1.5, sr.RK4(dt=1e-4), speed=10.0)
    after = r.time > 2.7 / 10.0 + 1e-3  # both wheels on the step
    e = 0.5 * hc.body_mass * r["heave_velocity"] ** 2 + 0.5 * hc.pitch_inertia * r["pitch_rate"] ** 2
    for c in hc.corners:
        u = r["heave_displacement"] + c.longitudinal * r["pitch"]
        y = r[f"{c.name}.wheel_displacement"]
        vy = r[f"{c.name}.wheel_velocity"]
        e = e + 0.5 * c.unsprung_mass * vy**2 + 0.5 * c.suspension_rate * (y - u) ** 2
        e = e + 0.5 * c.tire_rate * (r[f"{c.name}.road_height"] - y) ** 2
    assert np.max(np.abs(e[after] - e[after][0])) / e[after][0] < 1e-8


def test_static_loads_follow_the_lever_rule():
    qc = thesis_car(2)
    hc = half_car(body_mass=1000.0, pitch_inertia=1500.0, front_distance=1.0, rear_distance=1.5,
                  front=_corner(qc), rear=_corner(qc))
    front, rear = hc.static_body_loads()
    assert front == pytest.approx(1000 * 9.80665 * 1.5 / 2.5) and rear == pytest.approx(1000 * 9.80665 * 1.0 / 2.5)


def test_thesis_half_car_rear_wheel_meets_the_rise_later():
    hc = thesis_half_car(True)
    speed = 30 * 0.44704
    r = sr.simulate(hc, sr.Step(INCH), 0.4, speed=speed)
    delay = 126 * INCH / speed  # 0.2386 s, the program's 10.5 ft / 44 ft/s
    t_rear = r.time[np.argmax(r["rear.road_height"] > 0)]
    assert t_rear == pytest.approx(delay, abs=r.info["dt"])
    assert np.all(np.diff(r["front.damper_energy"]) >= -1e-12)
    opening = r["front.valve_opening"]
    assert np.all((opening >= 0) & (opening <= hc.corners[0].damper.valve.max_opening))


def test_full_car_on_two_tracks_rolls():
    """Independent ISO 8608 tracks left and right excite roll; identical tracks do not."""
    from smoothride.roads import SampledProfile
    from smoothride.roads.iso8608 import road_tracks

    qc = thesis_car(2)
    fc = full_car(body_mass=1200.0, pitch_inertia=1800.0, roll_inertia=450.0, front_distance=1.2, rear_distance=1.5,
                  front_track=1.5, rear_track=1.5, front=_corner(qc), rear=_corner(qc))
    x, left, right = road_tracks("C", 200.0, 0.05, seed=4)
    speed = 20.0
    lroad, rroad = SampledProfile.from_distance(x, left, speed), SampledProfile.from_distance(x, right, speed)
    two = sr.simulate(fc, lroad, 2.0, sr.RK4(dt=2e-4), speed=speed, right_road=rroad)
    same = sr.simulate(fc, lroad, 2.0, sr.RK4(dt=2e-4), speed=speed, right_road=lroad)
    one = sr.simulate(fc, lroad, 2.0, sr.RK4(dt=2e-4), speed=speed)
    assert np.max(np.abs(two["roll"])) > 1e-4
    assert np.max(np.abs(same["roll"])) < 1e-15
    np.testing.assert_array_equal(same["heave_jerk"], one["heave_jerk"])
    np.testing.assert_allclose(two["front_right.road_height"], np.interp(two.time, x / speed, right), atol=1e-12)


def test_one_simulate_for_every_model_gives_one_response_interface():
    """simulate() takes a quarter car or a vehicle; both responses summarise, tabulate and name their units."""
    quarter = sr.simulate(thesis_car(1), sr.Step(INCH), 0.3)
    full = sr.simulate(thesis_full_car(), sr.Step(INCH), 0.3, speed=10.0)
    for r, jerk in ((quarter, "body_jerk"), (full, "heave_jerk")):
        assert isinstance(r, sr.TimeResponse)
        frame = r.to_pandas()
        assert frame.index.name == "time" and jerk in frame and r.unit(jerk) == "m/s^3"
    s = full.summary()
    assert s.max_heave_jerk == pytest.approx(float(np.max(full["heave_jerk"])))
    assert s.peak_suspension_travel > 0.0 and s.damper_energy > 0.0
    assert full.unit("front_left.tire_force") == "N" and full.unit("pitch_jerk") == "rad/s^3"


def test_simulate_refuses_what_a_model_does_not_take():
    with pytest.raises(sr.ParameterError, match="adaptive solver runs quarter cars only"):
        sr.simulate(thesis_full_car(), sr.Step(INCH), 0.1, sr.Adaptive())
    with pytest.raises(sr.ParameterError, match="speed and right_road apply"):
        sr.simulate(thesis_car(1), sr.Step(INCH), 0.1, speed=10.0)
    with pytest.raises(sr.ParameterError, match="solver must be"):
        sr.simulate(thesis_car(1), sr.Step(INCH), 0.1, solver="rk4")


def test_a_full_car_plot_labels_its_axes_with_the_response_units():
    """Response.plot takes each axis's unit from the response (heave signals included)."""
    full = sr.simulate(thesis_full_car(), sr.Step(INCH), 0.05, speed=10.0)
    axes = full.plot()
    assert [ax.get_ylabel().rsplit("[", 1)[1] for ax in axes] == ["m]", "m/s^2]", "m/s^3]"]
