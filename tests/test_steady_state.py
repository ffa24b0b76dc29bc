"""The sine steady state by a convergence test (issue 15, section 1)."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from smoothride.dampers import LinearDamper, SkyhookDamper
from smoothride.frequency import NotConvergedWarning, sine_steady_state
from smoothride.frequency.transmissibility import closed_form
from smoothride.roads import Sine
from smoothride.simulation import simulate
from smoothride.solvers import RK4
from smoothride.thesis.presets import thesis_car
from smoothride.units import INCH


@pytest.fixture(scope="module")
def linear_car():
    return thesis_car(3).with_damper(LinearDamper(1266.6))


@pytest.mark.parametrize("omega", [3.0, 5.77, 40.0])
def test_linear_car_matches_the_closed_form_steady_amplitude(linear_car, omega):
    """Amplitude and peaks of x, x'', x''' on the last converged cycle equal |H(j omega)| d to 1e-4."""
    r = sine_steady_state(linear_car, INCH, omega)
    h = closed_form(linear_car, omega / (2 * math.pi))
    x = abs(h["body_acceleration"]) / omega**2 * INCH
    assert r.converged and r.relative_change < 1e-4 and r.cycles >= 12
    assert r.displacement_amplitude == pytest.approx(x, rel=1e-4)
    assert r.max_displacement == pytest.approx(x, rel=1e-4)
    assert r.max_acceleration == pytest.approx(abs(h["body_acceleration"]) * INCH, rel=1e-4)
    assert r.max_jerk == pytest.approx(abs(h["body_jerk"]) * INCH, rel=1e-4)
    assert abs(r.mean_displacement) < 1e-4 * x
    assert abs(r.gain("tire_load")) == pytest.approx(abs(h["tire_load"]), rel=1e-4)


def test_cycles_resumed_from_the_last_state_are_one_continuous_run(linear_car):
    """The routine continues cycle by cycle from the kernel's last state: its measured cycle is
    the last cycle of one run from rest of the same length and step."""
    r = sine_steady_state(thesis_car(1), INCH, 40.0)
    period = 2 * math.pi / 40.0
    whole = simulate(thesis_car(1), Sine.from_angular(INCH, 40.0), r.cycles * period, RK4(dt=r.step))
    n = r.last_cycle.time.size
    for name in ("body_displacement", "body_jerk", "valve_opening"):
        np.testing.assert_allclose(r.last_cycle[name], whole[name][-n:], rtol=0, atol=1e-9 * np.ptp(whole[name]))


def test_non_convergence_is_reported():
    with pytest.warns(NotConvergedWarning, match="did not reach a steady state in 12 cycles"):
        r = sine_steady_state(thesis_car(1), INCH, 60.0, max_cycles=12)
    assert not r.converged and r.cycles == 12 and r.relative_change > 1e-4


def test_a_switching_semi_active_damper_converges_too():
    """Its actuator restarts at c_min in the kernel, so it is rerun from rest: still converged."""
    car = thesis_car(3).with_damper(SkyhookDamper(300.0, 3000.0))
    with warnings.catch_warnings():
        warnings.simplefilter("error", NotConvergedWarning)
        r = sine_steady_state(car, 0.01, 20.0)
    assert r.converged and r.energy_per_cycle > 0.0


def test_the_body_sinks_by_the_valve_rectifying_the_damper_force():
    """Shock #1 at 60 rad/s: the body rides inches below static equilibrium.  Over a steady
    cycle m1 x'' averages zero, so eq. 2.1 gives k (mean x - mean y) = mean F, and the tire
    holds mean y at the road's 0: the sink is the mean damper force over k, nonzero because the
    valve opens in compression only.  Locked shut (the symmetric orifice alone) it vanishes."""
    from smoothride.reproduce.chapter2 import sink_explanation

    s = sink_explanation(60.0)
    assert s["valve"] < -4.0 * INCH
    assert s["force"] < 0.0
    assert s["force_over_k"] == pytest.approx(s["valve"], rel=1e-3)
    assert abs(s["wheel"]) < 1e-3 * abs(s["valve"])
    assert abs(s["locked"]) < 1e-4 * abs(s["valve"])
