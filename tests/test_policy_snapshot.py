"""Acting through a numpy copy of the actor (ddpg_tf.fast): the same actions, never stale weights."""

import gymnasium as gym
import numpy as np
import pytest
from helpers import with_flipped_actor_loss

from ddpg_tf import Actor, train
from ddpg_tf.fast import FastDDPGAgent, numpy_forward, policy_snapshot
from ddpg_tf.networks import build_actor


@pytest.mark.parametrize("layer_norm", [False, True])
def test_numpy_forward_matches_the_keras_actor(layer_norm):
    actor = build_actor(Actor(2, [1.0, 3.0], [0.0, -1.0], hidden_units=(32, 16), layer_norm=layer_norm), 4)
    if layer_norm:  # make the normalisation's own weights matter
        for layer in actor.hidden:
            if layer.weights and not hasattr(layer, "kernel"):
                layer.set_weights([w + np.random.default_rng(0).normal(size=w.shape) for w in layer.get_weights()])
    states = np.random.default_rng(1).normal(size=(50, 4)).astype(np.float32) * 3
    np.testing.assert_allclose(numpy_forward(actor)(states), actor(states).numpy(), rtol=1e-4, atol=1e-5)


@pytest.mark.parametrize("noise_type", ["gaussian", "parameter"])
def test_policy_snapshot_acts_like_get_action(noise_type):
    agent = FastDDPGAgent(3, 1, 2.0, hidden_units=(16, 16), noise_type=noise_type, seed=0)
    state = np.array([0.5, -0.5, 1.0], np.float32)
    noise_free = policy_snapshot(agent, add_noise=False)(state)
    np.testing.assert_allclose(noise_free, agent.get_action(state, False), atol=1e-5)
    noisy = policy_snapshot(agent)(state)
    assert noisy.shape == (1,) and noisy.dtype == np.float32 and -2.0 <= noisy[0] <= 2.0
    if noise_type == "parameter":  # the perturbed actor, not added noise
        np.testing.assert_allclose(noisy, agent.get_action(state), atol=1e-5)
    with pytest.raises(ValueError, match="shape"):
        policy_snapshot(agent)(np.zeros(4))


@pytest.mark.parametrize("options", [{}, {"prioritized_replay": True}, {"twin_critics": True, "policy_delay": 2}])
def test_train_never_acts_with_weights_older_than_the_last_update(countdown_env, monkeypatch, options):
    """Each numpy copy remembers the update count it was taken at; acting checks it is current."""
    import ddpg_tf.fast.agent as fast_agent
    from ddpg_tf import make_agent

    env = countdown_env(terminate_after=12)
    agent = make_agent(env, fast=True, hidden_units=(8,), seed=0, **options)
    taken, original = [], fast_agent.numpy_forward

    def tracked_forward(actor):
        forward, born = original(actor), int(agent.critic_optimizer.iterations.numpy())
        taken.append(born)

        def checked(state):
            assert int(agent.critic_optimizer.iterations.numpy()) == born, "acted with a stale copy"
            return forward(state)

        return checked

    monkeypatch.setattr(fast_agent, "numpy_forward", tracked_forward)
    train(agent, env, num_episodes=6, batch_size=8, update_every=5, verbose=False)
    assert int(agent.critic_optimizer.iterations.numpy()) > 0
    assert len(set(taken)) > 5  # new copies were taken as the weights changed


@pytest.mark.xla  # a long run: XLA's compiled steps repay their compile time
@pytest.mark.parametrize("agent_class, learns",
                         [(FastDDPGAgent, True), (with_flipped_actor_loss(FastDDPGAgent), False)],
                         ids=["intact", "broken-update"])  # fmt: skip
def test_update_every_n_still_learns_pendulum_quickly(agent_class, learns):
    """30 episodes, 50 updates every 50 steps; the broken update (reversed actor gradient) must fail.

    Networks of 64 and 64 units, as in test_training's learning test; seeds 1 and 2 pass too, and
    at 20 episodes these networks have not learnt yet on every seed.
    """
    env = gym.make("Pendulum-v1")
    agent = agent_class.from_env(env, seed=0, hidden_units=(64, 64))
    history = train(agent, env, num_episodes=30, seed=0, update_every=50, verbose=False)
    assert (np.mean(history[-5:]) > np.mean(history[:5]) + 500) == learns
