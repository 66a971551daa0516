//! Conversions between Python values and the crate's types; errors become `ValueError`s that name
//! what is wrong.

use std::sync::atomic::{AtomicBool, AtomicU32, AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use pyo3::exceptions::{PyRuntimeError, PyTimeoutError, PyValueError};
use pyo3::prelude::*;

use crate::config::Method;
use crate::geometry::{Shape, P2};

/// Rows of four numbers (poses) as a numpy (n, 4) float64 array.
pub fn rows4<'py>(py: Python<'py>, rows: Vec<[f64; 4]>) -> Bound<'py, numpy::PyArray2<f64>> {
    use numpy::IntoPyArray;
    let n = rows.len();
    let flat: Vec<f64> = rows.into_iter().flatten().collect();
    numpy::ndarray::Array2::from_shape_vec((n, 4), flat)
        .expect("four columns a row")
        .into_pyarray(py)
}

pub fn err(msg: String) -> PyErr {
    PyValueError::new_err(msg)
}

/// A call's time limit (seconds from its start; None: none).
pub struct Deadline {
    started: Instant,
    limit: Option<f64>,
}

impl Deadline {
    pub fn new(limit: Option<f64>) -> Self {
        Deadline {
            started: Instant::now(),
            limit,
        }
    }

    /// Has the limit passed?
    pub fn passed(&self) -> bool {
        self.limit
            .is_some_and(|t| self.started.elapsed().as_secs_f64() >= t)
    }

    /// The TimeoutError of `entry` stopped by this limit.
    pub fn error(&self, entry: &str) -> PyErr {
        PyTimeoutError::new_err(format!(
            "{entry}: the time limit of {} s passed before it finished",
            self.limit.unwrap_or_default()
        ))
    }
}

/// How often [`SignalWatch::run`] runs the signal handlers, milliseconds.
pub const WATCH_PERIOD_MS: u64 = 10;

/// ValueError unless a time limit is None or a positive number of seconds.
pub fn check_limit(time_limit_s: Option<f64>) -> PyResult<()> {
    match time_limit_s {
        Some(t) if t.is_nan() || t <= 0.0 => Err(err(format!(
            "time_limit_s: must be a positive number of seconds, got {t}"
        ))),
        _ => Ok(()),
    }
}

/// Where the last panic happened (file:line), recorded by the hook of [`quiet_panics`].
static PANIC_AT: Mutex<Option<String>> = Mutex::new(None);

/// Replaces Rust's panic hook, which prints to stderr, by one that records where the panic
/// happened: every entry point turns a panic into a `RuntimeError` carrying its message and place
/// ([`guarded`]), so the print would say it twice. With `RUST_BACKTRACE` set (not 0), the default
/// hook prints as well, for whoever debugs the core.
pub fn quiet_panics() {
    let default = std::panic::take_hook();
    let loud = std::env::var_os("RUST_BACKTRACE").is_some_and(|v| v != "0");
    std::panic::set_hook(Box::new(move |info| {
        let at = info
            .location()
            .map(|l| format!("{}:{}", l.file(), l.line()));
        *PANIC_AT.lock().unwrap_or_else(|p| p.into_inner()) = at;
        if loud {
            default(info);
        }
    }));
}

/// Runs `f`, turning a panic (a bug in the core) into a `RuntimeError` that names the entry point
/// and where it happened, so that a caller's `except Exception` sees it and the interpreter stays
/// usable.
pub fn guarded<T>(name: &str, f: impl FnOnce() -> T) -> PyResult<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).map_err(|payload| {
        let what = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".to_string());
        let at = PANIC_AT
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .take()
            .map(|l| format!(" (at {l})"))
            .unwrap_or_default();
        PyRuntimeError::new_err(format!(
            "gapath_rs._core.{name}: internal error (a bug; please report it): {what}{at}"
        ))
    })
}

pub fn pt(p: (f64, f64)) -> P2 {
    P2::new(p.0, p.1)
}

pub fn pts(v: &[(f64, f64)]) -> Vec<P2> {
    v.iter().map(|&p| pt(p)).collect()
}

/// A point that must be finite; the error names it (`what`).
pub fn fpt(p: (f64, f64), what: &str) -> PyResult<P2> {
    if p.0.is_finite() && p.1.is_finite() {
        Ok(pt(p))
    } else {
        Err(err(format!(
            "{what}: coordinates must be finite, got ({:?}, {:?})",
            p.0, p.1
        )))
    }
}

/// A path whose points must all be finite; the error names the first that is not.
pub fn fpts(v: &[(f64, f64)], what: &str) -> PyResult<Vec<P2>> {
    v.iter()
        .enumerate()
        .map(|(i, &p)| fpt(p, &format!("{what}[{i}]")))
        .collect()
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

/// Ctrl-C while the GIL is released: every 20 ms at most, the calling thread asks Python whether a
/// signal arrived (off Python's main thread, where no handler runs, Python answers no at once);
/// the run's other threads read the flag it raises. The handler's exception (`KeyboardInterrupt`) is
/// kept and raised when the run has wound down.
pub struct SignalWatch {
    caller: std::thread::ThreadId,
    origin: Instant,
    last_us: AtomicU64,
    raised: AtomicBool,
    /// Checks asked for so far.
    calls: AtomicU32,
    error: Mutex<Option<PyErr>>,
}

impl SignalWatch {
    // No Python call here: a short query should not pay for asking which thread it is on.
    pub fn new(_py: Python<'_>) -> PyResult<Self> {
        Ok(SignalWatch {
            caller: std::thread::current().id(),
            origin: Instant::now(),
            last_us: AtomicU64::new(0),
            raised: AtomicBool::new(false),
            calls: AtomicU32::new(0),
            error: Mutex::new(None),
        })
    }

    pub fn check(&self) -> bool {
        if self.raised.load(Ordering::Relaxed) {
            return true;
        }
        // Asked once per settled node or individual: look at the clock one time in 32 only.
        if self.calls.fetch_add(1, Ordering::Relaxed) % 32 != 0 {
            return false;
        }
        if std::thread::current().id() != self.caller {
            return false;
        }
        let now = self.origin.elapsed().as_micros() as u64;
        if now < self.last_us.load(Ordering::Relaxed) + 20_000 {
            return false;
        }
        self.last_us.store(now, Ordering::Relaxed);
        self.signalled()
    }

    /// Runs the signal handlers now (the caller's thread, the GIL taken for it): true, and the
    /// exception kept, when one raised.
    fn signalled(&self) -> bool {
        if let Err(e) = Python::attach(|py| py.check_signals()) {
            *self.error.lock().unwrap_or_else(|p| p.into_inner()) = Some(e);
            self.raised.store(true, Ordering::Relaxed);
            return true;
        }
        false
    }

    /// Runs `work` (GIL released) on a helper thread while the calling thread runs the signal
    /// handlers every [`WATCH_PERIOD_MS`]: work fanned out to the thread pool never runs on the
    /// caller's thread, where [`SignalWatch::check`] looks, so without this a Ctrl-C would wait
    /// for the whole batch. Once a handler raises, every `check` says so, on any thread.
    pub fn run<T: Send>(&self, py: Python<'_>, work: impl FnOnce() -> T + Send) -> T {
        py.detach(|| {
            std::thread::scope(|s| {
                // The helper says when it is done, so a short batch does not wait out a period.
                let (done, finished) = std::sync::mpsc::channel::<()>();
                let h = s.spawn(move || {
                    let out = work();
                    let _ = done.send(());
                    out
                });
                let period = std::time::Duration::from_millis(WATCH_PERIOD_MS);
                while let Err(std::sync::mpsc::RecvTimeoutError::Timeout) =
                    finished.recv_timeout(period)
                {
                    if !self.raised.load(Ordering::Relaxed) {
                        self.signalled();
                    }
                }
                h.join().unwrap_or_else(|e| std::panic::resume_unwind(e))
            })
        })
    }

    /// `value`, or the exception a signal handler raised meanwhile.
    pub fn outcome<T>(self, value: T) -> PyResult<T> {
        match self.error.into_inner().unwrap_or_else(|p| p.into_inner()) {
            Some(e) => Err(e),
            None => Ok(value),
        }
    }
}

/// How the robot drives (a `gapath_rs.params.Drive`, read by attribute): the turning radius
/// (units; 0: none), the headings (radians), the footprint's outline (units, robot frame) and
/// reversing as (penalty, gear change cost, min reverse length).
#[derive(FromPyObject)]
pub struct DriveArg {
    pub min_turn_radius: f64,
    pub start_heading: Option<f64>,
    pub goal_heading: Option<f64>,
    pub footprint: Option<Vec<(f64, f64)>>,
    pub reverse: Option<(f64, f64, f64)>,
}

impl DriveArg {
    /// The core's drive (`None`: no turning radius) with its reversing; errors name the field.
    pub fn drive(&self) -> PyResult<Option<crate::config::Drive>> {
        use crate::config::{Drive, Reverse};
        let drive =
            Drive::new(self.min_turn_radius, self.start_heading, self.goal_heading).map_err(err)?;
        let reverse = self
            .reverse
            .map(|(p, c, m)| Reverse::new(p, c, m).map_err(err))
            .transpose()?;
        if reverse.is_some() && drive.is_none() {
            return Err(err("reverse: needs min_turn_radius > 0".to_string()));
        }
        Ok(drive.map(|d| d.with_reverse(reverse)))
    }

    /// The footprint, checked (`None`: the disc alone).
    pub fn footprint(&self) -> PyResult<Option<crate::footprint::Footprint>> {
        self.footprint
            .as_ref()
            .map(|f| crate::footprint::Footprint::new(&fpts(f, "footprint")?).map_err(err))
            .transpose()
    }
}
