"""The planning API, written once for both implementations: checks the arguments, then delegates to
a backend (``gapath_rs.backends``; the compiled core by default)."""

from __future__ import annotations

import dataclasses
import math
import numbers
import os
import time
from typing import Any, Callable, List, Mapping, Optional, Sequence, Union

import numpy as np

from ._check import pair
from .backends import CORE, NO_TIME, Backend, check_backend, core_of, movers
from .config import Config, check_method, check_seed, time_left
from .params import Pace, Traffic
from .result import PlanResult
from .scenario import Scenario, check_scenario, movers_of
from .smoothing import drivable, smooth
from .timing import EXACT, MAX_WAIT, of_record

ConfigArg = Optional[Union[Config, Mapping[str, Any]]]

#: The share of a plan's time limit kept for smoothing (a turning radius) or timing (in time) the
#: best path found, and at least this many seconds of it (at most a quarter).
FINISH_SHARE = 0.05
FINISH_MIN_S = 0.005
#: The headings tried at a free end of a drivable plan: every 45 degrees, nearest first to the
#: direction in which its path leaves the start (or reaches the goal).
HEADING_STEPS = 8
#: Heading pairs tried at most (the most promising first): a path no pair drives costs a
#: smoothing each.
HEADING_PAIRS = 24


def plan(
    scenario: Scenario,
    method: str = "proposed",
    seed: int = 0,
    config: ConfigArg = None,
    backend: Backend = CORE,
    timed: Optional[bool] = None,
    **overrides: Any,
) -> PlanResult:
    """Plan a path from ``scenario.start`` to ``scenario.goal`` with the GA (Rust core, GIL released).

    method: 'proposed' (the paper's improved GA), 'traditional' (its baseline) or 'ours' (the
        proposed GA seeded with the global roadmap's shortest path and routes through its corners
        near it, with a stall stop; see README).
    seed: integer in [0, 2**64); the same seed and config give the same result on any thread count.
    config / overrides: a Config or mapping and/or keyword options (population_size, max_generations,
        crossover_rate, mutation_rate, n_waypoints, weights, time_limit_s, stop_tolerance, max_speed,
        max_turn_rate, safety_margin, preferred_clearance, min_turn_radius, start_heading,
        goal_heading; see ``Config``). With min_turn_radius, the cost is the smoothed path's and the
        result's ``smooth`` holds it (``gapath_rs.smooth``).
    backend: ``gapath_rs.backends.CORE`` (default) or ``REFERENCE`` (the pure-Python oracle of
        the paper's planner: the same runs, slower; it refuses min_turn_radius, footprints and
        planning in time with a ValueError).
    timed: plan in time among the scenario's moving obstacles (their known motion from time 0);
        None (the default): when the scenario has any, so that no plan is reported feasible
        that meets a mover later. False plans around them where they are at t = 0 and says so
        (``PlanResult.movers_left_out``). With timed,
        the cost's length term becomes the distance the robot drives at config.max_speed until its
        earliest arrival, waits included (``gapath_rs.time_path``), a path with no schedule counts
        as infeasible, and method 'ours' also seeds the roadmap's routes around where the obstacles
        will be. The result's ``schedule`` is that timed path (a ``TimedPath``).
    Raises TypeError/ValueError naming the bad argument; an unreachable goal is not an error: the
    result then has feasible=False and status 'no_feasible_path'. config.time_limit_s bounds the
    environment's first build too (then the run gets what is left): a limit that passes while it
    is built gives status 'time_limit' and the straight path, unchecked (``PlanResult.unplanned``).
    """
    started = time.perf_counter()
    scenario = check_scenario(scenario)
    method, seed = check_method(method), check_seed(seed)
    timed = check_timed(timed, scenario)
    cfg = Config.resolve_for(scenario, config, **overrides)
    b = check_backend(backend)
    pace = pace_of(cfg, 0.0) if timed else None
    deadline = None if cfg.time_limit_s is None else started + cfg.time_limit_s
    with scenario.named_errors():
        try:
            env = b.environment(scenario, cfg, pace, deadline)
        except TimeoutError:
            return PlanResult.unplanned(scenario.start, scenario.goal, method, seed, cfg, started)
        r = b.run(env, scenario.start, scenario.goal, method, seed, run_config(cfg, started, timed))
    result = PlanResult.from_run(r, method, seed, cfg)
    return finished(result, scenario, b, env, pace, started)


def run_config(cfg: Config, started: float, timed: bool) -> Config:
    """The GA's config: what the build left of the limit, less a share for smoothing or timing
    its best path (the result's drivable path, its schedule) when it has those to do, which
    would otherwise find the limit passed."""
    run_cfg = cfg.left_since(started)
    finish = timed or cfg.min_turn_radius > 0.0
    if not finish or cfg.time_limit_s is None or run_cfg.time_limit_s is None:
        return run_cfg
    keep = max(FINISH_SHARE * cfg.time_limit_s, min(0.25 * cfg.time_limit_s, FINISH_MIN_S))
    return dataclasses.replace(run_cfg, time_limit_s=max(run_cfg.time_limit_s - keep, 1e-9))


def finished(
    result: PlanResult,
    scenario: Scenario,
    b: Backend,
    env: Any,
    pace: Optional[Pace],
    started: Optional[float] = None,
) -> PlanResult:
    """A GA's result with what ``plan`` adds: its drivable path (a turning radius; free headings
    searched), and in time its schedule (at ``pace``), else the count of movers it left out."""
    result = drivable(result, scenario, b, started)
    if pace is not None:
        result = scheduled(result, env, scenario, b, pace, started)
    else:
        result.movers_left_out = movers_of(scenario)
    return with_free_headings(result, scenario, b, started)


def heading_pairs(path: np.ndarray, start_heading: Optional[float], goal_heading: Optional[float]):
    """The (start, goal) headings to try for a path with a free end, most promising first: a
    free end's candidates every 360/HEADING_STEPS degrees, nearest first to its leg's direction."""

    def options(given: Optional[float], a: np.ndarray, b: np.ndarray) -> List[float]:
        if given is not None:
            return [given]
        d = math.atan2(float(b[1] - a[1]), float(b[0] - a[0]))
        step = 2.0 * math.pi / HEADING_STEPS
        ks = sorted(
            range(-(HEADING_STEPS // 2) + 1, HEADING_STEPS // 2 + 1), key=lambda k: (abs(k), k)
        )
        return [math.remainder(d + k * step, 2.0 * math.pi) for k in ks]

    starts = options(start_heading, path[0], path[1])
    goals = options(goal_heading, path[-2], path[-1])
    pairs = [(i + j, i, hs, hg) for i, hs in enumerate(starts) for j, hg in enumerate(goals)]
    return [(hs, hg) for _, _, hs, hg in sorted(pairs)]


def with_free_headings(
    result: PlanResult, scenario: Scenario, b: Backend, started: Optional[float] = None
) -> PlanResult:
    """A drivable plan whose free headings (start_heading or goal_heading None) left it not
    drivable: its path smoothed with the first HEADING_PAIRS heading pairs (``heading_pairs``),
    the shortest drivable one kept; the result's config then names the headings its smoothed
    path has (a free heading is the planner's to choose). Within what is left of the time
    limit; unchanged when no pair drives it."""
    cfg = result.config
    free = cfg.start_heading is None or cfg.goal_heading is None
    if cfg.min_turn_radius <= 0.0 or not free or not result.feasible or result.smooth is None:
        return result
    if result.smooth.drivable:
        return result
    found = None
    try:
        pairs = heading_pairs(result.path, cfg.start_heading, cfg.goal_heading)
        for hs, hg in pairs[:HEADING_PAIRS]:
            s = smooth(
                scenario, result.path, cfg.min_turn_radius, hs, hg, b, cfg.left_since(started)
            )
            if s.drivable and (found is None or s.length < found[2].length):
                found = (hs, hg, s)
    except TimeoutError:
        pass  # the pairs smoothed by then
    if found is not None:
        result.smooth = found[2]
        result.config = dataclasses.replace(cfg, start_heading=found[0], goal_heading=found[1])
    return result


def check_timed(timed: Any, scenario: Scenario) -> bool:
    """Whether to plan ``scenario`` in time: ``timed``, or (None) whether anything in it moves;
    TypeError unless True, False or None."""
    if timed is None:
        return scenario.dynamic
    if not isinstance(timed, bool):
        raise TypeError(f"timed: expected True, False or None, got {type(timed).__name__}")
    return timed


def pace_of(cfg: Config, t0: float, speed: Optional[float] = None) -> Pace:
    """The pace of a plan in time from t0 (s) at ``speed`` (units/s; None: config.max_speed)."""
    speed = float(cfg.max_speed if speed is None else speed)
    return Pace(float(t0), speed, EXACT, MAX_WAIT, cfg.stay_at_goal)


def scheduled(
    result: PlanResult,
    env: Any,
    scenario: Scenario,
    b: Backend,
    pace: Pace,
    started: Optional[float] = None,
) -> PlanResult:
    """``result`` with the schedule its cost was of (at ``pace``: see ``pace_of``); a path
    that cannot be timed is not feasible. Within what is left of the config's time limit since
    ``started``: a limit that passes first leaves no schedule, not feasible, status 'time_limit'."""
    pts = [pair(p) for p in result.path]
    left = time_left(result.config.time_limit_s, started)
    try:
        traffic = Traffic(movers(scenario), pace)
        found = core_of(b, NO_TIME).time_path(env, traffic, pts, time_limit_s=left)
    except TimeoutError:
        result.schedule, result.feasible, result.status = None, False, "time_limit"
        return result
    result.schedule = None if found is None else of_record(found, pace.speed)
    if found is None and result.feasible:
        result.feasible = False
        result.status = "no_feasible_path"
    return result


def plan_many(
    scenarios: Sequence[Scenario],
    method: str = "proposed",
    seeds: Union[int, Sequence[int]] = 0,
    config: ConfigArg = None,
    backend: Backend = CORE,
    progress: Union[bool, Callable[[int, int], Any]] = False,
    timed: Optional[bool] = None,
    **overrides: Any,
) -> List[PlanResult]:
    """Plan many scenarios (in parallel on the Rust core's threads, GIL released); results in input
    order, each identical to ``plan(scenarios[i], method, seeds[i], ..., timed=timed)``.

    seeds: one seed for all, or one per scenario. progress: ``True`` for a bar on stderr (tqdm,
    the ``cli`` extra), or a callable ``progress(done, total)``; with either, the scenarios are
    planned in batches of a few per core, each call after a batch. timed: as for ``plan``, per
    scenario (None: in time those with moving obstacles). The other options are those of
    ``plan``.
    """
    scenarios = [check_scenario(sc, f"scenarios[{i}]") for i, sc in enumerate(scenarios)]
    if isinstance(seeds, numbers.Integral) and not isinstance(seeds, bool):
        seed_list = [check_seed(seeds)] * len(scenarios)
    else:
        seed_list = [check_seed(s) for s in seeds]  # type: ignore[union-attr]
        if len(seed_list) != len(scenarios):
            raise ValueError(
                f"seeds: expected one per scenario ({len(scenarios)}), got {len(seed_list)}"
            )
    method = check_method(method)
    timed_list = [check_timed(timed, sc) for sc in scenarios]
    cfgs = [Config.resolve_for(sc, config, **overrides) for sc in scenarios]
    b = check_backend(backend)
    report = _progress_callback(progress, len(scenarios))
    results: List[Any] = [None] * len(scenarios)
    done = 0
    # Scenarios of maps may default to different clearances: one batch per config.
    for cfg in dict.fromkeys(cfgs):
        idx = [i for i, c in enumerate(cfgs) if c == cfg]
        paces = [pace_of(cfg, 0.0) if timed_list[i] else None for i in idx]
        envs = [b.environment(scenarios[i], cfg, pc) for i, pc in zip(idx, paces)]
        tasks = [
            (env, scenarios[i].start, scenarios[i].goal, seed_list[i]) for i, env in zip(idx, envs)
        ]
        runs = _run_batches(b, tasks, method, cfg, report, done, len(scenarios))
        done += len(runs)
        for i, r, env, pc in zip(idx, runs, envs, paces):
            res = PlanResult.from_run(r, method, seed_list[i], cfg)
            results[i] = finished(res, scenarios[i], b, env, pc)
    if report is not None and not scenarios:
        report(0, 0)
    return results


def _progress_callback(progress: Any, total: int) -> Optional[Callable[[int, int], Any]]:
    """The ``progress(done, total)`` to call, from ``plan_many``'s argument (None: none)."""
    if progress is False or progress is None:
        return None
    if progress is True:
        try:
            from tqdm import tqdm
        except ImportError:  # pragma: no cover - depends on the installation
            raise ImportError("progress=True needs tqdm: pip install 'gapath_rs[cli]'") from None
        bar = tqdm(total=total, unit="plan")

        def update(done: int, _total: int) -> None:
            bar.update(done - bar.n)
            if done == _total:
                bar.close()

        return update
    if not callable(progress):
        raise TypeError(
            f"progress: expected True, False or a callable, got {type(progress).__name__}"
        )
    return progress


def _run_batches(
    b: Backend, tasks: List[Any], method: str, cfg: Config, progress: Any, done: int, total: int
) -> List[Any]:
    """``b.run_many`` over ``tasks``, in batches of 4 a core when there is a progress callback
    (called with ``done`` + the runs so far, of ``total``)."""
    if progress is None:
        return b.run_many(tasks, method, cfg)
    size = 4 * (os.cpu_count() or 1)
    runs: List[Any] = []
    for k in range(0, len(tasks), size):
        runs.extend(b.run_many(tasks[k : k + size], method, cfg))
        progress(done + len(runs), total)
    return runs


def roadmap_path(
    scenario: Scenario,
    backend: Backend = CORE,
    config: ConfigArg = None,
    **overrides: Any,
) -> Optional[np.ndarray]:
    """The shortest path from start to goal on the global roadmap (ours, what method 'ours' seeds its
    population with): the reduced visibility graph of every obstacle's convex corners, pushed out by
    1e-6 of the diagonal for a point robot and onto the outer polygon of the rounded corner (its
    ends exactly the radius from the edges, so a corridor exactly 2r wide stays open) for a disc,
    searched by A* (Rust, GIL released).

    Returns a float64 array (n, 2) from start to goal (workspace units; the one point ``[start]``
    when start == goal), or None when the goal cannot be reached. Exact for a point robot among
    rectangles and polygons up to the push-out; circles are approximated by a circumscribed
    16-gon (at most 0.26% longer around them); with a robot radius it is conservative at corners
    (see the README). Of the options (as for ``plan``), ``safety_margin`` applies: the path keeps
    it from every obstacle, and ``time_limit_s`` (seconds, the environment's first build
    included): past it, TimeoutError (the core; the reference searches in full). Raises
    ValueError for a start or goal that is outside the bounds or inside an obstacle (or its
    margin); Ctrl-C stops the search (KeyboardInterrupt).
    """
    started = time.perf_counter()
    scenario = check_scenario(scenario)
    cfg = Config.resolve(config, **overrides)
    b = check_backend(backend)
    limit = cfg.time_limit_s
    try:
        with scenario.named_errors():
            env = b.environment(scenario, cfg, deadline=None if limit is None else started + limit)
            env.check_endpoint(scenario.start, "start")
            env.check_endpoint(scenario.goal, "goal")
        inner = b.roadmap_path(env, scenario.start, scenario.goal, time_left(limit, started))
    except TimeoutError:
        raise TimeoutError(
            f"roadmap_path: the time limit of {limit:g} s passed before the search ended"
            f" (environment build included)"
        ) from None
    if inner is None:
        return None
    if scenario.start == scenario.goal:
        return np.array([scenario.start], dtype=float)  # the one-point path, length 0
    return np.array([scenario.start, *inner, scenario.goal], dtype=float)
