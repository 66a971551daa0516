"""Entry points for the cross-checks against the core, the twin of ``gapath_rs._core.testing``
(``rust/src/bindings/testing.rs``): one operator, the random streams, the metrics."""

from __future__ import annotations

from typing import List, Sequence, Tuple

from . import fitness, metrics, operators, rng
from .environment import Environment
from .geometry import Point


def path_length(path: Sequence[Point]) -> float:
    """Eq. 3-4 (workspace units)."""
    return metrics.path_length(path)


def path_smoothness(path: Sequence[Point]) -> float:
    """Eq. 5-6 (radians)."""
    return metrics.smoothness(path)


def rng_draws(seed: int, generation: int, individual: int, stream: int, n: int) -> List[float]:
    """The first n uniform draws of stream (seed, generation, individual, stream)."""
    s = rng.Stream(seed, generation, individual, stream)
    return [s.uniform() for _ in range(n)]


def run_operator(
    name: str,
    env: Environment,
    path: Sequence[Point],
    key: Tuple[int, int, int, int],
    weights: Sequence[float],
    rate: float,
    start: Point = (0.0, 0.0),
    goal: Point = (0.0, 0.0),
    n: int = 0,
) -> Tuple[List[Point], float, int]:
    """Runs one operator on ``path`` with stream ``key``; returns (path, cost, count) where cost and
    count are those the operator reports (else the path's cost before it ran, and 0)."""
    s = rng.Stream(*key)
    path = list(path)
    if name in ("uniform_mutation", "shortest_path_mutation", "position_update") and len(path) < 2:
        raise ValueError("path: needs at least 2 points")
    c = fitness.cost(env, weights, path)
    count = 0
    if name == "random_chromosome":
        path = operators.random_chromosome(env, start, goal, n, s)
    elif name in ("visibility_chromosome", "visibility_chromosome_roadmap"):
        path = operators.visibility_chromosome(env, start, goal, n, s, _detours(name))
    elif name == "uniform_mutation":
        count = operators.uniform_mutation(env, path, rate, s)
    elif name == "repair_genes":
        operators.repair_genes(env, path, s)
    elif name in ("obstacle_avoidance", "obstacle_avoidance_roadmap"):
        count = operators.obstacle_avoidance(env, path, _detours(name))
    elif name in ("tighten", "tighten_roadmap"):
        operators.tighten(env, path, _detours(name))
    elif name == "shortest_path_mutation":
        c, count = operators.shortest_path_mutation(env, weights, path, c, rate, s)
    elif name == "position_update":
        c = operators.position_update(env, weights, path, c, s)
    else:
        raise ValueError(f"unknown operator {name!r}")
    return path, c, count


def _detours(name: str) -> str:
    """The repairs' detours an operator's test name asks for: ``..._roadmap`` (method ours) or the
    blob's (``detours_of`` in the core's testing module)."""
    return operators.ROADMAP if name.endswith("_roadmap") else operators.BLOB


def panic() -> None:
    """The twin of the core's deliberate panic: the error a bug inside the planner becomes."""
    raise RuntimeError(
        "gapath_rs.reference.testing.panic: internal error (a bug; please report it)"
    )
