"""The generation loop, the stopping rule and the run's statistics (Algorithm 1, steps 5-7).

Twin: ``rust/src/ga.rs``, except where method ours plans in time: the core also seeds it with
the earliest arrival of its safe-interval search (``rust/src/sipp.rs``, no twin), so timed runs
of method ours are judged (closed-form and sampled clearance in time), not compared.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field
from typing import Any, List, Optional, Sequence, Tuple

from . import rng
from .environment import Environment
from .fitness import cost
from .geometry import Point
from .metrics import canonical, max_turn, path_length, smoothness, total_turning, travel_time
from .operators import (
    BLOB,
    ROADMAP,
    middle_crossover,
    obstacle_avoidance,
    position_update,
    random_chromosome,
    rank_select,
    repair_genes,
    shortest_path_mutation,
    tighten,
    uniform_mutation,
    visibility_chromosome,
)
from .roadmap import roadmap_path, roadmap_tree

ELITE = 2
#: Method ours also stops once the best cost improved by no more than stop_tolerance (relative) over
#: this many generations.
STALL_GENERATIONS = 10


@dataclass
class Individual:
    """A chromosome [S, p_0 ... p_n, T] (workspace units) with its cost (Eq. 1)."""

    path: List[Point]
    cost: float


@dataclass(frozen=True)
class Problem:
    """One planning problem: what every stage of a run reads. ``cfg`` is a validated Config; ``seed``
    keys every random stream of the run."""

    env: Environment
    start: Point
    goal: Point
    method: str
    cfg: Any
    seed: int

    def detours(self) -> str:
        """Where the repairs take their detours: the paper's blob graphs for its methods, the
        prepared roadmap for method ours (``operators.ROADMAP``)."""
        return ROADMAP if self.method == "ours" else BLOB


@dataclass
class RunResult:
    """The outcome of one run; the fields of ``gapath_rs.PlanResult`` (which documents them) plus
    the final population's paths."""

    path: List[Point]
    cost: float
    length: float
    smoothness: float
    total_turning: float
    max_turn: float
    travel_time: float
    infeasible_segments: int
    clearance: float
    generations: int
    mutations: int
    best_history: List[float] = field(default_factory=list)
    mean_history: List[float] = field(default_factory=list)
    best_length_history: List[float] = field(default_factory=list)
    seed_length: float = math.inf
    seed_time_s: float = math.inf
    time_history: List[float] = field(default_factory=list)
    elapsed_s: float = 0.0
    status: str = ""
    population: List[List[Point]] = field(default_factory=list)


def rank_order(pop: Sequence[Individual]) -> List[int]:
    """Best first: by cost, then by index."""
    return sorted(range(len(pop)), key=lambda i: (pop[i].cost, i))


def mean_cost(pop: Sequence[Individual]) -> float:
    """Mean cost, summed left to right in population order."""
    s = 0.0
    for ind in pop:
        s += ind.cost
    return s / float(len(pop))


def roadmap_seeds(p: Problem) -> Tuple[List[List[Point]], bool]:
    """Method ours: the chromosome [S, roadmap corners..., T] of the global shortest path (the
    core also seeds, with a preferred clearance, the shortest path that keeps it as a margin).
    Empty for the paper's methods, or when T cannot be reached.
    The flag is true when the roadmap proves T unreachable (no path, and the roadmap is complete
    here: ``Environment.roadmap_complete``)."""
    env, start, goal = p.env, p.start, p.goal
    if p.method != "ours":
        return [], False
    shortest = roadmap_path(env, start, goal)
    if shortest is None:
        return [], env.roadmap_complete()
    return [[start] + shortest + [goal]], False


def straight_population(p: Problem) -> List[Individual]:
    """The population of straight chromosomes [S, T] (what a run reports when T is proven
    unreachable)."""
    path = [p.start, p.goal]
    c = cost(p.env, p.cfg.weights, path)
    return [Individual(list(path), c) for _ in range(p.cfg.population_size)]


#: The most length, as a share of the seed's, of one of ours's via-corner chromosomes.
VIA_SLACK = 0.1
#: How many corners per individual each of ours's shortest-path trees settles past its far end.
VIA_EXTRA = 2


def via_chromosomes(p: Problem, seeded: List[List[Point]]) -> List[List[Point]]:
    """Method ours's generation 0 after its seeds (not the paper's): the via-corner chromosomes
    [S, tree path to v, v, tree path from v, T] for the corners v settled in the shortest-path trees
    from both ends (``roadmap_tree``, grown to the ellipse d(S, v) + d(v, T) <= (1 + VIA_SLACK) *
    the length of the first seed, the shortest path, and VIA_EXTRA corners per individual past the
    far end), shortest first (ties: the lower corner), each once and none a seed, one per
    individual left at most. Every edge is a roadmap edge: feasible without repairs. Empty without
    seeds or when the shortest path is the straight line (no other turns less: nothing to trade
    for)."""
    env, start, goal = p.env, p.start, p.goal
    if not seeded or len(seeded[0]) <= 2:
        return []
    count = max(p.cfg.population_size - len(seeded), 0)
    bound = (1.0 + VIA_SLACK) * path_length(seeded[0])
    extra = VIA_EXTRA * p.cfg.population_size
    from_s = roadmap_tree(env, start, goal, bound, extra)
    from_t = roadmap_tree(env, goal, start, bound, extra)
    if from_s is None or from_t is None:
        return []
    via = []
    for j, ds, _ in from_s.settled:
        dt = from_t.distance(j)
        if dt is not None and ds + dt <= bound:
            via.append((ds + dt, j))
    via.sort()
    out: List[List[Point]] = []
    for _, j in via:
        if len(out) >= count:
            break
        back = from_t.path_to(j)[:-1]  # v itself, already in
        path = [start] + from_s.path_to(j) + back[::-1] + [goal]
        if path not in seeded and path not in out:
            out.append(path)
    return out


def initial_population(p: Problem, seeded: List[List[Point]]) -> List[Individual]:
    """Generation 0, individual i drawing from stream (seed, 0, i, INIT): random chromosomes for the
    traditional GA, visibility chromosomes (Alg. 1 step 2) otherwise; method ours puts its roadmap
    seeds in place of the first individuals, then its via-corner chromosomes in turn (visibility
    chromosomes when there are none, or when the shortest path is the straight line)."""
    env, start, goal, method, cfg, seed = p.env, p.start, p.goal, p.method, p.cfg, p.seed
    via = via_chromosomes(p, seeded)
    pop = []
    for i in range(cfg.population_size):
        s = rng.Stream(seed, 0, i, rng.INIT)
        if i < len(seeded):
            path = list(seeded[i])
        elif via:
            path = list(via[(i - len(seeded)) % len(via)])
        elif method == "traditional":
            path = random_chromosome(env, start, goal, cfg.n_waypoints, s)
        else:
            path = visibility_chromosome(env, start, goal, cfg.n_waypoints, s, p.detours())
        pop.append(Individual(path, cost(env, cfg.weights, path)))
    return pop


def warm_population(p: Problem, previous, seeded: List[List[Point]]) -> List[Individual]:
    """Replanning: individual i continues previous[i % len] with its ends moved to the new start and
    goal; for the proposed method its genes are repaired, blocked segments detoured, path made taut.
    Method ours puts the new roadmap seeds in place of the first individuals."""
    env, start, goal, method, cfg, seed = p.env, p.start, p.goal, p.method, p.cfg, p.seed
    pop = []
    for i in range(cfg.population_size):
        s = rng.Stream(seed, 0, i, rng.INIT)
        if i < len(seeded):
            pop.append(Individual(list(seeded[i]), cost(env, cfg.weights, seeded[i])))
            continue
        old = previous[i % len(previous)]
        path = [start] + [tuple(q) for q in old[1:-1]] + [goal]
        if method != "traditional":
            repair_genes(env, path, s)
            obstacle_avoidance(env, path, p.detours())
            tighten(env, path, p.detours())
        pop.append(Individual(path, cost(env, cfg.weights, path)))
    return pop


def breed_pair(
    p: Problem, pop, order, gen: int, k: int, one_child: bool
) -> Tuple[List[Individual], int]:
    """Pair k of generation gen: rank selection, middle crossover, then the method's operators on
    each child (one when ``one_child``); returns the children and the mutations applied."""
    env, method, cfg = p.env, p.method, p.cfg
    s = rng.Stream(p.seed, gen, k, rng.BREED)
    i1, i2 = rank_select(order, s), rank_select(order, s)
    p1 = pop[i1].path
    p2 = pop[i2].path
    if s.uniform() < cfg.crossover_rate:
        c1, c2 = middle_crossover(p1, p2)
    else:
        c1, c2 = list(p1), list(p2)
    children = []
    mutations = 0
    for path in [c1, c2][: 1 if one_child else 2]:
        if method == "traditional":
            mutations += uniform_mutation(env, path, cfg.mutation_rate, s)
            c = cost(env, cfg.weights, path)
        else:
            repair_genes(env, path, s)
            obstacle_avoidance(env, path, p.detours())
            c = cost(env, cfg.weights, path)
            c, m = shortest_path_mutation(env, cfg.weights, path, c, cfg.mutation_rate, s)
            mutations += m
            c = position_update(env, cfg.weights, path, c, s)
        children.append(Individual(path, c))
    return children, mutations


#: The most length, as a share of the query's shortest, that ours trades for less turning.
TRADE_MAX = 0.005


def query_weights(
    weights, shortest: float, turning: float, diag: float
) -> Optional[Tuple[float, ...]]:
    """Method ours's weights for a query whose shortest path (its seed) is ``shortest`` long and
    turns ``turning`` radians, in a workspace of diagonal ``diag``: the smoothness weight times
    shortest / diag when the query is shorter than the diagonal (Eq. 1 weighs length by λ/D, so on
    a short query of a large map turning buys several percent of length), and at most
    TRADE_MAX·π·λ·shortest / (D·turning), so that ours's best is at most TRADE_MAX longer than
    the seed. None: as given."""
    if not (math.isfinite(shortest) and shortest > 0.0):
        return None
    w = list(weights)
    if shortest < diag:
        w[1] *= shortest / diag
    if w[0] > 0.0 and turning > 0.0:
        cap = TRADE_MAX * math.pi * w[0] * shortest / (diag * turning)
        if w[1] > cap:
            w[1] = cap
    return tuple(w) if w != list(weights) else None


def limit_reached(p: Problem, unreachable: bool, gen: int, t0: float) -> Optional[str]:
    """Why a run stops before breeding generation gen + 1 other than by converging: a proven
    unreachable goal, the generation limit or the time limit (in that order). The oracle looks at
    its time limit here only, between generations (the core also within one: a run the limit cuts
    short is not reproducible, so there is nothing to compare). Ctrl-C: KeyboardInterrupt."""
    cfg = p.cfg
    if unreachable:
        return "no_feasible_path"
    if gen >= cfg.max_generations:
        return "max_generations"
    if cfg.time_limit_s is not None and time.perf_counter() - t0 >= cfg.time_limit_s:
        return "time_limit"
    return None


def next_generation(
    p: Problem, pop: List[Individual], order: List[int], elite: int, gen: int
) -> Tuple[List[Individual], int]:
    """Generation gen: the elite best of pop (ranked by order) kept, the rest bred pair by pair,
    and the mutations it applied."""
    n_children = p.cfg.population_size - elite
    n_pairs = (n_children + 1) // 2
    nxt = [Individual(list(pop[i].path), pop[i].cost) for i in order[:elite]]
    mutations = 0
    for k in range(n_pairs):
        children, m = breed_pair(p, pop, order, gen, k, 2 * k + 1 == n_children)
        mutations += m
        nxt.extend(children)
    return nxt, mutations


def run(p: Problem, previous=None) -> RunResult:
    """The GA on ``p`` from a fresh population, or warm-started from ``previous`` (a former run's
    final population); the final population is ``result.population``."""
    env, method, cfg = p.env, p.method, p.cfg
    t0 = time.perf_counter()
    n = cfg.population_size
    elite = min(ELITE, n - 1)
    seeded, unreachable = roadmap_seeds(p)
    seed_length, seed_turning, seed_time_s = math.inf, 0.0, math.inf
    if seeded:
        seed_path = canonical(seeded[0], env.tol)
        seed_length, seed_turning = path_length(seed_path), total_turning(seed_path)
        seed_time_s = time.perf_counter() - t0
    weights = query_weights(cfg.weights, seed_length, seed_turning, env.diag)
    if weights is not None:
        cfg = dataclasses.replace(cfg, weights=weights)
        p = dataclasses.replace(p, cfg=cfg)
    if unreachable:  # proven unreachable (method ours): nothing to breed
        pop = straight_population(p)
    elif previous:
        pop = warm_population(p, previous, seeded)
    else:
        pop = initial_population(p, seeded)
    best_history: List[float] = []
    mean_history: List[float] = []
    best_length_history: List[float] = []
    time_history: List[float] = []
    mutations = 0
    gen = 0
    while True:
        order = rank_order(pop)
        best = pop[order[0]].cost
        mean = mean_cost(pop)
        best_history.append(best)
        mean_history.append(mean)
        best_length_history.append(path_length(canonical(pop[order[0]].path, env.tol)))
        time_history.append(time.perf_counter() - t0)
        # "A solution is found when the best fitness meets the average": only a feasible best is one.
        if (
            mean - best <= cfg.stop_tolerance * abs(best)
            and env.count_infeasible(pop[order[0]].path) == 0
        ):
            status = "converged"
            break
        if (
            method == "ours"
            and gen >= STALL_GENERATIONS
            and best_history[gen - STALL_GENERATIONS] - best <= cfg.stop_tolerance * abs(best)
            and env.count_infeasible(pop[order[0]].path) == 0
        ):
            status = "stalled"
            break
        stop = limit_reached(p, unreachable, gen, t0)
        if stop is not None:
            status = stop
            break
        gen += 1
        pop, m = next_generation(p, pop, order, elite, gen)
        mutations += m
    best_ind = pop[order[0]]
    path = canonical(best_ind.path, env.tol)
    infeasible = env.count_infeasible(path)
    # Stopped by its limit, a run says so even without a feasible path.
    if infeasible > 0 and status != "time_limit":
        status = "no_feasible_path"
    return RunResult(
        path=path,
        cost=best_ind.cost,
        length=path_length(path),
        smoothness=smoothness(path),
        total_turning=total_turning(path),
        max_turn=max_turn(path),
        travel_time=travel_time(path, cfg.max_speed, cfg.max_turn_rate),
        infeasible_segments=infeasible,
        clearance=env.clearance(path),
        generations=gen,
        mutations=mutations,
        best_history=best_history,
        mean_history=mean_history,
        best_length_history=best_length_history,
        seed_length=seed_length,
        seed_time_s=seed_time_s,
        time_history=time_history,
        elapsed_s=time.perf_counter() - t0,
        status=status,
        population=[ind.path for ind in pop],
    )
