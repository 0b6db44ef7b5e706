"""Sampled-data limit of the controller: the largest period T_s the gains allow.

Inside the boundary layer sat(s, eps) = s/eps, so Gamma_hat/eps acts as a
proportional gain on s, and a sampled controller with a high gain goes
unstable when T_s is too long (one sliding channel: T_s < 2 eps / Gamma).

Method: linearise the closed loop (CasADi Jacobians of the same law and plant
the simulator uses) about the straight-line reference of spec section 6 at
zero error, with Gamma_hat held at a fixed value (its rate rho s sat(s) is
zero to first order there, so it is a parameter, not a state).  The plant
(pose, velocity) is discretised with a zero-order hold on the voltage at T_s
(python-control ``c2d``); the controller is the firmware's
``z_{k+1} = z_k + T_s dz/dt`` (:func:`model.controller.sampled_update`) for
the integral of e_c.  The limit is the first T_s at which the spectral radius
of the sampled closed loop reaches 1, found on a log grid and refined by
bisection.  :func:`confirm` checks it with the nonlinear sampled simulation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import control
import numpy as np

from wmr_asmc.model import controller, names, plant, reference
from wmr_asmc.model.parameters import Config

from .lyapunov import claim_parameters

__all__ = ["Linearisation", "linearise", "spectral_radius", "max_sample_period",
           "channel_limit", "held_gain", "critical_gain", "confirm", "behaviour",
           "control_rate_warning", "check_sampled_data"]

PLANT_SIZE = len(names.PLANT_STATE)
#: Mean |s_{k+1} - s_k| / eps above which a run chatters (converged runs: < 1e-3).
CHATTER_STEP = 0.05


@dataclass
class Linearisation:
    """dx/dt = A x + B u (plant, u = voltages); u = C x + D z; dz/dt = G x + H z
    (z = integral of e_c), all deviations from the straight-line motion."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    G: np.ndarray
    H: np.ndarray
    gamma: tuple

    def continuous_eigenvalues(self) -> np.ndarray:
        top = np.hstack([self.A + self.B @ self.C, self.B @ self.D])
        bottom = np.hstack([self.G, self.H])
        return np.linalg.eigvals(np.vstack([top, bottom]))


@lru_cache(maxsize=32)
def _jacobians(config: Config) -> ca.Function:
    """(x, z, u, gamma) -> the Jacobians of :class:`Linearisation` and the law's voltage."""
    kind = config.scenario.controller
    sample = np.asarray(reference.line()(0.0)).ravel()
    plant_state = ca.SX.sym("x", PLANT_SIZE)
    state = names.CONTROLLER_STATE
    integral = ca.SX.sym("z", len(state[state.group("integral")]))
    gamma = ca.SX.sym("gamma", len(state[state.group("gamma")]))
    voltage = ca.SX.sym("u", len(names.WHEELS))
    law = controller.control_law(kind, plant_state[names.PLANT_STATE.group("pose")],
                                 plant_state[names.PLANT_STATE.group("velocity")], ca.DM(sample),
                                 ca.vertcat(integral, gamma), ca.DM(claim_parameters(config)))
    world = config.with_values(scenario={"disturbance": False, "payload": False}).plant_vector()
    rate, _ = plant.plant_rate(plant_state, voltage, 0.0, ca.DM(world))
    return ca.Function("jacobians", [plant_state, integral, voltage, gamma], [
        ca.jacobian(rate, plant_state), ca.jacobian(rate, voltage),
        ca.jacobian(law["voltage"], plant_state), ca.jacobian(law["voltage"], integral),
        ca.jacobian(law["state_rate"][state.group("integral")], plant_state),
        ca.jacobian(law["state_rate"][state.group("integral")], integral), law["voltage"]])


def linearise(config: Config, gamma=None) -> Linearisation:
    """Jacobians at zero error on the line, Gamma_hat held at ``gamma``.

    The loop is invariant under a shift along the line, so the deviation
    dynamics about the moving reference are time-invariant and the
    Jacobians at t = 0 describe them all.  The plant Jacobians are taken at
    the law's own nominal voltage (the back-EMF that holds v_r).
    """
    gamma = tuple(held_gain(config)[0] if gamma is None else gamma)
    jacobians = _jacobians(config)
    sample = np.asarray(reference.line()(0.0)).ravel()
    nominal = np.concatenate([sample[names.REFERENCE.group("pose")],
                              sample[names.REFERENCE.group("velocity")]])
    nominal_voltage = np.asarray(jacobians(nominal, [0, 0], [0, 0], gamma)[-1]).ravel()
    A, B, C, D, G, H, _ = (np.asarray(m) for m in
                           jacobians(nominal, [0, 0], nominal_voltage, gamma))
    return Linearisation(A, B, C, D, G, H, gamma)


def _discrete(lin: Linearisation, period: float, plant_rows=None) -> np.ndarray:
    """Closed-loop matrix of the sampled loop over one period (state x_k, z_k)."""
    rows = list(range(PLANT_SIZE)) if plant_rows is None else list(plant_rows)
    A = lin.A[np.ix_(rows, rows)]
    B = lin.B[rows, :]
    C = lin.C[:, rows]
    G = lin.G[:, rows]
    held = control.c2d(control.ss(A, B, np.eye(len(rows)), np.zeros((len(rows), 2))),
                       period, method="zoh")
    Ad, Bd = np.asarray(held.A), np.asarray(held.B)
    top = np.hstack([Ad + Bd @ C, Bd @ lin.D])
    bottom = np.hstack([period * G, np.eye(2) + period * lin.H])
    return np.vstack([top, bottom])


def spectral_radius(lin: Linearisation, period: float, plant_rows=None,
                    integral_rows=None) -> float:
    """Largest |eigenvalue| of the sampled closed loop at period T_s [s].

    ``plant_rows``/``integral_rows`` keep a subset of the states (the others
    held at their nominal values), e.g. one sliding channel."""
    matrix = _discrete(lin, period, plant_rows)
    if integral_rows is not None:
        size = PLANT_SIZE if plant_rows is None else len(plant_rows)
        keep = list(range(size)) + [size + i for i in integral_rows]
        matrix = matrix[np.ix_(keep, keep)]
    return float(np.max(np.abs(np.linalg.eigvals(matrix))))


def _first_crossing(radius, lowest=1e-6, highest=10.0, points=120, steps=50) -> float:
    """Largest T_s with radius(T) < 1 for every T up to it [s]."""
    grid = np.geomspace(lowest, highest, points)
    previous = None
    for period in grid:
        if radius(period) >= 1.0:
            if previous is None:
                return 0.0
            return _last_stable(radius, previous, period, steps)
        previous = period
    return math.inf


def _last_stable(radius, low: float, high: float, steps: int) -> float:
    """Geometric bisection between a stable ``low`` and an unstable ``high``
    (radius < 1 at low, >= 1 at high); the stable end after ``steps`` halvings."""
    for _ in range(steps):
        middle = math.sqrt(low * high)
        if radius(middle) < 1.0:
            low = middle
        else:
            high = middle
    return low


def max_sample_period(config: Config, gamma=None) -> float:
    """Sampled-data limit of the whole loop (pose, velocity, integral) [s]."""
    lin = linearise(config, gamma)
    return _first_crossing(lambda period: spectral_radius(lin, period))


def channel_limit(config: Config, channel: int, gamma=None) -> float:
    """Limit of one sliding channel (0: v, 1: w): its velocity and integral
    only, the pose and the other channel held.  Closed form when Gamma/eps
    dominates beta, k1 and the back-EMF: T_s = 2 eps / Gamma_channel."""
    lin = linearise(config, gamma)
    rows = [3 + channel]
    return _first_crossing(lambda period: spectral_radius(lin, period, rows, [channel]))


def held_gain(config: Config, settled=None) -> tuple[tuple[float, float], str]:
    """The switching gain to hold in the linearisation, and where it comes from.

    SMC: K.  ASMC: gamma_max when bounded (the most the adaptation can reach),
    else ``settled`` (e.g. the largest Gamma_hat of a run) or, without it,
    Gamma_hat(0)."""
    if config.scenario.controller == "smc":
        return tuple(config.sliding.switching_gain), "sliding.switching_gain"
    bound = config.adaptive.gamma_max
    if all(b > 0 for b in bound):
        return tuple(bound), "adaptive.gamma_max"
    if settled is not None:
        return tuple(max(s, b) for s, b in zip(settled, bound)), "settled Gamma_hat of the run"
    return tuple(config.adaptive.gamma0), "adaptive.gamma0"


def critical_gain(config: Config, period: float) -> float:
    """Largest equal Gamma_hat_1 = Gamma_hat_2 the loop tolerates at T_s [m/s^2]."""
    def radius(gain):
        return spectral_radius(linearise(config, (gain, gain)), period)

    if radius(1e-9) >= 1.0:
        return 0.0
    low, high = 1e-9, 2 * config.sliding.epsilon / period
    while radius(high) < 1.0:
        low, high = high, 2 * high
        if high > 1e9:
            return math.inf
    return _last_stable(radius, low, high, 40)


def control_rate_warning(config: Config) -> str | None:
    """A warning when ``sim.control_rate`` is too slow for the gains, else None.

    Fast (linearisation only, no simulation); for ``wmr-asmc simulate``.
    With an unbounded Gamma_hat (ASMC, adaptive.gamma_max = 0) the gain the
    loop will reach is not known in advance, and law (30) never decreases it,
    so the warning names the largest Gamma_hat the period tolerates.
    """
    rate = config.sim.control_rate
    if rate <= 0:
        return None
    period = 1.0 / rate
    unbounded = (config.scenario.controller == "asmc"
                 and not all(b > 0 for b in config.adaptive.gamma_max))
    if unbounded:
        ceiling = critical_gain(config, period)
        start = max(config.adaptive.gamma0)
        if start >= ceiling:
            return (f"sim.control_rate = {rate:g} Hz is too slow for the gains: already "
                    f"Gamma_hat(0) = {start:g} >= {ceiling:.4g}, the largest Gamma_hat the "
                    f"sampled loop tolerates at T_s = {period:g} s")
        return (f"sim.control_rate = {rate:g} Hz: Gamma_hat is unbounded "
                f"(adaptive.gamma_max = 0) and the sampled loop is stable only while "
                f"Gamma_hat_i < {ceiling:.4g} (about 2 eps / T_s = {2 * config.sliding.epsilon / period:.4g}); "
                f"set adaptive.gamma_max below that")
    gain, source = held_gain(config)
    limit = max_sample_period(config, gain)
    if period >= limit:
        needed = f"use control_rate > {1 / limit:.4g} Hz" if limit > 0 else \
            "the loop is not stable even in continuous time"
        return (f"sim.control_rate = {rate:g} Hz is too slow for the gains: the sampled loop "
                f"is unstable for T_s >= {limit:.4g} s with Gamma = {list(gain)} "
                f"({source}); {needed}")
    return None


def behaviour(run, epsilon: float) -> dict:
    """Summary of the last quarter of a run: converged, or diverged/chattering.

    Chattering: once the reaching phase is over, s leaves the boundary layer
    again (max |s_i| >= eps) or swings from sample to sample by more than
    ``CHATTER_STEP`` eps on average (an unstable sampled mode whose growth
    the voltage limit caps inside the layer); converged: neither, and finite."""
    table = run.table
    count = len(table["t"])
    tail = slice(3 * count // 4, None)
    surface = np.vstack([table["s1"][tail], table["s2"][tail]])
    finite = bool(np.all(np.isfinite(run.data)))
    largest = float(np.max(np.abs(surface))) if finite else math.inf
    steps = np.abs(np.diff(surface, axis=1))
    error = np.sqrt(table["x_e"][tail]**2 + table["y_e"][tail]**2)
    return {"finite": finite, "tail_max_abs_s_over_eps": largest / epsilon,
            "tail_mean_abs_s_step_over_eps": float(np.mean(steps)) / epsilon if finite else math.inf,
            "tail_max_position_error": float(np.max(error)) if finite else math.inf,
            "verdict": ("converges" if finite and largest < epsilon
                        and np.mean(steps) < CHATTER_STEP * epsilon else "diverges or chatters")}


def confirmation_config(config: Config, period: float, gamma, duration: float = 10.0) -> Config:
    """The nonlinear sampled run that confirms a limit: the line of spec 6,
    control period ``period``, plant step period/10, Gamma_hat held at
    ``gamma`` by the law's own bound (gamma0 = gamma_max = gamma)."""
    values = {"scenario": {"trajectory": "line", "duration": duration, "q0": (0.0, 0.0, 0.0),
                           "payload": False},
              "sim": {"control_rate": 1.0 / period, "dt": period / 10}}
    if config.scenario.controller == "asmc":
        values["adaptive"] = {"gamma0": tuple(gamma), "gamma_max": tuple(gamma)}
    return config.with_values(**values)


def confirm(config: Config, limit: float, gamma, factors=(0.9, 1.1), duration: float = 10.0) -> dict:
    """Nonlinear sampled simulations just below and just above ``limit``."""
    from wmr_asmc.sim.simulate import simulate     # not needed by the fast warning path

    out = {}
    for factor in factors:
        period = factor * limit
        run = simulate(confirmation_config(config, period, gamma, duration))
        out[f"{factor:g}"] = {"sample_period": period, **behaviour(run, config.sliding.epsilon)}
    return out


def check_sampled_data(config: Config, settled=None) -> dict:
    """The ``sampled_data`` result of ``wmr-asmc check``.

    PASS when the configured controller period is inside the limit (a
    continuous-time configuration is checked at its plant step sim.dt) and
    the simulations below/above the limit converge/chatter as predicted.
    """
    gain, source = held_gain(config, settled)
    lin = linearise(config, gain)
    limit = _first_crossing(lambda period: spectral_radius(lin, period))
    period = config.sample_period
    radius = spectral_radius(lin, period)
    checks = confirm(config, limit, gain) if math.isfinite(limit) and limit > 0 else {}
    predicted = (not checks) or (checks["0.9"]["verdict"] == "converges"
                                 and checks["1.1"]["verdict"] != "converges")
    epsilon = config.sliding.epsilon
    continuous = config.sim.control_rate <= 0
    # A limit of 0 (unstable at any period) or a zero gain must report, not divide by zero.
    min_rate = 1 / limit if limit > 0 else math.inf
    closed_form = 2 * epsilon / max(gain) if max(gain) > 0 else math.inf
    verdict = "PASS" if radius < 1.0 and predicted else "FAIL"
    evidence = (f"spectral radius {radius:.6f} at T_s = {period:g} s "
                f"({'plant step; continuous controller' if continuous else 'configured control_rate'}); "
                f"limit T_s < {limit:.5g} s (control_rate > {min_rate:.5g} Hz) with Gamma = "
                f"{[round(g, 4) for g in gain]} from {source}; one-channel closed form "
                f"2 eps / Gamma = {closed_form:.5g} s")
    if checks:
        evidence += "; nonlinear sampled runs: " + ", ".join(
            f"{float(k):g} x limit {v['verdict']} (max|s|/eps = {v['tail_max_abs_s_over_eps']:.3g})"
            for k, v in checks.items())
    if not predicted:
        evidence += " (NOT as predicted)"
    result = {"claim": "sampled_data",
            "statement": "the sampled controller (z_{k+1} = z_k + T_s dz/dt, voltage held) "
                         "is stable: spectral radius < 1 at the configured period",
            "verdict": verdict, "worst_value": radius,
            "worst_point": {"sample_period": period, "gamma1": gain[0], "gamma2": gain[1]},
            "region": {"linearised_about": "line of spec 6 at zero error, inside the boundary layer",
                       "gamma_source": source, "gamma": list(gain)},
            "n_samples": 0, "tolerance": 1.0,
            "max_sample_period": limit, "min_control_rate": min_rate,
            "closed_form_one_channel": closed_form,
            "continuous_eigenvalues_max_real": float(np.max(lin.continuous_eigenvalues().real)),
            "confirmation": checks, "evidence": evidence}
    if verdict == "FAIL" and radius >= 1.0 and limit > 0:
        result["holds_under"] = {
            "condition": f"T_s < {limit:.5g} s, i.e. sim.control_rate > {1 / limit:.5g} Hz "
                         f"(with Gamma = {[round(g, 4) for g in gain]})",
            "max_sample_period": limit, "verdict": "PASS",
            "worst_value": spectral_radius(lin, 0.99 * limit), "n_samples": 0}
    return result
