"""Fixed-step RK4 with valve-stop events: one run, or a batch of cases in parallel."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from smoothride.errors import ParameterError, SolverError
from smoothride.solvers import modes
from smoothride.solvers.base import Solver
from smoothride.solvers.packing import initial_state, pack, pack_many, rest_state
from smoothride.solvers.steps import step_count, step_counts
from smoothride.validation import positive
from smoothride.weighting import WK


@dataclass(frozen=True)
class RK4(Solver):
    """Classical fourth-order Runge-Kutta with a fixed step (the thesis's method).

    Parameters
    ----------
    dt : float or None
        Time step [s]; ``None`` takes 1/300 of the period of the model's fastest mode (the
        thesis used 1/300 of the valve's period).  Steps outside RK4's stability region for
        the fastest mode are refused.
    record_every : int
        Keep every n-th step in the response (all steps enter the summary metrics of a batch).
    """

    dt: float | None = None
    record_every: int = 1

    def __post_init__(self) -> None:
        if self.dt is not None:
            positive("dt", self.dt, "s")
        if isinstance(self.record_every, bool) or not isinstance(self.record_every, int) or self.record_every < 1:
            raise ParameterError(f"record_every = {self.record_every!r} must be a whole number >= 1")

    def step_for(self, car) -> float:
        """The step used for ``car`` [s], checked against its fastest mode.

        Parameters
        ----------
        car : QuarterCar
            The car to run.

        Returns
        -------
        float
            The step [s]: ``dt`` if given, else the default of the car's fastest mode.
        """
        return modes.checked_step(car, self.dt)

    def steps_for(self, cars, params: np.ndarray | None = None) -> np.ndarray:
        """:meth:`step_for` of many cars at once [s] (``params``: their packed rows, if at hand).

        Parameters
        ----------
        cars : sequence of QuarterCar
            The cars to run.
        params : ndarray or None
            Their packed parameter rows (:func:`smoothride.solvers.packing.pack_many`), if at
            hand [SI, entry by entry as :mod:`smoothride.kernel.layout` lists them].

        Returns
        -------
        ndarray
            One step per car [s].
        """
        return modes.checked_steps(cars, self.dt, params)

    def samples(self, model, duration: float) -> int:
        """Samples kept: one per ``record_every`` steps of the model's step (a vehicle: its fastest corner's).

        Parameters
        ----------
        model : QuarterCar or RigidBodyVehicle
            What would be run.
        duration : float
            Simulated time [s].

        Returns
        -------
        int
            The number of time samples.
        """
        cars = model.corner_cars() if hasattr(model, "corner_cars") else [model]
        dt = min(self.step_for(car) for car in cars)
        return step_count(duration, dt) // self.record_every + 1

    def run(self, car, road, duration: float, *, label: str = "", initial=None):
        """Simulate ``car`` on ``road`` for ``duration`` [s] at :meth:`step_for`; returns a Response.

        Parameters
        ----------
        car : QuarterCar
            The quarter car.
        road : road input
            What the wheel meets.
        duration : float
            Simulated time [s].
        label : str
            Name of the run.
        initial : InitialState or None
            Initial displacements and velocities; ``None`` starts at rest.

        Returns
        -------
        Response
            The time histories.
        """
        from smoothride.response import build_response

        dt = self.step_for(car)
        result = run(car, road, duration, dt, self.record_every, initial)
        return build_response(*result, label=label, info={"solver": "rk4", "dt": dt},
                              final_road_height=road.final_height, sample_interval=dt * self.record_every)

    def run_vehicle(self, vehicle, road, duration: float, *, label: str = "", speed=None, right_road=None):
        """Drive a rigid-body ``vehicle`` over ``road`` (see :func:`smoothride.solvers.rigid_body.run`).

        Parameters
        ----------
        vehicle : RigidBodyVehicle
            The half or full car.
        road : road input
            What the front axle meets.
        duration : float
            Simulated time [s].
        label : str
            Name of the run.
        speed : float or None
            Vehicle speed [m/s]; ``None``: all corners at once.
        right_road : road input or None
            What the right-hand corners meet, when the tracks differ.

        Returns
        -------
        VehicleResponse
            The time histories.
        """
        from smoothride.solvers import rigid_body

        if self.record_every != 1:
            raise ParameterError("record_every must be 1 for a rigid-body vehicle (every step is kept)")
        return rigid_body.run(vehicle, road, duration, speed=speed, dt=self.dt, right_road=right_road, label=label)


def run(car, road, duration: float, dt: float, record_every: int = 1,
        initial=None) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Integrate one case at the step ``dt`` (``RK4.step_for``) [s]; returns
    ``(times, states, modes, params, rt, rz)``.

    Parameters
    ----------
    car : QuarterCar
        The quarter car.
    road : road input
        What the wheel meets.
    duration : float
        Simulated time [s].
    dt : float
        The step [s].
    record_every : int
        Keep one sample in this many steps.
    initial : InitialState or None
        Initial displacements and velocities; ``None`` starts at rest.

    Returns
    -------
    times : ndarray
        Sample times [s].
    states : ndarray
        Kernel state at each sample, shape (n, N_STATES) [m, m/s].
    modes : ndarray of int
        The valves' modes at each sample.
    params, rt, rz : ndarray
        The packed car [SI, entry by entry as :mod:`smoothride.kernel.layout` lists them] and
        the road's sample times [s] and heights [m] the kernel ran (for
        :func:`smoothride.response.build_response`).

    Raises
    ------
    SolverError
        When the solution becomes non-finite.
    """
    from smoothride.kernel.model import concepts_of
    from smoothride.kernel.rk4 import integrate

    p, rt, rz = pack(car, road)
    times, states, valve_modes = integrate(initial_state(initial), p, rt, rz, 0.0, dt, step_count(duration, dt),
                                           record_every, concepts_of(p))
    _check_finite(states, times, car)
    return times, states, valve_modes, p, rt, rz


def run_batch(cars, road, duration: float, solver: RK4 | None = None, measure_from: float = 0.0) -> np.ndarray:
    """Metrics (``kernel.quarter_car.M_*`` columns) of many cars on one road, in parallel.

    Each case uses its own step (``solver.dt`` or its own default) and runs on all cores;
    no time histories are kept.

    Parameters
    ----------
    cars : sequence of QuarterCar
        The cases.
    road : road input
        What every wheel meets.
    duration : float
        Simulated time [s].
    solver : RK4 or None
        Its ``dt`` for every case; ``None``: each case's default step.
    measure_from : float, optional
        The ride measures' start [s] (a settling time skipped); default 0.

    Returns
    -------
    ndarray
        Shape (n_cars, N_METRICS), one column per metric in its own SI unit [as listed in
        :mod:`smoothride.kernel.layout`].
    """
    from smoothride.kernel.batch import integrate_batch

    solver = solver or RK4()
    cars = list(cars)
    if not cars:
        raise ParameterError("run_batch needs at least one case")
    params, rt, rz = pack_many(cars, road)
    dts = solver.steps_for(cars, params)
    n_steps = step_counts(duration, dts)
    s0 = np.tile(rest_state(), (len(cars), 1))
    return integrate_batch(s0, params, rt, rz, 0.0, dts, n_steps, WK.step_filters(dts), measure_from)


def _check_finite(states: np.ndarray, times: np.ndarray, car) -> None:
    """Raise, at the first non-finite state, naming the parameters outside their plausible ranges."""
    bad = ~np.all(np.isfinite(states), axis=1)
    if np.any(bad):
        import warnings

        from smoothride.plausibility import plausibility_warnings

        i = int(np.argmax(bad))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            suspects = plausibility_warnings(car)
        cause = (f"; implausible parameters that may cause it: {'; '.join(suspects)}" if suspects
                 else "; the step is probably too large for a nonlinear mode (try a smaller dt, or solver=Adaptive())")
        raise SolverError(f"the solution became non-finite at t = {times[i]:.6g} s{cause}")
