"""Valve stops as events: where a valve reaches a stop or leaves it, and what happens there.

The stops bound the valve's travel, 0 <= r <= r_max, that eqs. 2.6-2.7 clip the orifice area to;
between them the valve obeys eq. 2.8 (:func:`smoothride.kernel.valve.valve_acceleration`).  A
free valve that reaches a stop has its velocity zeroed and is held there (mode ``AT_*_STOP``)
until the net force on it points away from the stop.  The integrators locate each event inside
the step (cubic Hermite interpolation of r, or linear interpolation of the release force) and
split the step there (:func:`smoothride.kernel.rk4.event_step`), so stops cost accuracy only in
the event time, not in the order of the method.

The semi-active laws' switches, located the same way, are :mod:`smoothride.kernel.switches`';
:func:`has_event` and :func:`initial_modes` ask both.
"""

from __future__ import annotations

import math

import numpy as np

from smoothride.kernel.compiler import HOT, LANE, njit
from smoothride.kernel.layout import (
    AT_CLOSED_STOP,
    AT_OPEN_STOP,
    DAMPER_SEMI_ACTIVE,
    FREE,
    N_OUTPUTS,
    N_STATES,
    N_VALVE_PARAMS,
    N_VALVES,
    O_ACC_WHEEL,
    P_CMIN,
    P_KIND,
    P_VALVE1,
    S_COEFF,
    S_R1,
    S_VX,
    S_VY,
    S_X,
    S_Y,
    V_ON,
    V_RMAX,
)
from smoothride.kernel.model import evaluate
from smoothride.kernel.switches import CROSSING_ITERATIONS, commanded, switch_pending
from smoothride.kernel.valve import valve_acceleration

#: events handled within one step before the free valves are put back on their stops
MAX_EVENTS_PER_STEP = 8


#: a free valve counts as reaching a stop only past this fraction of r_max beyond it, so that
#: rounding right after a release does not re-trigger the stop it just left
STOP_TOLERANCE = 1e-10


@njit(**HOT)
def _margin(s, si, mode_j, j, p, pi, n, wheel_acc):
    """Release margin of valve ``j`` at stop ``mode_j`` at state ``s`` whose wheel
    acceleration is ``wheel_acc`` [m/s^2]."""
    base = P_VALVE1 + j * N_VALVE_PARAMS
    ir = S_R1 + 2 * j
    acc = valve_acceleration(p, pi, n, base, 1.0 - 2.0 * j, s[si + ir * n], 0.0, wheel_acc,
                             s[si + S_VY * n] - s[si + S_VX * n])
    return acc if mode_j == AT_CLOSED_STOP else -acc


@njit(**HOT)
def _release_at(o, oi, s, si, mode_j, j, p, pi, n):
    """Release margin of valve ``j`` at stop ``mode_j`` from evaluated outputs ``o`` at ``s``."""
    return _margin(s, si, mode_j, j, p, pi, n, o[oi + O_ACC_WHEEL * n])


@njit(**HOT)
def _release_from(o, s, mode, j, p):
    """Release margin of valve ``j`` from already evaluated outputs ``o`` at state ``s``."""
    return _release_at(o, 0, s, 0, mode[j], j, p, 0, 1)


@njit(**HOT)
def _leaves_travel(r, r_max):
    """Whether a free valve at opening ``r`` has gone past one of its stops."""
    return r < -STOP_TOLERANCE * r_max or r > (1.0 + STOP_TOLERANCE) * r_max


@njit(**LANE)
def has_event(o, oi, s, si, mode, mi, p, pi, n, two_valves, concepts):
    """Whether a step ending at ``s`` (outputs ``o``) crosses a stop or a release of any valve,
    or (with ``concepts``) a switch of a semi-active law (:func:`switch_pending`).

    The test of :func:`first_event` on the whole step, without locating the event: a free
    valve past a stop, or a valve at a stop that the forces now push away from it.
    ``two_valves`` as in :func:`~smoothride.kernel.model.evaluate_at`.

    Parameters
    ----------
    o : ndarray
        Outputs at the step's end [SI, entry by entry as smoothride.kernel.layout lists them]; entry ``k`` at
        ``o[oi + k * n]``.
    oi : int
        Offset of the case's outputs in ``o``.
    s : ndarray
        State at the step's end [SI, entry by entry as smoothride.kernel.layout lists them]; entry ``k`` at
        ``s[si + k * n]``.
    si : int
        Offset of the case's state in ``s``.
    mode : ndarray of int
        The modes held: one per valve (``FREE``, ``AT_CLOSED_STOP``, ``AT_OPEN_STOP``), or a semi-active
        damper's branch and rate regime; entry ``j`` at ``mode[mi + j * n]``.
    mi : int
        Offset of the case's modes in ``mode``.
    p : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them]; entry ``k`` of the case
        at ``p[pi + k * n]``.
    pi : int
        Offset of the case's entry 0 in ``p``.
    n : int
        Stride between the entries of one case in every array passed (1 for a single case, ``LANES`` in the
        batch kernel).
    two_valves : bool
        Whether the second (down) valve may exist (see :func:`~smoothride.kernel.model.evaluate_at`).
    concepts : True or None
        True if semi-active switches are tested too; None compiles that test out.

    Returns
    -------
    event : bool
        Whether the step has an event.
    """
    hit = False
    for j in range(N_VALVES if two_valves else 1):
        base = P_VALVE1 + j * N_VALVE_PARAMS
        on = p[pi + (base + V_ON) * n]
        r_max = p[pi + (base + V_RMAX) * n]
        mode_j = mode[mi + j * n]
        crossed = _leaves_travel(s[si + (S_R1 + 2 * j) * n], r_max)
        released = _release_at(o, oi, s, si, mode_j, j, p, pi, n) > 0.0
        hit_j = crossed if mode_j == FREE else released
        hit = hit or (on > 0.0 and hit_j)
    if concepts is not None:
        hit = hit or switch_pending(s, si, mode, mi, o[oi + O_ACC_WHEEL * n], p, pi, n)
    return hit


@njit(**HOT)
def release_margin(t, s, mode, j, p, rt, rz, ds, o, concepts=True):
    """How hard the net force pushes valve ``j`` away from the stop it rests on [m/s^2].

    Positive means the valve leaves the stop.

    Parameters
    ----------
    t : float
        Time [s].
    s : ndarray
        State of one case [SI, entry by entry as smoothride.kernel.layout lists them] (``S_*``), shape
        ``(N_STATES,)``.
    mode : ndarray of int
        The modes held, shape ``(N_VALVES,)``: one per valve (``FREE``, ``AT_CLOSED_STOP``, ``AT_OPEN_STOP``),
        or a semi-active damper's branch and rate regime.
    j : int
        The valve: 0 (opened by upward wheel acceleration) or 1 (its mirror image).
    p : ndarray
        Packed parameters of one case [SI, entry by entry as smoothride.kernel.layout lists them], shape
        ``(N_PARAMS,)``.
    rt : ndarray
        Sample times of a sampled road [s] (not read for the other roads).
    rz : ndarray
        Road heights at ``rt`` [m].
    ds : ndarray
        Scratch for the state's derivative [SI per s, entry by entry as smoothride.kernel.layout lists the
        states].
    o : ndarray
        Scratch for the per-sample outputs [SI, entry by entry as smoothride.kernel.layout lists them].
    concepts : True or None, optional
        None compiles the damper concepts' code out (numba prunes a branch on an argument that is
        None before typing): every damper is then an orifice or inertial-valve damper.  Default True.

    Returns
    -------
    margin : float
        The valve's acceleration away from the stop [m/s^2].
    """
    evaluate(t, s, mode, p, rt, rz, ds, o, concepts)
    return _release_from(o, s, mode, j, p)


@njit(**HOT)
def land_on_stop(s, ir, r_max):
    """Put a free valve that reached a stop on it: its opening ``s[ir]`` on the stop it is
    at (whichever way it moves), its velocity ``s[ir + 1]`` zeroed.  Returns the valve's new
    mode.  The rule of every kernel (quarter car, rigid body) and solver.

    Parameters
    ----------
    s : ndarray
        State [SI, entry by entry as smoothride.kernel.layout lists them], changed in place.
    ir : int
        Index of the valve's opening in ``s``.
    r_max : float
        Travel to the open stop [m].

    Returns
    -------
    mode : int
        ``AT_CLOSED_STOP`` or ``AT_OPEN_STOP``.
    """
    closing = s[ir] < 0.5 * r_max
    s[ir] = 0.0 if closing else r_max
    s[ir + 1] = 0.0
    return AT_CLOSED_STOP if closing else AT_OPEN_STOP


@njit(**HOT)
def apply_stop_event(t, s, mode, j, p, rt, rz, ds, o, concepts=True):
    """Change valve ``j``'s mode at a located event (the rule both solvers use).

    A free valve reaching a stop lands on it with zero velocity and stays there unless the net
    force already pushes it away; a valve at a stop whose release force turned positive is freed.

    Parameters
    ----------
    t : float
        Time [s].
    s : ndarray
        State at the event [SI, entry by entry as smoothride.kernel.layout lists them], changed in place.
    mode : ndarray of int
        The valves' modes, changed in place.
    j : int
        The valve: 0 (opened by upward wheel acceleration) or 1 (its mirror image).
    p : ndarray
        Packed parameters of one case [SI, entry by entry as smoothride.kernel.layout lists them], shape
        ``(N_PARAMS,)``.
    rt : ndarray
        Sample times of a sampled road [s] (not read for the other roads).
    rz : ndarray
        Road heights at ``rt`` [m].
    ds : ndarray
        Scratch for the state's derivative [SI per s, entry by entry as smoothride.kernel.layout lists the
        states].
    o : ndarray
        Scratch for the per-sample outputs [SI, entry by entry as smoothride.kernel.layout lists them].
    concepts : True or None, optional
        None compiles the damper concepts' code out (numba prunes a branch on an argument that is
        None before typing): every damper is then an orifice or inertial-valve damper.  Default True.
    """
    if mode[j] == FREE:
        mode[j] = land_on_stop(s, S_R1 + 2 * j, p[P_VALVE1 + j * N_VALVE_PARAMS + V_RMAX])
        if release_margin(t, s, mode, j, p, rt, rz, ds, o, concepts) > 0.0:
            mode[j] = FREE
    else:
        mode[j] = FREE


@njit(cache=True, error_model="numpy")
def initial_modes(t, s, p, rt, rz, concepts=True):
    """Valve modes at the start: a closed valve stays on its stop unless pushed open.

    A semi-active damper's actuator starts at c_min (``s`` is set; what every law commands at
    rest), its modes at what the law commands there.

    Parameters
    ----------
    t : float
        Time [s].
    s : ndarray
        Initial state [SI, entry by entry as smoothride.kernel.layout lists them]; valves on a stop are put on
        it, a semi-active actuator at c_min.
    p : ndarray
        Packed parameters of one case [SI, entry by entry as smoothride.kernel.layout lists them], shape
        ``(N_PARAMS,)``.
    rt : ndarray
        Sample times of a sampled road [s] (not read for the other roads).
    rz : ndarray
        Road heights at ``rt`` [m].
    concepts : True or None, optional
        None compiles the damper concepts' code out (numba prunes a branch on an argument that is
        None before typing): every damper is then an orifice or inertial-valve damper.  Default True.

    Returns
    -------
    mode : ndarray of int
        The modes, shape ``(N_VALVES,)``.
    """
    if concepts is not None and p[P_KIND] == DAMPER_SEMI_ACTIVE:
        mode = np.zeros(N_VALVES, dtype=np.int64)
        s[S_COEFF] = p[P_CMIN]
        mode[0], mode[1] = commanded(s[S_X], s[S_VX], s[S_Y], s[S_VY], s[S_COEFF], p, 0, 1)
        return mode
    mode = np.zeros(N_VALVES, dtype=np.int64)
    ds = np.empty(N_STATES)
    o = np.empty(N_OUTPUTS)
    for j in range(N_VALVES):
        base = P_VALVE1 + j * N_VALVE_PARAMS
        ir = S_R1 + 2 * j
        if p[base + V_ON] > 0.0:
            if s[ir] <= 0.0 and s[ir + 1] <= 0.0:
                mode[j] = AT_CLOSED_STOP
                s[ir], s[ir + 1] = 0.0, 0.0
            elif s[ir] >= p[base + V_RMAX] and s[ir + 1] >= 0.0:
                mode[j] = AT_OPEN_STOP
                s[ir], s[ir + 1] = p[base + V_RMAX], 0.0
            if mode[j] != FREE and release_margin(t, s, mode, j, p, rt, rz, ds, o, concepts) > 0.0:
                mode[j] = FREE
    return mode


@njit(**HOT)
def _cubic_turning_points(a, b, c):
    """The roots of a theta^2 + b theta + c (the cubic's slope) inside (0, 1), in order;
    2.0 for each one that is not there."""
    t1, t2 = 2.0, 2.0
    if a == 0.0:
        if b != 0.0:
            t1 = -c / b
    else:
        disc = b * b - 4.0 * a * c
        if disc >= 0.0:
            q = -0.5 * (b + math.copysign(math.sqrt(disc), b))
            t1 = q / a
            t2 = c / q if q != 0.0 else t1
    t1 = t1 if 0.0 < t1 < 1.0 else 2.0
    t2 = t2 if 0.0 < t2 < 1.0 else 2.0
    return min(t1, t2), max(t1, t2)


@njit(**HOT)
def _hermite_crossing(r0, m0, r1, m1, level):
    """The first theta in [0, 1] where the cubic Hermite interpolant of r reaches ``level``.

    ``r0`` and ``r1`` are r at the ends of the step, ``r1`` past ``level`` (the stop the valve
    went through), ``m0`` and ``m1`` the slopes dr/dtheta there (velocity times step).  0 when
    the interpolant starts on the level heading out, or already past it (a free valve may lie
    within the stop tolerance past it).  The cubic is monotone between its turning points, so
    the first piece whose end is past the level holds the first crossing, alone: Newton's
    method finds it, kept inside that piece (a bisection where a step would leave it), from
    the linear interpolation of the piece's ends, to a step below 1e-15 (theta is the
    fraction of the step, so that is about the rounding of the event time).
    """
    # the interpolant in powers of theta, minus the level
    c0 = r0 - level
    c2 = 3.0 * (r1 - r0) - 2.0 * m0 - m1
    c3 = 2.0 * (r0 - r1) + m0 + m1
    past_positive = r1 > level
    # the side the interpolant starts on, or heads to from the level
    lead = c0 if c0 != 0.0 else (m0 if m0 != 0.0 else (c2 if c2 != 0.0 else c3))
    start_positive = lead > 0.0
    if start_positive == past_positive:
        return 0.0
    lo, f_lo = 0.0, c0
    hi, f_hi = 1.0, r1 - level
    t1, t2 = _cubic_turning_points(3.0 * c3, 2.0 * c2, m0)
    for t in (t1, t2):
        if t < 1.0:
            f_t = ((c3 * t + c2) * t + m0) * t + c0
            if f_t == 0.0:
                return t
            if (f_t > 0.0) != start_positive:
                hi, f_hi = t, f_t
                break
            lo, f_lo = t, f_t
    th = lo + (hi - lo) * f_lo / (f_lo - f_hi) if f_lo != 0.0 else 0.5 * (lo + hi)
    for _ in range(CROSSING_ITERATIONS):
        f = ((c3 * th + c2) * th + m0) * th + c0
        if f == 0.0:
            return th
        if (f > 0.0) == start_positive:
            lo = th
        else:
            hi = th
        slope = (3.0 * c3 * th + 2.0 * c2) * th + m0
        new = th - f / slope
        if not (new > lo and new < hi):  # outside the piece, or not finite (zero slope)
            new = 0.5 * (lo + hi)
        if abs(new - th) <= 1e-15:
            return new
        th = new
    return hi


@njit(**HOT)
def stop_fraction(r0, v0, r1, v1, r_max, h):
    """Fraction of a step of size ``h`` at which a free valve, at opening ``r0`` with velocity
    ``v0`` at its start and ``r1``, ``v1`` at its end, reaches the stop it went past (the
    first crossing of the cubic Hermite interpolant); 2.0 if it stays within its travel.
    The rule of every kernel (quarter car, rigid body).

    Parameters
    ----------
    r0 : float
        Opening at the step's start [m].
    v0 : float
        Valve velocity at the step's start [m/s].
    r1 : float
        Opening at the step's end [m].
    v1 : float
        Valve velocity at the step's end [m/s].
    r_max : float
        Travel to the open stop [m].
    h : float
        Step size [s].

    Returns
    -------
    theta : float
        Fraction of the step [-]; 2.0 without a stop.
    """
    if not _leaves_travel(r1, r_max):
        return 2.0
    level = 0.0 if r1 < 0.0 else r_max
    return _hermite_crossing(r0, v0 * h, r1, v1 * h, level)


@njit(**HOT)
def release_fraction(g0, g1):
    """Fraction of a step at which a valve leaves its stop: where the linear interpolant of
    its release margin, ``g0`` at the start and ``g1`` > 0 at the end, turns positive (0 if
    it already was).  The rule of every kernel (quarter car, rigid body).

    Parameters
    ----------
    g0 : float
        Release margin at the step's start [m/s^2].
    g1 : float
        Release margin at the step's end, positive [m/s^2].

    Returns
    -------
    theta : float
        Fraction of the step [-].
    """
    return 0.0 if g0 >= 0.0 else g0 / (g0 - g1)


@njit(**HOT)
def clamp_valves(s, mode, p):
    """Put free valves that left their travel back on the stop (last resort after many events).

    Parameters
    ----------
    s : ndarray
        State [SI, entry by entry as smoothride.kernel.layout lists them], changed in place.
    mode : ndarray of int
        The modes held, shape ``(N_VALVES,)``: one per valve (``FREE``, ``AT_CLOSED_STOP``, ``AT_OPEN_STOP``),
        or a semi-active damper's branch and rate regime.
    p : ndarray
        Packed parameters of one case [SI, entry by entry as smoothride.kernel.layout lists them], shape
        ``(N_PARAMS,)``.
    """
    for j in range(N_VALVES):
        base = P_VALVE1 + j * N_VALVE_PARAMS
        ir = S_R1 + 2 * j
        if p[base + V_ON] > 0.0 and mode[j] == FREE:
            if s[ir] < 0.0:
                s[ir], s[ir + 1] = 0.0, 0.0
            elif s[ir] > p[base + V_RMAX]:
                s[ir], s[ir + 1] = p[base + V_RMAX], 0.0


@njit(**LANE)
def first_event(s, k1, mode, remaining, p, out, o):
    """The first valve event inside the step of size ``remaining`` from ``s`` (derivative
    ``k1``) to ``out`` (outputs ``o`` there): ``(theta, j)``, the fraction of the step and the
    valve, or ``(2.0, -1)`` without one.

    A free valve past a stop reaches it where the cubic Hermite interpolant of its opening
    does; a valve at a stop leaves it where the linear interpolant of its release margin
    turns positive.  Ties go to the first valve.

    Parameters
    ----------
    s : ndarray
        State at the step's start [SI, entry by entry as smoothride.kernel.layout lists them].
    k1 : ndarray
        The derivative at the start of the step [SI per s, entry by entry as smoothride.kernel.layout lists
        the states].
    mode : ndarray of int
        The modes held, shape ``(N_VALVES,)``: one per valve (``FREE``, ``AT_CLOSED_STOP``, ``AT_OPEN_STOP``),
        or a semi-active damper's branch and rate regime.
    remaining : float
        Step size [s].
    p : ndarray
        Packed parameters of one case [SI, entry by entry as smoothride.kernel.layout lists them], shape
        ``(N_PARAMS,)``.
    out : ndarray
        State at the step's end [SI, entry by entry as smoothride.kernel.layout lists them].
    o : ndarray
        Outputs at the step's end [SI, entry by entry as smoothride.kernel.layout lists them].

    Returns
    -------
    theta : float
        Fraction of the step [-]; 2.0 without an event.
    j : int
        The valve; -1 without an event.
    """
    theta = 2.0
    which = -1
    for j in range(N_VALVES):
        base = P_VALVE1 + j * N_VALVE_PARAMS
        if p[base + V_ON] <= 0.0:
            continue
        ir = S_R1 + 2 * j
        r_max = p[base + V_RMAX]
        th = 2.0
        if mode[j] == FREE:
            th = stop_fraction(s[ir], s[ir + 1], out[ir], out[ir + 1], r_max, remaining)
        else:
            g1 = _release_from(o, out, mode, j, p)
            if g1 > 0.0:
                th = release_fraction(_margin(s, 0, mode[j], j, p, 0, 1, k1[S_VY]), g1)
        if th < theta:
            theta = th
            which = j
    return theta, which

