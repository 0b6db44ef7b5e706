"""C source of one CasADi Function, in double or float, with the project banner.

CasADi writes the C; this module only

* applies CasADi's common-subexpression elimination first (``cse``), which
  merges repeated identical subexpressions (the same ``sin``/``cos`` of one
  angle written several times by the chain rule) without reordering any
  arithmetic, so the values are the same bits as the uncompressed Function;
* prints an SX Function's statements itself, from CasADi's instruction
  list (:mod:`codegen.straight_line`: booleans as ``int``, one selection per
  ``if_else``), in CasADi's order and to the same bits;
* marks every function parameter as used (CasADi's entry points take
  ``iw``, ``w`` and ``mem`` whether they need them or not, which
  ``-Wextra -Werror`` rejects);
* writes CasADi's ``casadi_fmin``/``casadi_fmax`` as comparisons instead of
  libm calls (:func:`inline_min_max`);
* includes the Function's own header in its source and gives CasADi's
  internal helpers (``casadi_fmax``, ...) internal linkage, so every external
  definition has a prototype (``-Wmissing-prototypes``);
* for the float build, rewrites the double math calls and literals CasADi
  still emits (``sin``, ``2.``) into their float forms (``sinf``, ``2.f``),
  or the build's own (``wmr_sinf``, codegen/float_math.py), so no double
  arithmetic is left.  A math function this module does not
  know stops the generation instead of slipping a double call through.
"""

from __future__ import annotations

import re
import tempfile
from pathlib import Path

import casadi as ca

from . import straight_line
from .precision import PRECISIONS, Precision
from .render import banner, render
from .model_hash import FUNCTION_SOURCE

__all__ = ["PRECISIONS", "FLOAT_MATH", "function_banner", "compress", "function_sources",
           "to_float", "mark_parameters_used", "inline_min_max",
           "use_arguments_directly", "include_own_header", "include_own_math",
           "uses_own_math", "inline_function", "internal_helpers"]

#: C99 <math.h> double function -> its float counterpart.
FLOAT_MATH = {name: name + "f" for name in (
    "sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh",
    "exp", "log", "sqrt", "fabs", "fmin", "fmax", "pow", "floor", "ceil", "fmod",
    "copysign", "round", "trunc", "erf", "expm1", "log1p", "hypot")}

#: Identifiers followed by "(" that are not math calls.
_NOT_MATH = {"if", "for", "while", "switch", "return", "sizeof", "defined", "int",
             "void", "casadi_real", "casadi_int", "CASADI_PREFIX",
             "CASADI_NAMESPACE_CONCAT", "_CASADI_NAMESPACE_CONCAT"}

# A floating literal as CasADi prints it: 2. 0.5 1.0471975511965976e-01 1e-10.
_FLOAT_LITERAL = re.compile(
    r"(?<![\w.])((?:\d+\.\d*|\.\d+)(?:[eE][+-]?\d+)?|\d+[eE][+-]?\d+)(?![\w.])")
_CALL = re.compile(r"\b([A-Za-z_]\w*)\s*\(")
_DEFINITION = re.compile(r"^(?P<head>[A-Za-z_][\w \*]*?\b\w+)\((?P<params>[^()]*)\)\s*\{\s*$")


def function_banner(function: ca.Function, precision: Precision, what: str) -> str:
    """The banner of a Function's C: it names the Function and its signature."""
    source = f"{FUNCTION_SOURCE}{function.name()} of model.catalog.build_all()"
    return banner(what, [source, _signature(function)], precision)


def _signature(function: ca.Function) -> str:
    inputs = ",".join(f"{function.name_in(i)}[{function.numel_in(i)}]"
                      for i in range(function.n_in()))
    outputs = ",".join(f"{function.name_out(i)}[{function.numel_out(i)}]"
                       for i in range(function.n_out()))
    return f"{function.name()}:({inputs})->({outputs})"


def compress(function: ca.Function) -> ca.Function:
    """The same Function (name, inputs, outputs) with common subexpressions merged.

    A Function of calls (the closed-loop period: Switches over blocks of plant
    steps) keeps its structure; its scalar parts are merged where they are built."""
    if not function.is_a("SXFunction"):
        return function
    inputs = function.sx_in()
    return ca.Function(function.name(), inputs, function.call(inputs),
                       function.name_in(), function.name_out(), {"cse": True})


def mark_parameters_used(source: str) -> str:
    """Insert ``(void)name;`` for every parameter of every function definition."""
    lines = source.split("\n")
    result = []
    for line in lines:
        result.append(line)
        match = _DEFINITION.match(line)
        if not match or match.group("params").strip() in ("", "void"):
            continue
        names = [re.findall(r"\w+", part)[-1] for part in match.group("params").split(",")]
        result.append("  " + " ".join(f"(void){name};" for name in names))
    return "\n".join(result)


def to_float(source: str, origin: str, own: dict[str, str] | None = None) -> str:
    """Float math all the way: ``sin`` -> ``sinf``, ``2.`` -> ``2.f``.

    ``own`` maps a C99 function to the build's own float one instead
    (``sin`` -> ``wmr_sinf``, :attr:`Precision.own_math`).

    Raises
    ------
    ValueError
        naming ``origin`` and the call, if an unknown function is called.
    """
    declared = set(re.findall(r"\b(?:casadi_real|int|void|casadi_int)\s*\**\s*(\w+)\s*\(", source))
    code = re.sub(r"/\*.*?\*/", "", source, flags=re.S)
    code = "\n".join(line for line in code.split("\n") if not line.lstrip().startswith("#"))
    for call in set(_CALL.findall(code)):
        if call in FLOAT_MATH or call in FLOAT_MATH.values() or call in _NOT_MATH:
            continue
        if call in declared or call.startswith(("casadi_", "CASADI_")) or call.startswith("wmr_"):
            continue
        raise ValueError(f"{origin}: call to {call}() has no float form in codegen.emit.FLOAT_MATH")
    calls = {**FLOAT_MATH, **(own or {})}
    source = _CALL.sub(lambda m: calls[m.group(1)] + "(" if m.group(1) in calls
                       else m.group(0), source)
    return _FLOAT_LITERAL.sub(lambda m: m.group(1) + "f", source)


def _casadi_code(function: ca.Function, precision: Precision) -> tuple[str, str]:
    options = {"with_header": True, "casadi_int": "int", "casadi_real": precision.c_type}
    with tempfile.TemporaryDirectory() as folder:
        generator = ca.CodeGenerator(f"{function.name()}.c", options)
        generator.add(function)
        generator.generate(str(Path(folder)) + "/")
        source = (Path(folder) / f"{function.name()}.c").read_text()
        header = (Path(folder) / f"{function.name()}.h").read_text()
    return source, header


def inline_min_max(source: str) -> str:
    """CasADi's casadi_fmin/fmax call the C99 libm fmin/fmax, which are real calls
    on x86-64 and on the Cortex-M4 (no instruction without -ffinite-math-only):
    they return :func:`codegen.straight_line.min_max` instead, which inlines
    to a few instructions."""
    for name in ("fmax", "fmin"):
        call = f"  return {name}(x, y);"
        if source.count(call) > 1:
            raise ValueError(f"codegen.emit: unexpected CasADi {name} template")
        source = source.replace(call, f"  return {straight_line.min_max(name, 'x', 'y')};")
    return source


_INPUT_READ = re.compile(r"arg\[(\d+)\]\? arg\[\1\]\[(\d+)\] : 0")
_OUTPUT_WRITE = re.compile(r"if \(res\[(\d+)\]!=0\) (res\[\1\]\[\d+\]=)")


def use_arguments_directly(source: str) -> str:
    """``arg[i]? arg[i][j] : 0`` -> ``arg[i][j]``, ``if (res[i]!=0) res[i][j]=`` -> ``res[i][j]=``.

    CasADi lets a caller pass NULL for an input it means as zero or an output
    it does not want, and tests the pointer at every access.  Those tests
    split the body into many basic blocks, which, besides their own cost,
    keep gcc from pairing sin and cos of one angle into one sincos call.
    Every caller here (typed API, C simulator, tests) passes every argument,
    so the generated entry points require all pointers non-NULL (stated in
    generated/README.md); the typed API is the interface that checks.
    """
    return _OUTPUT_WRITE.sub(r"\2", _INPUT_READ.sub(r"arg[\1][\2]", source))


_VISIBILITY = "/* Symbol visibility in DLLs */"
_MATH_INCLUDE = "#include <math.h>"
# A helper's definition or declaration at file level: a type, then casadi_<name>(.
_HELPER = re.compile(r"^((?:const )?(?:casadi_real|casadi_int|int|void)\s*\**\s*casadi_\w+\()",
                     re.M)


def include_own_header(source: str, name: str) -> str:
    """Include ``<name>.h`` before CasADi's entry points, so each has its prototype."""
    if source.count(_VISIBILITY) != 1:
        raise ValueError(f"codegen.emit: {name}.c: CasADi layout changed (no single "
                         f"{_VISIBILITY!r} line to include the header before)")
    return source.replace(_VISIBILITY, render("own_header.c.j2", name=name) + _VISIBILITY)


def uses_own_math(source: str, precision: Precision) -> bool:
    """Whether ``source`` calls one of the build's own math functions."""
    return any(re.search(rf"\b{own}\(", source) for own in precision.own_math.values())


def include_own_math(source: str, precision: Precision, origin: str) -> str:
    """Include :attr:`Precision.own_math_header` after ``<math.h>`` where one of
    the build's own math functions is called."""
    if not uses_own_math(source, precision):
        return source
    if source.count(_MATH_INCLUDE) != 1:
        raise ValueError(f"codegen.emit: {origin}: CasADi layout changed (no single "
                         f"{_MATH_INCLUDE!r} line to include {precision.own_math_header} after)")
    return source.replace(_MATH_INCLUDE,
                          f'{_MATH_INCLUDE}\n#include "{precision.own_math_header}"')


def internal_helpers(source: str) -> str:
    """``static`` on CasADi's file-level helpers (``casadi_<name>``, not the entry points).

    CasADi defines its helpers (``casadi_fmax``, ``casadi_fabs``, ...) with
    external linkage and no prototype; they are used only inside the file."""
    return _HELPER.sub(r"static \1", source)


def inline_function(function: ca.Function, precision: Precision, origin: str) -> str:
    """:func:`codegen.straight_line.inline_function` of ``function`` (compressed)
    in ``precision``: float math all the way in the float build."""
    text = straight_line.inline_function(compress(function), precision.c_type)
    return to_float(text, origin, precision.own_math) if precision.math_suffix else text


def function_sources(function: ca.Function, precision: Precision,
                     straight: bool = True) -> dict[str, str]:
    """``{"<name>.c": text, "<name>.h": text}`` for one Function and precision.

    An SXFunction's body is :func:`codegen.straight_line.body` unless
    ``straight`` is False (CasADi's own statements: the tests' reference)."""
    name = function.name()
    compressed = compress(function)
    source, header = _casadi_code(compressed, precision)
    what = "CasADi C of the Function (entry point, _work sizes, sparsity)"
    if straight and compressed.is_a("SXFunction"):
        source = straight_line.replace_body(source, compressed)
        what = "C of the Function (statements by codegen/straight_line.py)"
    source = use_arguments_directly(inline_min_max(mark_parameters_used(source)))
    source = include_own_header(internal_helpers(source), name)
    if precision.math_suffix:
        source = include_own_math(to_float(source, f"{name}.c", precision.own_math), precision,
                                  f"{name}.c")
        header = to_float(header, f"{name}.h")
    return {
        f"{name}.c": function_banner(function, precision, what) + source,
        f"{name}.h": function_banner(function, precision, "declarations of the Function's C API")
        + render("function_header.h.j2", guard=f"WMR_GENERATED_{name.upper()}_H", casadi=header),
    }
