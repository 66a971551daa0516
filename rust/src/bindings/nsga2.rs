//! Multi-objective runs: `pareto`, its result `ParetoRun` and the members of its front, and
//! `pareto_objectives` (the objective values of given paths).

use pyo3::exceptions::PyMemoryError;
use pyo3::prelude::*;

use super::conversion::{err, fpts, guarded, pt, tuples, SignalWatch};
use super::environment::PyEnvironment;
use crate::config::Config;
use crate::nsga2::{self as moo, Member, ParetoOptions, ParetoProblem, ParetoRun};

/// One path of the front (see `gapath_rs.ParetoPath`): lengths in workspace units, angles in radians.
#[pyclass(name = "ParetoMember", module = "gapath_rs._core", frozen)]
pub struct PyMember {
    m: Member,
}

#[pymethods]
impl PyMember {
    #[getter]
    fn path(&self) -> Vec<(f64, f64)> {
        tuples(&self.m.path)
    }
    /// length ÷ shortest, turning ÷ π, −min(clearance, C)/C.
    #[getter]
    fn objectives(&self) -> (f64, f64, f64) {
        (self.m.f[0], self.m.f[1], self.m.f[2])
    }
    #[getter]
    fn length(&self) -> f64 {
        self.m.length
    }
    #[getter]
    fn smoothness(&self) -> f64 {
        self.m.smoothness
    }
    #[getter]
    fn total_turning(&self) -> f64 {
        self.m.total_turning
    }
    #[getter]
    fn max_turn(&self) -> f64 {
        self.m.max_turn
    }
    #[getter]
    fn clearance(&self) -> f64 {
        self.m.clearance
    }
}

/// The outcome of a multi-objective run (see `gapath_rs.ParetoResult`, built from it).
#[pyclass(name = "ParetoRun", module = "gapath_rs._core", frozen)]
pub struct PyParetoRun {
    run: ParetoRun,
}

#[pymethods]
impl PyParetoRun {
    #[getter]
    fn front(&self) -> Vec<PyMember> {
        self.run
            .front
            .iter()
            .map(|m| PyMember { m: m.clone() })
            .collect()
    }
    #[getter]
    fn shortest_length(&self) -> f64 {
        self.run.shortest_length
    }
    #[getter]
    fn clearance_cap(&self) -> f64 {
        self.run.clearance_cap
    }
    #[getter]
    fn hypervolume_history(&self) -> Vec<f64> {
        self.run.hypervolume_history.clone()
    }
    #[getter]
    fn time_history(&self) -> Vec<f64> {
        self.run.time_history.clone()
    }
    #[getter]
    fn generations(&self) -> usize {
        self.run.generations
    }
    #[getter]
    fn evaluations(&self) -> usize {
        self.run.evaluations
    }
    #[getter]
    fn elapsed_s(&self) -> f64 {
        self.run.elapsed_s
    }
    #[getter]
    fn status(&self) -> &'static str {
        self.run.status.name()
    }
}

/// A multi-objective run's options (a `gapath_rs.params.ParetoOptions`, read by attribute):
/// `objectives`, names from "length", "turning", "clearance"; `clearance_cap` in workspace units
/// (None: 10% of the shorter side); `clearance_levels` seeded.
#[derive(FromPyObject)]
pub struct ParetoArg {
    objectives: Vec<String>,
    clearance_cap: Option<f64>,
    clearance_levels: usize,
}

/// Runs NSGA-II from start to goal on `env` (GIL released) with `options`.
#[pyfunction]
#[pyo3(signature = (env, start, goal, seed, config, options))]
pub fn pareto(
    py: Python<'_>,
    env: &PyEnvironment,
    start: (f64, f64),
    goal: (f64, f64),
    seed: u64,
    config: Config,
    options: ParetoArg,
) -> PyResult<PyParetoRun> {
    let ParetoArg {
        objectives,
        clearance_cap,
        clearance_levels,
    } = options;
    config.validate().map_err(err)?;
    config.validate_pareto().map_err(err)?;
    crate::config::affordable(config.pareto_memory_estimate()).map_err(|e| {
        PyMemoryError::new_err(format!(
            "a multi-objective run with population_size {}: {e}",
            config.population_size
        ))
    })?;
    let e = &env.env;
    let options =
        ParetoOptions::new(&objectives, clearance_cap, clearance_levels, e.bounds).map_err(err)?;
    e.check_endpoint(pt(start), "start").map_err(err)?;
    e.check_endpoint(pt(goal), "goal").map_err(err)?;
    let watch = SignalWatch::new(py)?;
    let interrupt = || watch.check();
    let problem = ParetoProblem {
        env: e,
        start: pt(start),
        goal: pt(goal),
        cfg: &config,
        options: &options,
        seed,
        interrupt: Some(&interrupt),
    };
    let run = py.detach(|| guarded("pareto", || moo::run(&problem)))?;
    watch.outcome(PyParetoRun { run })
}

/// The objective values (length ÷ `shortest`, turning ÷ π, −min(clearance, `cap`)/`cap`) and the
/// infeasible segments of each path, on its canonical form, in parallel (GIL released).
#[pyfunction]
pub fn pareto_objectives(
    py: Python<'_>,
    env: &PyEnvironment,
    paths: Vec<Vec<(f64, f64)>>,
    shortest: f64,
    cap: f64,
) -> PyResult<Vec<(f64, f64, f64, usize)>> {
    use rayon::prelude::*;
    for (name, v) in [("shortest", shortest), ("cap", cap)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(err(format!("{name}: must be finite and > 0, got {v}")));
        }
    }
    let paths = paths
        .iter()
        .enumerate()
        .map(|(i, p)| {
            if p.len() < 2 {
                return Err(err(format!(
                    "paths[{i}]: a path needs at least 2 points, got {}",
                    p.len()
                )));
            }
            fpts(p, &format!("paths[{i}]"))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let e = &env.env;
    py.detach(|| {
        guarded("pareto_objectives", || {
            paths
                .into_par_iter()
                .map(|p| {
                    let s = moo::score(e, p, shortest, cap);
                    (s.f[0], s.f[1], s.f[2], s.violation)
                })
                .collect()
        })
    })
}
