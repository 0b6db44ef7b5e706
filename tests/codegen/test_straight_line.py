"""codegen.straight_line's statements against CasADi's own, bit for bit.

One Function exercises what the printer changes: a selection merged from
the two halves of an if_else (whose sum turns -0 into +0), comparisons and
logical operations on values that are not 0 or 1, booleans read by
arithmetic, a bare if_else_zero, and the helpers and libm calls it prints as
CasADi does.  Both prints of its C run on every triple of signed zeros,
ones, NaN, infinities and a subnormal; the outputs must have the same bits
(any NaN matching any NaN).
"""

from __future__ import annotations

import itertools
import subprocess

import casadi as ca
import numpy as np
import pytest

from wmr_asmc.codegen import compile as build
from wmr_asmc.codegen import emit, straight_line
from wmr_asmc.codegen.precision import PRECISIONS

HARNESS = build.CHECK_PROGRAMS / "check_straight_line.c"
NAME = "wmr_test_straight_line"


def _function() -> ca.Function:
    x = ca.SX.sym("x", 3)
    a, b, c = x[0], x[1], x[2]
    outputs = [
        ca.if_else(a < b, a * c, b - c),
        ca.if_else(a <= b, -a, c),
        ca.logic_and(a, b) + 2 * ca.logic_or(b < c, c),
        ca.logic_not(a) * c,
        ca.if_else(ca.logic_and(a > 0, b <= c), ca.fmin(a, c), ca.fmax(b, c)),
        ca.fabs(a) + ca.sqrt(ca.fabs(b)) + ca.floor(c) + ca.atan2(a, b) + ca.sin(a) * ca.cos(b),
        a ** 2 + 2 * b - a / b,
        ca.if_else(a < b, 1, 0) * c,
        ca.if_else(c > 1, ca.inf, -c),
    ]
    return ca.Function(NAME, [x], [ca.vertcat(*outputs)], ["x"], ["y"])


def _program(function, precision: str, straight: bool, folder):
    sources = emit.function_sources(function, PRECISIONS[precision], straight=straight)
    folder.mkdir()
    for name, text in sources.items():
        (folder / name).write_text(text)
    flags = (f"-DFUNCTION={NAME}", f"-DINPUTS={function.numel_in(0)}",
             f"-DOUTPUTS={function.numel_out(0)}", f"-I{folder}")
    return build.compile_program(HARNESS, [folder / f"{NAME}.c"], folder / "check", precision,
                                 extra=flags)


def _values(precision: str) -> np.ndarray:
    dtype = np.float64 if precision == "double" else np.float32
    special = np.array([-0.0, 0.0, 1.0, -1.5, 2.5, np.nan, np.inf, -np.inf,
                        np.finfo(dtype).smallest_subnormal], dtype=dtype)
    return np.array(list(itertools.product(special, repeat=3)), dtype=dtype)


def _bits(values: np.ndarray) -> np.ndarray:
    unsigned = values.view(np.uint64 if values.dtype == np.float64 else np.uint32).copy()
    unsigned[np.isnan(values)] = 0        # any NaN matches any NaN
    return unsigned


@pytest.mark.parametrize("precision", ["double", "float"])
def test_straight_line_same_bits_as_casadi_statements(precision, tmp_path):
    function = emit.compress(_function())
    inputs = _values(precision)
    outputs = {}
    for straight in (True, False):
        program = _program(function, precision, straight, tmp_path / f"straight_{straight}")
        done = subprocess.run([str(program)], input=inputs.tobytes(), capture_output=True,
                              check=True)
        outputs[straight] = np.frombuffer(done.stdout, dtype=inputs.dtype).reshape(
            len(inputs), -1)
    assert outputs[True].shape == (len(inputs), function.numel_out(0))
    differing = np.argwhere(_bits(outputs[True]) != _bits(outputs[False]))
    assert not len(differing), [(inputs[row].tolist(), column, outputs[True][row, column],
                                 outputs[False][row, column]) for row, column in differing[:5]]
    # The cases the printer changes are all reached: a -0 in, both NaN and non-NaN out.
    assert np.isnan(outputs[False]).any() and (outputs[False] == 0).any()


def test_straight_line_merges_the_halves_of_an_if_else():
    text = straight_line.body(emit.compress(_function()))
    assert "+0.):(" in text and "const int b" in text


def test_straight_line_refuses_an_operation_it_cannot_print():
    x = ca.SX.sym("x")
    with pytest.raises(ValueError, match="OP_TAN"):
        straight_line.body(ca.Function("f", [x], [ca.tan(x)]))
