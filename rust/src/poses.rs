//! Time-stamped poses (t, x, y, heading) along a planned motion, as a robot stack reads them: a
//! polyline driven leg by leg with turns on the spot, lines and arcs, or a schedule with waits.
//! Rows are made without repeats (a piece's end is the next one's start), so no pass removes
//! them; an arc's points come from one rotation per step, its ends from the closed form.
//!
//! No twin: a feature beyond the paper's planner, judged in `tests/test_robot_io.py` by closed
//! forms and shapely (every row on the path, gaps, times, headings against positions).

use std::f64::consts::{PI, TAU};

use crate::arc::Arc;
use crate::geometry::{dist, P2};
use crate::smoothing::Piece;

/// One pose: seconds, x, y (units), heading (radians in (-π, π]).
pub type Pose = [f64; 4];

/// The most poses one call makes: a finer step is refused rather than filling the memory.
pub const MAX_POSES: usize = 50_000_000;

/// A piece at most this long (relative to the coordinates' scale) adds no pose.
pub const SHORTEST_REL: f64 = 1e-12;

/// Two headings this close are one: no turn on the spot between them.
pub const SAME_HEADING: f64 = 1e-9;

/// Why poses were not made.
#[derive(Clone, Debug, PartialEq)]
pub enum PosesError {
    /// A parameter out of its range (named, with its value).
    Invalid(String),
    /// The step would make more than `MAX_POSES` rows (how many it would make).
    TooMany(f64),
}

/// How a motion is sampled and timed.
#[derive(Clone, Copy, Debug)]
pub struct Sampling {
    /// Longest gap between rows along a piece (units); None: the pieces' ends only.
    pub step: Option<f64>,
    /// Units per second along every piece.
    pub speed: f64,
    /// Radians per second of a turn on the spot (infinite: at once).
    pub turn_rate: f64,
    /// The start's time, seconds.
    pub t0: f64,
}

impl Sampling {
    fn check(&self) -> Result<(), PosesError> {
        let bad = |name: &str, v: f64, unit: &str| {
            Err(PosesError::Invalid(format!(
                "{name}: must be > 0 ({unit}), got {v}"
            )))
        };
        if let Some(s) = self.step {
            if !(s.is_finite() && s > 0.0) {
                return bad("step", s, "units");
            }
        }
        if !(self.speed.is_finite() && self.speed > 0.0) {
            return bad("speed", self.speed, "units per second");
        }
        if self.turn_rate.is_nan() || self.turn_rate <= 0.0 {
            return bad("turn_rate", self.turn_rate, "radians per second");
        }
        if !self.t0.is_finite() {
            return Err(PosesError::Invalid(format!(
                "t0: must be finite, got {}",
                self.t0
            )));
        }
        Ok(())
    }

    /// Subdivisions of a piece `length` long: at least one, each at most `step`.
    fn count(&self, length: f64) -> f64 {
        match self.step {
            Some(s) => (length / s).ceil().max(1.0),
            None => 1.0,
        }
    }
}

/// An angle in (-π, π].
pub fn wrap(mut h: f64) -> f64 {
    if !h.is_finite() {
        return h;
    }
    if h.abs() > 4.0 * PI {
        h %= TAU;
    }
    while h > PI {
        h -= TAU;
    }
    while h <= -PI {
        h += TAU;
    }
    h
}

/// The robot's heading where piece k starts and ends: of travel, turned around when it is
/// driven backward (`gears[k] < 0`; missing gears: forward).
fn headings(pieces: &[&Piece], gears: &[i8], k: usize) -> (f64, f64) {
    let (a, b) = pieces[k].headings();
    let back = if gears.get(k).is_some_and(|&g| g < 0) {
        PI
    } else {
        0.0
    };
    (a + back, b + back)
}

/// Rows `j = 0..m` (and `m` itself when `with_end`) of an arc from time `t`, `dt` per row.
fn arc_rows(arc: &Arc, back: f64, m: f64, with_end: bool, t: f64, dt: f64, out: &mut Vec<Pose>) {
    let n = m as usize;
    let d = arc.sweep / m;
    let (ds, dc) = d.sin_cos();
    let (mut s, mut c) = arc.start.sin_cos();
    let h0 = arc.heading_at(arc.start) + back;
    for j in 0..n {
        let jf = j as f64;
        out.push([
            t + jf * dt,
            arc.center.x + arc.radius * c,
            arc.center.y + arc.radius * s,
            wrap(h0 + jf * d),
        ]);
        // One rotation by the step's angle: the error grows by about 1e-16 a row.
        (s, c) = (s * dc + c * ds, c * dc - s * ds);
    }
    if with_end {
        let e = arc.end_point();
        out.push([t + m * dt, e.x, e.y, wrap(h0 + arc.sweep)]);
    }
}

fn line_rows(
    (a, b): (P2, P2),
    back: f64,
    m: f64,
    with_end: bool,
    t: f64,
    dt: f64,
    out: &mut Vec<Pose>,
) {
    let h = wrap((b.y - a.y).atan2(b.x - a.x) + back); // atan2 gives -π for (-1, -0.0)
    let n = m as usize;
    for j in 0..n {
        let f = j as f64 / m;
        out.push([
            t + j as f64 * dt,
            a.x + f * (b.x - a.x),
            a.y + f * (b.y - a.y),
            h,
        ]);
    }
    if with_end {
        out.push([t + m * dt, b.x, b.y, h]);
    }
}

fn reserve(total: f64, out: &mut Vec<Pose>) -> Result<(), PosesError> {
    if total > MAX_POSES as f64 {
        return Err(PosesError::TooMany(total));
    }
    out.reserve(total as usize);
    Ok(())
}

/// Poses along lines and arcs driven at `s.speed`, turning on the spot at `s.turn_rate` where
/// the heading jumps between two pieces (two rows at one place). `gears[k] < 0`: piece k is
/// driven backward, the robot facing against its direction (none given: all forward). Pieces of
/// no length add none; the last row is the end of the last piece.
pub fn of_pieces(pieces: &[Piece], gears: &[i8], s: &Sampling) -> Result<Vec<Pose>, PosesError> {
    s.check()?;
    // A piece shorter than rounding (an arc of sweep 1e-16 where a heading is met already) would
    // only repeat a position: it is left out.
    let scale = pieces.iter().fold(1.0_f64, |m, p| {
        let e = match p {
            Piece::Line { a, b } => a.x.abs().max(a.y.abs()).max(b.x.abs()).max(b.y.abs()),
            Piece::Arc(arc) => arc.center.x.abs().max(arc.center.y.abs()) + arc.radius,
        };
        m.max(e)
    });
    let keep: Vec<usize> = (0..pieces.len())
        .filter(|&k| pieces[k].length() > SHORTEST_REL * scale)
        .collect();
    let live: Vec<&Piece> = keep.iter().map(|&k| &pieces[k]).collect();
    let live_gears: Vec<i8> = keep
        .iter()
        .map(|&k| gears.get(k).copied().unwrap_or(1))
        .collect();
    let mut out = Vec::new();
    let total: f64 = live.iter().map(|p| s.count(p.length()) + 1.0).sum();
    reserve(total, &mut out)?;
    let mut t = s.t0;
    for (k, p) in live.iter().enumerate() {
        let turn = if k + 1 < live.len() {
            wrap(headings(&live, &live_gears, k + 1).0 - headings(&live, &live_gears, k).1).abs()
        } else {
            0.0
        };
        // The end is the next piece's start: a row of its own only before a turn and at the goal.
        let with_end = k + 1 == live.len() || turn > SAME_HEADING;
        let length = p.length();
        let m = s.count(length);
        let dt = length / s.speed / m;
        let back = if live_gears[k] < 0 { PI } else { 0.0 };
        match p {
            Piece::Line { a, b } => line_rows((*a, *b), back, m, with_end, t, dt, &mut out),
            Piece::Arc(arc) => arc_rows(arc, back, m, with_end, t, dt, &mut out),
        }
        t += length / s.speed;
        if turn > SAME_HEADING && s.turn_rate.is_finite() {
            t += turn / s.turn_rate;
        }
    }
    Ok(out)
}

/// Poses along a polyline driven leg by leg (see [`of_pieces`]); one row at its start when it
/// does not move.
pub fn of_polyline(path: &[P2], s: &Sampling) -> Result<Vec<Pose>, PosesError> {
    let pieces: Vec<Piece> = path
        .windows(2)
        .map(|w| Piece::Line { a: w[0], b: w[1] })
        .collect();
    let out = of_pieces(&pieces, &[], s)?;
    if out.is_empty() {
        return match path.first() {
            Some(p) => Ok(vec![[s.t0, p.x, p.y, 0.0]]),
            None => Err(PosesError::Invalid("path: no point".into())),
        };
    }
    Ok(out)
}

/// Poses along a schedule: leg k driven from `depart[k]` to `arrive[k + 1]` (seconds); a wait
/// shows as the arrival's row and the departure's row at one place, a turn as two headings.
pub fn of_schedule(
    path: &[P2],
    arrive: &[f64],
    depart: &[f64],
    step: Option<f64>,
) -> Result<Vec<Pose>, PosesError> {
    let n = path.len();
    if n == 0 || arrive.len() != n || depart.len() != n {
        return Err(PosesError::Invalid(format!(
            "schedule: {n} points, {} arrivals and {} departures (one of each per point)",
            arrive.len(),
            depart.len()
        )));
    }
    let finite = arrive.iter().chain(depart).all(|t| t.is_finite());
    let ordered =
        (0..n).all(|k| depart[k] >= arrive[k]) && (0..n - 1).all(|k| arrive[k + 1] >= depart[k]);
    if !finite || !ordered {
        return Err(PosesError::Invalid(
            "schedule: times must be finite, each departure at or after its arrival and the next arrival at or after it".into(),
        ));
    }
    let s = Sampling {
        step,
        speed: 1.0,
        turn_rate: f64::INFINITY,
        t0: 0.0,
    };
    s.check()?;
    let legs: Vec<usize> = (0..n - 1).filter(|&k| path[k] != path[k + 1]).collect();
    let Some(&first) = legs.first() else {
        return Ok(vec![[arrive[0], path[0].x, path[0].y, 0.0]]);
    };
    let mut out = Vec::new();
    let total: f64 = legs
        .iter()
        .map(|&k| s.count(dist(path[k], path[k + 1])) + 1.0)
        .sum();
    reserve(total + 1.0, &mut out)?;
    let (a0, b0) = (path[first], path[first + 1]);
    if depart[first] > arrive[0] {
        out.push([
            arrive[0],
            a0.x,
            a0.y,
            wrap((b0.y - a0.y).atan2(b0.x - a0.x)),
        ]); // waits at the start
    }
    for (i, &k) in legs.iter().enumerate() {
        let (a, b) = (path[k], path[k + 1]);
        let (t_from, t_to) = (depart[k], arrive[k + 1]);
        let next = legs.get(i + 1).copied();
        let with_end = match next {
            None => true,
            Some(j) => {
                let piece = |k: usize| Piece::Line {
                    a: path[k],
                    b: path[k + 1],
                };
                depart[j] > t_to
                    || wrap(piece(j).headings().0 - piece(k).headings().0).abs() > SAME_HEADING
            }
        };
        let m = s.count(dist(a, b));
        line_rows(
            (a, b),
            0.0,
            m,
            with_end,
            t_from,
            (t_to - t_from) / m,
            &mut out,
        );
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sampling(step: Option<f64>) -> Sampling {
        Sampling {
            step,
            speed: 2.0,
            turn_rate: 1.0,
            t0: 0.0,
        }
    }

    #[test]
    fn arc_rows_by_rotation_match_the_closed_form() {
        let arc = Arc {
            center: P2::new(1.0, -2.0),
            radius: 3.0,
            start: 0.3,
            sweep: -2.9,
        };
        let rows = of_pieces(&[Piece::Arc(arc)], &[], &sampling(Some(1e-3))).unwrap();
        for (j, r) in rows.iter().enumerate() {
            let a = arc.start + arc.sweep * j as f64 / (rows.len() - 1) as f64;
            let p = arc.at(a);
            assert!(
                (r[1] - p.x).abs() < 1e-12 && (r[2] - p.y).abs() < 1e-12,
                "row {j}"
            );
            assert!(wrap(r[3] - arc.heading_at(a)).abs() < 1e-12);
        }
        assert_eq!(rows.last().unwrap()[1], arc.end_point().x);
    }

    #[test]
    fn a_polyline_turns_on_the_spot_and_ends_at_the_goal() {
        let path = [P2::new(0.0, 0.0), P2::new(1.0, 0.0), P2::new(1.0, 1.0)];
        let rows = of_polyline(&path, &sampling(None)).unwrap();
        // start, the corner twice (two headings), the goal
        assert_eq!(rows.len(), 4);
        assert_eq!(rows[1][1..3], rows[2][1..3]);
        let turn = (rows[2][0] - rows[1][0]) * 1.0;
        assert!((turn - PI / 2.0).abs() < 1e-12);
        assert!((rows[3][0] - (1.0 + PI / 2.0)).abs() < 1e-12);
        assert_eq!(rows[3][1..3], [1.0, 1.0]);
    }

    #[test]
    fn a_schedule_shows_its_waits_and_refuses_bad_times() {
        let path = [P2::new(0.0, 0.0), P2::new(1.0, 0.0), P2::new(2.0, 0.0)];
        let rows = of_schedule(&path, &[0.0, 1.0, 4.0], &[0.5, 3.0, 4.0], None).unwrap();
        let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
        assert_eq!(times, vec![0.0, 0.5, 1.0, 3.0, 4.0]);
        assert!(of_schedule(&path, &[0.0, 1.0, 0.5], &[0.0, 1.0, 0.5], None).is_err());
    }

    #[test]
    fn too_fine_a_step_is_refused() {
        let path = [P2::new(0.0, 0.0), P2::new(1e6, 0.0)];
        assert!(matches!(
            of_polyline(&path, &sampling(Some(1e-6))),
            Err(PosesError::TooMany(_))
        ));
    }
}
