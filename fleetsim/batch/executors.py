"""Executors (SPEC §14): the same chunk function run serially, on a local process pool, or on dask.distributed.

An executor runs ``task(context, orders)`` for every chunk of work-unit numbers and yields the results as chunks
finish (in any order); the driver stores them. The task is the experiment kind's pure, picklable function
(fleetsim.batch.kinds: a fleet kind's chunk of scenario-years → :class:`~fleetsim.batch.worker.ChunkResult`, a
sizing kind's chunk of configurations → their DP outcomes), the context what every unit needs, sent once per worker.
Results do not depend on the executor: each unit is a pure function of the context and its number, and the kind
writes its tables in canonical order.
"""

from __future__ import annotations

import gc
import logging
import multiprocessing
import os
import signal
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any, Literal, Protocol

from fleetsim.batch.worker import run_chunk, watch_parent
from fleetsim.exceptions import FleetsimError

log = logging.getLogger(__name__)

ExecutorName = Literal["serial", "local", "dask"]
EXECUTORS: tuple[str, ...] = ("serial", "local", "dask")


#: A kind's work: ``task(context, orders)`` → the result of the chunk (with an ``orders`` attribute); a module-level
#: function, so that a process pool or Dask can send it by name.
Task = Callable[[Any, Sequence[int]], Any]


class Executor(Protocol):
    name: str
    workers: int

    def run(self, ctx: Any, chunks: Sequence[Sequence[int]], task: Task = run_chunk) -> Iterator[Any]:
        """Run ``task(ctx, orders)`` for every chunk (a sequence of ``order`` numbers); yield results as they finish."""
        ...


class SerialExecutor:
    """In this process, one chunk after the other."""

    name = "serial"
    workers = 1

    def run(self, ctx: Any, chunks: Sequence[Sequence[int]], task: Task = run_chunk) -> Iterator[Any]:
        for orders in chunks:
            yield task(ctx, orders)


class LocalExecutor:
    """A process pool over ``workers`` processes (default: all cores); the context is sent once per process.

    Workers are forked from a *forkserver* that has imported the simulation once (a clean single-threaded
    process: nothing of the driver's threads or open files leaks into them, and each worker starts in milliseconds
    instead of re-importing numpy, pandas and pyarrow).
    """

    name = "local"

    def __init__(self, workers: int | None = None) -> None:
        self.workers = max(1, workers or os.cpu_count() or 1)

    def run(self, ctx: Any, chunks: Sequence[Sequence[int]], task: Task = run_chunk) -> Iterator[Any]:
        if not chunks:
            return
        n = min(self.workers, len(chunks))
        pool = ProcessPoolExecutor(max_workers=n, mp_context=_mp_context(), initializer=init_pool_worker,
                                   initargs=(ctx, task, os.getpid()))
        try:
            futures = [pool.submit(run_in_pool_worker, tuple(orders)) for orders in chunks]
            # as_completed keeps its own set and drops each future once yielded; dropping our list too means a
            # chunk's tables are freed once stored (keeping every future held every result: ~2 GB for Table 3)
            completed = as_completed(futures)
            del futures
            for fut in completed:
                result = fut.result()
                del fut
                yield result
        finally:
            pool.shutdown(wait=True, cancel_futures=True)


class DaskExecutor:
    """Tasks on a ``dask.distributed`` scheduler at ``address``, or on a LocalCluster of ``workers`` processes.

    The context is scattered to every worker once (``broadcast=True``); each task carries only its order numbers.
    """

    name = "dask"

    def __init__(self, address: str | None = None, workers: int | None = None) -> None:
        self.address = address
        self.workers = max(1, workers or os.cpu_count() or 1)

    def run(self, ctx: Any, chunks: Sequence[Sequence[int]], task: Task = run_chunk) -> Iterator[Any]:
        if not chunks:
            return
        try:
            from distributed import Client, LocalCluster
            from distributed import as_completed as dask_completed
        except ImportError as exc:  # pragma: no cover - dask is an optional dependency
            raise FleetsimError("--executor dask needs dask.distributed: pip install 'fleetsim[dask]'") from exc
        cluster = None
        quiet = logging.getLogger("distributed")
        level = quiet.level
        if self.address:
            try:
                client = Client(self.address, timeout="20s")
            except OSError as exc:
                raise FleetsimError(f"cannot reach the Dask scheduler at {self.address!r}: {exc}") from exc
        else:
            # a cluster of our own logs warnings and errors only (its INFO lines would flood the progress bar)
            quiet.setLevel(max(logging.WARNING, quiet.getEffectiveLevel()))
            cluster = LocalCluster(n_workers=self.workers, threads_per_worker=1, processes=True, dashboard_address=None,
                                   silence_logs=logging.WARNING)
            client = Client(cluster)
        try:
            ctx_future = client.scatter(ctx, broadcast=True, hash=False)
            futures = [client.submit(task, ctx_future, tuple(orders), pure=False) for orders in chunks]
            for fut in dask_completed(futures):
                result = fut.result()
                fut.release()
                yield result
        finally:
            client.cancel(locals().get("futures", []))
            client.close()
            if cluster is not None:
                cluster.close()
            quiet.setLevel(level)


# ------------------------------------------------------------------------------------------------ pool workers
_POOL_WORK: tuple[Any, Task] | None = None


def init_pool_worker(ctx: Any, task: Task, driver_pid: int | None = None) -> None:
    """Process-pool initializer: keep the context and the task for every chunk of this worker.

    Ctrl-C and SIGTERM are left to the driver (it stops the pool and keeps what is stored); a worker ignores both so
    that a chunk in progress finishes instead of breaking the pool. ``driver_pid``: the process that started the
    pool; a watchdog thread ends this worker if it disappears (killed with SIGKILL, say), so no worker outlives it.
    """
    global _POOL_WORK
    _POOL_WORK = (ctx, task)
    # the context and the imported modules live as long as the worker: out of the collector's way (gc.freeze), so
    # that collections during the DES scan its own short-lived objects only
    gc.freeze()
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    if driver_pid is not None:
        watch_parent(driver_pid)


def run_in_pool_worker(orders: Sequence[int]) -> Any:
    """Run a chunk with the context and task set by :func:`init_pool_worker`."""
    if _POOL_WORK is None:  # pragma: no cover - a pool always has its initializer
        raise RuntimeError("the worker has no batch context (init_pool_worker was not called)")
    ctx, task = _POOL_WORK
    return task(ctx, orders)


def _mp_context() -> multiprocessing.context.BaseContext:
    if "forkserver" in multiprocessing.get_all_start_methods():
        mp = multiprocessing.get_context("forkserver")
        mp.set_forkserver_preload(list(PRELOAD))
        return mp
    return multiprocessing.get_context("spawn")  # pragma: no cover - platforms without fork (Windows)


#: Modules the forkserver imports once, before forking workers.
PRELOAD = ("fleetsim.batch.worker", "fleetsim.sim.scenario", "fleetsim.batch.kinds.sizing")


def make_executor(name: str, *, workers: int | None = None, scheduler: str | None = None) -> Executor:
    """The executor called ``name`` (``serial``, ``local`` or ``dask``)."""
    if name == "serial":
        return SerialExecutor()
    if name == "local":
        return LocalExecutor(workers)
    if name == "dask":
        return DaskExecutor(scheduler, workers)
    raise ValueError(f"unknown executor {name!r}: allowed are {', '.join(EXECUTORS)}")
