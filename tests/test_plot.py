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
