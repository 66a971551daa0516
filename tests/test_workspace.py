"""gapath_rs.Workspace: prepared once, queried many times, the same runs as unprepared plans."""

import gapath_rs
import gapath_rs.reference
import numpy as np
import pytest
from gapath_rs import maps
from gapath_rs.backends import CORE, REFERENCE
from scenes import ROOT, SHARED, run_cli

MOVINGAI = SHARED / "maps" / "movingai"


def test_queries_plan_like_fresh_scenarios_and_build_nothing(paper_example):
    ws = gapath_rs.Workspace(paper_example)
    env = ws.environment
    ends = [((50, 450), (450, 50)), ((60, 60), (440, 440)), ((450, 450), (50, 50))]
    for start, goal in ends:
        fresh = paper_example.replace(start=start, goal=goal)
        for method in ("proposed", "ours"):
            a, b = ws.plan(start, goal, method, 2), gapath_rs.plan(fresh, method, 2)
            assert np.array_equal(a.path, b.path) and a.cost == b.cost
        assert np.array_equal(ws.roadmap_path(start, goal), gapath_rs.roadmap_path(fresh))
        assert CORE.environment(ws.query(start, goal), ws.config) is env  # shared, not rebuilt
    many = ws.plan_many(ends, "ours", seeds=[1, 2, 3])
    assert [r.seed for r in many] == [1, 2, 3] and all(r.feasible for r in many)


def test_a_roadmap_prepared_in_full_answers_as_one_filled_by_queries():
    path = MOVINGAI / "maze512-32-0.map"
    if not path.is_file():
        pytest.skip(f"shared map not found: {path}")
    grid = maps.load_movingai_map(path)
    queries = maps.read_scen(MOVINGAI / "maze512-32-0.map.scen")[::40]
    lazy, full = gapath_rs.Workspace(grid), gapath_rs.Workspace(grid)
    edges = full.prepare_roadmap()
    # Each pair of corners once: the core finds each edge from both of its corners.
    assert edges > 0 and CORE.prepare_roadmap(full.environment, None) == 2 * edges
    assert full.prepare_roadmap() == edges  # nothing left to find, the same count
    for q in queries:
        s, g = tuple(q["start"]), tuple(q["goal"])
        assert np.array_equal(lazy.roadmap_path(s, g), full.roadmap_path(s, g))
        a, b = lazy.plan(s, g, "ours", 1), full.plan(s, g, "ours", 1)
        assert np.array_equal(a.path, b.path) and a.cost == b.cost
    # Out of time: TimeoutError, and what was found stays (a later call completes it).
    again = gapath_rs.Workspace(grid)
    with pytest.raises(TimeoutError, match="prepare_roadmap"):
        again.prepare_roadmap(time_limit_s=1e-9)
    assert again.prepare_roadmap() == edges
    with pytest.raises(ValueError, match="time_limit_s"):
        again.prepare_roadmap(time_limit_s=0)
    assert gapath_rs.Workspace(grid, backend=REFERENCE).prepare_roadmap() is None


def test_the_reference_has_the_same_workspace(paper_example):
    a = gapath_rs.Workspace(paper_example).plan((60, 60), (440, 440), "proposed", 4)
    b = gapath_rs.Workspace(paper_example, backend=REFERENCE).plan(
        (60, 60), (440, 440), "proposed", 4
    )
    assert np.array_equal(a.path, b.path) and a.best_history.tolist() == b.best_history.tolist()


def test_a_margin_prepares_its_own_environment_once(paper_example):
    ws = gapath_rs.Workspace(paper_example)
    r = ws.plan((60, 60), (440, 440), "ours", safety_margin=5.0)
    assert r.feasible and r.clearance >= 5.0 - 1e-9
    q = ws.query((60, 60), (440, 440))
    cfg = gapath_rs.Config(safety_margin=5.0)
    assert CORE.environment(q, cfg) is CORE.environment(ws.query((1, 2), (3, 4)), cfg)
    assert CORE.environment(q, cfg) is not ws.environment


def test_a_map_workspace_and_bad_ends(paper_example):
    grid = maps.load_movingai_map(MOVINGAI / "arena.map")
    ws = gapath_rs.Workspace(grid)
    queries = maps.read_scen(MOVINGAI / "arena.map.scen")[:5]
    for q in queries:
        assert ws.plan(q["start"], q["goal"], "ours").feasible
    with pytest.raises(ValueError, match="start: .* outside the bounds"):
        ws.plan((-5, -5), queries[0]["goal"])
    with pytest.raises(TypeError, match="source: expected a gapath_rs.Scenario"):
        gapath_rs.Workspace({"bounds": [0, 0, 1, 1]})


def test_replanning_a_moved_start_reuses_the_environment(paper_example):
    pl = gapath_rs.Planner(paper_example, seed=1)
    pl.plan()
    env = CORE.environment(pl.scenario, pl.config)
    pl.replan(start=(60.0, 440.0))
    assert CORE.environment(pl.scenario, pl.config) is env


def test_cli_plans_every_query_of_a_scen_file(tmp_path):
    scen = str(MOVINGAI / "arena.map.scen")
    out = run_cli(
        "plan",
        "--scen",
        scen,
        "--all-queries",
        "--method",
        "ours",
        "--json",
        str(tmp_path / "all.json"),
        cwd=ROOT,
    )
    assert out.returncode == 0, out.stderr
    assert "feasible     160 of 160" in out.stdout
    assert "roadmap      723 edges, every corner's found up front" in out.stdout
    import json

    assert len(json.loads((tmp_path / "all.json").read_text())) == 160
