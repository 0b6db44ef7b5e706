"""The trajectory expression parser: whitelist grammar, never executes, bounded.

The property tests generate valid expressions as trees, render them to text,
and compare the parser's CasADi value against an independent evaluation of
the tree with Python's ``math``; arbitrary token soups must end in a value or
an ExpressionError, within hypothesis' deadline, without any code object
being executed (a Python audit hook watches for ``exec``).
"""

from __future__ import annotations

import math
import sys

import casadi as ca
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from wmr_asmc.model import config, reference
from wmr_asmc.model.expression import MAX_EXPONENT, MAX_LENGTH, ExpressionError, parse
from wmr_asmc.model.parameters import ConfigError

_WATCH = {"on": False, "events": []}


def _audit(event, _args):
    if _WATCH["on"] and event in ("exec", "builtins.input", "os.system", "subprocess.Popen",
                                  "import"):
        _WATCH["events"].append(event)


sys.addaudithook(_audit)


def _parse_watched(text):
    _WATCH["on"], _WATCH["events"] = True, []
    try:
        return parse(text, "reference.x", ca.SX.sym("t"))
    finally:
        _WATCH["on"] = False


# A tree is (text, python value function of t).
_UNARY = {"sin": math.sin, "cos": math.cos, "tanh": math.tanh, "atan": math.atan,
          "exp": math.exp,
          "abs": abs}
def _atan2(y, x):
    # On its branch cut (y = +-0, x <= 0) the value depends on the sign of a
    # zero, which CasADi's algebra does not keep (-(0.0) folds to 0.0): no
    # reference value there.
    if y == 0 and x <= 0:
        raise ValueError("atan2 on its branch cut")
    return math.atan2(y, x)


_BINARY = {"+": lambda a, b: a + b, "-": lambda a, b: a - b, "*": lambda a, b: a * b}


def _leaf():
    numbers = st.floats(min_value=-100, max_value=100, allow_nan=False).map(
        lambda v: (repr(v), lambda t, v=v: v))
    return st.one_of(st.just(("t", lambda t: t)), st.just(("pi", lambda t: math.pi)), numbers)


def _extend(children):
    unary = st.tuples(st.sampled_from(sorted(_UNARY)), children).map(
        lambda p: (f"{p[0]}({p[1][0]})", lambda t, f=_UNARY[p[0]], g=p[1][1]: f(g(t))))
    binary = st.tuples(children, st.sampled_from(sorted(_BINARY)), children).map(
        lambda p: (f"({p[0][0]}) {p[1]} ({p[2][0]})",
                   lambda t, f=_BINARY[p[1]], a=p[0][1], b=p[2][1]: f(a(t), b(t))))
    power = st.tuples(children, st.integers(min_value=0, max_value=4)).map(
        lambda p: (f"({p[0][0]})**{p[1]}", lambda t, a=p[0][1], n=p[1]: a(t) ** n))
    two = st.tuples(st.sampled_from(["min", "max", "atan2"]), children, children).map(
        lambda p: (f"{p[0]}({p[1][0]}, {p[2][0]})",
                   lambda t, f={"min": min, "max": max, "atan2": _atan2}[p[0]],
                   a=p[1][1], b=p[2][1]: f(a(t), b(t))))
    negative = children.map(lambda c: (f"-({c[0]})", lambda t, a=c[1]: -a(t)))
    return st.one_of(unary, binary, power, two, negative)


_TREES = st.recursive(_leaf(), _extend, max_leaves=12)


# derandomize: the same examples on every run, so CI cannot differ from a developer's run.
@settings(max_examples=150, deadline=2000, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(tree=_TREES, t=st.floats(min_value=0.0, max_value=10.0))
def test_expression_parser_agrees_with_reference_evaluation(tree, t):
    text, evaluate = tree
    try:
        expected = evaluate(t)
    except (OverflowError, ValueError, ZeroDivisionError):
        return
    if len(text) > MAX_LENGTH or not math.isfinite(expected) or abs(expected) > 1e12:
        return
    symbol = ca.SX.sym("t")
    value = float(ca.Function("f", [symbol], [parse(text, "reference.x", symbol)])(t))
    assert value == pytest.approx(expected, rel=1e-9, abs=1e-9), text


_TOKENS = ["t", "pi", "1", "9", "2.5", "e", "+", "-", "*", "/", "**", "(", ")", ",", ".",
           " ", "sin", "max", "__import__", "__class__", "'os'", "\"", "lambda", ":", ":=",
           "[", "]", "for", "in", "x", "gi_frame", "f_back", "f_globals", "__builtins__",
           "system", "eval", "exec", "getattr", "chr", "%", "@", "if", "else", "not", "{",
           "}", "ｔ", "\n", "\\", "#", "<", "==", "*"]


@settings(max_examples=300, deadline=2000, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(words=st.lists(st.sampled_from(_TOKENS), max_size=40))
def test_expression_parser_never_executes_and_always_answers(words):
    text = "".join(words)
    try:
        value = _parse_watched(text)
    except ExpressionError as error:
        assert str(error).startswith("reference.x = ")
    else:
        assert isinstance(value, ca.SX)
    assert _WATCH["events"] == []


def test_expression_parser_audit_hook_sees_eval():
    """The watch used above would catch an eval-based parser."""
    _WATCH["on"], _WATCH["events"] = True, []
    try:
        eval("1 + 1")  # noqa: S307 -- the point: prove the hook fires on exec
    finally:
        _WATCH["on"] = False
    assert "exec" in _WATCH["events"]


@pytest.mark.parametrize("text, column, fragment", [
    ("__import__('os').system('true')", 1, "only the listed functions"),
    ("__import__('os')", 1, "unknown function '__import__'"),
    ("().__class__.__base__", 1, "attribute"),
    ("(x for x in (1,)).gi_frame.f_back", 1, "attribute"),
    ("lambda: 1", 1, "lambda"),
    ("[x for x in (1, 2)]", 1, "comprehension"),
    ("t + (y := 2)", 6, ":="),
    ("'__imp' + 'ort__'", 1, "string"),
    ("t + 9**9**9", 8, "exponent"),
    ("t**65", 4, "exponent 65"),
    ("sin(t)[0]", 1, "subscript"),
    ("getattr(t, 'x')", 1, "unknown function 'getattr'"),
    ("t + x", 5, "unknown name 'x'"),
    ("sin(t, t)", 1, "takes 1 argument"),
    ("1e999 * t", 1, "number too large"),
    ("  t + )", 7, "unmatched ')'"),
    ("t + ｔ", 5, "character"),
])
def test_expression_parser_refuses_with_column(text, column, fragment):
    with pytest.raises(ExpressionError) as caught:
        _parse_watched(text)
    message = str(caught.value)
    assert message.startswith("reference.x = ")
    assert f"column {column}:" in message, message
    assert fragment in message, message
    assert "\n" not in message
    assert _WATCH["events"] == []


def test_expression_parser_bounds_length_and_depth():
    with pytest.raises(ExpressionError, match="at most 1000"):
        parse("t+" * 600 + "t", "reference.y", ca.SX.sym("t"))
    with pytest.raises(ExpressionError, match="nested"):
        parse("sin(" * 60 + "t" + ")" * 60, "reference.y", ca.SX.sym("t"))
    assert MAX_EXPONENT >= 4


@pytest.mark.parametrize("x, y, duration, fragment", [
    ("1/t", "t", 20.0, "x_r is inf at t = 0 s"),
    ("t", "1/(t - 5)", 10.0, "y_r is inf at t = 5 s"),
    ("t", "sqrt(t)", 10.0, "d^1y_r/dt^1 is inf at t = 0 s"),
    ("log(t - 1)", "t", 10.0, "at t = 0 s"),
])
def test_expression_reference_refused_where_not_finite(x, y, duration, fragment):
    with pytest.raises(ConfigError, match="first three derivatives") as caught:
        reference.check_finite(x, y, duration)
    assert fragment in str(caught.value), str(caught.value)
    with pytest.raises(ConfigError):
        config.from_mapping({"scenario": {"trajectory": "expression", "duration": duration},
                             "reference": {"x": x, "y": y}})


def test_expression_reference_matches_builtin_eight():
    """The parsed eight is the built-in one (an independent symbolic path)."""
    text_x = "5*sin(2*pi/60*t)"
    text_y = "5*sin(2*pi/60*t)*cos(2*pi/60*t)"
    parsed, builtin = reference.from_expressions(text_x, text_y), reference.eight()
    for t in (0.0, 3.3, 17.0, 59.9):
        assert [float(v) for v in ca.vertsplit(parsed(t))] == pytest.approx(
            [float(v) for v in ca.vertsplit(builtin(t))], rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("x, y, duration, points, fragment", [
    # v_r = 1 + 600 t on t = 0, 1, 2, 3, 4 s: first above 1000 at t = 2 s.
    ("t + 300*t*t", "0", 4.0, 5, "v_r is 1201 at t = 2 s"),
    # 3 t passes pi between the grid points t = 1.04 and 1.06 s (step 0.02 s).
    ("atan2(sin(3*t), cos(3*t))", "t", 2.0, 101, "between t = 1.04 and 1.06 s"),
])
def test_expression_reference_refusal_names_the_first_failing_time(x, y, duration, points,
                                                                    fragment):
    with pytest.raises(ConfigError) as caught:
        reference.check_finite(x, y, duration, points=points)
    assert fragment in str(caught.value), str(caught.value)


@pytest.mark.parametrize("x, y", [("t", "0"), ("+".join(["0.01*t"] * 42), "0"), ("0", "2*t")])
def test_expression_reference_of_a_straight_line_writes_every_entry(x, y):
    """A line's second derivatives are structural zeros; the Function's output
    must still be dense, or its C leaves those entries of the caller's array
    unwritten (a compiled rollout then read stack garbage)."""
    function = reference.from_expressions(x, y)
    assert function.sparsity_out(0).is_dense()
    assert function.nnz_out(0) == len(function(1.0).full())
