use super::*;
use crate::blocking::{hull, Lanes, Marks, Piece, Traffic};
use crate::geometry::Shape;
use crate::motion::Pace;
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

/// A disc piece's blocked departures in closed form are those of the golden-section search it
/// replaces: the same intervals to 1e-11 s on random legs, waits and windows
/// (where the two disagree on whether a leg is blocked at all, it grazes the disc: the least
/// clearance is within 1e-9 of the need, either way).
#[test]
fn a_disc_pieces_closed_form_matches_the_search() {
    let mut s = Stream::new(11, 0, 0, 0);
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * s.uniform();
    let mut both = 0;
    for case in 0..20_000 {
        let c = P2::new(u(0.0, 10.0), u(0.0, 10.0));
        let (appears, disappears) = match case % 4 {
            0 => (f64::NEG_INFINITY, f64::INFINITY),
            1 => (u(0.0, 5.0), f64::INFINITY),
            2 => (f64::NEG_INFINITY, u(0.0, 8.0)),
            _ => {
                let a = u(0.0, 5.0);
                (a, a + u(0.1, 5.0))
            }
        };
        let still = case % 7 == 0;
        let m = Mover {
            shape: Shape::circle(c, u(0.05, 1.5)).unwrap(),
            velocity: if still {
                P2::new(0.0, 0.0)
            } else {
                P2::new(u(-2.0, 2.0), u(-2.0, 2.0))
            },
            appears,
            disappears,
        };
        let piece = Piece::of(&m);
        let a = P2::new(u(0.0, 10.0), u(0.0, 10.0));
        let (b, span) = if case % 5 == 0 {
            (a, 0.0)
        } else {
            let b = P2::new(u(0.0, 10.0), u(0.0, 10.0));
            (b, dist(a, b) / u(0.5, 3.0))
        };
        let need = if case % 3 == 0 { 1e-9 } else { u(0.01, 0.6) };
        let (lo, hi) = (u(-2.0, 4.0), u(4.0, 12.0));
        let closed = piece.blocked(a, b, span, lo, hi, need);
        let searched = piece.blocked_by_search(a, b, span, (lo, hi), need);
        match (closed, searched) {
            (Some((c1, c2)), Some((s1, s2))) => {
                both += 1;
                assert!(
                    (c1 - s1).abs() <= 1e-11 && (c2 - s2).abs() <= 1e-11,
                    "case {case}: closed [{c1}, {c2}], searched [{s1}, {s2}]"
                );
            }
            (None, None) => {}
            (one, other) => {
                let least = (0..=4000)
                    .map(|k| lo + (hi - lo) * k as f64 / 4000.0)
                    .map(|t| piece.clearance(a, b, span, t))
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    (least - need).abs() <= 1e-6,
                    "case {case}: closed {one:?}, searched {other:?}, least clearance {least}"
                );
            }
        }
    }
    assert!(both > 1500, "too few blocked cases to say anything: {both}");
}

/// The exact test among the pieces a bucket query lists near a statically free leg's box (what
/// the search asks) is the exact test among all movers, for the leg and for the wait at its
/// start, for a disc and for a point robot (whose union with walls and other movers it includes).
#[test]
fn the_exact_test_among_the_near_pieces_is_the_exact_test() {
    let mut s = Stream::new(13, 0, 0, 0);
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * s.uniform();
    let walls = vec![
        Shape::rect(P2::new(3.0, 3.0), P2::new(4.0, 7.0)).unwrap(),
        Shape::rect(P2::new(6.0, 1.0), P2::new(7.0, 4.0)).unwrap(),
    ];
    let (mut blocked, mut checked) = (0, 0);
    for radius in [0.3, 0.0] {
        let env = Environment::new([0.0, 0.0, 10.0, 10.0], walls.clone(), radius).unwrap();
        let movers: Vec<Mover> = (0..40)
            .map(|k| {
                let c = P2::new(u(0.0, 10.0), u(0.0, 10.0));
                let appears = if k % 3 == 0 {
                    f64::NEG_INFINITY
                } else {
                    u(0.0, 5.0)
                };
                Mover {
                    shape: if k % 2 == 0 {
                        Shape::circle(c, u(0.2, 0.8)).unwrap()
                    } else {
                        Shape::rect(c, P2::new(c.x + u(0.2, 1.0), c.y + u(0.2, 1.0))).unwrap()
                    },
                    velocity: P2::new(u(-1.0, 1.0), u(-1.0, 1.0)),
                    appears,
                    disappears: appears.max(0.0) + u(1.0, 6.0),
                }
            })
            .collect();
        let lanes = Lanes::new(&movers, env.bounds, need(&env));
        let (mut marks, mut near) = (Marks::default(), Vec::new());
        marks.reset(lanes.pieces.len());
        for _ in 0..6000 {
            let (a, b) = (
                P2::new(u(0.0, 10.0), u(0.0, 10.0)),
                P2::new(u(0.0, 10.0), u(0.0, 10.0)),
            );
            let (t, span, wait) = (u(0.0, 8.0), dist(a, b) / u(0.5, 2.0), u(0.0, 3.0));
            if !env.segment_free(a, b) {
                continue; // the search asks only of legs it sees
            }
            let (lo, hi) = (
                P2::new(a.x.min(b.x), a.y.min(b.y)),
                P2::new(a.x.max(b.x), a.y.max(b.y)),
            );
            lanes.buckets.near(lo, hi, &mut marks, &mut near);
            for ((p, q), from, len) in [((a, b), t, span), ((a, a), t - wait, wait)] {
                let all = schedule::leg_free(&env, &movers, p, q, from, len);
                let among = schedule::leg_free_among(&env, &movers, &near, (p, q), from, len);
                assert_eq!(
                    all, among,
                    "r = {radius}: {p:?} → {q:?} at {from} for {len}"
                );
                checked += 1;
                blocked += usize::from(!all);
            }
        }
    }
    assert!(
        blocked > 1000 && checked - blocked > 1000,
        "{blocked} of {checked} blocked"
    );
}

/// The earliest arrival is no later than the best route through the same points, found by brute
/// force: every simple route from start to goal over six extra points in a walled room, each
/// timed along its waypoints (exact waits), among discs crossing it. It matches the best route
/// on most instances (below only where its path visits a point twice).
#[test]
fn the_earliest_arrival_is_no_later_than_any_route_through_its_points() {
    let mut s = Stream::new(17, 0, 0, 0);
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * s.uniform();
    let walls = vec![Shape::rect(P2::new(4.0, 2.5), P2::new(5.0, 5.5)).unwrap()];
    let env = Environment::new([0.0, 0.0, 9.0, 8.0], walls, 0.3).unwrap();
    let (start, goal) = (P2::new(1.0, 4.0), P2::new(8.0, 4.0));
    let (mut same, mut solved) = (0, 0);
    for case in 0..40 {
        let movers: Vec<Mover> = (0..5)
            .map(|_| {
                let t = u(0.0, 6.0);
                Mover {
                    shape: Shape::circle(P2::new(u(2.0, 7.0), u(-1.0, 0.0)), 0.4).unwrap(),
                    velocity: P2::new(u(-0.3, 0.3), u(0.6, 1.2)),
                    appears: t,
                    disappears: t + 12.0,
                }
            })
            .collect();
        let extra: Vec<P2> = (0..6).map(|_| P2::new(u(0.5, 8.5), u(0.5, 7.5))).collect();
        let pace = Pace {
            speed: 1.0,
            wait_step: 0.0,
            max_wait: 60.0,
            stay: false,
        };
        let traffic = Traffic::new(movers.clone(), 0.0, pace);
        let found = earliest(
            &env,
            &movers,
            (start, goal),
            (&extra, false),
            (0.0, 1.0, 500.0),
            false,
            &never,
        )
        .unwrap();
        // Every simple route start → (a sequence of distinct extra points) → goal.
        let mut best = f64::INFINITY;
        let mut route = vec![start];
        fn routes(
            route: &mut Vec<P2>,
            extra: &[P2],
            used: u32,
            goal: P2,
            each: &mut dyn FnMut(&[P2]),
        ) {
            route.push(goal);
            each(route);
            route.pop();
            for (i, &p) in extra.iter().enumerate() {
                if used & (1 << i) == 0 {
                    route.push(p);
                    routes(route, extra, used | (1 << i), goal, each);
                    route.pop();
                }
            }
        }
        let free: Vec<P2> = extra
            .iter()
            .copied()
            .filter(|&p| env.point_free(p))
            .collect();
        routes(&mut route, &free, 0, goal, &mut |r| {
            if let Some(t) = time_path(&env, &traffic, r, 0.0) {
                best = best.min(t.arrival());
            }
        });
        match found {
            None => assert!(
                !best.is_finite(),
                "case {case}: no path, a route arrives at {best}"
            ),
            Some(t) => {
                solved += 1;
                let a = t.arrival();
                assert!(
                    a <= best + 1e-9,
                    "case {case}: earliest {a}, a route {best}"
                );
                same += usize::from((a - best).abs() <= 1e-9);
            }
        }
    }
    assert!(
        solved >= 30 && same * 10 >= solved * 9,
        "{same} of {solved} match"
    );
}
