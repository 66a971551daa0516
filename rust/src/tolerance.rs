//! Whether a shape can be used at the workspace's grazing tolerance (`crate::geometry`'s policy):
//! not thinner than the tolerance, and a polygon whose vertices keep clear of its other edges.
//!
//! Twin: `gapath_rs.reference.geometry` (`tolerance_problem`).

use crate::geometry::{cmp_f64, dist_point_segment, Shape, P2};

/// What makes a shape unusable at the workspace's tolerance, or `None`: a rectangle or disc thinner
/// than `2 tol` (no point of it lies deeper than `tol`, so it would block nothing), or a polygon with a
/// vertex within `2 tol` of an edge that is not its own (within `tol`: a self-intersection up to
/// rounding; within `2 tol`: a part thinner than the tolerance).
pub fn tolerance_problem(shape: &Shape, tol: f64) -> Option<String> {
    match shape {
        Shape::Rect { min, max } => {
            let thin = (max.x - min.x).min(max.y - min.y);
            (thin < 2.0 * tol).then(|| {
                format!(
                    "thinner than 2 x tolerance ({thin:?} < {:?}): it would block nothing",
                    2.0 * tol
                )
            })
        }
        Shape::Circle { radius, .. } => (*radius < tol).then(|| {
            format!(
                "diameter {:?} is below 2 x tolerance ({:?}): it would block nothing",
                2.0 * radius,
                2.0 * tol
            )
        }),
        Shape::Convex { pts, .. } | Shape::Simple { pts } => {
            let (i, j, d) = near_point_edge(pts, 2.0 * tol)?;
            Some(format!(
                "point {i} (counter-clockwise order) lies {d:?} from edge {j}, within 2 x tolerance ({:?}): the polygon self-intersects up to rounding or is thinner than the tolerance",
                2.0 * tol
            ))
        }
    }
}

/// The first edge j (from point j to j + 1) of the closed polygon with a point i other than its
/// ends nearer than `reach`, and the lowest such i, with the distance: what testing every point
/// against every edge in order finds ([`near_point_edge_plain`]), with the points sorted by x so
/// that each edge sees only those within `reach` of its x-extent (a 100 000-point polygon took
/// 50 s the plain way).
fn near_point_edge(pts: &[P2], reach: f64) -> Option<(usize, usize, f64)> {
    let n = pts.len();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&u, &v| cmp_f64(pts[u].x, pts[v].x).then(u.cmp(&v)));
    for j in 0..n {
        let (p, q) = (pts[j], pts[(j + 1) % n]);
        let (lo, hi) = (
            P2::new(p.x.min(q.x), p.y.min(q.y)),
            P2::new(p.x.max(q.x), p.y.max(q.y)),
        );
        let first = order.partition_point(|&k| pts[k].x < lo.x - reach);
        let mut best: Option<(usize, f64)> = None;
        for &i in order[first..]
            .iter()
            .take_while(|&&k| pts[k].x <= hi.x + reach)
        {
            let v = pts[i];
            if i == j || i == (j + 1) % n || v.y < lo.y - reach || v.y > hi.y + reach {
                continue;
            }
            let d = dist_point_segment(v, p, q);
            if d < reach && best.map_or(true, |(b, _)| i < b) {
                best = Some((i, d));
            }
        }
        if let Some((i, d)) = best {
            return Some((i, j, d));
        }
    }
    None
}

/// [`near_point_edge`] as written first: every point against every edge, in order.
#[cfg(test)]
pub fn near_point_edge_plain(pts: &[P2], reach: f64) -> Option<(usize, usize, f64)> {
    let n = pts.len();
    for j in 0..n {
        let (p, q) = (pts[j], pts[(j + 1) % n]);
        let (lo, hi) = (
            P2::new(p.x.min(q.x), p.y.min(q.y)),
            P2::new(p.x.max(q.x), p.y.max(q.y)),
        );
        for (i, v) in pts.iter().enumerate() {
            if i == j || i == (j + 1) % n {
                continue;
            }
            if v.x < lo.x - reach || v.x > hi.x + reach || v.y < lo.y - reach || v.y > hi.y + reach
            {
                continue;
            }
            let d = dist_point_segment(*v, p, q);
            if d < reach {
                return Some((i, j, d));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sorted_point_edge_search_finds_what_the_plain_one_does() {
        let mut s = crate::rng::Stream::new(3, 0, 0, 0);
        for trial in 0..400 {
            let n = 3 + s.below(40);
            // Points on a coarse lattice: many exact ties in x, collinear runs, near misses.
            let pts: Vec<P2> = (0..n)
                .map(|_| P2::new(s.below(12) as f64 * 0.5, s.below(12) as f64 * 0.5))
                .collect();
            for reach in [1e-9, 0.25, 0.6, 2.0] {
                assert_eq!(
                    near_point_edge(&pts, reach),
                    near_point_edge_plain(&pts, reach),
                    "trial {trial}, reach {reach}"
                );
            }
        }
    }
}
