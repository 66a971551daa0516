//! The cost of a path (Eq. 1): lower is better.
//!
//! Twin: `gapath_rs.reference.fitness`.

use std::f64::consts::PI;

use crate::environment::Environment;
use crate::geometry::P2;
use std::cell::RefCell;

use crate::metrics::{canonicalize, is_canonical, path_length, total_turning};
use crate::smoothing::drive_cost;

thread_local! {
    /// The canonical form of the path being costed (reused: no allocation per evaluation).
    static CANONICAL: RefCell<Vec<P2>> = const { RefCell::new(Vec::new()) };
}

/// F = w_len · λ/D + w_smooth · θ/π + w_feas · k (Eq. 1, with the smoothness term read as total
/// turning, see the README's notes), on the canonical path: D the workspace diagonal, θ the total
/// turning in radians and k the number of infeasible segments. Dimensionless; lower is better.
/// Duplicate or collinear waypoints change none of the terms.
pub fn cost(env: &Environment, weights: &[f64; 4], path: &[P2]) -> f64 {
    if is_canonical(path, env.tol) {
        return terms(env, weights, path, env.count_infeasible(path));
    }
    CANONICAL.with(|c| {
        let c = &mut *c.borrow_mut();
        canonicalize(path, env.tol, c);
        terms(env, weights, c, env.count_infeasible(c))
    })
}

/// Eq. 1 of an already canonical path whose infeasible segments are known, plus the clearance
/// term when the environment has a preferred clearance. With a drive (`min_turn_radius`), the
/// length is the smoothed path's and each corner kept sharp (or heading not met) counts as an
/// infeasible segment: a car cannot drive it. With traffic (planning in time), a free path's
/// length is the distance equivalent of its earliest arrival, and one with no schedule counts one
/// more infeasible segment (see `crate::timing::Traffic`).
#[inline]
pub fn terms(env: &Environment, weights: &[f64; 4], path: &[P2], infeasible: usize) -> f64 {
    let (mut length, undrivable) = match env.drive {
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
    if let Some(traffic) = &env.traffic {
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
    weights: &[f64; 4],
    paths: &[P2],
    len: usize,
) -> Vec<f64> {
    use rayon::prelude::*;
    paths
        .par_chunks(len)
        .map(|p| cost(env, weights, p))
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
        let w = [1.0, 0.0, 10.0, 0.0];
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
        let w = [1.0, 0.5, 10.0, 1.0];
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
