"""The lock of a results folder: one sweep at a time on a folder, across processes and hosts.

The lock is the file ``sweep.lock`` in the folder, made by an atomic link, holding the pid and
host of the process that holds it (and since when).  A second sweep on the folder is refused; a
lock whose process is gone (same host) is stale and taken over.  Within a process the lock is
re-entrant (:func:`locked`).
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import secrets
import socket
import time
from collections.abc import Iterator
from pathlib import Path

from smoothride.errors import ConfigError

#: the lock file of a results folder
LOCK = "sweep.lock"

#: this host in temporary file names (letters, digits and '-'), so that a run cleaning up
#: after a killed one judges only its own host's processes (a results folder may be shared)
HOST = re.sub(r"[^A-Za-z0-9-]", "-", socket.gethostname()) or "host"


def alive(pid: int) -> bool:
    """Whether process ``pid`` of this host exists (an unknowable answer counts as yes).

    Parameters
    ----------
    pid : int
        The process id.

    Returns
    -------
    bool
        False only where the process is known not to exist.
    """
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, ValueError):  # another user's; not a pid here
        return True
    return pid > 0


_HELD: dict[str, str] = {}  # resolved folder -> token of the lock this process holds


def _holder(path: Path) -> dict | None:
    """The lock's content (pid, host, started, token), or None if it cannot be read."""
    try:
        doc = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, ValueError):
        return None
    ok = isinstance(doc, dict) and isinstance(doc.get("pid"), int) and isinstance(doc.get("host"), str)
    return doc if ok else None


@contextlib.contextmanager
def locked(out: Path) -> Iterator[None]:
    """Hold the lock of the results folder ``out`` (re-entrant within a process).

    The lock is the file ``out/sweep.lock``, made by an atomic link, holding this process's pid
    and host.  A lock of a process of this host that is gone is stale and taken over.

    Parameters
    ----------
    out : Path
        The results folder (made if missing).

    Yields
    ------
    None
        While the lock is held.

    Raises
    ------
    ConfigError
        If another sweep holds the folder, or its lock file cannot be read.
    """
    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(f"{out}: cannot make the results folder ({exc.strerror})") from None
    key = str(out.resolve())
    if key in _HELD:
        yield
        return
    path = out / LOCK
    token = _acquire(path)
    _HELD[key] = token
    try:
        yield
    finally:
        del _HELD[key]
        holder = _holder(path)
        if holder is not None and holder.get("token") == token:
            path.unlink(missing_ok=True)


def _acquire(path: Path) -> str:
    token = secrets.token_hex(8)
    me = {"pid": os.getpid(), "host": HOST, "started": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "token": token}
    tmp = path.with_name(f".{path.name}.{HOST}.{os.getpid()}.tmp")
    try:
        tmp.write_text(json.dumps(me))
    except OSError as exc:
        raise ConfigError(f"{path.parent}: cannot write in the results folder ({exc.strerror or exc})") \
            from None
    try:
        for _ in range(5):
            if _create_lock(tmp, path, me):
                return token
            holder = _holder(path)
            if holder is None:
                if not path.exists():
                    continue
                raise ConfigError(f"{path} cannot be read; if no sweep runs on {path.parent}, delete it")
            if holder["host"] != HOST or alive(holder["pid"]):
                raise ConfigError(f"{path.parent} is in use by another sweep (pid {holder['pid']} on "
                                  f"{holder['host']}, since {holder.get('started', '?')}); wait for it to "
                                  f"end, or delete {path} if that sweep is gone")
            _take_over(path, holder)
        raise ConfigError(f"{path.parent}: other sweeps keep taking its lock; run one at a time")
    finally:
        tmp.unlink(missing_ok=True)


def _create_lock(tmp: Path, path: Path, me: dict) -> bool:
    """Make the lock ``path`` from ``tmp`` by a hard link (it appears whole); where the file system
    has no hard links, by an exclusive create.  False if a lock is there."""
    try:
        os.link(tmp, path)
        return True
    except FileExistsError:
        return False
    except OSError:  # no hard links here (some network or FUSE file systems)
        pass
    try:
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
    except FileExistsError:
        return False
    except OSError as exc:
        raise ConfigError(f"{path}: cannot make the lock ({exc.strerror or exc})") from None
    with os.fdopen(fd, "w") as fh:
        fh.write(json.dumps(me))
    return True


def _take_over(path: Path, stale: dict) -> None:
    """Move the stale lock ``stale`` away, unless another process replaced it meanwhile."""
    moved = path.with_name(f".{path.name}.stale.{HOST}.{os.getpid()}")
    try:
        os.replace(path, moved)
    except FileNotFoundError:  # another process took it over first
        return
    if _holder(moved) != stale:  # a fresh lock, not the stale one: put it back
        with contextlib.suppress(OSError):
            os.link(moved, path)
    moved.unlink(missing_ok=True)
