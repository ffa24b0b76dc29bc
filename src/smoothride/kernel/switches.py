"""The semi-active laws' switches as events.

A semi-active damper's law switches as a valve meets its stops: its branch and rate regime (the
modes) are held within a step, and where the law commands another (:func:`switch_pending`, which
:func:`smoothride.kernel.events.has_event` asks) the step is split at the switch
(:func:`first_switch`), located on the cubic Hermite interpolant of the states, so that every
piece of a step integrates a smooth right-hand side.  Where an acceleration-driven law's switching
surface attracts from both sides, the switch enters a sliding mode instead (``SA_SLIDE``), left
where the equivalent control reaches a branch's rate (:func:`transition`; the equations in
:func:`smoothride.kernel.concepts.sliding_rate`).
"""

from __future__ import annotations

import math

from smoothride.kernel.body import body_acceleration, tire_force, wheel_acceleration
from smoothride.kernel.compiler import HOT, LANE, njit
from smoothride.kernel.concepts import (
    law_branch,
    rate_regime,
    sliding_branch,
    surface_slope,
)
from smoothride.kernel.layout import (
    DAMPER_SEMI_ACTIVE,
    LAW_ADD,
    LAW_SH_ADD,
    O_ACC_WHEEL,
    P_CMAX,
    P_CMIN,
    P_INV_M1,
    P_INV_M2,
    P_K,
    P_KIND,
    P_LAW,
    P_M1,
    RATE_FREE,
    S_COEFF,
    S_VX,
    S_VY,
    S_X,
    S_Y,
    SA_MAX,
    SA_SLIDE,
)
from smoothride.kernel.model import evaluate
from smoothride.kernel.road import road_height

#: iterations of the crossing search: Newton's steps typically need 2 to 8, bisections (near a
#: tangency) up to about 55
CROSSING_ITERATIONS = 64


#: sub-intervals of a step searched in order for the first semi-active switch
_SWITCH_SAMPLES = 8


#: an acceleration-driven law's state lies on its switching surface where |s| is below this
#: fraction of the size of the terms of s (a few thousand roundings; see :func:`transition`)
SURFACE_TOLERANCE = 1e-12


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
    for _ in range(CROSSING_ITERATIONS):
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

