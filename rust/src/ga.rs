//! The generation loop, the stopping rule and the run's statistics (Algorithm 1, steps 5–7).
//!
//! Twin: `gapath_rs.reference.ga`.

use std::f64::consts::PI;
use std::time::Instant;

use crate::blocking::Traffic;
use crate::config::Drive;
use crate::config::{Config, Method};
use crate::environment::Environment;
use crate::fitness::{cost, Costing};
use crate::geometry::{cmp_f64, P2};
use crate::metrics::{
    canonicalize, canonicalize_with, max_turn, path_length, smoothness, total_turning, travel_time,
};
use crate::operators::*;
pub use crate::outcome::{Field, RunResult, Status};
use crate::par::map_indexed;
use crate::rng::{streams, Stream};
use crate::roadmap::{roadmap_path_until, roadmap_tree};
use crate::timing;

/// Best individuals copied unchanged into the next generation.
pub const ELITE: usize = 2;
/// Method ours also stops once the best cost has improved by no more than `stop_tolerance` (relative)
/// over this many generations: the seeded best rarely moves, and waiting for the mean to meet it
/// costs whole generations of repairs.
pub const STALL_GENERATIONS: usize = 10;

/// A chromosome [S, p_0 … p_n, T] with its cost.
#[derive(Clone, Debug)]
pub struct Individual {
    pub path: Vec<P2>,
    pub cost: f64,
}

/// One planning problem: what every stage of a run reads (the environment, the ends, the method,
/// the validated settings and the seed of every stream).
#[derive(Clone, Copy)]
pub struct Problem<'a> {
    pub env: &'a Environment,
    pub start: P2,
    pub goal: P2,
    pub method: Method,
    pub cfg: &'a Config,
    pub seed: u64,
    /// Drivable paths: the fitness costs the smoothed path of this drive (`None`: the polyline).
    pub drive: Option<Drive>,
    /// Planning in time: the fitness costs a free path by its earliest arrival among these
    /// movers (`None`: by length).
    pub traffic: Option<&'a Traffic>,
    /// Asked between individuals and pairs: true when the run must stop at once (Ctrl-C). Such a
    /// run ends with status `Interrupted`.
    pub interrupt: Option<&'a (dyn Fn() -> bool + Sync)>,
}

impl<'a> Problem<'a> {
    /// A problem checked once, where it is made: the config's options, the drive the environment
    /// was built with against the config's turning radius and headings (reversing and the
    /// footprint are the environment's own), and both ends (inside the bounds, free). Errors name
    /// the option or the end. Not interrupted until [`Problem::interrupted_by`].
    pub fn new(
        env: &'a Environment,
        (start, goal): (P2, P2),
        method: Method,
        cfg: &'a Config,
        seed: u64,
        (drive, traffic): (Option<Drive>, Option<&'a Traffic>),
    ) -> Result<Problem<'a>, String> {
        cfg.validate()?;
        let asked = Drive::new(cfg.min_turn_radius, cfg.start_heading, cfg.goal_heading)?;
        let forward = |d: Option<Drive>| d.map(|d| d.with_reverse(None));
        if forward(asked) != forward(drive) {
            return Err(format!(
                "min_turn_radius: the environment was built for {drive:?}, the config asks for {asked:?}; build it with the config's min_turn_radius and headings"
            ));
        }
        env.check_endpoint(start, "start")?;
        env.check_endpoint(goal, "goal")?;
        Ok(Problem {
            env,
            start,
            goal,
            method,
            cfg,
            seed,
            drive,
            traffic,
            interrupt: None,
        })
    }

    /// This problem, stopped at once when `interrupt` says so (Ctrl-C).
    pub fn interrupted_by(self, interrupt: &'a (dyn Fn() -> bool + Sync)) -> Self {
        Problem {
            interrupt: Some(interrupt),
            ..self
        }
    }

    /// How the fitness costs a path here: the config's weights, the drive and the traffic.
    pub fn costing(&self) -> Costing<'a> {
        Costing {
            weights: self.cfg.weights,
            drive: self.drive,
            traffic: self.traffic,
            keep_lines: self.keeps_lines(),
        }
    }

    /// Whether waypoints on straight legs stay (method ours in time: places to wait; the
    /// paper's methods keep the paper's canonical path, and their twin).
    pub fn keeps_lines(&self) -> bool {
        self.method == Method::Ours && self.traffic.is_some()
    }

    /// Where the repairs take their detours: the paper's blob graphs for its methods, the prepared
    /// roadmap for method ours.
    pub fn detours(&self) -> Detours {
        if self.method == Method::Ours {
            Detours::Roadmap
        } else {
            Detours::Blob
        }
    }

    /// True when the run must wind down: its time limit has passed (counted from `started`) or it
    /// was interrupted. Breeding then copies the parents and the initial population takes straight
    /// chromosomes, so a limit holds within a generation, not only between generations.
    pub fn halted(&self, started: Instant) -> bool {
        self.cfg
            .time_limit_s
            .is_some_and(|t| started.elapsed().as_secs_f64() >= t)
            || self.interrupted()
    }

    /// True when `interrupt` says so.
    pub fn interrupted(&self) -> bool {
        self.interrupt.is_some_and(|f| f())
    }
}

/// The canonical form of `path` (see `metrics::canonicalize`).
fn canonical(path: &[P2], tol: f64) -> Vec<P2> {
    let mut c = Vec::with_capacity(path.len());
    canonicalize(path, tol, &mut c);
    c
}

/// The length of the canonical form of `path` (workspace units).
fn canonical_length(path: &[P2], tol: f64) -> f64 {
    path_length(&canonical(path, tol))
}

/// The length and total turning (radians) of a path's canonical form.
fn canonical_length_turning(path: &[P2], tol: f64) -> (f64, f64) {
    let c = canonical(path, tol);
    (path_length(&c), total_turning(&c))
}

/// Sorts the population best first: by cost, then by index (a fixed tie-break).
pub fn rank_order(pop: &[Individual]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..pop.len()).collect();
    order.sort_by(|&i, &j| cmp_f64(pop[i].cost, pop[j].cost).then(i.cmp(&j)));
    order
}

/// Mean cost, summed left to right in population order.
pub fn mean_cost(pop: &[Individual]) -> f64 {
    let mut s = 0.0;
    for ind in pop {
        s += ind.cost;
    }
    s / pop.len() as f64
}

/// The most length, as a share of the seed's, of one of ours's via-corner chromosomes.
pub const VIA_SLACK: f64 = 0.1;

/// How many corners per individual each of ours's shortest-path trees settles past its far end.
pub const VIA_EXTRA: usize = 2;

/// Method ours's generation 0 after its seeds (not the paper's): the via-corner chromosomes
/// [S, tree path to v, v, tree path from v, T] for the corners v settled in the shortest-path trees
/// from both ends ([`roadmap_tree`], grown to the ellipse d(S, v) + d(v, T) ≤ (1 + VIA_SLACK) · the
/// length of the first seed, the shortest path, and `VIA_EXTRA` corners per individual past the
/// far end), shortest first (ties: the lower corner), each once and none a seed, one per
/// individual left at most. Every edge is a roadmap edge: feasible without repairs. Empty without
/// seeds, when halted, when the shortest path is the straight line (no other turns less:
/// nothing to trade for), or on an environment with an exact engine whose roadmap caches no
/// edges (a map of more than `ROADMAP_CACHE_MAX` corners; no twin has an engine).
pub fn via_chromosomes(p: &Problem, seeded: &[Vec<P2>], started: Instant) -> Vec<Vec<P2>> {
    let (env, start, goal) = (p.env, p.start, p.goal);
    let Some(shortest) = seeded.first().filter(|s| s.len() > 2) else {
        return Vec::new();
    };
    if env.exact().is_some() && !env.caches_roadmap() {
        // A map's engine seeds and repairs, but its roadmap keeps no edges (too many corners):
        // each tree would test every settled corner's segments anew, seconds a run.
        return Vec::new();
    }
    let count = p.cfg.population_size.saturating_sub(seeded.len());
    let halted = || p.halted(started);
    let bound = (1.0 + VIA_SLACK) * path_length(shortest);
    let extra = VIA_EXTRA * p.cfg.population_size;
    let (Some(from_s), Some(from_t)) = (
        roadmap_tree(env, start, goal, bound, extra, &halted),
        roadmap_tree(env, goal, start, bound, extra, &halted),
    ) else {
        return Vec::new();
    };
    let mut via: Vec<(f64, u32)> = (from_s.settled.iter())
        .filter_map(|&(j, ds, _)| Some((ds + from_t.distance(j)?, j)))
        .filter(|&(length, _)| length <= bound)
        .collect();
    via.sort_by(|x, y| cmp_f64(x.0, y.0).then(x.1.cmp(&y.1)));
    let mut out: Vec<Vec<P2>> = Vec::new();
    for (_, j) in via {
        if out.len() >= count {
            break;
        }
        let mut path = vec![start];
        path.extend(from_s.path_to(env, j));
        let mut back = from_t.path_to(env, j);
        back.pop(); // v itself, already in
        path.extend(back.into_iter().rev());
        path.push(goal);
        if !seeded.contains(&path) && !out.contains(&path) {
            out.push(path);
        }
    }
    out
}

/// The initial population (generation 0), individual i drawing from stream (seed, 0, i, INIT).
/// Method ours puts its roadmap seeds first, then its via-corner chromosomes in turn (visibility
/// chromosomes when there are none, or when the shortest path is the straight line).
pub fn initial_population(p: &Problem, seeded: &[Vec<P2>], started: Instant) -> Vec<Individual> {
    let Problem {
        env,
        start,
        goal,
        method,
        cfg,
        seed,
        ..
    } = *p;
    let halted = || p.halted(started);
    let costing = p.costing();
    let via = via_chromosomes(p, seeded, started);
    let make = |i: usize| {
        let mut s = Stream::new(seed, 0, i as u64, streams::INIT);
        let path = match seeded.get(i) {
            Some(path) => path.clone(),
            None if !via.is_empty() => via[(i - seeded.len()) % via.len()].clone(),
            // Out of time: the straight chromosome costs nothing to build (repairs come later).
            None if p.halted(started) => vec![start, goal],
            _ if method == Method::Traditional => {
                random_chromosome(env, start, goal, cfg.n_waypoints, &mut s)
            }
            _ => visibility_chromosome(
                env,
                start,
                goal,
                cfg.n_waypoints,
                &mut s,
                p.detours(),
                &halted,
            ),
        };
        let c = cost(env, &costing, &path);
        Individual { path, cost: c }
    };
    map_indexed(cfg.population_size, make)
}

/// For method ours, the chromosomes [S, roadmap corners…, T] of the global shortest path and, when
/// the environment has a preferred clearance above its safety margin, of the shortest path that
/// keeps that clearance as a margin (so the GA starts from both ends of the trade-off); planning in
/// time, also the earliest route of [`timed_seed`] or, where it finds none, the roadmap's routes
/// around the movers' snapshots (`timing::snapshot_routes`, leaving room for one bred
/// individual). Empty for
/// the paper's methods, or when T cannot be reached. The flag is true when the roadmap *proves* T
/// unreachable: it found no path, was not cut short, and is complete here
/// ([`Environment::roadmap_complete`]).
pub fn roadmap_seeds(p: &Problem, started: Instant) -> (Vec<Vec<P2>>, bool) {
    let (env, start, goal) = (p.env, p.start, p.goal);
    if p.method != Method::Ours {
        return (Vec::new(), false);
    }
    let chromosome = |corners: Vec<P2>| {
        let mut path = Vec::with_capacity(corners.len() + 2);
        path.push(start);
        path.extend(corners);
        path.push(goal);
        path
    };
    let halted = || p.halted(started);
    let Some(shortest) = roadmap_path_until(env, start, goal, &halted) else {
        return (Vec::new(), !halted() && env.roadmap_complete());
    };
    let mut seeds = vec![chromosome(shortest)];
    if let Some(traffic) = p.traffic {
        // Planning in time: the earliest arrival through the roadmap's corners and a lattice
        // of wait points (safe intervals, exact waits), as a route the GA times as it times
        // every path; without one, the roadmap's routes around where the movers will be.
        if p.cfg.population_size > 1 {
            if let Some(route) = timed_seed(env, traffic, start, goal, &halted) {
                if !seeds.contains(&route) {
                    seeds.push(route);
                }
            }
        }
        // The snapshots' routes only where the exact search found no route (they cost more
        // than it on a map of dense movers, and it already passes behind them).
        let timed_found = seeds.len() > 1;
        let routes = if timed_found {
            Vec::new()
        } else {
            timing::snapshot_routes(
                env,
                &traffic.movers,
                start,
                goal,
                traffic.t0,
                timing::SNAPSHOTS,
            )
        };
        for r in routes {
            if seeds.len() >= p.cfg.population_size.saturating_sub(1) {
                break;
            }
            if !seeds.contains(&r) {
                seeds.push(r);
            }
        }
    }
    let pc = env.preferred_clearance;
    if pc > env.safety_margin && p.cfg.population_size > 1 {
        if let Some(corners) = env
            .wide()
            .filter(|w| w.point_free(start) && w.point_free(goal))
            .and_then(|w| roadmap_path_until(w, start, goal, &halted))
        {
            seeds.push(chromosome(corners));
        }
    }
    (seeds, false)
}

/// The population of straight chromosomes [S, T] (what a run reports when T is proven unreachable).
fn straight_population(p: &Problem) -> Vec<Individual> {
    let path = vec![p.start, p.goal];
    let c = cost(p.env, &p.costing(), &path);
    vec![Individual { path, cost: c }; p.cfg.population_size]
}

/// A warm-start population (replanning): individual i continues `previous[i % len]` with its ends
/// moved to the new start and goal; then, for the proposed method, its genes are repaired, its blocked
/// segments detoured and the path made taut, exactly as a new chromosome would be (stream INIT).
/// Method ours puts the new roadmap seeds in place of the first individuals.
pub fn warm_population(
    p: &Problem,
    previous: &[Vec<P2>],
    seeded: &[Vec<P2>],
    started: Instant,
) -> Vec<Individual> {
    let Problem {
        env,
        start,
        goal,
        method,
        cfg,
        seed,
        ..
    } = *p;
    let halted = || p.halted(started);
    let costing = p.costing();
    let make = |i: usize| {
        let mut s = Stream::new(seed, 0, i as u64, streams::INIT);
        if let Some(path) = seeded.get(i) {
            let c = cost(env, &costing, path);
            return Individual {
                path: path.clone(),
                cost: c,
            };
        }
        let old = &previous[i % previous.len()];
        let mut path = Vec::with_capacity(old.len().max(2));
        path.push(start);
        if old.len() > 2 {
            path.extend_from_slice(&old[1..old.len() - 1]);
        }
        path.push(goal);
        if method != Method::Traditional && !p.halted(started) {
            repair_genes(env, &mut path, &mut s);
            obstacle_avoidance(env, &mut path, p.detours(), &halted);
            tighten(env, &mut path, p.detours(), &halted);
        }
        let c = cost(env, &costing, &path);
        Individual { path, cost: c }
    };
    map_indexed(cfg.population_size, make)
}

/// Breeds pair k of generation `gen`: selection, crossover, then the method's operators on each child.
/// Returns the children (one when `one_child`) and the mutations applied.
pub fn breed_pair(
    p: &Problem,
    pop: &[Individual],
    order: &[usize],
    gen: u64,
    k: u64,
    one_child: bool,
    started: Instant,
) -> (Vec<Individual>, usize) {
    let Problem {
        env, method, cfg, ..
    } = *p;
    let mut s = Stream::new(p.seed, gen, k, streams::BREED);
    let halted = || p.halted(started);
    let costing = p.costing();
    let (i1, i2) = (rank_select(order, &mut s), rank_select(order, &mut s));
    if p.halted(started) {
        // Out of time: the parents go on as they are.
        let n = if one_child { 1 } else { 2 };
        return (
            [i1, i2].iter().take(n).map(|&i| pop[i].clone()).collect(),
            0,
        );
    }
    let p1 = &pop[i1].path;
    let p2 = &pop[i2].path;
    let (c1, c2) = if s.uniform() < cfg.crossover_rate {
        middle_crossover(p1, p2)
    } else {
        (p1.clone(), p2.clone())
    };
    let mut children = Vec::with_capacity(2);
    let mut mutations = 0;
    let n = if one_child { 1 } else { 2 };
    for mut path in [c1, c2].into_iter().take(n) {
        let c = match method {
            Method::Traditional => {
                mutations += uniform_mutation(env, &mut path, cfg.mutation_rate, &mut s);
                cost(env, &costing, &path)
            }
            Method::Proposed | Method::Ours => {
                repair_genes(env, &mut path, &mut s);
                obstacle_avoidance(env, &mut path, p.detours(), &halted);
                let mut f = Feasibility::of(env, &path);
                let mut c = Feasibility::cost(env, &costing, &path, f.blocked());
                mutations += shortest_path_mutation_tracked(
                    env,
                    &costing,
                    &mut path,
                    &mut c,
                    &mut f,
                    cfg.mutation_rate,
                    &mut s,
                );
                position_update_tracked(env, &costing, &mut path, &mut c, &mut f, &mut s);
                c
            }
        };
        children.push(Individual { path, cost: c });
    }
    (children, mutations)
}

/// The route of [`crate::sipp`]'s earliest arrival from start to goal through the roadmap's
/// corners and the wait points of [`seed_lattice`], within [`SEED_EXPANSIONS`] states and
/// [`SEED_HORIZON_DIAGS`] diagonals' driving time; `None` when it finds none by then (or `halted`
/// says stop).
fn timed_seed(
    env: &Environment,
    traffic: &Traffic,
    start: P2,
    goal: P2,
    halted: &dyn Fn() -> bool,
) -> Option<Vec<P2>> {
    let speed = traffic.pace.speed;
    let horizon = traffic.t0 + SEED_HORIZON_DIAGS * env.diag / speed;
    let waits = seed_lattice(env);
    let mut search = crate::sipp::Sipp::new(
        env,
        &traffic.movers,
        (start, goal),
        (&waits, true),
        speed,
        horizon,
    );
    search.max_expansions = SEED_EXPANSIONS;
    search.stay = traffic.pace.stay;
    search.search(traffic.t0, halted).flatten().map(|t| t.path)
}

/// The timed seed's wait points beside the corners: the free points of a square lattice one
/// robot diameter apart (a point robot: 1/64 of the diagonal; coarser where that would pass
/// [`SEED_LATTICE_MAX`] points), centred in the bounds, row by row. Among dense movers the
/// corners alone leave too few places to let one pass.
pub fn seed_lattice(env: &Environment) -> Vec<P2> {
    let [x0, y0, x1, y1] = env.bounds;
    let mut spacing = if env.point_robot() {
        env.diag / 64.0
    } else {
        2.0 * env.radius
    };
    let cells = (x1 - x0) * (y1 - y0) / (spacing * spacing);
    if cells > SEED_LATTICE_MAX as f64 {
        spacing *= (cells / SEED_LATTICE_MAX as f64).sqrt();
    }
    crate::sipp::lattice(env, spacing)
}

/// The most lattice points the timed seed waits at.
pub const SEED_LATTICE_MAX: usize = 4096;

/// States the timed seed's search expands at most (a plan in time must not wait on it).
pub const SEED_EXPANSIONS: usize = 200_000;
/// The timed seed's horizon: this many times the diagonal's driving time after the start.
pub const SEED_HORIZON_DIAGS: f64 = 20.0;

/// Method ours, planning in time: the best individual after [`timing::POLISH_TRIES`] tries of the
/// timing's local search on its arrival (`timing::refine`, stream (seed, 0, 0, TIMING)), kept
/// when its cost is lower. The GA's rank selection converges before it has tuned where a path
/// passes behind a mover; small moves tried one at a time do that.
fn polish_in_time(
    env: &Environment,
    traffic: &Traffic,
    best: Individual,
    costing: &Costing,
    seed: u64,
) -> Individual {
    let Some(timed) = crate::sipp::time_path(env, traffic, &best.path, traffic.t0) else {
        return best;
    };
    let refined = timing::refine(
        env,
        traffic,
        timed,
        traffic.t0,
        (timing::POLISH_TRIES, seed),
    );
    let c = cost(env, costing, &refined.path);
    if c < best.cost {
        Individual {
            path: refined.path,
            cost: c,
        }
    } else {
        best
    }
}

/// The most length, as a share of the query's shortest, that ours trades for less turning (see
/// [`query_weights`]).
pub const TRADE_MAX: f64 = 0.005;

/// Method ours's weights for a query whose shortest path (its seed) is `shortest` long and turns
/// `turning` radians in all, in a workspace of diagonal `diag`:
/// - the smoothness weight times shortest / diag when the query is shorter than the diagonal.
///   Eq. 1 weighs length by λ/D, so on a short query of a large map its length term hardly moves
///   and turning buys several percent of length; scaled, a radian of turning is worth the share of
///   the query's length it is worth on a query as long as the diagonal;
/// - and at most TRADE_MAX · π · λ · shortest / (D · turning): then even a path that does not turn
///   at all costs more than the seed once it is TRADE_MAX longer than it, so ours's best (never
///   worse than the seed) is at most that much longer than the shortest path.
///
/// None: the weights as given.
pub fn query_weights(
    weights: &[f64; 4],
    shortest: f64,
    turning: f64,
    diag: f64,
) -> Option<[f64; 4]> {
    if !(shortest.is_finite() && shortest > 0.0) {
        return None;
    }
    let mut w = *weights;
    if shortest < diag {
        w[1] *= shortest / diag;
    }
    if w[0] > 0.0 && turning > 0.0 {
        let cap = TRADE_MAX * PI * w[0] * shortest / (diag * turning);
        if w[1] > cap {
            w[1] = cap;
        }
    }
    (w != *weights).then_some(w)
}

/// Why a run stops before breeding generation `gen + 1` other than by converging: a proven
/// unreachable goal, the generation limit, Ctrl-C or the time limit (in that order).
fn limit_reached(p: &Problem, unreachable: bool, gen: usize, t0: Instant) -> Option<Status> {
    let cfg = p.cfg;
    if unreachable {
        Some(Status::NoFeasiblePath)
    } else if gen >= cfg.max_generations {
        Some(Status::MaxGenerations)
    } else if p.interrupted() {
        Some(Status::Interrupted)
    } else if cfg
        .time_limit_s
        .is_some_and(|t| t0.elapsed().as_secs_f64() >= t)
    {
        Some(Status::TimeLimit)
    } else {
        None
    }
}

/// Generation `gen`: the `elite` best of `pop` (ranked by `order`) kept, the rest bred pair by
/// pair (on rayon's threads once that pays, each pair from its own streams), and the mutations
/// it applied.
fn next_generation(
    p: &Problem,
    pop: &[Individual],
    order: &[usize],
    elite: usize,
    gen: usize,
    t0: Instant,
) -> (Vec<Individual>, usize) {
    let n_children = p.cfg.population_size - elite;
    let n_pairs = n_children.div_ceil(2);
    let breed = |k: usize| {
        let one = 2 * k + 1 == n_children;
        breed_pair(p, pop, order, gen as u64, k as u64, one, t0)
    };
    let bred: Vec<(Vec<Individual>, usize)> = map_indexed(n_pairs, breed);
    let mut next: Vec<Individual> = order[..elite].iter().map(|&i| pop[i].clone()).collect();
    let mut mutations = 0;
    for (children, m) in bred {
        mutations += m;
        next.extend(children);
    }
    (next, mutations)
}

/// Runs the GA on `p` from a fresh population, or warm-started from `previous` (a former run's
/// final population, see [`warm_population`]). The config must have been validated. Method ours
/// costs with [`query_weights`] once its seed is known.
pub fn run(p: &Problem, previous: Option<&[Vec<P2>]>) -> RunResult {
    let Problem {
        env, method, cfg, ..
    } = *p;
    let t0 = Instant::now();
    let n = cfg.population_size;
    let elite = ELITE.min(n - 1);
    let (seeded, unreachable) = roadmap_seeds(p, t0);
    let (seed_length, seed_turning, seed_time_s) = match seeded.first() {
        Some(s) => {
            let (length, turning) = canonical_length_turning(s, env.tol);
            (length, turning, t0.elapsed().as_secs_f64())
        }
        None => (f64::INFINITY, 0.0, f64::INFINITY),
    };
    let query_scaled;
    let query_problem;
    let p = match query_weights(&cfg.weights, seed_length, seed_turning, env.diag) {
        Some(weights) => {
            query_scaled = Config {
                weights,
                ..cfg.clone()
            };
            query_problem = Problem {
                cfg: &query_scaled,
                ..*p
            };
            &query_problem
        }
        None => p,
    };
    let cfg = p.cfg;
    let mut pop = match previous {
        // Proven unreachable (method ours): nothing to breed, straight chromosomes to report.
        _ if unreachable => straight_population(p),
        Some(prev) if !prev.is_empty() => warm_population(p, prev, &seeded, t0),
        _ => initial_population(p, &seeded, t0),
    };
    let mut best_history = Vec::new();
    let mut mean_history = Vec::new();
    let mut best_length_history = Vec::new();
    let mut time_history = Vec::new();
    let mut mutations = 0;
    let mut gen = 0usize;
    let (order, status) = loop {
        let order = rank_order(&pop);
        let best = pop[order[0]].cost;
        let mean = mean_cost(&pop);
        best_history.push(best);
        mean_history.push(mean);
        best_length_history.push(canonical_length(&pop[order[0]].path, env.tol));
        time_history.push(t0.elapsed().as_secs_f64());
        // In time, a best with no schedule is no solution either (its cost carries the penalty).
        let feasible = || {
            let path = &pop[order[0]].path;
            env.count_infeasible(path) == 0
                && p.traffic.map_or(true, |t| {
                    // Timed as the cost timed it: on the canonical path.
                    let mut canonical = Vec::new();
                    canonicalize_with(path, env.tol, !p.keeps_lines(), &mut canonical);
                    !t.arrival_length(env, &canonical, 0.0).1
                })
        };
        let stalled = method == Method::Ours
            && gen >= STALL_GENERATIONS
            && best_history[gen - STALL_GENERATIONS] - best <= cfg.stop_tolerance * best.abs();
        // "A solution is found when the best fitness meets the average": only a feasible best is one.
        if mean - best <= cfg.stop_tolerance * best.abs() && feasible() {
            break (order, Status::Converged);
        }
        if stalled && feasible() {
            break (order, Status::Stalled);
        }
        if let Some(status) = limit_reached(p, unreachable, gen, t0) {
            break (order, status);
        }
        gen += 1;
        let (next, m) = next_generation(p, &pop, &order, elite, gen, t0);
        mutations += m;
        pop = next;
    };
    let mut best = pop[order[0]].clone();
    if method == Method::Ours && !p.halted(t0) {
        if let Some(traffic) = p.traffic {
            best = polish_in_time(env, traffic, best, &p.costing(), p.seed);
        }
    }
    let mut path = Vec::with_capacity(best.path.len());
    canonicalize_with(&best.path, env.tol, !p.keeps_lines(), &mut path);
    let infeasible = env.count_infeasible(&path);
    // Stopped by its limit or by Ctrl-C, a run says so even without a feasible path: it did not
    // end its search, and `no_feasible_path` would read as "the goal cannot be reached".
    let status = match status {
        Status::TimeLimit | Status::Interrupted => status,
        _ if infeasible > 0 => Status::NoFeasiblePath,
        _ => status,
    };
    // The figures of the path's geometry, on its canonical form (a wait point turns by 0).
    let kept;
    let shape: &[P2] = if p.keeps_lines() {
        kept = canonical(&path, env.tol);
        &kept
    } else {
        &path
    };
    RunResult {
        length: path_length(shape),
        smoothness: smoothness(shape),
        total_turning: total_turning(shape),
        max_turn: max_turn(shape),
        travel_time: travel_time(shape, cfg.max_speed, cfg.max_turn_rate),
        infeasible_segments: infeasible,
        clearance: env.clearance(&path),
        cost: best.cost,
        path,
        generations: gen,
        mutations,
        best_history,
        mean_history,
        best_length_history,
        seed_length,
        seed_time_s,
        time_history,
        elapsed_s: t0.elapsed().as_secs_f64(),
        status,
        population: pop.into_iter().map(|ind| ind.path).collect(),
    }
}

#[cfg(test)]
mod tests;
