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


def test_found_core_inputs_stay_fixed():
    # Found by benches/fuzz.py (core_environment): a non-finite point reached parry's distance query,
    # whose assertion panicked. Every query now names a non-finite point instead.
    import math

    from gapath_rs.backends import CORE

    env = CORE.core.Environment([0, 0, 10, 10], [], 0.0)
    for call in (
        lambda: env.clearance([(math.nan, 0.0), (1.0, 1.0)]),
        lambda: env.segment_free((0.0, math.inf), (1.0, 1.0)),
        lambda: env.roadmap_path((0.0, 0.0), (math.nan, 1.0)),
        lambda: env.cost([1, 0, 10, 1], [(0.0, 0.0), (math.inf, 1.0)]),
    ):
        with pytest.raises(ValueError, match="must be finite"):
            call()
