"""The Frama-C EVA driver of one controller kind's typed C API in one precision.

Rendered from ``verify/templates/driver.c.j2``; every interval comes from the
guard limits of :data:`model.limits.INPUT_LIMITS` (the parameter table), every
kind and what its init does from its descriptor in model/kinds.py (through
:func:`codegen.controllers.controller_text`), the output fields from the
CasADi step itself.  Nothing here is typed by hand, so a new parameter, input
limit or controller kind is verified as soon as it is generated.
"""

from __future__ import annotations

import functools
from pathlib import Path

import jinja2

from wmr_asmc.codegen.controllers import controller_text
from wmr_asmc.codegen.dimensions import GROUPS, enum_name
from wmr_asmc.codegen.precision import Precision
from wmr_asmc.model import config, functions, names, table
from wmr_asmc.model import limits as input_limits

__all__ = ["ENTRY_POINTS", "TEMPLATES", "driver_source"]

TEMPLATES = Path(__file__).resolve().parent / "templates"
#: Public function of the typed API -> the driver's EVA entry point that calls it.
ENTRY_POINTS = {"init": "verify_init", "reset": "verify_reset", "step": "verify_step",
                "step (exact)": "verify_step_exact",
                "check_inputs": "verify_check_inputs", "zero_output": "verify_zero_output",
                "presets": "verify_presets"}

_ENVIRONMENT = jinja2.Environment(
    loader=jinja2.FileSystemLoader(str(TEMPLATES)), undefined=jinja2.StrictUndefined,
    keep_trailing_newline=True, trim_blocks=True, lstrip_blocks=True, autoescape=False)


def _inside(limits: tuple[float, float, bool], precision: Precision) -> tuple[float, float]:
    """The least and the greatest value of ``precision`` the guard accepts."""
    low, high, low_open = limits
    first, last = precision.inward(low, high)
    return (precision.next_up(first) if low_open and first == low else first), last


def _literal(value: float, precision: Precision) -> str:
    """An exact C literal (hexadecimal: no decimal rounding between table and driver)."""
    return float(value).hex() + precision.literal_suffix


def _size_and_prefix(vector) -> tuple[str, str]:
    for size, prefix, list_name, _ in GROUPS:
        if names.VECTORS[list_name] is vector:
            return size, prefix
    raise ValueError(f"vector {vector!r}: no size macro in codegen.dimensions.GROUPS")


def _inputs(precision: Precision) -> list[dict]:
    vectors = []
    for label, vector in input_limits.INPUT_VECTORS.items():
        size, prefix = _size_and_prefix(vector)
        rows = []
        for name, (low, high, low_open) in zip(vector, input_limits.INPUT_LIMITS[label]):
            first, last = _inside((low, high, low_open), precision)
            rows.append({"index": enum_name(prefix, name), "low": _literal(first, precision),
                         "high": _literal(last, precision),
                         "text": f"{name} {'(' if low_open else '['}{low:g}, {high:g}]"})
        vectors.append({"label": label, "size": size, "rows": rows})
    return vectors


def _corners(limits: tuple[float, float, bool], precision: Precision) -> list[float]:
    """The lowest, zero (if inside) and the highest value of one guard interval."""
    first, last = _inside(limits, precision)
    return [first, *([0.0] if first < 0.0 < last else []), last]


def _kind(kind: str, precision: Precision) -> dict:
    """What init and reset do to the state of ``kind``, and the Gamma_hat(0)
    (or SMC gain K, or 0 for a kind without a gain) values their postconditions
    are checked at."""
    text = controller_text(kind, names.CONTROLLER_STATE)
    gammas = list(names.CONTROLLER_STATE)[names.CONTROLLER_STATE.group("gamma")]
    state_prefix = _size_and_prefix(names.CONTROLLER_STATE)[1]
    state = [{"name": name, "index": enum_name(state_prefix, name),
              "initial": (f"gamma_cases[which][{gammas.index(name)}]" if name in gammas
                          else "0")}
             for name in names.CONTROLLER_STATE]
    if text.takes_initial_gamma:
        # What init accepts: adaptive.gamma0's configuration range, inside the state guard.
        gamma0 = table.key("adaptive", "gamma0").range
        sources = [(max(gamma0.low, low), min(gamma0.high, high), gamma0.low_open or low_open)
                   for low, high, low_open in
                   (input_limits.INPUT_LIMITS["state"][names.CONTROLLER_STATE.index(name)]
                    for name in gammas)]
    else:
        sources = [input_limits.INPUT_LIMITS["parameters"][names.CONTROLLER_PARAMETERS.index(name)]
                   for name in text.gamma_parameters]
    # A kind whose gain state comes from neither init nor a parameter starts it at 0.
    corners = [_corners(limits, precision) for limits in sources] or [[0.0]] * len(gammas)
    cases = [[_literal(values[min(case, len(values) - 1)], precision) for values in corners]
             for case in range(max(len(values) for values in corners))]
    return {"name": kind, "takes_initial_gamma": text.takes_initial_gamma, "state": state,
            "gamma_index": [enum_name(state_prefix, name) for name in gammas],
            "gamma_parameters": [enum_name("WMR_CONTROLLER_PARAMETER", name)
                                 for name in text.gamma_parameters],
            "gamma_cases": cases}


def _outputs(kind: str) -> list[dict]:
    """Every element of the output struct: ``name[i]``, or ``name`` for a scalar,
    which the typed API holds as an int flag (``saturated``)."""
    step = functions.controller_step(kind)
    elements = []
    for index in range(step.n_out()):
        name = step.name_out(index)
        if name == "state_next":
            continue
        count = step.numel_out(index)
        elements += ([{"element": name, "real": False}] if count == 1 else
                     [{"element": f"{name}[{i}]", "real": True} for i in range(count)])
    return elements


def _voltage_limits(precision: Precision) -> list[str]:
    """0 (unlimited), the smallest positive, every preset's and the largest accepted V_max."""
    index = names.CONTROLLER_PARAMETERS.index("voltage_limit")
    low, high, low_open = input_limits.INPUT_LIMITS["parameters"][index]
    presets = [precision.rounded(config.from_mapping({"preset": name}).controller_vector()[index])
               for name in config.PRESETS]
    first, last = _inside((low, high, low_open), precision)
    values = sorted({first, precision.next_up(0.0), *presets, last})
    return [_literal(value, precision) for value in values]


def _states(precision: Precision) -> list[list[str]]:
    """The state box's low corner, zero, and high corner."""
    inside = [_inside(limits, precision) for limits in input_limits.INPUT_LIMITS["state"]]
    return [[_literal(bounds[0], precision) for bounds in inside],
            [_literal(0.0, precision) for _ in inside],
            [_literal(bounds[1], precision) for bounds in inside]]


def _exact_cases(precision: Precision) -> list[dict]:
    """Each V_max of :func:`_voltage_limits` with the next state of :func:`_states`."""
    states = _states(precision)
    return [{"limit": limit, "state": states[index % len(states)]}
            for index, limit in enumerate(_voltage_limits(precision))]


@functools.lru_cache(maxsize=None)
def driver_source(kind: str, precision: Precision) -> str:
    """C text of the EVA driver of ``wmr_<kind>_controller_*`` in ``precision``
    (rendered once: every API function of the kind shares it)."""
    wheels = _size_and_prefix(names.WHEELS)[1]
    return _ENVIRONMENT.get_template("driver.c.j2").render(
        kind=_kind(kind, precision), precision=precision, inputs=_inputs(precision),
        outputs=_outputs(kind), presets=list(config.PRESETS),
        wheels=[enum_name(wheels, name) for name in names.WHEELS],
        cases=_exact_cases(precision),
        voltage_limit=enum_name("WMR_CONTROLLER_PARAMETER", "voltage_limit"))
