"""The thesis's parameter sets, kept in their original inch-pound-second units.

Each value is written as printed, with the page or section it comes from, and converted to SI
once through pint.  ``thesis_car(shock)`` gives the medium car of Chapter II with shock #1
(inertial valve), #2 (conventional, symmetric) or #3 (conventional, compression halved).

Choices where the text is open (docs/thesis-notes.md, 'Valve damping', 'Valve travel',
'Valve flow force' and 'Shock #3'):

- Valve damping: zeta = 0.25 ("25 per cent of critical", Chapter II; the printed
  C = 0.077 lb s/in would be zeta ~ 2.5).  With M = 0.000237 lb s^2/in this is C ~ 0.0077.
- Valve travel as the program of Appendix F sizes it: r_max = A2 / omega_n^2 with
  A2 = Kt s_t / m2 for the design step s_t = 1 in (eqs. 2.15-2.17 with f_i = M g), and
  P = Av_max / r_max.
- Flow force f_v = 0.00001 lb s^2/in^2 in both directions (the text); ``program_flow=True``
  gives the program's f_v/M = 4 omega_n^2/62500 in compression and 200 times that in rebound.
- Shock #3's "reduction in damping of one half in the compression direction" is read as the
  orifice force halved for V > 0 (R = 0.5 of eq. 2.13), not m halved.
"""

from __future__ import annotations

import math
from typing import Literal, overload

from smoothride.dampers import InertialValveDamper, OrificeDamper
from smoothride.design.equations import AREA_RATIO, VALVE_MASS, design_step_acceleration
from smoothride.design.sizing import sized_valve
from smoothride.errors import ParameterError
from smoothride.units import quantity
from smoothride.vehicles import QuarterCar

#: Medium car, one corner: Chapter II, "Step Input" (values from the thesis's Reference 7)
MEDIUM_CAR_IPS = {
    "sprung_mass": "3.0 lbf*s^2/in",  # m1
    "unsprung_mass": "0.3 lbf*s^2/in",  # m2
    "suspension_rate": "100 lbf/in",  # k
    "tire_rate": "1200 lbf/in",  # Kt
}

#: Damper constants common to shocks #1-#3: Chapter II, "Step Input"
DAMPER_IPS = {
    "piston_area": "1.0 in^2",  # A
    "viscous_coefficient": "0.1 lbf*s/in",  # Cv
    "bernoulli_coefficient": "0.0001 lbf*s^2/in^2",  # Cb
}

#: Fixed orifice areas of shocks #1, #2, #3: Chapter II, "Step Input"
ORIFICE_AREA_IPS = {1: "0.0183 in^2", 2: "0.008 in^2", 3: "0.014 in^2"}

#: Inertial valve of shock #1: Chapter II, "Step Input" (Mg = f_i)
#: (its mass M = 0.000237 lb s^2/in and f_v = 0.00001 lb s^2/in^2 are the design equations' constants,
#: :data:`smoothride.design.equations.VALVE_MASS` and ``VALVE_FLOW_COEFFICIENT``)
VALVE_IPS = {
    "max_area": "0.0458 in^2",  # Av_max (= 2.5 Ac)
    "spring_rate": "1.0 lbf/in",  # K
}

#: Design step that fully opens the valve (eq. 2.15, and XMAX of the Appendix F program)
DESIGN_STEP_IPS = "1.0 in"
#: Compression force factor of shock #3 (Chapter II, "Step Input")
SHOCK3_COMPRESSION_FACTOR = 0.5

SHOCKS = (1, 2, 3)


def _si(table: dict[str, str], units: dict[str, str]) -> dict[str, float]:
    return {k: quantity(v, units[k], k) for k, v in table.items()}


def _thesis_orifice(orifice_area: float, compression_factor: float = 1.0) -> OrificeDamper:
    """An orifice damper with the constants common to shocks #1-#3 (:data:`DAMPER_IPS`), SI."""
    common = _si(DAMPER_IPS, _SI_UNITS)
    return OrificeDamper(piston_area=common["piston_area"], orifice_area=orifice_area,
                         viscous_coefficient=common["viscous_coefficient"],
                         bernoulli_coefficient=common["bernoulli_coefficient"], compression_factor=compression_factor)


def _medium_car(damper: OrificeDamper | InertialValveDamper) -> QuarterCar:
    """The thesis's medium car (:data:`MEDIUM_CAR_IPS`) with ``damper``, SI."""
    car = _si(MEDIUM_CAR_IPS, _SI_UNITS)
    return QuarterCar(sprung_mass=car["sprung_mass"], unsprung_mass=car["unsprung_mass"],
                      suspension_rate=car["suspension_rate"], tire_rate=car["tire_rate"], damper=damper)


_SI_UNITS = {
    "sprung_mass": "kg",
    "unsprung_mass": "kg",
    "suspension_rate": "N/m",
    "tire_rate": "N/m",
    "piston_area": "m^2",
    "viscous_coefficient": "N*s/m",
    "bernoulli_coefficient": "N*s^2/m^2",
    "max_area": "m^2",
    "spring_rate": "N/m",
}


@overload
def thesis_shock(number: Literal[1], *, program_flow: bool = False) -> InertialValveDamper: ...
@overload
def thesis_shock(number: Literal[2, 3], *, program_flow: bool = False) -> OrificeDamper: ...
@overload
def thesis_shock(number: int, *, program_flow: bool = False) -> OrificeDamper | InertialValveDamper: ...
def thesis_shock(number: int, *, program_flow: bool = False) -> OrificeDamper | InertialValveDamper:
    """Shock absorber #1, #2 or #3 of Figures 5-6, SI.

    Parameters
    ----------
    number : int
        1 (the inertial valve), 2 or 3 (conventional; #3 with R = 0.5).
    program_flow : bool
        Shock #1's valve with the flow-force coefficients of the thesis's program (Appendix F,
        JPC) instead of Chapter II's f_v.

    Returns
    -------
    OrificeDamper or InertialValveDamper
        The shock, SI.
    """
    if number not in SHOCKS:
        raise ParameterError(f"shock = {number!r} must be 1, 2 or 3")
    area = quantity(ORIFICE_AREA_IPS[number], "m^2", "orifice_area")
    factor = SHOCK3_COMPRESSION_FACTOR if number == 3 else 1.0
    orifice = _thesis_orifice(area, compression_factor=factor)
    if number != 1:
        return orifice
    car = _si(MEDIUM_CAR_IPS, _SI_UNITS)
    v = _si(VALVE_IPS, _SI_UNITS)
    wn = math.sqrt(v["spring_rate"] / VALVE_MASS)
    a2 = design_step_acceleration(car["tire_rate"], car["unsprung_mass"], quantity(DESIGN_STEP_IPS, "m"))
    flow = {}
    if program_flow:
        fv_over_m = 4.0 * wn**2 / 62500.0 / quantity("1 in", "m")  # JPC of Appendix F [1/in] -> [1/m]
        flow = {"flow_coefficient": fv_over_m * VALVE_MASS, "flow_coefficient_rebound": 200.0 * fv_over_m * VALVE_MASS}
    valve = sized_valve(wn, design_acceleration=a2, max_area=v["max_area"], **flow)
    return InertialValveDamper(orifice=orifice, valve=valve)


def thesis_car(shock: int = 1, **options) -> QuarterCar:
    """The thesis's medium car (one corner) with shock ``shock``; ``options`` go to the shock.

    Parameters
    ----------
    shock : int
        1, 2 or 3 (:func:`thesis_shock`).
    **options
        Passed to :func:`thesis_shock` (``program_flow``).

    Returns
    -------
    QuarterCar
        The car, SI.
    """
    return _medium_car(thesis_shock(shock, **options))


#: Half car of Appendix D (four degrees of freedom), as printed
HALF_CAR_IPS = {
    "body_mass": "6.0 lbf*s^2/in",  # m1
    "pitch_inertia": "20000 lbf*in*s^2",  # I
    "wheelbase": "126 in",  # L, the centre of gravity midway
    "unsprung_mass": "0.3 lbf*s^2/in",  # m2, per wheel
    "tire_rate": "1200 lbf/in",  # Kt
    "suspension_rate": "100 lbf/in",  # k
    "orifice_area": "0.015 in^2",  # Ac
}
#: the rise the half car strikes: 1 in at 30 mph (Appendix D; the program's 10.5 ft at 44 ft/s)
HALF_CAR_SPEED_IPS = "30 mph"


def thesis_half_car(inertial: bool = True, natural_frequency: str = "65 rad/s"):
    """The half car of Appendix D with inertial-valve (or, valve fixed, conventional) dampers.

    The valve has the medium car's M = 0.000237 lb s^2/in and f_v, zeta = 0.25,
    Av_max = 2.5 Ac, r_max = A2/omega_n^2 for the 1-inch step (the program's XMAX).  The text
    gives 65 rad/s, the program NF = 70 (docs/thesis-notes.md, 'Half-car valve frequency'):
    ``natural_frequency`` chooses.

    Parameters
    ----------
    inertial : bool
        Inertial-valve dampers; False fixes the valves (conventional dampers).
    natural_frequency : str
        The valves' omega_n with its unit, "65 rad/s" (the text) or "70 rad/s" (the program).

    Returns
    -------
    RigidBodyVehicle
        The half car, SI.
    """
    from smoothride.vehicles import half_car

    h = {k: quantity(v, u, k) for (k, v), u in zip(HALF_CAR_IPS.items(),
                                                   ("kg", "kg*m^2", "m", "kg", "N/m", "N/m", "m^2"))}
    orifice = _thesis_orifice(h["orifice_area"])
    damper: OrificeDamper | InertialValveDamper = orifice
    if inertial:
        wn = quantity(natural_frequency, "rad/s", "natural_frequency")
        a2 = design_step_acceleration(h["tire_rate"], h["unsprung_mass"], quantity(DESIGN_STEP_IPS, "m"))
        valve = sized_valve(wn, design_acceleration=a2, max_area=AREA_RATIO * h["orifice_area"])
        damper = InertialValveDamper(orifice=orifice, valve=valve)
    corner = {"unsprung_mass": h["unsprung_mass"], "suspension_rate": h["suspension_rate"],
              "tire_rate": h["tire_rate"], "damper": damper}
    return half_car(body_mass=h["body_mass"], pitch_inertia=h["pitch_inertia"], front_distance=h["wheelbase"] / 2,
                    rear_distance=h["wheelbase"] / 2, front=corner, rear=corner)


#: A full car built from the thesis's corners (our assumption: the thesis gives no full car):
#: four medium-car corners, the half car's wheelbase, a 60 in track, CG midway.
FULL_CAR_IPS = {
    "body_mass": "12.0 lbf*s^2/in",  # 4 x the medium car's corner share m1 = 3.0
    "pitch_inertia": "40000 lbf*in*s^2",  # twice Appendix D's half car
    "roll_inertia": "5400 lbf*in*s^2",  # M (track/2)^2 / 2, an estimate
    "wheelbase": "126 in",
    "track": "60 in",
}


def thesis_full_car(damper=None):
    """Seven-degree-of-freedom car on four thesis corners with ``damper`` (default shock #1).

    Parameters
    ----------
    damper : Damper or None
        The damper of every corner; default shock #1.

    Returns
    -------
    RigidBodyVehicle
        The full car, SI.
    """
    from smoothride.vehicles import full_car

    f = {k: quantity(v, u, k) for (k, v), u in zip(FULL_CAR_IPS.items(), ("kg", "kg*m^2", "kg*m^2", "m", "m"))}
    corner = thesis_car(1)
    spec = {"unsprung_mass": corner.unsprung_mass, "suspension_rate": corner.suspension_rate,
            "tire_rate": corner.tire_rate, "damper": damper if damper is not None else corner.damper}
    return full_car(body_mass=f["body_mass"], pitch_inertia=f["pitch_inertia"], roll_inertia=f["roll_inertia"],
                    front_distance=f["wheelbase"] / 2, rear_distance=f["wheelbase"] / 2, front_track=f["track"],
                    rear_track=f["track"], front=spec, rear=spec)
