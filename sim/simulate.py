"""Closed-loop rollouts evaluated by CasADi as a whole (no per-step Python).

Two modes (spec section 8, ``sim.control_rate``):

* continuous (``control_rate = 0``): the controller states are integrated with
  the plant, one RK4 step of the joint ODE per ``dt``
  (:func:`model.functions.closed_loop_rk4`);
* sampled: at each controller sample the firmware step
  (:func:`model.functions.controller_step`) gives the voltages, which are held
  (zero-order hold) over ``steps_per_sample`` plant RK4 steps, and advances
  the controller state by one step, exactly as firmware runs it.

A run is a ``mapaccum`` of one step over the samples, evaluated in chunks so
long runs can show progress.  Times are ``t_k = k * dt`` (and
``t_k + j * dt`` inside a sample), which the C simulator reproduces.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass

import casadi as ca
import numpy as np

from model import functions, names, reference
from model.parameters import Config

__all__ = ["Run", "simulate", "sample_step", "CHUNK"]

#: Samples per CasADi evaluation; progress is reported between chunks.
CHUNK = 10000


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


def _row(t, plant_state, controller_state, reference_sample, law) -> ca.SX:
    """One CSV row (spec section 8 order) from the law's outputs."""
    return ca.vertcat(t, plant_state, reference_sample[0:5], law["tracking_error"],
                      law["velocity_error"], law["surface"], controller_state[2:4],
                      law["torque"], law["voltage"])


def sample_step(config: Config) -> ca.Function:
    """``advance(joint_state, t) -> (joint_state_next, row)`` for one sample.

    ``joint_state`` is the plant state then the controller state (9).
    """
    kind = config.scenario.controller
    trajectory = reference.build(config)
    dt = config.sim.dt
    gains = ca.DM(config.controller_vector())
    world = ca.DM(config.plant_vector())
    joint = ca.SX.sym("joint", len(names.PLANT_STATE) + len(names.CONTROLLER_STATE))
    t = ca.SX.sym("t")
    plant_state, state = joint[:5], joint[5:]
    sample = trajectory(t)
    if config.sim.control_rate <= 0:
        law = dict(zip(functions.LAW_OUTPUTS,
                       functions.control_law_function(kind)(plant_state[0:3], plant_state[3:5],
                                                            sample, state, gains)))
        following = ca.vertcat(*functions.closed_loop_rk4(kind)(
            plant_state, state, sample, trajectory(t + dt / 2), trajectory(t + dt),
            t, dt, gains, world))
        return ca.Function("advance", [joint, t], [following, _row(t, plant_state, state,
                                                                  sample, law)])
    step = dict(zip(functions.STEP_OUTPUTS,
                    functions.controller_step(kind)(plant_state[0:3], plant_state[3:5],
                                                    sample, state, gains)))
    per_sample = config.steps_per_sample
    held = functions.plant_rk4().mapaccum(per_sample)
    offsets = ca.DM(np.arange(per_sample, dtype=float)).T * dt
    plant_symbol = ca.MX.sym("plant", 5)
    voltage_symbol, time_symbol = ca.MX.sym("voltage", 2), ca.MX.sym("t")
    trajectory_of_plant = held(plant_symbol, voltage_symbol,
                               time_symbol + offsets, dt, world)[:, -1]
    hold = ca.Function("hold", [plant_symbol, voltage_symbol, time_symbol],
                       [trajectory_of_plant])
    law_function = ca.Function("law", [joint, t], [
        step["voltage"], step["state_next"], _row(t, plant_state, state, sample, step)])
    joint_mx, t_mx = ca.MX.sym("joint", joint.numel()), ca.MX.sym("t")
    voltage, state_next, row = law_function(joint_mx, t_mx)
    following = ca.vertcat(hold(joint_mx[:5], voltage, t_mx), state_next)
    return ca.Function("advance", [joint_mx, t_mx], [following, row])


def simulate(config: Config, progress: bool = False) -> Run:
    """Simulate ``config``; rows at every sample t_k, k = 0 .. N, N = duration / period."""
    period = config.sample_period
    samples = int(round(config.scenario.duration / period)) + 1
    step_dt = config.sim.dt
    per_sample = config.steps_per_sample
    advance = sample_step(config)
    joint = np.concatenate([np.asarray(config.scenario.q0, float), [0.0, 0.0],
                            config.initial_controller_state()])
    rows = []
    rollouts: dict[int, ca.Function] = {}
    done = 0
    while done < samples:
        count = min(CHUNK, samples - done)
        if count not in rollouts:
            rollouts[count] = advance.mapaccum(count)
        times = np.arange(done, done + count, dtype=float) * (per_sample * step_dt)
        states, chunk_rows = rollouts[count](joint, times.reshape(1, -1))
        states = np.asarray(states)
        # Column j is the state after sample j; the last row is at t_N, so the
        # run's final state is the one before the last advance.
        final = states[:, -2] if count > 1 else joint
        joint = states[:, -1]
        rows.append(np.asarray(chunk_rows).T)
        done += count
        if progress:
            print(f"\r  simulated {done * period:8.2f} / {config.scenario.duration:g} s",
                  end="" if done < samples else "\n", file=sys.stderr, flush=True)
    data = np.vstack(rows)
    return Run(config=config, data=data, final_plant_state=final[:5],
               final_controller_state=final[5:])
