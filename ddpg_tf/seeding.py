"""Random generators that follow either an explicit seed or numpy's global state.

The tutorial drew its noise and its replay batches from the global generators, so
``keras.utils.set_random_seed(n)`` (which seeds Python, numpy and TensorFlow) made a
run repeat. The package gives each component its own ``numpy.random.Generator`` (so
that, for example, logging never shifts the replay sampling); with no seed, those
generators are seeded from numpy's global generator rather than from the operating
system, which keeps that Keras habit working.
"""

from __future__ import annotations

import numpy as np

SeedLike = int | np.random.SeedSequence | np.random.Generator | None


def seed_sequence(seed: int | np.random.SeedSequence | None) -> np.random.SeedSequence:
    """``seed`` as a SeedSequence; ``None`` takes its entropy from numpy's global generator."""
    if isinstance(seed, np.random.SeedSequence):
        return seed
    if seed is None:
        return np.random.SeedSequence(np.random.randint(0, 2**32, size=4, dtype=np.uint64).tolist())
    return np.random.SeedSequence(seed)


def make_generator(seed: SeedLike) -> np.random.Generator:
    """A Generator for ``seed`` (an int, a SeedSequence, a Generator to share, or None as above)."""
    if isinstance(seed, np.random.Generator):
        return seed
    return np.random.default_rng(seed_sequence(seed))
