"""The counter-based random generator, draw for draw the same as its twin.

Twin: ``rust/src/rng.rs``.

A draw depends only on (seed, generation, individual, stream, counter): the order in which the
population is processed cannot change a result.
"""

MASK = (1 << 64) - 1
GOLDEN = 0x9E3779B97F4A7C15

#: Stream of the initial population, keyed by individual.
INIT = 1
#: Stream of the breeding of one pair of children, keyed by pair.
BREED = 2
#: Stream of the refinement of a timed path's arrival (the core's ``timing::refine``).
TIMING = 3


def mix(z: int) -> int:
    """SplitMix64: one state step (``z + golden``) and the finaliser, on 64-bit words."""
    z = (z + GOLDEN) & MASK
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return z ^ (z >> 31)


class Stream:
    """Uniform draws keyed by (seed, generation, individual, stream)."""

    __slots__ = ("key", "counter")

    def __init__(self, seed: int, generation: int, individual: int, stream: int) -> None:
        self.key = mix(mix(mix(mix(seed) ^ generation) ^ individual) ^ stream)
        self.counter = 0

    def next_u64(self) -> int:
        """The next 64-bit draw of the stream."""
        self.counter += 1
        return mix((self.key + self.counter * GOLDEN) & MASK)

    def uniform(self) -> float:
        """A float in [0, 1): the top 53 bits times 2**-53."""
        return float(self.next_u64() >> 11) * (1.0 / 9007199254740992.0)

    def range(self, lo: float, hi: float) -> float:
        """A float in [lo, hi)."""
        return lo + (hi - lo) * self.uniform()

    def below(self, n: int) -> int:
        """An integer in [0, n); n must be positive."""
        return min(int(self.uniform() * float(n)), n - 1)
