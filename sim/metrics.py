"""Tracking metrics of eq. (51) and a real chattering measure (docs/model.md, "Metrics")."""

from __future__ import annotations

import numpy as np

__all__ = ["tracking_metrics", "wrap_angle", "METRIC_NAMES", "TrackingAccumulator"]

METRIC_NAMES = ["x_e", "y_e", "theta_e", "mse", "chatter",
                "torque_variation", "voltage_variation", "final_error"]


def wrap_angle(angle: np.ndarray) -> np.ndarray:
    """Wrap to (-pi, pi]."""
    wrapped = np.mod(angle + np.pi, 2 * np.pi) - np.pi
    return np.where(wrapped == -np.pi, np.pi, wrapped)


def tracking_metrics(table: dict[str, np.ndarray]) -> dict[str, float]:
    """Metrics of one run from its CSV columns.

    ``x_e``, ``y_e``, ``theta_e``: mean absolute error over the N samples [m, m, rad];
    ``mse``: the paper's "MSE", mean sqrt(x_e^2 + y_e^2 + theta_e^2), eq. (51);
    ``chatter``: the paper's "chatter", mean |v_r - v| [m/s] (a velocity error);
    ``torque_variation``, ``voltage_variation``: total variation of both wheels'
    torque [N m/s] and voltage [V/s] per second of run, which measures real chattering;
    ``final_error``: sqrt(x_e^2 + y_e^2 + theta_e^2) at the last sample.
    """
    x_e, y_e = np.asarray(table["x_e"]), np.asarray(table["y_e"])
    theta_e = wrap_angle(np.asarray(table["theta_e"]))
    t = np.asarray(table["t"])
    duration = float(t[-1] - t[0]) if len(t) > 1 else 1.0

    def variation(left: str, right: str) -> float:
        total = np.abs(np.diff(table[left])).sum() + np.abs(np.diff(table[right])).sum()
        return float(total / duration)

    norm = np.sqrt(x_e**2 + y_e**2 + theta_e**2)
    return {
        "x_e": float(np.mean(np.abs(x_e))),
        "y_e": float(np.mean(np.abs(y_e))),
        "theta_e": float(np.mean(np.abs(theta_e))),
        "mse": float(np.mean(norm)),
        "chatter": float(np.mean(np.abs(np.asarray(table["v_r"]) - np.asarray(table["v"])))),
        "torque_variation": variation("tau_r", "tau_l"),
        "voltage_variation": variation("volt_r", "volt_l"),
        "final_error": float(norm[-1]),
    }


class TrackingAccumulator:
    """:func:`tracking_metrics` over rows that arrive in chunks (memory per chunk only).

    Rows are in :data:`model.names.CSV_COLUMNS` order.  Means are sums of the
    chunks' sums, so they can differ from :func:`tracking_metrics` on the whole
    table in the last bits; with no rows every metric is NaN.
    """

    _SUMMED = ("x_e", "y_e", "theta_e", "mse", "chatter")
    _VARIED = ("tau_r", "tau_l", "volt_r", "volt_l")

    def __init__(self):
        from wmr_asmc.model import names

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
