"""Obstacles on piecewise-linear trajectories: the format, the pieces the cores get, and every
timed result judged by an independent closed-form disc–disc test over each pair of pieces (the
robot's legs and waits against the trajectories' rows, not against the pieces the code made)."""

from __future__ import annotations

import math

import gapath_rs
import numpy as np
import pytest
from gapath_rs.scenario import Circle, Polygon, Rect, Scenario, obstacle_from_dict
from hypothesis import given, settings
from hypothesis import strategies as st
from scenes import EXAMPLES
from shapely.geometry import LineString
from shapely.geometry import Point as SPoint
from shapely.geometry import Polygon as SPolygon
from shapely.geometry import box as shapely_box


def robot_pieces(timed):
    """The schedule as (t_from, t_to, position at t_from, velocity): waits and legs."""
    out = []
    p, arrive, depart = timed.path, timed.arrive, timed.depart
    for i in range(len(p)):
        if depart[i] > arrive[i]:
            out.append((arrive[i], depart[i], p[i], np.zeros(2)))
        if i + 1 < len(p):
            span = arrive[i + 1] - depart[i]
            v = (p[i + 1] - p[i]) / span if span > 0 else np.zeros(2)
            out.append((depart[i], arrive[i + 1], p[i], v))
    return out


def trajectory_pieces(rows, before, after, horizon):
    """A trajectory's pieces as (t_from, t_to, position at t_from, velocity), from its rows."""
    rows = np.asarray(rows, float)
    out = []
    if before == "stay":
        out.append((-math.inf, rows[0, 0], rows[0, 1:], np.zeros(2)))
    for a, b in zip(rows, rows[1:]):
        out.append((a[0], b[0], a[1:], (b[1:] - a[1:]) / (b[0] - a[0])))
    if after == "stay":
        out.append((rows[-1, 0], horizon, rows[-1, 1:], np.zeros(2)))
    return out


def closest_approach(p, q):
    """The least distance between two linear motions over their common time (inf: none):
    the minimum of a quadratic in t, in closed form."""
    lo, hi = max(p[0], q[0]), min(p[1], q[1])
    if lo > hi:
        return math.inf

    def at(m, t):  # a standing piece from -inf: its place, without inf * 0
        return m[2] if not m[3].any() else m[2] + m[3] * (t - m[0])

    d0 = at(p, lo) - at(q, lo)
    w = p[3] - q[3]
    ww = float(w @ w)
    s = 0.0 if ww == 0.0 else min(max(-float(d0 @ w) / ww, 0.0), hi - lo)
    return float(np.hypot(*(d0 + w * s)))


def judge_discs(timed, robot_radius, discs, tol=1e-9):
    """The least gap (distance − radii) between the robot and any disc mover over the schedule;
    discs: (radius, rows, before, after). Negative beyond tol: a collision."""
    horizon = timed.arrival + 1.0
    gap = math.inf
    for rp in robot_pieces(timed):
        for radius, rows, before, after in discs:
            for mp in trajectory_pieces(rows, before, after, horizon):
                gap = min(gap, closest_approach(rp, mp) - robot_radius - radius)
    return gap


def test_a_trajectory_is_checked_and_named_in_errors():
    ok = [[0, 1, 1], [1, 2, 1]]
    with pytest.raises(ValueError, match="at least 2 points"):
        Circle((1, 1), 0.5, trajectory=[[0, 1, 1]])
    with pytest.raises(ValueError, match=r"trajectory\[1\]: times must increase"):
        Circle((1, 1), 0.5, trajectory=[[0, 1, 1], [0, 2, 1]])
    with pytest.raises(ValueError, match=r"trajectory\[0\]: expected \[t, x, y\]"):
        Circle((1, 1), 0.5, trajectory=[[0, 1], [1, 2, 1]])
    with pytest.raises(ValueError, match=r"trajectory\[1\]\[2\]"):
        Circle((1, 1), 0.5, trajectory=[[0, 1, 1], [1, 2, math.nan]])
    with pytest.raises(ValueError, match="not both"):
        Circle((1, 1), 0.5, velocity=(1, 0), trajectory=ok)
    with pytest.raises(ValueError, match="after: expected 'stay' or 'absent'"):
        Circle((1, 1), 0.5, trajectory=ok, after="gone")
    with pytest.raises(ValueError, match="only an obstacle with a trajectory"):
        Circle((1, 1), 0.5, before="absent")
    with pytest.raises(ValueError, match=r"obstacles\[0\].trajectory"):
        Scenario.from_dict(
            {
                "bounds": [0, 0, 5, 5],
                "start": [0.5, 0.5],
                "goal": [4, 4],
                "obstacles": [{"type": "circle", "center": [2, 2], "radius": 1, "trajectory": 3}],
            }
        )


def test_a_trajectory_round_trips_through_json_and_takes_numpy_rows():
    rows = np.array([[0.0, 2.0, 2.0], [1.5, 3.0, 2.5], [4.0, 3.0, 0.5]])
    for o in (
        Circle((2, 2), 0.5, trajectory=rows, before="absent"),
        Rect((1.5, 1.5), (2.5, 2.5), trajectory=rows, after="absent"),
        Polygon(((2, 2), (3, 2), (2, 3)), trajectory=rows),
    ):
        back = obstacle_from_dict(o.to_dict(), "o")
        assert back == o and back.moving
        assert o.trajectory == tuple(map(tuple, rows.tolist()))


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(st.floats(0.1, 3.0), st.floats(-5, 5), st.floats(-5, 5)), min_size=1, max_size=5
    ),
    st.sampled_from(["stay", "absent"]),
    st.sampled_from(["stay", "absent"]),
    st.floats(-2.0, 14.0),
)
def test_the_pieces_are_where_the_trajectory_is(steps, before, after, t):
    """Each constant-velocity piece the cores get puts the obstacle where ``moved`` does, and
    exactly one piece is there whenever the obstacle is present."""
    rows, tt, x, y = [(0.0, 1.0, 2.0)], 0.0, 1.0, 2.0
    for dt, dx, dy in steps:
        tt, x, y = tt + dt, x + dx, y + dy
        rows.append((tt, x, y))
    c = Circle((1.0, 2.0), 0.5, trajectory=rows, before=before, after=after)
    live = [p for p in c.pieces() if (p[2] is None or t >= p[2]) and (p[3] is None or t < p[3])]
    assert len(live) == (1 if c.present(t) else 0)
    for o, v, _, _ in live:
        want = c.moved(t).center
        got = (o.center[0] + v[0] * t, o.center[1] + v[1] * t)
        assert math.dist(want, got) <= 1e-9 * (1 + abs(t)) * 10


def test_a_piece_blocks_only_within_its_window():
    """A mover that moves towards the leg for half a second and then stops must not be checked
    as if it kept moving: extrapolated, it would cross the robot's disc at t ≈ 2.2 s."""
    c = Circle((3.0, 9.0), 1.0, trajectory=[[0.0, 3.0, 9.0], [0.5, 3.0, 8.0]])
    sc = Scenario(bounds=(0, 0, 10, 10), start=(0.5, 5), goal=(9.5, 5), obstacles=(c,))
    t = gapath_rs.time_path(sc, [(0.5, 5), (9.5, 5)], speed=1.0)
    assert t is not None and float(t.waits.max()) == 0.0 and t.arrival == pytest.approx(9.0)
    assert judge_discs(t, 0.0, [(1.0, c.trajectory, "stay", "stay")]) > 0


def test_a_robot_waits_for_a_trajectory_and_no_longer_than_a_step_more():
    """A cart stands on the corridor until t = 3 s, then leaves along it and off it: with wait
    steps the robot waits about 3 s (one step of slack), not for the cart's extrapolated motion."""
    rows = [[0.0, 5.0, 5.0], [3.0, 5.0, 5.0], [4.0, 5.0, 9.0]]
    c = Circle((5.0, 5.0), 1.0, trajectory=rows)
    sc = Scenario(bounds=(0, 0, 10, 10), start=(2.0, 5), goal=(8.0, 5), obstacles=(c,))
    t = gapath_rs.time_path(sc, [(2.0, 5), (8.0, 5)], speed=2.0, wait_step=0.1)
    assert t is not None
    assert judge_discs(t, 0.0, [(1.0, rows, "stay", "stay")]) > -1e-9
    # Free once the cart is more than 1 away from the robot: it must not wait for much more.
    assert t.arrival <= 3.0 + 3.0 + 0.2


def _discs_scene(draw_rows, radius):
    movers = []
    for rows, before, after, r in draw_rows:
        movers.append(
            Circle((rows[0][1], rows[0][2]), r, trajectory=rows, before=before, after=after)
        )
    return Scenario(
        bounds=(0, 0, 12, 12),
        start=(1, 6),
        goal=(11, 6),
        obstacles=tuple(movers),
        robot_radius=radius,
    )


_row = st.tuples(st.floats(0.5, 3.0), st.floats(1.0, 11.0), st.floats(1.0, 11.0))
_mover = st.tuples(
    st.lists(_row, min_size=2, max_size=4),
    st.sampled_from(["stay", "absent"]),
    st.sampled_from(["stay", "absent"]),
    st.floats(0.3, 1.0),
)


def _rows(steps):
    rows, t = [], 0.0
    for dt, x, y in steps:
        rows.append((t, x, y))
        t += dt
    return rows


@settings(max_examples=25, deadline=None)
@given(st.lists(_mover, min_size=1, max_size=5), st.sampled_from([0.0, 0.3]), st.integers(0, 9))
def test_timed_plans_among_trajectories_never_collide_by_the_closed_form(movers, radius, seed):
    """Every feasible timed plan (and its straight-line schedule) keeps the robot's disc apart
    from every trajectory's disc at every instant, by the closed-form closest approach."""
    spec = [(_rows(steps), b, a, r) for steps, b, a, r in movers]
    sc = _discs_scene(spec, radius)
    discs = [(r, rows, b, a) for rows, b, a, r in spec]
    try:
        res = gapath_rs.plan(sc, method="ours", seed=seed, timed=True, max_generations=30)
    except ValueError:  # the start or goal covered when the robot is there: refused
        return
    if res.feasible:
        assert judge_discs(res.schedule, radius, discs) > -1e-9
    t = gapath_rs.time_path(sc, [sc.start, sc.goal], speed=1.0)
    if t is not None:
        assert judge_discs(t, radius, discs) > -1e-9


def test_a_polygon_on_a_trajectory_is_never_entered_by_dense_sampling():
    """A triangle sweeping across the corridor and back: the point robot's schedule never puts it
    inside the triangle at any of 20 000 sampled instants (shapely)."""
    tri = ((4.0, 1.0), (6.0, 1.0), (5.0, 3.0))
    rows = [[0.0, 5.0, 1.0], [2.0, 5.0, 6.0], [4.0, 5.0, 1.0], [6.0, 5.0, 6.0]]
    p = Polygon(tri, trajectory=rows)
    sc = Scenario(bounds=(0, 0, 10, 10), start=(0.5, 5.0), goal=(9.5, 5.0), obstacles=(p,))
    res = gapath_rs.plan(sc, method="ours", seed=3, timed=True)
    assert res.feasible
    s = res.schedule
    for t in np.linspace(0.0, s.arrival, 20_000):
        dx, dy = p.offset(t)
        shape = SPolygon([(x + dx, y + dy) for x, y in tri])
        assert shape.exterior.distance(SPoint(s.position(t))) < 1e-9 or not shape.contains(
            SPoint(s.position(t))
        )


def test_simulate_follows_trajectories_and_sees_their_collisions():
    """The simulation judges a robot that ignores the movers (static planning) against the
    trajectory, and one that plans in time gets through."""
    rows = [[0.0, 5.0, 0.5], [4.0, 5.0, 9.5], [8.0, 5.0, 0.5]]
    c = Circle((5.0, 0.5), 1.0, trajectory=rows)
    sc = Scenario(bounds=(0, 0, 10, 10), start=(0.5, 5.0), goal=(9.5, 5.0), obstacles=(c,))
    blind = gapath_rs.simulate(sc, speed=2.0, lookahead=0.1, timed=False)
    timed = gapath_rs.simulate(sc, speed=2.0)
    assert blind.collided and not timed.collided and timed.reached_goal


def _cart_scene():
    rows = [[0.0, 5.0, 0.5], [4.0, 5.0, 9.5], [8.0, 5.0, 0.5]]
    c = Circle((5.0, 0.5), 1.0, trajectory=rows)
    sc = Scenario(
        bounds=(0, 0, 10, 10), start=(0.5, 5.0), goal=(9.5, 5.0), obstacles=(c,), robot_radius=0.2
    )
    return sc, [(1.0, rows, "stay", "stay")]


def test_plan_many_and_planner_plan_in_time_as_plan_does():
    """``timed=`` in every entry point gives what ``plan`` gives, schedule included."""
    sc, discs = _cart_scene()
    one = gapath_rs.plan(sc, "ours", 4, timed=True, max_speed=2.0)
    many = gapath_rs.plan_many([sc, sc], "ours", [4, 5], timed=True, max_speed=2.0)
    first = gapath_rs.Planner(sc, "ours", 4, max_speed=2.0).plan()
    ws = gapath_rs.Workspace(sc, max_speed=2.0).plan_many([(sc.start, sc.goal)], "ours", 4)
    for r in (many[0], first, ws[0]):
        assert np.array_equal(r.path, one.path) and r.cost == one.cost
        assert np.array_equal(r.schedule.arrive, one.schedule.arrive)
    for r in (one, many[1]):
        assert r.feasible and judge_discs(r.schedule, 0.2, discs) > -1e-9


def test_a_planner_in_time_replans_from_where_and_when_the_robot_is():
    """A replan at t = 3 s from a point on the way: its schedule starts at 3 s and, judged in
    closed form, misses the cart from then on; a planner in space refuses a time."""
    sc, discs = _cart_scene()
    pl = gapath_rs.Planner(sc, "ours", 1, max_speed=2.0)
    pl.plan()
    again = pl.replan(start=(3.0, 6.5), t=3.0)
    assert again.feasible and again.schedule.depart[0] >= 3.0
    assert tuple(again.schedule.path[0]) == (3.0, 6.5)
    assert judge_discs(again.schedule, 0.2, discs) > -1e-9
    with pytest.raises(ValueError, match="only a Planner in time"):
        gapath_rs.Planner(sc, timed=False).replan(t=1.0)
    with pytest.raises(TypeError, match="timed"):
        gapath_rs.plan_many([sc], timed="yes")


# earliest_path (safe intervals, exact waits): judged by the closed form and by brute force.


def _earliest_departure_by_brute_force(sc, discs, speed, step=1e-4, until=20.0):
    """The earliest departure from the start, on the straight leg to the goal, that the
    closed-form judge accepts (a scan in steps of ``step`` s)."""
    a, b = np.array(sc.start, float), np.array(sc.goal, float)
    span = float(np.hypot(*(b - a))) / speed
    for tau in np.arange(0.0, until, step):
        t = gapath_rs.TimedPath(
            np.array([a, b]), np.array([0.0, tau + span]), np.array([tau, tau + span]), speed
        )
        if judge_discs(t, sc.robot_radius, discs) >= 0.0:
            return tau
    return None


def test_earliest_path_and_time_path_wait_exactly_as_long_as_needed():
    """One leg, a cart that stands on it until 3 s and then drives off: earliest_path's and
    time_path's (exact waits) departure is the brute-force earliest to 1e-4 s (wait steps of 0.1 s
    lose up to 0.1 s)."""
    rows = [[0.0, 5.0, 5.0], [3.0, 5.0, 5.0], [4.0, 5.0, 9.0]]
    c = Circle((5.0, 5.0), 1.0, trajectory=rows)
    sc = Scenario(bounds=(0, 0, 10, 10), start=(2.0, 5), goal=(8.0, 5), obstacles=(c,))
    discs = [(1.0, rows, "stay", "stay")]
    e = gapath_rs.earliest_path(sc, speed=2.0)
    want = _earliest_departure_by_brute_force(sc, discs, 2.0)
    assert e is not None and len(e.path) == 2
    assert judge_discs(e, 0.0, discs) >= -1e-12
    assert want - 1e-4 <= e.depart[0] <= want + 1e-9
    exact = gapath_rs.time_path(sc, [sc.start, sc.goal], speed=2.0)
    assert judge_discs(exact, 0.0, discs) >= -1e-12
    assert want - 1e-4 <= exact.depart[0] <= want + 1e-9
    stepped = gapath_rs.time_path(sc, [sc.start, sc.goal], speed=2.0, wait_step=0.1)
    assert e.arrival <= stepped.arrival and exact.arrival <= stepped.arrival
    assert stepped.arrival - exact.arrival > 0.01  # the steps do lose time here


@settings(max_examples=40, deadline=None)
@given(st.lists(_mover, min_size=1, max_size=6), st.sampled_from([0.0, 0.3]))
def test_earliest_paths_never_collide_and_beat_the_stepped_schedule(movers, radius):
    """Among random trajectories and a wall with a gap: every earliest path misses every disc
    by the closed form and every wall by shapely, is no sooner than the straight line allows,
    and arrives no later than time_path's stepped waits on the same straight leg."""
    spec = [(_rows(steps), b, a, r) for steps, b, a, r in movers]
    sc = _discs_scene(spec, radius)
    wall = (Rect((5.5, 0.0), (6.5, 5.0)), Rect((5.5, 7.0), (6.5, 12.0)))
    walled = sc.replace(obstacles=sc.obstacles + wall)
    discs = [(r, rows, b, a) for rows, b, a, r in spec]
    for scene in (sc, walled):
        try:
            e = gapath_rs.earliest_path(scene, speed=1.0)
        except ValueError:  # the start or goal covered: refused by the environment
            continue
        if e is None:
            continue
        assert judge_discs(e, radius, discs) >= -1e-12
        for p, q in zip(e.path, e.path[1:]):
            leg = LineString([p, q])
            assert all(leg.distance(box_of(w)) >= radius - 1e-9 for w in wall if scene is walled)
        assert e.arrival >= math.dist(sc.start, sc.goal) - 1e-9
    straight = gapath_rs.earliest_path(sc, speed=1.0, corners=False)
    stepped = gapath_rs.time_path(sc, [sc.start, sc.goal], speed=1.0, wait_step=0.1)
    if stepped is not None:
        assert straight is not None and straight.arrival <= stepped.arrival + 1e-9


@settings(max_examples=40, deadline=None)
@given(
    st.lists(_mover, min_size=1, max_size=6),
    st.sampled_from([0.0, 0.3]),
    st.tuples(st.floats(2.0, 10.0), st.floats(1.0, 11.0)),
)
def test_exact_waits_along_a_path_never_collide_and_beat_every_wait_step(movers, radius, via):
    """time_path's exact waits on a two-leg path among random trajectories: the schedule misses
    every disc by the closed form, and arrives no later than the stepped search at any step."""
    spec = [(_rows(steps), b, a, r) for steps, b, a, r in movers]
    sc = _discs_scene(spec, radius)
    discs = [(r, rows, b, a) for rows, b, a, r in spec]
    path = [sc.start, via, sc.goal]
    try:
        exact = gapath_rs.time_path(sc, path, speed=1.0)
    except ValueError:  # the start or goal covered: refused by the environment
        return
    for step in (0.5, 0.1, 0.02):
        stepped = gapath_rs.time_path(sc, path, speed=1.0, wait_step=step)
        if stepped is not None:
            assert exact is not None and exact.arrival <= stepped.arrival + 1e-9
    if exact is not None:
        assert judge_discs(exact, radius, discs) >= -1e-12
        assert np.allclose(exact.path, path) and (exact.depart >= exact.arrive - 1e-12).all()


def box_of(r):
    return shapely_box(r.min[0], r.min[1], r.max[0], r.max[1])


def test_earliest_path_keeps_a_point_robot_out_of_moving_polygons_by_sampling():
    """Rectangles and a non-convex polygon on trajectories, a point robot: 20 000 instants,
    never strictly inside one (shapely)."""
    u = (
        (0.0, 0.0),
        (2.0, 0.0),
        (2.0, 2.0),
        (1.5, 2.0),
        (1.5, 0.5),
        (0.5, 0.5),
        (0.5, 2.0),
        (0.0, 2.0),
    )
    movers = (
        Polygon(u, trajectory=[[0.0, 0.0, 0.0], [3.0, 4.0, 3.0], [6.0, 8.0, 0.0]]),
        Rect((6.0, 8.0), (7.0, 9.0), trajectory=[[0.0, 6.0, 8.0], [5.0, 6.0, 1.0]]),
    )
    sc = Scenario(bounds=(0, 0, 10, 10), start=(0.5, 5.0), goal=(9.5, 5.0), obstacles=movers)
    e = gapath_rs.earliest_path(sc, speed=1.5)
    assert e is not None
    for t in np.linspace(0.0, e.arrival, 20_000):
        p = SPoint(e.position(t))
        for m in movers:
            dx, dy = m.offset(t)
            pts = [(x + dx, y + dy) for x, y in m.points] if isinstance(m, Polygon) else [
                (m.min[0] + dx, m.min[1] + dy), (m.max[0] + dx, m.min[1] + dy),
                (m.max[0] + dx, m.max[1] + dy), (m.min[0] + dx, m.max[1] + dy),
            ]  # fmt: skip
            shape = SPolygon(pts)
            assert not shape.contains(p) or shape.exterior.distance(p) < 1e-9


def test_earliest_path_refuses_bad_input_by_name():
    sc, _ = _cart_scene()
    with pytest.raises(ValueError, match="speed"):
        gapath_rs.earliest_path(sc, speed=0.0)
    with pytest.raises(ValueError, match="extra"):
        gapath_rs.earliest_path(sc, speed=1.0, extra=[[1.0, 2.0, 3.0]])
    with pytest.raises(TypeError, match="corners"):
        gapath_rs.earliest_path(sc, speed=1.0, corners="no")
    with pytest.raises(ValueError, match="horizon"):
        gapath_rs.earliest_path(sc, speed=1.0, horizon=-1.0)
    with pytest.raises(ValueError, match="t0"):
        gapath_rs.earliest_path(sc, speed=1.0, t0=math.inf)
    with pytest.raises(ValueError, match="extra: at most 20000 points"):
        gapath_rs.earliest_path(sc, speed=1.0, extra=np.full((20_001, 2), 5.0))


def test_a_plan_in_time_cut_by_its_limit_keeps_its_best_schedule():
    """The GA uses its whole limit and still reports the best path's schedule: a share of the
    limit is kept for timing it (it used to find the limit passed and report no schedule)."""
    sc = gapath_rs.load_scenario(EXAMPLES / "carts.json")
    r = gapath_rs.plan(
        sc, "ours", 0, max_speed=2.0, time_limit_s=0.1, max_generations=10**6, stop_tolerance=0
    )
    assert r.status == "time_limit" and r.feasible and r.schedule is not None
    carts = [o for o in sc.obstacles if o.trajectory is not None and isinstance(o, Circle)]
    discs = [(c.radius, c.trajectory, c.before, c.after) for c in carts]
    assert judge_discs(r.schedule, sc.robot_radius, discs) >= -1e-9


def _crossing_carts(seed: int) -> Scenario:
    """An empty 12 × 6 room crossed by 8 carts (radius 0.5, speed about 1) on straight lines
    from one end wall to the other, each present only while it crosses; the robot (radius 0.5)
    goes from (1, 3) to (11, 3)."""
    rng = np.random.default_rng(seed)
    carts = []
    for _ in range(8):
        y0, y1 = rng.uniform(0.5, 5.5, 2)
        t0 = rng.uniform(0, 6)
        ends = [[t0, 11.5, y0], [t0 + 11, 0.5, y1]]
        rows = ends if rng.random() < 0.5 else [[t0, 0.5, y0], [t0 + 11, 11.5, y1]]
        rows = [[round(v, 2) for v in r] for r in rows]
        carts.append(
            Circle(tuple(rows[0][1:]), 0.5, trajectory=rows, before="absent", after="absent")
        )
    sc = Scenario(bounds=(0, 0, 12, 6), start=(1, 3), goal=(11, 3), obstacles=tuple(carts))
    return sc.replace(robot_radius=0.5)


@pytest.mark.parametrize("seed", [0, 2, 16, 25])
def test_a_plan_in_time_waits_where_the_corners_leave_no_place_to(seed):
    """An empty room has no corners, so the earliest arrival through them (the start and goal
    alone) finds none among the carts; the GA's timed seed waits on its lattice of wait points
    (here the unit cells' centres) and arrives within 1% of the earliest arrival through those
    points, judged free by the closed-form disc check. (Seeded through the corners alone, the
    GA found no schedule for seeds 0 and 2 and arrived 20–45% late for 16 and 25.)"""
    sc = _crossing_carts(seed)
    assert gapath_rs.earliest_path(sc, speed=1.0) is None
    centres = np.array([(x + 0.5, y + 0.5) for y in range(6) for x in range(12)], float)
    best = gapath_rs.earliest_path(sc, speed=1.0, extra=centres, corners=False)
    assert best is not None
    r = gapath_rs.plan(sc, "ours", 0, max_speed=1.0, preferred_clearance=0.0)
    assert r.feasible and r.schedule is not None
    assert r.schedule.arrival <= 1.01 * best.arrival, (r.schedule.arrival, best.arrival)
    discs = [(0.5, c.trajectory, c.before, c.after) for c in sc.obstacles]
    assert judge_discs(r.schedule, 0.5, discs) >= -1e-9


def test_a_plan_in_time_that_must_wait_on_a_straight_leg_arrives_as_early():
    """A cart crosses the start soon after t = 0 and another crosses the way ahead for a while:
    the earliest arrival drives off at once and waits on the straight line, short of the second
    cart's lane. The GA in time arrives no later than the earliest arrival through the cells'
    centres, judged free in closed form (that a kept waypoint on a line is a place to wait is
    `timing::tests::a_kept_waypoint_on_a_line_is_a_place_to_wait`)."""
    # A corridor hardly wider than the robot; the carts cross it upwards.
    first = Circle((0.5, -1.0), 0.5, trajectory=[[1.0, 0.5, -1.0], [4.0, 0.5, 2.0]], after="absent")
    second = Circle(
        (6.0, -1.0), 0.5, trajectory=[[2.0, 6.0, -1.0], [10.0, 6.0, 2.0]], after="absent"
    )
    sc = Scenario(
        bounds=(0, 0, 10, 1.2), start=(0.5, 0.6), goal=(9.5, 0.6), obstacles=(first, second)
    )
    sc = sc.replace(robot_radius=0.5)
    centres = np.array([(x + 0.5, 0.6) for x in range(10)], float)
    best = gapath_rs.earliest_path(sc, speed=1.0, extra=centres, corners=False)
    assert best is not None and best.arrival > 10.0
    r = gapath_rs.plan(sc, "ours", 0, max_speed=1.0, preferred_clearance=0.0)
    assert r.feasible and r.schedule is not None
    assert r.schedule.arrival <= best.arrival + 1e-9, (r.schedule.arrival, best.arrival)
    s = r.schedule
    discs = [(0.5, c.trajectory, c.before, c.after) for c in sc.obstacles]
    assert judge_discs(s, 0.5, discs) >= -1e-9


def test_stay_at_goal_arrives_only_where_no_cart_comes_later():
    """A cart crosses the goal a while after the robot could first get there. Arriving ends the
    plan by default, so the earliest arrival gets there first and the cart would then run into
    it; with stay_at_goal (TO-AA-SIPP's task) earliest_path, time_path and the GA in time arrive
    only once the cart has passed, and the robot standing at the goal from then on is judged
    free of it in closed form. Stepped waits cannot stay: a ValueError names the option."""
    cart = Circle((8.0, -1.0), 0.5, trajectory=[[6.0, 8.0, -1.0], [10.0, 8.0, 5.0]], after="absent")
    sc = Scenario(bounds=(0, 0, 10, 4), start=(1, 2), goal=(8, 2), obstacles=(cart,))
    sc = sc.replace(robot_radius=0.5)
    disc = (0.5, cart.trajectory, cart.before, cart.after)

    def stays_free(timed):
        end = timed.arrival
        standing = (end, end + 100.0, np.asarray(timed.path[-1], float), np.zeros(2))
        pieces = trajectory_pieces(cart.trajectory, cart.before, cart.after, end + 100.0)
        least = min(closest_approach(standing, q) for q in pieces) - 1.0
        return judge_discs(timed, 0.5, [disc]) >= -1e-9 and least >= -1e-9

    first = gapath_rs.earliest_path(sc, speed=1.0)
    assert first.arrival == pytest.approx(7.0) and not stays_free(first)
    stay = gapath_rs.earliest_path(sc, speed=1.0, stay_at_goal=True)
    assert stays_free(stay)
    # An open room has no corners: the one route waits at the start, then drives 7 s. The
    # earliest departure that stays free, by a scan of departures every 1e-3 s:
    leave = next(
        k * 1e-3
        for k in range(20_000)
        if stays_free(
            gapath_rs.TimedPath(
                stay.path, np.array([0.0, k * 1e-3 + 7]), np.array([k * 1e-3, k * 1e-3 + 7]), 1.0
            )
        )
    )
    assert leave + 7.0 - 1e-3 <= stay.arrival <= leave + 7.0 + 1e-9
    timed = gapath_rs.time_path(sc, [sc.start, sc.goal], 1.0, stay_at_goal=True)
    assert timed.arrival == pytest.approx(stay.arrival, abs=1e-9) and stays_free(timed)
    r = gapath_rs.plan(sc, "ours", 0, max_speed=1.0, preferred_clearance=0.0, stay_at_goal=True)
    assert r.feasible and stays_free(r.schedule)
    # The cart's disc leaves the goal's reach once its centre is 1 past it (y = 3, t = 8 2/3).
    assert r.schedule.arrival >= 6.0 + 4.0 / 1.5 - 1e-9
    with pytest.raises(ValueError, match="stay_at_goal: needs exact waits"):
        gapath_rs.time_path(sc, [sc.start, sc.goal], 1.0, wait_step=0.1, stay_at_goal=True)
