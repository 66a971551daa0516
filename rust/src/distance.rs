//! The exact Euclidean distance transform of a grid (Felzenszwalb and Huttenlocher, 2012): per
//! cell, the distance between its centre and the nearest centre of a marked cell, in cells. What
//! a costmap's inflation is measured by; linear in the cells (a column pass, then the lower
//! envelope of parabolas along each row), rows in parallel.
//!
//! No twin: a feature beyond the paper's planner; the Rust test below compares it with brute force,
//! `tests/test_robot_io.py` with nav2's rule computed by brute force.

use rayon::prelude::*;

/// Columns per block of the column pass (blocks run in parallel).
const BLOCK: usize = 256;

/// Far beyond any grid side: the vertical distance of a column without a marked cell.
const FAR: i32 = 1 << 30;

/// The vertical distance (cells) to the nearest marked cell of the same column, per cell, for the
/// columns `c0..c1`: a (rows, c1 - c0) block, two passes a row at a time (contiguous, without
/// branches: a column without a marked cell gets about `FAR`).
fn column_block(marked: &[bool], rows: usize, cols: usize, c0: usize, c1: usize) -> Vec<i32> {
    let w = c1 - c0;
    let mut g = vec![0i32; rows * w];
    let mut last = vec![-FAR; w];
    for r in 0..rows {
        let m = &marked[r * cols + c0..r * cols + c1];
        let gr = &mut g[r * w..(r + 1) * w];
        let ri = r as i32;
        for ((l, &mk), o) in last.iter_mut().zip(m).zip(gr.iter_mut()) {
            *l = if mk { ri } else { *l };
            *o = ri - *l;
        }
    }
    let mut next = vec![FAR; w];
    for r in (0..rows).rev() {
        let m = &marked[r * cols + c0..r * cols + c1];
        let gr = &mut g[r * w..(r + 1) * w];
        let ri = r as i32;
        for ((nx, &mk), o) in next.iter_mut().zip(m).zip(gr.iter_mut()) {
            *nx = if mk { ri } else { *nx };
            *o = (*o).min(*nx - ri);
        }
    }
    g
}

/// The column pass of the whole grid, as blocks of `BLOCK` columns.
fn columns(marked: &[bool], rows: usize, cols: usize) -> Vec<Vec<i32>> {
    (0..cols.div_ceil(BLOCK))
        .into_par_iter()
        .map(|b| column_block(marked, rows, cols, b * BLOCK, ((b + 1) * BLOCK).min(cols)))
        .collect()
}

/// Row r of the column pass, as squared distances (inf without a marked cell in the column).
fn row_of(blocks: &[Vec<i32>], r: usize, cols: usize, f: &mut Vec<f64>) {
    f.clear();
    for (b, g) in blocks.iter().enumerate() {
        let w = ((b + 1) * BLOCK).min(cols) - b * BLOCK;
        f.extend(g[r * w..(r + 1) * w].iter().map(|&v| {
            if v >= FAR / 2 {
                f64::INFINITY
            } else {
                (v as f64) * (v as f64)
            }
        }));
    }
}

/// The scratch of one row's envelope, kept per thread.
#[derive(Default)]
struct Scratch {
    f: Vec<f64>,
    v: Vec<usize>,
    z: Vec<f64>,
}

/// One row: `out[x] = min over q of (x - q)² + f[q]` (`f` the row's squared vertical distances,
/// in the scratch), the lower envelope of the parabolas (infinite where no cell is marked).
fn envelope(w: &mut Scratch, out: &mut [f64]) {
    let n = w.f.len();
    w.v.resize(n, 0);
    w.z.resize(n + 1, 0.0);
    let (f, v, z) = (&w.f, &mut w.v, &mut w.z);
    let Some(q0) = f.iter().position(|x| x.is_finite()) else {
        out.fill(f64::INFINITY);
        return;
    };
    let mut k = 0usize;
    v[0] = q0;
    z[0] = f64::NEG_INFINITY;
    z[1] = f64::INFINITY;
    for q in q0 + 1..n {
        if !f[q].is_finite() {
            continue;
        }
        let fq = f[q] + (q * q) as f64;
        loop {
            let p = v[k];
            let s = (fq - (f[p] + (p * p) as f64)) / (2.0 * (q as f64 - p as f64));
            // z[0] is -inf: this never pops the first parabola.
            if s <= z[k] {
                k -= 1;
                continue;
            }
            k += 1;
            v[k] = q;
            z[k] = s;
            z[k + 1] = f64::INFINITY;
            break;
        }
    }
    let mut k = 0usize;
    for (x, o) in out.iter_mut().enumerate() {
        while z[k + 1] < x as f64 {
            k += 1;
        }
        let d = x as f64 - v[k] as f64;
        *o = d * d + f[v[k]];
    }
}

/// Squared distances (cells²) from each cell of a `rows` × `cols` grid (row-major `marked`) to
/// the nearest marked cell; infinite everywhere when none is marked.
pub fn squared(marked: &[bool], rows: usize, cols: usize) -> Vec<f64> {
    assert_eq!(marked.len(), rows * cols, "one flag a cell");
    let g = columns(marked, rows, cols);
    let mut out = vec![0.0; rows * cols];
    if cols > 0 {
        out.par_chunks_mut(cols)
            .enumerate()
            .for_each_init(Scratch::default, |w, (r, row)| {
                row_of(&g, r, cols, &mut w.f);
                envelope(w, row);
            });
    }
    out
}

/// Per cell of one row, the horizontal distance (cells) to the nearest marked cell of the row
/// (`FAR` without one).
fn row_distance(m: &[bool], out: &mut Vec<i32>) {
    out.clear();
    let mut last = -FAR;
    for (x, &mk) in m.iter().enumerate() {
        last = if mk { x as i32 } else { last };
        out.push(x as i32 - last);
    }
    let mut next = FAR;
    for (x, &mk) in m.iter().enumerate().rev() {
        next = if mk { x as i32 } else { next };
        out[x] = out[x].min(next - x as i32);
    }
}

/// The largest distance (cells) from a cell of `among` to the nearest marked cell: what a
/// costmap's band reaches; infinite when no cell is marked, 0 when `among` is empty. No grid of
/// distances is kept: each row's cells are searched only as far as the nearer of the row's and
/// the column's nearest marked cell (a bound on the distance), so a thin band costs little.
pub fn farthest(marked: &[bool], among: &[bool], rows: usize, cols: usize) -> f64 {
    assert_eq!(marked.len(), rows * cols, "one flag a cell");
    assert_eq!(among.len(), rows * cols, "one flag a cell");
    if cols == 0 {
        return 0.0;
    }
    if !marked.contains(&true) {
        return if among.contains(&true) {
            f64::INFINITY
        } else {
            0.0
        };
    }
    let g = columns(marked, rows, cols);
    let best = among
        .par_chunks(cols)
        .enumerate()
        .map_init(
            || (Vec::new(), Vec::new()),
            |(f, h), (r, ar)| {
                if !ar.contains(&true) {
                    return 0.0_f64;
                }
                row_of(&g, r, cols, f);
                row_distance(&marked[r * cols..(r + 1) * cols], h);
                let mut best = 0.0_f64;
                for x in (0..cols).filter(|&x| ar[x]) {
                    // The column's and the row's nearest marked cells bound the distance: no
                    // nearer cell lies farther than that along the row.
                    let hx = if h[x] >= FAR / 2 {
                        f64::INFINITY
                    } else {
                        h[x] as f64
                    };
                    let bound = f[x].min(hx * hx);
                    let k = (bound.sqrt().floor() as usize).min(cols);
                    let mut d2 = bound;
                    let lo = x.saturating_sub(k);
                    let hi = (x + k).min(cols - 1);
                    for (q, &fq) in f.iter().enumerate().take(hi + 1).skip(lo) {
                        let dx = q as f64 - x as f64;
                        let v = dx * dx + fq;
                        d2 = if v < d2 { v } else { d2 };
                    }
                    best = best.max(d2);
                }
                best
            },
        )
        .reduce(|| 0.0, f64::max);
    best.sqrt()
}

/// nav2's cost values: 1..=252 the inflation's decay, 253 inscribed, 254 lethal, 255 unknown.
const INSCRIBED: u8 = 253;
const LETHAL: u8 = 254;

/// The reach (cells) of a nav2 cost grid's inflation band: the largest distance from a cell of
/// the band's lowest cost (its outer rim: nav2's cost falls with the distance) to the nearest
/// inscribed or lethal cell. 0 without a band, infinite with a band and no obstacle.
pub fn band_reach(costs: &[u8], rows: usize, cols: usize) -> f64 {
    assert_eq!(costs.len(), rows * cols, "one cost a cell");
    let Some(lowest) = costs
        .iter()
        .copied()
        .filter(|&c| (1..INSCRIBED).contains(&c))
        .min()
    else {
        return 0.0;
    };
    let blocked: Vec<bool> = costs
        .iter()
        .map(|&c| c == INSCRIBED || c == LETHAL)
        .collect();
    let rim: Vec<bool> = costs.iter().map(|&c| c == lowest).collect();
    farthest(&blocked, &rim, rows, cols)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Stream;

    #[test]
    fn equals_brute_force_on_random_grids() {
        let mut s = Stream::new(7, 0, 0, 0);
        for case in 0..40 {
            let rows = 1 + s.below(23);
            let cols = 1 + s.below(29);
            let density = [0.0, 0.01, 0.1, 0.5, 0.95][case % 5];
            let marked: Vec<bool> = (0..rows * cols).map(|_| s.uniform() < density).collect();
            let got = squared(&marked, rows, cols);
            for r in 0..rows {
                for c in 0..cols {
                    let mut best = f64::INFINITY;
                    for rr in 0..rows {
                        for cc in 0..cols {
                            if marked[rr * cols + cc] {
                                let d =
                                    (rr as f64 - r as f64).powi(2) + (cc as f64 - c as f64).powi(2);
                                best = best.min(d);
                            }
                        }
                    }
                    assert_eq!(got[r * cols + c], best, "case {case} cell ({r}, {c})");
                }
            }
            let among: Vec<bool> = (0..rows * cols).map(|_| s.uniform() < 0.3).collect();
            let want = got
                .iter()
                .zip(&among)
                .filter(|(_, &a)| a)
                .fold(0.0_f64, |m, (&d, _)| m.max(d))
                .sqrt();
            assert_eq!(farthest(&marked, &among, rows, cols), want, "case {case}");
            // As a cost grid: marked lethal, `among` the band's rim (cost 7), the rest 30 or free.
            let costs: Vec<u8> = (0..rows * cols)
                .map(|i| {
                    if marked[i] {
                        LETHAL
                    } else if among[i] {
                        7
                    } else {
                        30 * (i % 2) as u8
                    }
                })
                .collect();
            let rim = among.iter().zip(&marked).any(|(&a, &m)| a && !m);
            let want = if rim {
                want
            } else {
                farthest(
                    &marked,
                    &costs.iter().map(|&c| c == 30).collect::<Vec<_>>(),
                    rows,
                    cols,
                )
            };
            assert_eq!(band_reach(&costs, rows, cols), want, "case {case} (band)");
        }
    }
}
