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
from .operators import MUTATION_STEP_REL
from .rng import TIMING, Stream

#: Waits tried by one ``time_path`` search at most (then: no schedule).
LEG_BUDGET = 20_000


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
    budget = [LEG_BUDGET]

    def go(i: int, t: float) -> bool:
        if i + 1 == len(path):
            return True
        key = (i, math.floor(t / wait_step))
        if key in failed:
            return False
        a, b = path[i], path[i + 1]
        span = dist(a, b) / speed
        for k in range(waits + 1):
            if budget[0] == 0:
                return False  # out of tests: no schedule
            budget[0] -= 1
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


MAX_REFINED_WAYPOINTS = 16
MIN_STEP_SCALE = 0.01


def refine(env, movers, path, arrive, depart, t0, speed, wait_step, max_wait, iterations, seed):
    """A local search on the arrival time (the twin of Rust's ``refine``): per try, one of the
    paper's moves on a copy (a waypoint moved by a uniform step scaled log-uniformly, a waypoint
    inserted near a leg's middle, or one dropped), kept when its schedule arrives earlier. Returns
    (path, arrive, depart)."""
    s = Stream(seed, 0, 0, TIMING)
    h = MUTATION_STEP_REL * env.diag
    best = (list(path), arrive, depart)
    for _ in range(iterations):
        cand = list(best[0])
        n = len(cand)
        kind = s.below(3)
        scale = MIN_STEP_SCALE ** s.uniform()
        dx, dy = s.range(-h, h) * scale, s.range(-h, h) * scale
        if kind == 0 and n > 2:
            i = 1 + s.below(n - 2)
            cand[i] = env.clamp((cand[i][0] + dx, cand[i][1] + dy))
        elif kind == 1 and n < MAX_REFINED_WAYPOINTS + 2:
            i = s.below(n - 1)
            a, b = cand[i], cand[i + 1]
            cand.insert(i + 1, env.clamp((0.5 * (a[0] + b[0]) + dx, 0.5 * (a[1] + b[1]) + dy)))
        elif kind == 2 and n > 2:
            del cand[1 + s.below(n - 2)]
        else:
            continue
        found = time_path(env, movers, cand, t0, speed, wait_step, max_wait)
        if found is not None and found[0][-1] < best[1][-1]:
            best = (cand, found[0], found[1])
    return best
