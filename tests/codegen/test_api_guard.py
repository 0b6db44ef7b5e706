"""Hardening of the typed C API: NaN, Inf and huge values in every input element.

The C harness fuzz/api_harness.c runs one init + step of the generated typed
API per line; its answers are compared with the Python guard sim/safe_step.py
(an independent implementation of the same fault semantics) on the same inputs.
"""

from __future__ import annotations

import concurrent.futures
import shutil
import struct
import subprocess
from pathlib import Path

import numpy as np
import pytest

from wmr_asmc.codegen import compile as compile_c
from wmr_asmc.model import kinds, names
from wmr_asmc.sim.safe_step import INPUT_LIMITS, INPUT_NAMES, SafeStep, Status

from helpers.controller_api import nominal_inputs
from helpers.records import split_fields

REPOSITORY = Path(__file__).resolve().parents[2]
GENERATED = REPOSITORY / "generated"
HARNESS = REPOSITORY / "fuzz" / "api_harness.c"
#: Every kind, by its row of the C kinds table the harness picks it through.
KINDS = {name: kinds.index(name) for name in kinds.NAMES}
SIZES = {"pose": 3, "velocity": 2, "reference": 7, "state": 4,
         "parameters": len(names.CONTROLLER_PARAMETERS)}
ELEMENTS = {"pose": names.POSE, "velocity": names.VELOCITY, "reference": names.REFERENCE,
            "state": names.CONTROLLER_STATE, "parameters": names.CONTROLLER_PARAMETERS}
#: Huge but finite in each precision (1e300 is +Inf once it is a float).
HUGE = {"double": 1e300, "float": 1e30}


def build(precision: str, out: Path, sanitize: bool = False) -> Path:
    binary = out / f"harness_{precision}{'_san' if sanitize else ''}"
    return compile_c.compile_program(HARNESS, compile_c.every_source(precision), binary,
                                     precision, sanitize=sanitize,
                                     compiler="clang" if sanitize else "gcc")


@pytest.fixture(scope="module")
def harnesses(tmp_path_factory):
    out = tmp_path_factory.mktemp("c_api")
    builds = {"double": ("double", False), "float": ("float", False),
              "double_san": ("double", True)}
    # The three compilers run side by side (each a separate process).
    with concurrent.futures.ThreadPoolExecutor(max_workers=len(builds)) as pool:
        futures = {name: pool.submit(build, precision, out, sanitize=sanitize)
                   for name, (precision, sanitize) in builds.items()}
        return {name: future.result() for name, future in futures.items()}


def line(kind: str, inputs: dict, init_parameters=None, init_gamma=(3.0, 4.0)) -> str:
    init_parameters = nominal_inputs()["parameters"] if init_parameters is None else init_parameters
    values = [*init_parameters, *init_gamma, *inputs["pose"], *inputs["velocity"],
              *inputs["reference"], *inputs["state"], *inputs["parameters"]]
    return " ".join([str(KINDS[kind])] + [float(v).hex() if np.isfinite(v) else repr(float(v))
                                          for v in values])


def run(binary: Path, lines: list[str]) -> list[dict]:
    done = subprocess.run([str(binary)], input="\n".join(lines) + "\n", capture_output=True,
                          text=True, check=True)
    assert done.stderr == ""
    parsed = []
    for text in done.stdout.splitlines():
        init_status, status, *rest = text.split()
        reals = np.array([float.fromhex(w) if "x" in w else float(w) for w in rest])
        fields, (unchanged,) = split_fields(reals)
        parsed.append({
            "init_status": int(init_status), "status": int(status),
            **{name: value for name, value in fields.items() if name != "state"},
            "saturated": int(fields["saturated"]), "state_after": fields["state"],
            "state_unchanged": int(unchanged),
        })
    assert len(parsed) == len(lines)
    return parsed


def poisoned_cases(huge: float):
    """Every (kind, input, element, value) with one bad element and the rest nominal."""
    cases = []
    for kind in KINDS:
        for label in INPUT_NAMES:
            for index in range(SIZES[label]):
                for bad in (np.nan, np.inf, -np.inf, huge, -huge):
                    inputs = {k: v.copy() for k, v in nominal_inputs().items()}
                    inputs[label][index] = bad
                    cases.append((kind, label, index, bad, inputs))
    return cases


@pytest.mark.parametrize("precision", ["double", "float"])
def test_hardening_c_api_every_input_element_faults_like_python(harnesses, precision):
    cases = poisoned_cases(HUGE[precision])
    results = run(harnesses[precision], [line(kind, inputs) for kind, _, _, _, inputs in cases])
    steps = {kind: SafeStep(kind) for kind in KINDS}
    for (kind, label, index, bad, inputs), c in zip(cases, results):
        where = (precision, kind, label, ELEMENTS[label][index], bad)
        python = steps[kind](*(inputs[n] for n in INPUT_NAMES))
        assert c["init_status"] == Status.OK, where
        assert c["status"] == python.status != Status.OK, where
        for name in ("torque", "voltage", "surface", "velocity_error", "tracking_error"):
            assert np.array_equal(c[name], np.zeros_like(c[name])), (where, name)
        assert c["saturated"] == 0, where
        assert c["state_unchanged"] == 1, where


@pytest.mark.parametrize("precision", ["double", "float"])
def test_hardening_c_api_bad_init_parameters_refuse_every_step(harnesses, precision):
    lines, expected = [], []
    for kind in KINDS:
        for index, name in enumerate(names.CONTROLLER_PARAMETERS):
            for bad in (np.nan, np.inf, -HUGE[precision], -1.0):
                parameters = nominal_inputs()["parameters"].copy()
                parameters[index] = bad
                lines.append(line(kind, nominal_inputs(), init_parameters=parameters))
                expected.append((kind, name, bad))
        if kinds.kind(kind).takes_initial_gamma:   # Gamma_hat(0) is an init argument
            for bad in (np.nan, -np.inf, HUGE[precision]):
                lines.append(line(kind, nominal_inputs(), init_gamma=(bad, 1.0)))
                expected.append((kind, "gamma0", bad))
    for where, c in zip(expected, run(harnesses[precision], lines)):
        assert c["init_status"] in (Status.NOT_FINITE, Status.OUT_OF_RANGE), where
        assert c["status"] == 4, where                   # WMR_STATUS_BAD_ARGUMENT
        assert np.array_equal(c["voltage"], [0.0, 0.0]), where
        assert np.array_equal(c["torque"], [0.0, 0.0]), where


@pytest.mark.parametrize("precision", ["double", "float"])
def test_hardening_c_api_valid_step_matches_python(harnesses, precision):
    tolerance = {"double": 1e-12, "float": 1e-5}[precision]
    rng = np.random.default_rng(5)
    cases = []
    for kind in KINDS:
        for _ in range(20):
            inputs = nominal_inputs()
            inputs["pose"] = inputs["pose"] + rng.normal(0, 0.3, 3)
            inputs["velocity"] = rng.normal(0, 0.3, 2)
            inputs["state"] = np.array([*rng.normal(0, 0.05, 2), *rng.uniform(0, 20, 2)])
            cases.append((kind, inputs))
    steps = {kind: SafeStep(kind) for kind in KINDS}
    for (kind, inputs), c in zip(cases, run(harnesses[precision],
                                            [line(k, i) for k, i in cases])):
        python = steps[kind](*(inputs[n] for n in INPUT_NAMES))
        assert c["status"] == python.status == Status.OK
        for name in ("torque", "voltage", "surface", "velocity_error", "tracking_error"):
            scale = max(1.0, np.abs(python.outputs[name]).max())
            assert np.abs(c[name] - python.outputs[name]).max() <= tolerance * scale, name
        scale = max(1.0, np.abs(python.next_state).max())
        assert np.abs(c["state_after"] - python.next_state).max() <= tolerance * scale


def just_outside(low: float, high: float, low_open: bool, precision: str) -> list[float]:
    """The nearest values of the build's type outside [low, high] (or (low, high])."""
    real = np.float32 if precision == "float" else np.float64
    above = real(high)
    if above <= high:
        above = np.nextafter(above, real(np.inf))
    below = real(low)
    if below > low or (below == low and not low_open):
        below = np.nextafter(below, real(-np.inf))
    return [float(above), float(below)]


def index_rotation_collision(parameters: np.ndarray, precision: str) -> np.ndarray:
    """The copy with voltage_limit = NaN (the NaN strtod reads) and anti_windup
    changed, inside its limits, so that a checksum of every parameter's bits
    rotated by its index (in each 32-bit word) stays as it was: a copy which
    that checksum alone would let run with no voltage limit."""
    form, width, nan_bits = {"float": ("<f", 32, 0x7FC00000),
                             "double": ("<d", 64, 0x7FF8000000000000)}[precision]

    def bits(value: float) -> int:
        return int.from_bytes(struct.pack(form, value), "little")

    def rotate(pattern: int, count: int) -> int:
        words = [(pattern >> shift) & 0xFFFFFFFF for shift in range(0, width, 32)]
        return sum((((w << count) | (w >> (32 - count))) & 0xFFFFFFFF) << (32 * i)
                   for i, w in enumerate(words))

    limit = names.CONTROLLER_PARAMETERS.index("voltage_limit")
    switch = names.CONTROLLER_PARAMETERS.index("anti_windup")
    wanted = (rotate(bits(parameters[limit]), limit) + rotate(bits(parameters[switch]), switch)
              - rotate(nan_bits, limit)) % (1 << width)
    pattern = rotate(wanted, 32 - switch)
    assert rotate(pattern, switch) == wanted
    changed = parameters.copy()
    changed[limit] = np.nan
    changed[switch] = struct.unpack(form, pattern.to_bytes(width // 8, "little"))[0]
    return changed


@pytest.mark.parametrize("precision", ["double", "float"])
def test_hardening_c_api_changed_parameter_copy_is_classified_again(harnesses, precision):
    """A step trusts the parameter copy init validated only as far as its
    guard allows: every exchange of two elements, and each element set just
    outside its limits or to NaN after init, must be classified as the Python
    guard classifies the new copy, with the safe output on a fault."""
    base = nominal_inputs()["parameters"]
    cases = []
    for kind in KINDS:
        for first in range(len(base)):
            for second in range(first + 1, len(base)):
                if base[first] != base[second]:
                    inputs = nominal_inputs()
                    inputs["parameters"][[first, second]] = base[[second, first]]
                    cases.append((kind, inputs))
            for bad in [*just_outside(*INPUT_LIMITS["parameters"][first], precision), np.nan]:
                inputs = nominal_inputs()
                inputs["parameters"][first] = bad
                cases.append((kind, inputs))
    steps = {kind: SafeStep(kind) for kind in KINDS}
    statuses = set()
    for (kind, inputs), c in zip(cases, run(harnesses[precision],
                                            [line(k, i) for k, i in cases])):
        python = steps[kind](*(inputs[n] for n in INPUT_NAMES))
        assert c["init_status"] == Status.OK
        assert c["status"] == python.status, (kind, inputs["parameters"])
        if python.status != Status.OK:
            assert np.array_equal(c["voltage"], [0.0, 0.0]) and c["state_unchanged"] == 1
        statuses.add(int(python.status))
    assert {Status.OK, Status.OUT_OF_RANGE, Status.NOT_FINITE} <= statuses


@pytest.mark.parametrize("precision", ["double", "float"])
def test_hardening_c_api_checksum_collision_cannot_lift_the_voltage_limit(harnesses, precision):
    """NaN V_max with a compensating in-range anti_windup leaves an
    index-rotation checksum of the whole copy unchanged; the step must still
    refuse it (the safety bounds are range-tested every sample)."""
    inputs = nominal_inputs()
    inputs["parameters"] = index_rotation_collision(inputs["parameters"], precision)
    switch = names.CONTROLLER_PARAMETERS.index("anti_windup")
    assert INPUT_LIMITS["parameters"][switch][0] <= inputs["parameters"][switch] \
        <= INPUT_LIMITS["parameters"][switch][1]
    for kind in KINDS:
        (c,) = run(harnesses[precision], [line(kind, inputs)])
        assert c["init_status"] == Status.OK
        assert c["status"] == Status.NOT_FINITE, kind
        assert np.array_equal(c["voltage"], [0.0, 0.0]) and c["state_unchanged"] == 1


def test_hardening_c_api_sanitized_build_agrees_and_stays_clean(harnesses):
    assert shutil.which("clang")
    cases = poisoned_cases(HUGE["double"])[::7] + [(kind, "", 0, 0.0, nominal_inputs())
                                                   for kind in KINDS]
    lines = [line(kind, inputs) for kind, _, _, _, inputs in cases]
    # run() asserts an empty stderr: ASan/UBSan would print there and exit non-zero.
    assert run(harnesses["double_san"], lines).__len__() == len(lines)
    plain = subprocess.run([str(harnesses["double"])], input="\n".join(lines) + "\n",
                           capture_output=True, text=True, check=True).stdout
    sanitized = subprocess.run([str(harnesses["double_san"])], input="\n".join(lines) + "\n",
                               capture_output=True, text=True, check=True).stdout
    assert plain == sanitized


@pytest.mark.parametrize("kind", [-1, len(kinds.NAMES), 0.5, "nan"])
def test_hardening_c_api_harness_refuses_a_kind_outside_the_table(harnesses, kind):
    text = line("smc", nominal_inputs()).split(" ", 1)[1]
    done = subprocess.run([str(harnesses["double"])], input=f"{kind} {text}\n",
                          capture_output=True, text=True)
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.startswith("api_harness: kind ") and "wmr_kinds" in done.stderr


def boundary_values(low: float, high: float, precision: str) -> list[float]:
    """Each limit, its nearest neighbours in the build's precision, signed zeros,
    the smallest subnormals and both NaN signs: where a bit-pattern test could
    disagree with a float comparison."""
    real = np.float32 if precision == "float" else np.float64
    values = []
    for limit in (low, high):
        limit = real(limit)
        values += [limit, np.nextafter(limit, real(-np.inf)), np.nextafter(limit, real(np.inf))]
    tiny = np.nextafter(real(0), real(1))
    values += [real(0.0), real(-0.0), tiny, -tiny, real(np.nan), -real(np.nan)]
    return [float(v) for v in values]


def real_text(value: float) -> str:
    if np.isnan(value):
        return "-nan" if np.signbit(value) else "nan"
    return float(value).hex() if np.isfinite(value) else repr(float(value))


@pytest.mark.parametrize("precision", ["double", "float"])
def test_hardening_c_api_limits_are_exact_at_every_boundary(harnesses, precision):
    # The step's fast guard compares bit patterns; Python compares floats.
    cases = []
    for kind in KINDS:
        for label in INPUT_NAMES:
            for index, (low, high, _) in enumerate(INPUT_LIMITS[label]):
                for value in boundary_values(low, high, precision):
                    inputs = {k: v.copy() for k, v in nominal_inputs().items()}
                    inputs[label][index] = value
                    cases.append((kind, label, index, value, inputs))
    # As line() writes them, but keeping the sign of a NaN.
    init = [*nominal_inputs()["parameters"], 3.0, 4.0]
    lines = [" ".join([str(KINDS[kind]), *map(real_text, init),
                       *(real_text(v) for n in INPUT_NAMES for v in inputs[n])])
             for kind, _, _, _, inputs in cases]
    steps = {kind: SafeStep(kind) for kind in KINDS}
    seen = set()
    for (kind, label, index, value, inputs), c in zip(cases, run(harnesses[precision], lines)):
        where = (precision, kind, label, ELEMENTS[label][index], value)
        python = steps[kind](*(inputs[n] for n in INPUT_NAMES))
        if precision == "float" and python.status in (Status.OK, Status.BAD_OUTPUT):
            # The guard accepted; a subnormal divisor may overflow float, not double.
            assert c["status"] in (Status.OK, Status.BAD_OUTPUT), where
        else:
            assert c["status"] == python.status, where
        seen.add(python.status)
        if python.status != Status.OK:
            assert not any(c[n].any() for n in ("torque", "voltage", "surface")), where
            assert c["state_unchanged"] == 1, where
    assert {Status.OK, Status.NOT_FINITE, Status.OUT_OF_RANGE} <= seen


@pytest.mark.parametrize("precision", ["double", "float"])
def test_hardening_c_api_overflowing_parameters_are_refused(harnesses, precision):
    # Wheel radii so small that v / r overflowed inside the law (double: 1e-306,
    # float: 1e-37) are below the guard's floor now: init refuses them in both
    # builds, as the Python guard does, and the step returns the safe output.
    # That no accepted input overflows is Frama-C EVA's proof (test_verify_eva).
    radius_index = names.CONTROLLER_PARAMETERS.index("wheel_radius")
    cases = []
    for radius in {"double": [1e-306, 1e-305], "float": [1e-37, 1e-35]}[precision]:
        inputs = nominal_inputs()
        inputs["parameters"][radius_index] = radius
        inputs["velocity"] = np.array([1e3, 0.0])
        cases.append(inputs)
    steps = {kind: SafeStep(kind) for kind in KINDS}
    for kind in KINDS:
        lines = [line(kind, inputs, init_parameters=inputs["parameters"]) for inputs in cases]
        for inputs, c in zip(cases, run(harnesses[precision], lines)):
            python = steps[kind](*(inputs[n] for n in INPUT_NAMES))
            assert python.status == Status.OUT_OF_RANGE
            radius = inputs["parameters"][radius_index]
            assert c["init_status"] == Status.OUT_OF_RANGE, (kind, radius)
            assert c["status"] != Status.OK
            for name in ("torque", "voltage", "surface", "velocity_error", "tracking_error"):
                assert not c[name].any(), (kind, name)
            assert c["state_unchanged"] == 1


WIPED_PROGRAM = r"""
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include "wmr_asmc_controller.h"
#include "wmr_input_guard.h"

int main(void)
{
    wmr_real parameters[WMR_NP_CONTROLLER], gamma[2], zero[WMR_NP_CONTROLLER] = {0};
    const wmr_real pose[WMR_NPOSE] = {0}, velocity[WMR_NVELOCITY] = {0};
    const wmr_real reference[WMR_NREF] = {0};
    wmr_asmc_controller controller;
    wmr_controller_output output;
    wmr_status status;
    const size_t from = offsetof(wmr_asmc_controller, parameters_checksum);
    const size_t to = offsetof(wmr_asmc_controller, parameters) + sizeof controller.parameters;
    wmr_parameters_realistic(parameters);
    wmr_initial_gamma_realistic(gamma);
    if (wmr_asmc_controller_init(&controller, parameters, gamma) != WMR_STATUS_OK) {
        return 9;
    }
    /* A wiped checksum and copy (one memset: the checksum lies just before it). */
    memset((char *)&controller + from, 0, to - from);
    status = wmr_asmc_controller_step(&controller, pose, velocity, reference, &output);
    printf("%d %d %d\n", (int)status, output.voltage[0] == 0 && output.voltage[1] == 0,
           wmr_parameters_checksum(zero) != 0);
    return 0;
}
"""


@pytest.mark.parametrize("precision", ["double", "float"])
def test_hardening_c_api_wiped_parameter_copy_is_refused(precision, tmp_path):
    """An all-zero checksum and parameter copy must not match: the step refuses
    it with the safe output, and the checksum of an all-zero copy is not 0."""
    (tmp_path / "main.c").write_text(WIPED_PROGRAM)
    binary = tmp_path / "wiped"
    subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-Werror", "-O2",
                    f"-I{GENERATED / precision}", str(tmp_path / "main.c"),
                    *[str(GENERATED / precision / name) for name in
                      ("wmr_asmc_controller.c", "wmr_controller.c")],
                    "-lm", "-o", str(binary)], check=True)
    done = subprocess.run([str(binary)], capture_output=True, text=True, check=True, timeout=30)
    status, zero_output, seeded = (int(word) for word in done.stdout.split())
    assert status != Status.OK and zero_output == 1 and seeded == 1
