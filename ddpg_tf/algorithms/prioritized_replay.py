"""Prioritized experience replay (Schaul et al. 2015, proportional variant).

Transitions are sampled with probability ``p_i^alpha / sum_k p_k^alpha``, where
``p_i = |TD error| + epsilon`` is refreshed after each update; new transitions get
the largest priority seen so far, so each is replayed at least once soon. The
bias this sampling introduces is corrected by importance weights
``(N * P(i))^-beta``, normalised by their maximum, with ``beta`` annealed to 1.
A sum tree makes sampling and priority updates O(log N) instead of O(N).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
import tensorflow as tf

from ddpg_tf.agent import DDPGAgent, Losses
from ddpg_tf.replay_buffer import Batch, ReplayBuffer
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

    ``sample`` follows the priorities (a ``Batch``, unpacked as the tutorial's);
    ``sample_prioritized`` also returns the importance weights and the rows drawn, for
    ``update_priorities``; ``uniform_sample`` ignores the priorities, for diagnostics.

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
    ) -> tuple[Batch, np.ndarray, np.ndarray]:
        """Batches ``(n, b, width)`` by priority, importance weights ``(n, b, 1)`` and buffer indices ``(n, b)``.

        Each batch is stratified: ``[0, total)`` is cut into ``b`` equal segments and
        one value is drawn uniformly in each, which lowers the variance of the batch.
        All ``n`` batches are drawn before the update, so within one call of ``n`` steps
        the priorities lag by up to ``n - 1`` steps. Counts towards the ``beta`` schedule.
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
        return self.gather(indices), weights[..., None].astype(np.float32), indices

    def sample(self, batch_size: int) -> Batch:
        """A batch drawn by priority (its weights and indices: ``sample_prioritized``)."""
        batches, _, _ = self.sample_prioritized(1, batch_size)
        return Batch(*(field[0] for field in batches))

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


class WeightedBatch(NamedTuple):
    """A ``Batch`` with each sample's importance weight, shape ``(batch, 1)``."""

    states: Any
    actions: Any
    rewards: Any
    next_states: Any
    dones: Any
    weights: Any


class PrioritizedReplay:
    """Prioritized replay for an agent class: ``class PrioritizedDDPGAgent(PrioritizedReplay, DDPGAgent)``.

    The buffer samples by TD error, the critic's loss weights each sample by its
    importance weight, and after each call the sampled rows get their new priorities.
    """

    handles = DDPGAgent.handles | {"prioritized_replay"}

    def _new_buffer(self) -> PrioritizedReplayBuffer:
        config = self.config
        return PrioritizedReplayBuffer(config.buffer_capacity, self.state_dim, self.action_dim, self.buffer_seed,
                                       config.per_alpha, config.per_beta, config.per_beta_steps)  # fmt: skip

    def update(self, batch_size: int = 64, steps: int = 1) -> tuple[float, float] | None:
        if type(self).train_steps is not DDPGAgent.train_steps:
            raise TypeError(f"{type(self).__name__} overrides train_steps, which prioritized replay does not call: "
                            f"its loop also gathers each step's TD errors. Override weighted_train_steps instead "
                            f"(or train_step, which both loops call)")  # fmt: skip
        if not self.ready_to_learn(batch_size):
            return None
        batches, weights, indices = self.buffer.sample_prioritized(steps, batch_size)
        if not hasattr(self, "_weighted_train_steps"):  # packed rows, as DDPGAgent's compiled update takes them
            self._weighted_train_steps = tf.function(
                lambda rows, weights: self.weighted_train_steps(WeightedBatch(*self.unpack(rows), weights)),
                jit_compile=self.config.jit_compile, input_signature=[self._train_steps.input_signature[0],
                                                                       tf.TensorSpec([None, None, 1], tf.float32)])
        losses, td_errors = self._weighted_train_steps(batches.packed(), weights)
        self.buffer.update_priorities(indices, td_errors.numpy())
        return self._report(losses)

    def weighted_train_steps(self, batches: WeightedBatch) -> tuple[Losses, tf.Tensor]:
        """``train_step`` on each weighted batch in turn; the mean losses and every sample's TD error."""
        steps = tf.shape(batches.states)[0]

        def one_step(i, critic_sum, actor_sum, actor_steps, td_errors):  # a tf.while_loop, as in train_steps
            losses = self.train_step(WeightedBatch(*(field[i] for field in batches)))
            td_errors = td_errors.write(i, self._step_td_errors[:, 0])  # set by critic_loss in this same step
            sums = critic_sum + losses.critic, actor_sum + losses.actor, actor_steps + losses.actor_steps
            return i + 1, *sums, td_errors

        zero = tf.constant(0.0)
        _, critic_sum, actor_sum, actor_steps, td_errors = tf.while_loop(
            lambda i, *carried: i < steps, one_step,
            (tf.constant(0), zero, zero, zero, tf.TensorArray(tf.float32, size=steps)))
        mean = Losses(critic_sum / tf.cast(steps, tf.float32), actor_sum / tf.maximum(actor_steps, 1.0), actor_steps)
        return mean, td_errors.stack()

    def critic_loss(self, batch: WeightedBatch, targets: tf.Tensor) -> tf.Tensor:
        """The mean squared error with each sample weighted, which undoes the bias of sampling by priority.

        Its TD errors, from before the step changes the critic, become the sampled rows' new priorities.
        """
        self._step_td_errors = targets - self.critic(batch.states, batch.actions)
        return self._with_weight_decay(tf.reduce_mean(batch.weights * tf.square(self._step_td_errors)))


class PrioritizedDDPGAgent(PrioritizedReplay, DDPGAgent):
    """``DDPGAgent`` with prioritized replay (``make_agent(..., prioritized_replay=True)`` gives one)."""
