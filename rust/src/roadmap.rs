//! The global roadmap of method ours (not the paper's): the reduced visibility graph of every
//! obstacle's free expanded corner, which holds the Euclidean shortest path around polygons.
//! The A*-guided Dijkstra that searches it (and, with the blob's corners, the paper's local graph
//! of `visibility`), and the shortest-path trees grown past a query's goal. Its edges are
//! `crate::corner_edges`', its pruning rules `crate::taut`'s.
//!
//! Twin: `gapath_rs.reference.roadmap` (the plain search: edges tested one by one). The
//! shortcuts here (shadows, cached and prepared edges, lazy ends, the taut rule, rings of cells)
//! are each proved by a Rust test below to give what the plain computation gives.

use std::cell::RefCell;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

use crate::broad_phase::CornerGrid;
use crate::config::never;
use crate::corner_edges::{RingShadows, SHADE_FROM};
use crate::environment::{Edge, Environment};
use crate::geometry::{dist, Corner, P2};
use crate::taut::{tangent_ends, Taut};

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
    if let Some(found) = env.exact().and_then(|e| e.corners(a, b, halted)) {
        return found; // an exact engine's answer (a grid map's), where it gives one
    }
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
    // With the environment's cached corner edges, a corner is expanded by its list. A grown tree
    // is the plain search's: the taut rule keeps a shortest path to b, not to every corner.
    let shortcuts = Shortcuts {
        lazy_ends: true,
        taut: grow.is_none(),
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

#[cfg(test)]
pub(crate) mod tests;
