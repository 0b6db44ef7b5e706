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
        # A whole number past 2^57: its decimal form decides the float it rounds to.
        a * 324608972487131136.0,
    ]
    return ca.Function(NAME, [x], [ca.vertcat(*outputs)], ["x"], ["y"])


def _inline_source(function, precision: str) -> str:
    """The inline print (the typed step's), behind CasADi's entry-point signature."""
    chosen = PRECISIONS[precision]
    real = chosen.c_type
    text = emit.inline_function(function, chosen, NAME)
    include = "#include <math.h>\n"
    if emit.uses_own_math(text, chosen):
        include += f'#include "{chosen.own_math_header}"\n'
    return (include + text
            + f"int {NAME}(const {real} **arg, {real} **res, int *iw, {real} *w, int mem);\n"
            + f"int {NAME}(const {real} **arg, {real} **res, int *iw, {real} *w, int mem)\n"
            + f"{{\n    (void)iw; (void)w; (void)mem;\n    return {NAME}_inline(arg[0], res[0]);\n}}\n")


def _program(function, precision: str, form: str, folder):
    folder.mkdir()
    if form == "inline":
        (folder / f"{NAME}.c").write_text(_inline_source(function, precision))
    else:
        sources = emit.function_sources(function, PRECISIONS[precision],
                                        straight=form == "straight")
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


@pytest.mark.parametrize("form", ["straight", "inline"])
@pytest.mark.parametrize("precision", ["double", "float"])
def test_straight_line_same_bits_as_casadi_statements(precision, form, tmp_path):
    """The print of CasADi's file (``straight``) and the typed step's inline
    function (``inline``: helpers written out, INFINITY) against CasADi's own."""
    function = emit.compress(_function())
    inputs = _values(precision)
    outputs = {}
    for name in (form, "casadi"):
        program = _program(function, precision, name, tmp_path / name)
        done = subprocess.run([str(program)], input=inputs.tobytes(), capture_output=True,
                              check=True)
        outputs[name] = np.frombuffer(done.stdout, dtype=inputs.dtype).reshape(len(inputs), -1)
    assert outputs[form].shape == (len(inputs), function.numel_out(0))
    differing = np.argwhere(_bits(outputs[form]) != _bits(outputs["casadi"]))
    assert not len(differing), [(inputs[row].tolist(), column, outputs[form][row, column],
                                 outputs["casadi"][row, column]) for row, column in differing[:5]]
    # The cases the printer changes are all reached: a -0 in, both NaN and non-NaN out.
    assert np.isnan(outputs["casadi"]).any() and (outputs["casadi"] == 0).any()


def test_straight_line_merges_the_halves_of_an_if_else():
    text = straight_line.body(emit.compress(_function()))
    assert "+0.):(" in text and "const int b" in text


def test_straight_line_refuses_an_operation_it_cannot_print():
    x = ca.SX.sym("x")
    with pytest.raises(ValueError, match="OP_TAN"):
        straight_line.body(ca.Function("f", [x], [ca.tan(x)]))


def test_straight_line_refuses_a_sparse_output():
    """A structural zero left out of an output would stay unwritten in the caller's array."""
    t = ca.SX.sym("t")
    sparse = ca.vertcat(t, ca.jacobian(ca.jacobian(2 * t, t), t))
    assert not sparse.sparsity().is_dense()
    with pytest.raises(ValueError, match="not dense"):
        straight_line.body(ca.Function("f", [t], [sparse], ["t"], ["y"]))
