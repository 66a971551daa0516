"""Drivable paths: a polyline turned into straight lines and circular arcs of radius at least R,
tangent-continuous (G1), every piece checked exactly against the obstacles.

Twin: ``rust/src/smoothing.rs`` (whose module documentation gives the method: fillets shared left
to right, corners pushed outward along their bisector where a fillet does not fit or is blocked,
the rest kept sharp as turns on the spot; CS / SC connections for start and goal headings).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import List, Optional, Sequence, Tuple, Union

from .arc import Arc, heading, rem_euclid
from .environment import MARGIN_REL, Environment
from .geometry import Point, dist
from .metrics import canonical, turning_angle

PUSHES = (1.0, 2.0, 4.0)
#: Waypoints after the start (before the goal) a heading's connection may aim for.
HEADING_REACH = 3
MAX_TURN = math.pi - 1e-9


@dataclass(frozen=True)
class Line:
    a: Point
    b: Point

    def length(self) -> float:
        return dist(self.a, self.b)


Piece = Union[Line, Arc]


def piece_length(p: Piece) -> float:
    return p.length()


@dataclass
class Smooth:
    """The fields of Rust's ``Smooth``: pieces, the polyline followed, the corners kept sharp
    (indices into ``path``), corners pushed, runs merged, feasibility and which heading failed (1
    start, 2 goal)."""

    pieces: List[Piece]
    path: List[Point]
    spot_turns: List[int] = field(default_factory=list)
    pushed: int = 0
    merged: int = 0
    feasible: bool = True
    heading_failed: int = 0

    def length(self) -> float:
        s = 0.0
        for p in self.pieces:
            s += p.length()
        return s

    def max_curvature(self) -> float:
        if self.spot_turns or self.heading_failed:
            return math.inf
        k = 0.0
        for p in self.pieces:
            if isinstance(p, Arc):
                k = max(k, 1.0 / p.radius)
        return k

    def clearance(self, env: Environment) -> float:
        best = math.inf
        for p in self.pieces:
            for s in env.obstacles:
                d = (
                    s.distance_to_segment(p.a, p.b)
                    if isinstance(p, Line)
                    else p.distance_to_shape(s)
                )
                best = min(best, d - env.robot_radius)
        return best


def fillet(env: Environment, path: Sequence[Point], i: int, r: float, used: float):
    """The fillet (arc, length taken from each leg) of radius r at corner i, or None."""
    a, p, b = path[i - 1], path[i], path[i + 1]
    theta = turning_angle(a, p, b)
    if theta >= MAX_TURN:
        return None
    take = r * math.tan(0.5 * theta)
    l_in, l_out = dist(a, p), dist(p, b)
    if take > l_in - used + env.tol or take > l_out + env.tol:
        return None
    ux, uy = (p[0] - a[0]) / l_in, (p[1] - a[1]) / l_in
    vx, vy = (b[0] - p[0]) / l_out, (b[1] - p[1]) / l_out
    left = ux * vy - uy * vx > 0.0
    t1 = (p[0] - take * ux, p[1] - take * uy)
    nx, ny = (-uy, ux) if left else (uy, -ux)
    center = (t1[0] + r * nx, t1[1] + r * ny)
    start = math.atan2(t1[1] - center[1], t1[0] - center[0])
    arc = Arc(center, r, start, theta if left else -theta)
    return (arc, take) if env.arc_free(arc) else None


def fillets(env: Environment, path: Sequence[Point], r: float, sharp: Sequence[bool]):
    """Per corner its fillet (None: sharp or straight), left to right, and the corners that turn
    but got none."""
    n = len(path)
    out: List[Optional[Tuple[Arc, float]]] = [None] * n
    failed: List[int] = []
    used = 0.0
    for i in range(1, n - 1):
        straight = turning_angle(path[i - 1], path[i], path[i + 1]) == 0.0
        f = None if sharp[i] or straight else fillet(env, path, i, r, used)
        if f is None and not straight:
            failed.append(i)
        used = 0.0 if f is None else f[1]
        out[i] = f
    return out, failed


def push_out(env, path, i, r, sharp, failing):
    """The first of PUSHES moving corner i outward along its bisector with free legs and fewer
    failing corners than ``failing``: (path, failing count), or None."""
    a, p, b = path[i - 1], path[i], path[i + 1]
    l_in, l_out = dist(a, p), dist(p, b)
    ux, uy = (p[0] - a[0]) / l_in, (p[1] - a[1]) / l_in
    vx, vy = (b[0] - p[0]) / l_out, (b[1] - p[1]) / l_out
    wx, wy = ux - vx, uy - vy
    wl = math.sqrt(wx * wx + wy * wy)
    if wl <= 0.0:
        return None
    theta = turning_angle(a, p, b)
    base = r * (1.0 / math.cos(0.5 * theta) - 1.0) + env.radius + MARGIN_REL * env.diag
    for k in PUSHES:
        d = k * base
        q = (p[0] + d * wx / wl, p[1] + d * wy / wl)
        if not (env.segment_free(a, q) and env.segment_free(q, b)):
            continue
        moved = list(path)
        moved[i] = q
        _, failed = fillets(env, moved, r, sharp)
        if len(failed) < failing:
            return moved, len(failed)
    return None


MAX_MERGE = 8


def merge(env, path, i, r, sharp, failing):
    """The run of corners s..e (s = i - 1 or i, all turning the same way) that, replaced by the
    meeting point X of the legs into s and out of e (X pushed out if its own fillet fails), leaves
    free legs and the fewest failing corners, fewer than ``failing`` (ties: the first found):
    (path, sharp flags, failing count), or None."""
    n = len(path)

    def cross(a: Point, b: Point, c: Point) -> float:
        return (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0])

    best = None
    for s in (max(i - 1, 1), i):
        side = cross(path[s - 1], path[s], path[s + 1])
        for e in range(s + 1, min(s + MAX_MERGE, n - 1)):
            if cross(path[e - 1], path[e], path[e + 1]) * side <= 0.0:
                break
            a, u = path[s - 1], (path[s][0] - path[s - 1][0], path[s][1] - path[s - 1][1])
            b, v = path[e + 1], (path[e][0] - path[e + 1][0], path[e][1] - path[e + 1][1])
            den = u[0] * v[1] - u[1] * v[0]
            if den == 0.0:
                continue
            t = ((b[0] - a[0]) * v[1] - (b[1] - a[1]) * v[0]) / den
            w = ((b[0] - a[0]) * u[1] - (b[1] - a[1]) * u[0]) / den
            if not (t >= 1.0 and w >= 1.0):
                continue
            x = (a[0] + t * u[0], a[1] + t * u[1])
            if not (env.segment_free(a, x) and env.segment_free(x, b)):
                continue
            moved = list(path[:s]) + [x] + list(path[e + 1 :])
            flags = list(sharp[:s]) + [False] + list(sharp[e + 1 :])
            _, failed = fillets(env, moved, r, flags)
            if s in failed:
                candidate = push_out(env, moved, s, r, flags, len(failed))
            else:
                candidate = (moved, len(failed))
            if candidate is not None and candidate[1] < (failing if best is None else best[2]):
                best = (candidate[0], flags, candidate[1])
    return best


def turn_to(env: Environment, p: Point, h: float, q: Point, r: float):
    """CS from the pose (p, h) to the point q: the shorter free (arc, tangent point), or None."""
    best = None
    for left in (True, False):
        s = 1.0 if left else -1.0
        center = (p[0] - s * r * math.sin(h), p[1] + s * r * math.cos(h))
        d = dist(center, q)
        if d <= r:
            continue
        phi = math.atan2(q[1] - center[1], q[0] - center[0])
        alpha = math.acos(r / d)
        beta = phi - s * alpha
        start = math.atan2(p[1] - center[1], p[0] - center[0])
        sweep = s * rem_euclid(s * (beta - start), 2.0 * math.pi)
        arc = Arc(center, r, start, sweep)
        g = arc.end_point()
        total = arc.length() + dist(g, q)
        if env.arc_free(arc) and env.segment_free(g, q) and (best is None or total < best[0]):
            best = (total, arc, g)
    return None if best is None else (best[1], best[2])


def start_turn(env, poly: List[Point], h: float, r: float) -> Optional[Arc]:
    """The arc leaving poly[0] with heading h towards the next waypoint or one of the few after it
    (HEADING_REACH); the waypoints passed over are dropped and the arc's end becomes poly[0] (in
    place). None, poly untouched, when no connection is free."""
    for k in range(1, min(len(poly), 1 + HEADING_REACH)):
        t = turn_to(env, poly[0], h, poly[k], r)
        if t is not None and dist(t[1], poly[k]) > env.tol:
            poly[0:k] = [t[1]]
            return t[0]
    return None


def goal_turn(env, poly: List[Point], h: float, r: float) -> Optional[Arc]:
    """The mirror of start_turn at the goal: planned backwards from it, against its heading."""
    n = len(poly)
    for k in range(1, min(n, 1 + HEADING_REACH)):
        q = poly[n - 1 - k]
        t = turn_to(env, poly[n - 1], h + math.pi, q, r)
        if t is not None and dist(t[1], q) > env.tol:
            poly[n - k :] = [t[1]]
            return reversed_arc(t[0])
    return None


def reversed_arc(a: Arc) -> Arc:
    return Arc(a.center, a.radius, a.start + a.sweep, -a.sweep)


def detours(env, poly, r, fewest):
    """While a corner fails: push it out or merge it with its neighbours, else keep it sharp.
    ``fewest``: whichever leaves fewer failing (ties: the push); else the push whenever it helps.
    Returns (polyline, pushes, merges, final fillets, failing corners)."""
    n = len(poly)
    sharp = [False] * n
    pushed = merged = 0
    done = None
    for _ in range(2 * n + 2):
        fs, failed = fillets(env, poly, r, sharp)
        if not failed:
            done = (fs, failed)
            break
        i = failed[0]
        push = push_out(env, poly, i, r, sharp, len(failed))
        m = merge(env, poly, i, r, sharp, len(failed)) if fewest or push is None else None
        if push is not None and (m is None or push[1] <= m[2]):
            poly = push[0]
            pushed += 1
        elif m is not None:
            poly, sharp = m[0], m[1]
            merged += 1
        else:
            sharp[i] = True
    fs, failed = done if done is not None else fillets(env, poly, r, sharp)
    return poly, pushed, merged, fs, failed


def drawn_length(poly, fs) -> float:
    """The length of the lines and arcs that the fillets ``fs`` of ``poly`` make."""
    s = 0.0
    for i in range(len(poly) - 1):
        s += dist(poly[i], poly[i + 1])
        for f in (fs[i], fs[i + 1]):
            if f is not None:
                s -= f[1]
    for f in fs:
        if f is not None:
            s += f[0].length()
    return s


def smooth(
    env: Environment,
    path: Sequence[Point],
    r: float,
    start_heading: Optional[float] = None,
    goal_heading: Optional[float] = None,
) -> Smooth:
    """Lines and arcs of radius r along ``path`` (see the module's documentation)."""
    return solve(env, path, r, start_heading, goal_heading, True)


def drive_cost(env, path, r, start_heading=None, goal_heading=None) -> Tuple[float, int]:
    """What the fitness needs of ``smooth``: the length and the corners and headings not met."""
    s = solve(env, path, r, start_heading, goal_heading, False)
    return s.length(), len(s.spot_turns) + bin(s.heading_failed).count("1")


def solve(env, path, r, start_heading, goal_heading, check) -> Smooth:
    """``smooth``, testing every piece at the end when ``check``."""
    poly = canonical(path, env.tol)
    heading_failed = 0
    head = tail = None
    if start_heading is not None:
        head = start_turn(env, poly, start_heading, r)
        heading_failed |= 1 if head is None else 0
    if goal_heading is not None:
        tail = goal_turn(env, poly, goal_heading, r)
        heading_failed |= 2 if tail is None else 0
    # Two policies for the local detours: pushes first; where that leaves a turn on the spot, also
    # the fewest-failing one, and the result with fewer turns on the spot is kept (ties: the
    # shorter, then the first).
    d = detours(env, list(poly), r, False)
    if d[4]:
        db = detours(env, poly, r, True)
        la, lb = drawn_length(d[0], d[3]), drawn_length(db[0], db[3])
        if len(db[4]) < len(d[4]) or (len(db[4]) == len(d[4]) and lb < la):
            d = db
    poly, pushed, merged, fs, failed = d
    n = len(poly)
    pieces: List[Piece] = []

    def line(a: Point, b: Point) -> None:
        if dist(a, b) > env.tol:
            pieces.append(Line(a, b))

    if head is not None:
        pieces.append(head)
    cur = poly[0]
    for i, f in enumerate(fs):
        if f is not None:
            line(cur, f[0].start_point())
            pieces.append(f[0])
            cur = f[0].end_point()
        elif 0 < i < n - 1:
            line(cur, poly[i])
            cur = poly[i]
    line(cur, poly[n - 1])
    if tail is not None:
        pieces.append(tail)
    feasible = not check or all(
        env.segment_free(p.a, p.b) if isinstance(p, Line) else env.arc_free(p) for p in pieces
    )
    return Smooth(pieces, poly, failed, pushed, merged, feasible, heading_failed)


def sample(pieces: Sequence[Piece], step: float) -> List[Tuple[float, float, float]]:
    """(x, y, heading) every ``step`` along the pieces, each piece's ends included."""
    out = []
    for p in pieces:
        m = max(int(math.ceil(p.length() / step)), 1)
        for k in range(m + 1):
            t = float(k) / float(m)
            if isinstance(p, Line):
                h = heading(p.a, p.b)
                out.append((p.a[0] + t * (p.b[0] - p.a[0]), p.a[1] + t * (p.b[1] - p.a[1]), h))
            else:
                ang = p.start + t * p.sweep
                q = p.at(ang)
                out.append((q[0], q[1], p.heading_at(ang)))
    return out
