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
//! test of the schedule ([`crate::schedule::leg_free`], union semantics included).
//!
//! No twin: judged in tests by closed-form disc–disc closest approaches, by a brute-force scan of
//! departures and against the stepped search of [`crate::schedule::time_path`] on the same routes
//! (never later at any step).

use crate::blocking::{Buckets, Piece};
use crate::config::never;
use crate::environment::Environment;
use crate::geometry::{cmp_f64, dist, P2};
use crate::metrics::path_length;
use crate::motion::{Mover, Pace, Traffic};
use crate::schedule::{self, leg_free, Timed};
use std::collections::{BinaryHeap, HashMap};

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
        Sipp::with_verts(env, movers, (verts, corners), speed, horizon)
    }

    /// A search along `path` in its order ([`Sipp::along`]), whose legs the caller knows to be
    /// statically free.
    pub fn on_route(
        env: &'e Environment,
        movers: &'e [Mover],
        path: &[P2],
        speed: f64,
        horizon: f64,
    ) -> Self {
        Sipp::with_verts(env, movers, (path.to_vec(), 0), speed, horizon)
    }

    fn with_verts(
        env: &'e Environment,
        movers: &'e [Mover],
        (verts, corners): (Vec<P2>, usize),
        speed: f64,
        horizon: f64,
    ) -> Self {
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

    /// The earliest schedule through the vertices in their order (a route, [`Sipp::on_route`])
    /// from `t0`, waiting at any of them as long as it pays: exact (safe intervals). The route is
    /// a chain, so its states (a waypoint in one of its safe intervals, reached as early as
    /// possible) are settled waypoint by waypoint, no open list needed. `Some(None)` when no
    /// schedule reaches the last vertex by the horizon, `None` once `halted` says so.
    pub fn along(&mut self, t0: f64, halted: &dyn Fn() -> bool) -> Option<Option<Timed>> {
        let starts = self.safe(0, t0);
        if !matches!(self.intervals[starts].first(), Some(&(s, _)) if s <= t0) {
            return Some(None); // a mover covers the start at t0
        }
        // In a route's states, `v` is the safe interval's index at its waypoint.
        let mut states = vec![State {
            v: 0,
            g: t0,
            parent: u32::MAX,
            left: t0,
        }];
        let (mut from, mut slot, mut tried) = (0usize, Vec::new(), 0usize);
        for i in 0..self.verts.len() - 1 {
            let (to, (a, b)) = (states.len(), (self.verts[i], self.verts[i + 1]));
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
                    let (s, e) = self.intervals[j];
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
        let last = (from..states.len()).min_by(|&x, &y| cmp_f64(states[x].g, states[y].g));
        let mut chain = vec![last.unwrap_or(from) as u32];
        while states[chain[chain.len() - 1] as usize].parent != u32::MAX {
            chain.push(states[chain[chain.len() - 1] as usize].parent);
        }
        chain.reverse();
        let arrive: Vec<f64> = chain.iter().map(|&i| states[i as usize].g).collect();
        let mut depart: Vec<f64> = (chain[1..].iter())
            .map(|&i| states[i as usize].left)
            .collect();
        depart.push(arrive[arrive.len() - 1]);
        Some(Some(Timed {
            path: self.verts.clone(),
            arrive,
            depart,
        }))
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

/// The earliest schedule along `path` from `t0` at the pace's speed (see
/// [`crate::schedule::time_path`]): with `pace.wait_step` 0 the waits are exact (safe intervals,
/// [`Sipp::along`]), bounded only by a horizon of the driving time plus `max_wait` a leg; with
/// a positive step, the stepped search. `None` once `halted` says so, else the schedule found or
/// not.
pub fn time_path_until(
    env: &Environment,
    movers: &[Mover],
    path: &[P2],
    t0: f64,
    pace: Pace,
    halted: &dyn Fn() -> bool,
) -> Option<Option<Timed>> {
    if pace.wait_step > 0.0 {
        return schedule::time_path_until(env, movers, path, t0, pace, halted);
    }
    if !schedule::statically_free(env, path, halted)? {
        return Some(None);
    }
    Sipp::on_route(env, movers, path, pace.speed, t0 + horizon(path, pace)).along(t0, halted)
}

/// [`time_path_until`] with no halting check: the schedule, or `None` when there is none.
pub fn time_path(
    env: &Environment,
    movers: &[Mover],
    path: &[P2],
    t0: f64,
    pace: Pace,
) -> Option<Timed> {
    time_path_until(env, movers, path, t0, pace, &never).flatten()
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
        match Sipp::on_route(env, &self.movers, path, p.speed, until).along(self.t0, &never) {
            Some(Some(t)) => ((t.arrival() - self.t0) * p.speed, false),
            _ => (length, true),
        }
    }
}

#[cfg(test)]
mod tests;
