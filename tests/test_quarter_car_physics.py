"""Physics of the quarter-car kernel, each checked against something independent."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm

import smoothride as sr
from smoothride import InertialValveDamper, OrificeDamper, Valve
from smoothride.kernel import layout as L
from smoothride.kernel.roots import quartic_moduli
from smoothride.solvers.packing import damper_force
from smoothride.thesis.presets import thesis_car, thesis_shock
from tests.conftest import INCH, undamped


def _linear_matrices(car):
    m1, m2, k, kt = car.sprung_mass, car.unsprung_mass, car.suspension_rate, car.tire_rate
    c = car.damper.viscous_coefficient * car.damper.orifice_ratio
    a = np.array(
        [[0, 1, 0, 0], [-k / m1, -c / m1, k / m1, c / m1], [0, 0, 0, 1], [k / m2, c / m2, -(k + kt) / m2, -c / m2]],
        dtype=float,
    )
    b = np.array([0, 0, 0, kt / m2])
    return a, b


def _exact_step(car, height, times):
    """Exact step response of the linear car: matrix exponential of the augmented system."""
    a, b = _linear_matrices(car)
    aug = np.zeros((5, 5))
    aug[:4, :4] = a
    aug[:4, 4] = b * height
    x0 = np.array([0, 0, 0, 0, 1.0])
    return np.array([(expm(aug * t) @ x0)[:4] for t in times])


@pytest.mark.parametrize("solver", [sr.RK4(dt=2e-5), sr.Adaptive(method="DOP853", rtol=1e-12, atol=1e-15)],
                         ids=["rk4", "adaptive"])
def test_linear_limit_matches_expm(linear_car, solver):
    res = sr.simulate(linear_car, sr.Step(INCH), 0.5, solver)
    exact = _exact_step(linear_car, INCH, res.time)
    for i, name in enumerate(["body_displacement", "body_velocity", "wheel_displacement", "wheel_velocity"]):
        scale = np.max(np.abs(exact[:, i]))
        err = np.max(np.abs(res[name] - exact[:, i])) / scale
        assert err <= 1e-8, f"{name}: relative error {err:.2e}"


def _observed_order(car, road, duration, dts):
    ref = sr.simulate(car, road, duration, sr.RK4(dt=dts[-1] / 16))["body_displacement"][-1]
    errors = [abs(sr.simulate(car, road, duration, sr.RK4(dt=dt))["body_displacement"][-1] - ref) for dt in dts]
    return np.polyfit(np.log(dts), np.log(errors), 1)[0]


def test_rk4_order_is_four_linear_sine(linear_car):
    """Observed order on a smooth case (linear car, sine input), fitted over four halvings."""
    slope = _observed_order(linear_car, sr.Sine.from_angular(INCH, 12.0), 0.4, 2e-3 / 2.0 ** np.arange(4))
    assert 3.8 < slope < 4.2, f"observed order {slope:.2f}"


def test_rk4_order_is_four_nonlinear_step():
    """Shock #2 (Bernoulli term) on the step while V > 0, where the force law is smooth.

    Over windows where V changes sign the observed order drops (about 3 for shock #2, whose
    V|V| is only C1, and 2.4 for shock #3, whose halved compression force kinks at V = 0).
    """
    slope = _observed_order(thesis_car(2), sr.Step(INCH), 0.02, 1e-3 / 2.0 ** np.arange(4))
    assert 3.7 < slope < 4.3, f"observed order {slope:.2f}"


def test_rk4_linear_order_is_four(linear_car):
    """Against the exact solution: the linear limit converges at order 4."""
    exact = _exact_step(linear_car, INCH, [0.2])[0, 0]
    dts = 2e-3 / 2.0 ** np.arange(4)
    errors = [abs(sr.simulate(linear_car, sr.Step(INCH), 0.2, sr.RK4(dt=dt))["body_displacement"][-1] - exact)
              for dt in dts]
    slope = np.polyfit(np.log(dts), np.log(errors), 1)[0]
    assert 3.8 < slope < 4.2, f"observed order {slope:.2f}"


def test_valve_rk4_converges_to_adaptive(shock1):
    """Valve with stops: RK4 at the default step against the event-locating adaptive reference."""
    road = sr.Step(INCH)
    ref = sr.simulate(shock1, road, 1.3, sr.Adaptive(rtol=1e-10, atol=1e-13, output_dt=2e-5)).summary()
    rk = sr.simulate(shock1, road, 1.3).summary()
    for field in ("max_jerk", "min_jerk", "max_acceleration", "min_acceleration"):
        rel = abs(getattr(rk, field) / getattr(ref, field) - 1.0)
        assert rel < 5e-3, f"{field}: {rel:.2%}"
    assert abs(rk.overshoot_percent - ref.overshoot_percent) < 0.05
    assert abs(rk.max_valve_opening / ref.max_valve_opening - 1.0) < 1e-3


def test_valve_stops_are_located_exactly():
    """A step large enough to drive the valve onto its open stop: the step-splitting RK4 and
    the adaptive solver agree on the whole history, and the valve reaches exactly r_max."""
    car = thesis_car(1)
    road = sr.Step(3 * INCH)
    rk = sr.simulate(car, road, 0.4, sr.RK4())
    ad = sr.simulate(car, road, 0.4, sr.Adaptive(rtol=1e-10, atol=1e-13, output_dt=rk.info["dt"]))
    r_max = car.damper.valve.max_opening
    assert np.max(rk["valve_opening"]) == pytest.approx(r_max, rel=1e-12)
    n = min(rk.time.size, ad.time.size)
    np.testing.assert_allclose(rk.time[:n], ad.time[:n], rtol=0, atol=1e-12)
    err = np.max(np.abs(rk["body_displacement"][:n] - ad["body_displacement"][:n]))
    assert err < 1e-5 * np.max(np.abs(ad["body_displacement"]))


def _hermite(r0, m0, r1, m1, theta):
    """The cubic Hermite interpolant on [0, 1], in its own (Hermite) basis."""
    t2, t3 = theta * theta, theta * theta * theta
    return (2 * t3 - 3 * t2 + 1) * r0 + (t3 - 2 * t2 + theta) * m0 + (3 * t2 - 2 * t3) * r1 + (t3 - t2) * m1


def test_stop_crossing_is_the_first_root_of_the_interpolant():
    """The event time inside a step: the first theta where the cubic Hermite interpolant of the
    valve opening reaches the stop it went through, against numpy's roots of the same cubic and
    a dense scan for an earlier crossing.  Random steps at both stops, from inside the travel,
    from on the stop heading in, with one and with three crossings."""
    from smoothride.kernel.events import _hermite_crossing

    rng = np.random.default_rng(7)
    grid = np.linspace(0.0, 1.0, 4001)
    kinds = {"one": 0, "three": 0, "from the stop": 0}
    for case in range(6000):
        r_max = 10 ** rng.uniform(-5, -2)
        level = r_max * rng.integers(0, 2)
        out_sign = 1.0 if level else -1.0  # past the stop is above r_max, below 0
        start = level if case % 5 == 0 else rng.uniform(0.0, r_max)
        past = level + out_sign * r_max * 10 ** rng.uniform(-9, 0)
        m0, m1 = rng.normal(0.0, 3.0 * r_max, 2)
        th = _hermite_crossing(start, m0, past, m1, level)
        assert 0.0 <= th <= 1.0
        f = out_sign * (_hermite(start, m0, past, m1, grid) - level)  # > 0 past the stop
        heads_out = f[1] > 0.0 if start == level else False
        if heads_out:
            assert th == 0.0
            continue
        scale = abs(start) + abs(m0) + abs(past) + abs(m1)
        slope = out_sign * (_hermite(start, m0, past, m1, th + 1e-7) - _hermite(start, m0, past, m1, th - 1e-7)) / 2e-7
        assert abs(out_sign * (_hermite(start, m0, past, m1, th) - level)) <= 1e-15 * scale + 1e-9 * abs(slope)
        assert np.all(f[grid < th - 1e-9] <= 1e-15 * scale), "an earlier crossing was missed"
        c = [2 * (start - past) + m0 + m1, 3 * (past - start) - 2 * m0 - m1, m0, start - level]
        roots = np.roots(c)
        real = roots[(abs(roots.imag) < 1e-9) & (roots.real > 1e-9) & (roots.real <= 1.0)].real
        if start == level:
            kinds["from the stop"] += 1
        elif real.size == 3:
            kinds["three"] += 1
        else:
            kinds["one"] += 1
        if real.size:
            conditioning = scale / max(abs(slope), 1e-300)
            assert abs(th - real.min()) <= 1e-14 * (1.0 + conditioning), (th, real)
    assert kinds["one"] > 3000 and kinds["three"] > 50 and kinds["from the stop"] > 200, kinds
    # on the stop heading out, or already past it within the stop tolerance: at the start
    assert _hermite_crossing(0.0, -1e-4, -1e-6, -1e-4, 0.0) == 0.0
    assert _hermite_crossing(-1e-14, -1e-6, -1e-6, -1e-6, 0.0) == 0.0
    assert _hermite_crossing(1e-3 + 1e-14, 1e-4, 1.1e-3, 1e-4, 1e-3) == 0.0


def test_energy_conserved_without_damper(shock1):
    """Cv = Cb = 0: after the step, kinetic + spring + tire energy stays constant."""
    car = undamped(shock1)
    res = sr.simulate(car, sr.Step(INCH), 1.0, sr.RK4(dt=1e-4))
    x, vx, y, vy = (res[n] for n in ("body_displacement", "body_velocity", "wheel_displacement", "wheel_velocity"))
    z = res["road_height"]
    energy = (
        0.5 * car.sprung_mass * vx**2
        + 0.5 * car.unsprung_mass * vy**2
        + 0.5 * car.suspension_rate * (x - y) ** 2
        + 0.5 * car.tire_rate * (z - y) ** 2
    )
    drift = np.max(np.abs(energy - energy[0])) / energy[0]
    assert drift < 1e-7
    assert np.all(res["damper_energy"] == 0.0)


def _dampers():
    base = thesis_shock(2)
    valve = thesis_shock(1).valve
    return {
        "shock1": thesis_shock(1),
        "shock1_program_flow": thesis_shock(1, program_flow=True),
        "shock2": base,
        "shock3": thesis_shock(3),
        "blowoff": OrificeDamper(base.piston_area, base.orifice_area, base.viscous_coefficient,
                                 base.bernoulli_coefficient, blowoff=sr.BlowOff(pressure=2.0e5, slope_ratio=0.2)),
        "coulomb": OrificeDamper(base.piston_area, base.orifice_area, base.viscous_coefficient,
                                 base.bernoulli_coefficient, coulomb_friction=4.45),
        "double_valve": InertialValveDamper(thesis_shock(1).orifice, valve, down_valve=valve),
    }


@pytest.mark.parametrize("name", list(_dampers()))
@pytest.mark.parametrize("road", [sr.Step(INCH), sr.Sine.from_angular(INCH, 25.0), sr.SquareBump(INCH, 0.3, 9.0)],
                         ids=["step", "sine", "bump"])
def test_every_damper_is_passive(shock1, name, road):
    car = shock1.with_damper(_dampers()[name])
    res = sr.simulate(car, road, 0.6)
    power = res["damper_force"] * res["relative_velocity"]
    assert np.all(power >= 0.0)
    assert np.all(np.diff(res["damper_energy"]) >= -1e-12)
    for key in ("valve_opening", "down_valve_opening"):
        if key in res.signals:
            valve = car.damper.valve
            assert np.all(res[key] >= 0.0) and np.all(res[key] <= valve.max_opening)


def test_static_equilibrium_is_rest(shock1):
    """No road input: nothing moves, the valve stays shut, the tire carries the weight."""
    car = shock1.with_damper(_dampers()["double_valve"])
    for lift in (False, True):
        from dataclasses import replace

        res = sr.simulate(replace(car, tire_can_lift=lift), sr.Step(0.0), 0.5)
        for name in ("body_displacement", "wheel_displacement", "valve_opening", "down_valve_opening", "body_jerk"):
            assert np.all(res[name] == 0.0), name
        np.testing.assert_allclose(res["tire_force"], car.static_tire_load, rtol=1e-14)
    assert car.static_tire_load == pytest.approx((car.sprung_mass + car.unsprung_mass) * 9.80665)


def test_valve_closed_at_rest_needs_preload():
    """With less preload than the valve's weight (eq. 2.18 violated) the valve sags open."""
    d = thesis_shock(1)
    sag = Valve(d.valve.mass, d.valve.spring_rate, d.valve.damping, d.valve.max_area, d.valve.max_opening,
                preload_force=0.0)
    car = thesis_car(1).with_damper(InertialValveDamper(d.orifice, sag))
    res = sr.simulate(car, sr.Step(0.0), 0.5)
    g_over_wn2 = 9.80665 / d.valve.natural_frequency**2
    assert res["valve_opening"][-1] == pytest.approx(g_over_wn2, rel=0.05)


def _interior_mask(res, width):
    t = res.time
    return (t > width) & (t < t[-1] - width)


@pytest.mark.parametrize("shock", [1, 2, 3])
def test_analytic_jerk_matches_finite_difference(shock):
    """Eq. 2.9 (generalised) against the central difference of the body acceleration."""
    car = thesis_car(shock)
    res = sr.simulate(car, sr.Sine.from_angular(INCH, 30.0), 0.5, sr.RK4(dt=1e-5))
    acc, jerk, t = res["body_acceleration"], res["body_jerk"], res.time
    fd = (acc[2:] - acc[:-2]) / (t[2:] - t[:-2])
    mid = jerk[1:-1]
    ok = _interior_mask(res, 1e-3)[1:-1]
    if "valve_opening" in res.signals:  # exclude samples next to a valve-stop event
        r = res["valve_opening"]
        at_stop = (r <= 0.0) | (r >= car.damper.valve.max_opening)
        change = np.convolve(np.abs(np.diff(at_stop.astype(int))), np.ones(5), mode="same") > 0
        ok &= ~change[:-1][: ok.size]
    # jerk has a kink (|V| in eq. 2.9) or, with shock #3's asymmetry, a jump where V crosses
    # zero: a central difference straddling the crossing is no test of the formula there
    v = res["relative_velocity"][1:-1]
    ok &= np.abs(v) > 1e-3
    scale = np.max(np.abs(jerk))
    err = np.max(np.abs(fd[ok] - mid[ok])) / scale
    assert err < 1e-5, f"max relative deviation {err:.2e}"


def test_thesis_shocks_designed_for_fifty_percent_overshoot():
    """Chapter II: "all three were designed to allow a 50 per cent overshoot" (unit step).

    Measured: #1 50.7 %, #2 50.9 %, #3 49.8 % -- all within the 50 +/- 1.5 % band the thesis
    uses for Figure 9, so the claim holds with shock #3 read as compression force halved.
    """
    for shock in (1, 2, 3):
        s = sr.simulate(thesis_car(shock), sr.Step(INCH), 1.3).summary()
        assert abs(s.overshoot_percent - 50.0) <= 1.5, (shock, s.overshoot_percent)


def test_inertial_valve_cuts_step_jerk_and_acceleration():
    """Chapter II / Figures 5-6: shock #1 transmits much less jerk and acceleration than #2."""
    s1, s2 = (sr.simulate(thesis_car(n), sr.Step(INCH), 1.3).summary() for n in (1, 2))
    assert s2.max_jerk / s1.max_jerk > 3.0
    assert s2.max_acceleration / s1.max_acceleration > 2.5


def test_mirror_valves_give_odd_response(shock1):
    """Both valves identical and weight-balanced: a step down mirrors a step up exactly."""
    car = shock1.with_damper(_dampers()["double_valve"])
    up = sr.simulate(car, sr.Step(INCH), 0.4)
    down = sr.simulate(car, sr.Step(-INCH), 0.4)
    np.testing.assert_allclose(down["body_displacement"], -up["body_displacement"], atol=1e-15)
    np.testing.assert_allclose(down["down_valve_opening"], up["valve_opening"], atol=1e-15)
    assert np.all(up["down_valve_opening"] >= 0.0)
    assert np.max(down["down_valve_opening"]) > 0.0


def test_liftoff_is_flagged():
    """A 4-inch drop: with a tire that cannot pull the wheel leaves the road; with the thesis's
    tire (which can pull) the tire force goes negative, and the flag says the wheel would lift."""
    from dataclasses import replace

    car = thesis_car(2)
    road = sr.Step(-4 * INCH)
    stuck = sr.simulate(car, road, 0.3)
    free = sr.simulate(replace(car, tire_can_lift=True), road, 0.3)
    assert stuck.liftoff and np.min(stuck["tire_force"]) < 0.0  # it had to pull: flagged
    assert free.liftoff and np.min(free["tire_force"]) == 0.0


def test_batch_equals_single_runs():
    rng = np.random.default_rng(1)
    from dataclasses import replace

    cars = [replace(thesis_car(1), sprung_mass=thesis_car(1).sprung_mass * f) for f in rng.uniform(0.8, 1.2, 4)]
    cars.append(thesis_car(3))
    road = sr.Step(INCH)
    batch = sr.simulate_batch(cars, road, 0.5)
    for car, b in zip(cars, batch):  # to the bit
        for key, value in sr.simulate(car, road, 0.5).summary().as_dict().items():
            assert getattr(b, key) == value or (np.isnan(value) and np.isnan(getattr(b, key))), key


@pytest.mark.parametrize("friction", [False, True], ids=["valve", "valve-and-friction"])
@pytest.mark.parametrize("n", [1, 3, 4, 20, 36])
def test_small_batches_and_spare_lanes_equal_single_runs(n, friction):
    """A batch of up to SCALAR_CASES cases steps each case alone; a larger one fills its last
    block's spare lanes with a copy of its last case (without friction, without event steps; 4,
    20 and 36 cases leave 28, 12 and 28 spare lanes with 32 lanes): either way every case's
    metrics are its single run's, to the bit, with valve events and Coulomb friction in play."""
    from dataclasses import replace

    from smoothride.kernel.batch import LANES, SCALAR_CASES

    assert SCALAR_CASES < 4 < LANES
    base = thesis_car(1)
    orifice = replace(base.damper.orifice, coulomb_friction=20.0, friction_velocity=0.05)
    damper = replace(base.damper, orifice=orifice) if friction else base.damper
    cars = [replace(base, sprung_mass=base.sprung_mass * (1 + 0.01 * i), damper=damper) for i in range(n)]
    road = sr.Step(INCH)
    for car, b in zip(cars, sr.simulate_batch(cars, road, 0.3), strict=True):
        for key, value in sr.simulate(car, road, 0.3).summary().as_dict().items():
            assert getattr(b, key) == value or (np.isnan(value) and np.isnan(getattr(b, key))), key


def test_batch_leaves_the_garbage_collector_as_it_found_it():
    """simulate_batch pauses the cyclic collector while it makes its summaries, and restores
    it, also when the batch fails."""
    import gc

    car, road = thesis_car(1), sr.Step(INCH)
    assert gc.isenabled()
    sr.simulate_batch([car], road, 0.05)
    assert gc.isenabled()
    with pytest.raises(sr.SolverError):
        sr.simulate_batch([car], road, 0.05, sr.RK4(dt=1.0))
    assert gc.isenabled()
    gc.disable()
    try:
        sr.simulate_batch([car], road, 0.05)
        assert not gc.isenabled()
    finally:
        gc.enable()


@pytest.mark.parametrize("road", [sr.Step(INCH), sr.Ramp(INCH, 15.4 * INCH), sr.SquareBump(INCH, 0.3, 9.0),
                                  sr.Sine.from_angular(INCH, 25.0),
                                  sr.SampledProfile(np.linspace(0.0, 0.5, 51),
                                                    INCH * np.sin(np.linspace(0.0, 9.0, 51)))],
                         ids=["step", "ramp", "bump", "sine", "sampled"])
def test_batch_equals_single_runs_for_every_damper(road):
    """Every damper of the passivity test, each road kind: in blocks with and without a down
    valve, friction, blow-off or a tire that can lift (the batch compiles away per block what
    none of its cases has), the batch's metrics are the single runs' to the last bit."""
    from dataclasses import replace

    dampers = _dampers()
    base = thesis_car(1)
    with_all = [replace(base, damper=d) for d in dampers.values()]
    one_valve = [replace(base, damper=dampers[name]) for name in dampers if name != "double_valve"]
    bare = [car for car in one_valve if car.damper not in (dampers["blowoff"], dampers["coulomb"])]
    lifting = [replace(car, tire_can_lift=True) for car in bare]
    for cars in (with_all, one_valve, bare, lifting):
        for car, b in zip(cars, sr.simulate_batch(cars, road, 0.4), strict=True):
            single = sr.simulate(car, road, 0.4).summary()
            for key, value in single.as_dict().items():
                assert getattr(b, key) == value or (np.isnan(value) and np.isnan(getattr(b, key))), key


def test_mode_rates_match_the_two_mass_closed_form():
    """Undamped: omega^2 are the roots of m1 m2 w^4 - (m1 (k + Kt) + m2 k) w^2 + k Kt = 0; a
    valve's rate is sqrt(K / M), and a car without a valve has no valve mode."""
    from smoothride.solvers import modes
    from smoothride.solvers.packing import car_params

    car = thesis_car(1)
    m1, m2, k, kt = car.sprung_mass, car.unsprung_mass, car.suspension_rate, car.tire_rate
    w2 = np.sort(np.roots([m1 * m2, -(m1 * (k + kt) + m2 * k), k * kt]).real)
    rates = modes.mode_rates(car_params(undamped(car)))[0]
    assert rates[:2] == pytest.approx(np.sqrt(w2), rel=1e-12)
    valve = car.damper.valve
    full = modes.mode_rates(car_params(car))[0]
    assert full[2] == pytest.approx(np.sqrt(valve.spring_rate / valve.mass), rel=1e-15) and full[3] == 0.0
    assert [m.name for m in modes.linear_modes(undamped(car))] == ["body", "wheel hop"]
    assert [m.name for m in modes.linear_modes(car)] == ["body", "wheel hop", "valve"]
    assert modes.fastest_rates(np.stack([car_params(car), car_params(undamped(car))])) == pytest.approx(
        [full.max(), rates.max()], rel=1e-15)


def test_step_too_large_is_refused(shock1):
    with pytest.raises(sr.StepTooLargeError, match="mode") as info:
        sr.simulate(shock1, sr.Step(INCH), 0.1, sr.RK4(dt=0.05))
    assert "try dt" in str(info.value)


def test_orifice_from_lab_geometry_matches_thesis():
    """Chapter III: 24 holes of 0.071 in give 0.095 in^2, 18 holes give 0.0713 in^2."""
    for holes, area_in2 in ((24, 0.095), (18, 0.0713)):
        d = OrificeDamper.from_geometry(piston_area=1.72 * INCH**2, holes=holes, hole_diameter=0.071 * INCH,
                                        hole_length=7 * 0.071 * INCH, viscosity=7.94e-6 * 6894.76, density=870.0)
        assert d.orifice_area / INCH**2 == pytest.approx(area_in2, rel=0.002)


def test_blowoff_relieves_force():
    base = thesis_shock(2)
    pressure = 3.0e5
    d = OrificeDamper(base.piston_area, base.orifice_area, base.viscous_coefficient, base.bernoulli_coefficient,
                      blowoff=sr.BlowOff(pressure=pressure, slope_ratio=0.0))
    v = np.linspace(-3.0, 3.0, 61)
    f = damper_force(d, v)
    assert np.max(np.abs(f)) == pytest.approx(pressure * base.piston_area)
    assert np.all(np.sign(f) == np.sign(v))


def test_release_from_held_body_matches_expm(linear_car):
    """InitialState.held_body: the wheel starts balanced (zero acceleration), and the free
    response of the linear car equals the matrix exponential from that state."""
    init = sr.InitialState.held_body(linear_car, 0.02)
    res = sr.simulate(linear_car, sr.Step(0.0), 0.5, sr.RK4(dt=2e-5), initial=init)
    assert res["wheel_acceleration"][0] == pytest.approx(0.0, abs=1e-9)
    a, _ = _linear_matrices(linear_car)
    x0 = np.array([init.body_displacement, 0.0, init.wheel_displacement, 0.0])
    exact = np.array([expm(a * t) @ x0 for t in res.time])
    err = np.max(np.abs(res["body_displacement"] - exact[:, 0])) / 0.02
    assert err < 1e-8
    with pytest.raises(sr.ParameterError, match="initial"):
        sr.simulate(linear_car, sr.Step(0.0), 0.1, initial={"body_displacement": 0.1})


def test_overshoot_of_a_step_down_uses_the_minimum():
    """A step to -1 in overshoots below it: the overshoot is measured on the side of z_final."""
    up = sr.simulate(thesis_car(2), sr.Step(INCH), 1.3).summary()
    down = sr.simulate(thesis_car(2), sr.Step(-INCH), 1.3).summary()
    assert down.overshoot_percent == pytest.approx(up.overshoot_percent, rel=1e-9)  # shock #2 is symmetric
    batch = sr.simulate_batch([thesis_car(2)], sr.Step(-INCH), 1.3)[0]
    assert batch.overshoot_percent == pytest.approx(down.overshoot_percent, rel=1e-12)


def test_coulomb_friction_jump_is_left_out_of_jerk():
    """The regularised friction changes the force, not the reported jerk's scale: two smoothing
    velocities give the same jerk away from the reversals, and no jerk spike of F_c/v_c size."""
    from dataclasses import replace

    base = thesis_shock(2)
    jerks = []
    for vc in (1e-3, 1e-2):
        d = replace(base, coulomb_friction=4.45, friction_velocity=vc)
        jerks.append(sr.simulate(thesis_car(2).with_damper(d), sr.Step(INCH), 0.6, sr.RK4(dt=2e-5)).summary().min_jerk)
    assert jerks[0] == pytest.approx(jerks[1], rel=0.05)


def test_mode_rates_agree_with_the_state_matrix_eigenvalues():
    """The step rule's root finder (Aberth's method on the characteristic quartic) against
    LAPACK's eigenvalues of the 4 x 4 state matrix, over masses, rates and damping spanning
    three to six decades, undamped and overdamped cases included.  The largest |lambda| (the
    step rule's) agrees to rounding; the smallest to 1e-7, the accuracy either method has
    where two roots nearly coincide (a root of multiplicity two moves by sqrt(eps)).  Cases the
    iteration cannot settle go to LAPACK: here the last two, whose k Kt / (m1 m2) underflows
    to 0 and whose k / m1 overflows the start."""
    from smoothride.solvers import modes

    rng = np.random.default_rng(7)
    n = 20_000
    m1, m2 = 10 ** rng.uniform(1, 3.5, n), 10 ** rng.uniform(0, 2.5, n)
    k, kt = 10 ** rng.uniform(3, 6, n), 10 ** rng.uniform(4, 7, n)
    c = np.where(rng.random(n) < 0.2, 0.0, 10 ** rng.uniform(0, 6, n))
    m1, m2, k, kt, c = (np.append(v, extra) for v, extra in
                        ((m1, [300.0, 1e-300]), (m2, [30.0, 30.0]), (k, [1e-160, 2e4]), (kt, [1e-160, 2e5]),
                         (c, [1e3, 1e3])))
    n += 2
    coef = modes._characteristic(m1, m2, k, kt, c)
    out = np.empty((n, 2))
    ok = quartic_moduli(coef, out)
    lam = np.abs(np.linalg.eigvals(modes._system_matrices(m1, m2, k, kt, c)))
    assert not ok[-2] and not ok[-1] and np.count_nonzero(~ok) < n // 1000
    np.testing.assert_allclose(out[ok, 1], lam[ok].max(axis=1), rtol=1e-13)
    lo_error = np.abs(out[ok, 0] / lam[ok].min(axis=1) - 1.0)
    assert np.max(lo_error) < 1e-7 and np.median(lo_error) < 1e-14  # 1e-7 only where roots nearly meet
    # through mode_rates, the cases Aberth's method leaves go to LAPACK
    params = np.zeros((n, L.N_PARAMS))
    params[:, L.P_M1], params[:, L.P_M2], params[:, L.P_K], params[:, L.P_KT] = m1, m2, k, kt
    params[:, L.P_A], params[:, L.P_AC], params[:, L.P_CV] = 1.0, 1.0, c
    params[:, L.P_COMP], params[:, L.P_REB] = 1.0, 1.0
    rates = modes.mode_rates(params)
    np.testing.assert_allclose(rates[:, 1], lam.max(axis=1), rtol=1e-13)
    np.testing.assert_allclose(rates[:, 0], lam.min(axis=1), rtol=1e-7)
    assert np.array_equal(rates[~ok, :2], np.c_[lam[~ok].min(axis=1), lam[~ok].max(axis=1)])
