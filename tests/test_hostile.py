"""Hostile input and long runs: clear errors, bounded resources, interruptible runs."""

import json
import math
import os
import subprocess
import sys
import textwrap

import gapath_rs
import gapath_rs.reference
import numpy as np
import pytest
from gapath_rs.backends import CORE, REFERENCE
from hypothesis import assume, given
from hypothesis import strategies as st
from scenes import EXAMPLES, ROOT, free_scenario, run_cli, scenarios

BASE = {"bounds": [0, 0, 10, 10], "start": [1, 1], "goal": [9, 9], "obstacles": []}


@pytest.mark.parametrize(
    "change, match",
    [
        ({"start": {"x": 1, "y": 1}}, r"start: expected \[x, y\], got dict"),
        ({"bounds": [0, 0, 10**400, 10]}, r"bounds\[2\]: too large for a float"),
        ({"obstacle": []}, r"unknown field\(s\) 'obstacle'; a scenario has name, bounds"),
        ({"name": [1]}, "name: expected a string, got list"),
        ({"reference": {"shortest_length": "x"}}, "reference.shortest_length: expected a number"),
        ({"reference": {"shortest_length": -1}}, "reference.shortest_length: must be >= 0"),
        (
            {"bounds": list(range(10**5))},
            r"bounds: expected \[xmin, ymin, xmax, ymax\], got \[0, 1",
        ),
    ],
)
def test_scenario_mistakes_are_named(change, match):
    with pytest.raises(ValueError, match=match) as e:
        gapath_rs.Scenario.from_dict({**BASE, **change})
    assert len(str(e.value)) < 300  # a huge value is never expanded into the message


def test_a_deeply_nested_file_is_a_value_error(tmp_path):
    p = tmp_path / "deep.json"
    p.write_text("[" * 100000 + "]" * 100000)
    with pytest.raises(ValueError, match="nested too deeply"):
        gapath_rs.load_scenario(p)


@pytest.mark.parametrize(
    "options",
    [dict(population_size=10**9), dict(method="traditional", n_waypoints=10**9)],
)
def test_runs_that_would_exhaust_memory_are_refused(paper_example, options):
    method = options.pop("method", "proposed")
    for planner in (gapath_rs.plan, gapath_rs.reference.plan):
        with pytest.raises(
            ValueError, match="max_memory_bytes: a run with population_size .* needs about"
        ):
            planner(paper_example, method=method, **options)
    # Raising the cap is the way out; the estimate is documented, so it is testable.
    cfg = gapath_rs.Config(population_size=1000, max_memory_bytes=10**9)
    assert cfg.memory_estimate() == 48 * 1000 * (10 + 34) + 32 * 301


def test_the_core_refuses_them_on_its_own(paper_example):
    from types import SimpleNamespace

    big = SimpleNamespace(**{**gapath_rs.Config().to_dict(), "population_size": 10**9})
    env = CORE.environment(paper_example)
    with pytest.raises(ValueError, match="max_memory_bytes"):
        CORE.core.plan(env, paper_example.start, paper_example.goal, "proposed", 0, big)


def test_simulations_that_would_never_end_are_refused():
    sc = gapath_rs.load_scenario(EXAMPLES / "crossing.json")
    with pytest.raises(ValueError, match="horizon: .* steps, above the 1000000"):
        gapath_rs.simulate(sc, dt=1e-6, horizon=1e6)
    with pytest.raises(TypeError, match="scenario: expected a gapath_rs.Scenario"):
        gapath_rs.simulate(None)


def test_a_wall_limit_stops_a_simulation_with_what_it_had(paper_example):
    sc = gapath_rs.load_scenario(EXAMPLES / "crossing.json")
    for timed in (False, True):
        sim = gapath_rs.simulate(sc, dt=0.001, horizon=60, timed=timed, wall_limit_s=0.01)
        # A slower machine only stops it earlier: the status and a partial run, whatever the speed.
        assert sim.status == "time_limit" and not sim.reached_goal
        assert sim.final_time < 60 and len(sim.trajectory) == round(sim.final_time / 0.001) + 1
        assert len(sim.replans) >= 1 and not sim.collided
    for bad in (0, -1.0, math.nan, "1", True):
        with pytest.raises(ValueError, match="wall_limit_s"):
            gapath_rs.simulate(sc, wall_limit_s=bad)


def test_a_time_limit_ends_the_run_inside_a_generation(paper_example):
    # The traditional GA never converges: only the limit can stop it, and it reports so.
    # Feasible or not, a run the limit stopped says time_limit (not "no feasible path", which
    # would read as an unreachable goal), on both backends.
    for backend in (CORE, REFERENCE):
        r = gapath_rs.plan(
            paper_example,
            "traditional",
            0,
            backend=backend,
            max_generations=10**6,
            time_limit_s=0.05,
        )
        assert r.status == "time_limit" and r.generations < 10**6
    # A limit too short to find any path: time_limit, with feasible False.
    r = gapath_rs.plan(paper_example, "proposed", 0, time_limit_s=1e-9)
    assert r.status == "time_limit" and not r.feasible


def test_a_time_limit_holds_while_the_environment_is_built():
    # The limit passes before the first build of a large environment ends: the straight path,
    # unchecked, status time_limit; nothing half-built is cached, so a later plan builds in full.
    import json
    import random

    rnd = random.Random(2)
    obs = []
    for _ in range(20000):
        x, y = rnd.uniform(0, 990), rnd.uniform(0, 990)
        obs.append(gapath_rs.Rect((x, y), (x + 1.0, y + 1.0)))
    sc = gapath_rs.Scenario((0, 0, 1000, 1000), (0.1, 0.1), (999.9, 999.9), obs)
    r = gapath_rs.plan(sc, method="ours", time_limit_s=1e-6)
    assert r.status == "time_limit" and not r.feasible and r.generations == 0
    assert r.path.tolist() == [[0.1, 0.1], [999.9, 999.9]] and r.infeasible_segments == 1
    assert math.isnan(r.cost) and json.loads(r.to_json())["cost"] is None
    from gapath_rs.backends import CORE

    assert CORE.cached(sc) == 0
    assert CORE.environment(sc).point_free(sc.start) and CORE.cached(sc) == 1


def test_ctrl_c_interrupts_a_plan_and_the_interpreter_stays_usable():
    code = textwrap.dedent(
        f"""
        import os, signal, threading, time, gapath_rs
        # Python's own Ctrl-C handler, even if the test runner's process ignores SIGINT (children
        # inherit an ignored signal; Dask's tests leave it so).
        signal.signal(signal.SIGINT, signal.default_int_handler)
        sc = gapath_rs.load_scenario({str(EXAMPLES / "paper_n5.json")!r})
        threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        t = time.perf_counter()
        try:
            gapath_rs.plan(sc, "traditional", 0, max_generations=10**6)
            print("finished")
        except KeyboardInterrupt:
            print("interrupted", time.perf_counter() - t)
        print(gapath_rs.plan(sc, "ours", 0).feasible)
        """
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120
    )
    lines = out.stdout.split()
    assert lines[0] == "interrupted", out.stdout + out.stderr
    assert lines[-1] == "True"


@pytest.mark.parametrize(
    "argv, match",
    [
        (["experiment", "--per-count", "0"], "--per-count: must be at least 1"),
        (["experiment", "--batch-size", "0"], "--batch-size: must be at least 1"),
        (["experiment", "--seeds", "x"], "--seeds: expected a positive integer"),
    ],
)
def test_cli_refuses_bad_counts_without_a_traceback(argv, match):
    out = run_cli(*argv, cwd=ROOT)
    assert out.returncode == 2 and match in out.stderr and "Traceback" not in out.stderr


def test_cli_reports_a_deep_file_without_a_traceback(tmp_path):
    p = tmp_path / "deep.json"
    p.write_text("[" * 5000 + "]" * 5000)
    out = run_cli("plan", str(p), cwd=ROOT)
    assert out.returncode == 2 and "nested too deeply" in out.stderr, out.stderr
    assert "Traceback" not in out.stderr


def test_panics_become_runtime_errors_naming_the_entry_point():
    from gapath_rs.backends import CORE

    with pytest.raises(
        RuntimeError,
        match=r"_core.testing.panic: internal error .*: a deliberate panic \(at rust/src/bindings/\S+:\d+\)",
    ):
        CORE.testing.panic()
    assert json.dumps(gapath_rs.Config().to_dict())  # still usable


def test_a_panic_prints_nothing_on_stderr():
    code = "import gapath_rs.backends as b\ntry:\n    b.CORE.testing.panic()\nexcept RuntimeError as e:\n    print(e)"
    env = dict(os.environ, RUST_BACKTRACE="0")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert "a deliberate panic" in out.stdout and out.stderr == "", out.stderr


def _meeting_brute(points):
    """The first pair of non-adjacent edges that meet, by shapely (exact on lattice points)."""
    from shapely.geometry import LineString

    n = len(points)
    edges = [LineString([points[i], points[(i + 1) % n]]) for i in range(n)]
    for i in range(n):
        for j in range(i + 2, n):
            if not (i == 0 and j == n - 1) and edges[i].intersects(edges[j]):
                return (i, j)
    return None


@given(st.lists(st.tuples(st.integers(0, 6), st.integers(0, 6)), min_size=3, max_size=10))
def test_the_polygon_sweep_finds_the_pair_every_pair_check_finds(points):
    """The core's polygon check (a sweep over the edges' x-extents) names the first pair of edges
    that meet, as shapely comparing every pair finds it."""
    from gapath_rs import _core

    assume(all(points[i] != points[(i + 1) % len(points)] for i in range(len(points))))
    want = _meeting_brute(points)
    got = _core.polygon_problem([tuple(map(float, p)) for p in points])
    if want is None:
        assert got is None or "self-intersecting" not in got, got
    else:
        assert got == f"self-intersecting (edges {want[0]} and {want[1]} meet)"


def test_maps_and_files_within_bounds(tmp_path):
    import os

    import numpy as np
    from gapath_rs import maps

    fifo = tmp_path / "map.pgm"
    os.mkfifo(fifo)
    for call in (lambda: maps.read_pgm(str(fifo)), lambda: gapath_rs.load_scenario("/dev/zero")):
        with pytest.raises(ValueError, match="not a regular file"):
            call()
    huge = tmp_path / "huge.map"
    huge.write_text("type octile\nheight 1000000\nwidth 1000000000000\nmap\n")
    with pytest.raises(ValueError, match="cells, above the 67108864 a map may have"):
        maps.load_movingai_map(huge)
    checker = (np.indices((1500, 1500)).sum(axis=0) % 2).astype(bool)
    with pytest.raises(
        ValueError, match="checker: the map merges into more than 500000 rectangles"
    ):
        maps.OccupancyMap(checker, (0, 0, 1500, 1500), 1.0, True, "checker")


def test_an_environment_too_large_for_the_memory_cap_is_refused(paper_example):
    fresh = paper_example.replace()  # no environment cached yet: the estimate is checked on build
    with pytest.raises(ValueError, match="max_memory_bytes: the environment of 5 obstacles needs"):
        gapath_rs.plan(
            fresh,
            max_memory_bytes=10000,
            population_size=2,
            n_waypoints=0,
            max_generations=0,
        )


def test_sweeps_survive_bad_records_stale_records_and_refused_scenarios(tmp_path):
    from gapath_rs.distributed import read_records, run_sweep
    from gapath_rs.experiment import builtin_scenarios

    cfg = {"max_generations": 5, "population_size": 8}
    scs = builtin_scenarios(per_count=1)[:2]
    out = tmp_path / "r.jsonl"
    first = run_sweep(scs, 1, cfg, methods=("proposed",), out=out)
    with open(out, "ab") as f:  # foreign and corrupt lines
        f.write(b'{"a": 1}\n[1]\n\xff\xfe not utf-8\n{"key": 5}\n')
    with pytest.warns(UserWarning, match=r"skipped 4 line\(s\) that are not version-2 records"):
        assert len(read_records(out)) == len(first)
    # A scenario changed under the same name is planned again, not served from the file.
    moved = [scs[0].replace(goal=(scs[0].goal[0] - 1.0, scs[0].goal[1]), name=scs[0].name), scs[1]]
    with pytest.warns(UserWarning):
        again = run_sweep(moved, 1, cfg, methods=("proposed",), out=out)
    assert again[0]["key"] != first[0]["key"] and again[1]["key"] == first[1]["key"]
    # A scenario the planner refuses is an error record; the others are planned.
    bad = scs[0].replace(
        start=scs[0].obstacles[0].center
        if hasattr(scs[0].obstacles[0], "center")
        else tuple((a + b) / 2 for a, b in zip(scs[0].obstacles[0].min, scs[0].obstacles[0].max)),
        name="refused",
    )
    recs = run_sweep([bad, scs[1]], 1, cfg, methods=("proposed",))
    assert recs[0]["status"] == "error" and "lies inside obstacle 0" in recs[0]["error"]
    assert recs[1]["status"] != "error" and recs[1]["feasible"]


@pytest.mark.parametrize("method", ["proposed", "traditional", "ours"])
@given(sc=scenarios(max_obstacles=5), picks=st.lists(st.integers(0, 4), min_size=1, max_size=6))
def test_repeated_obstacles_change_nothing(method, sc, picks):
    # Repeats appended at the end are skipped by the broad phase and have no corners: the run is
    # the run without them, on both backends.
    assume(free_scenario(sc))
    extra = tuple(sc.obstacles[i % len(sc.obstacles)] for i in picks)
    padded = sc.replace(obstacles=sc.obstacles + extra)
    cfg = dict(population_size=10, max_generations=8)
    a, b = gapath_rs.plan(sc, method, 3, **cfg), gapath_rs.plan(padded, method, 3, **cfg)
    assert np.array_equal(a.path, b.path) and a.best_history.tolist() == b.best_history.tolist()
    c = gapath_rs.reference.plan(padded, method, 3, **cfg)
    assert np.array_equal(b.path, c.path) and b.cost == c.cost


def test_twenty_thousand_copies_of_one_rectangle_plan_like_one():
    one = gapath_rs.Rect((40, 40), (60, 60))
    sc = gapath_rs.Scenario((0, 0, 100, 100), (5, 5), (95, 95), [one] * 20000)
    single = sc.replace(obstacles=(one,))
    assert np.array_equal(gapath_rs.roadmap_path(sc), gapath_rs.roadmap_path(single))
    assert np.array_equal(gapath_rs.plan(sc, "ours").path, gapath_rs.plan(single, "ours").path)


def test_mutually_overlapping_rectangles_build_in_bounded_memory():
    # 2 500 distinct rectangles, each overlapping nearly every other (the campaign's case took 59 s
    # and 5.8 GB): in a child capped at 1 GiB of address space, every method plans and answers.
    code = textwrap.dedent(
        """
        import random, resource
        resource.setrlimit(resource.RLIMIT_AS, (2**30, 2**30))
        import gapath_rs as g
        rng = random.Random(1)
        obs = []
        for _ in range(2500):
            x, y = rng.uniform(1, 40), rng.uniform(1, 40)
            obs.append(g.Rect((x, y), (x + rng.uniform(50, 58), y + rng.uniform(50, 58))))
        sc = g.Scenario((0, 0, 100, 100), (0.5, 0.5), (99.5, 99.5), obs)
        for m in ("traditional", "proposed", "ours"):
            print(m, g.plan(sc, method=m, time_limit_s=0.5).status)
        print(g.roadmap_path(sc) is not None)
        """
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=300
    )
    assert out.returncode == 0, out.stdout + out.stderr[-2000:]
    lines = out.stdout.split("\n")
    assert lines[-2] == "True", out.stdout
    assert {ln.split()[1] for ln in lines[:3]} <= {"converged", "time_limit", "no_feasible_path"}


@pytest.fixture(scope="module")
def squares():
    """100 000 small squares on a 1000 x 1000 map (the campaign's large map)."""
    import random

    rnd = random.Random(1)
    obs = []
    for _ in range(100000):
        x, y = rnd.uniform(0, 990), rnd.uniform(0, 990)
        obs.append(gapath_rs.Rect((x, y), (x + rnd.uniform(0.5, 2), y + rnd.uniform(0.5, 2))))
    return obs


def _big(obstacles):
    return gapath_rs.Scenario((0, 0, 1000, 1000), (0.1, 0.1), (999.9, 999.9), obstacles)


def test_long_calls_on_a_large_map_honour_their_time_limit(squares):
    sc = _big(squares)
    # A fresh map: the limit passes while the environment is built.
    with pytest.raises(TimeoutError, match=r"roadmap_path: the time limit of 0.01 s passed"):
        gapath_rs.roadmap_path(sc, time_limit_s=0.01)
    assert gapath_rs.pareto(_big(squares), time_limit_s=0.01).status == "time_limit"
    env = sc.core_environment()
    # Built: the search itself is stopped (it takes minutes on this map).
    with pytest.raises(TimeoutError, match="roadmap_path: the time limit of 0.2 s passed"):
        gapath_rs.roadmap_path(sc, time_limit_s=0.2)
    rng = np.random.default_rng(0)
    path = [sc.start]
    while len(path) < 300:
        p = tuple(rng.uniform(0, 1000, 2))
        if env.segment_free(path[-1], p):
            path.append(p)
    with pytest.raises(TimeoutError, match="smooth: the time limit of 0.001 s passed"):
        gapath_rs.smooth(sc, path, 5.0, time_limit_s=0.001)
    assert gapath_rs.smooth(sc, path, 5.0).feasible  # and without a limit it ends
    sim = gapath_rs.simulate(sc, wall_limit_s=0.05)
    assert sim.status == "time_limit"


def test_time_path_honours_its_limit_and_refines_until_it():
    sc = gapath_rs.load_scenario(EXAMPLES / "crossing.json")
    long = np.linspace(sc.start, sc.goal, 100000)
    with pytest.raises(
        TimeoutError, match="time_path: the time limit of 0.001 s passed before a schedule"
    ):
        gapath_rs.time_path(sc, long, 10.0, time_limit_s=0.001)
    found = gapath_rs.time_path(sc, long, 10.0)  # a budget of four waits a leg: found
    assert found is not None and len(found.arrive) == 100000
    # Refining stops at the limit with the best schedule so far (valid, no later than the first).
    first = gapath_rs.time_path(sc, [sc.start, sc.goal], 10.0)
    r = gapath_rs.time_path(sc, [sc.start, sc.goal], 10.0, refine=10**6, time_limit_s=0.2)
    assert r.arrival <= first.arrival


@pytest.mark.parametrize("call", ["plan_many", "time_path"])
def test_ctrl_c_stops_batches_and_schedules(call):
    body = {
        "plan_many": 'gapath_rs.plan_many([sc] * 8, "traditional", seeds=range(8), max_generations=10**6)',
        "time_path": "gapath_rs.time_path(sc, [sc.start, sc.goal], 10.0, refine=10**6)",
    }[call]
    code = textwrap.dedent(
        f"""
        import os, signal, threading, time, gapath_rs
        signal.signal(signal.SIGINT, signal.default_int_handler)
        sc = gapath_rs.load_scenario({str(EXAMPLES / "crossing.json")!r})
        threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        t = time.perf_counter()
        try:
            {body}
            print("finished")
        except KeyboardInterrupt:
            print("interrupted", time.perf_counter() - t - 0.3)
        """
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=300
    )
    words = out.stdout.split()
    assert words[0] == "interrupted", out.stdout + out.stderr
    # Acted on at the next check, not when the batch ends (that was 12.8 s after the signal); the
    # bound is loose on purpose (a shared machine), the benchmark measures it.
    assert float(words[1]) < 5.0, out.stdout


BIG = 10**400  # an integer Python holds exactly and no float can


def _overflow_calls():
    sc = gapath_rs.load_scenario(EXAMPLES / "paper_n5.json")
    cro = gapath_rs.load_scenario(EXAMPLES / "crossing.json")
    path = [sc.start, sc.goal]
    ends = [cro.start, cro.goal]
    yield "time_limit_s", lambda: gapath_rs.plan(sc, time_limit_s=BIG)
    yield "weights", lambda: gapath_rs.plan(sc, weights=(BIG, 1, 1))
    for name in (
        "safety_margin",
        "preferred_clearance",
        "min_turn_radius",
        "max_speed",
        "stop_tolerance",
        "crossover_rate",
    ):
        yield name, lambda name=name: gapath_rs.plan(sc, **{name: BIG})
    yield "start_heading", lambda: gapath_rs.plan(sc, min_turn_radius=1, start_heading=BIG)
    yield "max_memory_bytes", lambda: gapath_rs.plan(sc, max_memory_bytes=BIG)
    yield "clearance_cap", lambda: gapath_rs.pareto(sc, clearance_cap=BIG)
    yield "min_turn_radius", lambda: gapath_rs.smooth(sc, path, BIG)
    yield "start_heading", lambda: gapath_rs.smooth(sc, path, 5, start_heading=BIG)
    yield "path", lambda: gapath_rs.smooth(sc, [[0, 0], [BIG, 1]], 5)
    yield "speed", lambda: gapath_rs.time_path(cro, ends, BIG)
    yield "t0", lambda: gapath_rs.time_path(cro, ends, 1, t0=BIG)
    yield "wait_step", lambda: gapath_rs.time_path(cro, ends, 1, wait_step=BIG)
    yield "max_wait", lambda: gapath_rs.time_path(cro, ends, 1, max_wait=BIG)
    yield "path", lambda: gapath_rs.time_path(cro, [cro.start, (BIG, 0)], 1)
    for name in ("speed", "dt", "horizon", "wall_limit_s"):
        yield name, lambda name=name: gapath_rs.simulate(cro, **{name: BIG})
    yield "time_limit_s", lambda: gapath_rs.roadmap_path(sc, time_limit_s=BIG)
    yield "resolution", lambda: gapath_rs.maps.load_image_map(EXAMPLES / "depot.pgm", BIG)
    yield (
        "origin",
        lambda: gapath_rs.maps.load_image_map(EXAMPLES / "depot.pgm", 0.05, origin=(BIG, 0)),
    )


@pytest.mark.parametrize("field, call", list(_overflow_calls()))
def test_numbers_too_large_for_a_float_are_value_errors_naming_the_field(field, call):
    with pytest.raises(ValueError, match=field) as e:
        call()
    assert len(str(e.value)) < 300


@pytest.mark.parametrize(
    "options, match",
    [
        (dict(weights={1: 1, 2: 2, 3: 3}), "weights: expected 3 or 4 numbers"),
        (dict(min_turn_radius=5e-324), "min_turn_radius: 5e-324 is too small"),
        (dict(min_turn_radius=1.0, start_heading=90), r"start_heading: 90 rad is more than a full"),
        (dict(max_memory_bytes=2**64), "max_memory_bytes: expected a positive integer below"),
    ],
)
def test_options_that_used_to_pass_unnoticed_are_refused(paper_example, options, match):
    with pytest.raises(ValueError, match=match):
        gapath_rs.plan(paper_example, **options)


def test_low_campaign_items_are_refused(tmp_path, paper_example):
    from gapath_rs.experiment import run_experiment

    with pytest.raises(ValueError, match="n: at most"):
        CORE.testing.rng_draws(0, 0, 0, 0, 2**40)
    with pytest.raises(ValueError, match="seeds: expected an integer >= 1"):
        run_experiment([paper_example], -3)
    with pytest.raises(TypeError, match="methods: expected a sequence of method names"):
        run_experiment([paper_example], 1, methods="ours")
    with pytest.raises(ValueError, match="negate: expected True or False, got 'no'"):
        gapath_rs.maps.load_image_map(EXAMPLES / "depot.pgm", 0.05, negate="no")
    for argv in (["--jobs", "-1"], ["--scenario-seed", "-1"]):
        out = run_cli("experiment", *argv, cwd=ROOT)
        assert out.returncode == 2 and "must be at least 0" in out.stderr, out.stderr
        assert "Traceback" not in out.stderr


def test_sweeps_refuse_what_would_hang_or_run_nothing(tmp_path):
    from gapath_rs.distributed import run_sweep

    sc = gapath_rs.load_scenario(EXAMPLES / "paper_n5.json")
    with pytest.raises(ValueError, match="seeds: a count must be at least 1"):
        run_sweep([sc], -3)
    with pytest.raises(TypeError, match="methods: expected a sequence"):
        run_sweep([sc], 1, methods="ours")
    fifo = tmp_path / "fifo.jsonl"
    os.mkfifo(fifo)
    with pytest.raises(ValueError, match="is not a regular file"):
        run_sweep([sc], 1, out=fifo)


def test_a_resumed_sweep_reruns_records_with_garbage_fields(tmp_path):
    from gapath_rs.distributed import run_sweep

    sc = gapath_rs.load_scenario(EXAMPLES / "paper_n5.json")
    out = tmp_path / "sweep.jsonl"
    first = run_sweep([sc], 2, methods=["ours"], out=out)
    lines = out.read_text().splitlines()
    bad = json.loads(lines[1])
    bad["length"] = "garbage"
    lines[1] = json.dumps(bad)
    out.write_text("\n".join(lines) + "\n")
    with pytest.warns(UserWarning, match=r"sweep.jsonl: skipped 1 line.*line 2, field 'length'"):
        again = run_sweep([sc], 2, methods=["ours"], out=out)
    assert [r["length"] for r in again] == [r["length"] for r in first]


def test_a_checkerboard_map_counts_its_pinch_plugs_against_the_cap(tmp_path):
    from PIL import Image

    a = ((np.indices((1000, 1000)).sum(axis=0) % 2) * 255).astype("uint8")
    Image.fromarray(a).save(tmp_path / "checker.png")
    with pytest.raises(ValueError, match=r"plugs at diagonal pinches, more than 500000 obstacles"):
        gapath_rs.maps.load_image_map(tmp_path / "checker.png", 0.05)


def test_runs_and_environments_beyond_the_machine_are_memory_errors(paper_example):
    from types import SimpleNamespace

    from gapath_rs.backends import check_environment_memory

    with pytest.raises(MemoryError, match="more than the .* this machine has available"):
        gapath_rs.plan(paper_example, population_size=10**8, max_memory_bytes=2**62)
    with pytest.raises(MemoryError, match="a multi-objective run with population_size"):
        gapath_rs.pareto(paper_example, population_size=10**8, max_memory_bytes=2**62)

    class Many:  # ten billion obstacles, as far as the estimate can tell
        def __len__(self):
            return 10**10

        def __iter__(self):
            return iter(())

    big = SimpleNamespace(obstacles=Many())
    with pytest.raises(MemoryError, match="the environment of 10000000000 obstacles"):
        check_environment_memory(big, gapath_rs.Config(max_memory_bytes=2**62))
    check_environment_memory(paper_example, None)  # an ordinary one passes
