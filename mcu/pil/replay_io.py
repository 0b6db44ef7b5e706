"""Host side of the PIL replay: record a closed-loop run's controller
inputs, write them in the layout of replay_format.h, read the firmware's
outputs back. Kept next to the C header it mirrors."""
from __future__ import annotations

import struct
from pathlib import Path

import casadi as ca
import numpy as np

MAGIC = 0x52524D57  # "WMRR"
VERSION = 1
INPUT_FLOATS = 16   # pose 3, velocity 2, reference 7, state 4
OUTPUT_DTYPE = np.dtype([
    ("status", "<i4"), ("instructions", "<u4"),
    ("torque", "<f4", 2), ("voltage", "<f4", 2), ("state_next", "<f4", 4),
    ("surface", "<f4", 2), ("velocity_error", "<f4", 2),
    ("tracking_error", "<f4", 3), ("saturated", "<f4"),
])
HEADER = struct.Struct("<6I")


def record_inputs(config) -> np.ndarray:
    """(N, 16) double controller inputs of the sampled closed loop of config.

    Runs the project's simulation (sim.simulate, firmware-form controller
    step at config.sim.control_rate) and rebuilds each sample's inputs from
    its CSV row: pose and velocity as measured, the reference re-evaluated
    at t_k (the CSV lacks v_r', w_r'), the integral from s = e_c + beta z.
    """
    from wmr_asmc.model import names
    from wmr_asmc.model.reference import build
    from wmr_asmc.sim.simulate import simulate

    run = simulate(config)
    table = run.table
    t = table["t"]
    reference = np.asarray(build(config).map(len(t))(t.reshape(1, -1))).T
    beta = config.sliding.beta
    integral = np.column_stack([(table["s1"] - table["e_v"]) / beta,
                                (table["s2"] - table["e_w"]) / beta])
    pose = np.column_stack([table[n] for n in names.POSE])
    velocity = np.column_stack([table[n] for n in names.VELOCITY])
    gamma = np.column_stack([table["gamma1"], table["gamma2"]])
    return np.hstack([pose, velocity, reference, integral, gamma])


def host_step_outputs(kind: str, inputs: np.ndarray, parameters) -> dict[str, np.ndarray]:
    """The double model step (wmr_<kind>_step) on every row of inputs."""
    from wmr_asmc.model import functions

    step = functions.controller_step(kind).map(len(inputs))
    p = np.tile(np.asarray(parameters, float).reshape(-1, 1), (1, len(inputs)))
    columns = [inputs[:, 0:3].T, inputs[:, 3:5].T, inputs[:, 5:12].T, inputs[:, 12:16].T, p]
    return {name: np.asarray(value).T for name, value in
            zip(functions.STEP_OUTPUTS, step(*[ca.DM(c) for c in columns]))}


def write_inputs(path: Path, parameters, inputs: np.ndarray) -> None:
    inputs = np.ascontiguousarray(inputs, dtype="<f4")
    assert inputs.ndim == 2 and inputs.shape[1] == INPUT_FLOATS
    parameters = np.asarray(parameters, dtype="<f4")
    with open(path, "wb") as f:
        f.write(HEADER.pack(MAGIC, VERSION, len(parameters), len(inputs), INPUT_FLOATS, 0))
        f.write(parameters.tobytes())
        f.write(inputs.tobytes())


def read_outputs(path: Path) -> np.ndarray:
    return np.fromfile(path, dtype=OUTPUT_DTYPE)
