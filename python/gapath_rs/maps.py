"""Real maps: MovingAI grid benchmarks (``.map`` / ``.scen``) and ROS occupancy maps (map_server YAML
+ PGM/PNG), turned into scenarios whose obstacles are the occupied cells merged into few rectangles.

Conventions:
- MovingAI: cell (x, y) is the square [x, x+1] x [y, y+1], y growing downwards (row y of the file);
  ``.scen`` start and goal values are used directly as points (the convention of the any-angle
  lengths in ``arena.anyangle.json``). ``.`` and ``G`` are free; ``@``, ``O``, ``T``, ``S``, ``W``
  are not passable.
- ROS: world coordinates in metres; ``origin`` is the pose [x, y, yaw] of the lower-left pixel; the
  image's first row is the top of the map; pixel (row i, column j) covers
  [x0 + j*res, x0 + (j+1)*res] x [y0 + (H-1-i)*res, y0 + (H-i)*res]. Unknown cells are obstacles
  unless ``unknown_is_free=True``.
- Arrays (``from_array``, ``from_costmap``, ``from_occupancy_grid``): the ROS convention, with the
  array's row 0 the top of the map (``first_row="top"``, as an image) or its bottom
  (``first_row="bottom"``, as ``nav_msgs/OccupancyGrid.data`` and most numpy grids indexed [y, x]).
"""

from __future__ import annotations

import math
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import costmap as _costmap
from ._check import finite, pair, real
from ._files import check_pixels, read_bytes, read_text
from ._text import short_repr as _short
from .scenario import Rect, Scenario

PathLike = Union[str, "os.PathLike[str]"]

#: Half-side of the plug closing a diagonal pinch, relative to the cell size (see ``pinch_plugs``).
PLUG_REL = 1e-3

MOVINGAI_FREE = set(".G")
MOVINGAI_BLOCKED = set("@OTSW")


#: The most rectangles a map may merge into (the planner's environment takes about 2.5 KB each).
MAX_OBSTACLES = 500_000
#: A disc robot on a map that is not a costmap keeps, softly, this many radii of clearance by
#: default (its ``preferred_clearance``), as nav2's inflation layer does out of the box: nav2's
#: defaults (a 0.22 m robot, 0.55 m inflation) ask for a band of 1.5 radii at a cost that decays
#: exponentially; our term is linear in the shortfall, and one radius centres a path in aisles of
#: up to four radii without detours. Name ``preferred_clearance`` (0 for none) to choose otherwise.
INFLATION_PER_RADIUS = 1.0


def merge_cells(occupied: np.ndarray) -> List[Tuple[int, int, int, int]]:
    """Occupied cells of a boolean grid (rows, cols) as few rectangles (row0, col0, row1, col1),
    half-open: runs of a row are merged, then equal runs of consecutive rows. They cover exactly the
    occupied cells, without overlap. ValueError past MAX_OBSTACLES rectangles (a checkerboard of a
    few kilobytes of PNG would otherwise make millions)."""
    occ = np.asarray(occupied, dtype=bool)
    rows, cols = occ.shape
    # Each rectangle starts a run in some row: when even the runs are few, no counting is needed.
    starts = int(np.count_nonzero(occ[:, :1])) + int(np.count_nonzero(occ[:, 1:] & ~occ[:, :-1]))
    check = starts > MAX_OBSTACLES
    open_runs: Dict[Tuple[int, int], int] = {}  # (c0, c1) -> first row
    out: List[Tuple[int, int, int, int]] = []
    for r in range(rows + 1):
        runs = set()
        if r < rows:
            line = occ[r]
            edges = np.flatnonzero(np.diff(np.concatenate(([0], line.view(np.int8), [0]))))
            runs = {(int(edges[k]), int(edges[k + 1])) for k in range(0, len(edges), 2)}
        for run in sorted(set(open_runs) - runs):
            out.append((open_runs.pop(run), run[0], r, run[1]))
        if check and len(out) + len(open_runs) > MAX_OBSTACLES:
            raise ValueError(
                f"the map merges into more than {MAX_OBSTACLES} rectangles (about {starts} runs of"
                " blocked cells); a map this fragmented is refused"
            )
        for run in sorted(runs - set(open_runs)):
            open_runs[run] = r
    return sorted(out)


def pinch_points(occupied: np.ndarray) -> List[Tuple[int, int]]:
    """Grid corners (row, col) where two blocked cells touch diagonally and the other two cells of
    the 2x2 block are free: the blocked cells meet in one point, with no passage between them."""
    return [(int(r) + 1, int(k) + 1) for r, k in zip(*np.nonzero(_pinch_mask(occupied)))]


def _pinch_mask(occupied: np.ndarray) -> np.ndarray:
    """Per interior grid corner (rows - 1, cols - 1): is it a diagonal pinch?"""
    occ = np.asarray(occupied, dtype=bool)
    a, b = occ[:-1, :-1], occ[1:, 1:]  # upper-left, lower-right of each 2x2 block
    c, d = occ[:-1, 1:], occ[1:, :-1]  # upper-right, lower-left
    return (a & b & ~c & ~d) | (c & d & ~a & ~b)


@dataclass
class OccupancyMap:
    """A grid map: ``occupied`` (rows, cols) with row 0 first in the file, the world box of each cell,
    and the merged rectangles as scenario obstacles, plus a plug at each diagonal pinch."""

    occupied: np.ndarray
    bounds: Tuple[float, float, float, float]
    resolution: float
    y_down: bool  # MovingAI: row r is y in [r, r+1]; ROS: row 0 is the top
    source: str
    obstacles: Tuple[Rect, ...] = ()
    #: The clearance (world units) a costmap's inflation asks for (0 for other maps): the
    #: default ``preferred_clearance`` of plans on the map (see ``INFLATION_PER_RADIUS``).
    preferred_clearance: float = 0.0
    _grid: Any = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not self.obstacles:
            try:
                cells = merge_cells(self.occupied)
            except ValueError as e:
                raise ValueError(f"{self.source}: {e}") from None
            # The cap counts every obstacle made: the plugs too (a checkerboard is all pinches).
            pinches = int(np.count_nonzero(_pinch_mask(self.occupied)))
            if len(cells) + pinches > MAX_OBSTACLES:
                raise ValueError(
                    f"{self.source}: the map makes {len(cells)} rectangles and {pinches} plugs at"
                    f" diagonal pinches, more than {MAX_OBSTACLES} obstacles; a map this"
                    " fragmented is refused"
                )
            rects = [self.cell_box(r0, c0, r1, c1) for r0, c0, r1, c1 in cells]
            self.obstacles = tuple(rects + self.pinch_plugs())

    def pinch_plugs(self) -> List[Rect]:
        """A square of half-side ``PLUG_REL`` cells on each diagonal pinch: two cells that touch at a
        corner are one wall (no zero-width corridor), but the collision predicate lets a segment
        through their single common point, which the plug closes."""
        h = PLUG_REL * self.resolution
        out = []
        for r, c in pinch_points(self.occupied):
            corner = self.cell_box(r, c, r + 1, c + 1)
            x, y = corner.min if self.y_down else (corner.min[0], corner.max[1])
            out.append(Rect((x - h, y - h), (x + h, y + h)))
        return out

    def cell_box(self, r0: int, c0: int, r1: int, c1: int) -> Rect:
        """The world rectangle of the cells [r0, r1) x [c0, c1)."""
        x0, y0, _, y1 = self.bounds
        res = self.resolution
        if self.y_down:
            return Rect((x0 + c0 * res, y0 + r0 * res), (x0 + c1 * res, y0 + r1 * res))
        return Rect((x0 + c0 * res, y1 - r1 * res), (x0 + c1 * res, y1 - r0 * res))

    def scenario(
        self,
        start: Sequence[float],
        goal: Sequence[float],
        robot_radius: float = 0.0,
        name: str = "",
        reference: Optional[Dict[str, Any]] = None,
    ) -> Scenario:
        """A scenario on this map (start and goal in world coordinates; errors name the map file)."""
        try:
            sc = Scenario(
                bounds=self.bounds,
                start=pair(start),
                goal=pair(goal),
                obstacles=self.obstacles,
                robot_radius=robot_radius,
                name=name or _display_name(self.source),
                reference=reference,
            )
        except ValueError as e:
            raise ValueError(f"{self.source}: {e}") from None
        # A robot on a map gets a band to keep, as nav2's inflation layer gives it by default.
        band = 0.0
        if self.preferred_clearance > 0:
            band = self.preferred_clearance
        elif robot_radius > 0:
            band = INFLATION_PER_RADIUS * float(robot_radius)
        return sc._labelled(self.source, band, self.unit)

    def grid(self) -> Any:
        """The map's exact grid engine (``gapath_rs.grid.GridMap``, built on first use and kept):
        shortest paths of a point robot by the GPPC rules, in cell units (x the column, y the row
        of ``occupied``)."""
        if self._grid is None:
            from .grid import GridMap

            self._grid = GridMap(self.occupied)
        return self._grid

    def to_cells(self, p: Sequence[float], what: str = "point") -> Tuple[float, float]:
        """World point p in the grid engine's cell units (the identity on a MovingAI map)."""
        x0, y0, _, y1 = self.bounds
        if not (isinstance(p, (tuple, list, np.ndarray)) and len(p) == 2):
            raise TypeError(f"{what}: expected a point (x, y), got {_short(p)}")
        x, y = real(p[0], f"{what}[0]"), real(p[1], f"{what}[1]")
        res = self.resolution
        return ((x - x0) / res, (y - y0) / res if self.y_down else (y1 - y) / res)

    def to_world(self, cells: np.ndarray) -> np.ndarray:
        """Points (n, 2) in cell units back in world coordinates."""
        x0, y0, _, y1 = self.bounds
        res = self.resolution
        c = np.asarray(cells, dtype=float).reshape(-1, 2)
        ys = y0 + c[:, 1] * res if self.y_down else y1 - c[:, 1] * res
        return np.stack([x0 + c[:, 0] * res, ys], axis=1)

    def _cells_checked(self, p: Any, what: str) -> Tuple[float, float]:
        """``to_cells(p)``, with a ValueError naming the world point when the grid refuses it."""
        c = self.to_cells(p, what)
        try:
            self.grid().check_point(c, what)
        except ValueError as e:
            why = str(e).split("): ", 1)[-1]
            raise ValueError(
                f"{self.source}: {what} ({float(p[0])!r}, {float(p[1])!r}) {self.unit}: {why}"
            ) from None
        return c

    def shortest_path(
        self, start: Sequence[float], goal: Sequence[float], time_limit_s: Optional[float] = None
    ) -> Optional[np.ndarray]:
        """The exact shortest path of a point robot from start to goal (world coordinates) by the
        GPPC rules: an (n, 2) array (one point when start == goal), or None when none exists.
        ValueError naming the point when one is outside the map or in a blocked cell."""
        a, b = self._cells_checked(start, "start"), self._cells_checked(goal, "goal")
        found = self.grid().shortest_path(a, b, time_limit_s=time_limit_s)
        if found is None:
            return None
        out = self.to_world(found.points)
        out[0], out[-1] = start, goal  # the ends exactly as given
        return out

    def shortest_paths(
        self, starts: Any, goals: Any, time_limit_s: Optional[float] = None
    ) -> Tuple[np.ndarray, List[Optional[np.ndarray]]]:
        """Many queries at once (world coordinates, arrays of shape (n, 2)), in parallel with the
        GIL released: the lengths (world units, NaN where no path exists) and the paths."""
        a, b, cells = self._batch_cells(starts, goals)
        lengths, paths = self.grid().shortest_paths(cells[0], cells[1], time_limit_s=time_limit_s)
        out: List[Optional[np.ndarray]] = []
        for k, p in enumerate(paths):
            if p is None:
                out.append(None)
                continue
            w = self.to_world(p)
            w[0], w[-1] = a[k], b[k]  # the ends exactly as given
            out.append(w)
        return lengths * self.resolution, out

    def shortest_paths_flat(
        self, starts: Any, goals: Any, time_limit_s: Optional[float] = None
    ) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``shortest_paths`` with every path in one array (world coordinates): the lengths
        (world units, NaN where no path exists), all paths' points one after another ((m, 2))
        and the offsets ((n + 1,) int64): path i is ``points[offsets[i]:offsets[i + 1]]``,
        empty where none exists."""
        a, b, cells = self._batch_cells(starts, goals)
        lengths, points, offsets = self.grid().shortest_paths_flat(
            cells[0], cells[1], time_limit_s=time_limit_s
        )
        world = self.to_world(points)
        found = offsets[1:] > offsets[:-1]
        world[offsets[:-1][found]] = a[found]  # the ends exactly as given
        world[offsets[1:][found] - 1] = b[found]
        return lengths * self.resolution, world, offsets

    def _batch_cells(self, starts: Any, goals: Any) -> Tuple[np.ndarray, np.ndarray, List[Any]]:
        """A batch's world points as arrays, and in cell units (each checked, named if refused)."""
        a, b = np.asarray(starts, dtype=float), np.asarray(goals, dtype=float)
        for what, arr in (("starts", a), ("goals", b)):
            if arr.ndim != 2 or arr.shape[1] != 2:
                raise ValueError(
                    f"{what}: expected an array of shape (n, 2), got shape {arr.shape}"
                )
        cells = [
            np.array([self._cells_checked(p, f"{w}[{i}]") for i, p in enumerate(arr)]).reshape(
                -1, 2
            )
            for w, arr in (("starts", a), ("goals", b))
        ]
        return a, b, cells

    def to_costmap(
        self,
        inscribed_radius: float,
        inflation_radius: float,
        cost_scaling_factor: float = _costmap.COST_SCALING_FACTOR,
    ) -> np.ndarray:
        """The map as a nav2 cost grid (uint8, rows as ``occupied``) by nav2's inflation rule: see
        ``gapath_rs.costmap.inflate`` (radii in world units)."""
        return _costmap.inflate(
            self.occupied, self.resolution, inscribed_radius, inflation_radius, cost_scaling_factor
        )

    @property
    def unit(self) -> str:
        """The unit of world coordinates: 'cells' (MovingAI) or 'm' (ROS maps and images)."""
        return "cells" if self.y_down else "m"

    def cell_of(self, p: Sequence[float]) -> Tuple[int, int]:
        """(row, col) of the cell containing world point p."""
        x0, y0, _, y1 = self.bounds
        c = int(math.floor((p[0] - x0) / self.resolution))
        r = (
            int(math.floor((p[1] - y0) / self.resolution))
            if self.y_down
            else int(math.floor((y1 - p[1]) / self.resolution))
        )
        return r, c


#: The first bytes of the image formats a user may hand over by mistake, with their names.
_IMAGE_MAGIC = (
    (b"\x89PNG", "PNG"),
    (b"\xff\xd8\xff", "JPEG"),
    (b"GIF8", "GIF"),
    (b"BM", "BMP"),
    (b"II*\x00", "TIFF"),
    (b"MM\x00*", "TIFF"),
    (b"P5", "PGM"),
    (b"P2", "PGM"),
)


def _image_kind(data: bytes) -> str:
    """The name of the image format ``data`` starts with, or ''."""
    return next((name for magic, name in _IMAGE_MAGIC if data.startswith(magic)), "")


def _movingai_header(p: str, lines: List[str]) -> Tuple[int, int, int]:
    """A .map's header: (height, width, the index of its 'map' line); errors name the line."""
    header: Dict[str, str] = {}
    i = 0
    while i < len(lines) and lines[i].strip() != "map":
        parts = lines[i].split()
        if len(parts) != 2 or parts[0] not in ("type", "height", "width"):
            raise ValueError(
                f"{p}: line {i + 1}: expected a header line 'type|height|width VALUE' or 'map', got {_short(lines[i])}"
            )
        header[parts[0]] = parts[1]
        i += 1
    for key in ("type", "height", "width"):
        if key not in header:
            raise ValueError(f"{p}: header: missing '{key}'")
    if i == len(lines):
        raise ValueError(f"{p}: header: missing the 'map' line")
    try:
        h, w = int(header["height"]), int(header["width"])
    except ValueError:
        raise ValueError(
            f"{p}: header: height and width must be integers, got {_short(header['height'])}, {_short(header['width'])}"
        ) from None
    if h <= 0 or w <= 0:
        raise ValueError(f"{p}: header: height and width must be positive, got {h} x {w}")
    check_pixels(p, h, w)
    return h, w, i


def load_movingai_map(map_path: PathLike) -> OccupancyMap:
    """Read a MovingAI ``.map`` file; errors name the file and the line."""
    p = os.fspath(map_path)
    data = read_bytes(p)
    kind = _image_kind(data)
    if kind:
        raise ValueError(
            f"{p}: this is a {kind} image, not a MovingAI .map (text starting 'type octile'): give"
            " its ROS map_server .yaml, or the image itself with its resolution"
            " (maps.load_image_map(path, resolution); gapath plan --map IMAGE --resolution R)"
        )
    lines = data.decode("ascii", "replace").splitlines()
    h, w, i = _movingai_header(p, lines)
    grid = lines[i + 1 :]
    while grid and not grid[-1].strip():
        grid.pop()
    if len(grid) != h:
        raise ValueError(f"{p}: expected {h} grid rows (height), got {len(grid)}")
    for r, row in enumerate(grid):
        if len(row) != w:
            raise ValueError(f"{p}: line {i + 2 + r}: expected {w} cells (width), got {len(row)}")
    # One lookup over all cells (vectorised: a 2000 x 2000 map parses in milliseconds).
    cells = np.frombuffer("".join(grid).encode("latin-1", "replace"), dtype=np.uint8).reshape(h, w)
    lut = np.full(256, 2, dtype=np.uint8)  # 0 free, 1 blocked, 2 unknown character
    lut[[ord(ch) for ch in MOVINGAI_FREE]] = 0
    lut[[ord(ch) for ch in MOVINGAI_BLOCKED]] = 1
    k = lut[cells]
    bad = np.argwhere(k == 2)
    if len(bad):
        r, c = (int(v) for v in bad[0])
        raise ValueError(
            f"{p}: line {i + 2 + r}, column {c + 1}: unknown cell character {grid[r][c]!r}"
        )
    occ: np.ndarray = np.asarray(k == 1)
    return OccupancyMap(
        occupied=occ, bounds=(0.0, 0.0, float(w), float(h)), resolution=1.0, y_down=True, source=p
    )


def read_scen(scen_path: PathLike) -> List[Dict[str, Any]]:
    """The queries of a MovingAI ``.scen`` file (version 1): bucket, map, width, height, start, goal,
    optimal (octile) length."""
    p = os.fspath(scen_path)
    lines = read_text(p).splitlines()
    if not lines or lines[0].split() != ["version", "1"] and lines[0].split() != ["version", "1.0"]:
        raise ValueError(f"{p}: line 1: expected 'version 1'")
    out: List[Dict[str, Any]] = []
    for n, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        f = line.split("\t")
        if len(f) != 9:
            raise ValueError(f"{p}: line {n}: expected 9 tab-separated fields, got {len(f)}")
        try:
            out.append(
                {
                    "bucket": int(f[0]),
                    "map": f[1],
                    "width": int(f[2]),
                    "height": int(f[3]),
                    "start": (float(f[4]), float(f[5])),
                    "goal": (float(f[6]), float(f[7])),
                    "optimal_length": float(f[8]),
                }
            )
        except ValueError as e:
            raise ValueError(f"{p}: line {n}: {e}") from None
        q = out[-1]
        if not all(math.isfinite(v) for v in (*q["start"], *q["goal"], q["optimal_length"])):
            raise ValueError(f"{p}: line {n}: start, goal and optimal length must be finite")
    return out


def load_movingai(
    map_path: PathLike,
    scen_path: Optional[PathLike] = None,
    start: Optional[Sequence[float]] = None,
    goal: Optional[Sequence[float]] = None,
    robot_radius: float = 0.0,
) -> Union[Scenario, List[Scenario]]:
    """A MovingAI map as a Scenario from ``start`` to ``goal``, or, with a ``.scen`` file, the list of
    scenarios of its queries (``reference`` holds the query's octile ``grid_optimal_length``)."""
    grid = load_movingai_map(map_path)
    if scen_path is None:
        if start is None or goal is None:
            raise ValueError(f"{os.fspath(map_path)}: give start and goal, or a .scen file")
        return grid.scenario(start, goal, robot_radius)
    queries = read_scen(scen_path)
    h, w = grid.occupied.shape
    out: List[Scenario] = []
    for k, q in enumerate(queries):
        if (q["width"], q["height"]) != (w, h):
            raise ValueError(
                f"{os.fspath(scen_path)}: query {k}: map size {q['width']}x{q['height']} differs from the map's {w}x{h}"
            )
        name = f"{os.path.basename(os.fspath(map_path))}#{k}"
        ref = {"grid_optimal_length": q["optimal_length"]}
        if not out:
            out.append(grid.scenario(q["start"], q["goal"], robot_radius, name=name, reference=ref))
        else:  # one map: the queries share its prepared environment
            out.append(out[0].with_ends(q["start"], q["goal"], name=name, reference=ref))
    return out


def _read_yaml(p: str) -> Dict[str, Any]:
    try:
        import yaml
    except ImportError:  # pragma: no cover - depends on the installation
        raise ImportError("ROS maps need PyYAML: pip install 'gapath_rs[maps]'") from None
    text = read_text(p)
    try:
        d = yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise ValueError(f"{p}: malformed YAML: {e}") from None
    if not isinstance(d, dict):
        raise ValueError(f"{p}: expected a YAML mapping of map_server fields")
    return d


def _pgm_header(path: str, data: bytes) -> Tuple[List[bytes], int]:
    """A PGM's three header fields (width, height, maxval), comments skipped, and where they end."""
    fields: List[bytes] = []
    pos = 2
    while len(fields) < 3:
        while pos < len(data) and data[pos : pos + 1].isspace():
            pos += 1
        if data[pos : pos + 1] == b"#":
            while pos < len(data) and data[pos : pos + 1] not in (b"\n", b"\r"):
                pos += 1
            continue
        start = pos
        while pos < len(data) and not data[pos : pos + 1].isspace():
            pos += 1
        if start == pos:
            raise ValueError(f"{path}: truncated PGM header")
        fields.append(data[start:pos])
    return fields, pos


def read_pgm(path: str) -> np.ndarray:
    """A P5 (binary) or P2 (ASCII) PGM image as a (rows, cols) array of grey levels 0..maxval scaled to 0..255."""
    data = read_bytes(path)
    magic = data[:2]
    if magic not in (b"P5", b"P2"):
        raise ValueError(f"{path}: not a PGM image (magic {_short(magic)}, expected P5 or P2)")
    fields, pos = _pgm_header(path, data)
    try:
        w, h, maxval = (int(x) for x in fields)
    except ValueError:
        raise ValueError(f"{path}: bad PGM header {_short(fields)}") from None
    if w <= 0 or h <= 0 or not 0 < maxval < 65536:
        raise ValueError(f"{path}: bad PGM size {w}x{h} or maxval {maxval}")
    check_pixels(path, h, w)
    if magic == b"P5":
        pos += 1  # one whitespace byte after maxval
        dtype = np.dtype(">u2") if maxval > 255 else np.dtype(np.uint8)
        n = w * h * dtype.itemsize
        if len(data) - pos < n:
            raise ValueError(f"{path}: expected {w}x{h} pixels, the file is too short")
        img = np.frombuffer(data[pos : pos + n], dtype=dtype).reshape(h, w).astype(np.float64)
    else:
        vals = data[pos:].split()
        if len(vals) < w * h:
            raise ValueError(f"{path}: expected {w * h} pixel values, got {len(vals)}")
        img = np.array([int(v) for v in vals[: w * h]], dtype=np.float64).reshape(h, w)
    if img.size and img.max() > maxval:
        raise ValueError(f"{path}: pixel values up to {int(img.max())}, above maxval {maxval}")
    return img * (255.0 / maxval)


def _read_image(path: str) -> np.ndarray:
    if path.lower().endswith((".pgm", ".pnm")):
        return read_pgm(path)
    try:
        from PIL import Image
    except ImportError:  # pragma: no cover - depends on the installation
        raise ImportError(
            f"{path}: reading this image needs Pillow: pip install 'gapath_rs[maps]'"
        ) from None
    read_bytes(path)  # a regular file, not too large
    try:
        im = Image.open(path)
        check_pixels(path, im.size[1], im.size[0])  # from the header, before decoding
        im.load()
    except OSError as e:
        raise ValueError(f"{path}: cannot read image: {e}") from None
    return np.asarray(im.convert("L"), dtype=np.float64)


def load_ros_map(yaml_path: PathLike, unknown_is_free: bool = False) -> OccupancyMap:
    """A ROS map_server map (YAML + PGM/PNG). Fields: image, resolution, origin [x, y, yaw], negate,
    occupied_thresh, free_thresh, mode (trinary, scale, raw). Errors name the file and the field."""
    p = os.fspath(yaml_path)
    return _map_from_fields(_read_yaml(p), p, os.path.dirname(p), unknown_is_free)


def load_image_map(
    image_path: PathLike,
    resolution: float,
    origin: Sequence[float] = (0.0, 0.0),
    negate: bool = False,
    occupied_thresh: float = 0.65,
    free_thresh: float = 0.196,
    unknown_is_free: bool = False,
) -> OccupancyMap:
    """A plain occupancy image (PGM, PNG, ...) read as a ROS map_server map would read it with these
    fields: ``resolution`` in m per pixel, ``origin`` (x, y) of the lower-left pixel in metres, dark
    pixels occupied (``negate`` flips it), trinary thresholds. Errors name the image and the field."""
    p = os.fspath(image_path)
    if isinstance(origin, (str, bytes)) or not hasattr(origin, "__len__") or len(origin) != 2:
        raise ValueError(f"{p}: origin: expected (x, y), got {_short(origin)}")
    if negate not in (0, 1) or not isinstance(negate, (bool, int)):
        raise ValueError(f"{p}: negate: expected True or False, got {_short(negate)}")
    fields = {
        "image": os.path.abspath(p),
        "resolution": resolution,
        "origin": [*origin, 0.0],
        "negate": int(bool(negate)),
        "occupied_thresh": occupied_thresh,
        "free_thresh": free_thresh,
    }
    return _map_from_fields(fields, p, os.path.dirname(p), unknown_is_free)


def _scale_fields(d: Dict[str, Any], p: str) -> Tuple[float, List[float]]:
    """The map_server fields that place a map, checked: its resolution and origin [x, y, yaw]."""
    for key in ("image", "resolution", "origin"):
        if key not in d:
            raise ValueError(f"{p}: {key}: missing")
    res = d["resolution"]
    if isinstance(res, bool) or not isinstance(res, (int, float)) or not (res > 0 and finite(res)):
        raise ValueError(f"{p}: resolution: must be a positive number, got {_short(res)}")
    if res < 1e-9:
        raise ValueError(f"{p}: resolution: {res!r} m per cell is too small to compute with")
    origin = d["origin"]
    if not (
        isinstance(origin, list)
        and len(origin) == 3
        and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and finite(v) for v in origin
        )
    ):
        raise ValueError(f"{p}: origin: expected [x, y, yaw] numbers, got {_short(origin)}")
    if origin[2] != 0:
        raise ValueError(
            f"{p}: origin: a rotated map (yaw {origin[2]}) is not supported; obstacles are axis-aligned"
        )
    return res, origin


def _map_from_fields(
    d: Dict[str, Any], p: str, base_dir: str, unknown_is_free: bool
) -> OccupancyMap:
    """The map of map_server fields ``d`` (from the file ``p``; a relative image is under base_dir)."""
    res, origin = _scale_fields(d, p)
    occ_t = d.get("occupied_thresh", 0.65)
    free_t = d.get("free_thresh", 0.196)
    for name, v in (("occupied_thresh", occ_t), ("free_thresh", free_t)):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0.0 <= v <= 1.0:
            raise ValueError(f"{p}: {name}: must be in [0, 1], got {_short(v)}")
    if free_t > occ_t:
        raise ValueError(f"{p}: free_thresh ({free_t}) must not exceed occupied_thresh ({occ_t})")
    negate = d.get("negate", 0)
    if negate not in (0, 1, True, False):
        raise ValueError(f"{p}: negate: must be 0 or 1, got {_short(negate)}")
    mode = d.get("mode", "trinary")
    if mode not in ("trinary", "scale", "raw"):
        raise ValueError(f"{p}: mode: must be trinary, scale or raw, got {_short(mode)}")
    if not isinstance(d["image"], str):  # a list (an alias bomb, say) is never expanded
        raise ValueError(f"{p}: image: expected a file name, got {_short(d['image'])}")
    img_path = d["image"]
    if not os.path.isabs(img_path):
        img_path = os.path.join(base_dir, img_path)
    if not os.path.exists(img_path):
        raise ValueError(f"{p}: image: file not found: {img_path}")
    img = _read_image(img_path)
    if mode == "raw":
        occ_prob = np.where(img <= 100, img / 100.0, np.nan)
    else:
        occ_prob = img / 255.0 if negate else (255.0 - img) / 255.0
    occupied = occ_prob > occ_t
    free = occ_prob < free_t
    unknown = ~(occupied | free)
    blocked = occupied | (unknown & (not unknown_is_free))
    h, w = blocked.shape
    x0, y0 = float(origin[0]), float(origin[1])
    return OccupancyMap(
        occupied=blocked,
        bounds=(x0, y0, x0 + w * res, y0 + h * res),
        resolution=float(res),
        y_down=False,
        source=p,
    )


def _display_name(source: str) -> str:
    """A map's short name: its file's, and the topic of a bag (``maps.mcap:/costmap``)."""
    file, sep, topic = source.partition(":/")
    return os.path.basename(file) + (sep + topic if sep else "")


def _grid_array(a: Any, what: str) -> np.ndarray:
    """A 2-D, non-empty numpy array of at most MAX_PIXELS cells; TypeError/ValueError naming what."""
    if not isinstance(a, (np.ndarray, list, tuple)):
        raise TypeError(f"{what}: expected a 2-D array, got {type(a).__name__}")
    arr = np.asarray(a)
    if arr.ndim != 2 or arr.size == 0:
        raise ValueError(
            f"{what}: expected a non-empty 2-D array (rows, cols), got shape {arr.shape}"
        )
    check_pixels(what, arr.shape[0], arr.shape[1])
    if arr.dtype.kind not in "biuf":
        raise TypeError(f"{what}: expected numbers or booleans, got dtype {arr.dtype}")
    if arr.dtype.kind == "f" and not np.all(np.isfinite(arr)):
        raise ValueError(f"{what}: every cell must be finite")
    return arr


def _array_map(
    blocked: np.ndarray,
    resolution: Any,
    origin: Any,
    first_row: str,
    source: str,
    preferred_clearance: float = 0.0,
) -> OccupancyMap:
    """The map of a boolean grid whose row 0 is ``first_row`` ('top' or 'bottom')."""
    if isinstance(resolution, bool) or not isinstance(resolution, (int, float, np.floating)):
        raise TypeError(f"{source}: resolution: expected a number, got {_short(resolution)}")
    if not (finite(resolution) and resolution > 0):
        raise ValueError(f"{source}: resolution: must be a positive number, got {resolution!r}")
    if resolution < 1e-9:
        raise ValueError(
            f"{source}: resolution: {resolution!r} per cell is too small to compute with"
        )
    if isinstance(origin, (str, bytes)) or not hasattr(origin, "__len__") or len(origin) != 2:
        raise ValueError(f"{source}: origin: expected (x, y), got {_short(origin)}")
    x0, y0 = (real(v, f"{source}: origin[{i}]") for i, v in enumerate(origin))
    if first_row not in ("top", "bottom"):
        raise ValueError(
            f"{source}: first_row: expected 'top' or 'bottom', got {_short(first_row)}"
        )
    occ = np.ascontiguousarray(blocked[::-1] if first_row == "bottom" else blocked)
    h, w = occ.shape
    res = float(resolution)
    return OccupancyMap(
        occupied=occ,
        bounds=(x0, y0, x0 + w * res, y0 + h * res),
        resolution=res,
        y_down=False,
        source=source,
        preferred_clearance=preferred_clearance,
    )


def from_array(
    occupied: Any,
    resolution: float = 1.0,
    origin: Sequence[float] = (0.0, 0.0),
    first_row: str = "top",
    name: str = "array",
) -> OccupancyMap:
    """A map from a numpy occupancy grid (True or 1: blocked; False or 0: free), in the ROS
    convention: ``resolution`` world units (m) per cell, ``origin`` the (x, y) of the map's
    lower-left corner, ``first_row`` whether row 0 is the map's top (as an image) or its bottom
    (as ``OccupancyGrid.data`` or a grid indexed [y, x]). Costs: ``from_costmap``; OccupancyGrid
    values -1..100: ``from_occupancy_grid``."""
    arr = _grid_array(occupied, name)
    if arr.dtype.kind != "b" and not np.isin(arr, (0, 1)).all():
        raise ValueError(
            f"{name}: expected booleans or 0/1 cells, got values in {arr.min()!r}..{arr.max()!r};"
            " for a nav2 cost grid use from_costmap, for OccupancyGrid values from_occupancy_grid"
        )
    return _array_map(arr.astype(bool), resolution, origin, first_row, name)


def from_costmap(
    cost: Any,
    resolution: float,
    origin: Sequence[float] = (0.0, 0.0),
    first_row: str = "top",
    unknown_is_free: bool = False,
    preferred_clearance: Optional[float] = None,
    name: str = "costmap",
) -> OccupancyMap:
    """A map from a nav2 cost grid (0 free, 1..252 inflation, 253 inscribed, 254 lethal, 255
    unknown; see ``gapath_rs.costmap``): lethal and inscribed cells are obstacles, so plan with a
    point robot (the grid holds the robot's radius); unknown cells too unless ``unknown_is_free``.
    The map's ``preferred_clearance`` is the inflation band's width (``costmap.band_clearance``)
    unless given (say ``inflation_radius - inscribed_radius`` of the nav2 parameters)."""
    arr = _grid_array(cost, name)
    if (
        arr.dtype.kind == "b"
        or arr.min() < 0
        or arr.max() > 255
        or (arr.dtype.kind == "f" and not np.all(arr == np.round(arr)))
    ):
        raise ValueError(f"{name}: expected integer costs in 0..255 (nav2), got {arr.dtype} values")
    c = arr if arr.dtype == np.uint8 else arr.astype(np.uint8)
    blocked = c >= _costmap.INSCRIBED
    if unknown_is_free:
        blocked &= c != _costmap.UNKNOWN
    if preferred_clearance is not None:
        pc = real(preferred_clearance, f"{name}: preferred_clearance")
        if not (finite(pc) and pc >= 0):
            raise ValueError(f"{name}: preferred_clearance: must be finite and >= 0, got {pc!r}")
        m = _array_map(blocked, resolution, origin, first_row, name)
        m.preferred_clearance = pc
        return m
    # The band's reach is measured (in the core, without the GIL) while the cells are merged.
    with ThreadPoolExecutor(max_workers=1) as pool:
        reach = pool.submit(_costmap.band_reach_cells, c)
        m = _array_map(blocked, resolution, origin, first_row, name)
        m.preferred_clearance = _costmap.clearance_of_reach(reach.result(), m.resolution)
    return m


def from_occupancy_grid(
    values: Any,
    resolution: float,
    origin: Sequence[float] = (0.0, 0.0),
    first_row: str = "bottom",
    occupied_thresh: float = 0.65,
    free_thresh: float = 0.196,
    unknown_is_free: bool = False,
    name: str = "occupancy grid",
) -> OccupancyMap:
    """A map from ``nav_msgs/OccupancyGrid`` values (-1 unknown, 0..100 the probability of being
    occupied, in percent), read as map_server reads an image: occupied above ``occupied_thresh``,
    free below ``free_thresh``, unknown between (an obstacle unless ``unknown_is_free``). Row 0
    is the bottom of the map, as in the message, unless ``first_row="top"``."""
    arr = _grid_array(values, name)
    if arr.min() < -1 or arr.max() > 100:
        raise ValueError(f"{name}: expected values in -1..100, got {arr.min()!r}..{arr.max()!r}")
    if arr.dtype.kind in "bf" and not np.all(arr == np.round(arr)):
        raise ValueError(f"{name}: expected integer values -1..100 (percent), got {arr.dtype}")
    for key, v in (("occupied_thresh", occupied_thresh), ("free_thresh", free_thresh)):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0.0 <= v <= 1.0:
            raise ValueError(f"{name}: {key}: must be in [0, 1], got {_short(v)}")
    # Integer cells against the thresholds in percent: v > x is v > floor(x), v < x is v < ceil(x).
    occupied = arr > math.floor(100.0 * occupied_thresh)
    free = (arr >= 0) & (arr < math.ceil(100.0 * free_thresh))
    blocked = occupied if unknown_is_free else ~free
    return _array_map(blocked, resolution, origin, first_row, name)
