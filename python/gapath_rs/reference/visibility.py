"""Visible space and the paper's visibility graph: the blob's local one (Algorithm 1 steps 3-4,
§III.B), searched by the roadmap's A*-guided Dijkstra (``roadmap.shortest_path``).

Twin: ``rust/src/visibility.rs``.
"""

from __future__ import annotations

from typing import List, Optional, Tuple

from .environment import Environment
from .geometry import Corner, Point
from .rng import Stream
from .roadmap import shortest_path

VISIBLE_TRIES = 32


#: Blob sizes a detour tries in turn, growing while the graph does not connect the two points.
BLOB_LEVELS = (8, 32, 128)


def detour(env: Environment, a: Point, b: Point, k: int) -> Optional[List[Point]]:
    """§III.B: the points of the shortest path from a to b around obstacle k's blob (k and the
    obstacles overlapping it): the visibility graph of a, b and the blob's free expanded vertices,
    edges entering the blob deleted, then Dijkstra (``shortest_path``, tangent edges only). When that
    detour runs into obstacles outside the blob, the same nodes are searched again with the edges
    entering any obstacle deleted; the blob grows through BLOB_LEVELS until a detour free of every
    obstacle is found. Falls back to the first blob-only detour; None if there is none."""
    found = free_detour(env, a, b, k)
    return None if found is None else found[0]


def free_detour(env: Environment, a: Point, b: Point, k: int) -> Optional[Tuple[List[Point], bool]]:
    """``detour``, with whether the detour is free of every obstacle (False for the blob-only
    fallback)."""
    blob = env.blobs[k]
    nodes: List[Corner] = []
    used = 0
    fallback = None
    for level in BLOB_LEVELS:
        group = blob[: min(level, len(blob))]
        if len(group) == used:
            break
        for j in group[used:]:
            nodes.extend(env.obstacle_corners(j))
        used = len(group)
        local = shortest_path(
            a,
            b,
            nodes,
            env.corner_slack,
            lambda p, q: not any(env.obstacle_blocks_fast(j, p, q) for j in group),
        )
        if local is None:
            continue
        legs = [a] + local + [b]
        if all(env.segment_free(p, q) for p, q in zip(legs, legs[1:])):
            return local, True
        # Around outside obstacles the path may bend at a blob corner the other way: no tangent rule.
        found = shortest_path(a, b, nodes, None, env.segment_free)
        if found is not None:
            return found, True
        if fallback is None:
            fallback = local
    return None if fallback is None else (fallback, False)


def visible_point(env: Environment, origin: Point, s: Stream) -> Optional[Point]:
    """A random point of the visible space of ``origin`` (one the robot reaches from it in a straight
    line): the first of up to VISIBLE_TRIES uniform draws in the bounds that is visible; None when
    none is."""
    x0, y0, x1, y1 = env.bounds
    r = env.robot_radius
    for _ in range(VISIBLE_TRIES):
        x = s.range(x0 + r, x1 - r)
        y = s.range(y0 + r, y1 - r)
        p = (x, y)
        if env.segment_free(origin, p):
            return p
    return None
