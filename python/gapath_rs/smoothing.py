"""Drivable paths: a polyline smoothed into straight lines and circular arcs of radius at least R,
tangent-continuous, every piece checked exactly against the obstacles (Rust core; the reference
twin gives the same pieces). See ``rust/src/smoothing.rs`` for the method."""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import poses as _poses
from ._check import points
from .backends import CORE, NO_DRIVE, Backend, check_backend, core_of
from .config import Config, check_heading, positive_radius
from .params import Drive
from .result import PlanResult
from .scenario import Scenario, check_scenario

#: A piece: ("line", (ax, ay), (bx, by)) or ("arc", (cx, cy), radius, start, sweep) (radians;
#: sweep > 0 counter-clockwise).
Piece = Tuple[Any, ...]


@dataclass(frozen=True, eq=False)
class SmoothPath:
    """A drivable path.

    pieces: lines and arcs from start to goal (see ``Piece``), each starting where the previous
    ends, in its direction (G1). path: the polyline they follow (float64 (n, 2); the input's
    canonical form with the corners pushed outward to make room for their fillets). length
    (workspace units). max_curvature: 1 / the tightest arc's radius (0 without arcs; inf when a
    corner is kept sharp). clearance: smallest distance between the robot's disc and an obstacle
    along the pieces (units). spot_turns: indices into ``path`` of the corners kept sharp, where a
    differential-drive robot must turn on the spot (no fillet of the radius fits there).
    pushed, merged: corners pushed outward, runs of close corners merged into one (the local
    detours that made room for fillets). heading_failed: "start", "goal", "both" or "" (the
    headings given and not met: the path then turns on the spot there). feasible: every piece is
    free (False only when the input polyline itself is blocked). drivable: feasible, with no turn
    on the spot: a car can follow it.
    """

    pieces: Tuple[Piece, ...]
    path: np.ndarray
    length: float
    max_curvature: float
    clearance: float
    spot_turns: Tuple[int, ...]
    pushed: int
    merged: int
    heading_failed: str
    feasible: bool
    min_turn_radius: float
    gears: Tuple[int, ...] = ()
    _table: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not self.gears:
            object.__setattr__(self, "gears", (1,) * len(self.pieces))
        # The pieces as one table, once: sampling poses is then one vectorised pass.
        object.__setattr__(self, "_table", _poses.piece_table(self.pieces, self.gears))

    @classmethod
    def from_record(cls, s: Any, radius: float) -> "SmoothPath":
        pieces: List[Piece] = []
        for p in s.pieces:
            if p[0] == "line":
                pieces.append(("line", tuple(map(float, p[1])), tuple(map(float, p[2]))))
            else:
                pieces.append(
                    ("arc", tuple(map(float, p[1])), float(p[2]), float(p[3]), float(p[4]))
                )
        failed = {0: "", 1: "start", 2: "goal", 3: "both"}[int(s.heading_failed)]
        return cls(
            pieces=tuple(pieces),
            path=np.asarray(s.path, dtype=np.float64).reshape(-1, 2),
            length=float(s.length),
            max_curvature=float(s.max_curvature),
            clearance=float(s.clearance),
            spot_turns=tuple(int(i) for i in s.spot_turns),
            pushed=int(s.pushed),
            merged=int(s.merged),
            heading_failed=failed,
            feasible=bool(s.feasible),
            min_turn_radius=float(radius),
            gears=tuple(int(g) for g in s.gears),
        )

    @property
    def drivable(self) -> bool:
        return self.feasible and not self.spot_turns and not self.heading_failed

    @property
    def gear_changes(self) -> int:
        """How many times the car changes between forward and backward."""
        return sum(a != b for a, b in zip(self.gears, self.gears[1:]))

    @property
    def reverse_length(self) -> float:
        """The length driven backward (units)."""
        return float(sum(t[6] for t, g in zip(self._table, self.gears) if g < 0))

    def sample(self, step: float) -> np.ndarray:
        """Points every ``step`` (units, > 0) along the pieces with the heading of travel: a float64
        array (n, 3) of x, y, heading (radians), consecutive rows distinct, the first the start
        pose and the last the goal pose; each piece's ends are included once, so a turn on the
        spot shows as two rows at one place with different headings."""
        if step is None:
            raise TypeError("step: expected a number, got NoneType")
        return self.poses(step)[:, 1:]

    def poses(
        self,
        step: Optional[float] = None,
        speed: float = 1.0,
        turn_rate: float = math.inf,
        t0: float = 0.0,
    ) -> np.ndarray:
        """Time-stamped poses along the pieces: a float64 array (n, 4) of t, x, y, heading
        (seconds, units, radians in (-pi, pi]), consecutive rows distinct, the last the goal pose.
        step: the longest gap between rows along a piece (units; None: the pieces' ends only).
        speed: units per second along every piece; turn_rate: radians per second of a turn on
        the spot at a corner kept sharp (inf: at once); t0: the start's time (s)."""
        return _poses.of_pieces(self._table, step, speed, turn_rate, t0)

    def to_dict(self) -> Dict[str, Any]:
        """A JSON-ready dict (inf curvature or clearance become null)."""

        def finite(x: float) -> Optional[float]:
            return x if math.isfinite(x) else None

        return {
            "min_turn_radius": self.min_turn_radius,
            "length": self.length,
            "max_curvature": finite(self.max_curvature),
            "clearance": finite(self.clearance),
            "drivable": self.drivable,
            "feasible": self.feasible,
            "spot_turns": list(self.spot_turns),
            "heading_failed": self.heading_failed,
            "pushed": self.pushed,
            "merged": self.merged,
            "gear_changes": self.gear_changes,
            "reverse_length": self.reverse_length,
            "path": self.path.tolist(),
            "pieces": [
                {"type": "line", "a": list(p[1]), "b": list(p[2]), "gear": g}
                if p[0] == "line"
                else {
                    "type": "arc",
                    "center": list(p[1]),
                    "radius": p[2],
                    "start": p[3],
                    "sweep": p[4],
                    "gear": g,
                }
                for p, g in zip(self.pieces, self.gears)
            ],
        }

    def to_json(self) -> str:
        return json.dumps(self.to_dict())


def _radius(v: Any) -> float:
    return positive_radius(v, "min_turn_radius")


def _heading(v: Any, name: str) -> Optional[float]:
    if v is None:
        return None
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise TypeError(f"{name}: expected an angle in radians or None, got {type(v).__name__}")
    return check_heading(v, name)


def smooth(
    scenario: Scenario,
    path: Union[Sequence[Sequence[float]], np.ndarray, Any],
    min_turn_radius: float,
    start_heading: Optional[float] = None,
    goal_heading: Optional[float] = None,
    backend: Backend = CORE,
    config: Any = None,
    **overrides: Any,
) -> SmoothPath:
    """The path (an (n, 2) array or a PlanResult) smoothed into lines and arcs of radius at least
    ``min_turn_radius`` (workspace units), optionally leaving the start with ``start_heading`` and
    reaching the goal with ``goal_heading`` (radians, counter-clockwise from +x), every piece keeping
    the robot's disc (robot_radius + safety_margin) out of the obstacles, checked exactly. Corners
    where no fillet fits are pushed outward; those that still do not are kept sharp and reported
    (``spot_turns``; ``drivable`` is then False). Of the options, safety_margin applies, and
    time_limit_s (seconds): past it, TimeoutError; Ctrl-C stops it (KeyboardInterrupt). With the
    option footprint (``gapath_rs.Footprint``), each line, arc and turn on the spot is also
    checked with the area the footprint sweeps; one it cannot make leaves ``feasible`` False.
    The compiled core only (the reference backend refuses it)."""
    return _smooth(scenario, path, min_turn_radius, (start_heading, goal_heading), backend, config,
                   overrides)  # fmt: skip


def _smooth(scenario, path, min_turn_radius, headings, backend, config, overrides, quick=False):
    """``smooth``; with ``quick``, the fitness's quick mend of the breaks, in full."""
    start_heading, goal_heading = headings
    scenario = check_scenario(scenario)
    radius = _radius(min_turn_radius)
    sh = _heading(start_heading, "start_heading")
    gh = _heading(goal_heading, "goal_heading")
    if hasattr(path, "path") and hasattr(path, "feasible"):
        path = path.path
    a = points(path, "path")
    if a.ndim != 2 or a.shape[1] != 2 or len(a) < 2:
        raise ValueError(f"path: expected an (n >= 2, 2) array of points, got shape {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError("path: coordinates must be finite")
    cfg = Config.resolve(config, min_turn_radius=radius, **overrides)
    b = check_backend(backend)
    with scenario.named_errors():
        # The fitness's drive does not matter here; a footprint needs its radius to be valid.
        keep = radius if cfg.footprint is not None else 0.0
        env = b.environment(
            scenario,
            Config.resolve(
                cfg, min_turn_radius=keep, start_heading=None, goal_heading=None, reverse=False
            ),
        )
        pts = [tuple(p) for p in a.tolist()]
        # The footprint is the environment's: the drive says how to turn and reverse.
        drive = Drive(radius, sh, gh, None, cfg.reversing())
        s = core_of(b, NO_DRIVE).smooth(env, pts, drive, cfg.time_limit_s, quick)
    return SmoothPath.from_record(s, radius)


__all__ = ["SmoothPath", "smooth"]


def drivable(
    result: PlanResult, scenario: Scenario, backend: Backend, started: Optional[float] = None
) -> PlanResult:
    """``result`` with its smoothed path when the config has a turning radius (what its cost was),
    within what is left of the config's time limit since ``started`` (a ``perf_counter`` instant).
    A limit that passes while it is smoothed leaves the best so far: the path smoothed as the
    fitness costed it (its breaks mended one piece either side, a few candidates each: bounded
    work, done in full), with status 'time_limit'."""
    cfg = result.config
    if cfg.min_turn_radius > 0.0:
        headings = (cfg.start_heading, cfg.goal_heading)
        args = (scenario, result.path, cfg.min_turn_radius, headings, backend)
        try:
            result.smooth = _smooth(*args, cfg.left_since(started), {})
        except TimeoutError:
            result.smooth = _smooth(*args, dataclasses.replace(cfg, time_limit_s=None), {}, True)
            result.status = "time_limit"
    return result
