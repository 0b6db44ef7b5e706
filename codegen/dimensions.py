"""``generated/wmr_dimensions.h``: sizes and index enums from :mod:`model.names`.

C and Python read the same lists, so an index can only disagree if someone
edits the generated header by hand, which ``python -m codegen --check`` finds.
"""

from __future__ import annotations

from wmr_asmc.model import names

from . import descriptions
from .render import banner, render

__all__ = ["GROUPS", "enum_name", "dimensions_header", "banner_text"]

#: (size macro, enum prefix, list in model.names, what) for every ordered list the C uses.
GROUPS = [
    ("WMR_NPOSE", "WMR_POSE", "POSE", "posture q = [x, y, theta] (2) [m, m, rad]"),
    ("WMR_NVELOCITY", "WMR_VELOCITY", "VELOCITY", "body velocities p = [v, w] [m/s, rad/s]"),
    ("WMR_NX_PLANT", "WMR_PLANT_STATE", "PLANT_STATE", "plant state: pose then velocities"),
    ("WMR_NREF", "WMR_REFERENCE", "REFERENCE",
     "one reference sample (x_r, y_r [m], theta_r [rad], v_r [m/s], w_r [rad/s], "
     "v_r_dot [m/s^2], w_r_dot [rad/s^2])"),
    ("WMR_NQE", "WMR_TRACKING_ERROR", "TRACKING_ERROR",
     "tracking error in the robot frame (5) [m, m, rad]"),
    ("WMR_NWHEELS", "WMR_WHEEL", "WHEELS", "per-wheel vectors: right then left"),
    ("WMR_NZ", "WMR_CONTROLLER_STATE", "CONTROLLER_STATE",
     "controller state z: integral of e_c (14) [m, rad], Gamma_hat (30) [m/s^2, rad/s^2]"),
    ("WMR_NP_CONTROLLER", "WMR_CONTROLLER_PARAMETER", "CONTROLLER_PARAMETERS",
     "controller parameters (units: model/names.py)"),
    ("WMR_NP_PLANT", "WMR_PLANT_PARAMETER", "PLANT_PARAMETERS",
     "plant parameters (units: model/names.py)"),
    ("WMR_NP_MOTOR", "WMR_MOTOR_PARAMETER", "MOTOR_PARAMETERS", "motor constants of (48)"),
    ("WMR_NCSV", "WMR_CSV", "CSV_COLUMNS", "simulation CSV columns (spec section 8)"),
    ("WMR_NTRUTH", "WMR_TRUTH", "TRUTH",
     "per period beyond the row: true error, delta (25), integral, saturated"),
    ("WMR_NLYAPUNOV_SAMPLE", "WMR_LYAPUNOV_SAMPLE", "LYAPUNOV_SAMPLE",
     "per row, what the second metrics pass (max V) reads"),
    ("WMR_NMETRICS_ACCUMULATOR", "WMR_METRICS_ACCUMULATOR", "METRICS_ACCUMULATOR",
     "running state of the metrics over a run"),
    ("WMR_NMETRICS", "WMR_METRIC", "METRICS", "the metrics of a run (wmr_metrics_final)"),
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
        if list_name == "CONTROLLER_STATE":
            comments = descriptions.CONTROLLER_STATE
        groups.append({"size": size, "prefix": prefix, "list_name": list_name, "what": what,
                       "entries": [{"name": enum_name(prefix, entry), "comment": comments.get(entry)}
                                   for entry in entries]})
    return render("dimensions.h.j2", groups=groups, csv_header=",".join(names.CSV_COLUMNS),
                  metric_names=", ".join(f'"{n}"' for n in names.METRICS))


def banner_text() -> str:
    return banner("sizes and index enums of every ordered vector of the model",
                  ["Model source: the name lists of model/names.py (precision independent)"])
