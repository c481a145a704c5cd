"""The tutorial's rhythm in one TensorFlow call per step: learn_and_act, explore, and train's use of them.

The fusion is only a speed-up: every test here checks that it changes nothing a learner
can see (same weights, losses, actions, noise and returns as the two separate calls).
"""

import gymnasium as gym
import numpy as np
import pytest
import tensorflow as tf
from helpers import agent_with_transitions

import ddpg_tf.training as training
from ddpg_tf import DDPGAgent, train


def filled_agent() -> DDPGAgent:
    return agent_with_transitions(200, hidden_units=(400, 300))  # the tutorial's networks


def weights(agent: DDPGAgent) -> list[np.ndarray]:
    return [w for model in agent.networks().values() for w in model.get_weights()]


def test_learn_and_act_is_an_update_then_get_action_bit_for_bit():
    separate, fused = filled_agent(), filled_agent()
    state = np.array([0.3, -0.2, 0.5], np.float32)
    for _ in range(3):
        losses = separate.update(64)
        action = separate.get_action(state)
        fused_losses, noise_free = fused.learn_and_act(state, 64)
        assert fused_losses == losses
        np.testing.assert_array_equal(fused.explore(noise_free), action)  # same noise draw, same clipping
    for a, b in zip(weights(separate), weights(fused), strict=True):
        np.testing.assert_array_equal(a, b)


def test_learn_and_act_before_the_buffer_holds_a_batch_only_acts():
    agent = DDPGAgent(3, 1, 2.0, seed=0)
    before = weights(agent)
    losses, action = agent.learn_and_act(np.zeros(3), 64)
    assert losses is None
    np.testing.assert_array_equal(action, agent.get_action(np.zeros(3), add_noise=False))
    for a, b in zip(before, weights(agent), strict=True):
        np.testing.assert_array_equal(a, b)


def test_learn_and_act_checks_the_state():
    with pytest.raises(ValueError, match="next_state"):
        filled_agent().learn_and_act(np.zeros(4), 64)


def test_explore_refuses_parameter_noise():
    agent = DDPGAgent(3, 1, 2.0, seed=0, noise_type="parameter")
    with pytest.raises(ValueError, match="get_action"):
        agent.explore(np.zeros(1, np.float32))


@pytest.mark.parametrize("options", [{}, {"noise_type": "ou"}, {"twin_critics": True, "policy_delay": 2}])
def test_train_gives_the_same_run_with_and_without_the_fused_call(monkeypatch, options):
    env = gym.make("Pendulum-v1")
    fused_agent = DDPGAgent.from_env(env, hidden_units=(32, 32), seed=0, **options)
    fused = train(fused_agent, env, 3, max_steps=60, batch_size=32, seed=0, verbose=False)
    monkeypatch.setattr(training, "_acts_and_learns_as_ddpg_agent", lambda agent: False)
    plain_agent = DDPGAgent.from_env(env, hidden_units=(32, 32), seed=0, **options)
    plain = train(plain_agent, env, 3, max_steps=60, batch_size=32, seed=0, verbose=False)
    assert list(fused) == list(plain)
    for a, b in zip(weights(fused_agent), weights(plain_agent), strict=True):
        np.testing.assert_array_equal(a, b)


def test_train_uses_the_fused_call_only_where_it_is_the_same():
    assert training._acts_and_learns_as_ddpg_agent(DDPGAgent(3, 1, 2.0))
    assert not training._acts_and_learns_as_ddpg_agent(DDPGAgent(3, 1, 2.0, noise_type="parameter"))
    assert not training._acts_and_learns_as_ddpg_agent(DDPGAgent(3, 1, 2.0, prioritized_replay=True))
    patched = DDPGAgent(3, 1, 2.0)
    patched.get_action = lambda state, add_noise=True: np.zeros(1, np.float32)
    assert not training._acts_and_learns_as_ddpg_agent(patched)


def test_train_calls_a_subclass_get_action_every_step():
    class CountingAgent(DDPGAgent):
        calls = 0

        def get_action(self, state, add_noise=True):
            CountingAgent.calls += 1
            return super().get_action(state, add_noise)

    env = gym.make("Pendulum-v1")
    train(CountingAgent.from_env(env, hidden_units=(8,), seed=0), env, 2, max_steps=40, batch_size=16, verbose=False)
    assert CountingAgent.calls == 80


def test_compiled_calls_inside_a_gradient_tape_are_watched():
    agent = DDPGAgent(3, 1, 2.0, seed=0, hidden_units=(8,))
    with tf.GradientTape() as tape:
        actions = agent._compiled["policy"](tf.ones((2, 3)))
    gradients = tape.gradient(actions, agent.actor.trainable_variables)
    assert all(g is not None for g in gradients)
