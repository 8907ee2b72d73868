"""Frequency responses of the linear models from their symbolic transfer functions.

The derived model is linear, ``x' = A x + B xr``; each output is
``y = C x + D xr``, all four matrices taken symbolically from the very
expressions the C was generated from, so ``H(s) = C (s I - A)^-1 B + D`` is a
rational function of ``s`` and the parameters, evaluated at ``s = 2 pi j f``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from functools import cache

import numpy as np

from .compiled import check_model
from .params import merged

#: the outputs that have a transfer function to the road displacement
OUTPUTS = ("body_acc", "deflection", "tire_deflection")


@cache
def transfer_function(model: str, output: str) -> object:
    """``H(s) = output / xr`` of ``model`` as a SymPy rational function of ``s``."""
    import sympy as sp  # SymPy only when a frequency response is asked for

    from derive import models

    d = models.derived(model)
    x = sp.Matrix(d.model.states)
    u = sp.Matrix(d.model.inputs)
    index = [o.name for o in models.OUTPUTS].index(output)
    y = models.outputs(model)[index]
    A, B = d.rhs.jacobian(x), d.rhs.jacobian(u)
    C, D = sp.Matrix([y]).jacobian(x), sp.Matrix([y]).jacobian(u)
    s = sp.Symbol("s")
    H = (C * (s * sp.eye(len(x)) - A).LUsolve(B) + D)[0]
    return sp.cancel(sp.together(H))


@cache
def _numeric(model: str, output: str) -> Callable:
    import sympy as sp

    from derive import models

    m = models.BY_NAME[model]
    return sp.lambdify([sp.Symbol("s"), m.parameters], transfer_function(model, output), "numpy")


def frequency_response(model: str, freqs_hz: object, *, params: Mapping | None = None,
                       output: str = "body_acc") -> np.ndarray:
    """Complex frequency response ``output / xr`` of a linear model.

    Parameters
    ----------
    model : str
        ``"passive"`` or ``"skyhook"``; the switching models have no transfer function.
    freqs_hz : array_like
        Frequencies [Hz], finite and >= 0.
    params : dict, optional
        Overrides of the paper values.
    output : {"body_acc", "deflection", "tire_deflection"}
        ``xs''/xr`` [1/s^2], ``(xs - xu)/xr`` [-] or ``(xu - xr)/xr`` [-].

    Returns
    -------
    ndarray of complex, the shape of ``freqs_hz``
    """
    info = check_model(model)
    if "cmin" in info["parameters"]:  # a controllable damper: the law switches
        raise ValueError(f"model: expected a linear model (passive, skyhook); {model!r} "
                         "switches its damper, so it has no transfer function")
    if output not in OUTPUTS:
        raise ValueError(f"output: expected one of {', '.join(OUTPUTS)}, got {output!r}")
    f = np.asarray(freqs_hz, dtype=float)
    if not np.all(np.isfinite(f)) or np.any(f < 0):
        raise ValueError("freqs_hz: expected finite frequencies >= 0 [Hz]")
    values = merged(params)
    p = [values[name] for name in info["parameters"]]
    return np.asarray(_numeric(model, output)(2j * np.pi * f, p), dtype=complex) * np.ones_like(f)
