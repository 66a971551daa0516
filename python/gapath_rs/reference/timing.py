"""Timed paths among moving obstacles: the earliest arrival along a geometric path at top speed
with waits at the waypoints, every leg and wait checked exactly against the obstacles' motion.

Twin: ``rust/src/timing.rs`` (the search: depth first over the waypoints, waits 0, step, 2 step,
... in order, failed (waypoint, arrival in steps) states not tried again).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import List, Optional, Sequence, Set, Tuple

from . import contact
from .environment import Environment
from .geometry import Point, Shape, dist
from .operators import MUTATION_STEP_REL
from .rng import TIMING, Stream
from .roadmap import roadmap_path

#: Waits tried by one ``time_path`` search at most (then: no schedule).
LEG_BUDGET = 20_000


@dataclass(frozen=True)
class Mover:
    """An obstacle's shape at time 0, its velocity and its presence window [appears, disappears)."""

    shape: Shape
    velocity: Point
    appears: float = -math.inf
    disappears: float = math.inf

    def blocks(self, a: Point, b: Point, t: float, span: float, radius: float, tol: float) -> bool:
        """Does the disc moving a -> b over [t, t + span] come too near (the static segments'
        policy), in the obstacle's frame? Boxes apart by the clearance needed decide first."""
        if t + span < self.appears or t >= self.disappears:
            return False
        a, b, t, span = self.window_part(a, b, t, span)
        ra, rb = self.frame(a, b, t, span)
        lo, hi = self.shape.aabb()
        dx = max(max(lo[0] - max(ra[0], rb[0]), min(ra[0], rb[0]) - hi[0]), 0.0)
        dy = max(max(lo[1] - max(ra[1], rb[1]), min(ra[1], rb[1]) - hi[1]), 0.0)
        if radius > tol:
            need = radius - tol
            if dx >= need or dy >= need or dx * dx + dy * dy >= need * need:
                return False
        elif dx > 0.0 or dy > 0.0:
            return False
        return self.shape.blocks_segment(ra, rb, radius, tol)

    def window_part(
        self, a: Point, b: Point, t: float, span: float
    ) -> Tuple[Point, Point, float, float]:
        """The part of the leg inside the window's closure (a leg inside it: as it is)."""
        lo, hi = max(t, self.appears), min(t + span, self.disappears)
        if lo <= t and hi >= t + span:
            return a, b, t, span

        def at(tau: float) -> Point:
            if span > 0.0:
                f = (tau - t) / span
                return (a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f)
            return a

        return at(lo), at(hi), lo, hi - lo

    def frame(self, a: Point, b: Point, t: float, span: float) -> Tuple[Point, Point]:
        """The robot's segment a -> b over [t, t + span] in this obstacle's frame."""
        vx, vy = self.velocity
        return (a[0] - vx * t, a[1] - vy * t), (b[0] - vx * (t + span), b[1] - vy * (t + span))

    def present(self, t: float) -> bool:
        return self.appears <= t < self.disappears

    def at(self, t: float):
        """The shape where the obstacle is at time t."""
        return self.shape.translated(self.velocity[0] * t, self.velocity[1] * t)


def leg_free(env: Environment, movers: Sequence[Mover], a, b, t: float, span: float) -> bool:
    """Each mover alone, then (a point robot) the union of what the leg touches (``union_blocks``)."""
    if any(m.blocks(a, b, t, span, env.radius, env.tol) for m in movers):
        return False
    return not (env.point_robot() and union_blocks(env, movers, a, b, t, span))


def union_blocks(env: Environment, movers: Sequence[Mover], a, b, t: float, span: float) -> bool:
    """Point robot: does a -> b over [t, t + span] pass, at some instant, through the interior of the
    union of the movers within tol of it (each in its frame), the static obstacles and the outside
    of the bounds? Without a mover touching the leg the static test has decided already."""
    touching = []
    instants: List[float] = []
    for m in movers:
        if t + span < m.appears or t >= m.disappears:
            continue
        ra, rb = m.frame(a, b, t, span)
        if contact.near_segment(m.shape, ra, rb, env.tol):
            touching.append((m, ra, rb))
            if span > 0.0:
                instants.extend((edge - t) / span for edge in (m.appears, m.disappears))
    if not touching:
        return False
    statics = env.collect_contacts(a, b)
    if statics is None:
        return True  # a static obstacle blocks it alone (callers test that first)
    framed = [(env.obstacles[k], a, b) for k in statics] + [
        (m.shape, ra, rb) for m, ra, rb in touching
    ]
    ns = len(statics)

    def present(i: int, tau: float) -> bool:
        return i < ns or touching[i - ns][0].present(t + tau * span)

    return contact.covers_in_frames(framed, present, env.bounds, a, b, instants, env.tol)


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
    return schedule(env, movers, path, t0, speed, wait_step, max_wait)


def schedule(env, movers, path, t0, speed, wait_step, max_wait):
    """The search of ``time_path`` along a path whose legs are free of the static obstacles (the
    caller knows): (arrive, depart) or None."""
    waits = int(math.floor(max_wait / wait_step))
    failed: Set[Tuple[int, int]] = set()
    arrive = [t0]
    depart: List[float] = []
    budget = [max(LEG_BUDGET, 4 * (len(path) - 1))]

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


#: Tries of ``refine`` on the best path of a plan in time (method ours).
POLISH_TRIES = 200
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


@dataclass(frozen=True)
class Traffic:
    """Planning in time: the movers, the start's time t0 (s) and the pace (speed in units/s,
    waits up to max_wait in steps of wait_step, s)."""

    movers: Tuple[Mover, ...]
    t0: float
    speed: float
    wait_step: float
    max_wait: float

    def arrival_length(self, env, path, length: float) -> Tuple[float, bool]:
        """(distance equivalent of the earliest arrival, False), or (length, True) untimed; the
        path is statically free (the fitness counted its infeasible segments first)."""
        found = schedule(env, self.movers, path, self.t0, self.speed, self.wait_step, self.max_wait)
        if found is None:
            return length, True
        return (found[0][-1] - self.t0) * self.speed, False


#: Snapshots a plan in time seeds its routes from: every STEP s up to HORIZON s ahead.
SNAPSHOT_STEP = 0.5
SNAPSHOT_HORIZON = 8.0


def snapshot_routes(env, movers, pos, goal, t, step, horizon) -> List[List[Point]]:
    """The roadmap's routes pos -> goal around the static obstacles, then around each snapshot of
    the movers at t + k step (k = 0 .. floor(horizon / step)) that covers neither end and blocks
    the static route; distinct."""
    out: List[List[Point]] = []

    def add(e: Environment) -> None:
        if not (e.point_free(pos) and e.point_free(goal)):
            return
        corners = roadmap_path(e, pos, goal)
        if corners is not None:
            route = [pos, *corners, goal]
            if route not in out:
                out.append(route)

    add(env)
    base = out[0] if out else None
    for k in range(int(math.floor(horizon / step)) + 1):
        tk = t + float(k) * step
        # Movers leaving the static shortest route free cannot give a shorter one.
        if base is not None and all(
            leg_free(env, movers, base[i], base[i + 1], tk, 0.0) for i in range(len(base) - 1)
        ):
            continue
        shapes = list(env.obstacles) + [m.at(tk) for m in movers if m.present(tk)]
        try:
            snap = Environment(
                env.bounds, shapes, env.robot_radius, env.safety_margin, env.preferred_clearance
            )
        except ValueError:
            continue
        add(snap)
    return out


def earliest(env, movers, routes, t, speed, wait_step, max_wait):
    """(route, arrive, depart) of the earliest-arriving route (ties: the first), or None."""
    best = None
    for route in routes:
        found = time_path(env, movers, route, t, speed, wait_step, max_wait)
        if found is not None and (best is None or found[0][-1] < best[1][-1]):
            best = (route, found[0], found[1])
    return best


def replan(env, movers, pos, goal, t, speed, wait_step, max_wait, step, horizon, extra):
    """(routes timed, the earliest schedule among the snapshot routes and the extra ones)."""
    routes = snapshot_routes(env, movers, pos, goal, t, step, horizon)
    for r in extra:
        if r not in routes:
            routes.append(r)
    return len(routes), earliest(env, movers, routes, t, speed, wait_step, max_wait)
