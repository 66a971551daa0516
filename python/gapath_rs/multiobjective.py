"""Multi-objective planning: the Pareto front of length x turning x clearance (NSGA-II over the
paper's chromosomes and repairs), on the compiled core: the reference backend, the oracle of the
paper's planner, has none (a ValueError), and tests/test_pareto.py judges the fronts.

The objectives, all minimised, are dimensionless: ``length`` is the path's length divided by the
roadmap's shortest length (1 is the shortest), ``turning`` its total turning divided by pi, and
``clearance`` -min(clearance, C) / C, where clearance is the robot's disc's smallest distance to an
obstacle or the workspace's edge and C the clearance cap (-1: at least C everywhere).
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass
from typing import Any, Dict, Iterator, Optional, Sequence, Tuple

import numpy as np

from ._check import real
from .backends import CORE, NO_PARETO, Backend, check_backend, core_of
from .config import Config, check_seed
from .params import ParetoOptions
from .planner import ConfigArg
from .scenario import Scenario, check_scenario

OBJECTIVES = ("length", "turning", "clearance")
#: The hypervolume's reference point per objective, and the ideal point its normalisation box
#: starts from (see ``ParetoResult.hypervolume``).
REFERENCE_POINT = (1.3, 3.0, 0.0)
IDEAL_POINT = (1.0, 0.0, -1.0)
#: Population size of a multi-objective run unless the config or an override gives one.
PARETO_POPULATION = 100


@dataclass(frozen=True, eq=False)  # compared by identity: ``path`` is an array
class ParetoPath:
    """One path of a Pareto front.

    path: float64 array (n, 2), start to goal, canonical (workspace units).
    objectives: (length ratio, turning / pi, -min(clearance, C)/C), all three whichever were
        optimised. length (units), smoothness (mean turning angle, rad), total_turning and max_turn
    (rad), clearance (the disc's smallest distance to an obstacle or the bounds, units, uncapped).
    infeasible_segments: segments that enter an obstacle or its margin, checked again by the exact
    predicate of ``plan`` (always 0 on a front: ``feasible`` is True).
    """

    path: np.ndarray
    objectives: Tuple[float, float, float]
    length: float
    smoothness: float
    total_turning: float
    max_turn: float
    clearance: float
    infeasible_segments: int

    @property
    def feasible(self) -> bool:
        return self.infeasible_segments == 0

    @property
    def length_ratio(self) -> float:
        """Length divided by the shortest length (the first objective)."""
        return self.objectives[0]

    def to_dict(self) -> Dict[str, Any]:
        return {
            "objectives": dict(zip(OBJECTIVES, self.objectives)),
            "length": self.length,
            "smoothness": self.smoothness,
            "total_turning": self.total_turning,
            "max_turn": self.max_turn,
            "clearance": self.clearance if math.isfinite(self.clearance) else None,
            "feasible": self.feasible,
            "path": self.path.tolist(),
        }


@dataclass(frozen=True, eq=False)
class ParetoResult:
    """A multi-objective run's outcome.

    front: the feasible non-dominated paths, sorted by length ratio (then turning, clearance).
    objectives: the names optimised. shortest_length: the roadmap's shortest length (units; the
    length objective's unit). clearance_cap: C (units). hypervolume_history: the normalised
    hypervolume of the front of each generation 0..generations (reference point REFERENCE_POINT in
    the optimised objectives, divided by the volume of the box from IDEAL_POINT, so 1 is the box);
    time_history: seconds at which each generation was done (machine-dependent). evaluations:
    paths scored. status: 'stalled' (the hypervolume stopped growing), 'max_generations',
    'time_limit', 'interrupted' or 'no_feasible_path' (empty front).
    """

    front: Tuple[ParetoPath, ...]
    objectives: Tuple[str, ...]
    shortest_length: float
    clearance_cap: float
    hypervolume_history: np.ndarray
    time_history: np.ndarray
    generations: int
    evaluations: int
    elapsed_s: float
    status: str
    seed: int
    config: Config

    @classmethod
    def from_run(
        cls, r: Any, env: Any, objectives: Sequence[str], seed: int, config: Config
    ) -> "ParetoResult":
        """From a backend's run record; each member's feasibility checked by ``env``."""
        front = []
        for m in r.front:
            path = np.asarray(m.path, dtype=np.float64).reshape(-1, 2)
            front.append(
                ParetoPath(
                    path=path,
                    objectives=tuple(float(v) for v in m.objectives),  # type: ignore[arg-type]
                    length=float(m.length),
                    smoothness=float(m.smoothness),
                    total_turning=float(m.total_turning),
                    max_turn=float(m.max_turn),
                    clearance=float(m.clearance),
                    infeasible_segments=int(env.count_infeasible([tuple(p) for p in path])),
                )
            )
        return cls(
            front=tuple(front),
            objectives=tuple(objectives),
            shortest_length=float(r.shortest_length),
            clearance_cap=float(r.clearance_cap),
            hypervolume_history=np.asarray(r.hypervolume_history, dtype=np.float64),
            time_history=np.asarray(r.time_history, dtype=np.float64),
            generations=int(r.generations),
            evaluations=int(r.evaluations),
            elapsed_s=float(r.elapsed_s),
            status=str(r.status),
            seed=seed,
            config=config,
        )

    @classmethod
    def unplanned(
        cls, objectives: Sequence[str], seed: int, config: Config, started: float
    ) -> "ParetoResult":
        """The result of a run whose time limit passed while its environment was built: an empty
        front, no generation, status 'time_limit'."""
        return cls(
            front=(),
            objectives=tuple(objectives),
            shortest_length=math.nan,
            clearance_cap=math.nan,
            hypervolume_history=np.zeros(0),
            time_history=np.zeros(0),
            generations=0,
            evaluations=0,
            elapsed_s=time.perf_counter() - started,
            status="time_limit",
            seed=seed,
            config=config,
        )

    def __len__(self) -> int:
        return len(self.front)

    def __iter__(self) -> Iterator[ParetoPath]:
        return iter(self.front)

    def __getitem__(self, i: int) -> ParetoPath:
        return self.front[i]

    def index(self, member: ParetoPath) -> int:
        """The position of ``member`` on the front (by identity), ValueError if it is not on it."""
        for i, m in enumerate(self.front):
            if m is member:
                return i
        raise ValueError("index: that path is not on this front")

    @property
    def hypervolume(self) -> float:
        """The final front's normalised hypervolume (see ``hypervolume_history``)."""
        return float(self.hypervolume_history[-1])

    def objective_matrix(self, objectives: Optional[Sequence[str]] = None) -> np.ndarray:
        """The front's objective values, float64 (len(front), k), columns in the order of
        ``objectives`` (default: those optimised)."""
        names = self.objectives if objectives is None else tuple(objectives)
        cols = [_objective_index(n, "objectives") for n in names]
        return np.array([[m.objectives[c] for c in cols] for m in self.front]).reshape(
            -1, len(cols)
        )

    def knee(self) -> ParetoPath:
        """The front's knee: the path nearest the ideal corner once each optimised objective is
        scaled to [0, 1] over the front (see ``pick``)."""
        return self.pick()

    def pick(
        self,
        max_length_ratio: Optional[float] = None,
        min_clearance: Optional[float] = None,
        max_turning: Optional[float] = None,
    ) -> ParetoPath:
        """The knee among the paths that meet every constraint given: length at most
        max_length_ratio x the shortest, clearance at least min_clearance (workspace units), total
        turning at most max_turning (radians). The knee is the path whose optimised objectives,
        each scaled to [0, 1] over the whole front, lie nearest (Euclidean) to all zeros; ties go
        to the shorter path. ValueError when the front is empty or no path meets the constraints
        (the message gives the front's range of the constrained quantity)."""
        if not self.front:
            raise ValueError(f"pick: the front is empty (status {self.status!r})")
        ok = list(self.front)
        for name, bound, value, below in (
            ("max_length_ratio", max_length_ratio, lambda m: m.length_ratio, True),
            ("min_clearance", min_clearance, lambda m: m.clearance, False),
            ("max_turning", max_turning, lambda m: m.total_turning, True),
        ):
            if bound is None:
                continue
            if isinstance(bound, bool) or not isinstance(bound, (int, float)):
                raise TypeError(f"{name}: expected a number, got {type(bound).__name__}")
            if math.isnan(bound):
                raise ValueError(f"{name}: must be a number, got nan")
            kept = [m for m in ok if (value(m) <= bound if below else value(m) >= bound)]
            if not kept:
                vals = [value(m) for m in self.front]
                raise ValueError(
                    f"{name}: no path on the front meets {bound:g} (with the other constraints);"
                    f" the front ranges from {min(vals):.6g} to {max(vals):.6g}"
                )
            ok = kept
        cols = [OBJECTIVES.index(n) for n in self.objectives]
        all_f = np.array([[m.objectives[c] for c in cols] for m in self.front])
        lo, span = all_f.min(axis=0), np.ptp(all_f, axis=0)
        span[span == 0.0] = 1.0

        def distance(m: ParetoPath) -> float:
            f = (np.array([m.objectives[c] for c in cols]) - lo) / span
            return float(np.sqrt(np.sum(f * f)))

        return min(ok, key=lambda m: (distance(m), m.objectives))

    def to_dict(self) -> Dict[str, Any]:
        """A JSON-ready dict."""
        return {
            "objectives": list(self.objectives),
            "seed": self.seed,
            "status": self.status,
            "shortest_length": self.shortest_length,
            "clearance_cap": self.clearance_cap,
            "hypervolume": self.hypervolume,
            "generations": self.generations,
            "evaluations": self.evaluations,
            "elapsed_s": self.elapsed_s,
            "front": [m.to_dict() for m in self.front],
            "hypervolume_history": self.hypervolume_history.tolist(),
            "time_history": self.time_history.tolist(),
            "config": self.config.to_dict(),
        }

    def to_json(self) -> str:
        return json.dumps(self.to_dict())


def _objective_index(name: Any, where: str) -> int:
    if not isinstance(name, str):
        raise TypeError(f"{where}: objective names are strings, got {type(name).__name__}")
    if name == "smoothness":
        raise ValueError(
            f"{where}: 'smoothness' is the mean turning angle (PlanResult.smoothness); the"
            " objective of turning is 'turning' (total turning / pi)"
        )
    if name not in OBJECTIVES:
        raise ValueError(
            f"{where}: unknown objective {name!r}; expected some of {', '.join(OBJECTIVES)}"
        )
    return OBJECTIVES.index(name)


def check_objectives(objectives: Any) -> Tuple[str, ...]:
    """The objective names as a tuple: a non-empty sequence of distinct names from OBJECTIVES."""
    if isinstance(objectives, str):
        objectives = (objectives,)
    try:
        names = tuple(objectives)
    except TypeError:
        raise TypeError(
            f"objectives: expected a sequence of names, got {type(objectives).__name__}"
        ) from None
    if not names:
        raise ValueError(f"objectives: give at least one of {', '.join(OBJECTIVES)}")
    for n in names:
        _objective_index(n, "objectives")
    dup = [n for n in OBJECTIVES if names.count(n) > 1]
    if dup:
        raise ValueError(f"objectives: {dup[0]!r} is given twice")
    return names


def _check_cap(cap: Any) -> Optional[float]:
    if cap is None:
        return None
    if isinstance(cap, bool) or not isinstance(cap, (int, float)):
        raise TypeError(f"clearance_cap: expected a number or None, got {type(cap).__name__}")
    c = real(cap, "clearance_cap")
    if not c > 0:
        raise ValueError(f"clearance_cap: must be finite and > 0 (workspace units), got {c}")
    return c


def _check_levels(levels: Any) -> int:
    if isinstance(levels, bool) or not isinstance(levels, int):
        raise TypeError(f"clearance_levels: expected an integer, got {type(levels).__name__}")
    if not 0 <= levels <= 64:
        raise ValueError(f"clearance_levels: must be in [0, 64], got {levels}")
    return levels


def _config(config: ConfigArg, overrides: Dict[str, Any]) -> Config:
    """The run's Config: population_size PARETO_POPULATION unless the config or overrides say."""
    if isinstance(config, Config):
        return Config.resolve(config, **overrides)
    base = dict(config or {})
    if "population_size" not in base and "population_size" not in overrides:
        base["population_size"] = PARETO_POPULATION
    return Config.resolve(base, **overrides)


def pareto(
    scenario: Scenario,
    objectives: Sequence[str] = OBJECTIVES,
    seed: int = 0,
    config: ConfigArg = None,
    clearance_cap: Optional[float] = None,
    clearance_levels: int = 16,
    backend: Backend = CORE,
    **overrides: Any,
) -> ParetoResult:
    """The Pareto front of feasible paths from start to goal trading length, turning and clearance
    (NSGA-II with the paper's operators and repairs; Rust core, rayon, GIL released).

    objectives: a non-empty subset of ('length', 'turning', 'clearance'), all minimised (see the
        module's docstring for their definitions).
    seed: integer in [0, 2**64); the same seed and config give the same front on any thread
        count.
    config / overrides: as for ``plan``; population_size defaults to 100 here (unless a Config is
        given), max_generations bounds the generations, stop_tolerance the stall stop (the
        hypervolume grew by at most that fraction over 20 generations), n_waypoints the interior
        waypoints an insertion may reach; safety_margin is kept by every path; time_limit_s counts
        the environment's first build too (a limit passing there: an empty front, 'time_limit').
    clearance_cap: C, the clearance beyond which more does not count (workspace units; None: 10% of
        the workspace's shorter side).
    clearance_levels: the shortest paths keeping clearances c_max*j/levels (j = 1..levels) are
        seeded, each an exact roadmap query; c_max is the largest clearance a path can keep, up to
        C and the start's and goal's own clearance (found by bisection, 12 more queries).
    backend: CORE (the reference backend has no Pareto search: ValueError).
    Returns a ParetoResult; an unreachable goal gives an empty front and status 'no_feasible_path'.
    """
    scenario = check_scenario(scenario)
    names = check_objectives(objectives)
    seed = check_seed(seed)
    cap = _check_cap(clearance_cap)
    levels = _check_levels(clearance_levels)
    cfg = _config(config, overrides)
    cfg.check_pareto_memory()
    b = check_backend(backend)
    started = time.perf_counter()
    limit = cfg.time_limit_s
    with scenario.named_errors():
        try:
            env = b.environment(scenario, cfg, deadline=None if limit is None else started + limit)
        except TimeoutError:  # the limit passed while the environment was built: no front
            return ParetoResult.unplanned(names, seed, cfg, started)
        run_cfg = cfg.left_since(started)  # what the build left of the limit
        options = ParetoOptions(tuple(names), cap, levels)
        r = core_of(b, NO_PARETO).pareto(env, scenario.start, scenario.goal, seed, run_cfg, options)
    return ParetoResult.from_run(r, env, names, seed, cfg)


def path_objectives(
    scenario: Scenario,
    paths: Sequence[Any],
    clearance_cap: Optional[float] = None,
    backend: Backend = CORE,
    config: ConfigArg = None,
    **overrides: Any,
) -> np.ndarray:
    """The three objectives of given paths, as ``pareto`` scores them: a float64 array (n, 4) of
    length ratio, turning / pi, -min(clearance, C)/C and the number of infeasible segments (each
    path from start to goal, on its canonical form). Of the options, safety_margin applies.
    ValueError when the goal cannot be reached (no shortest length to divide by)."""
    scenario = check_scenario(scenario)
    cfg = Config.resolve(config, **overrides)
    b = check_backend(backend)
    arrays = []
    for i, p in enumerate(paths):
        a = np.asarray(p, dtype=np.float64)
        if a.ndim != 2 or a.shape[1] != 2 or len(a) < 2:
            raise ValueError(f"paths[{i}]: expected an (n >= 2, 2) array of points, got {a.shape}")
        if not np.isfinite(a).all():
            raise ValueError(f"paths[{i}]: coordinates must be finite")
        arrays.append([tuple(q) for q in a.tolist()])
    from .planner import roadmap_path

    with scenario.named_errors():
        env = b.environment(scenario, cfg)
        shortest = roadmap_path(scenario, backend=b, config=cfg)
    if shortest is None:
        raise ValueError("scenario: the goal cannot be reached, so there is no length ratio")
    length = 0.0  # added left to right, as the core's path_length
    for (ax, ay), (bx, by) in zip(shortest[:-1].tolist(), shortest[1:].tolist()):
        dx, dy = bx - ax, by - ay
        length += math.sqrt(dx * dx + dy * dy)
    side = min(scenario.bounds[2] - scenario.bounds[0], scenario.bounds[3] - scenario.bounds[1])
    cap = _check_cap(clearance_cap) or 0.1 * side
    rows = core_of(b, NO_PARETO).pareto_objectives(env, arrays, max(length, env.tol), cap)
    return np.array(rows, dtype=np.float64).reshape(-1, 4)


__all__ = [
    "OBJECTIVES",
    "ParetoPath",
    "ParetoResult",
    "pareto",
    "path_objectives",
]
