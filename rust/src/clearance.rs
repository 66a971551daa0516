//! The clearance queries of a workspace: the robot's disc's distance to the obstacles along a
//! path (parry's distances), capped and from the bounds too (the Pareto front's objective), and the
//! shortfall below the preferred clearance (the fitness's clearance term).
//!
//! Twin: `gapath_rs.reference.environment` (the same queries, every obstacle visited); the grid's
//! pruning is proved by the tests below to give the plain loop's minimum.

use std::cell::RefCell;

use parry2d_f64::math::{Pose2, Vector};
use parry2d_f64::query;
use parry2d_f64::shape::Segment;

use crate::environment::{Environment, SEEN_MAX, SHORTFALL_MAX_PIECES};
use crate::geometry::{dist, dist_segment_polygon, Shape, P2};
use crate::memo::{remembered, Remembered};

thread_local! {
    /// Segments' clearance shortfalls met before (`Environment::segment_shortfall_seen`).
    static SHORTFALL_SEEN: RefCell<Remembered<[u64; 4], f64>> =
        RefCell::new(Remembered::new(SEEN_MAX));
}

impl Environment {
    /// Smallest distance between the robot's disc along `path` and any obstacle (parry distance
    /// queries), i.e. centre-line distance minus the robot radius (not the margin); +inf without
    /// obstacles.
    pub fn clearance(&self, path: &[P2]) -> f64 {
        let r = self.robot_radius;
        let mut best = f64::INFINITY;
        for w in path.windows(2) {
            let lo = P2::new(w[0].x.min(w[1].x), w[0].y.min(w[1].y));
            let hi = P2::new(w[0].x.max(w[1].x), w[0].y.max(w[1].y));
            let known = best;
            let seg = Segment::new(Vector::new(w[0].x, w[0].y), Vector::new(w[1].x, w[1].y));
            // Obstacles whose box is farther than the best so far cannot lower it: skipping them
            // leaves the minimum unchanged, and the grid finds the rest near the segment.
            let mut visit = |k: usize| {
                if self.broad.box_gap(k, lo, hi) - r >= best {
                    return;
                }
                let shape = &self.obstacles[k];
                let d = match &self.parry_shapes[k] {
                    Some((pose, s)) => query::distance(&Pose2::IDENTITY, &seg, pose, s.as_ref())
                        .map(|q| q.distance)
                        .unwrap_or_else(|_| shape.distance_to_segment(w[0], w[1])),
                    None => match shape {
                        Shape::Simple { pts } => dist_segment_polygon(w[0], w[1], pts),
                        _ => shape.distance_to_segment(w[0], w[1]),
                    },
                };
                best = best.min(d - r);
            };
            self.for_each_within(lo, hi, known + r + self.tol, &mut visit);
        }
        best
    }

    /// The smallest of `best` and `dist(obstacle)` (a distance, workspace units) over the obstacles
    /// whose bounding box lies nearer the box [lo, hi] than `best` + tol: those farther cannot be
    /// nearer, even by a rounding error, so the minimum is that of every obstacle (all of them are
    /// visited while `best` is infinite).
    pub fn nearest_to_box(
        &self,
        lo: P2,
        hi: P2,
        mut best: f64,
        dist: impl Fn(&Shape) -> f64,
    ) -> f64 {
        let (finite, reach) = (best.is_finite(), best + self.tol);
        let visit = |k: usize| {
            if self.broad.box_gap(k, lo, hi) < best + self.tol {
                best = best.min(dist(&self.obstacles[k]));
            }
        };
        self.for_each_within(lo, hi, if finite { reach } else { f64::INFINITY }, visit);
        best
    }

    /// Visits the obstacles whose padded boxes meet the box [lo, hi] grown by `reach` (units):
    /// every obstacle when `reach` is infinite.
    fn for_each_within(&self, lo: P2, hi: P2, reach: f64, visit: impl FnMut(usize)) {
        if reach.is_finite() {
            self.broad.for_each_in_box(
                P2::new(lo.x - reach, lo.y - reach),
                P2::new(hi.x + reach, hi.y + reach),
                visit,
            );
        } else {
            self.broad.ids.iter().copied().for_each(visit);
        }
    }

    /// The clearance of the robot's disc along `path` from obstacles *and the bounds*, capped at
    /// `cap` (workspace units): the smallest of `cap`, the centre line's distance to each obstacle
    /// (`Shape::distance_to_segment`, the twin's formula) and each waypoint's distance to the
    /// bounds' edges (a segment is nearest an edge at one of its ends), each minus the robot radius.
    /// Obstacles whose box is farther than that (plus `tol`) are not visited. A one-point path
    /// is the point's clearance. The multi-objective planner's clearance objective.
    pub fn clearance_capped(&self, path: &[P2], cap: f64) -> f64 {
        let r = self.robot_radius;
        let [x0, y0, x1, y1] = self.bounds;
        let mut best = cap;
        for p in path {
            best = best.min((p.x - x0).min(x1 - p.x).min(p.y - y0).min(y1 - p.y) - r);
        }
        let mut segment = |a: P2, b: P2| {
            let lo = P2::new(a.x.min(b.x), a.y.min(b.y));
            let hi = P2::new(a.x.max(b.x), a.y.max(b.y));
            let reach = best + r + self.tol;
            let visit = |k: usize| {
                // `+ tol`: an obstacle skipped can lower nothing, even by a rounding error, so
                // the twin's plain loop over every obstacle gets the same minimum.
                if self.broad.box_gap(k, lo, hi) - r < best + self.tol {
                    best = best.min(self.obstacles[k].distance_to_segment(a, b) - r);
                }
            };
            self.for_each_within(lo, hi, reach, visit);
        };
        match path {
            [p] => segment(*p, *p),
            _ => path.windows(2).for_each(|w| segment(w[0], w[1])),
        }
        best
    }

    /// How far below `preferred_clearance` the robot's disc comes at p: preferred_clearance minus
    /// the smallest clearance (centre distance minus the robot radius) of an obstacle there, or 0.
    pub fn shortfall_at(&self, p: P2) -> f64 {
        let pc = self.preferred_clearance;
        let reach = self.robot_radius + pc;
        let mut c = pc;
        // The minimum does not depend on the order or on repeats: the grid's candidates will do.
        self.broad.for_each_near(p, reach, |k| {
            if self.broad.box_dist2(k, p) < reach * reach {
                c = c.min(self.obstacles[k].distance_to_segment(p, p) - self.robot_radius);
            }
        });
        pc - c
    }

    /// The clearance shortfall integrated along `path` (workspace units²): on each segment, the
    /// midpoint rule over `ceil(length / (preferred_clearance / 2))` equal pieces (1 to
    /// `SHORTFALL_MAX_PIECES`). 0 when `preferred_clearance` is 0.
    pub fn clearance_shortfall(&self, path: &[P2]) -> f64 {
        if self.preferred_clearance <= 0.0 {
            return 0.0;
        }
        let mut s = 0.0;
        for w in path.windows(2) {
            s += self.segment_shortfall_seen(w[0], w[1]);
        }
        s
    }

    /// One segment's term of `clearance_shortfall`: its pieces' midpoint terms summed in order.
    pub fn segment_shortfall(&self, a: P2, b: P2) -> f64 {
        let len = dist(a, b);
        let m = ((len / (0.5 * self.preferred_clearance)).ceil() as usize)
            .clamp(1, SHORTFALL_MAX_PIECES);
        let h = len / m as f64;
        let mut s = 0.0;
        for j in 0..m {
            let t = (j as f64 + 0.5) / m as f64;
            let p = P2::new(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
            s += h * self.shortfall_at(p);
        }
        s
    }

    /// [`Environment::segment_shortfall`], remembered per thread as the segment tests are (a
    /// child keeps most of its parents' segments): the same value, one look-up the second time.
    pub fn segment_shortfall_seen(&self, a: P2, b: P2) -> f64 {
        let key = [a.x.to_bits(), a.y.to_bits(), b.x.to_bits(), b.y.to_bits()];
        remembered(&SHORTFALL_SEEN, self.id(), key, || {
            self.segment_shortfall(a, b)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::tests::{env_with, random_rects};
    use crate::rng::Stream;

    #[test]
    fn remembered_shortfalls_are_each_environment_s_own() {
        // The same segments asked of two environments in turn, each twice: every remembered
        // shortfall is the environment's own plain sum, to the bit.
        let b = [0.0, 0.0, 100.0, 100.0];
        let one = Environment::with_clearances(b, random_rects(60, 1), 0.5, 0.0, 3.0).unwrap();
        let two = Environment::with_clearances(b, random_rects(60, 2), 0.0, 0.0, 5.0).unwrap();
        let mut s = Stream::new(5, 0, 0, 0);
        let segs: Vec<(P2, P2)> = (0..300)
            .map(|_| {
                let a = P2::new(s.range(0.0, 100.0), s.range(0.0, 100.0));
                (a, P2::new(s.range(0.0, 100.0), s.range(0.0, 100.0)))
            })
            .collect();
        let mut positive = 0;
        for _ in 0..2 {
            for &(a, b) in &segs {
                for env in [&one, &two] {
                    let plain = env.segment_shortfall(a, b);
                    assert_eq!(env.segment_shortfall_seen(a, b).to_bits(), plain.to_bits());
                    positive += usize::from(plain > 0.0);
                }
            }
        }
        assert!(
            positive > 100,
            "too few segments come near an obstacle: {positive}"
        );
    }

    #[test]
    fn pruned_clearance_matches_every_obstacle() {
        let obs = random_rects(400, 13);
        let env = env_with(obs, 0.3);
        let mut s = Stream::new(14, 0, 0, 0);
        for _ in 0..200 {
            let path: Vec<P2> = (0..4)
                .map(|_| P2::new(s.range(0.0, 100.0), s.range(0.0, 100.0)))
                .collect();
            let mut brute = f64::INFINITY;
            for w in path.windows(2) {
                let seg = Segment::new(Vector::new(w[0].x, w[0].y), Vector::new(w[1].x, w[1].y));
                for (pose, sh) in env.parry_shapes.iter().flatten() {
                    let d = query::distance(&Pose2::IDENTITY, &seg, pose, sh.as_ref())
                        .unwrap()
                        .distance;
                    brute = brute.min(d - 0.3);
                }
            }
            assert_eq!(env.clearance(&path), brute);
        }
    }

    #[test]
    fn shortfall_on_the_grid_matches_the_plain_loop() {
        let obs = random_rects(300, 11);
        let env =
            Environment::with_clearances([0.0, 0.0, 100.0, 100.0], obs, 0.5, 0.0, 3.0).unwrap();
        assert!(env.broad.grid.is_some());
        let mut s = Stream::new(12, 0, 0, 0);
        for _ in 0..3000 {
            let p = P2::new(s.range(0.0, 100.0), s.range(0.0, 100.0));
            let mut c = env.preferred_clearance;
            for shape in &env.obstacles {
                c = c.min(shape.distance_to_segment(p, p) - env.robot_radius);
            }
            assert_eq!(env.shortfall_at(p), env.preferred_clearance - c, "{p:?}");
        }
    }
}
