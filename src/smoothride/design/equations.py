"""The thesis's design equations for the inertial-valve damper (Chapter II, eqs. 2.13-2.18).

Pure, vectorised functions of SI inputs (eq. 2.14 is dimensionless: A/Ac and omega_2 in
rad/s).  :mod:`smoothride.design.procedure` chains them into a complete design.  The valve's
sizing squares omega_n as a product (:func:`_squared`), rounded alike for a Python float and a
numpy array, where ``x**2`` (the C library's pow for a float, numpy's square for an array)
differs in the last bit for about one value in a thousand: a study's cases sized column by
column (:mod:`smoothride.batch`) equal those sized one by one to the bit.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from smoothride.errors import ParameterError
from smoothride.units import INCH, POUND_FORCE, STANDARD_GRAVITY

_LB_S2_PER_IN = POUND_FORCE / INCH  # 1 lb s^2/in in kg

#: Av_max / Ac chosen from Figure 9 ("not substantially reduced after ... approximately 2.5")
AREA_RATIO = 2.5
#: Lowest valve natural frequency eq. 2.14 may give (Chapter II: "should be 20 rad/sec") [rad/s]
MIN_VALVE_FREQUENCY = 20.0
#: Valve damping ratio zeta, "25 per cent of critical damping" (Chapter II, after eq. 2.8) [-]
VALVE_DAMPING_RATIO = 0.25
#: The largest valve damping ratio any front end accepts (design, config, sizing) [-]
MAX_DAMPING_RATIO = 10.0
#: The thesis's valve mass, M = 0.000237 lb s^2/in (Chapter II, "Step Input") [kg]
VALVE_MASS = 0.000237 * _LB_S2_PER_IN
#: The thesis's velocity-squared valve force, f_v = 0.00001 lb s^2/in^2 (Chapter II) [N s^2/m^2]
VALVE_FLOW_COEFFICIENT = 0.00001 * POUND_FORCE / INCH**2
#: The 14 terms of eq. 2.14 as printed, in its order: (p, q) of (A/Ac)^p omega_2^q
EQ_2_14_POWERS = (
    (0, 0), (0.5, 0), (1, 0), (2, 0),
    (0, 1), (0.5, 1), (1, 1), (2, 1),
    (0, 2), (1, 2), (2, 2),
    (0, 4), (0.5, 4), (1, 4),
)
#: Eq. 2.14's printed coefficients, in the order of :data:`EQ_2_14_POWERS` [rad/s per term unit]
EQ_2_14_COEFFICIENTS = (163.9, -199.6, 31.76, -0.08513, 3.69, 3.897, -0.862, 0.002685, -0.1475, 0.005566,
                        -2.181e-5, 1.335e-5, -3.336e-6, 1.442e-7)
#: Ranges of eq. 2.14 as printed (docs/thesis-notes.md, 'Ranges of eq. 2.14'), in SI:
#: (name, low, high, SI unit, thesis text)
EQ_2_14_RANGES = (
    ("orifice_area", 0.005 * INCH**2, 0.09 * INCH**2, "m^2", "0.005-0.09 in^2"),
    ("piston_area", 0.375 * INCH**2, 1.6 * INCH**2, "m^2", "0.375-1.6 in^2"),
    ("tire_rate", 600 * POUND_FORCE / INCH, 1850 * POUND_FORCE / INCH, "N/m", "600-1850 lb/in"),
    ("unsprung_mass", 0.2 * _LB_S2_PER_IN, 0.55 * _LB_S2_PER_IN, "kg", "0.2-0.55 lb s^2/in"),
)


def _squared(x):
    """``x * x``: rounded alike for a Python float and a numpy array (``x**2`` is the C library's
    pow for a float, numpy's square for an array); a float that overflows raises as ``x**2``
    does, an array follows numpy's error state."""
    y = x * x
    if type(y) is float and y == math.inf:
        raise OverflowError(34, "Numerical result out of range")
    return y


class DesignRangeWarning(UserWarning):
    """A design input lies outside the range the thesis gives for eq. 2.14."""


def damper_energy_per_cycle(viscous, bernoulli, amplitude, angular_frequency, compression_ratio=1.0):
    """Energy a damper F = c_v V + c_b V|V| absorbs per cycle of x_rel = d sin(omega t) [J].

        E = (R + 1)/2 [pi c_v d^2 omega + (8/3) c_b d^3 omega^2]

    Parameters
    ----------
    viscous : numeric
        c_v = Cv m [N s/m].
    bernoulli : numeric
        c_b = Cb m^2 [N s^2/m^2].
    amplitude : numeric
        Relative displacement amplitude d [m].
    angular_frequency : numeric
        omega [rad/s].
    compression_ratio : numeric
        R, compression force over rebound force [-]; the rebound force is the full law.

    Returns
    -------
    numeric
        E per cycle [J].

    Notes
    -----
    The integral behind eq. 2.13: over a cycle, int V^2 dt = pi d^2 omega and
    int |V|^3 dt = (8/3) d^3 omega^2; half the cycle is compression (factor R).
    """
    d, w = amplitude, angular_frequency
    return 0.5 * (compression_ratio + 1.0) * (np.pi * viscous * d**2 * w + 8.0 / 3.0 * bernoulli * d**3 * w**2)


def fixed_orifice_area(
    piston_area,
    viscous_coefficient,
    bernoulli_coefficient,
    reference_viscous_coefficient,
    reference_bernoulli_coefficient,
    reference_ratio,
    compression_ratio,
    body_frequency,
    amplitude,
):
    """Fixed orifice area A_ci of the inertial-valve damper, eq. 2.13 [m^2].

    The area whose damper, valve shut, absorbs per cycle at omega_1 the energy of the reference
    conventional damper:

        A_ci = (16/3) C_bi A_i omega_1 d / (sqrt(pi^2 C_vi^2 + (32/3) Q C_bi d omega_1) - C_vi pi)
        Q    = [(R + 1)/2] [C_vc m_c pi + (8/3) C_bc m_c^2 d omega_1]

    Parameters
    ----------
    piston_area : numeric
        A_i, effective piston area of the inertial-valve damper [m^2].
    viscous_coefficient, bernoulli_coefficient : numeric
        C_vi [N s/m] and C_bi [N s^2/m^2] of the inertial-valve damper.
    reference_viscous_coefficient, reference_bernoulli_coefficient : numeric
        C_vc [N s/m] and C_bc [N s^2/m^2] of the conventional damper.
    reference_ratio : numeric
        m_c = A_c / A_cc of the conventional damper [-].
    compression_ratio : numeric
        R, its compression damping over rebound damping [-].
    body_frequency : numeric
        omega_1 = sqrt(k/m1) [rad/s].
    amplitude : numeric
        Amplitude d of the sinusoidal input [m].

    Returns
    -------
    numeric
        A_ci [m^2].

    Notes
    -----
    Q uses the dimensionally consistent form with omega_1 in its second term (the
    nomenclature's omits it; docs/thesis-notes.md, 'Q in eq. 2.13').  Evaluated in the rationalised form
    m = 2 Q / (pi C_vi + sqrt(pi^2 C_vi^2 + (32/3) Q C_bi d omega_1)), A_ci = A_i / m, which is
    the same number and stays finite as C_bi -> 0 (then m = Q / (pi C_vi)).
    """
    d, w = amplitude, body_frequency
    q = 0.5 * (compression_ratio + 1.0) * (
        reference_viscous_coefficient * reference_ratio * np.pi
        + 8.0 / 3.0 * reference_bernoulli_coefficient * reference_ratio**2 * d * w
    )
    cv, cb = viscous_coefficient, bernoulli_coefficient
    ratio = 2.0 * q / (np.pi * cv + np.sqrt(np.pi**2 * cv**2 + 32.0 / 3.0 * q * cb * d * w))
    return piston_area / ratio


def max_variable_area(orifice_area, area_ratio=AREA_RATIO):
    """Av_max = ratio x Ac [m^2] (Chapter II, "Area of Variable Opening"; 2.5 from Figure 9).

    Parameters
    ----------
    orifice_area : numeric
        Fixed orifice area Ac [m^2].
    area_ratio : numeric
        Av_max / Ac [-].

    Returns
    -------
    numeric
        Av_max [m^2].
    """
    return area_ratio * orifice_area


def valve_frequency_polynomial(area_ratio, wheel_frequency):
    """Eq. 2.14 as printed, without the 20 rad/s floor [rad/s].

    Parameters
    ----------
    area_ratio : numeric
        A / Ac, piston area over fixed orifice area [-].
    wheel_frequency : numeric
        omega_2 = sqrt(Kt / m2) [rad/s].

    Returns
    -------
    numeric
        omega_n by eq. 2.14 [rad/s].
    """
    a = np.asarray(area_ratio, dtype=float)
    w = np.asarray(wheel_frequency, dtype=float)
    return sum(c * a**p * w**q for (p, q), c in zip(EQ_2_14_POWERS, EQ_2_14_COEFFICIENTS))


def valve_natural_frequency(area_ratio, wheel_frequency):
    """Best valve natural frequency omega_n, eq. 2.14 with the 20 rad/s floor [rad/s].

    "For certain combinations of the parameters, the value of the calculated natural
    frequency may be slightly less than 20 rad/sec ... the natural frequency used should be
    20 rad/sec" (Chapter II).

    Parameters
    ----------
    area_ratio : numeric
        A / Ac, piston area over fixed orifice area [-].
    wheel_frequency : numeric
        omega_2 = sqrt(Kt / m2) [rad/s].

    Returns
    -------
    numeric
        omega_n = max(eq. 2.14, 20 rad/s) [rad/s].
    """
    return np.maximum(valve_frequency_polynomial(area_ratio, wheel_frequency), MIN_VALVE_FREQUENCY)


def eq_2_14_range_warnings(orifice_area, piston_area, tire_rate, unsprung_mass) -> list[str]:
    """Messages for every input outside the ranges the thesis gives for eq. 2.14.

    Each is also issued as a :class:`DesignRangeWarning`.

    Parameters
    ----------
    orifice_area : float
        Fixed orifice area Ac [m^2].
    piston_area : float
        Effective piston area A [m^2].
    tire_rate : float
        Kt [N/m].
    unsprung_mass : float
        m2 [kg].

    Returns
    -------
    list of str
        One message per input outside its range (:data:`EQ_2_14_RANGES`); empty when all lie in.
    """
    values = {"orifice_area": orifice_area, "piston_area": piston_area, "tire_rate": tire_rate,
              "unsprung_mass": unsprung_mass}
    messages = []
    for name, low, high, unit, text in EQ_2_14_RANGES:
        v = float(values[name])
        if not low * (1 - 1e-9) <= v <= high * (1 + 1e-9):
            msg = f"{name} = {v:.4g} {unit} is outside the range of eq. 2.14 ({text}); its omega_n is extrapolated"
            warnings.warn(msg, DesignRangeWarning, stacklevel=3)
            messages.append(msg)
    return messages


def design_step_acceleration(tire_rate, unsprung_mass, step_height):
    """A2 = Kt s_t / m2, the wheel's initial acceleration on the design step, eq. 2.15 [m/s^2].

    Parameters
    ----------
    tire_rate : numeric
        Kt [N/m].
    unsprung_mass : numeric
        m2 [kg].
    step_height : numeric
        Design step s_t that should just open the valve fully [m].

    Returns
    -------
    numeric
        A2 [m/s^2].
    """
    return tire_rate * step_height / unsprung_mass


def valve_spring_and_damping(mass, natural_frequency, damping_ratio=VALVE_DAMPING_RATIO):
    """The valve's spring rate K = M omega_n^2 and damping C = 2 zeta M omega_n (eq. 2.8).

    Parameters
    ----------
    mass : numeric
        Valve mass M [kg].
    natural_frequency : numeric
        omega_n = sqrt(K/M) [rad/s].
    damping_ratio : numeric
        zeta [-]; the thesis's 0.25 by default.

    Returns
    -------
    spring_rate : numeric
        K [N/m].
    damping : numeric
        C [N s/m].
    """
    return mass * _squared(natural_frequency), 2.0 * damping_ratio * mass * natural_frequency


def spring_deflection(design_acceleration, natural_frequency, gravity=STANDARD_GRAVITY):
    """r_max_t = (A2 + g) / omega_n^2, valve spring deflection at full opening, eq. 2.16 [m].

    Parameters
    ----------
    design_acceleration : numeric
        A2 = Kt s_t / m2, the wheel's acceleration on the design step (eq. 2.15) [m/s^2].
    natural_frequency : numeric
        omega_n of the valve [rad/s].
    gravity : numeric
        g [m/s^2].

    Returns
    -------
    numeric
        r_max_t [m].
    """
    return (design_acceleration + gravity) / _squared(natural_frequency)


def initial_compression(spring_deflection, max_opening):
    """r_i = r_max_t - r_max, the valve spring's initial compression, eq. 2.17 [m].

    Parameters
    ----------
    spring_deflection : numeric
        r_max_t from eq. 2.16 [m].
    max_opening : numeric
        r_max, the valve's travel to full opening [m].

    Returns
    -------
    numeric
        r_i [m].
    """
    return spring_deflection - max_opening


def required_travel(design_acceleration, natural_frequency):
    """Largest useful valve travel A2 / omega_n^2 [m]: with it f_i = M g (eqs. 2.16-2.18).

    This is XMAX of the thesis's program (Appendix F); more travel would need r_i < g/omega_n^2.

    Parameters
    ----------
    design_acceleration : numeric
        A2 (eq. 2.15) [m/s^2].
    natural_frequency : numeric
        omega_n of the valve [rad/s].

    Returns
    -------
    numeric
        A2 / omega_n^2 [m].
    """
    return design_acceleration / _squared(natural_frequency)


def check_closed_at_rest(initial_compression, natural_frequency, gravity=STANDARD_GRAVITY) -> None:
    """Eq. 2.18: the valve is shut at rest only if r_i >= M g / K = g / omega_n^2.

    The thesis writes a strict ">"; equality (f_i = M g, its own program's choice) is accepted.

    Parameters
    ----------
    initial_compression : float
        r_i from eq. 2.17 [m].
    natural_frequency : float
        omega_n of the valve [rad/s].
    gravity : float
        g [m/s^2].

    Raises
    ------
    ParameterError
        When the valve would hang open at rest.
    """
    need = gravity / _squared(natural_frequency)
    if initial_compression < need * (1.0 - 1e-9):
        raise ParameterError(
            f"valve would be open at rest (eq. 2.18): initial compression r_i = {initial_compression:.4g} m "
            f"must be >= g/omega_n^2 = {need:.4g} m; reduce the valve travel r_max by at least "
            f"{need - initial_compression:.4g} m (r_max <= A2/omega_n^2)"
        )
