//! Drivable paths: a polyline turned into straight lines and circular arcs of radius at least R,
//! tangent-continuous (G1), every piece checked exactly against the obstacles
//! ([`Environment::arc_free`], [`Environment::segment_free`]).
//!
//! Twin none (not the paper's planner): `tests/test_smoothing.py` judges it by shapely's dense
//! samples, the curvature and G1 at every joint, the headings, and the fillets' closed forms.
//!
//! Each corner is filleted with an arc of radius R tangent to both legs (it needs R·tan(θ/2) of
//! each leg, θ the turning angle; the legs are shared left to right). A fillet that does not fit
//! or is blocked (a taut path's corner sits on an obstacle's, and the fillet cuts it) gets a local
//! detour: the corner is pushed outward along its bisector, by the amount that puts the arc's
//! middle where the corner was plus the robot's clearance, then twice and four times that, the
//! first push whose legs are free and that leaves fewer corners failing is a candidate; so is
//! merging a run of close corners turning the same way (a disc robot's path rounds each obstacle
//! corner with several) into one, where the legs into and out of the run meet; the candidate that
//! leaves fewer corners failing is kept (ties: the push). A corner that still fails is kept sharp and reported as a turn on the spot (`spot_turns`): the path is then
//! drivable by a differential-drive robot, not by a car, and says so (`max_curvature` is
//! infinite). With a start (goal) heading, the path leaves S (enters T) along an arc of radius R
//! from (to) that heading, then a straight line to the next (from the previous) waypoint: a
//! Dubins-style CS (SC) connection, the shorter free turning side; the goal's never aims at the
//! start arc's end, and with both headings and no waypoint left between them the two poses are
//! joined by the shortest free Dubins CSC word. A corner a heading's arc aims at takes the arc
//! with it when pushed. Every joint is then checked: one whose heading jumps by more than
//! [`G1_TOL`] is a reported turn on the spot, so a path called drivable is G1.

use std::f64::consts::PI;

use crate::arc::{heading, turn, Arc};
use crate::config::Reverse;
use crate::environment::{Environment, MARGIN_REL};
use crate::fillet::{csc, fillets, turn_to, Fillet};
use crate::geometry::{dist, P2};
use crate::memo::Remembered;
use crate::metrics::{canonicalize, turning_angle};
use crate::reversing::{mend_breaks, robot_headings, runs_cost, Effort, QUICK, THOROUGH};
use std::cell::RefCell;

/// Push-outs tried per corner, as multiples of the first.
pub const PUSHES: [f64; 3] = [1.0, 2.0, 4.0];
/// Waypoints after the start (before the goal) a heading's connection may aim for.
pub const HEADING_REACH: usize = 3;
/// Headings at a joint of two pieces closer than this (radians) are tangent (G1).
pub const G1_TOL: f64 = 1e-9;

pub use crate::arc::Piece;

/// The outcome of [`smooth`].
#[derive(Clone, Debug)]
pub struct Smooth {
    /// Lines and arcs from start to goal, each starting where the previous ends.
    pub pieces: Vec<Piece>,
    /// Per piece, +1 driven forward or -1 backward (all +1 without reversing).
    pub gears: Vec<i8>,
    /// The polyline the pieces follow: the input's canonical form with its pushed corners (and,
    /// with headings, the ends of the start and goal arcs in place of S and T).
    pub path: Vec<P2>,
    /// Indices into `path` of the corners kept sharp: turns on the spot.
    pub spot_turns: Vec<usize>,
    /// Corners pushed outward to make room for their fillet.
    pub pushed: usize,
    /// Runs of close corners merged into one (each then filleted once).
    pub merged: usize,
    /// Every piece is free (false only when the input polyline itself is blocked, or a heading's
    /// arc could not be placed: then `heading_failed` says which end).
    pub feasible: bool,
    /// 1: the start heading could not be met, 2: the goal heading, 3: both (the path then starts
    /// or ends with a turn on the spot there). 0: met, or none given.
    pub heading_failed: u8,
    /// With a footprint: the lines and turns on the spot its swept area cannot make (then not
    /// `feasible`); 0 without one.
    pub footprint_blocked: usize,
}

impl Smooth {
    /// The length, or with reversing its cost: backward length × the penalty, plus each gear
    /// change's cost (see [`Reverse`]).
    pub fn cost(&self, reverse: Option<&Reverse>) -> f64 {
        match reverse {
            None => self.length(),
            Some(rev) => runs_cost(
                self.pieces
                    .iter()
                    .zip(&self.gears)
                    .map(|(p, &g)| (p.length(), g)),
                rev,
            ),
        }
    }

    /// How many times the gear changes along the pieces.
    pub fn gear_changes(&self) -> usize {
        self.gears.windows(2).filter(|w| w[0] != w[1]).count()
    }

    pub fn length(&self) -> f64 {
        let mut s = 0.0;
        for p in &self.pieces {
            s += p.length();
        }
        s
    }

    /// 1/R of the tightest arc, 0 without arcs, +inf with a turn on the spot.
    pub fn max_curvature(&self) -> f64 {
        if !self.spot_turns.is_empty() || self.heading_failed != 0 {
            return f64::INFINITY;
        }
        let mut k = 0.0_f64;
        for p in &self.pieces {
            if let Piece::Arc(a) = p {
                k = k.max(1.0 / a.radius);
            }
        }
        k
    }

    /// Smallest distance from the robot's disc to an obstacle along the pieces (units; +inf
    /// without obstacles), closed form: the obstacles near each piece (the broad phase), which
    /// give the minimum over all of them.
    pub fn clearance(&self, env: &Environment) -> f64 {
        let mut best = f64::INFINITY;
        for p in &self.pieces {
            best = match p {
                Piece::Line { a, b } => {
                    let lo = P2::new(a.x.min(b.x), a.y.min(b.y));
                    let hi = P2::new(a.x.max(b.x), a.y.max(b.y));
                    env.nearest_to_box(lo, hi, best, |s| s.distance_to_segment(*a, *b))
                }
                Piece::Arc(arc) => {
                    let (lo, hi) = arc.bbox();
                    env.nearest_to_box(lo, hi, best, |s| arc.distance_to_shape(s))
                }
            };
        }
        best - env.robot_radius
    }
}

/// The start and goal poses whose arcs join the polyline's ends: the first leg leaves `path[0]`
/// (the start arc's end) towards `path[1]`, the arc aimed at it; the last likewise. With them, the
/// check that stops the detours (a time limit, Ctrl-C).
#[derive(Clone, Copy)]
struct Ends<'h> {
    head: Option<(P2, f64)>,
    tail: Option<(P2, f64)>,
    halted: &'h dyn Fn() -> bool,
}

impl Ends<'_> {
    /// Corner i of an n-point polyline moved to q: the new first and last points (the ends of the
    /// arcs aimed at q again, where i is the one an arc aims at), or `None` when an arc cannot
    /// reach q.
    fn reaim(
        &self,
        env: &Environment,
        i: usize,
        n: usize,
        q: P2,
        r: f64,
    ) -> Option<[Option<P2>; 2]> {
        let end = |pose: Option<(P2, f64)>, back: f64, aimed: bool| match pose {
            Some((p, h)) if aimed => turn_to(env, p, h + back, q, r)
                .filter(|(_, g)| dist(*g, q) > env.tol)
                .map(|(_, g)| Some(g)),
            _ => Some(None),
        };
        Some([
            end(self.head, 0.0, i == 1)?,
            end(self.tail, PI, i + 2 == n)?,
        ])
    }
}

/// The first of [`PUSHES`] that moves corner i of `path` outward along its bisector so that its
/// legs are free and fewer corners fail than `failing`, with the corners then failing; `None`
/// when none does. A corner that a heading's arc aims at (`ends`) takes that arc with it: the
/// arc is aimed at the pushed corner again, so the polyline's end moves too.
fn push_out(
    env: &Environment,
    path: &[P2],
    i: usize,
    r: f64,
    sharp: &[bool],
    failing: usize,
    ends: Ends<'_>,
) -> Option<(Vec<P2>, usize)> {
    let (a, p, b) = (path[i - 1], path[i], path[i + 1]);
    let (l_in, l_out) = (dist(a, p), dist(p, b));
    let (ux, uy) = ((p.x - a.x) / l_in, (p.y - a.y) / l_in);
    let (vx, vy) = ((b.x - p.x) / l_out, (b.y - p.y) / l_out);
    let (wx, wy) = (ux - vx, uy - vy);
    let wl = (wx * wx + wy * wy).sqrt();
    if wl <= 0.0 {
        return None;
    }
    let theta = turning_angle(a, p, b);
    // Where the fillet's middle would lie inside the corner, plus the clearance it must keep.
    let base = r * (1.0 / (0.5 * theta).cos() - 1.0) + env.radius + MARGIN_REL * env.diag;
    let n = path.len();
    for k in PUSHES {
        let d = k * base;
        let q = P2::new(p.x + d * wx / wl, p.y + d * wy / wl);
        let Some([head, tail]) = ends.reaim(env, i, n, q, r) else {
            continue;
        };
        let (a, b) = (head.unwrap_or(a), tail.unwrap_or(b));
        if !(env.segment_free_seen(a, q) && env.segment_free_seen(q, b)) {
            continue;
        }
        let mut moved = path.to_vec();
        moved[i] = q;
        if let Some(g) = head {
            moved[0] = g;
        }
        if let Some(g) = tail {
            moved[n - 1] = g;
        }
        let (_, failed) = fillets(env, &moved, r, sharp, ends.halted);
        if failed.len() < failing {
            return Some((moved, failed.len()));
        }
    }
    None
}

/// Corners merged at most into one (a disc robot's roadmap path rounds each obstacle corner with
/// several close waypoints, whose legs are too short for a fillet each).
pub const MAX_MERGE: usize = 8;

/// The run of corners s..=e (s = i − 1 or i, e ≤ s + [`MAX_MERGE`] − 1, all turning the same way)
/// that, replaced by the meeting point X of the legs into s and out of e (X pushed out by
/// [`push_out`] if its own fillet fails), leaves free legs and the fewest corners failing, fewer
/// than `failing` (ties: the first found). Returns the new path, its sharp flags and its failing
/// corners' count.
fn merge(
    env: &Environment,
    path: &[P2],
    i: usize,
    r: f64,
    sharp: &[bool],
    failing: usize,
    ends: Ends<'_>,
) -> Option<(Vec<P2>, Vec<bool>, usize)> {
    let n = path.len();
    let cross = |a: P2, b: P2, c: P2| (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
    let mut best: Option<(Vec<P2>, Vec<bool>, usize)> = None;
    for s in [i.saturating_sub(1).max(1), i] {
        let side = cross(path[s - 1], path[s], path[s + 1]);
        for e in s + 1..(s + MAX_MERGE).min(n - 1) {
            if cross(path[e - 1], path[e], path[e + 1]) * side <= 0.0 {
                break;
            }
            let (a, u) = (
                path[s - 1],
                P2::new(path[s].x - path[s - 1].x, path[s].y - path[s - 1].y),
            );
            let (b, v) = (
                path[e + 1],
                P2::new(path[e].x - path[e + 1].x, path[e].y - path[e + 1].y),
            );
            let den = u.x * v.y - u.y * v.x;
            if den == 0.0 {
                continue;
            }
            let t = ((b.x - a.x) * v.y - (b.y - a.y) * v.x) / den;
            let w = ((b.x - a.x) * u.y - (b.y - a.y) * u.x) / den;
            if !(t >= 1.0 && w >= 1.0) {
                continue;
            }
            let x = P2::new(a.x + t * u.x, a.y + t * u.y);
            if !(env.segment_free_seen(a, x) && env.segment_free_seen(x, b)) {
                continue;
            }
            let mut moved = path[..s].to_vec();
            moved.push(x);
            moved.extend_from_slice(&path[e + 1..]);
            let mut flags = sharp[..s].to_vec();
            flags.push(false);
            flags.extend_from_slice(&sharp[e + 1..]);
            let (_, failed) = fillets(env, &moved, r, &flags, ends.halted);
            let candidate = if failed.contains(&s) {
                push_out(env, &moved, s, r, &flags, failed.len(), ends)
            } else {
                Some((moved, failed.len()))
            };
            if let Some((p, k)) = candidate {
                if k < best.as_ref().map_or(failing, |b| b.2) {
                    best = Some((p, flags, k));
                }
            }
        }
    }
    best
}

/// The arc leaving `poly[0]` with heading `h` towards the next waypoint, or (when it lies inside
/// both turning circles, or the way is blocked) one of the few after it ([`HEADING_REACH`]); the
/// waypoints passed over are dropped and the arc's end becomes the polyline's start. `None` (the
/// polyline untouched) when no connection is free.
fn start_turn(env: &Environment, poly: &mut Vec<P2>, h: f64, r: f64) -> Option<Arc> {
    let (k, (arc, g)) = (1..poly.len().min(1 + HEADING_REACH)).find_map(|k| {
        turn_to(env, poly[0], h, poly[k], r)
            .filter(|(_, g)| dist(*g, poly[k]) > env.tol)
            .map(|t| (k, t))
    })?;
    poly.splice(0..k, [g]);
    Some(arc)
}

/// The arc reaching the polyline's last point with heading `h` from a previous waypoint (the
/// mirror of [`start_turn`]: planned backwards from the goal, against its heading), at index
/// `first` or later (1 when the start's arc ends at `poly[0]`: aiming there would move the end of
/// the line that arc is tangent to).
fn goal_turn(env: &Environment, poly: &mut Vec<P2>, h: f64, r: f64, first: usize) -> Option<Arc> {
    let n = poly.len();
    let reach = n.min(1 + HEADING_REACH).min(n - first);
    let (k, (arc, g)) = (1..reach).find_map(|k| {
        let q = poly[n - 1 - k];
        turn_to(env, poly[n - 1], h + PI, q, r)
            .filter(|(_, g)| dist(*g, q) > env.tol)
            .map(|t| (k, t))
    })?;
    poly.splice(n - k.., [g]);
    Some(reversed(arc))
}

/// The arc of `a` driven backwards (from its end to its start).
fn reversed(a: Arc) -> Arc {
    Arc {
        start: a.start + a.sweep,
        sweep: -a.sweep,
        ..a
    }
}

/// The local detours of [`smooth`] on `poly`: while a corner fails, push it out or merge it with
/// its neighbours, else keep it sharp. `fewest`: take whichever of the two leaves fewer corners
/// failing (ties: the push); otherwise the push whenever it helps, the merge only when it does not.
fn detours(env: &Environment, mut poly: Vec<P2>, r: f64, fewest: bool, ends: Ends<'_>) -> Detoured {
    let n = poly.len();
    let mut sharp = vec![false; n];
    let (mut pushed, mut merged) = (0, 0);
    let mut done = None;
    for _ in 0..2 * n + 2 {
        if (ends.halted)() {
            break;
        }
        let (fs, failed) = fillets(env, &poly, r, &sharp, ends.halted);
        let Some(&i) = failed.first() else {
            done = Some((fs, failed));
            break;
        };
        let push = push_out(env, &poly, i, r, &sharp, failed.len(), ends);
        let join = if fewest || push.is_none() {
            merge(env, &poly, i, r, &sharp, failed.len(), ends)
        } else {
            None
        };
        match (push, join) {
            (Some((p, kp)), j) if j.as_ref().map_or(true, |j| kp <= j.2) => {
                poly = p;
                pushed += 1;
            }
            (_, Some((p, flags, _))) => {
                poly = p;
                sharp = flags;
                merged += 1;
            }
            _ => sharp[i] = true,
        }
    }
    let (fs, failed) = done.unwrap_or_else(|| fillets(env, &poly, r, &sharp, ends.halted));
    Detoured {
        poly,
        pushed,
        merged,
        fs,
        failed,
    }
}

/// What [`detours`] made: the polyline, its pushes and merges, and its final fillets and failing
/// corners.
struct Detoured {
    poly: Vec<P2>,
    pushed: usize,
    merged: usize,
    fs: Vec<Option<Fillet>>,
    failed: Vec<usize>,
}

/// The length of the lines and arcs that `fs` (the fillets of `poly`) make.
fn drawn_length(poly: &[P2], fs: &[Option<Fillet>]) -> f64 {
    let mut s = 0.0;
    for (i, w) in poly.windows(2).enumerate() {
        s += dist(w[0], w[1]);
        for f in [fs[i], fs[i + 1]].into_iter().flatten() {
            s -= f.take;
        }
    }
    for f in fs.iter().flatten() {
        s += f.arc.length();
    }
    s
}

/// Smooths `path` (start to goal) into lines and arcs of radius `r` (> 0) on `env`, with optional
/// start and goal headings (radians); see the module's documentation for what is done where a
/// fillet does not fit.
pub fn smooth(
    env: &Environment,
    path: &[P2],
    r: f64,
    start_heading: Option<f64>,
    goal_heading: Option<f64>,
) -> Smooth {
    solve(
        env,
        path,
        r,
        (start_heading, goal_heading),
        None,
        Some(THOROUGH),
        &|| false,
    )
}

/// [`smooth`] as the fitness mends its breaks (one piece either side, a few candidates, no cusp
/// search), its pieces then tested: what a plan's result gets once the time limit has passed
/// (the fitness costed this same smoothing, so its verdict is the GA's best so far).
pub fn smooth_quick(
    env: &Environment,
    path: &[P2],
    r: f64,
    headings: (Option<f64>, Option<f64>),
    reverse: Option<Reverse>,
) -> Smooth {
    solve(env, path, r, headings, reverse, Some(QUICK), &|| false)
}

/// [`smooth`], asking `halted` (a time limit, Ctrl-C) between its detours and every
/// [`HALT_EVERY`] corners: `None` once it says so.
pub fn smooth_until(
    env: &Environment,
    path: &[P2],
    r: f64,
    headings: (Option<f64>, Option<f64>),
    reverse: Option<Reverse>,
    halted: &dyn Fn() -> bool,
) -> Option<Smooth> {
    let s = solve(env, path, r, headings, reverse, Some(THOROUGH), halted);
    (!halted()).then_some(s)
}

/// What the fitness needs of [`smooth`]: the smoothed length and the corners and headings that
/// could not be met (the same pieces; the pieces are not tested again, `feasible` is not set).
pub fn drive_cost(
    env: &Environment,
    path: &[P2],
    r: f64,
    start_heading: Option<f64>,
    goal_heading: Option<f64>,
    reverse: Option<Reverse>,
) -> (f64, usize) {
    // A GA asks about the same paths again and again (elites, children equal to a parent):
    // remembered per thread, by the path's and the drive's bits.
    DRIVE_KEY.with(|k| {
        let mut k = k.borrow_mut();
        k.clear();
        k.push(r.to_bits());
        for h in [start_heading, goal_heading] {
            k.extend(h.map_or([0, 0], |h| [1, h.to_bits()]));
        }
        if let Some(rev) = reverse {
            k.extend([rev.penalty, rev.change, rev.min_length].map(f64::to_bits));
        }
        k.extend(path.iter().flat_map(|p| [p.x.to_bits(), p.y.to_bits()]));
        if let Some(v) = DRIVEN.with(|m| m.borrow_mut().get_by(env.id(), k.as_slice())) {
            return v;
        }
        let v = drive_cost_plain(env, path, r, start_heading, goal_heading, reverse);
        DRIVEN.with(|m| m.borrow_mut().put(env.id(), k.clone(), v));
        v
    })
}

/// The most drive costs a thread remembers (a few hundred bytes each).
const DRIVEN_MAX: usize = 1 << 12;

thread_local! {
    /// Drive costs met before (`drive_cost`), keyed by the radius, headings and path bits.
    static DRIVEN: RefCell<Remembered<Vec<u64>, (f64, usize)>> =
        RefCell::new(Remembered::new(DRIVEN_MAX));
    /// The key being asked about (reused: asking allocates nothing).
    static DRIVE_KEY: RefCell<Vec<u64>> = const { RefCell::new(Vec::new()) };
}

/// [`drive_cost`] computed afresh: the smoothing's length and its turns on the spot and missed
/// headings.
pub fn drive_cost_plain(
    env: &Environment,
    path: &[P2],
    r: f64,
    start_heading: Option<f64>,
    goal_heading: Option<f64>,
    reverse: Option<Reverse>,
) -> (f64, usize) {
    let s = solve(
        env,
        path,
        r,
        (start_heading, goal_heading),
        reverse,
        None,
        &|| false,
    );
    (
        s.cost(reverse.as_ref()),
        s.spot_turns.len() + s.heading_failed.count_ones() as usize + s.footprint_blocked,
    )
}

/// The start and goal headings' connections to `poly` (changed in place: the arcs' ends replace
/// the waypoints they pass over): the start's arc, the goal's, which failed (1 start, 2 goal) and
/// the poses they leave from. With both headings and no waypoint left between the two arcs to aim
/// at, the Dubins CSC connection.
fn heading_arcs<'h>(
    env: &Environment,
    poly: &mut Vec<P2>,
    r: f64,
    (start_heading, goal_heading): (Option<f64>, Option<f64>),
    halted: &'h dyn Fn() -> bool,
) -> (Option<Arc>, Option<Arc>, u8, Ends<'h>) {
    let (s0, t0) = (poly[0], poly[poly.len() - 1]);
    let mut head = start_heading.and_then(|h| start_turn(env, poly, h, r));
    let mut failed = u8::from(start_heading.is_some() && head.is_none());
    let tail = goal_heading.and_then(|h| {
        let c = goal_turn(env, poly, h, r, usize::from(head.is_some()));
        if c.is_some() {
            return c;
        }
        let (a1, a2) = csc(env, s0, start_heading.filter(|_| head.is_some())?, t0, h, r)?;
        head = Some(a1);
        *poly = vec![a1.end_point(), a2.start_point()];
        Some(a2)
    });
    failed |= 2 * u8::from(goal_heading.is_some() && tail.is_none());
    let ends = Ends {
        head: start_heading.filter(|_| head.is_some()).map(|h| (s0, h)),
        tail: goal_heading.filter(|_| tail.is_some()).map(|h| (t0, h)),
        halted,
    };
    (head, tail, failed, ends)
}

/// The heading arcs after the detours: where a push moved the corner an arc aims at, the arc
/// aimed at it again (as the push did; `None` if it no longer can).
fn reaimed(
    env: &Environment,
    poly: &[P2],
    r: f64,
    (head, tail): (Option<Arc>, Option<Arc>),
    ends: Ends<'_>,
) -> (Option<Arc>, Option<Arc>) {
    let n = poly.len();
    let head = match (head, ends.head) {
        (Some(arc), Some((p, h))) if arc.end_point() != poly[0] => {
            turn_to(env, p, h, poly[1], r).map(|(arc, _)| arc)
        }
        (arc, _) => arc,
    };
    let tail = match (tail, ends.tail) {
        (Some(arc), Some((p, h))) if arc.start_point() != poly[n - 1] => {
            turn_to(env, p, h + PI, poly[n - 2], r).map(|(arc, _)| reversed(arc))
        }
        (arc, _) => arc,
    };
    (head, tail)
}

/// [`smooth`]: for a result (`result`: how hard its breaks are mended), every piece tested at the
/// end; for the fitness (None), the quick mend and no test.
fn solve(
    env: &Environment,
    path: &[P2],
    r: f64,
    (start_heading, goal_heading): (Option<f64>, Option<f64>),
    reverse: Option<Reverse>,
    result: Option<Effort>,
    halted: &dyn Fn() -> bool,
) -> Smooth {
    let check = result.is_some();
    let mut poly = Vec::with_capacity(path.len());
    canonicalize(path, env.tol, &mut poly);
    let (head, tail, mut heading_failed, ends) =
        heading_arcs(env, &mut poly, r, (start_heading, goal_heading), halted);
    // Two policies for the local detours: pushes first; where that leaves a turn on the spot, also
    // the fewest-failing one, and the result with fewer turns on the spot is kept (ties: the
    // shorter, then the first).
    let Detoured {
        poly,
        pushed,
        merged,
        fs,
        failed,
    } = {
        let a = detours(env, poly.clone(), r, false, ends);
        if a.failed.is_empty() {
            a
        } else {
            let b = detours(env, poly, r, true, ends);
            let (la, lb) = (drawn_length(&a.poly, &a.fs), drawn_length(&b.poly, &b.fs));
            if b.failed.len() < a.failed.len() || (b.failed.len() == a.failed.len() && lb < la) {
                b
            } else {
                a
            }
        }
    };
    let n = poly.len();
    let (head, tail) = reaimed(env, &poly, r, (head, tail), ends);
    heading_failed |= u8::from(start_heading.is_some() && head.is_none())
        | (2 * u8::from(goal_heading.is_some() && tail.is_none()));
    let mut pieces = Vec::with_capacity(2 * n + 2);
    let line = |pieces: &mut Vec<Piece>, a: P2, b: P2| {
        if dist(a, b) > env.tol {
            pieces.push(Piece::Line { a, b });
        }
    };
    if let Some(arc) = head {
        pieces.push(Piece::Arc(arc));
    }
    let mut cur = poly[0];
    for (i, f) in fs.iter().enumerate() {
        if let Some(f) = f {
            line(&mut pieces, cur, f.arc.start_point());
            pieces.push(Piece::Arc(f.arc));
            cur = f.arc.end_point();
        } else if i > 0 && i + 1 < n {
            line(&mut pieces, cur, poly[i]);
            cur = poly[i];
        }
    }
    line(&mut pieces, cur, poly[n - 1]);
    if let Some(arc) = tail {
        pieces.push(Piece::Arc(arc));
    }
    let headings = (start_heading, goal_heading);
    // The paper's smoothing (the twin's) is forward with the disc; a footprint or reversing
    // (neither the paper's) lets every break left be mended by a connection: a failed corner,
    // a missed heading, a piece the footprint cannot drive.
    let (pieces, gears, spot_turns) = match (reverse, env.footprint.is_some()) {
        (None, false) => {
            let spot_turns = with_kinks(&pieces, &[], &poly, failed);
            let gears = vec![1; pieces.len()];
            (pieces, gears, spot_turns)
        }
        (rev, _) => {
            let geared = pieces.into_iter().map(|p| (p, 1)).collect();
            // The fitness (no result asked) looks near each break only.
            let effort = result.unwrap_or(QUICK);
            let geared = mend_breaks(env, geared, r, rev.as_ref(), headings, (effort, halted));
            let (pieces, gears): (Vec<Piece>, Vec<i8>) = geared.into_iter().unzip();
            heading_failed = ends_missed(&pieces, &gears, headings);
            let spot_turns = with_kinks(&pieces, &gears, &poly, Vec::new());
            (pieces, gears, spot_turns)
        }
    };
    let footprint_blocked = footprint_blocked(env, &pieces, &gears, headings);
    // The lines lie on free legs and the arcs were checked when placed (backward pieces too);
    // only a blocked input (or none of that asked for: the fitness's own call) needs the pieces
    // tested.
    let feasible = !check
        || (footprint_blocked == 0
            && pieces.iter().zip(&gears).all(|(p, &g)| match p {
                _ if g < 0 => env.piece_free(p, true),
                Piece::Line { a, b } => env.segment_free_seen(*a, *b),
                Piece::Arc(arc) => env.arc_free_seen(arc),
            }));
    Smooth {
        pieces,
        gears,
        path: poly,
        spot_turns,
        pushed,
        merged,
        feasible,
        heading_failed,
        footprint_blocked,
    }
}

/// The heading of the robot (radians) where piece k starts and ends: of travel, turned around
/// when it is driven backward (`gears[k] < 0`; no gears: all forward).
fn robot_end_headings(pieces: &[Piece], gears: &[i8], k: usize) -> (f64, f64) {
    robot_headings(&(pieces[k], gears.get(k).copied().unwrap_or(1)))
}

/// Which headings asked for the pieces miss at S (1) and T (2).
fn ends_missed(pieces: &[Piece], gears: &[i8], (sh, gh): (Option<f64>, Option<f64>)) -> u8 {
    let Some(n) = pieces.len().checked_sub(1) else {
        return 0;
    };
    let off = |h: Option<f64>, at: f64| h.is_some_and(|h| turn(h, at).abs() > G1_TOL);
    u8::from(off(sh, robot_end_headings(pieces, gears, 0).0))
        | (2 * u8::from(off(gh, robot_end_headings(pieces, gears, n).1)))
}

/// With a footprint, how many of the lines it cannot drive and of the turns on the spot it cannot
/// make (at joints whose heading jumps, at S and T where a heading given is not met); the arcs
/// were tested with it when placed. 0 without a footprint.
fn footprint_blocked(
    env: &Environment,
    pieces: &[Piece],
    gears: &[i8],
    (start_heading, goal_heading): (Option<f64>, Option<f64>),
) -> usize {
    let (Some(_), Some(n)) = (&env.footprint, pieces.len().checked_sub(1)) else {
        return 0;
    };
    let blocked_turn = |p: P2, h0: f64, h1: f64| {
        let dh = turn(h0, h1);
        dh.abs() > G1_TOL && !env.footprint_turn_free(p, h0, dh)
    };
    let heads = |k: usize| robot_end_headings(pieces, gears, k);
    let mut blocked = 0;
    for (p, &g) in pieces.iter().zip(gears) {
        // Backward pieces were tested with the footprint where they were placed.
        if let (Piece::Line { a, b }, 1) = (p, g) {
            blocked += usize::from(!env.footprint_line_free_seen(*a, *b));
        }
    }
    for (k, p) in pieces.iter().enumerate().skip(1) {
        blocked += usize::from(blocked_turn(p.start(), heads(k - 1).1, heads(k).0));
    }
    if let Some(h) = start_heading {
        blocked += usize::from(blocked_turn(pieces[0].start(), h, heads(0).0));
    }
    if let Some(h) = goal_heading {
        blocked += usize::from(blocked_turn(pieces[n].end(), heads(n).1, h));
    }
    blocked
}

/// `failed` (the corners kept sharp) with every other joint of the pieces where the heading
/// jumps by more than [`G1_TOL`]: the pieces are built tangent, so such a joint would be a turn
/// on the spot that nothing else reports (it is reported as one, at the nearest waypoint).
fn with_kinks(pieces: &[Piece], gears: &[i8], poly: &[P2], mut failed: Vec<usize>) -> Vec<usize> {
    for k in 1..pieces.len() {
        let jump = turn(
            robot_end_headings(pieces, gears, k - 1).1,
            robot_end_headings(pieces, gears, k).0,
        );
        if jump.abs() <= G1_TOL {
            continue;
        }
        let at = pieces[k - 1].end();
        let nearest = (0..poly.len())
            .min_by(|&i, &j| dist(poly[i], at).total_cmp(&dist(poly[j], at)))
            .unwrap_or(0);
        if !failed.contains(&nearest) {
            failed.push(nearest);
        }
    }
    failed.sort_unstable();
    failed
}

/// Points every `step` (units) along the pieces, with the heading of travel there (radians):
/// (x, y, heading) rows; each piece's ends included, so a turn on the spot shows as two rows at
/// one place with different headings.
pub fn sample(pieces: &[Piece], step: f64) -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for p in pieces {
        let m = ((p.length() / step).ceil() as usize).max(1);
        for k in 0..=m {
            let t = k as f64 / m as f64;
            match p {
                Piece::Line { a, b } => {
                    let h = heading(*a, *b);
                    out.push([a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), h]);
                }
                Piece::Arc(arc) => {
                    let ang = arc.start + t * arc.sweep;
                    let q = arc.at(ang);
                    out.push([q.x, q.y, arc.heading_at(ang)]);
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests;
