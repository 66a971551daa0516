//! The cost of a path (Eq. 1): lower is better.
//!
//! Twin: `gapath_rs.reference.fitness`.

use std::f64::consts::PI;

use crate::blocking::Traffic;
use crate::config::Drive;
use crate::environment::Environment;
use crate::geometry::P2;
use std::cell::RefCell;

use crate::metrics::{canonicalize_with, is_canonical_with, path_length, total_turning};
use crate::smoothing::drive_cost;

/// How the fitness costs a path beside the workspace: Eq. 1's weights (length, smoothness,
/// feasibility, clearance) and, beyond the paper, the drive whose smoothed path is costed and the
/// traffic whose earliest arrival is. The workspace (`Environment`) holds only what is where.
#[derive(Clone, Copy)]
pub struct Costing<'a> {
    pub weights: [f64; 4],
    /// Drivable paths: the smoothed path of this turning radius (and headings) is costed
    /// (`None`: the polyline).
    pub drive: Option<Drive>,
    /// Planning in time: a free path is costed by its earliest arrival among these movers
    /// (`None`: by length).
    pub traffic: Option<&'a Traffic>,
    /// Waypoints on straight legs are kept, not canonicalized away (method ours in time: the
    /// robot may wait there; see `metrics::canonicalize_with`).
    pub keep_lines: bool,
}

impl Costing<'_> {
    /// The paper's costing: Eq. 1 with `weights`, of the polyline, by length.
    pub fn plain(weights: [f64; 4]) -> Costing<'static> {
        Costing {
            weights,
            drive: None,
            traffic: None,
            keep_lines: false,
        }
    }

    /// This costing with other weights.
    pub fn with_weights(self, weights: [f64; 4]) -> Self {
        Costing { weights, ..self }
    }
}

thread_local! {
    /// The canonical form of the path being costed (reused: no allocation per evaluation).
    static CANONICAL: RefCell<Vec<P2>> = const { RefCell::new(Vec::new()) };
}

/// F = w_len · λ/D + w_smooth · θ/π + w_feas · k (Eq. 1, with the smoothness term read as total
/// turning, see the README's notes), on the canonical path: D the workspace diagonal, θ the total
/// turning in radians and k the number of infeasible segments. Dimensionless; lower is better.
/// Duplicate or collinear waypoints change none of the terms (collinear ones are kept with
/// `keep_lines`: in time they are places to wait).
pub fn cost(env: &Environment, costing: &Costing, path: &[P2]) -> f64 {
    let lines = !costing.keep_lines;
    if is_canonical_with(path, env.tol, lines) {
        return terms(env, costing, path, env.count_infeasible(path));
    }
    CANONICAL.with(|c| {
        let c = &mut *c.borrow_mut();
        canonicalize_with(path, env.tol, lines, c);
        terms(env, costing, c, env.count_infeasible(c))
    })
}

/// Eq. 1 of an already canonical path whose infeasible segments are known, plus the clearance
/// term when the environment has a preferred clearance. With a drive (`min_turn_radius`), the
/// length is the smoothed path's and each corner kept sharp (or heading not met) counts as an
/// infeasible segment: a car cannot drive it. With traffic (planning in time), a free path's
/// length is the distance equivalent of its earliest arrival, and one with no schedule counts one
/// more infeasible segment (see `crate::timing::Traffic`).
#[inline]
pub fn terms(env: &Environment, costing: &Costing, path: &[P2], infeasible: usize) -> f64 {
    let weights = &costing.weights;
    let (mut length, undrivable) = match costing.drive {
        Some(d) => drive_cost(
            env,
            path,
            d.radius,
            d.start_heading,
            d.goal_heading,
            d.reverse,
        ),
        None => (path_length(path), 0),
    };
    let mut untimed = 0;
    if let Some(traffic) = costing.traffic {
        if infeasible + undrivable == 0 {
            let (l, failed) = traffic.arrival_length(env, path, length);
            length = l;
            untimed = usize::from(failed);
        }
    }
    let c = combine(
        weights,
        length,
        total_turning(path),
        infeasible + undrivable + untimed,
        env.diag,
    );
    if env.preferred_clearance > 0.0 {
        c + weights[3] * (env.clearance_shortfall(path) / (env.preferred_clearance * env.diag))
    } else {
        c
    }
}

/// The costs of `paths.len() / len` paths of `len` points each, stored one after the other, evaluated
/// in parallel (rayon); in path order whatever the thread count.
pub fn evaluate_population(
    env: &Environment,
    costing: &Costing,
    paths: &[P2],
    len: usize,
) -> Vec<f64> {
    use rayon::prelude::*;
    paths
        .par_chunks(len)
        .map(|p| cost(env, costing, p))
        .collect()
}

/// The weighted sum of Eq. 1 from its three terms, added in this order in both implementations.
#[inline]
pub fn combine(weights: &[f64; 4], length: f64, turning: f64, infeasible: usize, diag: f64) -> f64 {
    weights[0] * (length / diag) + weights[1] * (turning / PI) + weights[2] * (infeasible as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Shape;

    #[test]
    fn infeasible_segments_are_penalised() {
        let env = Environment::new(
            [0.0, 0.0, 30.0, 40.0],
            vec![Shape::rect(P2::new(10.0, 10.0), P2::new(20.0, 20.0)).unwrap()],
            0.0,
        )
        .unwrap();
        let w = Costing::plain([1.0, 0.0, 10.0, 0.0]);
        let free = [P2::new(0.0, 0.0), P2::new(30.0, 0.0)];
        let hit = [P2::new(0.0, 15.0), P2::new(30.0, 15.0)];
        assert!((cost(&env, &w, &free) - 30.0 / 50.0).abs() < 1e-15);
        assert!((cost(&env, &w, &hit) - (30.0 / 50.0 + 10.0)).abs() < 1e-15);
        // A waypoint in the middle of the blocked segment does not count it twice.
        let split = [P2::new(0.0, 15.0), P2::new(15.0, 15.0), P2::new(30.0, 15.0)];
        assert_eq!(cost(&env, &w, &split), cost(&env, &w, &hit));
    }

    #[test]
    fn duplicates_and_straight_waypoints_change_no_cost() {
        let env = Environment::with_clearances(
            [0.0, 0.0, 30.0, 40.0],
            vec![Shape::rect(P2::new(10.0, 10.0), P2::new(20.0, 20.0)).unwrap()],
            0.0,
            0.0,
            2.0,
        )
        .unwrap();
        let w = Costing::plain([1.0, 0.5, 10.0, 1.0]);
        let p = [P2::new(0.0, 0.0), P2::new(21.0, 9.0), P2::new(25.0, 30.0)];
        let padded = [
            P2::new(0.0, 0.0),
            P2::new(0.0, 0.0),
            P2::new(10.5, 4.5),
            P2::new(21.0, 9.0),
            P2::new(21.0, 9.0),
            P2::new(25.0, 30.0),
        ];
        let (a, b) = (cost(&env, &w, &p), cost(&env, &w, &padded));
        assert!((a - b).abs() < 1e-12, "{a} {b}");
        // The path passes within 2 of the square's corner (20, 10): the clearance term is on.
        assert!(env.clearance_shortfall(&p) > 0.0);
    }
}
