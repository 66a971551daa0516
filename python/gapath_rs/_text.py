"""Values in error messages: short, never expanded (a nested YAML alias or a 10**6-element list must
not turn a one-line error into a memory exhaustion)."""

from __future__ import annotations

import reprlib
from typing import Any

_repr = reprlib.Repr()
_repr.maxlevel = 2
_repr.maxlist = _repr.maxtuple = _repr.maxdict = _repr.maxset = 4
_repr.maxstring = _repr.maxother = 40
_repr.maxlong = 24


def short_repr(value: Any, limit: int = 60) -> str:
    """``repr(value)``, depth- and size-limited and cut to ``limit`` characters."""
    try:
        r = _repr.repr(value)
    except Exception:  # a hostile __repr__ must not replace the real error
        r = f"<{type(value).__name__}>"
    return r if len(r) <= limit else r[: limit - 3] + "..."


def num(x: float) -> str:
    """A number for a message, to 12 significant digits: 30.2, not 30.200000000000003 (the float
    noise of 604 * 0.05). The twin of ``fmt_num`` in the core's environment
    and of ``num`` in the reference's."""
    return f"{float(x):.12g}"


def point(p: Any) -> str:
    """``(x, y)`` with each coordinate as ``num`` writes it."""
    return "(" + ", ".join(num(v) for v in p) + ")"
