//! Safe-interval path planning (SIPP) among movers with exact waits: the earliest arrival when
//! the robot drives straight legs at its top speed between the roadmap's corners (with the start,
//! the goal and any extra points) and may wait at any of them. A corner is entered and left
//! along lines tangent to its obstacle (the roadmap's rule), corner to corner along the
//! roadmap's own edges; the other points are joined to every point they see.
//!
//! The times at which one mover piece meets a wait or a leg form one interval (the robot's
//! clearance to a convex shape, as a function of its departure, is convex: a partial minimum of a
//! convex function over a convex set), found by a golden-section search for its least clearance
//! and a bisection either side to 1e-12 relative; a non-convex polygon is tested as its convex
//! hull (never more permissive). Every wait and leg the search follows is then checked by the
//! exact swept test of the schedule ([`crate::schedule::leg_free`], union semantics included).
//!
//! No twin: judged in tests by closed-form disc–disc closest approaches and against
//! [`crate::schedule::time_path`] on the same routes.

use crate::environment::Environment;
use crate::geometry::{cmp_f64, dist, Shape, P2};
use crate::motion::Mover;
use crate::schedule::{leg_free, Timed};
use std::collections::{BinaryHeap, HashMap};

/// Golden-section steps of the least-clearance search (the bracket shrinks 0.618× a step).
const GOLDEN_STEPS: usize = 90;
/// Bisection steps for an interval's ends.
const BISECT_STEPS: usize = 64;
/// Nudges tried past a departure the exact test refuses (each 10× the last, from 1e-9 relative).
const NUDGES: usize = 4;
/// Extra points a search takes at most: each expanded point keeps a byte per point (which it
/// sees), so their square bounds the memory.
pub const MAX_POINTS: usize = 20_000;
/// The most bytes of remembered segment tests a search keeps.
const SEEN_BYTES: usize = 256 << 20;
/// States expanded between two asks of the halting check.
const HALT_EVERY: usize = 64;

/// One mover piece as the interval search sees it: the mover with a convex shape (a non-convex
/// polygon's hull) and its box at time 0.
struct Piece {
    m: Mover,
    lo: P2,
    hi: P2,
}

impl Piece {
    fn of(m: &Mover) -> Piece {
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
    fn clearance(&self, a: P2, b: P2, span: f64, tau: f64) -> f64 {
        let m = &self.m;
        if tau + span < m.appears || tau > m.disappears {
            return f64::INFINITY;
        }
        let (pa, pb, t, s) = m.window_part(a, b, tau, span);
        let (ra, rb) = m.frame(pa, pb, t, s);
        m.shape.distance_to_segment(ra, rb)
    }

    /// The departures in [lo, hi] at which the leg comes nearer than `need`: one interval
    /// [t1, t2) (t2 a departure that keeps `need`), or `None`.
    fn blocked(&self, a: P2, b: P2, span: f64, lo: f64, hi: f64, need: f64) -> Option<(f64, f64)> {
        let (dlo, dhi) = (lo.max(self.m.appears - span), hi.min(self.m.disappears));
        if dlo > dhi || !self.may_meet(a, b, span, dlo, dhi, need) {
            return None;
        }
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
            dlo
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

/// The squared gap between two boxes (lo, hi) (0 when they meet; NaN or inf from unbounded ones).
fn box_gap2((alo, ahi): (P2, P2), (blo, bhi): (P2, P2)) -> f64 {
    let dx = (alo.x - bhi.x).max(blo.x - ahi.x).max(0.0);
    let dy = (alo.y - bhi.y).max(blo.y - ahi.y).max(0.0);
    dx * dx + dy * dy
}

/// The pieces by where they can be: a uniform grid of buckets over the workspace, each piece in
/// the buckets its box over its whole window (padded by the clearance needed) covers; a piece
/// whose window is unbounded while it moves can be anywhere.
struct Buckets {
    origin: P2,
    cell: f64,
    nx: usize,
    ny: usize,
    cells: Vec<Vec<u32>>,
    anywhere: Vec<u32>,
    /// Per piece, the query that listed it last (so each is listed once a query).
    stamp: Vec<u32>,
    query: u32,
}

/// Buckets per side of the grid over the workspace.
const BUCKETS_PER_SIDE: usize = 32;

impl Buckets {
    fn new(bounds: [f64; 4], pieces: &[Piece], pad: f64) -> Buckets {
        let (w, h) = (bounds[2] - bounds[0], bounds[3] - bounds[1]);
        let cell = w.max(h) / BUCKETS_PER_SIDE as f64;
        let nx = ((w / cell).ceil() as usize).max(1);
        let ny = ((h / cell).ceil() as usize).max(1);
        let mut b = Buckets {
            origin: P2::new(bounds[0], bounds[1]),
            cell,
            nx,
            ny,
            cells: vec![Vec::new(); nx * ny],
            anywhere: Vec::new(),
            stamp: vec![u32::MAX; pieces.len()],
            query: 0,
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
    fn near(&mut self, lo: P2, hi: P2, out: &mut Vec<u32>) {
        out.clear();
        self.query = self.query.wrapping_add(1);
        out.extend_from_slice(&self.anywhere);
        let ((x0, y0), (x1, y1)) = (self.index(lo), self.index(hi));
        for y in y0..=y1 {
            for x in x0..=x1 {
                for &i in &self.cells[y * self.nx + x] {
                    if self.stamp[i as usize] != self.query {
                        self.stamp[i as usize] = self.query;
                        out.push(i);
                    }
                }
            }
        }
        out.sort_unstable(); // the pieces in their order: the same intervals, the same sums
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
fn hull(pts: &[P2]) -> Vec<P2> {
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

/// The problem of one search: the pieces, the robot's pace and the clearance it needs.
pub struct Sipp<'e> {
    env: &'e Environment,
    movers: &'e [Mover],
    pieces: Vec<Piece>,
    speed: f64,
    need: f64,
    /// The latest time the search considers (seconds): no wait or arrival beyond it.
    horizon: f64,
    buckets: Buckets,
    near: Vec<u32>,
    cands: Vec<u32>,
    /// The most states a search expands before it reports no path (`usize::MAX`: no bound).
    pub max_expansions: usize,
    /// The vertices: the start, the goal, the environment's corners (`corners` of them), then the
    /// extra points.
    verts: Vec<P2>,
    corners: usize,
    /// Per vertex, where its safe intervals lie in `intervals` (computed on first use).
    safe: Vec<Option<(u32, u32)>>,
    intervals: Vec<(f64, f64)>,
    /// Per vertex, the legs to every vertex: 0 not asked, 1 free, 2 blocked.
    seen: Vec<Option<Vec<u8>>>,
    seen_bytes: usize,
    /// The most bytes of remembered segment tests ([`SEEN_BYTES`]; a test may lower it).
    seen_budget: usize,
    blocked: Vec<(f64, f64)>,
}

/// A state of the search: a vertex in one of its safe intervals, reached at `g` (seconds) from
/// state `parent`, which it left at `left`.
struct State {
    v: u32,
    g: f64,
    parent: u32,
    left: f64,
}

impl<'e> Sipp<'e> {
    /// A search among `movers` from `start` to `goal` through the free points of `extra` and (with
    /// `corners`) the environment's corners, at `speed` (units per second), up to `horizon` s.
    pub fn new(
        env: &'e Environment,
        movers: &'e [Mover],
        (start, goal): (P2, P2),
        (extra, corners): (&[P2], bool),
        speed: f64,
        horizon: f64,
    ) -> Self {
        let mut verts = vec![start, goal];
        let corners = if corners { env.corners().len() } else { 0 };
        verts.extend(env.corners()[..corners].iter().map(|c| c.p));
        verts.extend(extra.iter().filter(|&&p| env.point_free(p)));
        // The full clearance (the exact test allows tol less): departures at an interval's end
        // touch a mover, never enter it. A point robot is kept off the movers by tol.
        let need = if env.point_robot() {
            env.tol
        } else {
            env.radius
        };
        let n = verts.len();
        let pieces: Vec<Piece> = movers.iter().map(Piece::of).collect();
        Sipp {
            env,
            movers,
            buckets: Buckets::new(env.bounds, &pieces, need),
            near: Vec::new(),
            cands: Vec::new(),
            max_expansions: usize::MAX,
            pieces,
            corners,
            speed,
            need,
            horizon,
            verts,
            safe: vec![None; n],
            intervals: Vec::new(),
            seen: (0..n).map(|_| None).collect(),
            seen_bytes: 0,
            seen_budget: SEEN_BYTES,
            blocked: Vec::new(),
        }
    }

    /// Where vertex v's safe intervals from `t0` to the horizon lie in `intervals`: [start, end]
    /// each, ascending.
    fn safe(&mut self, v: usize, t0: f64) -> std::ops::Range<usize> {
        if self.safe[v].is_none() {
            let p = self.verts[v];
            self.buckets.near(p, p, &mut self.near);
            let mut bad: Vec<(f64, f64)> = (self.near.iter())
                .filter_map(|&i| {
                    self.pieces[i as usize].blocked(p, p, 0.0, t0, self.horizon, self.need)
                })
                .collect();
            bad.sort_by(|x, y| cmp_f64(x.0, y.0));
            let first = self.intervals.len() as u32;
            let mut from = t0;
            for (b1, b2) in bad {
                if b1 > from {
                    self.intervals.push((from, b1));
                }
                from = from.max(b2);
            }
            if from <= self.horizon {
                self.intervals.push((from, self.horizon));
            }
            self.safe[v] = Some((first, self.intervals.len() as u32));
        }
        let (first, end) = self.safe[v].unwrap_or((0, 0));
        first as usize..end as usize
    }

    /// The vertices a leg from v may lead to, ascending. A corner is entered and left only along
    /// lines tangent to its obstacle there (the roadmap's rule: a path bends at a corner to wrap
    /// it); corner to corner, the roadmap's own edges (tangent at both ends, free: marked seen).
    /// Waits happen anywhere on the path, corners included.
    fn candidates(&mut self, v: usize, out: &mut Vec<u32>) {
        out.clear();
        let (env, n, nc) = (self.env, self.verts.len(), self.corners);
        let slack = env.corner_slack();
        let p = self.verts[v];
        let tangent_at = |ci: usize, q: P2| {
            let c = &env.corners()[ci];
            let w = P2::new(q.x - c.p.x, q.y - c.p.y);
            c.tangent(w, dist(c.p, q), slack)
        };
        let others = (0..2).chain(2 + nc..n).filter(|&w| w != v);
        if (2..2 + nc).contains(&v) {
            let ci = v - 2;
            out.extend(
                others
                    .filter(|&w| tangent_at(ci, self.verts[w]))
                    .map(|w| w as u32),
            );
            match (
                env.roadmap_neighbours(ci, 1),
                env.roadmap_neighbours(ci, -1),
            ) {
                (Some(left), Some(right)) => {
                    let edges: Vec<u32> = left.iter().chain(right).map(|e| e.to + 2).collect();
                    if let Some(row) = self.row(v) {
                        for &w in &edges {
                            row[w as usize] = 1;
                        }
                    }
                    out.extend(edges);
                }
                _ => out.extend(
                    (0..nc)
                        .filter(|&j| j != ci && tangent_at(ci, self.verts[j + 2]))
                        .filter(|&j| tangent_at(j, p))
                        .map(|j| (j + 2) as u32),
                ),
            }
        } else {
            out.extend(others.map(|w| w as u32));
            out.extend(
                (0..nc)
                    .filter(|&j| tangent_at(j, p))
                    .map(|j| (j + 2) as u32),
            );
        }
        out.sort_unstable();
        out.dedup();
    }

    /// Is the leg v → w statically free? Asked lazily (most legs a search could take cannot
    /// improve on what it has found) and remembered per expanded vertex.
    fn sees(&mut self, v: usize, w: usize) -> bool {
        let (env, a, b) = (self.env, self.verts[v], self.verts[w]);
        let Some(row) = self.row(v) else {
            return env.segment_free(a, b);
        };
        if row[w] == 0 {
            row[w] = if env.segment_free(a, b) { 1 } else { 2 };
        }
        row[w] == 1
    }

    /// Vertex v's row of remembered segment tests, made on first use while the rows stay within
    /// its budget (past that, tests are not remembered: the same answers, more tests).
    fn row(&mut self, v: usize) -> Option<&mut Vec<u8>> {
        let n = self.verts.len();
        if self.seen[v].is_none() {
            if self.seen_bytes + n > self.seen_budget {
                return None;
            }
            self.seen_bytes += n;
            self.seen[v] = Some(vec![0; n]);
        }
        self.seen[v].as_mut()
    }

    /// The pieces' blocked departures on the leg a → b (`span` s) within [lo, hi], ascending.
    fn collect_blocked(&mut self, a: P2, b: P2, span: f64, lo: f64, hi: f64) {
        self.blocked.clear();
        let (bl, bh) = (
            P2::new(a.x.min(b.x), a.y.min(b.y)),
            P2::new(a.x.max(b.x), a.y.max(b.y)),
        );
        self.buckets.near(bl, bh, &mut self.near);
        for &i in &self.near {
            if let Some(iv) = self.pieces[i as usize].blocked(a, b, span, lo, hi, self.need) {
                self.blocked.push(iv);
            }
        }
        self.blocked.sort_by(|x, y| cmp_f64(x.0, y.0));
    }

    /// The earliest departure in [lo, hi] on the leg a → b (`span` s) outside the blocked
    /// intervals ([`Sipp::collect_blocked`]) that the exact test passes, with the wait at a from
    /// `waited_from`; `None` when none.
    fn depart(
        &self,
        a: P2,
        b: P2,
        span: f64,
        (lo, hi): (f64, f64),
        waited_from: f64,
    ) -> Option<f64> {
        let mut tau = lo;
        loop {
            for &(t1, t2) in &self.blocked {
                if t1 <= tau && tau < t2 {
                    tau = t2;
                }
            }
            if tau > hi {
                return None;
            }
            // The exact test (and for a point robot the union with the walls) has the last word.
            let mut nudge = 1e-9 * (1.0 + tau.abs());
            for _ in 0..=NUDGES {
                if !leg_free(self.env, self.movers, a, a, waited_from, tau - waited_from) {
                    return None;
                }
                if leg_free(self.env, self.movers, a, b, tau, span) {
                    return Some(tau);
                }
                tau += nudge;
                nudge *= 10.0;
                if tau > hi {
                    return None;
                }
            }
            // Still refused: past the next interval end, if any lies ahead.
            let next = (self.blocked.iter())
                .map(|iv| iv.1)
                .filter(|&t2| t2 > tau)
                .fold(f64::INFINITY, f64::min);
            if !next.is_finite() {
                return None;
            }
            tau = next;
        }
    }

    /// The earliest arrival at the goal leaving the start at `t0`: `Some(the timed path)`,
    /// `Some(None)` when no schedule reaches it by the horizon, `None` once `halted` says so.
    pub fn search(&mut self, t0: f64, halted: &dyn Fn() -> bool) -> Option<Option<Timed>> {
        let goal = self.verts[1];
        let speed = self.speed;
        let h = move |p: P2| dist(p, goal) / speed;
        let starts = self.safe(0, t0);
        let first = self.intervals[starts].first().copied();
        if !matches!(first, Some((s, _)) if s <= t0) {
            return Some(None); // a mover covers the start at t0
        }
        let mut states = vec![State {
            v: 0,
            g: t0,
            parent: u32::MAX,
            left: t0,
        }];
        let mut best: HashMap<(u32, u32), u32> = HashMap::from([((0, 0), 0)]);
        let mut open = BinaryHeap::new();
        open.push(Open(t0 + h(self.verts[0]), 0));
        let mut closed = vec![false];
        let mut goal_best = f64::INFINITY;
        let mut expanded = 0usize;
        while let Some(Open(_, id)) = open.pop() {
            if closed[id as usize] {
                continue;
            }
            closed[id as usize] = true;
            expanded += 1;
            if expanded % HALT_EVERY == 0 && halted() {
                return None;
            }
            if expanded > self.max_expansions {
                return Some(None);
            }
            let (v, g) = (states[id as usize].v as usize, states[id as usize].g);
            if v == 1 {
                return Some(Some(self.timed(&states, id)));
            }
            let end = self.interval_end(v, g, t0);
            let a = self.verts[v];
            let mut cands = std::mem::take(&mut self.cands);
            self.candidates(v, &mut cands);
            for &w in &cands {
                let b = self.verts[w as usize];
                let span = dist(a, b) / self.speed;
                // No leg through w can arrive before the goal's best arrival so far.
                if g + span + h(b) >= goal_best {
                    continue;
                }
                // A vertex's safe intervals cost more than a segment test: asked once it is seen.
                if w as usize == v || (self.safe[w as usize].is_none() && !self.sees(v, w as usize))
                {
                    continue;
                }
                let range = self.safe(w as usize, t0);
                // Only the intervals this leg could reach earlier than found so far are tried.
                let reach =
                    |k: usize, iv| improves(&best, &states, &closed, (w, k as u32), iv, g + span);
                if !(self.intervals[range.clone()].iter().enumerate()).any(|(k, &iv)| reach(k, iv))
                    || !self.sees(v, w as usize)
                {
                    continue;
                }
                self.collect_blocked(a, b, span, g, end);
                for (k, i) in range.enumerate() {
                    let (s, e) = self.intervals[i];
                    let (lo, hi) = (g.max(s - span), end.min(e - span));
                    if lo > hi
                        || !improves(&best, &states, &closed, (w, k as u32), (s, e), g + span)
                    {
                        continue;
                    }
                    let Some(tau) = self.depart(a, b, span, (lo, hi), g) else {
                        continue;
                    };
                    let arrive = tau + span;
                    let key = (w, k as u32);
                    let better = best.get(&key).map_or(true, |&j| {
                        arrive < states[j as usize].g && !closed[j as usize]
                    });
                    if better {
                        let j = states.len() as u32;
                        states.push(State {
                            v: w,
                            g: arrive,
                            parent: id,
                            left: tau,
                        });
                        closed.push(false);
                        best.insert(key, j);
                        open.push(Open(arrive + h(b), j));
                        if w == 1 {
                            goal_best = goal_best.min(arrive);
                        }
                    }
                }
            }
            self.cands = cands;
        }
        Some(None)
    }

    /// The end of the safe interval of vertex v that holds time g.
    fn interval_end(&mut self, v: usize, g: f64, t0: f64) -> f64 {
        let range = self.safe(v, t0);
        (self.intervals[range].iter())
            .find(|&&(s, e)| s <= g && g <= e)
            .map_or(g, |iv| iv.1)
    }

    /// The timed path that ends in state `id`.
    fn timed(&self, states: &[State], id: u32) -> Timed {
        let mut chain = vec![id];
        while states[*chain.last().unwrap_or(&0) as usize].parent != u32::MAX {
            let last = *chain.last().unwrap_or(&0) as usize;
            chain.push(states[last].parent);
        }
        chain.reverse();
        let path = chain
            .iter()
            .map(|&i| self.verts[states[i as usize].v as usize])
            .collect();
        let arrive: Vec<f64> = chain.iter().map(|&i| states[i as usize].g).collect();
        let mut depart: Vec<f64> = chain[1..]
            .iter()
            .map(|&i| states[i as usize].left)
            .collect();
        depart.push(arrive[arrive.len() - 1]);
        Timed {
            path,
            arrive,
            depart,
        }
    }
}

/// Could a leg arriving at `soonest` at the earliest reach the safe interval (s, e) of state
/// `key` earlier than found so far (and before its closing)?
fn improves(
    best: &HashMap<(u32, u32), u32>,
    states: &[State],
    closed: &[bool],
    key: (u32, u32),
    (s, e): (f64, f64),
    soonest: f64,
) -> bool {
    let soonest = soonest.max(s);
    soonest <= e
        && best.get(&key).map_or(true, |&j| {
            !closed[j as usize] && states[j as usize].g > soonest
        })
}

/// A state on the open list: f = arrival + the straight-line time to the goal, ties by index.
struct Open(f64, u32);

impl PartialEq for Open {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == std::cmp::Ordering::Equal
    }
}
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Open {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        // Reversed: the heap pops the smallest f first, then the lowest index.
        cmp_f64(other.0, self.0).then(other.1.cmp(&self.1))
    }
}

/// The earliest timed path from `start` at `t0` to `goal` at `speed` (units per second) among
/// `movers`, through the free `extra` points and (with `corners`) the environment's corners,
/// waiting wherever it pays, no later than `t0 + horizon` s: `Some(None)` when none, `None` once
/// `halted` says so.
pub fn earliest(
    env: &Environment,
    movers: &[Mover],
    (start, goal): (P2, P2),
    points: (&[P2], bool),
    (t0, speed, horizon): (f64, f64, f64),
    halted: &dyn Fn() -> bool,
) -> Option<Option<Timed>> {
    let mut s = Sipp::new(env, movers, (start, goal), points, speed, t0 + horizon);
    s.search(t0, halted)
}

#[cfg(test)]
mod tests;
