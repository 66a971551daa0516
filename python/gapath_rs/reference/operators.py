"""The genetic operators (paper §II.A.1-6, §III.A-B), each drawing from a caller's Stream.

Twin: ``rust/src/operators.rs`` (which also has ``*_tracked`` forms of the greedy operators that
carry the feasibility count from one tried gene to the next: the same results, fewer segment tests).
"""

from __future__ import annotations

from typing import List, Optional, Sequence, Tuple

from .environment import Environment
from .fitness import cost
from .geometry import Point, dist
from .rng import Stream
from .roadmap import roadmap_path
from .visibility import detour, free_detour, visible_point

MUTATION_STEP_REL = 0.05  # neighbourhood half-width of a uniform mutation (x diagonal)
AROUND_REL = 0.02  # half-width of the square around an obstacle vertex (x diagonal)
POSITION_STEP_REL = 0.01  # |alpha|, |beta| of Eq. 8 at most (x diagonal)
POSITION_UPDATES = 2
REPAIR_TRIES = 8
MAX_DETOUR_POINTS = 32  # detour points one repair call may insert, at least (detour_budget)

Path = List[Point]


def detour_budget(env: Environment) -> int:
    """Detour points one repair call may insert: MAX_DETOUR_POINTS, or the environment's corner
    count when larger (a shortest path visits each corner at most once: a maze's long paths are
    not left infeasible, and a repair that keeps inserting still stops)."""
    return max(MAX_DETOUR_POINTS, len(env.corners))


#: Where the repairs take a blocked segment's detour from (``Detours`` in Rust): the paper's blob
#: graph (§III.B), or, for method ours, around a small blob (at most SMALL_BLOB members) the
#: blob's detour when it is free, otherwise the prepared global roadmap's shortest path between
#: the segment's ends (the blob's when the roadmap finds none).
BLOB = "blob"
ROADMAP = "roadmap"
#: Blobs up to this size are detoured by their own graph in method ours too (local and cheap).
SMALL_BLOB = 32


def detour_of(env: Environment, a: Point, b: Point, how: str) -> Optional[Path]:
    """The detour points of the blocked segment a->b (None: no detour found)."""
    k = env.blocking_obstacle(a, b)
    if how == BLOB:
        return None if k is None else detour(env, a, b, k)
    # Ours: a small blob's own detour when it is free, else the roadmap's path, else the blob's.
    small = k is not None and len(env.blobs[k]) <= SMALL_BLOB
    local = free_detour(env, a, b, k) if small and k is not None else None
    if local is not None and local[1]:
        return local[0]
    if env.point_free(a) and env.point_free(b):
        q = roadmap_path(env, a, b)
        if q is not None:
            return q
    if local is not None:
        return local[0]
    if small or k is None:
        return None
    return detour(env, a, b, k)


def random_point(env: Environment, s: Stream) -> Point:
    """A uniform random point of the bounds where the robot fits (the gene of a random chromosome)."""
    x0, y0, x1, y1 = env.bounds
    r = env.robot_radius
    x = s.range(x0 + r, x1 - r)
    y = s.range(y0 + r, y1 - r)
    return (x, y)


def random_chromosome(env: Environment, start: Point, goal: Point, n: int, s: Stream) -> Path:
    """Traditional population (§II.A.1): n random waypoints ordered by their projection on S->T."""
    pts = [random_point(env, s) for _ in range(n)]
    dx, dy = goal[0] - start[0], goal[1] - start[1]
    t = [(p[0] - start[0]) * dx + (p[1] - start[1]) * dy for p in pts]
    order = sorted(range(n), key=lambda i: (t[i], i))
    return [start] + [pts[i] for i in order] + [goal]


def visibility_chromosome(
    env: Environment,
    start: Point,
    goal: Point,
    n_max: int,
    s: Stream,
    how: str = BLOB,
) -> Path:
    """Algorithm 1 steps 3-4: from S, step into the visible space until T is visible (at most a random
    number of steps in [0, n_max], for a varied population), then close with T, repair, make taut."""
    path = [start]
    cur = start
    for _ in range(s.below(n_max + 1)):
        if env.segment_free(cur, goal):
            break
        p = visible_point(env, cur, s)
        if p is None:
            break
        path.append(p)
        cur = p
    path.append(goal)
    obstacle_avoidance(env, path, how)
    tighten(env, path, how)
    return path


def tighten(env: Environment, path: Path, how: str = BLOB) -> None:
    """Algorithm 1 step 5 ("determine the feasible path"), from S to T: drop a point whose neighbours
    see each other (the limit case of the position update); replace a point whose neighbours' chord is
    blocked by the §III.B detour of that chord when the detour is free and shorter."""
    budget = detour_budget(env)
    i = 1
    while i + 1 < len(path):
        a, p, c = path[i - 1], path[i], path[i + 1]
        if env.segment_free(a, c):
            del path[i]
            continue
        q = detour_of(env, a, c, how)
        if q and len(q) <= budget + 1:
            legs = [a] + q + [c]
            free = all(env.segment_free(x, y) for x, y in zip(legs, legs[1:]))
            length = 0.0
            for x, y in zip(legs, legs[1:]):
                length += dist(x, y)
            if free and length < dist(a, p) + dist(p, c) - env.tol:
                budget -= len(q) - 1
                path[i : i + 1] = q
        i += 1


def rank_select(order: Sequence[int], s: Stream) -> int:
    """Linear rank selection (§II.A.4): rank k of N (0 best) has weight N - k."""
    n = len(order)
    r = s.below(n * (n + 1) // 2)
    acc = 0
    for rank, ind in enumerate(order):
        acc += n - rank
        if r < acc:
            return ind
    return order[-1]


def middle_crossover(p1: Path, p2: Path) -> Tuple[Path, Path]:
    """§II.A.5: cut each parent at its centre and swap the second halves."""
    m1 = len(p1) // 2
    m2 = len(p2) // 2
    return p1[:m1] + p2[m2:], p2[:m2] + p1[m1:]


def uniform_mutation(env: Environment, path: Path, rate: float, s: Stream) -> int:
    """§II.A.6: each interior gene, with probability ``rate``, jumps to a random neighbouring point."""
    h = MUTATION_STEP_REL * env.diag
    count = 0
    for i in range(1, len(path) - 1):
        if s.uniform() < rate:
            dx = s.range(-h, h)
            dy = s.range(-h, h)
            path[i] = env.clamp((path[i][0] + dx, path[i][1] + dy))
            count += 1
    return count


def repair_genes(env: Environment, path: Path, s: Stream) -> None:
    """§II.A.5: a gene inside an obstacle moves to a random free point nearby, or is dropped."""
    h = MUTATION_STEP_REL * env.diag
    i = 1
    while i + 1 < len(path):
        if env.point_free(path[i]):
            i += 1
            continue
        fixed = False
        for attempt in range(1, REPAIR_TRIES + 1):
            w = h * float(attempt)
            dx = s.range(-w, w)
            dy = s.range(-w, w)
            c = env.clamp((path[i][0] + dx, path[i][1] + dy))
            if env.point_free(c):
                path[i] = c
                fixed = True
                break
        if fixed:
            i += 1
        else:
            del path[i]


def obstacle_avoidance(env: Environment, path: Path, how: str = BLOB) -> int:
    """§III.B: insert the Dijkstra detour around the blocking obstacle (``how``: BLOB, the paper's;
    ROADMAP, method ours) into each blocked segment."""
    budget = detour_budget(env)
    inserted = 0
    i = 0
    while i + 1 < len(path):
        a, b = path[i], path[i + 1]
        if env.segment_free(a, b):
            i += 1
            continue
        q = detour_of(env, a, b, how)
        if q and len(q) <= budget:
            budget -= len(q)
            inserted += len(q)
            path[i + 1 : i + 1] = q
        else:
            i += 1
    return inserted


def shortest_path_mutation(
    env: Environment, weights: Sequence[float], path: Path, path_cost: float, rate: float, s: Stream
) -> Tuple[float, int]:
    """§III.A.1: a gene is replaced by a random point around a vertex of its nearest obstacle; kept when
    the cost does not rise. Returns (cost, mutations tried)."""
    h = MUTATION_STEP_REL * env.diag
    h2 = AROUND_REL * env.diag
    count = 0
    for i in range(1, len(path) - 1):
        if s.uniform() >= rate:
            continue
        count += 1
        g = path[i]
        k = env.nearest_obstacle(g)
        verts = [] if k is None else env.obstacle_corners(k)
        if not verts:
            dx = s.range(-h, h)
            dy = s.range(-h, h)
            cand = (g[0] + dx, g[1] + dy)
        else:
            v = verts[s.below(len(verts))].p
            dx = s.range(-h2, h2)
            dy = s.range(-h2, h2)
            cand = (v[0] + dx, v[1] + dy)
        path[i] = env.clamp(cand)
        c = cost(env, weights, path)
        if c <= path_cost:
            path_cost = c
        else:
            path[i] = g
    return path_cost, count


def position_update(
    env: Environment, weights: Sequence[float], path: Path, path_cost: float, s: Stream
) -> float:
    """§III.A.2, Eq. 7-8: p_n' = p_n + alpha*da/|da| + beta*db/|db|, alpha, beta uniform in +-1% of the
    diagonal, kept when the cost does not rise. If p_n-1 sees p_n+1, p_n on the chord (the limit of
    the update) is redundant and is dropped when that does not raise the cost. Returns the cost."""
    step = POSITION_STEP_REL * env.diag
    for _ in range(POSITION_UPDATES):
        if len(path) < 3:
            return path_cost
        i = 1 + s.below(len(path) - 2)
        a, p, b = path[i - 1], path[i], path[i + 1]
        if env.segment_free(a, b):
            del path[i]
            c = cost(env, weights, path)
            if c <= path_cost:
                path_cost = c
                continue
            path.insert(i, p)
        alpha = s.range(-step, step)
        beta = s.range(-step, step)
        la = dist(p, a)
        lb = dist(p, b)
        ua = ((a[0] - p[0]) / la, (a[1] - p[1]) / la) if la > 0.0 else (0.0, 0.0)
        ub = ((b[0] - p[0]) / lb, (b[1] - p[1]) / lb) if lb > 0.0 else (0.0, 0.0)
        q = env.clamp(
            (p[0] + (alpha * ua[0] + beta * ub[0]), p[1] + (alpha * ua[1] + beta * ub[1]))
        )
        path[i] = q
        c = cost(env, weights, path)
        if c <= path_cost:
            path_cost = c
        else:
            path[i] = p
    return path_cost
