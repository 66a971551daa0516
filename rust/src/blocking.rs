//! The departures one mover piece blocks on a leg: the robot's clearance to a convex shape, as a
//! function of its departure, is convex (a partial minimum of a convex function over a convex
//! set), so they form one interval: for a disc, in closed form (quadratics); for other shapes, by a
//! golden-section search for the least clearance and a bisection either side to 1e-12 relative; a
//! non-convex polygon is tested as its convex hull (never more permissive). Buckets over the
//! workspace list the pieces that may come near a leg.
//! The movers a plan is timed among ([`Traffic`]) keep their pieces and buckets ([`Lanes`]), made
//! once: the fitness times every path of a run among the same movers.
//!
//! No twin: the safe-interval searches above it ([`crate::sipp`]) check every wait and leg they
//! follow by the exact swept test; Rust tests (`sipp::tests`) scan the intervals against it and
//! hold the disc's closed form to the search it replaces.

use std::borrow::Cow;
use std::sync::OnceLock;

use crate::geometry::{cmp_f64, dist, Shape, P2};
use crate::motion::{Mover, Pace};

/// Golden-section steps of the least-clearance search (the bracket shrinks 0.618× a step).
const GOLDEN_STEPS: usize = 90;
/// Bisection steps for an interval's ends.
const BISECT_STEPS: usize = 64;

/// One mover piece as the interval search sees it: the mover with a convex shape (a non-convex
/// polygon's hull) and its box at time 0.
#[derive(Clone, Debug)]
pub(crate) struct Piece {
    pub(crate) m: Mover,
    lo: P2,
    hi: P2,
}

impl Piece {
    pub(crate) fn of(m: &Mover) -> Piece {
        let shape = match &m.shape {
            Shape::Simple { pts } => Shape::polygon(&hull(pts)).unwrap_or_else(|_| m.shape.clone()),
            s => s.clone(),
        };
        let (lo, hi) = shape.aabb();
        Piece {
            m: Mover { shape, ..m.clone() },
            lo,
            hi,
        }
    }

    /// The robot's clearance to this piece on the leg a → b of `span` seconds left at `tau`
    /// (only the part inside the window; `INFINITY` when the leg misses it).
    pub(crate) fn clearance(&self, a: P2, b: P2, span: f64, tau: f64) -> f64 {
        let m = &self.m;
        if tau + span < m.appears || tau > m.disappears {
            return f64::INFINITY;
        }
        let (pa, pb, t, s) = m.window_part(a, b, tau, span);
        let (ra, rb) = m.frame(pa, pb, t, s);
        m.shape.distance_to_segment(ra, rb)
    }

    /// The departures in [lo, hi] at which the leg comes nearer than `need`: one open interval
    /// (t1, t2), t1 and t2 departures that keep `need` (t1 just below lo when lo is blocked),
    /// or `None`.
    pub(crate) fn blocked(
        &self,
        a: P2,
        b: P2,
        span: f64,
        lo: f64,
        hi: f64,
        need: f64,
    ) -> Option<(f64, f64)> {
        let (dlo, dhi) = self.window(a, b, span, (lo, hi), need)?;
        match self.m.shape {
            Shape::Circle { center, radius } => {
                self.disc_blocked(a, b, span, (dlo, dhi), center, radius + need)
            }
            _ => self.searched_blocked(a, b, span, (dlo, dhi), need),
        }
    }

    /// [`Piece::blocked`] for a disc piece of centre `c` (at time 0), in closed form: the
    /// departures τ in [dlo, dhi] at which the robot's centre comes nearer than `reach` (the
    /// disc's radius plus the clearance needed) to the disc's centre. The nearest approach over
    /// the leg's part inside the window lies at one of its ends (the leg's, or where the piece
    /// appears or disappears) or where the relative motion passes the centre closest; each case
    /// is a relative position linear in τ, within an interval of τ where it applies, and blocks
    /// where a quadratic is negative. The blocked set is one interval: their hull.
    fn disc_blocked(
        &self,
        a: P2,
        b: P2,
        span: f64,
        (dlo, dhi): (f64, f64),
        c: P2,
        reach: f64,
    ) -> Option<(f64, f64)> {
        let (ap, dis) = (self.m.appears, self.m.disappears);
        let v = self.m.velocity;
        let u = if span > 0.0 {
            P2::new((b.x - a.x) / span, (b.y - a.y) / span)
        } else {
            P2::new(0.0, 0.0)
        };
        // The relative position at leg time s of a departure at τ: p + A·s + B·τ.
        let p = P2::new(a.x - c.x, a.y - c.y);
        let am = P2::new(u.x - v.x, u.y - v.y);
        let bm = P2::new(-v.x, -v.y);
        let at = |s: f64| P2::new(p.x + am.x * s, p.y + am.y * s);
        let ba = P2::new(bm.x - am.x, bm.y - am.y);
        let mut hull: Option<(f64, f64)> = None;
        let mut add = |q: P2, d: P2, lo: f64, hi: f64| {
            if let Some((t1, t2)) = quadratic_within(q, d, reach, lo.max(dlo), hi.min(dhi)) {
                hull = Some(hull.map_or((t1, t2), |(h1, h2)| (h1.min(t1), h2.max(t2))));
            }
        };
        add(p, bm, ap, dis); // the leg's start, s = 0
        add(at(span), bm, ap - span, dis - span); // its end, s = span
        if ap.is_finite() {
            add(at(ap), ba, ap - span, ap); // s = ap − τ: the piece appears mid-leg
        }
        if dis.is_finite() {
            add(at(dis), ba, dis - span, dis); // s = dis − τ: it disappears mid-leg
        }
        let aa = am.x * am.x + am.y * am.y;
        if span > 0.0 && aa > 0.0 {
            // The closest point of the relative motion, s*(τ) = σ0 + σ1·τ, where it lies inside
            // the leg's part in the window.
            let (s0, s1) = (
                -(am.x * p.x + am.y * p.y) / aa,
                -(am.x * bm.x + am.y * bm.y) / aa,
            );
            let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
            for (c0, c1) in [
                (s0, s1),
                (span - s0, -s1),
                (s0 - ap, s1 + 1.0),
                (dis - s0, -(s1 + 1.0)),
            ] {
                (lo, hi) = at_least_zero(c0, c1, lo, hi);
            }
            let d = P2::new(bm.x + am.x * s1, bm.y + am.y * s1);
            add(at(s0), d, lo, hi);
        }
        hull
    }

    /// [`Piece::blocked`] by search whatever the shape (what the disc's closed form replaces).
    #[cfg(test)]
    pub(crate) fn blocked_by_search(
        &self,
        a: P2,
        b: P2,
        span: f64,
        (lo, hi): (f64, f64),
        need: f64,
    ) -> Option<(f64, f64)> {
        let (dlo, dhi) = self.window(a, b, span, (lo, hi), need)?;
        self.searched_blocked(a, b, span, (dlo, dhi), need)
    }

    /// The departures in [lo, hi] at which the leg overlaps the piece's window, [dlo, dhi];
    /// `None` when none, or when their boxes keep `need` apart.
    fn window(
        &self,
        a: P2,
        b: P2,
        span: f64,
        (lo, hi): (f64, f64),
        need: f64,
    ) -> Option<(f64, f64)> {
        let (dlo, dhi) = (lo.max(self.m.appears - span), hi.min(self.m.disappears));
        (dlo <= dhi && self.may_meet(a, b, span, dlo, dhi, need)).then_some((dlo, dhi))
    }

    /// [`Piece::blocked`] by search: a golden-section search for the least clearance on
    /// [dlo, dhi], then a bisection either side.
    fn searched_blocked(
        &self,
        a: P2,
        b: P2,
        span: f64,
        (dlo, dhi): (f64, f64),
        need: f64,
    ) -> Option<(f64, f64)> {
        let c = |tau: f64| self.clearance(a, b, span, tau);
        // The least clearance: c is convex on [dlo, dhi].
        let (mut x0, mut x1) = (dlo, dhi);
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let (mut p, mut q) = (x1 - g * (x1 - x0), x0 + g * (x1 - x0));
        let (mut cp, mut cq) = (c(p), c(q));
        let (c_lo, c_hi) = (c(dlo), c(dhi));
        let mut best = (c_lo, dlo).min_by_clearance((c_hi, dhi));
        // The clearance changes at most this fast with the departure (the frame's ends move at
        // the robot's and the piece's speeds): a bracket whose ends keep need + lip · width
        // holds no departure nearer than need.
        let v = self.m.velocity;
        let lip = (v.x.hypot(v.y) + dist(a, b) / span.max(f64::MIN_POSITIVE)).min(f64::MAX);
        for _ in 0..GOLDEN_STEPS {
            best = best.min_by_clearance((cp, p)).min_by_clearance((cq, q));
            if best.0 < need || x1 - x0 <= 1e-13 * (1.0 + x0.abs()) {
                break;
            }
            if cp.max(cq) - lip * (x1 - x0) >= need {
                return None;
            }
            if cp <= cq {
                (x1, q, cq) = (q, p, cp);
                p = x1 - g * (x1 - x0);
                cp = c(p);
            } else {
                (x0, p, cp) = (p, q, cq);
                q = x0 + g * (x1 - x0);
                cq = c(q);
            }
        }
        let (cmin, at) = best;
        if cmin >= need {
            return None;
        }
        let t1 = if c_lo < need {
            below(dlo)
        } else {
            bisect(dlo, at, |t| c(t) >= need)
        };
        let t2 = if c_hi < need {
            dhi
        } else {
            bisect(dhi, at, |t| c(t) >= need)
        };
        Some((t1, t2))
    }

    /// False when the leg, left at any time in [lo, hi], stays `need` away from the piece's box:
    /// in its frame the leg sweeps the parallelogram of its ends at the window's two ends.
    fn may_meet(&self, a: P2, b: P2, span: f64, lo: f64, hi: f64, need: f64) -> bool {
        let v = self.m.velocity;
        // Where the piece is while the robot may be on the leg, against the leg's own box.
        let (ta, tb) = (lo.max(self.m.appears), (hi + span).min(self.m.disappears));
        let (sl, sh) = (
            P2::new(
                self.lo.x + (v.x * ta).min(v.x * tb),
                self.lo.y + (v.y * ta).min(v.y * tb),
            ),
            P2::new(
                self.hi.x + (v.x * ta).max(v.x * tb),
                self.hi.y + (v.y * ta).max(v.y * tb),
            ),
        );
        let (ll, lh) = (
            P2::new(a.x.min(b.x), a.y.min(b.y)),
            P2::new(a.x.max(b.x), a.y.max(b.y)),
        );
        let gap2 = box_gap2((sl, sh), (ll, lh));
        if gap2.is_finite() && gap2 >= need * need {
            return false;
        }
        let pts = [
            P2::new(a.x - v.x * lo, a.y - v.y * lo),
            P2::new(a.x - v.x * hi, a.y - v.y * hi),
            P2::new(b.x - v.x * (lo + span), b.y - v.y * (lo + span)),
            P2::new(b.x - v.x * (hi + span), b.y - v.y * (hi + span)),
        ];
        let (mut bl, mut bh) = (pts[0], pts[0]);
        for p in &pts[1..] {
            bl = P2::new(bl.x.min(p.x), bl.y.min(p.y));
            bh = P2::new(bh.x.max(p.x), bh.y.max(p.y));
        }
        let gap2 = box_gap2((self.lo, self.hi), (bl, bh));
        gap2 < need * need || !gap2.is_finite()
    }
}

/// The τ in [lo, hi] at which |q + d·τ| < reach (q, d: a position and its rate), as the open
/// interval between the roots of the quadratic, clipped as [`Piece::blocked`] says; `None`
/// when none or a single instant.
/// Touching is not blocking, and a pass that comes no nearer than [`GRAZE`] · (|q| + reach)
/// inside reach is touching: on a grid, movers pass cell centres at exactly two radii, and the
/// roots of a rounded quadratic would block an instant of width √ε there.
fn quadratic_within(q: P2, d: P2, reach: f64, lo: f64, hi: f64) -> Option<(f64, f64)> {
    if lo > hi || lo.is_nan() || hi.is_nan() {
        return None;
    }
    let a = d.x * d.x + d.y * d.y;
    let bh = q.x * d.x + q.y * d.y;
    let qq2 = q.x * q.x + q.y * q.y;
    let eps = GRAZE * (qq2.sqrt() + reach);
    // The nearest approach over all τ, and its depth inside reach.
    let nearest2 = if a > 0.0 {
        (qq2 - bh * bh / a).max(0.0)
    } else {
        qq2
    };
    if reach - nearest2.sqrt() <= eps {
        return None;
    }
    if a == 0.0 {
        return (lo < hi).then_some((below(lo), hi));
    }
    let c = qq2 - reach * reach;
    let disc = bh * bh - a * c;
    if disc <= 0.0 || disc.is_nan() {
        return None;
    }
    // The roots without cancellation: q' = −(b + sign(b)·√disc), then q'/a and c/q'.
    let root = disc.sqrt();
    let qq = -(bh + root.copysign(bh));
    let (x, y) = (qq / a, c / qq); // qq ≠ 0: disc > 0
    let (r1, r2) = (x.min(y), x.max(y));
    // Open at a root (touching there), closed at lo when blocked there; a single instant is
    // touching.
    (r1.max(lo) < r2.min(hi)).then_some((r1.max(below(lo)), r2.min(hi)))
}

/// A time just below x (x itself when not finite): where an interval closed at x starts, as an
/// open one.
fn below(x: f64) -> f64 {
    if x.is_finite() {
        x - (x.abs() * f64::EPSILON).max(f64::MIN_POSITIVE)
    } else {
        x
    }
}

/// How deep inside reach (relative to the distances involved) a disc pass must come to block.
const GRAZE: f64 = 1e-12;

/// [lo, hi] cut to where c0 + c1·τ ≥ 0.
fn at_least_zero(c0: f64, c1: f64, lo: f64, hi: f64) -> (f64, f64) {
    if c1 > 0.0 {
        (lo.max(-c0 / c1), hi)
    } else if c1 < 0.0 {
        (lo, hi.min(-c0 / c1))
    } else if c0 >= 0.0 {
        (lo, hi)
    } else {
        (f64::INFINITY, f64::NEG_INFINITY)
    }
}

/// The squared gap between two boxes (lo, hi) (0 when they meet; NaN or inf from unbounded ones).
fn box_gap2((alo, ahi): (P2, P2), (blo, bhi): (P2, P2)) -> f64 {
    let dx = (alo.x - bhi.x).max(blo.x - ahi.x).max(0.0);
    let dy = (alo.y - bhi.y).max(blo.y - ahi.y).max(0.0);
    dx * dx + dy * dy
}

/// The pieces by where they can be: a uniform grid of buckets over the workspace, each piece in
/// the buckets its box over its whole window (padded by the clearance needed) covers; a piece
/// whose window is unbounded while it moves can be anywhere.
#[derive(Clone, Debug)]
pub(crate) struct Buckets {
    origin: P2,
    cell: f64,
    nx: usize,
    ny: usize,
    cells: Vec<Vec<u32>>,
    anywhere: Vec<u32>,
}

/// What one search's bucket queries mark (so each piece is listed once a query): per piece, the
/// query that listed it last.
#[derive(Default)]
pub(crate) struct Marks {
    stamp: Vec<u32>,
    query: u32,
}

impl Marks {
    /// Ready for queries among `n` pieces (the buffer kept).
    pub(crate) fn reset(&mut self, n: usize) {
        self.stamp.clear();
        self.stamp.resize(n, u32::MAX);
        self.query = 0;
    }
}

/// Buckets per side at most (fewer for few pieces: a search along a short route among a handful of
/// movers would spend more on empty buckets than on the pieces).
const BUCKETS_PER_SIDE: usize = 32;

impl Buckets {
    pub(crate) fn new(bounds: [f64; 4], pieces: &[Piece], pad: f64) -> Buckets {
        let (w, h) = (bounds[2] - bounds[0], bounds[3] - bounds[1]);
        let side =
            ((2.0 * (pieces.len() as f64).sqrt()).ceil() as usize).clamp(1, BUCKETS_PER_SIDE);
        let cell = w.max(h) / side as f64;
        let nx = ((w / cell).ceil() as usize).max(1);
        let ny = ((h / cell).ceil() as usize).max(1);
        let mut b = Buckets {
            origin: P2::new(bounds[0], bounds[1]),
            cell,
            nx,
            ny,
            cells: vec![Vec::new(); nx * ny],
            anywhere: Vec::new(),
        };
        for (i, p) in pieces.iter().enumerate() {
            let v = p.m.velocity;
            let (ta, tb) = (p.m.appears, p.m.disappears);
            let still = v.x == 0.0 && v.y == 0.0;
            if !(still || ta.is_finite() && tb.is_finite()) {
                b.anywhere.push(i as u32);
                continue;
            }
            let (ta, tb) = if still { (0.0, 0.0) } else { (ta, tb) };
            let lo = P2::new(
                p.lo.x + (v.x * ta).min(v.x * tb) - pad,
                p.lo.y + (v.y * ta).min(v.y * tb) - pad,
            );
            let hi = P2::new(
                p.hi.x + (v.x * ta).max(v.x * tb) + pad,
                p.hi.y + (v.y * ta).max(v.y * tb) + pad,
            );
            let ((x0, y0), (x1, y1)) = (b.index(lo), b.index(hi));
            for y in y0..=y1 {
                for x in x0..=x1 {
                    b.cells[y * b.nx + x].push(i as u32);
                }
            }
        }
        b
    }

    /// The bucket of point p, clamped to the grid.
    fn index(&self, p: P2) -> (usize, usize) {
        let f =
            |v: f64, o: f64, n: usize| (((v - o) / self.cell).floor().max(0.0) as usize).min(n - 1);
        (
            f(p.x, self.origin.x, self.nx),
            f(p.y, self.origin.y, self.ny),
        )
    }

    /// The pieces that may come near the box [lo, hi], each once, into `out`.
    pub(crate) fn near(&self, lo: P2, hi: P2, marks: &mut Marks, out: &mut Vec<u32>) {
        out.clear();
        marks.query = marks.query.wrapping_add(1);
        out.extend_from_slice(&self.anywhere);
        let ((x0, y0), (x1, y1)) = (self.index(lo), self.index(hi));
        for y in y0..=y1 {
            for x in x0..=x1 {
                for &i in &self.cells[y * self.nx + x] {
                    if marks.stamp[i as usize] != marks.query {
                        marks.stamp[i as usize] = marks.query;
                        out.push(i);
                    }
                }
            }
        }
        out.sort_unstable(); // the pieces in their order: the same intervals, the same sums
    }
}

/// The movers' pieces ready for interval queries, with their buckets over the workspace `bounds`,
/// padded by the clearance `need`.
#[derive(Clone, Debug)]
pub(crate) struct Lanes {
    pub(crate) pieces: Vec<Piece>,
    pub(crate) buckets: Buckets,
    bounds: [f64; 4],
    need: f64,
}

impl Lanes {
    pub(crate) fn new(movers: &[Mover], bounds: [f64; 4], need: f64) -> Lanes {
        let pieces: Vec<Piece> = movers.iter().map(Piece::of).collect();
        Lanes {
            buckets: Buckets::new(bounds, &pieces, need),
            pieces,
            bounds,
            need,
        }
    }
}

/// What planning in time needs besides the static obstacles: the movers, when the robot leaves
/// the start (seconds) and its pace. With it, the fitness's length term is the distance the robot
/// could have driven by its earliest arrival, (arrival − `t0`) · speed, waits included; a path
/// with no schedule counts one more infeasible segment (see `crate::fitness::terms`).
#[derive(Clone, Debug)]
pub struct Traffic {
    pub movers: Vec<Mover>,
    pub t0: f64,
    pub pace: Pace,
    /// The movers' lanes, made on first use (the movers must not change after).
    lanes: OnceLock<Lanes>,
}

impl Traffic {
    pub fn new(movers: Vec<Mover>, t0: f64, pace: Pace) -> Traffic {
        Traffic {
            movers,
            t0,
            pace,
            lanes: OnceLock::new(),
        }
    }

    /// The movers' lanes for a workspace's `bounds` and the clearance `need`: kept from the first
    /// use, or made afresh for another workspace or clearance.
    pub(crate) fn lanes(&self, bounds: [f64; 4], need: f64) -> Cow<'_, Lanes> {
        let kept = self
            .lanes
            .get_or_init(|| Lanes::new(&self.movers, bounds, need));
        if kept.bounds == bounds && kept.need == need {
            Cow::Borrowed(kept)
        } else {
            Cow::Owned(Lanes::new(&self.movers, bounds, need))
        }
    }
}

/// (clearance, time) pairs, the smaller clearance kept.
trait MinBy {
    fn min_by_clearance(self, other: Self) -> Self;
}

impl MinBy for (f64, f64) {
    fn min_by_clearance(self, other: Self) -> Self {
        if other.0 < self.0 {
            other
        } else {
            self
        }
    }
}

/// The point between `good` (where `ok` holds) and `bad` nearest to `bad` at which `ok` holds,
/// to [`BISECT_STEPS`] halvings.
fn bisect(mut good: f64, mut bad: f64, ok: impl Fn(f64) -> bool) -> f64 {
    for _ in 0..BISECT_STEPS {
        let mid = 0.5 * (good + bad);
        if mid == good || mid == bad {
            break;
        }
        if ok(mid) {
            good = mid;
        } else {
            bad = mid;
        }
    }
    good
}

/// The convex hull of `pts`, counter-clockwise (Andrew's monotone chain).
pub(crate) fn hull(pts: &[P2]) -> Vec<P2> {
    let mut p: Vec<P2> = pts.to_vec();
    p.sort_by(|a, b| cmp_f64(a.x, b.x).then(cmp_f64(a.y, b.y)));
    let cross = |o: P2, a: P2, b: P2| (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    let mut h: Vec<P2> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = h.len();
        for &q in &p {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
        if pass == 0 {
            p.reverse();
        }
    }
    h
}
