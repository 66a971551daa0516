use super::*;

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Shape {
    Shape::rect(P2::new(x0, y0), P2::new(x1, y1)).unwrap()
}

#[test]
fn rect_blocks_crossing_not_touching() {
    let s = rect(0.0, 0.0, 1.0, 1.0);
    let mut sc = Vec::new();
    let tol = 1e-9;
    assert!(s.blocks_segment(P2::new(-1.0, 0.5), P2::new(2.0, 0.5), 0.0, tol, &mut sc));
    // Along an edge and through a corner: touching only.
    assert!(!s.blocks_segment(P2::new(-1.0, 1.0), P2::new(2.0, 1.0), 0.0, tol, &mut sc));
    assert!(s.blocks_segment(P2::new(-1.0, 2.0), P2::new(2.0, -1.0), 0.0, tol, &mut sc));
    assert!(!s.blocks_segment(P2::new(1.0, 2.0), P2::new(2.0, 1.0), 0.0, tol, &mut sc));
    // Clearance: a segment 0.5 above the square is blocked for r = 0.6, free for r = 0.4.
    assert!(s.blocks_segment(P2::new(-1.0, 1.5), P2::new(2.0, 1.5), 0.6, tol, &mut sc));
    assert!(!s.blocks_segment(P2::new(-1.0, 1.5), P2::new(2.0, 1.5), 0.4, tol, &mut sc));
}

#[test]
fn corner_touch_is_free() {
    let s = rect(0.0, 0.0, 1.0, 1.0);
    let mut sc = Vec::new();
    // The line x + y = 2 touches the square only at its corner (1, 1).
    assert!(!s.blocks_segment(P2::new(0.0, 2.0), P2::new(2.0, 0.0), 0.0, 1e-9, &mut sc));
    // x + y = 1.9 cuts the corner off.
    assert!(s.blocks_segment(P2::new(0.0, 1.9), P2::new(1.9, 0.0), 0.0, 1e-9, &mut sc));
}

#[test]
fn circle_and_convex() {
    let c = Shape::circle(P2::new(0.0, 0.0), 1.0).unwrap();
    let mut sc = Vec::new();
    assert!(c.blocks_segment(P2::new(-2.0, 0.9), P2::new(2.0, 0.9), 0.0, 1e-9, &mut sc));
    assert!(!c.blocks_segment(P2::new(-2.0, 1.0), P2::new(2.0, 1.0), 0.0, 1e-9, &mut sc));
    let tri = Shape::polygon(&[P2::new(0.0, 0.0), P2::new(0.0, 2.0), P2::new(2.0, 0.0)]).unwrap();
    assert!(matches!(tri, Shape::Convex { .. }));
    assert!(tri.blocks_segment(P2::new(0.5, -1.0), P2::new(0.5, 3.0), 0.0, 1e-9, &mut sc));
    assert!(!tri.blocks_segment(P2::new(1.5, 1.5), P2::new(3.0, 3.0), 0.0, 1e-9, &mut sc));
    // The hypotenuse itself is boundary.
    assert!(!tri.blocks_segment(P2::new(0.0, 2.0), P2::new(2.0, 0.0), 0.0, 1e-9, &mut sc));
}

#[test]
fn simple_polygon_diagonal_inside_is_blocked() {
    // An L shape; the segment from (0,0) to (2,1) runs through its interior between two vertices.
    let l = Shape::polygon(&[
        P2::new(0.0, 0.0),
        P2::new(2.0, 0.0),
        P2::new(2.0, 1.0),
        P2::new(1.0, 1.0),
        P2::new(1.0, 2.0),
        P2::new(0.0, 2.0),
    ])
    .unwrap();
    assert!(matches!(l, Shape::Simple { .. }));
    let mut sc = Vec::new();
    assert!(l.blocks_segment(P2::new(0.0, 0.0), P2::new(2.0, 1.0), 0.0, 1e-9, &mut sc));
    // Outside, through the notch: (2,1) to (1,2) touches the reflex corner only.
    assert!(!l.blocks_segment(P2::new(2.0, 1.0), P2::new(1.0, 2.0), 0.0, 1e-9, &mut sc));
    assert!(!l.blocks_segment(P2::new(2.0, 2.0), P2::new(1.5, 1.5), 0.0, 1e-9, &mut sc));
    assert!(l.blocks_segment(P2::new(0.5, 0.5), P2::new(0.5, 0.5), 0.0, 1e-9, &mut sc));
    assert!(!l.blocks_segment(P2::new(1.5, 1.5), P2::new(1.5, 1.5), 0.0, 1e-9, &mut sc));
}

#[test]
fn polygon_validation() {
    assert!(Shape::polygon(&[P2::new(0.0, 0.0), P2::new(1.0, 0.0)]).is_err());
    // A bow tie.
    let bow = Shape::polygon(&[
        P2::new(0.0, 0.0),
        P2::new(1.0, 1.0),
        P2::new(1.0, 0.0),
        P2::new(0.0, 1.0),
    ]);
    assert!(bow.unwrap_err().contains("self-intersecting"));
    assert!(Shape::rect(P2::new(0.0, 0.0), P2::new(0.0, 1.0)).is_err());
    assert!(Shape::circle(P2::new(0.0, 0.0), -1.0).is_err());
    assert!(Shape::circle(P2::new(f64::NAN, 0.0), 1.0).is_err());
}

#[test]
fn expanded_vertices_clear_the_shape() {
    let tri = Shape::polygon(&[P2::new(0.0, 0.0), P2::new(2.0, 0.0), P2::new(0.0, 2.0)]).unwrap();
    for v in tri.expanded_corners(0.1, false).iter().map(|c| c.p) {
        assert!(tri.distance_to_segment(v, v) >= 0.1 - 1e-12);
    }
    let c = Shape::circle(P2::new(0.0, 0.0), 1.0).unwrap();
    let vs = c.expanded_corners(0.0, false);
    for k in 0..16 {
        let (a, b) = (vs[k].p, vs[(k + 1) % 16].p);
        assert!((dist_point_segment(P2::new(0.0, 0.0), a, b) - 1.0).abs() < 1e-12);
    }
}

#[test]
fn the_sweep_finds_the_first_meeting_pair_as_all_pairs_do() {
    use crate::rng::{streams, Stream};
    let brute = |pts: &[P2]| {
        let n = pts.len();
        for i in 0..n {
            for j in (i + 1)..n {
                if j == i + 1 || (i == 0 && j == n - 1) {
                    continue;
                }
                let (a, b) = (pts[i], pts[(i + 1) % n]);
                let (c, d) = (pts[j], pts[(j + 1) % n]);
                if segments_cross(a, b, c, d) || dist_segment_segment(a, b, c, d) == 0.0 {
                    return Some((i, j));
                }
            }
        }
        None
    };
    let mut s = Stream::new(11, 0, 0, streams::INIT);
    let mut meeting = 0;
    for k in 0..400 {
        let n = 3 + s.below(30);
        // Random walks on a coarse lattice (touching and collinear edges are common), and
        // star polygons (simple).
        let pts: Vec<P2> = if k % 2 == 0 {
            (0..n)
                .map(|_| P2::new(s.below(6) as f64, s.below(6) as f64))
                .collect()
        } else {
            (0..n)
                .map(|i| {
                    let a = std::f64::consts::TAU * i as f64 / n as f64;
                    let r = s.range(1.0, 2.0);
                    P2::new(r * a.cos(), r * a.sin())
                })
                .collect()
        };
        let want = brute(&pts);
        meeting += usize::from(want.is_some());
        assert_eq!(meeting_edges(&pts), want, "{pts:?}");
    }
    assert!(meeting > 100 && meeting < 400, "{meeting}");
}
