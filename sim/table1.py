"""``wmr-asmc table1``: the paper's Table 1 reproduced, beside the paper's numbers.

Both trajectories, both controllers, the default gains (README, "Gains").
The paper's "chatter" is mean |v_r - v|, a velocity error; the real chattering
of the control signal (total variation of the torques per second) is printed
beside it.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from wmr_asmc.model import config as configuration

from wmr_asmc.util import files as output
from wmr_asmc.util.destination import Destination
from wmr_asmc.util.progress import Progress

from . import metrics
from .simulate import simulate

__all__ = ["add_arguments", "run", "PAPER_TABLE1", "reproduce"]

#: Spec section 7 (paper Table 1, MATLAB/Simulink, gains unknown).
PAPER_TABLE1 = {
    ("line", "smc"): {"x_e": 0.044352, "y_e": 0.017311, "theta_e": 0.120494,
                      "mse": 0.387196, "chatter": 0.024049},
    ("line", "asmc"): {"x_e": 0.04212, "y_e": 0.0177, "theta_e": 0.121187,
                       "mse": 0.375637, "chatter": 0.007298},
    ("eight", "smc"): {"x_e": 0.38378, "y_e": 0.186752, "theta_e": 0.155788,
                       "mse": 1.550757, "chatter": 0.614466},
    ("eight", "asmc"): {"x_e": 0.134293, "y_e": 0.030149, "theta_e": 0.054614,
                        "mse": 0.748006, "chatter": 0.061435},
}
_COLUMNS = ["x_e", "y_e", "theta_e", "mse", "chatter"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--preset", choices=sorted(configuration.PRESETS), default="paper")
    parser.add_argument("--out", type=Path,
                        help="also write table1.json, the CSVs and the figures here")
    parser.add_argument("--quiet", action="store_true", help="no progress on stderr")


def reproduce(preset: str = "paper", progress: bool = False,
              scenarios: tuple[str, ...] = ("line", "eight")) -> dict:
    """(scenario, controller) -> Run for each scenario with SMC and ASMC.

    One progress bar over the simulated time of all runs, named after the
    run in progress.
    """
    configs = {(name, controller): configuration.scenario(name, controller, preset=preset)
               for name in scenarios for controller in ("smc", "asmc")}
    total = sum(config.scenario.duration for config in configs.values())
    runs = {}
    with Progress(total, "s", "table1", enabled=progress) as bar:
        for (name, controller), config in configs.items():
            bar.set_item(f"{name}/{controller}")
            offset = bar.done
            runs[name, controller] = simulate(
                config, progress=lambda reached, offset=offset: bar.set_done(offset + reached))
            bar.set_done(offset + config.scenario.duration)
    return runs


def format_table(measured: dict) -> str:
    """Markdown table: ours and the paper's, case by case."""
    header = ("| case | ctrl | source | " + " | ".join(_COLUMNS)
              + " | torque TV [N m/s] | final error |")
    lines = [header, "|" + "---|" * (header.count("|") - 1)]
    for (trajectory, controller), values in measured.items():
        ours = " | ".join(f"{values[c]:.6f}" for c in _COLUMNS)
        lines.append(f"| {trajectory} | {controller.upper()} | wmr-asmc | {ours} | "
                     f"{values['torque_variation']:.4f} | {values['final_error']:.2e} |")
        paper = PAPER_TABLE1[trajectory, controller]
        lines.append(f"| {trajectory} | {controller.upper()} | paper | "
                     + " | ".join(f"{paper[c]:.6f}" for c in _COLUMNS) + " | – | – |")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    if args.out is None:
        _table(args, ("line", "eight"))
        return 0
    from wmr_asmc.model import names

    from . import figures
    scenarios = ("line", "eight", "payload")
    family = (["table1.json"] + [f"{t}_{c}.csv" for t in ("line", "eight") for c in ("smc", "asmc")]
              + [f"fig_{name}.png" for name in scenarios])
    command = getattr(args, "command_line", ["wmr-asmc", "table1"])
    # The destination is checked (and locked) before the runs start.
    with Destination(args.out, expected_bytes=60_000_000, command=command,
                     family=family) as out:
        runs, measured = _table(args, scenarios)
        output.write_json(out.path("table1.json"), [
            {"trajectory": t, "controller": c, "metrics": m,
             "paper": PAPER_TABLE1[t, c]} for (t, c), m in measured.items()])
        for (trajectory, controller), result in runs.items():
            if trajectory == "payload":
                continue
            output.write_csv(out.path(f"{trajectory}_{controller}.csv"), names.CSV_COLUMNS,
                             result.data)
        for name in scenarios:
            pair = {c: runs[name, c] for c in ("smc", "asmc")}
            figures.write_figures(pair, args.out, f"fig_{name}")
            out.path(f"fig_{name}.png")
        out.finish(config={"preset": args.preset}, seed=None)
    print(f"figures and data written to {args.out}")
    return 0


def _table(args: argparse.Namespace, scenarios: tuple[str, ...]):
    """Simulate, print Table 1; the runs and their metrics."""
    runs = reproduce(args.preset, progress=not args.quiet, scenarios=scenarios)
    measured = {case: metrics.tracking_metrics(result.table) for case, result in runs.items()
                if case[0] != "payload"}
    print(f"Table 1 (preset {args.preset}; theta_e wrapped; chatter = mean |v_r - v| "
          "as the paper defines it; torque TV = real chattering)")
    print(format_table(measured))
    return runs, measured
