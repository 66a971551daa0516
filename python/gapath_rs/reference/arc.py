"""Circular arcs and their exact distances to points, segments and the obstacle shapes (closed
form, no sampling): what the curvature-bounded smoothing checks its fillets with.

Twin: ``rust/src/arc.rs``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence, Tuple

from .geometry import Circle, Point, Rect, dist, dist_point_segment, point_in_polygon

TAU = 2.0 * math.pi
HALF_PI = 0.5 * math.pi


def rem_euclid(a: float, m: float) -> float:
    """a modulo m (> 0) in [0, m), as Rust's ``f64::rem_euclid``."""
    r = math.fmod(a, m)
    return r + m if r < 0.0 else r


@dataclass(frozen=True)
class Arc:
    """The arc of the circle (center, radius) from angle ``start`` through ``sweep`` (radians;
    positive: counter-clockwise)."""

    center: Point
    radius: float
    start: float
    sweep: float

    def at(self, a: float) -> Point:
        return (
            self.center[0] + self.radius * math.cos(a),
            self.center[1] + self.radius * math.sin(a),
        )

    def start_point(self) -> Point:
        return self.at(self.start)

    def end_point(self) -> Point:
        return self.at(self.start + self.sweep)

    def length(self) -> float:
        return self.radius * abs(self.sweep)

    def heading_at(self, a: float) -> float:
        """The direction of travel at angle a (radians)."""
        return a + HALF_PI if self.sweep >= 0.0 else a - HALF_PI

    def contains_angle(self, a: float) -> bool:
        """True when angle a lies within the swept range (ends included)."""
        if self.sweep >= 0.0:
            d = rem_euclid(a - self.start, TAU)
        else:
            d = rem_euclid(self.start - a, TAU)
        return d <= abs(self.sweep)

    def distance_to_point(self, p: Point) -> float:
        dx, dy = p[0] - self.center[0], p[1] - self.center[1]
        d = math.sqrt(dx * dx + dy * dy)
        if d > 0.0 and self.contains_angle(math.atan2(dy, dx)):
            return abs(d - self.radius)
        return min(dist(p, self.start_point()), dist(p, self.end_point()))

    def meets_segment(self, a: Point, b: Point) -> bool:
        fx, fy = a[0] - self.center[0], a[1] - self.center[1]
        dx, dy = b[0] - a[0], b[1] - a[1]
        qa = dx * dx + dy * dy
        qb = 2.0 * (fx * dx + fy * dy)
        qc = fx * fx + fy * fy - self.radius * self.radius
        if qa == 0.0:
            return qc == 0.0 and self.contains_angle(math.atan2(fy, fx))
        disc = qb * qb - 4.0 * qa * qc
        if disc < 0.0:
            return False
        root = math.sqrt(disc)
        for t in ((-qb - root) / (2.0 * qa), (-qb + root) / (2.0 * qa)):
            if 0.0 <= t <= 1.0:
                x, y = fx + t * dx, fy + t * dy
                if self.contains_angle(math.atan2(y, x)):
                    return True
        return False

    def distance_to_segment(self, a: Point, b: Point) -> float:
        """Distance between a->b and the arc (0 when they meet): the ends' distances to the other
        and the segment's point nearest the centre, when outside the circle in the swept range."""
        if self.meets_segment(a, b):
            return 0.0
        best = min(
            self.distance_to_point(a),
            self.distance_to_point(b),
            dist_point_segment(self.start_point(), a, b),
            dist_point_segment(self.end_point(), a, b),
        )
        dx, dy = b[0] - a[0], b[1] - a[1]
        l2 = dx * dx + dy * dy
        if l2 > 0.0:
            t = ((self.center[0] - a[0]) * dx + (self.center[1] - a[1]) * dy) / l2
            t = min(max(t, 0.0), 1.0)
            qx, qy = a[0] + t * dx - self.center[0], a[1] + t * dy - self.center[1]
            d = math.sqrt(qx * qx + qy * qy)
            if d > self.radius and self.contains_angle(math.atan2(qy, qx)):
                best = min(best, d - self.radius)
        return best

    def distance_to_shape(self, shape) -> float:
        """Distance from the arc to an obstacle shape (0 when they meet or the arc is inside)."""
        if isinstance(shape, Circle):
            return max(self.distance_to_point(shape.center) - shape.radius, 0.0)
        pts = shape.corners if isinstance(shape, Rect) else shape.pts
        return self._distance_to_polygon(pts)

    def _distance_to_polygon(self, pts: Sequence[Point]) -> float:
        if point_in_polygon(self.start_point(), pts):
            return 0.0
        best = math.inf
        j = len(pts) - 1
        for i in range(len(pts)):
            best = min(best, self.distance_to_segment(pts[j], pts[i]))
            j = i
        return best

    def bbox(self) -> Tuple[Point, Point]:
        """The arc's bounding box: its ends and the axis-extreme points it sweeps through."""
        s, e = self.start_point(), self.end_point()
        lo = [min(s[0], e[0]), min(s[1], e[1])]
        hi = [max(s[0], e[0]), max(s[1], e[1])]
        cx, cy, r = self.center[0], self.center[1], self.radius
        for k in range(4):
            a = float(k) * HALF_PI
            if self.contains_angle(a):
                p = self.at(a)
                p = ((cx + r, p[1]), (p[0], cy + r), (cx - r, p[1]), (p[0], cy - r))[k]
                lo = [min(lo[0], p[0]), min(lo[1], p[1])]
                hi = [max(hi[0], p[0]), max(hi[1], p[1])]
        return (lo[0], lo[1]), (hi[0], hi[1])


def heading(a: Point, b: Point) -> float:
    """The heading of a->b (radians)."""
    return math.atan2(b[1] - a[1], b[0] - a[0])


def turn(h0: float, h1: float) -> float:
    """The signed turn from heading h0 to h1, in (-pi, pi]."""
    d = rem_euclid(h1 - h0, TAU)
    return d - TAU if d > math.pi else d
