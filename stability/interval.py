"""Interval arithmetic over a CasADi SX expression graph, with outward rounding.

:class:`IntervalFunction` walks the instruction list of an SX Function (the
same graph the checks differentiate and the generated C evaluates) and
propagates, for many boxes at once, an interval [lo, hi] through every
instruction.  Rounding is outward: every rounded result is moved one unit in
the last place away from the interval (IEEE-754 basic operations are correctly
rounded to nearest, so one ulp encloses the exact result); the library's
sin, cos, exp and log are moved four ulp, which covers their documented
worst-case error in glibc.  The result therefore contains the exact real value
of the expression for every point of the box.

:meth:`IntervalFunction.upper_bound` adds the mean-value form
f(X) in f(c) + grad f(X) (X - c), with the gradient enclosed by the same
evaluator over CasADi's own reverse-mode gradient graph: plain intervals lose
the cancellations of the closed loop (v_c' - E E^-1 v_c'); the gradient does
not, because reverse mode sums those contributions at the shared node first.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

__all__ = ["IntervalFunction", "UnsupportedOperation"]

_UP, _DOWN = np.inf, -np.inf


class UnsupportedOperation(ValueError):
    """The graph holds an operation this evaluator has no enclosure for."""


def _out(lo, hi, ulps=1):
    """Widen by ``ulps`` units in the last place outward."""
    for _ in range(ulps):
        lo, hi = np.nextafter(lo, _DOWN), np.nextafter(hi, _UP)
    return lo, hi


def _mul(a, b, c, d):
    products = np.stack([a * c, a * d, b * c, b * d])
    # 0 * inf is NaN in IEEE; as an enclosure of a product with a zero factor it is 0.
    products = np.where(np.isnan(products), 0.0, products)
    return _out(products.min(axis=0), products.max(axis=0))


def _div(a, b, c, d):
    straddles = (c <= 0) & (d >= 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        low, high = _out(*_reciprocal_bounds(c, d))
        lo, hi = _mul(a, b, low, high)
    return np.where(straddles, -np.inf, lo), np.where(straddles, np.inf, hi)


def _reciprocal_bounds(c, d):
    return 1.0 / d, 1.0 / c


def _square(a, b):
    low, high = np.minimum(a * a, b * b), np.maximum(a * a, b * b)
    low = np.where((a <= 0) & (b >= 0), 0.0, low)
    lo, hi = _out(low, high)
    return np.maximum(lo, 0.0), hi


def _cosine(a, b):
    """cos over [a, b]: the ends, and +-1 where a multiple of pi lies inside."""
    width = b - a
    ends_lo = np.minimum(np.cos(a), np.cos(b))
    ends_hi = np.maximum(np.cos(a), np.cos(b))
    lo, hi = _out(ends_lo, ends_hi, 4)
    # Extrema at k pi; the test is widened so a rounded end cannot hide one.
    slack = 1e-12 * (1 + np.abs(a) + np.abs(b))
    first = np.ceil((a - slack) / math.pi)
    last = np.floor((b + slack) / math.pi)
    has_even = _contains_parity(first, last, 0)
    has_odd = _contains_parity(first, last, 1)
    hi = np.where(has_even | (width >= 2 * math.pi), 1.0, hi)
    lo = np.where(has_odd | (width >= 2 * math.pi), -1.0, lo)
    return np.maximum(lo, -1.0), np.minimum(hi, 1.0)


def _contains_parity(first, last, parity):
    """Whether an integer k with k mod 2 == parity lies in [first, last]."""
    start = first + np.mod(first - parity, 2)
    return start <= last


def _sine(a, b):
    """sin x = cos(x - pi/2); the shift is rounded, so widened by an ulp of it."""
    shift = math.pi / 2
    lo, hi = _out(a - shift, b - shift, 2)
    return _cosine(lo, hi)


def _monotone(function, a, b, ulps=4):
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        return _out(function(a), function(b), ulps)


def _truth(a, b):
    """{0,1}-interval of 'x != 0' over [a, b]."""
    certain = (a > 0) | (b < 0)
    impossible = (a == 0) & (b == 0)
    return np.where(certain, 1.0, 0.0), np.where(impossible, 0.0, 1.0)


def _hull(a, b, c, d):
    return np.minimum(a, c), np.maximum(b, d)


def _binary(op, a, b, c, d):
    if op == ca.OP_ADD:
        return _out(a + c, b + d)
    if op == ca.OP_SUB:
        return _out(a - d, b - c)
    if op == ca.OP_MUL:
        return _mul(a, b, c, d)
    if op == ca.OP_DIV:
        return _div(a, b, c, d)
    if op == ca.OP_FMIN:
        return np.minimum(a, c), np.minimum(b, d)
    if op == ca.OP_FMAX:
        return np.maximum(a, c), np.maximum(b, d)
    if op == ca.OP_LT:          # x < y
        return np.where(b < c, 1.0, 0.0), np.where(a >= d, 0.0, 1.0)
    if op == ca.OP_LE:          # x <= y
        return np.where(b <= c, 1.0, 0.0), np.where(a > d, 0.0, 1.0)
    if op == ca.OP_EQ:
        point = (a == b) & (c == d) & (a == c)
        disjoint = (b < c) | (d < a)
        return np.where(point, 1.0, 0.0), np.where(disjoint, 0.0, 1.0)
    if op == ca.OP_NE:
        point = (a == b) & (c == d) & (a == c)
        disjoint = (b < c) | (d < a)
        return np.where(disjoint, 1.0, 0.0), np.where(point, 0.0, 1.0)
    if op == ca.OP_AND:
        (p, q), (r, t) = _truth(a, b), _truth(c, d)
        return np.minimum(p, r), np.minimum(q, t)
    if op == ca.OP_OR:
        (p, q), (r, t) = _truth(a, b), _truth(c, d)
        return np.maximum(p, r), np.maximum(q, t)
    if op == ca.OP_IF_ELSE_ZERO:   # condition ? value : 0
        p, q = _truth(a, b)
        lo = np.where(p == 1, c, np.where(q == 0, 0.0, np.minimum(c, 0.0)))
        hi = np.where(p == 1, d, np.where(q == 0, 0.0, np.maximum(d, 0.0)))
        return lo, hi
    if op == ca.OP_POW:
        if not np.all((a == b) & (c == d)):
            raise UnsupportedOperation("pow of a non-degenerate interval")
        return _out(a ** c, b ** d, 4)
    raise UnsupportedOperation(f"binary CasADi operation {op}")


def _unary(op, a, b):
    if op == ca.OP_ASSIGN:
        return a, b
    if op == ca.OP_NEG:
        return -b, -a
    if op == ca.OP_TWICE:
        return 2 * a, 2 * b          # exact
    if op == ca.OP_SQ:
        return _square(a, b)
    if op == ca.OP_FABS:
        straddles = (a <= 0) & (b >= 0)
        low = np.where(straddles, 0.0, np.minimum(np.abs(a), np.abs(b)))
        return low, np.maximum(np.abs(a), np.abs(b))
    if op == ca.OP_SIN:
        return _sine(a, b)
    if op == ca.OP_COS:
        return _cosine(a, b)
    if op == ca.OP_SQRT:
        lo, hi = _monotone(np.sqrt, np.maximum(a, 0.0), b, 1)
        return np.maximum(lo, 0.0), hi
    if op == ca.OP_EXP:
        lo, hi = _monotone(np.exp, a, b)
        return np.maximum(lo, 0.0), hi
    if op == ca.OP_LOG:
        return _monotone(np.log, a, b)
    if op == ca.OP_TANH:
        lo, hi = _monotone(np.tanh, a, b)
        return np.maximum(lo, -1.0), np.minimum(hi, 1.0)
    if op == ca.OP_INV:
        return _div(np.ones_like(a), np.ones_like(b), a, b)
    if op == ca.OP_SIGN:
        return np.sign(a), np.sign(b)
    if op == ca.OP_NOT:
        p, q = _truth(a, b)
        return 1.0 - q, 1.0 - p
    raise UnsupportedOperation(f"unary CasADi operation {op}")


_UNARY = {ca.OP_ASSIGN, ca.OP_NEG, ca.OP_TWICE, ca.OP_SQ, ca.OP_FABS, ca.OP_SIN, ca.OP_COS,
          ca.OP_SQRT, ca.OP_EXP, ca.OP_LOG, ca.OP_TANH, ca.OP_INV, ca.OP_SIGN, ca.OP_NOT}


#: Pseudo-operation: a tie share (see :class:`_Program`).
_TIE_SHARE = -1


class _Program:
    """The instruction list of one SX Function, ready to run on interval arrays."""

    def __init__(self, function: ca.Function):
        if not function.is_a("SXFunction"):
            function = function.expand()
        self.function = function
        self.work = function.sz_w()
        self.steps = []
        # Registers holding a comparison, or a sum of two comparisons: CasADi's
        # derivative of fmin/fmax is (y <= x) / ((y <= x) + (x <= y)), a tie
        # share in {0, 1/2, 1} whose denominator plain intervals see as [0, 2].
        kinds: dict[int, str] = {}
        for k in range(function.n_instructions()):
            op = function.instruction_id(k)
            inputs = function.instruction_input(k)
            outputs = function.instruction_output(k)
            constant = function.instruction_constant(k) if op == ca.OP_CONST else None
            if op not in (ca.OP_INPUT, ca.OP_OUTPUT, ca.OP_CONST) and op not in _UNARY:
                _binary(op, *(np.zeros(1),) * 4)      # raises on an unknown operation
            kind = None
            if op in (ca.OP_LE, ca.OP_LT):
                kind = "comparison"
            elif op == ca.OP_ADD and all(kinds.get(i) == "comparison" for i in inputs):
                kind = "comparison_sum"
            elif (op == ca.OP_DIV and kinds.get(inputs[1]) == "comparison_sum"
                  and kinds.get(inputs[0]) == "comparison"):
                op = _TIE_SHARE
            if op != ca.OP_OUTPUT:
                kinds[outputs[0]] = kind
            self.steps.append((op, tuple(inputs), tuple(outputs), constant))
        self.n_outputs = function.nnz_out(0)

    def run(self, inputs_lo: list[np.ndarray], inputs_hi: list[np.ndarray]):
        """Enclosure of output 0 (all its nonzeros), shapes (nnz_out, N)."""
        count = inputs_lo[0].shape[1]
        lo = [None] * self.work
        hi = [None] * self.work
        out_lo = np.zeros((self.n_outputs, count))
        out_hi = np.zeros((self.n_outputs, count))
        with np.errstate(invalid="ignore", over="ignore"):
            for op, inputs, outputs, constant in self.steps:
                if op == ca.OP_INPUT:
                    lo[outputs[0]] = inputs_lo[inputs[0]][inputs[1]]
                    hi[outputs[0]] = inputs_hi[inputs[0]][inputs[1]]
                elif op == ca.OP_OUTPUT:
                    if outputs[0] == 0:
                        out_lo[outputs[1]] = lo[inputs[0]]
                        out_hi[outputs[1]] = hi[inputs[0]]
                elif op == ca.OP_CONST:
                    lo[outputs[0]] = np.full(count, constant)
                    hi[outputs[0]] = lo[outputs[0]]
                elif op == _TIE_SHARE:
                    # numerator / (numerator + other) with both in {0, 1} and the
                    # sum >= 1: the value is 0, 1/2 or the numerator.
                    lo[outputs[0]] = lo[inputs[0]] / 2
                    hi[outputs[0]] = hi[inputs[0]]
                elif op in _UNARY:
                    lo[outputs[0]], hi[outputs[0]] = _unary(op, lo[inputs[0]], hi[inputs[0]])
                else:
                    lo[outputs[0]], hi[outputs[0]] = _binary(
                        op, lo[inputs[0]], hi[inputs[0]], lo[inputs[1]], hi[inputs[1]])
        # A NaN bound means the enclosure is lost (inf - inf): widen to everything.
        out_lo = np.where(np.isnan(out_lo), -np.inf, out_lo)
        out_hi = np.where(np.isnan(out_hi), np.inf, out_hi)
        return out_lo, out_hi


class IntervalFunction:
    """Enclosures of a scalar claim Function ``f(xi, gamma_star)`` over boxes of xi.

    ``gamma_star`` is a point (the claim's Gamma*), entered as a degenerate
    interval.  Boxes are given as arrays ``lower, upper`` of shape (n, N).
    """

    def __init__(self, function: ca.Function):
        self.function = function
        xi = ca.SX.sym("xi", function.size1_in(0))
        gamma_star = ca.SX.sym("gamma_star", function.size1_in(1))
        value = function(xi, gamma_star)
        self.size = xi.numel()
        self.value = _Program(ca.Function("value", [xi, gamma_star], [value]))
        self.gradient = _Program(ca.Function("gradient", [xi, gamma_star],
                                             [ca.gradient(value, xi)]))

    def _constants(self, gamma_star, count):
        gamma = np.repeat(np.asarray(gamma_star, float).reshape(-1, 1), count, axis=1)
        return gamma

    def enclose(self, lower: np.ndarray, upper: np.ndarray, gamma_star) -> tuple:
        """Natural interval extension: (lo, hi), each (N,)."""
        gamma = self._constants(gamma_star, lower.shape[1])
        lo, hi = self.value.run([lower, gamma], [upper, gamma])
        return lo[0], hi[0]

    def upper_bound(self, lower: np.ndarray, upper: np.ndarray, gamma_star):
        """Rigorous upper bound of f over each box, the smaller of the natural
        and the mean-value form, and the mean-value form's per-variable terms
        |grad_i| r_i (N, n), which say where splitting helps most."""
        gamma = self._constants(gamma_star, lower.shape[1])
        _, natural = self.value.run([lower, gamma], [upper, gamma])
        centre = lower + (upper - lower) / 2
        _, at_centre = self.value.run([centre, gamma], [centre, gamma])
        gradient_lo, gradient_hi = self.gradient.run([lower, gamma], [upper, gamma])
        magnitude = np.maximum(np.abs(gradient_lo), np.abs(gradient_hi))
        # max |x - c| over the box, rounded up: c is a rounded midpoint.
        radius = np.nextafter(np.maximum(upper - centre, centre - lower), _UP)
        with np.errstate(invalid="ignore"):
            terms = np.where(radius == 0, 0.0, magnitude * radius)
        # Each product and the sum are rounded: a relative n u of the total covers both.
        spread = terms.sum(axis=0)
        spread = spread * (1 + 4 * (self.size + 2) * np.finfo(float).eps)
        mean_value = np.nextafter(at_centre[0] + spread, _UP)
        bound = np.where(np.isnan(mean_value), natural[0], np.minimum(natural[0], mean_value))
        return bound, terms.T

    def at_point(self, point: np.ndarray, gamma_star) -> tuple[float, float]:
        """Enclosure of f at one point: the counterexample's certified value."""
        column = np.asarray(point, float).reshape(-1, 1)
        lo, hi = self.enclose(column, column, gamma_star)
        return float(lo[0]), float(hi[0])
