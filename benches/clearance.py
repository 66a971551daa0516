"""Safety margin and preferred clearance on the ROS depot map (issue: honest objectives).

    python benches/clearance.py [--margin 0.1] [--preferred 0.5] [--json out.json]

The start/goal pairs of benches/maps.py with a 0.2 m robot: for margin 0, the margin, and the
preferred clearance, each pair's feasibility, length, the planner's clearance and an independent one
(shapely: the path's distance to the union of the map's blocked cells, minus the robot radius).
"""

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import gapath_rs
from gapath_rs import maps

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from helpers import grid_region
from maps import DEPOT_PAIRS, SHARED

ROBOT = 0.2


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--margin", type=float, default=0.1, help="safety margin, m (default 0.1)")
    ap.add_argument("--preferred", type=float, default=0.5, help="preferred clearance, m (0.5)")
    ap.add_argument("--methods", default="proposed,ours")
    ap.add_argument("--json", help="write the figures here")
    args = ap.parse_args(argv)
    from shapely.geometry import LineString

    depot = maps.load_ros_map(SHARED / "ros" / "depot.yaml")
    walls = grid_region(depot.occupied, depot.bounds, depot.resolution, depot.y_down)
    settings = {
        "none": {},
        f"margin {args.margin:g}": {"safety_margin": args.margin},
        f"preferred {args.preferred:g}": {"preferred_clearance": args.preferred},
    }
    rows = []
    for method in args.methods.split(","):
        for label, opts in settings.items():
            for name, (s, g) in DEPOT_PAIRS.items():
                sc = depot.scenario(s, g, robot_radius=ROBOT)
                t0 = time.perf_counter()
                r = gapath_rs.plan(sc, method=method, seed=0, **opts)
                ms = (time.perf_counter() - t0) * 1e3
                shapely_clear = LineString(r.path).distance(walls) - ROBOT
                rows.append(
                    dict(
                        method=method,
                        setting=label,
                        pair=name,
                        feasible=r.feasible,
                        length=r.length,
                        clearance=r.clearance,
                        shapely_clearance=shapely_clear,
                        plan_ms=ms,
                    )
                )
    base = {(r["method"], r["pair"]): r["length"] for r in rows if r["setting"] == "none"}
    print(
        "| method | setting | feasible | min clearance (shapely), m | median clearance, m |"
        " length ÷ no-margin, median (max) | median plan ms |"
    )
    print("|---|---|---|---|---|---|---|")
    for method in args.methods.split(","):
        for label in settings:
            rs = [r for r in rows if r["method"] == method and r["setting"] == label]
            ratios = [r["length"] / base[(method, r["pair"])] for r in rs]
            print(
                f"| {method} | {label} | {sum(r['feasible'] for r in rs)}/{len(rs)} |"
                f" {min(r['shapely_clearance'] for r in rs):.4f} |"
                f" {statistics.median(r['clearance'] for r in rs):.4f} |"
                f" {statistics.median(ratios):.4f} ({max(ratios):.4f}) |"
                f" {statistics.median(r['plan_ms'] for r in rs):.1f} |"
            )
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
