"""Checks of the public API's arguments: a ValueError naming the argument and what it expects.

Text and booleans are not numbers here: ``"3"``, ``True`` and ``np.True_`` are refused
where a number is expected, although Python converts them.
"""

from __future__ import annotations

import math
import operator
import re

import numpy as np

#: the types that convert to numbers but are not numbers
_NOT_NUMBERS = (str, bytes, bool, np.bool_)
#: a number as a file or a command line writes it: decimal digits, an optional exponent,
#: nan or inf (not Python's "1_0", nor digits of other scripts, which float() reads)
_NUMBER_TEXT = re.compile(r"[+-]?(?:(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?|"
                          r"(?i:nan|inf|infinity))")


def number_text(text: str) -> float | None:
    """The number ``text`` writes (spaces and tabs around it allowed), or None."""
    text = text.strip(" \t")
    return float(text) if _NUMBER_TEXT.fullmatch(text) else None


def floats(name: str, value: object, expected: str = "a number") -> np.ndarray:
    """``value`` (a number, or an array of numbers) as a float array, or a ValueError
    naming ``name`` (``expected``: what it should be). Text, booleans, None and
    complex numbers are refused."""
    try:
        array = np.asarray(value)
        kind = array.dtype.kind
        if kind == "O":
            if any(v is None or isinstance(v, _NOT_NUMBERS) for v in array.flat):
                raise TypeError
        elif kind not in "iuf":
            raise TypeError
        return array.astype(float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected {expected}, got {value!r}") from None


def positive_number(name: str, value: object, unit: str, below: float = math.inf) -> float:
    """``value`` as a finite float > 0 (and < ``below``), or a ValueError naming ``name``
    (``unit``: its unit)."""
    number = floats(name, value, f"a number [{unit}]")
    if number.ndim:
        raise ValueError(f"{name}: expected a number [{unit}], got {value!r}")
    number = float(number)
    if not (math.isfinite(number) and 0 < number < below):
        bound = f"in (0, {below:g})" if math.isfinite(below) else "> 0"
        raise ValueError(f"{name}: expected a finite value {bound} [{unit}], got {value!r}")
    return number


#: the largest count the C kernels hold (int64)
MAX_COUNT = 2**63 - 1


def count(name: str, value: object, minimum: int = 1) -> int:
    """``value`` as an integer in [minimum, 2^63 - 1], or a ValueError naming ``name``."""
    try:
        if isinstance(value, _NOT_NUMBERS):
            raise TypeError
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
