"""Prioritized experience replay (Schaul et al. 2015, proportional variant).

Transitions are sampled with probability ``p_i^alpha / sum_k p_k^alpha``, where
``p_i = |TD error| + epsilon`` is refreshed after each update; new transitions get
the largest priority seen so far, so each is replayed at least once soon. The
bias this sampling introduces is corrected by importance weights
``(N * P(i))^-beta``, normalised by their maximum, with ``beta`` annealed to 1.
A sum tree makes sampling and priority updates O(log N) instead of O(N).
"""

from __future__ import annotations

import numpy as np

from ddpg_tf.replay_buffer import Batch, ReplayBuffer, UpdateBatches
from ddpg_tf.seeding import SeedLike


class SumTree:
    """A binary tree over ``capacity`` leaves where each node holds the sum of its children.

    Stored as one array: node ``i`` has children ``2i`` and ``2i + 1``, the root is
    node 1 and the leaves start at ``self.leaves`` (a power of two).

    :param capacity: number of leaves used (one per buffer slot).
    """

    def __init__(self, capacity: int) -> None:
        if capacity < 1:
            raise ValueError(f"capacity must be a positive integer, got {capacity}")
        self.capacity = int(capacity)
        self.leaves = 1 << (self.capacity - 1).bit_length()
        self.nodes = np.zeros(2 * self.leaves, dtype=np.float64)

    @property
    def total(self) -> float:
        return float(self.nodes[1])

    def __getitem__(self, indices: np.ndarray) -> np.ndarray:
        return self.nodes[self.leaves + np.asarray(indices)]

    def update(self, indices: np.ndarray, values: np.ndarray) -> None:
        """Set the leaves ``indices`` to ``values`` and refresh every sum above them."""
        indices = np.asarray(indices, dtype=np.int64).ravel()
        values = np.asarray(values, dtype=np.float64).ravel()
        if np.any(values < 0) or not np.all(np.isfinite(values)):
            raise ValueError("priorities must be finite and non-negative")
        if np.any((indices < 0) | (indices >= self.capacity)):
            raise ValueError(f"leaf indices must be in [0, {self.capacity})")
        nodes = np.unique(self.leaves + indices)
        # Duplicate indices: the last value written wins, as with a loop of assignments.
        self.nodes[self.leaves + indices] = values
        while nodes[0] > 1:
            nodes = np.unique(nodes // 2)
            self.nodes[nodes] = self.nodes[2 * nodes] + self.nodes[2 * nodes + 1]

    def find(self, values: np.ndarray) -> np.ndarray:
        """For each value in ``[0, total)``, the leaf whose cumulative-sum interval contains it."""
        values = np.asarray(values, dtype=np.float64).copy()
        nodes = np.ones(values.shape, dtype=np.int64)
        for _ in range(self.leaves.bit_length() - 1):  # one step down per level
            left = 2 * nodes
            go_right = values >= self.nodes[left]
            values = np.where(go_right, values - self.nodes[left], values)
            nodes = np.where(go_right, left + 1, left)
        return np.minimum(nodes - self.leaves, self.capacity - 1)


class PrioritizedReplayBuffer(ReplayBuffer):
    """A ``ReplayBuffer`` that samples by priority and returns importance weights.

    ``sample`` follows the priorities (the tutorial's five-array unpacking still works;
    the weights and indices ride along as ``batch.weights`` and ``batch.indices``);
    ``uniform_sample`` ignores them, for diagnostics.

    :param capacity: transitions held at most.
    :param state_dim: length of a state vector (``None``: taken from the first ``add``).
    :param action_dim: length of an action vector (``None``: taken from the first ``add``).
    :param seed: seed of the sampling generator (``None``: from numpy's global generator).
    :param alpha: how strongly priorities skew sampling: 0 is uniform, 1 fully proportional.
    :param beta: initial importance-weight exponent, annealed linearly to 1.
    :param beta_steps: sampled batches over which ``beta`` reaches 1.
    :param epsilon: added to ``|TD error|`` so that no transition's priority is zero.
    """

    def __init__(
        self,
        capacity: int = 100000,
        state_dim: int | None = None,
        action_dim: int | None = None,
        seed: SeedLike = None,
        alpha: float = 0.6,
        beta: float = 0.4,
        beta_steps: int = 100000,
        epsilon: float = 1e-6,
    ) -> None:
        super().__init__(capacity, state_dim, action_dim, seed)
        if not 0.0 <= alpha <= 1.0 or not 0.0 <= beta <= 1.0:
            raise ValueError(f"need 0 <= alpha <= 1 and 0 <= beta <= 1, got alpha={alpha}, beta={beta}")
        self.alpha, self.beta0, self.beta_steps, self.epsilon = float(alpha), float(beta), int(beta_steps), epsilon
        self.tree = SumTree(self.capacity)
        self.max_priority = 1.0
        self.samples_drawn = 0  # batches sampled so far, for the beta schedule

    @property
    def beta(self) -> float:
        """Importance-sampling exponent, annealed linearly from ``beta`` to 1 over ``beta_steps`` batches."""
        fraction = min(1.0, self.samples_drawn / max(1, self.beta_steps))
        return self.beta0 + fraction * (1.0 - self.beta0)

    def add(self, state, action, reward, next_state, done) -> None:  # noqa: ANN001 - same as the base class
        slot = self._next
        super().add(state, action, reward, next_state, done)
        self.tree.update([slot], [self.max_priority**self.alpha])

    def sample_prioritized(
        self, num_batches: int, batch_size: int, rng: np.random.Generator | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Packed rows ``(n, b, width)``, importance weights ``(n, b, 1)`` and buffer indices ``(n, b)``.

        Each batch is stratified: ``[0, total)`` is cut into ``b`` equal segments and
        one value is drawn uniformly in each, which lowers the variance of the batch.
        """
        self._check_batch_size(batch_size)
        total = self.tree.total
        segments = total / batch_size
        offsets = (self.rng if rng is None else rng).random((int(num_batches), int(batch_size)))
        values = (np.arange(batch_size) + offsets) * segments
        indices = self.tree.find(values.ravel()).reshape(values.shape)
        indices = np.minimum(indices, self._size - 1)  # float round-off at the very end
        probabilities = self.tree[indices] / total
        held = self.tree[np.arange(self._size)]
        min_probability = held[held > 0].min() / total
        beta = self.beta
        weights = (self._size * probabilities) ** (-beta) / (self._size * min_probability) ** (-beta)
        self.samples_drawn += int(num_batches)
        return self._data[indices], weights[..., None].astype(np.float32), indices

    def sample(self, batch_size: int, rng: np.random.Generator | None = None) -> Batch:
        """A batch drawn by priority, with ``.weights`` ``(batch, 1)`` and ``.indices`` ``(batch,)``.

        Counts towards the ``beta`` schedule like the agent's own draws. After a
        gradient step on it, pass ``batch.indices`` and the TD errors to
        ``update_priorities``. ``rng`` draws from another generator than the buffer's.
        """
        rows, weights, indices = self.sample_prioritized(1, batch_size, rng)
        return Batch(self.split(rows[0]), weights[0], indices[0])

    def sample_for_update(self, num_batches: int, batch_size: int) -> UpdateBatches:
        """Prioritized batches with their importance weights, and indices for ``update_priorities``.

        All ``num_batches`` are drawn before the compiled call, so within one call the
        priorities lag by up to ``num_batches - 1`` steps; with one step per call they never lag.
        """
        return UpdateBatches(*self.sample_prioritized(num_batches, batch_size))

    def update_priorities(self, indices: np.ndarray, td_errors: np.ndarray) -> None:
        """Priorities from the latest TD errors: ``(|delta| + epsilon) ** alpha``."""
        priorities = np.abs(np.asarray(td_errors, dtype=np.float64)).ravel() + self.epsilon
        self.max_priority = max(self.max_priority, float(priorities.max()))
        self.tree.update(np.asarray(indices).ravel(), priorities**self.alpha)

    def state_dict(self) -> dict[str, np.ndarray]:
        state = super().state_dict()
        state.update(priorities=self.tree.nodes.copy(), max_priority=np.array(self.max_priority),
                     samples_drawn=np.array(self.samples_drawn))  # fmt: skip
        return state

    def load_state_dict(self, state: dict[str, np.ndarray]) -> None:
        super().load_state_dict(state)
        if "priorities" in state:
            self.tree.nodes[:] = state["priorities"]
            self.max_priority = float(state["max_priority"])
            self.samples_drawn = int(state["samples_drawn"])
