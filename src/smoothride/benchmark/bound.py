"""The bound no suspension can beat: the LQ-optimal active suspension of the quarter car on an ISO
8608 road (issue 25, section 3), and the exact stationary r.m.s. values of a linear suspension.

The quarter car linearised (tyre on the road, springs linear), with a force u between body and wheel
(upward on the body) and the road's velocity w as input::

    x1' = x2 - x4                     x1 = x - y, body over wheel (the travel y - x is -x1)
    x2' = (-k x1 + u) / m1            body velocity
    x3' = x4 - w                      tyre deflection y - z
    x4' = (k x1 - Kt x3 - u) / m2     wheel velocity

ISO 8608's roads of waviness 2 have a white road velocity: its one-sided PSD in time is
(2 pi n0)^2 Gd(n0) v at speed v (Gd(n0) the class's reference PSD, n0 = 0.1 cycle/m), a two-sided
intensity W of half that.  The body acceleration x2' passes through ISO 2631-1's Wk
(:meth:`smoothride.weighting.Weighting.state_space`), whose states join the car's.  For a
state-feedback law u = -K X the stationary covariance P of the states solves the Lyapunov equation
A_cl P + P A_cl^T + W G G^T = 0 (``scipy.linalg.solve_continuous_lyapunov``), and every r.m.s.
value is sqrt(C P C^T).  The LQ-optimal K for the cost E[a_w^2 + q_t (Kt x3 / F_s)^2 + q_x x1^2 +
r u^2] (``scipy.linalg.solve_continuous_are``, r a small regulariser: see :data:`_REGULARISER`
for what it leaves, about 2 %) is the best any suspension can do at its r.m.s. tyre load and
travel: no policy, linear or not, passive, semi-active or active, with the full state, reaches a
lower a_w at the same r.m.s. tyre load and travel on this white-noise, quadratic problem.  A
passive linear damper (u = c (x4 - x2)) is one fixed gain, so the same Lyapunov equation gives its
exact r.m.s. values.

What the white road adds: the benchmark's roads are band-limited to 0.011-2.83 cycle/m; the
white road's velocity has power beyond.  Against four 200 s runs of a linear damper on ISO 8608 C
at 80 km/h (tests/test_bound.py) it adds 0.1 % to a_w and 0.06 % to the travel, within their
sampling error, and 2.5 % to the r.m.s. tyre load, which feels the road above 63 Hz.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from smoothride.errors import ParameterError
from smoothride.roads.iso8608 import REFERENCE_SPATIAL_FREQUENCY, class_reference_psd
from smoothride.validation import positive
from smoothride.weighting import WK

#: the regulariser r of the LQ cost, relative to 1 / m1^2.  a_w is strictly proper in u (Wk's
#: band limit), so the problem is singular: as r -> 0 the bound falls on, slowly (at shock #3's
#: r.m.s. tyre load and travel on ISO 8608 C at 80 km/h: 0.6983 m/s^2 at r = 1e-4, 0.6936 at 1e-6,
#: 0.6931 at 5e-7; below 1e-7 the weights no longer converge).  So the bound holds to about 2 %:
#: a gap to it smaller than that is within its own error
_REGULARISER = 1e-6


@dataclass(frozen=True)
class LinearQuarterCar:
    """A quarter car for the bound: masses, springs and gravity, SI.

    Parameters
    ----------
    sprung_mass, unsprung_mass : float
        m1, m2 [kg].
    suspension_rate, tire_rate : float
        k, Kt [N/m].
    gravity : float
        g [m/s^2], for the static tyre load (m1 + m2) g.
    """

    sprung_mass: float
    unsprung_mass: float
    suspension_rate: float
    tire_rate: float
    gravity: float = 9.80665

    def __post_init__(self) -> None:
        for name, unit in (("sprung_mass", "kg"), ("unsprung_mass", "kg"), ("suspension_rate", "N/m"),
                           ("tire_rate", "N/m"), ("gravity", "m/s^2")):
            positive(name, getattr(self, name), unit)

    @classmethod
    def of(cls, car) -> LinearQuarterCar:
        """The linear car of a :class:`~smoothride.vehicles.QuarterCar` (its damper left out).

        Parameters
        ----------
        car : QuarterCar
            The car.

        Returns
        -------
        LinearQuarterCar
            Its masses, springs and gravity.
        """
        return cls(car.sprung_mass, car.unsprung_mass, car.suspension_rate, car.tire_rate, car.gravity)

    @property
    def static_tire_load(self) -> float:
        """(m1 + m2) g [N]."""
        return (self.sprung_mass + self.unsprung_mass) * self.gravity


def road_velocity_intensity(road_class: str, speed: float) -> float:
    """The two-sided intensity W of the white road velocity of an ISO 8608 class at ``speed``:
    E[w(t) w(t + tau)] = W delta(tau), W = (2 pi n0)^2 Gd(n0) v / 2 [m^2/s].

    Parameters
    ----------
    road_class : str
        ``A`` to ``H``.
    speed : float
        Forward speed [m/s].

    Returns
    -------
    float
        W [m^2/s].
    """
    v = positive("speed", speed, "m/s")
    return (2.0 * math.pi * REFERENCE_SPATIAL_FREQUENCY) ** 2 * class_reference_psd(road_class) * v / 2.0


def _plant(car: LinearQuarterCar):
    """(A, B, G, outputs) of the car with Wk's states appended; outputs maps a_w, the tyre load ratio
    and the travel to their rows of the states (none has a term in u: Wk is strictly proper)."""
    m1, m2, k, kt = car.sprung_mass, car.unsprung_mass, car.suspension_rate, car.tire_rate
    af, bf, cf = WK.state_space()
    nf = af.shape[0]
    n = 4 + nf
    a = np.zeros((n, n))
    a[0, 1], a[0, 3] = 1.0, -1.0
    a[1, 0] = -k / m1
    a[2, 3] = 1.0
    a[3, 0], a[3, 2] = k / m2, -kt / m2
    b = np.zeros(n)
    b[1], b[3] = 1.0 / m1, -1.0 / m2
    g = np.zeros(n)
    g[2] = -1.0
    # the filter is driven by the body acceleration x2' = A[1] x + B[1] u
    a[4:, 4:] = af
    a[4:, :4] = np.outer(bf, a[1, :4])
    b[4:] = bf * b[1]
    outputs = {
        "weighted_rms": np.concatenate([np.zeros(4), cf]),
        "tire_load_ratio": np.array([0.0, 0.0, kt / car.static_tire_load, 0.0, *np.zeros(nf)]),
        "rms_travel": np.array([1.0, 0.0, 0.0, 0.0, *np.zeros(nf)]),
    }
    return a, b, g, outputs


def _rms(a_cl: np.ndarray, g: np.ndarray, outputs: dict, intensity: float) -> dict[str, float]:
    """The stationary r.m.s. of each output of the closed loop ``a_cl`` (the Lyapunov equation)."""
    from scipy.linalg import solve_continuous_lyapunov

    if np.max(np.linalg.eigvals(a_cl).real) >= 0.0:
        raise ParameterError("the closed loop is not stable: no stationary r.m.s. values")
    p = solve_continuous_lyapunov(a_cl, -intensity * np.outer(g, g))
    return {name: float(math.sqrt(max(row @ p @ row, 0.0))) for name, row in outputs.items()}


def passive_rms(car: LinearQuarterCar, coefficient: float, intensity: float) -> dict[str, float]:
    """Exact stationary r.m.s. values of the car with a linear damper F = c V on a white road velocity.

    Parameters
    ----------
    car : LinearQuarterCar
        The car.
    coefficient : float
        c [N s/m].
    intensity : float
        W of the road velocity [m^2/s] (:func:`road_velocity_intensity`).

    Returns
    -------
    dict of str to float
        ``weighted_rms`` [m/s^2], ``tire_load_ratio`` (r.m.s. dynamic tyre load over the static) [-],
        ``rms_travel`` [m].
    """
    a, b, g, outputs = _plant(car)
    gain = np.zeros(a.shape[0])
    gain[1], gain[3] = coefficient, -coefficient  # u = c (x4 - x2)
    return _rms(a - np.outer(b, gain), g, outputs, positive("intensity", intensity, "m^2/s"))


def lq_point(car: LinearQuarterCar, intensity: float, tire_weight: float, travel_weight: float) -> dict[str, float]:
    """The LQ-optimal active suspension for the weights: its r.m.s. a_w, tyre load ratio and travel.

    Parameters
    ----------
    car : LinearQuarterCar
        The car.
    intensity : float
        W of the road velocity [m^2/s].
    tire_weight : float
        q_t, on the squared tyre load ratio [m^2/s^4].
    travel_weight : float
        q_x, on the squared travel [1/s^4].

    Returns
    -------
    dict of str to float
        As :func:`passive_rms`.
    """
    from scipy.linalg import solve_continuous_are

    a, b, g, outputs = _plant(car)
    q = np.outer(outputs["weighted_rms"], outputs["weighted_rms"])
    q += tire_weight * np.outer(outputs["tire_load_ratio"], outputs["tire_load_ratio"])
    q += travel_weight * np.outer(outputs["rms_travel"], outputs["rms_travel"])
    r = np.array([[_REGULARISER / car.sprung_mass**2]])
    p = solve_continuous_are(a, b[:, None], q, r)
    gain = (b @ p) / r[0, 0]
    return _rms(a - np.outer(b, gain), g, outputs, positive("intensity", intensity, "m^2/s"))


def lq_at(car: LinearQuarterCar, intensity: float, tire_load_ratio: float, rms_travel: float) -> dict[str, float]:
    """The bound at a point: the LQ-optimal active suspension whose r.m.s. tyre load ratio and travel
    are ``tire_load_ratio`` and ``rms_travel``, its weights found by Newton's method on their
    logarithms (both constraints bind at the optimum: a_w falls as either is allowed to grow).

    Parameters
    ----------
    car : LinearQuarterCar
        The car.
    intensity : float
        W of the road velocity [m^2/s].
    tire_load_ratio : float
        The r.m.s. dynamic tyre load over the static load to meet [-].
    rms_travel : float
        The r.m.s. travel to meet [m].

    Returns
    -------
    dict of str to float
        As :func:`passive_rms`, with ``tire_weight`` and ``travel_weight`` [m^2/s^4, 1/s^4] and
        ``converged`` (1.0 where both are met to 1e-6, else 0.0).

    Raises
    ------
    ParameterError
        Where the targets are not positive.
    """
    from scipy.optimize import least_squares

    target = np.log([positive("tire_load_ratio", tire_load_ratio, "-"), positive("rms_travel", rms_travel, "m")])

    def miss(log_weights):
        point = lq_point(car, intensity, *np.exp(log_weights))
        return np.log([point["tire_load_ratio"], point["rms_travel"]]) - target

    # start where the weights balance a_w's scale against the targets'
    scale = math.log(intensity * car.tire_rate / car.sprung_mass)
    start = np.log([1.0 / tire_load_ratio**2, 1.0 / rms_travel**2]) + scale
    fit = least_squares(miss, start, xtol=1e-12, ftol=1e-14, gtol=1e-14, max_nfev=200)
    point = lq_point(car, intensity, *np.exp(fit.x))
    return {**point, "tire_weight": float(np.exp(fit.x[0])), "travel_weight": float(np.exp(fit.x[1])),
            "converged": float(np.max(np.abs(fit.fun)) < 1e-6)}
