"""Real maps at full size (issue: real maps), every query, in one run:

    python benches/maps.py [--methods proposed,ours] [--queries N] [--json docs/maps.json]

For each MovingAI map of ../shared/maps (arena, maze512-32-0, random2000-20-s2): the map load
(parse + merge into rectangles), the preparation (``gapath_rs.Workspace``: environment, broad
phase, corners) and, on a second workspace, every corner's edges at once
(``Workspace.prepare_roadmap``, the core's threads); then, on the prepared map, every query of
its .scen (or the first N): the roadmap query (core, then through the Python API) and its
length / the exact any-angle length of ``*.anyangle.json``, and each GA method's plan time,
feasibility and length / exact. ROS depot: the five start/goal pairs of DEPOT_PAIRS with a 0.2 m
robot. Prints a table (and the JSON with ``--json``); progress on stderr.
"""

import os

# numpy's OpenBLAS threads spin after numpy calls and steal a core of this 2-core machine; the
# planner uses no BLAS, so they only add noise to the timings (set before numpy is imported).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import json
import math
import statistics
import sys
import time
from pathlib import Path

import gapath_rs
from _progress import progress
from gapath_rs import maps

SHARED = Path(__file__).resolve().parents[2] / "shared" / "maps"
MOVINGAI = ("arena", "maze512-32-0", "random2000-20-s2")
DEPOT_PAIRS = {
    "S-N": ((3.3, 0.7), (26.65, 14.8)),
    "S-E": ((3.3, 0.7), (29.65, 14.5)),
    "W-E": ((0.6, 12.9), (29.65, 14.5)),
    "C-W": ((15.0, 7.5), (0.6, 12.9)),
    "SW-NE": ((1.0, 1.0), (29.0, 14.0)),
}


def clock(f):
    t0 = time.perf_counter()
    out = f()
    return out, time.perf_counter() - t0


def pct(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(q * (len(xs) - 1) + 0.5))]


def path_length(p):
    return sum(math.dist(a, b) for a, b in zip(p[:-1], p[1:]))


def movingai(root, name, methods, limit):
    base = root / "movingai" / name
    grid, t_load = clock(lambda: maps.load_movingai_map(f"{base}.map"))
    queries = maps.read_scen(f"{base}.map.scen")
    exact = json.loads(Path(f"{base}.anyangle.json").read_text())["queries"]
    n = len(queries) if limit is None else min(limit, len(queries))
    ws, t_prep = clock(lambda: gapath_rs.Workspace(grid))
    env = ws.scenario.core_environment()
    out = {
        "obstacles": len(grid.obstacles),
        "load_ms": 1e3 * t_load,
        "prepare_ms": 1e3 * t_prep,
        "queries": n,
    }
    # The whole roadmap found at once, on a workspace of its own (the core's threads).
    full = gapath_rs.Workspace(grid)
    edges, t_full = clock(full.prepare_roadmap)
    out["prepare_roadmap_ms"], out["roadmap_edges"] = 1e3 * t_full, edges
    del full
    core_t, api_t, ratios = [], [], []
    for k in range(n):
        s, g = tuple(queries[k]["start"]), tuple(queries[k]["goal"])
        inner, t = clock(lambda: env.roadmap_path(s, g))
        core_t.append(t)
        p, t = clock(lambda: ws.roadmap_path(s, g))
        api_t.append(t)
        if p is not None and exact[k]["length"] > 0:
            ratios.append(path_length(p) / exact[k]["length"])
        progress(f"{name} roadmap", k + 1, n)
    # The same queries again: every corner's edges now cached.
    again = []
    for k in range(n):
        s, g = tuple(queries[k]["start"]), tuple(queries[k]["goal"])
        again.append(clock(lambda: env.roadmap_path(s, g))[1])
    out["roadmap"] = {
        "found": len(ratios),
        "core_us_median_first_pass": 1e6 * statistics.median(core_t),
        "core_us_median": 1e6 * statistics.median(again),
        "core_us_p90": 1e6 * pct(again, 0.9),
        "api_us_median": 1e6 * statistics.median(api_t),
        "ratio_max": max(ratios) if ratios else None,
    }
    out["methods"] = {}
    for m in methods:
        times, feas, rs = [], [], []
        for k in range(n):
            s, g = tuple(queries[k]["start"]), tuple(queries[k]["goal"])
            r, t = clock(lambda: ws.plan(s, g, method=m, seed=0))
            times.append(t)
            feas.append(r.feasible)
            if r.feasible and exact[k]["length"] > 0:
                rs.append(r.length / exact[k]["length"])
            progress(f"{name} {m}", k + 1, n)
        out["methods"][m] = {
            "feasible_rate": sum(feas) / n,
            "ms_median": 1e3 * statistics.median(times),
            "ms_p90": 1e3 * pct(times, 0.9),
            "ms_max": 1e3 * max(times),
            "ratio_median": statistics.median(rs) if rs else None,
            "ratio_max": max(rs) if rs else None,
        }
    return out


def depot(root, methods):
    grid, t_load = clock(lambda: maps.load_ros_map(root / "ros" / "depot.yaml"))
    ws, t_prep = clock(lambda: gapath_rs.Workspace(grid, robot_radius=0.2))
    out = {"obstacles": len(grid.obstacles), "load_ms": 1e3 * t_load, "prepare_ms": 1e3 * t_prep}
    out["runs"] = []
    for m in methods:
        for name, (s, g) in DEPOT_PAIRS.items():
            r, t = clock(lambda: ws.plan(s, g, method=m, seed=0))
            out["runs"].append(
                {
                    "method": m,
                    "pair": name,
                    "feasible": r.feasible,
                    "length_m": r.length,
                    "min_clearance_m": r.clearance,
                    "plan_ms": 1e3 * t,
                }
            )
    return out


def f(v, digits=2):
    return "–" if v is None else f"{v:.{digits}f}"


def table(report, methods):
    lines = [
        "| measure | " + " | ".join(report["movingai"]) + " |",
        "|---|" + "---|" * len(report["movingai"]),
    ]

    def row(label, get):
        lines.append(
            f"| {label} | " + " | ".join(get(v) for v in report["movingai"].values()) + " |"
        )

    row("obstacles (merged rectangles + plugs)", lambda v: str(v["obstacles"]))
    row("queries", lambda v: str(v["queries"]))
    row("map load (parse + rectangles)", lambda v: f"{v['load_ms']:.1f} ms")
    row("prepare (Workspace)", lambda v: f"{v['prepare_ms']:.1f} ms")
    row(
        "every corner's edges at once (ws.prepare_roadmap(), optional)",
        lambda v: f"{v['prepare_roadmap_ms']:.1f} ms ({v['roadmap_edges']} edges)",
    )
    row(
        "roadmap query, core, first pass / cached (median)",
        lambda v: (
            f"{v['roadmap']['core_us_median_first_pass']:.0f} / {v['roadmap']['core_us_median']:.0f} µs"
        ),
    )
    row("roadmap query, cached, p90", lambda v: f"{v['roadmap']['core_us_p90']:.0f} µs")
    row(
        "roadmap query via ws.roadmap_path (median)",
        lambda v: f"{v['roadmap']['api_us_median']:.0f} µs",
    )
    row("roadmap length ÷ exact, max", lambda v: f(v["roadmap"]["ratio_max"], 5))
    for m in methods:
        row(
            f"{m}: median / p90 / max time",
            lambda v: "{:.1f} / {:.1f} / {:.1f} ms".format(
                v["methods"][m]["ms_median"], v["methods"][m]["ms_p90"], v["methods"][m]["ms_max"]
            ),
        )
        row(
            f"{m}: feasible, length ÷ exact median (max)",
            lambda v: "{:.0f}%, {} ({})".format(
                100 * v["methods"][m]["feasible_rate"],
                f(v["methods"][m]["ratio_median"], 4),
                f(v["methods"][m]["ratio_max"], 4),
            ),
        )
    d = report["depot"]
    lines += [
        "",
        f"depot (ROS, 0.2 m robot): load {d['load_ms']:.1f} ms, prepare {d['prepare_ms']:.1f} ms,"
        f" {d['obstacles']} obstacles",
        "",
        "| method | pair | feasible | length (m) | min clearance (m) | plan ms |",
        "|---|---|---|---|---|---|",
    ]
    for r in d["runs"]:
        lines.append(
            f"| {r['method']} | {r['pair']} | {'yes' if r['feasible'] else 'NO'} |"
            f" {r['length_m']:.2f} | {r['min_clearance_m']:.4f} | {r['plan_ms']:.1f} |"
        )
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--maps", default=str(SHARED), help="the shared maps folder")
    ap.add_argument("--methods", default="proposed,ours", help="comma-separated GA methods")
    ap.add_argument("--queries", type=int, help="at most N queries per map (default: all)")
    ap.add_argument("--only", help="comma-separated MovingAI maps (default: all three)")
    ap.add_argument("--json", help="write the report as JSON")
    args = ap.parse_args(argv)
    root = Path(args.maps)
    methods = [m for m in args.methods.split(",") if m]
    names = args.only.split(",") if args.only else MOVINGAI
    report = {"movingai": {n: movingai(root, n, methods, args.queries) for n in names}}
    report["depot"] = depot(root, methods)
    print(table(report, methods))
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
