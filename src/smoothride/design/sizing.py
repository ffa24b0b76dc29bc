"""The valve sized from its natural frequency: the one home of eqs. 2.15-2.17 and K, C from omega_n.

Every caller that makes a valve from a frequency (the design procedure, its optimiser, the
re-tuning of the thesis's program, parameter studies, the presets) calls :func:`sized_valve`,
or sizes whole columns of cases by the functions it calls: :func:`valve_sizing` (the travel
A2/omega_n^2, parameter studies) and :func:`travel_sizing` (a travel of the valve's own, the
design optimiser's candidates).
"""

from __future__ import annotations

from smoothride.dampers import Valve
from smoothride.design import equations as eq
from smoothride.units import STANDARD_GRAVITY
from smoothride.validation import in_range, positive


def valve_sizing(natural_frequency, *, design_acceleration, mass, damping_ratio):
    """K, C and the travel r_max = A2/omega_n^2 of the weight-balanced valve (eqs. 2.8, 2.15-2.17).

    The sizing :func:`sized_valve` gives a valve without a ``travel`` of its own, unchecked and
    vectorised: the whole columns of a study (:mod:`smoothride.batch`) are sized by
    it, to the bit as :func:`sized_valve` sizes one case.

    Parameters
    ----------
    natural_frequency : numeric
        omega_n [rad/s].
    design_acceleration : numeric
        A2 of the design step (eq. 2.15) [m/s^2].
    mass : numeric
        Valve mass M [kg].
    damping_ratio : numeric
        zeta [-].

    Returns
    -------
    spring_rate : numeric
        K = M omega_n^2 [N/m].
    damping : numeric
        C = 2 zeta M omega_n [N s/m].
    max_opening : numeric
        r_max = A2/omega_n^2 [m] (the preload then balances the valve's weight).
    """
    spring_rate, damping = eq.valve_spring_and_damping(mass, natural_frequency, damping_ratio)
    return spring_rate, damping, eq.required_travel(design_acceleration, natural_frequency)


def travel_sizing(natural_frequency, *, design_acceleration, mass, damping_ratio, travel,
                  gravity=STANDARD_GRAVITY):
    """K, C, r_i and the preload f_i = K r_i of the valve with a travel r_max of its own
    (eqs. 2.8, 2.16-2.17).

    The sizing :func:`sized_valve` gives a valve with a ``travel``, unchecked and vectorised:
    the design optimiser sizes its candidates' columns by it
    (:mod:`smoothride.designer.optimize`), to the bit as :func:`sized_valve` sizes one.

    Parameters
    ----------
    natural_frequency : numeric
        omega_n [rad/s].
    design_acceleration : numeric
        A2 of the design step (eq. 2.15) [m/s^2].
    mass : numeric
        Valve mass M [kg].
    damping_ratio : numeric
        zeta [-].
    travel : numeric
        The valve's travel r_max [m].
    gravity : numeric
        g [m/s^2].

    Returns
    -------
    spring_rate : numeric
        K = M omega_n^2 [N/m].
    damping : numeric
        C = 2 zeta M omega_n [N s/m].
    initial_compression : numeric
        r_i = (A2 + g)/omega_n^2 - r_max (eqs. 2.16-2.17) [m].
    preload_force : numeric
        f_i = K r_i [N].
    """
    spring_rate, damping = eq.valve_spring_and_damping(mass, natural_frequency, damping_ratio)
    r_i = eq.initial_compression(eq.spring_deflection(design_acceleration, natural_frequency, gravity), travel)
    return spring_rate, damping, r_i, spring_rate * r_i


def sized_valve(
    natural_frequency: float,
    *,
    design_acceleration: float,
    max_area: float,
    mass: float = eq.VALVE_MASS,
    damping_ratio: float = eq.VALVE_DAMPING_RATIO,
    travel: float | None = None,
    gravity: float = STANDARD_GRAVITY,
    flow_coefficient: float = eq.VALVE_FLOW_COEFFICIENT,
    flow_coefficient_rebound: float | None = None,
) -> Valve:
    """The valve of natural frequency omega_n sized for the design acceleration A2 (eqs. 2.15-2.18).

    K = M omega_n^2 and C = 2 zeta M omega_n (:func:`~smoothride.design.equations.valve_spring_and_damping`);
    the travel r_max is ``travel``, or the A2/omega_n^2 the thesis's program takes (its XMAX,
    Appendix F), in which case the preload balances the valve's weight (``preload_force=None``: f_i =
    M g, r_i = g/omega_n^2; -M g if the valve is used as the mirror-image down valve) and the valve
    starts to open with any wheel acceleration in its direction.  With a ``travel`` of its own the preload is
    f_i = K r_i with r_i = (A2 + g)/omega_n^2 - r_max (eqs. 2.16-2.17), checked by eq. 2.18.

    Parameters
    ----------
    natural_frequency : float
        omega_n = sqrt(K/M) [rad/s].
    design_acceleration : float
        A2 = Kt s_t / m2 of the design step (eq. 2.15) [m/s^2].
    max_area : float
        Av_max [m^2].
    mass : float
        Valve mass M [kg]; the thesis's 0.000237 lb s^2/in by default.
    damping_ratio : float
        zeta [-]; the thesis's 0.25 by default.
    travel : float or None
        Physically possible travel r_max [m]; ``None`` takes A2/omega_n^2.
    gravity : float
        g [m/s^2].
    flow_coefficient, flow_coefficient_rebound : float
        f_v of eq. 2.8 in compression and (``None``: the same) in rebound [N s^2/m^2].

    Returns
    -------
    Valve
        The sized valve.

    Raises
    ------
    ParameterError
        For a non-positive frequency, mass or travel, a damping ratio outside [0, 10], or a travel
        so long that the valve would hang open at rest (eq. 2.18).
    """
    wn = positive("valve.natural_frequency", natural_frequency, "rad/s")
    m = positive("valve.mass", mass, "kg")
    zeta = in_range("valve.damping_ratio", damping_ratio, "-", 0.0, eq.MAX_DAMPING_RATIO)
    if travel is None:
        spring_rate, damping, needed = valve_sizing(wn, design_acceleration=design_acceleration, mass=m,
                                                    damping_ratio=zeta)
        max_opening, preload = float(needed), None
    else:
        max_opening = positive("valve.max_opening", travel, "m")
        spring_rate, damping, r_i, preload = travel_sizing(wn, design_acceleration=design_acceleration, mass=m,
                                                           damping_ratio=zeta, travel=max_opening, gravity=gravity)
        eq.check_closed_at_rest(float(r_i), wn, gravity)
        preload = float(preload)
    return Valve(mass=m, spring_rate=spring_rate, damping=damping, max_area=max_area, max_opening=max_opening,
                 preload_force=preload, flow_coefficient=flow_coefficient,
                 flow_coefficient_rebound=flow_coefficient_rebound)
