//! The hypervolume indicator of a set of objective vectors (all minimised), in 1 to 3 dimensions,
//! exact: the volume dominated by the set and bounded by a reference point.
//!
//! Twin none: judged against pymoo's hypervolume and inclusion–exclusion (`tests/test_pareto.py`)
//! and by the boxes below.

use crate::geometry::cmp_f64;

/// The volume of the region that some point of `points` dominates and that dominates `reference`
/// (each point's first `reference.len()` coordinates; points not strictly below the reference in
/// every coordinate add nothing). Units: the product of the objectives' units.
///
/// One dimension: the length from the smallest value to the reference. Two: the staircase swept in
/// order of the first coordinate. Three: slabs between successive third coordinates, each the
/// two-dimensional volume of the points at or below it (O(n² log n), for fronts of hundreds).
pub fn hypervolume(points: &[[f64; 3]], reference: &[f64]) -> f64 {
    let d = reference.len();
    assert!((1..=3).contains(&d), "hypervolume: 1 to 3 objectives");
    let inside: Vec<[f64; 3]> = points
        .iter()
        .filter(|p| (0..d).all(|m| p[m] < reference[m]))
        .copied()
        .collect();
    match d {
        1 => inside
            .iter()
            .map(|p| reference[0] - p[0])
            .fold(0.0, f64::max),
        2 => area(&inside, reference[0], reference[1]),
        _ => volume(inside, reference),
    }
}

/// Sorts by coordinates `first`, then the others in order (a fixed order for equal values).
fn sort_by_axis(points: &mut [[f64; 3]], first: usize) {
    points.sort_by(|a, b| {
        cmp_f64(a[first], b[first])
            .then(cmp_f64(a[0], b[0]))
            .then(cmp_f64(a[1], b[1]))
            .then(cmp_f64(a[2], b[2]))
    });
}

/// The area dominated by `points` (coordinates 0 and 1, all below the reference) up to (rx, ry).
fn area(points: &[[f64; 3]], rx: f64, ry: f64) -> f64 {
    let mut pts = points.to_vec();
    sort_by_axis(&mut pts, 0);
    let mut total = 0.0;
    let mut floor = ry;
    for p in &pts {
        if p[1] < floor {
            total += (rx - p[0]) * (floor - p[1]);
            floor = p[1];
        }
    }
    total
}

/// The volume dominated by `points` (all below the reference) in three dimensions.
fn volume(mut points: Vec<[f64; 3]>, reference: &[f64]) -> f64 {
    sort_by_axis(&mut points, 2);
    let mut total = 0.0;
    for k in 0..points.len() {
        let top = points.get(k + 1).map_or(reference[2], |p| p[2]);
        let height = top - points[k][2];
        if height > 0.0 {
            total += area(&points[..=k], reference[0], reference[1]) * height;
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boxes_and_staircases() {
        let r = [1.0, 1.0, 1.0];
        assert_eq!(hypervolume(&[[0.0, 0.0, 0.0]], &r), 1.0);
        assert_eq!(hypervolume(&[[0.5, 0.5, 0.5], [0.5, 0.5, 0.5]], &r), 0.125);
        // Two boxes of 0.5 × 1 × 1 and 1 × 0.5 × 1 overlapping in 0.5 × 0.5 × 1.
        let two = [[0.5, 0.0, 0.0], [0.0, 0.5, 0.0]];
        assert_eq!(hypervolume(&two, &r), 0.75);
        assert_eq!(hypervolume(&two, &r[..2]), 0.75);
        assert_eq!(hypervolume(&two, &r[..1]), 1.0);
        // Outside the reference: nothing.
        assert_eq!(hypervolume(&[[1.0, 0.0, 0.0], [0.0, 2.0, 0.0]], &r), 0.0);
        // A dominated point adds nothing.
        let with = [[0.5, 0.0, 0.0], [0.0, 0.5, 0.0], [0.6, 0.6, 0.6]];
        assert_eq!(hypervolume(&with, &r), 0.75);
    }
}
