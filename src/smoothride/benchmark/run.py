"""The benchmark from end to end: the reference on every road, one tuning job per concept (in
process or on an executor), the fronts, the matched table, the switching jerk and the verdict.

:func:`run_benchmark` returns one plain document (the ``--json`` output, the report's input).
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path

from smoothride.benchmark.concepts import CONCEPT_NAMES, SEMI_ACTIVE
from smoothride.benchmark.measures import Measures
from smoothride.benchmark.roads import KM_H, RoadCase, road_cases
from smoothride.benchmark.tuning import (
    ConceptTuning,
    TuningJob,
    TuningSettings,
    evaluate,
    tune_concept,
    with_lift,
)
from smoothride.benchmark.verdict import matched_table, verdict
from smoothride.errors import ParameterError
from smoothride.parallel import Executor, InProcess
from smoothride.resources import cpu_model
from smoothride.vehicles import QuarterCar

#: the road whose matched point is each concept's ``tuned_parameters``
DESIGN_ROAD = "iso8608:C"
DESIGN_SPEED_KM_H = 80.0
#: the names :func:`benchmark_car` gives the shipped cars (a car file's name is its path)
THESIS_CAR_NAME = "the thesis's medium car (Chapter II), reference shock #3"
MODERN_CAR_NAME = "the modern car (MATLAB's active-suspension example)"
#: the fields of a front point in ``--json`` (issue 17), then the others
POINT_FIELDS = ("comfort_weighted_rms", "vibration_dose_value", "rms_jerk", "tire_load_ratio", "peak_travel")


@dataclass(frozen=True)
class BenchmarkSettings:
    """The roads and the tuning effort of a benchmark.

    Attributes
    ----------
    roads : tuple of RoadCase
        Every road and speed.
    tuning : TuningSettings
        Sweep size, candidates, travel limit.
    label : str
        ``full``, ``quick`` or a name of one's own, for the report.
    """

    roads: tuple[RoadCase, ...]
    tuning: TuningSettings = field(default_factory=TuningSettings)
    label: str = "custom"


def full_settings(seeds: int = 5) -> BenchmarkSettings:
    """The full benchmark: ISO 8608 A-E at 30, 80 and 130 km/h over ``seeds`` seeds, the edge, the
    pothole and the washboard; 32-128 sweep points per concept, 10 candidates per road.

    Parameters
    ----------
    seeds : int
        Seeds of every random road (>= 1; the issue asks for at least 5).

    Returns
    -------
    BenchmarkSettings
        The settings.
    """
    return BenchmarkSettings(road_cases(seeds=_seeds(seeds)), TuningSettings(), "full")


def quick_settings(seeds: int = 2) -> BenchmarkSettings:
    """The quick benchmark: every concept, on ISO 8608 C at 80 km/h (``seeds`` seeds, 4 s), the edge and
    the pothole; 8-16 sweep points per concept, 4 candidates per road.

    Parameters
    ----------
    seeds : int
        Seeds of the random road.

    Returns
    -------
    BenchmarkSettings
        The settings.
    """
    roads = road_cases(classes=("C",), speeds_km_h=(DESIGN_SPEED_KM_H,), seeds=_seeds(seeds), random_duration=4.0,
                       washboard=False)
    return BenchmarkSettings(roads, TuningSettings(base_exponent=3, max_exponent=4, candidates=4), "quick")


def road_keys() -> tuple[str, ...]:
    """The keys of the full benchmark's road cases (``iso8608:C@80km/h``, ``pothole@32km/h``, ...).

    Returns
    -------
    tuple of str
        In the benchmark's order.
    """
    return tuple(rc.key for rc in road_cases(seeds=(0,)))


def only_roads(settings: BenchmarkSettings, keys) -> BenchmarkSettings:
    """``settings`` on those of its road cases whose keys are in ``keys``, in the settings' order.

    Parameters
    ----------
    settings : BenchmarkSettings
        The benchmark.
    keys : iterable of str
        Road-case keys (:func:`road_keys`).

    Returns
    -------
    BenchmarkSettings
        The same settings on those roads.

    Raises
    ------
    ParameterError
        Naming a key the settings have no road case for, and the keys they have.
    """
    wanted = [k.strip() for k in keys if k.strip()]
    have = [rc.key for rc in settings.roads]
    unknown = [k for k in wanted if k not in have]
    if not wanted or unknown:
        raise ParameterError(f"only = {','.join(wanted) or '(nothing)'!r}: the {settings.label} benchmark has no "
                             f"road case {unknown[0] if unknown else '(none given)'!r}; one of {', '.join(have)}",
                             parameter="only")
    return replace(settings, roads=tuple(rc for rc in settings.roads if rc.key in wanted))


def _seeds(n) -> tuple[int, ...]:
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ParameterError(f"seeds = {n!r} must be a whole number >= 1")
    return tuple(range(n))


def modern_car_path() -> Path:
    """The modern car shipped with the package (MATLAB's "Robust Control of Active Suspension"
    example: body 300 kg, wheel 60 kg, spring 16,000 N/m, tyre 190,000 N/m, damper 1,000 N s/m).

    Returns
    -------
    Path
        Its TOML file.
    """
    return Path(str(resources.files("smoothride.benchmark") / "data" / "modern_car.toml"))


def benchmark_car(source: str | os.PathLike | None = None) -> tuple[QuarterCar, str]:
    """The car to benchmark and its name: ``None`` or ``"thesis"`` the thesis's medium car with the
    conventional shock #3 as reference (the damper the thesis's valve is designed against),
    ``"modern"`` the shipped modern car, else a car TOML (its ``[vehicle]``, and its first damper as
    the reference; without one, a linear damper of 30 % of the body's critical damping).

    Parameters
    ----------
    source : str, path or None
        As above.

    Returns
    -------
    car : QuarterCar
        The car with its reference damper, the tyre free to leave the road.
    name : str
        Where it comes from.
    """
    from smoothride.benchmark.concepts import critical_damping
    from smoothride.config import load_config, vehicle_from_table
    from smoothride.dampers import LinearDamper
    from smoothride.thesis.presets import thesis_car

    if source is None or str(source) == "thesis":
        return with_lift(thesis_car(3)), THESIS_CAR_NAME
    path = modern_car_path() if str(source) == "modern" else Path(source)
    table, dampers = load_config(path)
    base = thesis_car(3)
    damper = next(iter(dampers.values()), None)
    car = base if table is None else vehicle_from_table(table, base.damper, "vehicle")
    if damper is None:
        damper = LinearDamper(0.3 * critical_damping(car))
    name = MODERN_CAR_NAME if str(source) == "modern" else str(path)
    return with_lift(car.with_damper(damper)), name


def document_car(table: dict) -> QuarterCar:
    """The car a benchmark document ran on, from its ``car`` table: the shipped car its name names
    (``thesis``, ``modern``, or the names :func:`benchmark_car` gives them), else the car file at the
    path it names, checked against the table's masses, rates and static tyre load.

    Parameters
    ----------
    table : dict
        The document's ``car`` (``name``, ``sprung_mass`` [kg], ``unsprung_mass`` [kg],
        ``suspension_rate`` [N/m], ``tire_rate`` [N/m], ``static_tire_load`` [N]).

    Returns
    -------
    QuarterCar
        The car with its reference damper, as :func:`benchmark_car` builds it.

    Raises
    ------
    ConfigError
        When the car file cannot be read, or its car is not the one of the table.
    """
    from smoothride.errors import ConfigError

    name = str(table.get("name") or "thesis")
    source = {THESIS_CAR_NAME: "thesis", MODERN_CAR_NAME: "modern"}.get(name, name)
    try:
        car, _ = benchmark_car(source)
    except ConfigError as exc:
        raise ConfigError(f"benchmark car {name!r}: {exc} (the time responses need the car file the benchmark "
                          f"ran on)") from None
    for key in ("sprung_mass", "unsprung_mass", "suspension_rate", "tire_rate", "static_tire_load"):
        if key in table and not math.isclose(float(table[key]), getattr(car, key), rel_tol=1e-9):
            raise ConfigError(f"benchmark car {name!r}: car.{key} = {table[key]!r} but the car file gives "
                              f"{getattr(car, key)!r}: it is not the car the benchmark ran on")
    return car


def run_benchmark(car: QuarterCar, settings: BenchmarkSettings, car_name: str = "",
                  executor: Executor | None = None, progress: Callable[[str], None] | None = None) -> dict:
    """Tune every concept for ``car`` on every road of ``settings`` and judge the thesis's claim.

    Parameters
    ----------
    car : QuarterCar
        The car; its damper is the reference (the matched table's limits and the travel limit).
    settings : BenchmarkSettings
        Roads and tuning effort.
    car_name : str
        Where the car comes from, for the report.
    executor : Executor or None
        Where the per-concept tuning jobs run (:mod:`smoothride.parallel`); ``None`` here.
    progress : callable or None
        Called with a line of text as each stage ends.

    Returns
    -------
    dict
        ``car``, ``settings``, ``reference`` (per road), ``concepts`` (name, type, tuned_parameters),
        ``fronts``, ``candidates`` (every point kept), ``matched``,
        ``switching_jerk``, ``verdict``, ``units``, ``timing``.
    """
    say = progress or (lambda line: None)
    t0 = time.perf_counter()
    reference = {rc.key: evaluate(car, rc) for rc in settings.roads}
    limits = tuple(settings.tuning.travel_limit_ratio * reference[rc.key][0].peak_travel for rc in settings.roads)
    tire_loads = tuple(reference[rc.key][0].tire_load_ratio for rc in settings.roads)
    say(f"reference damper on {len(settings.roads)} road cases in {time.perf_counter() - t0:.1f} s")
    jobs = [TuningJob(car, name, settings.roads, limits, settings.tuning, tire_loads) for name in CONCEPT_NAMES]
    t1 = time.perf_counter()
    done = {}
    for i, tuning in (executor or InProcess()).map(tune_concept, jobs, retries=1):
        done[i] = tuning
        say(f"{tuning.concept} tuned in {sum(tuning.seconds.values()):.1f} s")
    tunings = [done[i] for i in range(len(jobs))]
    t2 = time.perf_counter()
    doc = document(car, car_name, settings, reference, tunings)
    doc["timing"] = {"reference_s": t1 - t0, "tuning_s": t2 - t1, "total_s": time.perf_counter() - t0,
                     "per_concept_s": {t.concept: t.seconds for t in tunings},
                     "cpu": cpu_model(), "cores": os.cpu_count()}
    return doc


def _road_row(rc: RoadCase, limit: float) -> dict:
    return {"key": rc.key, "road": rc.name, "spec": rc.road.spec, "speed_m_s": rc.speed, "speed_km_h": rc.speed / KM_H,
            "duration_s": rc.duration, "seeds": list(rc.seeds), "comfort": rc.comfort, "travel_limit": limit}


def document(car: QuarterCar, car_name: str, settings: BenchmarkSettings, reference: dict,
             tunings: list[ConceptTuning]) -> dict:
    """The benchmark's document from the reference runs and the concepts' tunings.

    Parameters
    ----------
    car : QuarterCar
        The car (with its reference damper).
    car_name : str
        Where it comes from.
    settings : BenchmarkSettings
        Roads and effort.
    reference : dict
        ``{road key: (mean, spread)}`` of the reference damper's :class:`Measures`.
    tunings : list of ConceptTuning
        One per concept.

    Returns
    -------
    dict
        See :func:`run_benchmark`.
    """
    roads = [_road_row(rc, t.travel_limit) for rc, t in zip(settings.roads, tunings[0].roads)]
    by_key = {r["key"]: r for r in roads}
    refs = {key: {**m.as_dict(), "spread": s.as_dict()} for key, (m, s) in reference.items()}
    candidates = {t.concept: {r.road: [p.as_dict() for p in r.candidates] for r in t.roads} for t in tunings}
    fronts = []
    for t in tunings:
        for r in t.roads:
            road = by_key[r.road]
            fronts.append({"road": road["road"], "speed_m_s": road["speed_m_s"], "key": r.road, "concept": t.concept,
                           "travel_limit": r.travel_limit, "points": [p.as_dict() for p in r.front_points()]})
    matched = matched_table(roads, candidates, refs)
    return {
        "car": {"name": car_name, **{k: getattr(car, k) for k in ("sprung_mass", "unsprung_mass", "suspension_rate",
                                                                     "tire_rate", "static_tire_load")},
                "reference_damper": type(car.damper).__name__, "tire_can_lift": car.tire_can_lift},
        "settings": {"label": settings.label, "roads": roads, "sobol_seed": settings.tuning.sobol_seed,
                     "candidates": settings.tuning.candidates,
                     "travel_limit_ratio": settings.tuning.travel_limit_ratio},
        "reference": refs,
        "concepts": [{"name": t.concept, "type": t.damper_type, "parameter_units": t.parameter_units,
                      "sweep_points": t.sweep_points, "tuned_parameters": _tuned(t, matched)} for t in tunings],
        "fronts": fronts,
        "candidates": candidates,
        "matched": matched,
        "switching_jerk": switching_jerk(matched, refs),
        "verdict": verdict(matched, [t.concept for t in tunings]),
        "units": dict(Measures.UNITS),
    }


def _tuned(t: ConceptTuning, matched: list[dict]) -> dict | None:
    """The concept's matched point on the design road (ISO 8608 C, 80 km/h), else on the first road
    it has one; failing that, its front's point of least tyre load on the first road with a front."""
    rows = [m for m in matched if m["concept"] == t.concept and m["point"] is not None]
    design = [m for m in rows if m["road"] == DESIGN_ROAD and math.isclose(m["speed_m_s"], DESIGN_SPEED_KM_H * KM_H)]
    for m in design + rows:
        return {"road": m["key"], "basis": "matched", **m["point"]["parameters"]}
    for r in t.roads:
        if r.front:
            return {"road": r.road, "basis": "least tyre load on the front", **r.candidates[r.front[0]].parameters}
    return None


def switching_jerk(matched: list[dict], references: dict) -> list[dict]:
    """The switching jerk of the semi-active laws (and, beside them, the valves) at their matched points:
    the largest step-to-step jump of body jerk, the peak and r.m.s. jerk, against the reference's.

    Parameters
    ----------
    matched : list of dict
        :func:`~smoothride.benchmark.verdict.matched_table` rows.
    references : dict
        The reference's measures per road key.

    Returns
    -------
    list of dict
        ``road``, ``speed_m_s``, ``concept``, ``jerk_jump``, ``peak_jerk``, ``rms_jerk`` [m/s^3] and
        the reference's ``reference_jerk_jump``, ``reference_peak_jerk`` [m/s^3].
    """
    rows = []
    for m in matched:
        if m["concept"] not in SEMI_ACTIVE + ("inertial_valve", "inertial_valve_double") or m["point"] is None:
            continue
        ref = references[m["key"]]
        p = m["point"]
        rows.append({"road": m["road"], "speed_m_s": m["speed_m_s"], "key": m["key"], "concept": m["concept"],
                     "jerk_jump": p["jerk_jump"], "peak_jerk": p["peak_jerk"], "rms_jerk": p["rms_jerk"],
                     "reference_jerk_jump": ref["jerk_jump"], "reference_peak_jerk": ref["peak_jerk"]})
    return rows


def json_document(doc: dict) -> dict:
    """The ``--json`` view of ``doc``: ``car``, ``concepts``, ``fronts`` (each point's issue-17 fields
    first), ``matched``, ``verdict``, with ``reference``, ``switching_jerk``, ``settings``,
    ``units`` and ``timing`` beside them.

    Parameters
    ----------
    doc : dict
        :func:`run_benchmark`'s document.

    Returns
    -------
    dict
        The document without the candidates (they are in the report's benchmark.json).
    """
    def point(p):
        return {**{f: p[f] for f in POINT_FIELDS}, **{k: v for k, v in p.items() if k not in POINT_FIELDS}}

    fronts = [{**f, "points": [point(p) for p in f["points"]]} for f in doc["fronts"]]
    keep = ("car", "concepts", "matched", "verdict", "reference", "switching_jerk", "settings", "units", "timing")
    return {**{k: doc[k] for k in keep if k in doc}, "fronts": fronts}
