"""Timed paths among moving obstacles (gapath_rs.time_path) and planning in time
(simulate(timed=True)): schedules that are free when checked densely in time by shapely, waits
where a crossing needs them, never sooner than the top speed allows, route switches held back by
the switch margin, and bad input named. Moving obstacles are not the paper's: no twin (the
reference backend refuses them), these judges hold the core."""

import math

import gapath_rs
import numpy as np
import pytest
from gapath_rs.backends import CORE, NO_TIME, REFERENCE, core_of
from gapath_rs.params import Pace
from hypothesis import given, settings
from hypothesis import strategies as st
from scenes import EXAMPLES, scenario_files


def _crossing():
    return gapath_rs.load_scenario(EXAMPLES / "crossing.json")


def _dense_clearance(sc, timed, step=0.002):
    """The smallest gap between the robot's disc and any obstacle, judged at many instants (the
    obstacles moved there, the robot where the schedule puts it), with shapely."""
    from scenes import shapely_obstacles
    from shapely.geometry import Point

    best = math.inf
    for t in np.arange(timed.arrive[0], timed.arrival + step, step):
        snap = sc.at_time(float(t))
        walls = shapely_obstacles(snap)
        p = Point(timed.position(float(t)))
        best = min(best, min((w.distance(p) for w in walls), default=math.inf))
    return best - sc.robot_radius


def test_the_robot_waits_for_the_crossing_square():
    sc = _crossing()
    straight = [sc.start, sc.goal]
    t = gapath_rs.time_path(sc, straight, 10.0)
    assert t is not None and t.waits[0] > 0.5  # it must let the square pass first
    assert t.arrival == pytest.approx(t.depart[0] + 8.0)
    assert _dense_clearance(sc, t) >= -1e-6
    # Refined: a way behind the square, earlier than waiting.
    r = gapath_rs.time_path(sc, straight, 10.0, refine=200, seed=0)
    assert r.arrival < t.arrival - 0.3 and _dense_clearance(sc, r) >= -1e-6
    assert r.position(0.0) == pytest.approx(sc.start) and r.position(1e9) == pytest.approx(sc.goal)


@settings(max_examples=25)
@given(
    vy=st.floats(2.0, 15.0),
    y0=st.floats(-40.0, 20.0),
    t0=st.floats(0.0, 3.0),
    seed=st.integers(0, 100),
)
def test_schedules_are_free_at_every_instant_and_no_faster_than_the_top_speed(vy, y0, t0, seed):
    sc = gapath_rs.Scenario(
        (0, 0, 100, 100),
        (10, 50),
        (90, 50),
        [
            gapath_rs.Rect((45, y0), (55, y0 + 10), velocity=(0.0, vy)),
            gapath_rs.Circle((70, 25), 6),
        ],
        robot_radius=1.0,
    )
    route = [sc.start, (50, 60), sc.goal]
    plain = gapath_rs.time_path(sc, route, 10.0, t0=t0)
    a = gapath_rs.time_path(sc, route, 10.0, t0=t0, refine=30, seed=seed)
    assert (a is None) == (plain is None)
    if a is None:
        return
    assert a.arrival <= plain.arrival  # the refinement keeps what is sooner
    for t in (a, plain):
        assert np.all(t.depart >= t.arrive - 1e-12) and t.arrive[0] == t0
        legs = np.hypot(*np.diff(t.path, axis=0).T)
        assert np.all(t.arrive[1:] - t.depart[:-1] >= legs / 10.0 * (1 - 1e-12))
        assert _dense_clearance(sc, t, step=0.01) >= -1e-6


def test_planning_in_time_reaches_the_crossing_goal_sooner_and_keeps_its_route():
    sc = _crossing()
    old = gapath_rs.simulate(sc, speed=10, dt=0.1, timed=False)
    new = gapath_rs.simulate(sc, speed=10, dt=0.1, timed=True)
    assert new.status == "reached" and not new.collided and new.min_clearance > 0
    assert new.final_time <= 9.0 < old.final_time
    assert new.timed and new.route_switches == 0
    assert all("arrival" in r for r in new.replans)
    with pytest.raises(ValueError, match="reference backend has no moving obstacles"):
        gapath_rs.simulate(sc, speed=10, dt=0.1, timed=True, backend=REFERENCE)


def test_a_point_robot_waits_for_movers_and_its_collisions_are_seen():
    # A point robot's clearance is 0 wherever it meets an obstacle: inside or not, the segments'
    # policy (deeper than tol) must decide, as for static obstacles.
    sc = _crossing().replace(robot_radius=0.0)
    t = gapath_rs.time_path(sc, [sc.start, sc.goal], 10.0)
    assert t.waits[0] > 0.5 and _dense_clearance(sc, t) >= -1e-6
    # A square running at the robot faster than it can get away: a collision either way.
    for r in (0.0, 1.0):
        ram = gapath_rs.Scenario(
            (0, 0, 100, 100),
            (10, 50),
            (90, 50),
            [gapath_rs.Rect((60, 40), (80, 60), velocity=(-60.0, 0.0))],
            robot_radius=r,
        )
        res = gapath_rs.simulate(ram, speed=1.0, dt=0.1, horizon=3.0)
        assert res.collided and res.status == "collision", r


def _timed_cost_terms(sc, res, speed):
    """Eq. 1 of a plan in time from its parts: the length term is the distance driven by the
    arrival (waits included), the turning term as usual (method ours: its weight scaled by the
    query's shortest length over the diagonal, when shorter)."""
    x0, y0, x1, y1 = sc.bounds
    w = res.config.weights
    diag = math.hypot(x1 - x0, y1 - y0)
    w_turn = w[1] * min(1.0, res.seed_length / diag)
    return w[0] * (res.schedule.arrival * speed / diag) + w_turn * (res.total_turning / math.pi)


def test_planning_in_time_optimises_the_arrival():
    """Each method's plan in time is costed by its arrival (Eq. 1 from its parts) and free when
    sampled densely."""
    sc = _crossing()
    space = gapath_rs.plan(sc, method="ours", max_speed=10.0, timed=False)
    space_arrival = gapath_rs.time_path(sc, space.path, 10.0).arrival
    for method in ("ours", "proposed"):
        a = gapath_rs.plan(sc, method=method, seed=3, timed=True, max_speed=10.0)
        assert a.feasible and a.cost == pytest.approx(_timed_cost_terms(sc, a, 10.0), rel=1e-12)
        assert _dense_clearance(sc, a.schedule, step=0.01) >= -1e-6
    # Ours goes behind the square instead of waiting for it on the straight line.
    ours = gapath_rs.plan(sc, method="ours", seed=3, timed=True, max_speed=10.0)
    assert ours.schedule.arrival < space_arrival - 0.3
    assert ours.to_dict()["schedule"]["arrival"] == ours.schedule.arrival
    with pytest.raises(TypeError, match="timed"):
        gapath_rs.plan(sc, timed=1)


def test_the_timed_cost_ignores_duplicate_and_collinear_waypoints():
    sc = _crossing()
    env = CORE.environment(sc, gapath_rs.Config(max_speed=10.0), Pace(0.0, 10.0, 0.1, 20.0))
    w = (1.0, 0.02, 10.0, 1.0)
    p = [sc.start, (45.0, 44.5), sc.goal]
    padded = [sc.start, sc.start, (27.5, 47.25), (45.0, 44.5), (45.0, 44.5), sc.goal]
    assert env.cost(w, p) == pytest.approx(env.cost(w, padded), abs=1e-12)
    # Timed, the straight line costs its wait: more than its length alone.
    plain = CORE.environment(sc, gapath_rs.Config())
    assert env.cost(w, [sc.start, sc.goal]) > plain.cost(w, [sc.start, sc.goal]) + 1e-3


@settings(max_examples=12, deadline=None)
@given(
    vy=st.floats(3.0, 12.0),
    y0=st.floats(-30.0, 20.0),
    x=st.floats(10.0, 60.0),
    t=st.floats(0.0, 2.0),
)
def test_a_replan_in_time_is_free_and_no_later_than_the_routes_it_was_given(vy, y0, x, t):
    sc = gapath_rs.Scenario(
        (0, 0, 100, 100),
        (10, 50),
        (90, 50),
        [
            gapath_rs.Rect((45, y0), (55, y0 + 10), velocity=(0.0, vy)),
            gapath_rs.Rect((70, 80), (80, 90), velocity=(0.0, -vy)),
            gapath_rs.Circle((70, 25), 6),
        ],
        robot_radius=1.0,
    )
    from gapath_rs.backends import movers
    from gapath_rs.params import Pace, Traffic

    pos = (x, 50.0)
    traffic = Traffic(movers(sc), Pace(t, 10.0, 0.1, 20.0))
    env = CORE.environment(gapath_rs.backends.static_part(sc))
    extra = [[pos, (60.0, 70.0), sc.goal]]
    count, found = CORE.timed_replan(env, traffic, pos, sc.goal, 0.5, 8.0, extra)
    assert count >= 1
    given_route = gapath_rs.time_path(sc.replace(start=pos), extra[0], 10.0, t0=t)
    assert found is not None or given_route is None
    if found is None:
        return
    path, arrive, depart = (np.asarray(v, float) for v in found)
    assert np.allclose(path[0], pos) and np.allclose(path[-1], sc.goal) and arrive[0] == t
    if given_route is not None:
        assert arrive[-1] <= given_route.arrival + 1e-9
    timed = gapath_rs.TimedPath(path, arrive, depart, 10.0)
    assert _dense_clearance(sc, timed, step=0.01) >= -1e-6
    with pytest.raises(ValueError, match="reference backend has no moving obstacles"):
        core_of(REFERENCE, NO_TIME).timed_replan(env, traffic, pos, sc.goal, 0.5, 8.0, extra)


def test_the_switch_margin_holds_back_small_improvements():
    sc = gapath_rs.load_scenario(scenario_files("paper")[0])
    x0, y0, x1, y1 = sc.bounds
    mid = ((sc.start[0] + sc.goal[0]) / 2, (sc.start[1] + sc.goal[1]) / 2)
    movers = [
        gapath_rs.Rect(
            (mid[0] - 10 + k * 30, y0 + 5), (mid[0] + 10 + k * 30, y0 + 25), velocity=(0, 30.0)
        )
        for k in (-1, 0, 1)
    ]
    dyn = sc.replace(obstacles=sc.obstacles + tuple(movers))
    eager = gapath_rs.simulate(dyn, speed=40, dt=0.1, timed=True, switch_margin=0.0)
    calm = gapath_rs.simulate(dyn, speed=40, dt=0.1, timed=True, switch_margin=0.5)
    for r in (eager, calm):
        assert not r.collided
    assert calm.route_switches <= eager.route_switches
    assert sum(r["status"] == "kept" for r in calm.replans) >= sum(
        r["status"] == "kept" for r in eager.replans
    )


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(speed=0.0), "speed"),
        (dict(speed=10.0, wait_step=-1.0), "wait_step"),
        (dict(speed=10.0, max_wait=math.nan), "max_wait"),
        (dict(speed=10.0, t0=math.inf), "t0"),
        (dict(speed=10.0, refine=-3), "refine"),
    ],
)
def test_bad_timing_input_names_the_option(kwargs, match):
    sc = _crossing()
    with pytest.raises(ValueError, match=match):
        gapath_rs.time_path(sc, [sc.start, sc.goal], **kwargs)


def test_bad_simulation_options_name_the_option():
    sc = _crossing()
    with pytest.raises(ValueError, match="switch_margin"):
        gapath_rs.simulate(sc, timed=True, switch_margin=1.5)
    with pytest.raises(ValueError, match="replan_period"):
        gapath_rs.simulate(sc, timed=True, replan_period=0.0)
    with pytest.raises(TypeError, match="timed"):
        gapath_rs.simulate(sc, timed="yes")


def test_cli_simulates_in_time(tmp_path):
    from scenes import run_cli

    out = run_cli(
        "simulate", str(EXAMPLES / "crossing.json"), "--timed", "--json", str(tmp_path / "s.json")
    )
    assert out.returncode == 0, out.stderr
    assert "route switches 0" in out.stdout and "reached" in out.stdout
    import json

    d = json.loads((tmp_path / "s.json").read_text())
    assert d["timed"] and d["final_time"] <= 9.0


def test_cli_plans_in_time(tmp_path):
    from scenes import run_cli

    out = run_cli(
        "plan",
        str(EXAMPLES / "crossing.json"),
        "--method",
        "ours",
        "--timed",
        "--max-speed",
        "10",
        "--json",
        str(tmp_path / "p.json"),
    )
    assert out.returncode == 0, out.stderr
    import json
    import re

    d = json.loads((tmp_path / "p.json").read_text())
    assert d["schedule"]["arrival"] < 8.5 and d["config"]["max_speed"] == 10.0
    # The report prints the schedule's arrival, among the movers.
    shown = re.search(r"arrival +([0-9.]+) s among the moving obstacles", out.stdout)
    assert shown and float(shown.group(1)) == round(d["schedule"]["arrival"], 3)
    # Nothing moves in a paper scenario: --timed says so instead of planning.
    static = run_cli("plan", str(EXAMPLES / "paper_n5.json"), "--timed")
    assert static.returncode != 0 and "no moving obstacles" in static.stderr
