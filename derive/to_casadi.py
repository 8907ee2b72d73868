"""SymPy expressions to CasADi SX, and the CasADi functions of each model.

The conversion walks the expression tree. Besides arithmetic it maps the
non-smooth pieces the semi-active laws need: ``Piecewise`` to nested
``if_else``, ``Max``/``Min`` to ``fmax``/``fmin``, ``Heaviside`` (their
derivative), ``sign``, ``Abs``, relations and boolean connectives.
"""

from __future__ import annotations

import operator
from functools import reduce

import casadi as ca
import numpy as np
import sympy as sp

from . import models, spec
from .spec import ModelDefinition
from .tableau import DOPRI5

_RELATIONS = {
    sp.StrictGreaterThan: operator.gt,
    sp.GreaterThan: operator.ge,
    sp.StrictLessThan: operator.lt,
    sp.LessThan: operator.le,
    sp.Equality: operator.eq,
    sp.Unequality: operator.ne,
}

_FUNCTIONS = {
    sp.sign: ca.sign,
    sp.Abs: ca.fabs,
    sp.sqrt: ca.sqrt,
    sp.exp: ca.exp,
    sp.log: ca.log,
    sp.sin: ca.sin,
    sp.cos: ca.cos,
    sp.tanh: ca.tanh,
}


def to_casadi(expr: sp.Basic, symbols: dict[sp.Symbol, ca.SX]) -> ca.SX:
    """Convert a SymPy expression to a CasADi SX scalar.

    Parameters
    ----------
    expr : sympy.Basic
        Scalar expression (or boolean/relational inside a ``Piecewise``).
    symbols : dict
        Every free symbol of ``expr`` -> the SX it stands for (a subexpression
        such as ``1/Ms`` may stand for an SX too).

    Returns
    -------
    casadi.SX
    """
    memo: dict[sp.Basic, ca.SX] = {}

    def walk(e: sp.Basic) -> ca.SX:
        if e in memo:
            return memo[e]
        memo[e] = out = convert(e)
        return out

    def convert(e: sp.Basic) -> ca.SX:
        if e in symbols:
            return symbols[e]
        if isinstance(e, sp.Symbol):
            if e not in symbols:
                raise ValueError(f"symbol {e} has no CasADi counterpart")
            return symbols[e]
        if e is sp.true:
            return ca.SX(1)
        if e is sp.false:
            return ca.SX(0)
        if e.is_Number:
            return ca.SX(float(e))
        if isinstance(e, sp.Add):
            return reduce(operator.add, (walk(a) for a in e.args))
        if isinstance(e, sp.Mul):
            return reduce(operator.mul, (walk(a) for a in e.args))
        if isinstance(e, sp.Pow):
            base, exponent = e.args
            if exponent == -1:
                return 1 / walk(base)
            if exponent.is_Integer and exponent > 0:
                return ca.constpow(walk(base), int(exponent))
            return ca.power(walk(base), walk(exponent))
        if isinstance(e, sp.Piecewise):
            (*pieces, (last, last_cond)) = e.args
            if last_cond is not sp.true:
                raise ValueError(f"Piecewise without an otherwise branch: {e}")
            out = walk(last)
            for value, condition in reversed(pieces):
                out = ca.if_else(walk(condition), walk(value), out)
            return out
        if isinstance(e, sp.Heaviside):  # from differentiating Max/Min; H(0) as SymPy's
            x = walk(e.args[0])
            half = float(e.args[1]) if len(e.args) > 1 else 0.5
            return ca.if_else(x > 0, 1.0, ca.if_else(x < 0, 0.0, half))
        if isinstance(e, sp.Max):
            return reduce(ca.fmax, (walk(a) for a in e.args))
        if isinstance(e, sp.Min):
            return reduce(ca.fmin, (walk(a) for a in e.args))
        if isinstance(e, sp.And):
            return reduce(ca.logic_and, (walk(a) for a in e.args))
        if isinstance(e, sp.Or):
            return reduce(ca.logic_or, (walk(a) for a in e.args))
        if isinstance(e, sp.Not):
            return ca.logic_not(walk(e.args[0]))
        if type(e) in _RELATIONS:
            return _RELATIONS[type(e)](walk(e.lhs), walk(e.rhs))
        if type(e) in _FUNCTIONS:
            return _FUNCTIONS[type(e)](*(walk(a) for a in e.args))
        raise ValueError(f"no CasADi conversion for {type(e).__name__}: {e}")

    return walk(sp.sympify(expr))


def _matrix(exprs: sp.Matrix, symbols: dict[sp.Symbol, ca.SX]) -> ca.SX:
    rows, cols = exprs.shape
    out = ca.SX(rows, cols)
    for i in range(rows):
        for j in range(cols):
            out[i, j] = to_casadi(exprs[i, j], symbols)
    return ca.densify(out)


def definition_of(model: str | ModelDefinition) -> ModelDefinition:
    """The definition of a shipped model by name, or ``model`` itself."""
    return model if isinstance(model, ModelDefinition) else models.BY_NAME[model]


def casadi_functions(model: str | ModelDefinition) -> dict[str, ca.Function]:
    """The CasADi functions of ``model`` (a shipped model's name, or a definition).

    With n states, m inputs and n_p parameters:

    Returns
    -------
    dict
        ``"rhs"``: ``M_rhs(x[n], u[m], p[n_p]) -> xdot[n]``;
        ``"outputs"``: ``M_outputs(x, u, p) -> (one scalar per output)``;
        ``"jac"``: ``M_jac(x, u, p) -> jac[n x n]`` (dense, d xdot / d x);
        ``"static"`` (models with tyre forces): ``M_static(x, u, p) -> loads``,
        the static load [N] of each ``tire_force`` output (x and u unused); for
        the models of :data:`derive.models.SWITCHING_SURFACES` also (see
        :class:`derive.models.Sliding`) ``"slide"``: ``M_slide(x, u, p) -> (s,
        c_eq, a, b, c_below, c_above)`` (ds/dt = a + b c; the law's coefficients
        on either side of s = 0); ``"rhs_damper"`` and ``"outputs_damper"``:
        ``M_rhs_damper(x, u, p, c)`` and ``M_outputs_damper(x, u, p, c)``, the
        model with the damper coefficient c; ``"rhs_sliding"`` and
        ``"outputs_sliding"``: the model while sliding on s = 0.
    """
    m = definition_of(model)
    name = m.name
    d = spec.derived(m)
    x = ca.SX.sym("x", len(m.states))
    u = ca.SX.sym("u", len(m.inputs))
    p = ca.SX.sym("p", len(m.parameters))
    symbols = {s: x[i] for i, s in enumerate(m.states)}
    symbols |= {s: u[i] for i, s in enumerate(m.input_symbols)}
    symbols |= {s: p[i] for i, s in enumerate(m.parameter_symbols)}
    args, names_in = [x, u, p], ["x", "u", "p"]
    xdot = _matrix(d.rhs, symbols)
    outputs = _matrix(spec.output_matrix(m), symbols)
    jac = _matrix(spec.jacobian(m), symbols)
    output_names = [o.name for o in m.outputs]
    extra = {}
    loads = spec.static_loads(m)
    if loads:
        extra["static"] = ca.Function(f"{name}_static", args, [_matrix(sp.Matrix(loads), symbols)],
                                      names_in, ["loads"])
    if is_hybrid(m):
        slide = models.sliding(name)
        extra["slide"] = ca.Function(
            f"{name}_slide", args,
            [to_casadi(e, symbols) for e in (slide.surface, slide.coefficient, *slide.rate,
                                             *slide.branches)],
            names_in, ["s", "c_eq", "a", "b", "c_below", "c_above"])
        c = ca.SX.sym("c")
        with_c = symbols | {models.C_DAMPER: c}
        extra["rhs_damper"] = ca.Function(f"{name}_rhs_damper", [*args, c],
                                          [_matrix(slide.rhs_damper, with_c)],
                                          [*names_in, "c"], ["xdot"])
        extra["outputs_damper"] = ca.Function(
            f"{name}_outputs_damper", [*args, c],
            ca.vertsplit(_matrix(slide.outputs_damper, with_c)), [*names_in, "c"], output_names)
        extra["rhs_sliding"] = ca.Function(f"{name}_rhs_sliding", args,
                                           [_matrix(slide.rhs, symbols)], names_in, ["xdot"])
        extra["outputs_sliding"] = ca.Function(
            f"{name}_outputs_sliding", args,
            ca.vertsplit(_matrix(slide.outputs, symbols)), names_in, output_names)
    return extra | {
        "rhs": ca.Function(f"{name}_rhs", args, [xdot], names_in, ["xdot"]),
        "outputs": ca.Function(f"{name}_outputs", args, ca.vertsplit(outputs), names_in,
                               output_names),
        "jac": ca.Function(f"{name}_jac", args, [jac], names_in, ["jac"]),
    }


def is_hybrid(model: str | ModelDefinition) -> bool:
    """Whether ``model`` is integrated as a hybrid system (mode by mode)."""
    m = definition_of(model)
    return m.name in models.SWITCHING_SURFACES and m is models.BY_NAME.get(m.name)


def reciprocal_parameters(model: str | ModelDefinition) -> tuple[sp.Symbol, ...]:
    """The parameters of ``model`` its right-hand side divides by (the masses).

    The step kernels pass their reciprocals to the stage functions, computed
    once per attempt: the stages then multiply instead of dividing 12 times.
    """
    m = definition_of(model)
    found = {a.base for a in spec.derived(m).rhs.atoms(sp.Pow) if a.exp == -1}
    return tuple(s for s in m.parameter_symbols if s in found)


def _stage_rhs(model: ModelDefinition, rhs: str) -> sp.Matrix:
    if rhs == "rhs":
        return spec.derived(model).rhs
    return {"rhs_sliding": models.sliding(model.name).rhs,
            "rhs_damper": models.sliding(model.name).rhs_damper}[rhs]


def dp5_stages_function(model: str | ModelDefinition, rhs: str = "rhs") -> ca.Function:
    """One Dormand-Prince attempt of ``model`` as a single straight-line function.

    ``M_dp5_stages(y[n], k1[n], h, u[6 m], p, q) -> (y_new[n], k[6 n], err[n], d5[n])``:
    ``u`` is the road at the stages 2..7 (t + c_j h), input by input
    (``u[(j - 2) m + i]`` is input i at stage j), ``q`` the reciprocals of
    :func:`reciprocal_parameters`, ``k`` the stages 2..7 (row-major, 6 x n),
    ``err = h sum_j e_j k_j`` and ``d5 = h sum_j d_j k_j`` (Shampine's fifth
    dense-output row). Zero tableau entries drop out. ``rhs`` names the
    right-hand side: ``"rhs"``, or for the hybrid models ``"rhs_sliding"``
    (``M_dp5_stages_sliding``) and ``"rhs_damper"`` (``M_dp5_stages_damper``,
    with the damper coefficient ``c`` as a last argument).
    """
    model = definition_of(model)
    n, n_u = len(model.states), len(model.inputs)
    y, k1 = ca.SX.sym("y", n), ca.SX.sym("k1", n)
    h = ca.SX.sym("h")
    u = ca.SX.sym("u", (DOPRI5.stages - 1) * n_u)
    p = ca.SX.sym("p", len(model.parameters))
    reciprocals = reciprocal_parameters(model)
    q = ca.SX.sym("q", len(reciprocals))
    extra = [ca.SX.sym("c")] if rhs == "rhs_damper" else []
    x, ur = ca.SX.sym("x", n), ca.SX.sym("ur", n_u)
    symbols = {s: x[i] for i, s in enumerate(model.states)}
    symbols |= {s: ur[i] for i, s in enumerate(model.input_symbols)}
    symbols |= {s: p[i] for i, s in enumerate(model.parameter_symbols)}
    symbols |= {sp.Pow(s, -1): q[i] for i, s in enumerate(reciprocals)}
    symbols |= {models.C_DAMPER: extra[0]} if extra else {}
    f = ca.Function("f", [x, ur, p, q, *extra], [_matrix(_stage_rhs(model, rhs), symbols)])
    a = DOPRI5.a_
    stages = [k1]
    y_stage = y
    for j in range(1, DOPRI5.stages):
        acc = reduce(operator.add, [a[j, m] * stages[m] for m in range(j) if a[j, m] != 0])
        y_stage = y + h * acc
        stages.append(f(y_stage, u[(j - 1) * n_u:j * n_u], p, q, *extra))

    def weighted(weights: np.ndarray) -> ca.SX:
        return h * reduce(operator.add, [w * s for w, s in zip(weights, stages) if w != 0])

    return ca.Function(
        f"{model.name}_dp5_stages" + rhs.removeprefix("rhs"), [y, k1, h, u, p, q, *extra],
        [y_stage, ca.vertcat(*stages[1:]), weighted(DOPRI5.e_), weighted(DOPRI5.d_)],
        ["y", "k1", "h", "u", "p", "q", *(e.name() for e in extra)],
        ["y_new", "k", "err", "d5"],
    )
