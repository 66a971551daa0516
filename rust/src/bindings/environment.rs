//! The prepared workspace and its queries, as `gapath_rs._core.Environment`.

use pyo3::prelude::*;

use super::conversion::{
    check_limit, err, fpt, fpts, guarded, pt, tuples, Deadline, DriveArg, ObstacleArg, SignalWatch,
};
use super::timing::{to_traffic, TrafficArg};
use crate::blocking::Traffic;
use crate::config::Drive;
use crate::environment::{give_up, Environment, BUILD_HALTED};
use crate::geometry::{Shape, P2};
use crate::map_paths::{MapPaths, Placement};
use crate::{fitness, sweep, visibility};
use pyo3::exceptions::{PyMemoryError, PyTimeoutError, PyTypeError};

/// The workspace, built once (GIL released): bounds [xmin, ymin, xmax, ymax], obstacles (objects
/// like `gapath_rs.Rect`, `Circle`, `Polygon`), robot radius; workspace units. With `traffic`
/// (movers, t0, speed, wait_step, max_wait) the fitness costs paths by their earliest arrival.
#[pyclass(name = "Environment", module = "gapath_rs._core", frozen)]
pub struct PyEnvironment {
    pub env: Environment,
    /// The drive the fitness costs smoothed paths of (`crate::fitness::Costing`).
    pub drive: Option<Drive>,
    /// The movers and pace the fitness costs arrivals among (`crate::fitness::Costing`).
    pub traffic: Option<Box<Traffic>>,
}

impl PyEnvironment {
    /// How the fitness costs a path on this environment with `weights` (its drive and traffic).
    pub fn costing(&self, weights: [f64; 4]) -> fitness::Costing<'_> {
        fitness::Costing {
            weights,
            drive: self.drive,
            traffic: self.traffic.as_deref(),
            keep_lines: false,
        }
    }

    fn obstacle_index(&self, k: usize) -> PyResult<usize> {
        if k >= self.env.obstacles.len() {
            return Err(err(format!("obstacle index {k} out of range")));
        }
        Ok(k)
    }
}

#[pymethods]
impl PyEnvironment {
    #[new]
    #[pyo3(signature = (bounds, obstacles, robot_radius, safety_margin=0.0, preferred_clearance=0.0, drive=None, traffic=None, time_limit_s=None))]
    #[allow(clippy::too_many_arguments)] // the constructor's keywords, argument for argument
    fn new(
        bounds: [f64; 4],
        obstacles: &Bound<'_, PyAny>,
        robot_radius: f64,
        safety_margin: f64,
        preferred_clearance: f64,
        drive: Option<DriveArg>,
        traffic: Option<TrafficArg>,
        time_limit_s: Option<f64>,
    ) -> PyResult<Self> {
        let py = obstacles.py();
        // With a time limit (seconds from this call) the build gives up with TimeoutError, in
        // the conversion of the obstacles as in the core's build.
        let deadline = Deadline::new(time_limit_s);
        let over = || deadline.passed();
        let (drive, footprint) = match &drive {
            Some(d) => (d.drive()?, d.footprint()?),
            None => (None, None),
        };
        let traffic = traffic.as_ref().map(to_traffic).transpose()?;
        let mut args: Vec<ObstacleArg> = Vec::new();
        for (i, item) in obstacles.try_iter()?.enumerate() {
            if i % 1024 == 0 && over() {
                return Err(PyTimeoutError::new_err(give_up(args)));
            }
            let o: ObstacleArg = item?
                .extract()
                .map_err(|e| PyTypeError::new_err(format!("obstacles[{i}]: {e}")))?;
            args.push(o);
        }
        let watch = SignalWatch::new(py)?;
        let halted = || over() || watch.check();
        let env = py.detach(|| {
            guarded("Environment", || {
                let mut shapes = Vec::with_capacity(args.len());
                for i in 0..args.len() {
                    if i % 1024 == 0 && halted() {
                        return Err(give_up((args, shapes)));
                    }
                    shapes.push(args[i].shape().map_err(|e| format!("obstacles[{i}] {e}"))?);
                }
                drop(args);
                Environment::with_clearances_until(
                    bounds,
                    shapes,
                    robot_radius,
                    safety_margin,
                    preferred_clearance,
                    &halted,
                )
                .map(|e| e.with_footprint(footprint))
            })
        })?;
        let env = watch.outcome(env)?;
        match env {
            Err(e) if e == BUILD_HALTED => Err(PyTimeoutError::new_err(BUILD_HALTED)),
            env => Ok(PyEnvironment {
                env: env.map_err(err)?,
                drive,
                traffic: traffic.map(Box::new),
            }),
        }
    }

    /// Grazing tolerance, workspace units.
    #[getter]
    fn tol(&self) -> f64 {
        self.env.tol
    }

    /// Workspace diagonal, workspace units.
    #[getter]
    fn diag(&self) -> f64 {
        self.env.diag
    }

    fn check_endpoint(&self, p: (f64, f64), name: &str) -> PyResult<()> {
        self.env.check_endpoint(pt(p), name).map_err(err)
    }

    fn segment_free(&self, a: (f64, f64), b: (f64, f64)) -> PyResult<bool> {
        Ok(self.env.segment_free(fpt(a, "a")?, fpt(b, "b")?))
    }

    /// True when the footprint (if any) drives forward along a→b, heading a→b.
    fn footprint_line_free(&self, a: (f64, f64), b: (f64, f64)) -> PyResult<bool> {
        Ok(self.env.footprint_line_free(fpt(a, "a")?, fpt(b, "b")?))
    }

    /// True when the footprint (if any) drives along the arc (centre, radius, start angle, sweep;
    /// radians, sweep > 0 counter-clockwise), heading along it.
    fn footprint_arc_free(
        &self,
        center: (f64, f64),
        radius: f64,
        start: f64,
        sweep: f64,
    ) -> PyResult<bool> {
        let c = fpt(center, "center")?;
        for (name, v) in [("radius", radius), ("start", start), ("sweep", sweep)] {
            if !v.is_finite() {
                return Err(err(format!("{name}: must be finite, got {v}")));
            }
        }
        if radius < 0.0 || sweep.abs() > std::f64::consts::TAU {
            return Err(err(format!(
                "arc: needs radius >= 0 and |sweep| <= 2 pi, got {radius} and {sweep}"
            )));
        }
        Ok(self.env.footprint_arc_free(&crate::arc::Arc {
            center: c,
            radius,
            start,
            sweep,
        }))
    }

    /// True when the footprint (if any) turns on the spot at p from `heading` by `turn` radians.
    fn footprint_turn_free(&self, p: (f64, f64), heading: f64, turn: f64) -> PyResult<bool> {
        if !(heading.is_finite() && turn.is_finite() && turn.abs() <= std::f64::consts::TAU) {
            return Err(err(format!(
                "heading, turn: need finite angles and |turn| <= 2 pi, got {heading} and {turn}"
            )));
        }
        Ok(self.env.footprint_turn_free(fpt(p, "p")?, heading, turn))
    }

    fn point_free(&self, p: (f64, f64)) -> PyResult<bool> {
        Ok(self.env.point_free(fpt(p, "p")?))
    }

    fn blocking_obstacle(&self, a: (f64, f64), b: (f64, f64)) -> PyResult<Option<usize>> {
        let (a, b) = (fpt(a, "a")?, fpt(b, "b")?);
        guarded("Environment.blocking_obstacle", || {
            self.env.blocking_obstacle(a, b)
        })
    }

    fn detour_vertices(&self, k: usize) -> PyResult<Vec<(f64, f64)>> {
        let k = self.obstacle_index(k)?;
        Ok(self
            .env
            .obstacle_corners(k)
            .iter()
            .map(|c| (c.p.x, c.p.y))
            .collect())
    }

    fn detour(&self, a: (f64, f64), b: (f64, f64), k: usize) -> PyResult<Option<Vec<(f64, f64)>>> {
        let k = self.obstacle_index(k)?;
        let (a, b) = (fpt(a, "a")?, fpt(b, "b")?);
        let found = guarded("Environment.detour", || {
            visibility::detour(&self.env, a, b, k, &crate::config::never)
        })?;
        Ok(found.map(|d| tuples(&d)))
    }

    /// Lets the grid engine `grid` answer this workspace's shortest paths (its roadmap queries,
    /// method ours's seed and repairs) where it takes both ends: for a workspace made from that
    /// grid's cells, placed with cell (x, y) at `origin + scale * (x, y)`, or rows running down
    /// from `top` when given (workspace units). Only a point robot without margins plans on it
    /// (ValueError otherwise). False when an engine was set already (it stays).
    #[pyo3(signature = (grid, origin, scale, top=None))]
    fn use_grid(
        &self,
        grid: &super::grid::PyGrid,
        origin: (f64, f64),
        scale: f64,
        top: Option<f64>,
    ) -> PyResult<bool> {
        if self.env.radius != 0.0 || self.drive.is_some() || self.env.footprint.is_some() {
            return Err(err(
                "use_grid: only a point robot without margins plans on a grid's engine".to_string(),
            ));
        }
        let finite =
            origin.0.is_finite() && origin.1.is_finite() && top.map_or(true, f64::is_finite);
        if !(finite && scale.is_finite() && scale > 0.0) {
            return Err(err(format!(
                "use_grid: origin {origin:?}, scale {scale} and top {top:?} must be finite, scale > 0"
            )));
        }
        let placement = Placement {
            origin: pt(origin),
            scale,
            top,
        };
        let paths = MapPaths {
            grid: grid.grid.clone(),
            placement,
        };
        Ok(self.env.set_exact(Box::new(paths)))
    }

    #[pyo3(signature = (a, b, time_limit_s=None))]
    fn roadmap_path(
        &self,
        py: Python<'_>,
        a: (f64, f64),
        b: (f64, f64),
        time_limit_s: Option<f64>,
    ) -> PyResult<Option<Vec<(f64, f64)>>> {
        let (a, b) = (fpt(a, "a")?, fpt(b, "b")?);
        check_limit(time_limit_s)?;
        let (over, watch) = (Deadline::new(time_limit_s), SignalWatch::new(py)?);
        let halted = || over.passed() || watch.check();
        let found = py.detach(|| {
            guarded("Environment.roadmap_path", || {
                crate::roadmap::roadmap_path_until(&self.env, a, b, &halted)
            })
        })?;
        let found = watch.outcome(found)?;
        if found.is_none() && over.passed() {
            return Err(over.error("roadmap_path"));
        }
        Ok(found.map(|d| tuples(&d)))
    }

    /// Finds every corner's roadmap edges now, in parallel, GIL released: the number of edges, or
    /// None when the environment does not cache them; TimeoutError past `time_limit_s` seconds
    /// (the edges earlier queries found stay cached; none of this call's).
    #[pyo3(signature = (time_limit_s=None))]
    fn prepare_roadmap(
        &self,
        py: Python<'_>,
        time_limit_s: Option<f64>,
    ) -> PyResult<Option<usize>> {
        let (over, watch) = (Deadline::new(time_limit_s), SignalWatch::new(py)?);
        let halted = || over.passed() || watch.check();
        let found = watch.run(py, || {
            guarded("Environment.prepare_roadmap", || {
                self.env.prepare_roadmap(&halted)
            })
        })?;
        let found = watch.outcome(found)?;
        if found.is_none() && self.env.caches_roadmap() {
            return Err(PyTimeoutError::new_err(
                "prepare_roadmap: the time limit passed before every corner's edges were found",
            ));
        }
        Ok(found)
    }

    fn count_infeasible(&self, path: Vec<(f64, f64)>) -> PyResult<usize> {
        let p = fpts(&path, "path")?;
        guarded("Environment.count_infeasible", || {
            self.env.count_infeasible(&p)
        })
    }

    fn clearance(&self, path: Vec<(f64, f64)>) -> PyResult<f64> {
        let p = fpts(&path, "path")?;
        guarded("Environment.clearance", || self.env.clearance(&p))
    }

    /// The clearance shortfall below the preferred clearance integrated along `path` (units²).
    fn clearance_shortfall(&self, path: Vec<(f64, f64)>) -> PyResult<f64> {
        let p = fpts(&path, "path")?;
        guarded("Environment.clearance_shortfall", || {
            self.env.clearance_shortfall(&p)
        })
    }

    fn cost(&self, weights: [f64; 4], path: Vec<(f64, f64)>) -> PyResult<f64> {
        let p = fpts(&path, "path")?;
        guarded("Environment.cost", || {
            fitness::cost(&self.env, &self.costing(weights), &p)
        })
    }

    /// Costs of a population of equal-length paths, a float64 array (n, L, 2), evaluated in parallel
    /// (rayon) with the GIL released.
    fn evaluate_population<'py>(
        &self,
        py: Python<'py>,
        weights: [f64; 4],
        paths: numpy::PyReadonlyArray3<'py, f64>,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        use numpy::{IntoPyArray, PyUntypedArrayMethods};
        let shape = paths.shape().to_vec();
        if shape[2] != 2 || shape[1] < 2 {
            return Err(err(format!(
                "paths: expected shape (n, L >= 2, 2), got {shape:?}"
            )));
        }
        let view = paths.as_array();
        let flat: Vec<P2> = view
            .as_standard_layout()
            .as_slice()
            .expect("a standard-layout array is contiguous")
            .chunks(2)
            .map(|c| P2::new(c[0], c[1]))
            .collect();
        if let Some(i) = flat
            .iter()
            .position(|p| !(p.x.is_finite() && p.y.is_finite()))
        {
            return Err(err(format!(
                "paths: coordinates must be finite (path {}, point {})",
                i / shape[1],
                i % shape[1]
            )));
        }
        let (env, costing) = (&self.env, self.costing(weights));
        let costs = py.detach(|| {
            guarded("Environment.evaluate_population", || {
                fitness::evaluate_population(env, &costing, &flat, shape[1])
            })
        })?;
        Ok(costs.into_pyarray(py))
    }
}

/// MemoryError unless `bytes` more can be had now (`crate::config::affordable`: the machine's free
/// memory, a reservation); `what` names what needs them.
#[pyfunction]
pub fn check_affordable(bytes: u64, what: &str) -> PyResult<()> {
    crate::config::affordable(bytes).map_err(|e| PyMemoryError::new_err(format!("{what}: {e}")))
}

/// What is wrong with a polygon's points (fewer than 3, one repeated by the next, self-
/// intersecting, zero area), or None: the checks of `Shape::polygon` (its edge sweep in n log n),
/// GIL released. The points must be finite (the caller checked them).
#[pyfunction]
pub fn polygon_problem(py: Python<'_>, points: Vec<(f64, f64)>) -> PyResult<Option<String>> {
    let pts = fpts(&points, "points")?;
    let found = py.detach(|| guarded("polygon_problem", || Shape::polygon(&pts).err()))?;
    Ok(found.map(|e| e.trim_start_matches("polygon: ").to_string()))
}

/// Clearance of the robot's disc moving from a to b during `span` seconds against `obstacle` (where
/// it is at the step's start) moving at `velocity`; see `crate::sweep`.
#[pyfunction]
pub fn swept_clearance(
    obstacle: ObstacleArg,
    velocity: (f64, f64),
    a: (f64, f64),
    b: (f64, f64),
    span: f64,
    radius: f64,
) -> PyResult<f64> {
    let (shape, v, a, b) = swept_inputs(
        &obstacle,
        velocity,
        a,
        b,
        &[("span", span), ("radius", radius)],
    )?;
    Ok(sweep::swept_clearance(&shape, v, a, b, span, radius))
}

/// Does the robot's disc moving from a to b during `span` seconds come nearer `obstacle` (moving
/// at `velocity`) than radius − tol, or, for a point robot, go deeper inside it than tol; see
/// `crate::sweep`.
#[pyfunction]
pub fn swept_blocks(
    obstacle: ObstacleArg,
    velocity: (f64, f64),
    a: (f64, f64),
    b: (f64, f64),
    span: f64,
    radius: f64,
    tol: f64,
) -> PyResult<bool> {
    let (shape, v, a, b) = swept_inputs(
        &obstacle,
        velocity,
        a,
        b,
        &[("span", span), ("radius", radius), ("tol", tol)],
    )?;
    Ok(sweep::swept_blocks(&shape, v, a, b, span, radius, tol))
}

/// The shape, velocity and ends of a swept test; ValueError naming what is not finite.
fn swept_inputs(
    obstacle: &ObstacleArg,
    velocity: (f64, f64),
    a: (f64, f64),
    b: (f64, f64),
    numbers: &[(&str, f64)],
) -> PyResult<(crate::geometry::Shape, P2, P2, P2)> {
    let shape = obstacle.shape().map_err(|e| err(format!("obstacle {e}")))?;
    let (v, a, b) = (fpt(velocity, "velocity")?, fpt(a, "a")?, fpt(b, "b")?);
    if let Some((name, x)) = numbers.iter().find(|(_, x)| !x.is_finite()) {
        return Err(err(format!("{name}: must be finite, got {x:?}")));
    }
    Ok((shape, v, a, b))
}
