"""The package parts behind the tutorial's "improvements" exercise: PER, parameter noise, layer norm."""

import numpy as np
import pytest
from helpers import agent_with_transitions, weights_of

from ddpg_tf import DDPGAgent, ParameterNoise, PrioritizedReplayBuffer, SumTree
from ddpg_tf.algorithms.prioritized_replay import WeightedBatch


def test_sum_tree_nodes_are_sums_of_their_children():
    tree = SumTree(10)
    rng = np.random.default_rng(0)
    values = rng.random(10)
    tree.update(np.arange(10), values)
    assert tree.total == pytest.approx(values.sum())
    internal = np.arange(1, tree.leaves)
    np.testing.assert_allclose(tree.nodes[internal], tree.nodes[2 * internal] + tree.nodes[2 * internal + 1])
    tree.update([3, 3, 7], [5.0, 2.0, 0.0])  # repeated index: the last value wins
    values[3], values[7] = 2.0, 0.0
    assert tree.total == pytest.approx(values.sum())
    np.testing.assert_allclose(tree[np.arange(10)], values)


def test_sum_tree_find_maps_cumulative_sums_to_leaves():
    tree = SumTree(4)
    tree.update(np.arange(4), [1.0, 0.0, 2.0, 3.0])  # intervals [0,1) [1,1) [1,3) [3,6)
    np.testing.assert_array_equal(tree.find([0.0, 0.99, 1.0, 2.5, 3.0, 5.99]), [0, 0, 2, 2, 3, 3])


def test_sum_tree_rejects_bad_priorities():
    with pytest.raises(ValueError, match="non-negative"):
        SumTree(4).update([0], [np.nan])


def filled_per(n: int = 8, **kwargs) -> PrioritizedReplayBuffer:
    buffer = PrioritizedReplayBuffer(16, state_dim=1, action_dim=1, seed=0, **kwargs)
    for i in range(n):
        buffer.add([i], [0.0], 0.0, [i], False)
    return buffer


def test_sampling_frequencies_follow_priorities_to_the_alpha():
    buffer = filled_per(alpha=0.5)
    td_errors = np.array([1.0, 4.0, 9.0, 16.0, 0.0, 1.0, 4.0, 9.0])
    buffer.update_priorities(np.arange(8), td_errors)
    packed, _, indices = buffer.sample_prioritized(2000, 8)
    frequencies = np.bincount(indices.ravel(), minlength=8) / indices.size
    expected = (td_errors + buffer.epsilon) ** 0.5
    np.testing.assert_allclose(frequencies, expected / expected.sum(), atol=0.01)
    np.testing.assert_array_equal(packed.states[..., 0], indices)  # rows match their indices


def test_new_transitions_get_the_largest_priority_so_far():
    buffer = filled_per(4)
    buffer.update_priorities([0, 1, 2, 3], [0.5, 7.0, 0.1, 0.2])
    buffer.add([9], [0.0], 0.0, [9], False)
    assert buffer.tree[[4]][0] == pytest.approx((7.0 + buffer.epsilon) ** buffer.alpha)


def test_importance_weights_and_beta_annealing():
    buffer = filled_per(4, alpha=1.0, beta=0.5, beta_steps=10)
    buffer.update_priorities(np.arange(4), [1.0, 1.0, 2.0, 4.0])
    _, weights, indices = buffer.sample_prioritized(1, 4)
    probabilities = buffer.tree[indices] / buffer.tree.total
    expected = (4 * probabilities) ** -0.5 / (4 * (1 + buffer.epsilon) / buffer.tree.total) ** -0.5
    np.testing.assert_allclose(weights[..., 0], expected, rtol=1e-5)
    assert weights.max() <= 1.0 + 1e-6
    buffer.sample_prioritized(20, 4)
    assert buffer.beta == 1.0


def per_agent(**kwargs) -> DDPGAgent:
    return agent_with_transitions(100, hidden_units=(16, 16), data_seed=2, **kwargs)


def test_weighted_steps_with_unit_weights_equal_the_uniform_steps():
    uniform, weighted = per_agent(), per_agent(prioritized_replay=True)
    batches = uniform.buffer.sample_batches(2, 32)
    losses = uniform.train_steps(batches)
    weighted_losses, _ = weighted.weighted_train_steps(WeightedBatch(*batches, np.ones((2, 32, 1), np.float32)))
    np.testing.assert_allclose([float(x) for x in losses], [float(x) for x in weighted_losses], rtol=1e-5)
    for a, b in zip(weights_of(uniform), weights_of(weighted), strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-5, atol=1e-6)


def test_prioritized_agent_updates_priorities_from_td_errors():
    agent = per_agent(prioritized_replay=True)
    batches, weights, _ = agent.buffer.sample_prioritized(1, 32)
    states, actions, rewards, next_states, dones = (field[0] for field in batches)
    expected_td = agent.bellman_targets(rewards, next_states, dones).numpy() - agent.critic(states, actions).numpy()
    _, td = agent.weighted_train_steps(WeightedBatch(*batches, weights))
    np.testing.assert_allclose(td.numpy()[0], expected_td[:, 0], rtol=1e-4, atol=1e-5)
    before = agent.buffer.tree.total
    assert agent.update(32) is not None
    assert agent.buffer.tree.total != before


def test_parameter_noise_adapts_towards_the_target_distance():
    agent = per_agent(noise_type="parameter", noise_stddev=0.3)
    assert isinstance(agent.noise, ParameterNoise)
    for _ in range(400):
        agent.end_episode(batch_size=64)
    distances = [agent.noise.distance(agent.buffer.uniform_sample(64).states) for _ in range(5)]
    assert 0.15 < np.mean(distances) < 0.6, distances  # started far away, now near 0.3
    shrunk = per_agent(noise_type="parameter", noise_stddev=0.01)
    start = shrunk.noise.param_stddev
    for _ in range(50):
        shrunk.end_episode(batch_size=64)
    assert shrunk.noise.param_stddev < start  # a small target shrinks the perturbation


def test_parameter_noise_is_consistent_within_an_episode():
    agent = per_agent(noise_type="parameter")
    state = np.array([0.1, 0.2, 0.3], np.float32)
    first, second = agent.get_action(state), agent.get_action(state)
    np.testing.assert_array_equal(first, second)  # one perturbed actor per episode
    assert not np.allclose(first, agent.get_action(state, add_noise=False))
    agent.end_episode()
    assert not np.array_equal(agent.get_action(state), first)


def test_layer_norm_is_not_perturbed():
    agent = per_agent(noise_type="parameter", layer_norm=True)
    for source, target in zip(agent.actor.hidden, agent.perturbed_actor.hidden):
        if not source.weights:  # the ReLU activations
            continue
        same = all(np.array_equal(a, b) for a, b in zip(source.get_weights(), target.get_weights()))
        assert same == (type(source).__name__ == "LayerNormalization")


def test_save_and_load_keep_priorities_and_the_perturbed_actor(tmp_path):
    agent = per_agent(noise_type="parameter", prioritized_replay=True)
    agent.update(32)
    agent.end_episode(32)
    agent.save(tmp_path / "agent")
    loaded = DDPGAgent.load(tmp_path / "agent")
    np.testing.assert_array_equal(loaded.buffer.tree.nodes, agent.buffer.tree.nodes)
    assert loaded.noise.param_stddev == agent.noise.param_stddev
    state = np.array([0.1, 0.2, 0.3], np.float32)
    np.testing.assert_array_equal(loaded.get_action(state), agent.get_action(state))
    assert loaded.update(32) == agent.update(32)
