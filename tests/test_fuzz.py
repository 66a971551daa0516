"""A short fuzz campaign (the long one is benches/fuzz.py): every parser and the core's entry points
either answer or raise ValueError / TypeError; the corpus of once-found cases is replayed."""

from pathlib import Path

import pytest
from fuzz_targets import TARGETS, check
from hypothesis import HealthCheck, given, settings

CORPUS = Path(__file__).parent / "fuzz_corpus"


@pytest.mark.parametrize("target", sorted(TARGETS))
def test_short_campaign(target):
    _, strategy = TARGETS[target]

    @settings(max_examples=150, deadline=None, suppress_health_check=list(HealthCheck))
    @given(strategy)
    def run(value):
        check(target, value)

    run()


@pytest.mark.parametrize(
    "path", sorted(CORPUS.glob("*/*")), ids=lambda p: f"{p.parent.name}/{p.name}"
)
def test_corpus(path):
    check(path.parent.name, path.read_bytes())
