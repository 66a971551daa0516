//! The grid-map engine, as `gapath_rs._core.Grid`: exact any-angle shortest paths by the GPPC
//! rules, one query or a batch (GIL released, rayon across queries).

use std::sync::Arc;

use numpy::{IntoPyArray, PyArray1, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyMemoryError;
use pyo3::prelude::*;
use pyo3::types::{PyFloat, PyInt, PyTuple};

use super::conversion::{check_limit, err, guarded, Deadline, SignalWatch};
use crate::grid::{Grid, GridError, PointError, Pt};
use crate::grid_search::Found;

/// An occupancy grid prepared for queries: `blocked` a (rows, cols) bool array, row y is cell
/// row y (cell (x, y) is the square [x, x+1] × [y, y+1], cell units).
#[pyclass(name = "Grid", module = "gapath_rs._core", frozen)]
pub struct PyGrid {
    /// Shared with the workspaces that plan on it (`Environment.use_grid`).
    pub grid: Arc<Grid>,
}

// Made here, not in Python: a query's answer costs one object, not a tuple unpacked into one.
/// A shortest path on a grid: `points`, an (n, 2) float array (start first, goal last; one point
/// when start == goal), and its `length` in cell units.
#[pyclass(name = "GridPath", module = "gapath_rs._core", frozen)]
pub struct PyGridPath {
    #[pyo3(get)]
    points: Py<numpy::PyArray2<f64>>,
    #[pyo3(get)]
    length: f64,
}

#[pymethods]
impl PyGridPath {
    #[new]
    fn new(points: Bound<'_, numpy::PyArray2<f64>>, length: f64) -> Self {
        PyGridPath {
            points: points.unbind(),
            length,
        }
    }

    // Pickled as its two fields (a result sent to another process).
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> (
        Bound<'py, pyo3::types::PyType>,
        (Py<numpy::PyArray2<f64>>, f64),
    ) {
        let me = slf.get();
        (slf.get_type(), (me.points.clone_ref(slf.py()), me.length))
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let n = self.points.bind(py).shape()[0];
        let length = pyo3::types::PyFloat::new(py, self.length).repr()?;
        Ok(format!("GridPath({n} points, length {length})"))
    }
}

fn explain(what: &str, p: Pt, e: PointError) -> PyErr {
    let why = match e {
        PointError::NotFinite => "coordinates must be finite",
        PointError::OutOfBounds => "lies outside the map",
        PointError::Blocked => "lies inside a blocked cell (or on an edge or point closed on every side)",
        PointError::OffDoubleCorner => {
            "lies on a double corner whose own cell (x, y) is blocked (the GPPC rules allow no path from it)"
        }
    };
    err(format!("{what} ({:?}, {:?}): {why}", p.0, p.1))
}

impl PyGrid {
    /// One query, its points checked: the straight line with the GIL held, a search without.
    fn query(
        &self,
        py: Python<'_>,
        start: Pt,
        goal: Pt,
        time_limit_s: Option<f64>,
    ) -> PyResult<Option<PyGridPath>> {
        let (a, b) = (self.check("start", start)?, self.check("goal", goal)?);
        check_limit(time_limit_s)?;
        let answer = |f: Found| PyGridPath {
            points: path_array(py, &f).unbind(),
            length: f.length,
        };
        // A straight line is tested with the GIL held: it costs less than releasing it.
        if let Some(f) = self.grid.direct(a, b) {
            return Ok(Some(answer(f)));
        }
        let (over, watch) = (Deadline::new(time_limit_s), SignalWatch::new(py)?);
        let halted = || over.passed() || watch.check();
        let grid = &self.grid;
        let found = py.detach(|| guarded("Grid.shortest_path", || grid.searched(a, b, &halted)))?;
        match watch.outcome(found)? {
            Ok(f) => Ok(f.map(answer)),
            Err(_) => Err(over.error("Grid.shortest_path")),
        }
    }

    fn check(&self, what: &str, p: Pt) -> PyResult<Pt> {
        self.grid.check_point(p).map_err(|e| explain(what, p, e))?;
        Ok(p)
    }

    fn points(&self, what: &str, a: &PyReadonlyArray2<'_, f64>) -> PyResult<Vec<Pt>> {
        let shape = a.shape();
        if shape.len() != 2 || shape[1] != 2 {
            return Err(err(format!(
                "{what}: expected an array of shape (n, 2), got {shape:?}"
            )));
        }
        let v = a.as_array();
        (0..shape[0])
            .map(|i| {
                let p = (v[[i, 0]], v[[i, 1]]);
                // The name is written only for a refused point: a batch checks thousands.
                self.grid
                    .check_point(p)
                    .map(|()| p)
                    .map_err(|e| explain(&format!("{what}[{i}]"), p, e))
            })
            .collect()
    }
}

fn path_array<'py>(py: Python<'py>, f: &Found) -> Bound<'py, numpy::PyArray2<f64>> {
    // Filled in place: no Rust buffer handed over to numpy (one object less a query).
    let a = numpy::PyArray2::<f64>::zeros(py, [f.path.len(), 2], false);
    // SAFETY: the array was made just above, is C-contiguous and no one else holds it.
    let out = unsafe { a.as_slice_mut() }.expect("a new array is contiguous");
    for (o, p) in out.chunks_exact_mut(2).zip(&f.path) {
        (o[0], o[1]) = (p.0, p.1);
    }
    a
}

/// A point given as a tuple of two Python floats or ints (not bools), if it is one.
fn plain_point(p: &Bound<'_, PyAny>) -> Option<Pt> {
    let t = p.cast_exact::<PyTuple>().ok()?;
    if t.len() != 2 {
        return None;
    }
    let coordinate = |v: Bound<'_, PyAny>| -> Option<f64> {
        if let Ok(f) = v.cast_exact::<PyFloat>() {
            Some(f.value())
        } else if v.is_exact_instance_of::<PyInt>() {
            // An int too large for a float is left to the checks, which name it.
            v.extract::<f64>().ok()
        } else {
            None
        }
    };
    Some((
        coordinate(t.get_item(0).ok()?)?,
        coordinate(t.get_item(1).ok()?)?,
    ))
}

impl PyGrid {
    /// The queries of a batch, checked and answered (GIL released, rayon across queries).
    fn batch(
        &self,
        py: Python<'_>,
        starts: &PyReadonlyArray2<'_, f64>,
        goals: &PyReadonlyArray2<'_, f64>,
        time_limit_s: Option<f64>,
    ) -> PyResult<Vec<Option<Found>>> {
        let (a, b) = (self.points("starts", starts)?, self.points("goals", goals)?);
        if a.len() != b.len() {
            return Err(err(format!(
                "starts and goals: {} starts but {} goals",
                a.len(),
                b.len()
            )));
        }
        check_limit(time_limit_s)?;
        let queries: Vec<(Pt, Pt)> = a.into_iter().zip(b).collect();
        let (over, watch) = (Deadline::new(time_limit_s), SignalWatch::new(py)?);
        let halted = || over.passed() || watch.check();
        let grid = &self.grid;
        let found = watch.run(py, || {
            guarded("Grid.shortest_paths", || {
                grid.shortest_many(&queries, &halted)
            })
        })?;
        watch
            .outcome(found)?
            .map_err(|_| over.error("Grid.shortest_paths"))
    }
}

/// A batch's lengths: NaN where no path exists.
fn lengths_of(found: &[Option<Found>]) -> Vec<f64> {
    found
        .iter()
        .map(|f| f.as_ref().map_or(f64::NAN, |f| f.length))
        .collect()
}

#[pymethods]
impl PyGrid {
    #[new]
    fn new(py: Python<'_>, blocked: PyReadonlyArray2<'_, bool>) -> PyResult<Self> {
        let shape = blocked.shape().to_vec();
        let cells: Vec<bool> = blocked.as_array().iter().copied().collect();
        let grid = py
            .detach(|| guarded("Grid", || Grid::new(shape[1], shape[0], &cells)))?
            .map_err(|e| match e {
                GridError::Invalid(m) => err(format!("blocked: {m}")),
                GridError::Memory(m) => PyMemoryError::new_err(format!("blocked: {m}")),
            })?;
        Ok(PyGrid {
            grid: Arc::new(grid),
        })
    }

    /// (width, height), cells.
    #[getter]
    fn size(&self) -> (usize, usize) {
        self.grid.size()
    }

    /// The number of convex corners (the vertices paths turn at).
    #[getter]
    fn corners(&self) -> usize {
        self.grid.corner_count()
    }

    /// The number of edges found so far (each counted at both ends).
    #[getter]
    fn edges_found(&self) -> usize {
        self.grid.edges_found()
    }

    /// ValueError naming `what` unless `p` is a legal query point.
    #[pyo3(signature = (p, what="point"))]
    fn check_point(&self, p: (f64, f64), what: &str) -> PyResult<()> {
        self.check(what, p).map(|_| ())
    }

    /// Is the segment from `a` to `b` free by the GPPC rules (the ends' own restrictions aside)?
    fn segment_free(&self, a: (f64, f64), b: (f64, f64)) -> PyResult<bool> {
        for (w, p) in [("a", a), ("b", b)] {
            if !(p.0.is_finite() && p.1.is_finite()) {
                return Err(explain(w, p, PointError::NotFinite));
            }
        }
        Ok(self.grid.segment_free(a, b))
    }

    /// Finds every corner's edges now (GIL released, all threads): the number of edges. Past
    /// `time_limit_s` seconds, TimeoutError (the edges found stay); MemoryError when they would
    /// not fit in memory (estimated from a sample of corners first).
    #[pyo3(signature = (time_limit_s=None))]
    fn prepare(&self, py: Python<'_>, time_limit_s: Option<f64>) -> PyResult<usize> {
        check_limit(time_limit_s)?;
        let (over, watch) = (Deadline::new(time_limit_s), SignalWatch::new(py)?);
        let halted = || over.passed() || watch.check();
        let grid = &self.grid;
        let n = watch.run(py, || guarded("Grid.prepare", || grid.prepare(&halted)))?;
        let n = watch.outcome(n)?.map_err(PyMemoryError::new_err)?;
        n.ok_or_else(|| over.error("Grid.prepare"))
    }

    /// The shortest path from `start` to `goal` (a `GridPath`: points as an (n, 2) array,
    /// length), or None when there is none. start == goal gives the one-point path and length 0.
    #[pyo3(signature = (start, goal, time_limit_s=None))]
    fn shortest_path(
        &self,
        py: Python<'_>,
        start: (f64, f64),
        goal: (f64, f64),
        time_limit_s: Option<f64>,
    ) -> PyResult<Option<PyGridPath>> {
        self.query(py, start, goal, time_limit_s)
    }

    /// [`PyGrid::shortest_path`] with no time limit when both points are tuples of two floats or
    /// ints; NotImplemented for anything else (the caller's checks then name what is wrong).
    fn shortest_path_plain<'py>(
        &self,
        py: Python<'py>,
        start: &Bound<'py, PyAny>,
        goal: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (Some(a), Some(b)) = (plain_point(start), plain_point(goal)) else {
            return Ok(py.NotImplemented().into_bound(py));
        };
        Ok(self.query(py, a, b, None)?.into_pyobject(py)?.into_any())
    }

    /// Many queries at once (GIL released, rayon across queries): `starts` and `goals` (n, 2)
    /// arrays; returns (lengths, a float64 array with NaN where no path exists; paths, a list of
    /// (k, 2) arrays or None).
    #[pyo3(signature = (starts, goals, time_limit_s=None))]
    #[allow(clippy::type_complexity)] // a pair of what Python gets back
    fn shortest_paths<'py>(
        &self,
        py: Python<'py>,
        starts: PyReadonlyArray2<'py, f64>,
        goals: PyReadonlyArray2<'py, f64>,
        time_limit_s: Option<f64>,
    ) -> PyResult<(
        Bound<'py, PyArray1<f64>>,
        Vec<Option<Bound<'py, numpy::PyArray2<f64>>>>,
    )> {
        let found = self.batch(py, &starts, &goals, time_limit_s)?;
        let paths = found
            .iter()
            .map(|f| f.as_ref().map(|f| path_array(py, f)))
            .collect();
        Ok((lengths_of(&found).into_pyarray(py), paths))
    }

    /// [`PyGrid::shortest_paths`] with the paths in three arrays: (lengths; every path's points
    /// one after another, (m, 2); offsets, (n + 1,) int64: path i is points[offsets[i]:offsets[i +
    /// 1]], empty where none exists).
    #[pyo3(signature = (starts, goals, time_limit_s=None))]
    #[allow(clippy::type_complexity)] // a triple of what Python gets back
    fn shortest_paths_flat<'py>(
        &self,
        py: Python<'py>,
        starts: PyReadonlyArray2<'py, f64>,
        goals: PyReadonlyArray2<'py, f64>,
        time_limit_s: Option<f64>,
    ) -> PyResult<(
        Bound<'py, PyArray1<f64>>,
        Bound<'py, numpy::PyArray2<f64>>,
        Bound<'py, PyArray1<i64>>,
    )> {
        let found = self.batch(py, &starts, &goals, time_limit_s)?;
        let mut offsets = Vec::with_capacity(found.len() + 1);
        offsets.push(0i64);
        let mut flat = Vec::new();
        for f in &found {
            if let Some(f) = f {
                flat.extend(f.path.iter().flat_map(|p| [p.0, p.1]));
            }
            offsets.push((flat.len() / 2) as i64);
        }
        let points = numpy::ndarray::Array2::from_shape_vec((flat.len() / 2, 2), flat)
            .expect("two coordinates a point")
            .into_pyarray(py);
        Ok((
            lengths_of(&found).into_pyarray(py),
            points,
            offsets.into_pyarray(py),
        ))
    }

    fn __repr__(&self) -> String {
        let (w, h) = self.grid.size();
        format!(
            "Grid({w} x {h} cells, {} corners)",
            self.grid.corner_count()
        )
    }
}
