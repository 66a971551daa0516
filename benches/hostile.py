"""Hostile inputs and long runs (issue: hostile input): each case in its own process, capped at
6 GiB of address space and 120 s, with its outcome, wall time and peak RSS.

    python benches/hostile.py [--only NAME] [--json out.json]
"""

import argparse
import json
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EX = ROOT / "examples"

CASES = {
    "population_size=10**9": """
        sc = g.load_scenario(EX / "paper_n5.json"); g.plan(sc, population_size=10**9)""",
    "traditional n_waypoints=10**9": """
        sc = g.load_scenario(EX / "paper_n5.json"); g.plan(sc, method="traditional", n_waypoints=10**9)""",
    "YAML nested aliases (billion laughs)": """
        y = 'a: &a ["x","x","x","x","x","x","x","x","x"]\\n'
        for i, (p, q) in enumerate(zip("abcdefgh", "bcdefghi")):
            y += f'{q}: &{q} [' + ','.join(['*' + p] * 9) + ']\\n'
        y += 'image: *i\\nresolution: *i\\norigin: [0, 0, 0]\\nnegate: 0\\noccupied_thresh: 0.65\\nfree_thresh: 0.2\\n'
        (TMP / "laughs.yaml").write_text(y)
        from gapath_rs import maps; maps.load_ros_map(TMP / "laughs.yaml")""",
    "PNG 12000 x 12000": """
        from PIL import Image
        Image.new("L", (12000, 12000), 255).save(TMP / "big.png")
        (TMP / "big.yaml").write_text("image: big.png\\n" + ROS)
        from gapath_rs import maps; maps.load_ros_map(TMP / "big.yaml")""",
    "checkerboard PNG 3000 x 3000": """
        import numpy as np
        from PIL import Image
        a = ((np.indices((3000, 3000)).sum(axis=0) % 2) * 255).astype("uint8")
        Image.fromarray(a).save(TMP / "checker.png")
        (TMP / "checker.yaml").write_text("image: checker.png\\n" + ROS)
        from gapath_rs import maps; maps.load_ros_map(TMP / "checker.yaml")""",
    "20 000 copies of one rectangle": """
        obs = [g.Rect((40, 40), (60, 60))] * 20000
        sc = g.Scenario((0, 0, 100, 100), (5, 5), (95, 95), obs)
        r = g.plan(sc, method="ours"); print(r.status, r.feasible)""",
    "2 500 mutually overlapping rectangles, time_limit_s=0.5": """
        import random
        rng = random.Random(1)
        obs = []
        for _ in range(2500):
            x, y = rng.uniform(1, 40), rng.uniform(1, 40)
            obs.append(g.Rect((x, y), (x + rng.uniform(50, 58), y + rng.uniform(50, 58))))
        sc = g.Scenario((0, 0, 100, 100), (0.5, 0.5), (99.5, 99.5), obs)
        t = time.perf_counter(); r = g.plan(sc, method="proposed", time_limit_s=0.5)
        print(r.status, "plan", round(time.perf_counter() - t, 3), "s (environment included)")""",
    "timed plan through a wall of touching movers": """
        wall = [g.Rect((45, 0), (55, 50), appears_at=0.0), g.Rect((45, 50), (55, 100), appears_at=0.0)]
        sc = g.Scenario((0, 0, 100, 100), (10, 50), (90, 50), wall)
        print("time_path", g.time_path(sc, [(10, 50), (90, 50)], 10.0))
        print("plan", g.plan(sc, timed=True, method="ours", max_speed=10.0).status)
        s = g.simulate(sc, speed=10, dt=0.1, horizon=20, timed=True); print("simulate", s.status)""",
    "drivable with both headings, two points": """
        sc = g.Scenario((0, 0, 100, 100), (10, 50), (90, 50), [])
        s = g.smooth(sc, [(10, 50), (90, 50)], 10.0, start_heading=1.5, goal_heading=-2.0)
        print("drivable", s.drivable, "pieces", "".join(p[0][0] for p in s.pieces))""",
    "polygon of 5000 points": """
        import math
        n = 5000
        pts = [(100 + 50 * math.cos(2 * math.pi * k / n) * (1 + 0.3 * (k % 7) / 7),
                100 + 50 * math.sin(2 * math.pi * k / n) * (1 + 0.3 * (k % 7) / 7)) for k in range(n)]
        sc = g.Scenario((0, 0, 300, 300), (5, 5), (295, 295), [g.Polygon(pts)])
        r = g.plan(sc); print(r.status, r.feasible)""",
    "100 000 squares, ours, time_limit_s=0.1": """
        import random
        rnd = random.Random(1)
        obs = []
        for _ in range(100000):
            x, y = rnd.uniform(0, 990), rnd.uniform(0, 990)
            obs.append(g.Rect((x, y), (x + rnd.uniform(0.5, 2), y + rnd.uniform(0.5, 2))))
        sc = g.Scenario((0, 0, 1000, 1000), (0.1, 0.1), (999.9, 999.9), obs)
        sc.core_environment()
        t = time.perf_counter(); r = g.plan(sc, method="ours", time_limit_s=0.1)
        print(r.status, "plan", round(time.perf_counter() - t, 3), "s")""",
    "polygon of 5000 points, fresh, time_limit_s=0.1": """
        import math
        n = 5000
        pts = [(100 + 50 * math.cos(2 * math.pi * k / n) * (1 + 0.3 * (k % 7) / 7),
                100 + 50 * math.sin(2 * math.pi * k / n) * (1 + 0.3 * (k % 7) / 7)) for k in range(n)]
        sc = g.Scenario((0, 0, 300, 300), (5, 5), (295, 295), [g.Polygon(pts)])
        t = time.perf_counter(); r = g.plan(sc, time_limit_s=0.1)
        print(r.status, r.feasible, "plan", round(time.perf_counter() - t, 3), "s")""",
    "100 000 squares, fresh, ours, time_limit_s=0.1": """
        import random
        rnd = random.Random(1)
        obs = []
        for _ in range(100000):
            x, y = rnd.uniform(0, 990), rnd.uniform(0, 990)
            obs.append(g.Rect((x, y), (x + rnd.uniform(0.5, 2), y + rnd.uniform(0.5, 2))))
        sc = g.Scenario((0, 0, 1000, 1000), (0.1, 0.1), (999.9, 999.9), obs)
        t = time.perf_counter(); r = g.plan(sc, method="ours", time_limit_s=0.1)
        print(r.status, "plan", round(time.perf_counter() - t, 3), "s (environment included)")""",
    "100 000 squares: roadmap_path, pareto, simulate, smooth under limits": """
        import random
        rnd = random.Random(1)
        obs = []
        for _ in range(100000):
            x, y = rnd.uniform(0, 990), rnd.uniform(0, 990)
            obs.append(g.Rect((x, y), (x + rnd.uniform(0.5, 2), y + rnd.uniform(0.5, 2))))
        sc = g.Scenario((0, 0, 1000, 1000), (0.1, 0.1), (999.9, 999.9), obs)
        t = time.perf_counter()
        try:
            g.roadmap_path(sc, time_limit_s=0.1)
        except TimeoutError:
            print("roadmap_path(0.1) fresh: TimeoutError after", round(time.perf_counter() - t, 3), "s")
        t = time.perf_counter(); r = g.pareto(sc.replace(), time_limit_s=0.1)
        print("pareto(0.1) fresh:", r.status, round(time.perf_counter() - t, 3), "s")
        env = sc.core_environment()
        t = time.perf_counter()
        try:
            g.roadmap_path(sc, time_limit_s=0.2)
        except TimeoutError:
            print("roadmap_path(0.2) built: TimeoutError after", round(time.perf_counter() - t, 3), "s")
        t = time.perf_counter(); s = g.simulate(sc, wall_limit_s=0.2)
        print("simulate(wall 0.2):", s.status, round(time.perf_counter() - t, 3), "s")
        import numpy as np
        rng = np.random.default_rng(0); path = [sc.start]
        while len(path) < 300:
            p = tuple(rng.uniform(0, 1000, 2))
            if env.segment_free(path[-1], p): path.append(p)
        t = time.perf_counter(); s = g.smooth(sc, path, 5.0)
        print("smooth 300 points:", s.feasible, round(time.perf_counter() - t, 3), "s")""",
    "time_path of 100 000 points, time_limit_s=0.01 / none": """
        import numpy as np
        sc = g.load_scenario(EX / "crossing.json"); p = np.linspace(sc.start, sc.goal, 100000)
        t = time.perf_counter()
        try:
            g.time_path(sc, p, 10.0, time_limit_s=0.01)
            print("found within 0.01 s")
        except TimeoutError:
            print("TimeoutError after", round(time.perf_counter() - t, 3), "s")
        t = time.perf_counter(); r = g.time_path(sc, p, 10.0)
        print("found", r is not None, "in", round(time.perf_counter() - t, 3), "s")""",
    "Ctrl-C during plan_many": """
        import signal, threading
        signal.signal(signal.SIGINT, signal.default_int_handler)
        sc = g.load_scenario(EX / "crossing.json")
        threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        t = time.perf_counter()
        try:
            g.plan_many([sc] * 8, "traditional", seeds=range(8), max_generations=10**6)
        except KeyboardInterrupt:
            print("KeyboardInterrupt", round(1e3 * (time.perf_counter() - t - 0.5), 1), "ms after the signal")""",
    "pareto population 1 500 000, time_limit_s=0.5": """
        sc = g.load_scenario(EX / "paper_n5.json")
        t = time.perf_counter(); r = g.pareto(sc, population_size=1_500_000, time_limit_s=0.5)
        print(r.status, len(r.front), "members", round(time.perf_counter() - t, 3), "s")""",
    "plan population 10**8, max_memory_bytes=2**62": """
        sc = g.load_scenario(EX / "paper_n5.json")
        try:
            g.plan(sc, population_size=10**8, max_memory_bytes=2**62)
        except MemoryError as e:
            print("MemoryError:", str(e)[:100])""",
    "time_limit_s=10**400": """
        g.plan(g.load_scenario(EX / "paper_n5.json"), time_limit_s=10**400)""",
    "checkerboard PNG 1000 x 1000 (pinch plugs)": """
        import numpy as np
        from PIL import Image
        a = ((np.indices((1000, 1000)).sum(axis=0) % 2) * 255).astype("uint8")
        Image.fromarray(a).save(TMP / "checker1000.png")
        (TMP / "checker1000.yaml").write_text("image: checker1000.png\\n" + ROS)
        from gapath_rs import maps; maps.load_ros_map(TMP / "checker1000.yaml")""",
    "YAML alias bomb in image: alone": """
        y = 'a: &a ["x","x","x","x","x","x","x","x","x"]\\n'
        for i, (p, q) in enumerate(zip("abcdefgh", "bcdefghi")):
            y += f'{q}: &{q} [' + ','.join(['*' + p] * 9) + ']\\n'
        y += 'image: *i\\n' + ROS
        (TMP / "laughs2.yaml").write_text(y)
        from gapath_rs import maps; maps.load_ros_map(TMP / "laughs2.yaml")""",
    "simulate dt=1e-6 horizon=1e6": """
        g.simulate(g.load_scenario(EX / "crossing.json"), dt=1e-6, horizon=1e6)""",
    "simulate dt=1e-3 horizon=60, wall_limit_s=0.1": """
        sc = g.load_scenario(EX / "crossing.json")
        t = time.perf_counter(); sim = g.simulate(sc, dt=1e-3, horizon=60, wall_limit_s=0.1)
        print(sim.status, "after", round(time.perf_counter() - t, 3), "s,", round(sim.final_time, 2), "s simulated")""",
    "FIFO as a map image": """
        os.mkfifo(TMP / "fifo.pgm")
        (TMP / "fifo.yaml").write_text("image: fifo.pgm\\n" + ROS)
        from gapath_rs import maps; maps.load_ros_map(TMP / "fifo.yaml")""",
    "MovingAI width 10**12": """
        (TMP / "huge.map").write_text("type octile\\nheight 1000000\\nwidth 1000000000000\\nmap\\n")
        from gapath_rs import maps; maps.load_movingai_map(TMP / "huge.map")""",
    '"start": {"x": 1, "y": 1}': """
        g.Scenario.from_dict({"bounds": [0, 0, 10, 10], "start": {"x": 1, "y": 1}, "goal": [9, 9]})""",
    "Ctrl-C during a long plan": """
        import signal, threading
        signal.signal(signal.SIGINT, signal.default_int_handler)  # a background job ignores it
        sc = g.load_scenario(EX / "paper_n5.json")
        threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        t = time.perf_counter()
        try:
            g.plan(sc, method="traditional", max_generations=10**7)
        except KeyboardInterrupt:
            print("KeyboardInterrupt", round(1e3 * (time.perf_counter() - t - 0.5), 1), "ms after the signal")""",
    "RSS over 10 000 plans": """
        import resource
        sc = g.load_scenario(EX / "paper_n5.json")
        for i in range(10000):
            g.plan(sc, seed=i)
            if i + 1 in (1000, 10000):
                print(f"after {i + 1}: maxrss {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MiB")""",
}

PRELUDE = """
import os, sys, time, resource
from pathlib import Path
resource.setrlimit(resource.RLIMIT_AS, (6 * 2**30, 6 * 2**30))
import gapath_rs as g
EX = Path({ex!r}); TMP = Path({tmp!r})
ROS = "resolution: 0.05\\norigin: [0, 0, 0]\\nnegate: 0\\noccupied_thresh: 0.65\\nfree_thresh: 0.2\\n"
try:
{body}
    print("ok")
except (ValueError, TypeError) as e:
    print(type(e).__name__ + ":", str(e)[:160])
"""


def run(name, body, tmp):
    code = PRELUDE.format(
        ex=str(EX), tmp=tmp, body=textwrap.indent(textwrap.dedent(body).strip(), "    ")
    )
    t0 = time.perf_counter()
    try:
        p = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=ROOT
        )
        out = p.stdout.strip() or p.stderr.strip().splitlines()[-1:] or [""]
        text = out if isinstance(out, str) else out[0]
        rc = p.returncode
    except subprocess.TimeoutExpired:
        text, rc = "TIMEOUT (120 s)", None
    wall = time.perf_counter() - t0
    return {"case": name, "outcome": " / ".join(text.splitlines()), "exit": rc, "wall_s": wall}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", help="run the cases whose name contains this")
    ap.add_argument("--json", help="write the results here")
    args = ap.parse_args(argv)
    rows = []
    print("| case | outcome | exit | wall (s) |")
    print("|---|---|---|---|")
    for name, body in CASES.items():
        if args.only and args.only not in name:
            continue
        with tempfile.TemporaryDirectory() as tmp:
            r = run(name, body, tmp)
        rows.append(r)
        print(f"| {r['case']} | {r['outcome']} | {r['exit']} | {r['wall_s']:.2f} |", flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
