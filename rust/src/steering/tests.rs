use super::*;
use crate::rng::Stream;

fn uniform(seed: u64, k: u64, _: u64, _: u64, j: u64) -> f64 {
    Stream::new(seed, k, j, 0).uniform()
}

fn pose(seed: u64, k: u64, side: f64) -> Pose {
    Pose {
        x: side * uniform(seed, k, 0, 0, 0),
        y: side * uniform(seed, k, 0, 0, 1),
        theta: TAU * uniform(seed, k, 0, 0, 2) - PI,
    }
}

fn same_pose(p: Pose, q: Pose, tol: f64) -> bool {
    let dh = rs_mod2pi(p.theta - q.theta).abs();
    (p.x - q.x).abs() <= tol && (p.y - q.y).abs() <= tol && dh.min(TAU - dh) <= tol
}

#[test]
fn every_path_ends_at_the_goal_pose_and_dubins_drives_forward() {
    for k in 0..20_000 {
        let (a, b) = (pose(1, 2 * k, 10.0), pose(1, 2 * k + 1, 10.0));
        let r = 0.5 + 2.0 * uniform(2, k, 0, 0, 0);
        let d = dubins(a, b, r);
        let rs = reeds_shepp(a, b, r);
        assert!(
            same_pose(d.pose_at(a, d.length()), b, 1e-9),
            "dubins {k}: {}",
            d.word(false)
        );
        assert!(
            same_pose(rs.pose_at(a, rs.length()), b, 1e-9),
            "rs {k}: {}",
            rs.word(true)
        );
        assert!(d.segments().iter().all(|s| s.length >= 0.0));
        // Reversing can only help; either way no shorter than the straight line.
        let line = (b.x - a.x).hypot(b.y - a.y);
        assert!(rs.length() <= d.length() * (1.0 + 1e-12) + 1e-12);
        assert!(rs.length() >= line * (1.0 - 1e-12) && d.length() >= line * (1.0 - 1e-12));
        // Every Dubins word that exists ends at the goal, and the shortest is the one chosen.
        for w in 0..6 {
            if let Some(p) = dubins_word(a, b, r, w) {
                assert!(
                    same_pose(p.pose_at(a, p.length()), b, 1e-9),
                    "word {w} of {k}"
                );
                assert!(p.length() >= d.length() - 1e-12);
            }
        }
    }
}

#[test]
fn reeds_shepp_is_symmetric_and_known_cases_hold() {
    for k in 0..5_000 {
        let (a, b) = (pose(3, 2 * k, 6.0), pose(3, 2 * k + 1, 6.0));
        let (ab, ba) = (reeds_shepp(a, b, 1.0), reeds_shepp(b, a, 1.0));
        assert!(
            (ab.length() - ba.length()).abs() <= 1e-9 * ab.length().max(1.0),
            "{k}"
        );
    }
    let o = Pose {
        x: 0.0,
        y: 0.0,
        theta: 0.0,
    };
    let ahead = Pose { x: 5.0, ..o };
    assert!((dubins(o, ahead, 1.0).length() - 5.0).abs() < 1e-12);
    assert!((reeds_shepp(o, Pose { x: -5.0, ..o }, 1.0).length() - 5.0).abs() < 1e-12);
    assert_eq!(reeds_shepp(o, Pose { x: -5.0, ..o }, 1.0).gear_changes(), 0);
    assert_eq!(dubins(o, o, 2.0).length(), 0.0);
    assert_eq!(reeds_shepp(o, o, 2.0).length(), 0.0);
    // A quarter turn on the circle: one arc of length r pi / 2.
    let quarter = Pose {
        x: 2.0,
        y: 2.0,
        theta: FRAC_PI_2,
    };
    let q = dubins(o, quarter, 2.0);
    assert!(
        (q.length() - PI).abs() < 1e-9,
        "{} {:?}",
        q.length(),
        q.segments()
    );
    // Beside, facing the same way, closer than 2r: Dubins needs a CCC loop or a long way round,
    // a car that may reverse does far better.
    let beside = Pose {
        x: 0.0,
        y: 0.5,
        theta: 0.0,
    };
    let d = dubins(o, beside, 1.0);
    let rs = reeds_shepp(o, beside, 1.0);
    assert!(
        rs.length() < 0.5 * d.length() && rs.gear_changes() >= 1,
        "{}",
        rs.word(true)
    );
}

#[test]
fn dubins_curves_ccc_cases() {
    // The CCC cases of the Dubins-Curves library's tests (AndrewWalker/Dubins-Curves):
    // 1 radius ahead, same heading, RLR exists (and ends at the goal); 10 radii ahead, LRL
    // does not (the circles are too far apart for a middle arc).
    let o = Pose {
        x: 0.0,
        y: 0.0,
        theta: 0.0,
    };
    let near = Pose { x: 1.0, ..o };
    let rlr = dubins_word(o, near, 1.0, 4).expect("RLR exists one radius ahead");
    assert_eq!(rlr.word(false), "RLR");
    assert!(same_pose(rlr.pose_at(o, rlr.length()), near, 1e-12));
    assert!(dubins_word(o, Pose { x: 10.0, ..o }, 1.0, 5).is_none());
    assert!((dubins(o, near, 1.0).length() - 1.0).abs() < 1e-12); // straight is shortest
                                                                  // A goal close behind, turned around: the shortest forward path is a CCC loop.
    let behind = Pose {
        x: -0.5,
        y: 0.0,
        theta: PI,
    };
    let d = dubins(o, behind, 1.0);
    let csc = (0..4)
        .filter_map(|w| dubins_word(o, behind, 1.0, w))
        .map(|p| p.length());
    assert!(d.length() <= csc.fold(f64::INFINITY, f64::min));
    assert!(same_pose(d.pose_at(o, d.length()), behind, 1e-9));
}

#[test]
fn samples_are_distinct_end_at_the_goal_and_advance() {
    let mut out = Vec::new();
    for k in 0..500 {
        let (a, b) = (pose(5, 2 * k, 8.0), pose(5, 2 * k + 1, 8.0));
        for path in [dubins(a, b, 1.0), reeds_shepp(a, b, 1.0)] {
            sample(&path, a, b, 0.05, &mut out);
            let last = out[out.len() - 1];
            assert_eq!([last[0], last[1], last[2]], [b.x, b.y, wrap(b.theta)]);
            for w in out.windows(2) {
                let gap = (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
                assert!(gap > 0.0 || w[1][2] != w[0][2], "a repeated row in {k}");
                assert!(gap <= 0.05 + 1e-9, "a gap of {gap} in {k}");
            }
        }
    }
}
