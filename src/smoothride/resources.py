"""What a run will need, estimated before anything is allocated, and refused above a limit.

The limit is half the memory available when the run starts, or ``SMOOTHRIDE_MEMORY_LIMIT``
(a size with units, e.g. ``"4 GiB"``, or bytes), or the ``memory_limit`` a caller passes
(``--memory-limit`` on the command line).
"""

from __future__ import annotations

import os
import platform

from smoothride.errors import ParameterError, ResourceLimitError

#: bytes per stored float
FLOAT_BYTES = 8


def cpu_model() -> str:
    """The CPU's model name (Linux ``/proc/cpuinfo``; else what :mod:`platform` knows), printed
    with every speed figure.

    Returns
    -------
    str
        The model name, or ``"unknown CPU"``.
    """
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine() or "unknown CPU"


def available_memory() -> int:
    """Memory available to a new allocation [bytes] (Linux ``MemAvailable``; else physical memory).

    Returns
    -------
    int
        Bytes.
    """
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return 8 * 1024**3


def parse_size(text: str | int | float, name: str = "memory_limit") -> int:
    """A memory size as bytes: ``"4 GiB"``, ``"500 MB"``, ``"2e9"``, or a number of bytes.

    Parameters
    ----------
    text : str or number
        The size.
    name : str
        The option or setting, for errors.

    Returns
    -------
    int
        Bytes (> 0).
    """
    units = {"": 1, "b": 1, "kb": 10**3, "mb": 10**6, "gb": 10**9, "tb": 10**12,
             "kib": 2**10, "mib": 2**20, "gib": 2**30, "tib": 2**40}
    raw = str(text).strip().lower()
    number = raw.rstrip("abcdefghijklmnopqrstuvwxyz ").strip()
    unit = raw[len(number):].strip()
    try:
        value = float(number) * units[unit]
    except (ValueError, KeyError):
        raise ParameterError(f"{name} = {text!r} is not a memory size such as '4 GiB' or '500 MB'") from None
    if not 0 < value < 2**63:
        raise ParameterError(f"{name} = {text!r} must be a positive size")
    return int(value)


def memory_limit(limit: str | int | float | None = None) -> int:
    """The memory a run may take [bytes]: ``limit``, else ``SMOOTHRIDE_MEMORY_LIMIT``, else half the
    memory available now.

    Parameters
    ----------
    limit : str, number or None
        An explicit limit (see :func:`parse_size`).

    Returns
    -------
    int
        Bytes.
    """
    if limit is not None:
        return parse_size(limit)
    env = os.environ.get("SMOOTHRIDE_MEMORY_LIMIT")
    if env:
        return parse_size(env, "SMOOTHRIDE_MEMORY_LIMIT")
    return available_memory() // 2


def _size(n: float) -> str:
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{n:.0f} B"


def check_memory(n_bytes: float, what: str, advice: str, limit: str | int | float | None = None) -> None:
    """Refuse a run that would need more than :func:`memory_limit`.

    Parameters
    ----------
    n_bytes : float
        The estimate [bytes].
    what : str
        What needs it (e.g. "the time histories of 3 runs: 1.2e9 samples x 30 signals").
    advice : str
        How to ask for less.
    limit : str, number or None
        An explicit limit.

    Raises
    ------
    ResourceLimitError
        When the estimate exceeds the limit.
    """
    allowed = memory_limit(limit)
    if not n_bytes <= allowed:
        raise ResourceLimitError(f"{what} would need {_size(n_bytes)}, more than the limit of {_size(allowed)} "
                                 f"(half the memory available, SMOOTHRIDE_MEMORY_LIMIT or memory_limit): {advice}",
                                 parameter="memory_limit")
