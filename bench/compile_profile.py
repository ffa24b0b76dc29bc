"""Where a first compile goes: the seconds numba spends on each compiled function of one job.

Runs the job in a subprocess with an empty numba cache and a listener on numba's compile
events: each function's own seconds (its compile less that of the functions it compiles on the
way), of which LLVM's (``numba:llvm_lock``), and how many signatures it was compiled for.  Jobs:
``single`` (``simulate``, shock #1's step: the single-run kernel), ``batch`` (``simulate_batch``
of the same car: the batch kernel's plain variant and what it shares with the single run) and
``concepts`` (``simulate_batch`` of a skyhook damper: the concepts' variant).  Compare two trees
by running it with each tree's ``src`` first on ``PYTHONPATH``, back to back.

    python bench/compile_profile.py [single|batch|concepts] [--top 25]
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
import collections, json, sys, time
from numba.core import event

stack, own, llvm, count = [], collections.Counter(), collections.Counter(), collections.Counter()

class _Compile(event.Listener):
    def on_start(self, ev):
        f = getattr(ev.data.get("dispatcher"), "py_func", None)
        name = f"{f.__module__}.{f.__qualname__}" if f is not None else "?"
        stack.append([name, time.perf_counter(), 0.0])
    def on_end(self, ev):
        name, start, inner = stack.pop()
        spent = time.perf_counter() - start
        own[name] += spent - inner
        count[name] += 1
        if stack:
            stack[-1][2] += spent

class _Llvm(event.Listener):
    def on_start(self, ev):
        self.start = time.perf_counter()
    def on_end(self, ev):
        if stack:
            llvm[stack[-1][0]] += time.perf_counter() - self.start

event.register("numba:compile", _Compile())
event.register("numba:llvm_lock", _Llvm())
import smoothride as sr
from smoothride.dampers import SkyhookDamper
from smoothride.thesis.presets import thesis_car

car, road, job = thesis_car(1), sr.Step(0.0254), sys.argv[1]
start = time.perf_counter()
if job == "single":
    sr.simulate(car, road, 0.1)
elif job == "batch":
    sr.simulate_batch([car], road, 0.1)
else:
    sr.simulate_batch([car.with_damper(SkyhookDamper(1000.0, 3000.0))], road, 0.1)
wall = time.perf_counter() - start
rows = [(name, s, llvm[name], count[name]) for name, s in own.most_common()]
json.dump({"wall": wall, "rows": rows}, sys.stdout)
"""


def main() -> None:
    """Run the job cold and print its compiled functions, the costliest first."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("job", nargs="?", default="single", choices=("single", "batch", "concepts"))
    parser.add_argument("--top", type=int, default=25, help="functions listed (the rest summed)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache, "SMOOTHRIDE_QUIET": "1"}
        proc = subprocess.run([sys.executable, "-c", _RUN, args.job], capture_output=True, text=True, env=env,
                              check=True)
    result = json.loads(proc.stdout)
    rows = result["rows"]
    total, total_llvm = sum(r[1] for r in rows), sum(r[2] for r in rows)
    print(f"CPU: {cpu_model()}; job {args.job!r}, cold cache: {result['wall']:.1f} s wall, "
          f"{total:.1f} s compiling {sum(r[3] for r in rows)} functions (LLVM {total_llvm:.1f} s)")
    print(f"{'own s':>7} {'LLVM s':>7} {'times':>5}  function")
    for name, own, llvm, count in rows[: args.top]:
        print(f"{own:7.2f} {llvm:7.2f} {count:5d}  {name}")
    rest = rows[args.top :]
    if rest:
        print(f"{sum(r[1] for r in rest):7.2f} {sum(r[2] for r in rest):7.2f} {sum(r[3] for r in rest):5d}  "
              f"the other {len(rest)} functions")


if __name__ == "__main__":
    main()
