//! The global roadmap's corner edges (method ours, not the paper's): for each free expanded
//! corner, the taut edges to the corners it sees, found with ring shadows, cached per corner and
//! prepared in parallel (`Environment::prepare_roadmap`). `crate::roadmap` searches them.
//!
//! Twin: `gapath_rs.reference.roadmap` (edges tested one by one); the shadows and the cache are
//! proved by a Rust test below to give the plain computation's edges.

use std::cell::RefCell;
use std::sync::atomic::Ordering::Relaxed;
use std::sync::OnceLock;

use crate::environment::{CornerEdges, Edge, Environment};
use crate::geometry::{dist, Shape, P2, TANGENT_EPS};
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

/// The ring of cells around a roadmap query's start from which its shadows are cast (see
/// `search_with`); at least 2, where `CornerGrid::ring_distance` is positive.
pub(crate) const SHADE_FROM: usize = 6;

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
    /// corners and free. A search that reaches i needs one side (the taut rule, `crate::taut::Taut`).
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
mod tests {
    use super::*;
    use crate::rng::Stream;
    use crate::roadmap::tests::random_field;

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
}
