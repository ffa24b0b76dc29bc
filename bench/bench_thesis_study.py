"""Benchmark: the thesis's design study behind eq. 2.14 by full nonlinear simulation.

Times, with the in-process batch kernel,

1. the thesis's study: 669 combinations x 9 valve frequencies = 6021 step responses of 1.3 s,
   best of nine per combination (target <= 3 s on a 2-core machine);
2. the continuous-optimum version: the same, then golden-section refinement in each best
   bracket to 1 rad/s (target <= 15 s);

and prints beside each the cost the same case count would take with scipy's solve_ivp
(``smoothride.Adaptive(method="LSODA", rtol=1e-6)``), measured per case on a sample of the
study's own cases.

    python bench/bench_thesis_study.py [--n 669] [--ivp 12] [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

import smoothride as sr
from smoothride.thesis import study as ts


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=None, help="combinations (default: the study file's 669)")
    ap.add_argument("--ivp", type=int, default=12, help="cases timed with solve_ivp")
    ap.add_argument("--repeat", type=int, default=3, help="timings repeated, best kept")
    ap.add_argument("--xtol", type=float, default=1.0, help="golden-section bracket width [rad/s]")
    args = ap.parse_args()
    study = ts.load_thesis_study(n_combinations=args.n)
    n, nf = study.n_combinations, study.frequencies.size

    # warm up: compile or load the kernel cache, outside the timings
    ts.peak_jerk(study, study.combinations[:2], np.array([60.0, 60.0]))

    t_grid = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        grid = ts.best_of_grid(study)
        t_grid.append(time.perf_counter() - t0)
    t_cont, t_refine = [], []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        g, opt = ts.continuous_optimum(study, xtol=args.xtol)
        t_cont.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    ts.refine(study, grid, xtol=args.xtol)
    t_refine = time.perf_counter() - t0
    assert np.array_equal(g.best_frequency, grid.best_frequency, equal_nan=True)
    n_cont = n * (nf + opt.evaluations)

    # solve_ivp on a spread of the study's own cases (combination i, frequency j)
    rng = np.random.default_rng(0)
    pick = rng.choice(n * nf, size=min(args.ivp, n * nf), replace=False)
    setup = ts._setup(study)
    from smoothride.studies.cases import apply

    ivp = sr.Adaptive(method="LSODA", rtol=1e-6)
    t_ivp, ok = 0.0, 0
    for case in pick:
        i, j = divmod(int(case), nf)
        row = np.concatenate([study.combinations[i], setup.fixed, [study.frequencies[j]]])
        car = apply(setup.car, setup.names, row, setup.raw)
        t0 = time.perf_counter()
        s = sr.simulate(car, setup.road, study.duration, ivp).summary()
        t_ivp += time.perf_counter() - t0
        ok += 1
        ratio = s.max_jerk / grid.jerk[i, j]
        if not 0.9 < ratio < 1.1:
            print(f"  note: case {case} peak jerk solve_ivp / batch = {ratio:.3f}")
    per_case = t_ivp / ok

    print(f"cores: {os.cpu_count()}; {n} combinations x {nf} frequencies, step 1 in, {study.duration:g} s each")
    print(f"thesis study, best of {nf} ({n * nf} simulations):")
    print(f"  batch kernel          : {min(t_grid):7.2f} s  (best of {args.repeat}; all: "
          f"{', '.join(f'{t:.2f}' for t in t_grid)})   target <= 3 s")
    print(f"  solve_ivp LSODA 1e-6  : {per_case * n * nf:7.0f} s  (measured {per_case * 1e3:.0f} ms/case "
          f"on {ok} cases x {n * nf})")
    print(f"continuous optimum (grid + {opt.evaluations} golden-section steps, {n_cont} simulations):")
    print(f"  batch kernel          : {min(t_cont):7.2f} s  (refinement alone {t_refine:.2f} s)   target <= 15 s")
    print(f"  solve_ivp LSODA 1e-6  : {per_case * n_cont:7.0f} s  (same per-case cost x {n_cont})")
    gain = grid.best_jerk / opt.jerk
    print(f"continuous vs best of nine: optimum frequency differs by median "
          f"{np.nanmedian(np.abs(opt.frequency - grid.best_frequency)):.1f} rad/s; peak jerk lower by median "
          f"{(np.nanmedian(gain) - 1) * 100:.1f} % (max {(np.nanmax(gain) - 1) * 100:.0f} %)")


if __name__ == "__main__":
    main()
