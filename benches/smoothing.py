"""Drivable paths: gapath_rs.smooth and plan(min_turn_radius=R) on the shared families, random
smoothings judged by shapely, and (optionally) OMPL's Dubins RRT* on the same poses.

    python benches/smoothing.py [--families paper,cluttered,polygons] [--random 10000] [--ompl]
                                [--depot SEEDS] [--reversing SEEDS] [--footprints N]
                                [--json docs/smoothing.json]

R = 5% of the workspace's shorter side. Per scenario of each family:
- "smooth ours": the path of method ours (no radius) smoothed: drivable (feasible, no turn on the
  spot), median smoothing time (best of 5 calls), length / the polyline's;
- "plan R": plan(method="ours", min_turn_radius=R), whose GA costs the smoothed path: drivable,
  median plan time, length;
- "plan R + headings" and, with --ompl (the ``ompl`` wheel), OMPL's RRT* on a Dubins state space of
  radius R, 1 s, simplified, from and to the same poses (heading: the direction start -> goal at
  both ends), its validity checked at OMPL's sampled states with the same disc test.
Random smoothings: roadmap paths between random free points of the shared scenarios with their
waypoints jittered, random R in [1%, 10%] of the side; every piece of each result judged by shapely
at points every 0.2% of the side (the exact test must never be more permissive than the samples),
every arc's radius against R, and G1 continuity at the joints.
--reversing: plan(reverse=True) on examples/bay.json and kerb.json (with --ompl, OMPL's RRT* on a
Reeds–Shepp space from the same poses). --footprints N: N random footprint motions judged by
shapely at sampled poses, and the depot with a 0.6 x 0.4 m rectangle (every drivable plan's poses
judged too).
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

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _progress import progress

SCENARIOS = Path(__file__).resolve().parents[1].parent / "shared" / "scenarios" / "public"


def shapely_walls(sc):
    from shapely.geometry import Point, Polygon, box
    from shapely.ops import unary_union

    parts = []
    for o in sc.obstacles:
        if hasattr(o, "min"):
            parts.append(box(*o.min, *o.max))
        elif hasattr(o, "center"):
            parts.append(Point(o.center).buffer(o.radius, quad_segs=256))
        else:
            parts.append(Polygon(o.points))
    return unary_union(parts)


def violations(sc, s, walls, R, step):
    """What the samples say is wrong with a feasible SmoothPath: (too near, radius, G1) counts."""
    from shapely import points as spoints

    near = radius = joints = 0
    r = sc.robot_radius
    if s.feasible:
        rows = s.sample(step)
        pts = spoints(rows[:, :2])
        d = walls.distance(pts) if not walls.is_empty else np.full(len(rows), np.inf)
        if r > 0:
            near = int(np.sum(d < r - 1e-7))
        else:  # a point robot: never inside
            near = int(np.sum(walls.buffer(-1e-7).contains(pts))) if not walls.is_empty else 0
    for p in s.pieces:
        if p[0] == "arc" and p[2] < R * (1 - 1e-12):
            radius += 1
    # G1: each piece starts where the previous ends, in its direction (spot turns excepted).
    ends = []
    for p in s.pieces:
        if p[0] == "line":
            h = math.atan2(p[2][1] - p[1][1], p[2][0] - p[1][0])
            ends.append((p[1], h, p[2], h))
        else:
            (cx, cy), rr, a0, sw = p[1:]
            a1 = a0 + sw
            turn = math.pi / 2 if sw >= 0 else -math.pi / 2
            ends.append(
                (
                    (cx + rr * math.cos(a0), cy + rr * math.sin(a0)),
                    a0 + turn,
                    (cx + rr * math.cos(a1), cy + rr * math.sin(a1)),
                    a1 + turn,
                )
            )
    spots = {tuple(s.path[i]) for i in s.spot_turns}
    for (_, _, b, hb), (a, ha, _, _) in zip(ends, ends[1:]):
        gap = math.dist(b, a)
        dh = abs((ha - hb + math.pi) % (2 * math.pi) - math.pi)
        if gap > 1e-6 or (dh > 1e-6 and tuple(b) not in spots and not _near(b, spots)):
            joints += 1
    return near, radius, joints


def _near(p, spots):
    return any(math.dist(p, q) < 1e-6 for q in spots)


def timed(f, repeat=5):
    best = math.inf
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t0)
    return out, best


def family_rows(fam, ompl):
    rows = []
    files = sorted(SCENARIOS.glob(f"{fam}_*.json"))
    for done, f in enumerate(files):
        sc = gapath_rs.load_scenario(f)
        side = min(sc.bounds[2] - sc.bounds[0], sc.bounds[3] - sc.bounds[1])
        R = 0.05 * side
        base = gapath_rs.plan(sc, "ours", 0)
        s, secs = timed(lambda: gapath_rs.smooth(sc, base, R))
        t0 = time.perf_counter()
        p = gapath_rs.plan(sc, "ours", 0, min_turn_radius=R)
        plan_s = time.perf_counter() - t0
        h = math.atan2(sc.goal[1] - sc.start[1], sc.goal[0] - sc.start[0])
        t0 = time.perf_counter()
        ph = gapath_rs.plan(sc, "ours", 0, min_turn_radius=R, start_heading=h, goal_heading=h)
        heading_s = time.perf_counter() - t0
        row = dict(
            family=fam,
            scenario=f.stem,
            R=R,
            polyline=base.length,
            smooth_drivable=s.drivable,
            smooth_s=secs,
            smooth_length=s.length,
            smooth_spots=len(s.spot_turns),
            plan_drivable=p.smooth.drivable,
            plan_s=plan_s,
            plan_length=p.smooth.length,
            heading_drivable=ph.smooth.drivable,
            heading_s=heading_s,
            heading_length=ph.smooth.length,
        )
        if ompl:
            row.update(run_ompl(sc, R, h))
        rows.append(row)
        progress(fam, done + 1, len(files))
    return rows


def run_ompl(sc, R, h, goal_h=None, space_kind="dubins", seconds=1.0):
    """OMPL's RRT* on a Dubins (or Reeds–Shepp) state space of radius R from (start, h) to
    (goal, goal_h or h), ``seconds`` of planning, simplified, judged at dense states."""
    from gapath_rs.backends import CORE
    from ompl import base as ob
    from ompl import geometric as og

    env = CORE.environment(sc)
    space = ob.DubinsStateSpace(R) if space_kind == "dubins" else ob.ReedsSheppStateSpace(R)
    b = ob.RealVectorBounds(2)
    x0, y0, x1, y1 = sc.bounds
    b.setLow(0, x0)
    b.setHigh(0, x1)
    b.setLow(1, y0)
    b.setHigh(1, y1)
    space.setBounds(b)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(lambda s: env.point_free((s.getX(), s.getY())))
    si = ss.getSpaceInformation()
    si.setStateValidityCheckingResolution(0.002)
    start, goal = space.allocState(), space.allocState()
    for st, p, yaw in ((start, sc.start, h), (goal, sc.goal, h if goal_h is None else goal_h)):
        st.setX(p[0])
        st.setY(p[1])
        st.setYaw(yaw)
    ss.setStartAndGoalStates(start, goal)
    ss.setPlanner(og.RRTstar(si))
    ok = bool(ss.solve(seconds)) and ss.haveExactSolutionPath()
    if not ok:
        return dict(ompl_found=False, ompl_length=math.inf)
    ss.simplifySolution()
    path = ss.getSolutionPath()
    length = float(path.length())
    # Judge OMPL's path at dense states with the same disc test (OMPL checks its own at a resolution).
    path.interpolate(max(int(length / (0.0005 * (x1 - x0))), 2))
    bad = sum(
        not env.point_free((path.getState(i).getX(), path.getState(i).getY()))
        for i in range(path.getStateCount())
    )
    return dict(ompl_found=True, ompl_length=length, ompl_blocked_states=bad)


def random_smoothings(n, seed=0):
    rng = np.random.default_rng(seed)
    files = [
        f
        for fam in ("paper", "cluttered", "polygons")
        for f in sorted(SCENARIOS.glob(f"{fam}_*.json"))
    ]
    scs = [gapath_rs.load_scenario(f) for f in files]
    walls = [shapely_walls(sc) for sc in scs]
    from gapath_rs.backends import CORE

    envs = [CORE.environment(sc) for sc in scs]
    counts = dict(runs=0, feasible=0, drivable=0, near=0, radius=0, joints=0)
    times = []
    while counts["runs"] < n:
        k = int(rng.integers(len(scs)))
        sc, env = scs[k], envs[k]
        x0, y0, x1, y1 = sc.bounds
        side = min(x1 - x0, y1 - y0)
        a, b = [tuple(rng.uniform((x0, y0), (x1, y1))) for _ in range(2)]
        if not (env.point_free(a) and env.point_free(b)):
            continue
        corners = env.roadmap_path(a, b)
        if corners is None:
            continue
        pts = np.array([a, *corners, b])
        pts[1:-1] += rng.normal(0, 0.01 * side, size=pts[1:-1].shape)
        R = float(rng.uniform(0.01, 0.1) * side)
        q = sc.with_ends(a, b)
        t0 = time.perf_counter()
        s = gapath_rs.smooth(q, pts, R)
        times.append(time.perf_counter() - t0)
        near, radius, joints = violations(q, s, walls[k], R, 0.002 * side)
        counts["runs"] += 1
        counts["feasible"] += s.feasible
        counts["drivable"] += s.drivable
        counts["near"] += near > 0
        counts["radius"] += radius > 0
        counts["joints"] += joints > 0
        if counts["runs"] % 200 == 0 or counts["runs"] == n:
            progress("random smoothings", counts["runs"], n)
    counts["median_ms"] = 1e3 * statistics.median(times)
    return counts


def depot_rows(seeds, footprint=None):
    """``plan(method="ours", min_turn_radius=0.5)`` on the ROS depot map with a 0.2 m robot (its
    default band of clearance), free headings and east -> north headings, on the start/goal pairs
    of benches/maps.py, each with ``seeds`` seeds on one prepared workspace (first calls only: no
    plan repeats another): median plan time and how many drivable. With ``footprint`` (a
    ``gapath_rs.Footprint``) the plans check its swept area, and every drivable one is judged by
    shapely at poses every 5 mm."""
    from gapath_rs import maps
    from maps import DEPOT_PAIRS

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    from footprint_judge import footprint_hits

    root = Path(__file__).resolve().parents[1] / "examples"
    ws = gapath_rs.Workspace(maps.load_ros_map(root / "depot.yaml"), robot_radius=0.2)
    judged = "" if footprint is None else " poses hitting by shapely |"
    lines = [
        f"| depot pair | headings | drivable | plan ms, median (max) |{judged}",
        "|---|---|---|---|",
    ]
    if footprint is not None:
        lines[1] += "---|"
    rows = []
    for name, (s, g) in DEPOT_PAIRS.items():
        for label, h in (
            ("free", {}),
            ("east -> north", dict(start_heading=0.0, goal_heading=math.pi / 2)),
        ):
            times, ok, hits = [], 0, 0
            for seed in range(seeds):
                t0 = time.perf_counter()
                fp = {} if footprint is None else {"footprint": footprint}
                r = ws.plan(s, g, method="ours", seed=100 + seed, min_turn_radius=0.5, **h, **fp)
                times.append(time.perf_counter() - t0)
                ok += bool(r.smooth is not None and r.smooth.drivable)
                if footprint is not None and r.smooth is not None and r.smooth.drivable:
                    hits += footprint_hits(ws.query(s, g), footprint, r.smooth, step=0.005)
            rows.append(
                dict(pair=name, headings=label, drivable=ok, runs=seeds, plan_s=times, hits=hits)
            )
            lines.append(
                f"| {name} | {label} | {ok}/{seeds} | {1e3 * statistics.median(times):.1f}"
                f" ({1e3 * max(times):.1f}) |" + ("" if footprint is None else f" {hits} |")
            )
    print("\n".join(lines))
    return rows


def footprint_cases(n, samples=200):
    """``n`` random footprint motions (lines, arcs, turns on the spot among rectangles, discs and
    polygons; tests/footprint_judge.py) judged by shapely at ``samples`` poses each: how many the
    samples disagree with, and the exact test's median time per call (µs)."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    from footprint_judge import BOUNDS, exact_free, random_case, sampled_verdict
    from gapath_rs import _core
    from gapath_rs.params import Drive

    rng = np.random.default_rng(2026)
    counts = {"cases": n, "free": 0, "disagree": 0, "samples": samples}
    times = []
    for case in range(n):
        fp, obstacles, kind, args = random_case(rng, case)
        env = _core.Environment(
            list(BOUNDS), obstacles, 0.0, drive=Drive(footprint=tuple(fp.points))
        )
        t0 = time.perf_counter()
        exact_free(env, kind, args)
        times.append(time.perf_counter() - t0)
        free, agreed = sampled_verdict(env, kind, args, fp, obstacles, samples)
        counts["free"] += free
        counts["disagree"] += not agreed
        if case % 1000 == 0:
            progress("footprint cases", case, n)
    counts["median_us"] = 1e6 * statistics.median(times)
    print(
        f"footprint cases: {n} ({counts['free']} free), disagreeing with {samples} sampled poses:"
        f" {counts['disagree']}; exact test median {counts['median_us']:.1f} µs a call (through"
        " Python)"
    )
    return counts


#: The reversing scenes (examples/) and their start and goal headings.
REVERSING = {"bay": (0.0, -math.pi / 2), "kerb": (0.0, 0.0)}


def reversing_rows(seeds, ompl):
    """``plan(method="ours", min_turn_radius=1, reverse=True)`` on the reversing scenes with
    ``seeds`` seeds: drivable, median plan time, median length (gear changes and backward length
    of the median plan); the forward-only plan's verdict; with ``ompl``, RRT* on OMPL's
    Reeds–Shepp space (1 s, simplified) from the same poses, ``seeds`` runs, and ours ÷ its
    length (medians; OMPL minimises length, so ours is also given with reverse_penalty 1)."""
    lines = [
        "| scene | forward only: drivable | reverse: drivable | plan ms, median | length, median |"
        " gear changes | backward length |"
        + (
            " length, penalty 1 | OMPL RS RRT* 1 s: found, length median (min–max) |"
            " ours ÷ OMPL (penalty 2 / 1) |"
            if ompl
            else ""
        ),
        "|---|---|---|---|---|---|---|" + ("---|---|---|" if ompl else ""),
    ]
    rows = []
    for name, (sh, gh) in REVERSING.items():
        sc = gapath_rs.load_scenario(gapath_rs.examples.path(f"{name}.json"))
        drive = dict(min_turn_radius=1.0, start_heading=sh, goal_heading=gh)
        fwd = gapath_rs.plan(sc, method="ours", seed=0, **drive).smooth
        times, found, level = [], [], []
        for seed in range(seeds):
            t0 = time.perf_counter()
            r = gapath_rs.plan(sc, method="ours", seed=seed, reverse=True, **drive)
            times.append(time.perf_counter() - t0)
            found.append(r.smooth)
            if ompl:
                flat = gapath_rs.plan(
                    sc, method="ours", seed=seed, reverse=True, reverse_penalty=1.0, **drive
                ).smooth
                level.append(flat.length if flat.drivable else math.inf)
        driven = sorted((s for s in found if s.drivable), key=lambda s: s.length)
        mid = driven[(len(driven) - 1) // 2] if driven else None
        row = dict(
            scene=name,
            forward_drivable=fwd.drivable,
            drivable=len(driven),
            runs=seeds,
            plan_s=times,
            lengths=[s.length if s.drivable else None for s in found],
            length=None if mid is None else statistics.median(s.length for s in driven),
            gear_changes=None if mid is None else mid.gear_changes,
            reverse_length=None if mid is None else mid.reverse_length,
        )
        line = (
            f"| {name} | {fwd.drivable} | {row['drivable']}/{seeds} |"
            f" {1e3 * statistics.median(times):.1f} |"
            + (
                " - | - | - |"
                if mid is None
                else f" {row['length']:.3f} | {mid.gear_changes} | {mid.reverse_length:.3f} |"
            )
        )
        if ompl:
            runs = [run_ompl(sc, 1.0, sh, gh, "reeds_shepp") for _ in range(seeds)]
            got = [o["ompl_length"] for o in runs if o["ompl_found"]]
            row.update(
                ompl_found=len(got),
                ompl_lengths=got,
                ompl_length=statistics.median(got) if got else None,
                ompl_blocked_states=sum(o.get("ompl_blocked_states", 0) for o in runs),
                length_penalty_1=statistics.median(level),
            )
            if got and mid is not None:
                line += (
                    f" {row['length_penalty_1']:.3f} | {len(got)}/{seeds}"
                    f" ({row['ompl_blocked_states']} states blocked),"
                    f" {row['ompl_length']:.3f} ({min(got):.3f}–{max(got):.3f}) |"
                    f" {row['length'] / row['ompl_length']:.4f} /"
                    f" {row['length_penalty_1'] / row['ompl_length']:.4f} |"
                )
            else:
                line += f" - | {len(got)}/{seeds} | - |"
        rows.append(row)
        lines.append(line)
    print("\n".join(lines))
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--families", default="paper,cluttered,polygons")
    ap.add_argument("--random", type=int, default=10000, help="random smoothings (default 10000)")
    ap.add_argument("--ompl", action="store_true", help="add OMPL's Dubins RRT* (1 s per scenario)")
    ap.add_argument("--json", help="write the figures here")
    ap.add_argument(
        "--reversing",
        type=int,
        default=0,
        metavar="SEEDS",
        help="add the reversing scenes (examples/bay.json, kerb.json), SEEDS plans each",
    )
    ap.add_argument(
        "--footprints",
        type=int,
        default=0,
        metavar="N",
        help="add N random footprint motions judged by shapely, and the depot with a rectangle",
    )
    ap.add_argument(
        "--depot",
        type=int,
        default=0,
        metavar="SEEDS",
        help="add the depot map, SEEDS plans a pair",
    )
    args = ap.parse_args(argv)
    extra = {}
    if args.reversing:
        extra["reversing"] = reversing_rows(args.reversing, args.ompl)
    if args.footprints:
        extra["footprint_cases"] = footprint_cases(args.footprints)
        # A 0.6 x 0.4 m robot, its rear axle 0.2 m in: the 0.2 m disc fits inside it.
        car = gapath_rs.Footprint.rect(0.6, 0.4, 0.2)
        extra["depot_footprint"] = depot_rows(max(args.depot, 1), footprint=car)
    if args.depot:
        depot = depot_rows(args.depot)
    if not args.families:
        if args.json:
            Path(args.json).write_text(json.dumps(extra, indent=1))
        return
    rows = []
    for fam in args.families.split(","):
        rows += family_rows(fam, args.ompl)
    out = [
        "| family | scenarios | smooth ours: drivable, median ms, length ÷ polyline | plan R: drivable,"
        " median ms | plan R + headings: drivable, median ms"
        + (
            " | OMPL RRT* 1 s: found (of which through an obstacle at dense states), ours ÷ OMPL"
            " length, median (max)"
            if args.ompl
            else ""
        )
        + " |",
        "|---|---|---|---|---|" + ("---|" if args.ompl else ""),
    ]
    for fam in args.families.split(","):
        rs = [r for r in rows if r["family"] == fam]
        med = statistics.median
        line = (
            f"| {fam} | {len(rs)} | {sum(r['smooth_drivable'] for r in rs)}/{len(rs)},"
            f" {1e3 * med(r['smooth_s'] for r in rs):.2f},"
            f" {med(r['smooth_length'] / r['polyline'] for r in rs):.4f}"
            f" | {sum(r['plan_drivable'] for r in rs)}/{len(rs)}, {1e3 * med(r['plan_s'] for r in rs):.1f}"
            f" | {sum(r['heading_drivable'] for r in rs)}/{len(rs)},"
            f" {1e3 * med(r['heading_s'] for r in rs):.1f}"
        )
        if args.ompl:
            both = [r for r in rs if r["ompl_found"] and r["heading_drivable"]]
            ratio = [r["heading_length"] / r["ompl_length"] for r in both]
            bad = sum(r.get("ompl_blocked_states", 0) > 0 for r in rs)
            line += (
                f" | {sum(r['ompl_found'] for r in rs)}/{len(rs)} ({bad} through an obstacle),"
                f" {med(ratio):.4f} ({max(ratio):.4f})"
                if ratio
                else " | -"
            )
        out.append(line + " |")
    print("\n".join(out))
    summary = {"rows": rows, "depot": depot if args.depot else [], **extra}
    if args.random:
        c = random_smoothings(args.random)
        summary["random"] = c
        print(
            f"\nrandom smoothings: {c['runs']} ({c['feasible']} feasible, {c['drivable']} drivable),"
            f" median {c['median_ms']:.3f} ms; violations by shapely's samples: clearance {c['near']},"
            f" radius below R {c['radius']}, G1 joints {c['joints']}"
        )
    if args.json:
        Path(args.json).write_text(json.dumps(summary, indent=1))


if __name__ == "__main__":
    main()
