"""The hand-written float ASMC step (mcu/bench/handwritten), which the
generated step's instruction count is compared against, must compute the
same thing as the model's wmr_asmc_step, under every adaptive law; otherwise
the comparison is void."""
import ctypes
import subprocess

import numpy as np
import pytest

from wmr_asmc.model import limits
from wmr_asmc.model import names
from wmr_asmc.model.config import scenario
from wmr_asmc.model.table import ADAPTIVE_LAWS

from helpers.handwritten import (FIELDS, changed_samples, law_config, model_outputs, random_inputs,
                                 state_tolerance)
from helpers.mcu import MCU

from wmr_asmc.mcu.pil import replay_io

SRC = MCU / "bench" / "handwritten" / "asmc_step.c"
GENERATED = MCU.parent / "generated" / "float"
TOLERANCE = 2e-5  # float against the double model, relative to max(1, |output|)


class Out(ctypes.Structure):
    _fields_ = [(name, ctypes.c_float * n) for name, n in FIELDS]


@pytest.fixture(scope="module")
def hw_step(tmp_path_factory):
    lib = tmp_path_factory.mktemp("hw") / "libhw.so"
    subprocess.run(["gcc", "-O2", "-shared", "-fPIC", "-Wall", "-Wextra", "-Werror",
                    "-Wdouble-promotion", "-fsingle-precision-constant",
                    f"-I{GENERATED.parent}", "-o", str(lib), str(SRC), "-lm"], check=True)
    fn = ctypes.CDLL(str(lib)).hw_asmc_step
    fn.restype = None

    def call(*vectors):
        arrays = [(ctypes.c_float * len(v))(*v) for v in vectors]
        out = Out()
        fn(*arrays, ctypes.byref(out))
        return {name: np.array(getattr(out, name)[:], dtype=float) for name, _ in FIELDS}
    return call


@pytest.mark.parametrize("law", ADAPTIVE_LAWS)
@pytest.mark.parametrize("preset", ["paper", "realistic"])
def test_handwritten_asmc_step_matches_model_step(hw_step, preset, law):
    config = law_config(preset, law)
    rng = np.random.default_rng(7)
    saturated_seen = 0
    samples = []
    for _ in range(300):
        inputs = random_inputs(rng, config)
        want = model_outputs(inputs)
        got = hw_step(*inputs)
        saturated_seen += int(want["saturated"][0])
        assert got["saturated"] == pytest.approx(want["saturated"])
        for name, _ in FIELDS:
            scale = max(1.0, float(np.max(np.abs(want[name]))))
            allowed = (state_tolerance(inputs, want, TOLERANCE) if name == "state_next"
                       else TOLERANCE * scale)
            assert np.max(np.abs(got[name] - want[name])) <= allowed, (name, inputs)
        samples.append((inputs, want))
    if preset == "realistic":
        assert saturated_seen > 10  # the voltage limit path was exercised
    # The law moved the next state far beyond the tolerance on many samples (on
    # the realistic preset most samples saturate and anti-windup freezes the law).
    if law != "paper" and (preset == "paper" or law == "projection"):
        assert changed_samples(samples, preset, law, 1e-3) >= 30


# ---- the hand-written guarded step (the like-for-like yardstick) ----------
# Its guard must take the typed API's decisions (wmr_asmc_controller_step,
# generated/float), or "typed / hand-written guarded" compares unlike work.

GUARDED_SRC = [SRC, MCU / "bench" / "handwritten" / "asmc_guarded.c"] + [
    GENERATED / f"{name}.c" for name in ("wmr_asmc_controller", "wmr_controller")]
# Both steps on each row (16 inputs, its own WMR_NP_CONTROLLER parameters); per step: status,
# then torque 2, voltage 2, surface 2, velocity_error 2, tracking_error 3,
# saturated, the state after the call 4.
HARNESS = r"""
#include <string.h>
#include "wmr_asmc_controller.h"
#include "asmc_guarded.h"

enum { ROW = 16, NP = WMR_NP_CONTROLLER, OUT = 17 };

static void pack(float *o, int status, const float *t, const float *v, const float *s,
                 const float *e, const float *q, int saturated, const float *state)
{
    o[0] = (float)status;
    memcpy(o + 1, t, 8); memcpy(o + 3, v, 8); memcpy(o + 5, s, 8); memcpy(o + 7, e, 8);
    memcpy(o + 9, q, 12); o[12] = (float)saturated; memcpy(o + 13, state, 16);
}

int both_steps(int n, const float *rows, const float *parameters, const float *valid_parameters,
               float *typed, float *guarded)
{
    for (int k = 0; k < n; ++k) {
        const float *in = rows + k * ROW, *p = parameters + k * NP;
        wmr_asmc_controller c;
        const float gamma0[2] = {1.0f, 1.0f};
        if (wmr_asmc_controller_init(&c, valid_parameters, gamma0) != 0) return -1;
        /* Public fields: a corrupted parameter copy must be caught every step. */
        memcpy(c.parameters, p, sizeof c.parameters);
        c.integral_v = in[12]; c.integral_w = in[13]; c.gamma_1 = in[14]; c.gamma_2 = in[15];
        wmr_controller_output o;
        memset(&o, 0x5a, sizeof o); /* a fault must overwrite it with zeros */
        const int s = wmr_asmc_controller_step(&c, in, in + 3, in + 5, &o);
        const float after[4] = {c.integral_v, c.integral_w, c.gamma_1, c.gamma_2};
        pack(typed + k * OUT, s, o.torque, o.voltage, o.surface, o.velocity_error,
             o.tracking_error, o.saturated, after);

        float state[4];
        memcpy(state, in + 12, sizeof state);
        hw_guarded_out_t h;
        memset(&h, 0x5a, sizeof h);
        const int g = hw_asmc_guarded_step(state, in, in + 3, in + 5, p, &h);
        pack(guarded + k * OUT, g, h.torque_nm, h.voltage_v, h.surface, h.velocity_error,
             h.tracking_error, h.saturated, state);
    }
    return 0;
}
"""


@pytest.fixture(scope="module")
def both_steps(tmp_path_factory):
    folder = tmp_path_factory.mktemp("guarded")
    (folder / "harness.c").write_text(HARNESS)
    lib = folder / "libguarded.so"
    subprocess.run(["gcc", "-O2", "-shared", "-fPIC", "-std=c11", "-Wall", "-Wextra", "-Werror",
                    "-Wdouble-promotion", "-fsingle-precision-constant",
                    f"-I{GENERATED}", f"-I{GENERATED.parent}", f"-I{MCU / 'bench' / 'handwritten'}",
                    "-o", str(lib),
                    str(folder / "harness.c"), *map(str, GUARDED_SRC), "-lm"], check=True)
    fn = ctypes.CDLL(str(lib)).both_steps
    pointer = np.ctypeslib.ndpointer(np.float32, flags="C_CONTIGUOUS")
    fn.argtypes = [ctypes.c_int, pointer, pointer, pointer, pointer, pointer]

    def call(rows, parameters, valid_parameters):
        rows = np.ascontiguousarray(rows, np.float32)
        parameters = np.ascontiguousarray(
            np.broadcast_to(parameters, (len(rows), len(names.CONTROLLER_PARAMETERS))), np.float32)
        typed = np.zeros((len(rows), 17), np.float32)
        guarded = np.zeros_like(typed)
        assert fn(len(rows), rows, parameters, np.ascontiguousarray(valid_parameters, np.float32),
                  typed, guarded) == 0
        return typed, guarded
    return call


def assert_same_decisions(typed, guarded, rows):
    """Same input verdicts exactly; returns the rows the typed API refused.

    BAD_OUTPUT comes from the arithmetic, not the guard: at a subnormal
    divisor the two formulations of the law may overflow float on different
    samples. A BAD_OUTPUT against OK is accepted only if the side that said OK
    returned finite outputs (nothing non-finite left either step)."""
    differ = np.flatnonzero(typed[:, 0] != guarded[:, 0])
    for k in differ:
        pair = {int(typed[k, 0]), int(guarded[k, 0])}
        assert pair == {limits.Status.OK, limits.Status.BAD_OUTPUT}, (k, typed[k, 0], guarded[k, 0])
        ok_side = typed if typed[k, 0] == limits.Status.OK else guarded
        assert np.all(np.isfinite(ok_side[k])), k
    fault = typed[:, 0] != 0
    for result in (typed, guarded):
        refused = result[:, 0] != 0
        assert not result[refused, 1:13].any()                               # all-zero output
        assert np.array_equal(result[refused, 13:17].view(np.uint32),       # state untouched,
                              rows[refused, 12:16].view(np.uint32))         # bit for bit
    return fault, differ


def assert_same_numbers(typed, guarded, rows):
    """A replay: every sample good for both, and the same outputs; the new
    Gamma_hat (columns 15, 16) by its increment over the recorded one, which
    is what the adaptive law decides and is far smaller than Gamma_hat."""
    fault, differ = assert_same_decisions(typed, guarded, rows)
    assert not fault.any() and not differ.size
    for columns in (slice(1, 13), slice(13, 17)):
        scale = max(1.0, float(np.abs(typed[:, columns]).max()))
        assert np.abs(guarded[:, columns] - typed[:, columns]).max() <= 1e-4 * scale
    increment = typed[:, 15:17] - rows[:, 14:16], guarded[:, 15:17] - rows[:, 14:16]
    gamma = max(1.0, float(np.abs(rows[:, 14:16]).max()))
    assert np.abs(increment[1] - increment[0]).max() <= 1e-6 * gamma  # ~16 float roundings


def injected_rows(row, parameters):
    """One recorded sample with single elements set to NaN, +-Inf, to each
    side of every limit of model/limits.py, and to -0.0; plus two faults in
    one sample and a wheel radius so small that v / r would overflow float
    (below the radius floor: both guards refuse it)."""
    base = np.concatenate([row, parameters]).astype(np.float32)
    bounds = [bound for name in limits.INPUT_NAMES for bound in limits.INPUT_LIMITS[name]]
    assert len(bounds) == len(base) == 16 + len(names.CONTROLLER_PARAMETERS)
    cases = []
    for index, (low, high, _) in enumerate(bounds):
        values = [np.nan, -np.nan, np.inf, -np.inf, high, low, -0.0, 0.0,
                  np.nextafter(np.float32(high), np.float32(np.inf)),
                  np.nextafter(np.float32(low), np.float32(-np.inf)),
                  np.nextafter(np.float32(low), np.float32(np.inf))]
        for value in values:
            case = base.copy()
            case[index] = value
            cases.append(case)
    both = base.copy()
    both[0], both[30] = 2e6, np.nan  # out of range and NaN: NaN decides
    cases.append(both)
    overflow = base.copy()           # v / r would overflow float: below the floor
    offsets = np.cumsum([0] + [len(limits.INPUT_VECTORS[n]) for n in limits.INPUT_NAMES])
    start = dict(zip(limits.INPUT_NAMES, offsets))
    overflow[start["velocity"] + names.VELOCITY.index("v")] = 1e3
    overflow[start["parameters"] + names.CONTROLLER_PARAMETERS.index("wheel_radius")] = 1e-37
    cases.append(overflow)
    cases = np.array(cases, np.float32)
    return cases[:, :16], cases[:, 16:]


@pytest.mark.parametrize("preset", ["paper", "realistic"])
def test_handwritten_guarded_step_takes_the_typed_api_decisions(both_steps, preset):
    config = scenario("eight", controller="asmc", preset=preset).with_values(
        sim={"control_rate": 1000.0})
    parameters = np.array(config.controller_vector(), np.float32)
    rows = replay_io.record_inputs(config).astype(np.float32)
    assert len(rows) >= 10_000
    typed, guarded = both_steps(rows, parameters, parameters)
    assert_same_numbers(typed, guarded, rows)

    # The same samples under every robust adaptive law: the hand-written law
    # must move Gamma_hat as the generated one does.
    for law in ADAPTIVE_LAWS[1:]:
        law_parameters = np.array(law_config(preset, law).controller_vector(), np.float32)
        assert law_parameters[-4:].any(), law
        law_typed, law_guarded = both_steps(rows, law_parameters, law_parameters)
        assert_same_numbers(law_typed, law_guarded, rows)
        # Samples where the law changed the new Gamma_hat (the dead zone only
        # shows while the paper's law would grow it by more than a rounding).
        moved = np.abs(law_typed[:, 15:17] - typed[:, 15:17]).max(axis=1) > 1e-5
        assert moved.sum() >= 10, (law, moved.sum())

    rows, injected = injected_rows(rows[len(rows) // 2], parameters)
    typed, guarded = both_steps(rows, injected, parameters)
    _, differ = assert_same_decisions(typed, guarded, rows)
    assert typed[-1, 0] == guarded[-1, 0] == limits.Status.OUT_OF_RANGE  # the tiny radius
    # Every divisor has a floor, so no accepted sample overflows (EVA's proof):
    # the two guards agree on every sample and no step reports BAD_OUTPUT.
    assert not len(differ)
    for result in (typed, guarded):
        seen = set(result[:, 0].astype(int))
        assert seen == {int(s) for s in limits.Status} - {limits.Status.BAD_OUTPUT}, seen
