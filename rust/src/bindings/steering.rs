//! Steering functions, as `_core.steer` (one query: its word and segments), `_core.steer_sample`
//! (its poses) and `_core.steer_lengths` (a batch of lengths, GIL released, in parallel).

use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use rayon::prelude::*;

use super::conversion::{err, rows4};
use crate::steering::{self, Pose, SteerPath};

/// The most poses one `steer_sample` call makes.
const MAX_SAMPLES: f64 = 1e7;

fn pose(p: (f64, f64, f64)) -> Pose {
    Pose {
        x: p.0,
        y: p.1,
        theta: p.2,
    }
}

type Steer = fn(Pose, Pose, f64) -> SteerPath;

/// The steering function a `kind` names.
fn steer_of(kind: &str) -> PyResult<Steer> {
    match kind {
        "dubins" => Ok(steering::dubins),
        "reeds_shepp" => Ok(steering::reeds_shepp),
        _ => Err(err(format!(
            "kind: expected 'dubins' or 'reeds_shepp', got {kind:?}"
        ))),
    }
}

fn path_of(kind: &str, a: Pose, b: Pose, radius: f64) -> PyResult<SteerPath> {
    let f = steer_of(kind)?;
    steering::check(a, b, radius).map_err(err)?;
    Ok(f(a, b, radius))
}

/// The shortest path of `kind` ('dubins' or 'reeds_shepp') from `start` to `goal` (x, y, heading
/// in radians) with turning radius `radius`: its segments as (letter, signed length in world
/// units; negative is backward) and its length.
#[pyfunction]
pub fn steer(
    kind: &str,
    start: (f64, f64, f64),
    goal: (f64, f64, f64),
    radius: f64,
) -> PyResult<(Vec<(char, f64)>, f64)> {
    let p = path_of(kind, pose(start), pose(goal), radius)?;
    let segs = p
        .segments()
        .iter()
        .map(|s| (s.turn.letter(), s.length * radius))
        .collect();
    Ok((segs, p.length()))
}

/// Poses (n, 4) of x, y, heading (rad, in (-pi, pi]) and gear (+1 forward, -1 backward) along
/// the path, every `step` world units and at each segment's end, the last exactly the goal.
#[pyfunction]
pub fn steer_sample<'py>(
    py: Python<'py>,
    kind: &str,
    start: (f64, f64, f64),
    goal: (f64, f64, f64),
    radius: f64,
    step: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (a, b) = (pose(start), pose(goal));
    let p = path_of(kind, a, b, radius)?;
    if !(step.is_finite() && step > 0.0) {
        return Err(err(format!(
            "step: must be a finite number > 0, got {step}"
        )));
    }
    if p.length() / step > MAX_SAMPLES {
        return Err(err(format!(
            "step: would make {:.3e} poses, more than {MAX_SAMPLES:.0e}; take a larger step",
            p.length() / step
        )));
    }
    let mut rows = Vec::new();
    steering::sample(&p, a, b, step, &mut rows);
    Ok(rows4(py, rows))
}

/// The lengths of many queries at once: `starts` and `goals` (n, 3) arrays, one `radius`; GIL
/// released, queries spread over the core's threads.
#[pyfunction]
pub fn steer_lengths<'py>(
    py: Python<'py>,
    kind: &str,
    starts: PyReadonlyArray2<'py, f64>,
    goals: PyReadonlyArray2<'py, f64>,
    radius: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let (sa, sb) = (starts.shape(), goals.shape());
    if sa.len() != 2 || sa[1] != 3 || sa != sb {
        return Err(err(format!(
            "starts, goals: expected two arrays of one shape (n, 3), got {sa:?} and {sb:?}"
        )));
    }
    let f = steer_of(kind)?;
    let (a, b) = (starts.as_array(), goals.as_array());
    let queries: Vec<(Pose, Pose)> = (0..a.nrows())
        .map(|i| {
            (
                pose((a[[i, 0]], a[[i, 1]], a[[i, 2]])),
                pose((b[[i, 0]], b[[i, 1]], b[[i, 2]])),
            )
        })
        .collect();
    for (i, &(p, q)) in queries.iter().enumerate() {
        steering::check(p, q, radius).map_err(|e| err(format!("query {i}: {e}")))?;
    }
    let lengths: Vec<f64> = py.detach(|| {
        queries
            .par_iter()
            .map(|&(p, q)| f(p, q, radius).length())
            .collect()
    });
    Ok(lengths.into_pyarray(py))
}
