"""Quarter-car suspension models: compiled right-hand sides and simulation.

``runner.MODELS`` names the models, ``runner.PAPER_PARAMS`` holds the paper's
parameter values, and ``runner.rhs(model)`` evaluates a model's generated C
right-hand side over many lanes at once.
"""

from ._library import MANIFEST, OUTPUT_NAMES, PARAMETER_INFO, STATE_NAMES
from .compiled import jacobian, outputs, rhs

MODELS: tuple[str, ...] = tuple(m["name"] for m in MANIFEST["models"])
PAPER_PARAMS: dict[str, float] = {n: p["paper_value"] for n, p in PARAMETER_INFO.items()}

__all__ = [
    "MANIFEST",
    "MODELS",
    "OUTPUT_NAMES",
    "PAPER_PARAMS",
    "STATE_NAMES",
    "jacobian",
    "outputs",
    "rhs",
]
