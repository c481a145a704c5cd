"""LearningDiagnostics: losses and mean Q per episode, recorded without changing the run."""

import gymnasium as gym
import numpy as np
import pytest

from ddpg_tf import DDPGAgent, train
from ddpg_tf.analysis.diagnostics import LearningDiagnostics, mean_replayed_q


def run(with_diagnostics):
    env = gym.make("Pendulum-v1")
    agent = DDPGAgent.from_env(env, hidden_units=(16, 16), seed=1)
    diagnostics = LearningDiagnostics(agent, batch_size=32, seed=5)
    history = train(agent, env, num_episodes=3, max_steps=40, batch_size=64, seed=1, verbose=False,
                    callbacks=[diagnostics] if with_diagnostics else [])  # fmt: skip
    return agent, history, diagnostics.records


def test_diagnostics_record_each_episode_without_changing_the_run():
    _, plain, _ = run(False)
    agent, history, records = run(True)
    assert list(history) == list(plain)
    assert [(r["episode"], r["steps"]) for r in records] == [(0, 40), (1, 80), (2, 120)]
    # no update before the buffer holds a batch of 64: the first episode has no losses yet
    assert records[0]["critic_loss"] is None and records[0]["actor_loss"] is None
    assert all(isinstance(r["critic_loss"], float) and r["critic_loss"] >= 0 for r in records[1:])
    assert all(np.isfinite(r["mean_q"]) for r in records)


def test_mean_q_is_the_critic_on_the_actor_at_replayed_states():
    agent, _, _ = run(False)
    states = agent.buffer.uniform_sample(32, rng=np.random.default_rng(9))[0]
    expected = float(np.mean(agent.critic(states, agent.actor(states)).numpy()))
    assert mean_replayed_q(agent, 32, np.random.default_rng(9)) == pytest.approx(expected, rel=1e-6)
    assert mean_replayed_q(agent, 10_000, np.random.default_rng(9)) is None  # fewer transitions than that
