//! Contacts and tangent cones: the point robot against the *union* of the obstacles.
//!
//! Twin: `gapath_rs.reference.contact`.
//!
//! Each obstacle alone is tested by [`crate::geometry`]: blocked when some point of the segment lies
//! deeper than `tol` inside it. That lets a segment run along the common edge of two touching
//! obstacles (or along the bounds under an obstacle flush with them), touching each only on its
//! boundary though it runs through the interior of their union. So, for a point robot, a segment that
//! enters no obstacle is also cut at every parameter where an obstacle within `tol` of it (a *contact*)
//! changes which of its edges are within `tol`; on each piece the set of directions leading into the
//! contacts (their tangent cones, with the outside of the bounds as four more half-planes) is constant,
//! and the piece is blocked when those cones cover every direction around its midpoint. A gap narrower
//! than the tolerance therefore counts as closed; a pinch point (two obstacles meeting at a corner) stays
//! open, as the union's boundary. With a robot radius above `tol` no such test is needed: inflated
//! obstacles that touch overlap, and the distance test sees it.

use crate::geometry::{cmp_f64, dist, dist_point_segment, orient, point_in_polygon, Shape, P2};

/// Consecutive cone boundary rays closer than this (radians, on unit rays) leave no gap between them.
pub const GAP_EPS: f64 = 1e-9;

/// A union of closed convex cones of directions, each `{d : n·d <= 0 for its normals n}`.
#[derive(Default)]
pub struct Cones {
    normals: Vec<P2>,
    /// Cone i is `normals[ends[i - 1]..ends[i]]` (`ends[-1]` = 0); a cone without normals is the plane.
    ends: Vec<usize>,
    rays: Vec<P2>,
}

impl Cones {
    pub fn clear(&mut self) {
        self.normals.clear();
        self.ends.clear();
    }

    fn push(&mut self, normals: &[P2]) {
        self.normals.extend_from_slice(normals);
        self.ends.push(self.normals.len());
    }

    fn cones(&self) -> impl Iterator<Item = &[P2]> {
        let mut start = 0;
        self.ends.iter().map(move |&e| {
            let c = &self.normals[start..e];
            start = e;
            c
        })
    }

    fn contains(&self, w: P2) -> bool {
        self.cones()
            .any(|c| c.iter().all(|n| n.x * w.x + n.y * w.y <= 0.0))
    }

    /// True when the cones cover every direction (the point is inside the union).
    pub fn cover_all(&mut self) -> bool {
        if self.ends.is_empty() {
            return false;
        }
        if self.cones().any(|c| c.is_empty()) {
            return true;
        }
        // A gap is an open arc between two consecutive boundary rays: test one direction inside each.
        let mut rays = std::mem::take(&mut self.rays);
        rays.clear();
        for n in &self.normals {
            rays.push(P2::new(-n.y, n.x));
            rays.push(P2::new(n.y, -n.x));
        }
        rays.sort_by(|u, v| angle_order(*u, *v));
        let mut covered = true;
        for k in 0..rays.len() {
            let u = rays[k];
            let v = rays[(k + 1) % rays.len()];
            let cross = u.x * v.y - u.y * v.x;
            let dot = u.x * v.x + u.y * v.y;
            // Every arc spans at most half a turn: each normal gives two opposite rays.
            let w = if cross > GAP_EPS {
                P2::new(u.x + v.x, u.y + v.y)
            } else if dot < 0.0 {
                P2::new(-u.y, u.x)
            } else {
                continue;
            };
            if !self.contains(w) {
                covered = false;
                break;
            }
        }
        self.rays = rays;
        covered
    }
}

/// Orders directions by angle in [0, 2π) without trigonometry (exact for both implementations).
fn angle_order(u: P2, v: P2) -> std::cmp::Ordering {
    let half = |p: P2| u8::from(!(p.y > 0.0 || (p.y == 0.0 && p.x > 0.0)));
    let (hu, hv) = (half(u), half(v));
    if hu != hv {
        return hu.cmp(&hv);
    }
    let cross = u.x * v.y - u.y * v.x;
    if cross > 0.0 {
        std::cmp::Ordering::Less
    } else if cross < 0.0 {
        std::cmp::Ordering::Greater
    } else {
        std::cmp::Ordering::Equal
    }
}

/// The outside of the bounds as four closed half-planes `n·x <= off` (left, right, bottom, top).
pub fn frame_halfplanes(bounds: [f64; 4]) -> [(P2, f64); 4] {
    [
        (P2::new(1.0, 0.0), bounds[0]),
        (P2::new(-1.0, 0.0), -bounds[2]),
        (P2::new(0.0, 1.0), bounds[1]),
        (P2::new(0.0, -1.0), -bounds[3]),
    ]
}

const RECT_NORMALS: [P2; 4] = [
    P2::new(-1.0, 0.0),
    P2::new(1.0, 0.0),
    P2::new(0.0, -1.0),
    P2::new(0.0, 1.0),
];

fn rect_offsets(min: P2, max: P2) -> [f64; 4] {
    [-min.x, max.x, -min.y, max.y]
}

/// Pushes the parameters in (0, 1) where `f(t) = fa + t (fb - fa)` equals -tol and +tol.
fn halfplane_events(fa: f64, fb: f64, tol: f64, ts: &mut Vec<f64>) {
    if fa != fb {
        for level in [-tol, tol] {
            let t = (level - fa) / (fb - fa);
            if t > 0.0 && t < 1.0 {
                ts.push(t);
            }
        }
    }
}

/// Pushes the parameters in (0, 1) where a→b crosses the circle of radius `rad` about c.
fn disc_events(a: P2, b: P2, c: P2, rad: f64, ts: &mut Vec<f64>) {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let (ex, ey) = (a.x - c.x, a.y - c.y);
    let qa = dx * dx + dy * dy;
    let qb = dx * ex + dy * ey;
    let qc = ex * ex + ey * ey - rad * rad;
    let disc = qb * qb - qa * qc;
    if qa > 0.0 && disc > 0.0 {
        let s = disc.sqrt();
        for t in [(-qb - s) / qa, (-qb + s) / qa] {
            if t > 0.0 && t < 1.0 {
                ts.push(t);
            }
        }
    }
}

/// Outward unit normal of the edge p→q of a counter-clockwise polygon.
#[inline]
fn edge_normal(p: P2, q: P2) -> P2 {
    let le = dist(p, q);
    P2::new((q.y - p.y) / le, -(q.x - p.x) / le)
}

/// True when some point of a→b lies within `tol` of the half-planes' intersection (mitred offset).
fn near_halfplanes(a: P2, b: P2, normals: &[P2], offsets: &[f64], tol: f64) -> bool {
    let mut lo = 0.0_f64;
    let mut hi = 1.0_f64;
    for (n, off) in normals.iter().zip(offsets) {
        let fa = n.x * a.x + n.y * a.y - off - tol;
        let fb = n.x * b.x + n.y * b.y - off - tol;
        if fa <= 0.0 && fb <= 0.0 {
            continue;
        }
        if fa > 0.0 && fb > 0.0 {
            return false;
        }
        let t = fa / (fa - fb);
        if fa > 0.0 {
            lo = lo.max(t);
        } else {
            hi = hi.min(t);
        }
        if lo > hi {
            return false;
        }
    }
    true
}

/// True when segment a→b comes within `tol` of the shape (a contact, for the union test).
pub fn near_segment(shape: &Shape, a: P2, b: P2, tol: f64) -> bool {
    match shape {
        Shape::Rect { min, max } => {
            near_halfplanes(a, b, &RECT_NORMALS, &rect_offsets(*min, *max), tol)
        }
        Shape::Circle { center, radius } => dist_point_segment(*center, a, b) <= radius + tol,
        Shape::Convex {
            normals, offsets, ..
        } => near_halfplanes(a, b, normals, offsets, tol),
        Shape::Simple { .. } => shape.distance_to_segment(a, b) <= tol,
    }
}

/// Pushes the parameters in (0, 1) of a→b where the set of the shape's edges (or vertices) within
/// `tol` changes: between two of them its tangent cones stay the same.
pub fn contact_events(shape: &Shape, a: P2, b: P2, tol: f64, ts: &mut Vec<f64>) {
    let f = |n: P2, off: f64, p: P2| n.x * p.x + n.y * p.y - off;
    match shape {
        Shape::Rect { min, max } => {
            for (n, off) in RECT_NORMALS.iter().zip(rect_offsets(*min, *max)) {
                halfplane_events(f(*n, off, a), f(*n, off, b), tol, ts);
            }
        }
        Shape::Convex {
            normals, offsets, ..
        } => {
            for (n, off) in normals.iter().zip(offsets) {
                halfplane_events(f(*n, *off, a), f(*n, *off, b), tol, ts);
            }
        }
        Shape::Circle { center, radius } => disc_events(a, b, *center, radius + tol, ts),
        Shape::Simple { pts } => {
            let mut j = pts.len() - 1;
            for i in 0..pts.len() {
                let (p, q) = (pts[j], pts[i]);
                j = i;
                if crate::geometry::dist_segment_segment(a, b, p, q) <= tol {
                    let le = dist(p, q);
                    halfplane_events(orient(p, q, a) / le, orient(p, q, b) / le, tol, ts);
                }
                if dist_point_segment(q, a, b) <= tol {
                    disc_events(a, b, q, tol, ts);
                }
            }
        }
    }
}

/// Pushes the tangent cones of the shape at p (the directions leading into it) when p lies within
/// `tol` of it: the intersection of its edges' half-planes within `tol` for convex shapes, the
/// tangent half-plane for a circle; for a simple polygon, a wedge at each convex vertex within `tol`,
/// two half-planes at a reflex one, a half-plane at each other edge within `tol`.
pub fn tangent_cones(shape: &Shape, p: P2, tol: f64, cones: &mut Cones) {
    let halfplanes = |normals: &[P2], offsets: &[f64], cones: &mut Cones| {
        let mut active = [P2::new(0.0, 0.0); 8];
        let mut n_active = 0;
        let mut many: Vec<P2> = Vec::new();
        for (n, off) in normals.iter().zip(offsets) {
            let v = n.x * p.x + n.y * p.y - off;
            if v > tol {
                return; // farther than tol from this edge's half-plane: not a contact at p
            }
            if v >= -tol {
                if n_active < active.len() {
                    active[n_active] = *n;
                } else {
                    if many.is_empty() {
                        many.extend_from_slice(&active);
                    }
                    many.push(*n);
                }
                n_active += 1;
            }
        }
        if many.is_empty() {
            cones.push(&active[..n_active]);
        } else {
            cones.push(&many);
        }
    };
    match shape {
        Shape::Rect { min, max } => halfplanes(&RECT_NORMALS, &rect_offsets(*min, *max), cones),
        Shape::Convex {
            normals, offsets, ..
        } => halfplanes(normals, offsets, cones),
        Shape::Circle { center, radius } => {
            let d = dist(p, *center);
            if d <= radius + tol {
                if d > 0.0 {
                    cones.push(&[P2::new((p.x - center.x) / d, (p.y - center.y) / d)]);
                } else {
                    cones.push(&[]);
                }
            }
        }
        Shape::Simple { pts } => {
            let n = pts.len();
            let before = cones.ends.len();
            for i in 0..n {
                let (u, v, w) = (pts[(i + n - 1) % n], pts[i], pts[(i + 1) % n]);
                let (n_in, n_out) = (edge_normal(u, v), edge_normal(v, w));
                if dist(p, v) <= tol {
                    if orient(u, v, w) > 0.0 {
                        cones.push(&[n_in, n_out]);
                    } else {
                        cones.push(&[n_in]);
                        cones.push(&[n_out]);
                    }
                } else if dist(p, w) > tol && dist_point_segment(p, v, w) <= tol {
                    cones.push(&[n_out]);
                }
            }
            if cones.ends.len() == before && point_in_polygon(p, pts) {
                cones.push(&[]); // deep inside: every direction
            }
        }
    }
}

/// Scratch buffers of the union test, reused across calls (no allocation per segment).
#[derive(Default)]
pub struct Scratch {
    pub contacts: Vec<usize>,
    ts: Vec<f64>,
    cones: Cones,
}

/// True when a piece of a→b (or the point a, when a == b) lies inside the union of the contact
/// obstacles `scratch.contacts` and the outside of the bounds (see the module docs). Assumes no
/// single obstacle is entered deeper than `tol`.
pub fn union_covers(
    shapes: &[Shape],
    bounds: [f64; 4],
    a: P2,
    b: P2,
    tol: f64,
    scratch: &mut Scratch,
) -> bool {
    let contacts = std::mem::take(&mut scratch.contacts);
    let covered = covers_in_frames(
        contacts.len(),
        |i| (&shapes[contacts[i]], a, b),
        (|_, _| true, &[]),
        bounds,
        (a, b),
        tol,
        scratch,
    );
    scratch.contacts = contacts;
    covered
}

/// The union test of [`union_covers`] when the contacts move: contact i is `contact(i)` = its
/// shape and the robot's segment in that shape's frame (where the robot sweeps a − v·t → b −
/// v·(t + span) for an obstacle at velocity v); `present(i, τ)` says whether it is there at the
/// leg's fraction τ (where it is not, it is left out), and `instants` are the fractions where an
/// obstacle appears or disappears (both make `presence`). Each frame's segment is linear in the one
/// parameter τ of the leg, so the contact events of every frame, with `instants`, cut the leg into pieces on which every contact's set
/// of edges within `tol` is constant; a piece is blocked when the tangent cones at its midpoint
/// cover every direction. `robot` is the leg in the world (the bounds' frame); when it and every
/// frame's segment are single points, the one instant is tested.
pub fn covers_in_frames<'s>(
    n: usize,
    contact: impl Fn(usize) -> (&'s Shape, P2, P2),
    (present, instants): (impl Fn(usize, f64) -> bool, &[f64]),
    bounds: [f64; 4],
    (a, b): (P2, P2),
    tol: f64,
    scratch: &mut Scratch,
) -> bool {
    let frame = frame_halfplanes(bounds);
    let f = |n: P2, off: f64, p: P2| n.x * p.x + n.y * p.y - off;
    let near_frame = frame
        .iter()
        .filter(|(n, off)| f(*n, *off, a).min(f(*n, *off, b)) <= tol)
        .count();
    if n + near_frame < 2 {
        return false; // one convex or simple obstacle alone is decided by its own test
    }
    let ts = &mut scratch.ts;
    ts.clear();
    ts.push(0.0);
    ts.push(1.0);
    let degenerate = a == b
        && instants.is_empty()
        && (0..n).all(|i| {
            let (_, ca, cb) = contact(i);
            ca == cb
        });
    if !degenerate {
        for i in 0..n {
            let (shape, ca, cb) = contact(i);
            contact_events(shape, ca, cb, tol, ts);
        }
        for (n, off) in &frame {
            halfplane_events(f(*n, *off, a), f(*n, *off, b), tol, ts);
        }
        ts.extend(instants.iter().filter(|&&t| t > 0.0 && t < 1.0));
        ts.sort_by(|u, v| cmp_f64(*u, *v));
    }
    for i in 1..ts.len() {
        let (t0, t1) = (ts[i - 1], ts[i]);
        if t1 <= t0 {
            continue;
        }
        let tm = if degenerate { 0.0 } else { 0.5 * (t0 + t1) };
        let cones = &mut scratch.cones;
        cones.clear();
        for k in (0..n).filter(|&k| present(k, tm)) {
            let (shape, ca, cb) = contact(k);
            let m = P2::new(ca.x + tm * (cb.x - ca.x), ca.y + tm * (cb.y - ca.y));
            tangent_cones(shape, m, tol, cones);
        }
        let m = P2::new(a.x + tm * (b.x - a.x), a.y + tm * (b.y - a.y));
        for (n, off) in &frame {
            let v = f(*n, *off, m);
            if v >= -tol && v <= tol {
                cones.push(&[*n]);
            }
        }
        if cones.cover_all() {
            return true;
        }
        if degenerate {
            break;
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Shape {
        Shape::rect(P2::new(x0, y0), P2::new(x1, y1)).unwrap()
    }

    fn covers(shapes: &[Shape], a: P2, b: P2) -> bool {
        let tol = 1e-9 * 100.0 * 2f64.sqrt();
        let mut s = Scratch {
            contacts: (0..shapes.len())
                .filter(|&k| near_segment(&shapes[k], a, b, tol))
                .collect(),
            ..Scratch::default()
        };
        union_covers(shapes, [0.0, 0.0, 100.0, 100.0], a, b, tol, &mut s)
    }

    #[test]
    fn shared_edge_is_inside_the_union() {
        let wall = [rect(45.0, 0.0, 55.0, 50.0), rect(45.0, 50.0, 55.0, 100.0)];
        assert!(covers(&wall, P2::new(10.0, 50.0), P2::new(90.0, 50.0)));
        assert!(covers(&wall, P2::new(50.0, 50.0), P2::new(50.0, 50.0)));
        // Along the wall's outer face: boundary only.
        assert!(!covers(&wall, P2::new(45.0, 10.0), P2::new(45.0, 90.0)));
        assert!(!covers(&wall, P2::new(45.0, 50.0), P2::new(45.0, 50.0)));
    }

    #[test]
    fn flush_with_the_bounds_is_inside() {
        let o = [rect(45.0, 0.0, 55.0, 100.0)];
        assert!(covers(&o, P2::new(10.0, 0.0), P2::new(90.0, 0.0)));
        assert!(!covers(&o, P2::new(10.0, 0.0), P2::new(40.0, 0.0)));
        assert!(!covers(&o, P2::new(45.0, 0.0), P2::new(45.0, 0.0)));
    }

    #[test]
    fn pinch_point_stays_open() {
        let o = [rect(40.0, 40.0, 50.0, 50.0), rect(50.0, 50.0, 60.0, 60.0)];
        assert!(!covers(&o, P2::new(40.0, 60.0), P2::new(60.0, 40.0)));
        assert!(!covers(&o, P2::new(50.0, 50.0), P2::new(60.0, 40.0)));
        assert!(!covers(&o, P2::new(50.0, 50.0), P2::new(50.0, 50.0)));
    }

    #[test]
    fn t_junction_and_polygons() {
        let o = [
            rect(0.0, 0.0, 10.0, 10.0),
            rect(10.0, 0.0, 20.0, 5.0),
            rect(10.0, 5.0, 20.0, 10.0),
        ];
        assert!(covers(&o, P2::new(10.0, 1.0), P2::new(10.0, 9.0)));
        assert!(covers(&o, P2::new(12.0, 5.0), P2::new(18.0, 5.0)));
        assert!(!covers(&o, P2::new(0.0, 10.0), P2::new(20.0, 10.0)));
        // A triangle sharing the hypotenuse with another.
        let t = [
            Shape::polygon(&[
                P2::new(30.0, 30.0),
                P2::new(60.0, 30.0),
                P2::new(30.0, 60.0),
            ])
            .unwrap(),
            Shape::polygon(&[
                P2::new(60.0, 30.0),
                P2::new(60.0, 60.0),
                P2::new(30.0, 60.0),
            ])
            .unwrap(),
        ];
        assert!(covers(&t, P2::new(55.0, 35.0), P2::new(35.0, 55.0)));
        assert!(!covers(&t, P2::new(30.0, 30.0), P2::new(60.0, 30.0)));
        // An L-shaped simple polygon beside a square filling its notch.
        let l = [
            Shape::polygon(&[
                P2::new(0.0, 20.0),
                P2::new(20.0, 20.0),
                P2::new(20.0, 30.0),
                P2::new(10.0, 30.0),
                P2::new(10.0, 40.0),
                P2::new(0.0, 40.0),
            ])
            .unwrap(),
            rect(10.0, 30.0, 20.0, 40.0),
        ];
        assert!(covers(&l, P2::new(10.0, 31.0), P2::new(10.0, 39.0)));
        assert!(covers(&l, P2::new(11.0, 30.0), P2::new(19.0, 30.0)));
        assert!(!covers(&l, P2::new(20.0, 21.0), P2::new(20.0, 39.0)));
    }

    #[test]
    fn cones_cover() {
        let mut c = Cones::default();
        c.push(&[P2::new(0.0, 1.0)]);
        assert!(!c.cover_all());
        c.push(&[P2::new(0.0, -1.0)]);
        assert!(c.cover_all());
        c.clear();
        c.push(&[P2::new(1.0, 0.0), P2::new(0.0, 1.0)]);
        c.push(&[P2::new(-1.0, 0.0), P2::new(0.0, -1.0)]);
        assert!(!c.cover_all());
        c.push(&[P2::new(1.0, 0.0)]);
        c.push(&[P2::new(-1.0, 0.0)]);
        assert!(c.cover_all());
    }
}
