"""The result of a plan, the same for the compiled planner and the reference."""

from __future__ import annotations

import functools
import json
import math
import time
from dataclasses import MISSING, dataclass, field, fields
from typing import Any, Callable, Dict, Optional, Tuple

import numpy as np

from . import poses as _poses
from .config import Config

#: How a field of ``PlanResult`` is filled, besides read from the run record by name: given by
#: the caller, derived from other fields, or set after the run (smoothing, timing).
_GIVEN = {"source": "given"}
_DERIVED = {"source": "derived"}
_LATER = {"source": "later"}

#: A run record's value as a field of each type, and each type's zero (an unplanned run's).
_CONVERT: Dict[str, Callable[[Any], Any]] = {
    "np.ndarray": lambda v: np.asarray(v, dtype=np.float64),
    "float": float,
    "int": int,
    "str": str,
}
_ZERO: Dict[str, Callable[[], Any]] = {
    "np.ndarray": lambda: np.zeros(0),
    "float": float,
    "int": int,
    "str": str,
}


def _from_run(f: Any) -> bool:
    return "source" not in f.metadata


@functools.lru_cache(maxsize=None)
def _run_fields() -> Tuple[Tuple[str, Callable[[Any], Any]], ...]:
    """The fields of ``PlanResult`` read from a run record, each with its converter."""
    return tuple((f.name, _CONVERT[str(f.type)]) for f in fields(PlanResult) if _from_run(f))


def _no_default(f: Any) -> bool:
    return f.default is MISSING


def _jsonable(v: Any) -> Any:
    """``v`` as JSON: arrays as lists, non-finite floats as None, objects by their ``to_dict``."""
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v.to_dict() if hasattr(v, "to_dict") else v


@dataclass
class PlanResult:
    """One run's outcome.

    path: float64 array (n, 2), start first, goal last (workspace units), canonical: no zero-length
    legs and no waypoint on a straight leg (every metric below is of this path).
    length: path length (workspace units). smoothness: mean turning angle at the interior waypoints
    (radians; 0 for a straight path). total_turning: the sum of the turning angles (radians);
    max_turn: the largest (radians). travel_time: seconds for a differential-drive robot driving
    each leg at config.max_speed and turning on the spot at config.max_turn_rate.
    feasible: no segment enters an obstacle (or its safety margin) or leaves the bounds.
    infeasible_segments: how many do. clearance: smallest distance between the robot's disc and an
    obstacle along the path (inf without obstacles). cost: Eq. 1, lower is better (method ours: with
    its turning weight scaled to the query, see the README's "Turning weighed at the query's
    scale").
    generations: generations bred (the initial population is generation 0). mutations: mutations
    applied. best_history, mean_history: best and mean cost of generations 0..generations;
    best_length_history: the best path's length per generation; time_history: seconds since the start
    at which each generation had been evaluated (machine-dependent). seed_length, seed_time_s:
    method 'ours', the length of the roadmap's shortest path it seeds (workspace units) and the
    seconds since the start at which it had it, before generation 0 was evaluated (inf for the
    paper's methods, or when there was no seed).
    elapsed_s: wall-clock seconds. status: why the run stopped, one of 'converged' (best met the
    mean), 'stalled' (method 'ours': the best stopped improving), 'max_generations', 'time_limit'
    (``feasible`` says whether a path was found in time), or 'no_feasible_path' (it ended
    otherwise, without a feasible path). smooth: with config.min_turn_radius, the
    path smoothed into lines and arcs (a ``gapath_rs.SmoothPath``; the GA's cost was its length),
    else None (also when the time limit passed before it was smoothed: status 'time_limit').
    schedule: planned in time (``plan(timed=True)``), the earliest schedule along the
    path among the moving obstacles (a ``gapath_rs.TimedPath``; None when there is none: then
    feasible is False), else None.
    movers_left_out: how many moving obstacles the plan did not plan in time, but around where
    they are at t = 0 only (``plan(timed=False)``, ``plan_many``, ``Planner`` on a scenario that
    moves): ``feasible`` then says nothing about meeting them later. 0 otherwise.
    """

    path: np.ndarray
    length: float
    smoothness: float
    total_turning: float
    max_turn: float
    travel_time: float
    feasible: bool = field(metadata=_DERIVED)
    infeasible_segments: int
    clearance: float
    cost: float
    generations: int
    mutations: int
    best_history: np.ndarray
    mean_history: np.ndarray
    best_length_history: np.ndarray
    time_history: np.ndarray
    elapsed_s: float
    method: str = field(metadata=_GIVEN)
    seed: int = field(metadata=_GIVEN)
    status: str
    config: Config = field(metadata=_GIVEN)
    smooth: Optional[Any] = field(default=None, metadata=_LATER)
    schedule: Optional[Any] = field(default=None, metadata=_LATER)
    seed_length: float = math.inf
    seed_time_s: float = math.inf
    movers_left_out: int = field(default=0, metadata=_LATER)

    @classmethod
    def from_run(cls, r: Any, method: str, seed: int, config: Config) -> "PlanResult":
        """From a backend's run record: every field not marked otherwise is read from the
        attribute of its name, converted by its type."""
        record = getattr(r, "record", None)  # the core's run hands every field in one dict
        values = record() if record is not None else vars(r)
        kw: Dict[str, Any] = {name: convert(values[name]) for name, convert in _run_fields()}
        path = kw["path"].reshape(-1, 2)
        if len(path) > 1 and kw["length"] == 0.0 and bool(np.all(path == path[0])):
            path = path[:1]  # start == goal: the one-point path, as every entry point gives it
        kw["path"] = path
        kw["feasible"] = kw["infeasible_segments"] == 0
        return cls(method=method, seed=seed, config=config, **kw)

    @classmethod
    def unplanned(
        cls, start: Any, goal: Any, method: str, seed: int, config: Config, started: float
    ) -> "PlanResult":
        """A run whose time limit passed before its environment was built: the straight path from
        start to goal, unchecked (feasible False, one infeasible segment counted, cost and
        clearance NaN), no generation, status 'time_limit'; ``started``: its perf_counter start."""
        path = np.array([start, goal], dtype=np.float64)
        length = float(np.hypot(*(path[1] - path[0])))
        # Every run field its type's zero (or its default), then what an unplanned run has.
        kw: Dict[str, Any] = {
            f.name: _ZERO[str(f.type)]() for f in fields(cls) if _from_run(f) and _no_default(f)
        }
        kw.update(
            path=path,
            length=length,
            travel_time=length / config.max_speed,
            feasible=False,
            infeasible_segments=1,
            clearance=math.nan,
            cost=math.nan,
            elapsed_s=time.perf_counter() - started,
            status="time_limit",
        )
        return cls(method=method, seed=seed, config=config, **kw)

    def time_to_within(self, target_length: float) -> float:
        """Seconds until the run had a path at most ``target_length`` long (inf if never): the
        best of a generation, or method ours's roadmap seed as soon as it was known."""
        hit = np.nonzero(self.best_length_history <= target_length)[0]
        t = float(self.time_history[hit[0]]) if len(hit) else math.inf
        if self.seed_length <= target_length:
            t = min(t, self.seed_time_s)
        return t

    def poses(self, step: Optional[float] = None) -> np.ndarray:
        """Time-stamped poses of the planned motion: a float64 array (n, 4) of t, x, y, heading
        (seconds from the start, workspace units, radians in (-pi, pi]), consecutive rows
        distinct, the first the start pose and the last the goal pose (see ``gapath_rs.poses``).
        step: the longest gap between rows along a leg or piece (units; None: the vertices and
        piece ends only). The motion: the ``schedule`` when planned in time (its waits as two rows
        at one place), else the ``smooth`` path at config.max_speed, else the polyline driven as
        ``travel_time`` counts it (each leg at config.max_speed, turning on the spot at
        config.max_turn_rate: two rows at one place with different headings)."""
        if self.schedule is not None:
            return self.schedule.poses(step)
        cfg = self.config
        if self.smooth is not None:
            return self.smooth.poses(step, cfg.max_speed, cfg.max_turn_rate)
        if len(self.path) == 1:
            _poses.check_step(step)
            h = cfg.start_heading if cfg.start_heading is not None else 0.0
            return _poses.single(self.path[0], 0.0, float(np.angle(np.exp(1j * h))))
        return _poses.of_polyline(self.path, step, cfg.max_speed, cfg.max_turn_rate)

    def to_dict(self) -> Dict[str, Any]:
        """A JSON-ready dict of every field (arrays as lists, non-finite numbers as null, the
        config, smooth path and schedule as their dicts)."""
        return {f.name: _jsonable(getattr(self, f.name)) for f in fields(self)}

    def to_json(self) -> str:
        return json.dumps(self.to_dict())
