use super::*;
use crate::blocking::{hull, Piece};
use crate::geometry::Shape;
use crate::rng::Stream;

/// A U of side 2 (non-convex: its hull is its box).
fn u_polygon() -> [P2; 8] {
    [
        P2::new(0.0, 0.0),
        P2::new(2.0, 0.0),
        P2::new(2.0, 2.0),
        P2::new(1.5, 2.0),
        P2::new(1.5, 0.5),
        P2::new(0.5, 0.5),
        P2::new(0.5, 2.0),
        P2::new(0.0, 2.0),
    ]
}

/// Random pieces (discs, rectangles, a non-convex polygon as its hull) and legs: every
/// departure at which the exact swept test blocks lies in the piece's interval (a scan of
/// 10 s in steps of 1 ms).
#[test]
fn the_intervals_hold_every_departure_the_exact_test_blocks() {
    let mut s = Stream::new(7, 0, 0, 0);
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * s.uniform();
    let (radius, tol) = (0.3, 1e-9);
    let u_shape = u_polygon();
    let mut checked = 0;
    for case in 0..300 {
        let c = P2::new(u(0.0, 10.0), u(0.0, 10.0));
        let shape = match case % 3 {
            0 => Shape::circle(c, u(0.2, 1.5)).unwrap(),
            1 => Shape::rect(c, P2::new(c.x + u(0.2, 2.0), c.y + u(0.2, 2.0))).unwrap(),
            _ => Shape::polygon(&u_shape.map(|p| P2::new(p.x + c.x, p.y + c.y))).unwrap(),
        };
        let (appears, disappears) = if case % 2 == 0 {
            (f64::NEG_INFINITY, f64::INFINITY)
        } else {
            let a = u(0.0, 5.0);
            (a, a + u(0.5, 5.0))
        };
        let m = Mover {
            shape,
            velocity: P2::new(u(-2.0, 2.0), u(-2.0, 2.0)),
            appears,
            disappears,
        };
        let piece = Piece::of(&m);
        let (a, b) = (
            P2::new(u(0.0, 10.0), u(0.0, 10.0)),
            P2::new(u(0.0, 10.0), u(0.0, 10.0)),
        );
        let span = if case % 5 == 0 {
            0.0
        } else {
            dist(a, b) / u(0.5, 3.0)
        };
        let b = if span == 0.0 { a } else { b };
        let iv = piece.blocked(a, b, span, 0.0, 10.0, radius);
        for k in 0..=10_000 {
            let tau = k as f64 * 1e-3;
            let hit = m.blocks(a, b, tau, span, radius, tol);
            match iv {
                None => assert!(!hit, "case {case}: blocked at {tau} with no interval"),
                Some((t1, t2)) => {
                    if hit {
                        assert!(
                            t1 <= tau && tau <= t2,
                            "case {case}: {tau} outside [{t1}, {t2}]"
                        );
                        checked += 1;
                    }
                }
            }
        }
    }
    assert!(
        checked > 10_000,
        "too few blocked departures to say anything: {checked}"
    );
}

/// Segment tests remembered or not (a search past its memory budget): the same path.
#[test]
fn forgetting_segment_tests_changes_no_answer() {
    let obstacles = (0..12)
        .map(|k| {
            let (x, y) = (1.0 + 1.5 * (k % 4) as f64, 1.0 + 2.5 * (k / 4) as f64);
            Shape::rect(P2::new(x, y), P2::new(x + 0.8, y + 1.2)).unwrap()
        })
        .collect();
    let env = Environment::new([0.0, 0.0, 8.0, 8.0], obstacles, 0.1).unwrap();
    let movers: Vec<Mover> = (0..6)
        .map(|k| Mover {
            shape: Shape::circle(P2::new(0.5 + k as f64, 0.3), 0.3).unwrap(),
            velocity: P2::new(0.0, 0.8),
            appears: 0.0,
            disappears: 10.0,
        })
        .collect();
    let (a, b) = (P2::new(0.3, 4.0), P2::new(7.7, 4.2));
    let run = |budget: usize| {
        let mut s = Sipp::new(&env, &movers, (a, b), (&[], true), 1.0, 100.0);
        s.seen_budget = budget;
        s.search(0.0, &|| false).flatten()
    };
    let (kept, forgot) = (run(SEEN_BYTES), run(0));
    assert!(kept.is_some());
    assert_eq!(kept, forgot);
}

#[test]
fn the_hull_of_a_u_is_its_box() {
    let pts = u_polygon();
    let h = hull(&pts);
    assert_eq!(h.len(), 4);
    for p in [P2::new(0.0, 0.0), P2::new(2.0, 2.0)] {
        assert!(h.contains(&p));
    }
}
