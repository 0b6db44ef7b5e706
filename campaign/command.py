"""``wmr-asmc sweep``: Monte Carlo campaign over parameter uncertainty.

``wmr-asmc sweep --config FILE --runs N --seed S --out DIR [--workers K]
[--scheduler ADDRESS] [--plot]`` writes ``DIR/runs.csv`` (two rows per run:
SMC and ASMC on the same sampled world) and ``DIR/summary.json``;
``--replay SEED`` re-runs one run from its seed alone and also writes its
per-sample series ``DIR/replay_<controller>.csv``.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from wmr_asmc.model import config as configuration
from wmr_asmc.model.parameters import CONTROLLERS, ENGINES, ConfigError
from wmr_asmc.util import files as output
from wmr_asmc.util.arguments import positive_int
from wmr_asmc.util.progress import significant

from . import backend, runner, summary
from .sampling import Ranges, draw

__all__ = ["add_arguments", "run"]


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: must be a whole number in [0, 2^64)") \
            from None
    if not 0 <= value < 2**64:
        raise argparse.ArgumentTypeError(f"{text!r}: must be a whole number in [0, 2^64)")
    return value


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--config", type=Path, required=True,
                        help="TOML scenario file, the nominal world (keys: docs/configuration.md)")
    parser.add_argument("--runs", type=positive_int, default=1000,
                        help="sampled parameter sets, each run with SMC and ASMC (default 1000)")
    parser.add_argument("--seed", type=_seed, default=0, help="campaign seed (default 0)")
    parser.add_argument("--out", type=Path, required=True, help="output directory")
    parser.add_argument("--workers", type=positive_int, default=None,
                        help="local worker processes (default: all cores)")
    parser.add_argument("--scheduler", metavar="ADDRESS", default=None,
                        help="run on an existing Dask cluster, e.g. tcp://127.0.0.1:8786")
    parser.add_argument("--replay", type=_seed, metavar="SEED", default=None,
                        help="re-run the one run with this run seed (from runs.csv)")
    parser.add_argument("--backend", choices=sorted(backend.BACKENDS), default=backend.BACKEND,
                        help="simulator: the generated C simulator (default) or the Python "
                             "rollout (sensor noise drawn differently, so other numbers)")
    parser.add_argument("--plant", choices=ENGINES, default="model",
                        help='"mujoco": every run on the MuJoCo robot (contacts, friction, '
                             'slip; the run\'s sensor noise as its measurement noise) '
                             "instead of the model's plant; implies --backend mujoco")
    parser.add_argument("--plot", action="store_true",
                        help="also write metric_distributions.png and worst_path.png")
    parser.add_argument("--quiet", action="store_true", help="no progress bar on stderr")


def _series_tables(config, seed: int, simulator: str) -> dict[str, dict[str, np.ndarray]]:
    sample = draw(config, 0, seed)
    tables = {}
    for kind in CONTROLLERS:
        data = backend.series(config, sample, kind, simulator)
        tables[kind] = {name: data[:, i] for i, name in enumerate(backend.SERIES_COLUMNS)}
    return tables


def run(args: argparse.Namespace) -> int:
    # Everything is validated before anything is written: a bad config leaves
    # an earlier campaign's files as they were.
    config = configuration.load(args.config)
    if args.plant == "mujoco":
        args.backend = "mujoco"
    elif args.backend == "mujoco":
        args.plant = "mujoco"
    backend.check(config, args.backend)
    if args.replay is not None:
        return _replay(config, args)
    started = time.perf_counter()
    rows = runner.run_campaign(config, args.runs, args.seed, workers=args.workers,
                               scheduler=args.scheduler, progress=not args.quiet,
                               simulator=args.backend)
    elapsed = time.perf_counter() - started
    content = summary.summarise(rows, config_path=str(args.config), seed=args.seed,
                                runs=args.runs, out=str(args.out),
                                ranges=Ranges().describe(),
                                backend_name=args.backend)
    summary.write_runs(args.out / "runs.csv", rows)
    summary.write_summary(args.out / "summary.json", content)
    written = [args.out / "runs.csv", args.out / "summary.json"]
    if args.plot:
        from . import plots
        title = plots.campaign_title(config, args.runs, args.seed)
        written.append(plots.write_distributions(rows, args.out, title))
        worst_seed = content["worst"]["seed"]
        written.append(plots.write_worst_path(_series_tables(config, worst_seed, args.backend),
                                              worst_seed, args.out, title,
                                              draw(config, 0, worst_seed).control_rate,
                                              config.scenario.duration))
    for kind in CONTROLLERS:
        entry = content["controllers"][kind]
        if not args.quiet:
            print(f"{kind.upper():5s} converged {entry['converged']}/{entry['runs']} "
                  f"({entry['convergence_rate']:.1%}), median mse "
                  f"{significant(entry['percentiles']['mse']['p50'])}, "
                  f"{entry['runs'] - entry['finite']} non-finite", file=sys.stderr)
    if not args.quiet:
        print(f"{args.runs} runs x {len(CONTROLLERS)} controllers in {elapsed:.3g} s",
              file=sys.stderr)
    for path in written:
        print(path)
    return 0


def _replay(config, args: argparse.Namespace) -> int:
    if args.scheduler:
        raise ConfigError("--replay runs locally; drop --scheduler")
    rows = runner.run_campaign(config, 1, 0, workers=1, progress=False, seeds=[args.replay],
                               simulator=args.backend)
    summary.write_runs(args.out / "runs.csv", rows)
    written = [args.out / "runs.csv"]
    tables = _series_tables(config, args.replay, args.backend)
    for kind, table in tables.items():
        path = args.out / f"replay_{kind}.csv"
        names = backend.SERIES_COLUMNS
        output.write_csv(path, names, np.column_stack([table[n] for n in names]))
        written.append(path)
    if args.plot:
        from . import plots
        written.append(plots.write_worst_path(tables, args.replay, args.out,
                                              plots.campaign_title(config, None, args.replay),
                                              draw(config, 0, args.replay).control_rate,
                                              config.scenario.duration))
    for path in written:
        print(path)
    return 0
