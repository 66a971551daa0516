//! Runs of the GA: `plan`, `plan_many`, their result `Run` and the opaque `Population`.

use pyo3::exceptions::{PyAttributeError, PyMemoryError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::conversion::{err, guarded, pt, tuples, MethodArg, SignalWatch};
use super::environment::PyEnvironment;
use crate::config::Config;
use crate::ga::{self, Field, Problem, RunResult};
use crate::geometry::P2;

/// A run's field as Python sees it: a float, an int, a list of floats or of (x, y), a str.
fn value<'py>(py: Python<'py>, field: Field<'_>) -> PyResult<Bound<'py, PyAny>> {
    Ok(match field {
        Field::Number(v) => v.into_pyobject(py)?.into_any(),
        Field::Count(v) => v.into_pyobject(py)?.into_any(),
        Field::Numbers(v) => v.into_pyobject(py)?.into_any(),
        Field::Points(v) => tuples(v).into_pyobject(py)?.into_any(),
        Field::Name(v) => v.into_pyobject(py)?.into_any(),
    })
}

/// One `plan_many` task: environment, start, goal, seed.
type PlanTask = (Py<PyEnvironment>, (f64, f64), (f64, f64), u64);

/// The outcome of one run (see `gapath_rs.PlanResult`, which is built from it); lengths in
/// workspace units, angles in radians, times in seconds.
#[pyclass(name = "Run", module = "gapath_rs._core", frozen)]
pub struct PyRun {
    run: RunResult,
}

#[pymethods]
impl PyRun {
    /// Each field of `outcome::RunResult::fields` as an attribute (`run.cost`, `run.path`, ...): the
    /// list there is the only one a new field joins.
    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        let Some((_, field)) = self.run.fields().into_iter().find(|(n, _)| *n == name) else {
            return Err(PyAttributeError::new_err(format!(
                "'Run' object has no attribute '{name}'"
            )));
        };
        value(py, field)
    }

    /// Every field of `__getattr__` in one dict (what `PlanResult.from_run` reads: one call,
    /// where an attribute a field costs a failed lookup each).
    fn record<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, field) in self.run.fields() {
            d.set_item(name, value(py, field)?)?;
        }
        Ok(d)
    }

    /// The names `__getattr__` answers (so that `dir(run)` lists them).
    fn __dir__(&self) -> Vec<&'static str> {
        self.run
            .fields()
            .iter()
            .map(|(n, _)| *n)
            .chain(["population", "record"])
            .collect()
    }

    /// The final population, for a warm start (`plan(..., population=run.population)`).
    #[getter]
    fn population(&self) -> PyPopulation {
        PyPopulation {
            paths: self.run.population.clone(),
        }
    }
}

/// A run's final population, kept on the Rust side between replans (opaque to Python).
#[pyclass(name = "Population", module = "gapath_rs._core", frozen)]
pub struct PyPopulation {
    paths: Vec<Vec<P2>>,
}

#[pymethods]
impl PyPopulation {
    fn __len__(&self) -> usize {
        self.paths.len()
    }
}

/// MemoryError unless this machine has the memory a run of `config` (valid) needs.
fn affordable(config: &Config) -> PyResult<()> {
    crate::config::affordable(config.memory_estimate()).map_err(|e| {
        PyMemoryError::new_err(format!(
            "a run with population_size {}: {e}",
            config.population_size
        ))
    })
}

/// Plans from start to goal on `env` (GIL released while the GA runs), warm-started from
/// `population` (a former run's) when given. `config` is read by attribute (a `gapath_rs.Config`).
#[pyfunction]
#[pyo3(signature = (env, start, goal, method, seed, config, population=None))]
pub fn plan(
    env: &Bound<'_, PyEnvironment>,
    start: (f64, f64),
    goal: (f64, f64),
    method: MethodArg,
    seed: u64,
    config: Config,
    population: Option<PyRef<'_, PyPopulation>>,
) -> PyResult<PyRun> {
    let py = env.py();
    let env = env.get();
    let cfg = &config;
    let costing = (env.drive, env.traffic.as_deref());
    let ends = (pt(start), pt(goal));
    let problem = Problem::new(&env.env, ends, method.0, cfg, seed, costing).map_err(err)?;
    affordable(cfg)?;
    let previous = population.as_ref().map(|p| p.paths.as_slice());
    let watch = SignalWatch::new(py)?;
    let interrupt = || watch.check();
    let problem = problem.interrupted_by(&interrupt);
    let run = py.detach(|| guarded("plan", || ga::run(&problem, previous)))?;
    watch.outcome(PyRun { run })
}

/// Plans many problems in parallel (rayon, GIL released); results in input order. Each task is
/// (environment, start, goal, seed).
#[pyfunction]
pub fn plan_many(
    py: Python<'_>,
    tasks: Vec<PlanTask>,
    method: MethodArg,
    config: Config,
) -> PyResult<Vec<PyRun>> {
    use rayon::prelude::*;
    let cfg = &config;
    cfg.validate().map_err(err)?; // once, before any task's (errors unprefixed)
    affordable(cfg)?;
    let watch = SignalWatch::new(py)?;
    let interrupt = || watch.check();
    let problems = (tasks.iter().enumerate())
        .map(|(i, (env, start, goal, seed))| {
            let env = env.get();
            let costing = (env.drive, env.traffic.as_deref());
            Problem::new(
                &env.env,
                (pt(*start), pt(*goal)),
                method.0,
                cfg,
                *seed,
                costing,
            )
            .map(|p| p.interrupted_by(&interrupt))
            .map_err(|m| err(format!("scenarios[{i}]: {m}")))
        })
        .collect::<PyResult<Vec<_>>>()?;
    // On a helper thread, this one watching for Ctrl-C: each task stops at its next check.
    let runs: Vec<RunResult> = watch.run(py, || {
        guarded("plan_many", || {
            problems.par_iter().map(|p| ga::run(p, None)).collect()
        })
    })?;
    watch.outcome(runs.into_iter().map(|run| PyRun { run }).collect())
}
