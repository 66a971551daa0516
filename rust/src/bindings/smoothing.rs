//! Drivable paths: `smooth` and its result `Smooth` (pieces as tuples).

use pyo3::prelude::*;

use super::conversion::{check_limit, err, fpts, guarded, tuples, Deadline, DriveArg, SignalWatch};
use super::environment::PyEnvironment;
use crate::smoothing::{self, Piece, Smooth};

/// A smoothed path (see `gapath_rs.SmoothPath`, built from it): lengths in workspace units,
/// angles in radians.
#[pyclass(name = "Smooth", module = "gapath_rs._core", frozen)]
pub struct PySmooth {
    s: Smooth,
    clearance: f64,
}

#[pymethods]
impl PySmooth {
    /// ("line", (ax, ay), (bx, by)) or ("arc", (cx, cy), radius, start, sweep) per piece.
    #[getter]
    fn pieces(&self, py: Python<'_>) -> PyResult<Vec<Py<PyAny>>> {
        self.s
            .pieces
            .iter()
            .map(|p| match p {
                Piece::Line { a, b } => Ok(("line", (a.x, a.y), (b.x, b.y))
                    .into_pyobject(py)?
                    .into_any()
                    .unbind()),
                Piece::Arc(a) => Ok(
                    ("arc", (a.center.x, a.center.y), a.radius, a.start, a.sweep)
                        .into_pyobject(py)?
                        .into_any()
                        .unbind(),
                ),
            })
            .collect()
    }
    /// Per piece, +1 forward or -1 backward.
    #[getter]
    fn gears(&self) -> Vec<i8> {
        self.s.gears.clone()
    }
    #[getter]
    fn path(&self) -> Vec<(f64, f64)> {
        tuples(&self.s.path)
    }
    #[getter]
    fn spot_turns(&self) -> Vec<usize> {
        self.s.spot_turns.clone()
    }
    #[getter]
    fn pushed(&self) -> usize {
        self.s.pushed
    }
    #[getter]
    fn merged(&self) -> usize {
        self.s.merged
    }
    #[getter]
    fn feasible(&self) -> bool {
        self.s.feasible
    }
    #[getter]
    fn heading_failed(&self) -> u8 {
        self.s.heading_failed
    }
    #[getter]
    fn length(&self) -> f64 {
        self.s.length()
    }
    #[getter]
    fn max_curvature(&self) -> f64 {
        self.s.max_curvature()
    }
    #[getter]
    fn clearance(&self) -> f64 {
        self.clearance
    }
}

/// Smooths `path` on `env` into lines and arcs of radius at least `min_turn_radius` (> 0), with
/// optional start and goal headings (radians); GIL released. TimeoutError past `time_limit_s`
/// seconds, KeyboardInterrupt on Ctrl-C. With `quick`, the fitness's quick mend of its breaks
/// (`smoothing::smooth_quick`: bounded, no time limit): a plan's best so far at its limit.
#[pyfunction]
#[pyo3(signature = (env, path, drive, time_limit_s=None, quick=false))]
pub fn smooth(
    py: Python<'_>,
    env: &PyEnvironment,
    path: Vec<(f64, f64)>,
    drive: DriveArg,
    time_limit_s: Option<f64>,
    quick: bool,
) -> PyResult<PySmooth> {
    let p = fpts(&path, "path")?;
    if p.len() < 2 {
        return Err(err(format!(
            "path: needs at least 2 points, got {}",
            p.len()
        )));
    }
    let min_turn_radius = drive.min_turn_radius;
    if !min_turn_radius.is_finite() || min_turn_radius <= 0.0 {
        return Err(err(format!(
            "min_turn_radius: must be finite and > 0 (workspace units), got {min_turn_radius}"
        )));
    }
    let reverse = drive.drive()?.and_then(|d| d.reverse);
    let (start_heading, goal_heading) = (drive.start_heading, drive.goal_heading);
    check_limit(time_limit_s)?;
    let e = &env.env;
    let (over, watch) = (Deadline::new(time_limit_s), SignalWatch::new(py)?);
    let halted = || over.passed() || watch.check();
    let found = py.detach(|| {
        guarded("smooth", || {
            let headings = (start_heading, goal_heading);
            let found = if quick {
                Some(smoothing::smooth_quick(
                    e,
                    &p,
                    min_turn_radius,
                    headings,
                    reverse,
                ))
            } else {
                smoothing::smooth_until(e, &p, min_turn_radius, headings, reverse, &halted)
            };
            found.map(|s| {
                let clearance = s.clearance(e);
                PySmooth { s, clearance }
            })
        })
    })?;
    watch.outcome(found)?.ok_or_else(|| over.error("smooth"))
}
