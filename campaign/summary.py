"""runs.csv and summary.json of a campaign (both written atomically)."""

from __future__ import annotations

import csv
import io
import math
import shlex

import numpy as np

from wmr_asmc.model.parameters import CONTROLLERS
from wmr_asmc.util import files as output

from . import backend
from .runner import COLUMNS

__all__ = ["write_runs", "read_runs", "summarise", "write_summary", "SUMMARY_METRICS", "PERCENTILES",
           "replay_command"]

#: Metrics whose distribution summary.json reports.
SUMMARY_METRICS = ["mse", "x_e", "y_e", "theta_e", "chatter", "torque_variation",
                   "voltage_variation", "final_error", "final_position_error",
                   "final_heading_error", "max_lyapunov", "max_gamma", "max_integral",
                   "saturated_fraction"]
PERCENTILES = (5, 50, 95)

_INTEGER_COLUMNS = {"run", "seed", "noise_seed"}


def _text(name: str, value) -> str:
    if name in _INTEGER_COLUMNS:
        return str(int(value))
    if isinstance(value, str):
        return value
    # repr of a float is its shortest exact decimal, so the file round-trips.
    return repr(float(value))


def write_runs(path, rows: list[dict]) -> None:
    """runs.csv: header row, then one row per (run, controller)."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(COLUMNS)
    for row in rows:
        writer.writerow([_text(name, row[name]) for name in COLUMNS])
    output.atomic_write_text(path, buffer.getvalue())


def read_runs(path) -> list[dict]:
    """Rows of a runs.csv, numbers parsed."""
    with open(path, newline="", encoding="utf-8") as stream:
        rows = list(csv.DictReader(stream))
    parsed = []
    for row in rows:
        parsed.append({name: (value if name == "controller" else
                              int(value) if name in _INTEGER_COLUMNS else float(value))
                       for name, value in row.items()})
    return parsed


def replay_command(config_path: str, seed: int, out: str, simulator: str) -> str:
    """The command that re-runs one run (both controllers) from its seed alone."""
    words = ["wmr-asmc", "sweep", "--config", shlex.quote(str(config_path)),
             "--replay", str(seed), "--out", shlex.quote(str(out))]
    if simulator != backend.BACKEND:
        words += ["--backend", simulator]
    return " ".join(words)


def _percentiles(values: np.ndarray) -> dict[str, float | None]:
    finite = values[np.isfinite(values)]
    if finite.size == 0:
        return {**{f"p{q}": None for q in PERCENTILES}, "max": None}
    summary = {f"p{q}": float(np.percentile(finite, q)) for q in PERCENTILES}
    summary["max"] = float(finite.max())
    return summary


def _worst(rows: list[dict]) -> dict:
    """The row with the largest final-window position error; a non-finite run is
    worse than any finite one.  (Not the MSE: that mostly measures the sampled
    start offset, which every controller pays in its first seconds.)"""
    def badness(row):
        error = row["final_position_error"]
        return math.inf if not row["finite"] or not math.isfinite(error) else error
    return max(rows, key=badness)


def summarise(rows: list[dict], *, config_path: str, seed: int, runs: int, out: str,
              ranges: dict, backend_name: str) -> dict:
    """summary.json content: convergence per controller, percentiles, worst runs."""
    by_controller = {kind: [r for r in rows if r["controller"] == kind] for kind in CONTROLLERS}
    controllers = {}
    worst_rows = {}
    for kind, kind_rows in by_controller.items():
        converged = sum(1 for r in kind_rows if r["converged"] == 1.0)
        finite = sum(1 for r in kind_rows if r["finite"] == 1.0)
        worst = _worst(kind_rows)
        worst_rows[kind] = worst
        controllers[kind] = {
            "runs": len(kind_rows),
            "converged": converged,
            "convergence_rate": converged / len(kind_rows) if kind_rows else None,
            "finite": finite,
            "percentiles": {name: _percentiles(np.array([r[name] for r in kind_rows]))
                            for name in SUMMARY_METRICS},
            "worst": _describe_worst(worst, config_path, out, backend_name),
        }
    pairs = list(zip(by_controller["smc"], by_controller["asmc"]))
    comparison = {
        "asmc_lower_mse_fraction": _fraction([a["mse"] < s["mse"] for s, a in pairs]),
        "asmc_lower_voltage_variation_fraction":
            _fraction([a["voltage_variation"] < s["voltage_variation"] for s, a in pairs]),
        "asmc_lower_chatter_fraction": _fraction([a["chatter"] < s["chatter"] for s, a in pairs]),
    }
    overall = _worst(rows)
    return {
        "runs": runs,
        "seed": seed,
        "config": str(config_path),
        "backend": backend_name,
        "ranges": ranges,
        "definitions": {
            "run": "one sampled parameter set, simulated with both controllers "
                   "(two rows of runs.csv, same world and same sensor noise)",
            "converged": f"finite, and over the last {backend.FINAL_WINDOW:.0%} of the run "
                         f"sqrt(x_e^2 + y_e^2) <= {backend.CONVERGED_POSITION:g} m and "
                         f"|theta_e| <= {backend.CONVERGED_HEADING:g} rad (true error)",
            "max_lyapunov": "max over samples of V = V1 + V2, V1 = (x_e^2 + y_e^2)/2 + "
                            "(1 - cos theta_e)/k2, V2 = s's/2 + sum_i (Gamma_hat_i - "
                            "Gamma*_i)^2/(2 rho_i) (ASMC; SMC: s's/2), Gamma*_i = max over "
                            "the run of |delta_i|, delta = (E_true - E_nominal) tau + tau_d",
            "max_gamma": "max over samples and channels of Gamma_hat_i (SMC: K)",
            "worst": "largest final_position_error (max position error over the final "
                     "window); a non-finite run is worst",
        },
        "controllers": controllers,
        "comparison": comparison,
        "worst": {**_describe_worst(overall, config_path, out, backend_name),
                  "controller": overall["controller"]},
    }


def _fraction(flags: list[bool]) -> float | None:
    return sum(flags) / len(flags) if flags else None


def _describe_worst(row: dict, config_path: str, out: str, simulator: str) -> dict:
    return {
        "run": int(row["run"]),
        "seed": int(row["seed"]),
        "mse": row["mse"] if math.isfinite(row["mse"]) else None,
        "final_position_error": (row["final_position_error"]
                                 if math.isfinite(row["final_position_error"]) else None),
        "converged": bool(row["converged"] == 1.0),
        "replay": replay_command(config_path, int(row["seed"]),
                                 f"{out}/replay_{int(row['seed'])}", simulator),
    }


def write_summary(path, summary: dict) -> None:
    output.write_json(path, summary)
