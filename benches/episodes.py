"""Moving obstacles, in time: today's space-only replanner against planning in time, on seeded
episodes, each judged against a brute-force space-time oracle.

    python benches/episodes.py [--episodes 1000] [--jobs 2] [--json docs/episodes.json]

Episodes (seeded): a shared paper or cluttered scenario with a robot of radius 2.5 at 40 units/s
(dt 0.1 s), and 1-5 squares (side 20-40) crossing the straight line start -> goal at random points
and times (within 2 s of when the robot would be there) and speeds (0.3-1 x the robot's), and, in
3 of 10 episodes, a door: a 40 x 40 square on that line that appears at a random time.

Oracle: the earliest arrival T* on a space-time lattice (cells of 1.25% of the side, the robot moving
to any cell within 4 cells or staying, in steps of 4 cells' travel time), every move checked
against the static obstacles (the planner's exact segment test) and against every moving square by
the exact swept test (the segment in the square's frame), the start and goal joined to their
nearest cells. The lattice's directions make T* up to about 5% longer than the true optimum, so
T / T* below 1 is possible; T / T_lb uses the true lower bound T_lb = exact shortest length /
speed (the static roadmap, moving obstacles ignored).

Variants: "space-only" is simulate(method="ours", timed=False) (replanning against the obstacles now
and where they will be over the look-ahead window); "timed" is simulate(method="ours",
timed=True). Reported per variant: episodes reached among those the oracle solves, collisions,
median and p90 of T / T* and T / T_lb, replans and route switches per episode, and the median
replanning latency.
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
SPEED = 40.0
RADIUS = 2.5
DT = 0.1
CELL_REL = 0.0125
REACH = 4


def episode(k, files):
    """Episode k: (scenario with movers, its static scenario); None when it is degenerate."""
    rng = np.random.default_rng(k)
    sc = gapath_rs.load_scenario(files[int(rng.integers(len(files)))])
    sc = sc.replace(robot_radius=RADIUS)
    env = CORE.environment(sc)
    if not (env.point_free(sc.start) and env.point_free(sc.goal)):
        return None
    s, g = np.array(sc.start), np.array(sc.goal)
    line = g - s
    length = float(np.hypot(*line))
    normal = np.array([-line[1], line[0]]) / length
    movers = []
    for _ in range(int(rng.integers(1, 6))):
        side = float(rng.uniform(20, 40))
        u = float(rng.uniform(0.2, 0.8))
        c = s + u * line
        tc = u * length / SPEED + float(rng.uniform(-2, 2))
        ang = float(rng.uniform(-math.pi / 6, math.pi / 6))
        d = normal * (1 if rng.random() < 0.5 else -1)
        d = np.array(
            [
                d[0] * math.cos(ang) - d[1] * math.sin(ang),
                d[0] * math.sin(ang) + d[1] * math.cos(ang),
            ]
        )
        w = d * float(rng.uniform(0.3, 1.0)) * SPEED
        p0 = c - w * tc
        movers.append(
            gapath_rs.Rect(
                tuple(p0 - side / 2), tuple(p0 + side / 2), velocity=(float(w[0]), float(w[1]))
            )
        )
    if rng.random() < 0.3:
        u = float(rng.uniform(0.3, 0.7))
        c = s + u * line
        ta = float(rng.uniform(0.3, 0.7)) * length / SPEED
        movers.append(gapath_rs.Rect(tuple(c - 20), tuple(c + 20), appears_at=ta))
    dyn = sc.replace(obstacles=sc.obstacles + tuple(movers))
    now = CORE.environment(dyn.at_time(0.0))
    if not (now.point_free(sc.start) and now.point_free(sc.goal)):
        return None
    # The goal must not be covered later either (the robot would have nowhere to stop).
    for t in np.arange(0.0, 40.0, 0.5):
        if not CORE.environment(dyn.at_time(float(t))).point_free(sc.goal):
            return None
    return dyn, sc


def seg_rect_distance(ax, ay, bx, by, lo, hi):
    """Distance between segments (a, b) (arrays) and the rectangle [lo, hi] (0 when they meet)."""
    # Clip each segment to the rectangle (Liang-Barsky): met when the clipped range is non-empty.
    dx, dy = bx - ax, by - ay
    t0 = np.zeros_like(ax)
    t1 = np.ones_like(ax)
    for p, q in ((-dx, ax - lo[0]), (dx, hi[0] - ax), (-dy, ay - lo[1]), (dy, hi[1] - ay)):
        with np.errstate(divide="ignore", invalid="ignore"):
            r = q / p
        par = p == 0
        out = par & (q < 0)
        t0 = np.where(out, 2.0, t0)
        t0 = np.where(~par & (p < 0), np.maximum(t0, r), t0)
        t1 = np.where(~par & (p > 0), np.minimum(t1, r), t1)
    meets = t0 <= t1

    def point_rect(px, py):
        ex = np.maximum(np.maximum(lo[0] - px, px - hi[0]), 0.0)
        ey = np.maximum(np.maximum(lo[1] - py, py - hi[1]), 0.0)
        return np.hypot(ex, ey)

    def point_seg(px, py):
        l2 = dx * dx + dy * dy
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(l2 > 0, ((px - ax) * dx + (py - ay) * dy) / l2, 0.0)
        t = np.clip(t, 0.0, 1.0)
        return np.hypot(ax + t * dx - px, ay + t * dy - py)

    d = np.minimum(point_rect(ax, ay), point_rect(bx, by))
    for cx, cy in ((lo[0], lo[1]), (hi[0], lo[1]), (hi[0], hi[1]), (lo[0], hi[1])):
        d = np.minimum(d, point_seg(cx, cy))
    return np.where(meets, 0.0, d)


_STATIC = {}


def static_edges(sc):
    """Per offset, the cells whose move by it is free of the static obstacles (cached per map)."""
    key = sc.name
    if key in _STATIC:
        return _STATIC[key]
    env = CORE.environment(sc)
    x0, y0, x1, y1 = sc.bounds
    h = CELL_REL * min(x1 - x0, y1 - y0)
    nx, ny = int((x1 - x0) / h), int((y1 - y0) / h)
    xs = x0 + (np.arange(nx) + 0.5) * h
    ys = y0 + (np.arange(ny) + 0.5) * h
    offsets = [
        (i, j)
        for i in range(-REACH, REACH + 1)
        for j in range(-REACH, REACH + 1)
        if i * i + j * j <= REACH * REACH
    ]
    free = {}
    for o in offsets:
        m = np.zeros((nx, ny), dtype=bool)
        for a in range(nx):
            b_ = a + o[0]
            if not 0 <= b_ < nx:
                continue
            for c in range(ny):
                d = c + o[1]
                if 0 <= d < ny:
                    m[a, c] = env.segment_free((xs[a], ys[c]), (xs[b_], ys[d]))
        free[o] = m
    _STATIC[key] = (h, xs, ys, offsets, free)
    return _STATIC[key]


def oracle(dyn, sc, t_max):
    """The lattice's earliest arrival (seconds) from start to goal among the movers, or inf."""
    h, xs, ys, offsets, free = static_edges(sc)
    nx, ny = len(xs), len(ys)
    tau = REACH * h / SPEED
    movers = [o for o in dyn.obstacles if o.moving]

    def cell(p):
        return (
            int(np.clip(np.floor((p[0] - sc.bounds[0]) / h), 0, nx - 1)),
            int(np.clip(np.floor((p[1] - sc.bounds[1]) / h), 0, ny - 1)),
        )

    (si, sj), (gi, gj) = cell(sc.start), cell(sc.goal)
    lead = math.dist(sc.start, (xs[si], ys[sj])) / SPEED
    tail = math.dist(sc.goal, (xs[gi], ys[gj])) / SPEED
    OFFS = np.array(offsets)
    F = np.stack([free[tuple(o)] for o in offsets])  # (offset, i, j)
    reach = np.zeros((nx, ny), dtype=bool)
    reach[si, sj] = True
    for k in range(int(t_max / tau) + 1):
        if reach[gi, gj]:
            return lead + k * tau + tail
        t = lead + k * tau
        ci, cj = np.nonzero(reach)
        # Every (cell, offset) pair at once: the static test, then each square near it.
        oi = np.broadcast_to(np.arange(len(OFFS))[None, :], (len(ci), len(OFFS))).ravel()
        ii = np.repeat(ci, len(OFFS))
        jj = np.repeat(cj, len(OFFS))
        ok = F[oi, ii, jj]
        oi, ii, jj = oi[ok], ii[ok], jj[ok]
        ax, ay = xs[ii], ys[jj]
        bx, by = ax + OFFS[oi, 0] * h, ay + OFFS[oi, 1] * h
        good = np.ones(len(ax), dtype=bool)
        for m in movers:
            if not (m.present(t) or m.present(t + tau)) and not (
                m.appears_at is not None and t <= m.appears_at <= t + tau
            ):
                continue
            w = np.array(m.velocity)
            lo, hi = np.array(m.min), np.array(m.max)
            # Only moves starting near where the square is during the step can meet it.
            pad = REACH * h + RADIUS
            blo = np.minimum(lo + w * t, lo + w * (t + tau)) - pad
            bhi = np.maximum(hi + w * t, hi + w * (t + tau)) + pad
            near = np.nonzero((ax >= blo[0]) & (ax <= bhi[0]) & (ay >= blo[1]) & (ay <= bhi[1]))[0]
            if len(near) == 0:
                continue
            d = seg_rect_distance(
                ax[near] - w[0] * t,
                ay[near] - w[1] * t,
                bx[near] - w[0] * (t + tau),
                by[near] - w[1] * (t + tau),
                lo,
                hi,
            )
            good[near] &= d >= RADIUS
        reach = np.zeros_like(reach)
        reach[ii[good] + OFFS[oi[good], 0], jj[good] + OFFS[oi[good], 1]] = True
        if not reach.any():
            return math.inf
    return math.inf


def run_one(k, files):
    made = episode(k, files)
    if made is None:
        return None
    dyn, sc = made
    shortest = gapath_rs.roadmap_path(sc)
    lb = (
        float(np.sum(np.hypot(*np.diff(shortest, axis=0).T))) / SPEED
        if shortest is not None
        else math.inf
    )
    horizon = 3 * lb + 10.0  # a run still going then has failed
    t0 = time.perf_counter()
    star = oracle(dyn, sc, horizon)
    oracle_s = time.perf_counter() - t0
    row = dict(
        episode=k,
        scenario=sc.name,
        movers=sum(o.moving for o in dyn.obstacles),
        t_star=star,
        t_lb=lb,
        oracle_s=oracle_s,
    )
    for name, timed in (("space", False), ("timed", True)):
        r = gapath_rs.simulate(dyn, speed=SPEED, dt=DT, horizon=horizon, method="ours", timed=timed)
        row[name] = dict(
            status=r.status,
            time=r.final_time,
            collided=r.collided,
            replans=len(r.replans),
            switches=r.route_switches if timed else _switches(r, sc),
            latency=[p["latency_s"] for p in r.replans],
        )
    return row


def _switches(r, sc):
    """Route switches of a space-only run: replans whose path is far (1% of the diagonal) from the
    rest of the previous one (the same measure as the timed planner's)."""
    from gapath_rs.simulation import _route_distance

    x0, y0, x1, y1 = sc.bounds
    diag = math.hypot(x1 - x0, y1 - y0)
    n, prev = 0, None
    for p in r.replans:
        if p["path"] is None:
            continue
        cur = [tuple(q) for q in p["path"]]
        if prev is not None:
            here = cur[0]
            rest = [here] + [q for q in prev if math.dist(q, here) > 0]
            if _route_distance(rest, cur) > 0.01 * diag:
                n += 1
        prev = cur
    return n


def _work(args):
    k, files = args
    return run_one(k, files)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=1000, help="episodes (default 1000)")
    ap.add_argument("--jobs", type=int, default=2, help="worker processes (default 2)")
    ap.add_argument("--json", help="write every episode's figures here")
    args = ap.parse_args(argv)
    files = sorted(SCENARIOS.glob("paper_*.json")) + sorted(SCENARIOS.glob("cluttered_*.json"))
    rows = []
    tasks = [(k, files) for k in range(args.episodes)]
    if args.jobs > 1:
        import multiprocessing as mp

        with mp.get_context("spawn").Pool(args.jobs) as pool:
            for i, row in enumerate(pool.imap(_work, tasks, chunksize=4)):
                rows.append(row)
                progress("episodes", i + 1, len(tasks))
    else:
        for i, t in enumerate(tasks):
            rows.append(_work(t))
            progress("episodes", i + 1, len(tasks))
    rows = [r for r in rows if r is not None]
    print(table(rows))
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))


def _pct(xs, q):
    return float(np.percentile(xs, q)) if xs else math.nan


def table(rows):
    solvable = [r for r in rows if math.isfinite(r["t_star"])]
    out = [
        f"{len(rows)} episodes, {len(solvable)} solved by the oracle",
        "",
        "| planner | reached (of the oracle's) | collisions | T / T*, median (p90) | T / T_lb, median (p90) |"
        " replans per episode, median | route switches, median (p99) | latency ms, median |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, label in (
        ("space", "space-only replanner (today)"),
        ("timed", "timed (`timed=True`)"),
    ):
        ok = [r for r in solvable if r[name]["status"] == "reached"]
        ratio = [r[name]["time"] / r["t_star"] for r in ok]
        lbr = [r[name]["time"] / r["t_lb"] for r in ok]
        sw = [r[name]["switches"] for r in rows]
        lat = [x for r in rows for x in r[name]["latency"]]
        out.append(
            f"| {label} | {len(ok)}/{len(solvable)} ({100 * len(ok) / max(len(solvable), 1):.1f}%)"
            f" | {sum(r[name]['collided'] for r in rows)}"
            f" | {statistics.median(ratio):.3f} ({_pct(ratio, 90):.3f})"
            f" | {statistics.median(lbr):.3f} ({_pct(lbr, 90):.3f})"
            f" | {statistics.median(r[name]['replans'] for r in rows):g}"
            f" | {statistics.median(sw):g} ({_pct(sw, 99):g})"
            f" | {1e3 * statistics.median(lat):.2f} |"
        )
    return "\n".join(out)


if __name__ == "__main__":
    main()
