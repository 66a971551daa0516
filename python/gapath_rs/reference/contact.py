"""Contacts and tangent cones: the point robot against the *union* of the obstacles.

Twin: ``rust/src/contact.rs``.

Each obstacle alone is tested by :mod:`.geometry`: blocked when some point of the segment lies deeper
than ``tol`` inside it. That lets a segment run along the common edge of two touching obstacles (or
along the bounds under an obstacle flush with them), touching each only on its boundary though it runs
through the interior of their union. So, for a point robot, a segment that enters no obstacle is also
cut at every parameter where an obstacle within ``tol`` of it (a *contact*) changes which of its edges
are within ``tol``; on each piece the set of directions leading into the contacts (their tangent cones,
with the outside of the bounds as four more half-planes) is constant, and the piece is blocked when
those cones cover every direction around its midpoint. A gap narrower than the tolerance therefore
counts as closed; a pinch point (two obstacles meeting at a corner) stays open, as the union's boundary.
With a robot radius above ``tol`` no such test is needed: inflated obstacles that touch overlap.
"""

from __future__ import annotations

import functools
import math
from typing import List, Sequence, Tuple

from .geometry import (
    Circle,
    Convex,
    Point,
    Rect,
    Shape,
    Simple,
    dist,
    dist_point_segment,
    dist_segment_segment,
    orient,
    point_in_polygon,
)

#: Consecutive cone boundary rays closer than this (radians, on unit rays) leave no gap between them.
GAP_EPS = 1e-9

#: A cone is a tuple of outward normals n: the directions d with n.d <= 0 for all of them (none: the plane).
Cone = Tuple[Point, ...]


def _angle_order(u: Point, v: Point) -> int:
    """Orders directions by angle in [0, 2 pi) without trigonometry (exact, as in Rust)."""
    hu = 0 if (u[1] > 0.0 or (u[1] == 0.0 and u[0] > 0.0)) else 1
    hv = 0 if (v[1] > 0.0 or (v[1] == 0.0 and v[0] > 0.0)) else 1
    if hu != hv:
        return -1 if hu < hv else 1
    cross = u[0] * v[1] - u[1] * v[0]
    return -1 if cross > 0.0 else (1 if cross < 0.0 else 0)


def _contains(cones: Sequence[Cone], w: Point) -> bool:
    return any(all(n[0] * w[0] + n[1] * w[1] <= 0.0 for n in c) for c in cones)


def cover_all(cones: Sequence[Cone]) -> bool:
    """True when the cones cover every direction (the point is inside the union)."""
    if not cones:
        return False
    if any(len(c) == 0 for c in cones):
        return True
    # A gap is an open arc between two consecutive boundary rays: test one direction inside each.
    rays: List[Point] = []
    for c in cones:
        for n in c:
            rays.append((-n[1], n[0]))
            rays.append((n[1], -n[0]))
    rays.sort(key=functools.cmp_to_key(_angle_order))
    for k in range(len(rays)):
        u = rays[k]
        v = rays[(k + 1) % len(rays)]
        cross = u[0] * v[1] - u[1] * v[0]
        dot = u[0] * v[0] + u[1] * v[1]
        # Every arc spans at most half a turn: each normal gives two opposite rays.
        if cross > GAP_EPS:
            w = (u[0] + v[0], u[1] + v[1])
        elif dot < 0.0:
            w = (-u[1], u[0])
        else:
            continue
        if not _contains(cones, w):
            return False
    return True


def frame_halfplanes(bounds: Sequence[float]) -> List[Tuple[Point, float]]:
    """The outside of the bounds as four closed half-planes n.x <= off (left, right, bottom, top)."""
    return [
        ((1.0, 0.0), bounds[0]),
        ((-1.0, 0.0), -bounds[2]),
        ((0.0, 1.0), bounds[1]),
        ((0.0, -1.0), -bounds[3]),
    ]


def _f(n: Point, off: float, p: Point) -> float:
    return n[0] * p[0] + n[1] * p[1] - off


def halfplane_events(fa: float, fb: float, tol: float, ts: List[float]) -> None:
    """Appends the parameters in (0, 1) where f(t) = fa + t (fb - fa) equals -tol and +tol."""
    if fa != fb:
        for level in (-tol, tol):
            t = (level - fa) / (fb - fa)
            if 0.0 < t < 1.0:
                ts.append(t)


def disc_events(a: Point, b: Point, c: Point, rad: float, ts: List[float]) -> None:
    """Appends the parameters in (0, 1) where a->b crosses the circle of radius ``rad`` about c."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    ex, ey = a[0] - c[0], a[1] - c[1]
    qa = dx * dx + dy * dy
    qb = dx * ex + dy * ey
    qc = ex * ex + ey * ey - rad * rad
    disc = qb * qb - qa * qc
    if qa > 0.0 and disc > 0.0:
        s = math.sqrt(disc)
        for t in ((-qb - s) / qa, (-qb + s) / qa):
            if 0.0 < t < 1.0:
                ts.append(t)


def edge_normal(p: Point, q: Point) -> Point:
    """Outward unit normal of the edge p->q of a counter-clockwise polygon."""
    le = dist(p, q)
    return ((q[1] - p[1]) / le, -(q[0] - p[0]) / le)


def _halfplanes_of(shape: Shape):
    if isinstance(shape, Rect):
        return Rect.NORMALS, shape.offsets
    assert isinstance(shape, Convex)
    return shape.normals, shape.offsets


def near_halfplanes(a: Point, b: Point, normals, offsets, tol: float) -> bool:
    """Is some point of a->b within tol of the half-planes' intersection (mitred offset)?"""
    lo = 0.0
    hi = 1.0
    for n, off in zip(normals, offsets):
        fa = n[0] * a[0] + n[1] * a[1] - off - tol
        fb = n[0] * b[0] + n[1] * b[1] - off - tol
        if fa <= 0.0 and fb <= 0.0:
            continue
        if fa > 0.0 and fb > 0.0:
            return False
        t = fa / (fa - fb)
        if fa > 0.0:
            lo = max(lo, t)
        else:
            hi = min(hi, t)
        if lo > hi:
            return False
    return True


def near_segment(shape: Shape, a: Point, b: Point, tol: float) -> bool:
    """Does a->b come within tol of the shape (a contact, for the union test)?"""
    if isinstance(shape, Circle):
        return dist_point_segment(shape.center, a, b) <= shape.radius + tol
    if isinstance(shape, Simple):
        return shape.distance_to_segment(a, b) <= tol
    normals, offsets = _halfplanes_of(shape)
    return near_halfplanes(a, b, normals, offsets, tol)


def contact_events(shape: Shape, a: Point, b: Point, tol: float, ts: List[float]) -> None:
    """Appends the parameters in (0, 1) of a->b where the set of the shape's edges (or vertices)
    within tol changes: between two of them its tangent cones stay the same."""
    if isinstance(shape, Circle):
        disc_events(a, b, shape.center, shape.radius + tol, ts)
    elif isinstance(shape, Simple):
        pts = shape.pts
        j = len(pts) - 1
        for i in range(len(pts)):
            p, q = pts[j], pts[i]
            j = i
            if dist_segment_segment(a, b, p, q) <= tol:
                le = dist(p, q)
                halfplane_events(orient(p, q, a) / le, orient(p, q, b) / le, tol, ts)
            if dist_point_segment(q, a, b) <= tol:
                disc_events(a, b, q, tol, ts)
    else:
        normals, offsets = _halfplanes_of(shape)
        for n, off in zip(normals, offsets):
            halfplane_events(_f(n, off, a), _f(n, off, b), tol, ts)


def tangent_cones(shape: Shape, p: Point, tol: float, cones: List[Cone]) -> None:
    """Appends the shape's tangent cones at p (the directions leading into it) when p lies within tol
    of it: the intersection of its edges' half-planes within tol for convex shapes, the tangent
    half-plane for a circle; for a simple polygon, a wedge at each convex vertex within tol, two
    half-planes at a reflex one, a half-plane at each other edge within tol."""
    if isinstance(shape, Circle):
        c = shape.center
        d = dist(p, c)
        if d <= shape.radius + tol:
            cones.append((((p[0] - c[0]) / d, (p[1] - c[1]) / d),) if d > 0.0 else ())
    elif isinstance(shape, Simple):
        pts = shape.pts
        n = len(pts)
        before = len(cones)
        for i in range(n):
            u, v, w = pts[(i + n - 1) % n], pts[i], pts[(i + 1) % n]
            n_in, n_out = edge_normal(u, v), edge_normal(v, w)
            if dist(p, v) <= tol:
                if orient(u, v, w) > 0.0:
                    cones.append((n_in, n_out))
                else:
                    cones.append((n_in,))
                    cones.append((n_out,))
            elif dist(p, w) > tol and dist_point_segment(p, v, w) <= tol:
                cones.append((n_out,))
        if len(cones) == before and point_in_polygon(p, pts):
            cones.append(())  # deep inside: every direction
    else:
        normals, offsets = _halfplanes_of(shape)
        active = []
        for n, off in zip(normals, offsets):
            f = _f(n, off, p)
            if f > tol:
                return  # farther than tol from this edge's half-plane: not a contact at p
            if f >= -tol:
                active.append(n)
        cones.append(tuple(active))


def union_covers(
    shapes: Sequence[Shape],
    bounds: Sequence[float],
    contacts: Sequence[int],
    a: Point,
    b: Point,
    tol: float,
) -> bool:
    """Does a piece of a->b (or the point a, when a == b) lie inside the union of the contact obstacles
    and the outside of the bounds? Assumes no single obstacle is entered deeper than tol. The contact
    events of every contact and of the bounds cut the segment into pieces of constant contact
    edges; a piece is blocked when the tangent cones at its midpoint cover every direction. (The
    core's test also takes moving contacts, each in its own frame; the paper's obstacles stand
    still.)"""
    frame = frame_halfplanes(bounds)
    near_frame = sum(1 for n, off in frame if min(_f(n, off, a), _f(n, off, b)) <= tol)
    if len(contacts) + near_frame < 2:
        return False  # one convex or simple obstacle alone is decided by its own test
    ts = [0.0, 1.0]
    if a != b:
        for k in contacts:
            contact_events(shapes[k], a, b, tol, ts)
        for n, off in frame:
            halfplane_events(_f(n, off, a), _f(n, off, b), tol, ts)
        ts.sort()
    for t0, t1 in zip(ts, ts[1:]):
        if t1 <= t0:
            continue
        tm = 0.0 if a == b else 0.5 * (t0 + t1)
        m = (a[0] + tm * (b[0] - a[0]), a[1] + tm * (b[1] - a[1]))
        cones: List[Cone] = []
        for k in contacts:
            tangent_cones(shapes[k], m, tol, cones)
        cones.extend((n,) for n, off in frame if -tol <= _f(n, off, m) <= tol)
        if cover_all(cones):
            return True
        if a == b:
            break
    return False
