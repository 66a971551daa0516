"""The plotting helpers draw into given axes (notebook use) and run headless."""

import matplotlib

matplotlib.use("Agg")
import gapath_rs
import matplotlib.pyplot as plt
import numpy as np
import pytest
from gapath_rs.plot import plot_fitness, plot_result
from scenes import EXAMPLES


def test_plot_into_axes(paper_example, tmp_path):
    r = gapath_rs.plan(paper_example, seed=0)
    fig, (a, b) = plt.subplots(1, 2)
    assert plot_result(paper_example, r, ax=a) is a
    assert plot_fitness(r, ax=b) is b
    assert len(a.patches) == len(paper_example.obstacles) + 1  # obstacles and the bounds
    assert len(b.lines) == 2
    assert [round(v, 9) for v in a.lines[0].get_xdata()] == [round(v, 9) for v in r.path[:, 0]]
    fig.savefig(tmp_path / "f.png")
    plt.close(fig)
    ax = plot_result(paper_example, r)  # a new figure when no axes are given
    assert ax.figure is not None
    plt.close(ax.figure)


def test_only_the_infeasible_segments_are_red_and_short_runs_read():
    # The traditional GA with no waypoints keeps the straight line, through the square.
    sc = gapath_rs.Scenario(
        (0, 0, 100, 100), (5, 50), (95, 50), [gapath_rs.Rect((40, 30), (60, 70))]
    )
    r = gapath_rs.plan(sc, method="traditional", seed=0, max_generations=3, n_waypoints=0)
    assert not r.feasible and r.infeasible_segments == 1
    ax = plot_result(sc, r)
    red = [ln for ln in ax.lines if ln.get_color() == "#d62728"]
    assert len(red) == r.infeasible_segments
    plt.close(ax.figure)
    ax = plot_fitness(r)
    ticks = [t for t in ax.get_xticks() if 0 <= t <= r.generations]
    assert all(float(t).is_integer() for t in ticks)
    assert ax.lines[0].get_marker() == "o"  # 4 generations: markers, not an empty panel
    plt.close(ax.figure)


def test_figures_say_what_they_show(paper_example):
    from gapath_rs.plot import plot_scenario

    ax = plot_scenario(paper_example)
    assert ax.get_xlabel() == "x (units)" and ax.get_ylabel() == "y (units)"
    assert {ln.get_label() for ln in ax.lines} == {"start", "goal"}
    assert not ax.texts  # obstacle-centre labels are off by default (they overlapped)
    plt.close(ax.figure)


def check_axes(ax):
    """What every figure promises: labelled axes, a legend naming every drawn series, and no text
    or data outside the axes."""
    from matplotlib.patches import Rectangle

    ax.figure.canvas.draw()
    assert ax.get_xlabel() and ax.get_ylabel(), "axis labels"
    legend = ax.get_legend()
    assert legend is not None, "legend"
    named = {t.get_text() for t in legend.get_texts()}
    for line in ax.lines:
        assert line.get_label() in named or line.get_label() == "_nolegend_", line.get_label()
    for patch in ax.patches:
        label = patch.get_label()
        frame = isinstance(patch, Rectangle) and not patch.get_fill()  # the workspace's bounds
        assert label in named or label == "_nolegend_" or frame, (type(patch).__name__, label)
    box = ax.get_window_extent()
    for text in ax.texts:
        e = text.get_window_extent()
        inside = (
            box.x0 - 1 <= e.x0 and e.x1 <= box.x1 + 1 and box.y0 - 1 <= e.y0 and e.y1 <= box.y1 + 1
        )
        assert inside, text.get_text()
    (x0, x1), (y0, y1) = sorted(ax.get_xlim()), sorted(ax.get_ylim())
    for line in ax.lines:
        xs, ys = line.get_xdata(), line.get_ydata()
        assert all(x0 <= x <= x1 for x in xs) and all(y0 <= y <= y1 for y in ys), line.get_label()
    return named


def test_every_figure_kind_is_labelled_named_and_inside(tmp_path):
    from gapath_rs import maps
    from gapath_rs.experiment import run_one, write_figures
    from gapath_rs.simulation import draw_frame, simulate

    # A path with an infeasible segment, a robot disc and a safety margin.
    sc = gapath_rs.Scenario(
        (0, 0, 100, 100), (5, 50), (95, 50), [gapath_rs.Rect((40, 30), (60, 70))], robot_radius=2
    )
    bad = gapath_rs.plan(sc, "traditional", 0, max_generations=2, n_waypoints=0)
    good = gapath_rs.plan(sc, "ours", 0, safety_margin=1.0)
    for r, expect in (
        (bad, {"infeasible segment", "path", "robot's disc, swept", "start S", "target T"}),
        (good, {"safety margin", "robot's disc", "waypoint", "obstacle"}),
    ):
        ax = plot_result(sc, r)
        assert expect <= check_axes(ax)
        plt.close(ax.figure)
    # Fitness panels: one run, then several on one panel (each run's curves named).
    ax = plot_fitness(good)
    assert check_axes(ax) == {"mean cost", "best cost"}
    for m, c in (("traditional", "grey"), ("ours", "orange")):
        plot_fitness(bad if m == "traditional" else good, ax=ax, color=c, label=m)
    assert {"ours best cost", "traditional mean cost"} <= check_axes(ax)
    plt.close(ax.figure)
    # Maps: a small MovingAI grid (y down, cells) and a ROS-style image map (metres).
    (tmp_path / "m.map").write_text(
        "type octile\nheight 4\nwidth 6\nmap\n......\n..@@..\n..@@..\n......\n"
    )
    grid = maps.load_movingai_map(tmp_path / "m.map")
    msc = grid.scenario((0.5, 0.5), (5.5, 3.5), 0.3)
    ax = gapath_rs.plot.plot_map(grid, gapath_rs.plan(msc, "ours"), robot_radius=0.3)
    assert {"path", "blocked cell", "start S", "target T"} <= check_axes(ax)
    assert ax.get_xlabel() == "x (cells)"
    plt.close(ax.figure)
    # The experiment's figure: one path panel per method that ran (no blank panel), then fitness.
    recs = [run_one(sc, m, 0, gapath_rs.Config()) for m in ("proposed", "ours")]
    for rec in recs:
        rec["n_obstacles"] = 1
    write_figures(recs, [sc], tmp_path)
    assert (tmp_path / "fig_n1.png").stat().st_size > 10_000
    # A Pareto front: the paths on the map and two projections, the knee named in each.
    front = gapath_rs.pareto(sc, seed=0, max_generations=5)
    axes = gapath_rs.plot.plot_front(sc, front)
    assert {"highlighted path", "front path (colour: length)", "start S"} <= check_axes(axes[0])
    for ax in axes[1:]:
        assert check_axes(ax) == {"front path", "highlighted path"}
    plt.close(axes[0].figure)
    # A drivable path: its arcs, the polyline, a turn on the spot (a reversal) named.
    drive = gapath_rs.plan(sc, "ours", 0, min_turn_radius=5.0)
    ax = plot_result(sc, drive)
    assert {"drivable path (arcs of radius >= 5)", "path"} <= check_axes(ax)
    plt.close(ax.figure)
    spot = gapath_rs.smooth(sc, [(5, 50), (20, 80), (5, 50.001), (95, 50.0)], 5.0)
    assert spot.spot_turns
    ax = gapath_rs.plot.plot_smooth(sc, spot)
    assert {"turn on the spot", "polyline followed", "start S", "target T"} <= check_axes(ax)
    plt.close(ax.figure)
    # Animation frames: the time in the title, the outcome only at the end, the plan drawn.
    dyn = gapath_rs.load_scenario(EXAMPLES / "crossing.json")
    sim = simulate(dyn, speed=10, dt=0.5, horizon=30)
    fig, ax = plt.subplots()
    draw_frame(dyn, sim, 1, ax)
    assert {"current plan", "driven so far", "goal"} <= check_axes(ax)
    assert ax.get_title().startswith("t = 0.5 s of") and sim.status not in ax.get_title()
    ax.clear()
    draw_frame(dyn, sim, len(sim.trajectory) - 1, ax)
    assert ax.get_title().endswith(sim.status)
    plt.close(fig)


def test_units_come_from_the_map_and_legends_sit_beside_it():
    from gapath_rs import maps

    depot = maps.load_ros_map(EXAMPLES / "depot.yaml")
    sc = depot.scenario((3.3, 0.7), (29.65, 14.5), robot_radius=0.2)
    ax = plot_result(sc, gapath_rs.plan(sc, "ours", max_generations=3))
    assert ax.get_xlabel() == "x (m)" and "m, mean turning" in ax.get_title()
    fig = ax.figure
    fig.canvas.draw()
    box = ax.get_legend().get_window_extent()
    assert box.x0 >= ax.get_window_extent().x1  # right of the map: it covers none of it
    plt.close(fig)


def test_frames_draw_the_movers_and_where_they_will_be(tmp_path):
    from gapath_rs.simulation import GHOSTS_S, MOVER_COLOUR, animate, draw_frame, simulate
    from matplotlib.colors import to_rgba
    from PIL import Image

    dyn = gapath_rs.load_scenario(EXAMPLES / "crossing.json")
    sim = simulate(dyn, speed=10, dt=0.5, horizon=30)
    fig, ax = plt.subplots()
    draw_frame(dyn, sim, 1, ax)
    orange = [p for p in ax.patches if p.get_edgecolor()[:3] == to_rgba(MOVER_COLOUR)[:3]]
    filled = [p for p in orange if p.get_fill()]
    assert len(filled) == 1 and len(orange) == 1 + len(GHOSTS_S)  # now, and 1, 2, 3 s ahead
    t = sim.trajectory[1, 0]
    (mover,) = [o for o in dyn.obstacles if o.moving]
    assert tuple(filled[0].get_xy()) == pytest.approx(mover.moved(t).min)
    assert {"moving obstacle", "where it will be in 1, 2, 3 s"} <= check_axes(ax)
    plt.close(fig)
    animate(dyn, sim, str(tmp_path / "run.gif"))
    with Image.open(tmp_path / "run.gif") as gif:
        assert gif.n_frames == len(sim.trajectory)
        gif.seek(gif.n_frames // 2)
        rgb = np.asarray(gif.convert("RGB")).reshape(-1, 3).astype(int)
    want = np.array([int(MOVER_COLOUR[i : i + 2], 16) for i in (1, 3, 5)])
    assert (np.abs(rgb - want).sum(axis=1) < 60).any(), "the mover is in the frame"
