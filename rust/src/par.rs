//! Work spread over rayon's threads only where it pays: a batch runs its first items on the
//! calling thread, timed, and hands the rest to the pool once they would take longer than
//! waking it costs.

use rayon::prelude::*;
use std::time::{Duration, Instant};

/// The estimated rest of a batch below which it stays on the calling thread: waking rayon's
/// threads and joining them costs tens of microseconds on a busy machine, more than a small GA
/// generation's whole work (on 2 cores, a run of method ours on a grid map was 2-4x slower
/// with every generation fanned out).
pub const MIN_PARALLEL_WORK: Duration = Duration::from_micros(200);

/// `f(0)`, ..., `f(n - 1)` in order: on the calling thread while the items left would take less
/// than `MIN_PARALLEL_WORK` at the pace of those done, the rest on rayon's threads. Each item
/// depends on its index alone, so the results are the same either way.
pub fn map_indexed<T: Send>(n: usize, f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    let mut out = Vec::with_capacity(n);
    let threads = rayon::current_num_threads();
    let t0 = Instant::now();
    while out.len() < n {
        out.push(f(out.len()));
        let done = out.len();
        if threads > 1 && done < n && rest_worth_sharing(t0.elapsed(), done, n - done) {
            out.par_extend((done..n).into_par_iter().map(&f));
        }
    }
    out
}

/// Whether `left` items, at the pace of `done` items in `spent`, would take `MIN_PARALLEL_WORK`.
fn rest_worth_sharing(spent: Duration, done: usize, left: usize) -> bool {
    spent.as_secs_f64() * left as f64 >= MIN_PARALLEL_WORK.as_secs_f64() * done as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_come_in_order_whether_shared_or_not() {
        let plain: Vec<u64> = (0..64u64).map(|i| i * i).collect();
        assert_eq!(map_indexed(64, |i| (i * i) as u64), plain);
        // Slow items: the rest goes to the pool after the first, the order kept.
        let slow = map_indexed(64, |i| {
            std::thread::sleep(Duration::from_micros(50));
            (i * i) as u64
        });
        assert_eq!(slow, plain);
        assert!(map_indexed(0, |i| i).is_empty());
    }

    #[test]
    fn only_a_long_rest_is_shared() {
        let us = Duration::from_micros;
        assert!(!rest_worth_sharing(us(1), 1, 39));
        assert!(rest_worth_sharing(us(10), 1, 39));
        assert!(!rest_worth_sharing(us(100), 10, 10));
    }
}
