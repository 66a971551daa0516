"""Sweeps on a Dask cluster (the ``dask`` extra): scenario x method x config x seed runs, sent as tasks
that each plan a batch with ``plan_many`` on a worker's cores, gathered as they finish.

- Scenarios travel as their JSON (a dict), configs as plain dicts; results come back as plain records
  (the records of ``gapath_rs.experiment``), never as pickled Rust objects.
- Faults: tasks lost with a dead worker are recomputed elsewhere (Dask's retries); with ``out`` every
  record is appended to a JSON-lines file as it arrives, and a rerun skips the runs already there.
- ``client=None`` runs the same batches in this process: the reference for "same records".

Records are deterministic except their timing fields (``time_s``, ``wall_s``), which depend on the
machine; ``same_record`` compares the rest. A run is keyed by its scenario's name *and content*
(a hash of its JSON), method, config and seed, so a record of a scenario since changed is not reused.
A scenario the planner refuses (a start inside an obstacle, ...) gives a record with status
``"error"`` and the reason; the sweep goes on. Lines of the records file that are not records of
this version are skipped, with a warning.
"""

from __future__ import annotations

import hashlib
import json
import os
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

from ._text import short_repr
from .config import Config, check_method, check_seed
from .scenario import Scenario

TIMING_FIELDS = ("time_s", "wall_s")
#: Version 2: keys carry the scenario's content hash; error records.
RECORD_VERSION = 2


def _config_dict(c: Union[Config, Mapping[str, Any], None]) -> Dict[str, Any]:
    return Config.resolve(c).to_dict()


def config_id(cfg: Mapping[str, Any]) -> str:
    """A short stable name of a config (hash of its JSON)."""
    return hashlib.sha1(json.dumps(cfg, sort_keys=True).encode()).hexdigest()[:10]


def scenario_id(d: Mapping[str, Any]) -> str:
    """The scenario's name and a short hash of its JSON: ``name#0123456789``."""
    digest = hashlib.sha1(json.dumps(d, sort_keys=True).encode()).hexdigest()[:10]
    return f"{d.get('name', '')}#{digest}"


def run_key(scenario: str, method: str, cfg_id: str, seed: int) -> str:
    """A run's key: scenario id (``scenario_id``), method, config id and seed."""
    return f"{scenario}|{method}|{cfg_id}|{seed}"


def error_record(
    d: Mapping[str, Any], method: str, cid: str, seed: int, e: Exception
) -> Dict[str, Any]:
    """The record of a run the planner refused: status 'error' and the reason."""
    return {
        "version": RECORD_VERSION,
        "key": run_key(scenario_id(d), method, cid, seed),
        "config_id": cid,
        "scenario": d.get("name", ""),
        "method": method,
        "seed": seed,
        "feasible": False,
        "status": "error",
        "error": f"{type(e).__name__}: {e}",
    }


def plan_batch(
    scenario_dicts: Sequence[Mapping[str, Any]],
    method: str,
    cfg: Mapping[str, Any],
    seeds: Sequence[int],
) -> List[Dict[str, Any]]:
    """One task: plan a batch (scenarios given as JSON dicts) with plan_many; plain records back."""
    import time

    from .experiment import record
    from .planner import plan_many

    config = Config.resolve(cfg)
    cid = config_id(config.to_dict())
    try:
        scs = [
            Scenario.from_dict(d, source=str(d.get("name", "<scenario>"))) for d in scenario_dicts
        ]
        t0 = time.perf_counter()
        results = plan_many(scs, method=method, seeds=list(seeds), config=config)
        wall = (time.perf_counter() - t0) / max(1, len(scs))
    except (ValueError, TypeError):
        # One scenario the planner refuses must not sink the batch: plan them one by one.
        return [_plan_one(d, method, config, cid, int(s)) for d, s in zip(scenario_dicts, seeds)]
    out = []
    for d, sc, seed, r in zip(scenario_dicts, scs, seeds, results):
        rec = {
            "version": RECORD_VERSION,
            "key": run_key(scenario_id(d), method, cid, int(seed)),
            "config_id": cid,
        }
        rec.update(record(sc, method, int(seed), r, wall))
        out.append(rec)
    return out


def _plan_one(
    d: Mapping[str, Any], method: str, config: Config, cid: str, seed: int
) -> Dict[str, Any]:
    import time

    from .experiment import record
    from .planner import plan

    try:
        sc = Scenario.from_dict(d, source=str(d.get("name", "<scenario>")))
        t0 = time.perf_counter()
        r = plan(sc, method=method, seed=seed, config=config)
    except (ValueError, TypeError) as e:
        return error_record(d, method, cid, seed, e)
    rec = {
        "version": RECORD_VERSION,
        "key": run_key(scenario_id(d), method, cid, seed),
        "config_id": cid,
    }
    rec.update(record(sc, method, seed, r, time.perf_counter() - t0))
    return rec


def same_record(a: Mapping[str, Any], b: Mapping[str, Any]) -> bool:
    """Equal in everything but the machine-dependent timings."""
    strip = lambda r: {k: v for k, v in r.items() if k not in TIMING_FIELDS}  # noqa: E731
    return strip(a) == strip(b)


def _batches(
    scenarios: Sequence[Scenario],
    seeds: Sequence[int],
    configs: Sequence[Dict[str, Any]],
    methods: Sequence[str],
    batch_size: int,
    done: set,
) -> Tuple[List[Tuple[List[Dict[str, Any]], str, Dict[str, Any], List[int]]], List[str]]:
    """The batches still to run (one method and config per batch) and every run's key in order."""
    dicts = [sc.to_dict() for sc in scenarios]
    order, todo = [], []
    for cfg in configs:
        cid = config_id(cfg)
        for m in methods:
            pending: List[Tuple[Dict[str, Any], int]] = []
            for d in dicts:
                for s in seeds:
                    k = run_key(scenario_id(d), m, cid, int(s))
                    order.append(k)
                    if k not in done:
                        pending.append((d, int(s)))
            for i in range(0, len(pending), batch_size):
                chunk = pending[i : i + batch_size]
                todo.append(([d for d, _ in chunk], m, cfg, [s for _, s in chunk]))
    return todo, order


_NUMBER = (int, float)
_MAYBE_NUMBER = (int, float, type(None))
#: The fields of a run's record and the types each may hold (JSON's null for NaN-free absences).
_RECORD_FIELDS: Dict[str, tuple] = {
    "config_id": (str,),
    "scenario": (str,),
    "n_obstacles": (int,),
    "method": (str,),
    "seed": (int,),
    "feasible": (bool,),
    "length": _NUMBER,
    "shortest_length": _MAYBE_NUMBER,
    "length_ratio": _MAYBE_NUMBER,
    "smoothness": _NUMBER,
    "total_turning": _NUMBER,
    "max_turn": _NUMBER,
    "travel_time": _NUMBER,
    "generations": (int,),
    "mutations": (int,),
    "best_fitness": _NUMBER,
    "mean_fitness": _NUMBER,
    "time_s": _NUMBER,
    "wall_s": _NUMBER,
    "status": (str,),
}
#: Those of a refused run's record (``error_record``).
_ERROR_FIELDS = ("config_id", "scenario", "method", "seed", "feasible", "status")


def _check_output(path: Union[str, "os.PathLike[str]"]) -> None:
    """ValueError unless ``path`` is a regular file or not there yet (a FIFO would block the sweep
    forever, a directory cannot be appended to)."""
    import stat

    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        return
    if not stat.S_ISREG(mode):
        raise ValueError(
            f"out: {os.fspath(path)} is not a regular file (records are appended to one)"
        )


def record_problem(r: Any) -> Optional[str]:
    """Why ``r`` is not a record of this version (None when it is): checked field by field, so a
    line with garbage values is run again rather than taken as a result."""
    if not isinstance(r, dict):
        return "not a JSON object"
    if r.get("version") != RECORD_VERSION:
        return f"not a version-{RECORD_VERSION} record"
    if not isinstance(r.get("key"), str):
        return "no key"
    names = _ERROR_FIELDS if r.get("status") == "error" else tuple(_RECORD_FIELDS)
    for name in names:
        v = r.get(name)
        kinds = _RECORD_FIELDS[name]
        # A bool is an int to isinstance: only "feasible" may hold one.
        if not isinstance(v, kinds) or (isinstance(v, bool) and bool not in kinds):
            return f"field {name!r} holds {short_repr(v)}"
    if r.get("status") == "error" and not isinstance(r.get("error"), str):
        return "field 'error' is not a message"
    return None


def read_records(path: Union[str, "os.PathLike[str]"]) -> Dict[str, Dict[str, Any]]:
    """The records already in a JSON-lines file. A line that is not a record of this version (cut
    short by a crash, foreign, corrupt, not UTF-8, an older version, a field of the wrong type) is
    skipped, so its run is done again, and the skipped lines are reported in one warning naming the
    file, the first line and why."""
    import warnings

    out: Dict[str, Dict[str, Any]] = {}
    if not os.path.exists(path):
        return out
    _check_output(path)
    skipped: List[int] = []
    first_why = ""
    with open(path, "rb") as f:
        for n, raw in enumerate(f, start=1):
            if not raw.strip():
                continue
            try:
                r = json.loads(raw.decode("utf-8"))
                why = record_problem(r)
            except (UnicodeDecodeError, ValueError, RecursionError):
                why = "not JSON"
            if why is not None:
                skipped.append(n)
                first_why = first_why or why
                continue
            out.setdefault(r["key"], r)
    if skipped:
        warnings.warn(
            f"{os.fspath(path)}: skipped {len(skipped)} line(s) that are not version-{RECORD_VERSION}"
            f" records, run again (first: line {skipped[0]}, {first_why})",
            stacklevel=2,
        )
    return out


def run_sweep(
    scenarios: Sequence[Scenario],
    seeds: Union[int, Sequence[int]],
    configs: Union[
        Config, Mapping[str, Any], Sequence[Union[Config, Mapping[str, Any]]], None
    ] = None,
    client: Any = None,
    methods: Sequence[str] = ("traditional", "proposed"),
    batch_size: int = 16,
    out: Optional[Union[str, "os.PathLike[str]"]] = None,
    progress: Optional[Callable[[int, int], None]] = None,
    retries: int = 3,
) -> List[Dict[str, Any]]:
    """Every (scenario, method, config, seed) run, as records in a fixed order (configs, methods,
    scenarios, seeds). ``seeds``: a count (0..K-1) or a list. ``client``: a ``dask.distributed.Client``
    or None (run here). ``out``: a JSON-lines file appended to as results arrive; runs already in it are
    not run again. ``progress(done, total)`` is called as each task (batch) finishes, counting runs
    (the runs still to do, not those found in ``out``)."""
    seed_list, cfgs = _sweep_arguments(scenarios, seeds, configs, methods, batch_size, out)
    have = read_records(out) if out is not None else {}
    todo, order = _batches(scenarios, seed_list, cfgs, methods, batch_size, set(have))
    sink = _open_sink(out)
    done = 0
    total = sum(len(batch[3]) for batch in todo)

    def keep(records: Iterable[Dict[str, Any]]) -> None:
        for r in records:
            if r["key"] in have:
                continue  # a batch computed twice (a retried task) is recorded once
            have[r["key"]] = r
            if sink is not None:
                sink.write(json.dumps(r) + "\n")
        if sink is not None:
            sink.flush()
            os.fsync(sink.fileno())

    def finished(records: Iterable[Dict[str, Any]], runs: int) -> None:
        nonlocal done
        keep(records)
        done += runs
        if progress:
            progress(done, total)

    try:
        if client is None:
            for batch in todo:
                finished(plan_batch(*batch), len(batch[3]))
        else:
            from dask.distributed import as_completed

            futures = [
                client.submit(plan_batch, *batch, retries=retries, pure=False) for batch in todo
            ]
            sizes = {fut.key: len(batch[3]) for fut, batch in zip(futures, todo)}
            for fut in as_completed(futures):
                finished(fut.result(), sizes[fut.key])
    finally:
        if sink is not None:
            sink.close()
    return [have[k] for k in order]


def _sweep_arguments(scenarios, seeds, configs, methods, batch_size, out) -> Tuple[List[int], list]:
    """``run_sweep``'s arguments checked: the seeds as a list and the configs as dicts."""
    names = [sc.name for sc in scenarios]
    if len(set(names)) != len(names) or not all(names):
        raise ValueError(
            "scenarios: every scenario needs a distinct, non-empty name (records are keyed by it)"
        )
    if isinstance(seeds, int) and not isinstance(seeds, bool):
        if seeds < 1:
            raise ValueError(f"seeds: a count must be at least 1 (seeds 0..seeds-1), got {seeds}")
        seed_list = list(range(seeds))
    else:
        seed_list = [check_seed(s) for s in seeds]
        if not seed_list:
            raise ValueError("seeds: the list is empty: no run to do")
    if isinstance(methods, str):
        raise TypeError(f"methods: expected a sequence of method names, got the string {methods!r}")
    for m in methods:
        check_method(m)
    if out is not None:
        _check_output(out)
    if isinstance(configs, (Config, Mapping)) or configs is None:
        cfgs = [_config_dict(configs)]
    else:
        cfgs = [_config_dict(c) for c in configs]
    if batch_size < 1:
        raise ValueError(f"batch_size: must be at least 1, got {batch_size}")
    return seed_list, cfgs


def _open_sink(out: Any) -> Any:
    """The records file opened to append (None without one), a line cut short by a crash ended."""
    if out is None:
        return None
    sink = open(out, "a", encoding="utf-8")
    if sink.tell() > 0:
        with open(out, "rb") as f:
            f.seek(-1, os.SEEK_END)
            if f.read(1) != b"\n":
                sink.write("\n")  # end a line cut short by a crash before appending
    return sink


def make_client(scheduler: str) -> Any:
    """A Dask client for ``--scheduler``: ``local:N`` starts a LocalCluster of N worker processes on
    this machine (one thread each; the planner's own threads do the rest), anything else is the
    address of a running scheduler (``tcp://host:8786``)."""
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:  # pragma: no cover - depends on the installation
        raise ImportError("distributed sweeps need Dask: pip install 'gapath_rs[dask]'") from None
    if scheduler.startswith("local:"):
        try:
            n = int(scheduler.split(":", 1)[1])
        except ValueError:
            raise ValueError(f"--scheduler: expected local:N, got {scheduler!r}") from None
        if n < 1:
            raise ValueError(f"--scheduler: local:N needs N >= 1, got {n}")
        cluster = LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=":0",  # a free port: None means 8787, which a second sweep finds taken
        )
        return Client(cluster)
    return Client(scheduler)
