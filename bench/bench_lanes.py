"""Benchmark: the batch kernel's lane count on each instruction set.

Runs ``integrate_batch`` on the quarter-car benchmark's cases (shock #1's step, parameters
perturbed by U(0.9, 1.1), 1 s) in subprocesses that compile the kernel with 8, 16 and 32 lanes
(``SMOOTHRIDE_LANES``) for this machine's own instructions and for AVX2 only (numba told the
host's features with every AVX-512 feature off, ``NUMBA_CPU_FEATURES``: code an AVX2 machine
runs, which an AVX-512 machine runs too), in interleaved rounds, and
prints simulations/s and each count's speed relative to the default of that instruction set
(``smoothride.kernel.compiler.LANES_BY_ISA``).  The first round of each setting compiles
(about half a minute each; the cache is kept in ``--cache``).

    python bench/bench_lanes.py [--n 8192] [--rounds 3] [--lanes 8 16 32] [--cache DIR]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile

from smoothride.resources import cpu_model

_RUN = r"""
import json, os, sys, time
sys.path.insert(0, %(bench)r)
import numpy as np
import smoothride as sr
from smoothride.weighting import WK
from bench_quarter_car import perturbed_cars
from smoothride.kernel.batch import LANES, integrate_batch
from smoothride.kernel.layout import N_STATES
from smoothride.solvers.packing import pack_many
from smoothride.solvers.steps import step_counts
from flops import instruction_set
cars = perturbed_cars(%(n)d)
params, rt, rz = pack_many(cars, sr.Step(0.0254))
dts = sr.RK4().steps_for(cars, params)
n_steps = step_counts(1.0, dts)
filters = WK.step_filters(dts)  # the kernels' Wk filter at each case's step
s0 = np.zeros((len(cars), N_STATES))
integrate_batch(s0[:4], params[:4], rt, rz, 0.0, dts[:4], n_steps[:4], filters[:4])
best = 0.0
for _ in range(2):
    t = time.perf_counter()
    integrate_batch(s0, params, rt, rz, 0.0, dts, n_steps, filters)
    best = max(best, len(cars) / (time.perf_counter() - t))
print(json.dumps({"lanes": LANES, "isa": instruction_set()[0], "rate": best}))
"""


def _avx2_features() -> str:
    """This host's CPU features for LLVM with every AVX-512 feature turned off."""
    import llvmlite.binding as llvm

    features = llvm.get_host_cpu_features()
    for name in list(features):
        if name.startswith(("avx512", "avx10", "amx")):
            features[name] = False
    return features.flatten()


def _run(lanes: int, isa: str, n: int, cache: str) -> dict:
    env = {**os.environ, "SMOOTHRIDE_LANES": str(lanes), "NUMBA_CACHE_DIR": cache, "SMOOTHRIDE_QUIET": "1"}
    for name in ("NUMBA_CPU_NAME", "NUMBA_CPU_FEATURES"):
        env.pop(name, None)
    if isa == "avx2":
        env["NUMBA_CPU_FEATURES"] = _avx2_features()
    code = _RUN % {"bench": os.path.dirname(os.path.abspath(__file__)), "n": n}
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=8192, help="cases per run")
    ap.add_argument("--rounds", type=int, default=3, help="interleaved rounds (the best of each setting)")
    ap.add_argument("--lanes", type=int, nargs="+", default=[8, 16, 32])
    ap.add_argument("--cache", default=os.path.join(tempfile.gettempdir(), "smoothride-bench-lanes"),
                    help="numba cache directory of the subprocesses")
    args = ap.parse_args()
    from smoothride.kernel.compiler import LANES_BY_ISA

    isas = ["native", "avx2"]
    best: dict[tuple[str, int], dict] = {}
    for r in range(args.rounds):
        for isa in isas:
            for lanes in args.lanes:
                got = _run(lanes, isa, args.n, args.cache)
                key = (isa, lanes)
                if key not in best or got["rate"] > best[key]["rate"]:
                    best[key] = got
                print(f"round {r + 1}: {got['isa']:>7} {lanes:2d} lanes {got['rate']:9.0f} simulations/s", flush=True)
    print(f"\nCPU: {cpu_model()}, {os.cpu_count()} cores; {args.n} cases, best of {args.rounds} rounds")
    for isa in isas:
        name = best[(isa, args.lanes[0])]["isa"]
        default = LANES_BY_ISA["avx512" if name == "AVX-512" else "avx2" if name == "AVX2" else "other"]
        ref = best.get((isa, default), best[(isa, args.lanes[-1])])["rate"]
        for lanes in args.lanes:
            rate = best[(isa, lanes)]["rate"]
            mark = "  (default)" if lanes == default else ""
            print(f"{name:>7} {lanes:2d} lanes: {rate:9.0f} simulations/s  {rate / ref:5.2f}x{mark}")


if __name__ == "__main__":
    main()
