"""Benchmark: what ``smoothride benchmark`` costs, and the sweep against NSGA-II on one concept.

    python bench/bench_benchmark.py [--quick | --seeds N] [--workers N] [--optimisers]

Reports the wall time of the reference runs, of each concept's tuning job (its batch screen) and of
the whole run, with the CPU model and core count; with ``--workers`` the
concepts' tuning jobs go to a local Dask cluster (smoothride.parallel.Dask).  ``--optimisers``
tunes the skyhook concept (3 parameters) on ISO 8608 C at 80 km/h (2 seeds, 4 s) both ways on the
batch kernel's measures (a_w and r.m.s. tyre load, peak travel <= the reference's):
NSGA-II (pymoo, population 16, 8 generations: 128 cases, one batch call per generation and seed) and
the Sobol sweep of 128 points (one batch call per seed); it prints the wall time and the hypervolume
of each front (the same reference point), the number docs/benchmark.md quotes.
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np

from smoothride.benchmark.tuning import (
    finite_or_inf,
    non_dominated,
    objectives_of,
    screen,
    seed_statistics,
    sobol_points,
    sweep_cars,
)
from smoothride.errors import ParameterError


def hypervolume_2d(objectives, reference) -> float:
    """The area dominated by the rows of ``objectives`` (two, minimised) and bounded by ``reference``.

    Parameters
    ----------
    objectives : array_like
        Shape (n, 2) [units of the objectives].
    reference : sequence of float
        The bounding point, worse than any point counted [the same units].

    Returns
    -------
    float
        The area [product of the two units].
    """
    f = np.asarray(objectives, dtype=float).reshape(-1, 2)
    f = f[np.all(np.isfinite(f), axis=1) & (f[:, 0] < reference[0]) & (f[:, 1] < reference[1])]
    f = f[non_dominated(f)]
    f = f[np.argsort(f[:, 0])]
    area, ceiling = 0.0, reference[1]
    for x, y in f:
        if y < ceiling:
            area += (reference[0] - x) * (ceiling - y)
            ceiling = y
    return float(area)


def nsga2_screen(car, concept, road_case, travel_limit: float, population: int = 32,
                 generations: int = 8, seed: int = 0) -> tuple[np.ndarray, int, float]:
    """NSGA-II (pymoo) on the batch kernel's measures: minimise a_w and the r.m.s. tyre load
    subject to peak travel <= ``travel_limit``, one batch call per generation.

    Parameters
    ----------
    car : QuarterCar
        The car.
    concept : Concept
        The concept tuned.
    road_case : RoadCase
        The one road it is tuned on.
    travel_limit : float
        Peak travel allowed [m].
    population : int
        Population size.
    generations : int
        Generations.
    seed : int
        pymoo's seed.

    Returns
    -------
    objectives : ndarray
        Shape (n, 2) of every feasible evaluation: a_w [m/s^2], r.m.s. tyre load ratio [-].
    evaluations : int
        Cases simulated.
    seconds : float
        Wall time [s].
    """
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.problem import Problem
    from pymoo.optimize import minimize

    seen: list[np.ndarray] = []

    class _Tuning(Problem):
        def __init__(self):
            super().__init__(n_var=len(concept.parameters), n_obj=2, n_ieq_constr=1, xl=0.0, xu=1.0)

        def _evaluate(self, x, out, *args, **kwargs):
            _, cars = sweep_cars(car, concept, x)
            if len(cars) != len(x):
                raise ParameterError(f"{concept.name}: a point of NSGA-II made no valid damper")
            proxy = _objectives(cars, road_case)
            seen.append(proxy)
            out["F"] = finite_or_inf(proxy[:, :2])
            out["G"] = finite_or_inf(proxy[:, 2:3] - travel_limit)

    t0 = time.perf_counter()
    minimize(_Tuning(), NSGA2(pop_size=population), ("n_gen", generations), seed=seed, verbose=False)
    seconds = time.perf_counter() - t0
    every = np.concatenate(seen)
    return every[every[:, 2] <= travel_limit, :2], int(every.shape[0]), seconds


def sweep_screen(car, concept, road_case, travel_limit: float, exponent: int,
                 seed: int = 0) -> tuple[np.ndarray, int, float]:
    """The Sobol sweep's counterpart of :func:`nsga2_screen`: 2**exponent points in one batch call.

    Parameters
    ----------
    car : QuarterCar
        The car.
    concept : Concept
        The concept tuned.
    road_case : RoadCase
        The road.
    travel_limit : float
        Peak travel allowed [m].
    exponent : int
        log2 of the points.
    seed : int
        Sobol scrambling seed.

    Returns
    -------
    objectives : ndarray
        Feasible points' a_w [m/s^2] and r.m.s. tyre load ratio [-].
    evaluations : int
        Cases simulated.
    seconds : float
        Wall time [s].
    """
    t0 = time.perf_counter()
    _, cars = sweep_cars(car, concept, sobol_points(len(concept.parameters), exponent, seed))
    proxy = _objectives(cars, road_case)
    seconds = time.perf_counter() - t0
    return proxy[proxy[:, 2] <= travel_limit, :2], len(cars), seconds


def _objectives(cars, road_case):
    """a_w, r.m.s. tyre load ratio and peak travel of ``cars``, means over the road's seeds."""
    return objectives_of(seed_statistics(screen(cars, road_case))[0], "comfort_weighted_rms")


def optimisers() -> None:
    from smoothride.benchmark import benchmark_car
    from smoothride.benchmark.roads import KM_H, RoadCase
    from smoothride.benchmark.tuning import concept_of, evaluate
    from smoothride.roads.iso8608 import ISO8608Road

    assert hypervolume_2d([[1, 2], [2, 1]], (3, 3)) == 3.0  # two 2x1 boxes overlapping in 1x1
    car, _ = benchmark_car("thesis")
    road = RoadCase("iso8608:C", ISO8608Road("C"), 80 * KM_H, 4.0, (0, 1))
    limit = evaluate(car, road)[0].peak_travel
    ref = _objectives([car], road)[0]
    concept = concept_of(car, "skyhook")
    _objectives([car], road)  # compiled and warm before timing
    bound = (2.0 * ref[0], 2.0 * ref[1])
    rows = []
    for name, run in (("sobol sweep, 128", lambda: sweep_screen(car, concept, road, limit, 7)),
                      ("NSGA-II 16 x 8", lambda: nsga2_screen(car, concept, road, limit, 16, 8)),
                      ("sobol sweep, 256", lambda: sweep_screen(car, concept, road, limit, 8)),
                      ("NSGA-II 32 x 8", lambda: nsga2_screen(car, concept, road, limit, 32, 8))):
        f, n, seconds = run()
        front = f[non_dominated(f)]
        rows.append({"method": name, "cases": n, "seconds": seconds, "front_points": len(front),
                     "hypervolume": hypervolume_2d(front, bound)})
        print(f"{name:18s} {n:4d} cases {seconds:7.2f} s  front {len(front):3d} points  "
              f"hypervolume {rows[-1]['hypervolume']:.5g}", flush=True)
    print(json.dumps(rows))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("car", nargs="?", default="thesis")
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--seeds", type=int, default=None)
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--optimisers", action="store_true")
    args = parser.parse_args(argv)
    if args.optimisers:
        optimisers()
        return 0
    from smoothride.benchmark import benchmark_car, full_settings, quick_settings, run_benchmark
    from smoothride.parallel import Dask

    car, name = benchmark_car(args.car)
    settings = quick_settings(args.seeds or 2) if args.quick else full_settings(args.seeds or 5)
    pool = Dask(workers=args.workers) if args.workers else None
    t0 = time.perf_counter()
    try:
        doc = run_benchmark(car, settings, name, executor=pool, progress=lambda line: print(line, flush=True))
    finally:
        if pool is not None:
            pool.close()
    timing = doc["timing"]
    print(f"{settings.label}: {len(settings.roads)} road cases, 10 concepts: {time.perf_counter() - t0:.1f} s "
          f"(reference {timing['reference_s']:.1f} s, tuning {timing['tuning_s']:.1f} s) on {timing['cores']} cores, "
          f"{timing['cpu']}")
    for concept, s in timing["per_concept_s"].items():
        print(f"  {concept:22s} screen {s['screen']:7.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
