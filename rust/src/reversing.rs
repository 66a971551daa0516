//! Reversing for a car: where a drivable path would turn on the spot (a joint whose heading
//! jumps) or miss the heading asked at the start or the goal, the cheapest free Reeds–Shepp
//! connection between a pose before the break and one after it takes the place of what lies
//! between, backward pieces and gear changes included.
//!
//! No twin: reversing is not the paper's planner; tests/test_reversing.py judges the paths it
//! gives (sampled poses: positions, headings, curvature, the direction of motion, clearance).
//!
//! Candidates: poses on the pieces either side of the break (the break itself, each piece's far
//! end, and along a forward line R, 2R and 4R from its near end), at S and T the end pose and
//! staging poses straight ahead of and behind it; every Reeds–Shepp word between each pair
//! (`steering::reeds_shepp_all`). They are tried cheapest first, by the cost the path then has
//! (backward length × the penalty, plus each gear change's cost, less the path cut away), and the
//! first whose pieces are all free (the exact disc and footprint tests) is kept. With a
//! footprint, a piece it cannot drive is a break too; without reversing, only forward words.
//!
//! The result's smoothing then moves each cusp ([`refine_cusps`]): the anchors lie on a grid of
//! poses, while a car's best manoeuvre may have its cusp anywhere.

use std::f64::consts::{FRAC_PI_2, PI};

use crate::arc::{turn, Arc, Piece};
use crate::config::Reverse;
use crate::environment::Environment;
use crate::geometry::{dist, P2};
use crate::steering::{reeds_shepp_all, Pose, SteerPath, Turn};

/// Headings closer than this (radians) are one: no break between them.
pub const SAME_HEADING: f64 = 1e-9;
/// How far back and ahead along a line a connection may start or end, in turning radii.
const REACH: [f64; 3] = [1.0, 2.0, 4.0];

/// A piece driven forward (+1) or backward (-1).
pub type Geared = (Piece, i8);

/// The robot's heading (radians) where a geared piece starts and ends: the heading of travel,
/// turned around when backward.
pub fn robot_headings(&(p, g): &Geared) -> (f64, f64) {
    let (a, b) = p.headings();
    if g < 0 {
        (a + PI, b + PI)
    } else {
        (a, b)
    }
}

/// The cost of a path given as (length, gear) runs: its length, each backward unit counted
/// `penalty` times, and each gear change `change` units.
pub fn runs_cost(runs: impl Iterator<Item = (f64, i8)>, rev: &Reverse) -> f64 {
    let (mut c, mut last) = (0.0, None);
    for (len, g) in runs {
        c += len * if g < 0 { rev.penalty } else { 1.0 };
        if last.is_some_and(|l| l != g) {
            c += rev.change;
        }
        last = Some(g);
    }
    c
}

/// The (length, gear) runs of a connection: the start's staging line, the path's segments of
/// nonzero length, the end's staging line (no trigonometry: a candidate is costed before its
/// pieces are built).
fn connection_runs(
    path: &SteerPath,
    (s, e): (Option<Geared>, Option<Geared>),
) -> impl Iterator<Item = (f64, i8)> + '_ {
    let stage = |x: Option<Geared>| x.map(|(p, g)| (p.length(), g));
    stage(s)
        .into_iter()
        .chain(
            path.segments()
                .iter()
                .filter(|seg| seg.length != 0.0)
                .map(|seg| {
                    (
                        seg.length.abs() * path.radius,
                        if seg.length < 0.0 { -1 } else { 1 },
                    )
                }),
        )
        .chain(stage(e))
}

/// Segments shorter than this (radii) make a connection a candidate no more: a line's heading
/// is told from its ends, and those of a line this short are too near to tell it to 1e-9.
const SHORTEST_SEGMENT: f64 = 1e-6;

/// Whether a Reeds–Shepp path has a segment of nonzero length under [`SHORTEST_SEGMENT`] (the
/// same manoeuvre without it is another word's).
fn has_sliver(path: &SteerPath) -> bool {
    path.segments()
        .iter()
        .any(|s| s.length != 0.0 && s.length.abs() < SHORTEST_SEGMENT)
}

/// The pieces of a Reeds–Shepp path from pose `a` (a world path: lengths in radii × radius).
pub fn steer_pieces(path: &SteerPath, a: Pose, out: &mut Vec<Geared>) {
    let r = path.radius;
    let mut p = a;
    for seg in path.segments() {
        if seg.length == 0.0 {
            continue;
        }
        let gear = if seg.length < 0.0 { -1 } else { 1 };
        let (s, c) = p.theta.sin_cos();
        let here = P2::new(p.x, p.y);
        let piece = match seg.turn {
            Turn::Straight => Piece::Line {
                a: here,
                b: P2::new(p.x + r * seg.length * c, p.y + r * seg.length * s),
            },
            Turn::Left => Piece::Arc(Arc {
                center: P2::new(p.x - r * s, p.y + r * c),
                radius: r,
                start: p.theta - FRAC_PI_2,
                sweep: seg.length,
            }),
            Turn::Right => Piece::Arc(Arc {
                center: P2::new(p.x + r * s, p.y - r * c),
                radius: r,
                start: p.theta + FRAC_PI_2,
                sweep: -seg.length,
            }),
        };
        out.push((piece, gear));
        let end = piece.end();
        p = Pose {
            x: end.x,
            y: end.y,
            theta: p.theta
                + match seg.turn {
                    Turn::Straight => 0.0,
                    Turn::Left => seg.length,
                    Turn::Right => -seg.length,
                },
        };
    }
}

/// True when every backward run of the pieces is at least `min_length` long.
#[cfg(test)]
fn long_enough(pieces: &[Geared], min_length: f64) -> bool {
    runs_long_enough(pieces.iter().map(|(p, g)| (p.length(), *g)), min_length)
}

/// [`long_enough`] of (length, gear) runs.
fn runs_long_enough(runs: impl Iterator<Item = (f64, i8)>, min_length: f64) -> bool {
    let mut run = 0.0;
    for (len, g) in runs {
        if g < 0 {
            run += len;
        } else {
            if run > 0.0 && run < min_length {
                return false;
            }
            run = 0.0;
        }
    }
    run == 0.0 || run >= min_length
}

/// A pose a connection may start from (or end at): on piece `piece` at `at` units from its
/// start, and the cost of the path it cuts away between there and the break.
#[derive(Clone, Copy, Debug)]
struct Anchor {
    pose: Pose,
    piece: usize,
    at: f64,
    cut: f64,
    /// A straight piece between the anchor and the path's end pose (S or T), when the anchor is
    /// a staging pose ahead of or behind it.
    stage: Option<Geared>,
}

/// Candidates tried between two asks of the halting check.
const HALT_EVERY: usize = 64;

/// How hard a mend tries: the pieces a connection may reach back (or ahead) over from a break,
/// and the candidates tested per break, cheapest first.
#[derive(Clone, Copy, Debug)]
pub struct Effort {
    pub pieces: usize,
    pub tries: usize,
    /// Whether each cusp left is then moved by a local search (see [`refine_cusps`]).
    pub refine: bool,
}

/// The result's smoothing: three pieces either side, 512 candidates.
pub const THOROUGH: Effort = Effort {
    pieces: 3,
    tries: 512,
    refine: true,
};
/// The fitness's: the pieces either side of the break, 8 candidates (most breaks of a GA's
/// early paths cannot be mended, and every evaluation would pay for the search).
pub const QUICK: Effort = Effort {
    pieces: 1,
    tries: 8,
    refine: false,
};

/// The pose on piece `k` at `at` units from its start (heading: the robot's).
fn pose_on(pieces: &[Geared], k: usize, at: f64) -> Pose {
    let (p, g) = pieces[k];
    let len = p.length();
    let f = if len > 0.0 {
        (at / len).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let back = if g < 0 { PI } else { 0.0 };
    let (q, h) = match p {
        Piece::Line { a, b } => (
            P2::new(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)),
            p.headings().0,
        ),
        Piece::Arc(arc) => {
            let ang = arc.start + f * arc.sweep;
            (arc.at(ang), arc.heading_at(ang))
        }
    };
    Pose {
        x: q.x,
        y: q.y,
        theta: h + back,
    }
}

/// Anchors before the break at joint `k` (`back`: on pieces k-1, k-2, ...) or after it (on
/// pieces k, k+1, ...): the joint itself, each piece's far end, and along a forward line R, 2R
/// and 4R from its near end; at most `reach` pieces away.
fn anchors(
    pieces: &[Geared],
    k: usize,
    r: f64,
    (rev, reach): (&Reverse, usize),
    back: bool,
    out: &mut Vec<Anchor>,
) {
    out.clear();
    let mut cut = 0.0;
    for step in 0..reach {
        let i = if back {
            match k.checked_sub(step + 1) {
                Some(i) => i,
                None => break,
            }
        } else if k + step < pieces.len() {
            k + step
        } else {
            break;
        };
        let (p, g) = pieces[i];
        let len = p.length();
        let near = if back { len } else { 0.0 };
        if step == 0 {
            out.push(Anchor {
                pose: pose_on(pieces, i, near),
                piece: i,
                at: near,
                cut,
                stage: None,
            });
        }
        let per = if g < 0 { rev.penalty } else { 1.0 };
        if let (Piece::Line { .. }, 1) = (p, g) {
            for d in REACH.iter().map(|m| m * r).filter(|&d| d < len) {
                let at = if back { len - d } else { d };
                out.push(Anchor {
                    pose: pose_on(pieces, i, at),
                    piece: i,
                    at,
                    cut: cut + d * per,
                    stage: None,
                });
            }
        }
        cut += len * per;
        let far = if back { 0.0 } else { len };
        out.push(Anchor {
            pose: pose_on(pieces, i, far),
            piece: i,
            at: far,
            cut,
            stage: None,
        });
    }
}

/// The end pose `end` (S when `start`, else T) and staging poses straight ahead of and behind it
/// by R, 2R and 4R: a car backs into a bay (or out of it) along a straight line. Each staging
/// anchor carries that line, driven toward T (its cost is the connection's: it cuts nothing).
fn end_anchors(end: Pose, piece: usize, at: f64, r: f64, start: bool) -> Vec<Anchor> {
    let mut out = vec![Anchor {
        pose: end,
        piece,
        at,
        cut: 0.0,
        stage: None,
    }];
    let (s, c) = end.theta.sin_cos();
    let e = P2::new(end.x, end.y);
    for d in REACH.iter().map(|m| m * r) {
        for side in [1.0, -1.0] {
            let q = P2::new(end.x + side * d * c, end.y + side * d * s);
            // Toward T: from S out to q, or from q in to T; backward where it runs against the
            // heading.
            let (a, b) = if start { (e, q) } else { (q, e) };
            let along = (b.x - a.x) * c + (b.y - a.y) * s;
            let gear = if along < 0.0 { -1 } else { 1 };
            out.push(Anchor {
                pose: Pose {
                    x: q.x,
                    y: q.y,
                    theta: end.theta,
                },
                piece,
                at,
                cut: 0.0,
                stage: Some((Piece::Line { a, b }, gear)),
            });
        }
    }
    out
}

/// One break mended: the cheapest free connection from one of `starts` to one of `ends`, with
/// the two anchors it joins.
fn mend(
    env: &Environment,
    r: f64,
    (rev, forward_only): (&Reverse, bool),
    (starts, ends): (&[Anchor], &[Anchor]),
    (tries, halted): (usize, &dyn Fn() -> bool),
) -> Option<(Vec<Geared>, Anchor, Anchor)> {
    let mut tried: Vec<(f64, usize, usize, SteerPath)> = Vec::new();
    let mut all = Vec::new();
    let mut pieces = Vec::new();
    for (i, s) in starts.iter().enumerate() {
        for (j, e) in ends.iter().enumerate() {
            reeds_shepp_all(s.pose, e.pose, r, &mut all);
            for path in &all {
                let runs = || connection_runs(path, (s.stage, e.stage));
                let backward = runs().any(|(_, g)| g < 0);
                if (forward_only && backward)
                    || !runs_long_enough(runs(), rev.min_length)
                    || has_sliver(path)
                {
                    continue;
                }
                tried.push((runs_cost(runs(), rev) - s.cut - e.cut, i, j, *path));
            }
        }
    }
    tried.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (n, (_, i, j, path)) in tried.into_iter().take(tries).enumerate() {
        if n % HALT_EVERY == HALT_EVERY - 1 && halted() {
            return None;
        }
        pieces.clear();
        pieces.extend(starts[i].stage);
        steer_pieces(&path, starts[i].pose, &mut pieces);
        // The connection must end where it was aimed (rounding aside), and be free.
        if misses(env, &pieces, ends[j].pose) {
            continue;
        }
        pieces.extend(ends[j].stage);
        if pieces.iter().all(|(p, g)| env.piece_free(p, *g < 0)) {
            return Some((pieces, starts[i], ends[j]));
        }
    }
    None
}

/// Whether a connection's last piece ends off the pose it was aimed at (by more than rounding,
/// or not at a number).
fn misses(env: &Environment, conn: &[Geared], aim: Pose) -> bool {
    conn.last().is_some_and(|q| {
        let off = dist(q.0.end(), P2::new(aim.x, aim.y));
        off.is_nan() || off > 1e3 * env.tol
    })
}

/// Piece k cut to its part from `from` to `to` units along it (a line or an arc); None when
/// nothing of it is left.
fn part(piece: Geared, from: f64, to: f64) -> Option<Geared> {
    let (p, g) = piece;
    let len = p.length();
    // (Also where the bounds are infinite: an anchor at the goal.)
    let left = to.min(len) - from;
    if left.is_nan() || left <= 1e-12 * (1.0 + len) {
        return None;
    }
    if from <= 0.0 && to >= len {
        return Some(piece);
    }
    let (f0, f1) = (from.max(0.0) / len, to.min(len) / len);
    Some(match p {
        Piece::Line { a, b } => (
            Piece::Line {
                a: P2::new(a.x + f0 * (b.x - a.x), a.y + f0 * (b.y - a.y)),
                b: P2::new(a.x + f1 * (b.x - a.x), a.y + f1 * (b.y - a.y)),
            },
            g,
        ),
        Piece::Arc(arc) => (
            Piece::Arc(Arc {
                start: arc.start + f0 * arc.sweep,
                sweep: (f1 - f0) * arc.sweep,
                ..arc
            }),
            g,
        ),
    })
}

/// The pieces with the path between anchors `a` and `b` replaced by `conn`.
fn spliced(pieces: &[Geared], a: &Anchor, b: &Anchor, conn: Vec<Geared>) -> Vec<Geared> {
    let mut out: Vec<Geared> = pieces[..a.piece].to_vec();
    out.extend(part(pieces[a.piece], 0.0, a.at));
    out.extend(conn);
    out.extend(part(pieces[b.piece], b.at, f64::INFINITY));
    out.extend_from_slice(&pieces[b.piece + 1..]);
    out
}

/// What a forward-only mend costs: the length alone.
const FORWARD: Reverse = Reverse {
    penalty: 1.0,
    change: 0.0,
    min_length: 0.0,
};

/// The pieces with their breaks mended where a free connection exists (see the module): at
/// every joint whose robot heading jumps, at S and T where `headings` asks for one the path does
/// not have, and (with a footprint) around every piece the footprint cannot drive. `rev`: how
/// reversing costs; None: forward connections only. `effort`: how far and how many candidates.
/// Breaks no connection mends stay, and so do
/// those left once `halted` says so (the caller then gives up the smoothing).
pub fn mend_breaks(
    env: &Environment,
    mut pieces: Vec<Geared>,
    r: f64,
    rev: Option<&Reverse>,
    (start_heading, goal_heading): (Option<f64>, Option<f64>),
    (effort, halted): (Effort, &dyn Fn() -> bool),
) -> Vec<Geared> {
    let tries = effort.tries;
    let cost = (rev.unwrap_or(&FORWARD), rev.is_none());
    let (mut starts, mut ends) = (Vec::new(), Vec::new());
    let pose = |p: P2, theta: f64| Pose {
        x: p.x,
        y: p.y,
        theta,
    };
    let off = |asked: Option<f64>, h: f64| asked.is_some_and(|a| turn(a, h).abs() > SAME_HEADING);
    let footprint = env.footprint.is_some();
    // Joint k is where piece k starts: 0 is S, pieces.len() is T.
    let mut k = 0;
    while k <= pieces.len() && !pieces.is_empty() && !halted() {
        let n = pieces.len();
        let kinked = match k {
            0 => off(start_heading, robot_headings(&pieces[0]).0),
            _ if k == n => off(goal_heading, robot_headings(&pieces[n - 1]).1),
            _ => off(
                Some(robot_headings(&pieces[k - 1]).1),
                robot_headings(&pieces[k]).0,
            ),
        };
        // A piece the footprint cannot drive: the connection spans it (from before it to after).
        let blocked = k < n && footprint && !env.piece_free(&pieces[k].0, pieces[k].1 < 0);
        if !(kinked || blocked) {
            k += 1;
            continue;
        }
        let after = k + usize::from(blocked);
        if k == 0 {
            let s = pieces[0];
            let h = start_heading.unwrap_or(robot_headings(&s).0);
            starts = end_anchors(pose(s.0.start(), h), 0, 0.0, r, true);
        } else {
            anchors(&pieces, k, r, (cost.0, effort.pieces), true, &mut starts);
        }
        if after >= n {
            let t = pieces[n - 1];
            let h = goal_heading.unwrap_or(robot_headings(&t).1);
            ends = end_anchors(pose(t.0.end(), h), n - 1, f64::INFINITY, r, false);
        } else {
            anchors(&pieces, after, r, (cost.0, effort.pieces), false, &mut ends);
        }
        match mend(env, r, cost, (&starts, &ends), (tries, halted)) {
            Some((conn, a, b)) => {
                // Go on after the connection: what follows it is the old path, already seen.
                let kept = a.piece + usize::from(part(pieces[a.piece], 0.0, a.at).is_some());
                k = kept + conn.len();
                pieces = spliced(&pieces, &a, &b, conn);
            }
            None => k += 1,
        }
    }
    if effort.refine && !halted() {
        pieces = refine_cusps(env, pieces, r, cost, (start_heading, goal_heading), halted);
    }
    pieces
}

/// Candidates tried per connection of a moved cusp, cheapest first.
const VIA_TRIES: usize = 16;
/// The cusp search's first steps (in turning radii, and radians) and its last position step.
const VIA_STEP: f64 = 0.5;
const VIA_LAST: f64 = 1e-4;
/// Cusps moved at most this many times per path (each move lowers its cost).
const VIA_ROUNDS: usize = 8;
/// The pieces either side of a cusp its connections may replace.
const VIA_WINDOWS: [usize; 3] = [1, 2, 3];
/// Where the cusp searches start: at the cusp and this far ahead of it (radii, negative: behind).
const VIA_SHIFTS: [f64; 5] = [0.0, 0.5, -0.5, 1.0, -1.0];

/// The pose at joint `j` (where piece j starts; `pieces.len()`: where the last ends), with the
/// heading asked at S or T where one is.
fn joint_pose(pieces: &[Geared], j: usize, (sh, gh): (Option<f64>, Option<f64>)) -> Pose {
    let n = pieces.len();
    let (mut p, asked) = if j < n {
        (pose_on(pieces, j, 0.0), if j == 0 { sh } else { None })
    } else {
        (pose_on(pieces, n - 1, f64::INFINITY), gh)
    };
    if let Some(h) = asked {
        p.theta = h;
    }
    p
}

/// Scratch of [`cheapest_free`]: the words between two poses, and those costed.
type Words = (Vec<SteerPath>, Vec<(f64, usize)>);

/// The cheapest free Reeds–Shepp connection from `a` to `b` (of the `VIA_TRIES` cheapest, under
/// the reversing cost) costing less than `under`, appended to `out`; its cost, or None.
fn cheapest_free(
    env: &Environment,
    (a, b, r): (Pose, Pose, f64),
    (rev, forward_only): (&Reverse, bool),
    under: f64,
    ((all, costed), out): (&mut Words, &mut Vec<Geared>),
) -> Option<f64> {
    reeds_shepp_all(a, b, r, all);
    costed.clear();
    for (i, path) in all.iter().enumerate() {
        let runs = || connection_runs(path, (None, None));
        let backward = runs().any(|(_, g)| g < 0);
        let c = runs_cost(runs(), rev);
        if c < under && !(forward_only && backward) && !has_sliver(path) {
            costed.push((c, i));
        }
    }
    costed.sort_by(|x, y| x.0.total_cmp(&y.0));
    let keep = out.len();
    for &(c, i) in costed.iter().take(VIA_TRIES) {
        out.truncate(keep);
        steer_pieces(&all[i], a, out);
        let conn = &out[keep..];
        if !conn.is_empty()
            && !misses(env, conn, b)
            && conn.iter().all(|(p, g)| env.piece_free(p, *g < 0))
        {
            return Some(c);
        }
    }
    out.truncate(keep);
    None
}

/// The whole path's cost and whether its backward runs are long enough.
fn path_cost(pieces: &[Geared], rev: &Reverse) -> Option<f64> {
    let runs = || pieces.iter().map(|(p, g)| (p.length(), *g));
    runs_long_enough(runs(), rev.min_length).then(|| runs_cost(runs(), rev))
}

/// A cusp's local problem: the path kept up to `cut[0]` units before joint `a` and from
/// `cut[1]` units after joint `b`, joined by two connections through a via pose.
struct Via<'p> {
    pieces: &'p [Geared],
    a: usize,
    b: usize,
    headings: (Option<f64>, Option<f64>),
}

impl Via<'_> {
    /// The kept prefix (appended to `out`) and the pose it ends at; None when `cut` reaches past
    /// the piece before joint `a` (or is negative, or there is none to cut).
    fn prefix(&self, cut: f64, out: &mut Vec<Geared>) -> Option<Pose> {
        if cut == 0.0 {
            out.extend_from_slice(&self.pieces[..self.a]);
            return Some(joint_pose(self.pieces, self.a, self.headings));
        }
        let k = self.a.checked_sub(1)?;
        let len = self.pieces[k].0.length();
        if !(0.0..len).contains(&cut) {
            return None;
        }
        out.extend_from_slice(&self.pieces[..k]);
        out.extend(part(self.pieces[k], 0.0, len - cut));
        Some(pose_on(self.pieces, k, len - cut))
    }

    /// The pose the kept suffix starts at, `cut` units into piece b; None as for `prefix`.
    fn suffix_pose(&self, cut: f64) -> Option<Pose> {
        if cut == 0.0 {
            return Some(joint_pose(self.pieces, self.b, self.headings));
        }
        let piece = self.pieces.get(self.b)?;
        (0.0..piece.0.length())
            .contains(&cut)
            .then(|| pose_on(self.pieces, self.b, cut))
    }

    /// The kept suffix appended to `out`.
    fn suffix(&self, cut: f64, out: &mut Vec<Geared>) {
        if let Some(&piece) = self.pieces.get(self.b) {
            out.extend(part(piece, cut, f64::INFINITY));
            out.extend_from_slice(&self.pieces[self.b + 1..]);
        }
    }
}

/// Each cusp (a joint where the gear changes) moved to where the path costs least: the path
/// from up to three pieces before it to up to three after is replaced by two free Reeds–Shepp
/// connections through a via pose. A compass search moves the via pose in x, y and heading and
/// the two ends along their pieces (steps halved from half a radius, and half a radian, down to
/// 1e-4). The mend's anchors lie on a grid of poses; a car's best manoeuvre has its cusp anywhere.
fn refine_cusps(
    env: &Environment,
    mut pieces: Vec<Geared>,
    r: f64,
    (rev, forward_only): (&Reverse, bool),
    headings: (Option<f64>, Option<f64>),
    halted: &dyn Fn() -> bool,
) -> Vec<Geared> {
    let (mut words, mut trial): (Words, _) = ((Vec::new(), Vec::new()), Vec::new());
    let (mut k, mut rounds) = (1, 0);
    // The compass's units per dimension: x, y and the two cuts in radii, the heading in radians.
    let scale = [r, r, 1.0, r, r];
    while k < pieces.len() && rounds < VIA_ROUNDS && !halted() {
        if pieces[k - 1].1 == pieces[k].1 {
            k += 1;
            continue;
        }
        let mut best = (path_cost(&pieces, rev).unwrap_or(f64::INFINITY), None);
        let n = pieces.len();
        // One, two and three pieces either side (fewer near S or T: those met once).
        let mut windows = VIA_WINDOWS
            .map(|w| (k.saturating_sub(w), (k + w).min(n)))
            .to_vec();
        windows.dedup();
        for (a, b) in windows {
            let via = Via {
                pieces: &pieces,
                a,
                b,
                headings,
            };
            // x, y, heading, the cuts before a and after b (see `scale`).
            let mut try_via = |v: [f64; 5], best: &mut (f64, Option<Vec<Geared>>)| -> bool {
                trial.clear();
                let m = Pose {
                    x: v[0],
                    y: v[1],
                    theta: v[2],
                };
                let (Some(pa), Some(pb)) = (via.prefix(v[3], &mut trial), via.suffix_pose(v[4]))
                else {
                    return false;
                };
                let ends = [(pa, m), (m, pb)];
                for (p, q) in ends {
                    // What the path so far costs bounds what a connection may.
                    let spent = runs_cost(trial.iter().map(|(p, g)| (p.length(), *g)), rev);
                    let c = cheapest_free(
                        env,
                        (p, q, r),
                        (rev, forward_only),
                        best.0 - spent,
                        (&mut words, &mut trial),
                    );
                    if c.is_none() {
                        return false;
                    }
                }
                via.suffix(v[4], &mut trial);
                match path_cost(&trial, rev) {
                    Some(c) if c < best.0 - 1e-12 * (1.0 + c) => {
                        *best = (c, Some(trial.clone()));
                        true
                    }
                    _ => false,
                }
            };
            // From the cusp and from points ahead of and behind it along its heading: the
            // cost has a local minimum for each way round a wall's corner.
            let m = joint_pose(&pieces, k, (None, None));
            let (sn, cs) = m.theta.sin_cos();
            for shift in VIA_SHIFTS.map(|d| d * r) {
                let mut at = [m.x + shift * cs, m.y + shift * sn, m.theta, 0.0, 0.0];
                let mut step = VIA_STEP;
                while step >= VIA_LAST && !halted() {
                    let moved = (0..10).find_map(|d| {
                        let mut v = at;
                        v[d / 2] += if d % 2 == 0 { step } else { -step } * scale[d / 2];
                        try_via(v, &mut best).then_some(v)
                    });
                    match moved {
                        Some(v) => at = v,
                        None => step *= 0.5,
                    }
                }
            }
        }
        match best.1 {
            Some(better) => {
                pieces = better;
                // Look again from the start: the cusps have moved.
                (k, rounds) = (1, rounds + 1);
            }
            None => k += 1,
        }
    }
    pieces
}

#[cfg(test)]
mod tests;
