"""The damper concepts of issue 16 (linear, semi-active laws, inerters) on the one compiled model.

Each law reduces to the passive damper where it should (to the bit), stays passive on every road,
keeps its energy balance, agrees between the batch and single runs to the bit and between RK4 and
the adaptive reference at RK4's order, matches exact linear solutions (expm), and commands what
its paper says at worked states.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg

import smoothride as sr
from smoothride.dampers import (
    AccelerationDrivenDamper,
    Actuator,
    GroundhookDamper,
    LinearDamper,
    MixedSkyhookADDDamper,
    ParallelInerterDamper,
    SeriesInerterDamper,
    SkyhookDamper,
)
from smoothride.kernel import layout as L
from smoothride.roads.iso8608 import iso8608_road
from smoothride.solvers import adaptive as adaptive_solver
from smoothride.solvers import fixed_step
from smoothride.solvers.packing import car_params
from smoothride.thesis.presets import thesis_car
from smoothride.units import INCH

BASE = thesis_car(1)
M1, M2, K, KT = BASE.sprung_mass, BASE.unsprung_mass, BASE.suspension_rate, BASE.tire_rate
C = 2.0 * 0.3 * math.sqrt(K * M1)  # 30 % of critical body damping [N s/m]
C_MIN, C_MAX = 0.2 * C, 3.0 * C
B = 0.2 * M1  # inertance [kg]


_ACTUATOR = Actuator()  # the default actuator (frozen)


def _laws(c_min=C_MIN, c_max=C_MAX, actuator=_ACTUATOR):
    return {
        "skyhook": SkyhookDamper(c_min, c_max, actuator=actuator),
        "skyhook_continuous": SkyhookDamper(c_min, c_max, sky_coefficient=2.0 * C, actuator=actuator),
        "groundhook": GroundhookDamper(c_min, c_max, actuator=actuator),
        "groundhook_continuous": GroundhookDamper(c_min, c_max, ground_coefficient=C, actuator=actuator),
        "add": AccelerationDrivenDamper(c_min, c_max, actuator=actuator),
        "sh_add": MixedSkyhookADDDamper(c_min, c_max, crossover_frequency=2.0 * math.pi * 1.5, actuator=actuator),
    }


def _run(damper, road, duration, dt, record_every=1, car=BASE):
    """(times, states, outputs) of an RK4 run of ``car`` with ``damper``."""
    from smoothride.kernel.model import outputs

    times, states, modes, p, rt, rz = fixed_step.run(car.with_damper(damper), road, duration, dt, record_every)
    return times, states, outputs(times, states, modes, p, rt, rz), modes


# --------------------------------------------------------------------------- reductions


@pytest.mark.parametrize("law", list(_laws()))
def test_semi_active_with_equal_limits_is_passive_linear(law):
    """c_min = c_max = c: every law commands c in every branch, and the run is the linear
    damper's to the bit (a rate limit too, which never acts)."""
    road = sr.Step(INCH)
    ref = _run(LinearDamper(C), road, 0.3, 2e-4)
    for actuator in (Actuator(), Actuator(bandwidth=5.0, rate_limit=1e3)):
        got = _run(_laws(C, C, actuator)[law], road, 0.3, 2e-4)
        for i in (L.S_X, L.S_VX, L.S_Y, L.S_VY, L.S_E):
            assert np.array_equal(got[1][:, i], ref[1][:, i])
        assert np.array_equal(got[2], ref[2])  # accelerations, jerk, force, tire force
        assert np.all(got[1][:, L.S_COEFF] == C)


def test_parallel_inerter_without_inertance_is_its_damper():
    road = sr.Sine(0.01, 3.0)
    ref = _run(LinearDamper(C), road, 0.5, 2e-4)
    got = _run(ParallelInerterDamper(0.0, C), road, 0.5, 2e-4)
    assert np.array_equal(got[1], ref[1]) and np.array_equal(got[2], ref[2])


def test_series_inerter_tends_to_its_damper_as_inertance_grows():
    """F = c (V - q), q' = F / b: q = O(1 / b), so the run differs from the linear damper's by O(1 / b)."""
    road = sr.Step(INCH)
    ref = _run(LinearDamper(C), road, 0.5, 2e-4)[1][:, L.S_X]
    errors = [np.max(np.abs(_run(SeriesInerterDamper(b, C), road, 0.5, 2e-4)[1][:, L.S_X] - ref)) for b in (1e5, 1e6)]
    assert errors[0] / errors[1] == pytest.approx(10.0, rel=0.05)
    assert errors[1] < 1e-4 * np.max(np.abs(ref))


# --------------------------------------------------------------------------- exact linear solutions


def _state_matrix(kind: str) -> np.ndarray:
    """The linear car's matrix on (x, x', y, y', q, z), built here independently of the solvers."""
    a = np.zeros((6, 6))
    a[0, 1] = a[2, 3] = 1.0
    if kind == "series":  # F = C (y' - x' - q), q' = F / B
        f = np.array([0.0, -C, 0.0, C, -C, 0.0])
        a[1] = (f + K * np.array([-1, 0, 1, 0, 0, 0])) / M1
        a[3] = (KT * np.array([0, 0, -1, 0, 0, 1]) - K * np.array([-1, 0, 1, 0, 0, 0]) - f) / M2
        a[4] = f / B
        return a
    b = B if kind == "parallel" else 0.0
    mass = np.array([[M1 + b, -b], [-b, M2 + b]])
    rhs = np.array([[-K, -C, K, C, 0.0, 0.0], [K, C, -(K + KT), -C, 0.0, KT]])
    a[[1, 3]] = np.linalg.solve(mass, rhs)
    return a


@pytest.mark.parametrize("kind, damper", [("linear", LinearDamper(C)), ("parallel", ParallelInerterDamper(B, C)),
                                          ("series", SeriesInerterDamper(B, C))])
def test_linear_limit_matches_expm(kind, damper):
    """A step under the linear car: RK4 against exp(A t) of the augmented system (z' = 0), its
    error falling at RK4's fourth order."""
    h = INCH
    times = np.linspace(0.0, 0.6, 61)
    a = _state_matrix(kind)
    exact = np.array([(scipy.linalg.expm(a * t) @ np.array([0, 0, 0, 0, 0, h]))[0] for t in times])
    errors = []
    for dt in (2e-3, 1e-3, 5e-4):
        every = round(0.01 / dt)
        x = _run(damper, sr.Step(h), 0.6, dt, every)[1][:, L.S_X]
        errors.append(np.max(np.abs(x - exact)))
    order = np.polyfit(np.log([2e-3, 1e-3, 5e-4]), np.log(errors), 1)[0]
    assert 3.7 < order < 4.3, errors
    assert errors[-1] < 1e-8 * h


def test_parallel_inerter_jerk_is_the_derivative_of_its_acceleration():
    """The analytic jerk (the road's rate enters through the inerter) against central differences."""
    times, _states, out, _ = _run(ParallelInerterDamper(B, C), sr.Sine(0.01, 4.0), 0.5, 1e-4)
    acc, jerk = out[:, L.O_ACC_BODY], out[:, L.O_JERK]
    central = (acc[2:] - acc[:-2]) / (times[2:] - times[:-2])
    assert np.max(np.abs(central - jerk[1:-1])) < 1e-5 * np.max(np.abs(jerk))


# --------------------------------------------------------------------------- passivity and energy


ROADS = {"step": sr.Step(INCH), "bump": sr.SquareBump(INCH, 0.5, 10.0), "sine": sr.Sine(0.01, 2.0),
         "iso": iso8608_road("C", 20.0, 1.0, seed=3)}


@pytest.mark.parametrize("road", list(ROADS))
def test_semi_active_laws_are_passive_on_every_road(road):
    """F V >= 0 at every sample of every law, and c_min <= c <= c_max (the lag keeps c between
    the commands); a rate limit too."""
    laws = {**_laws(), "rate_limited": SkyhookDamper(C_MIN, C_MAX, actuator=Actuator(rate_limit=5e4))}
    for name, damper in laws.items():
        _times, states, out, _ = _run(damper, ROADS[road], 1.0, 2e-4, 5)
        power = out[:, L.O_FORCE] * (states[:, L.S_VY] - states[:, L.S_VX])
        assert np.all(power >= 0.0), name
        c = states[:, L.S_COEFF]
        assert np.all(c >= C_MIN * (1 - 1e-12)) and np.all(c <= C_MAX * (1 + 1e-12)), name


@pytest.mark.parametrize("layout", ["parallel", "series"])
def test_energy_balance_with_the_inerter(layout):
    """kinetic + potential + dissipated + inerter's b v^2 / 2 = the road's work Kt (z - y) z' dt.

    On a sine road (smooth) the road's work is integrated by Simpson's rule over the RK4 samples;
    both errors are fourth order in the step, so the residual must fall ~16x when the step halves
    and be below 1e-9 of the work at the finer step."""
    w, h = 2.0 * math.pi * 3.0, 0.01
    damper = ParallelInerterDamper(B, C) if layout == "parallel" else SeriesInerterDamper(B, C)
    residuals = []
    for dt in (2e-4, 1e-4):
        times, s, out, _ = _run(damper, sr.Sine.from_angular(h, w), 0.6, dt)
        z, zr = out[:, L.O_ROAD], h * w * np.cos(w * times)
        power = KT * (z - s[:, L.S_Y]) * zr
        work = scipy.integrate.simpson(power, x=times)
        v_rel = s[-1, L.S_VY] - s[-1, L.S_VX]
        stored = 0.5 * B * (v_rel if layout == "parallel" else s[-1, L.S_INERTER_VELOCITY]) ** 2
        energy = (0.5 * M1 * s[-1, L.S_VX] ** 2 + 0.5 * M2 * s[-1, L.S_VY] ** 2
                  + 0.5 * K * (s[-1, L.S_Y] - s[-1, L.S_X]) ** 2
                  + 0.5 * KT * (z[-1] - s[-1, L.S_Y]) ** 2 + s[-1, L.S_E] + stored)
        residuals.append(abs(energy - work) / work)
    assert residuals[1] < 1e-9 and residuals[0] / residuals[1] > 10.0, residuals


@pytest.mark.parametrize("damper",
                         [SkyhookDamper(C_MIN, C_MAX), ParallelInerterDamper(B, C), SeriesInerterDamper(B, C)],
                         ids=["semi_active", "parallel", "series"])
def test_response_carries_the_concepts_own_signals_and_closes_the_energy_balance(damper):
    """The response's damping_coefficient (semi-active), inerter_relative_velocity (series) and
    stored_inerter_energy (both inerters), with their SI units; from the response's signals
    alone, kinetic + potential + dissipated + stored = the road's work on a sine road."""
    from smoothride.signals import SIGNAL_UNITS

    w, h = 2.0 * math.pi * 3.0, 0.01
    res = sr.simulate(BASE.with_damper(damper), sr.Sine.from_angular(h, w), 0.6, sr.RK4(dt=1e-4))
    names = {"damping_coefficient": "N*s/m", "inerter_relative_velocity": "m/s", "stored_inerter_energy": "J"}
    expected = {SkyhookDamper: {"damping_coefficient"}, ParallelInerterDamper: {"stored_inerter_energy"},
                SeriesInerterDamper: {"inerter_relative_velocity", "stored_inerter_energy"}}[type(damper)]
    assert {n for n in names if n in res.signals} == expected
    assert all(SIGNAL_UNITS[n] == names[n] for n in expected)
    if isinstance(damper, SkyhookDamper):
        c = res["damping_coefficient"]
        assert np.all((c >= C_MIN) & (c <= C_MAX)) and np.ptp(c) > 0.0
        return
    stored = res["stored_inerter_energy"]
    v = res["relative_velocity"] if isinstance(damper, ParallelInerterDamper) else res["inerter_relative_velocity"]
    assert np.array_equal(stored, 0.5 * B * v**2)
    t, z, y = res.time, res["road_height"], res["wheel_displacement"]
    work = scipy.integrate.simpson(KT * (z - y) * h * w * np.cos(w * t), x=t)
    energy = (0.5 * M1 * res["body_velocity"][-1] ** 2 + 0.5 * M2 * res["wheel_velocity"][-1] ** 2
              + 0.5 * K * res["suspension_travel"][-1] ** 2 + 0.5 * KT * (z[-1] - y[-1]) ** 2
              + res["damper_energy"][-1] + stored[-1])
    assert abs(energy - work) < 1e-9 * work


# --------------------------------------------------------------------------- solvers agree


@pytest.mark.parametrize("road", [sr.Step(INCH), sr.SquareBump(INCH, 0.5, 10.0)])
def test_batch_equals_single_runs_for_every_new_damper(road):
    """Every concept, in one batch with orifice and valve dampers (and a tire that can lift):
    the batch's metrics are the single runs' to the last bit."""
    from dataclasses import replace

    dampers = [LinearDamper(C), ParallelInerterDamper(B, C), SeriesInerterDamper(B, C), *_laws().values(),
               SkyhookDamper(C_MIN, C_MAX, actuator=Actuator(rate_limit=5e4))]
    cars = [BASE.with_damper(d) for d in dampers] + [thesis_car(1), thesis_car(3)]
    for group in (cars, [replace(car, tire_can_lift=True) for car in cars], cars[:3]):
        for car, b in zip(group, sr.simulate_batch(group, road, 0.3), strict=True):
            single = sr.simulate(car, road, 0.3).summary()
            for key, value in single.as_dict().items():
                assert getattr(b, key) == value or (np.isnan(value) and np.isnan(getattr(b, key))), (car.damper, key)


@pytest.mark.parametrize("damper", [
    SkyhookDamper(C_MIN, C_MAX),
    SkyhookDamper(C_MIN, C_MAX, sky_coefficient=2.0 * C),
    GroundhookDamper(C_MIN, C_MAX, ground_coefficient=C),
    SkyhookDamper(C_MIN, C_MAX, actuator=Actuator(rate_limit=5e4)),
], ids=["two_state_skyhook", "continuous_skyhook", "continuous_groundhook", "rate_limited"])
def test_rk4_converges_at_order_four_to_the_adaptive_reference_on_switching_laws(damper):
    """The switches split the step on both solvers: RK4's error against solve_ivp (DOP853,
    rtol 1e-10, switches located by bracketing) falls at fourth order, and the branches agree."""
    car, road, duration = BASE.with_damper(damper), sr.Step(INCH), 0.3
    ref = adaptive_solver.run(car, road, duration, sr.Adaptive(method="DOP853", rtol=1e-10, atol=1e-14, output_dt=2e-3))
    assert np.count_nonzero(np.any(np.diff(ref[2], axis=0) != 0, axis=1)) >= 3  # it does switch
    dts = (1e-3, 5e-4, 2.5e-4)
    errors = []
    for dt in dts:
        times, states, _, _modes = _run(damper, road, duration, dt, round(2e-3 / dt))
        assert np.allclose(times, ref[0], rtol=0, atol=1e-12)
        errors.append(np.max(np.abs(states[:, L.S_X] - ref[1][:, L.S_X])))
    order = np.polyfit(np.log(dts), np.log(errors), 1)[0]
    if damper.__class__ is SkyhookDamper and damper.sky_coefficient is not None:
        # the continuous clipped skyhook is not yet in RK4's asymptotic range at these steps (an
        # observed order of about 3.1: errors 7.4e-7, 9.0e-8, 1.1e-8); see
        # test_continuous_skyhook_reaches_order_four_once_the_step_resolves_its_command
        assert order > 2.8 and errors[-1] < 2e-8, errors
    else:
        assert order > 3.5 and errors[-1] < 1e-9, errors


def test_continuous_skyhook_reaches_order_four_once_the_step_resolves_its_command():
    """Why the continuous clipped skyhook converges at about order 3 at steps of 1e-3 to 2.5e-4 s.

    Not an event left untreated: every kink of its command (the clip at c_max, the passive
    quadrant's edge at c_min) and its jump where V changes sign are located events.  The cause
    is the command itself, c_cmd = c_sky x' / (x' - y') = -c_sky x' / V: its pole at V = 0 lies
    only |V_b| = c_sky |x'| / c_max beyond the clip, and the law enters its follow branch right
    after each V crossing (c_min -> c_max at V = 0, then c_max -> follow at |V| = |V_b|).  There
    the command, and with the actuator lag the solution, vary on the time scale |V_b / V'|,
    about 0.5 ms on this step response (|V_b| = 0.042 m/s, V' = -87 m/s^2 at t = 47.6 ms): the
    k-th derivative grows like (V' / V_b)^k, and the first RK4 piece after the switch, as long
    as whatever remains of its step (0.36 ms at both dt = 1e-3 and 5e-4, 0.11 ms at 2.5e-4 and
    1.25e-4), carries an error far above the asymptotic one: hence the irregular ratios.  Once
    the step resolves that scale the error falls at fourth order: measured 1.78e-9, 1.14e-10,
    7.8e-12 at dt = 1.25e-4, 6.25e-5, 3.125e-5 (fitted order 3.92).  The rule's default step for
    this car is 1.67e-4 s (1/300 of the actuator's period)."""
    damper = SkyhookDamper(C_MIN, C_MAX, sky_coefficient=2.0 * C)
    car, road, duration = BASE.with_damper(damper), sr.Step(INCH), 0.3
    ref = adaptive_solver.run(car, road, duration, sr.Adaptive(method="DOP853", rtol=1e-10, atol=1e-14, output_dt=2e-3))
    dts = (1.25e-4, 6.25e-5, 3.125e-5)
    errors = [np.max(np.abs(_run(damper, road, duration, dt, round(2e-3 / dt))[1][:, L.S_X] - ref[1][:, L.S_X]))
              for dt in dts]
    order = np.polyfit(np.log(dts), np.log(errors), 1)[0]
    assert order >= 3.8 and errors[-1] < 2e-11, errors


# --------------------------------------------------------------------------- sliding modes (ADD, SH-ADD)


ADD_LAWS = {"add": AccelerationDrivenDamper(C_MIN, C_MAX),
            "sh_add": MixedSkyhookADDDamper(C_MIN, C_MAX, crossover_frequency=2.0 * math.pi * 1.5),
            "add_rate_limited": AccelerationDrivenDamper(C_MIN, C_MAX, actuator=Actuator(rate_limit=5e4))}


def _iso_on_the_grid():
    """An ISO 8608 class C road sampled every 2^-8 s (0.05 m at 12.8 m/s), its samples put exactly
    on that grid, so that its kinks fall on the steps' ends for steps of 2^-8 s and below."""
    road = iso8608_road("C", 12.8, 1.0, seed=3)
    return sr.SampledProfile(np.arange(road.heights.size) * 2.0**-8, road.heights)


def _surface(states, out, law):
    """s = x'' + mu x' of the acceleration-driven law ``law`` (mu = 0 for ADD, alpha for SH-ADD)."""
    mu = law.crossover_frequency if isinstance(law, MixedSkyhookADDDamper) else 0.0
    return out[:, L.O_ACC_BODY] + mu * states[:, L.S_VX]


@pytest.mark.parametrize("damper", [SkyhookDamper(C_MIN, C_MAX), AccelerationDrivenDamper(C_MIN, C_MAX)],
                         ids=["two_state_skyhook", "add"])
def test_rk4_converges_to_the_adaptive_reference_on_the_iso_road(damper):
    """On 1 s of the ISO road (kinks on the steps' ends), RK4 and solve_ivp (DOP853, rtol 1e-10)
    take the same branch path and RK4's error falls at fourth order.  The reference watches the
    zeros of each factor of the law's switching function (x' and V for skyhook, x'' and V for
    ADD: :func:`smoothride.solvers.adaptive.law_factors`); with the sign of their product alone
    it missed ADD's c_max phases shorter than one of its steps (V turning positive, then x'' 0.9 ms
    later, at t = 0.5237 s) and RK4 stayed 2.1e-4 m from it at every step.  Measured at 2^-11,
    2^-12, 2^-13 s: skyhook 5.5e-10, 3.4e-11, 2.2e-12 (order 4.0); ADD 9.0e-9, 2.1e-10, 1.5e-11
    (order 4.6)."""
    road, duration = _iso_on_the_grid(), 1.0
    ref = adaptive_solver.run(BASE.with_damper(damper), road, duration,
                              sr.Adaptive(method="DOP853", rtol=1e-10, atol=1e-14, output_dt=2.0**-8))
    assert np.count_nonzero(np.any(np.diff(ref[2], axis=0) != 0, axis=1)) >= 20  # it does switch
    dts = (2.0**-11, 2.0**-12, 2.0**-13)
    errors = []
    for dt in dts:
        times, states, _, _modes = _run(damper, road, duration, dt, round(2.0**-8 / dt))
        assert np.allclose(times, ref[0], rtol=0, atol=1e-12)
        errors.append(np.max(np.abs(states[:, L.S_X] - ref[1][:, L.S_X])))
    order = np.polyfit(np.log(dts), np.log(errors), 1)[0]
    assert order > 3.5 and errors[-1] < 1e-10, errors


@pytest.mark.parametrize("road", ["step", "bump", "iso"])
@pytest.mark.parametrize("law", list(ADD_LAWS))
def test_add_laws_slide_on_their_surface_with_both_solvers(law, road):
    """ADD's surface x'' = 0 (SH-ADD's x'' = -alpha x') attracts from both sides: Filippov's
    sliding mode, not a chatter of switches.  Both solvers run through every road, the damper
    stays passive and within c_min..c_max, and while it slides the surface function stays zero
    to the step's truncation error on the RK4 samples (below 1e-6 of the largest body
    acceleration at dt = 2e-4 s; 4e-8 of it on the step road)."""
    damper = ADD_LAWS[law]
    roads = {"step": sr.Step(INCH), "bump": sr.SquareBump(INCH, 0.5, 10.0), "iso": _iso_on_the_grid()}
    duration = 1.0 if road == "iso" else 0.3
    _times, states, out, modes = _run(damper, roads[road], duration, 2e-4)
    power = out[:, L.O_FORCE] * (states[:, L.S_VY] - states[:, L.S_VX])
    assert np.all(power >= 0.0)
    c = states[:, L.S_COEFF]
    assert np.all(c >= C_MIN * (1 - 1e-12)) and np.all(c <= C_MAX * (1 + 1e-12))
    sliding = modes[:, 0] == L.SA_SLIDE
    scale = np.max(np.abs(out[:, L.O_ACC_BODY]))
    assert np.all(np.abs(_surface(states, out, damper)[sliding]) < 1e-6 * scale)
    ref = adaptive_solver.run(BASE.with_damper(damper), roads[road], duration,
                              sr.Adaptive(method="DOP853", rtol=1e-10, atol=1e-14, output_dt=2e-3))
    assert np.all(np.isfinite(ref[1]))
    if road == "iso":
        assert np.count_nonzero(sliding) > 0 and np.any(ref[2][:, 0] == L.SA_SLIDE)


@pytest.mark.parametrize("law, lowest", [("add", 3.7), ("sh_add", 3.0)])
def test_rk4_converges_to_the_adaptive_reference_through_slides(law, lowest):
    """A step response that enters and leaves the sliding mode: RK4's error against solve_ivp
    (DOP853, rtol 1e-10, the slide's entry and exit located as events) at steps 2^-10, 2^-11,
    2^-12 s.  Measured: ADD 5.8e-8, 2.3e-9, 2.2e-10 (fitted order 4.0); SH-ADD 2.3e-9, 1.5e-10,
    2.7e-11 (fitted order 3.2: the last error is near what the reference resolves)."""
    damper = ADD_LAWS[law]
    car, road, duration, every = BASE.with_damper(damper), sr.Step(INCH), 0.3125, 2.0**-8
    reference = sr.Adaptive(method="DOP853", rtol=1e-10, atol=1e-14, output_dt=every)
    ref = adaptive_solver.run(car, road, duration, reference)
    assert np.any(ref[2][:, 0] == L.SA_SLIDE)
    dts = (2.0**-10, 2.0**-11, 2.0**-12)
    errors = []
    for dt in dts:
        times, states, _, _modes = _run(damper, road, duration, dt, round(every / dt))
        assert np.allclose(times, ref[0], rtol=0, atol=1e-12)
        errors.append(np.max(np.abs(states[:, L.S_X] - ref[1][:, L.S_X])))
    order = np.polyfit(np.log(dts), np.log(errors), 1)[0]
    assert order > lowest and errors[-1] < 5e-10, errors


def test_batch_equals_single_runs_while_sliding():
    """The acceleration-driven laws on the ISO road (many slides), in one batch with a valve
    damper: the batch's metrics are the single runs' to the last bit."""
    road = _iso_on_the_grid()
    cars = [BASE.with_damper(d) for d in ADD_LAWS.values()] + [thesis_car(1)]
    for car, b in zip(cars, sr.simulate_batch(cars, road, 1.0), strict=True):
        single = sr.simulate(car, road, 1.0).summary()
        for key, value in single.as_dict().items():
            assert getattr(b, key) == value or (np.isnan(value) and np.isnan(getattr(b, key))), (car.damper, key)


# --------------------------------------------------------------------------- the papers' statements


def _commanded(damper, x, vx, y, vy, c):
    from smoothride.kernel.concepts import command
    from smoothride.kernel.switches import commanded

    p = car_params(BASE.with_damper(damper))
    branch, _ = commanded(x, vx, y, vy, c, p, 0, 1)
    return branch, command(branch, vx, vy, vy - vx, p, 0, 1)


def _state_with_body_acceleration(acc, vx, vy, c):
    """(x, y) whose body acceleration is ``acc`` at velocities vx, vy and coefficient c (eq. 2.1)."""
    return 0.0, (M1 * acc - c * (vy - vx)) / K


def test_skyhook_is_karnopps_statement():
    """Karnopp et al. (1974): the damper is on (c_max) where x1' (x1' - x2') > 0, x1 the body and
    x2 the wheel.  Body up at 0.1 m/s, wheel down at 0.2 m/s: 0.1 x 0.3 > 0, on; the body down
    instead: off (c_min).  The continuous law there: c_sky x1' / (x1' - x2') = c_sky / 3."""
    two_state = SkyhookDamper(300.0, 4000.0)
    assert _commanded(two_state, 0.0, 0.1, 0.0, -0.2, 300.0) == (L.SA_MAX, 4000.0)
    assert _commanded(two_state, 0.0, -0.1, 0.0, -0.2, 300.0) == (L.SA_MIN, 300.0)
    continuous = SkyhookDamper(300.0, 4000.0, sky_coefficient=3000.0)
    branch, c = _commanded(continuous, 0.0, 0.1, 0.0, -0.2, 300.0)
    assert branch == L.SA_FOLLOW and c == pytest.approx(1000.0, rel=1e-14)
    assert _commanded(continuous, 0.0, 0.3, 0.0, 0.29, 300.0)[0] == L.SA_MAX  # c_sky 0.3 / 0.01 > c_max
    assert _commanded(continuous, 0.0, 0.001, 0.0, -0.2, 300.0) == (L.SA_MIN, 300.0)  # below c_min


@pytest.mark.parametrize("acc, vx, vy, expected", [
    (2.0, 0.1, -0.2, L.SA_MAX),   # z'' (z' - t') = 2 x 0.3 > 0
    (-2.0, 0.1, -0.2, L.SA_MIN),  # -2 x 0.3 < 0
    (-2.0, -0.1, 0.2, L.SA_MAX),  # -2 x (-0.3) > 0
    (2.0, -0.1, 0.2, L.SA_MIN),
])
def test_add_is_the_papers_statement(acc, vx, vy, expected):
    """Savaresi et al. (2005): c = c_max if z'' (z' - t') > 0, else c_min (z body, t wheel), at a
    state whose body acceleration (with the actual coefficient 1000 N s/m) is ``acc``."""
    add = AccelerationDrivenDamper(300.0, 4000.0)
    x, y = _state_with_body_acceleration(acc, vx, vy, 1000.0)
    assert _commanded(add, x, vx, y, vy, 1000.0)[0] == expected


def test_sh_add_is_skyhook_below_alpha_and_add_above():
    """Savaresi & Spelta (2007): the skyhook condition where z''^2 <= alpha^2 z'^2, ADD's above.
    Body up at 0.1 m/s decelerating at 0.5 m/s^2, wheel down at 0.2 m/s: skyhook says c_max,
    ADD says c_min; with alpha = 10 rad/s (0.5^2 <= 10^2 0.1^2) skyhook rules, with 1 rad/s ADD."""
    x, y = _state_with_body_acceleration(-0.5, 0.1, -0.2, 1000.0)
    assert _commanded(MixedSkyhookADDDamper(300.0, 4000.0, 10.0), x, 0.1, y, -0.2, 1000.0)[0] == L.SA_MAX
    assert _commanded(MixedSkyhookADDDamper(300.0, 4000.0, 1.0), x, 0.1, y, -0.2, 1000.0)[0] == L.SA_MIN


def test_the_skyhook_run_holds_karnopps_branch_at_every_sample():
    """Along a run, every sample's branch is Karnopp's condition at that sample (away from the
    switching surface, where the sample may lie on either side of a located switch).  (ADD has no
    such test: its surface x'' = 0 attracts from both sides, see the report of issue 16.)"""
    _times, states, _out, modes = _run(SkyhookDamper(C_MIN, C_MAX), ROADS["iso"], 1.0, 2e-4)
    condition = states[:, L.S_VX] * (states[:, L.S_VX] - states[:, L.S_VY])
    clear = np.abs(condition) > 1e-6
    assert np.array_equal(modes[clear, 0] == L.SA_MAX, condition[clear] > 0.0)


# --------------------------------------------------------------------------- configuration


def test_every_type_loads_from_toml(tmp_path):
    from smoothride.config import load_config

    path = tmp_path / "car.toml"
    path.write_text("""
[dampers.linear]
type = "passive_linear"
coefficient = "1500 N*s/m"
[dampers.sky]
type = "skyhook"
min_coefficient = "300 N*s/m"
max_coefficient = "4000 N*s/m"
sky_coefficient = "3000 N*s/m"
actuator_bandwidth = "10 Hz"
rate_limit = "1e5 N*s/m/s"
[dampers.ground]
type = "groundhook"
min_coefficient = "300 N*s/m"
max_coefficient = "4000 N*s/m"
[dampers.add]
type = "add"
min_coefficient = "300 N*s/m"
max_coefficient = "4000 N*s/m"
[dampers.mixed]
type = "sh_add"
min_coefficient = "300 N*s/m"
max_coefficient = "4000 N*s/m"
crossover_frequency = "1.5 Hz"
[dampers.parallel]
type = "inerter_parallel"
inertance = "100 kg"
damping = "1500 N*s/m"
[dampers.series]
type = "inerter_series"
inertance = "100 kg"
damping = "1500 N*s/m"
""")
    _, dampers = load_config(path)
    assert dampers["linear"] == LinearDamper(1500.0)
    sky = dampers["sky"]
    assert (sky.min_coefficient, sky.max_coefficient, sky.sky_coefficient) == (300.0, 4000.0, 3000.0)
    assert sky.actuator.bandwidth == pytest.approx(10.0, rel=1e-14) and sky.actuator.rate_limit == 1e5
    assert dampers["ground"] == GroundhookDamper(300.0, 4000.0)
    assert dampers["add"] == AccelerationDrivenDamper(300.0, 4000.0)
    assert dampers["mixed"].crossover_frequency == pytest.approx(2.0 * math.pi * 1.5)
    assert dampers["parallel"] == ParallelInerterDamper(100.0, 1500.0)
    assert dampers["series"] == SeriesInerterDamper(100.0, 1500.0)
