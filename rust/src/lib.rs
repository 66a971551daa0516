//! gapath_rs: genetic-algorithm path planning for mobile robots in 2D workspaces with obstacles.
//!
//! The modules mirror `gapath_rs.reference` one for one; none of them knows about Python
//! (the PyO3 bindings live in `bindings`, compiled only with the `python` feature).
pub mod arc;
pub mod broad_phase;
pub mod config;
pub mod contact;
pub mod distance;
pub mod edge_grid;
pub mod environment;
pub mod fitness;
pub mod ga;
pub mod geometry;
pub mod grid;
pub mod hypervolume;
pub mod metrics;
pub mod nsga2;
pub mod operators;
pub mod poses;
pub mod rng;
pub mod shadow;
pub mod smoothing;
pub mod sweep;
pub mod timing;
pub mod visibility;

#[cfg(feature = "python")]
mod bindings;

pub use config::{Config, Method};
pub use environment::Environment;
pub use ga::{run, Problem, RunResult, Status};
pub use geometry::{Shape, P2};
