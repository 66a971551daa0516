"""The seam between the public API and its two implementations (gapath_rs.backends)."""

import subprocess
import sys

import gapath_rs
import gapath_rs.reference as reference
import numpy as np
import pytest
from gapath_rs.backends import CORE, NO_TIME, REFERENCE, core_of
from hypothesis import given
from hypothesis import strategies as st
from scenes import EXAMPLES, ROOT, coord, obstacles, shapely_obstacles
from shapely.geometry import LineString
from shapely.geometry import Point as SPoint

SMALL = dict(population_size=12, max_generations=8)


def test_the_api_is_bound_to_each_backend(paper_example):
    for method in ("traditional", "proposed", "ours"):
        a = gapath_rs.plan(paper_example, method, 4, backend=REFERENCE, **SMALL)
        b = reference.plan(paper_example, method, 4, **SMALL)
        assert np.array_equal(a.path, b.path) and a.best_history.tolist() == b.best_history.tolist()
    p = gapath_rs.roadmap_path(paper_example, backend=REFERENCE)
    assert np.array_equal(p, reference.roadmap_path(paper_example))
    assert reference.BACKEND is REFERENCE
    assert reference.Planner(paper_example).backend is REFERENCE


def test_a_bad_backend_is_named():
    sc = gapath_rs.load_scenario(EXAMPLES / "paper_n5.json")
    for call in (
        lambda: gapath_rs.plan(sc, backend="rust"),
        lambda: gapath_rs.plan_many([sc], backend=None),
        lambda: gapath_rs.Planner(sc, backend=object()),
        lambda: gapath_rs.simulate(sc, backend="reference"),
    ):
        with pytest.raises(
            TypeError, match="backend: expected gapath_rs.backends.CORE or REFERENCE"
        ):
            call()


def test_population_stays_in_the_core_between_replans(paper_example):
    pl = gapath_rs.Planner(paper_example, seed=2, **SMALL)
    pl.plan()
    assert type(pl.population) is CORE.core.Population and len(pl.population) == 12
    ref = reference.Planner(paper_example, seed=2, **SMALL)
    ref.plan()
    moved = (paper_example.start[0] + 1.0, paper_example.start[1])
    a, b = pl.replan(start=moved), ref.replan(start=moved)
    assert np.array_equal(a.path, b.path) and a.cost == b.cost


def test_the_compiled_path_imports_no_reference_algorithm():
    # plan, plan_many, roadmap_path, Planner and simulate on the core, in a fresh interpreter.
    code = f"""
import sys, gapath_rs
sc = gapath_rs.load_scenario({str(EXAMPLES / "crossing.json")!r})
st = sc.at_time(0.0)
gapath_rs.plan(st, max_generations=3); gapath_rs.plan_many([st], max_generations=3)
gapath_rs.roadmap_path(st); gapath_rs.Planner(st, max_generations=3).plan()
gapath_rs.simulate(sc, horizon=1.0, max_generations=3)
print(sorted(m for m in sys.modules if m.startswith("gapath_rs.reference")))
poly = gapath_rs.Polygon([(10, 10), (20, 10), (15, 18)])
gapath_rs.plan(st.replace(obstacles=(*st.obstacles, poly)), max_generations=3)
print(sorted(m for m in sys.modules if m.startswith("gapath_rs.reference")))
"""
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True
    )
    lines = out.stdout.strip().splitlines()
    assert lines[0] == "[]", out.stdout + out.stderr
    # A polygon is validated (simple, not self-intersecting) by the core too.
    assert lines[1] == "[]", out.stdout


@given(
    obstacle=obstacles(),
    velocity=st.tuples(st.floats(-20, 20), st.floats(-20, 20)),
    a=st.tuples(coord, coord),
    b=st.tuples(coord, coord),
    span=st.floats(0, 2),
    radius=st.floats(0, 3),
)
def test_swept_clearance_is_the_closest_approach(obstacle, velocity, a, b, span, radius):
    """The robot's disc moving a -> b while the obstacle moves at ``velocity`` for ``span`` s: in
    the obstacle's frame the robot runs the segment a -> b - velocity * span, so the clearance is
    shapely's distance from that segment to the obstacle (a circle's in closed form) less the
    radius; the reference backend has no moving obstacles."""
    got = CORE.swept_clearance(obstacle, velocity, a, b, span, radius)
    end = (b[0] - velocity[0] * span, b[1] - velocity[1] * span)
    seg = SPoint(a) if a == end else LineString([a, end])
    if isinstance(obstacle, gapath_rs.Circle):
        d = max(seg.distance(SPoint(obstacle.center)) - obstacle.radius, 0.0)
    else:
        sc = gapath_rs.Scenario((-1e3, -1e3, 1e3, 1e3), (0, 0), (1, 1), [obstacle])
        d = seg.distance(shapely_obstacles(sc)[0])
    assert got == pytest.approx(d - radius, abs=1e-9 * (1 + abs(d)))
    with pytest.raises(ValueError, match="reference backend has no moving obstacles"):
        core_of(REFERENCE, NO_TIME).swept_clearance(obstacle, velocity, a, b, span, radius)
