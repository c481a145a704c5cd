"""Experience replay as a preallocated numpy ring buffer.

The tutorial keeps a ``deque`` of Python tuples; every sample then rebuilds numpy
arrays from thousands of small objects. Here a transition is one row of a single
float32 array ``[state, action, reward, next_state, done]`` written in place, so
adding is an index assignment, sampling is one fancy-indexing gather, and the
memory cost is just the numbers themselves. The agent hands that packed batch to
its compiled update as one tensor (each extra argument costs a compiled call time).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from ddpg_tf.checks import as_finite_scalar, as_vector
from ddpg_tf.seeding import SeedLike, make_generator

FIELDS = ("states", "actions", "rewards", "next_states", "dones")


class Batch(tuple):
    """``(states, actions, rewards, next_states, dones)``, unpacked as in the tutorial.

    A prioritized buffer's batch also carries ``weights`` (importance weights, shape
    ``(batch, 1)``) and ``indices`` (the rows drawn, for ``update_priorities``) as
    attributes, so ``states, actions, rewards, next_states, dones = buffer.sample(64)``
    works for either buffer. A uniform buffer's batch has ``None`` for both.
    """

    weights: np.ndarray | None
    indices: np.ndarray | None

    def __new__(cls, fields: tuple, weights: np.ndarray | None = None, indices: np.ndarray | None = None) -> Batch:
        batch = super().__new__(cls, fields)
        batch.weights, batch.indices = weights, indices
        return batch


class UpdateBatches(NamedTuple):
    """What one compiled learning call consumes: packed rows ``(n, batch, width)``.

    ``weights`` (``(n, batch, 1)``) and ``indices`` (``(n, batch)``) are set by a buffer
    that wants the update weighted and its TD errors back (prioritized replay).
    """

    rows: np.ndarray
    weights: np.ndarray | None = None
    indices: np.ndarray | None = None


class ReplayBuffer:
    """Fixed-capacity store of transitions; the oldest are overwritten when full.

    ``state_dim`` and ``action_dim`` may be left out, as in the tutorial's
    ``ReplayBuffer(capacity)``: the arrays are then allocated on the first ``add``
    from the shapes of that transition, and later transitions must match them.

    :param capacity: transitions held at most; the oldest are overwritten after that.
    :param state_dim: length of a state vector (``None``: taken from the first ``add``).
    :param action_dim: length of an action vector (``None``: taken from the first ``add``).
    :param seed: seed of the sampling generator (an int, a SeedSequence or a Generator);
        ``None`` seeds it from numpy's global generator, so ``np.random.seed`` or
        ``keras.utils.set_random_seed`` make the sampling repeat.
    """

    def __init__(
        self,
        capacity: int = 100000,
        state_dim: int | None = None,
        action_dim: int | None = None,
        seed: SeedLike = None,
    ) -> None:
        if int(capacity) < 1:
            raise ValueError(f"capacity must be a positive integer, got {capacity}")
        self.capacity = int(capacity)
        self.state_dim = state_dim
        self.action_dim = action_dim
        self.rng = make_generator(seed)
        self._data: np.ndarray | None = None
        self.columns: dict[str, slice] = {}
        self._next = 0  # slot the next transition is written to
        self._size = 0
        if state_dim is not None and action_dim is not None:
            self._allocate(int(state_dim), int(action_dim))

    def _allocate(self, state_dim: int, action_dim: int) -> None:
        self.state_dim, self.action_dim = state_dim, action_dim
        widths = (state_dim, action_dim, 1, state_dim, 1)
        starts = np.cumsum((0,) + widths)
        self.columns = {name: slice(int(a), int(b)) for name, a, b in zip(FIELDS, starts[:-1], starts[1:])}
        self._data = np.zeros((self.capacity, int(starts[-1])), dtype=np.float32)

    def add(self, state: Any, action: Any, reward: float, next_state: Any, done: bool) -> None:
        """Store one transition. ``done`` means *terminated*: no bootstrapping past it."""
        if self._data is None:
            self._allocate(int(np.size(state)), int(np.size(action)))
        assert self.state_dim is not None and self.action_dim is not None
        # Check everything before writing, so a bad transition leaves the buffer as it was.
        row = np.concatenate([
            as_vector(state, self.state_dim, "state"),
            as_vector(action, self.action_dim, "action"),
            [as_finite_scalar(reward, "reward")],
            as_vector(next_state, self.state_dim, "next_state"),
            [float(bool(done))],
        ])  # fmt: skip
        self._data[self._next] = row
        self._next = (self._next + 1) % self.capacity
        self._size = min(self._size + 1, self.capacity)

    def sample(self, batch_size: int, rng: np.random.Generator | None = None) -> Batch:
        """A batch drawn the way this buffer trains: ``(states, actions, rewards, next_states, dones)``.

        Here uniformly, with replacement, as Stable-Baselines3 does; rewards and dones
        come back shaped ``(batch_size, 1)`` to line up with the critic's output.

        :param batch_size: transitions in the batch (at most ``size()``).
        :param rng: draw from this generator instead of the buffer's own, e.g. for
            diagnostics that must not change which batches training sees.
        """
        return self.uniform_sample(batch_size, rng)

    def uniform_sample(self, batch_size: int, rng: np.random.Generator | None = None) -> Batch:
        """A uniformly drawn batch whatever the buffer's own sampling (for diagnostics and probes)."""
        return Batch(self.split(self._data[self._indices(batch_size, (int(batch_size),), rng)]))

    def sample_packed(self, num_batches: int, batch_size: int) -> np.ndarray:
        """``num_batches`` uniform batches of packed rows, shape ``(num_batches, batch_size, width)``."""
        return self._data[self._indices(batch_size, (int(num_batches), int(batch_size)))]

    def sample_for_update(self, num_batches: int, batch_size: int) -> UpdateBatches:
        """The batches for ``num_batches`` gradient steps, drawn the way this buffer trains."""
        return UpdateBatches(self.sample_packed(num_batches, batch_size))

    def split(self, packed: np.ndarray) -> tuple:
        """Cut packed rows (numpy or TF, any leading axes) into the five named fields."""
        return tuple(packed[..., self.columns[name]] for name in FIELDS)

    @property
    def row_width(self) -> int:
        """Floats per packed transition: ``2 * state_dim + action_dim + 2``."""
        if self.state_dim is None or self.action_dim is None:
            raise ValueError("the buffer's sizes are not known yet: give state_dim and action_dim, or add a transition")
        return 2 * int(self.state_dim) + int(self.action_dim) + 2

    def _indices(self, batch_size: int, shape: tuple[int, ...], rng: np.random.Generator | None = None) -> np.ndarray:
        self._check_batch_size(batch_size)
        return (self.rng if rng is None else rng).integers(0, self._size, size=shape)

    def _check_batch_size(self, batch_size: int) -> None:
        if int(batch_size) < 1:
            raise ValueError(f"batch_size must be a positive integer, got {batch_size}")
        if batch_size > self._size:
            raise ValueError(
                f"cannot sample a batch of {batch_size}: the buffer holds only {self._size} transitions"
            )

    def size(self) -> int:
        """Number of transitions held (the tutorial's method)."""
        return self._size

    def __len__(self) -> int:
        return self._size

    @property
    def nbytes(self) -> int:
        """Bytes held by the preallocated arrays (all of capacity, used or not)."""
        return 0 if self._data is None else self._data.nbytes

    def state_dict(self) -> dict[str, np.ndarray]:
        """The buffer's contents and position as arrays, for ``np.savez``."""
        state = {"capacity": np.array(self.capacity), "next": np.array(self._next), "size": np.array(self._size)}
        if self._data is not None:
            state.update(dims=np.array([self.state_dim, self.action_dim]), data=self._data[: self._size])
        return state

    def load_state_dict(self, state: dict[str, np.ndarray]) -> None:
        """Restore what ``state_dict`` returned (capacity must match)."""
        if int(state["capacity"]) != self.capacity:
            raise ValueError(f"saved buffer has capacity {int(state['capacity'])}, this one {self.capacity}")
        size = int(state["size"])
        self._next, self._size = int(state["next"]), size
        if "dims" in state:
            self._allocate(*(int(d) for d in state["dims"]))
            self._data[:size] = state["data"]
