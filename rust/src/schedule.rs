//! The earliest schedule of a geometric path among moving obstacles: when the robot drives each
//! leg at its top speed and may wait at any waypoint, every leg and every wait checked exactly
//! against the obstacles' known motion (the swept test of [`crate::sweep`]).
//!
//! Twin none (moving obstacles are not the paper's): judged by closed-form closest approach and
//! sampled space-time clearance (`tests/test_timing.py`, `test_moving_union.py`,
//! `test_trajectories.py`, `test_backends.py`).
//!
//! The search is depth first over the waypoints: at each, the waits 0, Δ, 2Δ, … (up to the
//! longest wait) are tried in order, the first whose wait and next leg are free is followed, and a
//! dead end makes the previous waypoint try its next wait. States that failed once (waypoint,
//! arrival time in steps of Δ) are not tried again, and the search gives up after
//! [`leg_budget`] waits tried.

use crate::blocking::Traffic;
use crate::config::never;
use crate::environment::Environment;
use crate::geometry::{dist, P2};
use crate::motion::{Mover, Pace};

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
        && !(env.point_robot() && union_blocks_of(env, movers, 0..movers.len(), a, b, t, span))
}

/// [`leg_free`] for a statically free leg among the movers `ids` (ascending), which the caller
/// knows to hold every mover that may come within the robot's clearance of the leg while present
/// (a bucket query over its box).
pub fn leg_free_among(
    env: &Environment,
    movers: &[Mover],
    ids: &[u32],
    (a, b): (P2, P2),
    t: f64,
    span: f64,
) -> bool {
    let ids = || ids.iter().map(|&i| i as usize);
    ids().all(|i| !movers[i].blocks(a, b, t, span, env.radius, env.tol))
        && !(env.point_robot() && union_blocks_of(env, movers, ids(), a, b, t, span))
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
    union_blocks_of(env, movers, 0..movers.len(), a, b, t, span)
}

/// [`union_blocks`] among the movers `ids` (ascending).
fn union_blocks_of(
    env: &Environment,
    movers: &[Mover],
    ids: impl Iterator<Item = usize>,
    a: P2,
    b: P2,
    t: f64,
    span: f64,
) -> bool {
    TOUCHING.with(|cell| {
        let s = &mut *cell.borrow_mut();
        s.movers.clear();
        s.instants.clear();
        for k in ids {
            let m = &movers[k];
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
            (present, &s.instants),
            env.bounds,
            (a, b),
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
        stay: false,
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
    if !statically_free(env, path, halted)? {
        return Some(None);
    }
    let mut s = Search::default();
    let found = schedule_until(env, movers, path, t0, pace, &mut s, halted)?;
    Some(found.then(|| Timed {
        path: path.to_vec(),
        arrive: s.arrive,
        depart: s.depart,
    }))
}

/// True when every leg of `path` is free of the static obstacles; `None` once `halted` says so
/// (asked every [`HALT_EVERY`] legs).
pub fn statically_free(env: &Environment, path: &[P2], halted: &dyn Fn() -> bool) -> Option<bool> {
    for (i, w) in path.windows(2).enumerate() {
        if i % HALT_EVERY == 0 && halted() {
            return None;
        }
        if !env.segment_free(w[0], w[1]) {
            return Some(false);
        }
    }
    Some(true)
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
        ..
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

impl Traffic {
    /// [`Traffic::arrival_length`] by the stepped search (a positive `wait_step`). No
    /// allocation: the search's buffers are the thread's.
    pub(crate) fn stepped_arrival_length(
        &self,
        env: &Environment,
        path: &[P2],
        length: f64,
    ) -> (f64, bool) {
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
