//! Visible space, the local visibility graph and Dijkstra (Algorithm 1 steps 3–4, §III.B).

use crate::environment::Environment;
use crate::geometry::{dist, P2};
use crate::rng::Stream;

/// Random draws tried when looking for a visible point.
pub const VISIBLE_TRIES: usize = 32;
/// Visible points gathered before the one nearest the target is taken.
pub const VISIBLE_CANDIDATES: usize = 1;

/// Dijkstra on a dense graph of `n` nodes from `src` to `dst`, guided by `heuristic` (a lower bound
/// of the distance to `dst`, e.g. the straight line; with 0 it is plain Dijkstra, otherwise A*, which
/// settles fewer nodes and finds a path as short). `weight(u, v)` is the edge length or `None` when
/// there is no edge; it is called once per edge leaving a settled node. Ties go to the lowest node
/// index. Returns the node sequence.
pub fn dijkstra(
    n: usize,
    src: usize,
    dst: usize,
    mut weight: impl FnMut(usize, usize) -> Option<f64>,
    heuristic: impl Fn(usize) -> f64,
) -> Option<Vec<usize>> {
    let h: Vec<f64> = (0..n).map(&heuristic).collect();
    let mut d = vec![f64::INFINITY; n];
    let mut prev = vec![usize::MAX; n];
    let mut done = vec![false; n];
    d[src] = 0.0;
    loop {
        let mut u = usize::MAX;
        let mut fu = f64::INFINITY;
        for v in 0..n {
            if !done[v] && d[v] < f64::INFINITY {
                let fv = d[v] + h[v];
                if fv < fu {
                    u = v;
                    fu = fv;
                }
            }
        }
        if u == usize::MAX {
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
/// blob deleted, then Dijkstra (guided by the straight-line distance to b, i.e. A*). When that detour
/// runs into obstacles outside the blob, the same graph is searched again with the edges that enter
/// *any* obstacle deleted; the blob grows through `BLOB_LEVELS` until a detour free of every obstacle
/// is found. Returns the points to insert between a and b (the first blob-only detour when no free one
/// exists, so the repair still makes progress), or `None`.
pub fn detour(env: &Environment, a: P2, b: P2, k: usize) -> Option<Vec<P2>> {
    let blob = env.blob(k);
    let mut nodes = vec![a, b];
    let mut used = 0;
    let mut fallback: Option<Vec<P2>> = None;
    for level in BLOB_LEVELS {
        let group = &blob[..level.min(blob.len())];
        if group.len() == used {
            break;
        }
        for &j in &group[used..] {
            nodes.extend_from_slice(env.detour_vertices(j));
        }
        used = group.len();
        let search = |free: &dyn Fn(P2, P2) -> bool| {
            dijkstra(
                nodes.len(),
                0,
                1,
                |u, v| free(nodes[u], nodes[v]).then(|| dist(nodes[u], nodes[v])),
                |u| dist(nodes[u], b),
            )
            .map(|seq| {
                seq[1..seq.len() - 1]
                    .iter()
                    .map(|&i| nodes[i])
                    .collect::<Vec<P2>>()
            })
        };
        let Some(local) = search(&|p, q| !group.iter().any(|&j| env.obstacle_blocks_fast(j, p, q)))
        else {
            continue;
        };
        let mut prev = a;
        let clear = local.iter().chain(std::iter::once(&b)).all(|&q| {
            let ok = env.segment_free(prev, q);
            prev = q;
            ok
        });
        if clear {
            return Some(local);
        }
        if let Some(global) = search(&|p, q| env.segment_free(p, q)) {
            return Some(global);
        }
        fallback.get_or_insert(local);
    }
    fallback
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
            let e = [
                (0, 1, 5.0),
                (0, 2, 2.0),
                (2, 1, 2.0),
                (0, 3, 2.0),
                (3, 1, 2.0),
            ];
            e.iter()
                .find(|(a, b, _)| (*a == u && *b == v) || (*a == v && *b == u))
                .map(|x| x.2)
        };
        assert_eq!(dijkstra(4, 0, 1, w, |_| 0.0), Some(vec![0, 2, 1]));
        assert_eq!(dijkstra(3, 0, 1, |_, _| None, |_| 0.0), None);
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
        let best =
            (10.0f64 * 10.0 + 20.0 * 20.0).sqrt() + 30.0 + (10.0f64 * 10.0 + 30.0 * 30.0).sqrt();
        assert!((crate::metrics::length(&path) - best).abs() < 1e-3);
    }
}
