//! Criterion benchmarks of the core: population fitness evaluation, segment checks, operators, whole plans,
//! the grid-map engine, the robot's side (poses, the costmap's band).
//! Run with `cargo bench` (release profile). Environments are generated here, seeded, so no files are needed.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, Throughput};
use gapath_rs::config::{Config, Method};
use gapath_rs::environment::Environment;
use gapath_rs::fitness::{cost, Costing};
use gapath_rs::geometry::{Shape, P2};
use gapath_rs::operators;
use gapath_rs::rng::Stream;
use rayon::prelude::*;

/// `n` random squares in a 500×500 workspace, sized so the covered fraction stays moderate.
fn squares(n: usize, seed: u64) -> Environment {
    let mut s = Stream::new(seed, 0, 0, 99);
    let side = (500.0 * 500.0 * 0.2 / n as f64).sqrt();
    let obs = (0..n)
        .map(|_| {
            let x = s.range(0.0, 500.0 - side);
            let y = s.range(0.0, 500.0 - side);
            Shape::rect(P2::new(x, y), P2::new(x + side, y + side)).unwrap()
        })
        .collect();
    Environment::new([0.0, 0.0, 500.0, 500.0], obs, 0.0).unwrap()
}

fn random_paths(count: usize, len: usize, seed: u64) -> Vec<Vec<P2>> {
    let mut s = Stream::new(seed, 1, 0, 98);
    (0..count)
        .map(|_| {
            (0..len)
                .map(|_| P2::new(s.range(0.0, 500.0), s.range(0.0, 500.0)))
                .collect()
        })
        .collect()
}

fn population_fitness(c: &mut Criterion) {
    let mut g = c.benchmark_group("population_fitness");
    let w = Costing::plain([1.0, 0.02, 10.0, 0.0]);
    for n_obs in [10, 1000] {
        let env = squares(n_obs, 1);
        for pop in [16, 256, 4096] {
            for len in [10, 40] {
                let paths = random_paths(pop, len, 2);
                g.throughput(Throughput::Elements(pop as u64));
                let id = BenchmarkId::new(format!("obs{n_obs}_len{len}"), pop);
                g.bench_with_input(id, &paths, |b, paths| {
                    b.iter(|| paths.par_iter().map(|p| cost(&env, &w, p)).sum::<f64>())
                });
            }
        }
    }
    g.finish();
}

fn segment_checks(c: &mut Criterion) {
    let mut g = c.benchmark_group("segment_free");
    for n_obs in [10, 100, 1000, 10_000] {
        let env = squares(n_obs, 3);
        let segs: Vec<(P2, P2)> = random_paths(1000, 2, 4)
            .into_iter()
            .map(|p| (p[0], p[1]))
            .collect();
        g.throughput(Throughput::Elements(segs.len() as u64));
        g.bench_with_input(BenchmarkId::from_parameter(n_obs), &segs, |b, segs| {
            b.iter(|| {
                segs.iter()
                    .filter(|(a, q)| env.segment_free(*a, *q))
                    .count()
            })
        });
    }
    g.finish();
}

fn operator_benches(c: &mut Criterion) {
    let env = squares(10, 5);
    let w = Costing::plain([1.0, 0.02, 10.0, 0.0]);
    let (s0, t) = (P2::new(5.0, 5.0), P2::new(495.0, 495.0));
    let mut g = c.benchmark_group("operators");
    g.bench_function("visibility_chromosome", |b| {
        let mut k = 0;
        b.iter(|| {
            k += 1;
            operators::visibility_chromosome(
                &env,
                s0,
                t,
                10,
                &mut Stream::new(0, 0, k, 1),
                operators::Detours::Blob,
                &gapath_rs::config::never,
            )
        })
    });
    let base = operators::random_chromosome(&env, s0, t, 10, &mut Stream::new(0, 0, 0, 1));
    for (name, how) in [
        ("obstacle_avoidance", operators::Detours::Blob),
        ("obstacle_avoidance_roadmap", operators::Detours::Roadmap),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut p = base.clone();
                operators::obstacle_avoidance(&env, &mut p, how, &gapath_rs::config::never)
            })
        });
    }
    g.bench_function("shortest_path_mutation", |b| {
        b.iter(|| {
            let mut p = base.clone();
            let mut c = cost(&env, &w, &p);
            operators::shortest_path_mutation(
                &env,
                &w,
                &mut p,
                &mut c,
                0.5,
                &mut Stream::new(1, 1, 1, 2),
            )
        })
    });
    g.bench_function("position_update", |b| {
        b.iter(|| {
            let mut p = base.clone();
            let mut c = cost(&env, &w, &p);
            operators::position_update(&env, &w, &mut p, &mut c, &mut Stream::new(1, 1, 1, 2));
            c
        })
    });
    g.bench_function("middle_crossover", |b| {
        b.iter(|| operators::middle_crossover(black_box(&base), black_box(&base)))
    });
    g.finish();
}

fn whole_plans(c: &mut Criterion) {
    let mut g = c.benchmark_group("plan");
    g.sample_size(20);
    for n_obs in [10, 100, 300] {
        let env = squares(n_obs, 7);
        let cfg = Config::default();
        let (s0, t) = (P2::new(5.0, 5.0), P2::new(495.0, 495.0));
        if !(env.point_free(s0) && env.point_free(t)) {
            continue;
        }
        for method in [Method::Proposed, Method::Traditional, Method::Ours] {
            g.bench_function(BenchmarkId::new(method.name(), n_obs), |b| {
                let problem = gapath_rs::Problem {
                    env: &env,
                    start: s0,
                    goal: t,
                    method,
                    cfg: &cfg,
                    seed: 0,
                    drive: None,
                    traffic: None,
                    interrupt: None,
                };
                b.iter(|| gapath_rs::run(&problem, None).length)
            });
        }
        g.bench_function(BenchmarkId::new("roadmap_path", n_obs), |b| {
            b.iter(|| gapath_rs::roadmap::roadmap_path(&env, s0, t))
        });
    }
    g.finish();
}

/// A start and a goal, cell units.
type Query = ((f64, f64), (f64, f64));

/// A 768×768 grid of random blocked rectangles (1–24 cells a side, about 30% blocked) and 200
/// queries between random free cell corners.
fn grid_map() -> (gapath_rs::grid::Grid, Vec<bool>, Vec<Query>) {
    let n = 768;
    let mut s = Stream::new(11, 0, 0, 97);
    let mut cells = vec![false; n * n];
    while cells.iter().filter(|&&b| b).count() < n * n * 3 / 10 {
        let (w, h) = (1 + s.below(24), 1 + s.below(24));
        let (x, y) = (s.below(n - w), s.below(n - h));
        for r in y..y + h {
            cells[r * n + x..r * n + x + w].fill(true);
        }
    }
    let grid = gapath_rs::grid::Grid::new(n, n, &cells).unwrap();
    let mut free = || loop {
        let (x, y) = (s.below(n), s.below(n));
        if !cells[y * n + x] {
            return (x as f64, y as f64);
        }
    };
    let qs = (0..200).map(|_| (free(), free())).collect();
    (grid, cells, qs)
}

fn grid_queries(c: &mut Criterion) {
    let mut g = c.benchmark_group("grid");
    g.sample_size(10);
    let (grid, cells, qs) = grid_map();
    g.bench_function("new", |b| {
        b.iter(|| gapath_rs::grid::Grid::new(768, 768, black_box(&cells)).unwrap())
    });
    g.bench_function("prepare", |b| {
        b.iter(|| {
            let fresh = gapath_rs::grid::Grid::new(768, 768, &cells).unwrap();
            fresh.prepare(&|| false)
        })
    });
    g.bench_function("first 200 queries, fresh", |b| {
        b.iter(|| {
            let fresh = gapath_rs::grid::Grid::new(768, 768, &cells).unwrap();
            qs.iter()
                .filter(|(a, z)| matches!(fresh.shortest(*a, *z, &|| false), Ok(Some(_))))
                .count()
        })
    });
    grid.prepare(&|| false).unwrap();
    g.throughput(Throughput::Elements(qs.len() as u64));
    g.bench_function("200 queries, prepared", |b| {
        b.iter(|| {
            qs.iter()
                .filter(|(a, z)| matches!(grid.shortest(*a, *z, &|| false), Ok(Some(_))))
                .count()
        })
    });
    g.bench_function("200 queries, batch", |b| {
        b.iter(|| grid.shortest_many(&qs, &|| false).unwrap().len())
    });
    // A small grid (under 1 024 corners) answers by its corner table once prepared.
    let (small, qs) = small_grid();
    g.bench_function("200 queries, small grid, searched", |b| {
        b.iter(|| {
            qs.iter()
                .filter(|(a, z)| matches!(small.shortest(*a, *z, &|| false), Ok(Some(_))))
                .count()
        })
    });
    small.prepare(&|| false).unwrap();
    g.bench_function("200 queries, small grid, corner table", |b| {
        b.iter(|| {
            qs.iter()
                .filter(|(a, z)| matches!(small.shortest(*a, *z, &|| false), Ok(Some(_))))
                .count()
        })
    });
    g.finish();
}

/// A 512×512 grid of 60 blocked rectangles (8–64 cells a side: a few hundred corners) and 200
/// queries between random free cell corners.
fn small_grid() -> (gapath_rs::grid::Grid, Vec<Query>) {
    let n = 512;
    let mut s = Stream::new(12, 0, 0, 97);
    let mut cells = vec![false; n * n];
    for _ in 0..60 {
        let (w, h) = (8 + s.below(57), 8 + s.below(57));
        let (x, y) = (s.below(n - w), s.below(n - h));
        for r in y..y + h {
            cells[r * n + x..r * n + x + w].fill(true);
        }
    }
    let grid = gapath_rs::grid::Grid::new(n, n, &cells).unwrap();
    assert!(grid.corner_count() < 1024);
    let mut free = || loop {
        let (x, y) = (s.below(n), s.below(n));
        if !cells[y * n + x] {
            return (x as f64, y as f64);
        }
    };
    let qs = (0..200).map(|_| (free(), free())).collect();
    (grid, qs)
}

/// What is tuned by hand: the roadmap query cold (a fresh environment's first) and with every
/// edge cached, `prepare_roadmap`, one NSGA-II generation, `smooth` and `time_path`.
fn tuned(c: &mut Criterion) {
    use gapath_rs::motion::Mover;
    use gapath_rs::nsga2::{ParetoOptions, ParetoProblem, OBJECTIVES};
    let mut g = c.benchmark_group("tuned");
    g.sample_size(10);
    let (s0, t) = (P2::new(5.0, 5.0), P2::new(495.0, 495.0));
    g.bench_function("roadmap query, cold (300 squares)", |b| {
        b.iter_batched(
            || squares(300, 7),
            |env| gapath_rs::roadmap::roadmap_path(&env, s0, t),
            BatchSize::LargeInput,
        )
    });
    g.bench_function("prepare_roadmap (300 squares)", |b| {
        b.iter_batched(
            || squares(300, 7),
            |env| env.prepare_roadmap(&gapath_rs::config::never),
            BatchSize::LargeInput,
        )
    });
    let env = squares(300, 7);
    env.prepare_roadmap(&gapath_rs::config::never);
    g.bench_function("roadmap query, cached (300 squares)", |b| {
        b.iter(|| gapath_rs::roadmap::roadmap_path(&env, s0, t))
    });
    let env = squares(100, 7);
    let cfg = Config {
        max_generations: 1,
        ..Config::default()
    };
    let names: Vec<String> = OBJECTIVES.iter().map(|s| s.to_string()).collect();
    let options = ParetoOptions::new(&names, None, 4, [0.0, 0.0, 500.0, 500.0]).unwrap();
    g.bench_function("NSGA-II, one generation (100 squares)", |b| {
        let p = ParetoProblem {
            env: &env,
            start: s0,
            goal: t,
            cfg: &cfg,
            options: &options,
            seed: 0,
            interrupt: None,
        };
        b.iter(|| gapath_rs::nsga2::run(&p).front.len())
    });
    let route = gapath_rs::roadmap::roadmap_path(&env, s0, t).unwrap();
    g.bench_function("smooth, R 5 (100 squares)", |b| {
        b.iter(|| gapath_rs::smoothing::smooth(&env, black_box(&route), 5.0, None, None).length())
    });
    let free = Environment::new([0.0, 0.0, 500.0, 500.0], Vec::new(), 0.0).unwrap();
    // Squares rising across the diagonal, each reaching it about when the robot does (20 u/s).
    let movers: Vec<Mover> = (0..20)
        .map(|k| {
            let x = 25.0 * k as f64;
            Mover {
                shape: Shape::rect(P2::new(x, x - 40.0), P2::new(x + 10.0, x - 30.0)).unwrap(),
                velocity: P2::new(0.0, 40.0 / (1.0 + 1.77 * k as f64)),
                appears: f64::NEG_INFINITY,
                disappears: f64::INFINITY,
            }
        })
        .collect();
    let diagonal = [s0, P2::new(250.0, 240.0), t];
    g.bench_function("time_path, 20 movers", |b| {
        b.iter(|| {
            gapath_rs::schedule::time_path(
                &free,
                &movers,
                black_box(&diagonal),
                0.0,
                20.0,
                0.1,
                20.0,
            )
            .map(|s| s.arrival())
        })
    });
    g.finish();
}

/// A 1 000-waypoint zigzag as lines and 0.5-radius arcs (1 m legs), and a 2000² cost grid with
/// 20% obstacles, inscribed and band cells.
fn robot_side(c: &mut Criterion) {
    use gapath_rs::arc::Arc;
    use gapath_rs::poses::{of_pieces, Sampling};
    use gapath_rs::smoothing::Piece;
    let mut g = c.benchmark_group("robot");
    let mut pieces = Vec::new();
    for k in 0..1000 {
        let x = k as f64;
        pieces.push(Piece::Line {
            a: P2::new(x, 0.0),
            b: P2::new(x + 0.8, 0.0),
        });
        pieces.push(Piece::Arc(Arc {
            center: P2::new(x + 0.8, 0.5),
            radius: 0.5,
            start: -std::f64::consts::FRAC_PI_2,
            sweep: 0.4,
        }));
    }
    let s = Sampling {
        step: Some(0.05),
        speed: 1.0,
        turn_rate: f64::INFINITY,
        t0: 0.0,
    };
    g.bench_function("poses of 2000 pieces at 0.05", |b| {
        b.iter(|| of_pieces(black_box(&pieces), &[], &s).unwrap().len())
    });
    let mut st = Stream::new(3, 0, 0, 0);
    let costs: Vec<u8> = (0..2000 * 2000)
        .map(|_| match st.below(10) {
            0 | 1 => 254,
            2 => 253,
            3 | 4 => 1 + st.below(252) as u8,
            _ => 0,
        })
        .collect();
    g.sample_size(10);
    g.bench_function("band reach of a 2000x2000 cost grid", |b| {
        b.iter(|| gapath_rs::distance::band_reach(black_box(&costs), 2000, 2000))
    });
    g.finish();
}

/// One steering query, Dubins and Reeds–Shepp, over 1 024 random pose pairs (per call: / 1 024).
fn steering_calls(c: &mut Criterion) {
    use gapath_rs::steering::{dubins, reeds_shepp, Pose};
    let mut st = Stream::new(9, 0, 0, 0);
    let mut pose = || Pose {
        x: 20.0 * st.uniform(),
        y: 20.0 * st.uniform(),
        theta: std::f64::consts::TAU * st.uniform() - std::f64::consts::PI,
    };
    let pairs: Vec<(Pose, Pose)> = (0..1024).map(|_| (pose(), pose())).collect();
    let mut g = c.benchmark_group("steering");
    g.throughput(Throughput::Elements(pairs.len() as u64));
    g.bench_function("dubins, 1024 calls", |b| {
        b.iter(|| {
            pairs
                .iter()
                .map(|&(p, q)| dubins(black_box(p), q, 1.0).length())
                .sum::<f64>()
        })
    });
    g.bench_function("reeds_shepp, 1024 calls", |b| {
        b.iter(|| {
            pairs
                .iter()
                .map(|&(p, q)| reeds_shepp(black_box(p), q, 1.0).length())
                .sum::<f64>()
        })
    });
    g.finish();
}

/// Safe intervals: the earliest arrival among 16 discs on random three-row trajectories, on
/// 20 squares, through the corners alone and with a 16 x 16 lattice of extra points.
fn safe_intervals(c: &mut Criterion) {
    use gapath_rs::motion::Mover;
    let env = squares(20, 3);
    let mut st = Stream::new(11, 0, 0, 0);
    let mut movers = Vec::new();
    for _ in 0..16 {
        let mut p = P2::new(st.range(0.0, 500.0), st.range(0.0, 500.0));
        let mut t = 0.0;
        for _ in 0..2 {
            let q = P2::new(st.range(0.0, 500.0), st.range(0.0, 500.0));
            let span = st.range(5.0, 20.0);
            let v = P2::new((q.x - p.x) / span, (q.y - p.y) / span);
            let at0 = P2::new(p.x - v.x * t, p.y - v.y * t);
            movers.push(Mover {
                shape: Shape::circle(at0, 12.0).unwrap(),
                velocity: v,
                appears: t,
                disappears: t + span,
            });
            (p, t) = (q, t + span);
        }
    }
    let free = |mut p: P2| {
        while !env.point_free(p) {
            p.x += 1.0;
        }
        p
    };
    let (a, b) = (free(P2::new(5.0, 250.0)), free(P2::new(480.0, 260.0)));
    let lattice: Vec<P2> = (0..256)
        .map(|k| P2::new(15.0 + 31.0 * (k % 16) as f64, 15.0 + 31.0 * (k / 16) as f64))
        .collect();
    let mut g = c.benchmark_group("sipp");
    for (name, extra) in [
        ("corners", &lattice[..0]),
        ("corners + 256 points", &lattice[..]),
    ] {
        g.bench_function(name, |bench| {
            bench.iter(|| {
                gapath_rs::sipp::earliest(
                    &env,
                    &movers,
                    (a, b),
                    (extra, true),
                    (0.0, 20.0, 1e4),
                    false,
                    &|| false,
                )
                .flatten()
                .map(|t| t.arrival())
            })
        });
    }
    g.finish();
}

criterion_group!(
    benches,
    population_fitness,
    segment_checks,
    operator_benches,
    whole_plans,
    grid_queries,
    tuned,
    robot_side,
    steering_calls,
    safe_intervals
);
criterion_main!(benches);
