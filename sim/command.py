"""``wmr-asmc simulate``: one scenario to CSV, metrics JSON and (optionally) figures."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from wmr_asmc.model import config as configuration
from wmr_asmc.model.parameters import CONTROLLERS, ENGINES, Config, ConfigError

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
    parser.add_argument("--plant", choices=ENGINES,
                        help='override plant.engine: "model" (the paper\'s equations) or '
                             '"mujoco" (a physical robot with contacts in MuJoCo)')
    parser.add_argument("--out", type=Path, required=True, help="output directory")
    parser.add_argument("--plot", action="store_true", help="also write PNG figures")
    parser.add_argument("--quiet", action="store_true", help="no progress on stderr")


def resolve_config(args: argparse.Namespace) -> Config:
    """The validated Config a ``--config``/``--scenario`` pair asks for."""
    if args.config is not None:
        config = configuration.load(args.config)
        if args.controller:
            config = config.with_values(scenario={"controller": args.controller})
    else:
        config = configuration.scenario(args.scenario, args.controller)
    if getattr(args, "plant", None) and args.plant != config.plant.engine:
        # Re-validated: the engines accept different keys.
        config = configuration.revalidate(config.with_values(plant={"engine": args.plant}))
    return config


def _simulator(args: argparse.Namespace, config: Config):
    """``simulate(config, progress)`` of the config's plant (the CLI supplies
    every engine as ``args.plants``; without it only the model's plant runs)."""
    plants = getattr(args, "plants", None)
    if plants is not None:
        return plants.simulate
    if config.plant.engine != "model":
        raise ConfigError(f"plant.engine = {config.plant.engine!r}: run it through the "
                          "wmr-asmc command line")
    return simulate


def run(args: argparse.Namespace) -> int:
    config = resolve_config(args)
    _warn_about_sampling(config)
    stem = f"{config.scenario.trajectory}_{config.scenario.controller}"
    with Progress(config.scenario.duration, "s", f"simulate {stem}",
                  enabled=not args.quiet) as bar:
        result = _simulator(args, config)(config, progress=bar.set_done)
    csv_path = args.out / f"{stem}.csv"
    output.write_csv(csv_path, list(result.columns), result.data)
    values = metrics.tracking_metrics(result.table)
    output.write_json(args.out / f"{stem}_metrics.json",
                      {"scenario": stem, "preset": config.preset,
                       "plant": config.plant.engine, "metrics": values})
    written = [csv_path, args.out / f"{stem}_metrics.json"]
    if args.plot:
        runs = {config.scenario.controller: result}
        if getattr(args, "plants", None) is not None:
            written += args.plants.write_figures(runs, args.out, stem)
        else:
            from . import figures
            written += figures.write_figures(runs, args.out, stem)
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
