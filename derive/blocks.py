"""Lane-blocked C of a CasADi SX function: the same instructions over a block of lanes.

CasADi's code generator writes an SX function as straight-line scalar code,
one lane per call. Here the function's algorithm (CasADi's instruction list)
is written out once more as the body of a loop over the lanes of a block,
which a C compiler turns into SIMD instructions. The operations and
their order are CasADi's, so each lane's results are those of the scalar
function, bit for bit. Arrays are lane-interleaved: element j of argument i
for lane l is ``in_i[j * width + l]``.
"""

from __future__ import annotations

import casadi as ca

#: CasADi operation -> C expression over the lane's operands a and b (as
#: CasADi's own code generator writes them, with C99's fmin and fmax).
_EXPRESSIONS: dict[int, str] = {
    ca.OP_ADD: "{a} + {b}",
    ca.OP_SUB: "{a} - {b}",
    ca.OP_MUL: "{a} * {b}",
    ca.OP_DIV: "{a} / {b}",
    ca.OP_NEG: "-{a}",
    ca.OP_SQ: "{a} * {a}",
    ca.OP_TWICE: "2. * {a}",
    ca.OP_LT: "{a} < {b}",
    ca.OP_LE: "{a} <= {b}",
    ca.OP_EQ: "{a} == {b}",
    ca.OP_NE: "{a} != {b}",
    ca.OP_NOT: "!{a}",
    ca.OP_AND: "{a} && {b}",
    ca.OP_OR: "{a} || {b}",
    ca.OP_IF_ELSE_ZERO: "{a} ? {b} : 0",
    ca.OP_FMIN: "fmin({a}, {b})",
    ca.OP_FMAX: "fmax({a}, {b})",
    ca.OP_FABS: "fabs({a})",
    ca.OP_SQRT: "sqrt({a})",
}


def supported(function: ca.Function) -> bool:
    """True when every instruction of ``function`` has a lane-blocked form."""
    known = {ca.OP_INPUT, ca.OP_OUTPUT, ca.OP_CONST, *_EXPRESSIONS}
    return all(function.instruction_id(k) in known for k in range(function.n_instructions()))


def lane_block_c(function: ca.Function, name: str, width: str, prefix: str = "") -> str:
    """C99 of ``prefix static void name(in0, ..., out0, ...)`` over ``width`` lanes.

    Parameters
    ----------
    function : casadi.Function
        An SX function of dense inputs and outputs.
    name : str
        Name of the C function.
    width : str
        The C constant (a macro) for the number of lanes of a block.
    prefix : str
        Written before the definition (a macro of attributes).
    """
    if not supported(function):
        raise ValueError(f"{function.name()}: an instruction has no lane-blocked form")
    body = []
    for k in range(function.n_instructions()):
        op = function.instruction_id(k)
        args, outs = function.instruction_input(k), function.instruction_output(k)
        if op == ca.OP_INPUT:
            body.append(f"w{outs[0]} = in{args[0]}[{args[1]} * {width} + l];")
        elif op == ca.OP_OUTPUT:
            body.append(f"out{outs[0]}[{outs[1]} * {width} + l] = w{args[0]};")
        elif op == ca.OP_CONST:
            body.append(f"w{outs[0]} = {function.instruction_constant(k)!r};")
        else:
            operands = {"a": f"w{args[0]}", "b": f"w{args[1]}" if len(args) > 1 else ""}
            body.append(f"w{outs[0]} = {_EXPRESSIONS[op].format(**operands)};")
    n_work = max(function.sz_w(), 1)
    params = [f"const double *restrict in{i}" for i in range(function.n_in())]
    params += [f"double *restrict out{i}" for i in range(function.n_out())]
    lines = [f"/* {function.name()} over a block of {width} lanes (derive/blocks.py). */",
             f"{prefix}static void {name}({', '.join(params)}) {{".lstrip(),
             "    int l;",
             f"    for (l = 0; l < {width}; ++l) {{"]
    for i in range(0, n_work, 12):
        names = ", ".join(f"w{j}" for j in range(i, min(i + 12, n_work)))
        lines.append(f"        double {names};")
    lines += [f"        {line}" for line in body]
    lines += ["    }", "}"]
    return "\n".join(lines) + "\n"
