"""The floating-point work of one batch-kernel step, counted, and the machine's peak rate.

``python bench/flops.py`` prints the operations of one RK4 step of shock #1 (what the batch
kernel does per case and step: the four right-hand sides with their road heights, RK4's
combination, the event test and the metrics' update), counted by running the kernel's own
Python source (numba's JIT disabled) on numbers that count what is done to them, at a state
in the middle of a step response with the valve free (the common case).  It is imported by
``bench_quarter_car.py`` to print the achieved GFLOP/s against the peak.

Each add, subtract, multiply and divide is one flop (an FMA the compiler makes of a multiply
and an add is two, as peak figures count it); divisions are listed on their own, as they cost
far more than one slot of the FMA units; comparisons and the few library calls (``tanh``,
``sin``) are listed but not counted as flops.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections import Counter

_COUNT: Counter = Counter()


class Counted(float):
    """A float that counts the arithmetic done with it (results are Counted again)."""

    def _op(self, name, other, fn):
        _COUNT[name] += 1
        return Counted(fn(float(self), float(other)))

    def __add__(self, o): return self._op("add", o, lambda a, b: a + b)
    def __radd__(self, o): return self._op("add", o, lambda a, b: b + a)
    def __sub__(self, o): return self._op("add", o, lambda a, b: a - b)
    def __rsub__(self, o): return self._op("add", o, lambda a, b: b - a)
    def __mul__(self, o): return self._op("mul", o, lambda a, b: a * b)
    def __rmul__(self, o): return self._op("mul", o, lambda a, b: b * a)
    def __truediv__(self, o): return self._op("div", o, lambda a, b: a / b)
    def __rtruediv__(self, o): return self._op("div", o, lambda a, b: b / a)
    def __pow__(self, o): return self._op("pow", o, lambda a, b: a**b)
    def __neg__(self): return Counted(-float(self))
    def __abs__(self): return Counted(abs(float(self)))

    def _cmp(self, o, fn):
        _COUNT["compare"] += 1
        return fn(float(self), float(o))

    def __lt__(self, o): return self._cmp(o, lambda a, b: a < b)
    def __le__(self, o): return self._cmp(o, lambda a, b: a <= b)
    def __gt__(self, o): return self._cmp(o, lambda a, b: a > b)
    def __ge__(self, o): return self._cmp(o, lambda a, b: a >= b)
    __hash__ = float.__hash__


def _counted(values):
    import numpy as np

    return np.array([Counted(v) for v in values], dtype=object)


def _count_in_this_process() -> dict:
    """Count one step (run with NUMBA_DISABLE_JIT=1)."""
    import math

    import numpy as np

    import smoothride as sr
    from smoothride.kernel import events, metrics, rk4
    from smoothride.kernel.layout import N_METRICS, N_OUTPUTS
    from smoothride.solvers import fixed_step
    from smoothride.thesis.presets import thesis_car

    for name in ("tanh", "sin", "cos", "sqrt", "copysign"):
        real = getattr(math, name)

        def counted(*args, _real=real, _name=name):
            _COUNT[_name] += 1
            return Counted(_real(*(float(a) for a in args)))

        setattr(math, name, counted)
    car, road, dt = thesis_car(1), sr.Step(0.0254), 1.0 / 3197
    times, states, modes, p, rt, rz = fixed_step.run(car, road, 0.1, dt, 1)
    k = int(np.argmax(modes[:, 0] == 0)) or len(times) // 2  # a state with the valve free
    t, s = float(times[k]), _counted(states[k])
    mode = modes[k].copy()
    pc, n = _counted(p), len(s)
    k1, k2, k3, k4, tmp, out, ds = (_counted(np.zeros(n)) for _ in range(7))
    o = _counted(np.zeros(N_OUTPUTS))
    rk4.evaluate(t, s, mode, pc, rt, rz, k1, o)
    _COUNT.clear()
    rk4.rk4_step(t, s, mode, dt, pc, rt, rz, out, k1, k2, k3, k4, tmp, o, ds)
    events.has_event(o, 0, out, 0, mode, 0, pc, 0, 1, False, False)
    met = _counted(np.zeros(N_METRICS))
    metrics.metrics_update(met, 0, 1, t + dt, out, 0, o, 0, pc, 0)
    return dict(_COUNT)


def step_operations() -> dict:
    """The operations of one step (see the module docstring), counted in a subprocess.

    Returns
    -------
    counts : dict
        ``add`` (adds and subtracts), ``mul``, ``div``, ``compare``, the library calls, and
        ``flops`` = add + mul + div [-].
    """
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1", "SMOOTHRIDE_QUIET": "1"}
    code = "import json, sys; sys.path.insert(0, %r); import flops; print(json.dumps(flops._count_in_this_process()))"
    done = subprocess.run([sys.executable, "-c", code % os.path.dirname(os.path.abspath(__file__))], env=env,
                          capture_output=True, text=True, check=True)
    counts = json.loads(done.stdout.strip().splitlines()[-1])
    counts["flops"] = counts.get("add", 0) + counts.get("mul", 0) + counts.get("div", 0)
    return counts


def cpu_mhz() -> float:
    """The clock the kernel reports for the first core [MHz] (nominal; turbo may be higher)."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("cpu MHz"):
                    return float(line.split(":", 1)[1])
    except OSError:
        pass
    return float("nan")


def instruction_set() -> tuple[str, int]:
    """The widest vector instruction set numba compiles for here, and its doubles per vector."""
    from smoothride.kernel.compiler import compiled_features

    features = compiled_features()
    if "+avx512f" in features:
        return "AVX-512", 8
    if "+avx2" in features:
        return "AVX2", 4
    if "+avx" in features:
        return "AVX", 4
    return "SSE2", 2


def peak_gflops(cores: int, doubles_per_vector: int, mhz: float, fma_units: int = 2) -> float:
    """Double-precision peak [GFLOP/s]: cores x clock x doubles per vector x FMA units x 2."""
    return cores * mhz * 1e-3 * doubles_per_vector * fma_units * 2


def measured_peak_gflops(cores: int, seconds: float = 0.3, rounds: int = 3) -> tuple[float, float]:
    """The double-precision rate of a loop of nothing but independent FMAs on L1 data, on one
    core and on ``cores`` cores at once (best of ``rounds``, each about ``seconds`` long).

    What this machine delivers to compiled code, beside :func:`peak_gflops`' data-sheet figure: a
    virtual machine's cores may share physical cores (hyper-threads) or be shared with other
    guests, and a core may run AVX-512 at a lower clock.  64 accumulators (8 chains of 512-bit
    FMAs, 16 of 256-bit) cover the FMA units' latency.

    Parameters
    ----------
    cores : int
        Cores to run on at once (at most numba's thread count) [-].
    seconds : float
        Length of each round [s].
    rounds : int
        Rounds of each measurement, the best kept [-].

    Returns
    -------
    one_core, all_cores : float
        GFLOP/s on one core and on ``cores`` [GFLOP/s].
    """
    import time

    import numba
    import numpy as np
    from numba import njit, prange

    @njit(fastmath=True)
    def fmas(a, n):
        acc = np.zeros(64)
        for _ in range(n):
            for i in range(64):
                acc[i] = acc[i] * 0.9999999 + a[i]
        return acc.sum()

    @njit(parallel=True)
    def spread(a, n, jobs):
        out = np.zeros(jobs)
        for j in prange(jobs):
            out[j] = fmas(a, n)
        return out

    from smoothride.kernel.compiler import configure

    configure()  # the vector width the kernels are compiled for (512-bit where AVX-512 is)
    a = np.random.default_rng(0).random(64)
    spread(a, 10, 1)
    n = 1000
    while True:  # calibrate n to about ``seconds`` on one core
        t = time.perf_counter()
        spread(a, n, 1)
        if time.perf_counter() - t > seconds / 4:
            break
        n *= 4
    n = int(n * seconds / max(time.perf_counter() - t, 1e-9))
    rates = []
    for jobs in (1, min(cores, numba.config.NUMBA_NUM_THREADS)):
        numba.set_num_threads(jobs)
        best = 0.0
        for _ in range(rounds):
            t = time.perf_counter()
            spread(a, n, jobs)
            best = max(best, 2.0 * 64 * n * jobs / (time.perf_counter() - t) * 1e-9)
        rates.append(best)
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    return rates[0], rates[1]


if __name__ == "__main__":
    c = step_operations()
    print(f"one batch-kernel step of shock #1 (valve free): {c['flops']} flops "
          f"({c.get('add', 0)} add/sub, {c.get('mul', 0)} mul, {c.get('div', 0)} div), "
          f"{c.get('compare', 0)} comparisons, calls: "
          + ", ".join(f"{k} {v}" for k, v in c.items() if k in ("tanh", "sin", "cos", "sqrt", "copysign", "pow")))
