"""The batch kernel: many quarter cars on one road, in parallel, metrics only (no histories).

Implements no thesis equation of its own: every step of every case is the step that
:func:`smoothride.kernel.rk4.integrate` takes (eqs. 2.1-2.2 and 2.8 by
:func:`smoothride.kernel.model.evaluate_at`, the same events), to the bit, and every step is a
sample of :func:`smoothride.kernel.metrics.metrics_update`.  Cases run in blocks of
:data:`LANES` side by side, structure of arrays, so that the compiler vectorises the loops
over them.
"""

from __future__ import annotations

import numpy as np
from numba import prange

from smoothride.kernel.compiler import BLOCK, HOT, LANE, batch_lanes, njit
from smoothride.kernel.events import has_event, initial_modes
from smoothride.kernel.layout import (
    DAMPER_ORIFICE,
    N_FILTER,
    N_METRICS,
    N_OUTPUTS,
    N_PARAMS,
    N_STATES,
    N_VALVES,
    P_FBO,
    P_FC,
    P_KIND,
    P_LIFT,
    P_ROAD,
    P_VALVE2,
    R_HEIGHT,
    R_KIND,
    R_RATE,
    R_T0,
    ROAD_BUMP,
    ROAD_RAMP,
    ROAD_STEP,
    RUN_RING,
    S_R2,
    S_VR2,
    S_VX,
    S_VY,
    V_ON,
)
from smoothride.kernel.metrics import metrics_init, metrics_update, running_update
from smoothride.kernel.model import evaluate, evaluate_at
from smoothride.kernel.orifice import friction_shape
from smoothride.kernel.rk4 import event_step
from smoothride.kernel.road import road_height, road_piecewise, road_rate

#: a block of at most this many cases takes them one by one with scalar steps (the loop that ends
#: every block's longer cases), as fast as the lanes for three cases and faster for fewer: one 1.0 s
#: step response of shock #1 takes 0.64 ms so against 1.79 ms in a block of 32 lanes, one of the
#: lab rig's (with friction) 8.2 ms against 24 ms (docs/performance.md, "Small batches")
SCALAR_CASES = 3
#: cases integrated side by side (per instruction set, see compiler.batch_lanes); the loops over
#: them are what the compiler vectorises
LANES = batch_lanes()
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
_W_ZR = _W_ZE + 1  # road rate at the end of the step (only with the damper concepts)
_W_FR = _W_ZR + 1  # friction shape of the stage state
_W_EV = _W_FR + 1  # 1.0 where the step has a valve event (redone by event_step)
_W_MET = _W_EV + 1  # metrics
_W_P = _W_MET + N_METRICS  # parameters
_W_MODE = _W_P + N_PARAMS  # valve modes (as floats)
_W_F = _W_MODE + N_VALVES  # the weighting filter (kernel.layout.F_*)
_W_ROWS = _W_F + N_FILTER
# Parameters and modes live in the same array as the states so that the compiler sees one
# base pointer with constant row distances: no run-time alias checks, which LLVM does not
# emit for loops of so few iterations.


@njit(**LANE)
def _row_moves(i, two_valves):
    """Whether state row ``i`` can change in a block: the down valve's two rows only with
    ``two_valves`` (without a down valve their derivative is zero, so they are not updated)."""
    return two_valves or i < S_R2 or i > S_VR2


@njit(**LANE)
def _lane_stage(w, src, k, a, frictional, zrow, dst, full, two_valves, extras, concepts):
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
            w[_W_FR * LANES + l] = friction_shape(v_rel, w, _W_P * LANES + l, LANES)
    for l in range(LANES):
        evaluate_at(
            0.0, w[zrow * LANES + l], w[_W_FR * LANES + l], w, _W_TMP * LANES + l, w, _W_MODE * LANES + l,
            w, _W_P * LANES + l, LANES,
            w, dst * LANES + l, w, _W_O * LANES + l, full, two_valves, extras, concepts, 0.0,
        )


@njit(**HOT)
def _lane_roads(w, kind):
    """Road heights at mid-step and at the end of the step of every lane (rows ``_W_ZH``,
    ``_W_ZE``), for lanes that all have the piecewise road ``kind``."""
    b = _W_P + P_ROAD
    for l in range(LANES):
        t = w[_W_T * LANES + l]
        h = w[_W_H * LANES + l]
        height, t0, rate = w[(b + R_HEIGHT) * LANES + l], w[(b + R_T0) * LANES + l], w[(b + R_RATE) * LANES + l]
        w[_W_ZH * LANES + l] = road_piecewise(t + 0.5 * h, kind, height, t0, rate)
        w[_W_ZE * LANES + l] = road_piecewise(t + h, kind, height, t0, rate)


@njit(**LANE)
def _lane_step(w, rt, rz, frictional, piecewise, road_kind, two_valves, extras, concepts):
    """One RK4 step of every lane with its valve modes held; flags the lanes with an event.

    The step is computed exactly as :func:`~smoothride.kernel.rk4.rk4_step` does it; a lane
    without an event takes it (state and first-same-as-last derivative), a lane with one keeps
    its start state and is flagged in row ``_W_EV`` to be redone by
    :func:`~smoothride.kernel.rk4.event_step`.  Returns the flag count.  ``two_valves`` and
    ``extras`` are as in :func:`~smoothride.kernel.model.evaluate_at` and must hold for every lane
    (``concepts`` too, True or None: with True each lane's damper kind is read);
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
            w[_W_ZH * LANES + l] = road_height(t + 0.5 * h, w, _W_P * LANES + l, LANES, rt, rz)
            w[_W_ZE * LANES + l] = road_height(t + h, w, _W_P * LANES + l, LANES, rt, rz)
    if concepts is not None:  # the parallel inerter's jerk needs the road's rate
        for l in range(LANES):
            t = w[_W_T * LANES + l]
            h = w[_W_H * LANES + l]
            w[_W_ZR * LANES + l] = road_rate(t + h, w, _W_P * LANES + l, LANES, rt, rz)
    # the stages of rk4_step: tmp = s + 0.5 h k1, s + 0.5 h k2, s + h k3
    _lane_stage(w, _W_S, _W_K1, 0.5, frictional, _W_ZH, _W_K2, False, two_valves, extras, concepts)
    _lane_stage(w, _W_S, _W_K2, 0.5, frictional, _W_ZH, _W_K3, False, two_valves, extras, concepts)
    _lane_stage(w, _W_S, _W_K3, 1.0, frictional, _W_ZE, _W_K4, False, two_valves, extras, concepts)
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
            w[_W_FR * LANES + l] = friction_shape(v_rel, w, _W_P * LANES + l, LANES)
    for l in range(LANES):
        evaluate_at(
            0.0, w[_W_ZE * LANES + l], w[_W_FR * LANES + l], w, _W_OUT * LANES + l, w, _W_MODE * LANES + l,
            w, _W_P * LANES + l, LANES, w, _W_DS * LANES + l, w, _W_O * LANES + l, True, two_valves, extras,
            concepts, w[_W_ZR * LANES + l] if concepts is not None else 0.0,
        )
        event = has_event(
            w, _W_O * LANES + l, w, _W_OUT * LANES + l, w, _W_MODE * LANES + l, w, _W_P * LANES + l, LANES, two_valves,
            concepts,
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


@njit(**HOT)
def _plain_step(w, rt, rz, piecewise, road_kind):
    """:func:`_lane_step` of orifice and one-valve dampers (no down valve, no extras)."""
    return _lane_step(w, rt, rz, False, piecewise, road_kind, False, False, None)


@njit(**HOT)
def _extras_step(w, rt, rz, frictional, piecewise, road_kind):
    """:func:`_lane_step` of orifice and one-valve dampers with blow-off, friction or lift-off."""
    return _lane_step(w, rt, rz, frictional, piecewise, road_kind, False, True, None)


@njit(**HOT)
def _two_valves_step(w, rt, rz, frictional, piecewise, road_kind):
    """:func:`_lane_step` of valve dampers with a down valve."""
    return _lane_step(w, rt, rz, frictional, piecewise, road_kind, True, True, None)


@njit(**HOT)
def _concept_step(w, rt, rz, frictional, piecewise, road_kind):
    """:func:`_lane_step` of damper concepts (every part, each lane's damper read)."""
    return _lane_step(w, rt, rz, frictional, piecewise, road_kind, True, True, True)


@njit(**HOT)
def _lane_sample(w, l, t, ring):
    """Add the current state of lane ``l`` (time ``t``) to its metrics."""
    metrics_update(w, _W_MET * LANES + l, LANES, t, w, _W_S * LANES + l, w, _W_O * LANES + l, w, _W_P * LANES + l,
                   w, _W_F * LANES + l)
    running_update(w, _W_MET * LANES + l, LANES, ring, l * RUN_RING)


@njit(**HOT)
def _lane_metrics(w, ring):
    """Add the end of the step just taken by every lane to its metrics (the running r.m.s.'s
    blocks closed in a loop of their own, so that the first vectorises)."""
    for l in range(LANES):
        t = w[_W_T * LANES + l] + w[_W_H * LANES + l]
        metrics_update(w, _W_MET * LANES + l, LANES, t, w, _W_S * LANES + l, w, _W_O * LANES + l, w, _W_P * LANES + l,
                   w, _W_F * LANES + l)
    for l in range(LANES):
        running_update(w, _W_MET * LANES + l, LANES, ring, l * RUN_RING)


@njit(**HOT)
def _lane_get(w, l, s, k1, m):
    for i in range(N_STATES):
        s[i] = w[(_W_S + i) * LANES + l]
        k1[i] = w[(_W_K1 + i) * LANES + l]
    for j in range(N_VALVES):
        m[j] = int(w[(_W_MODE + j) * LANES + l])


@njit(**HOT)
def _lane_stepped(w, l, s, two_valves, out, ds, o):
    """The whole step that :func:`_lane_step` computed for lane ``l`` (from ``s``): the end
    state ``out``, its derivative ``ds`` and outputs ``o``, as
    :func:`~smoothride.kernel.rk4.rk4_step` leaves them."""
    for i in range(N_STATES):
        moves = _row_moves(i, two_valves)
        out[i] = w[(_W_OUT + i) * LANES + l] if moves else s[i]
        ds[i] = w[(_W_DS + i) * LANES + l] if moves else 0.0
    for i in range(N_OUTPUTS):
        o[i] = w[(_W_O + i) * LANES + l]


@njit(**HOT)
def _lane_put(w, l, s, k1, m, o):
    for i in range(N_STATES):
        w[(_W_S + i) * LANES + l] = s[i]
        w[(_W_K1 + i) * LANES + l] = k1[i]
    for i in range(N_OUTPUTS):
        w[(_W_O + i) * LANES + l] = o[i]
    for j in range(N_VALVES):
        w[(_W_MODE + j) * LANES + l] = float(m[j])


@njit(**BLOCK)
def _run_block(cases, s0, params, rt, rz, t0, dt, n_steps, met, start, filters, two_valves, extras, concepts):
    """Integrate up to LANES cases side by side; their metrics go to ``met[cases]``.

    Every step of every case is computed as :func:`~smoothride.kernel.rk4.integrate` computes
    it: the lanes advance together with their own steps, a step with a valve event is redone
    for its lane by :func:`~smoothride.kernel.rk4.event_step`, and the steps a lane has beyond
    the block's shortest run are done lane by lane at the end.  ``two_valves``, ``extras`` and
    ``concepts`` (True or None) are the block's variant (:data:`VARIANTS`), constants at each call
    (the ``_*_block`` functions), so that numba compiles each variant with its own parts only.
    A block of fewer cases fills its spare lanes with its last case, run without friction and
    without event steps (a spare lane stops at its first event): they cost only the vectorised
    work, and their metrics are never read.  A block of at most :data:`SCALAR_CASES` cases takes
    every step of each case in that last loop instead.
    """
    n_real = cases.shape[0]
    w = np.zeros(_W_ROWS * LANES)
    ring = np.zeros(LANES * RUN_RING)
    n = s0.shape[1]
    s, out = np.empty(n), np.empty(n)
    k1, k2, k3, k4 = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    tmp, ds = np.empty(n), np.empty(n)
    o = np.empty(N_OUTPUTS)
    m = np.empty(N_VALVES, dtype=np.int64)
    frictional = False
    piecewise = True
    road_kind = int(params[cases[0], P_ROAD + R_KIND])
    common = n_steps[cases[0]]
    for l in range(LANES):
        c = cases[min(l, n_real - 1)]  # spare lanes repeat the last case
        p = params[c]
        for k in range(N_PARAMS):
            w[(_W_P + k) * LANES + l] = p[k]
        if l >= n_real:  # a spare lane runs without friction: its tanh, lane by lane, would cost as a real one's
            w[(_W_P + P_FC) * LANES + l] = 0.0
        frictional = frictional or p[P_FC] > 0.0
        kind = int(p[P_ROAD + R_KIND])
        piecewise = piecewise and kind == road_kind and (kind == ROAD_STEP or kind == ROAD_RAMP or kind == ROAD_BUMP)
        common = min(common, n_steps[c])
        for i in range(n):  # element by element: a slice assignment compiles a shape-mismatch message
            s[i] = s0[c, i]
        m0 = initial_modes(t0, s, p, rt, rz, concepts)
        for j in range(N_VALVES):
            m[j] = m0[j]
        evaluate(t0, s, m, p, rt, rz, k1, o, concepts)
        _lane_put(w, l, s, k1, m, o)
        for k in range(N_FILTER):
            w[(_W_F + k) * LANES + l] = filters[c, k]
        metrics_init(w, _W_MET * LANES + l, LANES, dt[c], start)
        _lane_sample(w, l, t0, ring)
        w[_W_H * LANES + l] = dt[c]
    if n_real <= SCALAR_CASES:  # so few cases: every step of each in the loop below
        common = 0
    for step in range(1, common + 1):
        for l in range(LANES):
            w[_W_T * LANES + l] = t0 + (step - 1) * w[_W_H * LANES + l]
        # each variant's lane step is a function of its own (not inlined here: the loops over
        # the lanes vectorise in a function of that size); the constants leave one call
        if concepts is not None:
            n_events = _concept_step(w, rt, rz, frictional, piecewise, road_kind)
        elif two_valves:
            n_events = _two_valves_step(w, rt, rz, frictional, piecewise, road_kind)
        elif extras:
            n_events = _extras_step(w, rt, rz, frictional, piecewise, road_kind)
        else:
            n_events = _plain_step(w, rt, rz, piecewise, road_kind)
        if n_events > 0:
            # the spare lanes' events are left alone: such a lane keeps its step's start (it repeats a
            # real case without friction, and its metrics are never read), so a small batch pays no
            # scalar event steps for it
            for l in range(n_real):
                if w[_W_EV * LANES + l] != 0.0:
                    c = cases[min(l, n_real - 1)]
                    _lane_get(w, l, s, k1, m)
                    _lane_stepped(w, l, s, two_valves or concepts is not None, out, ds, o)
                    event_step(w[_W_T * LANES + l], s, m, dt[c], params[c], rt, rz, out, k1, k2, k3, k4, tmp, o, ds,
                               True, concepts)
                    _lane_put(w, l, s, k1, m, o)
        _lane_metrics(w, ring)
    for l in range(n_real):
        c = cases[l]
        h = dt[c]
        if n_steps[c] > common:
            _lane_get(w, l, s, k1, m)
            for i in range(N_OUTPUTS):
                o[i] = w[(_W_O + i) * LANES + l]
            for step in range(common + 1, n_steps[c] + 1):
                t = t0 + (step - 1) * h
                event_step(t, s, m, h, params[c], rt, rz, out, k1, k2, k3, k4, tmp, o, ds, False, concepts)
                _lane_put(w, l, s, k1, m, o)
                _lane_sample(w, l, t + h, ring)
        for i in range(N_METRICS):
            met[c, i] = w[(_W_MET + i) * LANES + l]


@njit(cache=True, error_model="numpy")
def _plain_block(cases, s0, params, rt, rz, t0, dt, n_steps, met, start, filters):
    """:func:`_run_block` of orifice and one-valve dampers (no down valve, no extras)."""
    _run_block(cases, s0, params, rt, rz, t0, dt, n_steps, met, start, filters, False, False, None)


@njit(cache=True, error_model="numpy")
def _extras_block(cases, s0, params, rt, rz, t0, dt, n_steps, met, start, filters):
    """:func:`_run_block` of orifice and one-valve dampers with blow-off, friction or lift-off."""
    _run_block(cases, s0, params, rt, rz, t0, dt, n_steps, met, start, filters, False, True, None)


@njit(cache=True, error_model="numpy")
def _two_valves_block(cases, s0, params, rt, rz, t0, dt, n_steps, met, start, filters):
    """:func:`_run_block` of valve dampers with a down valve."""
    _run_block(cases, s0, params, rt, rz, t0, dt, n_steps, met, start, filters, True, True, None)


@njit(cache=True, error_model="numpy")
def _concept_block(cases, s0, params, rt, rz, t0, dt, n_steps, met, start, filters):
    """:func:`_run_block` of damper concepts (every part, each lane's damper read)."""
    _run_block(cases, s0, params, rt, rz, t0, dt, n_steps, met, start, filters, True, True, True)


@njit(cache=True, parallel=True, error_model="numpy")
def _plain_batch(order, s0, params, rt, rz, t0, dt, n_steps, met, start, filters):
    """The cases ``order`` (sorted by step count) in blocks of :func:`_plain_block`, on all cores."""
    n_cases = order.shape[0]
    for b in prange((n_cases + LANES - 1) // LANES):
        _plain_block(order[b * LANES : min((b + 1) * LANES, n_cases)], s0, params, rt, rz, t0, dt, n_steps, met,
                     start, filters)


@njit(cache=True, parallel=True, error_model="numpy")
def _extras_batch(order, s0, params, rt, rz, t0, dt, n_steps, met, start, filters):
    """The cases ``order`` (sorted by step count) in blocks of :func:`_extras_block`, on all cores."""
    n_cases = order.shape[0]
    for b in prange((n_cases + LANES - 1) // LANES):
        _extras_block(order[b * LANES : min((b + 1) * LANES, n_cases)], s0, params, rt, rz, t0, dt, n_steps, met,
                      start, filters)


@njit(cache=True, parallel=True, error_model="numpy")
def _two_valves_batch(order, s0, params, rt, rz, t0, dt, n_steps, met, start, filters):
    """The cases ``order`` (sorted by step count) in blocks of :func:`_two_valves_block`, on all cores."""
    n_cases = order.shape[0]
    for b in prange((n_cases + LANES - 1) // LANES):
        _two_valves_block(order[b * LANES : min((b + 1) * LANES, n_cases)], s0, params, rt, rz, t0, dt, n_steps,
                          met, start, filters)


@njit(cache=True, parallel=True, error_model="numpy")
def _concept_batch(order, s0, params, rt, rz, t0, dt, n_steps, met, start, filters):
    """The cases ``order`` (sorted by step count) in blocks of :func:`_concept_block`, on all cores."""
    n_cases = order.shape[0]
    for b in prange((n_cases + LANES - 1) // LANES):
        _concept_block(order[b * LANES : min((b + 1) * LANES, n_cases)], s0, params, rt, rz, t0, dt, n_steps, met,
                       start, filters)


#: the batch kernel's variants: each compiled (and cached) the first time a batch holds a case
#: of its kind, so that a run compiles only the parts its dampers have (a variant's kernel is
#: a function of its own, not one function specialised on an argument: numba's cache cannot
#: keep a specialisation on a compiled function passed as an argument across processes)
VARIANTS = ("plain", "extras", "two_valves", "concepts")
_KERNELS = (_plain_batch, _extras_batch, _two_valves_batch, _concept_batch)


def variants(params):
    """The batch kernel's variant of each packed case (an index into :data:`VARIANTS`): the
    damper concepts; else valve dampers with a down valve; else blow-off, Coulomb friction or
    wheel lift-off; else the plain orifice and one-valve dampers.

    Parameters
    ----------
    params : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them], shape ``(n_cases,
        N_PARAMS)``.

    Returns
    -------
    variant : ndarray of int
        Index into :data:`VARIANTS` of each case.
    """
    concept = params[:, P_KIND] != DAMPER_ORIFICE
    two_valves = params[:, P_VALVE2 + V_ON] > 0.0
    extras = (params[:, P_FC] > 0.0) | (params[:, P_LIFT] > 0.0) | (params[:, P_FBO] < np.inf)
    return np.where(concept, 3, np.where(two_valves, 2, np.where(extras, 1, 0)))


def integrate_batch(s0, params, rt, rz, t0, dt, n_steps, filters, start=0.0):
    """Integrate many cases in parallel and return their metrics, shape ``(n_cases, N_METRICS)``.

    ``s0`` is ``(n_cases, N_STATES)``, ``params`` ``(n_cases, N_PARAMS)``; ``dt`` and
    ``n_steps`` are per case.  Every step of every case is a metric sample; the ride measures
    count those at or after ``start``.  Cases are sorted
    by their step count and run in blocks of ``LANES`` (see :func:`_run_block`), each variant
    (:func:`variants`) in a kernel of its own, compiled (and cached) the first time a batch
    holds a case of it: a sweep of one-valve dampers never compiles the down valve's, the
    extras' or the concepts' code.

    Parameters
    ----------
    s0 : ndarray
        Initial states [SI, entry by entry as smoothride.kernel.layout lists them], shape ``(n_cases,
        N_STATES)``.
    params : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them], shape ``(n_cases,
        N_PARAMS)``.
    rt : ndarray
        Sample times of a sampled road [s] (not read for the other roads).
    rz : ndarray
        Road heights at ``rt`` [m].
    t0 : float
        Start time [s].
    dt : ndarray
        Step size of each case [s].
    n_steps : ndarray of int
        Number of steps of each case.
    filters : ndarray
        Each case's comfort weighting discretised at its step (``kernel.layout.F_*``,
        :meth:`smoothride.weighting.Weighting.step_filter`) [-, s, s^2], shape ``(n_cases, N_FILTER)``.
    start : float, optional
        The ride measures' start [s] (a settling time skipped); default 0.

    Returns
    -------
    met : ndarray
        The metrics [SI, entry by entry as smoothride.kernel.layout lists them], shape ``(n_cases,
        N_METRICS)``.
    """
    n_steps = np.asarray(n_steps, dtype=np.int64)
    filters = np.ascontiguousarray(filters, dtype=np.float64)
    start = float(start)
    met = np.empty((s0.shape[0], N_METRICS))
    variant = variants(params)
    for v, kernel in enumerate(_KERNELS):
        cases = np.flatnonzero(variant == v)
        if cases.size:
            order = cases[np.argsort(n_steps[cases], kind="mergesort")]
            kernel(order, s0, params, rt, rz, t0, dt, n_steps, met, start, filters)
    return met
