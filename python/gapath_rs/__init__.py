"""gapath_rs: a genetic-algorithm path planner for mobile robots in 2D workspaces with obstacles.

Quick use::

    import gapath_rs
    sc = gapath_rs.load_scenario("examples/paper_n5.json")
    res = gapath_rs.plan(sc, method="proposed", seed=0)
    print(res.length, res.smoothness, res.feasible)

``gapath_rs.reference.plan`` is the pure-Python oracle with the same API and the same runs.
"""

from .config import Config
from .planner import plan, plan_many, roadmap_path
from .replanning import Planner
from .result import PlanResult
from .scenario import Circle, Polygon, Rect, Scenario, load_scenario

__version__ = "0.1.0"

__all__ = [
    "Config",
    "PlanResult",
    "Scenario",
    "Rect",
    "Circle",
    "Polygon",
    "load_scenario",
    "plan",
    "plan_many",
    "roadmap_path",
    "Planner",
    "simulate",
    "__version__",
]


def simulate(
    scenario, speed=10.0, dt=0.1, horizon=60.0, lookahead=2.0, method="proposed", seed=0, **config
):
    """Simulate the robot in a dynamic scenario with replanning (module ``gapath_rs.simulation``)."""
    from .simulation import simulate as _simulate

    return _simulate(
        scenario,
        speed=speed,
        dt=dt,
        horizon=horizon,
        lookahead=lookahead,
        method=method,
        seed=seed,
        **config,
    )
