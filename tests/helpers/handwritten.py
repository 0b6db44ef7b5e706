"""Inputs and adaptive laws for comparing the hand-written ASMC steps
(bench/handwritten, mcu/bench/handwritten) with the model's wmr_asmc_step."""
from __future__ import annotations

import functools

import numpy as np

from wmr_asmc.model import functions
from wmr_asmc.model.config import scenario
from wmr_asmc.model.table import ADAPTIVE_LAWS

__all__ = ["FIELDS", "LAW_VALUES", "law_config", "model_outputs", "random_inputs",
           "state_tolerance", "changed_samples"]

#: The outputs of wmr_asmc_step and of the hand-written steps, in order, and their sizes.
FIELDS = [("torque", 2), ("voltage", 2), ("state_next", 4), ("surface", 2),
          ("velocity_error", 2), ("tracking_error", 3), ("saturated", 1)]

#: Each adaptive law with a parameter large enough that the samples show it:
#: the dead zone covers a good share of the sampled |s_i|, the projection bound
#: lies inside the Gamma_hat of random samples (0 to 60) and of the recorded
#: "eight" runs (up to about 4 on the realistic preset).
LAW_VALUES = {"paper": {}, "sigma": {"sigma": 0.05}, "e_modification": {"e_modification": 0.5},
              "dead_zone": {"dead_zone": 0.5}, "projection": {"projection_bound": 2.0}}
assert tuple(LAW_VALUES) == ADAPTIVE_LAWS


def law_config(preset: str, law: str):
    """The "eight" ASMC scenario of a preset at 1 kHz with one adaptive law selected."""
    return scenario("eight", controller="asmc", preset=preset).with_values(
        sim={"control_rate": 1000.0}, adaptive={"law": law, **LAW_VALUES[law]})


def random_inputs(rng, config):
    """pose, velocity, reference, state, parameters of one random step call."""
    pose = rng.uniform([-6, -6, -4], [6, 6, 4])
    velocity = rng.uniform([-1, -3], [1, 3])
    reference = np.concatenate([pose + rng.uniform(-1, 1, 3), rng.uniform([0, -1], [1.5, 1]),
                                rng.uniform(-0.5, 0.5, 2)])
    state = np.concatenate([rng.uniform(-0.5, 0.5, 2), rng.uniform(0, 60, 2)])
    return pose, velocity, reference, state, np.array(config.controller_vector())


@functools.cache
def _model_step():
    return functions.controller_step("asmc")


def model_outputs(inputs) -> dict[str, np.ndarray]:
    """The symbolic wmr_asmc_step evaluated (double) on one call's inputs."""
    step = _model_step()
    return dict(zip(functions.STEP_OUTPUTS, (np.asarray(v, float).ravel() for v in step(*inputs))))


def state_tolerance(inputs, want, tolerance: float) -> float:
    """Allowed |state_next - model| of a step: ``tolerance`` relative to the
    increment z_{k+1} - z_k (what the law decides, far smaller than Gamma_hat),
    plus 4 float roundings of z itself."""
    state = inputs[3]
    increment = float(np.max(np.abs(want["state_next"] - state)))
    return tolerance * max(1.0, increment) + 2.0 ** -22 * max(1.0, float(np.max(np.abs(state))))


def changed_samples(samples, preset: str, law: str, threshold: float) -> int:
    """How many of ``samples`` (inputs, model outputs) the law moves the next
    state by more than ``threshold`` from the paper's law: a hand-written step
    that ignored the law would fail on these."""
    paper = np.array(law_config(preset, "paper").controller_vector())
    changed = 0
    for inputs, want in samples:
        plain = model_outputs((*inputs[:4], paper))
        changed += int(np.max(np.abs(plain["state_next"] - want["state_next"])) > threshold)
    return changed
