"""On every paper and cluttered scenario the proposed GA, default config, finds a feasible path (judged
by shapely, independently of the planner) within 5% of the exact shortest length, median within 2%."""

import numpy as np
import pytest
from shapely.geometry import LineString, box

import gapath_rs
from conftest import scenario_files, shapely_obstacles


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


def test_shapely_judge_rejects_a_colliding_path():
    sc = gapath_rs.load_scenario(scenario_files("paper")[0])
    assert not feasible_by_shapely(sc, [sc.start, sc.goal])  # the straight line is blocked here
