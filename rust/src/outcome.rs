//! What a run of the GA gives back: why it stopped (`Status`), its result (`RunResult`: the
//! best path, its metrics, the histories, the final population) and the fields the bindings hand
//! on by name (`RunResult::fields`, the one list a new field joins beside the struct).
//!
//! Twin: `gapath_rs.reference.ga` (`RunResult`, the status names).

use crate::geometry::P2;

/// Why a run stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// The best fitness, of a feasible path, met the population's mean (within `stop_tolerance`).
    Converged,
    /// Method ours: the best fitness, of a feasible path, stopped improving (`STALL_GENERATIONS`).
    Stalled,
    MaxGenerations,
    TimeLimit,
    /// Stopped by its `interrupt` (Ctrl-C).
    Interrupted,
    /// The run ended (converged, stalled or out of generations, or the goal proven unreachable)
    /// without a feasible path. A run stopped by its time limit or interrupted keeps that status;
    /// its `infeasible_segments` say whether its path is feasible.
    NoFeasiblePath,
}

impl Status {
    pub fn name(self) -> &'static str {
        match self {
            Status::Converged => "converged",
            Status::Stalled => "stalled",
            Status::MaxGenerations => "max_generations",
            Status::TimeLimit => "time_limit",
            Status::Interrupted => "interrupted",
            Status::NoFeasiblePath => "no_feasible_path",
        }
    }
}

/// The outcome of one run.
#[derive(Clone, Debug)]
pub struct RunResult {
    pub path: Vec<P2>,
    pub cost: f64,
    /// Workspace units.
    pub length: f64,
    /// Mean turning angle, radians.
    pub smoothness: f64,
    /// Sum of the turning angles, radians.
    pub total_turning: f64,
    /// Largest turning angle, radians.
    pub max_turn: f64,
    /// Seconds for the robot of `Config::max_speed` / `max_turn_rate` (see `metrics::travel_time`).
    pub travel_time: f64,
    pub infeasible_segments: usize,
    /// Smallest distance from the robot's disc to an obstacle along the path (workspace units).
    pub clearance: f64,
    /// Generations bred (the initial population is generation 0).
    pub generations: usize,
    /// Mutations applied (uniform mutations, or shortest-path mutations tried).
    pub mutations: usize,
    /// Best and mean cost of generations 0 ..= generations.
    pub best_history: Vec<f64>,
    pub mean_history: Vec<f64>,
    /// Length of the best path of each generation (workspace units).
    pub best_length_history: Vec<f64>,
    /// Method ours: the canonical length of the roadmap's shortest path it seeds (workspace
    /// units) and the seconds since the start when the seeds were known (machine-dependent): an
    /// answer the run had before its first generation was evaluated. Both inf otherwise.
    pub seed_length: f64,
    pub seed_time_s: f64,
    /// Seconds since the start when each generation had been evaluated (machine-dependent).
    pub time_history: Vec<f64>,
    pub elapsed_s: f64,
    pub status: Status,
    /// The final population's paths (what a warm start continues from).
    pub population: Vec<Vec<P2>>,
}

/// A field of a [`RunResult`] as [`RunResult::fields`] hands it on.
pub enum Field<'a> {
    Number(f64),
    Count(usize),
    Numbers(&'a [f64]),
    Points(&'a [P2]),
    Name(&'static str),
}

impl RunResult {
    /// Every field a result carries by name (the population apart): the one list a new field
    /// joins beside the struct (the bindings hand these on; `PlanResult` reads them by name).
    pub fn fields(&self) -> [(&'static str, Field<'_>); 19] {
        use Field::{Count, Name, Number, Numbers, Points};
        [
            ("path", Points(&self.path)),
            ("cost", Number(self.cost)),
            ("length", Number(self.length)),
            ("smoothness", Number(self.smoothness)),
            ("total_turning", Number(self.total_turning)),
            ("max_turn", Number(self.max_turn)),
            ("travel_time", Number(self.travel_time)),
            ("infeasible_segments", Count(self.infeasible_segments)),
            ("clearance", Number(self.clearance)),
            ("generations", Count(self.generations)),
            ("mutations", Count(self.mutations)),
            ("best_history", Numbers(&self.best_history)),
            ("mean_history", Numbers(&self.mean_history)),
            ("best_length_history", Numbers(&self.best_length_history)),
            ("seed_length", Number(self.seed_length)),
            ("seed_time_s", Number(self.seed_time_s)),
            ("time_history", Numbers(&self.time_history)),
            ("elapsed_s", Number(self.elapsed_s)),
            ("status", Name(self.status.name())),
        ]
    }
}
