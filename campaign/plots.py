"""Campaign figures: metric distributions per controller, and the worst run's path."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from wmr_asmc.util.files import atomic_write_bytes

__all__ = ["write_distributions", "write_worst_path"]

_COLOURS = {"smc": "tab:blue", "asmc": "tab:red"}
_PANELS = [("mse", "paper's MSE (mean error norm)"),
           ("final_position_error", "final-window max position error [m]"),
           ("chatter", "paper's chatter, mean |v_r - v| [m/s]"),
           ("voltage_variation", "voltage total variation [V/s]"),
           ("max_lyapunov", "max V = V1 + V2"),
           ("max_gamma", "max Gamma_hat")]


def _save(figure, path: Path) -> Path:
    import matplotlib.pyplot as plt
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=80)
    plt.close(figure)
    atomic_write_bytes(path, buffer.getvalue())
    return path


def write_distributions(rows: list[dict], out: Path) -> Path:
    """Histograms of the main metrics, SMC and ASMC overlaid."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(2, 3, figsize=(14, 8))
    for axis, (column, title) in zip(axes.ravel(), _PANELS):
        values = {kind: np.array([r[column] for r in rows if r["controller"] == kind])
                  for kind in _COLOURS}
        pooled = np.concatenate([v[np.isfinite(v)] for v in values.values()])
        bins = np.histogram_bin_edges(pooled, bins=30) if pooled.size else 10
        for kind, kind_values in values.items():
            axis.hist(kind_values[np.isfinite(kind_values)], bins=bins, alpha=0.5,
                      color=_COLOURS[kind], label=kind.upper())
        axis.set_title(title, fontsize=9)
        axis.set_ylabel("runs")
        axis.legend(fontsize=7)
        axis.grid(True, alpha=0.3)
    figure.tight_layout()
    return _save(figure, Path(out) / "metric_distributions.png")


def write_worst_path(series: dict[str, dict[str, np.ndarray]], seed: int, out: Path) -> Path:
    """Path and position error of one run (the worst), both controllers."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, (path_axis, error_axis) = plt.subplots(1, 2, figsize=(13, 5))
    first = next(iter(series.values()))
    path_axis.plot(first["x_r"], first["y_r"], "k--", label="reference")
    for kind, table in series.items():
        path_axis.plot(table["x"], table["y"], color=_COLOURS.get(kind), label=kind.upper())
        error_axis.plot(table["t"], np.hypot(table["x_e"], table["y_e"]),
                        color=_COLOURS.get(kind), label=kind.upper(), linewidth=0.8)
    path_axis.set_title(f"worst run (seed {seed}): path")
    path_axis.set_xlabel("x [m]")
    path_axis.set_ylabel("y [m]")
    path_axis.axis("equal")
    error_axis.set_title("position error sqrt(x_e^2 + y_e^2) [m]")
    error_axis.set_xlabel("t [s]")
    error_axis.set_yscale("log")
    for axis in (path_axis, error_axis):
        axis.grid(True, alpha=0.3)
        axis.legend(fontsize=8)
    figure.tight_layout()
    return _save(figure, Path(out) / "worst_path.png")
