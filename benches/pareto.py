"""The Pareto front of length x turning x clearance: gapath_rs.pareto against pymoo's NSGA-II.

    python benches/pareto.py [--seeds 3] [--families paper,cluttered] [--json docs/pareto.json]

The same problem on both sides, on paper_n10_s0..4 and cluttered_n10_s0..4 (shared scenarios), 3
seeds each: minimise length / the roadmap's shortest length, total turning / pi and
-min(clearance, C)/C (C = 10% of the shorter side; clearance from obstacles and the bounds), the
objectives scored by the same function (``gapath_rs.path_objectives``'s, on the canonical path).

- pymoo (a benchmark dependency: ``pip install pymoo``): NSGA-II with its defaults (SBX crossover,
  polynomial mutation, duplicates eliminated), 6 free waypoints (12 variables in the bounds), the
  length of the infeasible segments as the constraint, population 100 x 200 generations (20 000
  evaluations); random initialisation, and separately with the exact shortest path as one
  individual (its corners and points on its legs).
- gapath_rs.pareto with its defaults (population 100, stall stop), rayon on every core; and with
  ``clearance_levels=0`` ("no ladder": only the shortest path seeded, the GA finds the rest).

Hypervolume: pymoo's indicator with reference point (1.3, 3, 0), divided by 0.9 (the box from
(1, 0, -1)), for both sides' final fronts (ours is also checked against the hypervolume the core
reports). Every front member is judged feasible by shapely (the obstacles shrunk by 1e-6; circles
by the exact distance to their centre), never by the planner. "time to pymoo's" is the time at
which ours first reached the hypervolume of pymoo's seeded run on the same scenario and seed.
"""

import argparse
import json
import math
import statistics
import sys
import time
from pathlib import Path

import gapath_rs
import numpy as np
from gapath_rs.backends import CORE

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _progress import progress

SCENARIOS = Path(__file__).resolve().parents[1].parent / "shared" / "scenarios" / "public"
REF = np.array([1.3, 3.0, 0.0])
BOX = 0.9
N_FREE = 6


def shapely_judge(sc):
    """A function path -> feasible, judged by shapely (never by the planner's predicate)."""
    from shapely.geometry import LineString, Point, Polygon, box

    shapes, circles = [], []
    for o in sc.obstacles:
        if hasattr(o, "min"):
            shapes.append(box(*o.min, *o.max).buffer(-1e-6))
        elif hasattr(o, "center"):
            circles.append((Point(o.center), o.radius))
        else:
            shapes.append(Polygon(o.points).buffer(-1e-6))
    r = sc.robot_radius
    x0, y0, x1, y1 = sc.bounds
    outer = box(x0 + r, y0 + r, x1 - r, y1 - r).buffer(1e-6)

    def ok(path):
        line = LineString(path)
        if not outer.contains(line):
            return False
        if any(line.distance(s) < r - 1e-6 if r > 0 else line.intersects(s) for s in shapes):
            return False
        return all(line.distance(c) >= rad + r - 1e-6 for c, rad in circles)

    return ok


def seeded_genes(shortest):
    """The shortest path as 6 waypoints: its corners, then points on its longest legs (collinear
    points the canonical path drops); subsampled corners if it has more than 6."""
    pts = [tuple(p) for p in shortest]
    inner = pts[1:-1]
    if len(inner) > N_FREE:
        idx = np.linspace(0, len(inner) - 1, N_FREE).round().astype(int)
        inner = [inner[i] for i in idx]
    path = [pts[0], *inner, pts[-1]]
    while len(path) < N_FREE + 2:
        legs = [math.dist(a, b) for a, b in zip(path, path[1:])]
        i = int(np.argmax(legs))
        a, b = path[i], path[i + 1]
        path.insert(i + 1, ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2))
    return np.array(path[1:-1]).ravel()


def run_pymoo(sc, seed, seeded):
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.problem import Problem
    from pymoo.operators.sampling.rnd import FloatRandomSampling
    from pymoo.optimize import minimize

    env = CORE.environment(sc)
    shortest = gapath_rs.roadmap_path(sc)
    length = float(np.sum(np.hypot(*np.diff(shortest, axis=0).T)))
    side = min(sc.bounds[2] - sc.bounds[0], sc.bounds[3] - sc.bounds[1])
    cap = 0.1 * side
    r = sc.robot_radius
    x0, y0, x1, y1 = sc.bounds
    start, goal = np.array(sc.start), np.array(sc.goal)

    class Paths(Problem):
        def __init__(self):
            lo = np.tile([x0 + r, y0 + r], N_FREE)
            hi = np.tile([x1 - r, y1 - r], N_FREE)
            super().__init__(n_var=2 * N_FREE, n_obj=3, n_ieq_constr=1, xl=lo, xu=hi)

        def _evaluate(self, X, out, *args, **kwargs):
            paths = [np.vstack([start, x.reshape(N_FREE, 2), goal]) for x in X]
            f = np.array(CORE.pareto_objectives(env, paths, length, cap))
            g = np.zeros(len(paths))
            for i, p in enumerate(paths):
                for a, b in zip(p[:-1], p[1:]):
                    if not env.segment_free(tuple(a), tuple(b)):
                        g[i] += float(np.hypot(*(b - a)))
            out["F"] = f[:, :3]
            out["G"] = g[:, None]

    problem = Paths()
    sampling = FloatRandomSampling()
    if seeded:
        rng = np.random.default_rng(seed)
        X = rng.uniform(problem.xl, problem.xu, size=(100, problem.n_var))
        X[0] = seeded_genes(shortest)
        sampling = X
    t0 = time.perf_counter()
    res = minimize(
        problem,
        NSGA2(pop_size=100, sampling=sampling),
        ("n_gen", 200),
        seed=seed,
        verbose=False,
    )
    elapsed = time.perf_counter() - t0
    opt = res.opt
    F = opt.get("F")
    G = opt.get("G").ravel()
    F = F[G <= 0.0] if F is not None else np.zeros((0, 3))
    paths = [np.vstack([start, x.reshape(N_FREE, 2), goal]) for x in opt.get("X")[G <= 0.0]]
    return F, paths, elapsed


def hypervolume(F):
    from pymoo.indicators.hv import HV

    if len(F) == 0:
        return 0.0
    return float(HV(ref_point=REF)(np.asarray(F))) / BOX


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3, help="seeds per scenario (default 3)")
    ap.add_argument("--families", default="paper,cluttered", help="default paper,cluttered")
    ap.add_argument("--scenarios", type=int, default=5, help="scenarios per family (default 5)")
    ap.add_argument("--no-pymoo", action="store_true", help="run gapath_rs.pareto only")
    ap.add_argument("--json", help="write every run's figures here")
    args = ap.parse_args(argv)
    jobs = [
        (fam, SCENARIOS / f"{fam}_n10_s{i}.json", seed)
        for fam in args.families.split(",")
        for i in range(args.scenarios)
        for seed in range(args.seeds)
    ]
    gapath_rs.pareto(gapath_rs.load_scenario(jobs[0][1]), max_generations=2)  # warm-up
    rows = []
    for done, (fam, f, seed) in enumerate(jobs):
        sc = gapath_rs.load_scenario(f)
        ok = shapely_judge(sc)
        r = gapath_rs.pareto(sc, seed=seed)
        F = r.objective_matrix()
        row = dict(
            family=fam,
            scenario=f.stem,
            seed=seed,
            ours_s=r.elapsed_s,
            ours_hv=hypervolume(F),
            ours_hv_core=r.hypervolume,
            ours_best=float(F[:, 0].min()),
            ours_size=len(r),
            ours_feasible=all(ok(m.path) for m in r),
            ours_generations=r.generations,
            ours_hv_history=r.hypervolume_history.tolist(),
            ours_time_history=r.time_history.tolist(),
        )
        g = gapath_rs.pareto(sc, seed=seed, clearance_levels=0)  # the GA alone: no ladder
        G = g.objective_matrix()
        row.update(
            ga_s=g.elapsed_s,
            ga_hv=hypervolume(G),
            ga_best=float(G[:, 0].min()),
            ga_size=len(g),
            ga_feasible=all(ok(m.path) for m in g),
        )
        if not args.no_pymoo:
            for variant, seeded in (("random", False), ("seeded", True)):
                Fp, paths, secs = run_pymoo(sc, seed, seeded)
                row[f"{variant}_s"] = secs
                row[f"{variant}_hv"] = hypervolume(Fp)
                row[f"{variant}_best"] = float(Fp[:, 0].min()) if len(Fp) else math.inf
                row[f"{variant}_size"] = len(Fp)
                row[f"{variant}_feasible"] = all(ok(p) for p in paths)
            hv = np.array(row["ours_hv_history"])
            hit = np.nonzero(hv >= row["seeded_hv"])[0]
            row["ours_to_seeded_s"] = row["ours_time_history"][hit[0]] if len(hit) else math.inf
        rows.append(row)
        progress("runs", done + 1, len(jobs))
    print(table(rows, args))
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))


def _ms(v):
    return f"{v * 1e3:.1f}" if math.isfinite(v) else "never"


def table(rows, args):
    variants = [("ours", "gapath_rs.pareto"), ("ga", "gapath_rs.pareto, no ladder")]
    if not args.no_pymoo:
        variants += [("seeded", "pymoo NSGA-II, seeded"), ("random", "pymoo NSGA-II, random")]
    out = [
        "| family | planner | runs | median time, ms | median hypervolume | best length ratio,"
        " median (worst) | runs within 1% / 0.1% | front size, median | all feasible (shapely) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for fam in args.families.split(","):
        rs = [r for r in rows if r["family"] == fam]
        for key, label in variants:
            best = [r[f"{key}_best"] for r in rs]
            out.append(
                f"| {fam} | {label} | {len(rs)} | {_ms(statistics.median(r[f'{key}_s'] for r in rs))}"
                f" | {statistics.median(r[f'{key}_hv'] for r in rs):.4f}"
                f" | {statistics.median(best):.4f} ({max(best):.4f})"
                f" | {sum(b <= 1.01 for b in best)} / {sum(b <= 1.001 for b in best)} of {len(rs)}"
                f" | {statistics.median(r[f'{key}_size'] for r in rs):g}"
                f" | {'yes' if all(r[f'{key}_feasible'] for r in rs) else 'NO'} |"
            )
    if not args.no_pymoo:
        to = [r["ours_to_seeded_s"] for r in rows]
        speed = [r["seeded_s"] / r["ours_s"] for r in rows]
        reach = [r["seeded_s"] / r["ours_to_seeded_s"] for r in rows]
        out.append("")
        out.append(
            f"gapath_rs.pareto reached pymoo's seeded hypervolume in {sum(map(math.isfinite, to))}"
            f" of {len(rows)} runs; time to reach it: median {_ms(statistics.median(to))} ms,"
            f" max {_ms(max(to))} ms, {statistics.median(reach):.0f}x less than pymoo's whole run"
            f" (median ratio); our whole run (to the stall stop) {statistics.median(speed):.0f}x"
            " faster than pymoo's."
        )
    gap = max(abs(r["ours_hv"] - r["ours_hv_core"]) for r in rows)
    out.append(
        f"The core's hypervolume and pymoo's indicator on our fronts differ by at most {gap:.1e}."
    )
    return "\n".join(out)


if __name__ == "__main__":
    main()
