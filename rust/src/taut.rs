//! Which edges of the roadmap can lie on a shortest path: tangent to the obstacle at each corner
//! end, and taut where the path bends (it bends around the corner's own obstacle). The search of
//! `crate::roadmap` prunes by them; its Rust tests prove the pruned search gives the plain one's paths.

use crate::geometry::{dist, Corner, P2};

/// The taut-path rule at a settled corner u reached from p: a shortest path that bends at u bends
/// around u's own obstacle (the union's convex corners are its members' corners), so an edge u→v
/// turning the other way is never on one — a shorter path cuts inside the turn, through the
/// corners there. Only a clear turn is pruned (by more than `TAUT_EPS` radians plus the tangent
/// rule's slack), so that a pruned edge is longer than the best by far more than rounding: the
/// search settles the same nodes with the same distances and parents, with fewer entries.
pub(crate) struct Taut {
    /// p→u, its length, and the side (+1 left, −1 right) of it where u's obstacle lies.
    w: P2,
    len: f64,
    pub(crate) side: f64,
    slack: f64,
}

/// The least turn (radians) the taut-path rule prunes (see [`Taut`]).
const TAUT_EPS: f64 = 1e-6;

impl Taut {
    /// The rule at node u (a corner, reached from `pp`); `None` at a or b, without the tangent
    /// rule (a detour's graph may lack the corners a shortcut needs), or when p→u runs along an
    /// edge of u's obstacle (no side to bend around).
    #[inline]
    pub(crate) fn at(
        corners: &[Corner],
        slack: Option<f64>,
        u: usize,
        pp: P2,
        pu: P2,
    ) -> Option<Taut> {
        let slack = slack?;
        let c = corners.get(u.checked_sub(2)?)?;
        let w = P2::new(pu.x - pp.x, pu.y - pp.y);
        let len = dist(pp, pu);
        // Which side of p→u each edge of the wedge is on, 0 when within the rule's angle of it.
        let m = TAUT_EPS * len + slack;
        let (s1, s2) = (c.edge_side(w, c.d1, m), c.edge_side(w, c.d2, m));
        let side = if s1 != 0 { s1 } else { s2 };
        // Both edges on one side (the tangent rule let p→u in; a side each would be no bend).
        (side != 0 && s1 * s2 >= 0).then_some(Taut {
            w,
            len,
            side: f64::from(side),
            slack,
        })
    }

    /// True when u→v (of length `len`, v a corner) has u's obstacle `cu` on its other side than
    /// p→u had it: it doubles back (a path that does not touch u is shorter).
    #[inline]
    pub(crate) fn doubles_back(&self, cu: &Corner, pu: P2, pv: P2, len: f64) -> bool {
        let w = P2::new(pv.x - pu.x, pv.y - pu.y);
        let s = cu.side(w, len, self.slack);
        s != 0 && f64::from(s) != self.side
    }

    /// True when u→v (of length `len`) turns away from u's obstacle, clearly: pruned.
    #[inline]
    pub(crate) fn slack_turn(&self, pu: P2, pv: P2, len: f64) -> bool {
        let t = self.w.x * (pv.y - pu.y) - self.w.y * (pv.x - pu.x);
        let m = TAUT_EPS * self.len * len + self.slack * (self.len + len);
        t * self.side < 0.0 && t.abs() > m
    }
}

/// The reduced graph's rule for the edge u→v of length `len` (nodes as in `crate::roadmap`'s search: 0 is a, 1 is b, then corners + 2): tangent to
/// the obstacle at each corner end; always true without `slack`. Twin: `_tangent_ends`.
#[inline]
pub(crate) fn tangent_ends(
    corners: &[Corner],
    slack: Option<f64>,
    u: usize,
    v: usize,
    pu: P2,
    pv: P2,
    len: f64,
) -> bool {
    let Some(slack) = slack else {
        return true;
    };
    let w = P2::new(pv.x - pu.x, pv.y - pu.y);
    (u < 2 || corners[u - 2].tangent(w, len, slack))
        && (v < 2 || corners[v - 2].tangent(w, len, slack))
}
