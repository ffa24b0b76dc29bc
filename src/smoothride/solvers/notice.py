"""Say on stderr when numba compiles a kernel (the first run only): what, about how long, and when done.

Later runs load the kernels from numba's cache and say nothing.  ``SMOOTHRIDE_QUIET=1`` silences it.
"""

from __future__ import annotations

import os
import sys
import time

#: about how long each top-level kernel takes to compile on a 2-core machine [s] (measured, see
#: docs/performance.md); others are announced without an estimate
COMPILE_SECONDS = {"integrate": 8, "_plain_batch": 20, "_extras_batch": 20, "_two_valves_batch": 20,
                   "_concept_batch": 20, "quartic_moduli": 1, "evaluate": 10}
#: the words for a kernel whose function name says little
NAMES = {"_plain_batch": "the batch kernel (orifice and one-valve dampers)",
         "_extras_batch": "the batch kernel (blow-off, friction or lift-off)",
         "_two_valves_batch": "the batch kernel (two valves)", "_concept_batch": "the batch kernel (damper concepts)"}

_installed = False


def announce_compiling() -> None:
    """Install (once per process) the listener that reports numba's compilations on stderr."""
    global _installed  # noqa: PLW0603 - one listener per process, the flag is module state by design
    if _installed or os.environ.get("SMOOTHRIDE_QUIET") == "1":
        return
    from numba.core import event

    class _Notice(event.Listener):
        def __init__(self) -> None:
            self.depth, self.name, self.start = 0, "", 0.0

        def on_start(self, ev) -> None:
            if self.depth == 0:
                dispatcher = ev.data.get("dispatcher")
                self.name = getattr(getattr(dispatcher, "py_func", None), "__name__", "kernel")
                self.start = time.perf_counter()
                about = COMPILE_SECONDS.get(self.name)
                self.name = NAMES.get(self.name, self.name)
                sys.stderr.write(f"smoothride: compiling {self.name} (first run only"
                                 f"{f', about {about} s' if about else ''}) ...\n")
                sys.stderr.flush()
            self.depth += 1

        def on_end(self, ev) -> None:
            self.depth -= 1
            if self.depth == 0:
                sys.stderr.write(f"smoothride: compiled {self.name} in {time.perf_counter() - self.start:.0f} s\n")
                sys.stderr.flush()

    event.register("numba:compile", _Notice())
    _installed = True
