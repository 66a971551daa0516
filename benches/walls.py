"""No path through a wall, at scale: random queries on the shared grid maps and on random scenes of
touching obstacles, every returned path judged by shapely against the union of the obstacles (eroded
by 1e-6) plus the frame, and against the grid's diagonal pinches.

    python benches/walls.py [--queries 2000] [--plans 200] [--scenes 300] [--json out.json]

"aligned" queries put start and goal on one grid line (row or column), along the walls.
Prints, per map or scene family and per method, how many queries were tried, how many returned a
feasible path, and how many of those cross a wall (the goal: 0).
"""

import argparse
import json
import sys
import time
from pathlib import Path

import gapath_rs
import numpy as np
from gapath_rs import maps

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from helpers import (  # noqa: E402
    WallJudge,
    aligned_grid_pairs,
    grid_pinches,
    grid_region,
    random_grid_points,
)

SHARED = ROOT.parent / "shared" / "maps"
METHODS = ("traditional", "proposed", "ours")


def tally(counts, judge, sc, methods):
    """Plans sc with the roadmap and each of methods; counts tried / feasible / through walls."""
    runs = [("roadmap", gapath_rs.roadmap_path(sc))]
    for m in methods:
        r = gapath_rs.plan(sc, method=m)
        runs.append((m, r.path if r.feasible else None))
    for m, path in runs:
        counts[m][0] += 1
        if path is not None:
            counts[m][1] += 1
            counts[m][2] += 0 if judge.path_ok(path) else 1


def grid_rows(name, grid, n_queries, n_plans, rng, radius=0.0, points=None):
    judge = WallJudge(
        grid_region(grid.occupied, grid.bounds, grid.resolution, grid.y_down),
        grid_pinches(grid.occupied, grid.bounds, grid.resolution, grid.y_down),
    )
    pts = points if points is not None else random_grid_points(grid.occupied, 2 * n_queries, rng)
    counts = {m: [0, 0, 0] for m in ("roadmap",) + METHODS}
    t0 = time.perf_counter()
    for k in range(n_queries):
        sc = grid.scenario(pts[2 * k], pts[2 * k + 1], robot_radius=radius)
        tally(counts, judge, sc, METHODS if k < n_plans else ())
        if k % 200 == 199:
            print(
                f"  {name}: {k + 1}/{n_queries} queries, {time.perf_counter() - t0:.0f} s",
                file=sys.stderr,
            )
    return [
        {"set": name, "method": m, "tried": c[0], "feasible": c[1], "through_walls": c[2]}
        for m, c in counts.items()
    ]


def touching_scene(rng):
    """As tests/test_union.py: lattice pieces that share edges, T-junctions, flush with the bounds."""
    obs = []
    cells = {
        (int(rng.integers(10)), int(rng.integers(10))) for _ in range(int(rng.integers(4, 30)))
    }
    for i, j in sorted(cells):
        x, y = 10.0 * i, 10.0 * j
        kind = int(rng.integers(4))
        if kind == 0:
            obs.append(gapath_rs.Rect((x, y), (x + 10, y + 10)))
        elif kind == 1:
            obs.append(gapath_rs.Rect((x, y), (min(x + 20, 100.0), y + 10)))
        elif kind == 2:
            obs += [
                gapath_rs.Rect((x, y), (x + 10, y + 5)),
                gapath_rs.Rect((x, y + 5), (x + 10, y + 10)),
            ]
        else:
            obs += [
                gapath_rs.Polygon([(x, y), (x + 10, y), (x, y + 10)]),
                gapath_rs.Polygon([(x + 10, y), (x + 10, y + 10), (x, y + 10)]),
            ]
    return obs


def scene_rows(n_scenes, rng):
    from scenes import blocked_region

    counts = {m: [0, 0, 0] for m in ("roadmap",) + METHODS}
    for _ in range(n_scenes):
        obs = touching_scene(rng)
        for _ in range(20):
            s, g = (tuple(float(v) for v in rng.integers(0, 21, 2) * 5.0) for _ in range(2))
            sc = gapath_rs.Scenario(bounds=(0, 0, 100, 100), start=s, goal=g, obstacles=obs)
            try:
                env = sc.core_environment()
                env.check_endpoint(s, "start")
                env.check_endpoint(g, "goal")
            except ValueError:
                continue
            break
        else:
            continue
        judge = WallJudge(blocked_region(sc))
        tally(counts, judge, sc, METHODS)
    return [
        {
            "set": "touching scenes",
            "method": m,
            "tried": c[0],
            "feasible": c[1],
            "through_walls": c[2],
        }
        for m, c in counts.items()
    ]


def main(argv=None):
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument(
        "--queries", type=int, default=2000, help="roadmap queries per map (default 2000)"
    )
    ap.add_argument(
        "--plans",
        type=int,
        default=200,
        help="of those, how many also run every GA method (default 200)",
    )
    ap.add_argument(
        "--scenes", type=int, default=300, help="random touching scenes, every method (default 300)"
    )
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", help="write the rows here as JSON")
    ap.add_argument(
        "--only-grids", action="store_true", help="MovingAI maps only (no depot, no scenes)"
    )
    args = ap.parse_args(argv)
    sys.path.insert(0, str(ROOT / "tests"))
    rng = np.random.default_rng(args.seed)
    rows = []
    for name in ("arena.map", "maze512-32-0.map"):
        grid = maps.load_movingai_map(SHARED / "movingai" / name)
        plans = args.plans if name == "arena.map" else args.plans // 10
        rows += grid_rows(name, grid, args.queries, plans, rng)
        pairs = aligned_grid_pairs(grid.occupied, args.queries, rng)
        rows += grid_rows(name + " (aligned)", grid, args.queries, plans, rng, points=pairs)
    if args.only_grids:
        return report(rows, args.json)
    depot = maps.load_ros_map(SHARED / "ros" / "depot.yaml")
    free = ~depot.occupied
    pts = []
    while len(pts) < 2 * args.queries:
        r, c = int(rng.integers(free.shape[0])), int(rng.integers(free.shape[1]))
        if free[max(r - 3, 0) : r + 4, max(c - 3, 0) : c + 4].all():
            x0, _, _, y1 = depot.bounds
            pts.append((x0 + (c + 0.5) * depot.resolution, y1 - (r + 0.5) * depot.resolution))
    rows += grid_rows("depot.yaml", depot, args.queries, args.plans, rng, points=pts)
    rows += scene_rows(args.scenes, rng)
    report(rows, args.json)


def report(rows, json_path):
    print(f"{'set':<28} {'method':<12} {'tried':>6} {'feasible':>9} {'through walls':>14}")
    for r in rows:
        print(
            f"{r['set']:<28} {r['method']:<12} {r['tried']:>6} {r['feasible']:>9} {r['through_walls']:>14}"
        )
    if json_path:
        Path(json_path).write_text(json.dumps(rows, indent=1) + "\n")


if __name__ == "__main__":
    main()
