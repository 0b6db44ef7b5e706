"""Fields of one output line of the C check programs, sized by the model's vectors."""

from __future__ import annotations

from wmr_asmc.model import names

__all__ = ["STEP_FIELDS", "split_fields"]

#: The step outputs a check program prints, in its order, and their sizes.
STEP_FIELDS = (("torque", len(names.WHEELS)), ("voltage", len(names.WHEELS)),
               ("surface", len(names.VELOCITY)), ("velocity_error", len(names.VELOCITY)),
               ("tracking_error", len(names.TRACKING_ERROR)), ("saturated", 1),
               ("state", len(names.CONTROLLER_STATE)))


def split_fields(values, fields=STEP_FIELDS) -> tuple[dict, list]:
    """``values`` cut into the named fields (size-1 fields as scalars), and the rest."""
    out, position = {}, 0
    for name, size in fields:
        part = values[position:position + size]
        out[name] = part[0] if size == 1 else part
        position += size
    return out, list(values[position:])
