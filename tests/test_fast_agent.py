"""ddpg_tf.fast: the same losses, weights, actions and returns as the readable agents, only faster.

Each test runs a readable agent and its fast twin from the same seed and asserts that
nothing a learner can see differs, bit for bit.
"""

import gymnasium as gym
import numpy as np
import pytest
import tensorflow as tf
from helpers import agent_with_transitions, weights_of

from ddpg_tf import DDPGAgent, TD3Agent, train
from ddpg_tf.algorithms.factory import agent_class, make_agent
from ddpg_tf.fast import FastDDPGAgent, FastPrioritizedDDPGAgent, FastTD3Agent

# Under XLA, as a learner's agents run: the fast agents' compiled programs, and the readable agents'
# of every option set, are compiled here whatever the suite's default (conftest.py).
pytestmark = pytest.mark.xla

TD3 = {"twin_critics": True, "target_policy_noise": 0.2, "policy_delay": 2}
# Options that touch different parts of the agent share a run (each run compiles its agents' programs anew).
# TD3's set goes through the fused update in the tutorial's rhythm, so it carries what changes that program:
# layer normalisation (the networks) and weight decay (the critic's loss), with OU noise on the prepared
# actions. Parameter noise never fuses (its exploring actor is not the updated one), nor does prioritized
# replay (its weighted update is the readable one): they share the third run, acting through the perturbed
# actor and sampling by priority. (Four runs before; OU noise was with prioritized replay, layer
# normalisation and weight decay with parameter noise, where the fused program never ran them.)
OPTIONS = [{}, {**TD3, "noise_type": "ou", "layer_norm": True, "critic_weight_decay": 0.01},
           {"prioritized_replay": True, "noise_type": "parameter"}]  # fmt: skip


def assert_same_weights(first, second):
    for a, b in zip(weights_of(first), weights_of(second), strict=True):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("options", OPTIONS)
def test_training_and_grouped_updates_give_the_readable_agents_run_losses_and_weights(options):
    """One run in the tutorial's rhythm (an update per step: the fused update and its prepared
    actions), then grouped updates of 2 and 1 steps on what that run stored: the same returns, losses
    and weights. (One test per option set, where there were two, a run and updates on random
    transitions: each agent compiles two call sizes instead of four, and the updates now also start
    from a trained agent.)"""
    env = gym.make("Pendulum-v1")
    agents, runs = [], []
    for fast in (False, True):
        agent = make_agent(env, fast, hidden_units=(32, 32), seed=0, **options)
        if fast:
            agent.start_training = lambda every: None  # numpy acting off: TensorFlow's actions, bit for bit
        runs.append(list(train(agent, env, 2, max_steps=60, batch_size=32, seed=0, update_every=1, verbose=False)))
        agents.append(agent)
    core, fast = agents
    assert type(fast).__name__.startswith("Fast") and not type(core).__name__.startswith("Fast")
    assert runs[0] == runs[1]
    assert_same_weights(core, fast)
    for steps in (2, 1):  # the grouped call, then a single one after it
        np.testing.assert_equal(fast.update(32, steps=steps), core.update(32, steps=steps))  # NaN: TD3's skipped actor
    assert_same_weights(core, fast)


def test_the_fused_update_prepares_the_action_get_action_would_compute():
    core, fast = agent_with_transitions(200, (400, 300)), agent_with_transitions(200, (400, 300), fast=True)
    state = np.array([0.3, -0.2, 0.5], np.float32)
    for agent in (core, fast):
        agent.buffer.add(np.zeros(3), [0.5], 1.0, state, False)
    for _ in range(3):
        np.testing.assert_equal(fast.update(64), core.update(64))
        assert fast._prepared is not None and np.array_equal(fast._prepared[0], state)
        np.testing.assert_array_equal(fast.get_action(state), core.get_action(state))  # same noise, same clip
    np.testing.assert_array_equal(fast.get_action(state, add_noise=False), core.get_action(state, add_noise=False))


def test_a_prepared_action_is_used_only_for_its_state_and_weights():
    # what is kept and when, not its digits: no XLA compile (the fused update's digits are the test above's)
    fast = agent_with_transitions(200, fast=True, noise_stddev=0.0, jit_compile=False)
    fast.buffer.add(np.zeros(3), [0.5], 1.0, np.ones(3), False)
    fast.update(64)
    other = np.array([0.1, 0.2, 0.3], np.float32)
    np.testing.assert_array_equal(fast.get_action(other), fast.get_action(other, add_noise=False))
    fast.end_episode()  # a new episode starts elsewhere: nothing prepared is kept
    assert fast._prepared is None


def test_numpy_acting_between_grouped_updates_is_taken_anew_after_each_update():
    # when the numpy copy is refreshed, compared to within rounding: no XLA compile (tests/test_policy_snapshot.py
    # holds the copy to the actor)
    fast = agent_with_transitions(200, fast=True, noise_stddev=0.0, jit_compile=False)
    fast.start_training(10)
    state = np.array([0.3, -0.2, 0.5], np.float32)
    before = fast.get_action(state)
    fast.update(32, steps=10)
    after = fast.get_action(state)
    np.testing.assert_allclose(after, fast.get_action(state, add_noise=False), atol=1e-5)
    assert not np.allclose(before, after, atol=1e-7)


def test_agent_class_picks_the_class_that_implements_the_options():
    assert agent_class({}) is DDPGAgent and agent_class({}, fast=True) is FastDDPGAgent
    assert agent_class(TD3) is TD3Agent and agent_class({"policy_delay": 2}, fast=True) is FastTD3Agent
    assert agent_class({"prioritized_replay": True}, fast=True) is FastPrioritizedDDPGAgent
    assert agent_class({"split_action_gradient": True}) is FastDDPGAgent  # a fast agent's option
    with pytest.raises(ValueError, match="prioritized replay"):
        agent_class({"prioritized_replay": True, "twin_critics": True})
    with pytest.raises(ValueError, match="split_action_gradient.*FastDDPGAgent"):
        DDPGAgent(3, 1, 2.0, split_action_gradient=True)


def test_make_agent_with_one_td3_option_leaves_the_others_off():
    agent = make_agent(gym.make("Pendulum-v1"), twin_critics=True, hidden_units=(8,))
    assert isinstance(agent, TD3Agent) and agent.config.policy_delay == 1 and agent.config.target_policy_noise == 0


def test_compiled_calls_inside_a_gradient_tape_are_watched():
    agent = FastDDPGAgent(3, 1, 2.0, seed=0, hidden_units=(8,))
    with tf.GradientTape() as tape:
        actions = agent._compiled["policy"](tf.ones((2, 3)))
    gradients = tape.gradient(actions, agent.actor.trainable_variables)
    assert all(g is not None for g in gradients)
