//! Pareto dominance for NSGA-II (Deb et al. 2002): constrained dominance, the non-dominated
//! fronts (by the efficient non-dominated sort, in O(n) memory), crowding distances, survival and
//! binary tournaments, on scored chromosomes. `crate::nsga2` runs the GA with them.
//!
//! Twin none: not the paper's planner. Judged by the plain fast non-dominated sort in `nsga2`'s
//! tests and by `tests/test_pareto.py` (dominance checked pair by pair, pymoo's hypervolume).

use crate::geometry::{cmp_f64, P2};
use crate::rng::Stream;

/// A chromosome (canonical) with its three objective values and its infeasible segments.
#[derive(Clone, Debug)]
pub struct Scored {
    pub path: Vec<P2>,
    /// length ÷ shortest, turning ÷ π, −min(clearance, C)/C.
    pub f: [f64; 3],
    /// Infeasible segments (the constraint; 0: feasible).
    pub violation: usize,
}

/// Constrained Pareto dominance of a over b (their indices break ties): fewer infeasible segments
/// dominate; among feasible ones, no worse in every objective and better in one; a duplicate
/// (equal objective values) is dominated by the earlier one, so that copies sink to later fronts.
pub fn dominates(a: &Scored, ia: usize, b: &Scored, ib: usize, objectives: &[usize]) -> bool {
    if a.violation != b.violation {
        return a.violation < b.violation;
    }
    if a.violation > 0 {
        return false;
    }
    let mut better = false;
    for &m in objectives {
        if a.f[m] > b.f[m] {
            return false;
        }
        better |= a.f[m] < b.f[m];
    }
    better || ia < ib
}

/// The fronts of `pool`, each ascending by index: the fronts of fast non-dominated sorting
/// ([`plain_fronts`]), found by the efficient non-dominated sort's sequential search (Zhang et
/// al., 2015) in O(n) memory where the plain sort keeps every dominated pair (O(n²): a pool of
/// millions would not fit). Members are taken in an order no later member dominates an earlier
/// one in (violation, the objectives, index); each joins the first front none of whose members
/// dominates it, which is its rank (dominance is transitive, so the fronts that hold a dominator
/// are the first few: a binary search finds it, as in the sort's BS variant).
pub fn non_dominated_fronts(pool: &[Scored], objectives: &[usize]) -> Vec<Vec<usize>> {
    fronts_until(pool, objectives, &|| false).unwrap_or_default()
}

/// Dominance tests between two asks of `halted` in [`fronts_until`].
const HALT_TESTS: usize = 1 << 16;

/// [`non_dominated_fronts`], asking `halted` every [`HALT_TESTS`] dominance tests: `None` once it
/// says so (a pool of millions in one front takes 10¹² tests).
pub fn fronts_until(
    pool: &[Scored],
    objectives: &[usize],
    halted: &dyn Fn() -> bool,
) -> Option<Vec<Vec<usize>>> {
    let mut order: Vec<usize> = (0..pool.len()).collect();
    order.sort_by(|&a, &b| {
        let (x, y) = (&pool[a], &pool[b]);
        let mut o = x.violation.cmp(&y.violation);
        for &m in objectives {
            o = o.then(cmp_f64(x.f[m], y.f[m]));
        }
        o.then(a.cmp(&b))
    });
    let mut fronts: Vec<Vec<usize>> = Vec::new();
    let tests = std::cell::Cell::new(0usize);
    let mut next_ask = HALT_TESTS;
    for &i in &order {
        let dominated = |f: &Vec<usize>| {
            f.iter()
                .rev() // the latest members resemble i most: a dominator is met sooner
                .any(|&j| {
                    tests.set(tests.get() + 1);
                    dominates(&pool[j], j, &pool[i], i, objectives)
                })
        };
        let k = fronts.partition_point(dominated);
        match fronts.get_mut(k) {
            Some(f) => f.push(i),
            None => fronts.push(vec![i]),
        }
        if tests.get() >= next_ask {
            if halted() {
                return None;
            }
            next_ask = tests.get() + HALT_TESTS;
        }
    }
    for f in &mut fronts {
        f.sort_unstable();
    }
    Some(fronts)
}

/// Fast non-dominated sorting (Deb et al., 2002) as written: every dominated pair kept. The
/// definition [`non_dominated_fronts`] is tested against.
#[cfg(test)]
pub fn plain_fronts(pool: &[Scored], objectives: &[usize]) -> Vec<Vec<usize>> {
    let n = pool.len();
    let mut dominated: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut count = vec![0usize; n];
    for i in 0..n {
        for j in 0..n {
            if i != j && dominates(&pool[i], i, &pool[j], j, objectives) {
                dominated[i].push(j);
                count[j] += 1;
            }
        }
    }
    let mut fronts = Vec::new();
    let mut current: Vec<usize> = (0..n).filter(|&i| count[i] == 0).collect();
    while !current.is_empty() {
        let mut next = Vec::new();
        for &i in &current {
            for &j in &dominated[i] {
                count[j] -= 1;
                if count[j] == 0 {
                    next.push(j);
                }
            }
        }
        next.sort_unstable();
        fronts.push(current);
        current = next;
    }
    fronts
}

/// The crowding distance of each member of `front` (indices into `pool`), in front order: per
/// objective, the gap between its neighbours ÷ the front's range, the ends infinite; added in
/// objective order.
pub fn crowding_distance(pool: &[Scored], front: &[usize], objectives: &[usize]) -> Vec<f64> {
    let n = front.len();
    let mut d = vec![0.0; n];
    let mut order: Vec<usize> = (0..n).collect();
    for &m in objectives {
        let f = |t: usize| pool[front[t]].f[m];
        order.sort_by(|&a, &b| cmp_f64(f(a), f(b)).then(a.cmp(&b)));
        let (lo, hi) = (f(order[0]), f(order[n - 1]));
        d[order[0]] = f64::INFINITY;
        d[order[n - 1]] = f64::INFINITY;
        if hi > lo {
            for t in 1..n.saturating_sub(1) {
                d[order[t]] += (f(order[t + 1]) - f(order[t - 1])) / (hi - lo);
            }
        }
    }
    d
}

/// NSGA-II's survival: the first `n` of `pool` by front, the last front cut by crowding distance
/// (larger first, then lower index). Returns the survivors' indices with their front rank and
/// crowding distance, best front first. `None` when `halted` says so while the fronts are sorted.
pub fn select(
    pool: &[Scored],
    n: usize,
    objectives: &[usize],
    halted: &dyn Fn() -> bool,
) -> Option<Vec<(usize, usize, f64)>> {
    let mut out = Vec::with_capacity(n);
    for (rank, front) in fronts_until(pool, objectives, halted)?.iter().enumerate() {
        if out.len() >= n {
            break;
        }
        let d = crowding_distance(pool, front, objectives);
        let mut members: Vec<usize> = (0..front.len()).collect();
        if out.len() + front.len() > n {
            members.sort_by(|&a, &b| cmp_f64(d[b], d[a]).then(a.cmp(&b)));
            members.truncate(n - out.len());
            members.sort_unstable();
        }
        out.extend(members.into_iter().map(|t| (front[t], rank, d[t])));
    }
    Some(out)
}

/// A binary tournament: two draws, the lower front rank wins, then the larger crowding distance,
/// then the lower index.
pub fn tournament(ranks: &[(usize, usize, f64)], s: &mut Stream) -> usize {
    let a = s.below(ranks.len());
    let b = s.below(ranks.len());
    let (ra, rb) = (ranks[a], ranks[b]);
    let a_wins = ra.1 < rb.1 || (ra.1 == rb.1 && (ra.2 > rb.2 || (ra.2 == rb.2 && a <= b)));
    if a_wins {
        a
    } else {
        b
    }
}
