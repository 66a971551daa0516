"""Dynamic environments: warm replanning, moving/appearing obstacles, the simulation's exact collisions."""

import json

import gapath_rs
import gapath_rs.reference as reference
import numpy as np
import pytest
from scenes import EXAMPLES

SMALL = dict(population_size=12, max_generations=15)


def blocker_on(path, size=8.0):
    """A square centred on the middle of the path's longest segment."""
    p = np.asarray(path)
    k = int(np.argmax(np.hypot(*np.diff(p, axis=0).T)))
    c = 0.5 * (p[k] + p[k + 1])
    return gapath_rs.Rect((c[0] - size / 2, c[1] - size / 2), (c[0] + size / 2, c[1] + size / 2))


@pytest.mark.parametrize("cls", [gapath_rs.Planner, reference.Planner])
def test_warm_replan_after_an_obstacle_moves_onto_the_path(cls, paper_example):
    pl = cls(paper_example, seed=3, **SMALL)
    first = pl.plan()
    assert first.feasible
    new_obs = list(paper_example.obstacles) + [blocker_on(first.path)]
    env = paper_example.replace(obstacles=tuple(new_obs)).reference_environment()
    assert env.count_infeasible([tuple(p) for p in first.path]) > 0  # the old path is now blocked
    again = pl.replan(obstacles=new_obs)
    assert again.feasible
    assert env.count_infeasible([tuple(p) for p in again.path]) == 0
    moved = pl.replan(start=tuple(again.path[1]))  # the robot advanced to the next waypoint
    assert moved.feasible and tuple(moved.path[0]) == tuple(again.path[1])


@pytest.mark.parametrize("method", ["proposed", "ours"])
def test_planners_agree_call_for_call(paper_example, method):
    runs = []
    for cls in (gapath_rs.Planner, reference.Planner):
        pl = cls(paper_example, method=method, seed=7, **SMALL)
        a = pl.plan()
        b = pl.replan(obstacles=list(paper_example.obstacles) + [blocker_on(a.path)])
        c = pl.replan(start=(60.0, 400.0))
        runs.append([(r.path.tolist(), r.generations, r.mutations, r.seed) for r in (a, b, c)])
    assert runs[0] == runs[1]
    assert len({r[3] for r in runs[0]}) == 3  # each call draws from its own seed


def test_planner_is_reproducible(paper_example):
    def seq():
        pl = gapath_rs.Planner(paper_example, seed=1, **SMALL)
        return [pl.plan().path.tolist(), pl.replan(start=(60.0, 420.0)).path.tolist()]

    assert seq() == seq()


@pytest.mark.parametrize("name", ["crossing.json", "door.json"])
def test_avoidable_examples_have_no_collision(name):
    sc = gapath_rs.load_scenario(EXAMPLES / name)
    assert sc.dynamic
    sim = gapath_rs.simulate(sc, speed=10, dt=0.1, horizon=40)
    assert not sim.collided and sim.status == "reached" and sim.reached_goal
    assert sim.min_clearance >= -1e-6
    assert len(sim.replans) >= 2  # the change forced at least one replan
    assert all(r["feasible"] for r in sim.replans)
    t = sim.trajectory
    assert np.all(np.diff(t[:, 0]) > 0) and tuple(t[-1, 1:]) == sc.goal
    step = np.hypot(*np.diff(t[:, 1:], axis=0).T)
    assert np.all(step <= 10 * 0.1 + 1e-9)  # constant speed at most


def test_forced_collision_is_reported():
    # A full-height wall sweeping left at 30 units/s: the robot (speed 5) cannot escape it.
    wall = gapath_rs.Rect((60, 0), (70, 100), velocity=(-30, 0))
    sc = gapath_rs.Scenario(
        bounds=(0, 0, 100, 100), start=(10, 50), goal=(95, 50), obstacles=[wall], robot_radius=1.0
    )
    sim = gapath_rs.simulate(sc, speed=5, dt=0.1, horizon=10)
    assert sim.collided and sim.status == "collision"
    # The wall's left face reaches the robot's disc near x = 11 at t = (60 - 11) / 30, give or take a step.
    assert 1.2 < sim.collision_time < 1.8
    assert sim.min_clearance < 0


def test_collision_between_sampled_instants_is_caught():
    # A thin fast bar crosses the robot's line between two steps: sampling at steps would miss it.
    bar = gapath_rs.Rect((40, -155), (41, -145), velocity=(0, 1000))
    sc = gapath_rs.Scenario(
        bounds=(0, -300, 100, 300),
        start=(1, 0.0),
        goal=(99, 0.0),
        obstacles=[bar],
        robot_radius=0.5,
    )
    sim = gapath_rs.simulate(sc, speed=260, dt=0.1, horizon=2, lookahead=0.01, timed=False)
    # The robot (x = 1 + 260 t) passes the bar's column during t in [0.150, 0.158]; the bar covers the
    # robot's line during t in [0.1445, 0.1555]. At the sampled instants 0.1 and 0.2 they are far apart.
    assert sim.collided and 0.1 <= sim.collision_time <= 0.2
    t = sim.trajectory
    for k in (1, 2):
        x, y = t[k, 1], t[k, 2]
        by = -155 + 1000 * t[k, 0]
        assert not (39.5 <= x <= 41.5 and by - 0.5 <= y <= by + 10.5)


def test_door_that_closes_with_no_way_round_traps_the_robot():
    walls = [
        gapath_rs.Rect((48, 0), (52, 42)),
        gapath_rs.Rect((48, 58), (52, 100)),
        gapath_rs.Rect((48, 42), (52, 58), appears_at=1.0),
    ]
    sc = gapath_rs.Scenario(
        bounds=(0, 0, 100, 100), start=(10, 50), goal=(90, 50), obstacles=walls, robot_radius=1.0
    )
    sim = gapath_rs.simulate(sc, speed=10, dt=0.1, horizon=8, lookahead=1.0, **SMALL)
    assert not sim.collided and not sim.reached_goal
    assert sim.status == "trapped"
    assert not sim.replans[-1]["feasible"]
    assert sim.trajectory[-1, 1] < 48 - 1.0


def test_simulation_core_and_reference_agree():
    # Replanning in space on each snapshot: the paper's planner on static obstacles, so the twin
    # plans the same (the run is judged by the core's swept tests either way); in time, it has none.
    sc = gapath_rs.load_scenario(EXAMPLES / "crossing.json")
    a = gapath_rs.simulate(sc, speed=10, dt=0.2, horizon=6, timed=False, **SMALL)
    b = reference.simulate(sc, speed=10, dt=0.2, horizon=6, timed=False, **SMALL)
    assert np.array_equal(a.trajectory, b.trajectory)
    assert [(r["time"], r["reason"], r["feasible"], r["length"]) for r in a.replans] == [
        (r["time"], r["reason"], r["feasible"], r["length"]) for r in b.replans
    ]
    assert a.status == b.status and a.min_clearance == b.min_clearance
    with pytest.raises(ValueError, match="reference backend has no moving obstacles"):
        reference.simulate(sc, speed=10, dt=0.2, horizon=6, **SMALL)


@pytest.mark.parametrize(
    "field, match",
    [
        ({"velocity": [float("nan"), 0]}, r"obstacles\[0\].velocity\[0\]: must be finite"),
        ({"velocity": [1]}, r"obstacles\[0\].velocity: expected 2 coordinates"),
        (
            {"appears_at": 5, "disappears_at": 2},
            r"obstacles\[0\].disappears_at: 2.0 must be after appears_at 5.0",
        ),
        ({"appears_at": "soon"}, r"obstacles\[0\].appears_at: expected a number"),
    ],
)
def test_bad_motion_fields(tmp_path, field, match):
    d = {
        "bounds": [0, 0, 10, 10],
        "start": [1, 1],
        "goal": [9, 9],
        "obstacles": [{"type": "rect", "min": [4, 4], "max": [6, 6], **field}],
    }
    p = tmp_path / "s.json"
    p.write_text(json.dumps(d).replace("NaN", "NaN"))
    with pytest.raises(ValueError, match=match):
        gapath_rs.load_scenario(p)


def test_motion_fields_roundtrip_and_snapshots(tmp_path):
    sc = gapath_rs.load_scenario(EXAMPLES / "door.json")
    p = tmp_path / "d.json"
    sc.save(p)
    again = gapath_rs.load_scenario(p)
    assert again.obstacles == sc.obstacles and again.obstacles[2].appears_at == 4.0
    assert len(sc.at_time(0).obstacles) == 2 and len(sc.at_time(4.0).obstacles) == 3
    cross = gapath_rs.load_scenario(EXAMPLES / "crossing.json")
    assert cross.at_time(2.0).obstacles[1].min == (46.0, 23.0)
    static = gapath_rs.load_scenario(EXAMPLES / "paper_n5.json")
    assert not static.dynamic


def test_simulate_cli(tmp_path):
    import subprocess
    import sys

    gif = tmp_path / "a.gif"
    out = tmp_path / "s.json"
    p = subprocess.run(
        [
            sys.executable,
            "-m",
            "gapath_rs",
            "simulate",
            str(EXAMPLES / "door.json"),
            "--animate",
            str(gif),
            "--json",
            str(out),
            "--horizon",
            "20",
            "--dt",
            "0.5",
        ],
        capture_output=True,
        text=True,
    )
    assert p.returncode == 0, p.stderr
    assert "reached" in p.stdout
    assert gif.read_bytes()[:6] in (b"GIF89a", b"GIF87a")
    d = json.loads(out.read_text())
    assert d["status"] == "reached" and not d["collided"] and len(d["trajectory"]) > 10
    p = subprocess.run(
        [sys.executable, "-m", "gapath_rs", "simulate", str(EXAMPLES / "door.json"), "--dt", "-1"],
        capture_output=True,
        text=True,
    )
    assert p.returncode == 2 and "dt: must be a positive number" in p.stderr
