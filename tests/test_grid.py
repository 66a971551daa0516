"""The grid engine (``gapath_rs.grid.GridMap``) judged by our own reading of the GPPC rules
(``gppc_judge``: exact rationals, a full visibility graph) and by the maps' published lengths."""

import json
import math
import pickle

import numpy as np
import pytest
from gapath_rs import maps
from gapath_rs.grid import GridMap
from gppc_judge import (
    is_double_corner,
    path_valid,
    point_legal,
    segment_free,
    shortest_length,
)
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scenes import SHARED

MOVINGAI = SHARED / "maps" / "movingai"


def lattice(occ):
    h, w = occ.shape
    return [(x, y) for y in range(h + 1) for x in range(w + 1) if point_legal(occ, (x, y))]


def double_corners(occ):
    h, w = occ.shape
    return [
        (x, y)
        for y in range(1, h)
        for x in range(1, w)
        if is_double_corner(occ, x, y) and not occ[y, x]
    ]


small_maps = arrays(
    bool,
    st.tuples(st.integers(2, 7), st.integers(2, 7)),
    elements=st.booleans(),
)


def _judged(occ, grid, a, b):
    want = shortest_length(occ, a, b)
    got = grid.shortest_path(a, b)
    if want is None:
        assert got is None, (a, b)
        return
    assert got is not None, (a, b)
    assert abs(got.length - want) <= 1e-9 * max(want, 1.0), (a, b, got.length, want)
    assert tuple(got.points[0]) == tuple(map(float, a))
    assert tuple(got.points[-1]) == tuple(map(float, b))
    if len(got.points) > 1:
        ok, why = path_valid(occ, got.points)
        assert ok, (a, b, why, got.points)
    seg = np.diff(got.points, axis=0)
    assert float(np.sum(np.hypot(seg[:, 0], seg[:, 1]))) == pytest.approx(got.length, rel=1e-12)


def _judge_draws(occ, data, starts, goals, both_ways=False, n=4):
    """Queries drawn from these starts and goals, each judged (and reversed, with both_ways)."""
    grid = GridMap(occ)
    for _ in range(n):
        a, b = data.draw(st.sampled_from(starts)), data.draw(st.sampled_from(goals))
        _judged(occ, grid, a, b)
        if both_ways:
            _judged(occ, grid, b, a)


@settings(max_examples=60, deadline=None)
@given(small_maps, st.data())
def test_lengths_are_those_of_the_judges_visibility_graph(occ, data):
    pts = lattice(occ)
    if pts:
        _judge_draws(occ, data, pts, pts)


@settings(max_examples=40, deadline=None)
@given(
    arrays(bool, st.tuples(st.integers(3, 7), st.integers(3, 7)), elements=st.booleans()),
    st.data(),
)
def test_double_corner_ends_leave_through_their_own_cell(occ, data):
    dcs = double_corners(occ)
    pts = lattice(occ)
    if not dcs:
        return
    _judge_draws(occ, data, dcs, pts, both_ways=True)


@settings(max_examples=60, deadline=None)
@given(small_maps, st.data())
def test_segment_test_agrees_with_the_judge(occ, data):
    h, w = occ.shape
    grid = GridMap(occ)
    quarter = st.tuples(
        st.integers(0, 4 * w).map(lambda v: v / 4), st.integers(0, 4 * h).map(lambda v: v / 4)
    )
    for _ in range(20):
        a, b = data.draw(quarter), data.draw(quarter)
        assert grid.segment_free(a, b) == segment_free(occ, a, b), (a, b)


@settings(max_examples=30, deadline=None)
@given(small_maps, st.data())
def test_transposed_maps_give_the_same_lengths(occ, data):
    # The rules are symmetric in x and y (a double corner's own cell (x, y) becomes (y, x)).
    pts = lattice(occ)
    if not pts:
        return
    grid, tgrid = GridMap(occ), GridMap(occ.T)
    for _ in range(4):
        a, b = data.draw(st.sampled_from(pts)), data.draw(st.sampled_from(pts))
        one, other = grid.shortest_path(a, b), tgrid.shortest_path(a[::-1], b[::-1])
        assert (one is None) == (other is None)
        if one is not None and other is not None:
            assert one.length == pytest.approx(other.length, rel=1e-12, abs=1e-12)


def test_a_wall_of_two_diagonal_cells_is_not_crossed():
    occ = np.array([[True, False], [False, True]])
    grid = GridMap(occ)
    assert not grid.segment_free((0, 2), (2, 0))
    # (1, 1) is a double corner whose own cell (1, 1) is blocked: refused, as GPPC does.
    with pytest.raises(ValueError, match=r"start \(1\.0, 1\.0\): lies on a double corner"):
        grid.shortest_path((1, 1), (0, 2))
    # The other diagonal at (2, 2): a legal start, leaving through its cell (2, 2) only, so the
    # free cell (1, 1) next to it is reached the long way round.
    occ = np.zeros((4, 4), dtype=bool)
    occ[1, 2] = occ[2, 1] = True
    grid = GridMap(occ)
    for a, b in (((2, 2), (1, 1)), ((1, 1), (2, 2))):
        found = grid.shortest_path(a, b)
        assert found is not None and path_valid(occ, found.points)[0]
        assert found.length == pytest.approx(shortest_length(occ, a, b), rel=1e-12)
        assert found.length > 2 * math.sqrt(2)  # not the diagonal through the double corner


def test_start_equal_to_goal_is_the_one_point_path():
    grid = GridMap(np.zeros((3, 3), dtype=bool))
    found = grid.shortest_path((1, 1), (1, 1))
    assert found is not None and found.length == 0.0 and found.points.shape == (1, 2)
    lengths, paths = grid.shortest_paths([(1, 1)], [(1, 1)])
    assert lengths[0] == 0.0 and paths[0] is not None and paths[0].shape == (1, 2)
    # The same convention in every entry point and backend.
    import gapath_rs
    from gapath_rs.backends import CORE, REFERENCE

    sc = gapath_rs.Scenario(
        bounds=(0, 0, 10, 10), start=(1, 1), goal=(1, 1), obstacles=[gapath_rs.Rect((3, 3), (5, 5))]
    )
    for backend in (CORE, REFERENCE):
        assert np.array_equal(gapath_rs.roadmap_path(sc, backend), [[1.0, 1.0]])
        for method in ("proposed", "ours"):
            r = gapath_rs.plan(sc, method=method, seed=0, backend=backend)
            assert r.path.shape == (1, 2) and r.length == 0.0 and r.feasible


def test_batches_answer_as_single_queries():
    rng = np.random.default_rng(3)
    occ = rng.random((40, 50)) < 0.25
    grid = GridMap(occ)
    pts = np.array(lattice(occ), dtype=float)
    idx = rng.integers(len(pts), size=(120, 2))
    starts, goals = pts[idx[:, 0]], pts[idx[:, 1]]
    lazy, _ = grid.shortest_paths(starts, goals)
    # Prepared, a small grid answers by its corner table: where several paths are equally short
    # it may return another of them, so lengths agree to rounding.
    assert grid.prepare() > 0
    lengths, paths = grid.shortest_paths(starts, goals)
    np.testing.assert_allclose(lengths, lazy, rtol=1e-12)
    for a, b, n, p in zip(starts, goals, lengths, paths):
        one = grid.shortest_path(a, b)
        if one is None:
            assert math.isnan(n) and p is None
        else:
            assert n == one.length and np.array_equal(p, one.points)
            assert path_valid(occ, p)[0]
    # The flat form holds the same paths: empty where there is none.
    flat_lengths, points, offsets = grid.shortest_paths_flat(starts, goals)
    assert np.array_equal(flat_lengths, lengths, equal_nan=True) and offsets.dtype == np.int64
    assert offsets[0] == 0 and offsets[-1] == len(points) and len(offsets) == len(starts) + 1
    assert any(p is None for p in paths)  # the random map has unreachable pairs
    for k, p in enumerate(paths):
        got = points[offsets[k] : offsets[k + 1]]
        assert (p is None and len(got) == 0) or np.array_equal(got, p)


@pytest.mark.parametrize("name", ["arena", "maze512-32-0", "random2000-20-s2"])
def test_shared_maps_every_query_solved_valid_and_exact(name):
    grid_map = maps.load_movingai_map(MOVINGAI / f"{name}.map")
    occ = grid_map.occupied
    queries = json.loads((MOVINGAI / f"{name}.anyangle.json").read_text())["queries"]
    grid = GridMap(occ)
    starts = np.array([q["start"] for q in queries], dtype=float)
    goals = np.array([q["goal"] for q in queries], dtype=float)
    lengths, paths = grid.shortest_paths(starts, goals)
    # The published lengths have five decimals; the judge checks every path (a sample of the
    # large maps', whose long segments are slow in exact arithmetic).
    judged = range(len(queries)) if occ.size < 10_000 else range(0, len(queries), 8)
    for k, q in enumerate(queries):
        assert lengths[k] == pytest.approx(q["length"], rel=1e-4, abs=1e-4), k
        if k in judged and len(paths[k]) > 1:
            ok, why = path_valid(occ, paths[k])
            assert ok, (k, why)


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="occupied: expected a 2-D array"):
        GridMap(np.zeros(4, dtype=bool))
    with pytest.raises(TypeError, match="occupied: expected a boolean array"):
        GridMap(np.array([["a", "b"]]))
    with pytest.raises(ValueError, match="blocked: the grid must have"):
        GridMap(np.zeros((0, 3), dtype=bool))
    grid = GridMap(np.zeros((4, 4), dtype=bool))
    with pytest.raises(ValueError, match=r"goal \(5\.0, 1\.0\): lies outside the map"):
        grid.shortest_path((0, 0), (5, 1))
    with pytest.raises(ValueError, match="start.*finite"):
        grid.shortest_path((float("nan"), 0), (1, 1))
    with pytest.raises(TypeError, match=r"start\[0\]: expected a number"):
        grid.shortest_path(("x", 0), (1, 1))
    with pytest.raises(TypeError, match="start: expected a point"):
        grid.shortest_path(3, (1, 1))
    with pytest.raises(ValueError, match=r"goals\[1\] \(9\.0, 9\.0\): lies outside"):
        grid.shortest_paths([(0, 0), (1, 1)], [(1, 1), (9, 9)])
    with pytest.raises(ValueError, match="2 starts but 1 goals"):
        grid.shortest_paths([(0, 0), (1, 1)], [(1, 1)])
    with pytest.raises(ValueError, match=r"starts: expected an array of shape \(n, 2\)"):
        grid.shortest_paths([0, 1], [1, 1])
    with pytest.raises(ValueError, match="time_limit_s: must be a positive"):
        grid.shortest_path((0, 0), (1, 1), time_limit_s=0)
    # Plain tuples go straight to the core; what it cannot take gets the checks' own messages.
    with pytest.raises(ValueError, match=r"start\[0\]: too large for a float"):
        grid.shortest_path((10**400, 0), (1, 1))
    with pytest.raises(TypeError, match=r"goal\[1\]: expected a number, got bool"):
        grid.shortest_path((0, 0), (1, True))


def test_every_form_of_a_point_gives_the_same_answer():
    occ = np.zeros((6, 6), dtype=bool)
    occ[1:5, 2] = True
    grid = GridMap(occ)
    want = grid.shortest_path((0.0, 3.0), (5.0, 3.0))
    assert want is not None and len(want.points) == 4
    assert repr(want) == f"GridPath(4 points, length {want.length!r})"
    forms = [(0, 3), [0, 3], np.array([0.0, 3.0]), (np.float64(0), np.int64(3))]
    for start in forms:
        got = grid.shortest_path(start, (5, 3))
        assert got is not None and got.length == want.length
        assert np.array_equal(got.points, want.points) and got.points.dtype == np.float64
    limited = grid.shortest_path((0, 3), (5, 3), time_limit_s=10.0)
    assert limited is not None and np.array_equal(limited.points, want.points)
    back = pickle.loads(pickle.dumps(want))  # a result sent to another process
    assert back.length == want.length and np.array_equal(back.points, want.points)


def test_time_limits_are_honoured():
    occ = maps.load_movingai_map(MOVINGAI / "random2000-20-s2.map").occupied
    grid = GridMap(occ)
    with pytest.raises(TimeoutError, match="Grid.prepare"):
        grid.prepare(time_limit_s=1e-4)
    # The edges found before the limit stay: a later full preparation gives the same answers.
    a, b = (3.0, 3.0), (1990.0, 1990.0)
    first = grid.shortest_path(a, b)
    assert grid.prepare() > 0
    again = grid.shortest_path(a, b)
    assert first is not None and again is not None
    assert again.length == first.length and np.array_equal(again.points, first.points)


def test_occupancy_maps_and_workspaces_use_the_grid_engine(tmp_path):
    # A double corner at (2, 2) with its own cell free: a legal start, solved from a map file,
    # through OccupancyMap.shortest_path and a point-robot Workspace, exactly.
    p = tmp_path / "dc.map"
    p.write_text("type octile\nheight 4\nwidth 4\nmap\n....\n..@.\n.@..\n....\n")
    grid_map = maps.load_movingai_map(p)
    want = shortest_length(grid_map.occupied, (2, 2), (1, 1))
    path = grid_map.shortest_path((2, 2), (1, 1))
    assert path is not None and path_valid(grid_map.occupied, path)[0]
    assert float(np.sum(np.hypot(*np.diff(path, axis=0).T))) == pytest.approx(want, rel=1e-12)
    import gapath_rs

    ws = gapath_rs.Workspace(grid_map)
    assert np.array_equal(ws.roadmap_path((2, 2), (1, 1)), path)
    assert np.array_equal(ws.roadmap_path((1, 1), (1, 1)), [[1.0, 1.0]])
    with pytest.raises(ValueError, match=r"start \(2\.5, 1\.5\) cells: lies inside a blocked cell"):
        grid_map.shortest_path((2.5, 1.5), (0, 0))


def test_ros_maps_convert_between_metres_and_cells(tmp_path):
    # A 0.5 m grid whose origin is (10, 20): row 0 of the image is the top of the map.
    occ = np.zeros((6, 8), dtype=bool)
    occ[1:5, 4] = True  # a wall in column 4, rows 1-4 (y from 20.5 to 22.5 m)
    m = maps.OccupancyMap(
        occupied=occ, bounds=(10.0, 20.0, 14.0, 23.0), resolution=0.5, y_down=False, source="t"
    )
    assert m.to_cells((10.0, 23.0)) == (0.0, 0.0) and m.to_cells((14.0, 20.0)) == (8.0, 6.0)
    path = m.shortest_path((11.0, 21.5), (13.5, 21.5))
    assert path is not None and tuple(path[0]) == (11.0, 21.5) and tuple(path[-1]) == (13.5, 21.5)
    cells = np.array([m.to_cells(q) for q in path])
    assert path_valid(occ, cells)[0]
    want = shortest_length(occ, m.to_cells((11.0, 21.5)), m.to_cells((13.5, 21.5)))
    assert float(np.sum(np.hypot(*np.diff(path, axis=0).T))) == pytest.approx(0.5 * want, rel=1e-12)
    with pytest.raises(TypeError, match="goal: expected a point"):
        m.shortest_path((11.0, 21.5), 3)
    lengths, paths = m.shortest_paths([(11.0, 21.5), (10.5, 20.5)], [(13.5, 21.5), (10.5, 20.5)])
    assert np.array_equal(paths[0], path) and lengths[0] == pytest.approx(0.5 * want, rel=1e-12)
    assert lengths[1] == 0.0 and paths[1].shape == (1, 2)
    with pytest.raises(ValueError, match=r"t: goals\[0\] \(18\.0, 21\.5\) m: lies outside the map"):
        m.shortest_paths([(11.0, 21.5)], [(18.0, 21.5)])
    flat_lengths, points, offsets = m.shortest_paths_flat(
        [(11.0, 21.5), (10.5, 20.5)], [(13.5, 21.5), (10.5, 20.5)]
    )
    assert np.array_equal(flat_lengths, lengths) and list(offsets) == [0, len(path), len(path) + 1]
    assert np.array_equal(points[: len(path)], path) and np.array_equal(points[-1], paths[1][0])
    with pytest.raises(ValueError, match=r"goals\[0\] \(18\.0, 21\.5\) m: lies outside the map"):
        m.shortest_paths_flat([(11.0, 21.5)], [(18.0, 21.5)])


def test_cli_shortest(tmp_path):
    from scenes import run_cli

    out = tmp_path / "arena.json"
    scen = MOVINGAI / "arena.map.scen"
    p = run_cli("shortest", "--scen", str(scen), "--json", str(out))
    assert p.returncode == 0, p.stderr
    got = json.loads(out.read_text())
    want = json.loads((MOVINGAI / "arena.anyangle.json").read_text())["queries"]
    assert got["unit"] == "cells" and len(got["queries"]) == len(want) == 160
    occ = maps.load_movingai_map(MOVINGAI / "arena.map").occupied
    for q, w in zip(got["queries"], want):
        assert q["length"] == pytest.approx(w["length"], rel=1e-4, abs=1e-4)
        assert len(q["path"]) == 1 or path_valid(occ, q["path"])[0]
    p = run_cli(
        "shortest", "--map", str(MOVINGAI / "arena.map"), "--start", "1", "3", "--goal", "3", "1"
    )
    assert p.returncode == 0 and "length 3.414213562 cells" in p.stdout, p.stderr
    p = run_cli(
        "shortest", "--map", str(MOVINGAI / "arena.map"), "--start", "1", "3", "--goal", "90", "1"
    )
    assert p.returncode == 2 and "goal (90.0, 1.0) cells: lies outside the map" in p.stderr
    p = run_cli("shortest", "--map", str(MOVINGAI / "arena.map"), "--start", "1", "3")
    assert p.returncode == 2 and "give --start X Y and --goal X Y" in p.stderr
    # A goal walled in: exit status 1.
    m = tmp_path / "walled.map"
    m.write_text("type octile\nheight 3\nwidth 3\nmap\n...\n.@@\n.@.\n")
    p = run_cli("shortest", "--map", str(m), "--start", "0", "0", "--goal", "2.5", "2.5")
    assert p.returncode == 1 and "no path" in p.stdout, p.stderr
