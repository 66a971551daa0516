"""Numbers from users, checked once: every entry point turns a value into a float (or an array of
points) here, so a number too large for a float is a ``ValueError`` naming the field, never an
``OverflowError`` from deep inside a check."""

from __future__ import annotations

import math
import numbers
from typing import Any, Tuple

import numpy as np

from ._text import short_repr


def pair(p: Any) -> Tuple[float, float]:
    """A point's two coordinates as floats (no check: the caller's values are numbers)."""
    return (float(p[0]), float(p[1]))


def finite(value: Any) -> bool:
    """Is ``value`` a real number that converts to a finite float (False for ``10**400``)?"""
    try:
        return math.isfinite(value)
    except (OverflowError, TypeError):
        return False


def real(value: Any, where: str) -> float:
    """``value`` as a finite float: TypeError naming ``where`` unless it is a real number (a bool
    is not), ValueError when it is too large for a float or not finite."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(
            f"{where}: expected a number, got {type(value).__name__} {short_repr(value)}"
        )
    try:
        x = float(value)
    except OverflowError:
        raise ValueError(f"{where}: too large for a float, got {short_repr(value)}") from None
    if not math.isfinite(x):
        raise ValueError(f"{where}: must be finite, got {x}")
    return x


def points(value: Any, where: str) -> np.ndarray:
    """``value`` as a float64 array (ValueError naming ``where`` for a number too large for a float
    or a value that is not numeric); its shape is the caller's to check."""
    try:
        return np.asarray(value, dtype=np.float64)
    except OverflowError:
        raise ValueError(f"{where}: a coordinate is too large for a float") from None
    except (TypeError, ValueError) as e:
        raise ValueError(f"{where}: expected points of numbers ({e})") from None
