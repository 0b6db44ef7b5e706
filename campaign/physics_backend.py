"""Campaign runs on the MuJoCo robot (``wmr-asmc sweep --plant mujoco``).

The sampled world of a run (:mod:`campaign.sampling`) becomes a MuJoCo
configuration: the true m and I of the robot body, the disturbance as a
force and torque on the chassis, the start pose, the controller rate, and
the run's sensor noise as the plant's measurement noise (standard deviations
of the run, seeded by its ``noise_seed``, drawn by numpy inside
:mod:`wmr_asmc.physics.simulate`).  A run that makes MuJoCo unstable counts
as not finite, like a diverged run of the other backends.

The lumped uncertainty delta of eq. (25), which runs.csv summarises as
Gamma*, is for a physical plant what the body's measured acceleration has
beyond the nominal E tau: delta = d/dt [v, omega] - E_nominal tau, the
acceleration by central differences of the true v and omega.
"""

from __future__ import annotations

import numpy as np

from wmr_asmc.model import config as configuration
from wmr_asmc.model.parameters import Config
from wmr_asmc.physics import simulate as physics

from .sampling import RunSample, apply

__all__ = ["physics_series", "physics_config"]


def physics_config(config: Config, sample: RunSample, controller: str) -> Config:
    """The MuJoCo configuration of one run with one controller."""
    scenario = apply(config, sample, controller)
    return configuration.revalidate(scenario.with_values(plant={
        "engine": "mujoco", "position_noise": sample.position_noise,
        "heading_noise": sample.heading_noise, "velocity_noise": sample.velocity_noise,
        "noise_seed": int(sample.noise_seed)}))


def _nominal_acceleration(config: Config, torque_r: np.ndarray, torque_l: np.ndarray):
    """E_nominal tau of eq. (11) from the controller's own parameters, per sample."""
    from .backend import _nominal_matrix

    matrix = np.asarray(_nominal_matrix(np.array(config.controller_vector())))
    return matrix @ np.vstack([torque_r, torque_l])


def physics_series(config: Config, sample: RunSample, controller: str,
                   columns: list[str]) -> np.ndarray:
    """Per-sample rows (``columns``, the campaign's series) of one run on MuJoCo."""
    scenario = physics_config(config, sample, controller)
    try:
        run = physics.simulate(scenario)
    except physics.PhysicsDiverged:
        samples = int(round(scenario.scenario.duration / scenario.sample_period)) + 1
        return np.full((samples, len(columns)), np.nan)
    table = run.table
    beta = scenario.sliding.beta
    rates = np.vstack([np.gradient(table["v"], table["t"]), np.gradient(table["w"], table["t"])])
    delta = rates - _nominal_acceleration(scenario, table["tau_r"], table["tau_l"])
    extra = {"integral_v": (table["s1"] - table["e_v"]) / beta,
             "integral_w": (table["s2"] - table["e_w"]) / beta,
             "delta1": delta[0], "delta2": delta[1], "saturated": run.saturated}
    return np.column_stack([extra[name] if name in extra else table[name] for name in columns])
