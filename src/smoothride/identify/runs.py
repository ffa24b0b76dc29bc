"""A table of runs as an identification problem: summary values (overshoot, peak acceleration,
peak jerk, ...) of many runs, every candidate's runs integrated together on the batch kernel as
columns (:func:`smoothride.batch.run_columns_together`: every fittable parameter is a
column, the candidates need no car each, and one batch holds all the runs)."""

from __future__ import annotations

import numpy as np

from smoothride.batch import run_columns_together
from smoothride.errors import ParameterError
from smoothride.identify._model import Steps
from smoothride.identify.fitting import Channel, Problem
from smoothride.identify.parameters import base_value, make_parameters
from smoothride.response import Summary

#: the Jacobian's step (normalised coordinate) [-]: peaks are sampled at the time steps and jitter
#: with them as a parameter moves, so the Jacobian is a secant across 1 % of the box
SECANT_STEP = 1e-2
#: the smallest scale of a residual per unit: a 0 % overshoot is compared in points of 1 %
_FLOOR = {"%": 1.0}


def runs_problem(cars, runs, names, bounds=None) -> Problem:
    """The problem of fitting ``names`` to the measured summaries of ``runs``.

    Each residual is (simulated - measured) / |measured| (relative; a percentage at least 1
    point), column by column; run ``i`` is simulated on ``cars[i]`` (or every run on one car).

    Parameters
    ----------
    cars : QuarterCar or sequence of QuarterCar
        One car for every run, or one car per run (e.g. a rig whose oil differs from run to run),
        with the parameters' starting values.
    runs : sequence of Run
        The measured runs (:class:`~smoothride.identify.records.Run`).
    names : sequence of str
        Parameters to fit, set on every run's car.
    bounds : dict or None
        Name -> (low, high) [SI].

    Returns
    -------
    Problem
        Ready for :func:`~smoothride.identify.fitting.fit`; one channel per measured column, its
        axis the run's number (1, 2, ...).
    """
    names = tuple(names)
    runs = list(runs)
    cars = list(cars) if isinstance(cars, (list, tuple)) else [cars] * len(runs)
    if len(cars) != len(runs) or not runs:
        raise ParameterError(f"runs_problem needs one car per run ({len(cars)} cars, {len(runs)} runs)")
    parameters = make_parameters(cars[0], names, bounds)
    steps: dict[int, Steps] = {}
    for c in cars:
        steps.setdefault(id(c), Steps(c, parameters))
    columns = [k for k in Summary.UNITS if any(k in r.measured for r in runs)]
    # value k of the m: (column, run)
    where = [(col, i) for col in columns for i, r in enumerate(runs) if col in r.measured]
    measured = np.array([runs[i].measured[col] for col, i in where])
    scale = np.array([max(abs(v), _FLOOR.get(Summary.UNITS[col], 1e-12)) for v, (col, _) in zip(measured, where)])
    positions = {i: [(k, col) for k, (col, j) in enumerate(where) if j == i] for i in range(len(runs))}

    def predict(X):
        X = np.atleast_2d(X)
        out = np.full((len(X), measured.size), np.nan)
        # the candidates as columns, no car each, every run's in one batch (refused ones: NaN)
        table = {n: X[:, j] for j, n in enumerate(names)}
        jobs = [(cars[i], table, run.road(), run.duration, steps[id(cars[i])].solver()) for i, run in enumerate(runs)]
        for i, result in enumerate(run_columns_together(jobs, valve_travel="fixed", metrics=columns)):
            ran = np.isin(result["status"], ("ok", "diverged"))
            for k, col in positions[i]:
                out[ran, k] = result[col][ran]
        return out

    start = np.array([base_value(cars[0], n) for n in names], dtype=float)
    channels = tuple(Channel(col, Summary.UNITS[col], np.array([i + 1.0 for c, i in where if c == col]), "run [-]")
                     for col in columns)
    sizes = tuple(sum(1 for c, _ in where if c == col) for col in columns)
    def prepare(x):
        for s in steps.values():
            s.fix(x)

    return Problem(parameters, predict, measured, scale, channels, sizes, start, prepare, diff_step=SECANT_STEP)

