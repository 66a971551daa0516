"""Reversing (``reverse=True``): a car backs into a bay and parks beside a kerb. Judged from sampled
poses alone: positions and headings continuous, every step along the heading (forward or back),
turning no tighter than R, the disc and the footprint clear by shapely, the ends the poses asked."""

import json
import math

import gapath_rs
import numpy as np
import pytest
import shapely
from footprint_judge import footprint_hits
from gapath_rs import Footprint, examples
from gapath_rs.backends import REFERENCE
from scenes import run_cli, shapely_obstacles

R = 1.0
CAR = Footprint.rect(0.9, 0.6, 0.3)


def bay():
    """A dead end 1.2 wide and 3 deep, open to the south; the goal deep in it, facing out."""
    return gapath_rs.load_scenario(examples.path("bay.json")), (0.0, -math.pi / 2)


def kerb():
    """A gap 2.2 long between two parked cars along a kerb (y = 1); the goal in the gap, facing
    east as the road does."""
    return gapath_rs.load_scenario(examples.path("kerb.json")), (0.0, 0.0)


def judge(sc, s, headings, footprint=None, step=0.002):
    """What the samples say of a drivable SmoothPath: the number of direction changes they show."""
    rows = s.sample(step)
    xy, h = rows[:, :2], rows[:, 2]
    # The ends are the poses asked for.
    assert np.allclose(xy[0], sc.start, atol=1e-9) and np.allclose(xy[-1], sc.goal, atol=1e-9)
    for want, got in zip(headings, (h[0], h[-1])):
        assert abs(math.remainder(got - want, 2 * math.pi)) < 1e-9
    d = np.diff(xy, axis=0)
    moved = np.hypot(d[:, 0], d[:, 1])
    dh = np.abs(np.remainder(np.diff(h) + math.pi, 2 * math.pi) - math.pi)
    # No turn on the spot, no turn tighter than R: the heading moves at most step / R a step.
    assert np.all(dh <= moved / R * (1 + 1e-6) + 1e-9)
    assert moved.max() <= step * (1 + 1e-9) + 1e-12
    # Every step runs along the heading, forward or backward (the chord of an arc: within half
    # its turn).
    along = (d[:, 0] * np.cos(h[:-1]) + d[:, 1] * np.sin(h[:-1])) / np.maximum(moved, 1e-300)
    live = moved > 1e-12
    assert np.all(np.abs(along[live]) >= np.cos(dh[live] / 2 + 1e-6) - 1e-9)
    sign = np.sign(along[live])
    changes = int(np.count_nonzero(sign[1:] != sign[:-1]))
    # Clear of the obstacles by shapely: the disc, and the footprint where there is one.
    walls = shapely.unary_union(shapely_obstacles(sc))
    assert shapely.distance(walls, shapely.points(xy)).min() >= sc.robot_radius - 1e-7
    if footprint is not None:
        assert footprint_hits(sc, footprint, s, step=0.01) == 0
    return changes


@pytest.mark.parametrize("scene", [bay, kerb])
def test_a_car_reverses_where_forward_cannot(scene):
    sc, (sh, gh) = scene()
    drive = dict(min_turn_radius=R, start_heading=sh, goal_heading=gh)
    forward = gapath_rs.plan(sc, method="ours", seed=0, **drive)
    assert not forward.smooth.drivable
    r = gapath_rs.plan(sc, method="ours", seed=0, reverse=True, **drive)
    s = r.smooth
    assert s.drivable and s.gear_changes >= 1 and s.reverse_length > 0
    assert judge(sc, s, (sh, gh)) == s.gear_changes
    # Its cost: forward length, backward length twice (the default penalty), one R per change.
    lengths = [p[2] * abs(p[4]) if p[0] == "arc" else math.dist(p[1], p[2]) for p in s.pieces]
    assert math.isclose(sum(lengths), s.length, rel_tol=1e-12)
    assert math.isclose(s.reverse_length, sum(L for L, g in zip(lengths, s.gears) if g < 0))
    with_car = gapath_rs.plan(sc, method="ours", seed=0, reverse=True, footprint=CAR, **drive)
    if with_car.smooth.drivable:
        judge(sc, with_car.smooth, (sh, gh), footprint=CAR)
    assert scene is kerb or with_car.smooth.drivable


def test_the_penalty_and_the_shortest_backward_run_are_kept():
    sc, (sh, gh) = bay()
    drive = dict(min_turn_radius=R, start_heading=sh, goal_heading=gh, reverse=True)
    cheap = gapath_rs.plan(sc, method="ours", seed=0, reverse_penalty=1.0, **drive).smooth
    dear = gapath_rs.plan(sc, method="ours", seed=0, reverse_penalty=20.0, **drive).smooth
    assert cheap.drivable and dear.drivable
    assert dear.reverse_length <= cheap.reverse_length + 1e-9
    # Each backward run at least 2.5 long (or none at all).
    s = gapath_rs.plan(sc, method="ours", seed=0, min_reverse_length=2.5, **drive).smooth
    assert all(x >= 2.5 - 1e-9 for x in backward_runs(s))
    too_long = gapath_rs.plan(sc, method="ours", seed=0, min_reverse_length=50.0, **drive).smooth
    assert too_long.reverse_length == 0.0 and not too_long.drivable


def backward_runs(s):
    """The lengths of a SmoothPath's backward runs, from its pieces."""
    runs, run = [], 0.0
    for p, g in zip(s.pieces, s.gears):
        length = p[2] * abs(p[4]) if p[0] == "arc" else math.dist(p[1], p[2])
        if g < 0:
            run += length
        elif run:
            runs.append(run)
            run = 0.0
    return runs + ([run] if run else [])


@pytest.mark.parametrize("least", [0.0, 0.25, 0.5])
@pytest.mark.parametrize("scene", [bay, kerb])
def test_every_seed_drives_with_the_backward_runs_asked(scene, least):
    sc, (sh, gh) = scene()
    drive = dict(min_turn_radius=R, start_heading=sh, goal_heading=gh, reverse=True)
    for seed in range(3):
        s = gapath_rs.plan(sc, method="ours", seed=seed, min_reverse_length=least, **drive).smooth
        assert s.drivable, (seed, s.spot_turns, s.heading_failed)
        assert judge(sc, s, (sh, gh)) == s.gear_changes >= 1
        assert all(x >= least - 1e-9 for x in backward_runs(s))


def test_sampled_poses_face_the_right_way_backward():
    sc, (sh, gh) = bay()
    s = gapath_rs.plan(
        sc,
        method="ours",
        seed=0,
        min_turn_radius=R,
        start_heading=sh,
        goal_heading=gh,
        reverse=True,
    ).smooth
    poses = s.poses(0.01, speed=2.0)  # t, x, y, heading
    assert np.all(np.diff(poses[:, 0]) > 0)
    # The last metre into the bay is driven backward: each step runs against the heading (the
    # car faces south-ish while moving north), and it ends facing south.
    tail = poses[poses[:, 2] > 5.0]
    step = np.diff(tail[:, 1:3], axis=0)
    facing = np.stack([np.cos(tail[:-1, 3]), np.sin(tail[:-1, 3])], axis=1)
    assert np.all(np.einsum("ij,ij->i", step, facing) < 0) and np.all(np.sin(tail[:, 3]) < 0)
    assert np.all(np.diff(tail[:, 2]) > 0)
    assert abs(math.remainder(tail[-1, 3] + math.pi / 2, 2 * math.pi)) < 1e-9
    d = s.to_dict()
    assert d["gear_changes"] == s.gear_changes and {p["gear"] for p in d["pieces"]} == {1, -1}


def test_reversing_inputs_are_checked():
    with pytest.raises(ValueError, match="reverse: needs min_turn_radius"):
        gapath_rs.Config(reverse=True)
    with pytest.raises(ValueError, match="reverse_penalty"):
        gapath_rs.Config(min_turn_radius=1.0, reverse=True, reverse_penalty=0.5)
    with pytest.raises(ValueError, match="min_reverse_length"):
        gapath_rs.Config(min_turn_radius=1.0, reverse=True, min_reverse_length=-1.0)
    with pytest.raises(TypeError, match="reverse"):
        gapath_rs.Config(min_turn_radius=1.0, reverse="yes")
    sc, (sh, gh) = bay()
    with pytest.raises(ValueError, match="min_turn_radius: the reference backend has no drivable"):
        gapath_rs.plan(sc, backend=REFERENCE, min_turn_radius=R, reverse=True)
    assert gapath_rs.Config(min_turn_radius=2.0, reverse=True).reversing() == (2.0, 2.0, 0.0)


def test_cli_reverses_into_the_bay(tmp_path):
    out = tmp_path / "r.json"
    done = run_cli(
        "plan",
        examples.path("bay.json"),
        "--method",
        "ours",
        "--min-turn-radius",
        "1",
        "--start-heading-deg",
        "0",
        "--goal-heading-deg",
        "-90",
        "--reverse",
        "--json",
        str(out),
    )
    assert done.returncode == 0, done.stderr
    r = json.loads(out.read_text())
    assert r["smooth"]["drivable"] and r["config"]["reverse"] is True
    back = sum(
        math.dist(p["a"], p["b"]) if p["type"] == "line" else p["radius"] * abs(p["sweep"])
        for p in r["smooth"]["pieces"]
        if p["gear"] < 0
    )
    assert f"1 gear change, {back:.6g} units driven backward" in done.stdout
    assert "drivable" in done.stdout
