//! Time-stamped poses, as `_core.poses_of_pieces`, `_core.poses_of_polyline` and
//! `_core.poses_of_schedule`: numpy tables in, a (n, 4) array of t, x, y, heading out.

use numpy::{PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use super::conversion::{err, rows4};
use crate::arc::Arc;
use crate::geometry::P2;
use crate::poses::{self, Pose, PosesError, Sampling, MAX_POSES};
use crate::smoothing::Piece;

fn table<'a>(
    a: &'a PyReadonlyArray2<'_, f64>,
    what: &str,
    cols: usize,
) -> PyResult<numpy::ndarray::ArrayView2<'a, f64>> {
    let shape = a.shape();
    if shape.len() != 2 || shape[1] != cols {
        return Err(err(format!(
            "{what}: expected an array of shape (n, {cols}), got {shape:?}"
        )));
    }
    let v = a.as_array();
    if v.iter().any(|x| !x.is_finite()) {
        return Err(err(format!("{what}: every value must be finite")));
    }
    Ok(v)
}

fn points(a: &PyReadonlyArray2<'_, f64>) -> PyResult<Vec<P2>> {
    let v = table(a, "path", 2)?;
    Ok((0..v.nrows())
        .map(|i| P2::new(v[[i, 0]], v[[i, 1]]))
        .collect())
}

fn out<'py>(
    py: Python<'py>,
    r: Result<Vec<Pose>, PosesError>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows = r.map_err(|e| match e {
        PosesError::Invalid(m) => err(m),
        PosesError::TooMany(n) => err(format!(
            "step: would make {n:.3e} poses, more than the {MAX_POSES} one call makes; take a larger step"
        )),
    })?;
    Ok(rows4(py, rows))
}

/// Poses along lines and arcs: `table` (m, 7) rows of kind (0 line, 1 arc) then a line's ax, ay,
/// bx, by or an arc's cx, cy, radius, start, sweep (radians), then the piece's length (unused).
#[pyfunction]
#[pyo3(signature = (table, step, speed, turn_rate, t0))]
pub fn poses_of_pieces<'py>(
    py: Python<'py>,
    table: PyReadonlyArray2<'_, f64>,
    step: Option<f64>,
    speed: f64,
    turn_rate: f64,
    t0: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    // A table's 8th column, where it has one, is each piece's gear (-1: driven backward).
    let cols = if table.shape().get(1) == Some(&8) {
        8
    } else {
        7
    };
    let v = self::table(&table, "table", cols)?;
    let gears: Vec<i8> = (0..v.nrows())
        .map(|i| if cols == 8 && v[[i, 7]] < 0.0 { -1 } else { 1 })
        .collect();
    let mut pieces = Vec::with_capacity(v.nrows());
    for i in 0..v.nrows() {
        let r = v.row(i);
        pieces.push(match r[0] {
            0.0 => Piece::Line {
                a: P2::new(r[1], r[2]),
                b: P2::new(r[3], r[4]),
            },
            1.0 if r[3] > 0.0 => Piece::Arc(Arc {
                center: P2::new(r[1], r[2]),
                radius: r[3],
                start: r[4],
                sweep: r[5],
            }),
            _ => {
                return Err(err(format!(
                    "table[{i}]: kind must be 0 (line) or 1 (arc, radius > 0)"
                )))
            }
        });
    }
    let s = Sampling {
        step,
        speed,
        turn_rate,
        t0,
    };
    let rows = py.detach(|| poses::of_pieces(&pieces, &gears, &s));
    out(py, rows)
}

/// Poses along a polyline (n, 2) driven leg by leg at `speed`, turning on the spot at `turn_rate`.
#[pyfunction]
#[pyo3(signature = (path, step, speed, turn_rate, t0))]
pub fn poses_of_polyline<'py>(
    py: Python<'py>,
    path: PyReadonlyArray2<'_, f64>,
    step: Option<f64>,
    speed: f64,
    turn_rate: f64,
    t0: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let p = points(&path)?;
    let s = Sampling {
        step,
        speed,
        turn_rate,
        t0,
    };
    let rows = py.detach(|| poses::of_polyline(&p, &s));
    out(py, rows)
}

/// Poses along a schedule: a polyline (n, 2) with each point's arrival and departure (s).
#[pyfunction]
#[pyo3(signature = (path, arrive, depart, step))]
pub fn poses_of_schedule<'py>(
    py: Python<'py>,
    path: PyReadonlyArray2<'_, f64>,
    arrive: PyReadonlyArray1<'_, f64>,
    depart: PyReadonlyArray1<'_, f64>,
    step: Option<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let p = points(&path)?;
    let a = arrive.as_array().to_vec();
    let d = depart.as_array().to_vec();
    let rows = py.detach(|| poses::of_schedule(&p, &a, &d, step));
    out(py, rows)
}
