//! Angular shadows: the directions from a point p in which a convex obstacle hides everything
//! farther than it. A segment from p to a point in an obstacle's shadow crosses its interior, so
//! it is blocked without a collision test; and once the shadows of obstacles nearer than a
//! distance, the directions no edge may take and those that leave the bounds cover every
//! direction, nothing at that distance or beyond can be seen. The global roadmap's corner edges
//! (`Environment::roadmap_neighbours`) are found so, ring by ring of the corner grid around the
//! corner, instead of testing every corner of the map.
//!
//! Directions are pseudo-angles (`pseudo_angle`: no trigonometry per corner) kept in buckets for
//! the per-corner question and in a union of ranges for the closing one.
//!
//! Rust only: the reference tests every pair, and the edges are the same (a shadow only skips
//! segments that the exact test blocks, with margins well above the tolerance; a Rust test
//! compares both ways on every corner of random fields of squares, walls, grid cells, convex
//! polygons and circles).

use crate::geometry::{Shape, P2};

/// A shadow: the directions from `lo` to `hi` counter-clockwise, as pseudo-angles (`lo > hi` when
/// it wraps past 0), hiding points farther than `far` from the viewpoint.
#[derive(Clone, Copy, Debug)]
struct Arc {
    lo: f64,
    hi: f64,
    far: f64,
}

/// The pseudo-angle of direction (dx, dy): in [0, 4), counter-clockwise from +x, growing with
/// the angle (by between ½ and 1 per radian) and costing no trigonometry.
#[inline]
pub fn pseudo_angle(dx: f64, dy: f64) -> f64 {
    let t = dy / (dx.abs() + dy.abs());
    let a = if dx >= 0.0 { t } else { 2.0 - t };
    if a < 0.0 {
        a + 4.0
    } else {
        a.min(4.0 - f64::EPSILON * 4.0)
    }
}

/// A direction of pseudo-angle a in [0, 4] (`pseudo_angle`'s inverse, |dx| + |dy| = 1).
#[inline]
pub fn direction(a: f64) -> (f64, f64) {
    if a <= 1.0 {
        (1.0 - a, a)
    } else if a <= 2.0 {
        (1.0 - a, 2.0 - a)
    } else if a <= 3.0 {
        (a - 3.0, 2.0 - a)
    } else {
        (a - 3.0, a - 4.0)
    }
}

/// A pseudo-angle brought into [0, 4) (for one within 4 of it).
#[inline]
fn wrap(a: f64) -> f64 {
    if a >= 4.0 {
        a - 4.0
    } else if a < 0.0 {
        a + 4.0
    } else {
        a
    }
}

/// Buckets of direction (each 2π / 512 wide): `Shadows::hides` asks a bucket instead of every
/// shadow (1 024 of them made filling them a sixth of a maze query).
const BUCKETS: usize = 512;

/// The bucket of pseudo-angle t in [0, 4).
#[inline]
fn bucket(t: f64) -> usize {
    ((t * (BUCKETS as f64 / 4.0)) as usize).min(BUCKETS - 1)
}

impl Arc {
    /// True when the range from pseudo-angle `a` to `b` (a ≤ b, not wrapping) lies in the arc.
    fn holds(&self, a: f64, b: f64) -> bool {
        if self.lo <= self.hi {
            self.lo <= a && b <= self.hi
        } else {
            a >= self.lo || b <= self.hi
        }
    }
}

/// The buckets wholly inside `arc`, as at most two ranges of indices (it may wrap past bucket 0):
/// plain slices, so that filling them is one vectorised pass each.
#[inline]
fn inner_buckets(arc: &Arc) -> [std::ops::Range<usize>; 2] {
    let (first, last) = (bucket(arc.lo), bucket(arc.hi));
    if arc.lo <= arc.hi {
        [(first + 1).min(last)..last, 0..0]
    } else {
        [(first + 1).min(BUCKETS)..BUCKETS, 0..last]
    }
}

/// The shadows cast around one viewpoint, gathered as the obstacles near it are met.
pub struct Shadows {
    p: P2,
    /// Obstacles need this much room (workspace units) inside a shadow's edges and across them: ten
    /// times the tolerance, so a skipped segment would enter them deeper than it.
    margin: f64,
    /// Per bucket, the least `far` of the shadows covering all of it.
    buckets: Vec<f64>,
    /// Shadows recorded.
    shadows: usize,
    /// The workspace bounds: a ray leaves them after a known distance.
    bounds: [f64; 4],
    /// Shadows not yet in `covered` (their obstacles reach past the distances asked so far).
    pending: Vec<Arc>,
    /// The directions covered (shadows of obstacles nearer than the distance last asked, and the
    /// excluded ranges): disjoint ranges [lo, hi] of pseudo-angle in [0, 4), ascending.
    covered: Vec<(f64, f64)>,
    /// The gaps between `covered`'s ranges (`open`'s buffer).
    gaps: Vec<(f64, f64)>,
}

impl Shadows {
    /// An empty set of shadows around p, in `bounds`; `tol` is the environment's grazing tolerance.
    pub fn new(p: P2, bounds: [f64; 4], tol: f64) -> Shadows {
        Shadows {
            p,
            margin: 10.0 * tol,
            buckets: vec![f64::INFINITY; BUCKETS],
            shadows: 0,
            bounds,
            pending: Vec::new(),
            covered: Vec::new(),
            gaps: Vec::new(),
        }
    }

    /// A placeholder holding no buffers (nothing allocated).
    pub const fn empty() -> Shadows {
        Shadows {
            p: P2::new(0.0, 0.0),
            margin: 0.0,
            buckets: Vec::new(),
            shadows: 0,
            bounds: [0.0; 4],
            pending: Vec::new(),
            covered: Vec::new(),
            gaps: Vec::new(),
        }
    }

    /// `Shadows::new` reusing the buffers of `old` (no allocation).
    pub fn reuse(mut old: Shadows, p: P2, bounds: [f64; 4], tol: f64) -> Shadows {
        old.buckets.fill(f64::INFINITY);
        old.pending.clear();
        old.covered.clear();
        Shadows {
            p,
            margin: 10.0 * tol,
            shadows: 0,
            bounds,
            ..old
        }
    }

    /// The direction of q from the viewpoint, a pseudo-angle (`pseudo_angle`).
    #[inline]
    pub fn angle(&self, q: P2) -> f64 {
        pseudo_angle(q.x - self.p.x, q.y - self.p.y)
    }

    /// Records a shadow in the buckets it covers wholly, and for `closed_beyond`.
    fn push(&mut self, arc: Arc) {
        self.shadows += 1;
        for range in inner_buckets(&arc) {
            for x in &mut self.buckets[range] {
                *x = x.min(arc.far);
            }
        }
        self.pending.push(arc);
    }

    /// Adds `arc`'s directions to `covered`.
    fn cover(&mut self, arc: Arc) {
        if arc.lo > arc.hi {
            self.cover_range(arc.lo, 4.0);
            self.cover_range(0.0, arc.hi);
        } else {
            self.cover_range(arc.lo, arc.hi);
        }
    }

    fn cover_range(&mut self, lo: f64, hi: f64) {
        let c = &mut self.covered;
        // The ranges it meets are c[i..j]; they and it become one.
        let i = c.partition_point(|r| r.1 < lo);
        let j = c.partition_point(|r| r.0 <= hi);
        if i == j {
            c.insert(i, (lo, hi));
        } else {
            c[i] = (c[i].0.min(lo), c[j - 1].1.max(hi));
            c.drain(i + 1..j);
        }
    }

    /// Marks the directions strictly between pseudo-angles `from` and `to` (counter-clockwise,
    /// under half a turn apart), narrowed by `shrink` at both ends, as holding nothing to see.
    pub fn exclude(&mut self, from: f64, to: f64, shrink: f64) {
        let width = wrap(to - from);
        if width > 2.0 * shrink && width < 2.0 {
            self.cover(Arc {
                lo: wrap(from + shrink),
                hi: wrap(to - shrink),
                far: 0.0,
            });
        }
    }

    /// True when every direction is excluded, leaves the bounds before `dist`, or is in the shadow
    /// of an obstacle nearer than `dist`: nothing at `dist` or farther can be seen.
    pub fn closed_beyond(&mut self, dist: f64) -> bool {
        let mut k = 0;
        while k < self.pending.len() {
            if self.pending[k].far < dist {
                let arc = self.pending.swap_remove(k);
                self.cover(arc);
            } else {
                k += 1;
            }
        }
        // The gaps between the covered ranges must each lie where rays leave the bounds (found
        // at the first gap: a closed circle needs none).
        let mut exits = None;
        for (from, to) in gaps_between(&self.covered) {
            let sides: &[Option<Arc>; 4] = exits.get_or_insert_with(|| self.exits(dist));
            if !sides.iter().flatten().any(|e| e.holds(from, to)) {
                return false;
            }
        }
        true
    }

    /// The directions whose ray leaves the bounds before `dist`, one range per side (narrowed).
    fn exits(&self, dist: f64) -> [Option<Arc>; 4] {
        let [x0, y0, x1, y1] = self.bounds;
        let p = self.p;
        [
            (p.x - x0, (-1.0, 0.0)),
            (x1 - p.x, (1.0, 0.0)),
            (p.y - y0, (0.0, -1.0)),
            (y1 - p.y, (0.0, 1.0)),
        ]
        .map(|(gap, (nx, ny))| {
            // Within the angle of cosine c of the side's normal, a ray meets the side before
            // `dist`: its edges are the normal turned by that angle each way (no trigonometry),
            // narrowed by 1e-6 of pseudo-angle (at least 1e-6 rad).
            let c = (gap.max(0.0) / dist).min(1.0);
            let s = (1.0 - c * c).sqrt();
            let lo = pseudo_angle(nx * c + ny * s, ny * c - nx * s);
            let hi = pseudo_angle(nx * c - ny * s, ny * c + nx * s);
            (wrap(hi - lo + 4.0) > 2e-6).then(|| Arc {
                lo: wrap(lo + 1e-6),
                hi: wrap(hi - 1e-6),
                far: 0.0,
            })
        })
    }

    /// Adds the shadow of `shape` when it is convex (a rectangle or a convex polygon), thick enough
    /// and far enough from the viewpoint for its shadow to be certain, and not wholly in the
    /// shadows of nearer obstacles; otherwise nothing.
    pub fn add(&mut self, shape: &Shape) {
        match shape {
            Shape::Rect { min, max } => self.add_rect(*min, *max),
            Shape::Convex { pts, .. } if inradius(shape) >= 10.0 * self.margin => {
                let (mut lo, mut hi) = (pts[0], pts[0]);
                for q in pts {
                    lo = P2::new(lo.x.min(q.x), lo.y.min(q.y));
                    hi = P2::new(hi.x.max(q.x), hi.y.max(q.y));
                }
                if box_distance(self.p, lo, hi) > self.margin {
                    let c = pts
                        .iter()
                        .fold(P2::new(0.0, 0.0), |s, q| P2::new(s.x + q.x, s.y + q.y));
                    let base = self.angle(P2::new(c.x / pts.len() as f64, c.y / pts.len() as f64));
                    let (mut a, mut b, mut far2) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
                    for &q in pts {
                        let t = wrap(self.angle(q) - base + 2.0) - 2.0; // in [−2, 2)
                        a = a.min(t);
                        b = b.max(t);
                        far2 = far2.max((q.x - self.p.x).powi(2) + (q.y - self.p.y).powi(2));
                    }
                    let near = box_distance(self.p, lo, hi);
                    self.add_span(base + a, base + b, near, far2.sqrt());
                }
            }
            _ => {}
        }
    }

    /// Adds the shadow of the rectangle [lo, hi], when it is thick and far enough (see `add`).
    fn add_rect(&mut self, lo: P2, hi: P2) {
        let near = box_distance(self.p, lo, hi);
        if (hi.x - lo.x).min(hi.y - lo.y) < 10.0 * self.margin || near <= self.margin {
            return;
        }
        let p = self.p;
        // The two vertices that bound the rectangle's directions, by where p lies around it.
        let (left, right) = (p.x < lo.x, p.x > hi.x);
        let (below, above) = (p.y < lo.y, p.y > hi.y);
        let (u, v) = match (left, right, below, above) {
            (true, _, true, _) => (P2::new(lo.x, hi.y), P2::new(hi.x, lo.y)),
            (true, _, _, true) => (lo, hi),
            (true, _, _, _) => (lo, P2::new(lo.x, hi.y)),
            (_, true, true, _) => (lo, hi),
            (_, true, _, true) => (P2::new(lo.x, hi.y), P2::new(hi.x, lo.y)),
            (_, true, _, _) => (P2::new(hi.x, lo.y), hi),
            (_, _, true, _) => (lo, P2::new(hi.x, lo.y)),
            _ => (P2::new(lo.x, hi.y), hi),
        };
        let (tu, tv) = (self.angle(u), self.angle(v));
        // Counter-clockwise from a to b is the short way round (under half a turn: 2).
        let (a, b) = if wrap(tv - tu) < 2.0 {
            (tu, tv)
        } else {
            (tv, tu)
        };
        // The farthest vertex is the one opposite p's side, in each axis.
        let fx = (p.x - lo.x).abs().max((p.x - hi.x).abs());
        let fy = (p.y - lo.y).abs().max((p.y - hi.y).abs());
        self.add_span(a, a + wrap(b - a), near, (fx * fx + fy * fy).sqrt())
    }

    /// The shadow of pseudo-angles a..b (b > a) of an obstacle between `near` and `far` of p,
    /// unless the obstacle itself lies wholly in nearer shadows (it would hide nothing more).
    fn add_span(&mut self, a: f64, b: f64, near: f64, far: f64) {
        // Inside by an angle whose offset at the obstacle's nearest point is twice the margin: a
        // pseudo-angle moves by at most 1 per radian, so d of it is at least d radians.
        let d = 2.0 * (self.margin / near) + 1e-9;
        if b - a <= 2.0 * d || b - a >= 2.0 {
            return;
        }
        // Behind nearer shadows in every bucket it spans: it hides nothing they do not.
        let (first, last) = (bucket(wrap(a)), bucket(wrap(b)));
        let spanned = if first <= last {
            [first..last + 1, 0..0]
        } else {
            [first..BUCKETS, 0..last + 1]
        };
        if spanned
            .into_iter()
            .all(|r| self.buckets[r].iter().all(|&x| x < near))
        {
            return;
        }
        self.push(Arc {
            lo: wrap(a + d),
            hi: wrap(b - d),
            far,
        });
    }

    /// The directions not covered as of the last `closed_beyond(dist)` (nothing there at `dist` or
    /// farther is seen otherwise): ascending ranges [lo, hi] of pseudo-angle in [0, 4].
    pub fn open(&mut self) -> &[(f64, f64)] {
        self.gaps.clear();
        self.gaps.extend(gaps_between(&self.covered));
        &self.gaps
    }

    /// True when the segment from the viewpoint to q, `len` long, crosses an obstacle whose shadow
    /// holds q.
    #[inline]
    pub fn hides(&self, q: P2, len: f64) -> bool {
        self.shadows > 0 && self.buckets[bucket(self.angle(q))] < len
    }
}

/// The ranges of pseudo-angle in [0, 4] between the disjoint ascending ranges `covered`,
/// ascending.
fn gaps_between(covered: &[(f64, f64)]) -> impl Iterator<Item = (f64, f64)> + '_ {
    let mut from = 0.0;
    let ends = covered.iter().chain(std::iter::once(&(4.0, 4.0)));
    ends.filter_map(move |&(lo, hi)| {
        let gap = (lo > from).then_some((from, lo));
        from = f64::max(from, hi);
        gap
    })
}

/// The distance from p to the box [lo, hi] (0 inside).
#[inline]
fn box_distance(p: P2, lo: P2, hi: P2) -> f64 {
    let dx = (lo.x - p.x).max(p.x - hi.x).max(0.0);
    let dy = (lo.y - p.y).max(p.y - hi.y).max(0.0);
    (dx * dx + dy * dy).sqrt()
}

/// A lower bound on a convex polygon's inradius: the least distance from its vertex centroid to an
/// edge line (0 for other shapes).
fn inradius(shape: &Shape) -> f64 {
    match shape {
        Shape::Convex {
            pts,
            normals,
            offsets,
        } => {
            let c = pts
                .iter()
                .fold(P2::new(0.0, 0.0), |s, q| P2::new(s.x + q.x, s.y + q.y));
            let c = P2::new(c.x / pts.len() as f64, c.y / pts.len() as f64);
            normals
                .iter()
                .zip(offsets)
                .map(|(n, o)| o - (n.x * c.x + n.y * c.y))
                .fold(f64::INFINITY, f64::min)
        }
        _ => 0.0,
    }
}
