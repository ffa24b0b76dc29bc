"""A study's base car and road, and one chunk of its cases run (:mod:`smoothride.batch`)."""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from smoothride.batch import _case, _reason, run_columns
from smoothride.errors import ConfigError
from smoothride.parameters import apply, sizing_options
from smoothride.roads.registry import input_road
from smoothride.vehicles import QuarterCar

__all__ = ["apply", "base_car", "check", "columns", "compute_chunk", "job", "road"]


def base_car(raw: dict) -> QuarterCar:
    """The study's base vehicle: a thesis preset or a car from a TOML config.

    Parameters
    ----------
    raw : dict
        The study's tables as read from TOML; its ``[base]`` table is read here (default: preset 1).

    Returns
    -------
    QuarterCar
        The car every case starts from.

    Raises
    ------
    ConfigError
        If ``[base]`` has an unknown key or preset, or its car file lacks the vehicle or the damper.
    """
    from smoothride.thesis import presets

    base = raw.get("base", {"preset": 1})
    unknown = sorted(set(base) - {"preset", "config", "damper", "valve_travel", "design_step"})
    if unknown:
        raise ConfigError(f"base: unknown key {unknown[0]!r}")
    if "config" in base:
        from smoothride.config import load_config, vehicle_from_table

        vehicle, dampers = load_config(base["config"])
        name = base.get("damper", next(iter(dampers), None))
        if vehicle is None or name not in dampers:
            raise ConfigError(f"base.config {base['config']}: needs a [vehicle] table and the damper {name!r}")
        return vehicle_from_table(vehicle, dampers[name])
    preset = base.get("preset", 1)
    if preset not in (1, 2, 3):
        raise ConfigError(f"base.preset = {preset!r} must be 1, 2 or 3 (the thesis's shocks)")
    return presets.thesis_car(preset)


def road(raw: dict):
    """The study's input (step, ramp, sine or bump, values with units; :data:`smoothride.roads.registry.INPUTS`).

    Parameters
    ----------
    raw : dict
        The study's tables as read from TOML; its ``[input]`` table is read here (default: a 1 in step).

    Returns
    -------
    Step, Ramp, Sine or SquareBump
        The road every case runs on.
    """
    table = dict(raw.get("input", {"type": "step", "height": "1 in"}))
    return input_road(table.pop("type", "step"), table)


def _comfort(car, the_road, study, metric_values, i) -> None:
    """The ``comfort.*`` metrics of one case, from its full time history."""
    from smoothride.comfort.ride import ride_metrics
    from smoothride.simulation import simulate

    r = ride_metrics(simulate(car, the_road, study.duration), car.static_tire_load)
    for m in study.comfort_metrics:
        metric_values[f"comfort.{m}"][i] = float(getattr(r, m))


def _optimise(study, car0, the_road, rows, status, options) -> dict:
    """Per case, the value of the optimised parameter that minimises the objective: a grid over
    the range, then a grid of as many points across the best point's bracket (every point of
    the chunk in one :func:`~smoothride.batch.run_columns` table)."""
    opt = study.optimisation
    best_x = np.full(len(rows), np.nan)
    best_f = np.full(len(rows), np.nan)
    todo = np.array([i for i in range(len(rows)) if status[i] == "ok"], dtype=int)
    lows, highs = np.full(len(rows), opt.low), np.full(len(rows), opt.high)
    for _ in range(2):
        if not todo.size:
            break
        grid = np.linspace(lows[todo], highs[todo], opt.points, axis=1)  # (cases, points)
        case = np.repeat(todo, opt.points)
        table = {name: rows[case, j] for j, name in enumerate(study.names)} | {opt.parameter: grid.ravel()}
        values = run_columns(car0, table, the_road, study.duration, valve_travel=options[0],
                             design_step=options[1], metrics=(opt.objective,))[opt.objective]
        for i, x, value in zip(case.tolist(), grid.ravel().tolist(), values.tolist()):
            if math.isfinite(value) and not value >= best_f[i]:
                best_f[i], best_x[i] = value, x
        step = (opt.high - opt.low) / (opt.points - 1)
        for i in todo:
            if math.isfinite(best_x[i]):
                lows[i], highs[i] = max(opt.low, best_x[i] - step), min(opt.high, best_x[i] + step)
    return {f"best.{opt.parameter}": best_x, f"best.{opt.objective}": best_f}


def columns(study) -> dict[str, str]:
    """The columns of a chunk (:func:`compute_chunk`), in order, with their SI units.

    Parameters
    ----------
    study : Study
        The study.

    Returns
    -------
    dict
        Column name -> unit (``""``: a count, a label or a ratio without unit).
    """
    from smoothride.comfort.ride import RideMetrics
    from smoothride.parameters import PARAMETERS
    from smoothride.response import Summary

    def unit(metric: str) -> str:
        if metric.startswith("comfort."):
            return RideMetrics.UNITS[metric.split(".", 1)[1]]
        return Summary.UNITS[metric]

    units = {"case": ""} | {n: PARAMETERS[n] for n in study.names}
    opt = study.optimisation
    if opt is not None:
        units |= {f"best.{opt.parameter}": PARAMETERS[opt.parameter],
                  f"best.{opt.objective}": unit(opt.objective)}
    units |= {m: unit(m) for m in study.metrics}
    units |= {"status": "", "message": ""}
    return {k: ("" if v == "dimensionless" else v) for k, v in units.items()}


def job(study) -> str:
    """The JSON text :func:`compute_chunk` rebuilds ``study`` from, in any process: the definition
    with its files' absolute paths, and the study's hash, which each process checks.

    Parameters
    ----------
    study : Study
        The study.

    Returns
    -------
    str
        JSON text.
    """
    import json

    return json.dumps({"definition": study.resolved, "digest": study.digest}, sort_keys=True)


@lru_cache(maxsize=4)
def _parsed(job_json: str):
    import json

    from smoothride.studies.spec import parse_study

    doc = json.loads(job_json)
    raw = doc.get("definition", doc)  # a bare definition is accepted too (no hash to check)
    study = parse_study(raw)
    if "digest" in doc and study.digest != doc["digest"]:
        changed = ", ".join(f"{key} ({path})" for key, path, _ in study.inputs) or "the package or its kernel"
        raise ConfigError(f"this process sees another study than the sweep started with: {changed} "
                          f"changed (or the process runs another smoothride); rerun the sweep into "
                          f"another out folder", parameter="out")
    return study, base_car(raw), road(raw), raw


def check(study) -> None:
    """Build the base car and the road of ``study`` once, so that a study that cannot run is refused
    before any case runs (and the study is cached for :func:`compute_chunk` in this process).

    Parameters
    ----------
    study : Study
        The study.

    Raises
    ------
    ConfigError
        If the base car's file cannot be read or its tables are invalid.
    ParameterError
        If the base car or the road has an invalid value.
    """
    _parsed(job(study))


def compute_chunk(raw_json: str, index: int):
    """Run chunk ``index`` of the study (given as JSON text, :func:`job`, so workers can rebuild it).

    Returns a ``pandas.DataFrame`` with the columns of :func:`columns`: ``case``, the varied
    parameters (SI), the kept metrics, ``status`` (``ok``; ``invalid``: the parameters were
    refused; ``failed``: the case's run raised, or overflowed; ``diverged``: non-finite results)
    and ``message`` (for the last two, naming the case's parameters).  Every case of the chunk
    appears exactly once: one case never sinks its chunk.

    Parameters
    ----------
    raw_json : str
        The study as :func:`job` writes it (a bare definition is accepted too, unchecked).
    index : int
        The chunk's number, from 0 (:attr:`~smoothride.studies.spec.Study.n_chunks`).

    Returns
    -------
    pandas.DataFrame
        One row per case of the chunk, the columns of :func:`columns` in their SI units.

    Raises
    ------
    ConfigError
        If this process rebuilds a study whose hash differs from the one in ``raw_json``.
    """
    import pandas as pd

    study, car0, the_road, raw = _parsed(raw_json)
    cases, rows = study.chunk(index)
    options = sizing_options(raw)
    table = {name: rows[:, j] for j, name in enumerate(study.names)}
    result = run_columns(car0, table, the_road, study.duration, valve_travel=options[0], design_step=options[1],
                         metrics=study.summary_metrics)
    status, message = result["status"].tolist(), result["message"].tolist()
    data = {"case": cases}
    for j, name in enumerate(study.names):
        data[name] = rows[:, j]
    metric_values = {m: result[m] if m in result else np.full(len(rows), np.nan) for m in study.metrics}
    if study.comfort_metrics:  # from each case's full time history: its car is made
        for i in range(len(rows)):
            if status[i] != "ok":
                continue
            try:
                with np.errstate(over="raise"):
                    _comfort(apply(car0, study.names, rows[i], raw), the_road, study, metric_values, i)
            except Exception as exc:  # noqa: BLE001 - recorded as the case's status and message
                status[i], message[i] = "failed", f"{_case(study.names, rows[i])}: {_reason(exc)}"
    if study.optimisation is not None:
        data.update(_optimise(study, car0, the_road, rows, status, options))
    data.update(metric_values)
    data["status"] = status
    data["message"] = message
    return pd.DataFrame(data)[list(columns(study))]
