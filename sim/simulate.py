"""Closed-loop rollouts evaluated by CasADi as a whole (no per-step Python).

Two modes (spec section 8, ``sim.control_rate``):

* continuous (``control_rate = 0``): the controller states are integrated with
  the plant, one RK4 step of the joint ODE per ``dt``
  (:func:`model.functions.closed_loop_rk4`);
* sampled: at each controller sample the firmware step
  (:func:`model.functions.controller_step`) gives the voltages, which are held
  (zero-order hold) over ``steps_per_sample`` plant RK4 steps, and advances
  the controller state by one step, exactly as firmware runs it.

A run evaluates one CasADi step Function per sample: compiled to machine code
with a fixed loop around it (:mod:`sim.compiled`, cached on disk), or, without
a C compiler, interpreted by CasADi as a ``mapaccum`` over the samples; the
two give the same bits (tested).  Runs are evaluated in chunks so long runs
can show progress.  Times are ``t_k = k * dt`` (and
``t_k + j * dt`` inside a sample), which the C simulator reproduces.
"""

from __future__ import annotations

import functools
import sys
from dataclasses import dataclass

import casadi as ca
import numpy as np

from wmr_asmc.model import functions, names, reference
from wmr_asmc.model.parameters import Config

from . import compiled

__all__ = ["Run", "simulate", "chunks", "sample_step", "continuous_heading", "CHUNK"]

#: Samples per CasADi evaluation; progress is reported between chunks.
CHUNK = 10000
#: Up to this many plant steps per sample are unrolled into the step itself.
_UNROLLED = 20
#: Common subexpressions merged; it reorders no arithmetic, so values keep their bits.
_MERGED = {"cse": True}


@dataclass
class Run:
    """Result of one simulation: the CSV table and the final states."""

    config: Config
    data: np.ndarray                 #: (samples, len(CSV_COLUMNS))
    final_plant_state: np.ndarray    #: (5,)
    final_controller_state: np.ndarray  #: (4,)

    @property
    def table(self) -> dict[str, np.ndarray]:
        return {name: self.data[:, i] for i, name in enumerate(names.CSV_COLUMNS)}


def continuous_heading(raw: np.ndarray) -> np.ndarray:
    """theta_r continuous, as spec section 3 wants it in the CSV [rad].

    The reference gives atan2(y_r', x_r') in (-pi, pi] (the control law only
    needs its sine and cosine); a jump of more than pi between samples is a
    branch change, undone by a whole turn.  sim/c/main.c does the same sums in
    the same order, so both simulators write the same bits.
    """
    steps = np.diff(raw)
    turns = np.where(steps > np.pi, -2 * np.pi, np.where(steps < -np.pi, 2 * np.pi, 0.0))
    return raw + np.concatenate([[0.0], np.cumsum(turns)])


def _row(t, plant_state, controller_state, reference_sample, law) -> ca.SX:
    """One CSV row (spec section 8 order) from the law's outputs."""
    return ca.vertcat(t, plant_state, reference_sample[0:5], law["tracking_error"],
                      law["velocity_error"], law["surface"], controller_state[2:4],
                      law["torque"], law["voltage"])


def sample_step(config: Config) -> ca.Function:
    """``advance(joint_state, t, dt, gains, world) -> (joint_state_next, row)``.

    One sample of the run: ``joint_state`` is the plant state then the
    controller state (9); ``gains`` and ``world`` are the controller and plant
    parameter vectors, inputs rather than constants, so one compiled step
    serves every configuration of the same structure.
    """
    return _sample_step(config.scenario.controller, config.scenario.trajectory,
                        config.reference.x, config.reference.y,
                        config.sim.control_rate > 0, config.steps_per_sample)


@functools.lru_cache(maxsize=32)
def _sample_step(kind, trajectory_name, x_text, y_text, sampled, per_sample) -> ca.Function:
    trajectory = reference.build_named(trajectory_name, x_text, y_text)
    joint = ca.SX.sym("joint", len(names.PLANT_STATE) + len(names.CONTROLLER_STATE))
    t, dt = ca.SX.sym("t"), ca.SX.sym("dt")
    gains = ca.SX.sym("gains", len(names.CONTROLLER_PARAMETERS))
    world = ca.SX.sym("world", len(names.PLANT_PARAMETERS))
    plant_state, state = joint[:5], joint[5:]
    sample = trajectory(t)
    if not sampled:
        law = dict(zip(functions.LAW_OUTPUTS,
                       functions.control_law_function(kind)(plant_state[0:3], plant_state[3:5],
                                                            sample, state, gains)))
        following = ca.vertcat(*functions.closed_loop_rk4(kind)(
            plant_state, state, sample, trajectory(t + dt / 2), trajectory(t + dt),
            t, dt, gains, world))
        # The row's law evaluation is the RK4 step's first stage again: merge them.
        return ca.Function("wmr_sample_step", [joint, t, dt, gains, world],
                           [following, _row(t, plant_state, state, sample, law)], _MERGED)
    step = dict(zip(functions.STEP_OUTPUTS,
                    functions.controller_step(kind)(plant_state[0:3], plant_state[3:5],
                                                    sample, state, gains)))
    # Zero-order hold: per_sample plant RK4 steps at t + j dt with the voltage held.
    plant = functions.plant_rk4()
    held = plant_state
    for j in range(per_sample) if per_sample <= _UNROLLED else ():
        held = plant(held, step["voltage"], t + j * dt, dt, world)
    if per_sample > _UNROLLED:
        offsets = ca.DM(np.arange(per_sample, dtype=float)).T
        plant_symbol, voltage_symbol = ca.MX.sym("plant", 5), ca.MX.sym("voltage", 2)
        time_symbol, dt_symbol = ca.MX.sym("t"), ca.MX.sym("dt")
        world_symbol = ca.MX.sym("world", world.numel())
        hold = ca.Function("hold", [plant_symbol, voltage_symbol, time_symbol, dt_symbol,
                                    world_symbol],
                           [plant.mapaccum(per_sample)(plant_symbol, voltage_symbol,
                                                       time_symbol + offsets * dt_symbol,
                                                       dt_symbol, world_symbol)[:, -1]])
        law = ca.Function("law", [joint, t, gains], [
            step["voltage"], step["state_next"], _row(t, plant_state, state, sample, step)])
        inputs = [ca.MX.sym("joint", joint.numel()), ca.MX.sym("t"), ca.MX.sym("dt"),
                  ca.MX.sym("gains", gains.numel()), ca.MX.sym("world", world.numel())]
        voltage, state_next, row = law(inputs[0], inputs[1], inputs[3])
        following = ca.vertcat(hold(inputs[0][:5], voltage, inputs[1], inputs[2], inputs[4]),
                               state_next)
        return ca.Function("wmr_sample_step", inputs, [following, row])
    return ca.Function("wmr_sample_step", [joint, t, dt, gains, world],
                       [ca.vertcat(held, step["state_next"]),
                        _row(t, plant_state, state, sample, step)], _MERGED)


@functools.lru_cache(maxsize=32)
def _compiled(advance: ca.Function):
    return compiled.rollout(advance)


def simulate(config: Config, progress: bool = False) -> Run:
    """Simulate ``config``; rows at every sample t_k, k = 0 .. N, N = duration / period."""
    rows, final = [], None
    for chunk_rows, final in chunks(config, progress):
        rows.append(chunk_rows)
    data = np.vstack(rows)
    return Run(config=config, data=data, final_plant_state=final[:5],
               final_controller_state=final[5:])


def chunks(config: Config, progress: bool = False):
    """The rows of :func:`simulate` in chunks of at most :data:`CHUNK` samples.

    Yields ``(rows, final_joint_state)``; the rows are exactly those
    :func:`simulate` returns (theta_r already continuous across chunks), so a
    caller can write them as they come and stop early.
    """
    period = config.sample_period
    samples = int(round(config.scenario.duration / period)) + 1
    step_dt = config.sim.dt
    per_sample = config.steps_per_sample
    advance = sample_step(config)
    runner = _compiled(advance)
    gains = np.asarray(config.controller_vector(), dtype=float)
    world = np.asarray(config.plant_vector(), dtype=float)
    joint = np.concatenate([np.asarray(config.scenario.q0, float), [0.0, 0.0],
                            config.initial_controller_state()])
    rollouts: dict[int, ca.Function] = {}
    heading = names.CSV_COLUMNS.index("theta_r")
    unwrap = _Unwrap()
    done = 0
    while done < samples:
        count = min(CHUNK, samples - done)
        times = np.arange(done, done + count, dtype=float) * (per_sample * step_dt)
        if runner is not None:
            chunk_rows, final, joint = runner.run(joint, times, step_dt, gains, world)
        else:
            if count not in rollouts:
                rollouts[count] = advance.mapaccum(count)
            states, chunk_rows = rollouts[count](joint, times.reshape(1, -1), step_dt,
                                                 gains, world)
            states = np.asarray(states)
            # Column j is the state after sample j; the last row is at t_N, so the
            # run's final state is the one before the last advance.
            final = states[:, -2] if count > 1 else joint
            joint = states[:, -1]
            chunk_rows = np.asarray(chunk_rows).T
        chunk_rows = np.array(chunk_rows, dtype=float)
        chunk_rows[:, heading] = unwrap(chunk_rows[:, heading])
        done += count
        if progress:
            print(f"\r  simulated {done * period:8.2f} / {config.scenario.duration:g} s",
                  end="" if done < samples else "\n", file=sys.stderr, flush=True)
        yield chunk_rows, final


class _Unwrap:
    """:func:`continuous_heading` over consecutive chunks, the same bits as on the whole."""

    def __init__(self):
        self.last, self.turns = None, 0.0

    def __call__(self, raw: np.ndarray) -> np.ndarray:
        joined = raw if self.last is None else np.concatenate([[self.last], raw])
        steps = np.diff(joined)
        jumps = np.where(steps > np.pi, -2 * np.pi, np.where(steps < -np.pi, 2 * np.pi, 0.0))
        if self.last is None:
            jumps = np.concatenate([[0.0], jumps])
        # Sequential sums continued from the previous chunk (cumsum adds in order).
        totals = np.cumsum(np.concatenate([[self.turns], jumps]))[1:]
        self.last, self.turns = float(raw[-1]), float(totals[-1])
        return raw + totals
