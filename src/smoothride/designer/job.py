"""``smoothride design`` as one library call: the design, its optimisation, its comparison and checks."""

from __future__ import annotations

from dataclasses import dataclass

from smoothride.cars import design_inputs
from smoothride.design.laws import law_options
from smoothride.design.procedure import ValveDesign, design_valve
from smoothride.designer.comparison import CaseResult, ValveCheck, check_valve, compare
from smoothride.designer.optimize import OVERSHOOT_TOLERANCE, OptimizedDesign, optimize_design
from smoothride.vehicles import QuarterCar


@dataclass(frozen=True)
class DesignStudy:
    """A valve design with everything ``smoothride design`` reports about it.

    Attributes
    ----------
    design : ValveDesign
        The equation design.
    optimized : OptimizedDesign or None
        The design by full simulation, when asked for.
    cars : dict of str to QuarterCar
        The designed car(s) and the conventional cars compared with them.
    results : list of CaseResult
        Every car on the design step, the lab ramp and two sines.
    check : ValveCheck
        The closed-form and too-fast checks on the design step.
    warnings : tuple of str
        The design's own (eq. 2.14 ranges, the frequency floor) and what the comparison found
        against the reference: an overshoot outside its band, more peak jerk.
    """

    design: ValveDesign
    optimized: OptimizedDesign | None
    cars: dict[str, QuarterCar]
    results: list[CaseResult]
    check: ValveCheck
    warnings: tuple[str, ...] = ()


def comparison_warnings(results: list[CaseResult], designed: str, reference: str) -> list[str]:
    """Where the design ``designed`` does worse than ``reference`` in ``results``: its overshoot on
    the design step outside the reference's band (+/- :data:`~smoothride.designer.optimize.OVERSHOOT_TOLERANCE`
    percentage points), and every input on which it transmits more peak jerk.

    Parameters
    ----------
    results : list of CaseResult
        The comparison (:func:`smoothride.designer.comparison.compare`).
    designed, reference : str
        The names of the designed car and of the reference car in ``results``.

    Returns
    -------
    list of str
        The warnings, empty when the design keeps the reference's overshoot and cuts peak jerk everywhere.
    """
    by = {(r.damper, r.case): r for r in results}
    out = []
    for (name, case), r in by.items():
        if name != designed or (reference, case) not in by:
            continue
        ref = by[(reference, case)]
        if r.peak_jerk > ref.peak_jerk:
            out.append(f"on the {case} the design transmits more peak jerk than {reference}: "
                       f"{r.peak_jerk:.4g} against {ref.peak_jerk:.4g} m/s^3")
    step = next(iter(by.values())).case if results else None
    if step is not None and (designed, step) in by and (reference, step) in by:
        o, ro = by[(designed, step)].overshoot_percent, by[(reference, step)].overshoot_percent
        if abs(o - ro) > OVERSHOOT_TOLERANCE:
            out.insert(0, f"the design's overshoot on the {step} is {o:.1f} %, outside {reference}'s "
                          f"{ro:.1f} +/- {OVERSHOOT_TOLERANCE:g} %")
    return out


def design_study(vehicle=None, reference=None, *, law: str = "eq2.14", law_file=None, optimize: bool = False,
                 seed: int = 0, **design_options) -> DesignStudy:
    """Design a valve for ``vehicle`` against ``reference``, optionally optimise it, and compare.

    Parameters
    ----------
    vehicle, reference : path or None
        TOML files (see :func:`smoothride.cars.design_inputs`); default the thesis's car and shock #3.
    law : {"eq2.14", "fitted"}
        Valve frequency from eq. 2.14, or from its refit to the thesis study (``law_file``, or the
        built-in coefficients): :func:`smoothride.design.laws.law_options`.
    law_file : path or None
        JSON coefficients of a fitted law.
    optimize : bool
        Also optimise omega_n, Av_max/Ac, Ac (and r_max with a ``travel``) by full simulation.
    seed : int
        Seed of the optimiser.
    **design_options
        Passed to :func:`smoothride.design.procedure.design_valve` (SI: ``design_step`` [m],
        ``amplitude`` [m], ``area_ratio`` [-], ``travel`` [m], ``valve_mass`` [kg],
        ``valve_spring_rate`` [N/m], ``damping_ratio`` [-]).

    Returns
    -------
    DesignStudy
        The design, its optimisation (or ``None``), the cars, their comparison and the checks.
    """
    car, ref, others = design_inputs(vehicle, reference)
    design_options.update(law_options(law, law_file))
    d = design_valve(car, ref, **design_options)
    optimized = optimize_design(d, travel=design_options.get("travel"), seed=seed) if optimize else None
    cars = {"inertial valve (designed)": d.designed_car}
    if optimized is not None:
        cars["inertial valve (optimised)"] = optimized.design.designed_car
    cars.update(others)
    results = compare(cars, d.design_step, d.amplitude)
    reference = next(name for name, c in others.items() if c is car)
    found = comparison_warnings(results, "inertial valve (designed)", reference)
    return DesignStudy(d, optimized, cars, results, check_valve(d.designed_car, d.design_step),
                       (*d.warnings, *found))
