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
use std::collections::BinaryHeap;
use std::sync::{Mutex, OnceLock};

use rayon::prelude::*;

/// A point of the plane, cell units.
pub type Pt = (f64, f64);

/// The largest side a grid may have, cells (keeps every product exact in f64).
pub const MAX_SIDE: usize = 1 << 20;

/// Corners whose edges `prepare` finds first, to estimate the memory of all of them.
const PREPARE_SAMPLE: u32 = 64;

/// Bytes an edge takes: its end (u32), direction and length (f64 each).
const EDGE_BYTES: f64 = 20.0;

/// How many settled nodes between two looks at `halted`.
const HALT_EVERY: usize = 256;

/// Widening of the float ranges that only pick candidates (exact tests decide).
const PICK_EPS: f64 = 1e-7;

/// How a query widens its ellipses: the first bound, times the straight distance (plus 2
/// cells), the factor each later one grows by, and how many pruned searches come before an
/// unpruned one (most shortest paths on open maps are within a few percent of straight, those
/// of mazes many times longer). Chosen by timing the GPPC bench's nine maps each way.
const FIRST_BOUND: f64 = 1.02;
const GROW_BOUND: f64 = 2.0;
const PRUNED_TRIES: usize = 1;

#[derive(Clone, Copy, Debug)]
struct Corner {
    x: i32,
    y: i32,
    // The blocked cell lies towards (qx, qy) from the corner.
    qx: i8,
    qy: i8,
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
struct Ellipse {
    c: Pt,
    u: Pt,
    a2: f64,
    b2: f64,
}

impl Ellipse {
    fn new(s: Pt, g: Pt, bound: f64) -> Ellipse {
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
    corners: Vec<Corner>,
    edges: Vec<OnceLock<Edges>>,
    scratch: Mutex<Vec<Scratch>>,
}

/// A corner's taut edges, sorted by direction, with each one's [`diamond`] angle.
struct Edges {
    to: Box<[u32]>,
    angle: Box<[f64]>,
    length: Box<[f64]>,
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
const SCRATCH_BYTES: u64 = 20;

/// Why a query point is refused.
#[derive(Debug, Clone, PartialEq)]
pub enum PointError {
    NotFinite,
    OutOfBounds,
    Blocked,
    OffDoubleCorner,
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

/// Per-search memory, reused across queries (stamps instead of clearing).
struct Scratch {
    stamp: u32,
    seen: Vec<u32>,
    closed: Vec<u32>,
    g: Vec<f64>,
    parent: Vec<u32>,
    visible: Vec<u32>,
}

impl Scratch {
    fn new(n: usize) -> Scratch {
        Scratch {
            stamp: 0,
            seen: vec![0; n],
            closed: vec![0; n],
            g: vec![0.0; n],
            parent: vec![0; n],
            visible: Vec::new(),
        }
    }
    fn next(&mut self) -> u32 {
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.seen.fill(0);
            self.closed.fill(0);
            self.stamp = 1;
        }
        self.stamp
    }
}

#[derive(PartialEq)]
struct Open(f64, u32);
impl Eq for Open {}
impl Ord for Open {
    fn cmp(&self, o: &Self) -> Ordering {
        // Smallest f first, then the smallest node (a fixed order on ties).
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
}
impl PartialOrd for Open {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

fn cross(a: Pt, b: Pt) -> f64 {
    a.0 * b.1 - a.1 * b.0
}

fn dist(a: Pt, b: Pt) -> f64 {
    // Not hypot: a plain square root is several times faster and, on lattice points, exact up
    // to its one rounding (the squares sum exactly below 2^53).
    let (dx, dy) = (a.0 - b.0, a.1 - b.1);
    (dx * dx + dy * dy).sqrt()
}

/// A number that grows with the direction's angle, in [0, 4) (cheaper than atan2).
fn diamond(dx: f64, dy: f64) -> f64 {
    let p = dx / (dx.abs() + dy.abs());
    if dy >= 0.0 {
        1.0 - p
    } else {
        3.0 + p
    }
}

/// Widening of an arc of directions, in [`diamond`] units (exact tests decide at its ends).
const ARC_EPS: f64 = 1e-9;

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
    fn on_double_corner(&self, p: Pt) -> bool {
        is_int(p.0) && is_int(p.1) && self.double_corner(p.0 as i32, p.1 as i32)
    }

    /// May a path leave (or reach) end `p` in direction `d`? Only a double corner restricts it.
    fn end_allows(&self, p: Pt, d: Pt) -> bool {
        !self.on_double_corner(p) || (d.0 >= 0.0 && d.1 >= 0.0)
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
    fn line(&self, y: i32) -> std::ops::Range<usize> {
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
    fn visible(&self, p: Pt, out: &mut Vec<u32>) {
        self.visible_within(p, None, out);
    }

    /// [`Grid::visible`], leaving out (some of) what lies outside `within`: true when it did.
    fn visible_within(&self, p: Pt, within: Option<&Ellipse>, out: &mut Vec<u32>) -> bool {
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

    fn point(&self, c: u32) -> Pt {
        let k = self.corners[c as usize];
        (k.x as f64, k.y as f64)
    }

    /// Does the line through corner `c` in direction `d` miss c's blocked cell?
    fn taut_end(&self, c: u32, d: Pt) -> bool {
        let k = self.corners[c as usize];
        (k.qx as f64 * d.0) * (k.qy as f64 * d.1) <= 0.0
    }

    /// Is the turn at corner `c`, from `from` to `to`, around c's blocked cell?
    fn taut_turn(&self, c: u32, from: Pt, to: Pt) -> bool {
        let k = self.corners[c as usize];
        let at = (k.x as f64, k.y as f64);
        let u = (from.0 - at.0, from.1 - at.1);
        let w = (to.0 - at.0, to.1 - at.1);
        let diag = (k.qx as f64, k.qy as f64);
        let s = cross(u, w);
        s != 0.0 && cross(u, diag) * s > 0.0 && cross(diag, w) * s > 0.0
    }

    /// The taut edges of corner `c` (found on first use, then kept), sorted by direction.
    fn edges_of(&self, c: u32) -> &Edges {
        self.edges[c as usize].get_or_init(|| {
            let mut seen = Vec::new();
            let p = self.point(c);
            self.visible(p, &mut seen);
            let mut v: Vec<(f64, u32)> = seen
                .into_iter()
                .filter_map(|n| {
                    let q = self.point(n);
                    let d = (q.0 - p.0, q.1 - p.1);
                    let keep = n != c && self.taut_end(c, d) && self.taut_end(n, d);
                    keep.then(|| (diamond(d.0, d.1), n))
                })
                .collect();
            // By direction, so that a turn looks only at the arc it may leave by.
            v.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
            Edges {
                to: v.iter().map(|x| x.1).collect(),
                angle: v.iter().map(|x| x.0).collect(),
                length: v.iter().map(|x| dist(p, self.point(x.1))).collect(),
            }
        })
    }

    /// The edges of corner `c` a path come from `from` may leave by: those between the direction
    /// of c's blocked cell and straight on (a superset, cut by direction; `taut_turn` decides).
    fn turn_arc(&self, e: &Edges, c: u32, from: Pt) -> [std::ops::Range<usize>; 2] {
        let k = self.corners[c as usize];
        let on = (k.x as f64 - from.0, k.y as f64 - from.1);
        let diag = (k.qx as f64, k.qy as f64);
        let (a, b) = (diamond(diag.0, diag.1), diamond(on.0, on.1));
        // The arc from the blocked cell's direction to straight on, the short way.
        let (lo, hi) = if cross(diag, on) > 0.0 {
            (a, b)
        } else {
            (b, a)
        };
        let first = e.angle.partition_point(|&x| x < lo - ARC_EPS);
        let after = e.angle.partition_point(|&x| x <= hi + ARC_EPS);
        if lo <= hi {
            [first..after.max(first), 0..0]
        } else {
            [first..e.to.len(), 0..after]
        }
    }

    /// Finds every corner's edges now, in parallel: Ok(the number of edges, each counted at both
    /// ends), Ok(None) when `halted` said stop first (the edges found so far are kept), Err when
    /// the edges would not fit in this machine's memory (estimated from a sample of corners).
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
        if stop.into_inner() {
            return Ok(None);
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
        let n = self.corners.len();
        self.scratch
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .pop()
            .unwrap_or_else(|| Scratch::new(n))
    }

    fn give_scratch(&self, s: Scratch) {
        let mut pool = self.scratch.lock().unwrap_or_else(|p| p.into_inner());
        // Keep one per thread that asked at once, not more than the pool's threads.
        if pool.len() < rayon::current_num_threads() + 1 {
            pool.push(s);
        }
    }

    /// The shortest path from `a` to `b` by the GPPC rules, both checked with
    /// [`Grid::check_point`] first: Ok(None) when none exists, Err(Halted) when `halted` said stop.
    pub fn shortest(
        &self,
        a: Pt,
        b: Pt,
        halted: &dyn Fn() -> bool,
    ) -> Result<Option<Found>, Halted> {
        if a == b {
            return Ok(Some(Found {
                path: vec![a],
                length: 0.0,
            }));
        }
        let d = (b.0 - a.0, b.1 - a.1);
        if self.end_allows(a, d) && self.end_allows(b, (-d.0, -d.1)) && self.segment_free(a, b) {
            return Ok(Some(Found {
                path: vec![a, b],
                length: dist(a, b),
            }));
        }
        let mut s = self.take_scratch();
        let found = self.search(a, b, &mut s, halted);
        self.give_scratch(s);
        found
    }

    /// Is the goal `b` reached from corner `c` (come from `from`) by a taut last segment?
    fn reaches_goal(&self, c: u32, from: Pt, b: Pt) -> bool {
        if !self.taut_turn(c, from, b) {
            return false;
        }
        let q = self.point(c);
        let d = (b.0 - q.0, b.1 - q.1);
        self.taut_end(c, d) && self.end_allows(b, (-d.0, -d.1)) && self.segment_free(q, b)
    }

    /// A* over the corners from `a` to `b` (not in sight of each other), within ellipses of
    /// growing bounds: a path no longer than a bound has all its corners inside, so a search
    /// pruned to the ellipse finds the shortest path when it is no longer than the bound, and a
    /// search that cut nothing off is complete.
    fn search(
        &self,
        a: Pt,
        b: Pt,
        s: &mut Scratch,
        halted: &dyn Fn() -> bool,
    ) -> Result<Option<Found>, Halted> {
        // Near-straight paths are settled by searches pruned to growing ellipses.
        let mut bound = dist(a, b) * FIRST_BOUND + 2.0;
        for _ in 0..PRUNED_TRIES {
            let e = Ellipse::new(a, b, bound);
            let (found, complete) = self.search_within(a, b, Some(&e), bound, s, halted)?;
            match found {
                Some(f) => return Ok(Some(f)),
                None if complete => return Ok(None),
                None => bound *= GROW_BOUND,
            }
        }
        // Then one search unpruned from the start's corners in the last ellipse: its length L
        // bounds the shortest, whose corners lie in the ellipse of bound L.
        let e = Ellipse::new(a, b, bound);
        let (found, complete) = self.search_within(a, b, Some(&e), f64::INFINITY, s, halted)?;
        match found {
            Some(f) if f.length <= bound || complete => Ok(Some(f)),
            Some(f) => {
                let last = f.length * (1.0 + 1e-9);
                let e = Ellipse::new(a, b, last);
                let (better, _) = self.search_within(a, b, Some(&e), last, s, halted)?;
                Ok(better.filter(|g| g.length < f.length).or(Some(f)))
            }
            None if complete => Ok(None),
            None => Ok(self.search_within(a, b, None, f64::INFINITY, s, halted)?.0),
        }
    }

    /// One A* from the start's corners within ellipse `e` (all of them without one), nodes past
    /// `bound` dropped: (the path, whether nothing was cut off).
    fn search_within(
        &self,
        a: Pt,
        b: Pt,
        e: Option<&Ellipse>,
        bound: f64,
        s: &mut Scratch,
        halted: &dyn Fn() -> bool,
    ) -> Result<(Option<Found>, bool), Halted> {
        let stamp = s.next();
        let mut vis = std::mem::take(&mut s.visible);
        const START: u32 = u32::MAX;
        let mut open = BinaryHeap::new();
        let mut cut = self.visible_within(a, e, &mut vis);
        for &c in &vis {
            let q = self.point(c);
            let d = (q.0 - a.0, q.1 - a.1);
            if !(self.taut_end(c, d) && self.end_allows(a, d)) {
                continue;
            }
            let g = dist(a, q);
            let f = g + dist(q, b);
            if f > bound {
                cut = true;
                continue;
            }
            let i = c as usize;
            if s.seen[i] != stamp || g < s.g[i] {
                s.seen[i] = stamp;
                s.g[i] = g;
                s.parent[i] = START;
                open.push(Open(f, c));
            }
        }
        s.visible = vis;
        let mut best = f64::INFINITY;
        let mut best_last = START;
        let mut settled = 0usize;
        while let Some(Open(f, c)) = open.pop() {
            if f >= best {
                break;
            }
            let i = c as usize;
            if s.closed[i] == stamp {
                continue;
            }
            s.closed[i] = stamp;
            settled += 1;
            if settled % HALT_EVERY == 0 && halted() {
                return Err(Halted);
            }
            let here = self.point(c);
            let from = if s.parent[i] == START {
                a
            } else {
                self.point(s.parent[i])
            };
            let g = s.g[i];
            let total = g + dist(here, b);
            if total < best && self.reaches_goal(c, from, b) {
                best = total;
                best_last = c;
            }
            let edges = self.edges_of(c);
            let arcs = if s.parent[i] == START {
                [0..edges.to.len(), 0..0]
            } else {
                self.turn_arc(edges, c, from)
            };
            for k in arcs.into_iter().flatten() {
                let n = edges.to[k];
                let j = n as usize;
                if s.closed[j] == stamp {
                    continue;
                }
                let q = self.point(n);
                if !self.taut_turn(c, from, q) {
                    continue;
                }
                let gn = g + edges.length[k];
                if s.seen[j] != stamp || gn < s.g[j] {
                    let f = gn + dist(q, b);
                    if f > bound {
                        cut = true;
                        continue;
                    }
                    s.seen[j] = stamp;
                    s.g[j] = gn;
                    s.parent[j] = c;
                    if f < best {
                        open.push(Open(f, n));
                    }
                }
            }
        }
        if best_last == START {
            return Ok((None, !cut));
        }
        let mut path = vec![b];
        let mut c = best_last;
        while c != START {
            path.push(self.point(c));
            c = s.parent[c as usize];
        }
        path.push(a);
        path.reverse();
        Ok((Some(Found { path, length: best }), !cut))
    }

    /// Many queries at once, in parallel: one answer per (start, goal), in order; Err(Halted) when
    /// `halted` said stop before all were answered.
    pub fn shortest_many(
        &self,
        queries: &[(Pt, Pt)],
        halted: &(dyn Fn() -> bool + Sync),
    ) -> Result<Vec<Option<Found>>, Halted> {
        queries
            .par_iter()
            .with_min_len(4)
            .map(|&(a, b)| self.shortest(a, b, halted))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Stream;

    fn random_grid(w: usize, h: usize, fill: f64, seed: u64) -> (Grid, Vec<bool>) {
        let mut s = Stream::new(seed, 0, 0, 0);
        let cells: Vec<bool> = (0..w * h).map(|_| s.uniform() < fill).collect();
        (Grid::new(w, h, &cells).unwrap(), cells)
    }

    /// The scan from `p` finds each corner once, and exactly those every segment test sees.
    fn assert_sees_as_plain(g: &Grid, p: Pt, seed: u64) {
        let mut got = Vec::new();
        g.visible(p, &mut got);
        got.retain(|&c| g.point(c) != p);
        got.sort_unstable();
        let n = got.len();
        got.dedup();
        assert_eq!(n, got.len(), "duplicates from {p:?}");
        assert_eq!(got, plain_visible(g, p), "seed {seed}, from {p:?}");
    }

    /// Rectangles of blocked cells: rows that repeat, as in rooms, mazes and warehouses.
    fn rect_grid(w: usize, h: usize, n: usize, seed: u64) -> Grid {
        let mut s = Stream::new(seed, 0, 0, 5);
        let mut cells = vec![false; w * h];
        for _ in 0..n {
            let (rw, rh) = (1 + s.below(5), 1 + s.below(8));
            let (x, y) = (s.below(w - rw + 1), s.below(h - rh + 1));
            for r in y..y + rh {
                cells[r * w + x..r * w + x + rw].fill(true);
            }
        }
        Grid::new(w, h, &cells).unwrap()
    }

    #[test]
    fn the_scan_jumps_over_repeated_rows_and_sees_the_same() {
        for seed in 0..30u64 {
            let g = rect_grid(22, 18, 6 + seed as usize % 5, seed);
            assert!(g.repeats.iter().any(|r| r.iter().any(|&k| k > 2)));
            for p in lattice_points(&g) {
                assert_sees_as_plain(&g, p, seed);
            }
        }
    }

    /// The plain computation: every lattice point (legal ones) tested against every other.
    fn plain_visible(g: &Grid, p: Pt) -> Vec<u32> {
        let mut v: Vec<u32> = (0..g.corners.len() as u32)
            .filter(|&c| {
                let q = g.point(c);
                q != p && g.end_allows(p, (q.0 - p.0, q.1 - p.1)) && g.segment_free(p, q)
            })
            .collect();
        v.sort_unstable();
        v
    }

    /// Dijkstra over the full visibility graph of the corners and both ends.
    fn plain_shortest(g: &Grid, a: Pt, b: Pt) -> Option<f64> {
        if a == b {
            return Some(0.0);
        }
        let mut pts: Vec<Pt> = (0..g.corners.len() as u32).map(|c| g.point(c)).collect();
        pts.push(a);
        pts.push(b);
        let n = pts.len();
        let (ia, ib) = (n - 2, n - 1);
        let ok = |i: usize, j: usize| {
            let d = (pts[j].0 - pts[i].0, pts[j].1 - pts[i].1);
            let neg = (-d.0, -d.1);
            let ends = (i < ia || g.end_allows(pts[i], d)) && (j < ia || g.end_allows(pts[j], neg));
            ends && g.segment_free(pts[i], pts[j])
        };
        let mut dist_to = vec![f64::INFINITY; n];
        let mut done = vec![false; n];
        dist_to[ia] = 0.0;
        loop {
            let mut u = usize::MAX;
            for i in 0..n {
                if !done[i]
                    && dist_to[i].is_finite()
                    && (u == usize::MAX || dist_to[i] < dist_to[u])
                {
                    u = i;
                }
            }
            if u == usize::MAX {
                return None;
            }
            if u == ib {
                return Some(dist_to[ib]);
            }
            done[u] = true;
            for v in 0..n {
                if !done[v] && v != ia && ok(u, v) {
                    let d = dist_to[u] + dist(pts[u], pts[v]);
                    if d < dist_to[v] {
                        dist_to[v] = d;
                    }
                }
            }
        }
    }

    fn lattice_points(g: &Grid) -> Vec<Pt> {
        let mut v = Vec::new();
        for y in 0..=g.h {
            for x in 0..=g.w {
                let p = (x as f64, y as f64);
                if g.check_point(p).is_ok() {
                    v.push(p);
                }
            }
        }
        v
    }

    #[test]
    fn the_scan_sees_exactly_what_segment_tests_see() {
        for seed in 0..40u64 {
            let fill = [0.1, 0.25, 0.4][seed as usize % 3];
            let (g, _) = random_grid(9 + seed as usize % 5, 8, fill, seed);
            let mut s = Stream::new(seed, 0, 0, 1);
            let mut pts = lattice_points(&g);
            // Off-lattice points too (multiples of 1/4, exact in f64).
            for _ in 0..10 {
                let p = (
                    (s.uniform() * g.w as f64 * 4.0).floor() / 4.0,
                    (s.uniform() * g.h as f64 * 4.0).floor() / 4.0,
                );
                if g.check_point(p).is_ok() {
                    pts.push(p);
                }
            }
            for &p in &pts {
                assert_sees_as_plain(&g, p, seed);
            }
        }
    }

    #[test]
    fn searches_give_the_lengths_of_the_full_visibility_graph() {
        for seed in 0..60u64 {
            let fill = [0.15, 0.3, 0.45][seed as usize % 3];
            let (g, _) = random_grid(10, 9, fill, 100 + seed);
            let pts = lattice_points(&g);
            let mut s = Stream::new(seed, 0, 0, 2);
            for _ in 0..12 {
                let a = pts[(s.uniform() * pts.len() as f64) as usize];
                let b = pts[(s.uniform() * pts.len() as f64) as usize];
                let got = g.shortest(a, b, &|| false).unwrap();
                let want = plain_shortest(&g, a, b);
                match (&got, want) {
                    (None, None) => {}
                    (Some(f), Some(w)) => {
                        assert!(
                            (f.length - w).abs() <= 1e-12 * w.max(1.0),
                            "seed {seed} {a:?}->{b:?}: {} vs {w}",
                            f.length
                        );
                        let mut len = 0.0;
                        for k in 1..f.path.len() {
                            let (p, q) = (f.path[k - 1], f.path[k]);
                            assert!(g.segment_free(p, q), "seed {seed}: {p:?}->{q:?} blocked");
                            len += dist(p, q);
                        }
                        assert!((len - f.length).abs() <= 1e-12 * len.max(1.0));
                        let n = f.path.len();
                        if n >= 2 {
                            let (d0, d1) = (
                                (f.path[1].0 - a.0, f.path[1].1 - a.1),
                                (b.0 - f.path[n - 2].0, b.1 - f.path[n - 2].1),
                            );
                            assert!(g.end_allows(a, d0) && g.end_allows(b, (-d1.0, -d1.1)));
                        }
                    }
                    _ => panic!("seed {seed} {a:?}->{b:?}: {got:?} vs {want:?}"),
                }
            }
        }
    }

    #[test]
    fn prepared_and_lazy_edges_and_batches_agree() {
        let (g, cells) = random_grid(24, 20, 0.3, 7);
        let pts = lattice_points(&g);
        let qs: Vec<(Pt, Pt)> = (0..40)
            .map(|i| (pts[(i * 7) % pts.len()], pts[(i * 13 + 5) % pts.len()]))
            .collect();
        let lazy: Vec<_> = qs
            .iter()
            .map(|&(a, b)| g.shortest(a, b, &|| false).unwrap())
            .collect();
        let h = Grid::new(24, 20, &cells).unwrap();
        assert!(h.prepare(&|| false).unwrap().unwrap() > 0);
        assert_eq!(h.shortest_many(&qs, &|| false).unwrap(), lazy);
    }

    #[test]
    fn rules_of_the_standard() {
        // .#
        // #.   a double corner at (1, 1): closed to crossing.
        let g = Grid::new(2, 2, &[false, true, true, false]).unwrap();
        assert!(!g.segment_free((0.0, 0.0), (2.0, 2.0)));
        assert!(g.segment_free((0.0, 0.0), (1.0, 1.0)));
        assert!(g.double_corner(1, 1));
        // Its own cell (1, 1) is free: a legal point, leaving south-east only.
        assert_eq!(g.check_point((1.0, 1.0)), Ok(()));
        assert!(g.end_allows((1.0, 1.0), (1.0, 0.5)));
        assert!(!g.end_allows((1.0, 1.0), (-1.0, -0.5)));
        // The other diagonal: its own cell blocked, refused.
        let g = Grid::new(2, 2, &[true, false, false, true]).unwrap();
        assert_eq!(g.check_point((1.0, 1.0)), Err(PointError::OffDoubleCorner));
        // Along an edge between two blocked cells, and along the border: closed.
        let g = Grid::new(3, 2, &[true, true, false, false, false, false]).unwrap();
        assert!(g.segment_free((0.0, 1.0), (2.0, 1.0)));
        assert!(!g.segment_free((0.0, 0.0), (2.0, 0.0)));
        // Along the border beside free cells: open (the border is a blocked cell's edge).
        assert!(g.segment_free((0.0, 2.0), (3.0, 2.0)));
        assert!(g.segment_free((3.0, 0.0), (3.0, 2.0)));
        assert!(!g.segment_free((0.0, 0.0), (0.0, 1.0)));
        assert_eq!(g.check_point((0.5, 0.5)), Err(PointError::Blocked));
        assert_eq!(g.check_point((0.5, 0.0)), Err(PointError::Blocked));
        assert_eq!(g.check_point((4.0, 0.0)), Err(PointError::OutOfBounds));
    }
}
