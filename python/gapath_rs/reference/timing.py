"""Timed paths among moving obstacles: the earliest arrival along a geometric path at top speed
with waits at the waypoints, every leg and wait checked exactly against the obstacles' motion.

Twin: ``rust/src/timing.rs`` (the search: depth first over the waypoints, waits 0, step, 2 step,
... in order, failed (waypoint, arrival in steps) states not tried again).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import List, Optional, Sequence, Set, Tuple

from .environment import Environment
from .geometry import Point, dist


@dataclass(frozen=True)
class Mover:
    """An obstacle's shape at time 0, its velocity and its presence window [appears, disappears)."""

    shape: object
    velocity: Point
    appears: float = -math.inf
    disappears: float = math.inf

    def clearance(self, a: Point, b: Point, t: float, span: float, radius: float) -> float:
        if t + span < self.appears or t >= self.disappears:
            return math.inf
        vx, vy = self.velocity
        ra = (a[0] - vx * t, a[1] - vy * t)
        rb = (b[0] - vx * (t + span), b[1] - vy * (t + span))
        return self.shape.distance_to_segment(ra, rb) - radius


def leg_free(env: Environment, movers: Sequence[Mover], a, b, t: float, span: float) -> bool:
    return all(m.clearance(a, b, t, span, env.radius) >= -env.tol for m in movers)


def time_path(
    env: Environment,
    movers: Sequence[Mover],
    path: Sequence[Point],
    t0: float,
    speed: float,
    wait_step: float,
    max_wait: float,
) -> Optional[Tuple[List[float], List[float]]]:
    """(arrival times, departure times) per waypoint of the earliest schedule, or None."""
    if any(not env.segment_free(path[i], path[i + 1]) for i in range(len(path) - 1)):
        return None
    waits = int(math.floor(max_wait / wait_step))
    failed: Set[Tuple[int, int]] = set()
    arrive = [t0]
    depart: List[float] = []

    def go(i: int, t: float) -> bool:
        if i + 1 == len(path):
            return True
        key = (i, math.floor(t / wait_step))
        if key in failed:
            return False
        a, b = path[i], path[i + 1]
        span = dist(a, b) / speed
        for k in range(waits + 1):
            w = float(k) * wait_step
            if not leg_free(env, movers, a, a, t, w):
                break
            leave = t + w
            if leg_free(env, movers, a, b, leave, span):
                depart.append(leave)
                arrive.append(leave + span)
                if go(i + 1, leave + span):
                    return True
                depart.pop()
                arrive.pop()
        failed.add(key)
        return False

    if not go(0, t0):
        return None
    depart.append(arrive[-1])
    return arrive, depart
