"""The compiled planner's Python face: checks the arguments, then delegates to ``gapath_rs._core``."""

from __future__ import annotations

from typing import Any, Mapping, Optional, Tuple, Union

from .config import Config, check_method, check_seed
from .result import PlanResult
from .scenario import Scenario


def prepare(
    scenario: Any, method: Any, seed: Any, config: Union[Config, Mapping[str, Any], None], overrides: Mapping[str, Any]
) -> Tuple[Scenario, str, int, Config]:
    """Check every argument of ``plan`` (shared with the reference)."""
    if not isinstance(scenario, Scenario):
        raise TypeError(f"scenario: expected a gapath_rs.Scenario, got {type(scenario).__name__}")
    return scenario, check_method(method), check_seed(seed), Config.resolve(config, **overrides)


def plan(
    scenario: Scenario,
    method: str = "proposed",
    seed: int = 0,
    config: Optional[Union[Config, Mapping[str, Any]]] = None,
    **overrides: Any,
) -> PlanResult:
    """Plan a path from ``scenario.start`` to ``scenario.goal`` with the GA (Rust core, GIL released).

    method: 'proposed' (the paper's improved GA) or 'traditional' (its baseline).
    seed: integer in [0, 2**64); the same seed and config give the same result on any thread count.
    config / overrides: a Config or mapping and/or keyword options (population_size, max_generations,
    crossover_rate, mutation_rate, n_waypoints, weights, time_limit_s, stop_tolerance).
    Raises TypeError/ValueError naming the bad argument; an unreachable goal is not an error: the
    result then has feasible=False and status 'no_feasible_path'.
    """
    from . import _core

    scenario, method, seed, cfg = prepare(scenario, method, seed, config, overrides)
    env = scenario.core_environment()
    r = _core.plan(
        env,
        scenario.start,
        scenario.goal,
        method,
        seed,
        cfg.population_size,
        cfg.max_generations,
        cfg.crossover_rate,
        cfg.mutation_rate,
        cfg.n_waypoints,
        list(cfg.weights),
        cfg.time_limit_s,
        cfg.stop_tolerance,
    )
    return PlanResult.from_run(r, method, seed, cfg)
