"""Path metrics: length (Eq. 3-4), turning angle and smoothness (Eq. 5-6).

Twin: ``rust/src/metrics.rs``.
"""

from __future__ import annotations

import math
from typing import Sequence

from .geometry import Point, dist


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
    """Eq. 6: the mean turning angle over the interior waypoints (radians); 0 without any."""
    if len(path) < 3:
        return 0.0
    s = 0.0
    for i in range(len(path) - 2):
        s += turning_angle(path[i], path[i + 1], path[i + 2])
    return s / float(len(path) - 2)
