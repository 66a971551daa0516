//! Multi-objective planning: the Pareto front of length × turning × clearance, by NSGA-II
//! (Deb et al. 2002: non-dominated sorting, crowding distance, binary tournaments, parents and
//! children competing for survival) over the paper's chromosomes, with its repairs as variation.
//!
//! Twin none: not the paper's planner. `tests/test_pareto.py` judges its fronts (dominance,
//! shapely's clearance, the objectives recomputed, pymoo's hypervolume).
//!
//! Objectives, all minimised, on the canonical path: `length` ÷ the roadmap's shortest length,
//! total `turning` ÷ π, and −min(`clearance`, C) / C with the clearance measured from
//! obstacles and the bounds ([`Environment::clearance_capped`]). Constraint: the number of
//! infeasible segments (feasible paths dominate infeasible ones, fewer infeasible segments
//! dominate more). The initial population holds the roadmap's shortest path and the shortest paths
//! that keep a ladder of clearances (each an exact roadmap query), so the front's ends are right
//! from generation 0.

use std::f64::consts::PI;
use std::time::Instant;

use crate::config::Config;
pub use crate::dominance::{
    crowding_distance, dominates, fronts_until, non_dominated_fronts, select, tournament, Scored,
};
use crate::environment::Environment;
use crate::geometry::{cmp_f64, dist, P2};
use crate::hypervolume::hypervolume;
use crate::metrics::{canonicalize, max_turn, path_length, smoothness, total_turning};
use crate::operators::{
    middle_crossover, obstacle_avoidance, repair_genes, visibility_chromosome, Detours, AROUND_REL,
    MUTATION_STEP_REL, POSITION_STEP_REL,
};
use crate::par::map_indexed;
use crate::rng::{streams, Stream};
use crate::roadmap::roadmap_path_until;

/// The objectives by name, in the order of [`Scored::f`].
pub const OBJECTIVES: [&str; 3] = ["length", "turning", "clearance"];
/// The hypervolume's reference point, per objective (1.3 × the shortest length, 3π of turning, no
/// clearance).
pub const REFERENCE_POINT: [f64; 3] = [1.3, 3.0, 0.0];
/// The ideal point the hypervolume is normalised against: the box from it to [`REFERENCE_POINT`]
/// has volume 1 after normalisation.
pub const IDEAL_POINT: [f64; 3] = [1.0, 0.0, -1.0];
/// The default clearance cap C, relative to the workspace's shorter side.
pub const CLEARANCE_CAP_REL: f64 = 0.1;
/// The default number of clearance levels seeded.
pub const CLEARANCE_LEVELS: usize = 16;
/// Roadmap queries of the bisection for the largest clearance a path can keep (its error: 2^-12
/// of the bound).
pub const BISECTION_STEPS: usize = 12;
/// Clearance levels seeded at most (each is an environment and a roadmap query).
pub const MAX_CLEARANCE_LEVELS: usize = 64;
/// The run stops once the hypervolume has grown by no more than `stop_tolerance` (relative) over
/// this many generations.
pub const STALL_GENERATIONS: usize = 20;
/// The smallest factor a mutation's step is scaled by (drawn log-uniformly in [this, 1]).
pub const MIN_STEP_SCALE: f64 = 0.01;

/// Which objectives and how clearance is capped; [`ParetoOptions::new`] checks them.
#[derive(Clone, Debug, PartialEq)]
pub struct ParetoOptions {
    /// Indices into [`OBJECTIVES`], in the caller's order, without repeats.
    pub objectives: Vec<usize>,
    /// C: clearances at or above it count as C (workspace units; > 0).
    pub clearance_cap: f64,
    /// Clearance levels seeded: C_e·j / levels for j = 1..=levels (0: only the shortest path).
    pub clearance_levels: usize,
}

impl ParetoOptions {
    /// The options for `names` (objective names), `cap` (`None`: [`CLEARANCE_CAP_REL`] of the
    /// shorter side of `bounds`) and `levels`; errors name the option.
    pub fn new(
        names: &[String],
        cap: Option<f64>,
        levels: usize,
        bounds: [f64; 4],
    ) -> Result<Self, String> {
        if names.is_empty() {
            return Err(format!(
                "objectives: give at least one of {OBJECTIVES:?}, got none"
            ));
        }
        let mut objectives = Vec::with_capacity(names.len());
        for n in names {
            let Some(k) = OBJECTIVES.iter().position(|o| o == n) else {
                return Err(format!(
                    "objectives: unknown objective {n:?}; expected some of {OBJECTIVES:?}"
                ));
            };
            if objectives.contains(&k) {
                return Err(format!("objectives: {n:?} is given twice"));
            }
            objectives.push(k);
        }
        let side = (bounds[2] - bounds[0]).min(bounds[3] - bounds[1]);
        let clearance_cap = cap.unwrap_or(CLEARANCE_CAP_REL * side);
        if !(clearance_cap.is_finite() && clearance_cap > 0.0) {
            return Err(format!(
                "clearance_cap: must be finite and > 0 (workspace units), got {clearance_cap}"
            ));
        }
        if levels > MAX_CLEARANCE_LEVELS {
            return Err(format!(
                "clearance_levels: at most {MAX_CLEARANCE_LEVELS}, got {levels}"
            ));
        }
        Ok(ParetoOptions {
            objectives,
            clearance_cap,
            clearance_levels: levels,
        })
    }
}

/// One multi-objective problem: the environment, the ends, the GA settings (population, generations,
/// rates, `n_waypoints` as the most interior waypoints an insertion may reach, time limit,
/// `stop_tolerance` for the stall stop), the options and the seed.
#[derive(Clone, Copy)]
pub struct ParetoProblem<'a> {
    pub env: &'a Environment,
    pub start: P2,
    pub goal: P2,
    pub cfg: &'a Config,
    pub options: &'a ParetoOptions,
    pub seed: u64,
    /// Asked between individuals: true when the run must stop at once (Ctrl-C).
    pub interrupt: Option<&'a (dyn Fn() -> bool + Sync)>,
}

impl ParetoProblem<'_> {
    fn halted(&self, started: Instant) -> bool {
        self.cfg
            .time_limit_s
            .is_some_and(|t| started.elapsed().as_secs_f64() >= t)
            || self.interrupt.is_some_and(|f| f())
    }
}

/// Why a multi-objective run stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParetoStatus {
    /// The hypervolume stopped growing ([`STALL_GENERATIONS`]).
    Stalled,
    MaxGenerations,
    TimeLimit,
    Interrupted,
    /// The roadmap found no path from start to goal: the front is empty.
    NoFeasiblePath,
}

impl ParetoStatus {
    pub fn name(self) -> &'static str {
        match self {
            ParetoStatus::Stalled => "stalled",
            ParetoStatus::MaxGenerations => "max_generations",
            ParetoStatus::TimeLimit => "time_limit",
            ParetoStatus::Interrupted => "interrupted",
            ParetoStatus::NoFeasiblePath => "no_feasible_path",
        }
    }
}

/// A path of the final front with its objectives and metrics.
#[derive(Clone, Debug)]
pub struct Member {
    /// The canonical path, start to goal (workspace units).
    pub path: Vec<P2>,
    /// All three objective values, in the order of [`OBJECTIVES`] (whichever were optimised).
    pub f: [f64; 3],
    pub length: f64,
    /// Mean turning angle, radians.
    pub smoothness: f64,
    pub total_turning: f64,
    pub max_turn: f64,
    /// Smallest distance from the robot's disc to an obstacle or the bounds, uncapped (units).
    pub clearance: f64,
}

/// The outcome of a multi-objective run.
#[derive(Clone, Debug)]
pub struct ParetoRun {
    /// The feasible non-dominated paths of the final population, by objective values (length
    /// first); empty without a feasible path.
    pub front: Vec<Member>,
    /// The roadmap's shortest length (the length objective's unit), 0 when there is none.
    pub shortest_length: f64,
    pub clearance_cap: f64,
    /// Normalised hypervolume of the feasible first front, generations 0 ..= generations.
    pub hypervolume_history: Vec<f64>,
    /// Seconds since the start when each generation had been selected (machine-dependent).
    pub time_history: Vec<f64>,
    pub generations: usize,
    /// Paths scored (initial population and children).
    pub evaluations: usize,
    pub elapsed_s: f64,
    pub status: ParetoStatus,
}

/// The objective values of `path` (made canonical in place) with its infeasible segments.
pub fn score(env: &Environment, mut path: Vec<P2>, shortest: f64, cap: f64) -> Scored {
    let mut c = Vec::with_capacity(path.len());
    canonicalize(&path, env.tol, &mut c);
    std::mem::swap(&mut path, &mut c);
    let f = [
        path_length(&path) / shortest,
        total_turning(&path) / PI,
        -env.clearance_capped(&path, cap) / cap,
    ];
    let violation = env.count_infeasible(&path);
    Scored { path, f, violation }
}

/// Mutation of a child: each interior gene, with probability `mutation_rate` (one gene at random
/// when none is drawn, so that no child is a mere copy), moves by one of three draws — a uniform
/// step (the paper's mutation, half-width 5% of the diagonal), the position update of Eq. 7–8
/// (along the directions to its neighbours, up to 1%), or a point near a corner of its nearest
/// obstacle (the shortest-path mutation's draw, within 2%) — each scaled by a factor drawn
/// log-uniformly in [`MIN_STEP_SCALE`, 1], so that fine moves fill the front between coarse ones.
/// The moves are not selected by any cost: each child is judged by the front. Then, each with
/// probability `mutation_rate`, a waypoint is inserted near the middle of a random leg (up to
/// `n_waypoints` interior points) and one whose neighbours see each other is dropped. Returns the
/// genes moved.
pub fn mutate(env: &Environment, path: &mut Vec<P2>, cfg: &Config, s: &mut Stream) -> usize {
    let interior = path.len().saturating_sub(2);
    let mut chosen: Vec<usize> = (1..=interior)
        .filter(|_| s.uniform() < cfg.mutation_rate)
        .collect();
    if chosen.is_empty() && interior > 0 {
        chosen.push(1 + s.below(interior));
    }
    for &i in &chosen {
        let scale = MIN_STEP_SCALE.powf(s.uniform());
        let h = scale * MUTATION_STEP_REL * env.diag;
        let around = scale * AROUND_REL * env.diag;
        let step = scale * POSITION_STEP_REL * env.diag;
        let g = path[i];
        let kind = s.below(3);
        let q = if kind == 1 {
            let (a, b) = (path[i - 1], path[i + 1]);
            let alpha = s.range(-step, step);
            let beta = s.range(-step, step);
            let unit = |t: P2| {
                let l = dist(g, t);
                if l > 0.0 {
                    ((t.x - g.x) / l, (t.y - g.y) / l)
                } else {
                    (0.0, 0.0)
                }
            };
            let (ua, ub) = (unit(a), unit(b));
            P2::new(
                g.x + (alpha * ua.0 + beta * ub.0),
                g.y + (alpha * ua.1 + beta * ub.1),
            )
        } else {
            let corners = if kind == 2 {
                env.nearest_obstacle(g)
                    .map(|k| env.obstacle_corners(k))
                    .unwrap_or(&[])
            } else {
                &[]
            };
            if corners.is_empty() {
                let dx = s.range(-h, h);
                let dy = s.range(-h, h);
                P2::new(g.x + dx, g.y + dy)
            } else {
                let v = corners[s.below(corners.len())].p;
                let dx = s.range(-around, around);
                let dy = s.range(-around, around);
                P2::new(v.x + dx, v.y + dy)
            }
        };
        path[i] = env.clamp(q);
    }
    let around = AROUND_REL * env.diag;
    if s.uniform() < cfg.mutation_rate && path.len() < cfg.n_waypoints + 2 {
        let i = s.below(path.len() - 1);
        let (a, b) = (path[i], path[i + 1]);
        let dx = s.range(-around, around);
        let dy = s.range(-around, around);
        let m = P2::new(0.5 * (a.x + b.x) + dx, 0.5 * (a.y + b.y) + dy);
        path.insert(i + 1, env.clamp(m));
    }
    if s.uniform() < cfg.mutation_rate && path.len() > 2 {
        let i = 1 + s.below(path.len() - 2);
        if env.segment_free(path[i - 1], path[i + 1]) {
            path.remove(i);
        }
    }
    chosen.len()
}

/// The roadmap's shortest path [S, corners…, T] and, for each clearance level, the shortest path
/// that keeps that clearance from obstacles and bounds: c_max·j / levels (j = 1..=levels; c_max
/// from [`widest_clearance`]), then [`refine_ladder`]'s levels. `None` when the goal cannot be
/// reached.
pub fn seeds(p: &ParetoProblem, started: Instant) -> Option<Vec<Vec<P2>>> {
    let (env, start, goal) = (p.env, p.start, p.goal);
    let halted = || p.halted(started);
    let chromosome = |corners: Vec<P2>| {
        let mut path = Vec::with_capacity(corners.len() + 2);
        path.push(start);
        path.extend(corners);
        path.push(goal);
        path
    };
    let first = chromosome(roadmap_path_until(env, start, goal, &halted)?);
    let cap = p.options.clearance_cap;
    let ends = env
        .clearance_capped(&[start], cap)
        .min(env.clearance_capped(&[goal], cap));
    let levels = p.options.clearance_levels;
    if levels == 0 || ends <= env.safety_margin {
        return Some(vec![first]);
    }
    let widest = widest_clearance(env, start, goal, ends, &halted);
    // (clearance, path, length) by clearance; the shortest path stands for clearance 0.
    let l0 = path_length(&first);
    let mut ladder: Vec<(f64, Vec<P2>, f64)> = vec![(0.0, first, l0)];
    for j in 1..=levels {
        if halted() {
            break;
        }
        let c = widest * j as f64 / levels as f64;
        if c <= env.safety_margin {
            continue;
        }
        if let Some(corners) = clearance_path(env, start, goal, c, &halted) {
            let path = chromosome(corners);
            let l = path_length(&path);
            ladder.push((c, path, l));
        }
    }
    refine_ladder(env, start, goal, &mut ladder, levels, &halted);
    Some(ladder.into_iter().map(|(_, path, _)| path).collect())
}

/// The largest clearance a path from `start` to `goal` can keep, up to `bound`: the bound when a
/// path keeps it, else by bisection above the safety margin ([`BISECTION_STEPS`] queries).
pub fn widest_clearance(
    env: &Environment,
    start: P2,
    goal: P2,
    bound: f64,
    halted: &dyn Fn() -> bool,
) -> f64 {
    if clearance_path(env, start, goal, bound, halted).is_some() {
        return bound;
    }
    let (mut lo, mut hi) = (env.safety_margin, bound);
    for _ in 0..BISECTION_STEPS {
        if halted() {
            break;
        }
        let mid = 0.5 * (lo + hi);
        if clearance_path(env, start, goal, mid, halted).is_some() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// `queries` more levels into `ladder` ((clearance, path, length) by clearance), each halving the
/// gap between neighbouring levels that leaves the largest area (length step × clearance step)
/// uncovered: where the length climbs fastest.
pub fn refine_ladder(
    env: &Environment,
    start: P2,
    goal: P2,
    ladder: &mut Vec<(f64, Vec<P2>, f64)>,
    queries: usize,
    halted: &dyn Fn() -> bool,
) {
    let mut settled = vec![false; ladder.len()];
    for _ in 0..queries {
        if halted() {
            break;
        }
        let mut best: Option<(f64, usize)> = None;
        for j in 0..ladder.len().saturating_sub(1) {
            let gap = (ladder[j + 1].2 - ladder[j].2) * (ladder[j + 1].0 - ladder[j].0);
            if !settled[j] && gap > 0.0 && best.map_or(true, |(g, _)| gap > g) {
                best = Some((gap, j));
            }
        }
        let Some((_, j)) = best else {
            break;
        };
        let c = 0.5 * (ladder[j].0 + ladder[j + 1].0);
        let found = if c > env.safety_margin {
            clearance_path(env, start, goal, c, halted)
        } else {
            None
        };
        match found {
            Some(corners) => {
                let mut path = Vec::with_capacity(corners.len() + 2);
                path.push(start);
                path.extend(corners);
                path.push(goal);
                let l = path_length(&path);
                ladder.insert(j + 1, (c, path, l));
                settled.insert(j + 1, false);
            }
            None => settled[j] = true,
        }
    }
}

/// The corners of the shortest path from a to b that keeps clearance `c` (> the safety margin)
/// from the obstacles and the bounds: the roadmap of `env`'s obstacles inflated by c inside its
/// bounds shrunk by c. `None` when there is none (or the ends do not keep c).
pub fn clearance_path(
    env: &Environment,
    a: P2,
    b: P2,
    c: f64,
    halted: &dyn Fn() -> bool,
) -> Option<Vec<P2>> {
    let [x0, y0, x1, y1] = env.bounds;
    let w = Environment::with_clearances(
        [x0 + c, y0 + c, x1 - c, y1 - c],
        env.obstacles.clone(),
        env.robot_radius,
        c,
        0.0,
    )
    .ok()?;
    if !(w.point_free(a) && w.point_free(b)) {
        return None;
    }
    roadmap_path_until(&w, a, b, halted)
}

/// Breeds pair k of generation `gen` (stream (seed, gen, k, BREED)): two tournaments, middle
/// crossover with probability `crossover_rate`, then per child [`mutate`], gene repair and
/// obstacle-avoidance repair (the roadmap's detours), scored. One child when `one_child`.
pub fn breed_pair(
    p: &ParetoProblem,
    pop: &[Scored],
    ranks: &[(usize, usize, f64)],
    (gen, k): (u64, u64),
    one_child: bool,
    shortest: f64,
    started: Instant,
) -> Vec<Scored> {
    let (env, cfg) = (p.env, p.cfg);
    let mut s = Stream::new(p.seed, gen, k, streams::BREED);
    let halted = || p.halted(started);
    let (a, b) = (tournament(ranks, &mut s), tournament(ranks, &mut s));
    let n = if one_child { 1 } else { 2 };
    if p.halted(started) {
        return [a, b].iter().take(n).map(|&i| pop[i].clone()).collect();
    }
    let (p1, p2) = (&pop[a].path, &pop[b].path);
    let (c1, c2) = if s.uniform() < cfg.crossover_rate {
        middle_crossover(p1, p2)
    } else {
        (p1.clone(), p2.clone())
    };
    let cap = p.options.clearance_cap;
    [c1, c2]
        .into_iter()
        .take(n)
        .map(|mut path| {
            mutate(env, &mut path, cfg, &mut s);
            repair_genes(env, &mut path, &mut s);
            obstacle_avoidance(env, &mut path, Detours::Roadmap, &halted);
            score(env, path, shortest, cap)
        })
        .collect()
}

/// The normalised hypervolume of the feasible members of front 0 in the optimised objectives
/// (reference [`REFERENCE_POINT`], divided by the volume of the box from [`IDEAL_POINT`]).
pub fn front_hypervolume(
    pool: &[Scored],
    ranks: &[(usize, usize, f64)],
    objectives: &[usize],
) -> f64 {
    let pts: Vec<[f64; 3]> = ranks
        .iter()
        .filter(|r| r.1 == 0 && pool[r.0].violation == 0)
        .map(|r| {
            let f = pool[r.0].f;
            let mut q = [0.0; 3];
            for (t, &m) in objectives.iter().enumerate() {
                q[t] = f[m];
            }
            q
        })
        .collect();
    let reference: Vec<f64> = objectives.iter().map(|&m| REFERENCE_POINT[m]).collect();
    let mut scale = 1.0;
    for &m in objectives {
        scale *= REFERENCE_POINT[m] - IDEAL_POINT[m];
    }
    hypervolume(&pts, &reference) / scale
}

/// Generation 0: the seeds, then visibility chromosomes (each from its own stream), scored. Past
/// the time limit no more members are made: the population is the seeds and those made by then.
fn initial_population(
    p: &ParetoProblem,
    seeded: &[Vec<P2>],
    shortest: f64,
    t0: Instant,
) -> Vec<Scored> {
    let (env, cfg) = (p.env, p.cfg);
    let (n, cap) = (cfg.population_size, p.options.clearance_cap);
    let halted = || p.halted(t0);
    let make = |i: usize| {
        let mut s = Stream::new(p.seed, 0, i as u64, streams::INIT);
        let path = match seeded.get(i) {
            Some(path) => path.clone(),
            None if p.halted(t0) => return None,
            None => visibility_chromosome(
                env,
                p.start,
                p.goal,
                cfg.n_waypoints,
                &mut s,
                Detours::Roadmap,
                &halted,
            ),
        };
        Some(score(env, path, shortest, cap))
    };
    // Once halted, every later member is None too (the seeds come first).
    map_indexed(n, make).into_iter().flatten().collect()
}

/// The feasible members of the first front (`ranks`: index, rank, crowding), sorted by their
/// objectives, with their metrics.
fn feasible_front(env: &Environment, pop: &[Scored], ranks: &[(usize, usize, f64)]) -> Vec<Member> {
    let mut front: Vec<&Scored> = ranks
        .iter()
        .filter(|r| r.1 == 0 && pop[r.0].violation == 0)
        .map(|r| &pop[r.0])
        .collect();
    front.sort_by(|a, b| {
        cmp_f64(a.f[0], b.f[0])
            .then(cmp_f64(a.f[1], b.f[1]))
            .then(cmp_f64(a.f[2], b.f[2]))
    });
    front
        .into_iter()
        .map(|m| Member {
            f: m.f,
            length: path_length(&m.path),
            smoothness: smoothness(&m.path),
            total_turning: total_turning(&m.path),
            max_turn: max_turn(&m.path),
            clearance: env.clearance_capped(&m.path, f64::INFINITY),
            path: m.path.clone(),
        })
        .collect()
}

/// Runs NSGA-II on `p` (the config must have been validated).
pub fn run(p: &ParetoProblem) -> ParetoRun {
    let (env, cfg) = (p.env, p.cfg);
    let objectives = &p.options.objectives;
    let cap = p.options.clearance_cap;
    let t0 = Instant::now();
    let n = cfg.population_size;
    let empty = |status| ParetoRun {
        front: Vec::new(),
        shortest_length: 0.0,
        clearance_cap: cap,
        hypervolume_history: vec![0.0],
        time_history: vec![t0.elapsed().as_secs_f64()],
        generations: 0,
        evaluations: 0,
        elapsed_s: t0.elapsed().as_secs_f64(),
        status,
    };
    let Some(seeded) = seeds(p, t0) else {
        let status = if p.interrupt.is_some_and(|f| f()) {
            ParetoStatus::Interrupted
        } else if p.halted(t0) {
            ParetoStatus::TimeLimit
        } else {
            ParetoStatus::NoFeasiblePath
        };
        return empty(status);
    };
    // The length objective's unit; a start at the goal has no length to divide by.
    let shortest = path_length(&seeded[0]).max(env.tol);
    let halted = || p.halted(t0);
    let mut pop = initial_population(p, &seeded, shortest, t0);
    let mut evaluations = pop.len();
    // Halted while sorting generation 0: the seeds alone (a few exact paths) are sorted instead.
    let order = select(&pop, n, objectives, &halted).unwrap_or_else(|| {
        pop.truncate(seeded.len().min(n));
        select(&pop, n, objectives, &|| false).unwrap_or_default()
    });
    pop = order.iter().map(|r| pop[r.0].clone()).collect();
    let mut ranks: Vec<(usize, usize, f64)> = order
        .iter()
        .enumerate()
        .map(|(i, r)| (i, r.1, r.2))
        .collect();
    let mut hypervolume_history = vec![front_hypervolume(&pop, &ranks, objectives)];
    let mut time_history = vec![t0.elapsed().as_secs_f64()];
    let mut gen = 0usize;
    let status = loop {
        let hv = hypervolume_history[gen];
        if gen >= STALL_GENERATIONS
            && hv - hypervolume_history[gen - STALL_GENERATIONS] <= cfg.stop_tolerance * hv.abs()
        {
            break ParetoStatus::Stalled;
        }
        if gen >= cfg.max_generations {
            break ParetoStatus::MaxGenerations;
        }
        if p.interrupt.is_some_and(|f| f()) {
            break ParetoStatus::Interrupted;
        }
        if cfg
            .time_limit_s
            .is_some_and(|t| t0.elapsed().as_secs_f64() >= t)
        {
            break ParetoStatus::TimeLimit;
        }
        gen += 1;
        let pairs = n.div_ceil(2);
        let breed = |k: usize| {
            let one = 2 * k + 1 == n;
            breed_pair(p, &pop, &ranks, (gen as u64, k as u64), one, shortest, t0)
        };
        let children: Vec<Vec<Scored>> = map_indexed(pairs, breed);
        let mut pool = std::mem::take(&mut pop);
        for c in children {
            evaluations += c.len();
            pool.extend(c);
        }
        let Some(order) = select(&pool, n, objectives, &halted) else {
            // Halted while sorting: the last generation (the pool's first n) stands, ranked.
            pool.truncate(n);
            pop = pool;
            gen -= 1;
            break if p.interrupt.is_some_and(|f| f()) {
                ParetoStatus::Interrupted
            } else {
                ParetoStatus::TimeLimit
            };
        };
        pop = order.iter().map(|r| pool[r.0].clone()).collect();
        ranks = order
            .iter()
            .enumerate()
            .map(|(i, r)| (i, r.1, r.2))
            .collect();
        hypervolume_history.push(front_hypervolume(&pop, &ranks, objectives));
        time_history.push(t0.elapsed().as_secs_f64());
    };
    ParetoRun {
        front: feasible_front(env, &pop, &ranks),
        shortest_length: path_length(&seeded[0]),
        clearance_cap: cap,
        hypervolume_history,
        time_history,
        generations: gen,
        evaluations,
        elapsed_s: t0.elapsed().as_secs_f64(),
        status,
    }
}

#[cfg(test)]
mod tests;
