"""Independent judges of "no path through a wall" (shapely, never the planner's own predicate), shared by
the tests and ``benches/walls.py``."""

from __future__ import annotations

import numpy as np
from shapely import STRtree
from shapely.geometry import LineString, Point, box
from shapely.ops import unary_union


def grid_region(occ: np.ndarray, bounds, resolution: float, y_down: bool):
    """The union of a grid map's blocked cells, built row by row from runs of cells (not from the
    planner's merged rectangles)."""
    x0, y0, _, y1 = bounds
    boxes = []
    for r in range(occ.shape[0]):
        row = occ[r]
        c = 0
        while c < len(row):
            if row[c]:
                e = c
                while e < len(row) and row[e]:
                    e += 1
                lo_y = y0 + r * resolution if y_down else y1 - (r + 1) * resolution
                boxes.append(box(x0 + c * resolution, lo_y, x0 + e * resolution, lo_y + resolution))
                c = e
            else:
                c += 1
    return unary_union(boxes)


def grid_pinches(occ: np.ndarray, bounds, resolution: float, y_down: bool):
    """World points where two blocked cells touch only at a corner (both other cells of the 2x2 block
    free): a wall with no passage, which a path must not cross."""
    x0, y0, _, y1 = bounds
    out = []
    rows, cols = occ.shape
    for r in range(rows - 1):
        for c in range(cols - 1):
            a, b, d, e = occ[r, c], occ[r, c + 1], occ[r + 1, c], occ[r + 1, c + 1]
            if (a and e and not b and not d) or (b and d and not a and not e):
                y = y0 + (r + 1) * resolution if y_down else y1 - (r + 1) * resolution
                out.append((x0 + (c + 1) * resolution, y))
    return out


class WallJudge:
    """Says whether a path enters the region's interior deeper than ``depth`` or crosses a pinch."""

    def __init__(self, region, pinches=(), depth: float = 1e-6) -> None:
        self.inner = region.buffer(-depth)
        self.pinches = [Point(p) for p in pinches]
        self.tree = STRtree(self.pinches) if self.pinches else None

    def segment_ok(self, a, b) -> bool:
        line = LineString([a, b]) if tuple(a) != tuple(b) else Point(a)
        if line.intersects(self.inner):
            return False
        if self.tree is not None:
            for i in self.tree.query(line.buffer(1e-7)):
                if line.distance(self.pinches[int(i)]) < 1e-7:
                    return False
        return True

    def path_ok(self, path) -> bool:
        pts = [tuple(map(float, p)) for p in path]
        return all(self.segment_ok(a, b) for a, b in zip(pts, pts[1:]))


def random_grid_points(occ: np.ndarray, n: int, rng: np.random.Generator):
    """n random points of a MovingAI-style grid (cell (x, y) = [x, x+1] x [y, y+1]): half free cell
    centres, half cell corners on the boundary of the walls or in the open (never inside a wall or on a
    pinch)."""
    rows, cols = occ.shape
    out = []
    while len(out) < n:
        if len(out) % 2 == 0:
            r, c = int(rng.integers(rows)), int(rng.integers(cols))
            if not occ[r, c]:
                out.append((c + 0.5, r + 0.5))
        else:
            x, y = int(rng.integers(1, cols)), int(rng.integers(1, rows))
            around = [occ[y - 1, x - 1], occ[y - 1, x], occ[y, x - 1], occ[y, x]]
            pinch = (around[0] and around[3] and not around[1] and not around[2]) or (
                around[1] and around[2] and not around[0] and not around[3]
            )
            if not all(around) and not pinch:
                out.append((float(x), float(y)))
    return out


def aligned_grid_pairs(occ: np.ndarray, n: int, rng: np.random.Generator):
    """n start/goal pairs of usable cell corners (as in random_grid_points) on one grid line, row or
    column: the queries that run along walls made of rectangles sharing edges."""
    corners = random_grid_points(occ, 8 * n, rng)[1::2]
    by_x, by_y = {}, {}
    for p in corners:
        by_x.setdefault(p[0], []).append(p)
        by_y.setdefault(p[1], []).append(p)
    lines = [v for v in list(by_x.values()) + list(by_y.values()) if len(v) > 1]
    out = []
    while len(out) < 2 * n:
        line = lines[int(rng.integers(len(lines)))]
        i, j = rng.choice(len(line), 2, replace=False)
        out += [line[int(i)], line[int(j)]]
    return out
