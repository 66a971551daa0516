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
