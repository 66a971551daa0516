//! Path metrics: length (Eq. 3–4), turning angles and smoothness (Eq. 5–6).
//!
//! Twin: `gapath_rs.reference.metrics`.

use crate::geometry::{dist, P2};

/// Path length λ_p: the sum of segment lengths, added left to right (Eq. 3), workspace units.
pub fn path_length(path: &[P2]) -> f64 {
    let mut s = 0.0;
    for w in path.windows(2) {
        s += dist(w[0], w[1]);
    }
    s
}

/// Turning angle at b between a→b and b→c, radians in [0, π]; 0 on a straight line (Eq. 5, with the
/// denominator d(p_n, p_n+1)·d(p_n+1, p_n+2) and the angle between the directions, not π minus it).
/// A zero-length leg makes no turn.
#[inline]
pub fn turning_angle(a: P2, b: P2, c: P2) -> f64 {
    let (ux, uy) = (b.x - a.x, b.y - a.y);
    let (vx, vy) = (c.x - b.x, c.y - b.y);
    let nu = (ux * ux + uy * uy).sqrt();
    let nv = (vx * vx + vy * vy).sqrt();
    if nu == 0.0 || nv == 0.0 {
        return 0.0;
    }
    let cos = ((ux * vx + uy * vy) / (nu * nv)).clamp(-1.0, 1.0);
    cos.acos()
}

/// Smoothness ω: the mean absolute turning angle over the interior waypoints, radians; 0 for a
/// path without interior waypoints (Eq. 6).
pub fn smoothness(path: &[P2]) -> f64 {
    if path.len() < 3 {
        return 0.0;
    }
    let mut s = 0.0;
    for w in path.windows(3) {
        s += turning_angle(w[0], w[1], w[2]);
    }
    s / (path.len() - 2) as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn length_and_smoothness() {
        let p = [P2::new(0.0, 0.0), P2::new(3.0, 0.0), P2::new(3.0, 4.0)];
        assert_eq!(path_length(&p), 7.0);
        assert!((smoothness(&p) - FRAC_PI_2).abs() < 1e-15);
        let straight = [P2::new(0.0, 0.0), P2::new(1.0, 1.0), P2::new(2.0, 2.0)];
        assert!(smoothness(&straight).abs() < 1e-7);
        assert_eq!(smoothness(&[P2::new(0.0, 0.0), P2::new(1.0, 0.0)]), 0.0);
        // Reversal is the largest turn.
        let back = [P2::new(0.0, 0.0), P2::new(1.0, 0.0), P2::new(0.0, 0.0)];
        assert!((smoothness(&back) - std::f64::consts::PI).abs() < 1e-15);
        let dup = [P2::new(0.0, 0.0), P2::new(0.0, 0.0), P2::new(1.0, 0.0)];
        assert_eq!(smoothness(&dup), 0.0);
    }
}
