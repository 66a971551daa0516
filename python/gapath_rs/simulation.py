"""Simulation in a dynamic environment: the robot (a disc of the scenario's robot radius) follows its
path at constant speed while the obstacles move; when the remaining path within a look-ahead window
becomes infeasible, it replans from where it stands (``Planner.replan``, warm-started).

Collisions are checked exactly between steps: over a step (or the part of it between two waypoints)
robot and obstacle both move linearly, so in the obstacle's frame the robot sweeps a segment, and the
disc hits the obstacle iff that segment comes closer than the robot radius — the same closed-form
test (and tolerance) as the planner's. A point robot is also judged against the union of what it
touches (a wall of touching movers, a mover flush with a wall): the planner's union rule, in the
frames of the movers. The minimum clearance is measured the same way.
"""

from __future__ import annotations

import dataclasses
import math
import sys
import time
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from ._check import finite, pair
from ._text import short_repr as _short
from .backends import CORE, NO_TIME, Backend, check_backend, core_of, movers, static_part
from .params import Traffic
from .planner import pace_of
from .replanning import Planner
from .scenario import Scenario, check_scenario

#: Whichever backend plans, a run is judged by the core's exact swept tests: moving obstacles are
#: not the paper's, so the reference has none (it plans each replan's static snapshot).
SWEPT = CORE

Point = Tuple[float, float]


@dataclass
class SimulationResult:
    """trajectory: (n, 3) array of (t, x, y) at every step. replans: one dict per plan (time, reason,
    latency_s, feasible, status, length). min_clearance: smallest gap between the robot's disc and any
    obstacle over the run (negative when they overlapped). collided / collision_time. reached_goal.
    status: 'reached', 'collision', 'trapped' (no feasible path when the run ended), 'horizon', or
    'time_limit' (``wall_limit_s`` passed: the trajectory is the part simulated by then).
    route_switches: how often a new route replaced the one being followed (a replan that keeps the
    route, or only its timing, is no switch). timed: whether the run planned in time (``timed=True``)."""

    trajectory: np.ndarray
    replans: List[Dict[str, Any]]
    min_clearance: float
    collided: bool
    collision_time: Optional[float]
    reached_goal: bool
    status: str
    final_time: float
    route_switches: int = 0
    timed: bool = False


def _advance(
    path: List[Tuple[float, float]], d: float
) -> Tuple[List[Tuple[float, float]], List[Tuple[float, float]]]:
    """Move distance d along path from path[0]: (the points passed, start first, end last; the rest of the path)."""
    pts = [path[0]]
    i = 0
    cur = path[0]
    while i + 1 < len(path) and d > 0.0:
        nxt = path[i + 1]
        seg = math.dist(cur, nxt)
        if seg <= d:
            d -= seg
            cur = nxt
            i += 1
            pts.append(cur)
        else:
            f = d / seg
            cur = (cur[0] + f * (nxt[0] - cur[0]), cur[1] + f * (nxt[1] - cur[1]))
            pts.append(cur)
            d = 0.0
    return pts, [cur] + path[i + 1 :]


def _truncate(path: List[Tuple[float, float]], d: float) -> List[Tuple[float, float]]:
    return _advance(path, d)[0] if len(path) > 1 else list(path)


#: The most steps one simulation may take (horizon / dt): a bound on its time and memory.
MAX_STEPS = 1_000_000


def _check_timing(**values: float) -> None:
    for name, v in values.items():
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not finite(v) or v <= 0:
            raise ValueError(f"{name}: must be a positive number, got {_short(v)}")
    steps = values["horizon"] / values["dt"]
    if steps > MAX_STEPS:
        raise ValueError(
            f"horizon: {values['horizon']:g} s at dt {values['dt']:g} s is {steps:.3g} steps,"
            f" above the {MAX_STEPS} a simulation may take; raise dt or lower horizon"
        )


def window_part(
    a: Point, b: Point, t: float, span: float, appears: Optional[float], disappears: Optional[float]
) -> Optional[Tuple[Point, Point, float, float]]:
    """The part of the robot's piece a -> b over [t, t + span] (seconds) inside the closed window
    [appears, disappears] (None: unbounded), or None when they do not meet."""
    lo = t if appears is None else max(t, appears)
    hi = t + span if disappears is None else min(t + span, disappears)
    if hi < lo or (disappears is not None and t >= disappears):
        return None
    if lo <= t and hi >= t + span:
        return a, b, t, span
    if span <= 0.0:
        return a, b, lo, hi - lo

    def at(tau: float) -> Point:
        f = (tau - t) / span
        return (a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f)

    return at(lo), at(hi), lo, hi - lo


class _Run:
    """One simulation's state: the scenario, the planner and what has happened so far."""

    def __init__(self, scenario, speed, dt, lookahead, planner, backend) -> None:
        self.scenario = scenario
        self.speed, self.dt, self.lookahead = speed, dt, lookahead
        self.planner = planner
        self.backend = backend
        self.r = scenario.robot_radius
        b = scenario.bounds
        self.diag = math.hypot(b[2] - b[0], b[3] - b[1])
        self.tol = 1e-9 * self.diag
        self.replans: List[Dict[str, Any]] = []
        self.min_clear = math.inf
        self.t_hit: Optional[float] = None
        self.deadline: Optional[float] = None  # perf_counter() instant of wall_limit_s
        self.base_config = planner.config
        # The static obstacles alone (no margins) and the movers, for the union test; () if none.
        self.union: Any = None
        # Every obstacle as constant-velocity pieces (a static one: one piece standing still).
        self.motions = [p for o in scenario.obstacles for p in o.pieces()]

    def expired(self) -> bool:
        """Has the simulation's wall-clock limit passed?"""
        return self.deadline is not None and time.perf_counter() >= self.deadline

    def bound_planner(self) -> None:
        """Give the planner's next run at most what is left of the wall-clock limit."""
        if self.deadline is None:
            return
        left = max(self.deadline - time.perf_counter(), 1e-9)
        own = self.base_config.time_limit_s
        self.planner.config = dataclasses.replace(
            self.base_config, time_limit_s=left if own is None else min(own, left)
        )

    def predicted(self, t: float, pos: Point) -> Scenario:
        """What to plan against at time t: every obstacle where it is now and, for those that move or
        appear, where it will be over the look-ahead window (at t + lookahead/2 and t + lookahead);
        the future copies that already cover the robot are left out (it must first get away)."""
        now = self.scenario.at_time(t)
        obs = list(now.obstacles)
        for tt in (t + 0.5 * self.lookahead, t + self.lookahead):
            for o in self.scenario.obstacles:
                if o.moving and o.present(tt):
                    m = o.moved(tt)
                    if SWEPT.swept_clearance(m, (0.0, 0.0), pos, pos, 0.0, 0.0) >= (
                        self.r + self.tol
                    ):
                        obs.append(m)
        return now.replace(obstacles=tuple(obs), start=pos)

    def replanned(self, t: float, pos: Point, initial: bool) -> Any:
        """The planner's result from pos at time t against ``predicted`` (None: pos or the goal
        covered there)."""
        snap = self.predicted(t, pos)
        env = self.backend.environment(snap, self.planner.config, deadline=self.deadline)
        if not env.point_free(pos) or not env.point_free(self.scenario.goal):
            return None
        if initial and snap.obstacles == self.planner.scenario.obstacles:
            return self.planner.plan()
        return self.planner.replan(obstacles=snap.obstacles, start=pos)

    def plan(self, t: float, pos: Point, reason: str) -> Optional[List[Point]]:
        """Plan (or replan) from pos at time t; records it in ``replans``; None: no feasible path."""
        t0 = time.perf_counter()
        self.bound_planner()
        try:
            res = self.replanned(t, pos, reason == "initial")
        except TimeoutError:  # the wall-clock limit passed while its environment was built
            res = None
        self.replans.append(
            {
                "time": t,
                "reason": reason,
                "latency_s": time.perf_counter() - t0,
                "feasible": bool(res is not None and res.feasible),
                "status": res.status if res is not None else "start_blocked",
                "length": res.length if res is not None else math.nan,
                "path": res.path.tolist() if res is not None and res.feasible else None,
            }
        )
        if res is None or not res.feasible:
            return None
        return [pair(p) for p in res.path]

    def window_free(self, path: List[Point], t: float) -> bool:
        """Is the path's next ``lookahead`` seconds free now, at t + lookahead/2 and t + lookahead?"""
        ahead = _truncate(path, self.speed * self.lookahead)
        for tt in (t, t + 0.5 * self.lookahead, t + self.lookahead):
            try:
                env = self.backend.environment(
                    self.scenario.at_time(tt), self.planner.config, deadline=self.deadline
                )
            except TimeoutError:  # the wall-clock limit passed: nothing verified, no step taken
                return False
            if any(not env.segment_free(a, b) for a, b in zip(ahead, ahead[1:])):
                return False
        return True

    def check_step(self, moved: List[Point], pos: Point, t: float) -> bool:
        """The exact test over [t, t + dt] of a step at constant speed: each piece between
        waypoints, for its share of dt (``check_pieces``); True at the first collision."""
        total = sum(math.dist(a, b) for a, b in zip(moved, moved[1:]))
        if total <= 0:
            return self.check_pieces([(pos, pos, t, self.dt)])
        pieces = []
        tau = t
        for a, b in zip(moved, moved[1:]):
            span = self.dt * (math.dist(a, b) / total)
            pieces.append((a, b, tau, span))
            tau += span
        return self.check_pieces(pieces)

    def check_pieces(self, pieces: List[Tuple[Point, Point, float, float]]) -> bool:
        """The exact swept test of each (a, b, start, span) piece (a = b: standing still) against
        each obstacle's motion; updates the minimum clearance; True at the first collision."""
        collided = False
        for a0, b0, tau0, span0 in pieces:
            for o, v, appears, disappears in self.motions:
                part = window_part(a0, b0, tau0, span0, appears, disappears)
                if part is None:
                    continue
                a, b, tau, span = part
                m = o if v == (0.0, 0.0) else o.shifted(v[0] * tau, v[1] * tau)
                d = SWEPT.swept_clearance(m, v, a, b, span, self.r)
                self.min_clear = min(self.min_clear, d)
                # A point robot's clearance is 0 wherever it meets the obstacle: inside or not,
                # the segments' policy decides (deeper than tol).
                hit = d < -self.tol or (
                    self.r <= self.tol
                    and d <= 0.0
                    and SWEPT.swept_blocks(m, v, a, b, span, self.r, self.tol)
                )
                if hit and not collided:
                    collided, self.t_hit = True, tau
            if not collided and self.union_blocks(a0, b0, tau0, span0):
                collided, self.t_hit = True, tau0
        return collided

    def union_blocks(self, a: Point, b: Point, tau: float, span: float) -> bool:
        """A point robot touching a mover: is it inside the union of what it touches over the
        piece (a wall of touching movers, a mover flush with a wall or the frame)?"""
        if self.union is None:  # asked once a run: a disc robot or no mover needs no union test
            needed = self.r <= self.tol and self.scenario.dynamic
            env = SWEPT.environment(static_part(self.scenario)) if needed else None
            self.union = (env, movers(self.scenario)) if needed else ()
        if not self.union:
            return False
        env, ms = self.union
        return SWEPT.union_blocks(env, ms, a, b, tau, span)

    def result(self, traj, status: str, collided: bool, t: float, pos: Point, **extra: Any):
        """The SimulationResult of a run that ended at time t at pos."""
        return SimulationResult(
            trajectory=np.array(traj),
            replans=self.replans,
            min_clearance=self.min_clear,
            collided=collided,
            collision_time=self.t_hit,
            reached_goal=math.dist(pos, self.scenario.goal) <= 1e-9,
            status=status,
            final_time=t,
            **extra,
        )


#: Timed planning: the snapshots of the obstacles planned around are those at t, t + STEP, ...
#: up to t + HORIZON (seconds), each a roadmap query whose path is then timed (the core's
#: ``timing::SNAPSHOTS``, what a plan in time seeds from, are the same).
SNAPSHOT_STEP = 0.5
SNAPSHOT_HORIZON = 8.0
#: Tries of the local search on the chosen schedule's arrival (``gapath_rs.time_path(refine=)``).
REFINE_ITERATIONS = 200


def _route_distance(a: List[Point], b: List[Point]) -> float:
    """The larger of the two one-sided distances between the waypoints of a and the segments of b
    (a discrete Hausdorff distance): how far apart two routes are."""

    def to_segment(x: Point, u: Point, v: Point) -> float:
        dx, dy = v[0] - u[0], v[1] - u[1]
        l2 = dx * dx + dy * dy
        f = 0.0 if l2 == 0 else min(max(((x[0] - u[0]) * dx + (x[1] - u[1]) * dy) / l2, 0.0), 1.0)
        return math.dist(x, (u[0] + f * dx, u[1] + f * dy))

    def one(p: List[Point], q: List[Point]) -> float:
        if len(q) == 1:
            return max(math.dist(x, q[0]) for x in p)
        return max(min(to_segment(x, u, v) for u, v in zip(q, q[1:])) for x in p)

    return max(one(a, b), one(b, a))


class _TimedRun(_Run):
    """Planning in time: candidate routes (the roadmap's paths around the obstacles where they
    will be at a ladder of future times, the rest of the route followed, and at the start or when
    blocked the GA's plan in time), each timed against the obstacles' known motion (waits where
    needed, every leg checked exactly; one core call, ``timed_replan``); the earliest arrival is
    followed, and a later candidate replaces it only when it arrives earlier by ``switch_margin``
    of the remaining time."""

    def __init__(self, *args, switch_margin: float, replan_period: float) -> None:
        super().__init__(*args)
        from .timing import movers, static_part

        self.switch_margin = switch_margin
        self.replan_period = replan_period
        self.movers = movers(self.scenario)
        self.static = static_part(self.scenario)
        self.static_env = self.backend.environment(self.static, self.planner.config)
        self.schedule: Any = None  # the TimedPath being followed
        self.switches = 0
        self.last_check = 0.0

    def rest(self, t: float, pos: Point) -> List[Point]:
        """The rest of the route followed, from pos at time t (its waypoints not yet reached)."""
        s = self.schedule
        return [pos] + [pair(p) for p, a in zip(s.path, s.arrive) if a > t]

    def ga_route(self, t: float, pos: Point) -> Optional[List[Point]]:
        """The GA's plan in time from pos at time t (``plan(timed=True)``: its cost is the earliest
        arrival among the obstacles' known motion, at the simulation's speed), or None when it
        found no free path."""
        self.bound_planner()
        cfg, b = self.planner.config, self.backend
        here = self.scenario.with_ends(start=pos)
        try:
            env = b.environment(here, cfg, pace_of(cfg, t, self.speed), self.deadline)
        except TimeoutError:  # the wall-clock limit passed while it was built
            return None
        if not env.point_free(pos):
            return None
        r = b.run(env, pos, here.goal, self.planner.method, self.planner.seed, cfg)
        if int(r.infeasible_segments) > 0:
            return None
        return [pair(p) for p in r.path]

    def earliest(self, t: float, pos: Point, extra: List[List[Point]]):
        """The earliest schedule among the roadmap's snapshot routes and ``extra`` (one core
        call), with the number of routes timed."""
        from .timing import of_record

        count, found = core_of(self.backend, NO_TIME).timed_replan(
            self.static_env, self.traffic(t), pos, self.scenario.goal,
            SNAPSHOT_STEP, SNAPSHOT_HORIZON, extra,
        )  # fmt: skip
        return count, (None if found is None else of_record(found, self.speed))

    def traffic(self, t: float) -> Traffic:
        """The movers, and the pace from time t at the simulation's speed."""
        return Traffic(self.movers, pace_of(self.planner.config, t, self.speed))

    def timed(self, route: List[Point], t: float, refine: int = 0):
        from .timing import of_record

        core = core_of(self.backend, NO_TIME)
        found = core.time_path(self.static_env, self.traffic(t), route, refine, 0)
        return None if found is None else of_record(found, self.speed)

    def plan_timed(self, t: float, pos: Point, reason: str) -> None:
        """Choose (or keep) the schedule to follow from pos at time t. The candidates are the
        roadmap's routes around the obstacles' snapshots and the rest of the route followed; the
        GA replans too at the start, when blocked, and when those give no schedule."""
        t0 = time.perf_counter()
        current = self.schedule
        extra: List[List[Point]] = [] if current is None else [self.rest(t, pos)]
        ga = None if reason == "periodic" else self.ga_route(t, pos)
        count, best = self.earliest(t, pos, extra + ([] if ga is None else [ga]))
        if best is None and reason == "periodic":
            ga = self.ga_route(t, pos)
            if ga is not None:
                best = self.timed(ga, t)
                count += 1
        keep = current is not None and reason == "periodic"
        if keep and best is not None:
            remaining = max(current.arrival - t, 0.0)
            keep = best.arrival >= current.arrival - self.switch_margin * remaining
        if not keep and best is not None:  # adopted: its arrival refined (waypoints moved, ...)
            best = self.timed([pair(p) for p in best.path], t, REFINE_ITERATIONS)
        if not keep:
            if best is not None and current is not None:
                if (
                    _route_distance(self.rest(t, pos), [pair(p) for p in best.path])
                    > 0.01 * self.diag
                ):
                    self.switches += 1
            self.schedule = best
        self.replans.append(
            {
                "time": t,
                "reason": reason,
                "latency_s": time.perf_counter() - t0,
                "routes": count,
                "feasible": self.schedule is not None,
                "status": "kept" if keep else ("timed" if best is not None else "no_schedule"),
                "length": math.nan
                if self.schedule is None
                else float(np.sum(np.hypot(*np.diff(self.schedule.path, axis=0).T))),
                "arrival": math.nan if self.schedule is None else self.schedule.arrival,
                "path": None if self.schedule is None else self.schedule.path.tolist(),
            }
        )

    def pieces(self, t: float, dt: float) -> List[Tuple[Point, Point, float, float]]:
        """The schedule's motion over [t, t + dt] as (a, b, start, span) pieces (a = b: waiting)."""
        s = self.schedule
        marks = [t] + [float(x) for x in np.concatenate([s.arrive, s.depart]) if t < x < t + dt]
        marks = sorted(set(marks)) + [t + dt]
        out = []
        for u, v in zip(marks, marks[1:]):
            out.append((s.position(u), s.position(v), u, v - u))
        return out


def _simulate_timed(run: _TimedRun, horizon: float, dt: float) -> SimulationResult:
    scenario, goal = run.scenario, run.scenario.goal
    t, pos = 0.0, scenario.start
    run.plan_timed(0.0, pos, "initial")
    traj = [(0.0, pos[0], pos[1])]
    collided = False
    status = "horizon"
    next_check = run.replan_period
    for _ in range(int(math.ceil(horizon / dt - 1e-9))):
        if math.dist(pos, goal) <= 1e-9:
            status = "reached"
            break
        if run.expired():
            status = "time_limit"
            break
        if run.schedule is None:
            run.plan_timed(t, pos, "blocked")
        elif t >= next_check - 1e-12:
            run.plan_timed(t, pos, "periodic")
            next_check = t + run.replan_period
        if run.schedule is None:
            pieces = [(pos, pos, t, dt)]
        else:
            pieces = run.pieces(t, dt)
        collided = run.check_pieces(pieces)
        t += dt
        pos = pieces[-1][1]
        traj.append((t, pos[0], pos[1]))
        if collided:
            status = "collision"
            break
    else:
        if math.dist(pos, goal) <= 1e-9:
            status = "reached"
    if status == "horizon" and run.schedule is None:
        status = "trapped"
    return run.result(traj, status, collided, t, pos, route_switches=run.switches, timed=True)


def simulate(
    scenario: Scenario,
    speed: float = 10.0,
    dt: float = 0.1,
    horizon: float = 60.0,
    lookahead: float = 2.0,
    method: str = "proposed",
    seed: int = 0,
    backend: Backend = CORE,
    timed: Optional[bool] = None,
    switch_margin: float = 0.1,
    replan_period: float = 1.0,
    wall_limit_s: Optional[float] = None,
    **config: Any,
) -> SimulationResult:
    """Run the robot from start to goal. speed: units per second; dt: step in seconds; horizon: the most
    simulated seconds; lookahead: seconds of path ahead that must stay feasible (checked against the
    obstacles now and where they will be ``lookahead`` seconds later). method, seed, backend and the
    other keywords (planner options) are those of ``gapath_rs.plan``.

    timed: plan in time with the obstacles' known motion (None, the default: when the scenario
    has moving obstacles; False: the space-only replanner below): candidate routes (the roadmap's paths
    around the obstacles where they will be every 0.5 s over the next 8 s, the rest of the route
    followed, and at the start or when blocked the GA's plan in time, ``plan(timed=True)``) each
    get the earliest schedule with waits (``gapath_rs.time_path``, every leg checked exactly), the
    earliest arrival is followed; every ``replan_period`` seconds the candidates are timed again,
    and a new route replaces the one followed only when it arrives earlier by ``switch_margin`` (a
    fraction) of the remaining time, so the robot does not flip between sides of an obstacle.

    wall_limit_s: the most wall-clock seconds the whole simulation may take (None: no bound but
    the step cap and each plan's ``time_limit_s``); every plan gets at most what is left of it, and
    when it passes the simulation stops with status 'time_limit' and the trajectory so far."""
    started = time.perf_counter()
    scenario = check_scenario(scenario)
    if timed is None:
        timed = scenario.dynamic
    _check_simulation(
        wall_limit_s, speed, dt, horizon, lookahead, timed, replan_period, switch_margin
    )
    deadline = None if wall_limit_s is None else started + float(wall_limit_s)
    backend = check_backend(backend)
    planner = Planner(scenario.at_time(0.0), method=method, seed=seed, backend=backend, **config)
    try:
        start_env = backend.environment(planner.scenario, planner.config, deadline=deadline)
    except TimeoutError:  # the limit passed before the first environment was built
        run = _Run(scenario, speed, dt, lookahead, planner, backend)
        return run.result([(0.0, *scenario.start)], "time_limit", False, 0.0, scenario.start)
    if not start_env.point_free(scenario.start):
        raise ValueError("start: inside an obstacle at time 0")
    if timed:
        trun = _TimedRun(
            scenario,
            speed,
            dt,
            lookahead,
            planner,
            backend,
            switch_margin=float(switch_margin),
            replan_period=float(replan_period),
        )
        trun.deadline = deadline
        return _simulate_timed(trun, horizon, dt)
    run = _Run(scenario, speed, dt, lookahead, planner, backend)
    run.deadline = deadline
    return _simulate_static(run, scenario, speed, dt, horizon)


def _check_simulation(
    wall_limit_s, speed, dt, horizon, lookahead, timed, replan_period, switch_margin
) -> None:
    """``simulate``'s settings checked (errors name the argument)."""
    if wall_limit_s is not None and (
        isinstance(wall_limit_s, bool)
        or not isinstance(wall_limit_s, (int, float))
        or not (finite(wall_limit_s) and wall_limit_s > 0)
    ):
        raise ValueError(
            f"wall_limit_s: must be a positive number of seconds, got {_short(wall_limit_s)}"
        )
    _check_timing(speed=speed, dt=dt, horizon=horizon, lookahead=lookahead)
    if not isinstance(timed, bool):
        raise TypeError(f"timed: expected True or False, got {type(timed).__name__}")
    _check_timing(replan_period=replan_period, horizon=horizon, dt=dt)
    if (
        isinstance(switch_margin, bool)
        or not isinstance(switch_margin, (int, float))
        or not (0.0 <= switch_margin < 1.0)
    ):
        raise ValueError(f"switch_margin: must be a fraction in [0, 1), got {switch_margin!r}")


def _simulate_static(
    run: "_Run", scenario: Scenario, speed: float, dt: float, horizon: float
) -> SimulationResult:
    """The robot following its path, replanned when it is blocked within the lookahead, step by
    step until it reaches the goal, collides, runs out of time or of horizon."""
    goal = scenario.goal
    t = 0.0
    pos = scenario.start
    path = run.plan(0.0, pos, "initial")
    traj = [(0.0, pos[0], pos[1])]
    collided = False
    status = "horizon"
    n_steps = int(math.ceil(horizon / dt - 1e-9))
    for _ in range(n_steps):
        if math.dist(pos, goal) <= 1e-9:
            status = "reached"
            break
        if run.expired():
            status = "time_limit"
            break
        if path is None or not run.window_free(path, t):
            path = run.plan(t, pos, "blocked" if path is None else "lookahead")
        if path is None:
            moved = [pos, pos]  # no feasible path: hold position
        else:
            moved, path = _advance(path, speed * dt)
        collided = run.check_step(moved, pos, t)
        t += dt
        pos = moved[-1]
        traj.append((t, pos[0], pos[1]))
        if collided:
            status = "collision"
            break
    else:
        if math.dist(pos, goal) <= 1e-9:
            status = "reached"
    if status == "horizon" and path is None:
        status = "trapped"
    return run.result(traj, status, collided, t, pos)


#: Seconds ahead at which ``draw_frame`` outlines where each moving obstacle will be.
GHOSTS_S = (1.0, 2.0, 3.0)
MOVER_COLOUR = "#e07b00"


class _Frames:
    """The artists of an animation's frames: the bounds, fixed obstacles, ends and legend drawn
    once; the movers (with faint outlines of where they will be, ``GHOSTS_S``), the trajectory,
    the plan, the robot and the title updated per step."""

    def __init__(self, scenario: Scenario, sim: SimulationResult, ax: Any) -> None:
        from matplotlib import patches
        from matplotlib.lines import Line2D

        from .plot import outside_legend, plot_scenario

        self.scenario, self.sim, self.ax = scenario, sim, ax
        self.animated = False
        self.movers = [o for o in scenario.obstacles if o.moving]
        fixed = scenario.replace(obstacles=tuple(o for o in scenario.obstacles if not o.moving))
        plot_scenario(fixed, ax, ends=False)
        ax.plot(*scenario.start, marker="s", color="black", ms=7, ls="", label="start")
        ax.plot(*scenario.goal, marker="*", color="black", ms=11, ls="", label="goal")
        (self.plan,) = ax.plot([], [], "--", color="#7f7f7f", lw=1.2, label="current plan")
        (self.driven,) = ax.plot([], [], "-", color="#1f77b4", label="driven so far")
        r = scenario.robot_radius
        width = scenario.bounds[2] - scenario.bounds[0]
        self.robot = patches.Circle(
            scenario.start,
            max(r, 0.005 * width),  # a point robot is drawn as a small disc
            zorder=6,
            color="#2ca02c",
            label=f"robot (radius {r:g})" if r > 0 else "robot (a point, drawn enlarged)",
        )
        ax.add_patch(self.robot)
        self.moving: List[Any] = []
        handles, labels = ax.get_legend_handles_labels()
        if self.movers:
            ahead = ", ".join(f"{g:g}" for g in GHOSTS_S)
            handles += [
                patches.Patch(color=MOVER_COLOUR, alpha=0.85),
                Line2D([], [], color=MOVER_COLOUR, ls="--", lw=1.0, alpha=0.6),
            ]
            labels += ["moving obstacle", f"where it will be in {ahead} s"]
        outside_legend(ax, handles, labels)

    def _add_mover(self, o: Any, ghost: int) -> None:
        from .plot import obstacle_patch

        patch, _ = obstacle_patch(o)
        if ghost:
            patch.set_fill(False)
            patch.set_edgecolor(MOVER_COLOUR)
            patch.set_linestyle("--")
            patch.set_linewidth(1.0)
            patch.set_alpha(0.7 - 0.18 * ghost)
        else:
            patch.set_facecolor(MOVER_COLOUR)
            patch.set_edgecolor(MOVER_COLOUR)
            patch.set_alpha(0.85)
        patch.set_zorder(2)
        patch.set_label("_nolegend_")  # the legend names movers and their outlines once
        patch.set_animated(self.animated)
        self.ax.add_patch(patch)
        self.moving.append(patch)

    def draw(self, k: int) -> None:
        traj, sim = self.sim.trajectory, self.sim
        t = float(traj[k, 0])
        for patch in self.moving:
            patch.remove()
        self.moving = []
        for o in self.movers:
            for g, ahead in enumerate((0.0, *GHOSTS_S)):
                if o.present(t + ahead):
                    self._add_mover(o.moved(t + ahead), g)
        current = next(
            (rp.get("path") for rp in reversed(sim.replans) if rp["time"] <= t + 1e-12), None
        )
        c = np.asarray(current) if current is not None else np.empty((0, 2))
        self.plan.set_data(c[:, 0], c[:, 1])
        self.driven.set_data(traj[: k + 1, 1], traj[: k + 1, 2])
        last = k == len(traj) - 1
        self.robot.center = (traj[k, 1], traj[k, 2])
        self.robot.set_color("#d62728" if sim.collided and last else "#2ca02c")
        outcome = f"  {sim.status}" if last else ""
        self.ax.set_title(f"t = {t:.1f} s of {sim.final_time:.1f} s{outcome}", fontsize=9)

    def animate(self) -> List[Any]:
        """Mark the per-step artists animated (left out of a full draw, for blitting); returns
        them, the title included."""
        self.animated = True
        moving = [self.plan, self.driven, self.robot, self.ax.title]
        for a in moving:
            a.set_animated(True)
        return moving


def draw_frame(scenario: Scenario, sim: SimulationResult, k: int, ax: Any) -> Any:
    """Step ``k`` of a simulation into ``ax``: the obstacles where they are then (the moving ones
    in orange, with dashed outlines of where they will be ``GHOSTS_S`` seconds later), the
    trajectory so far, the plan being followed (the latest replan's path), the robot's disc to
    scale and the time; the outcome only on the last step (a frame must not give the end away).
    Returns the axes."""
    _Frames(scenario, sim, ax).draw(k)
    return ax


def animate(
    scenario: Scenario,
    sim: SimulationResult,
    path: str,
    fps: int = 10,
    max_frames: int = 200,
    progress: bool = False,
) -> None:
    """Write the run as an animated GIF (matplotlib + Pillow): the frames of ``draw_frame`` (at
    most ``max_frames``, evenly spaced over the steps), drawn by updating one figure's moving
    parts and written by Pillow. ``progress`` prints a progress bar on stderr."""
    from PIL import Image

    from .plot import _pyplot

    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7.6, 5.6), dpi=80)
    traj = sim.trajectory
    idx = np.unique(np.linspace(0, len(traj) - 1, min(max_frames, len(traj))).astype(int))
    frames = _Frames(scenario, sim, ax)
    ax.set_title("t = 0.0 s", fontsize=9)  # the title's room, for the layout
    fig.tight_layout()
    moving = frames.animate()
    canvas = fig.canvas
    canvas.draw()  # everything that does not change, once
    background = canvas.copy_from_bbox(fig.bbox)
    images = []
    for i, k in enumerate(idx):
        frames.draw(int(k))
        canvas.restore_region(background)
        for a in [*frames.moving, *moving]:
            ax.draw_artist(a)
        rgba = np.asarray(canvas.buffer_rgba())
        images.append(
            Image.fromarray(rgba[:, :, :3]).quantize(colors=64, method=Image.Quantize.FASTOCTREE)
        )
        if progress:
            done, n = i + 1, len(idx)
            sys.stderr.write(f"\rwriting {path}: [{'#' * (30 * done // n):<30}] {done}/{n} frames")
            sys.stderr.write("\n" if done == n else "")
            sys.stderr.flush()
    plt.close(fig)
    images[0].save(
        path, save_all=True, append_images=images[1:], duration=round(1000 / fps), loop=0
    )
