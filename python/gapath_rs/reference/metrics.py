"""Path metrics: the canonical path, length (Eq. 3-4), turning angle and smoothness (Eq. 5-6),
total and largest turn, travel time.

Twin: ``rust/src/metrics.rs``.

Every metric is reported on the *canonical* path (``canonical``): a duplicate waypoint or one on a
straight leg changes nothing the robot does, so it must change no figure either.
"""

from __future__ import annotations

import math
from typing import List, Sequence

from .geometry import Point, dist, dist_point_segment


def is_canonical(path: Sequence[Point], tol: float) -> bool:
    """True when no waypoint can be dropped without changing the path (beyond ``tol``): every leg
    longer than tol, no interior waypoint within tol of the segment joining its neighbours."""
    for i in range(len(path) - 1):
        if dist(path[i], path[i + 1]) <= tol:
            return False
    for i in range(len(path) - 2):
        if dist_point_segment(path[i + 1], path[i], path[i + 2]) <= tol:
            return False
    return True


def canonical(path: Sequence[Point], tol: float) -> List[Point]:
    """The path without the waypoints that change nothing: start and goal kept; left to right,
    every waypoint dropped that lies within ``tol`` of the one kept before it (a zero-length leg) or
    of the segment from the one kept before it to the next (on a straight leg)."""
    if not path:
        return []
    out = [path[0]]
    n = len(path)
    for i in range(1, n):
        p = path[i]
        if dist(out[-1], p) <= tol:
            if i < n - 1:
                continue
            if len(out) == 1:
                out.append(p)  # start and goal at one place: keep both ends
                return out
            out.pop()  # the goal takes the place of the waypoint at its place
        while len(out) >= 2 and dist_point_segment(out[-1], out[-2], p) <= tol:
            out.pop()
        out.append(p)
    return out


def path_length(path: Sequence[Point]) -> float:
    """Eq. 3: the sum of the segment lengths, left to right (workspace units)."""
    s = 0.0
    for i in range(len(path) - 1):
        s += dist(path[i], path[i + 1])
    return s


def turning_angle(a: Point, b: Point, c: Point) -> float:
    """Eq. 5 (corrected): the angle between a->b and b->c in radians, 0 when straight."""
    ux, uy = b[0] - a[0], b[1] - a[1]
    vx, vy = c[0] - b[0], c[1] - b[1]
    nu = math.sqrt(ux * ux + uy * uy)
    nv = math.sqrt(vx * vx + vy * vy)
    if nu == 0.0 or nv == 0.0:
        return 0.0
    cos = max(-1.0, min(1.0, (ux * vx + uy * vy) / (nu * nv)))
    return math.acos(cos)


def smoothness(path: Sequence[Point]) -> float:
    """Eq. 6: the mean turning angle over the interior waypoints (radians); 0 without any.
    Reported on the canonical path."""
    if len(path) < 3:
        return 0.0
    s = 0.0
    for i in range(len(path) - 2):
        s += turning_angle(path[i], path[i + 1], path[i + 2])
    return s / float(len(path) - 2)


def total_turning(path: Sequence[Point]) -> float:
    """The sum of the turning angles at the interior waypoints (radians). Unlike the mean, splitting a
    turn or adding waypoints never lowers it (the fitness's smoothness term)."""
    s = 0.0
    for i in range(len(path) - 2):
        s += turning_angle(path[i], path[i + 1], path[i + 2])
    return s


def max_turn(path: Sequence[Point]) -> float:
    """The largest turning angle at an interior waypoint (radians; 0 without any)."""
    m = 0.0
    for i in range(len(path) - 2):
        m = max(m, turning_angle(path[i], path[i + 1], path[i + 2]))
    return m


def travel_time(path: Sequence[Point], max_speed: float, max_turn_rate: float) -> float:
    """Seconds for a differential-drive robot that drives each leg at ``max_speed`` (units/s) and
    turns on the spot at each waypoint at ``max_turn_rate`` (rad/s); acceleration not modelled."""
    return path_length(path) / max_speed + total_turning(path) / max_turn_rate
