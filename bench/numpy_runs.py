"""The fairest campaign peer: numpy vectorised across runs.

What a user writes to run a campaign without the project: the closed loop of
bench/python_loop.py with every number an array over the runs (the sampled
robot mass and inertia, disturbance and initial pose of each run), one
numpy operation per equation for all runs at once, so numpy's per-call
overhead is shared by R runs instead of paid per 2-element vector.  Same RK4
scheme, same reference sampling, the same metrics per run.

Continuous mode (the law evaluated at every RK4 stage), without sensor noise:
the runs of a ``sweep`` campaign with the control rate and the noise taken
out (:func:`campaign_configs`).

    .venv/bin/python bench/numpy_runs.py [--runs R] [--duration S]
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from numpy_baseline import from_config  # noqa: E402
from python_loop import ADAPTIVE, accelerations, errors, finished, reference_eight, voltages  # noqa: E402

__all__ = ["campaign_configs", "stack", "rollout"]


def _wrapped(angle: np.ndarray) -> np.ndarray:
    """theta_e wrapped to (-pi, pi] by model/tracking.py's formula, run by run."""
    turned = angle + 2 * np.pi * np.floor((np.pi - angle) * (1 / (2 * np.pi)))
    turned = np.where(turned > np.pi, turned - 2 * np.pi, turned)
    return np.where(turned <= -np.pi, turned + 2 * np.pi, turned)


def campaign_configs(config, runs: int, seed: int = 0, controller: str = "asmc") -> list:
    """The configs of ``runs`` campaign runs (sampled robot, disturbance, start),
    continuous mode and no noise, as the peer simulates them."""
    from wmr_asmc.campaign import worlds

    configs = []
    for index in range(runs):
        sample = worlds.draw(config, index, worlds.run_seed(seed, index))
        configs.append(worlds.apply(config, sample, controller).with_values(
            sim={"control_rate": 0.0}))
    return configs


def stack(configs) -> tuple[SimpleNamespace, SimpleNamespace]:
    """Gains and world of every run, each field an array over the runs."""
    parts = [from_config(c)[:2] for c in configs]
    gains, worlds = [p[0] for p in parts], [p[1] for p in parts]

    def columns(items):
        fields = {}
        for field in dataclasses.fields(items[0]):
            values = [getattr(item, field.name) for item in items]
            if isinstance(values[0], str):
                if len(set(values)) != 1:
                    raise ValueError(f"{field.name}: one value for every run")
                fields[field.name] = values[0]
            else:
                fields[field.name] = np.array(values, dtype=float).T
        return SimpleNamespace(**fields)

    return columns(gains), columns(worlds)


def _law(g, x, y, theta, v, w, reference, i_v, i_w, gamma_1, gamma_2):
    x_e, y_e, theta_e, e_v, e_w, v_c_dot, w_c_dot = errors(g, np.cos, np.sin, x, y, theta, v, w,
                                                           reference)
    s_1, s_2 = e_v + g.beta * i_v, e_w + g.beta * i_w
    sat_1 = np.minimum(np.maximum(s_1 / g.epsilon, -1.0), 1.0)
    sat_2 = np.minimum(np.maximum(s_2 / g.epsilon, -1.0), 1.0)
    if g.kind == ADAPTIVE:
        gain_1, gain_2 = gamma_1, gamma_2
        rate_1, rate_2 = g.rho[0] * s_1 * sat_1, g.rho[1] * s_2 * sat_2
    else:
        gain_1, gain_2 = g.switching_gain
        rate_1 = rate_2 = np.zeros_like(s_1)
    tau_r, tau_l, volt_r, volt_l = voltages(g, v, w, v_c_dot + g.beta * e_v + gain_1 * sat_1,
                                            w_c_dot + g.beta * e_w + gain_2 * sat_2)
    limit = g.voltage_limit
    clipped = (limit > 0) & ((np.abs(volt_r) > limit) | (np.abs(volt_l) > limit))
    clipped_r = np.where(clipped, np.minimum(np.maximum(volt_r, -limit), limit), volt_r)
    clipped_l = np.where(clipped, np.minimum(np.maximum(volt_l, -limit), limit), volt_l)
    gain = g.gear_ratio * g.torque_constant / g.armature_resistance
    tau_r = np.where(clipped, tau_r + gain * (clipped_r - volt_r), tau_r)
    tau_l = np.where(clipped, tau_l + gain * (clipped_l - volt_l), tau_l)
    running = ~(clipped & (g.anti_windup > 0))
    rate_v, rate_w = np.where(running, e_v, 0.0), np.where(running, e_w, 0.0)
    rate_1, rate_2 = np.where(running, rate_1, 0.0), np.where(running, rate_2, 0.0)
    bound_v, bound_w = g.integral_limit
    rate_v = np.where((bound_v > 0) & (((i_v >= bound_v) & (rate_v > 0))
                                       | ((i_v <= -bound_v) & (rate_v < 0))), 0.0, rate_v)
    rate_w = np.where((bound_w > 0) & (((i_w >= bound_w) & (rate_w > 0))
                                       | ((i_w <= -bound_w) & (rate_w < 0))), 0.0, rate_w)
    rate_1 = np.where((g.gamma_max[0] > 0) & (gamma_1 >= g.gamma_max[0]) & (rate_1 > 0), 0.0,
                      rate_1)
    rate_2 = np.where((g.gamma_max[1] > 0) & (gamma_2 >= g.gamma_max[1]) & (rate_2 > 0), 0.0,
                      rate_2)
    return clipped_r, clipped_l, tau_r, tau_l, rate_v, rate_w, rate_1, rate_2, x_e, y_e, theta_e


def _rates(g, p, state, t, reference):
    x, y, theta, v, w = state[:5]
    out = _law(g, x, y, theta, v, w, reference, *state[5:])
    scale = 1.0 + np.where(t >= p.payload_time, p.payload_factor, 0.0)
    v_dot, w_dot = accelerations(p, np.cos, np.sin, v, w, out[0], out[1], t, scale)
    return np.array([np.cos(theta) * v, np.sin(theta) * v, w, v_dot, w_dot, *out[4:8]]), out


def rollout(configs, duration=None):
    """(final joint states (9, R), joint states every 1000th step (K, 9, R), metrics by name (R,))."""
    g, p = stack(configs)
    first = configs[0]
    if first.scenario.trajectory != "eight" or any(c.sim.control_rate > 0 for c in configs):
        raise ValueError("the numpy campaign runs the eight in continuous mode only")
    dt = first.sim.dt
    steps = int(round((first.scenario.duration if duration is None else duration) / dt))
    gamma0 = [c.adaptive.gamma0 if g.kind == ADAPTIVE else c.sliding.switching_gain for c in configs]
    state = np.vstack([np.array([c.scenario.q0 for c in configs], dtype=float).T,
                       np.zeros((4, len(configs))), np.array(gamma0, dtype=float).T])
    state[5:7] = 0.0
    sums = {name: np.zeros(len(configs)) for name in
            ["x_e", "y_e", "theta_e", "norm", "square", "speed", "torque", "voltage"]}
    previous, norm, kept = None, None, [state]
    for k in range(steps + 1):
        t = k * dt
        start = reference_eight(t)
        k1, out = _rates(g, p, state, t, start)
        x_e, y_e = out[8], out[9]
        theta_e = _wrapped(out[10])
        norm = np.sqrt(x_e * x_e + y_e * y_e + theta_e * theta_e)
        sums["x_e"] += np.abs(x_e)
        sums["y_e"] += np.abs(y_e)
        sums["theta_e"] += np.abs(theta_e)
        sums["norm"] += norm
        sums["square"] += norm * norm
        sums["speed"] += np.abs(start[3] - state[3])
        if previous is not None:
            sums["torque"] += np.abs(out[2] - previous[2]) + np.abs(out[3] - previous[3])
            sums["voltage"] += np.abs(out[0] - previous[0]) + np.abs(out[1] - previous[1])
        previous = out
        if k == steps:
            break
        middle, end = reference_eight(t + dt / 2), reference_eight(t + dt)
        k2 = _rates(g, p, state + dt / 2 * k1, t + dt / 2, middle)[0]
        k3 = _rates(g, p, state + dt / 2 * k2, t + dt / 2, middle)[0]
        k4 = _rates(g, p, state + dt * k3, t + dt, end)[0]
        state = state + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        if (k + 1) % 1000 == 0:
            kept.append(state)
    metrics = finished(sums, steps + 1, steps * dt if steps else 1.0, norm, np.sqrt)
    return state, np.array(kept), metrics


def main(argv=None) -> int:
    from wmr_asmc.model import config as configuration

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=100)
    parser.add_argument("--duration", type=float, default=6.0)
    args = parser.parse_args(argv)
    base = configuration.scenario("eight", "asmc").with_values(
        scenario={"duration": args.duration})
    configs = campaign_configs(base, args.runs)
    begin = time.perf_counter()
    rollout(configs)
    elapsed = time.perf_counter() - begin
    periods = args.runs * round(args.duration / base.sim.dt)
    print(f"numpy across {args.runs} runs, {args.duration:g} s each: {elapsed:.2f} s, "
          f"{periods / elapsed / 1e6:.3f} M run-periods/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
