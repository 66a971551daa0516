"""Exact any-angle shortest paths of a point robot on an occupancy grid, by the rules of the GPPC
any-angle track (the field's benchmark for this problem), one query or thousands at once.

The plane: cell (x, y) is the square [x, x+1] x [y, y+1], cell units, x the column and y the row
of the ``occupied`` array (row 0 first, as in a MovingAI file, y growing downwards); outside the
grid counts as blocked. A path may touch blocked cells but not enter them, may run along an edge
unless both its cells are blocked, and may not cross a *double corner* (a lattice point whose two
blocked cells touch only diagonally). A start or goal on a double corner leaves or is reached
through the quadrant of its own cell (x, y) only; one whose own cell is blocked is refused. Paths
turn exactly at cell corners, so lengths are exact to rounding (1e-15 relative).

start == goal gives the one-point path ``[start]`` and length 0 (GPPC writes it as the empty
path; ``benches/gppc.py`` does).

Example::

    import numpy as np
    from gapath_rs.grid import GridMap

    occupied = np.zeros((8, 8), dtype=bool)
    occupied[2:6, 3] = True  # a wall
    grid = GridMap(occupied)
    found = grid.shortest_path((1, 4), (6, 4))
    assert found is not None and abs(found.length - (1 + 2 * 8**0.5)) < 1e-12
"""

from __future__ import annotations

from typing import Any, List, Optional, Sequence, Tuple

import numpy as np

from ._check import points, real
from ._core import Grid, GridPath  # the compiled engine: this module has no pure-Python twin

__all__ = ["GridMap", "GridPath"]

Point = Tuple[float, float]


def _limit(time_limit_s: Optional[float]) -> Optional[float]:
    if time_limit_s is None:
        return None
    t = real(time_limit_s, "time_limit_s")
    if not t > 0:
        raise ValueError(f"time_limit_s: must be a positive number of seconds, got {t!r}")
    return t


def _point(p: Any, what: str) -> Point:
    try:
        x, y = p
    except (TypeError, ValueError):
        raise TypeError(f"{what}: expected a point (x, y), got {p!r}") from None
    return (real(x, f"{what}[0]"), real(y, f"{what}[1]"))


def _points(a: Any, what: str) -> np.ndarray:
    arr = points(a, what)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"{what}: expected an array of shape (n, 2), got shape {arr.shape}")
    return np.ascontiguousarray(arr)


class GridMap:
    """An occupancy grid prepared for shortest-path queries.

    occupied: a 2-D array (rows, cols), true where a cell is blocked (any array numpy turns into
    bool: a MovingAI map's ``OccupancyMap.occupied``, a costmap thresholded by the caller).
    Building takes a few milliseconds a million cells; each corner's edges are found on first
    use and kept (``prepare`` finds them all now). Thread-safe; a query releases the GIL while
    it searches (its straight line, a few microseconds at most, is tested with the GIL held).
    """

    def __init__(self, occupied: Any) -> None:
        arr = np.asarray(occupied)
        if arr.ndim != 2:
            raise ValueError(f"occupied: expected a 2-D array (rows, cols), got shape {arr.shape}")
        if arr.dtype != bool:
            if not (np.issubdtype(arr.dtype, np.number) or arr.dtype == object):
                raise TypeError(f"occupied: expected a boolean array, got dtype {arr.dtype}")
            arr = arr.astype(bool)
        self._grid = Grid(np.ascontiguousarray(arr))
        self.occupied = arr

    @property
    def size(self) -> Tuple[int, int]:
        """(width, height) in cells."""
        w, h = self._grid.size
        return (int(w), int(h))

    @property
    def corners(self) -> int:
        """The number of convex cell corners (the points shortest paths turn at)."""
        return int(self._grid.corners)

    def check_point(self, p: Sequence[float], what: str = "point") -> None:
        """ValueError naming ``what`` unless ``p`` is a legal query point (in the map, not in a
        blocked cell, not on a double corner whose own cell is blocked)."""
        self._grid.check_point(_point(p, what), what)

    def segment_free(self, a: Sequence[float], b: Sequence[float]) -> bool:
        """Is the straight segment from ``a`` to ``b`` free by the rules above? Exact when both
        are lattice points (or have coordinates that are multiples of a power of two)."""
        return bool(self._grid.segment_free(_point(a, "a"), _point(b, "b")))

    def prepare(self, time_limit_s: Optional[float] = None) -> int:
        """Finds every corner's edges now, on the core's threads (GIL released); returns how many
        (each counted at both ends). Prepared, no query pays for edges, and a small grid (at
        most 1 024 corners) also gets a table of the shortest distance between every two corners
        (12 bytes a pair), which answers the queries that a search would answer slowly, and a
        larger one whose paths mostly wind may get landmarks (8 corners' distances to every
        corner, 32 bytes a corner) that bound a long search's rest of the way: the same lengths
        (to rounding), though where several paths are equally short it may return another of
        them. TimeoutError past ``time_limit_s`` seconds (the edges found stay);
        MemoryError when they would not fit in this machine's memory (estimated first from a
        sample of corners: a map of scattered single cells can have millions of corners)."""
        return int(self._grid.prepare(_limit(time_limit_s)))

    def shortest_path(
        self,
        start: Sequence[float],
        goal: Sequence[float],
        time_limit_s: Optional[float] = None,
    ) -> Optional[GridPath]:
        """The shortest path from ``start`` to ``goal`` (cell units), or None when the goal cannot
        be reached. ValueError naming the point when one is illegal; TimeoutError past
        ``time_limit_s`` seconds; Ctrl-C raises KeyboardInterrupt."""
        if time_limit_s is None:  # the common case: plain tuples, checked by the core alone
            found = self._grid.shortest_path_plain(start, goal)
            if found is not NotImplemented:
                return found
        a, b = _point(start, "start"), _point(goal, "goal")
        return self._grid.shortest_path(a, b, _limit(time_limit_s))

    def shortest_paths(
        self,
        starts: Any,
        goals: Any,
        time_limit_s: Optional[float] = None,
    ) -> Tuple[np.ndarray, List[Optional[np.ndarray]]]:
        """Many queries at once, in parallel on the core's threads with the GIL released:
        ``starts`` and ``goals`` arrays of shape (n, 2). Returns the lengths (a float array, NaN
        where no path exists) and the paths ((k, 2) arrays, None where none exists), in order.
        ValueError naming the first illegal point (``starts[i]``); TimeoutError past
        ``time_limit_s`` seconds for the whole batch."""
        a, b = _points(starts, "starts"), _points(goals, "goals")
        if len(a) != len(b):
            raise ValueError(f"starts and goals: {len(a)} starts but {len(b)} goals")
        lengths, paths = self._grid.shortest_paths(a, b, _limit(time_limit_s))
        return lengths, list(paths)

    def shortest_paths_flat(
        self,
        starts: Any,
        goals: Any,
        time_limit_s: Optional[float] = None,
    ) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``shortest_paths`` with every path in one array, for services that answer thousands
        of queries a call (no Python object a path): the lengths (cell units, NaN where no path
        exists), the points of all paths one after another ((m, 2), cell units) and the offsets
        ((n + 1,) int64): path i is ``points[offsets[i]:offsets[i + 1]]``, empty where none
        exists. Same errors as ``shortest_paths``."""
        a, b = _points(starts, "starts"), _points(goals, "goals")
        if len(a) != len(b):
            raise ValueError(f"starts and goals: {len(a)} starts but {len(b)} goals")
        return self._grid.shortest_paths_flat(a, b, _limit(time_limit_s))

    def __repr__(self) -> str:
        w, h = self.size
        return f"GridMap({w} x {h} cells, {self.corners} corners)"
