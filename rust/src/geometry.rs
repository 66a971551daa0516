//! Shapes and the segment-versus-shape predicates (paper §II.B).
//!
//! Twin: `gapath_rs.reference.geometry`.
//!
//! Every decision (is this segment free?) is a closed-form test written the same way, operation for
//! operation, in `gapath_rs.reference.geometry`, so the two planners take the same branch on every
//! input. The one tolerance policy for grazing contacts:
//!
//! * point robot (radius 0): a segment is blocked by a shape when some point of it lies strictly
//!   deeper than `tol` inside the shape (its distance to the boundary exceeds `tol`);
//! * robot radius `r > 0`: blocked when the segment's distance to the shape is below `r - tol`.
//!
//! `tol` is `TOL_REL` times the workspace diagonal, so touching a boundary (up to rounding) is allowed.

/// Grazing tolerance, relative to the workspace diagonal.
pub const TOL_REL: f64 = 1e-9;

/// A point or vector in the plane, in workspace units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct P2 {
    pub x: f64,
    pub y: f64,
}

impl P2 {
    #[inline]
    pub const fn new(x: f64, y: f64) -> Self {
        P2 { x, y }
    }
}

/// Orders two floats as Python's `sorted` does: −0.0 equals +0.0 (adding +0.0 turns −0.0 into +0.0),
/// so that ties fall to the same index tie-break on both sides.
#[inline]
pub fn cmp_f64(a: f64, b: f64) -> std::cmp::Ordering {
    (a + 0.0).total_cmp(&(b + 0.0))
}

/// Euclidean distance between two points, `sqrt(dx² + dy²)` (Eq. 4).
#[inline]
pub fn dist(a: P2, b: P2) -> f64 {
    let dx = b.x - a.x;
    let dy = b.y - a.y;
    (dx * dx + dy * dy).sqrt()
}

/// Twice the signed area of (a, b, c): positive when c is left of a→b.
#[inline]
pub fn orient(a: P2, b: P2, c: P2) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

/// Parameter in [0, 1] of the point of segment a→b closest to p (0 for a degenerate segment).
#[inline]
pub fn closest_param(p: P2, a: P2, b: P2) -> f64 {
    let dx = b.x - a.x;
    let dy = b.y - a.y;
    let l2 = dx * dx + dy * dy;
    if l2 > 0.0 {
        let t = ((p.x - a.x) * dx + (p.y - a.y) * dy) / l2;
        t.clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// Distance from point p to segment a→b.
#[inline]
pub fn dist_point_segment(p: P2, a: P2, b: P2) -> f64 {
    let t = closest_param(p, a, b);
    let q = P2::new(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
    dist(p, q)
}

/// True when segments a→b and c→d cross at a point interior to both (strict orientation signs).
#[inline]
pub fn segments_cross(a: P2, b: P2, c: P2, d: P2) -> bool {
    let o1 = orient(a, b, c);
    let o2 = orient(a, b, d);
    let o3 = orient(c, d, a);
    let o4 = orient(c, d, b);
    ((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0))
        && ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0))
}

/// Distance between segments a→b and c→d (0 when they cross).
#[inline]
pub fn dist_segment_segment(a: P2, b: P2, c: P2, d: P2) -> f64 {
    if segments_cross(a, b, c, d) {
        return 0.0;
    }
    dist_point_segment(a, c, d)
        .min(dist_point_segment(b, c, d))
        .min(dist_point_segment(c, a, b))
        .min(dist_point_segment(d, a, b))
}

/// Even-odd point-in-polygon test (points on the boundary may go either way: callers add depth).
pub fn point_in_polygon(p: P2, pts: &[P2]) -> bool {
    let mut inside = false;
    let mut j = pts.len() - 1;
    for i in 0..pts.len() {
        let pi = pts[i];
        let pj = pts[j];
        if (pi.y > p.y) != (pj.y > p.y) {
            let xint = (pj.x - pi.x) * (p.y - pi.y) / (pj.y - pi.y) + pi.x;
            if p.x < xint {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// Distance from p to the boundary of a closed polygon.
pub fn dist_point_boundary(p: P2, pts: &[P2]) -> f64 {
    let mut best = f64::INFINITY;
    let mut j = pts.len() - 1;
    for i in 0..pts.len() {
        best = best.min(dist_point_segment(p, pts[j], pts[i]));
        j = i;
    }
    best
}

/// Distance from segment a→b to a closed polygon region (0 when they meet).
pub fn dist_segment_polygon(a: P2, b: P2, pts: &[P2]) -> f64 {
    if point_in_polygon(a, pts) {
        return 0.0;
    }
    let mut best = f64::INFINITY;
    let mut j = pts.len() - 1;
    for i in 0..pts.len() {
        best = best.min(dist_segment_segment(a, b, pts[j], pts[i]));
        j = i;
    }
    best
}

/// True when some point of a→b satisfies `n·x - off < -depth` for every half-plane (Cyrus–Beck clip).
#[inline]
pub fn segment_enters_halfplanes(
    a: P2,
    b: P2,
    normals: &[P2],
    offsets: &[f64],
    depth: f64,
) -> bool {
    let mut lo = 0.0_f64;
    let mut hi = 1.0_f64;
    for (n, off) in normals.iter().zip(offsets) {
        let fa = n.x * a.x + n.y * a.y - off + depth;
        let fb = n.x * b.x + n.y * b.y - off + depth;
        if fa < 0.0 && fb < 0.0 {
            continue;
        }
        if fa >= 0.0 && fb >= 0.0 {
            return false;
        }
        let t = fa / (fa - fb);
        if fa >= 0.0 {
            lo = lo.max(t);
        } else {
            hi = hi.min(t);
        }
        if lo >= hi {
            return false;
        }
    }
    lo < hi
}

/// True when some point of a→b lies inside the simple polygon deeper than `depth`.
///
/// The segment is cut at the parameters where polygon vertices touch it; each open piece is then
/// either wholly inside or wholly outside unless it properly crosses an edge, so one midpoint decides.
pub fn segment_enters_simple(a: P2, b: P2, pts: &[P2], depth: f64, ts: &mut Vec<f64>) -> bool {
    let seg = Cut::new(a, b, depth, ts);
    let mut j = pts.len() - 1;
    for i in 0..pts.len() {
        let (p, q) = (pts[j], pts[i]);
        j = i;
        if seg.crosses_or_cuts(p, q, ts) {
            return true;
        }
    }
    seg.some_piece_inside(ts, |m| {
        point_in_polygon(m, pts) && dist_point_boundary(m, pts) > depth
    })
}

/// The walk of [`segment_enters_simple`] over a segment, shared with `edge_grid` (which visits
/// only the edges near it): the cut parameters go to `ts`.
pub struct Cut {
    a: P2,
    b: P2,
    dx: f64,
    dy: f64,
    l2: f64,
    l: f64,
    depth: f64,
}

impl Cut {
    /// The walk over a→b at `depth`; `ts` starts as [0, 1].
    pub fn new(a: P2, b: P2, depth: f64, ts: &mut Vec<f64>) -> Cut {
        let dx = b.x - a.x;
        let dy = b.y - a.y;
        let l2 = dx * dx + dy * dy;
        ts.clear();
        ts.push(0.0);
        ts.push(1.0);
        Cut {
            a,
            b,
            dx,
            dy,
            l2,
            l: l2.sqrt(),
            depth,
        }
    }

    /// Edge p→q: true when the segment properly crosses it (beyond depth on both sides of both);
    /// else, when p lies within depth of the segment, its parameter is a cut.
    #[inline]
    pub fn crosses_or_cuts(&self, p: P2, q: P2, ts: &mut Vec<f64>) -> bool {
        let (a, b, depth) = (self.a, self.b, self.depth);
        if self.l2 > 0.0 {
            let le = dist(p, q);
            let s1 = orient(p, q, a) / le;
            let s2 = orient(p, q, b) / le;
            let s3 = orient(a, b, p) / self.l;
            let s4 = orient(a, b, q) / self.l;
            if ((s1 > depth && s2 < -depth) || (s1 < -depth && s2 > depth))
                && ((s3 > depth && s4 < -depth) || (s3 < -depth && s4 > depth))
            {
                return true;
            }
            let t = closest_param(p, a, b);
            let c = P2::new(a.x + t * self.dx, a.y + t * self.dy);
            if dist(c, p) <= depth {
                ts.push(t);
            }
        }
        false
    }

    /// After the edges: true when the midpoint of some piece between the sorted cuts (a cut seen
    /// twice gives an empty piece, skipped) is `inside_deep`.
    pub fn some_piece_inside(&self, ts: &mut [f64], inside_deep: impl Fn(P2) -> bool) -> bool {
        ts.sort_by(|u, v| cmp_f64(*u, *v));
        for k in 1..ts.len() {
            let (t0, t1) = (ts[k - 1], ts[k]);
            if t1 > t0 || self.l2 == 0.0 {
                let tm = 0.5 * (t0 + t1);
                if inside_deep(P2::new(self.a.x + tm * self.dx, self.a.y + tm * self.dy)) {
                    return true;
                }
            }
            if self.l2 == 0.0 {
                break;
            }
        }
        false
    }
}

/// The first pair (i, j), i < j, of non-adjacent edges of the closed polygon that meet (edge i
/// runs from point i to point i + 1), or `None`. A sweep over the edges' x-extents compares only
/// edges whose boxes overlap: the answer of comparing every pair, in about n log n for a polygon
/// that does not fold over itself much. Twin: `reference.geometry.meeting_edges`.
pub fn meeting_edges(points: &[P2]) -> Option<(usize, usize)> {
    let n = points.len();
    let edge = |k: usize| (points[k], points[(k + 1) % n]);
    let boxes: Vec<[f64; 4]> = (0..n)
        .map(|k| {
            let (a, b) = edge(k);
            [a.x.min(b.x), a.x.max(b.x), a.y.min(b.y), a.y.max(b.y)]
        })
        .collect();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&u, &v| cmp_f64(boxes[u][0], boxes[v][0]).then(u.cmp(&v)));
    let mut best: Option<(usize, usize)> = None;
    let mut active: Vec<usize> = Vec::new();
    for e in order {
        let [x0, _, y0, y1] = boxes[e];
        active.retain(|&f| boxes[f][1] >= x0);
        for &f in &active {
            if boxes[f][3] < y0 || boxes[f][2] > y1 {
                continue;
            }
            let (i, j) = (e.min(f), e.max(f));
            // Adjacent edges share a vertex; any other contact is a self-intersection.
            if j == i + 1 || (i == 0 && j == n - 1) {
                continue;
            }
            let ((a, b), (c, d)) = (edge(i), edge(j));
            if (segments_cross(a, b, c, d) || dist_segment_segment(a, b, c, d) == 0.0)
                && best.map_or(true, |bp| (i, j) < bp)
            {
                best = Some((i, j));
            }
        }
        active.push(e);
    }
    best
}

/// An obstacle: a closed set in the plane.
#[derive(Clone, Debug)]
pub enum Shape {
    /// Axis-aligned rectangle (the paper's squares).
    Rect { min: P2, max: P2 },
    /// Disc.
    Circle { center: P2, radius: f64 },
    /// Convex polygon, counter-clockwise, with outward unit edge normals and offsets (`n·x <= off` inside).
    Convex {
        pts: Vec<P2>,
        normals: Vec<P2>,
        offsets: Vec<f64>,
    },
    /// Simple (possibly non-convex) polygon, counter-clockwise.
    Simple { pts: Vec<P2> },
}

/// Hard-coded unit directions every 22.5°, so Rust and Python place circle vertices identically.
#[allow(clippy::approx_constant)] // the digits are the shared table's, not std's constants
const DIR16: [(f64, f64); 16] = [
    (1.0, 0.0),
    (0.9238795325112867, 0.3826834323650898),
    (0.7071067811865476, 0.7071067811865476),
    (0.3826834323650898, 0.9238795325112867),
    (0.0, 1.0),
    (-0.3826834323650898, 0.9238795325112867),
    (-0.7071067811865476, 0.7071067811865476),
    (-0.9238795325112867, 0.3826834323650898),
    (-1.0, 0.0),
    (-0.9238795325112867, -0.3826834323650898),
    (-0.7071067811865476, -0.7071067811865476),
    (-0.3826834323650898, -0.9238795325112867),
    (0.0, -1.0),
    (0.3826834323650898, -0.9238795325112867),
    (0.7071067811865476, -0.7071067811865476),
    (0.9238795325112867, -0.3826834323650898),
];
/// 1 / cos(11.25°): circumradius of the 16-gon whose apothem is 1.
const SEC16: f64 = 1.0195911582083184;

/// Twice the signed area (shoelace, summed left to right).
fn signed_area2(pts: &[P2]) -> f64 {
    let mut s = 0.0;
    for i in 0..pts.len() {
        let p = pts[i];
        let q = pts[(i + 1) % pts.len()];
        s += p.x * q.y - q.x * p.y;
    }
    s
}

fn check_point(p: P2, what: &str) -> Result<(), String> {
    if p.x.is_finite() && p.y.is_finite() {
        Ok(())
    } else {
        Err(format!(
            "{what}: coordinates must be finite, got ({}, {})",
            p.x, p.y
        ))
    }
}

impl Shape {
    /// An axis-aligned rectangle from its lower-left and upper-right corners.
    pub fn rect(min: P2, max: P2) -> Result<Shape, String> {
        check_point(min, "rect min")?;
        check_point(max, "rect max")?;
        if !(max.x > min.x && max.y > min.y) {
            return Err(format!(
                "rect: max must exceed min in x and y (non-positive size), got min ({}, {}) max ({}, {})",
                min.x, min.y, max.x, max.y
            ));
        }
        Ok(Shape::Rect { min, max })
    }

    /// A disc; the radius must be positive.
    pub fn circle(center: P2, radius: f64) -> Result<Shape, String> {
        check_point(center, "circle center")?;
        if !(radius.is_finite() && radius > 0.0) {
            return Err(format!(
                "circle: radius must be positive and finite, got {radius}"
            ));
        }
        Ok(Shape::Circle { center, radius })
    }

    /// A simple polygon in either orientation; stored counter-clockwise, convex ones with normals.
    pub fn polygon(points: &[P2]) -> Result<Shape, String> {
        if points.len() < 3 {
            return Err(format!(
                "polygon: needs at least 3 points, got {}",
                points.len()
            ));
        }
        for (i, p) in points.iter().enumerate() {
            check_point(*p, &format!("polygon point {i}"))?;
        }
        let n = points.len();
        for i in 0..n {
            if points[i] == points[(i + 1) % n] {
                return Err(format!("polygon: point {i} is repeated by the next point"));
            }
        }
        if let Some((i, j)) = meeting_edges(points) {
            return Err(format!(
                "polygon: self-intersecting (edges {i} and {j} meet)"
            ));
        }
        let area2 = signed_area2(points);
        if area2 == 0.0 {
            return Err("polygon: zero area".to_string());
        }
        let mut pts = points.to_vec();
        if area2 < 0.0 {
            pts.reverse();
        }
        let convex = (0..n).all(|i| orient(pts[i], pts[(i + 1) % n], pts[(i + 2) % n]) >= 0.0);
        if !convex {
            return Ok(Shape::Simple { pts });
        }
        Ok(Shape::convex(pts))
    }

    /// The convex polygon of counter-clockwise `pts` with its outward unit normals and offsets.
    fn convex(pts: Vec<P2>) -> Shape {
        let n = pts.len();
        let mut normals = Vec::with_capacity(n);
        let mut offsets = Vec::with_capacity(n);
        for i in 0..n {
            let p = pts[i];
            let q = pts[(i + 1) % n];
            let le = dist(p, q);
            let nrm = P2::new((q.y - p.y) / le, -(q.x - p.x) / le);
            offsets.push(nrm.x * p.x + nrm.y * p.y);
            normals.push(nrm);
        }
        Shape::Convex {
            pts,
            normals,
            offsets,
        }
    }

    /// This shape moved by `d` (a polygon keeps its kind; a convex one's half-planes are
    /// recomputed from the moved points, as its constructor does).
    pub fn translated(&self, d: P2) -> Shape {
        let by = |p: &P2| P2::new(p.x + d.x, p.y + d.y);
        match self {
            Shape::Rect { min, max } => Shape::Rect {
                min: by(min),
                max: by(max),
            },
            Shape::Circle { center, radius } => Shape::Circle {
                center: by(center),
                radius: *radius,
            },
            Shape::Convex { pts, .. } => Shape::convex(pts.iter().map(by).collect()),
            Shape::Simple { pts } => Shape::Simple {
                pts: pts.iter().map(by).collect(),
            },
        }
    }

    /// Axis-aligned bounding box (min, max).
    pub fn aabb(&self) -> (P2, P2) {
        match self {
            Shape::Rect { min, max } => (*min, *max),
            Shape::Circle { center, radius } => (
                P2::new(center.x - radius, center.y - radius),
                P2::new(center.x + radius, center.y + radius),
            ),
            Shape::Convex { pts, .. } | Shape::Simple { pts } => {
                let mut lo = pts[0];
                let mut hi = pts[0];
                for p in pts {
                    lo = P2::new(lo.x.min(p.x), lo.y.min(p.y));
                    hi = P2::new(hi.x.max(p.x), hi.y.max(p.y));
                }
                (lo, hi)
            }
        }
    }

    /// True when segment a→b is blocked by this shape for a robot of radius `r` (see module docs).
    /// A radius not above `tol` counts as a point robot (else `r - tol` would make every shape transparent).
    pub fn blocks_segment(&self, a: P2, b: P2, r: f64, tol: f64, scratch: &mut Vec<f64>) -> bool {
        if r > tol {
            return self.distance_to_segment(a, b) < r - tol;
        }
        match self {
            Shape::Rect { min, max } => {
                let normals = [
                    P2::new(-1.0, 0.0),
                    P2::new(1.0, 0.0),
                    P2::new(0.0, -1.0),
                    P2::new(0.0, 1.0),
                ];
                let offsets = [-min.x, max.x, -min.y, max.y];
                segment_enters_halfplanes(a, b, &normals, &offsets, tol)
            }
            Shape::Circle { center, radius } => dist_point_segment(*center, a, b) < radius - tol,
            Shape::Convex {
                normals, offsets, ..
            } => segment_enters_halfplanes(a, b, normals, offsets, tol),
            Shape::Simple { pts } => segment_enters_simple(a, b, pts, tol, scratch),
        }
    }

    /// Distance from segment a→b to this shape (0 when they meet), closed form.
    pub fn distance_to_segment(&self, a: P2, b: P2) -> f64 {
        match self {
            Shape::Rect { min, max } => {
                let pts = [*min, P2::new(max.x, min.y), *max, P2::new(min.x, max.y)];
                dist_segment_polygon(a, b, &pts)
            }
            Shape::Circle { center, radius } => {
                (dist_point_segment(*center, a, b) - radius).max(0.0)
            }
            Shape::Convex { pts, .. } | Shape::Simple { pts } => dist_segment_polygon(a, b, pts),
        }
    }

    /// Detour vertices for the visibility graph: the shape's convex corners pushed out by `e`, so that
    /// each lies at distance `e` from the adjacent edge lines (circles: a circumscribed 16-gon), each
    /// with the directions of the shape's two edges at that corner (what the tangency test needs).
    ///
    /// With `rounded`, each convex polygon or rectangle corner becomes the corners of the outer
    /// polygon of the arc of radius `e` around it (the true inflated corner), `ceil(φ / ROUND_STEP)`
    /// of them for an exterior angle φ, so that they lie at most `ROUND_ERR · e` outside the arc.
    pub fn expanded_corners(&self, e: f64, rounded: bool) -> Vec<Corner> {
        match self {
            Shape::Rect { min, max } if rounded => {
                let pts = [*min, P2::new(max.x, min.y), *max, P2::new(min.x, max.y)];
                polygon_corners(&pts, e, true)
            }
            Shape::Rect { min, max } => {
                let (w, h) = (max.x - min.x, max.y - min.y);
                vec![
                    Corner::new(
                        P2::new(min.x - e, min.y - e),
                        P2::new(0.0, h),
                        P2::new(w, 0.0),
                    ),
                    Corner::new(
                        P2::new(max.x + e, min.y - e),
                        P2::new(-w, 0.0),
                        P2::new(0.0, h),
                    ),
                    Corner::new(
                        P2::new(max.x + e, max.y + e),
                        P2::new(0.0, -h),
                        P2::new(-w, 0.0),
                    ),
                    Corner::new(
                        P2::new(min.x - e, max.y + e),
                        P2::new(w, 0.0),
                        P2::new(0.0, -h),
                    ),
                ]
            }
            Shape::Circle { center, radius } => {
                let rr = (radius + e) * SEC16;
                (0..16)
                    .map(|i| {
                        let (c, s) = DIR16[i];
                        let (cp, sp) = DIR16[(i + 15) % 16];
                        let (cn, sn) = DIR16[(i + 1) % 16];
                        Corner::new(
                            P2::new(center.x + rr * c, center.y + rr * s),
                            P2::new(cp - c, sp - s),
                            P2::new(cn - c, sn - s),
                        )
                    })
                    .collect()
            }
            Shape::Convex { pts, .. } | Shape::Simple { pts } => polygon_corners(pts, e, rounded),
        }
    }
}

/// Relative error bound of the rounded corners: their outer polygon lies within `ROUND_ERR · e` of
/// the arc of radius `e` it replaces.
pub const ROUND_ERR: f64 = 0.01;
/// The angle one piece of a rounded corner spans: 2·acos(1 / (1 + ROUND_ERR)), radians.
pub const ROUND_STEP: f64 = 0.28167174713283466;

/// `n` rotated counter-clockwise by `a` radians.
#[inline]
fn rotate(n: P2, a: f64) -> P2 {
    let (c, s) = (a.cos(), a.sin());
    P2::new(n.x * c - n.y * s, n.x * s + n.y * c)
}

/// The expanded corners of a counter-clockwise polygon (see [`Shape::expanded_corners`]).
fn polygon_corners(pts: &[P2], e: f64, rounded: bool) -> Vec<Corner> {
    let n = pts.len();
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let p = pts[(i + n - 1) % n];
        let v = pts[i];
        let q = pts[(i + 1) % n];
        if orient(p, v, q) <= 0.0 {
            continue; // reflex or flat corners never carry a shortest path
        }
        let l1 = dist(p, v);
        let l2 = dist(v, q);
        let n1 = P2::new((v.y - p.y) / l1, -(v.x - p.x) / l1);
        let n2 = P2::new((q.y - v.y) / l2, -(q.x - v.x) / l2);
        let d_in = P2::new(p.x - v.x, p.y - v.y);
        let d_out = P2::new(q.x - v.x, q.y - v.y);
        let phi = (n1.x * n2.y - n1.y * n2.x).atan2(n1.x * n2.x + n1.y * n2.y);
        let pieces = if rounded {
            ((phi / ROUND_STEP).ceil() as usize).max(1)
        } else {
            1
        };
        if pieces == 1 {
            // The corner of the square around the rounded one: both edge lines pushed out by e.
            let k = e / (1.0 + n1.x * n2.x + n1.y * n2.y).max(0.1);
            out.push(Corner::new(
                P2::new(v.x + k * (n1.x + n2.x), v.y + k * (n1.y + n2.y)),
                d_in,
                d_out,
            ));
            continue;
        }
        // The outer polygon of the arc: its corners where consecutive tangents meet.
        let step = phi / pieces as f64;
        let rho = e / (0.5 * step).cos();
        for j in 0..pieces {
            let d = rotate(n1, (j as f64 + 0.5) * step);
            let d1 = if j == 0 {
                d_in
            } else {
                let m = rotate(n1, j as f64 * step);
                P2::new(m.y, -m.x)
            };
            let d2 = if j + 1 == pieces {
                d_out
            } else {
                let m = rotate(n1, (j + 1) as f64 * step);
                P2::new(-m.y, m.x)
            };
            out.push(Corner::new(
                P2::new(v.x + rho * d.x, v.y + rho * d.y),
                d1,
                d2,
            ));
        }
    }
    out
}

/// Angle (radians) below which a line counts as running along a corner's edge, besides the slack
/// (see `Corner::tangent`).
pub const TANGENT_EPS: f64 = 1e-9;

/// A convex corner of an obstacle, pushed out: a roadmap node. `d1`, `d2` point from the corner
/// along the shape's two edges there; the shape lies inside the wedge they span.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Corner {
    pub p: P2,
    pub d1: P2,
    pub d2: P2,
}

impl Corner {
    pub const fn new(p: P2, d1: P2, d2: P2) -> Self {
        Corner { p, d1, d2 }
    }

    /// True when the line through the corner in direction `w` does not cut the shape's wedge there
    /// (both edges on one side, or on the line): only such lines carry a shortest path through the
    /// corner (the bitangent rule of the reduced visibility graph). `len` is |w|. An edge within
    /// `TANGENT_EPS + slack / |w|` radians of the line counts as on it: the other end of the segment
    /// may sit up to `slack` off the edge's line (a start on an obstacle's boundary, while corners are
    /// pushed out by the margin), and two pushed-out corners of one edge line up only to rounding.
    #[inline]
    pub fn tangent(&self, w: P2, len: f64, slack: f64) -> bool {
        let m = TANGENT_EPS * len + slack;
        self.edge_side(w, self.d1, m) * self.edge_side(w, self.d2, m) >= 0
    }

    /// For a tangent line along `w` (see [`Corner::tangent`], same `len` and `slack`), the side of
    /// it (1 left, −1 right) where the corner's obstacle lies; 0 when both edges count as on it.
    /// A shortest path that bends here keeps the obstacle on one side going in and coming out.
    #[inline]
    pub fn side(&self, w: P2, len: f64, slack: f64) -> i32 {
        let m = TANGENT_EPS * len + slack;
        match self.edge_side(w, self.d1, m) {
            0 => self.edge_side(w, self.d2, m),
            s => s,
        }
    }

    /// The side of the line along `w` (through the corner) that edge direction `d` points to: 1
    /// left, −1 right, 0 when |w × d| ≤ m·|d| (on the line, up to m; m = angle·|w|).
    #[inline]
    pub fn edge_side(&self, w: P2, d: P2, m: f64) -> i32 {
        // Squared, without a square root.
        let s = w.x * d.y - w.y * d.x;
        if s * s <= m * m * (d.x * d.x + d.y * d.y) {
            0
        } else if s > 0.0 {
            1
        } else {
            -1
        }
    }
}

#[cfg(test)]
mod tests;
