"""Run a study chunk by chunk, writing one Parquet file per chunk atomically; verify what is there.

A results folder holds ``manifest.json`` and ``chunks/chunk-NNNNNN.parquet``.  The manifest
records the study, its hash (:attr:`~smoothride.studies.spec.Study.digest`: the definition, the
content of every file it names, the package and kernel versions), every column's unit, and for
each chunk written its case range, row count and the SHA-256 of its bytes.  Each chunk carries
the study's hash, its case range and the units in its Parquet schema metadata too.

Re-running the same command resumes.  Every chunk the manifest lists is verified (its bytes
against their hash); one that is damaged, missing, or not listed is computed again.  A manifest
that cannot be read is rebuilt from the study and the chunks that pass a reading check (their
metadata, columns, rows and case range); a folder of another study is refused.  Only chunks the
manifest lists are results: other files in ``chunks/`` are ignored (:func:`read_results`).
A chunk is written whole, by rename, or not at all; the manifest too, at most once every
:data:`MANIFEST_SECONDS` while a run lasts and when it ends however it ends (a killed run's
last chunks not yet listed are computed again: at most that long of work).  A lock file (pid and
host) keeps two sweeps off one folder; a lock whose process is gone (same host) is taken over.
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import json
import math
import os
import re
import secrets
import socket
import threading
import time
import warnings
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any

from smoothride.errors import ConfigError, ParameterError, SchedulerError
from smoothride.studies.cases import check, columns, compute_chunk, job
from smoothride.studies.spec import Study

#: the manifest's layout; a manifest of another format is rebuilt
FORMAT = 2
MANIFEST = "manifest.json"
LOCK = "sweep.lock"
#: the least time between two writes of the manifest during a run [s]: rewriting it after every
#: chunk cost O(chunks^2) (10^7 cases in chunks of 5000: 2000 writes of up to 460 KB, 16 s of JSON)
MANIFEST_SECONDS = 1.0
#: the chunk files, and nothing else, for a glob (pandas, DuckDB): six digits, no stray copy
CHUNK_GLOB = "chunk-[0-9][0-9][0-9][0-9][0-9][0-9].parquet"
#: the key of smoothride's entry in a chunk's Parquet schema metadata
_METADATA_KEY = b"smoothride"


def chunk_path(out: Path, index: int) -> Path:
    """The file of chunk ``index`` in the results folder ``out``.

    Parameters
    ----------
    out : Path
        The results folder.
    index : int
        The chunk's number.

    Returns
    -------
    Path
        ``out/chunks/chunk-NNNNNN.parquet``.
    """
    return out / "chunks" / f"chunk-{index:06d}.parquet"


#: this host in temporary file names (letters, digits and '-'), so that a run cleaning up
#: after a killed one judges only its own host's processes (a results folder may be shared)
_HOST = re.sub(r"[^A-Za-z0-9-]", "-", socket.gethostname()) or "host"
_TEMPORARY = re.compile(r"\.chunk-[0-9]+\.parquet\.(?P<host>[A-Za-z0-9-]+)\.(?P<pid>[0-9]{1,10})\.tmp")


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _write_bytes_atomic(data: bytes, path: Path) -> None:
    """Write ``data`` to ``path`` via a temporary file, fsync and rename (and fsync the folder)."""
    tmp = path.with_name(f".{path.name}.{_HOST}.{os.getpid()}.tmp")
    try:
        with open(tmp, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
        dir_fd = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(dir_fd)
        finally:
            os.close(dir_fd)
    except OSError as exc:  # a full disk, a read-only folder: the chunk is not written, nothing lost
        tmp.unlink(missing_ok=True)
        raise ConfigError(f"{path}: cannot write ({exc.strerror or exc})") from None


def _remove_stale_temporaries(chunks: Path) -> None:
    """Delete the temporary files of writes that a killed run left half done on this host
    (their process, named in the file name, is gone).  Other hosts' files and files of
    another form are left alone; this process has written nothing yet, so its own are stale."""
    for tmp in chunks.glob(".chunk-*.tmp"):
        match = _TEMPORARY.fullmatch(tmp.name)
        if match and match["host"] == _HOST:
            pid = int(match["pid"])
            if pid == os.getpid() or not _alive(pid):
                tmp.unlink(missing_ok=True)


def _alive(pid: int) -> bool:
    """Whether process ``pid`` of this host exists (an unknowable answer counts as yes)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, ValueError):  # another user's; not a pid here
        return True
    return pid > 0


# --------------------------------------------------------------------------- the lock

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
    me = {"pid": os.getpid(), "host": _HOST, "started": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "token": token}
    tmp = path.with_name(f".{path.name}.{_HOST}.{os.getpid()}.tmp")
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
            if holder["host"] != _HOST or _alive(holder["pid"]):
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
    moved = path.with_name(f".{path.name}.stale.{_HOST}.{os.getpid()}")
    try:
        os.replace(path, moved)
    except FileNotFoundError:  # another process took it over first
        return
    if _holder(moved) != stale:  # a fresh lock, not the stale one: put it back
        with contextlib.suppress(OSError):
            os.link(moved, path)
    moved.unlink(missing_ok=True)


# --------------------------------------------------------------------------- the manifest


def _new_manifest(study: Study) -> dict:
    fingerprint = study.fingerprint
    inputs = {key: {"path": study.raw[key.split(".")[0]][key.split(".")[1]], "resolved": path, "sha256": sha}
              for key, path, sha in study.inputs}
    return {"format": FORMAT, "study": study.raw, "hash": study.digest, "version": fingerprint["version"],
            "kernel": fingerprint["kernel"], "definition": fingerprint["definition"], "inputs": inputs,
            "n_cases": study.n_cases, "n_chunks": study.n_chunks, "chunk_size": study.chunk_size,
            "parameters": list(study.names), "metrics": list(study.metrics),
            "seed": study.raw.get("study", {}).get("seed", 0), "units": columns(study), "chunks": []}


class _Unreadable(Exception):
    """The manifest is missing, not JSON, or not a manifest of this format."""


_KINDS = {list: "a list", int: "an integer", dict: "a table"}


def _read_manifest(out: Path) -> dict:
    path = out / MANIFEST
    try:
        doc = json.loads(path.read_bytes())
    except FileNotFoundError:
        raise _Unreadable("missing") from None
    except (OSError, ValueError) as exc:  # UnicodeDecodeError and JSONDecodeError are ValueErrors
        raise _Unreadable(f"not a JSON manifest: {exc}") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("hash"), str):
        raise _Unreadable("not a manifest (no study hash)")
    if doc.get("format", 1) != FORMAT:
        raise ConfigError(f"{out} holds results written by another smoothride (manifest format "
                          f"{doc.get('format', 1)!r}, this one writes {FORMAT}); use another --out folder")
    needed = (("chunks", list), ("n_cases", int), ("n_chunks", int), ("chunk_size", int), ("units", dict))
    for key, kind in needed:
        if not isinstance(doc.get(key), kind):
            raise _Unreadable(f"its {key!r} is missing or not {_KINDS[kind]}")
    return doc


def _write_manifest(out: Path, manifest: dict, entries: dict[int, dict]) -> None:
    manifest["chunks"] = [entries[i] for i in sorted(entries)]
    _write_bytes_atomic(json.dumps(manifest, indent=1).encode(), out / MANIFEST)


def _entry(study_or_manifest, index: int, data: bytes) -> dict:
    lo, hi = _case_range(study_or_manifest, index)
    return {"index": index, "file": f"chunks/{chunk_path(Path(), index).name}", "cases": [lo, hi],
            "rows": hi - lo, "sha256": _sha256(data), "bytes": len(data)}


def _case_range(study_or_manifest, index: int) -> tuple[int, int]:
    if isinstance(study_or_manifest, Study):
        size, n = study_or_manifest.chunk_size, study_or_manifest.n_cases
    else:
        size, n = study_or_manifest["chunk_size"], study_or_manifest["n_cases"]
    return index * size, min((index + 1) * size, n)


def _listed(manifest: dict) -> dict[int, dict]:
    """The manifest's chunk entries that are well formed and fit its study's case ranges."""
    entries = {}
    for e in manifest["chunks"]:
        try:
            index, cases, rows, sha = e["index"], e["cases"], e["rows"], e["sha256"]
            lo, hi = _case_range(manifest, index)
            fits = 0 <= index < manifest["n_chunks"] and cases == [lo, hi] and rows == hi - lo
        except (TypeError, KeyError, ValueError):
            continue
        if fits and isinstance(sha, str):
            entries[index] = e
    return entries


def _verified(out: Path, manifest: dict) -> Iterator[tuple[int, dict, bytes | None]]:
    """``(index, entry, bytes)`` of each chunk the manifest lists, ``bytes`` None where the file is
    missing or not the bytes recorded (damaged)."""
    for index, e in sorted(_listed(manifest).items()):
        try:
            data = chunk_path(out, index).read_bytes()
        except OSError:
            yield index, e, None
            continue
        intact = len(data) == e.get("bytes", len(data)) and _sha256(data) == e["sha256"]
        yield index, e, data if intact else None


def _chunk_metadata(data: bytes):
    """``(smoothride's metadata, the Parquet file)`` of a chunk's bytes; raises on damage."""
    import pyarrow.parquet as pq

    parquet = pq.ParquetFile(io.BytesIO(data))
    meta = (parquet.schema_arrow.metadata or {}).get(_METADATA_KEY)
    return (None if meta is None else json.loads(meta)), parquet


def _recovered(out: Path, study: Study) -> dict[int, dict]:
    """Entries of the chunk files in ``out`` that pass a reading check for ``study``: the study's
    hash, chunk number and case range in the metadata; the columns, the rows, the case numbers
    and the parameter values of the study.  A chunk of another study is refused."""
    import numpy as np

    entries = {}
    names = list(columns(study))
    for index in range(study.n_chunks):
        path = chunk_path(out, index)
        try:
            data = path.read_bytes()
        except OSError:
            continue
        cases, rows = study.chunk(index)
        try:
            meta, parquet = _chunk_metadata(data)
            if meta is None:
                raise ConfigError(f"{out} holds Parquet files that this smoothride did not write "
                                  f"({path.name}); use another --out folder")
            if meta.get("study") != study.digest:
                raise ConfigError(f"{out} holds the results of another study ({path.name}: hash "
                                  f"{str(meta.get('study'))[:12]}); use another --out folder")
            frame = parquet.read().to_pandas()
            ok = (meta.get("chunk") == index and meta.get("cases") == [int(cases[0]), int(cases[-1]) + 1]
                  and list(frame.columns) == names and len(frame) == len(cases)
                  and np.array_equal(frame["case"].to_numpy(), cases)
                  and np.array_equal(frame[list(study.names)].to_numpy(dtype=float), rows))
        except ConfigError:
            raise
        except Exception:  # noqa: BLE001 - a damaged file, whatever pyarrow makes of it: recomputed
            ok = False
        if ok:
            entries[index] = _entry(study, index, data)
    return entries


def _refuse_other_study(out: Path, old: dict, study: Study) -> None:
    """Refuse ``out`` if its manifest ``old`` is of another study than ``study``, saying what changed."""
    if old["hash"] == study.digest:
        return
    new = _new_manifest(study)
    if old.get("definition") != new["definition"]:
        why = "the study's definition differs"
    elif old.get("inputs", {}).keys() != new["inputs"].keys():
        why = "the study names other files"
    elif changed := [f"{key} ({new['inputs'][key]['path']})" for key in new["inputs"]
                     if old["inputs"][key].get("sha256") != new["inputs"][key]["sha256"]]:
        why = f"{', '.join(changed)} changed since these results were computed"
    elif old.get("version") != new["version"]:
        why = f"they were computed by smoothride {old.get('version')}, this is {new['version']}"
    else:
        why = "they were computed with other kernel sources"
    raise ConfigError(f"{out} holds the results of another study (hash {old['hash'][:12]}): {why}; "
                      f"use another --out folder")


def prepare(study: Study, out: Path) -> list[int]:
    """Create or check the results folder and verify its chunks; return the chunks to compute.

    Parameters
    ----------
    study : Study
        The study.
    out : Path
        The results folder.

    Returns
    -------
    list of int
        The chunks that are missing, damaged or not listed in the manifest, in order.

    Raises
    ------
    ConfigError
        If ``out`` holds the results of another study (or of this study with changed files, or
        from another package or kernel version), or another sweep holds it.
    """
    return _prepare(study, Path(out))[2]


def _prepare(study: Study, out: Path) -> tuple[dict, dict[int, dict], list[int]]:
    """``(manifest, its verified entries, chunks to compute)``; the manifest is written if it changed.
    The base car and the road are built first: a study that cannot run is refused before any folder is made."""
    check(study)
    with locked(out):
        try:
            (out / "chunks").mkdir(exist_ok=True)
        except OSError as exc:
            raise ConfigError(f"{out / 'chunks'}: cannot make the folder ({exc.strerror})") from None
        _remove_stale_temporaries(out / "chunks")
        try:
            old = _read_manifest(out)
        except _Unreadable:
            old = None
        if old is not None:
            _refuse_other_study(out, old, study)
            entries = {i: e for i, e, data in _verified(out, old) if data is not None}
        else:  # missing or unreadable: rebuilt from the chunks that pass the reading check
            entries = _recovered(out, study)
        manifest = _new_manifest(study)
        manifest["chunks"] = [entries[i] for i in sorted(entries)]
        if manifest != old:
            _write_manifest(out, manifest, entries)
    return manifest, entries, [i for i in range(study.n_chunks) if i not in entries]


# --------------------------------------------------------------------------- executors


class InProcess:
    """Chunks one after another in this process; each uses the batch kernel on all cores."""

    def start(self) -> None:
        """Nothing to start."""

    def map(self, raw_json: str, indices: Iterable[int]) -> Iterator[tuple[int, object]]:
        """Compute the chunks ``indices`` of the study ``raw_json`` (:func:`~smoothride.studies.cases.job`).

        Parameters
        ----------
        raw_json : str
            The study as JSON text.
        indices : iterable of int
            The chunks to compute.

        Yields
        ------
        tuple
            ``(index, pandas.DataFrame)`` for each chunk, as it is done.
        """
        for i in indices:
            yield i, compute_chunk(raw_json, i)

    def close(self) -> None:
        """Nothing to close."""


#: how long to wait, by default, for a Dask scheduler to answer [s]
CONNECT_TIMEOUT = 10.0


class Dask:
    """Chunks as tasks on a Dask cluster: an existing scheduler, or a local one of ``workers``.

    The options are checked when it is made; the scheduler is connected to (or the local
    cluster started) by :meth:`start`, which :func:`run` calls only when chunks are missing.
    Lost workers' tasks are recomputed by the scheduler; results are written by this process,
    so a chunk is never written twice with different contents.

    Parameters
    ----------
    scheduler : str or None
        The scheduler's address, ``tcp://HOST:PORT`` (or ``HOST:PORT``, tls://...).
    workers : int or None
        Worker processes of a local cluster (when no scheduler is given): 1 or more; 2 if None.
    connect_timeout : float
        How long to wait for the scheduler to answer [s]: finite and > 0.

    Raises
    ------
    ConfigError
        If Dask is not installed; SchedulerError (a ConfigError) if the address is malformed.
    ParameterError
        If ``workers`` or ``connect_timeout`` is out of range.
    """

    def __init__(self, scheduler: str | None = None, workers: int | None = None,
                 connect_timeout: float = CONNECT_TIMEOUT):
        try:
            import dask.distributed  # noqa: F401
        except ImportError:
            raise ConfigError("Dask is not installed: pip install 'smoothride[distributed]'") from None
        if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
            raise ParameterError(f"workers = {workers!r} must be an integer >= 1 (worker processes)")
        try:
            ok = math.isfinite(connect_timeout) and connect_timeout > 0
        except TypeError:
            ok = False
        if not ok:
            raise ParameterError(f"connect_timeout = {connect_timeout!r} s must be a finite number of "
                                 f"seconds > 0")
        self.scheduler = None if scheduler is None else _scheduler_address(scheduler)
        self.workers, self.connect_timeout = workers, float(connect_timeout)
        # a dask.distributed Client and LocalCluster once started (dask is untyped here)
        self.client: Any = None
        self._cluster: Any = None

    def start(self) -> None:
        """Connect to the scheduler (within ``connect_timeout``) or start the local cluster; once.

        Raises
        ------
        SchedulerError
            If the scheduler's host cannot be resolved, it refuses the connection, or it does not
            answer within ``connect_timeout``.
        """
        if self.client is not None:
            return
        if self.scheduler is not None:
            self.client = _connect(self.scheduler, self.connect_timeout)
            return
        from dask.distributed import Client, LocalCluster

        self._cluster = LocalCluster(n_workers=self.workers or 2, threads_per_worker=1, processes=True,
                                     dashboard_address=None)
        self.client = Client(self._cluster)

    def map(self, raw_json: str, indices: Iterable[int]) -> Iterator[tuple[int, object]]:
        """Compute the chunks ``indices`` of the study ``raw_json`` as tasks (started first if needed).

        Parameters
        ----------
        raw_json : str
            The study as JSON text (:func:`~smoothride.studies.cases.job`).
        indices : iterable of int
            The chunks to compute.

        Yields
        ------
        tuple
            ``(index, pandas.DataFrame)`` for each chunk, as it is done.
        """
        from dask.distributed import as_completed

        indices = list(indices)
        if not indices:
            return
        self.start()
        futures = {self.client.submit(compute_chunk, raw_json, i, pure=False, retries=3,
                                      key=f"chunk-{i}-{time.time_ns()}"): i for i in indices}
        for future in as_completed(futures):
            yield futures[future], future.result()

    def close(self) -> None:
        """Close the client and the local cluster, if started."""
        if self.client is not None:
            self.client.close()
        if self._cluster is not None:
            self._cluster.close()
        self.client = self._cluster = None


def executor(scheduler: str | None = None, workers: int | None = None,
             connect_timeout: float = CONNECT_TIMEOUT):
    """The executor of a sweep: :class:`Dask` if a scheduler or workers are given, else :class:`InProcess`.

    Parameters
    ----------
    scheduler : str or None
        A Dask scheduler's address.
    workers : int or None
        Worker processes of a local Dask cluster.
    connect_timeout : float
        How long to wait for the scheduler [s].

    Returns
    -------
    InProcess or Dask
        Not started yet (nothing is connected to or started until :func:`run` needs it).
    """
    if scheduler is None and workers is None:
        return InProcess()
    return Dask(scheduler, workers, connect_timeout)


def _scheduler_address(address: str) -> str:
    """``address`` if it is a well-formed Dask address, else a ConfigError naming it."""
    from distributed.comm.addressing import parse_address, parse_host_port
    from distributed.comm.registry import get_backend

    if not isinstance(address, str) or not address.strip():
        raise SchedulerError(f"scheduler = {address!r} is not a Dask scheduler address (tcp://HOST:PORT)")
    try:
        scheme, location = parse_address(address.strip())
        get_backend(scheme)  # a ValueError naming the known schemes
        if scheme in ("tcp", "tls", "ws", "wss"):
            host, port = parse_host_port(location)
            if not host or not 0 < int(port) < 65536:
                raise ValueError(f"port {port} is not in 1..65535" if host else "no host")
    except (ValueError, TypeError) as exc:
        raise SchedulerError(f"scheduler = {address!r} is not a Dask scheduler address (tcp://HOST:PORT): "
                             f"{exc}") from None
    return address.strip()


def _connect(address: str, timeout: float):
    """A ``dask.distributed.Client`` of the scheduler at ``address``, or a ConfigError within
    ``timeout`` seconds (a host that cannot be resolved, a refused connection, a silence).

    A TCP scheduler greets a new connection at once; one that does not is refused before any
    client is made.  The client is made in a thread, so that no server keeps this one waiting."""
    from distributed import Client
    from distributed.comm.addressing import parse_address, parse_host_port

    deadline = time.monotonic() + timeout
    scheme, location = parse_address(address)
    if scheme in ("tcp", "tls", "ws", "wss"):
        host, port = parse_host_port(location)
        _probe(address, host, int(port), scheme == "tcp", timeout, deadline)
    made: dict = {}

    def make() -> None:
        try:
            made["client"] = Client(address, timeout=max(deadline - time.monotonic(), 0.1))
        except Exception as exc:  # noqa: BLE001 - reported below as one line
            made["error"] = exc

    thread = threading.Thread(target=make, name="smoothride-dask-connect", daemon=True)
    thread.start()
    thread.join(max(deadline - time.monotonic(), 0.0) + 1.0)
    if "client" in made:
        return made["client"]
    if "error" in made:
        raise SchedulerError(f"scheduler {address}: cannot connect ({made['error']})")
    raise SchedulerError(f"scheduler {address} did not answer within {timeout:g} s (--connect-timeout)")


def _probe(address: str, host: str, port: int, greets: bool, timeout: float, deadline: float) -> None:
    """Resolve ``host``, connect to it and (``greets``) wait for its first byte, by the deadline."""
    found: dict = {}

    def resolve() -> None:
        try:
            found["addresses"] = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
        except OSError as exc:
            found["error"] = exc

    thread = threading.Thread(target=resolve, name="smoothride-dask-resolve", daemon=True)
    thread.start()
    thread.join(max(deadline - time.monotonic(), 0.0))
    if "error" in found:
        error = found["error"]
        raise SchedulerError(f"scheduler {address}: cannot resolve the host {host!r} "
                             f"({error.strerror or error})")
    if "addresses" not in found:
        raise SchedulerError(f"scheduler {address}: the host {host!r} was not resolved within {timeout:g} s "
                             f"(--connect-timeout)")
    try:
        with socket.create_connection((host, port), timeout=max(deadline - time.monotonic(), 0.01)) as sock:
            if greets:
                sock.settimeout(max(deadline - time.monotonic(), 0.01))
                if not sock.recv(1):
                    raise SchedulerError(f"scheduler {address} closed the connection at once "
                                         f"(is it a Dask scheduler?)")
    except ConnectionRefusedError:
        raise SchedulerError(f"scheduler {address} refused the connection "
                             f"(is a Dask scheduler running there?)") from None
    except TimeoutError:
        raise SchedulerError(f"scheduler {address} did not answer within {timeout:g} s (--connect-timeout); "
                          f"is it a Dask scheduler?") from None
    except OSError as exc:
        raise SchedulerError(f"scheduler {address}: cannot connect ({exc.strerror or exc})") from None


# --------------------------------------------------------------------------- running


def _chunk_bytes(study: Study, digest: str, index: int, frame, units: dict[str, str]) -> bytes:
    """The Parquet file of one chunk: the frame, each field's unit, the study's hash and case range."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pa.Table.from_pandas(frame, preserve_index=False)
    fields = [f.with_metadata({b"unit": units.get(f.name, "").encode()}) for f in table.schema]
    lo, hi = _case_range(study, index)
    meta = {"study": digest, "chunk": index, "cases": [lo, hi], "units": units}
    metadata = {**(table.schema.metadata or {}), _METADATA_KEY: json.dumps(meta).encode()}
    schema = pa.schema(fields, metadata=metadata)
    buffer = io.BytesIO()
    pq.write_table(pa.Table.from_arrays(table.columns, schema=schema), buffer)
    return buffer.getvalue()


def run(study: Study, out: Path, executor=None, progress: Callable[[int, int], None] | None = None) -> int:
    """Compute every missing, damaged or unlisted chunk of ``study`` into ``out``.

    Parameters
    ----------
    study : Study
        The study.
    out : Path
        The results folder (made if missing; locked while the run lasts).
    executor : InProcess, Dask or None
        Where chunks run (default: in this process).  Started only if a chunk is missing.
    progress : callable or None
        ``progress(chunk_index, n_cases_in_chunk)``, called after each chunk is written.

    Returns
    -------
    int
        How many chunks were computed.
    """
    out = Path(out)
    with locked(out):
        manifest, entries, missing = _prepare(study, out)
        if not missing:
            return 0
        executor = executor or InProcess()
        if hasattr(executor, "start"):
            executor.start()
        units, digest = manifest["units"], manifest["hash"]
        done, listed, written = 0, 0, time.monotonic()
        try:
            for index, frame in executor.map(job(study), missing):
                data = _chunk_bytes(study, digest, index, frame, units)
                _write_bytes_atomic(data, chunk_path(out, index))
                entries[index] = _entry(study, index, data)
                done += 1
                if time.monotonic() - written >= MANIFEST_SECONDS:
                    _write_manifest(out, manifest, entries)
                    listed, written = done, time.monotonic()
                if progress is not None:
                    progress(index, len(frame))
        finally:  # the end, an error or an interruption: every chunk written is listed
            if done > listed:
                _write_manifest(out, manifest, entries)
    return done


def cases_to_run(study: Study, out: Path) -> tuple[int, int]:
    """``(cases, chunks)`` still to compute for ``study`` in ``out`` (the folder is prepared first).

    Parameters
    ----------
    study : Study
        The study.
    out : Path
        The results folder.

    Returns
    -------
    tuple of int
        The cases and the chunks to compute.
    """
    missing = prepare(study, out)
    return sum(len(study.chunk(i)[0]) for i in missing), len(missing)


def status_line(st: dict) -> str:
    """One line of a :func:`status`: chunks and cases done, cases not ok, damage, the study's hash.

    Parameters
    ----------
    st : dict
        What :func:`status` returns.

    Returns
    -------
    str
        The line.
    """
    extra = ""
    if st["chunks_damaged"]:
        extra += f", {st['chunks_damaged']} chunks damaged or missing (a rerun recomputes them)"
    if st["files_ignored"]:
        extra += f", {st['files_ignored']} files in chunks/ ignored (not listed)"
    return (f"{st['chunks_done']}/{st['n_chunks']} chunks, {st['cases_done']}/{st['n_cases']} cases done, "
            f"{st['cases_not_ok']} not ok{extra} (study {st['hash'][:12]})")


def units_line(st: dict) -> str:
    """The columns' units of a :func:`status`, as one line: ``units: name [unit], ...``.

    Parameters
    ----------
    st : dict
        What :func:`status` returns.

    Returns
    -------
    str
        The line (columns without a unit are left out).
    """
    return "units: " + ", ".join(f"{name} [{unit}]" for name, unit in st["units"].items() if unit)


def _manifest_or_refuse(out: Path) -> dict:
    try:
        return _read_manifest(out)
    except _Unreadable as exc:
        if str(exc) == "missing":
            raise ConfigError(f"{out} is not a study results folder (no {MANIFEST})") from None
        raise ConfigError(f"{out / MANIFEST} cannot be read ({exc}); run the sweep again to rebuild it "
                          f"from the verified chunks") from None


def status(out: Path) -> dict:
    """Progress of the study in ``out``, from its verified chunks; changes nothing.

    Parameters
    ----------
    out : Path
        The results folder.

    Returns
    -------
    dict
        ``chunks_done``, ``n_chunks``, ``cases_done``, ``n_cases``, ``cases_not_ok``,
        ``chunks_damaged`` (listed but missing or not the recorded bytes), ``files_ignored``
        (other files in ``chunks/``), ``hash`` and ``units`` (column -> unit).

    Raises
    ------
    ConfigError
        If ``out`` has no manifest or its manifest cannot be read.
    """
    out = Path(out)
    m = _manifest_or_refuse(out)
    frame, done, damaged = _verified_frame(out, m, columns=["status"])
    listed = {chunk_path(out, i).name for i in done}
    ignored = [f for f in (out / "chunks").glob("*")
               if f.name not in listed and not _TEMPORARY.fullmatch(f.name)]
    return {"chunks_done": len(done), "n_chunks": m["n_chunks"], "cases_done": len(frame),
            "n_cases": m["n_cases"], "cases_not_ok": int((frame["status"] != "ok").sum()),
            "chunks_damaged": len(damaged), "files_ignored": len(ignored), "hash": m["hash"],
            "units": m["units"]}


def _verified_frame(out: Path, manifest: dict, columns: list[str] | None = None):
    """``(frame of the verified chunks, their indices, the damaged ones' indices)``."""
    import pandas as pd

    frames, done, damaged = [], [], []
    for index, _, data in _verified(out, manifest):
        if data is None:
            damaged.append(index)
        else:
            done.append(index)
            frames.append(pd.read_parquet(io.BytesIO(data), columns=columns))
    if not frames:
        names = columns if columns is not None else list(manifest["units"])
        return pd.DataFrame({n: [] for n in names}), done, damaged
    return pd.concat(frames, ignore_index=True), done, damaged


def read_results(out: Path):
    """The verified results of the study in the folder ``out``, one row per case, sorted by case.

    Only the chunks the manifest lists, whose bytes are the ones recorded, are read: stray files
    in ``chunks/`` are ignored, and a damaged or missing chunk is left out with a warning.  The
    columns' units are ``status(out)["units"]`` (also in each file's Parquet schema metadata).

    Without smoothride, a glob that matches only the chunk files (not a copy such as
    ``chunk-000001 (1).parquet`` or ``chunk-000001.parquet.bak``) reads the same rows, unverified
    (:data:`CHUNK_GLOB`)::

        files = sorted(glob.glob("OUT/chunks/chunk-[0-9][0-9][0-9][0-9][0-9][0-9].parquet"))
        pandas.concat(map(pandas.read_parquet, files), ignore_index=True)
        duckdb.sql("FROM 'OUT/chunks/chunk-[0-9][0-9][0-9][0-9][0-9][0-9].parquet' ORDER BY \"case\"")

    Parameters
    ----------
    out : str or Path
        The results folder.

    Returns
    -------
    pandas.DataFrame
        ``case``, the varied parameters, the metrics, ``status`` and ``message`` (SI units).

    Raises
    ------
    ConfigError
        If ``out`` is not a results folder, its manifest cannot be read, or no chunk is verified.
    """
    out = Path(out)
    m = _manifest_or_refuse(out)
    frame, _, damaged = _verified_frame(out, m)
    if damaged:
        warnings.warn(f"{out}: {len(damaged)} chunks are missing or damaged and left out (first: "
                      f"{chunk_path(out, damaged[0]).name}); rerun the sweep to recompute them", stacklevel=2)
    if frame.empty:
        raise ConfigError(f"{out}: no results yet")
    return frame.sort_values("case", ignore_index=True)
