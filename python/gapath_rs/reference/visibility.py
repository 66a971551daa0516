"""Visible space, the local visibility graph and Dijkstra (Algorithm 1 steps 3-4, §III.B)."""

from __future__ import annotations

import math
from typing import Callable, List, Optional

from .environment import Environment
from .geometry import Point, dist
from .rng import Stream

VISIBLE_TRIES = 32
VISIBLE_CANDIDATES = 1


def dijkstra(
    n: int,
    src: int,
    dst: int,
    weight: Callable[[int, int], Optional[float]],
    heuristic: Callable[[int], float] = lambda u: 0.0,
) -> Optional[List[int]]:
    """Shortest node sequence src..dst on a dense graph, guided by ``heuristic`` (a lower bound of the
    distance to dst; 0 gives plain Dijkstra, the straight line gives A*, same path length, fewer nodes
    settled). ``weight(u, v)`` is called once per edge leaving a settled node; ties go to the lowest index."""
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


#: Blob sizes a detour tries in turn, growing while the graph does not connect the two points.
BLOB_LEVELS = (8, 32, 128)


def detour(env: Environment, a: Point, b: Point, k: int) -> Optional[List[Point]]:
    """§III.B: the points of the shortest path from a to b around obstacle k's blob (k and the
    obstacles overlapping it): the visibility graph of a, b and the blob's free expanded vertices,
    edges entering the blob deleted, then Dijkstra guided by the straight-line distance to b (A*).
    When that detour runs into obstacles outside the blob, the graph is searched again with the edges
    entering any obstacle deleted; the blob grows through BLOB_LEVELS until a detour free of every
    obstacle is found. Falls back to the first blob-only detour; None if there is none."""
    blob = env.blobs[k]
    nodes = [a, b]
    used = 0
    fallback = None
    for level in BLOB_LEVELS:
        group = blob[: min(level, len(blob))]
        if len(group) == used:
            break
        for j in group[used:]:
            nodes.extend(env.detour_vertices[j])
        used = len(group)

        def search(free: Callable[[Point, Point], bool]) -> Optional[List[Point]]:
            seq = dijkstra(
                len(nodes),
                0,
                1,
                lambda u, v: dist(nodes[u], nodes[v]) if free(nodes[u], nodes[v]) else None,
                lambda u: dist(nodes[u], b),
            )
            return None if seq is None else [nodes[i] for i in seq[1:-1]]

        local = search(lambda p, q: not any(env.obstacle_blocks_fast(j, p, q) for j in group))
        if local is None:
            continue
        legs = [a] + local + [b]
        if all(env.segment_free(p, q) for p, q in zip(legs, legs[1:])):
            return local
        found = search(env.segment_free)
        if found is not None:
            return found
        if fallback is None:
            fallback = local
    return fallback


def visible_point(env: Environment, start: Point, goal: Point, s: Stream) -> Optional[Point]:
    """A random point of the visible space of ``start``: of the first few visible draws, the one nearest the goal."""
    x0, y0, x1, y1 = env.bounds
    r = env.radius
    best = None
    found = 0
    for _ in range(VISIBLE_TRIES):
        x = s.range(x0 + r, x1 - r)
        y = s.range(y0 + r, y1 - r)
        p = (x, y)
        if env.segment_free(start, p):
            d = dist(p, goal)
            if best is None or d < best[0]:
                best = (d, p)
            found += 1
            if found == VISIBLE_CANDIDATES:
                break
    return None if best is None else best[1]
