"""The quarter-car model assembled: the compiled right-hand side every solver uses, from its parts
(:mod:`~smoothride.kernel.road`, :mod:`~smoothride.kernel.body`, :mod:`~smoothride.kernel.orifice`,
:mod:`~smoothride.kernel.valve` and the damper concepts' :mod:`~smoothride.kernel.concepts`).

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

import numpy as np

from smoothride.kernel.body import body_acceleration, tire_force, wheel_acceleration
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
    P_C,
    P_INV_B,
    P_INV_M1,
    P_INV_M2,
    P_K,
    P_KIND,
    P_KT,
    P_VALVE1,
    S_COEFF,
    S_E,
    S_INERTER_VELOCITY,
    S_R1,
    S_VX,
    S_VY,
    S_X,
    S_Y,
    SA_SLIDE,
)
from smoothride.kernel.orifice import (
    damper_linear,
    damper_rate,
    damper_total,
    friction_shape,
)
from smoothride.kernel.road import road_height, road_rate
from smoothride.kernel.valve import valve_area, valve_rhs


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

