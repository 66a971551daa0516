"""Planning on the real maps of ../shared/maps (issue: real maps).

    python benches/maps.py [--methods proposed,ours] [--json out.json]

MovingAI arena: the 160 queries of arena.map.scen, feasibility and length / exact any-angle length
(arena.anyangle.json), plan time. ROS depot: start/goal pairs across the map with a 0.2 m robot
radius: feasibility, minimum clearance, length, time. Load times and merged-obstacle counts.
"""

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import gapath_rs
import numpy as np
from gapath_rs import maps

SHARED = Path(__file__).resolve().parents[2] / "shared" / "maps"
DEPOT_PAIRS = {
    "S-N": ((3.3, 0.7), (26.65, 14.8)),
    "S-E": ((3.3, 0.7), (29.65, 14.5)),
    "W-E": ((0.6, 12.9), (29.65, 14.5)),
    "C-W": ((15.0, 7.5), (0.6, 12.9)),
    "SW-NE": ((1.0, 1.0), (29.0, 14.0)),
}


def timed(f, repeats=5):
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = f()
        ts.append(time.perf_counter() - t0)
    return out, statistics.median(ts)


def main(argv=None):
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--maps", default=str(SHARED))
    ap.add_argument("--methods", default="proposed,ours", help="comma-separated")
    ap.add_argument("--json")
    args = ap.parse_args(argv)
    root = Path(args.maps)
    methods = args.methods.split(",")
    report = {}

    arena, t_load = timed(lambda: maps.load_movingai_map(root / "movingai" / "arena.map"))
    scs = maps.load_movingai(root / "movingai" / "arena.map", root / "movingai" / "arena.map.scen")
    exact = json.loads((root / "movingai" / "arena.anyangle.json").read_text())["queries"]
    report["arena"] = {
        "queries": len(scs),
        "cells_blocked": int(arena.occupied.sum()),
        "merged_rectangles": len(arena.obstacles) - len(arena.pinch_plugs()),
        "pinch_plugs": len(arena.pinch_plugs()),
        "load_ms": 1e3 * t_load,
        "methods": {},
    }
    for m in methods:
        ratios, feas, times = [], [], []
        for sc, q in zip(scs, exact):
            r, t = timed(lambda: gapath_rs.plan(sc, method=m, seed=0), 3)
            feas.append(r.feasible)
            times.append(t)
            if q["length"] > 0:
                ratios.append(r.length / q["length"])
        report["arena"]["methods"][m] = {
            "feasible_rate": float(np.mean(feas)),
            "ratio_median": float(np.median(ratios)),
            "ratio_max": float(np.max(ratios)),
            "plan_ms_median": 1e3 * statistics.median(times),
        }
    depot, t_load = timed(lambda: maps.load_ros_map(root / "ros" / "depot.yaml"))
    report["depot"] = {
        "cells": list(depot.occupied.shape),
        "cells_blocked": int(depot.occupied.sum()),
        "merged_rectangles": len(depot.obstacles) - len(depot.pinch_plugs()),
        "pinch_plugs": len(depot.pinch_plugs()),
        "load_ms": 1e3 * t_load,
        "runs": [],
    }
    for m in methods:
        for name, (s, g) in DEPOT_PAIRS.items():
            sc = depot.scenario(s, g, robot_radius=0.2)
            r, t = timed(lambda: gapath_rs.plan(sc, method=m, seed=0), 3)
            report["depot"]["runs"].append(
                {
                    "method": m,
                    "pair": name,
                    "start": s,
                    "goal": g,
                    "feasible": r.feasible,
                    "length_m": r.length,
                    "min_clearance_m": r.clearance,
                    "plan_ms": 1e3 * t,
                    "generations": r.generations,
                }
            )
    print(json.dumps(report, indent=1))
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
