"""The float build uses float math only: host and Cortex-M4F object symbols."""

from __future__ import annotations

import pytest

from wmr_asmc.codegen import compile as build
from wmr_asmc.codegen import emit
from wmr_asmc.codegen.precision import FLOAT

DOUBLE_LIBM = {"sin", "cos", "tan", "atan2", "atan", "asin", "acos", "sqrt", "fabs", "fmin",
               "fmax", "pow", "exp", "log", "sincos", "floor", "ceil", "fmod", "hypot"}


@pytest.fixture(scope="module")
def sources():
    return (build.function_sources("float")
            + [p for p in build.api_sources("float") if p.name.endswith("_controller.c")])


def test_codegen_float_host_objects_call_no_double_math(sources, tmp_path):
    objects = build.compile_objects(sources, tmp_path, "float")
    needed = build.undefined_symbols(objects)
    assert needed & DOUBLE_LIBM == set()
    # the float forms are what is called (gcc pairs sinf/cosf of one angle into sincosf)
    assert "atan2f" in needed and ({"sinf", "cosf"} <= needed or "sincosf" in needed)
    # And the double build does call the double forms (the check can see them).
    double_objects = build.compile_objects(build.function_sources("double"), tmp_path, "double")
    called = build.undefined_symbols(double_objects)
    assert "atan2" in called and ({"sin", "cos"} <= called or "sincos" in called)


def test_codegen_float_cortex_m4_objects_have_no_double_arithmetic(sources, tmp_path):
    objects = build.compile_objects(sources, tmp_path, "float", compiler="arm-none-eabi-gcc",
                                    extra=tuple(build.ARM_FLAGS))
    needed = build.undefined_symbols(objects, nm="arm-none-eabi-nm")
    assert [s for s in needed if s.startswith("__aeabi_d")] == []
    assert needed & DOUBLE_LIBM == set()


def test_codegen_float_rewrite_leaves_no_double_literal_or_call():
    text = emit.to_float("a=sin(b)*2.+fmax(c, 1.5e-03);\nx=atan2(y, z);", "example")
    assert text == "a=sinf(b)*2.f+fmaxf(c, 1.5e-03f);\nx=atan2f(y, z);"
    with pytest.raises(ValueError, match="lgamma"):
        emit.to_float("a=lgamma(b);", "example.c")


def test_codegen_float_own_math_replaces_libm_and_includes_its_header():
    text = emit.to_float("#include <math.h>\na=sin(b)+cos(b)*floor(c)+sqrt(d);", "example.c",
                         FLOAT.own_math)
    assert text == "#include <math.h>\na=wmr_sinf(b)+wmr_cosf(b)*wmr_floorf(c)+sqrtf(d);"
    included = emit.include_own_math(text, FLOAT, "example.c")
    assert included.startswith(f'#include <math.h>\n#include "{FLOAT.own_math_header}"\n')
    assert emit.include_own_math("a=sqrtf(d);", FLOAT, "example.c") == "a=sqrtf(d);"
    with pytest.raises(ValueError, match="example.c"):
        emit.include_own_math("a=wmr_sinf(b);", FLOAT, "example.c")
