//! Steering functions: the shortest path of a car between two poses with a minimum turning radius,
//! forward only (Dubins 1957: all six words, CSC and CCC) or forward and backward (Reeds & Shepp
//! 1990: the paper's formulas 8.1–8.11 with their time-flip, reflection and backward variants, 48
//! words). Closed forms in the unit-radius frame of the start pose, no search; no allocation.
//! Features beyond the paper's planner: judged by closed-form end poses and OMPL's distances (tests).

use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// A pose: position and heading (radians, counter-clockwise from +x).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
}

/// The kind of a segment: a left arc, a straight line or a right arc.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Turn {
    Left,
    Straight,
    Right,
}

impl Turn {
    pub fn letter(self) -> char {
        match self {
            Turn::Left => 'L',
            Turn::Straight => 'S',
            Turn::Right => 'R',
        }
    }
    fn mirrored(self) -> Turn {
        match self {
            Turn::Left => Turn::Right,
            Turn::Straight => Turn::Straight,
            Turn::Right => Turn::Left,
        }
    }
}

/// One segment: its kind and its signed length in units of the radius (negative: driven backward).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    pub turn: Turn,
    pub length: f64,
}

/// A steering path: up to five segments (`n` used), lengths in radii, and the radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SteerPath {
    pub segments: [Segment; 5],
    pub n: usize,
    pub radius: f64,
}

const NONE: Segment = Segment {
    turn: Turn::Straight,
    length: 0.0,
};

impl SteerPath {
    fn new(turns: &[Turn], lengths: &[f64], radius: f64) -> SteerPath {
        let mut segments = [NONE; 5];
        for (k, (&turn, &length)) in turns.iter().zip(lengths).enumerate() {
            segments[k] = Segment { turn, length };
        }
        SteerPath {
            segments,
            n: turns.len(),
            radius,
        }
    }

    pub fn segments(&self) -> &[Segment] {
        &self.segments[..self.n]
    }

    /// The length driven, forward and backward alike (world units).
    pub fn length(&self) -> f64 {
        self.radius * self.segments().iter().map(|s| s.length.abs()).sum::<f64>()
    }

    /// The word, e.g. "LSL", or "L+R-L+" with the gear of each segment when `gears`.
    pub fn word(&self, gears: bool) -> String {
        let mut w = String::new();
        for s in self.segments() {
            w.push(s.turn.letter());
            if gears {
                w.push(if s.length < 0.0 { '-' } else { '+' });
            }
        }
        w
    }

    /// How many times the gear changes between consecutive segments of nonzero length.
    pub fn gear_changes(&self) -> usize {
        let mut gears = self
            .segments()
            .iter()
            .filter(|s| s.length != 0.0)
            .map(|s| s.length < 0.0);
        let Some(mut last) = gears.next() else {
            return 0;
        };
        gears
            .filter(|&g| std::mem::replace(&mut last, g) != g)
            .count()
    }

    /// The pose after driving `s` world units along the path from `start` (clamped to the path).
    pub fn pose_at(&self, start: Pose, s: f64) -> Pose {
        let mut left = (s / self.radius).max(0.0);
        let mut p = Pose {
            x: 0.0,
            y: 0.0,
            theta: start.theta,
        };
        for seg in self.segments() {
            let part = left.min(seg.length.abs());
            p = advance(p, seg.turn, part.copysign(seg.length));
            left -= part;
            if left <= 0.0 {
                break;
            }
        }
        Pose {
            x: start.x + self.radius * p.x,
            y: start.y + self.radius * p.y,
            theta: p.theta,
        }
    }
}

/// The pose after a segment of signed length `t` (unit radius) from `p`.
fn advance(p: Pose, turn: Turn, t: f64) -> Pose {
    let (s, c) = p.theta.sin_cos();
    match turn {
        Turn::Straight => Pose {
            x: p.x + t * c,
            y: p.y + t * s,
            theta: p.theta,
        },
        Turn::Left => Pose {
            x: p.x + (p.theta + t).sin() - s,
            y: p.y - (p.theta + t).cos() + c,
            theta: p.theta + t,
        },
        Turn::Right => Pose {
            x: p.x - (p.theta - t).sin() + s,
            y: p.y + (p.theta - t).cos() - c,
            theta: p.theta - t,
        },
    }
}

/// Why a steering query was refused: a radius or pose that is not a finite, positive number.
pub fn check(a: Pose, b: Pose, radius: f64) -> Result<(), String> {
    if !(radius.is_finite() && radius > 0.0) {
        return Err(format!("radius: must be a finite number > 0, got {radius}"));
    }
    for (name, p) in [("start", a), ("goal", b)] {
        if !(p.x.is_finite() && p.y.is_finite() && p.theta.is_finite()) {
            return Err(format!("{name}: every coordinate must be finite"));
        }
    }
    let scale = ((b.x - a.x) / radius).hypot((b.y - a.y) / radius);
    if !scale.is_finite() {
        return Err(
            "goal: too far from the start for this radius (distance / radius overflows)".into(),
        );
    }
    Ok(())
}

fn mod2pi(x: f64) -> f64 {
    x.rem_euclid(TAU)
}

// ---------------------------------------------------------------------------------------------
// Dubins: forward only. d, alpha, beta: the distance in radii and both headings relative to the
// line from start to goal, in [0, 2 pi). Each word gives (t, p, q) or none.

type Word3 = Option<(f64, f64, f64)>;

/// A CSC line shorter than this (radii) means the two circles coincide.
const COINCIDENT: f64 = 1e-10;

fn lsl(d: f64, sa: f64, ca: f64, sb: f64, cb: f64, a: f64, b: f64) -> Word3 {
    let tmp = 2.0 + d * d - 2.0 * (ca * cb + sa * sb - d * (sa - sb));
    (tmp >= 0.0).then(|| {
        let p = tmp.sqrt();
        // Coincident circles (no line between them): one arc; the line's direction is noise.
        let th = if p <= COINCIDENT {
            a
        } else {
            (cb - ca).atan2(d + sa - sb)
        };
        (mod2pi(th - a), p, mod2pi(b - th))
    })
}

fn rsr(d: f64, sa: f64, ca: f64, sb: f64, cb: f64, a: f64, b: f64) -> Word3 {
    let tmp = 2.0 + d * d - 2.0 * (ca * cb + sa * sb - d * (sb - sa));
    (tmp >= 0.0).then(|| {
        let p = tmp.sqrt();
        let th = if p <= COINCIDENT {
            a
        } else {
            (ca - cb).atan2(d - sa + sb)
        };
        (mod2pi(a - th), p, mod2pi(th - b))
    })
}

fn lsr(d: f64, sa: f64, ca: f64, sb: f64, cb: f64, a: f64, b: f64) -> Word3 {
    let tmp = -2.0 + d * d + 2.0 * (ca * cb + sa * sb + d * (sa + sb));
    (tmp >= 0.0).then(|| {
        let p = tmp.sqrt();
        let th = (-ca - cb).atan2(d + sa + sb) - (-2.0f64).atan2(p);
        (mod2pi(th - a), p, mod2pi(th - b))
    })
}

fn rsl(d: f64, sa: f64, ca: f64, sb: f64, cb: f64, a: f64, b: f64) -> Word3 {
    let tmp = d * d - 2.0 + 2.0 * (ca * cb + sa * sb - d * (sa + sb));
    (tmp >= 0.0).then(|| {
        let p = tmp.sqrt();
        let th = (ca + cb).atan2(d - sa - sb) - 2.0f64.atan2(p);
        (mod2pi(a - th), p, mod2pi(b - th))
    })
}

fn rlr(d: f64, sa: f64, ca: f64, sb: f64, cb: f64, a: f64, b: f64) -> Word3 {
    let tmp = (6.0 - d * d + 2.0 * (ca * cb + sa * sb + d * (sa - sb))) / 8.0;
    // At |tmp| = 1 the middle arc is a full circle's worth short of the CSC words: closed ends.
    (tmp.abs() <= 1.0).then(|| {
        let p = TAU - tmp.acos();
        let th = (ca - cb).atan2(d - sa + sb);
        let t = mod2pi(a - th + 0.5 * p);
        (t, p, mod2pi(a - b - t + p))
    })
}

fn lrl(d: f64, sa: f64, ca: f64, sb: f64, cb: f64, a: f64, b: f64) -> Word3 {
    let tmp = (6.0 - d * d + 2.0 * (ca * cb + sa * sb - d * (sa - sb))) / 8.0;
    (tmp.abs() <= 1.0).then(|| {
        let p = TAU - tmp.acos();
        let th = (cb - ca).atan2(d + sa - sb);
        let t = mod2pi(th - a + 0.5 * p);
        (t, p, mod2pi(b - a - t + p))
    })
}

type DubinsWord = fn(f64, f64, f64, f64, f64, f64, f64) -> Word3;

/// The six Dubins words, in the order they are tried (ties go to the earlier).
pub const DUBINS_WORDS: [([Turn; 3], DubinsWord); 6] = {
    use Turn::{Left as L, Right as R, Straight as S};
    [
        ([L, S, L], lsl),
        ([R, S, R], rsr),
        ([R, S, L], rsl),
        ([L, S, R], lsr),
        ([R, L, R], rlr),
        ([L, R, L], lrl),
    ]
};

/// The Dubins frame of a query: (d, alpha, beta) in radii and radians.
fn dubins_frame(a: Pose, b: Pose, radius: f64) -> (f64, f64, f64) {
    let (dx, dy) = ((b.x - a.x) / radius, (b.y - a.y) / radius);
    let d = dx.hypot(dy);
    let th = if d > 0.0 { dy.atan2(dx) } else { 0.0 };
    (d, mod2pi(a.theta - th), mod2pi(b.theta - th))
}

/// One Dubins word's path from `a` to `b` (None where the word has no solution).
pub fn dubins_word(a: Pose, b: Pose, radius: f64, k: usize) -> Option<SteerPath> {
    let (d, al, be) = dubins_frame(a, b, radius);
    let (sa, ca) = al.sin_cos();
    let (sb, cb) = be.sin_cos();
    let (turns, f) = DUBINS_WORDS[k];
    f(d, sa, ca, sb, cb, al, be).map(|(t, p, q)| SteerPath::new(&turns, &[t, p, q], radius))
}

/// The shortest forward path of a car of turning radius `radius` from `a` to `b` (all six words).
pub fn dubins(a: Pose, b: Pose, radius: f64) -> SteerPath {
    let (d, al, be) = dubins_frame(a, b, radius);
    let turned = mod2pi(be - al);
    if d <= 1e-12 && (turned <= 1e-12 || TAU - turned <= 1e-12) {
        return SteerPath::new(&[Turn::Straight], &[d], radius); // already there
    }
    let (sa, ca) = al.sin_cos();
    let (sb, cb) = be.sin_cos();
    let mut best: Option<(f64, [Turn; 3], [f64; 3])> = None;
    for (turns, f) in DUBINS_WORDS {
        if let Some((t, p, q)) = f(d, sa, ca, sb, cb, al, be) {
            let len = t + p + q;
            if best.map_or(true, |(l, _, _)| len < l) {
                best = Some((len, turns, [t, p, q]));
            }
        }
    }
    // LSL always has a solution (its radicand is a squared distance between circle centres).
    let (_, turns, lens) = best.expect("the LSL word always exists");
    SteerPath::new(&turns, &lens, radius)
}

// ---------------------------------------------------------------------------------------------
// Reeds–Shepp: forward and backward. (x, y, phi): the goal in the start's unit-radius frame. Each
// base formula of the paper gives (t, u, v) or none; `family` tries it with the time-flip
// (-x, y, -phi: every length negated), the reflection (x, -y, -phi: left and right swapped),
// both, and, for the families whose word is not a palindrome, backward (the goal as the start:
// the word and its lengths reversed).

/// Lengths within this of zero count as zero when a formula's signs are checked.
const ZERO: f64 = 10.0 * f64::EPSILON;

fn rs_mod2pi(x: f64) -> f64 {
    let v = x % TAU;
    if v < -PI {
        v + TAU
    } else if v > PI {
        v - TAU
    } else {
        v
    }
}

fn polar(x: f64, y: f64) -> (f64, f64) {
    (x.hypot(y), y.atan2(x))
}

type Base = fn(f64, f64, f64) -> Word3;

// 8.1: L+ S+ L+
fn lp_sp_lp(x: f64, y: f64, phi: f64) -> Word3 {
    let (u, t) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if t < -ZERO {
        return None;
    }
    let v = rs_mod2pi(phi - t);
    (v >= -ZERO).then_some((t, u, v))
}

// 8.2: L+ S+ R+
fn lp_sp_rp(x: f64, y: f64, phi: f64) -> Word3 {
    let (r1, t1) = polar(x + phi.sin(), y - 1.0 - phi.cos());
    let u1 = r1 * r1;
    if u1 < 4.0 {
        return None;
    }
    let u = (u1 - 4.0).sqrt();
    let t = rs_mod2pi(t1 + 2.0f64.atan2(u));
    let v = rs_mod2pi(t - phi);
    (t >= -ZERO && v >= -ZERO).then_some((t, u, v))
}

// 8.3 / 8.4: L+ R- L
fn lp_rm_l(x: f64, y: f64, phi: f64) -> Word3 {
    let (r, theta) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if r > 4.0 {
        return None;
    }
    let u = -2.0 * (0.25 * r).asin();
    let t = rs_mod2pi(theta + 0.5 * u + PI);
    let v = rs_mod2pi(phi - t + u);
    (t >= -ZERO && u <= ZERO).then_some((t, u, v))
}

fn tau_omega(u: f64, v: f64, xi: f64, eta: f64, phi: f64) -> (f64, f64) {
    let delta = rs_mod2pi(u - v);
    let a = u.sin() - delta.sin();
    let b = u.cos() - delta.cos() - 1.0;
    let t1 = (eta * a - xi * b).atan2(xi * a + eta * b);
    let t2 = 2.0 * (delta.cos() - v.cos() - u.cos()) + 3.0;
    let tau = if t2 < 0.0 {
        rs_mod2pi(t1 + PI)
    } else {
        rs_mod2pi(t1)
    };
    (tau, rs_mod2pi(tau - u + v - phi))
}

// 8.7: L+ R+ L- R-
fn lp_rup_lum_rm(x: f64, y: f64, phi: f64) -> Word3 {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let rho = 0.25 * (2.0 + xi.hypot(eta));
    if rho > 1.0 {
        return None;
    }
    let u = rho.acos();
    let (t, v) = tau_omega(u, -u, xi, eta, phi);
    (t >= -ZERO && v <= ZERO).then_some((t, u, v))
}

// 8.8: L+ R- L- R+
fn lp_rum_lum_rp(x: f64, y: f64, phi: f64) -> Word3 {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let rho = (20.0 - xi * xi - eta * eta) / 16.0;
    if !(0.0..=1.0).contains(&rho) {
        return None;
    }
    let u = -rho.acos();
    if u < -FRAC_PI_2 {
        return None;
    }
    let (t, v) = tau_omega(u, u, xi, eta, phi);
    (t >= -ZERO && v >= -ZERO).then_some((t, u, v))
}

// 8.9: L+ R-(pi/2) S- L-
fn lp_rm_sm_lm(x: f64, y: f64, phi: f64) -> Word3 {
    let (rho, theta) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if rho < 2.0 {
        return None;
    }
    let r = (rho * rho - 4.0).sqrt();
    let u = 2.0 - r;
    let t = rs_mod2pi(theta + r.atan2(-2.0));
    let v = rs_mod2pi(phi - FRAC_PI_2 - t);
    (t >= -ZERO && u <= ZERO && v <= ZERO).then_some((t, u, v))
}

// 8.10: L+ R-(pi/2) S- R-
fn lp_rm_sm_rm(x: f64, y: f64, phi: f64) -> Word3 {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let (rho, theta) = polar(-eta, xi);
    if rho < 2.0 {
        return None;
    }
    let (t, u) = (theta, 2.0 - rho);
    let v = rs_mod2pi(t + FRAC_PI_2 - phi);
    (t >= -ZERO && u <= ZERO && v <= ZERO).then_some((t, u, v))
}

// 8.11: L+ R-(pi/2) S- L-(pi/2) R+
fn lp_rm_s_lm_rp(x: f64, y: f64, phi: f64) -> Word3 {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let (rho, _) = polar(xi, eta);
    if rho < 2.0 {
        return None;
    }
    let u = 4.0 - (rho * rho - 4.0).sqrt();
    if u > ZERO {
        return None;
    }
    let t = rs_mod2pi(((4.0 - u) * xi - 2.0 * eta).atan2(-2.0 * xi + (u - 4.0) * eta));
    let v = rs_mod2pi(t - phi);
    (t >= -ZERO && v >= -ZERO).then_some((t, u, v))
}

/// The best Reeds–Shepp path so far: its total length (radii), word and signed lengths.
struct Best {
    len: f64,
    turns: [Turn; 5],
    lens: [f64; 5],
    n: usize,
}

impl Best {
    fn offer(&mut self, turns: &[Turn], lens: &[f64]) {
        let len: f64 = lens.iter().map(|l| l.abs()).sum();
        if len < self.len {
            self.len = len;
            self.n = turns.len();
            self.turns[..self.n].copy_from_slice(turns);
            self.lens[..self.n].copy_from_slice(lens);
        }
    }
}

/// One base formula of the paper: its word, how (t, u, v) become the segments' signed lengths,
/// and whether it is also tried from the goal's side (its word is not a palindrome).
struct Family {
    base: Base,
    word: &'static [Turn],
    shape: fn(f64, f64, f64) -> [f64; 5],
    backward: bool,
}

const H: f64 = FRAC_PI_2;

/// The paper's formulas 8.1–8.11 (8.3 and 8.4 are one, with its backward side; so are 8.5–8.6
/// with 8.9–8.10): CSC, CCC, CCCC, CCSC and CCSCC.
const FAMILIES: [Family; 8] = {
    use Turn::{Left as L, Right as R, Straight as S};
    [
        Family {
            base: lp_sp_lp,
            word: &[L, S, L],
            shape: |t, u, v| [t, u, v, 0.0, 0.0],
            backward: false,
        },
        Family {
            base: lp_sp_rp,
            word: &[L, S, R],
            shape: |t, u, v| [t, u, v, 0.0, 0.0],
            backward: false,
        },
        Family {
            base: lp_rm_l,
            word: &[L, R, L],
            shape: |t, u, v| [t, u, v, 0.0, 0.0],
            backward: true,
        },
        Family {
            base: lp_rup_lum_rm,
            word: &[L, R, L, R],
            shape: |t, u, v| [t, u, -u, v, 0.0],
            backward: false,
        },
        Family {
            base: lp_rum_lum_rp,
            word: &[L, R, L, R],
            shape: |t, u, v| [t, u, u, v, 0.0],
            backward: false,
        },
        Family {
            base: lp_rm_sm_lm,
            word: &[L, R, S, L],
            shape: |t, u, v| [t, -H, u, v, 0.0],
            backward: true,
        },
        Family {
            base: lp_rm_sm_rm,
            word: &[L, R, S, R],
            shape: |t, u, v| [t, -H, u, v, 0.0],
            backward: true,
        },
        Family {
            base: lp_rm_s_lm_rp,
            word: &[L, R, S, L, R],
            shape: |t, u, v| [t, -H, u, -H, v],
            backward: false,
        },
    ]
};

/// A family tried in the four symmetric forms (time-flip: every length negated; reflection: left
/// and right swapped), and with `backward` the four again from the goal's side (the goal's frame:
/// the word and its lengths reversed).
fn try_family(offer: &mut dyn FnMut(&[Turn], &[f64]), x: f64, y: f64, phi: f64, f: &Family) {
    let n = f.word.len();
    let (mut w, mut l) = ([Turn::Straight; 5], [0.0; 5]);
    let (xb, yb) = (x * phi.cos() + y * phi.sin(), x * phi.sin() - y * phi.cos());
    let sides = [(x, y, false), (xb, yb, true)];
    for &(px, py, back) in &sides[..if f.backward { 2 } else { 1 }] {
        for (flip, mirror) in [(false, false), (true, false), (false, true), (true, true)] {
            let qx = if flip { -px } else { px };
            let qy = if mirror { -py } else { py };
            let qphi = if flip != mirror { -phi } else { phi };
            let Some((t, u, v)) = (f.base)(qx, qy, qphi) else {
                continue;
            };
            let lens = (f.shape)(t, u, v);
            for k in 0..n {
                let src = if back { n - 1 - k } else { k };
                w[k] = if mirror {
                    f.word[src].mirrored()
                } else {
                    f.word[src]
                };
                l[k] = if flip { -lens[src] } else { lens[src] };
            }
            offer(&w[..n], &l[..n]);
        }
    }
}

/// The goal in the start's frame, in radii: (x, y, phi).
fn local(a: Pose, b: Pose, radius: f64) -> (f64, f64, f64) {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let (s, c) = a.theta.sin_cos();
    (
        (c * dx + s * dy) / radius,
        (-s * dx + c * dy) / radius,
        b.theta - a.theta,
    )
}

/// The shortest path forward and backward of a car of turning radius `radius` from `a` to `b`.
pub fn reeds_shepp(a: Pose, b: Pose, radius: f64) -> SteerPath {
    let (x, y, phi) = local(a, b, radius);
    let mut best = Best {
        len: f64::INFINITY,
        turns: [Turn::Straight; 5],
        lens: [0.0; 5],
        n: 0,
    };
    for f in &FAMILIES {
        try_family(&mut |w, l| best.offer(w, l), x, y, phi, f);
    }
    if best.n == 0 {
        return dubins(a, b, radius); // not reached for finite input; a forward path always exists
    }
    SteerPath::new(&best.turns[..best.n], &best.lens[..best.n], radius)
}

/// Every Reeds–Shepp candidate from `a` to `b` (each family's solution in each of its symmetric
/// forms), into `out` (cleared first): a planner picks the shortest one that is free.
pub fn reeds_shepp_all(a: Pose, b: Pose, radius: f64, out: &mut Vec<SteerPath>) {
    out.clear();
    let (x, y, phi) = local(a, b, radius);
    for f in &FAMILIES {
        try_family(
            &mut |w, l| out.push(SteerPath::new(w, l, radius)),
            x,
            y,
            phi,
            f,
        );
    }
}

/// Heading in (-pi, pi].
fn wrap(theta: f64) -> f64 {
    let v = theta.rem_euclid(TAU);
    if v > PI {
        v - TAU
    } else {
        v
    }
}

/// Poses along `path` from `start` to `goal` (rows of x, y, heading in (-pi, pi], gear +1 or -1):
/// every `step` world units and at every segment's end, each row distinct, the last exactly
/// `goal`. `step` > 0.
pub fn sample(path: &SteerPath, start: Pose, goal: Pose, step: f64, out: &mut Vec<[f64; 4]>) {
    out.clear();
    let gear = |len: f64| if len < 0.0 { -1.0 } else { 1.0 };
    let first = path
        .segments()
        .iter()
        .find(|s| s.length != 0.0)
        .map_or(1.0, |s| gear(s.length));
    out.push([start.x, start.y, wrap(start.theta), first]);
    let total = path.length();
    let (mut done, mut s) = (0.0, step);
    for seg in path.segments() {
        let end = done + path.radius * seg.length.abs();
        while s < end - 1e-12 * total.max(1.0) {
            let p = path.pose_at(start, s);
            out.push([p.x, p.y, wrap(p.theta), gear(seg.length)]);
            s += step;
        }
        if seg.length != 0.0 && end < total {
            let p = path.pose_at(start, end); // the joint (a gear change shows here)
            out.push([p.x, p.y, wrap(p.theta), gear(seg.length)]);
        }
        done = end;
    }
    let last = path
        .segments()
        .iter()
        .rev()
        .find(|s| s.length != 0.0)
        .map_or(1.0, |s| gear(s.length));
    if total > 0.0 || wrap(goal.theta) != wrap(start.theta) {
        out.push([goal.x, goal.y, wrap(goal.theta), last]);
    }
}

#[cfg(test)]
mod tests;
