"""Bad input: a clear ValueError/TypeError naming the field; never a panic, a crash or a hang."""

import json
import math

import gapath_rs
import gapath_rs.reference as reference
import pytest

R = gapath_rs.Rect
OK = dict(bounds=(0, 0, 100, 100), start=(5, 5), goal=(95, 95))


@pytest.mark.parametrize(
    "kwargs, exc, match",
    [
        (dict(OK, start=(math.nan, 5)), ValueError, r"start\[0\]: must be finite"),
        (dict(OK, goal=(5, math.inf)), ValueError, r"goal\[1\]: must be finite"),
        (dict(OK, start=(-5, 5)), ValueError, "start: .* outside the bounds"),
        (dict(OK, goal=(50, 150)), ValueError, "goal: .* outside the bounds"),
        (dict(OK, bounds=(0, 0, -1, 100)), ValueError, "bounds: need xmax > xmin"),
        (dict(OK, bounds=(0, 0, 100)), ValueError, "bounds: expected"),
        (dict(OK, robot_radius=-1), ValueError, "robot_radius: must be >= 0"),
        (dict(OK, start="ab"), TypeError, "start: expected"),
        (
            dict(OK, obstacles=[{"type": "blob"}]),
            ValueError,
            r"obstacles\[0\].type: unknown obstacle type",
        ),
    ],
)
def test_bad_scenarios(kwargs, exc, match):
    with pytest.raises(exc, match=match):
        gapath_rs.Scenario(**kwargs)


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: gapath_rs.Polygon([(0, 0), (1, 1)]), "at least 3 points"),
        (lambda: gapath_rs.Polygon([(0, 0), (1, 1), (1, 0), (0, 1)]), "self-intersecting"),
        (lambda: gapath_rs.Polygon([(0, 0), (1, 0), (2, 0)]), "zero area"),
        (lambda: gapath_rs.Polygon([(0, 0), (1, 0), (1, 0), (0, 1)]), "repeated"),
        (lambda: R((0, 0), (0, 5)), "non-positive size"),
        (lambda: R((3, 3), (1, 5)), "non-positive size"),
        (lambda: gapath_rs.Circle((0, 0), 0), "radius: must be positive"),
        (lambda: gapath_rs.Circle((0, 0), -2), "radius: must be positive"),
        (lambda: gapath_rs.Circle((math.nan, 0), 2), "finite"),
    ],
)
def test_bad_obstacles(make, match):
    with pytest.raises(ValueError, match=match):
        make()


@pytest.mark.parametrize("planner", [gapath_rs.plan, reference.plan])
def test_endpoint_inside_obstacle(planner):
    sc = gapath_rs.Scenario(**OK, obstacles=[R((0, 0), (10, 10))])
    with pytest.raises(
        ValueError, match=r"start: \(5, 5\) lies inside obstacle 0 \(robot radius 0\)"
    ):
        planner(sc)
    sc = gapath_rs.Scenario(**OK, obstacles=[R((90, 90), (99, 99))], robot_radius=0.0)
    with pytest.raises(ValueError, match="goal: .* inside obstacle 0"):
        planner(sc)
    # With a robot radius, a start 2 units from a square is inside for r = 3.
    sc = gapath_rs.Scenario(**OK, obstacles=[R((7, 0), (20, 20))], robot_radius=3.0)
    with pytest.raises(ValueError, match="start: .* inside obstacle 0"):
        planner(sc)


@pytest.mark.parametrize("planner", [gapath_rs.plan, reference.plan])
@pytest.mark.parametrize(
    "kwargs, exc, match",
    [
        (dict(population_size=1), ValueError, "population_size: must be at least 2"),
        (dict(population_size=2.5), TypeError, "population_size: expected an integer"),
        (dict(population_size=-3), ValueError, "population_size"),
        (dict(crossover_rate=1.5), ValueError, "crossover_rate: must be a probability"),
        (dict(mutation_rate=math.nan), ValueError, "mutation_rate: must be finite"),
        (dict(weights=(1, 2)), ValueError, "weights: expected 3 or 4 numbers"),
        (dict(weights=(1, -2, 3)), ValueError, "weights: must be >= 0"),
        (dict(time_limit_s=0), ValueError, "time_limit_s: must be positive"),
        (dict(max_generations=True), TypeError, "max_generations: expected an integer"),
        (dict(method="genetic"), ValueError, "method: unknown method 'genetic'"),
        (dict(seed=-1), ValueError, r"seed: must be in \[0, 2\*\*64\)"),
        (dict(seed="x"), TypeError, "seed: expected an integer"),
        (dict(bogus=1), TypeError, "unknown config option 'bogus'"),
    ],
)
def test_bad_config(planner, kwargs, exc, match):
    sc = gapath_rs.Scenario(**OK)
    with pytest.raises(exc, match=match):
        planner(sc, **kwargs)


def test_bad_scenario_argument():
    with pytest.raises(TypeError, match="scenario: expected a gapath_rs.Scenario"):
        gapath_rs.plan({"bounds": [0, 0, 1, 1]})


def test_core_validates_on_its_own():
    from types import SimpleNamespace

    from gapath_rs.backends import CORE

    _core = CORE.core
    # Objects that skip the Python-side checks: the core reads obstacles and config by attribute.
    bow = SimpleNamespace(points=[(0, 0), (1, 1), (1, 0), (0, 1)])
    with pytest.raises(ValueError, match=r"obstacles\[0\] \(polygon\): polygon: self-intersecting"):
        _core.Environment([0, 0, 10, 10], [bow], 0.0)
    with pytest.raises(ValueError, match="bounds: must be finite"):
        _core.Environment([0, 0, math.nan, 10], [], 0.0)
    with pytest.raises(ValueError, match="robot_radius"):
        _core.Environment([0, 0, 10, 10], [], -1.0)
    env = _core.Environment([0, 0, 10, 10], [], 0.0)
    with pytest.raises(ValueError, match="population_size"):
        bad = SimpleNamespace(**{**gapath_rs.Config().to_dict(), "population_size": 1})
        _core.plan(env, (1, 1), (9, 9), "proposed", 0, bad)
    with pytest.raises(ValueError, match='unknown method "fastest"'):
        _core.plan(env, (1, 1), (9, 9), "fastest", 0, gapath_rs.Config())
    with pytest.raises(ValueError, match="obstacle index 3 out of range"):
        env.detour((1, 1), (2, 2), 3)


@pytest.mark.parametrize(
    "content, match",
    [
        ("{not json", r"malformed JSON at line 1"),
        ("[1, 2]", "expected a JSON object"),
        (json.dumps({"bounds": [0, 0, 10, 10], "start": [1, 1]}), "goal: missing"),
        (
            json.dumps({**OK, "obstacles": [{"type": "rect", "min": [1, 1]}]}),
            r"obstacles\[0\].max: missing",
        ),
        (
            json.dumps(
                {**OK, "obstacles": [{"type": "circle", "center": [1, 1], "radius": "big"}]}
            ),
            r"obstacles\[0\].radius: expected a number",
        ),
        (
            json.dumps({**OK, "obstacles": [{"type": "polygon", "points": [[0, 0], [1, 1]]}]}),
            r"obstacles\[0\].polygon: needs at least 3",
        ),
        (json.dumps({**OK, "obstacles": {"a": 1}}), "obstacles: expected a list"),
    ],
)
def test_malformed_files(tmp_path, content, match):
    p = tmp_path / "bad.json"
    p.write_text(content)
    with pytest.raises(ValueError, match=match) as e:
        gapath_rs.load_scenario(p)
    assert str(p) in str(e.value)


def test_missing_file(tmp_path):
    with pytest.raises(ValueError, match="nope.json: cannot read"):
        gapath_rs.load_scenario(tmp_path / "nope.json")


@pytest.mark.parametrize("planner", [gapath_rs.plan, reference.plan])
def test_messages_name_the_file_and_carry_no_float_noise(tmp_path, planner):
    # 604 * 0.05 is 30.200000000000003 in floats: a message says 30.2, and names the file.
    f = tmp_path / "inside.json"
    sc = gapath_rs.Scenario(
        bounds=(0, 0, 604 * 0.05, 10),
        start=(0.1 + 0.2, 5),
        goal=(29, 5),
        obstacles=[R((0, 0), (1, 10))],
    )
    sc.save(f)
    loaded = gapath_rs.load_scenario(f)
    with pytest.raises(ValueError) as e:
        planner(loaded)
    assert str(e.value) == f"{f}: start: (0.3, 5) lies inside obstacle 0 (robot radius 0)"
    with pytest.raises(
        ValueError,
        match=r"inside\.json: goal: \(29\.9, 5\) is outside the bounds \[0, 0, 30\.2, 10\] \(robot radius 0\.5\)",
    ):
        loaded.with_ends(start=(2, 5), goal=(29.9, 5)).replace(robot_radius=0.5)
    # Built in code: no file to name.
    with pytest.raises(ValueError, match=r"^start: \(0\.3, 5\) lies inside"):
        planner(sc)
