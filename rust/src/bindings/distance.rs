//! The grid distance transform, as `_core.cell_distances` and `_core.band_reach`: what costmaps
//! are inflated and read by.

use numpy::{IntoPyArray, PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use rayon::prelude::*;

use super::conversion::err;
use crate::distance;

/// Per cell of a (rows, cols) bool grid, the distance (cells) between its centre and the nearest
/// centre of a True cell; inf everywhere when none is True. GIL released.
#[pyfunction]
pub fn cell_distances<'py>(
    py: Python<'py>,
    marked: PyReadonlyArray2<'_, bool>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let shape = marked.shape();
    if shape.len() != 2 {
        return Err(err(format!(
            "marked: expected a 2-D array, got shape {shape:?}"
        )));
    }
    let (rows, cols) = (shape[0], shape[1]);
    let flat: Vec<bool> = marked.as_array().iter().copied().collect();
    let d = py.detach(|| {
        let mut d = distance::squared(&flat, rows, cols);
        d.par_iter_mut().for_each(|v| *v = v.sqrt());
        d
    });
    Ok(numpy::ndarray::Array2::from_shape_vec((rows, cols), d)
        .expect("one distance a cell")
        .into_pyarray(py))
}

/// The reach (cells) of a nav2 cost grid's inflation band (`costs` a (rows, cols) uint8 grid):
/// see `distance::band_reach`. GIL released.
#[pyfunction]
pub fn band_reach(py: Python<'_>, costs: PyReadonlyArray2<'_, u8>) -> PyResult<f64> {
    let shape = costs.shape();
    if shape.len() != 2 {
        return Err(err(format!(
            "costs: expected a 2-D array, got shape {shape:?}"
        )));
    }
    let (rows, cols) = (shape[0], shape[1]);
    // A C-contiguous grid is read in place; any other is copied once.
    let owned: Vec<u8>;
    let flat: &[u8] = match costs.as_slice() {
        Ok(s) => s,
        Err(_) => {
            owned = costs.as_array().iter().copied().collect();
            &owned
        }
    };
    Ok(py.detach(|| distance::band_reach(flat, rows, cols)))
}
