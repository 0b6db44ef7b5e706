"""The hand-written float ASMC step (mcu/bench/handwritten), which the
generated step's instruction count is compared against, must compute the
same thing as the model's wmr_asmc_step; otherwise the comparison is void."""
import ctypes
import subprocess

import numpy as np
import pytest

from model import functions
from model.config import scenario

from test_mcu_toolchain import MCU

SRC = MCU / "bench" / "handwritten" / "asmc_step.c"
FIELDS = [("torque", 2), ("voltage", 2), ("state_next", 4), ("surface", 2),
          ("velocity_error", 2), ("tracking_error", 3), ("saturated", 1)]


class Out(ctypes.Structure):
    _fields_ = [(name, ctypes.c_float * n) for name, n in FIELDS]


@pytest.fixture(scope="module")
def hw_step(tmp_path_factory):
    lib = tmp_path_factory.mktemp("hw") / "libhw.so"
    subprocess.run(["gcc", "-O2", "-shared", "-fPIC", "-Wall", "-Wextra", "-Werror",
                    "-Wdouble-promotion", "-fsingle-precision-constant", "-o", str(lib),
                    str(SRC), "-lm"], check=True)
    fn = ctypes.CDLL(str(lib)).hw_asmc_step
    fn.restype = None

    def call(*vectors):
        arrays = [(ctypes.c_float * len(v))(*v) for v in vectors]
        out = Out()
        fn(*arrays, ctypes.byref(out))
        return {name: np.array(getattr(out, name)[:], dtype=float) for name, _ in FIELDS}
    return call


def random_inputs(rng, config):
    pose = rng.uniform([-6, -6, -4], [6, 6, 4])
    velocity = rng.uniform([-1, -3], [1, 3])
    reference = np.concatenate([pose + rng.uniform(-1, 1, 3), rng.uniform([0, -1], [1.5, 1]),
                                rng.uniform(-0.5, 0.5, 2)])
    state = np.concatenate([rng.uniform(-0.5, 0.5, 2), rng.uniform(0, 60, 2)])
    return pose, velocity, reference, state, np.array(config.controller_vector())


@pytest.mark.parametrize("preset", ["paper", "realistic"])
def test_handwritten_asmc_step_matches_model_step(hw_step, preset):
    config = scenario("eight", controller="asmc", preset=preset).with_values(
        sim={"control_rate": 1000.0})
    model_step = functions.controller_step("asmc")
    rng = np.random.default_rng(7)
    saturated_seen = 0
    for _ in range(300):
        inputs = random_inputs(rng, config)
        want = dict(zip(functions.STEP_OUTPUTS,
                        (np.asarray(v, float).ravel() for v in model_step(*inputs))))
        got = hw_step(*inputs)
        saturated_seen += int(want["saturated"][0])
        assert got["saturated"] == pytest.approx(want["saturated"])
        for name, _ in FIELDS:
            scale = max(1.0, float(np.max(np.abs(want[name]))))
            assert np.max(np.abs(got[name] - want[name])) <= 2e-5 * scale, (name, inputs)
    if preset == "realistic":
        assert saturated_seen > 10  # the voltage limit path was exercised
