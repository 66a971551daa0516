use super::*;
use crate::geometry::Shape;

fn env() -> Environment {
    Environment::new(
        [0.0, 0.0, 100.0, 100.0],
        vec![Shape::rect(P2::new(40.0, 0.0), P2::new(60.0, 60.0)).unwrap()],
        0.0,
    )
    .unwrap()
}

#[test]
fn remembered_drive_costs_are_the_plain_ones() {
    // The same paths asked of two environments in turn, twice each, with and without
    // headings: every remembered cost is the environment's own plain smoothing, to the bit.
    use crate::rng::Stream;
    let squares = |seed: u64| {
        let mut st = Stream::new(seed, 0, 0, 0);
        (0..25)
            .map(|_| {
                let (x, y) = (st.range(10.0, 85.0), st.range(10.0, 85.0));
                Shape::rect(P2::new(x, y), P2::new(x + 6.0, y + 6.0)).unwrap()
            })
            .collect::<Vec<_>>()
    };
    let b = [0.0, 0.0, 100.0, 100.0];
    let one = Environment::new(b, squares(1), 0.0).unwrap();
    let two = Environment::new(b, squares(2), 1.0).unwrap();
    let mut st = Stream::new(7, 0, 0, 0);
    let paths: Vec<Vec<P2>> = (0..60)
        .map(|_| {
            (0..5)
                .map(|_| P2::new(st.range(2.0, 98.0), st.range(2.0, 98.0)))
                .collect()
        })
        .collect();
    let mut failing = 0;
    for _ in 0..2 {
        for p in &paths {
            for env in [&one, &two] {
                for h in [None, Some(0.5)] {
                    let plain = drive_cost_plain(env, p, 4.0, h, h, None);
                    let kept = drive_cost(env, p, 4.0, h, h, None);
                    assert_eq!((kept.0.to_bits(), kept.1), (plain.0.to_bits(), plain.1));
                    failing += usize::from(plain.1 > 0);
                }
            }
        }
    }
    assert!(failing > 0, "no path had a corner to keep sharp");
}

#[test]
fn open_corners_are_filleted_g1_and_tight_ones_pushed_out() {
    let e = env();
    // Around the wall's top corner (60, 60) the taut path's fillet would cut the wall.
    let path = [
        P2::new(10.0, 10.0),
        P2::new(40.0, 60.0),
        P2::new(60.0, 60.0),
        P2::new(90.0, 10.0),
    ];
    let s = smooth(&e, &path, 5.0, None, None);
    assert!(s.feasible && s.spot_turns.is_empty(), "{s:?}");
    assert!(s.pushed + s.merged >= 1, "{s:?}");
    assert_eq!(s.max_curvature(), 0.2);
    // G1: each piece starts where the previous ends, in its direction.
    let rows = sample(&s.pieces, 0.5);
    for w in s.pieces.windows(2) {
        let end = match w[0] {
            Piece::Line { b, .. } => b,
            Piece::Arc(a) => a.end_point(),
        };
        let begin = match w[1] {
            Piece::Line { a, .. } => a,
            Piece::Arc(a) => a.start_point(),
        };
        assert!(dist(end, begin) < 1e-9);
    }
    for w in rows.windows(2) {
        let dh = crate::arc::turn(w[0][2], w[1][2]).abs();
        assert!(dh < 0.2, "{w:?}");
    }
    assert!(s.length() > 0.0 && s.clearance(&e) > 0.0);
}

#[test]
fn a_reversal_is_a_turn_on_the_spot() {
    let e = env();
    let path = [
        P2::new(10.0, 80.0),
        P2::new(30.0, 80.0),
        P2::new(10.0, 80.0 + 1e-12),
    ];
    let s = smooth(&e, &path, 5.0, None, None);
    assert_eq!(s.spot_turns, vec![1]);
    assert_eq!(s.max_curvature(), f64::INFINITY);
}

#[test]
fn headings_are_met_by_an_arc_and_a_tangent_line() {
    let e = env();
    let path = [P2::new(10.0, 80.0), P2::new(90.0, 80.0)];
    let s = smooth(&e, &path, 5.0, Some(PI / 2.0), Some(-PI / 2.0));
    assert_eq!(s.heading_failed, 0);
    let rows = sample(&s.pieces, 0.25);
    assert!((rows[0][2] - PI / 2.0).abs() < 1e-9);
    let last = rows[rows.len() - 1];
    assert!(crate::arc::turn(last[2], -PI / 2.0).abs() < 1e-9);
    assert!((last[0] - 90.0).abs() < 1e-9 && (last[1] - 80.0).abs() < 1e-9);
    assert!(s.feasible);
}
