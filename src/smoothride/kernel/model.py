"""The quarter-car model: road, damper force, valve and jerk, as the compiled right-hand side
every solver uses.

Everything here is numba-compiled lazily (on first call, cached on disk), takes SI floats and
arrays laid out as :mod:`smoothride.kernel.layout` says, and knows nothing of units, objects or
plotting.  The model is eqs. 2.1-2.2 with the damper of eqs. 2.5-2.8:

    m1 x'' = F + k (y - x)                                            (2.1)
    m2 y'' = Kt (z - y) - F - k (y - x)                               (2.2)
    F      = c(V) [Cv m V + Cb m^2 V |V|]   (+ blow-off, + Coulomb)   (2.5)
    m      = A / (Ac + Av),   Av = sum_j P_j clip(r_j, 0, r_max,j)    (2.6, 2.7)
    r1''   = y'' - a_th + (f_v/M) V|V| - (C/M) r1' - (K/M) r1         (2.8)

with V = y' - x' (compression positive) and a second, mirror-image valve (y'', gravity and V
reversed) opened by downward wheel acceleration.  Jerk is the exact time derivative of eq. 2.1
(eq. 2.9 generalised, with the sign(V) that the printed eq. 2.9 omits):

    x''' = [k V + dF/dt] / m1,   dF/dt = dF/dV * V' + dF/dm * m'.

A valve at one of its stops is frozen here; when it reaches or leaves one is
:mod:`smoothride.kernel.events`' business.

Every physics function reads its arrays at an offset and a stride: entry ``k`` of the
parameter vector of a case is ``p[pi + k * n]`` (likewise states ``s[si + k * n]``, derivatives,
outputs).  A single case uses offset 0 and stride 1 on its packed vectors; the batch kernel
(:mod:`smoothride.kernel.batch`) keeps blocks of ``LANES`` cases side by side (entry k of lane
l at ``k * LANES + l``) and calls the very same functions in loops over the lanes, which the
compiler vectorises across cases.
"""

from __future__ import annotations

import math

import numpy as np

from smoothride.kernel.compiler import HOT, LANE, njit
from smoothride.kernel.concepts import (
    actuator_rate,
    command,
    inerter_force_rate,
    inerter_relative_acceleration,
    sliding_rate,
)
from smoothride.kernel.layout import (
    DAMPER_INERTER_PARALLEL,
    DAMPER_INERTER_SERIES,
    DAMPER_ORIFICE,
    DAMPER_SEMI_ACTIVE,
    FREE,
    N_OUTPUTS,
    N_VALVE_PARAMS,
    O_ACC_BODY,
    O_ACC_WHEEL,
    O_FORCE,
    O_JERK,
    O_RATIO,
    O_ROAD,
    O_TIRE,
    P_A,
    P_AC,
    P_B,
    P_BOR,
    P_C,
    P_CB,
    P_COMP,
    P_CV,
    P_FBO,
    P_FC,
    P_G,
    P_INV_B,
    P_INV_M1,
    P_INV_M2,
    P_K,
    P_KIND,
    P_KT,
    P_LIFT,
    P_M1,
    P_M2,
    P_REB,
    P_ROAD,
    P_VALVE1,
    P_VC,
    R_HEIGHT,
    R_KIND,
    R_PHASE,
    R_RATE,
    R_T0,
    ROAD_BUMP,
    ROAD_RAMP,
    ROAD_SINE,
    ROAD_STEP,
    S_COEFF,
    S_E,
    S_INERTER_VELOCITY,
    S_R1,
    S_VX,
    S_VY,
    S_X,
    S_Y,
    SA_SLIDE,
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


@njit(**HOT)
def body_acceleration(force, spring, inv_m1):
    """x'' = (F + k (y - x)) / m1 [m/s^2] (eq. 2.1); ``spring`` is k (y - x).

    Parameters
    ----------
    force : float
        Damper force on the body F [N].
    spring : float
        Spring force on the body k (y - x) [N].
    inv_m1 : float
        1 / sprung mass [1/kg].

    Returns
    -------
    ax : float
        x'' [m/s^2].
    """
    return (force + spring) * inv_m1


@njit(**HOT)
def wheel_acceleration(tire, spring, force, inv_m2):
    """y'' = (Kt (z - y) - k (y - x) - F) / m2 [m/s^2] (eq. 2.2); ``tire`` is the tire force.

    Parameters
    ----------
    tire : float
        Tire force beyond the static load [N].
    spring : float
        Spring force on the body k (y - x) [N].
    force : float
        Damper force on the body F [N].
    inv_m2 : float
        1 / unsprung mass [1/kg].

    Returns
    -------
    ay : float
        y'' [m/s^2].
    """
    return ((tire - spring) - force) * inv_m2


@njit(**HOT)
def tire_force(z, y, p, pi, n, extras):
    """The tire's force beyond the static load, Kt (z - y) [N], held at -(m1 + m2) g where the
    tire cannot pull (with ``extras``); the static load [N]; and whether it is held there.

    Parameters
    ----------
    z : float
        Road height under the wheel z [m].
    y : float
        Wheel displacement y from static equilibrium [m].
    p : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them]; entry ``k`` of the case
        at ``p[pi + k * n]``.
    pi : int
        Offset of the case's entry 0 in ``p``.
    n : int
        Stride between the entries of one case in every array passed (1 for a single case, ``LANES`` in the
        batch kernel).
    extras : bool
        Whether wheel lift-off may be modelled (``P_LIFT``).

    Returns
    -------
    tire : float
        Tire force beyond the static load [N].
    static_load : float
        The static load (m1 + m2) g [N].
    held : bool
        Whether the tire is off the road (force held at -static_load).
    """
    tire = p[pi + P_KT * n] * (z - y)
    static_load = (p[pi + P_M1 * n] + p[pi + P_M2 * n]) * p[pi + P_G * n]
    held = False
    if extras:
        lift = p[pi + P_LIFT * n]
        if lift > 0.0 and tire < -static_load:
            tire = -static_load
            held = True
    return tire, static_load, held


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


@njit(**LANE)
def evaluate_at(t, z, friction, s, si, mode, mi, p, pi, n, ds, di, o, oi, full, two_valves, extras, concepts, zr):
    """The right-hand side ``ds = f(t, s)`` of eqs. 2.1-2.2 and 2.8, and with ``full`` the
    per-sample outputs ``o`` (the jerk by eq. 2.9).

    ``z`` is the road height at ``t`` and ``friction`` :func:`friction_shape` of the state's
    relative velocity (both computed by the caller, as they may need calls that do not
    vectorise).  Array entry ``k`` is read at ``offset + k * n`` (see the module docstring);
    ``mode`` holds one integer per valve (FREE or at a stop), and a valve at a stop is frozen.
    Without ``full`` only ``ds`` is written.  Without ``two_valves`` the second (down) valve
    is taken to be absent: it is not evaluated and its two derivative entries are not
    written.  Without ``extras`` the blow-off valve, the Coulomb friction and the wheel
    lift-off are taken to be absent.  Either way the result is the same, bit for bit, as with
    the flag set when the parts are absent (the batch kernel passes both as constants, so the
    tests compile away).  Without ``concepts`` every damper is taken to be an orifice or
    inertial-valve damper; with it a damper concept (``P_KIND``) takes :func:`concept_at`'s
    right-hand side instead.  ``zr`` is the road's rate z' at ``t``, read only for the jerk of
    the parallel inerter.

    The sums are ordered so that the longest chain of dependent operations (valve opening ->
    orifice ratio -> damper force -> wheel acceleration -> valve acceleration) is short: the
    batch kernel's speed is set by its latency more than by its operation count.

    Parameters
    ----------
    t : float
        Time [s] (the road enters through ``z`` and ``zr``).
    z : float
        Road height under the wheel z [m].
    friction : float
        tanh(V / v_c) of the regularised Coulomb friction (:func:`friction_shape`) [-].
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
    p : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them]; entry ``k`` of the case
        at ``p[pi + k * n]``.
    pi : int
        Offset of the case's entry 0 in ``p``.
    n : int
        Stride between the entries of one case in every array passed (1 for a single case, ``LANES`` in the
        batch kernel).
    ds : ndarray
        Written: the state's derivative [SI per s, entry by entry as smoothride.kernel.layout lists the
        states]; entry ``k`` at ``ds[di + k * n]``.
    di : int
        Offset of the case's derivative in ``ds``.
    o : ndarray
        Written: the per-sample outputs [SI, entry by entry as smoothride.kernel.layout lists them] (``O_*``);
        entry ``k`` at ``o[oi + k * n]``.
    oi : int
        Offset of the case's outputs in ``o``.
    full : bool
        Whether the per-sample outputs are written too.
    two_valves : bool
        Whether the second (down) valve may exist (see :func:`~smoothride.kernel.model.evaluate_at`).
    extras : bool
        Whether blow-off, Coulomb friction and wheel lift-off may exist (see
        :func:`~smoothride.kernel.model.evaluate_at`).
    concepts : True or None
        True if the damper may be a damper concept (linear, semi-active, inerter); None compiles
        the concepts' code out (numba prunes a branch on an argument that is None before typing).
    zr : float
        Road velocity z' [m/s] (read only for the parallel inerter's jerk).
    """
    if concepts is not None and p[pi + P_KIND * n] != DAMPER_ORIFICE:
        concept_at(z, zr, s, si, mode, mi, p, pi, n, ds, di, o, oi, full, two_valves, extras)
        return
    x = s[si + S_X * n]
    vx = s[si + S_VX * n]
    y = s[si + S_Y * n]
    vy = s[si + S_VY * n]
    r1 = s[si + S_R1 * n]
    vr1 = s[si + (S_R1 + 1) * n]
    mode1 = mode[mi]
    v_rel = vy - vx
    a1, a1_rate = valve_area(p, pi, n, P_VALVE1, r1, vr1, mode1)
    a2, a2_rate = 0.0, 0.0
    if two_valves:
        r2 = s[si + (S_R1 + 2) * n]
        vr2 = s[si + (S_R1 + 3) * n]
        mode2 = mode[mi + n]
        a2, a2_rate = valve_area(p, pi, n, P_VALVE1 + N_VALVE_PARAMS, r2, vr2, mode2)
    # without the down valve a2 is 0.0, but LLVM may not drop "+ 0.0" (the sum could be -0.0)
    area = p[pi + P_AC * n] + a1 + a2 if two_valves else p[pi + P_AC * n] + a1
    ratio = p[pi + P_A * n] / area  # eq. 2.6
    f_linear = damper_linear(v_rel, ratio, p, pi, n)
    force = damper_total(f_linear, friction, p, pi, n, extras)
    k = p[pi + P_K * n]
    tire, static_load, _ = tire_force(z, y, p, pi, n, extras)
    spring = k * (y - x)
    inv_m1 = p[pi + P_INV_M1 * n]
    ax = body_acceleration(force, spring, inv_m1)  # eq. 2.1
    ay = wheel_acceleration(tire, spring, force, p[pi + P_INV_M2 * n])  # eq. 2.2
    dr1, dvr1 = valve_rhs(p, pi, n, 0, r1, vr1, mode1, ay, v_rel)
    dr2, dvr2 = 0.0, 0.0
    if two_valves:
        dr2, dvr2 = valve_rhs(p, pi, n, 1, r2, vr2, mode2, ay, v_rel)
    ds[di + S_X * n] = vx
    ds[di + S_VX * n] = ax
    ds[di + S_Y * n] = vy
    ds[di + S_VY * n] = ay
    ds[di + S_R1 * n] = dr1
    ds[di + (S_R1 + 1) * n] = dvr1
    if two_valves:
        ds[di + (S_R1 + 2) * n] = dr2
        ds[di + (S_R1 + 3) * n] = dvr2
    ds[di + S_E * n] = force * v_rel
    if full:
        ratio_rate = -ratio * (a1_rate + a2_rate) / area
        rel_acc = ay - ax
        rate = damper_rate(f_linear, v_rel, rel_acc, ratio, ratio_rate, p, pi, n, extras)
        o[oi + O_ACC_BODY * n] = ax
        o[oi + O_ACC_WHEEL * n] = ay
        o[oi + O_JERK * n] = (k * v_rel + rate) * inv_m1  # eq. 2.9
        o[oi + O_FORCE * n] = force
        o[oi + O_RATIO * n] = ratio
        o[oi + O_ROAD * n] = z
        o[oi + O_TIRE * n] = tire + static_load


@njit(**LANE)
def concept_at(z, zr, s, si, mode, mi, p, pi, n, ds, di, o, oi, full, two_valves, extras):
    """:func:`evaluate_at` for a damper concept (``P_KIND``; see :mod:`smoothride.kernel.concepts`).

    linear:          F = c V
    semi-active:     F = c V, c the actuator's state, c' = omega_a (c_cmd - c) (or +-R), or
                     Filippov's equivalent control while sliding (``SA_SLIDE``, concepts.sliding_rate)
    parallel:        F = c V + b (y'' - x''), the 2x2 mass matrix solved in closed form
    series:          F = c (V - q) = b q', q the inerter's relative velocity (a state)

    with eqs. 2.1-2.2 for the body and wheel.  The energy state integrates the power the damper
    dissipates (c V^2, or c (V - q)^2 in series), not the inerter's stored b V^2 / 2 (b q^2 / 2).
    The jerk is exact: m1 x''' = k V + dF/dt with dF/dt = c a + c' V (semi-active),
    c (a - q') (series), or :func:`~smoothride.kernel.concepts.inerter_force_rate`, a = y'' - x''.

    Parameters
    ----------
    z : float
        Road height under the wheel z [m].
    zr : float
        Road velocity z' [m/s] (read only for the parallel inerter's jerk).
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
    p : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them]; entry ``k`` of the case
        at ``p[pi + k * n]``.
    pi : int
        Offset of the case's entry 0 in ``p``.
    n : int
        Stride between the entries of one case in every array passed (1 for a single case, ``LANES`` in the
        batch kernel).
    ds : ndarray
        Written: the state's derivative [SI per s, entry by entry as smoothride.kernel.layout lists the
        states]; entry ``k`` at ``ds[di + k * n]``.
    di : int
        Offset of the case's derivative in ``ds``.
    o : ndarray
        Written: the per-sample outputs [SI, entry by entry as smoothride.kernel.layout lists them] (``O_*``);
        entry ``k`` at ``o[oi + k * n]``.
    oi : int
        Offset of the case's outputs in ``o``.
    full : bool
        Whether the per-sample outputs are written too.
    two_valves : bool
        Whether the second (down) valve may exist (see :func:`~smoothride.kernel.model.evaluate_at`).
    extras : bool
        Whether blow-off, Coulomb friction and wheel lift-off may exist (see
        :func:`~smoothride.kernel.model.evaluate_at`).
    """
    x = s[si + S_X * n]
    vx = s[si + S_VX * n]
    y = s[si + S_Y * n]
    vy = s[si + S_VY * n]
    v_rel = vy - vx
    kind = p[pi + P_KIND * n]
    k = p[pi + P_K * n]
    spring = k * (y - x)
    tire, static_load, held = tire_force(z, y, p, pi, n, extras)
    inv_m1 = p[pi + P_INV_M1 * n]
    c = p[pi + P_C * n]
    internal = 0.0  # derivative of the damper's internal state (state 4)
    if kind == DAMPER_SEMI_ACTIVE:
        c = s[si + S_COEFF * n]
        force = c * v_rel
        power = force * v_rel
    elif kind == DAMPER_INERTER_SERIES:
        slip = v_rel - s[si + S_INERTER_VELOCITY * n]  # the damper's own velocity
        force = c * slip
        internal = force * p[pi + P_INV_B * n]
        power = force * slip
    else:
        force = c * v_rel
        power = force * v_rel
        if kind == DAMPER_INERTER_PARALLEL:
            force = force + p[pi + P_B * n] * inerter_relative_acceleration(force, spring, tire, p, pi, n)
    ax = body_acceleration(force, spring, inv_m1)  # eq. 2.1
    ay = wheel_acceleration(tire, spring, force, p[pi + P_INV_M2 * n])  # eq. 2.2
    if kind == DAMPER_SEMI_ACTIVE:
        if mode[mi] == SA_SLIDE:  # Filippov's equivalent control on the switching surface
            internal = sliding_rate(vx, v_rel, c, ax, ay, p, pi, n)
        else:
            internal = actuator_rate(c, command(mode[mi], vx, vy, v_rel, p, pi, n), mode[mi + n], p, pi, n)
    ds[di + S_X * n] = vx
    ds[di + S_VX * n] = ax
    ds[di + S_Y * n] = vy
    ds[di + S_VY * n] = ay
    ds[di + S_R1 * n] = internal
    ds[di + (S_R1 + 1) * n] = 0.0
    if two_valves:
        ds[di + (S_R1 + 2) * n] = 0.0
        ds[di + (S_R1 + 3) * n] = 0.0
    ds[di + S_E * n] = power
    if full:
        rel_acc = ay - ax
        if kind == DAMPER_SEMI_ACTIVE:
            rate = c * rel_acc + internal * v_rel
        elif kind == DAMPER_INERTER_SERIES:
            rate = c * (rel_acc - internal)
        elif kind == DAMPER_INERTER_PARALLEL:
            tire_rate = 0.0 if held else p[pi + P_KT * n] * (zr - vy)
            rate = inerter_force_rate(c, rel_acc, v_rel, k, tire_rate, p, pi, n)
        else:
            rate = c * rel_acc
        o[oi + O_ACC_BODY * n] = ax
        o[oi + O_ACC_WHEEL * n] = ay
        o[oi + O_JERK * n] = (k * v_rel + rate) * inv_m1  # eq. 2.9
        o[oi + O_FORCE * n] = force
        o[oi + O_RATIO * n] = 0.0
        o[oi + O_ROAD * n] = z
        o[oi + O_TIRE * n] = tire + static_load


@njit(**LANE)
def evaluate_case(t, s, mode, p, rt, rz, ds, o, full, concepts=True):
    """:func:`evaluate_at` for one packed case at time ``t``, its road and friction included;
    inlined, so that RK4's stages make no calls (a call passes each array as seven words).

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
        Written: the state's derivative [SI per s, entry by entry as smoothride.kernel.layout lists the
        states].
    o : ndarray
        Written with ``full``: the per-sample outputs [SI, entry by entry as smoothride.kernel.layout lists
        them].
    full : bool
        Whether the per-sample outputs are written too.
    concepts : True or None, optional
        None compiles the damper concepts' code out (numba prunes a branch on an argument that is
        None before typing): every damper is then an orifice or inertial-valve damper.  Default True.
    """
    if concepts is not None and p[P_KIND] != DAMPER_ORIFICE:  # a concept: called, so that its code is compiled once
        concept_case(t, s, mode, p, rt, rz, ds, o, full)
        return
    z = road_height(t, p, 0, 1, rt, rz)
    friction = friction_shape(s[S_VY] - s[S_VX], p, 0, 1)
    evaluate_at(t, z, friction, s, 0, mode, 0, p, 0, 1, ds, 0, o, 0, full, True, True, None, 0.0)


@njit(**HOT)
def concept_case(t, s, mode, p, rt, rz, ds, o, full):
    """:func:`evaluate_case` for a damper concept (``P_KIND`` not the orifice): not inlined, so
    that the concepts' right-hand side (:func:`concept_at`) is compiled once, not into each of
    RK4's stages; a valve damper's single run never reaches it.

    Parameters
    ----------
    t : float
        Time [s].
    s : ndarray
        State of one case [SI, entry by entry as smoothride.kernel.layout lists them] (``S_*``), shape
        ``(N_STATES,)``.
    mode : ndarray of int
        The semi-active damper's branch and rate regime, shape ``(N_VALVES,)``.
    p : ndarray
        Packed parameters of one case [SI, entry by entry as smoothride.kernel.layout lists them], shape
        ``(N_PARAMS,)``.
    rt : ndarray
        Sample times of a sampled road [s] (not read for the other roads).
    rz : ndarray
        Road heights at ``rt`` [m].
    ds : ndarray
        Written: the state's derivative [SI per s, entry by entry as smoothride.kernel.layout lists the
        states].
    o : ndarray
        Written with ``full``: the per-sample outputs [SI, entry by entry as smoothride.kernel.layout lists
        them].
    full : bool
        Whether the per-sample outputs are written too.
    """
    z = road_height(t, p, 0, 1, rt, rz)
    friction = friction_shape(s[S_VY] - s[S_VX], p, 0, 1)
    zr = road_rate(t, p, 0, 1, rt, rz) if (full and p[P_KIND] == DAMPER_INERTER_PARALLEL) else 0.0
    evaluate_at(t, z, friction, s, 0, mode, 0, p, 0, 1, ds, 0, o, 0, full, True, True, True, zr)


@njit(**HOT)
def evaluate(t, s, mode, p, rt, rz, ds, o, concepts=True):
    """Right-hand side ``ds = f(t, s)`` and the per-sample outputs ``o`` in one pass.

    ``mode`` holds one integer per valve (FREE or at a stop); a valve at a stop is frozen.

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
        Written: the state's derivative [SI per s, entry by entry as smoothride.kernel.layout lists the
        states].
    o : ndarray
        Written: the per-sample outputs [SI, entry by entry as smoothride.kernel.layout lists them].
    concepts : True or None, optional
        None compiles the damper concepts' code out (numba prunes a branch on an argument that is
        None before typing): every damper is then an orifice or inertial-valve damper.  Default True.
    """
    evaluate_case(t, s, mode, p, rt, rz, ds, o, True, concepts)


@njit(cache=True, error_model="numpy")
def outputs(times, states, modes, p, rt, rz, concepts=True):
    """Per-sample outputs (``layout.O_*`` columns) of recorded states.

    Parameters
    ----------
    times : ndarray
        Sample times [s], shape ``(n_rec,)``.
    states : ndarray
        States at ``times`` [SI, entry by entry as smoothride.kernel.layout lists them], shape ``(n_rec,
        N_STATES)``.
    modes : ndarray of int
        Modes at ``times``, shape ``(n_rec, N_VALVES)``.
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
    outputs : ndarray
        The outputs [SI, entry by entry as smoothride.kernel.layout lists them], shape ``(n_rec, N_OUTPUTS)``.
    """
    n_rec = times.shape[0]
    res = np.empty((n_rec, N_OUTPUTS))
    ds = np.empty(states.shape[1])
    o = np.empty(N_OUTPUTS)
    for i in range(n_rec):
        evaluate(times[i], states[i], modes[i], p, rt, rz, ds, o, concepts)
        for j in range(N_OUTPUTS):  # not res[i] = o, whose shape check compiles an error message
            res[i, j] = o[j]
    return res


def concepts_of(p):
    """The ``concepts`` argument of the single-run kernels for a packed case: True for a damper
    concept, None (the concepts' code compiled out) for an orifice or inertial-valve damper.

    Parameters
    ----------
    p : ndarray
        Packed parameters of one case [SI, entry by entry as smoothride.kernel.layout lists them], shape
        ``(N_PARAMS,)``.

    Returns
    -------
    concepts : True or None
        As the kernels take it.
    """
    return True if p[P_KIND] != DAMPER_ORIFICE else None
