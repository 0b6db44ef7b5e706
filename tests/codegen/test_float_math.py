"""The float build's own sine, cosine and floor (codegen/float_math.py) against numpy's.

The arguments: uniform over [-FAST_LIMIT, FAST_LIMIT], every float near each
multiple of pi/2 there (where a reduction loses most), small ones, the limit
itself, and beyond it, where libm's value must come back bit for bit.  The
reference is numpy's float64 sin/cos of the same float32 argument, an
independent path from both the polynomials and newlib/glibc's float libm.
The program is built with the sanitizers (float-cast-overflow included), so a
conversion out of range (or any other undefined behaviour) in the header
fails the test too; a copy of the header without the argument's clamp shows
that the sanitizer does see one.  A build with -ffast-math must hold the same
bound (it takes libm's sine and cosine).  The reduced argument is checked on
every float of the fast range, against the bound only the analyser's copy
clamps to.
"""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

from wmr_asmc.codegen import compile as build
from wmr_asmc.codegen import float_math
from wmr_asmc.codegen.precision import FLOAT

MAIN = build.CHECK_PROGRAMS / "check_float_math.c"
REDUCTION = build.CHECK_PROGRAMS / "check_float_reduction.c"


def _runner(program):
    def run(arguments: np.ndarray) -> np.ndarray:
        done = subprocess.run([str(program)], input=arguments.astype("<f4").tobytes(),
                              capture_output=True, check=True)
        return np.frombuffer(done.stdout, dtype="<f4").reshape(-1, 5)
    return run


@pytest.fixture(scope="module")
def evaluate(tmp_path_factory):
    return _runner(build.compile_program(
        MAIN, [], tmp_path_factory.mktemp("float_math") / "check", "float", sanitize=True))


def _inside() -> np.ndarray:
    limit = float_math.FAST_LIMIT
    generator = np.random.default_rng(20261224)
    uniform = generator.uniform(-limit, limit, 200_000)
    small = generator.uniform(-1.0, 1.0, 20_000)
    k = np.arange(-int(limit * 2 / np.pi), int(limit * 2 / np.pi) + 1)
    nearest = (k * (np.pi / 2)).astype(np.float32)
    around = [nearest]
    up, down = nearest.copy(), nearest.copy()
    for _ in range(4):
        up, down = np.nextafter(up, np.float32(np.inf)), np.nextafter(down, np.float32(-np.inf))
        around += [up, down]
    arguments = np.concatenate([uniform, small, *around, [limit, -limit, 0.0, -0.0]])
    return arguments.astype(np.float32)


def _errors(pairs: np.ndarray, arguments: np.ndarray) -> np.ndarray:
    """|sine - sin x|, |cosine - cos x| per argument, against numpy's float64."""
    exact = arguments.astype(np.float64)
    return np.abs(pairs.astype(np.float64) - np.column_stack([np.sin(exact), np.cos(exact)]))


def test_float_math_libm_holds_the_same_bound(evaluate):
    arguments = _inside()
    libm = _errors(evaluate(arguments)[:, 2:4], arguments)
    assert libm.max() <= float_math.ABSOLUTE_ERROR      # the bound is libm's own class


@pytest.mark.parametrize("flags", [(), ("-ffast-math",)], ids=["strict", "fast-math"])
def test_float_math_sine_and_cosine_within_stated_error(flags, tmp_path):
    evaluate = _runner(build.compile_program(MAIN, [], tmp_path / "check", "float",
                                             sanitize=True, extra=flags))
    arguments = _inside()
    errors = _errors(evaluate(arguments)[:, :2], arguments)
    assert errors.max() <= float_math.ABSOLUTE_ERROR, \
        f"largest error {errors.max():.3g} at x = {arguments[errors.max(axis=1).argmax()]!r}"


def test_float_math_of_a_zero_is_zero_and_one(evaluate):
    values = evaluate(np.array([-0.0, 0.0], dtype=np.float32))
    assert values[:, 0].tolist() == [0.0, 0.0] and values[:, 1].tolist() == [1.0, 1.0]


def test_float_math_sanitizer_sees_an_unclamped_conversion(tmp_path):
    header = (build.GENERATED / "float" / FLOAT.own_math_header).read_text()
    clamp = f"    x = fabsf(x) <= {FLOAT.literal(float_math.FAST_LIMIT)} ? x : {FLOAT.literal(0.0)};\n"
    assert header.count(clamp) == 1
    (tmp_path / FLOAT.own_math_header).write_text(header.replace(clamp, ""))
    program = build.compile_program(MAIN, [], tmp_path / "check", "float", sanitize=True,
                                    extra=(f"-I{tmp_path}",))
    done = subprocess.run([str(program)], input=np.float32(1e30).tobytes(), capture_output=True)
    assert done.returncode != 0 and b"outside the range of representable values" in done.stderr, \
        done.stderr


def test_float_math_beyond_limit_is_libm_bit_for_bit(evaluate):
    limit = float_math.FAST_LIMIT
    generator = np.random.default_rng(7)
    beyond = np.concatenate([generator.uniform(limit, 1e6, 20_000),
                             -generator.uniform(limit, 1e6, 20_000),
                             [np.nextafter(np.float32(limit), np.float32(np.inf)), 1e30, -1e30]])
    values = evaluate(beyond.astype(np.float32))
    assert np.array_equal(values[:, :2].view(np.uint32), values[:, 2:4].view(np.uint32))


def test_float_math_non_finite_argument_gives_nan(evaluate):
    values = evaluate(np.array([np.inf, -np.inf, np.nan], dtype=np.float32))
    assert np.isnan(values[:, :2]).all()


def test_float_math_floor_equals_numpy_floor(evaluate):
    generator = np.random.default_rng(11)
    integral = np.float32(2.0 ** 23)
    arguments = np.concatenate([
        generator.uniform(-1e6, 1e6, 50_000), generator.uniform(-2.0, 2.0, 10_000),
        np.arange(-5.0, 5.5, 0.5), [integral, -integral, 3e38, -3e38, 1e-30, -1e-30],
        np.nextafter(np.float32([1.0, -1.0, integral, -integral]), np.float32(0.0))]
    ).astype(np.float32)
    floors = evaluate(arguments)[:, 4]
    assert np.array_equal(floors, np.floor(arguments))        # -0.0 == 0.0: the sign may differ
    assert np.isnan(evaluate(np.array([np.nan], dtype=np.float32))[0, 4])


def test_float_math_reduction_within_the_analysers_bound_for_every_argument(tmp_path):
    """Every float with |x| <= FAST_LIMIT, both signs (beyond it, and for NaN,
    the reduction takes 0: r = 0): |r| < REDUCED_BOUND, so the clamp that only
    the analyser's copy has never changes r.  The two signs run side by side."""
    program = build.compile_program(REDUCTION, [], tmp_path / "reduce", "float")
    limit = int(np.float32(float_math.FAST_LIMIT).view(np.uint32))
    sign = 1 << 31
    running = [subprocess.Popen([str(program), str(first), str(first + limit)],
                                stdout=subprocess.PIPE, text=True) for first in (0, sign)]
    answers = [process.communicate()[0].split() for process in running]
    assert [process.returncode for process in running] == [0, 0]
    assert [int(answer[0]) for answer in answers] == [limit + 1, limit + 1]
    largest = max(float.fromhex(answer[1]) for answer in answers)
    # The reduction does reach the quadrant's edge (pi/4 and its rounding).
    assert 0.785 < largest < float_math.REDUCED_BOUND, largest
