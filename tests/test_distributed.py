"""Sweeps on a Dask LocalCluster (2 workers, loopback): the same records as a local sweep, no record
lost or duplicated when a worker dies, and resumable from a half-written file."""

import collections
import json
import os
import signal
import threading

import pytest

pytest.importorskip("dask.distributed")
from dask.distributed import Client, LocalCluster
from gapath_rs.distributed import read_records, run_sweep, same_record
from gapath_rs.experiment import builtin_scenarios

CFG = {"max_generations": 25, "population_size": 16}


@pytest.fixture(scope="module")
def client():
    cluster = LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=":0",  # a free port: None means 8787, which another test may hold
    )
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


@pytest.fixture(scope="module")
def scenarios():
    return builtin_scenarios(per_count=2)


def test_cluster_sweep_matches_local_record_for_record(client, scenarios, tmp_path):
    local = run_sweep(scenarios, 3, CFG)
    dist = run_sweep(scenarios, 3, CFG, client, batch_size=5, out=tmp_path / "r.jsonl")
    assert len(local) == len(dist) == len(scenarios) * 3 * 2
    assert [r["key"] for r in local] == [r["key"] for r in dist]
    assert all(same_record(a, b) for a, b in zip(local, dist))
    assert len(read_records(tmp_path / "r.jsonl")) == len(local)


def test_worker_death_loses_no_record(client, scenarios, tmp_path):
    out = tmp_path / "r.jsonl"
    cfg = {
        "max_generations": 150,
        "population_size": 40,
    }  # traditional runs all 150: batches take a while
    seen = []
    killed = threading.Event()

    def progress(done, total):
        seen.append(done)
        if done == 4 and not killed.is_set():  # runs, not batches: two batches of 2 done
            pids = client.run(os.getpid)
            os.kill(sorted(pids.values())[0], signal.SIGKILL)
            killed.set()

    records = run_sweep(
        scenarios,
        8,
        cfg,
        client,
        methods=("traditional",),
        batch_size=2,
        out=out,
        progress=progress,
    )
    assert killed.is_set()
    keys = [json.loads(line)["key"] for line in out.read_text().splitlines()]
    assert len(keys) == len(set(keys)) == len(scenarios) * 8  # every record exactly once
    local = run_sweep(scenarios, 8, cfg, methods=("traditional",))
    assert all(same_record(a, b) for a, b in zip(local, records))


def test_resume_half_written_sweep(scenarios, tmp_path):
    full = tmp_path / "full.jsonl"
    complete = run_sweep(scenarios, 2, CFG, out=full)
    lines = full.read_text().splitlines()
    half = tmp_path / "half.jsonl"
    half.write_text(
        "\n".join(lines[: len(lines) // 2]) + "\n" + lines[len(lines) // 2][:25]
    )  # a cut-off last line
    calls = []
    # The cut line is reported, on the resume and on every later read of the file.
    with pytest.warns(UserWarning, match="skipped 1 line"):
        resumed = run_sweep(
            scenarios, 2, CFG, out=half, batch_size=4, progress=lambda d, t: calls.append((d, t))
        )
    assert all(same_record(a, b) for a, b in zip(complete, resumed))
    with pytest.warns(UserWarning, match="skipped 1 line"):
        keys = list(read_records(half))
    counts = collections.Counter(
        json.loads(line)["key"]
        for line in half.read_text().splitlines()
        if line.startswith("{") and line.endswith("}")
    )
    assert set(keys) == {r["key"] for r in complete} and max(counts.values()) == 1
    # Progress counts runs, and only the missing half is run (the cut line is not a record).
    missing = len(complete) - len(lines) // 2
    assert calls and all(t == missing for _, t in calls) and calls[-1][0] == missing
    again = []
    with pytest.warns(UserWarning, match="skipped 1 line"):
        run_sweep(scenarios, 2, CFG, out=half, progress=lambda d, t: again.append(d))
    assert again == []  # nothing left to run


def test_sweep_rejects_unnamed_or_duplicate_scenarios(scenarios):
    with pytest.raises(ValueError, match="distinct, non-empty name"):
        run_sweep([scenarios[0], scenarios[0]], 1)
