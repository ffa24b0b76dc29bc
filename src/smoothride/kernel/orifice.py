"""The orifice damper's force (eq. 2.5) and its rate dF/dt (for the jerk of eq. 2.9), with the
blow-off valve and the regularised Coulomb friction.

Every function reads its arrays at an offset and a stride, as :mod:`smoothride.kernel.model` says:
entry ``k`` of the parameter vector of a case is ``p[pi + k * n]``.
"""

from __future__ import annotations

import math

from smoothride.kernel.compiler import HOT, njit
from smoothride.kernel.layout import (
    P_BOR,
    P_CB,
    P_COMP,
    P_CV,
    P_FBO,
    P_FC,
    P_REB,
    P_VC,
)


@njit(**HOT)
def friction_shape(v_rel, p, pi, n):
    """tanh(V / v_c) of the regularised Coulomb friction, 0 without friction.

    Parameters
    ----------
    v_rel : float
        Relative velocity V = y' - x' [m/s], positive in compression.
    p : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them]; entry ``k`` of the case
        at ``p[pi + k * n]``.
    pi : int
        Offset of the case's entry 0 in ``p``.
    n : int
        Stride between the entries of one case in every array passed (1 for a single case, ``LANES`` in the
        batch kernel).

    Returns
    -------
    shape : float
        tanh(V / v_c) [-].
    """
    if p[pi + P_FC * n] > 0.0:
        return math.tanh(v_rel / p[pi + P_VC * n])
    return 0.0


@njit(**HOT)
def damper_linear(v_rel, ratio, p, pi, n):
    """Force of eq. 2.5 with the compression/rebound factors, before blow-off and friction.

    Parameters
    ----------
    v_rel : float
        Relative velocity V = y' - x' [m/s], positive in compression.
    ratio : float
        Orifice ratio m = A / (Ac + Av) [-].
    p : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them]; entry ``k`` of the case
        at ``p[pi + k * n]``.
    pi : int
        Offset of the case's entry 0 in ``p``.
    n : int
        Stride between the entries of one case in every array passed (1 for a single case, ``LANES`` in the
        batch kernel).

    Returns
    -------
    force : float
        Damper force on the body [N].
    """
    comp = p[pi + P_COMP * n]
    reb = p[pi + P_REB * n]
    factor = comp if v_rel > 0.0 else reb
    return (factor * v_rel) * (ratio * (p[pi + P_CV * n] + p[pi + P_CB * n] * abs(v_rel) * ratio))


@njit(**HOT)
def damper_total(f, friction, p, pi, n, extras=True):
    """Blow-off and Coulomb friction added to the force ``f`` of :func:`damper_linear`
    (``f`` as it is without ``extras``: see :func:`evaluate_at`).

    Parameters
    ----------
    f : float
        Force of :func:`damper_linear` [N].
    friction : float
        tanh(V / v_c) of the regularised Coulomb friction (:func:`friction_shape`) [-].
    p : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them]; entry ``k`` of the case
        at ``p[pi + k * n]``.
    pi : int
        Offset of the case's entry 0 in ``p``.
    n : int
        Stride between the entries of one case in every array passed (1 for a single case, ``LANES`` in the
        batch kernel).
    extras : bool
        Whether blow-off and friction may exist.

    Returns
    -------
    force : float
        Damper force on the body [N].
    """
    if not extras:
        return f
    f_blow = p[pi + P_FBO * n]
    bor = p[pi + P_BOR * n]
    fc = p[pi + P_FC * n]
    if abs(f) > f_blow:
        f = math.copysign(f_blow + bor * (abs(f) - f_blow), f)
    if fc > 0.0:
        f += fc * friction
    return f


@njit(**HOT)
def damper_rate(f_linear, v_rel, rel_acc, ratio, ratio_rate, p, pi, n, extras=True):
    """Time derivative of the damper force [N/s] (the damper part of eq. 2.9).

    ``f_linear`` is :func:`damper_linear` at the same point (it decides blow-off; not
    looked at without ``extras``: see :func:`evaluate_at`).

    Parameters
    ----------
    f_linear : float
        Force of :func:`damper_linear` at the same point [N].
    v_rel : float
        Relative velocity V = y' - x' [m/s], positive in compression.
    rel_acc : float
        Relative acceleration y'' - x'' [m/s^2].
    ratio : float
        Orifice ratio m = A / (Ac + Av) [-].
    ratio_rate : float
        Rate of the orifice ratio m' [1/s].
    p : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them]; entry ``k`` of the case
        at ``p[pi + k * n]``.
    pi : int
        Offset of the case's entry 0 in ``p``.
    n : int
        Stride between the entries of one case in every array passed (1 for a single case, ``LANES`` in the
        batch kernel).
    extras : bool
        Whether blow-off may exist.

    Returns
    -------
    rate : float
        dF/dt [N/s].
    """
    compression = v_rel > 0.0 or (v_rel == 0.0 and rel_acc > 0.0)
    comp = p[pi + P_COMP * n]
    reb = p[pi + P_REB * n]
    factor = comp if compression else reb
    av = abs(v_rel)
    cv, cb = p[pi + P_CV * n], p[pi + P_CB * n]
    rate = factor * (
        (cv * ratio + 2.0 * cb * ratio * ratio * av) * rel_acc
        + (cv * v_rel + 2.0 * cb * ratio * v_rel * av) * ratio_rate
    )
    if extras:
        bor = p[pi + P_BOR * n]
        if abs(f_linear) > p[pi + P_FBO * n]:
            rate *= bor
    # Coulomb friction adds nothing: its force is piecewise constant, and the jump at each
    # reversal is an impulse of jerk whose regularised height (F_c / v_c x the relative
    # acceleration) would measure only the smoothing velocity, not the ride (see the README)
    return rate


@njit(**HOT)
def damper_force(v_rel, ratio, p):
    """Damper force on the body, upward positive [N] (eq. 2.5 with asymmetry, blow-off, friction).

    Parameters
    ----------
    v_rel : float
        Relative velocity V = y' - x' [m/s], positive in compression.
    ratio : float
        Orifice ratio m = A / (Ac + Av) [-].
    p : ndarray
        Packed parameters of one case [SI, entry by entry as smoothride.kernel.layout lists them], shape
        ``(N_PARAMS,)``.

    Returns
    -------
    force : float
        Damper force on the body [N].
    """
    return damper_total(damper_linear(v_rel, ratio, p, 0, 1), friction_shape(v_rel, p, 0, 1), p, 0, 1)

