"""Checks of the public API's arguments: a ValueError naming the argument and what it expects."""

from __future__ import annotations

import math
import operator


def positive_number(name: str, value: object, unit: str, below: float = math.inf) -> float:
    """``value`` as a finite float > 0 (and < ``below``), or a ValueError naming ``name``
    (``unit``: its unit)."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a number [{unit}], got {value!r}") from None
    if not (math.isfinite(number) and 0 < number < below):
        bound = f"in (0, {below:g})" if math.isfinite(below) else "> 0"
        raise ValueError(f"{name}: expected a finite value {bound} [{unit}], got {value!r}")
    return number


#: the largest count the C kernels hold (int64)
MAX_COUNT = 2**63 - 1


def count(name: str, value: object, minimum: int = 1) -> int:
    """``value`` as an integer in [minimum, 2^63 - 1], or a ValueError naming ``name``."""
    try:
        number = operator.index(value) if not isinstance(value, float) else value
    except TypeError:
        raise ValueError(f"{name}: expected an integer >= {minimum}, got {value!r}") from None
    if isinstance(number, float) and not (math.isfinite(number) and number.is_integer()):
        raise ValueError(f"{name}: expected an integer >= {minimum}, got {value!r}")
    number = int(number)
    if number < minimum:
        raise ValueError(f"{name}: expected an integer >= {minimum}, got {value!r}")
    if number > MAX_COUNT:
        raise ValueError(f"{name}: expected an integer <= 2^63 - 1, got {value!r}")
    return number
