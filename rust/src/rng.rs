//! The counter-based random generator, draw for draw the same as its twin.
//!
//! Twin: `gapath_rs.reference.rng`.
//!
//! A draw depends only on (seed, generation, individual, stream, counter), never on the order in
//! which rayon runs the work, so results do not depend on the number of threads.

const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

/// SplitMix64: one step of its state (`z + golden`) and its finaliser.
#[inline]
pub fn mix(z: u64) -> u64 {
    let mut z = z.wrapping_add(GOLDEN);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Which part of the algorithm draws: each gets an independent stream.
pub mod streams {
    /// Initial population, keyed by individual.
    pub const INIT: u64 = 1;
    /// Breeding of one pair of children (selection, crossover, mutation, updates), keyed by pair.
    pub const BREED: u64 = 2;
    /// The refinement of a timed path's arrival (`crate::timing::refine`).
    pub const TIMING: u64 = 3;
}

/// A stream of uniform draws keyed by (seed, generation, individual, stream).
#[derive(Clone, Debug)]
pub struct Stream {
    key: u64,
    counter: u64,
}

impl Stream {
    pub fn new(seed: u64, generation: u64, individual: u64, stream: u64) -> Self {
        let key = mix(mix(mix(mix(seed) ^ generation) ^ individual) ^ stream);
        Stream { key, counter: 0 }
    }

    /// The next 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.counter += 1;
        mix(self.key.wrapping_add(self.counter.wrapping_mul(GOLDEN)))
    }

    /// A uniform float in [0, 1): the top 53 bits times 2^-53.
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
    }

    /// A uniform float in [lo, hi).
    #[inline]
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// A uniform integer in [0, n); `n` must be positive.
    #[inline]
    pub fn below(&mut self, n: usize) -> usize {
        let k = (self.uniform() * n as f64) as usize;
        k.min(n - 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_known_values() {
        // SplitMix64 from state 0: the first output of the reference implementation.
        assert_eq!(mix(0), 0xE220_A839_7B1D_CDAF);
    }

    #[test]
    fn streams_are_independent_and_repeatable() {
        let mut a = Stream::new(7, 3, 11, streams::BREED);
        let mut b = Stream::new(7, 3, 11, streams::BREED);
        let mut c = Stream::new(7, 3, 12, streams::BREED);
        let xa: Vec<u64> = (0..8).map(|_| a.next_u64()).collect();
        let xb: Vec<u64> = (0..8).map(|_| b.next_u64()).collect();
        let xc: Vec<u64> = (0..8).map(|_| c.next_u64()).collect();
        assert_eq!(xa, xb);
        assert_ne!(xa, xc);
    }

    #[test]
    fn uniform_in_unit_interval_and_below_in_range() {
        let mut s = Stream::new(1, 0, 0, 0);
        let mut sum = 0.0;
        for _ in 0..10_000 {
            let u = s.uniform();
            assert!((0.0..1.0).contains(&u));
            sum += u;
            assert!(s.below(5) < 5);
        }
        assert!((sum / 10_000.0 - 0.5).abs() < 0.02);
    }
}
