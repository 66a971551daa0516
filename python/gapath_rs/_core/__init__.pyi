"""Type stub of the compiled core (checked against the built module with mypy.stubtest)."""

from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt
from typing_extensions import TypeAlias, final

from ..params import Drive, ParetoOptions, Traffic
from . import testing as testing

__all__ = [
    "Environment",
    "Grid",
    "GridPath",
    "ParetoMember",
    "ParetoRun",
    "Population",
    "Run",
    "Smooth",
    "Stream",
    "TOL_REL",
    "band_reach",
    "cell_distances",
    "check_affordable",
    "earliest_path",
    "pareto",
    "pareto_objectives",
    "plan",
    "plan_many",
    "polygon_problem",
    "poses_of_pieces",
    "poses_of_polyline",
    "poses_of_schedule",
    "smooth",
    "steer",
    "steer_lengths",
    "steer_sample",
    "swept_blocks",
    "swept_clearance",
    "testing",
    "time_path",
    "timed_replan",
    "union_blocks",
]

_Point: TypeAlias = Tuple[float, float]
#: A gapath_rs.Rect, Circle or Polygon (read by attribute: min/max, center/radius, points).
_Obstacle: TypeAlias = Any
#: A gapath_rs.Config (read by attribute).
_Config: TypeAlias = Any

TOL_REL: float

@final
class Stream:
    """A random stream keyed by (seed, generation, individual, stream)."""

    def __new__(cls, seed: int, generation: int, individual: int, stream: int) -> Stream: ...
    def uniform(self) -> float: ...
    def range(self, lo: float, hi: float) -> float: ...
    def below(self, n: int) -> int: ...

@final
class GridPath:
    """A shortest path on a grid: ``points`` (n, 2), start first, and its ``length`` (cells)."""

    def __new__(cls, points: npt.NDArray[np.float64], length: float) -> GridPath: ...
    def __reduce__(self) -> Tuple[type, Tuple[npt.NDArray[np.float64], float]]: ...
    @property
    def points(self) -> npt.NDArray[np.float64]: ...
    @property
    def length(self) -> float: ...

@final
class Grid:
    """An occupancy grid, ``blocked`` a (rows, cols) bool array; cell units, GPPC rules."""

    def __new__(cls, blocked: npt.NDArray[np.bool_]) -> Grid: ...
    @property
    def size(self) -> Tuple[int, int]: ...
    @property
    def corners(self) -> int: ...
    @property
    def edges_found(self) -> int: ...
    def check_point(self, p: _Point, what: str = "point") -> None: ...
    def segment_free(self, a: _Point, b: _Point) -> bool: ...
    def prepare(self, time_limit_s: Optional[float] = None) -> int: ...
    def shortest_path(
        self, start: _Point, goal: _Point, time_limit_s: Optional[float] = None
    ) -> Optional[GridPath]: ...
    def shortest_path_plain(self, start: object, goal: object) -> Any: ...
    def shortest_paths(
        self,
        starts: npt.NDArray[np.float64],
        goals: npt.NDArray[np.float64],
        time_limit_s: Optional[float] = None,
    ) -> Tuple[npt.NDArray[np.float64], List[Optional[npt.NDArray[np.float64]]]]: ...
    def shortest_paths_flat(
        self,
        starts: npt.NDArray[np.float64],
        goals: npt.NDArray[np.float64],
        time_limit_s: Optional[float] = None,
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.int64]]: ...

@final
class Environment:
    """Bounds [xmin, ymin, xmax, ymax], obstacles, robot radius (workspace units)."""

    def __new__(
        cls,
        bounds: Sequence[float],
        obstacles: Sequence[_Obstacle],
        robot_radius: float,
        safety_margin: float = 0.0,
        preferred_clearance: float = 0.0,
        drive: Optional[Drive] = None,
        traffic: Optional[Traffic] = None,
        time_limit_s: Optional[float] = None,
    ) -> "Environment": ...
    def footprint_line_free(self, a: _Point, b: _Point) -> bool: ...
    def footprint_arc_free(
        self, center: _Point, radius: float, start: float, sweep: float
    ) -> bool: ...
    def footprint_turn_free(self, p: _Point, heading: float, turn: float) -> bool: ...
    @property
    def tol(self) -> float: ...
    @property
    def diag(self) -> float: ...
    def check_endpoint(self, p: _Point, name: str) -> None: ...
    def segment_free(self, a: _Point, b: _Point) -> bool: ...
    def point_free(self, p: _Point) -> bool: ...
    def blocking_obstacle(self, a: _Point, b: _Point) -> Optional[int]: ...
    def detour_vertices(self, k: int) -> List[_Point]: ...
    def detour(self, a: _Point, b: _Point, k: int) -> Optional[List[_Point]]: ...
    def use_grid(
        self, grid: Grid, origin: _Point, scale: float, top: Optional[float] = None
    ) -> bool: ...
    def roadmap_path(
        self, a: _Point, b: _Point, time_limit_s: Optional[float] = None
    ) -> Optional[List[_Point]]: ...
    def prepare_roadmap(self, time_limit_s: Optional[float] = None) -> Optional[int]: ...
    def count_infeasible(self, path: Sequence[_Point]) -> int: ...
    def clearance(self, path: Sequence[_Point]) -> float: ...
    def clearance_shortfall(self, path: Sequence[_Point]) -> float: ...
    def cost(self, weights: Sequence[float], path: Sequence[_Point]) -> float: ...
    def evaluate_population(
        self, weights: Sequence[float], paths: npt.NDArray[np.float64]
    ) -> npt.NDArray[np.float64]: ...

@final
class Population:
    """A run's final population, kept in Rust between replans."""

    def __len__(self) -> int: ...

@final
class Run:
    """One run's outcome: the fields of gapath_rs.PlanResult that ``outcome::RunResult::fields``
    lists, as attributes, plus the final population."""

    def __getattr__(self, name: str) -> Any: ...
    def __dir__(self) -> List[str]: ...
    def record(self) -> Dict[str, Any]: ...
    @property
    def population(self) -> Population: ...

def plan(
    env: Environment,
    start: _Point,
    goal: _Point,
    method: str,
    seed: int,
    config: _Config,
    population: Optional[Population] = None,
) -> Run: ...
def plan_many(
    tasks: Sequence[Tuple[Environment, _Point, _Point, int]], method: str, config: _Config
) -> List[Run]: ...
def swept_clearance(
    obstacle: _Obstacle, velocity: _Point, a: _Point, b: _Point, span: float, radius: float
) -> float: ...
def swept_blocks(
    obstacle: _Obstacle,
    velocity: _Point,
    a: _Point,
    b: _Point,
    span: float,
    radius: float,
    tol: float,
) -> bool: ...

@final
class ParetoMember:
    """One path of a Pareto front (see gapath_rs.ParetoPath)."""

    @property
    def path(self) -> List[_Point]: ...
    @property
    def objectives(self) -> Tuple[float, float, float]: ...
    @property
    def length(self) -> float: ...
    @property
    def smoothness(self) -> float: ...
    @property
    def total_turning(self) -> float: ...
    @property
    def max_turn(self) -> float: ...
    @property
    def clearance(self) -> float: ...

@final
class ParetoRun:
    """A multi-objective run's outcome (see gapath_rs.ParetoResult)."""

    @property
    def front(self) -> List[ParetoMember]: ...
    @property
    def shortest_length(self) -> float: ...
    @property
    def clearance_cap(self) -> float: ...
    @property
    def hypervolume_history(self) -> List[float]: ...
    @property
    def time_history(self) -> List[float]: ...
    @property
    def generations(self) -> int: ...
    @property
    def evaluations(self) -> int: ...
    @property
    def elapsed_s(self) -> float: ...
    @property
    def status(self) -> str: ...

def pareto(
    env: Environment,
    start: _Point,
    goal: _Point,
    seed: int,
    config: _Config,
    options: ParetoOptions,
) -> ParetoRun: ...
def pareto_objectives(
    env: Environment, paths: Sequence[Sequence[_Point]], shortest: float, cap: float
) -> List[Tuple[float, float, float, int]]: ...

@final
class Smooth:
    """A smoothed path (see gapath_rs.SmoothPath)."""

    @property
    def pieces(self) -> List[Tuple[Any, ...]]: ...
    @property
    def gears(self) -> List[int]: ...
    @property
    def path(self) -> List[_Point]: ...
    @property
    def spot_turns(self) -> List[int]: ...
    @property
    def pushed(self) -> int: ...
    @property
    def merged(self) -> int: ...
    @property
    def feasible(self) -> bool: ...
    @property
    def heading_failed(self) -> int: ...
    @property
    def length(self) -> float: ...
    @property
    def max_curvature(self) -> float: ...
    @property
    def clearance(self) -> float: ...

def smooth(
    env: Environment,
    path: Sequence[_Point],
    drive: Drive,
    time_limit_s: Optional[float] = None,
    quick: bool = False,
) -> Smooth: ...
def time_path(
    env: Environment,
    traffic: Traffic,
    path: Sequence[_Point],
    iterations: int = 0,
    seed: int = 0,
    time_limit_s: Optional[float] = None,
) -> Optional[Tuple[List[_Point], List[float], List[float]]]: ...
def earliest_path(
    env: Environment,
    traffic: Traffic,
    start: _Point,
    goal: _Point,
    through: Tuple[Sequence[_Point], bool],
    horizon: float,
    time_limit_s: Optional[float] = None,
) -> Optional[Tuple[List[_Point], List[float], List[float]]]: ...
def band_reach(costs: npt.NDArray[np.uint8]) -> float: ...
def cell_distances(marked: npt.NDArray[np.bool_]) -> npt.NDArray[np.float64]: ...
def polygon_problem(points: Sequence[_Point]) -> Optional[str]: ...
def steer(
    kind: str,
    start: Tuple[float, float, float],
    goal: Tuple[float, float, float],
    radius: float,
) -> Tuple[List[Tuple[str, float]], float]: ...
def steer_sample(
    kind: str,
    start: Tuple[float, float, float],
    goal: Tuple[float, float, float],
    radius: float,
    step: float,
) -> npt.NDArray[np.float64]: ...
def steer_lengths(
    kind: str,
    starts: npt.NDArray[np.float64],
    goals: npt.NDArray[np.float64],
    radius: float,
) -> npt.NDArray[np.float64]: ...
def poses_of_pieces(
    table: npt.NDArray[np.float64],
    step: Optional[float],
    speed: float,
    turn_rate: float,
    t0: float,
) -> npt.NDArray[np.float64]: ...
def poses_of_polyline(
    path: npt.NDArray[np.float64],
    step: Optional[float],
    speed: float,
    turn_rate: float,
    t0: float,
) -> npt.NDArray[np.float64]: ...
def poses_of_schedule(
    path: npt.NDArray[np.float64],
    arrive: npt.NDArray[np.float64],
    depart: npt.NDArray[np.float64],
    step: Optional[float],
) -> npt.NDArray[np.float64]: ...
def check_affordable(bytes: int, what: str) -> None: ...
def union_blocks(
    env: Environment,
    movers: Sequence[Tuple[_Obstacle, _Point, Optional[float], Optional[float]]],
    a: _Point,
    b: _Point,
    t: float,
    span: float,
) -> bool: ...
def timed_replan(
    env: Environment,
    traffic: Traffic,
    pos: _Point,
    goal: _Point,
    step: float,
    horizon: float,
    extra: Sequence[Sequence[_Point]],
) -> Tuple[int, Optional[Tuple[List[_Point], List[float], List[float]]]]: ...
