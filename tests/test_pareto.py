"""gapath_rs.pareto: the Pareto front of length x turning x clearance. NSGA-II is not the paper's
planner, so it has no twin: its fronts are judged here by dominance, feasibility and clearance
(shapely), the objectives recomputed (numpy), the hypervolume (pymoo's), determinism across thread
counts; then pick(), bad input and the CLI."""

import itertools
import json
import math
import os
import subprocess
import sys

import gapath_rs
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from pymoo.indicators.hv import HV
from scenes import free_scenario, run_cli, scenario_files, scenarios, shapely_obstacles
from shapely.geometry import LineString, Point, box
from shapely.ops import unary_union

SMALL = dict(population_size=12, max_generations=6)


def _scenario(family="paper", k=0):
    return gapath_rs.load_scenario(scenario_files(family)[k])


def _dominates(a, b):
    return all(x <= y for x, y in zip(a, b)) and any(x < y for x, y in zip(a, b))


def _shapely_clearance(sc, path):
    """The robot's disc's distance to the obstacles and the bounds' edges, by shapely."""
    line = LineString(path)
    walls = unary_union(shapely_obstacles(sc))
    x0, y0, x1, y1 = sc.bounds
    edge = box(x0, y0, x1, y1).exterior.distance(line)
    return min(line.distance(walls), edge) - sc.robot_radius


@pytest.fixture(scope="module")
def fronts():
    out = []
    for family in ("paper", "cluttered", "polygons"):
        for k in (0, 3):
            sc = _scenario(family, k)
            out.append((sc, gapath_rs.pareto(sc, seed=k)))
    return out


def test_fronts_are_non_dominated_sorted_and_hold_the_shortest_path(fronts):
    for sc, res in fronts:
        F = res.objective_matrix()
        assert len(res) >= 5, sc.name
        for i, j in itertools.permutations(range(len(F)), 2):
            assert not _dominates(F[i], F[j]), (sc.name, F[i], F[j])
        assert list(F[:, 0]) == sorted(F[:, 0])
        # The shortest path is on every front (within 0.1%), and nothing is shorter than the exact one.
        assert F[0, 0] <= 1.001, sc.name
        assert res[0].length >= sc.shortest_length * (1 - 1e-6), sc.name
        assert res.shortest_length == pytest.approx(sc.shortest_length, rel=1e-4)


def test_every_front_member_is_feasible_by_shapely(fronts):
    for sc, res in fronts:
        walls = [s.buffer(-1e-6) for s in shapely_obstacles(sc)]
        for m in res:
            assert m.feasible and m.infeasible_segments == 0
            line = LineString(m.path)
            assert not any(line.intersects(w) for w in walls), sc.name


def test_objectives_are_what_they_say(fronts):
    for sc, res in fronts:
        cap = res.clearance_cap
        assert cap == pytest.approx(
            0.1 * min(sc.bounds[2] - sc.bounds[0], sc.bounds[3] - sc.bounds[1])
        )
        for m in res:
            p = m.path
            length = float(np.sum(np.hypot(*np.diff(p, axis=0).T)))
            assert m.objectives[0] == pytest.approx(length / res.shortest_length, rel=1e-12)
            assert m.objectives[1] == pytest.approx(m.total_turning / math.pi, rel=1e-12, abs=1e-15)
            clear = _shapely_clearance(sc, p)
            assert m.clearance == pytest.approx(clear, abs=1e-6)
            assert m.objectives[2] == pytest.approx(-min(clear, cap) / cap, abs=1e-8)
            # Canonical: no zero-length leg, no waypoint on a straight leg.
            assert np.all(np.hypot(*np.diff(p, axis=0).T) > 0)


def test_the_front_spans_the_trade_off(fronts):
    # From the shortest path (little clearance) to paths that keep much more, longer.
    for sc, res in fronts:
        F = res.objective_matrix()
        assert F[:, 2].min() < F[0, 2] - 0.2, sc.name
        assert res.hypervolume > 0 and np.isfinite(res.hypervolume_history).all()
        assert len(res.hypervolume_history) == len(res.time_history) == res.generations + 1


@settings(max_examples=30)
@given(
    i=st.integers(0, 5),
    t=st.floats(0.05, 0.95),
    mode=st.sampled_from(["duplicate", "collinear", "reverse"]),
)
def test_objectives_ignore_duplicate_and_collinear_waypoints(fronts, i, t, mode):
    sc, res = fronts[i % len(fronts)]
    m = res[len(res) // 2]
    p = m.path
    if mode == "duplicate":
        q = np.insert(p, 1, p[1], axis=0)
    elif mode == "collinear":
        q = np.insert(p, 1, p[0] + t * (p[1] - p[0]), axis=0)
    else:  # the same path driven backwards: same length, turning and clearance
        q = p[::-1]
    a, b = gapath_rs.path_objectives(sc, [p, q])
    assert a[3] == b[3] == 0
    assert a[:3] == pytest.approx(b[:3], rel=1e-9, abs=1e-12)
    assert tuple(a[:3]) == pytest.approx(m.objectives, rel=1e-12, abs=1e-15)


#: The hypervolume's reference point and ideal point per objective (multiobjective.py).
REF = dict(zip(gapath_rs.multiobjective.OBJECTIVES, gapath_rs.multiobjective.REFERENCE_POINT))
IDEAL = dict(zip(gapath_rs.multiobjective.OBJECTIVES, gapath_rs.multiobjective.IDEAL_POINT))


def _pymoo_hypervolume(res):
    """The front's normalised hypervolume by pymoo (an independent implementation)."""
    ref = np.array([REF[o] for o in res.objectives])
    scale = float(np.prod([REF[o] - IDEAL[o] for o in res.objectives]))
    F = res.objective_matrix()
    return float(HV(ref_point=ref)(F)) / scale if len(F) else 0.0


def _exact_hypervolume(F, ref):
    """Inclusion-exclusion over every subset of the points (small fronts only)."""
    total = 0.0
    for k in range(1, len(F) + 1):
        for sub in itertools.combinations(F, k):
            corner = np.max(sub, axis=0)
            total += (-1) ** (k + 1) * float(np.prod(np.clip(np.asarray(ref) - corner, 0, None)))
    return total


def test_the_hypervolume_is_pymoos_and_inclusion_exclusions(fronts):
    for sc, res in fronts:
        assert res.hypervolume == pytest.approx(_pymoo_hypervolume(res), rel=1e-12), sc.name
        assert res.hypervolume_history[-1] == res.hypervolume
    sc = _scenario("paper", 2)
    for objectives in (("length", "clearance"), ("clearance", "turning", "length")):
        res = gapath_rs.pareto(sc, objectives=objectives, seed=1, **SMALL)
        F = res.objective_matrix()[:10]
        ref = [REF[o] for o in objectives]
        scale = float(np.prod([REF[o] - IDEAL[o] for o in objectives]))
        full = _pymoo_hypervolume(res)
        assert res.hypervolume == pytest.approx(full, rel=1e-12)
        assert float(HV(ref_point=np.array(ref))(F)) / scale == pytest.approx(
            _exact_hypervolume(F, ref) / scale, rel=1e-12, abs=1e-15
        )


def _judge_front(sc, res, margin=0.0):
    """What a front must be, judged without the planner's code: mutually non-dominated, every
    member clear by shapely of the obstacles (robot radius + margin) and of the bounds (robot
    radius: the margin is kept from obstacles), its three objectives those numpy and shapely
    compute, its hypervolume pymoo's."""
    F = res.objective_matrix()
    for i, j in itertools.permutations(range(len(F)), 2):
        assert not _dominates(F[i], F[j]), (sc.name, F[i], F[j])
    cap = res.clearance_cap
    for m in res:
        p = m.path
        assert np.allclose(p[0], sc.start) and np.allclose(p[-1], sc.goal)
        clear = _shapely_clearance(sc, p)
        walls = unary_union(shapely_obstacles(sc))
        off = LineString(p).distance(walls) - sc.robot_radius if not walls.is_empty else math.inf
        assert m.feasible and clear >= -1e-6 and off >= margin - 1e-6, (sc.name, clear, off)
        length = float(np.sum(np.hypot(*np.diff(p, axis=0).T)))
        d = np.diff(p, axis=0)
        h = np.arctan2(d[:, 1], d[:, 0])
        turning = float(np.sum(np.abs(np.remainder(np.diff(h) + np.pi, 2 * np.pi) - np.pi)))
        want = dict(
            length=length / res.shortest_length,
            turning=turning / math.pi,
            clearance=-min(clear, cap) / cap,
        )
        for o, got in zip(gapath_rs.multiobjective.OBJECTIVES, m.objectives):
            assert got == pytest.approx(want[o], rel=1e-9, abs=1e-6), (sc.name, o)
    assert res.hypervolume == pytest.approx(_pymoo_hypervolume(res), rel=1e-12, abs=1e-15)


@pytest.mark.parametrize("family", ["paper", "cluttered", "polygons", "maze"])
def test_fronts_on_shared_scenarios_are_judged_sound(family):
    sc = _scenario(family, 1)
    res = gapath_rs.pareto(sc, seed=2, **SMALL)
    assert len(res) >= 1 and res.status in ("stalled", "max_generations")
    _judge_front(sc, res)
    # The same seed gives the same front.
    again = gapath_rs.pareto(sc, seed=2, **SMALL)
    assert np.array_equal(again.objective_matrix(), res.objective_matrix())


@settings(max_examples=25, deadline=None)
@given(
    sc=scenarios(max_obstacles=4),
    seed=st.integers(0, 2**64 - 1),
    objectives=st.sampled_from([("length", "turning", "clearance"), ("clearance", "length")]),
    margin=st.sampled_from([0.0, 1.0]),
)
def test_fronts_on_random_scenarios_are_judged_sound(sc, seed, objectives, margin):
    assume(free_scenario(sc))
    cfg = dict(population_size=8, max_generations=4, clearance_levels=3, safety_margin=margin)
    try:
        res = gapath_rs.pareto(sc, objectives, seed, **cfg)
    except ValueError as e:  # an end within the margin of an obstacle or the bounds
        assert margin > 0 and ("start" in str(e) or "goal" in str(e)), e
        walls = unary_union(shapely_obstacles(sc))
        near = min(walls.distance(Point(sc.start)), walls.distance(Point(sc.goal)))
        assert near <= sc.robot_radius + margin + 1e-6
        return
    _judge_front(sc, res, margin)


def test_same_front_on_one_and_two_threads():
    code = (
        "import gapath_rs, json, sys;"
        "sc = gapath_rs.load_scenario(sys.argv[1]);"
        "r = gapath_rs.pareto(sc, seed=4, max_generations=15);"
        "d = r.to_dict(); d.pop('elapsed_s'); d.pop('time_history');"
        "print(json.dumps(d))"
    )
    f = str(scenario_files("cluttered")[2])
    outs = []
    for threads in ("1", "2"):
        env = dict(os.environ, RAYON_NUM_THREADS=threads)
        p = subprocess.run([sys.executable, "-c", code, f], capture_output=True, text=True, env=env)
        assert p.returncode == 0, p.stderr
        outs.append(json.loads(p.stdout))
    assert outs[0] == outs[1]


def test_fewer_objectives_give_a_front_in_those():
    sc = _scenario("paper", 2)
    res = gapath_rs.pareto(sc, objectives=("length", "clearance"), seed=0)
    F = res.objective_matrix()
    assert F.shape[1] == 2 and res.objectives == ("length", "clearance")
    for i, j in itertools.permutations(range(len(F)), 2):
        assert not _dominates(F[i], F[j])
    # Length alone: the front is the shortest path.
    one = gapath_rs.pareto(sc, objectives="length", seed=0, max_generations=5)
    assert len(one) == 1 and one[0].length_ratio == pytest.approx(1.0, abs=1e-9)


def test_pick_returns_the_knee_or_a_constrained_choice(fronts):
    sc, res = fronts[0]
    knee = res.pick()
    assert knee in res.front and res.knee() is knee
    # The knee is no end of the front when the front bends.
    assert 0 < res.index(knee) < len(res) - 1
    short = res.pick(max_length_ratio=1.01)
    assert short.length_ratio <= 1.01
    wide = res.pick(min_clearance=0.5 * res.clearance_cap)
    assert wide.clearance >= 0.5 * res.clearance_cap
    with pytest.raises(ValueError, match="max_length_ratio: no path on the front meets 0.5"):
        res.pick(max_length_ratio=0.5)
    with pytest.raises(ValueError, match="min_clearance"):
        res.pick(max_length_ratio=1.0001, min_clearance=0.99 * res.clearance_cap)
    with pytest.raises(TypeError, match="min_clearance"):
        res.pick(min_clearance="wide")


def test_an_unreachable_goal_gives_an_empty_front():
    sc = gapath_rs.Scenario(
        bounds=(0, 0, 100, 100),
        obstacles=[gapath_rs.Rect((40, 0), (60, 100))],
        start=(10, 50),
        goal=(90, 50),
    )
    res = gapath_rs.pareto(sc)
    assert len(res) == 0 and res.status == "no_feasible_path"
    with pytest.raises(ValueError, match="front is empty"):
        res.pick()


@pytest.mark.parametrize(
    "kwargs, exc, match",
    [
        (dict(objectives=()), ValueError, "objectives: give at least one"),
        (dict(objectives=("length", "speed")), ValueError, "unknown objective 'speed'"),
        (dict(objectives=("length", "length")), ValueError, "'length' is given twice"),
        (dict(objectives=5), TypeError, "objectives"),
        (dict(clearance_cap=0.0), ValueError, "clearance_cap: must be finite and > 0"),
        (dict(clearance_cap=float("nan")), ValueError, "clearance_cap"),
        (dict(clearance_cap="3"), TypeError, "clearance_cap"),
        (dict(clearance_levels=-1), ValueError, "clearance_levels"),
        (dict(clearance_levels=1.5), TypeError, "clearance_levels"),
        (dict(population_size=1), ValueError, "population_size"),
        (dict(seed=-1), ValueError, "seed"),
    ],
)
def test_bad_input_names_the_option(kwargs, exc, match):
    sc = _scenario()
    for backend in (gapath_rs.backends.CORE, gapath_rs.backends.REFERENCE):
        with pytest.raises(exc, match=match):
            gapath_rs.pareto(sc, backend=backend, **kwargs)


def test_clearance_beyond_the_cap_counts_as_the_cap():
    # An empty square: the straight path keeps 20 from the bounds, twice the cap (10).
    sc = gapath_rs.Scenario(bounds=(0, 0, 100, 100), obstacles=[], start=(20, 50), goal=(80, 50))
    ((length, turning, clearance, bad),) = gapath_rs.path_objectives(sc, [[sc.start, sc.goal]])
    assert (length, turning, clearance, bad) == (1.0, 0.0, -1.0, 0)
    half = gapath_rs.path_objectives(sc, [[sc.start, sc.goal]], clearance_cap=40.0)
    assert half[0][2] == -0.5


def test_the_reference_backend_has_no_pareto_search():
    sc = _scenario()
    ref = gapath_rs.backends.REFERENCE
    with pytest.raises(ValueError, match="backend: the reference backend has no Pareto search"):
        gapath_rs.pareto(sc, backend=ref, **SMALL)
    with pytest.raises(ValueError, match="backend: the reference backend has no Pareto search"):
        gapath_rs.path_objectives(sc, [[sc.start, sc.goal]], backend=ref)


def test_path_objectives_rejects_bad_paths():
    sc = _scenario()
    with pytest.raises(ValueError, match=r"paths\[1\]: expected an \(n >= 2, 2\) array"):
        gapath_rs.path_objectives(sc, [[sc.start, sc.goal], [sc.start]])
    with pytest.raises(ValueError, match=r"paths\[0\]: coordinates must be finite"):
        gapath_rs.path_objectives(sc, [[sc.start, (math.nan, 1.0)]])


def test_cli_prints_the_front_and_writes_json_and_figure(tmp_path):
    f = scenario_files("paper")[0]
    out = run_cli(
        "pareto",
        str(f),
        "--seed",
        "1",
        "--json",
        str(tmp_path / "front.json"),
        "--plot",
        str(tmp_path / "front.png"),
    )
    assert out.returncode == 0, out.stderr
    assert "hypervolume" in out.stdout and "<- knee" in out.stdout
    d = json.loads((tmp_path / "front.json").read_text())
    assert d["front"] and d["objectives"] == ["length", "turning", "clearance"]
    assert (tmp_path / "front.png").stat().st_size > 10_000
    bad = run_cli("pareto", str(f), "--objectives", "length,speed")
    assert bad.returncode == 2 and "unknown objective 'speed'" in bad.stderr
