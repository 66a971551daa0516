//! Visible space, the local visibility graph and Dijkstra (Algorithm 1 steps 3–4, §III.B).

use crate::environment::Environment;
use crate::geometry::{dist, P2};
use crate::rng::Stream;

/// Random draws tried when looking for a visible point.
pub const VISIBLE_TRIES: usize = 32;
/// Visible points gathered before the one nearest the target is taken.
pub const VISIBLE_CANDIDATES: usize = 1;

/// Dijkstra on a dense graph of `n` nodes from `src` to `dst`; `weight(u, v)` is the edge length or
/// `None` when there is no edge. Ties go to the lowest node index. Returns the node sequence.
pub fn dijkstra(n: usize, src: usize, dst: usize, mut weight: impl FnMut(usize, usize) -> Option<f64>) -> Option<Vec<usize>> {
    let mut d = vec![f64::INFINITY; n];
    let mut prev = vec![usize::MAX; n];
    let mut done = vec![false; n];
    d[src] = 0.0;
    loop {
        let mut u = usize::MAX;
        for v in 0..n {
            if !done[v] && (u == usize::MAX || d[v] < d[u]) {
                u = v;
            }
        }
        if u == usize::MAX || d[u] == f64::INFINITY {
            return None;
        }
        if u == dst {
            break;
        }
        done[u] = true;
        for v in 0..n {
            if done[v] {
                continue;
            }
            if let Some(w) = weight(u, v) {
                let nd = d[u] + w;
                if nd < d[v] {
                    d[v] = nd;
                    prev[v] = u;
                }
            }
        }
    }
    let mut seq = vec![dst];
    while *seq.last().unwrap() != src {
        seq.push(prev[*seq.last().unwrap()]);
    }
    seq.reverse();
    Some(seq)
}

/// Blob sizes a detour tries in turn: a small blob is cheap, a larger one is needed when the small
/// one does not connect the two points.
pub const BLOB_LEVELS: [usize; 3] = [8, 32, 128];

/// The shortest detour from a to b around obstacle k (§III.B): the visibility graph of a, b and the
/// free expanded vertices of k's blob (k and the obstacles overlapping it), edges that enter the
/// blob deleted, then Dijkstra; the blob grows through `BLOB_LEVELS` until the graph connects a to b.
/// Returns the points to insert between a and b, or `None`.
pub fn detour(env: &Environment, a: P2, b: P2, k: usize) -> Option<Vec<P2>> {
    let blob = env.blob(k);
    let mut nodes = vec![a, b];
    let mut used = 0;
    for level in BLOB_LEVELS {
        let group = &blob[..level.min(blob.len())];
        if group.len() == used {
            break;
        }
        for &j in &group[used..] {
            nodes.extend_from_slice(env.detour_vertices(j));
        }
        used = group.len();
        let seq = dijkstra(nodes.len(), 0, 1, |u, v| {
            let (p, q) = (nodes[u], nodes[v]);
            (!group.iter().any(|&j| env.obstacle_blocks(j, p, q))).then(|| dist(p, q))
        });
        if let Some(seq) = seq {
            return Some(seq[1..seq.len() - 1].iter().map(|&i| nodes[i]).collect());
        }
    }
    None
}

/// A random point of the visible space of `from` (a point the robot can reach in a straight line):
/// of the first `VISIBLE_CANDIDATES` visible draws, the one nearest `goal`. `None` when no draw is visible.
pub fn visible_point(env: &Environment, from: P2, goal: P2, s: &mut Stream) -> Option<P2> {
    let [x0, y0, x1, y1] = env.bounds;
    let r = env.radius;
    let mut best: Option<(f64, P2)> = None;
    let mut found = 0;
    for _ in 0..VISIBLE_TRIES {
        let x = s.range(x0 + r, x1 - r);
        let y = s.range(y0 + r, y1 - r);
        let p = P2::new(x, y);
        if env.segment_free(from, p) {
            let d = dist(p, goal);
            if best.map_or(true, |(bd, _)| d < bd) {
                best = Some((d, p));
            }
            found += 1;
            if found == VISIBLE_CANDIDATES {
                break;
            }
        }
    }
    best.map(|(_, p)| p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Shape;

    #[test]
    fn dijkstra_shortest_with_ties_by_index() {
        // 0 -> 1 directly costs 5; via 2 costs 2 + 2; via 3 also 2 + 2: the tie goes to node 2.
        let w = |u: usize, v: usize| -> Option<f64> {
            let e = [(0, 1, 5.0), (0, 2, 2.0), (2, 1, 2.0), (0, 3, 2.0), (3, 1, 2.0)];
            e.iter().find(|(a, b, _)| (*a == u && *b == v) || (*a == v && *b == u)).map(|x| x.2)
        };
        assert_eq!(dijkstra(4, 0, 1, w), Some(vec![0, 2, 1]));
        assert_eq!(dijkstra(3, 0, 1, |_, _| None), None);
    }

    #[test]
    fn detour_goes_around_the_square() {
        let env = Environment::new(
            [0.0, 0.0, 100.0, 100.0],
            vec![Shape::rect(P2::new(40.0, 30.0), P2::new(60.0, 60.0)).unwrap()],
            0.0,
        )
        .unwrap();
        let (a, b) = (P2::new(50.0, 10.0), P2::new(50.0, 90.0));
        let d = detour(&env, a, b, 0).unwrap();
        assert_eq!(d.len(), 2);
        let mut path = vec![a];
        path.extend(d);
        path.push(b);
        assert_eq!(env.count_infeasible(&path), 0);
        let best = (10.0f64 * 10.0 + 20.0 * 20.0).sqrt() + 30.0 + (10.0f64 * 10.0 + 30.0 * 30.0).sqrt();
        assert!((crate::metrics::length(&path) - best).abs() < 1e-3);
    }
}
