"""Fuzz targets shared by tests/test_fuzz.py (a short campaign in CI) and benches/fuzz.py (the long
one): each takes one input and must either return or raise ValueError / TypeError, never anything
else (a panic would be a RuntimeError, a crash would kill the process)."""

import json
import math
import os
import tempfile
from types import SimpleNamespace

import gapath_rs
from gapath_rs import maps
from hypothesis import strategies as st

ACCEPTED = (ValueError, TypeError)


def _with_file(data: bytes, suffix: str, load):
    fd, path = tempfile.mkstemp(suffix=suffix)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        return load(path)
    finally:
        os.unlink(path)


def scenario_file(data: bytes):
    return _with_file(data, ".json", gapath_rs.load_scenario)


def movingai_map(data: bytes):
    return _with_file(data, ".map", maps.load_movingai_map)


def scen_file(data: bytes):
    return _with_file(data, ".scen", maps.read_scen)


def pgm_file(data: bytes):
    return _with_file(data, ".pgm", maps.read_pgm)


def scenario_dict(d):
    sc = gapath_rs.Scenario.from_dict(d)
    # A scenario that is accepted must plan or refuse cleanly, quickly.
    try:
        gapath_rs.plan(sc, population_size=4, max_generations=2, time_limit_s=1.0)
    except ACCEPTED:
        pass
    return sc


def config_dict(d):
    return gapath_rs.Config.resolve(d)


def _obstacle(kind, vals):
    # Points as tuples: what the core reads (a list would only test the conversion's refusal).
    if kind == "rect":
        return SimpleNamespace(min=tuple(vals[0:2]), max=tuple(vals[2:4]))
    if kind == "circle":
        return SimpleNamespace(center=tuple(vals[0:2]), radius=vals[2])
    return SimpleNamespace(points=[tuple(vals[i : i + 2]) for i in range(0, 6, 2)])


def core_environment(args):
    """The compiled core alone, with the Python checks bypassed (objects read by attribute)."""
    from gapath_rs.backends import CORE

    bounds, shapes, radius, segments = args
    obstacles = []
    for kind, vals in shapes:
        obstacles.append(_obstacle(kind, vals))
    env = CORE.core.Environment(bounds, obstacles, radius)
    # Every corner's edges at once, or a part of them (the rings' shadows; a limit that passes).
    try:
        env.prepare_roadmap(0.05)
    except TimeoutError:
        pass
    for a, b in segments:
        env.segment_free(a, b)
        env.clearance([a, b])
        try:
            env.check_endpoint(a, "start")
            env.check_endpoint(b, "goal")
        except ValueError:
            continue
        env.roadmap_path(a, b)
    return env


def core_planning(args):
    """The core's planning entry points on one environment, Python checks bypassed: a plan (any
    method, planned in time or not, with or without a turning radius), time_path, timed_replan,
    smooth and the swept tests, with whatever numbers the strategy gives."""
    from gapath_rs.backends import CORE
    from gapath_rs.params import Drive, Mover, Pace, Traffic

    core = CORE.core
    shapes, radius, (s, g), movers, method, seed, turn, timed, t0, speed = args
    obstacles = [_obstacle(k, v) for k, v in shapes]
    ms = [(_obstacle(k, v), vel, app, dis) for (k, v), vel, app, dis in movers]
    pace = Pace(t0, speed, 0.1, 2.0)
    traffic = Traffic(tuple(Mover(*m) for m in ms), pace)
    env = core.Environment(
        [0.0, 0.0, 100.0, 100.0],
        obstacles,
        radius,
        0.0,
        0.0,
        Drive(turn),
        traffic if timed else None,
    )
    cfg = gapath_rs.Config(population_size=4, max_generations=2, time_limit_s=1.0)
    for call in (
        lambda: core.plan(env, s, g, method, seed, cfg),
        lambda: core.time_path(env, traffic, [s, g], 3, seed),
        lambda: core.timed_replan(env, traffic, s, g, 0.5, 2.0, [[s, g]]),
        lambda: core.smooth(env, [s, (50.0, 50.0), g], Drive(1.0 if turn <= 0 else turn)),
        lambda: [
            core.swept_blocks(m[0], m[1], s, g, 1.0, radius, 1e-9) for m in ms if m[1] is not None
        ],
    ):
        try:
            call()
        except ACCEPTED:
            pass
    return env


# Strategies -------------------------------------------------------------------------------------

json_leaf = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**30), 10**30),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=8),
)
json_value = st.recursive(
    json_leaf,
    lambda inner: st.one_of(
        st.lists(inner, max_size=5), st.dictionaries(st.text(max_size=6), inner, max_size=5)
    ),
    max_leaves=20,
)
point = st.lists(st.one_of(st.floats(-5, 105), json_leaf), min_size=0, max_size=3)
obstacle = st.fixed_dictionaries(
    {"type": st.sampled_from(["rect", "circle", "polygon", "blob", 3])},
    optional={
        "min": point,
        "max": point,
        "center": point,
        "radius": st.one_of(st.floats(-5, 50), json_leaf),
        "points": st.lists(point, max_size=6),
        "velocity": point,
        "appears_at": json_leaf,
    },
)
scenario_like = st.fixed_dictionaries(
    {},
    optional={
        "bounds": st.one_of(st.just([0, 0, 100, 100]), st.lists(json_leaf, max_size=5)),
        "start": st.one_of(st.just([5, 5]), point, json_value),
        "goal": st.one_of(st.just([95, 95]), point),
        "obstacles": st.one_of(st.lists(obstacle, max_size=4), json_value),
        "robot_radius": st.one_of(st.floats(-1, 10), json_leaf),
        "name": json_leaf,
        "reference": json_value,
        "extra": json_leaf,
    },
)
config_like = st.dictionaries(
    st.sampled_from(
        [
            "population_size",
            "max_generations",
            "crossover_rate",
            "mutation_rate",
            "n_waypoints",
            "weights",
            "time_limit_s",
            "stop_tolerance",
            "safety_margin",
            "preferred_clearance",
            "max_speed",
            "max_turn_rate",
            "max_memory_bytes",
            "nonsense",
        ]
    ),
    json_value,
    max_size=4,
)
anyf = st.floats(allow_nan=True, allow_infinity=True) | st.floats(-10, 110)
core_args = st.tuples(
    st.lists(anyf, min_size=4, max_size=4),
    st.lists(
        st.tuples(
            st.sampled_from(["rect", "circle", "polygon"]), st.lists(anyf, min_size=6, max_size=6)
        ),
        max_size=4,
    ),
    st.floats(allow_nan=True, allow_infinity=True) | st.floats(0, 3),
    st.lists(st.tuples(st.tuples(anyf, anyf), st.tuples(anyf, anyf)), max_size=3),
)


_pt = st.tuples(anyf, anyf)
_raw_shape = st.tuples(
    st.sampled_from(["rect", "circle", "polygon"]), st.lists(anyf, min_size=6, max_size=6)
)
# Mostly shapes the core accepts, so that the planning calls behind the constructor are reached.
_valid_shape = st.builds(
    lambda kind, x, y, w, h, v: (kind, [x, y, x + w, y + h, x + v, y + h + w]),
    st.sampled_from(["rect", "circle", "polygon"]),
    st.floats(0, 100),
    st.floats(0, 100),
    st.floats(0.5, 30),
    st.floats(0.5, 30),
    st.floats(-20, 20),
)
_shape = st.one_of(_valid_shape, _valid_shape, _raw_shape)
planning_args = st.tuples(
    st.lists(_shape, max_size=4),
    st.floats(allow_nan=True, allow_infinity=True) | st.floats(0, 3),
    st.tuples(_pt, _pt),
    st.lists(
        st.tuples(
            _shape,
            _pt,
            st.none() | st.floats(allow_nan=True),
            st.none() | st.floats(allow_nan=True),
        ),
        max_size=3,
    ),
    st.sampled_from(["proposed", "traditional", "ours"]),
    st.integers(0, 2**64 - 1),
    st.just(0.0) | st.just(0.0) | st.floats(allow_nan=True, allow_infinity=True) | st.floats(0, 10),
    st.booleans(),
    anyf,
    st.floats(allow_nan=True, allow_infinity=True) | st.floats(0.1, 50),
)


def timed_touching(args):
    """Planning in time among walls of touching grid-snapped pieces (static, moving together or
    alone, appearing): every schedule found never enters the union of what is there at any
    instant (the dense judge of tests/helpers.py)."""
    from helpers import crosses_a_wall

    pieces, pts, speed = args
    obstacles = [gapath_rs.Rect(lo, hi, **motion) for lo, hi, motion in pieces]
    sc = gapath_rs.Scenario((0, 0, 100, 100), pts[0], pts[-1], obstacles)
    t = gapath_rs.time_path(sc, pts, speed, max_wait=5.0, wait_step=0.25)
    assert t is None or not crosses_a_wall(sc, t, step=0.05), (pieces, pts, speed)


def smoothing_headings(args):
    """Smoothing with both headings, one or none, among obstacles: a path reported drivable is
    G1 and leaves and reaches the headings given (positions judged densely)."""
    from helpers import g1_by_positions

    boxes, pts, r, sh, gh = args
    obstacles = [gapath_rs.Rect((x, y), (x + w, y + h)) for x, y, w, h in boxes]
    sc = gapath_rs.Scenario((0, 0, 100, 100), pts[0], pts[-1], obstacles)
    s = gapath_rs.smooth(sc, pts, r, start_heading=sh, goal_heading=gh)
    if s.drivable:
        assert g1_by_positions(s, sh, gh, 0.002 * r), (boxes, pts, r, sh, gh)


_motion = st.one_of(
    st.just({}),
    st.sampled_from([(0.0, 1.0), (0.0, -1.0), (1.0, 0.0), (-2.0, 0.0)]).map(
        lambda v: {"velocity": v}
    ),
    st.sampled_from([0.0, 1.0, 3.0]).map(lambda t: {"appears_at": t}),
)
_lattice = st.integers(0, 10).map(lambda k: 10.0 * k)


@st.composite
def _wall(draw):
    x = draw(st.sampled_from([30.0, 40.0, 50.0, 60.0]))
    cuts = sorted(set(draw(st.lists(st.integers(1, 9), min_size=1, max_size=4))))
    ys = [0.0] + [10.0 * c for c in cuts] + [100.0]
    shared = draw(_motion)
    pieces = [
        ((x, lo), (x + 10.0, hi), shared if draw(st.booleans()) else draw(_motion))
        for lo, hi in zip(ys, ys[1:])
    ]
    pts = [(10.0, draw(_lattice))]
    for _ in range(draw(st.integers(0, 2))):
        pts.append((draw(st.sampled_from([x, x + 5.0, x + 10.0])), draw(_lattice)))
    pts.append((90.0, draw(_lattice)))
    return pieces, pts, draw(st.floats(2.0, 20.0))


_heading = st.none() | st.floats(-math.pi, math.pi)
smoothing_args = st.tuples(
    st.lists(
        st.tuples(st.floats(5, 80), st.floats(5, 80), st.floats(1, 15), st.floats(1, 15)),
        max_size=3,
    ),
    st.lists(st.tuples(st.floats(1, 99), st.floats(1, 99)), min_size=2, max_size=4),
    st.floats(1.0, 15.0),
    _heading,
    _heading,
)


def text_bytes(header: bytes):
    """Bytes near a format: its header, then mutated text."""
    return st.builds(
        lambda h, body: h + body,
        st.sampled_from([header, b"", header[: len(header) // 2]]),
        st.binary(max_size=200) | st.text(max_size=200).map(lambda t: t.encode("utf-8", "replace")),
    )


TARGETS = {
    "scenario_file": (
        scenario_file,
        st.one_of(
            st.binary(max_size=300),
            scenario_like.map(lambda d: json.dumps(d, allow_nan=True).encode()),
        ),
    ),
    "movingai_map": (movingai_map, text_bytes(b"type octile\nheight 4\nwidth 4\nmap\n")),
    "scen_file": (scen_file, text_bytes(b"version 1\n0\tm.map\t4\t4\t0.5\t0.5\t3.5\t3.5\t4.2\n")),
    "pgm_file": (pgm_file, text_bytes(b"P5\n4 4\n255\n")),
    "scenario_dict": (scenario_dict, scenario_like),
    "config_dict": (config_dict, config_like),
    "core_environment": (core_environment, core_args),
    "core_planning": (core_planning, planning_args),
    "timed_touching": (timed_touching, _wall()),
    "smoothing_headings": (smoothing_headings, smoothing_args),
}


def check(target, value):
    """Run one input: returns normally when the target behaved (a result or an accepted error)."""
    f, _ = TARGETS[target]
    try:
        f(value)
    except ACCEPTED:
        pass
    except (KeyboardInterrupt, SystemExit):
        raise
    except BaseException as e:  # a panic (pyo3's PanicException is a BaseException), a bug
        raise AssertionError(f"{target}: {type(e).__name__}: {e}") from None


__all__ = ["TARGETS", "check", "math"]
