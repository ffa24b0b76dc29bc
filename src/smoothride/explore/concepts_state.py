"""The Concepts view's state, in plain Python (no Panel): the damper-concepts benchmark computed here with
progress (:func:`compute_benchmark`), and a point picked on a concept's Pareto front simulated again on its
road beside the reference damper (:func:`concept_run`), with the benchmark's measures (a_w [m/s^2], VDV
[m/s^1.75], tyre-load ratio [-], travel [m]).

The benchmark's document is read by :mod:`smoothride.explore.benchmark_reader`; the benchmark itself is
imported when the view first needs it.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING

from smoothride.errors import ParameterError
from smoothride.explore.benchmark_reader import BenchmarkResults
from smoothride.explore.response_state import PLOTTED
from smoothride.response import TimeResponse
from smoothride.simulation import simulate

if TYPE_CHECKING:  # the benchmark is imported when the Concepts view first needs it
    from smoothride.benchmark.measures import Measures

#: the signals of a tuned concept's time response, with their axis labels
CONCEPT_SIGNALS = {name: PLOTTED[name] for name in ("body_acceleration", "body_jerk", "suspension_travel")}


@dataclass(frozen=True)
class ConceptRun:
    """A tuned concept re-simulated on its road, beside the reference damper.

    Attributes
    ----------
    concept : str
        The concept's name.
    key : str
        The road key.
    seed : int
        The road's seed.
    response : Response
        The tuned concept's run.
    reference : Response
        The reference damper's run on the same road.
    measures : Measures
        The benchmark's measures of this run (:func:`smoothride.benchmark.measures.run_measures`).
    """

    concept: str
    key: str
    seed: int
    response: TimeResponse
    reference: TimeResponse
    measures: Measures


def concept_run(results: BenchmarkResults, key: str, concept: str, index: int, seed: int | None = None) -> ConceptRun:
    """Re-simulate front point ``index`` of ``concept`` on road ``key``, through the benchmark's own functions:
    the concept's damper from its parameters (:func:`smoothride.benchmark.tuning.concept_of`), the road from
    its spec (read as ``--road`` reads it, :func:`smoothride.commands._roads.parse_road`), speed, duration and
    seed (:class:`smoothride.benchmark.roads.RoadCase`) and
    :func:`smoothride.simulation.simulate`, as the benchmark ran it.

    Parameters
    ----------
    results : BenchmarkResults
        The benchmark.
    key : str
        The road key.
    concept : str
        The concept's name.
    index : int
        The point's index on the concept's front.
    seed : int or None
        One of the road's seeds; ``None``: its first.

    Returns
    -------
    ConceptRun
        The run, the reference's and the measures (on a road of one seed they equal the point's).

    Raises
    ------
    ParameterError
        For a seed the road does not have, or a point that makes no damper.
    ConfigError
        When the benchmark's car cannot be rebuilt.
    """
    from smoothride.benchmark.measures import run_measures
    from smoothride.benchmark.roads import RoadCase
    from smoothride.benchmark.tuning import concept_of
    from smoothride.commands._roads import parse_road

    point = results.point(key, concept, index)
    row = results.road(key)
    seeds = tuple(int(s) for s in row.get("seeds", [0]))
    seed = seeds[0] if seed is None else int(seed)
    if seed not in seeds:
        raise ParameterError(f"seed = {seed} must be one of the road's seeds ({', '.join(map(str, seeds))})")
    case = RoadCase(row["road"], parse_road(row["spec"]), float(row["speed_m_s"]), float(row["duration_s"]),
                    seeds, row.get("comfort", "comfort_weighted_rms"))
    car = results.vehicle()
    tuned = car.with_damper(concept_of(car, concept).build(point["parameters"]))
    road = case.profile(seed)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        response = simulate(tuned, road, case.duration, label=concept)
        reference = simulate(car, road, case.duration, label="reference")
    return ConceptRun(concept, key, seed, response, reference, run_measures(response, tuned))


def concept_names() -> tuple[str, ...]:
    """The benchmark's damper concepts, in its tables' order (:data:`smoothride.benchmark.concepts.CONCEPT_NAMES`).

    Returns
    -------
    tuple of str
        The names.
    """
    from smoothride.benchmark.concepts import CONCEPT_NAMES

    return CONCEPT_NAMES


def benchmark_stages() -> int:
    """How many progress lines :func:`smoothride.benchmark.run_benchmark` prints in process: one for the
    reference damper's runs, one per concept tuned.

    Returns
    -------
    int
        1 + the number of concepts.
    """
    return 1 + len(concept_names())


def compute_benchmark(vehicle=None, settings=None, progress=None) -> BenchmarkResults:
    """Run the damper-concepts benchmark here (``smoothride benchmark --quick`` by default), reporting progress.

    Parameters
    ----------
    vehicle : path or None
        A car TOML (as ``smoothride benchmark CAR``); ``None``: the thesis's medium car, shock #3.
    settings : BenchmarkSettings or None
        Roads and effort; ``None``: :func:`smoothride.benchmark.quick_settings` (about a minute on 2 cores).
    progress : callable or None
        Called as ``progress(share, line)`` as each stage ends: the share of the stages done [-] and
        the benchmark's line (the reference damper's runs, then each concept tuned).

    Returns
    -------
    BenchmarkResults
        The document as ``benchmark.json`` holds it (non-finite numbers as null), with its car.
    """
    import json

    from smoothride.benchmark import benchmark_car, quick_settings, run_benchmark
    from smoothride.report.text import strict

    car, name = benchmark_car(vehicle)
    settings = settings if settings is not None else quick_settings()
    total, done = benchmark_stages(), [0]

    def say(line: str) -> None:
        done[0] += 1
        if progress is not None:
            progress(min(1.0, done[0] / total), line)

    doc = run_benchmark(car, settings, name, progress=say)
    doc = json.loads(json.dumps(strict(doc), allow_nan=False))
    return BenchmarkResults(doc, f"computed here ({settings.label}, {doc['timing']['total_s']:.0f} s)", car)
