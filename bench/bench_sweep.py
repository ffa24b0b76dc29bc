"""Benchmark: the sweep engine's per-case cost beside the batch kernel's on the same cases, from
10^3 to N cases in-process, its peak memory, and a 2-worker local Dask cluster (same code path).

    python bench/bench_sweep.py [--max 100000] [--rounds 3] [--memory 1000000] [--sample sobol]
                                 [--dask-cases 100000]

Per size, in interleaved rounds: the whole sweep (``engine.run``: sampling, the columnar batch
entry point, Parquet output, manifest) and the kernel alone on the same cases
(``integrate_batch`` on the packed arrays, chunk by chunk as the sweep runs them); the best
round of each, and the ratio sweep / kernel of the best rounds and of every round.
Beside them, the path sweeps took before (a car per case, ``simulate_batch`` per chunk).
``--memory N`` runs sweeps of 10^4 .. N cases each in a fresh process and prints its peak RSS
(``--sample``: Latin hypercube, whose strata are kept, or Sobol, drawn a chunk at a time).
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from smoothride import parallel
from smoothride.resources import cpu_model
from smoothride.studies import engine
from smoothride.studies.spec import parse_study

CHUNK = 5000


def study(n: int, chunk: int = CHUNK, method: str = "lhs"):
    return parse_study({
        "study": {"name": f"bench {n}", "duration": "1.0 s", "chunk_size": chunk, "seed": 1},
        "base": {"preset": 1},
        "sample": {"method": method, "n": n,
                   "vehicle.sprung_mass": {"range": ["2.7 lbf*s^2/in", "3.3 lbf*s^2/in"]},
                   "vehicle.tire_rate": {"range": ["1080 lbf/in", "1320 lbf/in"]},
                   "valve.natural_frequency": {"range": ["40 rad/s", "90 rad/s"]}},
        "metrics": {"keep": ["max_jerk", "overshoot_percent", "max_acceleration"]},
    })


def timed(s, executor=None) -> float:
    out = Path(tempfile.mkdtemp(prefix="smoothride-bench-"))
    try:
        start = time.perf_counter()
        engine.run(s, out, executor)
        return time.perf_counter() - start
    finally:
        shutil.rmtree(out)


def kernel_calls(s):
    """The sweep's cases packed (outside the timing), one ``integrate_batch`` call per chunk."""
    from smoothride.batch import pack_columns
    from smoothride.kernel.batch import integrate_batch
    from smoothride.parameters import sizing_options
    from smoothride.solvers.modes import row_steps
    from smoothride.solvers.packing import rest_state
    from smoothride.solvers.steps import step_counts
    from smoothride.studies.cases import base_car, road
    from smoothride.weighting import WK

    car, the_road = base_car(s.raw), road(s.raw)
    travel, step = sizing_options(s.raw)
    calls = []
    for index in range(s.n_chunks):
        _, rows = s.chunk(index)
        packed = pack_columns(car, {n: rows[:, j] for j, n in enumerate(s.names)}, the_road, valve_travel=travel,
                              design_step=step)
        dts, _ = row_steps(packed.params, None)
        n_steps = step_counts(s.duration, dts)
        s0 = np.tile(rest_state(), (len(rows), 1))
        calls.append((s0, packed.params, packed.road_times, packed.road_heights, dts, n_steps))

    def run() -> None:
        for s0, p, rt, rz, dts, n_steps in calls:
            integrate_batch(s0, p, rt, rz, 0.0, dts, n_steps, WK.step_filters(dts))

    return run


def case_by_case(s):
    """The path sweeps took before the columns: a car per case (``apply``), then ``simulate_batch``
    per chunk (no Parquet, no manifest: a lower bound of that sweep's cost)."""
    from smoothride.parameters import apply
    from smoothride.simulation import simulate_batch
    from smoothride.studies.cases import base_car, road

    car, the_road = base_car(s.raw), road(s.raw)

    def run() -> None:
        for index in range(s.n_chunks):
            _, rows = s.chunk(index)
            simulate_batch([apply(car, s.names, row, s.raw) for row in rows], the_road, s.duration)

    return run


def peak_memory(n: int, method: str) -> float:
    """Peak RSS [MB] of a fresh process that runs a sweep of ``n`` cases sampled by ``method``."""
    code = ("import resource, sys; sys.path.insert(0, 'bench'); import bench_sweep as b; "
            f"b.timed(b.study({n}, method={method!r})); "
            "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return float(out.stdout.split()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--max", type=int, default=100_000, help="largest in-process sweep")
    ap.add_argument("--rounds", type=int, default=3, help="interleaved rounds per size")
    ap.add_argument("--memory", type=int, default=0, help="peak RSS of sweeps up to this many cases (0: skip)")
    ap.add_argument("--sample", choices=("lhs", "sobol"), default="lhs", help="sampling of the --memory sweeps")
    ap.add_argument("--dask-cases", type=int, default=0, help="cases of the Dask comparison (0: skip)")
    args = ap.parse_args()
    print(f"CPU: {cpu_model()}, {os.cpu_count()} cores; chunks of {CHUNK}, 1.0 s step responses of shock #1")
    timed(study(200, 100))  # compile / load the kernel outside the timings
    print("cases    sweep  kernel  case-by-case [us/case]   sweep/kernel best/best (median; rounds)   "
          "case-by-case/kernel")
    n = 1000
    while n <= args.max:
        s = study(n)
        kernel, old = kernel_calls(s), case_by_case(s)
        sweep_t, kernel_t, old_t = [], [], []
        for _ in range(args.rounds):
            sweep_t.append(timed(s))
            for call, times in ((kernel, kernel_t), (old, old_t)):
                start = time.perf_counter()
                call()
                times.append(time.perf_counter() - start)
        rounds = [a / b for a, b in zip(sweep_t, kernel_t)]
        print(f"{n:>8d} {min(sweep_t) / n * 1e6:7.1f} {min(kernel_t) / n * 1e6:7.1f} {min(old_t) / n * 1e6:8.1f}"
              f"                {min(sweep_t) / min(kernel_t):6.3f} (median {statistics.median(rounds):.3f}; "
              f"{', '.join(f'{r:.2f}' for r in rounds)})   {min(old_t) / min(kernel_t):6.3f}")
        n *= 10
    if args.memory:
        print(f"cases      peak RSS [MB] (a fresh process each, {args.sample} samples)")
        n = 10_000
        while n <= args.memory:
            print(f"{n:>8d}   {peak_memory(n, args.sample):10.0f}")
            n *= 10
    if args.dask_cases:
        s = study(args.dask_cases)
        t_in = timed(s)
        ex = parallel.Dask(workers=2)
        try:
            timed(study(200, 100), ex)  # warm the workers
            t_dask = timed(s, ex)
        finally:
            ex.close()
        print(f"{args.dask_cases} cases: in-process {t_in:.2f} s, Dask 2-worker local cluster {t_dask:.2f} s "
              f"(ratio {t_dask / t_in:.2f}; target <= 1.3)")


if __name__ == "__main__":
    main()
