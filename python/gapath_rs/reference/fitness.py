"""The cost of a path (Eq. 1). Lower is better.

Twin: ``rust/src/fitness.rs``.
"""

from __future__ import annotations

import math
from typing import Sequence

from .environment import Environment
from .geometry import Point
from .metrics import path_length, smoothness


def combine(
    weights: Sequence[float], length: float, smooth: float, infeasible: int, diag: float
) -> float:
    """F = w_len * length/D + w_smooth * smoothness/pi + w_feas * infeasible (dimensionless)."""
    return (
        weights[0] * (length / diag)
        + weights[1] * (smooth / math.pi)
        + weights[2] * float(infeasible)
    )


def cost(env: Environment, weights: Sequence[float], path: Sequence[Point]) -> float:
    """Eq. 1 for one path."""
    return combine(
        weights, path_length(path), smoothness(path), env.count_infeasible(path), env.diag
    )
