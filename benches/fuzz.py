"""The long fuzz campaign (issue: hostile input): every target of tests/fuzz_targets.py on
``--inputs`` generated inputs (default 100 000 each), reporting inputs tried, failures and time.
A failing input is saved under tests/fuzz_corpus/<target>/ so that tests/test_fuzz.py replays it.

    python benches/fuzz.py [--inputs 100000] [--only TARGET] [--json out.json]
"""

import argparse
import hashlib
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from fuzz_targets import TARGETS, check
from hypothesis import HealthCheck, given, settings
from hypothesis.errors import Unsatisfiable

CORPUS = Path(__file__).resolve().parents[1] / "tests" / "fuzz_corpus"


def campaign(target, n):
    _, strategy = TARGETS[target]
    tried = [0]
    failures = []

    @settings(max_examples=n, deadline=None, database=None, suppress_health_check=list(HealthCheck))
    @given(strategy)
    def run(value):
        tried[0] += 1
        try:
            check(target, value)
        except AssertionError as e:  # a failure (check() wraps every unexpected error): keep it
            failures.append((value, f"{type(e).__name__}: {e}"))

    t0 = time.perf_counter()
    try:
        run()
    except Unsatisfiable:
        pass
    for value, _ in failures[:20]:
        if isinstance(value, bytes):
            d = CORPUS / target
            d.mkdir(parents=True, exist_ok=True)
            (d / hashlib.sha1(value).hexdigest()[:12]).write_bytes(value)
    return {
        "target": target,
        "inputs": tried[0],
        "failures": len(failures),
        "first_failure": failures[0][1][:200] if failures else None,
        "seconds": time.perf_counter() - t0,
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--inputs", type=int, default=100_000)
    ap.add_argument("--only")
    ap.add_argument("--json")
    args = ap.parse_args(argv)
    rows = []
    print("| target | inputs | failures | seconds |")
    print("|---|---|---|---|")
    for target in TARGETS:
        if args.only and args.only != target:
            continue
        r = campaign(target, args.inputs)
        rows.append(r)
        print(f"| {target} | {r['inputs']} | {r['failures']} | {r['seconds']:.0f} |", flush=True)
        if r["first_failure"]:
            print(f"  first failure: {r['first_failure']}", flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
