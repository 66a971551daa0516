"""Fixtures, hypothesis profiles and the twin marker; the shared helpers are in ``scenes.py``."""

import inspect
import os
import re
import subprocess

import gapath_rs
import pytest
from hypothesis import HealthCheck, settings
from scenes import EXAMPLES

# CI: a fixed, bounded number of examples and no deadline (shared machines are noisy).
settings.register_profile(
    "ci",
    max_examples=60,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile("fuzz", max_examples=2000, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

# Python 3.11 spawns by vfork with the GIL released; with the docs tests' threads spawning at once,
# a child's exec failed once in CI with EFAULT ("Bad address"). fork is CPython's failsafe (gh-91401).
if hasattr(subprocess, "_USE_VFORK"):
    subprocess._USE_VFORK = False  # type: ignore[misc]


@pytest.fixture(scope="session")
def paper_example():
    return gapath_rs.load_scenario(EXAMPLES / "paper_n5.json")


#: What a test that holds the Rust core against its pure-Python twin names in its code: the
#: REFERENCE backend, the reference package (``reference.x``, not ``sc.reference``) or the core's
#: cross-check entry points.
TWIN_CODE = re.compile(r"REFERENCE|gapath_rs\.reference|(?<![\w.])reference\.|_core\.testing")


def pytest_collection_modifyitems(config, items):
    """Mark the twin-agreement tests ``twin`` (by what their code names), so that a developer can
    run the rest quickly: ``pytest -m "not twin"`` (CI runs all)."""
    for item in items:
        fn = getattr(item, "function", None)
        try:
            code = inspect.getsource(fn) if fn is not None else ""
        except (OSError, TypeError):
            continue
        if TWIN_CODE.search(code):
            item.add_marker(pytest.mark.twin)
