"""Ordered vectors the model exchanges, by name.

Each is a :class:`model.entries.Vector` written in :mod:`model.table`: it
iterates and indexes like the list of its element names and adds
``.index(name)``, ``.slice(first, last)``, ``.group(name)`` and
``.element(name)`` (unit, meaning, guard limit).  The CasADi Functions are
built from them, the generated C dimension header is written from them, and
the simulation's CSV columns are derived from them.  Reordering an entry is
an ABI change of the generated C.
"""

from .table import (CONTROLLER_PARAMETERS, CONTROLLER_STATE, CSV_COLUMNS, LYAPUNOV_SAMPLE,
                    METRICS, METRICS_ACCUMULATOR, MOTOR_PARAMETERS, PLANT_PARAMETERS,
                    PLANT_STATE, POSE, REFERENCE, TRACKING_ERROR, TRUTH, VECTORS, VELOCITY,
                    WHEELS)

__all__ = [
    "PLANT_STATE",
    "POSE",
    "VELOCITY",
    "REFERENCE",
    "TRACKING_ERROR",
    "WHEELS",
    "CONTROLLER_STATE",
    "CONTROLLER_PARAMETERS",
    "PLANT_PARAMETERS",
    "MOTOR_PARAMETERS",
    "CSV_COLUMNS",
    "TRUTH",
    "LYAPUNOV_SAMPLE",
    "METRICS_ACCUMULATOR",
    "METRICS",
    "VECTORS",
]
