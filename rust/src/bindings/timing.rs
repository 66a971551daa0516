//! Timed paths among moving obstacles: `time_path`.

use pyo3::prelude::*;

use super::conversion::{
    check_limit, err, fpt, fpts, guarded, tuples, Deadline, ObstacleArg, SignalWatch,
};
use super::environment::PyEnvironment;
use crate::blocking::Traffic;
use crate::motion::{Mover, Pace};
use crate::timing;
use crate::{schedule, sipp};

/// One moving obstacle: the obstacle where it is at time 0, its velocity, and its presence window
/// (None: always).
pub type MoverArg = (ObstacleArg, (f64, f64), Option<f64>, Option<f64>);
/// How a plan in time moves (a `gapath_rs.params.Pace`, read by attribute): the start's time t0
/// in s, speed in units/s, wait_step and max_wait in s, and whether it stays at its goal.
#[derive(FromPyObject)]
pub struct PaceArg {
    pub t0: f64,
    pub speed: f64,
    pub wait_step: f64,
    pub max_wait: f64,
    pub stay: bool,
}
/// Planning in time (a `gapath_rs.params.Traffic`): the movers' pieces and the pace.
#[derive(FromPyObject)]
pub struct TrafficArg {
    pub movers: Vec<MoverArg>,
    pub pace: PaceArg,
}
/// A timed path: its waypoints, arrival and departure times.
type TimedTuple = (Vec<(f64, f64)>, Vec<f64>, Vec<f64>);

/// The earliest schedule along `path` from time `t0` at `speed` (units/s), waiting exactly
/// (`wait_step` 0: safe intervals, up to `max_wait` s a leg in all) or up to `max_wait` s in
/// steps of `wait_step` s at each waypoint, every leg free of `env`'s obstacles
/// and of the `movers`, then refined on its arrival by `iterations` tries (stream `seed`):
/// (path, arrival times, departure times) per waypoint, or None.
#[pyfunction]
#[pyo3(signature = (env, traffic, path, iterations=0, seed=0, time_limit_s=None))]
pub fn time_path(
    py: Python<'_>,
    env: &PyEnvironment,
    traffic: TrafficArg,
    path: Vec<(f64, f64)>,
    iterations: usize,
    seed: u64,
    time_limit_s: Option<f64>,
) -> PyResult<Option<TimedTuple>> {
    let p = fpts(&path, "path")?;
    if p.len() < 2 {
        return Err(err(format!(
            "path: needs at least 2 points, got {}",
            p.len()
        )));
    }
    let traffic = to_traffic(&traffic)?;
    let (e, t0) = (&env.env, traffic.t0);
    if iterations > 1_000_000 {
        return Err(err(format!("iterations: at most 10^6, got {iterations}")));
    }
    check_limit(time_limit_s)?;
    let (over, watch) = (Deadline::new(time_limit_s), SignalWatch::new(py)?);
    let halted = || over.passed() || watch.check();
    let found = py.detach(|| {
        guarded("time_path", || {
            // The schedule's search halted: no answer; the refinement halted: the best so far.
            sipp::time_path_until(e, &traffic, &p, t0, &halted).map(|found| {
                found.map(|t| {
                    let tries = (iterations, seed);
                    timing::refine_until(e, &traffic, t, t0, tries, &halted)
                })
            })
        })
    })?;
    let found = watch
        .outcome(found)?
        .ok_or_else(|| over.error("time_path"))?;
    Ok(found.map(|t| (tuples(&t.path), t.arrive, t.depart)))
}

/// The earliest timed path from `start` at the pace's `t0` to `goal` at its `speed` (units/s)
/// among the `traffic`'s movers (its waits are exact, not its pace's steps), through (`through`)
/// the free `extra` points and (with `corners`) `env`'s corners, waiting
/// wherever it pays (exact waits: safe intervals), arriving within `horizon` s of `t0`: (path,
/// arrival times, departure times), or None when there is none.
#[pyfunction]
#[pyo3(signature = (env, traffic, start, goal, through, horizon, time_limit_s=None))]
pub fn earliest_path(
    env: &Bound<'_, PyEnvironment>,
    traffic: TrafficArg,
    start: (f64, f64),
    goal: (f64, f64),
    through: (Vec<(f64, f64)>, bool),
    horizon: f64,
    time_limit_s: Option<f64>,
) -> PyResult<Option<TimedTuple>> {
    let py = env.py();
    let (a, b) = (fpt(start, "start")?, fpt(goal, "goal")?);
    let (extra, corners) = (fpts(&through.0, "extra")?, through.1);
    if extra.len() > crate::sipp::MAX_POINTS {
        return Err(err(format!(
            "extra: at most {} points, got {} (each expanded point keeps a row of every other)",
            crate::sipp::MAX_POINTS,
            extra.len()
        )));
    }
    let Traffic {
        movers, t0, pace, ..
    } = to_traffic(&traffic)?;
    let stay = pace.stay;
    let speed = pace.speed;
    if !(horizon.is_finite() && horizon > 0.0) {
        return Err(err(format!(
            "horizon: must be finite and > 0 s, got {horizon}"
        )));
    }
    let e = &env.get().env;
    e.check_endpoint(a, "start").map_err(err)?;
    e.check_endpoint(b, "goal").map_err(err)?;
    check_limit(time_limit_s)?;
    let (over, watch) = (Deadline::new(time_limit_s), SignalWatch::new(py)?);
    let halted = || over.passed() || watch.check();
    let found = py.detach(|| {
        guarded("earliest_path", || {
            let points = (&extra[..], corners);
            let times = (t0, speed, horizon);
            crate::sipp::earliest(e, &movers, (a, b), points, times, stay, &halted)
        })
    })?;
    let found = watch
        .outcome(found)?
        .ok_or_else(|| over.error("earliest_path"))?;
    Ok(found.map(|t| (tuples(&t.path), t.arrive, t.depart)))
}

/// Point robot (`env`'s radius within its tolerance): does the leg a → b over [t, t + span]
/// (seconds; a = b: standing still) pass through the interior of the union of the `movers`
/// touching it, `env`'s static obstacles and the outside of its bounds, at some instant? (Each
/// obstacle alone is `swept_blocks`; false for a disc robot, whose distance test sees touching
/// obstacles.)
#[pyfunction]
pub fn union_blocks(
    py: Python<'_>,
    env: &PyEnvironment,
    movers: Vec<MoverArg>,
    a: (f64, f64),
    b: (f64, f64),
    t: f64,
    span: f64,
) -> PyResult<bool> {
    let (a, b) = (fpt(a, "a")?, fpt(b, "b")?);
    if !(t.is_finite() && span.is_finite() && span >= 0.0) {
        return Err(err(format!(
            "t and span: need finite seconds with span >= 0, got {t}, {span}"
        )));
    }
    let movers = to_movers(&movers)?;
    let e = &env.env;
    py.detach(|| {
        guarded("union_blocks", || {
            e.point_robot() && schedule::union_blocks(e, &movers, a, b, t, span)
        })
    })
}

/// The movers from their Python form; errors name the mover.
pub fn to_movers(movers: &[MoverArg]) -> PyResult<Vec<Mover>> {
    movers
        .iter()
        .enumerate()
        .map(|(i, (o, v, appears, disappears))| {
            Ok(Mover {
                shape: o.shape().map_err(|e| err(format!("movers[{i}] {e}")))?,
                velocity: fpt(*v, &format!("movers[{i}].velocity"))?,
                appears: appears.unwrap_or(f64::NEG_INFINITY),
                disappears: disappears.unwrap_or(f64::INFINITY),
            })
        })
        .collect()
}

/// ValueError unless the start time, speed and waits are usable (a `wait_step` of 0: exact waits).
pub fn check_pace(t0: f64, speed: f64, wait_step: f64, max_wait: f64) -> PyResult<()> {
    if !speed.is_finite() || speed <= 0.0 {
        return Err(err(format!("speed: must be finite and > 0, got {speed}")));
    }
    if !wait_step.is_finite() || wait_step < 0.0 {
        return Err(err(format!(
            "wait_step: must be finite and >= 0 (0: exact waits), got {wait_step}"
        )));
    }
    if !t0.is_finite() || !max_wait.is_finite() || max_wait < 0.0 {
        return Err(err(format!(
            "t0 and max_wait must be finite (max_wait >= 0), got {t0}, {max_wait}"
        )));
    }
    if wait_step > 0.0 && max_wait / wait_step > 1e6 {
        return Err(err(format!(
            "max_wait: {max_wait} s in steps of {wait_step} s is more than 10^6 waits"
        )));
    }
    Ok(())
}

/// One replan in time from `pos` at time `t0`: the roadmap's routes to `goal` around the static
/// obstacles and around the movers' snapshots every `step` s up to `horizon` s ahead, plus the
/// `extra` routes, each timed (speed in units/s, waits in s): (routes timed, the earliest
/// schedule as (path, arrival times, departure times) or None).
#[pyfunction]
#[pyo3(signature = (env, traffic, pos, goal, step, horizon, extra))]
pub fn timed_replan(
    env: &Bound<'_, PyEnvironment>,
    traffic: TrafficArg,
    pos: (f64, f64),
    goal: (f64, f64),
    step: f64,
    horizon: f64,
    extra: Vec<Vec<(f64, f64)>>,
) -> PyResult<(usize, Option<TimedTuple>)> {
    let py = env.py();
    let traffic = to_traffic(&traffic)?;
    if !(step.is_finite() && step > 0.0 && horizon.is_finite() && horizon >= 0.0) {
        return Err(err(format!(
            "step and horizon: need step > 0 and horizon >= 0 (seconds), got {step}, {horizon}"
        )));
    }
    if horizon / step > 1e4 {
        return Err(err(format!(
            "horizon: {horizon} s in steps of {step} s is more than 10^4 snapshots"
        )));
    }
    let (pos, goal) = (fpt(pos, "pos")?, fpt(goal, "goal")?);
    let extra = extra
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let p = fpts(r, &format!("extra[{i}]"))?;
            if p.len() < 2 {
                return Err(err(format!("extra[{i}]: needs at least 2 points")));
            }
            Ok(p)
        })
        .collect::<PyResult<Vec<_>>>()?;
    let e = &env.get().env;
    let snaps = timing::Snapshots { step, horizon };
    let (count, found) = py.detach(|| {
        guarded("timed_replan", || {
            timing::replan(e, &traffic, (pos, goal), traffic.t0, snaps, &extra)
        })
    })?;
    Ok((count, found.map(|t| (tuples(&t.path), t.arrive, t.depart))))
}

/// The traffic of a plan in time from its Python form; errors name the field.
pub fn to_traffic(arg: &TrafficArg) -> PyResult<Traffic> {
    let PaceArg {
        t0,
        speed,
        wait_step,
        max_wait,
        stay,
    } = arg.pace;
    check_pace(t0, speed, wait_step, max_wait)?;
    if stay && wait_step > 0.0 {
        return Err(err(format!(
            "stay_at_goal: needs exact waits (wait_step 0), got wait_step {wait_step}"
        )));
    }
    let pace = Pace {
        speed,
        wait_step,
        max_wait,
        stay,
    };
    Ok(Traffic::new(to_movers(&arg.movers)?, t0, pace))
}
