"""What the controller step accepts, and the status codes of a refusal.

One definition for every guard: each vector element's ``guard`` in
:mod:`model.table`, read here by the Python step (:mod:`sim.safe_step`) and
by ``codegen`` for the typed C API's checks, so the two cannot disagree.
Every element must also be finite (NaN and +-Inf are faults before any range
test).  The limits of every element are listed in ``docs/configuration.md``
("Guard limits") and in the README's "Hardening" section.
"""

from __future__ import annotations

import enum

from . import names
from .table import (ACCELERATION_LIMIT, PARAMETER_LIMIT, POSE_LIMIT, STATE_LIMIT,
                    VELOCITY_LIMIT)

__all__ = ["Status", "INPUT_LIMITS", "INPUT_NAMES", "INPUT_VECTORS", "ELEMENT_NAMES",
           "POSE_LIMIT", "VELOCITY_LIMIT", "ACCELERATION_LIMIT", "STATE_LIMIT",
           "PARAMETER_LIMIT"]


class Status(enum.IntEnum):
    """Step status; 0 is success, any other value means the safe output was returned."""

    OK = 0
    NOT_FINITE = 1    #: an input element is NaN or +-Inf
    OUT_OF_RANGE = 2  #: an input element is finite but outside INPUT_LIMITS
    BAD_OUTPUT = 3    #: inputs valid but an output came out non-finite


#: Step inputs, in the order of the CasADi Function, and the vector of each.
INPUT_VECTORS = {
    "pose": names.POSE, "velocity": names.VELOCITY, "reference": names.REFERENCE,
    "state": names.CONTROLLER_STATE, "parameters": names.CONTROLLER_PARAMETERS,
}
INPUT_NAMES = tuple(INPUT_VECTORS)

#: input -> per element (low, high, low_open), each element's guard in model/table.py;
#: low_open means the value must be > low.
INPUT_LIMITS: dict[str, list[tuple[float, float, bool]]] = {
    label: [(e.guard.low, e.guard.high, e.guard.low_open) for e in vector.elements]
    for label, vector in INPUT_VECTORS.items()}

#: input -> element names, in order.
ELEMENT_NAMES = INPUT_VECTORS
