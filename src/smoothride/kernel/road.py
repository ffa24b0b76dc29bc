"""The road under the wheel: height z(t) and rate z'(t) of the packed roads (step, ramp, bump,
sine and a sampled profile), compiled as every model's input.

Every function reads its arrays at an offset and a stride, as :mod:`smoothride.kernel.model` says:
entry ``k`` of the parameter vector of a case is ``p[pi + k * n]``.
"""

from __future__ import annotations

import math

from smoothride.kernel.compiler import HOT, njit
from smoothride.kernel.layout import (
    P_ROAD,
    R_HEIGHT,
    R_KIND,
    R_PHASE,
    R_RATE,
    R_T0,
    ROAD_BUMP,
    ROAD_RAMP,
    ROAD_SINE,
    ROAD_STEP,
)


@njit(**HOT)
def road_piecewise(t, kind, h, t0, rate):
    """Road height of the piecewise-constant/linear roads (step, ramp, bump), branch-free.

    Parameters
    ----------
    t : float
        Time [s].
    kind : int
        ``ROAD_STEP``, ``ROAD_RAMP`` or ``ROAD_BUMP``.
    h : float
        Step, ramp or bump height [m].
    t0 : float
        Start time [s].
    rate : float
        Ramp rise velocity [m/s]; bump duration [s]; not read for a step.

    Returns
    -------
    z : float
        Road height [m].
    """
    rise = rate * (t - t0)
    ramp = math.copysign(min(rise, abs(h)), h) if rise > 0.0 else 0.0
    step = h if t >= t0 else 0.0
    bump = h if (t >= t0 and t < t0 + rate) else 0.0
    return step if kind == ROAD_STEP else (ramp if kind == ROAD_RAMP else bump)


@njit(**HOT)
def road_height(t, p, pi, n, rt, rz):
    """Road height z(t) [m] under the wheel for the packed road at ``p[pi::n]``.

    Parameters
    ----------
    t : float
        Time [s].
    p : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them]; entry ``k`` of the case
        at ``p[pi + k * n]``.
    pi : int
        Offset of the case's entry 0 in ``p``.
    n : int
        Stride between the entries of one case in every array passed (1 for a single case, ``LANES`` in the
        batch kernel).
    rt : ndarray
        Sample times of a sampled road [s] (not read for the other roads).
    rz : ndarray
        Road heights at ``rt`` [m].

    Returns
    -------
    z : float
        Road height z(t) [m].
    """
    b = P_ROAD
    kind = int(p[pi + (b + R_KIND) * n])
    h = p[pi + (b + R_HEIGHT) * n]
    t0 = p[pi + (b + R_T0) * n]
    rate = p[pi + (b + R_RATE) * n]
    if kind == ROAD_SINE:
        phase = p[pi + (b + R_PHASE) * n]
        return h * math.sin(rate * (t - t0) + phase) if t >= t0 else h * math.sin(phase)
    if kind == ROAD_STEP or kind == ROAD_RAMP or kind == ROAD_BUMP:
        return road_piecewise(t, kind, h, t0, rate)
    return _interpolate(t, rt, rz)


@njit(**HOT)
def _interpolate(t, rt, rz):
    """Linear interpolation of samples ``(rt, rz)`` at ``t``, held at the ends (bisection)."""
    n = rt.shape[0]
    if t <= rt[0]:
        return rz[0]
    if t >= rt[n - 1]:
        return rz[n - 1]
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if rt[mid] <= t:
            lo = mid
        else:
            hi = mid
    w = (t - rt[lo]) / (rt[hi] - rt[lo])
    return rz[lo] + w * (rz[hi] - rz[lo])


@njit(**HOT)
def road_rate(t, p, pi, n, rt, rz):
    """Road velocity z'(t) [m/s] of the packed road at ``p[pi::n]`` (0 at a step's jump: its
    impulse is not a rate).  Only the parallel inerter's jerk needs it.

    Parameters
    ----------
    t : float
        Time [s].
    p : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them]; entry ``k`` of the case
        at ``p[pi + k * n]``.
    pi : int
        Offset of the case's entry 0 in ``p``.
    n : int
        Stride between the entries of one case in every array passed (1 for a single case, ``LANES`` in the
        batch kernel).
    rt : ndarray
        Sample times of a sampled road [s] (not read for the other roads).
    rz : ndarray
        Road heights at ``rt`` [m].

    Returns
    -------
    zr : float
        Road velocity z'(t) [m/s].
    """
    b = P_ROAD
    kind = int(p[pi + (b + R_KIND) * n])
    h = p[pi + (b + R_HEIGHT) * n]
    t0 = p[pi + (b + R_T0) * n]
    rate = p[pi + (b + R_RATE) * n]
    if kind == ROAD_SINE:
        phase = p[pi + (b + R_PHASE) * n]
        return h * rate * math.cos(rate * (t - t0) + phase) if t >= t0 else 0.0
    if kind == ROAD_RAMP:
        rise = rate * (t - t0)
        return math.copysign(rate, h) if (rise > 0.0 and rise < abs(h)) else 0.0
    if kind == ROAD_STEP or kind == ROAD_BUMP:
        return 0.0
    m = rt.shape[0]
    if t < rt[0] or t >= rt[m - 1]:
        return 0.0
    lo, hi = 0, m - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if rt[mid] <= t:
            lo = mid
        else:
            hi = mid
    return (rz[hi] - rz[lo]) / (rt[hi] - rt[lo])

