"""Run a campaign's simulations on local processes or on a Dask cluster.

Work is cut into batches of runs; a batch is a pure function of the base
config, the ranges and its runs' indices and seeds, so where it runs (this
process, a local process pool, a Dask worker) cannot change its numbers.

Memory does not grow with the campaign: a run's parameters are drawn from its
own seed when its batch is submitted (:func:`campaign.worlds.run_seed`),
at most :data:`WINDOW_PER_WORKER` batches per worker are in flight, and rows
are handed on in run order as soon as every earlier batch is done, so the
caller can stream them to ``runs.csv`` (only the batches that finished
ahead of an unfinished one wait, at most the window).
"""

from __future__ import annotations

import concurrent.futures
import os
import signal
import sys
import uuid
from collections import deque
from typing import Callable, Iterator

from wmr_asmc.model.parameters import CONTROLLERS, Config
from wmr_asmc.util import children, signals
from wmr_asmc.util.progress import Progress

from . import simulators
from .worlds import SAMPLED_COLUMNS, Ranges, RunSample, draw, run_seed

__all__ = ["COLUMNS", "run_batch", "run_campaign", "iterate_campaign", "WINDOW_PER_WORKER",
           "batch_size"]

#: runs.csv columns, in order: the sampled run, the controller, its numbers.
COLUMNS = SAMPLED_COLUMNS + ["controller"] + simulators.METRIC_COLUMNS
#: Batches in flight per worker (bounds memory; keeps every worker busy).
WINDOW_PER_WORKER = 4
#: Each batch is one C simulator process, whose start and first runs cost
#: milliseconds more than the same runs inside a longer batch: large enough
#: batches keep that a few percent of a campaign of short runs, and a
#: 1000-run campaign on one worker still has ten steps of progress.
_LARGEST_BATCH = 100


def run_batch(config: Config, samples: list[RunSample], simulator: str | None = None) -> list[dict]:
    """runs.csv rows of some runs, each with every controller kind (in model.kinds order)."""
    jobs = [(sample, controller) for sample in samples for controller in CONTROLLERS]
    scores = simulators.run_many(config, jobs, simulator)
    return [{**sample.columns(), "controller": controller, **numbers}
            for (sample, controller), numbers in zip(jobs, scores)]


def _draw_batch(config: Config, ranges: Ranges, indices: range, seeds) -> list[RunSample]:
    return [draw(config, index, seeds(index), ranges) for index in indices]


def batch_size(runs: int, workers: int) -> int:
    """Runs per batch: several batches per worker keep the bar moving and the load even."""
    return max(1, min(_LARGEST_BATCH, runs // max(1, 4 * workers)))


def _quiet_worker(parent: int) -> None:
    # A worker dies with the run (even a run ended by kill -9), and Ctrl-C,
    # which reaches the whole process group, is the parent's alone to report.
    children.die_with_parent(parent)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _ordered(submit: Callable, wait_any: Callable, batches: Iterator[list[RunSample]],
             window: int, progress: Progress) -> Iterator[dict]:
    """Rows of ``batches`` in order, at most ``window`` batches submitted at once.

    ``submit(batch) -> handle``; ``wait_any(handles) -> (done handle, rows)``.
    """
    pending: deque = deque()          # (handle, batch size) in submission order
    finished: dict = {}
    source = iter(batches)
    exhausted = False
    while True:
        while not exhausted and len(pending) < window:
            batch = next(source, None)
            if batch is None:
                exhausted = True
                break
            pending.append((submit(batch), len(batch)))
        if not pending:
            return
        head = pending[0][0]
        while head not in finished:
            handle, rows = wait_any([h for h, _ in pending if h not in finished])
            finished[handle] = rows
        handle, count = pending.popleft()
        progress.advance(count)
        yield from finished.pop(handle)


def _local(config, batches, workers, progress, simulator) -> Iterator[dict]:
    if workers == 1:
        for batch in batches:
            rows = run_batch(config, batch, simulator)
            progress.advance(len(batch))
            yield from rows
        return
    with concurrent.futures.ProcessPoolExecutor(max_workers=workers, initializer=_quiet_worker,
                                                initargs=(os.getpid(),)) as pool:
        def wait_any(handles):
            done, _ = concurrent.futures.wait(handles,
                                              return_when=concurrent.futures.FIRST_COMPLETED)
            future = next(iter(done))
            return future, future.result()

        try:
            yield from _ordered(lambda batch: pool.submit(run_batch, config, batch, simulator),
                                wait_any, batches, WINDOW_PER_WORKER * workers, progress)
        except BaseException:
            # Interrupted or failed: the workers' batches are of no use now, and
            # waiting for them would keep the run (and its lock) alive.
            children.kill_all((getattr(pool, "_processes", None) or {}).values())
            pool.shutdown(wait=False, cancel_futures=True)
            raise


def _dask(config, batches, cluster, progress, simulator) -> Iterator[dict]:
    from dask.distributed import wait

    from . import cluster as clusters

    # Keys unique to this campaign: two campaigns on one shared scheduler with
    # the same seeds must never be handed each other's results.
    campaign = uuid.uuid4().hex
    client = cluster.client
    counter = iter(range(sys.maxsize))

    def submit(batch):
        return client.submit(run_batch, config, batch, simulator, pure=False,
                             key=f"wmr-batch-{campaign}-{next(counter)}")

    def wait_any(handles):
        done = ()
        while not done:
            # Short waits with Ctrl-C held: an interruption lands here, between
            # them, never inside Dask's own event-loop plumbing.
            with signals.deferred():
                try:
                    done = wait(handles, timeout=0.25, return_when="FIRST_COMPLETED").done
                except TimeoutError:
                    done = ()
        future = next(iter(done))
        progress.set_note(_workers(client))
        return future, clusters.result(future)

    yield from _ordered(submit, wait_any, batches,
                        WINDOW_PER_WORKER * max(1, cluster.workers), progress)


def _workers(client) -> str:
    """The Dask cluster's worker count, for the progress line."""
    with signals.deferred():
        count = len(client.nthreads())
    return f"{count} Dask worker{'s' if count != 1 else ''}"


def iterate_campaign(config: Config, runs: int, seed: int, ranges: Ranges = Ranges(),
                     workers: int | None = None, cluster=None, progress: bool = True,
                     seeds: list[int] | None = None,
                     simulator: str | None = None) -> Iterator[dict]:
    """The runs.csv rows of a campaign, in run order (2 rows per run), as they finish.

    Parameters
    ----------
    runs : number of sampled parameter sets (each simulated with every controller kind)
    seed : campaign seed S; run i uses :func:`campaign.worlds.run_seed` (S, i)
    workers : local processes (default: all cores); ignored with ``cluster``
    cluster : a connected :class:`campaign.cluster.Cluster` (Dask), or None
    seeds : explicit run seeds instead of those derived from ``seed`` (replay)
    simulator : name in :data:`campaign.simulators.BACKENDS` (default: ``simulators.BACKEND``)
    """
    simulator = simulator or simulators.BACKEND
    if seeds is not None:
        runs = len(seeds)
        seed_of = seeds.__getitem__
    else:
        def seed_of(index):
            return run_seed(seed, index)
    workers = workers or os.cpu_count() or 1
    size = batch_size(runs, cluster.workers if cluster is not None else workers)
    batches = (_draw_batch(config, ranges, range(start, min(runs, start + size)), seed_of)
               for start in range(0, runs, size))
    with Progress(runs, "runs", "sweep", enabled=progress) as bar:
        if cluster is not None:
            bar.set_note(_workers(cluster.client))
            yield from _dask(config, batches, cluster, bar, simulator)
        else:
            bar.set_note(f"{workers} local worker{'s' if workers != 1 else ''}")
            yield from _local(config, batches, workers, bar, simulator)


def run_campaign(config: Config, runs: int, seed: int, ranges: Ranges = Ranges(),
                 workers: int | None = None, scheduler: str | None = None,
                 progress: bool = True, seeds: list[int] | None = None,
                 simulator: str | None = None) -> list[dict]:
    """All runs.csv rows of a campaign in run order, in memory (small campaigns, tests).

    ``scheduler``: address of a running Dask scheduler (connected with the
    defaults of :func:`campaign.cluster.connect`).
    """
    if scheduler:
        from . import cluster as clusters
        with clusters.connect(scheduler) as cluster:
            return list(iterate_campaign(config, runs, seed, ranges, cluster=cluster,
                                         progress=progress, seeds=seeds, simulator=simulator))
    return list(iterate_campaign(config, runs, seed, ranges, workers=workers,
                                 progress=progress, seeds=seeds, simulator=simulator))
