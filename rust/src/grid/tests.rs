use super::*;
use crate::grid_search::Found;
use crate::rng::Stream;

fn random_grid(w: usize, h: usize, fill: f64, seed: u64) -> (Grid, Vec<bool>) {
    let mut s = Stream::new(seed, 0, 0, 0);
    let cells: Vec<bool> = (0..w * h).map(|_| s.uniform() < fill).collect();
    (Grid::new(w, h, &cells).unwrap(), cells)
}

/// The scan from `p` finds each corner once, and exactly those every segment test sees.
fn assert_sees_as_plain(g: &Grid, p: Pt, seed: u64) {
    let mut got = Vec::new();
    g.visible(p, &mut got);
    got.retain(|&c| g.point(c) != p);
    got.sort_unstable();
    let n = got.len();
    got.dedup();
    assert_eq!(n, got.len(), "duplicates from {p:?}");
    assert_eq!(got, plain_visible(g, p), "seed {seed}, from {p:?}");
}

/// Rectangles of blocked cells: rows that repeat, as in rooms, mazes and warehouses.
fn rect_grid(w: usize, h: usize, n: usize, seed: u64) -> Grid {
    let mut s = Stream::new(seed, 0, 0, 5);
    let mut cells = vec![false; w * h];
    for _ in 0..n {
        let (rw, rh) = (1 + s.below(5), 1 + s.below(8));
        let (x, y) = (s.below(w - rw + 1), s.below(h - rh + 1));
        for r in y..y + rh {
            cells[r * w + x..r * w + x + rw].fill(true);
        }
    }
    Grid::new(w, h, &cells).unwrap()
}

#[test]
fn the_scan_jumps_over_repeated_rows_and_sees_the_same() {
    for seed in 0..30u64 {
        let g = rect_grid(22, 18, 6 + seed as usize % 5, seed);
        assert!(g.repeats.iter().any(|r| r.iter().any(|&k| k > 2)));
        for p in lattice_points(&g) {
            assert_sees_as_plain(&g, p, seed);
        }
    }
}

/// The plain computation: every lattice point (legal ones) tested against every other.
fn plain_visible(g: &Grid, p: Pt) -> Vec<u32> {
    let mut v: Vec<u32> = (0..g.corners.len() as u32)
        .filter(|&c| {
            let q = g.point(c);
            q != p && g.end_allows(p, (q.0 - p.0, q.1 - p.1)) && g.segment_free(p, q)
        })
        .collect();
    v.sort_unstable();
    v
}

/// Dijkstra over the full visibility graph of the corners and both ends.
fn plain_shortest(g: &Grid, a: Pt, b: Pt) -> Option<f64> {
    if a == b {
        return Some(0.0);
    }
    let mut pts: Vec<Pt> = (0..g.corners.len() as u32).map(|c| g.point(c)).collect();
    pts.push(a);
    pts.push(b);
    let n = pts.len();
    let (ia, ib) = (n - 2, n - 1);
    let ok = |i: usize, j: usize| {
        let d = (pts[j].0 - pts[i].0, pts[j].1 - pts[i].1);
        let neg = (-d.0, -d.1);
        let ends = (i < ia || g.end_allows(pts[i], d)) && (j < ia || g.end_allows(pts[j], neg));
        ends && g.segment_free(pts[i], pts[j])
    };
    let mut dist_to = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    dist_to[ia] = 0.0;
    loop {
        let mut u = usize::MAX;
        for i in 0..n {
            if !done[i] && dist_to[i].is_finite() && (u == usize::MAX || dist_to[i] < dist_to[u]) {
                u = i;
            }
        }
        if u == usize::MAX {
            return None;
        }
        if u == ib {
            return Some(dist_to[ib]);
        }
        done[u] = true;
        for v in 0..n {
            if !done[v] && v != ia && ok(u, v) {
                let d = dist_to[u] + dist(pts[u], pts[v]);
                if d < dist_to[v] {
                    dist_to[v] = d;
                }
            }
        }
    }
}

fn lattice_points(g: &Grid) -> Vec<Pt> {
    let mut v = Vec::new();
    for y in 0..=g.h {
        for x in 0..=g.w {
            let p = (x as f64, y as f64);
            if g.check_point(p).is_ok() {
                v.push(p);
            }
        }
    }
    v
}

#[test]
fn the_scan_sees_exactly_what_segment_tests_see() {
    for seed in 0..40u64 {
        let fill = [0.1, 0.25, 0.4][seed as usize % 3];
        let (g, _) = random_grid(9 + seed as usize % 5, 8, fill, seed);
        let mut s = Stream::new(seed, 0, 0, 1);
        let mut pts = lattice_points(&g);
        // Off-lattice points too (multiples of 1/4, exact in f64).
        for _ in 0..10 {
            let p = (
                (s.uniform() * g.w as f64 * 4.0).floor() / 4.0,
                (s.uniform() * g.h as f64 * 4.0).floor() / 4.0,
            );
            if g.check_point(p).is_ok() {
                pts.push(p);
            }
        }
        for &p in &pts {
            assert_sees_as_plain(&g, p, seed);
        }
    }
}

/// `got` is the shortest path from `a` to `b` when its length is the full visibility graph's,
/// every segment is free and its ends leave and reach their points as the rules allow.
fn assert_shortest(g: &Grid, a: Pt, b: Pt, got: &Option<Found>, what: &str) {
    let want = plain_shortest(g, a, b);
    match (got, want) {
        (None, None) => {}
        (Some(f), Some(w)) => {
            assert!(
                (f.length - w).abs() <= 1e-12 * w.max(1.0),
                "{what} {a:?}->{b:?}: {} vs {w}",
                f.length
            );
            let mut len = 0.0;
            for k in 1..f.path.len() {
                let (p, q) = (f.path[k - 1], f.path[k]);
                assert!(g.segment_free(p, q), "{what}: {p:?}->{q:?} blocked");
                len += dist(p, q);
            }
            assert!((len - f.length).abs() <= 1e-12 * len.max(1.0));
            let n = f.path.len();
            if n >= 2 {
                let (d0, d1) = (
                    (f.path[1].0 - a.0, f.path[1].1 - a.1),
                    (b.0 - f.path[n - 2].0, b.1 - f.path[n - 2].1),
                );
                assert!(g.end_allows(a, d0) && g.end_allows(b, (-d1.0, -d1.1)));
            }
        }
        _ => panic!("{what} {a:?}->{b:?}: {got:?} vs {want:?}"),
    }
}

#[test]
fn searches_give_the_lengths_of_the_full_visibility_graph() {
    for seed in 0..60u64 {
        let fill = [0.15, 0.3, 0.45][seed as usize % 3];
        let (g, _) = random_grid(10, 9, fill, 100 + seed);
        let pts = lattice_points(&g);
        let mut s = Stream::new(seed, 0, 0, 2);
        for _ in 0..12 {
            let a = pts[(s.uniform() * pts.len() as f64) as usize];
            let b = pts[(s.uniform() * pts.len() as f64) as usize];
            let got = g.shortest(a, b, &|| false).unwrap();
            assert_shortest(&g, a, b, &got, &format!("seed {seed}"));
        }
    }
}

/// A small prepared grid answers by its corner table, asked first or after a search within a
/// thin ellipse: the same lengths, paths as free, and no point passed straight through.
#[test]
fn the_corner_table_gives_the_lengths_of_the_full_visibility_graph() {
    for seed in 0..16u64 {
        for search_first in [false, true] {
            let g = if seed % 2 == 0 {
                rect_grid(30, 24, 30, 40 + seed)
            } else {
                random_grid(24, 20, [0.2, 0.35][seed as usize % 4 / 2], 300 + seed).0
            };
            assert!(g.build_table(&|| search_first, &|| false).unwrap());
            assert!(g
                .table
                .get()
                .is_some_and(|t| t.search_first == search_first));
            let pts = lattice_points(&g);
            let mut s = Stream::new(seed, 0, 0, 4);
            for _ in 0..10 {
                let a = pts[(s.uniform() * pts.len() as f64) as usize];
                let b = pts[(s.uniform() * pts.len() as f64) as usize];
                let got = g.shortest(a, b, &|| false).unwrap();
                assert_shortest(&g, a, b, &got, &format!("table, seed {seed}"));
                for w in got.iter().flat_map(|f| f.path.windows(3)) {
                    let u = (w[1].0 - w[0].0, w[1].1 - w[0].1);
                    let v = (w[2].0 - w[1].0, w[2].1 - w[1].1);
                    assert!(
                        cross(u, v) != 0.0,
                        "seed {seed}: straight through {:?}",
                        w[1]
                    );
                }
            }
        }
    }
    // prepare() builds it on a small grid.
    let g = rect_grid(30, 24, 30, 1);
    assert!(g.prepare(&|| false).unwrap().is_some() && g.table.get().is_some());
}

#[test]
fn prepared_and_lazy_edges_and_batches_agree() {
    let (g, cells) = random_grid(24, 20, 0.3, 7);
    let pts = lattice_points(&g);
    let qs: Vec<(Pt, Pt)> = (0..40)
        .map(|i| (pts[(i * 7) % pts.len()], pts[(i * 13 + 5) % pts.len()]))
        .collect();
    let lazy: Vec<_> = qs
        .iter()
        .map(|&(a, b)| g.shortest(a, b, &|| false).unwrap())
        .collect();
    let h = Grid::new(24, 20, &cells).unwrap();
    assert!(h.prepare(&|| false).unwrap().unwrap() > 0);
    // The prepared grid answers by its table: the same lengths, each path judged as shortest.
    let batch = h.shortest_many(&qs, &|| false).unwrap();
    for ((&(a, b), got), one) in qs.iter().zip(&batch).zip(&lazy) {
        assert_eq!(
            got.as_ref().map(|f| f.length),
            one.as_ref().map(|f| f.length)
        );
        assert_shortest(&h, a, b, got, "batch");
    }
}

#[test]
fn rules_of_the_standard() {
    // .#
    // #.   a double corner at (1, 1): closed to crossing.
    let g = Grid::new(2, 2, &[false, true, true, false]).unwrap();
    assert!(!g.segment_free((0.0, 0.0), (2.0, 2.0)));
    assert!(g.segment_free((0.0, 0.0), (1.0, 1.0)));
    assert!(g.double_corner(1, 1));
    // Its own cell (1, 1) is free: a legal point, leaving south-east only.
    assert_eq!(g.check_point((1.0, 1.0)), Ok(()));
    assert!(g.end_allows((1.0, 1.0), (1.0, 0.5)));
    assert!(!g.end_allows((1.0, 1.0), (-1.0, -0.5)));
    // The other diagonal: its own cell blocked, refused.
    let g = Grid::new(2, 2, &[true, false, false, true]).unwrap();
    assert_eq!(g.check_point((1.0, 1.0)), Err(PointError::OffDoubleCorner));
    // Along an edge between two blocked cells, and along the border: closed.
    let g = Grid::new(3, 2, &[true, true, false, false, false, false]).unwrap();
    assert!(g.segment_free((0.0, 1.0), (2.0, 1.0)));
    assert!(!g.segment_free((0.0, 0.0), (2.0, 0.0)));
    // Along the border beside free cells: open (the border is a blocked cell's edge).
    assert!(g.segment_free((0.0, 2.0), (3.0, 2.0)));
    assert!(g.segment_free((3.0, 0.0), (3.0, 2.0)));
    assert!(!g.segment_free((0.0, 0.0), (0.0, 1.0)));
    assert_eq!(g.check_point((0.5, 0.5)), Err(PointError::Blocked));
    assert_eq!(g.check_point((0.5, 0.0)), Err(PointError::Blocked));
    assert_eq!(g.check_point((4.0, 0.0)), Err(PointError::OutOfBounds));
}

/// A settled corner's last segment is judged by a segment test, or by the marks of one scan from
/// the goal once the tests have cost enough: both ways, and a switch part-way, give the lengths
/// of the full visibility graph.
#[test]
fn the_goal_is_reached_alike_by_segment_tests_and_by_its_scan() {
    for seed in 0..12u64 {
        let g = if seed % 2 == 0 {
            rect_grid(40, 30, 45, seed)
        } else {
            random_grid(36, 28, 0.25, 200 + seed).0
        };
        let pts = lattice_points(&g);
        let mut s = Stream::new(seed, 0, 0, 3);
        for _ in 0..8 {
            let a = pts[(s.uniform() * pts.len() as f64) as usize];
            let b = pts[(s.uniform() * pts.len() as f64) as usize];
            let want = plain_shortest(&g, a, b);
            for walk in [0.0, 1.0, f64::INFINITY] {
                let got = g.direct(a, b).or_else(|| {
                    let mut scratch = Scratch::new(&g.corners, walk);
                    g.search(a, b, &mut scratch, &|| false).unwrap()
                });
                match (&got, want) {
                    (None, None) => {}
                    (Some(f), Some(w)) => assert!(
                        (f.length - w).abs() <= 1e-12 * w.max(1.0),
                        "seed {seed}, walk {walk}, {a:?}->{b:?}: {} vs {w}",
                        f.length
                    ),
                    _ => panic!("seed {seed}, walk {walk}, {a:?}->{b:?}: {got:?} vs {want:?}"),
                }
            }
        }
    }
}

/// Landmarks hold each corner's shortest distance from them as a path's end (not only as a
/// taut turn), and a search guided by them from its first corner gives the full visibility
/// graph's lengths, on maps with double corners and with parts out of each other's reach.
#[test]
fn landmarks_bound_the_way_and_keep_searches_exact() {
    for seed in 0..12u64 {
        let g = if seed % 2 == 0 {
            rect_grid(34, 26, 34, 70 + seed)
        } else {
            random_grid(30, 22, [0.2, 0.35][seed as usize % 4 / 2], 500 + seed).0
        };
        let lm = g.find_landmarks(&|| false).expect("corners");
        let sites = g.landmark_sites();
        for (i, &l) in sites.iter().enumerate() {
            for c in (0..g.corners.len() as u32).step_by(3) {
                let want = plain_shortest(&g, g.point(l), g.point(c)).unwrap_or(f64::INFINITY);
                let got = lm.dist[c as usize][i] as f64;
                assert!(
                    got == want || (got - want).abs() <= 1e-6 * want,
                    "seed {seed}: landmark {l} to corner {c}: {got} vs {want}"
                );
            }
        }
        let pts = lattice_points(&g);
        let mut s = Stream::new(seed, 0, 0, 6);
        let mut scratch = Scratch::new(&g.corners, 16.0);
        for _ in 0..12 {
            let a = pts[(s.uniform() * pts.len() as f64) as usize];
            let b = pts[(s.uniform() * pts.len() as f64) as usize];
            if g.direct(a, b).is_some() {
                continue;
            }
            let got = g
                .search_by(a, b, Some(&lm), 0, &mut scratch, &|| false)
                .unwrap();
            assert_shortest(&g, a, b, &got, &format!("landmarks, seed {seed}"));
        }
    }
}

/// A serpentine of walls with scattered blocked cells: too many corners for a table, paths that
/// wind. `prepare` keeps its landmarks, and its answers have the lazy grid's lengths.
#[test]
fn a_winding_grid_keeps_landmarks_and_its_lengths() {
    let (w, h) = (120usize, 90usize);
    let mut s = Stream::new(3, 0, 0, 7);
    let mut cells = vec![false; w * h];
    for (k, y) in (4..h - 2).step_by(6).enumerate() {
        let gap = if k % 2 == 0 { w - 3..w } else { 0..3 };
        for x in (0..w).filter(|x| !gap.contains(x)) {
            cells[y * w + x] = true;
        }
    }
    for _ in 0..900 {
        let (x, y) = (s.below(w), s.below(h));
        cells[y * w + x] = true;
    }
    let lazy = Grid::new(w, h, &cells).unwrap();
    let g = Grid::new(w, h, &cells).unwrap();
    assert!(g.prepare(&|| false).unwrap().is_some());
    assert!(g.table.get().is_none(), "{} corners", g.corners.len());
    assert!(g.landmarks.get().is_some(), "the landmarks were not kept");
    let pts = lattice_points(&g);
    for k in 0..40 {
        let a = pts[(k * 7919) % pts.len()];
        let b = pts[(k * 104_729 + pts.len() / 2) % pts.len()];
        let got = g.shortest(a, b, &|| false).unwrap();
        let want = lazy.shortest(a, b, &|| false).unwrap();
        match (&got, &want) {
            (Some(f), Some(w)) => assert!((f.length - w.length).abs() <= 1e-12 * w.length),
            _ => assert_eq!(got.is_some(), want.is_some(), "{a:?} -> {b:?}"),
        }
        if k < 3 {
            assert_shortest(&g, a, b, &got, "landmarks, prepared");
        }
    }
}
