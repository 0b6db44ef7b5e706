"""The results ``verbs`` and ``peers``: the tables of docs/benchmarks.md,
rendered from the raw measurements the benches write.

    .venv/bin/python bench/render_benchmarks.py

``bench/verbs.py --write`` and ``bench/peers.py --write`` write their raw
measurement to docs/results/raw/ and call :func:`publish`, which stores the
rendered table as docs/results/<name>.json (util/result_files.py) and re-renders
every page that quotes it.  No number in those tables is typed by hand.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RAW = ROOT / "docs" / "results" / "raw"

sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

import peer_instructions  # noqa: E402


def _seconds(value: float) -> str:
    return f"{value:.2f} s" if value < 100 else f"{value:.0f} s"


def verbs(result: dict) -> str:
    lines = ["| what the user runs | wall time (median) | goal | met | where the time goes "
             "(cProfile, cumulative; make demo: its steps) |", "|---|---|---|---|---|"]
    for row in result["verbs"]:
        parts = "; ".join(f"{part['part']} {_seconds(part['seconds'])}"
                          for part in row["breakdown"][:4])
        cold = (f" (first run ever, compiling: {_seconds(row['cold_cache_seconds'])})"
                if "cold_cache_seconds" in row else "")
        lines.append(f"| `{row['name']}` | {_seconds(row['seconds'])}{cold} | "
                     f"≤ {row['goal_seconds']:g} s | {'met' if row['met'] else 'not met'} | "
                     f"{parts} |")
    loads = ", ".join(f"{row['load_average']:.1f}" for row in result["verbs"])
    lines.append("")
    lines.append(f"Load average while measured: {loads} (2 cores; the goals are for an idle "
                 f"machine). Python {result['versions']['python']}, CasADi "
                 f"{result['versions']['casadi']}, numpy {result['versions']['numpy']}.")
    return "\n".join(lines)


def peers(result: dict) -> str:
    single, many, ratio = result["single_run"], result["campaign"], result["ratios"]
    s, m, agree = single["seconds"], many["seconds"], {**single["agreement"],
                                                         **many["agreement"]}
    goal = result["goals"]
    lines = [f"One run: {single['run']}, one process, back to back.", "",
             "| peer | wall time | `sim.simulate` is | agreement with `sim.simulate` |",
             "|---|---|---|---|",
             f"| `sim.simulate` (compiled rollout, warm cache, metrics) | {s['simulate']:.3f} s | – | – |",
             f"| plain-Python float loop (`bench/python_loop.py`) | {s['python_loop']:.2f} s | "
             f"{ratio['simulate_vs_python_loop']:.1f}x faster (goal ≥ "
             f"{goal['simulate_vs_python_loop']:g}x: "
             f"{'met' if ratio['simulate_vs_python_loop'] >= goal['simulate_vs_python_loop'] else 'not met'}) | "
             f"trajectory {agree['python_loop_trajectory']:.1e}, metrics "
             f"{agree['python_loop_metrics_relative']:.1e} relative |",
             f"| numpy on 2-element vectors (`bench/numpy_baseline.py`) | "
             f"{s['numpy_baseline']:.2f} s | {ratio['simulate_vs_numpy_baseline']:.0f}x faster "
             f"(the float loop is {ratio['python_loop_vs_numpy_baseline']:.1f}x faster than it) | "
             f"trajectory {agree['numpy_baseline_trajectory']:.1e} |",
             f"| python-control `nlsys` + `input_output_response` (RK45), "
             f"{single['python_control_seconds_simulated']:g} s simulated, scaled | "
             f"{s['python_control_nlsys']:.1f} s | "
             f"{ratio['simulate_vs_python_control_nlsys']:.0f}x faster | other integrator |",
             "",
             f"Campaign: {many['runs']} runs × {many['duration']:g} s of the eight (the sampled "
             "robots, disturbances and starts of `sweep`), one core.", "",
             "| peer | wall time | run-periods/s | ratio | agreement |", "|---|---|---|---|---|",
             f"| numpy vectorised across the runs (`bench/numpy_runs.py`) | "
             f"{m['numpy_runs']:.2f} s | {many['run_periods'] / m['numpy_runs'] / 1e6:.2f} M | – | "
             f"trajectory {agree['numpy_runs_trajectory']:.1e}, metrics "
             f"{agree['numpy_runs_metrics_relative']:.1e} relative, on "
             f"{many['runs_agreeing']} of {many['runs']} runs (the others below) |",
             f"| `sim.simulate` once per run, same configs (same work) | "
             f"{m['simulate_per_run']:.2f} s | "
             f"{many['run_periods'] / m['simulate_per_run'] / 1e6:.2f} M | "
             f"{ratio['simulate_per_run_vs_numpy_runs']:.1f}x numpy across runs | – |",
             f"| `wmr-asmc sweep --workers 1` (every controller kind, sampled controller, noise: "
             f"other work), whole process | {m['sweep_workers_1']:.2f} s | "
             f"{many['sweep_run_periods'] / m['sweep_workers_1'] / 1e6:.2f} M | "
             f"{ratio['sweep_per_core_vs_numpy_runs']:.1f}x numpy across runs per core (goal ≥ "
             f"{goal['sweep_per_core_vs_numpy_runs']:g}x: "
             f"{'met' if ratio['sweep_per_core_vs_numpy_runs'] >= goal['sweep_per_core_vs_numpy_runs'] else 'not met'}) | – |",
             "",
             "Runs that depart from `sim.simulate` by more than "
             f"{result['agreement_target']:g}: "
             + (", ".join(f"run {i} ({d['trajectory']:.1e})"
                          for i, d in many["disagreeing_runs"].items()) or "none") + ".",
             "",
             *([peer_instructions.sentence(result["instructions"]), ""]
               if "instructions" in result else []),
             f"Load average {result['load_average'][0]:.1f} at the start, "
             f"{result['load_average'][1]:.1f} at the end (2 cores). "
             + ", ".join(f"{k} {v}" for k, v in sorted(result["versions"].items())) + "."]
    return "\n".join(lines)


#: Each result: the raw measurement the bench writes, and its renderer.
RENDERERS = {"verbs": verbs, "peers": peers}


def publish(name: str) -> Path:
    """Store the rendered table of bench ``name``'s raw measurement as the
    result ``name`` (docs/results/NAME.json) and re-render the pages."""
    from wmr_asmc.util import result_files

    raw = json.loads((RAW / f"{name}.json").read_text(encoding="utf-8"))
    # The command that measures it all again (the counts too, when it has them).
    command = f"bench/{name}.py {'--instructions ' if 'instructions' in raw else ''}--write"
    path = result_files.write(result_files.from_text(
        name, command, RENDERERS[name](raw), raw["versions"]))
    result_files.refresh_pages(result_files.pages())
    return path


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.parse_args(argv)
    for name in RENDERERS:
        if (RAW / f"{name}.json").exists():
            print(publish(name))
    return 0


if __name__ == "__main__":
    sys.exit(main())
