"""Acting through a numpy snapshot of the actor: same actions, never stale weights."""

import gymnasium as gym
import numpy as np
import pytest

from ddpg_tf import Actor, DDPGAgent, train
from ddpg_tf.networks import build_actor


@pytest.mark.parametrize("layer_norm", [False, True])
def test_numpy_forward_matches_the_keras_actor(layer_norm):
    actor = build_actor(Actor(2, [1.0, 3.0], [0.0, -1.0], hidden_units=(32, 16), layer_norm=layer_norm), 4)
    if layer_norm:  # make the normalisation's own weights matter
        for layer in actor.hidden:
            if layer.weights and not hasattr(layer, "kernel"):
                layer.set_weights([w + np.random.default_rng(0).normal(size=w.shape) for w in layer.get_weights()])
    states = np.random.default_rng(1).normal(size=(50, 4)).astype(np.float32) * 3
    np.testing.assert_allclose(actor.numpy_forward()(states), actor(states).numpy(), rtol=1e-4, atol=1e-5)


@pytest.mark.parametrize("noise_type", ["gaussian", "parameter"])
def test_policy_snapshot_acts_like_get_action(noise_type):
    agent = DDPGAgent(3, 1, 2.0, hidden_units=(16, 16), noise_type=noise_type, seed=0)
    state = np.array([0.5, -0.5, 1.0], np.float32)
    np.testing.assert_allclose(agent.policy_snapshot(add_noise=False)(state), agent.get_action(state, False), atol=1e-5)
    noisy = agent.policy_snapshot()(state)
    assert noisy.shape == (1,) and noisy.dtype == np.float32 and -2.0 <= noisy[0] <= 2.0
    if noise_type == "parameter":  # the perturbed actor, not added noise
        np.testing.assert_allclose(noisy, agent.get_action(state), atol=1e-5)
    with pytest.raises(ValueError, match="shape"):
        agent.policy_snapshot()(np.zeros(4))


def test_train_never_acts_with_weights_older_than_the_last_update(countdown_env):
    """Each snapshot remembers the update count it was taken at; acting checks it is current."""
    env = countdown_env(terminate_after=12)
    agent = DDPGAgent.from_env(env, hidden_units=(8,), seed=0)
    taken, original = [], agent.policy_snapshot

    def tracked_snapshot(add_noise=True):
        act, born = original(add_noise), int(agent.critic_optimizer.iterations.numpy())
        taken.append(born)

        def checked(state):
            assert int(agent.critic_optimizer.iterations.numpy()) == born, "acted with a stale snapshot"
            return act(state)

        return checked

    agent.policy_snapshot = tracked_snapshot
    train(agent, env, num_episodes=6, batch_size=8, update_every=5, verbose=False)
    assert int(agent.critic_optimizer.iterations.numpy()) > 0
    assert len(set(taken)) > 5  # new snapshots were taken as the weights changed


def test_update_every_n_still_learns_pendulum_quickly():
    env = gym.make("Pendulum-v1")
    agent = DDPGAgent.from_env(env, seed=0)
    history = train(agent, env, num_episodes=30, seed=0, update_every=50, verbose=False)
    assert np.mean(history[-5:]) > np.mean(history[:5]) + 500
