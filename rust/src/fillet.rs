//! The arcs of radius R that join straight legs, each checked exactly against the obstacles: a
//! corner's fillet (tangent to both legs), a pose turned towards a point (CS), two poses joined by
//! the shortest free Dubins CSC word. `crate::smoothing` builds drivable paths from them.
//!
//! Twin none (not the paper's planner): judged with the smoothing by `tests/test_smoothing.py`
//! (shapely samples, G1 and curvature at every joint, the fillets' closed forms).

use std::f64::consts::PI;

use crate::arc::Arc;
use crate::environment::Environment;
use crate::geometry::{dist, P2};
use crate::metrics::turning_angle;

/// Turning angles closer than this to π (a reversal) cannot be filleted.
pub const MAX_TURN: f64 = PI - 1e-9;

/// Corners filleted between two asks of the halting check.
pub const HALT_EVERY: usize = 64;

/// A corner's fillet: the arc, and the length it takes from each leg.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Fillet {
    pub(crate) arc: Arc,
    pub(crate) take: f64,
}

/// The fillet of radius r at corner i of `path` (i interior), given `used` of its incoming leg
/// already taken by the previous corner; `None` when it does not fit or is blocked (or the corner
/// is straight: then `Some` is not needed either, see [`fillets`]).
pub(crate) fn fillet(
    env: &Environment,
    path: &[P2],
    i: usize,
    r: f64,
    used: f64,
) -> Option<Fillet> {
    let (a, p, b) = (path[i - 1], path[i], path[i + 1]);
    let theta = turning_angle(a, p, b);
    if theta >= MAX_TURN {
        return None;
    }
    let take = r * (0.5 * theta).tan();
    let (l_in, l_out) = (dist(a, p), dist(p, b));
    if take > l_in - used + env.tol || take > l_out + env.tol {
        return None;
    }
    let (ux, uy) = ((p.x - a.x) / l_in, (p.y - a.y) / l_in);
    let (vx, vy) = ((b.x - p.x) / l_out, (b.y - p.y) / l_out);
    let left = ux * vy - uy * vx > 0.0;
    let t1 = P2::new(p.x - take * ux, p.y - take * uy);
    // The centre lies r from the first tangent point, on the inside of the turn.
    let (nx, ny) = if left { (-uy, ux) } else { (uy, -ux) };
    let center = P2::new(t1.x + r * nx, t1.y + r * ny);
    let start = (t1.y - center.y).atan2(t1.x - center.x);
    let arc = Arc {
        center,
        radius: r,
        start,
        sweep: if left { theta } else { -theta },
    };
    env.arc_free_seen(&arc).then_some(Fillet { arc, take })
}

/// Per interior corner, its fillet (`None`: kept sharp, or straight), left to right: a corner's
/// fillet takes from its outgoing leg what the next one then cannot. Corners in `sharp` are not
/// filleted. Returns the fillets and the corners that turn but got none.
pub(crate) fn fillets(
    env: &Environment,
    path: &[P2],
    r: f64,
    sharp: &[bool],
    halted: &dyn Fn() -> bool,
) -> (Vec<Option<Fillet>>, Vec<usize>) {
    let n = path.len();
    let mut out = vec![None; n];
    let mut failed = Vec::new();
    let mut used = 0.0;
    for i in 1..n.saturating_sub(1) {
        if i % HALT_EVERY == 0 && halted() {
            break; // what it found is not used: the smoothing gives up
        }
        let straight = turning_angle(path[i - 1], path[i], path[i + 1]) == 0.0;
        let f = if sharp[i] || straight {
            None
        } else {
            fillet(env, path, i, r, used)
        };
        if f.is_none() && !straight {
            failed.push(i);
        }
        used = f.map_or(0.0, |f| f.take);
        out[i] = f;
    }
    (out, failed)
}

/// A connection from the pose (p, h) (position, heading in radians) to the point q: an arc of
/// radius r turning left or right, then the line tangent to it through q (CS). The shorter of the
/// two whose arc and line are free; `None` when neither is (or q lies inside both turning
/// circles).
pub fn turn_to(env: &Environment, p: P2, h: f64, q: P2, r: f64) -> Option<(Arc, P2)> {
    let mut best: Option<(f64, Arc, P2)> = None;
    for left in [true, false] {
        let s = if left { 1.0 } else { -1.0 };
        let center = P2::new(p.x - s * r * h.sin(), p.y + s * r * h.cos());
        let d = dist(center, q);
        if d <= r {
            continue;
        }
        let phi = (q.y - center.y).atan2(q.x - center.x);
        let alpha = (r / d).acos();
        let beta = phi - s * alpha;
        let start = (p.y - center.y).atan2(p.x - center.x);
        let sweep = s * (s * (beta - start)).rem_euclid(2.0 * PI);
        let arc = Arc {
            center,
            radius: r,
            start,
            sweep,
        };
        let g = arc.end_point();
        let total = arc.length() + dist(g, q);
        if env.arc_free_seen(&arc)
            && env.segment_free_seen(g, q)
            && best.as_ref().map_or(true, |(t, _, _)| total < *t)
        {
            best = Some((total, arc, g));
        }
    }
    best.map(|(_, arc, g)| (arc, g))
}

/// The shortest free Dubins CSC connection from the pose (p, hp) to the pose (q, hq) (headings in
/// radians): an arc of radius r on either side of p, the line tangent to it and to an arc of
/// radius r on either side of q, then that arc (LSL, RSR, LSR, RSL). `None` when none is free.
pub fn csc(env: &Environment, p: P2, hp: f64, q: P2, hq: f64, r: f64) -> Option<(Arc, Arc)> {
    let mut best: Option<(f64, Arc, Arc)> = None;
    for (s1, s2) in [(1.0, 1.0), (-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0)] {
        let Some((a1, a2)) = csc_word(p, hp, q, hq, r, s1, s2) else {
            continue;
        };
        let (g1, g2) = (a1.end_point(), a2.start_point());
        let total = a1.length() + dist(g1, g2) + a2.length();
        if best.as_ref().map_or(true, |(t, _, _)| total < *t)
            && env.arc_free_seen(&a1)
            && env.segment_free_seen(g1, g2)
            && env.arc_free_seen(&a2)
        {
            best = Some((total, a1, a2));
        }
    }
    best.map(|(_, a1, a2)| (a1, a2))
}

/// One CSC word: turning sides `s1` at p and `s2` at q (+1 left, −1 right); `None` when its
/// tangent does not exist (opposite sides with the circles closer than 2r, or coincident
/// circles).
fn csc_word(p: P2, hp: f64, q: P2, hq: f64, r: f64, s1: f64, s2: f64) -> Option<(Arc, Arc)> {
    let c1 = P2::new(p.x - s1 * r * hp.sin(), p.y + s1 * r * hp.cos());
    let c2 = P2::new(q.x - s2 * r * hq.sin(), q.y + s2 * r * hq.cos());
    let d = dist(c1, c2);
    let theta = (c2.y - c1.y).atan2(c2.x - c1.x);
    // The line's heading: along the centres for an outer tangent, tilted for an inner one.
    let phi = if s1 == s2 {
        if d <= 0.0 {
            return None;
        }
        theta
    } else {
        if d < 2.0 * r {
            return None;
        }
        theta + s1 * (2.0 * r / d).asin()
    };
    // The tangent points: r from each centre, on the right of travel for a left turn.
    let t1 = P2::new(c1.x + s1 * r * phi.sin(), c1.y - s1 * r * phi.cos());
    let t2 = P2::new(c2.x + s2 * r * phi.sin(), c2.y - s2 * r * phi.cos());
    let arc = |c: P2, from: P2, to: P2, s: f64| {
        let start = (from.y - c.y).atan2(from.x - c.x);
        let end = (to.y - c.y).atan2(to.x - c.x);
        Arc {
            center: c,
            radius: r,
            start,
            sweep: s * (s * (end - start)).rem_euclid(2.0 * PI),
        }
    };
    Some((arc(c1, p, t1, s1), arc(c2, t2, q, s2)))
}
