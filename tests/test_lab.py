"""The lab rig of Chapter III and its Tables 1-2 (library level; the report is issue 4)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

import smoothride as sr
from smoothride.dampers import InertialValveDamper
from smoothride.thesis import lab
from smoothride.thesis.data import RAMP_TESTS
from tests.conftest import INCH


@pytest.mark.parametrize("holes, area_in2", [(24, 0.095), (18, 0.0713)])
def test_lab_orifice_areas_match_chapter_iii(holes, area_in2):
    d = lab.conventional_damper(holes, "10W")
    assert d.orifice_area / INCH**2 == pytest.approx(area_in2, rel=0.002)
    assert d.piston_area / INCH**2 == pytest.approx(1.72)
    assert d.coulomb_friction == pytest.approx(4.4482216, rel=1e-6)


def test_lab_viscous_slope_follows_eq_3_1():
    """Cv m = 0.92 x 32 A^2 mu L / (D^2 Ac) (eq. 2.3 with eq. 3.1's correction), in lb s/in."""
    d = lab.conventional_damper(18, "10W")
    a, mu, dia, n = 1.72, 7.94e-6, 0.071, 18
    ac = n * math.pi * dia**2 / 4
    expected = 0.92 * 32 * a**2 * mu * 7 * dia / (dia**2 * ac)
    assert d.viscous_coefficient * d.orifice_ratio / (4.4482216152605 / INCH) == pytest.approx(expected, rel=1e-9)


def test_locked_valve_equals_conventional_lab_damper():
    """A valve whose preload it can never overcome leaves exactly the conventional damper."""
    conv = lab.conventional_damper(18, "10W")
    working = lab.inertial_damper(18, "10W")
    locked = InertialValveDamper(conv, replace(working.valve, preload_force=1e6))
    road = sr.Ramp(1.0 * INCH, 15.4 * INCH)
    a = sr.simulate(lab.rig(conv), road, 0.6)
    b = sr.simulate(lab.rig(locked), road, 0.6)
    assert np.all(b["valve_opening"] == 0.0)
    np.testing.assert_array_equal(a["body_jerk"], b["body_jerk"])


def test_every_table_row_simulates():
    results = lab.reproduce_ramp_tables()
    assert len(results) == len(RAMP_TESTS) == 20
    for r in results:
        assert all(math.isfinite(v) for v in r.simulated.values())
        assert 0.0 < r.simulated["overshoot_percent"] < 100.0


def test_headline_of_the_printed_rows():
    """Table 2's 18-hole SAE 10W pair gives 31.3 % less jerk and 15.6 % less acceleration: not
    exactly the text's "29 per cent" and "19 per cent" (perhaps from the other filter's runs)."""
    h = lab.headline(lab.reproduce_ramp_tables([r for r in RAMP_TESTS if r.table == 2]))
    assert h["measured_jerk_reduction"] == pytest.approx(31.34, abs=0.01)
    assert h["measured_acceleration_reduction"] == pytest.approx(15.61, abs=0.01)


@pytest.mark.parametrize("inertial", [False, True], ids=["conventional", "inertial"])
def test_the_rigs_overdamped_wheel_hop_takes_a_fifth_of_the_steps_at_the_adaptive_references_accuracy(inertial):
    """The regularised friction (1 lb over 0.01 in/s) overdamps the rig's wheel hop: a real mode of
    765 rad/s, which the step rule resolves at 60 steps per 2 pi / |lambda| (modes.REAL_MODE_STEPS)
    where an oscillating mode takes 300: a fifth of the steps.  The 1-inch lab ramp then agrees with
    a tight adaptive reference (rtol 1e-10) within 1e-4 in peak jerk, peak acceleration and overshoot
    (over all 22 rows of Tables 1-2 the worst is 6.5e-5; the thesis rule's own error in shock #1's
    peak jerk is 4.2e-4, bench/bench_quarter_car.py)."""
    from smoothride.solvers import modes
    from smoothride.solvers.packing import car_params

    car = lab.rig(lab.inertial_damper(24, "10W") if inertial else lab.conventional_damper(24, "10W"))
    rates = modes.mode_rates(car_params(car)[None])[0]
    assert rates[1] == pytest.approx(765.0, rel=1e-3)  # the wheel hop, real: friction's slope F_c / v_c
    dt = sr.RK4().step_for(car)
    assert dt == pytest.approx(2.0 * math.pi / rates[1] / modes.REAL_MODE_STEPS, rel=1e-12)
    assert modes.REAL_MODE_STEPS * 5 == modes.STEPS_PER_PERIOD
    road = sr.Ramp(INCH, 15.4 * INCH)
    fixed = sr.simulate(car, road, 1.5).summary()
    tight = sr.simulate(car, road, 1.5, sr.Adaptive(rtol=1e-10, atol=1e-12)).summary()
    for name in ("peak_jerk", "peak_acceleration", "overshoot_percent"):
        assert getattr(fixed, name) == pytest.approx(getattr(tight, name), rel=1e-4), name
