//! Whether the robot can drive a piece through the workspace: a fillet's arc for the disc (exact,
//! closed-form arc distances), the footprint's swept area along lines, arcs and turns on the spot
//! (exact, `crate::footprint`), and a line or an arc driven forward or backward.
//!
//! Twin none (not the paper's planner): `tests/test_smoothing.py`, `test_footprint.py` and
//! `test_reversing.py` judge these tests by shapely's dense samples; the memories are proved by the
//! tests below.

use std::cell::RefCell;
use std::f64::consts::PI;

use crate::arc::{heading, Arc, Piece};
use crate::environment::{Environment, SEEN_MAX};
use crate::footprint::{sweep_meets, swept_box, Placed, Sweep};
use crate::geometry::P2;
use crate::memo::{remembered, Remembered};

thread_local! {
    /// Footprint line tests met before (`Environment::footprint_line_free_seen`), by the ends' bits.
    static LINES_SEEN: RefCell<Remembered<[u64; 4], bool>> = RefCell::new(Remembered::new(SEEN_MAX));
    /// Arc tests met before (`Environment::arc_free_seen`), by the arc's bits.
    static ARCS_SEEN: RefCell<Remembered<[u64; 5], bool>> = RefCell::new(Remembered::new(SEEN_MAX));
}

impl Environment {
    /// True when the footprint (if any) placed as `f0` may move by `sweep`: its swept area in the
    /// bounds and meeting no obstacle (exact, `crate::footprint`).
    fn footprint_sweep_free(&self, f0: &Placed, sweep: Sweep) -> bool {
        // A long translation in pieces of about the footprint's size: their boxes hold far fewer
        // obstacles than the whole line's box, and together they sweep the same area.
        if let Sweep::Line { d } = sweep {
            let (lo, hi) = swept_box(
                f0,
                Sweep::Line {
                    d: P2::new(0.0, 0.0),
                },
            );
            let size = (hi.x - lo.x).max(hi.y - lo.y);
            let n = ((d.x.abs().max(d.y.abs()) / size).ceil() as usize).clamp(1, 1 << 16);
            if n > 1 {
                let step = P2::new(d.x / n as f64, d.y / n as f64);
                return (0..n).all(|i| {
                    let at = f0.shifted(P2::new(step.x * i as f64, step.y * i as f64));
                    self.footprint_box_free(&at, Sweep::Line { d: step })
                });
            }
        }
        self.footprint_box_free(f0, sweep)
    }

    /// [`Environment::footprint_sweep_free`] over the obstacles in the swept area's box.
    fn footprint_box_free(&self, f0: &Placed, sweep: Sweep) -> bool {
        let (lo, hi) = swept_box(f0, sweep);
        let b = self.bounds;
        if !(lo.x >= b[0] && lo.y >= b[1] && hi.x <= b[2] && hi.y <= b[3]) {
            return false;
        }
        let mut free = true;
        self.broad.for_each_in_box(lo, hi, |k| {
            // The padded boxes hold their obstacles: one apart from the swept box cannot meet it.
            if free
                && self.broad.box_gap(k, lo, hi) <= 0.0
                && sweep_meets(&self.obstacles[k], f0, sweep)
            {
                free = false;
            }
        });
        free
    }

    /// True when the footprint (if any) can drive forward along a→b, heading a→b (a = b: stand
    /// there, heading +x).
    pub fn footprint_line_free(&self, a: P2, b: P2) -> bool {
        match &self.footprint {
            Some(f) if a == b => self.footprint_sweep_free(
                &f.placed(a, 0.0),
                Sweep::Line {
                    d: P2::new(0.0, 0.0),
                },
            ),
            _ => self.footprint_piece_free(&Piece::Line { a, b }, false),
        }
    }

    /// True when the footprint (if any) can drive along `arc`, heading along it.
    pub fn footprint_arc_free(&self, arc: &Arc) -> bool {
        self.footprint_piece_free(&Piece::Arc(*arc), false)
    }

    /// True when the footprint (if any) sweeps `piece` clear, facing its direction of travel, or
    /// against it when `reverse` (a line of no length: free).
    fn footprint_piece_free(&self, piece: &Piece, reverse: bool) -> bool {
        let Some(f) = &self.footprint else {
            return true;
        };
        let back = if reverse { PI } else { 0.0 };
        match piece {
            Piece::Line { a, b } => {
                *a == *b
                    || self.footprint_sweep_free(
                        &f.placed(*a, heading(*a, *b) + back),
                        Sweep::Line {
                            d: P2::new(b.x - a.x, b.y - a.y),
                        },
                    )
            }
            Piece::Arc(arc) => self.footprint_sweep_free(
                &f.placed(arc.start_point(), arc.heading_at(arc.start) + back),
                Sweep::Turn {
                    c: arc.center,
                    phi: arc.sweep,
                },
            ),
        }
    }

    /// True when the footprint (if any) can turn on the spot at p from heading `h` by `dh` radians.
    pub fn footprint_turn_free(&self, p: P2, h: f64, dh: f64) -> bool {
        self.footprint.as_ref().map_or(true, |f| {
            self.footprint_sweep_free(&f.placed(p, h), Sweep::Turn { c: p, phi: dh })
        })
    }

    /// [`Environment::footprint_line_free`], remembered per thread (the smoothing of a child's
    /// path drives most of its parents' lines again).
    pub fn footprint_line_free_seen(&self, a: P2, b: P2) -> bool {
        if self.footprint.is_none() {
            return true;
        }
        let key = [a.x.to_bits(), a.y.to_bits(), b.x.to_bits(), b.y.to_bits()];
        remembered(&LINES_SEEN, self.id(), key, || {
            self.footprint_line_free(a, b)
        })
    }

    /// The blob of every obstacle: breadth-first over overlapping boxes (neighbours ascending), at
    /// most `BLOB_MAX` members. Err: halted, with what it had built (to be freed aside).
    /// True when the robot can drive along `arc` (the smoothing's fillets): in bounds (the arc's
    /// exact bounding box) and, by the segments' tolerance policy, never nearer an obstacle than
    /// radius − tol (a point robot: nearer than tol, a conservative reading of "entering deeper
    /// than tol", as arcs have no union test). Exact: closed-form arc distances
    /// ([`Arc::distance_to_shape`]), no sampling. With a footprint, its swept area too.
    pub fn arc_free(&self, arc: &Arc) -> bool {
        self.arc_disc_free(arc) && self.footprint_arc_free(arc)
    }

    /// [`Environment::arc_free`] for the robot's disc alone (no footprint).
    pub fn arc_disc_free(&self, arc: &Arc) -> bool {
        let (lo, hi) = arc.bbox();
        if !(self.in_bounds(lo) && self.in_bounds(hi)) {
            return false;
        }
        let limit = self.arc_limit();
        let mut free = true;
        // The padded boxes reach radius + tol ≥ limit beyond each obstacle: the arc's own box finds
        // every obstacle that could be too near.
        self.broad.for_each_in_box(lo, hi, |k| {
            // `- tol`: an obstacle skipped is farther than the limit even after rounding.
            if free
                && self.broad.box_gap(k, lo, hi) - self.tol < limit
                && arc.distance_to_shape(&self.obstacles[k]) < limit
            {
                free = false;
            }
        });
        free
    }

    /// True when the robot drives `piece` with its disc and footprint (if any) clear, backward
    /// when `reverse` (the robot then faces against the direction of travel).
    pub fn piece_free(&self, piece: &Piece, reverse: bool) -> bool {
        (match piece {
            Piece::Line { a, b } => self.segment_free_seen(*a, *b),
            Piece::Arc(arc) => self.arc_disc_free(arc),
        }) && self.footprint_piece_free(piece, reverse)
    }

    /// [`Environment::arc_free`], remembered per thread: the smoothing fillets the same corners
    /// of a child's path as of its parents'. The same answer; one look-up the second time.
    pub fn arc_free_seen(&self, arc: &Arc) -> bool {
        let key = [
            arc.center.x.to_bits(),
            arc.center.y.to_bits(),
            arc.radius.to_bits(),
            arc.start.to_bits(),
            arc.sweep.to_bits(),
        ];
        remembered(&ARCS_SEEN, self.id(), key, || self.arc_free(arc))
    }

    /// The distance an arc must keep from every obstacle (see [`Environment::arc_free`]).
    #[inline]
    pub fn arc_limit(&self) -> f64 {
        if self.point_robot() {
            self.tol
        } else {
            self.radius - self.tol
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::tests::{env_with, random_rects};
    use crate::rng::Stream;

    #[test]
    fn remembered_arc_tests_are_each_environment_s_own() {
        let (one, two) = (
            env_with(random_rects(60, 1), 0.0),
            env_with(random_rects(60, 2), 0.5),
        );
        let mut s = Stream::new(6, 0, 0, 0);
        let arcs: Vec<Arc> = (0..300)
            .map(|_| Arc {
                center: P2::new(s.range(5.0, 95.0), s.range(5.0, 95.0)),
                radius: s.range(0.5, 4.0),
                start: s.range(-3.0, 3.0),
                sweep: s.range(-3.0, 3.0),
            })
            .collect();
        let mut differ = 0;
        for _ in 0..2 {
            for arc in &arcs {
                for env in [&one, &two] {
                    assert_eq!(env.arc_free_seen(arc), env.arc_free(arc));
                }
                differ += usize::from(one.arc_free(arc) != two.arc_free(arc));
            }
        }
        assert!(differ > 20, "the environments barely differ: {differ}");
    }
}
