"""What a design does: the designed damper against conventional ones on the thesis's inputs.

The inputs are the design step, the lab's ramp (15.4 in/s, Chapter III) to the same height,
and sines at the body frequency omega_1 and above the thesis's 18 rad/s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from smoothride.frequency import sine_steady_state
from smoothride.roads import Ramp, Step
from smoothride.simulation import simulate
from smoothride.units import INCH
from smoothride.vehicles import QuarterCar

#: the lab's ramp rise velocity, "approximately 15.4 in/sec" (Chapter III) [m/s]
LAB_RAMP_VELOCITY = 15.4 * INCH
#: a forcing frequency above the 18 rad/s where the thesis found the valve starts to pay [rad/s]
HIGH_FREQUENCY = 25.0
#: duration of the step and ramp runs, as the thesis's program (1.3 s) [s]
TRANSIENT_DURATION = 1.3


@dataclass(frozen=True)
class CaseResult:
    """One damper on one input: peak |jerk|, peak |acceleration|, overshoot and energy.

    Attributes
    ----------
    damper : str
        The car's label.
    case : str
        The input's label (:func:`cases`).
    peak_jerk : float
        Largest |x'''| of the body [m/s^3].
    peak_acceleration : float
        Largest |x''| of the body [m/s^2].
    overshoot_percent : float
        Overshoot of the body over the road's final height [%]; NaN for the sines.
    energy : float
        Damper energy over the run (step, ramp) or per cycle (sine) [J].
    """

    damper: str
    case: str
    peak_jerk: float  # [m/s^3], largest |x'''|
    peak_acceleration: float  # [m/s^2], largest |x''|
    overshoot_percent: float  # [%], NaN for sines
    energy: float  # [J]: over the run (step, ramp) or per cycle (sine)

    UNITS: ClassVar[dict[str, str]] = {
        "peak_jerk": "m/s^3", "peak_acceleration": "m/s^2", "overshoot_percent": "%", "energy": "J"}


def cases(design_step: float, body_frequency: float) -> list[tuple[str, object]]:
    """The comparison inputs: (label, road or sine angular frequency).

    Parameters
    ----------
    design_step : float
        Step height s_t of the design [m].
    body_frequency : float
        omega_1 = sqrt(k/m1) [rad/s].

    Returns
    -------
    list of (str, object)
        (label, road) for the step and the lab ramp, (label, angular frequency [rad/s]) for the
        sines at omega_1 and at :data:`HIGH_FREQUENCY`.
    """
    return [
        (f"step {design_step / INCH:.3g} in", Step(design_step)),
        (f"ramp {design_step / INCH:.3g} in at 15.4 in/s", Ramp(design_step, LAB_RAMP_VELOCITY)),
        (f"sine at omega_1 = {body_frequency:.3g} rad/s", body_frequency),
        (f"sine at {HIGH_FREQUENCY:g} rad/s", HIGH_FREQUENCY),
    ]


def compare(cars: dict[str, QuarterCar], design_step: float, amplitude: float) -> list[CaseResult]:
    """Run every car on every comparison input.

    Parameters
    ----------
    cars : dict of str to QuarterCar
        The cars to compare, by label.
    design_step : float
        Step height s_t of the design [m].
    amplitude : float
        Amplitude d of the sines [m].

    Returns
    -------
    list of CaseResult
        One per input and car, input by input.
    """
    out = []
    body_frequency = next(iter(cars.values())).body_frequency
    for label, road in cases(design_step, body_frequency):
        for name, car in cars.items():
            if isinstance(road, float):
                r = sine_steady_state(car, amplitude, road)
                out.append(CaseResult(name, label, r.max_jerk, r.max_acceleration, math.nan, r.energy_per_cycle))
            else:
                s = simulate(car, road, TRANSIENT_DURATION).summary()
                out.append(CaseResult(name, label, max(abs(s.max_jerk), abs(s.min_jerk)),
                                      max(abs(s.max_acceleration), abs(s.min_acceleration)),
                                      s.overshoot_percent, s.damper_energy))
    return out


#: the closed form's window after the step, "approximately 0.035 seconds" (Chapter II) [s]
CLOSED_FORM_WINDOW = 0.035


@dataclass(frozen=True)
class ValveCheck:
    """The designed valve against the thesis's closed form and its too-fast rule.

    Attributes
    ----------
    simulated_first_peak, closed_form_first_peak : float
        First jerk peak after the design step, full simulation and Appendix C [m/s^3].
    closed_form_error_percent : float
        Closed form over simulation, minus one [%].
    too_fast : bool
        The thesis's rule on the full simulation: jerk does not turn negative after the first
        peak and stay so for half its width.
    """

    simulated_first_peak: float
    closed_form_first_peak: float
    closed_form_error_percent: float
    too_fast: bool


def check_valve(car: QuarterCar, design_step: float) -> ValveCheck:
    """Closed form (Appendix C) and too-fast rule for ``car``'s inertial valve on the design step.

    Parameters
    ----------
    car : QuarterCar
        A car with an inertial-valve damper.
    design_step : float
        Step height s_t [m].

    Returns
    -------
    ValveCheck
        The first jerk peaks simulated and in closed form, their difference and whether the
        valve is too fast.
    """
    import numpy as np

    from smoothride.design.closed_form import closed_form_step, first_jerk_peak, valve_too_fast
    from smoothride.solvers import RK4

    res = simulate(car, Step(design_step), 0.15, RK4(dt=1e-5))
    window = res.time <= CLOSED_FORM_WINDOW
    simulated = first_jerk_peak(res.time[window], res["body_jerk"][window]).value
    closed = first_jerk_peak(res.time[window], closed_form_step(car, design_step, res.time[window]).body_jerk).value
    return ValveCheck(
        simulated_first_peak=simulated,
        closed_form_first_peak=closed,
        closed_form_error_percent=(closed / simulated - 1.0) * 100.0,
        too_fast=bool(valve_too_fast(res.time, np.asarray(res["body_jerk"]))),
    )
