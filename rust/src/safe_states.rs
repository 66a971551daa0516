//! The states of a safe-interval search ([`crate::sipp`]): a vertex in one of its safe
//! intervals reached at a time, the open list (states and runs of lazily tested legs by f), the
//! best state per safe interval, and the chain of a path's states.
//!
//! No twin: the search's judges (`sipp::tests`, `tests/test_trajectories.py`) judge it.

use crate::geometry::cmp_f64;
use std::collections::BinaryHeap;

/// A state of the search: a vertex in one of its safe intervals, reached at `g` (seconds) from
/// state `parent`, which it left at `left`.
pub(crate) struct State {
    pub(crate) v: u32,
    pub(crate) g: f64,
    pub(crate) parent: u32,
    pub(crate) left: f64,
}

/// The states from the first to `last` by their parents, with their arrival and departure
/// times (the last departs when it arrives).
pub(crate) fn chain_of(states: &[State], last: u32) -> (Vec<u32>, Vec<f64>, Vec<f64>) {
    let mut chain = vec![last];
    while let Some(&i) = chain
        .last()
        .filter(|&&i| states[i as usize].parent != u32::MAX)
    {
        chain.push(states[i as usize].parent);
    }
    chain.reverse();
    let arrive: Vec<f64> = chain.iter().map(|&i| states[i as usize].g).collect();
    let mut depart: Vec<f64> = (chain[1..].iter())
        .map(|&i| states[i as usize].left)
        .collect();
    depart.push(arrive[arrive.len() - 1]);
    (chain, arrive, depart)
}

/// A search's open list and what it has found: the states, the best per (vertex, safe
/// interval), which are closed, the legs queued and the goal's best arrival so far.
pub(crate) struct Queue {
    pub(crate) states: Vec<State>,
    /// Per safe interval (its index in the search's `intervals`), its best state (`u32::MAX`:
    /// none yet).
    pub(crate) best: Vec<u32>,
    pub(crate) closed: Vec<bool>,
    pub(crate) open: BinaryHeap<Open>,
    /// The queued legs, (optimistic f, vertex reached), in runs: one per expanded state.
    pub(crate) legs: Vec<(f64, u32)>,
    /// Per run: the state its legs leave, its next leg and its end in `legs`.
    pub(crate) runs: Vec<(u32, u32, u32)>,
    pub(crate) goal_best: f64,
}

impl Queue {
    /// The best state in safe interval i so far.
    pub(crate) fn known(&self, i: usize) -> Option<u32> {
        self.best.get(i).copied().filter(|&j| j != u32::MAX)
    }

    /// Could a leg arriving at `soonest` at the earliest reach safe interval i, (s, e), earlier
    /// than found so far (and before its closing)?
    pub(crate) fn improves(&self, i: usize, (s, e): (f64, f64), soonest: f64) -> bool {
        let soonest = soonest.max(s);
        soonest <= e
            && self.known(i).map_or(true, |j| {
                !self.closed[j as usize] && self.states[j as usize].g > soonest
            })
    }
}

/// An entry of the open list: f (arrival + the straight-line time to the goal; for a run of
/// queued legs, its next leg's optimistic f), whether it is a run, and the state's or run's
/// index. Ties: states before runs, then the lowest index.
pub(crate) struct Open(pub(crate) f64, pub(crate) bool, pub(crate) u32);

impl PartialEq for Open {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == std::cmp::Ordering::Equal
    }
}
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Open {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        // Reversed: the heap pops the smallest f first, then states, then the lowest index.
        cmp_f64(other.0, self.0)
            .then(other.1.cmp(&self.1))
            .then(other.2.cmp(&self.2))
    }
}
