"""The Rust core and the pure-Python reference agree draw for draw, operator for operator, run for run."""

import math

import gapath_rs
import gapath_rs.reference as reference
import numpy as np
import pytest
from gapath_rs.backends import CORE, REFERENCE
from gapath_rs.reference import fitness, metrics, operators, rng
from hypothesis import assume, given
from hypothesis import strategies as st
from scenes import coord, free_scenario, scenario_files, scenarios

u64 = st.integers(min_value=0, max_value=2**64 - 1)
paths = st.lists(st.tuples(coord, coord), min_size=2, max_size=12)
WEIGHTS = (1.0, 0.02, 10.0, 1.0)


@given(u64, u64, u64, st.integers(0, 5))
def test_rng_streams_identical(seed, gen, ind, stream):
    s = rng.Stream(seed, gen, ind, stream)
    assert CORE.testing.rng_draws(seed, gen, ind, stream, 20) == [s.uniform() for _ in range(20)]
    assert REFERENCE.testing.rng_draws(seed, gen, ind, stream, 20) == CORE.testing.rng_draws(
        seed, gen, ind, stream, 20
    )


def test_rng_uniformity():
    s = rng.Stream(0, 0, 0, 0)
    x = np.array([s.uniform() for _ in range(20000)])
    assert 0.0 <= x.min() and x.max() < 1.0
    assert abs(x.mean() - 0.5) < 0.01
    counts = np.bincount([s.below(7) for _ in range(7000)], minlength=7)
    assert counts.min() > 850


@given(paths)
def test_metrics_identical(path):
    assert CORE.testing.path_length(path) == metrics.path_length(path)
    assert CORE.testing.path_smoothness(path) == metrics.smoothness(path)
    # And against a plain numpy formula (Eq. 3, Eq. 5-6 with the corrected denominator).
    p = np.array(path)
    d = np.diff(p, axis=0)
    assert metrics.path_length(path) == pytest.approx(
        np.sum(np.hypot(d[:, 0], d[:, 1])), rel=1e-12, abs=1e-12
    )
    n = np.hypot(d[:, 0], d[:, 1])
    angles = []
    for i in range(len(d) - 1):
        if n[i] == 0 or n[i + 1] == 0:
            angles.append(0.0)
        else:
            cross = d[i, 0] * d[i + 1, 1] - d[i, 1] * d[i + 1, 0]
            angles.append(math.atan2(abs(cross), float(d[i] @ d[i + 1])))
    # acos is ill-conditioned near 0 and pi (about 1e-8 rad from the last bit), atan2 is not.
    assert metrics.smoothness(path) == pytest.approx(np.mean(angles) if angles else 0.0, abs=1e-7)


def test_smoothness_examples():
    assert metrics.smoothness([(0, 0), (1, 0), (2, 0)]) == 0.0
    assert metrics.smoothness([(0, 0), (1, 0), (1, 1)]) == pytest.approx(math.pi / 2)
    assert metrics.smoothness([(0, 0), (1, 0), (1, 1), (2, 1)]) == pytest.approx(math.pi / 2)


@given(scenarios(), paths)
def test_cost_identical(sc, path):
    core, ref = sc.core_environment(), sc.reference_environment()
    assert core.cost(WEIGHTS, path) == fitness.cost(ref, WEIGHTS, path)


def test_cost_penalises_infeasible_segments():
    sc = gapath_rs.Scenario(
        bounds=(0, 0, 30, 40),
        start=(0, 0),
        goal=(30, 0),
        obstacles=[gapath_rs.Rect((10, 10), (20, 20))],
    )
    env = sc.reference_environment()
    assert fitness.cost(env, (1, 0, 10), [(0, 0), (30, 0)]) == pytest.approx(30 / 50)
    assert fitness.cost(env, (1, 0, 10), [(0, 15), (30, 15)]) == pytest.approx(30 / 50 + 10)


OPERATORS = [
    "random_chromosome",
    "visibility_chromosome",
    "uniform_mutation",
    "repair_genes",
    "obstacle_avoidance",
    "shortest_path_mutation",
    "position_update",
    # Method ours's repairs, detoured by the global roadmap.
    "visibility_chromosome_roadmap",
    "obstacle_avoidance_roadmap",
    "tighten",
    "tighten_roadmap",
]


@pytest.mark.parametrize("name", OPERATORS)
@given(
    sc=scenarios(),
    path=paths,
    key=st.tuples(u64, u64, u64, st.integers(0, 3)),
    rate=st.floats(0, 1),
)
def test_operators_identical(name, sc, path, key, rate):
    assume(free_scenario(sc))
    core, ref = sc.core_environment(), sc.reference_environment()
    path = [sc.start] + path[1:-1] + [sc.goal]
    args = (path, key, list(WEIGHTS), rate, sc.start, sc.goal, 6)
    got = CORE.testing.run_operator(name, core, *args)
    want = REFERENCE.testing.run_operator(name, ref, *args)
    assert got[0] == want[0]
    assert got[1] == want[1]
    assert got[2] == want[2]


def test_operator_properties(paper_example):
    env = paper_example.reference_environment()
    S, T = paper_example.start, paper_example.goal
    for seed in range(10):
        p = operators.visibility_chromosome(env, S, T, 10, rng.Stream(seed, 0, 0, 1))
        assert p[0] == S and p[-1] == T
        assert env.count_infeasible(p) == 0
        q = operators.random_chromosome(env, S, T, 10, rng.Stream(seed, 0, 0, 1))
        assert len(q) == 12 and q[0] == S and q[-1] == T
    c1, c2 = operators.middle_crossover([S, (1, 1), (2, 2), T], [S, (5, 5), T])
    assert c1 == [S, (1, 1), (5, 5), T] and c2 == [S, (2, 2), T]
    order = [2, 0, 1]
    picks = [operators.rank_select(order, rng.Stream(1, 1, k, 2)) for k in range(6000)]
    share = np.bincount(picks, minlength=3) / 6000
    assert share[2] == pytest.approx(3 / 6, abs=0.03) and share[1] == pytest.approx(1 / 6, abs=0.03)


def _same_run(a, b):
    assert a.path.shape == b.path.shape
    assert np.abs(a.path - b.path).max() <= 1e-9
    assert a.generations == b.generations
    assert a.mutations == b.mutations
    assert a.status == b.status
    assert np.array_equal(a.best_history, b.best_history)
    assert np.array_equal(a.mean_history, b.mean_history)
    assert np.array_equal(a.best_length_history, b.best_length_history)
    assert len(a.time_history) == len(b.time_history) == a.generations + 1
    for name in ("length", "smoothness", "total_turning", "max_turn", "travel_time", "cost"):
        assert getattr(a, name) == getattr(b, name), name


SMALL = dict(population_size=12, max_generations=15)


@pytest.mark.parametrize("method", ["proposed", "traditional", "ours"])
@given(sc=scenarios(max_obstacles=5), seed=u64)
def test_whole_runs_identical_on_random_scenarios(method, sc, seed):
    assume(free_scenario(sc))
    _same_run(gapath_rs.plan(sc, method, seed, **SMALL), reference.plan(sc, method, seed, **SMALL))


@pytest.mark.parametrize("family", ["paper", "cluttered", "polygons", "maze"])
@pytest.mark.parametrize("method", ["proposed", "traditional", "ours"])
def test_whole_runs_identical_on_shared_scenarios(family, method):
    for f in scenario_files(family)[::4]:
        sc = gapath_rs.load_scenario(f)
        cfg = dict(population_size=20, max_generations=40)
        _same_run(gapath_rs.plan(sc, method, 3, **cfg), reference.plan(sc, method, 3, **cfg))


@pytest.mark.parametrize("method", ["proposed", "traditional", "ours"])
@given(
    sc=scenarios(max_obstacles=5),
    seed=u64,
    margin=st.sampled_from([0.0, 0.5, 2.0]),
)
def test_runs_with_margins_identical(method, sc, seed, margin):
    cfg = dict(SMALL, safety_margin=margin)
    try:
        a = gapath_rs.plan(sc, method, seed, **cfg)
    except ValueError as e:  # start or goal inside an obstacle or its margin: the same refusal
        with pytest.raises(ValueError) as f:
            reference.plan(sc, method, seed, **cfg)
        assert str(f.value) == str(e)
        return
    _same_run(a, reference.plan(sc, method, seed, **cfg))


def test_default_config_runs_identical(paper_example):
    _same_run(gapath_rs.plan(paper_example, seed=5), reference.plan(paper_example, seed=5))


def test_ours_runs_identical_on_a_dense_scenario():
    # Big blobs: the roadmap seed and the stall stop, on 100 overlapping squares.
    sc = gapath_rs.load_scenario(scenario_files("dense")[10])
    cfg = dict(population_size=10, max_generations=12)
    _same_run(gapath_rs.plan(sc, "ours", 1, **cfg), reference.plan(sc, "ours", 1, **cfg))


def test_ours_runs_are_the_same_from_a_kept_workspace(paper_example):
    """A workspace is built once and kept by the core (its roadmap edges cached across plans):
    plans on it are still the reference's, which builds it afresh each time."""
    ws = gapath_rs.Workspace(paper_example, **SMALL)
    for seed, (s, g) in enumerate([((60, 60), (440, 440)), ((440, 60), (60, 440))] * 2):
        sc = paper_example.with_ends(s, g)
        _same_run(ws.plan(s, g, "ours", seed), reference.plan(sc, "ours", seed, **SMALL))


def test_the_second_seed_is_the_same_from_a_kept_workspace(paper_example):
    """With a preferred clearance (not the paper's: no twin), method ours also seeds the shortest
    path keeping it as a margin, from a second workspace the core builds once and keeps: plans
    on a kept workspace are those of a fresh one's, and the reference refuses it."""
    cfg = dict(SMALL, preferred_clearance=8.0)
    ws = gapath_rs.Workspace(paper_example, **cfg)
    for seed, (s, g) in enumerate([((60, 60), (440, 440)), ((440, 60), (60, 440))] * 2):
        fresh = gapath_rs.plan(paper_example.replace(start=s, goal=g), "ours", seed, **cfg)
        kept = ws.plan(s, g, "ours", seed)
        assert kept.path.tolist() == fresh.path.tolist() and kept.cost == fresh.cost
    with pytest.raises(ValueError, match="reference backend has no preferred clearance"):
        reference.plan(paper_example, "ours", 0, **cfg)
