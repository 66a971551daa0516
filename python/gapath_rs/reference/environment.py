"""The workspace: bounds, obstacles, robot radius (paper Fig. 1).

Twin: ``rust/src/environment.rs`` and, for the broad phase, ``rust/src/broad_phase.rs``.

The reference scans every obstacle's padded bounding box where Rust walks a uniform grid (or asks a
BVH); both broad phases are conservative (boxes inflated by radius + tol), so the exact tests alone
decide and the two agree.
"""

from __future__ import annotations

import math
from typing import List, Optional, Sequence, Tuple

from . import contact
from .geometry import TOL_REL, Circle, Corner, Point, Rect, Shape, tolerance_problem


def num(x: float) -> str:
    """A number for a message, to 12 significant digits (no float noise; ``fmt_num`` in Rust)."""
    return f"{float(x):.12g}"


def point(p: Sequence[float]) -> str:
    """``(x, y)`` for a message."""
    return f"({num(p[0])}, {num(p[1])})"


#: A point robot's detour vertices sit this far (relative to the diagonal) outside the obstacles;
#: a disc's sit on its clearance boundary (Rust's corner_offset).
MARGIN_REL = 1e-6
#: A blob (obstacles with overlapping boxes) is listed breadth first, up to this many members.
BLOB_MAX = 128


def segment_hits_box(a: Point, b: Point, lo: Point, hi: Point) -> bool:
    """Slab test: does segment a->b meet the box [lo, hi]?"""
    t0 = 0.0
    t1 = 1.0
    for s, d, lb, h in ((a[0], b[0] - a[0], lo[0], hi[0]), (a[1], b[1] - a[1], lo[1], hi[1])):
        if d == 0.0:
            if s < lb or s > h:
                return False
        else:
            inv = 1.0 / d
            ta = (lb - s) * inv
            tb = (h - s) * inv
            if ta > tb:
                ta, tb = tb, ta
            t0 = max(t0, ta)
            t1 = min(t1, tb)
            if t0 > t1:
                return False
    return True


def dist2_point_box(p: Point, lo: Point, hi: Point) -> float:
    """Squared distance from p to the box [lo, hi] (0 inside it)."""
    dx = max(max(lo[0] - p[0], 0.0), p[0] - hi[0])
    dy = max(max(lo[1] - p[1], 0.0), p[1] - hi[1])
    return dx * dx + dy * dy


def originals(shapes: Sequence[Shape]) -> List[int]:
    """For each shape, the index of the first one identical to it (same kind and numbers; -0.0 and
    0.0 count equal, as in Python's float equality)."""
    first: dict = {}
    out = []
    for k, s in enumerate(shapes):
        if isinstance(s, Rect):
            key: tuple = ("rect", s.lo, s.hi)
        elif isinstance(s, Circle):
            key = ("circle", s.center, s.radius)
        else:
            key = ("polygon", tuple(s.pts))  # type: ignore[attr-defined]
        out.append(first.setdefault(key, k))
    return out


class Environment:
    """Bounds ``[xmin, ymin, xmax, ymax]``, obstacle shapes, the robot radius and its safety
    margin (workspace units): ``radius`` is the clearance every segment keeps, robot radius +
    safety margin. (The core's also takes a preferred clearance the fitness rewards: not the
    paper's.)"""

    def __init__(
        self,
        bounds: Sequence[float],
        obstacles: List[Shape],
        radius: float,
        safety_margin: float = 0.0,
    ) -> None:
        if not (math.isfinite(safety_margin) and safety_margin >= 0.0):
            raise ValueError(f"safety_margin: must be finite and >= 0, got {safety_margin}")
        self.bounds = tuple(float(v) for v in bounds)
        x0, y0, x1, y1 = self.bounds
        if not all(math.isfinite(v) for v in self.bounds):
            raise ValueError(f"bounds: must be finite, got {list(self.bounds)}")
        if not (x1 > x0 and y1 > y0):
            raise ValueError(f"bounds: need xmax > xmin and ymax > ymin, got {list(self.bounds)}")
        if not (math.isfinite(radius) and radius >= 0.0):
            raise ValueError(f"robot_radius: must be finite and >= 0, got {radius}")
        w = x1 - x0
        h = y1 - y0
        self.robot_radius = float(radius)
        self.safety_margin = float(safety_margin)
        radius = self.robot_radius + self.safety_margin
        if 2.0 * self.robot_radius >= min(w, h):
            raise ValueError(
                f"robot_radius: {self.robot_radius} does not fit in the bounds {list(self.bounds)}"
            )
        self.obstacles = obstacles
        self.radius = radius
        self.diag = math.sqrt(w * w + h * h)
        self.tol = TOL_REL * self.diag
        if not (math.isfinite(self.diag) and self.tol > 0.0):
            raise ValueError(
                f"bounds: {list(self.bounds)} span too much for floating point"
                f" (diagonal {self.diag!r}, tolerance {self.tol!r})"
            )
        for k, s in enumerate(obstacles):
            problem = tolerance_problem(s, self.tol)
            if problem is not None:
                raise ValueError(f"obstacles[{k}]: {problem}")
        #: For each obstacle, the first one identical to it: repeats block exactly what their original
        #: does, so the loops below skip them (``active``) and they have no corners of their own.
        self.original = originals(obstacles)
        self.active = [k for k in range(len(obstacles)) if self.original[k] == k]
        self.boxes = [s.aabb() for s in obstacles]
        pad = self.radius + self.tol
        self.fat_boxes = [
            ((lo[0] - pad, lo[1] - pad), (hi[0] + pad, hi[1] + pad)) for lo, hi in self.boxes
        ]
        # A disc's corners on its clearance boundary (gaps exactly 2r wide stay open), a point's
        # pushed out (an exact corner would sit on a double corner): Rust's corner_offset.
        e = self.radius if self.radius > 0.0 else MARGIN_REL * self.diag
        free_corners = [
            [c for c in s.expanded_corners(e, radius > 0.0) if self.point_free(c.p)]
            if self.original[k] == k
            else []
            for k, s in enumerate(obstacles)
        ]
        #: Every obstacle's free expanded corners, obstacle by obstacle: the nodes of the blob detours
        #: and of the global roadmap.
        self.corners = [c for cs in free_corners for c in cs]
        #: A segment's end may sit this far off a corner edge's line in the tangent rule (2 x margin).
        self.corner_slack = 2.0 * MARGIN_REL * self.diag
        self.corner_start = [0]
        for cs in free_corners:
            self.corner_start.append(self.corner_start[-1] + len(cs))
        self.blobs = self.make_blobs()

    def overlapping(self, k: int, limit: int) -> List[int]:
        """The first ``limit`` (ascending) of the obstacles whose inflated boxes overlap obstacle k's
        (k included): a breadth-first blob of at most ``limit`` members needs no more of any ring."""
        lo, hi = self.fat_boxes[k]
        out = []
        for j in self.active:
            lb, h = self.fat_boxes[j]
            if lo[0] <= h[0] and lb[0] <= hi[0] and lo[1] <= h[1] and lb[1] <= hi[1]:
                out.append(j)
        return out[:limit]

    def make_blobs(self) -> List[List[int]]:
        """Each obstacle's blob: breadth first over overlapping boxes, at most BLOB_MAX members."""
        n = len(self.obstacles)
        rings = [self.overlapping(k, BLOB_MAX) if self.original[k] == k else [] for k in range(n)]
        blobs: List[List[int]] = []
        for k in range(n):
            if self.original[k] != k:
                blobs.append(blobs[self.original[k]])  # a repeat's blob is its original's
                continue
            order = [k]
            seen = {k}
            head = 0
            while head < len(order) and len(order) < BLOB_MAX:
                u = order[head]
                head += 1
                for v in rings[u]:
                    if v not in seen and len(order) < BLOB_MAX:
                        seen.add(v)
                        order.append(v)
            blobs.append(order)
        return blobs

    def radius_note(self) -> str:
        """'robot radius r', with ' + safety margin m' when there is one (for messages)."""
        if self.safety_margin > 0.0:
            return (
                f"robot radius {num(self.robot_radius)} + safety margin {num(self.safety_margin)}"
            )
        return f"robot radius {num(self.radius)}"

    def check_endpoint(self, p: Point, name: str) -> None:
        """Raise ValueError unless p is finite, in bounds and outside every obstacle."""
        if not (math.isfinite(p[0]) and math.isfinite(p[1])):
            raise ValueError(f"{name}: coordinates must be finite, got ({p[0]}, {p[1]})")
        if not self.in_bounds(p):
            raise ValueError(
                f"{name}: {point(p)} is outside the bounds [{', '.join(map(num, self.bounds))}]"
                f" (robot radius {num(self.robot_radius)})"
            )
        for k in range(len(self.obstacles)):
            if self.obstacle_blocks(k, p, p):
                raise ValueError(
                    f"{name}: {point(p)} lies inside obstacle {k} ({self.radius_note()})"
                )
        ks = self.union_contacts(p, p)
        if ks is not None:
            raise ValueError(
                f"{name}: {point(p)} lies inside the union of the touching obstacles {ks}"
                " (and the outside of the bounds, if fewer than two)"
            )

    def in_bounds(self, p: Point) -> bool:
        """True when p keeps the robot inside the bounds (up to the tolerance; the safety margin is
        kept from obstacles, not from the bounds)."""
        m = self.robot_radius - self.tol
        b = self.bounds
        return p[0] >= b[0] + m and p[0] <= b[2] - m and p[1] >= b[1] + m and p[1] <= b[3] - m

    def clamp(self, p: Point) -> Point:
        """Nearest point where the robot fits inside the bounds."""
        r = self.robot_radius
        b = self.bounds
        return (min(max(p[0], b[0] + r), b[2] - r), min(max(p[1], b[1] + r), b[3] - r))

    def obstacle_blocks(self, k: int, a: Point, b: Point) -> bool:
        """True when obstacle k blocks segment a->b (the exact test alone)."""
        return self.obstacles[k].blocks_segment(a, b, self.radius, self.tol)

    def obstacle_blocks_fast(self, k: int, a: Point, b: Point) -> bool:
        """obstacle_blocks behind a bounding-box test."""
        lo, hi = self.fat_boxes[k]
        return segment_hits_box(a, b, lo, hi) and self.obstacle_blocks(k, a, b)

    def point_robot(self) -> bool:
        """A point robot is tested against the union of the obstacles (:mod:`.contact`); a radius above
        the tolerance inflates touching obstacles into overlapping ones instead."""
        return self.radius <= self.tol

    def segment_free(self, a: Point, b: Point) -> bool:
        """Can the robot move along a->b: in bounds and never inside an obstacle or (point robot) inside
        the union of touching obstacles and the outside of the bounds?"""
        if not (self.in_bounds(a) and self.in_bounds(b)):
            return False
        if not self.point_robot():
            for k in self.active:
                lo, hi = self.fat_boxes[k]
                if segment_hits_box(a, b, lo, hi) and self.obstacle_blocks(k, a, b):
                    return False
            return True
        contacts = self.collect_contacts(a, b)
        return contacts is not None and not contact.union_covers(
            self.obstacles, self.bounds, contacts, a, b, self.tol
        )

    def collect_contacts(self, a: Point, b: Point) -> Optional[List[int]]:
        """Point robot: None when an obstacle blocks a->b on its own, else the obstacles within tol of it."""
        contacts = []
        for k in self.active:
            lo, hi = self.fat_boxes[k]
            if segment_hits_box(a, b, lo, hi):
                if self.obstacle_blocks(k, a, b):
                    return None
                if contact.near_segment(self.obstacles[k], a, b, self.tol):
                    contacts.append(k)
        return contacts

    def union_contacts(self, a: Point, b: Point) -> Optional[List[int]]:
        """Point robot, a->b in bounds and entering no obstacle alone: the touching obstacles whose union
        (with the outside of the bounds) covers a piece of it, or None when it is free."""
        if not self.point_robot() or not (self.in_bounds(a) and self.in_bounds(b)):
            return None
        contacts = self.collect_contacts(a, b)
        if contacts is not None and contact.union_covers(
            self.obstacles, self.bounds, contacts, a, b, self.tol
        ):
            return contacts
        return None

    def roadmap_complete(self) -> bool:
        """True when the global roadmap finds a path whenever the exact predicate allows one (up to
        the corners' push-out): a point robot among polygons. Around circles (a 16-gon) and rounded
        corners it closes slightly more than the predicate, so there its failure proves nothing."""
        return self.radius <= self.tol and not any(isinstance(o, Circle) for o in self.obstacles)

    def point_free(self, p: Point) -> bool:
        """True when the robot fits at p."""
        return self.segment_free(p, p)

    def blocking_obstacle(self, a: Point, b: Point) -> Optional[int]:
        """Among the obstacles blocking a->b, the one whose box is nearest a (ties: lowest index); when only
        a union of touching obstacles blocks it, the nearest of those."""
        best: Optional[Tuple[float, int]] = None
        for k in self.active:
            lo, hi = self.fat_boxes[k]
            if segment_hits_box(a, b, lo, hi) and self.obstacle_blocks(k, a, b):
                d = dist2_point_box(a, self.boxes[k][0], self.boxes[k][1])
                if best is None or d < best[0]:
                    best = (d, k)
        if best is None:
            # Blocked only by a union of touching obstacles: detour around the contact nearest a.
            for k in self.union_contacts(a, b) or []:
                d = dist2_point_box(a, self.boxes[k][0], self.boxes[k][1])
                if best is None or d < best[0]:
                    best = (d, k)
        return None if best is None else best[1]

    def nearest_obstacle(self, p: Point) -> Optional[int]:
        """The obstacle whose box is nearest p (ties: lowest index)."""
        best: Optional[Tuple[float, int]] = None
        for k, (lo, hi) in enumerate(self.boxes):
            d = dist2_point_box(p, lo, hi)
            if best is None or d < best[0]:
                best = (d, k)
        return None if best is None else best[1]

    def obstacle_corners(self, k: int) -> List[Corner]:
        """Obstacle k's free expanded corners (its detour vertices, with their edge directions)."""
        return self.corners[self.corner_start[k] : self.corner_start[k + 1]]

    def count_infeasible(self, path: Sequence[Point]) -> int:
        """Number of segments the robot cannot traverse (the feasibility term of Eq. 1)."""
        return sum(1 for i in range(len(path) - 1) if not self.segment_free(path[i], path[i + 1]))

    def clearance(self, path: Sequence[Point]) -> float:
        """Smallest distance between the robot's disc along the path and any obstacle (centre-line
        distance minus the robot radius, not the margin); inf without obstacles."""
        best = math.inf
        for i in range(len(path) - 1):
            for s in self.obstacles:
                best = min(best, s.distance_to_segment(path[i], path[i + 1]) - self.robot_radius)
        return best
