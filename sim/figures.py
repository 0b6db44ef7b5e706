"""Figures like the paper's Fig. 4-6: path, errors, torques, surfaces, Gamma_hat, voltages."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from .metrics import wrap_angle
from wmr_asmc.util.files import atomic_write_bytes

__all__ = ["write_figures"]

_PANELS = [
    ("x_e", "x_e [m]"), ("y_e", "y_e [m]"), ("theta_e", "theta_e [rad]"),
    ("tau_r", "right torque [N m]"), ("tau_l", "left torque [N m]"),
    ("s1", "s1 [m/s]"), ("s2", "s2 [rad/s]"),
    ("gamma1", "Gamma_1"), ("gamma2", "Gamma_2"),
    ("volt_r", "right voltage [V]"), ("volt_l", "left voltage [V]"),
]


def _focus_after_transient(axis, tables, column) -> None:
    """Scale the y axis to the run after its first 5 %: the start-up spike of
    the paper preset's unsaturated torques would otherwise flatten the rest."""
    tails = []
    for table in tables:
        keep = table["t"] >= table["t"][0] + 0.05 * (table["t"][-1] - table["t"][0])
        tails.append(table[column][keep])
    tail = np.concatenate(tails)
    low, high = float(np.min(tail)), float(np.max(tail))
    whole = np.concatenate([table[column] for table in tables])
    if np.min(whole) < low or np.max(whole) > high:
        pad = 0.15 * (high - low) + 1e-9
        axis.set_ylim(low - pad, high + pad)
        axis.text(0.02, 0.95, "start-up transient clipped", transform=axis.transAxes,
                  fontsize=7, va="top", color="grey")


def write_figures(runs: dict, out: Path, stem: str) -> list[Path]:
    """One PNG with every panel, the controllers of ``runs`` overlaid.

    ``runs`` maps a label (e.g. "smc", "asmc") to a :class:`sim.simulate.Run`.
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(4, 3, figsize=(15, 13))
    axes = axes.ravel()
    colours = {"smc": "tab:blue", "asmc": "tab:red"}
    first = next(iter(runs.values())).table
    axes[0].plot(first["x_r"], first["y_r"], "k--", label="reference")
    for label, run in runs.items():
        table = run.table
        colour = colours.get(label)
        axes[0].plot(table["x"], table["y"], color=colour, label=label.upper())
        for axis, (column, title) in zip(axes[1:], _PANELS):
            values = table[column]
            if column == "theta_e":
                values = wrap_angle(values)
            axis.plot(table["t"], values, color=colour, label=label.upper(), linewidth=0.8)
            axis.set_title(title)
            axis.set_xlabel("t [s]")
    for axis, (column, _) in zip(axes[1:], _PANELS):
        _focus_after_transient(axis, [run.table for run in runs.values()], column)
    axes[0].set_title("path")
    axes[0].set_xlabel("x [m]")
    axes[0].set_ylabel("y [m]")
    axes[0].axis("equal")
    for axis in axes:
        axis.grid(True, alpha=0.3)
        axis.legend(fontsize=7)
    figure.tight_layout()
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=80)
    plt.close(figure)
    path = Path(out) / f"{stem}.png"
    atomic_write_bytes(path, buffer.getvalue())
    return [path]
