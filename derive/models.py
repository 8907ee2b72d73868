"""The quarter-car models as free-body definitions, and their outputs.

Every model has the same two bodies (sprung and unsprung mass), the tyre
spring to the road and the suspension spring between the masses; they differ
in their dampers. No equation of motion is written here: :func:`derived`
obtains them from :func:`derive.freebody.derive`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import sympy as sp

from .freebody import Body, DerivedModel, Frame, FreeBodyModel, LinearDamper, LinearSpring, force_on
from .freebody import derive as derive_model
from .parameters import symbol

# States (x = (xs, xu, vs, vu)) and input (u = (xr,)); upward positive.
xs, xu, vs, vu = sp.symbols("x_s x_u v_s v_u", real=True)
xr = sp.Symbol("x_r", real=True)

Ms, Mu, Ks, Cs, Kt, Csky, alpha = map(symbol, ("Ms", "Mu", "Ks", "Cs", "Kt", "Csky", "alpha"))
cmin, cmax, Cgnd = map(symbol, ("cmin", "cmax", "Cgnd"))

SPRUNG = Body("sprung mass", Ms, xs, vs)
UNSPRUNG = Body("unsprung mass", Mu, xu, vu)
ROAD = Frame("road", xr, None)
SKY = Frame("sky", sp.Integer(0), sp.Integer(0))

STATE_NAMES = ("xs", "xu", "vs", "vu")
STATE_UNITS = ("m", "m", "m/s", "m/s")
INPUT_NAMES = ("xr",)
INPUT_UNITS = ("m",)


def _quarter_car(name: str, description: str, dampers: tuple[LinearDamper, ...],
                 parameters: tuple[sp.Symbol, ...]) -> FreeBodyModel:
    springs = (
        LinearSpring("suspension spring", Ks, SPRUNG, UNSPRUNG),
        LinearSpring("tyre", Kt, UNSPRUNG, ROAD),
    )
    return FreeBodyModel(
        name=name,
        description=description,
        bodies=(SPRUNG, UNSPRUNG),
        frames=(ROAD, SKY),
        elements=springs + dampers,
        inputs=(xr,),
        parameters=parameters,
    )


PASSIVE = _quarter_car(
    "passive",
    "passive suspension: spring and damper between the masses (paper eqs. 1-2)",
    (LinearDamper("suspension damper", Cs, SPRUNG, UNSPRUNG),),
    (Ms, Mu, Ks, Cs, Kt),
)

SKYHOOK = _quarter_car(
    "skyhook",
    "ideal sky-hook: (1-alpha) Csky to the sky, alpha Csky between the masses (paper eqs. 3-4)",
    (
        LinearDamper("sky-hook damper", (1 - alpha) * Csky, SPRUNG, SKY),
        LinearDamper("suspension damper", alpha * Csky, SPRUNG, UNSPRUNG),
    ),
    (Ms, Mu, Ks, Kt, Csky, alpha),
)

# ---- semi-active: a controllable damper c(t) in [cmin, cmax] between the masses ----
# The laws are functions of the state (Piecewise), with v_rel = vs - vu; the
# damper force on the sprung mass is -c v_rel, so with c >= cmin >= 0 it can only
# dissipate.
v_rel = vs - vu


def _clip(demand: sp.Expr) -> sp.Expr:
    return sp.Min(sp.Max(demand, cmin), cmax)


SKYHOOK_ONOFF_LAW = sp.Piecewise((cmax, vs * v_rel > 0), (cmin, True))
SKYHOOK_CLIPPED_LAW = sp.Piecewise((_clip(Csky * vs / v_rel), vs * v_rel > 0), (cmin, True))
GROUNDHOOK_LAW = sp.Piecewise((_clip(Cgnd * (-vu) / v_rel), -vu * v_rel > 0), (cmin, True))
# Goncalves and Ahmadian (2003): the alpha-weighted sky-hook and ground-hook force
# demands, each active only where its damper could deliver it, as one coefficient.
HYBRID_LAW = sp.Piecewise(
    (_clip((alpha * Csky * sp.Piecewise((vs, vs * v_rel > 0), (0, True))
            + (1 - alpha) * Cgnd * sp.Piecewise((-vu, -vu * v_rel > 0), (0, True))) / v_rel),
     sp.Ne(v_rel, 0)),
    (cmin, True),
)

_SEMI_ACTIVE_BASE = (Ms, Mu, Ks, Kt, cmin, cmax)


def _semi_active(name: str, description: str, law: sp.Expr,
                 extra: tuple[sp.Symbol, ...]) -> FreeBodyModel:
    return _quarter_car(name, description,
                        (LinearDamper("suspension damper", law, SPRUNG, UNSPRUNG),),
                        _SEMI_ACTIVE_BASE + extra)


SKYHOOK_ONOFF = _semi_active(
    "skyhook_onoff", "on-off sky-hook: c = cmax when vs (vs - vu) > 0, else cmin",
    SKYHOOK_ONOFF_LAW, ())
SKYHOOK_CLIPPED = _semi_active(
    "skyhook_clipped",
    "clipped sky-hook: c = clip(Csky vs / (vs - vu), cmin, cmax) when vs (vs - vu) > 0, else cmin",
    SKYHOOK_CLIPPED_LAW, (Csky,))
GROUNDHOOK = _semi_active(
    "groundhook",
    "ground-hook: c = clip(Cgnd (-vu) / (vs - vu), cmin, cmax) when -vu (vs - vu) > 0, else cmin",
    GROUNDHOOK_LAW, (Cgnd,))
HYBRID = _semi_active(
    "hybrid", "hybrid: alpha-weighted sky-hook and ground-hook demand, clipped to [cmin, cmax]",
    HYBRID_LAW, (Csky, Cgnd, alpha))

#: Model name -> its damper law, for the models whose damper switches.
SWITCHING: dict[str, sp.Expr] = {
    "skyhook_onoff": SKYHOOK_ONOFF_LAW,
    "skyhook_clipped": SKYHOOK_CLIPPED_LAW,
    "groundhook": GROUNDHOOK_LAW,
    "hybrid": HYBRID_LAW,
}

MODELS: tuple[FreeBodyModel, ...] = (PASSIVE, SKYHOOK, SKYHOOK_ONOFF, SKYHOOK_CLIPPED,
                                     GROUNDHOOK, HYBRID)
BY_NAME: dict[str, FreeBodyModel] = {m.name: m for m in MODELS}


@dataclass(frozen=True)
class Output:
    """An output quantity computed from the derived model.

    ``expression(derived)`` returns its SymPy expression in the states,
    inputs and parameters.
    """

    name: str
    unit: str
    description: str
    expression: Callable[[DerivedModel], sp.Expr]


OUTPUTS: tuple[Output, ...] = (
    Output("body_acc", "m/s^2", "sprung-mass acceleration",
           lambda d: d.accelerations[SPRUNG]),
    Output("deflection", "m", "suspension deflection xs - xu",
           lambda d: SPRUNG.position - UNSPRUNG.position),
    Output("tire_deflection", "m", "tyre deflection xu - xr",
           lambda d: UNSPRUNG.position - ROAD.position),
    Output("damper_force", "N",
           "force of the suspension damper (between the masses) on the sprung mass, positive up",
           lambda d: force_on(d.model.element("suspension damper"), SPRUNG)),
    Output("tire_force", "N",
           "dynamic tyre force on the unsprung mass, positive up (static load excluded)",
           lambda d: force_on(d.model.element("tyre"), UNSPRUNG)),
)


@cache
def derived(name: str) -> DerivedModel:
    """The derived equations of motion of the model called ``name``."""
    return derive_model(BY_NAME[name])


def outputs(name: str) -> sp.Matrix:
    """The output expressions of model ``name``, in the order of :data:`OUTPUTS`."""
    d = derived(name)
    return sp.Matrix([o.expression(d) for o in OUTPUTS])


def jacobian(name: str) -> sp.Matrix:
    """``d xdot / d x`` of model ``name``, shape (4, 4)."""
    d = derived(name)
    return d.rhs.jacobian(sp.Matrix(d.model.states))


# ---- sliding: where the on-off law's force jumps, the Filippov solution ----
# The on-off sky-hook switches its force where s = vs (vs - vu) changes sign
# (with vs - vu != 0). It is integrated as a hybrid system with three modes: below
# the surface (s <= 0) with the law's coefficient there, above it (s > 0) with the
# other, and sliding along it. When the motion on both sides heads into the
# surface, the exact (Filippov) solution slides with the coefficient c_eq between
# the two that keeps it there: the right-hand side is affine in the damper
# coefficient, so c_eq solves d/dt s(x) = -s / SLIDING_TAU: d s/dt = 0 on the
# surface, and a motion that starts sliding a little off it is drawn onto it
# (Baumgarte). The mode logic itself is in derive/templates/quartercar_wrappers.c.j2.

C_DAMPER = sp.Symbol("c_damper", real=True)
SLIDING_TAU = sp.Rational(1, 1000)  # s

#: Models whose law has a force discontinuity, with their switching function.
SLIDING: dict[str, sp.Expr] = {"skyhook_onoff": vs * v_rel}


@dataclass(frozen=True)
class Sliding:
    """The hybrid form of a model whose law switches on the surface s(x) = 0.

    Attributes
    ----------
    surface : sympy.Expr
        s(x).
    branches : tuple of sympy.Expr
        The law's damper coefficient below (s <= 0) and above (s > 0) the surface.
    rate : tuple of sympy.Expr
        (a, b) with d s / dt = a + b c for a damper coefficient c.
    coefficient : sympy.Expr
        c_eq(x), the coefficient with d s / dt = -s / SLIDING_TAU.
    rhs_damper : sympy.Matrix
        The right-hand side with the damper coefficient :data:`C_DAMPER` [N s/m].
    outputs_damper : sympy.Matrix
        The outputs (:data:`OUTPUTS` order) with the damper coefficient :data:`C_DAMPER`.
    rhs : sympy.Matrix
        The right-hand side while sliding: c = clip(c_eq, cmin, cmax).
    outputs : sympy.Matrix
        The outputs while sliding.
    """

    surface: sp.Expr
    branches: tuple[sp.Expr, sp.Expr]
    rate: tuple[sp.Expr, sp.Expr]
    coefficient: sp.Expr
    rhs_damper: sp.Matrix
    outputs_damper: sp.Matrix
    rhs: sp.Matrix
    outputs: sp.Matrix


@cache
def sliding(name: str) -> Sliding:
    """The hybrid form of ``name`` (one of :data:`SLIDING`)."""
    m = BY_NAME[name]
    affine = derive_model(_quarter_car(
        name, m.description, (LinearDamper("suspension damper", C_DAMPER, SPRUNG, UNSPRUNG),),
        (*m.parameters, C_DAMPER)))
    surface = SLIDING[name]
    law = SWITCHING[name]
    branches = (law.xreplace({surface > 0: sp.false}), law.xreplace({surface > 0: sp.true}))
    rate = sp.expand((sp.Matrix([surface]).jacobian(sp.Matrix(m.states)) * affine.rhs)[0])
    a, b = rate.subs(C_DAMPER, 0), rate.coeff(C_DAMPER)
    c_eq = sp.simplify((-surface / SLIDING_TAU - a) / b)
    outputs_damper = sp.Matrix([o.expression(affine) for o in OUTPUTS])
    c_sliding = {C_DAMPER: sp.Min(sp.Max(c_eq, cmin), cmax)}
    return Sliding(surface, branches, (a, b), c_eq, affine.rhs, outputs_damper,
                   affine.rhs.subs(c_sliding), outputs_damper.subs(c_sliding))
