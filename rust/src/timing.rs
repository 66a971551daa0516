//! Planning in time above the schedule: the local search on a timed path's arrival
//! ([`refine`]), the roadmap's routes around the movers' snapshots, and the earliest of them
//! ([`earliest`], [`replan`]).
//!
//! Twin none (moving obstacles are not the paper's): judged by closed-form closest approach and
//! sampled space-time clearance (`tests/test_timing.py`, `test_moving_union.py`,
//! `test_trajectories.py`, `test_backends.py`).

use crate::blocking::Traffic;
use crate::config::never;
use crate::environment::Environment;
use crate::geometry::P2;
use crate::motion::Mover;
use crate::operators::MUTATION_STEP_REL;
use crate::rng::{streams, Stream};
use crate::roadmap::roadmap_path;
use crate::schedule::{leg_free, Timed};
use crate::sipp::{time_path, time_path_until};

/// Tries of [`refine`] on the best path of a plan in time (method ours).
pub const POLISH_TRIES: usize = 200;
/// Interior waypoints a refined path may reach.
pub const MAX_REFINED_WAYPOINTS: usize = 16;
/// The smallest factor a refinement step is scaled by (log-uniform in [this, 1]).
pub const MIN_STEP_SCALE: f64 = 0.01;

/// A local search on the arrival time of `timed` (the timed path from `t0`): `iterations` tries,
/// each one of the paper's moves on a copy — a waypoint moved by a uniform step in a square of
/// half-width 5% of the diagonal scaled log-uniformly by [`MIN_STEP_SCALE`]..1 (the neighbouring
/// point mutation), a waypoint inserted near the middle of a leg (up to
/// [`MAX_REFINED_WAYPOINTS`]), or one dropped — kept when its schedule ([`time_path`]) arrives
/// earlier. Draws from the stream (seed, 0, 0, TIMING): the same result on any machine.
pub fn refine(
    env: &Environment,
    traffic: &Traffic,
    timed: Timed,
    t0: f64,
    (iterations, seed): (usize, u64),
) -> Timed {
    refine_until(env, traffic, timed, t0, (iterations, seed), &never)
}

/// [`refine`], stopping with the best schedule so far once `halted` says so (asked before each
/// try and within its timing).
pub fn refine_until(
    env: &Environment,
    traffic: &Traffic,
    timed: Timed,
    t0: f64,
    (iterations, seed): (usize, u64),
    halted: &dyn Fn() -> bool,
) -> Timed {
    let mut s = Stream::new(seed, 0, 0, streams::TIMING);
    let h = MUTATION_STEP_REL * env.diag;
    let mut best = timed;
    for _ in 0..iterations {
        if halted() {
            break;
        }
        let mut path = best.path.clone();
        let n = path.len();
        let kind = s.below(3);
        let scale = MIN_STEP_SCALE.powf(s.uniform());
        let (dx, dy) = (s.range(-h, h) * scale, s.range(-h, h) * scale);
        if kind == 0 && n > 2 {
            let i = 1 + s.below(n - 2);
            path[i] = env.clamp(P2::new(path[i].x + dx, path[i].y + dy));
        } else if kind == 1 && n < MAX_REFINED_WAYPOINTS + 2 {
            let i = s.below(n - 1);
            let (a, b) = (path[i], path[i + 1]);
            let m = P2::new(0.5 * (a.x + b.x) + dx, 0.5 * (a.y + b.y) + dy);
            path.insert(i + 1, env.clamp(m));
        } else if kind == 2 && n > 2 {
            path.remove(1 + s.below(n - 2));
        } else {
            continue;
        }
        if let Some(Some(t)) = time_path_until(env, traffic, &path, t0, halted) {
            if t.arrival() < best.arrival() {
                best = t;
            }
        }
    }
    best
}

/// Where a replan looks for routes in time: the obstacles' snapshots at t, t + `step`, …,
/// t + `horizon` (seconds).
#[derive(Clone, Copy, Debug)]
pub struct Snapshots {
    pub step: f64,
    pub horizon: f64,
}

/// The snapshots a plan in time seeds its routes from (see [`snapshot_routes`]): every 0.5 s up
/// to 8 s ahead (`gapath_rs.simulation.SNAPSHOT_STEP`, `SNAPSHOT_HORIZON`).
pub const SNAPSHOTS: Snapshots = Snapshots {
    step: 0.5,
    horizon: 8.0,
};

/// The roadmap's routes from `pos` to `goal` (both ends included): around the static obstacles
/// (`env`) alone, then around each snapshot of the movers (static obstacles first, then the movers
/// there at that time, moved), skipping a snapshot that covers `pos` or the goal, or whose movers
/// leave the static route free; distinct, in that order. Each snapshot is a fresh environment with
/// `env`'s radius and margins.
pub fn snapshot_routes(
    env: &Environment,
    movers: &[Mover],
    pos: P2,
    goal: P2,
    t: f64,
    snaps: Snapshots,
) -> Vec<Vec<P2>> {
    let mut out: Vec<Vec<P2>> = Vec::new();
    let add = |e: &Environment, out: &mut Vec<Vec<P2>>| {
        if !(e.point_free(pos) && e.point_free(goal)) {
            return;
        }
        if let Some(corners) = roadmap_path(e, pos, goal) {
            let mut route = Vec::with_capacity(corners.len() + 2);
            route.push(pos);
            route.extend(corners);
            route.push(goal);
            if !out.contains(&route) {
                out.push(route);
            }
        }
    };
    add(env, &mut out);
    let base = out.first().cloned();
    let count = (snaps.horizon / snaps.step).floor() as usize + 1;
    for k in 0..count {
        let tk = t + k as f64 * snaps.step;
        // The static shortest route, where no mover there blocks it, is that snapshot's shortest
        // too (obstacles added cannot shorten a path): nothing new to find.
        if let Some(r) = &base {
            let clear = r
                .windows(2)
                .all(|w| leg_free(env, movers, w[0], w[1], tk, 0.0));
            if clear {
                continue;
            }
        }
        let mut shapes = env.obstacles.clone();
        shapes.extend(movers.iter().filter(|m| m.present(tk)).map(|m| m.at(tk)));
        // A moved obstacle is the same shape elsewhere, so the build cannot fail on it; were
        // it to, that snapshot would only give no route.
        if let Ok(e) = Environment::with_clearances(
            env.bounds,
            shapes,
            env.robot_radius,
            env.safety_margin,
            env.preferred_clearance,
        ) {
            add(&e, &mut out);
        }
    }
    out
}

/// The earliest-arriving schedule among `routes` from time `t` (each timed by [`time_path`]; ties
/// go to the first): its index and schedule, or `None` when none can be timed.
pub fn earliest(
    env: &Environment,
    traffic: &Traffic,
    routes: &[Vec<P2>],
    t: f64,
) -> Option<(usize, Timed)> {
    let mut best: Option<(usize, Timed)> = None;
    for (i, route) in routes.iter().enumerate() {
        if let Some(s) = time_path(env, traffic, route, t) {
            if best
                .as_ref()
                .map_or(true, |(_, b)| s.arrival() < b.arrival())
            {
                best = Some((i, s));
            }
        }
    }
    best
}

/// One replan in time: the [`snapshot_routes`], then the `extra` routes not among them (e.g.
/// the rest of the route followed, a GA's plan), and the [`earliest`] schedule of them all; with
/// the number of routes timed.
pub fn replan(
    env: &Environment,
    traffic: &Traffic,
    (pos, goal): (P2, P2),
    t: f64,
    snaps: Snapshots,
    extra: &[Vec<P2>],
) -> (usize, Option<Timed>) {
    let mut routes = snapshot_routes(env, &traffic.movers, pos, goal, t, snaps);
    for r in extra {
        if !routes.contains(r) {
            routes.push(r.clone());
        }
    }
    let best = earliest(env, traffic, &routes, t);
    (routes.len(), best.map(|(_, s)| s))
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::geometry::dist;
    use crate::geometry::Shape;
    use crate::motion::Pace;
    use crate::schedule::time_path;

    /// A square crossing the line y = 50 at x = 50, coming up at 10 units/s from y = 10.
    fn crossing_square() -> Mover {
        Mover {
            shape: Shape::rect(P2::new(45.0, 5.0), P2::new(55.0, 15.0)).unwrap(),
            velocity: P2::new(0.0, 10.0),
            appears: f64::NEG_INFINITY,
            disappears: f64::INFINITY,
        }
    }

    #[test]
    fn the_robot_waits_for_a_crossing_square() {
        let env = Environment::new([0.0, 0.0, 100.0, 100.0], vec![], 1.0).unwrap();
        let m = crossing_square();
        let path = [P2::new(10.0, 50.0), P2::new(90.0, 50.0)];
        let ms = std::slice::from_ref(&m);
        // At 10 units/s straight away the robot meets the square in the middle.
        assert!(!leg_free(&env, ms, path[0], path[1], 0.0, 8.0));
        let t = time_path(&env, ms, &path, 0.0, 10.0, 0.1, 20.0).unwrap();
        assert!(t.depart[0] > 0.0, "{t:?}");
        assert!(leg_free(&env, ms, path[0], path[1], t.depart[0], 8.0));
        assert!((t.arrival() - (t.depart[0] + 8.0)).abs() < 1e-12);
        // Refinement never arrives later, and finds the way behind the square: earlier than waiting.
        let pace = Pace {
            speed: 10.0,
            wait_step: 0.1,
            max_wait: 20.0,
            stay: false,
        };
        let traffic = Traffic::new(ms.to_vec(), 0.0, pace);
        let better = refine(&env, &traffic, t.clone(), 0.0, (300, 1));
        assert!(
            better.arrival() < t.arrival(),
            "{} {}",
            better.arrival(),
            t.arrival()
        );
        assert!(better.path.windows(2).all(|w| env.segment_free(w[0], w[1])));
        // A point robot waits too: its clearance is 0 wherever it meets the square, inside or not.
        let point = Environment::new([0.0, 0.0, 100.0, 100.0], vec![], 0.0).unwrap();
        let p = time_path(&point, ms, &path, 0.0, 10.0, 0.1, 20.0).unwrap();
        assert!(p.depart[0] > 0.0, "{p:?}");
        // Without movers: no wait.
        let free = time_path(&env, &[], &path, 2.0, 10.0, 0.1, 20.0).unwrap();
        assert_eq!(free.depart, vec![2.0, 10.0]);
    }

    #[test]
    fn a_skipped_snapshot_would_have_given_the_static_route() {
        // Squares crossing a field of static ones: wherever the skip rule holds (no mover there
        // blocks the static route), the snapshot's own roadmap route is as long as the static one.
        let mut s = Stream::new(7, 0, 0, streams::TIMING);
        let mut checked = 0;
        for _ in 0..40 {
            let statics: Vec<Shape> = (0..6)
                .map(|_| {
                    let (x, y) = (s.range(20.0, 70.0), s.range(10.0, 80.0));
                    Shape::rect(P2::new(x, y), P2::new(x + 8.0, y + 8.0)).unwrap()
                })
                .collect();
            let env = Environment::new([0.0, 0.0, 100.0, 100.0], statics, 1.0).unwrap();
            let (pos, goal) = (P2::new(5.0, 50.0), P2::new(95.0, 50.0));
            let movers: Vec<Mover> = (0..3)
                .map(|_| {
                    let x = s.range(20.0, 80.0);
                    Mover {
                        shape: Shape::rect(P2::new(x, -10.0), P2::new(x + 10.0, 0.0)).unwrap(),
                        velocity: P2::new(0.0, s.range(5.0, 20.0)),
                        appears: f64::NEG_INFINITY,
                        disappears: f64::INFINITY,
                    }
                })
                .collect();
            let Some(corners) = roadmap_path(&env, pos, goal) else {
                continue;
            };
            let mut base = vec![pos];
            base.extend(corners);
            base.push(goal);
            let length = |r: &[P2]| r.windows(2).map(|w| dist(w[0], w[1])).sum::<f64>();
            for k in 0..17 {
                let tk = k as f64 * 0.5;
                let clear = base.windows(2).all(|w| {
                    movers
                        .iter()
                        .all(|m| !m.blocks(w[0], w[1], tk, 0.0, env.radius, env.tol))
                });
                if !clear {
                    continue;
                }
                let mut shapes = env.obstacles.clone();
                shapes.extend(movers.iter().map(|m| m.at(tk)));
                let snap = Environment::new(env.bounds, shapes, 1.0).unwrap();
                if !(snap.point_free(pos) && snap.point_free(goal)) {
                    continue;
                }
                let mut r = vec![pos];
                r.extend(roadmap_path(&snap, pos, goal).unwrap());
                r.push(goal);
                assert!((length(&r) - length(&base)).abs() < 1e-9, "{r:?} {base:?}");
                checked += 1;
            }
        }
        assert!(checked > 100, "{checked}");
    }

    #[test]
    fn with_traffic_the_fitness_costs_the_arrival() {
        use crate::fitness::Costing;
        let env = Environment::new([0.0, 0.0, 100.0, 100.0], vec![], 1.0).unwrap();
        let m = crossing_square();
        let pace = Pace {
            speed: 10.0,
            wait_step: 0.1,
            max_wait: 20.0,
            stay: false,
        };
        let path = [P2::new(10.0, 50.0), P2::new(90.0, 50.0)];
        let w = [1.0, 0.0, 10.0, 0.0];
        let traffic = Traffic::new(vec![m.clone()], 0.0, pace);
        let timed = Costing {
            traffic: Some(&traffic),
            ..Costing::plain(w)
        };
        let t = time_path(&env, std::slice::from_ref(&m), &path, 0.0, 10.0, 0.1, 20.0).unwrap();
        let want = t.arrival() * 10.0 / env.diag;
        assert_eq!(crate::fitness::cost(&env, &timed, &path), want);
        assert!(want > crate::fitness::cost(&env, &Costing::plain(w), &path));
        // No schedule within the waits: one more infeasible segment.
        let wall = Traffic::new(
            vec![Mover {
                shape: Shape::rect(P2::new(40.0, 0.0), P2::new(60.0, 100.0)).unwrap(),
                velocity: P2::new(0.0, 0.0),
                appears: f64::NEG_INFINITY,
                disappears: f64::INFINITY,
            }],
            0.0,
            pace,
        );
        let stuck = Costing {
            traffic: Some(&wall),
            ..Costing::plain(w)
        };
        let c = crate::fitness::cost(&env, &stuck, &path);
        assert_eq!(c, 80.0 / env.diag + 10.0);
    }

    /// In time with `keep_lines` (method ours), a waypoint on a straight leg is a place to wait:
    /// the cost times the path through it. In a corridor one cart crosses the start just after
    /// t = 0 and another the way ahead for a while; waiting short of the second cart's lane
    /// arrives (the exact waits along the three waypoints), while the canonical two-point path
    /// may wait only at the start, where the first cart comes: no schedule.
    #[test]
    fn a_kept_waypoint_on_a_line_is_a_place_to_wait() {
        use crate::fitness::{cost, Costing};
        use crate::metrics::canonicalize_with;
        let env = Environment::new([0.0, 0.0, 10.0, 1.2], vec![], 0.5).unwrap();
        let cart = |x: f64, t0: f64, t1: f64| Mover {
            shape: Shape::circle(P2::new(x, -1.0 - 3.0 * t0 / (t1 - t0)), 0.5).unwrap(),
            velocity: P2::new(0.0, 3.0 / (t1 - t0)),
            appears: t0,
            disappears: f64::INFINITY,
        };
        let pace = Pace {
            speed: 1.0,
            wait_step: 0.0,
            max_wait: 60.0,
            stay: false,
        };
        let traffic = Traffic::new(vec![cart(0.5, 1.0, 4.0), cart(6.0, 2.0, 10.0)], 0.0, pace);
        let path = [P2::new(0.5, 0.6), P2::new(4.5, 0.6), P2::new(9.5, 0.6)];
        let mut kept = Vec::new();
        canonicalize_with(&path, env.tol, false, &mut kept);
        assert_eq!(kept, path);
        canonicalize_with(
            &[path[0], path[0], path[1], path[2]],
            env.tol,
            false,
            &mut kept,
        );
        assert_eq!(kept, path, "duplicates still merge");
        let w = [1.0, 0.0, 10.0, 0.0];
        let timed = Costing {
            traffic: Some(&traffic),
            keep_lines: true,
            ..Costing::plain(w)
        };
        let t = crate::sipp::time_path(&env, &traffic, &path, 0.0).unwrap();
        assert!(
            t.depart[1] - t.arrive[1] > 1.0,
            "it waits at the middle waypoint: {t:?}"
        );
        assert_eq!(cost(&env, &timed, &path), t.arrival() / env.diag);
        let dropped = Costing {
            keep_lines: false,
            ..timed
        };
        assert!(crate::sipp::time_path(&env, &traffic, &[path[0], path[2]], 0.0).is_none());
        assert_eq!(cost(&env, &dropped, &path), 9.0 / env.diag + 10.0);
    }
}
