use super::*;
use crate::geometry::Shape;
use crate::rng::Stream;
use std::f64::consts::PI;

/// A random field on [0, 100]²: squares and walls (case 0, 1), whole cells of a grid, many
/// touching (2, 3: a merged map), convex polygons (4), circles among rectangles (5).
pub(crate) fn random_field(st: &mut Stream, case: usize) -> Vec<Shape> {
    let mut shapes: Vec<Shape> = Vec::new();
    for _ in 0..[40, 300, 120, 200, 80, 150][case] {
        let (x, y) = (st.range(0.0, 95.0), st.range(0.0, 95.0));
        let shape = match case {
            // Whole cells of a 100 x 100 grid, many touching (a merged map).
            2 | 3 => {
                let (x, y) = (x.floor(), y.floor());
                let w = (st.range(1.0, if case == 2 { 12.0 } else { 3.0 })).floor();
                let h = (st.range(1.0, 4.0)).floor();
                Shape::rect(P2::new(x, y), P2::new(x + w, y + h))
            }
            4 => {
                let r = st.range(0.5, 3.0);
                let k = 3 + st.below(5);
                let pts: Vec<P2> = (0..k)
                    .map(|j| {
                        let t = 2.0 * PI * j as f64 / k as f64;
                        P2::new(x + r * t.cos(), y + r * t.sin())
                    })
                    .collect();
                Shape::polygon(&pts)
            }
            5 if st.below(3) == 0 => Shape::circle(P2::new(x, y), st.range(0.3, 2.0)),
            _ => Shape::rect(
                P2::new(x, y),
                P2::new(x + st.range(0.01, 6.0), y + st.range(0.01, 6.0)),
            ),
        };
        shapes.push(shape.unwrap());
    }
    shapes
}

#[test]
fn cached_roadmap_edges_lazy_ends_and_taut_turns_give_the_same_paths() {
    let mut st = Stream::new(21, 0, 0, 0);
    // Few large squares, then many small ones (the start's edges entered by rings of cells),
    // then grid cells, many touching, convex polygons and circles (`random_field`).
    let mut fields: Vec<Vec<Shape>> = [(60, 9.0), (400, 3.0)]
        .iter()
        .map(|&(count, side)| {
            (0..count)
                .map(|_| {
                    let x = st.range(0.0, 90.0);
                    let y = st.range(0.0, 90.0);
                    let (w, h) = (st.range(1.0, side), st.range(1.0, side));
                    Shape::rect(P2::new(x, y), P2::new(x + w, y + h)).unwrap()
                })
                .collect()
        })
        .collect();
    fields.extend((2..6).map(|case| random_field(&mut st, case)));
    for shapes in fields {
        for r in [0.0, 0.4] {
            let env = Environment::new([0.0, 0.0, 100.0, 100.0], shapes.clone(), r).unwrap();
            assert!(env.caches_roadmap());
            for _ in 0..200 {
                let a = P2::new(st.range(0.0, 100.0), st.range(0.0, 100.0));
                let b = P2::new(st.range(0.0, 100.0), st.range(0.0, 100.0));
                if !(env.point_free(a) && env.point_free(b)) {
                    continue;
                }
                let slack = Some(env.corner_slack());
                let free = |p, q| env.segment_free(p, q);
                let lazy = Shortcuts {
                    lazy_ends: true,
                    ..Shortcuts::default()
                };
                let full = search(
                    Query::new(a, b, env.corners(), slack),
                    free,
                    &never,
                    |_, _| None,
                    lazy,
                    None,
                );
                // With cached edges, the start's rings and shadows, the goal's shadows and
                // the taut-turn rule: the same path.
                let got = roadmap_path(&env, a, b);
                assert_eq!(got, full, "{a:?} {b:?}");
                // Lazy ends change which edges are tested, not the shortest length.
                let eager = shortest_path(a, b, env.corners(), slack, free, &never);
                let len = |q: &Option<Vec<P2>>| {
                    q.as_ref().map(|q| {
                        let mut p = vec![a];
                        p.extend(q);
                        p.push(b);
                        crate::metrics::path_length(&p)
                    })
                };
                match (len(&got), len(&eager)) {
                    (Some(x), Some(y)) => {
                        assert!((x - y).abs() <= 1e-9 * y.max(1.0), "{x} {y}")
                    }
                    (x, y) => assert_eq!(x.is_some(), y.is_some()),
                }
            }
        }
    }
}

#[test]
fn roadmap_trees_are_those_of_a_plain_search() {
    // Cached edges (both sides), the start's rings and shadows, the goal's shadows: the same
    // corners settle, in the same order, with the same distances and parents as relaxing
    // every corner, as the plain search does (no taut rule: it keeps the shortest path to b,
    // not to every corner); and a tree's path to b is the roadmap's path.
    let mut st = Stream::new(11, 0, 0, 0);
    let mut fields: Vec<Vec<Shape>> = (0..3).map(|_| random_field(&mut st, 0)).collect();
    fields.extend((1..6).map(|case| random_field(&mut st, case)));
    // A few obstacles, where a corner is often reached only past another that it doubles
    // back around.
    for k in 1..12 {
        let mut shapes = random_field(&mut st, 0);
        shapes.truncate(k % 4 + 1);
        fields.push(shapes);
    }
    let mut grown = 0;
    for shapes in fields {
        for r in [0.0, 0.4] {
            let env = Environment::new([0.0, 0.0, 100.0, 100.0], shapes.clone(), r).unwrap();
            for _ in 0..30 {
                let a = P2::new(st.range(0.0, 100.0), st.range(0.0, 100.0));
                let b = P2::new(st.range(0.0, 100.0), st.range(0.0, 100.0));
                if !(env.point_free(a) && env.point_free(b)) {
                    continue;
                }
                let Some(inner) = roadmap_path(&env, a, b) else {
                    continue;
                };
                let mut shortest = vec![a];
                shortest.extend(inner);
                shortest.push(b);
                let extra = st.below(60);
                let bound = crate::metrics::path_length(&shortest) * (1.0 + st.range(0.0, 0.3));
                let tree = roadmap_tree(&env, a, b, bound, extra, &never);
                let mut plain = Grow::new(bound, extra);
                let plain_search = Shortcuts {
                    lazy_ends: true,
                    ..Shortcuts::default()
                };
                let path = search(
                    Query::new(a, b, env.corners(), Some(env.corner_slack())),
                    |p, q| env.segment_free(p, q),
                    &never,
                    |_, _| None,
                    plain_search,
                    Some(&mut plain),
                );
                assert_eq!(path.as_deref(), Some(&shortest[1..shortest.len() - 1]));
                let tree = tree.unwrap();
                assert_eq!(tree.settled, plain.settled, "{a:?} {b:?}");
                grown += usize::from(plain.after > 0);
                for &(j, d, _) in &tree.settled {
                    // The distance is the tree path's length, summed from the root.
                    let mut at = a;
                    let mut length = 0.0;
                    for q in tree.path_to(&env, j) {
                        length += dist(at, q);
                        at = q;
                    }
                    assert_eq!(length, d);
                    assert!(d + dist(at, b) <= bound);
                }
            }
        }
    }
    assert!(grown > 50, "{grown} trees grew past b");
}
