"""Visible space, the visibility graphs (the blob's local one, Algorithm 1 steps 3-4, §III.B; the global
roadmap of method ours) and their A*-guided Dijkstra.

Twin: ``rust/src/visibility.rs``.
"""

from __future__ import annotations

import heapq
import math
from typing import Callable, List, Optional, Sequence, Tuple

from .environment import Environment
from .geometry import Corner, Point, dist
from .rng import Stream

VISIBLE_TRIES = 32


def never() -> bool:
    """A ``halted`` that never halts."""
    return False


def shortest_path(
    a: Point,
    b: Point,
    corners: Sequence[Corner],
    tangent_slack: Optional[float],
    free: Callable[[Point, Point], bool],
    halted: Callable[[], bool] = never,
    lazy_ends: bool = False,
) -> Optional[List[Point]]:
    """Dijkstra on the visibility graph of a, b and ``corners`` (nodes 0, 1, 2...), guided by the
    straight-line distance to b (A*). Nodes are joined where ``free`` says the segment is; with
    ``tangent_slack`` (see ``Corner.tangent``) only where it is also tangent to the obstacle at each
    corner end (the reduced visibility graph). Edges are tested lazily, only when they would shorten
    the known distance to their end; ties go to the lowest node. With ``lazy_ends`` (the global
    roadmap), the edges from a and those to b are tested only when their entry is popped (lazy A*:
    still a shortest path; a's edges to every corner would otherwise each cost a test). An entry is
    (estimate, node, pending, parent), popped smallest first. Returns the corners between a and b, or
    None when b cannot be reached or ``halted`` (asked before each node is settled) says to give up."""
    n = len(corners) + 2

    def point(i: int) -> Point:
        """Node i of the graph: a, b, then the corners."""
        return a if i == 0 else b if i == 1 else corners[i - 2].p

    d = [math.inf] * n
    prev = [-1] * n
    done = [False] * n
    d[0] = 0.0
    open_ = [(dist(a, b), 0, 0, 0)]
    while open_:
        _, u, pending, parent = heapq.heappop(open_)
        if done[u]:
            continue
        if pending:
            pp, pu = point(parent), point(u)
            if not free(pp, pu):
                continue
            g = d[parent] + dist(pp, pu)
            if g < d[u]:
                d[u] = g
                prev[u] = parent
        if u == 1:
            break
        if halted():
            return None
        done[u] = True
        pu = point(u)
        for v in range(1, n):
            if done[v]:
                continue
            pv = point(v)
            length = dist(pu, pv)
            nd = d[u] + length
            if nd >= d[v] or not _tangent_ends(corners, u, v, pu, pv, length, tangent_slack):
                continue
            if lazy_ends and (u == 0 or v == 1):
                heapq.heappush(open_, (nd + dist(pv, b), v, 1, u))
                continue
            if not free(pu, pv):
                continue
            d[v] = nd
            prev[v] = u
            heapq.heappush(open_, (nd + dist(pv, b), v, 0, 0))
    return None if d[1] == math.inf else _corners_to(1, prev, point)


def _corners_to(v: int, prev: Sequence[int], point: Callable[[int], Point]) -> List[Point]:
    """The points of the nodes between node 0 and node v, following ``prev`` back from v."""
    seq = []
    i = prev[v]
    while i != 0:
        seq.append(point(i))
        i = prev[i]
    seq.reverse()
    return seq


def _tangent_ends(
    corners: Sequence[Corner],
    u: int,
    v: int,
    pu: Point,
    pv: Point,
    length: float,
    slack: Optional[float],
) -> bool:
    """The reduced graph's rule for edge u->v: tangent to the obstacle at each corner end (always
    true without ``slack``)."""
    if slack is None:
        return True
    w = (pv[0] - pu[0], pv[1] - pu[1])
    return not (
        (u >= 2 and not corners[u - 2].tangent(w, length, slack))
        or (v >= 2 and not corners[v - 2].tangent(w, length, slack))
    )


#: Blob sizes a detour tries in turn, growing while the graph does not connect the two points.
BLOB_LEVELS = (8, 32, 128)


def detour(
    env: Environment, a: Point, b: Point, k: int, halted: Callable[[], bool] = never
) -> Optional[List[Point]]:
    """§III.B: the points of the shortest path from a to b around obstacle k's blob (k and the
    obstacles overlapping it): the visibility graph of a, b and the blob's free expanded vertices,
    edges entering the blob deleted, then Dijkstra (``shortest_path``, tangent edges only). When that
    detour runs into obstacles outside the blob, the same nodes are searched again with the edges
    entering any obstacle deleted; the blob grows through BLOB_LEVELS until a detour free of every
    obstacle is found. Falls back to the first blob-only detour; None if there is none."""
    found = free_detour(env, a, b, k, halted)
    return None if found is None else found[0]


def free_detour(
    env: Environment, a: Point, b: Point, k: int, halted: Callable[[], bool] = never
) -> Optional[Tuple[List[Point], bool]]:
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
            halted,
        )
        if local is None:
            continue
        legs = [a] + local + [b]
        if all(env.segment_free(p, q) for p, q in zip(legs, legs[1:])):
            return local, True
        # Around outside obstacles the path may bend at a blob corner the other way: no tangent rule.
        found = shortest_path(a, b, nodes, None, env.segment_free, halted)
        if found is not None:
            return found, True
        if fallback is None:
            fallback = local
    return None if fallback is None else (fallback, False)


def roadmap_path(
    env: Environment, a: Point, b: Point, halted: Callable[[], bool] = never
) -> Optional[List[Point]]:
    """Ours, not the paper's: the shortest path from a to b on the global roadmap, the reduced
    visibility graph of a, b and every obstacle's free expanded corner (see ``shortest_path``).
    Returns the corners between a and b, or None when b cannot be reached."""
    return shortest_path(
        a, b, env.corners, env.corner_slack, env.segment_free, halted, lazy_ends=True
    )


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
