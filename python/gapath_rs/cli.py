"""The ``gapath`` command line: ``gapath plan``, ``pareto``, ``simulate``, ``experiment`` and
``examples``
(``python -m gapath_rs`` too).

User mistakes (a missing or malformed file, a bad option) print one line naming the file and the
problem and exit with status 2, without a traceback.
"""

from __future__ import annotations

import argparse
import io
import json
import math
import os
import sys
import time
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

from . import __version__
from ._files import read_bytes
from .config import METHODS, Config
from .planner import plan
from .scenario import load_scenario


class UsageError(Exception):
    """A user mistake: reported in one line, exit status 2."""


def load_config(path: Optional[str]) -> Dict[str, Any]:
    """The options of a TOML or JSON config file (the API's names; a [gapath] table is accepted too)."""
    if path is None:
        return {}
    p = Path(path)
    try:
        text = read_bytes(str(p))
    except ValueError as e:
        raise UsageError(str(e)) from None
    try:
        if p.suffix.lower() == ".json":
            data = json.loads(text)
        else:
            try:
                import tomllib
            except ImportError:  # Python < 3.11
                import tomli as tomllib  # type: ignore[no-redef]
            data = tomllib.loads(text.decode("utf-8"))
    except Exception as e:  # malformed TOML or JSON, whatever the parser's own error class
        raise UsageError(
            f"{p}: malformed {'JSON' if p.suffix.lower() == '.json' else 'TOML'}: {e}"
        ) from None
    if isinstance(data, dict) and set(data) == {"gapath"}:
        data = data["gapath"]
    if not isinstance(data, dict):
        raise UsageError(f"{p}: expected a table of options, got {type(data).__name__}")
    try:
        Config.resolve(data)
    except (TypeError, ValueError) as e:
        raise UsageError(f"{p}: {e}") from None
    return data


def _output(path: str) -> Path:
    """An output file's path, its folder created if missing (``--json out/r.json`` just works)."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    return p


def _progress(total: int):
    try:
        from tqdm import tqdm

        bar = tqdm(total=total, unit="run", file=sys.stderr, dynamic_ncols=True)

        def update(done: int, _total: int) -> None:
            if bar.total != _total:  # a resumed sweep: only the runs still to do
                bar.total = _total
            bar.update(done - bar.n)
            if done == _total:
                bar.close()

        return update
    except ImportError:

        def update(done: int, _total: int) -> None:
            width = 30
            k = width * done // _total
            sys.stderr.write(f"\r[{'#' * k}{'.' * (width - k)}] {done}/{_total} runs")
            if done == _total:
                sys.stderr.write("\n")
            sys.stderr.flush()

        return update


def _plan_scenario(args: argparse.Namespace):
    """The scenario of ``gapath plan``: a JSON file, a map with --start/--goal, or a .scen query.
    Returns (scenario, occupancy map or None)."""
    from . import maps

    given = [x is not None for x in (args.scenario, args.map, args.scen)]
    if args.scen is not None:
        queries = maps.read_scen(args.scen)
        if args.query is None:
            raise UsageError("--scen needs --query N")
        if not 0 <= args.query < len(queries):
            raise UsageError(
                f"{args.scen}: --query {args.query} out of range (0..{len(queries) - 1})"
            )
        map_path = args.map or os.path.join(
            os.path.dirname(args.scen), os.path.basename(queries[args.query]["map"])
        )
        grid = maps.load_movingai_map(map_path)
        q = queries[args.query]
        sc = grid.scenario(
            q["start"],
            q["goal"],
            args.robot_radius or 0.0,
            name=f"{os.path.basename(map_path)}#{args.query}",
            reference={"grid_optimal_length": q["optimal_length"]},
        )
        return sc, grid
    if args.map is not None:
        if given[0]:
            raise UsageError("give a scenario file or --map, not both")
        if args.start is None or args.goal is None:
            raise UsageError("--map needs --start X Y and --goal X Y")
        grid = _load_map(args)
        return grid.scenario(args.start, args.goal, args.robot_radius or 0.0), grid
    if args.scenario is None:
        raise UsageError(
            "give a scenario file, --map FILE --start X Y --goal X Y, or --scen FILE --query N"
        )
    sc = load_scenario(args.scenario)
    if args.robot_radius is not None:
        d = sc.to_dict()
        d["robot_radius"] = args.robot_radius
        from .scenario import Scenario

        sc = Scenario.from_dict(d, source=args.scenario)
    return sc, None


def _bag_source(spec: str) -> Optional[Tuple[str, Optional[str]]]:
    """(file, topic) when --map names a bag or MCAP file (``FILE[:/TOPIC]``), else None."""

    def is_bag(p: str) -> bool:
        return p.lower().endswith((".mcap", ".bag")) or os.path.isdir(p)

    if ":/" in spec:
        left, topic = spec.split(":/", 1)
        if is_bag(left):
            return left, "/" + topic
    return (spec, None) if is_bag(spec) else None


def _load_map(args: argparse.Namespace):
    """The map of --map: a ROS .yaml, a plain image with --resolution (and --origin), a MovingAI
    .map, a numpy .npy grid with --resolution, or an OccupancyGrid in a bag or MCAP file
    (``FILE[:/TOPIC]``); --costmap reads the last two as nav2 cost grids."""
    from . import maps

    bag = _bag_source(args.map)
    if bag is not None:
        if args.resolution is not None or args.origin is not None:
            raise UsageError(f"--resolution/--origin: {args.map} carries its own scale and origin")
        from . import ros

        return ros.read_occupancy_grid(bag[0], bag[1], costmap=getattr(args, "costmap", False))
    if args.map.lower().endswith(".npy"):
        if args.resolution is None:
            raise UsageError("--map FILE.npy needs --resolution (world units per cell)")
        arr = _load_npy(args.map)
        load = maps.from_costmap if getattr(args, "costmap", False) else maps.from_array
        return load(arr, args.resolution, args.origin or (0.0, 0.0), name=args.map)
    if getattr(args, "costmap", False):
        raise UsageError("--costmap is for a bag, an MCAP file or a .npy grid given as --map")
    is_yaml = args.map.lower().endswith((".yaml", ".yml"))
    if args.resolution is None:
        if args.origin is not None:
            raise UsageError("--origin needs --resolution (it places an image map)")
        return maps.load_ros_map(args.map) if is_yaml else maps.load_movingai_map(args.map)
    if is_yaml or args.map.lower().endswith(".map"):
        raise UsageError(
            f"--resolution is for a plain image given as --map; {args.map} carries its own scale"
        )
    return maps.load_image_map(args.map, args.resolution, args.origin or (0.0, 0.0))


def _load_npy(path: str) -> Any:
    """A numpy grid from a .npy file (no pickled objects)."""
    import numpy as np

    data = read_bytes(path)  # a regular file, not too large
    try:
        return np.load(io.BytesIO(data), allow_pickle=False)
    except ValueError as e:
        raise UsageError(f"{path}: not a numpy array file: {e}") from None


def _write_out(path: str, r: Any, grid: Any, step: Optional[float], frame_id: str) -> None:
    """--out: the plan's poses as CSV or JSON, or a nav_msgs/Path in an MCAP file or a bag folder."""
    from . import poses as P

    low = path.lower()
    if step is None and grid is not None:
        step = grid.resolution  # one pose per cell: what a controller following the path expects
    if low.endswith(".csv"):
        P.to_csv(r.poses(step), _output(path))
    elif low.endswith(".json"):
        unit = grid.unit if grid is not None else "units"
        P.to_json(r.poses(step), _output(path), frame_id=frame_id, unit=unit)
    else:
        from . import ros

        ros.write_path(_output(path), r, frame_id=frame_id, step=step)


def _int_at_least(lo: int, what: str) -> Callable[[str], int]:
    """An argparse type: an integer >= lo (argparse turns its error into a one-line usage error)."""

    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
        if v < lo:
            raise argparse.ArgumentTypeError(f"must be at least {lo}, got {v}")
        return v

    return parse


_positive_int = _int_at_least(1, "a positive integer")
_natural = _int_at_least(0, "an integer >= 0")


def _plan_options(args: argparse.Namespace) -> Dict[str, Any]:
    """The options of ``gapath plan``: the config file's, then the flags'."""
    options = load_config(args.config)
    for name in (
        "population_size",
        "max_generations",
        "time_limit_s",
        "safety_margin",
        "preferred_clearance",
        "min_turn_radius",
        "max_speed",
    ):
        v = getattr(args, name)
        if v is not None:
            options[name] = v
    for name in (
        "start_heading",
        "goal_heading",
    ):  # degrees on the command line, radians in the API
        v = getattr(args, name)
        if v is not None:
            # Any number of degrees is a direction: 450 is 90 (the API refuses over a full turn).
            options[name] = math.radians(math.remainder(v, 360.0) if math.isfinite(v) else v)
    if args.footprint is not None:
        options["footprint"] = args.footprint
    if args.reverse:
        options["reverse"] = True
    return options


def _footprint_arg(text: str) -> Dict[str, float]:
    """``--footprint L,W[,OFFSET]``: a rectangle's length, width and rear-axle offset."""
    try:
        v = [float(x) for x in text.split(",")]
    except ValueError:
        v = []
    if len(v) not in (2, 3):
        raise argparse.ArgumentTypeError(
            f"expected LENGTH,WIDTH or LENGTH,WIDTH,REAR_AXLE_OFFSET (numbers), got {text!r}"
        )
    return dict(zip(("length", "width", "rear_axle_offset"), v))


def _plan_all_queries(args: argparse.Namespace, options: Dict[str, Any]) -> int:
    """``gapath plan --scen FILE --all-queries``: every query on one prepared map."""
    import statistics

    from . import maps
    from .workspace import Workspace

    if args.scen is None:
        raise UsageError("--all-queries needs --scen FILE")
    queries = maps.read_scen(args.scen)
    map_path = args.map or os.path.join(
        os.path.dirname(args.scen), os.path.basename(queries[0]["map"]) if queries else ""
    )
    grid = maps.load_movingai_map(map_path)
    ws = Workspace(grid, robot_radius=args.robot_radius, config=options)
    # Many queries on one map: every corner's edges at once (all cores) beat each query's own.
    t0 = time.perf_counter()
    edges = ws.prepare_roadmap()
    t_roadmap = time.perf_counter() - t0
    rows = []
    for k, q in enumerate(queries):
        r = ws.plan(q["start"], q["goal"], method=args.method, seed=args.seed)
        rows.append((k, q, r))
    times = sorted(r.elapsed_s for _, _, r in rows)
    ratios = [
        r.length / q["optimal_length"] for _, q, r in rows if r.feasible and q["optimal_length"]
    ]
    print(f"map          {map_path}  ({len(grid.obstacles)} obstacles)")
    if edges is not None:
        found = f"{edges} edges, every corner's found up front"
        print(f"roadmap      {found} in {t_roadmap * 1e3:.1f} ms")
    print(f"queries      {len(rows)}  method {args.method}  seed {args.seed}")
    print(f"feasible     {sum(r.feasible for _, _, r in rows)} of {len(rows)}")
    if ratios:
        print(
            f"length       / the .scen's octile optimum: median {statistics.median(ratios):.4f},"
            f" max {max(ratios):.4f} (any-angle paths are shorter than octile ones)"
        )
    if times:
        print(
            f"plan time    median {statistics.median(times) * 1e3:.2f} ms,"
            f" p90 {times[int(0.9 * (len(times) - 1))] * 1e3:.2f} ms"
        )
    print("\n".join(_clearance_summary([r for _, _, r in rows], ws.scenario, grid.unit)))
    if args.json:
        out = [
            dict(r.to_dict(), query=k, start=list(q["start"]), goal=list(q["goal"]))
            for k, q, r in rows
        ]
        _output(args.json).write_text(json.dumps(out, indent=1))
    return EXIT_FOUND if all(r.feasible for _, _, r in rows) else EXIT_NO_PATH


def _clearance_summary(results: List[Any], sc: Any, unit: str) -> List[str]:
    """The clearance lines of a many-query report: its smallest and median, and how many paths
    graze (below ``GRAZE_FRACTION`` of the robot's radius)."""
    import statistics

    found = sorted(r.clearance for r in results if r.feasible)
    if not found:
        return []
    lines = [
        f"clearance    smallest {found[0]:.4g} {unit}, median {statistics.median(found):.4g} {unit}"
        f"  (robot radius {sc.robot_radius:g} {unit})"
    ]
    grazing = sum(c < GRAZE_FRACTION * sc.robot_radius for c in found)
    if grazing:
        lines.append(
            f"warning      {grazing} of {len(found)} paths keep less than {GRAZE_FRACTION:.0%} of"
            " the robot's radius: ask for a band with --preferred-clearance D or --safety-margin D"
        )
    return lines


def _plan_report(sc, r, unit: str, timed: bool = False) -> list:
    """The lines ``gapath plan`` prints for one result (lengths in ``unit``; ``timed``: planned
    in time, with its schedule)."""
    sl = sc.shortest_length
    if not sl:
        versus = ""
    elif sc.robot_radius > 0.0 or r.config.safety_margin > 0.0:
        # The reference is a point robot's: a lower bound for a disc, not its optimum.
        versus = f"  (a point robot's shortest is {sl:.3f}: a lower bound only)"
    else:
        versus = f"  (shortest {sl:.3f}, ratio {r.length / sl:.4f})"
    margin, preferred = r.config.safety_margin, r.config.preferred_clearance
    return [
        f"scenario     {sc.name}  ({len(sc.obstacles)} obstacles)",
        f"method       {r.method}  seed {r.seed}",
        f"feasible     {r.feasible}  ({r.status})",
        f"length       {r.length:.3f} {unit}{versus}",
        f"robot        radius {sc.robot_radius:g} {unit}"
        + (f", safety margin {margin:g} {unit}" if margin else "")
        + (f", preferred clearance {preferred:g} {unit}" if preferred else ""),
        f"smoothness   {r.smoothness:.4f} rad  ({r.smoothness * 57.29577951308232:.2f} deg)"
        " mean turning angle",
        f"turning      {r.total_turning:.4f} rad in all, largest {r.max_turn:.4f} rad",
        f"travel time  {r.travel_time:.3f} s  (at {r.config.max_speed:g} {unit}/s,"
        f" {r.config.max_turn_rate:g} rad/s on the spot)",
        f"clearance    {r.clearance:.6g} {unit}  (from the robot's disc to the nearest obstacle)",
        *_graze_warning(sc, r, unit),
        *_drivable_report(r, unit),
        *_schedule_report(r, timed),
        f"generations  {r.generations}",
        f"mutations    {r.mutations}",
        f"waypoints    {len(r.path)}",
        f"time         {r.elapsed_s * 1e3:.2f} ms",
    ]


#: ``gapath plan`` warns when a disc robot's path keeps less than this fraction of its radius.
GRAZE_FRACTION = 0.1


def _graze_warning(sc, r, unit: str) -> list:
    """A warning line when the path all but touches an obstacle (see ``GRAZE_FRACTION``)."""
    if not (r.feasible and sc.robot_radius > 0 and r.clearance < GRAZE_FRACTION * sc.robot_radius):
        return []
    return [
        f"warning      the clearance is below {GRAZE_FRACTION:.0%} of the robot's radius: the path"
        f" grazes an obstacle; ask for a band with --preferred-clearance D (soft) or"
        f" --safety-margin D (hard), in {unit}"
    ]


def _schedule_report(r, timed: bool) -> list:
    """The line about the schedule, when the plan was made in time."""
    if not timed:
        return []
    s = r.schedule
    if s is None:
        return ["arrival      none: no schedule among the moving obstacles within the waits"]
    return [
        f"arrival      {s.arrival:.3f} s among the moving obstacles  (waits {s.waits.sum():.3f} s"
        f" in all, at {s.speed:g} units/s)"
    ]


def _drivable_report(r, unit: str) -> list:
    """The lines about the smoothed path, when the plan had a turning radius."""
    s = r.smooth
    if s is None:
        return []
    if s.drivable:
        verdict = "drivable"
    elif not s.feasible:
        verdict = "NOT drivable: a piece is blocked"
        if r.config.footprint is not None:
            verdict += " (by the footprint's swept area, or a turn on the spot it cannot make)"
    else:
        where = ", ".join(f"({x:.4g}, {y:.4g})" for x, y in s.path[list(s.spot_turns)])
        heading = f"; the {s.heading_failed} heading is not met" if s.heading_failed else ""
        verdict = f"NOT drivable by a car: turns on the spot at {where or 'the ends'}{heading}"
    gears = (
        [
            f"             {s.gear_changes} gear change{'' if s.gear_changes == 1 else 's'},"
            f" {s.reverse_length:.6g} {unit} driven backward"
        ]
        if r.config.reverse
        else []
    )
    fp = r.config.footprint
    footprint = (
        []
        if fp is None
        else [
            f"             footprint of {len(fp.points)} corners, reach {fp.reach:.4g} {unit}: its swept"
            " area checked along every piece"
        ]
    )
    return [
        f"drivable     {s.length:.3f} {unit} of lines and arcs of radius >= {s.min_turn_radius:g}"
        f" {unit}: {verdict}",
        f"             {len(s.pieces)} pieces, {s.pushed} corners pushed outward, clearance"
        f" {s.clearance:.6g} {unit}",
        *gears,
        *footprint,
    ]


def cmd_plan(args: argparse.Namespace) -> int:
    if args.plot:
        _need_matplotlib("--plot")
    if args.all_queries:
        return _plan_all_queries(args, _plan_options(args))
    sc, grid = _plan_scenario(args)
    options = _plan_options(args)
    if args.timed and not sc.dynamic:
        raise UsageError("--timed: the scenario has no moving obstacles to plan around")
    if args.timed and args.static:
        raise UsageError("--timed and --static: choose one")
    # Known motion is planned in time unless told otherwise: a static plan among movers would
    # report a path feasible that meets them later.
    timed = sc.dynamic and not args.static
    r = plan(sc, method=args.method, seed=args.seed, config=options, timed=timed)
    unit = grid.unit if grid is not None else "units"
    print("\n".join(_plan_report(sc, r, unit, timed)))
    if sc.dynamic and args.static:
        movers = sum(1 for o in sc.obstacles if o.moving)
        print(
            f"movers       {movers} moving obstacle(s) planned around where they are at t = 0"
            " only (--static): the path may meet them later"
        )
    if args.json:
        d = r.to_dict()
        d["scenario"] = sc.name
        _output(args.json).write_text(json.dumps(d, indent=1))
    if args.out:
        _write_out(args.out, r, grid, args.out_step, args.frame_id)
    if args.plot:
        _plot_plan(args, sc, r, grid)
    elif args.plot_history:
        raise UsageError("--plot-history: give --plot OUT.png too")
    return plan_exit_code(r)


def _plot_plan(args: argparse.Namespace, sc: Any, r: Any, grid: Any) -> None:
    """``gapath plan --plot``: the path on its map, and the cost curves with --plot-history."""
    from .plot import _pyplot, plot_fitness, plot_map, plot_result, save_figure

    plt = _pyplot()
    if args.plot_history:
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(13, 5.4), width_ratios=(3, 2))
        plot_fitness(r, ax=a2)
    elif grid is not None:  # the map's own shape, the legend beside it
        rows, cols = grid.occupied.shape
        fig, a1 = plt.subplots(figsize=(10.0, max(3.5, 7.4 * rows / max(cols, 1) + 1.0)))
    else:
        fig, a1 = plt.subplots(figsize=(8.5, 5.8))
    if grid is not None:
        plot_map(grid, r, ax=a1, robot_radius=sc.robot_radius)
    else:
        plot_result(sc, r, ax=a1)
    save_figure(fig, str(_output(args.plot)))


#: Exit codes of ``gapath plan``: a feasible path found, none found (the run ended on its own),
#: none found before the time limit; bad input is 2, an internal error 3, Ctrl-C 130.
EXIT_FOUND, EXIT_NO_PATH, EXIT_TIME_LIMIT = 0, 1, 4


def plan_exit_code(r: Any) -> int:
    """``gapath plan``'s exit status for a result (see ``EXIT_FOUND`` and the others)."""
    if r.feasible:
        return EXIT_FOUND
    return EXIT_TIME_LIMIT if r.status == "time_limit" else EXIT_NO_PATH


def _sweep_records(args: argparse.Namespace, scenarios, methods, cfg, out: Path) -> list:
    """The experiment's records from a Dask sweep (``--scheduler``): refused runs listed on stderr and
    left out, the figures' runs replanned here for their whole results."""
    from .distributed import make_client, run_sweep
    from .experiment import run_one

    client = make_client(args.scheduler)
    try:
        names = {sc.name for sc in scenarios}
        if len(names) != len(scenarios):
            raise UsageError("--scheduler: scenarios need distinct names")
        out.mkdir(parents=True, exist_ok=True)
        records = run_sweep(
            scenarios,
            args.seeds,
            cfg,
            client,
            methods=methods,
            batch_size=args.batch_size,
            out=out / "records.jsonl",
            progress=None if args.quiet else _progress(len(scenarios) * args.seeds * len(methods)),
        )
    finally:
        client.close()
    failed = [r for r in records if r.get("status") == "error"]
    for r in failed[:5]:
        print(
            f"gapath: {r['scenario']} ({r['method']}, seed {r['seed']}): {r['error']}",
            file=sys.stderr,
        )
    if failed:
        print(
            f"gapath: {len(failed)} run(s) refused by the planner, left out of the tables",
            file=sys.stderr,
        )
    records = [r for r in records if r.get("status") != "error"]
    # The figures need whole results: replan their few runs here (the planner is deterministic).
    firsts: Dict[int, Any] = {}
    for sc in scenarios:
        firsts.setdefault(len(sc.obstacles), sc)
    by = {(r["scenario"], r["method"], r["seed"]): r for r in records}
    for sc in firsts.values():
        for m in methods:
            if (sc.name, m, 0) in by:
                by[(sc.name, m, 0)]["_result"] = run_one(sc, m, 0, cfg)["_result"]
    return records


def cmd_experiment(args: argparse.Namespace) -> int:
    from .experiment import builtin_scenarios, run_experiment, write_outputs

    if not args.no_figures:
        _need_matplotlib("the experiment's figures (or pass --no-figures)")
    if args.scenarios:
        d = Path(args.scenarios)
        if not d.is_dir():
            raise UsageError(f"{d}: not a directory")
        files = sorted(f for f in d.glob("*.json") if f.name != "index.json")
        if not files:
            raise UsageError(f"{d}: no scenario files (*.json)")
        scenarios = [load_scenario(f) for f in files]
    else:
        scenarios = builtin_scenarios(per_count=args.per_count, seed=args.scenario_seed)
    if args.seeds < 1:
        raise UsageError(f"--seeds: must be at least 1, got {args.seeds}")
    methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    bad = [m for m in methods if m not in METHODS]
    if bad or not methods or len(set(methods)) != len(methods):
        raise UsageError(
            f"--methods: expected distinct names among {', '.join(METHODS)}, got {args.methods!r}"
        )
    cfg = Config.resolve(load_config(args.config))
    out = Path(args.out)
    if args.scheduler:
        records = _sweep_records(args, scenarios, methods, cfg, out)
    else:
        jobs = args.jobs or os.cpu_count() or 1
        total = len(scenarios) * args.seeds * len(methods)
        records = run_experiment(
            scenarios,
            args.seeds,
            methods=methods,
            config=cfg,
            jobs=jobs,
            progress=None if args.quiet else _progress(total),
        )
    summary = write_outputs(records, scenarios, out, figures=not args.no_figures)
    print((out / "table1.md").read_text())
    print((out / "table2.md").read_text())
    c = summary["comparison"]
    if c:
        print(
            f"proposed / traditional: time {c['time_ratio']:.3f} (paper {c['paper_time_ratio']:.3f}), "
            f"length {c['length_ratio']:.3f} (paper {c['paper_length_ratio']:.3f}), "
            f"smoothness {c['smoothness_ratio']:.3f} (paper {c['paper_smoothness_ratio']:.3f}), "
            f"total turning {c['total_turning_ratio']:.3f}, travel time {c['travel_time_ratio']:.3f}"
        )
    print(f"written to {out}/")
    return 0


def cmd_simulate(args: argparse.Namespace) -> int:
    from .simulation import animate, simulate

    if args.animate:
        _need_matplotlib("--animate")
    sc = load_scenario(args.scenario)
    options = load_config(args.config)
    if args.timed and args.static:
        raise UsageError("--timed and --static: choose one")
    sim = simulate(
        sc,
        speed=args.speed,
        dt=args.dt,
        horizon=args.horizon,
        lookahead=args.lookahead,
        method=args.method,
        seed=args.seed,
        timed=False if args.static else (True if args.timed else None),
        switch_margin=args.switch_margin,
        replan_period=args.replan_period,
        wall_limit_s=args.wall_limit,
        **options,
    )
    lat = [r["latency_s"] for r in sim.replans[1:]]
    print(f"scenario       {sc.name}")
    print(
        f"status         {sim.status}  (reached goal: {sim.reached_goal}, collision: {sim.collided}"
        + (f" at t = {sim.collision_time:.2f} s)" if sim.collided else ")")
    )
    print(f"time           {sim.final_time:.2f} s simulated")
    print(f"min clearance  {sim.min_clearance:.4f}")
    print(
        f"replans        {len(sim.replans) - 1}"
        + (f"  (median latency {1e3 * sorted(lat)[len(lat) // 2]:.2f} ms)" if lat else "")
    )
    print(
        f"route switches {sim.route_switches}"
        + ("  (planned in time: waits where the moving obstacles require)" if sim.timed else "")
    )
    if args.json:
        d = {
            "status": sim.status,
            "reached_goal": sim.reached_goal,
            "collided": sim.collided,
            "collision_time": sim.collision_time,
            "min_clearance": sim.min_clearance,
            "final_time": sim.final_time,
            "route_switches": sim.route_switches,
            "timed": sim.timed,
            "replans": sim.replans,
            "trajectory": sim.trajectory.tolist(),
        }
        _output(args.json).write_text(json.dumps(d, indent=1))
    if args.animate:
        animate(sc, sim, str(_output(args.animate)), progress=True)
    if sim.status == "reached":
        return EXIT_FOUND
    return EXIT_TIME_LIMIT if sim.status == "time_limit" else EXIT_NO_PATH


METHOD_HELP = (
    "proposed (default): the paper's improved GA; traditional: its baseline GA; ours: the proposed"
    " GA seeded with the exact roadmap path (the shortest paths) and routes near it"
)
PLAN_EXAMPLES = """examples (examples/ of a checkout; `gapath examples` says where pip put them):
  gapath plan examples/paper_n5.json --plot out/path.png
  gapath plan examples/cluttered_n10.json --method ours --safety-margin 5 --json out/r.json
  gapath plan --map examples/depot.yaml --start 3.3 0.7 --goal 29.65 14.5 --robot-radius 0.2
  gapath plan --map floor.png --resolution 0.05 --start 1 1 --goal 9 4
  gapath plan --scen examples/arena.map.scen --query 7 --method ours
  gapath plan --scen examples/arena.map.scen --all-queries --method ours
  gapath plan --map examples/depot.yaml --start 1 1 --goal 28 14 --out out/plan.csv
  gapath plan --map maps.mcap:/costmap --costmap --start 1 1 --goal 28 14 --out out/plan.mcap

exit status: 0 a feasible path found, 1 none found, 4 the time limit passed before one was found,
2 bad input, 3 an internal error, 130 interrupted. A scenario with moving obstacles is planned in
time (--timed) unless --static is given.
"""


def _front_rows(res, unit: str, limit: int) -> list:
    """The table ``gapath pareto`` prints: ``limit`` paths spread evenly along the front (its two
    ends among them) and the knee, marked."""
    n = len(res)
    knee = res.pick()
    keep = sorted(
        {0, n - 1, res.index(knee)} | {round(i * (n - 1) / max(limit - 1, 1)) for i in range(limit)}
    )
    head = f"  {'#':>3}  {'length':>10}  {'x shortest':>10}  {'turning':>9}  {'clearance':>10}"
    lines = [head, f"  {'':>3}  {unit:>10}  {'':>10}  {'deg':>9}  {unit:>10}"]
    for i in keep:
        m = res[i]
        mark = "  <- knee" if m is knee else ""
        lines.append(
            f"  {i:>3}  {m.length:>10.3f}  {m.length_ratio:>10.4f}"
            f"  {m.total_turning * 57.29577951308232:>9.2f}  {m.clearance:>10.4g}{mark}"
        )
    return lines


def cmd_pareto(args: argparse.Namespace) -> int:
    from .multiobjective import pareto

    if args.plot:
        _need_matplotlib("--plot")
    sc = load_scenario(args.scenario)
    options = load_config(args.config)
    for name in ("population_size", "max_generations", "safety_margin", "time_limit_s"):
        v = getattr(args, name)
        if v is not None:
            options[name] = v
    objectives = [o.strip() for o in args.objectives.split(",") if o.strip()]
    res = pareto(
        sc,
        objectives=objectives,
        seed=args.seed,
        config=options,
        clearance_cap=args.clearance_cap,
        clearance_levels=args.clearance_levels,
    )
    print(f"scenario     {sc.name}  ({len(sc.obstacles)} obstacles)")
    print(f"objectives   {', '.join(res.objectives)}  (all minimised)  seed {res.seed}")
    print(f"status       {res.status} after {res.generations} generations, {res.evaluations} paths")
    print(
        f"shortest     {res.shortest_length:.3f} units (roadmap)  clearance cap {res.clearance_cap:g}"
    )
    print(f"front        {len(res)} feasible paths, hypervolume {res.hypervolume:.4f}")
    print(f"time         {res.elapsed_s * 1e3:.2f} ms")
    if len(res):
        print("\n".join(_front_rows(res, "units", args.rows)))
    if args.json:
        d = res.to_dict()
        d["scenario"] = sc.name
        _output(args.json).write_text(json.dumps(d, indent=1))
    if args.plot:
        from .plot import _pyplot, plot_front, save_figure

        fig, axes = _pyplot().subplots(1, 3, figsize=(16, 5))
        plot_front(sc, res, axes=axes)
        save_figure(fig, str(_output(args.plot)))
    return 0


def cmd_examples(args: argparse.Namespace) -> int:
    from . import examples

    for name in examples.names():
        print(examples.path(name))
    return 0


SHORTEST_EXAMPLES = """examples:
  gapath shortest --map examples/arena.map --start 1 3 --goal 3 1
  gapath shortest --map examples/depot.yaml --start 3.3 0.7 --goal 26.65 14.8 --json out/path.json
  gapath shortest --scen examples/arena.map.scen --json out/arena.json   # every query, in parallel

exact shortest paths of a point robot by the GPPC any-angle rules (gapath_rs.grid); coordinates
are the map's (cells for MovingAI, metres for ROS and images). exit status: 0 every path found,
1 a goal cannot be reached, 4 the time limit passed, 2 bad input."""


def _polyline(p: Any) -> float:
    """The length of a path given as an (n, 2) array."""
    import numpy as np

    return float(np.sum(np.hypot(*np.diff(np.asarray(p, dtype=float), axis=0).T)))


def cmd_shortest(args: argparse.Namespace) -> int:
    import json

    import numpy as np

    from . import maps

    if args.scen:
        if args.start is not None or args.goal is not None:
            raise UsageError("give --start and --goal, or --scen, not both")
        queries = maps.read_scen(args.scen)
        if not queries:
            raise UsageError(f"{args.scen}: no queries")
        if args.map is None:  # the map is looked up beside the .scen
            args.map = os.path.join(os.path.dirname(args.scen), os.path.basename(queries[0]["map"]))
        starts = [q["start"] for q in queries]
        goals = [q["goal"] for q in queries]
    elif args.start is None or args.goal is None:
        raise UsageError("give --start X Y and --goal X Y, or --scen FILE")
    else:
        starts, goals = [tuple(args.start)], [tuple(args.goal)]
    if args.map is None:
        raise UsageError("give the map: --map FILE")
    grid = _load_map(args)
    try:
        if args.scen:
            lengths, paths = grid.shortest_paths(starts, goals, time_limit_s=args.time_limit)
        else:  # one query: its errors name "start" and "goal"
            one = grid.shortest_path(starts[0], goals[0], time_limit_s=args.time_limit)
            paths = [one]
            lengths = np.array([np.nan if one is None else _polyline(one)])
    except TimeoutError as e:
        print(f"gapath: {e}", file=sys.stderr)
        return EXIT_TIME_LIMIT
    unit = grid.unit
    for k, (s, g, n) in enumerate(zip(starts, goals, lengths)):
        what = "no path" if np.isnan(n) else f"length {n:.9f} {unit}, {len(paths[k])} points"
        print(f"{k}\t({s[0]:g}, {s[1]:g}) -> ({g[0]:g}, {g[1]:g})\t{what}")
    if args.json:
        out = [
            {
                "start": list(map(float, s)),
                "goal": list(map(float, g)),
                "length": None if np.isnan(n) else float(n),
                "path": None if p is None else p.tolist(),
            }
            for s, g, n, p in zip(starts, goals, lengths, paths)
        ]
        _output(args.json).write_text(json.dumps({"unit": unit, "queries": out}, indent=1) + "\n")
    return EXIT_NO_PATH if any(np.isnan(lengths)) else EXIT_FOUND


def _need_matplotlib(what: str) -> None:
    """UsageError before a long run when the figures it would end with cannot be drawn."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise UsageError(
            f"{what} needs matplotlib: pip install 'gapath_rs[plot]' (from a clone: pip install"
            " '.[plot]')"
        ) from None


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="gapath", description="Genetic-algorithm path planning (gapath_rs)."
    )
    ap.add_argument("--version", action="version", version=f"gapath_rs {__version__}")
    sub = ap.add_subparsers(dest="command", required=True)

    p = sub.add_parser(
        "plan",
        help="plan one scenario (a JSON file, a map, or a .scen query)",
        epilog=PLAN_EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("scenario", nargs="?", help="scenario JSON file (the format of the README)")
    p.add_argument(
        "--map",
        help="a MovingAI .map, a ROS map_server .yaml, an occupancy image (PGM, PNG, ...) or a"
        " numpy .npy grid with --resolution, or an OccupancyGrid in FILE.mcap[:/TOPIC] or a"
        " rosbag2 folder[:/TOPIC] (gapath_rs[ros])",
    )
    p.add_argument(
        "--resolution",
        type=float,
        metavar="R",
        help="metres per pixel of an image given as --map (dark pixels are occupied, as in ROS)",
    )
    p.add_argument(
        "--origin",
        nargs=2,
        type=float,
        metavar=("X", "Y"),
        help="world position (m) of the image's lower-left corner (default 0 0)",
    )
    p.add_argument(
        "--start",
        nargs=2,
        type=float,
        metavar=("X", "Y"),
        help="start on --map (map units: cells or metres)",
    )
    p.add_argument("--goal", nargs=2, type=float, metavar=("X", "Y"), help="goal on --map")
    p.add_argument(
        "--scen",
        help="a MovingAI .scen file (its map is looked up beside it unless --map is given)",
    )
    p.add_argument("--query", type=int, metavar="N", help="the query of --scen to plan (0-based)")
    p.add_argument(
        "--all-queries",
        action="store_true",
        help="plan every query of --scen on the map prepared once (gapath_rs.Workspace); prints a"
        " summary, and --json writes every result",
    )
    p.add_argument(
        "--robot-radius",
        dest="robot_radius",
        type=float,
        metavar="R",
        help="robot radius, workspace units (default: the scenario's; 0 on a map)",
    )
    p.add_argument("--method", choices=METHODS, default="proposed", help=METHOD_HELP)
    p.add_argument("--seed", type=int, default=0, help="random seed, in [0, 2**64) (default 0)")
    p.add_argument(
        "--config",
        metavar="FILE",
        help="TOML or JSON file of options (population_size, max_generations, ...; see README)",
    )
    p.add_argument(
        "--population-size",
        dest="population_size",
        type=int,
        metavar="N",
        help=f"individuals per generation, at least 2 (default {Config().population_size})",
    )
    p.add_argument(
        "--max-generations",
        dest="max_generations",
        type=int,
        metavar="N",
        help=f"generations bred at most (default {Config().max_generations})",
    )
    p.add_argument(
        "--time-limit",
        dest="time_limit_s",
        type=float,
        metavar="S",
        help="wall-clock limit in seconds (default: none); a run it cuts is not reproducible",
    )
    p.add_argument(
        "--safety-margin",
        dest="safety_margin",
        type=float,
        metavar="D",
        help="keep the robot's disc at least D from every obstacle (workspace units; hard"
        " constraint; default 0)",
    )
    p.add_argument(
        "--preferred-clearance",
        dest="preferred_clearance",
        type=float,
        metavar="D",
        help="penalise clearance below D along the path (workspace units; soft; default 0: off,"
        " except on a map with --robot-radius: one radius, or a costmap's inflation band;"
        " 0 turns it off)",
    )
    p.add_argument(
        "--min-turn-radius",
        dest="min_turn_radius",
        type=float,
        metavar="R",
        help="drivable path: cost and report the path smoothed into lines and arcs of radius >= R"
        " (workspace units; default 0: off)",
    )
    p.add_argument(
        "--start-heading-deg",
        dest="start_heading",
        type=float,
        metavar="DEG",
        help="with --min-turn-radius: leave the start with this heading (degrees, counter-clockwise"
        " from +x; the API's start_heading is in radians; default: any)",
    )
    p.add_argument(
        "--goal-heading-deg",
        dest="goal_heading",
        type=float,
        metavar="DEG",
        help="with --min-turn-radius: reach the goal with this heading (degrees; default: any)",
    )
    p.add_argument(
        "--footprint",
        type=_footprint_arg,
        metavar="L,W[,OFF]",
        help="with --min-turn-radius: a rectangular robot L long and W wide, its back edge OFF"
        " behind the path's point (units; default 0); the drivable path is checked with the area"
        " it sweeps (default: the disc of --robot-radius alone)",
    )
    p.add_argument(
        "--reverse",
        action="store_true",
        help="with --min-turn-radius: a car that may drive backward (Reeds-Shepp connections where"
        " forward ones fail; reverse_penalty and the rest from --config)",
    )
    p.add_argument(
        "--max-speed",
        dest="max_speed",
        type=float,
        metavar="V",
        help=f"robot speed for the travel time and --timed (workspace units per second; default"
        f" {Config().max_speed:g})",
    )
    p.add_argument(
        "--timed",
        action="store_true",
        help="plan in time among the scenario's moving obstacles: cost the earliest arrival at"
        " --max-speed, waits included, and print the schedule (the default when the scenario has"
        " moving obstacles)",
    )
    p.add_argument(
        "--static",
        action="store_true",
        help="plan around the moving obstacles where they are at t = 0 only, not in time (the"
        " path may meet them later; said so in the report)",
    )
    p.add_argument("--plot", metavar="OUT.png", help="write a figure of the path on its map")
    p.add_argument(
        "--plot-history",
        action="store_true",
        help="with --plot: add a panel of the GA's cost per generation",
    )
    p.add_argument("--json", metavar="OUT.json", help="write the full result as JSON")
    p.add_argument(
        "--out",
        metavar="FILE",
        help="write the plan's time-stamped poses (t, x, y, heading): .csv, .json, or a"
        " nav_msgs/Path in FILE.mcap or a new rosbag2 folder (needs gapath_rs[ros])",
    )
    p.add_argument(
        "--out-step",
        type=float,
        metavar="D",
        help="longest gap between poses in --out (map units; default: the map's cell, else the"
        " path's vertices only)",
    )
    p.add_argument(
        "--frame-id", default="map", help="frame_id of --out's messages and JSON (default map)"
    )
    p.add_argument(
        "--costmap",
        action="store_true",
        help="read --map (a bag, MCAP file or .npy grid) as a nav2 costmap: lethal and inscribed"
        " cells are obstacles, the inflation band sets --preferred-clearance",
    )
    p.set_defaults(func=cmd_plan)

    m = sub.add_parser(
        "simulate",
        help="follow the path in a dynamic scenario, replanning when it becomes blocked",
        description="Drive the robot from start to goal among the moving obstacles, in time by"
        " default, every step checked exactly. exit status: 0 the goal reached, 1 not reached"
        " (collision, trapped, or the horizon), 4 the wall-clock limit passed, 2 bad input.",
    )
    m.add_argument(
        "scenario",
        help="scenario JSON file (obstacles may move: velocity, appears_at, disappears_at, or a trajectory)",
    )
    m.add_argument(
        "--speed", type=float, default=10.0, help="robot speed, units per second (default 10)"
    )
    m.add_argument("--dt", type=float, default=0.1, help="time step, seconds (default 0.1)")
    m.add_argument(
        "--horizon", type=float, default=60.0, help="simulated seconds at most (default 60)"
    )
    m.add_argument(
        "--lookahead",
        type=float,
        default=2.0,
        help="seconds of path ahead kept feasible (default 2)",
    )
    m.add_argument("--method", choices=METHODS, default="proposed", help=METHOD_HELP)
    m.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    m.add_argument("--config", metavar="FILE", help="TOML or JSON file of planner options")
    m.add_argument(
        "--timed",
        action="store_true",
        help="plan in time with the obstacles' known motion: wait, or go behind (the default"
        " when the scenario has moving obstacles)",
    )
    m.add_argument(
        "--static",
        action="store_true",
        help="replan in space only, against where the obstacles are and will be within the"
        " look-ahead, instead of planning in time",
    )
    m.add_argument(
        "--switch-margin",
        type=float,
        default=0.1,
        metavar="F",
        help="with --timed: a new route replaces the current one only if it arrives earlier by"
        " this fraction of the remaining time (default 0.1)",
    )
    m.add_argument(
        "--replan-period",
        type=float,
        default=1.0,
        metavar="S",
        help="with --timed: seconds between re-evaluations of the route (default 1)",
    )
    m.add_argument(
        "--wall-limit",
        type=float,
        metavar="S",
        help="stop after S seconds of wall-clock time, planning included (status time_limit;"
        " default: no limit)",
    )
    m.add_argument(
        "--animate", metavar="OUT.gif", help="write an animation of the run (needs Pillow)"
    )
    m.add_argument("--json", metavar="OUT.json", help="write the trajectory and the replans")
    m.set_defaults(func=cmd_simulate)

    e = sub.add_parser(
        "experiment",
        help="the paper's Tables I-II and Fig. 5-7, both methods (and ours on request)",
    )
    e.add_argument(
        "--scenarios",
        metavar="DIR",
        help="scenario files (default: a built-in set like the paper's)",
    )
    e.add_argument(
        "--seeds",
        type=_positive_int,
        default=5,
        metavar="K",
        help="seeds per scenario and method (default 5)",
    )
    e.add_argument(
        "--methods",
        default="traditional,proposed",
        help="comma-separated methods to run (default traditional,proposed: the paper's two; add ours)",
    )
    e.add_argument(
        "--out",
        default="out/experiment",
        metavar="DIR",
        help="output directory (default out/experiment)",
    )
    e.add_argument(
        "--jobs",
        type=_natural,
        default=0,
        metavar="N",
        help="runs in parallel (default: the number of cores)",
    )
    e.add_argument("--config", metavar="FILE", help="TOML or JSON file of options")
    e.add_argument(
        "--per-count",
        type=_positive_int,
        metavar="N",
        default=10,
        help="built-in scenarios per obstacle count (default 10)",
    )
    e.add_argument(
        "--scenario-seed",
        type=_natural,
        default=0,
        metavar="N",
        help="seed of the built-in scenarios (default 0)",
    )
    e.add_argument(
        "--scheduler",
        metavar="ADDR",
        help="run on Dask: local:N (a LocalCluster of N workers) or a scheduler address",
    )
    e.add_argument(
        "--batch-size",
        type=_positive_int,
        default=16,
        metavar="N",
        help="runs per Dask task (default 16)",
    )
    e.add_argument(
        "--no-figures", action="store_true", help="skip the figures (no matplotlib needed)"
    )
    e.add_argument("--quiet", action="store_true", help="no progress bar")
    e.set_defaults(func=cmd_experiment)

    f = sub.add_parser(
        "pareto",
        help="the Pareto front of length, smoothness and clearance (NSGA-II) of one scenario",
    )
    f.add_argument("scenario", help="scenario JSON file (the format of the README)")
    f.add_argument(
        "--objectives",
        default="length,turning,clearance",
        help="comma-separated objectives to minimise: length (÷ shortest), turning (total"
        " turning ÷ pi), clearance (default length,turning,clearance)",
    )
    f.add_argument("--seed", type=int, default=0, help="random seed, in [0, 2**64) (default 0)")
    f.add_argument("--config", metavar="FILE", help="TOML or JSON file of options")
    f.add_argument(
        "--population-size",
        dest="population_size",
        type=int,
        metavar="N",
        help="individuals per generation, at least 2 (default 100 here)",
    )
    f.add_argument(
        "--max-generations",
        dest="max_generations",
        type=int,
        metavar="N",
        help=f"generations bred at most (default {Config().max_generations}; the run stops"
        " earlier once the hypervolume stops growing)",
    )
    f.add_argument(
        "--time-limit",
        dest="time_limit_s",
        type=float,
        metavar="S",
        help="wall-clock limit in seconds (default: none)",
    )
    f.add_argument(
        "--safety-margin",
        dest="safety_margin",
        type=float,
        metavar="D",
        help="every path keeps the robot's disc at least D from obstacles (units; default 0)",
    )
    f.add_argument(
        "--clearance-cap",
        type=float,
        metavar="C",
        help="clearance beyond C counts as C (units; default: 10%% of the shorter side)",
    )
    f.add_argument(
        "--clearance-levels",
        type=int,
        default=16,
        metavar="N",
        help="shortest paths keeping N clearance levels seeded (default 16)",
    )
    f.add_argument(
        "--rows",
        type=_positive_int,
        default=12,
        metavar="N",
        help="paths of the front printed, spread along it, plus the knee (default 12)",
    )
    f.add_argument(
        "--plot",
        metavar="OUT.png",
        help="write a figure: the front's paths on the map and two projections of the front",
    )
    f.add_argument("--json", metavar="OUT.json", help="write the front and its history as JSON")
    f.set_defaults(func=cmd_pareto)

    q = sub.add_parser(
        "shortest",
        help="exact shortest paths on a grid map (GPPC rules): one query or every query of a .scen",
        epilog=SHORTEST_EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    q.add_argument(
        "--map",
        help="a MovingAI .map, a ROS .yaml, an image or .npy grid with --resolution, or an"
        " OccupancyGrid in FILE.mcap[:/TOPIC] or a bag folder[:/TOPIC]",
    )
    q.add_argument("--scen", help="a MovingAI .scen: every query (the map is looked up beside it)")
    q.add_argument("--start", nargs=2, type=float, metavar=("X", "Y"))
    q.add_argument("--goal", nargs=2, type=float, metavar=("X", "Y"))
    q.add_argument("--resolution", type=float, help="metres per pixel of an image map")
    q.add_argument("--origin", nargs=2, type=float, metavar=("X", "Y"), help="of an image map")
    q.add_argument("--time-limit", type=float, metavar="S", help="seconds for all the queries")
    q.add_argument("--json", metavar="OUT.json", help="write the lengths and paths as JSON")
    q.set_defaults(func=cmd_shortest)

    x = sub.add_parser(
        "examples", help="print the paths of the sample scenarios and maps installed with gapath_rs"
    )
    x.set_defaults(func=cmd_examples)
    return ap


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except (UsageError, ValueError, TypeError) as e:
        print(f"gapath: error: {e}", file=sys.stderr)
        return 2
    except ImportError as e:  # the message names the extra to install
        print(f"gapath: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"gapath: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("gapath: interrupted", file=sys.stderr)
        return 130
    except (MemoryError, RecursionError) as e:
        print(
            f"gapath: error: the input needs more than this machine has ({type(e).__name__})",
            file=sys.stderr,
        )
        return 2
    except RuntimeError as e:  # a bug inside the core, reported as such (gapath_rs._core...)
        print(f"gapath: error: {e}", file=sys.stderr)
        return 3


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
