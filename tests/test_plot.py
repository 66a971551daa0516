"""The plotting helpers draw into given axes (notebook use) and run headless."""

import matplotlib

matplotlib.use("Agg")
import gapath_rs  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from gapath_rs.plot import plot_fitness, plot_result  # noqa: E402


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
    assert ax.get_xlabel() == "x (workspace units)" and ax.get_ylabel() == "y (workspace units)"
    assert {ln.get_label() for ln in ax.lines} == {"start", "goal"}
    assert not ax.texts  # obstacle-centre labels are off by default (they overlapped)
    plt.close(ax.figure)
