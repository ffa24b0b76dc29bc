"""Benchmark: the batch kernel with each damper concept against the plain valve damper.

Two parts, both timing the batch kernel alone (``integrate_batch``: packed arrays in, metrics
out) on all cores, ``--n`` step responses (shock #1's road, 1 inch) with the car's masses and
rates perturbed by U(0.9, 1.1), 1.0 s simulated at each case's own step (1/300 of its fastest
period):

1. every damper type (the thesis's valve damper, the orifice damper of shock #3, and each
   concept of issue 16) in interleaved rounds, the best round of each reported with its speed
   relative to the valve damper's in the same run: simulations/s, and RK4 steps/s (the concepts'
   step rule may pick another step: the semi-active actuator's lag is a mode of its own);
2. ``--trees OLD NEW``: the valve damper alone, in subprocesses whose ``PYTHONPATH`` is each
   tree's ``src`` in turn (interleaved rounds), to show that adding the concepts did not slow
   the existing types (e.g. the commit before issue 16's first part against HEAD:
   ``git worktree add /tmp/before 0e7163a~1``).

The CPU model is printed; the machine is shared, so only ratios within one run mean much.

    python bench/bench_concepts.py [--n 4096] [--rounds 5] [--trees /tmp/before .]
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from smoothride.resources import cpu_model

INCH = 0.0254


def perturbed(base, n: int, seed: int = 0):
    """``n`` copies of the car ``base`` with m1, m2, k and Kt scaled by U(0.9, 1.1)."""
    rng = np.random.default_rng(seed)
    f = rng.uniform(0.9, 1.1, size=(n, 4))
    return [replace(base, sprung_mass=base.sprung_mass * a, unsprung_mass=base.unsprung_mass * b,
                    suspension_rate=base.suspension_rate * c, tire_rate=base.tire_rate * d) for a, b, c, d in f]


def damper_types():
    """name -> car: the valve damper (shock #1), the orifice damper (shock #3), every concept."""
    from smoothride.dampers import (
        AccelerationDrivenDamper,
        GroundhookDamper,
        LinearDamper,
        MixedSkyhookADDDamper,
        ParallelInerterDamper,
        SeriesInerterDamper,
        SkyhookDamper,
    )
    from smoothride.thesis.presets import thesis_car

    base = thesis_car(1)
    c = 2.0 * 0.3 * math.sqrt(base.suspension_rate * base.sprung_mass)
    c_min, c_max = 0.2 * c, 3.0 * c
    concepts = {
        "passive_linear": LinearDamper(c),
        "skyhook (two-state)": SkyhookDamper(c_min, c_max),
        "skyhook (continuous)": SkyhookDamper(c_min, c_max, sky_coefficient=2.0 * c),
        "groundhook (two-state)": GroundhookDamper(c_min, c_max),
        "add": AccelerationDrivenDamper(c_min, c_max),
        "sh_add": MixedSkyhookADDDamper(c_min, c_max, crossover_frequency=2.0 * math.pi * 1.5),
        "inerter_parallel": ParallelInerterDamper(0.2 * base.sprung_mass, c),
        "inerter_series": SeriesInerterDamper(0.2 * base.sprung_mass, c),
    }
    return {"valve (shock #1)": base, "orifice (shock #3)": thesis_car(3),
            **{name: base.with_damper(d) for name, d in concepts.items()}}


def prepared(cars, road, duration: float):
    """The packed batch of ``cars``: a call of ``integrate_batch`` and its total RK4 steps."""
    from smoothride.kernel.batch import integrate_batch
    from smoothride.kernel.layout import N_STATES
    from smoothride.solvers.modes import checked_steps
    from smoothride.solvers.packing import pack_many
    from smoothride.solvers.steps import step_counts
    from smoothride.weighting import WK

    params, rt, rz = pack_many(cars, road)
    dts = checked_steps(cars, None, params)
    n_steps = step_counts(duration, dts)
    filters = WK.step_filters(dts)  # the kernels' Wk filter at each case's step
    s0 = np.zeros((len(cars), N_STATES))
    return (lambda: integrate_batch(s0, params, rt, rz, 0.0, dts, n_steps, filters)), int(n_steps.sum())


def timed(run) -> float:
    t0 = time.perf_counter()
    run()
    return time.perf_counter() - t0


def valve_only(n: int, rounds: int, duration: float) -> None:
    """Print the best simulations/s of the valve damper's batch (the subprocess of ``--trees``)."""
    import smoothride as sr
    from smoothride.thesis.presets import thesis_car

    run, _ = prepared(perturbed(thesis_car(1), n), sr.Step(INCH), duration)
    run()  # compile or load the cache
    print(max(n / timed(run) for _ in range(rounds)))


def compare_trees(trees, n: int, rounds: int, duration: float) -> None:
    """The valve damper's batch in each tree, interleaved rounds (one subprocess a round and tree)."""
    script = Path(__file__).resolve()
    rates = {tree: [] for tree in trees}
    for tree in trees:  # compile each tree's kernel outside the timings
        _subprocess_rate(script, tree, 64, 1, 0.01)
    for _ in range(rounds):
        for tree in trees:
            rates[tree].append(_subprocess_rate(script, tree, n, 3, duration))
    first = trees[0]
    print(f"valve damper (shock #1), batch kernel, {n} cases, {duration} s, best of 3 per round, "
          f"{rounds} interleaved rounds:")
    for tree in trees:
        r = rates[tree]
        ratios = [a / b for a, b in zip(r, rates[first], strict=True)]
        print(f"  {tree:30s} best {max(r):9.0f} simulations/s   best / best {max(r) / max(rates[first]):.3f}   "
              f"per round {', '.join(f'{x:.3f}' for x in ratios)} (vs {first})")


def _subprocess_rate(script: Path, tree: str, n: int, rounds: int, duration: float) -> float:
    env = {**os.environ, "PYTHONPATH": str(Path(tree).resolve() / "src")}
    out = subprocess.run([sys.executable, str(script), "--valve-only", "--n", str(n), "--rounds", str(rounds),
                          "--duration", str(duration)], env=env, capture_output=True, text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=4096, help="cases per damper type")
    ap.add_argument("--rounds", type=int, default=5, help="interleaved rounds; the best of each is reported")
    ap.add_argument("--duration", type=float, default=1.0, help="simulated time [s]")
    ap.add_argument("--trees", nargs="+", help="source trees whose valve-damper batch to compare (part 2 only)")
    ap.add_argument("--valve-only", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.valve_only:
        valve_only(args.n, args.rounds, args.duration)
        return
    print(f"CPU: {cpu_model()}, {os.cpu_count()} cores")
    if args.trees:
        compare_trees(args.trees, args.n, args.rounds, args.duration)
        return
    import smoothride as sr

    road = sr.Step(INCH)
    runs = {name: prepared(perturbed(car, args.n), road, args.duration) for name, car in damper_types().items()}
    for run, _ in runs.values():  # compile or load the cache outside the timings
        run()
    seconds = {name: [] for name in runs}
    for _ in range(args.rounds):  # interleaved, so that each type sees the same machine load
        for name, (run, _) in runs.items():
            seconds[name].append(timed(run))
    best = {name: min(s) for name, s in seconds.items()}
    ref = "valve (shock #1)"
    ref_steps = runs[ref][1] / best[ref]
    print(f"batch kernel (integrate_batch), {args.n} step responses per type, {args.duration} s simulated, "
          f"best of {args.rounds} interleaved rounds")
    print(f"{'damper':24s} {'simulations/s':>14s} {'vs valve':>9s} {'RK4 steps/case':>15s} {'steps/s vs valve':>17s}")
    for name, (_, steps) in runs.items():
        rate = args.n / best[name]
        print(f"{name:24s} {rate:14.0f} {rate / (args.n / best[ref]):8.2f}x {steps / args.n:15.0f} "
              f"{steps / best[name] / ref_steps:16.2f}x")


if __name__ == "__main__":
    main()
