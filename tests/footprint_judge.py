"""An independent judge of footprints (shapely): the footprint placed at densely sampled poses
along a line, an arc or a turn on the spot, and random cases for it. Used by
tests/test_footprint.py and benches/smoothing.py."""

import math

import gapath_rs
import numpy as np
import shapely
from gapath_rs import Footprint
from shapely.geometry import Polygon as SPolygon
from shapely.geometry import box

BOUNDS = (0.0, 0.0, 10.0, 10.0)


def placed(fp_points, poses):
    """The footprint at each pose (x, y, heading): shapely polygons, vectorised."""
    p = np.asarray(fp_points, dtype=float)
    x, y, h = (np.asarray(v, dtype=float)[:, None] for v in poses.T)
    c, s = np.cos(h), np.sin(h)
    xs = x + c * p[:, 0] - s * p[:, 1]
    ys = y + s * p[:, 0] + c * p[:, 1]
    return shapely.polygons(np.stack([xs, ys], axis=-1))


def motion_poses(kind, args, k):
    """k + 1 poses along a line (a, b), an arc (centre, radius, start, sweep) or a turn on the spot
    (p, heading, turn), heading along the motion."""
    t = np.linspace(0.0, 1.0, k + 1)
    if kind == "line":
        (ax, ay), (bx, by) = args
        h = math.atan2(by - ay, bx - ax)
        return np.column_stack((ax + t * (bx - ax), ay + t * (by - ay), np.full_like(t, h)))
    if kind == "arc":
        (cx, cy), r, start, sweep = args
        a = start + t * sweep
        return np.column_stack(
            (cx + r * np.cos(a), cy + r * np.sin(a), a + math.copysign(math.pi / 2, sweep))
        )
    (px, py), h, dh = args
    return np.column_stack((np.full_like(t, px), np.full_like(t, py), h + t * dh))


def random_footprint(rng):
    if rng.random() < 0.5:
        return Footprint.rect(rng.uniform(0.4, 1.5), rng.uniform(0.2, 0.8), rng.uniform(-0.2, 0.6))
    hull = shapely.MultiPoint(rng.uniform(-0.7, 0.7, size=(7, 2))).convex_hull
    return Footprint.polygon(list(hull.exterior.coords)[:-1])


def random_obstacle(rng):
    x, y = rng.uniform(1.0, 9.0, size=2)
    kind = rng.integers(3)
    if kind == 0:
        w, h = rng.uniform(0.1, 1.5, size=2)
        return gapath_rs.Rect((x, y), (x + w, y + h))
    if kind == 1:
        return gapath_rs.Circle((x, y), rng.uniform(0.05, 0.8))
    # A non-convex polygon: a star of random radii.
    a = rng.uniform(0, 2 * np.pi) + np.arange(6) * np.pi / 3 + rng.uniform(-0.3, 0.3, size=6)
    r = rng.uniform(0.2, 1.2, size=6)
    return gapath_rs.Polygon(list(zip(x + r * np.cos(a), y + r * np.sin(a))))


def random_motion(rng):
    kind = ("line", "arc", "turn")[rng.integers(3)]
    p = tuple(rng.uniform(1.0, 9.0, size=2))
    if kind == "line":
        return kind, (p, tuple(np.add(p, rng.uniform(-3, 3, size=2))))
    if kind == "arc":
        return kind, (
            p,
            rng.uniform(0.3, 3.0),
            rng.uniform(-np.pi, np.pi),
            rng.uniform(-np.pi, np.pi),
        )
    return kind, (p, rng.uniform(-np.pi, np.pi), rng.uniform(-np.pi, np.pi))


def inner_edge_case(rng):
    """An arc whose inner side's edge sweeps nearest the centre, and a small disc across that
    innermost radius, inside the sweep's angles: only the edge's envelope (not its corners'
    arcs, nor the footprint at either end) decides."""
    width = rng.uniform(0.3, 0.8)
    fp = Footprint.rect(rng.uniform(0.6, 1.2), width, rng.uniform(0.25, 0.35))
    radius = width / 2 + rng.uniform(0.1, 0.6)
    c, start, sweep = (
        (5.0, 5.0),
        rng.uniform(-np.pi, np.pi),
        rng.choice([-1, 1]) * rng.uniform(1.0, 3.0),
    )
    inner = radius - width / 2
    at = start + sweep * rng.uniform(0.3, 0.7)
    r = rng.uniform(0.01, 0.05)
    d = inner + rng.uniform(-1.5, 0.5) * r
    disc = gapath_rs.Circle((c[0] + d * math.cos(at), c[1] + d * math.sin(at)), r)
    return fp, [disc], "arc", (c, radius, start, sweep)


def exact_free(env, kind, args):
    return {
        "line": env.footprint_line_free,
        "arc": env.footprint_arc_free,
        "turn": env.footprint_turn_free,
    }[kind](*args)


def spread(kind, args, fp, k):
    """How far a point of the swept area can be from the nearest of the k + 1 sampled
    footprints: half the largest move of a point between two samples."""
    if kind == "line":
        return math.dist(*args) / k / 2
    c, r = (args[0], args[1]) if kind == "arc" else (args[0], 0.0)
    turn = abs(args[-1])
    return (r + fp.reach) * turn / k / 2


def poses_of(smooth, step):
    """Poses every `step` along a SmoothPath, with each turn on the spot sampled too."""
    rows = smooth.sample(step)
    out = [rows[:1]]
    for a, b in zip(rows[:-1], rows[1:]):
        if math.dist(a[:2], b[:2]) < 1e-12:
            dh = math.remainder(b[2] - a[2], 2 * math.pi)
            ts = np.linspace(0.0, 1.0, 200)[1:, None]
            out.append(np.column_stack((np.repeat([a[:2]], len(ts), 0), a[2] + ts[:, 0] * dh)))
        else:
            out.append(b[None])
    return np.vstack(out)


def footprint_hits(sc, fp, smooth, step=0.002):
    """Sampled poses whose footprint enters an obstacle or leaves the bounds by more than 1e-7."""
    from scenes import shapely_obstacles

    walls = shapely.unary_union(shapely_obstacles(sc))
    inside = box(*sc.bounds)
    polys = shapely.buffer(placed(fp.points, poses_of(smooth, step)), -1e-7)
    hits = shapely.intersects(polys, walls) if not walls.is_empty else np.zeros(len(polys), bool)
    return int(np.count_nonzero(hits | ~shapely.within(polys, inside)))


def sampled_verdict(env, kind, args, fp, obstacles, samples):
    """(exact free, the samples agree): free must mean no sampled footprint (inset by 1e-6)
    meets an obstacle or leaves the bounds; blocked must mean some sampled footprint grown by the
    samples' spacing (and 1e-6) comes that near one."""
    from scenes import shapely_obstacles

    # Everything outside the bounds (far enough to hold any motion here) is blocked.
    x0, y0, x1, y1 = BOUNDS
    outer = box(x0 - 100, y0 - 100, x1 + 100, y1 + 100).difference(box(*BOUNDS))
    walls = shapely.unary_union(
        shapely_obstacles(gapath_rs.Scenario(BOUNDS, (0.5, 0.5), (9.5, 9.5), tuple(obstacles)))
        + [outer]
    )
    shapely.prepare(walls)
    poses = motion_poses(kind, args, samples)
    free = exact_free(env, kind, args)
    if free:
        # Inset once in the robot's frame (a mitred buffer of a convex polygon is exact).
        inset = SPolygon(fp.points).buffer(-1e-6, join_style="mitre").exterior.coords[:-1]
        return free, not shapely.intersects(placed(inset, poses), walls).any()
    eps = spread(kind, args, fp, samples) + 1e-6
    polys = placed(fp.points, poses)
    # One sample that near is enough: in chunks, stopping at the first that has one.
    near = (
        shapely.dwithin(polys[i : i + 128], walls, eps).any() for i in range(0, len(polys), 128)
    )
    return free, any(near)


def random_case(rng, case):
    """A footprint, two obstacles and a motion: one case in four an arc whose inner edge decides."""
    if case % 4:
        return random_footprint(rng), [random_obstacle(rng) for _ in range(2)], *random_motion(rng)
    return inner_edge_case(rng)
