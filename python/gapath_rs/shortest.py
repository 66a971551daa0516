"""Exact Euclidean shortest paths for polygonal obstacles (a plain visibility graph + Dijkstra).

Used to give generated scenarios their ``reference.shortest_length``; the feasibility test is the
planner's own (the core's segment test, the same tolerance policy). Circles are not polygonal: scenarios
with circles are rejected rather than answered approximately.
"""

from __future__ import annotations

import math
from typing import Callable, List, Optional, Tuple

from .scenario import Circle, Polygon, Rect, Scenario

Point = Tuple[float, float]


def dist(a: Point, b: Point) -> float:
    """Euclidean distance, as the planner computes it (Eq. 4; not math.dist, whose last bit may
    differ)."""
    dx = b[0] - a[0]
    dy = b[1] - a[1]
    return math.sqrt(dx * dx + dy * dy)


def dijkstra(
    n: int,
    src: int,
    dst: int,
    weight: Callable[[int, int], Optional[float]],
    heuristic: Callable[[int], float] = lambda u: 0.0,
) -> Optional[List[int]]:
    """Shortest node sequence src..dst on a dense graph (every pair a candidate edge, no tangent
    rule: independent of the planner's roadmap), guided by ``heuristic``; None if unreachable."""
    h = [heuristic(u) for u in range(n)]
    d = [math.inf] * n
    prev = [-1] * n
    done = [False] * n
    d[src] = 0.0
    while True:
        u = -1
        fu = math.inf
        for v in range(n):
            if not done[v] and d[v] < math.inf:
                fv = d[v] + h[v]
                if fv < fu:
                    u = v
                    fu = fv
        if u == -1:
            return None
        if u == dst:
            break
        done[u] = True
        for v in range(n):
            if done[v]:
                continue
            w = weight(u, v)
            if w is not None:
                nd = d[u] + w
                if nd < d[v]:
                    d[v] = nd
                    prev[v] = u
    seq = [dst]
    while seq[-1] != src:
        seq.append(prev[seq[-1]])
    seq.reverse()
    return seq


def shortest_path(scenario: Scenario) -> Optional[Tuple[float, List[Point]]]:
    """(length, path) of the shortest collision-free path for a point robot, or None if the goal is
    unreachable. Raises ValueError for circles or a robot radius (the graph is exact only without)."""
    if scenario.robot_radius != 0.0:
        raise ValueError("shortest_path: exact only for a point robot (robot_radius 0)")
    env = scenario.core_environment()
    corners: List[Point] = []
    for o in scenario.obstacles:
        if isinstance(o, Circle):
            raise ValueError("shortest_path: circles have no exact visibility graph")
        if isinstance(o, Rect):
            corners += [o.min, (o.max[0], o.min[1]), o.max, (o.min[0], o.max[1])]
        else:
            assert isinstance(o, Polygon)
            corners += list(o.points)
    nodes = [scenario.start, scenario.goal] + [c for c in corners if env.point_free(c)]
    goal = scenario.goal
    seq = dijkstra(
        len(nodes),
        0,
        1,
        lambda u, v: dist(nodes[u], nodes[v]) if env.segment_free(nodes[u], nodes[v]) else None,
        lambda u: dist(nodes[u], goal),
    )
    if seq is None:
        return None
    path = [nodes[i] for i in seq]
    return sum(dist(a, b) for a, b in zip(path, path[1:])), path
