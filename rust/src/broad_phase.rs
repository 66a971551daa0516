//! The broad phase: which obstacles a query may touch, before the exact tests of
//! [`crate::geometry`] decide. Twin: `gapath_rs.reference.environment` (which loops over every
//! obstacle's padded box: the same candidates, so the same answers, only slower).
//!
//! What runs: below `GRID_MIN_OBSTACLES` obstacles, a plain loop over the padded boxes. From there a
//! uniform grid answers segment queries (walked from the segment's start, so the first blocking
//! obstacle of a long segment is met after a few cells) and box-overlap queries (the blobs: every
//! box meeting a box shares a cell with it); a parry `Bvh`, built on first use, answers the
//! segments that leave the grid. The parry shapes at the end serve the clearance's distance
//! queries.

use std::sync::OnceLock;

use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::math::{Pose2, Vector};
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy};
use parry2d_f64::shape::{Ball, ConvexPolygon, Cuboid, SharedShape};

use crate::geometry::{Shape, P2};

/// Below this many obstacles a plain loop over bounding boxes beats the grid and the tree.
pub const GRID_MIN_OBSTACLES: usize = 16;

/// The obstacles' boxes, padded by robot radius + tolerance (so the broad phase never drops a
/// blocking obstacle), with the grid and the tree built over them once.
pub struct BroadPhase {
    /// Each obstacle's bounding box (lo, hi).
    pub boxes: Vec<(P2, P2)>,
    /// The boxes padded by `pad`.
    pub fat: Vec<(P2, P2)>,
    /// The obstacles the queries report, ascending: all but exact duplicates of an earlier one
    /// (a duplicate blocks exactly what its original does). The grid and the tree hold these.
    pub ids: Vec<usize>,
    /// The tree over the `ids`' padded boxes, built on first use (only segments with an end
    /// outside the grid need it), when there is a grid.
    bvh: OnceLock<Bvh>,
    pub(crate) grid: Option<Grid>,
}

impl BroadPhase {
    /// Builds the broad phase over `shapes` inside `bounds`, boxes padded by `pad` (workspace units);
    /// queries report only the obstacles of `ids` (ascending).
    pub fn new(shapes: &[Shape], bounds: [f64; 4], pad: f64, ids: Vec<usize>) -> BroadPhase {
        let boxes: Vec<(P2, P2)> = shapes.iter().map(|s| s.aabb()).collect();
        let fat: Vec<(P2, P2)> = boxes
            .iter()
            .map(|(lo, hi)| {
                (
                    P2::new(lo.x - pad, lo.y - pad),
                    P2::new(hi.x + pad, hi.y + pad),
                )
            })
            .collect();
        let big = ids.len() >= GRID_MIN_OBSTACLES;
        let grid = big.then(|| {
            let active: Vec<(P2, P2)> = ids.iter().map(|&k| fat[k]).collect();
            Grid::new(&active, bounds)
        });
        BroadPhase {
            boxes,
            fat,
            ids,
            bvh: OnceLock::new(),
            grid,
        }
    }

    /// The tree over the padded boxes of `ids` (leaf i: `ids[i]`), when there is a grid.
    pub(crate) fn bvh(&self) -> Option<&Bvh> {
        self.grid.as_ref()?;
        Some(self.bvh.get_or_init(|| {
            let leaves: Vec<Aabb> = self
                .ids
                .iter()
                .map(|&k| {
                    let (lo, hi) = self.fat[k];
                    Aabb::new(Vector::new(lo.x, lo.y), Vector::new(hi.x, hi.y))
                })
                .collect();
            Bvh::from_leaves(BvhBuildStrategy::default(), &leaves)
        }))
    }

    /// `segment_hits_box` against obstacle k's padded box.
    #[inline]
    pub fn may_touch(&self, k: usize, a: P2, b: P2) -> bool {
        let (lo, hi) = self.fat[k];
        segment_hits_box(a, b, lo, hi)
    }

    /// Calls `f` with every obstacle whose padded box may lie within `reach` of p (some more than
    /// once, on the grid): the grid cells around p when there is a grid, else every obstacle.
    pub fn for_each_near(&self, p: P2, reach: f64, f: impl FnMut(usize)) {
        self.for_each_in_box(
            P2::new(p.x - reach, p.y - reach),
            P2::new(p.x + reach, p.y + reach),
            f,
        )
    }

    /// Calls `f` with every obstacle whose padded box may meet the box [lo, hi] (some more than
    /// once, on the grid): the grid cells it covers when there is a grid, else every obstacle.
    pub fn for_each_in_box(&self, lo: P2, hi: P2, mut f: impl FnMut(usize)) {
        match &self.grid {
            Some(g) => {
                let (cx0, cx1) = g.cells_between(lo.x, hi.x, g.x0, g.nx);
                let (cy0, cy1) = g.cells_between(lo.y, hi.y, g.y0, g.ny);
                for cy in cy0..=cy1 {
                    for cx in cx0..=cx1 {
                        for &i in g.cell_items(cx, cy) {
                            f(self.ids[i as usize]);
                        }
                    }
                }
            }
            None => self.ids.iter().copied().for_each(f),
        }
    }

    /// A lower bound of the distance between anything in the box [lo, hi] and obstacle k: the gap
    /// between that box and the obstacle's (unpadded) bounding box (0 when they meet).
    #[inline]
    pub fn box_gap(&self, k: usize, lo: P2, hi: P2) -> f64 {
        let (blo, bhi) = self.boxes[k];
        let dx = (blo.x - hi.x).max(lo.x - bhi.x).max(0.0);
        let dy = (blo.y - hi.y).max(lo.y - bhi.y).max(0.0);
        (dx * dx + dy * dy).sqrt()
    }

    /// Squared distance from p to obstacle k's (unpadded) bounding box.
    #[inline]
    pub fn box_dist2(&self, k: usize, p: P2) -> f64 {
        dist2_point_box(p, self.boxes[k].0, self.boxes[k].1)
    }

    /// The first `limit` (ascending) of the obstacles whose inflated boxes overlap obstacle k's (k
    /// itself included). A breadth-first blob of at most `limit` members needs no more of any ring,
    /// and keeping only those bounds the rings' memory (20 000 copies of one rectangle overlap
    /// pairwise).
    pub fn overlapping(&self, k: usize, limit: usize) -> Vec<usize> {
        let (lo, hi) = self.fat[k];
        let meets = |j: usize| {
            let (l, h) = self.fat[j];
            lo.x <= h.x && l.x <= hi.x && lo.y <= h.y && l.y <= hi.y
        };
        // The grid's cells over k's box hold every box that meets it (some more than once); where
        // they hold more entries than there are obstacles (boxes overlapping far and wide), one
        // pass over the obstacles is cheaper and keeps `out` at most n long.
        let mut out: Vec<usize> = Vec::new();
        match &self.grid {
            Some(g) if g.entries_in_box(lo, hi) <= self.ids.len() => {
                self.for_each_in_box(lo, hi, |j| out.push(j));
                out.sort_unstable();
                out.dedup();
            }
            _ => out.extend_from_slice(&self.ids),
        }
        out.retain(|&j| meets(j));
        if out.len() > limit {
            out.select_nth_unstable(limit);
            out.truncate(limit);
        }
        out.sort_unstable();
        out.shrink_to_fit(); // kept per obstacle: no slack
        out
    }

    /// Calls `f` with each obstacle whose inflated box meets segment a→b; stops when `f` returns true.
    #[inline]
    pub fn any_candidate(&self, a: P2, b: P2, mut f: impl FnMut(usize) -> bool) -> bool {
        let ray = SegmentRay::new(a, b);
        if let Some(grid) = &self.grid {
            let (fat, ids) = (&self.fat, &self.ids);
            let hit = grid.walk(a, b, |i| {
                let k = ids[i as usize];
                let (lo, hi) = fat[k];
                ray.hits(lo, hi) && f(k)
            });
            if let Some(h) = hit {
                return h;
            }
        }
        match self.bvh() {
            Some(bvh) => {
                let check = |node: &parry2d_f64::partitioning::BvhNode| {
                    let (lo, hi) = (node.mins(), node.maxs());
                    ray.hits(P2::new(lo.x, lo.y), P2::new(hi.x, hi.y))
                };
                for i in bvh.leaves(check) {
                    if f(self.ids[i as usize]) {
                        return true;
                    }
                }
                false
            }
            None => {
                for &k in &self.ids {
                    let (lo, hi) = self.fat[k];
                    if ray.hits(lo, hi) && f(k) {
                        return true;
                    }
                }
                false
            }
        }
    }
}

/// A segment prepared for many box tests: its start and the inverse of its direction, computed once.
#[derive(Clone, Copy)]
struct SegmentRay {
    a: P2,
    b: P2,
    inv: P2,
}

impl SegmentRay {
    #[inline]
    fn new(a: P2, b: P2) -> Self {
        SegmentRay {
            a,
            b,
            inv: P2::new(1.0 / (b.x - a.x), 1.0 / (b.y - a.y)),
        }
    }

    /// Slab test: does the segment meet the box [lo, hi]? (A conservative broad phase: boxes are padded.)
    #[inline]
    fn hits(&self, lo: P2, hi: P2) -> bool {
        let mut t0 = 0.0_f64;
        let mut t1 = 1.0_f64;
        for (s, e, inv, l, h) in [
            (self.a.x, self.b.x, self.inv.x, lo.x, hi.x),
            (self.a.y, self.b.y, self.inv.y, lo.y, hi.y),
        ] {
            if inv.is_infinite() {
                if s < l || s > h {
                    return false;
                }
            } else {
                if s.max(e) < l || s.min(e) > h {
                    return false;
                }
                let ta = (l - s) * inv;
                let tb = (h - s) * inv;
                t0 = t0.max(ta.min(tb));
                t1 = t1.min(ta.max(tb));
                if t0 > t1 {
                    return false;
                }
            }
        }
        true
    }
}

#[inline]
fn segment_hits_box(a: P2, b: P2, lo: P2, hi: P2) -> bool {
    SegmentRay::new(a, b).hits(lo, hi)
}

/// A uniform grid over the obstacles' padded boxes, each cell listing (CSR) the obstacles whose box
/// overlaps it. A segment query walks its cells from start to end (Amanatides–Woo), so the first
/// blocking obstacle of a long segment is met after a few cells, where a depth-first walk of the BVH
/// explores every subtree whose box the segment crosses.
/// The roadmap's corners in the cells of a uniform grid, walked ring by ring around a point: the
/// global search inserts the start's edges a ring at a time, only as far as they could matter.
pub struct CornerGrid(Grid, Columns);

/// A grid's items column by column (CSR, cells bottom to top in each column): a column's run of
/// cells is one slice, as a row's is in the grid itself.
struct Columns {
    ny: usize,
    starts: Vec<u32>,
    items: Vec<u32>,
}

impl Columns {
    /// The items of cells y0..=y1 of column gx.
    #[inline]
    fn run(&self, gx: usize, y0: usize, y1: usize) -> &[u32] {
        let base = gx * self.ny;
        let (s, e) = (self.starts[base + y0], self.starts[base + y1 + 1]);
        &self.items[s as usize..e as usize]
    }
}

impl CornerGrid {
    /// A grid of about one corner per cell over `bounds` (and the points).
    pub fn new(points: &[P2], bounds: [f64; 4]) -> CornerGrid {
        let boxes: Vec<(P2, P2)> = points.iter().map(|&p| (p, p)).collect();
        let g = Grid::new(&boxes, bounds);
        let mut columns = Columns {
            ny: g.ny,
            starts: Vec::with_capacity(g.nx * g.ny + 1),
            items: Vec::with_capacity(g.items.len()),
        };
        columns.starts.push(0);
        for cx in 0..g.nx {
            for cy in 0..g.ny {
                columns.items.extend_from_slice(g.cell_items(cx, cy));
                columns.starts.push(columns.items.len() as u32);
            }
        }
        CornerGrid(g, columns)
    }

    /// Every point of ring `k` (the cells at Chebyshev distance k from p's cell) is at least this
    /// far from p.
    #[inline]
    pub fn ring_distance(&self, k: usize) -> f64 {
        k.saturating_sub(1) as f64 * self.0.cell
    }

    /// Appends the corners of ring `k` around p to `out`; false once the ring lies wholly outside
    /// the grid (so do all later ones).
    pub fn ring(&self, p: P2, k: usize, out: &mut Vec<u32>) -> bool {
        let g = &self.0;
        let ((cx, cy), k) = (self.centre(p), k as isize);
        let (nx, ny) = (g.nx as isize, g.ny as isize);
        // The cells of one row from x0 to x1 (clipped to the grid).
        let mut row = |gy: isize, x0: isize, x1: isize| {
            let (x0, x1) = (x0.max(0), x1.min(nx - 1));
            if gy < 0 || gy >= ny || x0 > x1 {
                return false;
            }
            out.extend_from_slice(g.row_run(gy as usize, x0 as usize, x1 as usize));
            true
        };
        let mut any = false;
        for gy in cy - k..=cy + k {
            if gy == cy - k || gy == cy + k {
                any |= row(gy, cx - k, cx + k);
            } else {
                // Inner rows of the ring: only its two end cells.
                any |= row(gy, cx - k, cx - k);
                if k > 0 {
                    any |= row(gy, cx + k, cx + k);
                }
            }
        }
        any
    }
}

/// A side of a ring of cells (0 top, 1 bottom, 2 right, 3 left), its row or column index, and the
/// span of cells along it.
type SideSpan = (u8, isize, isize, isize);

thread_local! {
    /// `CornerGrid::ring_within`'s spans (a pooled vector: no allocation per ring).
    static SPANS: std::cell::RefCell<Vec<SideSpan>> = const { std::cell::RefCell::new(Vec::new()) };
}

impl CornerGrid {
    /// `ring`, restricted to the cells that directions in `open` (ascending ranges of
    /// pseudo-angle in [0, 4], `shadow::pseudo_angle`) pass through from p: the corners of the
    /// other cells lie in directions closed already. The same return value.
    pub fn ring_within(&self, p: P2, k: usize, open: &[(f64, f64)], out: &mut Vec<u32>) -> bool {
        let g = &self.0;
        let ((cx, cy), k) = (self.centre(p), k as isize);
        let (nx, ny) = (g.nx as isize, g.ny as isize);
        if cx - k < 0 && cx + k >= nx && cy - k < 0 && cy + k >= ny {
            return false;
        }
        if k < 2 || open.len() > 2 * k as usize {
            return self.ring(p, k as usize, out);
        }
        SPANS.with_borrow_mut(|spans| self.spans_within(p, (cx, cy), k, open, spans, out));
        true
    }

    /// The cell of p, clamped to the grid (the centre of its rings).
    #[inline]
    fn centre(&self, p: P2) -> (isize, isize) {
        let g = &self.0;
        let (cx, _) = g.cells_between(p.x, p.x, g.x0, g.nx);
        let (cy, _) = g.cells_between(p.y, p.y, g.y0, g.ny);
        (cx as isize, cy as isize)
    }

    /// `ring_within`'s work for ring k around p (in cell `centre`), with sides in the grid.
    fn spans_within(
        &self,
        p: P2,
        (cx, cy): (isize, isize),
        k: isize,
        open: &[(f64, f64)],
        spans: &mut Vec<SideSpan>,
        out: &mut Vec<u32>,
    ) {
        let g = &self.0;
        let (nx, ny) = (g.nx as isize, g.ny as isize);
        // The strip of cells at index i along an axis (origin o), relative to p's coordinate q; the
        // grid's last cell reaches on (points past the grid's end are clamped into it).
        let strip = |i: isize, o: f64, q: f64, n: isize| {
            let lo = o + i as f64 * g.cell - q;
            let hi = if i == n - 1 {
                f64::INFINITY
            } else {
                lo + g.cell
            };
            (lo, hi)
        };
        // The cells along an axis where rays of slopes r0, r1 (along over across) cross the strip
        // a0..a1 across it (relative to p, whose coordinate along is q), widened by one against
        // rounding (`as` truncates: below the grid's origin it only widens more).
        let cells = |a0: f64, a1: f64, r0: f64, r1: f64, o: f64, q: f64| {
            let t = [a0 * r0, a0 * r1, a1 * r0, a1 * r1]; // NaN (∞·0) is skipped by min and max
            let lo = t.iter().fold(f64::INFINITY, |m, &v| m.min(v));
            let hi = t.iter().fold(f64::NEG_INFINITY, |m, &v| m.max(v));
            let first = ((q + lo - o) * g.inv_cell).clamp(-1e9, 1e9) as isize - 1;
            let last = ((q + hi - o) * g.inv_cell).clamp(-1e9, 1e9) as isize + 1;
            (first, last)
        };
        // A ray's slope along a side over across it, toward the side (`toward` ±1, the sign
        // of the strip's offset): a ray along the side (across 0) meets it at infinity on its
        // own side along, whichever way the strip lies.
        let slope = |along: f64, across: f64, toward: f64| {
            if across != 0.0 {
                along / across
            } else {
                along.signum() * toward * f64::INFINITY
            }
        };
        spans.clear();
        for &(lo, hi) in open {
            // A piece per quadrant: its rays leave the ring through two known sides.
            let mut a = lo;
            while a < hi {
                let q = (a as usize).min(3);
                let b = hi.min((q + 1) as f64);
                let (u, v) = (crate::shadow::direction(a), crate::shadow::direction(b));
                // Top (0) or bottom (1): the row's y strip; right (2) or left (3): the column's.
                let (row, gy, up) = if q < 2 {
                    (0, cy + k, 1.0)
                } else {
                    (1, cy - k, -1.0)
                };
                let (col, gx, right) = if q == 0 || q == 3 {
                    (2, cx + k, 1.0)
                } else {
                    (3, cx - k, -1.0)
                };
                if (0..ny).contains(&gy) {
                    let (y0, y1) = strip(gy, g.y0, p.y, ny);
                    let (ru, rv) = (slope(u.0, u.1, up), slope(v.0, v.1, up));
                    let (f, l) = cells(y0, y1, ru, rv, g.x0, p.x);
                    spans.push((row, gy, f.max(cx - k), l.min(cx + k)));
                }
                if (0..nx).contains(&gx) {
                    let (x0, x1) = strip(gx, g.x0, p.x, nx);
                    let (ru, rv) = (slope(u.1, u.0, right), slope(v.1, v.0, right));
                    let (f, l) = cells(x0, x1, ru, rv, g.y0, p.y);
                    spans.push((col, gx, f.max(cy - k + 1), l.min(cy + k - 1)));
                }
                a = b;
            }
        }
        spans.sort_unstable_by_key(|&(side, _, first, _)| (side, first));
        let mut next = 0;
        while next < spans.len() {
            let (side, at, first, mut last) = spans[next];
            next += 1;
            while next < spans.len() && spans[next].0 == side && spans[next].2 <= last + 1 {
                last = last.max(spans[next].3);
                next += 1;
            }
            let (first, last) = (first.max(0), last.min(if side < 2 { nx } else { ny } - 1));
            if first <= last {
                let (at, first, last) = (at as usize, first as usize, last as usize);
                out.extend_from_slice(if side < 2 {
                    g.row_run(at, first, last)
                } else {
                    self.1.run(at, first, last)
                });
            }
        }
    }
}

/// Grid entries allowed per box (and in all, at least [`GRID_ENTRIES_MIN`]) before the cells are
/// made coarser.
pub const GRID_ENTRIES_PER_BOX: usize = 64;
pub const GRID_ENTRIES_MIN: usize = 1 << 20;

/// The cells [first, last] of one grid axis (origin `o`, `n` cells of 1/`inv`) that [lo, hi]
/// overlaps: `as` floors and clamps at 0, as in `Grid::cells_between`.
#[inline]
fn grid_span(lo: f64, hi: f64, o: f64, n: usize, inv: f64) -> (usize, usize) {
    let a = (((lo - o) * inv) as usize).min(n - 1);
    let b = (((hi - o) * inv) as usize).min(n - 1);
    (a, b)
}

pub(crate) struct Grid {
    x0: f64,
    y0: f64,
    inv_cell: f64,
    #[cfg_attr(not(test), allow(dead_code))]
    pub(crate) cell: f64,
    nx: usize,
    ny: usize,
    starts: Vec<u32>,
    items: Vec<u32>,
}

impl Grid {
    fn new(boxes: &[(P2, P2)], bounds: [f64; 4]) -> Grid {
        let (mut x0, mut y0, mut x1, mut y1) = (bounds[0], bounds[1], bounds[2], bounds[3]);
        for (lo, hi) in boxes {
            x0 = x0.min(lo.x);
            y0 = y0.min(lo.y);
            x1 = x1.max(hi.x);
            y1 = y1.max(hi.y);
        }
        // About one cell per obstacle, at most 1024 per side; cells twice as wide while the
        // entries would exceed GRID_ENTRIES_PER_BOX a box (boxes overlapping far and wide: 2 500
        // that cover most of the map would otherwise fill a million cells each).
        let mut cell = (((x1 - x0) * (y1 - y0)) / boxes.len().max(1) as f64)
            .sqrt()
            .max((x1 - x0).max(y1 - y0) / 1024.0);
        let budget = GRID_ENTRIES_PER_BOX * boxes.len() + GRID_ENTRIES_MIN;
        let (nx, ny, inv) = loop {
            let nx = (((x1 - x0) / cell).ceil() as usize).clamp(1, 1024);
            let ny = (((y1 - y0) / cell).ceil() as usize).clamp(1, 1024);
            let inv = 1.0 / cell;
            let entries: usize = boxes
                .iter()
                .map(|(lo, hi)| {
                    let (ax, bx) = grid_span(lo.x, hi.x, x0, nx, inv);
                    let (ay, by) = grid_span(lo.y, hi.y, y0, ny, inv);
                    (bx - ax + 1) * (by - ay + 1)
                })
                .sum();
            if entries <= budget || nx * ny == 1 {
                break (nx, ny, inv);
            }
            cell *= 2.0;
        };
        let span = |lo: f64, hi: f64, o: f64, n: usize| grid_span(lo, hi, o, n, inv);
        let mut counts = vec![0u32; nx * ny + 1];
        for (lo, hi) in boxes {
            let (ax, bx) = span(lo.x, hi.x, x0, nx);
            let (ay, by) = span(lo.y, hi.y, y0, ny);
            for cy in ay..=by {
                for cx in ax..=bx {
                    counts[cy * nx + cx + 1] += 1;
                }
            }
        }
        for i in 1..counts.len() {
            counts[i] += counts[i - 1];
        }
        let mut fill = counts.clone();
        let mut items = vec![0u32; *counts.last().unwrap() as usize];
        for (k, (lo, hi)) in boxes.iter().enumerate() {
            let (ax, bx) = span(lo.x, hi.x, x0, nx);
            let (ay, by) = span(lo.y, hi.y, y0, ny);
            for cy in ay..=by {
                for cx in ax..=bx {
                    let c = cy * nx + cx;
                    items[fill[c] as usize] = k as u32;
                    fill[c] += 1;
                }
            }
        }
        Grid {
            x0,
            y0,
            inv_cell: inv,
            cell,
            nx,
            ny,
            starts: counts,
            items,
        }
    }

    /// The cells [first, last] of one axis (origin `o`, `n` cells) that [lo, hi] overlaps, clamped
    /// to the grid.
    #[inline]
    fn cells_between(&self, lo: f64, hi: f64, o: f64, n: usize) -> (usize, usize) {
        // `as` truncates and takes negatives and NaN to 0: floor-then-clamp, without a libm call.
        let a = (((lo - o) * self.inv_cell) as usize).min(n - 1);
        let b = (((hi - o) * self.inv_cell) as usize).min(n - 1);
        (a, b)
    }

    /// The items of cells x0..=x1 of row gy (contiguous in `items`).
    #[inline]
    fn row_run(&self, gy: usize, x0: usize, x1: usize) -> &[u32] {
        let base = gy * self.nx;
        let (s, e) = (self.starts[base + x0], self.starts[base + x1 + 1]);
        &self.items[s as usize..e as usize]
    }

    /// How many entries the cells over the box [lo, hi] hold (an obstacle once per cell).
    fn entries_in_box(&self, lo: P2, hi: P2) -> usize {
        let (cx0, cx1) = self.cells_between(lo.x, hi.x, self.x0, self.nx);
        let (cy0, cy1) = self.cells_between(lo.y, hi.y, self.y0, self.ny);
        (cy0..=cy1).map(|cy| self.row_run(cy, cx0, cx1).len()).sum()
    }

    #[inline]
    fn cell_items(&self, cx: usize, cy: usize) -> &[u32] {
        self.row_run(cy, cx, cx)
    }

    /// One axis of the cell walk from grid coordinate `f` moving by `d` (in cells) out of cell `c`: the
    /// step direction, the parameter span of one cell, and the parameter of the first cell boundary.
    #[inline]
    fn axis(f: f64, d: f64, c: usize) -> (isize, f64, f64) {
        if d > 0.0 {
            (1, 1.0 / d, ((c + 1) as f64 - f) / d)
        } else if d < 0.0 {
            (-1, -1.0 / d, (f - c as f64) / -d)
        } else {
            (-1, f64::INFINITY, f64::INFINITY)
        }
    }

    /// Calls `visit` with the obstacles of every cell segment a→b passes, from a to b (an obstacle
    /// may come more than once); stops when it returns true. None when a or b lies off the grid.
    fn walk(&self, a: P2, b: P2, mut visit: impl FnMut(u32) -> bool) -> Option<bool> {
        let fx = (a.x - self.x0) * self.inv_cell;
        let fy = (a.y - self.y0) * self.inv_cell;
        let gx = (b.x - self.x0) * self.inv_cell;
        let gy = (b.y - self.y0) * self.inv_cell;
        let (nxf, nyf) = (self.nx as f64, self.ny as f64);
        if !(fx >= 0.0
            && fy >= 0.0
            && gx >= 0.0
            && gy >= 0.0
            && fx <= nxf
            && fy <= nyf
            && gx <= nxf
            && gy <= nyf)
        {
            return None;
        }
        let clampc = |v: f64, n: usize| (v as usize).min(n - 1);
        let (mut cx, mut cy) = (clampc(fx, self.nx), clampc(fy, self.ny));
        let (ex, ey) = (clampc(gx, self.nx), clampc(gy, self.ny));
        let (step_x, t_delta_x, mut t_max_x) = Self::axis(fx, gx - fx, cx);
        let (step_y, t_delta_y, mut t_max_y) = Self::axis(fy, gy - fy, cy);
        for _ in 0..(self.nx + self.ny + 2) {
            if self.cell_items(cx, cy).iter().any(|&k| visit(k)) {
                return Some(true);
            }
            if (cx, cy) == (ex, ey) {
                return Some(false);
            }
            if t_max_x == t_max_y {
                // Through a cell corner exactly: visit both side cells too (the walk stays conservative).
                let sx = cx as isize + step_x;
                let sy = cy as isize + step_y;
                if sx >= 0
                    && (sx as usize) < self.nx
                    && self.cell_items(sx as usize, cy).iter().any(|&k| visit(k))
                {
                    return Some(true);
                }
                if sy >= 0
                    && (sy as usize) < self.ny
                    && self.cell_items(cx, sy as usize).iter().any(|&k| visit(k))
                {
                    return Some(true);
                }
            }
            if t_max_x < t_max_y {
                let n = cx as isize + step_x;
                if n < 0 || n as usize >= self.nx {
                    return Some(false);
                }
                cx = n as usize;
                t_max_x += t_delta_x;
            } else {
                let n = cy as isize + step_y;
                if n < 0 || n as usize >= self.ny {
                    return Some(false);
                }
                cy = n as usize;
                t_max_y += t_delta_y;
            }
        }
        Some(false)
    }
}

/// Squared distance from p to the box [lo, hi].
#[inline]
pub fn dist2_point_box(p: P2, lo: P2, hi: P2) -> f64 {
    let dx = (lo.x - p.x).max(0.0).max(p.x - hi.x);
    let dy = (lo.y - p.y).max(0.0).max(p.y - hi.y);
    dx * dx + dy * dy
}

/// The parry shape of an obstacle, placed by its pose; simple polygons have no convex parry shape.
pub fn to_parry(shape: &Shape) -> Option<(Pose2, SharedShape)> {
    match shape {
        Shape::Rect { min, max } => {
            let half = Vector::new(0.5 * (max.x - min.x), 0.5 * (max.y - min.y));
            let pose = Pose2::translation(0.5 * (min.x + max.x), 0.5 * (min.y + max.y));
            Some((pose, SharedShape::new(Cuboid::new(half))))
        }
        Shape::Circle { center, radius } => Some((
            Pose2::translation(center.x, center.y),
            SharedShape::new(Ball::new(*radius)),
        )),
        Shape::Convex { pts, .. } => {
            let v: Vec<Vector> = pts.iter().map(|p| Vector::new(p.x, p.y)).collect();
            ConvexPolygon::from_convex_polyline_unmodified(v)
                .map(|c| (Pose2::IDENTITY, SharedShape::new(c)))
        }
        Shape::Simple { .. } => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Stream;
    use crate::shadow::pseudo_angle;

    #[test]
    fn a_ring_within_open_directions_holds_its_corners_in_them() {
        let mut st = Stream::new(9, 0, 0, 0);
        for case in 0..40 {
            // Clustered or spread points, some on cell lines, in a square or a strip.
            let (w, h) = if case % 2 == 0 {
                (100.0, 100.0)
            } else {
                (300.0, 40.0)
            };
            let n = 200 + 50 * (case % 5);
            let points: Vec<P2> = (0..n)
                .map(|i| {
                    let (x, y) = (st.range(0.0, w), st.range(0.0, h));
                    if i % 7 == 0 {
                        P2::new(x.round(), y.round())
                    } else {
                        P2::new(x, y)
                    }
                })
                .collect();
            let grid = CornerGrid::new(&points, [0.0, 0.0, w, h]);
            let (mut all, mut some) = (Vec::new(), Vec::new());
            for _ in 0..20 {
                let p = P2::new(st.range(0.0, w), st.range(0.0, h));
                // Open ranges: a few random gaps, or all directions.
                let mut cuts: Vec<f64> = (0..2 * (st.range(0.0, 4.0) as usize))
                    .map(|_| st.range(0.0, 4.0))
                    .collect();
                cuts.sort_by(f64::total_cmp);
                let open: Vec<(f64, f64)> = if cuts.is_empty() {
                    vec![(0.0, 4.0)]
                } else {
                    cuts.chunks(2).map(|c| (c[0], c[1])).collect()
                };
                for k in 0..40 {
                    all.clear();
                    some.clear();
                    let any = grid.ring(p, k, &mut all);
                    assert_eq!(grid.ring_within(p, k, &open, &mut some), any);
                    let mut sorted = some.clone();
                    sorted.sort_unstable();
                    sorted.dedup();
                    assert_eq!(sorted.len(), some.len(), "case {case}: a corner twice");
                    assert!(
                        some.iter().all(|j| all.contains(j)),
                        "case {case}: not in the ring"
                    );
                    for &j in &all {
                        let q = points[j as usize];
                        let t = pseudo_angle(q.x - p.x, q.y - p.y);
                        if q != p && open.iter().any(|&(lo, hi)| lo <= t && t <= hi) {
                            assert!(some.contains(&j), "case {case}, ring {k}: {q:?} from {p:?}");
                        }
                    }
                }
            }
        }
    }
}
