"""What the controller step accepts, and the status codes of a refusal.

One definition for every guard: the Python step (:mod:`sim.safe_step`) and
the typed C API, whose checks ``codegen`` generates from these lists, so the
two cannot disagree.  Limits (also in the README's "Hardening" section):

=================  =========================================================
input              allowed, element-wise
=================  =========================================================
pose               |x|, |y| <= 1e6 m; |theta| <= 1e6 rad (heading is unwrapped)
velocity           |v| <= 1e3 m/s, |w| <= 1e3 rad/s
reference          pose as above; |v_r|, |w_r| <= 1e3; |v_r'|, |w_r'| <= 1e6
state              |integral| <= 1e6; |gamma| <= 1e6
parameters         physical constants, gains, epsilon, rho, T_s: in (0, 1e8];
                   k_b, V_max, K, gamma_max, integral_limit: in [0, 1e8];
                   anti_windup: in [0, 1];
                   sigma, e_modification, dead_zone, projection_bound: in [0, 1e8]
=================  =========================================================

Every element must also be finite (NaN and +-Inf are faults before any range test).
"""

from __future__ import annotations

import enum

from . import names

__all__ = ["Status", "INPUT_LIMITS", "INPUT_NAMES", "ELEMENT_NAMES", "POSE_LIMIT",
           "VELOCITY_LIMIT", "ACCELERATION_LIMIT", "STATE_LIMIT", "PARAMETER_LIMIT"]


class Status(enum.IntEnum):
    """Step status; 0 is success, any other value means the safe output was returned."""

    OK = 0
    NOT_FINITE = 1    #: an input element is NaN or +-Inf
    OUT_OF_RANGE = 2  #: an input element is finite but outside INPUT_LIMITS
    BAD_OUTPUT = 3    #: inputs valid but an output came out non-finite


#: Largest accepted |x|, |y| [m] and |theta| [rad].
POSE_LIMIT = 1e6
#: Largest accepted |v| [m/s] and |w| [rad/s], measured or reference.
VELOCITY_LIMIT = 1e3
#: Largest accepted |v_r'| [m/s^2] and |w_r'| [rad/s^2].
ACCELERATION_LIMIT = 1e6
#: Largest accepted |integral of e_c| and |Gamma_hat|.
STATE_LIMIT = 1e6
#: Largest accepted parameter value (covers every range of the TOML config).
PARAMETER_LIMIT = 1e8

#: Step inputs, in the order of the CasADi Function.
INPUT_NAMES = ("pose", "velocity", "reference", "state", "parameters")

_NONNEGATIVE_PARAMETERS = {"back_emf_constant", "voltage_limit", "switching_gain_1",
                           "switching_gain_2", "gamma_max_1", "gamma_max_2",
                           "integral_limit_1", "integral_limit_2", "sigma",
                           "e_modification", "dead_zone", "projection_bound"}


def _parameter_limit(name: str) -> tuple[float, float, bool]:
    if name == "anti_windup":
        return (0.0, 1.0, False)
    if name in _NONNEGATIVE_PARAMETERS:
        return (0.0, PARAMETER_LIMIT, False)
    return (0.0, PARAMETER_LIMIT, True)


def _symmetric(limit: float) -> tuple[float, float, bool]:
    return (-limit, limit, False)


#: input -> per element (low, high, low_open); low_open means the value must be > low.
INPUT_LIMITS: dict[str, list[tuple[float, float, bool]]] = {
    "pose": [_symmetric(POSE_LIMIT)] * len(names.POSE),
    "velocity": [_symmetric(VELOCITY_LIMIT)] * len(names.VELOCITY),
    "reference": [_symmetric(POSE_LIMIT)] * 3 + [_symmetric(VELOCITY_LIMIT)] * 2
                 + [_symmetric(ACCELERATION_LIMIT)] * 2,
    "state": [_symmetric(STATE_LIMIT)] * len(names.CONTROLLER_STATE),
    "parameters": [_parameter_limit(n) for n in names.CONTROLLER_PARAMETERS],
}

ELEMENT_NAMES = {
    "pose": names.POSE, "velocity": names.VELOCITY, "reference": names.REFERENCE,
    "state": names.CONTROLLER_STATE, "parameters": names.CONTROLLER_PARAMETERS,
}
