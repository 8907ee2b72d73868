"""The linear models in the frequency domain: transfer functions and state space.

The derived model is linear, ``x' = A x + B xr``; each output is
``y = C x + D xr``. For :func:`frequency_response` all four matrices are
taken symbolically from the very expressions the C was generated from, so
``H(s) = C (s I - A)^-1 B + D`` is a rational function of ``s`` and the
parameters, evaluated at ``s = 2 pi j f``. :func:`state_space` gives the same
matrices numerically from the generated C (its Jacobian, and the right-hand
side and outputs at unit states and input), in microseconds and without SymPy.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from functools import cache

import numpy as np

from ._library import INPUT_NAMES, STATE_NAMES
from .compiled import check_model, jacobian, outputs, rhs
from .params import merged

#: the outputs that have a transfer function to the road displacement
OUTPUTS = ("body_acc", "deflection", "tire_deflection")


def check_linear(model: str) -> dict:
    """The manifest entry of a linear ``model``; ValueError for a switching one."""
    info = check_model(model)
    if "cmin" in info["parameters"]:  # a controllable damper: the law switches
        raise ValueError(f"model: expected a linear model (passive, skyhook); {model!r} "
                         "switches its damper, so it has no transfer function")
    return info


def state_space(model: str, values: Mapping[str, float]) -> tuple[np.ndarray, ...]:
    """``(A, B, C, D)`` of a linear model at the parameter ``values`` (merged, numbers).

    Returns
    -------
    A : ndarray, shape (n, n)
    B : ndarray, shape (n, 1)
    C : ndarray, shape (n_outputs, n)
        Rows in ``runner.OUTPUT_NAMES`` order.
    D : ndarray, shape (n_outputs, 1)
    """
    info = check_linear(model)
    p = np.array([values[name] for name in info["parameters"]], dtype=float)
    n, m = len(STATE_NAMES), len(INPUT_NAMES)
    x = np.vstack([np.zeros(n), np.eye(n)])  # the origin, then each unit state
    u = np.zeros((n + 1, m))
    y = outputs(model)(x, u, np.tile(p, (n + 1, 1)))
    at_unit_input = outputs(model)(np.zeros(n), np.ones(m), p)
    A = jacobian(model)(np.zeros(n), np.zeros(m), p)
    B = (rhs(model)(np.zeros(n), np.ones(m), p) - rhs(model)(np.zeros(n), np.zeros(m), p))
    return A, B[:, None], (y[1:] - y[0]).T, (at_unit_input - y[0])[:, None]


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
    info = check_linear(model)
    if output not in OUTPUTS:
        raise ValueError(f"output: expected one of {', '.join(OUTPUTS)}, got {output!r}")
    f = np.asarray(freqs_hz, dtype=float)
    if not np.all(np.isfinite(f)) or np.any(f < 0):
        raise ValueError("freqs_hz: expected finite frequencies >= 0 [Hz]")
    values = merged(params)
    p = [values[name] for name in info["parameters"]]
    return np.asarray(_numeric(model, output)(2j * np.pi * f, p), dtype=complex) * np.ones_like(f)
