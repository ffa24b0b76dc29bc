"""The batch layer beside :func:`smoothride.simulation.simulate`: many cases on the batch kernel, column
by column (:func:`run_columns`: a table of parameters in, a table of metrics out), and the runners
every batch of ``design``, ``benchmark``, ``identify`` and the sweeps goes through.

:func:`run_columns` makes no Python object per case: it packs the base car once, writes the
varied columns into the packed rows (:func:`smoothride.solvers.packing.write_columns`, which
derives the masses' reciprocals and the valve's packed rates), sizes the valve from omega_n by
the one rule (:func:`smoothride.design.sizing.valve_sizing`) on whole columns, takes each case's
step from the packed rows (:func:`smoothride.solvers.modes.row_steps`) and runs the batch kernel
chunk by chunk.  A case's metrics equal, to the bit, those of the car :func:`smoothride.parameters.apply` makes run
through :func:`smoothride.simulation.simulate_batch`.  The records' checks are taken on the
columns as a screen no refused case passes; the few cases it holds back (a value a record would
refuse, an overflow, a step that is not stable) and every case of a chunk whose batch raises
go case by case through :func:`smoothride.parameters.apply`, so that their status and message are those of
the case-by-case path.
"""

from __future__ import annotations

import math
from dataclasses import (
    dataclass,
)

import numpy as np

from smoothride.dampers import (
    BlowOff,
    InertialValveDamper,
)
from smoothride.design import (
    equations as eq,
)
from smoothride.design.sizing import (
    valve_sizing,
)
from smoothride.errors import (
    ConfigError,
    ParameterError,
    StepTooLargeError,
)
from smoothride.parameters import (
    COLUMN_PARAMETERS,
    PARAMETERS,
    _apply,
)
from smoothride.response import (
    Summary,
)
from smoothride.units import (
    INCH,
)
from smoothride.vehicles import (
    QuarterCar,
)
from smoothride.weighting import WK

#: cases packed and run at a time by :func:`run_columns` (its working memory: ~0.6 kB a case)
CHUNK_CASES = 20_000


#: the summary fields whose non-finite value makes a case ``diverged``
_DIVERGED_FIELDS = ("max_jerk", "max_acceleration", "damper_energy")


#: the slope ratio of a blow-off valve made where the damper has none
_DEFAULT_SLOPE_RATIO = BlowOff.__dataclass_fields__["slope_ratio"].default


@dataclass(frozen=True)
class _BlowOffColumns:
    """A blow-off valve's fields as columns, where the packing reads a :class:`~smoothride.dampers.BlowOff`."""

    pressure: np.ndarray
    slope_ratio: np.ndarray


@dataclass(frozen=True)
class PackedCases:
    """Cases packed for the batch kernel by :func:`pack_columns`.

    Parameters
    ----------
    params : ndarray
        Packed rows [SI, entry by entry as smoothride.kernel.layout lists them], shape ``(n,
        N_PARAMS)``; a row that is not ``valid`` holds whatever its values gave.
    road_times, road_heights : ndarray
        The road's samples [s], [m] (dummies unless sampled).
    valve_travel : ndarray
        Each case's r_max [m], NaN without a valve.
    valid : ndarray of bool
        The cases that passed the records' checks on the columns (the others are for
        :func:`apply`, which says why it refuses them, or makes them after all).
    """

    params: np.ndarray
    road_times: np.ndarray
    road_heights: np.ndarray
    valve_travel: np.ndarray
    valid: np.ndarray


def parameter_columns(table) -> dict[str, np.ndarray]:
    """The varied parameters of ``table`` as 1-D float columns of one length, checked by name.

    Parameters
    ----------
    table : mapping or pandas.DataFrame
        Keys of :data:`smoothride.parameters.COLUMN_PARAMETERS` -> 1-D columns [each name's SI unit].

    Returns
    -------
    dict of str to ndarray
        Name -> float64 column.

    Raises
    ------
    ParameterError
        For an unknown name, a column that is not 1-D, or columns of different lengths.
    """
    names = list(table.columns) if hasattr(table, "columns") else list(table)
    out = {}
    for name in names:
        if name not in COLUMN_PARAMETERS:
            raise ParameterError(f"column {name!r} is not a study parameter; one of {', '.join(COLUMN_PARAMETERS)}")
        column = np.asarray(table[name], dtype=float)
        if column.ndim != 1:
            raise ParameterError(f"column {name!r} must be 1-D, got shape {column.shape}")
        out[name] = column
    if len({c.size for c in out.values()}) > 1:
        raise ParameterError("the parameter columns differ in length: "
                             + ", ".join(f"{k} {v.size}" for k, v in out.items()))
    return out


def pack_columns(car: QuarterCar, table, road, *, valve_travel: str = "needed",
                 design_step: float = INCH) -> PackedCases:
    """The packed rows of ``car`` with each case's parameters of ``table`` set, as :func:`apply` sets them.

    Parameters
    ----------
    car : QuarterCar
        The base car.
    table : mapping or pandas.DataFrame
        Parameter name (:data:`~smoothride.parameters.COLUMN_PARAMETERS`) -> column [its SI unit].
    road : road input
        What every wheel meets.
    valve_travel : {"needed", "fixed"}
        How the valve's travel follows its frequency (as ``base.valve_travel``).
    design_step : float
        s_t of ``valve_travel = "needed"`` [m].

    Returns
    -------
    PackedCases
        The rows, the road's samples, the valves' travel and which cases are valid.
    """
    from smoothride.solvers.packing import pack, write_columns

    columns = parameter_columns(table)
    n = next(iter(columns.values())).size if columns else 0
    row, rt, rz = pack(car, road)
    params = np.tile(row, (n, 1))
    parts: dict[str, dict] = {"vehicle": {}, "damper": {}, "valve": {}, "blowoff": {}}
    for name, column in columns.items():
        part, field = name.split(".", 1)
        parts[part][field] = column
    damper = car.damper
    valid = np.ones(n, dtype=bool)
    own = damper.orifice_damper
    valve_record = damper.valves()[0]
    if own is None or (parts["valve"] and valve_record is None):
        # a damper concept's cars are made one by one; a car without a valve is refused by apply
        return PackedCases(params, rt, rz, np.full(n, math.nan), np.zeros(n, dtype=bool))

    def check(value, low=0.0, strict=True, high=math.inf) -> None:
        value = np.asarray(value)
        valid[...] &= np.isfinite(value) & ((value > low) if strict else (value >= low)) & (value <= high)

    with np.errstate(all="ignore"):  # what overflows is held back for apply, which says so
        vehicle, orifice = parts["vehicle"], parts["damper"]
        for value in vehicle.values():
            check(value)
        for field, value in orifice.items():
            check(value, strict=field in ("piston_area", "orifice_area"))
        if parts["blowoff"]:
            # without a blow-off of the car's own and no pressure column the pressure is NaN: held back
            # for apply, which says why it refuses
            record = own.blowoff
            pressure = record.pressure if record is not None else math.nan
            slope = record.slope_ratio if record is not None else _DEFAULT_SLOPE_RATIO
            blowoff = _BlowOffColumns(parts["blowoff"].get("pressure", pressure),
                                      parts["blowoff"].get("slope_ratio", slope))
            check(blowoff.pressure)
            check(blowoff.slope_ratio, strict=False, high=1.0)
            orifice = orifice | {"blowoff": blowoff}
        if vehicle:
            write_columns(params, car, vehicle=vehicle)
        travel = np.full(n, math.nan)
        if isinstance(damper, InertialValveDamper):  # the valve's sizing needs the valve damper itself
            fields = parts["valve"]
            valve: dict = {}
            max_opening: object = damper.valve.max_opening
            if any(name in PARAMETERS for name in columns):  # a study's parameters size the valve as apply does
                valve, max_opening = _sized_valve_columns(car, damper, fields, vehicle, orifice, valve_travel,
                                                          design_step, check)
            if "max_opening" in fields:  # the valve's own travel and preload, set after its sizing (as apply sets them)
                max_opening = fields["max_opening"]
                valve["max_opening"] = max_opening
            if "preload_force" in fields:
                valve["preload_force"] = fields["preload_force"]
                check(fields["preload_force"], low=-math.inf, strict=False)
            check(max_opening)
            travel[:] = max_opening
            write_columns(params, car, orifice=orifice, valve=valve)
        elif orifice:
            write_columns(params, car, orifice=orifice)
        # every packed entry finite where the base car's is (a blow-off force may overflow: held back)
        finite = np.isfinite(row)
        valid &= np.isfinite(params[:, finite]).all(axis=1)
    return PackedCases(params, rt, rz, travel, valid)


def _sized_valve_columns(car: QuarterCar, damper: InertialValveDamper, fields: dict, vehicle: dict, orifice: dict,
                         valve_travel: str, design_step: float, check) -> tuple[dict, object]:
    """The valve's fields sized from a study's columns as :func:`apply` sizes one (eq. 2.8; with
    ``"needed"`` eqs. 2.15-2.17), each screened by ``check``, and its travel r_max [m]; ``damper``
    is ``car``'s."""
    base = damper.valve
    mass = fields.get("mass", base.mass)
    wn = fields.get("natural_frequency", base.natural_frequency)
    zeta = fields.get("damping_ratio", base.damping_ratio)
    ratio = fields.get("area_ratio", base.max_area / damper.orifice.orifice_area)
    check(mass)
    check(wn)
    check(zeta, strict=False, high=eq.MAX_DAMPING_RATIO)
    max_area = ratio * orifice.get("orifice_area", damper.orifice.orifice_area)
    valve: dict = {"mass": mass, "max_area": max_area}
    if valve_travel == "needed":  # retune_valve's sizing (eqs. 2.15-2.17), on the columns
        a2 = eq.design_step_acceleration(vehicle.get("tire_rate", car.tire_rate),
                                         vehicle.get("unsprung_mass", car.unsprung_mass), design_step)
        spring_rate, damping, max_opening = valve_sizing(wn, design_acceleration=a2, mass=mass, damping_ratio=zeta)
        valve |= {"max_opening": max_opening, "preload_force": None}
    elif valve_travel == "fixed":
        spring_rate, damping = eq.valve_spring_and_damping(mass, wn, zeta)
        max_opening = base.max_opening
    else:
        raise ConfigError(f"base.valve_travel = {valve_travel!r} must be 'needed' or 'fixed'")
    valve |= {"spring_rate": spring_rate, "damping": damping}
    check(spring_rate)
    check(damping, strict=False)
    check(max_area)
    return valve, max_opening


def run_columns(car: QuarterCar, table, road, duration: float, *, valve_travel: str = "needed",
                design_step: float = INCH, solver=None, metrics=None,
                chunk_cases: int = CHUNK_CASES) -> dict[str, np.ndarray]:
    """Summary metrics of every case of ``table`` (a column per parameter), on the batch kernel.

    Each case is ``car`` with its row of ``table`` set as :func:`apply` sets it, run as
    :func:`smoothride.simulation.simulate_batch` runs it, to the bit; without a Python object
    per case (see the module's notes), ``chunk_cases`` cases at a time.

    Parameters
    ----------
    car : QuarterCar
        The base car.
    table : mapping or pandas.DataFrame
        Parameter name (:data:`~smoothride.parameters.COLUMN_PARAMETERS`) -> 1-D column [its SI unit].
    road : road input
        What every wheel meets.
    duration : float
        Simulated time [s].
    valve_travel : {"needed", "fixed"}
        How the valve's travel follows its frequency (as a study's ``base.valve_travel``).
    design_step : float
        s_t of ``valve_travel = "needed"`` [m].
    solver : RK4 or None
        Its ``dt`` for every case; ``None``: each case's default step.
    metrics : sequence of str or None
        The :class:`~smoothride.response.Summary` fields to return; ``None``: all.
    chunk_cases : int
        Cases packed and run at a time (the working memory: about 0.6 kB a case).

    Returns
    -------
    dict of str to ndarray
        Each metric's column [its unit in ``Summary.UNITS``; ``liftoff`` 0 or 1], NaN where a
        case did not run; ``status`` (``ok``; ``invalid``: a value is refused; ``failed``: the
        case's run raised or overflowed; ``diverged``: non-finite results, kept) and
        ``message`` (why, naming the case's parameters), object arrays.
    """
    from smoothride.simulation import _check_run
    from smoothride.solvers.notice import announce_compiling

    columns = parameter_columns(table)
    names = tuple(columns)
    n = next(iter(columns.values())).size if columns else 0
    metrics = _metric_names(metrics)
    duration = _check_run(road, duration)
    announce_compiling()
    out = {m: np.full(n, math.nan) for m in metrics}
    status = np.full(n, "ok", dtype=object)
    message = np.full(n, "", dtype=object)
    for lo in range(0, n, max(1, int(chunk_cases))):
        part = slice(lo, min(n, lo + max(1, int(chunk_cases))))
        sub = {k: v[part] for k, v in columns.items()}
        packed = pack_columns(car, sub, road, valve_travel=valve_travel, design_step=design_step)
        rows = np.flatnonzero(packed.valid)
        try:
            with np.errstate(over="raise"):  # an overflow is an error: its chunk goes case by case
                values, ran = _run_packed(packed, rows, road, duration, solver)
        except Exception:  # noqa: BLE001 - the batch failed: its cases go one by one, as simulate_batch's
            values, ran = {}, np.zeros(0, dtype=int)
        done = np.zeros(part.stop - part.start, dtype=bool)
        done[ran] = True
        if ran.size:
            for m in metrics:
                out[m][part.start + ran] = values[m]
            for i in ran[_diverged(values)]:
                status[part.start + i] = "diverged"
                message[part.start + i] = f"{_case(names, [sub[k][i] for k in names])}: non-finite response"
        left = np.flatnonzero(~done)
        if left.size:
            _one_by_one(car, names, np.column_stack([sub[k][left] for k in names]), part.start + left, road,
                        duration, solver, (valve_travel, design_step), (out, status, message))
    return out | {"status": status, "message": message}


def run_fields(car: QuarterCar, road, duration: float, *, vehicle: dict | None = None, orifice: dict | None = None,
               valve: dict | None = None, solver=None, metrics=None) -> dict[str, np.ndarray]:
    """Summary metrics of ``car`` with whole columns of its records' fields set, on the batch kernel.

    The columnar entry of callers that make their cases' fields themselves, and check them (the
    design optimiser: each candidate's sized valve and orifice area): the fields are written into
    ``car``'s packed row tiled (:func:`smoothride.solvers.packing.write_columns`), and every case
    runs as the car made with its values runs through
    :func:`smoothride.simulation.simulate_batch`, to the bit, with no Python object per case.
    Unchecked: a value the records would refuse is the caller's to keep out.

    Parameters
    ----------
    car : QuarterCar
        The car whose other fields every case keeps; an orifice or inertial-valve damper where
        ``orifice`` or ``valve`` is given.
    road : road input
        What every wheel meets.
    duration : float
        Simulated time [s].
    vehicle : dict or None
        :class:`~smoothride.vehicles.QuarterCar` field -> column [kg, N/m or m/s^2].
    orifice : dict or None
        :class:`~smoothride.dampers.OrificeDamper` field -> column [m^2, N s/m, N s^2/m^2, -, N or m/s].
    valve : dict or None
        :class:`~smoothride.dampers.Valve` field of the upward valve -> column [kg, N/m, N s/m,
        m^2, m, N or N s^2/m^2].
    solver : RK4 or None
        Its ``dt`` for every case; ``None``: each case's default step.
    metrics : sequence of str or None
        The :class:`~smoothride.response.Summary` fields to return; ``None``: all.

    Returns
    -------
    dict of str to ndarray
        Each metric's column [its unit in ``Summary.UNITS``; ``liftoff`` 0 or 1], one entry per case.

    Raises
    ------
    ParameterError
        For columns of different lengths or an unknown metric.
    StepTooLargeError
        When the solver's step is too large for a case (as
        :func:`smoothride.simulation.simulate_batch` raises).
    """
    from smoothride.solvers.packing import pack, write_columns

    given = {**(vehicle or {}), **(orifice or {}), **(valve or {})}
    sizes = {np.size(v) for v in given.values() if np.ndim(v) > 0}
    if len(sizes) != 1:
        raise ParameterError(f"run_fields needs columns of one length, got {sorted(sizes) or 'none'}")
    n = sizes.pop()
    row, rt, rz = pack(car, road)
    params = np.tile(row, (n, 1))
    write_columns(params, car, vehicle=vehicle, orifice=orifice, valve=valve)
    up = car.damper.valves()[0]
    travel = np.full(n, math.nan)
    if up is not None:
        travel[:] = (valve or {}).get("max_opening", up.max_opening)
    return run_rows(PackedCases(params, rt, rz, travel, np.ones(n, dtype=bool)), road, duration, solver=solver,
                    metrics=metrics)


def run_rows(packed: PackedCases, road, duration: float, *, solver=None, metrics=None,
             measure_from: float = 0.0) -> dict[str, np.ndarray]:
    """Summary metrics of packed rows on the batch kernel: the columnar entry's last step.

    The rows are cases packed by the caller (:func:`run_fields` writes fields into one car's
    row; the benchmark packs each concept's cars once, :func:`smoothride.solvers.packing.cars_params`,
    and writes each road into the rows, :func:`smoothride.solvers.packing.road_params`), and each
    case's metrics equal, to the bit, those :func:`smoothride.simulation.simulate_batch` gives the
    car of its row.  ``packed.valid`` is not read: every row runs.

    Parameters
    ----------
    packed : PackedCases
        The rows, the road's samples and each case's valve travel (NaN without a valve).
    road : road input
        The road written into the rows.
    duration : float
        Simulated time [s].
    solver : RK4 or None
        Its ``dt`` for every case; ``None``: each case's default step.
    metrics : sequence of str or None
        The :class:`~smoothride.response.Summary` fields to return; ``None``: all.
    measure_from : float, optional
        The ride measures' start [s] (as :func:`smoothride.simulation.simulate_batch` takes it).

    Returns
    -------
    dict of str to ndarray
        Each metric's column [its unit in ``Summary.UNITS``; ``liftoff`` 0 or 1], one entry per row.

    Raises
    ------
    ParameterError
        For an unknown metric.
    StepTooLargeError
        When the solver's step is too large for a case (as
        :func:`smoothride.simulation.simulate_batch` raises).
    """
    from smoothride.simulation import _check_measure_from, _check_run
    from smoothride.solvers.notice import announce_compiling

    metrics = _metric_names(metrics)
    duration = _check_run(road, duration)
    measure_from = _check_measure_from(measure_from, duration)
    announce_compiling()
    n = packed.params.shape[0]
    if n == 0:
        return {m: np.empty(0) for m in metrics}
    values, ran = _run_packed(packed, np.arange(n), road, duration, solver, measure_from)
    if ran.size < n:
        first = int(np.setdiff1d(np.arange(n), ran)[0])
        raise StepTooLargeError(f"time step dt = {solver.dt:g} s is too large for case {first} ({n - ran.size} "
                                "such cases): RK4 would not be stable; take a smaller dt or each case's default")
    return {m: values[m] for m in metrics}


def _metric_names(metrics) -> tuple[str, ...]:
    """The summary fields asked for (``None``: all), checked by name."""
    metrics = tuple(Summary.UNITS) if metrics is None else tuple(metrics)
    unknown = sorted(set(metrics) - set(Summary.UNITS))
    if unknown:
        raise ParameterError(f"metric {unknown[0]!r} is not a summary field; one of {', '.join(Summary.UNITS)}")
    return metrics


def _run_packed(packed: PackedCases, rows: np.ndarray, road, duration: float, solver, measure_from: float = 0.0):
    """The summary columns of the packed ``rows`` whose step is stable, and those rows; raises
    where :func:`smoothride.simulation.simulate_batch` would."""
    from smoothride.kernel.batch import integrate_batch
    from smoothride.solvers.packing import rest_state

    rows, dts, n_steps = _stable_steps(packed, rows, duration, solver)
    if not rows.size:
        return {}, rows
    s0 = np.tile(rest_state(), (rows.size, 1))
    met = integrate_batch(s0, packed.params[rows], packed.road_times, packed.road_heights, 0.0, dts, n_steps,
                          WK.step_filters(dts), measure_from)
    return _summary_columns(met, road, packed.valve_travel[rows]), rows


def _stable_steps(packed: PackedCases, rows: np.ndarray, duration: float, solver):
    """The ``rows`` whose step is stable (the others are refused by the step rule, case by case,
    which says why), with their steps [s] and step counts."""
    from smoothride.solvers.modes import row_steps
    from smoothride.solvers.steps import step_counts

    dts, stable = row_steps(packed.params[rows], None if solver is None else solver.dt)
    rows, dts = rows[stable], dts[stable]
    return rows, dts, step_counts(duration, dts)


def _summary_columns(met: np.ndarray, road, valve_travel: np.ndarray) -> dict[str, np.ndarray]:
    """The summary columns of metrics rows ``met`` on ``road`` (``liftoff`` as 0.0 or 1.0)."""
    values = Summary.columns_from_metrics(met, road.final_height, valve_travel)
    values["liftoff"] = values["liftoff"].astype(float)
    return values


def run_columns_together(jobs, *, valve_travel: str = "needed", design_step: float = INCH,
                         metrics=None) -> list[dict[str, np.ndarray]]:
    """:func:`run_columns` of several tables at once, in one batch-kernel call: ``jobs`` is a list of
    ``(car, table, road, duration, solver)``, the results are :func:`run_columns`' for each, to the bit.

    For few cases on each of many cars or roads (identification from a table of runs: a candidate
    or two on each of eight runs), one batch of all of them fills the kernel's lanes, where a batch
    per job would run each job's cases alone.  A job with a case the columns' screen holds back or
    the step rule refuses, a sampled road (a batch holds one), the jobs beyond
    :data:`CHUNK_CASES` cases in all, or a failing batch, go through :func:`run_columns` on their
    own, which says why case by case.

    Parameters
    ----------
    jobs : sequence of tuple
        ``(car, table, road, duration, solver)`` [a :class:`QuarterCar`, parameter columns in SI,
        a road, s, an RK4 or None], each as :func:`run_columns` takes them.
    valve_travel : {"needed", "fixed"}
        How the valve's travel follows its frequency (as a study's ``base.valve_travel``).
    design_step : float
        s_t of ``valve_travel = "needed"`` [m].
    metrics : sequence of str or None
        The :class:`~smoothride.response.Summary` fields to return; ``None``: all.

    Returns
    -------
    list of dict of str to ndarray
        :func:`run_columns`' result for each job [each metric in its unit in ``Summary.UNITS``].
    """
    from smoothride.kernel.batch import integrate_batch
    from smoothride.roads import SampledProfile
    from smoothride.simulation import _check_run
    from smoothride.solvers.notice import announce_compiling
    from smoothride.solvers.packing import rest_state

    metrics = _metric_names(metrics)
    options = {"valve_travel": valve_travel, "design_step": design_step, "metrics": metrics}
    results: list = [None] * len(jobs)
    together = []  # (job index, packed rows, their steps and step counts)
    cases = 0
    for j, (car, table, road, duration, solver) in enumerate(jobs):
        columns = parameter_columns(table)
        size = next(iter(columns.values())).size if columns else 0
        if isinstance(road, SampledProfile) or len(jobs) < 2 or not size or cases + size > CHUNK_CASES:
            continue
        simulated = _check_run(road, duration)
        try:  # a job whose cases are not all fit to run together goes alone (run_columns says why)
            with np.errstate(over="raise"):
                packed = pack_columns(car, table, road, valve_travel=valve_travel, design_step=design_step)
                if not packed.valid.all():
                    continue
                rows, dts, n_steps = _stable_steps(packed, np.arange(size), simulated, solver)
        except Exception:  # noqa: BLE001 - e.g. rates or step counts that overflow: run_columns' cases
            continue
        if rows.size == size:
            together.append((j, packed, dts, n_steps))
            cases += size
    if together:
        announce_compiling()
        try:
            with np.errstate(over="raise"):  # an overflow is an error, as in run_columns
                dts = np.concatenate([d for _, _, d, _ in together])
                met = integrate_batch(np.tile(rest_state(), (sum(p.params.shape[0] for _, p, _, _ in together), 1)),
                                      np.vstack([p.params for _, p, _, _ in together]), together[0][1].road_times,
                                      together[0][1].road_heights, 0.0, dts,
                                      np.concatenate([n for _, _, _, n in together]), WK.step_filters(dts))
                first = 0
                for j, packed, _, _ in together:
                    n = packed.params.shape[0]
                    values = _summary_columns(met[first:first + n], jobs[j][2], packed.valve_travel)
                    first += n
                    results[j] = _as_run_columns(values, metrics, jobs[j][1])
        except Exception:  # noqa: BLE001 - those jobs go on their own, as run_columns runs them
            for j, *_ in together:
                results[j] = None
    for j, (car, table, road, duration, solver) in enumerate(jobs):
        if results[j] is None:
            results[j] = run_columns(car, table, road, duration, solver=solver, **options)
    return results


def _diverged(values: dict) -> np.ndarray:
    """Which cases of the summary columns ``values`` are ``diverged`` (a non-finite response)."""
    return ~np.all([np.isfinite(values[f]) for f in _DIVERGED_FIELDS], axis=0)


def _as_run_columns(values: dict, metrics: tuple[str, ...], table) -> dict[str, np.ndarray]:
    """The summary columns ``values`` of every case of ``table`` as :func:`run_columns` returns them:
    with ``status`` (``ok``, ``diverged``) and ``message``."""
    names = tuple(parameter_columns(table))
    n = next(iter(values.values())).size
    status = np.full(n, "ok", dtype=object)
    message = np.full(n, "", dtype=object)
    for i in np.flatnonzero(_diverged(values)):
        status[i] = "diverged"
        message[i] = f"{_case(names, [np.asarray(table[k])[i] for k in names])}: non-finite response"
    return {m: values[m] for m in metrics} | {"status": status, "message": message}


def _one_by_one(car, names, rows, at, road, duration, solver, options, outputs) -> None:
    """Cases ``rows`` (written at ``at`` of ``outputs``) made by :func:`apply` and run through
    :func:`smoothride.simulation.simulate_batch`, exactly as a study ran every case before columns."""
    out, status, message = outputs
    cars, made = [], []
    for i, row in zip(at, rows):
        try:
            with np.errstate(over="raise"):
                cars.append(_apply(car, names, row, *options))
            made.append((i, row))
        except (ParameterError, ValueError) as exc:
            status[i], message[i] = "invalid", str(exc)
        except ArithmeticError as exc:  # an overflow sizing the case (1e308 somewhere)
            status[i], message[i] = "failed", f"{_case(names, row)}: {_reason(exc)}"
    for (i, row), s in zip(made, run_cars(cars, road, duration, solver)):
        if isinstance(s, Exception):
            status[i], message[i] = "failed", f"{_case(names, row)}: {_reason(s)}"
            continue
        for m in out:
            out[m][i] = float(getattr(s, m))
        if not all(math.isfinite(getattr(s, f)) for f in _DIVERGED_FIELDS):
            status[i], message[i] = "diverged", f"{_case(names, row)}: non-finite response"


def run_cars(cars, road, duration: float, solver=None) -> list:
    """Summaries of ``cars``; if the batch fails, case by case, failures as exceptions.

    One case never sinks the others; a floating-point overflow outside the kernel is an error
    here, not a warning and a result computed from infinities.

    Parameters
    ----------
    cars : list of QuarterCar
        The cases.
    road : road input
        What every wheel meets.
    duration : float
        Simulated time [s].
    solver : RK4 or None
        As for :func:`smoothride.simulation.simulate_batch`.

    Returns
    -------
    list of Summary or Exception
        One per car, in order.
    """
    from smoothride.simulation import simulate_batch

    if not cars:
        return []
    try:
        with np.errstate(over="raise"):
            return simulate_batch(cars, road, duration, solver)
    except Exception:  # noqa: BLE001 - whichever case caused it is found, and kept, below
        out: list[Summary | Exception] = []
        for car in cars:
            try:
                with np.errstate(over="raise"):
                    out.extend(simulate_batch([car], road, duration, solver))
            except Exception as exc:  # noqa: BLE001 - recorded as the case's status and message
                out.append(exc)
        return out


def _reason(exc: BaseException) -> str:
    """An exception as a message: ours as they are, others with their type."""
    from smoothride.errors import SmoothrideError

    if isinstance(exc, SmoothrideError):
        return str(exc)
    text = exc.args[-1] if isinstance(exc, OSError | ArithmeticError) and exc.args else exc
    return f"{type(exc).__name__}: {text}"


def _case(names, row) -> str:
    """The varied parameters of one case with their SI units, for a message."""
    return ", ".join(f"{n} = {float(v):g} {COLUMN_PARAMETERS[n]}".replace(" dimensionless", "")
                     for n, v in zip(names, row))
