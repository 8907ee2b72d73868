"""Free-body definitions and their d'Alembert derivation, for vertical and pitch motion.

A model is data: the bodies, the frames they can be attached to (the road
under a tyre, the inertial "sky"), and the elements that connect two of
those and carry a force. A body moves vertically (heave, its centre of
mass's height) and, if it has a pitch inertia, also rotates (pitch, positive
nose up). Elements attach to a body's centre of mass or to a point of it at a
lever arm ``offset`` ahead of the centre of mass (:meth:`Body.at`).

Assumption (small angles, linear kinematics): the height of the point at
``offset`` is ``z + offset * theta`` and its vertical velocity
``v + offset * omega``; every element acts vertically.

:func:`derive` applies d'Alembert's principle to each generalized coordinate
q (heave or pitch of a body), by virtual work,

    sum over element ends of  F_end * d(height of the end)/dq  -  m_q q''  =  0,

where ``m_q`` is the body's mass for heave and its pitch inertia for pitch,
solves these linear equations for the accelerations and returns the
first-order system in the state order ``(coordinates..., their rates...)``.

Sign convention: every height is positive upward; an element between ``a``
and ``b`` pulls ``a`` towards ``b`` when stretched, and acts on ``b`` with the
opposite force (Newton's third law). Heights are measured from static
equilibrium, so gravity and the static preloads cancel.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp


def _state_symbol(what: str, value: object) -> sp.Symbol:
    if isinstance(value, sp.Symbol):
        return value
    if isinstance(value, str) and value.isidentifier() and value.isascii():
        return sp.Symbol(value, real=True)
    raise ValueError(f"{what}: expected a state name (a C identifier), got {value!r}")


@dataclass(frozen=True)
class Coordinate:
    """A generalized coordinate of a body: its heave [m] or its pitch [rad].

    Attributes
    ----------
    body : str
        Name of the body it belongs to.
    position, velocity : sympy.Symbol
        The coordinate and its rate: both are states of the model.
    inertia : sympy.Expr
        Mass [kg] for heave, pitch inertia [kg m^2] for pitch.
    unit : str
        "m" or "rad".
    latex : tuple of str
        The symbols of position and velocity in the report.
    """

    body: str
    position: sp.Symbol
    velocity: sp.Symbol
    inertia: sp.Expr
    unit: str
    latex: tuple[str, str]

    @property
    def acceleration(self) -> sp.Symbol:
        """The unknown acceleration that d'Alembert's principle solves for."""
        return sp.Symbol(f"a_{self.position.name}", real=True)


@dataclass(frozen=True, eq=False)
class Body:
    """A rigid body: heave, and pitch when it has a pitch inertia.

    Parameters
    ----------
    name : str
        Short name used in messages and in the report ("sprung mass").
    mass : sympy.Expr
        Mass [kg] (a parameter symbol).
    position, velocity : str or sympy.Symbol
        Names of the height of the centre of mass [m] and its rate [m/s]
        (states of the model).
    inertia : sympy.Expr, optional
        Pitch inertia about the centre of mass [kg m^2]; with it the body
        also pitches, with states ``angle`` [rad] and ``angular_velocity`` [rad/s].
    angle, angular_velocity : str or sympy.Symbol, optional
    latex : dict, optional
        State name -> its LaTeX symbol in the report.
    """

    name: str
    mass: sp.Expr
    position: sp.Symbol
    velocity: sp.Symbol
    inertia: sp.Expr | None = None
    angle: sp.Symbol | None = None
    angular_velocity: sp.Symbol | None = None
    latex: dict[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"body name: expected a non-empty string, got {self.name!r}")
        for what, value in (("mass", self.mass), ("inertia", self.inertia)):
            if value is None and what == "inertia":
                continue
            if not isinstance(value, sp.Expr) or value.is_zero or value.is_number:
                raise ValueError(f"body {self.name!r}: expected a {what} (a parameter symbol), "
                                 f"got {value!r}")
        for what in ("position", "velocity"):
            object.__setattr__(self, what, _state_symbol(f"body {self.name!r} {what}",
                                                         getattr(self, what)))
        rotating = self.inertia is not None
        for what in ("angle", "angular_velocity"):
            value = getattr(self, what)
            if (value is None) == rotating:
                raise ValueError(f"body {self.name!r}: {what} is given exactly when the body "
                                 "has a pitch inertia")
            if value is not None:
                object.__setattr__(self, what, _state_symbol(f"body {self.name!r} {what}", value))

    @property
    def coordinates(self) -> tuple[Coordinate, ...]:
        """Heave, then pitch if the body rotates."""
        def tex(s: sp.Symbol) -> str:
            return self.latex.get(s.name, sp.latex(s))
        heave = Coordinate(self.name, self.position, self.velocity, self.mass, "m",
                           (tex(self.position), tex(self.velocity)))
        if self.inertia is None:
            return (heave,)
        return heave, Coordinate(self.name, self.angle, self.angular_velocity, self.inertia,
                                 "rad", (tex(self.angle), tex(self.angular_velocity)))

    def at(self, offset: sp.Expr) -> Point:
        """The point of the body ``offset`` [m] ahead of its centre of mass."""
        if self.inertia is None:
            raise ValueError(f"body {self.name!r}: a point at a lever arm needs a body that "
                             "pitches (give it an inertia)")
        return Point(self, sp.sympify(offset))

    @property
    def height(self) -> sp.Expr:
        """Height of the centre of mass [m]."""
        return self.position

    @property
    def vertical_velocity(self) -> sp.Expr:
        return self.velocity


@dataclass(frozen=True)
class Point:
    """A point of a pitching body, ``offset`` [m] ahead of its centre of mass."""

    body: Body
    offset: sp.Expr

    @property
    def name(self) -> str:
        return f"{self.body.name} at {self.offset}"

    @property
    def height(self) -> sp.Expr:
        """``z + offset theta`` [m] (small angles)."""
        return self.body.position + self.offset * self.body.angle

    @property
    def vertical_velocity(self) -> sp.Expr:
        return self.body.velocity + self.offset * self.body.angular_velocity


@dataclass(frozen=True)
class Frame:
    """A prescribed motion that elements can be attached to.

    Parameters
    ----------
    name : str
        "road" or "sky".
    position : sympy.Expr
        Prescribed height [m] (an input symbol, or 0 for the inertial frame).
    velocity : sympy.Expr or None
        Prescribed velocity [m/s]; ``None`` when the model does not know it
        (the road velocity is not an input), so no damper may attach there.
    """

    name: str
    position: sp.Expr
    velocity: sp.Expr | None

    @property
    def height(self) -> sp.Expr:
        return self.position

    @property
    def vertical_velocity(self) -> sp.Expr | None:
        return self.velocity


Node = Body | Point | Frame


def _body_of(node: Node) -> Body | None:
    return node.body if isinstance(node, Point) else node if isinstance(node, Body) else None


def _velocity(node: Node, element: str) -> sp.Expr:
    if node.vertical_velocity is None:
        raise ValueError(
            f"element {element!r}: frame {node.name!r} has no known velocity, "
            "so a damper cannot be attached to it"
        )
    return node.vertical_velocity


@dataclass(frozen=True)
class LinearSpring:
    """A linear spring between ``a`` and ``b`` of stiffness [N/m].

    Its force on ``a`` is ``-stiffness * (z_a - z_b)``, zero at the reference
    (static equilibrium) configuration.
    """

    name: str
    stiffness: sp.Expr
    a: Node
    b: Node

    def force_on_a(self) -> sp.Expr:
        """Force [N] of the element on node ``a``, positive up."""
        return -self.stiffness * (self.a.height - self.b.height)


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


@dataclass(frozen=True)
class BumpStop:
    """A one-sided spring that engages beyond a clearance, between ``a`` and ``b``.

    With ``d = z_a - z_b`` (from static equilibrium), its force on ``a`` is
    ``-stiffness * (max(d - clearance, 0) + min(d + clearance, 0))``: zero while
    ``|d| <= clearance``, then a spring against the overtravel on either side.
    The force is continuous where it engages.
    """

    name: str
    stiffness: sp.Expr
    clearance: sp.Expr
    a: Node
    b: Node

    def force_on_a(self) -> sp.Expr:
        """Force [N] of the element on node ``a``, positive up."""
        d = self.a.height - self.b.height
        return -self.stiffness * (sp.Max(d - self.clearance, 0) + sp.Min(d + self.clearance, 0))


@dataclass(frozen=True)
class UnilateralSpring:
    """A linear spring that can push and never pull, between ``a`` and ``b``: a tyre.

    In deviations from static equilibrium, where it carries the static load
    ``preload`` [N], its dynamic force on ``a`` is
    ``max(-stiffness * (z_a - z_b), -preload)``: the total force
    ``preload + dynamic`` never falls below zero, and ``a`` leaves ``b`` (the wheel
    flies) where the spring would pull.
    """

    name: str
    stiffness: sp.Expr
    preload: sp.Expr
    a: Node
    b: Node

    def force_on_a(self) -> sp.Expr:
        """Force [N] of the element on node ``a``, positive up."""
        return sp.Max(-self.stiffness * (self.a.height - self.b.height), -self.preload)


Element = LinearSpring | LinearDamper | BumpStop | UnilateralSpring


def force_on(element: Element, node: Node) -> sp.Expr:
    """Vertical force [N] that ``element`` exerts on ``node`` (zero if not attached)."""
    if node == element.a:
        return element.force_on_a()
    if node == element.b:
        return -element.force_on_a()
    return sp.Integer(0)


@dataclass(frozen=True)
class FreeBodyModel:
    """The mechanics of a model: bodies, frames, elements.

    Parameters
    ----------
    name : str
        Model name ("passive").
    bodies : tuple of Body
        In state order: the state is ``(coordinates of the bodies, their rates)``,
        each body's heave then its pitch.
    frames : tuple of Frame
        The prescribed motions the elements attach to.
    elements : tuple of Element
        Springs and dampers, each between two of the bodies (or their points) and frames.
    """

    name: str
    bodies: tuple[Body, ...]
    frames: tuple[Frame, ...]
    elements: tuple[Element, ...]

    def __post_init__(self) -> None:
        if not self.bodies:
            raise ValueError(f"model {self.name!r}: expected at least one body")
        names = [b.name for b in self.bodies] + [f.name for f in self.frames]
        if len(set(names)) != len(names):
            raise ValueError(f"model {self.name!r}: bodies and frames need distinct names, "
                             f"got {names}")
        elements = [e.name for e in self.elements]
        if len(set(elements)) != len(elements):
            raise ValueError(f"model {self.name!r}: elements need distinct names, got {elements}")
        states = [s.name for s in self.states]
        if len(set(states)) != len(states):
            raise ValueError(f"model {self.name!r}: states need distinct names, got {states}")
        for element in self.elements:
            for end in (element.a, element.b):
                body = _body_of(end)
                known = (body in self.bodies) if body is not None else (end in self.frames)
                if not known:
                    raise ValueError(
                        f"model {self.name!r}: element {element.name!r} attaches to "
                        f"{end.name!r}, which is neither a body nor a frame of the model"
                    )

    @property
    def coordinates(self) -> tuple[Coordinate, ...]:
        """The generalized coordinates, body by body."""
        return tuple(c for b in self.bodies for c in b.coordinates)

    @property
    def states(self) -> tuple[sp.Symbol, ...]:
        """State symbols: the coordinates, then their rates."""
        return (tuple(c.position for c in self.coordinates)
                + tuple(c.velocity for c in self.coordinates))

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
        d'Alembert's equation of each coordinate, ``Q - m q''`` (each equal to 0).
    accelerations : dict
        Coordinate -> its acceleration [m/s^2 or rad/s^2] solved from them.
    rhs : sympy.Matrix
        ``xdot = f(x, u, p)``, shape (n_states, 1).
    """

    model: FreeBodyModel
    equilibrium: tuple[sp.Expr, ...]
    accelerations: dict[Coordinate, sp.Expr]
    rhs: sp.Matrix

    def acceleration(self, node: Body | Point) -> sp.Expr:
        """Vertical acceleration [m/s^2] of a body's centre of mass or of a point of it."""
        coords = {c.position: a for c, a in self.accelerations.items()}
        body = _body_of(node)
        value = coords[body.position]
        if isinstance(node, Point):
            value = value + node.offset * coords[body.angle]
        return value


def generalized_force(model: FreeBodyModel, coordinate: Coordinate) -> sp.Expr:
    """The generalized force [N or N m] of the elements on ``coordinate`` (virtual work)."""
    total = sp.Integer(0)
    for element in model.elements:
        for end, sign in ((element.a, 1), (element.b, -1)):
            lever = sp.diff(end.height, coordinate.position)
            if lever != 0:
                total += sign * element.force_on_a() * lever
    return total


def derive(model: FreeBodyModel) -> DerivedModel:
    """Apply d'Alembert's principle to each coordinate and solve for the accelerations.

    Parameters
    ----------
    model : FreeBodyModel

    Returns
    -------
    DerivedModel
        The equations of motion as a first-order system.
    """
    coordinates = model.coordinates
    equilibrium = [generalized_force(model, c) - c.inertia * c.acceleration for c in coordinates]
    (solution,) = sp.linsolve(equilibrium, [c.acceleration for c in coordinates])
    accelerations = dict(zip(coordinates, solution))
    rhs = sp.Matrix([c.velocity for c in coordinates] + [accelerations[c] for c in coordinates])
    return DerivedModel(model, tuple(equilibrium), accelerations, rhs)
