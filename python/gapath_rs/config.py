"""GA settings shared by the compiled planner and the reference, with their documented defaults."""

from __future__ import annotations

import dataclasses
import math
import numbers
import time
from dataclasses import asdict, dataclass, fields
from typing import Any, Dict, Mapping, Optional, Tuple, Union

from ._check import real
from ._text import short_repr as _short
from .footprint import Footprint

METHODS = ("proposed", "traditional", "ours")
#: Genes a chromosome may carry beyond n_waypoints: its two ends and one repair's detour points
#: (MAX_DETOUR_POINTS of the operators modules).
_EXTRA_GENES = 2 + 32
#: Bytes NSGA-II keeps per population member beyond its chromosome.
PARETO_BYTES_PER_MEMBER = 512
#: The clearance weight given to a 3-number ``weights`` (the paper's three terms).
_DEFAULT_CLEARANCE_WEIGHT = 1.0


@dataclass(frozen=True)
class Config:
    """GA settings (the README's table gives the reason for each default).

    population_size: individuals per generation (>= 2).
    max_generations: generations bred at most.
    crossover_rate: probability that a selected pair is crossed over (else copied).
    mutation_rate: per-gene mutation probability.
    n_waypoints: interior waypoints of a traditional chromosome; most visibility steps of a proposed one.
    weights: (length, smoothness, infeasibility, clearance) weights of Eq. 1; the cost is
        w0 * length / diagonal + w1 * total_turning / pi + w2 * infeasible_segments
        + w3 * shortfall / (preferred_clearance * diagonal), on the canonical path (lower is
        better). Three numbers leave the clearance weight at its default, 1.
    time_limit_s: wall-clock limit in seconds, or None. A run it cuts short is not reproducible.
    stop_tolerance: stop when mean - best <= stop_tolerance * |best| (the paper's criterion).
    max_speed, max_turn_rate: the robot of ``PlanResult.travel_time`` (units/s, rad/s): it drives
        each leg at max_speed and turns on the spot at each waypoint at max_turn_rate.
    stay_at_goal: planning in time (exact waits), the robot stays at its goal: a schedule may
        arrive only when no moving obstacle comes to the goal afterwards (TO-AA-SIPP's task;
        False: arriving ends the plan).
    safety_margin: hard constraint: every segment keeps the robot's disc at least this far from the
        obstacles (workspace units; the bounds need only the robot radius).
    preferred_clearance: soft: the cost grows with the path's length-weighted shortfall below this
        clearance (workspace units; 0: off).
    max_memory_bytes: a run whose estimated memory (``memory_estimate``) exceeds this is refused
        with a ValueError before anything is allocated.
    min_turn_radius: drivable paths: the cost is that of the path smoothed with arcs of at least this
        radius (``gapath_rs.smooth``; its length, and each corner kept sharp counted as an
        infeasible segment), and the result carries the smoothed path (workspace units; 0: off).
    start_heading, goal_heading: with min_turn_radius, the headings (radians) the path must leave
        the start and reach the goal with, or None.
    footprint: with min_turn_radius, the robot's outline (``gapath_rs.Footprint``; a mapping
        with points, or length, width and rear_axle_offset, will do): the smoothed path's lines,
        arcs and turns on the spot are checked with the area it sweeps, exactly, and the fitness
        counts each one blocked as an infeasible segment. None: the disc alone.
    reverse: with min_turn_radius, a car that may drive backward: where the forward smoothing
        would turn on the spot or miss a heading, the cheapest free Reeds–Shepp connection takes
        its place (the core only).
    reverse_penalty: each unit driven backward costs this many (>= 1).
    gear_change_cost: each change of gear costs this many units (>= 0; None: one
        min_turn_radius).
    min_reverse_length: no backward run shorter than this (units, >= 0).
    """

    population_size: int = 40
    max_generations: int = 300
    crossover_rate: float = 0.9
    mutation_rate: float = 0.1
    n_waypoints: int = 10
    weights: Tuple[float, ...] = (1.0, 0.02, 10.0, 1.0)
    time_limit_s: Optional[float] = None
    stop_tolerance: float = 1e-3
    max_speed: float = 1.0
    max_turn_rate: float = 1.0
    stay_at_goal: bool = False
    safety_margin: float = 0.0
    preferred_clearance: float = 0.0
    max_memory_bytes: int = 4 * 2**30
    min_turn_radius: float = 0.0
    start_heading: Optional[float] = None
    goal_heading: Optional[float] = None
    footprint: Optional[Footprint] = None
    reverse: bool = False
    reverse_penalty: float = 2.0
    gear_change_cost: Optional[float] = None
    min_reverse_length: float = 0.0

    def __post_init__(self) -> None:
        for name, low in (("population_size", 2), ("max_generations", 0), ("n_waypoints", 0)):
            object.__setattr__(self, name, _count(getattr(self, name), name, low))
        v = self.max_memory_bytes
        if isinstance(v, bool) or not isinstance(v, numbers.Integral) or not 1 <= v < 2**64:
            raise ValueError(
                f"max_memory_bytes: expected a positive integer below 2**64, got {_short(v)}"
            )
        object.__setattr__(self, "max_memory_bytes", int(v))
        for name in ("crossover_rate", "mutation_rate"):
            v = _real(getattr(self, name), name)
            if not 0.0 <= v <= 1.0:
                raise ValueError(f"{name}: must be a probability in [0, 1], got {v}")
            object.__setattr__(self, name, v)
        # Each other real option with its lower bound and whether the bound itself is allowed.
        for name, low, closed in (
            ("stop_tolerance", 0.0, True),
            ("max_speed", 0.0, False),
            ("max_turn_rate", 0.0, False),
            ("safety_margin", 0.0, True),
            ("preferred_clearance", 0.0, True),
            ("min_turn_radius", 0.0, True),
        ):
            v = _real(getattr(self, name), name)
            if v < low or (v == low and not closed):
                raise ValueError(f"{name}: must be {'>=' if closed else '>'} {low:g}, got {v}")
            object.__setattr__(self, name, v)
        check_turn_radius(self.min_turn_radius, "min_turn_radius")
        object.__setattr__(self, "weights", _weights(self.weights))
        if self.time_limit_s is not None:
            t = _real(self.time_limit_s, "time_limit_s")
            if t <= 0.0:
                raise ValueError(f"time_limit_s: must be positive, got {t}")
            object.__setattr__(self, "time_limit_s", t)
        self._check_drive()
        self.check_memory()

    def _check_drive(self) -> None:
        """The headings and the footprint, which need a turning radius."""
        for name in ("start_heading", "goal_heading"):
            h = getattr(self, name)
            if h is not None:
                h = check_heading(h, name)
                if self.min_turn_radius == 0.0:
                    raise ValueError(f"{name}: needs min_turn_radius > 0")
                object.__setattr__(self, name, h)
        object.__setattr__(self, "footprint", Footprint.of(self.footprint))
        if self.footprint is not None and self.min_turn_radius == 0.0:
            raise ValueError(
                "footprint: needs min_turn_radius > 0 (it is checked along the smoothed path)"
            )
        if not isinstance(self.stay_at_goal, bool):
            t = type(self.stay_at_goal).__name__
            raise TypeError(f"stay_at_goal: expected True or False, got {t}")
        if not isinstance(self.reverse, bool):
            raise TypeError(f"reverse: expected True or False, got {type(self.reverse).__name__}")
        if self.reverse and self.min_turn_radius == 0.0:
            raise ValueError("reverse: needs min_turn_radius > 0")
        penalty = _real(self.reverse_penalty, "reverse_penalty")
        if penalty < 1.0:
            raise ValueError(f"reverse_penalty: must be >= 1, got {penalty}")
        object.__setattr__(self, "reverse_penalty", penalty)
        for name in ("gear_change_cost", "min_reverse_length"):
            v = getattr(self, name)
            if v is not None or name == "min_reverse_length":
                v = _real(v, name)
                if v < 0.0:
                    raise ValueError(f"{name}: must be >= 0 (workspace units), got {v}")
                object.__setattr__(self, name, v)

    def reversing(self) -> Optional[Tuple[float, float, float]]:
        """(reverse_penalty, gear change cost in units, min_reverse_length) when reversing, else
        None: what the core's smoothing takes."""
        if not self.reverse:
            return None
        change = self.min_turn_radius if self.gear_change_cost is None else self.gear_change_cost
        return (self.reverse_penalty, change, self.min_reverse_length)

    def memory_estimate(self) -> int:
        """Bytes a run needs at most, roughly: three populations of the longest chromosomes (two
        generations and the children being bred; each gene 16 bytes) and the per-generation
        histories (32 bytes a generation). The twin of ``Config::memory_estimate`` in Rust."""
        genes = self.population_size * (self.n_waypoints + _EXTRA_GENES)
        return 3 * 16 * genes + 32 * (self.max_generations + 1)

    def pareto_memory_estimate(self) -> int:
        """``memory_estimate`` plus what NSGA-II's survival keeps per member of its pool (512 bytes:
        the records, ranks, orders and fronts). The twin of ``Config::pareto_memory_estimate``."""
        return self.memory_estimate() + PARETO_BYTES_PER_MEMBER * self.population_size

    def check_pareto_memory(self) -> None:
        """ValueError when ``pareto_memory_estimate`` is above ``max_memory_bytes``."""
        need = self.pareto_memory_estimate()
        if need > self.max_memory_bytes:
            raise ValueError(
                f"max_memory_bytes: a multi-objective run with population_size"
                f" {self.population_size} and n_waypoints {self.n_waypoints} needs about {need}"
                f" bytes (estimate), above max_memory_bytes {self.max_memory_bytes};"
                " lower those options or raise max_memory_bytes"
            )

    def left_since(self, started: Optional[float]) -> "Config":
        """This config with what is left of its time limit since ``started`` (a
        ``time.perf_counter()`` instant): the part of a call that comes after its first steps."""
        if self.time_limit_s is None or started is None:
            return self
        return dataclasses.replace(self, time_limit_s=time_left(self.time_limit_s, started))

    def check_memory(self) -> None:
        """ValueError when ``memory_estimate`` is above ``max_memory_bytes``."""
        need = self.memory_estimate()
        if need > self.max_memory_bytes:
            raise ValueError(
                f"max_memory_bytes: a run with population_size {self.population_size}, n_waypoints"
                f" {self.n_waypoints} and max_generations {self.max_generations} needs about"
                f" {need} bytes (estimate), above max_memory_bytes {self.max_memory_bytes};"
                " lower those options or raise max_memory_bytes"
            )

    @classmethod
    def resolve(
        cls, config: Union["Config", Mapping[str, Any], None] = None, **overrides: Any
    ) -> "Config":
        """A Config from an optional base (Config or mapping) and keyword overrides.
        An unknown name raises TypeError."""
        if not overrides and cls is Config:
            # Frozen, so shared: the common calls cost no validation.
            if config is None:
                return _DEFAULT
            if isinstance(config, Config):
                return config
        names = {f.name for f in fields(cls)}
        base: Dict[str, Any] = {}
        if isinstance(config, Config):
            base = asdict(config)
        elif config is not None:
            if not isinstance(config, Mapping):
                raise TypeError(
                    f"config: expected a Config or a mapping, got {type(config).__name__}"
                )
            base = dict(config)
        for k in list(base) + list(overrides):
            if k not in names:
                raise TypeError(
                    f"unknown config option {_short(k)}; valid options: {', '.join(sorted(names))}"
                )
        return cls(**{**base, **overrides})

    @classmethod
    def resolve_for(
        cls,
        scenario: Any,
        config: Union["Config", Mapping[str, Any], None] = None,
        **overrides: Any,
    ) -> "Config":
        """``resolve`` for planning on ``scenario``: a scenario made from an occupancy map carries
        the clearance its map asks for (``Scenario.map_clearance``: a costmap's inflation band, or
        the robot's radius), which becomes ``preferred_clearance`` unless ``config`` is a
        ``Config`` or ``config`` or ``overrides`` name one."""
        asked = getattr(scenario, "map_clearance", 0.0)
        chose = (
            isinstance(config, Config)
            or "preferred_clearance" in overrides
            or (isinstance(config, Mapping) and "preferred_clearance" in config)
        )
        if asked > 0 and not chose:
            overrides = {**overrides, "preferred_clearance": asked}
        return cls.resolve(config, **overrides)

    def to_dict(self) -> Dict[str, Any]:
        d = asdict(self)
        d["weights"] = list(self.weights)
        return d


def _count(v: Any, name: str, low: int) -> int:
    """An integer option in [low, 2**32) (the core's counters are 32-bit)."""
    if isinstance(v, bool) or not isinstance(v, numbers.Integral):
        raise TypeError(f"{name}: expected an integer, got {type(v).__name__} {_short(v)}")
    v = int(v)
    if v < low:
        raise ValueError(f"{name}: must be at least {low}, got {v}")
    if v >= 2**32:
        raise ValueError(f"{name}: must be below 2**32, got {_short(v)}")
    return int(v)


def _weights(w: Any) -> Tuple[float, float, float, float]:
    # A mapping or set has a length too, but no order: {1: 1, 2: 2, 3: 3} is not three weights.
    ordered = hasattr(w, "__getitem__") and not isinstance(w, (str, bytes, Mapping))
    if not ordered or not hasattr(w, "__len__") or len(w) not in (3, 4):
        raise ValueError(
            "weights: expected 3 or 4 numbers (length, smoothness, infeasibility[, clearance]),"
            f" got {_short(w)}"
        )
    ws = tuple(_real(x, f"weights[{i}]") for i, x in enumerate(w))
    if len(ws) == 3:
        ws = ws + (_DEFAULT_CLEARANCE_WEIGHT,)
    if any(x < 0.0 for x in ws):
        raise ValueError(f"weights: must be >= 0, got {list(ws)}")
    return ws  # type: ignore[return-value]


_real = real


def time_left(limit: Optional[float], started: Optional[float]) -> Optional[float]:
    """What is left of a time limit (seconds) since ``started`` (a ``time.perf_counter()``
    instant), at least 1e-9 s; the limit itself without a start, None without a limit."""
    if limit is None or started is None:
        return limit
    return max(limit - (time.perf_counter() - started), 1e-9)


def check_heading(h: Any, name: str) -> float:
    """A heading in radians: a finite number of at most a full turn (a value above 2 pi is most
    likely degrees)."""
    h = real(h, name)
    if abs(h) > 2 * math.pi:
        raise ValueError(
            f"{name}: {h:g} rad is more than a full turn; headings are in radians"
            f" (math.radians({h:g}) = {math.radians(h):.6g})"
        )
    return h


def positive_radius(v: Any, name: str) -> float:
    """A turning radius: a finite number > 0 whose curvature 1/R is finite (errors name it)."""
    r = real(v, name)
    if not r > 0:
        raise ValueError(f"{name}: must be finite and > 0 (workspace units), got {r}")
    check_turn_radius(r, name)
    return r


def check_turn_radius(r: float, name: str) -> None:
    """ValueError when a positive turning radius is so small that its curvature 1/R overflows."""
    if r > 0.0 and not math.isfinite(1.0 / r):
        raise ValueError(f"{name}: {r} is too small: its curvature 1/R is not a finite number")


_DEFAULT = Config()


def check_method(method: Any) -> str:
    if not isinstance(method, str):
        raise TypeError(f"method: expected a string, got {type(method).__name__}")
    if method not in METHODS:
        raise ValueError(
            f"method: unknown method {_short(method)}; expected one of {', '.join(METHODS)}"
        )
    return method


def check_seed(seed: Any) -> int:
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral):
        raise TypeError(f"seed: expected an integer, got {type(seed).__name__} {_short(seed)}")
    if not 0 <= int(seed) < 2**64:
        raise ValueError(f"seed: must be in [0, 2**64), got {seed}")
    return int(seed)
