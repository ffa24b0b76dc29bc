"""Benchmark: N step responses of shock #1 with randomly perturbed parameters.

Prints the CPU model, the instruction set and lanes the kernel was compiled for, the flops of one
step (``bench/flops.py``) and the achieved GFLOP/s against the machine's peak (the data sheet's, and
the rate a loop of independent FMAs reaches here on one core and on all), and simulations
per second for the batch kernel on all cores (alone, packed arrays in and
metrics out, and through ``simulate_batch``, which adds packing the cars and making their
summaries in Python), the single-run kernel (through ``simulate``) and scipy's solve_ivp (LSODA,
rtol 1e-6) on a subset, their ratios measured in this run, and the peak-jerk agreement with a tight-tolerance adaptive
solution.  The engines run in interleaved rounds and the best of each is reported, as the speed
of a shared machine drifts by up to 2x within a minute; so are the batch / solve_ivp and the
kernel / solve_ivp ratios of every round and their medians (each round's engines see about the
same machine).

    python bench/bench_quarter_car.py [--n 10000] [--ivp 20] [--duration 1.0] [--rounds 5]
"""

from __future__ import annotations

import argparse
import os
import time
from dataclasses import replace

import numpy as np
from flops import cpu_mhz, instruction_set, measured_peak_gflops, peak_gflops, step_operations

import smoothride as sr
from smoothride.kernel.batch import LANES, integrate_batch
from smoothride.kernel.layout import N_STATES
from smoothride.resources import cpu_model
from smoothride.solvers.packing import pack_many
from smoothride.solvers.steps import step_counts
from smoothride.thesis.presets import thesis_car
from smoothride.weighting import WK

INCH = 0.0254


def perturbed_cars(n: int, seed: int = 0):
    """Shock #1 on the thesis car with m1, m2, k, Kt and the valve spring scaled by U(0.9, 1.1)."""
    rng = np.random.default_rng(seed)
    base = thesis_car(1)
    f = rng.uniform(0.9, 1.1, size=(n, 5))
    cars = []
    for row in f:
        valve = replace(base.damper.valve, spring_rate=base.damper.valve.spring_rate * row[4])
        cars.append(
            replace(
                base,
                sprung_mass=base.sprung_mass * row[0],
                unsprung_mass=base.unsprung_mass * row[1],
                suspension_rate=base.suspension_rate * row[2],
                tire_rate=base.tire_rate * row[3],
                damper=replace(base.damper, valve=valve),
            )
        )
    return cars


def _timed(run, n: int) -> tuple[float, object]:
    """Simulations/s of one call of ``run`` (n simulations), and its result."""
    t0 = time.perf_counter()
    result = run()
    return n / (time.perf_counter() - t0), result


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=10_000, help="batch size")
    ap.add_argument("--ivp", type=int, default=20, help="cases run through solve_ivp and the single-run kernel")
    ap.add_argument("--duration", type=float, default=1.0, help="simulated time [s]")
    ap.add_argument("--rounds", type=int, default=5,
                    help="interleaved rounds (batch, single, solve_ivp); the best of each is reported")
    args = ap.parse_args()
    road = sr.Step(INCH)
    cars = perturbed_cars(args.n)
    subset = cars[: args.ivp]
    ivp = sr.Adaptive(method="LSODA", rtol=1e-6, atol=1e-9)

    # warm up (compile or load the cache) outside the timings
    sr.simulate_batch(cars[:4], road, 0.01)
    sr.simulate(cars[0], road, 0.01)
    sr.simulate(cars[0], road, 0.01, ivp)

    # the kernel alone: packed arrays in, metrics out (no per-case Python work)
    params, rt, rz = pack_many(cars, road)
    dts = sr.RK4().steps_for(cars, params)
    n_steps = step_counts(args.duration, dts)
    filters = WK.step_filters(dts)  # the kernels' Wk filter at each case's step
    s0 = np.zeros((args.n, N_STATES))

    engines = {
        "batch": (lambda: sr.simulate_batch(cars, road, args.duration), args.n),
        "kernel": (lambda: integrate_batch(s0, params, rt, rz, 0.0, dts, n_steps, filters), args.n),
        "single": (lambda: [sr.simulate(c, road, args.duration).summary() for c in subset], len(subset)),
        "ivp": (lambda: [sr.simulate(c, road, args.duration, ivp).summary() for c in subset], len(subset)),
    }
    rates = {name: [] for name in engines}
    results = {}
    for _ in range(args.rounds):  # interleaved, so that each engine sees the same machine load
        for name, (run, n) in engines.items():
            rate, results[name] = _timed(run, n)
            rates[name].append(rate)
    best = {name: max(r) for name, r in rates.items()}
    batch, single, loose = results["batch"], results["single"], results["ivp"]
    per_round = {name: [b / i for b, i in zip(rates[name], rates["ivp"], strict=True)] for name in ("batch", "kernel")}

    tight = sr.Adaptive(method="LSODA", rtol=1e-10, atol=1e-13, output_dt=1e-5)
    ref = [sr.simulate(c, road, args.duration, tight).summary() for c in subset]
    err_batch = max(abs(b.max_jerk / r.max_jerk - 1) for b, r in zip(batch, ref))
    err_ivp = max(abs(b.max_jerk / r.max_jerk - 1) for b, r in zip(loose, ref))
    dt = sr.RK4().step_for(cars[0])
    print(f"cores: {os.cpu_count()}, cases: {args.n}, simulated {args.duration} s, RK4 dt ~ {dt:.3g} s "
          f"({int(args.duration / dt)} steps), best of {args.rounds} interleaved rounds")
    print(f"batch kernel alone (integrate_batch)    : {best['kernel']:10.0f} simulations/s")
    print(f"batch through simulate_batch            : {best['batch']:10.0f} simulations/s")
    print(f"single-run kernel (simulate)            : {best['single']:10.1f} simulations/s   "
          f"(simulate_batch / single = {best['batch'] / best['single']:.1f}x)")
    print(f"solve_ivp LSODA rtol 1e-6               : {best['ivp']:10.2f} simulations/s")
    for name, label in (("kernel", "batch kernel   / solve_ivp"), ("batch", "simulate_batch / solve_ivp")):
        ratios = per_round[name]
        print(f"  {label}: best / best {best[name] / best['ivp']:5.0f}x, median of rounds "
              f"{np.median(ratios):5.0f}x, lowest round {min(ratios):5.0f}x; "
              f"per round {', '.join(f'{r:.0f}x' for r in ratios)}")
    print(f"peak jerk vs tight adaptive (rtol 1e-10), worst of {len(subset)}: batch {err_batch:.3%}, "
          f"solve_ivp rtol 1e-6 {err_ivp:.3%}")
    isa, width = instruction_set()
    ops = step_operations()
    cores, mhz = os.cpu_count() or 1, cpu_mhz()
    achieved = best["kernel"] * float(np.mean(n_steps)) * ops["flops"] * 1e-9
    peak = peak_gflops(cores, width, mhz)
    print(f"CPU: {cpu_model()} ({mhz:.0f} MHz nominal), {cores} cores; compiled for {isa} "
          f"({width} doubles a vector), {LANES} lanes")
    one, every = measured_peak_gflops(cores)
    print(f"one step: {ops['flops']} flops ({ops.get('div', 0)} of them divisions; bench/flops.py); batch kernel "
          f"{achieved:.1f} GFLOP/s = {achieved / peak:.0%} of the {peak:.0f} GFLOP/s peak "
          f"({cores} cores x {mhz / 1000:.2f} GHz x {width} doubles x 2 FMA units x 2)")
    print(f"measured peak (a loop of independent FMAs, flops.measured_peak_gflops): {one:.1f} GFLOP/s on one core, "
          f"{every:.1f} on {cores} ({every / one:.2f}x); the batch kernel reaches {achieved / every:.0%} of it")
    assert all(abs(s.max_jerk - b.max_jerk) <= 1e-9 * abs(b.max_jerk) for s, b in zip(single, batch))


if __name__ == "__main__":
    main()
