"""Pack parameter records into the flat SI arrays the kernel reads (see kernel.layout)."""

from __future__ import annotations

import itertools
import math

import numpy as np

from smoothride.dampers import InertialValveDamper, OrificeDamper, Valve
from smoothride.kernel import layout as L
from smoothride.roads import Road, SampledProfile
from smoothride.vehicles import QuarterCar

_EMPTY = np.zeros(2)


def damper_params(damper: OrificeDamper | InertialValveDamper, gravity: float = 9.80665) -> np.ndarray:
    """A full parameter vector with only the damper (and valve) entries filled."""
    return np.array(_damper_row(damper, gravity))


def _damper_row(damper: OrificeDamper | InertialValveDamper, gravity: float) -> list[float]:
    # a list, made an array once: item assignment on a list costs a fraction of numpy's
    p = [0.0] * L.N_PARAMS
    orifice = damper.orifice if isinstance(damper, InertialValveDamper) else damper
    p[L.P_A] = orifice.piston_area
    p[L.P_AC] = orifice.orifice_area
    p[L.P_CV] = orifice.viscous_coefficient
    p[L.P_CB] = orifice.bernoulli_coefficient
    p[L.P_COMP] = orifice.compression_factor
    p[L.P_REB] = orifice.rebound_factor
    p[L.P_FC] = orifice.coulomb_friction
    p[L.P_VC] = orifice.friction_velocity
    if orifice.blowoff is None:
        p[L.P_FBO], p[L.P_BOR] = math.inf, 1.0
    else:
        p[L.P_FBO] = orifice.blowoff.pressure * orifice.piston_area
        p[L.P_BOR] = orifice.blowoff.slope_ratio
    if isinstance(damper, InertialValveDamper):
        for base, valve, direction in (
            (L.P_VALVE1, damper.valve, 1),
            (L.P_VALVE2, damper.down_valve, -1),
        ):
            if valve is not None:
                _pack_valve(p, base, valve, direction, gravity)
    return p


def _pack_valve(p: list[float], base: int, valve: Valve, direction: int, gravity: float) -> None:
    fv_open = valve.flow_coefficient
    fv_shut = fv_open if valve.flow_coefficient_rebound is None else valve.flow_coefficient_rebound
    p[base + L.V_ON] = 1.0
    p[base + L.V_P] = valve.area_gain
    p[base + L.V_RMAX] = valve.max_opening
    p[base + L.V_W2] = valve.spring_rate / valve.mass
    p[base + L.V_CM] = valve.damping / valve.mass
    p[base + L.V_ATH] = valve.threshold_acceleration(direction, gravity)
    p[base + L.V_FVC] = fv_open / valve.mass
    p[base + L.V_FVR] = fv_shut / valve.mass


def road_params(p: np.ndarray, road: Road) -> tuple[np.ndarray, np.ndarray]:
    """Write the road into ``p`` (one parameter vector, or rows of them); return the sample
    arrays (dummies unless sampled)."""
    kind, height, start, rate, phase = road.kernel_params()
    b = L.P_ROAD
    p[..., b + L.R_KIND] = kind
    p[..., b + L.R_HEIGHT] = height
    p[..., b + L.R_T0] = start
    p[..., b + L.R_RATE] = rate
    p[..., b + L.R_PHASE] = phase
    if isinstance(road, SampledProfile):
        return road.times, road.heights
    return _EMPTY, _EMPTY


def pack(car: QuarterCar, road: Road) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(params, road_times, road_heights)`` for one quarter-car case."""
    p = car_params(car)
    rt, rz = road_params(p, road)
    return p, rt, rz


def pack_many(cars, road: Road) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(params, road_times, road_heights)`` for many cars on one road, ``params`` one row per car."""
    p = cars_params(cars)
    rt, rz = road_params(p, road)
    return p, rt, rz


def cars_params(cars) -> np.ndarray:
    """:func:`car_params` of each car, one row per car, shape ``(n, N_PARAMS)``."""
    rows = [_car_row(car) for car in cars]
    # one flat iterator: half the time of np.array on the list of rows
    return np.fromiter(itertools.chain.from_iterable(rows), float, count=len(rows) * L.N_PARAMS).reshape(-1, L.N_PARAMS)


def car_params(car: QuarterCar) -> np.ndarray:
    """A full parameter vector with the car's entries filled (all but the road's)."""
    return np.array(_car_row(car))


def _car_row(car: QuarterCar) -> list[float]:
    p = _damper_row(car.damper, car.gravity)
    p[L.P_M1] = car.sprung_mass
    p[L.P_M2] = car.unsprung_mass
    p[L.P_INV_M1] = 1.0 / car.sprung_mass
    p[L.P_INV_M2] = 1.0 / car.unsprung_mass
    p[L.P_K] = car.suspension_rate
    p[L.P_KT] = car.tire_rate
    p[L.P_G] = car.gravity
    p[L.P_LIFT] = 1.0 if car.tire_can_lift else 0.0
    return p


def rest_state() -> np.ndarray:
    """The quarter car at static equilibrium, valves closed, nothing absorbed yet."""
    return np.zeros(L.N_STATES)


def initial_state(initial) -> np.ndarray:
    """Kernel state for an :class:`~smoothride.simulation.InitialState` (rest when ``None``)."""
    s = rest_state()
    if initial is not None:
        s[L.S_X], s[L.S_VX] = initial.body_displacement, initial.body_velocity
        s[L.S_Y], s[L.S_VY] = initial.wheel_displacement, initial.wheel_velocity
    return s
