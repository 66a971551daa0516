"""The command line, through the installed entry point (subprocess)."""

import csv
import json
import shutil
import subprocess
import sys

import pytest
from scenes import EXAMPLES, GAPATH, ROOT
from scenes import run_cli as run


def test_entry_point_is_installed():
    assert GAPATH, "the gapath console script is not on PATH"
    p = subprocess.run(
        [sys.executable, "-m", "gapath_rs", "--version"], capture_output=True, text=True
    )
    assert p.returncode == 0 and "gapath_rs" in p.stdout


def test_plan_writes_json_and_png(tmp_path):
    out_json, out_png = tmp_path / "r.json", tmp_path / "r.png"
    p = run(
        "plan",
        str(EXAMPLES / "paper_n5.json"),
        "--seed",
        "3",
        "--json",
        str(out_json),
        "--plot",
        str(out_png),
    )
    assert p.returncode == 0, p.stderr
    for word in ("feasible", "length", "smoothness", "ratio", "generations", "mutations", "time"):
        assert word in p.stdout
    d = json.loads(out_json.read_text())
    assert d["seed"] == 3 and d["method"] == "proposed" and d["feasible"] is True
    assert d["path"][0] == [50.0, 450.0] and len(d["best_history"]) == d["generations"] + 1
    assert out_png.stat().st_size > 10_000 and out_png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_plan_with_config_files(tmp_path):
    toml = tmp_path / "c.toml"
    toml.write_text("population_size = 8\nmax_generations = 3\n")
    js = tmp_path / "c.json"
    js.write_text(json.dumps({"population_size": 8, "max_generations": 3}))
    outs = []
    for cfg in (toml, js):
        o = tmp_path / f"{cfg.suffix[1:]}.json"
        p = run(
            "plan",
            str(EXAMPLES / "paper_n5.json"),
            "--method",
            "traditional",
            "--config",
            str(cfg),
            "--json",
            str(o),
        )
        # Three generations of a tiny traditional GA need not find a feasible path: exit 1 then.
        r = json.loads(o.read_text())
        assert p.returncode == (0 if r["feasible"] else 1), p.stderr
        outs.append(r)
    assert outs[0]["config"]["population_size"] == 8 and outs[0]["generations"] <= 3
    assert outs[0]["path"] == outs[1]["path"]


@pytest.mark.parametrize(
    "content, name, match",
    [
        (None, "missing.json", "missing.json: cannot read"),
        ("{oops", "bad.json", "bad.json: malformed JSON at line 1"),
        (
            '{"bounds": [0, 0, 10, 10], "start": [1, 1]}',
            "nogoal.json",
            "nogoal.json: goal: missing",
        ),
    ],
)
def test_bad_scenario_files(tmp_path, content, name, match):
    f = tmp_path / name
    if content is not None:
        f.write_text(content)
    p = run("plan", str(f))
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and match in lines[0] and "Traceback" not in p.stderr


@pytest.mark.parametrize(
    "content, suffix, match",
    [
        ("population_size = [", ".toml", "malformed TOML"),
        ('{"population_size": 1}', ".json", "population_size: must be at least 2"),
        ("mutaton_rate = 0.2", ".toml", "unknown config option 'mutaton_rate'"),
    ],
)
def test_bad_config_files(tmp_path, content, suffix, match):
    f = tmp_path / f"cfg{suffix}"
    f.write_text(content)
    p = run("plan", str(EXAMPLES / "paper_n5.json"), "--config", str(f))
    assert p.returncode == 2
    assert len(p.stderr.strip().splitlines()) == 1 and match in p.stderr and str(f) in p.stderr


def test_experiment_tiny(tmp_path):
    cfg = tmp_path / "c.toml"
    cfg.write_text("population_size = 10\nmax_generations = 8\n")
    out = tmp_path / "out"
    p = run(
        "experiment",
        "--per-count",
        "1",
        "--seeds",
        "2",
        "--config",
        str(cfg),
        "--out",
        str(out),
        "--jobs",
        "2",
    )
    assert p.returncode == 0, p.stderr
    runs = json.loads((out / "runs.json").read_text())
    assert len(runs) == 3 * 2 * 2  # 3 obstacle counts x 2 methods x 2 seeds
    t1, t2 = (
        list(csv.DictReader((out / f).read_text().splitlines()))
        for f in ("table1.csv", "table2.csv")
    )
    assert [r["method"] for r in t1] == ["traditional", "proposed"]
    for col in (
        "time_s",
        "length",
        "smoothness_rad",
        "feasible_rate",
        "length_ratio_mean",
        "length_ratio_sd",
    ):
        assert col in t1[0]
    assert {(int(r["n_obstacles"]), r["method"]) for r in t2} == {
        (n, m) for n in (5, 8, 10) for m in ("proposed", "traditional")
    }
    for col in ("generations", "mutations", "mean_fitness", "feasible_rate"):
        assert col in t2[0]
    # The tables agree with the runs they summarise.
    for row in t1:
        rs = [r for r in runs if r["method"] == row["method"]]
        assert float(row["length"]) == pytest.approx(sum(r["length"] for r in rs) / len(rs))
        assert float(row["feasible_rate"]) == pytest.approx(
            sum(r["feasible"] for r in rs) / len(rs)
        )
    for row in t2:
        rs = [
            r
            for r in runs
            if r["method"] == row["method"] and r["n_obstacles"] == int(row["n_obstacles"])
        ]
        assert float(row["generations"]) == pytest.approx(
            sum(r["generations"] for r in rs) / len(rs)
        )
        assert float(row["mutations"]) == pytest.approx(sum(r["mutations"] for r in rs) / len(rs))
    assert all(r["generations"] <= 8 for r in runs)
    assert "| method |" in (out / "table1.md").read_text()
    for n in (5, 8, 10):
        assert (out / f"fig_n{n}.png").stat().st_size > 10_000


def test_experiment_on_a_directory(tmp_path):
    d = tmp_path / "sc"
    d.mkdir()
    shutil.copy(EXAMPLES / "paper_n5.json", d)
    out = tmp_path / "out"
    p = run(
        "experiment",
        "--scenarios",
        str(d),
        "--seeds",
        "1",
        "--out",
        str(out),
        "--no-figures",
        "--quiet",
    )
    assert p.returncode == 0, p.stderr
    assert len(json.loads((out / "runs.json").read_text())) == 2
    p = run("experiment", "--scenarios", str(tmp_path / "none"), "--out", str(out))
    assert p.returncode == 2 and "not a directory" in p.stderr
    p = run(
        "experiment",
        "--scenarios",
        str(d),
        "--seeds",
        "1",
        "--out",
        str(out),
        "--no-figures",
        "--quiet",
        "--methods",
        "traditional,proposed,ours",
    )
    assert p.returncode == 0, p.stderr
    t1 = list(csv.DictReader((out / "table1.csv").read_text().splitlines()))
    assert [r["method"] for r in t1] == ["traditional", "proposed", "ours"]
    assert float(t1[2]["length_ratio_max"]) <= 1.01
    for bad in ("proposed,best", "ours,ours", ","):
        p = run("experiment", "--scenarios", str(d), "--out", str(out), "--methods", bad)
        assert p.returncode == 2 and "--methods" in p.stderr, bad


def test_experiment_on_a_local_dask_cluster(tmp_path):
    pytest.importorskip("dask.distributed")
    out = tmp_path / "out"
    p = run(
        "experiment",
        "--per-count",
        "1",
        "--seeds",
        "2",
        "--scheduler",
        "local:2",
        "--batch-size",
        "3",
        "--out",
        str(out),
        "--quiet",
    )
    assert p.returncode == 0, p.stderr
    lines = (out / "records.jsonl").read_text().splitlines()
    assert len(lines) == 3 * 2 * 2
    local = tmp_path / "local"
    p = run(
        "experiment",
        "--per-count",
        "1",
        "--seeds",
        "2",
        "--out",
        str(local),
        "--quiet",
        "--no-figures",
    )
    a = json.loads((out / "runs.json").read_text())
    b = json.loads((local / "runs.json").read_text())
    keys = ("scenario", "method", "seed", "length", "generations", "mutations", "feasible")
    assert sorted([r[k] for k in keys] for r in a) == sorted([r[k] for k in keys] for r in b)
    assert (out / "fig_n5.png").exists()


def test_a_missing_plot_extra_is_reported_before_the_run_with_one_hint():
    code = (
        "import sys; sys.modules['matplotlib'] = None\n"
        "from gapath_rs.cli import main\n"
        "sys.exit(main(['experiment', '--quiet', '--out', sys.argv[1]]))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code, "unused-out"], capture_output=True, text=True, cwd=ROOT
    )
    assert out.returncode == 2, out.stderr
    assert "needs matplotlib: pip install 'gapath_rs[plot]'" in out.stderr
    assert out.stderr.count("pip install") == 2  # the package form and the clone form, nothing else
    assert "Traceback" not in out.stderr
    assert not (ROOT / "unused-out").exists()  # nothing was run


def test_plan_report_units_and_no_ratio_for_a_disc_robot():
    p = run("plan", str(EXAMPLES / "paper_n5.json"))
    assert p.returncode == 0, p.stderr
    assert "ratio" in p.stdout and "units" in p.stdout
    p = run("plan", str(EXAMPLES / "paper_n5.json"), "--robot-radius", "2")
    assert p.returncode == 0, p.stderr
    # The reference is a point robot's shortest path: a bound, not an optimum, for a disc.
    assert ", ratio" not in p.stdout and "lower bound only" in p.stdout
    clearance = next(line for line in p.stdout.splitlines() if line.startswith("clearance"))
    assert clearance.split()[2] == "units" and float(clearance.split()[1]) >= 0


def test_help_gives_every_default_and_a_lower_bound_message():
    import argparse

    from gapath_rs.cli import build_parser

    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    for name, parser in sub.choices.items():
        for action in parser._actions:
            if action.option_strings and action.default not in (None, False, argparse.SUPPRESS):
                assert action.help and "default" in action.help, (name, action.option_strings)
    text = " ".join(run("plan", "--help").stdout.split())
    for flag in (
        "--population-size N",
        "--max-generations N",
        "--time-limit S",
        "--safety-margin D",
    ):
        i = text.index(flag, text.index("options:"))
        assert "default" in text[i : i + 200], flag
    p = run("plan", str(EXAMPLES / "paper_n5.json"), "--population-size", "-3")
    assert p.returncode == 2 and "population_size: must be at least 2, got -3" in p.stderr


def test_plan_exit_status_and_movers_are_said(tmp_path):
    # Found: 0. A wall with no way through: 1. A limit that passes first: 4.
    assert run("plan", str(EXAMPLES / "paper_n5.json"), "--method", "ours").returncode == 0
    wall = {
        "bounds": [0, 0, 100, 100],
        "start": [10, 50],
        "goal": [90, 50],
        "obstacles": [{"type": "rect", "min": [45, 0], "max": [55, 100]}],
    }
    (tmp_path / "wall.json").write_text(json.dumps(wall))
    p = run("plan", str(tmp_path / "wall.json"), "--method", "ours")
    assert p.returncode == 1, p.stdout + p.stderr
    late = run(
        "plan", str(EXAMPLES / "paper_n5.json"), "--method", "traditional", "--time-limit", "1e-6"
    )
    assert late.returncode == 4, late.stdout + late.stderr
    # Moving obstacles are planned in time by default; --static says what it leaves out.
    timed = run("plan", str(EXAMPLES / "crossing.json"), "--max-speed", "10")
    assert timed.returncode == 0 and "arrival" in timed.stdout, timed.stdout
    static = run("plan", str(EXAMPLES / "crossing.json"), "--static")
    assert "planned around where they are at t = 0 only" in static.stdout, static.stdout
    both = run("plan", str(EXAMPLES / "crossing.json"), "--static", "--timed")
    assert both.returncode == 2 and "choose one" in both.stderr
