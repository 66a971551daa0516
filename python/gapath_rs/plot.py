"""Figures in the style of the paper's Fig. 5-7 (needs the ``plot`` extra: matplotlib).

``plot_result`` draws the scenario, the path with its numbered waypoints, start S and target T;
``plot_fitness`` the mean (green) and best (red) cost per generation. Both draw into ``ax`` (a new
figure when None) and return the axes, so they work in a notebook. Without a display, matplotlib's
Agg backend is selected.
"""

from __future__ import annotations

import os
import sys
from typing import Any, List, Optional, Sequence, Tuple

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


def obstacle_patch(o: Any) -> Tuple[Any, Tuple[float, float]]:
    """A matplotlib patch of obstacle ``o`` where it is (no colours set), and its centre."""
    from matplotlib import patches

    if isinstance(o, Rect):
        c = (0.5 * (o.min[0] + o.max[0]), 0.5 * (o.min[1] + o.max[1]))
        return patches.Rectangle(o.min, o.max[0] - o.min[0], o.max[1] - o.min[1]), c
    if isinstance(o, Circle):
        return patches.Circle(o.center, o.radius), o.center
    assert isinstance(o, Polygon)
    n = len(o.points)
    c = (sum(p[0] for p in o.points) / n, sum(p[1] for p in o.points) / n)
    return patches.Polygon(o.points, closed=True), c


def plot_scenario(
    scenario: Scenario, ax: Optional[Any] = None, label_centres: bool = False, ends: bool = True
) -> Any:
    """Draw the bounds and obstacles (blue; with ``label_centres``, their centres as in the paper's
    figures), the start (square) and goal (star) when ``ends``, axes in the scenario's unit."""
    plt = _pyplot()
    from matplotlib import patches

    if ax is None:
        _, ax = plt.subplots(figsize=(6, 6))
    x0, y0, x1, y1 = scenario.bounds
    ax.add_patch(
        patches.Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, edgecolor="black", linewidth=1)
    )
    few = len(scenario.obstacles) <= 12
    for k, o in enumerate(scenario.obstacles):
        patch, c = obstacle_patch(o)
        patch.set_facecolor("#4a74c9")
        patch.set_edgecolor("#24418a")
        patch.set_alpha(0.85)
        patch.set_label("obstacle" if k == 0 else "_nolegend_")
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
    unit = scenario.unit
    ax.set_xlabel(f"x ({unit})")
    ax.set_ylabel(f"y ({unit})")
    return ax


def outside_legend(ax: Any, handles: Any = None, labels: Any = None) -> None:
    """The legend beside the axes, right of the map, so that it covers none of it."""
    if handles is None:
        handles, labels = ax.get_legend_handles_labels()
    ax.legend(
        handles,
        labels,
        fontsize=7,
        loc="upper left",
        bbox_to_anchor=(1.02, 1.0),
        borderaxespad=0.0,
        frameon=False,
    )


def plot_result(
    scenario: Scenario,
    result: PlanResult,
    ax: Optional[Any] = None,
    title: Optional[str] = None,
    legend: bool = True,
) -> Any:
    """Draw the scenario and the result's path: numbered waypoints, start S and target T, the
    infeasible segments in red, and, when the robot has a radius (or the plan a safety margin), the
    band its disc sweeps along the path (darker) and the margin around it (lighter), with the disc
    itself at the start and the goal. A legend names every drawn series (``legend=False``: none)."""
    ax = plot_scenario(scenario, ax, ends=False)
    p = result.path
    r, m = scenario.robot_radius, result.config.safety_margin
    draw_band(ax, p, r + m, color="#e3f1e3", label="safety margin" if m > 0 else None)
    draw_band(ax, p, r, label="robot's disc, swept")
    draw_footprint(ax, p, r)
    drive = getattr(result, "smooth", None)
    style = dict(lw=1.0, ls=":") if drive is not None else dict(lw=1.8, ls="-")
    ax.plot(p[:, 0], p[:, 1], color="#2ca02c", zorder=3, label="path", **style)
    if drive is not None:
        draw_smooth(ax, drive)
        if result.config.footprint is not None:
            draw_footprints(ax, drive, result.config.footprint)
    for k, (a, b) in enumerate(blocked_segments(scenario, result)):  # only those, in red
        label = "infeasible segment" if k == 0 else "_nolegend_"
        ax.plot([a[0], b[0]], [a[1], b[1]], "-", color="#d62728", lw=2.6, zorder=3.5, label=label)
    if len(p) > 2:
        ax.plot(p[1:-1, 0], p[1:-1, 1], "o", color="#1f4e9c", ms=4, zorder=4, label="waypoint")
    if len(p) <= 40:
        x0, y0, x1, y1 = scenario.bounds
        near = 0.02 * max(x1 - x0, y1 - y0)  # closer waypoints would print over each other
        shown: List[Any] = []
        for i, (x, y) in enumerate(p[1:-1], start=1):
            if any(abs(x - a) < near and abs(y - b) < near for a, b in shown):
                continue
            shown.append((x, y))
            ax.annotate(
                str(i),
                (x, y),
                textcoords="offset points",
                xytext=(4, 4),
                fontsize=7,
                zorder=5,
                annotation_clip=True,
            )
    ax.plot(*p[0], marker="s", color="black", markersize=7, zorder=5, ls="", label="start S")
    ax.plot(*p[-1], marker="*", color="black", markersize=11, zorder=5, ls="", label="target T")
    _end_labels(ax, p[0], p[-1])
    if title is None:
        status = "feasible" if result.feasible else "INFEASIBLE"
        unit = scenario.unit
        title = (
            f"{result.method}: length {result.length:.1f} {unit}, mean turning"
            f" {result.smoothness:.3f} rad, {status}"
        )
        if drive is not None:
            ok = "drivable" if drive.drivable else "NOT drivable"
            title += f"\nsmoothed: length {drive.length:.1f}, {ok}"
    ax.set_title(title, fontsize=9)
    if legend:
        outside_legend(ax)
    return ax


def draw_smooth(ax: Any, smooth: Any) -> None:
    """A ``SmoothPath``: its lines and arcs (one colour, arcs drawn as arcs), the corners kept sharp
    (turns on the spot) marked."""
    gears = tuple(getattr(smooth, "gears", ())) or (1,) * len(smooth.pieces)
    if all(g > 0 for g in gears):
        rows = smooth.sample(max(smooth.length / 2000.0, 1e-9))
        ax.plot(
            rows[:, 0],
            rows[:, 1],
            "-",
            color="#9467bd",
            lw=2.0,
            zorder=3.6,
            label=f"drivable path (arcs of radius >= {smooth.min_turn_radius:g})",
        )
    else:
        from . import poses

        # Piece by piece: backward pieces dashed, in another colour.
        table = poses.piece_table(smooth.pieces, gears)
        step = max(smooth.length / 2000.0, 1e-9)
        drawn = set()
        for k, g in enumerate(gears):
            xy = poses.of_pieces(table[k : k + 1], step)[:, 1:3]
            label = (
                f"drivable path, forward (arcs of radius >= {smooth.min_turn_radius:g})"
                if g > 0
                else "driven backward"
            )
            ax.plot(
                xy[:, 0],
                xy[:, 1],
                "-" if g > 0 else "--",
                color="#9467bd" if g > 0 else "#ff7f0e",
                lw=2.0,
                zorder=3.6,
                label=label if g not in drawn else "_nolegend_",
            )
            drawn.add(g)
    if smooth.spot_turns:
        q = smooth.path[list(smooth.spot_turns)]
        ax.plot(
            q[:, 0], q[:, 1], "X", color="#d62728", ms=9, zorder=5, ls="", label="turn on the spot"
        )


def plot_smooth(
    scenario: Scenario,
    smooth: Any,
    ax: Optional[Any] = None,
    legend: bool = True,
    footprint: Any = None,
) -> Any:
    """Draw the scenario and a ``SmoothPath``: its lines and arcs, the polyline it follows (dotted),
    the turns on the spot, start S and target T, and with a ``Footprint`` its outline at poses
    along the way. Returns the axes."""
    ax = plot_scenario(scenario, ax, ends=False)
    p = smooth.path
    ax.plot(p[:, 0], p[:, 1], ":", color="#2ca02c", lw=1.0, zorder=3, label="polyline followed")
    draw_smooth(ax, smooth)
    if footprint is not None:
        draw_footprints(ax, smooth, footprint)
    rows = smooth.sample(max(smooth.length, 1e-9))
    ax.plot(*rows[0, :2], marker="s", color="black", markersize=7, zorder=5, ls="", label="start S")
    ax.plot(
        *rows[-1, :2], marker="*", color="black", markersize=11, zorder=5, ls="", label="target T"
    )
    _end_labels(ax, rows[0, :2], rows[-1, :2])
    ok = "drivable" if smooth.drivable else "NOT drivable"
    ax.set_title(
        f"length {smooth.length:.1f}, arcs of radius >= {smooth.min_turn_radius:g}, {ok}",
        fontsize=9,
    )
    if legend:
        outside_legend(ax)
    return ax


def _end_labels(ax: Any, start: Any, goal: Any) -> None:
    """'S' and 'T' beside the start and goal, on the side that stays inside the axes."""
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    for text, (x, y) in (("S", start), ("T", goal)):
        dx = 6 if x < 0.5 * (x0 + x1) else -14
        dy = 6 if (y - y0) / (y1 - y0 or 1.0) < 0.5 else -14
        ax.annotate(
            text,
            (x, y),
            textcoords="offset points",
            xytext=(dx, dy),
            fontsize=9,
            weight="bold",
            zorder=6,
            annotation_clip=True,
        )


def draw_footprints(ax: Any, smooth: Any, footprint: Any, count: int = 24) -> None:
    """The footprint's outline at about ``count`` poses along a SmoothPath, ends included."""
    from matplotlib import patches

    rows = smooth.sample(max(smooth.length / count, 1e-9))
    for k, (x, y, h) in enumerate(rows):
        ax.add_patch(
            patches.Polygon(
                footprint.at(x, y, h),
                closed=True,
                fill=False,
                edgecolor="#555555",
                lw=0.6,
                zorder=4.4,
                label="footprint" if k == 0 else "_nolegend_",
            )
        )


def draw_footprint(ax: Any, path: Any, radius: float) -> None:
    """The robot's disc (outline) at the start and the goal: its footprint, to scale."""
    if radius <= 0.0:
        return
    from matplotlib import patches

    for k, (x, y) in enumerate((path[0], path[-1])):
        ax.add_patch(
            patches.Circle(
                (x, y),
                radius,
                fill=False,
                edgecolor="black",
                lw=1.0,
                zorder=4.5,
                label="robot's disc" if k == 0 else "_nolegend_",
            )
        )


def blocked_segments(scenario: Scenario, result: PlanResult) -> List[Tuple[Any, Any]]:
    """The result's segments the robot cannot traverse (the same exact test as the planner's)."""
    from .backends import CORE

    if result.feasible:
        return []
    env = CORE.environment(scenario, result.config)
    p = [tuple(map(float, q)) for q in result.path]
    return [(a, b) for a, b in zip(p, p[1:]) if not env.segment_free(a, b)]


def draw_band(
    ax: Any, path: Any, half_width: float, color: str = "#b9dfb9", label: Optional[str] = None
) -> None:
    """Shade the band of ``half_width`` (workspace units) around ``path``: a rectangle per segment and
    a disc per waypoint, one opaque light colour (overlaps do not darken), below the path; ``label``
    names it once in the legend."""
    if half_width <= 0.0:
        return
    from matplotlib import patches

    if label:
        # A legend entry only: a rectangle of no size draws nothing.
        ax.add_patch(patches.Rectangle(tuple(path[0]), 0, 0, color=color, lw=0, label=label))
    for (x0, y0), (x1, y1) in zip(path[:-1], path[1:]):
        dx, dy = x1 - x0, y1 - y0
        n = (dx * dx + dy * dy) ** 0.5
        if n > 0.0:
            ox, oy = -dy / n * half_width, dx / n * half_width
            quad = [(x0 + ox, y0 + oy), (x1 + ox, y1 + oy), (x1 - ox, y1 - oy), (x0 - ox, y0 - oy)]
            ax.add_patch(
                patches.Polygon(quad, closed=True, color=color, lw=0, zorder=2, label="_nolegend_")
            )
    for x, y in path:
        ax.add_patch(
            patches.Circle((x, y), half_width, color=color, lw=0, zorder=2, label="_nolegend_")
        )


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
    unit = grid.unit
    ax.set_xlabel(f"x ({unit})")
    ax.set_ylabel(f"y ({unit})")
    if result is not None:
        p = result.path
        m = result.config.safety_margin
        draw_band(ax, p, robot_radius + m, color="#e3f1e3", label="safety margin" if m else None)
        draw_band(ax, p, robot_radius, label="robot's disc, swept")
        draw_footprint(ax, p, robot_radius)
        ax.plot(
            p[:, 0],
            p[:, 1],
            "-",
            color="#d62728" if not result.feasible else "#1f77b4",
            linewidth=1.8,
            label="path" if result.feasible else "path (INFEASIBLE)",
        )
        ax.plot(*p[0], marker="s", color="#2ca02c", markersize=7, ls="", label="start S")
        ax.plot(*p[-1], marker="*", color="#d62728", markersize=11, ls="", label="target T")
        _end_labels(ax, p[0], p[-1])
        ax.set_title(
            title
            or f"{result.method}: length {result.length:.2f} {unit},"
            f" clearance {result.clearance:.3g} {unit}",
            fontsize=9,
        )
    from matplotlib.patches import Patch

    handles, labels = ax.get_legend_handles_labels()
    outside_legend(
        ax, handles + [Patch(color="#5a5a5a", label="blocked cell")], labels + ["blocked cell"]
    )
    ax.set_aspect("equal")
    return ax


def plot_fitness(
    result: PlanResult,
    ax: Optional[Any] = None,
    title: Optional[str] = None,
    color: Optional[str] = None,
    label: str = "",
) -> Any:
    """Mean (green) and best (red) cost per generation, as in the paper's Fig. 5-7 (c). With
    ``color``, both in that colour (best solid, mean dashed) and their labels prefixed by ``label``:
    several runs on one panel."""
    plt = _pyplot()
    if ax is None:
        _, ax = plt.subplots(figsize=(6, 4))
    g = range(len(result.best_history))
    marker = "o" if len(g) <= 30 else None  # a run of a few generations still shows its points
    prefix = f"{label} " if label else ""
    mean_style = dict(color=color or "#2ca02c", ls="--" if color else "-")
    best_style = dict(color=color or "#d62728", ls="-")
    ax.plot(g, result.mean_history, label=f"{prefix}mean cost", marker=marker, ms=3, **mean_style)
    ax.plot(g, result.best_history, label=f"{prefix}best cost", marker=marker, ms=4, **best_style)
    from matplotlib.ticker import MaxNLocator

    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    last = max(len(line.get_xdata()) for line in ax.lines) - 1
    ax.set_xlim(-0.5, max(last, 1) + 0.5)  # a 0- or 1-generation run: a readable axis, not ±0.05
    ax.set_xlabel("generation")
    ax.set_ylabel("cost (Eq. 1, lower is better)")
    costs = [c for line in ax.lines for c in line.get_ydata()]
    if costs and max(costs) > 5 * max(min(costs), 1e-12):
        ax.set_yscale("log")
    ax.legend(fontsize=8)
    ax.set_title(
        title or f"{result.method}: {result.generations} generations ({result.status})", fontsize=9
    )
    return ax


def plot_front(
    scenario: Scenario,
    front: Any,
    axes: Optional[Sequence[Any]] = None,
    highlight: Optional[Any] = None,
) -> Any:
    """A Pareto front (a ``ParetoResult`` of ``gapath_rs.pareto``) in three panels: its paths on the
    map, length ratio against clearance, and length ratio against total turning. Each path has one
    colour in every panel, from its length ratio (a colour bar gives the scale); ``highlight`` (a
    ``ParetoPath``; default the knee, ``front.pick()``) is drawn bold and ringed. ``axes``: three
    axes to draw into (a new figure when None). Returns the three axes."""
    plt = _pyplot()
    if axes is None:
        fig, axes = plt.subplots(1, 3, figsize=(15, 4.8))
    ax_map, ax_c, ax_t = axes
    plot_scenario(scenario, ax_map, ends=False)
    members = list(front)
    unit = scenario.unit
    if not members:
        ax_map.set_title(f"no feasible path ({front.status})", fontsize=9)
        for ax, y in ((ax_c, "clearance"), (ax_t, "total turning, deg")):
            ax.set_xlabel("length ÷ shortest")
            ax.set_ylabel(y)
        return axes
    if highlight is None:
        highlight = front.pick()
    import matplotlib as mpl

    ratios = [m.length_ratio for m in members]
    lo, hi = min(ratios), max(ratios)
    norm = mpl.colors.Normalize(vmin=lo, vmax=hi if hi > lo else lo + 1e-9)
    cmap = mpl.colormaps["viridis"]
    for m in members:
        c = cmap(norm(m.length_ratio))
        ax_map.plot(
            m.path[:, 0],
            m.path[:, 1],
            "-",
            color=c,
            lw=1.0,
            alpha=0.8,
            zorder=3,
            label="_nolegend_",
        )
    k = highlight.path
    ax_map.plot(k[:, 0], k[:, 1], "-", color="#d62728", lw=2.4, zorder=4, label="highlighted path")
    ax_map.plot([], [], "-", color=cmap(0.5), lw=1.0, label="front path (colour: length)")
    ax_map.plot(*k[0], marker="s", color="black", markersize=7, zorder=5, ls="", label="start S")
    ax_map.plot(*k[-1], marker="*", color="black", markersize=11, zorder=5, ls="", label="target T")
    _end_labels(ax_map, k[0], k[-1])
    ax_map.legend(fontsize=7, loc="upper left", bbox_to_anchor=(0.0, -0.12), ncol=2, frameon=False)
    ax_map.set_title(
        f"{len(members)} paths on the front; highlighted: length ×{highlight.length_ratio:.4f},"
        f" clearance {highlight.clearance:.3g} {unit}",
        fontsize=9,
    )
    deg = 57.29577951308232
    panels = (
        (
            ax_c,
            [m.clearance for m in members],
            highlight.clearance,
            f"clearance (robot's disc), {unit}",
        ),
        (
            ax_t,
            [m.total_turning * deg for m in members],
            highlight.total_turning * deg,
            "total turning, deg",
        ),
    )
    for ax, ys, y_hi, ylabel in panels:
        sc_ = ax.scatter(
            ratios, ys, c=ratios, cmap=cmap, norm=norm, s=18, zorder=3, label="front path"
        )
        ax.scatter(
            [highlight.length_ratio],
            [y_hi],
            s=110,
            facecolors="none",
            edgecolors="#d62728",
            linewidths=2,
            zorder=4,
            label="highlighted path",
        )
        ax.set_xlabel("length ÷ shortest")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    ax_c.set_title(
        f"length vs clearance (cap {front.clearance_cap:.3g}: more counts as the cap)", fontsize=9
    )
    ax_t.set_title(f"length vs turning; hypervolume {front.hypervolume:.4f}", fontsize=9)
    ax_t.figure.colorbar(sc_, ax=ax_t, label="length ÷ shortest")
    return axes


def save_figure(fig: Any, path: str) -> None:
    """Write ``fig`` to ``path`` (its format from the suffix; missing folders are made) and close it."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    _pyplot().close(fig)
