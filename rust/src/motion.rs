//! What moves and how the robot is paced: an obstacle on a known motion ([`Mover`], and when it
//! blocks the robot's disc on a leg, exactly), the robot's pace, and the traffic a plan in time
//! costs a path against. Below the environment, which holds the traffic for the fitness.
//!
//! Twin none (moving obstacles are not the paper's): judged by closed-form closest approach and
//! sampled space-time clearance (`tests/test_timing.py`, `test_moving_union.py`,
//! `test_trajectories.py`, `test_backends.py`).

use crate::geometry::{Shape, P2};

/// An obstacle in motion: its shape at time 0, its velocity (units per second) and the window
/// [`appears`, `disappears`) in which it is there (seconds; ±inf: always).
#[derive(Clone, Debug)]
pub struct Mover {
    pub shape: Shape,
    pub velocity: P2,
    pub appears: f64,
    pub disappears: f64,
}

impl Mover {
    /// Does the robot's disc of `radius` moving a → b during [t, t + span] come nearer this
    /// obstacle than the segments' tolerance policy allows (as a static obstacle's
    /// `blocks_segment`: nearer than radius − tol, or for a point robot deeper inside than tol)?
    /// Only the part of the leg inside the obstacle's window counts ([`Mover::window_part`]); in
    /// its frame the robot sweeps a − v·t → b − v·(t + span). False when the obstacle is absent
    /// throughout. Boxes apart by the clearance needed decide without the exact test.
    pub fn blocks(&self, a: P2, b: P2, t: f64, span: f64, radius: f64, tol: f64) -> bool {
        if t + span < self.appears || t >= self.disappears {
            return false;
        }
        let (a, b, t, span) = self.window_part(a, b, t, span);
        let (ra, rb) = self.frame(a, b, t, span);
        let (lo, hi) = self.shape.aabb();
        let dx = (lo.x - ra.x.max(rb.x)).max(ra.x.min(rb.x) - hi.x).max(0.0);
        let dy = (lo.y - ra.y.max(rb.y)).max(ra.y.min(rb.y) - hi.y).max(0.0);
        if radius > tol {
            let need = radius - tol;
            if dx >= need || dy >= need || dx * dx + dy * dy >= need * need {
                return false;
            }
        } else if dx > 0.0 || dy > 0.0 {
            return false;
        }
        self.shape
            .blocks_segment(ra, rb, radius, tol, &mut Vec::new())
    }

    /// The part of the leg a → b over [t, t + span] during the window [appears, disappears] (its
    /// closure: the robot is tested at the instants the obstacle comes and goes), for a leg that
    /// meets the window: a piece of a trajectory must not block as if it kept moving. A leg
    /// inside the window is returned as it is.
    pub fn window_part(&self, a: P2, b: P2, t: f64, span: f64) -> (P2, P2, f64, f64) {
        let (lo, hi) = (t.max(self.appears), (t + span).min(self.disappears));
        if lo <= t && hi >= t + span {
            return (a, b, t, span);
        }
        let at = |tau: f64| {
            if span > 0.0 {
                let f = (tau - t) / span;
                P2::new(a.x + (b.x - a.x) * f, a.y + (b.y - a.y) * f)
            } else {
                a
            }
        };
        (at(lo), at(hi), lo, hi - lo)
    }

    /// The robot's segment a → b over [t, t + span] in this obstacle's frame (where the
    /// obstacle stays at its time-0 place): a − v·t → b − v·(t + span).
    pub fn frame(&self, a: P2, b: P2, t: f64, span: f64) -> (P2, P2) {
        let v = self.velocity;
        (
            P2::new(a.x - v.x * t, a.y - v.y * t),
            P2::new(b.x - v.x * (t + span), b.y - v.y * (t + span)),
        )
    }

    /// Is the obstacle there at time t (seconds)?
    pub fn present(&self, t: f64) -> bool {
        self.appears <= t && t < self.disappears
    }

    /// The obstacle where it is at time t: its shape moved by velocity · t.
    pub fn at(&self, t: f64) -> Shape {
        self.shape
            .translated(P2::new(self.velocity.x * t, self.velocity.y * t))
    }
}

/// How a route is timed: `speed` (units per second) and its waits: exact with a `wait_step` of 0
/// (safe intervals, up to `max_wait` seconds a leg in all), else up to `max_wait` in steps of
/// `wait_step` (seconds) at each waypoint, as `crate::sipp::time_path` takes them. With `stay`
/// (exact waits only) the robot stays at the last waypoint: it arrives only in its last safe
/// interval, when no mover comes there later.
#[derive(Clone, Copy, Debug)]
pub struct Pace {
    pub speed: f64,
    pub wait_step: f64,
    pub max_wait: f64,
    pub stay: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A disc moving down at 2 units/s during [0, 0.5) only, towards a leg along y = 5.
    fn brief() -> Mover {
        Mover {
            shape: Shape::circle(P2::new(3.0, 9.0), 1.0).unwrap(),
            velocity: P2::new(0.0, -2.0),
            appears: 0.0,
            disappears: 0.5,
        }
    }

    #[test]
    fn a_piece_blocks_only_within_its_window() {
        let m = brief();
        let (a, b) = (P2::new(0.0, 5.0), P2::new(10.0, 5.0));
        // Kept moving, it would come within 0.9 of the robot at t = 2.2 s.
        let endless = Mover {
            appears: f64::NEG_INFINITY,
            disappears: f64::INFINITY,
            ..m.clone()
        };
        assert!(endless.blocks(a, b, 0.0, 10.0, 0.5, 1e-9));
        assert!(!m.blocks(a, b, 0.0, 10.0, 0.5, 1e-9));
        // Within its window it blocks a robot that passes under it.
        let (c, d) = (P2::new(3.0, 8.5), P2::new(3.0, 7.5));
        assert!(m.blocks(c, d, 0.0, 1.0, 0.1, 1e-9));
    }

    #[test]
    fn a_leg_inside_the_window_is_kept_bit_for_bit() {
        let m = brief();
        let (a, b) = (P2::new(0.1, 0.3), P2::new(0.7, 0.9));
        assert_eq!(m.window_part(a, b, 0.1, 0.3), (a, b, 0.1, 0.3));
        let (pa, pb, t, span) = m.window_part(a, b, -0.5, 2.0);
        assert_eq!((t, span), (0.0, 0.5));
        assert!((pa.x - 0.25).abs() < 1e-15 && (pb.x - 0.4).abs() < 1e-15);
    }
}
