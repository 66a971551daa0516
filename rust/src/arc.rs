//! Circular arcs and their exact distances to points, segments and the obstacle shapes (closed
//! form, no sampling): what the curvature-bounded smoothing checks its fillets with.
//!
//! Twin none: the distances are held against dense samples by the tests below.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use crate::geometry::{dist, dist_point_segment, point_in_polygon, Shape, P2};

/// The arc of the circle (`center`, `radius`) from angle `start` (radians) through `sweep`
/// (radians; positive: counter-clockwise, |sweep| ≤ π here).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arc {
    pub center: P2,
    pub radius: f64,
    pub start: f64,
    pub sweep: f64,
}

impl Arc {
    /// The point at angle `a` of the arc's circle.
    #[inline]
    pub fn at(&self, a: f64) -> P2 {
        P2::new(
            self.center.x + self.radius * a.cos(),
            self.center.y + self.radius * a.sin(),
        )
    }

    pub fn start_point(&self) -> P2 {
        self.at(self.start)
    }

    pub fn end_point(&self) -> P2 {
        self.at(self.start + self.sweep)
    }

    /// Arc length, workspace units.
    pub fn length(&self) -> f64 {
        self.radius * self.sweep.abs()
    }

    /// The direction of travel at angle `a` (radians): the tangent, turned by the sweep's sign.
    pub fn heading_at(&self, a: f64) -> f64 {
        if self.sweep >= 0.0 {
            a + FRAC_PI_2
        } else {
            a - FRAC_PI_2
        }
    }

    /// True when angle `a` lies within the swept range (ends included).
    pub fn contains_angle(&self, a: f64) -> bool {
        let d = if self.sweep >= 0.0 {
            (a - self.start).rem_euclid(TAU)
        } else {
            (self.start - a).rem_euclid(TAU)
        };
        d <= self.sweep.abs()
    }

    /// Distance from p to the arc.
    pub fn distance_to_point(&self, p: P2) -> f64 {
        self.distance_to_point_ends(p, self.start_point(), self.end_point())
    }

    /// `distance_to_point` with the arc's end points given (computed once by the caller).
    fn distance_to_point_ends(&self, p: P2, s: P2, e: P2) -> f64 {
        let (dx, dy) = (p.x - self.center.x, p.y - self.center.y);
        let d = (dx * dx + dy * dy).sqrt();
        if d > 0.0 && self.contains_angle(dy.atan2(dx)) {
            return (d - self.radius).abs();
        }
        dist(p, s).min(dist(p, e))
    }

    /// True when the segment a→b meets the arc.
    pub fn meets_segment(&self, a: P2, b: P2) -> bool {
        let (fx, fy) = (a.x - self.center.x, a.y - self.center.y);
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let qa = dx * dx + dy * dy;
        let qb = 2.0 * (fx * dx + fy * dy);
        let qc = fx * fx + fy * fy - self.radius * self.radius;
        if qa == 0.0 {
            return qc == 0.0 && self.contains_angle(fy.atan2(fx));
        }
        let disc = qb * qb - 4.0 * qa * qc;
        if disc < 0.0 {
            return false;
        }
        let root = disc.sqrt();
        for t in [(-qb - root) / (2.0 * qa), (-qb + root) / (2.0 * qa)] {
            if (0.0..=1.0).contains(&t) {
                let (x, y) = (fx + t * dx, fy + t * dy);
                if self.contains_angle(y.atan2(x)) {
                    return true;
                }
            }
        }
        false
    }

    /// Distance between the segment a→b and the arc (0 when they meet): the least of the ends'
    /// distances to the other and, where the segment's point nearest the centre lies outside the
    /// circle in the swept range, its distance to the circle (the only interior critical point).
    pub fn distance_to_segment(&self, a: P2, b: P2) -> f64 {
        if self.meets_segment(a, b) {
            return 0.0;
        }
        let (s, e) = (self.start_point(), self.end_point());
        self.distance_to_point_ends(a, s, e)
            .min(self.distance_to_point_ends(b, s, e))
            .min(dist_point_segment(s, a, b))
            .min(dist_point_segment(e, a, b))
            .min(self.interior_gap(a, b))
    }

    /// Distance from the arc to `shape` (0 when they meet or the arc lies inside it).
    pub fn distance_to_shape(&self, shape: &Shape) -> f64 {
        match shape {
            Shape::Circle { center, radius } => (self.distance_to_point(*center) - radius).max(0.0),
            Shape::Rect { min, max } => {
                let pts = [*min, P2::new(max.x, min.y), *max, P2::new(min.x, max.y)];
                self.distance_to_polygon(&pts)
            }
            Shape::Convex { pts, .. } | Shape::Simple { pts } => self.distance_to_polygon(pts),
        }
    }

    /// The least of `distance_to_segment` over the polygon's edges (0 when the arc starts
    /// inside), with the arc's ends computed once and each vertex's distance once: the same
    /// candidates, so the same minimum (a Rust test compares it with the edge-by-edge loop).
    fn distance_to_polygon(&self, pts: &[P2]) -> f64 {
        let (s, e) = (self.start_point(), self.end_point());
        if point_in_polygon(s, pts) {
            return 0.0;
        }
        let mut j = pts.len() - 1;
        for i in 0..pts.len() {
            if self.meets_segment(pts[j], pts[i]) {
                return 0.0;
            }
            j = i;
        }
        let mut best = f64::INFINITY;
        let mut j = pts.len() - 1;
        for i in 0..pts.len() {
            let (a, b) = (pts[j], pts[i]);
            best = best
                .min(self.distance_to_point_ends(b, s, e))
                .min(dist_point_segment(s, a, b))
                .min(dist_point_segment(e, a, b))
                .min(self.interior_gap(a, b));
            j = i;
        }
        best
    }

    /// Where the point of a→b nearest the centre lies outside the circle within the swept range,
    /// its distance to the circle (the only interior critical point of the distance), else inf.
    fn interior_gap(&self, a: P2, b: P2) -> f64 {
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let l2 = dx * dx + dy * dy;
        if l2 > 0.0 {
            let t =
                (((self.center.x - a.x) * dx + (self.center.y - a.y) * dy) / l2).clamp(0.0, 1.0);
            let (qx, qy) = (a.x + t * dx - self.center.x, a.y + t * dy - self.center.y);
            let d = (qx * qx + qy * qy).sqrt();
            if d > self.radius && self.contains_angle(qy.atan2(qx)) {
                return d - self.radius;
            }
        }
        f64::INFINITY
    }

    /// The edge-by-edge computation `distance_to_polygon` replaces (kept for its test).
    #[cfg(test)]
    fn distance_to_polygon_plain(&self, pts: &[P2]) -> f64 {
        if point_in_polygon(self.start_point(), pts) {
            return 0.0;
        }
        let mut best = f64::INFINITY;
        let mut j = pts.len() - 1;
        for i in 0..pts.len() {
            best = best.min(self.distance_to_segment(pts[j], pts[i]));
            j = i;
        }
        best
    }

    /// The arc's bounding box (lo, hi): its ends and the axis-extreme points it sweeps through.
    pub fn bbox(&self) -> (P2, P2) {
        let (s, e) = (self.start_point(), self.end_point());
        let mut lo = P2::new(s.x.min(e.x), s.y.min(e.y));
        let mut hi = P2::new(s.x.max(e.x), s.y.max(e.y));
        for k in 0..4 {
            let a = k as f64 * FRAC_PI_2;
            if self.contains_angle(a) {
                let p = self.at(a);
                // The exact extreme, not the rounded trigonometry of the point.
                let p = match k {
                    0 => P2::new(self.center.x + self.radius, p.y),
                    1 => P2::new(p.x, self.center.y + self.radius),
                    2 => P2::new(self.center.x - self.radius, p.y),
                    _ => P2::new(p.x, self.center.y - self.radius),
                };
                lo = P2::new(lo.x.min(p.x), lo.y.min(p.y));
                hi = P2::new(hi.x.max(p.x), hi.y.max(p.y));
            }
        }
        (lo, hi)
    }
}

/// A piece of a drivable path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Piece {
    Line { a: P2, b: P2 },
    Arc(Arc),
}

impl Piece {
    pub fn start(&self) -> P2 {
        match self {
            Piece::Line { a, .. } => *a,
            Piece::Arc(arc) => arc.start_point(),
        }
    }

    pub fn end(&self) -> P2 {
        match self {
            Piece::Line { b, .. } => *b,
            Piece::Arc(arc) => arc.end_point(),
        }
    }

    pub fn length(&self) -> f64 {
        match self {
            Piece::Line { a, b } => dist(*a, *b),
            Piece::Arc(arc) => arc.length(),
        }
    }

    /// The heading of travel (radians) where the piece starts and where it ends.
    pub fn headings(&self) -> (f64, f64) {
        match self {
            Piece::Line { a, b } => {
                let h = heading(*a, *b);
                (h, h)
            }
            Piece::Arc(arc) => (
                arc.heading_at(arc.start),
                arc.heading_at(arc.start + arc.sweep),
            ),
        }
    }
}

/// The heading (radians, in (−π, π]) of the direction a→b.
#[inline]
pub fn heading(a: P2, b: P2) -> f64 {
    (b.y - a.y).atan2(b.x - a.x)
}

/// The signed turn from heading `h0` to `h1`, in (−π, π] (positive: counter-clockwise).
pub fn turn(h0: f64, h1: f64) -> f64 {
    let d = (h1 - h0).rem_euclid(TAU);
    if d > PI {
        d - TAU
    } else {
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Stream;

    fn sampled(arc: &Arc, f: impl Fn(P2) -> f64) -> f64 {
        (0..=4000)
            .map(|k| f(arc.at(arc.start + arc.sweep * k as f64 / 4000.0)))
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn polygon_distance_is_the_edge_by_edge_minimum_to_the_bit() {
        let mut s = Stream::new(2, 0, 0, 0);
        let mut met = 0;
        for _ in 0..20_000 {
            let arc = Arc {
                center: P2::new(s.range(-5.0, 5.0), s.range(-5.0, 5.0)),
                radius: s.range(0.2, 4.0),
                start: s.range(-PI, PI),
                sweep: s.range(-PI, PI),
            };
            let (cx, cy, w) = (s.range(-6.0, 6.0), s.range(-6.0, 6.0), s.range(0.1, 3.0));
            let n = 3 + s.below(5);
            let pts: Vec<P2> = (0..n)
                .map(|k| {
                    let a = TAU * k as f64 / n as f64;
                    P2::new(cx + w * a.cos(), cy + w * a.sin())
                })
                .collect();
            let (fast, plain) = (
                arc.distance_to_polygon(&pts),
                arc.distance_to_polygon_plain(&pts),
            );
            assert_eq!(fast.to_bits(), plain.to_bits(), "{arc:?} {pts:?}");
            met += usize::from(plain == 0.0);
        }
        assert!(met > 1000 && met < 19_000, "{met}");
    }

    #[test]
    fn distances_agree_with_dense_sampling() {
        let mut s = Stream::new(1, 0, 0, 0);
        for _ in 0..3000 {
            let arc = Arc {
                center: P2::new(s.range(-5.0, 5.0), s.range(-5.0, 5.0)),
                radius: s.range(0.5, 4.0),
                start: s.range(-PI, PI),
                sweep: s.range(-PI, PI),
            };
            let a = P2::new(s.range(-8.0, 8.0), s.range(-8.0, 8.0));
            let b = P2::new(s.range(-8.0, 8.0), s.range(-8.0, 8.0));
            let exact = arc.distance_to_segment(a, b);
            let approx = sampled(&arc, |p| dist_point_segment(p, a, b));
            // Sampling can only overestimate the minimum, by at most the sampling step.
            let step = arc.length() / 4000.0;
            assert!(exact <= approx + 1e-12, "{exact} {approx}");
            assert!(
                approx - exact <= step + 1e-9,
                "{exact} {approx} {arc:?} {a:?} {b:?}"
            );
            let c = Shape::circle(P2::new(s.range(-8.0, 8.0), s.range(-8.0, 8.0)), 0.7).unwrap();
            let exact = arc.distance_to_shape(&c);
            let approx = sampled(&arc, |p| c.distance_to_segment(p, p));
            assert!(exact <= approx + 1e-12 && approx - exact <= step + 1e-9);
            let (lo, hi) = arc.bbox();
            let inside = |p: P2| {
                p.x >= lo.x - 1e-12
                    && p.x <= hi.x + 1e-12
                    && p.y >= lo.y - 1e-12
                    && p.y <= hi.y + 1e-12
            };
            assert!((0..=100).all(|k| inside(arc.at(arc.start + arc.sweep * k as f64 / 100.0))));
        }
    }

    #[test]
    fn turns_and_headings() {
        assert!((turn(0.0, FRAC_PI_2) - FRAC_PI_2).abs() < 1e-15);
        assert!((turn(3.0, -3.0) - (TAU - 6.0)).abs() < 1e-12);
        assert_eq!(heading(P2::new(0.0, 0.0), P2::new(0.0, 2.0)), FRAC_PI_2);
        let arc = Arc {
            center: P2::new(0.0, 0.0),
            radius: 1.0,
            start: -FRAC_PI_2,
            sweep: FRAC_PI_2,
        };
        assert!(arc.contains_angle(0.0) && !arc.contains_angle(PI));
        assert!((arc.length() - FRAC_PI_2).abs() < 1e-15);
    }
}
