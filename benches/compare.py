"""Quality and speed on the shared scenarios: the Rust planner vs the pure-Python reference.

    python benches/compare.py [--families paper,cluttered] [--seeds 3] [--reference] [--json out.json]

Per family: feasibility rate, length / exact shortest (median, max), median plan time of the Rust
planner, and with --reference the reference's median time on the same runs (seed 0), the ratio of
the medians, and whether every run was identical. Timings are wall-clock on this machine.
"""

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import gapath_rs
import gapath_rs.reference as reference

ROOT = Path(__file__).resolve().parents[1]


def same_run(a, b):
    return (
        a.path.shape == b.path.shape
        and float(np.abs(a.path - b.path).max()) <= 1e-9
        and a.generations == b.generations
        and a.mutations == b.mutations
    )


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenarios", default=str(ROOT.parent / "shared" / "scenarios" / "public"))
    ap.add_argument("--families", default="paper,cluttered,maze,dense,polygons")
    ap.add_argument("--method", default="proposed")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--reference", action="store_true", help="also time the pure-Python reference (seed 0)")
    ap.add_argument("--json", help="write the table as JSON here")
    args = ap.parse_args(argv)

    rows = []
    for fam in args.families.split(","):
        files = sorted(Path(args.scenarios).glob(f"{fam}_*.json"))
        if not files:
            print(f"no scenarios for family {fam!r} in {args.scenarios}", file=sys.stderr)
            return 2
        ratios, feas, t_rust, t_ref, t_rust0, identical = [], [], [], [], [], True
        for f in files:
            sc = gapath_rs.load_scenario(f)
            for seed in range(args.seeds):
                t0 = time.perf_counter()
                r = gapath_rs.plan(sc, method=args.method, seed=seed)
                dt = time.perf_counter() - t0
                t_rust.append(dt)
                feas.append(r.feasible)
                if sc.shortest_length:
                    ratios.append(r.length / sc.shortest_length)
                if args.reference and seed == 0:
                    t_rust0.append(dt)
                    t0 = time.perf_counter()
                    rr = reference.plan(sc, method=args.method, seed=seed)
                    t_ref.append(time.perf_counter() - t0)
                    identical &= same_run(r, rr)
        row = {
            "family": fam,
            "runs": len(t_rust),
            "feasible_rate": float(np.mean(feas)),
            "ratio_median": float(np.median(ratios)),
            "ratio_max": float(np.max(ratios)),
            "time_median_ms": 1e3 * statistics.median(t_rust),
        }
        if args.reference:
            row["reference_median_ms"] = 1e3 * statistics.median(t_ref)
            row["rust_seed0_median_ms"] = 1e3 * statistics.median(t_rust0)
            row["speedup_of_medians"] = statistics.median(t_ref) / statistics.median(t_rust0)
            row["identical_runs"] = identical
        rows.append(row)

    cols = list(rows[0])
    print("| " + " | ".join(cols) + " |")
    print("|" + "---|" * len(cols))
    for row in rows:
        print("| " + " | ".join(f"{v:.4g}" if isinstance(v, float) else str(v) for v in row.values()) + " |")
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
