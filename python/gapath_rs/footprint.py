"""A robot's footprint: a convex polygon in the robot's own frame, checked exactly along a drivable
path's lines, arcs and turns on the spot (the compiled core; see ``rust/src/footprint.rs``)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping, Optional, Tuple

import numpy as np

from ._check import real as _real
from ._text import short_repr

#: The most vertices a footprint may have (the core places a copy on the stack).
MAX_VERTICES = 32


@dataclass(frozen=True)
class Footprint:
    """The robot's outline: a convex polygon in the robot's frame (workspace units), x forward,
    y to the left, the origin the point that follows the path (a car's rear axle, a
    differential-drive robot's wheel axis). Build one with ``Footprint.rect`` or
    ``Footprint.polygon``; 3 to 32 points in either orientation (kept counter-clockwise).

    With ``footprint=`` and ``min_turn_radius`` a plan's smoothed path is checked with the area
    the polygon sweeps along each line, arc and turn on the spot, exactly (closed forms, not
    sampled poses); touching an obstacle is allowed, entering it is not. The robot's disc
    (``robot_radius`` about the origin) is still what the path search keeps clear: at
    ``inscribed_radius`` it never refuses a pose the footprint allows; at ``half_width`` the
    search's paths keep the sides clear, which finds tight turns the footprint needs (it may then
    refuse a pose where the disc overhangs the footprint's back or front).
    """

    points: Tuple[Tuple[float, float], ...]

    def __post_init__(self) -> None:
        pts = _points(self.points)
        object.__setattr__(self, "points", pts)

    @classmethod
    def rect(cls, length: float, width: float, rear_axle_offset: float = 0.0) -> "Footprint":
        """A rectangle ``length`` long (along the heading) and ``width`` wide (units, > 0), its
        back edge ``rear_axle_offset`` behind the origin (units; 0: the origin on the back edge,
        length / 2: at the centre), centred across."""
        ln = _real(length, "footprint.length")
        w = _real(width, "footprint.width")
        off = _real(rear_axle_offset, "footprint.rear_axle_offset")
        for name, v in (("length", ln), ("width", w)):
            if v <= 0.0:
                raise ValueError(f"footprint.{name}: must be > 0, got {v}")
        h = w / 2.0
        return cls(((-off, -h), (ln - off, -h), (ln - off, h), (-off, h)))

    @classmethod
    def polygon(cls, points: Any) -> "Footprint":
        """A convex polygon of 3 to 32 (x, y) points in the robot's frame (units)."""
        return cls(_points(points))

    @classmethod
    def of(cls, value: Any, name: str = "footprint") -> Optional["Footprint"]:
        """``value`` as a Footprint: a Footprint, None, a sequence of points, or a mapping with
        ``points``, or with ``length``, ``width`` and optionally ``rear_axle_offset`` (a config
        file's form). Errors name ``name``."""
        if value is None or isinstance(value, Footprint):
            return value
        if isinstance(value, Mapping):
            keys = set(value)
            if keys == {"points"}:
                return cls.polygon(value["points"])
            if {"length", "width"} <= keys <= {"length", "width", "rear_axle_offset"}:
                return cls.rect(value["length"], value["width"], value.get("rear_axle_offset", 0.0))
            raise ValueError(
                f"{name}: a mapping needs 'points', or 'length' and 'width' (and optionally"
                f" 'rear_axle_offset'), got keys {sorted(map(str, keys))}"
            )
        if isinstance(value, (str, bytes)):
            raise TypeError(f"{name}: expected a Footprint, points or a mapping, got str")
        return cls.polygon(value)

    @property
    def inscribed_radius(self) -> float:
        """The largest disc about the origin inside the footprint (units; 0 when the origin is
        not inside it)."""
        pts = np.asarray(self.points)
        best = math.inf
        for a, b in zip(pts, np.roll(pts, -1, axis=0)):
            d = b - a
            # Counter-clockwise: the origin is inside when it is left of every edge.
            side = (d[0] * (0.0 - a[1]) - d[1] * (0.0 - a[0])) / math.hypot(d[0], d[1])
            best = min(best, side)
        return max(best, 0.0)

    @property
    def half_width(self) -> float:
        """The footprint's farthest reach to either side of the path (units): as the disc's
        radius, it keeps the search's paths where the sides fit (see ``Footprint``)."""
        return max(abs(y) for _, y in self.points)

    @property
    def reach(self) -> float:
        """The farthest point of the footprint from the origin (units): its swing radius."""
        return max(math.hypot(x, y) for x, y in self.points)

    def at(self, x: float, y: float, heading: float) -> np.ndarray:
        """The footprint placed at pose (x, y, heading radians): a float64 (n, 2) array."""
        c, s = math.cos(heading), math.sin(heading)
        p = np.asarray(self.points, dtype=np.float64)
        return np.column_stack((x + c * p[:, 0] - s * p[:, 1], y + s * p[:, 0] + c * p[:, 1]))

    def to_dict(self) -> dict:
        return {"points": [list(p) for p in self.points]}


def _points(value: Any) -> Tuple[Tuple[float, float], ...]:
    """Checked footprint points, counter-clockwise (errors name 'footprint')."""
    try:
        rows = list(value)
    except TypeError:
        raise TypeError(
            f"footprint: expected a sequence of (x, y) points, got {type(value).__name__}"
        ) from None
    if not 3 <= len(rows) <= MAX_VERTICES:
        raise ValueError(f"footprint: needs 3 to {MAX_VERTICES} points, got {len(rows)}")
    pts = []
    for i, r in enumerate(rows):
        try:
            x, y = r
        except (TypeError, ValueError):
            raise ValueError(
                f"footprint[{i}]: expected an (x, y) pair, got {short_repr(r)}"
            ) from None
        pts.append((_real(x, f"footprint[{i}].x"), _real(y, f"footprint[{i}].y")))
    n = len(pts)
    area2 = sum(pts[i][0] * pts[(i + 1) % n][1] - pts[(i + 1) % n][0] * pts[i][1] for i in range(n))
    scale = max(max(abs(x), abs(y)) for x, y in pts)
    flat = 1e-12 * scale * scale
    if abs(area2) <= flat:
        raise ValueError("footprint: has no area (its points are collinear)")
    sign = 1.0 if area2 > 0.0 else -1.0
    for i in range(n):
        (ax, ay), (bx, by), (cx, cy) = pts[i - 1], pts[i], pts[(i + 1) % n]
        if sign * ((bx - ax) * (cy - by) - (by - ay) * (cx - bx)) < -flat:
            raise ValueError(f"footprint: must be convex; it turns the other way at point {i}")
    if sign < 0.0:
        pts.reverse()
    return tuple(pts)


__all__ = ["Footprint", "MAX_VERTICES"]
