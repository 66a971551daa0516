"""Rounded inflation: with a robot radius the roadmap goes round the true (rounded) corners of the
inflated obstacles, within its stated error bound of the exact disc-robot shortest path."""

import math

import gapath_rs
import pytest
from gapath_rs.reference.geometry import ROUND_ERR
from gapath_rs.shortest import shortest_path
from scenes import shapely_obstacles

R = 2.0


def disc_shortest_length(sc):
    """The shortest path of a disc robot, judged independently: every obstacle inflated by the
    radius with shapely (round corners as inscribed 64-gons, so never longer than the truth), then
    the exact point-robot visibility graph of gapath_rs.shortest."""
    grown = [s.buffer(sc.robot_radius, quad_segs=16) for s in shapely_obstacles(sc)]
    polys = [gapath_rs.Polygon(list(g.exterior.coords)[:-1]) for g in grown]
    point = gapath_rs.Scenario(sc.bounds, sc.start, sc.goal, polys)
    found = shortest_path(point)
    return None if found is None else found[0]


def squeeze(gap):
    """Two squares touching the bounds, offset diagonally: the only way from the lower right to the
    upper left runs between their corners (50, 50) and (50 + a, 50 + a), a gap of ``gap``."""
    a = gap / math.sqrt(2.0)
    obs = [gapath_rs.Rect((0, 0), (50, 50)), gapath_rs.Rect((50 + a, 50 + a), (100, 100))]
    return gapath_rs.Scenario((0, 0, 100, 100), (90, 10), (10, 90), obs, robot_radius=R)


def test_a_disc_fits_a_diagonal_squeeze_of_2_05_radii():
    sc = squeeze(2.05 * R)
    p = gapath_rs.roadmap_path(sc)
    assert (
        p is not None
    )  # the square-cornered roadmap refused it (its corner node lay in the other square's margin)
    r = gapath_rs.plan(sc, "ours", 0)
    assert r.feasible
    from shapely.geometry import LineString

    line = LineString(r.path)
    assert min(line.distance(s) for s in shapely_obstacles(sc)) >= R - 1e-6
    # A gap narrower than the disc stays closed.
    assert gapath_rs.roadmap_path(squeeze(1.95 * R)) is None
    assert not gapath_rs.plan(squeeze(1.95 * R), "ours", 0, max_generations=20).feasible


SCENES = {
    "squeeze": squeeze(2.05 * R),
    "one square": gapath_rs.Scenario(
        (0, 0, 100, 100), (10, 12), (90, 85), [gapath_rs.Rect((35, 30), (65, 70))], robot_radius=R
    ),
    "corridor": gapath_rs.Scenario(
        (0, 0, 100, 100),
        (10, 50),
        (90, 50),
        [
            gapath_rs.Rect((30, 0), (40, 60)),
            gapath_rs.Rect((60, 40), (70, 100)),
            gapath_rs.Polygon([(45, 70), (55, 65), (52, 90)]),
        ],
        robot_radius=R,
    ),
    "triangles": gapath_rs.Scenario(
        (0, 0, 100, 100),
        (5, 5),
        (95, 90),
        [
            gapath_rs.Polygon([(20, 10), (60, 30), (30, 60)]),
            gapath_rs.Polygon([(55, 50), (90, 60), (70, 80)]),
        ],
        robot_radius=R,
    ),
}


@pytest.mark.parametrize("name", sorted(SCENES))
def test_roadmap_within_its_bound_of_the_disc_shortest_path(name):
    sc = SCENES[name]
    exact = disc_shortest_length(sc)
    p = gapath_rs.roadmap_path(sc)
    assert p is not None and exact is not None
    length = sum(math.dist(a, b) for a, b in zip(p, p[1:]))
    # Never shorter than the truth (beyond the judge's inscribed arcs), at most ROUND_ERR longer.
    assert exact * (1 - 2e-3) <= length <= exact * (1 + ROUND_ERR), (length, exact)
    ref = gapath_rs.reference.roadmap_path(sc)
    assert (ref == p).all()


def corridor_2r(narrowed=0.0):
    """An L-shaped corridor exactly 2r wide for r = 0.5 (one cell of a grid map): along y in
    [4, 5], then up x in [5, 6]; a disc passes touching both walls, as the union predicate allows.
    ``narrowed``: the corridor that much narrower over x in [2, 3]."""
    obs = [
        gapath_rs.Rect((0, 0), (10, 4)),
        gapath_rs.Rect((0, 5), (5, 10)),
        gapath_rs.Rect((6, 4), (10, 10)),
    ]
    if narrowed:
        obs.append(gapath_rs.Rect((2, 5 - narrowed), (3, 5)))
    return gapath_rs.Scenario((0, 0, 10, 10), (0.5, 4.5), (5.5, 9.5), obs, robot_radius=0.5)


@pytest.mark.parametrize("backend", ["core", "reference"])
def test_a_disc_passes_a_corridor_exactly_two_radii_wide(backend):
    from shapely.geometry import LineString, box

    api = gapath_rs if backend == "core" else gapath_rs.reference
    sc = corridor_2r()
    diag = math.hypot(10, 10)
    p = api.roadmap_path(sc)
    assert p is not None  # the corners used to sit 1e-6 of the diagonal inside the other wall
    # Along the corridor, round the corner (5, 5) on a quarter circle of radius r: 9 + pi/4.
    length = sum(math.dist(a, b) for a, b in zip(p, p[1:]))
    assert 9 + math.pi / 4 <= length * (1 + 1e-9) and length <= (9 + math.pi / 4) * (1 + ROUND_ERR)
    r = api.plan(sc, "ours", 0, max_generations=30)
    assert r.feasible
    for path in (p, r.path):
        line = LineString(path)
        # The judge: the disc touches the walls at most (tolerance 1e-9 of the diagonal), ...
        assert min(line.distance(s) for s in shapely_obstacles(sc)) >= 0.5 - 1e-9 * diag
        # ... and stays in the bounds.
        assert box(0.5, 0.5, 9.5, 9.5).buffer(1e-9 * diag).contains(line)
    # A corridor narrower than 2r stays closed.
    assert api.roadmap_path(corridor_2r(narrowed=1e-6)) is None
