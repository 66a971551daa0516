//! A uniform grid over the edges of one large simple polygon, so that its segment tests visit the
//! edges near the segment instead of all of them.
//!
//! Rust only: the answers are those of `geometry::segment_enters_simple` and
//! `geometry::dist_segment_polygon` to the bit, because every edge that can change an answer lies
//! in the cells searched and each edge is tested with the same arithmetic (the reference walks
//! every edge and agrees).

use std::cell::RefCell;

use crate::geometry::{dist, dist_point_segment, dist_segment_segment, Cut, P2};

/// Polygons with at least this many points get a grid (below, walking every edge is cheaper).
pub const EDGE_GRID_MIN: usize = 64;
/// Cells per axis at most.
const MAX_CELLS_PER_AXIS: usize = 1024;

thread_local! {
    /// Candidate edges of one query (reused: no allocation per test).
    static CANDIDATES: RefCell<Vec<u32>> = const { RefCell::new(Vec::new()) };
    /// The cells a corridor query has visited: `stamp[c] == generation` (reused across queries
    /// and grids; a new generation per query).
    static VISITED: RefCell<(Vec<u32>, u32)> = const { RefCell::new((Vec::new(), 0)) };
}

/// Edge i of a polygon runs from point i − 1 to point i (cyclically), the order in which
/// `geometry` walks them.
#[derive(Clone, Debug)]
pub struct EdgeGrid {
    x0: f64,
    y0: f64,
    cell: f64,
    nx: usize,
    ny: usize,
    /// Cell c's edges are `ids[start[c]..start[c + 1]]` (ascending).
    start: Vec<u32>,
    ids: Vec<u32>,
}

impl EdgeGrid {
    /// The grid of `pts` (counter-clockwise, at least 3): about one cell per edge over the
    /// polygon's box, each edge in every cell its box meets.
    pub fn new(pts: &[P2]) -> EdgeGrid {
        let n = pts.len();
        let (mut lo, mut hi) = (pts[0], pts[0]);
        for p in pts {
            lo = P2::new(lo.x.min(p.x), lo.y.min(p.y));
            hi = P2::new(hi.x.max(p.x), hi.y.max(p.y));
        }
        let (w, h) = (
            (hi.x - lo.x).max(f64::MIN_POSITIVE),
            (hi.y - lo.y).max(f64::MIN_POSITIVE),
        );
        let mut cell = (w * h / n as f64).sqrt();
        if !(cell.is_finite() && cell > 0.0) {
            cell = w.max(h);
        }
        let cap = MAX_CELLS_PER_AXIS as f64;
        cell = cell.max(w / cap).max(h / cap);
        let nx = ((w / cell).ceil() as usize).clamp(1, MAX_CELLS_PER_AXIS);
        let ny = ((h / cell).ceil() as usize).clamp(1, MAX_CELLS_PER_AXIS);
        let mut g = EdgeGrid {
            x0: lo.x,
            y0: lo.y,
            cell,
            nx,
            ny,
            start: Vec::new(),
            ids: Vec::new(),
        };
        let boxes: Vec<(usize, usize, usize, usize)> = (0..n)
            .map(|i| {
                let (p, q) = (pts[(i + n - 1) % n], pts[i]);
                let (c0, r0) = g.cell_of(P2::new(p.x.min(q.x), p.y.min(q.y)));
                let (c1, r1) = g.cell_of(P2::new(p.x.max(q.x), p.y.max(q.y)));
                (c0, r0, c1, r1)
            })
            .collect();
        let mut count = vec![0u32; nx * ny + 1];
        for &(c0, r0, c1, r1) in &boxes {
            for r in r0..=r1 {
                for c in c0..=c1 {
                    count[r * nx + c + 1] += 1;
                }
            }
        }
        for k in 1..count.len() {
            count[k] += count[k - 1];
        }
        let mut fill = count.clone();
        g.ids = vec![0; count[nx * ny] as usize];
        for (i, &(c0, r0, c1, r1)) in boxes.iter().enumerate() {
            for r in r0..=r1 {
                for c in c0..=c1 {
                    let k = r * nx + c;
                    g.ids[fill[k] as usize] = i as u32;
                    fill[k] += 1;
                }
            }
        }
        g.start = count;
        g
    }

    /// The cell (column, row) holding p, clamped to the grid.
    fn cell_of(&self, p: P2) -> (usize, usize) {
        let f = |v: f64, n: usize| -> usize {
            if v.is_nan() || v <= 0.0 {
                0
            } else {
                (v as usize).min(n - 1)
            }
        };
        (
            f((p.x - self.x0) / self.cell, self.nx),
            f((p.y - self.y0) / self.cell, self.ny),
        )
    }

    /// Every edge in the cells that meet the box [lo, hi] (clamped to the grid), once each,
    /// ascending, into `out`.
    fn collect(&self, lo: P2, hi: P2, out: &mut Vec<u32>) {
        out.clear();
        let (c0, r0) = self.cell_of(lo);
        let (c1, r1) = self.cell_of(hi);
        for r in r0..=r1 {
            for c in c0..=c1 {
                let k = r * self.nx + c;
                out.extend_from_slice(
                    &self.ids[self.start[k] as usize..self.start[k + 1] as usize],
                );
            }
        }
        out.sort_unstable();
        out.dedup();
    }

    /// Calls `f` with every edge (possibly more than once) in the cells within `pad` of the
    /// segment a→b (a corridor of cells around points every half cell along it), stopping at the
    /// first `true`; returns whether one was.
    fn any_in_corridor(&self, a: P2, b: P2, pad: f64, mut f: impl FnMut(usize) -> bool) -> bool {
        let k = ((pad / self.cell).ceil() as usize)
            .saturating_add(1)
            .min(self.nx.max(self.ny));
        // Only the part of a→b within pad (and a cell) of the grid can come near an edge.
        let m = pad + self.cell;
        let lo = P2::new(self.x0 - m, self.y0 - m);
        let hi = P2::new(
            self.x0 + self.cell * self.nx as f64 + m,
            self.y0 + self.cell * self.ny as f64 + m,
        );
        let Some((a, b)) = clip(a, b, lo, hi) else {
            return false;
        };
        let len = dist(a, b);
        // Every half cell (bounded: the clipped part spans at most the grid and its margin).
        let steps = ((len / (0.5 * self.cell)).ceil() as usize).clamp(1, 1 << 24);
        VISITED.with(|v| {
            let (stamp, generation) = &mut *v.borrow_mut();
            if stamp.len() < self.nx * self.ny {
                stamp.resize(self.nx * self.ny, 0);
            }
            *generation = generation.wrapping_add(1);
            if *generation == 0 {
                stamp.iter_mut().for_each(|x| *x = 0);
                *generation = 1;
            }
            let gen = *generation;
            for step in 0..=steps {
                let t = step as f64 / steps as f64;
                let p = P2::new(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
                let (c, r) = self.cell_of(p);
                let (c0, c1) = (c.saturating_sub(k), (c + k).min(self.nx - 1));
                let (r0, r1) = (r.saturating_sub(k), (r + k).min(self.ny - 1));
                for rr in r0..=r1 {
                    for cc in c0..=c1 {
                        let cell = rr * self.nx + cc;
                        if stamp[cell] == gen {
                            continue;
                        }
                        stamp[cell] = gen;
                        let (s0, s1) = (self.start[cell] as usize, self.start[cell + 1] as usize);
                        for &i in &self.ids[s0..s1] {
                            if f(i as usize) {
                                return true;
                            }
                        }
                    }
                }
            }
            false
        })
    }

    /// `geometry::point_in_polygon(p, pts)`: the parity of the edges crossed by the ray from p
    /// towards +x, counted over the cells of p's row from p rightwards.
    pub fn point_in_polygon(&self, p: P2, pts: &[P2]) -> bool {
        let top = self.y0 + self.cell * self.ny as f64;
        if !(p.y >= self.y0 && p.y <= top) {
            return false; // no edge spans p's height
        }
        CANDIDATES.with(|c| {
            let out = &mut *c.borrow_mut();
            // From one cell left of p: an edge's crossing may round past its own box.
            let from = P2::new(p.x - self.cell, p.y);
            let right = P2::new(self.x0 + self.cell * self.nx as f64, p.y);
            self.collect(from, right, out);
            parity(p, pts, out)
        })
    }

    /// `geometry::dist_segment_polygon(a, b, pts) < need` (need > 0): a inside, or an edge nearer
    /// than need, searched in the cells within need of the segment's box.
    pub fn segment_nearer_than(&self, a: P2, b: P2, pts: &[P2], need: f64) -> bool {
        if self.point_in_polygon(a, pts) {
            return true;
        }
        let n = pts.len();
        self.any_in_corridor(a, b, need, |i| {
            dist_segment_segment(a, b, pts[(i + n - 1) % n], pts[i]) < need
        })
    }

    /// `geometry::dist_segment_polygon(a, b, pts) <= tol` (tol > 0; the contact test): a inside,
    /// or an edge within tol.
    pub fn segment_within(&self, a: P2, b: P2, pts: &[P2], tol: f64) -> bool {
        if self.point_in_polygon(a, pts) {
            return true;
        }
        let n = pts.len();
        self.any_in_corridor(a, b, tol, |i| {
            dist_segment_segment(a, b, pts[(i + n - 1) % n], pts[i]) <= tol
        })
    }

    /// `geometry::segment_enters_simple(a, b, pts, depth, ts)`, with the edges near the segment
    /// only: the same crossings, the same cut points (sorted), the same midpoint tests.
    pub fn segment_enters(&self, a: P2, b: P2, pts: &[P2], depth: f64, ts: &mut Vec<f64>) -> bool {
        let n = pts.len();
        let seg = Cut::new(a, b, depth, ts);
        // A vertex seen twice cuts at the same t twice: an empty piece, skipped.
        if self.any_in_corridor(a, b, depth, |i| {
            seg.crosses_or_cuts(pts[(i + n - 1) % n], pts[i], ts)
        }) {
            return true;
        }
        seg.some_piece_inside(ts, |m| {
            self.point_in_polygon(m, pts) && self.boundary_farther_than(m, pts, depth)
        })
    }

    /// `geometry::dist_point_boundary(p, pts) > depth`: no edge within depth of p.
    fn boundary_farther_than(&self, p: P2, pts: &[P2], depth: f64) -> bool {
        let n = pts.len();
        !self.any_in_corridor(p, p, depth, |i| {
            dist_point_segment(p, pts[(i + n - 1) % n], pts[i]) <= depth
        })
    }
}

/// The part of a→b inside the box [lo, hi] (Liang–Barsky), or `None` when it misses it.
fn clip(a: P2, b: P2, lo: P2, hi: P2) -> Option<(P2, P2)> {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.x - lo.x),
        (dx, hi.x - a.x),
        (-dy, a.y - lo.y),
        (dy, hi.y - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| P2::new(a.x + t * dx, a.y + t * dy);
    Some((at(t0), at(t1)))
}

/// The ray-casting parity of `point_in_polygon` over the edges `ids` only.
fn parity(p: P2, pts: &[P2], ids: &[u32]) -> bool {
    let n = pts.len();
    let mut inside = false;
    for &i in ids {
        let i = i as usize;
        let (pi, pj) = (pts[i], pts[(i + n - 1) % n]);
        if (pi.y > p.y) != (pj.y > p.y) {
            let xint = (pj.x - pi.x) * (p.y - pi.y) / (pj.y - pi.y) + pi.x;
            if p.x < xint {
                inside = !inside;
            }
        }
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{dist_segment_polygon, point_in_polygon, segment_enters_simple};
    use crate::rng::{streams, Stream};

    /// A star-like simple polygon of n points around (100, 100), counter-clockwise.
    fn wobbly(n: usize) -> Vec<P2> {
        (0..n)
            .map(|k| {
                let a = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                let r = 50.0 * (1.0 + 0.3 * (k % 7) as f64 / 7.0);
                P2::new(100.0 + r * a.cos(), 100.0 + r * a.sin())
            })
            .collect()
    }

    #[test]
    fn the_grid_answers_as_the_walk_over_every_edge() {
        let mut s = Stream::new(3, 0, 0, streams::INIT);
        for n in [64, 500, 3000] {
            let pts = wobbly(n);
            let g = EdgeGrid::new(&pts);
            let mut ts = Vec::new();
            let mut ts2 = Vec::new();
            let mut inside = 0;
            for k in 0..4000 {
                // Segments of every size, from tiny to across the polygon; some along its edges.
                let a = if k % 5 == 0 {
                    pts[s.below(n)]
                } else {
                    P2::new(s.range(30.0, 170.0), s.range(30.0, 170.0))
                };
                let len = 10f64.powf(s.range(-3.0, if k % 7 == 0 { 4.0 } else { 2.2 }));
                let ang = s.range(0.0, 6.3);
                let b = P2::new(a.x + len * ang.cos(), a.y + len * ang.sin());
                assert_eq!(g.point_in_polygon(a, &pts), point_in_polygon(a, &pts));
                inside += usize::from(point_in_polygon(a, &pts));
                for depth in [1e-9, 1e-3] {
                    assert_eq!(
                        g.segment_enters(a, b, &pts, depth, &mut ts),
                        segment_enters_simple(a, b, &pts, depth, &mut ts2),
                        "{a:?} {b:?} {depth}"
                    );
                }
                for need in [1e-6, 0.5, 3.0] {
                    assert_eq!(
                        g.segment_nearer_than(a, b, &pts, need),
                        dist_segment_polygon(a, b, &pts) < need,
                        "{a:?} {b:?} {need}"
                    );
                    assert_eq!(
                        g.segment_within(a, b, &pts, need),
                        dist_segment_polygon(a, b, &pts) <= need,
                        "{a:?} {b:?} {need}"
                    );
                }
            }
            assert!(inside > 500, "{inside}");
        }
    }
}
