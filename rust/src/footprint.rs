//! A robot's footprint: a convex polygon in the robot's frame (x forward, y to the left, the origin
//! the point that follows the path, a car's rear axle), and the exact test of the area it sweeps
//! along a straight line (a translation at the line's heading) or about a centre (an arc, a turn on
//! the spot) against an obstacle shape. No sampled poses.
//!
//! No twin: a footprint is not the paper's planner; `tests/test_footprint.py` judges it by dense
//! shapely sampling, and the Rust tests below by sampled poses.
//!
//! The swept area's boundary lies on a few curves, so an obstacle meets the area exactly when it
//! meets one of them or lies inside the area:
//! - a translation by d: the footprint at both ends and each vertex's track (a segment);
//! - a rotation by φ about c: the footprint at both ends, each vertex's arc about c, and the arc of
//!   each edge's point nearest c where that point is inside the edge (where the map (point, angle)
//!   → plane is singular, the only other boundary points).
//!
//! An obstacle inside the area is found by one of its points: q is swept over when its track run
//! backwards (q − t·d, or q rotated back by up to φ) meets the footprint's start. Touching is
//! allowed by testing the footprint inset by the workspace's tolerance.

use crate::arc::Arc;
use crate::geometry::{
    dist, dist_point_segment, dist_segment_polygon, point_in_polygon, Shape, P2,
};

/// The most vertices a footprint may have (its placed copy lives on the stack).
pub const MAX_VERTICES: usize = 32;

/// A convex polygon, counter-clockwise, in the robot's frame (units of the workspace).
#[derive(Clone, Debug, PartialEq)]
pub struct Footprint {
    pub pts: Vec<P2>,
}

/// A footprint placed at a pose: its vertices in the workspace.
#[derive(Clone, Copy, Debug)]
pub struct Placed {
    pts: [P2; MAX_VERTICES],
    n: usize,
}

impl Placed {
    #[inline]
    pub fn pts(&self) -> &[P2] {
        &self.pts[..self.n]
    }

    /// This placement translated by d.
    pub fn shifted(&self, d: P2) -> Placed {
        let mut out = *self;
        for p in &mut out.pts[..self.n] {
            *p = P2::new(p.x + d.x, p.y + d.y);
        }
        out
    }

    fn rotated(&self, c: P2, phi: f64) -> Placed {
        let (s, co) = phi.sin_cos();
        let mut out = *self;
        for p in &mut out.pts[..self.n] {
            let (x, y) = (p.x - c.x, p.y - c.y);
            *p = P2::new(c.x + co * x - s * y, c.y + s * x + co * y);
        }
        out
    }
}

impl Footprint {
    /// The footprint of `points` (robot frame): 3 to [`MAX_VERTICES`] finite points of a convex
    /// polygon with positive area, in either orientation (kept counter-clockwise; collinear
    /// points dropped). Errors name what is wrong.
    pub fn new(points: &[P2]) -> Result<Footprint, String> {
        if points.len() < 3 || points.len() > MAX_VERTICES {
            return Err(format!(
                "footprint: needs 3 to {MAX_VERTICES} points, got {}",
                points.len()
            ));
        }
        if let Some(i) = points
            .iter()
            .position(|p| !(p.x.is_finite() && p.y.is_finite()))
        {
            return Err(format!("footprint: point {i} is not finite"));
        }
        let area2: f64 = (0..points.len())
            .map(|i| {
                let (p, q) = (points[i], points[(i + 1) % points.len()]);
                p.x * q.y - q.x * p.y
            })
            .sum();
        let sign = if area2 < 0.0 { -1.0 } else { 1.0 };
        let scale = points
            .iter()
            .fold(0.0_f64, |m, p| m.max(p.x.abs()).max(p.y.abs()));
        let flat = 1e-12 * scale * scale;
        let n = points.len();
        let mut kept = Vec::with_capacity(n);
        for i in 0..n {
            let (a, b, c) = (points[(i + n - 1) % n], points[i], points[(i + 1) % n]);
            let turn = sign * ((b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x));
            if turn < -flat {
                return Err(format!(
                    "footprint: must be convex; it turns the other way at point {i}"
                ));
            }
            if turn > flat {
                kept.push(b);
            }
        }
        if sign < 0.0 {
            kept.reverse();
        }
        if kept.len() < 3 || area2.abs() <= flat {
            return Err("footprint: has no area (its points are collinear)".into());
        }
        Ok(Footprint { pts: kept })
    }

    /// The footprint with every edge moved inward by `d` (a convex polygon's inset: each vertex where
    /// the two moved edge lines meet). `d` is far smaller than the footprint (the tolerance).
    pub fn inset(&self, d: f64) -> Footprint {
        let n = self.pts.len();
        let line = |i: usize| {
            let (a, b) = (self.pts[i], self.pts[(i + 1) % n]);
            let (dx, dy) = (b.x - a.x, b.y - a.y);
            let l = (dx * dx + dy * dy).sqrt();
            // Inward normal of a counter-clockwise edge: to the left.
            let nrm = P2::new(-dy / l, dx / l);
            (P2::new(a.x + d * nrm.x, a.y + d * nrm.y), P2::new(dx, dy))
        };
        let pts = (0..n)
            .map(|i| {
                let (p, u) = line((i + n - 1) % n);
                let (q, v) = line(i);
                let den = u.x * v.y - u.y * v.x;
                let t = ((q.x - p.x) * v.y - (q.y - p.y) * v.x) / den;
                P2::new(p.x + t * u.x, p.y + t * u.y)
            })
            .collect();
        Footprint { pts }
    }

    /// The footprint at pose (p, heading h radians).
    pub fn placed(&self, p: P2, h: f64) -> Placed {
        let (s, c) = h.sin_cos();
        let mut out = Placed {
            pts: [P2::new(0.0, 0.0); MAX_VERTICES],
            n: self.pts.len(),
        };
        for (o, v) in out.pts.iter_mut().zip(&self.pts) {
            *o = P2::new(p.x + c * v.x - s * v.y, p.y + s * v.x + c * v.y);
        }
        out
    }
}

/// A motion of a placed footprint: translated by `d`, or rotated about `c` by `phi` radians
/// (positive: counter-clockwise; |phi| ≤ 2π).
#[derive(Clone, Copy, Debug)]
pub enum Sweep {
    Line { d: P2 },
    Turn { c: P2, phi: f64 },
}

/// The arc vertex or edge point `v` traces about `c` over `phi`.
fn track(c: P2, v: P2, phi: f64) -> Arc {
    let (x, y) = (v.x - c.x, v.y - c.y);
    Arc {
        center: c,
        radius: (x * x + y * y).sqrt(),
        start: y.atan2(x),
        sweep: phi,
    }
}

/// The point of a→b nearest c, where it lies strictly inside the edge and away from c.
fn foot(c: P2, a: P2, b: P2) -> Option<P2> {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let t = ((c.x - a.x) * dx + (c.y - a.y) * dy) / (dx * dx + dy * dy);
    let f = P2::new(a.x + t * dx, a.y + t * dy);
    (t > 0.0 && t < 1.0 && (f.x != c.x || f.y != c.y)).then_some(f)
}

/// The box [lo, hi] of the area `f0` sweeps: its vertices' tracks (a convex footprint's extremes
/// are vertices).
pub fn swept_box(f0: &Placed, sweep: Sweep) -> (P2, P2) {
    let mut lo = P2::new(f64::INFINITY, f64::INFINITY);
    let mut hi = P2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    let mut add = |a: P2, b: P2| {
        lo = P2::new(lo.x.min(a.x), lo.y.min(a.y));
        hi = P2::new(hi.x.max(b.x), hi.y.max(b.y));
    };
    for &v in f0.pts() {
        match sweep {
            Sweep::Line { d } => {
                add(v, v);
                let w = P2::new(v.x + d.x, v.y + d.y);
                add(w, w);
            }
            Sweep::Turn { c, phi } => {
                let (a, b) = track(c, v, phi).bbox();
                add(a, b);
            }
        }
    }
    (lo, hi)
}

/// True when the closed region of `shape` meets polygon `pts` (a convex placed footprint).
fn meets_polygon(shape: &Shape, pts: &[P2]) -> bool {
    let n = pts.len();
    (0..n).any(|i| shape.distance_to_segment(pts[i], pts[(i + 1) % n]) <= 0.0)
        || point_in_polygon(inner_point(shape), pts)
}

/// A point of the shape's region (for "lies wholly inside").
fn inner_point(shape: &Shape) -> P2 {
    match shape {
        Shape::Rect { min, .. } => *min,
        Shape::Circle { center, .. } => *center,
        Shape::Convex { pts, .. } | Shape::Simple { pts } => pts[0],
    }
}

/// The projection [lo, hi] of the points on axis u.
fn project(pts: &[P2], u: P2) -> (f64, f64) {
    pts.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            let s = p.x * u.x + p.y * u.y;
            (lo.min(s), hi.max(s))
        })
}

/// True when axis u separates the area `pts` sweeps along d from the interval [lo, hi].
fn apart_on(pts: &[P2], d: P2, u: P2, (lo, hi): (f64, f64)) -> bool {
    let (a, b) = project(pts, u);
    let m = d.x * u.x + d.y * u.y;
    a + m.min(0.0) > hi || b + m.max(0.0) < lo
}

/// The axes of the area `pts` sweeps along d: its edges' normals and the normal of d (the
/// swept hull's edges have no other directions), passed to `f` until it says true.
fn sweep_axes(pts: &[P2], d: P2, mut f: impl FnMut(P2) -> bool) -> bool {
    let n = pts.len();
    (0..n).any(|i| {
        let (a, b) = (pts[i], pts[(i + 1) % n]);
        f(P2::new(b.y - a.y, a.x - b.x))
    }) || ((d.x != 0.0 || d.y != 0.0) && f(P2::new(-d.y, d.x)))
}

/// Separating axes between the area `pts` sweeps along d (a convex hull) and a convex polygon
/// `other` (counter-clockwise): exact for two convex sets; true when they are apart.
fn line_apart_convex(pts: &[P2], d: P2, other: &[P2]) -> bool {
    let m = other.len();
    sweep_axes(pts, d, |u| apart_on(pts, d, u, project(other, u)))
        || (0..m).any(|i| {
            let (a, b) = (other[i], other[(i + 1) % m]);
            let u = P2::new(b.y - a.y, a.x - b.x);
            apart_on(pts, d, u, project(other, u))
        })
}

/// The same for a disc: the hull's edge normals and the axes from each of its possible vertices
/// (the footprint's at either end) to the centre.
fn line_apart_disc(pts: &[P2], d: P2, c: P2, r: f64) -> bool {
    let around = |u: P2| {
        let l = (u.x * u.x + u.y * u.y).sqrt();
        let s = (c.x * u.x + c.y * u.y) / l;
        (s - r, s + r, l)
    };
    let apart = |u: P2| {
        let (lo, hi, l) = around(u);
        l > 0.0 && apart_on(pts, d, u, (lo * l, hi * l))
    };
    sweep_axes(pts, d, apart)
        || pts.iter().any(|v| {
            apart(P2::new(c.x - v.x, c.y - v.y)) || apart(P2::new(c.x - v.x - d.x, c.y - v.y - d.y))
        })
}

/// True when the area `f0` sweeps meets the closed region of `shape`.
pub fn sweep_meets(shape: &Shape, f0: &Placed, sweep: Sweep) -> bool {
    let pts = f0.pts();
    let n = pts.len();
    let q = inner_point(shape);
    match sweep {
        Sweep::Line { d } => {
            // Convex shapes: separating axes (the swept area is the hull of both ends).
            match shape {
                Shape::Rect { min, max } => {
                    let corners = [*min, P2::new(max.x, min.y), *max, P2::new(min.x, max.y)];
                    return !line_apart_convex(pts, d, &corners);
                }
                Shape::Convex { pts: other, .. } => return !line_apart_convex(pts, d, other),
                Shape::Circle { center, radius } => {
                    return !line_apart_disc(pts, d, *center, *radius)
                }
                Shape::Simple { .. } => {
                    let (lo, hi) = shape.aabb();
                    let corners = [lo, P2::new(hi.x, lo.y), hi, P2::new(lo.x, hi.y)];
                    if line_apart_convex(pts, d, &corners) {
                        return false;
                    }
                }
            }
            let f1 = f0.shifted(d);
            meets_polygon(shape, pts)
                || meets_polygon(shape, f1.pts())
                || pts
                    .iter()
                    .any(|&v| shape.distance_to_segment(v, P2::new(v.x + d.x, v.y + d.y)) <= 0.0)
                || dist_segment_polygon(q, P2::new(q.x - d.x, q.y - d.y), pts) <= 0.0
        }
        Sweep::Turn { c, phi } => {
            if outside_annulus(shape, pts, c) {
                return false;
            }
            let f1 = f0.rotated(c, phi);
            if meets_polygon(shape, pts) || meets_polygon(shape, f1.pts()) {
                return true;
            }
            for i in 0..n {
                let (a, b) = (pts[i], pts[(i + 1) % n]);
                if track(c, a, phi).distance_to_shape(shape) <= 0.0 {
                    return true;
                }
                if let Some(f) = foot(c, a, b) {
                    if track(c, f, phi).distance_to_shape(shape) <= 0.0 {
                        return true;
                    }
                }
            }
            // The shape wholly inside: q rotated back by up to φ meets the start footprint's edges.
            let back = track(c, q, -phi);
            (0..n).any(|i| back.meets_segment(pts[i], pts[(i + 1) % n]))
        }
    }
}

/// True when the shape's box lies wholly nearer `c` or wholly farther than any point of the
/// footprint `pts`: a rotation about `c` keeps every point at its distance from it.
fn outside_annulus(shape: &Shape, pts: &[P2], c: P2) -> bool {
    let n = pts.len();
    let far = pts.iter().fold(0.0_f64, |m, p| m.max(dist(*p, c)));
    let near = if point_in_polygon(c, pts) {
        0.0
    } else {
        (0..n).fold(f64::INFINITY, |m, i| {
            m.min(dist_point_segment(c, pts[i], pts[(i + 1) % n]))
        })
    };
    let (lo, hi) = shape.aabb();
    let dx = (lo.x - c.x).max(c.x - hi.x).max(0.0);
    let dy = (lo.y - c.y).max(c.y - hi.y).max(0.0);
    let box_near = (dx * dx + dy * dy).sqrt();
    let fx = (c.x - lo.x).abs().max((hi.x - c.x).abs());
    let fy = (c.y - lo.y).abs().max((hi.y - c.y).abs());
    let box_far = (fx * fx + fy * fy).sqrt();
    box_near > far || box_far < near
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Stream;
    use std::f64::consts::TAU;

    fn rect(l: f64, w: f64, off: f64) -> Footprint {
        Footprint::new(&[
            P2::new(-off, -w / 2.0),
            P2::new(l - off, -w / 2.0),
            P2::new(l - off, w / 2.0),
            P2::new(-off, w / 2.0),
        ])
        .unwrap()
    }

    /// The plain computation the boundary curves replace: the footprint at many sampled poses
    /// along the motion, each tested as a polygon (more permissive than exact between samples).
    fn sampled_meets(shape: &Shape, f0: &Placed, sweep: Sweep, k: usize) -> bool {
        (0..=k).any(|i| {
            let t = i as f64 / k as f64;
            let f = match sweep {
                Sweep::Line { d } => f0.shifted(P2::new(t * d.x, t * d.y)),
                Sweep::Turn { c, phi } => f0.rotated(c, t * phi),
            };
            meets_polygon(shape, f.pts())
        })
    }

    #[test]
    fn checks_name_the_problem() {
        let p = |x, y| P2::new(x, y);
        assert!(Footprint::new(&[p(0.0, 0.0), p(1.0, 0.0)])
            .unwrap_err()
            .contains("3 to"));
        let bow = [p(0.0, 0.0), p(1.0, 1.0), p(1.0, 0.0), p(0.0, 1.0)];
        assert!(Footprint::new(&bow).unwrap_err().contains("convex"));
        let flat = [p(0.0, 0.0), p(1.0, 0.0), p(2.0, 0.0)];
        assert!(Footprint::new(&flat).unwrap_err().contains("area"));
        let cw = [p(0.0, 0.0), p(0.0, 1.0), p(1.0, 1.0), p(1.0, 0.0)];
        let f = Footprint::new(&cw).unwrap();
        assert_eq!(f.pts[..2], [p(1.0, 0.0), p(1.0, 1.0)], "{f:?}");
        let i = f.inset(0.1);
        assert!((i.pts[0].x - 0.9).abs() < 1e-12 && (i.pts[0].y - 0.1).abs() < 1e-12);
    }

    /// Every sampled collision is found, and every exact collision shows in dense samples of a
    /// slightly grown footprint (the test is exact, neither more permissive nor much stricter).
    #[test]
    fn sweeps_agree_with_sampled_poses() {
        let mut s = Stream::new(7, 0, 0, 0);
        let (mut hits, mut cases) = (0, 0);
        for _ in 0..3000 {
            let fp = rect(
                0.5 + s.uniform(),
                0.3 + 0.5 * s.uniform(),
                0.3 * s.uniform(),
            );
            let big = fp.inset(-0.01);
            let pose = (
                P2::new(4.0 * s.uniform(), 4.0 * s.uniform()),
                TAU * s.uniform(),
            );
            let sweep = if s.uniform() < 0.5 {
                Sweep::Line {
                    d: P2::new(2.0 * s.uniform() - 1.0, 2.0 * s.uniform() - 1.0),
                }
            } else {
                Sweep::Turn {
                    c: P2::new(4.0 * s.uniform(), 4.0 * s.uniform()),
                    phi: 2.0 * std::f64::consts::PI * (s.uniform() - 0.5),
                }
            };
            let (x, y) = (4.0 * s.uniform(), 4.0 * s.uniform());
            let shape = match cases % 4 {
                3 => Shape::polygon(&[
                    P2::new(x, y),
                    P2::new(x + 0.6, y + 0.1),
                    P2::new(x + 0.2, y + 0.5),
                ])
                .unwrap(),
                0 => Shape::circle(P2::new(x, y), 0.05 + 0.3 * s.uniform()).unwrap(),
                1 => Shape::rect(P2::new(x, y), P2::new(x + 0.4, y + 0.2)).unwrap(),
                _ => Shape::polygon(&[
                    P2::new(x, y),
                    P2::new(x + 0.5, y + 0.1),
                    P2::new(x + 0.2, y + 0.2),
                    P2::new(x + 0.3, y + 0.6),
                ])
                .unwrap(),
            };
            cases += 1;
            let exact = sweep_meets(&shape, &fp.placed(pose.0, pose.1), sweep);
            // Turns sweep at most 3.2 units of radius here: 4000 samples move a vertex < 0.003.
            let sampled = sampled_meets(&shape, &fp.placed(pose.0, pose.1), sweep, 4000);
            let grown = sampled_meets(&shape, &big.placed(pose.0, pose.1), sweep, 4000);
            assert!(
                !sampled || exact,
                "a sampled pose collides: {fp:?} {pose:?} {sweep:?} {shape:?}"
            );
            assert!(
                !exact || grown,
                "no grown sample collides: {fp:?} {pose:?} {sweep:?} {shape:?}"
            );
            hits += usize::from(exact);
        }
        assert!(hits > 300 && hits < 2700, "{hits} of 3000 collide");
    }
}
