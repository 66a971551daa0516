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
//! [`leg_budget`] waits tried.

use crate::environment::Environment;
use crate::geometry::{dist, Shape, P2};
use crate::operators::MUTATION_STEP_REL;
use crate::rng::{streams, Stream};
use crate::visibility::{never, roadmap_path};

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
    /// Does the robot's disc of `radius` moving a → b during [t, t + span] come nearer this
    /// obstacle than the segments' tolerance policy allows (as a static obstacle's
    /// `blocks_segment`: nearer than radius − tol, or for a point robot deeper inside than tol)?
    /// In its frame the robot sweeps a − v·t → b − v·(t + span). False when the obstacle is absent
    /// throughout. Boxes apart by the clearance needed decide without the exact test.
    pub fn blocks(&self, a: P2, b: P2, t: f64, span: f64, radius: f64, tol: f64) -> bool {
        if t + span < self.appears || t >= self.disappears {
            return false;
        }
        let (ra, rb) = self.frame(a, b, t, span);
        let (lo, hi) = self.shape.aabb();
        let dx = (lo.x - ra.x.max(rb.x)).max(ra.x.min(rb.x) - hi.x).max(0.0);
        let dy = (lo.y - ra.y.max(rb.y)).max(ra.y.min(rb.y) - hi.y).max(0.0);
        if radius > tol {
            let need = radius - tol;
            if dx >= need || dy >= need || dx * dx + dy * dy >= need * need {
                return false;
            }
        } else if dx > 0.0 || dy > 0.0 {
            return false;
        }
        self.shape
            .blocks_segment(ra, rb, radius, tol, &mut Vec::new())
    }

    /// The robot's segment a → b over [t, t + span] in this obstacle's frame (where the
    /// obstacle stays at its time-0 place): a − v·t → b − v·(t + span).
    pub fn frame(&self, a: P2, b: P2, t: f64, span: f64) -> (P2, P2) {
        let v = self.velocity;
        (
            P2::new(a.x - v.x * t, a.y - v.y * t),
            P2::new(b.x - v.x * (t + span), b.y - v.y * (t + span)),
        )
    }

    /// Is the obstacle there at time t (seconds)?
    pub fn present(&self, t: f64) -> bool {
        self.appears <= t && t < self.disappears
    }

    /// The obstacle where it is at time t: its shape moved by velocity · t.
    pub fn at(&self, t: f64) -> Shape {
        self.shape
            .translated(P2::new(self.velocity.x * t, self.velocity.y * t))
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
/// [t, t + span] (a = b: waiting), by the tolerance policy of the segments: each mover alone, then
/// (a point robot) the union of the movers, the static obstacles and the outside of the bounds
/// that it touches ([`union_blocks`]).
pub fn leg_free(env: &Environment, movers: &[Mover], a: P2, b: P2, t: f64, span: f64) -> bool {
    movers
        .iter()
        .all(|m| !m.blocks(a, b, t, span, env.radius, env.tol))
        && !(env.point_robot() && union_blocks(env, movers, a, b, t, span))
}

/// The contacts of one [`union_blocks`] test, reused per thread.
#[derive(Default)]
struct Touching {
    statics: Vec<usize>,
    /// (mover, the robot's segment in its frame).
    movers: Vec<(usize, P2, P2)>,
    instants: Vec<f64>,
    union: crate::contact::Scratch,
}

thread_local! {
    static TOUCHING: std::cell::RefCell<Touching> = std::cell::RefCell::new(Touching::default());
}

/// Point robot, a → b over [t, t + span] entering no obstacle alone: does it pass, at some
/// instant, through the interior of the union of what is there then — movers within `tol` of it
/// (each in its own frame), static obstacles and the outside of the bounds (a wall of touching
/// movers, a mover flush with a wall or the frame)? Without a mover touching the leg the static
/// test (`Environment::segment_free`) has decided already.
pub fn union_blocks(env: &Environment, movers: &[Mover], a: P2, b: P2, t: f64, span: f64) -> bool {
    TOUCHING.with(|cell| {
        let s = &mut *cell.borrow_mut();
        s.movers.clear();
        s.instants.clear();
        for (k, m) in movers.iter().enumerate() {
            if t + span < m.appears || t >= m.disappears {
                continue;
            }
            let (ra, rb) = m.frame(a, b, t, span);
            if crate::contact::near_segment(&m.shape, ra, rb, env.tol) {
                s.movers.push((k, ra, rb));
                if span > 0.0 {
                    for edge in [m.appears, m.disappears] {
                        s.instants.push((edge - t) / span);
                    }
                }
            }
        }
        if s.movers.is_empty() {
            return false;
        }
        if env.collect_contacts(a, b, &mut s.statics) {
            return true; // a static obstacle blocks it alone (callers test that first)
        }
        let ns = s.statics.len();
        let (statics, touching) = (&s.statics, &s.movers);
        let contact = |i: usize| {
            if i < ns {
                (&env.obstacles[statics[i]], a, b)
            } else {
                let (k, ra, rb) = touching[i - ns];
                (&movers[k].shape, ra, rb)
            }
        };
        let present =
            |i: usize, tau: f64| i < ns || movers[touching[i - ns].0].present(t + tau * span);
        crate::contact::covers_in_frames(
            ns + touching.len(),
            contact,
            present,
            env.bounds,
            (a, b),
            &s.instants,
            env.tol,
            &mut s.union,
        )
    })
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
    let pace = Pace {
        speed,
        wait_step,
        max_wait,
    };
    time_path_until(env, movers, path, t0, pace, &never).flatten()
}

/// [`time_path`], asking `halted` (a time limit, Ctrl-C) every [`HALT_EVERY`] legs tested and
/// waits tried: `None` once it says so, else the schedule found or not.
pub fn time_path_until(
    env: &Environment,
    movers: &[Mover],
    path: &[P2],
    t0: f64,
    pace: Pace,
    halted: &dyn Fn() -> bool,
) -> Option<Option<Timed>> {
    for (i, w) in path.windows(2).enumerate() {
        if i % HALT_EVERY == 0 && halted() {
            return None;
        }
        if !env.segment_free(w[0], w[1]) {
            return Some(None);
        }
    }
    let mut s = Search::default();
    let found = schedule_until(env, movers, path, t0, pace, &mut s, halted)?;
    Some(found.then(|| Timed {
        path: path.to_vec(),
        arrive: s.arrive,
        depart: s.depart,
    }))
}

/// Legs (or waits) tried between two asks of the halting check.
pub const HALT_EVERY: usize = 256;

/// The buffers of one [`schedule`] search (reused per thread by the fitness).
#[derive(Default)]
struct Search {
    failed: std::collections::HashSet<(usize, i64)>,
    arrive: Vec<f64>,
    depart: Vec<f64>,
}

thread_local! {
    static SEARCH: std::cell::RefCell<Search> = std::cell::RefCell::new(Search::default());
}

/// The search of [`time_path`] along a path whose legs are free of the static obstacles (the
/// caller knows): fills `s.arrive` / `s.depart`; false when no schedule exists.
fn schedule(
    env: &Environment,
    movers: &[Mover],
    path: &[P2],
    t0: f64,
    pace: Pace,
    s: &mut Search,
) -> bool {
    schedule_until(env, movers, path, t0, pace, s, &never).unwrap_or(false)
}

/// [`schedule`], `None` once `halted` says so (asked every [`HALT_EVERY`] waits tried).
fn schedule_until(
    env: &Environment,
    movers: &[Mover],
    path: &[P2],
    t0: f64,
    pace: Pace,
    s: &mut Search,
    halted: &dyn Fn() -> bool,
) -> Option<bool> {
    let Pace {
        speed,
        wait_step,
        max_wait,
    } = pace;
    let waits = (max_wait / wait_step).floor() as usize;
    s.failed.clear();
    s.arrive.clear();
    s.arrive.push(t0);
    s.depart.clear();
    let found = depth_first(env, movers, path, t0, (speed, wait_step, waits), s, halted)?;
    if found {
        s.depart.push(s.arrive[s.arrive.len() - 1]);
    }
    Some(found)
}

/// One waypoint of the search's stack: reached at `t`, the next wait to try `k`.
struct Frame {
    i: usize,
    t: f64,
    k: usize,
}

/// The depth-first search of [`time_path`] from waypoint 0 at `t0`, with an explicit stack (a
/// path of 100 000 waypoints would overflow the thread's): at each waypoint, the waits 0, Δ, 2Δ,
/// … in order, the first whose wait and next leg are free followed; a waypoint whose waits are
/// all tried is a failed state (waypoint, arrival in steps of Δ), not tried again; the search
/// ends after [`leg_budget`] waits tried (no schedule). `None`: halted.
fn depth_first(
    env: &Environment,
    movers: &[Mover],
    path: &[P2],
    t0: f64,
    (speed, step, waits): (f64, f64, usize),
    s: &mut Search,
    halted: &dyn Fn() -> bool,
) -> Option<bool> {
    let last = path.len() - 1;
    let key = |i: usize, t: f64| (i, (t / step).floor() as i64);
    if last == 0 {
        return Some(true);
    }
    if s.failed.contains(&key(0, t0)) {
        return Some(false);
    }
    let mut stack = vec![Frame { i: 0, t: t0, k: 0 }];
    let mut budget = leg_budget(path.len());
    while let Some(f) = stack.last_mut() {
        let (i, t) = (f.i, f.t);
        let (a, b) = (path[i], path[i + 1]);
        let span = dist(a, b) / speed;
        let mut entered = false;
        while f.k <= waits {
            if budget == 0 {
                return Some(false); // out of tests: no schedule (a count, so the same on every machine)
            }
            budget -= 1;
            if budget % HALT_EVERY == 0 && halted() {
                return None;
            }
            let w = f.k as f64 * step;
            f.k += 1;
            if !leg_free(env, movers, a, a, t, w) {
                f.k = waits + 1; // a longer wait contains this one
                break;
            }
            let leave = t + w;
            if leg_free(env, movers, a, b, leave, span) {
                let next = leave + span;
                if i + 1 == last {
                    s.depart.push(leave);
                    s.arrive.push(next);
                    return Some(true);
                }
                if !s.failed.contains(&key(i + 1, next)) {
                    s.depart.push(leave);
                    s.arrive.push(next);
                    entered = true;
                    break;
                }
            }
        }
        if entered {
            let (i, t) = (i + 1, s.arrive[s.arrive.len() - 1]);
            stack.push(Frame { i, t, k: 0 });
            continue;
        }
        // Every wait here tried: a failed state; back to the previous waypoint's next wait.
        s.failed.insert(key(i, t));
        stack.pop();
        if !stack.is_empty() {
            s.depart.pop();
            s.arrive.pop();
        }
    }
    Some(false)
}

/// Waits tried by one [`time_path`] search at most, over all its waypoints: beyond, it reports no
/// schedule (a long path among many movers would otherwise try every wait at every waypoint);
/// four a leg on paths of over 5 000 legs ([`leg_budget`]).
pub const LEG_BUDGET: usize = 20_000;

/// The waits a search along `n` waypoints may try: [`LEG_BUDGET`], or four a leg when more.
pub fn leg_budget(n: usize) -> usize {
    LEG_BUDGET.max(4 * n.saturating_sub(1))
}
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
    let pace = Pace {
        speed,
        wait_step,
        max_wait,
    };
    refine_until(env, movers, timed, t0, pace, (iterations, seed), &never)
}

/// [`refine`], stopping with the best schedule so far once `halted` says so (asked before each
/// try and within its timing).
pub fn refine_until(
    env: &Environment,
    movers: &[Mover],
    timed: Timed,
    t0: f64,
    pace: Pace,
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
        if let Some(Some(t)) = time_path_until(env, movers, &path, t0, pace, halted) {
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

/// How a route is timed: `speed` (units per second) and waits up to `max_wait` in steps of
/// `wait_step` (seconds) at each waypoint, as [`time_path`] takes them.
#[derive(Clone, Copy, Debug)]
pub struct Pace {
    pub speed: f64,
    pub wait_step: f64,
    pub max_wait: f64,
}

/// What planning in time needs besides the static obstacles: the movers, when the robot leaves
/// the start (seconds) and its pace. With it, the fitness's length term is the distance the robot
/// could have driven by its earliest arrival, (arrival − `t0`) · speed, waits included; a path
/// with no schedule counts one more infeasible segment (see `crate::fitness::terms`).
#[derive(Clone, Debug)]
pub struct Traffic {
    pub movers: Vec<Mover>,
    pub t0: f64,
    pub pace: Pace,
}

impl Traffic {
    /// The length term of a statically free `path` and whether it could not be timed: the
    /// distance equivalent of its earliest arrival, or (its length, true). No allocation: the
    /// search's buffers are the thread's.
    pub fn arrival_length(&self, env: &Environment, path: &[P2], length: f64) -> (f64, bool) {
        let p = self.pace;
        SEARCH.with(|cell| {
            let s = &mut *cell.borrow_mut();
            if schedule(env, &self.movers, path, self.t0, p, s) {
                ((s.arrive[s.arrive.len() - 1] - self.t0) * p.speed, false)
            } else {
                (length, true)
            }
        })
    }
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
    movers: &[Mover],
    routes: &[Vec<P2>],
    t: f64,
    pace: Pace,
) -> Option<(usize, Timed)> {
    let mut best: Option<(usize, Timed)> = None;
    for (i, route) in routes.iter().enumerate() {
        if let Some(s) = time_path(
            env,
            movers,
            route,
            t,
            pace.speed,
            pace.wait_step,
            pace.max_wait,
        ) {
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
#[allow(clippy::too_many_arguments)] // the replan's inputs, as the simulation holds them
pub fn replan(
    env: &Environment,
    movers: &[Mover],
    pos: P2,
    goal: P2,
    t: f64,
    snaps: Snapshots,
    pace: Pace,
    extra: &[Vec<P2>],
) -> (usize, Option<Timed>) {
    let mut routes = snapshot_routes(env, movers, pos, goal, t, snaps);
    for r in extra {
        if !routes.contains(r) {
            routes.push(r.clone());
        }
    }
    let best = earliest(env, movers, &routes, t, pace);
    (routes.len(), best.map(|(_, s)| s))
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let better = refine(&env, ms, t.clone(), 0.0, 10.0, 0.1, 20.0, 300, 1);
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
        let env = Environment::new([0.0, 0.0, 100.0, 100.0], vec![], 1.0).unwrap();
        let m = crossing_square();
        let pace = Pace {
            speed: 10.0,
            wait_step: 0.1,
            max_wait: 20.0,
        };
        let path = [P2::new(10.0, 50.0), P2::new(90.0, 50.0)];
        let w = [1.0, 0.0, 10.0, 0.0];
        let timed = Environment::new([0.0, 0.0, 100.0, 100.0], vec![], 1.0)
            .unwrap()
            .with_traffic(Some(Traffic {
                movers: vec![m.clone()],
                t0: 0.0,
                pace,
            }));
        let t = time_path(&env, std::slice::from_ref(&m), &path, 0.0, 10.0, 0.1, 20.0).unwrap();
        let want = t.arrival() * 10.0 / env.diag;
        assert_eq!(crate::fitness::cost(&timed, &w, &path), want);
        assert!(want > crate::fitness::cost(&env, &w, &path));
        // No schedule within the waits: one more infeasible segment.
        let stuck = Environment::new([0.0, 0.0, 100.0, 100.0], vec![], 1.0)
            .unwrap()
            .with_traffic(Some(Traffic {
                movers: vec![Mover {
                    shape: Shape::rect(P2::new(40.0, 0.0), P2::new(60.0, 100.0)).unwrap(),
                    velocity: P2::new(0.0, 0.0),
                    appears: f64::NEG_INFINITY,
                    disappears: f64::INFINITY,
                }],
                t0: 0.0,
                pace,
            }));
        let c = crate::fitness::cost(&stuck, &w, &path);
        assert_eq!(c, 80.0 / env.diag + 10.0);
    }
}
