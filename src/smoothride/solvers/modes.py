"""Natural modes of the linearised quarter car, for the time-step rule and its check.

The thesis used a time step of about 1/300 of the valve's natural period (Chapter II).  We apply
that rule to the fastest oscillating mode of the model, and refuse steps outside RK4's stability
region.  A real (non-oscillating) mode has no period to resolve: it decays as e^(lambda t), and
RK4 follows it to (|lambda| dt)^5 / 120 a step, so it takes :data:`REAL_MODE_STEPS` steps per
2 pi / |lambda| instead.  Such a mode is what the regularised Coulomb friction makes of the wheel
hop (its slope F_c / v_c overdamps it: 765 rad/s on the lab rig), where the thesis's rule took 17
times the steps of the same car without friction; now 3.5 times.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from smoothride.errors import ParameterError, StepTooLargeError
from smoothride.kernel import layout as L
from smoothride.solvers.packing import car_params, cars_params
from smoothride.vehicles import QuarterCar

#: steps per period of the fastest mode, the thesis's rule
STEPS_PER_PERIOD = 300
#: steps per 2 pi / |lambda| of a real mode (|lambda| dt = 0.105: RK4's local error 1e-7 of the mode
#: a step), a fifth of :data:`STEPS_PER_PERIOD`
REAL_MODE_STEPS = 60
#: a root counts as real where its imaginary part is below this share of its modulus
_REAL_ROOT = 1e-9
#: largest |lambda| dt accepted; RK4 is stable up to about 2.8 on both axes
_STABILITY_LIMIT = 2.0


@dataclass(frozen=True)
class Mode:
    """A linear mode: its name and eigenvalue magnitude |lambda| [rad/s].

    Parameters
    ----------
    name : str
        What moves: ``body``, ``wheel hop``, ``valve``, ``down valve``, ``actuator lag``, ...
    rate : float
        Magnitude of the eigenvalue |lambda| [rad/s].
    """

    name: str
    rate: float

    @property
    def period(self) -> float:
        """2 pi / |lambda| [s]."""
        return 2.0 * math.pi / self.rate


def _system_matrices(m1, m2, k, kt, c) -> np.ndarray:
    """State matrices of the linearised car, shape ``(n, 4, 4)`` for arrays of parameters."""
    a = np.zeros(m1.shape + (4, 4))
    a[..., 0, 1] = 1.0
    a[..., 1, 0], a[..., 1, 1], a[..., 1, 2], a[..., 1, 3] = -k / m1, -c / m1, k / m1, c / m1
    a[..., 2, 3] = 1.0
    a[..., 3, 0], a[..., 3, 1], a[..., 3, 2], a[..., 3, 3] = k / m2, c / m2, -(k + kt) / m2, -c / m2
    return a


def _characteristic(m1, m2, k, kt, c) -> np.ndarray:
    """Coefficients ``(a3, a2, a1, a0)`` of the monic characteristic polynomial of the
    linearised car, det(lambda^2 M + lambda C + K) / (m1 m2), shape ``(n, 4)``::

        lambda^4 + c (m1 + m2) / (m1 m2) lambda^3 + ((k + Kt) / m2 + k / m1) lambda^2
                 + c Kt / (m1 m2) lambda + k Kt / (m1 m2)
    """
    mm = m1 * m2
    return np.stack([c * (m1 + m2) / mm, (k + kt) / m2 + k / m1, c * kt / mm, k * kt / mm], axis=-1)


def _concept_matrices(p: np.ndarray) -> np.ndarray:
    """State matrices of the linearised car with a damper concept, shape ``(n, 5, 5)``: states
    x, x', y, y' and the series inerter's q (a decoupled zero row and column for the others).

    The linear damper c, the semi-active damper at its stiffest, c_max (the actuator's own rate
    is :func:`mode_rates`' third column), the parallel inerter through the mass matrix
    [[m1 + b, -b], [-b, m2 + b]], the series inerter by F = c (V - q), q' = F / b.
    """
    n = p.shape[0]
    m1, m2, k, kt = p[:, L.P_M1], p[:, L.P_M2], p[:, L.P_K], p[:, L.P_KT]
    kind = p[:, L.P_KIND]
    c = np.where(kind == L.DAMPER_SEMI_ACTIVE, p[:, L.P_CMAX], p[:, L.P_C])
    b = np.where(kind == L.DAMPER_INERTER_PARALLEL, p[:, L.P_B], 0.0)
    series = kind == L.DAMPER_INERTER_SERIES
    mass = np.zeros((n, 2, 2))
    mass[:, 0, 0], mass[:, 0, 1], mass[:, 1, 0], mass[:, 1, 1] = m1 + b, -b, -b, m2 + b
    stiff = np.zeros((n, 2, 2))
    stiff[:, 0, 0], stiff[:, 0, 1], stiff[:, 1, 0], stiff[:, 1, 1] = k, -k, -k, k + kt
    damp = np.zeros((n, 2, 2))
    damp[:, 0, 0], damp[:, 0, 1], damp[:, 1, 0], damp[:, 1, 1] = c, -c, -c, c
    inv = np.linalg.inv(mass)
    a = np.zeros((n, 5, 5))
    a[:, 0, 1] = a[:, 2, 3] = 1.0
    mk, mc = inv @ stiff, inv @ damp
    for i, row in ((0, 1), (1, 3)):
        a[:, row, 0], a[:, row, 2] = -mk[:, i, 0], -mk[:, i, 1]
        a[:, row, 1], a[:, row, 3] = -mc[:, i, 0], -mc[:, i, 1]
    # the series branch: the force c (V - q) acts on the body (+) and the wheel (-), and q' = F / b
    inv_b = np.where(series, p[:, L.P_INV_B], 0.0)
    cs = np.where(series, c, 0.0)
    a[:, 1, 4], a[:, 3, 4] = -cs / m1, cs / m2
    a[:, 4, 1], a[:, 4, 3], a[:, 4, 4] = -cs * inv_b, cs * inv_b, -cs * inv_b
    return a


def _concept_rates(p: np.ndarray) -> np.ndarray:
    """:func:`mode_rates` of cases with a damper concept (see :func:`_concept_matrices`)."""
    rates = np.zeros((p.shape[0], 4))
    lam = np.abs(np.linalg.eigvals(_concept_matrices(p)))
    series = p[:, L.P_KIND] == L.DAMPER_INERTER_SERIES
    # without the series branch its decoupled zero eigenvalue is not a mode
    lam_low = np.where(series[:, None] | (lam > 0.0), lam, np.inf)
    rates[:, 0], rates[:, 1] = lam_low.min(axis=1), lam.max(axis=1)
    semi = p[:, L.P_KIND] == L.DAMPER_SEMI_ACTIVE
    rates[:, 2] = np.where(semi, p[:, L.P_LAG], 0.0)
    return rates


def _linearised(p: np.ndarray) -> tuple[np.ndarray, ...]:
    """(m1, m2, k, Kt, c) of orifice and valve cars linearised at rest: the damper's slope Cv m with
    the valves closed (the larger of the compression and rebound factors) plus F_c / v_c of the
    regularised friction [kg, kg, N/m, N/m, N s/m]."""
    fc, vc = p[:, L.P_FC], p[:, L.P_VC]
    friction = np.divide(fc, vc, out=np.zeros_like(fc), where=fc > 0.0)
    c = p[:, L.P_CV] * (p[:, L.P_A] / p[:, L.P_AC]) * np.maximum(p[:, L.P_COMP], p[:, L.P_REB]) + friction
    return p[:, L.P_M1], p[:, L.P_M2], p[:, L.P_K], p[:, L.P_KT], c


def mode_rates(params: np.ndarray) -> np.ndarray:
    """|lambda| of each case's modes [rad/s], shape ``(n, 4)``: body, wheel hop, valve, down valve.

    ``params`` are packed parameter rows (``kernel.layout``), shape ``(n, N_PARAMS)``.  The car
    is linearised at rest: the damper's slope Cv m with the valves closed (the larger of the
    compression and rebound factors, plus F_c / v_c of the regularised friction); each valve's
    rate is its own sqrt(K / M), 0 where there is no such valve.  A damper concept's car is
    linearised by :func:`_concept_matrices` (the inerter's mass matrix, the series inerter's
    branch); a semi-active damper's third rate is its actuator's, omega_a = 2 pi f_a.

    Parameters
    ----------
    params : ndarray
        Packed parameter rows [SI, entry by entry as smoothride.kernel.layout lists them], shape ``(n,
        N_PARAMS)``.

    Returns
    -------
    rates : ndarray
        |lambda| [rad/s], shape ``(n, 4)``; 0 where a mode is absent.
    """
    p = np.atleast_2d(params)
    concept = p[:, L.P_KIND] != L.DAMPER_ORIFICE
    if np.any(concept):
        rates = np.empty((p.shape[0], 4))
        rates[concept] = _concept_rates(p[concept])
        if not np.all(concept):
            rates[~concept] = mode_rates(p[~concept])
        return rates
    car = _linearised(p)
    rates = np.empty((p.shape[0], 4))
    # the roots of the characteristic quartic (~0.5 us a case); LAPACK's eigenvalues of the
    # state matrix (~6 us) for the rare cases where they do not converge (near-double roots,
    # coefficients that under- or overflow)
    from smoothride.kernel.roots import quartic_moduli

    ok = quartic_moduli(_characteristic(*car), rates)
    if not np.all(ok):
        slow = ~ok
        _refuse_overflow(p[slow])
        lam = np.abs(np.linalg.eigvals(_system_matrices(*(v[slow] for v in car))))
        rates[slow, 0], rates[slow, 1] = lam.min(axis=1), lam.max(axis=1)
    for col, base in ((2, L.P_VALVE1), (3, L.P_VALVE2)):
        on = p[:, base + L.V_ON] > 0.0
        rates[:, col] = np.where(on, np.sqrt(np.where(on, p[:, base + L.V_W2], 0.0)), 0.0)
    return rates


def _refuse_overflow(rows: np.ndarray) -> None:
    """Raise, naming the vehicle's parameters, when a car's linearised rates are not finite numbers."""
    names = (("sprung_mass", L.P_M1, "kg"), ("unsprung_mass", L.P_M2, "kg"), ("suspension_rate", L.P_K, "N/m"),
             ("tire_rate", L.P_KT, "N/m"))
    for row in rows:
        m1, m2, k, kt = (row[i] for _, i, _ in names)
        with np.errstate(all="ignore"):
            rates = (k / m1, (k + kt) / m2, k * kt / (m1 * m2))
        if not all(math.isfinite(r) for r in rates):
            given = ", ".join(f"vehicle.{n} = {row[i]:.4g} {u}" for n, i, u in names)
            raise ParameterError(f"the car's natural frequencies overflow with {given}: the masses and rates are "
                                 f"outside any physical range (see smoothride.plausibility.RANGES)")


_MODE_NAMES = ("body", "wheel hop", "valve", "down valve")
#: the names of the columns of :func:`mode_rates` by damper kind, where they differ
_CONCEPT_MODE_NAMES = {L.DAMPER_SEMI_ACTIVE: ("body", "wheel hop", "actuator lag", ""),
                       L.DAMPER_INERTER_SERIES: ("slowest", "fastest (wheel hop or inerter branch)", "", "")}


def linear_modes(car: QuarterCar) -> list[Mode]:
    """Modes of the car linearised at rest (see :func:`mode_rates`), each valve's included.

    Parameters
    ----------
    car : QuarterCar
        The car.

    Returns
    -------
    modes : list of Mode
        Body and wheel hop, then each valve's (or the actuator's).
    """
    p = car_params(car)
    rates = mode_rates(p)[0]
    names = _CONCEPT_MODE_NAMES.get(int(p[L.P_KIND]), _MODE_NAMES)
    return [Mode(name, float(rate)) for i, (name, rate) in enumerate(zip(names, rates)) if i < 2 or rate > 0.0]


def fastest_rates(params: np.ndarray) -> np.ndarray:
    """|lambda| of the fastest mode of each packed case [rad/s] (see :func:`mode_rates`).

    Parameters
    ----------
    params : ndarray
        Packed parameter rows [SI, entry by entry as smoothride.kernel.layout lists them], shape ``(n,
        N_PARAMS)``.

    Returns
    -------
    rates : ndarray
        |lambda| of each case's fastest mode [rad/s], shape ``(n,)``.
    """
    return mode_rates(params).max(axis=1)


def step_rates(params: np.ndarray) -> np.ndarray:
    """The rate the step rule resolves in each packed case [rad/s]: the fastest mode's |lambda|, a
    real mode's scaled by REAL_MODE_STEPS / STEPS_PER_PERIOD (it needs a fifth of the steps).

    The roots of a car with Coulomb friction are taken from LAPACK (its friction's slope can make
    the wheel hop real); other cars keep :func:`mode_rates`' moduli as they are (their body and
    wheel-hop modes oscillate).

    Parameters
    ----------
    params : ndarray
        Packed parameter rows [SI, entry by entry as smoothride.kernel.layout lists them], shape ``(n,
        N_PARAMS)``.

    Returns
    -------
    rates : ndarray
        [rad/s], shape ``(n,)``; the default step is 2 pi / (rate STEPS_PER_PERIOD).
    """
    p = np.atleast_2d(params)
    rates = mode_rates(p)
    out = rates.max(axis=1)
    rubbing = (p[:, L.P_KIND] == L.DAMPER_ORIFICE) & (p[:, L.P_FC] > 0.0)
    if np.any(rubbing):
        roots = np.linalg.eigvals(_system_matrices(*_linearised(p[rubbing])))
        size = np.abs(roots)
        real = np.abs(roots.imag) <= _REAL_ROOT * size
        resolved = np.where(real, size * (REAL_MODE_STEPS / STEPS_PER_PERIOD), size).max(axis=1)
        out[rubbing] = np.maximum(resolved, rates[rubbing, 2:].max(axis=1))
    return out


def checked_steps(cars, dt: float | None, params: np.ndarray | None = None) -> np.ndarray:
    """:func:`checked_step` for many cars at once [s]; ``params`` are their packed rows, if at hand.

    Parameters
    ----------
    cars : iterable of QuarterCar
        The cars.
    dt : float or None
        The step [s]; ``None`` for the thesis's rule.
    params : ndarray or None
        The cars' packed rows [SI, entry by entry as smoothride.kernel.layout lists them], if at hand.

    Returns
    -------
    steps : ndarray
        The step of each car [s].

    Raises
    ------
    StepTooLargeError
        If ``dt`` is too large for a car's fastest mode.
    """
    cars = list(cars)
    if params is None:
        params = cars_params(cars)
    steps, stable = row_steps(params, dt)
    for i in np.flatnonzero(~stable):
        checked_step(cars[i], dt)  # raises, naming the mode
    return steps


def row_steps(params: np.ndarray, dt: float | None) -> tuple[np.ndarray, np.ndarray]:
    """The step of each packed case, and whether RK4 is stable at it (the rule of :func:`checked_step`).

    Parameters
    ----------
    params : ndarray
        Packed parameter rows [SI, entry by entry as smoothride.kernel.layout lists them], shape ``(n,
        N_PARAMS)``.
    dt : float or None
        The step [s]; ``None`` for the rule (1/300 of the fastest oscillating mode's period,
        :func:`step_rates`).

    Returns
    -------
    steps : ndarray
        The step of each case [s].
    stable : ndarray of bool
        False where ``dt`` is too large for the case's fastest mode (:func:`checked_step` refuses it).
    """
    if dt is None:
        rate = step_rates(params)
        return 2.0 * math.pi / rate / STEPS_PER_PERIOD, np.ones(len(rate), dtype=bool)
    rate = fastest_rates(params)
    return np.full(len(rate), float(dt)), ~(rate * dt > _STABILITY_LIMIT)


def fastest_mode(car: QuarterCar) -> Mode:
    """The mode with the largest |lambda|.

    Parameters
    ----------
    car : QuarterCar
        The car.

    Returns
    -------
    mode : Mode
        The fastest of :func:`linear_modes`.
    """
    return max(linear_modes(car), key=lambda mode: mode.rate)


def checked_step(car: QuarterCar, dt: float | None) -> float:
    """``dt``, or the rule's step when ``None`` (1/300 of the fastest oscillating mode's period, a
    real mode's a fifth as fine: :func:`step_rates`) [s].

    Raises :class:`StepTooLargeError` if the step is too large for the fastest mode.

    Parameters
    ----------
    car : QuarterCar
        The car.
    dt : float or None
        The step [s]; ``None`` for the thesis's rule.

    Returns
    -------
    dt : float
        The step [s].

    Raises
    ------
    StepTooLargeError
        If ``dt`` is too large for the fastest mode.
    """
    if dt is None:
        return float(2.0 * math.pi / step_rates(car_params(car))[0] / STEPS_PER_PERIOD)
    fastest = fastest_mode(car)
    if fastest.rate * dt > _STABILITY_LIMIT:
        raise StepTooLargeError(
            f"time step dt = {dt:g} s is too large for the {fastest.name} mode "
            f"(|lambda| = {fastest.rate:.4g} rad/s, period {fastest.period:.4g} s): RK4 needs "
            f"dt <= {_STABILITY_LIMIT / fastest.rate:.3g} s to stay stable; "
            f"try dt = {fastest.period / STEPS_PER_PERIOD:.3g} s (1/300 of that period)"
        )
    return dt
