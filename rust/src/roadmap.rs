//! The global roadmap of method ours (not the paper's): the reduced visibility graph of every
//! obstacle's free expanded corner, which holds the Euclidean shortest path around polygons.
//! Its corner edges (found with ring shadows, cached, prepared in parallel), the A*-guided
//! Dijkstra that searches it (and, with the blob's corners, the paper's local graph of
//! `visibility`), and the shortest-path trees grown past a query's goal.
//!
//! Twin: `gapath_rs.reference.roadmap` (the plain search: edges tested one by one). The
//! shortcuts here (shadows, cached and prepared edges, lazy ends, the taut rule, rings of cells)
//! are each proved by a Rust test below to give what the plain computation gives.

use std::cell::RefCell;
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::sync::atomic::Ordering::Relaxed;
use std::sync::OnceLock;

use crate::broad_phase::CornerGrid;
use crate::config::never;
use crate::environment::{CornerEdges, Edge, Environment};
use crate::geometry::{dist, Corner, Shape, P2, TANGENT_EPS};
use crate::shadow::{self, Shadows};

/// Below this many corners a roadmap query's start gets no shadows: setting them up costs more
/// than the few segment tests they would spare (a 45-obstacle arena's queries take 3 µs).
const SHADOW_MIN_CORNERS: usize = 256;
/// A corner's rings give way to the plain scan once they have visited 1 / OPEN_SHARE of the
/// corners without closing (`Environment::corner_edges`).
const OPEN_SHARE: usize = 4;

/// The shadows around a point, cast by the obstacles of the corners met ring by ring of the corner
/// grid around it (each obstacle once; `crate::shadow`).
pub struct RingShadows<'e> {
    env: &'e Environment,
    pub shadows: Shadows,
    /// Per obstacle, `stamp` once met (a pooled vector: no clearing per use).
    marks: Vec<u32>,
    stamp: u32,
}

impl<'e> RingShadows<'e> {
    /// No shadows yet around p.
    pub fn new(env: &'e Environment, p: P2) -> Self {
        let pooled = MARKS.with(|m| m.borrow_mut().pop());
        let (mut marks, mut stamp, shadows) = match pooled {
            Some((marks, stamp, old)) => {
                (marks, stamp, Shadows::reuse(old, p, env.bounds, env.tol))
            }
            None => (Vec::new(), 0, Shadows::new(p, env.bounds, env.tol)),
        };
        stamp = stamp.wrapping_add(1);
        if stamp == 0 || marks.len() != env.obstacles.len() {
            marks.clear();
            marks.resize(env.obstacles.len(), 0);
            stamp = 1;
        }
        RingShadows {
            env,
            shadows,
            marks,
            stamp,
        }
    }

    /// Adds the shadows of the obstacles of `corners` not met before. (The seams between touching
    /// obstacles stay open: shadows of the rectangles straddling them closed the rings sooner,
    /// but cost more than that saved once a ring's closed cells are skipped.)
    pub fn meet(&mut self, corners: &[u32]) {
        let env = self.env;
        for &j in corners {
            let k = env.corner_owner[j as usize] as usize;
            if self.marks[k] != self.stamp {
                self.marks[k] = self.stamp;
                self.shadows.add(&env.obstacles[k]);
            }
        }
    }
}

impl Drop for RingShadows<'_> {
    fn drop(&mut self) {
        let marks = std::mem::take(&mut self.marks);
        let shadows = std::mem::replace(&mut self.shadows, Shadows::empty());
        MARKS.with(|m| m.borrow_mut().push((marks, self.stamp, shadows)));
    }
}

thread_local! {
    /// Obstacle marks of `RingShadows` no longer in use, with their last stamps (nested uses,
    /// a corner's edges found within a query, each get their own).
    static MARKS: RefCell<Vec<(Vec<u32>, u32, Shadows)>> = const { RefCell::new(Vec::new()) };
}

/// An entry of the search's open list: (estimate, node, pending, parent), popped smallest estimate
/// first, ties to the lowest node, then a tested entry before a pending one, then the lowest parent.
/// A pending entry's edge parent→node has not been tested yet (lazy ends, see [`search`]).
///
/// Packed in 16 bytes (the heap moves them often): the node in bits 33.., the pending flag in bit
/// 32, the parent in bits 0..32, so that comparing the packed word orders node, flag, parent.
#[derive(PartialEq)]
struct Open(f64, u64);

impl Open {
    #[inline]
    fn new(estimate: f64, node: usize, pending: bool, parent: usize) -> Open {
        // Nodes are corners of one environment: far below 2³¹ (its memory cap sees to that).
        debug_assert!(node < 1 << 31 && parent < 1 << 32);
        Open(
            estimate,
            ((node as u64) << 33) | (u64::from(pending) << 32) | (parent as u64),
        )
    }

    /// (node, pending, parent).
    #[inline]
    fn parts(&self) -> (usize, bool, usize) {
        (
            (self.1 >> 33) as usize,
            (self.1 >> 32) & 1 == 1,
            (self.1 & 0xFFFF_FFFF) as usize,
        )
    }
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        // Reversed: BinaryHeap is a max-heap.
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Dijkstra on the visibility graph of a, b and `corners` (nodes 0, 1, 2…), guided by the
/// straight-line distance to b (A*: the same shortest length, fewer nodes settled). Two nodes are
/// joined when `free` says the segment is; with `tangent_slack` (see `Corner::tangent`), only when
/// the segment is also tangent to the obstacle at each corner end (the reduced visibility graph: it
/// keeps every shortest path around the obstacles the corners belong to). Edges are tested lazily, only when they would
/// shorten the known distance to their end; ties go to the lowest node. Returns the corners to pass
/// between a and b (empty when a→b itself is free), or `None` when b cannot be reached or `halted`
/// (asked before each node is settled) says to give up.
pub fn shortest_path(
    a: P2,
    b: P2,
    corners: &[Corner],
    tangent_slack: Option<f64>,
    free: impl FnMut(P2, P2) -> bool,
    halted: &dyn Fn() -> bool,
) -> Option<Vec<P2>> {
    search(
        Query::new(a, b, corners, tangent_slack),
        free,
        halted,
        |_, _| None,
        Shortcuts::default(),
        None,
    )
}

/// [`shortest_path`], where `known(i, side)` may give corner i's edges with its obstacle on
/// `side`, found before (ascending; see `Environment::roadmap_neighbours`): a settled corner with
/// known edges relaxes only those (and the edge to b), without testing them again. The
/// relaxations, and so the path, are the same.
///
/// With `lazy_ends` (the global roadmap), the edges from a and those to b are tested only when
/// their entry is popped (lazy A*: the path stays a shortest one): a's edges to thousands of corners
/// would otherwise cost a segment test each, and most never lie on the path. With `nearby` as well
/// (the corners in grid cells), a's edges are even entered a ring of cells at a time, each ring only
/// once its smallest possible estimate (2·distance − |ab|) could be the next popped: the entries
/// popped, and their order, are those of entering them all at once (ties included: a ring waits
/// until every estimate it could hold is above the open list's smallest).
///
/// With `taut` (the global roadmap, whose nodes are every free corner), an edge that turns away
/// from the obstacle of the corner it leaves is not relaxed ([`Taut`]), nor one with that
/// obstacle on its other side (it doubles back: a path that does not touch the corner is
/// shorter): the same nodes settle with the same distances and parents.
fn search<'k>(
    q: Query,
    free: impl FnMut(P2, P2) -> bool,
    halted: &dyn Fn() -> bool,
    known: impl Fn(usize, i32) -> Option<&'k [Edge]>,
    shortcuts: Shortcuts,
    grow: Option<&mut Grow>,
) -> Option<Vec<P2>> {
    let n = q.corners.len() + 2;
    // The node marks and the open list are kept per thread: a query then costs what it visits,
    // not the clearing of one entry per corner (a nested search gets fresh ones).
    SEARCH.with(|cell| {
        let (mut guard, mut fresh);
        let scratch: &mut SearchScratch = match cell.try_borrow_mut() {
            Ok(g) => {
                guard = g;
                &mut guard
            }
            Err(_) => {
                fresh = SearchScratch::default();
                &mut fresh
            }
        };
        scratch.nodes.reset(n);
        scratch.open.clear();
        search_with(q, free, halted, known, shortcuts, grow, scratch)
    })
}

/// Per node of one search: the distance found, the node it came from and whether it is settled;
/// a node not stamped with this search's generation has the initial values (∞, none, no). One
/// record per node: a relaxation reads one cache line, not one per field.
#[derive(Default)]
struct Nodes {
    nodes: Vec<Node>,
    generation: u32,
}

#[derive(Clone, Copy)]
struct Node {
    d: f64,
    prev: u32,
    /// The generation that last touched the node, shifted left once; the low bit: settled.
    stamp: u32,
}

/// No node (the start's parent).
const NONE: u32 = u32::MAX;

impl Nodes {
    /// The interior points of the path found to the goal (node 1) back from it by the parents
    /// (`point`: node -> its point); None when the goal was not reached.
    fn path_to_goal(&self, point: impl Fn(usize) -> P2) -> Option<Vec<P2>> {
        if self.d(1) == f64::INFINITY {
            return None;
        }
        let mut seq = Vec::new();
        let mut i = self.prev(1);
        while i != 0 {
            seq.push(point(i));
            i = self.prev(i);
        }
        seq.reverse();
        Some(seq)
    }

    /// A new search over `n` nodes: every node back to its initial values.
    fn reset(&mut self, n: usize) {
        if self.nodes.len() < n {
            let blank = Node {
                d: f64::INFINITY,
                prev: NONE,
                stamp: 0,
            };
            self.nodes.resize(n, blank);
        }
        self.generation += 1;
        // Generations live in the stamps' upper 31 bits: once they run out, every stamp is cleared.
        if self.generation >= 1 << 31 {
            self.nodes.iter_mut().for_each(|x| x.stamp = 0);
            self.generation = 1;
        }
    }

    #[inline]
    fn fresh(&self, v: usize) -> bool {
        self.nodes[v].stamp >> 1 == self.generation
    }

    #[inline]
    fn touch(&mut self, v: usize) {
        if !self.fresh(v) {
            self.nodes[v] = Node {
                d: f64::INFINITY,
                prev: NONE,
                stamp: self.generation << 1,
            };
        }
    }

    #[inline]
    fn d(&self, v: usize) -> f64 {
        if self.fresh(v) {
            self.nodes[v].d
        } else {
            f64::INFINITY
        }
    }

    #[inline]
    fn done(&self, v: usize) -> bool {
        self.nodes[v].stamp == (self.generation << 1 | 1)
    }

    #[inline]
    fn set(&mut self, v: usize, d: f64, prev: usize) {
        self.touch(v);
        self.nodes[v].d = d;
        self.nodes[v].prev = prev as u32;
    }

    #[inline]
    fn settle(&mut self, v: usize) {
        self.touch(v);
        self.nodes[v].stamp |= 1;
    }

    #[inline]
    fn prev(&self, v: usize) -> usize {
        let p = if self.fresh(v) {
            self.nodes[v].prev
        } else {
            NONE
        };
        if p == NONE {
            usize::MAX
        } else {
            p as usize
        }
    }
}

#[derive(Default)]
struct SearchScratch {
    nodes: Nodes,
    open: BinaryHeap<Open>,
    cell_corners: Vec<u32>,
    goal_corners: Vec<u32>,
}

/// The shadows around a roadmap query's goal b ([`RingShadows`]), set up at the first
/// edge to b that is asked about and met ring by ring of the corner grid only as far as the
/// corners asked about (up to `GOAL_RINGS` rings, or until they close): an edge u→b they hide
/// gets no entry, which would only be popped to fail its segment test (the same entries succeed,
/// in the same order).
struct GoalShadows<'e, 'c> {
    /// The environment and its corner grid; none: no shadows (every edge to b gets its entry).
    on: Option<(&'e Environment, &'e CornerGrid)>,
    b: P2,
    shadows: Option<RingShadows<'e>>,
    ring: usize,
    cells: &'c mut Vec<u32>,
}

/// The most rings of cells around b whose obstacles cast [`GoalShadows`]: the nearest obstacles
/// cast the widest shadows, and meeting far rings costs more than the tests they spare.
const GOAL_RINGS: usize = 3;

impl<'e, 'c> GoalShadows<'e, 'c> {
    fn new(
        env: Option<&'e Environment>,
        grid: Option<&'e CornerGrid>,
        b: P2,
        cells: &'c mut Vec<u32>,
    ) -> Self {
        GoalShadows {
            on: env.zip(grid),
            b,
            shadows: None,
            ring: 0,
            cells,
        }
    }

    /// True when the shadows (met out to q's distance `len` from b) hide q from b.
    #[inline]
    fn hides(&mut self, q: P2, len: f64) -> bool {
        let Some((env, grid)) = self.on else {
            return false;
        };
        let sh = self
            .shadows
            .get_or_insert_with(|| RingShadows::new(env, self.b));
        while self.ring < GOAL_RINGS && grid.ring_distance(self.ring) < len {
            if self.ring >= 2 && sh.shadows.closed_beyond(grid.ring_distance(self.ring)) {
                self.ring = GOAL_RINGS;
                break;
            }
            self.cells.clear();
            if !grid.ring(self.b, self.ring, self.cells) {
                self.ring = GOAL_RINGS;
                break;
            }
            sh.meet(self.cells);
            self.ring += 1;
        }
        sh.shadows.hides(q, len)
    }
}

thread_local! {
    static SEARCH: RefCell<SearchScratch> = RefCell::new(SearchScratch::default());
}

/// [`search`] with its scratch.
fn search_with<'k>(
    q: Query,
    mut free: impl FnMut(P2, P2) -> bool,
    halted: &dyn Fn() -> bool,
    known: impl Fn(usize, i32) -> Option<&'k [Edge]>,
    shortcuts: Shortcuts,
    mut grow: Option<&mut Grow>,
    scratch: &mut SearchScratch,
) -> Option<Vec<P2>> {
    let (a, b, ab, corners, tangent_slack) = (q.a, q.b, q.ab, q.corners, q.tangent_slack);
    let (lazy_ends, taut, shade) = (shortcuts.lazy_ends, shortcuts.taut, shortcuts.shade);
    let (nodes, open) = (&mut scratch.nodes, &mut scratch.open);
    let (cell_corners, goal_corners) = (&mut scratch.cell_corners, &mut scratch.goal_corners);
    let nearby = shortcuts.nearby.filter(|_| lazy_ends);
    let n = corners.len() + 2;
    let point = |i: usize| match i {
        0 => a,
        1 => b,
        _ => corners[i - 2].p,
    };
    nodes.set(0, 0.0, usize::MAX);
    open.push(Open::new(ab, 0, false, 0));
    // a's shadows, from the obstacles of the rings entered, cast from ring SHADE_FROM on
    // (`StartRings`); the same entries succeed, in the same order.
    let shade = shade.filter(|_| nearby.is_some());
    // The goal's shadows only on a query longer than the start's unshaded rings: a repair's
    // short query ends before they would pay.
    let far = nearby.is_some_and(|g| ab > g.ring_distance(SHADE_FROM));
    let mut goal = GoalShadows::new(shade.filter(|_| far), nearby, b, goal_corners);
    let mut rings = nearby.map(|grid| StartRings {
        grid,
        shade,
        shadows: None,
        ring: 0,
        left: true,
    });
    loop {
        if let Some(r) = rings.as_mut() {
            r.enter(&q, nodes, open, cell_corners);
        }
        let Some(entry) = open.pop() else {
            break;
        };
        if grow.as_ref().is_some_and(|t| entry.0 > t.bound) {
            break; // every node left is farther than the tree's bound
        }
        let (u, pending, parent) = entry.parts();
        if nodes.done(u) {
            continue;
        }
        if pending {
            let (pp, pu) = (point(parent), point(u));
            if !free(pp, pu) {
                continue;
            }
            let g = nodes.d(parent) + dist(pp, pu);
            if g < nodes.d(u) {
                nodes.set(u, g, parent);
            }
        }
        if u == 1 {
            if grow.as_mut().map_or(true, |t| t.reach_goal()) {
                break;
            }
            nodes.settle(1); // grown past b: b is a leaf (not a corner), the search goes on
            continue;
        }
        if halted() {
            return None;
        }
        nodes.settle(u);
        if let (Some(t), true) = (grow.as_mut(), u >= 2) {
            if t.settle(u as u32 - 2, nodes.d(u), nodes.prev(u) as u32) {
                break;
            }
        }
        let pu = point(u);
        let taut = (taut && u >= 2)
            .then(|| Taut::at(corners, tangent_slack, u, point(nodes.prev(u)), pu))
            .flatten();
        // Relaxes u→v; `known`: the length of v's edge when it is one of u's known edges
        // (tangent and free already).
        let mut relax = |v: usize, known: Option<f64>| {
            if nodes.done(v) {
                return;
            }
            let pv = point(v);
            let len = known.unwrap_or_else(|| dist(pu, pv));
            let nd = nodes.d(u) + len;
            if nd >= nodes.d(v) || taut.as_ref().is_some_and(|t| t.slack_turn(pu, pv, len)) {
                return;
            }
            if known.is_none() {
                if !tangent_ends(corners, tangent_slack, u, v, pu, pv, len) {
                    return;
                }
                if v >= 2
                    && taut
                        .as_ref()
                        .is_some_and(|t| t.doubles_back(&corners[u - 2], pu, pv, len))
                {
                    return; // what a cached list's side leaves out (`Environment::roadmap_neighbours`)
                }
                if lazy_ends && (u == 0 || v == 1) {
                    if v == 1 && u != 0 && goal.hides(pu, len) {
                        return; // its entry would only be popped to fail its test
                    }
                    open.push(Open::new(nd + dist(pv, b), v, true, u));
                    return;
                }
                if !free(pu, pv) {
                    return;
                }
            }
            nodes.set(v, nd, u);
            open.push(Open::new(nd + dist(pv, b), v, false, 0));
        };
        // Bending at u, a shortest path keeps u's obstacle on the side it came in with: only
        // the edges with it there (with no bend to follow, both sides').
        let side = taut.as_ref().map(|t| if t.side > 0.0 { 1 } else { -1 });
        let by_rings = u == 0 && nearby.is_some(); // a's corners: by rings, above
        if !relax_edges(u, n, side, by_rings, &known, halted, &mut relax) {
            return None;
        }
    }
    nodes.path_to_goal(point)
}

/// Relaxes node u's edges with `relax(v, known length)`: the goal and u's known (cached) edges on
/// the `side` a shortest path may leave by (both without one), else every node but a, unless
/// `by_rings` (a's corners come by rings). False when `halted` says so among the nodes (without
/// cached edges one node tries every corner: 400 000 of them take milliseconds).
fn relax_edges<'k>(
    u: usize,
    n: usize,
    side: Option<i32>,
    by_rings: bool,
    known: &impl Fn(usize, i32) -> Option<&'k [Edge]>,
    halted: &dyn Fn() -> bool,
    relax: &mut impl FnMut(usize, Option<f64>),
) -> bool {
    let sides: &[i32] = match side {
        Some(1) => &[1],
        Some(_) => &[-1],
        None => &[-1, 1],
    };
    match (u >= 2).then(|| known(u - 2, sides[0])).flatten() {
        Some(list) => {
            relax(1, None);
            let rest = sides[1..].iter().filter_map(|&s| known(u - 2, s));
            for e in std::iter::once(list).chain(rest).flatten() {
                relax(e.to as usize + 2, Some(e.len));
            }
        }
        None if by_rings => relax(1, None),
        None => {
            for v in 1..n {
                if v % 4096 == 0 && halted() {
                    return false;
                }
                relax(v, None);
            }
        }
    }
    true
}

/// What a search runs on: a, b and the corners (nodes 0, 1, 2…), their distance, and the
/// tangent rule's slack (None: every pair of nodes may be joined).
#[derive(Clone, Copy)]
struct Query<'c> {
    a: P2,
    b: P2,
    ab: f64,
    corners: &'c [Corner],
    tangent_slack: Option<f64>,
}

impl<'c> Query<'c> {
    fn new(a: P2, b: P2, corners: &'c [Corner], tangent_slack: Option<f64>) -> Self {
        Query {
            a,
            b,
            ab: dist(a, b),
            corners,
            tangent_slack,
        }
    }
}

/// The shortcuts a search may take (see [`search`]); none for the paper's blob graph.
#[derive(Clone, Copy, Default)]
struct Shortcuts<'e> {
    lazy_ends: bool,
    taut: bool,
    nearby: Option<&'e CornerGrid>,
    shade: Option<&'e Environment>,
}

/// The start a's edges with lazy ends, entered a ring of cells of the corner grid at a time while
/// a ring could hold the next entry to pop, each corner of it an entry pending its segment test.
/// From ring `SHADE_FROM` on (meeting the rings before it then; a repair's short query ends sooner
/// than they would pay), a's shadows from the obstacles of the rings entered
/// ([`RingShadows`]) give a corner they hide no entry (it would be popped only to fail
/// its test), and once they close every direction the rings stop.
struct StartRings<'g, 'e> {
    grid: &'g CornerGrid,
    shade: Option<&'e Environment>,
    shadows: Option<RingShadows<'e>>,
    ring: usize,
    left: bool,
}

impl StartRings<'_, '_> {
    /// Enters the rings that could hold the next entry to pop (while a is settled).
    fn enter(
        &mut self,
        q: &Query,
        nodes: &mut Nodes,
        open: &mut BinaryHeap<Open>,
        cells: &mut Vec<u32>,
    ) {
        let g = self.grid;
        while self.left && nodes.done(0) {
            let bound = 2.0 * g.ring_distance(self.ring) - q.ab;
            // A hair below the bound, against the rounding of the estimates it bounds.
            let bound = bound - 1e-12 * (bound.abs() + q.ab);
            if open.peek().is_some_and(|o: &Open| o.0 < bound) {
                break;
            }
            if let (Some(env), None, SHADE_FROM) = (self.shade, &self.shadows, self.ring) {
                let mut sh = RingShadows::new(env, q.a);
                for r in 0..self.ring {
                    cells.clear();
                    g.ring(q.a, r, cells);
                    sh.meet(cells);
                }
                self.shadows = Some(sh);
            }
            if let Some(sh) = self.shadows.as_mut() {
                if sh.shadows.closed_beyond(g.ring_distance(self.ring)) {
                    self.left = false;
                    break;
                }
            }
            cells.clear();
            // With shadows, only the ring's cells in directions still open.
            self.left = match self.shadows.as_mut() {
                Some(sh) => g.ring_within(q.a, self.ring, sh.shadows.open(), cells),
                None => g.ring(q.a, self.ring, cells),
            };
            self.ring += 1;
            if let Some(sh) = self.shadows.as_mut() {
                sh.meet(cells);
            }
            for &j in cells.iter() {
                let v = j as usize + 2;
                if nodes.done(v) {
                    continue;
                }
                // What relaxing 0→v does with lazy ends: a pending entry, its edge untested.
                let pv = q.corners[j as usize].p;
                let len = dist(q.a, pv);
                let nd = nodes.d(0) + len;
                if nd < nodes.d(v)
                    && !self
                        .shadows
                        .as_ref()
                        .is_some_and(|sh| sh.shadows.hides(pv, len))
                    && tangent_ends(q.corners, q.tangent_slack, 0, v, q.a, pv, len)
                {
                    open.push(Open::new(nd + dist(pv, q.b), v, true, 0));
                }
            }
        }
    }
}

/// The taut-path rule at a settled corner u reached from p: a shortest path that bends at u bends
/// around u's own obstacle (the union's convex corners are its members' corners), so an edge u→v
/// turning the other way is never on one — a shorter path cuts inside the turn, through the
/// corners there. Only a clear turn is pruned (by more than `TAUT_EPS` radians plus the tangent
/// rule's slack), so that a pruned edge is longer than the best by far more than rounding: the
/// search settles the same nodes with the same distances and parents, with fewer entries.
struct Taut {
    /// p→u, its length, and the side (+1 left, −1 right) of it where u's obstacle lies.
    w: P2,
    len: f64,
    side: f64,
    slack: f64,
}

/// The least turn (radians) the taut-path rule prunes (see [`Taut`]).
const TAUT_EPS: f64 = 1e-6;

impl Taut {
    /// The rule at node u (a corner, reached from `pp`); `None` at a or b, without the tangent
    /// rule (a detour's graph may lack the corners a shortcut needs), or when p→u runs along an
    /// edge of u's obstacle (no side to bend around).
    #[inline]
    fn at(corners: &[Corner], slack: Option<f64>, u: usize, pp: P2, pu: P2) -> Option<Taut> {
        let slack = slack?;
        let c = corners.get(u.checked_sub(2)?)?;
        let w = P2::new(pu.x - pp.x, pu.y - pp.y);
        let len = dist(pp, pu);
        // Which side of p→u each edge of the wedge is on, 0 when within the rule's angle of it.
        let m = TAUT_EPS * len + slack;
        let (s1, s2) = (c.edge_side(w, c.d1, m), c.edge_side(w, c.d2, m));
        let side = if s1 != 0 { s1 } else { s2 };
        // Both edges on one side (the tangent rule let p→u in; a side each would be no bend).
        (side != 0 && s1 * s2 >= 0).then_some(Taut {
            w,
            len,
            side: f64::from(side),
            slack,
        })
    }

    /// True when u→v (of length `len`, v a corner) has u's obstacle `cu` on its other side than
    /// p→u had it: it doubles back (a path that does not touch u is shorter).
    #[inline]
    fn doubles_back(&self, cu: &Corner, pu: P2, pv: P2, len: f64) -> bool {
        let w = P2::new(pv.x - pu.x, pv.y - pu.y);
        let s = cu.side(w, len, self.slack);
        s != 0 && f64::from(s) != self.side
    }

    /// True when u→v (of length `len`) turns away from u's obstacle, clearly: pruned.
    #[inline]
    fn slack_turn(&self, pu: P2, pv: P2, len: f64) -> bool {
        let t = self.w.x * (pv.y - pu.y) - self.w.y * (pv.x - pu.x);
        let m = TAUT_EPS * self.len * len + self.slack * (self.len + len);
        t * self.side < 0.0 && t.abs() > m
    }
}

/// The reduced graph's rule for the edge u→v of length `len` (nodes as in [`search`]): tangent to
/// the obstacle at each corner end; always true without `slack`. Twin: `_tangent_ends`.
#[inline]
fn tangent_ends(
    corners: &[Corner],
    slack: Option<f64>,
    u: usize,
    v: usize,
    pu: P2,
    pv: P2,
    len: f64,
) -> bool {
    let Some(slack) = slack else {
        return true;
    };
    let w = P2::new(pv.x - pu.x, pv.y - pu.y);
    (u < 2 || corners[u - 2].tangent(w, len, slack))
        && (v < 2 || corners[v - 2].tangent(w, len, slack))
}

/// The shortest path from a to b on the global roadmap (ours, not the paper's): the reduced
/// visibility graph of a, b and every obstacle's free expanded corner (see [`shortest_path`]), which
/// holds the Euclidean shortest path around polygons. Returns the corners between a and b, or `None`
/// when b cannot be reached.
pub fn roadmap_path(env: &Environment, a: P2, b: P2) -> Option<Vec<P2>> {
    roadmap_path_until(env, a, b, &never)
}

/// [`roadmap_path`], giving up (`None`) as soon as `halted` says so (a run's time limit).
pub fn roadmap_path_until(
    env: &Environment,
    a: P2,
    b: P2,
    halted: &dyn Fn() -> bool,
) -> Option<Vec<P2>> {
    roadmap_search(env, a, b, halted, None)
}

/// The roadmap's search from a to b, grown past b with `grow`.
fn roadmap_search(
    env: &Environment,
    a: P2,
    b: P2,
    halted: &dyn Fn() -> bool,
    grow: Option<&mut Grow>,
) -> Option<Vec<P2>> {
    // With the environment's cached corner edges, a corner is expanded by its list.
    let shortcuts = Shortcuts {
        lazy_ends: true,
        taut: true,
        nearby: Some(env.corner_grid()),
        shade: Some(env).filter(|e| e.shades_queries()),
    };
    search(
        Query::new(a, b, env.corners(), Some(env.corner_slack())),
        |p, q| env.segment_free(p, q),
        halted,
        |i, side| env.roadmap_neighbours(i, side),
        shortcuts,
        grow,
    )
}

/// A roadmap search grown past its goal into a shortest-path tree (see [`roadmap_tree`]).
struct Grow {
    /// The largest estimate (distance from a + straight distance to b) a node may settle at.
    bound: f64,
    /// How many corners may settle once b has.
    extra: usize,
    reached: bool,
    after: usize,
    /// (corner, distance from a, node it came from: 0 is a, then corners + 2), in settling order.
    settled: Vec<(u32, f64, u32)>,
}

impl Grow {
    fn new(bound: f64, extra: usize) -> Grow {
        Grow {
            bound,
            extra,
            reached: false,
            after: 0,
            settled: Vec::new(),
        }
    }

    /// b has settled; true when the search stops there (no corner may settle after it).
    fn reach_goal(&mut self) -> bool {
        self.reached = true;
        self.extra == 0
    }

    /// Corner j has settled at distance d from node prev; true when the search stops.
    fn settle(&mut self, j: u32, d: f64, prev: u32) -> bool {
        self.settled.push((j, d, prev));
        if self.reached {
            self.after += 1;
        }
        self.reached && self.after >= self.extra
    }
}

/// The shortest-path tree from a on the global roadmap, as far as a search toward b settles it: the
/// search of [`roadmap_path`] goes on past b, settling every corner v with d(a, v) + |vb| ≤ `bound`
/// (length units), in the same order, until `extra` corners have settled after b. Each settled
/// corner's distance is the shortest from a (a consistent estimate); `None` when b cannot be
/// reached or `halted` said stop.
pub fn roadmap_tree(
    env: &Environment,
    a: P2,
    b: P2,
    bound: f64,
    extra: usize,
    halted: &dyn Fn() -> bool,
) -> Option<Tree> {
    let mut grow = Grow::new(bound, extra);
    roadmap_search(env, a, b, halted, Some(&mut grow))?;
    let at = grow
        .settled
        .iter()
        .enumerate()
        .map(|(k, &(j, ..))| (j, k))
        .collect();
    Some(Tree {
        settled: grow.settled,
        at,
    })
}

/// The corners a [`roadmap_tree`] settled, with their shortest distances from its root.
pub struct Tree {
    /// (corner, distance from the root, node it came from: 0 is the root, then corners + 2), in
    /// settling order.
    pub settled: Vec<(u32, f64, u32)>,
    at: std::collections::HashMap<u32, usize>,
}

impl Tree {
    /// Corner j's distance from the root, if it settled.
    pub fn distance(&self, j: u32) -> Option<f64> {
        self.at.get(&j).map(|&k| self.settled[k].1)
    }

    /// The points of the tree's path from the root to corner j (which settled), root excluded,
    /// j included.
    pub fn path_to(&self, env: &Environment, j: u32) -> Vec<P2> {
        let mut seq = Vec::new();
        let mut k = self.at[&j];
        loop {
            let (c, _, prev) = self.settled[k];
            seq.push(env.corners()[c as usize].p);
            if prev == 0 {
                break;
            }
            k = self.at[&(prev - 2)];
        }
        seq.reverse();
        seq
    }
}

/// The ring of cells around a roadmap query's start from which its shadows are cast (see
/// `search_with`); at least 2, where `CornerGrid::ring_distance` is positive.
const SHADE_FROM: usize = 6;

impl Environment {
    /// True when the global roadmap finds a path whenever the exact predicate allows one (up to the
    /// corners' push-out of 1e-6 of the diagonal): a point robot among polygons. Around circles (a
    /// circumscribed 16-gon) and rounded corners (outer polygons of the arcs) it closes slightly
    /// more than the predicate does, so there its failure proves nothing.
    pub fn roadmap_complete(&self) -> bool {
        self.radius <= self.tol
            && !self
                .obstacles
                .iter()
                .any(|s| matches!(s, Shape::Circle { .. }))
    }

    /// The corners `j` that corner `i` is joined to in the roadmap with its obstacle on `side` of
    /// the edge (1 left, −1 right, `Corner::side`; an edge along the obstacle counts on both),
    /// with the edges' lengths: the segment from `i` to `j` is tangent to the obstacle at both
    /// corners and free. A search that reaches i needs one side (the taut rule, [`Taut`]).
    /// Computed on first use, both sides at once (a side alone costs most of both: its rings
    /// reach as far), and kept (thread-safe) when the environment caches roadmap edges; `None`
    /// when it does not.
    pub fn roadmap_neighbours(&self, i: usize, side: i32) -> Option<&[Edge]> {
        let found = self
            .roadmap_edges
            .get(i)?
            .get_or_init(|| self.find_edges(i));
        let (both, left) = (found.both as usize, found.left as usize);
        Some(if side > 0 {
            &found.edges[both..]
        } else {
            &found.edges[..left]
        })
    }

    /// Corner i's roadmap edges, by side: right only, both, left only.
    fn find_edges(&self, i: usize) -> CornerEdges {
        self.by_side(i, &self.corner_edges(i, true, false))
    }

    /// Corner i's edges to the corners `js` (ascending), by side.
    fn by_side(&self, i: usize, js: &[u32]) -> CornerEdges {
        let (ci, slack) = (&self.corners[i], self.corner_slack());
        let mut sided: Vec<(i32, Edge)> = (js.iter())
            .map(|&j| {
                let q = self.corners[j as usize].p;
                let w = P2::new(q.x - ci.p.x, q.y - ci.p.y);
                // The length as a search computes it from i (`dist` is symmetric to the bit).
                let len = dist(ci.p, q);
                (ci.side(w, len, slack), Edge { to: j, len })
            })
            .collect();
        // Stable: ascending within each side.
        sided.sort_by_key(|&(side, _)| side);
        let count = |s: i32| sided.iter().filter(|e| e.0 == s).count() as u32;
        let (right, both) = (count(-1), count(0));
        CornerEdges {
            edges: sided.into_iter().map(|(_, e)| e).collect(),
            both: right,
            left: right + both,
        }
    }

    /// Corner i's roadmap edges (ascending): the corners j that pass the tangent rule at both ends
    /// and are seen from i; with `forward`, only those after i (`corner_after`). With `shadows`,
    /// they are looked for ring by ring of the corner grid around i (`crate::shadow`): a corner
    /// hidden behind a convex obstacle nearer than it (one with corners in the rings so far) is
    /// skipped without a segment test, a ring's cells in directions closed already are not
    /// visited, and the rings stop once those shadows, the directions the tangent rule (and
    /// `forward`) forbids and the bounds close every direction. In open space, once the rings have
    /// visited 1 / `OPEN_SHARE` of the corners, all are tested one by one. The same edges as
    /// testing every corner.
    fn corner_edges(&self, i: usize, shadows: bool, forward: bool) -> Box<[u32]> {
        let (ci, slack) = (&self.corners[i], self.corner_slack());
        let test = |j: usize, near: &Shadows| {
            let cj = &self.corners[j];
            let w = P2::new(cj.p.x - ci.p.x, cj.p.y - ci.p.y);
            let len = dist(ci.p, cj.p);
            // The shadow first: on a map it turns away most corners, for a bucket look-up.
            j != i
                && (!forward || self.corner_after(j, i))
                && !near.hides(cj.p, len)
                && ci.tangent(w, len, slack)
                && cj.tangent(w, len, slack)
                && match self.roadmap_edges.get(j).and_then(OnceLock::get) {
                    // j's edges, found already: the same test, asked from the other end.
                    Some(found) => found.holds(i as u32),
                    // Asked lower index first, as from j (it tests the same from either end).
                    None if j < i => self.segment_free(cj.p, ci.p),
                    None => self.segment_free(ci.p, cj.p),
                }
        };
        // In open space the rings rarely close before most corners (a warehouse's aisles): once
        // more corners have needed the plain scan than closed, the rest go to it directly.
        let [closed, opened] = &self.ring_outcomes;
        let open_space = opened.load(Relaxed) > closed.load(Relaxed) + 8;
        if !shadows || open_space {
            let none = Shadows::empty();
            let all = (0..self.corners.len()).filter(|&j| test(j, &none));
            return all.map(|j| j as u32).collect();
        }
        let mut near = RingShadows::new(self, ci.p);
        let grid = self.corner_grid();
        // The tangent rule forbids the directions strictly inside the corner's wedge and its
        // mirror, up to its angular slack at ring 2's distance (the nearest the rings stop at).
        let shrink = 2.0 * (TANGENT_EPS + slack / grid.ring_distance(2).max(self.tol)) + 1e-9;
        let (t1, t2) = (
            shadow::pseudo_angle(ci.d1.x, ci.d1.y),
            shadow::pseudo_angle(ci.d2.x, ci.d2.y),
        );
        let (m1, m2) = (
            shadow::pseudo_angle(-ci.d1.x, -ci.d1.y),
            shadow::pseudo_angle(-ci.d2.x, -ci.d2.y),
        );
        for (from, to) in [(t1, t2), (t2, t1), (m1, m2), (m2, m1)] {
            near.shadows.exclude(from, to, shrink);
        }
        if forward {
            // No corner after i lies strictly left of it: the two quarter-turns of that
            // half-plane, overlapping at its middle.
            near.shadows.exclude(1.0, 2.0 + 2.0 * shrink, shrink);
            near.shadows.exclude(2.0 - 2.0 * shrink, 3.0, shrink);
        }
        let (mut ring_corners, mut edges) = (Vec::new(), Vec::new());
        let mut visited = 0;
        for ring in 0.. {
            if visited > self.corners.len() / OPEN_SHARE {
                // Open space: the rings would visit most corners anyway, each with its shadows.
                // All are scanned plainly (the shadows so far still spare segment tests; those
                // found twice are merged below).
                opened.fetch_add(1, Relaxed);
                let all = (0..self.corners.len()).filter(|&j| test(j, &near.shadows));
                edges.extend(all.map(|j| j as u32));
                break;
            }
            if ring >= 2 && near.shadows.closed_beyond(grid.ring_distance(ring)) {
                closed.fetch_add(1, Relaxed);
                break;
            }
            ring_corners.clear();
            // Only the cells in directions still open (`covered` is as of `closed_beyond`).
            if !grid.ring_within(ci.p, ring, near.shadows.open(), &mut ring_corners) {
                break;
            }
            visited += ring_corners.len();
            near.meet(&ring_corners);
            edges.extend(
                ring_corners
                    .iter()
                    .filter(|&&j| test(j as usize, &near.shadows)),
            );
        }
        edges.sort_unstable();
        edges.dedup();
        edges.into_boxed_slice()
    }

    /// Corner i's roadmap edges with or without the shadows' shortcut (they must be equal), or
    /// only those to the corners after it.
    #[cfg(test)]
    pub(crate) fn corner_edges_with(&self, i: usize, shadows: bool, forward: bool) -> Box<[u32]> {
        self.corner_edges(i, shadows, forward)
    }

    /// True when corner j comes after corner i from left to right (x, then y, then index): a
    /// total order in which the corners after i lie in its right half-plane, up to its edge.
    #[inline]
    fn corner_after(&self, j: usize, i: usize) -> bool {
        let (p, q) = (self.corners[i].p, self.corners[j].p);
        q.x > p.x || (q.x == p.x && (q.y > p.y || (q.y == p.y && j > i)))
    }

    /// Finds every corner's roadmap edges now, in parallel (rayon), so that no later query has to;
    /// the edges are those a query would find. Each edge is found once, from its end that comes
    /// first from left to right (`corner_after`): a corner looks only into its right half-plane,
    /// whose rings close sooner. The number of edges (each counted at both ends), or `None` when
    /// the environment does not cache edges or `halted` said stop (the edges of corners that
    /// queries found before stay cached; none of this call's).
    pub fn prepare_roadmap(&self, halted: &(dyn Fn() -> bool + Sync)) -> Option<usize> {
        use rayon::prelude::*;
        if !self.caches_roadmap() {
            return None;
        }
        let n = self.corners.len();
        let forward: Vec<Box<[u32]>> = (0..n)
            .into_par_iter()
            .map(|i| match self.roadmap_edges[i].get() {
                _ if halted() => None,
                Some(found) => {
                    // Each edge once, in three ascending runs.
                    let after = found.edges.iter().map(|e| e.to);
                    let mut js: Vec<u32> = after
                        .filter(|&j| self.corner_after(j as usize, i))
                        .collect();
                    js.sort_unstable();
                    Some(js.into_boxed_slice())
                }
                None => Some(self.corner_edges(i, true, true)),
            })
            .collect::<Option<_>>()?;
        let mut all: Vec<Vec<u32>> = forward
            .iter()
            .map(|f| Vec::with_capacity(2 * f.len()))
            .collect();
        for (i, f) in forward.iter().enumerate() {
            for &j in f.iter() {
                all[i].push(j);
                all[j as usize].push(i as u32);
            }
        }
        let count = all.iter().map(Vec::len).sum();
        all.into_par_iter().enumerate().for_each(|(i, mut js)| {
            js.sort_unstable();
            self.roadmap_edges[i].get_or_init(|| self.by_side(i, &js));
        });
        Some(count)
    }

    /// True when a roadmap query's start should cast shadows (`RingShadows`): a map-sized
    /// environment, of `SHADOW_MIN_CORNERS` corners or more.
    #[inline]
    pub fn shades_queries(&self) -> bool {
        self.corners.len() >= SHADOW_MIN_CORNERS
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::rng::Stream;
    use std::f64::consts::PI;

    /// A random field on [0, 100]²: squares and walls (case 0, 1), whole cells of a grid, many
    /// touching (2, 3: a merged map), convex polygons (4), circles among rectangles (5).
    pub(crate) fn random_field(st: &mut Stream, case: usize) -> Vec<Shape> {
        let mut shapes: Vec<Shape> = Vec::new();
        for _ in 0..[40, 300, 120, 200, 80, 150][case] {
            let (x, y) = (st.range(0.0, 95.0), st.range(0.0, 95.0));
            let shape = match case {
                // Whole cells of a 100 x 100 grid, many touching (a merged map).
                2 | 3 => {
                    let (x, y) = (x.floor(), y.floor());
                    let w = (st.range(1.0, if case == 2 { 12.0 } else { 3.0 })).floor();
                    let h = (st.range(1.0, 4.0)).floor();
                    Shape::rect(P2::new(x, y), P2::new(x + w, y + h))
                }
                4 => {
                    let r = st.range(0.5, 3.0);
                    let k = 3 + st.below(5);
                    let pts: Vec<P2> = (0..k)
                        .map(|j| {
                            let t = 2.0 * PI * j as f64 / k as f64;
                            P2::new(x + r * t.cos(), y + r * t.sin())
                        })
                        .collect();
                    Shape::polygon(&pts)
                }
                5 if st.below(3) == 0 => Shape::circle(P2::new(x, y), st.range(0.3, 2.0)),
                _ => Shape::rect(
                    P2::new(x, y),
                    P2::new(x + st.range(0.01, 6.0), y + st.range(0.01, 6.0)),
                ),
            };
            shapes.push(shape.unwrap());
        }
        shapes
    }

    #[test]
    fn corner_edges_with_shadows_are_those_of_every_pair() {
        // Squares and walls, touching, overlapping, thin and grid-aligned (a map's cells), convex
        // polygons and circles, with and without a radius: the shadows skip only segments the
        // exact test blocks.
        let mut st = Stream::new(5, 0, 0, 0);
        for case in 0..6 {
            let shapes = random_field(&mut st, case);
            for r in [0.0, 0.3] {
                let env = Environment::new([0.0, 0.0, 100.0, 100.0], shapes.clone(), r).unwrap();
                let n = env.corners().len();
                assert!(n > 50, "{case} {n}");
                let mut total = 0;
                for i in 0..n {
                    let all = env.corner_edges_with(i, false, false);
                    total += all.len();
                    assert_eq!(
                        env.corner_edges_with(i, true, false),
                        all,
                        "case {case}, radius {r}, corner {i}"
                    );
                    // Only the corners after i: the shadows and the half-plane keep them all.
                    assert_eq!(
                        env.corner_edges_with(i, true, true),
                        env.corner_edges_with(i, false, true),
                        "case {case}, radius {r}, corner {i}, forward"
                    );
                }
                // All at once, each edge found from one end, after a few corners found lazily
                // (whose lists are reused): the same lists, side by side.
                let lazy = Environment::new([0.0, 0.0, 100.0, 100.0], shapes.clone(), r).unwrap();
                let eager = Environment::new([0.0, 0.0, 100.0, 100.0], shapes.clone(), r).unwrap();
                for i in (0..n).step_by(7) {
                    eager.roadmap_neighbours(i, 1);
                }
                let count = eager.prepare_roadmap(&|| false).unwrap();
                for i in 0..n {
                    for side in [-1, 1] {
                        assert_eq!(
                            eager.roadmap_neighbours(i, side),
                            lazy.roadmap_neighbours(i, side),
                            "case {case}, radius {r}, corner {i}, side {side}"
                        );
                    }
                }
                assert_eq!(count, total, "case {case}, radius {r}");
            }
        }
    }

    #[test]
    fn cached_roadmap_edges_lazy_ends_and_taut_turns_give_the_same_paths() {
        let mut st = Stream::new(21, 0, 0, 0);
        // Few large squares, then many small ones (the start's edges entered by rings of cells),
        // then grid cells, many touching, convex polygons and circles (`random_field`).
        let mut fields: Vec<Vec<Shape>> = [(60, 9.0), (400, 3.0)]
            .iter()
            .map(|&(count, side)| {
                (0..count)
                    .map(|_| {
                        let x = st.range(0.0, 90.0);
                        let y = st.range(0.0, 90.0);
                        let (w, h) = (st.range(1.0, side), st.range(1.0, side));
                        Shape::rect(P2::new(x, y), P2::new(x + w, y + h)).unwrap()
                    })
                    .collect()
            })
            .collect();
        fields.extend((2..6).map(|case| random_field(&mut st, case)));
        for shapes in fields {
            for r in [0.0, 0.4] {
                let env = Environment::new([0.0, 0.0, 100.0, 100.0], shapes.clone(), r).unwrap();
                assert!(env.caches_roadmap());
                for _ in 0..200 {
                    let a = P2::new(st.range(0.0, 100.0), st.range(0.0, 100.0));
                    let b = P2::new(st.range(0.0, 100.0), st.range(0.0, 100.0));
                    if !(env.point_free(a) && env.point_free(b)) {
                        continue;
                    }
                    let slack = Some(env.corner_slack());
                    let free = |p, q| env.segment_free(p, q);
                    let lazy = Shortcuts {
                        lazy_ends: true,
                        ..Shortcuts::default()
                    };
                    let full = search(
                        Query::new(a, b, env.corners(), slack),
                        free,
                        &never,
                        |_, _| None,
                        lazy,
                        None,
                    );
                    // With cached edges, the start's rings and shadows, the goal's shadows and
                    // the taut-turn rule: the same path.
                    let got = roadmap_path(&env, a, b);
                    assert_eq!(got, full, "{a:?} {b:?}");
                    // Lazy ends change which edges are tested, not the shortest length.
                    let eager = shortest_path(a, b, env.corners(), slack, free, &never);
                    let len = |q: &Option<Vec<P2>>| {
                        q.as_ref().map(|q| {
                            let mut p = vec![a];
                            p.extend(q);
                            p.push(b);
                            crate::metrics::path_length(&p)
                        })
                    };
                    match (len(&got), len(&eager)) {
                        (Some(x), Some(y)) => {
                            assert!((x - y).abs() <= 1e-9 * y.max(1.0), "{x} {y}")
                        }
                        (x, y) => assert_eq!(x.is_some(), y.is_some()),
                    }
                }
            }
        }
    }

    #[test]
    fn roadmap_trees_are_those_of_a_plain_search() {
        // Cached edges (by side), the start's rings and shadows, the goal's shadows: the same
        // corners settle, in the same order, with the same distances and parents as relaxing
        // every corner with the taut rule alone; and a tree's path to b is the roadmap's path.
        let mut st = Stream::new(11, 0, 0, 0);
        let mut fields: Vec<Vec<Shape>> = (0..3).map(|_| random_field(&mut st, 0)).collect();
        fields.extend((1..6).map(|case| random_field(&mut st, case)));
        // A few obstacles, where a corner is often reached only past another that it doubles
        // back around.
        for k in 1..12 {
            let mut shapes = random_field(&mut st, 0);
            shapes.truncate(k % 4 + 1);
            fields.push(shapes);
        }
        let mut grown = 0;
        for shapes in fields {
            for r in [0.0, 0.4] {
                let env = Environment::new([0.0, 0.0, 100.0, 100.0], shapes.clone(), r).unwrap();
                for _ in 0..30 {
                    let a = P2::new(st.range(0.0, 100.0), st.range(0.0, 100.0));
                    let b = P2::new(st.range(0.0, 100.0), st.range(0.0, 100.0));
                    if !(env.point_free(a) && env.point_free(b)) {
                        continue;
                    }
                    let Some(inner) = roadmap_path(&env, a, b) else {
                        continue;
                    };
                    let mut shortest = vec![a];
                    shortest.extend(inner);
                    shortest.push(b);
                    let extra = st.below(60);
                    let bound = crate::metrics::path_length(&shortest) * (1.0 + st.range(0.0, 0.3));
                    let tree = roadmap_tree(&env, a, b, bound, extra, &never);
                    let mut plain = Grow::new(bound, extra);
                    let plain_search = Shortcuts {
                        lazy_ends: true,
                        taut: true,
                        ..Shortcuts::default()
                    };
                    let path = search(
                        Query::new(a, b, env.corners(), Some(env.corner_slack())),
                        |p, q| env.segment_free(p, q),
                        &never,
                        |_, _| None,
                        plain_search,
                        Some(&mut plain),
                    );
                    assert_eq!(path.as_deref(), Some(&shortest[1..shortest.len() - 1]));
                    let tree = tree.unwrap();
                    assert_eq!(tree.settled, plain.settled, "{a:?} {b:?}");
                    grown += usize::from(plain.after > 0);
                    for &(j, d, _) in &tree.settled {
                        // The distance is the tree path's length, summed from the root.
                        let mut at = a;
                        let mut length = 0.0;
                        for q in tree.path_to(&env, j) {
                            length += dist(at, q);
                            at = q;
                        }
                        assert_eq!(length, d);
                        assert!(d + dist(at, b) <= bound);
                    }
                }
            }
        }
        assert!(grown > 50, "{grown} trees grew past b");
    }
}
