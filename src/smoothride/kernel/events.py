"""Valve stops as events: where a valve reaches a stop or leaves it, and what happens there.

The stops bound the valve's travel, 0 <= r <= r_max, that eqs. 2.6-2.7 clip the orifice area to;
between them the valve obeys eq. 2.8 (:func:`smoothride.kernel.model.valve_acceleration`).  A
free valve that reaches a stop has its velocity zeroed and is held there (mode ``AT_*_STOP``)
until the net force on it points away from the stop.  The integrators locate each event inside
the step (cubic Hermite interpolation of r, or linear interpolation of the release force) and
split the step there (:func:`smoothride.kernel.rk4.event_step`), so stops cost accuracy only in
the event time, not in the order of the method.

A semi-active damper's law switches the same way: its branch and rate regime (the modes) are
held within a step, and where the law commands another (:func:`switch_pending`) the step is
split at the switch (:func:`first_switch`), located on the cubic Hermite interpolant of the
states, so that every piece of a step integrates a smooth right-hand side.  Where an
acceleration-driven law's switching surface attracts from both sides, the switch enters a
sliding mode instead (``SA_SLIDE``), left where the equivalent control reaches a branch's rate
(:func:`transition`; the equations in :func:`smoothride.kernel.concepts.sliding_rate`).
"""

from __future__ import annotations

import math

import numpy as np

from smoothride.kernel.compiler import HOT, LANE, njit
from smoothride.kernel.concepts import law_branch, rate_regime, sliding_branch, surface_slope
from smoothride.kernel.layout import (
    AT_CLOSED_STOP,
    AT_OPEN_STOP,
    DAMPER_SEMI_ACTIVE,
    FREE,
    LAW_ADD,
    LAW_SH_ADD,
    N_OUTPUTS,
    N_STATES,
    N_VALVE_PARAMS,
    N_VALVES,
    O_ACC_WHEEL,
    P_CMAX,
    P_CMIN,
    P_INV_M1,
    P_INV_M2,
    P_K,
    P_KIND,
    P_LAW,
    P_M1,
    P_VALVE1,
    RATE_FREE,
    S_COEFF,
    S_R1,
    S_VX,
    S_VY,
    S_X,
    S_Y,
    SA_MAX,
    SA_SLIDE,
    V_ON,
    V_RMAX,
)
from smoothride.kernel.model import (
    body_acceleration,
    evaluate,
    road_height,
    tire_force,
    valve_acceleration,
    wheel_acceleration,
)

#: events handled within one step before the free valves are put back on their stops
MAX_EVENTS_PER_STEP = 8
#: a free valve counts as reaching a stop only past this fraction of r_max beyond it, so that
#: rounding right after a release does not re-trigger the stop it just left
STOP_TOLERANCE = 1e-10
#: iterations of the crossing search: Newton's steps typically need 2 to 8, bisections (near a
#: tangency) up to about 55
_CROSSING_ITERATIONS = 64
#: sub-intervals of a step searched in order for the first semi-active switch
_SWITCH_SAMPLES = 8
#: an acceleration-driven law's state lies on its switching surface where |s| is below this
#: fraction of the size of the terms of s (a few thousand roundings; see :func:`transition`)
SURFACE_TOLERANCE = 1e-12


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
    for _ in range(_CROSSING_ITERATIONS):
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


# --- semi-active switches -----------------------------------------------------------------


@njit(**HOT)
def commanded(x, vx, y, vy, c, p, pi, n):
    """``(branch, regime)`` the semi-active law commands at a state (body and wheel
    displacements and velocities, actual coefficient ``c``): the law at the state's own body
    acceleration (eq. 2.1 with F = c V), then the rate limit's regime under that branch.

    Parameters
    ----------
    x : float
        Body displacement x from static equilibrium [m].
    vx : float
        Body velocity x' [m/s].
    y : float
        Wheel displacement y from static equilibrium [m].
    vy : float
        Wheel velocity y' [m/s].
    c : float
        Actual damping coefficient c [N s/m].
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
    branch : int
        The branch to hold (``SA_MIN``, ``SA_MAX``, ``SA_FOLLOW`` or ``SA_SLIDE``).
    regime : int
        The rate limit's regime to hold (``RATE_FREE``, ``RATE_UP`` or ``RATE_DOWN``).
    """
    v_rel = vy - vx
    ax = body_acceleration(c * v_rel, p[pi + P_K * n] * (y - x), p[pi + P_INV_M1 * n])
    branch = law_branch(vx, vy, ax, p, pi, n)
    return branch, rate_regime(branch, vx, vy, c, p, pi, n)


@njit(**HOT)
def transition(x, vx, y, vy, c, ay, held, p, pi, n):
    """``(branch, regime)`` of a semi-active damper at a state (body and wheel displacements and
    velocities, actual coefficient ``c``, wheel acceleration ``ay``) with branch ``held``: the
    modes to hold from there.

    Off the sliding mode, the law's own (:func:`commanded`), except where an acceleration-driven
    law commands another branch than ``held`` on its switching surface s = 0, to rounding
    (|s| <= ``SURFACE_TOLERANCE`` times the size of its terms: where the crossing is located, or
    a slide has just ended, :func:`leave_surface`).  There the branches' fields decide
    (:func:`~smoothride.kernel.concepts.sliding_branch`): both pushing back onto the surface,
    ``SA_SLIDE`` (rate regime ``RATE_FREE``); both carrying the state to one side, that side's
    branch (``held`` itself where the state lies a rounding error on the far side while being
    carried to the held side: no switch, so no chatter).
    While sliding, ``SA_SLIDE`` as long as the equivalent control lies between the branches'
    rates, else the branch on the side the state leaves to, with its rate regime.

    Parameters
    ----------
    x : float
        Body displacement x from static equilibrium [m].
    vx : float
        Body velocity x' [m/s].
    y : float
        Wheel displacement y from static equilibrium [m].
    vy : float
        Wheel velocity y' [m/s].
    c : float
        Actual damping coefficient c [N s/m].
    ay : float
        Wheel acceleration y'' [m/s^2].
    held : int
        The branch held.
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
    branch : int
        The branch to hold (``SA_MIN``, ``SA_MAX``, ``SA_FOLLOW`` or ``SA_SLIDE``).
    regime : int
        The rate limit's regime to hold (``RATE_FREE``, ``RATE_UP`` or ``RATE_DOWN``).
    """
    v_rel = vy - vx
    ax = body_acceleration(c * v_rel, p[pi + P_K * n] * (y - x), p[pi + P_INV_M1 * n])
    if held == SA_SLIDE:
        branch = sliding_branch(vx, v_rel, c, ax, ay, p, pi, n)
        if branch == SA_SLIDE:
            return SA_SLIDE, RATE_FREE
        return branch, rate_regime(branch, vx, vy, c, p, pi, n)
    branch = law_branch(vx, vy, ax, p, pi, n)
    law = p[pi + P_LAW * n]
    if branch != held and (law == LAW_ADD or law == LAW_SH_ADD):
        mu = surface_slope(p, pi, n)
        spring = p[pi + P_K * n] * (y - x)
        scale = (abs(c * v_rel) + abs(spring)) * p[pi + P_INV_M1 * n] + mu * abs(vx)
        if abs(ax + mu * vx) <= SURFACE_TOLERANCE * scale:  # on the surface s = 0, to rounding
            branch = sliding_branch(vx, v_rel, c, ax, ay, p, pi, n)
            if branch == SA_SLIDE:
                return SA_SLIDE, RATE_FREE
    return branch, rate_regime(branch, vx, vy, c, p, pi, n)


@njit(**HOT)
def leave_surface(s, branch, p):
    """Put a state where a slide ends just on the side of the switching surface s = x'' + mu x'
    = 0 that it leaves to, ``branch`` (``SA_MAX`` or ``SA_MIN``): its coefficient c made
    (m1 (s* - mu x') - k (y - x)) / V with |s*| four times :data:`SURFACE_TOLERANCE` times the
    size of the terms of s, on that side (within c_min..c_max).

    The integrators keep s at zero only to their truncation error, and where a slide ends the
    branch's field is tangent to the surface: left as it is, the state may lie on the far side,
    where the law commands the other branch.  This moves c by that error (and a few thousand
    roundings), so that the law commands ``branch`` from the start.

    Parameters
    ----------
    s : ndarray
        State of one case [SI, entry by entry as smoothride.kernel.layout lists them], its coefficient changed
        in place.
    branch : int
        ``SA_MAX`` or ``SA_MIN``: the side left to.
    p : ndarray
        Packed parameters of one case [SI, entry by entry as smoothride.kernel.layout lists them], shape
        ``(N_PARAMS,)``.
    """
    v_rel = s[S_VY] - s[S_VX]
    if v_rel == 0.0:
        return
    mu = surface_slope(p, 0, 1)
    spring = p[P_K] * (s[S_Y] - s[S_X])
    scale = (abs(s[S_COEFF] * v_rel) + abs(spring)) * p[P_INV_M1] + mu * abs(s[S_VX])
    side = 4.0 * SURFACE_TOLERANCE * scale
    # the law commands c_max where -s V > 0
    target = -math.copysign(side, v_rel) if branch == SA_MAX else math.copysign(side, v_rel)
    c = (p[P_M1] * (target - mu * s[S_VX]) - spring) / v_rel
    s[S_COEFF] = min(max(c, p[P_CMIN]), p[P_CMAX])


@njit(**LANE)
def switch_pending(s, si, mode, mi, ay, p, pi, n):
    """Whether a semi-active damper at state ``s`` (wheel acceleration ``ay``) is to hold other
    modes than the ``mode`` held (:func:`transition`; False for every other damper): the switch
    test of a whole step.

    Parameters
    ----------
    s : ndarray
        State [SI, entry by entry as smoothride.kernel.layout lists them] (``S_*``); entry ``k`` at ``s[si + k
        * n]``.
    si : int
        Offset of the case's state in ``s``.
    mode : ndarray of int
        The modes held: one per valve (``FREE``, ``AT_CLOSED_STOP``, ``AT_OPEN_STOP``), or a semi-active
        damper's branch and rate regime; entry ``j`` at ``mode[mi + j * n]``.
    mi : int
        Offset of the case's modes in ``mode``.
    ay : float
        Wheel acceleration y'' [m/s^2].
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
    pending : bool
        Whether the modes change.
    """
    if p[pi + P_KIND * n] != DAMPER_SEMI_ACTIVE:
        return False
    branch, regime = transition(s[si + S_X * n], s[si + S_VX * n], s[si + S_Y * n], s[si + S_VY * n],
                                s[si + S_COEFF * n], ay, mode[mi], p, pi, n)
    return branch != mode[mi] or regime != mode[mi + n]


@njit(**HOT)
def _hermite(theta, a0, d0, a1, d1, h):
    """The cubic Hermite interpolant at ``theta`` of a state going from ``a0`` (slope ``d0``)
    to ``a1`` (slope ``d1``) over a step ``h``; exactly ``a1`` at ``theta = 1``."""
    t2 = theta * theta
    t3 = t2 * theta
    return ((2.0 * t3 - 3.0 * t2 + 1.0) * a0 + (t3 - 2.0 * t2 + theta) * h * d0
            + (3.0 * t2 - 2.0 * t3) * a1 + (t3 - t2) * h * d1)


@njit(**HOT)
def _transition_within(theta, t, s, k1, out, ds, h, mode, p, rt, rz):
    """:func:`transition` on the cubic Hermite interpolant of the step's states at ``theta``
    (the wheel's acceleration from eq. 2.2 there, with the road at ``t + theta h``)."""
    x = _hermite(theta, s[S_X], k1[S_X], out[S_X], ds[S_X], h)
    vx = _hermite(theta, s[S_VX], k1[S_VX], out[S_VX], ds[S_VX], h)
    y = _hermite(theta, s[S_Y], k1[S_Y], out[S_Y], ds[S_Y], h)
    vy = _hermite(theta, s[S_VY], k1[S_VY], out[S_VY], ds[S_VY], h)
    c = _hermite(theta, s[S_COEFF], k1[S_COEFF], out[S_COEFF], ds[S_COEFF], h)
    tire, _, _ = tire_force(road_height(t + theta * h, p, 0, 1, rt, rz), y, p, 0, 1, True)
    ay = wheel_acceleration(tire, p[P_K] * (y - x), c * (vy - vx), p[P_INV_M2])
    return transition(x, vx, y, vy, c, ay, mode[0], p, 0, 1)


@njit(**HOT)
def first_switch(t, s, k1, out, ds, mode, h, p, rt, rz):
    """Where in a step of size ``h`` from ``(t, s)`` (derivative ``k1``) to ``out`` (``ds``) the
    semi-active damper is first to hold other modes than ``mode`` (the step's end is,
    :func:`switch_pending`): ``(theta, branch, regime)``, the fraction of the step just past the
    switch and the modes to hold there (:func:`transition`: a switch, or the start or the end of
    a slide).

    The states are interpolated by cubic Hermite polynomials (fourth-order accurate, like the
    step), the first of eight sub-intervals whose end commands otherwise is bisected to a
    width of 1e-15 (about the rounding of the event time).

    Parameters
    ----------
    t : float
        Time [s].
    s : ndarray
        State at the step's start [SI, entry by entry as smoothride.kernel.layout lists them].
    k1 : ndarray
        The derivative at the start of the step [SI per s, entry by entry as smoothride.kernel.layout lists
        the states].
    out : ndarray
        State at the step's end [SI, entry by entry as smoothride.kernel.layout lists them].
    ds : ndarray
        The derivative at the step's end [SI per s, entry by entry as smoothride.kernel.layout lists the
        states].
    mode : ndarray of int
        The modes held, shape ``(N_VALVES,)``: one per valve (``FREE``, ``AT_CLOSED_STOP``, ``AT_OPEN_STOP``),
        or a semi-active damper's branch and rate regime.
    h : float
        Step size [s].
    p : ndarray
        Packed parameters of one case [SI, entry by entry as smoothride.kernel.layout lists them], shape
        ``(N_PARAMS,)``.
    rt : ndarray
        Sample times of a sampled road [s] (not read for the other roads).
    rz : ndarray
        Road heights at ``rt`` [m].

    Returns
    -------
    theta : float
        Fraction of the step [-].
    branch : int
        The branch to hold (``SA_MIN``, ``SA_MAX``, ``SA_FOLLOW`` or ``SA_SLIDE``).
    regime : int
        The rate limit's regime to hold (``RATE_FREE``, ``RATE_UP`` or ``RATE_DOWN``).
    """
    lo, hi = 0.0, 1.0
    for i in range(1, _SWITCH_SAMPLES):
        theta = i / _SWITCH_SAMPLES
        branch, regime = _transition_within(theta, t, s, k1, out, ds, h, mode, p, rt, rz)
        if branch != mode[0] or regime != mode[1]:
            hi = theta
            break
        lo = theta
    for _ in range(_CROSSING_ITERATIONS):
        if hi - lo <= 1e-15:
            break
        mid = 0.5 * (lo + hi)
        branch, regime = _transition_within(mid, t, s, k1, out, ds, h, mode, p, rt, rz)
        if branch != mode[0] or regime != mode[1]:
            hi = mid
        else:
            lo = mid
    branch, regime = _transition_within(hi, t, s, k1, out, ds, h, mode, p, rt, rz)
    return hi, branch, regime


@njit(**HOT)
def switch_margin(t, s, mode, p, rt, rz, ds, o):
    """+1 where the semi-active damper at ``(t, s)`` is to hold other modes than ``mode``
    (:func:`switch_pending`), else -1: the adaptive solver's event function (located by
    bracketing).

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

    Returns
    -------
    margin : float
        +1.0 or -1.0 [-].
    """
    evaluate(t, s, mode, p, rt, rz, ds, o)
    return 1.0 if switch_pending(s, 0, mode, 0, o[O_ACC_WHEEL], p, 0, 1) else -1.0


@njit(**HOT)
def modes_at(t, s, mode, p, rt, rz, ds, o):
    """``(branch, regime)`` that :func:`transition` gives at ``(t, s)`` with ``mode`` held (the
    adaptive solver's rule just past a located switch).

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

    Returns
    -------
    branch : int
        The branch to hold (``SA_MIN``, ``SA_MAX``, ``SA_FOLLOW`` or ``SA_SLIDE``).
    regime : int
        The rate limit's regime to hold (``RATE_FREE``, ``RATE_UP`` or ``RATE_DOWN``).
    """
    evaluate(t, s, mode, p, rt, rz, ds, o)
    return transition(s[S_X], s[S_VX], s[S_Y], s[S_VY], s[S_COEFF], o[O_ACC_WHEEL], mode[0], p, 0, 1)
