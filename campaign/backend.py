"""One simulation of a campaign run, and the numbers runs.csv keeps of it.

:func:`run_one` is the single entry the campaign calls; which simulator runs
behind it is chosen in :data:`BACKEND` (one line).  The default is the
generated C simulator (sim/c/, :func:`c_series`), which draws its sensor noise
from its own seeded generator; the Python backend (:func:`python_series`)
is a CasADi ``mapaccum`` rollout of the same firmware loop, noise drawn by
numpy, used for replays' full series and as the independent check of the C
path (without noise both give the same trajectory).  The firmware loop:

* every controller sample k (period 1/control_rate) the controller
  ``wmr_<kind>_step`` sees the true pose and velocities plus Gaussian noise
  (standard deviations of the run, drawn from the run's ``noise_seed``);
* its voltages are held over the plant's RK4 steps of dt (zero-order hold);
* the row of sample k keeps the *true* tracking error (what the robot did),
  the controller's s, Gamma_hat, torques, voltages, and the lumped
  uncertainty delta = (E_true(t) - E_nominal) tau + tau_d(t) of eq. (25).

Definitions used by runs.csv (README, "Campaigns"):

* ``converged``: the run stayed finite and, over its last 20 % of time, the
  true position error sqrt(x_e^2 + y_e^2) stayed <= 0.1 m and |theta_e| <= 0.1 rad
  (:data:`CONVERGED_POSITION`, :data:`CONVERGED_HEADING`, :data:`FINAL_WINDOW`);
* ``max_lyapunov``: max over the samples of V = V1 + V2 (33)-(35) with
  V1 = (x_e^2 + y_e^2)/2 + (1 - cos theta_e)/k2 and
  V2 = s's/2 + sum_i (Gamma_hat_i - Gamma*_i)^2 / (2 rho_i) for ASMC
  (V2 = s's/2 for SMC, which has no estimate);
  Gamma*_i = max_k |delta_i(t_k)|, the smallest constant for which the paper's
  hypothesis |delta_i| <= Gamma*_i of (40) holds on this run (``gamma_star_i``);
* ``max_gamma``: max over samples and both channels of Gamma_hat_i (for SMC: K).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from wmr_asmc.model import functions, names, reference, robot
from wmr_asmc.model.parameters import Config
from wmr_asmc.model.symbols import unpack
from wmr_asmc.sim import metrics

from .sampling import RunSample, apply

__all__ = ["run_one", "series", "python_series", "c_series", "series_metrics", "run_many", "BACKENDS", "check",
           "METRIC_COLUMNS", "SERIES_COLUMNS", "BACKEND", "CONVERGED_POSITION",
           "CONVERGED_HEADING", "FINAL_WINDOW"]

#: Convergence thresholds on the true error over the final window.
CONVERGED_POSITION = 0.1  # [m]
CONVERGED_HEADING = 0.1   # [rad]
#: Fraction of the run, at its end, over which convergence is judged.
FINAL_WINDOW = 0.2

#: Columns of one per-sample row of the Python rollout.
SERIES_COLUMNS = ["t", "x", "y", "theta", "v", "w", "x_r", "y_r", "v_r",
                  "x_e", "y_e", "theta_e", "s1", "s2", "gamma1", "gamma2",
                  "integral_v", "integral_w", "tau_r", "tau_l", "volt_r", "volt_l",
                  "delta1", "delta2", "saturated"]

#: runs.csv columns a simulation contributes, in order.
METRIC_COLUMNS = list(metrics.METRIC_NAMES) + [
    "final_position_error", "final_heading_error", "converged", "finite",
    "max_lyapunov", "max_gamma", "gamma_star_1", "gamma_star_2", "max_integral",
    "saturated_fraction"]

#: Samples per CasADi evaluation (bounds the size of one mapaccum).
CHUNK = 20000

_ADVANCE: dict[tuple, ca.Function] = {}
_ROLLOUTS: dict[tuple, ca.Function] = {}


def _trajectory_key(config: Config) -> tuple:
    if config.scenario.trajectory == "expression":
        return ("expression", config.reference.x, config.reference.y)
    return (config.scenario.trajectory,)


def _advance(config: Config) -> ca.Function:
    """``advance(joint, t, noise, gains, world) -> (joint_next, row)`` of one sample."""
    kind, per_sample, dt = (config.scenario.controller, config.steps_per_sample,
                            config.sim.dt)
    key = (kind, per_sample, dt, _trajectory_key(config))
    if key in _ADVANCE:
        return _ADVANCE[key]
    trajectory = reference.build(config)
    joint = ca.MX.sym("joint", len(names.PLANT_STATE) + len(names.CONTROLLER_STATE))
    t, noise = ca.MX.sym("t"), ca.MX.sym("noise", len(names.PLANT_STATE))
    gains = ca.MX.sym("gains", len(names.CONTROLLER_PARAMETERS))
    world = ca.MX.sym("world", len(names.PLANT_PARAMETERS))
    plant_state, state = joint[:5], joint[5:]
    sample = trajectory(t)
    measured = plant_state + noise
    step = dict(zip(functions.STEP_OUTPUTS, functions.controller_step(kind)(
        measured[0:3], measured[3:5], sample, state, gains)))
    error = functions.tracking_error()(plant_state[0:3], sample[0:3])
    heading_error = ca.atan2(ca.sin(error[2]), ca.cos(error[2]))
    rate, true_torque = functions.plant_ode()(plant_state, step["voltage"], t, world)
    nominal = _nominal_matrix(gains)
    delta = rate[3:5] - ca.mtimes(nominal, true_torque)
    held = functions.plant_rk4().mapaccum(per_sample)
    offsets = ca.DM(np.arange(per_sample, dtype=float)).T * dt
    following = held(plant_state, step["voltage"], t + offsets, dt, world)[:, -1]
    row = ca.vertcat(t, plant_state, sample[0:2], sample[3], error[0:2], heading_error,
                     step["surface"], state[2:4], state[0:2], step["torque"],
                     step["voltage"], delta, step["saturated"])
    advance = ca.Function("campaign_advance", [joint, t, noise, gains, world],
                          [ca.vertcat(following, step["state_next"]), row])
    _ADVANCE[key] = advance
    return advance


def _nominal_matrix(gains: ca.MX) -> ca.MX:
    """The controller's E (11) from its own nominal parameters."""
    symbol = ca.SX.sym("gains", len(names.CONTROLLER_PARAMETERS))
    p = unpack(symbol, names.CONTROLLER_PARAMETERS)
    matrix = robot.input_matrix(p["mass"], p["inertia"], p["wheel_separation"],
                                p["wheel_radius"])
    return ca.Function("nominal_input_matrix", [symbol], [matrix])(gains)


def _noise_std(sample: RunSample) -> list[float]:
    """Noise standard deviations on [x, y, theta, v, w] of one run."""
    return [sample.position_noise, sample.position_noise, sample.heading_noise,
            sample.velocity_noise, sample.velocity_noise]


def _converged(scores: dict[str, float]) -> float:
    return float(scores["final_position_error"] <= CONVERGED_POSITION
                 and scores["final_heading_error"] <= CONVERGED_HEADING)


def _noise(sample: RunSample, count: int) -> np.ndarray:
    """(5, count) Gaussian measurement noise on [x, y, theta, v, w] of one run."""
    rng = np.random.default_rng(sample.noise_seed)
    scale = np.array(_noise_std(sample))
    return rng.standard_normal((count, 5)).T * scale[:, None]


def python_series(config: Config, sample: RunSample, controller: str) -> np.ndarray:
    """Per-sample rows (:data:`SERIES_COLUMNS`) of one run and one controller."""
    scenario = apply(config, sample, controller)
    period = scenario.sample_period
    count = int(round(scenario.scenario.duration / period)) + 1
    advance = _advance(scenario)
    gains = np.array(scenario.controller_vector())
    world = np.array(scenario.plant_vector())
    joint = np.concatenate([np.asarray(scenario.scenario.q0, float), [0.0, 0.0],
                            scenario.initial_controller_state()])
    noise = _noise(sample, count)
    rows, done = [], 0
    with np.errstate(all="ignore"):
        while done < count:
            size = min(CHUNK, count - done)
            key = (id(advance), size)
            if key not in _ROLLOUTS:
                _ROLLOUTS[key] = advance.mapaccum(size)
            times = np.arange(done, done + size, dtype=float) * (scenario.steps_per_sample
                                                                * scenario.sim.dt)
            states, chunk = _ROLLOUTS[key](joint, times.reshape(1, -1),
                                           noise[:, done:done + size], gains, world)
            joint = np.asarray(states[:, -1]).ravel()
            rows.append(np.asarray(chunk).T)
            done += size
    return np.vstack(rows)


def series_metrics(config: Config, controller: str, data: np.ndarray) -> dict[str, float]:
    """The runs.csv numbers of one simulation from its per-sample rows."""
    table = {name: data[:, i] for i, name in enumerate(SERIES_COLUMNS)}
    finite = bool(np.all(np.isfinite(data)))
    scores = {name: math.nan for name in METRIC_COLUMNS}
    scores["finite"] = 1.0 if finite else 0.0
    scores["converged"] = 0.0
    if not finite:
        return scores
    scores.update(metrics.tracking_metrics(table))
    t = table["t"]
    final = t >= t[-1] - FINAL_WINDOW * (t[-1] - t[0])
    position = np.hypot(table["x_e"], table["y_e"])
    scores["final_position_error"] = float(position[final].max())
    scores["final_heading_error"] = float(np.abs(table["theta_e"][final]).max())
    scores["converged"] = _converged(scores)
    p = dict(zip(names.CONTROLLER_PARAMETERS, config.controller_vector()))
    lyapunov = (0.5 * (table["x_e"] ** 2 + table["y_e"] ** 2)
                + (1 - np.cos(table["theta_e"])) / p["k2"]
                + 0.5 * (table["s1"] ** 2 + table["s2"] ** 2))
    star = [float(np.abs(table["delta1"]).max()), float(np.abs(table["delta2"]).max())]
    if controller == "asmc":
        lyapunov = lyapunov + (table["gamma1"] - star[0]) ** 2 / (2 * p["rho_1"]) \
            + (table["gamma2"] - star[1]) ** 2 / (2 * p["rho_2"])
    scores["max_lyapunov"] = float(lyapunov.max())
    scores["max_gamma"] = float(max(table["gamma1"].max(), table["gamma2"].max()))
    scores["gamma_star_1"], scores["gamma_star_2"] = star
    scores["max_integral"] = float(max(np.abs(table["integral_v"]).max(),
                                       np.abs(table["integral_w"]).max()))
    scores["saturated_fraction"] = float(table["saturated"].mean())
    return scores


_EXECUTABLE: list = []
_TRUE_QUANTITIES: dict[int, ca.Function] = {}


def _true_quantities(count: int) -> ca.Function:
    """``f(plant, reference_pose, voltage, t, gains, world) -> (true error, delta)``
    mapped over ``count`` samples: what the C table does not carry."""
    if count not in _TRUE_QUANTITIES:
        plant_state = ca.SX.sym("plant", len(names.PLANT_STATE))
        target, voltage = ca.SX.sym("reference_pose", 3), ca.SX.sym("voltage", 2)
        t = ca.SX.sym("t")
        gains = ca.SX.sym("gains", len(names.CONTROLLER_PARAMETERS))
        world = ca.SX.sym("world", len(names.PLANT_PARAMETERS))
        error = functions.tracking_error()(plant_state[0:3], target)
        rate, torque = functions.plant_ode()(plant_state, voltage, t, world)
        delta = rate[3:5] - ca.mtimes(_nominal_matrix(gains), torque)
        single = ca.Function("true_quantities", [plant_state, target, voltage, t, gains, world],
                             [ca.vertcat(error[0:2], ca.atan2(ca.sin(error[2]),
                                                              ca.cos(error[2]))), delta])
        _TRUE_QUANTITIES[count] = single.map(count)
    return _TRUE_QUANTITIES[count]


def c_series(config: Config, sample: RunSample, controller: str) -> np.ndarray:
    """Per-sample rows (:data:`SERIES_COLUMNS`) of one run by the generated C simulator.

    The simulator (sim/c/, generated/double only) writes its spec-section-8
    table; the true tracking error and delta, which it does not carry (its
    x_e is the controller's, from the noisy measurement), are evaluated from
    the table's true states by the model's own Functions.
    """
    import subprocess
    import tempfile
    from pathlib import Path

    from wmr_asmc.sim import c_simulator

    if not _EXECUTABLE:
        _EXECUTABLE.append(c_simulator.build())
    scenario = apply(config, sample, controller)
    noise = _noise_std(sample)
    with tempfile.TemporaryDirectory(prefix="wmr_sweep_") as name:
        folder = Path(name)
        (folder / "input.txt").write_text(
            c_simulator.input_text(scenario, noise, sample.noise_seed), encoding="utf-8")
        done = subprocess.run([str(_EXECUTABLE[0]), str(folder / "input.txt"), "--binary",
                               str(folder / "table.bin")], capture_output=True, text=True)
        if done.returncode != 0:
            raise RuntimeError(f"C simulator failed ({done.returncode}): {done.stderr.strip()}")
        table = np.fromfile(folder / "table.bin", dtype=np.float64).reshape(
            -1, len(names.CSV_COLUMNS))
    column = {name: table[:, i] for i, name in enumerate(names.CSV_COLUMNS)}
    count = table.shape[0]
    plant_state = np.vstack([column[n] for n in names.PLANT_STATE])
    target = np.vstack([column["x_r"], column["y_r"], column["theta_r"]])
    voltage = np.vstack([column["volt_r"], column["volt_l"]])
    with np.errstate(all="ignore"):
        error, delta = _true_quantities(count)(
            plant_state, target, voltage, column["t"].reshape(1, -1),
            np.array(scenario.controller_vector()), np.array(scenario.plant_vector()))
    error, delta = np.asarray(error), np.asarray(delta)
    beta, limit = scenario.sliding.beta, scenario.motor.voltage_limit
    # s = e_c + beta * integral (14), so the integral is (s - e_c) / beta.
    integral_v = (column["s1"] - column["e_v"]) / beta
    integral_w = (column["s2"] - column["e_w"]) / beta
    # A clipped voltage equals the limit exactly (fmin/fmax), so this is "saturated".
    saturated = ((np.maximum(np.abs(column["volt_r"]), np.abs(column["volt_l"])) >= limit)
                 if limit > 0 else np.zeros(count))
    series = {"x_e": error[0], "y_e": error[1], "theta_e": error[2],
              "integral_v": integral_v, "integral_w": integral_w,
              "delta1": delta[0], "delta2": delta[1], "saturated": saturated.astype(float)}
    return np.column_stack([series[n] if n in series else column[n] for n in SERIES_COLUMNS])


def _nominal_world(scenario: Config) -> list[float]:
    """The world the controller believes in: nominal m and I, no disturbance, no payload."""
    return scenario.with_values(plant={"mass_scale": 1.0, "inertia_scale": 1.0},
                                scenario={"disturbance": False, "payload": False}).plant_vector()


def _c_scores(config: Config, jobs: list[tuple[RunSample, str]]) -> list[dict[str, float]]:
    from . import c_runner

    lines = []
    for sample, controller in jobs:
        scenario = apply(config, sample, controller)
        lines.append(c_runner.input_line(scenario, _nominal_world(scenario), _noise_std(sample),
                                         sample.noise_seed))
    rows = []
    for (sample, controller), result in zip(jobs, c_runner.run_scores(lines, FINAL_WINDOW)):
        scores = {name: math.nan for name in METRIC_COLUMNS}
        scores["finite"], scores["converged"] = 0.0, 0.0
        if result is not None:
            scores.update(result)
            scores["finite"] = 1.0
            scores["converged"] = _converged(scores)
        rows.append(scores)
    return rows


def _series_scores(simulate):
    def scores(config: Config, jobs: list[tuple[RunSample, str]]) -> list[dict[str, float]]:
        return [series_metrics(config, controller, simulate(config, sample, controller))
                for sample, controller in jobs]
    return scores


def mujoco_series(config: Config, sample: RunSample, controller: str) -> np.ndarray:
    """Per-sample rows (:data:`SERIES_COLUMNS`) of one run on the MuJoCo robot."""
    from .physics_backend import physics_series

    return physics_series(config, sample, controller, SERIES_COLUMNS)


#: Simulators a campaign can run on, by the name ``--backend`` takes:
#: name -> (numbers of many runs, per-sample series of one run).
#: "c" is the batch C campaign simulator (its series, for replays and plots,
#: come from the thin C simulator, which runs the same loop); "c-table" scores
#: from the thin simulator's table (slower, the cross-check); "python" is the
#: CasADi rollout.
BACKENDS = {"c": (_c_scores, c_series), "c-table": (_series_scores(c_series), c_series),
            "python": (_series_scores(python_series), python_series),
            # The MuJoCo robot instead of the model's plant (sweep --plant mujoco).
            "mujoco": (_series_scores(mujoco_series), mujoco_series)}
#: The simulator behind every campaign run unless told otherwise (one line).
BACKEND = "c"


def check(config: Config, backend: str | None = None) -> None:
    """Raise ConfigError now if ``backend`` cannot run ``config`` (before any run)."""
    if (backend or BACKEND) == "mujoco":
        from wmr_asmc.model import config as configuration
        configuration.revalidate(config.with_values(plant={"engine": "mujoco"}))
    elif (backend or BACKEND) != "python":
        from wmr_asmc.sim import c_simulator
        c_simulator.input_text(config.with_values(sim={"control_rate": 1000.0}))


def series(config: Config, sample: RunSample, controller: str,
           backend: str | None = None) -> np.ndarray:
    """Per-sample rows of one run and one controller on ``backend`` (default BACKEND)."""
    return BACKENDS[backend or BACKEND][1](config, sample, controller)


def run_many(config: Config, jobs: list[tuple[RunSample, str]],
             backend: str | None = None) -> list[dict[str, float]]:
    """runs.csv numbers of several (run, controller) simulations, in order."""
    return BACKENDS[backend or BACKEND][0](config, jobs)


def run_one(config: Config, sample: RunSample, controller: str,
            backend: str | None = None) -> dict[str, float]:
    """runs.csv numbers of one run with one controller."""
    return run_many(config, [(sample, controller)], backend)[0]
