"""Stateful planning for changing environments: ``Planner.plan()`` then ``Planner.replan(...)``, which
warm-starts from the last population (its individuals continued from the robot's new start, repaired
where the change made them infeasible) instead of starting over.

The replans of one Planner draw from seed_k = seed + k * 0x9E3779B97F4A7C15 (mod 2**64) for the k-th
call, so a sequence of calls is reproducible, and the Planner on either backend (the compiled core,
or ``gapath_rs.reference.Planner``) agrees call for call. The population stays with the backend
between calls (an opaque handle on the core: it never crosses into Python).
"""

from __future__ import annotations

from typing import Any, Mapping, Optional, Sequence, Union

from ._check import real
from .backends import CORE, Backend, check_backend
from .config import Config, check_method, check_seed
from .planner import check_timed, pace_of, scheduled
from .result import PlanResult
from .scenario import Obstacle, Scenario, check_scenario, movers_of, obstacle_from_dict
from .smoothing import drivable

GOLDEN = 0x9E3779B97F4A7C15
MASK = (1 << 64) - 1


class Planner:
    """A planner that keeps its population between calls (Rust core by default; GIL released while
    planning).

    scenario: the problem. method, seed, config/options, backend, timed: as for
    ``gapath_rs.plan``: in time (None, the default: when anything in the scenario moves) each
    plan is costed by its arrival among the movers' known motion, from the time the robot is at
    its start (0 s, then ``replan``'s ``t``), and its result has the ``schedule``; in space, a
    dynamic scenario is taken at time 0. ``last`` is the last result, ``scenario`` the problem
    it solved.
    """

    def __init__(
        self,
        scenario: Scenario,
        method: str = "proposed",
        seed: int = 0,
        config: Optional[Union[Config, Mapping[str, Any]]] = None,
        backend: Backend = CORE,
        timed: Optional[bool] = None,
        **overrides: Any,
    ) -> None:
        scenario = check_scenario(scenario)
        self.timed = check_timed(timed, scenario)
        in_space = scenario.dynamic and not self.timed
        self.scenario = scenario.at_time(0.0) if in_space else scenario
        #: The moving obstacles planned around where they are at t = 0 (see ``movers_left_out``).
        self._movers = movers_of(scenario) if in_space else 0
        #: When the robot is at the scenario's start (seconds; plans in time start then).
        self.t = 0.0
        self.method = check_method(method)
        self.seed = check_seed(seed)
        self.config = Config.resolve_for(scenario, config, **overrides)
        self.backend = check_backend(backend)
        self.calls = 0
        self.population: Any = None
        self.last: Optional[PlanResult] = None

    def _seed(self) -> int:
        return (self.seed + self.calls * GOLDEN) & MASK

    def _go(self, scenario: Scenario, warm: bool) -> PlanResult:
        seed = self._seed()
        b = self.backend
        previous = self.population if warm and self.population else None
        pace = pace_of(self.config, self.t) if self.timed else None
        with scenario.named_errors():
            env = b.environment(scenario, self.config, pace)
            r = b.run(
                env,
                scenario.start,
                scenario.goal,
                self.method,
                seed,
                self.config,
                previous,
            )
        self.calls += 1
        self.scenario = scenario
        self.population = r.population
        result = drivable(PlanResult.from_run(r, self.method, seed, self.config), scenario, b)
        if pace is None:
            result.movers_left_out = max(self._movers, movers_of(scenario))
        else:
            result = scheduled(result, env, scenario, b, pace)
        self.last = result
        return result

    def plan(self) -> PlanResult:
        """Plan from scratch on the current scenario."""
        return self._go(self.scenario, warm=False)

    def replan(
        self,
        obstacles: Optional[Sequence[Union[Obstacle, Mapping[str, Any]]]] = None,
        start: Optional[Sequence[float]] = None,
        goal: Optional[Sequence[float]] = None,
        warm: bool = True,
        t: Optional[float] = None,
    ) -> PlanResult:
        """Plan again after a change: new ``obstacles`` (the whole list), a new ``start`` (where the robot
        now is) and/or ``goal``; warm-started from the last population unless ``warm=False``.
        t: the time (seconds) at which the robot is at the start, for a planner in time (None:
        the last call's); ValueError when given to one in space."""
        if t is not None:
            if not self.timed:
                raise ValueError("t: only a Planner in time (timed=True) takes the time")
            self.t = real(t, "t")
        changes: dict = {}
        if obstacles is not None:
            changes["obstacles"] = tuple(
                o if not isinstance(o, Mapping) else obstacle_from_dict(o, f"obstacles[{i}]")
                for i, o in enumerate(obstacles)
            )
        if start is not None:
            changes["start"] = tuple(start)
        if goal is not None:
            changes["goal"] = tuple(goal)
        if "obstacles" in changes:
            self._movers = 0  # the new list's own movers are counted in the run
            scenario = self.scenario.replace(**changes)
        elif changes:  # only the ends moved: the prepared environment is reused
            scenario = self.scenario.with_ends(changes.get("start"), changes.get("goal"))
        else:
            scenario = self.scenario
        return self._go(scenario, warm=warm)
