"""Each concept tuned on its own parameters: a quasi-random sweep measured on the batch kernel (the
true measures, no histories), and the Pareto front of the points kept.

One tuning job per concept (:func:`tune_concept`, a plain function of a picklable
:class:`TuningJob`, so an executor can send it anywhere):

1. a scrambled Sobol sample of the concept's parameter box (:mod:`scipy.stats.qmc`), log-scaled;
2. every point on every road and seed in one batch-kernel call each, the points packed once
   (:func:`screen`), with the true measures the kernel computes as it runs (ISO 2631-1 a_w and
   VDV, r.m.s. tyre load, travel; :func:`~smoothride.benchmark.measures.measures_of`), their mean
   and spread over the road's seeds;
3. on each road, up to ``candidates`` of the points (the non-dominated layers within the travel
   limit and the best-riding within both limits, :func:`candidates_of`) kept as the road's points;
4. the front: the points within the travel limit that no other point beats on both the road's
   comfort measure and the r.m.s. tyre load (:func:`non_dominated`).

The sweep rather than NSGA-II: one sample serves the fronts of every road and speed at once, and
the batch kernel runs a whole sample in one call (``bench/bench_benchmark.py --optimisers`` and
docs/benchmark.md compare the two on the skyhook concept).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import numpy as np

from smoothride.benchmark.concepts import benchmark_concepts
from smoothride.benchmark.measures import (
    MEASURES,
    SUMMARY_SOURCES,
    Measures,
    finite_or_inf,
    measures_of,
)
from smoothride.benchmark.roads import RoadCase
from smoothride.errors import ParameterError
from smoothride.vehicles import QuarterCar


def non_dominated(objectives) -> np.ndarray:
    """Which rows of ``objectives`` no other row dominates (all objectives minimised).

    Row j dominates row i when it is no worse in every objective and better in one; equal rows are
    all kept.  A row with a NaN or infinite objective (a diverged or excluded case) is never kept.

    Parameters
    ----------
    objectives : array_like
        Shape (n, k) [each column in its own unit].

    Returns
    -------
    ndarray of bool
        Shape (n,), True for the non-dominated rows.
    """
    f = finite_or_inf(np.atleast_2d(np.asarray(objectives, dtype=float)))
    keep = np.isfinite(f).all(axis=1)
    g = f[keep]
    no_worse = (g[:, None, :] <= g[None, :, :]).all(axis=2)
    better = (g[:, None, :] < g[None, :, :]).any(axis=2)
    keep[keep] = ~(no_worse & better).any(axis=0)
    return keep


def nondominated_layers(objectives, count: int) -> np.ndarray:
    """Indices of the first non-dominated layers of ``objectives`` (the front, then the front of the
    rest, ...) until ``count`` are taken; the last layer thinned evenly along its first objective.
    Rows with a non-finite objective are never taken.

    Parameters
    ----------
    objectives : array_like
        Shape (n, k) [any units].
    count : int
        How many indices to return (fewer if there are fewer rows).

    Returns
    -------
    ndarray of int
        Row indices, the best layer first.
    """
    f = np.atleast_2d(np.asarray(objectives, dtype=float))
    left = np.arange(f.shape[0])
    taken: list[int] = []
    while left.size and len(taken) < count:
        mask = non_dominated(f[left])
        if not mask.any():
            break
        layer = left[mask][np.argsort(f[left[mask], 0], kind="stable")]
        room = count - len(taken)
        if layer.size > room:
            layer = layer[np.unique(np.round(np.linspace(0, layer.size - 1, room)).astype(int))]
        taken.extend(int(i) for i in layer)
        left = left[~mask]
    return np.array(taken, dtype=int)


def sobol_points(dimension: int, exponent: int, seed: int = 0) -> np.ndarray:
    """2**exponent scrambled Sobol points in the unit cube (:class:`scipy.stats.qmc.Sobol`).

    Parameters
    ----------
    dimension : int
        Number of parameters.
    exponent : int
        log2 of the number of points.
    seed : int
        Seed of the scrambling; equal seeds give equal points.

    Returns
    -------
    ndarray
        Shape (2**exponent, dimension), in [0, 1) [-].
    """
    from scipy.stats import qmc

    return qmc.Sobol(d=dimension, scramble=True, seed=seed).random_base2(exponent)


@dataclass(frozen=True)
class TuningSettings:
    """How thoroughly each concept is tuned.

    Attributes
    ----------
    base_exponent, max_exponent : int
        A concept of d parameters gets 2**min(max_exponent, base_exponent + d - 1) sweep points.
    candidates : int
        Points kept per road (the front is chosen among them).
    travel_limit_ratio : float
        The travel limit on a road, as a multiple of the reference damper's peak travel there [-].
    sobol_seed : int
        Seed of the Sobol scrambling (the same for every concept).
    """

    base_exponent: int = 5
    max_exponent: int = 7
    candidates: int = 10
    travel_limit_ratio: float = 1.0
    sobol_seed: int = 0

    def points(self, dimension: int) -> int:
        """The exponent of the sweep of a ``dimension``-parameter concept.

        Parameters
        ----------
        dimension : int
            Number of tuned parameters.

        Returns
        -------
        int
            log2 of its number of points.
        """
        return min(self.max_exponent, self.base_exponent + dimension - 1)


@dataclass(frozen=True)
class Point:
    """A tuned setting of a concept on one road: its parameters and measures (mean and spread over seeds).

    Attributes
    ----------
    parameters : dict
        The concept's parameters, SI (their units in the concept's :class:`~smoothride.benchmark.concepts.Parameter`).
    mean, spread : Measures
        Mean and sample standard deviation over the road's seeds.
    feasible : bool
        Within the road's travel limit.
    """

    parameters: dict
    mean: Measures
    spread: Measures
    feasible: bool

    def as_dict(self) -> dict:
        """The point as the JSON shows it: the mean measures, ``spread``, ``parameters``, ``feasible``.

        Returns
        -------
        dict
            Measures in :attr:`Measures.UNITS`, parameters SI.
        """
        return {**self.mean.as_dict(), "spread": self.spread.as_dict(), "parameters": dict(self.parameters),
                "feasible": self.feasible}


@dataclass(frozen=True)
class RoadTuning:
    """A concept's tuning on one road: the points kept, and its front.

    Attributes
    ----------
    road : str
        The road's key (:attr:`RoadCase.key`).
    travel_limit : float
        Peak travel allowed [m].
    candidates : tuple of Point
        The screened points.
    front : tuple of int
        Indices into ``candidates`` of the Pareto front, by increasing tyre load.
    """

    road: str
    travel_limit: float
    candidates: tuple[Point, ...]
    front: tuple[int, ...]

    def front_points(self) -> list[Point]:
        """The front's points.

        Returns
        -------
        list of Point
            By increasing r.m.s. tyre load.
        """
        return [self.candidates[i] for i in self.front]


@dataclass(frozen=True)
class TuningJob:
    """One concept to tune: everything the job needs, picklable.

    Attributes
    ----------
    car : QuarterCar
        The car (its damper is the reference).
    concept : str
        The concept's name (:data:`~smoothride.benchmark.concepts.CONCEPT_NAMES`).
    roads : tuple of RoadCase
        The roads.
    travel_limits : tuple of float
        Each road's travel limit [m], in ``roads`` order.
    settings : TuningSettings
        Sweep size, candidates, seed.
    reference_tire_loads : tuple of float
        The reference damper's r.m.s. tyre load ratio on each road [-]: half the points kept are
        the best-riding that do not exceed it (the matched table's region).
    """

    car: QuarterCar
    concept: str
    roads: tuple[RoadCase, ...]
    travel_limits: tuple[float, ...]
    settings: TuningSettings
    reference_tire_loads: tuple[float, ...] = ()


@dataclass(frozen=True)
class ConceptTuning:
    """What :func:`tune_concept` returns.

    Attributes
    ----------
    concept : str
        Its name.
    damper_type : str
        The damper class it builds.
    parameter_units : dict of str to str
        Each parameter's SI unit.
    sweep_points : int
        Points of the sweep (those that made a valid damper).
    roads : tuple of RoadTuning
        One per road, in the job's order.
    seconds : dict of str to float
        Wall time of the batch screen and of the history runs [s].
    """

    concept: str
    damper_type: str
    parameter_units: dict
    sweep_points: int
    roads: tuple[RoadTuning, ...]
    seconds: dict


def concept_of(car: QuarterCar, name: str):
    """The :class:`~smoothride.benchmark.concepts.Concept` called ``name`` for ``car``.

    Parameters
    ----------
    car : QuarterCar
        The car (its damper is the reference).
    name : str
        A concept name.

    Returns
    -------
    Concept
        With its ranges scaled to ``car``.
    """
    for concept in benchmark_concepts(car):
        if concept.name == name:
            return concept
    raise ParameterError(f"concept = {name!r} is not one of the benchmark's concepts")


def sweep_cars(car: QuarterCar, concept, u: np.ndarray) -> tuple[list[dict], list[QuarterCar]]:
    """The cars of the unit-cube points ``u``: each point's parameters and ``car`` with its damper
    (points whose damper is invalid, e.g. a valve that would hang open, left out).

    Parameters
    ----------
    car : QuarterCar
        The car.
    concept : Concept
        The concept.
    u : ndarray
        Shape (n, d) [-].

    Returns
    -------
    parameters : list of dict
        SI parameters of the kept points.
    cars : list of QuarterCar
        Their cars.
    """
    params, cars = [], []
    for values in concept.values(u):
        try:
            damper = concept.build(values)
        except ParameterError:
            continue
        params.append(values)
        cars.append(car.with_damper(damper))
    return params, cars


def screen(cars: list[QuarterCar], road_case: RoadCase) -> np.ndarray:
    """The measures of ``cars`` on each seed of ``road_case``, from the batch kernel.

    The cars are packed once and each seed's road written into their rows, which then run as
    columns (:func:`smoothride.batch.run_rows`), with no car or summary object per case
    and road: the same measures, to the bit, as :func:`smoothride.simulation.simulate_batch` of
    the cars (and a single run's summary) give.

    Parameters
    ----------
    cars : list of QuarterCar
        The cases.
    road_case : RoadCase
        The road.

    Returns
    -------
    ndarray
        Shape (n_seeds, n, len(MEASURES)), columns in :data:`~smoothride.benchmark.measures.MEASURES`
        order [their units].
    """
    from smoothride.batch import PackedCases, run_rows
    from smoothride.simulation import valve_travel
    from smoothride.solvers.packing import cars_params, road_params

    rows = cars_params(cars)
    travel = np.array([valve_travel(c) for c in cars], dtype=float)  # None -> NaN
    fields = tuple(SUMMARY_SOURCES.values())
    out = []
    for seed in road_case.seeds:
        road = road_case.profile(seed)
        road_times, road_heights = road_params(rows, road)
        values = run_rows(PackedCases(rows, road_times, road_heights, travel, np.ones(len(cars), dtype=bool)), road,
                          road_case.duration, metrics=fields)
        out.append(measures_of(values, cars[0]))
    return np.array(out)


def seed_statistics(per_seed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The mean over seeds of :func:`screen`'s measures and their spread, the sample standard
    deviation (0 for one seed).

    Parameters
    ----------
    per_seed : ndarray
        Shape (n_seeds, n, len(MEASURES)) [the measures' units].

    Returns
    -------
    mean, spread : ndarray
        Shape (n, len(MEASURES)) [the measures' units].
    """
    mean = per_seed.mean(axis=0)
    spread = per_seed.std(axis=0, ddof=1) if per_seed.shape[0] > 1 else np.zeros_like(mean)
    return mean, spread


def objectives_of(mean: np.ndarray, comfort: str) -> np.ndarray:
    """The tuning's objectives of each point: the road's comfort measure, the r.m.s. tyre load
    ratio and the peak travel (NaN, a diverged case, as +inf).

    Parameters
    ----------
    mean : ndarray
        Shape (n, len(MEASURES)), :func:`seed_statistics`' mean [the measures' units].
    comfort : str
        The road's comfort measure, ``comfort_weighted_rms`` or ``vibration_dose_value``.

    Returns
    -------
    ndarray
        Shape (n, 3) [m/s^2 or m/s^1.75, -, m].
    """
    columns = [MEASURES.index(comfort), MEASURES.index("tire_load_ratio"), MEASURES.index("peak_travel")]
    return finite_or_inf(mean[:, columns])


def evaluate(car: QuarterCar, road_case: RoadCase) -> tuple[Measures, Measures]:
    """``car`` on ``road_case``, every seed: the mean and spread of the measures.

    Parameters
    ----------
    car : QuarterCar
        The car.
    road_case : RoadCase
        The road.

    Returns
    -------
    mean, spread : Measures
        Over the road's seeds.
    """
    mean, spread = seed_statistics(screen([car], road_case))
    return Measures(*map(float, mean[0])), Measures(*map(float, spread[0]))


def tune_concept(job: TuningJob) -> ConceptTuning:
    """Tune one concept on every road of ``job`` (the per-concept job an executor runs).

    Parameters
    ----------
    job : TuningJob
        The car, concept, roads, travel limits and settings.

    Returns
    -------
    ConceptTuning
        The candidates and the front on each road.
    """
    concept = concept_of(job.car, job.concept)
    u = sobol_points(len(concept.parameters), job.settings.points(len(concept.parameters)), job.settings.sobol_seed)
    params, cars = sweep_cars(job.car, concept, u)
    if not cars:
        raise ParameterError(f"{job.concept}: no point of the sweep makes a valid damper for this car")
    t0 = time.perf_counter()
    measured = [seed_statistics(screen(cars, rc)) for rc in job.roads]
    t1 = time.perf_counter()
    roads = []
    tire_limits = job.reference_tire_loads or (math.inf,) * len(job.roads)
    travel = MEASURES.index("peak_travel")
    for rc, limit, tire_limit, (mean, spread) in zip(job.roads, job.travel_limits, tire_limits, measured):
        objectives = objectives_of(mean, rc.comfort)
        chosen = candidates_of(objectives, limit, tire_limit, job.settings.candidates)
        if chosen.size < job.settings.candidates:  # fill with the least travel, to show what is near
            rest = np.setdiff1d(np.argsort(objectives[:, 2], kind="stable"), chosen, assume_unique=False)
            chosen = np.concatenate([chosen, rest[: job.settings.candidates - chosen.size]]).astype(int)
        points = [Point(params[i], Measures(*map(float, mean[i])), Measures(*map(float, spread[i])),
                        bool(mean[i, travel] <= limit)) for i in chosen]
        roads.append(RoadTuning(rc.key, float(limit), tuple(points), front_of(points, rc.comfort)))
    return ConceptTuning(concept.name, concept.damper_type, {p.name: p.unit for p in concept.parameters},
                         len(cars), tuple(roads), {"screen": t1 - t0})


def candidates_of(proxy: np.ndarray, travel_limit: float, tire_limit: float, count: int) -> np.ndarray:
    """The screened points a road keeps: half from the non-dominated layers of (comfort, r.m.s. tyre
    load) within the travel limit, half the best-riding points within both the travel limit and the
    reference's r.m.s. tyre load (where the matched table looks).

    Parameters
    ----------
    proxy : ndarray
        :func:`objectives_of` the points, shape (n, 3) [comfort's unit, -, m].
    travel_limit : float
        Peak travel allowed [m].
    tire_limit : float
        The reference's r.m.s. tyre load ratio [-].
    count : int
        How many to choose.

    Returns
    -------
    ndarray of int
        Indices into ``proxy``, without repeats, at most ``count``.
    """
    feasible = proxy[:, 2] <= travel_limit
    layers = nondominated_layers(np.where(feasible[:, None], proxy[:, :2], math.inf), count)
    layers = layers[feasible[layers]]
    near = np.flatnonzero(feasible & (proxy[:, 1] <= tire_limit))
    near = near[np.argsort(proxy[near, 0], kind="stable")]
    chosen: list[int] = []
    for i in [*near[: count - count // 2], *layers, *near[count - count // 2:]]:
        if len(chosen) < count and int(i) not in chosen:
            chosen.append(int(i))
    return np.array(chosen, dtype=int)


def front_of(points: list[Point], comfort: str) -> tuple[int, ...]:
    """Indices of the feasible points non-dominated in (``comfort``, tyre load ratio), by tyre load.

    Parameters
    ----------
    points : list of Point
        Candidates.
    comfort : str
        The comfort measure (a :class:`Measures` field).

    Returns
    -------
    tuple of int
        The front, by increasing r.m.s. tyre load ratio.
    """
    idx = [i for i, p in enumerate(points) if p.feasible]
    if not idx:
        return ()
    f = np.array([[getattr(points[i].mean, comfort), points[i].mean.tire_load_ratio] for i in idx])
    keep = [idx[j] for j in np.flatnonzero(non_dominated(f))]
    return tuple(sorted(keep, key=lambda i: (points[i].mean.tire_load_ratio, getattr(points[i].mean, comfort))))


def with_lift(car: QuarterCar) -> QuarterCar:
    """``car`` with a tyre that cannot pull (``tire_can_lift``): the benchmark counts lift-off.

    Parameters
    ----------
    car : QuarterCar
        The car.

    Returns
    -------
    QuarterCar
        The same car, its tyre free to leave the road.
    """
    return replace(car, tire_can_lift=True)
