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
"""

from __future__ import annotations

import os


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


_prefer_512_bit_vectors()
