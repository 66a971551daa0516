"""The public API: results, config, scenario I/O, reproducibility, GIL release, the type stub."""

import json
import subprocess
import sys
import threading
import time

import gapath_rs
import gapath_rs.reference as reference
import numpy as np
import pytest
from scenes import EXAMPLES, ROOT


def test_result_fields(paper_example):
    r = gapath_rs.plan(paper_example, method="proposed", seed=1)
    assert isinstance(r, gapath_rs.PlanResult)
    assert r.path.dtype == np.float64 and r.path.ndim == 2 and r.path.shape[1] == 2
    assert tuple(r.path[0]) == paper_example.start and tuple(r.path[-1]) == paper_example.goal
    assert r.feasible and r.infeasible_segments == 0
    assert r.length >= paper_example.shortest_length * (1 - 1e-9)
    assert r.length == pytest.approx(float(np.sum(np.hypot(*np.diff(r.path, axis=0).T))))
    assert r.smoothness >= 0.0 and r.clearance >= -1e-6
    assert r.method == "proposed" and r.seed == 1
    assert r.status in ("converged", "max_generations", "time_limit")
    assert len(r.best_history) == len(r.mean_history) == r.generations + 1
    assert np.all(r.best_history <= r.mean_history + 1e-12)
    assert np.all(np.diff(r.best_history) <= 1e-15)  # elitism: the best never gets worse
    assert r.elapsed_s > 0
    assert r.best_length_history[-1] == pytest.approx(r.length)
    assert np.all(np.diff(r.time_history) >= 0) and r.time_history[-1] <= r.elapsed_s
    assert r.time_to_within(r.length) <= r.elapsed_s
    assert r.time_to_within(0.5 * paper_example.shortest_length) == float("inf")
    d = json.loads(r.to_json())
    assert d["length"] == r.length and len(d["path"]) == len(r.path)


def test_traditional_runs_fixed_length(paper_example):
    r = gapath_rs.plan(
        paper_example, method="traditional", seed=0, n_waypoints=7, max_generations=20
    )
    assert r.path.shape == (9, 2)
    assert r.generations == 20 or r.status == "converged"
    assert r.mutations > 0


def test_config_object_and_overrides(paper_example):
    cfg = gapath_rs.Config(population_size=10, max_generations=5)
    a = gapath_rs.plan(paper_example, config=cfg, seed=2)
    b = gapath_rs.plan(paper_example, seed=2, population_size=10, max_generations=5)
    c = gapath_rs.plan(paper_example, config={"population_size": 10}, max_generations=5, seed=2)
    assert np.array_equal(a.path, b.path) and np.array_equal(a.path, c.path)
    assert a.config == b.config == cfg
    with pytest.raises(TypeError, match="unknown config option 'populaton_size'"):
        gapath_rs.plan(paper_example, populaton_size=10)
    assert gapath_rs.Config().population_size == 40


def test_same_seed_same_result_and_seeds_differ(paper_example):
    a = gapath_rs.plan(paper_example, method="traditional", seed=11, max_generations=30)
    b = gapath_rs.plan(paper_example, method="traditional", seed=11, max_generations=30)
    c = gapath_rs.plan(paper_example, method="traditional", seed=12, max_generations=30)
    assert np.array_equal(a.path, b.path) and np.array_equal(a.best_history, b.best_history)
    assert not np.array_equal(a.path, c.path)


RUN_SNIPPET = """
import json, sys, gapath_rs
sc = gapath_rs.load_scenario(sys.argv[1])
out = []
for m in ("proposed", "traditional"):
    r = gapath_rs.plan(sc, method=m, seed=4, population_size=64, max_generations=60)
    out.append([r.path.tolist(), r.generations, r.mutations, r.best_history.tolist()])
print(json.dumps(out))
"""


def test_thread_count_does_not_change_results():
    sc = str(EXAMPLES / "cluttered_n10.json")
    runs = []
    for n in ("1", "2", "3"):
        env = dict(**__import__("os").environ, RAYON_NUM_THREADS=n)
        p = subprocess.run(
            [sys.executable, "-c", RUN_SNIPPET, sc],
            capture_output=True,
            text=True,
            env=env,
            check=True,
        )
        runs.append(json.loads(p.stdout))
    assert runs[0] == runs[1] == runs[2]


def test_inputs_are_not_modified():
    start = np.array([5.0, 5.0])
    goal = np.array([95.0, 95.0])
    pts = np.array([[40.0, 40.0], [60.0, 40.0], [50.0, 60.0]])
    sc = gapath_rs.Scenario(
        bounds=np.array([0.0, 0.0, 100.0, 100.0]),
        start=start,
        goal=goal,
        obstacles=[gapath_rs.Polygon(pts)],
    )
    before = (start.copy(), goal.copy(), pts.copy())
    r = gapath_rs.plan(sc, seed=0, max_generations=20)
    reference.plan(sc, seed=0, max_generations=5, population_size=6)
    r.path[:] = 0.0  # the result is the caller's own copy
    assert (
        np.array_equal(start, before[0])
        and np.array_equal(goal, before[1])
        and np.array_equal(pts, before[2])
    )
    assert sc.start == (5.0, 5.0)


def test_gil_is_released_while_planning():
    sc = gapath_rs.load_scenario(EXAMPLES / "cluttered_n10.json")
    done = threading.Event()
    ticks = 0

    def work():
        gapath_rs.plan(
            sc,
            method="traditional",
            seed=0,
            population_size=200,
            max_generations=400,
            stop_tolerance=0.0,
        )
        done.set()

    t = threading.Thread(target=work)
    t0 = time.perf_counter()
    t.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    t.join()
    elapsed = time.perf_counter() - t0
    # With the GIL held for the whole plan, this loop could not run until it ended.
    assert elapsed > 0.05
    assert ticks > 10


def test_scenario_roundtrip(tmp_path, paper_example):
    p = tmp_path / "s.json"
    paper_example.save(p)
    again = gapath_rs.load_scenario(p)
    assert again.obstacles == paper_example.obstacles
    assert again.bounds == paper_example.bounds and again.start == paper_example.start
    assert again.shortest_length == paper_example.shortest_length
    built = gapath_rs.Scenario(
        bounds=(0, 0, 10, 10),
        start=(1, 1),
        goal=(9, 9),
        obstacles=[
            gapath_rs.Rect((3, 3), (4, 4)),
            gapath_rs.Circle((6, 6), 1),
            gapath_rs.Polygon([(1, 6), (2, 6), (1, 8)]),
        ],
        robot_radius=0.1,
    )
    built.save(p)
    assert gapath_rs.load_scenario(p).obstacles == built.obstacles


def test_goal_unreachable_reports_status():
    ring = [
        gapath_rs.Rect((40, 40), (60, 45)),
        gapath_rs.Rect((40, 55), (60, 60)),
        gapath_rs.Rect((40, 40), (45, 60)),
        gapath_rs.Rect((55, 40), (60, 60)),
    ]
    sc = gapath_rs.Scenario(bounds=(0, 0, 100, 100), start=(5, 5), goal=(50, 50), obstacles=ring)
    t0 = time.perf_counter()
    r = gapath_rs.plan(sc, seed=0, max_generations=50)
    assert time.perf_counter() - t0 < 30
    assert not r.feasible and r.status == "no_feasible_path"
    # Stopped by its limit, the run says so (it did not prove anything), with feasible False.
    r2 = gapath_rs.plan(sc, seed=0, max_generations=10**6, time_limit_s=0.2)
    assert not r2.feasible and r2.status == "time_limit"
    assert r2.elapsed_s < 5
    # Ours: the roadmap is complete for a point robot among polygons, so its failure proves the goal
    # unreachable and the run ends at generation 0 (the reference agrees, run for run).
    r3 = gapath_rs.plan(sc, method="ours", seed=0, max_generations=50)
    assert not r3.feasible and r3.status == "no_feasible_path" and r3.generations == 0
    ref = gapath_rs.reference.plan(sc, method="ours", seed=0, max_generations=50)
    assert ref.generations == 0 and (ref.path == r3.path).all() and ref.cost == r3.cost
    assert gapath_rs.roadmap_path(sc) is None
    # With a robot radius (rounded corners) or a circle (a 16-gon) the roadmap closes slightly more
    # than the exact predicate, so it proves nothing: the GA runs.
    for changed in (
        sc.replace(robot_radius=0.5),
        sc.replace(obstacles=ring + [gapath_rs.Circle((90, 90), 3)]),
    ):
        r4 = gapath_rs.plan(changed, method="ours", seed=0, max_generations=5)
        assert not r4.feasible and r4.generations == 5


def test_a_result_field_is_declared_once(paper_example):
    """The core's run hands on exactly the fields ``PlanResult`` reads from a run (one list in
    ``outcome::RunResult::fields``; no getter or stub line per field), as does the reference's run."""
    import dataclasses

    from gapath_rs.backends import CORE, REFERENCE
    from gapath_rs.result import PlanResult

    wanted = {f.name for f in dataclasses.fields(PlanResult) if "source" not in f.metadata}
    cfg = gapath_rs.Config(population_size=4, max_generations=2)
    sc = paper_example
    core = CORE.run(CORE.environment(sc), sc.start, sc.goal, "proposed", 0, cfg)
    assert set(dir(core)) - {"population", "record"} == wanted
    assert set(core.record()) == wanted  # all at once, as PlanResult.from_run reads them
    with pytest.raises(AttributeError, match="no attribute 'nonsense'"):
        core.nonsense  # noqa: B018
    ref = REFERENCE.run(REFERENCE.environment(sc), sc.start, sc.goal, "proposed", 0, cfg)
    assert {f.name for f in dataclasses.fields(ref)} - {"population"} == wanted


def test_stub_matches_compiled_module():
    p = subprocess.run(
        # Checks the stub package, gapath_rs._core and its submodule testing.
        [
            sys.executable,
            "-m",
            "mypy.stubtest",
            "gapath_rs._core",
            "--allowlist",
            str(ROOT / "tests" / "stubtest_allowlist.txt"),
        ],  # fmt: skip
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert p.returncode == 0, p.stdout + p.stderr


def test_plan_many_matches_plan_in_input_order():
    from scenes import scenario_files

    scs = [gapath_rs.load_scenario(f) for f in scenario_files("paper")[:6]]
    seeds = [5, 1, 4, 1, 5, 9]
    many = gapath_rs.plan_many(scs, method="proposed", seeds=seeds, population_size=24)
    assert len(many) == len(scs)
    for sc, s, r in zip(scs, seeds, many):
        one = gapath_rs.plan(sc, method="proposed", seed=s, population_size=24)
        assert np.array_equal(one.path, r.path) and one.generations == r.generations and r.seed == s
    same = gapath_rs.plan_many(scs[:2], method="traditional", seeds=3, max_generations=5)
    assert [r.seed for r in same] == [3, 3] and all(r.method == "traditional" for r in same)
    with pytest.raises(ValueError, match="seeds: expected one per scenario"):
        gapath_rs.plan_many(scs, seeds=[1, 2])
    bad = gapath_rs.Scenario(
        bounds=(0, 0, 10, 10), start=(1, 1), goal=(5, 5), obstacles=[gapath_rs.Rect((4, 4), (6, 6))]
    )
    with pytest.raises(ValueError, match=r"scenarios\[1\]: goal: .* inside obstacle 0"):
        gapath_rs.plan_many([scs[0], bad])
    assert gapath_rs.plan_many([]) == []
    refs = reference.plan_many(scs[:2], seeds=[5, 1], population_size=24)
    assert all(np.array_equal(a.path, b.path) for a, b in zip(refs, many[:2]))


def test_roadmap_path_api(paper_example):
    p = gapath_rs.roadmap_path(paper_example)
    q = gapath_rs.reference.roadmap_path(paper_example)
    assert np.array_equal(p, q)
    assert tuple(p[0]) == paper_example.start and tuple(p[-1]) == paper_example.goal
    length = float(np.sum(np.hypot(*np.diff(p, axis=0).T)))
    assert length == pytest.approx(paper_example.shortest_length, rel=1e-4)
    assert paper_example.reference_environment().count_infeasible([tuple(x) for x in p]) == 0
    o = paper_example.obstacles[0]
    inside = paper_example.replace(goal=((o.min[0] + o.max[0]) / 2, (o.min[1] + o.max[1]) / 2))
    with pytest.raises(ValueError, match="goal"):
        gapath_rs.roadmap_path(inside)
    with pytest.raises(TypeError, match="scenario"):
        gapath_rs.roadmap_path("examples/paper_n5.json")


def test_a_scenario_prints_on_one_short_line():
    from scenes import EXAMPLES

    grid = gapath_rs.maps.load_movingai_map(EXAMPLES / "arena.map")
    text = repr(grid.scenario((1.5, 1.5), (40.5, 40.5)))
    assert len(text) < 300 and "45 Rect" in text, text
    crossing = repr(gapath_rs.load_scenario(EXAMPLES / "crossing.json"))
    assert "(1 moving)" in crossing and "robot_radius=1" in crossing, crossing


def test_plan_many_reports_progress_and_gives_the_same_runs():
    from scenes import EXAMPLES

    sc = gapath_rs.load_scenario(EXAMPLES / "paper_n5.json")
    scenarios = [sc] * 20
    seen = []
    with_progress = gapath_rs.plan_many(
        scenarios, "ours", seeds=list(range(20)), progress=lambda d, t: seen.append((d, t))
    )
    plain = gapath_rs.plan_many(scenarios, "ours", seeds=list(range(20)))
    assert [r.path.tolist() for r in with_progress] == [r.path.tolist() for r in plain]
    assert seen[-1] == (20, 20) and all(a[0] < b[0] for a, b in zip(seen, seen[1:]))
    with pytest.raises(TypeError, match="progress: expected True, False or a callable"):
        gapath_rs.plan_many(scenarios, progress="yes")


def test_submodules_load_on_first_use_and_not_before():
    """``import gapath_rs`` pulls in none of the heavy optional modules; each submodule is reachable
    as an attribute (PEP 562), as in numpy and scipy."""
    import subprocess
    import sys

    code = (
        "import sys, gapath_rs\n"
        "heavy = ('matplotlib', 'yaml', 'dask', 'gapath_rs.maps', 'gapath_rs.reference')\n"
        "assert not [m for m in heavy if m in sys.modules], [m for m in heavy if m in sys.modules]\n"
        "for name in ('maps', 'plot', 'reference', 'distributed', 'experiment'):\n"
        "    assert getattr(gapath_rs, name).__name__ == 'gapath_rs.' + name\n"
        "assert 'maps' in dir(gapath_rs)\n"
    )
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
