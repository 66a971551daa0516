"""Type stub of the compiled core (checked against the built module with mypy.stubtest)."""

from typing import List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt
from typing_extensions import TypeAlias, final

__all__ = [
    "Environment",
    "TOL_REL",
    "path_length",
    "path_smoothness",
    "plan",
    "plan_many",
    "rng_draws",
    "run_operator",
]

_Point: TypeAlias = Tuple[float, float]

TOL_REL: float

@final
class Environment:
    """Bounds [xmin, ymin, xmax, ymax], obstacles as (kind, values), robot radius (workspace units)."""

    def __new__(
        cls,
        bounds: Sequence[float],
        obstacles: Sequence[Tuple[str, Sequence[float]]],
        robot_radius: float,
    ) -> "Environment": ...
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
    def roadmap_path(self, a: _Point, b: _Point) -> Optional[List[_Point]]: ...
    def count_infeasible(self, path: Sequence[_Point]) -> int: ...
    def clearance(self, path: Sequence[_Point]) -> float: ...
    def cost(self, weights: Sequence[float], path: Sequence[_Point]) -> float: ...
    def evaluate_population(
        self, weights: Sequence[float], paths: npt.NDArray[np.float64]
    ) -> npt.NDArray[np.float64]: ...

_ConfigTuple: TypeAlias = Tuple[
    int, int, float, float, int, Sequence[float], Optional[float], float
]

def plan(
    env: Environment,
    start: _Point,
    goal: _Point,
    method: str,
    seed: int,
    config: _ConfigTuple,
    population: Optional[Sequence[Sequence[_Point]]] = None,
    keep_population: bool = False,
) -> dict: ...
def plan_many(
    tasks: Sequence[Tuple[Environment, _Point, _Point, int]], method: str, config: _ConfigTuple
) -> List[dict]: ...
def run_operator(
    name: str,
    env: Environment,
    path: Sequence[_Point],
    key: Tuple[int, int, int, int],
    weights: Sequence[float],
    rate: float,
    start: _Point = ...,
    goal: _Point = ...,
    n: int = 0,
) -> Tuple[List[_Point], float, int]: ...
def path_length(path: Sequence[_Point]) -> float: ...
def path_smoothness(path: Sequence[_Point]) -> float: ...
def rng_draws(seed: int, generation: int, individual: int, stream: int, n: int) -> List[float]: ...
