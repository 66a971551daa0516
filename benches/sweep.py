"""Wall time of a sweep locally (one process) vs on a 2-worker Dask LocalCluster, and the scheduling
overhead per task.

    python benches/sweep.py [--runs 2000] [--batch-size 16]
"""

import argparse
import statistics
import sys
import time

from dask.distributed import Client, LocalCluster
from gapath_rs.distributed import run_sweep, same_record
from gapath_rs.experiment import builtin_scenarios


def noop(x):
    return x


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--runs", type=int, default=2000)
    ap.add_argument("--batch-size", type=int, default=16)
    ap.add_argument(
        "--rayon-threads",
        help="RAYON_NUM_THREADS for this process and the workers (default: all cores)",
    )
    args = ap.parse_args(argv)
    if args.rayon_threads:
        import os

        os.environ["RAYON_NUM_THREADS"] = (
            args.rayon_threads
        )  # before any planning; workers inherit it
    scs = builtin_scenarios(per_count=10)  # 30 scenarios x 2 methods
    seeds = -(-args.runs // (len(scs) * 2))
    cfg = {"max_generations": 100}
    t0 = time.perf_counter()
    local = run_sweep(scs, seeds, cfg, batch_size=args.batch_size)
    t_local = time.perf_counter() - t0
    cluster = LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    )
    client = Client(cluster)
    try:
        client.submit(noop, 0).result()  # workers up
        t0 = time.perf_counter()
        dist = run_sweep(scs, seeds, cfg, client, batch_size=args.batch_size)
        t_dist = time.perf_counter() - t0
        n = 2000
        t0 = time.perf_counter()
        client.gather(client.map(noop, range(n), pure=False))
        overhead = (time.perf_counter() - t0) / n
        lat = []
        for i in range(50):
            t1 = time.perf_counter()
            client.submit(noop, i, pure=False).result()
            lat.append(time.perf_counter() - t1)
    finally:
        client.close()
        cluster.close()
    assert all(same_record(a, b) for a, b in zip(local, dist))
    print(
        f"runs {len(local)} ({len(scs)} scenarios x 2 methods x {seeds} seeds, max_generations 100),"
        f" batch size {args.batch_size}"
    )
    print(f"RAYON_NUM_THREADS={__import__('os').environ.get('RAYON_NUM_THREADS', 'all cores')}")
    print(f"local, one process:                      {t_local:.2f} s")
    print(
        f"LocalCluster, 2 worker processes:        {t_dist:.2f} s  (ratio local/cluster {t_local / t_dist:.2f})"
    )
    print(
        f"scheduling overhead: {1e3 * overhead:.3f} ms per task (throughput of {n} no-op tasks), "
        f"{1e3 * statistics.median(lat):.2f} ms round trip (median of 50)"
    )
    print("records identical (timings aside):", True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
