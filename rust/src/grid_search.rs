//! The queries on a grid's visibility graph (`crate::grid`): an A* over the convex corners within
//! an ellipse a little longer than the straight line, widened until the path found lies within it
//! (or a small grid's corner table, `crate::grid_table`); batches of queries in parallel; every
//! corner's edges found at once (`Grid::prepare`).
//!
//! Twin: none; judged with `crate::grid` by its tests (Dijkstra over the full visibility graph).

use std::cmp::Reverse;

use rayon::prelude::*;

use crate::grid::{dist, Ellipse, Grid, Landmarks, Pt, Scratch};
use crate::grid_edges::Arc;
use crate::grid_landmarks::EndBounds;

/// Corners whose edges `prepare` finds first, to estimate the memory of all of them.
const PREPARE_SAMPLE: u32 = 64;

/// Bytes an edge takes: its end (u32) and direction (f32).
const EDGE_BYTES: f64 = 8.0;

/// Sample queries that decide whether a small grid asks its table first (see
/// `near_straight_share`).
const SAMPLE_QUERIES: usize = 32;

/// The share of the corners sample queries settle without landmarks that they may settle with
/// them, for a grid to keep them (they cost a little on every corner reached).
const KEEP_IF_SETTLED: f64 = 0.6;

/// How many settled nodes between two looks at `halted`.
const HALT_EVERY: usize = 256;

/// How a query widens its ellipses: the first bound, times the straight distance (plus 2
/// cells), the factor each later one grows by, and how many pruned searches come before an
/// unpruned one (most shortest paths on open maps are within a few percent of straight, those
/// of mazes many times longer). Chosen by timing the GPPC bench's nine maps each way.
const FIRST_BOUND: f64 = 1.02;
const GROW_BOUND: f64 = 2.0;
const PRUNED_TRIES: usize = 1;

/// Cells crossed by segment tests from settled corners to the goal (|dx| + |dy|), per corner the
/// start's scan found, before one scan from the goal marks the corners that see it instead (the
/// two scans cost about the same). Chosen by timing the same nine maps.
const GOAL_WALK_PER_CORNER: f64 = 16.0;

/// Corners a search settles by the straight line's bound alone before it asks the landmarks
/// (near-straight paths need few, and then pay nothing for them).
const LANDMARKS_AFTER: usize = 128;

/// Landmarks as one query sees them: its goal's distances from them, bounded once asked.
pub(crate) struct Guide<'l> {
    lm: &'l Landmarks,
    // Corners settled by a search before it asks (`LANDMARKS_AFTER`).
    after: usize,
    goal: Option<EndBounds>,
    asked: bool,
}

/// What a search bounds the rest of the way by: the straight line alone (a grid without
/// landmarks: no cost for them), or a `Guide`.
pub(crate) trait Rest {
    /// A lower bound on the rest of the way from corner `c` at `q` to `b` (consistent, so A*
    /// settles each corner once; infinite where c cannot reach b).
    fn rest(&self, c: u32, q: Pt, b: Pt) -> f64;
    /// Told after each corner a search settles (`settled` so far).
    fn settled(&mut self, grid: &Grid, b: Pt, settled: usize);
    /// A lower bound on the whole way from `a` to `b` (0 when only the straight line's).
    fn lower(&mut self, grid: &Grid, a: Pt, b: Pt) -> f64;
}

/// The straight line to the goal.
pub(crate) struct Straight;

impl Rest for Straight {
    #[inline]
    fn rest(&self, _: u32, q: Pt, b: Pt) -> f64 {
        dist(q, b)
    }
    #[inline]
    fn settled(&mut self, _: &Grid, _: Pt, _: usize) {}
    fn lower(&mut self, _: &Grid, _: Pt, _: Pt) -> f64 {
        0.0
    }
}

impl Guide<'_> {
    /// Bounds the goal `b`'s distances from the landmarks (once; None when none near).
    fn ask(&mut self, grid: &Grid, b: Pt) {
        if !std::mem::replace(&mut self.asked, true) {
            self.goal = grid.end_bounds(self.lm, b);
        }
    }
}

impl Rest for Guide<'_> {
    #[inline]
    fn rest(&self, c: u32, q: Pt, b: Pt) -> f64 {
        match &self.goal {
            Some(g) => dist(q, b).max(self.lm.towards(c, g)),
            None => dist(q, b),
        }
    }
    #[inline]
    fn settled(&mut self, grid: &Grid, b: Pt, settled: usize) {
        if settled >= self.after && !self.asked {
            self.ask(grid, b);
        }
    }
    fn lower(&mut self, grid: &Grid, a: Pt, b: Pt) -> f64 {
        self.ask(grid, b);
        match &self.goal {
            Some(g) => grid
                .end_bounds(self.lm, a)
                .map_or(0.0, |s| self.lm.between(&s, g)),
            None => 0.0,
        }
    }
}

/// A search stopped by its `halted` check before it finished.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Halted;

/// One query's answer: the path's points (start first; one point when start == goal) and length.
#[derive(Debug, Clone, PartialEq)]
pub struct Found {
    pub path: Vec<Pt>,
    pub length: f64,
}

impl Grid {
    /// Finds every corner's edges now, in parallel, and a small grid's corner table
    /// (`grid_table`): Ok(the number of edges, each counted at both ends), Ok(None) when `halted`
    /// said stop first (the edges found so far are kept), Err when the edges would not fit in
    /// this machine's memory (estimated from a sample of corners).
    pub fn prepare(&self, halted: &(dyn Fn() -> bool + Sync)) -> Result<Option<usize>, String> {
        let n = self.corners.len() as u32;
        if n == 0 {
            return Ok(Some(0));
        }
        let step = (n / PREPARE_SAMPLE).max(1);
        let sample: Vec<u32> = (0..n).step_by(step as usize).collect();
        let found: usize = sample.par_iter().map(|&c| self.edges_of(c).to.len()).sum();
        let per_corner = found as f64 / sample.len() as f64;
        let bytes = (per_corner * n as f64 * EDGE_BYTES * 1.5) as u64 + n as u64 * 64;
        crate::config::affordable(bytes).map_err(|e| format!("the edges of {n} corners: {e}"))?;
        let stop = std::sync::atomic::AtomicBool::new(false);
        (0..n).into_par_iter().with_min_len(64).for_each(|c| {
            if stop.load(std::sync::atomic::Ordering::Relaxed) {
                return;
            }
            if c % 64 == 0 && halted() {
                stop.store(true, std::sync::atomic::Ordering::Relaxed);
                return;
            }
            self.edges_of(c);
        });
        let search_first = || self.near_straight_share() >= 0.5;
        if stop.into_inner() || !self.build_table(&search_first, halted)? {
            return Ok(None);
        }
        // Landmarks for a grid without a table whose paths mostly wind (built, then kept if
        // they save enough).
        let winding = || self.near_straight_share() < 0.5;
        if self.table.get().is_none() && self.landmarks.get().is_none() && winding() {
            match self.find_landmarks(halted) {
                Some(lm) if self.landmarks_pay(&lm, halted) => drop(self.landmarks.set(lm)),
                _ if halted() => return Ok(None),
                _ => {}
            }
        }
        Ok(Some(self.edges_found()))
    }

    /// The number of edges found so far (each counted at both ends).
    pub fn edges_found(&self) -> usize {
        self.edges
            .iter()
            .map(|e| e.get().map_or(0, |v| v.to.len()))
            .sum()
    }

    fn take_scratch(&self) -> Scratch {
        self.scratch
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .pop()
            .unwrap_or_else(|| Scratch::new(&self.corners, GOAL_WALK_PER_CORNER))
    }

    fn give_scratch(&self, s: Scratch) {
        let mut pool = self.scratch.lock().unwrap_or_else(|p| p.into_inner());
        // Keep one per thread that asked at once, not more than the pool's threads.
        if pool.len() < rayon::current_num_threads() + 1 {
            pool.push(s);
        }
    }

    /// The path from `a` to `b` when it is the straight line (or the one point, a == b): no
    /// search, no scratch.
    pub fn direct(&self, a: Pt, b: Pt) -> Option<Found> {
        if a == b {
            return Some(Found {
                path: vec![a],
                length: 0.0,
            });
        }
        let d = (b.0 - a.0, b.1 - a.1);
        let free =
            self.end_allows(a, d) && self.end_allows(b, (-d.0, -d.1)) && self.segment_free(a, b);
        free.then(|| Found {
            path: vec![a, b],
            length: dist(a, b),
        })
    }

    /// The shortest path from `a` to `b` by the GPPC rules, both checked with
    /// [`Grid::check_point`] first: Ok(None) when none exists, Err(Halted) when `halted` said stop.
    pub fn shortest(
        &self,
        a: Pt,
        b: Pt,
        halted: &dyn Fn() -> bool,
    ) -> Result<Option<Found>, Halted> {
        match self.direct(a, b) {
            Some(found) => Ok(Some(found)),
            None => self.searched(a, b, halted),
        }
    }

    /// [`Grid::shortest`] where [`Grid::direct`] has said no: the search alone.
    pub fn searched(
        &self,
        a: Pt,
        b: Pt,
        halted: &dyn Fn() -> bool,
    ) -> Result<Option<Found>, Halted> {
        let mut s = self.take_scratch();
        let found = self.search(a, b, &mut s, halted);
        self.give_scratch(s);
        found
    }

    /// Does corner `c` see the goal `b` by a taut last segment (`restricted`: b on a double
    /// corner)?
    fn sees_goal(&self, c: u32, b: Pt, restricted: bool) -> bool {
        self.joins_end(c, b, restricted) && self.segment_free(self.point(c), b)
    }

    /// Marks (`sees_goal` = `stamp`) every corner within `e` that [`Grid::sees_goal`], by one scan
    /// from the goal.
    fn mark_sees_goal(
        &self,
        b: Pt,
        restricted: bool,
        e: Option<&Ellipse>,
        stamp: u32,
        nodes: &mut [crate::grid::Node],
        vis: &mut Vec<u32>,
    ) {
        self.visible_within(b, e, vis);
        for &c in vis.iter() {
            if self.joins_end(c, b, restricted) {
                nodes[c as usize].sees_goal = stamp;
            }
        }
    }

    /// A* over the corners from `a` to `b` (not in sight of each other), within ellipses of
    /// growing bounds: a path no longer than a bound has all its corners inside, so a search
    /// pruned to the ellipse finds the shortest path when it is no longer than the bound, and a
    /// search that cut nothing off is complete.
    pub(crate) fn search(
        &self,
        a: Pt,
        b: Pt,
        s: &mut Scratch,
        halted: &dyn Fn() -> bool,
    ) -> Result<Option<Found>, Halted> {
        let lm = self.landmarks.get();
        self.search_by(a, b, lm, LANDMARKS_AFTER, s, halted)
    }

    /// [`Grid::search`] with landmarks `lm` (or none), asked once a search has settled `after`
    /// corners.
    pub(crate) fn search_by(
        &self,
        a: Pt,
        b: Pt,
        lm: Option<&Landmarks>,
        after: usize,
        s: &mut Scratch,
        halted: &dyn Fn() -> bool,
    ) -> Result<Option<Found>, Halted> {
        // Landmarks bound the rest of the way from each corner, once a search settles many.
        match lm {
            Some(lm) => {
                let mut guide = Guide {
                    lm,
                    after,
                    goal: None,
                    asked: false,
                };
                self.search_with(a, b, &mut guide, s, halted)
            }
            None => self.search_with(a, b, &mut Straight, s, halted),
        }
    }

    /// [`Grid::search`] with the rest of the way bounded by `guide`.
    fn search_with<R: Rest>(
        &self,
        a: Pt,
        b: Pt,
        guide: &mut R,
        s: &mut Scratch,
        halted: &dyn Fn() -> bool,
    ) -> Result<Option<Found>, Halted> {
        let mut bound = dist(a, b) * FIRST_BOUND + 2.0;
        // Near-straight paths are settled by searches pruned to growing ellipses (but a small
        // grid whose paths mostly wind asks its table at once).
        let tries = match self.table.get() {
            Some(t) if !t.search_first => 0,
            _ => PRUNED_TRIES,
        };
        for _ in 0..tries {
            let e = Ellipse::new(a, b, bound);
            let (found, complete) = self.search_within(a, b, guide, Some(&e), bound, s, halted)?;
            match found {
                Some(f) => return Ok(Some(f)),
                None if complete => return Ok(None),
                None => bound *= GROW_BOUND,
            }
            // The landmarks also bound the whole way, so that the next ellipse holds it.
            let lower = guide.lower(self, a, b);
            if lower == f64::INFINITY {
                return Ok(None); // a landmark reaches one end and not the other
            }
            bound = bound.max(lower * FIRST_BOUND + 2.0);
        }
        // Then a small grid's table, where a search would settle most of its corners.
        if let Some(answer) = self.by_table(a, b, bound, &mut s.visible) {
            return Ok(answer.map(|(path, length)| Found { path, length }));
        }
        // Then one search unpruned from the start's corners in the last ellipse: its length L
        // bounds the shortest, whose corners lie in the ellipse of bound L.
        let e = Ellipse::new(a, b, bound);
        let (found, complete) =
            self.search_within(a, b, guide, Some(&e), f64::INFINITY, s, halted)?;
        match found {
            Some(f) if f.length <= bound || complete => Ok(Some(f)),
            Some(f) => {
                let last = f.length * (1.0 + 1e-9);
                let e = Ellipse::new(a, b, last);
                let (better, _) = self.search_within(a, b, guide, Some(&e), last, s, halted)?;
                Ok(better.filter(|g| g.length < f.length).or(Some(f)))
            }
            None if complete => Ok(None),
            None => Ok(self
                .search_within(a, b, guide, None, f64::INFINITY, s, halted)?
                .0),
        }
    }

    /// One A* from the start's corners within ellipse `e` (all of them without one), nodes past
    /// `bound` dropped, the rest of the way bounded by `guide`: (the path, whether nothing was cut
    /// off).
    #[allow(clippy::too_many_arguments)]
    fn search_within<R: Rest>(
        &self,
        a: Pt,
        b: Pt,
        guide: &mut R,
        e: Option<&Ellipse>,
        bound: f64,
        s: &mut Scratch,
        halted: &dyn Fn() -> bool,
    ) -> Result<(Option<Found>, bool), Halted> {
        let stamp = s.next();
        let mut vis = std::mem::take(&mut s.visible);
        const START: u32 = u32::MAX;
        let mut open = std::mem::take(&mut s.open);
        open.clear();
        let nodes = &mut s.nodes;
        let mut cut = self.visible_within(a, e, &mut vis);
        // The scan from the goal costs about what the start's did, which found these.
        let budget = s.goal_walk_per_corner * vis.len() as f64;
        let start_restricted = self.on_double_corner(a);
        for &c in &vis {
            if !self.joins_end(c, a, start_restricted) {
                continue;
            }
            let q = self.point(c);
            let g = dist(a, q);
            let f = g + guide.rest(c, q, b);
            if !within(f, bound, &mut cut) {
                continue;
            }
            let node = &mut nodes[c as usize];
            if node.seen != stamp || g < node.g {
                (node.seen, node.g, node.parent) = (stamp, g, START);
                open.push(Reverse((f.to_bits(), c)));
            }
        }
        let goal_restricted = self.on_double_corner(b);
        // The last segment: a segment test per settled corner, until they have cost about one
        // scan from the goal; then that scan marks the corners that see the goal (exact inside
        // `e`, where a bounded search settles all its corners).
        let mut goal_walk = 0.0;
        let mut marked = false;
        let inside = |q: Pt| match e {
            Some(e) if bound.is_infinite() => dist(a, q) + dist(q, b) <= e.bound,
            _ => true,
        };
        let mut best = f64::INFINITY;
        let mut best_last = START;
        let mut settled = 0usize;
        while let Some(Reverse((key, c))) = open.pop() {
            let f = f64::from_bits(key);
            if f >= best {
                break;
            }
            let node = &mut nodes[c as usize];
            if node.closed == stamp {
                continue;
            }
            node.closed = stamp;
            let (g, parent) = (node.g, node.parent);
            settled += 1;
            guide.settled(self, b, settled);
            if settled % HALT_EVERY == 0 && halted() {
                return Err(Halted);
            }
            let here = self.point(c);
            let from = if parent == START {
                a
            } else {
                self.point(parent)
            };
            let total = g + dist(here, b);
            if total < best && self.taut_turn(c, from, b) {
                if !marked && goal_walk >= budget {
                    self.mark_sees_goal(b, goal_restricted, e, stamp, nodes, &mut vis);
                    marked = true;
                }
                let reached = if marked && inside(here) {
                    nodes[c as usize].sees_goal == stamp
                } else {
                    goal_walk += (b.0 - here.0).abs() + (b.1 - here.1).abs();
                    self.sees_goal(c, b, goal_restricted)
                };
                if reached {
                    best = total;
                    best_last = c;
                }
            }
            let edges = self.edges_of(c);
            let arc = if parent == START {
                Arc::All(edges.to.iter())
            } else {
                self.turn_arc(edges, c, from)
            };
            for edge in arc {
                let n = edge.to;
                let next = &mut nodes[n as usize];
                if next.closed == stamp {
                    continue;
                }
                let q = next.point();
                if !self.taut_turn(c, from, q) {
                    continue;
                }
                let gn = g + dist(here, q);
                if next.seen != stamp || gn < next.g {
                    let f = gn + guide.rest(n, q, b);
                    if !within(f, bound, &mut cut) {
                        continue;
                    }
                    (next.seen, next.g, next.parent) = (stamp, gn, c);
                    if f < best {
                        open.push(Reverse((f.to_bits(), n)));
                    }
                }
            }
        }
        s.visible = vis;
        s.open = open;
        s.settled += settled as u64;
        if best_last == START {
            return Ok((None, !cut));
        }
        let mut path = vec![b];
        let mut c = best_last;
        while c != START {
            path.push(self.point(c));
            c = nodes[c as usize].parent;
        }
        path.push(a);
        path.reverse();
        Ok((Some(Found { path, length: best }), !cut))
    }

    /// Whether landmarks `lm` save enough work: sample queries between corners spread over the
    /// grid settle at most `KEEP_IF_SETTLED` of the corners with them that they settle without
    /// (a count, so the same choice on every run).
    fn landmarks_pay(&self, lm: &Landmarks, halted: &(dyn Fn() -> bool + Sync)) -> bool {
        let mut lease = Lease(self, Some(self.take_scratch()));
        let s = lease.scratch();
        let mut settled = [0u64; 2];
        for (a, b) in self.sample_pairs() {
            for (i, with) in [None, Some(lm)].into_iter().enumerate() {
                s.settled = 0;
                if self
                    .search_by(a, b, with, LANDMARKS_AFTER, s, halted)
                    .is_err()
                {
                    return false;
                }
                settled[i] += s.settled;
            }
        }
        settled[0] > 0 && settled[1] as f64 <= KEEP_IF_SETTLED * settled[0] as f64
    }

    /// The sample queries that decide on a table's order and on landmarks: between corners
    /// spread over the grid, half its corners apart in order, not in sight of each other.
    fn sample_pairs(&self) -> impl Iterator<Item = (Pt, Pt)> + '_ {
        let n = self.corners.len();
        (0..SAMPLE_QUERIES)
            .map(move |k| {
                let c = k * n / SAMPLE_QUERIES;
                (self.point(c as u32), self.point(((c + n / 2) % n) as u32))
            })
            .filter(|&(a, b)| self.direct(a, b).is_none())
    }

    /// The share of sample queries (between corners spread over the grid, not in sight of each
    /// other) that the first search, within a thin ellipse, answers: paths near straight.
    fn near_straight_share(&self) -> f64 {
        let (mut tried, mut answered) = (0usize, 0usize);
        let mut lease = Lease(self, Some(self.take_scratch()));
        let s = lease.scratch();
        for (a, b) in self.sample_pairs() {
            let bound = dist(a, b) * FIRST_BOUND + 2.0;
            let e = Ellipse::new(a, b, bound);
            tried += 1;
            if let Ok((found, complete)) =
                self.search_within(a, b, &mut Straight, Some(&e), bound, s, &|| false)
            {
                answered += usize::from(found.is_some() || complete);
            }
        }
        if tried == 0 {
            1.0
        } else {
            answered as f64 / tried as f64
        }
    }

    /// Many queries at once, in parallel: one answer per (start, goal), in order; Err(Halted) when
    /// `halted` said stop before all were answered.
    pub fn shortest_many(
        &self,
        queries: &[(Pt, Pt)],
        halted: &(dyn Fn() -> bool + Sync),
    ) -> Result<Vec<Option<Found>>, Halted> {
        // One scratch a piece of work, not a query: the pool's lock is shared by the threads.
        queries
            .par_iter()
            .with_min_len(4)
            .map_init(
                || Lease(self, Some(self.take_scratch())),
                |lease, &(a, b)| match self.direct(a, b) {
                    Some(found) => Ok(Some(found)),
                    None => self.search(a, b, lease.scratch(), halted),
                },
            )
            .collect()
    }
}

/// Is key `f` within `bound`? A key past it is cut off (`cut`); an infinite one cannot reach
/// the goal at all.
#[inline]
fn within(f: f64, bound: f64, cut: &mut bool) -> bool {
    if f == f64::INFINITY {
        return false;
    }
    *cut |= f > bound;
    f <= bound
}

/// A scratch taken from a grid's pool, given back when dropped.
struct Lease<'g>(&'g Grid, Option<Scratch>);

impl Lease<'_> {
    fn scratch(&mut self) -> &mut Scratch {
        self.1.as_mut().expect("held until dropped")
    }
}

impl Drop for Lease<'_> {
    fn drop(&mut self) {
        if let Some(s) = self.1.take() {
            self.0.give_scratch(s);
        }
    }
}
