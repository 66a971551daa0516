"""Planning in time against the time-optimal record, TO-AA-SIPP, on its own setting.

The setting (Yakovlev & Andreychuk, ICAPS 2021, and its public code ``PathPlanning/TO-AA-SIPP``):
a disc agent of radius 0.5 at speed 1 on a grid whose blocked cells are unit squares centred on
integer points, among disc obstacles of radius 0.5 at speed 1 that follow known polylines between
cell centres and stay at their goals. Waiting is allowed; touching is not a collision.

Instances (stated, not TO-AA-SIPP's own files, which its repository keeps as Git LFS objects):
random ``--size``² maps with ``--density`` blocked cells, each mover on the any-angle path of a
disc of radius 0.5 between two random free cell centres (8-connected A* on the cells, then
string-pulled wherever the disc keeps clear of every blocked square), the agent between two
other random free cells at least half the map's side apart. Everything is drawn from ``--seed``.

Both planners get the same instance: TO-AA-SIPP as its XML (one file per instance, its
time-optimal mode, a perfect heuristic, as in its paper), ``gapath_rs`` as a scenario whose movers
are ``Circle(..., trajectory=...)``. Every returned trajectory of both is judged here, by code
of neither: a closed-form closest approach between each robot piece (leg or wait) and each mover
piece, and the disc's distance to every blocked square (shapely). TO-AA-SIPP writes its times as
32-bit floats, so its trajectories are judged to 1e-5.

Building TO-AA-SIPP (nothing of it is committed): fetch ``github.com/PathPlanning/TO-AA-SIPP``,
install the boost headers (Debian: ``apt-get install libboost-dev``), then

    python benches/sipp.py --build PATH/TO/TO-AA-SIPP   # writes PATH/TO/TO-AA-SIPP/to-aa-sipp

which compiles its sources with g++ and a stand-in for the Windows timer it uses (``windows.h``
below, on a steady clock; its own Linux branch does not compile). Then

    python benches/sipp.py --tosipp PATH/TO/TO-AA-SIPP/to-aa-sipp --movers 32,64 --instances 20

Without ``--tosipp`` it runs gapath_rs alone on the same instances and judges it.
"""

from __future__ import annotations

import argparse
import heapq
import json
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
from typing import Dict, List, Optional, Sequence, Tuple

import gapath_rs
import numpy as np
from shapely import STRtree
from shapely.geometry import LineString, Point, box

RADIUS = 0.5  # the agent's and every mover's (TO-AA-SIPP's hard-coded 0.5 + 0.5)
SPEED = 1.0

WINDOWS_H = """// Stand-in for the Windows timer TO-AA-SIPP uses (QueryPerformanceCounter), on a steady clock.
#pragma once
#include <chrono>
typedef union { long long QuadPart; } LARGE_INTEGER;
inline bool QueryPerformanceCounter(LARGE_INTEGER* x) {
    x->QuadPart = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::steady_clock::now().time_since_epoch()).count();
    return true;
}
inline bool QueryPerformanceFrequency(LARGE_INTEGER* x) { x->QuadPart = 1000000000LL; return true; }
"""

Cell = Tuple[int, int]  # (x, y) = (column, row)


class Grid:
    """Blocked cells of a map (True: blocked), cell (x, y) the unit square centred on (x, y)."""

    def __init__(self, blocked: np.ndarray) -> None:
        self.blocked = blocked
        self.h, self.w = blocked.shape
        self.squares = [
            box(x - 0.5, y - 0.5, x + 0.5, y + 0.5) for y, x in zip(*np.nonzero(blocked))
        ]
        self.tree = STRtree(self.squares)

    def free(self, c: Cell) -> bool:
        x, y = c
        return 0 <= x < self.w and 0 <= y < self.h and not self.blocked[y, x]

    def clearance(self, a: Sequence[float], b: Sequence[float]) -> float:
        """The least distance from the segment a-b to a blocked square or the map's border."""
        seg = LineString([a, b]) if tuple(a) != tuple(b) else Point(a)
        near = self.tree.query(seg.buffer(RADIUS + 1.0))
        d = min((seg.distance(self.squares[i]) for i in near), default=math.inf)
        lo_x, lo_y, hi_x, hi_y = seg.bounds
        border = min(lo_x + 0.5, lo_y + 0.5, self.w - 0.5 - hi_x, self.h - 0.5 - hi_y)
        return min(d, border)

    def sees(self, a: Cell, b: Cell) -> bool:
        return self.clearance(a, b) >= RADIUS - 1e-9


def astar(g: Grid, a: Cell, b: Cell) -> Optional[List[Cell]]:
    """An 8-connected shortest path of cells (no corner cutting), or None."""
    dist = {a: 0.0}
    parent: Dict[Cell, Cell] = {}
    heap = [(math.dist(a, b), a)]
    while heap:
        _, c = heapq.heappop(heap)
        if c == b:
            out = [c]
            while c in parent:
                c = parent[c]
                out.append(c)
            return out[::-1]
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                n = (c[0] + dx, c[1] + dy)
                if n == c or not g.free(n):
                    continue
                if dx and dy and not (g.free((c[0] + dx, c[1])) and g.free((c[0], c[1] + dy))):
                    continue
                nd = dist[c] + math.hypot(dx, dy)
                if nd < dist.get(n, math.inf):
                    dist[n], parent[n] = nd, c
                    heapq.heappush(heap, (nd + math.dist(n, b), n))
    return None


def pulled(g: Grid, cells: List[Cell]) -> List[Cell]:
    """The path string-pulled: from each kept cell, the farthest later cell the disc sees."""
    out = [cells[0]]
    i = 0
    while i < len(cells) - 1:
        j = len(cells) - 1
        while j > i + 1 and not g.sees(cells[i], cells[j]):
            j -= 1
        out.append(cells[j])
        i = j
    return out


def instance(
    rng: np.random.Generator,
    size: int,
    density: float,
    n_movers: int,
    fixed: Optional[np.ndarray] = None,
):
    """A map (``fixed``'s blocked cells, or a random one), the agent's start and goal, and the
    movers' polylines (cells), or None when the draw gives no room for them."""
    blocked = fixed if fixed is not None else rng.random((size, size)) < density
    size = max(blocked.shape)
    g = Grid(blocked)
    free = [(int(x), int(y)) for y, x in zip(*np.nonzero(~blocked))]
    order = rng.permutation(len(free))
    ends = [free[k] for k in order]
    used: List[Cell] = []

    def far(c: Cell) -> bool:  # ends of different discs never overlap
        return all(math.dist(c, u) >= 2 * RADIUS for u in used)

    movers = []
    agent = None
    k = 0
    while (len(movers) < n_movers or agent is None) and k + 1 < len(ends):
        a, b = ends[k], ends[k + 1]
        k += 2
        if a == b or not (far(a) and far(b)):
            continue
        if agent is None and math.dist(a, b) < size / 2:  # the agent crosses half the map at least
            continue
        cells = astar(g, a, b)
        if cells is None:
            continue
        used += [a, b]
        if agent is None:
            agent = (a, b)
        else:
            movers.append(pulled(g, cells))
    if agent is None or len(movers) < n_movers:
        return None
    return {"grid": g, "agent": agent, "movers": movers}


def rows_of(path: List[Cell]) -> List[Tuple[float, float, float]]:
    """(t, x, y) rows of a mover driving its polyline from t = 0 at SPEED."""
    rows, t = [(0.0, float(path[0][0]), float(path[0][1]))], 0.0
    for a, b in zip(path, path[1:]):
        t += math.dist(a, b) / SPEED
        rows.append((t, float(b[0]), float(b[1])))
    return rows


def write_xml(inst, path: str, time_limit: float, optimal: bool = True) -> None:
    """The instance as TO-AA-SIPP's all-in-one XML: its time-optimal mode, or (``optimal``
    False) the greedy AA-SIPP it improves on."""
    g = inst["grid"]
    root = ET.Element("root")
    grid = ET.SubElement(ET.SubElement(root, "map"), "grid", width=str(g.w), height=str(g.h))
    for y in range(g.h):
        ET.SubElement(grid, "row").text = " ".join("1" if v else "0" for v in g.blocked[y])
    agents = ET.SubElement(root, "agents", number="1")
    ET.SubElement(
        agents, "defaultparameters", size=str(RADIUS), movespeed=str(SPEED), rotationspeed="1"
    )
    (sx, sy), (gx, gy) = inst["agent"]
    ET.SubElement(
        agents,
        "agent",
        id="0",
        **{"start.x": str(sx), "start.y": str(sy)},
        **{"goal.x": str(gx), "goal.y": str(gy)},
    )
    alg = ET.SubElement(root, "algorithm")
    for tag, text in [
        ("use_toaasipp", "true" if optimal else "false"), ("use_perfecth", "true"), ("allowanyangle", "true"),
        ("connectedness", "5"), ("startsafeinterval", "0"), ("timelimit", str(time_limit)),
        ("prioritization", "fifo"), ("rescheduling", "no"), ("planforturns", "false"),
        ("waitbeforemove", "0"), ("inflatecollisionintervals", "0"),
    ]:  # fmt: skip
        ET.SubElement(alg, tag).text = text
    options = ET.SubElement(root, "options")
    ET.SubElement(options, "loglevel").text = "1"
    for tag in ("logpath", "logfilename"):  # read unconditionally: present, empty
        ET.SubElement(options, tag)
    dyn = ET.SubElement(root, "dynamicobstacles")
    ET.SubElement(dyn, "defaultparameters", size=str(RADIUS))
    for i, m in enumerate(inst["movers"]):
        ob = ET.SubElement(dyn, "obstacle", id=str(i), size=str(RADIUS))
        for a, b in zip(m, m[1:]) if len(m) > 1 else [(m[0], m[0])]:
            ET.SubElement(
                ob,
                "section",
                **{"start.x": str(a[0]), "start.y": str(a[1])},
                **{"goal.x": str(b[0]), "goal.y": str(b[1])},
                duration=repr(math.dist(a, b) / SPEED),
            )
    ET.ElementTree(root).write(path)


def run_tosipp(binary: str, xml: str, timeout: float):
    """(found, its own runtime in s, schedule (path, arrive, depart) or None)."""
    try:
        out = subprocess.run(
            [binary, xml], capture_output=True, text=True, timeout=timeout, check=False
        ).stdout
    except subprocess.TimeoutExpired:
        return False, timeout, None
    m = re.search(r"Runtime: ([-+0-9.eE]+)", out)
    runtime = float(m.group(1)) if m else math.nan
    log = xml[:-4] + "_log.xml"
    if not os.path.exists(log):
        return False, runtime, None
    path_el = ET.parse(log).getroot().find("log/agent/path")
    if path_el is None or path_el.get("pathfound") != "true":
        return False, runtime, None
    pts, arrive, depart = [], [], []
    for sec in path_el.findall("section"):
        a = (float(sec.get("start.x")), float(sec.get("start.y")))
        b = (float(sec.get("goal.x")), float(sec.get("goal.y")))
        end = float(sec.get("g-value"))
        move = math.dist(a, b) / SPEED
        if not pts:
            pts, arrive = [a], [0.0]
        depart.append(end - move)  # SIPP waits at a section's start, then moves
        pts.append(b)
        arrive.append(end)
    depart.append(arrive[-1])
    return True, runtime, (np.array(pts), np.array(arrive), np.array(depart))


def scenario_of(inst, radius: float = RADIUS) -> gapath_rs.Scenario:
    """The instance for gapath_rs: the map as its merged rectangles (``maps.from_array``, cell
    (x, y) the unit square centred on (x, y)) and each mover a disc on its trajectory."""
    from gapath_rs import maps

    g = inst["grid"]
    grid_map = maps.from_array(g.blocked, origin=(-0.5, -0.5), first_row="bottom")
    (s, t) = inst["agent"]
    sc = grid_map.scenario(s, t, robot_radius=radius)
    movers = [gapath_rs.Circle(m[0], RADIUS, trajectory=rows_of(m)) for m in inst["movers"]]
    return sc.replace(obstacles=tuple(sc.obstacles) + tuple(movers))


def run_ours(inst, time_limit: float, seed: int, radius: float):
    """(found, wall time in s, schedule or None, status)."""
    sc = scenario_of(inst, radius)
    t0 = time.perf_counter()
    # Arrival alone, as TO-AA-SIPP: no smoothness term and no preferred clearance (a map's
    # default is nav2's inflation band), both of which the GA would trade arrival for.
    res = gapath_rs.plan(
        sc,
        method="ours",
        seed=seed,
        timed=True,
        max_speed=SPEED,
        time_limit_s=time_limit,
        preferred_clearance=0.0,
        weights=(1.0, 0.0, 10.0, 1.0),
        stay_at_goal=True,  # TO-AA-SIPP's task: the agent stays at its goal
    )
    wall = time.perf_counter() - t0
    s = res.schedule
    if not res.feasible or s is None:
        return False, wall, None, res.status
    return True, wall, (s.path, s.arrive, s.depart), res.status


def run_earliest(inst, time_limit: float, radius: float, corners: bool = True):
    """``gapath_rs.earliest_path`` through every free cell centre (the points TO-AA-SIPP may
    turn and wait at) and with ``corners`` the roadmap's corners too: (found, wall time in s,
    schedule or None, status)."""
    sc = scenario_of(inst, radius)
    g = inst["grid"]
    centres = np.array([(x, y) for y, x in zip(*np.nonzero(~g.blocked))], float)
    t0 = time.perf_counter()
    try:
        s = gapath_rs.earliest_path(
            sc,
            speed=SPEED,
            extra=centres,
            corners=corners,
            time_limit_s=time_limit,
            stay_at_goal=True,
        )
    except TimeoutError:
        return False, time.perf_counter() - t0, None, "time_limit"
    wall = time.perf_counter() - t0
    if s is None:
        return False, wall, None, "no_path"
    return True, wall, (s.path, s.arrive, s.depart), "found"


def pieces_of(schedule):
    """(t_from, t_to, position at t_from, velocity) of a schedule's waits and legs."""
    path, arrive, depart = schedule
    out = []
    for i in range(len(path)):
        if depart[i] > arrive[i]:
            out.append((arrive[i], depart[i], np.asarray(path[i], float), np.zeros(2)))
        if i + 1 < len(path):
            span = arrive[i + 1] - depart[i]
            v = (np.asarray(path[i + 1]) - path[i]) / span if span > 0 else np.zeros(2)
            out.append((depart[i], arrive[i + 1], np.asarray(path[i], float), v))
    return out


def closest(p, q) -> float:
    lo, hi = max(p[0], q[0]), min(p[1], q[1])
    if lo > hi:
        return math.inf

    def at(m, t):
        return m[2] if not m[3].any() else m[2] + m[3] * (t - m[0])

    d0, w = at(p, lo) - at(q, lo), p[3] - q[3]
    ww = float(w @ w)
    s = 0.0 if ww == 0.0 else min(max(-float(d0 @ w) / ww, 0.0), hi - lo)
    return float(np.hypot(*(d0 + w * s)))


def judge(inst, schedule, radius: float = RADIUS) -> Tuple[float, float]:
    """(least gap to a mover, least gap to a blocked square or the border), both minus the radii
    (the agent's ``radius``, each mover's RADIUS; negative: a collision), over the schedule and
    the agent standing at its goal for 1 s more."""
    horizon = float(schedule[1][-1]) + 1.0
    robot = pieces_of(schedule) + [
        (float(schedule[1][-1]), horizon, np.asarray(schedule[0][-1], float), np.zeros(2))
    ]
    movers = []
    for m in inst["movers"]:
        rows = rows_of(m)
        for (ta, xa, ya), (tb, xb, yb) in zip(rows, rows[1:]):
            v = np.array([(xb - xa) / (tb - ta), (yb - ya) / (tb - ta)])
            movers.append((ta, tb, np.array([xa, ya]), v))
        end = rows[-1]
        movers.append((end[0], horizon, np.array(end[1:]), np.zeros(2)))
        movers.append((-math.inf, 0.0, np.array(rows[0][1:]), np.zeros(2)))
    need = radius + RADIUS
    moving = min((closest(p, q) - need for p in robot for q in movers), default=math.inf)
    path = schedule[0]
    static = min(inst["grid"].clearance(a, b) for a, b in zip(path, path[1:])) - radius
    return moving, static


def build(folder: str) -> str:
    """Compile TO-AA-SIPP's sources in ``folder`` with the timer stand-in: the binary's path."""
    shim = os.path.join(folder, "linux_shim")
    os.makedirs(shim, exist_ok=True)
    with open(os.path.join(shim, "windows.h"), "w") as f:
        f.write(WINDOWS_H)
    sources = sorted(os.path.join(folder, n) for n in os.listdir(folder) if n.endswith(".cpp"))
    binary = os.path.join(folder, "to-aa-sipp")
    cmd = ["g++", "-O2", "-std=c++14", "-w", "-U__linux__", f"-I{shim}", f"-I{folder}"]
    subprocess.run([*cmd, "-o", binary, *sources], check=True)
    return binary


def median(xs: List[float]) -> float:
    return statistics.median(xs) if xs else math.nan


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tosipp", help="the built TO-AA-SIPP binary (see --build)")
    ap.add_argument("--build", metavar="DIR", help="compile TO-AA-SIPP's sources in DIR and exit")
    ap.add_argument("--movers", default="32,64", help="mover counts, comma-separated")
    ap.add_argument("--instances", type=int, default=20, help="instances per setting")
    ap.add_argument("--size", type=int, default=32, help="map side, cells")
    ap.add_argument("--density", type=float, default=0.2, help="blocked fraction")
    ap.add_argument(
        "--map",
        help="a MovingAI .map to use instead of random ones (the DAO arena: examples/arena.map)",
    )
    ap.add_argument("--time-limit", type=float, default=10.0, help="seconds per plan, both")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument(
        "--ours-radius",
        type=float,
        default=RADIUS,
        help="the radius gapath_rs plans and is judged with (TO-AA-SIPP: always 0.5)",
    )
    ap.add_argument("--json", help="write the table and every instance's figures here")
    ap.add_argument(
        "--planners",
        default="earliest,ours",
        help="planners beside TO-AA-SIPP: earliest (earliest_path through corners and cell"
        " centres), centres (through the cell centres alone), ours (the GA in time) and/or"
        " aasipp (the greedy AA-SIPP of TO-AA-SIPP's binary; needs --tosipp)",
    )
    args = ap.parse_args(argv)
    if args.build:
        print(build(args.build))
        return 0
    rng = np.random.default_rng(args.seed)
    planners = [p for p in args.planners.split(",") if p]
    if "aasipp" in planners and not args.tosipp:
        ap.error("--planners aasipp runs TO-AA-SIPP's binary: give --tosipp")
    fixed = None
    if args.map:
        from gapath_rs import maps

        # Row y of the grid is y = row index (cell centres on integers), as TO-AA-SIPP reads it.
        fixed = maps.load_movingai_map(args.map).occupied.astype(bool)
    table: List[dict] = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in [int(v) for v in args.movers.split(",")]:
            rows = []
            while len(rows) < args.instances:
                inst = instance(rng, args.size, args.density, n, fixed)
                if inst is None:
                    continue
                row = run_all(
                    inst, args, planners, os.path.join(tmp, f"m{n}_{len(rows)}"), n, len(rows)
                )
                rows.append(row)
                print(json.dumps(row), file=sys.stderr, flush=True)
            table.extend(summary(n, rows, planners))
    print_table(table)
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"args": vars(args), "table": table}, f, indent=1)
    return 0


def run_tosipp_judged(inst, binary: str, xml: str, limit: float, optimal: bool) -> dict:
    """TO-AA-SIPP (or with ``optimal`` False its greedy AA-SIPP) on the instance, judged."""
    write_xml(inst, xml, limit, optimal)
    found, rt, sched = run_tosipp(binary, xml, limit + 5)
    out = {"found": found, "time_s": rt}
    if found:
        mg, sg = judge(inst, sched)
        out.update(arrival=float(sched[1][-1]), gap=mg, wall_gap=sg)
    return out


def run_all(inst, args, planners: List[str], stem: str, n: int, index: int) -> dict:
    """One instance's row: TO-AA-SIPP (with ``--tosipp``) and each planner, each judged."""
    row: dict = {"movers": n}
    limit, r = args.time_limit, args.ours_radius
    if args.tosipp:
        row["tosipp"] = run_tosipp_judged(inst, args.tosipp, stem + ".xml", limit, True)
    for name in planners:
        if name == "aasipp":
            row[name] = run_tosipp_judged(inst, args.tosipp, stem + "_greedy.xml", limit, False)
            continue
        if name == "ours":
            found, wall, sched, status = run_ours(inst, limit, index, r)
        else:
            found, wall, sched, status = run_earliest(inst, limit, r, name == "earliest")
        row[name] = {"found": found, "time_s": wall, "status": status}
        if found:
            mg, sg = judge(inst, sched, r)
            row[name].update(arrival=float(sched[1][-1]), gap=mg, wall_gap=sg)
    return row


def summary(n: int, rows: List[dict], planners: List[str]) -> List[dict]:
    """One line per planner of one setting: solved, arrivals against TO-AA-SIPP's, the median
    planning time (and its ratio to TO-AA-SIPP's), collisions by the judge."""
    out = []
    tosipp = "tosipp" in rows[0]
    names = (["tosipp"] if tosipp else []) + planners
    for name in names:
        runs = [r[name] for r in rows]
        # Its times are written as 32-bit floats.
        tol = 1e-5 if name in ("tosipp", "aasipp") else 1e-9
        line = {
            "movers": n,
            "planner": name,
            "instances": len(rows),
            "solved": sum(o["found"] for o in runs),
            "time_median_s": median([o["time_s"] for o in runs]),
            "collisions": sum(
                1 for o in runs if o["found"] and min(o["gap"], o["wall_gap"]) < -tol
            ),
        }
        if tosipp:
            both = [r for r in rows if r["tosipp"]["found"] and r[name]["found"]]
            ratio = [r[name]["arrival"] / r["tosipp"]["arrival"] for r in both]
            line.update(
                solved_where_tosipp=len(both),
                tosipp_solved=sum(r["tosipp"]["found"] for r in rows),
                arrival_ratio_median=median(ratio),
                arrival_ratio_max=max(ratio, default=math.nan),
                within_1pct=sum(1 for x in ratio if x <= 1.01),
                time_ratio=line["time_median_s"] / median([r["tosipp"]["time_s"] for r in rows]),
            )
        if "aasipp" in rows[0] and name != "aasipp":
            pair = [r for r in rows if r["aasipp"]["found"] and r[name]["found"]]
            line["later_than_aasipp"] = sum(
                1 for r in pair if r[name]["arrival"] > r["aasipp"]["arrival"] * (1 + 1e-6)
            )
            line["both_with_aasipp"] = len(pair)
        out.append(line)
    return out


def print_table(table: List[dict]) -> None:
    """The table, one line per setting and planner (markdown)."""
    if "tosipp_solved" in table[0]:
        greedy = any("later_than_aasipp" in t for t in table)
        print(
            "| movers | planner | solved (where TO-AA-SIPP solves) | arrival ÷ TO-AA-SIPP,"
            " median / max | within 1% | planning time, median | ÷ TO-AA-SIPP | collisions |"
            + (" later than AA-SIPP |" if greedy else "")
        )
        print("|---|---|---|---|---|---|---|---|" + ("---|" if greedy else ""))
        for t in table:
            both = t["solved_where_tosipp"]
            later = (
                f" {t['later_than_aasipp']}/{t['both_with_aasipp']} |"
                if "later_than_aasipp" in t
                else (" – |" if greedy else "")
            )
            print(
                f"| {t['movers']} | {t['planner']} | {t['solved']}/{t['instances']}"
                f" ({both}/{t['tosipp_solved']})"
                f" | {t['arrival_ratio_median']:.4f} / {t['arrival_ratio_max']:.4f}"
                f" | {t['within_1pct']}/{both} | {1e3 * t['time_median_s']:.2f} ms"
                f" | {t['time_ratio']:.2f} | {t['collisions']} |" + later
            )
    else:
        print("| movers | planner | solved | planning time, median | collisions |")
        print("|---|---|---|---|---|")
        for t in table:
            print(
                f"| {t['movers']} | {t['planner']} | {t['solved']}/{t['instances']}"
                f" | {1e3 * t['time_median_s']:.2f} ms | {t['collisions']} |"
            )


if __name__ == "__main__":
    sys.exit(main())
