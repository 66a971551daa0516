"""The cost of a path (Eq. 1). Lower is better.

Twin: ``rust/src/fitness.rs``.
"""

from __future__ import annotations

import math
from typing import Sequence

from .environment import Environment
from .geometry import Point
from .metrics import canonical, path_length, total_turning


def combine(
    weights: Sequence[float], length: float, turning: float, infeasible: int, diag: float
) -> float:
    """F = w_len * length/D + w_smooth * turning/pi + w_feas * infeasible (dimensionless)."""
    return (
        weights[0] * (length / diag)
        + weights[1] * (turning / math.pi)
        + weights[2] * float(infeasible)
    )


def terms(
    env: Environment, weights: Sequence[float], path: Sequence[Point], infeasible: int
) -> float:
    """Eq. 1 of a canonical path whose infeasible segments are known. (The core also costs a
    preferred clearance's shortfall, drivable paths and paths in time; none is the paper's.)"""
    return combine(weights, path_length(path), total_turning(path), infeasible, env.diag)


def cost(env: Environment, weights: Sequence[float], path: Sequence[Point]) -> float:
    """Eq. 1 for one path, on its canonical form (the smoothness term read as total turning, see
    the README's notes): duplicate or collinear waypoints change none of the terms."""
    c = canonical(path, env.tol)
    return terms(env, weights, c, env.count_infeasible(c))
