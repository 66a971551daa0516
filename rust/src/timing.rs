//! Timed paths among moving obstacles: for a geometric path, the earliest arrival when the robot
//! drives each leg at its top speed and may wait at any waypoint, every leg and every wait checked
//! exactly against the obstacles' known motion (the swept test of [`crate::sweep`]).
//!
//! Twin: `gapath_rs.reference.timing`.
//!
//! The search is depth first over the waypoints: at each, the waits 0, Δ, 2Δ, … (up to the
//! longest wait) are tried in order, the first whose wait and next leg are free is followed, and a
//! dead end makes the previous waypoint try its next wait. States that failed once (waypoint,
//! arrival time in steps of Δ) are not tried again, and the search gives up after
//! [`LEG_BUDGET`] waits tried.

use crate::environment::Environment;
use crate::geometry::{dist, Shape, P2};
use crate::operators::MUTATION_STEP_REL;
use crate::rng::{streams, Stream};

/// An obstacle in motion: its shape at time 0, its velocity (units per second) and the window
/// [`appears`, `disappears`) in which it is there (seconds; ±inf: always).
#[derive(Clone, Debug)]
pub struct Mover {
    pub shape: Shape,
    pub velocity: P2,
    pub appears: f64,
    pub disappears: f64,
}

impl Mover {
    /// Clearance of the robot's disc of `radius` moving a → b during [t, t + span] against this
    /// obstacle (in its frame the robot sweeps a − v·t → b − v·(t + span)); +inf when the obstacle
    /// is absent throughout.
    pub fn clearance(&self, a: P2, b: P2, t: f64, span: f64, radius: f64) -> f64 {
        if t + span < self.appears || t >= self.disappears {
            return f64::INFINITY;
        }
        let v = self.velocity;
        let ra = P2::new(a.x - v.x * t, a.y - v.y * t);
        let rb = P2::new(b.x - v.x * (t + span), b.y - v.y * (t + span));
        self.shape.distance_to_segment(ra, rb) - radius
    }
}

/// A timed path: the waypoints, when the robot reaches each and when it leaves it (seconds; the
/// difference is its wait there), and the arrival at the goal.
#[derive(Clone, Debug, PartialEq)]
pub struct Timed {
    pub path: Vec<P2>,
    pub arrive: Vec<f64>,
    pub depart: Vec<f64>,
}

impl Timed {
    /// Seconds at the goal.
    pub fn arrival(&self) -> f64 {
        self.arrive[self.arrive.len() - 1]
    }
}

/// True when the disc (radius `env.radius`) stays clear of every mover during a → b over
/// [t, t + span] (a = b: waiting), by the tolerance policy of the segments.
pub fn leg_free(env: &Environment, movers: &[Mover], a: P2, b: P2, t: f64, span: f64) -> bool {
    movers
        .iter()
        .all(|m| m.clearance(a, b, t, span, env.radius) >= -env.tol)
}

/// The earliest schedule along `path` from time `t0` at `speed` (units per second), waiting up to
/// `max_wait` seconds in steps of `wait_step` at each waypoint, with every leg free of the static
/// obstacles (`env`) and of the `movers`; `None` when no such schedule exists (within the waits).
pub fn time_path(
    env: &Environment,
    movers: &[Mover],
    path: &[P2],
    t0: f64,
    speed: f64,
    wait_step: f64,
    max_wait: f64,
) -> Option<Timed> {
    if path.windows(2).any(|w| !env.segment_free(w[0], w[1])) {
        return None;
    }
    let waits = (max_wait / wait_step).floor() as usize;
    let mut failed = std::collections::HashSet::new();
    let mut arrive = vec![t0];
    let mut depart = Vec::with_capacity(path.len());
    let mut budget = LEG_BUDGET;
    if go(
        env,
        movers,
        path,
        0,
        t0,
        (speed, wait_step, waits),
        &mut failed,
        &mut budget,
        &mut arrive,
        &mut depart,
    ) {
        depart.push(arrive[arrive.len() - 1]);
        Some(Timed {
            path: path.to_vec(),
            arrive,
            depart,
        })
    } else {
        None
    }
}

/// The depth-first step of [`time_path`] at waypoint i, reached at time t.
#[allow(clippy::too_many_arguments)] // the search's state, threaded through the recursion
fn go(
    env: &Environment,
    movers: &[Mover],
    path: &[P2],
    i: usize,
    t: f64,
    (speed, step, waits): (f64, f64, usize),
    failed: &mut std::collections::HashSet<(usize, i64)>,
    budget: &mut usize,
    arrive: &mut Vec<f64>,
    depart: &mut Vec<f64>,
) -> bool {
    if i + 1 == path.len() {
        return true;
    }
    let key = (i, (t / step).floor() as i64);
    if failed.contains(&key) {
        return false;
    }
    let (a, b) = (path[i], path[i + 1]);
    let span = dist(a, b) / speed;
    for k in 0..=waits {
        if *budget == 0 {
            return false; // out of tests: no schedule (a count, so the same on every machine)
        }
        *budget -= 1;
        let w = k as f64 * step;
        if !leg_free(env, movers, a, a, t, w) {
            break; // a longer wait contains this one
        }
        let leave = t + w;
        if leg_free(env, movers, a, b, leave, span) {
            depart.push(leave);
            arrive.push(leave + span);
            if go(
                env,
                movers,
                path,
                i + 1,
                leave + span,
                (speed, step, waits),
                failed,
                budget,
                arrive,
                depart,
            ) {
                return true;
            }
            depart.pop();
            arrive.pop();
        }
    }
    failed.insert(key);
    false
}

/// Waits tried by one [`time_path`] search at most, over all its waypoints: beyond, it reports no
/// schedule (a long path among many movers would otherwise try every wait at every waypoint).
pub const LEG_BUDGET: usize = 20_000;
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
#[allow(clippy::too_many_arguments)] // the schedule's settings, as time_path takes them
pub fn refine(
    env: &Environment,
    movers: &[Mover],
    timed: Timed,
    t0: f64,
    speed: f64,
    wait_step: f64,
    max_wait: f64,
    iterations: usize,
    seed: u64,
) -> Timed {
    let mut s = Stream::new(seed, 0, 0, streams::TIMING);
    let h = MUTATION_STEP_REL * env.diag;
    let mut best = timed;
    for _ in 0..iterations {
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
        if let Some(t) = time_path(env, movers, &path, t0, speed, wait_step, max_wait) {
            if t.arrival() < best.arrival() {
                best = t;
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_robot_waits_for_a_crossing_square() {
        let env = Environment::new([0.0, 0.0, 100.0, 100.0], vec![], 1.0).unwrap();
        // A square crossing the line y = 50 at x = 50, coming up at 10 units/s from y = 10.
        let m = Mover {
            shape: Shape::rect(P2::new(45.0, 5.0), P2::new(55.0, 15.0)).unwrap(),
            velocity: P2::new(0.0, 10.0),
            appears: f64::NEG_INFINITY,
            disappears: f64::INFINITY,
        };
        let path = [P2::new(10.0, 50.0), P2::new(90.0, 50.0)];
        let ms = std::slice::from_ref(&m);
        // At 10 units/s straight away the robot meets the square in the middle.
        assert!(!leg_free(&env, ms, path[0], path[1], 0.0, 8.0));
        let t = time_path(&env, ms, &path, 0.0, 10.0, 0.1, 20.0).unwrap();
        assert!(t.depart[0] > 0.0, "{t:?}");
        assert!(leg_free(&env, ms, path[0], path[1], t.depart[0], 8.0));
        assert!((t.arrival() - (t.depart[0] + 8.0)).abs() < 1e-12);
        // Refinement never arrives later, and finds the way behind the square: earlier than waiting.
        let better = refine(&env, ms, t.clone(), 0.0, 10.0, 0.1, 20.0, 300, 1);
        assert!(
            better.arrival() < t.arrival(),
            "{} {}",
            better.arrival(),
            t.arrival()
        );
        assert!(better.path.windows(2).all(|w| env.segment_free(w[0], w[1])));
        // Without movers: no wait.
        let free = time_path(&env, &[], &path, 2.0, 10.0, 0.1, 20.0).unwrap();
        assert_eq!(free.depart, vec![2.0, 10.0]);
    }
}
