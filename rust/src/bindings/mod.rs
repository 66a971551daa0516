//! PyO3 bindings, the extension module `gapath_rs._core`: they convert Python values, delegate to
//! the crate and map its errors to `ValueError`. No algorithm lives here.
//!
//! * `conversion`: points, obstacles, methods and results between Python and the crate;
//! * `environment`: the prepared workspace (`Environment`) and its queries;
//! * `rng`: the random stream (`Stream`) the experiment's scenario generator draws from;
//! * `distance`: the grid distance transform (`cell_distances`, `band_reach`) costmaps are measured
//!   by;
//! * `grid`: the grid-map engine (`Grid`): exact shortest paths by the GPPC rules, batched;
//! * `plan`: runs of the GA (`plan`, `plan_many`), their results (`Run`) and the opaque
//!   `Population` a replan continues from;
//! * `nsga2`: multi-objective runs (`pareto`), their result `ParetoRun` and its members, and
//!   `pareto_objectives`;
//! * `poses`: time-stamped poses along a motion (`poses_of_pieces`, `_of_polyline`, `_of_schedule`);
//! * `smoothing`: drivable paths (`smooth`) and their result `Smooth`;
//! * `steering`: Dubins and Reeds–Shepp paths between poses (`steer`, `steer_sample`,
//!   `steer_lengths`);
//! * `timing`: timed paths among moving obstacles (`time_path`, `earliest_path`, `timed_replan`);
//! * `testing`: entry points for the cross-checks against the reference (`_core.testing`).

use pyo3::prelude::*;

mod conversion;
mod distance;
mod environment;
mod grid;
mod nsga2;
mod plan;
mod poses;
mod rng;
mod smoothing;
mod steering;
mod testing;
mod timing;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    conversion::quiet_panics();
    m.add_class::<environment::PyEnvironment>()?;
    m.add_class::<grid::PyGrid>()?;
    m.add_class::<grid::PyGridPath>()?;
    m.add_function(wrap_pyfunction!(distance::cell_distances, m)?)?;
    m.add_function(wrap_pyfunction!(distance::band_reach, m)?)?;
    m.add_class::<rng::PyStream>()?;
    m.add_class::<plan::PyRun>()?;
    m.add_class::<plan::PyPopulation>()?;
    m.add_function(wrap_pyfunction!(plan::plan, m)?)?;
    m.add_function(wrap_pyfunction!(plan::plan_many, m)?)?;
    m.add_class::<nsga2::PyParetoRun>()?;
    m.add_class::<nsga2::PyMember>()?;
    m.add_function(wrap_pyfunction!(nsga2::pareto, m)?)?;
    m.add_function(wrap_pyfunction!(nsga2::pareto_objectives, m)?)?;
    m.add_function(wrap_pyfunction!(poses::poses_of_pieces, m)?)?;
    m.add_function(wrap_pyfunction!(poses::poses_of_polyline, m)?)?;
    m.add_function(wrap_pyfunction!(poses::poses_of_schedule, m)?)?;
    m.add_class::<smoothing::PySmooth>()?;
    m.add_function(wrap_pyfunction!(smoothing::smooth, m)?)?;
    m.add_function(wrap_pyfunction!(steering::steer, m)?)?;
    m.add_function(wrap_pyfunction!(steering::steer_sample, m)?)?;
    m.add_function(wrap_pyfunction!(steering::steer_lengths, m)?)?;
    m.add_function(wrap_pyfunction!(timing::time_path, m)?)?;
    m.add_function(wrap_pyfunction!(timing::earliest_path, m)?)?;
    m.add_function(wrap_pyfunction!(timing::timed_replan, m)?)?;
    m.add_function(wrap_pyfunction!(timing::union_blocks, m)?)?;
    m.add_function(wrap_pyfunction!(environment::swept_clearance, m)?)?;
    m.add_function(wrap_pyfunction!(environment::polygon_problem, m)?)?;
    m.add_function(wrap_pyfunction!(environment::check_affordable, m)?)?;
    m.add_function(wrap_pyfunction!(environment::swept_blocks, m)?)?;
    m.add("TOL_REL", crate::geometry::TOL_REL)?;
    testing::register(m)?;
    Ok(())
}
