"""Adaptive reference solver: scipy's solve_ivp over the kernel's right-hand side, with events
that locate the valve stops and the semi-active laws' switches exactly, and restarts at every
road discontinuity.

solve_ivp sees an event only where its function changes sign between the ends of a step, so a
two-state law's branch phase shorter than a step would go unseen by the law's switch test alone:
the zeros of each factor of the law's switching function are watched too (:func:`law_factors`),
and at each the law is asked again."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from smoothride.errors import ParameterError, SolverError
from smoothride.kernel import layout as L
from smoothride.solvers import modes as linear
from smoothride.solvers.base import Solver
from smoothride.solvers.packing import initial_state, pack
from smoothride.validation import positive
from smoothride.vehicles import QuarterCar

_QUARTER_CARS_ONLY = "the adaptive solver runs quarter cars only; use RK4() for a half or full car"

METHODS = ("LSODA", "Radau", "BDF", "RK45", "DOP853")
#: event labels at and below this are the zeros of a semi-active law's factors (:func:`law_factors`)
WATCH = -2


@dataclass(frozen=True)
class Adaptive(Solver):
    """``scipy.integrate.solve_ivp`` with valve-stop events.

    Parameters
    ----------
    method : str
        One of ``LSODA``, ``Radau``, ``BDF``, ``RK45``, ``DOP853``.
    rtol, atol : float
        Relative tolerance [-] and absolute tolerance [SI, state by state as smoothride.kernel.layout
        lists them].
    output_dt : float or None
        Spacing of the returned samples [s]; ``None`` uses the RK4 default step.
    max_step : float or None
        Largest internal step [s]; ``None`` uses 1/20 of the fastest mode's period.
    max_evaluations : int
        Budget of right-hand-side evaluations [-]: past it the run stops with a
        :class:`~smoothride.errors.SolverError` saying how far it got, instead of running on.
    max_seconds : float or None
        Budget of wall-clock time [s], checked as the run goes; ``None``: no time budget.
    """

    method: str = "LSODA"
    rtol: float = 1e-8
    atol: float = 1e-11
    output_dt: float | None = None
    max_step: float | None = None
    max_evaluations: int = 20_000_000
    max_seconds: float | None = 600.0

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise ParameterError(f"method = {self.method!r} is not one of {', '.join(METHODS)}")
        positive("rtol", self.rtol, "-")
        positive("atol", self.atol, "-")
        if self.output_dt is not None:
            positive("output_dt", self.output_dt, "s")
        if self.max_step is not None:
            positive("max_step", self.max_step, "s")
        if isinstance(self.max_evaluations, bool) or not isinstance(self.max_evaluations, int) \
                or self.max_evaluations < 1:
            raise ParameterError(f"max_evaluations = {self.max_evaluations!r} must be a whole number >= 1")
        if self.max_seconds is not None:
            positive("max_seconds", self.max_seconds, "s")

    def run(self, car, road, duration: float, *, label: str = "", initial=None):
        """Simulate ``car`` on ``road`` for ``duration`` [s] with exact valve-stop events; returns a Response.

        Parameters
        ----------
        car : QuarterCar
            The car.
        road : Road
            The road.
        duration : float
            Simulated time [s].
        label : str
            Name of the run in the response.
        initial : InitialState or None
            Initial state; ``None`` starts at rest.

        Returns
        -------
        response : Response
            Time, signals and metrics of the run.
        """
        from smoothride.response import build_response

        info = {"solver": f"adaptive ({self.method})", "rtol": self.rtol, "atol": self.atol}
        times, states, modes, p, rt, rz = run(car, road, duration, self, initial)
        return build_response(times, states, modes, p, rt, rz, label=label, info=info,
                              final_road_height=road.final_height)

    def samples(self, model, duration: float) -> int:
        """Samples returned: ``duration / output_dt`` (the RK4 default step unless ``output_dt``).

        Parameters
        ----------
        model : QuarterCar
            The car.
        duration : float
            Simulated time [s].

        Returns
        -------
        n : int
            Number of samples.

        Raises
        ------
        ParameterError
            For a half or full car.
        """
        if not isinstance(model, QuarterCar):
            raise ParameterError(_QUARTER_CARS_ONLY)
        output_dt = self.output_dt or linear.fastest_mode(model).period / linear.STEPS_PER_PERIOD
        return int(duration / output_dt) + 1

    def run_vehicle(self, vehicle, road, duration: float, *, label: str = "", speed=None, right_road=None):
        """Not available: the rigid-body vehicles run on the fixed-step kernel only.

        Parameters
        ----------
        vehicle : HalfCar or FullCar
            The vehicle.
        road : Road
            The road.
        duration : float
            Simulated time [s].
        label : str
            Name of the run.
        speed : float or None
            Forward speed [m/s].
        right_road : Road or None
            The right track's road.

        Raises
        ------
        ParameterError
            Always.
        """
        raise ParameterError(_QUARTER_CARS_ONLY)


class _Budget:
    """Counts right-hand-side evaluations and wall time against the solver's budget."""

    def __init__(self, solver: Adaptive, duration: float) -> None:
        self.solver, self.duration, self.used = solver, duration, 0
        self.start = time.perf_counter()

    def spend(self, t: float) -> None:
        self.used += 1
        over_time = (self.solver.max_seconds is not None and self.used % 1000 == 0
                     and time.perf_counter() - self.start > self.solver.max_seconds)
        if self.used > self.solver.max_evaluations or over_time:
            spent = (f"{self.solver.max_evaluations} right-hand-side evaluations" if not over_time
                     else f"{self.solver.max_seconds:g} s")
            raise SolverError(
                f"the adaptive solver ({self.solver.method}) used its budget of {spent} at t = {t:.6g} s of "
                f"{self.duration:g} s: the model is very stiff or chatters; try method='Radau', a looser rtol "
                f"(now {self.solver.rtol:g}), a shorter duration, RK4(), or raise max_evaluations / max_seconds")


def law_factors(p) -> tuple[Callable[..., float], ...]:
    """The continuous factors of a two-state semi-active law's switching function g (the law
    commands c_max where g > 0, :func:`smoothride.kernel.concepts.law_branch`), each a function
    of ``(s, ax)``: the state and the body acceleration.

    g is a product (skyhook -x' V, groundhook y' V, ADD -x'' V; SH-ADD picks one of the first
    and the last by the sign of (x'' - alpha x')(x'' + alpha x')), so it changes sign where one
    factor does.  A branch phase shorter than the solver's step starts and ends at the zeros of
    two different factors, which each change sign once within the step: ``solve_ivp`` sees both,
    where the product (or its sign) changes twice and is seen by neither.

    Parameters
    ----------
    p : ndarray
        Packed parameters of one case [SI, entry by entry as smoothride.kernel.layout lists them].

    Returns
    -------
    tuple of callable
        ``f(s, ax)`` [m/s or m/s^2]; empty for a continuous or fixed law, or another damper.
    """
    if p[L.P_KIND] != L.DAMPER_SEMI_ACTIVE or p[L.P_GAIN] > 0.0 or p[L.P_CMIN] == p[L.P_CMAX]:
        return ()
    law = p[L.P_LAW]

    def v_rel(s, ax):
        return s[L.S_VY] - s[L.S_VX]

    def vx(s, ax):
        return s[L.S_VX]

    def vy(s, ax):
        return s[L.S_VY]

    def acc(s, ax):
        return ax

    alpha = float(p[L.P_ALPHA])

    def fast_up(s, ax):
        return ax - alpha * s[L.S_VX]

    def fast_down(s, ax):
        return ax + alpha * s[L.S_VX]

    table: dict[float, tuple[Callable[..., float], ...]] = {
        L.LAW_SKYHOOK: (vx, v_rel), L.LAW_GROUNDHOOK: (vy, v_rel), L.LAW_ADD: (acc, v_rel),
        L.LAW_SH_ADD: (vx, v_rel, acc, fast_up, fast_down)}
    return table.get(law, ())


def _terminal(event: Any, direction: int) -> Callable[..., float]:
    """``event`` marked as a terminal ``solve_ivp`` event that fires on crossings in ``direction``."""
    event.terminal, event.direction = True, direction
    return event


def run(car, road, duration: float, solver: Adaptive, initial=None):
    """Integrate one case; returns ``(times, states, modes, params, rt, rz)``.

    Parameters
    ----------
    car : QuarterCar
        The car.
    road : Road
        The road.
    duration : float
        Simulated time [s].
    solver : Adaptive
        The solver's options.
    initial : InitialState or None
        Initial state; ``None`` starts at rest.

    Returns
    -------
    times : ndarray
        Sample times [s].
    states : ndarray
        States [SI, entry by entry as smoothride.kernel.layout lists them], one row per sample.
    modes : ndarray of int
        Modes, one row per sample.
    params : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them].
    rt : ndarray
        Sample times of a sampled road [s].
    rz : ndarray
        Road heights at ``rt`` [m].

    Raises
    ------
    SolverError
        If solve_ivp fails, the budget runs out or events chatter.
    """
    from scipy.integrate import solve_ivp

    from smoothride.kernel.events import STOP_TOLERANCE, apply_stop_event, initial_modes, release_margin
    from smoothride.kernel.model import concepts_of, evaluate
    from smoothride.kernel.switches import leave_surface, modes_at, switch_margin

    p, rt, rz = pack(car, road)
    fastest = linear.fastest_mode(car)
    output_dt = solver.output_dt or fastest.period / linear.STEPS_PER_PERIOD
    max_step = solver.max_step or fastest.period / 20.0
    t_out = np.arange(0.0, duration + 0.5 * output_dt, output_dt)
    breaks = sorted({b for b in road.breakpoints() if 0.0 < b < duration} | {duration})

    s = initial_state(initial)
    concepts = concepts_of(p)  # None for a valve damper: the kernels the single run compiled
    mode = initial_modes(0.0, s, p, rt, rz, concepts)
    ds, o = np.empty(L.N_STATES), np.empty(L.N_OUTPUTS)
    valves = [j for j in range(2) if p[L.P_VALVE1 + j * L.N_VALVE_PARAMS + L.V_ON] > 0.0]
    semi_active = p[L.P_KIND] == L.DAMPER_SEMI_ACTIVE
    switch = -1  # the "valve" of a semi-active switch event
    factors = law_factors(p)  # and the zeros of the law's factors: WATCH - i for factor i
    sides = [1.0] * len(factors)  # each factor's sign at the segment's start

    budget = _Budget(solver, duration)

    def rhs(t, y):
        budget.spend(t)
        evaluate(t, y, mode, p, rt, rz, ds, o, concepts)
        return ds.copy()

    def events_for_modes():
        evs: list[tuple[int, Callable[..., float]]] = []
        for j in valves:
            ir = L.S_R1 + 2 * j
            r_max = p[L.P_VALVE1 + j * L.N_VALVE_PARAMS + L.V_RMAX]
            if mode[j] == L.FREE:
                eps = STOP_TOLERANCE * r_max
                closed = lambda t, y, ir=ir, eps=eps: y[ir] + eps  # noqa: E731
                opened = lambda t, y, ir=ir, r_max=r_max, eps=eps: r_max + eps - y[ir]  # noqa: E731
                for ev in (closed, opened):
                    evs.append((j, _terminal(ev, -1)))
            else:
                g = lambda t, y, j=j: release_margin(  # noqa: E731
                    t, y, mode, j, p, rt, rz, np.empty(L.N_STATES), np.empty(L.N_OUTPUTS), concepts)
                evs.append((j, _terminal(g, 1)))
        if semi_active:
            # +1 where the law commands another branch or regime than held: its first rise is the
            # switch, which solve_ivp brackets to a few rounding errors of the time
            sw = lambda t, y: switch_margin(t, y, mode, p, rt, rz, ds, o)  # noqa: E731
            evs.append((switch, _terminal(sw, 1)))
            for i, factor in enumerate(factors):
                start = watched(factor, t, s)
                if start == 0.0 or (mode[0] == L.SA_SLIDE and factor.__name__ != "v_rel"):
                    continue  # at rest, or on the surface where the accelerations' factors sit at zero
                sides[i] = math.copysign(1.0, start)
                evs.append((WATCH - i, _terminal(lambda t, y, factor=factor: watched(factor, t, y), -int(sides[i]))))
        return evs

    def watched(factor, t, y):
        evaluate(t, y, mode, p, rt, rz, ds, o, concepts)
        return factor(y, o[L.O_ACC_BODY])

    def past_zero(sol, t_event, factor, before):
        """``(time, state)`` just past the zero of ``factor`` located at ``t_event``, where its
        sign is no longer ``before`` (probed on the dense output as :func:`past_switch`)."""
        scale = max(abs(t_event), 1e-300)
        for k in range(60):
            t_probe = t_event + scale * 2.0 ** (k - 52)
            y = sol.sol(t_probe)
            if math.copysign(1.0, watched(factor, t_probe, y)) != before:
                return t_probe, y
        return t_event, sol.y[:, -1]

    def past_switch(sol, t_event):
        """``(time, state, branch, regime)`` just past a switch located at ``t_event`` (the bracket
        may end a rounding error before it), probed on the dense output at growing distances: the
        run restarts there, so that its event function starts on the held side (else a switch
        within its first step would go unseen)."""
        held = (int(mode[0]), int(mode[1]))
        scale = max(abs(t_event), 1e-300)
        for k in range(60):
            t_probe = t_event + scale * 2.0 ** (k - 52)
            y = sol.sol(t_probe)
            new = modes_at(t_probe, y, mode, p, rt, rz, np.empty(L.N_STATES), np.empty(L.N_OUTPUTS))
            if new != held:
                return t_probe, y, new
        return t_event, sol.y[:, -1], held

    times, states, mode_rows = [], [], []
    t = 0.0
    n_events = 0
    while t < duration:
        seg_end = next(b for b in breaks if b > t)
        evs = events_for_modes()
        sol = solve_ivp(
            rhs,
            (t, seg_end),
            s,
            method=solver.method,
            dense_output=True,
            events=[e for _, e in evs] or None,
            rtol=solver.rtol,
            atol=solver.atol,
            max_step=max_step,
        )
        if sol.status < 0:
            raise SolverError(
                f"solve_ivp ({solver.method}) failed at t = {sol.t[-1]:.6g} s: {sol.message}; "
                f"try method='Radau' or a looser rtol"
            )
        t_reached = float(sol.t[-1])
        done = sol.status == 0 and seg_end >= duration
        sel = (t_out >= t) & ((t_out <= t_reached) if done else (t_out < t_reached))
        times.append(t_out[sel])
        states.append(sol.sol(t_out[sel]).T if np.any(sel) else np.empty((0, L.N_STATES)))
        mode_rows.append(np.tile(mode, (int(np.count_nonzero(sel)), 1)))
        s = sol.y[:, -1].copy()
        if sol.status == 1:
            k = min((i for i, te in enumerate(sol.t_events) if te.size), key=lambda i: sol.t_events[i][0])
            if evs[k][0] <= WATCH:  # a factor's zero: a switch only if the law says so there
                i = WATCH - evs[k][0]
                t_reached, y = past_zero(sol, t_reached, factors[i], sides[i])
                s = np.array(y, dtype=float)
                held = (int(mode[0]), int(mode[1]))
                new = modes_at(t_reached, s, mode, p, rt, rz, np.empty(L.N_STATES), np.empty(L.N_OUTPUTS))
                if new != held:
                    mode[0], mode[1] = new
                    if held[0] == L.SA_SLIDE:
                        leave_surface(s, int(mode[0]), p)
            elif evs[k][0] == switch:
                sliding = mode[0] == L.SA_SLIDE
                t_reached, y, (mode[0], mode[1]) = past_switch(sol, t_reached)
                s = np.array(y, dtype=float)
                if sliding:  # a slide ends: on the side it leaves to, as in the fixed-step kernel
                    leave_surface(s, int(mode[0]), p)
            else:
                apply_stop_event(t_reached, s, mode, evs[k][0], p, rt, rz, np.empty(L.N_STATES), np.empty(L.N_OUTPUTS),
                                 concepts)
            n_events += 1
            if n_events > 100000:
                raise SolverError(f"more than 100000 valve or switch events before t = {t_reached:.6g} s (chattering)")
        t = t_reached
    return np.concatenate(times), np.concatenate(states), np.concatenate(mode_rows), p, rt, rz
