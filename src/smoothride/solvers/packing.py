"""Pack parameter records into the flat SI arrays the kernel reads (see kernel.layout)."""

from __future__ import annotations

import gc
import itertools
import math
from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np

from smoothride.dampers import (
    AccelerationDrivenDamper,
    GroundhookDamper,
    InertialValveDamper,
    LinearDamper,
    MixedSkyhookADDDamper,
    OrificeDamper,
    ParallelInerterDamper,
    SeriesInerterDamper,
    SkyhookDamper,
    Valve,
)
from smoothride.dampers.inertial_valve import area_gain, threshold_acceleration
from smoothride.kernel import layout as L
from smoothride.roads import Road, SampledProfile
from smoothride.vehicles import QuarterCar

_EMPTY = np.zeros(2)

# A row is assembled from the values of its parts (car, orifice, valves, concept, road), in this order,
# then put in layout order by one column permutation of the whole table: a list per part,
# the orifice's shared by the cars that share the orifice, instead of ~40 item assignments.
_CAR_ENTRIES = (L.P_M1, L.P_M2, L.P_INV_M1, L.P_INV_M2, L.P_K, L.P_KT, L.P_G, L.P_LIFT)
_ORIFICE_ENTRIES = (L.P_A, L.P_AC, L.P_CV, L.P_CB, L.P_COMP, L.P_REB, L.P_FC, L.P_VC, L.P_FBO, L.P_BOR)
_VALVE_OFFSETS = (L.V_ON, L.V_P, L.V_RMAX, L.V_W2, L.V_CM, L.V_ATH, L.V_FVC, L.V_FVR)
_VALVE_ENTRIES = tuple(base + k for base in (L.P_VALVE1, L.P_VALVE2) for k in _VALVE_OFFSETS)
_CONCEPT_ENTRIES = tuple(L.P_CONCEPT + k for k in range(L.N_CONCEPT_PARAMS))
_ROAD_ENTRIES = tuple(L.P_ROAD + k for k in range(L.N_ROAD_PARAMS))
_ORDER = np.array(_CAR_ENTRIES + _ORIFICE_ENTRIES + _VALVE_ENTRIES + _CONCEPT_ENTRIES + _ROAD_ENTRIES)
assert sorted(_ORDER.tolist()) == list(range(L.N_PARAMS)), "every packed entry exactly once"
_NO_VALVE = [0.0] * len(_VALVE_OFFSETS)
_NO_ROAD = [0.0] * L.N_ROAD_PARAMS
#: the concept entries of an orifice or inertial-valve damper (``_CONCEPT_ENTRIES`` order)
_NO_CONCEPT = [float(L.DAMPER_ORIFICE), 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, math.inf]
_KIND, _C, _B, _GAIN, _INV_B, _LAW, _CMIN, _CMAX, _G, _ALPHA, _LAG, _RATE = (k - L.P_CONCEPT for k in (
    L.P_KIND, L.P_C, L.P_B, L.P_INERTER_GAIN, L.P_INV_B, L.P_LAW, L.P_CMIN, L.P_CMAX, L.P_GAIN, L.P_ALPHA, L.P_LAG,
    L.P_RATE_LIMIT))
#: the orifice entries of a damper concept: no orifice, no blow-off, no friction
_NO_ORIFICE = [0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 1e-3, math.inf, 1.0]
#: the semi-active laws' codes
_LAWS = {SkyhookDamper: L.LAW_SKYHOOK, GroundhookDamper: L.LAW_GROUNDHOOK, AccelerationDrivenDamper: L.LAW_ADD,
         MixedSkyhookADDDamper: L.LAW_SH_ADD}


def _in_layout(values: np.ndarray) -> np.ndarray:
    """Rows of values in packing order (``_ORDER``) put in layout order."""
    out = np.empty_like(values)
    out[..., _ORDER] = values
    return out


# The entries of each part from its fields, numbers or whole columns alike (:func:`write_columns`):
# the one place each packed quantity is derived.

#: the fields of the records :func:`write_columns` takes, in the order of the entries functions
_VEHICLE_FIELDS = ("sprung_mass", "unsprung_mass", "suspension_rate", "tire_rate", "gravity", "tire_can_lift")
_ORIFICE_FIELDS = ("piston_area", "orifice_area", "viscous_coefficient", "bernoulli_coefficient",
                   "compression_factor", "rebound_factor", "coulomb_friction", "friction_velocity", "blowoff")
_VALVE_FIELDS = ("mass", "spring_rate", "damping", "max_area", "max_opening", "preload_force", "flow_coefficient",
                 "flow_coefficient_rebound")


def _vehicle_entries(m1, m2, k, kt, gravity, lift) -> list:
    """The car's entries (``_CAR_ENTRIES``), with the masses' reciprocals."""
    return [m1, m2, 1.0 / m1, 1.0 / m2, k, kt, gravity, 1.0 if lift else 0.0]


def _orifice_entries(piston_area, orifice_area, cv, cb, compression, rebound, friction, friction_velocity,
                     blowoff) -> list:
    """The orifice's entries (``_ORIFICE_ENTRIES``): eq. 2.5's coefficients, asymmetry,
    friction and blow-off (an infinite force without one)."""
    if blowoff is None:
        f_blow, slope = math.inf, 1.0
    else:
        f_blow, slope = blowoff.pressure * piston_area, blowoff.slope_ratio
    return [piston_area, orifice_area, cv, cb, compression, rebound, friction, friction_velocity, f_blow, slope]


def _valve_entries(m, spring_rate, damping, max_area, max_opening, preload, fv_open, fv_rebound, direction,
                   gravity) -> list:
    """A valve's entries (``_VALVE_OFFSETS``) per unit mass (eq. 2.8 divided by M)."""
    fv_shut = fv_open if fv_rebound is None else fv_rebound
    return [1.0, area_gain(max_area, max_opening), max_opening, spring_rate / m, damping / m,
            threshold_acceleration(m, preload, direction, gravity), fv_open / m, fv_shut / m]


def _orifice_values(orifice: OrificeDamper) -> list[float]:
    """The orifice's entries (``_ORIFICE_ENTRIES``)."""
    return _orifice_entries(*(getattr(orifice, f) for f in _ORIFICE_FIELDS))


def _valve_values(valve: Valve | None, direction: int, gravity: float) -> list[float]:
    """A valve's entries (``_VALVE_OFFSETS``); zeros without a valve."""
    if valve is None:
        return _NO_VALVE
    return _valve_entries(valve.mass, valve.spring_rate, valve.damping, valve.max_area, valve.max_opening,
                          valve.preload_force, valve.flow_coefficient, valve.flow_coefficient_rebound, direction,
                          gravity)


def _concept_values(damper, m1: float, m2: float) -> list[float]:
    """A damper concept's entries (``_CONCEPT_ENTRIES``) on masses ``m1``, ``m2``.

    A semi-active law whose limits are equal (c_min = c_max) commands the same coefficient in
    every branch: it is packed as one fixed branch (``LAW_FIXED``), without switches."""
    v = list(_NO_CONCEPT)
    if isinstance(damper, LinearDamper):
        v[_KIND], v[_C] = L.DAMPER_LINEAR, damper.coefficient
    elif isinstance(damper, ParallelInerterDamper):
        b = damper.inertance
        v[_KIND], v[_C], v[_B] = L.DAMPER_INERTER_PARALLEL, damper.damping, b
        v[_GAIN] = 1.0 / (1.0 + b * (1.0 / m1 + 1.0 / m2))
    elif isinstance(damper, SeriesInerterDamper):
        b = damper.inertance
        v[_KIND], v[_C], v[_B], v[_INV_B] = L.DAMPER_INERTER_SERIES, damper.damping, b, 1.0 / b
    else:
        law = _LAWS[type(damper)]
        c_min, c_max = damper.min_coefficient, damper.max_coefficient
        gain = getattr(damper, "sky_coefficient", None) or getattr(damper, "ground_coefficient", None) or 0.0
        actuator = damper.actuator
        v[_KIND] = L.DAMPER_SEMI_ACTIVE
        v[_LAW] = L.LAW_FIXED if c_min == c_max else law
        v[_CMIN], v[_CMAX], v[_G] = c_min, c_max, gain
        v[_ALPHA] = getattr(damper, "crossover_frequency", 0.0)
        v[_LAG] = actuator.rate
        v[_RATE] = math.inf if actuator.rate_limit is None else actuator.rate_limit
    return v


def _damper_values(damper, gravity: float, orifices: dict, m1: float = 1.0, m2: float = 1.0) -> list[float]:
    """The damper's entries (orifice, both valves, then the concept's); ``orifices`` memoises
    the orifice's by identity over one packing (many cars often share one orifice).  It holds
    each orifice too, so that no other object can take the id of one that was freed (cars from
    a generator).  ``m1``, ``m2`` are the car's masses (the parallel inerter's gain)."""
    if not isinstance(damper, (OrificeDamper, InertialValveDamper)):
        return _NO_ORIFICE + _NO_VALVE + _NO_VALVE + _concept_values(damper, m1, m2)
    orifice = damper.orifice if isinstance(damper, InertialValveDamper) else damper
    held, fixed = orifices.get(id(orifice), (None, None))
    if held is not orifice:
        fixed = _orifice_values(orifice)
        orifices[id(orifice)] = (orifice, fixed)
    if not isinstance(damper, InertialValveDamper):
        return fixed + _NO_VALVE + _NO_VALVE + _NO_CONCEPT
    return (fixed + _valve_values(damper.valve, 1, gravity) + _valve_values(damper.down_valve, -1, gravity)
            + _NO_CONCEPT)


def _car_values(car: QuarterCar, orifices: dict) -> list[float]:
    """Every entry of the car's row in packing order, the road's zero."""
    m1, m2 = car.sprung_mass, car.unsprung_mass
    return [*_vehicle_entries(m1, m2, car.suspension_rate, car.tire_rate, car.gravity, car.tire_can_lift),
            *_damper_values(car.damper, car.gravity, orifices, m1, m2), *_NO_ROAD]


def damper_params(damper, gravity: float = 9.80665) -> np.ndarray:
    """A full parameter vector with only the damper (and valve) entries filled.

    Parameters
    ----------
    damper : OrificeDamper, InertialValveDamper or damper concept
        The damper.
    gravity : float
        Gravitational acceleration [m/s^2] (the valves' thresholds).

    Returns
    -------
    params : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them], shape ``(N_PARAMS,)``.
    """
    values = [0.0] * len(_CAR_ENTRIES) + _damper_values(damper, gravity, {}) + _NO_ROAD
    return _in_layout(np.array(values))


def road_params(p: np.ndarray, road: Road) -> tuple[np.ndarray, np.ndarray]:
    """Write the road into ``p`` (one parameter vector, or rows of them); return the sample
    arrays (dummies unless sampled).

    Parameters
    ----------
    p : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them], one vector or rows of
        them; its road entries are written.
    road : Road
        The road.

    Returns
    -------
    road_times : ndarray
        Sample times of a sampled road [s] (a dummy otherwise).
    road_heights : ndarray
        Road heights at ``road_times`` [m] (a dummy otherwise).
    """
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
    """``(params, road_times, road_heights)`` for one quarter-car case.

    Parameters
    ----------
    car : QuarterCar
        The car.
    road : Road
        The road.

    Returns
    -------
    params : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them].
    road_times : ndarray
        Sample times of a sampled road [s] (a dummy for the other roads).
    road_heights : ndarray
        Road heights at ``road_times`` [m] (a dummy for the other roads).
    """
    p = car_params(car)
    rt, rz = road_params(p, road)
    return p, rt, rz


def pack_many(cars, road: Road) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(params, road_times, road_heights)`` for many cars on one road, ``params`` one row per car.

    Parameters
    ----------
    cars : iterable of QuarterCar
        The cars.
    road : Road
        The road.

    Returns
    -------
    params : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them], shape ``(n,
        N_PARAMS)``.
    road_times : ndarray
        Sample times of a sampled road [s] (a dummy for the other roads).
    road_heights : ndarray
        Road heights at ``road_times`` [m] (a dummy for the other roads).
    """
    p = cars_params(cars)
    rt, rz = road_params(p, road)
    return p, rt, rz


def cars_params(cars) -> np.ndarray:
    """:func:`car_params` of each car, one row per car, shape ``(n, N_PARAMS)``.

    Parameters
    ----------
    cars : iterable of QuarterCar
        The cars.

    Returns
    -------
    params : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them], shape ``(n,
        N_PARAMS)``.
    """
    orifices: dict = {}
    with cyclic_gc_paused():
        rows = [_car_values(car, orifices) for car in cars]
    # one flat iterator: half the time of np.array on the list of rows
    values = np.fromiter(itertools.chain.from_iterable(rows), float, count=len(rows) * L.N_PARAMS)
    return _in_layout(values.reshape(-1, L.N_PARAMS))


def car_params(car: QuarterCar) -> np.ndarray:
    """A full parameter vector with the car's entries filled (all but the road's).

    Parameters
    ----------
    car : QuarterCar
        The car.

    Returns
    -------
    params : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them], shape ``(N_PARAMS,)``.
    """
    return _in_layout(np.array(_car_values(car, {})))


def write_columns(params: np.ndarray, car: QuarterCar, vehicle: dict | None = None, orifice: dict | None = None,
                  valve: dict | None = None) -> None:
    """Write whole columns of a car's fields into packed rows, with every entry derived from them.

    The rows are those of ``car`` (:func:`cars_params` of copies of it, or its row tiled); each
    dict maps a field of one of its records to a column (or a number) that replaces that field
    in every row, and the entries that follow from the record's fields (the masses'
    reciprocals, the blow-off force, the valve's rates per unit mass, its area gain and opening
    threshold) are derived from the new values by the functions that pack one car, so a row
    written here equals, to the bit, the row of the car made with those values.  Unchecked: the
    records' validation is the caller's.

    Parameters
    ----------
    params : ndarray
        Packed rows [SI, entry by entry as smoothride.kernel.layout lists them], shape ``(n,
        N_PARAMS)``, written in place.
    car : QuarterCar
        The car of the rows: its fields fill in what the dicts do not give.  Its damper must be
        an orifice or an inertial-valve damper where ``orifice`` or ``valve`` is given.
    vehicle : dict or None
        :class:`~smoothride.vehicles.QuarterCar` field -> column [kg, N/m or m/s^2].
    orifice : dict or None
        :class:`~smoothride.dampers.OrificeDamper` field -> column [m^2, N s/m, N s^2/m^2, -, N or m/s].
    valve : dict or None
        :class:`~smoothride.dampers.Valve` field of the upward valve -> column [kg, N/m, N s/m,
        m^2, m, N or N s^2/m^2] (``preload_force`` may be ``None``: a weight-balanced preload).

    Raises
    ------
    ParameterError
        For a damper without the part a dict names.
    """
    from smoothride.errors import ParameterError

    def put(entries, values) -> None:
        for index, value in zip(entries, values, strict=True):
            params[:, index] = value

    damper = car.damper
    if vehicle is not None:
        fields = {f: getattr(car, f) for f in _VEHICLE_FIELDS} | vehicle
        put(_CAR_ENTRIES, _vehicle_entries(*fields.values()))
    if (orifice is not None or valve is not None) and not isinstance(damper, (OrificeDamper, InertialValveDamper)):
        raise ParameterError(f"write_columns: a {type(damper).__name__} has no orifice or valve")
    if vehicle is not None and isinstance(damper, ParallelInerterDamper):
        raise ParameterError("write_columns: a parallel inerter's gain follows the masses; pack its cars one by one")
    if orifice is not None:
        record = damper.orifice if isinstance(damper, InertialValveDamper) else damper
        fields = {f: getattr(record, f) for f in _ORIFICE_FIELDS} | orifice
        put(_ORIFICE_ENTRIES, _orifice_entries(*fields.values()))
    if valve is not None:
        if not isinstance(damper, InertialValveDamper):
            raise ParameterError("write_columns: the damper has no valve")
        fields = {f: getattr(damper.valve, f) for f in _VALVE_FIELDS} | valve
        gravity = car.gravity if vehicle is None else vehicle.get("gravity", car.gravity)
        put(_VALVE_ENTRIES[:len(_VALVE_OFFSETS)], _valve_entries(*[*fields.values(), 1, gravity]))


@contextmanager
def cyclic_gc_paused() -> Iterator[None]:
    """Pause Python's cyclic garbage collector while many small objects are made.

    Packed rows and summaries hold no reference cycles, but their number triggers collections
    that each walk every live object: with many results kept (a study, the benchmark) that
    cost ~6 % of a batch.  Reference counting frees objects as usual meanwhile.  Only around
    object making: numba's first compilation makes cyclic garbage (+300 MB unfreed if paused).
    The collector's switch is the process's: pausing in one thread pauses it in all.

    Yields
    ------
    None
        Nothing; the collector is paused inside the ``with`` block.
    """
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def rest_state() -> np.ndarray:
    """The quarter car at static equilibrium, valves closed, nothing absorbed yet.

    Returns
    -------
    state : ndarray
        The kernel state [SI, entry by entry as smoothride.kernel.layout lists them], all zeros.
    """
    return np.zeros(L.N_STATES)


def initial_state(initial) -> np.ndarray:
    """Kernel state for an :class:`~smoothride.simulation.InitialState` (rest when ``None``).

    Parameters
    ----------
    initial : InitialState or None
        Initial displacements [m] and velocities [m/s].

    Returns
    -------
    state : ndarray
        The kernel state [SI, entry by entry as smoothride.kernel.layout lists them].
    """
    s = rest_state()
    if initial is not None:
        s[L.S_X], s[L.S_VX] = initial.body_displacement, initial.body_velocity
        s[L.S_Y], s[L.S_VY] = initial.wheel_displacement, initial.wheel_velocity
    return s


def damper_force(damper, velocity):
    """Force [N] of an orifice damper at relative velocity ``velocity`` [m/s] (eq. 2.5; vectorised).

    Evaluated by the compiled kernel's force law, so it is the same equation the simulator uses.

    Parameters
    ----------
    damper : OrificeDamper
        The damper (valve shut).
    velocity : array_like
        V = y' - x' [m/s], positive in compression.

    Returns
    -------
    ndarray
        F [N], the shape of ``velocity``.
    """
    from smoothride.kernel.orifice import damper_force as kernel_force

    p = damper_params(damper)
    v = np.asarray(velocity, dtype=float)
    return np.array([kernel_force(float(vi), damper.orifice_ratio, p) for vi in v.ravel()]).reshape(v.shape)

