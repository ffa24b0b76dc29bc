"""Fixed-step integration of one quarter car: classical Runge-Kutta (RK4) on eqs. 2.1-2.2 and
2.8, every step split at the valves' stop events and the semi-active laws' switches (no thesis
equation of its own).

The right-hand side is :func:`smoothride.kernel.model.evaluate_case`; the events' rules are
:mod:`smoothride.kernel.events`'.  The batch kernel (:mod:`smoothride.kernel.batch`) takes
every step of every case as :func:`integrate` takes it.
"""

from __future__ import annotations

import numpy as np

from smoothride.kernel.compiler import HOT, njit
from smoothride.kernel.events import (
    MAX_EVENTS_PER_STEP,
    apply_stop_event,
    clamp_valves,
    first_event,
    initial_modes,
)
from smoothride.kernel.layout import FREE, N_OUTPUTS, N_VALVES, O_ACC_WHEEL, SA_SLIDE
from smoothride.kernel.model import evaluate, evaluate_case
from smoothride.kernel.switches import first_switch, leave_surface, switch_pending

#: ``which`` of a semi-active switch in :func:`event_step` (valves are 0 and 1)
_SWITCH = N_VALVES


@njit(**HOT)
def rk4_step(t, s, mode, h, p, rt, rz, out, k1, k2, k3, k4, tmp, o, ds, concepts=True):
    """One classical Runge-Kutta step of size ``h`` with the valve modes held fixed.

    ``k1`` must hold the derivative at ``(t, s)``.  On return ``out`` is the new state, and
    ``ds``, ``o`` the derivative and outputs there (the next step's ``k1``: first same as last).

    Parameters
    ----------
    t : float
        Time [s].
    s : ndarray
        State at the step's start [SI, entry by entry as smoothride.kernel.layout lists them].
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
    out : ndarray
        Written: the state at the end of the step [SI, entry by entry as smoothride.kernel.layout lists them].
    k1 : ndarray
        The derivative at the start of the step [SI per s, entry by entry as smoothride.kernel.layout lists
        the states].
    k2 : ndarray
        Scratch for a stage's derivative [SI per s].
    k3 : ndarray
        Scratch for a stage's derivative [SI per s].
    k4 : ndarray
        Scratch for a stage's derivative [SI per s].
    tmp : ndarray
        Scratch for a stage's state [SI, entry by entry as smoothride.kernel.layout lists them].
    o : ndarray
        Written: the outputs at the step's end [SI, entry by entry as smoothride.kernel.layout lists them].
    ds : ndarray
        Written: the derivative at the step's end [SI per s].
    concepts : True or None, optional
        None compiles the damper concepts' code out (numba prunes a branch on an argument that is
        None before typing): every damper is then an orifice or inertial-valve damper.  Default True.
    """
    n = s.shape[0]
    # the three stages tmp = s + a h k in one loop, so that the right-hand side is compiled into
    # this step twice, not four times (a h is 0.5 h, 0.5 h, then h: 1.0 * h is h to the bit)
    for stage in range(3):
        k_in = k1 if stage == 0 else (k2 if stage == 1 else k3)
        k_out = k2 if stage == 0 else (k3 if stage == 1 else k4)
        ah = 1.0 * h if stage == 2 else 0.5 * h
        for i in range(n):
            tmp[i] = s[i] + ah * k_in[i]
        evaluate_case(t + ah, tmp, mode, p, rt, rz, k_out, k_out, False, concepts)
    for i in range(n):
        out[i] = s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    evaluate_case(t + h, out, mode, p, rt, rz, ds, o, True, concepts)


@njit(**HOT)
def event_step(t, s, mode, dt, p, rt, rz, out, k1, k2, k3, k4, tmp, o, ds, stepped=False, concepts=True):
    """Advance ``s`` by ``dt`` with RK4, splitting the step at every valve stop event and
    every switch of a semi-active law.

    On entry ``k1`` holds the derivative at ``(t, s)``, and with ``stepped`` ``out``, ``ds``
    and ``o`` hold the whole step from there as :func:`rk4_step` computes it (the batch
    kernel's lane step), which is then not computed again.  On return ``s`` and ``mode`` are
    updated in place and ``k1``, ``o`` hold the derivative and outputs at the new state, at
    the time ``t + dt`` exactly (after a split the sub-steps' times sum to it only to
    rounding; every sample of the single and the batch runs is taken at ``t + dt``).
    Returns the number of events handled.

    Parameters
    ----------
    t : float
        Time [s].
    s : ndarray
        State [SI, entry by entry as smoothride.kernel.layout lists them], advanced in place.
    mode : ndarray of int
        The modes, updated in place.
    dt : float
        Step size [s].
    p : ndarray
        Packed parameters of one case [SI, entry by entry as smoothride.kernel.layout lists them], shape
        ``(N_PARAMS,)``.
    rt : ndarray
        Sample times of a sampled road [s] (not read for the other roads).
    rz : ndarray
        Road heights at ``rt`` [m].
    out : ndarray
        Scratch for the end of a (sub-)step [SI, entry by entry as smoothride.kernel.layout lists them].
    k1 : ndarray
        The derivative at ``(t, s)`` on entry, at the new state on return [SI per s].
    k2 : ndarray
        Scratch for a stage's derivative [SI per s].
    k3 : ndarray
        Scratch for a stage's derivative [SI per s].
    k4 : ndarray
        Scratch for a stage's derivative [SI per s].
    tmp : ndarray
        Scratch for a stage's state [SI, entry by entry as smoothride.kernel.layout lists them].
    o : ndarray
        The outputs at the new state on return [SI, entry by entry as smoothride.kernel.layout lists them].
    ds : ndarray
        Scratch for the derivative at a (sub-)step's end [SI per s].
    stepped : bool
        Whether ``out``, ``ds`` and ``o`` already hold the whole step.
    concepts : True or None, optional
        None compiles the damper concepts' code out (numba prunes a branch on an argument that is
        None before typing): every damper is then an orifice or inertial-valve damper.  Default True.

    Returns
    -------
    events : int
        The number of events handled.
    """
    n = s.shape[0]
    remaining = dt
    tc = t
    events = 0
    while remaining > 0.0:
        if not (stepped and events == 0):
            rk4_step(tc, s, mode, remaining, p, rt, rz, out, k1, k2, k3, k4, tmp, o, ds, concepts)
        theta, which = 2.0, -1
        branch, regime = 0, 0
        if events < MAX_EVENTS_PER_STEP:
            theta, which = first_event(s, k1, mode, remaining, p, out, o)
            if concepts is not None and switch_pending(out, 0, mode, 0, o[O_ACC_WHEEL], p, 0, 1):
                th, branch, regime = first_switch(tc, s, k1, out, ds, mode, remaining, p, rt, rz)
                if th < theta:
                    theta, which = th, _SWITCH
        if which < 0:
            for i in range(n):
                s[i] = out[i]
                k1[i] = ds[i]
            if events >= MAX_EVENTS_PER_STEP:
                clamp_valves(s, mode, p)
            break
        # advance to the event, then change the mode of the valve concerned
        h = theta * remaining
        if h > 0.0:
            rk4_step(tc, s, mode, h, p, rt, rz, out, k1, k2, k3, k4, tmp, o, ds, concepts)
            for i in range(n):
                s[i] = out[i]
            tc += h
            remaining -= h
        if remaining < 1e-12 * dt:
            remaining = 0.0
        if concepts is not None and which == _SWITCH:  # the new branch and regime (a switch, or a slide's start or end)
            if mode[0] == SA_SLIDE:
                leave_surface(s, branch, p)
            mode[0], mode[1] = branch, regime
            evaluate(tc, s, mode, p, rt, rz, k1, o, concepts)
        else:
            landing = mode[which] == FREE
            apply_stop_event(tc, s, mode, which, p, rt, rz, ds, o, concepts)
            if landing and mode[which] != FREE:  # held: apply_stop_event evaluated s in this mode
                for i in range(n):
                    k1[i] = ds[i]
            else:
                evaluate(tc, s, mode, p, rt, rz, k1, o, concepts)
        events += 1
    if events > 0:
        evaluate(t + dt, s, mode, p, rt, rz, k1, o, concepts)
    return events


@njit(**HOT)
def _record(states, modes, k, s, mode):
    """Copy ``s`` and ``mode`` to row ``k`` of ``states`` and ``modes``, element by element (a row
    assignment would compile numba's shape-mismatch message, about 1.5 s of a first run)."""
    for i in range(s.shape[0]):
        states[k, i] = s[i]
    for j in range(mode.shape[0]):
        modes[k, j] = mode[j]


@njit(cache=True, error_model="numpy")
def integrate(s0, p, rt, rz, t0, dt, n_steps, record_every, concepts=True):
    """Integrate one case with fixed-step RK4 and stop events.

    Returns ``(times, states, modes)`` recorded every ``record_every`` steps (the first and
    the last step always included).

    Parameters
    ----------
    s0 : ndarray
        Initial state [SI, entry by entry as smoothride.kernel.layout lists them].
    p : ndarray
        Packed parameters of one case [SI, entry by entry as smoothride.kernel.layout lists them], shape
        ``(N_PARAMS,)``.
    rt : ndarray
        Sample times of a sampled road [s] (not read for the other roads).
    rz : ndarray
        Road heights at ``rt`` [m].
    t0 : float
        Start time [s].
    dt : float
        Step size [s].
    n_steps : int
        Number of steps.
    record_every : int
        Steps between recorded samples.
    concepts : True or None, optional
        None compiles the damper concepts' code out (numba prunes a branch on an argument that is
        None before typing): every damper is then an orifice or inertial-valve damper.  Default True.

    Returns
    -------
    times : ndarray
        Sample times [s].
    states : ndarray
        States [SI, entry by entry as smoothride.kernel.layout lists them], one row per sample.
    modes : ndarray of int
        Modes, one row per sample.
    """
    n = s0.shape[0]
    n_rec = n_steps // record_every + 1
    if n_steps % record_every != 0:
        n_rec += 1
    times = np.empty(n_rec)
    states = np.empty((n_rec, n))
    modes = np.empty((n_rec, N_VALVES), dtype=np.int64)
    s = s0.copy()
    mode = initial_modes(t0, s, p, rt, rz, concepts)
    out = np.empty(n)
    k1, k2, k3, k4 = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    tmp, ds = np.empty(n), np.empty(n)
    o = np.empty(N_OUTPUTS)
    evaluate(t0, s, mode, p, rt, rz, k1, o, concepts)
    times[0] = t0
    _record(states, modes, 0, s, mode)
    k = 1
    for step in range(1, n_steps + 1):
        t = t0 + (step - 1) * dt
        event_step(t, s, mode, dt, p, rt, rz, out, k1, k2, k3, k4, tmp, o, ds, False, concepts)
        if step % record_every == 0 or step == n_steps:
            times[k] = t + dt  # the step's own end time, to the bit (see event_step)
            _record(states, modes, k, s, mode)
            k += 1
    return times, states, modes
