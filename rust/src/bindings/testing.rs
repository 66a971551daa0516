//! `gapath_rs._core.testing`: entry points for the cross-checks against the reference (one
//! operator, the random streams, the metrics). Not part of the public API.
//!
//! Twin: `gapath_rs.reference.testing`.

use pyo3::prelude::*;

use super::conversion::{err, guarded, pt, pts, tuples};
use super::environment::PyEnvironment;
use crate::config::never;
use crate::rng::Stream;
use crate::{fitness, metrics, operators};

/// What `run_operator` returns: the path, its cost and the operator's count.
type OperatorOutput = (Vec<(f64, f64)>, f64, usize);

/// Adds the submodule `testing` to `m`, importable as `gapath_rs._core.testing`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    let t = PyModule::new(py, "testing")?;
    t.setattr("__name__", "gapath_rs._core.testing")?;
    t.add_function(wrap_pyfunction!(run_operator, &t)?)?;
    t.add_function(wrap_pyfunction!(path_length, &t)?)?;
    t.add_function(wrap_pyfunction!(path_smoothness, &t)?)?;
    t.add_function(wrap_pyfunction!(rng_draws, &t)?)?;
    t.add_function(wrap_pyfunction!(panic, &t)?)?;
    m.add_submodule(&t)?;
    // A submodule of an extension is only importable by name once it is in sys.modules.
    py.import("sys")?
        .getattr("modules")?
        .set_item("gapath_rs._core.testing", &t)?;
    Ok(())
}

/// Panics inside [`guarded`], as a bug in the core would: checks that it reaches Python as a
/// `RuntimeError` naming the entry point.
#[pyfunction]
fn panic() -> PyResult<()> {
    guarded("testing.panic", || panic!("a deliberate panic"))
}

#[pyfunction]
fn path_length(path: Vec<(f64, f64)>) -> f64 {
    metrics::path_length(&pts(&path))
}

#[pyfunction]
fn path_smoothness(path: Vec<(f64, f64)>) -> f64 {
    metrics::smoothness(&pts(&path))
}

#[pyfunction]
fn rng_draws(
    seed: u64,
    generation: u64,
    individual: u64,
    stream: u64,
    n: usize,
) -> PyResult<Vec<f64>> {
    if n > MAX_DRAWS {
        return Err(err(format!("n: at most {MAX_DRAWS} draws, got {n}")));
    }
    let mut s = Stream::new(seed, generation, individual, stream);
    Ok((0..n).map(|_| s.uniform()).collect())
}

/// The most draws `rng_draws` hands back at once (80 MB of floats).
const MAX_DRAWS: usize = 10_000_000;

/// Runs one operator on `path` with the stream (seed, generation, individual, stream); returns
/// (path, cost, count) where cost and count are those the operator reports (else 0).
#[pyfunction]
#[pyo3(signature = (name, env, path, key, weights, rate, start=(0.0, 0.0), goal=(0.0, 0.0), n=0))]
#[allow(clippy::too_many_arguments)] // mirrors the reference operators' arguments
fn run_operator(
    name: &str,
    env: &PyEnvironment,
    path: Vec<(f64, f64)>,
    key: (u64, u64, u64, u64),
    weights: [f64; 4],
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
    let costing = env.costing(weights);
    let mut c = fitness::cost(e, &costing, &p);
    let count = match name {
        "random_chromosome" => {
            p = operators::random_chromosome(e, pt(start), pt(goal), n, &mut s);
            0
        }
        "visibility_chromosome" | "visibility_chromosome_roadmap" => {
            let how = detours_of(name);
            p = operators::visibility_chromosome(e, pt(start), pt(goal), n, &mut s, how, &never);
            0
        }
        "uniform_mutation" => operators::uniform_mutation(e, &mut p, rate, &mut s),
        "repair_genes" => {
            operators::repair_genes(e, &mut p, &mut s);
            0
        }
        "obstacle_avoidance" | "obstacle_avoidance_roadmap" => {
            operators::obstacle_avoidance(e, &mut p, detours_of(name), &never)
        }
        "tighten" | "tighten_roadmap" => {
            operators::tighten(e, &mut p, detours_of(name), &never);
            0
        }
        "shortest_path_mutation" => {
            operators::shortest_path_mutation(e, &costing, &mut p, &mut c, rate, &mut s)
        }
        "position_update" => {
            operators::position_update(e, &costing, &mut p, &mut c, &mut s);
            0
        }
        other => return Err(err(format!("unknown operator {other:?}"))),
    };
    Ok((tuples(&p), c, count))
}

/// The repairs' detours an operator's test name asks for: `..._roadmap` (method ours) or the blob's.
fn detours_of(name: &str) -> operators::Detours {
    if name.ends_with("_roadmap") {
        operators::Detours::Roadmap
    } else {
        operators::Detours::Blob
    }
}
