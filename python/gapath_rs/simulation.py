"""Simulation in a dynamic environment: the robot (a disc of the scenario's robot radius) follows its
path at constant speed while the obstacles move; when the remaining path within a look-ahead window
becomes infeasible, it replans from where it stands (``Planner.replan``, warm-started).

Collisions are checked exactly between steps: over a step (or the part of it between two waypoints)
robot and obstacle both move linearly, so in the obstacle's frame the robot sweeps a segment, and the
disc hits the obstacle iff that segment comes closer than the robot radius — the same closed-form
test (and tolerance) as the planner's. The minimum clearance is measured the same way.
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from .backends import CORE, Backend, check_backend
from .planner import check_scenario
from .replanning import Planner
from .scenario import Scenario

Point = Tuple[float, float]


@dataclass
class SimulationResult:
    """trajectory: (n, 3) array of (t, x, y) at every step. replans: one dict per plan (time, reason,
    latency_s, feasible, status, length). min_clearance: smallest gap between the robot's disc and any
    obstacle over the run (negative when they overlapped). collided / collision_time. reached_goal.
    status: 'reached', 'collision', 'trapped' (no feasible path when the run ended) or 'horizon'."""

    trajectory: np.ndarray
    replans: List[Dict[str, Any]]
    min_clearance: float
    collided: bool
    collision_time: Optional[float]
    reached_goal: bool
    status: str
    final_time: float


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
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
            raise ValueError(f"{name}: must be a positive number, got {v!r}")
    steps = values["horizon"] / values["dt"]
    if steps > MAX_STEPS:
        raise ValueError(
            f"horizon: {values['horizon']:g} s at dt {values['dt']:g} s is {steps:.3g} steps,"
            f" above the {MAX_STEPS} a simulation may take; raise dt or lower horizon"
        )


class _Run:
    """One simulation's state: the scenario, the planner and what has happened so far."""

    def __init__(self, scenario, speed, dt, lookahead, planner, backend) -> None:
        self.scenario = scenario
        self.speed, self.dt, self.lookahead = speed, dt, lookahead
        self.planner = planner
        self.backend = backend
        self.r = scenario.robot_radius
        b = scenario.bounds
        self.tol = 1e-9 * math.hypot(b[2] - b[0], b[3] - b[1])
        self.replans: List[Dict[str, Any]] = []
        self.min_clear = math.inf
        self.t_hit: Optional[float] = None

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
                    if self.backend.swept_clearance(m, (0.0, 0.0), pos, pos, 0.0, 0.0) >= (
                        self.r + self.tol
                    ):
                        obs.append(m)
        return now.replace(obstacles=tuple(obs), start=pos)

    def plan(self, t: float, pos: Point, reason: str) -> Optional[List[Point]]:
        """Plan (or replan) from pos at time t; records it in ``replans``; None: no feasible path."""
        t0 = time.perf_counter()
        snap = self.predicted(t, pos)
        env = self.backend.environment(snap, self.planner.config)
        if not env.point_free(pos) or not env.point_free(self.scenario.goal):
            res = None
        elif reason == "initial" and snap.obstacles == self.planner.scenario.obstacles:
            res = self.planner.plan()
        else:
            res = self.planner.replan(obstacles=snap.obstacles, start=pos)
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
        return [tuple(map(float, p)) for p in res.path]

    def window_free(self, path: List[Point], t: float) -> bool:
        """Is the path's next ``lookahead`` seconds free now, at t + lookahead/2 and t + lookahead?"""
        ahead = _truncate(path, self.speed * self.lookahead)
        for tt in (t, t + 0.5 * self.lookahead, t + self.lookahead):
            env = self.backend.environment(self.scenario.at_time(tt), self.planner.config)
            if any(not env.segment_free(a, b) for a, b in zip(ahead, ahead[1:])):
                return False
        return True

    def check_step(self, moved: List[Point], pos: Point, t: float) -> bool:
        """The exact test over [t, t + dt]: each piece between waypoints against each obstacle's
        motion; updates the minimum clearance; True at the first collision."""
        total = sum(math.dist(a, b) for a, b in zip(moved, moved[1:]))
        tau = t
        pieces = list(zip(moved, moved[1:])) if total > 0 else [(pos, pos)]
        collided = False
        for a, b in pieces:
            span = self.dt * (math.dist(a, b) / total) if total > 0 else self.dt
            for o in self.scenario.obstacles:
                if not (o.present(tau) or o.present(tau + span)):
                    continue
                d = self.backend.swept_clearance(o.moved(tau), o.velocity, a, b, span, self.r)
                self.min_clear = min(self.min_clear, d)
                if d < -self.tol and not collided:
                    collided, self.t_hit = True, tau
            tau += span
        return collided


def simulate(
    scenario: Scenario,
    speed: float = 10.0,
    dt: float = 0.1,
    horizon: float = 60.0,
    lookahead: float = 2.0,
    method: str = "proposed",
    seed: int = 0,
    backend: Backend = CORE,
    **config: Any,
) -> SimulationResult:
    """Run the robot from start to goal. speed: units per second; dt: step in seconds; horizon: the most
    simulated seconds; lookahead: seconds of path ahead that must stay feasible (checked against the
    obstacles now and where they will be ``lookahead`` seconds later). method, seed, backend and the
    other keywords (planner options) are those of ``gapath_rs.plan``."""
    scenario = check_scenario(scenario)
    _check_timing(speed=speed, dt=dt, horizon=horizon, lookahead=lookahead)
    backend = check_backend(backend)
    goal = scenario.goal
    planner = Planner(scenario.at_time(0.0), method=method, seed=seed, backend=backend, **config)
    if not backend.environment(scenario.at_time(0.0), planner.config).point_free(scenario.start):
        raise ValueError("start: inside an obstacle at time 0")
    run = _Run(scenario, speed, dt, lookahead, planner, backend)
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
    return SimulationResult(
        trajectory=np.array(traj),
        replans=run.replans,
        min_clearance=run.min_clear,
        collided=collided,
        collision_time=run.t_hit,
        reached_goal=math.dist(pos, goal) <= 1e-9,
        status=status,
        final_time=t,
    )


def draw_frame(scenario: Scenario, sim: SimulationResult, k: int, ax: Any) -> Any:
    """Step ``k`` of a simulation into ``ax``: the obstacles where they are then, the trajectory so
    far, the plan being followed (the latest replan's path), the robot's disc to scale and the time;
    the outcome only on the last step (a frame must not give the end away). Returns the axes."""
    from matplotlib import patches

    from .plot import plot_scenario

    traj = sim.trajectory
    width = scenario.bounds[2] - scenario.bounds[0]
    r = scenario.robot_radius
    t = traj[k, 0]
    plot_scenario(scenario.at_time(t), ax, label_centres=False, ends=False)
    current = next(
        (rp.get("path") for rp in reversed(sim.replans) if rp["time"] <= t + 1e-12), None
    )
    if current is not None:
        c = np.asarray(current)
        ax.plot(c[:, 0], c[:, 1], "--", color="#7f7f7f", lw=1.2, label="current plan")
    ax.plot(traj[: k + 1, 1], traj[: k + 1, 2], "-", color="#1f77b4", label="driven so far")
    last = k == len(traj) - 1
    ax.add_patch(
        patches.Circle(
            (traj[k, 1], traj[k, 2]),
            max(r, 0.005 * width),  # a point robot is drawn as a small disc
            color="#d62728" if sim.collided and last else "#2ca02c",
            label=f"robot (radius {r:g})" if r > 0 else "robot (a point, drawn enlarged)",
        )
    )
    ax.plot(*scenario.start, marker="s", color="black", ms=7, ls="", label="start")
    ax.plot(*scenario.goal, marker="*", color="black", ms=11, ls="", label="goal")
    outcome = f"  {sim.status}" if last else ""
    ax.set_title(f"t = {t:.1f} s of {sim.final_time:.1f} s{outcome}", fontsize=9)
    ax.legend(fontsize=7, loc="upper left", framealpha=0.85)
    return ax


def animate(
    scenario: Scenario,
    sim: SimulationResult,
    path: str,
    fps: int = 10,
    max_frames: int = 200,
    progress: bool = False,
) -> None:
    """Write the run as an animated GIF (matplotlib + Pillow), one ``draw_frame`` per frame (at most
    ``max_frames``, evenly spaced over the steps). ``progress`` prints a progress bar on stderr
    while the frames are written."""
    from matplotlib import animation

    from .plot import _pyplot

    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 6))
    traj = sim.trajectory
    idx = np.unique(np.linspace(0, len(traj) - 1, min(max_frames, len(traj))).astype(int))

    def frame(k: int):
        ax.clear()
        draw_frame(scenario, sim, k, ax)
        return []

    def report(i: int, n: int) -> None:
        done = i + 1
        bar = "#" * (30 * done // n)
        sys.stderr.write(f"\rwriting {path}: [{bar:<30}] {done}/{n} frames")
        if done == n:
            sys.stderr.write("\n")
        sys.stderr.flush()

    anim = animation.FuncAnimation(fig, frame, frames=list(idx), blit=False)
    anim.save(
        path, writer=animation.PillowWriter(fps=fps), progress_callback=report if progress else None
    )
    plt.close(fig)
