"""An independent judge of the GPPC any-angle rules (``Problem_Definition.md`` of
gppc-dev/startkit-anyangle), in exact rational arithmetic: our own reading of the rules, not a copy
of the startkit's validator, and sharing no code with ``rust/src/grid.rs``.

The plane: cell (x, y) is [x, x+1] x [y, y+1]; ``occ[y, x]`` true where blocked; outside the map is
blocked. A segment is cut at every crossing of a grid line; each piece is judged by its midpoint
(inside a cell: the cell must be free; on a grid line: one of its two cells must be free), and
every crossing that is a lattice point must not be a double corner. A path's points on double
corners: a start or goal leaves through the closed quadrant of its own cell (x, y); an interior
point is entered and left through the same free quadrant. Also: every point in the map, no
segment shorter than 0.01.

``shortest_length`` is Dijkstra over the full visibility graph of the convex corners (one blocked
cell of four) and the two ends, with this judge's segment test: for maps of a few hundred cells.
"""

from __future__ import annotations

import heapq
import math
from fractions import Fraction
from typing import List, Optional, Sequence, Tuple

import numpy as np

F = Fraction
Pt = Tuple[Fraction, Fraction]


def blocked(occ: np.ndarray, x: int, y: int) -> bool:
    h, w = occ.shape
    return not (0 <= x < w and 0 <= y < h) or bool(occ[y, x])


def quad(occ: np.ndarray, x: int, y: int) -> Tuple[bool, bool, bool, bool]:
    """Cells around lattice point (x, y): (x-1, y-1), (x, y-1), (x-1, y), (x, y)."""
    return (
        blocked(occ, x - 1, y - 1),
        blocked(occ, x, y - 1),
        blocked(occ, x - 1, y),
        blocked(occ, x, y),
    )


def is_double_corner(occ: np.ndarray, x: int, y: int) -> bool:
    ul, ur, dl, dr = quad(occ, x, y)
    return (ul and dr and not ur and not dl) or (ur and dl and not ul and not dr)


def _exact(p: Sequence[float]) -> Pt:
    return (F(p[0]), F(p[1]))


def _integral(v: Fraction) -> bool:
    return v.denominator == 1


def _piece_blocked(occ: np.ndarray, m: Pt) -> bool:
    """Is the piece of a segment between two grid crossings, whose midpoint is m, blocked: inside
    a blocked cell, or along an edge both of whose cells are blocked?"""
    ix, iy = _integral(m[0]), _integral(m[1])
    fx, fy = math.floor(m[0]), math.floor(m[1])
    if not ix and not iy:
        return blocked(occ, fx, fy)
    if ix and not iy:
        return blocked(occ, fx - 1, fy) and blocked(occ, fx, fy)
    if iy and not ix:
        return blocked(occ, fx, fy - 1) and blocked(occ, fx, fy)
    return False


def segment_free(occ: np.ndarray, a: Sequence[float], b: Sequence[float]) -> bool:
    """Is the open segment a-b free by the rules (its ends' quadrant rules aside)?"""
    pa, pb = _exact(a), _exact(b)
    d = (pb[0] - pa[0], pb[1] - pa[1])
    if d == (0, 0):
        return True
    ts = {F(0), F(1)}
    for k in (0, 1):
        if d[k] != 0:
            lo, hi = sorted((pa[k], pb[k]))
            for v in range(math.ceil(lo), math.floor(hi) + 1):
                ts.add((v - pa[k]) / d[k])
    order = sorted(t for t in ts if 0 <= t <= 1)
    at = [(pa[0] + t * d[0], pa[1] + t * d[1]) for t in order]
    for i in range(len(order) - 1):
        m = ((at[i][0] + at[i + 1][0]) / 2, (at[i][1] + at[i + 1][1]) / 2)
        if _piece_blocked(occ, m):
            return False
    for p in at[1:-1]:
        if _integral(p[0]) and _integral(p[1]) and is_double_corner(occ, int(p[0]), int(p[1])):
            return False
    return True


def _quadrant(d: Pt) -> Optional[Tuple[int, int]]:
    """The closed quadrants (sx, sy) a direction lies in: None for the zero vector."""
    if d == (0, 0):
        return None
    return (1 if d[0] > 0 else -1 if d[0] < 0 else 0, 1 if d[1] > 0 else -1 if d[1] < 0 else 0)


def _in_closed(d: Pt, q: Tuple[int, int]) -> bool:
    return d[0] * q[0] >= 0 and d[1] * q[1] >= 0


def point_legal(occ: np.ndarray, p: Sequence[float]) -> bool:
    """Is p a legal GPPC-style query point (in the map; not in a blocked cell; an edge or lattice
    point with a free side; a double corner only when its own cell is free)?"""
    h, w = occ.shape
    x, y = _exact(p)
    if not (0 <= x <= w and 0 <= y <= h):
        return False
    ix, iy = _integral(x), _integral(y)
    fx, fy = math.floor(x), math.floor(y)
    if ix and iy:
        if is_double_corner(occ, fx, fy):
            return not blocked(occ, fx, fy)
        return not all(quad(occ, fx, fy))
    if ix:
        return not (blocked(occ, fx - 1, fy) and blocked(occ, fx, fy))
    if iy:
        return not (blocked(occ, fx, fy - 1) and blocked(occ, fx, fy))
    return not blocked(occ, fx, fy)


def path_valid(occ: np.ndarray, path: Sequence[Sequence[float]]) -> Tuple[bool, str]:
    """(valid, why not) for a whole path by the rules above."""
    pts = [_exact(p) for p in path]
    h, w = occ.shape
    for i, p in enumerate(pts):
        if not (0 <= p[0] <= w and 0 <= p[1] <= h):
            return False, f"point {i} outside the map"
    for i in range(len(pts) - 1):
        d = (pts[i + 1][0] - pts[i][0], pts[i + 1][1] - pts[i][1])
        if d[0] ** 2 + d[1] ** 2 < F(1, 10000):
            return False, f"segment {i} shorter than 0.01"
        if not segment_free(occ, path[i], path[i + 1]):
            return False, f"segment {i} crosses a wall"
    for i, p in enumerate(pts):
        if not (_integral(p[0]) and _integral(p[1])):
            continue
        x, y = int(p[0]), int(p[1])
        if not is_double_corner(occ, x, y):
            continue
        ins = [] if i == 0 else [(pts[i - 1][0] - p[0], pts[i - 1][1] - p[1])]
        outs = [] if i == len(pts) - 1 else [(pts[i + 1][0] - p[0], pts[i + 1][1] - p[1])]
        if i == 0 or i == len(pts) - 1:
            if blocked(occ, x, y) or not all(_in_closed(d, (1, 1)) for d in ins + outs):
                return False, f"point {i}: a double corner left outside its own cell's quadrant"
        else:
            free = [q for q in ((1, 1), (-1, -1), (1, -1), (-1, 1)) if not _cell_of(occ, x, y, q)]
            if not any(_in_closed(ins[0], q) and _in_closed(outs[0], q) for q in free):
                return False, f"point {i}: a double corner crossed"
    return True, ""


def _cell_of(occ: np.ndarray, x: int, y: int, q: Tuple[int, int]) -> bool:
    """Is the cell of lattice point (x, y) towards quadrant q blocked?"""
    return blocked(occ, x if q[0] > 0 else x - 1, y if q[1] > 0 else y - 1)


def convex_corners(occ: np.ndarray) -> List[Tuple[int, int]]:
    h, w = occ.shape
    return [(x, y) for y in range(h + 1) for x in range(w + 1) if sum(quad(occ, x, y)) == 1]


def _end_ok(occ: np.ndarray, p: Pt, d: Pt) -> bool:
    """May a path leave end p in direction d (or reach it from direction d, pointing back)?"""
    if _integral(p[0]) and _integral(p[1]) and is_double_corner(occ, int(p[0]), int(p[1])):
        return _in_closed(d, (1, 1))
    return True


def shortest_length(occ: np.ndarray, a: Sequence[float], b: Sequence[float]) -> Optional[float]:
    """The exact any-angle shortest length from a to b (None: unreachable), by Dijkstra over the
    full visibility graph; each length is summed in floats from exact vertices."""
    pa, pb = _exact(a), _exact(b)
    if pa == pb:
        return 0.0
    nodes: List[Pt] = [pa, pb] + [(F(x), F(y)) for x, y in convex_corners(occ)]
    n = len(nodes)

    def edge(i: int, j: int) -> bool:
        p, q = nodes[i], nodes[j]
        d = (q[0] - p[0], q[1] - p[1])
        back = (-d[0], -d[1])
        if i in (0, 1) and not _end_ok(occ, p, d):
            return False
        if j in (0, 1) and not _end_ok(occ, q, back):
            return False
        return segment_free(occ, (p[0], p[1]), (q[0], q[1]))

    dist = [math.inf] * n
    dist[0] = 0.0
    heap = [(0.0, 0)]
    done = [False] * n
    while heap:
        du, u = heapq.heappop(heap)
        if done[u]:
            continue
        if u == 1:
            return du
        done[u] = True
        for v in range(1, n):
            if done[v] or not edge(u, v):
                continue
            dv = du + math.hypot(float(nodes[v][0] - nodes[u][0]), float(nodes[v][1] - nodes[u][1]))
            if dv < dist[v]:
                dist[v] = dv
                heapq.heappush(heap, (dv, v))
    return None
