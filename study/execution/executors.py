"""Where runs execute: in this process, in local worker processes, or on a Dask cluster.

Every backend hands out a :class:`concurrent.futures.Executor`, so one submission loop,
:func:`run_tasks`, serves them all:

- ``serial``: :class:`SerialExecutor`, each task runs inside ``submit`` in this process
  (debugging; a crash of the simulation ends the study);
- ``processes``: :class:`concurrent.futures.ProcessPoolExecutor` with the ``spawn`` start method
  (a fresh interpreter per worker: safe with Exudyn and threads), one worker per core by default;
- ``dask``: ``distributed.Client(...).get_executor()`` on an existing scheduler
  (``tcp://HOST:PORT``) or on a :class:`distributed.LocalCluster` started here (``local:N``: N
  worker processes, one thread each). Workers must import the ``study`` package and see the study
  folder at the same path (a shared file system); give remote workers ``--nthreads 1``.

Local worker processes die with their driver: each one watches its parent (a thread polling
``os.getppid()`` every :data:`PARENT_POLL_S`) and exits at once when the driver is gone, killed
with SIGKILL included, instead of finishing its run and then waiting on a pipe forever.

A worker process that dies (segfault, out of memory, killed) breaks a process pool: every task in
flight then fails with :class:`~concurrent.futures.BrokenExecutor` and nobody knows which one
killed it. :func:`run_tasks` restarts the pool and reruns those tasks one at a time; a task that
breaks the pool while running alone is reported as failed ("worker process died"). Dask does the
same by itself and reports a task that killed its workers too often with ``KilledWorker``.
"""
from __future__ import annotations

import os
import threading
import time
from collections import deque
from concurrent.futures import BrokenExecutor, Executor, Future, ProcessPoolExecutor
from dataclasses import dataclass
from multiprocessing import get_context
from typing import Any, Callable, Iterable

EXECUTORS = ("serial", "processes", "dask")
#: How often a local worker checks that its driver still runs [s].
PARENT_POLL_S = 0.5


class ExecutorLost(RuntimeError):
    """The executor cannot run the study: no connection to the scheduler, workers that cannot
    start, or work cancelled by the executor itself (e.g. the Dask scheduler went away)."""


class SerialExecutor(Executor):
    """Runs each task inside :meth:`submit`, in this process; returns a finished future."""

    def submit(self, fn, /, *args, **kwargs) -> Future:
        future: Future = Future()
        future.set_running_or_notify_cancel()
        try:
            future.set_result(fn(*args, **kwargs))
        except Exception as exc:  # KeyboardInterrupt and SystemExit propagate
            future.set_exception(exc)
        return future


@dataclass
class Task:
    """One unit of work: ``fn(*args)`` where ``fn`` is a module-level (picklable) function."""

    id: Any
    fn: Callable
    args: tuple


class Backend:
    """A source of executors. ``workers``: tasks that run at once; ``max_in_flight``: tasks
    handed to the executor at once (None: all)."""

    kind = ""
    workers = 1
    max_in_flight: int | None = 1

    def open(self) -> Executor:
        raise NotImplementedError

    def close(self, executor: Executor, interrupted: bool = False) -> None:
        """Release the executor; ``interrupted``: stop running tasks now instead of waiting."""
        executor.shutdown(wait=not interrupted, cancel_futures=True)

    def restart(self, executor: Executor) -> Executor:
        """A working executor in place of a broken one."""
        self.close(executor)
        return self.open()

    def describe(self) -> dict:
        return {"kind": self.kind, "workers": self.workers}


class SerialBackend(Backend):
    kind = "serial"

    def open(self) -> Executor:
        return SerialExecutor()


class ProcessBackend(Backend):
    """``jobs`` spawned worker processes on this machine."""

    kind = "processes"

    def __init__(self, jobs: int | None = None):
        self.workers = jobs or available_cores()
        self.max_in_flight = self.workers

    def open(self) -> Executor:
        return ProcessPoolExecutor(max_workers=self.workers, mp_context=get_context("spawn"),
                                   initializer=die_with_parent, initargs=(os.getpid(),))

    def restart(self, executor: Executor) -> Executor:
        """A fresh pool, checked with a trivial task: a pool whose workers cannot even start
        (a broken environment) raises :class:`ExecutorLost` instead of failing every run."""
        self.close(executor)
        fresh = self.open()
        try:
            fresh.submit(_ping).result()
        except BrokenExecutor as exc:
            self.close(fresh, interrupted=True)
            raise ExecutorLost(f"the worker processes cannot start ({exc})") from exc
        return fresh

    def close(self, executor: Executor, interrupted: bool = False) -> None:
        if interrupted:
            # Python < 3.14 has no public way to stop the workers: end them through the pool's
            # process table, or a running simulation would hold the exit for minutes.
            processes = list((getattr(executor, "_processes", None) or {}).values())
            for process in processes:
                process.terminate()
            for process in processes:
                process.join(5.0)
        super().close(executor, interrupted)


class DaskBackend(Backend):
    """A Dask cluster: ``local:N`` starts a LocalCluster here, anything else is a scheduler address."""

    kind = "dask"
    max_in_flight = None  # the scheduler queues and balances; submission order is its priority

    def __init__(self, address: str):
        self.address = address
        self.local_workers = parse_dask_address(address)
        self.workers = self.local_workers or 1  # a scheduler's workers are counted when connected
        self._cluster = None
        self._client = None

    def open(self) -> Executor:
        from distributed import Client, LocalCluster

        if self.local_workers is not None:
            self._cluster = LocalCluster(n_workers=self.local_workers, processes=True,
                                         threads_per_worker=1, dashboard_address=None)
            self._client = Client(self._cluster)
        else:
            try:
                self._client = Client(self.address, timeout="30s")
            except (OSError, TimeoutError) as exc:
                raise ExecutorLost(f"cannot connect to the Dask scheduler at {self.address}: {exc}") from exc
        self.workers = max(1, sum(self._client.nthreads().values()))
        return self._client.get_executor()

    def close(self, executor: Executor, interrupted: bool = False) -> None:
        executor.shutdown(wait=not interrupted)
        self._client.close()
        if self._cluster is not None:
            self._cluster.close()
        self._client = self._cluster = None

    def describe(self) -> dict:
        return {"kind": self.kind, "workers": self.workers, "address": self.address}


def make_backend(executor: str = "processes", jobs: int | None = None, dask_address: str | None = None) -> Backend:
    """The backend named ``executor`` (one of :data:`EXECUTORS`).

    ``jobs``: worker processes for ``processes`` (default: the cores available);
    ``dask_address``: ``tcp://HOST:PORT`` or ``local:N`` for ``dask`` (default ``local:<cores>``).
    """
    if executor == "serial":
        return SerialBackend()
    if executor == "processes":
        if jobs is not None and not 1 <= jobs <= MAX_LOCAL_WORKERS:
            raise ValueError(f"jobs must be between 1 and {MAX_LOCAL_WORKERS}, not {jobs}")
        return ProcessBackend(jobs)
    if executor == "dask":
        return DaskBackend(dask_address or f"local:{available_cores()}")
    raise ValueError(f"unknown executor {executor!r}; expected one of {', '.join(EXECUTORS)}")


#: Schemes of a Dask scheduler address the workbench connects to (distributed's network transports).
DASK_SCHEMES = ("tcp", "tls", "ws", "wss", "ucx")
#: Most local worker processes (``--jobs N``, ``local:N``) a study starts: each one imports the model and
#: simulates one run at a time.
MAX_LOCAL_WORKERS = 256


def parse_dask_address(address: str) -> int | None:
    """N for ``local:N`` (1 <= N <= :data:`MAX_LOCAL_WORKERS`), None for a scheduler address
    ``SCHEME://HOST:PORT`` (a scheme of :data:`DASK_SCHEMES`, a port 1-65535); anything else is a
    ``ValueError`` saying what is expected, before any connection is tried."""
    expected = "expected tcp://HOST:PORT (a running scheduler) or local:N (N local workers)"
    if address.startswith("local:"):
        count = address[len("local:"):]
        if not (count.isascii() and count.isdigit()) or not 1 <= int(count) <= MAX_LOCAL_WORKERS:
            raise ValueError(f"bad Dask address {address!r}: local:N needs 1 <= N <= {MAX_LOCAL_WORKERS} workers")
        return int(count)
    scheme, sep, rest = address.partition("://")
    if not sep or scheme not in DASK_SCHEMES:
        known = ", ".join(f"{s}://" for s in DASK_SCHEMES)
        raise ValueError(f"bad Dask address {address!r}: {expected}; the scheme is one of {known}")
    host, colon, port = rest.rpartition(":")
    host = host[1:-1] if host.startswith("[") and host.endswith("]") else host  # [IPv6]
    if not colon or not host or any(c in host for c in "/?#@ ") or not (port.isascii() and port.isdigit()) \
            or not 1 <= int(port) <= 65535:
        raise ValueError(f"bad Dask address {address!r}: {expected}, with a host and a port 1-65535")
    return None


def available_cores() -> int:
    """Cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def run_tasks(backend: Backend, tasks: Iterable[Task],
              on_result: Callable[[Task, Any, str | None], None]) -> None:
    """Run ``tasks`` on ``backend``, submitted in the given order; call ``on_result(task, value,
    error)`` in this thread as each one ends (``error`` is None, or why the task produced no value).

    An exception raised by a task, or a worker that died while running it, is an ``error``; the
    other tasks go on. KeyboardInterrupt stops the workers at once and propagates.
    :class:`ExecutorLost` is raised when the executor cancels a task itself.
    """
    queue = deque(tasks)
    if not queue:
        return  # nothing to do: start no workers
    suspects: deque[Task] = deque()  # in flight when a pool broke: rerun one at a time
    in_flight: dict[Future, Task] = {}
    alone: Task | None = None  # the suspect now running by itself
    executor = backend.open()
    interrupted = True
    try:
        while queue or suspects or in_flight:
            if suspects:
                if not in_flight:
                    alone = suspects.popleft()
                    executor = _submit(backend, executor, in_flight, alone)
            else:
                while queue and (backend.max_in_flight is None or len(in_flight) < backend.max_in_flight):
                    executor = _submit(backend, executor, in_flight, queue.popleft())
            done = _first_done(in_flight)
            broken = any(_broke(f) for f in done)
            if broken:
                done = _first_done(in_flight, every=True)  # a broken pool ends every task in flight
            for future in done:
                task = in_flight.pop(future)
                if _broke(future) and task is not alone:
                    suspects.append(task)
                else:
                    error = _error_of(future)
                    on_result(task, None if error else future.result(), error)
            if broken:
                executor = backend.restart(executor)
            if not in_flight:
                alone = None
        interrupted = False
    finally:
        backend.close(executor, interrupted)


#: how often the driver looks for finished tasks [s]
POLL_S = 0.05


def _first_done(futures, every: bool = False) -> set:
    """The finished ones of ``futures``, once at least one (``every``: all) has finished. Polled with
    sleeps, not concurrent.futures.wait: a KeyboardInterrupt that lands inside wait()'s Event.wait can
    leave that event's lock held, and the process pool's manager thread then blocks for ever setting it
    (seen once in CI: the driver alive 14 minutes after its SIGINT, the manager thread in
    terminate_broken -> set_exception -> Event.set, the main thread joining it at exit)."""
    while True:
        done = {f for f in futures if f.done()}
        if done and (not every or len(done) == len(futures)):
            return done
        time.sleep(POLL_S)


def _submit(backend: Backend, executor: Executor, in_flight: dict, task: Task) -> Executor:
    try:
        future = executor.submit(task.fn, *task.args)
    except BrokenExecutor:  # the pool broke while idle: a fresh one takes the task
        executor = backend.restart(executor)
        future = executor.submit(task.fn, *task.args)
    in_flight[future] = task
    return executor


def die_with_parent(parent_pid: int) -> None:
    """Worker initializer: end this process when the process ``parent_pid`` (the driver) is gone.

    A daemon thread polls ``os.getppid()``: when the driver dies the worker is re-parented (to
    init or a subreaper) and its parent pid changes. Portable, and unlike PR_SET_PDEATHSIG not
    tied to the driver thread that happened to start the worker."""
    def watch() -> None:
        while os.getppid() == parent_pid:
            time.sleep(PARENT_POLL_S)
        os._exit(1)

    threading.Thread(target=watch, name="die-with-parent", daemon=True).start()


def _ping() -> None:
    """A task that does nothing: proves that a worker can start and run."""


def _broke(future: Future) -> bool:
    return not future.cancelled() and isinstance(future.exception(), BrokenExecutor)


def _error_of(future: Future) -> str | None:
    """Why a finished future has no value, or None when it has one."""
    if future.cancelled():
        raise ExecutorLost("the executor cancelled a run (lost connection to the Dask scheduler?)")
    exc = future.exception()
    if exc is None:
        return None
    if not isinstance(exc, Exception):  # KeyboardInterrupt sent back by a worker
        raise exc
    if isinstance(exc, BrokenExecutor):
        return f"worker process died while running this run ({exc})"
    return f"{type(exc).__name__}: {exc}"
