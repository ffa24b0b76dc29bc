"""The linear quarter car, and the equivalent linear dampers of a quadratic (Bernoulli) damper:
the theory each transmissibility estimate of a nonlinear damper is checked against.

A nonlinear damper has no transmissibility of its own: each estimate is the gain of a
*linearisation*, and the two estimates of :mod:`smoothride.frequency.transmissibility` are two
different ones.

- The stepped sine keeps the fundamental of a sine response: the **describing function**.  For
  a damper force F = c1 V + c2 V |V| and a sine of relative-velocity amplitude V0 the
  fundamental of F is c_eq V with c_eq = c1 + (8 / (3 pi)) c2 V0
  (:func:`describing_function_damping`), V0 depending on the frequency and the road amplitude.
- Welch's H1 on a random road is the **best linear approximation** at that road's level; for a
  Gaussian relative velocity of r.m.s. sigma_V it is the statistical (Gaussian) linearisation
  c_eq = E[F V] / E[V^2] = c1 + sqrt(8 / pi) c2 sigma_V
  (:func:`statistical_linearization_damping`), one coefficient for every frequency.

Both are solved self-consistently on the linear quarter car (:func:`quarter_car_gains`):
:func:`describing_function_equivalent` and :func:`statistical_linearization_equivalent`.  The
two agree only where c2 -> 0 (the linear limit); elsewhere their difference is the predicted
disagreement of the two estimates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from smoothride.errors import ParameterError
from smoothride.validation import positive

#: 8 / (3 pi): the fundamental of V |V| for V = V0 cos(theta) is this times V0 V [-]
DESCRIBING_FUNCTION_FACTOR = 8.0 / (3.0 * math.pi)
#: sqrt(8 / pi): E[|V|^3] / E[V^2] of a zero-mean Gaussian V, over its r.m.s. [-]
GAUSSIAN_FACTOR = math.sqrt(8.0 / math.pi)
#: points per decade of the r.m.s. integral of :func:`relative_velocity_rms` [-]
POINTS_PER_DECADE = 2000


def quarter_car_gains(sprung_mass, unsprung_mass, suspension_rate, tire_rate, admittance,
                      angular_frequency) -> dict[str, np.ndarray]:
    """Complex gains per metre of road of the linear quarter car (eqs. 2.1-2.2), vectorised.

    Parameters
    ----------
    sprung_mass, unsprung_mass : float
        m1, m2 [kg].
    suspension_rate, tire_rate : float
        k, Kt [N/m].
    admittance : array_like
        The damper branch's Y(j omega), F = Y (y' - x') [N s/m]; broadcasts with
        ``angular_frequency``.
    angular_frequency : array_like
        omega [rad/s].

    Returns
    -------
    dict of str to ndarray
        ``body_acceleration`` [1/s^2], ``body_jerk`` [1/s^3], ``travel`` y - x [m/m] and
        ``tire_load`` Kt (z - y) [N/m], complex, broadcast shape.

    Notes
    -----
    With D = k + j omega Y, eqs. 2.1-2.2 at z = exp(j omega t) are::

        [-omega^2 m1 + D,   -D                 ] [X]   [0 ]
        [-D,                -omega^2 m2 + D + Kt] [Y] = [Kt]

    so X = D Kt / det, Y = (D - omega^2 m1) Kt / det; acceleration -omega^2 X, jerk
    -j omega^3 X, travel Y - X, tire load Kt (1 - Y).
    """
    w = np.asarray(angular_frequency, dtype=float)
    m1, m2, k, kt = sprung_mass, unsprung_mass, suspension_rate, tire_rate
    d = k + 1j * w * np.asarray(admittance)
    a11, a22 = -w**2 * m1 + d, -w**2 * m2 + d + kt
    det = a11 * a22 - d * d
    x, y = d * kt / det, a11 * kt / det
    return {"body_acceleration": -w**2 * x, "body_jerk": -1j * w**3 * x, "travel": y - x, "tire_load": kt * (1.0 - y)}


def describing_function_damping(linear_coefficient, quadratic_coefficient, velocity_amplitude):
    """Equivalent damping of F = c1 V + c2 V |V| for a sine V = V0 cos(omega t): its
    fundamental over V.

    Parameters
    ----------
    linear_coefficient : numeric
        c1 [N s/m].
    quadratic_coefficient : numeric
        c2 [N s^2/m^2].
    velocity_amplitude : numeric
        V0 [m/s].

    Returns
    -------
    numeric
        c_eq = c1 + (8 / (3 pi)) c2 V0 [N s/m].

    Notes
    -----
    cos(theta) |cos(theta)| = (8 / (3 pi)) cos(theta) + (8 / (15 pi)) cos(3 theta) - ...: the
    describing function keeps the first term and drops the odd harmonics (the third is a fifth
    of the fundamental).
    """
    return linear_coefficient + DESCRIBING_FUNCTION_FACTOR * quadratic_coefficient * np.asarray(velocity_amplitude)


def statistical_linearization_damping(linear_coefficient, quadratic_coefficient, velocity_rms):
    """Equivalent damping of F = c1 V + c2 V |V| for a zero-mean Gaussian V of r.m.s. sigma_V.

    Parameters
    ----------
    linear_coefficient : numeric
        c1 [N s/m].
    quadratic_coefficient : numeric
        c2 [N s^2/m^2].
    velocity_rms : numeric
        sigma_V [m/s].

    Returns
    -------
    numeric
        c_eq = E[F V] / E[V^2] = c1 + sqrt(8 / pi) c2 sigma_V [N s/m] (also E[dF/dV]).

    Notes
    -----
    E[|V|^3] = 2 sqrt(2 / pi) sigma_V^3 for a Gaussian V, hence the factor sqrt(8 / pi).
    """
    return linear_coefficient + GAUSSIAN_FACTOR * quadratic_coefficient * np.asarray(velocity_rms)


@dataclass(frozen=True)
class QuadraticLaw:
    """A damper force F = r(V) (c1 V + c2 V |V|), r = r_c in compression (V > 0) and r_r in
    rebound, as seen by a linearisation: both linearisations of a zero-mean V weigh the two
    halves equally, so they see c1 and c2 times (r_c + r_r) / 2.

    Parameters
    ----------
    linear_coefficient : float
        c1, times the mean factor [N s/m].
    quadratic_coefficient : float
        c2, times the mean factor [N s^2/m^2].
    """

    linear_coefficient: float
    quadratic_coefficient: float


def quadratic_law(damper) -> QuadraticLaw | None:
    """The :class:`QuadraticLaw` of ``damper``, or ``None`` where it has none.

    Parameters
    ----------
    damper : Damper
        An :class:`~smoothride.dampers.OrificeDamper` without Coulomb friction or blow-off
        (eq. 2.5: c1 = Cv m, c2 = Cb m^2, m = A / Ac) or a
        :class:`~smoothride.dampers.LinearDamper` (c2 = 0): a damper whose
        :meth:`~smoothride.dampers.base.BaseDamper.quadratic_coefficients` it has.

    Returns
    -------
    QuadraticLaw or None
        The law; ``None`` for any other damper (valves, semi-active laws, inerters, friction,
        blow-off: no classical closed-form linearisation here).
    """
    coefficients = damper.quadratic_coefficients()
    return None if coefficients is None else QuadraticLaw(*coefficients)


@dataclass(frozen=True)
class EquivalentLinearization:
    """A nonlinear damper's equivalent linear quarter car.

    Attributes
    ----------
    frequency : ndarray
        f [Hz].
    damping : ndarray or float
        c_eq [N s/m]: one per frequency (describing function) or one for all (statistical).
    velocity : ndarray or float
        The relative velocity's amplitude V0 (describing function) or r.m.s. sigma_V
        (statistical) that c_eq is consistent with [m/s].
    gains : dict of str to ndarray
        The equivalent car's complex gains per metre of road (:func:`quarter_car_gains`)
        [1/s^2, 1/s^3, m/m, N/m].
    """

    frequency: np.ndarray
    damping: np.ndarray | float
    velocity: np.ndarray | float
    gains: dict


def _law(car) -> QuadraticLaw:
    law = quadratic_law(car.damper)
    if law is None:
        raise ParameterError(f"no closed-form linearisation for a {type(car.damper).__name__}: it needs an orifice "
                             f"damper without friction or blow-off, or a linear damper")
    if car.tire_can_lift:
        raise ParameterError("the equivalent linear car needs a tire that cannot lift (tire_can_lift = False)")
    return law


def _travel(car, damping, angular_frequency):
    return quarter_car_gains(car.sprung_mass, car.unsprung_mass, car.suspension_rate, car.tire_rate, damping,
                             angular_frequency)["travel"]


def _fixed_point(residual, lower, upper_guess, iterations: int = 200):
    """The root c >= ``lower`` of ``residual`` (negative at ``lower``, positive for large c),
    elementwise, by bracketing and bisection to the rounding of c."""
    lo = np.array(lower, dtype=float)
    hi = np.maximum(np.array(upper_guess, dtype=float), 2.0 * lo + 1.0)
    for _ in range(200):
        short = residual(hi) <= 0.0
        if not np.any(short):
            break
        hi = np.where(short, 2.0 * hi, hi)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        neg = residual(mid) <= 0.0
        lo, hi = np.where(neg, mid, lo), np.where(neg, hi, mid)
        if np.all(hi - lo <= 4e-16 * hi):
            break
    return 0.5 * (lo + hi)


def describing_function_equivalent(car, frequency, road_velocity: float) -> EquivalentLinearization:
    """The describing-function linearisation of ``car``'s damper on z = d sin(omega t) with
    d = V_road / omega, solved self-consistently at each frequency.

    Parameters
    ----------
    car : QuarterCar
        A car whose damper has a :func:`quadratic_law`, on a tire that cannot lift.
    frequency : array_like
        f [Hz].
    road_velocity : float
        The road's velocity amplitude V_road = omega d [m/s] (the stepped sine's).

    Returns
    -------
    EquivalentLinearization
        c_eq(f), V0(f) and the equivalent car's gains.

    Notes
    -----
    V0 = |T(j omega; c_eq)| V_road, T the travel gain of the linear car with damper c_eq, and
    c_eq = c1 + (8 / (3 pi)) c2 V0 (:func:`describing_function_damping`): the fixed point
    c = g(c) is found by bisection on c - g(c) (negative at c = c1, positive for large c),
    which converges where plain iteration would oscillate.
    """
    law = _law(car)
    v_road = positive("road_velocity", road_velocity, "m/s")
    f = np.atleast_1d(np.asarray(frequency, dtype=float))
    w = 2.0 * math.pi * f
    c1, c2 = law.linear_coefficient, law.quadratic_coefficient

    def residual(c):
        return c - describing_function_damping(c1, c2, np.abs(_travel(car, c, w)) * v_road)

    c = _fixed_point(residual, np.full(f.shape, c1), describing_function_damping(c1, c2, v_road))
    gains = quarter_car_gains(car.sprung_mass, car.unsprung_mass, car.suspension_rate, car.tire_rate, c, w)
    return EquivalentLinearization(f, c, np.abs(gains["travel"]) * v_road, gains)


def relative_velocity_rms(car, damping: float, road_velocity_psd: float, band: tuple[float, float]) -> float:
    """R.m.s. relative velocity of the linear car with damper ``damping`` on a road whose
    velocity PSD is flat over ``band`` (an ISO 8608 road, waviness 2).

    Parameters
    ----------
    car : QuarterCar
        The car (its damper is replaced by c = ``damping``).
    damping : float
        c [N s/m].
    road_velocity_psd : float
        One-sided PSD of z' [m^2/s^2 per Hz].
    band : (float, float)
        f_low, f_high [Hz] of the road.

    Returns
    -------
    float
        sigma_V = sqrt(G_z' integral over the band of |T(j 2 pi f)|^2 df) [m/s], T the travel gain
        (|H_V|^2 G_z = |T|^2 G_z': the relative velocity over the road's is the travel's gain).
    """
    lo, hi = (positive("band", b, "Hz") for b in band)
    f = np.geomspace(lo, hi, max(64, round(POINTS_PER_DECADE * math.log10(hi / lo))))
    t2 = np.abs(_travel(car, damping, 2.0 * math.pi * f)) ** 2
    return math.sqrt(road_velocity_psd * float(np.trapezoid(t2, f)))


def statistical_linearization_equivalent(car, frequency, road_velocity_psd: float,
                                         band: tuple[float, float]) -> EquivalentLinearization:
    """The statistical (Gaussian) linearisation of ``car``'s damper on a road of flat velocity
    PSD over ``band``, solved self-consistently: what Welch's H1 on that road estimates.

    Parameters
    ----------
    car : QuarterCar
        A car whose damper has a :func:`quadratic_law`, on a tire that cannot lift.
    frequency : array_like
        f [Hz] at which the gains are returned.
    road_velocity_psd : float
        One-sided PSD of the road's velocity z' [m^2/s^2 per Hz]
        (:func:`smoothride.frequency.transmissibility.iso_road_velocity_psd`).
    band : (float, float)
        f_low, f_high [Hz] of the road.

    Returns
    -------
    EquivalentLinearization
        c_eq (one for all frequencies), sigma_V and the equivalent car's gains.

    Notes
    -----
    c_eq = c1 + sqrt(8 / pi) c2 sigma_V(c_eq) (:func:`statistical_linearization_damping`,
    :func:`relative_velocity_rms`), the fixed point found by bisection as in
    :func:`describing_function_equivalent`.  It assumes V Gaussian; in the nonlinear car V is
    nearly so (the road is).
    """
    law = _law(car)
    psd = positive("road_velocity_psd", road_velocity_psd, "m^2/s^2/Hz")
    c1, c2 = law.linear_coefficient, law.quadratic_coefficient
    f = np.atleast_1d(np.asarray(frequency, dtype=float))

    def residual(c):
        sigma = np.array([relative_velocity_rms(car, float(ci), psd, band) for ci in np.atleast_1d(c)])
        return np.atleast_1d(c) - statistical_linearization_damping(c1, c2, sigma)

    sigma_road = math.sqrt(psd * (band[1] - band[0]))
    c = float(_fixed_point(residual, np.array([c1]), np.array([statistical_linearization_damping(c1, c2,
                                                                                               sigma_road)]))[0])
    gains = quarter_car_gains(car.sprung_mass, car.unsprung_mass, car.suspension_rate, car.tire_rate, c,
                              2.0 * math.pi * f)
    return EquivalentLinearization(f, c, relative_velocity_rms(car, c, psd, band), gains)
