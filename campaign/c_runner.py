"""The campaign's fast path: campaign/c/campaign_sim.c, many runs per process.

It is compiled from generated/double/ (the model's raw CasADi Functions) and
its own loop, which is the sampled loop of the thin simulator sim/c/main.c
(same times, same noise generator and order): a test proves that a run here
gives the numbers :func:`campaign.backend.series_metrics` computes from the
thin simulator's table of the same run.
"""

from __future__ import annotations

import fcntl
import hashlib
import os
import subprocess
from pathlib import Path

from wmr_asmc.model.parameters import Config, ConfigError
from wmr_asmc.util.cache import cache_directory

__all__ = ["build", "run_scores", "RESULT_NAMES", "SOURCE"]

REPOSITORY = Path(__file__).resolve().parent.parent
SOURCE = REPOSITORY / "campaign" / "c" / "campaign_sim.c"
#: The sensor-noise generator shared with the thin C simulator.
NOISE_HEADER = REPOSITORY / "sim" / "c" / "sensor_noise.h"
GENERATED = REPOSITORY / "generated"
BUILD = cache_directory() / "campaign" / hashlib.sha256(str(REPOSITORY).encode()).hexdigest()[:16]
FUNCTIONS = ["wmr_asmc_step", "wmr_smc_step", "wmr_plant_ode", "wmr_plant_rk4",
             "wmr_reference_eight", "wmr_reference_line", "wmr_tracking_error"]

#: What one result line carries after its leading finite flag (campaign_sim.c order).
RESULT_NAMES = ["x_e", "y_e", "theta_e", "mse", "chatter", "torque_variation",
                "voltage_variation", "final_error", "final_position_error",
                "final_heading_error", "max_lyapunov", "max_gamma", "gamma_star_1",
                "gamma_star_2", "max_integral", "saturated_fraction", "rms"]

_TRAJECTORIES = {"line": 0, "eight": 1}


def build() -> Path:
    """Compile (if any source is newer than the executable) and return its path."""
    BUILD.mkdir(parents=True, exist_ok=True)
    executable = BUILD / "campaign_sim"
    sources = [SOURCE] + [GENERATED / "double" / f"{name}.c" for name in FUNCTIONS]
    headers = list((GENERATED / "double").glob("*.h")) + [GENERATED / "wmr_dimensions.h",
                                                          NOISE_HEADER]
    with open(BUILD / ".lock", "w") as lock:
        # Several worker processes may start at once; one compiles, the others wait.
        fcntl.flock(lock, fcntl.LOCK_EX)
        newest = max(path.stat().st_mtime for path in sources + headers)
        if not executable.exists() or executable.stat().st_mtime < newest:
            temporary = BUILD / "campaign_sim.tmp"
            done = subprocess.run(
                [os.environ.get("CC", "cc"), "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O2",
                 f"-I{GENERATED}", f"-I{GENERATED / 'double'}", f"-I{NOISE_HEADER.parent}",
                 *map(str, sources), "-lm",
                 "-o", str(temporary)], capture_output=True, text=True)
            if done.returncode != 0:
                raise RuntimeError(f"building {SOURCE.name} failed:\n{done.stderr}")
            temporary.replace(executable)
    return executable


def _numbers(values) -> str:
    return " ".join(float(v).hex() for v in values)


def input_line(scenario: Config, nominal_world: list[float], noise: list[float],
               noise_seed: int) -> str:
    """One run for campaign_sim: ``scenario`` is already the sampled, sampled-mode config."""
    trajectory = scenario.scenario.trajectory
    if trajectory not in _TRAJECTORIES:
        raise ConfigError(f"scenario.trajectory = {trajectory!r}: the C campaign simulator "
                          "has only the generated references \"line\" and \"eight\" "
                          "(use --backend python)")
    if scenario.sim.control_rate <= 0:
        raise ConfigError("sim.control_rate = 0: campaigns run the sampled controller")
    samples = int(round(scenario.scenario.duration / scenario.sample_period)) + 1
    initial = list(scenario.scenario.q0) + [0.0, 0.0] + scenario.initial_controller_state()
    kind = 1 if scenario.scenario.controller == "asmc" else 0
    return " ".join([str(kind), str(_TRAJECTORIES[trajectory]),
                     str(scenario.steps_per_sample), str(samples),
                     float(scenario.sim.dt).hex(), str(int(noise_seed)), _numbers(noise),
                     _numbers(scenario.controller_vector()), _numbers(scenario.plant_vector()),
                     _numbers(nominal_world), _numbers(initial)])


def run_scores(lines: list[str], final_window: float) -> list[dict[str, float] | None]:
    """Run every line in one process; None for a run that went non-finite."""
    executable = build()
    done = subprocess.run([str(executable), repr(final_window)], input="\n".join(lines) + "\n",
                          capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"campaign_sim failed ({done.returncode}): {done.stderr.strip()}")
    results = []
    for text in done.stdout.splitlines():
        words = text.split()
        if words[0] == "0":
            results.append(None)
        else:
            results.append({name: float(word) for name, word in zip(RESULT_NAMES, words[1:])})
    if len(results) != len(lines):
        raise RuntimeError(f"campaign_sim answered {len(results)} of {len(lines)} runs")
    return results
