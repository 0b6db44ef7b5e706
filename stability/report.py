"""The whole check (claims + sampled-data limit) and its text, JSON and Markdown forms."""

from __future__ import annotations

import json
import math
from typing import Callable

import numpy as np

from wmr_asmc.model.parameters import Config
from wmr_asmc.sim.simulate import simulate

from . import claims, sampled_data

__all__ = ["run_check", "settled_gain", "to_json", "to_text", "findings_table", "ALL_CLAIMS"]

ALL_CLAIMS = claims.CLAIMS + ["sampled_data"]


def settled_gain(config: Config) -> tuple[float, float]:
    """Largest Gamma_hat_i of the configured scenario run in continuous time."""
    run = simulate(config.with_values(scenario={"controller": "asmc"}, sim={"control_rate": 0.0}))
    table = run.table
    return (float(np.max(table["gamma1"])), float(np.max(table["gamma2"])))


def run_check(config: Config, settings: claims.Settings | None = None,
              only: list[str] | None = None,
              on_claim: Callable[[str], None] | None = None) -> list[dict]:
    """Every result, in the order of :data:`ALL_CLAIMS`.

    ``on_claim(name)``, when given, is called as each check starts (progress).
    """
    unknown = set(only or []) - set(ALL_CLAIMS)
    if unknown:
        raise ValueError(f"unknown claims {sorted(unknown)}; allowed: {', '.join(ALL_CLAIMS)}")
    results = claims.check_claims(config, settings, only, on_claim)
    if only is None or "sampled_data" in only:
        if on_claim is not None:
            on_claim("sampled_data")
        settled = None
        if config.scenario.controller == "asmc" and not all(b > 0 for b in config.adaptive.gamma_max):
            settled = settled_gain(config)
        results.append(sampled_data.check_sampled_data(config, settled))
    return results


def _clean(value):
    """JSON-safe: non-finite numbers become null, numpy scalars plain floats."""
    if isinstance(value, dict):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if isinstance(value, (np.floating, np.integer)):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def to_json(results: list[dict]) -> str:
    return json.dumps(_clean(results), indent=2, allow_nan=False)


#: The coordinates that explain each claim's worst point (the JSON has all).
KEY_VARIABLES = {
    "eq36": ["x_e", "theta_e", "v_r"], "eq36_vr_negative": ["x_e", "theta_e", "v_r"],
    "eq40": ["s1", "s2", "delta1", "delta2"],
    "theorem1": ["x_e", "y_e", "theta_e", "e_v", "e_w", "s1", "s2", "gamma1", "gamma2", "v_r"],
    "reaching_smc": ["s1", "delta1", "s2", "delta2"],
    "sampled_data": ["sample_period", "gamma1", "gamma2"],
}


def _point(point: dict, claim: str) -> str:
    """The claim's key coordinates of a point (a short 'where')."""
    keys = KEY_VARIABLES.get(claim, list(point))
    return ", ".join(f"{k}={point[k]:.4g}" for k in keys if k in point)


def to_text(results: list[dict]) -> str:
    lines = []
    for r in results:
        lines.append(f"{r['claim']:<18} {r['verdict']:<4}  {r['statement']}")
        lines.append(f"{'':<24}worst {r['worst_value']:.6g} at {_point(r['worst_point'], r['claim'])}")
        lines.append(f"{'':<24}{r['evidence']}")
        held = r.get("holds_under")
        if held:
            lines.append(f"{'':<24}holds under: {held['condition']}")
            if "verdict" in held:
                over = (f"over {held['n_samples']} samples" if held["n_samples"]
                        else "(spectral radius at 0.99 x the limit)")
                lines.append(f"{'':<24}  re-checked there: {held['verdict']}, worst "
                             f"{held['worst_value']:.6g} {over}")
            surface = held.get("on_surface_s_zero")
            if surface:
                lines.append(f"{'':<24}  on s = 0, Gamma* = {surface['gamma_star'][0]:g}: V' = "
                             f"{surface['worst_value']:.6g} at "
                             f"{_point(surface['worst_point'], 'theorem1')}")
    return "\n".join(lines)


def _evidence_cell(r: dict) -> str:
    if r["claim"] == "sampled_data":
        text = r["evidence"]
    else:
        text = (f"{r['n_samples']} samples + {r['n_starts']} IPOPT starts, tol {r['tolerance']:g}; "
                f"largest {r['worst_objective']} = {r['worst_value']:.4g} at "
                f"{_point(r['worst_point'], r['claim'])}; re-evaluated {r['reevaluated_value']:.4g}")
        if "identity_residual" in r:
            text += f"; identity residual {r['identity_residual']:.2g}"
    held = r.get("holds_under")
    if held:
        text += f". **Holds under:** {held['condition']}"
        if "verdict" in held:
            text += f" (re-checked: {held['verdict']}, worst {held['worst_value']:.3g})"
        surface = held.get("on_surface_s_zero")
        if surface:
            text += (f"; on s = 0 with Gamma* = {surface['gamma_star'][0]:g}, V' still reaches "
                     f"{surface['worst_value']:.4g} at {_point(surface['worst_point'], 'theorem1')} "
                     f"(re-evaluated {surface['reevaluated_value']:.4g})")
        for name, run in held.get("simulation", {}).items():
            text += (f"; {name} run: tail max error {run['tail_max_tracking_error']:.2g}, "
                     f"max abs s {run['tail_max_abs_s']:.2g}, Gamma_hat "
                     f"{run['gamma_at_half'][0]:.4g} at T/2 -> {run['gamma_at_end'][0]:.4g} at T")
    return text.replace("|", "\\|")


def findings_table(results: list[dict]) -> str:
    """Markdown table: claim, verdict, evidence."""
    rows = ["| claim | verdict | evidence |", "|---|---|---|"]
    for r in results:
        rows.append(f"| `{r['claim']}` | {r['verdict']} | {_evidence_cell(r)} |")
    return "\n".join(rows)
