"""On every paper and cluttered scenario the proposed GA, default config, finds a feasible path (judged
by shapely, independently of the planner) within 5% of the exact shortest length, median within 2%;
method ours does so within 1% on every shared family, the maze and dense ones included."""

import math

import gapath_rs
import numpy as np
import pytest
from scenes import scenario_files, shapely_obstacles
from shapely.geometry import LineString, box


def feasible_by_shapely(sc, path):
    x0, y0, x1, y1 = sc.bounds
    line = LineString(path)
    if not box(x0, y0, x1, y1).buffer(1e-6).contains(line):
        return False
    # Touching a boundary is allowed: the path must not enter any obstacle shrunk by 1e-6.
    return not any(line.intersects(s.buffer(-1e-6)) for s in shapely_obstacles(sc))


@pytest.mark.parametrize("family", ["paper", "cluttered"])
def test_proposed_is_feasible_and_near_optimal(family):
    ratios = []
    for f in scenario_files(family):
        sc = gapath_rs.load_scenario(f)
        r = gapath_rs.plan(sc, method="proposed", seed=0)
        assert r.feasible, f
        assert feasible_by_shapely(sc, r.path), f
        ratio = r.length / sc.shortest_length
        assert ratio >= 1 - 1e-6, f  # never shorter than the exact optimum
        assert ratio <= 1.05, (f, ratio)
        ratios.append(ratio)
    assert np.median(ratios) <= 1.02


@pytest.mark.parametrize("family", ["paper", "cluttered", "polygons", "maze", "dense"])
def test_ours_is_feasible_and_within_one_percent(family):
    for f in scenario_files(family):
        sc = gapath_rs.load_scenario(f)
        r = gapath_rs.plan(sc, method="ours", seed=0)
        assert r.feasible and feasible_by_shapely(sc, r.path), f
        ratio = r.length / sc.shortest_length
        assert 1 - 1e-6 <= ratio <= 1.01, (f, ratio)
        assert r.status in ("converged", "stalled"), (f, r.status)


def test_ours_has_its_roadmap_seed_before_generation_zero():
    # time_to_within counts the roadmap's shortest path as soon as ours has it: the seed's length
    # is the roadmap path's, known before generation 0 was evaluated; the paper's methods have none.
    import gapath_rs.reference as reference

    for f in scenario_files("dense")[:3]:
        sc = gapath_rs.load_scenario(f)
        r = gapath_rs.plan(sc, method="ours", seed=0)
        road = gapath_rs.roadmap_path(sc)
        assert r.seed_length == pytest.approx(float(np.sum(np.hypot(*np.diff(road, axis=0).T))))
        assert 0 < r.seed_time_s <= r.time_history[0]
        assert r.time_to_within(1.01 * sc.shortest_length) == r.seed_time_s
        assert r.time_to_within(0.99 * r.seed_length) >= r.time_history[0] or math.isinf(
            r.time_to_within(0.99 * r.seed_length)
        )
        assert reference.plan(sc, method="ours", seed=0).seed_length == r.seed_length
        p = gapath_rs.plan(sc, method="proposed", seed=0)
        assert math.isinf(p.seed_length) and math.isinf(p.seed_time_s)
        assert r.to_dict()["seed_length"] == r.seed_length


@pytest.mark.parametrize("family", ["paper", "polygons", "dense"])
def test_ours_via_corner_chromosomes_are_feasible_without_repairs(family):
    # Generation 0 after ours's seeds: paths through the two shortest-path trees, judged by shapely.
    from gapath_rs.config import Config
    from gapath_rs.reference import ga as rga
    from gapath_rs.reference.metrics import path_length
    from gapath_rs.reference.roadmap import roadmap_path

    total = 0
    for f in scenario_files(family)[:4]:
        sc = gapath_rs.load_scenario(f)
        env = sc.reference_environment()
        p = rga.Problem(env, sc.start, sc.goal, "ours", Config(), 0)
        seed = [sc.start] + roadmap_path(env, sc.start, sc.goal) + [sc.goal]
        shortest = path_length(seed)
        via = rga.via_chromosomes(p, [seed])
        assert len(via) <= 39
        for k, path in enumerate(via):
            assert path[0] == sc.start and path[-1] == sc.goal
            assert feasible_by_shapely(sc, path), (f, path)
            assert shortest * (1 - 1e-12) <= path_length(path)
            assert path_length(path) <= (1 + rga.VIA_SLACK) * shortest * (1 + 1e-12)
            assert path != seed and path not in via[:k]
        total += len(via)
    assert total >= 8


def test_ours_finds_the_homotopy_class_proposed_misses():
    # maze_n6_s9: the proposed GA's taut population all passes one wrong gap (about 6% long).
    sc = gapath_rs.load_scenario(next(f for f in scenario_files("maze") if f.stem == "maze_n6_s9"))
    assert gapath_rs.plan(sc, method="proposed", seed=0).length / sc.shortest_length > 1.03
    assert gapath_rs.plan(sc, method="ours", seed=0).length / sc.shortest_length < 1.001


def test_ours_stops_when_the_best_stalls():
    # Ours mostly converges (best meets mean) within a few generations; on this scenario the mean
    # keeps away from the best and the stall rule ends the run.
    sc = gapath_rs.load_scenario(
        next(f for f in scenario_files("cluttered") if f.stem == "cluttered_n8_s9")
    )
    r = gapath_rs.plan(sc, method="ours", seed=1)
    assert r.status == "stalled" and r.generations >= 10
    h = r.best_history
    assert h[-11] - h[-1] <= 1e-3 * abs(h[-1])  # no real progress over the last 10 generations
    assert r.generations < gapath_rs.Config().max_generations  # ended by the rule, not the cap


def test_shapely_judge_rejects_a_colliding_path():
    sc = gapath_rs.load_scenario(scenario_files("paper")[0])
    assert not feasible_by_shapely(sc, [sc.start, sc.goal])  # the straight line is blocked here
