"""What differs between the double and the float build, as data.

Every place that writes C for one precision reads a :class:`Precision`
instead of testing ``real == "float"``: the C type, how a literal and a math
call are spelt (and which calls are the build's own), the unsigned type
holding a value's IEEE 754 bit pattern, and the compiler flags that keep the
build honest.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass, field

__all__ = ["Precision", "PRECISIONS", "DOUBLE", "FLOAT"]


@dataclass(frozen=True)
class Precision:
    """One floating-point build of the generated C (``generated/<name>/``)."""

    #: Directory under generated/ and the value of ``-DWMR_REAL``.
    name: str
    #: C type of every real (``casadi_real``, the typed API's vectors).
    c_type: str
    #: Suffix of a floating literal: ``""`` (``2.0``) or ``"f"`` (``2.0f``).
    literal_suffix: str
    #: Suffix of a <math.h> call: ``""`` (``sin``) or ``"f"`` (``sinf``).
    math_suffix: str
    #: Unsigned C type as wide as one real, for reading its bit pattern.
    bits_type: str
    #: Width of one real [bit].
    bits_width: int
    #: ``struct`` format of one real (little-endian), to round a value as C does.
    struct_format: str
    #: ``struct`` format of the unsigned integer of the same width.
    bits_struct_format: str
    #: <float.h> test that the type is IEEE 754 binary32/binary64.
    ieee_test: str
    #: Extra warnings of every build of this precision (float: no silent double).
    strict_flags: tuple[str, ...]
    #: C99 math function -> the build's own, inline in :attr:`own_math_header`
    #: (float: sin, cos and floor, codegen/float_math.py); the others are libm's.
    #: The double build has none: its period then rounds every sine as CasADi's
    #: own evaluation does, and the tests compare the two to the bit.
    own_math: dict[str, str] = field(default_factory=dict, hash=False)
    #: The generated header that defines :attr:`own_math` ("" if none).
    own_math_header: str = ""

    def literal(self, value: float) -> str:
        """``value`` as a C literal of this type (``1.0``, ``1.0f``, ``1e-06f``)."""
        text = repr(float(value))
        if "e" not in text and "." not in text:
            text += ".0"
        return text + self.literal_suffix

    def bits(self, value: float) -> int:
        """IEEE 754 bit pattern of ``value`` rounded to this type (as a C literal rounds it)."""
        return struct.unpack(self.bits_struct_format, struct.pack(self.struct_format, value))[0]

    def rounded(self, value: float) -> float:
        """``value`` rounded to nearest in this type (as a C literal rounds it)."""
        return struct.unpack(self.struct_format, struct.pack(self.struct_format, value))[0]

    def next_up(self, value: float) -> float:
        """The least value of this type above ``value`` (which must be of this type)."""
        if value == 0:
            return struct.unpack(self.struct_format, struct.pack(self.bits_struct_format, 1))[0]
        step = 1 if value > 0 else -1
        return struct.unpack(self.struct_format,
                             struct.pack(self.bits_struct_format, self.bits(value) + step))[0]

    def inward(self, low: float, high: float) -> tuple[float, float]:
        """The bounds of [low, high] as values of this type inside it (low rounded
        up, high down), so a value of this type passes a test against them
        exactly when it lies in the real interval [low, high]."""
        first, last = self.rounded(low), self.rounded(high)
        if first < low:
            first = self.next_up(first)
        if last > high:
            last = -self.next_up(-last)
        return first, last

    def bits_literal(self, pattern: int) -> str:
        """A bit pattern as an unsigned C constant of :attr:`bits_type`."""
        if self.bits_width == 32:
            return f"0x{pattern:08X}u"
        return f"UINT64_C(0x{pattern:0{self.bits_width // 4}X})"


DOUBLE = Precision(name="double", c_type="double", literal_suffix="", math_suffix="",
                   bits_type="uint64_t", bits_width=64, struct_format="<d",
                   bits_struct_format="<Q", ieee_test="DBL_MANT_DIG == 53 && DBL_MAX_EXP == 1024",
                   strict_flags=())
FLOAT = Precision(name="float", c_type="float", literal_suffix="f", math_suffix="f",
                  bits_type="uint32_t", bits_width=32, struct_format="<f",
                  bits_struct_format="<I", ieee_test="FLT_MANT_DIG == 24 && FLT_MAX_EXP == 128",
                  strict_flags=("-Wdouble-promotion",),
                  own_math={"sin": "wmr_sinf", "cos": "wmr_cosf", "floor": "wmr_floorf"},
                  own_math_header="wmr_float_math.h")

#: Every build, by directory name, double first.
PRECISIONS = {precision.name: precision for precision in (DOUBLE, FLOAT)}
