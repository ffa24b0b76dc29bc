"""Ride metrics of a run, updated sample by sample so that the batch kernel keeps no history:
peaks of the body's displacement, acceleration and jerk (eq. 2.9) with their times, sums of
squares (for RMS values), suspension travel, tire force, damper energy and valve openings.

The columns are :mod:`smoothride.kernel.layout`'s ``M_*``; :func:`metrics_update` is the one
update of both the batch kernel and :func:`metrics_of` (a recorded single run).
"""

from __future__ import annotations

import numpy as np

from smoothride.kernel.compiler import HOT, LANE, njit
from smoothride.kernel.layout import (
    M_ENERGY,
    M_FINAL_ROAD,
    M_LIFTOFF,
    M_MAX_ACC,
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
    M_N_SAMPLES,
    M_SUM_ACC2,
    M_SUM_JERK2,
    M_T_MAX_ACC,
    M_T_MAX_JERK,
    M_T_MIN_ACC,
    M_T_MIN_JERK,
    N_METRICS,
    N_OUTPUTS,
    O_ACC_BODY,
    O_JERK,
    O_ROAD,
    O_TIRE,
    P_G,
    P_M1,
    P_M2,
    S_E,
    S_R1,
    S_X,
    S_Y,
)
from smoothride.kernel.model import evaluate


@njit(**HOT)
def metrics_init(met, mi, n):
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
    """
    for i in range(N_METRICS):
        met[mi + i * n] = 0.0
    met[mi + M_MAX_X * n] = -np.inf
    met[mi + M_MAX_ACC * n] = -np.inf
    met[mi + M_MIN_ACC * n] = np.inf
    met[mi + M_MAX_JERK * n] = -np.inf
    met[mi + M_MIN_JERK * n] = np.inf
    met[mi + M_MIN_TIRE * n] = np.inf
    met[mi + M_MIN_X * n] = np.inf


@njit(**LANE)
def metrics_update(met, mi, n, t, s, si, o, oi, p, pi):
    """Add the sample at time ``t`` (state ``s``, outputs ``o``) to the metrics ``met``.

    Arrays are read at ``offset + k * n`` as in :func:`~smoothride.kernel.model.evaluate_at`.
    Written branch-free, every old value loaded before the selects, so that the batch kernel's
    loop over lanes vectorises (a select between a new value and a value loaded in one branch
    would become a conditional store).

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


@njit(cache=True, error_model="numpy")
def metrics_of(times, states, modes, p, rt, rz, concepts=True):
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
    concepts : True or None, optional
        None compiles the damper concepts' code out (numba prunes a branch on an argument that is
        None before typing): every damper is then an orifice or inertial-valve damper.  Default True.

    Returns
    -------
    met : ndarray
        The metrics [SI, entry by entry as smoothride.kernel.layout lists them], shape ``(N_METRICS,)``.
    """
    met = np.empty(N_METRICS)
    metrics_init(met, 0, 1)
    ds = np.empty(states.shape[1])
    o = np.empty(N_OUTPUTS)
    for i in range(times.shape[0]):
        evaluate(times[i], states[i], modes[i], p, rt, rz, ds, o, concepts)
        metrics_update(met, 0, 1, times[i], states[i], 0, o, 0, p, 0)
    return met
