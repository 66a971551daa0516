use super::*;
use crate::rng::Stream;
use parry2d_f64::math::Vector;
use parry2d_f64::query;
use parry2d_f64::shape::Segment;

pub(crate) fn env_with(obstacles: Vec<Shape>, r: f64) -> Environment {
    Environment::new([0.0, 0.0, 100.0, 100.0], obstacles, r).unwrap()
}

pub(crate) fn random_rects(n: usize, seed: u64) -> Vec<Shape> {
    let mut s = Stream::new(seed, 0, 0, 9);
    (0..n)
        .map(|_| {
            let x = s.range(0.0, 95.0);
            let y = s.range(0.0, 95.0);
            let w = s.range(0.5, 5.0);
            Shape::rect(P2::new(x, y), P2::new(x + w, y + w)).unwrap()
        })
        .collect()
}

#[test]
fn remembered_segment_tests_are_each_environment_s_own() {
    // Two environments in turn on one thread, the same segments asked of both, each twice:
    // every answer is the environment's own test, never the other's remembered one.
    let (one, two) = (
        env_with(random_rects(60, 1), 0.0),
        env_with(random_rects(60, 2), 0.5),
    );
    let mut s = Stream::new(4, 0, 0, 0);
    let segs: Vec<(P2, P2)> = (0..300)
        .map(|_| {
            let a = P2::new(s.range(0.0, 100.0), s.range(0.0, 100.0));
            (a, P2::new(s.range(0.0, 100.0), s.range(0.0, 100.0)))
        })
        .collect();
    let mut differ = 0;
    for _ in 0..2 {
        for &(a, b) in &segs {
            for env in [&one, &two] {
                assert_eq!(env.segment_free_seen(a, b), env.segment_free(a, b));
            }
            differ += usize::from(one.segment_free(a, b) != two.segment_free(a, b));
        }
    }
    assert!(differ > 20, "the environments barely differ: {differ}");
}

#[test]
fn bvh_and_linear_broad_phase_agree() {
    let obs = random_rects(200, 3);
    let with_tree = env_with(obs.clone(), 0.0);
    assert!(with_tree.broad.bvh().is_some());
    let mut s = Stream::new(4, 0, 0, 0);
    for _ in 0..2000 {
        let a = P2::new(s.range(0.0, 100.0), s.range(0.0, 100.0));
        let b = P2::new(s.range(0.0, 100.0), s.range(0.0, 100.0));
        let brute = (0..obs.len()).any(|k| with_tree.obstacle_blocks(k, a, b));
        assert_eq!(with_tree.segment_free(a, b), !brute);
    }
}

#[test]
fn grid_walk_agrees_with_brute_force_on_awkward_segments() {
    let obs = random_rects(1000, 8);
    let env = env_with(obs.clone(), 0.0);
    assert!(env.broad.grid.is_some());
    let brute_blocker = |a: P2, b: P2| {
        let mut best: Option<(f64, usize)> = None;
        for k in 0..obs.len() {
            if env.obstacle_blocks(k, a, b) {
                let d = env.broad.box_dist2(k, a);
                if best.map_or(true, |(bd, _)| d < bd) {
                    best = Some((d, k));
                }
            }
        }
        best.map(|(_, k)| k)
    };
    let mut s = Stream::new(9, 0, 0, 0);
    let cell = env.broad.grid.as_ref().unwrap().cell;
    for i in 0..4000 {
        let mut a = P2::new(s.range(0.0, 100.0), s.range(0.0, 100.0));
        let mut b = P2::new(s.range(0.0, 100.0), s.range(0.0, 100.0));
        match i % 4 {
            1 => b.y = a.y, // horizontal
            2 => b.x = a.x, // vertical
            3 => {
                // Through grid corners exactly: a diagonal from a cell corner.
                a = P2::new((a.x / cell).floor() * cell, (a.y / cell).floor() * cell);
                let d = s.range(1.0, 30.0);
                b = P2::new((a.x + d).min(100.0), (a.y + d).min(100.0));
            }
            _ => {}
        }
        let brute = (0..obs.len()).any(|k| env.obstacle_blocks(k, a, b));
        assert_eq!(env.segment_free(a, b), !brute, "{a:?} {b:?}");
        assert_eq!(env.blocking_obstacle(a, b), brute_blocker(a, b));
    }
}

#[test]
fn narrow_phase_agrees_with_parry_away_from_contact() {
    // parry's distance query is the independent judge; skip near-grazing cases.
    let shapes = vec![
        Shape::rect(P2::new(20.0, 20.0), P2::new(40.0, 50.0)).unwrap(),
        Shape::circle(P2::new(70.0, 30.0), 12.0).unwrap(),
        Shape::polygon(&[
            P2::new(50.0, 60.0),
            P2::new(80.0, 65.0),
            P2::new(60.0, 90.0),
        ])
        .unwrap(),
    ];
    for r in [0.0, 2.5] {
        let env = env_with(shapes.clone(), r);
        let mut s = Stream::new(5, 0, 0, 0);
        let mut checked = 0;
        for _ in 0..5000 {
            let a = env.clamp(P2::new(s.range(0.0, 100.0), s.range(0.0, 100.0)));
            let b = env.clamp(P2::new(s.range(0.0, 100.0), s.range(0.0, 100.0)));
            let seg = Segment::new(Vector::new(a.x, a.y), Vector::new(b.x, b.y));
            for k in 0..shapes.len() {
                let (pose, sh) = env.parry_shapes[k].as_ref().unwrap();
                let d = query::distance(&Pose2::IDENTITY, &seg, pose, sh.as_ref())
                    .unwrap()
                    .distance;
                if r == 0.0 {
                    if d > 1e-6 {
                        assert!(!env.obstacle_blocks(k, a, b));
                        checked += 1;
                    }
                } else if (d - r).abs() > 1e-6 {
                    assert_eq!(env.obstacle_blocks(k, a, b), d < r, "{a:?} {b:?} {k}");
                    checked += 1;
                }
            }
        }
        assert!(checked > 5000);
    }
}

#[test]
fn detour_vertices_are_free_and_endpoints_checked() {
    let env = env_with(
        vec![
            Shape::rect(P2::new(10.0, 10.0), P2::new(30.0, 30.0)).unwrap(),
            Shape::rect(P2::new(25.0, 25.0), P2::new(45.0, 45.0)).unwrap(),
        ],
        1.0,
    );
    // Corner (30,30)+ of the first square lies inside the second: dropped. The three others are
    // rounded (robot radius 1): six pieces each for a right angle at a 1% error bound.
    assert_eq!(env.obstacle_corners(0).len(), 18);
    for c in env.obstacle_corners(0) {
        assert!(env.point_free(c.p));
    }
    assert!(env
        .check_endpoint(P2::new(20.0, 20.0), "start")
        .unwrap_err()
        .contains("inside obstacle 0"));
    assert!(env
        .check_endpoint(P2::new(0.5, 50.0), "goal")
        .unwrap_err()
        .contains("outside the bounds"));
    assert!(env.check_endpoint(P2::new(5.0, 50.0), "goal").is_ok());
    let c = env.clearance(&[P2::new(5.0, 50.0), P2::new(5.0, 60.0)]);
    assert!((c - (((5.0f64).powi(2) + 20.0f64.powi(2)).sqrt() - 1.0)).abs() < 1e-9);
}
