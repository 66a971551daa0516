"""Honest objectives: canonical paths, turning metrics, travel time, the safety margin and the
preferred clearance (both backends)."""

import math

import gapath_rs
import gapath_rs.reference
import pytest
from gapath_rs.backends import CORE, REFERENCE
from gapath_rs.reference import fitness, metrics
from hypothesis import given
from hypothesis import strategies as st
from scenes import coord, scenario_files, scenarios, shapely_obstacles
from shapely.geometry import LineString

paths = st.lists(st.tuples(coord, coord), min_size=2, max_size=10)
WEIGHTS = (1.0, 0.3, 10.0, 1.0)


def padded(path, draw_from):
    """``path`` with duplicates and points on its legs inserted (nothing the robot would notice)."""
    out = [path[0]]
    for a, b in zip(path, path[1:]):
        for kind in draw_from:
            if kind == "dup":
                out.append(out[-1])
            elif kind == "mid":
                out.append((a[0] + 0.5 * (b[0] - a[0]), a[1] + 0.5 * (b[1] - a[1])))
        out.append(b)
        if "end" in draw_from:
            out.append(b)
    return out


METRICS = ("path_length", "smoothness", "total_turning", "max_turn")


@given(path=paths, kinds=st.lists(st.sampled_from(["dup", "mid", "end"]), max_size=3))
def test_padding_changes_no_metric(path, kinds):
    tol = 1e-9 * 130 * math.sqrt(2)
    a, b = metrics.canonical(path, tol), metrics.canonical(padded(path, kinds), tol)
    assert metrics.is_canonical(a, tol) or math.dist(path[0], path[-1]) <= tol
    for name in METRICS:
        f = getattr(metrics, name)
        assert f(b) == pytest.approx(f(a), rel=1e-9, abs=1e-7), name
    assert metrics.travel_time(b, 2.0, 0.5) == pytest.approx(
        metrics.travel_time(a, 2.0, 0.5), rel=1e-9, abs=1e-7
    )


@given(
    sc=scenarios(),
    path=paths,
    kinds=st.lists(st.sampled_from(["dup", "mid", "end"]), min_size=1, max_size=3),
    preferred=st.sampled_from([0.0, 4.0]),
)
def test_padding_changes_no_cost(sc, path, kinds, preferred):
    cfg = gapath_rs.Config(preferred_clearance=preferred, weights=WEIGHTS)
    core = CORE.environment(sc, cfg)
    longer = padded(path, kinds)
    assert core.cost(WEIGHTS, longer) == pytest.approx(core.cost(WEIGHTS, path), rel=1e-9, abs=1e-9)
    if preferred == 0.0:  # the paper's fitness: the reference's too
        ref = REFERENCE.environment(sc, cfg)
        assert core.cost(WEIGHTS, path) == pytest.approx(fitness.cost(ref, WEIGHTS, path))
        assert core.cost(WEIGHTS, longer) == fitness.cost(ref, WEIGHTS, longer)


def _shortfall_judge(sc, path, pc):
    """The clearance shortfall integrated along ``path`` by the midpoint rule the core documents
    (on each segment ceil(length / (pc / 2)) pieces, 1 to 64), each midpoint's clearance measured
    by shapely (discs in closed form): max(0, pc - min(pc, distance to the obstacles - radius))."""
    from shapely.geometry import Point as SPoint

    shapes = [
        None if isinstance(o, gapath_rs.Circle) else g
        for o, g in zip(sc.obstacles, shapely_obstacles(sc))
    ]
    total = 0.0
    for a, b in zip(path, path[1:]):
        length = math.dist(a, b)
        m = min(64, max(1, math.ceil(length / (0.5 * pc))))
        for j in range(m):
            t = (j + 0.5) / m
            p = (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
            c = pc
            for o, g in zip(sc.obstacles, shapes):
                d = (
                    max(math.dist(p, o.center) - o.radius, 0.0)
                    if g is None
                    else g.distance(SPoint(p))
                )
                c = min(c, d - sc.robot_radius)
            total += (length / m) * (pc - c)
    return total


@given(sc=scenarios(), path=paths, pc=st.sampled_from([1.0, 4.0, 9.0]))
def test_the_clearance_term_is_the_shortfall_shapely_measures(sc, path, pc):
    """The preferred clearance's term (not the paper's: judged, not twinned): the core's shortfall
    is the documented quadrature of shapely's distances, and the fitness adds
    w_clear * shortfall / (pc * diagonal) to Eq. 1."""
    env = CORE.environment(sc, gapath_rs.Config(preferred_clearance=pc))
    pts = [tuple(map(float, p)) for p in path]
    want = _shortfall_judge(sc, pts, pc)
    got = env.clearance_shortfall(pts)
    assert got == pytest.approx(want, rel=1e-9, abs=1e-9 * pc * len(pts))
    seg = pts[:2]  # one leg: its own canonical form
    if math.dist(*seg) > 1e-6:
        plain = env.cost((1.0, 0.5, 10.0, 0.0), seg)
        term = 2.0 * env.clearance_shortfall(seg) / (pc * env.diag)
        assert env.cost((1.0, 0.5, 10.0, 2.0), seg) == pytest.approx(plain + term, rel=1e-12)


def test_turning_metrics_by_hand():
    square = [(0, 0), (1, 0), (1, 1), (0, 1)]
    assert metrics.total_turning(square) == pytest.approx(math.pi)
    assert metrics.max_turn(square) == pytest.approx(math.pi / 2)
    assert metrics.smoothness(square) == pytest.approx(math.pi / 2)
    # Splitting one right angle into two halves leaves the total, lowers the mean.
    split = [(0, 0), (1, 0), (2, 1), (2, 2)]
    assert metrics.total_turning(split) == pytest.approx(math.pi / 2)
    assert metrics.travel_time(square, 0.5, math.pi) == pytest.approx(3 / 0.5 + 1.0)


def test_returned_paths_are_canonical():
    # Duplicates or straight waypoints in returned paths: none, on every method and 3 seeds.
    for f in scenario_files("paper")[::2] + scenario_files("cluttered")[::2]:
        sc = gapath_rs.load_scenario(f)
        tol = CORE.environment(sc).tol
        for method in ("traditional", "proposed", "ours"):
            for seed in range(3):
                r = gapath_rs.plan(sc, method, seed, max_generations=60)
                p = [tuple(x) for x in r.path]
                assert metrics.is_canonical(p, tol), (f, method, seed)
                assert r.smoothness == pytest.approx(metrics.smoothness(p), abs=1e-12)
                assert r.total_turning == pytest.approx(metrics.total_turning(p), abs=1e-12)
                assert r.travel_time == pytest.approx(
                    r.length / r.config.max_speed + r.total_turning / r.config.max_turn_rate
                )


def _clearance_by_shapely(sc, path):
    from shapely.geometry import LineString

    line = LineString(path)
    return min(line.distance(s) for s in shapely_obstacles(sc)) - sc.robot_radius


@pytest.mark.parametrize("method", ["proposed", "ours"])
def test_safety_margin_is_kept(method):
    for f in scenario_files("cluttered")[:6]:
        sc = gapath_rs.load_scenario(f).replace(robot_radius=2.0)
        base = gapath_rs.plan(sc, method, 0)
        r = gapath_rs.plan(sc, method, 0, safety_margin=6.0)
        assert r.feasible, f
        # True clearance (from the robot's disc, not the margin), judged by shapely.
        assert _clearance_by_shapely(sc, r.path) >= 6.0 - 1e-6, f
        assert r.clearance == pytest.approx(_clearance_by_shapely(sc, r.path), abs=1e-6)
        assert r.length >= base.length - 1e-6


def test_a_margin_that_closes_every_way_is_no_feasible_path():
    # A wall with a gap of 10: a robot of radius 2 fits, with a margin of 3 on each side it does not.
    wall = [gapath_rs.Rect((48, 0), (52, 45)), gapath_rs.Rect((48, 55), (52, 100))]
    sc = gapath_rs.Scenario((0, 0, 100, 100), (10, 50), (90, 50), wall, robot_radius=2.0)
    assert gapath_rs.plan(sc, "ours", 0).feasible
    for method in ("proposed", "ours", "traditional"):
        r = gapath_rs.plan(sc, method, 0, safety_margin=3.5, max_generations=30)
        assert not r.feasible and r.status == "no_feasible_path"
    assert gapath_rs.roadmap_path(sc, safety_margin=3.5) is None


def test_preferred_clearance_buys_distance_for_length():
    # The straight line grazes a square's corner; preferring clearance pulls the path away.
    sc = gapath_rs.Scenario(
        (0, 0, 100, 100), (5, 5), (95, 95), [gapath_rs.Rect((30, 50), (50, 70))]
    )
    a = gapath_rs.plan(sc, "ours", 0)
    b = gapath_rs.plan(sc, "ours", 0, preferred_clearance=8.0, weights=(1.0, 0.02, 10.0, 5.0))
    assert a.feasible and b.feasible
    assert a.clearance < 1.0 and b.clearance > a.clearance + 2.0
    assert b.length > a.length
    # Its clearance as shapely measures it (the result's own figure is the core's).
    line = LineString(b.path)
    assert line.distance(shapely_obstacles(sc)[0]) == pytest.approx(b.clearance, abs=1e-9)


@pytest.mark.parametrize(
    "options, match",
    [
        (dict(safety_margin=-1.0), "safety_margin: must be >= 0"),
        (dict(safety_margin=math.nan), "safety_margin: must be finite"),
        (dict(preferred_clearance=-0.5), "preferred_clearance: must be >= 0"),
        (dict(max_speed=0.0), "max_speed: must be > 0"),
        (dict(max_turn_rate=math.inf), "max_turn_rate: must be finite"),
    ],
)
def test_bad_objective_options_are_named(paper_example, options, match):
    for planner in (gapath_rs.plan, gapath_rs.reference.plan):
        with pytest.raises(ValueError, match=match):
            planner(paper_example, **options)


def test_a_start_inside_the_margin_is_named(paper_example):
    with pytest.raises(
        ValueError,
        match=r"paper_n5.json: start: .* lies inside obstacle \d+ \(robot radius 0 \+ safety margin 400\)",
    ):
        gapath_rs.plan(paper_example, safety_margin=400.0)
