"""gapath_rs: a genetic-algorithm path planner for mobile robots in 2D workspaces with obstacles.

Quick use::

    import gapath_rs
    sc = gapath_rs.load_scenario(gapath_rs.examples.path("paper_n5.json"))
    res = gapath_rs.plan(sc, method="proposed", seed=0)
    print(res.length, res.smoothness, res.feasible)

Every planning function takes ``backend=``: ``gapath_rs.backends.CORE`` (the compiled Rust core,
the default) or ``REFERENCE`` (the pure-Python oracle, also bound as ``gapath_rs.reference.plan``
and friends): the same API and the same runs.
"""

from . import backends, examples
from .config import Config
from .footprint import Footprint
from .multiobjective import ParetoPath, ParetoResult, pareto, path_objectives
from .planner import plan, plan_many, roadmap_path
from .replanning import Planner
from .result import PlanResult
from .scenario import Circle, Polygon, Rect, Scenario, load_scenario
from .simulation import SimulationResult, simulate
from .smoothing import SmoothPath, smooth
from .timing import TimedPath, earliest_path, time_path
from .workspace import Workspace

__version__ = "0.1.0"

#: Submodules loaded on first attribute access (PEP 562), as numpy and scipy do: ``gapath_rs.maps``
#: works after ``import gapath_rs`` without slowing that import (they pull in PyYAML, matplotlib,
#: Dask or the reference).
_LAZY = ("maps", "plot", "reference", "distributed", "experiment", "cli", "steering")


def __getattr__(name: str):
    if name in _LAZY:
        import importlib

        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted([*globals(), *_LAZY])


__all__ = [
    "Config",
    "Footprint",
    "PlanResult",
    "Scenario",
    "Rect",
    "Circle",
    "Polygon",
    "load_scenario",
    "plan",
    "plan_many",
    "roadmap_path",
    "pareto",
    "path_objectives",
    "ParetoResult",
    "ParetoPath",
    "Planner",
    "simulate",
    "smooth",
    "time_path",
    "earliest_path",
    "TimedPath",
    "SmoothPath",
    "SimulationResult",
    "Workspace",
    "backends",
    "examples",
    "__version__",
]
