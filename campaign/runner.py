"""Run a campaign's simulations on local processes or on a Dask cluster.

Work is cut into batches of runs; a batch is a pure function of the base
config, the ranges and its runs' seeds, so where it runs (this process, a
local process pool, a Dask worker) cannot change its numbers.  Results are
put back in run order before anything is written.
"""

from __future__ import annotations

import concurrent.futures
import os
import uuid
from typing import Callable, Iterable

from wmr_asmc.model.parameters import CONTROLLERS, Config
from wmr_asmc.util.progress import Progress

from . import backend
from .sampling import SAMPLED_COLUMNS, Ranges, RunSample, draw, run_seeds

__all__ = ["COLUMNS", "run_batch", "run_campaign"]

#: runs.csv columns, in order: the sampled run, the controller, its numbers.
COLUMNS = SAMPLED_COLUMNS + ["controller"] + backend.METRIC_COLUMNS


def run_batch(config: Config, samples: list[RunSample], simulator: str | None = None) -> list[dict]:
    """runs.csv rows of some runs, each with both controllers (SMC then ASMC)."""
    jobs = [(sample, controller) for sample in samples for controller in CONTROLLERS]
    scores = backend.run_many(config, jobs, simulator)
    return [{**sample.columns(), "controller": controller, **numbers}
            for (sample, controller), numbers in zip(jobs, scores)]


def _batches(samples: list[RunSample], workers: int) -> list[list[RunSample]]:
    # Several batches per worker keep the progress bar moving and the load balanced.
    size = max(1, min(25, len(samples) // max(1, 4 * workers)))
    return [samples[i:i + size] for i in range(0, len(samples), size)]


def _local(config, batches, workers, progress, simulator) -> Iterable[tuple[int, list[dict]]]:
    if workers == 1:
        for index, batch in enumerate(batches):
            rows = run_batch(config, batch, simulator)
            progress.advance(len(batch))
            yield index, rows
        return
    with concurrent.futures.ProcessPoolExecutor(max_workers=workers) as pool:
        futures = {pool.submit(run_batch, config, batch, simulator): index
                   for index, batch in enumerate(batches)}
        for future in concurrent.futures.as_completed(futures):
            progress.advance(len(batches[futures[future]]))
            yield futures[future], future.result()


def _dask(config, batches, address, progress, simulator) -> Iterable[tuple[int, list[dict]]]:
    from dask.distributed import Client, as_completed

    # Keys unique to this campaign: two campaigns on one shared scheduler with
    # the same seeds must never be handed each other's results.
    campaign = uuid.uuid4().hex
    with Client(address) as client:
        futures = [client.submit(run_batch, config, batch, simulator, pure=False,
                                 key=f"wmr-batch-{campaign}-{i}")
                   for i, batch in enumerate(batches)]
        order = {future.key: index for index, future in enumerate(futures)}
        progress.set_note(_workers(client))
        for future in as_completed(futures):
            index = order[future.key]
            rows = future.result()
            progress.set_note(_workers(client))
            progress.advance(len(batches[index]))
            yield index, rows


def _workers(client) -> str:
    """The Dask cluster's worker count, for the progress line."""
    count = len(client.nthreads())
    return f"{count} Dask worker{'s' if count != 1 else ''}"


def run_campaign(config: Config, runs: int, seed: int, ranges: Ranges = Ranges(),
                 workers: int | None = None, scheduler: str | None = None,
                 progress: bool = True, seeds: list[int] | None = None,
                 simulator: str | None = None) -> list[dict]:
    """All runs.csv rows of a campaign, in run order (2 rows per run).

    Parameters
    ----------
    runs : number of sampled parameter sets (each simulated with both controllers)
    seed : campaign seed S; run i uses :func:`campaign.sampling.run_seeds` (S)[i]
    workers : local processes (default: all cores); ignored with ``scheduler``
    scheduler : address of a running Dask scheduler, e.g. ``tcp://host:8786``
    seeds : explicit run seeds instead of those derived from ``seed`` (replay)
    simulator : name in :data:`campaign.backend.BACKENDS` (default: ``backend.BACKEND``)
    """
    simulator = simulator or backend.BACKEND
    if seeds is None:
        seeds = run_seeds(seed, runs)
    samples = [draw(config, index, run_seed, ranges) for index, run_seed in enumerate(seeds)]
    workers = workers or os.cpu_count() or 1
    batches = _batches(samples, workers)
    source: Callable = _dask if scheduler else _local
    ordered: list[list[dict] | None] = [None] * len(batches)
    with Progress(len(samples), "runs", "sweep", enabled=progress) as bar:
        if not scheduler:
            bar.set_note(f"{workers} local worker{'s' if workers != 1 else ''}")
        for index, rows in source(config, batches, scheduler if scheduler else workers, bar,
                                  simulator):
            ordered[index] = rows
    return [row for rows in ordered for row in rows]
