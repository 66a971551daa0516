"""Independent judges of "no path through a wall" (shapely, never the planner's own predicate), shared by
the tests and ``benches/walls.py``."""

from __future__ import annotations

import math

import numpy as np
import shapely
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


#: The judge's probe offset: beyond the planner's tolerance (1e-9 of the diagonal, 1.4e-7 here).
EPS = 1e-6


def interior_at(sc, xs, ys, ts):
    """Per sample (x, y at time t): is the point inside the interior of the union of the obstacles
    present then and the outside of the bounds? A point is interior when each of its four probes
    (±EPS, ±EPS) lies in a closed obstacle (moved to time t) or outside the bounds: exact for
    axis-aligned rectangles with edges farther apart than EPS."""
    x0, y0, x1, y1 = sc.bounds
    inside = np.zeros(len(xs), dtype=bool)
    for dx in (-EPS, EPS):
        for dy in (-EPS, EPS):
            px, py = xs + dx, ys + dy
            covered = (px < x0) | (px > x1) | (py < y0) | (py > y1)
            for o in sc.obstacles:
                vx, vy = o.velocity
                there = np.ones(len(ts), dtype=bool)
                if o.appears_at is not None:
                    there &= ts >= o.appears_at
                if o.disappears_at is not None:
                    there &= ts < o.disappears_at
                # In the obstacle's frame it stays where it is at time 0.
                geom = shapely.box(*o.min, *o.max)
                covered |= there & shapely.intersects_xy(geom, px - vx * ts, py - vy * ts)
            inside = covered if (dx, dy) == (-EPS, -EPS) else inside & covered
    return inside


def crosses_a_wall(sc, timed, step=0.01):
    """Does the timed path pass through the union's interior at any instant every ``step`` units of
    travel (and at each waypoint while it waits)?"""
    t_end = timed.arrival
    n = max(int(math.ceil(t_end * timed.speed / step)), 2)
    ts = np.concatenate([np.linspace(timed.arrive[0], t_end, n), timed.arrive, timed.depart])
    pos = np.array([timed.position(float(t)) for t in ts])
    return bool(interior_at(sc, pos[:, 0], pos[:, 1], ts).any())


def g1_by_positions(s, start_heading, goal_heading, step, noise=1e-6):
    """Dense-sampling judge of G1 from positions alone (not the pieces' own headings): the
    direction between consecutive samples turns by at most step / R between them, the first and
    last directions are the headings asked for; True when it holds. Moves shorter than ``noise``
    (units) have no direction to judge: pieces meet to within the planner's tolerance (1e-9 of
    the diagonal), and a line shorter than that is left out."""
    rows = s.sample(step)[:, :2]
    d = np.diff(rows, axis=0)
    d = d[np.hypot(d[:, 0], d[:, 1]) > noise]
    if len(d) == 0:  # no length (start at the goal): the two headings, if both given, agree
        if start_heading is None or goal_heading is None:
            return True
        return abs(np.angle(np.exp(1j * (goal_heading - start_heading)))) <= 1e-9
    h = np.arctan2(d[:, 1], d[:, 0])
    limit = step / s.min_turn_radius * 1.01 + 1e-6
    turns = np.abs(np.angle(np.exp(1j * np.diff(h))))
    ok = len(turns) == 0 or turns.max() <= limit
    for want, got in ((start_heading, h[0]), (goal_heading, h[-1])):
        if want is not None:
            ok &= abs(np.angle(np.exp(1j * (got - want)))) <= limit
    return bool(ok)
