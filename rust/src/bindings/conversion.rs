//! Conversions between Python values and the crate's types; errors become `ValueError`s that name
//! what is wrong.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::config::Method;
use crate::geometry::{Shape, P2};

pub fn err(msg: String) -> PyErr {
    PyValueError::new_err(msg)
}

pub fn pt(p: (f64, f64)) -> P2 {
    P2::new(p.0, p.1)
}

pub fn pts(v: &[(f64, f64)]) -> Vec<P2> {
    v.iter().map(|&p| pt(p)).collect()
}

pub fn tuples(v: &[P2]) -> Vec<(f64, f64)> {
    v.iter().map(|p| (p.x, p.y)).collect()
}

/// An obstacle as `gapath_rs.Rect`, `Circle` or `Polygon` gives it, read by attribute (any object
/// with `min`/`max`, `center`/`radius` or `points` will do).
#[derive(FromPyObject)]
pub enum ObstacleArg {
    Rect { min: (f64, f64), max: (f64, f64) },
    Circle { center: (f64, f64), radius: f64 },
    Polygon { points: Vec<(f64, f64)> },
}

impl ObstacleArg {
    /// The crate's shape; an error starts with the obstacle's kind, as in "(rect): ...".
    pub fn shape(&self) -> Result<Shape, String> {
        let at = |kind: &str, e: String| format!("({kind}): {e}");
        match self {
            ObstacleArg::Rect { min, max } => {
                Shape::rect(pt(*min), pt(*max)).map_err(|e| at("rect", e))
            }
            ObstacleArg::Circle { center, radius } => {
                Shape::circle(pt(*center), *radius).map_err(|e| at("circle", e))
            }
            ObstacleArg::Polygon { points } => {
                Shape::polygon(&pts(points)).map_err(|e| at("polygon", e))
            }
        }
    }
}

/// A method by its name ('proposed', 'traditional' or 'ours').
pub struct MethodArg(pub Method);

impl<'a, 'py> FromPyObject<'a, 'py> for MethodArg {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        let name: String = obj.extract()?;
        Method::parse(&name).map(MethodArg).map_err(err)
    }
}
