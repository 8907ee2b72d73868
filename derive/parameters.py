"""Parameters: names, units, meaning, valid range and defaults; the shipped catalogue.

A :class:`Parameter` is declared once and carried by the model specification
(``manifest.json``) to the runner, the report and the FMUs. The catalogue
:data:`PARAMETERS` holds the shipped models' parameters. Those marked
``paper`` have the values of the paper (its section 2.1, after its reference
[11]); the others are typical values of the models beyond it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import sympy as sp


@dataclass(frozen=True)
class Parameter:
    """One model parameter.

    Parameters
    ----------
    name : str
        Name used everywhere (Python, C, FMI): a C identifier.
    unit : str
        SI unit, "-" for dimensionless.
    description : str
        Plain-language meaning.
    default : float
        The value a run uses unless told otherwise (the paper's, for the paper's models).
    minimum, maximum : float
        Valid range (``minimum_inclusive`` tells whether the lower bound
        itself is allowed; the upper one is); default (0, inf).
    minimum_inclusive : bool
    latex : str, optional
        Symbol as typeset in the report (default: the name).
    paper : bool
        A value of the paper (``runner.PAPER_PARAMS``).
    """

    name: str
    unit: str
    description: str
    default: float
    minimum: float = 0.0
    maximum: float = math.inf
    minimum_inclusive: bool = False
    latex: str | None = None
    paper: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.isidentifier() \
                or not self.name.isascii():
            raise ValueError(f"parameter name: expected a C identifier, got {self.name!r}")
        try:
            default = float(self.default)
        except (TypeError, ValueError):
            raise ValueError(f"parameter {self.name}: expected a default value (a number), "
                             f"got {self.default!r}") from None
        low_ok = default >= self.minimum if self.minimum_inclusive else default > self.minimum
        if not (math.isfinite(default) and low_ok and default <= self.maximum):
            raise ValueError(f"parameter {self.name}: the default {default:g} is outside "
                             f"its range")
        object.__setattr__(self, "default", default)

    @property
    def symbol(self) -> sp.Symbol:
        """The SymPy symbol of the parameter (real; positive where the range says so)."""
        positive = self.minimum == 0 and not self.minimum_inclusive
        return sp.Symbol(self.name, real=True, positive=positive or None)

    @property
    def tex(self) -> str:
        """The LaTeX symbol (the name when none is given)."""
        return self.latex or self.name

    def as_dict(self) -> dict:
        """The manifest entry: name, unit, description, default, range, latex."""
        return {"name": self.name, "unit": self.unit, "description": self.description,
                "default": self.default, "minimum": self.minimum,
                "minimum_inclusive": self.minimum_inclusive,
                "maximum": self.maximum if math.isfinite(self.maximum) else None,
                "latex": self.tex}


def _p(name: str, unit: str, description: str, default: float, latex: str, *,
       zero: bool = False, maximum: float = math.inf, paper: bool = False) -> Parameter:
    return Parameter(name, unit, description, default, 0.0, maximum, zero, latex, paper)


PARAMETERS: tuple[Parameter, ...] = (
    _p("Ms", "kg", "sprung mass (chassis, a quarter of it)", 315.0, "M_s", paper=True),
    _p("Mu", "kg", "unsprung mass (wheel, tyre, axle)", 37.5, "M_u", paper=True),
    _p("Ks", "N/m", "suspension spring stiffness", 29500.0, "K_s", paper=True),
    _p("Cs", "N s/m", "passive suspension damping", 1500.0, "C_s", zero=True, paper=True),
    _p("Kt", "N/m", "tyre vertical stiffness", 210000.0, "K_t", paper=True),
    _p("Csky", "N s/m", "sky-hook damping coefficient", 1500.0, "C_{sky}", zero=True,
       paper=True),
    _p("alpha", "-", "sky-hook mixing constant", 0.5, r"\alpha", zero=True, maximum=1.0,
       paper=True),
    _p("x_def_max", "m", "suspension travel limit (of the validity checks; where the bump "
       "stops of the *_limits models engage)", 0.1, "X_{defSuspmax}", paper=True),
    # The limit models' bump stops and gravity (not the paper's: its model is linear).
    _p("Kbs", "N/m", "bump-stop stiffness, beyond the travel limit", 3.0e5, "K_{bs}", zero=True),
    _p("g", "m/s^2", "gravitational acceleration (the static tyre load (Ms + Mu) g)", 9.81, "g"),
    # The controllable damper of the semi-active models. These are not the
    # paper's (it has only the ideal sky-hook): cmin is the residual damping of
    # a real damper switched off, cmax the coefficient the paper's study 2 goes
    # up to, Cgnd the ground-hook gain at the paper's Cs = Csky = 1500.
    _p("cmin", "N s/m", "smallest coefficient of the controllable damper", 300.0, "c_{min}",
       zero=True, paper=True),
    _p("cmax", "N s/m", "largest coefficient of the controllable damper", 10000.0, "c_{max}",
       zero=True, paper=True),
    _p("Cgnd", "N s/m", "ground-hook damping coefficient", 1500.0, "C_{gnd}", zero=True,
       paper=True),
    # the seat and driver on the sprung mass (a typical seat: about 4 Hz)
    _p("Mh", "kg", "seat-and-driver mass", 80.0, "M_h"),
    _p("Kh", "N/m", "seat cushion stiffness", 50000.0, "K_h"),
    _p("Ch", "N s/m", "seat cushion damping", 1200.0, "C_h", zero=True),
    # the half car (pitch plane), after the quarter car's values per wheel
    _p("Mb", "kg", "body mass (half the vehicle's sprung mass)", 630.0, "M_b"),
    _p("Iy", "kg m^2", "body pitch inertia about its centre of mass (half the vehicle's)",
       907.0, "I_y"),
    _p("lf", "m", "centre of mass to the front axle", 1.2, "l_f"),
    _p("lr", "m", "centre of mass to the rear axle", 1.4, "l_r"),
    _p("Muf", "kg", "front unsprung mass", 37.5, "M_{uf}"),
    _p("Mur", "kg", "rear unsprung mass", 37.5, "M_{ur}"),
    _p("Ksf", "N/m", "front suspension stiffness", 29500.0, "K_{sf}"),
    _p("Ksr", "N/m", "rear suspension stiffness", 29500.0, "K_{sr}"),
    _p("Csf", "N s/m", "front suspension damping", 1500.0, "C_{sf}", zero=True),
    _p("Csr", "N s/m", "rear suspension damping", 1500.0, "C_{sr}", zero=True),
    _p("Ktf", "N/m", "front tyre stiffness", 210000.0, "K_{tf}"),
    _p("Ktr", "N/m", "rear tyre stiffness", 210000.0, "K_{tr}"),
)

BY_NAME: dict[str, Parameter] = {p.name: p for p in PARAMETERS}

#: The parameter every model's metrics use beside its own (the travel limit).
METRIC_PARAMETERS: tuple[Parameter, ...] = (BY_NAME["x_def_max"],)


def symbol(name: str) -> sp.Symbol:
    """The SymPy symbol of the catalogue parameter called ``name``."""
    return BY_NAME[name].symbol
