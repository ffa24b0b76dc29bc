"""The inertial valve: its acceleration (eq. 2.8), the opening area it gives the orifice
(eqs. 2.6-2.7) and its state derivatives.  A valve at one of its stops is frozen here; when it
reaches or leaves one is :mod:`smoothride.kernel.events`' business.

Every function reads its arrays at an offset and a stride, as :mod:`smoothride.kernel.model` says:
entry ``k`` of the parameter vector of a case is ``p[pi + k * n]``.
"""

from __future__ import annotations

from smoothride.kernel.compiler import HOT, njit
from smoothride.kernel.layout import (
    FREE,
    N_VALVE_PARAMS,
    P_VALVE1,
    V_ATH,
    V_CM,
    V_FVC,
    V_FVR,
    V_ON,
    V_P,
    V_RMAX,
    V_W2,
)


@njit(**HOT)
def valve_acceleration(p, pi, n, base, direction, r, vr, wheel_acc, v_rel):
    """Acceleration of a free valve, eq. 2.8 divided by M [m/s^2].

    ``direction`` is +1 for the valve opened by upward wheel acceleration (eq. 2.8 as printed)
    and -1 for its mirror image opened by downward acceleration.

    Parameters
    ----------
    p : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them]; entry ``k`` of the case
        at ``p[pi + k * n]``.
    pi : int
        Offset of the case's entry 0 in ``p``.
    n : int
        Stride between the entries of one case in every array passed (1 for a single case, ``LANES`` in the
        batch kernel).
    base : int
        Index of the valve's block in ``p`` (``P_VALVE1`` or ``P_VALVE2``).
    direction : float
        +1.0 for the upward valve, -1.0 for the down valve [-].
    r : float
        Valve opening r [m].
    vr : float
        Valve velocity r' [m/s].
    wheel_acc : float
        Wheel acceleration y'' [m/s^2].
    v_rel : float
        Relative velocity V = y' - x' [m/s], positive in compression.

    Returns
    -------
    acc : float
        r'' [m/s^2].
    """
    u = direction * v_rel
    fv_open = p[pi + (base + V_FVC) * n]
    fv_shut = p[pi + (base + V_FVR) * n]
    fv = fv_open if u > 0.0 else fv_shut
    # the wheel's acceleration is added last: it comes last in the chain of the right-hand side
    rest = fv * u * abs(u) - p[pi + (base + V_ATH) * n] - p[pi + (base + V_CM) * n] * vr - p[pi + (base + V_W2) * n] * r
    return direction * wheel_acc + rest


@njit(**HOT)
def valve_area(p, pi, n, base, r, vr, mode):
    """Orifice area a valve adds [m^2] and its rate [m^2/s] (eqs. 2.6-2.7); zeros without it.

    Parameters
    ----------
    p : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them]; entry ``k`` of the case
        at ``p[pi + k * n]``.
    pi : int
        Offset of the case's entry 0 in ``p``.
    n : int
        Stride between the entries of one case in every array passed (1 for a single case, ``LANES`` in the
        batch kernel).
    base : int
        Index of the valve's block in ``p`` (``P_VALVE1`` or ``P_VALVE2``).
    r : float
        Valve opening r [m].
    vr : float
        Valve velocity r' [m/s].
    mode : int
        The valve's mode (``FREE`` or at a stop).

    Returns
    -------
    area : float
        Orifice area the valve adds Av [m^2].
    rate : float
        Its rate Av' [m^2/s].
    """
    on = p[pi + (base + V_ON) * n]
    gain = p[pi + (base + V_P) * n]
    r_max = p[pi + (base + V_RMAX) * n]
    area = gain * min(max(r, 0.0), r_max)
    moving = mode == FREE and r > 0.0 and r < r_max
    rate = gain * vr if moving else 0.0
    if on > 0.0:
        return area, rate
    return 0.0, 0.0


@njit(**HOT)
def valve_rhs(p, pi, n, j, r, vr, mode, wheel_acc, v_rel):
    """``(r', vr')`` of valve ``j``: eq. 2.8 when free, frozen at a stop or without a valve.

    Parameters
    ----------
    p : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them]; entry ``k`` of the case
        at ``p[pi + k * n]``.
    pi : int
        Offset of the case's entry 0 in ``p``.
    n : int
        Stride between the entries of one case in every array passed (1 for a single case, ``LANES`` in the
        batch kernel).
    j : int
        The valve: 0 (opened by upward wheel acceleration) or 1 (its mirror image).
    r : float
        Valve opening r [m].
    vr : float
        Valve velocity r' [m/s].
    mode : int
        The valve's mode (``FREE`` or at a stop).
    wheel_acc : float
        Wheel acceleration y'' [m/s^2].
    v_rel : float
        Relative velocity V = y' - x' [m/s], positive in compression.

    Returns
    -------
    dr : float
        r' [m/s].
    dvr : float
        r'' [m/s^2].
    """
    base = P_VALVE1 + j * N_VALVE_PARAMS
    on = p[pi + (base + V_ON) * n]
    acc = valve_acceleration(p, pi, n, base, 1.0 - 2.0 * j, r, vr, wheel_acc, v_rel)
    if on > 0.0 and mode == FREE:
        return vr, acc
    return 0.0, 0.0

