//! Path metrics: the canonical path, length (Eq. 3–4), turning angles and smoothness (Eq. 5–6),
//! total and largest turn, travel time.
//!
//! Twin: `gapath_rs.reference.metrics`.
//!
//! Every metric is reported on the *canonical* path ([`canonicalize`]): a duplicate waypoint or
//! one on a straight leg changes nothing the robot does, so it must change no figure either (a
//! zero-length leg used to count as a turn of 0 and lowered the mean turning angle).

use crate::geometry::{dist, dist_point_segment, P2};

/// True when no waypoint can be dropped without changing the path (beyond `tol`): every leg is
/// longer than `tol` and no interior waypoint lies within `tol` of the segment joining its
/// neighbours. Then [`canonicalize`] returns the path unchanged.
pub fn is_canonical(path: &[P2], tol: f64) -> bool {
    is_canonical_with(path, tol, true)
}

/// [`is_canonical`], or with `lines` false the waypoints on straight legs kept (planning in time
/// with method ours: a place to wait), only zero-length legs ruled out.
pub fn is_canonical_with(path: &[P2], tol: f64, lines: bool) -> bool {
    path.windows(2).all(|w| dist(w[0], w[1]) > tol)
        && (!lines
            || path
                .windows(3)
                .all(|w| dist_point_segment(w[1], w[0], w[2]) > tol))
}

/// The canonical form of `path` into `out`: start and goal kept, every waypoint dropped that lies
/// within `tol` of the one kept before it (a zero-length leg) or of the segment from the one kept
/// before it to the next (on a straight leg), left to right. The result passes [`is_canonical`]
/// (start and goal within `tol` of each other excepted) and stays within `tol` of `path`.
pub fn canonicalize(path: &[P2], tol: f64, out: &mut Vec<P2>) {
    canonicalize_with(path, tol, true, out);
}

/// [`canonicalize`], or with `lines` false the waypoints on straight legs kept (see
/// [`is_canonical_with`]).
pub fn canonicalize_with(path: &[P2], tol: f64, lines: bool, out: &mut Vec<P2>) {
    out.clear();
    let Some(&first) = path.first() else {
        return;
    };
    out.push(first);
    let n = path.len();
    for (i, &p) in path.iter().enumerate().skip(1) {
        let last = out[out.len() - 1];
        if dist(last, p) <= tol {
            if i < n - 1 {
                continue;
            }
            if out.len() == 1 {
                out.push(p); // start and goal at one place: keep both ends
                return;
            }
            out.pop(); // the goal takes the place of the waypoint at its place
        }
        while lines
            && out.len() >= 2
            && dist_point_segment(out[out.len() - 1], out[out.len() - 2], p) <= tol
        {
            out.pop();
        }
        out.push(p);
    }
}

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
/// path without interior waypoints (Eq. 6). Reported on the canonical path.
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

/// Total turning: the sum of the turning angles at the interior waypoints, radians. Unlike the mean,
/// splitting a turn or adding waypoints never lowers it (the fitness's smoothness term).
pub fn total_turning(path: &[P2]) -> f64 {
    let mut s = 0.0;
    for w in path.windows(3) {
        s += turning_angle(w[0], w[1], w[2]);
    }
    s
}

/// The largest turning angle at an interior waypoint, radians (0 without any).
pub fn max_turn(path: &[P2]) -> f64 {
    let mut m = 0.0_f64;
    for w in path.windows(3) {
        m = m.max(turning_angle(w[0], w[1], w[2]));
    }
    m
}

/// Travel time (seconds) of a differential-drive robot that drives each leg at `max_speed`
/// (workspace units per second) and turns on the spot at each waypoint at `max_turn_rate`
/// (radians per second): length / max_speed + total turning / max_turn_rate. Acceleration is not
/// modelled.
pub fn travel_time(path: &[P2], max_speed: f64, max_turn_rate: f64) -> f64 {
    path_length(path) / max_speed + total_turning(path) / max_turn_rate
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

    #[test]
    fn canonical_paths_drop_duplicates_and_straight_waypoints_only() {
        let tol = 1e-9;
        let mut out = Vec::new();
        let l = [
            P2::new(0.0, 0.0),
            P2::new(0.0, 0.0),
            P2::new(1.0, 0.0),
            P2::new(2.0, 0.0),
            P2::new(2.0, 1.0),
            P2::new(2.0, 1.0),
        ];
        canonicalize(&l, tol, &mut out);
        assert_eq!(
            out,
            [P2::new(0.0, 0.0), P2::new(2.0, 0.0), P2::new(2.0, 1.0)]
        );
        assert!(is_canonical(&out, tol) && !is_canonical(&l, tol));
        // A reversal is a real turn: the point beyond the end is kept.
        let back = [P2::new(0.0, 0.0), P2::new(2.0, 0.0), P2::new(1.0, 0.0)];
        canonicalize(&back, tol, &mut out);
        assert_eq!(out, back);
        assert!((total_turning(&out) - std::f64::consts::PI).abs() < 1e-15);
        // Start and goal at one place stay two points.
        canonicalize(&[P2::new(1.0, 1.0), P2::new(1.0, 1.0)], tol, &mut out);
        assert_eq!(out.len(), 2);
        assert_eq!(travel_time(&l, 2.0, 1.0), 1.5 + FRAC_PI_2);
    }
}
