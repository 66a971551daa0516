//! PyO3 bindings: convert Python values, delegate to the crate, map errors to `ValueError`.
//! No algorithm lives here.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::config::{Config, Method};
use crate::environment::Environment;
use crate::geometry::{Shape, P2};
use crate::rng::Stream;
use crate::{fitness, ga, metrics, operators, visibility};

/// What `run_operator` returns: the path, its cost and the operator's count.
type OperatorOutput = (Vec<(f64, f64)>, f64, usize);
/// One `plan_many` task: environment, start, goal, seed.
type PlanTask = (Py<PyEnvironment>, (f64, f64), (f64, f64), u64);

fn err(msg: String) -> PyErr {
    PyValueError::new_err(msg)
}

fn pt(p: (f64, f64)) -> P2 {
    P2::new(p.0, p.1)
}

fn pts(v: &[(f64, f64)]) -> Vec<P2> {
    v.iter().map(|&p| pt(p)).collect()
}

fn tuples(v: &[P2]) -> Vec<(f64, f64)> {
    v.iter().map(|p| (p.x, p.y)).collect()
}

fn shape(i: usize, kind: &str, v: &[f64]) -> Result<Shape, String> {
    let at = |e: String| format!("obstacles[{i}] ({kind}): {e}");
    match (kind, v.len()) {
        ("rect", 4) => Shape::rect(P2::new(v[0], v[1]), P2::new(v[2], v[3])).map_err(at),
        ("circle", 3) => Shape::circle(P2::new(v[0], v[1]), v[2]).map_err(at),
        ("polygon", n) if n % 2 == 0 => {
            let p: Vec<P2> = v.chunks(2).map(|c| P2::new(c[0], c[1])).collect();
            Shape::polygon(&p).map_err(at)
        }
        _ => Err(at(format!(
            "unknown kind or wrong number of values ({})",
            v.len()
        ))),
    }
}

/// The workspace, built once: bounds [xmin, ymin, xmax, ymax], obstacles as (kind, values), robot radius.
#[pyclass(name = "Environment", module = "gapath_rs._core", frozen)]
pub struct PyEnvironment {
    env: Environment,
}

#[pymethods]
impl PyEnvironment {
    #[new]
    fn new(
        bounds: [f64; 4],
        obstacles: Vec<(String, Vec<f64>)>,
        robot_radius: f64,
    ) -> PyResult<Self> {
        let shapes = obstacles
            .iter()
            .enumerate()
            .map(|(i, (k, v))| shape(i, k, v))
            .collect::<Result<Vec<_>, _>>()
            .map_err(err)?;
        Ok(PyEnvironment {
            env: Environment::new(bounds, shapes, robot_radius).map_err(err)?,
        })
    }

    #[getter]
    fn tol(&self) -> f64 {
        self.env.tol
    }

    #[getter]
    fn diag(&self) -> f64 {
        self.env.diag
    }

    fn check_endpoint(&self, p: (f64, f64), name: &str) -> PyResult<()> {
        self.env.check_endpoint(pt(p), name).map_err(err)
    }

    fn segment_free(&self, a: (f64, f64), b: (f64, f64)) -> bool {
        self.env.segment_free(pt(a), pt(b))
    }

    fn point_free(&self, p: (f64, f64)) -> bool {
        self.env.point_free(pt(p))
    }

    fn blocking_obstacle(&self, a: (f64, f64), b: (f64, f64)) -> Option<usize> {
        self.env.blocking_obstacle(pt(a), pt(b))
    }

    fn detour_vertices(&self, k: usize) -> PyResult<Vec<(f64, f64)>> {
        if k >= self.env.obstacles.len() {
            return Err(err(format!("obstacle index {k} out of range")));
        }
        Ok(self
            .env
            .obstacle_corners(k)
            .iter()
            .map(|c| (c.p.x, c.p.y))
            .collect())
    }

    fn detour(&self, a: (f64, f64), b: (f64, f64), k: usize) -> PyResult<Option<Vec<(f64, f64)>>> {
        if k >= self.env.obstacles.len() {
            return Err(err(format!("obstacle index {k} out of range")));
        }
        Ok(visibility::detour(&self.env, pt(a), pt(b), k).map(|d| tuples(&d)))
    }

    fn roadmap_path(
        &self,
        py: Python<'_>,
        a: (f64, f64),
        b: (f64, f64),
    ) -> Option<Vec<(f64, f64)>> {
        py.detach(|| visibility::roadmap_path(&self.env, pt(a), pt(b)))
            .map(|d| tuples(&d))
    }

    fn count_infeasible(&self, path: Vec<(f64, f64)>) -> usize {
        self.env.count_infeasible(&pts(&path))
    }

    fn clearance(&self, path: Vec<(f64, f64)>) -> f64 {
        self.env.clearance(&pts(&path))
    }

    fn cost(&self, weights: [f64; 3], path: Vec<(f64, f64)>) -> f64 {
        fitness::cost(&self.env, &weights, &pts(&path))
    }

    /// Costs of a population of equal-length paths, a float64 array (n, L, 2), evaluated in parallel
    /// (rayon) with the GIL released.
    fn evaluate_population<'py>(
        &self,
        py: Python<'py>,
        weights: [f64; 3],
        paths: numpy::PyReadonlyArray3<'py, f64>,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        use numpy::{IntoPyArray, PyUntypedArrayMethods};
        use rayon::prelude::*;
        let shape = paths.shape().to_vec();
        if shape[2] != 2 || shape[1] < 2 {
            return Err(err(format!(
                "paths: expected shape (n, L >= 2, 2), got {shape:?}"
            )));
        }
        let flat: Vec<P2> = paths
            .as_array()
            .as_standard_layout()
            .as_slice()
            .unwrap()
            .chunks(2)
            .map(|c| P2::new(c[0], c[1]))
            .collect();
        let len = shape[1];
        let env = &self.env;
        let costs: Vec<f64> = py.detach(|| {
            flat.par_chunks(len)
                .map(|p| fitness::cost(env, &weights, p))
                .collect()
        });
        Ok(costs.into_pyarray(py))
    }
}

#[pyfunction]
fn path_length(path: Vec<(f64, f64)>) -> f64 {
    metrics::length(&pts(&path))
}

#[pyfunction]
fn path_smoothness(path: Vec<(f64, f64)>) -> f64 {
    metrics::smoothness(&pts(&path))
}

#[pyfunction]
fn rng_draws(seed: u64, generation: u64, individual: u64, stream: u64, n: usize) -> Vec<f64> {
    let mut s = Stream::new(seed, generation, individual, stream);
    (0..n).map(|_| s.uniform()).collect()
}

/// Runs one operator on `path` with the stream (seed, generation, individual, stream); returns
/// (path, cost, count) where cost and count are those the operator reports (else 0).
#[pyfunction]
#[pyo3(signature = (name, env, path, key, weights, rate, start=(0.0, 0.0), goal=(0.0, 0.0), n=0))]
#[allow(clippy::too_many_arguments)]
fn run_operator(
    name: &str,
    env: &PyEnvironment,
    path: Vec<(f64, f64)>,
    key: (u64, u64, u64, u64),
    weights: [f64; 3],
    rate: f64,
    start: (f64, f64),
    goal: (f64, f64),
    n: usize,
) -> PyResult<OperatorOutput> {
    let e = &env.env;
    let mut s = Stream::new(key.0, key.1, key.2, key.3);
    let mut p = pts(&path);
    let needs_interior = matches!(
        name,
        "uniform_mutation" | "shortest_path_mutation" | "position_update"
    );
    if needs_interior && p.len() < 2 {
        return Err(err("path: needs at least 2 points".into()));
    }
    let mut c = fitness::cost(e, &weights, &p);
    let count = match name {
        "random_chromosome" => {
            p = operators::random_chromosome(e, pt(start), pt(goal), n, &mut s);
            0
        }
        "visibility_chromosome" => {
            p = operators::visibility_chromosome(e, pt(start), pt(goal), n, &mut s);
            0
        }
        "uniform_mutation" => operators::uniform_mutation(e, &mut p, rate, &mut s),
        "repair_genes" => {
            operators::repair_genes(e, &mut p, &mut s);
            0
        }
        "obstacle_avoidance" => operators::obstacle_avoidance(e, &mut p),
        "shortest_path_mutation" => {
            operators::shortest_path_mutation(e, &weights, &mut p, &mut c, rate, &mut s)
        }
        "position_update" => {
            operators::position_update(e, &weights, &mut p, &mut c, &mut s);
            0
        }
        other => return Err(err(format!("unknown operator {other:?}"))),
    };
    Ok((tuples(&p), c, count))
}

fn result_dict<'py>(py: Python<'py>, r: &ga::RunResult) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("path", tuples(&r.path))?;
    d.set_item("cost", r.cost)?;
    d.set_item("length", r.length)?;
    d.set_item("smoothness", r.smoothness)?;
    d.set_item("infeasible_segments", r.infeasible_segments)?;
    d.set_item("clearance", r.clearance)?;
    d.set_item("generations", r.generations)?;
    d.set_item("mutations", r.mutations)?;
    d.set_item("best_history", r.best_history.clone())?;
    d.set_item("mean_history", r.mean_history.clone())?;
    d.set_item("best_length_history", r.best_length_history.clone())?;
    d.set_item("time_history", r.time_history.clone())?;
    d.set_item("elapsed_s", r.elapsed_s)?;
    d.set_item("status", r.status.name())?;
    Ok(d)
}

/// The GA settings as the Python layer passes them: (population_size, max_generations,
/// crossover_rate, mutation_rate, n_waypoints, weights, time_limit_s, stop_tolerance).
#[derive(FromPyObject)]
struct ConfigTuple(usize, usize, f64, f64, usize, [f64; 3], Option<f64>, f64);

impl ConfigTuple {
    fn validated(self) -> PyResult<Config> {
        let cfg = Config {
            population_size: self.0,
            max_generations: self.1,
            crossover_rate: self.2,
            mutation_rate: self.3,
            n_waypoints: self.4,
            weights: self.5,
            time_limit_s: self.6,
            stop_tolerance: self.7,
        };
        cfg.validate().map_err(err)?;
        Ok(cfg)
    }
}

/// Plans many problems in parallel (rayon, GIL released); results in input order. Each task is
/// (environment, start, goal, seed).
#[pyfunction]
fn plan_many<'py>(
    py: Python<'py>,
    tasks: Vec<PlanTask>,
    method: &str,
    config: ConfigTuple,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    use rayon::prelude::*;
    let method = Method::parse(method).map_err(err)?;
    let cfg = config.validated()?;
    for (i, (env, start, goal, _)) in tasks.iter().enumerate() {
        let e = &env.get().env;
        e.check_endpoint(pt(*start), "start")
            .map_err(|m| err(format!("scenarios[{i}]: {m}")))?;
        e.check_endpoint(pt(*goal), "goal")
            .map_err(|m| err(format!("scenarios[{i}]: {m}")))?;
    }
    let results: Vec<ga::RunResult> = py.detach(|| {
        tasks
            .par_iter()
            .map(|(env, start, goal, seed)| {
                ga::run(&env.get().env, pt(*start), pt(*goal), method, &cfg, *seed)
            })
            .collect()
    });
    results.iter().map(|r| result_dict(py, r)).collect()
}

/// Plans from start to goal; returns the result as a dict (see `gapath_rs.PlanResult`), with the
/// final population's paths under "population" when `keep_population`. `population` warm-starts the
/// run from a former one's. The GIL is released while the GA runs.
#[pyfunction]
#[pyo3(signature = (env, start, goal, method, seed, config, population=None, keep_population=false))]
#[allow(clippy::too_many_arguments)] // mirrors the Python signature, argument for argument
fn plan<'py>(
    py: Python<'py>,
    env: &PyEnvironment,
    start: (f64, f64),
    goal: (f64, f64),
    method: &str,
    seed: u64,
    config: ConfigTuple,
    population: Option<Vec<Vec<(f64, f64)>>>,
    keep_population: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let method = Method::parse(method).map_err(err)?;
    let cfg = config.validated()?;
    let e = &env.env;
    e.check_endpoint(pt(start), "start").map_err(err)?;
    e.check_endpoint(pt(goal), "goal").map_err(err)?;
    let previous: Option<Vec<Vec<P2>>> = population.map(|pop| pop.iter().map(|p| pts(p)).collect());
    let (r, last) = py.detach(|| {
        ga::run_from(
            e,
            pt(start),
            pt(goal),
            method,
            &cfg,
            seed,
            previous.as_deref(),
        )
    });
    let d = result_dict(py, &r)?;
    // Only replanning wants the final population; converting it costs a plan's 5%.
    if keep_population {
        d.set_item(
            "population",
            last.iter().map(|p| tuples(p)).collect::<Vec<_>>(),
        )?;
    }
    Ok(d)
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyEnvironment>()?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(plan_many, m)?)?;
    m.add_function(wrap_pyfunction!(run_operator, m)?)?;
    m.add_function(wrap_pyfunction!(path_length, m)?)?;
    m.add_function(wrap_pyfunction!(path_smoothness, m)?)?;
    m.add_function(wrap_pyfunction!(rng_draws, m)?)?;
    m.add("TOL_REL", crate::geometry::TOL_REL)?;
    Ok(())
}
