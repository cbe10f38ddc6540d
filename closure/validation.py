"""Checks of scalar arguments shared by the API: a ValueError that names the argument."""

from __future__ import annotations

import math

import numpy as np


def real_number(value, name: str, minimum: float | None = None, strict: bool = False) -> float:
    """``value`` as a finite float, at least ``minimum`` (above it when ``strict``).

    Booleans, strings and complex numbers are refused, as numpy and scipy
    refuse them for numeric parameters; the ValueError names ``name`` and
    what was expected.
    """
    if type(value) is float and math.isfinite(value) and (
            minimum is None or value > minimum or (value == minimum and not strict)):
        return value
    bound = "" if minimum is None else f" {'>' if strict else '>='} {minimum:g}"
    expected = f"{name} must be a finite number{bound}, got {value!r}"
    if isinstance(value, (bool, np.bool_, str, bytes, complex, np.complexfloating)):
        raise ValueError(expected)
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(expected) from None
    if not math.isfinite(number) or (minimum is not None and (
            number < minimum or (strict and number == minimum))):
        raise ValueError(expected)
    return number


def real_array(value, name: str, expected: str) -> np.ndarray:
    """``value`` as a new C-ordered float array; ValueError naming ``name`` unless it is real.

    Strings, booleans, complex numbers and ragged or object input are refused
    rather than converted (numpy would parse a string or drop an imaginary
    part), with ``expected`` saying what was wanted. Shape and finiteness are
    the caller's to check.
    """
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be {expected}") from None
    if raw.dtype.kind not in "iuf":
        raise ValueError(f"{name} must be {expected} of real numbers, got dtype {raw.dtype}")
    return np.array(raw, dtype=float, order="C")


__all__ = ["real_number", "real_array"]
