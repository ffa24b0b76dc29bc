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
