"""Collision checks: the Rust core agrees with the reference on every input, and both agree with shapely
(an independent judge) wherever the segment is not within a tiny margin of grazing."""

import math

import gapath_rs
import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from scenes import (
    blocked_region,
    coord,
    scenario_files,
    scenarios,
    shapely_obstacles,
    union_depth_verdict,
)
from shapely.geometry import LineString, Point

seg = st.tuples(st.floats(-5, 135), st.floats(-5, 135), st.floats(-5, 135), st.floats(-5, 135))


def shapely_depth_verdict(o, line, r):
    """Shapely's verdict on one obstacle: 'blocked' (deeper than 1e-6), 'free' (shallower than 1e-8),
    or None (too close to call). Circles are judged exactly by their centre's distance."""
    if isinstance(o, gapath_rs.Circle):
        d = line.distance(Point(o.center)) - o.radius
    elif r > 0.0:
        from shapely.geometry import Polygon, box

        poly = box(*o.min, *o.max) if isinstance(o, gapath_rs.Rect) else Polygon(o.points)
        d = line.distance(poly)
    else:
        from shapely.geometry import Polygon, box

        poly = box(*o.min, *o.max) if isinstance(o, gapath_rs.Rect) else Polygon(o.points)
        if line.intersects(poly.buffer(-1e-6)):
            return "blocked"
        if not line.intersects(poly.buffer(-1e-8)):
            return "free"
        return None
    if d < r - 1e-6:
        return "blocked"
    if d > r - 1e-8:
        return "free"
    return None


@given(scenarios(), st.lists(seg, min_size=1, max_size=20))
def test_segment_free_agrees_with_reference_and_shapely(sc, segs):
    core = sc.core_environment()
    ref = sc.reference_environment()
    r = sc.robot_radius
    x0, y0, x1, y1 = sc.bounds
    for ax, ay, bx, by in segs:
        a, b = (ax, ay), (bx, by)
        got = core.segment_free(a, b)
        assert got == ref.segment_free(a, b), (a, b)
        line = LineString([a, b]) if a != b else Point(a)
        in_bounds = all(x0 + r <= p[0] <= x1 - r and y0 + r <= p[1] <= y1 - r for p in (a, b))
        m = r - 1e-6
        out_of_bounds = any(
            not (x0 + m <= p[0] <= x1 - m and y0 + m <= p[1] <= y1 - m) for p in (a, b)
        )
        if r == 0.0:
            # A point robot is judged against the union of the obstacles and the outside of the bounds.
            verdicts = [union_depth_verdict(blocked_region(sc), line)]
        else:
            verdicts = [shapely_depth_verdict(o, line, r) for o in sc.obstacles]
        if out_of_bounds:
            assert not got
        elif not in_bounds:
            continue  # within the tolerance of the bounds: either verdict is right
        elif "blocked" in verdicts:
            assert not got, (a, b)
        elif all(v == "free" for v in verdicts):
            assert got, (a, b)


@given(scenarios(), st.lists(st.tuples(coord, coord), min_size=2, max_size=8))
def test_path_queries_agree(sc, pts):
    core = sc.core_environment()
    ref = sc.reference_environment()
    assert core.count_infeasible(pts) == ref.count_infeasible(pts)
    c1, c2 = core.clearance(pts), ref.clearance(pts)
    # Clearance is a reported metric: parry's distance query in Rust, closed form in the reference.
    assert c1 == pytest.approx(c2, abs=1e-9)
    shapes = shapely_obstacles(sc)
    line = LineString(pts)
    assert c2 == pytest.approx(min(line.distance(s) for s in shapes) - sc.robot_radius, abs=1e-3)
    for a, b in zip(pts, pts[1:]):
        assert core.blocking_obstacle(a, b) == ref.blocking_obstacle(a, b)


@given(scenarios())
def test_detours_agree_and_avoid_the_blocking_obstacle(sc):
    from gapath_rs.reference.visibility import detour

    core = sc.core_environment()
    ref = sc.reference_environment()
    a, b = sc.start, sc.goal
    assume(ref.point_free(a) and ref.point_free(b))
    k = ref.blocking_obstacle(a, b)
    assume(k is not None)
    assert core.detour_vertices(k) == [c.p for c in ref.obstacle_corners(k)]
    d = detour(ref, a, b, k)
    assert core.detour(a, b, k) == d
    if d is not None:
        path = [a] + d + [b]
        assert len(path) > 2
        assert all(ref.point_free(p) for p in d)
        assert all(not ref.obstacle_blocks(k, p, q) for p, q in zip(path, path[1:]))


@given(scenarios())
def test_roadmap_paths_agree_and_are_free(sc):
    from gapath_rs.reference.roadmap import roadmap_path

    core, ref = sc.core_environment(), sc.reference_environment()
    a, b = sc.start, sc.goal
    assume(ref.point_free(a) and ref.point_free(b))
    got = core.roadmap_path(a, b)
    assert got == roadmap_path(ref, a, b)
    if got is not None:
        assert ref.count_infeasible([a] + got + [b]) == 0


@pytest.mark.parametrize("family", ["paper", "cluttered", "polygons", "maze", "dense"])
def test_roadmap_is_the_exact_shortest_path(family):
    # Rects and polygons: the reduced visibility graph holds the Euclidean shortest path, so the
    # roadmap must match the independent solver's length up to the corners' 1e-6 push-out.
    for f in scenario_files(family):
        sc = gapath_rs.load_scenario(f)
        inner = sc.core_environment().roadmap_path(sc.start, sc.goal)
        path = [sc.start] + inner + [sc.goal]
        length = float(np.sum(np.hypot(*np.diff(np.array(path), axis=0).T)))
        assert sc.shortest_length * (1 - 1e-9) <= length <= sc.shortest_length * (1 + 1e-4), f


def test_roadmap_reports_an_enclosed_goal():
    ring = [
        gapath_rs.Rect((40, 40), (60, 45)),
        gapath_rs.Rect((40, 55), (60, 60)),
        gapath_rs.Rect((40, 40), (45, 60)),
        gapath_rs.Rect((55, 40), (60, 60)),
    ]
    sc = gapath_rs.Scenario(bounds=(0, 0, 100, 100), start=(5, 5), goal=(50, 50), obstacles=ring)
    assert sc.core_environment().roadmap_path(sc.start, sc.goal) is None
    assert sc.core_environment().roadmap_path(sc.start, (95, 5)) == []  # in plain sight


def test_corner_tangent_rule():
    from gapath_rs.reference.geometry import Rect

    c = Rect((0, 0), (2, 1)).expanded_corners(0.0, False)[
        0
    ]  # lower-left corner, edges along +x and +y

    def tangent(w, slack=0.0):
        return c.tangent(w, math.hypot(*w), slack)

    assert tangent((1, -1)) and tangent((-1, 1))  # the line only touches the corner
    assert not tangent((1, 1)) and not tangent((-1, -1))  # it cuts through the rectangle
    assert tangent((1, 0)) and tangent((0, 1))  # along an edge
    assert tangent((1, 1e-12))  # along an edge up to rounding
    # A segment ending 1e-4 off the edge's line, 10 away: cut by 1e-5 rad, within a slack of 2e-4.
    assert not tangent((10, 1e-4)) and tangent((10, 1e-4), 2e-4)
    assert not tangent((10, 1e-2), 2e-4)
    assert tangent((0.0, 0.0))  # coincident ends: no line


def test_touching_boundary_is_allowed():
    sc = gapath_rs.Scenario(
        bounds=(0, 0, 10, 10),
        start=(0, 0),
        goal=(10, 10),
        obstacles=[gapath_rs.Rect((2, 2), (4, 4))],
    )
    env = sc.core_environment()
    assert env.segment_free((0, 2), (10, 2))  # along an edge
    assert env.segment_free((2, 6), (6, 2))  # x + y = 8 touches the corner (4, 4) only
    assert not env.segment_free((0, 6), (6, 0))  # x + y = 6 cuts through the square
    assert not env.segment_free((0, 3), (10, 3))
    assert env.segment_free((0, 0), (10, 0))  # along the bounds
    assert not env.segment_free((0, 0), (10.5, 0))  # leaves the bounds


def test_robot_radius_clearance():
    obs = [gapath_rs.Rect((4, 4), (6, 6))]
    sc = gapath_rs.Scenario(
        bounds=(0, 0, 10, 10), start=(1, 1), goal=(9, 1), obstacles=obs, robot_radius=1.0
    )
    env = sc.core_environment()
    assert env.segment_free((1, 2.9), (9, 2.9))
    assert not env.segment_free((1, 3.1), (9, 3.1))
    assert not env.segment_free((0.5, 2), (9, 2))  # the disc would leave the bounds


def test_overlapping_obstacles_and_nonconvex():
    L = gapath_rs.Polygon([(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)])
    sc = gapath_rs.Scenario(
        bounds=(-1, -1, 6, 6),
        start=(5, 5),
        goal=(-0.5, -0.5),
        obstacles=[L, gapath_rs.Circle((3, 3), 0.5)],
    )
    env = sc.core_environment()
    assert not env.segment_free((0, 0), (4, 2))  # inside the L, vertex to vertex
    assert env.segment_free((4, 2), (2, 4)) is False  # crosses the circle at (3, 3)
    assert env.segment_free((4, 2), (4, 5))
