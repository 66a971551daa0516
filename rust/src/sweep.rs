//! Swept collision tests against moving obstacles (what `simulate` checks between its steps).
//!
//! Twin none (moving obstacles are not the paper's): judged by closed-form closest approach and
//! sampled space-time clearance (`tests/test_timing.py`, `test_moving_union.py`,
//! `test_trajectories.py`, `test_backends.py`).
//!
//! Over one step the robot and an obstacle both move linearly, so in the obstacle's frame the robot
//! sweeps a segment, and its disc meets the obstacle iff that segment comes closer than the robot's
//! radius: the closed-form distances of [`crate::geometry`] decide, with no sampling in time.

use crate::geometry::{Shape, P2};

/// Clearance (workspace units) of the robot's disc of `radius` moving from `a` to `b` during `span`
/// seconds, against `shape` (where the obstacle is when the step starts) moving at `velocity`
/// (units per second): the distance from the shape to the relative segment a → b − velocity·span,
/// minus the radius. Negative when they overlap at some instant of the step.
pub fn swept_clearance(shape: &Shape, velocity: P2, a: P2, b: P2, span: f64, radius: f64) -> f64 {
    let rel_b = P2::new(b.x - velocity.x * span, b.y - velocity.y * span);
    shape.distance_to_segment(a, rel_b) - radius
}

/// Does the robot's disc of `radius` moving a → b during `span` seconds come nearer `shape`
/// (moving at `velocity`) than the segments' tolerance policy allows: nearer than radius − tol,
/// or, for a point robot (radius ≤ tol), deeper inside it than tol (where the clearance is 0)?
pub fn swept_blocks(
    shape: &Shape,
    velocity: P2,
    a: P2,
    b: P2,
    span: f64,
    radius: f64,
    tol: f64,
) -> bool {
    let rel_b = P2::new(b.x - velocity.x * span, b.y - velocity.y * span);
    shape.blocks_segment(a, rel_b, radius, tol, &mut Vec::new())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_crossing_obstacle_is_met_between_samples() {
        // The robot goes right while a unit square comes down across its line: at both ends of the
        // step they are apart, in between they overlap.
        let square = Shape::rect(P2::new(4.5, 2.0), P2::new(5.5, 3.0)).unwrap();
        let (a, b) = (P2::new(0.0, 0.0), P2::new(10.0, 0.0));
        let c = swept_clearance(&square, P2::new(0.0, -4.0), a, b, 1.0, 0.1);
        assert!(c < 0.0, "{c}");
        // Standing still, the same square stays 2 - 0.1 away.
        let still = swept_clearance(&square, P2::new(0.0, 0.0), a, a, 1.0, 0.1);
        assert!((still - (P2::new(4.5, 2.0).x.hypot(2.0) - 0.1)).abs() < 1e-12);
        // A point robot: clearance 0 where they meet, and blocked only when it goes inside.
        let v = P2::new(0.0, -4.0);
        assert_eq!(swept_clearance(&square, v, a, b, 1.0, 0.0), 0.0);
        assert!(swept_blocks(&square, v, a, b, 1.0, 0.0, 1e-9));
        assert!(!swept_blocks(
            &square,
            P2::new(0.0, 0.0),
            a,
            b,
            1.0,
            0.0,
            1e-9
        ));
    }
}
