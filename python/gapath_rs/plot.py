"""Figures in the style of the paper's Fig. 5-7 (needs the ``plot`` extra: matplotlib).

``plot_result`` draws the scenario, the path with its numbered waypoints, start S and target T;
``plot_fitness`` the mean (green) and best (red) cost per generation. Both draw into ``ax`` (a new
figure when None) and return the axes, so they work in a notebook. Without a display, matplotlib's
Agg backend is selected.
"""

from __future__ import annotations

import os
import sys
from typing import Any, List, Optional, Tuple

from .result import PlanResult
from .scenario import Circle, Polygon, Rect, Scenario


def _pyplot() -> Any:
    try:
        import matplotlib
    except ImportError:  # pragma: no cover - depends on the installation
        raise ImportError(
            "gapath_rs.plot needs matplotlib: pip install 'gapath_rs[plot]'"
        ) from None
    headless = (
        sys.platform.startswith("linux")
        and not os.environ.get("DISPLAY")
        and not os.environ.get("WAYLAND_DISPLAY")
    )
    if headless and "matplotlib.pyplot" not in sys.modules:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_scenario(
    scenario: Scenario, ax: Optional[Any] = None, label_centres: bool = False, ends: bool = True
) -> Any:
    """Draw the bounds and obstacles (blue; with ``label_centres``, their centres as in the paper's
    figures), the start (square) and goal (star) when ``ends``, axes in workspace units."""
    plt = _pyplot()
    from matplotlib import patches

    if ax is None:
        _, ax = plt.subplots(figsize=(6, 6))
    x0, y0, x1, y1 = scenario.bounds
    ax.add_patch(
        patches.Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, edgecolor="black", linewidth=1)
    )
    few = len(scenario.obstacles) <= 12
    for o in scenario.obstacles:
        if isinstance(o, Rect):
            patch = patches.Rectangle(o.min, o.max[0] - o.min[0], o.max[1] - o.min[1])
            c = (0.5 * (o.min[0] + o.max[0]), 0.5 * (o.min[1] + o.max[1]))
        elif isinstance(o, Circle):
            patch = patches.Circle(o.center, o.radius)
            c = o.center
        else:
            assert isinstance(o, Polygon)
            patch = patches.Polygon(o.points, closed=True)
            c = (
                sum(p[0] for p in o.points) / len(o.points),
                sum(p[1] for p in o.points) / len(o.points),
            )
        patch.set_facecolor("#4a74c9")
        patch.set_edgecolor("#24418a")
        patch.set_alpha(0.85)
        ax.add_patch(patch)
        if label_centres and few:
            ax.annotate(
                f"({c[0]:.0f},{c[1]:.0f})", c, ha="center", va="center", fontsize=7, color="white"
            )
    if ends:
        ax.plot(*scenario.start, marker="s", color="black", markersize=7, zorder=5, label="start")
        ax.plot(*scenario.goal, marker="*", color="black", markersize=11, zorder=5, label="goal")
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (workspace units)")
    ax.set_ylabel("y (workspace units)")
    return ax


def plot_result(
    scenario: Scenario, result: PlanResult, ax: Optional[Any] = None, title: Optional[str] = None
) -> Any:
    """Draw the scenario and the result's path: numbered waypoints, start S and target T, and, when
    the robot has a radius or the plan a safety margin, the band the robot's disc plus that margin
    sweeps along the path (shaded)."""
    ax = plot_scenario(scenario, ax, ends=False)
    p = result.path
    draw_band(ax, p, scenario.robot_radius + result.config.safety_margin)
    ax.plot(p[:, 0], p[:, 1], "-", color="#2ca02c", linewidth=1.8, zorder=3)
    for a, b in blocked_segments(scenario, result):  # only the segments that are infeasible, in red
        ax.plot([a[0], b[0]], [a[1], b[1]], "-", color="#d62728", linewidth=2.6, zorder=3.5)
    ax.plot(p[1:-1, 0], p[1:-1, 1], "o", color="#1f4e9c", markersize=4, zorder=4)
    if len(p) <= 40:
        for i, (x, y) in enumerate(p[1:-1], start=1):
            ax.annotate(
                str(i), (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7, zorder=5
            )
    ax.plot(*p[0], marker="s", color="black", markersize=7, zorder=5)
    ax.plot(*p[-1], marker="*", color="black", markersize=11, zorder=5)
    ax.annotate("S", p[0], textcoords="offset points", xytext=(-10, -12), fontsize=9, weight="bold")
    ax.annotate("T", p[-1], textcoords="offset points", xytext=(6, 6), fontsize=9, weight="bold")
    if title is None:
        status = "feasible" if result.feasible else "INFEASIBLE"
        title = f"{result.method}: length {result.length:.1f}, smoothness {result.smoothness:.3f} rad, {status}"
    ax.set_title(title, fontsize=9)
    return ax


def blocked_segments(scenario: Scenario, result: PlanResult) -> List[Tuple[Any, Any]]:
    """The result's segments the robot cannot traverse (the same exact test as the planner's)."""
    from .backends import CORE

    if result.feasible:
        return []
    env = CORE.environment(scenario, result.config)
    p = [tuple(map(float, q)) for q in result.path]
    return [(a, b) for a, b in zip(p, p[1:]) if not env.segment_free(a, b)]


def draw_band(ax: Any, path: Any, half_width: float, color: str = "#b9dfb9") -> None:
    """Shade the band of ``half_width`` (workspace units) around ``path``: a rectangle per segment and
    a disc per waypoint, one opaque light colour (overlaps do not darken), below the path."""
    if half_width <= 0.0:
        return
    from matplotlib import patches

    for (x0, y0), (x1, y1) in zip(path[:-1], path[1:]):
        dx, dy = x1 - x0, y1 - y0
        n = (dx * dx + dy * dy) ** 0.5
        if n > 0.0:
            ox, oy = -dy / n * half_width, dx / n * half_width
            quad = [(x0 + ox, y0 + oy), (x1 + ox, y1 + oy), (x1 - ox, y1 - oy), (x0 - ox, y0 - oy)]
            ax.add_patch(patches.Polygon(quad, closed=True, color=color, lw=0, zorder=2))
    for x, y in path:
        ax.add_patch(patches.Circle((x, y), half_width, color=color, lw=0, zorder=2))


def plot_map(
    grid: Any,
    result: Optional[PlanResult] = None,
    ax: Optional[Any] = None,
    title: Optional[str] = None,
    robot_radius: float = 0.0,
) -> Any:
    """Draw an occupancy map (``gapath_rs.maps.OccupancyMap``) as its image, blocked cells dark, and
    optionally a result's path on it, with the band the robot's disc (``robot_radius``, map units)
    plus the plan's safety margin sweeps shaded."""
    plt = _pyplot()
    if ax is None:
        _, ax = plt.subplots(
            figsize=(8, 8 * grid.occupied.shape[0] / max(grid.occupied.shape[1], 1) + 0.5)
        )
    x0, y0, x1, y1 = grid.bounds
    # Row 0 is drawn at y0 for MovingAI (y down), at y1 for ROS (first row on top).
    origin = "upper" if not grid.y_down else "lower"
    extent = (x0, x1, y0, y1)
    ax.imshow(
        grid.occupied,
        cmap="Greys",
        vmin=0,
        vmax=1.4,
        origin=origin,
        extent=extent,
        interpolation="nearest",
    )
    if grid.y_down:
        ax.invert_yaxis()
    unit = "cells" if grid.y_down else "m"  # MovingAI grids are in cells, ROS maps in metres
    ax.set_xlabel(f"x ({unit})")
    ax.set_ylabel(f"y ({unit})")
    if result is not None:
        p = result.path
        draw_band(ax, p, robot_radius + result.config.safety_margin)
        ax.plot(
            p[:, 0],
            p[:, 1],
            "-",
            color="#d62728" if not result.feasible else "#1f77b4",
            linewidth=1.8,
        )
        ax.plot(*p[0], marker="s", color="#2ca02c", markersize=7)
        ax.plot(*p[-1], marker="*", color="#d62728", markersize=11)
        ax.set_title(
            title
            or f"{result.method}: length {result.length:.2f}, clearance {result.clearance:.3f}",
            fontsize=9,
        )
    ax.set_aspect("equal")
    return ax


def plot_fitness(result: PlanResult, ax: Optional[Any] = None, title: Optional[str] = None) -> Any:
    """Mean (green) and best (red) cost per generation, as in the paper's Fig. 5-7 (c)."""
    plt = _pyplot()
    if ax is None:
        _, ax = plt.subplots(figsize=(6, 4))
    g = range(len(result.best_history))
    marker = "o" if len(g) <= 30 else None  # a run of a few generations still shows its points
    ax.plot(g, result.mean_history, color="#2ca02c", label="mean cost", marker=marker, ms=3)
    ax.plot(g, result.best_history, color="#d62728", label="best cost", marker=marker, ms=3)
    from matplotlib.ticker import MaxNLocator

    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("generation")
    ax.set_ylabel("cost (Eq. 1, lower is better)")
    if len(result.best_history) and max(result.mean_history) > 5 * max(
        min(result.best_history), 1e-12
    ):
        ax.set_yscale("log")
    ax.legend(fontsize=8)
    ax.set_title(
        title or f"{result.method}: {result.generations} generations ({result.status})", fontsize=9
    )
    return ax


def save_figure(fig: Any, path: str) -> None:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    _pyplot().close(fig)
