//! Any-angle shortest paths of a point on an occupancy grid, by the rules of the GPPC any-angle
//! track, exact at lattice points.
//!
//! Twin: none. A speed-up judged by plain computations in this module's tests (every pair of
//! points tested by [`Grid::segment_free`], Dijkstra over the full visibility graph) and, in
//! `tests/`, by an independent judge of the GPPC rules in exact rational arithmetic and by the
//! maps' published optimal lengths.
//!
//! The plane: cell (x, y) is the square [x, x+1] × [y, y+1]; outside the grid counts as blocked.
//! A segment is free when it passes through no blocked cell's interior, along no edge whose two
//! cells are blocked, and through no *double corner* (a lattice point whose two blocked cells touch
//! only diagonally) except at its ends. A query point on a double corner leaves and is reached
//! through the quadrant of its own cell (x, y) only; one whose own cell is blocked is refused.
//!
//! Shortest paths turn only at convex corners (lattice points with one blocked cell of four), so
//! they are the graph's vertices; its edges are the taut ones (the line through both ends misses
//! both ends' blocked cells: the sparse visibility graph of Oh & Leong, 2017). A corner's edges
//! are found on first use by a visibility scan and kept ([`Grid::prepare`] finds all at once);
//! the scan carries, row by row, the wedges of rays from the point that are still free, their
//! bounds being rays through lattice points, so every decision is exact for lattice points
//! (products of integers below 2^26 in f64).

use std::cmp::Ordering;
use std::sync::{Mutex, OnceLock};

/// A point of the plane, cell units.
pub type Pt = (f64, f64);

/// The largest side a grid may have, cells (keeps every product exact in f64).
pub const MAX_SIDE: usize = 1 << 20;

/// Widening of the float ranges that only pick candidates (exact tests decide).
const PICK_EPS: f64 = 1e-7;

#[derive(Clone, Copy, Debug)]
pub(crate) struct Corner {
    pub(crate) x: i32,
    pub(crate) y: i32,
    // The blocked cell lies towards (qx, qy) from the corner.
    pub(crate) qx: i8,
    pub(crate) qy: i8,
}

/// A slope dx/dy of a ray going away from the scan's point (den > 0).
#[derive(Clone, Copy, Debug)]
struct Slope {
    num: f64,
    den: f64,
}

impl Slope {
    fn le(self, o: Slope) -> bool {
        self.num * o.den <= o.num * self.den
    }
    fn max(self, o: Slope) -> Slope {
        if self.le(o) {
            o
        } else {
            self
        }
    }
    fn min(self, o: Slope) -> Slope {
        if self.le(o) {
            self
        } else {
            o
        }
    }
    fn at(self, dy: f64) -> f64 {
        self.num * dy / self.den
    }
    fn same(self, o: Slope) -> bool {
        self.num * o.den == o.num * self.den
    }
}

/// The wedge of rays between two slopes, inclusive.
#[derive(Clone, Copy, Debug)]
struct Wedge {
    left: Slope,
    right: Slope,
}

/// The points q with |q - s| + |q - g| <= bound: no path shorter than the bound leaves it. A ray
/// from s leaves it once, so a wedge whose span on a line lies outside has nothing inside beyond.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Ellipse {
    // The bound it was made for: a point q is inside when |q - s| + |q - g| <= bound.
    pub(crate) bound: f64,
    c: Pt,
    u: Pt,
    a2: f64,
    b2: f64,
}

impl Ellipse {
    pub(crate) fn new(s: Pt, g: Pt, bound: f64) -> Ellipse {
        let d = dist(s, g);
        // Widened a little: rounding must not cut off a point on the boundary.
        let a = 0.5 * bound * (1.0 + 1e-9) + 1e-9;
        let f = 0.5 * d;
        let u = if d > 0.0 {
            ((g.0 - s.0) / d, (g.1 - s.1) / d)
        } else {
            (1.0, 0.0)
        };
        Ellipse {
            bound,
            c: (0.5 * (s.0 + g.0), 0.5 * (s.1 + g.1)),
            u,
            a2: a * a,
            b2: (a * a - f * f).max(1e-12),
        }
    }

    /// The x range of the ellipse on the line of height y, if it meets it.
    fn span(&self, y: f64) -> Option<(f64, f64)> {
        let (ux, uy) = self.u;
        let dy = y - self.c.1;
        let qa = ux * ux / self.a2 + uy * uy / self.b2;
        let qb = 2.0 * dy * ux * uy * (1.0 / self.a2 - 1.0 / self.b2);
        let qc = dy * dy * (uy * uy / self.a2 + ux * ux / self.b2) - 1.0;
        let disc = qb * qb - 4.0 * qa * qc;
        if disc < 0.0 {
            return None;
        }
        let r = disc.sqrt();
        let (x0, x1) = ((-qb - r) / (2.0 * qa), (-qb + r) / (2.0 * qa));
        Some((self.c.0 + x0 - PICK_EPS, self.c.0 + x1 + PICK_EPS))
    }
}

/// A grid prepared for queries: its free runs, its convex corners and (as found) their edges.
pub struct Grid {
    w: i32,
    h: i32,
    // (w + 2) × (h + 2), a blocked border around the map.
    blocked: Vec<bool>,
    // Free runs [a, b) of each row: runs[row_runs[y]..row_runs[y + 1]].
    row_runs: Vec<u32>,
    runs: Vec<(i32, i32)>,
    // Per run, how many following rows (towards y + 1, then towards y - 1) have the same run.
    repeats: [Vec<u32>; 2],
    // Corners of each lattice line y (0..=h) sorted by x: corners[line_start[y]..line_start[y + 1]].
    line_start: Vec<u32>,
    pub(crate) corners: Vec<Corner>,
    pub(crate) edges: Vec<OnceLock<Edges>>,
    pub(crate) scratch: Mutex<Vec<Scratch>>,
    // A small grid's corner table, once prepared (`grid_table`).
    pub(crate) table: OnceLock<Table>,
    // A larger grid's landmarks, once prepared (`grid_landmarks`).
    pub(crate) landmarks: OnceLock<Landmarks>,
}

/// The shortest distance between every two corners (row-major, n × n; infinite where out of
/// reach) and the corner after the first on the way (`next[s * n + g]`).
pub(crate) struct Table {
    pub(crate) n: usize,
    pub(crate) dist: Box<[f64]>,
    pub(crate) next: Box<[u32]>,
    // Whether a query tries the search within a thin ellipse first (most paths near straight).
    pub(crate) search_first: bool,
}

/// Landmarks of a grid: 8 distances of 4 bytes a corner, half a cache line.
pub(crate) const LANDMARKS: usize = 8;

/// Distances from a few corners to every corner, corner by corner (`grid_landmarks`).
pub(crate) struct Landmarks {
    pub(crate) dist: Box<[[f32; LANDMARKS]]>,
    // What rounding to f32 may cost a bound.
    pub(crate) slack: f64,
}

/// A corner's taut edges, sorted by direction counter-clockwise from its blocked cell's, so that
/// the edges a turn may leave by are a prefix or a suffix.
pub(crate) struct Edges {
    pub(crate) to: Box<[Edge]>,
}

/// An edge, 8 bytes: its far corner and its direction, in `grid_edges::diamond` units from the
/// blocked cell's, in [0, 4) (f32: it only picks candidates, exact tests decide). The far
/// corner's point is in the search's node for it, read anyway.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Edge {
    pub(crate) to: u32,
    pub(crate) turn: f32,
}

/// Why a grid cannot be built.
#[derive(Debug, Clone, PartialEq)]
pub enum GridError {
    /// Its size or cells are wrong.
    Invalid(String),
    /// It would not fit in this machine's memory.
    Memory(String),
}

impl std::fmt::Display for GridError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GridError::Invalid(m) | GridError::Memory(m) => f.write_str(m),
        }
    }
}

/// Bytes a corner takes in the grid (its edges' slot) and in one search's memory.
const CORNER_BYTES: u64 = 64;
const SCRATCH_BYTES: u64 = 32;

/// Why a query point is refused.
#[derive(Debug, Clone, PartialEq)]
pub enum PointError {
    NotFinite,
    OutOfBounds,
    Blocked,
    OffDoubleCorner,
}

/// Per-search memory, reused across queries (stamps instead of clearing).
pub(crate) struct Scratch {
    pub(crate) stamp: u32,
    pub(crate) nodes: Vec<Node>,
    pub(crate) visible: Vec<u32>,
    // The A*'s open list, kept between searches: (f's bits, id), least first (f ≥ 0 orders as
    // its bits do; ties to the lowest id).
    pub(crate) open: std::collections::BinaryHeap<std::cmp::Reverse<(u64, u32)>>,
    // When a search scans from the goal: see `grid_search::GOAL_WALK_PER_CORNER`.
    pub(crate) goal_walk_per_corner: f64,
    // Corners settled by the searches so far (what landmarks must save to be kept).
    pub(crate) settled: u64,
}

/// One corner's state in a search (`g` valid when `seen` is its stamp) and its point, 32 bytes:
/// relaxing an edge reads one cache line for its far corner.
#[derive(Clone, Copy, Default)]
pub(crate) struct Node {
    pub(crate) g: f64,
    pub(crate) seen: u32,
    pub(crate) closed: u32,
    pub(crate) parent: u32,
    // The goal is in sight of this corner, by a taut last segment's end (valid when the stamp).
    pub(crate) sees_goal: u32,
    pub(crate) x: i32,
    pub(crate) y: i32,
}

impl Node {
    pub(crate) fn point(&self) -> Pt {
        (self.x as f64, self.y as f64)
    }
}

impl Scratch {
    pub(crate) fn new(corners: &[Corner], goal_walk_per_corner: f64) -> Scratch {
        Scratch {
            stamp: 0,
            nodes: corners
                .iter()
                .map(|k| Node {
                    x: k.x,
                    y: k.y,
                    ..Node::default()
                })
                .collect(),
            visible: Vec::new(),
            open: Default::default(),
            goal_walk_per_corner,
            settled: 0,
        }
    }
    pub(crate) fn next(&mut self) -> u32 {
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            for node in &mut self.nodes {
                (node.seen, node.closed, node.sees_goal) = (0, 0, 0);
            }
            self.stamp = 1;
        }
        self.stamp
    }
}

pub(crate) fn cross(a: Pt, b: Pt) -> f64 {
    a.0 * b.1 - a.1 * b.0
}

pub(crate) fn dist(a: Pt, b: Pt) -> f64 {
    // Not hypot: a plain square root is several times faster and, on lattice points, exact up
    // to its one rounding (the squares sum exactly below 2^53).
    let (dx, dy) = (a.0 - b.0, a.1 - b.1);
    (dx * dx + dy * dy).sqrt()
}

/// May an end on a double corner (`restricted`) be left in direction `d`? Only into its cell.
pub(crate) fn quadrant_allows(restricted: bool, d: Pt) -> bool {
    !restricted || (d.0 >= 0.0 && d.1 >= 0.0)
}

fn is_int(v: f64) -> bool {
    v == v.floor()
}

impl Grid {
    /// A grid of `w` × `h` cells, `blocked[y * w + x]` true where cell (x, y) is blocked.
    pub fn new(w: usize, h: usize, blocked: &[bool]) -> Result<Grid, GridError> {
        if w == 0 || h == 0 || w > MAX_SIDE || h > MAX_SIDE {
            return Err(GridError::Invalid(format!(
                "the grid must have 1 to {MAX_SIDE} cells a side, got {w} x {h}"
            )));
        }
        if blocked.len() != w * h {
            return Err(GridError::Invalid(format!(
                "the grid has {} cells, not {w} x {h}",
                blocked.len()
            )));
        }
        let stride = w + 2;
        let memory = |bytes: u64| {
            crate::config::affordable(bytes)
                .map_err(|e| GridError::Memory(format!("a grid of {w} x {h} cells {e}")))
        };
        memory((stride * (h + 2)) as u64)?;
        let mut pad = vec![true; stride * (h + 2)];
        for y in 0..h {
            pad[(y + 1) * stride + 1..(y + 1) * stride + 1 + w]
                .copy_from_slice(&blocked[y * w..(y + 1) * w]);
        }
        let (wi, hi) = (w as i32, h as i32);
        let mut g = Grid {
            w: wi,
            h: hi,
            blocked: pad,
            row_runs: Vec::with_capacity(h + 1),
            runs: Vec::new(),
            repeats: [Vec::new(), Vec::new()],
            line_start: Vec::with_capacity(h + 2),
            corners: Vec::new(),
            edges: Vec::new(),
            scratch: Mutex::new(Vec::new()),
            table: OnceLock::new(),
            landmarks: OnceLock::new(),
        };
        for y in 0..hi {
            g.row_runs.push(g.runs.len() as u32);
            let mut x = 0;
            while x < wi {
                if g.cell(x, y) {
                    x += 1;
                    continue;
                }
                let a = x;
                while x < wi && !g.cell(x, y) {
                    x += 1;
                }
                g.runs.push((a, x));
            }
        }
        g.row_runs.push(g.runs.len() as u32);
        g.repeats = [g.count_repeats(1), g.count_repeats(-1)];
        for y in 0..=hi {
            g.line_start.push(g.corners.len() as u32);
            for x in 0..=wi {
                if let Some((qx, qy)) = g.convex(x, y) {
                    if g.corners.len() == g.corners.capacity() {
                        // A map of scattered cells has about one corner a cell: grow by asking.
                        let more = g.corners.len().max(1024);
                        g.corners.try_reserve(more).map_err(|_| {
                            GridError::Memory(format!(
                                "a grid of {w} x {h} cells: its corners cannot be allocated"
                            ))
                        })?;
                    }
                    g.corners.push(Corner { x, y, qx, qy });
                }
            }
        }
        // Then, before anything else per corner: its edges' slot and a search's memory a thread.
        let threads = rayon::current_num_threads() as u64 + 1;
        let count = g.corners.len() as u64;
        memory(count * (CORNER_BYTES + SCRATCH_BYTES * threads))?;
        g.line_start.push(g.corners.len() as u32);
        g.edges = (0..g.corners.len()).map(|_| OnceLock::new()).collect();
        Ok(g)
    }

    /// Per run, how many rows after its own (in direction `step`) have the same run.
    fn count_repeats(&self, step: i32) -> Vec<u32> {
        let mut out = vec![0u32; self.runs.len()];
        let rows: Vec<i32> = if step > 0 {
            (0..self.h).rev().collect()
        } else {
            (0..self.h).collect()
        };
        for y in rows {
            let (next, base) = (y + step, self.row_runs[y as usize] as usize);
            if next < 0 || next >= self.h {
                continue;
            }
            let other = self.row(next);
            let nbase = self.row_runs[next as usize] as usize;
            for (i, r) in self.row(y).iter().enumerate() {
                if let Ok(j) = other.binary_search(r) {
                    out[base + i] = out[nbase + j] + 1;
                }
            }
        }
        out
    }

    /// Width and height, cells.
    pub fn size(&self) -> (usize, usize) {
        (self.w as usize, self.h as usize)
    }

    /// The number of convex corners (the graph's vertices).
    pub fn corner_count(&self) -> usize {
        self.corners.len()
    }

    /// Is cell (x, y) blocked? Outside the grid: yes.
    pub fn cell(&self, x: i32, y: i32) -> bool {
        if x < -1 || y < -1 || x > self.w || y > self.h {
            return true;
        }
        self.blocked[(y + 1) as usize * (self.w as usize + 2) + (x + 1) as usize]
    }

    /// The four cells around lattice point (x, y): up-left, up-right, down-left, down-right
    /// (y - 1 is "up").
    fn around(&self, x: i32, y: i32) -> [bool; 4] {
        [
            self.cell(x - 1, y - 1),
            self.cell(x, y - 1),
            self.cell(x - 1, y),
            self.cell(x, y),
        ]
    }

    /// Is lattice point (x, y) a double corner (two blocked cells touching only diagonally)?
    pub fn double_corner(&self, x: i32, y: i32) -> bool {
        let [ul, ur, dl, dr] = self.around(x, y);
        (ul && dr && !ur && !dl) || (ur && dl && !ul && !dr)
    }

    /// The direction of the one blocked cell of a convex corner, if (x, y) is one.
    fn convex(&self, x: i32, y: i32) -> Option<(i8, i8)> {
        let c = self.around(x, y);
        if c.iter().filter(|&&b| b).count() != 1 {
            return None;
        }
        Some(match c {
            [true, ..] => (-1, -1),
            [_, true, ..] => (1, -1),
            [_, _, true, _] => (-1, 1),
            _ => (1, 1),
        })
    }

    /// Is `p` a legal query point: finite, in the map, not in a blocked cell, not on an edge or
    /// point closed on all sides, not on a double corner whose own cell is blocked?
    pub fn check_point(&self, p: Pt) -> Result<(), PointError> {
        if !(p.0.is_finite() && p.1.is_finite()) {
            return Err(PointError::NotFinite);
        }
        if p.0 < 0.0 || p.1 < 0.0 || p.0 > self.w as f64 || p.1 > self.h as f64 {
            return Err(PointError::OutOfBounds);
        }
        let (fx, fy) = (p.0.floor() as i32, p.1.floor() as i32);
        let (ix, iy) = (is_int(p.0), is_int(p.1));
        let free = match (ix, iy) {
            (false, false) => !self.cell(fx, fy),
            (true, false) => !self.cell(fx - 1, fy) || !self.cell(fx, fy),
            (false, true) => !self.cell(fx, fy - 1) || !self.cell(fx, fy),
            (true, true) => {
                if self.double_corner(fx, fy) {
                    return if self.cell(fx, fy) {
                        Err(PointError::OffDoubleCorner)
                    } else {
                        Ok(())
                    };
                }
                self.around(fx, fy).iter().any(|&b| !b)
            }
        };
        if free {
            Ok(())
        } else {
            Err(PointError::Blocked)
        }
    }

    /// Is `p` a query point on a double corner (it leaves through its cell's quadrant only)?
    pub(crate) fn on_double_corner(&self, p: Pt) -> bool {
        is_int(p.0) && is_int(p.1) && self.double_corner(p.0 as i32, p.1 as i32)
    }

    /// May a path leave (or reach) end `p` in direction `d`? Only a double corner restricts it.
    pub(crate) fn end_allows(&self, p: Pt, d: Pt) -> bool {
        quadrant_allows(self.on_double_corner(p), d)
    }

    /// Is the segment from `a` to `b` free by the GPPC rules (its ends' own restrictions aside)?
    /// Exact when both ends are lattice points or have coordinates that are multiples of 2^-k.
    pub fn segment_free(&self, a: Pt, b: Pt) -> bool {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        if dx == 0.0 && dy == 0.0 {
            return true;
        }
        if dy == 0.0 {
            return self.axis_free(a.0, b.0, a.1, false);
        }
        if dx == 0.0 {
            return self.axis_free(a.1, b.1, a.0, true);
        }
        let (sx, sy) = (dx.signum() as i32, dy.signum() as i32);
        let first = |v: f64, s: i32| -> i32 {
            if s > 0 {
                v.floor() as i32
            } else {
                v.ceil() as i32 - 1
            }
        };
        let (mut cx, mut cy) = (first(a.0, sx), first(a.1, sy));
        let (adx, ady) = (dx.abs(), dy.abs());
        loop {
            if self.cell(cx, cy) {
                return false;
            }
            let nx = if sx > 0 { cx + 1 } else { cx };
            let ny = if sy > 0 { cy + 1 } else { cy };
            // Parameters of the next crossings, times |dx|·|dy| (exact products).
            let tx = (nx as f64 - a.0) * sx as f64 * ady;
            let ty = (ny as f64 - a.1) * sy as f64 * adx;
            let end = adx * ady;
            if tx.min(ty) >= end {
                return true;
            }
            match tx.total_cmp(&ty) {
                Ordering::Equal => {
                    // Through lattice point (nx, ny): closed if its side cells are both blocked.
                    if self.cell(cx + sx, cy) && self.cell(cx, cy + sy) {
                        return false;
                    }
                    cx += sx;
                    cy += sy;
                }
                Ordering::Less => cx += sx,
                Ordering::Greater => cy += sy,
            }
        }
    }

    /// A segment along one axis, from `u0` to `u1` at `v` on the other (`vertical`: u is y).
    fn axis_free(&self, u0: f64, u1: f64, v: f64, vertical: bool) -> bool {
        let cell = |u: i32, w: i32| {
            if vertical {
                self.cell(w, u)
            } else {
                self.cell(u, w)
            }
        };
        let (lo, hi) = (u0.min(u1), u0.max(u1));
        let on_line = is_int(v);
        let vi = v.floor() as i32;
        let mut u = lo.floor() as i32;
        while (u as f64) < hi {
            // Piece [u, u + 1] ∩ [lo, hi]: along a line, one side free; inside a row, its cell.
            let open = if on_line {
                !cell(u, vi - 1) || !cell(u, vi)
            } else {
                !cell(u, vi)
            };
            if !open {
                return false;
            }
            let next = u + 1;
            if (next as f64) < hi && on_line {
                let (x, y) = if vertical { (vi, next) } else { (next, vi) };
                if self.double_corner(x, y) {
                    return false;
                }
            }
            u = next;
        }
        true
    }

    /// Free runs of row `y` (none outside the grid).
    fn row(&self, y: i32) -> &[(i32, i32)] {
        if y < 0 || y >= self.h {
            return &[];
        }
        &self.runs[self.row_runs[y as usize] as usize..self.row_runs[y as usize + 1] as usize]
    }

    /// Corner ids of lattice line `y` (none outside).
    pub(crate) fn line(&self, y: i32) -> std::ops::Range<usize> {
        if y < 0 || y > self.h {
            return 0..0;
        }
        self.line_start[y as usize] as usize..self.line_start[y as usize + 1] as usize
    }

    /// The run of row `y` holding cell `x`, if that cell is free.
    fn run_at(&self, x: i32, y: i32) -> Option<(i32, i32)> {
        let r = self.row(y);
        let i = r.partition_point(|&(_, b)| b <= x);
        r.get(i).copied().filter(|&(a, _)| a <= x)
    }

    /// Ids of the corners visible from `p`, in `out` (cleared first; no duplicates). `p` must be a
    /// legal point; on a double corner only its cell's quadrant is looked into.
    pub(crate) fn visible(&self, p: Pt, out: &mut Vec<u32>) {
        self.visible_within(p, None, out);
    }

    /// [`Grid::visible`], leaving out (some of) what lies outside `within`: true when it did.
    pub(crate) fn visible_within(
        &self,
        p: Pt,
        within: Option<&Ellipse>,
        out: &mut Vec<u32>,
    ) -> bool {
        out.clear();
        let restricted = self.on_double_corner(p);
        let mut cut = self.scan(p, true, within, out);
        if !restricted {
            cut |= self.scan(p, false, within, out);
        }
        if is_int(p.1) {
            cut |= self.along_line(p, 1, within, out);
            if !restricted {
                cut |= self.along_line(p, -1, within, out);
            }
        }
        cut
    }

    /// Corners on p's own horizontal grid line, going in direction `s` (±1) while it is free.
    fn along_line(&self, p: Pt, s: i32, within: Option<&Ellipse>, out: &mut Vec<u32>) -> bool {
        let y = p.1 as i32;
        let ids = self.line(y);
        let mut u = if s > 0 {
            p.0.floor() as i32
        } else {
            p.0.ceil() as i32 - 1
        };
        // The line stays the same: the ellipse's range on it is asked once.
        let span = within.map(|e| e.span(y as f64));
        loop {
            if self.cell(u, y - 1) && self.cell(u, y) {
                return false;
            }
            let x = if s > 0 { u + 1 } else { u };
            if x < 0 || x > self.w || self.double_corner(x, y) {
                return false;
            }
            if let Some(span) = span {
                if !span.is_some_and(|(lo, hi)| lo <= x as f64 && x as f64 <= hi) {
                    return true;
                }
            }
            let c = &self.corners[ids.clone()];
            if let Ok(i) = c.binary_search_by(|k| k.x.cmp(&x)) {
                out.push((ids.start + i) as u32);
            }
            u += s;
        }
    }

    /// Corners strictly above (`up`: y growing) or below p's horizontal line, visible from p.
    fn scan(&self, p: Pt, up: bool, within: Option<&Ellipse>, out: &mut Vec<u32>) -> bool {
        // Work in coordinates where the scan goes towards growing y: t = y up, t = -y down.
        let px = p.0;
        let pt = if up { p.1 } else { -p.1 };
        let row_of = |t: i32| if up { t } else { -t - 1 };
        let line_of = |t: i32| if up { t } else { -t };
        let top = if up { self.h } else { 0 };
        let repeats = &self.repeats[usize::from(!up)];
        let r0 = pt.floor() as i32;
        let first = row_of(r0);
        let (lo, hi) = if is_int(px) {
            let x = px as i32;
            let left = self.run_at(x - 1, first).map(|r| r.0);
            let right = self.run_at(x, first).map(|r| r.1);
            if left.is_none() && right.is_none() {
                return false;
            }
            (left.unwrap_or(x), right.unwrap_or(x))
        } else {
            match self.run_at(px.floor() as i32, first) {
                Some(r) => r,
                None => return false,
            }
        };
        let d1 = (r0 + 1) as f64 - pt;
        let slope = |num: f64, den: f64| Slope { num, den };
        // Each wedge with the line it is free up to, depth first: a wedge inside a run that the
        // next rows repeat jumps over them (no corner lies on their lines inside such a run).
        let mut stack = vec![(
            Wedge {
                left: slope(lo as f64 - px, d1),
                right: slope(hi as f64 - px, d1),
            },
            r0 + 1,
        )];
        let mut cut = false;
        while let Some((w, t)) = stack.pop() {
            let line = line_of(t);
            let dt = t as f64 - pt;
            self.collect(px, dt, line, std::slice::from_ref(&w), out);
            if line == top {
                continue;
            }
            let row = row_of(t);
            let runs = self.row(row);
            let base = self.row_runs[row as usize] as usize;
            let dt1 = dt + 1.0;
            let (l0, l1) = (px + w.left.at(dt), px + w.left.at(dt1));
            let (h0, h1) = (px + w.right.at(dt), px + w.right.at(dt1));
            let (lo, hi) = (l0.min(l1) - PICK_EPS, h0.max(h1) + PICK_EPS);
            let mut i = runs.partition_point(|&(_, b)| (b as f64) < lo);
            while i < runs.len() && (runs[i].0 as f64) <= hi {
                let (a, b) = runs[i];
                let same = repeats[base + i] as i32;
                i += 1;
                let (a, b) = (a as f64 - px, b as f64 - px);
                // Free through this run from line t to the far line of its repeats.
                let far = dt1 + same as f64;
                let left = w.left.max(slope(a, dt)).max(slope(a, far));
                let right = w.right.min(slope(b, dt)).min(slope(b, far));
                if !left.le(right) {
                    continue;
                }
                // A single ray through a double corner is closed there.
                if left.same(right) && self.ray_hits_double(px, pt, left, t, line) {
                    continue;
                }
                let t_far = t + 1 + same;
                if let Some(e) = within {
                    let (xl, xr) = (px + left.at(far), px + right.at(far));
                    let span = e.span(line_of(t_far) as f64);
                    if !span.is_some_and(|(lo, hi)| xr >= lo && xl <= hi) {
                        cut = true;
                        continue;
                    }
                }
                stack.push((Wedge { left, right }, t_far));
            }
        }
        cut
    }

    /// Does the ray of `slope` from the scan's point cross a double corner on line `t` (grid
    /// line `line`)?
    fn ray_hits_double(&self, px: f64, pt: f64, slope: Slope, t: i32, line: i32) -> bool {
        let x = px + slope.at(t as f64 - pt);
        let xi = x.round();
        // Exact: the ray passes through (xi, t) when (xi - px)·den == num·(t - pt).
        (xi - px) * slope.den == slope.num * (t as f64 - pt) && self.double_corner(xi as i32, line)
    }

    /// The corners of grid line `line` (at `dt` from the scan's point) inside the wedges.
    fn collect(&self, px: f64, dt: f64, line: i32, wedges: &[Wedge], out: &mut Vec<u32>) {
        let ids = self.line(line);
        if ids.is_empty() {
            return;
        }
        let c = &self.corners[ids.clone()];
        for w in wedges {
            let lo = px + w.left.at(dt) - PICK_EPS;
            let hi = px + w.right.at(dt) + PICK_EPS;
            let mut i = c.partition_point(|k| (k.x as f64) < lo);
            while i < c.len() && (c[i].x as f64) <= hi {
                let s = Slope {
                    num: c[i].x as f64 - px,
                    den: dt,
                };
                if w.left.le(s) && s.le(w.right) {
                    out.push((ids.start + i) as u32);
                }
                i += 1;
            }
        }
    }

    pub(crate) fn point(&self, c: u32) -> Pt {
        let k = self.corners[c as usize];
        (k.x as f64, k.y as f64)
    }
}

#[cfg(test)]
mod tests;
