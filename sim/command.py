"""``wmr-asmc simulate``: one scenario to CSV, metrics JSON and (optionally) figures."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from wmr_asmc.model import config as configuration
from wmr_asmc.model import names
from wmr_asmc.model.parameters import CONTROLLERS, Config

from wmr_asmc.util import files as output
from wmr_asmc.util.progress import Progress, significant

from . import metrics
from .simulate import simulate

__all__ = ["add_arguments", "run", "resolve_config"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--config", type=Path, help="TOML scenario file (keys: docs/configuration.md)")
    source.add_argument("--scenario", choices=sorted(configuration.SCENARIOS),
                        help="a named scenario")
    parser.add_argument("--controller", choices=CONTROLLERS,
                        help="override scenario.controller")
    parser.add_argument("--out", type=Path, required=True, help="output directory")
    parser.add_argument("--plot", action="store_true", help="also write PNG figures")
    parser.add_argument("--quiet", action="store_true", help="no progress on stderr")


def resolve_config(args: argparse.Namespace) -> Config:
    """The validated Config a ``--config``/``--scenario`` pair asks for."""
    if args.config is not None:
        config = configuration.load(args.config)
        if args.controller:
            config = config.with_values(scenario={"controller": args.controller})
        return config
    return configuration.scenario(args.scenario, args.controller)


def run(args: argparse.Namespace) -> int:
    config = resolve_config(args)
    _warn_about_sampling(config)
    stem = f"{config.scenario.trajectory}_{config.scenario.controller}"
    with Progress(config.scenario.duration, "s", f"simulate {stem}",
                  enabled=not args.quiet) as bar:
        result = simulate(config, progress=bar.set_done)
    csv_path = args.out / f"{stem}.csv"
    output.write_csv(csv_path, names.CSV_COLUMNS, result.data)
    values = metrics.tracking_metrics(result.table)
    output.write_json(args.out / f"{stem}_metrics.json",
                      {"scenario": stem, "preset": config.preset, "metrics": values})
    written = [csv_path, args.out / f"{stem}_metrics.json"]
    if args.plot:
        from . import figures
        written += figures.write_figures({config.scenario.controller: result}, args.out, stem)
    if not args.quiet:
        print(f"{stem}: mse {significant(values['mse'])}, final error "
              f"{significant(values['final_error'])}, torque TV "
              f"{significant(values['torque_variation'])} N m/s", file=sys.stderr)
    for path in written:
        print(path)
    return 0


def _warn_about_sampling(config: Config) -> None:
    """Warn when the controller rate is too slow for the gains (stability checks)."""
    from wmr_asmc.model.sampling import control_rate_warning

    message = control_rate_warning(config)
    if message:
        print(f"wmr-asmc simulate: warning: {message}", file=sys.stderr)
