"""``identify``: a measurement file, a car and the parameters to fit, in; the identification, out."""

from __future__ import annotations

from pathlib import Path

from smoothride.errors import ConfigError, ParameterError
from smoothride.identify.dyno import dyno_problem
from smoothride.identify.fitting import Identification, fit
from smoothride.identify.history import response_problem
from smoothride.identify.parameters import parse_fit
from smoothride.identify.records import DynoRecord, ResponseRecord, RunsTable, read_record
from smoothride.identify.runs import runs_problem


def record_car(config=None, damper: str | None = None):
    """The car a record is fitted on: ``damper`` of the TOML ``config``, or a thesis car.

    Parameters
    ----------
    config : path or None
        A car file (``[vehicle]`` and ``[dampers.NAME]``, :func:`smoothride.cars.cars_from_config`);
        ``None``: the thesis's medium car.
    damper : str or None
        The damper's name in the file (``shock #1``, ``1``, ... for the thesis's); default the
        first (without a file: shock #1, the inertial valve).

    Returns
    -------
    tuple
        ``(name, QuarterCar)``.

    Raises
    ------
    ConfigError
        When the file has no such damper.
    """
    from smoothride.cars import cars_from_config

    cars = cars_from_config(config)
    if damper is None:
        return next(iter(cars.items()))
    if damper in cars:
        return damper, cars[damper]
    if config is None and f"shock #{damper}" in cars:
        return f"shock #{damper}", cars[f"shock #{damper}"]
    where = config if config is not None else "the thesis car"
    raise ConfigError(f"damper {damper!r}: {where} has no such damper; one of {', '.join(cars)}", parameter="damper")


def _check_car(car) -> None:
    """Refuse a car that cannot be simulated (its natural frequencies overflow, ...), naming its parameters."""
    import numpy as np

    from smoothride.solvers import RK4

    try:
        with np.errstate(over="raise", invalid="raise"):
            RK4().step_for(car)
    except ArithmeticError as exc:
        raise ParameterError(f"the car cannot be simulated ({exc}): check its masses and rates") from None


def identify(record, config=None, damper: str | None = None, fit_names="valve.natural_frequency", bounds=None, *,
             global_points: int = 64, bootstrap: int = 30, seed: int = 0) -> Identification:
    """Fit the model's parameters ``fit_names`` to a measurement (``smoothride identify``).

    A response record is fitted by simulating the car over its road; a dyno record by the
    damper's force law; a table of runs by each run's summary values on the batch kernel (see
    :mod:`smoothride.identify.records` for the files, :mod:`smoothride.identify.fitting` for the
    method).

    Parameters
    ----------
    record : str, Path, ResponseRecord, DynoRecord or RunsTable
        The measurement, or its CSV file.
    config : path or None
        The car file; ``None``: the thesis's medium car.
    damper : str or None
        The damper's name in ``config`` (see :func:`record_car`).
    fit_names : str or sequence of str
        Parameters to fit: a comma list or names of
        :data:`~smoothride.identify.parameters.FITTABLE`.
    bounds : dict or None
        Name -> (low, high) [SI] (:func:`~smoothride.identify.parameters.parse_bounds`).
    global_points : int
        Quasi-random points of the global start.
    bootstrap : int
        Replicates of the residual bootstrap.
    seed : int
        Seed of the global start and the bootstrap.

    Returns
    -------
    Identification
        The estimates with their intervals, the fit and its warnings; the record's notes among
        the warnings.
    """
    names = parse_fit(fit_names) if isinstance(fit_names, str) else parse_fit(",".join(fit_names))
    if isinstance(record, (str, Path)):
        record = read_record(record)
    _, car = record_car(config, damper)
    _check_car(car)
    where = getattr(record, "path", "record")
    try:
        if isinstance(record, ResponseRecord):
            problem = response_problem(record, car, names, bounds)
        elif isinstance(record, DynoRecord):
            problem = dyno_problem(record, car, names, bounds)
        elif isinstance(record, RunsTable):
            problem = runs_problem(car, record.runs, names, bounds)
        else:
            raise ParameterError(f"record must be a CSV file or a record of smoothride.identify, got "
                                 f"{type(record).__name__}")
    except ParameterError as exc:
        if isinstance(exc, ConfigError):
            raise
        raise ParameterError(f"{where}: {exc}", parameter=exc.parameters) from None
    result = fit(problem, global_points=global_points, bootstrap=bootstrap, seed=seed)
    result.warnings[:0] = list(record.notes)
    return result
