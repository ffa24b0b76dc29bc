"""Compiled kernel of a rigid body on several corners: the half car of Appendix D (eqs. D.1-D.4)
and the 7-degree-of-freedom full car.

The body has heave z, pitch theta (nose up) and roll phi (left side up); corner ``c`` sits at
``l_c`` forward of the centre of gravity and ``w_c`` to its left, so the body point above it
moves u_c = z + l_c theta + w_c phi.  Each corner is a quarter car without its body: a wheel
on a tire, a spring and a damper, and the damper's valves.  Every corner's physics is the
quarter car's own (:mod:`smoothride.kernel.model`: its damper force law, its rate, its valve
equation, its road; :mod:`smoothride.kernel.events`: its stops), read from that corner's packed
quarter-car parameter vector, so no equation is written twice:

    M z''        = sum_c F_c,     F_c = damper_c(V_c, m_c) + k_c (y_c - u_c)       (D.1)
    I_p theta''  = sum_c l_c F_c                                                   (D.4)
    I_r phi''    = sum_c w_c F_c
    m2_c y_c''   = Kt_c (z_c(t - delay_c) - y_c) - F_c                              (D.2, D.3)

with V_c = y_c' - u_c'.  A zero inertia locks its rotation (the half car has no roll).  Jerk and
the third derivatives of the rotations are exact: sum of dF_c/dt over M, I_p, I_r.
"""

from __future__ import annotations

import numpy as np

from smoothride.kernel.compiler import HOT, njit
from smoothride.kernel.events import MAX_EVENTS_PER_STEP, land_on_stop, release_fraction, stop_fraction
from smoothride.kernel.layout import (
    AT_CLOSED_STOP,
    FREE,
    N_PARAMS,
    N_VALVE_PARAMS,
    P_A,
    P_AC,
    P_G,
    P_INV_M2,
    P_K,
    P_KT,
    P_LIFT,
    P_M1,
    P_M2,
    P_VALVE1,
    V_ON,
    V_RMAX,
)
from smoothride.kernel.orifice import damper_linear, damper_rate, damper_total, friction_shape
from smoothride.kernel.road import road_height
from smoothride.kernel.valve import valve_acceleration, valve_area, valve_rhs

# body parameters
B_MASS, B_PITCH, B_ROLL = 0, 1, 2
N_BODY_PARAMS = 3
# corner geometry (rows of ``geo``)
G_LONG, G_LAT, G_DELAY, G_TRACK = 0, 1, 2, 3
# state: body, then corners
X_Z, X_VZ, X_TH, X_VTH, X_PH, X_VPH = 0, 1, 2, 3, 4, 5
N_BODY_STATES = 6
C_Y, C_VY, C_R1, C_VR1, C_R2, C_VR2, C_E = 0, 1, 2, 3, 4, 5, 6
N_CORNER_STATES = 7
# outputs: body, then corners
Y_ACC, Y_JERK, Y_PITCH_ACC, Y_PITCH_JERK, Y_ROLL_ACC, Y_ROLL_JERK = 0, 1, 2, 3, 4, 5
N_BODY_OUTPUTS = 6
Q_WHEEL_ACC, Q_FORCE, Q_RATIO, Q_ROAD, Q_TIRE, Q_VREL = 0, 1, 2, 3, 4, 5
N_CORNER_OUTPUTS = 6
_SCRATCH = 4  # per corner: f_linear, ratio, ratio_rate, v_rel


def n_states(n_corners: int) -> int:
    """Length of the state vector of the rigid body on ``n_corners`` corners.

    Parameters
    ----------
    n_corners : int
        Number of corners.

    Returns
    -------
    n : int
        Length of the rigid body's state vector.
    """
    return N_BODY_STATES + N_CORNER_STATES * n_corners


@njit(**HOT)
def evaluate(t, s, mode, pb, pc, geo, rt, rz, ds, o, scratch):
    """Right-hand side ``ds`` and outputs ``o`` of the rigid body on ``geo.shape[0]`` corners.

    ``rt``, ``rz`` hold one sampled road per row (a track); corner ``c`` reads row
    ``geo[c, G_TRACK]`` (rows padded past their end hold their last height).

    Parameters
    ----------
    t : float
        Time [s].
    s : ndarray
        State [SI, entry by entry as smoothride.kernel.vehicle's ``X_*`` and ``C_*`` list them].
    mode : ndarray of int
        Valve modes, two per corner.
    pb : ndarray
        Body parameters: mass [kg], pitch and roll inertia [kg m^2] (``B_*``; a zero inertia locks its
        rotation).
    pc : ndarray
        Corners' packed quarter-car parameters [SI, entry by entry as smoothride.kernel.layout lists them],
        ``N_PARAMS`` per corner, corner after corner.
    geo : ndarray
        Corner geometry, shape ``(n_corners, 4)``: forward and left offsets [m], road delay [s] and track row
        (``G_*``).
    rt : ndarray
        Sample times of the sampled roads [s], one row per track.
    rz : ndarray
        Road heights at ``rt`` [m], one row per track.
    ds : ndarray
        Written: the state's derivative [SI per s, entry by entry as smoothride.kernel.vehicle's ``X_*`` and
        ``C_*`` list the states].
    o : ndarray
        Written: the outputs [SI, entry by entry as smoothride.kernel.vehicle's ``Y_*`` and ``Q_*`` list
        them].
    scratch : ndarray
        Scratch, four entries per corner [SI, mixed: N, -, 1/s, m/s].
    """
    nc = geo.shape[0]
    z, vz = s[X_Z], s[X_VZ]
    th, vth = s[X_TH], s[X_VTH]
    ph, vph = s[X_PH], s[X_VPH]
    fz = 0.0
    mth = 0.0
    mph = 0.0
    for c in range(nc):
        q = c * N_PARAMS
        b = N_BODY_STATES + c * N_CORNER_STATES
        l, w = geo[c, G_LONG], geo[c, G_LAT]
        u = z + l * th + w * ph
        du = vz + l * vth + w * vph
        y, vy = s[b + C_Y], s[b + C_VY]
        r1, vr1, r2, vr2 = s[b + C_R1], s[b + C_VR1], s[b + C_R2], s[b + C_VR2]
        m1, m2 = mode[2 * c], mode[2 * c + 1]
        track = int(geo[c, G_TRACK])
        road = road_height(t - geo[c, G_DELAY], pc, q, 1, rt[track], rz[track])
        v_rel = vy - du
        a1, a1_rate = valve_area(pc, q, 1, P_VALVE1, r1, vr1, m1)
        a2, a2_rate = valve_area(pc, q, 1, P_VALVE1 + N_VALVE_PARAMS, r2, vr2, m2)
        area = pc[q + P_AC] + a1 + a2
        ratio = pc[q + P_A] / area
        friction = friction_shape(v_rel, pc, q, 1)
        f_lin = damper_linear(v_rel, ratio, pc, q, 1)
        force = damper_total(f_lin, friction, pc, q, 1)
        static_load = (pc[q + P_M1] + pc[q + P_M2]) * pc[q + P_G]
        tire = pc[q + P_KT] * (road - y)
        if pc[q + P_LIFT] > 0.0 and tire < -static_load:
            tire = -static_load
        spring = pc[q + P_K] * (y - u)
        f_body = force + spring
        ay = (tire - f_body) * pc[q + P_INV_M2]
        fz += f_body
        mth += l * f_body
        mph += w * f_body
        dr1, dvr1 = valve_rhs(pc, q, 1, 0, r1, vr1, m1, ay, v_rel)
        dr2, dvr2 = valve_rhs(pc, q, 1, 1, r2, vr2, m2, ay, v_rel)
        ds[b + C_Y] = vy
        ds[b + C_VY] = ay
        ds[b + C_R1] = dr1
        ds[b + C_VR1] = dvr1
        ds[b + C_R2] = dr2
        ds[b + C_VR2] = dvr2
        ds[b + C_E] = force * v_rel
        k = N_BODY_OUTPUTS + c * N_CORNER_OUTPUTS
        o[k + Q_WHEEL_ACC] = ay
        o[k + Q_FORCE] = force
        o[k + Q_RATIO] = ratio
        o[k + Q_ROAD] = road
        o[k + Q_TIRE] = tire + static_load
        o[k + Q_VREL] = v_rel
        h = c * _SCRATCH
        scratch[h] = f_lin
        scratch[h + 1] = ratio
        scratch[h + 2] = -ratio * (a1_rate + a2_rate) / area
        scratch[h + 3] = v_rel
    az = fz / pb[B_MASS]
    ath = mth / pb[B_PITCH] if pb[B_PITCH] > 0.0 else 0.0
    aph = mph / pb[B_ROLL] if pb[B_ROLL] > 0.0 else 0.0
    ds[X_Z] = vz
    ds[X_VZ] = az
    ds[X_TH] = vth if pb[B_PITCH] > 0.0 else 0.0
    ds[X_VTH] = ath
    ds[X_PH] = vph if pb[B_ROLL] > 0.0 else 0.0
    ds[X_VPH] = aph
    # jerk: the rate of every corner force, with the body accelerations now known
    dfz = 0.0
    dmth = 0.0
    dmph = 0.0
    for c in range(nc):
        q = c * N_PARAMS
        h = c * _SCRATCH
        l, w = geo[c, G_LONG], geo[c, G_LAT]
        k = N_BODY_OUTPUTS + c * N_CORNER_OUTPUTS
        v_rel = scratch[h + 3]
        rel_acc = o[k + Q_WHEEL_ACC] - (az + l * ath + w * aph)
        rate = damper_rate(scratch[h], v_rel, rel_acc, scratch[h + 1], scratch[h + 2], pc, q, 1)
        df = rate + pc[q + P_K] * v_rel
        dfz += df
        dmth += l * df
        dmph += w * df
    o[Y_ACC] = az
    o[Y_JERK] = dfz / pb[B_MASS]
    o[Y_PITCH_ACC] = ath
    o[Y_PITCH_JERK] = dmth / pb[B_PITCH] if pb[B_PITCH] > 0.0 else 0.0
    o[Y_ROLL_ACC] = aph
    o[Y_ROLL_JERK] = dmph / pb[B_ROLL] if pb[B_ROLL] > 0.0 else 0.0


@njit(**HOT)
def _release(o, s, mode, c, j, pc):
    """How hard valve ``j`` of corner ``c`` is pushed off the stop it rests on [m/s^2]."""
    q = c * N_PARAMS
    k = N_BODY_OUTPUTS + c * N_CORNER_OUTPUTS
    r = s[N_BODY_STATES + c * N_CORNER_STATES + C_R1 + 2 * j]
    acc = valve_acceleration(pc, q, 1, P_VALVE1 + j * N_VALVE_PARAMS, 1.0 - 2.0 * j, r, 0.0, o[k + Q_WHEEL_ACC],
                             o[k + Q_VREL])
    return acc if mode[2 * c + j] == AT_CLOSED_STOP else -acc


@njit(**HOT)
def _rk4(t, s, mode, h, pb, pc, geo, rt, rz, out, k1, k2, k3, k4, tmp, o, ds, scratch):
    """One RK4 step with the modes fixed; ``k1`` holds f(t, s); ``ds``, ``o`` end at ``out``."""
    n = s.shape[0]
    for i in range(n):
        tmp[i] = s[i] + 0.5 * h * k1[i]
    evaluate(t + 0.5 * h, tmp, mode, pb, pc, geo, rt, rz, k2, o, scratch)
    for i in range(n):
        tmp[i] = s[i] + 0.5 * h * k2[i]
    evaluate(t + 0.5 * h, tmp, mode, pb, pc, geo, rt, rz, k3, o, scratch)
    for i in range(n):
        tmp[i] = s[i] + h * k3[i]
    evaluate(t + h, tmp, mode, pb, pc, geo, rt, rz, k4, o, scratch)
    for i in range(n):
        out[i] = s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    evaluate(t + h, out, mode, pb, pc, geo, rt, rz, ds, o, scratch)


@njit(**HOT)
def _step(t, s, mode, dt, pb, pc, geo, rt, rz, out, k1, k2, k3, k4, tmp, o, o0, ds, scratch):
    """Advance by ``dt`` splitting the step at every valve stop event (as the quarter car's
    :func:`~smoothride.kernel.rk4.event_step`, over every valve of every corner)."""
    n = s.shape[0]
    nc = geo.shape[0]
    remaining = dt
    tc = t
    events = 0
    while remaining > 0.0:
        for i in range(o.shape[0]):
            o0[i] = o[i]
        _rk4(tc, s, mode, remaining, pb, pc, geo, rt, rz, out, k1, k2, k3, k4, tmp, o, ds, scratch)
        theta = 2.0
        which = -1
        if events < MAX_EVENTS_PER_STEP:
            for c in range(nc):
                for j in range(2):
                    q = c * N_PARAMS
                    if pc[q + P_VALVE1 + j * N_VALVE_PARAMS + V_ON] <= 0.0:
                        continue
                    ir = N_BODY_STATES + c * N_CORNER_STATES + C_R1 + 2 * j
                    r_max = pc[q + P_VALVE1 + j * N_VALVE_PARAMS + V_RMAX]
                    th = 2.0
                    if mode[2 * c + j] == FREE:
                        th = stop_fraction(s[ir], s[ir + 1], out[ir], out[ir + 1], r_max, remaining)
                    else:
                        g1 = _release(o, out, mode, c, j, pc)
                        if g1 > 0.0:
                            th = release_fraction(_release(o0, s, mode, c, j, pc), g1)
                    if th < theta:
                        theta = th
                        which = 2 * c + j
        if which < 0:
            for i in range(n):
                s[i] = out[i]
                k1[i] = ds[i]
            return events
        h = theta * remaining
        if h > 0.0:
            _rk4(tc, s, mode, h, pb, pc, geo, rt, rz, out, k1, k2, k3, k4, tmp, o, ds, scratch)
            for i in range(n):
                s[i] = out[i]
            tc += h
            remaining -= h
        if remaining < 1e-12 * dt:
            remaining = 0.0
        c, j = which // 2, which % 2
        ir = N_BODY_STATES + c * N_CORNER_STATES + C_R1 + 2 * j
        r_max = pc[c * N_PARAMS + P_VALVE1 + j * N_VALVE_PARAMS + V_RMAX]
        if mode[which] == FREE:
            mode[which] = land_on_stop(s, ir, r_max)
            evaluate(tc, s, mode, pb, pc, geo, rt, rz, k1, o, scratch)
            if _release(o, s, mode, c, j, pc) > 0.0:
                mode[which] = FREE
                evaluate(tc, s, mode, pb, pc, geo, rt, rz, k1, o, scratch)
        else:
            mode[which] = FREE
            evaluate(tc, s, mode, pb, pc, geo, rt, rz, k1, o, scratch)
        events += 1
    return events


@njit(cache=True, error_model="numpy")
def integrate(s0, pb, pc, geo, rt, rz, dt, n_steps):
    """Fixed-step RK4 with valve-stop events from rest; returns ``(times, states, outputs)``.

    Parameters
    ----------
    s0 : ndarray
        Initial state [SI, entry by entry as smoothride.kernel.vehicle's ``X_*`` and ``C_*`` list them].
    pb : ndarray
        Body parameters: mass [kg], pitch and roll inertia [kg m^2].
    pc : ndarray
        Corners' packed quarter-car parameters [SI, entry by entry as smoothride.kernel.layout lists them],
        ``N_PARAMS`` per corner.
    geo : ndarray
        Corner geometry, shape ``(n_corners, 4)``: forward and left offsets [m], road delay [s] and track row
        (``G_*``).
    rt : ndarray
        Sample times of the sampled roads [s], one row per track.
    rz : ndarray
        Road heights at ``rt`` [m], one row per track.
    dt : float
        Step size [s].
    n_steps : int
        Number of steps.

    Returns
    -------
    times : ndarray
        Sample times [s].
    states : ndarray
        States [SI, entry by entry as smoothride.kernel.vehicle's ``X_*`` and ``C_*`` list them], one row per
        sample.
    outputs : ndarray
        Outputs [SI, entry by entry as smoothride.kernel.vehicle's ``Y_*`` and ``Q_*`` list them], one row per
        sample.
    """
    n = s0.shape[0]
    nc = geo.shape[0]
    n_out = N_BODY_OUTPUTS + N_CORNER_OUTPUTS * nc
    times = np.empty(n_steps + 1)
    states = np.empty((n_steps + 1, n))
    outs = np.empty((n_steps + 1, n_out))
    s = s0.copy()
    mode = np.zeros(2 * nc, dtype=np.int64)
    out, k1, k2, k3, k4 = np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    tmp, ds = np.empty(n), np.empty(n)
    o, o0 = np.empty(n_out), np.empty(n_out)
    scratch = np.empty(_SCRATCH * nc)
    evaluate(0.0, s, mode, pb, pc, geo, rt, rz, k1, o, scratch)
    for c in range(nc):  # closed valves rest on their stop unless pushed open
        for j in range(2):
            if pc[c * N_PARAMS + P_VALVE1 + j * N_VALVE_PARAMS + V_ON] > 0.0:
                mode[2 * c + j] = AT_CLOSED_STOP
                if _release(o, s, mode, c, j, pc) > 0.0:
                    mode[2 * c + j] = FREE
    evaluate(0.0, s, mode, pb, pc, geo, rt, rz, k1, o, scratch)
    times[0] = 0.0
    states[0] = s
    outs[0] = o
    for step in range(1, n_steps + 1):
        _step((step - 1) * dt, s, mode, dt, pb, pc, geo, rt, rz, out, k1, k2, k3, k4, tmp, o, o0, ds, scratch)
        times[step] = step * dt
        states[step] = s
        outs[step] = o
    return times, states, outs
