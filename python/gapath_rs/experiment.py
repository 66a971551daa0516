"""The paper's experiment (Section IV, Tables I-II, Fig. 5-7): both methods on scenarios with 5, 8 and
10 obstacles, K seeds each, summarised as the paper's tables plus the columns it lacks."""

from __future__ import annotations

import csv
import json
import math
import statistics
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Sequence

from ._core import Stream
from .config import Config, check_method
from .planner import plan
from .scenario import Rect, Scenario
from .shortest import shortest_path

#: The paper's main points (Fig. 1): start and target are chosen among them.
MAIN_POINTS = {"A": (50.0, 50.0), "B": (450.0, 50.0), "C": (450.0, 450.0), "D": (50.0, 450.0)}
#: The paper's published figures (Table I: mean over its runs; Table II: per obstacle count).
PAPER_TABLE_I = {
    "traditional": {"time_s": 10.68, "length": 565.0, "smoothness": 7.8},
    "proposed": {"time_s": 8.57, "length": 521.0, "smoothness": 6.5},
}
PAPER_TABLE_II = {
    5: {"generations": 1002, "mutations": 1955, "mean_fitness": 13646},
    8: {"generations": 1008, "mutations": 2056, "mean_fitness": 14283},
    10: {"generations": 1012, "mutations": 2086, "mean_fitness": 16382},
}
STREAM_SCENARIO = 7  # rng stream of the scenario generator (apart from the planner's)


def paper_scenario(n_obstacles: int, index: int, seed: int = 0) -> Scenario:
    """A scenario generated like the paper's: a 500x500 workspace, ``n_obstacles`` random squares
    (side 40-90), start and target two distinct main points A-D, the straight line between them
    blocked, the target reachable; with its exact shortest length as ``reference``."""
    s = Stream(seed, n_obstacles, index, STREAM_SCENARIO)
    names = sorted(MAIN_POINTS)
    for _attempt in range(1000):
        i = s.below(4)
        j = (i + 1 + s.below(3)) % 4
        start, goal = MAIN_POINTS[names[i]], MAIN_POINTS[names[j]]
        obs: List[Rect] = []
        while len(obs) < n_obstacles:
            side = s.range(40.0, 90.0)
            x = s.range(0.0, 500.0 - side)
            y = s.range(0.0, 500.0 - side)
            r = Rect((x, y), (x + side, y + side))
            # Keep the main points (all four) clear by 5 units, as in Fig. 1.
            if any(
                x - 5 <= p[0] <= x + side + 5 and y - 5 <= p[1] <= y + side + 5
                for p in MAIN_POINTS.values()
            ):
                continue
            obs.append(r)
        sc = Scenario(
            bounds=(0, 0, 500, 500),
            start=start,
            goal=goal,
            obstacles=tuple(obs),
            name=f"paper-n{n_obstacles}-i{index}-{names[i]}{names[j]}",
        )
        if sc.core_environment().segment_free(start, goal):
            continue  # the straight line is free: nothing to plan
        sp = shortest_path(sc)
        if sp is None:
            continue
        reference = {
            "shortest_length": sp[0],
            "shortest_path": [list(p) for p in sp[1]],
            "solver": "gapath_rs.shortest",
        }
        return sc.with_ends(reference=reference)
    raise RuntimeError("could not generate a scenario")  # pragma: no cover


def builtin_scenarios(
    counts: Sequence[int] = (5, 8, 10), per_count: int = 10, seed: int = 0
) -> List[Scenario]:
    """The built-in set: ``per_count`` scenarios for each obstacle count, seeded."""
    return [paper_scenario(n, i, seed) for n in counts for i in range(per_count)]


def record(scenario: Scenario, method: str, seed: int, r: Any, wall_s: float) -> Dict[str, Any]:
    """One run as a plain record (the experiment's and the distributed sweep's)."""
    sl = scenario.shortest_length
    return {
        "scenario": scenario.name,
        "n_obstacles": len(scenario.obstacles),
        "method": method,
        "seed": seed,
        "feasible": r.feasible,
        "length": r.length,
        "shortest_length": sl,
        "length_ratio": r.length / sl if sl else None,
        "smoothness": r.smoothness,
        "total_turning": r.total_turning,
        "max_turn": r.max_turn,
        "travel_time": r.travel_time,
        "generations": r.generations,
        "mutations": r.mutations,
        "best_fitness": float(r.best_history[-1]),
        "mean_fitness": float(r.mean_history[-1]),
        "time_s": r.elapsed_s,
        "wall_s": wall_s,
        "status": r.status,
    }


def run_one(scenario: Scenario, method: str, seed: int, config: Config) -> Dict[str, Any]:
    """One run as a plain record, with the whole result under ``_result``."""
    t0 = time.perf_counter()
    r = plan(scenario, method=method, seed=seed, config=config)
    rec = record(scenario, method, seed, r, time.perf_counter() - t0)
    rec["_result"] = r
    return rec


def run_experiment(
    scenarios: Sequence[Scenario],
    seeds: int,
    methods: Sequence[str] = ("traditional", "proposed"),
    config: Optional[Config] = None,
    jobs: int = 1,
    progress: Optional[Callable[[int, int], None]] = None,
) -> List[Dict[str, Any]]:
    """Every method on every scenario with seeds 0..seeds-1; records in input order whatever ``jobs``
    (planner threads; the GIL is released while planning). ``progress(done, total)`` after each run."""
    if isinstance(seeds, bool) or not isinstance(seeds, int) or seeds < 1:
        raise ValueError(f"seeds: expected an integer >= 1 (seeds 0..seeds-1), got {seeds!r}")
    if isinstance(methods, str):
        raise TypeError(f"methods: expected a sequence of method names, got the string {methods!r}")
    for m in methods:
        check_method(m)
    cfg = config or Config()
    tasks = [(sc, m, k) for sc in scenarios for m in methods for k in range(seeds)]
    out: List[Optional[Dict[str, Any]]] = [None] * len(tasks)
    done = 0
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        futures = {pool.submit(run_one, sc, m, k, cfg): i for i, (sc, m, k) in enumerate(tasks)}
        for fut in as_completed(futures):
            out[futures[fut]] = fut.result()
            done += 1
            if progress:
                progress(done, len(tasks))
    return [r for r in out if r is not None]


def table_one(records: Sequence[Dict[str, Any]]) -> List[Dict[str, Any]]:
    """Table I per method: mean time, length, smoothness (mean turning angle, radians and degrees),
    total turning, largest turn and travel time (the default robot: 1 unit/s, 1 rad/s), plus
    feasibility rate and length / shortest (mean ± sd over all runs, median, max). All on the
    canonical paths."""
    rows = []
    for m in sorted({r["method"] for r in records}, reverse=True):
        rs = [r for r in records if r["method"] == m]
        ratios = [r["length_ratio"] for r in rs if r["length_ratio"] is not None]
        rows.append(
            {
                "method": m,
                "runs": len(rs),
                "time_s": statistics.fmean(r["time_s"] for r in rs),
                "time_s_sd": statistics.stdev([r["time_s"] for r in rs]) if len(rs) > 1 else 0.0,
                "length": statistics.fmean(r["length"] for r in rs),
                "length_sd": statistics.stdev([r["length"] for r in rs]) if len(rs) > 1 else 0.0,
                "smoothness_rad": statistics.fmean(r["smoothness"] for r in rs),
                "smoothness_deg": math.degrees(statistics.fmean(r["smoothness"] for r in rs)),
                "total_turning_rad": statistics.fmean(r["total_turning"] for r in rs),
                "max_turn_rad": statistics.fmean(r["max_turn"] for r in rs),
                "travel_time_s": statistics.fmean(r["travel_time"] for r in rs),
                "feasible_rate": sum(r["feasible"] for r in rs) / len(rs),
                "length_ratio_mean": statistics.fmean(ratios) if ratios else None,
                "length_ratio_sd": statistics.stdev(ratios) if len(ratios) > 1 else 0.0,
                "length_ratio_median": statistics.median(ratios) if ratios else None,
                "length_ratio_max": max(ratios) if ratios else None,
            }
        )
    return rows


def table_two(records: Sequence[Dict[str, Any]]) -> List[Dict[str, Any]]:
    """Table II per obstacle count and method: generations, mutations, final mean fitness (means with sd)."""
    rows = []
    for n in sorted({r["n_obstacles"] for r in records}):
        for m in sorted({r["method"] for r in records}, reverse=True):
            rs = [r for r in records if r["n_obstacles"] == n and r["method"] == m]
            if not rs:
                continue
            row: Dict[str, Any] = {"n_obstacles": n, "method": m, "runs": len(rs)}
            for key in ("generations", "mutations", "mean_fitness"):
                v = [float(r[key]) for r in rs]
                row[key] = statistics.fmean(v)
                row[key + "_sd"] = statistics.stdev(v) if len(v) > 1 else 0.0
            row["feasible_rate"] = sum(r["feasible"] for r in rs) / len(rs)
            ratios = [r["length_ratio"] for r in rs if r["length_ratio"] is not None]
            row["length_ratio_mean"] = statistics.fmean(ratios) if ratios else None
            row["length_ratio_sd"] = statistics.stdev(ratios) if len(ratios) > 1 else 0.0
            rows.append(row)
    return rows


def plain(v: Any, sig: int = 4) -> str:
    """A number for a table: at most ``sig`` significant digits, no trailing zeros, never an
    exponent (0.00089, 633.9, 11 448 with a space between thousands); None is a dash."""
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    if (
        isinstance(v, int)
        or (abs(v) >= 10 ** (sig - 1) and float(v).is_integer())
        or abs(v) >= 1000
    ):
        return f"{round(v):,}".replace(",", " ")
    if v == 0:
        return "0"
    digits = max(0, sig - 1 - math.floor(math.log10(abs(v))))
    text = f"{v:.{digits}f}"
    return text.rstrip("0").rstrip(".") if "." in text else text


def percent(v: Optional[float]) -> str:
    """A rate in [0, 1] as a whole percentage."""
    return "–" if v is None else f"{100 * v:.0f}%"


#: Row names of the formatted tables: the paper's methods as run here, and ours.
ROW_NAMES = {
    "traditional": "traditional GA (ours)",
    "proposed": "proposed (ours)",
    "ours": "method ours",
}


def _table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def table_one_markdown(t1: Sequence[Dict[str, Any]]) -> str:
    """Table I as in docs/experiment.md: our methods' means, then the paper's rows."""
    header = [
        "method",
        "time (s)",
        "path length",
        "smoothness (rad / deg, mean turning angle)",
        "total turning (rad)",
        "largest turn (rad)",
        "travel time (s)",
        "feasible",
        "length ÷ shortest, mean ± sd (median, max)",
    ]
    rows = []
    for r in t1:
        ratio = (
            "–"
            if r["length_ratio_mean"] is None
            else f"{r['length_ratio_mean']:.3f} ± {r['length_ratio_sd']:.4f}"
            f" ({r['length_ratio_median']:.3f}, {r['length_ratio_max']:.3f})"
        )
        rows.append(
            [
                ROW_NAMES.get(r["method"], r["method"]),
                plain(r["time_s"], 3),
                plain(r["length"]),
                f"{r['smoothness_rad']:.3f} / {r['smoothness_deg']:.1f}°",
                f"{r['total_turning_rad']:.2f}",
                f"{r['max_turn_rad']:.2f}",
                plain(r["travel_time_s"]),
                percent(r["feasible_rate"]),
                ratio,
            ]
        )
    for m, p in PAPER_TABLE_I.items():
        name = "traditional GA (paper)" if m == "traditional" else f"{m} (paper)"
        rows.append(
            [name, plain(p["time_s"]), plain(p["length"]), plain(p["smoothness"])] + ["–"] * 5
        )
    return _table(header, rows)


def table_two_markdown(t2: Sequence[Dict[str, Any]]) -> str:
    """Table II as in docs/experiment.md: per obstacle count, our methods, then the paper's row."""
    header = [
        "obstacles",
        "method",
        "generations",
        "mutations",
        "mean fitness (final population)",
        "feasible",
        "length ÷ shortest",
    ]
    rows = []
    for n in sorted({r["n_obstacles"] for r in t2}):
        for r in (r for r in t2 if r["n_obstacles"] == n):
            rows.append(
                [
                    str(n),
                    ROW_NAMES.get(r["method"], r["method"]),
                    plain(r["generations"], 3),
                    plain(r["mutations"], 3),
                    plain(r["mean_fitness"], 3),
                    percent(r["feasible_rate"]),
                    "–" if r["length_ratio_mean"] is None else f"{r['length_ratio_mean']:.3f}",
                ]
            )
        if n in PAPER_TABLE_II:
            p = PAPER_TABLE_II[n]
            rows.append(
                [
                    str(n),
                    "proposed (paper)",
                    plain(p["generations"]),
                    plain(p["mutations"]),
                    plain(p["mean_fitness"]),
                    "–",
                    "–",
                ]
            )
    return _table(header, rows)


def write_csv(rows: Sequence[Dict[str, Any]], path: Path) -> None:
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def comparison(t1: Sequence[Dict[str, Any]]) -> Dict[str, float]:
    """The paper's relative claims measured on our runs: proposed / traditional ratios."""
    by = {r["method"]: r for r in t1}
    if not {"proposed", "traditional"} <= set(by):
        return {}
    p, t = by["proposed"], by["traditional"]
    return {
        "time_ratio": p["time_s"] / t["time_s"],
        "length_ratio": p["length"] / t["length"],
        "smoothness_ratio": p["smoothness_rad"] / t["smoothness_rad"]
        if t["smoothness_rad"]
        else math.nan,
        "total_turning_ratio": p["total_turning_rad"] / t["total_turning_rad"]
        if t["total_turning_rad"]
        else math.nan,
        "travel_time_ratio": p["travel_time_s"] / t["travel_time_s"],
        "paper_time_ratio": PAPER_TABLE_I["proposed"]["time_s"]
        / PAPER_TABLE_I["traditional"]["time_s"],
        "paper_length_ratio": PAPER_TABLE_I["proposed"]["length"]
        / PAPER_TABLE_I["traditional"]["length"],
        "paper_smoothness_ratio": PAPER_TABLE_I["proposed"]["smoothness"]
        / PAPER_TABLE_I["traditional"]["smoothness"],
    }


def write_outputs(
    records: Sequence[Dict[str, Any]],
    scenarios: Sequence[Scenario],
    out: Path,
    figures: bool = True,
) -> Dict[str, Any]:
    """Tables as Markdown, CSV and JSON, the runs as JSON, and one figure per obstacle count."""
    out.mkdir(parents=True, exist_ok=True)
    t1, t2 = table_one(records), table_two(records)
    cmp = comparison(t1)
    (out / "table1.md").write_text(table_one_markdown(t1))
    (out / "table2.md").write_text(table_two_markdown(t2))
    write_csv(t1, out / "table1.csv")
    write_csv(t2, out / "table2.csv")
    plain = [{k: v for k, v in r.items() if not k.startswith("_")} for r in records]
    (out / "runs.json").write_text(json.dumps(plain, indent=1))
    summary = {
        "table1": t1,
        "table2": t2,
        "comparison": cmp,
        "paper_table1": PAPER_TABLE_I,
        "paper_table2": {str(k): v for k, v in PAPER_TABLE_II.items()},
    }
    (out / "tables.json").write_text(json.dumps(summary, indent=1))
    report = [
        "# Experiment (Tables I-II)",
        "",
        "## Table I (means over all runs of each method)",
        "",
        table_one_markdown(t1),
        "## Table II (per obstacle count)",
        "",
        table_two_markdown(t2),
        "Our fitness is the dimensionless cost of Eq. 1 as the README defines it (lower is better);"
        " the paper's fitness values are on a scale it does not give. The paper's Tables I and II"
        " are the rows marked (paper).",
        "",
    ]
    if cmp:
        report += [
            "## Proposed / traditional",
            "",
            f"time {cmp['time_ratio']:.3f} (paper {cmp['paper_time_ratio']:.3f}), "
            f"length {cmp['length_ratio']:.3f} (paper {cmp['paper_length_ratio']:.3f}), "
            f"smoothness {cmp['smoothness_ratio']:.3f} (paper {cmp['paper_smoothness_ratio']:.3f}), "
            f"total turning {cmp['total_turning_ratio']:.3f}, "
            f"travel time {cmp['travel_time_ratio']:.3f}",
            "",
        ]
    if figures:
        names = write_figures(records, scenarios, out)
        report += ["## Figures", ""] + [f"![{n}]({n})" for n in names] + [""]
    (out / "report.md").write_text("\n".join(report))
    return summary


#: Each method's colour in the experiment's fitness panels (best solid, mean dashed).
METHOD_COLOURS = {"traditional": "#7f7f7f", "proposed": "#1f77b4", "ours": "#ff7f0e"}


def write_figures(
    records: Sequence[Dict[str, Any]], scenarios: Sequence[Scenario], out: Path
) -> List[str]:
    """Per obstacle count, like Fig. 5-7: the path of each method that ran ((a) traditional, (b)
    proposed, then ours), and a last panel with their fitness curves, for the first scenario of that
    count and seed 0."""
    from .plot import _pyplot, plot_fitness, plot_result, save_figure

    plt = _pyplot()
    by_name = {sc.name: sc for sc in scenarios}
    names = []
    for n in sorted({r["n_obstacles"] for r in records}):
        first = next(r["scenario"] for r in records if r["n_obstacles"] == n)
        runs = {
            r["method"]: r["_result"]
            for r in records
            if r["scenario"] == first and r["seed"] == 0 and "_result" in r
        }
        ran = [m for m in METHOD_COLOURS if m in runs]
        if not ran:
            continue
        fig, axes = plt.subplots(1, len(ran) + 1, figsize=(5.3 * (len(ran) + 1), 5.4))
        for k, (ax, m) in enumerate(zip(axes, ran)):
            plot_result(
                by_name[first],
                runs[m],
                ax=ax,
                title=f"({'abcd'[k]}) {m}: length {runs[m].length:.1f}",
                legend=k == 0,
            )
        fit = axes[-1]
        for m in ran:
            plot_fitness(runs[m], ax=fit, color=METHOD_COLOURS[m], label=m)
            if m == "ours" and len(runs[m].best_history) <= 30:
                # Ours often retraces proposed's curve: hollow squares keep both visible.
                for line in fit.lines[-2:]:
                    line.set_marker("s")
                    line.set_markerfacecolor("none")
                    line.set_markersize(7)
        fit.legend(fontsize=7)
        fit.set_title(f"({'abcd'[len(ran)]}) cost per generation", fontsize=9)
        if max(len(runs[m].best_history) for m in ran) > 30:
            # Short runs (proposed, ours stop in tens of generations) next to a 300-generation
            # traditional one: a log-like axis keeps each visible.
            fit.set_xscale("symlog", linthresh=10)
        fig.suptitle(f"{n} obstacles: {first}")
        name = f"fig_n{n}.png"
        save_figure(fig, str(out / name))
        names.append(name)
    return names
