"""Tracking metrics of eq. (51) and a real chattering measure (docs/model.md, "Metrics")."""

from __future__ import annotations

import numpy as np

__all__ = ["tracking_metrics", "wrap_angle", "METRIC_NAMES"]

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
