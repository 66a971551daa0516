"""The pure-Python reference planner: the test oracle, written to read like the paper.

``gapath_rs.reference.plan`` has the signature and result of ``gapath_rs.plan`` and produces the same
run for the same seed and config. Modules: rng, geometry, environment, metrics (Eq. 3-6), fitness
(Eq. 1), visibility (Alg. 1, §III.B), operators (§II.A, §III), ga (Alg. 1).
"""

from __future__ import annotations

from dataclasses import asdict
from typing import TYPE_CHECKING, Any, Mapping, Optional, Union

from ..config import Config
from ..result import PlanResult
from . import ga

if TYPE_CHECKING:
    from ..scenario import Scenario


def plan(
    scenario: "Scenario",
    method: str = "proposed",
    seed: int = 0,
    config: Optional[Union[Config, Mapping[str, Any]]] = None,
    **overrides: Any,
) -> PlanResult:
    """Same as ``gapath_rs.plan``, in pure Python (slow; for tests and reading)."""
    from ..planner import prepare

    scenario, method, seed, cfg = prepare(scenario, method, seed, config, overrides)
    env = scenario.reference_environment()
    env.check_endpoint(scenario.start, "start")
    env.check_endpoint(scenario.goal, "goal")
    r = ga.run(env, scenario.start, scenario.goal, method, cfg, seed)
    return PlanResult.from_run(asdict(r), method, seed, cfg)


def roadmap_path(scenario: "Scenario"):
    """Same as ``gapath_rs.roadmap_path``, in pure Python."""
    import numpy as np

    from .visibility import roadmap_path as _roadmap_path

    env = scenario.reference_environment()
    env.check_endpoint(scenario.start, "start")
    env.check_endpoint(scenario.goal, "goal")
    inner = _roadmap_path(env, scenario.start, scenario.goal)
    return None if inner is None else np.array([scenario.start, *inner, scenario.goal], dtype=float)


def plan_many(scenarios, method: str = "proposed", seeds=0, config=None, **overrides: Any):
    """Same as ``gapath_rs.plan_many``, one scenario after the other."""
    import numbers

    scenarios = list(scenarios)
    if isinstance(seeds, numbers.Integral) and not isinstance(seeds, bool):
        seeds = [seeds] * len(scenarios)
    seeds = list(seeds)
    if len(seeds) != len(scenarios):
        raise ValueError(f"seeds: expected one per scenario ({len(scenarios)}), got {len(seeds)}")
    return [plan(sc, method, s, config, **overrides) for sc, s in zip(scenarios, seeds)]


def _planner_class():
    from ..replanning import ReferencePlanner

    return ReferencePlanner


def __getattr__(name: str):
    # gapath_rs.reference.Planner: the stateful planner on the reference (imported lazily: no cycle).
    if name == "Planner":
        return _planner_class()
    raise AttributeError(name)


def simulate(
    scenario, speed=10.0, dt=0.1, horizon=60.0, lookahead=2.0, method="proposed", seed=0, **config
):
    """``gapath_rs.simulate`` with the reference planner."""
    from ..simulation import simulate as _simulate

    return _simulate(
        scenario,
        speed=speed,
        dt=dt,
        horizon=horizon,
        lookahead=lookahead,
        method=method,
        seed=seed,
        planner_class=_planner_class(),
        **config,
    )
