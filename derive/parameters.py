"""The parameter catalogue: names, units, meaning, valid range and paper values.

This is the one place where parameters are described. The generated
``manifest.json`` carries it to the runner, the report and the FMUs. Values
are those of the paper (its section 2.1, after its reference [11]).
"""

from __future__ import annotations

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
    paper_value : float
        Value used in the paper.
    minimum, maximum : float
        Valid closed range (``minimum_inclusive`` tells whether the lower bound
        itself is allowed).
    minimum_inclusive : bool
    latex : str
        Symbol as typeset in the report.
    """

    name: str
    unit: str
    description: str
    paper_value: float
    minimum: float
    maximum: float
    minimum_inclusive: bool
    latex: str

    @property
    def symbol(self) -> sp.Symbol:
        """The SymPy symbol of the parameter (real; positive where the range says so)."""
        positive = self.minimum == 0 and not self.minimum_inclusive
        return sp.Symbol(self.name, real=True, positive=positive or None)


_INF = float("inf")

PARAMETERS: tuple[Parameter, ...] = (
    Parameter("Ms", "kg", "sprung mass (chassis, a quarter of it)", 315.0, 0.0, _INF, False, "M_s"),
    Parameter("Mu", "kg", "unsprung mass (wheel, tyre, axle)", 37.5, 0.0, _INF, False, "M_u"),
    Parameter("Ks", "N/m", "suspension spring stiffness", 29500.0, 0.0, _INF, False, "K_s"),
    Parameter("Cs", "N s/m", "passive suspension damping", 1500.0, 0.0, _INF, True, "C_s"),
    Parameter("Kt", "N/m", "tyre vertical stiffness", 210000.0, 0.0, _INF, False, "K_t"),
    Parameter("Csky", "N s/m", "sky-hook damping coefficient", 1500.0, 0.0, _INF, True, "C_{sky}"),
    Parameter("alpha", "-", "sky-hook mixing constant", 0.5, 0.0, 1.0, True, r"\alpha"),
    Parameter(
        "x_def_max", "m", "suspension travel limit (used by validity checks only)",
        0.1, 0.0, _INF, False, "X_{defSuspmax}",
    ),
    # The controllable damper of the semi-active models. These are not the
    # paper's (it has only the ideal sky-hook): cmin is the residual damping of
    # a real damper switched off, cmax the coefficient the paper's study 2 goes
    # up to, Cgnd the ground-hook gain at the paper's Cs = Csky = 1500.
    Parameter("cmin", "N s/m", "smallest coefficient of the controllable damper", 300.0, 0.0,
              _INF, True, "c_{min}"),
    Parameter("cmax", "N s/m", "largest coefficient of the controllable damper", 10000.0, 0.0,
              _INF, True, "c_{max}"),
    Parameter("Cgnd", "N s/m", "ground-hook damping coefficient", 1500.0, 0.0, _INF, True,
              "C_{gnd}"),
)

BY_NAME: dict[str, Parameter] = {p.name: p for p in PARAMETERS}


def symbol(name: str) -> sp.Symbol:
    """The SymPy symbol of the parameter called ``name``."""
    return BY_NAME[name].symbol


def latex_names() -> dict[sp.Symbol, str]:
    """Symbol -> LaTeX name, for ``sympy.latex(expr, symbol_names=...)``."""
    return {p.symbol: p.latex for p in PARAMETERS}
