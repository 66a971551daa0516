//! A grid corner's taut edges (`crate::grid`): found by the visibility scan on first use and
//! kept, sorted by how far they turn from the corner's blocked cell, so that the edges a path
//! may leave a corner by, come from a given side, are read from one end with no search.
//!
//! Twin: none; judged with `crate::grid` by its tests (Dijkstra over the full visibility graph).

use crate::grid::{cross, quadrant_allows, Edge, Edges, Grid, Pt};

/// A number that grows with the direction's angle, in [0, 4) (cheaper than atan2).
fn diamond(dx: f64, dy: f64) -> f64 {
    let p = dx / (dx.abs() + dy.abs());
    if dy >= 0.0 {
        1.0 - p
    } else {
        3.0 + p
    }
}

/// Widening of an arc of directions, in [`diamond`] units, well above an f32's rounding there
/// (exact tests decide at its ends).
const ARC_EPS: f64 = 1e-5;

impl Grid {
    /// Does the line through corner `c` in direction `d` miss c's blocked cell?
    pub(crate) fn taut_end(&self, c: u32, d: Pt) -> bool {
        let k = self.corners[c as usize];
        (k.qx as f64 * d.0) * (k.qy as f64 * d.1) <= 0.0
    }

    /// May a path's end `p` be joined to corner `c` by a segment taut at `c`, leaving (or
    /// reaching) `p` through its quadrant when `restricted` (p on a double corner)?
    pub(crate) fn joins_end(&self, c: u32, p: Pt, restricted: bool) -> bool {
        let q = self.point(c);
        let d = (q.0 - p.0, q.1 - p.1);
        self.taut_end(c, d) && quadrant_allows(restricted, d)
    }

    /// Is the turn at corner `c`, from `from` to `to`, around c's blocked cell?
    pub(crate) fn taut_turn(&self, c: u32, from: Pt, to: Pt) -> bool {
        let k = self.corners[c as usize];
        let at = (k.x as f64, k.y as f64);
        let u = (from.0 - at.0, from.1 - at.1);
        let w = (to.0 - at.0, to.1 - at.1);
        let diag = (k.qx as f64, k.qy as f64);
        let s = cross(u, w);
        s != 0.0 && cross(u, diag) * s > 0.0 && cross(diag, w) * s > 0.0
    }

    /// The taut edges of corner `c` (found on first use, then kept), sorted by direction.
    pub(crate) fn edges_of(&self, c: u32) -> &Edges {
        self.edges[c as usize].get_or_init(|| {
            let mut seen = Vec::new();
            let p = self.point(c);
            self.visible(p, &mut seen);
            let k = self.corners[c as usize];
            let base = diamond(k.qx as f64, k.qy as f64);
            let mut v: Vec<(f64, u32)> = seen
                .into_iter()
                .filter_map(|n| {
                    let q = self.point(n);
                    let d = (q.0 - p.0, q.1 - p.1);
                    let keep = n != c && self.taut_end(c, d) && self.taut_end(n, d);
                    keep.then(|| (turned(diamond(d.0, d.1), base), n))
                })
                .collect();
            // By direction, so that a turn looks only at the arc it may leave by.
            v.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
            Edges {
                to: v
                    .iter()
                    .map(|x| Edge {
                        to: x.1,
                        turn: x.0 as f32,
                    })
                    .collect(),
            }
        })
    }

    /// The edges of corner `c` a path come from `from` may leave by: those between the direction
    /// of c's blocked cell and straight on (a superset, cut by direction; `taut_turn` decides).
    /// They are read in order from one end, so the arc's far end is found by the loop that uses
    /// them, with no search.
    pub(crate) fn turn_arc<'e>(&self, e: &'e Edges, c: u32, from: Pt) -> Arc<'e> {
        let k = self.corners[c as usize];
        let on = (k.x as f64 - from.0, k.y as f64 - from.1);
        let diag = (k.qx as f64, k.qy as f64);
        let t = turned(diamond(on.0, on.1), diamond(diag.0, diag.1));
        // The arc from the blocked cell's direction to straight on, the short way.
        if cross(diag, on) > 0.0 {
            Arc::Before(e.to.iter(), (t + ARC_EPS) as f32)
        } else {
            Arc::After(e.to.iter().rev(), (t - ARC_EPS) as f32)
        }
    }
}

/// The edges of an arc of directions from one end of a corner's edges: those up to a direction
/// (`Before`), those from one on, read backwards (`After`), or all of them.
pub(crate) enum Arc<'e> {
    Before(std::slice::Iter<'e, Edge>, f32),
    After(std::iter::Rev<std::slice::Iter<'e, Edge>>, f32),
    All(std::slice::Iter<'e, Edge>),
}

impl<'e> Iterator for Arc<'e> {
    type Item = &'e Edge;
    fn next(&mut self) -> Option<&'e Edge> {
        match self {
            Arc::Before(it, t) => it.next().filter(|e| e.turn <= *t),
            Arc::After(it, t) => it.next().filter(|e| e.turn >= *t),
            Arc::All(it) => it.next(),
        }
    }
}

/// Direction `a` counter-clockwise from direction `base`, both in [`diamond`] units: in [0, 4).
fn turned(a: f64, base: f64) -> f64 {
    let t = a - base;
    if t < 0.0 {
        t + 4.0
    } else {
        t
    }
}
