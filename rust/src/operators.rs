//! The genetic operators (paper §II.A.1–6 and §III.A–B), each drawing from a caller's [`Stream`].
//!
//! Twin: `gapath_rs.reference.operators`. Rust only: the `*_tracked` forms of the greedy operators,
//! which carry the feasibility count from one tried gene to the next (same results, fewer tests).

use crate::environment::Environment;
use crate::fitness::{cost, terms, Costing};
use crate::geometry::{cmp_f64, dist, P2};
use crate::metrics::is_canonical_with;
use crate::rng::Stream;
use crate::roadmap::roadmap_path_until;
use crate::visibility::{detour, free_detour, visible_point};

/// Where the repairs take a blocked segment's detour from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Detours {
    /// The paper's (§III.B): the visibility graph of the blocking obstacle's blob, built per call.
    Blob,
    /// Method ours: around a small blob (at most `SMALL_BLOB` members), the blob's detour when it is
    /// free; otherwise the prepared global roadmap's shortest path between the segment's ends (its
    /// corner edges cached in the environment); the blob's when the roadmap finds none.
    Roadmap,
}

/// Blobs up to this size are detoured by their own graph in method ours too: it is local and
/// cheap, where a roadmap query may first have to find the edges of corners far away.
pub const SMALL_BLOB: usize = 32;

/// The detour points of the blocked segment a→b (`None`: no detour found).
pub fn detour_of(
    env: &Environment,
    a: P2,
    b: P2,
    how: Detours,
    halted: &dyn Fn() -> bool,
) -> Option<Vec<P2>> {
    let k = env.blocking_obstacle(a, b);
    if how == Detours::Blob {
        return k.and_then(|k| detour(env, a, b, k, halted));
    }
    // Ours: a small blob's own detour when it is free, else the roadmap's path, else the blob's.
    let small = k.filter(|&k| env.blob(k).len() <= SMALL_BLOB);
    let local = small.and_then(|k| free_detour(env, a, b, k, halted));
    if let Some((q, true)) = local {
        return Some(q);
    }
    if env.point_free(a) && env.point_free(b) {
        if let Some(q) = roadmap_path_until(env, a, b, halted) {
            return Some(q);
        }
    }
    match local {
        Some((q, _)) => Some(q),
        None if small.is_some() => None,
        None => k.and_then(|k| detour(env, a, b, k, halted)),
    }
}

/// Half-width of the neighbourhood of a uniform mutation, relative to the workspace diagonal.
pub const MUTATION_STEP_REL: f64 = 0.05;
/// Half-width of the square around an obstacle vertex where shortest-path mutation draws.
pub const AROUND_REL: f64 = 0.02;
/// |α|, |β| of Eq. 8 at most: 1% of the workspace diagonal.
pub const POSITION_STEP_REL: f64 = 0.01;
/// Position updates tried per child and generation.
pub const POSITION_UPDATES: usize = 2;
/// Resampling attempts for a gene inside an obstacle.
pub const REPAIR_TRIES: usize = 8;
/// Detour points obstacle-avoidance repair may insert into one chromosome per call, at least (see
/// [`detour_budget`]; defined in `config`, whose memory estimate counts them).
pub use crate::config::MAX_DETOUR_POINTS;

/// Detour points one repair call may insert: `MAX_DETOUR_POINTS`, or the environment's corner
/// count when larger. A shortest path visits each corner at most once, so a map whose shortest
/// paths turn at many corners (a maze) is not left infeasible by the budget, and a repair that
/// keeps inserting still stops.
#[inline]
pub fn detour_budget(env: &Environment) -> usize {
    MAX_DETOUR_POINTS.max(env.corners().len())
}

fn random_point(env: &Environment, s: &mut Stream) -> P2 {
    let [x0, y0, x1, y1] = env.bounds;
    let r = env.robot_radius;
    let x = s.range(x0 + r, x1 - r);
    let y = s.range(y0 + r, y1 - r);
    P2::new(x, y)
}

/// Traditional initial chromosome: `n` uniform random waypoints ordered by their projection on S→T.
pub fn random_chromosome(
    env: &Environment,
    start: P2,
    goal: P2,
    n: usize,
    s: &mut Stream,
) -> Vec<P2> {
    let pts: Vec<P2> = (0..n).map(|_| random_point(env, s)).collect();
    let (dx, dy) = (goal.x - start.x, goal.y - start.y);
    let t: Vec<f64> = pts
        .iter()
        .map(|p| (p.x - start.x) * dx + (p.y - start.y) * dy)
        .collect();
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&i, &j| cmp_f64(t[i], t[j]).then(i.cmp(&j)));
    let mut path = Vec::with_capacity(n + 2);
    path.push(start);
    path.extend(idx.iter().map(|&i| pts[i]));
    path.push(goal);
    path
}

/// Proposed initial chromosome (Algorithm 1, steps 3–4): from S, step to a point of the visible space
/// until T is visible (at most a random number of steps in [0, n_max], so that the population mixes
/// short and long walks), then close with T, repair what is still blocked and make the path taut.
pub fn visibility_chromosome(
    env: &Environment,
    start: P2,
    goal: P2,
    n_max: usize,
    s: &mut Stream,
    how: Detours,
    halted: &dyn Fn() -> bool,
) -> Vec<P2> {
    let mut path = vec![start];
    let mut cur = start;
    let steps = s.below(n_max + 1);
    for _ in 0..steps {
        if env.segment_free_seen(cur, goal) || halted() {
            break;
        }
        match visible_point(env, cur, s) {
            Some(p) => {
                path.push(p);
                cur = p;
            }
            None => break,
        }
    }
    path.push(goal);
    obstacle_avoidance(env, &mut path, how, halted);
    tighten(env, &mut path, how, halted);
    path
}

/// Makes an initial chromosome taut (Algorithm 1 step 5, "determine the feasible path"), from S to T:
/// a point whose neighbours see each other is dropped (the limit case of the position update); a
/// point whose neighbours' chord is blocked is replaced by the obstacle-avoidance detour of that chord
/// (§III.B) when the detour is free and shorter. At most `detour_budget` points are inserted.
/// Stops where it is once `halted` says so (a run's time limit).
pub fn tighten(env: &Environment, path: &mut Vec<P2>, how: Detours, halted: &dyn Fn() -> bool) {
    let mut budget = detour_budget(env);
    let mut i = 1;
    while i + 1 < path.len() && !halted() {
        let (a, p, c) = (path[i - 1], path[i], path[i + 1]);
        if env.segment_free_seen(a, c) {
            path.remove(i);
            continue;
        }
        if let Some(q) = detour_of(env, a, c, how, halted) {
            if !q.is_empty() && q.len() <= budget + 1 {
                let mut prev = a;
                let mut len = 0.0;
                let mut free = true;
                for &x in q.iter().chain(std::iter::once(&c)) {
                    free = free && env.segment_free_seen(prev, x);
                    len += dist(prev, x);
                    prev = x;
                }
                if free && len < dist(a, p) + dist(p, c) - env.tol {
                    budget -= q.len() - 1;
                    path.splice(i..i + 1, q);
                }
            }
        }
        i += 1;
    }
}

/// Linear rank selection: the individual of rank k (0 best) of N is drawn with weight N − k.
/// `order` lists the population from best to worst.
pub fn rank_select(order: &[usize], s: &mut Stream) -> usize {
    let n = order.len();
    let total = n * (n + 1) / 2;
    let r = s.below(total);
    let mut acc = 0;
    for (rank, &ind) in order.iter().enumerate() {
        acc += n - rank;
        if r < acc {
            return ind;
        }
    }
    order[n - 1]
}

/// Middle crossover (§II.A.5): each parent is cut at its centre; the children join the first half of
/// one with the second half of the other, so S and T stay at the ends.
pub fn middle_crossover(p1: &[P2], p2: &[P2]) -> (Vec<P2>, Vec<P2>) {
    let m1 = p1.len() / 2;
    let m2 = p2.len() / 2;
    let mut c1 = Vec::with_capacity(m1 + p2.len() - m2);
    c1.extend_from_slice(&p1[..m1]);
    c1.extend_from_slice(&p2[m2..]);
    let mut c2 = Vec::with_capacity(m2 + p1.len() - m1);
    c2.extend_from_slice(&p2[..m2]);
    c2.extend_from_slice(&p1[m1..]);
    (c1, c2)
}

/// Traditional mutation (§II.A.6): each interior gene, with probability `rate`, moves to a uniform
/// random point of its neighbourhood (a square of half-width 5% of the diagonal). Returns the count.
pub fn uniform_mutation(env: &Environment, path: &mut [P2], rate: f64, s: &mut Stream) -> usize {
    let h = MUTATION_STEP_REL * env.diag;
    let mut count = 0;
    for i in 1..path.len() - 1 {
        if s.uniform() < rate {
            let dx = s.range(-h, h);
            let dy = s.range(-h, h);
            path[i] = env.clamp(P2::new(path[i].x + dx, path[i].y + dy));
            count += 1;
        }
    }
    count
}

/// Gene repair after crossover (§II.A.5): a gene inside an obstacle is moved to a random free point
/// nearby (squares growing by 5% of the diagonal per try); a gene that cannot be freed is dropped.
pub fn repair_genes(env: &Environment, path: &mut Vec<P2>, s: &mut Stream) {
    let h = MUTATION_STEP_REL * env.diag;
    let mut i = 1;
    while i + 1 < path.len() {
        if env.point_free(path[i]) {
            i += 1;
            continue;
        }
        let mut fixed = false;
        for attempt in 1..=REPAIR_TRIES {
            let w = h * attempt as f64;
            let dx = s.range(-w, w);
            let dy = s.range(-w, w);
            let c = env.clamp(P2::new(path[i].x + dx, path[i].y + dy));
            if env.point_free(c) {
                path[i] = c;
                fixed = true;
                break;
            }
        }
        if fixed {
            i += 1;
        } else {
            path.remove(i);
        }
    }
}

/// Obstacle-avoidance repair (§III.B): each blocked segment gets the Dijkstra detour around its
/// blocking obstacle inserted, p' = [.., p_n, q.., p_n+1, ..]; the new segments are checked in turn.
/// Returns the number of points inserted.
pub fn obstacle_avoidance(
    env: &Environment,
    path: &mut Vec<P2>,
    how: Detours,
    halted: &dyn Fn() -> bool,
) -> usize {
    let mut budget = detour_budget(env);
    let mut inserted = 0;
    let mut i = 0;
    while i + 1 < path.len() && !halted() {
        let (a, b) = (path[i], path[i + 1]);
        if env.segment_free_seen(a, b) {
            i += 1;
            continue;
        }
        match detour_of(env, a, b, how, halted) {
            Some(q) if !q.is_empty() && q.len() <= budget => {
                budget -= q.len();
                inserted += q.len();
                path.splice(i + 1..i + 1, q);
            }
            _ => i += 1,
        }
    }
    inserted
}

/// Which segments of a path are free, kept up to date by the greedy operators: a one-gene change then
/// costs two segment checks instead of a whole path's. The cost stays bit-identical to
/// [`fitness::cost`]: length and turning are recomputed in full, the blocked count is exact, and a
/// path that is not canonical is costed by `fitness::cost` itself.
pub struct Feasibility {
    free: Vec<bool>,
    blocked: usize,
}

impl Feasibility {
    pub fn of(env: &Environment, path: &[P2]) -> Self {
        let free: Vec<bool> = path
            .windows(2)
            .map(|w| env.segment_free_seen(w[0], w[1]))
            .collect();
        let blocked = free.iter().filter(|f| !**f).count();
        Feasibility { free, blocked }
    }

    /// Blocked segments.
    pub fn blocked(&self) -> usize {
        self.blocked
    }

    /// The cost of `path` whose segments are those of `self` except the ones counted in `blocked`.
    pub fn cost(env: &Environment, costing: &Costing, path: &[P2], blocked: usize) -> f64 {
        if is_canonical_with(path, env.tol, !costing.keep_lines) {
            terms(env, costing, path, blocked)
        } else {
            cost(env, costing, path)
        }
    }
}

/// Replaces gene i by `q` if that does not raise the cost; true when kept.
fn try_gene(
    env: &Environment,
    costing: &Costing,
    path: &mut [P2],
    cost: &mut f64,
    f: &mut Feasibility,
    i: usize,
    q: P2,
) -> bool {
    let old = path[i];
    path[i] = q;
    let nl = env.segment_free_seen(path[i - 1], q);
    let nr = env.segment_free_seen(q, path[i + 1]);
    let blocked = f.blocked - usize::from(!f.free[i - 1]) - usize::from(!f.free[i])
        + usize::from(!nl)
        + usize::from(!nr);
    let c = Feasibility::cost(env, costing, path, blocked);
    if c <= *cost {
        *cost = c;
        f.free[i - 1] = nl;
        f.free[i] = nr;
        f.blocked = blocked;
        true
    } else {
        path[i] = old;
        false
    }
}

/// Shortest-path point mutation (§III.A.1): each interior gene, with probability `rate`, is replaced by
/// a random point around a vertex of its nearest obstacle; the change is kept when the cost does not
/// rise. Returns the number of mutations tried.
pub fn shortest_path_mutation(
    env: &Environment,
    costing: &Costing,
    path: &mut [P2],
    path_cost: &mut f64,
    rate: f64,
    s: &mut Stream,
) -> usize {
    let mut f = Feasibility::of(env, path);
    shortest_path_mutation_tracked(env, costing, path, path_cost, &mut f, rate, s)
}

/// [`shortest_path_mutation`] with the path's segment feasibility already known.
pub fn shortest_path_mutation_tracked(
    env: &Environment,
    costing: &Costing,
    path: &mut [P2],
    path_cost: &mut f64,
    f: &mut Feasibility,
    rate: f64,
    s: &mut Stream,
) -> usize {
    let h = MUTATION_STEP_REL * env.diag;
    let h2 = AROUND_REL * env.diag;
    let mut count = 0;
    for i in 1..path.len() - 1 {
        if s.uniform() >= rate {
            continue;
        }
        count += 1;
        let g = path[i];
        let verts = env
            .nearest_obstacle(g)
            .map(|k| env.obstacle_corners(k))
            .unwrap_or(&[]);
        let cand = if verts.is_empty() {
            let dx = s.range(-h, h);
            let dy = s.range(-h, h);
            P2::new(g.x + dx, g.y + dy)
        } else {
            let v = verts[s.below(verts.len())].p;
            let dx = s.range(-h2, h2);
            let dy = s.range(-h2, h2);
            P2::new(v.x + dx, v.y + dy)
        };
        try_gene(env, costing, path, path_cost, f, i, env.clamp(cand));
    }
    count
}

/// Position update (§III.A.2, Eq. 7–8): a random interior point p_n moves by Δ = α·Δa/|Δa| + β·Δb/|Δb|,
/// Δa = p_n−1 − p_n, Δb = p_n+1 − p_n, α, β uniform in ±1% of the diagonal; kept when the cost does not
/// rise. When p_n−1 sees p_n+1 the limit of the update, p_n on the chord, makes p_n redundant: it is
/// dropped if that does not raise the cost.
pub fn position_update(
    env: &Environment,
    costing: &Costing,
    path: &mut Vec<P2>,
    path_cost: &mut f64,
    s: &mut Stream,
) {
    let mut f = Feasibility::of(env, path);
    position_update_tracked(env, costing, path, path_cost, &mut f, s)
}

/// [`position_update`] with the path's segment feasibility already known.
pub fn position_update_tracked(
    env: &Environment,
    costing: &Costing,
    path: &mut Vec<P2>,
    path_cost: &mut f64,
    f: &mut Feasibility,
    s: &mut Stream,
) {
    let step = POSITION_STEP_REL * env.diag;
    for _ in 0..POSITION_UPDATES {
        if path.len() < 3 {
            return;
        }
        let i = 1 + s.below(path.len() - 2);
        let (a, p, b) = (path[i - 1], path[i], path[i + 1]);
        if env.segment_free_seen(a, b) {
            path.remove(i);
            let blocked = f.blocked - usize::from(!f.free[i - 1]) - usize::from(!f.free[i]);
            let c = Feasibility::cost(env, costing, path, blocked);
            if c <= *path_cost {
                *path_cost = c;
                f.free.remove(i);
                f.free[i - 1] = true;
                f.blocked = blocked;
                continue;
            }
            path.insert(i, p);
        }
        let alpha = s.range(-step, step);
        let beta = s.range(-step, step);
        let la = dist(p, a);
        let lb = dist(p, b);
        let (uax, uay) = if la > 0.0 {
            ((a.x - p.x) / la, (a.y - p.y) / la)
        } else {
            (0.0, 0.0)
        };
        let (ubx, uby) = if lb > 0.0 {
            ((b.x - p.x) / lb, (b.y - p.y) / lb)
        } else {
            (0.0, 0.0)
        };
        let q = env.clamp(P2::new(
            p.x + (alpha * uax + beta * ubx),
            p.y + (alpha * uay + beta * uby),
        ));
        try_gene(env, costing, path, path_cost, f, i, q);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::never;
    use crate::fitness::cost;
    use crate::geometry::Shape;

    fn env() -> Environment {
        Environment::new(
            [0.0, 0.0, 100.0, 100.0],
            vec![Shape::rect(P2::new(40.0, 40.0), P2::new(60.0, 60.0)).unwrap()],
            0.0,
        )
        .unwrap()
    }

    #[test]
    fn a_long_serpentine_is_repaired_in_one_call() {
        // 20 walls open at alternate ends: the way through turns at 40 corners, more than
        // MAX_DETOUR_POINTS; the budget is the environment's corner count.
        let walls = (0..20)
            .map(|k| {
                let x = 10.0 + 10.0 * k as f64;
                let (y0, y1) = if k % 2 == 0 {
                    (0.0, 80.0)
                } else {
                    (20.0, 100.0)
                };
                Shape::rect(P2::new(x, y0), P2::new(x + 2.0, y1)).unwrap()
            })
            .collect();
        let e = Environment::new([0.0, 0.0, 210.0, 100.0], walls, 0.0).unwrap();
        assert!(detour_budget(&e) >= 40 && detour_budget(&e) == e.corners().len());
        let mut path = vec![P2::new(5.0, 50.0), P2::new(205.0, 50.0)];
        let inserted = obstacle_avoidance(&e, &mut path, Detours::Blob, &never);
        assert!(inserted > MAX_DETOUR_POINTS, "{inserted}");
        assert_eq!(e.count_infeasible(&path), 0);
    }

    #[test]
    fn crossover_keeps_ends() {
        let p1: Vec<P2> = (0..5).map(|i| P2::new(i as f64, 0.0)).collect();
        let p2: Vec<P2> = (0..8).map(|i| P2::new(i as f64, 1.0)).collect();
        let (c1, c2) = middle_crossover(&p1, &p2);
        assert_eq!(c1.len(), 2 + 4);
        assert_eq!(c2.len(), 4 + 3);
        assert_eq!(c1[0], p1[0]);
        assert_eq!(*c1.last().unwrap(), *p2.last().unwrap());
        assert_eq!(c2[0], p2[0]);
    }

    #[test]
    fn rank_selection_prefers_the_best() {
        let order = [3, 1, 0, 2];
        let mut s = Stream::new(1, 1, 1, 1);
        let mut hits = [0usize; 4];
        for _ in 0..10_000 {
            hits[rank_select(&order, &mut s)] += 1;
        }
        // Weights 4:3:2:1 for individuals 3, 1, 0, 2.
        assert!(hits[3] > hits[1] && hits[1] > hits[0] && hits[0] > hits[2]);
        assert!((hits[3] as f64 / 10_000.0 - 0.4).abs() < 0.02);
    }

    #[test]
    fn avoidance_and_init_make_feasible_paths() {
        let e = env();
        let (s0, g) = (P2::new(10.0, 50.0), P2::new(90.0, 50.0));
        let mut path = vec![s0, g];
        assert_eq!(obstacle_avoidance(&e, &mut path, Detours::Blob, &never), 2);
        assert_eq!(e.count_infeasible(&path), 0);
        for seed in 0..20 {
            let mut st = Stream::new(seed, 0, 0, 1);
            let p = visibility_chromosome(&e, s0, g, 10, &mut st, Detours::Blob, &never);
            assert_eq!(e.count_infeasible(&p), 0);
            assert_eq!((p[0], *p.last().unwrap()), (s0, g));
        }
    }

    #[test]
    fn greedy_operators_never_raise_cost() {
        let e = env();
        let w = Costing::plain([1.0, 0.02, 10.0, 0.0]);
        let mut st = Stream::new(3, 0, 0, 2);
        for _ in 0..50 {
            let mut p = random_chromosome(&e, P2::new(10.0, 50.0), P2::new(90.0, 50.0), 6, &mut st);
            let mut c = cost(&e, &w, &p);
            let before = c;
            shortest_path_mutation(&e, &w, &mut p, &mut c, 0.5, &mut st);
            position_update(&e, &w, &mut p, &mut c, &mut st);
            assert!(c <= before);
            assert_eq!(c, cost(&e, &w, &p));
        }
    }

    #[test]
    fn gene_repair_frees_genes() {
        let e = env();
        let mut p = vec![
            P2::new(10.0, 50.0),
            P2::new(50.0, 50.0),
            P2::new(90.0, 50.0),
        ];
        let mut st = Stream::new(0, 0, 0, 0);
        repair_genes(&e, &mut p, &mut st);
        assert!(p.iter().all(|q| e.point_free(*q)));
    }
}
