"""What the tests share besides fixtures: where the shared scenarios and examples are, the CLI
runner, hypothesis strategies of random scenarios, and shapely views of a scenario (judges
independent of the planner). Imported by name (``from scenes import ...``): ``tests`` is on the
test path (``pythonpath`` in pyproject.toml)."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import gapath_rs
import pytest
from hypothesis import strategies as st

ROOT = Path(__file__).resolve().parents[1]
SHARED = Path(os.environ.get("GAPATH_SHARED", ROOT.parent / "shared"))
SCENARIOS = SHARED / "scenarios" / "public"
EXAMPLES = ROOT / "examples"
#: The installed console script, when there is one (else ``python -m gapath_rs``).
GAPATH = shutil.which("gapath")


def run_cli(*args, cwd=None, **kwargs):
    """Run ``gapath ARGS`` in a subprocess; returns the CompletedProcess (text output captured)."""
    cmd = [GAPATH, *args] if GAPATH else [sys.executable, "-m", "gapath_rs", *args]
    return subprocess.run(cmd, capture_output=True, text=True, cwd=cwd, **kwargs)


def scenario_files(family):
    if not SCENARIOS.is_dir():
        pytest.skip(f"shared scenarios not found at {SCENARIOS}")
    files = sorted(SCENARIOS.glob(f"{family}_*.json"))
    assert files, f"no {family} scenarios in {SCENARIOS}"
    return files


coord = st.floats(min_value=0.0, max_value=100.0, allow_nan=False, allow_infinity=False)
size = st.floats(min_value=1.0, max_value=30.0, allow_nan=False, allow_infinity=False)


@st.composite
def obstacles(draw):
    kind = draw(st.sampled_from(["rect", "circle", "triangle", "lshape", "convex"]))
    x, y = draw(coord), draw(coord)
    w, h = draw(size), draw(size)
    if kind == "rect":
        return gapath_rs.Rect((x, y), (x + w, y + h))
    if kind == "circle":
        return gapath_rs.Circle((x, y), w / 2)
    if kind == "triangle":
        pts = [(x, y), (x + w, y), (x + draw(st.floats(0, 1)) * w, y + h)]
        return gapath_rs.Polygon(pts)
    if kind == "convex":
        # A convex pentagon inscribed in an ellipse.
        import math

        angles = [0.0, 1.1, 2.3, 3.6, 5.0]
        return gapath_rs.Polygon([(x + w * math.cos(a), y + h * math.sin(a)) for a in angles])
    # A non-convex L shape.
    return gapath_rs.Polygon(
        [
            (x, y),
            (x + w, y),
            (x + w, y + h / 2),
            (x + w / 2, y + h / 2),
            (x + w / 2, y + h),
            (x, y + h),
        ]
    )


@st.composite
def scenarios(draw, max_obstacles=6, radius=None):
    obs = draw(st.lists(obstacles(), min_size=1, max_size=max_obstacles))
    r = draw(st.sampled_from([0.0, 0.0, 1.5])) if radius is None else radius
    return gapath_rs.Scenario(
        bounds=(0, 0, 130, 130),
        start=(2.0, 2.0),
        goal=(128.0, 128.0),
        obstacles=obs,
        robot_radius=r,
    )


def free_scenario(sc):
    """Scenarios whose start and goal are free (others are rejected by plan)."""
    env = sc.reference_environment()
    return env.point_free(sc.start) and env.point_free(sc.goal)


def shapely_obstacles(sc):
    from shapely.geometry import Point as SPoint
    from shapely.geometry import Polygon as SPolygon
    from shapely.geometry import box

    out = []
    for o in sc.obstacles:
        if isinstance(o, gapath_rs.Rect):
            out.append(box(o.min[0], o.min[1], o.max[0], o.max[1]))
        elif isinstance(o, gapath_rs.Circle):
            # A fine polygon inside the disc is exact to 1e-6 relative: enough for margins used.
            out.append(SPoint(o.center).buffer(o.radius, quad_segs=256))
        else:
            out.append(SPolygon(o.points))
    return out


def blocked_region(sc):
    """The closed set a point robot may touch but not enter: the union of the obstacles and of a band
    around the outside of the bounds (shapely, independent of the planner)."""
    from shapely.geometry import box
    from shapely.ops import unary_union

    x0, y0, x1, y1 = sc.bounds
    pad = max(x1 - x0, y1 - y0)
    frame = box(x0 - pad, y0 - pad, x1 + pad, y1 + pad).difference(box(x0, y0, x1, y1))
    return unary_union(shapely_obstacles(sc) + [frame])


def union_depth_verdict(region, line, deep=1e-6, shallow=1e-8, gap=1e-6):
    """'blocked' when the line enters the region deeper than ``deep``; 'free' when it stays out of the
    region with its gaps narrower than ``gap`` closed (the planner closes gaps below its tolerance),
    eroded by ``shallow``; None (too close to call) in between."""
    if line.intersects(region.buffer(-deep)):
        return "blocked"
    if not line.intersects(
        region.buffer(gap / 2, join_style="mitre").buffer(-gap / 2 - shallow, join_style="mitre")
    ):
        return "free"
    return None
