use super::*;
use crate::rng::Stream;
use crate::steering::reeds_shepp;

/// Every candidate's pieces start at the start pose, join with continuous robot headings,
/// and end at the goal pose; the shortest is the one `reeds_shepp` gives.
#[test]
fn steering_pieces_join_and_end_at_the_goal() {
    let mut s = Stream::new(3, 0, 0, 0);
    let (mut all, mut pieces) = (Vec::new(), Vec::new());
    for _ in 0..2000 {
        let a = Pose {
            x: s.range(-5.0, 5.0),
            y: s.range(-5.0, 5.0),
            theta: s.range(-PI, PI),
        };
        let b = Pose {
            x: s.range(-5.0, 5.0),
            y: s.range(-5.0, 5.0),
            theta: s.range(-PI, PI),
        };
        let r = s.range(0.3, 2.0);
        reeds_shepp_all(a, b, r, &mut all);
        assert!(!all.is_empty());
        let best = all.iter().map(|p| p.length()).fold(f64::INFINITY, f64::min);
        assert!((best - reeds_shepp(a, b, r).length()).abs() < 1e-9 * (1.0 + best));
        for path in &all {
            pieces.clear();
            steer_pieces(path, a, &mut pieces);
            let first = pieces[0].0.start();
            assert!(dist(first, P2::new(a.x, a.y)) < 1e-9);
            assert!(turn(robot_headings(&pieces[0]).0, a.theta).abs() < 1e-9);
            for w in pieces.windows(2) {
                assert!(dist(w[0].0.end(), w[1].0.start()) < 1e-9);
                let jump = turn(robot_headings(&w[0]).1, robot_headings(&w[1]).0);
                assert!(jump.abs() < 1e-9, "{path:?}");
            }
            let (last, h) = (
                pieces.last().unwrap(),
                robot_headings(pieces.last().unwrap()).1,
            );
            assert!(dist(last.0.end(), P2::new(b.x, b.y)) < 1e-8 * (1.0 + path.length()));
            assert!(turn(h, b.theta).abs() < 1e-8, "{path:?}");
            assert!(
                (pieces.iter().map(|p| p.0.length()).sum::<f64>() - path.length()).abs()
                    < 1e-9 * (1.0 + path.length())
            );
        }
    }
}

/// A piece cut from a point to its end (the far bound infinite, as for an anchor at T) keeps
/// its end point exactly where it was.
#[test]
fn parts_to_the_end_keep_the_end() {
    let line = (
        Piece::Line {
            a: P2::new(0.0, 0.0),
            b: P2::new(3.0, 4.0),
        },
        1,
    );
    let arc = (
        Piece::Arc(Arc {
            center: P2::new(0.0, 0.0),
            radius: 2.0,
            start: 0.0,
            sweep: 1.0,
        }),
        -1,
    );
    for piece in [line, arc] {
        let (p, g) = part(piece, 0.5, f64::INFINITY).unwrap();
        assert!(dist(p.end(), piece.0.end()) < 1e-12 && g == piece.1);
        assert!((p.length() - (piece.0.length() - 0.5)).abs() < 1e-12);
        assert!(part(piece, 0.5, 0.5).is_none());
    }
}

/// A bay to back into (walls either side of x in [bx, bx + 1.2], y >= 4) from a pose
/// south-west of it: a straight path S to T, its breaks mended, with and without the cusp
/// search. Moved cusps never cost more, keep the path joined and its end poses, and are free.
#[test]
fn moved_cusps_cost_less_and_keep_the_path_joined() {
    use crate::geometry::Shape;
    let mut s = Stream::new(5, 0, 0, 0);
    let rev = Reverse::new(2.0, 1.0, 0.0).unwrap();
    let (mut better, mut mended, mut least) = (0, 0, f64::INFINITY);
    for _ in 0..30 {
        let bx = s.range(4.0, 5.0);
        let wall = |x0: f64, x1: f64, y0: f64| Shape::rect(P2::new(x0, y0), P2::new(x1, 10.0));
        let obstacles = vec![
            wall(0.0, bx, 4.0).unwrap(),
            wall(bx + 1.2, 10.0, 4.0).unwrap(),
            wall(bx, bx + 1.2, 7.0).unwrap(),
        ];
        let env = Environment::new([0.0, 0.0, 10.0, 10.0], obstacles, 0.3).unwrap();
        let (a, t) = (
            P2::new(s.range(0.8, 2.0), s.range(1.5, 2.5)),
            P2::new(bx + 0.6, 6.0),
        );
        let (sh, gh) = (s.range(-0.3, 0.3), -FRAC_PI_2);
        let turn_at = P2::new(t.x, s.range(2.5, 3.5));
        let straight = vec![
            (Piece::Line { a, b: turn_at }, 1),
            (Piece::Line { a: turn_at, b: t }, 1),
        ];
        let ends = (Some(sh), Some(gh));
        let run = |refine| {
            let effort = Effort { refine, ..THOROUGH };
            mend_breaks(
                &env,
                straight.clone(),
                1.0,
                Some(&rev),
                ends,
                (effort, &|| false),
            )
        };
        let (before, after) = (run(false), run(true));
        let cost = |p: &[Geared]| path_cost(p, &rev).unwrap();
        let last = before.last().unwrap();
        if turn(robot_headings(last).1, gh).abs() > 1e-6 {
            continue; // no mend found: nothing to move
        }
        mended += 1;
        assert!(cost(&after) <= cost(&before) + 1e-12);
        better += usize::from(cost(&after) < cost(&before) - 1e-6);
        least = least.min(cost(&before) - cost(&after));
        assert!(dist(after[0].0.start(), a) < 1e-9);
        assert!(turn(robot_headings(&after[0]).0, sh).abs() < 1e-9);
        let last = after.last().unwrap();
        assert!(dist(last.0.end(), t) < 1e-6 && turn(robot_headings(last).1, gh).abs() < 1e-6);
        for w in after.windows(2) {
            assert!(dist(w[0].0.end(), w[1].0.start()) < 1e-6);
            assert!(turn(robot_headings(&w[0]).1, robot_headings(&w[1]).0).abs() < 1e-6);
        }
        assert!(after.iter().all(|(p, g)| env.piece_free(p, *g < 0)));
    }
    // (All 30 are mended, and the cusp search takes 0.21 units off each at the least.)
    assert!(
        mended >= 25 && better >= 25 && least > 0.1,
        "{mended} mended, {better} better, by {least} at the least"
    );
}

#[test]
fn short_backward_runs_are_refused() {
    let line = |x: f64, g: i8| {
        (
            Piece::Line {
                a: P2::new(0.0, 0.0),
                b: P2::new(x, 0.0),
            },
            g,
        )
    };
    let pieces = [
        line(2.0, 1),
        line(0.2, -1),
        line(0.4, -1),
        line(1.0, 1),
        line(0.7, -1),
    ];
    assert!(long_enough(&pieces, 0.6));
    assert!(!long_enough(&pieces, 0.61));
    assert!(!long_enough(&pieces[..4], 0.61) && long_enough(&pieces[..4], 0.6));
}
