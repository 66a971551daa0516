"""The robot's side, timed in one run (medians of interleaved rounds):

    python benches/robot_io.py [--rounds 5] [--json docs/robot_io.json] [--markdown]

Maps in: the 2000 x 2000 MovingAI map ``random2000-20-s2`` of ../shared as a ROS map (PGM + YAML,
0.05 m cells), as a numpy array, as a nav2 costmap (inflated by nav2's rule: 0.1 m inscribed, 0.3 m
inflation), and as ``nav_msgs/OccupancyGrid`` messages in MCAP files (the map, and the costmap as
nav2 publishes it); each read and turned into a ``gapath_rs.Workspace``. The target: every other
way in no slower than the YAML loader. Poses out: a 1 000-waypoint drivable path (a zigzag
smoothed with R = 0.5 m) sampled every 5 cm (``SmoothPath.poses``), and written as CSV and as a
``nav_msgs/Path`` in an MCAP file. Needs ``gapath_rs[ros]``.
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # numpy's spinning threads only add noise

import argparse
import json
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path

import gapath_rs
import numpy as np
from gapath_rs import maps, poses, ros

SHARED = Path(__file__).resolve().parents[2] / "shared" / "maps"
RES = 0.05


def clock(f):
    t0 = time.perf_counter()
    out = f()
    return out, time.perf_counter() - t0


def write_ros_map(occ, folder: Path) -> Path:
    """The grid as a map_server map: black occupied, white free (trinary)."""
    h, w = occ.shape
    img = np.where(occ, 0, 254).astype(np.uint8)
    (folder / "map.pgm").write_bytes(f"P5\n{w} {h}\n255\n".encode() + img.tobytes())
    y = folder / "map.yaml"
    y.write_text(
        f"image: map.pgm\nresolution: {RES}\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
    return y


def drivable_path():
    """A zigzag of 1 000 waypoints, 1 m legs, smoothed with R = 0.5 m (every corner filleted)."""
    k = np.arange(1001)
    pts = np.column_stack([k * 1.0, np.where(k % 2 == 0, 0.0, 0.3)])
    sc = gapath_rs.Scenario(bounds=(-5, -5, 1010, 5), start=tuple(pts[0]), goal=tuple(pts[-1]))
    sp = gapath_rs.smooth(sc, pts, 0.5)
    assert sp.drivable and len(sp.path) == 1001
    return sp


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--json", help="write the figures here")
    ap.add_argument("--markdown", action="store_true", help="print the tables as Markdown")
    args = ap.parse_args(argv)

    src = maps.load_movingai_map(SHARED / "movingai" / "random2000-20-s2.map")
    occ = src.occupied
    tmp = Path(tempfile.mkdtemp(prefix="gapath_robot_io_"))
    yaml_path = write_ros_map(occ, tmp)
    ref = maps.load_ros_map(yaml_path)
    costs = ref.to_costmap(0.1, 0.3)
    # The costmap's own grid (lethal and inscribed cells) as a map_server map: its baseline.
    (tmp / "cost").mkdir()
    cost_yaml = write_ros_map(costs >= 253, tmp / "cost")
    ros.write_occupancy_grid(tmp / "map.mcap", ref)
    ros.write_occupancy_grid(tmp / "costmap.mcap", ref, topic="/costmap", costs=costs)
    ways = {
        "ROS YAML + PGM (load_ros_map)": lambda: maps.load_ros_map(yaml_path),
        "ROS YAML + PGM of the costmap's obstacles": lambda: maps.load_ros_map(cost_yaml),
        "numpy array (from_array)": lambda: maps.from_array(occ, RES),
        "nav2 cost grid (from_costmap)": lambda: maps.from_costmap(costs, RES),
        "OccupancyGrid in MCAP (read_occupancy_grid)": lambda: ros.read_occupancy_grid(
            tmp / "map.mcap"
        ),
        "costmap OccupancyGrid in MCAP (costmap=True)": lambda: ros.read_occupancy_grid(
            tmp / "costmap.mcap", costmap=True
        ),
    }
    times = {k: [] for k in ways}
    cells = {}
    for r in range(args.rounds):
        for name, load in ways.items():
            (m, ws), dt = clock(lambda load=load: (lambda m: (m, gapath_rs.Workspace(m)))(load()))
            times[name].append(dt)
            cells[name] = int(np.count_nonzero(m.occupied))
        print(f"round {r + 1}/{args.rounds}", file=sys.stderr)
    base = statistics.median(times["ROS YAML + PGM (load_ros_map)"])
    cost_base = statistics.median(times["ROS YAML + PGM of the costmap's obstacles"])
    rows = []
    for name in ways:
        med = statistics.median(times[name])
        # A costmap is measured against the YAML loader of its own grid (more cells blocked).
        b = cost_base if "cost" in name else base
        rows.append(
            {
                "way": name,
                "median_s": med,
                "ratio_to_yaml": med / b,
                "blocked_cells": cells[name],
            }
        )
    same = all(
        np.array_equal(f().occupied, ref.occupied) for f in (ways["numpy array (from_array)"],)
    ) and np.array_equal(ros.read_occupancy_grid(tmp / "map.mcap").occupied, ref.occupied)

    sp = drivable_path()
    samples = []
    for _ in range(max(20, 10 * args.rounds)):
        p, dt = clock(lambda: sp.poses(0.05))
        samples.append(dt)
    _, csv_s = clock(lambda: poses.to_csv(p, tmp / "p.csv"))
    _, mcap_s = clock(lambda: ros.write_path(tmp / "p.mcap", p))
    pose_row = {
        "pieces": len(sp.pieces),
        "waypoints": len(sp.path),
        "poses": len(p),
        "poses_median_ms": 1e3 * statistics.median(samples),
        "poses_first_ms": 1e3 * samples[0],
        "csv_write_ms": 1e3 * csv_s,
        "mcap_write_ms": 1e3 * mcap_s,
    }
    out = {
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}",
        "grid": f"random2000-20-s2, {occ.shape[1]} x {occ.shape[0]} cells of {RES} m",
        "rounds": args.rounds,
        "maps": rows,
        "same_cells_as_yaml": bool(same),
        "poses": pose_row,
    }
    fmt = "| {} | {} | {} |"
    print("| map source -> Workspace (2000 x 2000) | median | / YAML loader of the same grid |")
    print("|---|---|---|")
    for r in rows:
        print(fmt.format(r["way"], f"{r['median_s'] * 1e3:.0f} ms", f"{r['ratio_to_yaml']:.2f}"))
    print()
    print("| poses of a 1 000-waypoint drivable path at 5 cm | |")
    print("|---|---|")
    print(f"| rows | {pose_row['poses']} ({pose_row['pieces']} pieces) |")
    print(f"| `SmoothPath.poses(0.05)`, median | {pose_row['poses_median_ms']:.3f} ms |")
    print(f"| to CSV | {pose_row['csv_write_ms']:.1f} ms |")
    print(f"| to a nav_msgs/Path in MCAP | {pose_row['mcap_write_ms']:.1f} ms |")
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
