"""When a run has diverged: the first row with a non-finite value or a plant
state beyond what any controller accepts (:mod:`model.limits`).

The typed controller refuses a pose beyond ``POSE_LIMIT`` or a velocity beyond
``VELOCITY_LIMIT`` (fault status, zero output), so a state past them is no
longer a run of the controller; a NaN or Inf anywhere in the row ends the run
as well.  The rows before that one are the run's result.
"""

from __future__ import annotations

import numpy as np

from wmr_asmc.model import limits, names

__all__ = ["first_divergence", "LIMITS"]

#: CSV column -> largest allowed absolute value.
LIMITS = {"x": limits.POSE_LIMIT, "y": limits.POSE_LIMIT, "theta": limits.POSE_LIMIT,
          "v": limits.VELOCITY_LIMIT, "w": limits.VELOCITY_LIMIT}
_BOUNDS = np.array(list(LIMITS.values()))


def first_divergence(rows: np.ndarray, columns: list[str] | None = None) -> tuple[int, str] | None:
    """``(index, reason)`` of the first diverged row of ``rows``, or None.

    ``rows`` has one row per sample in :data:`model.names.CSV_COLUMNS` order
    (or ``columns``, which must contain the plant state's names).
    """
    rows = np.asarray(rows, dtype=float)
    if rows.size == 0:
        return None
    order = names.CSV_COLUMNS if columns is None else columns
    where = [order.index(name) for name in LIMITS]
    with np.errstate(invalid="ignore"):
        not_finite = ~np.isfinite(rows).all(axis=1)
        beyond = (np.abs(rows[:, where]) > _BOUNDS).any(axis=1)
    bad = not_finite | beyond
    if not bad.any():
        return None
    index = int(np.argmax(bad))
    if not_finite[index]:
        column = order[int(np.argmax(~np.isfinite(rows[index])))]
        return index, f"{column} is {rows[index, order.index(column)]}"
    column = [name for name, position in zip(LIMITS, where)
              if abs(rows[index, position]) > LIMITS[name]][0]
    return index, f"|{column}| = {abs(rows[index, order.index(column)]):.3g} beyond {LIMITS[column]:g}"
