"""Rectangular and polygonal footprints, judged by shapely: the footprint placed at densely sampled
poses along each line, arc and turn on the spot, against the obstacles and the bounds."""

import dataclasses
import json
import math

import gapath_rs
import numpy as np
import pytest
import shapely
from footprint_judge import BOUNDS, footprint_hits, placed, random_case, sampled_verdict
from gapath_rs import Footprint, _core
from gapath_rs.backends import REFERENCE
from gapath_rs.params import Drive
from scenes import run_cli, scenario_files, shapely_obstacles
from shapely.geometry import Point, box
from shapely.geometry import Polygon as SPolygon

#: Samples along each motion in the primitive judge.
SAMPLES = 1000


def test_swept_areas_are_exact_by_dense_samples():
    """Never more permissive than the samples (a sampled pose entering an obstacle or leaving the
    bounds is always refused), and never stricter than the samples grown by their spacing."""
    rng = np.random.default_rng(11)
    verdicts = {True: 0, False: 0}
    for case in range(400):
        fp, obstacles, kind, args = random_case(rng, case)
        env = _core.Environment(
            list(BOUNDS), obstacles, 0.0, drive=Drive(footprint=tuple(fp.points))
        )
        free, agreed = sampled_verdict(env, kind, args, fp, obstacles, SAMPLES)
        verdicts[free] += 1
        assert agreed, f"case {case}: free {free}, the samples disagree: {kind} {args} {fp}"
    assert min(verdicts.values()) > 60, verdicts


def corridor(width):
    """An L-shaped corridor `width` m wide: east along the bottom, then north at x = 6."""
    obstacles = [
        gapath_rs.Rect((0.0, width), (6.0 - width, 8.0)),
        gapath_rs.Rect((6.0, 0.0), (8.0, 8.0)),
    ]
    return gapath_rs.Scenario(
        (0, 0, 8, 8), (0.5, width / 2), (6 - width / 2, 6.5), tuple(obstacles), robot_radius=0.2
    )


CAR = Footprint.rect(0.9, 0.62, 0.2)
DRIVE = {"min_turn_radius": 0.5, "start_heading": 0.0, "goal_heading": math.pi / 2}


def no_placement_at_45_degrees(sc, fp):
    """True when no placement of the footprint at heading 45 degrees lies in the free part of the
    corner (shapely, on a 5 mm grid): then no motion at all, forward or back, turns it from east
    to north there, as its heading must pass 45 or 225 degrees (the same rectangles)."""
    free = box(*sc.bounds).difference(shapely.unary_union(shapely_obstacles(sc)))
    xs, ys = np.meshgrid(np.arange(4.0, 6.0, 0.005), np.arange(0.0, 2.0, 0.005))
    poses = np.column_stack((xs.ravel(), ys.ravel(), np.full(xs.size, math.pi / 4)))
    return not shapely.within(placed(fp.points, poses), free).any()


def test_a_car_turns_into_a_1_1_m_aisle_and_not_where_it_cannot():
    found = gapath_rs.plan(corridor(1.1), method="ours", seed=1, footprint=CAR, **DRIVE)
    assert found.smooth.drivable
    assert footprint_hits(corridor(1.1), CAR, found.smooth) == 0
    assert not no_placement_at_45_degrees(corridor(1.1), CAR)
    # With the disc as wide as the car, its paths leave room for the sides: 0.95 m will do.
    tight = dataclasses.replace(corridor(0.95), robot_radius=CAR.half_width)
    r = gapath_rs.plan(tight, method="ours", seed=1, footprint=CAR, **DRIVE)
    assert r.smooth.drivable and footprint_hits(tight, CAR, r.smooth) == 0
    # At 0.7 m the car cannot turn at all, and the plan says so.
    assert no_placement_at_45_degrees(corridor(0.7), CAR)
    narrow = gapath_rs.plan(corridor(0.7), method="ours", seed=1, footprint=CAR, **DRIVE)
    assert not narrow.smooth.feasible and not narrow.smooth.drivable
    # The disc alone drives it, on a path the car cannot follow.
    disc = gapath_rs.plan(corridor(0.7), method="ours", seed=1, **DRIVE)
    assert disc.smooth.drivable
    assert footprint_hits(corridor(0.7), CAR, disc.smooth) > 0


@pytest.mark.parametrize("family", ["cluttered", "polygons"])
def test_plans_with_a_footprint_are_free_by_dense_samples(family):
    fp = Footprint.polygon([(-0.3, -0.25), (0.6, -0.25), (0.8, 0.0), (0.6, 0.25), (-0.3, 0.25)])
    drivable = 0
    for path in scenario_files(family)[:5]:
        sc = gapath_rs.load_scenario(path)
        scale = min(sc.bounds[2] - sc.bounds[0], sc.bounds[3] - sc.bounds[1]) / 40
        f = Footprint.polygon([(x * scale, y * scale) for x, y in fp.points])
        sc = dataclasses.replace(sc, robot_radius=f.inscribed_radius)
        r = gapath_rs.plan(sc, method="ours", seed=3, min_turn_radius=2 * scale, footprint=f)
        if r.smooth.feasible:
            assert footprint_hits(sc, f, r.smooth, step=scale / 200) == 0, path
            drivable += r.smooth.drivable
    assert drivable >= 3


def test_turns_on_the_spot_are_checked_with_the_footprint():
    # In a 1.6 x 1.0 room a 1.4 m robot fits facing east but cannot turn north; a 0.8 m one can.
    long_, short = Footprint.rect(1.4, 0.3, 0.7), Footprint.rect(0.8, 0.3, 0.4)
    for fp, turns in ((long_, False), (short, True)):
        env = _core.Environment([0, 0, 1.6, 1.0], [], 0.0, drive=Drive(footprint=tuple(fp.points)))
        assert env.footprint_line_free((0.8, 0.5), (0.8, 0.5))
        assert env.footprint_turn_free((0.8, 0.5), 0.0, math.pi / 2) is turns
        assert env.footprint_turn_free((0.8, 0.5), 0.0, math.pi) is turns


def test_touching_is_allowed_and_entering_is_not():
    # A 0.62 m wide robot drives along a 0.62 m gap touching both walls, not along a narrower one.
    for gap, free in ((0.62, True), (0.62 - 1e-6, False)):
        walls = [gapath_rs.Rect((0, 0), (10, 1)), gapath_rs.Rect((0, 1 + gap), (10, 3))]
        env = _core.Environment([0, 0, 10, 3], walls, 0.0, drive=Drive(footprint=tuple(CAR.points)))
        y = 1 + gap / 2
        assert env.footprint_line_free((1, y), (9, y)) is free
        assert env.footprint_line_free((5, y), (5, y)) is free


def test_cli_plans_with_a_rectangular_footprint(tmp_path):
    sc = tmp_path / "aisle.json"
    corridor(1.1).save(sc)
    out = tmp_path / "r.json"
    args = [
        "plan",
        str(sc),
        "--method",
        "ours",
        "--min-turn-radius",
        "0.5",
        "--start-heading-deg",
        "0",
        "--goal-heading-deg",
        "90",
        "--footprint",
        "0.9,0.62,0.2",
        "--json",
        str(out),
    ]
    done = run_cli(*args)
    assert done.returncode == 0, done.stderr
    r = json.loads(out.read_text())
    assert r["smooth"]["drivable"] and r["config"]["footprint"]["points"][0] == [-0.2, -0.31]
    bad = run_cli("plan", str(sc), "--footprint", "0.9")
    assert bad.returncode == 2 and "LENGTH,WIDTH" in bad.stderr


def test_footprint_inputs_are_checked():
    with pytest.raises(ValueError, match="footprint.length"):
        Footprint.rect(0.0, 1.0)
    with pytest.raises(TypeError, match="footprint.width"):
        Footprint.rect(1.0, "wide")
    with pytest.raises(ValueError, match="convex"):
        Footprint.polygon([(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)])
    with pytest.raises(ValueError, match="3 to 32"):
        Footprint.polygon([(0, 0), (1, 0)])
    with pytest.raises(ValueError, match=r"footprint\[1\]"):
        Footprint.polygon([(0, 0), (1,), (1, 1)])
    with pytest.raises(ValueError, match="footprint: needs min_turn_radius"):
        gapath_rs.Config(footprint=CAR)
    with pytest.raises(ValueError, match="footprint: a mapping"):
        gapath_rs.Config(min_turn_radius=1.0, footprint={"len": 1})
    with pytest.raises(ValueError, match="min_turn_radius: the reference backend has no drivable"):
        gapath_rs.plan(corridor(1.5), backend=REFERENCE, footprint=CAR, **DRIVE)
    with pytest.raises(ValueError, match="footprint"):
        _core.Environment([0, 0, 1, 1], [], 0.0, drive=Drive(footprint=((0, 0), (1, 0), (2, 0))))
    # A config file's forms.
    cfg = gapath_rs.Config(
        min_turn_radius=1.0, footprint={"length": 0.9, "width": 0.62, "rear_axle_offset": 0.2}
    )
    assert cfg.footprint == CAR
    assert gapath_rs.Config(min_turn_radius=1.0, footprint=CAR.to_dict()).footprint == CAR


def test_footprint_geometry():
    assert CAR.inscribed_radius == pytest.approx(0.2)
    assert CAR.reach == pytest.approx(math.hypot(0.7, 0.31)) and CAR.half_width == 0.31
    clockwise = Footprint.polygon([(0, 0), (0, 1), (1, 1), (1, 0)])
    assert SPolygon(clockwise.points).exterior.is_ccw
    at = CAR.at(1.0, 2.0, math.pi / 2)
    assert SPolygon(at).equals(SPolygon([(1.31, 1.8), (1.31, 2.7), (0.69, 2.7), (0.69, 1.8)]))
    assert Point(1.0, 2.0).within(SPolygon(at))
