"""gapath_rs beside the GPPC 2023 any-angle entries, judged by the GPPC validator, in one run:

    python benches/gppc.py [--entries DIR] [--rounds 3] [--queries N] [--maps a,b] [--json F]
    python benches/gppc.py --build DIR        # compile a fetched startkit and entries (below)
    python benches/gppc.py --write-scen       # rewrite benches/gppc_scen/ for the shared maps

What it measures, per map: every runner's solved / optimal / valid counts and its query times
(mean, median, p90 over the queries, each query's time the median of its rounds), its
preparation time, storage and peak memory; the runners run in interleaved rounds (the order
rotates each round) so the machine's noise falls on all alike. The ratios of gapath_rs to each
entry come from the same run.

- **Entries**: every folder of ``DIR/entries`` with a built ``run`` (the GPPC harness, its
  ``main.cpp`` unchanged): ``run -pre MAP`` (timed; storage = what it leaves in ``index_data``),
  then ``run -check MAP SCEN`` (its ``result.csv`` gives each query's time in ns, excluding the
  harness's own setup, and its stdout the validator's verdict on each path); peak memory is the
  child's ``ru_maxrss``.
- **gapath_rs**, in a fresh interpreter per map (peak memory is that process's): ``GridMap``
  built from the map, then the queries on the fresh map (each corner's edges found on first use:
  "fresh"), ``prepare()`` (timed), the queries again ("prepared"), and batch calls of 1 000
  queries each (the map's, repeated; a call's time / 1 000, the median of 3 calls):
  ``shortest_paths_flat``, all paths in one array ("batch", what a service calls), and
  ``shortest_paths``, one array a path ("batch, list"), then method ours on a point-robot
  ``Workspace`` of the map (its roadmap prepared; its seed and repairs from the engine) once
  per query ("ours": its paths judged like the engine's, "optimal" within 1e-9 of the best
  length, which the GA may trade for smoothness; a start on a double corner is refused by the
  GA's rectangles and counted). Times are through Python, per call, the paths' arrays made.
  A batch's time a query is a mean over the map's queries, so its ratio is to the entry's mean.
- **Judges**: every gapath_rs path goes to the GPPC validator compiled from ``DIR/startkit``
  (``validator/Anyangle_Path_Checker``, a fresh process per map: it keeps one map), and to our
  own judge of the rules (``tests/gppc_judge.py``: exact rationals). start == goal is written as
  GPPC's empty path. "optimal": within 1e-9 relative of the shortest length any runner found
  or the ``.scen`` file gives.

Maps: the shared MovingAI maps (``../shared/maps/movingai``; their GPPC ``.scen`` files, integer
corner points and exact any-angle lengths, are in ``benches/gppc_scen``), the startkit's own
``AcrosstheCape`` (its official ``.scen``) when DIR is given, and five generated here with fixed
seeds: ``random512-10`` and ``random512-30`` (cells blocked at random, many double corners),
``rooms256``, ``maze256-4``, ``warehouse320``; each of those gets 200 queries between random legal
corner points of one region, 50 of them starting on a double corner where the map has any; their
lengths are gapath_rs's (the entries' lengths check them).

Without ``--entries`` it runs gapath_rs alone, judged by our judge only.

Building the entries (nothing of theirs is committed; ``fetch`` or ``git clone`` brings them)::

    git clone https://github.com/gppc-dev/startkit-anyangle DIR/startkit
    git clone https://github.com/gppc-dev/algorithm-archive /tmp/archive
    mkdir -p DIR/entries && cp -r /tmp/archive/anyangle/2023/* DIR/entries/
    pip install cmake pybind11          # RayScan builds with cmake; the validator with pybind11
    python benches/gppc.py --build DIR  # make in startkit and its validator, compile.sh per entry
"""

import os

# numpy's OpenBLAS threads spin after numpy calls and steal a core of a small machine.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import json
import math
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
SHARED = ROOT.parent / "shared" / "maps" / "movingai"
SCEN_DIR = HERE / "gppc_scen"
SHARED_MAPS = ("arena", "maze512-32-0", "random2000-20-s2")
GENERATED = ("random512-10", "random512-30", "rooms256", "maze256-4", "warehouse320")
OPTIMAL_REL = 1e-9
ENTRY_TIMEOUT_S = 600

sys.path.insert(0, str(ROOT / "tests"))  # our own judge of the rules lives with the tests


# ---------------------------------------------------------------------------------------------
# Maps and their .scen files


def write_map(path, occ):
    h, w = occ.shape
    rows = ["".join("@" if b else "." for b in row) for row in occ]
    path.write_text(f"type octile\nheight {h}\nwidth {w}\nmap\n" + "\n".join(rows) + "\n")


def write_scen(path, map_name, occ, queries):
    """GPPC's .scen (version 1): bucket, map, width, height, start x y, goal x y, length."""
    h, w = occ.shape
    lines = ["version 1"]
    for k, (s, g, length) in enumerate(queries):
        lines.append(
            f"{k // 10}\t{map_name}\t{w}\t{h}\t{int(s[0])}\t{int(s[1])}\t{int(g[0])}\t{int(g[1])}"
            f"\t{length:.9f}"
        )
    path.write_text("\n".join(lines) + "\n")


def generate(name):
    """The generated maps (fixed seeds): an occupancy array, row y = cell row y."""
    rng = np.random.default_rng(sum(map(ord, name)))
    if name.startswith("random512-"):
        return rng.random((512, 512)) < int(name.split("-")[1]) / 100
    if name == "rooms256":
        return _rooms(rng)
    if name == "maze256-4":
        return _maze(64, 4, rng)
    if name == "warehouse320":
        occ = np.zeros((320, 320), dtype=bool)
        for r in range(20, 300, 12):
            for c in range(20, 300, 30):
                occ[r : r + 4, c : c + 24] = True
        return occ
    raise ValueError(name)


def _rooms(rng):
    """256 x 256 cells of 16 x 16 rooms, most walls with a door 3 cells wide."""
    occ = np.zeros((256, 256), dtype=bool)
    for k in range(0, 256, 16):
        occ[k, :] = True
        occ[:, k] = True
    for r in range(0, 256, 16):
        for c in range(0, 256, 16):
            for side in range(2):
                if rng.random() < 0.8:
                    off = int(rng.integers(2, 12))
                    if side == 0 and r > 0:
                        occ[r, c + off : c + off + 3] = False
                    elif side == 1 and c > 0:
                        occ[r + off : r + off + 3, c] = False
    return occ


def _maze(n, corridor, rng):
    """A perfect maze of n x n rooms (depth-first), corridors `corridor` cells, walls 1 cell."""
    step = corridor + 1
    occ = np.ones((n * step + 1, n * step + 1), dtype=bool)
    seen = np.zeros((n, n), dtype=bool)
    stack = [(0, 0)]
    seen[0, 0] = True
    while stack:
        r, c = stack[-1]
        r0, c0 = r * step + 1, c * step + 1
        occ[r0 : r0 + corridor, c0 : c0 + corridor] = False
        nxt = [
            (r + dr, c + dc)
            for dr, dc in ((0, 1), (1, 0), (0, -1), (-1, 0))
            if 0 <= r + dr < n and 0 <= c + dc < n and not seen[r + dr, c + dc]
        ]
        if not nxt:
            stack.pop()
            continue
        nr, nc = nxt[int(rng.integers(len(nxt)))]
        seen[nr, nc] = True
        # Open the wall between the two rooms.
        rr, cc = min(r, nr) * step + 1, min(c, nc) * step + 1
        if nr != r:
            occ[rr + corridor, cc : cc + corridor] = False
        else:
            occ[rr : rr + corridor, cc + corridor] = False
        stack.append((nr, nc))
    return occ[:-1, :-1]


def legal_corners(occ):
    """Lattice points (x, y) whose own cell (x, y) is free: GPPC's query points."""
    ys, xs = np.nonzero(~occ)
    return np.stack([xs, ys], axis=1).astype(float)


def double_corner_starts(occ):
    h, w = occ.shape
    a = occ[:-1, 1:] & occ[1:, :-1] & ~occ[:-1, :-1] & ~occ[1:, 1:]  # at lattice (x+1, y+1)
    ys, xs = np.nonzero(a)
    return np.stack([xs + 1, ys + 1], axis=1).astype(float)


def make_queries(occ, rng, n=200, dc=50):
    from gapath_rs.grid import GridMap

    grid = GridMap(occ)
    pts = legal_corners(occ)
    dcs = double_corner_starts(occ)
    out = []
    tries = 0
    while len(out) < n and tries < 50 * n:
        tries += 1
        use_dc = len(dcs) > 0 and len(out) < dc
        s = dcs[rng.integers(len(dcs))] if use_dc else pts[rng.integers(len(pts))]
        g = pts[rng.integers(len(pts))]
        found = grid.shortest_path(s, g)
        if found is None or found.length == 0:
            continue
        out.append((s, g, found.length))
    return out


def prepare_maps(work, entries_dir, names):
    """(name, map path, scen path) for every map of this run, writing the generated ones."""
    out = []
    for name in SHARED_MAPS:
        if name in names:
            out.append((name, SHARED / f"{name}.map", SCEN_DIR / f"{name}.map.scen"))
    if entries_dir is not None and "AcrosstheCape" in names:
        data = entries_dir / "startkit" / "data"
        out.append(("AcrosstheCape", data / "AcrosstheCape.map", data / "AcrosstheCape.map.scen"))
    for name in GENERATED:
        if name not in names:
            continue
        m, s = work / f"{name}.map", work / f"{name}.map.scen"
        if not (m.exists() and s.exists()):
            occ = generate(name)
            write_map(m, occ)
            rng = np.random.default_rng(sum(map(ord, name)) + 1)
            write_scen(s, m.name, occ, make_queries(occ, rng))
        out.append((name, m, s))
    return out


def write_shared_scen():
    """benches/gppc_scen/*.map.scen for the shared maps: their .scen queries, exact lengths
    (gapath_rs's, checked against the shared exact lengths to their 1e-4)."""
    from gapath_rs import maps
    from gapath_rs.grid import GridMap

    SCEN_DIR.mkdir(exist_ok=True)
    for name in SHARED_MAPS:
        occ = maps.load_movingai_map(SHARED / f"{name}.map").occupied
        grid = GridMap(occ)
        exact = json.loads((SHARED / f"{name}.anyangle.json").read_text())["queries"]
        qs = []
        for q in exact:
            found = grid.shortest_path(q["start"], q["goal"])
            assert found is not None and abs(found.length - q["length"]) <= 1e-4, (name, q)
            qs.append((q["start"], q["goal"], found.length))
        write_scen(SCEN_DIR / f"{name}.map.scen", f"{name}.map", occ, qs)
        print(f"{name}: {len(qs)} queries", file=sys.stderr)


def read_gppc_scen(path):
    out = []
    for line in Path(path).read_text().splitlines()[1:]:
        f = line.split()
        if len(f) >= 9:
            out.append(((float(f[4]), float(f[5])), (float(f[6]), float(f[7])), float(f[8])))
    return out


def load_occ(map_path):
    from gapath_rs import maps

    return maps.load_movingai_map(map_path).occupied


# ---------------------------------------------------------------------------------------------
# Workers (each in a fresh interpreter)


#: How many queries one batch call answers, and how many calls its time is the median of.
BATCH = 1000
BATCH_CALLS = 3


def worker_gapath(map_path, scen_path, out_path):
    from gapath_rs.grid import GridMap

    base = vm_hwm_mb()

    occ = load_occ(map_path)
    qs = read_gppc_scen(scen_path)
    t0 = time.perf_counter()
    grid = GridMap(occ)
    build_s = time.perf_counter() - t0

    def one_pass():
        times, lengths, paths = [], [], []
        for s, g, _ in qs:
            t = time.perf_counter_ns()
            found = grid.shortest_path(s, g)
            times.append(time.perf_counter_ns() - t)
            lengths.append(None if found is None else found.length)
            paths.append(None if found is None else found.points.tolist())
        return times, lengths, paths

    fresh_t, _, _ = one_pass()
    t0 = time.perf_counter()
    edges = grid.prepare()
    prepare_s = time.perf_counter() - t0
    prep_t, lengths, paths = one_pass()
    # The batch: BATCH queries (the map's, repeated), the median of BATCH_CALLS calls.
    starts = np.array([s for s, _, _ in qs], dtype=float).reshape(-1, 2)
    goals = np.array([g for _, g, _ in qs], dtype=float).reshape(-1, 2)
    reps = -(-BATCH // max(1, len(qs)))
    starts, goals = np.tile(starts, (reps, 1))[:BATCH], np.tile(goals, (reps, 1))[:BATCH]

    def batch(call):
        times = []
        for _ in range(BATCH_CALLS):
            t = time.perf_counter_ns()
            call(starts, goals)
            times.append((time.perf_counter_ns() - t) / max(1, len(starts)))
        return statistics.median(times)

    batch_ns = batch(grid.shortest_paths_flat)  # what a service calls: one array of paths
    batch_list_ns = batch(grid.shortest_paths)  # one array a path
    peak = vm_hwm_mb()
    ours = ours_pass(map_path, qs)
    Path(out_path).write_text(
        json.dumps(
            {
                "build_s": build_s,
                "prepare_s": prepare_s,
                "edges": edges,
                "fresh_ns": fresh_t,
                "prepared_ns": prep_t,
                "batch_ns": batch_ns,
                "batch_list_ns": batch_list_ns,
                "lengths": lengths,
                "paths": paths,
                "peak_mb": peak,
                "engine_mb": peak - base,
                **ours,
            }
        )
    )


def ours_pass(map_path, qs):
    """Method ours on a point-robot ``Workspace`` of the map (its seed and repairs from the grid
    engine), its roadmap prepared: each query's time through ``ws.plan``, and its path (None
    where it found no feasible one, or refused the query: a start on a double corner, which
    the GA's rectangles close with a plug)."""
    from gapath_rs import Workspace, maps

    ws = Workspace(maps.load_movingai_map(map_path), robot_radius=0.0)
    ws.prepare_roadmap()
    times, paths, refused = [], [], 0
    for s, g, _ in qs:
        t = time.perf_counter_ns()
        try:
            r = ws.plan(s, g, "ours")
        except ValueError:
            refused += 1
            r = None
        times.append(time.perf_counter_ns() - t)
        paths.append(r.path.tolist() if r is not None and r.feasible else None)
    return {"ours_ns": times, "ours_paths": paths, "ours_refused": refused}


def worker_validate(startkit, map_path, paths_path, out_path):
    sys.path.insert(0, str(Path(startkit) / "validator"))
    from types import SimpleNamespace

    import Anyangle_Path_Checker as apc

    occ = load_occ(map_path)
    h, w = occ.shape
    checker = apc.Anyangle_Path_Checker([not b for b in occ.ravel().tolist()], w, h)
    verdicts = []
    for p in json.loads(Path(paths_path).read_text()):
        if p is None:
            verdicts.append(None)
            continue
        pts = [] if len(p) == 1 else [SimpleNamespace(x=float(x), y=float(y)) for x, y in p]
        verdicts.append(int(checker.validatePath(pts)))
    Path(out_path).write_text(json.dumps(verdicts))


def run_self(*args, timeout=ENTRY_TIMEOUT_S):
    cmd = [sys.executable, str(Path(__file__).resolve()), *map(str, args)]
    subprocess.run(cmd, check=True, timeout=timeout)


# ---------------------------------------------------------------------------------------------
# Entries


def vm_hwm_mb(pid="self"):
    """A process's peak resident memory (VmHWM), MB: it starts anew at exec, unlike ru_maxrss,
    which a child inherits from the forked parent."""
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return 0.0


def run_child(cmd, cwd, timeout):
    """Run cmd in cwd: (wall seconds, peak resident MB by polling VmHWM, return code)."""
    # Entries that ship shared libraries (Polyanya's fade2d) find them on the library path.
    libs = sorted({str(f.parent) for f in Path(cwd).rglob("*.so")})
    env = dict(os.environ, LD_LIBRARY_PATH=":".join([*libs, os.environ.get("LD_LIBRARY_PATH", "")]))
    t0 = time.perf_counter()
    p = subprocess.Popen(
        cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env
    )
    peak = 0.0
    while p.poll() is None:
        peak = max(peak, vm_hwm_mb(p.pid))
        if time.perf_counter() > t0 + timeout:
            p.kill()
            p.wait()
            return time.perf_counter() - t0, peak, -9
        time.sleep(0.002)
    return time.perf_counter() - t0, peak, p.returncode


def pmap_rss_mb(info):
    """The largest RSS of the harness's run.info (`pmap -x` totals, after its setup and at its
    end): GPPC's own memory measure."""
    best = 0.0
    if info.exists():
        for line in info.read_text().splitlines():
            f = line.split()
            if len(f) >= 4 and f[0] == "total":
                best = max(best, int(f[3]) / 1024)
    return best


def run_entry(entry, map_path, scen_path, do_pre, timeout=ENTRY_TIMEOUT_S):
    out = {}
    idx = entry / "index_data"
    idx.mkdir(exist_ok=True)
    if do_pre:
        wall, peak, rc = run_child(["./run", "-pre", str(map_path)], entry, timeout)
        # The harness names an entry's files index_data/<entry name>-<map name>[...].
        mine = [f for f in idx.iterdir() if f"-{Path(map_path).stem}" in f.name]
        out.update(
            pre_s=wall,
            pre_peak_mb=peak,
            pre_rc=rc,
            storage_mb=sum(f.stat().st_size for f in mine if f.is_file()) / 2**20,
        )
    for f in ("result.csv", "run.stdout", "run.info"):
        (entry / f).unlink(missing_ok=True)
    wall, peak, rc = run_child(["./run", "-check", str(map_path), str(scen_path)], entry, timeout)
    out.update(run_s=wall, peak_mb=max(peak, pmap_rss_mb(entry / "run.info")), rc=rc)
    if rc != 0 or not (entry / "result.csv").exists():
        return out
    rows = (entry / "result.csv").read_text().splitlines()[1:]
    out["ns"] = [int(r.split(",")[6]) for r in rows]
    out["lengths"] = [float(r.split(",")[4]) for r in rows]
    out["sizes"] = [int(r.split(",")[3]) for r in rows]
    verdicts = []
    for line in (entry / "run.stdout").read_text().splitlines():
        f = line.split()
        if len(f) >= 5:
            verdicts.append(f[4] == "valid")
    out["valid"] = verdicts
    return out


def built_entries(entries_dir):
    if entries_dir is None:
        return []
    root = entries_dir / "entries"
    return sorted(p for p in root.iterdir() if (p / "run").is_file()) if root.is_dir() else []


def build(entries_dir):
    kit = entries_dir / "startkit"
    subprocess.run(["make"], cwd=kit, check=True)
    subprocess.run(["make"], cwd=kit / "validator", check=True)
    for e in sorted((entries_dir / "entries").iterdir()):
        if (e / "compile.sh").is_file():
            r = subprocess.run(["bash", "compile.sh"], cwd=e, capture_output=True, text=True)
            ok = (e / "run").is_file()
            print(f"{e.name}: {'built' if ok else 'FAILED'} (exit {r.returncode})", file=sys.stderr)


# ---------------------------------------------------------------------------------------------
# The run


def pct(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(q * (len(xs) - 1) + 0.5))]


def per_query_median(rounds):
    """Each query's median time over the rounds (ns)."""
    return [statistics.median(ts) for ts in zip(*rounds)]


def summary(ns):
    us = [t / 1e3 for t in ns]
    return {
        "mean_us": statistics.fmean(us),
        "median_us": statistics.median(us),
        "p90_us": pct(us, 0.9),
    }


def judge_paths(occ, qs, paths):
    from gppc_judge import path_valid

    out = []
    for (s, g, _), p in zip(qs, paths):
        if p is None:
            out.append(None)
        elif len(p) == 1:
            out.append(tuple(s) == tuple(g))
        else:
            out.append(
                path_valid(occ, p)[0] and tuple(p[0]) == tuple(s) and tuple(p[-1]) == tuple(g)
            )
    return out


def run_rounds(args, the_maps, entries, entries_dir, work):
    """Every runner on every map, ``args.rounds`` times, interleaved (each round starts one runner
    later): per map, per runner, its rounds' raw results."""
    results = {}
    for rnd in range(args.rounds):
        for mi, (name, mpath, spath) in enumerate(the_maps):
            res = results.setdefault(name, {"runners": {}})
            runners = ["gapath_rs"] + [e.name for e in entries]
            shift = (rnd + mi) % len(runners)
            for runner in runners[shift:] + runners[:shift]:
                print(f"round {rnd + 1}/{args.rounds} {name}: {runner}", file=sys.stderr)
                r = res["runners"].setdefault(runner, {"rounds": []})
                if runner == "gapath_rs":
                    out = work / f"{name}.gapath.json"
                    run_self("--worker-gapath", mpath, spath, out)
                    r["rounds"].append(json.loads(out.read_text()))
                else:
                    entry = entries_dir / "entries" / runner
                    # -pre once per map (GPPC's way: its index stays on disk), -check each round.
                    r["rounds"].append(run_entry(entry, mpath, spath, rnd == 0, args.entry_timeout))
    return results


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--entries", type=Path, help="folder with startkit/ and entries/ built")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--maps", default=",".join((*SHARED_MAPS, "AcrosstheCape", *GENERATED)))
    ap.add_argument("--json", type=Path, help="write the results here")
    ap.add_argument("--markdown", type=Path, help="write the tables here, in Markdown")
    ap.add_argument("--from-json", type=Path, help="print (and --markdown) a saved run's tables")
    ap.add_argument("--only", help="the entries to run, comma-separated (default: every one built)")
    ap.add_argument(
        "--entry-timeout", type=float, default=ENTRY_TIMEOUT_S, help="seconds per entry call"
    )
    ap.add_argument("--work", type=Path, help="where generated maps go (default: a temp folder)")
    ap.add_argument("--build", type=Path, metavar="DIR", help="compile DIR's startkit and entries")
    ap.add_argument("--write-scen", action="store_true")
    ap.add_argument("--worker-gapath", nargs=3, help=argparse.SUPPRESS)
    ap.add_argument("--worker-validate", nargs=4, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker_gapath:
        return worker_gapath(*args.worker_gapath)
    if args.worker_validate:
        return worker_validate(*args.worker_validate)
    if args.build:
        return build(args.build.resolve())
    if args.write_scen:
        return write_shared_scen()
    if args.from_json:
        report = json.loads(args.from_json.read_text())
        print_tables(report)
        if args.markdown:
            args.markdown.write_text(markdown(report))
        return None
    entries_dir = args.entries.resolve() if args.entries else None
    entries = built_entries(entries_dir)
    if args.only:
        entries = [e for e in entries if e.name in args.only.split(",")]
    work = args.work or Path(tempfile.mkdtemp(prefix="gppc-"))
    work.mkdir(parents=True, exist_ok=True)
    names = set(args.maps.split(","))
    the_maps = prepare_maps(work.resolve(), entries_dir, names)
    results = run_rounds(args, the_maps, entries, entries_dir, work)
    report = finish(results, the_maps, entries_dir, work)
    print_tables(report)
    if args.json:
        args.json.write_text(json.dumps(report, indent=1) + "\n")
    if args.markdown:
        args.markdown.write_text(markdown(report))


def best_known(qs, runs):
    """Per query, the shortest length known: the .scen's, or any runner's last round's (an
    entry's only where its path was valid)."""
    best = [q[2] if q[2] > 0 else math.inf for q in qs]
    for runner, r in runs.items():
        last = r["rounds"][-1]
        valid = last.get("valid") or [False] * len(qs)
        for k, v in enumerate(last.get("lengths") or []):
            if v and v > 0 and (runner == "gapath_rs" or valid[k]):
                best[k] = min(best[k], v)
    return best


def finish(results, the_maps, entries_dir, work):
    report = {"maps": {}, "machine": f"{os.cpu_count()} cores"}
    for name, mpath, spath in the_maps:
        occ = load_occ(mpath)
        qs = read_gppc_scen(spath)
        rows = {}
        runs = results[name]["runners"]
        ours = runs["gapath_rs"]["rounds"]
        paths = ours[-1]["paths"]
        lengths = ours[-1]["lengths"]
        best = best_known(qs, runs)
        ok_ours = judge_paths(occ, qs, paths)
        if entries_dir is not None:
            pfile = work / f"{name}.paths.json"
            pfile.write_text(json.dumps(paths))
            vfile = work / f"{name}.verdicts.json"
            run_self("--worker-validate", entries_dir / "startkit", mpath, pfile, vfile)
            verdicts = json.loads(vfile.read_text())
            gppc_ok = [v is not None and v < 0 for v in verdicts]
        else:
            gppc_ok = None

        def optimal(k, length, is_same):
            if is_same:
                return length == 0
            return (
                length is not None and best[k] < math.inf and length <= best[k] * (1 + OPTIMAL_REL)
            )

        same = [tuple(s) == tuple(g) for s, g, _ in qs]
        solved = [p is not None for p in paths]
        base = {
            "solved": sum(solved),
            "optimal": sum(optimal(k, lengths[k], same[k]) for k in range(len(qs))),
            "valid_own_judge": sum(bool(v) for v in ok_ours),
            "valid_gppc": None if gppc_ok is None else sum(gppc_ok),
            "not_optimal": [
                (list(qs[k][0]), list(qs[k][1]), lengths[k], best[k])
                for k in range(len(qs))
                if not optimal(k, lengths[k], same[k])
            ][:20],
            "invalid": [
                (list(qs[k][0]), list(qs[k][1]))
                for k in range(len(qs))
                if not ok_ours[k] or (gppc_ok is not None and not gppc_ok[k])
            ][:20],
        }
        rows["gapath_rs fresh"] = dict(
            base,
            **summary(per_query_median([o["fresh_ns"] for o in ours])),
            pre_s=statistics.median(o["build_s"] for o in ours),
            storage_mb=0.0,
            peak_mb=max(o["peak_mb"] for o in ours),
            engine_mb=max(o["engine_mb"] for o in ours),
        )
        rows["gapath_rs prepared"] = dict(
            base,
            **summary(per_query_median([o["prepared_ns"] for o in ours])),
            pre_s=statistics.median(o["build_s"] + o["prepare_s"] for o in ours),
            storage_mb=0.0,
            peak_mb=max(o["peak_mb"] for o in ours),
            engine_mb=max(o["engine_mb"] for o in ours),
        )
        rows["gapath_rs batch"] = {
            "mean_us": statistics.median(o["batch_ns"] for o in ours) / 1e3,
        }
        if all("batch_list_ns" in o for o in ours):  # saved runs from before have no list row
            rows["gapath_rs batch, list"] = {
                "mean_us": statistics.median(o["batch_list_ns"] for o in ours) / 1e3,
            }
        if all("ours_ns" in o for o in ours):  # saved runs from before have no ours row
            rows["gapath_rs ours"] = ours_row(
                (name, mpath, occ, qs), ours, best, entries_dir, work, rows["gapath_rs prepared"]
            )
        for runner, r in runs.items():
            if runner == "gapath_rs":
                continue
            good = [x for x in r["rounds"] if "ns" in x]
            if not good:
                rows[runner] = {"error": f"exit {r['rounds'][-1].get('rc')}"}
                continue
            last = good[-1]
            ls = last["lengths"]
            valid = last["valid"] + [False] * (len(qs) - len(last["valid"]))
            rows[runner] = dict(
                solved=sum(1 for k in range(len(qs)) if same[k] or last["sizes"][k] > 0),
                optimal=sum(optimal(k, ls[k], same[k]) for k in range(len(qs))),
                valid_gppc=sum(valid[: len(qs)]),
                **summary(per_query_median([x["ns"] for x in good])),
                pre_s=good[0].get("pre_s", 0.0),
                storage_mb=good[0].get("storage_mb", 0.0),
                peak_mb=max(max(x.get("peak_mb", 0.0), x.get("pre_peak_mb", 0.0)) for x in good),
            )
        ratios = {}
        for runner, row in rows.items():
            if runner.startswith("gapath_rs") or "median_us" not in row:
                continue
            ratios[runner] = {
                "prepared_median": rows["gapath_rs prepared"]["median_us"] / row["median_us"],
                "fresh_median": rows["gapath_rs fresh"]["median_us"] / row["median_us"],
                "fresh_mean": rows["gapath_rs fresh"]["mean_us"] / row["mean_us"],
                # A batch's time a query is a mean over the map's queries: against the entry's.
                "batch_mean": rows["gapath_rs batch"]["mean_us"] / row["mean_us"],
            }
        report["maps"][name] = {
            "size": list(occ.shape[::-1]),
            "queries": len(qs),
            "rows": rows,
            "ratios": ratios,
        }
    return report


def path_length(p):
    d = np.diff(np.asarray(p, dtype=float).reshape(-1, 2), axis=0)
    return float(np.sum(np.hypot(d[:, 0], d[:, 1])))


def ours_row(the_map, ours, best, entries_dir, work, prepared):
    """The row of method ours: its paths judged like the engine's (GPPC validator, our judge),
    "optimal" within OPTIMAL_REL of the best known (the GA trades length for smoothness), its
    worst length ratio, and its median time per query over the engine's prepared one."""
    name, mpath, occ, qs = the_map
    paths = ours[-1]["ours_paths"]
    ok_ours = judge_paths(occ, qs, paths)
    gppc_ok = None
    if entries_dir is not None:
        pfile, vfile = work / f"{name}.ours.paths.json", work / f"{name}.ours.verdicts.json"
        pfile.write_text(json.dumps(paths))
        run_self("--worker-validate", entries_dir / "startkit", mpath, pfile, vfile)
        gppc_ok = [v is not None and v < 0 for v in json.loads(vfile.read_text())]
    lengths = [None if p is None else path_length(p) for p in paths]
    ratio = [
        lengths[k] / best[k]
        for k in range(len(qs))
        if lengths[k] is not None and 0 < best[k] < math.inf
    ]
    row = dict(
        solved=sum(p is not None for p in paths),
        refused=max(o["ours_refused"] for o in ours),
        optimal=sum(
            1
            for k in range(len(qs))
            if lengths[k] is not None and lengths[k] <= best[k] * (1 + OPTIMAL_REL)
        ),
        valid_own_judge=sum(bool(v) for v in ok_ours),
        valid_gppc=None if gppc_ok is None else sum(gppc_ok),
        invalid=[
            (list(qs[k][0]), list(qs[k][1]))
            for k in range(len(qs))
            if paths[k] is not None and (not ok_ours[k] or (gppc_ok is not None and not gppc_ok[k]))
        ][:20],
        worst_length_ratio=max(ratio, default=1.0),
        **summary(per_query_median([o["ours_ns"] for o in ours])),
    )
    row["over_engine_median"] = row["median_us"] / prepared["median_us"]
    return row


def ours_line(o):
    """One sentence on method ours's row: its time over the engine's, its lengths, what it refused."""
    return (
        f"Method ours: median {o['over_engine_median']:.1f}× the engine's prepared query,"
        f" longest {o['worst_length_ratio']:.4f}× the best known length, {o['solved']} planned"
        f" feasible, {o['refused']} refused (a start or goal on a double corner)."
    )


def print_tables(report):
    print(f"GPPC any-angle, {report['machine']}; times through each runner's own call, µs")
    for name, m in report["maps"].items():
        print(f"\n{name} ({m['size'][0]}x{m['size'][1]}, {m['queries']} queries)")
        print(
            f"{'runner':22} {'solved':>6} {'optimal':>7} {'valid':>11} {'mean':>9} {'median':>9}"
            f" {'p90':>9} {'pre s':>7} {'store MB':>8} {'RAM MB':>7}"
        )
        for runner, row in m["rows"].items():
            if "error" in row:
                print(f"{runner:22} {row['error']}")
                continue
            valid = row.get("valid_gppc")
            own = row.get("valid_own_judge")
            vtxt = f"{'-' if valid is None else valid}/{'-' if own is None else own}"

            def f(key, fmt):
                v = row.get(key)
                return format(v, fmt) if v is not None else "-"

            print(
                f"{runner:22} {f('solved', 'd'):>6} {f('optimal', 'd'):>7} {vtxt:>11}"
                f" {f('mean_us', '.1f'):>9} {f('median_us', '.1f'):>9} {f('p90_us', '.1f'):>9}"
                f" {f('pre_s', '.3f'):>7} {f('storage_mb', '.1f'):>8} {f('peak_mb', '.0f'):>7}"
            )
        o = m["rows"].get("gapath_rs ours")
        if o is not None:
            print(f"  {ours_line(o)}")
        for runner, r in m["ratios"].items():
            print(
                f"  gapath_rs / {runner}: prepared median {r['prepared_median']:.2f}x, fresh"
                f" median {r['fresh_median']:.2f}x, fresh mean {r['fresh_mean']:.2f}x, batch"
                f" {r['batch_mean']:.2f}x"
            )


def markdown(report):
    """The tables of a run, one per map, in Markdown (the docs page pastes them)."""
    out = []
    for name, m in report["maps"].items():
        out.append(f"#### {name} ({m['size'][0]}×{m['size'][1]}, {m['queries']} queries)\n")
        out.append(
            "| runner | solved | optimal | valid (GPPC / ours) | mean µs | median µs | p90 µs |"
            " preparation s | storage MB | peak RAM MB |"
        )
        out.append("|---|---|---|---|---|---|---|---|---|---|")
        for runner, row in m["rows"].items():
            if "error" in row:
                out.append(f"| {runner} | {row['error']} | | | | | | | | |")
                continue

            def f(key, fmt):
                v = row.get(key)
                return format(v, fmt) if v is not None else "–"

            valid = f"{f('valid_gppc', 'd')} / {f('valid_own_judge', 'd')}"
            ram = f("peak_mb", ".0f")
            if row.get("engine_mb") is not None:
                ram += f" ({row['engine_mb']:.0f} engine)"  # the rest is the Python interpreter
            out.append(
                f"| {runner} | {f('solved', 'd')} | {f('optimal', 'd')} | {valid} |"
                f" {f('mean_us', '.1f')} | {f('median_us', '.1f')} | {f('p90_us', '.1f')} |"
                f" {f('pre_s', '.3f')} | {f('storage_mb', '.1f')} | {ram} |"
            )
        o = m["rows"].get("gapath_rs ours")
        if o is not None:
            out.append(f"\n{ours_line(o)}")
        if m["ratios"]:
            out.append(
                "\n| gapath_rs ÷ entry | prepared, median | fresh, median | fresh, mean | batch |"
            )
            out.append("|---|---|---|---|---|")
            for runner, r in m["ratios"].items():
                out.append(
                    f"| {runner} | {r['prepared_median']:.2f} | {r['fresh_median']:.2f} |"
                    f" {r['fresh_mean']:.2f} | {r['batch_mean']:.2f} |"
                )
        out.append("")
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    main()
