//! The counter-based random stream, as `gapath_rs._core.Stream`: what the experiment's scenario
//! generator draws from (the same numbers as the planner's streams).

use pyo3::prelude::*;

use super::conversion::err;
use crate::rng::Stream;

/// A random stream keyed by (seed, generation, individual, stream).
#[pyclass(name = "Stream", module = "gapath_rs._core")]
pub struct PyStream {
    s: Stream,
}

#[pymethods]
impl PyStream {
    #[new]
    fn new(seed: u64, generation: u64, individual: u64, stream: u64) -> Self {
        PyStream {
            s: Stream::new(seed, generation, individual, stream),
        }
    }

    /// A float in [0, 1).
    fn uniform(&mut self) -> f64 {
        self.s.uniform()
    }

    /// A float in [lo, hi).
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        self.s.range(lo, hi)
    }

    /// An integer in [0, n), n >= 1.
    fn below(&mut self, n: usize) -> PyResult<usize> {
        if n == 0 {
            return Err(err("below: n must be at least 1".to_string()));
        }
        Ok(self.s.below(n))
    }
}
