"""The pure-Python reference planner: the test oracle, written to read like the paper.

``gapath_rs.reference.plan`` (and ``plan_many``, ``roadmap_path``, ``Planner``, ``simulate``)
is the public API bound to the reference backend (``gapath_rs.backends.REFERENCE``): the same
signatures and results as ``gapath_rs.plan`` and the same run for the same seed and config.
What is not the paper's planner (drivable paths, footprints, reversing, a preferred clearance,
the Pareto front, moving obstacles) it refuses with a ValueError: those are judged by independent
judges, not twinned. It specifies results: its time limit (``time_limit_s``) is looked at between
generations only, and its searches run in full (a run a limit cuts short is not reproducible,
so there is nothing to compare); Ctrl-C raises KeyboardInterrupt.

Modules, each the twin of the Rust module of the same name (``rust/src``): rng, geometry,
contact, environment, metrics (Eq. 3-6), fitness (Eq. 1), roadmap (the search and ours's
roadmap), visibility (Alg. 1, §III.B), operators (§II.A, §III), ga (Alg. 1); testing is the
twin of ``_core.testing``. None of them imports anything outside
this package.
"""

from __future__ import annotations

import functools

from ..backends import REFERENCE
from ..planner import plan as _plan
from ..planner import plan_many as _plan_many
from ..planner import roadmap_path as _roadmap_path
from ..replanning import Planner as _Planner
from ..simulation import simulate as _simulate

__all__ = ["plan", "plan_many", "roadmap_path", "Planner", "simulate", "BACKEND"]

BACKEND = REFERENCE


def _bind(f):
    """``f`` with ``backend=REFERENCE`` (its docstring says what it does on either backend)."""
    g = functools.partial(f, backend=REFERENCE)
    functools.update_wrapper(g, f)
    return g


plan = _bind(_plan)
plan_many = _bind(_plan_many)
roadmap_path = _bind(_roadmap_path)
simulate = _bind(_simulate)


class Planner(_Planner):
    """``gapath_rs.Planner`` on the reference backend."""

    def __init__(self, scenario, method="proposed", seed=0, config=None, **overrides):
        super().__init__(scenario, method, seed, config, backend=REFERENCE, **overrides)
