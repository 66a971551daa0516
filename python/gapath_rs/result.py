"""The result of a plan, the same for the compiled planner and the reference."""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass
from typing import Any, Dict, Optional

import numpy as np

from . import poses as _poses
from .config import Config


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
    feasible: bool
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
    method: str
    seed: int
    status: str
    config: Config
    smooth: Optional[Any] = None
    schedule: Optional[Any] = None
    seed_length: float = math.inf
    seed_time_s: float = math.inf
    movers_left_out: int = 0

    @classmethod
    def from_run(cls, r: Any, method: str, seed: int, config: Config) -> "PlanResult":
        """From a backend's run record (attributes named as the fields here)."""
        path = np.asarray(r.path, dtype=np.float64).reshape(-1, 2)
        if len(path) > 1 and float(r.length) == 0.0 and bool(np.all(path == path[0])):
            path = path[:1]  # start == goal: the one-point path, as every entry point gives it
        return cls(
            path=path,
            length=float(r.length),
            smoothness=float(r.smoothness),
            total_turning=float(r.total_turning),
            max_turn=float(r.max_turn),
            travel_time=float(r.travel_time),
            feasible=int(r.infeasible_segments) == 0,
            infeasible_segments=int(r.infeasible_segments),
            clearance=float(r.clearance),
            cost=float(r.cost),
            generations=int(r.generations),
            mutations=int(r.mutations),
            best_history=np.asarray(r.best_history, dtype=np.float64),
            mean_history=np.asarray(r.mean_history, dtype=np.float64),
            best_length_history=np.asarray(r.best_length_history, dtype=np.float64),
            time_history=np.asarray(r.time_history, dtype=np.float64),
            elapsed_s=float(r.elapsed_s),
            method=method,
            seed=seed,
            status=str(r.status),
            config=config,
            seed_length=float(r.seed_length),
            seed_time_s=float(r.seed_time_s),
        )

    @classmethod
    def unplanned(
        cls, start: Any, goal: Any, method: str, seed: int, config: Config, started: float
    ) -> "PlanResult":
        """A run whose time limit passed before its environment was built: the straight path from
        start to goal, unchecked (feasible False, one infeasible segment counted, cost and
        clearance NaN), no generation, status 'time_limit'; ``started``: its perf_counter start."""
        path = np.array([start, goal], dtype=np.float64)
        length = float(np.hypot(*(path[1] - path[0])))
        empty = np.zeros(0)
        return cls(
            path=path,
            length=length,
            smoothness=0.0,
            total_turning=0.0,
            max_turn=0.0,
            travel_time=length / config.max_speed,
            feasible=False,
            infeasible_segments=1,
            clearance=math.nan,
            cost=math.nan,
            generations=0,
            mutations=0,
            best_history=empty,
            mean_history=empty,
            best_length_history=empty,
            time_history=empty,
            elapsed_s=time.perf_counter() - started,
            method=method,
            seed=seed,
            status="time_limit",
            config=config,
        )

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
        """A JSON-ready dict (inf clearance becomes null)."""
        return {
            "method": self.method,
            "seed": self.seed,
            "status": self.status,
            "feasible": self.feasible,
            "infeasible_segments": self.infeasible_segments,
            "length": self.length,
            "smoothness": self.smoothness,
            "total_turning": self.total_turning,
            "max_turn": self.max_turn,
            "travel_time": self.travel_time,
            "clearance": self.clearance if math.isfinite(self.clearance) else None,
            "cost": self.cost if math.isfinite(self.cost) else None,
            "generations": self.generations,
            "mutations": self.mutations,
            "elapsed_s": self.elapsed_s,
            "path": self.path.tolist(),
            "best_history": self.best_history.tolist(),
            "mean_history": self.mean_history.tolist(),
            "best_length_history": self.best_length_history.tolist(),
            "time_history": self.time_history.tolist(),
            "seed_length": self.seed_length if math.isfinite(self.seed_length) else None,
            "seed_time_s": self.seed_time_s if math.isfinite(self.seed_time_s) else None,
            "config": self.config.to_dict(),
            "smooth": None if self.smooth is None else self.smooth.to_dict(),
            "schedule": None if self.schedule is None else self.schedule.to_dict(),
            "movers_left_out": self.movers_left_out,
        }

    def to_json(self) -> str:
        return json.dumps(self.to_dict())
