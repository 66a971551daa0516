//! Visible space and the paper's visibility graph: the blob's local one (Algorithm 1 steps 3–4,
//! §III.B), searched by the roadmap's A*-guided Dijkstra (`crate::roadmap`).
//!
//! Twin: `gapath_rs.reference.visibility`.

use std::cell::RefCell;

use crate::environment::Environment;
use crate::geometry::{Corner, P2};
use crate::memo::Remembered;
use crate::rng::Stream;
use crate::roadmap::shortest_path;

/// Random draws tried when looking for a visible point.
pub const VISIBLE_TRIES: usize = 32;

/// Up to this many blob members, a detour edge is tested against each member directly.
const DIRECT_MEMBERS: usize = 8;

/// Blob sizes a detour tries in turn: a small blob is cheap, a larger one is needed when the small
/// one does not connect the two points.
pub const BLOB_LEVELS: [usize; 3] = [8, 32, 128];

/// The shortest detour from a to b around obstacle k (§III.B): the visibility graph of a, b and the
/// free expanded vertices of k's blob (k and the obstacles overlapping it), edges that enter the
/// blob deleted, then Dijkstra ([`shortest_path`], tangent edges only). When that detour runs into
/// obstacles outside the blob, the same nodes are searched again with the edges that enter *any*
/// obstacle deleted; the blob grows through `BLOB_LEVELS` until a detour free of every obstacle
/// is found. Returns the points to insert between a and b (the first blob-only detour when no free one
/// exists, so the repair still makes progress), or `None` (also once `halted` says to give up).
pub fn detour(
    env: &Environment,
    a: P2,
    b: P2,
    k: usize,
    halted: &dyn Fn() -> bool,
) -> Option<Vec<P2>> {
    free_detour(env, a, b, k, halted).map(|(q, _)| q)
}

/// A detour and whether it is free of every obstacle (see [`free_detour`]).
type Detour = Option<(Vec<P2>, bool)>;

/// The most detours a thread remembers (see [`free_detour`]).
const SEEN_DETOURS_MAX: usize = 1 << 12;

thread_local! {
    /// Detours found before, per (a, b, obstacle): a GA asks for the same ones again and again (a
    /// child keeps its parents' blocked segments), about half of them in the paper's scenarios.
    static SEEN_DETOURS: RefCell<Remembered<[u64; 5], Detour>> =
        RefCell::new(Remembered::new(SEEN_DETOURS_MAX));
}

/// [`detour`], with whether the detour is free of every obstacle (false for the blob-only fallback).
/// Remembered per thread: the same question gets the same answer without a search (one cut short
/// by `halted` is not kept).
pub fn free_detour(env: &Environment, a: P2, b: P2, k: usize, halted: &dyn Fn() -> bool) -> Detour {
    let key = [
        a.x.to_bits(),
        a.y.to_bits(),
        b.x.to_bits(),
        b.y.to_bits(),
        k as u64,
    ];
    if let Some(found) = SEEN_DETOURS.with(|s| s.borrow_mut().get(env.id(), &key)) {
        return found;
    }
    let found = search_detour(env, a, b, k, halted);
    if !halted() {
        SEEN_DETOURS.with(|s| s.borrow_mut().put(env.id(), key, found.clone()));
    }
    found
}

/// [`free_detour`] without the memory: the blob's visibility graphs, searched.
fn search_detour(env: &Environment, a: P2, b: P2, k: usize, halted: &dyn Fn() -> bool) -> Detour {
    let blob = env.blob(k);
    let mut nodes: Vec<Corner> = Vec::new();
    // Membership mask for the broad-phase test, needed only once the group outgrows DIRECT_MEMBERS.
    let mut member = if blob.len() > DIRECT_MEMBERS {
        vec![false; env.obstacles.len()]
    } else {
        Vec::new()
    };
    let mut used = 0;
    let mut fallback: Option<Vec<P2>> = None;
    for level in BLOB_LEVELS {
        let group = &blob[..level.min(blob.len())];
        if group.len() == used {
            break;
        }
        for &j in &group[used..] {
            nodes.extend_from_slice(env.obstacle_corners(j));
            if let Some(m) = member.get_mut(j) {
                *m = true;
            }
        }
        used = group.len();
        // Few members: test them directly; many: let the broad phase find the candidates.
        let blob_free = |p: P2, q: P2| {
            if group.len() <= DIRECT_MEMBERS {
                !group.iter().any(|&j| env.obstacle_blocks_fast(j, p, q))
            } else {
                !env.member_blocks(p, q, &member)
            }
        };
        let Some(local) = shortest_path(a, b, &nodes, Some(env.corner_slack()), blob_free, halted)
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
            return Some((local, true));
        }
        // Around outside obstacles the path may bend at a blob corner the other way: no tangent rule.
        if let Some(global) =
            shortest_path(a, b, &nodes, None, |p, q| env.segment_free(p, q), halted)
        {
            return Some((global, true));
        }
        fallback.get_or_insert(local);
    }
    fallback.map(|q| (q, false))
}

/// A random point of the visible space of `origin` (a point the robot reaches from it in a straight
/// line): the first of up to `VISIBLE_TRIES` uniform draws in the bounds that is visible. `None` when
/// none is.
pub fn visible_point(env: &Environment, origin: P2, s: &mut Stream) -> Option<P2> {
    let [x0, y0, x1, y1] = env.bounds;
    let r = env.robot_radius;
    for _ in 0..VISIBLE_TRIES {
        let x = s.range(x0 + r, x1 - r);
        let y = s.range(y0 + r, y1 - r);
        let p = P2::new(x, y);
        if env.segment_free(origin, p) {
            return Some(p);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::never;
    use crate::geometry::Shape;
    use crate::rng::Stream;
    use crate::roadmap::roadmap_path;
    use crate::roadmap::tests::random_field;

    fn square_env() -> Environment {
        Environment::new(
            [-10.0, -10.0, 10.0, 10.0],
            vec![Shape::rect(P2::new(1.0, -1.0), P2::new(3.0, 1.0)).unwrap()],
            0.0,
        )
        .unwrap()
    }

    #[test]
    fn shortest_path_ties_go_to_the_lowest_node() {
        // Below (corners 0, 1) and above (corners 3, 2) the square are mirror images, equally long.
        let env = square_env();
        let c = env.corners();
        let (a, b) = (P2::new(0.0, 0.0), P2::new(4.0, 0.0));
        for slack in [Some(env.corner_slack()), None] {
            let p = shortest_path(a, b, c, slack, |p, q| env.segment_free(p, q), &never).unwrap();
            assert_eq!(p, vec![c[0].p, c[1].p]);
        }
        assert_eq!(shortest_path(a, b, c, None, |_, _| false, &never), None);
        let free = P2::new(0.0, 5.0);
        assert_eq!(roadmap_path(&env, a, free), Some(vec![]));
    }

    #[test]
    fn tangent_rule_keeps_the_shortest_length() {
        // The reduced graph (tangent edges only) and the full one give the same shortest length.
        let mut s = Stream::new(5, 0, 0, 77);
        let mut compared = 0;
        for trial in 0..40 {
            let obstacles: Vec<Shape> = (0..12)
                .map(|_| {
                    let (x, y) = (s.range(5.0, 85.0), s.range(5.0, 85.0));
                    let (w, h) = (s.range(2.0, 12.0), s.range(2.0, 12.0));
                    Shape::rect(P2::new(x, y), P2::new(x + w, y + h)).unwrap()
                })
                .collect();
            let env = Environment::new([0.0, 0.0, 100.0, 100.0], obstacles, 0.0).unwrap();
            let (a, b) = (
                P2::new(1.0, 1.0 + trial as f64),
                P2::new(99.0, 99.0 - trial as f64),
            );
            if !(env.point_free(a) && env.point_free(b)) {
                continue;
            }
            let len = |inner: Option<Vec<P2>>| {
                inner.map(|v| {
                    let mut p = vec![a];
                    p.extend(v);
                    p.push(b);
                    crate::metrics::path_length(&p)
                })
            };
            let reduced = len(roadmap_path(&env, a, b));
            let full = len(shortest_path(
                a,
                b,
                env.corners(),
                None,
                |p, q| env.segment_free(p, q),
                &never,
            ));
            match (reduced, full) {
                (Some(r), Some(f)) => {
                    assert!((r - f).abs() <= 1e-9 * f, "{trial}: {r} vs {f}");
                    compared += 1;
                }
                (r, f) => assert_eq!(r.is_some(), f.is_some(), "{trial}"),
            }
        }
        assert!(compared >= 20, "only {compared} scenes compared");
    }

    #[test]
    fn remembered_detours_are_those_searched() {
        // The same detours asked twice of each of two environments in turn (one thread): the
        // remembered answer is the search's, for that environment.
        let mut st = Stream::new(12, 0, 0, 0);
        let envs: Vec<Environment> = (0..2)
            .map(|case| {
                let shapes = random_field(&mut st, case);
                Environment::new([0.0, 0.0, 100.0, 100.0], shapes, 0.0).unwrap()
            })
            .collect();
        let mut asked = Vec::new();
        for env in &envs {
            for _ in 0..40 {
                let a = P2::new(st.range(0.0, 100.0), st.range(0.0, 100.0));
                let b = P2::new(st.range(0.0, 100.0), st.range(0.0, 100.0));
                if let Some(k) = env.blocking_obstacle(a, b) {
                    asked.push((a, b, k));
                }
            }
        }
        assert!(asked.len() > 20);
        for _ in 0..2 {
            for &(a, b, k) in &asked {
                for env in &envs {
                    let k = k.min(env.obstacles.len() - 1);
                    let searched = search_detour(env, a, b, k, &never);
                    assert_eq!(free_detour(env, a, b, k, &never), searched);
                }
            }
        }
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
        let d = detour(&env, a, b, 0, &never).unwrap();
        assert_eq!(d.len(), 2);
        let mut path = vec![a];
        path.extend(d);
        path.push(b);
        assert_eq!(env.count_infeasible(&path), 0);
        let best =
            (10.0f64 * 10.0 + 20.0 * 20.0).sqrt() + 30.0 + (10.0f64 * 10.0 + 30.0 * 30.0).sqrt();
        assert!((crate::metrics::path_length(&path) - best).abs() < 1e-3);
    }
}
