"""Checks of the public API's arguments: a ValueError naming the argument and what it expects."""

from __future__ import annotations

import math


def positive_number(name: str, value: object, unit: str) -> float:
    """``value`` as a finite float > 0, or a ValueError naming ``name`` (``unit``: its unit)."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a number [{unit}], got {value!r}") from None
    if not (math.isfinite(number) and number > 0):
        raise ValueError(f"{name}: expected a finite value > 0 [{unit}], got {value!r}")
    return number
