"""The overestimation probe: the critic's estimate against the return the policy really gets."""

import gymnasium as gym
import numpy as np
import pytest

from ddpg_tf import DDPGAgent, train
from ddpg_tf.analysis.bias import BiasProbe, estimate_and_return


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


def test_the_twin_min_estimate_is_the_smaller_online_twin_and_rollouts_average():
    from ddpg_tf.algorithms.td3 import TD3Agent

    agent = TD3Agent(3, 1, 2.0, hidden_units=(16,), seed=0)
    measured = estimate_and_return(agent, "Pendulum-v1", [5, 6], horizon=50, rollouts=2, smoothed=True)
    env = gym.make("Pendulum-v1")
    for seed, q1, target in zip([5, 6], measured["estimates"], measured["twin_min_estimates"]):
        start = np.asarray(env.reset(seed=seed)[0], np.float32)[None]
        action = agent.actor(start)
        q2 = float(agent.critic_2(start, action)[0, 0])
        assert q1 == pytest.approx(float(agent.critic(start, action)[0, 0]), rel=1e-6)
        assert target == pytest.approx(min(q1, q2), rel=1e-6) and min(q1, q2) < max(q1, q2)
    # Pendulum is deterministic: a second rollout from the same start gives the same return
    again = estimate_and_return(agent, "Pendulum-v1", [5, 6], horizon=50)
    assert measured["returns"] == pytest.approx(again["returns"])
    assert measured["smoothing_gap"] == pytest.approx(measured["return"] - measured["smoothed_return"])
    assert measured["smoothed_returns"] != pytest.approx(measured["returns"])  # the noise changed the rollouts


def test_random_dynamics_are_averaged_over_rollouts():
    agent = DDPGAgent(8, 2, 1.0, hidden_units=(16,), seed=0)
    one = estimate_and_return(agent, "LunarLander-v3", [3], horizon=100, env_kwargs={"continuous": True})
    many = estimate_and_return(agent, "LunarLander-v3", [3], horizon=100, env_kwargs={"continuous": True}, rollouts=3)
    assert one["estimates"] == many["estimates"] and one["returns"] != many["returns"]


def test_the_bias_at_replayed_states_starts_each_rollout_there():
    from ddpg_tf.analysis.bias import replayed_states_bias

    agent = DDPGAgent(3, 1, 2.0, hidden_units=(16,), seed=0)
    theta, speed = 2.5, -1.0
    observation = np.array([[np.cos(theta), np.sin(theta), speed]], np.float32)
    measured = replayed_states_bias(agent, "Pendulum-v1", observation, horizon=30)
    env = gym.make("Pendulum-v1", max_episode_steps=30)
    env.reset(seed=0)
    env.unwrapped.state = np.array([theta, speed])
    state, total = observation[0], 0.0
    for t in range(30):
        state, reward, *_ = env.step(agent.get_action(state, add_noise=False))
        total += 0.99**t * reward
    assert measured["returns"][0] == pytest.approx(total, rel=1e-4)
    with pytest.raises(ValueError, match="cannot start a rollout at a replayed state of LunarLander-v3"):
        replayed_states_bias(agent, "LunarLander-v3", observation)


def test_rollouts_side_by_side_stop_where_each_episode_ends():
    """Probing runs its rollouts in lockstep: one that ends early must stop adding rewards."""
    agent = DDPGAgent(8, 2, 1.0, hidden_units=(16,), seed=0)
    kwargs = {"continuous": True}
    measured = estimate_and_return(agent, "LunarLander-v3", [3, 4, 5], horizon=1000, env_kwargs=kwargs)
    env = gym.make("LunarLander-v3", max_episode_steps=1000, **kwargs)
    lengths = []
    for seed, expected in zip([3, 4, 5], measured["returns"]):
        state, _ = env.reset(seed=seed)
        total, t, done = 0.0, 0, False
        while not done:
            state, reward, terminated, truncated, _ = env.step(agent.get_action(state, add_noise=False))
            total, t, done = total + 0.99**t * reward, t + 1, terminated or truncated
        lengths.append(t)
        assert expected == pytest.approx(total, rel=1e-4, abs=1e-3)
    assert min(lengths) < 1000 and len(set(lengths)) > 1  # episodes of other lengths ran side by side


def test_the_probe_measures_replayed_states_without_changing_the_run():
    from ddpg_tf.algorithms.td3 import TD3Agent

    env = gym.make("Pendulum-v1")
    histories, probes = [], []
    for with_probe in (False, True):
        agent = TD3Agent.from_env(env, hidden_units=(16,), seed=0, twin_critics=True, target_policy_noise=0.2)
        callbacks = [BiasProbe(agent, "Pendulum-v1", every=2, seeds=[1], horizon=60, replayed=6, smoothed=True)]
        histories.append(train(agent, env, 4, 40, 16, seed=0, verbose=False, callbacks=callbacks if with_probe else []))
        probes += callbacks if with_probe else []
    assert histories[0] == histories[1]
    replayed = [record["replayed"] for record in probes[0].records]
    assert [len(r["returns"]) for r in replayed] == [6, 6]
    for r in replayed:
        assert r["twin_min_bias"] == pytest.approx(np.mean(r["twin_min_estimates"]) - r["return"])
        assert r["bias"] == pytest.approx(np.mean(r["estimates"]) - r["return"])
        assert all(t <= q + 1e-6 for t, q in zip(r["twin_min_estimates"], r["estimates"]))  # the smaller twin
        assert r["smoothing_gap"] == pytest.approx(r["return"] - r["smoothed_return"])
    with pytest.raises(ValueError, match="replayed state of LunarLander-v3"):
        BiasProbe(agent, "LunarLander-v3", every=1, replayed=4)


def test_pendulum_in_numpy_gives_the_environments_returns():
    """The batched physics of the paper-scale probe against gymnasium's own Pendulum, state by state.

    Equal to about 1e-13: numpy's sine and cosine over an array may round the last bit
    differently from the same functions on one number, and 250 steps carry that along.
    """
    from ddpg_tf.analysis.bias import _discounted_returns
    from ddpg_tf.analysis.pendulum_rollouts import PendulumBatch
    from ddpg_tf.fast.numpy_policy import numpy_forward

    agent = DDPGAgent(3, 1, 2.0, hidden_units=(16,), seed=3)
    forward = numpy_forward(agent.actor)
    rng = np.random.default_rng(0)
    theta, speed = rng.uniform(-np.pi, np.pi, 6), rng.uniform(-8, 8, 6)
    observations = np.stack([np.cos(theta), np.sin(theta), speed], axis=1).astype(np.float32)
    observations[0] = [-1.0, 0.0, 0.0]  # hanging at rest, where episodes start
    def noise_stream():  # the same noise for both paths: one generator each, seeded alike
        rng = np.random.default_rng(1)
        return lambda a: np.clip(a + rng.normal(0, 0.5, a.shape), -2, 2).astype(np.float32)

    for noisy in (False, True):
        perturb = noise_stream() if noisy else None
        returns, first = _discounted_returns(PendulumBatch(observations).step, observations, forward, 0.99, 250,
                                             perturb)  # fmt: skip
        envs = [gym.make("Pendulum-v1").unwrapped for _ in observations]
        states, totals = observations.copy(), np.zeros(len(envs))
        replay = noise_stream() if noisy else None
        for env, observation in zip(envs, observations):
            env.reset(seed=0)
            env.state = np.array([np.arctan2(float(observation[1]), float(observation[0])), float(observation[2])])
        discount = 1.0  # a running product, as the probes discount (0.99**t differs in the last bits)
        for t in range(250):
            actions = forward(states) if replay is None else replay(forward(states))
            if t == 0:
                np.testing.assert_array_equal(first, actions)
            for i, env in enumerate(envs):
                states[i], reward, *_ = env.step(actions[i])
                totals[i] += discount * float(reward)
            discount *= 0.99
        np.testing.assert_allclose(returns, totals, rtol=1e-12)
    with pytest.raises(ValueError, match="rows of 3"):
        PendulumBatch(observations[:, :2])


def test_the_smoothed_estimate_asks_the_critics_about_the_actions_the_smoothed_rollouts_took():
    from ddpg_tf.algorithms.td3 import TD3Agent
    from ddpg_tf.analysis.bias import _smoothing, replayed_states_bias
    from ddpg_tf.fast.numpy_policy import numpy_forward

    agent = TD3Agent(3, 1, 2.0, hidden_units=(16,), seed=0, target_policy_noise=0.2)
    rng = np.random.default_rng(4)
    theta = rng.uniform(-np.pi, np.pi, 5)
    states = np.stack([np.cos(theta), np.sin(theta), rng.uniform(-2, 2, 5)], axis=1).astype(np.float32)
    measured = replayed_states_bias(agent, "Pendulum-v1", states, horizon=20, smoothed=True)
    first = _smoothing(agent, len(states))(numpy_forward(agent.actor)(states))  # the same stream's first draw
    q1 = agent.critic(states, first).numpy()[:, 0]
    q2 = agent.critic_2(states, first).numpy()[:, 0]
    np.testing.assert_allclose(measured["smoothed_estimates"], np.minimum(q1, q2), rtol=1e-6)
    assert measured["smoothed_estimates"] != pytest.approx(measured["twin_min_estimates"])  # other actions
    differences = np.array(measured["smoothed_estimates"]) - np.array(measured["smoothed_returns"])
    assert measured["smoothed_bias"] == pytest.approx(differences.mean())
    assert measured["smoothed_bias_se"] == pytest.approx(differences.std(ddof=1) / np.sqrt(5))


def test_each_bias_carries_its_standard_error_over_the_states():
    from ddpg_tf.analysis.bias import replayed_states_bias

    agent = DDPGAgent(3, 1, 2.0, hidden_units=(16,), seed=0)
    rng = np.random.default_rng(2)
    theta = rng.uniform(-np.pi, np.pi, 40)
    states = np.stack([np.cos(theta), np.sin(theta), rng.uniform(-3, 3, 40)], axis=1).astype(np.float32)
    measured = replayed_states_bias(agent, "Pendulum-v1", states, horizon=40)
    differences = np.array(measured["estimates"]) - np.array(measured["returns"])
    assert measured["bias_se"] == pytest.approx(differences.std(ddof=1) / np.sqrt(40)) and measured["bias_se"] > 0
    assert measured["twin_min_bias_se"] == measured["bias_se"]  # DDPG: one critic
    quarter = replayed_states_bias(agent, "Pendulum-v1", states[:10], horizon=40)
    assert quarter["bias_se"] > measured["bias_se"]  # fewer states, a wider error
    one = estimate_and_return(agent, "Pendulum-v1", [5], horizon=20)
    assert np.isnan(one["bias_se"]) and np.isfinite(one["bias"])
