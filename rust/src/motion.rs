//! What moves and how the robot is paced: an obstacle on a known motion ([`Mover`], and when it
//! blocks the robot's disc on a leg, exactly), the robot's pace, and the traffic a plan in time
//! costs a path against. Below the environment, which holds the traffic for the fitness.
//!
//! Twin: `gapath_rs.reference.timing` (with `schedule` and `timing`).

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
    /// In its frame the robot sweeps a − v·t → b − v·(t + span). False when the obstacle is absent
    /// throughout. Boxes apart by the clearance needed decide without the exact test.
    pub fn blocks(&self, a: P2, b: P2, t: f64, span: f64, radius: f64, tol: f64) -> bool {
        if t + span < self.appears || t >= self.disappears {
            return false;
        }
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

/// How a route is timed: `speed` (units per second) and waits up to `max_wait` in steps of
/// `wait_step` (seconds) at each waypoint, as [`time_path`] takes them.
#[derive(Clone, Copy, Debug)]
pub struct Pace {
    pub speed: f64,
    pub wait_step: f64,
    pub max_wait: f64,
}

/// What planning in time needs besides the static obstacles: the movers, when the robot leaves
/// the start (seconds) and its pace. With it, the fitness's length term is the distance the robot
/// could have driven by its earliest arrival, (arrival − `t0`) · speed, waits included; a path
/// with no schedule counts one more infeasible segment (see `crate::fitness::terms`).
#[derive(Clone, Debug)]
pub struct Traffic {
    pub movers: Vec<Mover>,
    pub t0: f64,
    pub pace: Pace,
}
