"""The thesis's design procedure ("Design Procedure Summary", Chapter II) as one function.

``design_valve(car, reference)`` takes a vehicle and the conventional damper the new one must
match in damping, and returns a :class:`ValveDesign`: every parameter with the equation it came
from, the range warnings of eq. 2.14, and the :class:`InertialValveDamper` it describes.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np

from smoothride.dampers import InertialValveDamper, OrificeDamper, Valve
from smoothride.design import equations as eq
from smoothride.design.sizing import sized_valve
from smoothride.errors import ParameterError
from smoothride.solvers.packing import damper_force
from smoothride.units import INCH
from smoothride.validation import in_range, positive
from smoothride.vehicles import QuarterCar


@dataclass(frozen=True)
class ValveDesign:
    """A complete inertial-valve damper design (SI), with where each number came from.

    Attributes
    ----------
    car : QuarterCar
        The vehicle, with the reference damper.
    reference : OrificeDamper
        The conventional damper matched in energy absorbed per cycle (eq. 2.13).
    amplitude : float
        Input amplitude d of eq. 2.13 [m].
    body_frequency, wheel_frequency : float
        omega_1 = sqrt(k/m1), omega_2 = sqrt(Kt/m2) [rad/s].
    orifice_area : float
        Fixed orifice area Ac, eq. 2.13 [m^2].
    area_ratio : float
        Av_max / Ac [-] (2.5, Figure 9).
    max_area : float
        Av_max [m^2].
    polynomial_frequency : float
        omega_n from eq. 2.14 before the 20 rad/s floor [rad/s].
    natural_frequency : float
        The valve natural frequency used [rad/s].
    design_step : float
        Step height s_t that fully opens the valve [m].
    design_acceleration : float
        A2, eq. 2.15 [m/s^2].
    spring_deflection : float
        r_max_t, eq. 2.16 [m].
    max_opening : float
        r_max, the valve travel [m].
    initial_compression : float
        r_i, eq. 2.17 [m].
    valve : Valve
        Mass, spring, damping (zeta), preload f_i = K r_i, areas.
    warnings : tuple of str
        Eq. 2.14 range warnings, and notes on choices made.
    sources : dict
        Parameter name to the equation or rule it came from.
    """

    car: QuarterCar
    reference: OrificeDamper
    amplitude: float
    body_frequency: float
    wheel_frequency: float
    orifice_area: float
    area_ratio: float
    max_area: float
    polynomial_frequency: float
    natural_frequency: float
    design_step: float
    design_acceleration: float
    spring_deflection: float
    max_opening: float
    initial_compression: float
    valve: Valve
    warnings: tuple[str, ...] = ()
    sources: dict = field(default_factory=dict)

    @property
    def orifice(self) -> OrificeDamper:
        """The fixed part of the designed damper (symmetric, the reference's Cv and Cb)."""
        ref = self.reference
        return OrificeDamper(
            piston_area=ref.piston_area,
            orifice_area=self.orifice_area,
            viscous_coefficient=ref.viscous_coefficient,
            bernoulli_coefficient=ref.bernoulli_coefficient,
            coulomb_friction=ref.coulomb_friction,
            friction_velocity=ref.friction_velocity,
            blowoff=ref.blowoff,
        )

    @property
    def damper(self) -> InertialValveDamper:
        """The designed inertial-valve damper."""
        return InertialValveDamper(orifice=self.orifice, valve=self.valve)

    @property
    def designed_car(self) -> QuarterCar:
        """The vehicle fitted with the designed damper."""
        return self.car.with_damper(self.damper)

    def rows(self) -> list[tuple[str, float, str, str]]:
        """(parameter, SI value, SI unit, source) for the design sheet.

        Returns
        -------
        list of (str, float, str, str)
            (parameter, SI value [in the SI unit that follows], SI unit, source: the equation or
        "chosen").
        """
        v = self.valve
        if v.preload_force is None:  # the valve's weight balanced (Valve's default)
            preload, preload_source = v.mass * self.car.gravity, "f_i = M g"
        else:
            preload, preload_source = v.preload_force, "f_i = K r_i"
        return [
            ("body natural frequency omega_1", self.body_frequency, "rad/s", "sqrt(k/m1)"),
            ("wheel frequency omega_2", self.wheel_frequency, "rad/s", "sqrt(Kt/m2)"),
            ("input amplitude d", self.amplitude, "m", "chosen"),
            ("fixed orifice area Ac", self.orifice_area, "m^2", self.sources["orifice_area"]),
            ("area ratio Av_max/Ac", self.area_ratio, "", self.sources["area_ratio"]),
            ("max variable area Av_max", self.max_area, "m^2", "Av_max = ratio x Ac"),
            ("omega_n from the polynomial", self.polynomial_frequency, "rad/s", "eq. 2.14"),
            ("valve natural frequency omega_n", self.natural_frequency, "rad/s", self.sources["natural_frequency"]),
            ("design step s_t", self.design_step, "m", "chosen"),
            ("design acceleration A2", self.design_acceleration, "m/s^2", "eq. 2.15"),
            ("spring deflection r_max_t", self.spring_deflection, "m", "eq. 2.16"),
            ("valve travel r_max", self.max_opening, "m", self.sources["max_opening"]),
            ("initial compression r_i", self.initial_compression, "m", "eq. 2.17, checked by eq. 2.18"),
            ("valve mass M", v.mass, "kg", self.sources["mass"]),
            ("valve spring rate K", v.spring_rate, "N/m", "K = M omega_n^2"),
            ("valve damping C", v.damping, "N*s/m", f"C = 2 zeta M omega_n, zeta = {v.damping_ratio:.3g}"),
            ("valve preload f_i", preload, "N", preload_source),
            ("area gain P", v.area_gain, "m^2/m", "P = Av_max / r_max (eq. 2.7)"),
            ("flow force coefficient f_v", v.flow_coefficient, "N*s^2/m^2", self.sources["flow_coefficient"]),
        ]


def design_valve(
    car: QuarterCar,
    reference: OrificeDamper,
    *,
    design_step: float = INCH,
    amplitude: float = INCH,
    area_ratio: float = eq.AREA_RATIO,
    travel: float | None = None,
    valve_mass: float | None = None,
    valve_spring_rate: float | None = None,
    damping_ratio: float = eq.VALVE_DAMPING_RATIO,
    flow_coefficient: float = eq.VALVE_FLOW_COEFFICIENT,
    natural_frequency: float | None = None,
    frequency_law=None,
    law_name: str = "",
) -> ValveDesign:
    """Design an inertial-valve damper for ``car`` by the thesis's procedure (Chapter II).

    Steps: Ac from eq. 2.13 against ``reference``; Av_max = ``area_ratio`` x Ac; omega_n from
    eq. 2.14 (floored at 20 rad/s) unless given; A2 (eq. 2.15) for ``design_step``; the travel
    r_max (``travel``, or A2/omega_n^2 as the thesis's program takes it, which makes f_i = M g);
    r_i (eqs. 2.16-2.17) checked by eq. 2.18; the valve's mass (or spring) and damping.

    Parameters
    ----------
    car : QuarterCar
        The vehicle (its damper is ignored).
    reference : OrificeDamper
        The conventional damper to match; its ``compression_factor / rebound_factor`` is R.
    design_step : float
        Step height s_t that should just open the valve fully [m] (eq. 2.15).
    amplitude : float
        Input amplitude d of eq. 2.13 [m].
    area_ratio : float
        Av_max / Ac [-].
    travel : float or None
        Physically possible valve travel r_max [m]; ``None`` takes the needed A2/omega_n^2.
    valve_mass, valve_spring_rate : float or None
        Valve mass M [kg] or spring rate K [N/m]: give at most one; the other follows from
        omega_n.  Default: the thesis's valve mass.
    damping_ratio : float
        Valve damping ratio zeta [-] (0.25: "25 per cent of critical damping").
    flow_coefficient : float
        f_v of eq. 2.8 [N s^2/m^2].
    natural_frequency : float or None
        Override eq. 2.14 [rad/s].
    frequency_law : callable or None
        ``law(A/Ac, omega_2) -> omega_n`` [rad/s] used instead of eq. 2.14 (e.g. the refit of
        :func:`smoothride.design.laws.fitted_law`); ``law_name`` says where it came from.
    law_name : str
        Where ``frequency_law`` came from, for the design sheet's sources.

    Returns
    -------
    ValveDesign
        The design: every parameter, the equation it came from, the cars and the warnings.

    Raises
    ------
    ParameterError
        When an input is invalid, or the valve would hang open at rest (eq. 2.18).
    """
    if not isinstance(reference, OrificeDamper):
        raise ParameterError(f"reference must be a conventional OrificeDamper, got {type(reference).__name__}")
    d = positive("amplitude", amplitude, "m")
    s_t = positive("design_step", design_step, "m")
    ratio = positive("area_ratio", area_ratio, "-")
    zeta = in_range("damping_ratio", damping_ratio, "-", 0.0, eq.MAX_DAMPING_RATIO)
    if valve_mass is not None and valve_spring_rate is not None:
        raise ParameterError("give at most one of valve_mass, valve_spring_rate")
    sources: dict[str, str] = {}
    notes: list[str] = []

    w1 = car.body_frequency
    w2 = car.wheel_frequency
    cv_ref, cb_ref, r_comp = _reference_law(reference)
    ac = float(
        eq.fixed_orifice_area(
            reference.piston_area, reference.viscous_coefficient, reference.bernoulli_coefficient,
            cv_ref, cb_ref, reference.orifice_ratio, r_comp, w1, d,
        )
    )
    sources["orifice_area"] = f"eq. 2.13 (reference R = {r_comp:.3g})"
    sources["area_ratio"] = "Figure 9 (2.5)" if ratio == eq.AREA_RATIO else "chosen"
    av_max = float(eq.max_variable_area(ac, ratio))

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", eq.DesignRangeWarning)
        range_notes = eq.eq_2_14_range_warnings(ac, reference.piston_area, car.tire_rate, car.unsprung_mass)
    for w in caught:
        warnings.warn(w.message, eq.DesignRangeWarning, stacklevel=2)
    notes.extend(range_notes)
    poly = float(eq.valve_frequency_polynomial(reference.piston_area / ac, w2))
    if natural_frequency is None and frequency_law is not None:
        wn = positive("natural_frequency", float(np.asarray(frequency_law(reference.piston_area / ac, w2))), "rad/s")
        sources["natural_frequency"] = law_name or "fitted law"
    elif natural_frequency is None:
        wn = float(eq.valve_natural_frequency(reference.piston_area / ac, w2))
        sources["natural_frequency"] = "eq. 2.14" + (" (raised to the 20 rad/s floor)" if poly < wn else "")
        if poly < wn:
            notes.append(f"eq. 2.14 gives {poly:.3g} rad/s, below the 20 rad/s floor: 20 rad/s used")
    else:
        wn = positive("natural_frequency", natural_frequency, "rad/s")
        sources["natural_frequency"] = "chosen"

    a2 = float(eq.design_step_acceleration(car.tire_rate, car.unsprung_mass, s_t))
    r_max_t = float(eq.spring_deflection(a2, wn, car.gravity))
    needed = float(eq.required_travel(a2, wn))
    if travel is None:
        r_max = needed
        sources["max_opening"] = "A2/omega_n^2 (the travel needed; f_i = M g, Appendix F)"
    else:
        r_max = positive("travel", travel, "m")
        sources["max_opening"] = "chosen (physically possible travel)"
    r_i = float(eq.initial_compression(r_max_t, r_max))
    eq.check_closed_at_rest(r_i, wn, car.gravity)

    if valve_spring_rate is not None:
        k = positive("valve_spring_rate", valve_spring_rate, "N/m")
        mass = k / wn**2
        sources["mass"] = "M = K / omega_n^2 (spring chosen)"
    else:
        mass = eq.VALVE_MASS if valve_mass is None else positive("valve_mass", valve_mass, "kg")
        sources["mass"] = "the thesis's valve, 0.000237 lb s^2/in" if valve_mass is None else "chosen"
    sources["flow_coefficient"] = (
        "the thesis's 0.00001 lb s^2/in^2" if flow_coefficient == eq.VALVE_FLOW_COEFFICIENT else "chosen"
    )
    valve = sized_valve(wn, design_acceleration=a2, max_area=av_max, mass=mass, damping_ratio=zeta, travel=r_max,
                        gravity=car.gravity, flow_coefficient=flow_coefficient)
    return ValveDesign(
        car=car,
        reference=reference,
        amplitude=d,
        body_frequency=w1,
        wheel_frequency=w2,
        orifice_area=ac,
        area_ratio=ratio,
        max_area=av_max,
        polynomial_frequency=poly,
        natural_frequency=wn,
        design_step=s_t,
        design_acceleration=a2,
        spring_deflection=r_max_t,
        max_opening=r_max,
        initial_compression=r_i,
        valve=valve,
        warnings=tuple(notes),
        sources=sources,
    )


#: what :func:`retune_valve` holds fixed while omega_n changes
VALVE_CONVENTIONS = ("mass", "spring")


def retune_valve(car: QuarterCar, natural_frequency: float, *, area_ratio: float | None = None,
                 damping_ratio: float | None = None, design_step: float = INCH,
                 keep: Literal["mass", "spring"] = "mass") -> QuarterCar:
    """``car`` with its valve re-tuned to ``natural_frequency`` (Appendix F's sizing).

    ``keep="mass"``: the valve keeps its mass M and K = M omega_n^2.  ``keep="spring"``: the
    valve keeps its spring rate K and M = K/omega_n^2, as the thesis's program varies omega_n
    (through its spring constant KK, Appendix F); with the valve's f_v kept, f_v/M then grows
    with omega_n^2 as the program's flow term does.  Either way C = 2 zeta M omega_n (zeta kept
    unless given), Av_max = ``area_ratio`` x Ac (the present ratio unless given), r_max =
    A2/omega_n^2 for ``design_step`` (eqs. 2.15-2.17 with f_i = M g) and a weight-balanced
    preload; at the valve's present omega_n both conventions give the present valve.

    Parameters
    ----------
    car : QuarterCar
        A car with an inertial-valve damper.
    natural_frequency : float
        The new omega_n [rad/s].
    area_ratio : float or None
        Av_max / Ac [-]; ``None`` keeps the present ratio.
    damping_ratio : float or None
        zeta [-]; ``None`` keeps the present one.
    design_step : float
        Step height s_t for A2 (eq. 2.15) [m].
    keep : {"mass", "spring"}
        What the valve keeps while omega_n changes: its mass M (the default) or its spring
        rate K (the thesis's program).

    Returns
    -------
    QuarterCar
        ``car`` with the re-tuned valve.

    Raises
    ------
    ParameterError
        For a car without an inertial valve, a non-positive frequency, or an unknown ``keep``.
    """
    damper = car.damper
    if not isinstance(damper, InertialValveDamper):
        raise ParameterError("retune_valve needs a car with an inertial-valve damper")
    if keep not in VALVE_CONVENTIONS:
        raise ParameterError(f"keep = {keep!r} must be one of {', '.join(map(repr, VALVE_CONVENTIONS))}")
    wn = positive("natural_frequency", natural_frequency, "rad/s")
    v, ac = damper.valve, damper.orifice.orifice_area
    mass = v.mass if keep == "mass" else v.spring_rate / wn**2
    zeta = v.damping_ratio if damping_ratio is None else damping_ratio
    ratio = v.max_area / ac if area_ratio is None else area_ratio
    a2 = eq.design_step_acceleration(car.tire_rate, car.unsprung_mass, design_step)
    valve = sized_valve(wn, design_acceleration=a2, max_area=ratio * ac, mass=mass, damping_ratio=zeta,
                        gravity=car.gravity, flow_coefficient=v.flow_coefficient,
                        flow_coefficient_rebound=v.flow_coefficient_rebound)
    return car.with_damper(replace(damper, valve=valve))


def _reference_law(reference: OrificeDamper) -> tuple[float, float, float]:
    """(Cv, Cb, R) of eq. 2.13 for ``reference``: its stronger direction as the full law and R the
    weaker over the stronger (the energy per cycle is the mean of the two halves either way)."""
    comp, reb = reference.compression_factor, reference.rebound_factor
    base = max(comp, reb)
    if base <= 0.0:
        raise ParameterError("reference damper has no damping (compression_factor = rebound_factor = 0)")
    return reference.viscous_coefficient * base, reference.bernoulli_coefficient * base, min(comp, reb) / base


def closed_valve_energy_ratio(design: ValveDesign, samples: int = 20001) -> float:
    """Energy per cycle of x_rel = d sin(omega_1 t) absorbed by the designed damper with its
    valve shut over that of the reference, integrated (trapezoid) from the force law itself, so
    it checks eq. 2.13 independently (1 when eq. 2.13 holds).

    Parameters
    ----------
    design : ValveDesign
        The design to check.
    samples : int
        Points of the trapezoid rule over one cycle.

    Returns
    -------
    float
        Energy of the designed damper, valve shut, over that of the reference [-].
    """
    w, d = design.body_frequency, design.amplitude
    t = np.linspace(0.0, 2.0 * math.pi / w, samples)
    v = d * w * np.cos(w * t)
    new, ref = (np.trapezoid(damper_force(damper, v) * v, t) for damper in (design.orifice, design.reference))
    return float(new / ref)
