//! The GA's settings, with the defaults documented in the README.
//!
//! Twin: `gapath_rs.config` (the Python `Config`, shared by both backends, which validates first).

/// Which GA: the paper's baseline or its proposed method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Random chromosomes, rank selection, middle crossover, uniform mutation; infeasibility only penalised.
    Traditional,
    /// Adds the visibility-based initial population, gene repair, shortest-path point mutation, the
    /// position update of Eq. 7–8 and obstacle-avoidance repair (paper §III).
    Proposed,
    /// Ours: the proposed GA with the global roadmap's shortest path (`roadmap::roadmap_path`)
    /// seeded into the initial population, so no homotopy class is missed.
    Ours,
}

impl Method {
    pub fn parse(name: &str) -> Result<Method, String> {
        match name {
            "traditional" => Ok(Method::Traditional),
            "proposed" => Ok(Method::Proposed),
            "ours" => Ok(Method::Ours),
            other => Err(format!(
                "method: unknown method {other:?}; expected 'proposed', 'traditional' or 'ours'"
            )),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Method::Traditional => "traditional",
            Method::Proposed => "proposed",
            Method::Ours => "ours",
        }
    }
}

/// GA settings. Rates are probabilities; lengths are in workspace units.
///
/// With the `python` feature it is read from a `gapath_rs.Config` by attribute name, so a new option
/// is one field here and one in `config.py` (plus its row in the README).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "python", derive(pyo3::FromPyObject))]
pub struct Config {
    /// Individuals per generation (at least 2).
    pub population_size: usize,
    /// Generations bred at most.
    pub max_generations: usize,
    /// Probability that a selected pair is crossed over (else copied).
    pub crossover_rate: f64,
    /// Per-gene mutation probability.
    pub mutation_rate: f64,
    /// Interior waypoints of a traditional chromosome; the most visibility steps of a proposed one.
    pub n_waypoints: usize,
    /// Weights of normalised length, normalised total turning, infeasible segments (Eq. 1) and the
    /// clearance shortfall below `preferred_clearance`.
    pub weights: [f64; 4],
    /// Wall-clock limit in seconds (`None`: no limit). A run cut by it is not reproducible.
    pub time_limit_s: Option<f64>,
    /// Stop when mean − best ≤ stop_tolerance · |best| (the paper's "best meets average").
    pub stop_tolerance: f64,
    /// Top speed for `travel_time`, workspace units per second.
    pub max_speed: f64,
    /// Turning rate on the spot for `travel_time`, radians per second.
    pub max_turn_rate: f64,
    /// Hard constraint: every segment keeps the robot's disc at least this far from obstacles
    /// (workspace units; the bounds need only the robot radius).
    pub safety_margin: f64,
    /// Soft: the parts of the path whose clearance is below this are penalised (weight 4), workspace
    /// units; 0 turns the term off.
    pub preferred_clearance: f64,
    /// A run whose [`Config::memory_estimate`] exceeds this is refused before allocating.
    pub max_memory_bytes: u64,
    /// Drivable paths: the fitness costs the path smoothed with arcs of at least this radius
    /// (workspace units; 0: off), see `crate::smoothing`.
    pub min_turn_radius: f64,
    /// With `min_turn_radius`: the heading the path must leave the start with (radians).
    pub start_heading: Option<f64>,
    /// With `min_turn_radius`: the heading the path must reach the goal with (radians).
    pub goal_heading: Option<f64>,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            population_size: 40,
            max_generations: 300,
            crossover_rate: 0.9,
            mutation_rate: 0.1,
            n_waypoints: 10,
            weights: [1.0, 0.02, 10.0, 1.0],
            time_limit_s: None,
            stop_tolerance: 1e-3,
            max_speed: 1.0,
            max_turn_rate: 1.0,
            safety_margin: 0.0,
            preferred_clearance: 0.0,
            max_memory_bytes: 4 << 30,
            min_turn_radius: 0.0,
            start_heading: None,
            goal_heading: None,
        }
    }
}

/// Bytes NSGA-II keeps per population member beyond its chromosome (see
/// [`Config::pareto_memory_estimate`]).
pub const PARETO_BYTES_PER_MEMBER: u64 = 512;

/// Estimates up to this many bytes are not checked (any machine that runs us has them).
pub const ASK_SYSTEM_ABOVE: u64 = 16 << 20;

/// Ok when `bytes` more can be had now: at most what the system reports available (memory and
/// swap, Linux's `/proc/meminfo`; elsewhere not checked) and a reservation of that size succeeds.
/// A run past it would end the process on its first failed allocation (Rust aborts there), so
/// this is asked before allocating, whatever `max_memory_bytes` allows.
pub fn affordable(bytes: u64) -> Result<(), String> {
    if bytes <= ASK_SYSTEM_ABOVE {
        return Ok(()); // reading /proc/meminfo costs ~25 µs, more than a short plan
    }
    if let Some(free) = available_bytes() {
        if bytes > free {
            return Err(format!(
                "needs about {bytes} bytes (estimate), more than the {free} this machine has available"
            ));
        }
    }
    let n = usize::try_from(bytes).map_err(|_| format!("needs about {bytes} bytes"))?;
    Vec::<u8>::new()
        .try_reserve_exact(n)
        .map_err(|_| format!("needs about {bytes} bytes (estimate), which cannot be allocated"))
}

/// MemAvailable + SwapFree of `/proc/meminfo`, bytes (None where it cannot be read).
fn available_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let field = |name: &str| -> Option<u64> {
        let line = text.lines().find(|l| l.starts_with(name))?;
        let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
        Some(kb.saturating_mul(1024))
    };
    Some(field("MemAvailable:")?.saturating_add(field("SwapFree:").unwrap_or(0)))
}

impl Config {
    /// Bytes a run needs at most, roughly: three populations of the longest chromosomes (each gene
    /// 16 bytes) and the histories (32 bytes a generation). Saturates instead of overflowing.
    pub fn memory_estimate(&self) -> u64 {
        let extra = 2 + MAX_DETOUR_POINTS as u64;
        let genes = (self.population_size as u64).saturating_mul(self.n_waypoints as u64 + extra);
        48u64
            .saturating_mul(genes)
            .saturating_add(32u64.saturating_mul(self.max_generations as u64 + 1))
    }

    /// [`Config::memory_estimate`] plus what NSGA-II's survival holds per member of its pool of
    /// parents and children ([`PARETO_BYTES_PER_MEMBER`]: the records, their ranks, orders and
    /// fronts). Saturates instead of overflowing.
    pub fn pareto_memory_estimate(&self) -> u64 {
        self.memory_estimate()
            .saturating_add(PARETO_BYTES_PER_MEMBER.saturating_mul(self.population_size as u64))
    }

    /// An error naming the estimate unless a multi-objective run of this config fits
    /// `max_memory_bytes` (the fields are checked by [`Config::validate`]).
    pub fn validate_pareto(&self) -> Result<(), String> {
        let need = self.pareto_memory_estimate();
        if need > self.max_memory_bytes {
            return Err(format!(
                "max_memory_bytes: a multi-objective run with population_size {} and n_waypoints {} needs about {need} bytes (estimate), above max_memory_bytes {}; lower those options or raise max_memory_bytes",
                self.population_size, self.n_waypoints, self.max_memory_bytes
            ));
        }
        Ok(())
    }

    /// Checks every field; the error names the field.
    pub fn validate(&self) -> Result<(), String> {
        if self.population_size < 2 {
            return Err(format!(
                "population_size: must be at least 2, got {}",
                self.population_size
            ));
        }
        for (name, v) in [
            ("crossover_rate", self.crossover_rate),
            ("mutation_rate", self.mutation_rate),
        ] {
            if !(0.0..=1.0).contains(&v) {
                return Err(format!("{name}: must be a probability in [0, 1], got {v}"));
            }
        }
        if self.weights.iter().any(|w| !(w.is_finite() && *w >= 0.0)) {
            return Err(format!(
                "weights: must be finite and >= 0, got {:?}",
                self.weights
            ));
        }
        if let Some(t) = self.time_limit_s {
            if t.is_nan() || t <= 0.0 {
                return Err(format!("time_limit_s: must be positive, got {t}"));
            }
        }
        for (name, v) in [
            ("max_speed", self.max_speed),
            ("max_turn_rate", self.max_turn_rate),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name}: must be finite and > 0, got {v}"));
            }
        }
        for (name, v) in [
            ("safety_margin", self.safety_margin),
            ("preferred_clearance", self.preferred_clearance),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name}: must be finite and >= 0, got {v}"));
            }
        }
        Drive::new(self.min_turn_radius, self.start_heading, self.goal_heading)?;
        let need = self.memory_estimate();
        if need > self.max_memory_bytes {
            return Err(format!(
                "max_memory_bytes: a run with population_size {}, n_waypoints {} and max_generations {} needs about {need} bytes (estimate), above max_memory_bytes {}; lower those options or raise max_memory_bytes",
                self.population_size, self.n_waypoints, self.max_generations, self.max_memory_bytes
            ));
        }
        if !(self.stop_tolerance.is_finite() && self.stop_tolerance >= 0.0) {
            return Err(format!(
                "stop_tolerance: must be finite and >= 0, got {}",
                self.stop_tolerance
            ));
        }
        Ok(())
    }
}

/// A `halted` that never halts: what a search without a time limit is given.
pub fn never() -> bool {
    false
}

/// Detour points obstacle-avoidance repair may insert into one chromosome per call, at least
/// (`operators::detour_budget`; the memory estimate counts them).
pub const MAX_DETOUR_POINTS: usize = 32;

/// A car-like robot's constraints for the fitness: the smallest turning radius (workspace units)
/// and the optional headings at start and goal (radians).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drive {
    pub radius: f64,
    pub start_heading: Option<f64>,
    pub goal_heading: Option<f64>,
    /// Reversing allowed (a car's Reeds–Shepp connections where forward ones fail), or None.
    pub reverse: Option<Reverse>,
}

/// What reversing costs: each unit driven backward counts `penalty` units (≥ 1), each gear change
/// `change` units (≥ 0), and no backward run may be shorter than `min_length` units (≥ 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reverse {
    pub penalty: f64,
    pub change: f64,
    pub min_length: f64,
}

impl Reverse {
    /// Errors name the option.
    pub fn new(penalty: f64, change: f64, min_length: f64) -> Result<Reverse, String> {
        if !(penalty.is_finite() && penalty >= 1.0) {
            return Err(format!(
                "reverse_penalty: must be finite and >= 1, got {penalty}"
            ));
        }
        for (name, v) in [
            ("gear_change_cost", change),
            ("min_reverse_length", min_length),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!(
                    "{name}: must be finite and >= 0 (workspace units), got {v}"
                ));
            }
        }
        Ok(Reverse {
            penalty,
            change,
            min_length,
        })
    }
}

impl Drive {
    /// The drive for `radius` (0: none) and the headings; errors name the option.
    pub fn new(
        radius: f64,
        start_heading: Option<f64>,
        goal_heading: Option<f64>,
    ) -> Result<Option<Drive>, String> {
        if !(radius.is_finite() && radius >= 0.0) {
            return Err(format!(
                "min_turn_radius: must be finite and >= 0 (workspace units), got {radius}"
            ));
        }
        if radius > 0.0 && !(1.0 / radius).is_finite() {
            return Err(format!(
                "min_turn_radius: {radius} is too small: its curvature 1/R is not a finite number"
            ));
        }
        for (name, h) in [
            ("start_heading", start_heading),
            ("goal_heading", goal_heading),
        ] {
            if let Some(h) = h {
                if !h.is_finite() {
                    return Err(format!(
                        "{name}: must be a finite angle in radians, got {h}"
                    ));
                }
                if h.abs() > std::f64::consts::TAU {
                    return Err(format!(
                        "{name}: {h} rad is more than a full turn; headings are in radians (degrees × π/180)"
                    ));
                }
                if radius == 0.0 {
                    return Err(format!("{name}: needs min_turn_radius > 0"));
                }
            }
        }
        Ok((radius > 0.0).then_some(Drive {
            radius,
            start_heading,
            goal_heading,
            reverse: None,
        }))
    }

    /// This drive with reversing (`None`: forward only).
    pub fn with_reverse(mut self, reverse: Option<Reverse>) -> Drive {
        self.reverse = reverse;
        self
    }
}
