//! Landmarks of a prepared grid (`crate::grid`) too large for a corner table: the shortest
//! distance from a few corners on its rim to every corner, which bound a query's remaining
//! distance from below far better than the straight line where paths wind (A*, landmarks and the
//! triangle inequality: Goldberg and Harrelson's ALT).
//!
//! For a landmark L, |D(L, q) - D(L, b)| ≤ D(q, b). A query's ends are not corners: their
//! distances from L are bounded both ways by any corners c they see, D(L, c) ∓ |c - p|, so
//! the bound stays a lower one (and consistent: a difference of distances) with only a few of
//! the corners an end sees, found by segment tests near it.
//!
//! Twin: none; judged with `crate::grid` by its tests (Dijkstra over the full visibility graph).

use rayon::prelude::*;

use crate::grid::{dist, Grid, Landmarks, Pt, LANDMARKS};

/// How near an end the corners that bound its distances are looked for (cells, each radius in
/// turn until one is seen), and how many are tested at most.
const NEAR: [i32; 2] = [4, 16];
const NEAR_TESTS: usize = 16;
const NEAR_KEPT: usize = 4;

/// One end's distances from the landmarks, bounded: D(L_i, p) in [lo[i], hi[i]] (infinite
/// both where p is out of L_i's reach).
#[derive(Clone, Copy, Debug)]
pub(crate) struct EndBounds {
    lo: [f64; LANDMARKS],
    hi: [f64; LANDMARKS],
}

impl Landmarks {
    /// A lower bound on D(c, b), b's distances bounded by `to` (may be infinite: c cannot reach
    /// b; may be below 0: no bound).
    #[inline]
    pub(crate) fn towards(&self, c: u32, to: &EndBounds) -> f64 {
        let d = &self.dist[c as usize];
        let mut h = f64::NEG_INFINITY;
        for ((&di, lo), hi) in d.iter().zip(&to.lo).zip(&to.hi) {
            let di = di as f64;
            // NaN (both out of L's reach) says nothing and is passed over by max.
            h = h.max(lo - di).max(di - hi);
        }
        h - self.slack
    }

    /// A lower bound on D(a, b) from their ends' bounds (infinite: one is out of the other's
    /// reach).
    pub(crate) fn between(&self, a: &EndBounds, b: &EndBounds) -> f64 {
        let mut lo = f64::NEG_INFINITY;
        for i in 0..LANDMARKS {
            lo = lo.max(b.lo[i] - a.hi[i]).max(a.lo[i] - b.hi[i]);
        }
        lo - self.slack
    }
}

impl Grid {
    /// The grid's landmarks (all edges found first): one Dijkstra each, in parallel, then one
    /// scan from each corner; None when `halted` said stop first, or without corners.
    pub(crate) fn find_landmarks(&self, halted: &(dyn Fn() -> bool + Sync)) -> Option<Landmarks> {
        let n = self.corners.len();
        // Optional: a grid too large for them in this machine's memory goes without.
        let bytes = n as u64 * (4 + 8) * LANDMARKS as u64;
        let sites = self.landmark_sites();
        if sites.is_empty() || crate::config::affordable(bytes).is_err() {
            return None;
        }
        let turns: Vec<Option<Vec<f64>>> = sites
            .par_iter()
            .map(|&s| self.turns_from(s, halted))
            .collect();
        let turns = turns.into_iter().collect::<Option<Vec<_>>>()?;
        // A corner's own distance: the last segment need not be taut there, only where it leaves.
        let rows: Vec<Option<[f32; LANDMARKS]>> = (0..n as u32)
            .into_par_iter()
            .with_min_len(64)
            .map_init(Vec::new, |vis, c| {
                if c % 64 == 0 && halted() {
                    return None;
                }
                let q = self.point(c);
                // As a turn (a site's own distance is 0: its Dijkstra's seed), or by a last
                // segment from a turn, or straight from the site.
                let mut best = [f64::INFINITY; LANDMARKS];
                for (b, t) in best.iter_mut().zip(&turns) {
                    *b = t[c as usize];
                }
                self.visible(q, vis);
                for &u in vis.iter() {
                    let du = dist(q, self.point(u));
                    let taut = self.joins_end(u, q, false);
                    for (i, t) in turns.iter().enumerate() {
                        if sites[i] == u {
                            best[i] = best[i].min(du);
                        } else if taut {
                            best[i] = best[i].min(t[u as usize] + du);
                        }
                    }
                }
                let mut row = [f32::INFINITY; LANDMARKS];
                for i in 0..LANDMARKS {
                    // Rows past the sites found (fewer corners than landmarks) repeat the last.
                    row[i] = best[i.min(sites.len() - 1)] as f32;
                }
                Some(row)
            })
            .collect();
        let dist = rows.into_iter().collect::<Option<Vec<_>>>()?;
        let longest = dist
            .iter()
            .flatten()
            .filter(|d| d.is_finite())
            .fold(0.0f64, |m, &d| m.max(d as f64));
        let slack = 4.0 * longest * f32::EPSILON as f64 + 1e-9;
        Some(Landmarks {
            dist: dist.into(),
            slack,
        })
    }

    /// Dijkstra from corner `s` as a path's end over the taut edges: the shortest distance to
    /// each corner as a turn of the path (taut there), infinite where out of reach; None when
    /// `halted` said stop.
    fn turns_from(&self, s: u32, halted: &(dyn Fn() -> bool + Sync)) -> Option<Vec<f64>> {
        let p = self.point(s);
        let mut vis = Vec::new();
        self.visible(p, &mut vis);
        let mut seeds = vec![(s, 0.0)];
        seeds.extend(
            vis.iter()
                .filter(|&&u| self.joins_end(u, p, false))
                .map(|&u| (u, dist(p, self.point(u)))),
        );
        Some(self.dijkstra(&seeds, None, halted)?.0)
    }

    /// The landmarks' corners: in each of `LANDMARKS` equal sectors of angle around the grid's
    /// centre, the corner farthest from it (a fixed choice, ties to the lowest id).
    pub(crate) fn landmark_sites(&self) -> Vec<u32> {
        let (w, h) = self.size();
        let centre = (w as f64 / 2.0, h as f64 / 2.0);
        let mut best = [(f64::NEG_INFINITY, u32::MAX); LANDMARKS];
        for c in 0..self.corners.len() as u32 {
            let q = self.point(c);
            let (dx, dy) = (q.0 - centre.0, q.1 - centre.1);
            let turn = dy.atan2(dx) / std::f64::consts::TAU + 0.5;
            let k = ((turn * LANDMARKS as f64) as usize).min(LANDMARKS - 1);
            let r = dx * dx + dy * dy;
            if r > best[k].0 {
                best[k] = (r, c);
            }
        }
        best.iter()
            .filter(|b| b.1 != u32::MAX)
            .map(|b| b.1)
            .collect()
    }

    /// Bounds on a legal point's distances from landmarks `lm`, from the corners it sees near
    /// it (None when none is seen near).
    pub(crate) fn end_bounds(&self, lm: &Landmarks, p: Pt) -> Option<EndBounds> {
        let mut b = EndBounds {
            lo: [f64::NEG_INFINITY; LANDMARKS],
            hi: [f64::INFINITY; LANDMARKS],
        };
        let (mut tests, mut kept, mut inner) = (0usize, 0usize, -1.0f64);
        for r in NEAR {
            let y0 = (p.1 - r as f64).ceil() as i32;
            let y1 = (p.1 + r as f64).floor() as i32;
            for y in y0..=y1 {
                let ids = self.line(y);
                let row = &self.corners[ids.clone()];
                let from = row.partition_point(|k| (k.x as f64) < p.0 - r as f64);
                let to = row.partition_point(|k| (k.x as f64) <= p.0 + r as f64);
                for i in from..to {
                    let c = (ids.start + i) as u32;
                    let q = self.point(c);
                    let d = (q.0 - p.0, q.1 - p.1);
                    if d.0.abs() <= inner && d.1.abs() <= inner {
                        continue; // tested at the last radius
                    }
                    let seen = d == (0.0, 0.0)
                        || (self.end_allows(p, d) && {
                            tests += 1;
                            self.segment_free(p, q)
                        });
                    if seen {
                        let dq = dist(p, q);
                        let row = &lm.dist[c as usize];
                        for ((&dk, lo), hi) in row.iter().zip(&mut b.lo).zip(&mut b.hi) {
                            *lo = lo.max(dk as f64 - dq);
                            *hi = hi.min(dk as f64 + dq);
                        }
                        kept += 1;
                    }
                    if kept >= NEAR_KEPT || tests >= NEAR_TESTS {
                        return (kept > 0).then_some(b);
                    }
                }
            }
            if kept > 0 {
                return Some(b);
            }
            inner = r as f64;
        }
        None
    }
}
