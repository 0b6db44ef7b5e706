"""Per-entry descriptions (with units) of the name lists, for comments in the C.

The units of the parameters live beside the names in ``model/names.py`` as
trailing comments; reading them from there keeps one source.  The few lists
written on one line get their descriptions here, and a missing one stops
the generation.
"""

from __future__ import annotations

import inspect
import io
import tokenize

from wmr_asmc.model import names

__all__ = ["list_comments", "describe", "CONTROLLER_STATE", "STEP_OUTPUTS"]

#: Controller state z, eq. (14), (30).
CONTROLLER_STATE = {
    "integral_v": "integral of e_v, the velocity part of (14) [m]",
    "integral_w": "integral of e_w, the angular part of (14) [rad]",
    "gamma_1": "adaptive gain estimate Gamma_hat_1 (30); SMC: K1 [m/s^2]",
    "gamma_2": "adaptive gain estimate Gamma_hat_2 (30); SMC: K2 [rad/s^2]",
}

#: Outputs of wmr_<kind>_step other than state_next (which updates the state).
STEP_OUTPUTS = {
    "torque": "applied wheel torques after the voltage limit (28)/(31) [N m]",
    "voltage": "motor voltages (48), |V| <= V_max when limited [V]",
    "surface": "PI sliding surface s (14) [m/s, rad/s]",
    "velocity_error": "velocity error e_c = v_c - p (12) [m/s, rad/s]",
    "tracking_error": "tracking error q_e (5), theta_e wrapped to (-pi, pi] [m, m, rad]",
    "saturated": "1 if a voltage was clipped this sample (anti-windup acts if enabled), "
                 "else 0 [-]",
}


def list_comments(list_name: str) -> dict[str, str]:
    """Entry -> trailing comment of ``model.names.<list_name>`` (may be empty)."""
    source = inspect.getsource(names)
    tokens = list(tokenize.generate_tokens(io.StringIO(source).readline))
    comments: dict[str, str] = {}
    inside = False
    depth = 0
    last_string = None
    for token in tokens:
        if token.type == tokenize.NAME and token.string == list_name and depth == 0:
            inside = True
            continue
        if not inside:
            continue
        if token.type == tokenize.OP and token.string == "[":
            depth += 1
        elif token.type == tokenize.OP and token.string == "]":
            depth -= 1
            if depth == 0:
                break
        elif token.type == tokenize.STRING and depth == 1:
            last_string = token.string.strip("\"'")
        elif token.type == tokenize.COMMENT and last_string is not None:
            comments[last_string] = token.string.lstrip("#").strip()
            last_string = None
        elif token.type in (tokenize.NL, tokenize.NEWLINE):
            last_string = None
    return comments


def describe(list_name: str, entries: list[str]) -> dict[str, str]:
    """Entry -> description for every entry, or ValueError naming the missing one."""
    given = {"CONTROLLER_STATE": CONTROLLER_STATE}.get(list_name) or list_comments(list_name)
    missing = [entry for entry in entries if not given.get(entry)]
    if missing:
        raise ValueError(f"model.names.{list_name}: no description (with units) for "
                         f"{', '.join(missing)}; add a trailing comment or an entry in "
                         "codegen/descriptions.py")
    return {entry: given[entry] for entry in entries}
