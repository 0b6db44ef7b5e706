"""The typed C API around the generated ``wmr_<kind>_step``.

Templates ``codegen/templates/controller.*.j2``, ``input_guard.h.j2`` and
``kind_controller.*.j2``, filled per controller (:mod:`codegen.controllers`)
and precision (:mod:`codegen.precision`).  The typed step holds the step's
statements inline (:func:`codegen.emit.inline_function`, the same
print as the raw entry point's).  The control law, the voltage
limit, anti-windup and the Gamma_hat and integral bounds are all inside the
generated ``wmr_<kind>_step`` (from the symbolic model); the API adds only
what a symbolic Function cannot: input validation with a fault status, a
safe all-zero output, and the controller state left untouched on a fault.
The limits and status codes are those of :mod:`model.limits`, which the
Python guard (:mod:`sim.safe_step`) uses too, so the two cannot disagree.

The guard runs every sample, so its common case is cheap: ``wmr_input_guard.h``
holds a straight-line test of the per-sample input elements (pose, velocity,
reference, controller state), one unsigned compare of each bit pattern
against a constant, inlined into the step; the parameters, validated by
init, are guarded two ways: those whose corruption would disable a limit
(``safety_bound`` in :mod:`model.table`: V_max, anti-windup, the integral and
Gamma_hat bounds, T_s, ...) are range-tested every sample like the inputs;
the rest by a checksum of the copy init stored (one load and one add per
element), tested again only when it differs.  Only a sample
refused by either goes through the table-driven classification
(``wmr_controller_check_inputs``) that decides the status.  The outputs are
checked the same way: one sum, finite iff every output is (barring overflow of
the sum itself), before any per-element test.

The preset initializers (``wmr_parameters_<preset>``) hold the values of
:data:`model.config.PRESETS` as :meth:`Config.controller_vector` gives them.
"""

from __future__ import annotations

import math

from wmr_asmc.model import config, functions, kinds, names, table
from wmr_asmc.model import limits as input_limits

from . import descriptions, emit
from .controllers import PRESET_TEXT, controller_text
from .dimensions import enum_name
from .precision import Precision
from .render import banner, render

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

#: Step input -> (size macro, element names, enum prefix of wmr_dimensions.h).
_INPUTS = {"pose": ("WMR_NPOSE", names.POSE, "WMR_POSE"),
           "velocity": ("WMR_NVELOCITY", names.VELOCITY, "WMR_VELOCITY"),
           "reference": ("WMR_NREF", names.REFERENCE, "WMR_REFERENCE"),
           "state": ("WMR_NZ", names.CONTROLLER_STATE, "WMR_CONTROLLER_STATE"),
           "parameters": ("WMR_NP_CONTROLLER", names.CONTROLLER_PARAMETERS,
                          "WMR_CONTROLLER_PARAMETER")}
#: Step output vectors of the output struct -> (size macro, element names).
_OUTPUTS = {"torque": ("WMR_NWHEELS", names.WHEELS), "voltage": ("WMR_NWHEELS", names.WHEELS),
            "surface": ("WMR_NVELOCITY", names.VELOCITY),
            "velocity_error": ("WMR_NVELOCITY", names.VELOCITY),
            "tracking_error": ("WMR_NQE", names.TRACKING_ERROR)}
#: Step input -> the C expression the typed step passes.
_ARGUMENTS = {"parameters": "controller->parameters"}
#: Step output -> where the typed step lets it write (others: output-><name>, the
#: caller's struct itself: every exit either fills it whole or zeroes it as a fault).
_RESULTS = {"state_next": "state_next", "saturated": "&saturated"}


def _element(label: str, name: str) -> str:
    return f"{label}[{enum_name(_INPUTS[label][2], name)}]"


def _fast_test(label: str, name: str, limits: tuple[float, float, bool],
               precision: Precision) -> str:
    """One element's fast acceptance test: true only if finite and inside its limits
    (the limits rounded inward to the build's type, :meth:`Precision.inward`).

    Symmetric limits and limits with a lower bound of 0 or above are tested
    as one unsigned compare on the bit pattern (NaN and Inf have the largest
    exponent, so they fail it; a sign bit makes a negative value huge); any
    other interval as two float compares (NaN fails both).
    """
    low, high, low_open = limits
    element = _element(label, name)
    if high > 0 and low == -high and not low_open:
        high = precision.inward(low, high)[1]
        twice = (precision.bits(high) << 1) & ((1 << precision.bits_width) - 1)
        return f"wmr_within_magnitude({element}, {precision.bits_literal(twice)})"
    if high > 0 and low == 0:
        test = "wmr_within_open_low" if low_open else "wmr_within_closed_low"
        high = precision.inward(low, high)[1]
        return f"{test}({element}, {precision.bits_literal(precision.bits(high))})"
    low, high = precision.inward(low, high)
    if 0 < low <= high:
        if low_open:
            low = precision.next_up(low)
        low_bits = precision.bits(low)
        return (f"wmr_within_positive({element}, {precision.bits_literal(low_bits)}, "
                f"{precision.bits_literal(precision.bits(high) - low_bits)})")
    return (f"({element} {'>' if low_open else '>='} {precision.literal(low)} && "
            f"{element} <= {precision.literal(high)})")


def _limited_elements():
    """(input, element name, (low, high, low_open)) of every checked element, in order."""
    for label in input_limits.INPUT_NAMES:
        for name, limits in zip(_INPUTS[label][1], input_limits.INPUT_LIMITS[label]):
            yield label, name, limits


def _fast_tests(precision: Precision, parameters: bool, safety_only: bool = False) -> list[str]:
    """The fast test of every parameter element (``parameters``; with
    ``safety_only`` only the safety bounds) or of every per-sample input
    element, with its interval as a comment."""
    return [f"{_fast_test(label, name, limits, precision)} "
            f"/* {'(' if limits[2] else '['}{limits[0]:g}, {limits[1]:g}] */"
            for label, name, limits in _limited_elements()
            if (label == "parameters") == parameters
            and (not safety_only or name in _safety_bounds())]


def _safety_bounds() -> list[str]:
    """The parameters the typed step range-tests every sample (``safety_bound``)."""
    return [element.name for element in names.CONTROLLER_PARAMETERS.elements
            if element.safety_bound]


#: The checksum's start: the golden-ratio constant, so an all-zero copy
#: (and stored checksum) does not match.
_CHECKSUM_SEED = 0x9E3779B97F4A7C15


def _checksum_terms(precision: Precision) -> list[str]:
    """``wmr_parameters_checksum``: the seed, then one term per parameter not
    range-tested every sample, its bits rotated by its position (in each
    32-bit word): distinct rotations, else every exchange of two would cancel."""
    checked = [name for name in names.CONTROLLER_PARAMETERS if name not in _safety_bounds()]
    if len(checked) > 32:
        raise ValueError(f"{len(checked)} checksummed controller parameters: the checksum's "
                         "rotations are distinct only for up to 32")
    seed = _CHECKSUM_SEED >> (64 - precision.bits_width)
    return [precision.bits_literal(seed)] + [
        f"wmr_rotate_left(wmr_bits({_element('parameters', name)}), {index}u)"
        for index, name in enumerate(checked)]


def _limit_tables(precision: Precision) -> list[dict]:
    tables = []
    for label in input_limits.INPUT_NAMES:
        rows = []
        for name, (low, high, low_open) in zip(_INPUTS[label][1], input_limits.INPUT_LIMITS[label]):
            if not (math.isfinite(low) and math.isfinite(high)):
                raise ValueError(f"model.limits.INPUT_LIMITS[{label!r}] {name}: limits must be finite")
            first, last = precision.inward(low, high)
            rows.append({"name": name, "low": precision.literal(first),
                         "high": precision.literal(last), "low_open": 1 if low_open else 0})
        tables.append({"label": label, "size": _INPUTS[label][0], "rows": rows})
    return tables


def _limits_comment() -> list[str]:
    """The limits as comment lines, wrapped at about 90 columns."""
    lines = []
    for label in input_limits.INPUT_NAMES:
        parts = [f"{name} {'(' if low_open else '['}{low:g}, {high:g}]"
                 for name, (low, high, low_open) in zip(_INPUTS[label][1],
                                                        input_limits.INPUT_LIMITS[label])]
        line = f" *   {label}: "
        for word in parts:
            if len(line) + len(word) > 92:
                lines.append(line.rstrip())
                line = " *       "
            line += word + ", "
        lines.append(line.rstrip(", "))
    return lines


def _step(kind: str):
    """``wmr_<kind>_step``, checked against the interface the templates assume."""
    step = functions.controller_step(kind)
    if [step.name_in(i) for i in range(step.n_in())] != list(_INPUTS) or \
            list(functions.STEP_OUTPUTS) != [step.name_out(i) for i in range(step.n_out())]:
        raise ValueError(f"wmr_{kind}_step: inputs/outputs changed; update codegen/api.py")
    for index, name in enumerate(functions.STEP_OUTPUTS):
        if name in _OUTPUTS and step.numel_out(index) != len(_OUTPUTS[name][1]):
            raise ValueError(f"wmr_{kind}_step output {name}: size {step.numel_out(index)}, "
                             f"but {_OUTPUTS[name][0]} is {len(_OUTPUTS[name][1])}")
    return step


def _output_fields() -> list[dict]:
    fields = []
    for name in functions.STEP_OUTPUTS:
        if name == "state_next":
            continue
        if name not in descriptions.STEP_OUTPUTS:
            raise ValueError(f"step output {name}: no description in codegen/descriptions.py")
        text = descriptions.STEP_OUTPUTS[name]
        if name == "saturated":
            fields.append({"type": "int", "declarator": name, "text": text})
        else:
            fields.append({"type": "wmr_real", "declarator": f"{name}[{_OUTPUTS[name][0]}]",
                           "text": text})
    return fields


def _zero_loops() -> list[dict]:
    """Output vectors grouped by size macro, in order of first appearance."""
    groups: dict[str, list[str]] = {}
    for name in functions.STEP_OUTPUTS:
        if name in _OUTPUTS:
            groups.setdefault(_OUTPUTS[name][0], []).append(name)
    return [{"size": size, "names": members} for size, members in groups.items()]


def _presets(precision: Precision) -> list[dict]:
    parameter_text = descriptions.describe("CONTROLLER_PARAMETERS", names.CONTROLLER_PARAMETERS)
    presets = []
    for preset in config.PRESETS:
        if preset not in PRESET_TEXT:
            raise ValueError(f"preset {preset!r}: no line in codegen/controllers.py PRESET_TEXT")
        chosen = config.from_mapping({"preset": preset})
        parameters = [{"index": enum_name("WMR_CONTROLLER_PARAMETER", name),
                       "value": precision.literal(value), "text": parameter_text[name]}
                      for name, value in zip(names.CONTROLLER_PARAMETERS, chosen.controller_vector())]
        presets.append({"name": preset, "text": PRESET_TEXT[preset], "parameters": parameters,
                        "initial_gamma": [precision.literal(v) for v in chosen.adaptive.gamma0]})
    return presets


def _sample_period() -> float:
    periods = {config.from_mapping({"preset": p}).sample_period for p in config.PRESETS}
    if len(periods) != 1:
        raise ValueError("model.config.PRESETS: the presets have different sample periods")
    return periods.pop()


#: Common file -> (its template, what it holds).
_COMMON = {"wmr_controller.h": ("controller.h.j2", "typed controller API, shared part"),
           "wmr_controller.c": ("controller.c.j2", "typed controller API, shared part"),
           "wmr_input_guard.h": ("input_guard.h.j2",
                                 "typed controller API, per-sample input guard (internal)")}


def _file(name: str, template: str, what: str, kinds, precision: Precision, values) -> str:
    """One typed-API file: its banner, then the filled template."""
    steps = ", ".join(f"wmr_{kind}_step" for kind in kinds)
    sources = [f"Model functions: {steps} of model.catalog.build_all();",
               "input limits and status codes from model/limits.py, presets from model/config.py;",
               f"template codegen/templates/{template}"]
    return banner(f"{what} ({name})", sources, precision) + render(template, **values)


def common_files(precision: Precision) -> dict[str, str]:
    """``wmr_controller.h/.c`` and ``wmr_input_guard.h`` for one precision, with banners."""
    period = _sample_period()
    values = {
        "precision": precision, "limits_comment": _limits_comment(),
        "statuses": [{"name": name, "value": value, "text": _STATUS_TEXT[name]}
                     for name, value in STATUS_NAMES.items()],
        "output_fields": _output_fields(), "zero_loops": _zero_loops(),
        "zero_scalars": [name for name in functions.STEP_OUTPUTS
                         if name not in _OUTPUTS and name != "state_next"],
        "limit_tables": _limit_tables(precision),
        "sample_tests": _fast_tests(precision, parameters=False),
        "parameter_tests": _fast_tests(precision, parameters=True),
        "safety_tests": _fast_tests(precision, parameters=True, safety_only=True),
        "safety_bounds": _safety_bounds(),
        "checksum_terms": _checksum_terms(precision),
        "headers": [f"wmr_{kind}_controller.h" for kind in kinds.NAMES],
        "presets": _presets(precision), "sample_period": f"{period:g}",
        "sample_rate": f"{1.0 / period:g}",
    }
    return {name: _file(name, template, what, kinds.NAMES, precision, values)
            for name, (template, what) in _COMMON.items()}


def _output_values(result: str) -> list[str]:
    """Every element the step writes, as C expressions (``result``: the output struct)."""
    values = []
    for name in functions.STEP_OUTPUTS:
        if name == "saturated":
            values.append("saturated")
        elif name == "state_next":
            values += [f"state_next[{enum_name('WMR_CONTROLLER_STATE', entry)}]"
                       for entry in names.CONTROLLER_STATE]
        else:
            size, entries = _OUTPUTS[name]
            values += [f"{result}{name}[{i}]" for i in range(len(entries))]
    return values


def controller_files(kind: str, precision: Precision) -> dict[str, str]:
    """``wmr_<kind>_controller.h/.c`` for one controller and precision, with banners."""
    # The step's statements as a static inline function of the typed step's
    # file: no call, no pointer arrays.
    step_inline = emit.inline_function(_step(kind), precision, f"wmr_{kind}_controller.c")
    text = controller_text(kind, names.CONTROLLER_STATE)
    gammas = [name for name in names.CONTROLLER_STATE if name.startswith("gamma")]
    if len(gammas) != 2 or not all(name.startswith(("integral", "gamma"))
                                   for name in names.CONTROLLER_STATE):
        raise ValueError("codegen.api expects integral_* and two gamma_* entries in "
                         "model.names.CONTROLLER_STATE")
    fields = []
    for name in names.CONTROLLER_STATE:
        gamma = gammas.index(name) if name in gammas else None
        fields.append({"name": name, "index": enum_name("WMR_CONTROLLER_STATE", name),
                       "text": text.state[name],
                       "initial": "0" if gamma is None else f"gamma[{gamma}]",
                       "reset": "0" if gamma is None else f"controller->initial_gamma[{gamma}]"})
    gamma0 = table.key("adaptive", "gamma0").range
    values = {
        "precision": precision, "controller": text, "state_fields": fields,
        "checksum_type": precision.bits_type, "safety_bounds": _safety_bounds(),
        "gamma0": {"low": precision.literal(gamma0.low), "high": precision.literal(gamma0.high),
                   "above_low": ">" if gamma0.low_open else ">=", "text": gamma0.text()},
        # A kind with neither an initial_gamma argument nor gain parameters starts at 0.
        "gamma_parameters": [f"parameters[{enum_name('WMR_CONTROLLER_PARAMETER', name)}]"
                             for name in text.gamma_parameters] or ["0", "0"],
        "arguments": [_ARGUMENTS.get(name, name) for name in _INPUTS],
        "results": [_RESULTS.get(name, f"output->{name}") for name in functions.STEP_OUTPUTS],
        "step_inline": step_inline,
        "own_math_header": (precision.own_math_header
                            if emit.uses_own_math(step_inline, precision) else None),
        "output_sum": _output_values("output->"),
        "outputs_finite": [f"isfinite({v})" for v in _output_values("result->")],
    }
    return {f"wmr_{kind}_controller{suffix}": _file(
                f"wmr_{kind}_controller{suffix}", f"kind_controller{suffix}.j2",
                f"typed API of the {kind.upper()} controller", (kind,), precision, values)
            for suffix in (".h", ".c")}
