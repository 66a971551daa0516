//! The cost of a path (Eq. 1): lower is better.
//!
//! Twin: `gapath_rs.reference.fitness`.

use std::f64::consts::PI;

use crate::environment::Environment;
use crate::geometry::P2;
use crate::metrics::{path_length, smoothness};

/// F = w_len · λ/D + w_smooth · ω/π + w_feas · k, with D the workspace diagonal, ω the smoothness in
/// radians and k the number of infeasible segments. Dimensionless; lower is better.
pub fn cost(env: &Environment, weights: &[f64; 3], path: &[P2]) -> f64 {
    let l = path_length(path);
    let s = smoothness(path);
    let k = env.count_infeasible(path);
    combine(weights, l, s, k, env.diag)
}

/// The costs of `paths.len() / len` paths of `len` points each, stored one after the other, evaluated
/// in parallel (rayon); in path order whatever the thread count.
pub fn evaluate_population(
    env: &Environment,
    weights: &[f64; 3],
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
pub fn combine(
    weights: &[f64; 3],
    length: f64,
    smoothness: f64,
    infeasible: usize,
    diag: f64,
) -> f64 {
    weights[0] * (length / diag) + weights[1] * (smoothness / PI) + weights[2] * (infeasible as f64)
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
        let w = [1.0, 0.0, 10.0];
        let free = [P2::new(0.0, 0.0), P2::new(30.0, 0.0)];
        let hit = [P2::new(0.0, 15.0), P2::new(30.0, 15.0)];
        assert!((cost(&env, &w, &free) - 30.0 / 50.0).abs() < 1e-15);
        assert!((cost(&env, &w, &hit) - (30.0 / 50.0 + 10.0)).abs() < 1e-15);
    }
}
