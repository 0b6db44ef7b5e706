"""The float build's own sin, cos and floor: one argument reduction, two polynomials.

The Cortex-M4F's newlib ``sinf`` and ``cosf`` reduce the argument apart, each
through ``__ieee754_rem_pio2f``, and no libm there pairs them: the step's two
angles would cost four reductions and four calls.  ``wmr_sinf`` and
``wmr_cosf`` (``generated/float/wmr_float_math.h``, rendered from
``float_math.h.j2`` with the constants below) are ``static inline`` and
straight-line, so gcc merges the sine and cosine of one angle into one
reduction and one pair of polynomials:

* k = nearest integer to x 2/pi, by truncating x 2/pi + 1/2 + :data:`BIAS`
  (positive for |x| <= FAST_LIMIT, and x is replaced by 0 beyond it, so
  the conversion is defined for every float; a multiple of 4, so the low two
  bits are the quadrant); a rounding shift (x + 1.5 2^23 - 1.5 2^23) would
  be one instruction less but ``-ffast-math`` folds it away;
* r = x - k pi/2 in three parts (Cody and Waite): the first two have few
  enough significant bits (:data:`PI_OVER_2_PARTS`) that k times each is
  exact for |k| < 2^12, which covers |x| <= :data:`FAST_LIMIT`;
* r bounded by +-:data:`REDUCED_BOUND` for Frama-C EVA only (``__FRAMAC__``),
  whose intervals do not follow the correlation of k with x: the bound holds
  for every float (``codegen/c/check_float_reduction.c`` evaluates the
  reduction on each), so the clamp never changes r and the compiled code
  leaves it out;
* sin r and cos r on [-pi/4, pi/4] by the minimax polynomials of Cephes'
  ``sinf``/``cosf`` (S. L. Moshier), then swapped and negated by quadrant.

``wmr_floorf`` truncates through ``int32_t`` below 2^23 (every float from
there on is an integer) instead of calling newlib's ``floorf``.

Beyond :data:`FAST_LIMIT` [rad] (652 turns) the result is libm's ``sinf`` or
``cosf`` of x, so every float keeps libm's accuracy there.  Inside, the
error is below :data:`ABSOLUTE_ERROR` (``tests/codegen/test_float_math.py``
measures it against numpy's double sine and cosine).
Under ``-ffast-math`` (``__FAST_MATH__``) the sine and cosine are libm's:
reassociation would merge the three parts of pi/2 into one, and the error
near |x| = FAST_LIMIT would grow past 1e-4.  sin(-x) = -sin(x) holds to the
error bound, not bit for bit (k is rounded half up), and sin(-0) is +0
(libm: -0): r + r z P(z) adds zeros of opposite signs there.
"""

from __future__ import annotations

import math

from .precision import FLOAT, Precision
from .render import banner, render

__all__ = ["ABSOLUTE_ERROR", "FAST_LIMIT", "REDUCED_BOUND", "BIAS", "PI_OVER_2_PARTS", "SINE",
           "COSINE", "header"]

#: Stated bound of |wmr_sinf(x) - sin x| and |wmr_cosf(x) - cos x| for |x| <= FAST_LIMIT
#: (sin x of the float x, exact); libm's own sinf/cosf hold it too.
ABSOLUTE_ERROR = 1e-7
#: Largest |x| [rad] the reduction handles; |k| <= FAST_LIMIT 2/pi + 1 < 2^12.
FAST_LIMIT = 4096.0
#: Bound of the reduced argument [rad] the analyser's copy clamps to: pi/4 and its rounding lie inside.
REDUCED_BOUND = 0.79
#: Added to k before the conversion so the truncated number is positive; a multiple of 4.
BIAS = 4096
#: Significant bits of the first two parts of pi/2; the third is the rest, rounded.
_PART_BITS = (8, 12)
#: Cephes sinf: sin r = r + r^3 (S0 + S1 z + S2 z^2), z = r^2, |r| <= pi/4.
SINE = (-1.6666654611e-1, 8.3321608736e-3, -1.9515295891e-4)
#: Cephes cosf: cos r = 1 - z/2 + z^2 (C0 + C1 z + C2 z^2), z = r^2, |r| <= pi/4.
COSINE = (4.166664568298827e-2, -1.388731625493765e-3, 2.443315711809948e-5)


def _significant_bits(value: float) -> int:
    mantissa, _ = math.frexp(abs(value))
    bits = 0
    while mantissa != int(mantissa):
        mantissa *= 2
        bits += 1
    return bits


def _largest_quadrant() -> int:
    """The largest |k| of an |x| <= FAST_LIMIT."""
    return math.floor(FAST_LIMIT * 2 / math.pi + 0.5)


def _parts() -> tuple[float, float, float]:
    """pi/2 = first + second + third, the first two with _PART_BITS significant bits."""
    parts, rest = [], math.pi / 2
    for bits in _PART_BITS:
        # Rounded down, so every part is positive (Cephes' own split).
        scale = 2.0 ** (bits - 1 - math.floor(math.log2(abs(rest))))
        part = math.floor(rest * scale) / scale
        if _significant_bits(part) > bits:
            raise ValueError(f"codegen.float_math: part {part!r} has more than {bits} bits")
        parts.append(part)
        rest -= part
    parts.append(FLOAT.rounded(rest))
    if min(parts) <= 0:
        raise ValueError(f"codegen.float_math: the parts of pi/2 {parts} must be positive")
    largest_k = _largest_quadrant()
    if BIAS % 4 or BIAS <= largest_k:
        raise ValueError(f"codegen.float_math: BIAS {BIAS} must be a multiple of 4 above {largest_k}")
    for part, bits in zip(parts, _PART_BITS):
        if largest_k.bit_length() + bits > 24:
            raise ValueError(f"codegen.float_math: k * {part!r} is not exact for |k| <= {largest_k}")
    return tuple(parts)


#: pi/2 in three parts (Cody and Waite).
PI_OVER_2_PARTS = _parts()


def header(precision: Precision = FLOAT) -> str:
    """:attr:`Precision.own_math_header` (the functions of :attr:`Precision.own_math`):
    the banner, then the filled template."""
    literal = precision.literal

    def rounded(value: float) -> str:
        return literal(precision.rounded(value))

    values = {
        "fast_limit": literal(FAST_LIMIT), "fast_limit_text": f"{FAST_LIMIT:g}",
        "zero": literal(0.0), "bias": BIAS,
        "reduced_bound": literal(REDUCED_BOUND), "reduced_bound_text": f"{REDUCED_BOUND:g}",
        "bias_half": literal(BIAS + 0.5), "bias_float": literal(BIAS),
        "two_over_pi": rounded(2 / math.pi),
        "parts": [rounded(p) for p in PI_OVER_2_PARTS],
        "sine": [rounded(c) for c in SINE], "cosine": [rounded(c) for c in COSINE],
        "half": literal(0.5), "one": literal(1.0), "integral_from": literal(2.0 ** 23),
        "largest_quadrant": _largest_quadrant(),
    }
    return banner(f"the float build's sin, cos and floor ({precision.own_math_header})",
                  ["codegen/float_math.py (constants), template codegen/templates/float_math.h.j2"],
                  precision) + render("float_math.h.j2", **values)
