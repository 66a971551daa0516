"""The hypervolume indicator of a set of objective vectors (all minimised), in 1 to 3 dimensions,
exact: the volume dominated by the set and bounded by a reference point.

Twin: ``rust/src/hypervolume.rs`` (the same terms added in the same order).
"""

from __future__ import annotations

from typing import List, Sequence

Vector = Sequence[float]


def hypervolume(points: Sequence[Vector], reference: Sequence[float]) -> float:
    """The volume that some point dominates and that dominates ``reference`` (each point's first
    ``len(reference)`` coordinates; points not strictly below it everywhere add nothing)."""
    d = len(reference)
    if not 1 <= d <= 3:
        raise ValueError("hypervolume: 1 to 3 objectives")
    inside = [list(p) + [0.0] * (3 - len(p)) for p in points]
    inside = [p for p in inside if all(p[m] < reference[m] for m in range(d))]
    if d == 1:
        return max((reference[0] - p[0] for p in inside), default=0.0)
    if d == 2:
        return area(inside, reference[0], reference[1])
    return volume(inside, reference)


def _sorted_by_axis(points: List[List[float]], first: int) -> List[List[float]]:
    return sorted(points, key=lambda p: (p[first], p[0], p[1], p[2]))


def area(points: List[List[float]], rx: float, ry: float) -> float:
    """The area dominated by the points (coordinates 0 and 1) up to (rx, ry): a staircase."""
    total = 0.0
    floor = ry
    for p in _sorted_by_axis(points, 0):
        if p[1] < floor:
            total += (rx - p[0]) * (floor - p[1])
            floor = p[1]
    return total


def volume(points: List[List[float]], reference: Sequence[float]) -> float:
    """Three dimensions: slabs between successive third coordinates, each the area of the points
    at or below it times its height."""
    pts = _sorted_by_axis(points, 2)
    total = 0.0
    for k in range(len(pts)):
        top = pts[k + 1][2] if k + 1 < len(pts) else reference[2]
        height = top - pts[k][2]
        if height > 0.0:
            total += area(pts[: k + 1], reference[0], reference[1]) * height
    return total
