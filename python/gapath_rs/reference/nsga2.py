"""Multi-objective planning: the Pareto front of length x turning x clearance, by NSGA-II
(Deb et al. 2002: non-dominated sorting, crowding distance, binary tournaments, parents and
children competing for survival) over the paper's chromosomes, with its repairs as variation.

Twin: ``rust/src/nsga2.rs``.

Objectives, all minimised, on the canonical path: length / the roadmap's shortest length, total
turning / pi, and -min(clearance, C) / C with the clearance measured from obstacles and the bounds
(``Environment.clearance_capped``). Constraint: the number of infeasible segments.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Callable, List, Optional, Sequence, Tuple

from . import rng
from .environment import Environment
from .geometry import Point, dist
from .hypervolume import hypervolume
from .metrics import canonical, max_turn, path_length, smoothness, total_turning
from .operators import (
    AROUND_REL,
    MUTATION_STEP_REL,
    POSITION_STEP_REL,
    ROADMAP,
    middle_crossover,
    obstacle_avoidance,
    repair_genes,
    visibility_chromosome,
)
from .roadmap import roadmap_path

OBJECTIVES = ("length", "turning", "clearance")
#: The hypervolume's reference point and the ideal point it is normalised against.
REFERENCE_POINT = (1.3, 3.0, 0.0)
IDEAL_POINT = (1.0, 0.0, -1.0)
CLEARANCE_CAP_REL = 0.1
CLEARANCE_LEVELS = 16
BISECTION_STEPS = 12
#: The smallest factor a mutation's step is scaled by (drawn log-uniformly in [this, 1]).
MIN_STEP_SCALE = 0.01
MAX_CLEARANCE_LEVELS = 64
#: The run stops once the hypervolume grew by no more than stop_tolerance (relative) over this
#: many generations.
STALL_GENERATIONS = 20

#: (position in the population, front rank, crowding distance) of each survivor.
Rank = Tuple[int, int, float]


@dataclass
class Scored:
    """A canonical chromosome with its objective values and infeasible segments."""

    path: List[Point]
    f: Tuple[float, float, float]
    violation: int


@dataclass(frozen=True)
class ParetoProblem:
    """One multi-objective problem; ``objectives`` are indices into OBJECTIVES."""

    env: Environment
    start: Point
    goal: Point
    cfg: Any
    objectives: Tuple[int, ...]
    clearance_cap: float
    clearance_levels: int
    seed: int
    interrupt: Optional[Callable[[], bool]] = None

    def halted(self, started: float) -> bool:
        """True when the time limit has passed or the run was interrupted."""
        t = self.cfg.time_limit_s
        late = t is not None and time.perf_counter() - started >= t
        return late or (self.interrupt is not None and self.interrupt())


@dataclass
class Member:
    """A path of the final front with its objectives and metrics (units; radians)."""

    path: List[Point]
    objectives: Tuple[float, float, float]
    length: float
    smoothness: float
    total_turning: float
    max_turn: float
    clearance: float


@dataclass
class ParetoRun:
    """The outcome of a multi-objective run (the fields of ``_core.ParetoRun``)."""

    front: List[Member]
    shortest_length: float
    clearance_cap: float
    hypervolume_history: List[float] = field(default_factory=list)
    time_history: List[float] = field(default_factory=list)
    generations: int = 0
    evaluations: int = 0
    elapsed_s: float = 0.0
    status: str = "max_generations"


def options(names: Sequence[str], cap: Optional[float], levels: int, bounds) -> Tuple:
    """(objective indices, clearance cap, levels), checked; errors name the option."""
    if not names:
        raise ValueError(f"objectives: give at least one of {list(OBJECTIVES)}, got none")
    idx: List[int] = []
    for n in names:
        if n not in OBJECTIVES:
            raise ValueError(
                f"objectives: unknown objective {n!r}; expected some of {list(OBJECTIVES)}"
            )
        if OBJECTIVES.index(n) in idx:
            raise ValueError(f"objectives: {n!r} is given twice")
        idx.append(OBJECTIVES.index(n))
    side = min(bounds[2] - bounds[0], bounds[3] - bounds[1])
    c = CLEARANCE_CAP_REL * side if cap is None else float(cap)
    if not (math.isfinite(c) and c > 0.0):
        raise ValueError(f"clearance_cap: must be finite and > 0 (workspace units), got {c}")
    if levels > MAX_CLEARANCE_LEVELS:
        raise ValueError(f"clearance_levels: at most {MAX_CLEARANCE_LEVELS}, got {levels}")
    return tuple(idx), c, levels


def score(env: Environment, path: List[Point], shortest: float, cap: float) -> Scored:
    """The objective values of the canonical form of ``path`` and its infeasible segments."""
    path = canonical(path, env.tol)
    f = (
        path_length(path) / shortest,
        total_turning(path) / math.pi,
        -env.clearance_capped(path, cap) / cap,
    )
    return Scored(path, f, env.count_infeasible(path))


def dominates(a: Scored, ia: int, b: Scored, ib: int, objectives: Sequence[int]) -> bool:
    """Constrained dominance: fewer infeasible segments dominate; among feasible paths, no worse in
    every objective and better in one; of two equal ones, the earlier dominates."""
    if a.violation != b.violation:
        return a.violation < b.violation
    if a.violation > 0:
        return False
    better = False
    for m in objectives:
        if a.f[m] > b.f[m]:
            return False
        better = better or a.f[m] < b.f[m]
    return better or ia < ib


def non_dominated_fronts(pool: Sequence[Scored], objectives: Sequence[int]) -> List[List[int]]:
    """The fronts of ``pool`` (fast non-dominated sorting), each ascending by index."""
    n = len(pool)
    dominated: List[List[int]] = [[] for _ in range(n)]
    count = [0] * n
    for i in range(n):
        for j in range(n):
            if i != j and dominates(pool[i], i, pool[j], j, objectives):
                dominated[i].append(j)
                count[j] += 1
    fronts = []
    current = [i for i in range(n) if count[i] == 0]
    while current:
        nxt = []
        for i in current:
            for j in dominated[i]:
                count[j] -= 1
                if count[j] == 0:
                    nxt.append(j)
        nxt.sort()
        fronts.append(current)
        current = nxt
    return fronts


def crowding_distance(
    pool: Sequence[Scored], front: Sequence[int], objectives: Sequence[int]
) -> List[float]:
    """Per member of ``front``: the sum over objectives of the gap between its neighbours divided
    by the front's range; the ends infinite."""
    n = len(front)
    d = [0.0] * n
    order = list(range(n))
    for m in objectives:

        def f(t: int, m: int = m) -> float:
            return pool[front[t]].f[m]

        order.sort(key=lambda a: (f(a), a))
        lo, hi = f(order[0]), f(order[n - 1])
        d[order[0]] = math.inf
        d[order[n - 1]] = math.inf
        if hi > lo:
            for t in range(1, n - 1):
                d[order[t]] += (f(order[t + 1]) - f(order[t - 1])) / (hi - lo)
    return d


def select(
    pool: Sequence[Scored], n: int, objectives: Sequence[int]
) -> List[Tuple[int, int, float]]:
    """NSGA-II's survival: the first n of the pool by front, the last front cut by crowding distance
    (larger first, then lower index): (index, rank, crowding) best front first."""
    out: List[Tuple[int, int, float]] = []
    for rank, front in enumerate(non_dominated_fronts(pool, objectives)):
        if len(out) >= n:
            break
        d = crowding_distance(pool, front, objectives)
        members = list(range(len(front)))
        if len(out) + len(front) > n:
            members.sort(key=lambda t: (-d[t], t))
            members = sorted(members[: n - len(out)])
        out.extend((front[t], rank, d[t]) for t in members)
    return out


def tournament(ranks: Sequence[Rank], s: rng.Stream) -> int:
    """A binary tournament: lower front rank, then larger crowding distance, then lower index."""
    a = s.below(len(ranks))
    b = s.below(len(ranks))
    ra, rb = ranks[a], ranks[b]
    a_wins = ra[1] < rb[1] or (ra[1] == rb[1] and (ra[2] > rb[2] or (ra[2] == rb[2] and a <= b)))
    return a if a_wins else b


def mutate(env: Environment, path: List[Point], cfg: Any, s: rng.Stream) -> int:
    """Each interior gene, with probability mutation_rate (one at random when none is drawn): a
    uniform step (5% of the diagonal), the position update of Eq. 7-8 (up to 1%) or a point near a
    corner of its nearest obstacle (within 2%), chosen at random, each scaled by a factor drawn
    log-uniformly in [MIN_STEP_SCALE, 1] and not selected by any cost; then maybe a waypoint
    inserted near the middle of a leg (up to n_waypoints interior points) and one whose neighbours
    see each other dropped."""
    interior = max(len(path) - 2, 0)
    chosen = [i for i in range(1, interior + 1) if s.uniform() < cfg.mutation_rate]
    if not chosen and interior > 0:
        chosen.append(1 + s.below(interior))
    for i in chosen:
        scale = MIN_STEP_SCALE ** s.uniform()
        h = scale * MUTATION_STEP_REL * env.diag
        around = scale * AROUND_REL * env.diag
        step = scale * POSITION_STEP_REL * env.diag
        g = path[i]
        kind = s.below(3)
        if kind == 1:
            a, b = path[i - 1], path[i + 1]
            alpha = s.range(-step, step)
            beta = s.range(-step, step)

            def unit(t: Point) -> Point:
                length = dist(g, t)
                if length > 0.0:
                    return ((t[0] - g[0]) / length, (t[1] - g[1]) / length)
                return (0.0, 0.0)

            ua, ub = unit(a), unit(b)
            q = (g[0] + (alpha * ua[0] + beta * ub[0]), g[1] + (alpha * ua[1] + beta * ub[1]))
        else:
            corners = []
            if kind == 2:
                k = env.nearest_obstacle(g)
                corners = [] if k is None else env.obstacle_corners(k)
            if not corners:
                dx = s.range(-h, h)
                dy = s.range(-h, h)
                q = (g[0] + dx, g[1] + dy)
            else:
                v = corners[s.below(len(corners))].p
                dx = s.range(-around, around)
                dy = s.range(-around, around)
                q = (v[0] + dx, v[1] + dy)
        path[i] = env.clamp(q)
    around = AROUND_REL * env.diag
    if s.uniform() < cfg.mutation_rate and len(path) < cfg.n_waypoints + 2:
        i = s.below(len(path) - 1)
        a, b = path[i], path[i + 1]
        dx = s.range(-around, around)
        dy = s.range(-around, around)
        path.insert(i + 1, env.clamp((0.5 * (a[0] + b[0]) + dx, 0.5 * (a[1] + b[1]) + dy)))
    if s.uniform() < cfg.mutation_rate and len(path) > 2:
        i = 1 + s.below(len(path) - 2)
        if env.segment_free(path[i - 1], path[i + 1]):
            del path[i]
    return len(chosen)


def seeds(p: ParetoProblem, started: float) -> Optional[List[List[Point]]]:
    """The roadmap's shortest path and, per clearance level, the shortest path keeping that
    clearance from obstacles and bounds: c_max * j / levels (j = 1..levels; c_max from
    ``widest_clearance``), then ``refine_ladder``'s levels. None when the goal cannot be reached."""
    env, start, goal = p.env, p.start, p.goal

    def halted() -> bool:
        return p.halted(started)

    shortest = roadmap_path(env, start, goal, halted)
    if shortest is None:
        return None
    first = [start] + shortest + [goal]
    cap = p.clearance_cap
    ends = min(env.clearance_capped([start], cap), env.clearance_capped([goal], cap))
    levels = p.clearance_levels
    if levels == 0 or ends <= env.safety_margin:
        return [first]
    widest = widest_clearance(env, start, goal, ends, halted)
    # (clearance, path, length) by clearance; the shortest path stands for clearance 0.
    ladder = [(0.0, first, path_length(first))]
    for j in range(1, levels + 1):
        if halted():
            break
        c = widest * float(j) / float(levels)
        if c <= env.safety_margin:
            continue
        corners = clearance_path(env, start, goal, c, halted)
        if corners is not None:
            path = [start] + corners + [goal]
            ladder.append((c, path, path_length(path)))
    refine_ladder(env, start, goal, ladder, levels, halted)
    return [path for _, path, _ in ladder]


def widest_clearance(
    env: Environment, start: Point, goal: Point, bound: float, halted: Callable[[], bool]
) -> float:
    """The largest clearance a path from start to goal can keep, up to ``bound``: the bound when a
    path keeps it, else by bisection above the safety margin (BISECTION_STEPS queries)."""
    if clearance_path(env, start, goal, bound, halted) is not None:
        return bound
    lo, hi = env.safety_margin, bound
    for _ in range(BISECTION_STEPS):
        if halted():
            break
        mid = 0.5 * (lo + hi)
        if clearance_path(env, start, goal, mid, halted) is not None:
            lo = mid
        else:
            hi = mid
    return lo


def refine_ladder(
    env: Environment,
    start: Point,
    goal: Point,
    ladder: List[Tuple[float, List[Point], float]],
    queries: int,
    halted: Callable[[], bool],
) -> None:
    """``queries`` more levels into ``ladder`` ((clearance, path, length) by clearance), each halving
    the gap between neighbouring levels that leaves the largest area (length step x clearance step)
    uncovered."""
    settled = [False] * len(ladder)
    for _ in range(queries):
        if halted():
            break
        best = None
        for j in range(len(ladder) - 1):
            gap = (ladder[j + 1][2] - ladder[j][2]) * (ladder[j + 1][0] - ladder[j][0])
            if not settled[j] and gap > 0.0 and (best is None or gap > best[0]):
                best = (gap, j)
        if best is None:
            break
        j = best[1]
        c = 0.5 * (ladder[j][0] + ladder[j + 1][0])
        corners = clearance_path(env, start, goal, c, halted) if c > env.safety_margin else None
        if corners is not None:
            path = [start] + corners + [goal]
            ladder.insert(j + 1, (c, path, path_length(path)))
            settled.insert(j + 1, False)
        else:
            settled[j] = True


def clearance_path(
    env: Environment, a: Point, b: Point, c: float, halted: Callable[[], bool]
) -> Optional[List[Point]]:
    """The corners of the shortest path from a to b keeping clearance c from the obstacles and the
    bounds (the roadmap of the obstacles inflated by c inside the bounds shrunk by c), or None."""
    x0, y0, x1, y1 = env.bounds
    try:
        w = Environment((x0 + c, y0 + c, x1 - c, y1 - c), env.obstacles, env.robot_radius, c, 0.0)
    except ValueError:
        return None
    if not (w.point_free(a) and w.point_free(b)):
        return None
    return roadmap_path(w, a, b, halted)


def breed_pair(
    p: ParetoProblem,
    pop: Sequence[Scored],
    ranks: Sequence[Rank],
    gen: int,
    k: int,
    one_child: bool,
    shortest: float,
    started: float,
) -> List[Scored]:
    """Pair k of generation gen: two tournaments, middle crossover (crossover_rate), then per child
    mutation, gene repair and obstacle-avoidance repair (the roadmap's detours), scored."""
    env, cfg = p.env, p.cfg
    s = rng.Stream(p.seed, gen, k, rng.BREED)

    def halted() -> bool:
        return p.halted(started)

    a, b = tournament(ranks, s), tournament(ranks, s)
    n = 1 if one_child else 2
    if p.halted(started):
        return [pop[i] for i in (a, b)[:n]]
    p1, p2 = pop[a].path, pop[b].path
    if s.uniform() < cfg.crossover_rate:
        c1, c2 = middle_crossover(p1, p2)
    else:
        c1, c2 = list(p1), list(p2)
    out = []
    for path in (c1, c2)[:n]:
        mutate(env, path, cfg, s)
        repair_genes(env, path, s)
        obstacle_avoidance(env, path, ROADMAP, halted)
        out.append(score(env, path, shortest, p.clearance_cap))
    return out


def front_hypervolume(
    pool: Sequence[Scored], ranks: Sequence[Rank], objectives: Sequence[int]
) -> float:
    """The normalised hypervolume of the feasible members of front 0 (REFERENCE_POINT, divided by
    the volume of the box from IDEAL_POINT)."""
    pts = []
    for i, rank, _ in ranks:
        if rank == 0 and pool[i].violation == 0:
            q = [0.0, 0.0, 0.0]
            for t, m in enumerate(objectives):
                q[t] = pool[i].f[m]
            pts.append(q)
    scale = 1.0
    for m in objectives:
        scale *= REFERENCE_POINT[m] - IDEAL_POINT[m]
    return hypervolume(pts, [REFERENCE_POINT[m] for m in objectives]) / scale


def _ranks(order: Sequence[Tuple[int, int, float]]) -> List[Rank]:
    return [(i, r[1], r[2]) for i, r in enumerate(order)]


def initial_population(p: ParetoProblem, seeded, shortest: float, t0: float) -> List[Scored]:
    """Generation 0: the seeds, then visibility chromosomes (each from its own stream), scored."""
    env, cfg = p.env, p.cfg

    def halted() -> bool:
        return p.halted(t0)

    pop: List[Scored] = []
    for i in range(cfg.population_size):
        s = rng.Stream(p.seed, 0, i, rng.INIT)
        if i < len(seeded):
            path = list(seeded[i])
        elif p.halted(t0):
            path = [p.start, p.goal]
        else:
            path = visibility_chromosome(env, p.start, p.goal, cfg.n_waypoints, s, ROADMAP, halted)
        pop.append(score(env, path, shortest, p.clearance_cap))
    return pop


def feasible_front(env, pop: List[Scored], ranks) -> List[Member]:
    """The feasible members of the first front, sorted by their objectives, with their metrics."""
    front = [pop[i] for i, rank, _ in ranks if rank == 0 and pop[i].violation == 0]
    front.sort(key=lambda m: m.f)
    return [
        Member(
            m.path,
            m.f,
            path_length(m.path),
            smoothness(m.path),
            total_turning(m.path),
            max_turn(m.path),
            env.clearance_capped(m.path, math.inf),
        )
        for m in front
    ]


def run(p: ParetoProblem) -> ParetoRun:
    """NSGA-II on ``p`` (the config validated)."""
    env, cfg, objectives, cap = p.env, p.cfg, p.objectives, p.clearance_cap
    t0 = time.perf_counter()
    n = cfg.population_size

    def elapsed() -> float:
        return time.perf_counter() - t0

    seeded = seeds(p, t0)
    if seeded is None:
        interrupted = p.interrupt is not None and p.interrupt()
        status = (
            "interrupted" if interrupted else "time_limit" if p.halted(t0) else "no_feasible_path"
        )
        return ParetoRun([], 0.0, cap, [0.0], [elapsed()], 0, 0, elapsed(), status)
    shortest = max(path_length(seeded[0]), env.tol)

    pop = initial_population(p, seeded, shortest, t0)
    evaluations = n
    order = select(pop, n, objectives)
    pop = [pop[r[0]] for r in order]
    ranks = _ranks(order)
    hv_history = [front_hypervolume(pop, ranks, objectives)]
    time_history = [elapsed()]
    gen = 0
    while True:
        hv = hv_history[gen]
        if gen >= STALL_GENERATIONS and hv - hv_history[gen - STALL_GENERATIONS] <= (
            cfg.stop_tolerance * abs(hv)
        ):
            status = "stalled"
            break
        if gen >= cfg.max_generations:
            status = "max_generations"
            break
        if p.interrupt is not None and p.interrupt():
            status = "interrupted"
            break
        if cfg.time_limit_s is not None and elapsed() >= cfg.time_limit_s:
            status = "time_limit"
            break
        gen += 1
        pool = list(pop)
        for k in range((n + 1) // 2):
            children = breed_pair(p, pop, ranks, gen, k, 2 * k + 1 == n, shortest, t0)
            evaluations += len(children)
            pool.extend(children)
        order = select(pool, n, objectives)
        pop = [pool[r[0]] for r in order]
        ranks = _ranks(order)
        hv_history.append(front_hypervolume(pop, ranks, objectives))
        time_history.append(elapsed())
    return ParetoRun(
        feasible_front(env, pop, ranks),
        path_length(seeded[0]),
        cap,
        hv_history,
        time_history,
        gen,
        evaluations,
        elapsed(),
        status,
    )
