"""Replanning latency, warm (Planner.replan from the last population) vs cold (a new Planner on the
changed scenario), on the same changes: for each paper and cluttered scenario, a square dropped onto
the middle of the planned path's longest segment, and the robot moved to the path's first waypoint.

    python benches/replan.py [--scenarios DIR]
"""

import argparse
import statistics
import sys
import time
from pathlib import Path

import gapath_rs
import numpy as np
from _progress import progress
from gapath_rs.backends import CORE

ROOT = Path(__file__).resolve().parents[1]


def blocker_on(path, size):
    p = np.asarray(path)
    k = int(np.argmax(np.hypot(*np.diff(p, axis=0).T)))
    c = 0.5 * (p[k] + p[k + 1])
    return gapath_rs.Rect((c[0] - size / 2, c[1] - size / 2), (c[0] + size / 2, c[1] + size / 2))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--scenarios", default=str(ROOT.parent / "shared" / "scenarios" / "public"))
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--method", default="proposed", choices=["proposed", "ours"])
    args = ap.parse_args(argv)
    warm_t, cold_t, warm_len, cold_len, warm_ok, cold_ok = [], [], [], [], [], []
    for fam in ("paper", "cluttered"):
        files = sorted(Path(args.scenarios).glob(f"{fam}_*.json"))
        for i, f in enumerate(files):
            progress(f"{fam} replans", i + 1, len(files))
            sc = gapath_rs.load_scenario(f)
            base = gapath_rs.Planner(sc, method=args.method, seed=0).plan()
            new_obs = list(sc.obstacles) + [blocker_on(base.path, 20.0)]
            start = tuple(base.path[1]) if len(base.path) > 2 else sc.start
            changed = sc.replace(obstacles=tuple(new_obs), start=start)
            env = changed.core_environment()
            if not (env.point_free(changed.start) and env.point_free(changed.goal)):
                continue
            tw, tc = [], []
            for _ in range(args.repeats):
                pl = gapath_rs.Planner(sc, method=args.method, seed=0)
                pl.plan()
                t0 = time.perf_counter()
                w = pl.replan(obstacles=new_obs, start=start)
                tw.append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                c = gapath_rs.Planner(changed, method=args.method, seed=1).plan()
                tc.append(time.perf_counter() - t0)
                CORE.forget(changed)  # rebuild the environment each time, as replan does
            warm_t.append(statistics.median(tw))
            cold_t.append(statistics.median(tc))
            warm_len.append(w.length)
            cold_len.append(c.length)
            warm_ok.append(w.feasible)
            cold_ok.append(c.feasible)
    mw, mc = statistics.median(warm_t), statistics.median(cold_t)
    print(
        f"method {args.method}; changes: {len(warm_t)} (paper and cluttered scenarios;"
        " a 20x20 square on the path, start moved to waypoint 1)"
    )
    print(
        f"warm replan: median {1e3 * mw:.3f} ms (p90 {1e3 * float(np.quantile(warm_t, 0.9)):.3f}),"
        f" feasible {np.mean(warm_ok):.0%}"
    )
    print(
        f"cold plan:   median {1e3 * mc:.3f} ms (p90 {1e3 * float(np.quantile(cold_t, 0.9)):.3f}),"
        f" feasible {np.mean(cold_ok):.0%}"
    )
    print(
        f"ratio of medians cold / warm: {mc / mw:.2f}; per change, warm faster in"
        f" {np.mean(np.array(warm_t) < np.array(cold_t)):.0%}"
    )
    print(f"length warm / cold: median {np.median(np.array(warm_len) / np.array(cold_len)):.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
