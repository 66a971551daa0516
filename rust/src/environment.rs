//! The workspace: bounds, obstacles and robot radius, built once per plan (paper Fig. 1).
//!
//! Twin: `gapath_rs.reference.environment`.
//!
//! Collision queries ask [`crate::broad_phase`] for the obstacles whose padded boxes a segment meets,
//! then decide with the closed-form tests of [`crate::geometry`] and, for a point robot, the union
//! test of [`crate::contact`]. The clearance queries are in [`crate::clearance`], the tests of
//! driven pieces (arcs, footprints) in [`crate::driving`], the roadmap in [`crate::roadmap`].

use std::cell::RefCell;
use std::collections::HashMap;
use std::hash::BuildHasherDefault;
use std::sync::atomic::{AtomicU32, AtomicU64, Ordering::Relaxed};
use std::sync::OnceLock;

use parry2d_f64::math::Pose2;
use parry2d_f64::shape::SharedShape;

use crate::broad_phase::{to_parry, BroadPhase, CornerGrid};
use crate::contact;
use crate::edge_grid::{EdgeGrid, EDGE_GRID_MIN};
use crate::exact_paths::ExactPaths;
use crate::footprint::Footprint;
use crate::geometry::{Corner, Shape, P2, TOL_REL};
use crate::memo::{remembered, Fx, Remembered};
use crate::tolerance::tolerance_problem;

/// A point robot's detour vertices sit this far (relative to the workspace diagonal) outside the
/// obstacles (see [`corner_offset`]); drivable fillets keep the same margin.
pub const MARGIN_REL: f64 = 1e-6;

/// How far the roadmap's corners sit from their obstacles (workspace units): a disc robot's
/// exactly on its clearance boundary (a disc may pass a gap exactly 2r wide touching both walls,
/// as the union predicate allows), a point robot's `MARGIN_REL` of the diagonal out (an exact
/// corner would sit on a double corner, which a path may visit but not cross).
pub fn corner_offset(radius: f64, diag: f64) -> f64 {
    if radius > 0.0 {
        radius
    } else {
        MARGIN_REL * diag
    }
}
/// A corner's roadmap edges in three runs, each ascending: those with the corner's obstacle on
/// their right, on both sides (along it), on their left.
pub(crate) struct CornerEdges {
    pub(crate) edges: Box<[Edge]>,
    /// Where the edges on both sides start…
    pub(crate) both: u32,
    /// …and those on the left only.
    pub(crate) left: u32,
}

impl CornerEdges {
    /// True when one of the edges leads to corner j.
    pub(crate) fn holds(&self, j: u32) -> bool {
        let (both, left) = (self.both as usize, self.left as usize);
        let runs = [
            &self.edges[..both],
            &self.edges[both..left],
            &self.edges[left..],
        ];
        runs.iter()
            .any(|r| r.binary_search_by_key(&j, |e| e.to).is_ok())
    }
}

/// A roadmap edge from a corner: the corner it leads to, and its length (workspace units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Edge {
    pub to: u32,
    pub len: f64,
}

/// The most segment tests a thread remembers (under 1 MB; a plan in the paper's scenarios tests
/// about 3 000 segments).
pub(crate) const SEEN_MAX: usize = 1 << 14;

thread_local! {
    /// Segment tests met before (`Environment::segment_free_seen`), by their end points' bits.
    static SEEN: RefCell<Remembered<[u64; 4], bool>> = RefCell::new(Remembered::new(SEEN_MAX));
}

/// A fresh id per environment built (never reused: a thread's `Remembered` answers cannot be
/// mistaken for another environment's).
static NEXT_ID: AtomicU64 = AtomicU64::new(1);

/// For each shape, the index of the first one identical to it (±0 counted equal).
fn originals(shapes: &[Shape]) -> Vec<usize> {
    // Fixed-size keys for rectangles and discs: no allocation per obstacle (100 000 of them).
    #[derive(Hash, PartialEq, Eq)]
    enum Key {
        Rect([u64; 4]),
        Circle([u64; 3]),
        Polygon(Vec<u64>),
    }
    let bits = |x: f64| (x + 0.0).to_bits(); // -0.0 + 0.0 is +0.0
    let key = |s: &Shape| match s {
        Shape::Rect { min, max } => Key::Rect([bits(min.x), bits(min.y), bits(max.x), bits(max.y)]),
        Shape::Circle { center, radius } => {
            Key::Circle([bits(center.x), bits(center.y), bits(*radius)])
        }
        Shape::Convex { pts, .. } | Shape::Simple { pts } => {
            Key::Polygon(pts.iter().flat_map(|p| [bits(p.x), bits(p.y)]).collect())
        }
    };
    let mut first: HashMap<Key, usize, BuildHasherDefault<Fx>> =
        HashMap::with_capacity_and_hasher(shapes.len(), Default::default());
    shapes
        .iter()
        .enumerate()
        .map(|(k, s)| *first.entry(key(s)).or_insert(k))
        .collect()
}

/// Up to this many corners, each corner's roadmap edges are kept once computed, so that later
/// queries on the same environment (a `Workspace`) expand a corner by its list, not by all corners.
pub const ROADMAP_CACHE_MAX: usize = 20_000;

/// Most pieces per segment of the clearance shortfall's quadrature.
pub const SHORTFALL_MAX_PIECES: usize = 64;

/// The error of an environment build cut short by its `halted` (see
/// [`Environment::with_clearances_until`]).
pub const BUILD_HALTED: &str = "the time limit passed while the environment was being built";

/// [`BUILD_HALTED`], after giving what a halted build had made to a thread of its own to free: a
/// half-built environment of 100 000 obstacles takes tens of milliseconds to free, which would
/// otherwise come after its time limit.
pub fn give_up<T: Send + 'static>(built: T) -> String {
    // Should the thread not start, the closure (and `built`) is freed here instead.
    let _ = std::thread::Builder::new()
        .name("gapath-free".into())
        .spawn(move || drop(built));
    BUILD_HALTED.to_string()
}
/// A build asks `halted` once per this many obstacles.
const HALT_EVERY: usize = 64;

/// Obstacles whose inflated boxes overlap form one blob that detours go around; the blob of an
/// obstacle is listed in breadth-first order from it, up to this many members.
pub const BLOB_MAX: usize = 128;

thread_local! {
    static SCRATCH: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
    static UNION: RefCell<contact::Scratch> = RefCell::new(contact::Scratch::default());
}

/// A number for a message, to 12 significant digits: 30.2, not 30.200000000000003 (the float
/// noise of 604 * 0.05). The twin of the reference's `num` (Python's `{:.12g}`).
pub fn fmt_num(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let rounded: f64 = format!("{x:.11e}").parse().unwrap_or(x);
    if rounded == rounded.trunc() && rounded.abs() < 1e15 {
        format!("{}", rounded as i64)
    } else {
        format!("{rounded}")
    }
}

/// `(x, y)` for a message.
pub fn fmt_point(p: P2) -> String {
    format!("({}, {})", fmt_num(p.x), fmt_num(p.y))
}

/// Bounds, obstacles and robot radius, with the derived tolerance and the broad-phase tree.
pub struct Environment {
    /// Unique per environment built (see `segment_free_seen`).
    id: u64,
    /// `[xmin, ymin, xmax, ymax]`.
    pub bounds: [f64; 4],
    pub obstacles: Vec<Shape>,
    /// The clearance every segment must keep: robot radius + safety margin, workspace units.
    pub radius: f64,
    /// The robot's radius alone (what `clearance` is measured from), workspace units.
    pub robot_radius: f64,
    /// Hard extra distance from obstacles, workspace units (`radius - robot_radius`).
    pub safety_margin: f64,
    /// Soft: clearances below this are penalised by the fitness (0: off), workspace units.
    pub preferred_clearance: f64,
    /// The robot's footprint, inset by `tol` (touching allowed), checked along the drivable
    /// pieces beside the disc (`crate::footprint`; `None`: the disc alone).
    pub footprint: Option<Footprint>,
    /// Workspace diagonal, the length scale of every relative constant.
    pub diag: f64,
    /// Grazing tolerance `TOL_REL * diag`.
    pub tol: f64,
    /// The obstacles' boxes padded by radius + tol, with the grid and tree over them.
    pub(crate) broad: BroadPhase,
    /// For each obstacle, the first one identical to it (itself unless it repeats an earlier one).
    /// Repeats block exactly what their original does: the broad phase leaves them out, and they
    /// have no corners of their own.
    pub original: Vec<usize>,
    /// Every obstacle's expanded corners that are themselves free, obstacle by obstacle: the nodes of
    /// the blob detours and of the global roadmap.
    pub(crate) corners: Vec<Corner>,
    /// Roadmap edges, corner by corner, computed on first use and kept (`roadmap_neighbours`):
    /// only when there are at most `ROADMAP_CACHE_MAX` corners (memory grows with the edges).
    pub(crate) roadmap_edges: Vec<OnceLock<CornerEdges>>,
    /// The corners in grid cells, for the roadmap search's start (built on first use).
    corner_grid: OnceLock<CornerGrid>,
    /// Another engine's exact shortest paths here, asked before the roadmap (`set_exact`).
    exact: OnceLock<Box<dyn ExactPaths>>,
    /// This workspace with `preferred_clearance` as a hard margin (method ours's second seed),
    /// built on first use and kept, so its roadmap edges are cached across plans (`wide`).
    wide: OnceLock<Option<Box<Environment>>>,
    /// How many corners' rings closed, and how many fell back to the plain scan (open space).
    pub(crate) ring_outcomes: [AtomicU32; 2],
    /// Obstacle k's corners are `corners[corner_start[k]..corner_start[k + 1]]`.
    corner_start: Vec<usize>,
    /// The obstacle of each corner.
    pub(crate) corner_owner: Vec<u32>,
    /// Per obstacle, its blob in breadth-first order (itself first).
    blobs: Vec<Vec<usize>>,
    pub(crate) parry_shapes: Vec<Option<(Pose2, SharedShape)>>,
    /// Per obstacle, the grid over its edges when it is a simple polygon of at least
    /// `EDGE_GRID_MIN` points (its segment tests then visit the edges near the segment only).
    edge_grids: Vec<Option<EdgeGrid>>,
}

/// The checks of a workspace's bounds, robot radius and margins (errors name the field): its
/// diagonal and its tolerance (`TOL_REL` of the diagonal).
fn check_workspace(
    bounds: [f64; 4],
    robot_radius: f64,
    safety_margin: f64,
    preferred_clearance: f64,
) -> Result<(f64, f64), String> {
    for (name, v) in [
        ("safety_margin", safety_margin),
        ("preferred_clearance", preferred_clearance),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(format!("{name}: must be finite and >= 0, got {v}"));
        }
    }
    if bounds.iter().any(|v| !v.is_finite()) {
        return Err(format!("bounds: must be finite, got {bounds:?}"));
    }
    if !(bounds[2] > bounds[0] && bounds[3] > bounds[1]) {
        return Err(format!(
            "bounds: need xmax > xmin and ymax > ymin, got {bounds:?}"
        ));
    }
    if !(robot_radius.is_finite() && robot_radius >= 0.0) {
        return Err(format!(
            "robot_radius: must be finite and >= 0, got {robot_radius}"
        ));
    }
    let w = bounds[2] - bounds[0];
    let h = bounds[3] - bounds[1];
    if 2.0 * robot_radius >= w.min(h) {
        return Err(format!(
            "robot_radius: {robot_radius} does not fit in the bounds {bounds:?}"
        ));
    }
    let diag = (w * w + h * h).sqrt();
    let tol = TOL_REL * diag;
    if !(diag.is_finite() && tol > 0.0) {
        return Err(format!(
                "bounds: {bounds:?} span too much for floating point (diagonal {diag:?}, tolerance {tol:?})"
            ));
    }
    Ok((diag, tol))
}

impl Environment {
    /// Builds the environment for a robot of `radius` without margins; errors name what is wrong.
    pub fn new(
        bounds: [f64; 4],
        obstacles: Vec<Shape>,
        radius: f64,
    ) -> Result<Environment, String> {
        Environment::with_clearances(bounds, obstacles, radius, 0.0, 0.0)
    }

    /// Builds the environment for a robot of `robot_radius` that must keep `safety_margin` from
    /// every obstacle and the bounds, and prefers `preferred_clearance` (workspace units).
    pub fn with_clearances(
        bounds: [f64; 4],
        obstacles: Vec<Shape>,
        robot_radius: f64,
        safety_margin: f64,
        preferred_clearance: f64,
    ) -> Result<Environment, String> {
        Environment::with_clearances_until(
            bounds,
            obstacles,
            robot_radius,
            safety_margin,
            preferred_clearance,
            &|| false,
        )
    }

    /// [`Environment::with_clearances`], giving up with the error [`BUILD_HALTED`] as soon as
    /// `halted` says so (asked every `HALT_EVERY` obstacles while corners and blobs are made: a
    /// run's time limit).
    pub fn with_clearances_until(
        bounds: [f64; 4],
        obstacles: Vec<Shape>,
        robot_radius: f64,
        safety_margin: f64,
        preferred_clearance: f64,
        halted: &dyn Fn() -> bool,
    ) -> Result<Environment, String> {
        let (diag, tol) =
            check_workspace(bounds, robot_radius, safety_margin, preferred_clearance)?;
        let radius = robot_radius + safety_margin;
        for k in 0..obstacles.len() {
            if k % HALT_EVERY == 0 && halted() {
                return Err(give_up(obstacles));
            }
            if let Some(problem) = tolerance_problem(&obstacles[k], tol) {
                return Err(format!("obstacles[{k}]: {problem}"));
            }
        }
        // Between the phases too: none is long, but together they are (100 000 obstacles).
        if halted() {
            return Err(give_up(obstacles));
        }
        let original = originals(&obstacles);
        let ids: Vec<usize> = (0..obstacles.len()).filter(|&k| original[k] == k).collect();
        if halted() {
            return Err(give_up((obstacles, original, ids)));
        }
        let broad = BroadPhase::new(&obstacles, bounds, radius + tol, ids);
        if halted() {
            return Err(give_up((obstacles, original, broad)));
        }
        let parry_shapes = obstacles.iter().map(to_parry).collect();
        let edge_grids = obstacles
            .iter()
            .enumerate()
            .map(|(k, s)| match s {
                Shape::Simple { pts } if pts.len() >= EDGE_GRID_MIN && original[k] == k => {
                    Some(EdgeGrid::new(pts))
                }
                _ => None,
            })
            .collect();
        let env = Environment {
            id: NEXT_ID.fetch_add(1, Relaxed),
            bounds,
            obstacles,
            radius,
            robot_radius,
            safety_margin,
            preferred_clearance,
            footprint: None,
            diag,
            tol,
            broad,
            original,
            corners: Vec::new(),
            roadmap_edges: Vec::new(),
            corner_grid: OnceLock::new(),
            exact: OnceLock::new(),
            wide: OnceLock::new(),
            ring_outcomes: [AtomicU32::new(0), AtomicU32::new(0)],
            corner_start: Vec::new(),
            corner_owner: Vec::new(),
            blobs: Vec::new(),
            parry_shapes,
            edge_grids,
        };
        let mut env = env.with_free_corners(halted)?;
        if halted() {
            return Err(give_up(env));
        }
        match env.make_blobs(halted) {
            Ok(blobs) => env.blobs = blobs,
            Err(rings) => return Err(give_up((env, rings))),
        }
        Ok(env)
    }

    /// This environment with its free expanded corners (and a cache slot for each one's roadmap
    /// edges when they are few enough), or the time limit's error.
    fn with_free_corners(mut self, halted: &dyn Fn() -> bool) -> Result<Environment, String> {
        let radius = self.radius;
        let e = corner_offset(radius, self.diag);
        let mut free_corners: Vec<Vec<Corner>> = Vec::with_capacity(self.obstacles.len());
        for k in 0..self.obstacles.len() {
            if k % HALT_EVERY == 0 && halted() {
                return Err(give_up((self, free_corners)));
            }
            free_corners.push(if self.original[k] != k {
                Vec::new()
            } else {
                // One polygon of 100 000 points has as many corners: the clock is asked among them.
                let mut kept = Vec::new();
                for (i, c) in self.obstacles[k]
                    .expanded_corners(e, radius > 0.0)
                    .into_iter()
                    .enumerate()
                {
                    if i % (16 * HALT_EVERY) == 16 * HALT_EVERY - 1 && halted() {
                        return Err(give_up((self, free_corners)));
                    }
                    if self.point_free(c.p) {
                        kept.push(c);
                    }
                }
                kept
            });
        }
        self.corner_start = std::iter::once(0)
            .chain(free_corners.iter().scan(0, |n, cs| {
                *n += cs.len();
                Some(*n)
            }))
            .collect();
        self.corner_owner = (free_corners.iter().enumerate())
            .flat_map(|(k, cs)| std::iter::repeat(k as u32).take(cs.len()))
            .collect();
        self.corners = free_corners.into_iter().flatten().collect();
        if self.corners.len() <= ROADMAP_CACHE_MAX {
            self.roadmap_edges = (0..self.corners.len()).map(|_| OnceLock::new()).collect();
        }
        Ok(self)
    }

    /// This environment with the robot's `footprint` (robot frame), kept inset by `tol`.
    pub fn with_footprint(mut self, footprint: Option<Footprint>) -> Self {
        self.footprint = footprint.map(|f| f.inset(self.tol));
        self
    }

    fn make_blobs(&self, halted: &dyn Fn() -> bool) -> Result<Vec<Vec<usize>>, Vec<Vec<usize>>> {
        let n = self.obstacles.len();
        let is_original = |k: usize| self.original[k] == k;
        let mut rings: Vec<Vec<usize>> = Vec::with_capacity(n);
        for k in 0..n {
            if k % HALT_EVERY == 0 && halted() {
                return Err(rings);
            }
            rings.push(if is_original(k) {
                self.broad.overlapping(k, BLOB_MAX)
            } else {
                Vec::new()
            });
        }
        let mut seen = vec![usize::MAX; n];
        let mut blobs: Vec<Vec<usize>> = Vec::with_capacity(n);
        for k in 0..n {
            if k % HALT_EVERY == 0 && halted() {
                rings.append(&mut blobs);
                return Err(rings);
            }
            if !is_original(k) {
                blobs.push(Vec::new()); // filled in below, from its original's
                continue;
            }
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
            blobs.push(order);
        }
        for k in 0..n {
            if !is_original(k) {
                blobs[k] = blobs[self.original[k]].clone();
            }
        }
        Ok(blobs)
    }

    /// The blob a detour around obstacle k goes around: k first, then the obstacles overlapping it,
    /// breadth first.
    #[inline]
    pub fn blob(&self, k: usize) -> &[usize] {
        &self.blobs[k]
    }

    /// "robot radius r", with " + safety margin m" when there is one (for messages).
    fn radius_note(&self) -> String {
        if self.safety_margin > 0.0 {
            format!(
                "robot radius {} + safety margin {}",
                fmt_num(self.robot_radius),
                fmt_num(self.safety_margin)
            )
        } else {
            format!("robot radius {}", fmt_num(self.radius))
        }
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
            let b = self.bounds.map(fmt_num).join(", ");
            return Err(format!(
                "{name}: {} is outside the bounds [{b}] (robot radius {})",
                fmt_point(p),
                fmt_num(self.robot_radius)
            ));
        }
        // The lowest blocking obstacle among the broad phase's candidates (an exact repeat has a
        // higher index than its original, so this is the lowest of all).
        let mut first: Option<usize> = None;
        self.broad.for_each_near(p, 0.0, |k| {
            if first.map_or(true, |f| k < f) && self.obstacle_blocks(k, p, p) {
                first = Some(k);
            }
        });
        if let Some(k) = first {
            return Err(format!(
                "{name}: {} lies inside obstacle {k} ({})",
                fmt_point(p),
                self.radius_note()
            ));
        }
        if let Some(ks) = self.union_contacts(p, p) {
            return Err(format!(
                "{name}: {} lies inside the union of the touching obstacles {ks:?} (and the outside of the bounds, if fewer than two)",
                fmt_point(p)
            ));
        }
        Ok(())
    }

    /// True when p keeps the robot inside the bounds (up to the tolerance; the safety margin is
    /// kept from obstacles, not from the bounds).
    #[inline]
    pub fn in_bounds(&self, p: P2) -> bool {
        let m = self.robot_radius - self.tol;
        p.x >= self.bounds[0] + m
            && p.x <= self.bounds[2] - m
            && p.y >= self.bounds[1] + m
            && p.y <= self.bounds[3] - m
    }

    /// Moves p to the nearest point of the region where the robot fits inside the bounds.
    #[inline]
    pub fn clamp(&self, p: P2) -> P2 {
        let r = self.robot_radius;
        P2::new(
            p.x.clamp(self.bounds[0] + r, self.bounds[2] - r),
            p.y.clamp(self.bounds[1] + r, self.bounds[3] - r),
        )
    }

    /// True when obstacle k blocks segment a→b (narrow phase only).
    #[inline]
    pub fn obstacle_blocks(&self, k: usize, a: P2, b: P2) -> bool {
        match (&self.obstacles[k], &self.edge_grids[k]) {
            (Shape::Simple { pts }, Some(g)) => {
                if self.radius > self.tol {
                    g.segment_nearer_than(a, b, pts, self.radius - self.tol)
                } else {
                    SCRATCH.with(|s| g.segment_enters(a, b, pts, self.tol, &mut s.borrow_mut()))
                }
            }
            (Shape::Simple { .. }, None) if self.radius <= self.tol => SCRATCH.with(|s| {
                self.obstacles[k].blocks_segment(a, b, self.radius, self.tol, &mut s.borrow_mut())
            }),
            (shape, _) => shape.blocks_segment(a, b, self.radius, self.tol, &mut Vec::new()),
        }
    }

    /// True when a→b comes within tol of obstacle k (`contact::near_segment`, through its edge
    /// grid when it has one).
    #[inline]
    fn near_segment(&self, k: usize, a: P2, b: P2) -> bool {
        match (&self.obstacles[k], &self.edge_grids[k]) {
            (Shape::Simple { pts }, Some(g)) => g.segment_within(a, b, pts, self.tol),
            (shape, _) => contact::near_segment(shape, a, b, self.tol),
        }
    }

    /// `obstacle_blocks` behind a bounding-box test (for loops over many obstacles).
    #[inline]
    pub fn obstacle_blocks_fast(&self, k: usize, a: P2, b: P2) -> bool {
        self.broad.may_touch(k, a, b) && self.obstacle_blocks(k, a, b)
    }

    /// True when an obstacle k with `member[k]` blocks a→b (the broad phase picks the candidates, so
    /// this costs about what `segment_free` does, however many members there are).
    #[inline]
    pub fn member_blocks(&self, a: P2, b: P2, member: &[bool]) -> bool {
        self.broad
            .any_candidate(a, b, |k| member[k] && self.obstacle_blocks(k, a, b))
    }

    /// True when a point robot is tested against the union of the obstacles (`crate::contact`); a
    /// robot radius above the tolerance inflates touching obstacles into overlapping ones instead.
    #[inline]
    pub fn point_robot(&self) -> bool {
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
            return !self
                .broad
                .any_candidate(a, b, |k| self.obstacle_blocks(k, a, b));
        }
        UNION.with(|u| {
            let u = &mut *u.borrow_mut();
            !(self.collect_contacts(a, b, &mut u.contacts)
                || contact::union_covers(&self.obstacles, self.bounds, a, b, self.tol, u))
        })
    }

    /// Point robot: true when an obstacle blocks a→b on its own; otherwise `contacts` gets (once each,
    /// ascending) the obstacles within `tol` of the segment.
    pub fn collect_contacts(&self, a: P2, b: P2, contacts: &mut Vec<usize>) -> bool {
        contacts.clear();
        let blocked = self.broad.any_candidate(a, b, |k| {
            if self.obstacle_blocks(k, a, b) {
                return true;
            }
            if !contacts.contains(&k) && self.near_segment(k, a, b) {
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

    /// This environment's id: unique among all environments built in the process (for results
    /// remembered per environment, as [`Environment::segment_free_seen`] does).
    #[inline]
    pub fn id(&self) -> u64 {
        self.id
    }

    /// [`Environment::segment_free`], remembered per thread: a GA tests the same segments again
    /// and again (a child keeps most of its parents' genes; a repair, the evaluation and the
    /// position update each test them), three in four of them in the paper's scenarios. The
    /// answer is the same; a segment costs one hash look-up the second time.
    pub fn segment_free_seen(&self, a: P2, b: P2) -> bool {
        let key = [a.x.to_bits(), a.y.to_bits(), b.x.to_bits(), b.y.to_bits()];
        remembered(&SEEN, self.id, key, || self.segment_free(a, b))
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
        self.broad.any_candidate(a, b, |k| {
            if self.obstacle_blocks(k, a, b) {
                let d = self.broad.box_dist2(k, a);
                if best.map_or(true, |(bd, bk)| d < bd || (d == bd && k < bk)) {
                    best = Some((d, k));
                }
            }
            false
        });
        if best.is_none() {
            // Blocked only by a union of touching obstacles: detour around the contact nearest a.
            for k in self.union_contacts(a, b).unwrap_or_default() {
                let d = self.broad.box_dist2(k, a);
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
        for k in 0..self.broad.boxes.len() {
            let d = self.broad.box_dist2(k, p);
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

    /// True when roadmap edges are cached (at most `ROADMAP_CACHE_MAX` corners, and some).
    #[inline]
    pub fn caches_roadmap(&self) -> bool {
        !self.roadmap_edges.is_empty()
    }

    /// The corners in the cells of a uniform grid (see `roadmap::roadmap_path_until`).
    pub fn corner_grid(&self) -> &CornerGrid {
        self.corner_grid.get_or_init(|| {
            let points: Vec<P2> = self.corners.iter().map(|c| c.p).collect();
            CornerGrid::new(&points, self.bounds)
        })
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
            .filter(|w| !self.segment_free_seen(w[0], w[1]))
            .count()
    }

    /// Lets `engine` answer this workspace's shortest paths before the roadmap (a grid map's
    /// exact engine: method ours's seed and repairs then turn exactly at the cells' corners).
    /// False when one was set already (it stays).
    pub fn set_exact(&self, engine: Box<dyn ExactPaths>) -> bool {
        self.exact.set(engine).is_ok()
    }

    /// The engine of [`Environment::set_exact`], if any.
    pub fn exact(&self) -> Option<&dyn ExactPaths> {
        self.exact.get().map(|e| e.as_ref())
    }

    /// This workspace keeping `preferred_clearance` as a hard margin (no drive, no traffic), built
    /// on the first call and kept; None when that workspace cannot be built. The same as
    /// `Environment::with_clearances(bounds, obstacles, robot_radius, preferred_clearance, 0)`
    /// each time, and its roadmap's edges stay cached.
    pub fn wide(&self) -> Option<&Environment> {
        self.wide
            .get_or_init(|| {
                Environment::with_clearances(
                    self.bounds,
                    self.obstacles.clone(),
                    self.robot_radius,
                    self.preferred_clearance,
                    0.0,
                )
                .ok()
                .map(Box::new)
            })
            .as_deref()
    }
}

#[cfg(test)]
pub(crate) mod tests;
