"""The fairest single-run peer: the closed loop in plain Python floats.

What a careful user writes without the project: the same equations as
bench/numpy_baseline.py (docs/model.md typed by hand: reference, error dynamics,
law (7), (12), (14), (28)-(31), motor (48), plant), but on Python floats and
the ``math`` module instead of numpy's 2-element arrays, whose per-call
overhead makes that baseline slower than plain Python.  One loop iteration
per RK4 step of the joint ODE, the reference sampled at t, t + dt/2, t + dt
as the project's rollout does, and the Table 1 metrics accumulated on the way
(the law's evaluation at the start of each step gives the row of that sample).

    .venv/bin/python bench/python_loop.py
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from wmr_asmc.model import kinds, laws  # noqa: E402  (which kinds the laws here transcribe)

__all__ = ["FIXED_GAIN", "ADAPTIVE", "transcribed", "reference_eight", "errors", "voltages",
           "accelerations", "law", "rates", "rollout",
           "finished", "METRICS"]

#: What :func:`rollout` reports, as ``wmr-asmc simulate``'s metrics JSON names them.
METRICS = ["x_e", "y_e", "theta_e", "mse", "chatter", "torque_variation", "voltage_variation",
           "final_error", "rms"]

#: The kinds whose laws are typed by hand here: the fixed gain K (28) and the
#: adaptive gain (30)-(31).  Every other kind has no hand-written peer.
FIXED_GAIN = next(k.name for k in kinds.KINDS if k.law is laws.smc)
ADAPTIVE = next(k.name for k in kinds.KINDS if k.law is laws.asmc)


def transcribed(kind: str) -> str:
    """``kind`` when its law is typed by hand here; ValueError for any other kind."""
    if kind not in (FIXED_GAIN, ADAPTIVE):
        raise ValueError(f"controller {kind!r}: the hand-written peers type only the "
                         f"{FIXED_GAIN} (28) and {ADAPTIVE} (30)-(31) laws")
    return kind


def reference_eight(t, amplitude=5.0, rate=2 * math.pi / 60):
    """Gerono lemniscate: (x_r, y_r, theta_r, v_r, w_r, v_r_dot, w_r_dot)."""
    a, w = amplitude, rate
    s1, c1 = math.sin(w * t), math.cos(w * t)
    s2, c2 = math.sin(2 * w * t), math.cos(2 * w * t)
    dx, ddx, dddx = a * w * c1, -a * w**2 * s1, -a * w**3 * c1
    dy, ddy, dddy = a * w * c2, -2 * a * w**2 * s2, -4 * a * w**3 * c2
    speed_squared = dx * dx + dy * dy
    speed = math.sqrt(speed_squared)
    along = dx * ddx + dy * ddy
    turn = (dx * ddy - dy * ddx) / speed_squared
    turn_rate = (dx * dddy - dy * dddx) / speed_squared - 2 * turn * along / speed_squared
    return (a * s1, a * s1 * c1, math.atan2(dy, dx), speed, turn, along / speed, turn_rate)


def errors(g, cos, sin, x, y, theta, v, w, reference):
    """(x_e, y_e, theta_e, e_v, e_w, v_c_dot, w_c_dot): (5), (6), (7), (12) and d(7)/dt.

    Plain arithmetic with ``cos`` and ``sin`` given (``math``'s for floats,
    numpy's for arrays over runs: bench/numpy_runs.py)."""
    x_r, y_r, theta_r, v_r, w_r, v_r_dot, w_r_dot = reference
    cos_t, sin_t = cos(theta), sin(theta)
    x_e = cos_t * (x_r - x) + sin_t * (y_r - y)
    y_e = -sin_t * (x_r - x) + cos_t * (y_r - y)
    theta_e = theta_r - theta
    cos_e, sin_e = cos(theta_e), sin(theta_e)
    x_e_dot = w * y_e - v + v_r * cos_e
    y_e_dot = -w * x_e + v_r * sin_e
    theta_e_dot = w_r - w
    v_c = v_r * cos_e + g.k1 * x_e
    w_c = w_r + g.k2 * v_r * y_e + g.k3 * v_r * sin_e
    v_c_dot = v_r_dot * cos_e - v_r * sin_e * theta_e_dot + g.k1 * x_e_dot
    w_c_dot = (w_r_dot + g.k2 * (v_r_dot * y_e + v_r * y_e_dot)
               + g.k3 * (v_r_dot * sin_e + v_r * cos_e * theta_e_dot))
    return x_e, y_e, theta_e, v_c - v, w_c - w, v_c_dot, w_c_dot


def voltages(g, v, w, demand_v, demand_w):
    """(tau_r, tau_l, volt_r, volt_l): E^-1 of the demand (inverted by hand) and the motor (48)."""
    along = g.mass * g.wheel_radius / 2 * demand_v
    turning = g.inertia * g.wheel_radius / (2 * g.half_separation) * demand_w
    tau_r, tau_l = along + turning, along - turning
    speed_r = (v + g.half_separation * w) / g.wheel_radius
    speed_l = (v - g.half_separation * w) / g.wheel_radius
    ohm = g.armature_resistance / (g.gear_ratio * g.torque_constant)
    emf = g.back_emf_constant * g.gear_ratio
    return tau_r, tau_l, ohm * tau_r + emf * speed_r, ohm * tau_l + emf * speed_l


def accelerations(p, cos, sin, v, w, volt_r, volt_l, t, scale):
    """(v_dot, w_dot) of the true plant at the voltages, the payload ``scale`` and the disturbance."""
    speed_r = (v + p.half_separation * w) / p.wheel_radius
    speed_l = (v - p.half_separation * w) / p.wheel_radius
    gain = p.gear_ratio * p.torque_constant / p.armature_resistance
    emf = p.back_emf_constant * p.gear_ratio
    tau_r, tau_l = gain * (volt_r - emf * speed_r), gain * (volt_l - emf * speed_l)
    v_dot = ((tau_r + tau_l) / (p.mass * scale * p.wheel_radius)
             + p.disturbance_amplitude * sin(p.disturbance_frequency * t))
    w_dot = (p.half_separation * (tau_r - tau_l) / (p.inertia * scale * p.wheel_radius)
             + p.disturbance_amplitude * cos(p.disturbance_frequency * t))
    return v_dot, w_dot


def law(g, x, y, theta, v, w, reference, i_v, i_w, gamma_1, gamma_2):
    """(voltages, torques, controller state rates, tracking error) of one evaluation."""
    x_e, y_e, theta_e, e_v, e_w, v_c_dot, w_c_dot = errors(g, math.cos, math.sin, x, y, theta,
                                                           v, w, reference)
    s_1, s_2 = e_v + g.beta * i_v, e_w + g.beta * i_w
    sat_1 = min(max(s_1 / g.epsilon, -1.0), 1.0)
    sat_2 = min(max(s_2 / g.epsilon, -1.0), 1.0)
    if g.kind == ADAPTIVE:
        gain_1, gain_2 = gamma_1, gamma_2
        rate_1, rate_2 = g.rho[0] * s_1 * sat_1, g.rho[1] * s_2 * sat_2
    else:
        gain_1, gain_2 = g.switching_gain
        rate_1 = rate_2 = 0.0
    tau_r, tau_l, volt_r, volt_l = voltages(g, v, w, v_c_dot + g.beta * e_v + gain_1 * sat_1,
                                            w_c_dot + g.beta * e_w + gain_2 * sat_2)
    rate_v, rate_w = e_v, e_w
    limit = g.voltage_limit
    if limit > 0 and (abs(volt_r) > limit or abs(volt_l) > limit):
        clipped_r, clipped_l = min(max(volt_r, -limit), limit), min(max(volt_l, -limit), limit)
        gain = g.gear_ratio * g.torque_constant / g.armature_resistance
        tau_r, tau_l = tau_r + gain * (clipped_r - volt_r), tau_l + gain * (clipped_l - volt_l)
        volt_r, volt_l = clipped_r, clipped_l
        if g.anti_windup:
            rate_v = rate_w = rate_1 = rate_2 = 0.0
    bound_v, bound_w = g.integral_limit
    if bound_v > 0 and ((i_v >= bound_v and rate_v > 0) or (i_v <= -bound_v and rate_v < 0)):
        rate_v = 0.0
    if bound_w > 0 and ((i_w >= bound_w and rate_w > 0) or (i_w <= -bound_w and rate_w < 0)):
        rate_w = 0.0
    if g.gamma_max[0] > 0 and gamma_1 >= g.gamma_max[0] and rate_1 > 0:
        rate_1 = 0.0
    if g.gamma_max[1] > 0 and gamma_2 >= g.gamma_max[1] and rate_2 > 0:
        rate_2 = 0.0
    return volt_r, volt_l, tau_r, tau_l, rate_v, rate_w, rate_1, rate_2, x_e, y_e, theta_e


def rates(g, p, state, t, reference):
    """d/dt of the joint state (x, y, theta, v, w, i_v, i_w, gamma_1, gamma_2) and the law's outputs."""
    x, y, theta, v, w = state[:5]
    out = law(g, x, y, theta, v, w, reference, *state[5:])
    scale = 1.0 + (p.payload_factor if t >= p.payload_time else 0.0)
    v_dot, w_dot = accelerations(p, math.cos, math.sin, v, w, out[0], out[1], t, scale)
    return (math.cos(theta) * v, math.sin(theta) * v, w, v_dot, w_dot, *out[4:8]), out


def _wrapped(angle):
    """theta_e wrapped to (-pi, pi] by model/tracking.py's formula: a floor, then
    a turn back where rounding left it outside."""
    turned = angle + 2 * math.pi * math.floor((math.pi - angle) * (1 / (2 * math.pi)))
    if turned > math.pi:
        return turned - 2 * math.pi
    if turned <= -math.pi:
        return turned + 2 * math.pi
    return turned


def rollout(config, duration=None):
    """(final joint state, joint states at every 1000th step, metrics) of one run."""
    from numpy_baseline import from_config  # here: numpy_baseline takes its reference from us

    g, p, _ = from_config(config)
    if config.scenario.trajectory != "eight" or config.sim.control_rate > 0:
        raise ValueError("the float loop runs the eight in continuous mode only")
    dt = config.sim.dt
    steps = int(round((config.scenario.duration if duration is None else duration) / dt))
    gamma0 = config.adaptive.gamma0 if g.kind == ADAPTIVE else config.sliding.switching_gain
    state = (*map(float, config.scenario.q0), 0.0, 0.0, 0.0, 0.0, *map(float, gamma0))
    sums = dict.fromkeys(["x_e", "y_e", "theta_e", "norm", "square", "speed", "torque",
                          "voltage"], 0.0)
    previous = None
    kept = [state]
    norm = 0.0
    for k in range(steps + 1):
        t = k * dt
        start = reference_eight(t)
        k1, out = rates(g, p, state, t, start)
        x_e, y_e = out[8], out[9]
        theta_e = _wrapped(out[10])
        norm = math.sqrt(x_e * x_e + y_e * y_e + theta_e * theta_e)
        sums["x_e"] += abs(x_e)
        sums["y_e"] += abs(y_e)
        sums["theta_e"] += abs(theta_e)
        sums["norm"] += norm
        sums["square"] += norm * norm
        sums["speed"] += abs(start[3] - state[3])
        if previous is not None:
            sums["torque"] += abs(out[2] - previous[2]) + abs(out[3] - previous[3])
            sums["voltage"] += abs(out[0] - previous[0]) + abs(out[1] - previous[1])
        previous = out
        if k == steps:
            break
        middle, end = reference_eight(t + dt / 2), reference_eight(t + dt)
        k2 = rates(g, p, [s + dt / 2 * d for s, d in zip(state, k1)], t + dt / 2, middle)[0]
        k3 = rates(g, p, [s + dt / 2 * d for s, d in zip(state, k2)], t + dt / 2, middle)[0]
        k4 = rates(g, p, [s + dt * d for s, d in zip(state, k3)], t + dt, end)[0]
        state = tuple(s + dt / 6 * (a + 2 * b + 2 * c + d)
                      for s, a, b, c, d in zip(state, k1, k2, k3, k4))
        if (k + 1) % 1000 == 0:
            kept.append(state)
    return state, kept, finished(sums, steps + 1, steps * dt if steps else 1.0, norm, math.sqrt)


def finished(sums: dict, count: int, duration: float, last_norm, sqrt) -> dict:
    """:data:`METRICS` from the running sums over ``count`` rows and ``duration`` [s]."""
    return {"x_e": sums["x_e"] / count, "y_e": sums["y_e"] / count,
            "theta_e": sums["theta_e"] / count, "mse": sums["norm"] / count,
            "chatter": sums["speed"] / count, "torque_variation": sums["torque"] / duration,
            "voltage_variation": sums["voltage"] / duration, "final_error": last_norm,
            "rms": sqrt(sums["square"] / count)}


def main() -> int:
    from wmr_asmc.model import config as configuration

    config = configuration.scenario("eight", "asmc")
    begin = time.perf_counter()
    state, _, metrics = rollout(config)
    print(f"plain-Python float loop, eight ASMC, {config.scenario.duration:g} s at "
          f"{config.sim.dt:g} s: {time.perf_counter() - begin:.2f} s wall")
    print("final joint state:", [round(value, 6) for value in state])
    print("metrics:", {name: round(value, 6) for name, value in metrics.items()})
    return 0


if __name__ == "__main__":
    sys.exit(main())
