"""Shapes and the segment-versus-shape predicates (paper §II.B).

Twin: ``rust/src/geometry.rs``.

The tolerance policy for grazing contacts, the same in both implementations:

* point robot (radius 0): a segment is blocked when some point of it lies deeper than ``tol`` inside
  a shape (its distance to the shape's boundary exceeds ``tol``);
* robot radius ``r > 0``: blocked when the segment's distance to the shape is below ``r - tol``.

``tol`` is ``TOL_REL`` times the workspace diagonal. Points are ``(x, y)`` tuples.
"""

from __future__ import annotations

import math
from typing import List, Optional, Sequence, Tuple

Point = Tuple[float, float]

#: Grazing tolerance, relative to the workspace diagonal.
TOL_REL = 1e-9

# Unit directions every 22.5 degrees, written out so Rust and Python place circle vertices alike.
DIR16 = [
    (1.0, 0.0),
    (0.9238795325112867, 0.3826834323650898),
    (0.7071067811865476, 0.7071067811865476),
    (0.3826834323650898, 0.9238795325112867),
    (0.0, 1.0),
    (-0.3826834323650898, 0.9238795325112867),
    (-0.7071067811865476, 0.7071067811865476),
    (-0.9238795325112867, 0.3826834323650898),
    (-1.0, 0.0),
    (-0.9238795325112867, -0.3826834323650898),
    (-0.7071067811865476, -0.7071067811865476),
    (-0.3826834323650898, -0.9238795325112867),
    (0.0, -1.0),
    (0.3826834323650898, -0.9238795325112867),
    (0.7071067811865476, -0.7071067811865476),
    (0.9238795325112867, -0.3826834323650898),
]
#: 1 / cos(11.25 degrees): circumradius of the 16-gon whose apothem is 1.
SEC16 = 1.0195911582083184


def dist(a: Point, b: Point) -> float:
    """Euclidean distance (Eq. 4)."""
    dx = b[0] - a[0]
    dy = b[1] - a[1]
    return math.sqrt(dx * dx + dy * dy)


def orient(a: Point, b: Point, c: Point) -> float:
    """Twice the signed area of (a, b, c): positive when c is left of a->b."""
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def closest_param(p: Point, a: Point, b: Point) -> float:
    """Parameter in [0, 1] of the point of a->b closest to p (0 for a degenerate segment)."""
    dx = b[0] - a[0]
    dy = b[1] - a[1]
    l2 = dx * dx + dy * dy
    if l2 > 0.0:
        t = ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2
        return min(max(t, 0.0), 1.0)
    return 0.0


def dist_point_segment(p: Point, a: Point, b: Point) -> float:
    """Distance from p to segment a-b (workspace units)."""
    t = closest_param(p, a, b)
    q = (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
    return dist(p, q)


def segments_cross(a: Point, b: Point, c: Point, d: Point) -> bool:
    """True when a->b and c->d cross at a point interior to both."""
    o1 = orient(a, b, c)
    o2 = orient(a, b, d)
    o3 = orient(c, d, a)
    o4 = orient(c, d, b)
    return ((o1 > 0.0 and o2 < 0.0) or (o1 < 0.0 and o2 > 0.0)) and (
        (o3 > 0.0 and o4 < 0.0) or (o3 < 0.0 and o4 > 0.0)
    )


def dist_segment_segment(a: Point, b: Point, c: Point, d: Point) -> float:
    """Distance between segments a-b and c-d (0 when they cross)."""
    if segments_cross(a, b, c, d):
        return 0.0
    return min(
        min(
            min(dist_point_segment(a, c, d), dist_point_segment(b, c, d)),
            dist_point_segment(c, a, b),
        ),
        dist_point_segment(d, a, b),
    )


def point_in_polygon(p: Point, pts: Sequence[Point]) -> bool:
    """Even-odd test."""
    inside = False
    j = len(pts) - 1
    for i in range(len(pts)):
        pi = pts[i]
        pj = pts[j]
        if (pi[1] > p[1]) != (pj[1] > p[1]):
            xint = (pj[0] - pi[0]) * (p[1] - pi[1]) / (pj[1] - pi[1]) + pi[0]
            if p[0] < xint:
                inside = not inside
        j = i
    return inside


def dist_point_boundary(p: Point, pts: Sequence[Point]) -> float:
    """Distance from p to the boundary of polygon pts."""
    best = math.inf
    j = len(pts) - 1
    for i in range(len(pts)):
        best = min(best, dist_point_segment(p, pts[j], pts[i]))
        j = i
    return best


def dist_segment_polygon(a: Point, b: Point, pts: Sequence[Point]) -> float:
    """Distance from a->b to the closed polygon region (0 when they meet)."""
    if point_in_polygon(a, pts):
        return 0.0
    best = math.inf
    j = len(pts) - 1
    for i in range(len(pts)):
        best = min(best, dist_segment_segment(a, b, pts[j], pts[i]))
        j = i
    return best


def segment_enters_halfplanes(a: Point, b: Point, normals, offsets, depth: float) -> bool:
    """Cyrus-Beck: is there a point of a->b with n.x - off < -depth for every half-plane?"""
    lo = 0.0
    hi = 1.0
    for n, off in zip(normals, offsets):
        fa = n[0] * a[0] + n[1] * a[1] - off + depth
        fb = n[0] * b[0] + n[1] * b[1] - off + depth
        if fa < 0.0 and fb < 0.0:
            continue
        if fa >= 0.0 and fb >= 0.0:
            return False
        t = fa / (fa - fb)
        if fa >= 0.0:
            lo = max(lo, t)
        else:
            hi = min(hi, t)
        if lo >= hi:
            return False
    return lo < hi


def segment_enters_simple(a: Point, b: Point, pts: Sequence[Point], depth: float) -> bool:
    """Is some point of a->b inside the simple polygon deeper than ``depth``?

    The segment is cut where vertices touch it; each open piece is wholly inside or outside unless it
    properly crosses an edge, so one midpoint per piece decides.
    """
    dx = b[0] - a[0]
    dy = b[1] - a[1]
    l2 = dx * dx + dy * dy
    ln = math.sqrt(l2)
    ts = [0.0, 1.0]
    j = len(pts) - 1
    for i in range(len(pts)):
        p = pts[j]
        q = pts[i]
        j = i
        if l2 > 0.0:
            le = dist(p, q)
            s1 = orient(p, q, a) / le
            s2 = orient(p, q, b) / le
            s3 = orient(a, b, p) / ln
            s4 = orient(a, b, q) / ln
            if ((s1 > depth and s2 < -depth) or (s1 < -depth and s2 > depth)) and (
                (s3 > depth and s4 < -depth) or (s3 < -depth and s4 > depth)
            ):
                return True
            t = closest_param(p, a, b)
            c = (a[0] + t * dx, a[1] + t * dy)
            if dist(c, p) <= depth:
                ts.append(t)
    ts.sort()
    for k in range(1, len(ts)):
        t0, t1 = ts[k - 1], ts[k]
        if t1 > t0 or l2 == 0.0:
            tm = 0.5 * (t0 + t1)
            m = (a[0] + tm * dx, a[1] + tm * dy)
            if point_in_polygon(m, pts) and dist_point_boundary(m, pts) > depth:
                return True
        if l2 == 0.0:
            break
    return False


def signed_area2(pts: Sequence[Point]) -> float:
    """Twice the signed area of polygon pts (positive: counter-clockwise)."""
    s = 0.0
    for i in range(len(pts)):
        p = pts[i]
        q = pts[(i + 1) % len(pts)]
        s += p[0] * q[1] - q[0] * p[1]
    return s


class Shape:
    """An obstacle: a closed set. Subclasses: Rect, Circle, Convex, Simple."""

    def aabb(self) -> Tuple[Point, Point]:
        """The bounding box (lo, hi)."""
        raise NotImplementedError

    def blocks_segment(self, a: Point, b: Point, r: float, tol: float) -> bool:
        """True when segment a->b is blocked for a robot of radius r at tolerance tol (the policy above)."""
        raise NotImplementedError

    def distance_to_segment(self, a: Point, b: Point) -> float:
        """Distance from segment a->b to this shape (0 when they meet), closed form."""
        raise NotImplementedError

    def expanded_corners(self, e: float, rounded: bool) -> List["Corner"]:
        """Detour vertices: the convex corners pushed out by ``e`` (circles: a circumscribed
        16-gon), each with the directions of the two edges at that corner (for the tangency test).
        With ``rounded``, each polygon or rectangle corner becomes the corners of the outer polygon
        of the arc of radius ``e`` around it, ceil(phi / ROUND_STEP) of them for an exterior angle
        phi, at most ROUND_ERR * e outside the arc."""
        raise NotImplementedError


def tolerance_problem(shape: "Shape", tol: float) -> Optional[str]:
    """What makes a shape unusable at the workspace's tolerance, or None: a rectangle or disc thinner
    than 2 tol (no point of it lies deeper than tol, so it would block nothing), or a polygon with a
    vertex within 2 tol of an edge that is not its own (within tol: a self-intersection up to
    rounding; within 2 tol: a part thinner than the tolerance)."""
    if isinstance(shape, Rect):
        thin = min(shape.hi[0] - shape.lo[0], shape.hi[1] - shape.lo[1])
        if thin < 2.0 * tol:
            return f"thinner than 2 x tolerance ({thin!r} < {2.0 * tol!r}): it would block nothing"
        return None
    if isinstance(shape, Circle):
        if shape.radius < tol:
            return f"diameter {2.0 * shape.radius!r} is below 2 x tolerance ({2.0 * tol!r}): it would block nothing"
        return None
    pts = shape.pts  # type: ignore[attr-defined]
    n = len(pts)
    reach = 2.0 * tol
    for j in range(n):
        p, q = pts[j], pts[(j + 1) % n]
        lo = (min(p[0], q[0]), min(p[1], q[1]))
        hi = (max(p[0], q[0]), max(p[1], q[1]))
        for i, v in enumerate(pts):
            if i == j or i == (j + 1) % n:
                continue
            if (
                v[0] < lo[0] - reach
                or v[0] > hi[0] + reach
                or v[1] < lo[1] - reach
                or v[1] > hi[1] + reach
            ):
                continue
            d = dist_point_segment(v, p, q)
            if d < reach:
                return (
                    f"point {i} (counter-clockwise order) lies {d!r} from edge {j}, within 2 x tolerance ({reach!r}):"
                    " the polygon self-intersects up to rounding or is thinner than the tolerance"
                )
    return None


#: Angle (radians) below which a line counts as running along a corner's edge, besides the slack.
TANGENT_EPS = 1e-9


class Corner:
    """A convex corner of an obstacle, pushed out: a roadmap node. ``d1``, ``d2`` point from the corner
    along the shape's two edges there; the shape lies inside the wedge they span."""

    __slots__ = ("p", "d1", "d2")

    def __init__(self, p: Point, d1: Point, d2: Point) -> None:
        self.p = p
        self.d1 = d1
        self.d2 = d2

    def tangent(self, w: Point, length: float, slack: float) -> bool:
        """The line through the corner along ``w`` (of length ``length``) does not cut the wedge (the
        bitangent rule); within TANGENT_EPS + slack / |w| radians of an edge counts as along it (a
        segment's other end may sit up to ``slack`` off the edge's line)."""
        m = TANGENT_EPS * length + slack  # |w x d| <= (eps + slack/|w|) |w| |d|, squared
        return edge_side(w, self.d1, m) * edge_side(w, self.d2, m) >= 0


def edge_side(w: Point, d: Point, m: float) -> int:
    """The side of the line along ``w`` that direction ``d`` points to: 1 left, -1 right, 0 when
    |w x d| <= m |d| (on the line, up to m; m = angle * |w|)."""
    s = w[0] * d[1] - w[1] * d[0]
    if s * s <= m * m * (d[0] * d[0] + d[1] * d[1]):
        return 0  # along the edge, up to rounding
    return 1 if s > 0.0 else -1


class Rect(Shape):
    """Axis-aligned rectangle [min, max]."""

    NORMALS = ((-1.0, 0.0), (1.0, 0.0), (0.0, -1.0), (0.0, 1.0))

    def __init__(self, lo: Point, hi: Point) -> None:
        self.lo = lo
        self.hi = hi
        self.offsets = (-lo[0], hi[0], -lo[1], hi[1])
        self.corners = [lo, (hi[0], lo[1]), hi, (lo[0], hi[1])]

    def aabb(self):
        return self.lo, self.hi

    def blocks_segment(self, a, b, r, tol):
        if r > tol:  # a radius not above tol counts as a point robot
            return self.distance_to_segment(a, b) < r - tol
        return segment_enters_halfplanes(a, b, self.NORMALS, self.offsets, tol)

    def distance_to_segment(self, a, b):
        return dist_segment_polygon(a, b, self.corners)

    def expanded_corners(self, e, rounded):
        if rounded:
            return polygon_corners(self.corners, e, True)
        lo, hi = self.lo, self.hi
        w = hi[0] - lo[0]
        h = hi[1] - lo[1]
        return [
            Corner((lo[0] - e, lo[1] - e), (0.0, h), (w, 0.0)),
            Corner((hi[0] + e, lo[1] - e), (-w, 0.0), (0.0, h)),
            Corner((hi[0] + e, hi[1] + e), (0.0, -h), (-w, 0.0)),
            Corner((lo[0] - e, hi[1] + e), (w, 0.0), (0.0, -h)),
        ]


class Circle(Shape):
    """Disc."""

    def __init__(self, center: Point, radius: float) -> None:
        self.center = center
        self.radius = radius

    def aabb(self):
        c, r = self.center, self.radius
        return (c[0] - r, c[1] - r), (c[0] + r, c[1] + r)

    def blocks_segment(self, a, b, r, tol):
        if r > tol:  # a radius not above tol counts as a point robot
            return self.distance_to_segment(a, b) < r - tol
        return dist_point_segment(self.center, a, b) < self.radius - tol

    def distance_to_segment(self, a, b):
        return max(dist_point_segment(self.center, a, b) - self.radius, 0.0)

    def expanded_corners(self, e, rounded):
        rr = (self.radius + e) * SEC16
        c = self.center
        out = []
        for i, (dc, ds) in enumerate(DIR16):
            cp, sp = DIR16[(i + 15) % 16]
            cn, sn = DIR16[(i + 1) % 16]
            out.append(
                Corner((c[0] + rr * dc, c[1] + rr * ds), (cp - dc, sp - ds), (cn - dc, sn - ds))
            )
        return out


class _Polygon(Shape):
    """A polygon's points, counter-clockwise, with the shared distance and corner code."""

    def __init__(self, pts: List[Point]) -> None:
        self.pts = pts

    def aabb(self):
        xs = [p[0] for p in self.pts]
        ys = [p[1] for p in self.pts]
        return (min(xs), min(ys)), (max(xs), max(ys))

    def distance_to_segment(self, a, b):
        return dist_segment_polygon(a, b, self.pts)

    def expanded_corners(self, e, rounded):
        return polygon_corners(self.pts, e, rounded)


#: Relative error bound of the rounded corners (their outer polygon within ROUND_ERR * e of the arc).
ROUND_ERR = 0.01
#: The angle one piece of a rounded corner spans: 2 acos(1 / (1 + ROUND_ERR)), radians.
ROUND_STEP = 0.28167174713283466


def rotate(n: Point, a: float) -> Point:
    """``n`` rotated counter-clockwise by ``a`` radians."""
    c, s = math.cos(a), math.sin(a)
    return (n[0] * c - n[1] * s, n[0] * s + n[1] * c)


def polygon_corners(pts: Sequence[Point], e: float, rounded: bool) -> List["Corner"]:
    """The expanded corners of a counter-clockwise polygon (see ``Shape.expanded_corners``)."""
    n = len(pts)
    out = []
    for i in range(n):
        p = pts[(i + n - 1) % n]
        v = pts[i]
        q = pts[(i + 1) % n]
        if orient(p, v, q) <= 0.0:
            continue  # reflex or flat corners never carry a shortest path
        l1 = dist(p, v)
        l2 = dist(v, q)
        n1 = ((v[1] - p[1]) / l1, -(v[0] - p[0]) / l1)
        n2 = ((q[1] - v[1]) / l2, -(q[0] - v[0]) / l2)
        d_in = (p[0] - v[0], p[1] - v[1])
        d_out = (q[0] - v[0], q[1] - v[1])
        phi = math.atan2(n1[0] * n2[1] - n1[1] * n2[0], n1[0] * n2[0] + n1[1] * n2[1])
        pieces = max(1, math.ceil(phi / ROUND_STEP)) if rounded else 1
        if pieces == 1:
            # The corner of the square around the rounded one: both edge lines pushed out by e.
            k = e / max(1.0 + n1[0] * n2[0] + n1[1] * n2[1], 0.1)
            out.append(
                Corner((v[0] + k * (n1[0] + n2[0]), v[1] + k * (n1[1] + n2[1])), d_in, d_out)
            )
            continue
        # The outer polygon of the arc: its corners where consecutive tangents meet.
        step = phi / float(pieces)
        rho = e / math.cos(0.5 * step)
        for j in range(pieces):
            d = rotate(n1, (float(j) + 0.5) * step)
            if j == 0:
                d1 = d_in
            else:
                m = rotate(n1, float(j) * step)
                d1 = (m[1], -m[0])
            if j + 1 == pieces:
                d2 = d_out
            else:
                m = rotate(n1, float(j + 1) * step)
                d2 = (-m[1], m[0])
            out.append(Corner((v[0] + rho * d[0], v[1] + rho * d[1]), d1, d2))
    return out


class Convex(_Polygon):
    """Convex polygon, counter-clockwise, with outward unit normals and offsets (n.x <= off inside)."""

    def __init__(self, pts: List[Point]) -> None:
        super().__init__(pts)
        n = len(pts)
        self.normals = []
        self.offsets = []
        for i in range(n):
            p = pts[i]
            q = pts[(i + 1) % n]
            le = dist(p, q)
            nrm = ((q[1] - p[1]) / le, -(q[0] - p[0]) / le)
            self.offsets.append(nrm[0] * p[0] + nrm[1] * p[1])
            self.normals.append(nrm)

    def blocks_segment(self, a, b, r, tol):
        if r > tol:  # a radius not above tol counts as a point robot
            return self.distance_to_segment(a, b) < r - tol
        return segment_enters_halfplanes(a, b, self.normals, self.offsets, tol)


class Simple(_Polygon):
    """Simple (possibly non-convex) polygon, counter-clockwise."""

    def blocks_segment(self, a, b, r, tol):
        if r > tol:  # a radius not above tol counts as a point robot
            return self.distance_to_segment(a, b) < r - tol
        return segment_enters_simple(a, b, self.pts, tol)


def meeting_edges(points: Sequence[Point]) -> Optional[Tuple[int, int]]:
    """The first pair (i, j), i < j, of non-adjacent edges of the closed polygon that meet (edge i
    runs from point i to point i + 1), or None: every pair compared, in order. (The core sweeps
    over the edges' x-extents for the same answer.)"""
    n = len(points)
    for i in range(n):
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue
            a, b, c, d = points[i], points[i + 1], points[j], points[(j + 1) % n]
            if segments_cross(a, b, c, d) or dist_segment_segment(a, b, c, d) == 0.0:
                return (i, j)
    return None


def polygon_problem(points: Sequence[Point]) -> Optional[str]:
    """What is wrong with a polygon's points (fewer than 3, repeated, self-intersecting, flat), or None."""
    n = len(points)
    if n < 3:
        return f"needs at least 3 points, got {n}"
    for i in range(n):
        if points[i] == points[(i + 1) % n]:
            return f"point {i} is repeated by the next point"
    meeting = meeting_edges(points)
    if meeting is not None:
        return f"self-intersecting (edges {meeting[0]} and {meeting[1]} meet)"
    if signed_area2(points) == 0.0:
        return "zero area"
    return None


def polygon(points: Sequence[Point]) -> Shape:
    """A validated polygon shape: stored counter-clockwise; convex ones get half-planes."""
    problem = polygon_problem(points)
    if problem is not None:
        raise ValueError(f"polygon: {problem}")
    pts = [(float(x), float(y)) for x, y in points]
    if signed_area2(pts) < 0.0:
        pts.reverse()
    n = len(pts)
    if all(orient(pts[i], pts[(i + 1) % n], pts[(i + 2) % n]) >= 0.0 for i in range(n)):
        return Convex(pts)
    return Simple(pts)
