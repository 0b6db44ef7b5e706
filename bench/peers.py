"""Every speed claim against the peer a user would otherwise write, side by side in one run.

    .venv/bin/python bench/peers.py [--duration S] [--runs R] [--control-seconds S]
                                    [--instructions] [--write]

One run (the 60 s eight at 1 ms, ASMC, paper preset), the same process,
timed back to back:

* ``sim.simulate`` as a caller of the Python API gets it (compiled rollout,
  warm cache, metrics included);
* the plain-Python float loop (bench/python_loop.py): the fairest single-run peer;
* the numpy loop on 2-element vectors (bench/numpy_baseline.py);
* python-control: the same closed loop as one ``nlsys``, integrated by
  ``input_output_response`` (scipy's RK45, output every dt) over the first
  ``--control-seconds`` and scaled to the run: it is too slow to run whole.

``sim.simulate`` and the plain-Python loop are timed in turn, five times
each, and the ratio is of their medians, as for the campaign below.

A campaign (``--runs`` runs of the eight, ``--duration`` s each, one core),
the sampled robots, disturbances and starts of ``wmr-asmc sweep``:

* numpy vectorised across the runs (bench/numpy_runs.py): the campaign peer;
* ``sim.simulate`` once per run on the same configs: the same work;
* ``wmr-asmc sweep --workers 1`` on the campaign itself (every controller kind
  on each world, a sampled-data controller at the drawn rate, sensor noise;
  one untimed run first, so the C simulator's build is not timed): not the same
  work (one law evaluation per control period instead of four per step),
  so its run-periods/s are printed beside, not as a ratio of like for like.

The numpy peer and the sweep are timed in turn, three times each, and the
ratio is of their medians, so a drift of the host's speed moves both alike.

The peers are checked before they are timed as peers: their trajectories
(pose, velocity, Gamma_hat every second) and metrics agree with
``sim.simulate`` (maximum absolute and relative differences are printed; the
target is 1e-12).  In a campaign a few runs depart: in those seen (a heavy robot
with a light inertia, Gamma_hat above 90 within 0.2 s) a difference in the
last bits, from the order of evaluation, grows to 1e-3 within 2 s, and the
plain-Python loop departs from ``sim.simulate`` there in the same way.
They are counted and listed, not hidden: the target is 1e-12 on at least
99 % of the runs, and the agreement printed is over those.  ``--instructions``
also counts the same work in instructions, after the timings
(bench/peer_instructions.py: callgrind, about ten minutes), a measure
without the host's drift that decides no goal.  ``--write``
stores everything in docs/results/raw/peers.json and the rendered table as
the result ``peers``.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy_baseline  # noqa: E402
import numpy_runs  # noqa: E402
import peer_instructions  # noqa: E402
import python_loop  # noqa: E402

from wmr_asmc.model import config as configuration  # noqa: E402
from wmr_asmc.model import kinds, names  # noqa: E402
from wmr_asmc.sim import metrics as run_metrics  # noqa: E402
from wmr_asmc.sim.simulate import simulate  # noqa: E402
from wmr_asmc.util import result_files  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "docs" / "results" / "raw" / "peers.json"
AGREEMENT = 1e-12
#: The columns compared: pose, velocity, Gamma_hat.
_COLUMNS = ["x", "y", "theta", "v", "w", "gamma1", "gamma2"]
_JOINT = [0, 1, 2, 3, 4, 7, 8]   # the same entries of the joint state of the peers
GOALS = {"simulate_vs_python_loop": 50.0, "sweep_per_core_vs_numpy_runs": 3.0}


def timed(function, *arguments):
    begin = time.perf_counter()
    value = function(*arguments)
    return time.perf_counter() - begin, value


def _every_second(run, dt: float) -> np.ndarray:
    stride = int(round(1.0 / dt))
    return run.data[::stride][:, [names.CSV_COLUMNS.index(c) for c in _COLUMNS]]


def _relative(mine: dict, theirs: dict) -> float:
    return max(abs(mine[k] - theirs[k]) / max(abs(theirs[k]), 1e-300) for k in mine)


def _control_peer(config, seconds: float) -> float:
    """Wall seconds of python-control's nlsys over ``seconds`` of the run."""
    import control

    gains, world, _ = numpy_baseline.from_config(config)
    dt = config.sim.dt

    def update(t, state, inputs, params):
        return np.array(python_loop.rates(gains, world, state, t,
                                          python_loop.reference_eight(t))[0])

    gamma0 = config.adaptive.gamma0
    start = np.array([*config.scenario.q0, 0.0, 0.0, 0.0, 0.0, *gamma0], dtype=float)
    system = control.nlsys(update, None, states=9, inputs=0, outputs=9, name="closed_loop")
    times = np.arange(0.0, seconds + dt / 2, dt)
    begin = time.perf_counter()
    control.input_output_response(system, times, 0, start, solve_ivp_method="RK45")
    return time.perf_counter() - begin


#: Timed runs of the project's simulate and of the plain-Python loop, in turn (median).
REPEATS = 5
#: Alternating timings of the campaign peer and of the sweep (median of each).
CAMPAIGN_REPEATS = 3


def _alternating_medians(first, second, *arguments):
    """The median wall seconds of REPEATS calls of ``first`` and of ``second``,
    called in turn (first, second, first, ...) so a drift of a shared host's
    speed moves both alike, and one call's result of each."""
    times = ([], [])
    kept = [None, None]
    for repeat in range(REPEATS):
        for index, function in enumerate((first, second)):
            seconds, value = timed(function, *arguments)
            times[index].append(seconds)
            # Each result but the first dropped at once: holding five runs'
            # tables would time fresh pages.
            if repeat == 0:
                kept[index] = value
            del value
    return statistics.median(times[0]), kept[0], statistics.median(times[1]), kept[1]


def single_run(config, control_seconds: float) -> dict:
    duration, dt = config.scenario.duration, config.sim.dt
    simulate(config)                                   # warm: the cached build is loaded
    # Medians of REPEATS runs each: one 0.04 s timing moves by a tenth from run to run.
    project, run, loop, (_, kept, loop_metrics) = _alternating_medians(
        simulate, python_loop.rollout, config)
    project_metrics = run_metrics.tracking_metrics(run.table)
    baseline, states = timed(numpy_baseline.rollout, config)
    stride = int(round(1.0 / dt))
    reference = _every_second(run, dt)
    control_seconds = min(control_seconds, duration)
    control_wall = _control_peer(config, control_seconds) * duration / control_seconds
    return {
        "run": f"{config.scenario.trajectory} {duration:g} s at {dt:g} s, "
               f"{config.scenario.controller}, {config.preset} preset",
        "seconds": {"simulate": project, "python_loop": loop, "numpy_baseline": baseline,
                    "python_control_nlsys": control_wall},
        "python_control_seconds_simulated": control_seconds,
        "agreement": {
            "python_loop_trajectory": float(np.max(np.abs(np.array(kept)[:, _JOINT] - reference))),
            "python_loop_metrics_relative": _relative(loop_metrics, project_metrics),
            "numpy_baseline_trajectory": float(np.max(np.abs(states[::stride][:, _JOINT]
                                                             - reference)))}}


def campaign(base, runs: int, duration: float) -> dict:
    config = base.with_values(scenario={"duration": duration})
    configs = numpy_runs.campaign_configs(config, runs)
    # The peer and the sweep alternate, CAMPAIGN_REPEATS times each, and each
    # keeps its median: a drift of a shared host's speed then moves both alike.
    numpy_seconds, sweep_seconds = [], []
    with _sweep_command(runs, duration) as sweep:
        for repeat in range(CAMPAIGN_REPEATS):
            seconds, peer = timed(numpy_runs.rollout, configs)
            numpy_seconds.append(seconds)
            if repeat == 0:
                _, kept, peer_metrics = peer
            del peer
            sweep_seconds.append(sweep())
    vectorised, sweep_wall = statistics.median(numpy_seconds), statistics.median(sweep_seconds)
    simulate(configs[0])
    begin = time.perf_counter()
    trajectories, relative = [], []
    for index, one in enumerate(configs):
        run = simulate(one)
        trajectories.append(float(np.max(np.abs(kept[:, _JOINT, index]
                                                - _every_second(run, one.sim.dt)))))
        mine = {k: float(v[index]) for k, v in peer_metrics.items()}
        relative.append(_relative(mine, run_metrics.tracking_metrics(run.table)))
    per_run = time.perf_counter() - begin
    agreeing = [t for t in trajectories if t <= AGREEMENT]
    periods = runs * int(round(duration / config.sim.dt))
    return {"runs": runs, "duration": duration, "run_periods": periods,
            "seconds": {"numpy_runs": vectorised, "simulate_per_run": per_run,
                        "sweep_workers_1": sweep_wall},
            "sweep_run_periods": len(kinds.NAMES) * periods,
            "repeats": {"numpy_runs": numpy_seconds, "sweep_workers_1": sweep_seconds},
            "agreement": {"numpy_runs_trajectory": max(agreeing or [math.nan]),
                          "numpy_runs_metrics_relative": max(
                              [r for r, t in zip(relative, trajectories) if t <= AGREEMENT]
                              or [math.nan])},
            "runs_agreeing": len(agreeing),
            "disagreeing_runs": {str(i): {"trajectory": t, "metrics_relative": r}
                                 for i, (t, r) in enumerate(zip(trajectories, relative))
                                 if t > AGREEMENT}}


@contextlib.contextmanager
def _sweep_command(runs: int, duration: float):
    """A function giving the wall seconds of one ``wmr-asmc sweep --workers 1``
    (a fresh process) on the paper campaign (peer_instructions.sweep_command)."""
    with peer_instructions.sweep_command(duration, runs) as (command, out):
        def once() -> float:
            shutil.rmtree(out, ignore_errors=True)
            begin = time.perf_counter()
            subprocess.run(command, cwd=ROOT, check=True, capture_output=True)
            return time.perf_counter() - begin
        yield once


def ratios(single: dict, many: dict) -> dict:
    s, m = single["seconds"], many["seconds"]
    return {"simulate_vs_python_loop": s["python_loop"] / s["simulate"],
            "simulate_vs_numpy_baseline": s["numpy_baseline"] / s["simulate"],
            "simulate_vs_python_control_nlsys": s["python_control_nlsys"] / s["simulate"],
            "python_loop_vs_numpy_baseline": s["numpy_baseline"] / s["python_loop"],
            "simulate_per_run_vs_numpy_runs": m["numpy_runs"] / m["simulate_per_run"],
            "sweep_per_core_vs_numpy_runs":
                (many["sweep_run_periods"] / m["sweep_workers_1"])
                / (many["run_periods"] / m["numpy_runs"])}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=2.0,
                        help="seconds of each campaign run (default 2)")
    parser.add_argument("--runs", type=int, default=1000, help="campaign runs (default 1000)")
    parser.add_argument("--control-seconds", type=float, default=2.0,
                        help="seconds python-control integrates (scaled to the run)")
    parser.add_argument("--instructions", action="store_true",
                        help="also count the same work in instructions (callgrind, "
                             "bench/peer_instructions.py; about ten minutes)")
    parser.add_argument("--write", action="store_true", help=f"write {RESULTS.relative_to(ROOT)}")
    args = parser.parse_args(argv)
    if args.instructions and not peer_instructions.available():
        parser.error("--instructions: valgrind is not installed (Debian: apt-get install valgrind)")
    base = configuration.scenario("eight", "asmc")
    load = os.getloadavg()[0]
    single = single_run(base, args.control_seconds)
    many = campaign(base, args.runs, args.duration)
    result = {"single_run": single, "campaign": many, "ratios": ratios(single, many),
              "goals": GOALS, "agreement_target": AGREEMENT,
              "load_average": [load, os.getloadavg()[0]],
              "versions": result_files.versions("casadi", "numpy", "control", "scipy")}
    report(result)
    if args.instructions:        # after the timings: the load average is theirs
        result["instructions"] = peer_instructions.measure(base.scenario.duration, args.runs,
                                                           args.duration)
        result["versions"].update(result_files.versions("valgrind"))
        print(peer_instructions.sentence(result["instructions"]))
    if args.write:
        RESULTS.parent.mkdir(parents=True, exist_ok=True)
        RESULTS.write_text(json.dumps(result, allow_nan=False, indent=2, sort_keys=True) + "\n")
        print(f"wrote {RESULTS.relative_to(ROOT)}")
        import render_benchmarks
        print(render_benchmarks.publish(RESULTS.stem))
    agreed = all(value <= AGREEMENT for part in (single, many)
                 for value in part["agreement"].values())
    return 0 if agreed and many["runs_agreeing"] >= 0.99 * many["runs"] else 1


def report(result: dict) -> None:
    single, many, ratio = result["single_run"], result["campaign"], result["ratios"]
    s = single["seconds"]
    print(f"one run: {single['run']} (load average {result['load_average'][0]:.1f})")
    print(f"  sim.simulate                    {s['simulate']:8.3f} s")
    print(f"  plain-Python float loop         {s['python_loop']:8.3f} s   "
          f"simulate is {ratio['simulate_vs_python_loop']:.1f}x faster "
          f"(goal >= {GOALS['simulate_vs_python_loop']:g}x)")
    print(f"  numpy on 2-vectors              {s['numpy_baseline']:8.3f} s   "
          f"{ratio['simulate_vs_numpy_baseline']:.1f}x; the float loop is "
          f"{ratio['python_loop_vs_numpy_baseline']:.1f}x faster than it")
    print(f"  python-control nlsys (scaled)   {s['python_control_nlsys']:8.3f} s   "
          f"{ratio['simulate_vs_python_control_nlsys']:.0f}x "
          f"({single['python_control_seconds_simulated']:g} s simulated)")
    m = many["seconds"]
    print(f"campaign: {many['runs']} runs x {many['duration']:g} s, one core")
    print(f"  numpy across runs               {m['numpy_runs']:8.3f} s   "
          f"{many['run_periods'] / m['numpy_runs'] / 1e6:.3f} M run-periods/s")
    print(f"  sim.simulate per run            {m['simulate_per_run']:8.3f} s   "
          f"{ratio['simulate_per_run_vs_numpy_runs']:.2f}x numpy across runs")
    print(f"  wmr-asmc sweep --workers 1      {m['sweep_workers_1']:8.3f} s   "
          f"{many['sweep_run_periods'] / m['sweep_workers_1'] / 1e6:.3f} M run-periods/s "
          f"({len(kinds.NAMES)} kinds per world, sampled controller, noise): "
          f"{ratio['sweep_per_core_vs_numpy_runs']:.2f}x numpy across runs per core "
          f"(goal >= {GOALS['sweep_per_core_vs_numpy_runs']:g}x)")
    agreement = {**single["agreement"], **many["agreement"]}
    print("agreement with sim.simulate: " + ", ".join(f"{k} {v:.1e}" for k, v in agreement.items()))
    print(f"campaign runs agreeing to {result['agreement_target']:g}: {many['runs_agreeing']} of "
          f"{many['runs']}; the others: " + ", ".join(
              f"run {i} {d['trajectory']:.1e}" for i, d in many["disagreeing_runs"].items()))


if __name__ == "__main__":
    sys.exit(main())
