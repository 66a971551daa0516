"""No path through a wall: a point robot may touch the boundary of the union of the obstacles and of the
outside of the bounds, never its interior — for every method and for the roadmap, with obstacles that
touch (shared edges, T-junctions, flush with the bounds, corner to corner), judged by shapely."""

import json
import math
from pathlib import Path

import gapath_rs
import gapath_rs.reference as reference
import numpy as np
import pytest
from gapath_rs import maps
from gapath_rs.reference.ga import TRADE_MAX
from helpers import WallJudge, grid_pinches, grid_region, random_grid_points
from hypothesis import assume, given
from hypothesis import strategies as st
from scenes import SHARED, blocked_region
from shapely.geometry import LineString, Point

METHODS = ("traditional", "proposed", "ours")
FAST = {"max_generations": 25}


def wall_scenarios():
    wall = [gapath_rs.Rect((45, 0), (55, 50)), gapath_rs.Rect((45, 50), (55, 100))]
    yield gapath_rs.Scenario(bounds=(0, 0, 100, 100), start=(10, 50), goal=(90, 50), obstacles=wall)
    yield gapath_rs.Scenario(
        bounds=(0, 0, 100, 100),
        start=(10, 0),
        goal=(90, 0),
        obstacles=[gapath_rs.Rect((45, 0), (55, 100))],
    )


@pytest.mark.parametrize("sc", list(wall_scenarios()))
def test_solid_wall_has_no_way_through(sc):
    for method in METHODS:
        for planner in (gapath_rs, reference):
            r = planner.plan(sc, method=method, **FAST)
            assert not r.feasible and r.status == "no_feasible_path", (planner.__name__, method)
    assert gapath_rs.roadmap_path(sc) is None
    assert reference.roadmap_path(sc) is None
    env = sc.core_environment()
    assert not env.segment_free(sc.start, sc.goal)
    assert env.blocking_obstacle(sc.start, sc.goal) is not None


def test_wall_with_a_gap_is_passed_through_the_gap():
    wall = [
        gapath_rs.Rect((45, 0), (55, 40)),
        gapath_rs.Rect((45, 40), (55, 60)),
        gapath_rs.Rect((45, 70), (55, 100)),
    ]
    sc = gapath_rs.Scenario(bounds=(0, 0, 100, 100), start=(10, 50), goal=(90, 50), obstacles=wall)
    judge = WallJudge(blocked_region(sc))
    for method in METHODS:
        r = gapath_rs.plan(sc, method=method)
        assert r.feasible and judge.path_ok(r.path), method
    p = gapath_rs.roadmap_path(sc)
    assert judge.path_ok(p)
    assert min(y for _, y in p[1:-1]) >= 60.0 - 1e-3  # through the gap y in [60, 70]


def test_points_inside_a_union_are_refused_and_boundary_points_accepted():
    wall = [gapath_rs.Rect((45, 0), (55, 50)), gapath_rs.Rect((45, 50), (55, 100))]
    sc = gapath_rs.Scenario(bounds=(0, 0, 100, 100), start=(50, 50), goal=(90, 50), obstacles=wall)
    for env in (sc.core_environment(), sc.reference_environment()):
        assert not env.point_free((50.0, 50.0))
        assert not env.point_free((50.0, 0.0))  # under the wall, on the bounds
        assert (
            env.point_free((45.0, 50.0))
            and env.point_free((45.0, 0.0))
            and env.point_free((55.0, 100.0))
        )
        with pytest.raises(ValueError, match="union of the touching obstacles"):
            env.check_endpoint((50.0, 50.0), "start")
    with pytest.raises(ValueError, match="start: .*union of the touching obstacles"):
        gapath_rs.plan(sc)


def test_pinch_point_is_the_unions_boundary():
    # Two squares meeting at one corner: the point robot may pass through the common point.
    sq = [gapath_rs.Rect((40, 40), (50, 50)), gapath_rs.Rect((50, 50), (60, 60))]
    sc = gapath_rs.Scenario(bounds=(0, 0, 100, 100), start=(40, 60), goal=(60, 40), obstacles=sq)
    for env in (sc.core_environment(), sc.reference_environment()):
        assert env.segment_free((40.0, 60.0), (60.0, 40.0))
        assert env.point_free((50.0, 50.0))


def test_radius_below_the_tolerance_counts_as_a_point_robot():
    wall = [gapath_rs.Rect((45, 0), (55, 50)), gapath_rs.Rect((45, 50), (55, 100))]
    sc = gapath_rs.Scenario(
        bounds=(0, 0, 100, 100), start=(10, 20), goal=(90, 20), obstacles=wall, robot_radius=1e-12
    )
    for env in (sc.core_environment(), sc.reference_environment()):
        assert not env.segment_free((10.0, 20.0), (90.0, 20.0))  # once transparent: r - tol < 0
        assert not env.segment_free((10.0, 50.0), (90.0, 50.0))


# --- hypothesis: scenes of touching pieces on a lattice -------------------------------------------------

CELL = 10.0


@st.composite
def touching_scene(draw):
    """Pieces of lattice cells (10 x 10 on a 100 x 100 workspace) that touch each other and the bounds:
    whole cells, two-cell bars, half cells (T-junctions), and cells cut into two triangles."""
    cells = draw(
        st.lists(
            st.tuples(st.integers(0, 9), st.integers(0, 9)), min_size=2, max_size=14, unique=True
        )
    )
    obstacles = []
    for i, j in cells:
        x, y = i * CELL, j * CELL
        kind = draw(st.sampled_from(["cell", "bar", "halves", "triangles", "convex"]))
        if kind == "cell":
            obstacles.append(gapath_rs.Rect((x, y), (x + CELL, y + CELL)))
        elif kind == "bar":
            obstacles.append(gapath_rs.Rect((x, y), (min(x + 2 * CELL, 100.0), y + CELL)))
        elif kind == "halves":
            obstacles.append(gapath_rs.Rect((x, y), (x + CELL, y + CELL / 2)))
            obstacles.append(gapath_rs.Rect((x, y + CELL / 2), (x + CELL, y + CELL)))
        elif kind == "triangles":
            obstacles.append(gapath_rs.Polygon([(x, y), (x + CELL, y), (x, y + CELL)]))
            obstacles.append(
                gapath_rs.Polygon([(x + CELL, y), (x + CELL, y + CELL), (x, y + CELL)])
            )
        else:
            # A non-convex L filling three quarters of the cell beside a square filling its notch.
            h = CELL / 2
            obstacles.append(
                gapath_rs.Polygon(
                    [
                        (x, y),
                        (x + CELL, y),
                        (x + CELL, y + h),
                        (x + h, y + h),
                        (x + h, y + CELL),
                        (x, y + CELL),
                    ]
                )
            )
            obstacles.append(gapath_rs.Rect((x + h, y + h), (x + CELL, y + CELL)))
    return obstacles


lattice_point = st.tuples(st.integers(0, 20), st.integers(0, 20)).map(
    lambda p: (p[0] * 5.0, p[1] * 5.0)
)
any_point = st.tuples(st.floats(0, 100), st.floats(0, 100))
point = st.one_of(lattice_point, lattice_point, any_point)


def assume_endpoints_free(sc):
    """Skips the example unless the planner accepts its start and goal."""
    try:
        sc.core_environment().check_endpoint(sc.start, "start")
        sc.core_environment().check_endpoint(sc.goal, "goal")
    except ValueError:
        assume(False)


def scene(obstacles, start, goal):
    return gapath_rs.Scenario(bounds=(0, 0, 100, 100), start=start, goal=goal, obstacles=obstacles)


@given(touching_scene(), st.lists(st.tuples(point, point), min_size=5, max_size=25))
def test_segments_on_touching_scenes_agree_and_respect_the_union(obstacles, segs):
    sc = scene(obstacles, (0.0, 0.0), (0.0, 0.0))
    region = blocked_region(sc)
    deep = region.buffer(-1e-6)
    core, ref = sc.core_environment(), sc.reference_environment()
    for a, b in segs:
        got = core.segment_free(a, b)
        assert got == ref.segment_free(a, b), (a, b)
        assert core.blocking_obstacle(a, b) == ref.blocking_obstacle(a, b), (a, b)
        line = LineString([a, b]) if a != b else Point(a)
        if got:
            assert not line.intersects(deep), (a, b)
        elif not line.intersects(region):
            pytest.fail(f"{a}->{b} stays off every obstacle and the bounds but was refused")


@given(touching_scene(), point, point, st.sampled_from(METHODS))
def test_plans_on_touching_scenes_never_cross_a_wall(obstacles, start, goal, method):
    sc = scene(obstacles, start, goal)
    assume_endpoints_free(sc)
    judge = WallJudge(blocked_region(sc))
    assert judge.segment_ok(start, start) and judge.segment_ok(goal, goal)
    r = gapath_rs.plan(sc, method=method, **FAST)
    if r.feasible:
        assert judge.path_ok(r.path), r.path.tolist()
    road = gapath_rs.roadmap_path(sc)
    if road is not None:
        assert judge.path_ok(road), road.tolist()
        if method == "ours":
            assert r.feasible  # seeded with the roadmap's path


@given(touching_scene(), lattice_point, lattice_point)
def test_reference_agrees_on_touching_scenes(obstacles, start, goal):
    sc = scene(obstacles, start, goal)
    assume_endpoints_free(sc)
    for method in ("proposed", "ours"):
        a = gapath_rs.plan(sc, method=method, max_generations=5)
        b = reference.plan(sc, method=method, max_generations=5)
        assert a.path.tolist() == b.path.tolist() and a.feasible == b.feasible, method
    ra, rb = gapath_rs.roadmap_path(sc), reference.roadmap_path(sc)
    assert (ra is None and rb is None) or ra.tolist() == rb.tolist()


# --- the shipped maps: random queries, judged by the union of the cells ---------------------------------

MOVINGAI = SHARED / "maps" / "movingai"


def _map(name):
    path = MOVINGAI / name if name.endswith(".map") else SHARED / "maps" / "ros" / name
    if not Path(path).is_file():
        pytest.skip(f"shared map not found: {path}")
    return maps.load_movingai_map(path) if name.endswith(".map") else maps.load_ros_map(path)


@pytest.mark.parametrize(
    "name, n_road, n_plan", [("arena.map", 300, 40), ("maze512-32-0.map", 60, 0)]
)
def test_random_grid_queries_never_cross_a_wall(name, n_road, n_plan):
    grid = _map(name)
    judge = WallJudge(
        grid_region(grid.occupied, grid.bounds, grid.resolution, grid.y_down),
        grid_pinches(grid.occupied, grid.bounds, grid.resolution, grid.y_down),
    )
    rng = np.random.default_rng(11)
    pts = random_grid_points(grid.occupied, 2 * n_road, rng)
    found = 0
    for k in range(n_road):
        sc = grid.scenario(pts[2 * k], pts[2 * k + 1])
        road = gapath_rs.roadmap_path(sc)
        if road is not None:
            found += 1
            assert judge.path_ok(road), (pts[2 * k], pts[2 * k + 1])
        if k < n_plan:
            for method in ("proposed", "ours"):
                r = gapath_rs.plan(sc, method=method, max_generations=40)
                if r.feasible:
                    assert judge.path_ok(r.path), (method, pts[2 * k], pts[2 * k + 1])
    assert found > n_road // 2


def _shared_map_queries(name):
    """A shared MovingAI map: its queries, their exact lengths, a judge by the union of its cells
    (and its pinches), and a Workspace on it."""
    grid = _map(f"{name}.map")
    queries = maps.read_scen(MOVINGAI / f"{name}.map.scen")
    exact = json.loads((MOVINGAI / f"{name}.anyangle.json").read_text())["queries"]
    judge = WallJudge(
        grid_region(grid.occupied, grid.bounds, grid.resolution, grid.y_down),
        grid_pinches(grid.occupied, grid.bounds, grid.resolution, grid.y_down),
    )
    return queries, exact, judge, gapath_rs.Workspace(grid)


def test_proposed_drives_the_maze_s_long_corridors():
    # The maze's shortest paths that turn at more than 32 corners: the paper's repair once had a
    # fixed budget of 32 detour points per call and left them infeasible (22% of the queries).
    queries, exact, judge, ws = _shared_map_queries("maze512-32-0")
    long = [
        k
        for k, q in enumerate(queries)
        if len(ws.roadmap_path(tuple(q["start"]), tuple(q["goal"]))) > 34
    ]
    assert len(long) >= 50
    for k in long[::20]:
        q = queries[k]
        r = ws.plan(tuple(q["start"]), tuple(q["goal"]), method="proposed", seed=0)
        assert r.feasible and judge.path_ok(r.path), k
        assert exact[k]["length"] * (1 - 1e-4) <= r.length <= 1.05 * exact[k]["length"], k


def test_the_2000_map_s_paths_never_cross_a_wall():
    # The large shared map: the roadmap (exact) and both GA methods on a sample of its queries,
    # judged by the union of its cells, not the planner's rectangles.
    # Query 71 is where ours once traded 1.07% of length for 1.95 rad less turning: now it
    # trades at most TRADE_MAX of its seed's length (`query_weights`).
    queries, exact, judge, ws = _shared_map_queries("random2000-20-s2")
    for k in (0, 25, 50, 71, 75):
        s, g, best = tuple(queries[k]["start"]), tuple(queries[k]["goal"]), exact[k]["length"]
        road = ws.roadmap_path(s, g)
        length = float(np.sum(np.hypot(*np.diff(road, axis=0).T)))
        assert judge.path_ok(road) and best * (1 - 1e-4) <= length <= best * 1.0001, k
        for method in ("proposed", "ours"):
            r = ws.plan(s, g, method=method, seed=0)
            assert r.feasible and judge.path_ok(r.path), (k, method)
            assert best * (1 - 1e-4) <= r.length <= best * 1.1, (k, method)
            if method == "ours":
                assert r.length <= r.seed_length * (1 + TRADE_MAX), k


def test_issue_arena_query_goes_round_the_wall():
    grid = _map("arena.map")
    sc = grid.scenario((25, 34), (39, 34))
    judge = WallJudge(grid_region(grid.occupied, grid.bounds, grid.resolution, grid.y_down))
    for method in METHODS:
        r = gapath_rs.plan(sc, method=method, **FAST)
        assert not r.feasible or judge.path_ok(r.path), method
    road = gapath_rs.roadmap_path(sc)
    assert road is not None and judge.path_ok(road) and len(road) > 2


def test_depot_queries_with_and_without_radius():
    grid = _map("depot.yaml")
    region = grid_region(grid.occupied, grid.bounds, grid.resolution, grid.y_down)
    judge = WallJudge(
        region, grid_pinches(grid.occupied, grid.bounds, grid.resolution, grid.y_down)
    )
    rng = np.random.default_rng(5)
    x0, y0, x1, y1 = grid.bounds
    pts = []
    while len(pts) < 80:
        p = (float(rng.uniform(x0, x1)), float(rng.uniform(y0, y1)))
        if not region.intersects(Point(p).buffer(0.25)):
            pts.append(p)
    for k in range(40):
        for radius in (0.0, 0.2):
            sc = grid.scenario(pts[2 * k], pts[2 * k + 1], robot_radius=radius)
            road = gapath_rs.roadmap_path(sc)
            if road is not None:
                assert judge.path_ok(road)
                if radius > 0:
                    line = LineString(road)
                    assert line.distance(region) >= radius - 1e-6


# --- input that could fool the predicate ---------------------------------------------------------------


def test_self_intersecting_polygon_from_the_campaign_is_refused():
    pts = [
        (39.0, 208.44838268701255),
        (15.531315081445568, 208.44838268701255),
        (26.963499454919354, 208.44838268701255),
        (76.0, 216.0),
        (-24.0, 241.0),
        (14.0, 189.0),
    ]
    from shapely.geometry import Polygon

    assert not Polygon(pts).is_valid
    poly = gapath_rs.Polygon(
        pts
    )  # exact contact tests pass it: the vertex is on the edge only up to rounding
    sc = gapath_rs.Scenario(
        bounds=(-50, 150, 100, 250), start=(90, 160), goal=(90, 240), obstacles=[poly]
    )
    for env in ("core_environment", "reference_environment"):
        with pytest.raises(ValueError, match=r"obstacles\[0\]: point \d .* self-intersects"):
            getattr(sc, env)()
    with pytest.raises(ValueError, match="self-intersects"):
        gapath_rs.plan(sc)


@given(st.lists(st.tuples(st.floats(0, 100), st.floats(0, 100)), min_size=3, max_size=7))
def test_polygon_validation_matches_shapely_away_from_the_tolerance(pts):
    from shapely.geometry import Polygon

    sp = Polygon(pts)
    tol = 1e-9 * math.hypot(100, 100)
    try:
        poly = gapath_rs.Polygon(pts)
        sc = scene([poly], (0.0, 0.0), (0.0, 0.0))
        for env in ("core_environment", "reference_environment"):
            getattr(sc, env)()
        accepted = True
    except ValueError:
        accepted = False
    # Only where the verdict does not hinge on the tolerance band: every vertex far from other edges.
    n = len(pts)
    ring = LineString(pts + [pts[0]])
    margin = min(
        (
            LineString([pts[j], pts[(j + 1) % n]]).distance(Point(pts[i]))
            for i in range(n)
            for j in range(n)
            if i != j and i != (j + 1) % n
        ),
        default=math.inf,
    )
    if margin > 1e3 * tol and sp.area > 1e-6:
        assert accepted == (sp.is_valid and ring.is_simple), pts


def test_thin_obstacles_and_huge_bounds_are_refused():
    for o in (
        gapath_rs.Rect((10, 10), (10 + 1e-9, 50)),
        gapath_rs.Circle((20, 20), 1e-10),
        gapath_rs.Polygon([(10, 10), (50, 10 + 1e-8), (90, 10)]),
    ):
        sc = scene([gapath_rs.Rect((60, 60), (70, 70)), o], (0.0, 0.0), (1.0, 1.0))
        for env in ("core_environment", "reference_environment"):
            with pytest.raises(
                ValueError, match=r"obstacles\[1\]: .*(thinner|below 2 x tolerance)"
            ):
                getattr(sc, env)()
    big = gapath_rs.Scenario(bounds=(-1e300, -1e300, 1e300, 1e300), start=(0, 0), goal=(1, 1))
    for env in ("core_environment", "reference_environment"):
        with pytest.raises(ValueError, match="bounds: .*span too much"):
            getattr(big, env)()
    with pytest.raises(ValueError, match="span too much"):
        gapath_rs.plan(big)


def test_start_equal_to_goal_agrees():
    sc = gapath_rs.Scenario(
        bounds=(0, 0, 100, 100),
        start=(10, 50),
        goal=(10, 50),
        obstacles=[gapath_rs.Rect((45, 0), (55, 50))],
    )
    for method in METHODS:
        a, b = (
            gapath_rs.plan(sc, method=method, max_generations=20),
            reference.plan(sc, method=method, max_generations=20),
        )
        assert a.path.tolist() == b.path.tolist() and a.generations == b.generations, method
