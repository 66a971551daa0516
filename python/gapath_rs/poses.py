"""Time-stamped poses of a path, as a robot stack reads them: a float64 array (n, 4) of
``t, x, y, heading`` (seconds, workspace units, radians in (-pi, pi]), consecutive rows distinct, the
first the start pose and the last the goal pose; and their CSV and JSON forms.

Three motions are sampled, in the core (``rust/src/poses.rs``; no Python loop per row):
- a polyline driven like ``PlanResult.travel_time``: each leg at ``speed``, turning on the spot at
  each waypoint at ``turn_rate`` (a turn shows as two rows at one place, with different headings);
- lines and arcs (``SmoothPath.pieces``) at ``speed``;
- a schedule (``TimedPath``): each leg between its departure and the next arrival, a wait as two rows
  at one place and different times.
"""

from __future__ import annotations

import io
import json
import math
import os
from typing import IO, Any, Optional, Sequence, Union

import numpy as np

from . import _core
from ._check import real

#: The columns of a poses array, in order.
COLUMNS = ("t", "x", "y", "heading")

PathLike = Union[str, "os.PathLike[str]"]


def check_step(step: Any) -> Optional[float]:
    """``step`` as a float (> 0, finite), or None (only the path's own vertices and piece ends)."""
    if step is None:
        return None
    s = real(step, "step")
    if not s > 0:
        raise ValueError(f"step: must be finite and > 0 (workspace units), got {s}")
    return s


def _positive(v: Any, name: str, unit: str, allow_inf: bool = False) -> float:
    if allow_inf and isinstance(v, (float, np.floating)) and v == math.inf:
        return math.inf
    x = real(v, name)
    if not x > 0:
        raise ValueError(f"{name}: must be > 0 ({unit}), got {x}")
    return x


def single(point: Sequence[float], t: float = 0.0, heading: float = 0.0) -> np.ndarray:
    """The one pose of a path that does not move (start == goal)."""
    return np.array([[t, float(point[0]), float(point[1]), heading]], dtype=np.float64)


def _motion(step: Any, speed: Any, turn_rate: Any, t0: Any) -> tuple:
    """A motion's sampling arguments checked: (step or None, speed, turn rate, t0)."""
    return (
        check_step(step),
        _positive(speed, "speed", "units per second"),
        _positive(turn_rate, "turn_rate", "radians per second", allow_inf=True),
        real(t0, "t0"),
    )


def of_polyline(
    path: np.ndarray,
    step: Optional[float] = None,
    speed: float = 1.0,
    turn_rate: float = math.inf,
    t0: float = 0.0,
) -> np.ndarray:
    """Poses along a polyline (n, 2) driven leg by leg at ``speed`` (units/s), turning on the spot
    at each waypoint at ``turn_rate`` (rad/s; inf: at once), from time ``t0`` (s)."""
    args = _motion(step, speed, turn_rate, t0)
    p = np.ascontiguousarray(path, dtype=np.float64).reshape(-1, 2)
    return _core.poses_of_polyline(p, *args)


def of_schedule(
    path: np.ndarray, arrive: np.ndarray, depart: np.ndarray, step: Optional[float] = None
) -> np.ndarray:
    """Poses along a schedule: leg k driven from ``depart[k]`` to ``arrive[k + 1]`` (seconds), a
    wait at a waypoint shown by its arrival and departure rows."""
    step = check_step(step)
    p = np.ascontiguousarray(path, dtype=np.float64).reshape(-1, 2)
    a = np.ascontiguousarray(arrive, dtype=np.float64)
    d = np.ascontiguousarray(depart, dtype=np.float64)
    return _core.poses_of_schedule(p, a, d, step)


#: Columns of a piece table: kind (0 line, 1 arc), then a line's ax, ay, bx, by or an arc's cx, cy,
#: radius, start angle, sweep; then the piece's length and its gear (+1 forward, -1 backward).
PIECE_COLUMNS = 8


def piece_table(pieces: Sequence[Any], gears: Sequence[int] = ()) -> np.ndarray:
    """``SmoothPath.pieces`` (and their gears; none: all forward) as a float64 table (m, 8) (see
    ``PIECE_COLUMNS``), made once per path."""
    t = np.zeros((len(pieces), PIECE_COLUMNS))
    for k, p in enumerate(pieces):
        gear = float(gears[k]) if k < len(gears) else 1.0
        if p[0] == "line":
            (ax, ay), (bx, by) = p[1], p[2]
            t[k] = (0.0, ax, ay, bx, by, 0.0, math.hypot(bx - ax, by - ay), gear)
        else:
            (cx, cy), r, a0, sw = p[1], p[2], p[3], p[4]
            t[k] = (1.0, cx, cy, r, a0, sw, r * abs(sw), gear)
    return t


def of_pieces(
    table: np.ndarray,
    step: Optional[float] = None,
    speed: float = 1.0,
    turn_rate: float = math.inf,
    t0: float = 0.0,
) -> np.ndarray:
    """Poses along lines and arcs (a ``piece_table``) driven at ``speed`` (units/s), a turn on the
    spot between two pieces (a sharp corner) at ``turn_rate`` (rad/s; inf: at once)."""
    args = _motion(step, speed, turn_rate, t0)
    t = np.ascontiguousarray(table, dtype=np.float64).reshape(-1, PIECE_COLUMNS)
    return _core.poses_of_pieces(t, *args)


def check_poses(poses: Any, what: str = "poses") -> np.ndarray:
    """``poses`` as a float64 (n, 4) array; ValueError naming ``what`` otherwise."""
    a = np.asarray(poses, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != 4 or len(a) == 0:
        raise ValueError(
            f"{what}: expected an array of shape (n, 4) (t, x, y, heading), got shape {a.shape}"
        )
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{what}: every value must be finite")
    return a


def _write(text: str, file: Union[PathLike, IO[str], None]) -> Optional[str]:
    if file is None:
        return text
    if hasattr(file, "write"):
        file.write(text)  # type: ignore[union-attr]
        return None
    with open(os.fspath(file), "w", encoding="utf-8", newline="") as f:  # type: ignore[arg-type]
        f.write(text)
    return None


def to_csv(poses: Any, file: Union[PathLike, IO[str], None] = None) -> Optional[str]:
    """Poses as CSV with the header ``t,x,y,heading`` and every float in its shortest exact form
    (read back bit for bit): written to ``file`` (a path or an open text file), or returned."""
    a = check_poses(poses)
    out = io.StringIO()
    out.write(",".join(COLUMNS) + "\n")
    for row in a.tolist():
        out.write(",".join(repr(v) for v in row) + "\n")
    return _write(out.getvalue(), file)


def to_json(poses: Any, file: Union[PathLike, IO[str], None] = None, **meta: Any) -> Optional[str]:
    """Poses as JSON: ``{"columns": ["t", "x", "y", "heading"], "poses": [[...], ...], **meta}``
    (``meta``: e.g. ``frame_id``, ``unit``), written to ``file`` or returned."""
    a = check_poses(poses)
    return _write(json.dumps({"columns": list(COLUMNS), "poses": a.tolist(), **meta}), file)


def read_csv(file: PathLike) -> np.ndarray:
    """Poses written by ``to_csv``."""
    p = os.fspath(file)
    with open(p, encoding="utf-8") as f:
        header = f.readline().strip()
        if header != ",".join(COLUMNS):
            raise ValueError(f"{p}: expected the header {','.join(COLUMNS)!r}, got {header!r}")
        rows = [[float(v) for v in line.split(",")] for line in f if line.strip()]
    return check_poses(rows, p)


def read_json(file: PathLike) -> np.ndarray:
    """Poses written by ``to_json``."""
    p = os.fspath(file)
    with open(p, encoding="utf-8") as f:
        d = json.load(f)
    if not isinstance(d, dict) or d.get("columns") != list(COLUMNS):
        raise ValueError(f"{p}: expected a JSON object with columns {list(COLUMNS)}")
    return check_poses(d.get("poses"), p)
