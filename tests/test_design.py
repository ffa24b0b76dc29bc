"""The thesis's design procedure (eqs. 2.13-2.18), the design command and design by simulation."""

from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pytest

import smoothride as sr
from smoothride.design import equations as eq
from smoothride.design.procedure import closed_valve_energy_ratio, design_valve
from smoothride.designer.optimize import OVERSHOOT_TOLERANCE, optimize_design
from smoothride.frequency import sine_steady_state
from smoothride.solvers.packing import damper_force
from smoothride.thesis.presets import thesis_car, thesis_shock
from tests.conftest import INCH, run_cli

LBF = 4.4482216152605


@pytest.fixture(scope="module")
def thesis_design():
    return design_valve(thesis_car(1), thesis_shock(3))


def test_eq_2_14_at_thesis_car():
    """A/Ac = 1/0.0183 = 54.645 (sqrt 7.3922), omega_2 = sqrt(1200/0.3) = 63.246 rad/s.

    By hand, term by term:
      163.9 - 199.6 * 7.3922                                         = -1311.58
      54.645 * (31.76 - 0.08513 * 54.645)                             =  1481.33
      63.246 * (3.69 + 3.897*7.3922 - 0.862*54.645 + 0.002685*2986.1) =  -416.74
      4000 * (-0.1475 + 0.005566*54.645 - 2.181e-5*2986.1)            =   366.10
      1.6e7 * (1.335e-5 - 3.336e-6*7.3922 + 1.442e-7*54.645)          =   -54.9
      sum                                                             =    64.2 rad/s
    close to the thesis car's valve, sqrt(1.0/0.000237) = 65.0 rad/s.
    """
    wn = eq.valve_natural_frequency(1 / 0.0183, math.sqrt(1200 / 0.3))
    assert wn == pytest.approx(64.2, abs=0.1)
    assert eq.valve_natural_frequency(np.array([1 / 0.0183, 1 / 0.0183]), 63.246).shape == (2,)


def test_eq_2_14_floor_is_20_rad_s():
    """Inside the printed ranges (Ac 0.02 in^2, A 0.375 in^2, Kt 600 lb/in, m2 0.55) the
    polynomial gives -11.8 rad/s (at A/Ac = 320 it even gives -550): the 20 rad/s floor applies."""
    raw = eq.valve_frequency_polynomial(0.375 / 0.02, math.sqrt(600 / 0.55))
    assert raw == pytest.approx(-11.8, abs=0.1)
    assert eq.valve_natural_frequency(0.375 / 0.02, math.sqrt(600 / 0.55)) == 20.0


def test_eq_2_14_range_warning_fires_only_outside(thesis_design):
    assert thesis_design.warnings == ()
    with warnings.catch_warnings():
        warnings.simplefilter("error", eq.DesignRangeWarning)
        design_valve(thesis_car(1), thesis_shock(3))  # inside: no warning
    from dataclasses import replace

    stiff = replace(thesis_car(1), tire_rate=3000 * LBF / INCH)
    with pytest.warns(eq.DesignRangeWarning, match="tire_rate"):
        d = design_valve(stiff, thesis_shock(3))
    assert any("tire_rate" in w for w in d.warnings)


def test_eq_2_13_against_symmetric_reference_returns_its_orifice():
    """With the same Cv, Cb, A and R = 1, eq. 2.13 gives back the reference's own orifice."""
    d = design_valve(thesis_car(1), thesis_shock(2))
    assert d.orifice_area / INCH**2 == pytest.approx(0.008, rel=1e-12)


def test_eq_2_13_from_shock3_comes_close_to_shock1():
    """Sized against #3 (R = 0.5, d = 1 in), eq. 2.13 gives 0.01766 in^2: 3.5 % below the
    0.0183 in^2 printed for shock #1."""
    d = design_valve(thesis_car(1), thesis_shock(3))
    assert d.orifice_area / INCH**2 == pytest.approx(0.01766, rel=1e-3)
    assert abs(d.orifice_area / INCH**2 / 0.0183 - 1) < 0.04


def test_eq_2_13_energy_verified_on_a_prescribed_stroke(thesis_design):
    """Drive both dampers with x_rel = d sin(omega_1 t) and integrate F V over a cycle with the
    kernel's own force law: the valve-shut design absorbs the reference's energy (quadrature
    error only, 1e-6)."""
    w, d = thesis_design.body_frequency, thesis_design.amplitude
    t = np.linspace(0.0, 2 * np.pi / w, 20001)
    v = d * w * np.cos(w * t)
    dampers = (thesis_design.orifice, thesis_design.reference)
    energy = [np.trapezoid(damper_force(damper, v) * v, t) for damper in dampers]
    assert energy[0] == pytest.approx(energy[1], rel=1e-6)
    assert closed_valve_energy_ratio(thesis_design) == pytest.approx(1.0, rel=1e-6)


def test_eq_2_13_energy_in_the_quarter_car(thesis_design):
    """In the full quarter car at omega_1 the valve-shut design absorbs 2.7 % more per cycle
    than the reference: eq. 2.13 assumes both see a relative stroke of exactly d, while in the
    car the stroke depends on the damper.  Tolerance 5 % for that reason."""
    car = thesis_car(1)
    shut = sine_steady_state(car.with_damper(thesis_design.orifice), INCH, thesis_design.body_frequency)
    ref = sine_steady_state(car.with_damper(thesis_design.reference), INCH, thesis_design.body_frequency)
    ratio = shut.energy_per_cycle / ref.energy_per_cycle
    assert 1.0 <= ratio < 1.05


def test_design_follows_the_thesis_program_rules(thesis_design):
    d, v = thesis_design, thesis_design.valve
    assert d.max_area == pytest.approx(2.5 * d.orifice_area)
    assert d.design_acceleration == pytest.approx(1200 * 1.0 / 0.3 * INCH)  # 4000 in/s^2
    assert d.max_opening == pytest.approx(d.design_acceleration / d.natural_frequency**2)  # XMAX
    assert v.preload_force == pytest.approx(v.mass * 9.80665, rel=1e-9)  # f_i = M g
    assert v.area_gain == pytest.approx(d.max_area / d.max_opening)
    assert v.natural_frequency == pytest.approx(d.natural_frequency)
    assert v.damping_ratio == pytest.approx(0.25)


def test_physical_travel_sets_the_preload():
    d = design_valve(thesis_car(1), thesis_shock(3), travel=0.3 * INCH)
    # eqs. 2.16-2.17: r_i = (A2 + g)/omega_n^2 - r_max; the valve starts opening at A2 - omega_n^2 r_max
    wn2 = d.natural_frequency**2
    assert d.initial_compression == pytest.approx((d.design_acceleration + 9.80665) / wn2 - 0.3 * INCH)
    threshold = d.valve.threshold_acceleration(1)
    assert threshold == pytest.approx(d.design_acceleration - wn2 * 0.3 * INCH, rel=1e-9)


def test_too_much_travel_fails_eq_2_18():
    with pytest.raises(sr.ParameterError, match=r"eq\. 2\.18"):
        design_valve(thesis_car(1), thesis_shock(3), travel=2 * INCH)


def test_design_valve_spring_instead_of_mass():
    d = design_valve(thesis_car(1), thesis_shock(3), valve_spring_rate=2.0 * LBF / INCH)
    assert d.valve.spring_rate == pytest.approx(2.0 * LBF / INCH)
    assert d.valve.natural_frequency == pytest.approx(d.natural_frequency)


def test_design_beats_conventional_dampers_on_the_step(thesis_design):
    designed = sr.simulate(thesis_design.designed_car, sr.Step(INCH), 1.3).summary()
    shock3 = sr.simulate(thesis_car(3), sr.Step(INCH), 1.3).summary()
    assert designed.max_jerk < shock3.max_jerk and designed.max_acceleration < shock3.max_acceleration
    assert abs(designed.overshoot_percent - shock3.overshoot_percent) < OVERSHOOT_TOLERANCE


def test_optimizer_beats_eq_2_14_and_respects_constraints(thesis_design):
    opt = optimize_design(thesis_design, maxiter=8, popsize=6)
    assert opt.peak_jerk <= opt.baseline_peak_jerk
    car = opt.design.designed_car
    s = sr.simulate(car, sr.Step(INCH), 1.3).summary()
    assert max(abs(s.max_jerk), abs(s.min_jerk)) == pytest.approx(opt.peak_jerk, rel=1e-9)
    assert abs(s.overshoot_percent - opt.reference_overshoot_percent) <= OVERSHOOT_TOLERANCE
    assert opt.energy_ratio >= 1.0
    assert opt.design.valve.preload_force >= opt.design.valve.mass * 9.80665 * (1 - 1e-9)  # eq. 2.18


@pytest.mark.parametrize("travel", [-0.01, 0.0, math.nan])
def test_optimizer_refuses_a_travel_that_is_not_positive(thesis_design, travel):
    with pytest.raises(sr.errors.ParameterError, match="travel"):
        optimize_design(thesis_design, travel=travel, maxiter=1, popsize=2)


def _cli(*args):
    proc = run_cli(*args)
    assert proc.exit_code == 0, proc.stderr
    return proc.stdout


def test_design_report_round_trips_through_simulate(tmp_path):
    """design --out writes a TOML that simulate reads and that reproduces the report's numbers."""
    out = tmp_path / "d"
    _cli("design", "--out", str(out))
    report = json.loads((out / "design.json").read_text())
    assert (out / "report.html").read_text().count("data:image/png;base64") == 3
    sim = json.loads(_cli("simulate", str(out / "design.toml"), "--json"))
    by_name = {d["name"]: d["summary"] for d in sim["dampers"]}
    for row in report["comparison"]:
        if row["input"].startswith("step"):
            s = by_name[row["damper"]]
            assert max(abs(s["max_jerk"]), abs(s["min_jerk"])) == pytest.approx(row["peak_jerk"]["value"], rel=1e-12)
            assert s["overshoot_percent"] == pytest.approx(row["overshoot_percent"]["value"], rel=1e-12)


def test_design_json_lists_every_sheet_entry_with_units_and_source():
    doc = json.loads(_cli("design", "--json", "--units", "ips"))
    assert doc["design"]["fixed orifice area Ac"]["unit"] == "in^2"
    assert doc["design"]["fixed orifice area Ac"]["value"] == pytest.approx(0.01766, rel=1e-3)
    assert doc["design"]["valve natural frequency omega_n"]["source"] == "eq. 2.14"
    dampers = {row["damper"] for row in doc["comparison"]}
    assert dampers == {"inertial valve (designed)", "shock #2", "shock #3"}
    assert doc["optimized"] is None


def test_design_without_arguments_prints_sheet_and_comparison(tmp_path):
    """The README's main job: `smoothride design` on the built-in default, writing nothing."""
    proc = run_cli("design", cwd=tmp_path)
    assert proc.exit_code == 0, proc.stderr
    out = proc.stdout
    assert "fixed orifice area Ac" in out and "eq. 2.13" in out and "eq. 2.18" in out
    assert out.count("shock #2") == 4 and out.count("inertial valve (designed)") == 4
    assert list(tmp_path.iterdir()) == []


def test_design_checks_closed_form_and_too_fast_rule(thesis_design):
    from smoothride.designer.comparison import check_valve

    check = check_valve(thesis_design.designed_car, thesis_design.design_step)
    assert abs(check.closed_form_error_percent) < 1.0  # the closed form's first peak (Appendix C)
    assert not check.too_fast
    fast = design_valve(thesis_car(1), thesis_shock(3), natural_frequency=120.0)
    assert check_valve(fast.designed_car, fast.design_step).too_fast  # Figure 10: 120 rad/s is too fast


@pytest.mark.parametrize("comp, reb", [(1.0, 1.0), (0.5, 1.0), (1.0, 2.0), (0.5, 0.5), (1.0, 0.0)])
def test_eq_2_13_matches_any_reference_asymmetry(comp, reb):
    """Whatever the reference's compression and rebound factors, the valve-shut design absorbs
    its energy per cycle at omega_1 (quadrature of the force law; a rebound-only or scaled
    reference is handled, not just the ratio R)."""
    from dataclasses import replace

    ref = replace(thesis_shock(2), compression_factor=comp, rebound_factor=reb)
    d = design_valve(thesis_car(1), ref)
    assert closed_valve_energy_ratio(d) == pytest.approx(1.0, rel=1e-6)
