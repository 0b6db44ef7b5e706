"""``generated/wmr_dimensions.h``: sizes and index enums of the vectors of :mod:`model.table`.

C and Python read the same vectors, so an index can only disagree if someone
edits the generated header by hand, which ``python -m codegen --check`` finds.
"""

from __future__ import annotations

from wmr_asmc.model import names

from . import descriptions
from .render import banner, render

__all__ = ["GROUPS", "enum_name", "dimensions_header", "banner_text"]

#: (size macro, enum prefix, vector name in model.names, what) for every vector the C uses.
GROUPS = [
    (size, prefix, list_name, names.VECTORS[list_name].doc)
    for size, prefix, list_name in (
        ("WMR_NPOSE", "WMR_POSE", "POSE"),
        ("WMR_NVELOCITY", "WMR_VELOCITY", "VELOCITY"),
        ("WMR_NX_PLANT", "WMR_PLANT_STATE", "PLANT_STATE"),
        ("WMR_NREF", "WMR_REFERENCE", "REFERENCE"),
        ("WMR_NQE", "WMR_TRACKING_ERROR", "TRACKING_ERROR"),
        ("WMR_NWHEELS", "WMR_WHEEL", "WHEELS"),
        ("WMR_NZ", "WMR_CONTROLLER_STATE", "CONTROLLER_STATE"),
        ("WMR_NP_CONTROLLER", "WMR_CONTROLLER_PARAMETER", "CONTROLLER_PARAMETERS"),
        ("WMR_NP_PLANT", "WMR_PLANT_PARAMETER", "PLANT_PARAMETERS"),
        ("WMR_NP_MOTOR", "WMR_MOTOR_PARAMETER", "MOTOR_PARAMETERS"),
        ("WMR_NCSV", "WMR_CSV", "CSV_COLUMNS"),
        ("WMR_NTRUTH", "WMR_TRUTH", "TRUTH"),
        ("WMR_NLYAPUNOV_SAMPLE", "WMR_LYAPUNOV_SAMPLE", "LYAPUNOV_SAMPLE"),
        ("WMR_NMETRICS_ACCUMULATOR", "WMR_METRICS_ACCUMULATOR", "METRICS_ACCUMULATOR"),
        ("WMR_NMETRICS", "WMR_METRIC", "METRICS"),
    )
]


def enum_name(prefix: str, entry: str) -> str:
    """``WMR_REFERENCE`` + ``v_r`` -> ``WMR_REFERENCE_V_R``."""
    return f"{prefix}_{entry.upper()}"


def dimensions_header() -> str:
    """Text of the header (without banner), from ``templates/dimensions.h.j2``."""
    groups = []
    for size, prefix, list_name, what in GROUPS:
        entries = getattr(names, list_name)
        comments = descriptions.list_comments(list_name)
        groups.append({"size": size, "prefix": prefix, "list_name": list_name, "what": what,
                       "entries": [{"name": enum_name(prefix, entry), "comment": comments.get(entry)}
                                   for entry in entries]})
    return render("dimensions.h.j2", groups=groups, csv_header=",".join(names.CSV_COLUMNS),
                  metric_names=", ".join(f'"{n}"' for n in names.METRICS))


def banner_text() -> str:
    return banner("sizes and index enums of every ordered vector of the model",
                  ["Model source: the vectors of model/table.py (precision independent)"])
