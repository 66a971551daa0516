"""The one seam between the public API and the two implementations of the planner.

``CORE`` is the compiled Rust core (``gapath_rs._core``; this is the only module that imports it)
and ``REFERENCE`` the pure-Python oracle (``gapath_rs.reference``'s modules). Both have the small
interface of :class:`Backend` (a protocol: the paper's planner, its environments cached by the
backend); ``plan``, ``plan_many``, ``roadmap_path``, ``Planner`` and ``simulate`` are written once
against it and take ``backend=``. What only the core has is ``CoreBackend``'s, reached through
``core_of``, which gives the reference's reason for refusing it.

Each backend loads its implementation on first use, so the reference runs without a compiled build
and the compiled path never imports the reference.
"""

from __future__ import annotations

import importlib
import time
import weakref
from typing import Any, Dict, List, Optional, Protocol, Sequence, Tuple, runtime_checkable

from .params import Drive, Mover, Pace, Traffic

Point = Tuple[float, float]
#: The paper's robot: no turning radius, headings, footprint or reversing.
NO_DRIVE_PARAMS = Drive()
#: One plan_many task: (environment, start, goal, seed).
Task = Tuple[Any, Point, Point, int]


@runtime_checkable
class Backend(Protocol):
    """What the public API needs from an implementation of the paper's planner: both ``CORE`` and
    ``REFERENCE`` give it. Environments are built once per scenario (and settings) and cached by
    the backend; runs check their start and goal (``ValueError`` naming them) and return a record
    with the fields of ``PlanResult`` plus ``population``, an opaque value a later run can be
    warm-started from. What only the core has (drivable paths, planning in time, the Pareto
    search, swept tests) is ``CoreBackend``'s alone: ``core_of`` gives it, or the reason the
    reference refuses."""

    name: str

    def environment(
        self,
        scenario: Any,
        cfg: Any = None,
        pace: Optional[Pace] = None,
        deadline: Optional[float] = None,
    ) -> Any:
        """The prepared workspace of ``scenario`` with the safety margin, preferred clearance and
        drive of ``cfg`` (a Config; None: none of them), built once per scenario and settings,
        cached by the backend (copies made by ``Scenario.with_ends`` share it). pace: to plan in
        time: the workspace holds the static obstacles, and its fitness costs a path by its
        earliest arrival among the moving ones. deadline: a ``time.perf_counter()`` instant; a
        build still going then raises TimeoutError (the core's; the reference builds in full),
        and nothing is cached."""
        ...

    def build_environment(
        self,
        scenario: Any,
        safety_margin: float,
        preferred: float,
        drive: Drive = NO_DRIVE_PARAMS,
        traffic: Optional[Traffic] = None,
        time_limit_s: Optional[float] = None,
    ) -> Any:
        """The environment, built now, its fitness costing ``drive`` and ``traffic``; past
        ``time_limit_s`` seconds the core's build raises TimeoutError."""
        ...

    def prepare_roadmap(self, env: Any, time_limit_s: Optional[float] = None) -> Optional[int]:
        """Finds every corner's roadmap edges of ``env`` now (the core: in parallel, GIL released)
        so that no later query has to: the number of edges, or None where nothing is cached (the
        reference searches in full every time; an environment of over 20 000 corners)."""
        ...

    def run(
        self, env: Any, start: Point, goal: Point, method: str, seed: int, cfg: Any, population=None
    ) -> Any:
        """One run of the GA (warm-started from ``population`` when given)."""
        ...

    def run_many(self, tasks: Sequence[Task], method: str, cfg: Any) -> List[Any]:
        """Many runs, results in input order; a bad start or goal is reported as 'scenarios[i]: ...'
        before any run."""
        ...

    def roadmap_path(
        self, env: Any, start: Point, goal: Point, time_limit_s: Optional[float] = None
    ) -> Optional[List[Point]]:
        """The corners of the global roadmap's shortest path from start to goal (None: unreachable)."""
        ...

    @property
    def testing(self) -> Any:
        """The cross-check entry points: run_operator, rng_draws, path_length, path_smoothness."""
        ...


class _Cached:
    """The environment cache both backends share the code of: per scenario family (a scenario and
    its ``with_ends`` copies), per settings; the scenario's family is weakly held, so the cache
    goes with the scenario."""

    name = ""

    def __init__(self) -> None:
        self._cache: "weakref.WeakKeyDictionary[Any, Dict[Any, Any]]" = weakref.WeakKeyDictionary()

    def environment(self, scenario, cfg=None, pace=None, deadline=None):
        margin = 0.0 if cfg is None else cfg.safety_margin
        preferred = 0.0 if cfg is None else cfg.preferred_clearance
        drive = Drive.of(cfg)
        key = (margin, preferred, drive, pace)
        cache = self._cache.setdefault(scenario.family, {})
        env = cache.get(key)
        if env is None:
            check_environment_memory(scenario, cfg)
            time_limit_s = None if deadline is None else max(deadline - time.perf_counter(), 1e-9)
            if pace is None:
                env = self.build_environment(
                    scenario, margin, preferred, drive, time_limit_s=time_limit_s
                )
            else:
                traffic = Traffic(movers(scenario), pace)
                env = self.build_environment(
                    static_part(scenario), margin, preferred, drive, traffic, time_limit_s
                )
            cache[key] = env
        return env

    def build_environment(
        self,
        scenario,
        safety_margin,
        preferred,
        drive=NO_DRIVE_PARAMS,
        traffic=None,
        time_limit_s=None,
    ) -> Any:
        """See ``Backend.build_environment``; each backend builds its own."""
        raise NotImplementedError

    def cached(self, scenario: Any) -> int:
        """How many environments of ``scenario``'s family this backend keeps."""
        return len(self._cache.get(scenario.family, {}))

    def forget(self, scenario: Any) -> None:
        """Drop the environments of ``scenario``'s family (the next use builds again)."""
        self._cache.pop(scenario.family, None)

    def prepare_roadmap(self, env: Any, time_limit_s: Optional[float] = None) -> Optional[int]:
        return None

    def roadmap_path(self, env, start, goal, time_limit_s=None):
        return env.roadmap_path(start, goal, time_limit_s)

    def __repr__(self) -> str:
        return f"<gapath_rs backend {self.name!r}>"


#: Bytes an environment takes per obstacle, at most, roughly (shape, boxes, grid entries, rounded
#: corners, its blob of up to BLOB_MAX members) and per polygon point.
BYTES_PER_OBSTACLE = 2560
BYTES_PER_POINT = 64


def movers(scenario: Any) -> Tuple[Mover, ...]:
    """The scenario's moving (or appearing) obstacles: one ``Mover`` per constant-velocity piece
    of each (``pieces``)."""
    return tuple(Mover(*p) for o in scenario.obstacles if o.moving for p in o.pieces())


def static_part(scenario: Any) -> Any:
    """The scenario without its moving (or appearing) obstacles, made once per scenario family
    and kept while it lives (so that its own environments are built once too): copies that share
    the family (``Scenario.with_ends``) share it, start and goal included."""
    static = _STATIC.get(scenario.family)
    if static is None:
        static = scenario.replace(obstacles=tuple(o for o in scenario.obstacles if not o.moving))
        _STATIC[scenario.family] = static
    return static


#: The static part of each scenario family (``static_part``), held while the family lives.
_STATIC: "weakref.WeakKeyDictionary[Any, Any]" = weakref.WeakKeyDictionary()


def environment_estimate(scenario: Any) -> int:
    """Bytes the prepared environment of ``scenario`` takes at most, roughly."""
    points = sum(len(o.points) for o in scenario.obstacles if hasattr(o, "points"))
    return BYTES_PER_OBSTACLE * len(scenario.obstacles) + BYTES_PER_POINT * points


def check_environment_memory(scenario: Any, cfg: Any) -> None:
    """ValueError when the environment's estimate is above ``cfg.max_memory_bytes`` (the default
    Config's when cfg is None), before anything is built."""
    from .config import Config

    cap = (cfg or Config()).max_memory_bytes
    need = environment_estimate(scenario)
    if need > cap:
        raise ValueError(
            f"max_memory_bytes: the environment of {len(scenario.obstacles)} obstacles needs about"
            f" {need} bytes (estimate), above max_memory_bytes {cap}"
        )
    try:
        from ._core import check_affordable
    except ImportError:  # no compiled core: nothing to ask
        return
    # Whatever the cap allows, never more than the machine has free (an abort, not an error).
    check_affordable(need, f"the environment of {len(scenario.obstacles)} obstacles")


class CoreBackend(_Cached):
    """The compiled Rust core: parallel (rayon), GIL released while planning. Beside the
    ``Backend`` protocol it has what the reference refuses: ``time_path``, ``timed_replan``,
    ``smooth``, ``pareto``, ``pareto_objectives`` and the swept tests."""

    name = "core"

    @property
    def core(self) -> Any:
        from . import _core

        return _core

    def build_environment(
        self,
        scenario,
        safety_margin,
        preferred,
        drive=NO_DRIVE_PARAMS,
        traffic=None,
        time_limit_s=None,
    ):
        return self.core.Environment(
            list(scenario.bounds),
            list(scenario.obstacles),
            scenario.robot_radius,
            safety_margin,
            preferred,
            drive,
            traffic,
            time_limit_s,
        )

    def prepare_roadmap(self, env, time_limit_s=None):
        return env.prepare_roadmap(time_limit_s)

    # What only the core has (the reference refuses it: see ``core_of``).

    def time_path(self, env, traffic, path, iterations=0, seed=0, time_limit_s=None):
        """(path, arrival times, departure times) of the earliest schedule along ``path`` among
        the traffic's movers at its pace (s, units/s), refined on its arrival by ``iterations``
        tries, or None; TimeoutError when ``time_limit_s`` passes before a schedule is found."""
        pts = [tuple(map(float, p)) for p in path]
        return self.core.time_path(env, traffic, pts, iterations, seed, time_limit_s)

    def timed_replan(self, env, traffic, pos, goal, step, horizon, extra):
        """One replan in time from pos at the pace's t0: the roadmap's routes to goal around the
        static obstacles and the movers' snapshots every ``step`` s up to ``horizon`` s, plus the
        ``extra`` routes, each timed: (routes timed, the earliest (path, arrive, depart) or None)."""
        routes = [[tuple(map(float, p)) for p in r] for r in extra]
        return self.core.timed_replan(env, traffic, pos, goal, step, horizon, routes)

    def smooth(self, env, path, drive, time_limit_s=None, quick=False):
        """``path`` smoothed for ``drive`` (a record with the fields of ``_core.Smooth``);
        TimeoutError past ``time_limit_s`` s. quick: the fitness's bounded mend of the breaks."""
        pts = [tuple(map(float, p)) for p in path]
        return self.core.smooth(env, pts, drive, time_limit_s, quick)

    def run(self, env, start, goal, method, seed, cfg, population=None):
        return self.core.plan(env, start, goal, method, seed, cfg, population)

    def run_many(self, tasks, method, cfg):
        return self.core.plan_many(list(tasks), method, cfg)

    def pareto(self, env, start, goal, seed, cfg, options):
        """One NSGA-II run: a record with the fields of ``_core.ParetoRun``."""
        return self.core.pareto(env, start, goal, seed, cfg, options)

    def pareto_objectives(self, env, paths, shortest, cap):
        """(length / shortest, turning / pi, -min(clearance, cap) / cap, infeasible segments) of
        each path, on its canonical form."""
        return self.core.pareto_objectives(env, [list(map(tuple, p)) for p in paths], shortest, cap)

    def swept_clearance(self, obstacle, velocity, a, b, span, radius):
        """Clearance of the robot's disc moving a -> b during ``span`` s against ``obstacle``
        moving at ``velocity`` (units/s; see ``rust/src/sweep.rs``)."""
        return self.core.swept_clearance(obstacle, velocity, a, b, span, radius)

    def swept_blocks(self, obstacle, velocity, a, b, span, radius, tol):
        """Does that disc come nearer than radius - tol (a point robot: deeper than tol)?"""
        return self.core.swept_blocks(obstacle, velocity, a, b, span, radius, tol)

    def union_blocks(self, env, movers, a, b, t, span):
        """Point robot: does a -> b over [t, t + span] pass through the interior of the union of
        the movers touching it, ``env``'s obstacles and the outside of its bounds?"""
        return self.core.union_blocks(env, list(movers), a, b, t, span)

    @property
    def testing(self):
        return importlib.import_module("gapath_rs._core.testing")


#: Why the reference backend refuses the Pareto search: NSGA-II is not the paper's planner, so
#: its fronts are judged (dominance, shapely, pymoo's hypervolume: tests/test_pareto.py), not
#: twinned.
NO_PARETO = (
    "backend: the reference backend has no Pareto search (it is the oracle of the paper's"
    " planner); use backend=CORE"
)


#: Why the reference backend refuses drivable paths: the paper's robot follows the polyline, so
#: the smoothing (fillets, Dubins and Reeds-Shepp connections, footprints, reversing) is judged
#: (shapely's samples, curvature, G1, closed-form lengths: tests/test_smoothing.py), not twinned.
NO_DRIVE = (
    "min_turn_radius: the reference backend has no drivable paths (it is the oracle of the"
    " paper's planner, whose robot follows the polyline); use backend=CORE"
)


#: Why the reference backend refuses a preferred clearance: the paper's fitness has no clearance
#: term, so the shortfall and its cost are judged (shapely's distances, the term's closed form:
#: tests/test_objectives.py), not twinned.
NO_PREFERRED = (
    "preferred_clearance: the reference backend has no preferred clearance (it is the oracle of"
    " the paper's planner, whose fitness has no clearance term; a map's scenario asks for one by"
    " default); pass preferred_clearance=0, or use backend=CORE"
)


#: Why the reference backend refuses moving obstacles: the paper's obstacles stand still, so
#: planning in time, schedules and swept tests are judged (closed-form closest approach, sampled
#: space-time clearance: tests/test_timing.py, test_trajectories.py), not twinned.
NO_TIME = (
    "scenario: the reference backend has no moving obstacles (it is the oracle of the paper's"
    " planner, among static ones); use backend=CORE"
)


class ReferenceBackend(_Cached):
    """The pure-Python reference: one run after another, slow, written to be read."""

    name = "reference"

    @staticmethod
    def shape(obstacle: Any) -> Any:
        """The reference shape of a scenario obstacle (read by attribute, as the core does)."""
        from .reference import geometry as g

        if hasattr(obstacle, "min"):
            return g.Rect(obstacle.min, obstacle.max)
        if hasattr(obstacle, "center"):
            return g.Circle(obstacle.center, obstacle.radius)
        return g.polygon(obstacle.points)

    def build_environment(
        self,
        scenario,
        safety_margin,
        preferred,
        drive=NO_DRIVE_PARAMS,
        traffic=None,
        time_limit_s=None,
    ):
        if drive.min_turn_radius > 0.0:
            raise ValueError(NO_DRIVE)
        if preferred > 0.0:
            raise ValueError(NO_PREFERRED)
        if traffic is not None:
            raise ValueError(NO_TIME)
        from .reference.environment import Environment

        shapes = [self.shape(o) for o in scenario.obstacles]
        return Environment(scenario.bounds, shapes, scenario.robot_radius, safety_margin)

    def run(self, env, start, goal, method, seed, cfg, population=None):
        from .reference import ga

        env.check_endpoint(start, "start")
        env.check_endpoint(goal, "goal")
        return ga.run(ga.Problem(env, start, goal, method, cfg, seed), population)

    def run_many(self, tasks, method, cfg):
        from .reference import ga

        for i, (env, start, goal, _) in enumerate(tasks):
            for p, name in ((start, "start"), (goal, "goal")):
                try:
                    env.check_endpoint(p, name)
                except ValueError as e:
                    raise ValueError(f"scenarios[{i}]: {e}") from None
        return [ga.run(ga.Problem(e, s, g, method, cfg, seed)) for e, s, g, seed in tasks]

    def roadmap_path(self, env, start, goal, time_limit_s=None):
        from .reference.roadmap import roadmap_path

        # The oracle searches in full: its time limit is not checked.

        return roadmap_path(env, start, goal)

    @property
    def testing(self):
        return importlib.import_module("gapath_rs.reference.testing")


CORE = CoreBackend()
REFERENCE: Backend = ReferenceBackend()


def core_of(backend: Backend, refused: str) -> CoreBackend:
    """The core, when ``backend`` is it, for what only the core has; else ValueError(``refused``):
    ``NO_DRIVE``, ``NO_TIME`` or ``NO_PARETO``, the reason the reference refuses it."""
    if not isinstance(backend, CoreBackend):
        raise ValueError(refused)
    return backend


def check_backend(backend: Any) -> Backend:
    """``backend`` if it is one (``gapath_rs.backends.CORE`` or ``REFERENCE``), else TypeError."""
    # The two classes, not the protocol: a runtime protocol check costs 10 µs a call, on every
    # roadmap query of a Workspace.
    if not isinstance(backend, (CoreBackend, ReferenceBackend)):
        raise TypeError(
            "backend: expected gapath_rs.backends.CORE or REFERENCE, got "
            f"{type(backend).__name__} {backend!r}"
        )
    return backend
