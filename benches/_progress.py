"""A one-line progress counter on stderr for the long benchmarks (stdout keeps the tables)."""

import sys


def progress(label: str, done: int, total: int) -> None:
    """Rewrite the line ``label: done/total``; a newline once done == total."""
    sys.stderr.write(f"\r{label}: {done}/{total}")
    if done >= total:
        sys.stderr.write("\n")
    sys.stderr.flush()
