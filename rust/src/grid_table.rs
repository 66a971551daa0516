//! The corner table of a small grid (`crate::grid`): the shortest distance between every two
//! corners and the first corner on the way, from one Dijkstra per corner over the taut edges, so
//! that a query on a prepared grid is a scan from each end and a look-up per pair of corners they
//! see, not a search.
//!
//! A shortest path between two points turns only at corners, and each of its segments is a taut
//! edge (or starts or ends it), so its length is the least |a - s| + D(s, g) + |g - b| over the
//! corners s in sight of a and g in sight of b, with the taut last and first segments.
//!
//! Twin: none; judged with `crate::grid` by its tests (Dijkstra over the full visibility graph).

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use rayon::prelude::*;

use crate::grid::{cross, dist, Ellipse, Grid, Pt, Table};

/// A table is kept for grids of at most this many corners (12 bytes a pair: 12.6 MB at most)
/// and whose Dijkstras relax at most this many edges in all (a few tens of ms on one core).
const TABLE_CORNERS: usize = 1024;
const TABLE_WORK: usize = 20_000_000;

/// A corner on a Dijkstra's open list: its distance, then its id; the smallest distance first,
/// then the smallest id (a fixed order on ties).
#[derive(PartialEq)]
struct Open(f64, u32);
impl Eq for Open {}
impl Ord for Open {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
}
impl PartialOrd for Open {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// Where a pair of ends meets the table: the corner after the start, the one before the goal.
struct Pair {
    length: f64,
    first: u32,
    last: u32,
}

impl Grid {
    /// Whether a grid this size gets a table.
    pub(crate) fn wants_table(&self) -> bool {
        let n = self.corners.len();
        n > 0 && n <= TABLE_CORNERS && n.saturating_mul(self.edges_found()) <= TABLE_WORK
    }

    /// Builds the corner table when the grid is small enough (every corner's edges found), to be
    /// asked before (`search_first` false) or after a search within a thin ellipse:
    /// Ok(false) when `halted` said stop first (no table then), Ok(true) otherwise.
    pub(crate) fn build_table(
        &self,
        search_first: &dyn Fn() -> bool,
        halted: &(dyn Fn() -> bool + Sync),
    ) -> Result<bool, String> {
        let n = self.corners.len();
        if !self.wants_table() || self.table.get().is_some() {
            return Ok(true);
        }
        crate::config::affordable((n * n * 12) as u64)
            .map_err(|e| format!("the table of {n} corners: {e}"))?;
        let rows: Vec<Option<(Vec<f64>, Vec<u32>)>> = (0..n as u32)
            .into_par_iter()
            .map(|s| (!halted()).then(|| self.distances_from(s)))
            .collect();
        let mut dist = Vec::with_capacity(n * n);
        let mut next = Vec::with_capacity(n * n);
        for row in rows {
            let Some((d, f)) = row else {
                return Ok(false);
            };
            dist.extend(d);
            next.extend(f);
        }
        let table = Table {
            n,
            dist: dist.into(),
            next: next.into(),
            search_first: search_first(),
        };
        let _ = self.table.set(table);
        Ok(true)
    }

    /// Dijkstra from corner `s` over the taut edges: each corner's distance (infinite where out
    /// of reach) and the first corner after `s` on the way (u32::MAX where none).
    fn distances_from(&self, s: u32) -> (Vec<f64>, Vec<u32>) {
        self.dijkstra(&[(s, 0.0)], Some(s), &|| false)
            .expect("never halted")
    }

    /// Dijkstra over the taut edges from `seeds` (corner, distance): each corner's distance
    /// (infinite where out of reach) and, given the `source` among them, the first corner after
    /// it on the way (u32::MAX where none; empty without a source); None when `halted` said stop.
    pub(crate) fn dijkstra(
        &self,
        seeds: &[(u32, f64)],
        source: Option<u32>,
        halted: &dyn Fn() -> bool,
    ) -> Option<(Vec<f64>, Vec<u32>)> {
        let n = self.corners.len();
        let mut d = vec![f64::INFINITY; n];
        let mut first = vec![u32::MAX; if source.is_some() { n } else { 0 }];
        let mut done = vec![false; n];
        let mut open = BinaryHeap::new();
        for &(c, g) in seeds {
            if g < d[c as usize] {
                d[c as usize] = g;
                open.push(Open(g, c));
            }
        }
        if let Some(s) = source {
            first[s as usize] = s;
        }
        let mut settled = 0usize;
        while let Some(Open(g, u)) = open.pop() {
            if std::mem::replace(&mut done[u as usize], true) {
                continue;
            }
            settled += 1;
            if settled % 4096 == 0 && halted() {
                return None;
            }
            let here = self.point(u);
            for e in self.edges_of(u).to.iter() {
                let v = e.to as usize;
                let gv = g + dist(here, self.point(e.to));
                if !done[v] && gv < d[v] {
                    d[v] = gv;
                    if let Some(s) = source {
                        first[v] = if u == s { e.to } else { first[u as usize] };
                    }
                    open.push(Open(gv, e.to));
                }
            }
        }
        Some((d, first))
    }

    /// The shortest path from `a` to `b` (not in sight of each other) by the corner table, if
    /// the grid has one (Some(the answer) then, None without a table), looking first at the
    /// corners within the ellipse of `bound`.
    pub(crate) fn by_table(
        &self,
        a: Pt,
        b: Pt,
        bound: f64,
        vis: &mut Vec<u32>,
    ) -> Option<Option<(Vec<Pt>, f64)>> {
        let t = self.table.get()?;
        // The corners of a path no longer than a bound lie within its ellipse: first `bound`'s,
        // then the one of the length found (or, finding none, every corner in sight).
        let best = match self.best_pair(t, a, b, Some(&Ellipse::new(a, b, bound)), vis) {
            Some(p) if p.length <= bound => Some(p),
            Some(p) => {
                let e = Ellipse::new(a, b, p.length * (1.0 + 1e-9));
                let q = self.best_pair(t, a, b, Some(&e), vis);
                q.filter(|q| q.length < p.length).or(Some(p))
            }
            None => self.best_pair(t, a, b, None, vis),
        };
        let Some(p) = best else {
            return Some(None);
        };
        let mut path = vec![a];
        let mut c = p.first;
        loop {
            push_turn(&mut path, self.point(c));
            if c == p.last {
                break;
            }
            c = t.next[c as usize * t.n + p.last as usize];
        }
        push_turn(&mut path, b);
        let length = path.windows(2).map(|w| dist(w[0], w[1])).sum();
        Some(Some((path, length)))
    }

    /// The best pair of corners in sight of `a` and of `b` (within `e`) by the table, if any
    /// pair is joined.
    fn best_pair(
        &self,
        t: &Table,
        a: Pt,
        b: Pt,
        e: Option<&Ellipse>,
        vis: &mut Vec<u32>,
    ) -> Option<Pair> {
        // The corners an end sees by a taut segment, through its quadrant on a double corner.
        let mut ends = |p: Pt| -> Vec<(u32, Pt, f64)> {
            self.visible_within(p, e, vis);
            let restricted = self.on_double_corner(p);
            vis.iter()
                .filter(|&&c| self.joins_end(c, p, restricted))
                .map(|&c| (c, self.point(c), dist(p, self.point(c))))
                .collect()
        };
        let from = ends(a);
        let to = ends(b);
        let mut best: Option<Pair> = None;
        for &(s, q, ds) in &from {
            // No path through s is shorter than the straight line on from it.
            if best.as_ref().is_some_and(|p| ds + dist(q, b) >= p.length) {
                continue;
            }
            let row = &t.dist[s as usize * t.n..(s as usize + 1) * t.n];
            for &(g, _, dg) in &to {
                let length = ds + row[g as usize] + dg;
                if length < best.as_ref().map_or(f64::INFINITY, |p| p.length) {
                    best = Some(Pair {
                        length,
                        first: s,
                        last: g,
                    });
                }
            }
        }
        best
    }
}

/// Appends `q` to a path, first dropping its last point when the path goes straight through it
/// (a corner passed straight is no turn; exact on lattice points).
fn push_turn(path: &mut Vec<Pt>, q: Pt) {
    if let [.., u, v] = path[..] {
        let (d0, d1) = ((v.0 - u.0, v.1 - u.1), (q.0 - v.0, q.1 - v.1));
        if cross(d0, d1) == 0.0 && d0.0 * d1.0 + d0.1 * d1.1 > 0.0 {
            path.pop();
        }
    }
    path.push(q);
}
