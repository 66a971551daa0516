use super::*;
use crate::dominance::plain_fronts;
use crate::geometry::Shape;

#[test]
fn sequential_search_gives_the_fronts_of_fast_non_dominated_sorting() {
    let mut s = Stream::new(7, 0, 0, 0);
    for trial in 0..300 {
        let n = 1 + s.below(60);
        // Coarse values: many ties and exact duplicates; some infeasible members.
        let levels = 1 + s.below(6);
        let pool: Vec<Scored> = (0..n)
            .map(|_| Scored {
                path: Vec::new(),
                f: [0, 1, 2].map(|_| s.below(levels) as f64),
                violation: if s.below(4) == 0 { s.below(3) } else { 0 },
            })
            .collect();
        for objectives in [&[0usize, 1, 2][..], &[0, 2], &[1]] {
            assert_eq!(
                non_dominated_fronts(&pool, objectives),
                plain_fronts(&pool, objectives),
                "trial {trial}"
            );
        }
    }
}

fn env() -> Environment {
    Environment::new(
        [0.0, 0.0, 100.0, 100.0],
        vec![
            Shape::rect(P2::new(30.0, 30.0), P2::new(50.0, 70.0)).unwrap(),
            Shape::rect(P2::new(60.0, 10.0), P2::new(75.0, 45.0)).unwrap(),
            Shape::circle(P2::new(70.0, 75.0), 8.0).unwrap(),
        ],
        0.0,
    )
    .unwrap()
}

fn options() -> ParetoOptions {
    let names: Vec<String> = OBJECTIVES.iter().map(|s| s.to_string()).collect();
    ParetoOptions::new(&names, None, CLEARANCE_LEVELS, [0.0, 0.0, 100.0, 100.0]).unwrap()
}

fn run_on(e: &Environment, cfg: &Config, seed: u64) -> ParetoRun {
    let o = options();
    run(&ParetoProblem {
        env: e,
        start: P2::new(5.0, 50.0),
        goal: P2::new(95.0, 50.0),
        cfg,
        options: &o,
        seed,
        interrupt: None,
    })
}

#[test]
fn the_front_is_feasible_non_dominated_and_holds_the_shortest_path() {
    let e = env();
    let cfg = Config {
        population_size: 40,
        max_generations: 30,
        ..Config::default()
    };
    let r = run_on(&e, &cfg, 3);
    assert!(r.front.len() >= 3, "{}", r.front.len());
    let all = [0, 1, 2];
    for (i, a) in r.front.iter().enumerate() {
        assert_eq!(e.count_infeasible(&a.path), 0);
        for (j, b) in r.front.iter().enumerate() {
            let sa = Scored {
                path: vec![],
                f: a.f,
                violation: 0,
            };
            let sb = Scored {
                path: vec![],
                f: b.f,
                violation: 0,
            };
            assert!(i == j || !(dominates(&sa, 0, &sb, 1, &all) && sa.f != sb.f));
        }
    }
    assert!(r.front[0].f[0] <= 1.0 + 1e-9, "{}", r.front[0].f[0]);
    let hv = &r.hypervolume_history;
    // Crowding may trade a little hypervolume for spread once the front fills the population.
    assert!(hv[0] > 0.0 && hv[hv.len() - 1] >= 0.99 * hv[0], "{hv:?}");
    assert_eq!(r.hypervolume_history.len(), r.generations + 1);
}

#[test]
fn runs_do_not_depend_on_the_thread_count() {
    let e = env();
    let cfg = Config {
        population_size: 24,
        max_generations: 10,
        ..Config::default()
    };
    let a = run_on(&e, &cfg, 5);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let b = pool.install(|| run_on(&e, &cfg, 5));
    assert_eq!(a.hypervolume_history, b.hypervolume_history);
    let paths = |r: &ParetoRun| r.front.iter().map(|m| m.path.clone()).collect::<Vec<_>>();
    assert_eq!(paths(&a), paths(&b));
}

#[test]
fn options_name_what_is_wrong() {
    let b = [0.0, 0.0, 10.0, 20.0];
    let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let o = ParetoOptions::new(&names(&["clearance", "length"]), None, 4, b).unwrap();
    assert_eq!(o.objectives, vec![2, 0]);
    assert_eq!(o.clearance_cap, 1.0);
    for (bad, cap, msg) in [
        (names(&[]), None, "objectives"),
        (names(&["length", "length"]), None, "twice"),
        (names(&["speed"]), None, "unknown"),
        (names(&["length"]), Some(0.0), "clearance_cap"),
        (names(&["length"]), Some(f64::NAN), "clearance_cap"),
    ] {
        let e = ParetoOptions::new(&bad, cap, 4, b).unwrap_err();
        assert!(e.contains(msg), "{e}");
    }
}
