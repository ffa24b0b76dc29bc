"""Ride metrics of a run, updated sample by sample so that the batch kernel keeps no history:
peaks of the body's displacement, acceleration and jerk (eq. 2.9) with their times, sums of
squares (for RMS values), suspension travel, tire force, damper energy and valve openings; and
the ride measures of ISO 2631-1 on the body acceleration weighted by Wk as the run goes.

The columns are :mod:`smoothride.kernel.layout`'s ``M_*``; :func:`metrics_init`,
:func:`metrics_update` and :func:`running_update` are the one update of both the batch kernel and
:func:`metrics_of` (a recorded single run).

The weighting.  ISO 2631-1 Annex A's analog H(s) (four second-order sections, eight states;
:meth:`smoothride.weighting.Weighting.state_space`) is discretised exactly over each case's step
(:meth:`~smoothride.weighting.Weighting.step_filter`): its states advance by the filter's exact
response to the cubic Hermite interpolant of the body acceleration between two samples, from the
acceleration and the analytic jerk (eq. 2.9) at both.  Why that rather than integrating the filter
with the model's RK4: the weighted acceleration is a linear filter of an output of the step, so
its exact discretisation costs one small matrix product a step, adds nothing to the event steps,
and its gain is Annex A's to within 1e-5 up to 100 Hz at the steps the models take (a bilinear
transform at the same rate errs by 0.3 % at 80 Hz).

The measured samples are those at or after the measurement's start (a settling time skipped);
the filter runs from the run's start, so its transient has passed too.  The running r.m.s.
(clause 6.3.1, linear integration over tau = 1 s, windows of N = tau fs samples ending at every
sample) keeps the squares of a_w in blocks of B samples on a ring of the latest
:data:`~smoothride.kernel.layout.RUN_RING` at most; the part of the oldest blocks inside a window
is taken as even within them (B = 1, exact, below 256 samples a window).
"""

from __future__ import annotations

import numpy as np

from smoothride.kernel.compiler import HOT, LANE, njit
from smoothride.kernel.layout import (
    F_C,
    F_GAMMA,
    F_PHI,
    M_DT,
    M_ENERGY,
    M_FINAL_ROAD,
    M_JERK_JUMP,
    M_LIFTOFF,
    M_MAX_ACC,
    M_MAX_AW,
    M_MAX_DYN_TIRE,
    M_MAX_JERK,
    M_MAX_R1,
    M_MAX_R2,
    M_MAX_TRAVEL,
    M_MAX_X,
    M_MIN_ACC,
    M_MIN_JERK,
    M_MIN_TIRE,
    M_MIN_X,
    M_N_ALL,
    M_N_LIFTOFF,
    M_N_SAMPLES,
    M_PEAK_DYN_TIRE,
    M_PEAK_TRAVEL,
    M_PREV_ACC,
    M_PREV_JERK,
    M_RUN_BLOCK,
    M_RUN_BLOCKS,
    M_RUN_DONE,
    M_RUN_FAR,
    M_RUN_FILL,
    M_RUN_MAX,
    M_RUN_NEAR,
    M_RUN_PART,
    M_RUN_POS,
    M_RUN_REST,
    M_RUN_SUM,
    M_RUN_WINDOW,
    M_START,
    M_SUM_ACC2,
    M_SUM_AW2,
    M_SUM_AW4,
    M_SUM_DYN_TIRE2,
    M_SUM_JERK2,
    M_SUM_TRAVEL2,
    M_T_MAX_ACC,
    M_T_MAX_JERK,
    M_T_MIN_ACC,
    M_T_MIN_JERK,
    M_WK_STATE,
    N_METRICS,
    N_OUTPUTS,
    O_ACC_BODY,
    O_JERK,
    O_ROAD,
    O_TIRE,
    P_G,
    P_M1,
    P_M2,
    RUN_RING,
    RUNNING_TIME,
    S_E,
    S_R1,
    S_X,
    S_Y,
)
from smoothride.kernel.model import evaluate


@njit(**HOT)
def metrics_init(met, mi, n, dt, start):
    """Reset the metrics ``met`` (read at ``mi + k * n``) before the first sample.

    Parameters
    ----------
    met : ndarray
        Written: the metrics [SI, entry by entry as smoothride.kernel.layout lists them] (``M_*``); entry
        ``k`` at ``met[mi + k * n]``.
    mi : int
        Offset of the case's metrics in ``met``.
    n : int
        Stride between the entries of one case in every array passed (1 for a single case, ``LANES`` in the
        batch kernel).
    dt : float
        The case's sample interval [s].
    start : float
        The measurement's start: samples before it are not measured [s].
    """
    for i in range(N_METRICS):
        met[mi + i * n] = 0.0
    met[mi + M_DT * n] = dt
    met[mi + M_START * n] = start
    window = max(2, round(RUNNING_TIME / dt))
    block = (window + RUN_RING - 2) // (RUN_RING - 1)
    met[mi + M_RUN_WINDOW * n] = window
    met[mi + M_RUN_BLOCK * n] = block
    met[mi + M_RUN_BLOCKS * n] = window // block
    met[mi + M_RUN_REST * n] = window - (window // block) * block
    met[mi + M_RUN_MAX * n] = -np.inf
    met[mi + M_MAX_X * n] = -np.inf
    met[mi + M_MAX_ACC * n] = -np.inf
    met[mi + M_MIN_ACC * n] = np.inf
    met[mi + M_MAX_JERK * n] = -np.inf
    met[mi + M_MIN_JERK * n] = np.inf
    met[mi + M_MIN_TIRE * n] = np.inf
    met[mi + M_MIN_X * n] = np.inf


@njit(**LANE)
def metrics_update(met, mi, n, t, s, si, o, oi, p, pi, f, fi):
    """Add the sample at time ``t`` (state ``s``, outputs ``o``) to the metrics ``met``.

    Arrays are read at ``offset + k * n`` as in :func:`~smoothride.kernel.model.evaluate_at`.
    Written branch-free, every old value loaded before the selects, so that the batch kernel's
    loop over lanes vectorises (a select between a new value and a value loaded in one branch
    would become a conditional store).  The running r.m.s.'s blocks are closed by
    :func:`running_update`, called after it.

    Parameters
    ----------
    met : ndarray
        The metrics [SI, entry by entry as smoothride.kernel.layout lists them] (``M_*``); entry ``k`` at
        ``met[mi + k * n]``.
    mi : int
        Offset of the case's metrics in ``met``.
    n : int
        Stride between the entries of one case in every array passed (1 for a single case, ``LANES`` in the
        batch kernel).
    t : float
        Time [s].
    s : ndarray
        State [SI, entry by entry as smoothride.kernel.layout lists them] (``S_*``); entry ``k`` at ``s[si + k
        * n]``.
    si : int
        Offset of the case's state in ``s``.
    o : ndarray
        Outputs at the sample [SI, entry by entry as smoothride.kernel.layout lists them]; entry ``k`` at
        ``o[oi + k * n]``.
    oi : int
        Offset of the case's outputs in ``o``.
    p : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them]; entry ``k`` of the case
        at ``p[pi + k * n]``.
    pi : int
        Offset of the case's entry 0 in ``p``.
    f : ndarray
        The case's weighting filter (``F_*``) [-, s, s^2]; entry ``k`` at ``f[fi + k * n]``.
    fi : int
        Offset of the case's filter in ``f``.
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
    travel = s[si + S_Y * n] - x
    met[mi + M_MAX_TRAVEL * n] = max(met[mi + M_MAX_TRAVEL * n], abs(travel))
    static_load = (p[pi + P_M1 * n] + p[pi + P_M2 * n]) * p[pi + P_G * n]
    dynamic = tire - static_load
    met[mi + M_MAX_DYN_TIRE * n] = max(met[mi + M_MAX_DYN_TIRE * n], abs(dynamic))
    met[mi + M_MIN_TIRE * n] = min(met[mi + M_MIN_TIRE * n], tire)
    met[mi + M_LIFTOFF * n] = 1.0 if tire <= 0.0 else liftoff
    met[mi + M_ENERGY * n] = s[si + S_E * n]
    met[mi + M_MAX_R1 * n] = max(met[mi + M_MAX_R1 * n], s[si + S_R1 * n])
    met[mi + M_MAX_R2 * n] = max(met[mi + M_MAX_R2 * n], s[si + (S_R1 + 2) * n])
    met[mi + M_FINAL_ROAD * n] = o[oi + O_ROAD * n]
    jump = 0.0 if met[mi + M_N_ALL * n] == 0.0 else abs(jerk - met[mi + M_PREV_JERK * n])
    aw = weighted(met, mi, n, acc, jerk, f, fi)
    # the measured samples: every sum below adds zero before the measurement's start
    on = 1.0 if t >= met[mi + M_START * n] else 0.0
    aw2 = aw * aw
    met[mi + M_N_SAMPLES * n] += on
    met[mi + M_SUM_ACC2 * n] += on * (acc * acc)
    met[mi + M_SUM_JERK2 * n] += on * (jerk * jerk)
    met[mi + M_SUM_AW2 * n] += on * aw2
    met[mi + M_SUM_AW4 * n] += on * (aw2 * aw2)
    met[mi + M_MAX_AW * n] = max(met[mi + M_MAX_AW * n], on * abs(aw))
    met[mi + M_SUM_DYN_TIRE2 * n] += on * (dynamic * dynamic)
    met[mi + M_PEAK_DYN_TIRE * n] = max(met[mi + M_PEAK_DYN_TIRE * n], on * abs(dynamic))
    met[mi + M_N_LIFTOFF * n] += on if tire <= 0.0 else 0.0
    met[mi + M_SUM_TRAVEL2 * n] += on * (travel * travel)
    met[mi + M_PEAK_TRAVEL * n] = max(met[mi + M_PEAK_TRAVEL * n], on * abs(travel))
    met[mi + M_JERK_JUMP * n] = max(met[mi + M_JERK_JUMP * n], on * jump)
    part = met[mi + M_RUN_PART * n] + on * aw2
    fill = met[mi + M_RUN_FILL * n] + on
    met[mi + M_RUN_PART * n], met[mi + M_RUN_FILL * n] = part, fill
    # the window of N samples ending here: the block being filled, the K - 1 whole blocks before it
    # and the share inside it of the block K back and of the one before (their samples taken as even)
    block, rest = met[mi + M_RUN_BLOCK * n], met[mi + M_RUN_REST * n]
    window = (part + met[mi + M_RUN_SUM * n] + met[mi + M_RUN_NEAR * n] * min(1.0, 1.0 - (fill - rest) / block)
              + met[mi + M_RUN_FAR * n] * max(0.0, (rest - fill) / block))
    full = (on > 0.0) & (met[mi + M_RUN_DONE * n] * block + fill >= met[mi + M_RUN_WINDOW * n])
    met[mi + M_RUN_MAX * n] = max(met[mi + M_RUN_MAX * n], window if full else -np.inf)


@njit(**LANE)
def _pair(f, k, n, fi, qa, qb, u):
    """The weighting filter's mode ``k`` over a step: its 2 x 2 block of the transition (``F_PHI``)
    times its states ``(qa, qb)`` plus its two rows of the input matrix (``F_GAMMA``) times the
    step's ends ``u``."""
    b = fi + (F_PHI + 4 * k) * n
    g = fi + (F_GAMMA + 8 * k) * n
    ya = f[b] * qa + f[b + n] * qb + f[g] * u[0] + f[g + n] * u[1] + f[g + 2 * n] * u[2] + f[g + 3 * n] * u[3]
    g += 4 * n
    yb = (f[b + 2 * n] * qa + f[b + 3 * n] * qb + f[g] * u[0] + f[g + n] * u[1] + f[g + 2 * n] * u[2]
          + f[g + 3 * n] * u[3])
    return ya, yb


@njit(**LANE)
def weighted(met, mi, n, acc, jerk, f, fi):
    """The weighted acceleration a_w at this sample: the filter's (modal) states advanced over the
    step from the previous sample (their exact response to the cubic Hermite interpolant of the
    acceleration between the two), then a_w = C z.  At a run's first sample the states are at rest.

    Parameters
    ----------
    met : ndarray
        The metrics, whose ``M_WK_STATE`` states and previous sample are read and written [SI];
        entry ``k`` at ``met[mi + k * n]``.
    mi : int
        Offset of the case's metrics in ``met``.
    n : int
        Stride between the entries of one case.
    acc : float
        The body acceleration at the sample [m/s^2].
    jerk : float
        The body jerk there [m/s^3].
    f : ndarray
        The case's weighting filter (``F_*``) [-, s, s^2]; entry ``k`` at ``f[fi + k * n]``.
    fi : int
        Offset of the case's filter in ``f``.

    Returns
    -------
    aw : float
        a_w at the sample [m/s^2].
    """
    moves = 0.0 if met[mi + M_N_ALL * n] == 0.0 else 1.0  # a run's first sample: at rest
    a0, j0 = met[mi + M_PREV_ACC * n], met[mi + M_PREV_JERK * n]
    # mode by mode (their states are pairs the step does not mix), written out (no array is made, and
    # the lanes' loop vectorises)
    u = (a0, j0, acc, jerk)
    z = mi + M_WK_STATE * n
    c = fi + F_C * n
    y0, y1 = _pair(f, 0, n, fi, met[z], met[z + n], u)
    y2, y3 = _pair(f, 1, n, fi, met[z + 2 * n], met[z + 3 * n], u)
    y4, y5 = _pair(f, 2, n, fi, met[z + 4 * n], met[z + 5 * n], u)
    y6, y7 = _pair(f, 3, n, fi, met[z + 6 * n], met[z + 7 * n], u)
    met[z], met[z + n], met[z + 2 * n], met[z + 3 * n] = moves * y0, moves * y1, moves * y2, moves * y3
    met[z + 4 * n], met[z + 5 * n], met[z + 6 * n], met[z + 7 * n] = moves * y4, moves * y5, moves * y6, moves * y7
    aw = moves * (f[c] * y0 + f[c + n] * y1 + f[c + 2 * n] * y2 + f[c + 3 * n] * y3
                  + f[c + 4 * n] * y4 + f[c + 5 * n] * y5 + f[c + 6 * n] * y6 + f[c + 7 * n] * y7)
    met[mi + M_PREV_ACC * n] = acc
    met[mi + M_PREV_JERK * n] = jerk
    met[mi + M_N_ALL * n] += 1.0
    return aw


@njit(**LANE)
def running_update(met, mi, n, ring, ri):
    """Close the running r.m.s.'s block once it holds its samples: it enters the ring over the
    oldest, and the sums :func:`metrics_update` reads move on by a block.

    Parameters
    ----------
    met : ndarray
        The metrics (``M_RUN_*`` read and written) [SI, entry by entry as
        smoothride.kernel.layout lists them]; entry ``k`` at ``met[mi + k * n]``.
    mi : int
        Offset of the case's metrics in ``met``.
    n : int
        Stride between the entries of one case.
    ring : ndarray
        The case's blocks of a_w^2 at ``ring[ri : ri + RUN_RING]`` [m^2/s^4].
    ri : int
        Offset of the case's ring in ``ring``.
    """
    if met[mi + M_RUN_FILL * n] < met[mi + M_RUN_BLOCK * n]:
        return
    # the ring holds the K + 1 latest whole blocks, the oldest at pos: write the new one there
    size = int(met[mi + M_RUN_BLOCKS * n]) + 1
    pos = int(met[mi + M_RUN_POS * n])
    part = met[mi + M_RUN_PART * n]
    near = ring[ri + (pos + 2) % size]  # K - 1 blocks back before this one: K back after it
    met[mi + M_RUN_SUM * n] += part - near
    met[mi + M_RUN_FAR * n] = met[mi + M_RUN_NEAR * n]
    met[mi + M_RUN_NEAR * n] = near
    ring[ri + pos] = part
    met[mi + M_RUN_POS * n] = float((pos + 1) % size)
    met[mi + M_RUN_DONE * n] += 1.0
    met[mi + M_RUN_PART * n] = 0.0
    met[mi + M_RUN_FILL * n] = 0.0


@njit(cache=True, error_model="numpy")
def metrics_of(times, states, modes, p, rt, rz, filt, dt, start, concepts=True):
    """The metrics (``M_*``) of a recorded run, by the same update the batch kernel uses.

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
    filt : ndarray
        The weighting filter discretised at the samples' interval (``F_*``,
        :meth:`smoothride.weighting.Weighting.step_filter`) [-, s, s^2], shape ``(N_FILTER,)``.
    dt : float
        The samples' interval [s].
    start : float
        The measurement's start [s].
    concepts : True or None, optional
        None compiles the damper concepts' code out (numba prunes a branch on an argument that is
        None before typing): every damper is then an orifice or inertial-valve damper.  Default True.

    Returns
    -------
    met : ndarray
        The metrics [SI, entry by entry as smoothride.kernel.layout lists them], shape ``(N_METRICS,)``.
    """
    met = np.empty(N_METRICS)
    metrics_init(met, 0, 1, dt, start)
    ring = np.zeros(RUN_RING)
    ds = np.empty(states.shape[1])
    o = np.empty(N_OUTPUTS)
    for i in range(times.shape[0]):
        evaluate(times[i], states[i], modes[i], p, rt, rz, ds, o, concepts)
        metrics_update(met, 0, 1, times[i], states[i], 0, o, 0, p, 0, filt, 0)
        running_update(met, 0, 1, ring, 0)
    return met
