"""Free-body definitions and their d'Alembert derivation.

A model is data: the bodies (each a point mass moving vertically), the frames
they can be attached to (the road under the tyre, the inertial "sky"), and the
elements that connect two of those and carry a force. :func:`derive` applies
d'Alembert's principle to every body,

    sum of the element forces on the body  +  (-m * a)  =  0,

solves the resulting linear equations for the accelerations and returns the
first-order system in the state order ``(positions..., velocities...)``.

Sign convention: every coordinate is positive upward; an element between
``a`` and ``b`` pulls ``a`` towards ``b`` when stretched, and acts on ``b``
with the opposite force (Newton's third law).
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp


@dataclass(frozen=True)
class Body:
    """A point mass moving vertically.

    Parameters
    ----------
    name : str
        Short name used in messages and in the report ("sprung mass").
    mass : sympy.Symbol
        Mass symbol [kg].
    position, velocity : sympy.Symbol
        Generalized coordinate [m] and its time derivative [m/s]; both are
        states of the model.
    """

    name: str
    mass: sp.Symbol
    position: sp.Symbol
    velocity: sp.Symbol

    @property
    def acceleration(self) -> sp.Symbol:
        """The unknown acceleration [m/s^2] that d'Alembert's principle solves for."""
        return sp.Symbol(f"a_{self.position.name}", real=True)


@dataclass(frozen=True)
class Frame:
    """A prescribed motion that elements can be attached to.

    Parameters
    ----------
    name : str
        "road" or "sky".
    position : sympy.Expr
        Prescribed displacement [m] (an input symbol, or 0 for the inertial frame).
    velocity : sympy.Expr or None
        Prescribed velocity [m/s]; ``None`` when the model does not know it
        (the road velocity is not an input), so no damper may attach there.
    """

    name: str
    position: sp.Expr
    velocity: sp.Expr | None


Node = Body | Frame


def _velocity(node: Node, element: str) -> sp.Expr:
    if node.velocity is None:
        raise ValueError(
            f"element {element!r}: frame {node.name!r} has no known velocity, "
            "so a damper cannot be attached to it"
        )
    return node.velocity


@dataclass(frozen=True)
class LinearSpring:
    """A linear spring between ``a`` and ``b`` of stiffness [N/m].

    Its force on ``a`` is ``-stiffness * (x_a - x_b)``, zero at the reference
    (static equilibrium) configuration.
    """

    name: str
    stiffness: sp.Expr
    a: Node
    b: Node

    def force_on_a(self) -> sp.Expr:
        """Force [N] of the element on node ``a``, positive up."""
        return -self.stiffness * (self.a.position - self.b.position)


@dataclass(frozen=True)
class LinearDamper:
    """A viscous damper between ``a`` and ``b`` of coefficient [N s/m].

    Its force on ``a`` is ``-coefficient * (v_a - v_b)``. The coefficient may
    itself be an expression of the state (a controllable damper whose law is a
    ``sympy.Piecewise``); for a nonnegative coefficient the element only
    dissipates.
    """

    name: str
    coefficient: sp.Expr
    a: Node
    b: Node

    def force_on_a(self) -> sp.Expr:
        """Force [N] of the element on node ``a``, positive up."""
        return -self.coefficient * (_velocity(self.a, self.name) - _velocity(self.b, self.name))


Element = LinearSpring | LinearDamper


def force_on(element: Element, node: Node) -> sp.Expr:
    """Force [N] that ``element`` exerts on ``node`` (zero if not attached)."""
    if node == element.a:
        return element.force_on_a()
    if node == element.b:
        return -element.force_on_a()
    return sp.Integer(0)


@dataclass(frozen=True)
class FreeBodyModel:
    """A lumped vertical-dynamics model as free-body definitions.

    Parameters
    ----------
    name : str
        Model name, a C identifier ("passive").
    description : str
        One line for the report and the manifest.
    bodies : tuple of Body
        In state order: the state is ``(positions of bodies, velocities of bodies)``.
    frames : tuple of Frame
        The prescribed motions the elements attach to.
    elements : tuple of Element
        Springs and dampers, each between two of the bodies and frames.
    inputs : tuple of sympy.Symbol
        Input symbols (the road displacement).
    parameters : tuple of sympy.Symbol
        Parameter symbols in the order of the generated ``p`` argument.
    """

    name: str
    description: str
    bodies: tuple[Body, ...]
    frames: tuple[Frame, ...]
    elements: tuple[Element, ...]
    inputs: tuple[sp.Symbol, ...]
    parameters: tuple[sp.Symbol, ...]

    def __post_init__(self) -> None:
        nodes = set(self.bodies) | set(self.frames)
        for element in self.elements:
            for end in (element.a, element.b):
                if end not in nodes:
                    raise ValueError(
                        f"model {self.name!r}: element {element.name!r} attaches to "
                        f"{end.name!r}, which is neither a body nor a frame of the model"
                    )
        used = set().union(*(e.force_on_a().free_symbols for e in self.elements))
        used |= {b.mass for b in self.bodies}
        declared = set(self.parameters) | set(self.inputs) | set(self.states)
        if not used <= declared:
            missing = sorted(s.name for s in used - declared)
            raise ValueError(f"model {self.name!r}: undeclared symbols {missing}")

    @property
    def states(self) -> tuple[sp.Symbol, ...]:
        """State symbols, positions first, then velocities."""
        return tuple(b.position for b in self.bodies) + tuple(b.velocity for b in self.bodies)

    def element(self, name: str) -> Element:
        """The element called ``name``."""
        for element in self.elements:
            if element.name == name:
                return element
        raise KeyError(name)

    def body(self, name: str) -> Body:
        """The body called ``name``."""
        for body in self.bodies:
            if body.name == name:
                return body
        raise KeyError(name)


@dataclass(frozen=True)
class DerivedModel:
    """Equations of motion derived from a :class:`FreeBodyModel`.

    Attributes
    ----------
    model : FreeBodyModel
        The definition the equations come from.
    equilibrium : tuple of sympy.Expr
        d'Alembert's equation of each body, ``sum F - m a`` (each equal to 0).
    accelerations : dict
        Body -> acceleration [m/s^2] solved from the equilibrium equations.
    rhs : sympy.Matrix
        ``xdot = f(x, u, p)``, shape (n_states, 1).
    """

    model: FreeBodyModel
    equilibrium: tuple[sp.Expr, ...]
    accelerations: dict[Body, sp.Expr]
    rhs: sp.Matrix


def derive(model: FreeBodyModel) -> DerivedModel:
    """Apply d'Alembert's principle to each body and solve for the accelerations.

    Parameters
    ----------
    model : FreeBodyModel

    Returns
    -------
    DerivedModel
        The equations of motion as a first-order system.
    """
    equilibrium = []
    for body in model.bodies:
        applied = sp.Add(*(force_on(e, body) for e in model.elements))
        inertial = -body.mass * body.acceleration
        equilibrium.append(applied + inertial)
    unknowns = [b.acceleration for b in model.bodies]
    (solution,) = sp.linsolve(equilibrium, unknowns)
    accelerations = dict(zip(model.bodies, solution))
    rhs = sp.Matrix([b.velocity for b in model.bodies] + [accelerations[b] for b in model.bodies])
    return DerivedModel(model, tuple(equilibrium), accelerations, rhs)
