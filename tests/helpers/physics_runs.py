"""One MuJoCo run per configuration per test session (a Config is hashable)."""

from __future__ import annotations

import functools

__all__ = ["simulate_physics", "simulate_any"]


@functools.lru_cache(maxsize=None)
def simulate_physics(config):
    """The MuJoCo run of ``config`` (plant.engine = "mujoco"), cached."""
    from wmr_asmc.physics.simulate import simulate

    return simulate(config)


@functools.lru_cache(maxsize=None)
def simulate_any(config, progress=None):
    """The run of ``config`` on its own plant engine, cached (the CLI's
    dispatch; ``progress`` is not reported)."""
    from wmr_asmc import plants

    if config.plant.engine == "mujoco":
        return simulate_physics(config)
    return plants.simulate(config)
