"""Design by full simulation (beyond the thesis): optimise the valve on the nonlinear model.

The thesis fitted eq. 2.14 because full simulation was too slow.  Here differential evolution
searches omega_n, Av_max/Ac and Ac (and, with a travel limit, r_max) with every candidate
simulated by the batch kernel, to minimise the peak body jerk on the design step subject to

- the reference damper's step overshoot, +/- 1.5 % (the thesis's criterion of Figure 9);
- no less energy absorbed than the reference over six cycles of a sine at omega_1, amplitude d
  (stability and control).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from smoothride.batch import run_fields
from smoothride.design import equations as eq
from smoothride.design.procedure import ValveDesign
from smoothride.design.sizing import sized_valve, travel_sizing
from smoothride.roads import Sine, Step
from smoothride.simulation import simulate_batch
from smoothride.validation import positive
from smoothride.vehicles import QuarterCar

#: overshoot tolerance of the thesis's Figure 9 study [%]
OVERSHOOT_TOLERANCE = 1.5
_SINE_CYCLES = 6
_STEP_DURATION = 1.3


@dataclass(frozen=True)
class OptimizedDesign:
    """The optimum found, beside the eq. 2.13/2.14 design it started from.

    Attributes
    ----------
    design : ValveDesign
        The optimised design (its ``sources`` say "optimised").
    peak_jerk, baseline_peak_jerk : float
        Peak |jerk| on the design step of the optimum and of the equation design [m/s^3].
    overshoot_percent, reference_overshoot_percent : float
        Step overshoot of the optimum and of the reference damper [%].
    energy_ratio : float
        Energy absorbed over the omega_1 sine runs, optimum over reference [-] (>= 1 required).
    evaluations : int
        Full simulations of candidates (each: the step and the sine run).
    elapsed : float
        Wall time of the optimisation [s].
    """

    design: ValveDesign
    peak_jerk: float
    baseline_peak_jerk: float
    overshoot_percent: float
    reference_overshoot_percent: float
    energy_ratio: float
    evaluations: int
    elapsed: float

    @property
    def jerk_reduction_percent(self) -> float:
        """How much less peak jerk than the equation design [%]."""
        return (1.0 - self.peak_jerk / self.baseline_peak_jerk) * 100.0


def _candidate_values(base: ValveDesign, xs: np.ndarray, travel: float | None):
    """omega_n, Ac, Av_max/Ac and r_max of the candidates ``xs`` (one column each: omega_n,
    Av_max/Ac, Ac / Ac_2.13[, r_max as a fraction of the travel allowed]) [rad/s, m^2, -, m]."""
    wn, ratio, scale = xs[0], xs[1], xs[2]
    ac = base.orifice_area * scale
    needed = eq.required_travel(base.design_acceleration, wn)
    limit = needed if travel is None else np.minimum(travel, needed)
    r_max = limit * xs[3] if xs.shape[0] > 3 else limit
    return wn, ac, ratio, r_max


def _candidate(base: ValveDesign, x: np.ndarray, travel: float | None) -> ValveDesign:
    """The design for parameters x = (omega_n, Av_max/Ac, Ac / Ac_2.13[, r_max fraction])."""
    wn, ac, ratio, r_max = (float(v) for v in _candidate_values(base, np.asarray(x, dtype=float), travel))
    r_max_t = float(eq.spring_deflection(base.design_acceleration, wn, base.car.gravity))
    r_i = float(eq.initial_compression(r_max_t, r_max))
    v = base.valve
    valve = sized_valve(wn, design_acceleration=base.design_acceleration, max_area=ratio * ac, mass=v.mass,
                        damping_ratio=v.damping_ratio, travel=r_max, gravity=base.car.gravity,
                        flow_coefficient=v.flow_coefficient, flow_coefficient_rebound=v.flow_coefficient_rebound)
    sources = dict(base.sources, orifice_area="optimised", area_ratio="optimised", natural_frequency="optimised",
                   max_opening="optimised" if len(x) > 3 else base.sources["max_opening"])
    return replace(base, orifice_area=ac, area_ratio=ratio, max_area=ratio * ac, natural_frequency=wn,
                   spring_deflection=r_max_t, max_opening=r_max, initial_compression=r_i, valve=valve,
                   sources=sources)


def _candidate_fields(base: ValveDesign, xs: np.ndarray, travel: float | None) -> dict:
    """The fields of the candidates ``xs`` that differ from ``base.designed_car``'s, as columns for
    :func:`~smoothride.batch.run_fields`: each candidate's damper is :func:`_candidate`'s,
    to the bit (sized by :func:`~smoothride.design.sizing.travel_sizing`, as :func:`sized_valve`
    sizes it)."""
    wn, ac, ratio, r_max = _candidate_values(base, xs, travel)
    v = base.valve
    spring_rate, damping, _, preload = travel_sizing(wn, design_acceleration=base.design_acceleration, mass=v.mass,
                                                     damping_ratio=v.damping_ratio, travel=r_max,
                                                     gravity=base.car.gravity)
    return {"orifice": {"orifice_area": ac},
            "valve": {"spring_rate": spring_rate, "damping": damping, "max_area": ratio * ac, "max_opening": r_max,
                      "preload_force": preload}}


def _peak(summary) -> float:
    return max(abs(summary.max_jerk), abs(summary.min_jerk))


def optimize_design(base: ValveDesign, *, travel: float | None = None, seed: int = 0, maxiter: int = 25,
                    popsize: int = 10, progress: Callable[[float], None] | None = None) -> OptimizedDesign:
    """Minimise peak step jerk over omega_n, Av_max/Ac, Ac (and r_max if ``travel`` is given).

    Parameters
    ----------
    base : ValveDesign
        The equation design; it seeds the search and is the yardstick.
    travel : float or None
        Physical valve travel limit [m]; when given, r_max is optimised within it.
    seed : int
        Seed of the differential evolution (results are reproducible).
    maxiter, popsize : int
        Differential-evolution settings.
    progress : callable or None
        Called with the share of the work done [-] after each generation (generations over
        ``maxiter``; the search may converge before the last) and with 1.0 at the end.

    Returns
    -------
    OptimizedDesign
        The least-jerk design that keeps the reference's overshoot and energy, beside ``base``
        (``base`` itself when no candidate was feasible).
    """
    from scipy.optimize import differential_evolution

    start = time.perf_counter()
    if travel is not None:  # checked here: the candidates' columns are not (sized_valve checked each car)
        travel = positive("travel", travel, "m")
    car: QuarterCar = base.car
    reference_car = car.with_damper(base.reference)
    step = Step(base.design_step)
    sine = Sine.from_angular(base.amplitude, base.body_frequency)
    sine_time = _SINE_CYCLES * 2 * math.pi / base.body_frequency
    ref_step = simulate_batch([reference_car], step, _STEP_DURATION)[0]
    ref_energy = simulate_batch([reference_car], sine, sine_time)[0].damper_energy
    designed = base.designed_car
    base_step = simulate_batch([designed], step, _STEP_DURATION)[0]
    counter = {"n": 0}
    seen: list[tuple[float, np.ndarray, float, float, float]] = []

    def evaluate(xs: np.ndarray) -> np.ndarray:
        # the candidates as columns of the designed car: no car or summary object each
        fields = _candidate_fields(base, xs, travel)
        steps = run_fields(designed, step, _STEP_DURATION, **fields, metrics=("max_jerk", "min_jerk",
                                                                               "overshoot_percent"))
        energies = run_fields(designed, sine, sine_time, **fields, metrics=("damper_energy",))["damper_energy"]
        peaks = np.maximum(np.abs(steps["max_jerk"]), np.abs(steps["min_jerk"]))
        counter["n"] += xs.shape[1]
        out = np.empty(xs.shape[1])
        for i in range(xs.shape[1]):
            peak, overshoot, energy = float(peaks[i]), float(steps["overshoot_percent"][i]), float(energies[i])
            jerk = peak / _peak(base_step)
            miss = max(0.0, abs(overshoot - ref_step.overshoot_percent) - OVERSHOOT_TOLERANCE)
            short = max(0.0, 1.0 - energy / ref_energy)
            out[i] = jerk + 10.0 * miss + 100.0 * short
            if miss == 0.0 and short == 0.0:
                seen.append((peak, xs[:, i].copy(), overshoot, energy / ref_energy, out[i]))
        return out

    bounds = [(eq.MIN_VALVE_FREQUENCY, 200.0), (0.5, 6.0), (0.5, 1.5)]
    x0 = [base.natural_frequency, base.area_ratio, 1.0]
    if travel is not None:
        bounds.append((0.2, 1.0))
        x0.append(1.0)
    x_start = np.clip(x0, [b[0] for b in bounds], [b[1] for b in bounds])
    generations = {"n": 0}

    def generation(x, convergence=None) -> None:  # scipy's (xk, convergence) form: every version >= 1.11
        generations["n"] += 1
        if progress is not None:
            progress(min(1.0, generations["n"] / maxiter))

    differential_evolution(evaluate, bounds, x0=x_start, seed=seed, maxiter=maxiter, popsize=popsize,
                           vectorized=True, updating="deferred", polish=False, tol=1e-3, callback=generation)
    if progress is not None:
        progress(1.0)
    if not seen:  # nothing feasible found: return the equation design itself
        seen.append((_peak(base_step), np.asarray(x0, dtype=float), base_step.overshoot_percent, math.nan, math.inf))
    jerk, x, overshoot, energy_ratio, _ = min(seen, key=lambda item: item[0])
    return OptimizedDesign(
        design=_candidate(base, x, travel),
        peak_jerk=jerk,
        baseline_peak_jerk=_peak(base_step),
        overshoot_percent=overshoot,
        reference_overshoot_percent=ref_step.overshoot_percent,
        energy_ratio=energy_ratio,
        evaluations=counter["n"],
        elapsed=time.perf_counter() - start,
    )
