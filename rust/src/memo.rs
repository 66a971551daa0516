//! Answers remembered per thread for one environment at a time: the `*_seen` queries, the
//! drive costs and the detours a GA asks about again and again.
//!
//! Twin none (a cache): each remembered query is proved equal to its plain computation by a
//! Rust test beside it (`environment`, `smoothing`, `visibility`).

use std::cell::RefCell;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// A multiply-rotate hash (as rustc's FxHash): the keys are float bits, not adversarial strings,
/// and SipHash took 18 ms for 100 000 of them.
#[derive(Default)]
pub(crate) struct Fx(u64);

impl Hasher for Fx {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut w = [0u8; 8];
            w[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(w));
        }
    }
    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(5) ^ x).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn finish(&self) -> u64 {
        self.0
    }
}

/// Answers remembered on one thread for one environment at a time (its id, see
/// `Environment::id`): asked about another environment, or once full, it starts afresh.
pub(crate) struct Remembered<K, V> {
    env: u64,
    max: usize,
    known: HashMap<K, V, BuildHasherDefault<Fx>>,
}

impl<K: std::hash::Hash + Eq, V: Clone> Remembered<K, V> {
    /// An empty memory of at most `max` answers.
    pub(crate) fn new(max: usize) -> Self {
        Remembered {
            env: 0,
            max,
            known: HashMap::default(),
        }
    }

    /// Forgets everything unless it is about environment `env`.
    fn about(&mut self, env: u64) {
        if self.env != env {
            self.env = env;
            self.known.clear();
        }
    }

    /// The answer remembered for a key borrowed as `key` (a slice for a `Vec` key: no
    /// allocation to ask) in environment `env`.
    pub(crate) fn get_by<Q>(&mut self, env: u64, key: &Q) -> Option<V>
    where
        K: std::borrow::Borrow<Q>,
        Q: std::hash::Hash + Eq + ?Sized,
    {
        self.about(env);
        self.known.get(key).cloned()
    }

    /// The answer remembered for `key` in environment `env`.
    pub(crate) fn get(&mut self, env: u64, key: &K) -> Option<V> {
        self.about(env);
        self.known.get(key).cloned()
    }

    /// Remembers `value` for `key` in environment `env`.
    pub(crate) fn put(&mut self, env: u64, key: K, value: V) {
        self.about(env);
        if self.known.len() >= self.max {
            self.known.clear();
        }
        self.known.insert(key, value);
    }
}

/// `compute()`, remembered in the thread's `memo` for environment `env` under `key`: the value
/// kept the first time, one look-up after (the `*_seen` queries).
pub(crate) fn remembered<K: std::hash::Hash + Eq, V: Clone>(
    memo: &'static std::thread::LocalKey<RefCell<Remembered<K, V>>>,
    env: u64,
    key: K,
    compute: impl FnOnce() -> V,
) -> V {
    if let Some(v) = memo.with(|m| m.borrow_mut().get(env, &key)) {
        return v;
    }
    let v = compute();
    memo.with(|m| m.borrow_mut().put(env, key, v.clone()));
    v
}
