"""``wmr-asmc table1``: the paper's Table 1 reproduced, beside the paper's numbers.

Both trajectories, both controllers, the default gains (README, "Gains").
The paper's "chatter" is mean |v_r - v|, a velocity error; the real chattering
of the control signal (total variation of the torques per second) is printed
beside it.  With ``--plant mujoco`` the MuJoCo robot's rows (controller at
1 kHz, ``realistic`` preset unless told otherwise) stand beside the model's
rows for the same preset and rate.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from wmr_asmc.model import config as configuration
from wmr_asmc.model.parameters import ENGINES, Config, ConfigError

from wmr_asmc.util import files as output

from . import metrics
from .simulate import simulate

__all__ = ["add_arguments", "run", "PAPER_TABLE1", "reproduce", "cases", "format_table",
           "PHYSICS_RATE"]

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
#: Controller rate of the MuJoCo comparison (and of the model rows beside it) [Hz].
PHYSICS_RATE = 1000.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--preset", choices=sorted(configuration.PRESETS), default=None,
                        help='default "paper"; "realistic" with --plant mujoco')
    parser.add_argument("--plant", choices=ENGINES, default="model",
                        help='"mujoco": add the MuJoCo robot\'s rows beside the model\'s')
    parser.add_argument("--out", type=Path,
                        help="also write table1.json, the CSVs and the figures here")
    parser.add_argument("--quiet", action="store_true", help="no progress on stderr")


def cases(preset: str = "paper", engine: str = "model",
          rate: float | None = None) -> dict[tuple[str, str], Config]:
    """(trajectory, controller) -> Config of the four cases of Table 1 on ``engine``,
    the controller at ``rate`` Hz (None: the scenario's own)."""
    configs = {}
    for trajectory in ("line", "eight"):
        for controller in ("smc", "asmc"):
            config = configuration.scenario(trajectory, controller, preset=preset)
            if rate is not None:
                config = config.with_values(sim={"control_rate": rate})
            if engine != config.plant.engine:
                config = configuration.revalidate(config.with_values(plant={"engine": engine}))
            configs[trajectory, controller] = config
    return configs


def reproduce(preset: str = "paper", progress: bool = False, engine: str = "model",
              rate: float | None = None, simulator=None) -> dict:
    """(trajectory, controller) -> Run for the four cases of Table 1.

    ``simulator(config, progress)`` runs a config on its plant (the CLI's
    ``wmr_asmc.plants.simulate``); without it only the model engine runs.
    """
    runs = {}
    for case, config in cases(preset, engine, rate).items():
        if progress:
            print(f"{case[0]} / {case[1]} ({engine}):", file=sys.stderr)
        if simulator is None:
            if engine != "model":
                raise ConfigError(f"plant.engine = {engine!r}: run it through the wmr-asmc "
                                  "command line")
            runs[case] = simulate(config, progress=progress)
        else:
            runs[case] = simulator(config, progress=progress)
    return runs


def format_table(measured: dict, beside: dict | None = None) -> str:
    """Markdown table: ours and the paper's, case by case.

    ``beside`` maps a source label (e.g. "MuJoCo") to more measured rows of
    the same cases, printed under ours.
    """
    header = ("| case | ctrl | source | " + " | ".join(_COLUMNS)
              + " | torque TV [N m/s] | final error |")
    lines = [header, "|" + "---|" * (header.count("|") - 1)]
    for (trajectory, controller), values in measured.items():
        sources = [("wmr-asmc", values)] + [(label, rows[trajectory, controller])
                                            for label, rows in (beside or {}).items()]
        for label, row in sources:
            numbers = " | ".join(f"{row[c]:.6f}" for c in _COLUMNS)
            lines.append(f"| {trajectory} | {controller.upper()} | {label} | {numbers} | "
                         f"{row['torque_variation']:.4f} | {row['final_error']:.2e} |")
        paper = PAPER_TABLE1[trajectory, controller]
        lines.append(f"| {trajectory} | {controller.upper()} | paper | "
                     + " | ".join(f"{paper[c]:.6f}" for c in _COLUMNS) + " | – | – |")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    if args.plant != "model":
        return _run_beside(args)
    preset = args.preset or "paper"
    runs = reproduce(preset, progress=not args.quiet)
    measured = {case: metrics.tracking_metrics(result.table) for case, result in runs.items()}
    print(f"Table 1 (preset {preset}; theta_e wrapped; chatter = mean |v_r - v| "
          "as the paper defines it; torque TV = real chattering)")
    print(format_table(measured))
    if args.out is not None:
        from wmr_asmc.model import names

        from . import figures
        output.write_json(args.out / "table1.json", [
            {"trajectory": t, "controller": c, "metrics": m,
             "paper": PAPER_TABLE1[t, c]} for (t, c), m in measured.items()])
        for (trajectory, controller), result in runs.items():
            output.write_csv(args.out / f"{trajectory}_{controller}.csv", names.CSV_COLUMNS,
                             result.data)
        for trajectory in ("line", "eight"):
            pair = {c: runs[trajectory, c] for c in ("smc", "asmc")}
            figures.write_figures(pair, args.out, f"fig_{trajectory}")
        payload = {c: simulate(configuration.scenario("payload", c, preset=args.preset))
                   for c in ("smc", "asmc")}
        figures.write_figures(payload, args.out, "fig_payload")
        print(f"figures and data written to {args.out}")
    return 0


def _run_beside(args: argparse.Namespace) -> int:
    """Table 1 with the rows of another plant beside the model's (same preset and rate)."""
    preset = args.preset or "realistic"
    simulator = getattr(args, "plants", None)
    simulator = simulator.simulate if simulator is not None else None
    progress = not args.quiet
    model_runs = reproduce(preset, progress, "model", PHYSICS_RATE)
    other_runs = reproduce(preset, progress, args.plant, PHYSICS_RATE, simulator)
    measured = {case: metrics.tracking_metrics(run.table) for case, run in model_runs.items()}
    other = {case: metrics.tracking_metrics(run.table) for case, run in other_runs.items()}
    label = {"mujoco": "MuJoCo"}.get(args.plant, args.plant)
    print(f"Table 1 (preset {preset}, controller at {PHYSICS_RATE:g} Hz; wmr-asmc = the "
          f"model's plant, {label} = the physical robot; theta_e wrapped; chatter = "
          "mean |v_r - v|; torque TV = real chattering)")
    print(format_table(measured, {label: other}))
    if args.out is not None:
        output.write_json(args.out / "table1.json", [
            {"trajectory": t, "controller": c, "metrics": m, args.plant: other[t, c],
             "paper": PAPER_TABLE1[t, c]} for (t, c), m in measured.items()])
        for (trajectory, controller), result in other_runs.items():
            output.write_csv(args.out / f"{trajectory}_{controller}_{args.plant}.csv",
                             list(result.columns), result.data)
        print(f"data written to {args.out}")
    return 0
