"""gapath_rs.smooth and plan(min_turn_radius=R): lines and arcs of radius >= R, G1, never nearer an
obstacle than the exact test allows (judged by shapely at dense samples), turns on the spot
reported, headings met, fillets where closed forms put them, and bad input named. The smoothing is
not the paper's planner: it has no twin (the reference backend refuses it), these judges hold it."""

import dataclasses
import math
import time

import gapath_rs
import numpy as np
import pytest
from gapath_rs.backends import CORE, REFERENCE
from helpers import g1_by_positions
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scenes import run_cli, scenario_files, shapely_obstacles
from shapely import points as spoints
from shapely.ops import unary_union


def _scenario(family="cluttered", k=0):
    return gapath_rs.load_scenario(scenario_files(family)[k])


def _side(sc):
    return min(sc.bounds[2] - sc.bounds[0], sc.bounds[3] - sc.bounds[1])


def _judge(sc, s):
    """Shapely's verdict on a SmoothPath judged feasible: no sample nearer than the disc allows,
    every arc of radius >= R, G1 at every joint but the turns on the spot."""
    walls = unary_union(shapely_obstacles(sc))
    rows = s.sample(0.001 * _side(sc))
    pts = spoints(rows[:, :2])
    r = sc.robot_radius
    if s.feasible and not walls.is_empty:
        if r > 0:
            assert np.min(walls.distance(pts)) >= r - 1e-7
        else:
            assert not np.any(walls.buffer(-1e-7).contains(pts))
    for p in s.pieces:
        assert p[0] == "line" or p[2] >= s.min_turn_radius * (1 - 1e-12)
    spots = [tuple(s.path[i]) for i in s.spot_turns]
    # Consecutive samples: no jump in position beyond the step, none in heading but at spot turns.
    step = 0.001 * _side(sc)
    gaps = np.hypot(*np.diff(rows[:, :2], axis=0).T)
    assert gaps.max() <= step * (1 + 1e-9) + 1e-9
    dh = np.abs(np.angle(np.exp(1j * np.diff(rows[:, 2]))))
    for k in np.nonzero(dh > max(step / s.min_turn_radius, 1e-9) * 1.01 + 1e-9)[0]:
        assert any(math.dist(rows[k, :2], q) < 1e-6 for q in spots), rows[k]


@settings(max_examples=40)
@given(
    family=st.sampled_from(["paper", "cluttered", "polygons"]),
    k=st.integers(0, 9),
    rel=st.floats(0.01, 0.1),
    jitter=st.floats(0.0, 0.02),
    seed=st.integers(0, 1000),
)
def test_random_smoothings_never_violate_bound_or_clearance(family, k, rel, jitter, seed):
    sc = _scenario(family, k)
    rng = np.random.default_rng(seed)
    path = gapath_rs.roadmap_path(sc)
    path[1:-1] += rng.normal(0, jitter * _side(sc), size=path[1:-1].shape)
    s = gapath_rs.smooth(sc, path, rel * _side(sc))
    _judge(sc, s)
    if s.feasible:
        assert s.length >= math.dist(sc.start, sc.goal) - 1e-9
        assert s.clearance >= -1e-9


def test_a_robot_with_a_radius_keeps_its_disc_out():
    sc = gapath_rs.Scenario(
        (0, 0, 100, 100),
        (10, 10),
        (90, 90),
        [gapath_rs.Rect((30, 20), (50, 60)), gapath_rs.Circle((70, 60), 8)],
        robot_radius=2.0,
    )
    for margin in (0.0, 1.5):
        r = gapath_rs.plan(sc, "ours", 0, safety_margin=margin)
        s = gapath_rs.smooth(sc, r, 8.0, safety_margin=margin)
        assert s.drivable
        walls = unary_union(shapely_obstacles(sc))
        d = walls.distance(spoints(s.sample(0.05)[:, :2]))
        assert np.min(d) >= 2.0 + margin - 1e-7
        assert s.clearance == pytest.approx(np.min(d) - 2.0, abs=1e-3)


def test_corners_on_obstacles_are_pushed_out_and_reversals_turn_on_the_spot():
    sc = gapath_rs.Scenario(
        (0, 0, 100, 100), (10, 10), (90, 10), [gapath_rs.Rect((40, 0), (60, 60))]
    )
    taut = gapath_rs.roadmap_path(sc)
    s = gapath_rs.smooth(sc, taut, 5.0)
    assert s.drivable and s.pushed + s.merged >= 1 and s.max_curvature == pytest.approx(0.2)
    _judge(sc, s)
    back = gapath_rs.smooth(sc, [(10, 80), (30, 80), (10, 80.0000001)], 5.0)
    assert back.spot_turns == (1,) and not back.drivable and back.max_curvature == math.inf
    rows = back.sample(1.0)
    at = np.nonzero(np.hypot(rows[:, 0] - 30, rows[:, 1] - 80) < 1e-9)[0]
    assert len(at) == 2 and abs(rows[at[0], 2] - rows[at[1], 2]) > 3.0  # the heading flips there


def test_duplicate_and_collinear_waypoints_change_nothing():
    sc = _scenario("paper", 3)
    p = gapath_rs.roadmap_path(sc)
    padded = np.vstack([p[:1], p[:1], (p[0] + p[1]) / 2, p[1:], p[-1:]])
    a, b = gapath_rs.smooth(sc, p, 20.0), gapath_rs.smooth(sc, padded, 20.0)
    assert a.pieces == b.pieces and a.length == b.length


def test_headings_are_met():
    sc = _scenario("paper", 1)
    h0, h1 = math.radians(90), math.radians(-30)
    s = gapath_rs.smooth(sc, gapath_rs.roadmap_path(sc), 20.0, start_heading=h0, goal_heading=h1)
    assert s.drivable and s.heading_failed == ""
    rows = s.sample(0.5)
    assert rows[0, :2] == pytest.approx(sc.start) and rows[-1, :2] == pytest.approx(sc.goal)
    assert math.cos(rows[0, 2] - h0) == pytest.approx(1.0) and math.cos(
        rows[-1, 2] - h1
    ) == pytest.approx(1.0)
    _judge(sc, s)


@settings(max_examples=60)
@given(
    n=st.integers(0, 4),
    R=st.floats(0.5, 4.0),
    seed=st.integers(0, 10_000),
)
def test_fillets_are_where_closed_forms_put_them(n, R, seed):
    """Where every corner gets its fillet (none pushed, merged or kept sharp), each is an arc of
    radius R turning the corner's angle t, tangent to both legs R tan(t/2) from the corner, and
    the length is the polyline's less 2R tan(t/2) - R t per corner."""
    sc = gapath_rs.Scenario(
        bounds=(0, 0, 100, 100),
        obstacles=[gapath_rs.Rect((90, 90), (95, 95))],
        start=(10, 10),
        goal=(80, 70),
    )
    rng = np.random.default_rng(seed)
    p = np.vstack([sc.start, rng.uniform(10, 85, (n, 2)), sc.goal])
    s = gapath_rs.smooth(sc, p, R)
    assume(s.feasible and not (s.pushed or s.merged or s.spot_turns))
    d = np.diff(p, axis=0)
    h = np.arctan2(d[:, 1], d[:, 0])
    t = np.remainder(np.diff(h) + np.pi, 2 * np.pi) - np.pi
    corners = [i for i in range(len(t)) if abs(t[i]) > 1e-12]
    arcs = [q for q in s.pieces if q[0] == "arc"]
    assert len(arcs) == len(corners)
    for i, (_, centre, radius, start, sweep) in zip(corners, arcs):
        assert radius == pytest.approx(R, rel=1e-12) and sweep == pytest.approx(t[i], rel=1e-9)
        tangent = R * math.tan(abs(t[i]) / 2)
        a = np.asarray(centre) + radius * np.array([math.cos(start), math.sin(start)])
        u = d[i] / np.hypot(*d[i])
        assert a == pytest.approx(p[i + 1] - tangent * u, abs=1e-9)
    length = np.sum(np.hypot(*d.T)) - np.sum(2 * R * np.tan(np.abs(t) / 2) - R * np.abs(t))
    assert s.length == pytest.approx(length, rel=1e-12)
    _judge(sc, s)


def test_plan_with_a_radius_costs_the_drivable_path():
    sc = _scenario("cluttered", 4)
    R = 0.05 * _side(sc)
    r = gapath_rs.plan(sc, "ours", 1, min_turn_radius=R)
    assert r.smooth is not None and r.smooth.drivable
    _judge(sc, r.smooth)
    # Arcs may cut a corner that the GA's polyline rounds wide, never below the shortest path.
    assert r.smooth.length >= r.seed_length * (1 - 1e-9)
    assert gapath_rs.plan(sc, "ours", 1).smooth is None
    cfg = dict(population_size=8, max_generations=4, min_turn_radius=R, start_heading=1.0)
    for method in ("proposed", "ours"):
        a = gapath_rs.plan(sc, method, 2, **cfg)
        # The result's smoothing is that of its path, with the headings asked.
        again = gapath_rs.smooth(sc, a.path, R, start_heading=1.0)
        assert a.smooth.pieces == again.pieces and a.smooth.length == again.length
        if a.smooth.drivable:
            _judge(sc, a.smooth)
    with pytest.raises(ValueError, match="min_turn_radius: the reference backend has no drivable"):
        gapath_rs.plan(sc, "ours", 1, min_turn_radius=R, backend=REFERENCE)
    d = r.to_dict()
    assert d["smooth"]["drivable"] and d["smooth"]["pieces"][0]["type"] in ("line", "arc")


def test_a_plan_past_its_time_limit_keeps_its_best_drivable_path():
    """A limit that passes while the result is smoothed leaves the path smoothed as the fitness
    costed it (status 'time_limit'), not nothing: drivable where that smoothing is, judged."""
    for family, k, reverse in (
        ("cluttered", 4, False),
        ("paper", 1, False),
        ("cluttered", 2, True),
    ):
        sc = _scenario(family, k)
        R = 0.05 * _side(sc)
        drive = dict(min_turn_radius=R, start_heading=0.5, reverse=reverse)
        full = gapath_rs.plan(sc, "ours", 1, time_limit_s=30.0, **drive)
        assert full.status != "time_limit" and full.smooth is not None
        spent = dataclasses.replace(full, smooth=None)
        late = gapath_rs.smoothing.drivable(spent, sc, CORE, started=time.perf_counter() - 60.0)
        assert late.status == "time_limit" and late.smooth is not None
        assert late.smooth.drivable == full.smooth.drivable
        assert late.smooth.length >= full.smooth.length - 1e-9  # the quick mend: no shorter
        if late.smooth.drivable:
            _judge(sc, late.smooth)
    with pytest.raises(TimeoutError):
        gapath_rs.smooth(sc, full.path, R, start_heading=0.5, time_limit_s=1e-9)


@pytest.mark.parametrize(
    "kwargs, exc, match",
    [
        (dict(min_turn_radius=0.0), ValueError, "min_turn_radius: must be finite and > 0"),
        (dict(min_turn_radius=-1.0), ValueError, "min_turn_radius"),
        (dict(min_turn_radius=math.nan), ValueError, "min_turn_radius"),
        (dict(min_turn_radius="5"), TypeError, "min_turn_radius"),
        (dict(min_turn_radius=5.0, start_heading=math.nan), ValueError, "start_heading"),
        (dict(min_turn_radius=5.0, goal_heading=math.inf), ValueError, "goal_heading"),
        (dict(min_turn_radius=5.0, goal_heading="north"), TypeError, "goal_heading"),
    ],
)
def test_bad_smoothing_input_names_the_option(kwargs, exc, match):
    sc = _scenario()
    with pytest.raises(exc, match=match):
        gapath_rs.smooth(sc, [sc.start, sc.goal], backend=CORE, **kwargs)


def test_bad_plan_options_name_the_option():
    sc = _scenario()
    with pytest.raises(ValueError, match="start_heading: needs min_turn_radius > 0"):
        gapath_rs.plan(sc, start_heading=1.0)
    with pytest.raises(ValueError, match="min_turn_radius: must be >= 0"):
        gapath_rs.plan(sc, min_turn_radius=-2.0)
    with pytest.raises(ValueError, match="goal_heading: must be finite"):
        gapath_rs.plan(sc, min_turn_radius=2.0, goal_heading=math.nan)
    with pytest.raises(ValueError, match=r"path: expected an \(n >= 2, 2\) array"):
        gapath_rs.smooth(sc, [sc.start], 5.0)


def test_cli_plans_a_drivable_path_with_headings(tmp_path):
    f = scenario_files("paper")[2]
    out = run_cli(
        "plan",
        str(f),
        "--method",
        "ours",
        "--min-turn-radius",
        "25",
        "--start-heading-deg",
        "90",
        "--goal-heading-deg",
        "0",
        "--plot",
        str(tmp_path / "p.png"),
        "--json",
        str(tmp_path / "p.json"),
    )
    assert out.returncode == 0, out.stderr
    assert "arcs of radius >= 25" in out.stdout and ": drivable" in out.stdout
    assert (tmp_path / "p.png").stat().st_size > 10_000
    bad = run_cli("plan", str(f), "--start-heading-deg", "90")
    assert bad.returncode == 2 and "needs min_turn_radius" in bad.stderr


@settings(max_examples=80, deadline=None)
@given(
    family=st.sampled_from(["paper", "cluttered", "polygons"]),
    k=st.integers(0, 9),
    rel=st.floats(0.02, 0.12),
    headings=st.sampled_from(["both", "start", "goal", "none"]),
    hs=st.floats(-math.pi, math.pi),
    hg=st.floats(-math.pi, math.pi),
    waypoints=st.sampled_from([None, 0, 1, 2]),
    seed=st.integers(0, 1000),
)
def test_drivable_paths_are_g1_with_and_without_headings(
    family, k, rel, headings, hs, hg, waypoints, seed
):
    """Every joint of a path reported drivable is tangent, and it leaves and reaches the headings
    given: with both headings, one and none, on two-point lines, a random waypoint or two, and the
    roadmap's path among obstacles."""
    sc = _scenario(family, k)
    rng = np.random.default_rng(seed)
    if waypoints is None:
        path = gapath_rs.roadmap_path(sc)
    else:
        env = sc.core_environment()
        path = [sc.start]
        for _ in range(100 * waypoints):
            if len(path) > waypoints:
                break
            p = tuple(rng.uniform(sc.bounds[:2], sc.bounds[2:]))
            if env.segment_free(path[-1], p):
                path.append(p)
        path.append(sc.goal)
        if not all(env.segment_free(a, b) for a, b in zip(path, path[1:])):
            return
    sh = hs if headings in ("both", "start") else None
    gh = hg if headings in ("both", "goal") else None
    r = rel * _side(sc)
    s = gapath_rs.smooth(sc, path, r, start_heading=sh, goal_heading=gh)
    if s.drivable:
        assert g1_by_positions(s, sh, gh, 0.002 * r), s.pieces
        _judge(sc, s)


def test_sampled_poses_are_distinct_and_end_at_the_goal_pose():
    sc = _scenario("paper", 1)
    s = gapath_rs.smooth(sc, gapath_rs.roadmap_path(sc), 20.0, start_heading=1.5, goal_heading=-0.5)
    rows = s.sample(0.5)
    d = np.hypot(*np.diff(rows[:, :2], axis=0).T)
    assert np.all(d > 0), "a pose repeated at a piece joint"
    assert rows[-1, :2] == pytest.approx(sc.goal) and math.cos(rows[-1, 2] + 0.5) == pytest.approx(
        1
    )
    # A turn on the spot keeps its two rows: same place, two headings.
    back = gapath_rs.smooth(sc, [(100, 100), (200, 100), (100, 100.0001)], 5.0)
    r = back.sample(1.0)
    at = np.nonzero(np.hypot(r[:, 0] - 200, r[:, 1] - 100) < 1e-9)[0]
    assert len(at) == 2 and abs(r[at[0], 2] - r[at[1], 2]) > 3.0


def test_free_headings_are_searched_where_a_fixed_pair_drives_the_path():
    """Over the paper, cluttered and polygons families at R = 5% of the side: a plan with free
    headings is drivable wherever one of 64 fixed heading pairs (every 45 degrees) drives its
    path; when its own free smoothing did not, the headings found are in its config and its
    smoothed path leaves and reaches the ends with them (judged by the samples)."""
    headings = [k * math.pi / 4 for k in range(8)]
    searched = 0
    for family in ("paper", "cluttered", "polygons"):
        for f in scenario_files(family):
            sc = gapath_rs.load_scenario(f)
            radius = 0.05 * _side(sc)
            r = gapath_rs.plan(sc, method="ours", seed=0, min_turn_radius=radius)
            free = gapath_rs.smooth(sc, r.path, radius)
            if r.smooth.drivable:
                if not free.drivable:  # the search found the headings
                    searched += 1
                    h0, h1 = r.config.start_heading, r.config.goal_heading
                    rows = r.smooth.sample(0.001 * _side(sc))
                    assert math.cos(rows[0, 2] - h0) == pytest.approx(1.0, abs=1e-12)
                    assert math.cos(rows[-1, 2] - h1) == pytest.approx(1.0, abs=1e-12)
                    _judge(sc, r.smooth)
                continue
            pairs = [(a, b) for a in headings for b in headings]
            assert not any(gapath_rs.smooth(sc, r.path, radius, a, b).drivable for a, b in pairs), f
    assert searched >= 1  # the families hold such a plan (cluttered_n5_s7 today)
