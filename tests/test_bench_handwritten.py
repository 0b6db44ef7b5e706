"""The hand-written ASMC step of the host bench (bench/handwritten), which
bench/codegen_step_instructions.py counts the generated step's instructions
against, must compute what the model's wmr_asmc_step computes, in double and
in float and under every adaptive law; otherwise the ratio compares unlike work."""
import ctypes
import subprocess

import numpy as np
import pytest

from wmr_asmc.codegen import compile as build
from wmr_asmc.model.table import ADAPTIVE_LAWS

from helpers.handwritten import (FIELDS, changed_samples, law_config, model_outputs, random_inputs,
                                 state_tolerance)

HANDWRITTEN = build.GENERATED.parent / "bench" / "handwritten"
#: Relative to max(1, |output|): double against double (other operation
#: orders), float against double.
TOLERANCE = {"double": 1e-10, "float": 2e-5}
CTYPE = {"double": ctypes.c_double, "float": ctypes.c_float}


@pytest.fixture(scope="module", params=["double", "float"])
def handwritten_step(request, tmp_path_factory):
    precision = request.param
    lib = tmp_path_factory.mktemp(f"bench_{precision}") / "libhandwritten.so"
    command = ["gcc", *build.STRICT, "-O2", "-shared", "-fPIC", f"-DWMR_REAL={precision}",
               f"-DWMR_HANDWRITTEN_FLOAT={1 if precision == 'float' else 0}",
               f"-I{build.GENERATED}", "-o", str(lib), str(HANDWRITTEN / "asmc_step.c"), "-lm"]
    if precision == "float":
        command.insert(1, "-Wdouble-promotion")
    subprocess.run(command, check=True)
    function = ctypes.CDLL(str(lib)).handwritten_asmc_step
    function.restype = ctypes.c_int
    real = CTYPE[precision]

    def call(*vectors):
        arrays = [(real * len(v))(*v) for v in vectors]
        outputs = {name: (real * n)() for name, n in FIELDS[:-1]}
        saturated = real()
        assert function(*arrays, *outputs.values(), ctypes.byref(saturated)) == 0
        got = {name: np.array(value[:], dtype=float) for name, value in outputs.items()}
        got["saturated"] = np.array([saturated.value])
        return got
    return precision, call


@pytest.mark.parametrize("law", ADAPTIVE_LAWS)
@pytest.mark.parametrize("preset", ["paper", "realistic"])
def test_bench_handwritten_step_matches_model_step(handwritten_step, preset, law):
    precision, step = handwritten_step
    tolerance = TOLERANCE[precision]
    config = law_config(preset, law)
    rng = np.random.default_rng(11)
    samples = []
    for _ in range(200):
        inputs = random_inputs(rng, config)
        if precision == "float":  # the model at the inputs the float step sees
            inputs = tuple(np.float32(v).astype(float) for v in inputs)
        want = model_outputs(inputs)
        got = step(*inputs)
        assert got["saturated"] == pytest.approx(want["saturated"])
        for name, _ in FIELDS:
            scale = max(1.0, float(np.max(np.abs(want[name]))))
            allowed = (state_tolerance(inputs, want, tolerance) if name == "state_next"
                       else tolerance * scale)
            assert np.max(np.abs(got[name] - want[name])) <= allowed, (precision, name, inputs)
        samples.append((inputs, want))
    # The law moved the next state far beyond the tolerance on many samples (on
    # the realistic preset most samples saturate and anti-windup freezes the law).
    if law != "paper" and (preset == "paper" or law == "projection"):
        assert changed_samples(samples, preset, law, 1e-3) >= 20
