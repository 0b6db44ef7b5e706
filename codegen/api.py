"""The typed C API over the raw CasADi entry points ``wmr_<kind>_step``.

One fixed template, filled per controller and precision.  The control law,
the voltage limit, anti-windup and the Gamma_hat and integral bounds are all
inside the generated ``wmr_<kind>_step`` (from the symbolic model); the API
adds only what a symbolic Function cannot: input validation with a fault
status, a safe all-zero output, and the controller state left untouched on a
fault.  The limits and status codes are those of :mod:`model.limits`, which the
Python guard (:mod:`sim.safe_step`) uses too, so the two cannot disagree.

The guard runs every sample, so its common case is cheap: ``wmr_input_guard.h``
holds a straight-line test of all input elements (parameters included), one
unsigned compare of each bit pattern against a constant, inlined into the step;
only a sample it refuses goes through the table-driven classification
(``wmr_controller_check_inputs``) that decides the status.  The outputs are
checked the same way: one sum, finite iff every output is (barring overflow of
the sum itself), before any per-element test.
"""

from __future__ import annotations

import math
import re
import struct

from wmr_asmc.model import functions, names
from wmr_asmc.model import limits as input_limits

from . import descriptions
from .dimensions import enum_name

__all__ = ["common_files", "controller_files", "STATUS_NAMES"]

#: Status codes: those of model.limits.Status, plus BAD_ARGUMENT for C only.
STATUS_NAMES = {status.name: int(status) for status in input_limits.Status}
STATUS_NAMES["BAD_ARGUMENT"] = max(STATUS_NAMES.values()) + 1

_STATUS_TEXT = {
    "OK": "success; the outputs and the controller state were updated",
    "NOT_FINITE": "an input or parameter element is NaN or +-Inf",
    "OUT_OF_RANGE": "an input or parameter element is finite but outside its limits",
    "BAD_OUTPUT": "inputs valid but an output came out non-finite (overflow)",
    "BAD_ARGUMENT": "a NULL pointer, or a controller that init did not accept",
}

#: Inputs checked by the step, in the order of model.limits.INPUT_NAMES.
_VECTOR_SIZES = {"pose": "WMR_NPOSE", "velocity": "WMR_NVELOCITY", "reference": "WMR_NREF",
                 "state": "WMR_NZ", "parameters": "WMR_NP_CONTROLLER"}
#: input -> (element names, enum prefix of wmr_dimensions.h)
_GROUPS = {"pose": (names.POSE, "WMR_POSE"), "velocity": (names.VELOCITY, "WMR_VELOCITY"),
           "reference": (names.REFERENCE, "WMR_REFERENCE"),
           "state": (names.CONTROLLER_STATE, "WMR_CONTROLLER_STATE"),
           "parameters": (names.CONTROLLER_PARAMETERS, "WMR_CONTROLLER_PARAMETER")}


def _literal(value: float, real: str) -> str:
    text = repr(float(value))
    if "e" not in text and "." not in text:
        text += ".0"
    return text + ("f" if real == "float" else "")


#: Unsigned integer type holding one real's IEEE 754 bit pattern, and its width [bit].
_BITS_TYPE = {"float": "uint32_t", "double": "uint64_t"}
_BITS_WIDTH = {"float": 32, "double": 64}


def _bits(value: float, real: str) -> int:
    """IEEE 754 bit pattern of ``value`` rounded to ``real`` (as a C literal rounds it)."""
    if real == "float":
        return struct.unpack("<I", struct.pack("<f", value))[0]
    return struct.unpack("<Q", struct.pack("<d", value))[0]


def _bits_literal(pattern: int, real: str) -> str:
    return f"0x{pattern:08X}u" if real == "float" else f"UINT64_C(0x{pattern:016X})"


def _element(label: str, name: str) -> str:
    prefix = _GROUPS[label][1]
    return f"{label}[{enum_name(prefix, name)}]"


def _fast_test(label: str, name: str, limits: tuple[float, float, bool], real: str) -> str:
    """One element's fast acceptance test: true only if finite and inside its limits.

    Symmetric limits and limits with a lower bound of 0 are tested as one
    unsigned compare on the bit pattern (NaN and Inf have the largest
    exponent, so they fail it; a sign bit makes a negative value huge); any
    other interval as two float compares (NaN fails both).
    """
    low, high, low_open = limits
    element = _element(label, name)
    if high > 0 and low == -high and not low_open:
        twice = (_bits(high, real) << 1) & ((1 << _BITS_WIDTH[real]) - 1)
        return f"wmr_within_magnitude({element}, {_bits_literal(twice, real)})"
    if high > 0 and low == 0:
        test = "wmr_within_open_low" if low_open else "wmr_within_closed_low"
        return f"{test}({element}, {_bits_literal(_bits(high, real), real)})"
    return (f"({element} {'>' if low_open else '>='} {_literal(low, real)} && "
            f"{element} <= {_literal(high, real)})")


def _fast_tests(real: str) -> str:
    """The conjunction of every input element's fast test, one line each."""
    lines = []
    for label in input_limits.INPUT_NAMES:
        element_names = _GROUPS[label][0]
        for name, limits in zip(element_names, input_limits.INPUT_LIMITS[label]):
            low, high, low_open = limits
            bracket = "(" if low_open else "["
            lines.append(f"{_fast_test(label, name, limits, real)} /* {bracket}{low:g}, {high:g}] */")
    return "\n        && ".join(lines)


def _limits_table(real: str) -> str:
    """Static const limit tables (read-only data, no mutable state)."""
    lines = []
    for label in input_limits.INPUT_NAMES:
        entries = input_limits.INPUT_LIMITS[label]
        lines.append(f"static const wmr_limit wmr_limits_{label}[{_VECTOR_SIZES[label]}] = {{")
        element_names = _GROUPS[label][0]
        for name, (low, high, low_open) in zip(element_names, entries):
            if not (math.isfinite(low) and math.isfinite(high)):
                raise ValueError(f"model.limits.INPUT_LIMITS[{label!r}] {name}: limits must be finite")
            lines.append(f"    {{{_literal(low, real)}, {_literal(high, real)}, "
                         f"{1 if low_open else 0}}}, /* {name} */")
        lines.append("};")
    return "\n".join(lines)


def _limits_comment() -> str:
    lines = []
    for label in input_limits.INPUT_NAMES:
        element_names = _GROUPS[label][0]
        parts = []
        for name, (low, high, low_open) in zip(element_names, input_limits.INPUT_LIMITS[label]):
            parts.append(f"{name} {'(' if low_open else '['}{low:g}, {high:g}]")
        text = ", ".join(parts)
        # wrap at ~90 columns
        words, line = text.split(", "), f" *   {label}: "
        for word in words:
            if len(line) + len(word) > 92:
                lines.append(line.rstrip())
                line = " *       "
            line += word + ", "
        lines.append(line.rstrip(", "))
    return "\n".join(lines)


def _status_enum() -> str:
    lines = ["enum wmr_status {"]
    for name, value in STATUS_NAMES.items():
        lines.append(f"    WMR_STATUS_{name} = {value}, /* {_STATUS_TEXT[name]} */")
    lines.append("};")
    return "\n".join(lines)


def _output_struct(real: str) -> str:
    step = functions.controller_step("asmc")
    described = descriptions.STEP_OUTPUTS
    lines = ["typedef struct wmr_controller_output {"]
    for index, name in enumerate(functions.STEP_OUTPUTS):
        if name == "state_next":
            continue
        if name not in described:
            raise ValueError(f"step output {name}: no description in codegen/descriptions.py")
        size = step.numel_out(index)
        if name == "saturated":
            lines.append(f"    int saturated; /* {described[name]} */")
        else:
            lines.append(f"    {real} {name}[{size}]; /* {described[name]} */")
    lines.append("} wmr_controller_output;")
    return "\n".join(lines)


COMMON_HEADER = r"""#ifndef WMR_GENERATED_CONTROLLER_H
#define WMR_GENERATED_CONTROLLER_H

/* Types shared by the typed controller APIs wmr_smc_controller.h and
 * wmr_asmc_controller.h (this precision: @REAL@).
 *
 * Memory: every object is owned by the caller (a struct on its stack or in
 * its static data); the API uses no heap, no static mutable state and a
 * bounded stack (a few hundred bytes: the generated step keeps its temporaries
 * in local variables).  All functions are reentrant.
 *
 * Input limits (element-wise; NaN and +-Inf are always rejected, before any
 * range test; "(" means the bound itself is excluded). Identical to
 * model/limits.py INPUT_LIMITS:
@LIMITS@
 */

#include "../wmr_dimensions.h"

/* Returned by every function; 0 is success, anything else is a fault for
 * which the outputs are all zero (zero torque, zero voltage) and the
 * controller state is unchanged. */
@STATUS@

/* What one controller sample gives, besides the updated controller state.
 * Two-element vectors are indexed WMR_WHEEL_RIGHT/LEFT (torque, voltage) or
 * WMR_VELOCITY_V/W (surface, velocity_error); tracking_error by
 * WMR_TRACKING_ERROR_*. */
@OUTPUT@

/* Status of one set of step inputs against the limits above (no evaluation):
 * WMR_STATUS_NOT_FINITE if any element is NaN/Inf, else WMR_STATUS_OUT_OF_RANGE
 * if any is outside its limits, else WMR_STATUS_OK.  A NULL vector is
 * WMR_STATUS_BAD_ARGUMENT. */
int wmr_controller_check_inputs(const @REAL@ pose[WMR_NPOSE],
                                const @REAL@ velocity[WMR_NVELOCITY],
                                const @REAL@ reference[WMR_NREF],
                                const @REAL@ state[WMR_NZ],
                                const @REAL@ parameters[WMR_NP_CONTROLLER]);

/* Set every output to zero (the safe output of a fault). */
void wmr_controller_zero_output(wmr_controller_output *output);

#endif /* WMR_GENERATED_CONTROLLER_H */
"""

COMMON_SOURCE = r"""#include <math.h>
#include <stddef.h>

#include "wmr_controller.h"
#include "wmr_input_guard.h"

/* One element's allowed interval; low_open: the value must be > low. */
typedef struct wmr_limit {
    @REAL@ low;
    @REAL@ high;
    int low_open;
} wmr_limit;

@TABLES@

/* 0: inside, 1: out of range, 2: not finite.  The classification of a sample
 * the fast test refused: which fault, exactly as model/limits.py says. */
static int wmr_check_vector(const @REAL@ *values, const wmr_limit *limits, int count)
{
    int index, out_of_range = 0;
    for (index = 0; index < count; ++index) {
        const @REAL@ value = values[index];
        const int above_low = limits[index].low_open ? value > limits[index].low
                                                     : value >= limits[index].low;
        if (above_low && value <= limits[index].high) {
            continue;
        }
        if (!isfinite(value)) {
            return 2;
        }
        out_of_range = 1;
    }
    return out_of_range;
}

/* The status of a sample the fast test refused: NOT_FINITE if any element is
 * NaN/Inf, else OUT_OF_RANGE if any is outside, else OK (a -0.0). */
static int wmr_classify_inputs(const @REAL@ pose[WMR_NPOSE],
                               const @REAL@ velocity[WMR_NVELOCITY],
                               const @REAL@ reference[WMR_NREF],
                               const @REAL@ state[WMR_NZ],
                               const @REAL@ parameters[WMR_NP_CONTROLLER])
{
    const @REAL@ *vectors[5];
    const wmr_limit *limits[5];
    const int counts[5] = {WMR_NPOSE, WMR_NVELOCITY, WMR_NREF, WMR_NZ, WMR_NP_CONTROLLER};
    int index, worst = 0;
    vectors[0] = pose; vectors[1] = velocity; vectors[2] = reference;
    vectors[3] = state; vectors[4] = parameters;
    limits[0] = wmr_limits_pose; limits[1] = wmr_limits_velocity;
    limits[2] = wmr_limits_reference; limits[3] = wmr_limits_state;
    limits[4] = wmr_limits_parameters;
    for (index = 0; index < 5; ++index) {
        const int found = wmr_check_vector(vectors[index], limits[index], counts[index]);
        worst = found > worst ? found : worst;
    }
    return worst == 2 ? WMR_STATUS_NOT_FINITE
         : worst == 1 ? WMR_STATUS_OUT_OF_RANGE : WMR_STATUS_OK;
}

int wmr_controller_check_inputs(const @REAL@ pose[WMR_NPOSE],
                                const @REAL@ velocity[WMR_NVELOCITY],
                                const @REAL@ reference[WMR_NREF],
                                const @REAL@ state[WMR_NZ],
                                const @REAL@ parameters[WMR_NP_CONTROLLER])
{
    if (pose == NULL || velocity == NULL || reference == NULL || state == NULL
            || parameters == NULL) {
        return WMR_STATUS_BAD_ARGUMENT;
    }
    if (wmr_inputs_plainly_valid(pose, velocity, reference, state, parameters)) {
        return WMR_STATUS_OK;
    }
    return wmr_classify_inputs(pose, velocity, reference, state, parameters);
}

void wmr_controller_zero_output(wmr_controller_output *output)
{
    int index;
    for (index = 0; index < WMR_NWHEELS; ++index) {
        output->torque[index] = 0;
        output->voltage[index] = 0;
    }
    for (index = 0; index < WMR_NVELOCITY; ++index) {
        output->surface[index] = 0;
        output->velocity_error[index] = 0;
    }
    for (index = 0; index < WMR_NQE; ++index) {
        output->tracking_error[index] = 0;
    }
    output->saturated = 0;
}
"""

GUARD_HEADER = r"""#ifndef WMR_GENERATED_INPUT_GUARD_H
#define WMR_GENERATED_INPUT_GUARD_H

/* Internal to the typed controller API (included by its .c files, not part
 * of the API): the per-sample fast test of the input limits listed in
 * wmr_controller.h, inlined into every step.  The authoritative
 * classification is wmr_controller_check_inputs. */

#include <float.h>
#include <stdint.h>
#include <string.h>

#include "../wmr_dimensions.h"

/* The fast test reads IEEE 754 bit patterns: refuse to compile where @REAL@
 * is not IEEE 754 binary@WIDTH@. */
typedef char wmr_real_is_ieee_binary@WIDTH@[(sizeof(@REAL@) == sizeof(@BITS@)
                                       && @MANT_DIG@ && @MAX_EXP@) ? 1 : -1];

static inline @BITS@ wmr_bits(@REAL@ value)
{
    @BITS@ bits;
    memcpy(&bits, &value, sizeof bits); /* the portable type pun: one load */
    return bits;
}

/* |value| <= limit, limit_twice = bits(limit) << 1: dropping the sign bit
 * leaves the magnitude's bits, which order like the magnitudes; NaN and Inf
 * have the all-ones exponent, above every finite limit. */
static inline int wmr_within_magnitude(@REAL@ value, @BITS@ limit_twice)
{
    return (@BITS@)(wmr_bits(value) << 1) <= limit_twice;
}

/* 0 <= value <= high (high_bits = bits(high) > 0): a set sign bit makes any
 * negative value (and -0.0, which the classification then accepts) huge. */
static inline int wmr_within_closed_low(@REAL@ value, @BITS@ high_bits)
{
    return wmr_bits(value) <= high_bits;
}

/* 0 < value <= high: as above, and +0.0 (bits 0) wraps to the top. */
static inline int wmr_within_open_low(@REAL@ value, @BITS@ high_bits)
{
    return (@BITS@)(wmr_bits(value) - 1u) < high_bits;
}

/* 1 if every element is finite and inside its limits.  One unsigned compare
 * per element (NaN, Inf and out-of-range all fail it), straight-line with the
 * limits as constants: this runs every sample.  0 only means "classify": it
 * never accepts a bad element, but refuses the valid -0.0 of a closed lower
 * bound, which wmr_controller_check_inputs then accepts. */
static inline int wmr_inputs_plainly_valid(const @REAL@ pose[WMR_NPOSE],
                                           const @REAL@ velocity[WMR_NVELOCITY],
                                           const @REAL@ reference[WMR_NREF],
                                           const @REAL@ state[WMR_NZ],
                                           const @REAL@ parameters[WMR_NP_CONTROLLER])
{
    return @FAST_TESTS@;
}

#endif /* WMR_GENERATED_INPUT_GUARD_H */
"""

CONTROLLER_HEADER = r"""#ifndef WMR_GENERATED_@KIND_UPPER@_CONTROLLER_H
#define WMR_GENERATED_@KIND_UPPER@_CONTROLLER_H

/* Typed API of the @KIND_UPPER@ controller (@REAL@), over the generated
 * wmr_@KIND@_step (model.functions.controller_step("@KIND@")).
 *
 * Build: compile wmr_@KIND@_controller.c, wmr_controller.c and
 * wmr_@KIND@_step.c from this directory; the headers need only this
 * directory and ../wmr_dimensions.h; link libm.  The float build uses float
 * math only (no double arithmetic, no double libm call).
 *
 * Use, once per control period T_s = parameters[WMR_CONTROLLER_PARAMETER_SAMPLE_PERIOD]:
 *
 *     wmr_@KIND@_controller controller;               (caller-owned)
 *     if (wmr_@KIND@_controller_init(&controller, parameters@INIT_CALL_EXTRA@) != WMR_STATUS_OK) ...
 *     status = wmr_@KIND@_controller_step(&controller, pose, velocity, reference, &output);
 *     apply output.voltage (zero on any fault)
 *
 * The voltage limit (|V| <= V_max when V_max > 0), the anti-windup, the
 * integral and Gamma_hat bounds are part of the generated step (the symbolic
 * model).  This API adds only the fault guard: on any status other than
 * WMR_STATUS_OK the output is all zero and the controller state is unchanged.
 * The input limits are listed in wmr_controller.h.
 */

#include "wmr_controller.h"

/* Caller-owned controller; initialise with wmr_@KIND@_controller_init. */
typedef struct wmr_@KIND@_controller {
@STATE_FIELDS@
    /* Validated copy of the parameters, indexed by WMR_CONTROLLER_PARAMETER_*
     * (units in wmr_dimensions.h). */
    @REAL@ parameters[WMR_NP_CONTROLLER];
    /* @INITIAL_COMMENT@ */
    @REAL@ initial_gamma[2];
    /* 1 once init accepted the parameters; step and reset refuse otherwise [-] */
    int ready;
} wmr_@KIND@_controller;

/* Validate and copy the parameters@INIT_DOC@, then reset.  On a fault the
 * controller is marked not ready (every later step returns
 * WMR_STATUS_BAD_ARGUMENT with a zero output). */
int wmr_@KIND@_controller_init(wmr_@KIND@_controller *controller,
                               const @REAL@ parameters[WMR_NP_CONTROLLER]@INIT_PARAMS@);

/* Integrals to zero, @RESET_DOC@. */
int wmr_@KIND@_controller_reset(wmr_@KIND@_controller *controller);

/* One controller sample from the measured pose [m, m, rad], the measured
 * velocity [m/s, rad/s] and the reference sample (WMR_REFERENCE_* order).
 * WMR_STATUS_OK: output filled, state advanced by T_s.  Otherwise: output
 * zero, state unchanged. */
int wmr_@KIND@_controller_step(wmr_@KIND@_controller *controller,
                               const @REAL@ pose[WMR_NPOSE],
                               const @REAL@ velocity[WMR_NVELOCITY],
                               const @REAL@ reference[WMR_NREF],
                               wmr_controller_output *output);

#endif /* WMR_GENERATED_@KIND_UPPER@_CONTROLLER_H */
"""

CONTROLLER_SOURCE = r"""#include <math.h>
#include <stddef.h>

#include "wmr_@KIND@_controller.h"
#include "wmr_@KIND@_step.h"
#include "wmr_input_guard.h"

static void wmr_@KIND@_state_vector(const wmr_@KIND@_controller *controller, @REAL@ state[WMR_NZ])
{
@STATE_TO_VECTOR@
}

/* What every fault returns: the safe all-zero output (the state is left alone). */
static int wmr_@KIND@_fault(wmr_controller_output *output, int status)
{
    wmr_controller_zero_output(output);
    return status;
}

/* 1 if every output element is finite; wmr_@KIND@_controller_step runs it
 * only when the sum of the outputs is not. */
static int wmr_@KIND@_outputs_finite(const wmr_controller_output *result,
                                     const @REAL@ state_next[WMR_NZ], @REAL@ saturated)
{
    return @OUTPUTS_FINITE@;
}

int wmr_@KIND@_controller_init(wmr_@KIND@_controller *controller,
                               const @REAL@ parameters[WMR_NP_CONTROLLER]@INIT_PARAMS@)
{
    @REAL@ state[WMR_NZ];
    const @REAL@ zero[WMR_NREF] = {0};
    int index, status;
    if (controller == NULL) {
        return WMR_STATUS_BAD_ARGUMENT;
    }
    controller->ready = 0;
    if (parameters == NULL@INIT_NULL_CHECK@) {
        return WMR_STATUS_BAD_ARGUMENT;
    }
@INIT_GAMMA@
    /* The initial state must itself be inside the state limits. */
    state[0] = 0;
    state[1] = 0;
    state[2] = gamma[0];
    state[3] = gamma[1];
    status = wmr_controller_check_inputs(zero, zero, zero, state, parameters);
    if (status != WMR_STATUS_OK) {
        return status;
    }
    for (index = 0; index < WMR_NP_CONTROLLER; ++index) {
        controller->parameters[index] = parameters[index];
    }
    controller->initial_gamma[0] = gamma[0];
    controller->initial_gamma[1] = gamma[1];
    controller->ready = 1;
    return wmr_@KIND@_controller_reset(controller);
}

int wmr_@KIND@_controller_reset(wmr_@KIND@_controller *controller)
{
    if (controller == NULL || controller->ready != 1) {
        return WMR_STATUS_BAD_ARGUMENT;
    }
@RESET_BODY@
    return WMR_STATUS_OK;
}

int wmr_@KIND@_controller_step(wmr_@KIND@_controller *controller,
                               const @REAL@ pose[WMR_NPOSE],
                               const @REAL@ velocity[WMR_NVELOCITY],
                               const @REAL@ reference[WMR_NREF],
                               wmr_controller_output *output)
{
    @REAL@ state[WMR_NZ], state_next[WMR_NZ], saturated = 0, sum;
    wmr_controller_output result;
    const @REAL@ *arg[wmr_@KIND@_step_SZ_ARG];
    @REAL@ *res[wmr_@KIND@_step_SZ_RES];
    int iw[wmr_@KIND@_step_SZ_IW + 1];
    @REAL@ w[wmr_@KIND@_step_SZ_W + 1];
    int status;
    if (output == NULL) {
        return WMR_STATUS_BAD_ARGUMENT;
    }
    if (controller == NULL || controller->ready != 1) {
        return wmr_@KIND@_fault(output, WMR_STATUS_BAD_ARGUMENT);
    }
    wmr_@KIND@_state_vector(controller, state);
    /* The inlined fast test passes a good sample; only a refused one pays for
     * the classification (NULL vector, NaN/Inf or out of range, or a -0.0
     * that is in fact valid). */
    if (pose == NULL || velocity == NULL || reference == NULL
            || !wmr_inputs_plainly_valid(pose, velocity, reference, state,
                                         controller->parameters)) {
        status = wmr_controller_check_inputs(pose, velocity, reference, state,
                                             controller->parameters);
        if (status != WMR_STATUS_OK) {
            return wmr_@KIND@_fault(output, status);
        }
    }
@ARGUMENTS@
    if (wmr_@KIND@_step(arg, res, iw, w, 0) != 0) {
        return wmr_@KIND@_fault(output, WMR_STATUS_BAD_OUTPUT);
    }
    /* A finite input can still overflow; nothing non-finite leaves the API.
     * sum - sum is 0 when every output is finite, NaN when one is NaN or Inf
     * (or when finite outputs overflow the sum: then the element test decides),
     * so a good sample pays one sum. */
    sum = @OUTPUT_SUM@;
    if (!(sum - sum == 0) && !wmr_@KIND@_outputs_finite(&result, state_next, saturated)) {
        return wmr_@KIND@_fault(output, WMR_STATUS_BAD_OUTPUT);
    }
    result.saturated = saturated > 0 ? 1 : 0;
@COMMIT_STATE@
    *output = result;
    return WMR_STATUS_OK;
}
"""


def _fill(template: str, values: dict[str, str]) -> str:
    for key, value in values.items():
        template = template.replace(f"@{key}@", value)
    leftover = re.findall(r"@[A-Z_]+@", template)
    if leftover:
        raise ValueError(f"codegen.api: unfilled placeholders {leftover}")
    return template


def common_files(real: str) -> dict[str, str]:
    """``wmr_controller.h`` and ``wmr_controller.c`` for one precision."""
    float_macros = real == "float"
    values = {"REAL": real, "LIMITS": _limits_comment(), "STATUS": _status_enum(),
              "OUTPUT": _output_struct(real), "TABLES": _limits_table(real),
              "BITS": _BITS_TYPE[real], "WIDTH": str(_BITS_WIDTH[real]),
              "MANT_DIG": "FLT_MANT_DIG == 24" if float_macros else "DBL_MANT_DIG == 53",
              "MAX_EXP": "FLT_MAX_EXP == 128" if float_macros else "DBL_MAX_EXP == 1024",
              "FAST_TESTS": _fast_tests(real)}
    return {"wmr_controller.h": _fill(COMMON_HEADER, values),
            "wmr_input_guard.h": _fill(GUARD_HEADER, values),
            "wmr_controller.c": _fill(COMMON_SOURCE, values)}


def _output_values(step, result: str) -> list[str]:
    """Every element the step writes, as C expressions (``result``: the output struct)."""
    values = []
    for index, name in enumerate(functions.STEP_OUTPUTS):
        size = step.numel_out(index)
        if name == "saturated":
            values.append("saturated")
        elif name == "state_next":
            values += [f"state_next[{i}]" for i in range(size)]
        else:
            values += [f"{result}{name}[{i}]" for i in range(size)]
    return values


def controller_files(kind: str, real: str) -> dict[str, str]:
    """``wmr_<kind>_controller.h/.c`` for one controller and precision."""
    step = functions.controller_step(kind)
    expected = ["pose", "velocity", "reference", "state", "parameters"]
    if [step.name_in(i) for i in range(step.n_in())] != expected or \
            list(functions.STEP_OUTPUTS) != [step.name_out(i) for i in range(step.n_out())]:
        raise ValueError(f"wmr_{kind}_step: inputs/outputs changed; update codegen/api.py")
    state_text = descriptions.describe("CONTROLLER_STATE", names.CONTROLLER_STATE)
    fields = "\n".join(f"    {real} {name}; /* {state_text[name]} */"
                       for name in names.CONTROLLER_STATE)
    to_vector = "\n".join(f"    state[{enum_name('WMR_CONTROLLER_STATE', name)}] = controller->{name};"
                          for name in names.CONTROLLER_STATE)
    commit = "\n".join(f"    controller->{name} = state_next[{enum_name('WMR_CONTROLLER_STATE', name)}];"
                       for name in names.CONTROLLER_STATE)
    integrals = [name for name in names.CONTROLLER_STATE if name.startswith("integral")]
    gammas = [name for name in names.CONTROLLER_STATE if name.startswith("gamma")]
    if len(gammas) != 2:
        raise ValueError("codegen.api expects two gamma entries in model.names.CONTROLLER_STATE")
    reset = "\n".join([f"    controller->{name} = 0;" for name in integrals]
                      + [f"    controller->{name} = controller->initial_gamma[{i}];"
                         for i, name in enumerate(gammas)])
    arguments = "\n".join([
        "    arg[0] = pose;", "    arg[1] = velocity;", "    arg[2] = reference;",
        "    arg[3] = state;", "    arg[4] = controller->parameters;",
        "    res[0] = result.torque;", "    res[1] = result.voltage;",
        "    res[2] = state_next;", "    res[3] = result.surface;",
        "    res[4] = result.velocity_error;", "    res[5] = result.tracking_error;",
        "    res[6] = &saturated;"])
    if kind == "asmc":
        extra = {
            "INIT_PARAMS": f",\n                               const {real} initial_gamma[2]",
            "INIT_CALL_EXTRA": ", initial_gamma",
            "INIT_NULL_CHECK": " || initial_gamma == NULL",
            "INIT_DOC": " and Gamma_hat(0) = initial_gamma [m/s^2, rad/s^2]",
            "INIT_GAMMA": f"    const {real} *gamma = initial_gamma;",
            "INITIAL_COMMENT": "Gamma_hat(0) given to init, restored by reset [m/s^2, rad/s^2]",
            "RESET_DOC": "Gamma_hat to the Gamma_hat(0) given to init",
        }
    else:
        extra = {
            "INIT_PARAMS": "", "INIT_CALL_EXTRA": "", "INIT_NULL_CHECK": "",
            "INIT_DOC": "",
            "INIT_GAMMA": (f"    const {real} gamma[2] = {{parameters[WMR_CONTROLLER_PARAMETER_SWITCHING_GAIN_1],\n"
                           f"                             parameters[WMR_CONTROLLER_PARAMETER_SWITCHING_GAIN_2]}};"),
            "INITIAL_COMMENT": ("K = (switching_gain_1, switching_gain_2), carried in gamma_1/2 as "
                                "the Python simulation does; the SMC law reads K from the "
                                "parameters [m/s^2, rad/s^2]"),
            "RESET_DOC": "gamma_1/2 to K (unused by the SMC law, kept for the CSV columns)",
        }
    values = {"OUTPUT_SUM": "\n          + ".join(_output_values(step, "result.")),
              "OUTPUTS_FINITE": "\n        && ".join(
                  f"isfinite({v})" for v in _output_values(step, "result->")),
              "REAL": real, "KIND": kind, "KIND_UPPER": kind.upper(), "STATE_FIELDS": fields,
              "STATE_TO_VECTOR": to_vector, "COMMIT_STATE": commit, "RESET_BODY": reset,
              "ARGUMENTS": arguments, **extra}
    return {f"wmr_{kind}_controller.h": _fill(CONTROLLER_HEADER, values),
            f"wmr_{kind}_controller.c": _fill(CONTROLLER_SOURCE, values)}
