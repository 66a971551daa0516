"""The frozen parameter objects the backends take (``gapath_rs.backends``), each mirroring the
core's type of the same name: ``Drive`` (``rust/src/config.rs``, with its ``Reverse`` and the
footprint), ``Mover``, ``Pace`` and ``Traffic`` (``rust/src/motion.rs``) and ``ParetoOptions``
(``rust/src/nsga2.rs``). The core reads them by attribute; being frozen and hashable, they are
also the keys of a scenario's cached environments. The public API builds them from a ``Config``;
users need not.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple, Optional, Tuple

Point = Tuple[float, float]


@dataclass(frozen=True)
class Drive:
    """How the robot drives, beyond the paper's point robot that follows the polyline.

    min_turn_radius: units (0: none, the polyline is costed); start_heading, goal_heading:
    radians or None (free); footprint: the robot's convex outline in its frame (units) or None
    (the disc alone); reverse: (penalty per unit driven backward, cost of a gear change in units,
    least length of a reversing run in units) or None (forward only)."""

    min_turn_radius: float = 0.0
    start_heading: Optional[float] = None
    goal_heading: Optional[float] = None
    footprint: Optional[Tuple[Point, ...]] = None
    reverse: Optional[Tuple[float, float, float]] = None

    @classmethod
    def of(cls, cfg: Any) -> "Drive":
        """The drive a ``Config`` asks for (None: the paper's robot)."""
        if cfg is None:
            return cls()
        fp = None if cfg.footprint is None else tuple(map(tuple, cfg.footprint.points))
        return cls(cfg.min_turn_radius, cfg.start_heading, cfg.goal_heading, fp, cfg.reversing())


class Mover(NamedTuple):
    """One constant-velocity piece of a moving obstacle: the obstacle where it is at time 0
    (units), its velocity (units/s) and its presence window [appears_at, disappears_at) in
    seconds (None: unbounded)."""

    obstacle: Any
    velocity: Point
    appears_at: Optional[float]
    disappears_at: Optional[float]


@dataclass(frozen=True)
class Pace:
    """How a plan in time moves: from time ``t0`` (s) at ``speed`` (units/s), waiting at
    waypoints exactly (``wait_step`` 0: safe intervals, up to ``max_wait`` s a leg in all) or in
    steps of ``wait_step`` (s), up to ``max_wait`` (s) at each; with ``stay`` (exact waits only)
    staying at the last waypoint."""

    t0: float
    speed: float
    wait_step: float
    max_wait: float
    stay: bool = False


@dataclass(frozen=True)
class Traffic:
    """Planning in time: the moving obstacles' pieces and the robot's pace."""

    movers: Tuple[Mover, ...]
    pace: Pace


@dataclass(frozen=True)
class ParetoOptions:
    """A multi-objective run's objectives (names from ``OBJECTIVES``), the clearance cap (units;
    None: 10% of the diagonal) and how many clearance levels seed it."""

    objectives: Tuple[str, ...]
    clearance_cap: Optional[float]
    clearance_levels: int
