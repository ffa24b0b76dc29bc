"""The compiled kernels (numba): the model right-hand sides and the integrators.

Vector width.  On CPUs with AVX-512, LLVM still prefers 256-bit vectors by default; the batch
kernel's loops over cases (:data:`smoothride.kernel.quarter_car.LANES` side by side) run about
1.2-1.3x faster with 512-bit ones (``bench/bench_quarter_car.py``).  Importing this package
therefore asks numba for them, by setting ``NUMBA_CPU_FEATURES`` to the host's features plus
``-prefer-256-bit`` before anything is compiled.  It changes only how loops are vectorised, not
one bit of any result (no fast-math: every lane does the same IEEE operations either way).  It
is left alone when the user has set ``NUMBA_CPU_FEATURES`` or ``NUMBA_CPU_NAME`` themselves,
and ``SMOOTHRIDE_PREFER_512_BIT=0`` turns it off.  It takes effect only if numba has not yet
compiled anything in the process (then numba's own choice stands).

Cache.  numba's on-disk cache is keyed on each function's own source file, not on what it
imports: the constants of :mod:`smoothride.kernel.layout`, or the quarter car's functions that
the rigid-body kernel compiles into itself.  Code compiled before a change of those would read
its arrays at the old indices, or run the old physics.  Importing this package therefore drops
the cached kernels next to the sources unless every kernel source is the one they were compiled
from (a hash of them in ``__pycache__/sources.sha256``).
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path


def _prefer_512_bit_vectors() -> None:
    if os.environ.get("SMOOTHRIDE_PREFER_512_BIT", "1") == "0":
        return
    if "NUMBA_CPU_FEATURES" in os.environ or "NUMBA_CPU_NAME" in os.environ:
        return
    import llvmlite.binding as llvm

    try:
        features = llvm.get_host_cpu_features()
    except RuntimeError:  # LLVM cannot read this CPU's features: keep numba's defaults
        return
    if features.get("avx512f", False):
        os.environ["NUMBA_CPU_FEATURES"] = features.flatten() + ",-prefer-256-bit"


def _drop_caches_of_other_sources() -> None:
    here = Path(__file__).parent
    cache = here / "__pycache__"
    stamp = cache / "sources.sha256"
    digest = hashlib.sha256(b"".join(f.read_bytes() for f in sorted(here.glob("*.py")))).hexdigest()
    try:
        if stamp.read_text() == digest:
            return
    except OSError:
        pass
    try:
        for compiled in cache.glob("*.nb[ic]"):
            compiled.unlink(missing_ok=True)
        cache.mkdir(exist_ok=True)
        stamp.write_text(digest)
    except OSError:  # a read-only install: numba keeps its cache elsewhere, compiled from these files
        pass


_prefer_512_bit_vectors()
_drop_caches_of_other_sources()
