"""A point robot's Workspace on an occupancy map plans method ours from the map's exact grid
engine (``Environment.use_grid``): its seed is the exact shortest path and every result is
judged by our own reading of the GPPC rules (``gppc_judge``, exact rationals), not by the
planner's predicate."""

import math

import gapath_rs
import numpy as np
import pytest
from gapath_rs import maps
from gapath_rs.backends import REFERENCE
from gapath_rs.grid import GridMap
from gppc_judge import path_valid
from scenes import SHARED

MOVINGAI = SHARED / "maps" / "movingai"


def _length(path) -> float:
    p = np.asarray(path, dtype=float)
    return float(np.sum(np.hypot(*np.diff(p, axis=0).T))) if len(p) > 1 else 0.0


def _free_corners(occ: np.ndarray, rng: np.random.Generator, n: int):
    """n lattice points whose four cells are free (cell units: x the column, y the row)."""
    h, w = occ.shape
    pad = np.ones((h + 2, w + 2), bool)
    pad[1:-1, 1:-1] = occ
    free = ~(pad[:-1, :-1] | pad[:-1, 1:] | pad[1:, :-1] | pad[1:, 1:])
    ys, xs = np.nonzero(free)
    pick = rng.choice(len(xs), size=n, replace=False)
    return [(float(xs[k]), float(ys[k])) for k in pick]


def _judged(om, ws, queries, seed=0):
    """Plans each query with ours; asserts the seed is the engine's exact length, the result
    GPPC-valid in cells and never shorter than the exact length; returns the length ratios."""
    grid = GridMap(om.occupied)
    ratios = []
    for k, (s, g) in enumerate(queries):
        found = grid.shortest_path(om.to_cells(s), om.to_cells(g))
        if found is None:
            continue
        exact = found.length * om.resolution
        r = ws.plan(s, g, "ours", seed + k)
        assert r.seed_length == pytest.approx(exact, rel=1e-9, abs=1e-12), (s, g)
        cells = [om.to_cells(tuple(p)) for p in r.path]
        ok, why = path_valid(om.occupied, cells)
        assert ok and r.feasible, (s, g, why)
        assert r.length >= exact * (1 - 1e-9)
        rm = gapath_rs.roadmap_path(ws.query(s, g))
        assert _length(rm) == pytest.approx(exact, rel=1e-9, abs=1e-12)
        ratios.append(r.length / exact if exact else 1.0)
    return ratios


def test_ours_on_a_movingai_map_seeds_the_exact_path_and_stays_valid():
    path = MOVINGAI / "arena.map"
    if not path.is_file():
        pytest.skip(f"shared map not found: {path}")
    om = maps.load_movingai_map(path)
    ws = gapath_rs.Workspace(om, robot_radius=0.0)
    rng = np.random.default_rng(3)
    pts = _free_corners(om.occupied, rng, 40)
    ratios = _judged(om, ws, list(zip(pts[::2], pts[1::2])))
    assert len(ratios) >= 15 and max(ratios) < 1.01


def test_a_placed_map_rows_down_plans_in_metres_from_the_engine():
    # A ROS-like map: rows run down from the top, 0.25 m cells, an origin off zero.
    rng = np.random.default_rng(11)
    occ = rng.random((30, 40)) < 0.22
    om = maps.from_array(occ, resolution=0.25, origin=(-3.0, 2.0))
    assert not om.y_down
    ws = gapath_rs.Workspace(om, robot_radius=0.0)
    cells = _free_corners(occ, rng, 24)
    world = [tuple(om.to_world(np.array([c]))[0]) for c in cells]
    ratios = _judged(om, ws, list(zip(world[::2], world[1::2])), seed=5)
    assert len(ratios) >= 8
    # The same plans on every thread count: seeded by the engine, bred as before.
    s, g = world[0], world[1]
    a = ws.plan(s, g, "ours", 9)
    assert np.array_equal(a.path, ws.plan(s, g, "ours", 9).path)


def test_only_a_point_robot_without_margins_plans_on_the_engine():
    occ = np.zeros((8, 8), bool)
    occ[2:6, 4] = True
    om = maps.from_array(occ)
    s, g = (1.0, 4.0), (7.0, 4.0)
    exact = om.shortest_path(s, g)
    on = gapath_rs.Workspace(om, robot_radius=0.0).plan(s, g, "ours")
    assert on.seed_length == pytest.approx(_length(exact), rel=1e-12)
    # A margin, or the reference: the roadmap's corners, offset from the cells'.
    for ws in (
        gapath_rs.Workspace(om, robot_radius=0.0, safety_margin=0.01),
        gapath_rs.Workspace(om, robot_radius=0.0, backend=REFERENCE),
    ):
        r = ws.plan(s, g, "ours")
        assert r.seed_length > _length(exact) * (1 + 1e-9)
    env = gapath_rs.Workspace(om, robot_radius=0.1).environment
    with pytest.raises(ValueError, match="only a point robot"):
        env.use_grid(om.grid()._grid, (0.0, 0.0), 1.0)
    free = gapath_rs.Workspace(om.scenario(s, g)).environment  # a scenario: no map, no engine
    with pytest.raises(ValueError, match="scale"):
        free.use_grid(om.grid()._grid, (0.0, 0.0), -1.0)
    assert free.use_grid(om.grid()._grid, (0.0, 0.0), 1.0)
    assert not free.use_grid(om.grid()._grid, (0.0, 0.0), 1.0)  # the first stays
    assert math.isfinite(on.length)


def test_a_map_too_large_for_the_roadmap_cache_plans_from_the_engine_alone():
    # Scattered cells: tens of thousands of corners, more than the roadmap caches edges for.
    rng = np.random.default_rng(7)
    occ = rng.random((300, 300)) < 0.1
    om = maps.from_array(occ, first_row="bottom")
    ws = gapath_rs.Workspace(om, robot_radius=0.0)
    assert ws.prepare_roadmap() is None  # nothing cached: the via-corner trees are skipped
    pts = _free_corners(occ, rng, 8)
    ratios = _judged(om, ws, list(zip(pts[::2], pts[1::2])), seed=2)
    assert len(ratios) == 4
