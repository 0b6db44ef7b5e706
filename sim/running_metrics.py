"""The metrics of :func:`sim.metrics.tracking_metrics` over rows that arrive in
chunks, so a streamed run never holds its whole table."""

from __future__ import annotations

import numpy as np

from wmr_asmc.model import names

from .metrics import METRIC_NAMES, wrap_angle

__all__ = ["TrackingAccumulator"]


class TrackingAccumulator:
    """:func:`tracking_metrics` over rows that arrive in chunks (memory per chunk only).

    Rows are in :data:`model.names.CSV_COLUMNS` order.  Means are sums of the
    chunks' sums, so they can differ from :func:`tracking_metrics` on the whole
    table in the last bits; with no rows every metric is NaN.
    """

    _SUMMED = ("x_e", "y_e", "theta_e", "mse", "chatter")
    _VARIED = ("tau_r", "tau_l", "volt_r", "volt_l")

    def __init__(self):
        self._index = {name: names.CSV_COLUMNS.index(name) for name in names.CSV_COLUMNS}
        self.count = 0
        self.sums = dict.fromkeys(self._SUMMED, 0.0)
        self.variation = {"tau": 0.0, "volt": 0.0}
        self.first_t = self.last_t = None
        self.last = None
        self.final_norm = float("nan")

    def add(self, rows: np.ndarray) -> None:
        rows = np.asarray(rows, dtype=float)
        if rows.shape[0] == 0:
            return
        column = {name: rows[:, i] for name, i in self._index.items()}
        theta_e = wrap_angle(column["theta_e"])
        norm = np.sqrt(column["x_e"] ** 2 + column["y_e"] ** 2 + theta_e ** 2)
        self.sums["x_e"] += float(np.abs(column["x_e"]).sum())
        self.sums["y_e"] += float(np.abs(column["y_e"]).sum())
        self.sums["theta_e"] += float(np.abs(theta_e).sum())
        self.sums["mse"] += float(norm.sum())
        self.sums["chatter"] += float(np.abs(column["v_r"] - column["v"]).sum())
        for group in ("tau", "volt"):
            for side in ("r", "l"):
                values = column[f"{group}_{side}"]
                if self.last is not None:
                    values = np.concatenate([[self.last[f"{group}_{side}"]], values])
                self.variation[group] += float(np.abs(np.diff(values)).sum())
        self.last = {name: float(column[name][-1]) for name in self._VARIED}
        if self.first_t is None:
            self.first_t = float(column["t"][0])
        self.last_t = float(column["t"][-1])
        self.final_norm = float(norm[-1])
        self.count += rows.shape[0]

    def result(self) -> dict[str, float]:
        if self.count == 0:
            return dict.fromkeys(METRIC_NAMES, float("nan"))
        duration = self.last_t - self.first_t if self.count > 1 else 1.0
        values = {name: self.sums[name] / self.count for name in self._SUMMED}
        values["torque_variation"] = self.variation["tau"] / duration
        values["voltage_variation"] = self.variation["volt"] / duration
        values["final_error"] = self.final_norm
        return {name: values[name] for name in METRIC_NAMES}
