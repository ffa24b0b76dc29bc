"""How the kernels are compiled: numba's options, its vector width and its cache.

Implements no thesis equation.  Every compiled function of smoothride is made by :func:`njit`,
which configures numba (:func:`configure`) on its first call, that is when the first compiled
module is imported (lazily, by the solvers), never by ``import smoothride.kernel``.

Vector width.  On CPUs with AVX-512, LLVM still prefers 256-bit vectors by default; the batch
kernel's loops over cases (:data:`smoothride.kernel.batch.LANES` side by side) run about
1.2-1.3x faster with 512-bit ones (``bench/bench_quarter_car.py``).  :func:`configure`
therefore sets ``numba.config.CPU_FEATURES`` to the host's features plus ``-prefer-256-bit``,
in this process only (child processes, Dask workers included, decide on their own host).  It
changes only how loops are vectorised, not one bit of any result (no fast-math: every lane does
the same IEEE operations either way).  It is left alone when the user chose for numba
(``NUMBA_CPU_FEATURES``, ``NUMBA_CPU_NAME``, ``NUMBA_ENABLE_AVX``, or ``CPU_FEATURES`` set in
code), and ``SMOOTHRIDE_PREFER_512_BIT=0`` turns it off.  It takes effect only if numba has not
made a compiled function in the process yet (numba fixes its CPU features with its first one;
otherwise numba's choice stands).

Lanes.  The batch kernel integrates :func:`batch_lanes` cases side by side: the lane count that
won on each instruction set in ``bench/bench_lanes.py`` (8, 16 and 32 lanes measured on the
same machine compiling for AVX-512 and, with ``NUMBA_CPU_NAME=haswell``, for AVX2 only; see
docs/performance.md), chosen from the features numba compiles for; ``SMOOTHRIDE_LANES``
overrides it (the lane count is part of the cache stamp, so a kernel compiled for another
count is never loaded).

Inlining.  The functions the batch kernel calls inside its loops over lanes (:data:`LANE`) are
compiled by numba once per signature and inlined by LLVM (``forceinline``); numba's own inlining
(``inline="always"``) typed the callee anew at every call and deep-copied its IR block by block
(numba issues #8989 and #9204), which made compiling 1.5-2x slower.  Only
:func:`smoothride.kernel.batch._run_block` is inlined by numba (:data:`BLOCK`), so that its
constant flags prune the other variants' calls before they are compiled.  numba prunes a branch
on an argument's truth only after inlining; a branch on ``arg is None`` it prunes in any
compiled function, which is why the kernels' ``concepts`` is True or None (None compiles the
damper concepts' code out of the orifice and valve runs).

Cache.  numba's on-disk cache checks each function's own source file, not what it imports: the
indices of :mod:`smoothride.kernel.layout`, or the model's functions that the integrators and
the rigid-body kernel compile into themselves.  A kernel compiled before a change of those
would read its arrays at the old indices.  The kernels' cache entries are therefore stamped
with a hash of every kernel source (:class:`KernelSourcesLocator`): an entry compiled from
other sources, by any process and in any cache directory numba uses, is obsolete to numba and
compiled again.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import llvmlite.binding as llvm
import numba
from numba.core import caching, config

#: options of the hot, non-allocating functions.  ``_nrt=False`` drops numba's reference
#: counting of array arguments: with it, every call passing arrays cost ~8 NRT calls (about
#: 55 ns), which made one right-hand-side evaluation ~5x slower than its arithmetic.  These
#: functions must therefore never allocate arrays.
HOT = {"cache": True, "error_model": "numpy", "_nrt": False}
#: the per-case functions the batch kernel calls inside its loops over lanes (a call there would
#: stop vectorisation): compiled by numba once per signature (constant arguments such as the
#: variant's flags and row offsets are literal types of their own) and inlined by LLVM
#: (``forceinline``: LLVM alone would keep them as calls, too large), whose constant folding then
#: prunes what a variant does not use.  Inlined by numba itself instead (``inline="always"``), each
#: was typed anew at every call: the batch kernel's first compile took 1.5-2x as long
LANE = {**HOT, "forceinline": True}
#: a function whose constant flags must prune the calls of other variants before numba compiles
#: them (:func:`smoothride.kernel.batch._run_block`): inlined by numba itself, typed at each call
BLOCK = {**HOT, "inline": "always"}

_KERNEL_DIR = Path(__file__).resolve().parent
_OFF = {"0", "false", "no", "off"}
#: numba's list of cache locators, tried in order (``CacheImpl`` in recent numba, ``_CacheImpl`` before)
_LOCATORS = getattr(caching, "CacheImpl", None) or caching._CacheImpl  # type: ignore[attr-defined]  # older numba


def prefer_512_bit_vectors() -> None:
    """Set ``numba.config.CPU_FEATURES`` to the host's plus ``-prefer-256-bit`` on AVX-512 hosts,
    unless the user chose (see the module docstring)."""
    if os.environ.get("SMOOTHRIDE_PREFER_512_BIT", "1").strip().lower() in _OFF:
        return
    if any(name in os.environ for name in ("NUMBA_CPU_FEATURES", "NUMBA_CPU_NAME", "NUMBA_ENABLE_AVX")):
        return
    # numba's config sets its options as module globals at run time (``_EnvReloader``): mypy cannot see them
    if config.CPU_FEATURES is not None:  # type: ignore[attr-defined]
        return
    try:
        features = llvm.get_host_cpu_features()
    except RuntimeError:  # LLVM cannot read this CPU's features: keep numba's defaults
        return
    if features.get("avx512f", False):
        config.CPU_FEATURES = features.flatten() + ",-prefer-256-bit"  # type: ignore[attr-defined]


#: the batch kernel's lanes on each instruction set (bench/bench_lanes.py, docs/performance.md:
#: 32 won on AVX-512 and on AVX2 code alike; other instruction sets were not measured)
LANES_BY_ISA = {"avx512": 32, "avx2": 32, "other": 32}
#: the lane counts the batch kernel may be compiled with
LANE_CHOICES = (8, 16, 32, 64)


def compiled_features() -> str:
    """The CPU features numba compiles for in this process (after :func:`configure`).

    Returns
    -------
    features : str
        LLVM's feature string, e.g. ``"+avx2,+avx512f,..."``.
    """
    from numba.core.registry import cpu_target

    configure()
    return cpu_target.target_context.codegen().magic_tuple()[2]


def batch_lanes() -> int:
    """The batch kernel's lane count: ``SMOOTHRIDE_LANES`` if set, else :data:`LANES_BY_ISA`
    for the widest vector instructions numba compiles for.

    Returns
    -------
    lanes : int
        Cases integrated side by side.

    Raises
    ------
    ValueError
        When ``SMOOTHRIDE_LANES`` is not one of :data:`LANE_CHOICES`.
    """
    chosen = os.environ.get("SMOOTHRIDE_LANES", "").strip()
    if chosen:
        if chosen not in {str(n) for n in LANE_CHOICES}:
            raise ValueError(f"SMOOTHRIDE_LANES = {chosen!r}: the batch kernel's lanes must be one of "
                             f"{', '.join(map(str, LANE_CHOICES))}")
        return int(chosen)
    features = compiled_features()
    isa = "avx512" if "+avx512f" in features else "avx2" if "+avx2" in features else "other"
    return LANES_BY_ISA[isa]


def kernel_sources_hash() -> str:
    """SHA-256 of every source file of this package, in name order, and of the lane count
    override ``SMOOTHRIDE_LANES`` (the cache stamp).

    Returns
    -------
    digest : str
        The hexadecimal digest.
    """
    lanes = os.environ.get("SMOOTHRIDE_LANES", "").strip().encode()
    return hashlib.sha256(b"".join(f.read_bytes() for f in sorted(_KERNEL_DIR.glob("*.py"))) + lanes).hexdigest()


class KernelSourcesLocator(caching._CacheLocator):
    """numba's own cache locator for a kernel function, stamped with :func:`kernel_sources_hash`
    instead of the function's own file (numba recompiles an entry whose stamp differs).

    Parameters
    ----------
    inner : numba.core.caching._CacheLocator
        numba's own locator for the function, which finds the cache directory.
    """

    _stamp = kernel_sources_hash()

    def __init__(self, inner: caching._CacheLocator) -> None:
        self._inner = inner

    def ensure_cache_path(self) -> None:
        """Make the inner locator's cache directory, as numba's own locator does."""
        self._inner.ensure_cache_path()

    def get_cache_path(self) -> str:
        """The cache directory of the inner locator.

        Returns
        -------
        path : str
            The inner locator's cache directory.
        """
        return self._inner.get_cache_path()

    def get_source_stamp(self) -> str:
        """The stamp numba compares with a cache entry's: the hash of every kernel source.

        Returns
        -------
        stamp : str
            The hash of every kernel source.
        """
        return self._stamp

    def get_disambiguator(self) -> str:
        """The inner locator's disambiguator (which of several same-named functions).

        Returns
        -------
        name : str
            The inner locator's disambiguator.
        """
        return self._inner.get_disambiguator()

    @classmethod
    def from_function(cls, py_func, py_file):
        """A locator for functions defined in this package, ``None`` for any other.

        Parameters
        ----------
        py_func : function
            The function numba compiles.
        py_file : str
            The file it is defined in.

        Returns
        -------
        locator : KernelSourcesLocator or None
            Wrapping the first of numba's own locators that takes it.
        """
        if Path(py_file).resolve().parent != _KERNEL_DIR:
            return None
        for other in _LOCATORS._locator_classes:
            inner = None if other is cls else other.from_function(py_func, py_file)
            if inner is not None:
                return cls(inner)
        return None


def configure() -> None:
    """Configure numba for the kernels, once per process: the vector width, then the cache stamp
    (:class:`KernelSourcesLocator` ahead of numba's own locators)."""
    if KernelSourcesLocator in _LOCATORS._locator_classes:
        return
    prefer_512_bit_vectors()
    _LOCATORS._locator_classes.insert(0, KernelSourcesLocator)


def njit(*args, **options):
    """:func:`numba.njit`, after :func:`configure` (numba fixes its CPU features when it makes
    its first compiled function, so every compiled function of smoothride is made here).

    Parameters
    ----------
    *args : tuple
        As for :func:`numba.njit` (the function, or a signature).
    **options : dict
        numba's options (``cache``, ``error_model``, ...).

    Returns
    -------
    dispatcher : numba dispatcher or decorator
        As :func:`numba.njit` returns.
    """
    configure()
    return numba.njit(*args, **options)
