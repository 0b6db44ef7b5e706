"""Per-entry descriptions (with units) of the model's vectors, for comments in the C.

Every element's unit and meaning are written once, in :mod:`model.table`;
this module only reads them, and a missing one stops the generation.
"""

from __future__ import annotations

from wmr_asmc.model import names

__all__ = ["list_comments", "describe", "CONTROLLER_STATE", "STEP_OUTPUTS"]


def list_comments(list_name: str) -> dict[str, str]:
    """Entry -> one-line description of ``model.names.<list_name>`` (may be empty)."""
    return {element.name: element.describe() for element in names.VECTORS[list_name].elements
            if element.doc}


#: Controller state z, eq. (14), (30).
CONTROLLER_STATE = list_comments("CONTROLLER_STATE")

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


def describe(list_name: str, entries) -> dict[str, str]:
    """Entry -> description for every entry, or ValueError naming the missing one."""
    given = list_comments(list_name)
    missing = [entry for entry in entries if not given.get(entry)]
    if missing:
        raise ValueError(f"model.names.{list_name}: no description (with units) for "
                         f"{', '.join(missing)}; give the element a doc in model/table.py")
    return {entry: given[entry] for entry in entries}
