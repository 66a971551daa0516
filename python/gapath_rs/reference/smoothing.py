"""Drivable paths: a polyline turned into straight lines and circular arcs of radius at least R,
tangent-continuous (G1), every piece checked exactly against the obstacles.

Twin: ``rust/src/smoothing.rs`` (whose module documentation gives the method: fillets shared left
to right, corners pushed outward along their bisector where a fillet does not fit or is blocked,
the rest kept sharp as turns on the spot; CS / SC connections for start and goal headings, a
Dubins CSC word where both meet, and the G1 check of every joint).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import List, Optional, Sequence, Tuple, Union

from .arc import Arc, heading, rem_euclid, turn
from .environment import MARGIN_REL, Environment
from .geometry import Point, dist
from .metrics import canonical, turning_angle

PUSHES = (1.0, 2.0, 4.0)
#: Waypoints after the start (before the goal) a heading's connection may aim for.
HEADING_REACH = 3
MAX_TURN = math.pi - 1e-9
#: Headings at a joint of two pieces closer than this (radians) are tangent (G1).
G1_TOL = 1e-9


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


def reaim(env, ends, i: int, n: int, q: Point, r: float):
    """Corner i moved to q: the new (first, last) points where a heading's arc (ends: (start pose,
    goal pose), None for none) is aimed at i, aimed at q again (None for an end it leaves alone);
    None when an arc cannot reach q."""
    out: list = []
    for pose, back, aimed in ((ends[0], 0.0, i == 1), (ends[1], math.pi, i + 2 == n)):
        if pose is None or not aimed:
            out.append(None)
            continue
        t = turn_to(env, pose[0], pose[1] + back, q, r)
        if t is None or not dist(t[1], q) > env.tol:
            return None
        out.append(t[1])
    return out


def push_out(env, path, i, r, sharp, failing, ends=(None, None)):
    """The first of PUSHES moving corner i outward along its bisector with free legs and fewer
    failing corners than ``failing``: (path, failing count), or None. A corner a heading's arc aims
    at takes the arc with it (re-aimed, the polyline's end moved)."""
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
    n = len(path)
    for k in PUSHES:
        d = k * base
        q = (p[0] + d * wx / wl, p[1] + d * wy / wl)
        moved_ends = reaim(env, ends, i, n, q, r)
        if moved_ends is None:
            continue
        head, tail = moved_ends
        if not (
            env.segment_free(a if head is None else head, q)
            and env.segment_free(q, b if tail is None else tail)
        ):
            continue
        moved = list(path)
        moved[i] = q
        if head is not None:
            moved[0] = head
        if tail is not None:
            moved[n - 1] = tail
        _, failed = fillets(env, moved, r, sharp)
        if len(failed) < failing:
            return moved, len(failed)
    return None


MAX_MERGE = 8


def merge(env, path, i, r, sharp, failing, ends=(None, None)):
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
                candidate = push_out(env, moved, s, r, flags, len(failed), ends)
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


def goal_turn(env, poly: List[Point], h: float, r: float, first: int = 0) -> Optional[Arc]:
    """The mirror of start_turn at the goal: planned backwards from it, against its heading, aiming
    at index ``first`` or later."""
    n = len(poly)
    for k in range(1, min(n, 1 + HEADING_REACH, n - first)):
        q = poly[n - 1 - k]
        t = turn_to(env, poly[n - 1], h + math.pi, q, r)
        if t is not None and dist(t[1], q) > env.tol:
            poly[n - k :] = [t[1]]
            return reversed_arc(t[0])
    return None


def csc(env, p: Point, hp: float, q: Point, hq: float, r: float):
    """The shortest free Dubins CSC connection (LSL, RSR, LSR, RSL) from pose (p, hp) to (q, hq):
    (first arc, last arc), or None."""
    best = None
    for s1, s2 in ((1.0, 1.0), (-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0)):
        w = csc_word(p, hp, q, hq, r, s1, s2)
        if w is None:
            continue
        a1, a2 = w
        g1, g2 = a1.end_point(), a2.start_point()
        total = a1.length() + dist(g1, g2) + a2.length()
        if (
            (best is None or total < best[0])
            and env.arc_free(a1)
            and env.segment_free(g1, g2)
            and env.arc_free(a2)
        ):
            best = (total, a1, a2)
    return None if best is None else (best[1], best[2])


def csc_word(p, hp, q, hq, r, s1, s2):
    """One CSC word, sides s1 at p and s2 at q (+1 left): (arc, arc), or None without a tangent."""
    c1 = (p[0] - s1 * r * math.sin(hp), p[1] + s1 * r * math.cos(hp))
    c2 = (q[0] - s2 * r * math.sin(hq), q[1] + s2 * r * math.cos(hq))
    d = dist(c1, c2)
    theta = math.atan2(c2[1] - c1[1], c2[0] - c1[0])
    if s1 == s2:
        if d <= 0.0:
            return None
        phi = theta
    else:
        if d < 2.0 * r:
            return None
        phi = theta + s1 * math.asin(2.0 * r / d)
    t1 = (c1[0] + s1 * r * math.sin(phi), c1[1] - s1 * r * math.cos(phi))
    t2 = (c2[0] + s2 * r * math.sin(phi), c2[1] - s2 * r * math.cos(phi))

    def arc(c, frm, to, s):
        start = math.atan2(frm[1] - c[1], frm[0] - c[0])
        end = math.atan2(to[1] - c[1], to[0] - c[0])
        return Arc(c, r, start, s * rem_euclid(s * (end - start), 2.0 * math.pi))

    return arc(c1, p, t1, s1), arc(c2, t2, q, s2)


def reversed_arc(a: Arc) -> Arc:
    return Arc(a.center, a.radius, a.start + a.sweep, -a.sweep)


def detours(env, poly, r, fewest, ends=(None, None)):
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
        push = push_out(env, poly, i, r, sharp, len(failed), ends)
        m = merge(env, poly, i, r, sharp, len(failed), ends) if fewest or push is None else None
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


def heading_arcs(env, poly, r, start_heading, goal_heading):
    """The headings' connections to ``poly`` (in place): (start arc, goal arc, failed bits, ends);
    with both headings and no waypoint left between the arcs to aim at, the Dubins CSC."""
    heading_failed = 0
    head = tail = None
    s0, t0 = poly[0], poly[-1]
    if start_heading is not None:
        head = start_turn(env, poly, start_heading, r)
        heading_failed |= 1 if head is None else 0
    if goal_heading is not None:
        tail = goal_turn(env, poly, goal_heading, r, 1 if head is not None else 0)
        if tail is None and head is not None:
            c = csc(env, s0, start_heading, t0, goal_heading, r)
            if c is not None:
                head, tail = c
                poly[:] = [head.end_point(), tail.start_point()]
        heading_failed |= 2 if tail is None else 0
    ends = (
        (s0, start_heading) if head is not None else None,
        (t0, goal_heading) if tail is not None else None,
    )
    return head, tail, heading_failed, ends


def reaimed(env, poly, r, head, tail, ends):
    """The heading arcs after the detours, aimed again where a push moved the corner they aim at."""
    n = len(poly)
    if head is not None and head.end_point() != poly[0]:
        t = turn_to(env, ends[0][0], ends[0][1], poly[1], r)
        head = None if t is None else t[0]
    if tail is not None and tail.start_point() != poly[n - 1]:
        t = turn_to(env, ends[1][0], ends[1][1] + math.pi, poly[n - 2], r)
        tail = None if t is None else reversed_arc(t[0])
    return head, tail


def solve(env, path, r, start_heading, goal_heading, check) -> Smooth:
    """``smooth``, testing every piece at the end when ``check``."""
    poly = canonical(path, env.tol)
    head, tail, heading_failed, ends = heading_arcs(env, poly, r, start_heading, goal_heading)
    # Two policies for the local detours: pushes first; where that leaves a turn on the spot, also
    # the fewest-failing one, and the result with fewer turns on the spot is kept (ties: the
    # shorter, then the first).
    d = detours(env, list(poly), r, False, ends)
    if d[4]:
        db = detours(env, poly, r, True, ends)
        la, lb = drawn_length(d[0], d[3]), drawn_length(db[0], db[3])
        if len(db[4]) < len(d[4]) or (len(db[4]) == len(d[4]) and lb < la):
            d = db
    poly, pushed, merged, fs, failed = d
    n = len(poly)
    head, tail = reaimed(env, poly, r, head, tail, ends)
    heading_failed |= (1 if start_heading is not None and head is None else 0) | (
        2 if goal_heading is not None and tail is None else 0
    )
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
    failed = with_kinks(pieces, poly, failed)
    return Smooth(pieces, poly, failed, pushed, merged, feasible, heading_failed)


def end_headings(p: Piece) -> Tuple[float, float]:
    """The heading of travel where a piece starts and where it ends."""
    if isinstance(p, Line):
        h = heading(p.a, p.b)
        return h, h
    return p.heading_at(p.start), p.heading_at(p.start + p.sweep)


def with_kinks(pieces: Sequence[Piece], poly: Sequence[Point], failed: List[int]) -> List[int]:
    """``failed`` with every other joint where the heading jumps by more than G1_TOL (at the
    nearest waypoint): the pieces are built tangent, so such a joint is an unreported spot turn."""
    failed = list(failed)
    for p, q in zip(pieces, pieces[1:]):
        if abs(turn(end_headings(p)[1], end_headings(q)[0])) <= G1_TOL:
            continue
        at = p.b if isinstance(p, Line) else p.end_point()
        nearest = min(range(len(poly)), key=lambda i: dist(poly[i], at))
        if nearest not in failed:
            failed.append(nearest)
    return sorted(failed)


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
