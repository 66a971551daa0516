"""Quality and speed measured in one run: families of the shared scenarios, the Rust planner vs the
pure-Python reference, 1 vs 2 threads, and population evaluation as the obstacle count grows.

    python benches/compare.py                       # everything (several minutes on 2 cores)
    python benches/compare.py --only families --families paper,cluttered --methods proposed --reference
    python benches/compare.py --json out.json

Sections:
  families  per family and method (--methods, default all three: the paper's two and ours):
            feasibility rate (exact check), length / shortest (median, max), median and p90 plan
            time, median time until the run has a path within 1% of the shortest (a generation's
            best, or method ours's roadmap seed; on a warm environment, as the roadmap section;
            all on one thread:
            RAYON_NUM_THREADS=1), and with --reference the reference's median time on the same runs
            (seed 0), the ratio of the medians and whether every run was identical;
  roadmap   per family: the global roadmap's shortest path alone (Environment.roadmap_path, what
            method ours seeds its population with): median and max query time, length / shortest;
  threads   population evaluation (1024 individuals, 20 waypoints, 10 obstacles) and plan_many over
            the paper family, RAYON_NUM_THREADS=1 vs 2 (each in its own process);
  obstacles population evaluation of the same 1024 paths against 10, 100, 1000 and 10000 obstacles
            (squares covering 20% of the workspace), as a ratio to 10 (one thread).
Times are medians of repeats; machine-dependent. Ratios measured in the same run are the figures to
compare.
"""

import os

# numpy's OpenBLAS threads spin after numpy calls and steal a core of this 2-core machine; the
# planner uses no BLAS, so they only add noise to the timings (set before numpy is imported).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

import gapath_rs
import gapath_rs.reference as reference
import numpy as np
from _progress import progress
from gapath_rs.reference.rng import Stream

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_SCENARIOS = ROOT.parent / "shared" / "scenarios" / "public"


def same_run(a, b):
    return (
        a.path.shape == b.path.shape
        and float(np.abs(a.path - b.path).max()) <= 1e-9
        and a.generations == b.generations
        and a.mutations == b.mutations
    )


def median_time(f, repeats):
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def squares_scenario(n, seed=0, coverage=0.2):
    """n random squares in 500x500 covering about `coverage` of it (the same law as benches/core.rs)."""
    s = Stream(seed, 0, 0, 99)
    side = (500.0 * 500.0 * coverage / n) ** 0.5
    obs = []
    for _ in range(n):
        x = s.range(0.0, 500.0 - side)
        y = s.range(0.0, 500.0 - side)
        obs.append(gapath_rs.Rect((x, y), (x + side, y + side)))
    return gapath_rs.Scenario(bounds=(0, 0, 500, 500), start=(0, 0), goal=(500, 500), obstacles=obs)


def random_paths(count, length, seed=1):
    """A float64 array (count, length, 2) of uniform random waypoints."""
    s = Stream(seed, 1, 0, 98)
    return np.array(
        [[(s.range(0.0, 500.0), s.range(0.0, 500.0)) for _ in range(length)] for _ in range(count)]
    )


def section_families(args):
    rows = []
    for fam in args.families.split(","):
        files = sorted(Path(args.scenarios).glob(f"{fam}_*.json"))
        if not files:
            raise SystemExit(f"no scenarios for family {fam!r} in {args.scenarios}")
        for method in args.methods.split(","):
            rows.append(family_row(args, fam, files, method))
    return rows


def family_row(args, fam, files, method):
    ratios, feas, t_plan, t_1pct, t_ref, t_rust0, identical = [], [], [], [], [], [], True
    for i, f in enumerate(files):
        progress(f"{fam} {method}", i, len(files))
        sc = gapath_rs.load_scenario(f)
        sc.core_environment()
        for seed in range(args.seeds):
            r = gapath_rs.plan(sc, method=method, seed=seed)
            dt = median_time(lambda: gapath_rs.plan(sc, method=method, seed=seed), args.repeats)
            t_plan.append(dt)
            feas.append(
                r.feasible
                and sc.reference_environment().count_infeasible([tuple(p) for p in r.path]) == 0
            )
            ratios.append(r.length / sc.shortest_length)
            # From a run after the repeats: the environment's caches as warm as for the roadmap
            # section's query times, which it is compared with.
            warm = gapath_rs.plan(sc, method=method, seed=seed)
            t_1pct.append(warm.time_to_within(1.01 * sc.shortest_length))
            if args.reference and seed == 0:
                t_rust0.append(dt)
                t0 = time.perf_counter()
                rr = reference.plan(sc, method=method, seed=seed)
                t_ref.append(time.perf_counter() - t0)
                identical &= same_run(r, rr)
    reached = [t for t in t_1pct if t != float("inf")]
    row = {
        "family": fam,
        "method": method,
        "runs": len(t_plan),
        "feasible_rate": float(np.mean(feas)),
        "ratio_median": float(np.median(ratios)),
        "ratio_max": float(np.max(ratios)),
        "plan_ms_median": 1e3 * statistics.median(t_plan),
        "plan_ms_p90": 1e3 * float(np.quantile(t_plan, 0.9)),
        "within_1pct_rate": len(reached) / len(t_1pct),
        # Runs that never got within 1% count as infinitely slow in the median.
        "to_1pct_ms_median": 1e3 * float(np.median(t_1pct)),
    }
    if args.reference:
        row["reference_ms_median"] = 1e3 * statistics.median(t_ref)
        row["rust_ms_median_same_runs"] = 1e3 * statistics.median(t_rust0)
        row["speedup_of_medians"] = statistics.median(t_ref) / statistics.median(t_rust0)
        row["identical_runs"] = identical
    progress(f"{fam} {method}", len(files), len(files))
    return row


def section_roadmap(args):
    rows = []
    for fam in args.families.split(","):
        ts, ratios = [], []
        for f in sorted(Path(args.scenarios).glob(f"{fam}_*.json")):
            sc = gapath_rs.load_scenario(f)
            env = sc.core_environment()
            inner = env.roadmap_path(sc.start, sc.goal)
            ts.append(median_time(lambda: env.roadmap_path(sc.start, sc.goal), args.repeats))
            path = np.array([sc.start] + inner + [sc.goal])
            ratios.append(float(np.sum(np.hypot(*np.diff(path, axis=0).T))) / sc.shortest_length)
        rows.append(
            {
                "family": fam,
                "scenarios": len(ts),
                "query_ms_median": 1e3 * statistics.median(ts),
                "query_ms_max": 1e3 * max(ts),
                "ratio_median": float(np.median(ratios)),
                "ratio_max": float(np.max(ratios)),
            }
        )
    return rows


def worker_threads(args):
    """Runs in a child process with RAYON_NUM_THREADS set; prints JSON timings."""
    sc = squares_scenario(10)
    env = sc.core_environment()
    paths = random_paths(1024, 20)
    w = [1.0, 0.02, 10.0, 1.0]
    t_eval = median_time(lambda: env.evaluate_population(w, paths), 30)
    scs = [gapath_rs.load_scenario(f) for f in sorted(Path(args.scenarios).glob("paper_*.json"))]
    for s in scs:
        s.core_environment()
    t_many = median_time(lambda: gapath_rs.plan_many(scs, seeds=0), 5)
    print(json.dumps({"evaluate_1024_ms": 1e3 * t_eval, "plan_many_paper_ms": 1e3 * t_many}))


def section_threads(args):
    out = {}
    for n in ("1", "2"):
        env = dict(os.environ, RAYON_NUM_THREADS=n)
        p = subprocess.run(
            [sys.executable, __file__, "--worker", "threads", "--scenarios", args.scenarios],
            capture_output=True,
            text=True,
            env=env,
            check=True,
        )
        out[n] = json.loads(p.stdout)
    return [
        {
            "measure": "evaluate_population 1024",
            "one_thread_ms": out["1"]["evaluate_1024_ms"],
            "two_threads_ms": out["2"]["evaluate_1024_ms"],
            "speedup": out["1"]["evaluate_1024_ms"] / out["2"]["evaluate_1024_ms"],
        },
        {
            "measure": "plan_many paper family",
            "one_thread_ms": out["1"]["plan_many_paper_ms"],
            "two_threads_ms": out["2"]["plan_many_paper_ms"],
            "speedup": out["1"]["plan_many_paper_ms"] / out["2"]["plan_many_paper_ms"],
        },
    ]


def section_obstacles(args):
    paths = random_paths(1024, 20)
    w = [1.0, 0.02, 10.0, 1.0]
    rows, base = [], None
    for n in (10, 100, 1000, 10000):
        env = squares_scenario(n).core_environment()
        t = median_time(lambda: env.evaluate_population(w, paths), 40)
        base = base or t
        rows.append({"obstacles": n, "evaluate_1024_ms": 1e3 * t, "ratio_to_10": t / base})
    return rows


def print_table(title, rows):
    print(f"\n## {title}\n")
    cols = list(rows[0])
    print("| " + " | ".join(cols) + " |")
    print("|" + "---|" * len(cols))
    for row in rows:
        print(
            "| "
            + " | ".join(f"{v:.4g}" if isinstance(v, float) else str(v) for v in row.values())
            + " |"
        )


def main(argv=None):
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--scenarios", default=str(DEFAULT_SCENARIOS))
    ap.add_argument("--families", default="paper,cluttered,maze,dense,polygons")
    ap.add_argument(
        "--methods", default="traditional,proposed,ours", help="comma-separated (families section)"
    )
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--repeats", type=int, default=5, help="timing repeats per run (median)")
    ap.add_argument(
        "--reference", action="store_true", help="also time the pure-Python reference (seed 0)"
    )
    ap.add_argument("--only", choices=["families", "roadmap", "threads", "obstacles"])
    ap.add_argument("--json", help="write all tables as JSON here")
    ap.add_argument("--worker", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.worker == "threads":
        worker_threads(args)
        return 0
    results = {}
    # This process runs on one thread (set before rayon's pool starts): the per-plan targets are
    # stated for one core; the threads section measures 1 vs 2 threads in child processes.
    os.environ.setdefault("RAYON_NUM_THREADS", "1")
    if args.only in (None, "families"):
        results["families"] = section_families(args)
        print_table(
            f"Families ({args.seeds} seeds, RAYON_NUM_THREADS={os.environ['RAYON_NUM_THREADS']})",
            results["families"],
        )
    if args.only in (None, "roadmap"):
        results["roadmap"] = section_roadmap(args)
        print_table("Roadmap shortest path alone (one thread)", results["roadmap"])
    if args.only in (None, "threads"):
        results["threads"] = section_threads(args)
        print_table("Threads", results["threads"])
    if args.only in (None, "obstacles"):
        results["obstacles"] = section_obstacles(args)
        print_table("Population evaluation vs obstacle count", results["obstacles"])
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
