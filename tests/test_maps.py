"""Map loaders on the shared real maps and on small hand-written ones; plans checked against the cell
grid itself (shapely), independently of the merged rectangles."""

import json

import gapath_rs
import numpy as np
import pytest
from gapath_rs import maps
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scenes import SHARED, run_cli
from shapely.geometry import LineString, Point, box
from shapely.ops import unary_union

MOVINGAI = SHARED / "maps" / "movingai"
ROS = SHARED / "maps" / "ros"


def rasterize(grid):
    """The cells covered by the merged rectangles, rebuilt from the rectangles' world boxes."""
    out = np.zeros(grid.occupied.shape, dtype=int)
    for o in grid.obstacles:
        if o.max[0] - o.min[0] < grid.resolution / 2:
            continue  # a pinch plug, not cells
        r0, c0 = grid.cell_of(
            (o.min[0] + 1e-9, o.max[1] - 1e-9)
            if not grid.y_down
            else (o.min[0] + 1e-9, o.min[1] + 1e-9)
        )
        r1, c1 = grid.cell_of(
            (o.max[0] - 1e-9, o.min[1] + 1e-9)
            if not grid.y_down
            else (o.max[0] - 1e-9, o.max[1] - 1e-9)
        )
        out[r0 : r1 + 1, c0 : c1 + 1] += 1
    return out


@given(arrays(bool, st.tuples(st.integers(1, 12), st.integers(1, 12))))
def test_merged_rectangles_cover_exactly_the_occupied_cells(occ):
    rects = maps.merge_cells(occ)
    cover = np.zeros(occ.shape, dtype=int)
    for r0, c0, r1, c1 in rects:
        assert r0 < r1 and c0 < c1
        cover[r0:r1, c0:c1] += 1
    assert np.array_equal(cover, occ.astype(int))  # no cell lost, none added, none twice


def cell_union(grid):
    cells = []
    for r, c in zip(*np.nonzero(grid.occupied)):
        o = grid.cell_box(r, c, r + 1, c + 1)
        cells.append(box(o.min[0], o.min[1], o.max[0], o.max[1]))
    return unary_union(cells)


def pinch_points(grid):
    """Corners where two blocked cells touch diagonally with both other cells free: no passage there."""
    occ = grid.occupied
    pts = []
    for r in range(occ.shape[0] - 1):
        for c in range(occ.shape[1] - 1):
            q = occ[r : r + 2, c : c + 2]
            if (q[0, 0] and q[1, 1] and not q[0, 1] and not q[1, 0]) or (
                q[0, 1] and q[1, 0] and not q[0, 0] and not q[1, 1]
            ):
                o = grid.cell_box(r + 1, c + 1, r + 2, c + 2)
                pts.append(o.min if grid.y_down else (o.min[0], o.max[1]))
    return pts


def test_movingai_arena_loads_and_merges():
    grid = maps.load_movingai_map(MOVINGAI / "arena.map")
    assert grid.occupied.shape == (49, 49) and grid.bounds == (0, 0, 49, 49)
    assert 0 < len(grid.obstacles) < grid.occupied.sum() / 3
    assert np.array_equal(rasterize(grid), grid.occupied.astype(int))


def test_arena_queries_feasible_on_the_grid_and_near_optimal():
    scs = maps.load_movingai(MOVINGAI / "arena.map", MOVINGAI / "arena.map.scen")
    queries = json.loads((MOVINGAI / "arena.anyangle.json").read_text())["queries"]
    assert len(scs) == len(queries) == 160
    grid = maps.load_movingai_map(MOVINGAI / "arena.map")
    blocked = cell_union(grid).buffer(-1e-6)
    pinches = pinch_points(grid)
    results = gapath_rs.plan_many(scs, seeds=0)
    ratios = []
    for sc, q, r in zip(scs, queries, results):
        assert sc.start == tuple(q["start"]) and sc.goal == tuple(q["goal"])
        assert r.feasible, sc.name
        line = LineString(r.path) if len(r.path) > 1 and r.length > 0 else None
        if line is not None:
            assert not line.intersects(blocked), sc.name
            assert all(
                line.distance(Point(p)) > 1e-7 for p in pinches if p not in (sc.start, sc.goal)
            ), sc.name
        if q["length"] > 0:
            ratios.append(r.length / q["length"])
            assert r.length >= q["length"] * (
                1 - 1e-4
            )  # never shorter than the exact length (5 digits)
    assert np.median(ratios) <= 1.02


def test_arena_roadmap_is_exact_and_ours_within_one_percent():
    # Starts and goals sit on cell corners, on obstacle boundaries: the tangent rule's slack matters.
    scs = maps.load_movingai(MOVINGAI / "arena.map", MOVINGAI / "arena.map.scen")
    queries = json.loads((MOVINGAI / "arena.anyangle.json").read_text())["queries"]
    for sc, q, r in zip(scs, queries, gapath_rs.plan_many(scs, method="ours", seeds=0)):
        inner = sc.core_environment().roadmap_path(sc.start, sc.goal)
        path = np.array([sc.start] + inner + [sc.goal])
        length = float(np.sum(np.hypot(*np.diff(path, axis=0).T)))
        assert length == pytest.approx(q["length"], rel=1e-4, abs=1e-4), sc.name
        assert r.feasible and r.length <= 1.01 * q["length"] + 1e-9, sc.name


@given(arrays(bool, st.tuples(st.integers(2, 10), st.integers(2, 10))))
def test_pinch_points_match_the_2x2_rule(occ):
    grid = maps.OccupancyMap(
        occupied=occ,
        bounds=(0.0, 0.0, float(occ.shape[1]), float(occ.shape[0])),
        resolution=1.0,
        y_down=True,
        source="test",
    )
    assert [tuple(p) for p in pinch_points(grid)] == [
        (float(c), float(r)) for r, c in maps.pinch_points(occ)
    ]
    plugs = [o for o in grid.obstacles if o.max[0] - o.min[0] < 0.5]
    assert len(plugs) == len(maps.pinch_points(occ))


@pytest.mark.parametrize("method", ["proposed", "ours"])
def test_no_passage_through_a_diagonal_pinch(tmp_path, method):
    # Cells (0, 0) and (1, 1) touch at the point (1, 1); the straight line (0, 2) -> (2, 0) runs
    # exactly through it. The way round, along cell (1, 1)'s free sides, is 4 long.
    p = write_map(tmp_path, "type octile\nheight 4\nwidth 4\nmap\n@...\n.@..\n....\n....\n")
    grid = maps.load_movingai_map(p)
    assert maps.pinch_points(grid.occupied) == [(1, 1)]
    sc = grid.scenario((0.0, 2.0), (2.0, 0.0))
    for path in (gapath_rs.plan(sc, method=method, seed=0).path, gapath_rs.roadmap_path(sc)):
        line = LineString(path)
        assert line.distance(Point(1.0, 1.0)) > 1e-7
        assert line.length >= 4.0 - 1e-6
        assert not line.intersects(cell_union(grid).buffer(-1e-6))


def test_ros_depot_loads_with_few_rectangles_and_plans_with_clearance():
    grid = maps.load_ros_map(ROS / "depot.yaml")
    h, w = grid.occupied.shape
    assert (h, w) == (307, 604)
    assert grid.bounds == pytest.approx((0.0, 0.0, 604 * 0.05, 307 * 0.05))
    assert 100 < len(grid.obstacles) < 3000
    assert np.array_equal(rasterize(grid), grid.occupied.astype(int))
    sc = grid.scenario((3.3, 0.7), (29.65, 14.5), robot_radius=0.2)
    r = gapath_rs.plan(sc, seed=0)
    assert r.feasible
    d = LineString(r.path).distance(cell_union(grid))
    assert d >= 0.2 - 1e-6  # the disc keeps clear of every occupied cell
    assert r.clearance == pytest.approx(d - 0.2, abs=1e-6)


def write_map(tmp_path, text, name="m.map"):
    p = tmp_path / name
    p.write_text(text)
    return p


@pytest.mark.parametrize(
    "text, match",
    [
        ("type octile\nheight 2\nmap\n..\n..\n", "header: missing 'width'"),
        ("type octile\nheight 2\nwidth x\nmap\n..\n..\n", "height and width must be integers"),
        ("type octile\nheight 2\nwidth 2\nmap\n..\n", "expected 2 grid rows"),
        ("type octile\nheight 2\nwidth 2\nmap\n..\n...\n", "line 6: expected 2 cells"),
        (
            "type octile\nheight 2\nwidth 2\nmap\n..\n.x\n",
            "line 6, column 2: unknown cell character 'x'",
        ),
        ("tipe octile\nheight 2\nwidth 2\nmap\n..\n..\n", "line 1: expected a header line"),
        ("type octile\nheight 2\nwidth 2\n", "missing the 'map' line"),
    ],
)
def test_bad_movingai_maps(tmp_path, text, match):
    p = write_map(tmp_path, text)
    with pytest.raises(ValueError, match=match) as e:
        maps.load_movingai_map(p)
    assert str(p) in str(e.value)


def test_small_movingai_map_and_scen(tmp_path):
    p = write_map(tmp_path, "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n..T.\n")
    grid = maps.load_movingai_map(p)
    assert grid.occupied.tolist() == [
        [False] * 4,
        [False, True, True, False],
        [False, False, True, False],
    ]
    scen = tmp_path / "m.map.scen"
    scen.write_text("version 1\n0\tm.map\t4\t3\t0\t0\t4\t3\t5.0\n")
    (sc,) = maps.load_movingai(p, scen)
    assert (
        sc.start == (0.0, 0.0)
        and sc.goal == (4.0, 3.0)
        and sc.reference["grid_optimal_length"] == 5.0
    )
    bad = tmp_path / "bad.scen"
    bad.write_text("version 1\n0\tm.map\t4\t3\t0\t0\n")
    with pytest.raises(ValueError, match="line 2: expected 9 tab-separated fields"):
        maps.load_movingai(p, bad)
    bad.write_text("version 1\n0\tm.map\t5\t3\t0\t0\t4\t3\t5.0\n")
    with pytest.raises(ValueError, match="query 0: map size 5x3 differs"):
        maps.load_movingai(p, bad)


def write_ros(tmp_path, yaml_text, pixels=None, fmt="P5"):
    if pixels is not None:
        h, w = pixels.shape
        if fmt == "P5":
            (tmp_path / "m.pgm").write_bytes(
                f"P5\n# comment\n{w} {h}\n255\n".encode() + pixels.astype(np.uint8).tobytes()
            )
        elif fmt == "P2":
            body = "\n".join(" ".join(str(int(v)) for v in row) for row in pixels)
            (tmp_path / "m.pgm").write_text(f"P2\n{w} {h}\n255\n{body}\n")
        else:
            from PIL import Image

            Image.fromarray(pixels.astype(np.uint8)).save(tmp_path / "m.png")
    y = tmp_path / "m.yaml"
    y.write_text(yaml_text)
    return y


PIX = np.array([[254, 0, 205], [254, 254, 0]])  # free, occupied, unknown / free, free, occupied
YAML = "image: {img}\nresolution: 0.5\norigin: [1.0, 2.0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"


@pytest.mark.parametrize("fmt, img", [("P5", "m.pgm"), ("P2", "m.pgm"), ("PNG", "m.png")])
def test_small_ros_maps(tmp_path, fmt, img):
    y = write_ros(tmp_path, YAML.format(img=img), PIX, fmt)
    g = maps.load_ros_map(y)
    assert g.occupied.tolist() == [[False, True, True], [False, False, True]]
    assert maps.load_ros_map(y, unknown_is_free=True).occupied.tolist() == [
        [False, True, False],
        [False, False, True],
    ]
    assert g.bounds == (1.0, 2.0, 2.5, 3.0)
    # The first row is the top: pixel (0, 1) covers x in [1.5, 2], y in [2.5, 3].
    assert g.cell_box(0, 1, 1, 2) == gapath_rs.Rect((1.5, 2.5), (2.0, 3.0))
    neg = write_ros(tmp_path, YAML.format(img=img).replace("negate: 0", "negate: 1"))
    assert maps.load_ros_map(neg).occupied.tolist() == [[True, False, True], [True, True, False]]


@pytest.mark.parametrize(
    "yaml_text, match",
    [
        ("image: nope.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n", "image: file not found"),
        ("image: m.pgm\norigin: [0, 0, 0]\n", "resolution: missing"),
        (
            "image: m.pgm\nresolution: -1\norigin: [0, 0, 0]\n",
            "resolution: must be a positive number",
        ),
        ("image: m.pgm\nresolution: 0.5\norigin: [0, 0]\n", r"origin: expected \[x, y, yaw\]"),
        (
            "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\noccupied_thresh: 1.5\n",
            "occupied_thresh: must be in",
        ),
        (
            "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\noccupied_thresh: 0.1\nfree_thresh: 0.5\n",
            "free_thresh .* must not exceed",
        ),
        (
            "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nmode: fancy\n",
            "mode: must be trinary, scale or raw",
        ),
        ("image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0.3]\n", "rotated map"),
        ("image: [m.pgm\n", "malformed YAML"),
        # A billion-laughs alias bomb in the one field a string is read from: refused unexpanded.
        (
            "a: &a [x, x, x, x, x, x, x, x, x]\n"
            + "".join(
                f"{q}: &{q} [" + ", ".join(["*" + p] * 9) + "]\n"
                for p, q in zip("abcdefgh", "bcdefghi")
            )
            + "image: *i\nresolution: 0.5\norigin: [0, 0, 0]\n",
            r"image: expected a file name, got \[\[",
        ),
        (
            "image: m.pgm\nresolution: 1" + "0" * 400 + "\norigin: [0, 0, 0]\n",
            "resolution: must be",
        ),
        ("image: m.pgm\nresolution: 0.5\norigin: [1" + "0" * 400 + ", 0, 0]\n", "origin: expected"),
    ],
)
def test_bad_ros_maps(tmp_path, yaml_text, match):
    y = write_ros(tmp_path, yaml_text, PIX)
    with pytest.raises(ValueError, match=match) as e:
        maps.load_ros_map(y)
    assert str(y) in str(e.value)


def test_bad_pgm(tmp_path):
    (tmp_path / "m.pgm").write_bytes(b"P5\n3 2\n255\n\x00\x00")
    y = write_ros(tmp_path, YAML.format(img="m.pgm"))
    with pytest.raises(ValueError, match="m.pgm: expected 3x2 pixels"):
        maps.load_ros_map(y)
    (tmp_path / "m.pgm").write_bytes(b"P6\n3 2\n255\n")
    with pytest.raises(ValueError, match="not a PGM image"):
        maps.load_ros_map(y)


def test_cli_on_maps(tmp_path):
    out = tmp_path / "r.json"
    p = run_cli(
        "plan", "--scen", str(MOVINGAI / "arena.map.scen"), "--query", "42", "--json", str(out)
    )
    assert p.returncode == 0, p.stderr
    assert json.loads(out.read_text())["feasible"]
    png = tmp_path / "d.png"
    p = run_cli(
        "plan",
        "--map",
        str(ROS / "depot.yaml"),
        "--start",
        "3.3",
        "0.7",
        "--goal",
        "29.65",
        "14.5",
        "--robot-radius",
        "0.2",
        "--plot",
        str(png),
    )
    assert p.returncode == 0, p.stderr
    assert "radius 0.2 m" in p.stdout and png.stat().st_size > 10_000
    p = run_cli("plan", "--scen", str(MOVINGAI / "arena.map.scen"), "--query", "999")
    assert p.returncode == 2 and "out of range" in p.stderr


def test_plain_image_maps_and_images_mistaken_for_movingai_maps(tmp_path):
    from PIL import Image

    Image.fromarray(PIX.astype(np.uint8)).save(tmp_path / "m.png")
    g = maps.load_image_map(tmp_path / "m.png", 0.5, origin=(1.0, 2.0))
    # The same cells as the ROS map with these fields (unknown is blocked).
    assert g.occupied.tolist() == [[False, True, True], [False, False, True]]
    assert g.bounds == (1.0, 2.0, 2.5, 3.0) and g.unit == "m"
    with pytest.raises(ValueError, match=r"m\.png: resolution: must be a positive number"):
        maps.load_image_map(tmp_path / "m.png", -1.0)
    with pytest.raises(ValueError, match=r"m\.png: this is a PNG image, not a MovingAI \.map"):
        maps.load_movingai_map(tmp_path / "m.png")
    big = np.full((20, 40), 254, dtype=np.uint8)
    big[:, 20] = 0  # a wall with a gap at the bottom row
    big[19, 20] = 254
    Image.fromarray(big).save(tmp_path / "wall.png")
    args = [
        "plan",
        "--map",
        str(tmp_path / "wall.png"),
        "--start",
        "0.5",
        "0.5",
        "--goal",
        "3.5",
        "1.5",
    ]
    p = run_cli(*args, "--resolution", "0.1", "--origin", "0", "0")
    assert p.returncode == 0, p.stderr
    assert "feasible     True" in p.stdout and " m  (" not in p.stdout.split("length")[1][:3]
    assert "length" in p.stdout and "m\n" in p.stdout.split("length", 1)[1]
    p = run_cli(*args)
    assert p.returncode == 2 and "this is a PNG image" in p.stderr and "--resolution" in p.stderr
    p = run_cli(*args, "--origin", "1", "1")
    assert p.returncode == 2 and "--origin needs --resolution" in p.stderr
