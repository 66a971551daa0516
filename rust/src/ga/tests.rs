use super::*;
use crate::config::never;
use crate::geometry::Shape;

/// A fresh run (shadows `super::run`, which takes a `Problem`).
fn run(e: &Environment, start: P2, goal: P2, method: Method, cfg: &Config, seed: u64) -> RunResult {
    super::run(
        &Problem {
            env: e,
            start,
            goal,
            method,
            cfg,
            seed,
            drive: None,
            traffic: None,
            interrupt: None,
        },
        None,
    )
}

fn env() -> Environment {
    Environment::new(
        [0.0, 0.0, 500.0, 500.0],
        vec![
            Shape::rect(P2::new(150.0, 150.0), P2::new(250.0, 250.0)).unwrap(),
            Shape::rect(P2::new(300.0, 280.0), P2::new(380.0, 360.0)).unwrap(),
            Shape::circle(P2::new(120.0, 330.0), 40.0).unwrap(),
        ],
        0.0,
    )
    .unwrap()
}

/// Ours's seed from s to g (the roadmap's path), with its canonical length and turning.
fn seed_of(e: &Environment, s: P2, g: P2) -> (Vec<P2>, f64, f64) {
    let mut seed = vec![s];
    seed.extend(roadmap_path_until(e, s, g, &never).unwrap());
    seed.push(g);
    let (length, turning) = canonical_length_turning(&seed, e.tol);
    (seed, length, turning)
}

#[test]
fn ours_generation_zero_is_via_corner_chromosomes_feasible_without_repairs() {
    // A lattice of squares, rows offset: many routes within VIA_SLACK of the shortest.
    let squares = (0..16).map(|k| {
        let (i, j) = ((k % 4) as f64, (k / 4) as f64);
        let lo = P2::new(60.0 + 100.0 * i + 25.0 * j, 60.0 + 100.0 * j);
        Shape::rect(lo, P2::new(lo.x + 45.0, lo.y + 45.0)).unwrap()
    });
    let e = Environment::new([0.0, 0.0, 500.0, 500.0], squares.collect(), 0.0).unwrap();
    let cfg = Config {
        max_generations: 0,
        ..Config::default()
    };
    let mut checked = 0;
    for (s, g) in [
        (P2::new(20.0, 20.0), P2::new(480.0, 480.0)),
        (P2::new(130.0, 20.0), P2::new(300.0, 490.0)),
        (P2::new(10.0, 300.0), P2::new(490.0, 310.0)),
    ] {
        let p = Problem {
            env: &e,
            start: s,
            goal: g,
            method: Method::Ours,
            cfg: &cfg,
            seed: 0,
            drive: None,
            traffic: None,
            interrupt: None,
        };
        let (seeded, _) = roadmap_seeds(&p, Instant::now());
        let shortest = path_length(&seeded[0]);
        let n = cfg.population_size - seeded.len();
        let via = via_chromosomes(&p, &seeded, Instant::now());
        assert!(via.len() <= n);
        if via.is_empty() {
            continue; // no other route within VIA_SLACK: generation 0 is walks, as proposed's
        }
        for (k, path) in via.iter().enumerate() {
            assert_eq!((path[0], *path.last().unwrap()), (s, g));
            assert_eq!(e.count_infeasible(path), 0, "{path:?}");
            let length = path_length(path);
            assert!(length <= (1.0 + VIA_SLACK) * shortest * (1.0 + 1e-12));
            assert!(length >= shortest * (1.0 - 1e-12));
            assert!(!seeded.contains(path) && !via[..k].contains(path));
            if k > 0 {
                // Shortest first (the lengths summed from either end, to rounding).
                assert!(path_length(&via[k - 1]) <= length * (1.0 + 1e-12));
            }
        }
        // Generation 0: the seeds, then the via chromosomes in turn.
        let r = super::run(&p, None);
        assert_eq!(r.generations, 0);
        for (i, path) in r.population.iter().enumerate() {
            let want = match seeded.get(i) {
                Some(seed) => seed,
                None => &via[(i - seeded.len()) % via.len()],
            };
            assert_eq!(path, want);
        }
        checked += via.len();
    }
    assert!(checked >= 20, "{checked} via chromosomes");
}

#[test]
fn ours_weighs_turning_at_the_query_s_scale() {
    let w = [1.0, 0.02, 10.0, 1.0];
    // A query half the diagonal long, straight: turning weighs half; length, feasibility and
    // clearance keep their weights.
    assert_eq!(
        query_weights(&w, 50.0, 0.0, 100.0),
        Some([1.0, 0.01, 10.0, 1.0])
    );
    // Turning π in all: capped at TRADE_MAX·π·λ·L*/(D·turning) = 0.0025.
    let capped = query_weights(&w, 50.0, PI, 100.0).unwrap();
    assert!((capped[1] - TRADE_MAX * 0.5).abs() < 1e-15, "{capped:?}");
    assert_eq!([capped[0], capped[2], capped[3]], [1.0, 10.0, 1.0]);
    // As long as the diagonal or longer and straight, or no seed: Eq. 1 as given.
    for shortest in [100.0, 150.0, f64::INFINITY, f64::NAN, 0.0] {
        assert_eq!(query_weights(&w, shortest, 0.0, 100.0), None);
    }
    // Without a length weight there is nothing to cap against.
    assert_eq!(
        query_weights(&[0.0, 0.02, 10.0, 1.0], 150.0, PI, 100.0),
        None
    );
    // The run costs with them: its best's cost is Eq. 1 under the scaled weights.
    let e = env();
    let cfg = Config::default();
    let (s, g) = (P2::new(100.0, 100.0), P2::new(300.0, 300.0));
    let r = run(&e, s, g, Method::Ours, &cfg, 3);
    assert!(r.total_turning > 0.1 && r.seed_length < e.diag);
    let (_, length, turning) = seed_of(&e, s, g);
    assert_eq!(length, r.seed_length);
    let scaled = query_weights(&cfg.weights, length, turning, e.diag).unwrap();
    assert_eq!(r.cost, cost(&e, &Costing::plain(scaled), &r.path));
}

#[test]
fn the_kept_wide_workspace_answers_as_a_fresh_one() {
    // Ours's second seed reads `Environment::wide`, built once and kept with its edge cache:
    // every query answers as on a workspace built afresh for it (the plain computation).
    let mut st = Stream::new(11, 0, 0, 0);
    let squares: Vec<Shape> = (0..60)
        .map(|_| {
            let (x, y) = (st.range(40.0, 440.0), st.range(40.0, 440.0));
            Shape::rect(P2::new(x, y), P2::new(x + 15.0, y + 15.0)).unwrap()
        })
        .collect();
    let b = [0.0, 0.0, 500.0, 500.0];
    let e = Environment::with_clearances(b, squares.clone(), 2.0, 0.0, 6.0).unwrap();
    let kept = e.wide().unwrap();
    assert!(std::ptr::eq(kept, e.wide().unwrap())); // built once
    for _ in 0..40 {
        let s = P2::new(st.range(5.0, 495.0), st.range(5.0, 495.0));
        let g = P2::new(st.range(5.0, 495.0), st.range(5.0, 495.0));
        if !(kept.point_free(s) && kept.point_free(g)) {
            continue;
        }
        let fresh = Environment::with_clearances(b, squares.clone(), 2.0, 6.0, 0.0).unwrap();
        let a = roadmap_path_until(kept, s, g, &never);
        assert_eq!(
            a,
            roadmap_path_until(&fresh, s, g, &never),
            "{s:?} -> {g:?}"
        );
    }
}

#[test]
fn ours_trades_at_most_trade_max_of_the_shortest_length() {
    // Weights that would buy much length for less turning (Eq. 1's λ/D on a large map): the
    // cap still holds ours to TRADE_MAX over its seed.
    let mut st = Stream::new(8, 0, 0, 0);
    let squares = (0..80).map(|_| {
        let (x, y) = (st.range(60.0, 430.0), st.range(60.0, 430.0));
        Shape::rect(P2::new(x, y), P2::new(x + 12.0, y + 12.0)).unwrap()
    });
    let e = Environment::new([0.0, 0.0, 500.0, 500.0], squares.collect(), 0.0).unwrap();
    let cfg = Config {
        weights: [1.0, 20.0, 10.0, 1.0],
        ..Config::default()
    };
    let mut traded = 0;
    for (k, (s, g)) in [
        ((20.0, 20.0), (480.0, 480.0)),
        ((20.0, 250.0), (480.0, 260.0)),
        ((250.0, 20.0), (240.0, 480.0)),
        ((20.0, 480.0), (480.0, 20.0)),
    ]
    .into_iter()
    .enumerate()
    {
        let (s, g) = (P2::new(s.0, s.1), P2::new(g.0, g.1));
        let r = run(&e, s, g, Method::Ours, &cfg, k as u64);
        assert_eq!(r.infeasible_segments, 0);
        assert!(
            r.length <= (1.0 + TRADE_MAX) * r.seed_length,
            "{k}: {} vs seed {}",
            r.length,
            r.seed_length
        );
        // The mechanism: a path that does not turn at all but is TRADE_MAX longer than the
        // seed costs more than the seed under the capped weights, less without the cap.
        let (seed, length, turning) = seed_of(&e, s, g);
        let w = query_weights(&cfg.weights, length, turning, e.diag).unwrap();
        let far = (1.0 + TRADE_MAX) * (1.0 + 1e-6) * length;
        let eq1 = |w: &[f64; 4], l: f64, t: f64| crate::fitness::combine(w, l, t, 0, e.diag);
        assert!(eq1(&w, far, 0.0) > eq1(&w, length, turning), "{k}");
        assert_eq!(
            cost(&e, &Costing::plain(w), &seed),
            eq1(&w, length, turning)
        );
        let mut uncapped = cfg.weights;
        uncapped[1] *= length / e.diag;
        if turning > 0.1 {
            traded += 1;
            assert!(
                eq1(&uncapped, far, 0.0) < eq1(&uncapped, length, turning),
                "{k}"
            );
        }
    }
    assert!(traded >= 2, "too few seeds turn to exercise the cap");
}

#[test]
fn proposed_finds_a_feasible_short_path() {
    let e = env();
    let cfg = Config::default();
    let r = run(
        &e,
        P2::new(50.0, 50.0),
        P2::new(450.0, 450.0),
        Method::Proposed,
        &cfg,
        1,
    );
    assert_eq!(r.infeasible_segments, 0);
    assert_ne!(r.status, Status::NoFeasiblePath);
    // The straight line is blocked by the first square; the detour is a few percent longer.
    let straight = (2.0f64).sqrt() * 400.0;
    assert!(
        r.length > straight && r.length < 1.05 * straight,
        "{}",
        r.length
    );
    assert_eq!(r.best_history.len(), r.generations + 1);
    assert!(
        r.best_history.windows(2).all(|w| w[1] <= w[0]),
        "elitism keeps the best"
    );
}

#[test]
fn runs_are_reproducible_and_thread_independent() {
    let e = env();
    let cfg = Config {
        max_generations: 30,
        ..Config::default()
    };
    for method in [Method::Proposed, Method::Traditional] {
        let a = run(
            &e,
            P2::new(50.0, 50.0),
            P2::new(450.0, 450.0),
            method,
            &cfg,
            7,
        );
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let b = pool.install(|| {
            run(
                &e,
                P2::new(50.0, 50.0),
                P2::new(450.0, 450.0),
                method,
                &cfg,
                7,
            )
        });
        assert_eq!(a.path, b.path);
        assert_eq!(a.best_history, b.best_history);
        assert_eq!(a.mutations, b.mutations);
    }
}

#[test]
fn enclosed_goal_reports_no_feasible_path() {
    let e = Environment::new(
        [0.0, 0.0, 100.0, 100.0],
        vec![
            Shape::polygon(&[
                P2::new(60.0, 60.0),
                P2::new(90.0, 60.0),
                P2::new(90.0, 90.0),
                P2::new(60.0, 90.0),
                P2::new(60.0, 80.0),
                P2::new(80.0, 80.0),
                P2::new(80.0, 70.0),
                P2::new(60.0, 70.0),
            ])
            .unwrap(),
            Shape::rect(P2::new(50.0, 69.0), P2::new(61.0, 81.0)).unwrap(),
        ],
        0.0,
    )
    .unwrap();
    let cfg = Config {
        max_generations: 20,
        ..Config::default()
    };
    let r = run(
        &e,
        P2::new(10.0, 10.0),
        P2::new(70.0, 75.0),
        Method::Proposed,
        &cfg,
        0,
    );
    assert_eq!(r.status, Status::NoFeasiblePath);
    assert!(r.infeasible_segments > 0);
}

#[test]
fn a_problem_is_checked_where_it_is_made() {
    let e = Environment::new(
        [0.0, 0.0, 10.0, 10.0],
        vec![Shape::rect(P2::new(4.0, 4.0), P2::new(6.0, 6.0)).unwrap()],
        0.0,
    )
    .unwrap();
    let cfg = Config::default();
    let ends = (P2::new(1.0, 1.0), P2::new(9.0, 9.0));
    let new = |ends, cfg, drive| Problem::new(&e, ends, Method::Proposed, cfg, 0, (drive, None));
    assert!(new(ends, &cfg, None).is_ok());
    let inside = new((P2::new(5.0, 5.0), ends.1), &cfg, None).err().unwrap();
    assert!(inside.starts_with("start"), "{inside}");
    let outside = new((ends.0, P2::new(11.0, 9.0)), &cfg, None).err().unwrap();
    assert!(outside.starts_with("goal"), "{outside}");
    let bad = Config {
        population_size: 0,
        ..Config::default()
    };
    let refused = new(ends, &bad, None).err().unwrap();
    assert!(refused.contains("population_size"), "{refused}");
    // An environment built for a turning radius the config does not ask for.
    let drive = crate::config::Drive::new(2.0, None, None).unwrap();
    let mismatch = new(ends, &cfg, drive).err().unwrap();
    assert!(mismatch.starts_with("min_turn_radius"), "{mismatch}");
}
