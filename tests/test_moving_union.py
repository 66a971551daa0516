"""No way through a wall in time: a point robot planning among moving obstacles may touch the
boundary of the union of what is there at each instant (movers touching movers, static obstacles,
the outside of the bounds), never its interior. Judged at dense instants by shapely, point by
point in each obstacle's frame (never by the planner's predicate)."""

import math

import gapath_rs
import numpy as np
import pytest
from gapath_rs.backends import CORE, REFERENCE
from helpers import crosses_a_wall, interior_at
from hypothesis import given, settings
from hypothesis import strategies as st

BOUNDS = (0.0, 0.0, 100.0, 100.0)


def rect(lo, hi, **motion):
    return gapath_rs.Rect(lo, hi, **motion)


def cases():
    """The campaign's walls: (name, scenario, a path straight through)."""
    sc = gapath_rs.Scenario
    yield (
        "touching movers",
        sc(
            BOUNDS,
            (10, 50),
            (90, 50),
            [rect((45, 0), (55, 50), appears_at=0.0), rect((45, 50), (55, 100), appears_at=0.0)],
        ),
        [(10, 50), (90, 50)],
    )
    yield (
        "mover flush with a static rectangle",
        sc(
            BOUNDS,
            (10, 50),
            (90, 50),
            [rect((45, 0), (55, 50)), rect((45, 50), (55, 100), appears_at=0.0)],
        ),
        [(10, 50), (90, 50)],
    )
    yield (
        "mover flush with the frame",
        sc(BOUNDS, (10, 0), (90, 0), [rect((45, 0), (55, 100), appears_at=0.0)]),
        [(10, 0), (90, 0)],
    )
    # Two rectangles sliding up together at 1 unit/s; the path rises with their common edge.
    up = {"velocity": (0.0, 1.0)}
    yield (
        "touching rectangles sliding together",
        sc(
            BOUNDS,
            (10, 50),
            (90, 58),
            [rect((45, 0), (55, 50), **up), rect((45, 50), (55, 90), **up)],
        ),
        [(10, 50), (90, 58)],
    )
    # A static rectangle and a mover sliding along its side: the path runs up their common edge.
    yield (
        "a mover sliding along a static one",
        sc(
            BOUNDS,
            (50, 2),
            (50, 45),
            [rect((40, 10), (50, 60)), rect((50, 10), (60, 50), velocity=(0.0, 0.5))],
        ),
        [(50, 2), (50, 45)],
    )


CASES = list(cases())
IDS = [c[0] for c in CASES]


def _speed(path, seconds=8.0):
    return math.dist(path[0], path[-1]) / seconds


@pytest.mark.parametrize("name,sc,path", CASES, ids=IDS)
def test_the_judge_sees_the_straight_run_through_the_wall(name, sc, path):
    # The straight schedule, no waits, is what the planner gave before the union rule.
    speed = _speed(path)
    n = 2000
    ts = np.linspace(0.0, 8.0, n)
    p0, p1 = np.array(path[0], float), np.array(path[1], float)
    pos = p0 + (ts / 8.0)[:, None] * (p1 - p0)
    assert interior_at(sc, pos[:, 0], pos[:, 1], ts).any(), name
    assert speed > 0


@pytest.mark.parametrize("name,sc,path", CASES, ids=IDS)
def test_no_schedule_runs_through_a_wall_of_touching_obstacles(name, sc, path):
    t = gapath_rs.time_path(sc, path, _speed(path))
    assert t is None or not crosses_a_wall(sc, t), (name, t)
    with pytest.raises(ValueError, match="reference backend has no moving obstacles"):
        gapath_rs.time_path(sc, path, _speed(path), backend=REFERENCE)


@pytest.mark.parametrize("name,sc,path", CASES, ids=IDS)
def test_plans_in_time_and_simulations_never_cross_the_wall(name, sc, path):
    speed = _speed(path)
    r = gapath_rs.plan(sc, timed=True, method="ours", max_speed=speed, max_generations=30)
    if r.feasible:
        assert r.schedule is not None and not crosses_a_wall(sc, r.schedule), (name, r.path)
    sim = gapath_rs.simulate(sc, speed=speed, dt=0.02, horizon=20, timed=True)
    if sim.collided:
        return  # reported, not hidden
    # Each step follows the route's polyline (the trajectory keeps its ends only): judge the robot
    # where it is at every step's end, 0.02 s apart (a fifth of a unit at most here; walls are 10).
    t, x, y = sim.trajectory.T
    assert not interior_at(sc, x, y, t).any(), name


def test_a_simulated_point_robot_driven_into_the_wall_is_a_collision():
    # Untimed, the robot follows the straight static plan (the movers are not there at t < 0 …
    # they are from 0 on), so the union test of the simulation must report the crossing.
    name, sc, path = CASES[0]
    run = gapath_rs.simulation._Run(
        sc, 10.0, 0.1, 1.0, gapath_rs.Planner(sc.replace(obstacles=()), method="ours"), CORE
    )
    assert run.check_pieces([((10.0, 50.0), (90.0, 50.0), 0.0, 8.0)])
    assert not run.check_pieces([((10.0, 10.0), (40.0, 10.0), 0.0, 3.0)])


# Walls of touching grid-snapped pieces, some static, some moving together or alone, some
# appearing later; a path of up to three legs across them.
velocity = st.sampled_from([(0.0, 0.0), (0.0, 1.0), (0.0, -1.0), (1.0, 0.0), (-2.0, 0.0)])
window = st.sampled_from([None, 0.0, 1.0, 3.0])
lattice = st.integers(0, 10).map(lambda k: 10.0 * k)


@st.composite
def wall_scene(draw):
    x = draw(st.sampled_from([30.0, 40.0, 50.0, 60.0]))
    cuts = sorted(set(draw(st.lists(st.integers(1, 9), min_size=1, max_size=4))))
    ys = [0.0] + [10.0 * c for c in cuts] + [100.0]
    shared = draw(velocity)
    obstacles = []
    for lo, hi in zip(ys, ys[1:]):
        kind = draw(st.sampled_from(["static", "shared", "own", "appears"]))
        motion = {}
        if kind == "shared":
            motion = {"velocity": shared}
        elif kind == "own":
            motion = {"velocity": draw(velocity)}
        elif kind == "appears":
            motion = {"appears_at": draw(window)}
        obstacles.append(rect((x, lo), (x + 10.0, hi), **motion))
    y0 = draw(lattice)
    pts = [(10.0, y0)]
    for _ in range(draw(st.integers(0, 2))):
        pts.append((draw(st.sampled_from([x, x + 5.0, x + 10.0])), draw(lattice)))
    pts.append((90.0, draw(lattice)))
    sc = gapath_rs.Scenario(BOUNDS, pts[0], pts[-1], obstacles)
    return sc, pts


@settings(max_examples=60, deadline=None)
@given(wall_scene(), st.floats(2.0, 20.0))
def test_random_walls_of_touching_movers_are_never_crossed(scene, speed):
    sc, pts = scene
    try:
        core = gapath_rs.time_path(sc, pts, speed, max_wait=5.0, wait_step=0.25)
    except ValueError:
        return  # a waypoint inside a static piece
    if core is not None:
        assert not crosses_a_wall(sc, core), (sc.obstacles, pts, core)
