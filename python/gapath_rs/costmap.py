"""nav2 costmaps: the cost values of ``nav2_costmap_2d``, its inflation rule, the translation of costs
into ``nav_msgs/OccupancyGrid`` values, and what a cost grid means to the planner.

A cost grid holds per cell 0 (free), 1..252 (the inflation's decay), 253 (inscribed: the robot's
centre there would touch an obstacle), 254 (lethal: an obstacle) or 255 (unknown). The planner reads it
as nav2's own planners do: lethal and inscribed cells are obstacles for a point robot (the grid
already holds the robot's radius), and the band of decaying cost around them becomes the soft
``preferred_clearance`` (see ``band_clearance``): nav2 charges a path for entering the band, the
planner charges it for its length-weighted shortfall below the band's width.
"""

from __future__ import annotations

import math
from typing import Optional

import numpy as np

from . import _core

FREE = 0
INSCRIBED = 253
LETHAL = 254
UNKNOWN = 255

#: nav2's cost at distance d beyond the inscribed radius is 252 * exp(-k d), k this by default.
COST_SCALING_FACTOR = 3.0


def cell_distances(mask: np.ndarray, max_cells: float = math.inf) -> np.ndarray:
    """Per cell, the distance (in cells) from its centre to the nearest centre of a True cell of
    ``mask`` (nav2 measures inflation so); inf beyond ``max_cells`` and where none is True. Exact
    (the core's linear-time Euclidean distance transform)."""
    d = _core.cell_distances(np.ascontiguousarray(mask, dtype=bool))
    if math.isfinite(max_cells):
        d[d > max_cells] = np.inf
    return d


def inflate(
    occupied: np.ndarray,
    resolution: float,
    inscribed_radius: float,
    inflation_radius: float,
    cost_scaling_factor: float = COST_SCALING_FACTOR,
    unknown: Optional[np.ndarray] = None,
) -> np.ndarray:
    """The nav2 cost grid (uint8, the shape of ``occupied``) of an occupancy grid by nav2's
    inflation layer: LETHAL on occupied cells, INSCRIBED within ``inscribed_radius`` (m, between
    cell centres), ``int(252 * exp(-k (d - inscribed_radius)))`` out to ``inflation_radius`` (m,
    rounded up to whole cells as nav2 does), 0 beyond; UNKNOWN where ``unknown`` is True and no
    obstacle is near."""
    for name, v in (("inscribed_radius", inscribed_radius), ("inflation_radius", inflation_radius)):
        if (
            isinstance(v, bool)
            or not isinstance(v, (int, float))
            or not (math.isfinite(v) and v >= 0)
        ):
            raise ValueError(f"{name}: must be a number >= 0 (m), got {v!r}")
    if inflation_radius < inscribed_radius:
        raise ValueError(
            f"inflation_radius ({inflation_radius}) must not be below inscribed_radius"
            f" ({inscribed_radius})"
        )
    if not (isinstance(cost_scaling_factor, (int, float)) and cost_scaling_factor > 0):
        raise ValueError(f"cost_scaling_factor: must be > 0 (1/m), got {cost_scaling_factor!r}")
    occ = np.asarray(occupied, dtype=bool)
    # nav2 inflates out to ceil(inflation_radius / resolution) cells (Costmap2D::cellDistance).
    d = cell_distances(occ, math.ceil(inflation_radius / resolution)) * resolution
    decay = (INSCRIBED - 1) * np.exp(-cost_scaling_factor * (d - inscribed_radius))
    cost = np.where(np.isfinite(d), decay, 0.0).astype(np.uint8)
    if unknown is not None:
        cost[np.asarray(unknown, dtype=bool) & (cost == FREE)] = UNKNOWN
    cost[d <= inscribed_radius] = INSCRIBED
    cost[occ] = LETHAL
    return cost


def band_clearance(cost: np.ndarray, resolution: float) -> float:
    """The width (m or map units) of the band of decaying cost (1..252) around the obstacles
    (inscribed and lethal cells) of a cost grid: the largest distance from the centre of a band cell
    of the band's lowest cost (its outer rim: nav2's cost falls with the distance) to the nearest
    obstacle cell's centre, less half a cell (a point at a cell centre that far from an obstacle's
    centre is that much less from its side). 0 without a band."""
    return clearance_of_reach(band_reach_cells(cost), resolution)


def band_reach_cells(cost: np.ndarray) -> float:
    """The band's reach in cells (the core's ``band_reach``; GIL released): see ``band_clearance``."""
    return _core.band_reach(np.ascontiguousarray(cost, dtype=np.uint8))


def clearance_of_reach(reach: float, resolution: float) -> float:
    """The clearance of a band reaching ``reach`` cells: half a cell less, in world units."""
    return 0.0 if not math.isfinite(reach) else max(0.0, (reach - 0.5) * resolution)


#: nav2's costmap publisher's table: cost -> OccupancyGrid value.
_TO_GRID = np.array(
    [0] + [1 + (97 * (c - 1)) // 251 for c in range(1, 253)] + [99, 100, -1], dtype=np.int8
)
#: Its inverse on the values a costmap publishes, indexed by the value's byte (-1 is 255): the
#: smallest cost that publishes as each value.
_FROM_GRID = np.full(256, UNKNOWN, dtype=np.uint8)
_FROM_GRID[0] = FREE
_FROM_GRID[1:99] = [min(252, 1 + (251 * (v - 1) + 96) // 97) for v in range(1, 99)]
_FROM_GRID[99], _FROM_GRID[100] = INSCRIBED, LETHAL


def to_grid_values(cost: np.ndarray) -> np.ndarray:
    """Cost grid -> ``nav_msgs/OccupancyGrid`` values (int8) by nav2's costmap publisher: 0 -> 0,
    253 -> 99, 254 -> 100, 255 -> -1, c in 1..252 -> 1 + 97 (c - 1) // 251."""
    return _TO_GRID[np.asarray(cost, dtype=np.uint8)]


def from_grid_values(values: np.ndarray) -> np.ndarray:
    """``nav_msgs/OccupancyGrid`` values of a published costmap -> a cost grid (uint8): 100 lethal,
    99 inscribed, -1 unknown, 0 free, 1..98 the band (the smallest cost that publishes as each)."""
    v = np.asarray(values)
    if v.size and (v.min() < -1 or v.max() > 100):
        raise ValueError(
            f"costmap values must be in -1..100 (OccupancyGrid), got {int(v.min())}..{int(v.max())}"
        )
    return _FROM_GRID[v.astype(np.int8, copy=False).view(np.uint8)]
