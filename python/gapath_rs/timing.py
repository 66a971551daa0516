"""Timed paths among moving obstacles: when the robot reaches and leaves each waypoint of a path,
driving each leg at its top speed and waiting where an obstacle's known motion requires, every leg
and every wait checked exactly against that motion (Rust core; the reference backend, the
oracle of the paper's planner among static obstacles, refuses moving ones). See
``rust/src/timing.rs`` for the search."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any, Dict, Optional, Tuple

import numpy as np

from . import _core
from . import poses as _poses
from ._check import finite, points, real
from ._text import short_repr
from .backends import CORE, NO_TIME, Backend, check_backend, core_of, movers, static_part
from .config import Config, check_seed, time_left
from .params import Pace, Traffic
from .scenario import Scenario, check_scenario

#: Exact waits (safe intervals): the pace's wait step that asks for them.
EXACT = 0.0
#: Waiting allowed, seconds a leg: in all with exact waits, at each waypoint with wait steps.
MAX_WAIT = 20.0


@dataclass(frozen=True, eq=False)
class TimedPath:
    """path: float64 (n, 2) waypoints (workspace units). arrive, depart: seconds at which the robot
    reaches and leaves each waypoint (depart - arrive: its wait there; the last two are equal).
    speed: units per second on every leg."""

    path: np.ndarray
    arrive: np.ndarray
    depart: np.ndarray
    speed: float

    @property
    def arrival(self) -> float:
        """Seconds at the goal."""
        return float(self.arrive[-1])

    @property
    def waits(self) -> np.ndarray:
        """Seconds waited at each waypoint."""
        return self.depart - self.arrive

    def position(self, t: float) -> Tuple[float, float]:
        """Where the robot is at time t (seconds): before the start's departure at the start, after
        the arrival at the goal."""
        if t <= self.depart[0]:
            return (float(self.path[0, 0]), float(self.path[0, 1]))
        for i in range(len(self.path) - 1):
            if t <= self.depart[i]:
                return (float(self.path[i, 0]), float(self.path[i, 1]))
            if t < self.arrive[i + 1]:
                f = (t - self.depart[i]) / (self.arrive[i + 1] - self.depart[i])
                p = self.path[i] + f * (self.path[i + 1] - self.path[i])
                return (float(p[0]), float(p[1]))
        return (float(self.path[-1, 0]), float(self.path[-1, 1]))

    def poses(self, step: Optional[float] = None) -> np.ndarray:
        """Time-stamped poses of the schedule: a float64 array (n, 4) of t, x, y, heading (seconds,
        units, radians in (-pi, pi]), consecutive rows distinct, the last the goal pose. Each leg
        is sampled every ``step`` units at most (None: its ends only); a wait shows as two rows at
        one place (its arrival and its departure), a turn as two rows with different headings."""
        return _poses.of_schedule(self.path, self.arrive, self.depart, step)

    def to_dict(self) -> Dict[str, Any]:
        return {
            "arrival": self.arrival,
            "speed": self.speed,
            "path": self.path.tolist(),
            "arrive": self.arrive.tolist(),
            "depart": self.depart.tolist(),
        }


def _positive(v: Any, name: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise TypeError(f"{name}: expected a number, got {type(v).__name__}")
    x = real(v, name)
    if not x > 0:
        raise ValueError(f"{name}: must be finite and > 0, got {x}")
    return x


def time_path(
    scenario: Scenario,
    path: Any,
    speed: float,
    t0: float = 0.0,
    wait_step: Optional[float] = None,
    max_wait: float = MAX_WAIT,
    refine: int = 0,
    seed: int = 0,
    backend: Backend = CORE,
    config: Any = None,
    **overrides: Any,
) -> Optional[TimedPath]:
    """The earliest schedule along ``path`` (an (n, 2) array or a PlanResult) from time ``t0``
    (seconds) at ``speed`` (units per second), waiting at waypoints where the scenario's moving
    obstacles require. Waits are exact by default (``wait_step`` None: safe intervals, the
    earliest arrival along the path to 1e-12 relative, waiting up to ``max_wait`` s a leg in
    all); a ``wait_step`` in seconds tries the waits 0, step, 2·step, … up to ``max_wait`` s at
    each waypoint instead (never earlier than exact). config.stay_at_goal (exact waits only): the
    robot stays at the path's end, so it arrives only when no mover comes there later. Every leg
    and wait keeps the robot's disc (plus safety_margin) clear of the static obstacles and of the
    moving ones along their known motion, checked exactly. ``refine``: that
    many tries of a local search on the arrival time (a waypoint moved, inserted or dropped, kept
    when the schedule arrives earlier; deterministic for a ``seed``), so the path itself may change.
    None when no schedule exists within those waits. config.time_limit_s (seconds): past it before
    a schedule is found, TimeoutError; past it while refining, the best schedule so far.
    Ctrl-C stops it (KeyboardInterrupt)."""
    started = time.perf_counter()

    scenario = check_scenario(scenario)
    speed = _positive(speed, "speed")
    wait_step = EXACT if wait_step is None else _positive(wait_step, "wait_step")
    if (
        isinstance(max_wait, bool)
        or not isinstance(max_wait, (int, float))
        or not (finite(max_wait) and max_wait >= 0)
    ):
        raise ValueError(f"max_wait: must be finite and >= 0, got {short_repr(max_wait)}")
    t0 = _seconds(t0, "t0")
    if hasattr(path, "path") and hasattr(path, "feasible"):
        path = path.path
    a = points(path, "path")
    if a.ndim != 2 or a.shape[1] != 2 or len(a) < 2 or not np.isfinite(a).all():
        raise ValueError(f"path: expected an (n >= 2, 2) array of finite points, got {a.shape}")
    cfg = Config.resolve(config, **overrides)
    if cfg.stay_at_goal and wait_step != EXACT:
        raise ValueError(f"stay_at_goal: needs exact waits (wait_step None), got {wait_step:g} s")
    b = check_backend(backend)
    tries, seed = _count(refine, "refine"), check_seed(seed)
    pts = [tuple(p) for p in a.tolist()]
    try:
        with scenario.named_errors():
            env = b.environment(static_part(scenario), cfg)
            left = time_left(cfg.time_limit_s, started)
            pace = Pace(t0, speed, wait_step, float(max_wait), cfg.stay_at_goal)
            traffic = Traffic(movers(scenario), pace)
            found = core_of(b, NO_TIME).time_path(env, traffic, pts, tries, seed, left)
    except TimeoutError:
        raise TimeoutError(
            f"time_path: the time limit of {cfg.time_limit_s:g} s passed before a schedule was found"
        ) from None
    if found is None:
        return None
    return of_record(found, speed)


def earliest_path(
    scenario: Scenario,
    speed: float,
    t0: float = 0.0,
    extra: Any = None,
    corners: bool = True,
    horizon: Optional[float] = None,
    config: Any = None,
    **overrides: Any,
) -> Optional[TimedPath]:
    """The earliest arrival at the goal: a timed path from the start, left at ``t0`` (seconds),
    driving straight legs at ``speed`` (units per second) between the roadmap's corners (unless
    ``corners`` is False) and the free points of ``extra`` (an (m, 2) array: a grid's cell
    centres, say), waiting wherever it pays, among the scenario's moving obstacles
    (safe-interval path planning, SIPP, with exact waits). Optimal among such paths (legs
    between those points, waits only at them, to 1e-12 relative); every wait and leg
    keeps the robot's disc (plus safety_margin) clear of the static obstacles and of the movers
    along their known motion, checked exactly; a point robot is kept off the movers by the
    tolerance (1e-9 of the diagonal). None when no such path arrives within ``horizon`` seconds
    of t0 (None: 100 times the diagonal's driving time); with config.stay_at_goal, none that can
    stay at the goal until then (TO-AA-SIPP's task). The core only (no twin: judged in tests
    by closed forms). config.time_limit_s: past it, TimeoutError; Ctrl-C stops it."""
    started = time.perf_counter()
    scenario = check_scenario(scenario)
    speed = _positive(speed, "speed")
    t0 = _seconds(t0, "t0")
    pts: list = []
    if extra is not None:
        e = points(extra, "extra")
        if e.size and (e.ndim != 2 or e.shape[1] != 2 or not np.isfinite(e).all()):
            raise ValueError(f"extra: expected an (m, 2) array of finite points, got {e.shape}")
        pts = [tuple(p) for p in e.reshape(-1, 2).tolist()]
    b = scenario.bounds
    if horizon is None:
        horizon = 100.0 * math.hypot(b[2] - b[0], b[3] - b[1]) / speed
    horizon = _positive(horizon, "horizon")
    cfg = Config.resolve(config, **overrides)
    try:
        with scenario.named_errors():
            env = CORE.environment(static_part(scenario), cfg)
            left = time_left(cfg.time_limit_s, started)
            # Exact waits: the pace's wait steps are not used.
            pace = Pace(t0, speed, EXACT, MAX_WAIT, cfg.stay_at_goal)
            traffic = Traffic(movers(scenario), pace)
            found = _core.earliest_path(
                env,
                traffic,
                scenario.start,
                scenario.goal,
                (pts, _flag(corners, "corners")),
                horizon,
                left,
            )
    except TimeoutError:
        raise TimeoutError(
            f"earliest_path: the time limit of {cfg.time_limit_s:g} s passed before a path was found"
        ) from None
    return None if found is None else of_record(found, speed)


def _seconds(v: Any, name: str) -> float:
    """A finite time in seconds (ValueError naming ``name`` otherwise)."""
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not finite(v):
        raise ValueError(f"{name}: must be a finite time in seconds, got {short_repr(v)}")
    return float(v)


def _flag(v: Any, name: str) -> bool:
    if not isinstance(v, bool):
        raise TypeError(f"{name}: expected True or False, got {type(v).__name__}")
    return v


def of_record(found: Any, speed: float) -> TimedPath:
    """A TimedPath from a backend's (path, arrive, depart)."""
    path, arrive, depart = found
    return TimedPath(
        np.asarray(path, dtype=float).reshape(-1, 2),
        np.asarray(arrive, dtype=float),
        np.asarray(depart, dtype=float),
        speed,
    )


def _count(v: Any, name: str) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or not 0 <= v <= 1_000_000:
        raise ValueError(f"{name}: must be an integer in [0, 10**6], got {v!r}")
    return v


__all__ = ["TimedPath", "earliest_path", "time_path", "movers", "static_part"]
