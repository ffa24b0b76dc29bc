"""The entry point: ``simulate(model, road, duration, solver)`` returns a :class:`~smoothride.response.TimeResponse`."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import cast

import numpy as np

from smoothride.errors import ParameterError
from smoothride.plausibility import plausibility_warnings
from smoothride.resources import FLOAT_BYTES, check_memory
from smoothride.response import Response, Summary, TimeResponse
from smoothride.roads.inputs import Ramp, SampledProfile, Sine, SquareBump, Step
from smoothride.solvers import fixed_step
from smoothride.solvers.adaptive import Adaptive
from smoothride.solvers.base import Solver
from smoothride.solvers.fixed_step import RK4
from smoothride.solvers.notice import announce_compiling
from smoothride.solvers.packing import cyclic_gc_paused
from smoothride.validation import finite, positive
from smoothride.vehicles import QuarterCar, RigidBodyVehicle

_ROADS = (Step, Ramp, Sine, SquareBump, SampledProfile)


def _check(car, road, duration) -> float:
    _check_car(car)
    return _check_run(road, duration)


def _check_car(car) -> None:
    if not isinstance(car, QuarterCar):
        raise ParameterError(f"car must be a QuarterCar, got {type(car).__name__}")


def _check_run(road, duration) -> float:
    """The road's type and the duration (positive, finite) [s], checked."""
    if not isinstance(road, _ROADS):
        raise ParameterError(f"road must be one of {', '.join(r.__name__ for r in _ROADS)}, got {type(road).__name__}")
    return positive("duration", duration, "s")


@dataclass(frozen=True)
class InitialState:
    """Where the simulation starts, relative to static equilibrium (SI; valves closed).

    Attributes
    ----------
    body_displacement, body_velocity : float
        x [m], x' [m/s].
    wheel_displacement, wheel_velocity : float
        y [m], y' [m/s].
    """

    body_displacement: float = 0.0
    body_velocity: float = 0.0
    wheel_displacement: float = 0.0
    wheel_velocity: float = 0.0

    def __post_init__(self) -> None:
        for name in ("body_displacement", "body_velocity", "wheel_displacement", "wheel_velocity"):
            finite(f"initial.{name}", getattr(self, name), "m" if "displacement" in name else "m/s")

    @classmethod
    def held_body(cls, car: QuarterCar, displacement: float) -> InitialState:
        """The body held at ``displacement`` [m] and let go, the wheel at rest where the spring
        and the tire balance it: y = k x / (k + Kt) (Table 4's release test).

        Parameters
        ----------
        car : QuarterCar
            The car released (its k and Kt place the wheel).
        displacement : float
            x, the body's displacement from static equilibrium [m].

        Returns
        -------
        InitialState
            Body at x, wheel at y, both at rest.
        """
        x = finite("displacement", displacement, "m")
        return cls(body_displacement=x,
                   wheel_displacement=car.suspension_rate * x / (car.suspension_rate + car.tire_rate))


def simulate(model, road, duration: float, solver: Solver | None = None, label: str = "",
             initial: InitialState | None = None, *, speed: float | None = None, right_road=None,
             memory_limit: str | int | None = None) -> TimeResponse:
    """Simulate ``model`` over ``road`` for ``duration`` [s]: the one entry point for every model.

    Parameters
    ----------
    model : QuarterCar or RigidBodyVehicle
        A quarter car with its damper, or a half or full car (:func:`smoothride.vehicles.half_car`,
        :func:`smoothride.vehicles.full_car`).
    road : Step, Ramp, Sine, SquareBump or SampledProfile
        The input under the tire (the front axle's, for a vehicle).
    duration : float
        Simulated time [s].
    solver : RK4 or Adaptive, optional
        ``RK4()`` (fixed step, 1/300 of the fastest mode's period) by default; ``Adaptive()`` is
        the tight-tolerance ``solve_ivp`` reference with exact valve-stop events (quarter cars).
    label : str
        Name of the case in plots and tables.
    initial : InitialState, optional
        Start a quarter car away from rest (default: static equilibrium, valves closed).
    speed : float or None
        Vehicle speed [m/s] (vehicles only): each corner meets the road (l_front - l_c)/speed
        after the front axle; ``None``: all corners at once.
    right_road : road or None
        What a vehicle's right-hand corners meet, when the tracks differ; default ``road``.
    memory_limit : str, int or None
        Refuse a run whose time histories would need more (see :mod:`smoothride.resources`).

    Returns
    -------
    TimeResponse
        :class:`~smoothride.response.Response` for a quarter car,
        :class:`~smoothride.response.VehicleResponse` for a vehicle.
    """
    duration = _check_run(road, duration)
    announce_compiling()
    solver = RK4() if solver is None else solver
    if not isinstance(solver, Solver):
        raise ParameterError(f"solver must be RK4(...) or Adaptive(...), got {type(solver).__name__}")
    if not isinstance(model, RigidBodyVehicle):
        _check_car(model)
    check_histories([model], duration, solver, memory_limit)
    if isinstance(model, RigidBodyVehicle):
        if initial is not None:
            raise ParameterError("initial applies to a quarter car; a vehicle starts at rest")
        return solver.run_vehicle(model, road, duration, label=label, speed=speed, right_road=right_road)
    if speed is not None or right_road is not None:
        raise ParameterError("speed and right_road apply to a half or full car, not to a QuarterCar")
    if initial is not None and not isinstance(initial, InitialState):
        raise ParameterError(f"initial must be an InitialState, got {type(initial).__name__}")
    return solver.run(model, road, duration, label=label, initial=initial)


def run_warnings(cars: dict, road, duration: float) -> list[str]:
    """What a user should know before trusting the runs: implausible parameters
    (:func:`smoothride.plausibility.plausibility_warnings`) and a profile the run does not cover.

    Parameters
    ----------
    cars : dict of str to QuarterCar
        The cars, by name.
    road : road
        Their input.
    duration : float
        Simulated time [s].

    Returns
    -------
    list of str
        The messages (each plausibility message is also issued as a warning).
    """
    out = [m for name, car in cars.items() for m in plausibility_warnings(car, name)]
    end = getattr(road, "end_time", math.inf)
    if duration < end < math.inf:
        out.append(f"the run ends at {duration:g} s, before the profile does ({end:g} s): give a duration of "
                   f"at least {end:g} s to cover it")
    return out


#: floats kept per time sample of a quarter-car run (states, outputs, signals, and their temporaries)
_FLOATS_PER_SAMPLE = 48
#: and per corner of a rigid-body vehicle
_FLOATS_PER_CORNER_SAMPLE = 24


def check_histories(models, duration: float, solver: Solver, memory_limit: str | int | None = None) -> None:
    """Refuse runs whose time histories would not fit (see :func:`smoothride.resources.check_memory`).

    Parameters
    ----------
    models : list of QuarterCar or RigidBodyVehicle
        The models to run, all kept in memory together.
    duration : float
        Simulated time [s].
    solver : Solver
        The solver (it says how many samples it keeps).
    memory_limit : str, int or None
        An explicit limit.
    """
    samples = floats = 0
    for model in models:
        n = solver.samples(model, duration)
        corners = len(model.corners) if isinstance(model, RigidBodyVehicle) else 0
        samples += n
        floats += n * (_FLOATS_PER_SAMPLE + corners * _FLOATS_PER_CORNER_SAMPLE)
    check_memory(floats * FLOAT_BYTES, f"the time histories of {len(models)} run(s), {samples:.3g} samples",
                 "simulate a shorter duration, keep every n-th step (RK4(record_every=n)), a coarser output step "
                 "(Adaptive(output_dt=...)), or metrics only (simulate_batch / smoothride sweep)", memory_limit)


def simulate_many(cars: dict[str, QuarterCar], road, duration: float, solver: RK4 | Adaptive | None = None,
                  finite_difference_jerk: bool = False, memory_limit: str | int | None = None) -> dict[str, Response]:
    """:func:`simulate` each of ``cars`` (by name) on ``road``, keeping their full histories.

    Parameters
    ----------
    cars : dict of str to QuarterCar
        The cars, by name (the name becomes each response's label).
    road : road
        The input under every tire.
    duration : float
        Simulated time [s].
    solver : RK4 or Adaptive, optional
        As for :func:`simulate`.
    finite_difference_jerk : bool
        Report the thesis's backward-difference jerk instead of the analytic one.
    memory_limit : str, int or None
        Refuse the runs when all their histories together would need more.

    Returns
    -------
    dict of str to Response
        The responses, in the order of ``cars``.
    """
    duration = _check_run(road, duration)
    for car in cars.values():
        _check_car(car)
    check_histories(list(cars.values()), duration, solver or RK4(), memory_limit)
    out = {}
    for name, car in cars.items():
        response = cast(Response, simulate(car, road, duration, solver, label=name, memory_limit=memory_limit))
        out[name] = response.with_finite_difference_jerk() if finite_difference_jerk else response
    return out


def simulate_batch(cars, road, duration: float, solver: RK4 | None = None, *,
                   measure_from: float = 0.0) -> list[Summary]:
    """Summaries of many cars on one road, integrated in parallel by the batch kernel.

    Equivalent, case for case, to ``simulate(car, road, duration, solver).summary()`` with
    ``record_every=1``.

    Parameters
    ----------
    cars : iterable of QuarterCar
        The cars, one case each.
    road : Step, Ramp, Sine, SquareBump or SampledProfile
        The input under every tire.
    duration : float
        Simulated time [s].
    solver : RK4 or None
        Its ``dt`` for every case; ``None``: each case's default step (as ``RK4()``).
    measure_from : float, optional
        The ride measures' start [s]: the samples before it (a settling time, a road's fade-in)
        are left out of a_w, VDV, MTVV, the r.m.s. values and the windowed peaks; default 0.

    Returns
    -------
    list of Summary
        One summary per car, in the order of ``cars``.
    """
    cars = list(cars)
    duration = _check_run(road, duration)
    measure_from = _check_measure_from(measure_from, duration)
    for car in cars:
        _check_car(car)
    announce_compiling()
    met = fixed_step.run_batch(cars, road, duration, solver, measure_from)
    with cyclic_gc_paused():
        travel = np.array([valve_travel(car) for car in cars], dtype=float)  # None -> NaN
        return Summary.many_from_metrics(met, road.final_height, travel)


def _check_measure_from(measure_from: float, duration: float) -> float:
    """``measure_from`` [s] as a float, refused unless 0 <= it < ``duration`` [s]."""
    value = float(measure_from)
    if not (math.isfinite(value) and 0.0 <= value < duration):
        raise ParameterError(f"measure_from = {measure_from!r} s must be >= 0 s and below the duration, "
                             f"{duration:g} s")
    return value


def valve_travel(car: QuarterCar) -> float | None:
    """The travel r_max of ``car``'s (upward) valve [m], None without one (the summaries' valve
    opening fraction is taken of it).

    Parameters
    ----------
    car : QuarterCar
        The car.

    Returns
    -------
    float or None
        r_max [m].
    """
    valve = car.damper.valves()[0]
    return valve.max_opening if valve is not None else None
