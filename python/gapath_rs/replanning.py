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

from .backends import CORE, Backend, check_backend
from .config import Config, check_method, check_seed
from .result import PlanResult
from .scenario import Obstacle, Scenario, check_scenario, movers_of, obstacle_from_dict
from .smoothing import drivable

GOLDEN = 0x9E3779B97F4A7C15
MASK = (1 << 64) - 1


class Planner:
    """A planner that keeps its population between calls (Rust core by default; GIL released while
    planning).

    scenario: the problem (a dynamic scenario is taken at time 0). method, seed, config/options,
    backend: as for ``gapath_rs.plan``. ``last`` is the last result, ``scenario`` the problem it
    solved.
    """

    def __init__(
        self,
        scenario: Scenario,
        method: str = "proposed",
        seed: int = 0,
        config: Optional[Union[Config, Mapping[str, Any]]] = None,
        backend: Backend = CORE,
        **overrides: Any,
    ) -> None:
        scenario = check_scenario(scenario)
        self.scenario = scenario.at_time(0.0) if scenario.dynamic else scenario
        #: The moving obstacles planned around where they are at t = 0 (see ``movers_left_out``).
        self._movers = movers_of(scenario)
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
        with scenario.named_errors():
            r = b.run(
                b.environment(scenario, self.config),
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
        self.last = drivable(PlanResult.from_run(r, self.method, seed, self.config), scenario, b)
        self.last.movers_left_out = max(self._movers, movers_of(scenario))
        return self.last

    def plan(self) -> PlanResult:
        """Plan from scratch on the current scenario."""
        return self._go(self.scenario, warm=False)

    def replan(
        self,
        obstacles: Optional[Sequence[Union[Obstacle, Mapping[str, Any]]]] = None,
        start: Optional[Sequence[float]] = None,
        goal: Optional[Sequence[float]] = None,
        warm: bool = True,
    ) -> PlanResult:
        """Plan again after a change: new ``obstacles`` (the whole list), a new ``start`` (where the robot
        now is) and/or ``goal``; warm-started from the last population unless ``warm=False``."""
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
