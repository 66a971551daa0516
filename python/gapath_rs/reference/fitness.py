"""The cost of a path (Eq. 1). Lower is better.

Twin: ``rust/src/fitness.rs``.
"""

from __future__ import annotations

import math
from typing import List, Sequence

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
    """Eq. 1 of a canonical path whose infeasible segments are known, plus the clearance term
    w_clear * shortfall / (preferred_clearance * D) when the environment has a preferred clearance.
    (The core also costs drivable paths and paths in time; neither is the paper's.)"""
    c = combine(weights, path_length(path), total_turning(path), infeasible, env.diag)
    if env.preferred_clearance > 0.0:
        return c + weights[3] * (
            env.clearance_shortfall(path) / (env.preferred_clearance * env.diag)
        )
    return c


def cost(env: Environment, weights: Sequence[float], path: Sequence[Point]) -> float:
    """Eq. 1 for one path, on its canonical form (the smoothness term read as total turning, see
    the README's notes): duplicate or collinear waypoints change none of the terms."""
    c = canonical(path, env.tol)
    return terms(env, weights, c, env.count_infeasible(c))


def evaluate_population(env: Environment, weights: Sequence[float], paths) -> List[float]:
    """The costs of many paths, in order (the twin of the core's parallel evaluation)."""
    return [cost(env, weights, p) for p in paths]
