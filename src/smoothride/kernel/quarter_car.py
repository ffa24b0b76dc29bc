"""The compiled quarter-car kernel: the one right-hand side every solver uses.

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

Valve stops are handled as events: a free valve that reaches a stop has its velocity zeroed and
is held there (mode ``AT_*_STOP``) until the net force on it points away from the stop.  The
fixed-step integrator locates each event inside the step (cubic Hermite interpolation of r, or
linear interpolation of the release force) and splits the step there, so stops cost accuracy
only in the event time, not in the order of the method.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from smoothride.kernel.layout import (
    AT_CLOSED_STOP,
    AT_OPEN_STOP,
    FREE,
    N_OUTPUTS,
    N_PARAMS,
    N_STATES,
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
    P_BOR,
    P_CB,
    P_COMP,
    P_CV,
    P_FBO,
    P_FC,
    P_G,
    P_INV_M1,
    P_INV_M2,
    P_K,
    P_KT,
    P_LIFT,
    P_M1,
    P_M2,
    P_REB,
    P_ROAD,
    P_VALVE1,
    P_VALVE2,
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
    S_E,
    S_R1,
    S_R2,
    S_VR2,
    S_VX,
    S_VY,
    S_X,
    S_Y,
    V_ATH,
    V_CM,
    V_FVC,
    V_FVR,
    V_ON,
    V_P,
    V_RMAX,
    V_W2,
)

N_VALVES = 2

#: options of the hot, non-allocating functions.  ``_nrt=False`` drops numba's reference
#: counting of array arguments: with it, every call passing arrays cost ~8 NRT calls (about
#: 55 ns), which made one right-hand-side evaluation ~5x slower than its arithmetic.  These
#: functions must therefore never allocate arrays.
_HOT = {"cache": True, "error_model": "numpy", "_nrt": False}
#: the per-case functions the batch kernel calls inside its loops over lanes: inlined by numba
#: itself, since LLVM would keep them as calls (too large) and a call stops vectorisation
_LANE = {**_HOT, "inline": "always"}
_MAX_EVENTS_PER_STEP = 8
#: a free valve counts as reaching a stop only past this fraction of r_max beyond it, so that
#: rounding right after a release does not re-trigger the stop it just left
_STOP_TOLERANCE = 1e-10


# --- the model ---------------------------------------------------------------------------
# Every physics function below reads its arrays at an offset and a stride: entry ``k`` of the
# parameter vector of a case is ``p[pi + k * n]`` (likewise states ``s[si + k * n]``, derivatives,
# outputs).  A single case uses offset 0 and stride 1 on its packed vectors; the batch kernel
# keeps blocks of ``LANES`` cases side by side (entry k of lane l at ``k * LANES + l``) and calls
# the very same functions in loops over the lanes, which the compiler vectorises across cases.


@njit(**_HOT)
def _road_piecewise(t, kind, h, t0, rate):
    """Road height of the piecewise-constant/linear roads (step, ramp, bump), branch-free."""
    rise = rate * (t - t0)
    ramp = math.copysign(min(rise, abs(h)), h) if rise > 0.0 else 0.0
    step = h if t >= t0 else 0.0
    bump = h if (t >= t0 and t < t0 + rate) else 0.0
    return step if kind == ROAD_STEP else (ramp if kind == ROAD_RAMP else bump)


@njit(**_HOT)
def _road_at(t, p, pi, n, rt, rz):
    """Road height z(t) [m] under the wheel for the packed road at ``p[pi::n]``."""
    b = P_ROAD
    kind = int(p[pi + (b + R_KIND) * n])
    h = p[pi + (b + R_HEIGHT) * n]
    t0 = p[pi + (b + R_T0) * n]
    rate = p[pi + (b + R_RATE) * n]
    if kind == ROAD_SINE:
        phase = p[pi + (b + R_PHASE) * n]
        return h * math.sin(rate * (t - t0) + phase) if t >= t0 else h * math.sin(phase)
    if kind == ROAD_STEP or kind == ROAD_RAMP or kind == ROAD_BUMP:
        return _road_piecewise(t, kind, h, t0, rate)
    return _interpolate(t, rt, rz)


@njit(**_HOT)
def road_height(t, p, rt, rz):
    """Road height z(t) [m] under the wheel for the packed road of ``p``."""
    return _road_at(t, p, 0, 1, rt, rz)


@njit(**_HOT)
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


@njit(**_HOT)
def _valve_acc(p, pi, n, base, direction, r, vr, wheel_acc, v_rel):
    """Acceleration of a free valve, eq. 2.8 divided by M [m/s^2].

    ``direction`` is +1 for the valve opened by upward wheel acceleration (eq. 2.8 as printed)
    and -1 for its mirror image opened by downward acceleration.
    """
    u = direction * v_rel
    fv_open = p[pi + (base + V_FVC) * n]
    fv_shut = p[pi + (base + V_FVR) * n]
    fv = fv_open if u > 0.0 else fv_shut
    # the wheel's acceleration is added last: it comes last in the chain of the right-hand side
    rest = fv * u * abs(u) - p[pi + (base + V_ATH) * n] - p[pi + (base + V_CM) * n] * vr - p[pi + (base + V_W2) * n] * r
    return direction * wheel_acc + rest


@njit(**_HOT)
def valve_acceleration(base, direction, r, vr, wheel_acc, v_rel, p):
    """Acceleration of a free valve, eq. 2.8 divided by M [m/s^2] (single packed vector)."""
    return _valve_acc(p, 0, 1, base, direction, r, vr, wheel_acc, v_rel)


@njit(**_HOT)
def _friction_shape(v_rel, p, pi, n):
    """tanh(V / v_c) of the regularised Coulomb friction, 0 without friction."""
    if p[pi + P_FC * n] > 0.0:
        return math.tanh(v_rel / p[pi + P_VC * n])
    return 0.0


@njit(**_HOT)
def _damper_linear(v_rel, ratio, p, pi, n):
    """Force of eq. 2.5 with the compression/rebound factors, before blow-off and friction."""
    comp = p[pi + P_COMP * n]
    reb = p[pi + P_REB * n]
    factor = comp if v_rel > 0.0 else reb
    return (factor * v_rel) * (ratio * (p[pi + P_CV * n] + p[pi + P_CB * n] * abs(v_rel) * ratio))


@njit(**_HOT)
def _damper_total(f, friction, p, pi, n, extras=True):
    """Blow-off and Coulomb friction added to the force ``f`` of :func:`_damper_linear`
    (``f`` as it is without ``extras``: see :func:`_eval_at`)."""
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


@njit(**_HOT)
def _damper_rate(f_linear, v_rel, rel_acc, ratio, ratio_rate, p, pi, n, extras=True):
    """Time derivative of the damper force [N/s] (the damper part of eq. 2.9).

    ``f_linear`` is :func:`_damper_linear` at the same point (it decides blow-off; not
    looked at without ``extras``: see :func:`_eval_at`).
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


@njit(**_HOT)
def damper_force(v_rel, ratio, p):
    """Damper force on the body, upward positive [N] (eq. 2.5 with asymmetry, blow-off, friction)."""
    return _damper_total(_damper_linear(v_rel, ratio, p, 0, 1), _friction_shape(v_rel, p, 0, 1), p, 0, 1)


@njit(**_HOT)
def _valve_area(p, pi, n, base, r, vr, mode):
    """Orifice area a valve adds [m^2] and its rate [m^2/s] (eqs. 2.6-2.7); zeros without it."""
    on = p[pi + (base + V_ON) * n]
    gain = p[pi + (base + V_P) * n]
    r_max = p[pi + (base + V_RMAX) * n]
    area = gain * min(max(r, 0.0), r_max)
    moving = mode == FREE and r > 0.0 and r < r_max
    rate = gain * vr if moving else 0.0
    if on > 0.0:
        return area, rate
    return 0.0, 0.0


@njit(**_HOT)
def _valve_rhs(p, pi, n, j, r, vr, mode, wheel_acc, v_rel):
    """``(r', vr')`` of valve ``j``: eq. 2.8 when free, frozen at a stop or without a valve."""
    base = P_VALVE1 + j * N_VALVE_PARAMS
    on = p[pi + (base + V_ON) * n]
    acc = _valve_acc(p, pi, n, base, 1.0 - 2.0 * j, r, vr, wheel_acc, v_rel)
    if on > 0.0 and mode == FREE:
        return vr, acc
    return 0.0, 0.0


@njit(**_LANE)
def _eval_at(t, z, friction, s, si, mode, mi, p, pi, n, ds, di, o, oi, full, two_valves, extras):
    """The right-hand side: ``ds = f(t, s)``, and with ``full`` the per-sample outputs ``o``.

    ``z`` is the road height at ``t`` and ``friction`` :func:`_friction_shape` of the state's
    relative velocity (both computed by the caller, as they may need calls that do not
    vectorise).  Array entry ``k`` is read at ``offset + k * n`` (see the section comment);
    ``mode`` holds one integer per valve (FREE or at a stop), and a valve at a stop is frozen.
    Without ``full`` only ``ds`` is written.  Without ``two_valves`` the second (down) valve
    is taken to be absent: it is not evaluated and its two derivative entries are not
    written.  Without ``extras`` the blow-off valve, the Coulomb friction and the wheel
    lift-off are taken to be absent.  Either way the result is the same, bit for bit, as with
    the flag set when the parts are absent (the batch kernel passes both as constants, so the
    tests compile away).

    The sums are ordered so that the longest chain of dependent operations (valve opening ->
    orifice ratio -> damper force -> wheel acceleration -> valve acceleration) is short: the
    batch kernel's speed is set by its latency more than by its operation count.
    """
    x = s[si + S_X * n]
    vx = s[si + S_VX * n]
    y = s[si + S_Y * n]
    vy = s[si + S_VY * n]
    r1 = s[si + S_R1 * n]
    vr1 = s[si + (S_R1 + 1) * n]
    mode1 = mode[mi]
    v_rel = vy - vx
    a1, a1_rate = _valve_area(p, pi, n, P_VALVE1, r1, vr1, mode1)
    a2, a2_rate = 0.0, 0.0
    if two_valves:
        r2 = s[si + (S_R1 + 2) * n]
        vr2 = s[si + (S_R1 + 3) * n]
        mode2 = mode[mi + n]
        a2, a2_rate = _valve_area(p, pi, n, P_VALVE1 + N_VALVE_PARAMS, r2, vr2, mode2)
    # without the down valve a2 is 0.0, but LLVM may not drop "+ 0.0" (the sum could be -0.0)
    area = p[pi + P_AC * n] + a1 + a2 if two_valves else p[pi + P_AC * n] + a1
    ratio = p[pi + P_A * n] / area
    f_linear = _damper_linear(v_rel, ratio, p, pi, n)
    force = _damper_total(f_linear, friction, p, pi, n, extras)
    k = p[pi + P_K * n]
    tire = p[pi + P_KT * n] * (z - y)
    static_load = (p[pi + P_M1 * n] + p[pi + P_M2 * n]) * p[pi + P_G * n]
    if extras:
        lift = p[pi + P_LIFT * n]
        if lift > 0.0 and tire < -static_load:
            tire = -static_load
    spring = k * (y - x)
    inv_m1 = p[pi + P_INV_M1 * n]
    ax = (force + spring) * inv_m1
    ay = ((tire - spring) - force) * p[pi + P_INV_M2 * n]
    dr1, dvr1 = _valve_rhs(p, pi, n, 0, r1, vr1, mode1, ay, v_rel)
    dr2, dvr2 = 0.0, 0.0
    if two_valves:
        dr2, dvr2 = _valve_rhs(p, pi, n, 1, r2, vr2, mode2, ay, v_rel)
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
        rate = _damper_rate(f_linear, v_rel, rel_acc, ratio, ratio_rate, p, pi, n, extras)
        o[oi + O_ACC_BODY * n] = ax
        o[oi + O_ACC_WHEEL * n] = ay
        o[oi + O_JERK * n] = (k * v_rel + rate) * inv_m1
        o[oi + O_FORCE * n] = force
        o[oi + O_RATIO * n] = ratio
        o[oi + O_ROAD * n] = z
        o[oi + O_TIRE * n] = tire + static_load


@njit(**_LANE)
def _evaluate_case(t, s, mode, p, rt, rz, ds, o, full):
    """:func:`_eval_at` for one packed case at time ``t``, its road and friction included;
    inlined, so that RK4's stages make no calls (a call passes each array as seven words)."""
    z = _road_at(t, p, 0, 1, rt, rz)
    friction = _friction_shape(s[S_VY] - s[S_VX], p, 0, 1)
    _eval_at(t, z, friction, s, 0, mode, 0, p, 0, 1, ds, 0, o, 0, full, True, True)


@njit(**_HOT)
def evaluate(t, s, mode, p, rt, rz, ds, o):
    """Right-hand side ``ds = f(t, s)`` and the per-sample outputs ``o`` in one pass.

    ``mode`` holds one integer per valve (FREE or at a stop); a valve at a stop is frozen.
    """
    _evaluate_case(t, s, mode, p, rt, rz, ds, o, True)


@njit(**_HOT)
def _margin(s, si, mode_j, j, p, pi, n, wheel_acc):
    """Release margin of valve ``j`` at stop ``mode_j`` at state ``s`` whose wheel
    acceleration is ``wheel_acc`` [m/s^2]."""
    base = P_VALVE1 + j * N_VALVE_PARAMS
    ir = S_R1 + 2 * j
    acc = _valve_acc(p, pi, n, base, 1.0 - 2.0 * j, s[si + ir * n], 0.0, wheel_acc, s[si + S_VY * n] - s[si + S_VX * n])
    return acc if mode_j == AT_CLOSED_STOP else -acc


@njit(**_HOT)
def _release_at(o, oi, s, si, mode_j, j, p, pi, n):
    """Release margin of valve ``j`` at stop ``mode_j`` from evaluated outputs ``o`` at ``s``."""
    return _margin(s, si, mode_j, j, p, pi, n, o[oi + O_ACC_WHEEL * n])


@njit(**_HOT)
def _release_from(o, s, mode, j, p):
    """Release margin of valve ``j`` from already evaluated outputs ``o`` at state ``s``."""
    return _release_at(o, 0, s, 0, mode[j], j, p, 0, 1)


@njit(**_HOT)
def _leaves_travel(r, r_max):
    """Whether a free valve at opening ``r`` has gone past one of its stops."""
    return r < -_STOP_TOLERANCE * r_max or r > (1.0 + _STOP_TOLERANCE) * r_max


@njit(**_LANE)
def _has_event(o, oi, s, si, mode, mi, p, pi, n, two_valves):
    """Whether a step ending at ``s`` (outputs ``o``) crosses a stop or a release of any valve.

    The same test as :func:`event_step`'s first pass: a free valve past a stop, or a valve at
    a stop that the forces now push away from it.  ``two_valves`` as in :func:`_eval_at`.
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
    return hit


@njit(**_HOT)
def release_margin(t, s, mode, j, p, rt, rz, ds, o):
    """How hard the net force pushes valve ``j`` away from the stop it rests on [m/s^2].

    Positive means the valve leaves the stop.
    """
    evaluate(t, s, mode, p, rt, rz, ds, o)
    return _release_from(o, s, mode, j, p)


@njit(**_HOT)
def _land(s, ir, r_max):
    """Put a free valve that reached a stop on it: its opening ``s[ir]`` on the stop it is
    at (whichever way it moves), its velocity ``s[ir + 1]`` zeroed.  Returns the valve's new
    mode.  The rule of every kernel (quarter car, rigid body) and solver."""
    closing = s[ir] < 0.5 * r_max
    s[ir] = 0.0 if closing else r_max
    s[ir + 1] = 0.0
    return AT_CLOSED_STOP if closing else AT_OPEN_STOP


@njit(**_HOT)
def apply_stop_event(t, s, mode, j, p, rt, rz, ds, o):
    """Change valve ``j``'s mode at a located event (the rule both solvers use).

    A free valve reaching a stop lands on it with zero velocity and stays there unless the net
    force already pushes it away; a valve at a stop whose release force turned positive is freed.
    """
    if mode[j] == FREE:
        mode[j] = _land(s, S_R1 + 2 * j, p[P_VALVE1 + j * N_VALVE_PARAMS + V_RMAX])
        if release_margin(t, s, mode, j, p, rt, rz, ds, o) > 0.0:
            mode[j] = FREE
    else:
        mode[j] = FREE


@njit(cache=True, error_model="numpy")
def initial_modes(t, s, p, rt, rz):
    """Valve modes at the start: a closed valve stays on its stop unless pushed open."""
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
            if mode[j] != FREE and release_margin(t, s, mode, j, p, rt, rz, ds, o) > 0.0:
                mode[j] = FREE
    return mode


@njit(**_HOT)
def rk4_step(t, s, mode, h, p, rt, rz, out, k1, k2, k3, k4, tmp, o, ds):
    """One classical Runge-Kutta step of size ``h`` with the valve modes held fixed.

    ``k1`` must hold the derivative at ``(t, s)``.  On return ``out`` is the new state, and
    ``ds``, ``o`` the derivative and outputs there (the next step's ``k1``: first same as last).
    """
    n = s.shape[0]
    for i in range(n):
        tmp[i] = s[i] + 0.5 * h * k1[i]
    _evaluate_case(t + 0.5 * h, tmp, mode, p, rt, rz, k2, k2, False)
    for i in range(n):
        tmp[i] = s[i] + 0.5 * h * k2[i]
    _evaluate_case(t + 0.5 * h, tmp, mode, p, rt, rz, k3, k3, False)
    for i in range(n):
        tmp[i] = s[i] + h * k3[i]
    _evaluate_case(t + h, tmp, mode, p, rt, rz, k4, k4, False)
    for i in range(n):
        out[i] = s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    _evaluate_case(t + h, out, mode, p, rt, rz, ds, o, True)


#: iterations of the crossing search: Newton's steps typically need 2 to 8, bisections (near a
#: tangency) up to about 55
_CROSSING_ITERATIONS = 64


@njit(**_HOT)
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


@njit(**_HOT)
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


@njit(**_HOT)
def _stop_fraction(r0, v0, r1, v1, r_max, h):
    """Fraction of a step of size ``h`` at which a free valve, at opening ``r0`` with velocity
    ``v0`` at its start and ``r1``, ``v1`` at its end, reaches the stop it went past (the
    first crossing of the cubic Hermite interpolant); 2.0 if it stays within its travel.
    The rule of every kernel (quarter car, rigid body)."""
    if not _leaves_travel(r1, r_max):
        return 2.0
    level = 0.0 if r1 < 0.0 else r_max
    return _hermite_crossing(r0, v0 * h, r1, v1 * h, level)


@njit(**_HOT)
def _release_fraction(g0, g1):
    """Fraction of a step at which a valve leaves its stop: where the linear interpolant of
    its release margin, ``g0`` at the start and ``g1`` > 0 at the end, turns positive (0 if
    it already was).  The rule of every kernel (quarter car, rigid body)."""
    return 0.0 if g0 >= 0.0 else g0 / (g0 - g1)


@njit(**_HOT)
def _clamp_valves(s, mode, p):
    """Put free valves that left their travel back on the stop (last resort after many events)."""
    for j in range(N_VALVES):
        base = P_VALVE1 + j * N_VALVE_PARAMS
        ir = S_R1 + 2 * j
        if p[base + V_ON] > 0.0 and mode[j] == FREE:
            if s[ir] < 0.0:
                s[ir], s[ir + 1] = 0.0, 0.0
            elif s[ir] > p[base + V_RMAX]:
                s[ir], s[ir + 1] = p[base + V_RMAX], 0.0


@njit(**_LANE)
def _first_event(s, k1, mode, remaining, p, out, o):
    """The first valve event inside the step of size ``remaining`` from ``s`` (derivative
    ``k1``) to ``out`` (outputs ``o`` there): ``(theta, j)``, the fraction of the step and the
    valve, or ``(2.0, -1)`` without one.

    A free valve past a stop reaches it where the cubic Hermite interpolant of its opening
    does; a valve at a stop leaves it where the linear interpolant of its release margin
    turns positive.  Ties go to the first valve.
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
            th = _stop_fraction(s[ir], s[ir + 1], out[ir], out[ir + 1], r_max, remaining)
        else:
            g1 = _release_from(o, out, mode, j, p)
            if g1 > 0.0:
                th = _release_fraction(_margin(s, 0, mode[j], j, p, 0, 1, k1[S_VY]), g1)
        if th < theta:
            theta = th
            which = j
    return theta, which


@njit(**_HOT)
def event_step(t, s, mode, dt, p, rt, rz, out, k1, k2, k3, k4, tmp, o, ds, stepped=False):
    """Advance ``s`` by ``dt`` with RK4, splitting the step at every valve stop event.

    On entry ``k1`` holds the derivative at ``(t, s)``, and with ``stepped`` ``out``, ``ds``
    and ``o`` hold the whole step from there as :func:`rk4_step` computes it (the batch
    kernel's lane step), which is then not computed again.  On return ``s`` and ``mode`` are
    updated in place and ``k1``, ``o`` hold the derivative and outputs at the new state, at
    the time ``t + dt`` exactly (after a split the sub-steps' times sum to it only to
    rounding; every sample of the single and the batch runs is taken at ``t + dt``).
    Returns the number of events handled.
    """
    n = s.shape[0]
    remaining = dt
    tc = t
    events = 0
    while remaining > 0.0:
        if not (stepped and events == 0):
            rk4_step(tc, s, mode, remaining, p, rt, rz, out, k1, k2, k3, k4, tmp, o, ds)
        theta, which = 2.0, -1
        if events < _MAX_EVENTS_PER_STEP:
            theta, which = _first_event(s, k1, mode, remaining, p, out, o)
        if which < 0:
            for i in range(n):
                s[i] = out[i]
                k1[i] = ds[i]
            if events >= _MAX_EVENTS_PER_STEP:
                _clamp_valves(s, mode, p)
            break
        # advance to the event, then change the mode of the valve concerned
        h = theta * remaining
        if h > 0.0:
            rk4_step(tc, s, mode, h, p, rt, rz, out, k1, k2, k3, k4, tmp, o, ds)
            for i in range(n):
                s[i] = out[i]
            tc += h
            remaining -= h
        if remaining < 1e-12 * dt:
            remaining = 0.0
        landing = mode[which] == FREE
        apply_stop_event(tc, s, mode, which, p, rt, rz, ds, o)
        if landing and mode[which] != FREE:  # held: apply_stop_event evaluated s in this mode
            for i in range(n):
                k1[i] = ds[i]
        else:
            evaluate(tc, s, mode, p, rt, rz, k1, o)
        events += 1
    if events > 0:
        evaluate(t + dt, s, mode, p, rt, rz, k1, o)
    return events


@njit(cache=True, error_model="numpy")
def integrate(s0, p, rt, rz, t0, dt, n_steps, record_every):
    """Integrate one case with fixed-step RK4 and stop events.

    Returns ``(times, states, modes)`` recorded every ``record_every`` steps (the first and
    the last step always included).
    """
    n = s0.shape[0]
    n_rec = n_steps // record_every + 1
    if n_steps % record_every != 0:
        n_rec += 1
    times = np.empty(n_rec)
    states = np.empty((n_rec, n))
    modes = np.empty((n_rec, N_VALVES), dtype=np.int64)
    s = s0.copy()
    mode = initial_modes(t0, s, p, rt, rz)
    out = np.empty(n)
    k1, k2, k3, k4 = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    tmp, ds = np.empty(n), np.empty(n)
    o = np.empty(N_OUTPUTS)
    evaluate(t0, s, mode, p, rt, rz, k1, o)
    times[0] = t0
    states[0] = s
    modes[0] = mode
    k = 1
    for step in range(1, n_steps + 1):
        t = t0 + (step - 1) * dt
        event_step(t, s, mode, dt, p, rt, rz, out, k1, k2, k3, k4, tmp, o, ds)
        if step % record_every == 0 or step == n_steps:
            times[k] = t + dt  # the step's own end time, to the bit (see event_step)
            states[k] = s
            modes[k] = mode
            k += 1
    return times, states, modes


@njit(cache=True, error_model="numpy")
def outputs(times, states, modes, p, rt, rz):
    """Per-sample outputs (``layout.O_*`` columns) of recorded states."""
    n_rec = times.shape[0]
    res = np.empty((n_rec, N_OUTPUTS))
    ds = np.empty(states.shape[1])
    o = np.empty(N_OUTPUTS)
    for i in range(n_rec):
        evaluate(times[i], states[i], modes[i], p, rt, rz, ds, o)
        res[i] = o
    return res


# --- batch: metrics computed on the fly, no time histories -------------------------------------
# metric indices (layout.M_*), re-exported here
from smoothride.kernel.layout import (  # noqa: E402
    M_MAX_X,
    M_MAX_ACC,
    M_T_MAX_ACC,
    M_MIN_ACC,
    M_T_MIN_ACC,
    M_MAX_JERK,
    M_T_MAX_JERK,
    M_MIN_JERK,
    M_T_MIN_JERK,
    M_SUM_ACC2,
    M_SUM_JERK2,
    M_MAX_TRAVEL,
    M_MAX_DYN_TIRE,
    M_ENERGY,
    M_MAX_R1,
    M_LIFTOFF,
    M_N_SAMPLES,
    M_MIN_TIRE,
    M_FINAL_ROAD,
    M_MAX_R2,
    M_MIN_X,
    N_METRICS,
)


@njit(**_HOT)
def _metrics_init_at(met, mi, n):
    for i in range(N_METRICS):
        met[mi + i * n] = 0.0
    met[mi + M_MAX_X * n] = -np.inf
    met[mi + M_MAX_ACC * n] = -np.inf
    met[mi + M_MIN_ACC * n] = np.inf
    met[mi + M_MAX_JERK * n] = -np.inf
    met[mi + M_MIN_JERK * n] = np.inf
    met[mi + M_MIN_TIRE * n] = np.inf
    met[mi + M_MIN_X * n] = np.inf


@njit(**_HOT)
def _metrics_init(met):
    _metrics_init_at(met, 0, 1)


@njit(**_LANE)
def _metrics_at(met, mi, n, t, s, si, o, oi, p, pi):
    """Add the sample at time ``t`` (state ``s``, outputs ``o``) to the metrics ``met``.

    Arrays are read at ``offset + k * n`` as in :func:`_eval_at`.  Written branch-free, every
    old value loaded before the selects, so that the batch kernel's loop over lanes
    vectorises (a select between a new value and a value loaded in one branch would become a
    conditional store).
    """
    acc = o[oi + O_ACC_BODY * n]
    jerk = o[oi + O_JERK * n]
    tire = o[oi + O_TIRE * n]
    x = s[si + S_X * n]
    max_acc, t_max_acc = met[mi + M_MAX_ACC * n], met[mi + M_T_MAX_ACC * n]
    min_acc, t_min_acc = met[mi + M_MIN_ACC * n], met[mi + M_T_MIN_ACC * n]
    max_jerk, t_max_jerk = met[mi + M_MAX_JERK * n], met[mi + M_T_MAX_JERK * n]
    min_jerk, t_min_jerk = met[mi + M_MIN_JERK * n], met[mi + M_T_MIN_JERK * n]
    liftoff = met[mi + M_LIFTOFF * n]
    met[mi + M_MAX_X * n] = max(met[mi + M_MAX_X * n], x)
    met[mi + M_MIN_X * n] = min(met[mi + M_MIN_X * n], x)
    up = acc > max_acc
    met[mi + M_T_MAX_ACC * n] = t if up else t_max_acc
    met[mi + M_MAX_ACC * n] = acc if up else max_acc
    down = acc < min_acc
    met[mi + M_T_MIN_ACC * n] = t if down else t_min_acc
    met[mi + M_MIN_ACC * n] = acc if down else min_acc
    up = jerk > max_jerk
    met[mi + M_T_MAX_JERK * n] = t if up else t_max_jerk
    met[mi + M_MAX_JERK * n] = jerk if up else max_jerk
    down = jerk < min_jerk
    met[mi + M_T_MIN_JERK * n] = t if down else t_min_jerk
    met[mi + M_MIN_JERK * n] = jerk if down else min_jerk
    met[mi + M_SUM_ACC2 * n] += acc * acc
    met[mi + M_SUM_JERK2 * n] += jerk * jerk
    met[mi + M_MAX_TRAVEL * n] = max(met[mi + M_MAX_TRAVEL * n], abs(s[si + S_Y * n] - x))
    static_load = (p[pi + P_M1 * n] + p[pi + P_M2 * n]) * p[pi + P_G * n]
    met[mi + M_MAX_DYN_TIRE * n] = max(met[mi + M_MAX_DYN_TIRE * n], abs(tire - static_load))
    met[mi + M_MIN_TIRE * n] = min(met[mi + M_MIN_TIRE * n], tire)
    met[mi + M_LIFTOFF * n] = 1.0 if tire <= 0.0 else liftoff
    met[mi + M_ENERGY * n] = s[si + S_E * n]
    met[mi + M_MAX_R1 * n] = max(met[mi + M_MAX_R1 * n], s[si + S_R1 * n])
    met[mi + M_MAX_R2 * n] = max(met[mi + M_MAX_R2 * n], s[si + (S_R1 + 2) * n])
    met[mi + M_N_SAMPLES * n] += 1.0
    met[mi + M_FINAL_ROAD * n] = o[oi + O_ROAD * n]


@njit(**_HOT)
def _metrics_update(met, t, s, o, p):
    _metrics_at(met, 0, 1, t, s, 0, o, 0, p, 0)


# --- the batch kernel: blocks of LANES cases, structure of arrays ---------------------------
#: cases integrated side by side; the loops over them are what the compiler vectorises
LANES = 32
# rows of a block's work array (each row holds one quantity for the LANES cases)
_W_S = 0  # state at the start of the step
_W_K1 = _W_S + N_STATES  # derivative there (first same as last)
_W_K2 = _W_K1 + N_STATES
_W_K3 = _W_K2 + N_STATES
_W_K4 = _W_K3 + N_STATES
_W_TMP = _W_K4 + N_STATES  # stage state
_W_OUT = _W_TMP + N_STATES  # state at the end of the step
_W_DS = _W_OUT + N_STATES  # derivative there
_W_O = _W_DS + N_STATES  # outputs there
_W_T = _W_O + N_OUTPUTS  # start time of the step
_W_H = _W_T + 1  # step
_W_ZH = _W_H + 1  # road height at mid-step
_W_ZE = _W_ZH + 1  # road height at the end of the step
_W_FR = _W_ZE + 1  # friction shape of the stage state
_W_EV = _W_FR + 1  # 1.0 where the step has a valve event (redone by event_step)
_W_MET = _W_EV + 1  # metrics
_W_P = _W_MET + N_METRICS  # parameters
_W_MODE = _W_P + N_PARAMS  # valve modes (as floats)
_W_ROWS = _W_MODE + N_VALVES
# Parameters and modes live in the same array as the states so that the compiler sees one
# base pointer with constant row distances: no run-time alias checks, which LLVM does not
# emit for loops of so few iterations.


@njit(**_LANE)
def _row_moves(i, two_valves):
    """Whether state row ``i`` can change in a block: the down valve's two rows only with
    ``two_valves`` (without a down valve their derivative is zero, so they are not updated)."""
    return two_valves or i < S_R2 or i > S_VR2


@njit(**_HOT)
def _lane_stage(w, src, k, a, frictional, zrow, dst, full, two_valves, extras):
    """One RK4 stage for all lanes: ``tmp = src + a h k``, then ``dst = f(tmp)``.

    With ``full`` the outputs go to the output rows too.  ``frictional`` says whether a lane
    has Coulomb friction, whose tanh is evaluated lane by lane (it does not vectorise).
    """
    for l in range(LANES):
        ah = a * w[_W_H * LANES + l]
        for i in range(N_STATES):
            if _row_moves(i, two_valves):
                w[(_W_TMP + i) * LANES + l] = w[(src + i) * LANES + l] + ah * w[(k + i) * LANES + l]
    if frictional:
        for l in range(LANES):
            v_rel = w[(_W_TMP + S_VY) * LANES + l] - w[(_W_TMP + S_VX) * LANES + l]
            w[_W_FR * LANES + l] = _friction_shape(v_rel, w, _W_P * LANES + l, LANES)
    for l in range(LANES):
        _eval_at(
            0.0, w[zrow * LANES + l], w[_W_FR * LANES + l], w, _W_TMP * LANES + l, w, _W_MODE * LANES + l, w, _W_P * LANES + l, LANES,
            w, dst * LANES + l, w, _W_O * LANES + l, full, two_valves, extras,
        )


@njit(**_HOT)
def _lane_roads(w, kind):
    """Road heights at mid-step and at the end of the step of every lane (rows ``_W_ZH``,
    ``_W_ZE``), for lanes that all have the piecewise road ``kind``."""
    b = _W_P + P_ROAD
    for l in range(LANES):
        t = w[_W_T * LANES + l]
        h = w[_W_H * LANES + l]
        height, t0, rate = w[(b + R_HEIGHT) * LANES + l], w[(b + R_T0) * LANES + l], w[(b + R_RATE) * LANES + l]
        w[_W_ZH * LANES + l] = _road_piecewise(t + 0.5 * h, kind, height, t0, rate)
        w[_W_ZE * LANES + l] = _road_piecewise(t + h, kind, height, t0, rate)


@njit(**_HOT)
def _lane_step(w, rt, rz, frictional, piecewise, road_kind, two_valves, extras):
    """One RK4 step of every lane with its valve modes held; flags the lanes with an event.

    The step is computed exactly as :func:`rk4_step` does it; a lane without an event takes
    it (state and first-same-as-last derivative), a lane with one keeps its start state and
    is flagged in row ``_W_EV`` to be redone by :func:`event_step`.  Returns the flag count.
    ``two_valves`` and ``extras`` are as in :func:`_eval_at` and must hold for every lane;
    ``frictional`` says whether any lane has friction (only with ``extras``).
    """
    # the road kind as a constant in each call, so that each loop computes only its own road
    if piecewise and road_kind == ROAD_STEP:
        _lane_roads(w, ROAD_STEP)
    elif piecewise and road_kind == ROAD_RAMP:
        _lane_roads(w, ROAD_RAMP)
    elif piecewise:
        _lane_roads(w, ROAD_BUMP)
    else:
        for l in range(LANES):
            t = w[_W_T * LANES + l]
            h = w[_W_H * LANES + l]
            w[_W_ZH * LANES + l] = _road_at(t + 0.5 * h, w, _W_P * LANES + l, LANES, rt, rz)
            w[_W_ZE * LANES + l] = _road_at(t + h, w, _W_P * LANES + l, LANES, rt, rz)
    # the stages of rk4_step: tmp = s + 0.5 h k1, s + 0.5 h k2, s + h k3
    _lane_stage(w, _W_S, _W_K1, 0.5, frictional, _W_ZH, _W_K2, False, two_valves, extras)
    _lane_stage(w, _W_S, _W_K2, 0.5, frictional, _W_ZH, _W_K3, False, two_valves, extras)
    _lane_stage(w, _W_S, _W_K3, 1.0, frictional, _W_ZE, _W_K4, False, two_valves, extras)
    for l in range(LANES):
        h6 = w[_W_H * LANES + l] / 6.0
        for i in range(N_STATES):
            if _row_moves(i, two_valves):
                w[(_W_OUT + i) * LANES + l] = w[(_W_S + i) * LANES + l] + h6 * (
                    w[(_W_K1 + i) * LANES + l]
                    + 2.0 * w[(_W_K2 + i) * LANES + l]
                    + 2.0 * w[(_W_K3 + i) * LANES + l]
                    + w[(_W_K4 + i) * LANES + l]
                )
    if frictional:
        for l in range(LANES):
            v_rel = w[(_W_OUT + S_VY) * LANES + l] - w[(_W_OUT + S_VX) * LANES + l]
            w[_W_FR * LANES + l] = _friction_shape(v_rel, w, _W_P * LANES + l, LANES)
    for l in range(LANES):
        _eval_at(
            0.0, w[_W_ZE * LANES + l], w[_W_FR * LANES + l], w, _W_OUT * LANES + l, w, _W_MODE * LANES + l,
            w, _W_P * LANES + l, LANES, w, _W_DS * LANES + l, w, _W_O * LANES + l, True, two_valves, extras,
        )
        event = _has_event(
            w, _W_O * LANES + l, w, _W_OUT * LANES + l, w, _W_MODE * LANES + l, w, _W_P * LANES + l, LANES, two_valves
        )
        w[_W_EV * LANES + l] = 1.0 if event else 0.0
        for i in range(N_STATES):
            if _row_moves(i, two_valves):
                s_old, k_old = w[(_W_S + i) * LANES + l], w[(_W_K1 + i) * LANES + l]
                s_new, k_new = w[(_W_OUT + i) * LANES + l], w[(_W_DS + i) * LANES + l]
                w[(_W_S + i) * LANES + l] = s_old if event else s_new
                w[(_W_K1 + i) * LANES + l] = k_old if event else k_new
    n_events = 0
    for l in range(LANES):
        if w[_W_EV * LANES + l] != 0.0:
            n_events += 1
    return n_events


@njit(**_HOT)
def _lane_sample(w, l, t):
    """Add the current state of lane ``l`` (time ``t``) to its metrics."""
    _metrics_at(w, _W_MET * LANES + l, LANES, t, w, _W_S * LANES + l, w, _W_O * LANES + l, w, _W_P * LANES + l)


@njit(**_HOT)
def _lane_metrics(w):
    """Add the end of the step just taken by every lane to its metrics."""
    for l in range(LANES):
        t = w[_W_T * LANES + l] + w[_W_H * LANES + l]
        _metrics_at(w, _W_MET * LANES + l, LANES, t, w, _W_S * LANES + l, w, _W_O * LANES + l, w, _W_P * LANES + l)


@njit(**_HOT)
def _lane_get(w, l, s, k1, m):
    for i in range(N_STATES):
        s[i] = w[(_W_S + i) * LANES + l]
        k1[i] = w[(_W_K1 + i) * LANES + l]
    for j in range(N_VALVES):
        m[j] = int(w[(_W_MODE + j) * LANES + l])


@njit(**_HOT)
def _lane_stepped(w, l, s, two_valves, out, ds, o):
    """The whole step that :func:`_lane_step` computed for lane ``l`` (from ``s``): the end
    state ``out``, its derivative ``ds`` and outputs ``o``, as :func:`rk4_step` leaves them."""
    for i in range(N_STATES):
        moves = _row_moves(i, two_valves)
        out[i] = w[(_W_OUT + i) * LANES + l] if moves else s[i]
        ds[i] = w[(_W_DS + i) * LANES + l] if moves else 0.0
    for i in range(N_OUTPUTS):
        o[i] = w[(_W_O + i) * LANES + l]


@njit(**_HOT)
def _lane_put(w, l, s, k1, m, o):
    for i in range(N_STATES):
        w[(_W_S + i) * LANES + l] = s[i]
        w[(_W_K1 + i) * LANES + l] = k1[i]
    for i in range(N_OUTPUTS):
        w[(_W_O + i) * LANES + l] = o[i]
    for j in range(N_VALVES):
        w[(_W_MODE + j) * LANES + l] = float(m[j])


@njit(cache=True, error_model="numpy")
def _run_block(cases, s0, params, rt, rz, t0, dt, n_steps, met):
    """Integrate up to LANES cases side by side; their metrics go to ``met[cases]``.

    Every step of every case is computed as :func:`integrate` computes it: the lanes advance
    together with their own steps, a step with a valve event is redone for its lane by
    :func:`event_step`, and the steps a lane has beyond the block's shortest run are done
    lane by lane at the end.
    """
    n_real = cases.shape[0]
    w = np.zeros(_W_ROWS * LANES)
    n = s0.shape[1]
    s, out = np.empty(n), np.empty(n)
    k1, k2, k3, k4 = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    tmp, ds = np.empty(n), np.empty(n)
    o = np.empty(N_OUTPUTS)
    m = np.empty(N_VALVES, dtype=np.int64)
    frictional = False
    two_valves = False
    extras = False
    piecewise = True
    road_kind = int(params[cases[0], P_ROAD + R_KIND])
    common = n_steps[cases[0]]
    for l in range(LANES):
        c = cases[min(l, n_real - 1)]  # spare lanes repeat the last case
        p = params[c]
        for k in range(N_PARAMS):
            w[(_W_P + k) * LANES + l] = p[k]
        frictional = frictional or p[P_FC] > 0.0
        two_valves = two_valves or p[P_VALVE2 + V_ON] > 0.0
        extras = extras or p[P_FC] > 0.0 or p[P_LIFT] > 0.0 or p[P_FBO] < np.inf
        kind = int(p[P_ROAD + R_KIND])
        piecewise = piecewise and kind == road_kind and (kind == ROAD_STEP or kind == ROAD_RAMP or kind == ROAD_BUMP)
        common = min(common, n_steps[c])
        s[:] = s0[c]
        m[:] = initial_modes(t0, s, p, rt, rz)
        evaluate(t0, s, m, p, rt, rz, k1, o)
        _lane_put(w, l, s, k1, m, o)
        _metrics_init_at(w, _W_MET * LANES + l, LANES)
        _lane_sample(w, l, t0)
        w[_W_H * LANES + l] = dt[c]
    for step in range(1, common + 1):
        for l in range(LANES):
            w[_W_T * LANES + l] = t0 + (step - 1) * w[_W_H * LANES + l]
        # the flags as constants in each call, so that each compiled step has only its parts
        if two_valves:
            n_events = _lane_step(w, rt, rz, frictional, piecewise, road_kind, True, True)
        elif extras:
            n_events = _lane_step(w, rt, rz, frictional, piecewise, road_kind, False, True)
        else:
            n_events = _lane_step(w, rt, rz, False, piecewise, road_kind, False, False)
        if n_events > 0:
            for l in range(LANES):
                if w[_W_EV * LANES + l] != 0.0:
                    c = cases[min(l, n_real - 1)]
                    _lane_get(w, l, s, k1, m)
                    _lane_stepped(w, l, s, two_valves, out, ds, o)
                    event_step(w[_W_T * LANES + l], s, m, dt[c], params[c], rt, rz, out, k1, k2, k3, k4, tmp, o, ds, True)
                    _lane_put(w, l, s, k1, m, o)
        _lane_metrics(w)
    for l in range(n_real):
        c = cases[l]
        h = dt[c]
        if n_steps[c] > common:
            _lane_get(w, l, s, k1, m)
            for i in range(N_OUTPUTS):
                o[i] = w[(_W_O + i) * LANES + l]
            for step in range(common + 1, n_steps[c] + 1):
                t = t0 + (step - 1) * h
                event_step(t, s, m, h, params[c], rt, rz, out, k1, k2, k3, k4, tmp, o, ds)
                _lane_put(w, l, s, k1, m, o)
                _lane_sample(w, l, t + h)
        for i in range(N_METRICS):
            met[c, i] = w[(_W_MET + i) * LANES + l]


@njit(cache=True, parallel=True, error_model="numpy")
def integrate_batch(s0, params, rt, rz, t0, dt, n_steps):
    """Integrate many cases in parallel and return their metrics, shape ``(n_cases, N_METRICS)``.

    ``s0`` is ``(n_cases, N_STATES)``, ``params`` ``(n_cases, N_PARAMS)``; ``dt`` and
    ``n_steps`` are per case.  Every step of every case is a metric sample.  Cases are sorted
    by their step count and run in blocks of ``LANES`` (see :func:`_run_block`).
    """
    n_cases = s0.shape[0]
    met = np.empty((n_cases, N_METRICS))
    order = np.argsort(n_steps, kind="mergesort")
    n_blocks = (n_cases + LANES - 1) // LANES
    for b in prange(n_blocks):
        _run_block(order[b * LANES : min((b + 1) * LANES, n_cases)], s0, params, rt, rz, t0, dt, n_steps, met)
    return met


@njit(cache=True, error_model="numpy")
def metrics_of(times, states, modes, p, rt, rz):
    """The batch metrics (``M_*``) of a recorded run, by the same update the batch uses."""
    met = np.empty(N_METRICS)
    _metrics_init(met)
    ds = np.empty(states.shape[1])
    o = np.empty(N_OUTPUTS)
    for i in range(times.shape[0]):
        evaluate(times[i], states[i], modes[i], p, rt, rz, ds, o)
        _metrics_update(met, times[i], states[i], o, p)
    return met
