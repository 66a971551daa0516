"""Scenarios: bounds, start, goal, obstacles and robot radius; the JSON format of FORMAT.md.

All lengths are workspace units (the paper's pixels). Every field is checked when a Scenario is
built; errors name the field. The values given are copied, never modified.
"""

from __future__ import annotations

import bisect
import copy
import functools
import json
import math
import os
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union, cast

from ._check import real
from ._files import read_text
from ._text import num as _num
from ._text import point as _pt
from ._text import short_repr as _short
from .backends import CORE, REFERENCE

Point = Tuple[float, float]
#: The top-level fields of a scenario file (FORMAT.md).
_FIELDS = ("name", "bounds", "start", "goal", "robot_radius", "obstacles", "reference")


_number = real


def _polygon_problem(pts: Sequence[Point]) -> Optional[str]:
    """What is wrong with a polygon's points, or None: the core's check (its edge sweep, GIL
    released)."""
    from . import _core  # lazily: the scenario module loads before the extension is needed

    return _core.polygon_problem(list(pts))


def _point(value: Any, where: str) -> Point:
    if isinstance(value, (str, bytes, Mapping)) or not hasattr(value, "__len__"):
        raise TypeError(f"{where}: expected [x, y], got {type(value).__name__} {_short(value)}")
    if len(value) != 2:
        raise ValueError(f"{where}: expected 2 coordinates [x, y], got {len(value)}")
    return (_number(value[0], f"{where}[0]"), _number(value[1], f"{where}[1]"))


def _name(value: Any) -> str:
    """A scenario's ``name``: a string (TypeError otherwise)."""
    if not isinstance(value, str):
        raise TypeError(f"name: expected a string, got {type(value).__name__}")
    return value


def _reference(value: Any) -> Optional[Dict[str, Any]]:
    """A scenario's ``reference`` (FORMAT.md), copied and checked; None stays None."""
    if value is None:
        return None
    if not isinstance(value, Mapping):
        raise TypeError(f"reference: expected an object, got {_short(value)}")
    ref = dict(value)
    if "shortest_length" in ref:
        sl = _number(ref["shortest_length"], "reference.shortest_length")
        if sl < 0.0:
            raise ValueError(f"reference.shortest_length: must be >= 0, got {sl}")
    return ref


#: What a trajectory's obstacle does before its first and after its last point: ``"stay"`` there
#: or be ``"absent"``.
PRESENCE = ("stay", "absent")


def _trajectory(value: Any) -> Tuple[Tuple[float, float, float], ...]:
    """A trajectory's rows (t, x, y), checked: at least two, finite, times strictly increasing."""
    if isinstance(value, (str, bytes, Mapping)) or not hasattr(value, "__len__"):
        raise TypeError(f"trajectory: expected rows [t, x, y], got {_short(value)}")
    rows: List[Tuple[float, float, float]] = []
    for i, row in enumerate(value):
        if isinstance(row, (str, bytes, Mapping)) or not hasattr(row, "__len__") or len(row) != 3:
            raise ValueError(f"trajectory[{i}]: expected [t, x, y], got {_short(row)}")
        t, x, y = (_number(v, f"trajectory[{i}][{k}]") for k, v in enumerate(row))
        rows.append((t, x, y))
    if len(rows) < 2:
        raise ValueError(f"trajectory: needs at least 2 points [t, x, y], got {len(rows)}")
    for i in range(1, len(rows)):
        if not rows[i][0] > rows[i - 1][0]:
            raise ValueError(
                f"trajectory[{i}]: times must increase, got {_num(rows[i][0])} after"
                f" {_num(rows[i - 1][0])}"
            )
    return tuple(rows)


class _Motion:
    """Optional motion of an obstacle, one of two kinds:

    - ``velocity`` (units per second) and a presence window [``appears_at``, ``disappears_at``)
      in seconds (None: always);
    - a piecewise-linear ``trajectory`` of rows (t, x, y) (seconds, units; a list or an (n, 3)
      array, times increasing): the obstacle as given is where it is at the first row's time and
      moves with the point (x, y) at constant velocity between rows, so (x, y) may be any point
      of it (a disc's centre, a corner). ``before`` and ``after`` say what it does before the
      first and after the last row: ``"stay"`` there (the default) or be ``"absent"``.
    """

    velocity: Point
    appears_at: Optional[float]
    disappears_at: Optional[float]
    trajectory: Optional[Tuple[Tuple[float, float, float], ...]]
    before: str
    after: str

    def _check_motion(self) -> None:
        object.__setattr__(self, "velocity", _point(self.velocity, "velocity"))
        for name in ("appears_at", "disappears_at"):
            v = getattr(self, name)
            if v is not None:
                object.__setattr__(self, name, _number(v, name))
        if (
            self.appears_at is not None
            and self.disappears_at is not None
            and self.disappears_at <= self.appears_at
        ):
            raise ValueError(
                f"disappears_at: {self.disappears_at} must be after appears_at {self.appears_at}"
            )
        for name in ("before", "after"):
            if getattr(self, name) not in PRESENCE:
                raise ValueError(
                    f"{name}: expected 'stay' or 'absent', got {_short(getattr(self, name))}"
                )
        if self.trajectory is None:
            if (self.before, self.after) != ("stay", "stay"):
                raise ValueError("before/after: only an obstacle with a trajectory has them")
            return
        object.__setattr__(self, "trajectory", _trajectory(self.trajectory))
        if (
            self.velocity != (0.0, 0.0)
            or self.appears_at is not None
            or self.disappears_at is not None
        ):
            raise ValueError(
                "trajectory: give either a trajectory or velocity/appears_at/disappears_at, not both"
            )

    @property
    def moving(self) -> bool:
        return (
            self.velocity != (0.0, 0.0)
            or self.appears_at is not None
            or self.disappears_at is not None
            or self.trajectory is not None
        )

    def present(self, t: float) -> bool:
        """Is the obstacle there at time t (seconds)?"""
        tr = self.trajectory
        if tr is not None:
            return (t >= tr[0][0] or self.before == "stay") and (
                t < tr[-1][0] or self.after == "stay"
            )
        return (self.appears_at is None or t >= self.appears_at) and (
            self.disappears_at is None or t < self.disappears_at
        )

    def offset(self, t: float) -> Point:
        """How far the obstacle has moved from where it is given by time t (units)."""
        tr = self.trajectory
        if tr is None:
            return (self.velocity[0] * t, self.velocity[1] * t)
        x0, y0 = tr[0][1], tr[0][2]
        if t <= tr[0][0]:
            return (0.0, 0.0)
        if t >= tr[-1][0]:
            return (tr[-1][1] - x0, tr[-1][2] - y0)
        k = bisect.bisect_right(tr, (t, math.inf, math.inf)) - 1  # rows order by time first
        (ta, xa, ya), (tb, xb, yb) = tr[k], tr[k + 1]
        f = (t - ta) / (tb - ta)
        return (xa + (xb - xa) * f - x0, ya + (yb - ya) * f - y0)

    def moved(self, t: float) -> "Obstacle":
        """The static obstacle where this one is at time t."""
        return self.shifted(*self.offset(t))

    def shifted(self, dx: float, dy: float) -> "Obstacle":
        raise NotImplementedError  # each shape says how it moves

    def pieces(self) -> List[Tuple["Obstacle", Point, Optional[float], Optional[float]]]:
        """The motion as constant-velocity pieces: (static obstacle at time 0, velocity,
        appears_at, disappears_at) each, the windows [appears_at, disappears_at) in seconds
        (None: unbounded). A trajectory gives one per row pair, plus one standing still before
        the first row and one after the last when the obstacle stays there."""
        tr = self.trajectory
        if tr is None:  # the obstacle itself: the cores read its shape, not its motion
            return [(cast("Obstacle", self), self.velocity, self.appears_at, self.disappears_at)]
        x0, y0 = tr[0][1], tr[0][2]
        out: List[Tuple[Obstacle, Point, Optional[float], Optional[float]]] = []
        if self.before == "stay":
            out.append((self.shifted(0.0, 0.0), (0.0, 0.0), None, tr[0][0]))
        for (ta, xa, ya), (tb, xb, yb) in zip(tr, tr[1:]):
            v = ((xb - xa) / (tb - ta), (yb - ya) / (tb - ta))
            out.append((self.shifted(xa - x0 - v[0] * ta, ya - y0 - v[1] * ta), v, ta, tb))
        if self.after == "stay":
            end = (tr[-1][1] - x0, tr[-1][2] - y0)
            out.append((self.shifted(*end), (0.0, 0.0), tr[-1][0], None))
        return out

    def _motion_dict(self) -> Dict[str, Any]:
        d: Dict[str, Any] = {}
        if self.velocity != (0.0, 0.0):
            d["velocity"] = list(self.velocity)
        if self.appears_at is not None:
            d["appears_at"] = self.appears_at
        if self.disappears_at is not None:
            d["disappears_at"] = self.disappears_at
        if self.trajectory is not None:
            d["trajectory"] = [list(r) for r in self.trajectory]
            for name in ("before", "after"):
                if getattr(self, name) != "stay":
                    d[name] = getattr(self, name)
        return d


@dataclass(frozen=True)
class Rect(_Motion):
    """Axis-aligned rectangle from ``min`` (lower-left) to ``max`` (upper-right) corner."""

    min: Point
    max: Point
    velocity: Point = (0.0, 0.0)
    appears_at: Optional[float] = None
    disappears_at: Optional[float] = None
    trajectory: Optional[Tuple[Tuple[float, float, float], ...]] = None
    before: str = "stay"
    after: str = "stay"

    def __post_init__(self) -> None:
        lo = _point(self.min, "min")
        hi = _point(self.max, "max")
        if not (hi[0] > lo[0] and hi[1] > lo[1]):
            raise ValueError(
                f"rect: max {list(hi)} must exceed min {list(lo)} in x and y (non-positive size)"
            )
        object.__setattr__(self, "min", lo)
        object.__setattr__(self, "max", hi)
        self._check_motion()

    def shifted(self, dx: float, dy: float) -> "Rect":
        """The static rectangle moved by (dx, dy)."""
        return Rect((self.min[0] + dx, self.min[1] + dy), (self.max[0] + dx, self.max[1] + dy))

    def to_dict(self) -> Dict[str, Any]:
        return {"type": "rect", "min": list(self.min), "max": list(self.max), **self._motion_dict()}


@dataclass(frozen=True)
class Circle(_Motion):
    """Disc of ``radius`` around ``center``."""

    center: Point
    radius: float
    velocity: Point = (0.0, 0.0)
    appears_at: Optional[float] = None
    disappears_at: Optional[float] = None
    trajectory: Optional[Tuple[Tuple[float, float, float], ...]] = None
    before: str = "stay"
    after: str = "stay"

    def __post_init__(self) -> None:
        c = _point(self.center, "center")
        r = _number(self.radius, "radius")
        if r <= 0.0:
            raise ValueError(f"radius: must be positive, got {r}")
        object.__setattr__(self, "center", c)
        object.__setattr__(self, "radius", r)
        self._check_motion()

    def shifted(self, dx: float, dy: float) -> "Circle":
        """The static disc moved by (dx, dy)."""
        return Circle((self.center[0] + dx, self.center[1] + dy), self.radius)

    def to_dict(self) -> Dict[str, Any]:
        return {
            "type": "circle",
            "center": list(self.center),
            "radius": self.radius,
            **self._motion_dict(),
        }


@dataclass(frozen=True)
class Polygon(_Motion):
    """Simple polygon (convex or not), its points in either orientation, not repeated at the end."""

    points: Tuple[Point, ...]
    velocity: Point = (0.0, 0.0)
    appears_at: Optional[float] = None
    disappears_at: Optional[float] = None
    trajectory: Optional[Tuple[Tuple[float, float, float], ...]] = None
    before: str = "stay"
    after: str = "stay"

    def __post_init__(self) -> None:
        if isinstance(self.points, (str, bytes)) or not hasattr(self.points, "__len__"):
            raise TypeError(f"points: expected a list of [x, y], got {_short(self.points)}")
        pts = tuple(_point(p, f"points[{i}]") for i, p in enumerate(self.points))
        problem = _polygon_problem(pts)
        if problem is not None:
            raise ValueError(f"polygon: {problem}")
        object.__setattr__(self, "points", pts)
        self._check_motion()

    def shifted(self, dx: float, dy: float) -> "Polygon":
        """The static polygon moved by (dx, dy)."""
        return Polygon(tuple((x + dx, y + dy) for x, y in self.points))

    def to_dict(self) -> Dict[str, Any]:
        return {"type": "polygon", "points": [list(p) for p in self.points], **self._motion_dict()}


Obstacle = Union[Rect, Circle, Polygon]


def obstacle_from_dict(d: Any, where: str) -> Obstacle:
    """An obstacle from its JSON object; errors name ``where`` and the field."""
    if not isinstance(d, Mapping):
        raise TypeError(f"{where}: expected an object, got {_short(d)}")
    kind = d.get("type")
    keys = {"rect": ("min", "max"), "circle": ("center", "radius"), "polygon": ("points",)}
    if kind not in keys:
        raise ValueError(
            f"{where}.type: unknown obstacle type {_short(kind)}; expected 'rect', 'circle' or 'polygon'"
        )
    extra = set(d) - set(keys[kind]) - {"type"}
    motion_keys = ("velocity", "appears_at", "disappears_at", "trajectory", "before", "after")
    motion = {k: d[k] for k in motion_keys if k in d}
    allowed_extra = {*motion_keys, "name", "id"}
    if extra - allowed_extra:
        raise ValueError(f"{where}: unknown field(s) {sorted(extra - allowed_extra)} for a {kind}")
    for k in keys[kind]:
        if k not in d:
            raise ValueError(f"{where}.{k}: missing")
    try:
        if kind == "rect":
            return Rect(d["min"], d["max"], **motion)
        if kind == "circle":
            return Circle(d["center"], d["radius"], **motion)
        return Polygon(d["points"], **motion)
    except (TypeError, ValueError) as e:
        raise type(e)(f"{where}.{e}") from None


class Family:
    """The identity a scenario shares with its ``with_ends`` copies: the backends cache its
    environments under it (held weakly: they go with the last scenario of the family)."""

    __slots__ = ("__weakref__",)


@dataclass(frozen=True, repr=False)
class Scenario:
    """A planning problem. ``bounds`` is [xmin, ymin, xmax, ymax]; ``start``/``goal`` are the robot's
    centre; ``robot_radius`` (>= 0) the clearance every path keeps; ``reference`` the optional exact
    shortest path of FORMAT.md (``shortest_length``, ``shortest_path``, ``solver``). Frozen:
    ``replace`` makes a changed copy, ``with_ends`` one that shares the prepared environments."""

    bounds: Tuple[float, float, float, float]
    start: Point
    goal: Point
    obstacles: Tuple[Obstacle, ...] = ()
    robot_radius: float = 0.0
    name: str = ""
    reference: Optional[Dict[str, Any]] = None
    #: The file the scenario was read from ("" when built in code): errors found when planning
    #: (a start inside an obstacle) name it. Copies made by ``replace`` keep it.
    source: str = field(default="", init=False, repr=False, compare=False)
    #: The preferred clearance (workspace units) the scenario's occupancy map asks for: the
    #: default ``preferred_clearance`` of a plan on it (``Config.resolve_for``); 0 for others.
    map_clearance: float = field(default=0.0, init=False, repr=False, compare=False)
    #: The unit of its coordinates, for figures and reports: 'cells' or 'm' on maps.
    unit: str = field(default="units", init=False, repr=False, compare=False)
    #: Shared with the copies ``with_ends`` makes (their environments are the same); the
    #: backends key their caches of prepared environments by it.
    family: Family = field(default_factory=Family, init=False, repr=False, compare=False)
    #: How many obstacles move, appear or disappear (counted once: a map has thousands, and
    #: every plan asks).
    movers: int = field(default=0, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        b = self.bounds
        if isinstance(b, (str, bytes)) or not hasattr(b, "__len__") or len(b) != 4:
            raise ValueError(f"bounds: expected [xmin, ymin, xmax, ymax], got {_short(b)}")
        bounds = tuple(_number(v, f"bounds[{i}]") for i, v in enumerate(b))
        if not (bounds[2] > bounds[0] and bounds[3] > bounds[1]):
            raise ValueError(f"bounds: need xmax > xmin and ymax > ymin, got {list(bounds)}")
        set_ = functools.partial(object.__setattr__, self)  # frozen: set once, here
        set_("bounds", bounds)
        set_("start", _point(self.start, "start"))
        set_("goal", _point(self.goal, "goal"))
        set_("robot_radius", _number(self.robot_radius, "robot_radius"))
        if self.robot_radius < 0.0:
            raise ValueError(f"robot_radius: must be >= 0, got {self.robot_radius}")
        obs = []
        for i, o in enumerate(self.obstacles):
            if isinstance(o, (Rect, Circle, Polygon)):
                obs.append(o)
            else:
                obs.append(obstacle_from_dict(o, f"obstacles[{i}]"))
        set_("obstacles", tuple(obs))
        set_("movers", sum(1 for o in obs if o.moving))
        self._check_ends()
        set_("reference", _reference(self.reference))
        set_("name", _name(self.name))

    def _check_ends(self) -> None:
        """ValueError unless the start and goal keep the robot inside the bounds."""
        b, r = self.bounds, self.robot_radius
        for name in ("start", "goal"):
            p = getattr(self, name)
            if not (b[0] + r <= p[0] <= b[2] - r and b[1] + r <= p[1] <= b[3] - r):
                raise ValueError(
                    f"{name}: {_pt(p)} is outside the bounds [{', '.join(map(_num, b))}]"
                    f" (robot radius {_num(r)})"
                )

    def __repr__(self) -> str:
        """A one-line summary (a map's scenario has hundreds of thousands of obstacles: they are
        counted by kind, not listed)."""
        kinds: Dict[str, int] = {}
        for o in self.obstacles:
            kinds[type(o).__name__] = kinds.get(type(o).__name__, 0) + 1
        moving = self.movers
        counts = ", ".join(f"{n} {k}" for k, n in sorted(kinds.items())) or "none"
        name = f"{self.name[:60]!r}, " if self.name else ""
        r = (
            f"Scenario({name}bounds={_pt(self.bounds[:2])}-{_pt(self.bounds[2:])},"
            f" start={_pt(self.start)}, goal={_pt(self.goal)}, obstacles: {counts}"
            f"{f' ({moving} moving)' if moving else ''}"
            f"{f', robot_radius={_num(self.robot_radius)}' if self.robot_radius else ''})"
        )
        return r if len(r) <= 300 else r[:296] + "...)"

    @property
    def dynamic(self) -> bool:
        """Does any obstacle move, appear or disappear?"""
        return self.movers > 0

    def at_time(self, t: float) -> "Scenario":
        """The static scenario at time t (seconds): moving obstacles where they are then, only those
        present then; no reference (it is for the scenario as given). A scenario without moving
        obstacles is its own snapshot (itself, with its prepared environments)."""
        if not self.dynamic:
            return self
        obs = tuple(o.moved(t) if o.moving else o for o in self.obstacles if o.present(t))
        return self.replace(obstacles=obs)

    def replace(self, **changes: Any) -> "Scenario":
        """A copy with some fields changed (start, goal, obstacles, robot_radius, ...); no reference."""
        d: Dict[str, Any] = dict(
            bounds=self.bounds,
            start=self.start,
            goal=self.goal,
            obstacles=self.obstacles,
            robot_radius=self.robot_radius,
            name=self.name,
            reference=None,
        )
        d.update(changes)
        with self.named_errors():
            copy = Scenario(**d)
        return copy._labelled(self.source, self.map_clearance, self.unit)

    def _labelled(
        self,
        source: Optional[str] = None,
        map_clearance: Optional[float] = None,
        unit: Optional[str] = None,
    ) -> "Scenario":
        """This scenario (not a copy) with the file it came from, its map's preferred clearance
        and its coordinates' unit set, where given: what a loader knows after building it."""
        for name, v in (("source", source), ("map_clearance", map_clearance), ("unit", unit)):
            if v is not None:
                object.__setattr__(self, name, v)
        return self

    def with_ends(
        self,
        start: Any = None,
        goal: Any = None,
        name: Optional[str] = None,
        reference: Optional[Mapping[str, Any]] = None,
    ) -> "Scenario":
        """A copy with a new start and/or goal (and name, reference) that *shares* this scenario's
        prepared environments: they depend on everything but the ends, so a query on the copy
        builds nothing (``gapath_rs.Workspace`` is built on this)."""
        # A shallow copy: the obstacles, checked when this scenario was built, are shared as they
        # are (checking thousands of map rectangles again cost more than a roadmap query).
        q = copy.copy(self)
        set_ = functools.partial(object.__setattr__, q)  # a new copy, set before anyone sees it
        with self.named_errors():
            if start is not None:
                set_("start", _point(start, "start"))
            if goal is not None:
                set_("goal", _point(goal, "goal"))
            q._check_ends()
            if name is not None:
                set_("name", _name(name))
            set_("reference", _reference(reference))
        return q

    @property
    def shortest_length(self) -> Optional[float]:
        """The exact shortest path length of the scenario's reference, if it has one (workspace units)."""
        if self.reference and "shortest_length" in self.reference:
            return float(self.reference["shortest_length"])
        return None

    @classmethod
    def from_dict(cls, d: Any, source: str = "<scenario>") -> "Scenario":
        """A Scenario from the JSON object of FORMAT.md; errors start with ``source``."""
        try:
            if not isinstance(d, Mapping):
                raise ValueError(f"expected a JSON object, got {type(d).__name__}")
            for key in ("bounds", "start", "goal"):
                if key not in d:
                    raise ValueError(f"{key}: missing")
            unknown = sorted(str(k) for k in d if k not in _FIELDS)
            if unknown:
                raise ValueError(
                    f"unknown field(s) {', '.join(map(_short, unknown))}; a scenario has"
                    f" {', '.join(_FIELDS)}"
                )
            obstacles = d.get("obstacles", [])
            if not isinstance(obstacles, list):
                raise ValueError(f"obstacles: expected a list, got {_short(obstacles)}")
            obs = [obstacle_from_dict(o, f"obstacles[{i}]") for i, o in enumerate(obstacles)]
            return cls(
                bounds=d["bounds"],
                start=d["start"],
                goal=d["goal"],
                obstacles=tuple(obs),
                robot_radius=d.get("robot_radius", 0.0),
                name=d.get("name", ""),
                reference=d.get("reference"),
            )
        except (TypeError, ValueError) as e:
            raise ValueError(f"{source}: {e}") from None

    def to_dict(self) -> Dict[str, Any]:
        d: Dict[str, Any] = {
            "name": self.name,
            "bounds": list(self.bounds),
            "start": list(self.start),
            "goal": list(self.goal),
            "robot_radius": self.robot_radius,
            "obstacles": [o.to_dict() for o in self.obstacles],
        }
        if self.reference is not None:
            d["reference"] = self.reference
        return d

    def save(self, path: Union[str, os.PathLike]) -> None:
        """Write the scenario as JSON (FORMAT.md)."""
        with open(path, "w", encoding="utf-8") as f:
            json.dump(self.to_dict(), f, indent=1)
            f.write("\n")

    @contextmanager
    def named_errors(self) -> Iterator[None]:
        """Within it, a ValueError (a start inside an obstacle, found when planning) is prefixed
        with the file the scenario came from, if any."""
        try:
            yield
        except ValueError as e:
            if self.source and not str(e).startswith(self.source):
                raise ValueError(f"{self.source}: {e}") from None
            raise

    def core_environment(self) -> Any:
        """The compiled environment (``gapath_rs.backends.CORE``; built once, cached)."""
        return CORE.environment(self)

    def reference_environment(self) -> Any:
        """The pure-Python environment of the reference (``backends.REFERENCE``; built once, cached)."""
        return REFERENCE.environment(self)


def movers_of(scenario: Scenario) -> int:
    """How many of the scenario's obstacles move, appear or disappear."""
    return scenario.movers


def load_scenario(path: Union[str, os.PathLike]) -> Scenario:
    """Read a scenario JSON file (FORMAT.md). Raises ValueError naming the file and the field."""
    p = os.fspath(path)
    text = read_text(p)
    try:
        d = json.loads(text)
    except RecursionError:
        raise ValueError(f"{p}: nested too deeply to be a scenario") from None
    except json.JSONDecodeError as e:
        raise ValueError(
            f"{p}: malformed JSON at line {e.lineno}, column {e.colno}: {e.msg}"
        ) from None
    sc = Scenario.from_dict(d, source=p)
    sc._labelled(source=p)
    if not sc.name:
        sc = sc.with_ends(name=os.path.splitext(os.path.basename(p))[0], reference=sc.reference)
    return sc


def check_scenario(scenario: Any, where: str = "scenario") -> Scenario:
    """``scenario`` if it is a Scenario, else TypeError naming ``where``."""
    if not isinstance(scenario, Scenario):
        raise TypeError(f"{where}: expected a gapath_rs.Scenario, got {type(scenario).__name__}")
    return scenario
