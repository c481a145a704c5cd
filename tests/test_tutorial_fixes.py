"""Each mistake of the tutorial, as a behaviour: ddpg_tf passes, the original fails.

The original lives in ``benchmarks/tutorial_reference.py``. Asserting that it
fails shows that each test can fail, and documents what the bug does.
"""

import gymnasium as gym
import numpy as np
import pytest
from tutorial_reference import ReferenceAgent, reference_train

from ddpg_tf import DDPGAgent, train


def fit_terminal_rewards(agent, updates: int) -> tuple[np.ndarray, np.ndarray]:
    """Eight terminal transitions with different rewards; after fitting, Q(s_i, a_i) should be r_i."""
    states = np.stack([np.linspace(-1, 1, 8), np.ones(8)], axis=1).astype(np.float32)
    actions = np.linspace(-0.5, 0.5, 8, dtype=np.float32)[:, None]
    rewards = np.arange(8, dtype=np.float32) - 3.5
    for s, a, r in zip(states, actions, rewards):
        agent.buffer.add(s, a, float(r), s, True)  # terminal: the target is the reward itself
    for _ in range(updates):
        agent.update(8)
    return agent.critic(states, actions).numpy()[:, 0], rewards


@pytest.mark.parametrize("implementation", ["ddpg_tf", "tutorial"])
def test_critic_regresses_each_sample_on_its_own_target(implementation):
    # The same 40 updates each: ours fits the eight rewards (Q's spread about the rewards' own), the tutorial's
    # pulls every Q to their mean (its spread about 0.2 % of theirs); 40 eager updates of its 400-300 networks
    # cost a quarter of the 150 this test once ran, and told the same.
    agent = DDPGAgent(2, 1, 1.0, seed=0) if implementation == "ddpg_tf" else ReferenceAgent(2, 1, 1.0)
    q, rewards = fit_terminal_rewards(agent, updates=40)
    fitted = np.corrcoef(q, rewards)[0, 1] > 0.95 and np.max(np.abs(q - rewards)) < 1.0
    if implementation == "ddpg_tf":
        assert fitted, f"Q {q} does not follow the rewards {rewards}"
    else:
        # (batch,) + (batch, 1) broadcasts to (batch, batch): every Q is pulled to the mean reward.
        assert not fitted
        assert np.std(q) < 0.5 * np.std(rewards)


def test_bellman_targets_are_per_sample_even_for_flat_rewards():
    agent = DDPGAgent(3, 1, 2.0, hidden_units=(16, 16), seed=0)
    rng = np.random.default_rng(0)
    rewards = rng.normal(size=64).astype(np.float32)  # (batch,), as the tutorial's buffer returns them
    dones = (rng.random(64) < 0.3).astype(np.float32)
    next_states = rng.normal(size=(64, 3)).astype(np.float32)
    targets = agent.bellman_targets(rewards, next_states, dones).numpy()
    next_q = agent.target_critic(next_states, agent.target_actor(next_states)).numpy()[:, 0]
    assert targets.shape == (64, 1)
    np.testing.assert_allclose(targets[:, 0], rewards + 0.99 * (1 - dones) * next_q, rtol=1e-5, atol=1e-6)


def stored_dones(agent) -> np.ndarray:
    if isinstance(agent, DDPGAgent):
        return agent.buffer.state_dict()["dones"][:, 0]
    return np.array([transition[4] for transition in agent.buffer.buffer], dtype=np.float32)


@pytest.mark.parametrize("implementation", ["ddpg_tf", "tutorial"])
def test_time_limit_truncation_is_not_stored_as_terminal(implementation, countdown_env):
    env = gym.wrappers.TimeLimit(countdown_env(terminate_after=100), max_episode_steps=3)
    if implementation == "ddpg_tf":
        agent = DDPGAgent.from_env(env, hidden_units=(8,), seed=0)
        train(agent, env, num_episodes=2, max_steps=50, verbose=False)
    else:
        agent = ReferenceAgent(2, 1, 2.0)
        reference_train(agent, env, num_episodes=2, max_steps=50)
    dones = stored_dones(agent)
    assert len(dones) == 6
    if implementation == "ddpg_tf":
        assert not dones.any()
    else:
        assert dones.tolist() == [0, 0, 1, 0, 0, 1]  # the cut-offs learned as terminal states


def test_timeouts_as_terminal_stores_cut_offs_as_terminal_and_keeps_terminations(countdown_env):
    # the option that repeats SB3 1.0's (and the tutorial's) handling: cut-offs and terminations both end the bootstrap
    env = gym.wrappers.TimeLimit(countdown_env(terminate_after=100), max_episode_steps=3)
    agent = DDPGAgent.from_env(env, hidden_units=(8,), seed=0)
    train(agent, env, num_episodes=2, max_steps=50, verbose=False, timeouts_as_terminal=True)
    assert stored_dones(agent).tolist() == [0, 0, 1, 0, 0, 1]
    env = gym.wrappers.TimeLimit(countdown_env(terminate_after=2), max_episode_steps=3)
    agent = DDPGAgent.from_env(env, hidden_units=(8,), seed=0)
    train(agent, env, num_episodes=2, max_steps=50, verbose=False, timeouts_as_terminal=True)
    assert stored_dones(agent).tolist() == [0, 1, 0, 1]


def test_termination_is_stored_as_terminal(countdown_env):
    env = countdown_env(terminate_after=2)
    agent = DDPGAgent.from_env(env, hidden_units=(8,), seed=0)
    train(agent, env, num_episodes=2, max_steps=50, verbose=False)
    assert stored_dones(agent).tolist() == [0, 1, 0, 1]


def weights_equal(a, b) -> bool:
    wa, wb = a.get_weights(), b.get_weights()
    return len(wa) == len(wb) > 0 and all(np.array_equal(x, y) for x, y in zip(wa, wb))


@pytest.mark.parametrize("implementation", ["ddpg_tf", "tutorial"])
def test_target_networks_start_as_copies(implementation):
    if implementation == "ddpg_tf":
        agent = DDPGAgent(3, 1, 2.0, seed=0)
    else:
        agent = ReferenceAgent(3, 1, 2.0)
        assert agent.actor.get_weights() == []  # why the tutorial's copy copies nothing
        states, actions = np.zeros((1, 3), np.float32), np.zeros((1, 1), np.float32)
        for model in (agent.actor, agent.target_actor):
            model(states)
        for model in (agent.critic, agent.target_critic):
            model(states, actions)
    copied = weights_equal(agent.actor, agent.target_actor) and weights_equal(agent.critic, agent.target_critic)
    assert copied == (implementation == "ddpg_tf")


@pytest.mark.parametrize("implementation", ["ddpg_tf", "tutorial"])
def test_noisy_actions_stay_inside_asymmetric_bounds(implementation):
    low, high = np.array([0.0, -1.0], np.float32), np.array([1.0, 3.0], np.float32)
    if implementation == "ddpg_tf":
        agent = DDPGAgent(3, 2, high, low, hidden_units=(16,), noise_stddev=5.0, seed=0)
    else:
        agent = ReferenceAgent(3, 2, high)
        agent.noise_stddev = 5.0
    rng = np.random.default_rng(0)
    actions = np.array([agent.get_action(rng.normal(size=3).astype(np.float32)) for _ in range(200)])
    inside = np.all((actions >= low) & (actions <= high))
    assert inside == (implementation == "ddpg_tf")
    if implementation == "ddpg_tf":  # and the noise really reaches both ends
        assert np.allclose(actions.min(axis=0), low) and np.allclose(actions.max(axis=0), high)
