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


def core_environment(args):
    """The compiled core alone, with the Python checks bypassed (objects read by attribute)."""
    from gapath_rs.backends import CORE

    bounds, shapes, radius, segments = args
    obstacles = []
    for kind, vals in shapes:
        if kind == "rect":
            obstacles.append(SimpleNamespace(min=vals[0:2], max=vals[2:4]))
        elif kind == "circle":
            obstacles.append(SimpleNamespace(center=vals[0:2], radius=vals[2]))
        else:
            obstacles.append(
                SimpleNamespace(points=[tuple(vals[i : i + 2]) for i in range(0, 6, 2)])
            )
    env = CORE.core.Environment(bounds, obstacles, radius)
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
