"""Pack parameter records into the flat SI arrays the kernel reads (see kernel.layout)."""

from __future__ import annotations

import dataclasses
import gc
import itertools
from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np

from smoothride.dampers.base import DAMPER_ENTRIES, ORIFICE_ENTRIES, VALVE_ENTRIES, VALVE_OFFSETS
from smoothride.dampers.inertial_valve import valve_entries
from smoothride.dampers.orifice import orifice_entries
from smoothride.kernel import layout as L
from smoothride.roads import Road, SampledProfile
from smoothride.vehicles import QuarterCar

_EMPTY = np.zeros(2)

# A row is assembled from the values of its parts (the car's, its damper's, the road's), in this
# order, then put in layout order by one column permutation of the whole table: a list per part
# (the damper's from its class, :meth:`~smoothride.dampers.base.BaseDamper.kernel_values`) instead
# of ~40 item assignments.
_CAR_ENTRIES = (L.P_M1, L.P_M2, L.P_INV_M1, L.P_INV_M2, L.P_K, L.P_KT, L.P_G, L.P_LIFT)
_ROAD_ENTRIES = tuple(L.P_ROAD + k for k in range(L.N_ROAD_PARAMS))
_ORDER = np.array(_CAR_ENTRIES + DAMPER_ENTRIES + _ROAD_ENTRIES)
assert sorted(_ORDER.tolist()) == list(range(L.N_PARAMS)), "every packed entry exactly once"
_NO_ROAD = [0.0] * L.N_ROAD_PARAMS


def _in_layout(values: np.ndarray) -> np.ndarray:
    """Rows of values in packing order (``_ORDER``) put in layout order."""
    out = np.empty_like(values)
    out[..., _ORDER] = values
    return out


# The entries of each part from its fields, numbers or whole columns alike (:func:`write_columns`):
# the one place each packed quantity is derived (the orifice's and the valves' beside their records,
# :func:`~smoothride.dampers.orifice.orifice_entries`, :func:`~smoothride.dampers.inertial_valve.valve_entries`).

#: the car's fields, in the order of :func:`_vehicle_entries`' parameters
_VEHICLE_FIELDS = ("sprung_mass", "unsprung_mass", "suspension_rate", "tire_rate", "gravity", "tire_can_lift")


def _vehicle_entries(m1, m2, k, kt, gravity, lift) -> list:
    """The car's entries (``_CAR_ENTRIES``), with the masses' reciprocals."""
    return [m1, m2, 1.0 / m1, 1.0 / m2, k, kt, gravity, 1.0 if lift else 0.0]


def _fields(record) -> dict:
    """A record's fields by name, in their order (its own values, not nested records' fields)."""
    return {f.name: getattr(record, f.name) for f in dataclasses.fields(record)}


def _car_values(car: QuarterCar) -> list[float]:
    """Every entry of the car's row in packing order, the road's zero."""
    m1, m2 = car.sprung_mass, car.unsprung_mass
    return [*_vehicle_entries(m1, m2, car.suspension_rate, car.tire_rate, car.gravity, car.tire_can_lift),
            *car.damper.kernel_values(car.gravity, m1, m2), *_NO_ROAD]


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
    values = [0.0] * len(_CAR_ENTRIES) + damper.kernel_values(gravity) + _NO_ROAD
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
    with cyclic_gc_paused():
        rows = [_car_values(car) for car in cars]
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
    return _in_layout(np.array(_car_values(car)))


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
    record = damper.orifice_damper
    if (orifice is not None or valve is not None) and record is None:
        raise ParameterError(f"write_columns: a {type(damper).__name__} has no orifice or valve")
    if vehicle is not None and damper.kernel_uses_masses:
        raise ParameterError(f"write_columns: a {type(damper).__name__}'s entries follow the masses; pack its "
                             "cars one by one")
    if orifice is not None:
        put(ORIFICE_ENTRIES, orifice_entries(**(_fields(record) | orifice)))
    if valve is not None:
        upward = damper.valves()[0]
        if upward is None:
            raise ParameterError("write_columns: the damper has no valve")
        gravity = car.gravity if vehicle is None else vehicle.get("gravity", car.gravity)
        put(VALVE_ENTRIES[:len(VALVE_OFFSETS)], valve_entries(**(_fields(upward) | valve), direction=1,
                                                             gravity=gravity))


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

