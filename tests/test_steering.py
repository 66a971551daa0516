"""Steering functions (gapath_rs.steering): Dubins and Reeds-Shepp paths judged by their own
sampled poses (every row reached with a curvature of at most 1/R, moving along its heading or
against it in reverse, the last the goal pose) and by OMPL's state spaces (lengths to 1e-9)."""

import math

import numpy as np
import pytest
from gapath_rs import steering


def random_pairs(n, seed, side=10.0):
    rng = np.random.default_rng(seed)
    starts = np.column_stack(
        [rng.uniform(0, side, n), rng.uniform(0, side, n), rng.uniform(-np.pi, np.pi, n)]
    )
    goals = np.column_stack(
        [rng.uniform(0, side, n), rng.uniform(0, side, n), rng.uniform(-np.pi, np.pi, n)]
    )
    return starts, goals


def judge(rows, start, goal, radius, forward_only):
    """The sampled poses of a car: each step turns no more than a radius-R arc over its chord
    allows, moves along the heading (or against it in reverse), and the last row is the goal."""
    assert np.allclose(rows[0, :3], [start[0], start[1], math.remainder(start[2], 2 * math.pi)])
    assert (rows[-1, :2] == goal[:2]).all()
    assert math.remainder(rows[-1, 2] - goal[2], 2 * math.pi) == pytest.approx(0, abs=1e-12)
    if forward_only:
        assert (rows[:, 3] == 1).all()
    d = np.diff(rows[:, :2], axis=0)
    chord = np.hypot(d[:, 0], d[:, 1])
    turn = np.abs(np.angle(np.exp(1j * np.diff(rows[:, 2]))))
    most = 2 * np.arcsin(np.minimum(1.0, chord / (2 * radius)))
    assert (turn <= most + 1e-7).all(), "a step turns tighter than the radius allows"
    assert ((chord > 0) | (turn > 0)).all(), "a repeated row"
    # The chord of an arc or line points along the mean heading, flipped when reversing.
    mid = rows[:-1, 2] + 0.5 * np.angle(np.exp(1j * np.diff(rows[:, 2])))
    gear = rows[1:, 3]
    along = (d[:, 0] * np.cos(mid) + d[:, 1] * np.sin(mid)) * gear
    moving = chord > 1e-9
    assert (along[moving] >= chord[moving] * (1 - 1e-6)).all(), "a step moves across its heading"


@pytest.mark.parametrize("kind", steering.KINDS)
def test_paths_are_drivable_and_end_at_the_goal_pose(kind):
    starts, goals = random_pairs(300, 1)
    for a, b in zip(starts, goals):
        for radius in (0.5, 2.0):
            p = getattr(steering, kind)(a, b, radius)
            rows = p.sample(0.05)
            judge(rows, a, b, radius, forward_only=kind == "dubins")
            drove = np.hypot(*np.diff(rows[:, :2], axis=0).T).sum()
            assert drove <= p.length * (1 + 1e-9)  # chords are no longer than what they cut
            assert p.length == pytest.approx(sum(abs(d) for _, d in p.segments), rel=1e-12)
            assert p.gear_changes == sum(c != n for c, n in zip(rows[:-1, 3], rows[1:, 3]))


def test_reversing_is_never_longer_and_helps_beside_the_start():
    starts, goals = random_pairs(2000, 2)
    d = steering.lengths("dubins", starts, goals, 1.0)
    rs = steering.lengths("reeds_shepp", starts, goals, 1.0)
    assert (rs <= d * (1 + 1e-12)).all()
    line = np.hypot(*(goals[:, :2] - starts[:, :2]).T)
    assert (rs >= line * (1 - 1e-12)).all()
    for k in range(0, 2000, 97):  # the batch gives what one call gives
        assert rs[k] == steering.reeds_shepp(starts[k], goals[k], 1.0).length
    # Parked beside, the same heading: a car that may reverse takes a short S-bend backward.
    beside = steering.reeds_shepp((0, 0, 0), (0, 0.5, 0), 1.0)
    assert (
        beside.gear_changes >= 1
        and beside.length < 0.5 * steering.dubins((0, 0, 0), (0, 0.5, 0), 1.0).length
    )


def test_known_cases():
    # A quarter circle: one left arc; a U-turn on the spot is two quarter arcs for Reeds-Shepp.
    q = steering.dubins((0, 0, 0), (2, 2, math.pi / 2), 2.0)
    assert q.word == "L" and q.length == pytest.approx(math.pi)
    assert steering.dubins((0, 0, 0), (5, 0, 0), 1.0).length == pytest.approx(5.0)
    back = steering.reeds_shepp((0, 0, 0), (-5, 0, 0), 1.0)
    assert back.word == "S-" and back.length == pytest.approx(5.0)
    same = steering.reeds_shepp((1, 2, 0.3), (1, 2, 0.3), 1.0)
    assert same.length == 0 and len(same.sample(0.1)) == 1


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="radius"):
        steering.dubins((0, 0, 0), (1, 1, 0), 0.0)
    with pytest.raises(ValueError, match=r"start\[2\]: 90 rad is more than a full turn"):
        steering.reeds_shepp((0, 0, 90), (1, 1, 0), 1.0)
    with pytest.raises(ValueError, match="goal: expected"):
        steering.dubins((0, 0, 0), (1, 1), 1.0)
    with pytest.raises(ValueError, match="step"):
        steering.dubins((0, 0, 0), (1, 1, 0), 1.0).sample(0)
    with pytest.raises(ValueError, match="kind"):
        steering.lengths("car", np.zeros((1, 3)), np.zeros((1, 3)), 1.0)
    with pytest.raises(ValueError, match="goals"):
        steering.lengths("dubins", np.zeros((2, 3)), np.zeros((2, 2)), 1.0)


def ompl_lengths(kind, starts, goals, radius):
    ob = pytest.importorskip("ompl.base")
    space = ob.DubinsStateSpace(radius) if kind == "dubins" else ob.ReedsSheppStateSpace(radius)
    a, b = space.allocState(), space.allocState()
    out = np.empty(len(starts))
    for k, (s, g) in enumerate(zip(starts, goals)):
        a.setX(s[0]), a.setY(s[1]), a.setYaw(s[2])
        b.setX(g[0]), b.setY(g[1]), b.setYaw(g[2])
        out[k] = space.distance(a, b)
    return out


@pytest.mark.parametrize("kind", steering.KINDS)
def test_lengths_agree_with_ompl(kind):
    starts, goals = random_pairs(20_000, 3)
    ours = steering.lengths(kind, starts, goals, 1.5)
    theirs = ompl_lengths(kind, starts, goals, 1.5)
    rel = np.abs(ours - theirs) / np.maximum(theirs, 1.0)
    assert rel.max() <= 1e-9, (rel.max(), int(rel.argmax()))
