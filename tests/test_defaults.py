"""Defaults a robot user can trust (issue: a manual, defaults and messages): a band of clearance on
maps with a robot, warnings when a path grazes, moving obstacles planned in time unless told
otherwise (and said so when not), one unit and one name per quantity, exit codes."""

import json

import gapath_rs
import numpy as np
import pytest
import shapely
from gapath_rs import maps
from scenes import EXAMPLES, run_cli

DEPOT = EXAMPLES / "depot.yaml"
ENDS = ((3.3, 0.7), (29.65, 14.5))


def shapely_clearance(grid, path, radius):
    """The disc's distance to the union of the blocked cells along the path (independent judge)."""
    cells = [shapely.box(*o.min, *o.max) for o in grid.obstacles]
    return shapely.LineString(path).distance(shapely.union_all(cells)) - radius


def test_a_robot_on_a_map_keeps_a_band_by_default():
    depot = maps.load_ros_map(DEPOT)
    sc = depot.scenario(*ENDS, robot_radius=0.2)
    assert sc.map_clearance == pytest.approx(maps.INFLATION_PER_RADIUS * 0.2)
    band = gapath_rs.plan(sc, "ours", 0)
    bare = gapath_rs.plan(sc, "ours", 0, preferred_clearance=0.0)
    assert band.config.preferred_clearance == pytest.approx(0.2)
    assert bare.config.preferred_clearance == 0.0
    assert band.feasible and bare.feasible
    kept, grazed = (shapely_clearance(depot, r.path, 0.2) for r in (band, bare))
    assert grazed < 0.01 < 0.1 < kept, (grazed, kept)  # the default moves the path off the walls
    # A Config passed whole is the caller's choice; so is a mapping naming it.
    assert gapath_rs.plan(sc, "ours", 0, config=gapath_rs.Config()).config.preferred_clearance == 0
    assert gapath_rs.Workspace(depot, robot_radius=0.2).config.preferred_clearance == 0.2
    # A point robot, or a scenario not from a map, has no default band.
    assert depot.scenario(*ENDS).map_clearance == 0.0
    assert gapath_rs.load_scenario(EXAMPLES / "paper_n5.json").map_clearance == 0.0


def test_plan_many_plans_each_map_scenario_with_its_own_band():
    depot = maps.load_ros_map(DEPOT)
    scs = [depot.scenario(*ENDS, robot_radius=r) for r in (0.2, 0.0, 0.1)]
    seen = []
    many = gapath_rs.plan_many(scs, "ours", 0, progress=lambda d, n: seen.append((d, n)))
    assert [r.config.preferred_clearance for r in many] == pytest.approx([0.2, 0.0, 0.1])
    for sc, r in zip(scs, many):
        assert np.array_equal(r.path, gapath_rs.plan(sc, "ours", 0).path)
    assert seen[-1] == (3, 3) and [d for d, _ in seen] == sorted(d for d, _ in seen)


def test_the_cli_warns_when_a_path_grazes(tmp_path):
    args = ["plan", "--map", str(DEPOT), "--start", "3.3", "0.7", "--goal", "29.65", "14.5"]
    args += ["--robot-radius", "0.2", "--method", "ours"]
    graze = run_cli(*args, "--preferred-clearance", "0")
    assert graze.returncode == 0, graze.stderr
    assert "warning      the clearance is below 10% of the robot's radius" in graze.stdout
    kept = run_cli(*args)
    assert kept.returncode == 0 and "warning" not in kept.stdout
    assert "preferred clearance 0.2 m" in kept.stdout


def test_moving_obstacles_are_planned_in_time_unless_told_and_said_so():
    crossing = gapath_rs.load_scenario(EXAMPLES / "crossing.json")
    timed = gapath_rs.plan(crossing, "ours", 0, max_speed=10.0)
    assert timed.schedule is not None and timed.movers_left_out == 0
    static = gapath_rs.plan(crossing, "ours", 0, timed=False)
    assert static.schedule is None and static.movers_left_out == 1
    assert json.loads(static.to_json())["movers_left_out"] == 1
    assert gapath_rs.plan_many([crossing], timed=False)[0].movers_left_out == 1
    assert gapath_rs.plan_many([crossing], max_speed=10.0)[0].schedule is not None
    assert gapath_rs.Planner(crossing, timed=False).plan().movers_left_out == 1
    assert gapath_rs.Planner(crossing, max_speed=10.0).plan().schedule is not None
    ws = gapath_rs.Workspace(crossing, max_speed=10.0)
    assert ws.plan(crossing.start, crossing.goal, "ours").schedule is not None
    assert ws.plan(crossing.start, crossing.goal, "ours", timed=False).movers_left_out == 1
    assert gapath_rs.simulate(crossing, speed=10, dt=0.1).timed
    assert not gapath_rs.simulate(crossing, speed=10, dt=0.1, timed=False).timed
    plain = gapath_rs.load_scenario(EXAMPLES / "paper_n5.json")
    assert gapath_rs.plan(plain).movers_left_out == 0 and gapath_rs.plan(plain).schedule is None


def test_simulate_exit_status_says_whether_the_goal_was_reached(tmp_path):
    door = json.loads((EXAMPLES / "door.json").read_text())
    ok = run_cli("simulate", str(EXAMPLES / "crossing.json"))
    assert ok.returncode == 0, ok.stderr
    # A wall sweeping over the robot faster than it can drive: never reached.
    wall = {
        "name": "sweep",
        "bounds": [0, 0, 100, 100],
        "start": [50, 10],
        "goal": [50, 90],
        "obstacles": [{"type": "rect", "min": [0, 95], "max": [100, 99], "velocity": [0, -30]}],
    }
    (tmp_path / "wall.json").write_text(json.dumps(wall))
    lost = run_cli("simulate", str(tmp_path / "wall.json"), "--speed", "5", "--horizon", "5")
    assert lost.returncode == 1, (lost.stdout, lost.stderr)
    assert door["obstacles"]  # the sample the guide uses is still there


def test_one_name_and_one_unit_per_quantity(tmp_path):
    sc = gapath_rs.load_scenario(EXAMPLES / "cluttered_n10.json")
    with pytest.raises(ValueError, match="'turning' \\(total turning / pi\\)"):
        gapath_rs.pareto(sc, objectives=("length", "smoothness"))
    assert gapath_rs.pareto(sc, objectives=("turning",), max_generations=3).objectives == (
        "turning",
    )
    with pytest.raises(ValueError, match="start_heading"):
        gapath_rs.plan(sc, min_turn_radius=20.0, start_heading=90.0)  # degrees given as radians
    helps = run_cli("plan", "--help").stdout
    assert "--start-heading-deg" in helps and "--goal-heading-deg" in helps
    # One edge count: the API's and the CLI's.
    ws = gapath_rs.Workspace(maps.load_movingai_map(EXAMPLES / "arena.map"))
    edges = ws.prepare_roadmap()
    out = run_cli("plan", "--scen", str(EXAMPLES / "arena.map.scen"), "--all-queries")
    assert out.returncode == 0 and f"{edges} edges, every corner's found up front" in out.stdout


def test_plot_history_is_asked_for(tmp_path):
    from PIL import Image

    f = str(EXAMPLES / "paper_n5.json")
    assert run_cli("plan", f, "--plot", str(tmp_path / "a.png")).returncode == 0
    assert run_cli("plan", f, "--plot", str(tmp_path / "b.png"), "--plot-history").returncode == 0
    with Image.open(tmp_path / "a.png") as a, Image.open(tmp_path / "b.png") as b:
        assert b.size[0] > a.size[0] * 1.3  # the cost panel beside the map only when asked
    bad = run_cli("plan", f, "--plot-history")
    assert bad.returncode == 2 and "--plot" in bad.stderr


def test_all_queries_report_their_clearance_and_exit_1_when_one_fails(tmp_path):
    # A 7 x 5 map with a walled-in cell at (5, 2): the second query cannot be reached.
    rows = [".......", ".@..@@@", ".@..@.@", "....@@@", "......."]
    (tmp_path / "m.map").write_text(
        "type octile\nheight 5\nwidth 7\nmap\n" + "\n".join(rows) + "\n"
    )
    scen = ["version 1"]
    for sx, sy, gx, gy in ((0.5, 0.5, 3.5, 4.5), (0.5, 0.5, 5.5, 2.5)):
        scen.append(f"0\tm.map\t7\t5\t{sx}\t{sy}\t{gx}\t{gy}\t5.0")
    (tmp_path / "m.map.scen").write_text("\n".join(scen) + "\n")
    out = run_cli(
        "plan", "--scen", str(tmp_path / "m.map.scen"), "--all-queries", "--method", "ours"
    )
    assert out.returncode == 1, (out.stdout, out.stderr)
    assert "feasible     1 of 2" in out.stdout and "clearance    smallest" in out.stdout
    # A disc robot along the walls, no band: the report warns.
    (tmp_path / "one.map.scen").write_text("\n".join(scen[:2]) + "\n")  # its map: m.map
    args = ["plan", "--scen", str(tmp_path / "one.map.scen"), "--all-queries", "--method", "ours"]
    graze = run_cli(*args, "--robot-radius", "0.25", "--preferred-clearance", "0")
    assert graze.returncode == 0, graze.stderr
    assert "1 of 1 paths keep less than 10% of the robot's radius" in graze.stdout
