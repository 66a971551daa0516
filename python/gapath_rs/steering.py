"""Steering functions: the shortest path of a car with a minimum turning radius between two poses.

``dubins(start, goal, radius)`` drives forward only (Dubins 1957: the six words LSL, RSR, RSL, LSR,
RLR, LRL); ``reeds_shepp(start, goal, radius)`` may also reverse (Reeds & Shepp 1990: the 48 words
of their formulas 8.1-8.11). Poses are (x, y, heading) with the heading in radians,
counter-clockwise from +x; lengths in the poses' units. Closed forms in the compiled core (about a
microsecond a query); each path is checked by the tests to end at the goal pose, and its length
against OMPL's state spaces.

    >>> import math
    >>> from gapath_rs import steering
    >>> p = steering.reeds_shepp((0, 0, 0), (0, 2, math.pi), radius=1.0)
    >>> p.word, round(p.length, 6)
    ('L+', 3.141593)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence, Tuple

import numpy as np

from . import _core
from ._check import real
from .config import check_heading, positive_radius

Pose = Tuple[float, float, float]
KINDS = ("dubins", "reeds_shepp")


def _pose(p: Any, name: str) -> Pose:
    try:
        x, y, h = p
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected (x, y, heading), got {p!r:.60}") from None
    return (real(x, f"{name}[0]"), real(y, f"{name}[1]"), check_heading(h, f"{name}[2]"))


def _radius(r: Any) -> float:
    return positive_radius(r, "radius")


@dataclass(frozen=True)
class SteeringPath:
    """A steering path from ``start`` to ``goal``.

    kind: 'dubins' or 'reeds_shepp'. radius: the turning radius (units). segments: tuple of
    (turn, length): turn 'L' (left arc), 'S' (straight) or 'R' (right arc), length in units,
    negative where the car drives backward. length: the distance driven, forward and backward
    (units). word: the turns with each segment's gear, e.g. 'L+S+R+' ('LSR' for Dubins paths,
    which are all forward). gear_changes: how often the car switches between forward and
    reverse."""

    kind: str
    start: Pose
    goal: Pose
    radius: float
    segments: Tuple[Tuple[str, float], ...]
    length: float

    @property
    def word(self) -> str:
        moving = [(t, d) for t, d in self.segments if d != 0.0] or list(self.segments[:1])
        if self.kind == "dubins":
            return "".join(t for t, _ in moving)
        return "".join(t + ("-" if d < 0 else "+") for t, d in moving)

    @property
    def gear_changes(self) -> int:
        gears = [d < 0 for _, d in self.segments if d != 0.0]
        return sum(a != b for a, b in zip(gears, gears[1:]))

    def sample(self, step: float) -> np.ndarray:
        """Poses every ``step`` units along the path and at each segment's end: an (n, 4) array of
        x, y, heading (radians, in (-pi, pi]) and gear (+1 forward, -1 backward). Rows are
        distinct; the first is the start pose, the last exactly the goal pose."""
        step = real(step, "step")
        return _core.steer_sample(self.kind, self.start, self.goal, self.radius, step)


def _steer(kind: str, start: Sequence[float], goal: Sequence[float], radius: float) -> SteeringPath:
    a, b, r = _pose(start, "start"), _pose(goal, "goal"), _radius(radius)
    segments, length = _core.steer(kind, a, b, r)
    return SteeringPath(kind, a, b, r, tuple((str(t), float(d)) for t, d in segments), length)


def dubins(start: Sequence[float], goal: Sequence[float], radius: float) -> SteeringPath:
    """The shortest forward path from ``start`` to ``goal`` (x, y, heading in radians) of a car
    whose turning radius is at least ``radius`` (units): the shortest of the six Dubins words."""
    return _steer("dubins", start, goal, radius)


def reeds_shepp(start: Sequence[float], goal: Sequence[float], radius: float) -> SteeringPath:
    """The shortest path from ``start`` to ``goal`` of a car that may also reverse, turning radius
    at least ``radius`` (units): the shortest of the Reeds-Shepp words (length counts forward and
    backward driving alike)."""
    return _steer("reeds_shepp", start, goal, radius)


def lengths(kind: str, starts: Any, goals: Any, radius: float) -> np.ndarray:
    """The lengths of many queries (``starts`` and ``goals`` (n, 3) arrays of x, y, heading in
    radians) in one call, on all cores with the GIL released. ``kind``: 'dubins' or
    'reeds_shepp'."""
    if kind not in KINDS:
        raise ValueError(f"kind: expected one of {', '.join(KINDS)}, got {kind!r:.40}")
    s = np.ascontiguousarray(starts, dtype=np.float64)
    g = np.ascontiguousarray(goals, dtype=np.float64)
    for name, a in (("starts", s), ("goals", g)):
        if a.ndim != 2 or a.shape[1] != 3:
            raise ValueError(f"{name}: expected an array of shape (n, 3), got {a.shape}")
        if not np.isfinite(a).all():
            raise ValueError(f"{name}: every value must be finite")
        if (np.abs(a[:, 2]) > 2 * np.pi).any():
            raise ValueError(f"{name}: headings are in radians, at most a full turn")
    if s.shape != g.shape:
        raise ValueError(f"starts, goals: expected one shape, got {s.shape} and {g.shape}")
    return _core.steer_lengths(kind, s, g, _radius(radius))


__all__ = ["SteeringPath", "dubins", "reeds_shepp", "lengths", "KINDS"]
