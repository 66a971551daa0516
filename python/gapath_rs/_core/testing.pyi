"""Type stub of ``gapath_rs._core.testing``: entry points for the cross-checks (not public API)."""

from typing import List, Sequence, Tuple

from . import Environment

__all__ = ["panic", "path_length", "path_smoothness", "rng_draws", "run_operator"]

_Point = Tuple[float, float]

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
def panic() -> None: ...
