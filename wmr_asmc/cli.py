"""``wmr-asmc`` verbs.  Each verb lives in the package that owns its work and
exposes ``add_arguments(parser)`` and ``run(args) -> int``; this module only
dispatches, so the import cost of one verb is not paid by another."""

from __future__ import annotations

import argparse
import importlib
import sys

from wmr_asmc.model.parameters import ConfigError

from . import plants

__all__ = ["main", "VERBS"]

#: verb -> (module, one-line help).  Public contract: verbs are never renamed.
VERBS = {
    "simulate": ("wmr_asmc.sim.command", "simulate one scenario, write CSV, metrics JSON and figures"),
    "table1": ("wmr_asmc.sim.table1", "reproduce the paper's Table 1 beside its numbers"),
    "check": ("wmr_asmc.stability.command", "check the paper's Lyapunov claims and the sampled-data limit"),
    "sweep": ("wmr_asmc.campaign.command", "Monte Carlo campaign over parameter uncertainty"),
    "config": ("wmr_asmc.config_command", "print the effective configuration as TOML"),
}


class _Version(argparse.Action):
    """``--version``: computed only when asked (it hashes generated/)."""

    def __init__(self, option_strings, dest, **kwargs):
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None):
        from .version import version_text

        print(version_text())
        parser.exit()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="wmr-asmc",
        description="Adaptive PI sliding-mode control of a wheeled mobile robot: "
                    "simulate, reproduce Table 1, check stability, run campaigns.")
    parser.add_argument("--version", action=_Version,
                        help="print the package, CasADi and generated-code versions and exit")
    verbs = parser.add_subparsers(dest="verb", required=True, metavar="VERB")
    modules = {}
    chosen = (argv if argv is not None else sys.argv[1:])[:1]
    for verb, (module_name, help_text) in VERBS.items():
        sub = verbs.add_parser(verb, help=help_text, description=help_text)
        # Only the chosen verb's module is imported (and --help lists them all).
        if chosen and chosen[0] == verb:
            try:
                modules[verb] = importlib.import_module(module_name)
            except ModuleNotFoundError as error:
                print(f"wmr-asmc {verb}: not available: {error}", file=sys.stderr)
                return 2
            modules[verb].add_arguments(sub)
            # The verbs simulate through this, which knows every plant engine.
            sub.set_defaults(plants=plants)
    args = parser.parse_args(argv)
    try:
        return int(modules[args.verb].run(args) or 0)
    except ConfigError as error:
        print(f"wmr-asmc {args.verb}: error: {error}", file=sys.stderr)
        return 2
