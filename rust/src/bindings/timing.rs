//! Timed paths among moving obstacles: `time_path`.

use pyo3::prelude::*;

use super::conversion::{err, fpt, fpts, guarded, tuples, ObstacleArg};
use super::environment::PyEnvironment;
use crate::timing::{self, Mover};

/// One moving obstacle: the obstacle where it is at time 0, its velocity, and its presence window
/// (None: always).
type MoverArg = (ObstacleArg, (f64, f64), Option<f64>, Option<f64>);
/// A timed path: its waypoints, arrival and departure times.
type TimedTuple = (Vec<(f64, f64)>, Vec<f64>, Vec<f64>);

/// The earliest schedule along `path` from time `t0` at `speed` (units/s), waiting up to
/// `max_wait` s in steps of `wait_step` s at each waypoint, every leg free of `env`'s obstacles
/// and of the `movers`, then refined on its arrival by `iterations` tries (stream `seed`):
/// (path, arrival times, departure times) per waypoint, or None.
#[pyfunction]
#[pyo3(signature = (env, movers, path, t0, speed, wait_step, max_wait, iterations=0, seed=0))]
#[allow(clippy::too_many_arguments)] // mirrors the Python signature, argument for argument
pub fn time_path(
    py: Python<'_>,
    env: &PyEnvironment,
    movers: Vec<MoverArg>,
    path: Vec<(f64, f64)>,
    t0: f64,
    speed: f64,
    wait_step: f64,
    max_wait: f64,
    iterations: usize,
    seed: u64,
) -> PyResult<Option<TimedTuple>> {
    let p = fpts(&path, "path")?;
    if p.len() < 2 {
        return Err(err(format!(
            "path: needs at least 2 points, got {}",
            p.len()
        )));
    }
    for (name, v) in [("speed", speed), ("wait_step", wait_step)] {
        if !v.is_finite() || v <= 0.0 {
            return Err(err(format!("{name}: must be finite and > 0, got {v}")));
        }
    }
    if !t0.is_finite() || !max_wait.is_finite() || max_wait < 0.0 {
        return Err(err(format!(
            "t0 and max_wait must be finite (max_wait >= 0), got {t0}, {max_wait}"
        )));
    }
    if max_wait / wait_step > 1e6 {
        return Err(err(format!(
            "max_wait: {max_wait} s in steps of {wait_step} s is more than 10^6 waits"
        )));
    }
    let movers = movers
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
        .collect::<PyResult<Vec<_>>>()?;
    let e = &env.env;
    if iterations > 1_000_000 {
        return Err(err(format!("iterations: at most 10^6, got {iterations}")));
    }
    let found = py.detach(|| {
        guarded("time_path", || {
            timing::time_path(e, &movers, &p, t0, speed, wait_step, max_wait).map(|t| {
                timing::refine(
                    e, &movers, t, t0, speed, wait_step, max_wait, iterations, seed,
                )
            })
        })
    })?;
    Ok(found.map(|t| (tuples(&t.path), t.arrive, t.depart)))
}
