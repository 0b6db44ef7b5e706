"""The body of an SX Function as straight-line C, its booleans typed ``int``.

CasADi prints every instruction of an SX Function into a ``casadi_real``
work variable, the 0/1 of a comparison or of a logical operation too, and
an ``if_else(c, x, y)`` as the sum ``(c?x:0) + ((!c)?y:0)``.  On the
Cortex-M4F each such float 0/1 costs a VCMP and a VMRS, then a VMOV and a
VCVT to store it, and its use a VCMP and a VMRS more.  :func:`body` prints
the same instructions, in the same order and with the same arithmetic:

* one ``const`` variable per instruction (static single assignment), so
  gcc sees every value's one definition;
* comparisons, NOT, AND and OR as ``int`` (converted to ``casadi_real``, an
  exact 0 or 1, only where arithmetic reads one);
* the sum of two complementary ``if_else`` halves as one selection,
  ``c ? x + 0 : y + 0``: the + 0 keeps the bits of the sum (-0 + 0 is +0);
* no variable for a value nothing reads.

Every other operation is printed as CasADi prints it (``casadi_fmin``,
``casadi_sq``, ``sin``, ...), so the values are the same bits as CasADi's
own C (``tests/codegen/test_straight_line.py`` compares the two on signed
zeros, NaN and infinities).  An operation without a form here stops the
generation.
"""

from __future__ import annotations

import math

import casadi as ca

__all__ = ["body", "replace_body", "inline_function", "min_max"]

_BINARY = {ca.OP_ADD: "({0}+{1})", ca.OP_SUB: "({0}-{1})", ca.OP_MUL: "({0}*{1})",
           ca.OP_DIV: "({0}/{1})", ca.OP_FMIN: "casadi_fmin({0},{1})",
           ca.OP_FMAX: "casadi_fmax({0},{1})", ca.OP_ATAN2: "atan2({0},{1})"}
_UNARY = {ca.OP_NEG: "(-{0})", ca.OP_SQ: "casadi_sq({0})", ca.OP_TWICE: "(2.*{0})",
          ca.OP_SQRT: "sqrt({0})", ca.OP_SIN: "sin({0})", ca.OP_COS: "cos({0})",
          ca.OP_FLOOR: "floor({0})", ca.OP_FABS: "casadi_fabs({0})"}
_COMPARISON = {ca.OP_LT: "({0}<{1})", ca.OP_LE: "({0}<={1})"}
_LOGICAL = {ca.OP_AND: "({0}&&{1})", ca.OP_OR: "({0}||{1})"}
#: Operations whose value is a boolean: printed as int.
_BOOLEAN = set(_COMPARISON) | set(_LOGICAL) | {ca.OP_NOT}
_OPERATION_NAMES = {getattr(ca, name): name for name in dir(ca) if name.startswith("OP_")}


def _literal(value: float, infinity: str) -> str:
    """A constant as CasADi prints it: ``2.`` for a whole number that fits a
    64-bit integer (in a float build the decimal is rounded once, so the
    form decides the float), else 17 digits; an infinity as ``infinity``."""
    if math.isinf(value):
        return infinity if value > 0 else f"-{infinity}"
    if math.isnan(value):
        raise ValueError("codegen.straight_line: a NaN constant has no C form here")
    if value == int(value) and -2**63 <= value < 2**63:
        return f"{int(value)}."
    return f"{value:.16e}"


def _graph(function: ca.Function):
    """The instructions as nodes over node indices (CasADi reuses work slots).

    Returns the nodes ``(operation, operand nodes, datum)`` and the outputs
    ``(position among the nodes, output, element, node)``."""
    nodes, writes, slot = [], [], {}
    for k in range(function.n_instructions()):
        operation = function.instruction_id(k)
        inputs, outputs = function.instruction_input(k), function.instruction_output(k)
        if operation == ca.OP_OUTPUT:
            writes.append((len(nodes), outputs[0], outputs[1], slot[inputs[0]]))
            continue
        if operation == ca.OP_INPUT:
            node = (operation, (), (inputs[0], inputs[1]))
        elif operation == ca.OP_CONST:
            node = (operation, (), function.instruction_constant(k))
        elif operation in _BINARY or operation in _COMPARISON or operation in _LOGICAL \
                or operation == ca.OP_IF_ELSE_ZERO:
            node = (operation, (slot[inputs[0]], slot[inputs[1]]), None)
        elif operation in _UNARY or operation == ca.OP_NOT:
            node = (operation, (slot[inputs[0]],), None)
        else:
            raise ValueError(f"codegen.straight_line: {function.name()}: operation "
                             f"{_OPERATION_NAMES.get(operation, operation)} has no C form here")
        nodes.append(node)
        slot[outputs[0]] = len(nodes) - 1
    return nodes, writes


def _selections(nodes) -> dict[int, tuple[int, int, int]]:
    """ADD(if_else_zero(c, x), if_else_zero(NOT c, y)) -> {add node: (c, x, y)}."""
    found = {}
    for index, (operation, operands, _) in enumerate(nodes):
        if operation != ca.OP_ADD:
            continue
        first, second = (nodes[n] for n in operands)
        if first[0] != ca.OP_IF_ELSE_ZERO or second[0] != ca.OP_IF_ELSE_ZERO:
            continue
        condition, negated = first[1][0], second[1][0]
        if nodes[negated][0] == ca.OP_NOT and nodes[negated][1][0] == condition:
            found[index] = (condition, first[1][1], second[1][1])
        elif nodes[condition][0] == ca.OP_NOT and nodes[condition][1][0] == negated:
            found[index] = (negated, second[1][1], first[1][1])
    return found


def min_max(name: str, x: str, y: str) -> str:
    """C99 ``fmin``/``fmax`` (``name``) of ``x`` and ``y`` as comparisons.

    The same C99 semantics (a NaN argument yields the other one) without a
    libm call; only the sign of an fmax(-0, +0) may differ, which C99 leaves
    unspecified.  Each comparison is its own conditional on x and y (ordered,
    then unordered: a NaN), so Frama-C EVA learns the bound from it:
    fmin(x, limit) <= limit.  CasADi's helpers (:func:`codegen.emit.inline_min_max`)
    and the inline print below both use it."""
    test = {"fmax": ">", "fmin": "<"}[name]
    ordered = {">": "<=", "<": ">="}[test]
    return f"{x} {test} {y} ? {x} : ({x} {ordered} {y} ? {y} : ({y} != {y} ? {x} : {y}))"


#: CasADi's helpers written out, for a body outside CasADi's file (which defines them).
_EXPANDED = {ca.OP_FMIN: f"({min_max('fmin', '{0}', '{1}')})",
             ca.OP_FMAX: f"({min_max('fmax', '{0}', '{1}')})",
             ca.OP_SQ: "({0}*{0})", ca.OP_FABS: "fabs({0})"}


def body(function: ca.Function, arguments: list[str] | None = None,
         results: list[str] | None = None, real_type: str = "casadi_real",
         helpers: bool = True) -> str:
    """The statements of ``function``'s algorithm (an SXFunction), CasADi's order kept.

    ``arguments``/``results``: the C pointer of each input/output (default
    ``arg[i]``/``res[i]``); ``real_type``: the C type of a real; ``helpers``
    False writes CasADi's helpers out (:data:`_EXPANDED`) instead of calling
    them, and an infinity as ``INFINITY`` (<math.h>) instead of the
    ``casadi_inf`` of CasADi's file.  Every output must be dense: the entries
    a sparse one leaves out would stay unwritten in the caller's array.
    """
    sparse = [function.name_out(i) for i in range(function.n_out())
              if not function.sparsity_out(i).is_dense()]
    if sparse:
        raise ValueError(f"codegen.straight_line: {function.name()}: output "
                         f"{', '.join(sparse)} is not dense (ca.densify it in the model)")
    arguments = arguments or [f"arg[{i}]" for i in range(function.n_in())]
    results = results or [f"res[{i}]" for i in range(function.n_out())]
    operations = {**_BINARY, **_UNARY, **({} if helpers else _EXPANDED)}
    nodes, writes = _graph(function)
    selections = _selections(nodes)
    live = {node for *_, node in writes}
    for index in reversed(range(len(nodes))):
        if index in live:
            live.update(selections[index] if index in selections else nodes[index][1])
    width = len(str(max(len(nodes) - 1, 0)))

    def name(node: int) -> str:
        return f"{'b' if nodes[node][0] in _BOOLEAN else 'v'}{node:0{width}d}"

    def real(node: int) -> str:
        return f"(({real_type}){name(node)})" if nodes[node][0] in _BOOLEAN else name(node)

    def truth(node: int) -> str:
        return name(node) if nodes[node][0] in _BOOLEAN else f"({name(node)}!=0)"

    def expression(index: int) -> str:
        operation, operands, datum = nodes[index]
        if index in selections:
            condition, chosen, otherwise = selections[index]
            return f"({truth(condition)}?({real(chosen)}+0.):({real(otherwise)}+0.))"
        if operation == ca.OP_INPUT:
            return f"{arguments[datum[0]]}[{datum[1]}]"
        if operation == ca.OP_CONST:
            return _literal(datum, "casadi_inf" if helpers else "INFINITY")
        if operation == ca.OP_NOT:
            return f"(!{truth(operands[0])})"
        if operation in _LOGICAL:
            return _LOGICAL[operation].format(*map(truth, operands))
        if operation == ca.OP_IF_ELSE_ZERO:
            return f"({truth(operands[0])}?{real(operands[1])}:0)"
        table = _COMPARISON if operation in _COMPARISON else operations
        return table[operation].format(*map(real, operands))

    lines, pending = [], list(writes)
    for index in range(len(nodes) + 1):
        while pending and pending[0][0] == index:
            _, output, element, node = pending.pop(0)
            lines.append(f"  {results[output]}[{element}]={real(node)};")
        if index < len(nodes) and index in live:
            kind = "int" if nodes[index][0] in _BOOLEAN else real_type
            lines.append(f"  const {kind} {name(index)}={expression(index)};")
    return "\n".join(lines) + "\n"


_DEFINITION = "static int casadi_f0(const casadi_real** arg, casadi_real** res, " \
              "casadi_int* iw, casadi_real* w, int mem) {\n"
_END = "  return 0;\n}\n"


def replace_body(source: str, function: ca.Function) -> str:
    """CasADi's C of ``function`` with :func:`body` as its ``casadi_f0``'s statements."""
    if source.count(_DEFINITION) != 1:
        raise ValueError(f"codegen.straight_line: {function.name()}.c: CasADi layout changed "
                         "(not one casadi_f0 definition)")
    start = source.index(_DEFINITION) + len(_DEFINITION)
    end = source.index(_END, start)
    return source[:start] + body(function) + source[end:]


def inline_function(function: ca.Function, real_type: str) -> str:
    """``static inline int <name>_inline(...)``: :func:`body` over named pointers
    (the Function's input and output names, their sizes in the declaration) and
    CasADi's helpers written out, for a caller that includes it (the typed step)."""
    inputs = [function.name_in(i) for i in range(function.n_in())]
    outputs = [function.name_out(i) for i in range(function.n_out())]
    declarations = ([f"const {real_type} {name}[{function.numel_in(i)}]"
                     for i, name in enumerate(inputs)]
                    + [f"{real_type} {name}[{function.numel_out(i)}]"
                       for i, name in enumerate(outputs)])
    return (f"static inline int {function.name()}_inline({', '.join(declarations)})\n{{\n"
            + body(function, inputs, outputs, real_type, helpers=False) + "  return 0;\n}\n")
