"""The overestimation probe: the critic's estimate against the return the policy really gets."""

import gymnasium as gym
import numpy as np
import pytest

from ddpg_tf import DDPGAgent, train
from ddpg_tf.bias import BiasProbe, estimate_and_return


def test_the_true_return_is_the_discounted_sum_of_the_noise_free_rollout():
    agent = DDPGAgent(3, 1, 2.0, hidden_units=(16,), seed=0)
    measured = estimate_and_return(agent, "Pendulum-v1", [5, 6], horizon=300)
    env = gym.make("Pendulum-v1", max_episode_steps=300)
    for seed, expected_return, expected_estimate in zip([5, 6], measured["returns"], measured["estimates"]):
        state, _ = env.reset(seed=seed)
        start = np.asarray(state, np.float32)[None]
        assert expected_estimate == pytest.approx(float(agent.critic(start, agent.actor(start))[0, 0]), rel=1e-6)
        total = 0.0
        for t in range(300):  # past Pendulum's 200-step limit: the critic bootstraps through it
            state, reward, *_ = env.step(agent.get_action(state, add_noise=False))
            total += 0.99**t * reward
        assert expected_return == pytest.approx(total, rel=1e-4)
    assert measured["bias"] == pytest.approx(np.mean(measured["estimates"]) - np.mean(measured["returns"]))


def test_the_probe_records_during_training_without_changing_it():
    env = gym.make("Pendulum-v1")
    histories, probes = [], []
    for with_probe in (False, True):
        agent = DDPGAgent.from_env(env, hidden_units=(16,), seed=0)
        callbacks = [BiasProbe(agent, "Pendulum-v1", every=2, seeds=[1, 2], horizon=100)] if with_probe else []
        histories.append(train(agent, env, 4, 40, 16, seed=0, verbose=False, callbacks=callbacks))
        probes += callbacks
    assert histories[0] == histories[1]
    assert [(r["episode"], r["steps"], len(r["returns"])) for r in probes[0].records] == [(1, 80, 2), (3, 160, 2)]
