"""Re-evaluate a claim's derivative at one point along a second path.

The check differentiates symbolically (``jtimes`` in :mod:`stability.lyapunov`).
Here the same quantity is recomputed numerically from the *named* model
Functions the simulator and generated C use (``wmr_<kind>_law``,
``wmr_plant_ode``, ``wmr_kinematics``, ``wmr_tracking_error``): the vector
field F is evaluated at the point X, and dV/dt is the central difference
(V(X + h F) - V(X - h F)) / (2 h).  Agreement of the two is the evidence that
a counterexample is a property of the model, not of the search.
"""

from __future__ import annotations

from functools import lru_cache

import casadi as ca
import numpy as np

from wmr_asmc.model import functions, names
from wmr_asmc.model.parameters import Config
from wmr_asmc.model.symbols import unpack

from . import lyapunov

__all__ = ["value", "STEP"]

#: Central-difference step along F [s]: truncation ~h^2, roundoff ~1e-16/h.
STEP = 1e-6


@lru_cache(maxsize=None)
def _named(kind: str):
    return (functions.control_law_function(kind), functions.plant_ode(),
            functions.kinematics(), functions.tracking_error())


def _setup(claim: str):
    """(kind, true scale?, integral free?) of each claim's closed loop."""
    if claim.startswith("reaching"):
        return "smc", False, True
    if claim == "theorem1":
        return "asmc", True, True
    if claim == "theorem1_restricted":
        return "asmc", True, False
    return "asmc", False, True


def value(config: Config, claim: str, point: dict, gamma_star) -> float:
    """The objective of ``claim`` at box point ``point`` (name -> value)."""
    from .claims import true_scale   # claims imports this module

    kind, scaled, integral_free = _setup(claim)
    law, plant_ode, kinematics, tracking_error = _named(kind)
    parameters = ca.DM(lyapunov.claim_parameters(config))
    scale = true_scale(config) if scaled else (1.0, 1.0)
    world = ca.DM(lyapunov.world_parameters(config, *scale))
    gains = {k: float(v) for k, v in zip(names.CONTROLLER_PARAMETERS, np.asarray(parameters).ravel())}
    xi = ca.DM([point[n] for n in lyapunov.VARIABLES])
    x_symbol = ca.SX.sym("xi", len(lyapunov.VARIABLES))
    state = ca.Function("state", [x_symbol], [lyapunov.joint_state(
        unpack(x_symbol, lyapunov.VARIABLES), gains, integral_free)])(xi)
    state = np.asarray(state).ravel()
    acceleration = ca.DM([point["v_r_dot"], point["w_r_dot"]])
    delta = np.array([point["delta1"], point["delta2"]])

    layout = lyapunov.JOINT_STATE
    plant_pose = names.PLANT_STATE.group("pose")
    plant_velocity = names.PLANT_STATE.group("velocity")

    def outputs(x):
        reference = ca.vertcat(ca.DM(x[layout.group("reference")]), acceleration)
        result = law(x[layout.group("plant.pose")], x[layout.group("plant.velocity")], reference,
                     x[layout.group("controller")], parameters)
        return dict(zip(functions.LAW_OUTPUTS, result))

    def field(x):
        out = outputs(x)
        rate = np.asarray(plant_ode(x[layout.group("plant")], out["voltage"], 0, world)[0]).ravel()
        reference_rate = np.asarray(kinematics(x[layout.group("reference.pose")],
                                               x[layout.group("reference.velocity")])).ravel()
        return np.concatenate([rate[plant_pose], rate[plant_velocity] + delta, reference_rate,
                               np.asarray(acceleration).ravel(),
                               np.asarray(out["state_rate"]).ravel()])

    def v1(x):
        error = np.asarray(tracking_error(x[layout.group("plant.pose")],
                                          x[layout.group("reference.pose")])).ravel()
        return 0.5 * (error[0]**2 + error[1]**2) + (1 - np.cos(error[2])) / gains["k2"]

    def surface(x):
        return np.asarray(outputs(x)["surface"]).ravel()

    def v2(x):
        s = surface(x)
        mismatch = x[layout.group("controller.gamma")] - np.asarray(gamma_star, float)
        rho = np.array([gains["rho_1"], gains["rho_2"]])
        return 0.5 * s @ s + 0.5 * np.sum(mismatch**2 / rho)

    direction = field(state)

    def rate(function):
        return (function(state + STEP * direction) - function(state - STEP * direction)) / (2 * STEP)

    if claim in ("eq36", "eq36_residual", "eq36_residual_neg"):
        k1, k2, k3 = gains["k1"], gains["k2"], gains["k3"]
        derivative = rate(v1)
        claimed = -k1 * point["x_e"]**2 - (k3 / k2) * point["v_r"] * np.sin(point["theta_e"])**2
        return float({"eq36": derivative, "eq36_residual": derivative - claimed,
                      "eq36_residual_neg": claimed - derivative}[claim])
    if claim == "eq40":
        return float(rate(v2))
    if claim.startswith("theorem1"):
        return float(rate(v1) + rate(v2))
    if claim.startswith("reaching_"):
        channel = int(claim[-1]) - 1
        return float(point[f"s{channel + 1}"] * rate(lambda x: surface(x)[channel]))
    raise ValueError(f"no re-evaluation for claim {claim!r}")
