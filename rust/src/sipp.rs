//! Safe-interval path planning (SIPP) among movers with exact waits: the earliest arrival when
//! the robot drives straight legs at its top speed between the roadmap's corners (with the start,
//! the goal and any extra points) and may wait at any of them. A corner is entered and left
//! along lines tangent to its obstacle (the roadmap's rule), corner to corner along the
//! roadmap's own edges; the other points are joined to every point they see.
//!
//! Along a given route ([`Sipp::along`], what [`time_path_until`] and the fitness's
//! [`Traffic::arrival_length`] use with exact waits) the same states are settled waypoint by
//! waypoint: the earliest arrival in each safe interval of each waypoint.
//!
//! The times at which one mover piece meets a wait or a leg form one interval
//! ([`crate::blocking`]). Every wait and leg the search follows is then checked by the exact swept
//! test of the schedule among the movers near it ([`crate::schedule::leg_free_among`], union
//! semantics included).
//!
//! No twin: judged in tests by closed-form disc–disc closest approaches, by a brute-force scan of
//! departures and against the stepped search of [`crate::schedule::time_path`] on the same routes
//! (never later at any step).

use crate::blocking::{Lanes, Marks, Traffic};
use crate::config::never;
use crate::environment::Environment;
use crate::geometry::{cmp_f64, dist, P2};
use crate::metrics::path_length;
use crate::motion::{Mover, Pace};
use crate::safe_states::{chain_of, Open, Queue, State};
use crate::schedule::{self, leg_free_among, Timed};
use std::borrow::Cow;
use std::cell::RefCell;
use std::collections::BinaryHeap;

/// Nudges tried past a departure the exact test refuses (each 10× the last, from 1e-9 relative).
const NUDGES: usize = 4;
/// Extra points a search takes at most: each expanded point keeps a byte per point (which it
/// sees), so their square bounds the memory.
pub const MAX_POINTS: usize = 20_000;
/// The most bytes of remembered segment tests a search keeps.
const SEEN_BYTES: usize = 256 << 20;
/// States expanded between two asks of the halting check.
const HALT_EVERY: usize = 64;

/// The problem of one search: the pieces, the robot's pace and the clearance it needs.
pub struct Sipp<'e> {
    env: &'e Environment,
    movers: &'e [Mover],
    lanes: Cow<'e, Lanes>,
    speed: f64,
    need: f64,
    /// The latest time the search considers (seconds): no wait or arrival beyond it.
    horizon: f64,
    /// The most states a search expands before it reports no path (`usize::MAX`: no bound).
    pub max_expansions: usize,
    /// The robot stays at the goal: it arrives only in the goal's last safe interval (which
    /// reaches the horizon).
    pub stay: bool,
    corners: usize,
    seen_bytes: usize,
    /// The most bytes of remembered segment tests ([`SEEN_BYTES`]; a test may lower it).
    seen_budget: usize,
    b: Buffers,
}

/// A search's buffers, kept per thread between searches (the fitness times a path per
/// evaluation: no allocation once they have grown).
#[derive(Default)]
struct Buffers {
    /// The vertices: the start, the goal, the environment's corners (`corners` of them), then the
    /// extra points; or a route's waypoints in order.
    verts: Vec<P2>,
    /// Per vertex, where its safe intervals lie in `intervals` (computed on first use).
    safe: Vec<Option<(u32, u32)>>,
    intervals: Vec<(f64, f64)>,
    /// Per vertex, the legs to every vertex: 0 not asked, 1 free, 2 blocked.
    seen: Vec<Option<Vec<u8>>>,
    near: Vec<u32>,
    cands: Vec<u32>,
    marks: Marks,
    blocked: Vec<(f64, f64)>,
    bad: Vec<(f64, f64)>,
    /// A route's states and, per safe interval of the next waypoint, its state ([`Sipp::along`]).
    states: Vec<State>,
    slot: Vec<u32>,
}

thread_local! {
    /// Buffers of finished searches (a stack: a search inside a search takes its own).
    static BUFFERS: RefCell<Vec<Buffers>> = const { RefCell::new(Vec::new()) };
}

impl Drop for Sipp<'_> {
    fn drop(&mut self) {
        let mut b = std::mem::take(&mut self.b);
        b.seen.clear(); // a search's remembered segment tests (up to SEEN_BYTES) are not kept
        BUFFERS.with(|s| s.borrow_mut().push(b));
    }
}

/// The clearance a search keeps from the movers: the full radius (the exact test allows tol
/// less), so departures at an interval's end touch a mover, never enter it; a point robot is kept
/// off the movers by tol.
fn need(env: &Environment) -> f64 {
    if env.point_robot() {
        env.tol
    } else {
        env.radius
    }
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
        let need = need(env);
        let lanes = Cow::Owned(Lanes::new(movers, env.bounds, need));
        let corners = if corners { env.corners().len() } else { 0 };
        let mut s = Sipp::with_lanes(env, movers, lanes, (speed, need), horizon);
        s.corners = corners;
        s.b.verts.extend([start, goal]);
        s.b.verts
            .extend(env.corners()[..corners].iter().map(|c| c.p));
        s.b.verts
            .extend(extra.iter().filter(|&&p| env.point_free(p)));
        s.sized()
    }

    /// A search along `path` in its order ([`Sipp::along`]) among the traffic's movers at its
    /// speed, whose legs the caller knows to be statically free.
    pub fn on_route(env: &'e Environment, traffic: &'e Traffic, path: &[P2], horizon: f64) -> Self {
        let need = need(env);
        let lanes = traffic.lanes(env.bounds, need);
        let speed = (traffic.pace.speed, need);
        let mut s = Sipp::with_lanes(env, &traffic.movers, lanes, speed, horizon);
        s.stay = traffic.pace.stay;
        s.b.verts.extend_from_slice(path);
        s.sized()
    }

    /// A search with no vertices yet, on a thread's kept buffers.
    fn with_lanes(
        env: &'e Environment,
        movers: &'e [Mover],
        lanes: Cow<'e, Lanes>,
        (speed, need): (f64, f64),
        horizon: f64,
    ) -> Self {
        let mut b = BUFFERS.with(|s| s.borrow_mut().pop()).unwrap_or_default();
        b.verts.clear();
        b.intervals.clear();
        b.marks.reset(lanes.pieces.len());
        Sipp {
            env,
            movers,
            lanes,
            max_expansions: usize::MAX,
            stay: false,
            corners: 0,
            speed,
            need,
            horizon,
            seen_bytes: 0,
            seen_budget: SEEN_BYTES,
            b,
        }
    }

    /// This search with its per-vertex buffers sized to its vertices.
    fn sized(mut self) -> Self {
        let n = self.b.verts.len();
        self.b.safe.clear();
        self.b.safe.resize(n, None);
        self.b.seen.clear();
        self.b.seen.resize_with(n, || None);
        self
    }

    /// Where vertex v's safe intervals from `t0` to the horizon lie in `intervals`: [start, end]
    /// each, ascending. The blocked sets are open, so an instant between two of them (a mover
    /// touching as another leaves, or one touching at `t0`) is an interval too.
    fn safe(&mut self, v: usize, t0: f64) -> std::ops::Range<usize> {
        if self.b.safe[v].is_none() {
            let p = self.b.verts[v];
            let b = &mut self.b;
            self.lanes.buckets.near(p, p, &mut b.marks, &mut b.near);
            b.bad.clear();
            b.bad.extend((b.near.iter()).filter_map(|&i| {
                self.lanes.pieces[i as usize].blocked(p, p, 0.0, t0, self.horizon, self.need)
            }));
            b.bad.sort_by(|x, y| cmp_f64(x.0, y.0));
            let first = b.intervals.len() as u32;
            let mut from = t0;
            for &(b1, b2) in &b.bad {
                if b1 >= from {
                    b.intervals.push((from, b1));
                }
                from = from.max(b2);
            }
            if from <= self.horizon {
                b.intervals.push((from, self.horizon));
            }
            b.safe[v] = Some((first, b.intervals.len() as u32));
        }
        let (first, end) = self.b.safe[v].unwrap_or((0, 0));
        first as usize..end as usize
    }

    /// The vertices a leg from v may lead to, ascending. A corner is entered and left only along
    /// lines tangent to its obstacle there (the roadmap's rule: a path bends at a corner to wrap
    /// it); corner to corner, the roadmap's own edges (tangent at both ends, free: marked seen).
    /// Waits happen anywhere on the path, corners included.
    fn candidates(&mut self, v: usize, out: &mut Vec<u32>) {
        out.clear();
        let (env, n, nc) = (self.env, self.b.verts.len(), self.corners);
        let slack = env.corner_slack();
        let p = self.b.verts[v];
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
                    .filter(|&w| tangent_at(ci, self.b.verts[w]))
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
                        .filter(|&j| j != ci && tangent_at(ci, self.b.verts[j + 2]))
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
        let (env, a, b) = (self.env, self.b.verts[v], self.b.verts[w]);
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
        let n = self.b.verts.len();
        if self.b.seen[v].is_none() {
            if self.seen_bytes + n > self.seen_budget {
                return None;
            }
            self.seen_bytes += n;
            self.b.seen[v] = Some(vec![0; n]);
        }
        self.b.seen[v].as_mut()
    }

    /// The pieces' blocked departures on the leg a → b (`span` s) within [lo, hi], ascending.
    fn collect_blocked(&mut self, a: P2, b: P2, span: f64, lo: f64, hi: f64) {
        let (bl, bh) = (
            P2::new(a.x.min(b.x), a.y.min(b.y)),
            P2::new(a.x.max(b.x), a.y.max(b.y)),
        );
        let buf = &mut self.b;
        buf.blocked.clear();
        self.lanes
            .buckets
            .near(bl, bh, &mut buf.marks, &mut buf.near);
        for &i in &buf.near {
            if let Some(iv) = self.lanes.pieces[i as usize].blocked(a, b, span, lo, hi, self.need) {
                buf.blocked.push(iv);
            }
        }
        buf.blocked.sort_by(|x, y| cmp_f64(x.0, y.0));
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
        let (env, movers) = (self.env, self.movers);
        let mut tau = lo;
        loop {
            for &(t1, t2) in &self.b.blocked {
                if t1 < tau && tau < t2 {
                    tau = t2;
                }
            }
            if tau > hi {
                return None;
            }
            // The exact test (and for a point robot the union with the walls) has the last word.
            let mut nudge = 1e-9 * (1.0 + tau.abs());
            for _ in 0..=NUDGES {
                // The pieces near the leg's box hold those near the wait at a.
                let near = &self.b.near;
                if !leg_free_among(env, movers, near, (a, a), waited_from, tau - waited_from) {
                    return None;
                }
                if leg_free_among(env, movers, near, (a, b), tau, span) {
                    return Some(tau);
                }
                tau += nudge;
                nudge *= 10.0;
                if tau > hi {
                    return None;
                }
            }
            // Still refused: past the next interval end, if any lies ahead.
            let next = (self.b.blocked.iter())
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
    ///
    /// A* on (vertex, safe interval) with lazy legs: expanding a state queues each leg it could
    /// take at its optimistic f (leaving at once, no mover, seen), and a leg is tested (segment,
    /// safe intervals, departures) only when it comes first. A leg's real f is never below its
    /// optimistic one, so a state closed before every queued leg is still the earliest.
    pub fn search(&mut self, t0: f64, halted: &dyn Fn() -> bool) -> Option<Option<Timed>> {
        let goal = self.b.verts[1];
        let speed = self.speed;
        let h = move |p: P2| dist(p, goal) / speed;
        let Some(first) = self.first_state(t0) else {
            return Some(None); // a mover covers the start at t0
        };
        let mut q = Queue {
            states: vec![first],
            best: Vec::new(),
            closed: vec![false],
            open: BinaryHeap::new(),
            legs: Vec::new(),
            runs: Vec::new(),
            goal_best: f64::INFINITY,
        };
        let at_start = self.safe(0, t0).start; // the start's first safe interval
        q.best.resize(at_start + 1, u32::MAX);
        q.best[at_start] = 0;
        q.open.push(Open(t0 + h(self.b.verts[0]), false, 0));
        let (mut expanded, mut steps) = (0usize, 0usize);
        while let Some(Open(_, leg, id)) = q.open.pop() {
            steps += 1;
            if steps % HALT_EVERY == 0 && halted() {
                return None;
            }
            if leg {
                // The run's next leg goes back on the list at its f.
                let (from, next, end) = q.runs[id as usize];
                let w = q.legs[next as usize].1;
                if next + 1 < end {
                    q.runs[id as usize].1 = next + 1;
                    q.open.push(Open(q.legs[next as usize + 1].0, true, id));
                }
                self.take_leg(&mut q, from, w, t0);
                continue;
            }
            if q.closed[id as usize] {
                continue;
            }
            q.closed[id as usize] = true;
            expanded += 1;
            if expanded > self.max_expansions {
                return Some(None);
            }
            let (v, g) = (q.states[id as usize].v as usize, q.states[id as usize].g);
            if v == 1 && self.may_end(v, g, t0) {
                return Some(Some(self.timed(&q.states, id)));
            }
            let a = self.b.verts[v];
            let mut cands = std::mem::take(&mut self.b.cands);
            self.candidates(v, &mut cands);
            let first = q.legs.len();
            for &w in &cands {
                let b = self.b.verts[w as usize];
                let soonest = g + dist(a, b) / speed;
                let f = soonest + h(b);
                // No leg through w can arrive before the goal's best arrival so far.
                if w as usize == v || f >= q.goal_best || self.known_blocked(v, w as usize) {
                    continue;
                }
                if !self.reaches(&q, w, soonest, t0) {
                    continue;
                }
                q.legs.push((f, w));
            }
            self.b.cands = cands;
            // The state's legs as one run in f order, on the list at its first (a small list:
            // one entry per run, not per leg).
            let run = &mut q.legs[first..];
            if !run.is_empty() {
                run.sort_unstable_by(|x, y| cmp_f64(x.0, y.0).then(x.1.cmp(&y.1)));
                q.open.push(Open(run[0].0, true, q.runs.len() as u32));
                q.runs.push((id, first as u32, q.legs.len() as u32));
            }
        }
        Some(None)
    }

    /// Tests the leg from state `from` to vertex w and queues the states it reaches earlier than
    /// found so far, one per safe interval of w.
    fn take_leg(&mut self, q: &mut Queue, from: u32, w: u32, t0: f64) {
        let goal = self.b.verts[1];
        let (v, g) = (
            q.states[from as usize].v as usize,
            q.states[from as usize].g,
        );
        let (a, b) = (self.b.verts[v], self.b.verts[w as usize]);
        let span = dist(a, b) / self.speed;
        let h = dist(b, goal) / self.speed;
        if g + span + h >= q.goal_best {
            return;
        }
        // Only a leg that could reach some safe interval of w earlier than found so far is
        // tested, and the (cheaper) intervals first.
        if !self.reaches(q, w, g + span, t0) || !self.sees(v, w as usize) {
            return;
        }
        let range = self.safe(w as usize, t0);
        let end = self.interval_end(v, g, t0);
        self.collect_blocked(a, b, span, g, end);
        for i in range {
            let (s, e) = self.b.intervals[i];
            let (lo, hi) = (g.max(s - span), end.min(e - span));
            if lo > hi || !q.improves(i, (s, e), g + span) {
                continue;
            }
            let Some(tau) = self.depart(a, b, span, (lo, hi), g) else {
                continue;
            };
            let arrive = tau + span;
            let known = q.known(i);
            if known.is_some_and(|j| arrive >= q.states[j as usize].g || q.closed[j as usize]) {
                continue;
            }
            let j = q.states.len() as u32;
            q.states.push(State {
                v: w,
                g: arrive,
                parent: from,
                left: tau,
            });
            q.closed.push(false);
            if let Some(old) = known {
                q.closed[old as usize] = true; // superseded: never expanded
            }
            if q.best.len() <= i {
                q.best.resize(i + 1, u32::MAX);
            }
            q.best[i] = j;
            q.open.push(Open(arrive + h, false, j));
            if w == 1 && (!self.stay || e >= self.horizon) {
                q.goal_best = q.goal_best.min(arrive);
            }
        }
    }

    /// Could a leg arriving at w at `soonest` at the earliest reach one of its safe intervals
    /// earlier than found so far?
    fn reaches(&mut self, q: &Queue, w: u32, soonest: f64, t0: f64) -> bool {
        let range = self.safe(w as usize, t0);
        range
            .into_iter()
            .any(|i| q.improves(i, self.b.intervals[i], soonest))
    }

    /// May a path end at vertex v reached at g: always, or with `stay` only in its last safe
    /// interval (one that reaches the horizon).
    fn may_end(&mut self, v: usize, g: f64, t0: f64) -> bool {
        !self.stay || self.interval_end(v, g, t0) >= self.horizon
    }

    /// Is the leg v → w known (remembered) to be statically blocked?
    fn known_blocked(&self, v: usize, w: usize) -> bool {
        self.b.seen[v].as_ref().is_some_and(|row| row[w] == 2)
    }

    /// The earliest schedule through the vertices in their order (a route, [`Sipp::on_route`])
    /// from `t0`, waiting at any of them as long as it pays: exact (safe intervals). The route is
    /// a chain, so its states (a waypoint in one of its safe intervals, reached as early as
    /// possible) are settled waypoint by waypoint, no open list needed. `Some(None)` when no
    /// schedule reaches the last vertex by the horizon, `None` once `halted` says so.
    pub fn along(&mut self, t0: f64, halted: &dyn Fn() -> bool) -> Option<Option<Timed>> {
        let Some(last) = self.settle_route(t0, halted)? else {
            return Some(None);
        };
        let (chain, arrive, depart) = chain_of(&self.b.states, last);
        debug_assert_eq!(chain.len(), self.b.verts.len());
        Some(Some(Timed {
            path: self.b.verts.clone(),
            arrive,
            depart,
        }))
    }

    /// [`Sipp::along`]'s arrival alone (no allocation once the thread's buffers have grown).
    pub fn arrival_along(&mut self, t0: f64, halted: &dyn Fn() -> bool) -> Option<Option<f64>> {
        let last = self.settle_route(t0, halted)?;
        Some(last.map(|id| self.b.states[id as usize].g))
    }

    /// The states of [`Sipp::along`], in `self.b.states`: the goal's earliest state, `Some(None)`
    /// when none, `None` once `halted` says so.
    fn settle_route(&mut self, t0: f64, halted: &dyn Fn() -> bool) -> Option<Option<u32>> {
        // In a route's states, `v` is the safe interval's index at its waypoint.
        let Some(first) = self.first_state(t0) else {
            return Some(None);
        };
        let (mut states, mut slot) = (
            std::mem::take(&mut self.b.states),
            std::mem::take(&mut self.b.slot),
        );
        states.clear();
        states.push(first);
        let found = self.settle_with(t0, halted, &mut states, &mut slot);
        (self.b.states, self.b.slot) = (states, slot);
        found
    }

    fn settle_with(
        &mut self,
        t0: f64,
        halted: &dyn Fn() -> bool,
        states: &mut Vec<State>,
        slot: &mut Vec<u32>,
    ) -> Option<Option<u32>> {
        let (mut from, mut tried) = (0usize, 0usize);
        for i in 0..self.b.verts.len() - 1 {
            let (to, (a, b)) = (states.len(), (self.b.verts[i], self.b.verts[i + 1]));
            let span = dist(a, b) / self.speed;
            let range = self.safe(i + 1, t0);
            slot.clear();
            slot.resize(range.len(), u32::MAX);
            for id in from..to {
                tried += 1;
                if tried % HALT_EVERY == 0 && halted() {
                    return None;
                }
                let g = states[id].g;
                let end = self.interval_end(i, g, t0);
                self.collect_blocked(a, b, span, g, end);
                for (k, j) in range.clone().enumerate() {
                    let (s, e) = self.b.intervals[j];
                    let (lo, hi) = (g.max(s - span), end.min(e - span));
                    let known = slot[k];
                    // Within one safe interval the earliest arrival dominates (it may wait).
                    if lo > hi || (known != u32::MAX && states[known as usize].g <= lo + span) {
                        continue;
                    }
                    let Some(tau) = self.depart(a, b, span, (lo, hi), g) else {
                        continue;
                    };
                    let state = State {
                        v: k as u32,
                        g: tau + span,
                        parent: id as u32,
                        left: tau,
                    };
                    if known == u32::MAX {
                        slot[k] = states.len() as u32;
                        states.push(state);
                    } else if state.g < states[known as usize].g {
                        states[known as usize] = state;
                    }
                }
            }
            if states.len() == to {
                return Some(None);
            }
            from = to;
        }
        // With `stay`, only a state in the last waypoint's last safe interval ends the route.
        let ends = self.safe(self.b.verts.len() - 1, t0);
        let final_k = ends.len().saturating_sub(1) as u32;
        let lasts = !ends.is_empty() && self.b.intervals[ends.end - 1].1 >= self.horizon;
        let last = (from..states.len())
            .filter(|&x| !self.stay || (states[x].v == final_k && lasts))
            .min_by(|&x, &y| cmp_f64(states[x].g, states[y].g));
        Some(last.map(|x| x as u32))
    }

    /// The state at the first vertex at `t0`: `None` when a mover covers it then.
    fn first_state(&mut self, t0: f64) -> Option<State> {
        let starts = self.safe(0, t0);
        matches!(self.b.intervals[starts].first(), Some(&(s, _)) if s <= t0).then_some(State {
            v: 0,
            g: t0,
            parent: u32::MAX,
            left: t0,
        })
    }

    /// The end of the safe interval of vertex v that holds time g.
    fn interval_end(&mut self, v: usize, g: f64, t0: f64) -> f64 {
        let range = self.safe(v, t0);
        (self.b.intervals[range].iter())
            .find(|&&(s, e)| s <= g && g <= e)
            .map_or(g, |iv| iv.1)
    }

    /// The timed path that ends in state `id`.
    fn timed(&self, states: &[State], id: u32) -> Timed {
        let (chain, arrive, depart) = chain_of(states, id);
        let path = (chain.iter())
            .map(|&i| self.b.verts[states[i as usize].v as usize])
            .collect();
        Timed {
            path,
            arrive,
            depart,
        }
    }
}

/// The free points of a square lattice `spacing` apart over `env`'s bounds, centred in them (on
/// a grid of cells `spacing` wide, the cell centres), row by row: places to wait.
pub fn lattice(env: &Environment, spacing: f64) -> Vec<P2> {
    let [x0, y0, x1, y1] = env.bounds;
    // Points along one axis, and the offset that centres them.
    let axis = |lo: f64, hi: f64| {
        let n = ((hi - lo) / spacing).floor().max(0.0) as usize;
        (n, lo + 0.5 * (hi - lo - (n.max(1) - 1) as f64 * spacing))
    };
    let ((nx, ox), (ny, oy)) = (axis(x0, x1), axis(y0, y1));
    (0..ny)
        .flat_map(|j| {
            (0..nx).map(move |i| P2::new(ox + i as f64 * spacing, oy + j as f64 * spacing))
        })
        .filter(|&p| env.point_free(p))
        .collect()
}

/// The earliest timed path from `start` at `t0` to `goal` at `speed` (units per second) among
/// `movers`, through the free `extra` points and (with `corners`) the environment's corners,
/// waiting wherever it pays, no later than `t0 + horizon` s (with `stay`, to stay at the goal
/// up to the horizon): `Some(None)` when none, `None` once `halted` says so.
pub fn earliest(
    env: &Environment,
    movers: &[Mover],
    (start, goal): (P2, P2),
    points: (&[P2], bool),
    (t0, speed, horizon): (f64, f64, f64),
    stay: bool,
    halted: &dyn Fn() -> bool,
) -> Option<Option<Timed>> {
    let mut s = Sipp::new(env, movers, (start, goal), points, speed, t0 + horizon);
    s.stay = stay;
    s.search(t0, halted)
}

/// The earliest schedule along `path` from `t0` among the traffic's movers at its pace (see
/// [`crate::schedule::time_path`]): with `pace.wait_step` 0 the waits are exact (safe intervals,
/// [`Sipp::along`]), bounded only by a horizon of the driving time plus `max_wait` a leg; with
/// a positive step, the stepped search. `None` once `halted` says so, else the schedule found or
/// not.
pub fn time_path_until(
    env: &Environment,
    traffic: &Traffic,
    path: &[P2],
    t0: f64,
    halted: &dyn Fn() -> bool,
) -> Option<Option<Timed>> {
    let pace = traffic.pace;
    if pace.wait_step > 0.0 {
        return schedule::time_path_until(env, &traffic.movers, path, t0, pace, halted);
    }
    if !schedule::statically_free(env, path, halted)? {
        return Some(None);
    }
    Sipp::on_route(env, traffic, path, t0 + horizon(path, pace)).along(t0, halted)
}

/// [`time_path_until`] with no halting check: the schedule, or `None` when there is none.
pub fn time_path(env: &Environment, traffic: &Traffic, path: &[P2], t0: f64) -> Option<Timed> {
    time_path_until(env, traffic, path, t0, &never).flatten()
}

/// How long after its start an exact schedule along `path` may arrive (seconds): the driving time
/// plus `max_wait` a leg.
fn horizon(path: &[P2], pace: Pace) -> f64 {
    let legs = path.len().saturating_sub(1) as f64;
    path_length(path) / pace.speed + pace.max_wait * legs
}

impl Traffic {
    /// The length term of a statically free `path` and whether it could not be timed: the
    /// distance equivalent of its earliest arrival, or (its length, true).
    pub fn arrival_length(&self, env: &Environment, path: &[P2], length: f64) -> (f64, bool) {
        let p = self.pace;
        if p.wait_step > 0.0 {
            return self.stepped_arrival_length(env, path, length);
        }
        let until = self.t0 + horizon(path, p);
        match Sipp::on_route(env, self, path, until).arrival_along(self.t0, &never) {
            Some(Some(arrival)) => ((arrival - self.t0) * p.speed, false),
            _ => (length, true),
        }
    }
}

#[cfg(test)]
mod tests;
