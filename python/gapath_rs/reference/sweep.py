"""Swept collision tests against moving obstacles (what ``simulate`` checks between its steps).

Twin: ``rust/src/sweep.rs``.

Over one step the robot and an obstacle both move linearly, so in the obstacle's frame the robot
sweeps a segment, and its disc meets the obstacle iff that segment comes closer than the robot's
radius: the closed-form distances of ``geometry`` decide, with no sampling in time.
"""

from __future__ import annotations

from .geometry import Point, Shape


def swept_clearance(
    shape: Shape, velocity: Point, a: Point, b: Point, span: float, radius: float
) -> float:
    """Clearance (workspace units) of the robot's disc of ``radius`` moving from a to b during
    ``span`` seconds against ``shape`` (where the obstacle is when the step starts) moving at
    ``velocity`` (units per second): the distance from the shape to the relative segment
    a -> b - velocity * span, minus the radius. Negative when they overlap at some instant."""
    rel_b = (b[0] - velocity[0] * span, b[1] - velocity[1] * span)
    return shape.distance_to_segment(a, rel_b) - radius


def swept_blocks(
    shape: Shape, velocity: Point, a: Point, b: Point, span: float, radius: float, tol: float
) -> bool:
    """Does the disc come nearer than the segments' policy allows (nearer than radius - tol, or
    for a point robot deeper inside than tol, where the clearance is 0)?"""
    rel_b = (b[0] - velocity[0] * span, b[1] - velocity[1] * span)
    return shape.blocks_segment(a, rel_b, radius, tol)
