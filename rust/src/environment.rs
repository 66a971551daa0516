//! The workspace: bounds, obstacles and robot radius, built once per plan (paper Fig. 1).
//!
//! Collision queries go through a parry `Bvh` over the obstacles' bounding boxes (inflated by the robot
//! radius and the tolerance, so the broad phase never drops a blocking obstacle), then through the
//! closed-form narrow phase of [`crate::geometry`]. Clearances are measured with parry's distance queries.

use std::cell::RefCell;

use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::math::{Pose2, Vector};
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy};
use parry2d_f64::query;
use parry2d_f64::shape::{Ball, ConvexPolygon, Cuboid, Segment, SharedShape};

use crate::contact;
use crate::geometry::{dist_segment_polygon, tolerance_problem, Corner, Shape, P2, TOL_REL};

/// Detour vertices sit this far (relative to the workspace diagonal) outside the clearance boundary.
pub const MARGIN_REL: f64 = 1e-6;

/// Obstacles whose inflated boxes overlap form one blob that detours go around; the blob of an
/// obstacle is listed in breadth-first order from it, up to this many members.
pub const BLOB_MAX: usize = 128;

/// Below this many obstacles a plain loop over bounding boxes beats the tree.
const BVH_MIN_OBSTACLES: usize = 16;

thread_local! {
    static SCRATCH: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
    static UNION: RefCell<contact::Scratch> = RefCell::new(contact::Scratch::default());
}

/// Bounds, obstacles and robot radius, with the derived tolerance and the broad-phase tree.
pub struct Environment {
    /// `[xmin, ymin, xmax, ymax]`.
    pub bounds: [f64; 4],
    pub obstacles: Vec<Shape>,
    /// Robot radius (clearance every segment must keep), workspace units.
    pub radius: f64,
    /// Workspace diagonal, the length scale of every relative constant.
    pub diag: f64,
    /// Grazing tolerance `TOL_REL * diag`.
    pub tol: f64,
    boxes: Vec<(P2, P2)>,
    /// Boxes inflated by radius + tol: the conservative broad phase.
    fat_boxes: Vec<(P2, P2)>,
    bvh: Option<Bvh>,
    grid: Option<Grid>,
    /// Every obstacle's expanded corners that are themselves free, obstacle by obstacle: the nodes of
    /// the blob detours and of the global roadmap.
    corners: Vec<Corner>,
    /// Obstacle k's corners are `corners[corner_start[k]..corner_start[k + 1]]`.
    corner_start: Vec<usize>,
    /// Per obstacle, its blob in breadth-first order (itself first).
    blobs: Vec<Vec<usize>>,
    parry_shapes: Vec<Option<(Pose2, SharedShape)>>,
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
struct Grid {
    x0: f64,
    y0: f64,
    inv_cell: f64,
    #[cfg_attr(not(test), allow(dead_code))]
    cell: f64,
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
        // About one cell per obstacle, at most 1024 per side.
        let cell = (((x1 - x0) * (y1 - y0)) / boxes.len().max(1) as f64)
            .sqrt()
            .max((x1 - x0).max(y1 - y0) / 1024.0);
        let nx = (((x1 - x0) / cell).ceil() as usize).clamp(1, 1024);
        let ny = (((y1 - y0) / cell).ceil() as usize).clamp(1, 1024);
        let inv = 1.0 / cell;
        let span = |lo: f64, hi: f64, o: f64, n: usize| {
            let a = (((lo - o) * inv).floor().max(0.0) as usize).min(n - 1);
            let b = (((hi - o) * inv).floor().max(0.0) as usize).min(n - 1);
            (a, b)
        };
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

    #[inline]
    fn cell_items(&self, cx: usize, cy: usize) -> &[u32] {
        let c = cy * self.nx + cx;
        &self.items[self.starts[c] as usize..self.starts[c + 1] as usize]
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
        let clampc = |v: f64, n: usize| (v.floor() as usize).min(n - 1);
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

impl Environment {
    /// Builds the environment; errors name what is wrong.
    pub fn new(
        bounds: [f64; 4],
        obstacles: Vec<Shape>,
        radius: f64,
    ) -> Result<Environment, String> {
        if bounds.iter().any(|v| !v.is_finite()) {
            return Err(format!("bounds: must be finite, got {bounds:?}"));
        }
        if !(bounds[2] > bounds[0] && bounds[3] > bounds[1]) {
            return Err(format!(
                "bounds: need xmax > xmin and ymax > ymin, got {bounds:?}"
            ));
        }
        if !(radius.is_finite() && radius >= 0.0) {
            return Err(format!(
                "robot_radius: must be finite and >= 0, got {radius}"
            ));
        }
        let w = bounds[2] - bounds[0];
        let h = bounds[3] - bounds[1];
        if 2.0 * radius >= w.min(h) {
            return Err(format!(
                "robot_radius: {radius} does not fit in the bounds {bounds:?}"
            ));
        }
        let diag = (w * w + h * h).sqrt();
        let tol = TOL_REL * diag;
        if !(diag.is_finite() && tol > 0.0) {
            return Err(format!(
                "bounds: {bounds:?} span too much for floating point (diagonal {diag:?}, tolerance {tol:?})"
            ));
        }
        for (k, shape) in obstacles.iter().enumerate() {
            if let Some(problem) = tolerance_problem(shape, tol) {
                return Err(format!("obstacles[{k}]: {problem}"));
            }
        }
        let boxes: Vec<(P2, P2)> = obstacles.iter().map(|s| s.aabb()).collect();
        let pad = radius + tol;
        let fat_boxes: Vec<(P2, P2)> = boxes
            .iter()
            .map(|(lo, hi)| {
                (
                    P2::new(lo.x - pad, lo.y - pad),
                    P2::new(hi.x + pad, hi.y + pad),
                )
            })
            .collect();
        let bvh = (obstacles.len() >= BVH_MIN_OBSTACLES).then(|| {
            let leaves: Vec<Aabb> = fat_boxes
                .iter()
                .map(|(lo, hi)| Aabb::new(Vector::new(lo.x, lo.y), Vector::new(hi.x, hi.y)))
                .collect();
            Bvh::from_leaves(BvhBuildStrategy::default(), &leaves)
        });
        let parry_shapes = obstacles.iter().map(to_parry).collect();
        let obstacles_len = obstacles.len();
        let fat_boxes_for_grid = fat_boxes.clone();
        let mut env = Environment {
            bounds,
            obstacles,
            radius,
            diag,
            tol,
            boxes,
            fat_boxes,
            grid: (obstacles_len >= BVH_MIN_OBSTACLES)
                .then(|| Grid::new(&fat_boxes_for_grid, bounds)),
            bvh,
            corners: Vec::new(),
            corner_start: Vec::new(),
            blobs: Vec::new(),
            parry_shapes,
        };
        let e = radius + MARGIN_REL * diag;
        let free_corners: Vec<Vec<Corner>> = env
            .obstacles
            .iter()
            .map(|s| {
                s.expanded_corners(e)
                    .into_iter()
                    .filter(|c| env.point_free(c.p))
                    .collect()
            })
            .collect();
        env.corner_start = std::iter::once(0)
            .chain(free_corners.iter().scan(0, |n, cs| {
                *n += cs.len();
                Some(*n)
            }))
            .collect();
        env.corners = free_corners.into_iter().flatten().collect();
        env.blobs = env.make_blobs();
        Ok(env)
    }

    /// Obstacles whose inflated boxes overlap obstacle k's, ascending (k itself included).
    fn overlapping(&self, k: usize) -> Vec<usize> {
        let (lo, hi) = self.fat_boxes[k];
        let meets = |j: usize| {
            let (l, h) = self.fat_boxes[j];
            lo.x <= h.x && l.x <= hi.x && lo.y <= h.y && l.y <= hi.y
        };
        let mut out: Vec<usize> = match &self.bvh {
            Some(bvh) => {
                let q = Aabb::new(Vector::new(lo.x, lo.y), Vector::new(hi.x, hi.y));
                bvh.intersect_aabb(&q)
                    .map(|j| j as usize)
                    .filter(|&j| meets(j))
                    .collect()
            }
            None => (0..self.fat_boxes.len()).filter(|&j| meets(j)).collect(),
        };
        out.sort_unstable();
        out
    }

    /// The blob of every obstacle: breadth-first over overlapping boxes (neighbours ascending), at
    /// most `BLOB_MAX` members.
    fn make_blobs(&self) -> Vec<Vec<usize>> {
        let n = self.obstacles.len();
        let rings: Vec<Vec<usize>> = (0..n).map(|k| self.overlapping(k)).collect();
        let mut seen = vec![usize::MAX; n];
        (0..n)
            .map(|k| {
                let mut order = vec![k];
                seen[k] = k;
                let mut head = 0;
                while head < order.len() && order.len() < BLOB_MAX {
                    let u = order[head];
                    head += 1;
                    for &v in &rings[u] {
                        if seen[v] != k && order.len() < BLOB_MAX {
                            seen[v] = k;
                            order.push(v);
                        }
                    }
                }
                order
            })
            .collect()
    }

    /// The blob a detour around obstacle k goes around: k first, then the obstacles overlapping it,
    /// breadth first.
    #[inline]
    pub fn blob(&self, k: usize) -> &[usize] {
        &self.blobs[k]
    }

    /// Checks that a start or goal point is finite, in bounds and outside every obstacle.
    pub fn check_endpoint(&self, p: P2, name: &str) -> Result<(), String> {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return Err(format!(
                "{name}: coordinates must be finite, got ({:?}, {:?})",
                p.x, p.y
            ));
        }
        if !self.in_bounds(p) {
            return Err(format!(
                "{name}: ({:?}, {:?}) is outside the bounds {:?} (robot radius {:?})",
                p.x, p.y, self.bounds, self.radius
            ));
        }
        if let Some(k) = (0..self.obstacles.len()).find(|&k| self.obstacle_blocks(k, p, p)) {
            return Err(format!(
                "{name}: ({:?}, {:?}) lies inside obstacle {k} (robot radius {:?})",
                p.x, p.y, self.radius
            ));
        }
        if let Some(ks) = self.union_contacts(p, p) {
            return Err(format!(
                "{name}: ({:?}, {:?}) lies inside the union of the touching obstacles {ks:?} (and the outside of the bounds, if fewer than two)",
                p.x, p.y
            ));
        }
        Ok(())
    }

    /// True when p keeps the robot inside the bounds (up to the tolerance).
    #[inline]
    pub fn in_bounds(&self, p: P2) -> bool {
        let m = self.radius - self.tol;
        p.x >= self.bounds[0] + m
            && p.x <= self.bounds[2] - m
            && p.y >= self.bounds[1] + m
            && p.y <= self.bounds[3] - m
    }

    /// Moves p to the nearest point of the region where the robot fits inside the bounds.
    #[inline]
    pub fn clamp(&self, p: P2) -> P2 {
        let r = self.radius;
        P2::new(
            p.x.clamp(self.bounds[0] + r, self.bounds[2] - r),
            p.y.clamp(self.bounds[1] + r, self.bounds[3] - r),
        )
    }

    /// True when obstacle k blocks segment a→b (narrow phase only).
    #[inline]
    pub fn obstacle_blocks(&self, k: usize, a: P2, b: P2) -> bool {
        match &self.obstacles[k] {
            Shape::Simple { .. } if self.radius == 0.0 => SCRATCH.with(|s| {
                self.obstacles[k].blocks_segment(a, b, 0.0, self.tol, &mut s.borrow_mut())
            }),
            shape => shape.blocks_segment(a, b, self.radius, self.tol, &mut Vec::new()),
        }
    }

    /// `obstacle_blocks` behind a bounding-box test (for loops over many obstacles).
    #[inline]
    pub fn obstacle_blocks_fast(&self, k: usize, a: P2, b: P2) -> bool {
        let (lo, hi) = self.fat_boxes[k];
        segment_hits_box(a, b, lo, hi) && self.obstacle_blocks(k, a, b)
    }

    /// True when an obstacle k with `member[k]` blocks a→b (the broad phase picks the candidates, so
    /// this costs about what `segment_free` does, however many members there are).
    #[inline]
    pub fn member_blocks(&self, a: P2, b: P2, member: &[bool]) -> bool {
        self.any_candidate(a, b, |k| member[k] && self.obstacle_blocks(k, a, b))
    }

    /// Calls `f` with each obstacle whose inflated box meets segment a→b; stops when `f` returns true.
    #[inline]
    fn any_candidate(&self, a: P2, b: P2, mut f: impl FnMut(usize) -> bool) -> bool {
        let ray = SegmentRay::new(a, b);
        if let Some(grid) = &self.grid {
            let fat = &self.fat_boxes;
            let hit = grid.walk(a, b, |k| {
                let (lo, hi) = fat[k as usize];
                ray.hits(lo, hi) && f(k as usize)
            });
            if let Some(h) = hit {
                return h;
            }
        }
        match &self.bvh {
            Some(bvh) => {
                let check = |node: &parry2d_f64::partitioning::BvhNode| {
                    let (lo, hi) = (node.mins(), node.maxs());
                    ray.hits(P2::new(lo.x, lo.y), P2::new(hi.x, hi.y))
                };
                for k in bvh.leaves(check) {
                    if f(k as usize) {
                        return true;
                    }
                }
                false
            }
            None => {
                for (k, (lo, hi)) in self.fat_boxes.iter().enumerate() {
                    if ray.hits(*lo, *hi) && f(k) {
                        return true;
                    }
                }
                false
            }
        }
    }

    /// True when a point robot is tested against the union of the obstacles (`crate::contact`); a
    /// robot radius above the tolerance inflates touching obstacles into overlapping ones instead.
    #[inline]
    fn point_robot(&self) -> bool {
        self.radius <= self.tol
    }

    /// True when the robot can move along a→b: in bounds and never inside an obstacle or (point robot)
    /// inside the union of touching obstacles and the outside of the bounds.
    #[inline]
    pub fn segment_free(&self, a: P2, b: P2) -> bool {
        if !(self.in_bounds(a) && self.in_bounds(b)) {
            return false;
        }
        if !self.point_robot() {
            return !self.any_candidate(a, b, |k| self.obstacle_blocks(k, a, b));
        }
        UNION.with(|u| {
            let u = &mut *u.borrow_mut();
            !(self.collect_contacts(a, b, &mut u.contacts)
                || contact::union_covers(&self.obstacles, self.bounds, a, b, self.tol, u))
        })
    }

    /// Point robot: true when an obstacle blocks a→b on its own; otherwise `contacts` gets (once each,
    /// ascending) the obstacles within `tol` of the segment.
    fn collect_contacts(&self, a: P2, b: P2, contacts: &mut Vec<usize>) -> bool {
        contacts.clear();
        let blocked = self.any_candidate(a, b, |k| {
            if self.obstacle_blocks(k, a, b) {
                return true;
            }
            if !contacts.contains(&k) && contact::near_segment(&self.obstacles[k], a, b, self.tol) {
                contacts.push(k);
            }
            false
        });
        contacts.sort_unstable();
        blocked
    }

    /// Point robot, a→b in bounds and entering no obstacle alone: the touching obstacles whose union
    /// (with the outside of the bounds) covers a piece of it, or `None` when it is free.
    fn union_contacts(&self, a: P2, b: P2) -> Option<Vec<usize>> {
        if !(self.point_robot() && self.in_bounds(a) && self.in_bounds(b)) {
            return None;
        }
        UNION.with(|u| {
            let u = &mut *u.borrow_mut();
            let blocked = self.collect_contacts(a, b, &mut u.contacts);
            (!blocked && contact::union_covers(&self.obstacles, self.bounds, a, b, self.tol, u))
                .then(|| u.contacts.clone())
        })
    }

    /// True when the robot fits at p.
    #[inline]
    pub fn point_free(&self, p: P2) -> bool {
        self.segment_free(p, p)
    }

    /// The obstacle to detour around for a blocked segment: among those blocking a→b, the one whose
    /// bounding box is nearest to a (ties: lowest index); when only a union of touching obstacles
    /// blocks it, the nearest of those. `None` when no obstacle blocks it.
    pub fn blocking_obstacle(&self, a: P2, b: P2) -> Option<usize> {
        let mut best: Option<(f64, usize)> = None;
        self.any_candidate(a, b, |k| {
            if self.obstacle_blocks(k, a, b) {
                let d = dist2_point_box(a, self.boxes[k].0, self.boxes[k].1);
                if best.map_or(true, |(bd, bk)| d < bd || (d == bd && k < bk)) {
                    best = Some((d, k));
                }
            }
            false
        });
        if best.is_none() {
            // Blocked only by a union of touching obstacles: detour around the contact nearest a.
            for k in self.union_contacts(a, b).unwrap_or_default() {
                let d = dist2_point_box(a, self.boxes[k].0, self.boxes[k].1);
                if best.map_or(true, |(bd, bk)| d < bd || (d == bd && k < bk)) {
                    best = Some((d, k));
                }
            }
        }
        best.map(|(_, k)| k)
    }

    /// The obstacle whose bounding box is nearest to p (ties: lowest index).
    pub fn nearest_obstacle(&self, p: P2) -> Option<usize> {
        let mut best: Option<(f64, usize)> = None;
        for (k, (lo, hi)) in self.boxes.iter().enumerate() {
            let d = dist2_point_box(p, *lo, *hi);
            if best.map_or(true, |(bd, _)| d < bd) {
                best = Some((d, k));
            }
        }
        best.map(|(_, k)| k)
    }

    /// How far (workspace units) a segment's end may sit off a corner edge's line and still count as
    /// along it in the tangent rule: twice the corners' push-out margin.
    #[inline]
    pub fn corner_slack(&self) -> f64 {
        2.0 * MARGIN_REL * self.diag
    }

    /// Every obstacle's free expanded corners, obstacle by obstacle (global roadmap nodes).
    #[inline]
    pub fn corners(&self) -> &[Corner] {
        &self.corners
    }

    /// Obstacle k's free expanded corners (its detour vertices, with their edge directions).
    #[inline]
    pub fn obstacle_corners(&self, k: usize) -> &[Corner] {
        &self.corners[self.corner_start[k]..self.corner_start[k + 1]]
    }

    /// Number of segments of `path` the robot cannot traverse (the feasibility term of Eq. 1).
    pub fn count_infeasible(&self, path: &[P2]) -> usize {
        path.windows(2)
            .filter(|w| !self.segment_free(w[0], w[1]))
            .count()
    }

    /// Smallest distance between the robot's disc along `path` and any obstacle (parry distance
    /// queries), i.e. centre-line distance minus the robot radius; +inf without obstacles.
    pub fn clearance(&self, path: &[P2]) -> f64 {
        let mut best = f64::INFINITY;
        for w in path.windows(2) {
            let seg = Segment::new(Vector::new(w[0].x, w[0].y), Vector::new(w[1].x, w[1].y));
            for (k, shape) in self.obstacles.iter().enumerate() {
                let d = match &self.parry_shapes[k] {
                    Some((pose, s)) => query::distance(&Pose2::IDENTITY, &seg, pose, s.as_ref())
                        .map(|r| r.distance)
                        .unwrap_or_else(|_| shape.distance_to_segment(w[0], w[1])),
                    None => match shape {
                        Shape::Simple { pts } => dist_segment_polygon(w[0], w[1], pts),
                        _ => shape.distance_to_segment(w[0], w[1]),
                    },
                };
                best = best.min(d - self.radius);
            }
        }
        best
    }
}

/// The parry shape of an obstacle, placed by its pose; simple polygons have no convex parry shape.
fn to_parry(shape: &Shape) -> Option<(Pose2, SharedShape)> {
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

    fn env_with(obstacles: Vec<Shape>, r: f64) -> Environment {
        Environment::new([0.0, 0.0, 100.0, 100.0], obstacles, r).unwrap()
    }

    fn random_rects(n: usize, seed: u64) -> Vec<Shape> {
        let mut s = Stream::new(seed, 0, 0, 9);
        (0..n)
            .map(|_| {
                let x = s.range(0.0, 95.0);
                let y = s.range(0.0, 95.0);
                let w = s.range(0.5, 5.0);
                Shape::rect(P2::new(x, y), P2::new(x + w, y + w)).unwrap()
            })
            .collect()
    }

    #[test]
    fn bvh_and_linear_broad_phase_agree() {
        let obs = random_rects(200, 3);
        let with_tree = env_with(obs.clone(), 0.0);
        assert!(with_tree.bvh.is_some());
        let mut s = Stream::new(4, 0, 0, 0);
        for _ in 0..2000 {
            let a = P2::new(s.range(0.0, 100.0), s.range(0.0, 100.0));
            let b = P2::new(s.range(0.0, 100.0), s.range(0.0, 100.0));
            let brute = (0..obs.len()).any(|k| with_tree.obstacle_blocks(k, a, b));
            assert_eq!(with_tree.segment_free(a, b), !brute);
        }
    }

    #[test]
    fn grid_walk_agrees_with_brute_force_on_awkward_segments() {
        let obs = random_rects(1000, 8);
        let env = env_with(obs.clone(), 0.0);
        assert!(env.grid.is_some());
        let brute_blocker = |a: P2, b: P2| {
            let mut best: Option<(f64, usize)> = None;
            for k in 0..obs.len() {
                if env.obstacle_blocks(k, a, b) {
                    let d = dist2_point_box(a, env.boxes[k].0, env.boxes[k].1);
                    if best.map_or(true, |(bd, _)| d < bd) {
                        best = Some((d, k));
                    }
                }
            }
            best.map(|(_, k)| k)
        };
        let mut s = Stream::new(9, 0, 0, 0);
        let cell = env.grid.as_ref().unwrap().cell;
        for i in 0..4000 {
            let mut a = P2::new(s.range(0.0, 100.0), s.range(0.0, 100.0));
            let mut b = P2::new(s.range(0.0, 100.0), s.range(0.0, 100.0));
            match i % 4 {
                1 => b.y = a.y, // horizontal
                2 => b.x = a.x, // vertical
                3 => {
                    // Through grid corners exactly: a diagonal from a cell corner.
                    a = P2::new((a.x / cell).floor() * cell, (a.y / cell).floor() * cell);
                    let d = s.range(1.0, 30.0);
                    b = P2::new((a.x + d).min(100.0), (a.y + d).min(100.0));
                }
                _ => {}
            }
            let brute = (0..obs.len()).any(|k| env.obstacle_blocks(k, a, b));
            assert_eq!(env.segment_free(a, b), !brute, "{a:?} {b:?}");
            assert_eq!(env.blocking_obstacle(a, b), brute_blocker(a, b));
        }
    }

    #[test]
    fn narrow_phase_agrees_with_parry_away_from_contact() {
        // parry's distance query is the independent judge; skip near-grazing cases.
        let shapes = vec![
            Shape::rect(P2::new(20.0, 20.0), P2::new(40.0, 50.0)).unwrap(),
            Shape::circle(P2::new(70.0, 30.0), 12.0).unwrap(),
            Shape::polygon(&[
                P2::new(50.0, 60.0),
                P2::new(80.0, 65.0),
                P2::new(60.0, 90.0),
            ])
            .unwrap(),
        ];
        for r in [0.0, 2.5] {
            let env = env_with(shapes.clone(), r);
            let mut s = Stream::new(5, 0, 0, 0);
            let mut checked = 0;
            for _ in 0..5000 {
                let a = env.clamp(P2::new(s.range(0.0, 100.0), s.range(0.0, 100.0)));
                let b = env.clamp(P2::new(s.range(0.0, 100.0), s.range(0.0, 100.0)));
                let seg = Segment::new(Vector::new(a.x, a.y), Vector::new(b.x, b.y));
                for k in 0..shapes.len() {
                    let (pose, sh) = env.parry_shapes[k].as_ref().unwrap();
                    let d = query::distance(&Pose2::IDENTITY, &seg, pose, sh.as_ref())
                        .unwrap()
                        .distance;
                    if r == 0.0 {
                        if d > 1e-6 {
                            assert!(!env.obstacle_blocks(k, a, b));
                            checked += 1;
                        }
                    } else if (d - r).abs() > 1e-6 {
                        assert_eq!(env.obstacle_blocks(k, a, b), d < r, "{a:?} {b:?} {k}");
                        checked += 1;
                    }
                }
            }
            assert!(checked > 5000);
        }
    }

    #[test]
    fn detour_vertices_are_free_and_endpoints_checked() {
        let env = env_with(
            vec![
                Shape::rect(P2::new(10.0, 10.0), P2::new(30.0, 30.0)).unwrap(),
                Shape::rect(P2::new(25.0, 25.0), P2::new(45.0, 45.0)).unwrap(),
            ],
            1.0,
        );
        // Corner (30,30)+ of the first square lies inside the second: dropped.
        assert_eq!(env.obstacle_corners(0).len(), 3);
        for c in env.obstacle_corners(0) {
            assert!(env.point_free(c.p));
        }
        assert!(env
            .check_endpoint(P2::new(20.0, 20.0), "start")
            .unwrap_err()
            .contains("inside obstacle 0"));
        assert!(env
            .check_endpoint(P2::new(0.5, 50.0), "goal")
            .unwrap_err()
            .contains("outside the bounds"));
        assert!(env.check_endpoint(P2::new(5.0, 50.0), "goal").is_ok());
        let c = env.clearance(&[P2::new(5.0, 50.0), P2::new(5.0, 60.0)]);
        assert!((c - (((5.0f64).powi(2) + 20.0f64.powi(2)).sqrt() - 1.0)).abs() < 1e-9);
    }
}
