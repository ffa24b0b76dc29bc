"""Where jobs run: one after another in this process, or as tasks on a Dask cluster.

Both executors have one interface, :class:`Executor`: :meth:`~Executor.start` (connect or start
workers, once; nothing to do in process), :meth:`~Executor.map` (``fn(job)`` of each job, the
results in job order, each as soon as it and those before it are done) and :meth:`~Executor.close`.
A parameter study's chunks (:func:`smoothride.studies.engine.run`) and the benchmark's per-concept
tuning jobs (:func:`smoothride.benchmark.run.run_benchmark`) go through it alike.  :func:`executor`
makes the one the command line asks for; on Dask, ``fn`` and the jobs must pickle.
"""

from __future__ import annotations

import math
import socket
import threading
import time
from collections.abc import Callable, Iterable, Iterator
from typing import Any, Protocol, TypeVar

from smoothride.errors import ConfigError, ParameterError, SchedulerError

J = TypeVar("J")
R = TypeVar("R")

#: how many times, by default, a Dask task that fails is run again
RETRIES = 3


class Executor(Protocol):
    """Where jobs run: :class:`InProcess` or :class:`Dask`."""

    def start(self) -> None:
        """Make it ready to run jobs (connect, start workers): once; again does nothing."""

    def map(self, fn: Callable[[J], R], jobs: Iterable[J], retries: int = RETRIES) -> Iterator[tuple[int, R]]:
        """``(i, fn(jobs[i]))`` for each of ``jobs``, as each is done (started first if needed), so
        that a caller can keep every result the moment it exists.

        Parameters
        ----------
        fn : callable
            What to run on each job.
        jobs : iterable
            The jobs.
        retries : int
            How many times a job that fails is run again (on Dask; in process, none).

        Yields
        ------
        i : int
            The job's position in ``jobs``.
        result : object
            ``fn(job)``.
        """

    def close(self) -> None:
        """Release what :meth:`start` took."""


class InProcess:
    """Jobs one after another in this process (a study's chunk uses the batch kernel on all cores)."""

    def start(self) -> None:
        """Nothing to start."""

    def map(self, fn: Callable[[J], R], jobs: Iterable[J], retries: int = RETRIES) -> Iterator[tuple[int, R]]:
        """``(i, fn(jobs[i]))`` for each of ``jobs``, in turn, in this process.

        Parameters
        ----------
        fn : callable
            What to run on each job.
        jobs : iterable
            The jobs.
        retries : int
            Unused: a job that raises ends the map here.

        Yields
        ------
        i : int
            The job's position in ``jobs``.
        result : object
            ``fn(job)``.
        """
        for i, job in enumerate(jobs):
            yield i, fn(job)

    def close(self) -> None:
        """Nothing to close."""


#: how long to wait, by default, for a Dask scheduler to answer [s]
CONNECT_TIMEOUT = 10.0


class Dask:
    """Jobs as tasks on a Dask cluster: an existing scheduler, or a local one of ``workers``.

    The options are checked when it is made; the scheduler is connected to (or the local
    cluster started) by :meth:`start`, which :func:`~smoothride.studies.engine.run` calls only
    when chunks are missing.  Lost workers' tasks are recomputed by the scheduler; results come
    back to this process, which writes them, so a chunk is never written twice with different
    contents.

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

    def map(self, fn: Callable[[J], R], jobs: Iterable[J], retries: int = RETRIES) -> Iterator[tuple[int, R]]:
        """``(i, fn(jobs[i]))`` for each of ``jobs``, one task each, in the order they finish
        (started first if needed).

        Parameters
        ----------
        fn : callable
            What to run on each job (it and the jobs must pickle).
        jobs : iterable
            The jobs: all are submitted at once.
        retries : int
            How many times the scheduler runs a task that fails again.

        Yields
        ------
        i : int
            The job's position in ``jobs``.
        result : object
            ``fn(job)``, as soon as it is done.
        """
        from dask.distributed import as_completed

        jobs = list(jobs)
        if not jobs:
            return
        self.start()
        futures = [self.client.submit(fn, job, pure=False, retries=retries) for job in jobs]
        position = {future.key: i for i, future in enumerate(futures)}
        for future in as_completed(futures):
            yield position[future.key], future.result()

    def close(self) -> None:
        """Close the client and the local cluster, if started."""
        if self.client is not None:
            self.client.close()
        if self._cluster is not None:
            self._cluster.close()
        self.client = self._cluster = None


def executor(scheduler: str | None = None, workers: int | None = None,
             connect_timeout: float = CONNECT_TIMEOUT) -> Executor:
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
        Not started yet (nothing is connected to or started until
        :func:`~smoothride.studies.engine.run` needs it).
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
    raise SchedulerError(f"scheduler {address} did not answer within {timeout:g} s (connect_timeout)",
                         parameter="connect_timeout")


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
                             f"(connect_timeout)", parameter="connect_timeout")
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
        raise SchedulerError(f"scheduler {address} did not answer within {timeout:g} s (connect_timeout); "
                             f"is it a Dask scheduler?", parameter="connect_timeout") from None
    except OSError as exc:
        raise SchedulerError(f"scheduler {address}: cannot connect ({exc.strerror or exc})") from None
