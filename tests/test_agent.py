import gymnasium as gym
import keras
import numpy as np
import pytest
from gymnasium import spaces

from ddpg_tf import DDPGAgent, ReplayBuffer, soft_update, train


def filled_agent(n: int = 100, **kwargs) -> DDPGAgent:
    kwargs = {"hidden_units": (32, 32), "seed": 0, **kwargs}
    agent = DDPGAgent(3, 1, 2.0, **kwargs)
    rng = np.random.default_rng(1)
    for _ in range(n):
        done = rng.random() < 0.1
        agent.buffer.add(rng.normal(size=3), rng.uniform(-2, 2, 1), rng.normal(), rng.normal(size=3), done)
    return agent


def all_weights(agent: DDPGAgent) -> list[np.ndarray]:
    networks = (agent.actor, agent.critic, agent.target_actor, agent.target_critic)
    return [w for net in networks for w in net.get_weights()]


def test_tutorial_attributes_and_defaults():
    agent = DDPGAgent(3, 1, 2.0)
    assert agent.gamma == 0.99 and agent.tau == 0.005 and agent.noise_stddev == 0.2
    assert isinstance(agent.actor_optimizer, keras.optimizers.Adam)
    assert float(agent.actor_optimizer.learning_rate) == pytest.approx(0.001)
    assert float(agent.critic_optimizer.learning_rate) == pytest.approx(0.002)
    assert isinstance(agent.buffer, ReplayBuffer) and agent.buffer.capacity == 100000
    assert agent.actor.count_params() == 122201


def test_hyperparameters_are_settable_by_keyword():
    agent = DDPGAgent(3, 1, 2.0, actor_lr=1e-4, critic_lr=3e-4, gamma=0.9, tau=0.01, noise_stddev=0.5,
                      buffer_capacity=1000, hidden_units=(8,))  # fmt: skip
    assert (agent.gamma, agent.tau, agent.noise_stddev, agent.buffer.capacity) == (0.9, 0.01, 0.5, 1000)
    assert float(agent.actor_optimizer.learning_rate) == pytest.approx(1e-4)
    assert float(agent.critic_optimizer.learning_rate) == pytest.approx(3e-4)


def test_from_env_reads_the_spaces():
    agent = DDPGAgent.from_env(gym.make("Pendulum-v1"), hidden_units=(8,))
    assert (agent.state_dim, agent.action_dim) == (3, 1)
    np.testing.assert_array_equal(agent.action_high, [2.0])
    np.testing.assert_array_equal(agent.action_low, [-2.0])


def test_get_action_shape_dtype_and_noise_free_value():
    agent = DDPGAgent(3, 2, [1.0, 2.0], hidden_units=(16,), seed=0)
    state = np.array([0.1, -0.2, 0.3], np.float32)
    action = agent.get_action(state, add_noise=False)
    assert action.shape == (2,) and action.dtype == np.float32
    np.testing.assert_allclose(action, agent.actor(state[None]).numpy()[0], rtol=1e-5, atol=1e-6)
    noisy = agent.get_action(state)
    assert not np.allclose(noisy, action)


def test_update_waits_for_a_full_batch_then_returns_losses():
    agent = filled_agent(63)
    before = all_weights(agent)
    assert agent.update(64) is None
    assert all(np.array_equal(a, b) for a, b in zip(before, all_weights(agent)))
    agent.buffer.add(np.zeros(3), [0.0], 0.0, np.zeros(3), False)
    losses = agent.update(64)
    assert isinstance(losses, tuple) and len(losses) == 2 and all(isinstance(x, float) for x in losses)
    assert not np.array_equal(before[0], all_weights(agent)[0])


def test_soft_update_arithmetic():
    agent = DDPGAgent(3, 1, 2.0, hidden_units=(4,), tau=0.1)
    values = ((agent.actor, 1.0), (agent.target_actor, 3.0), (agent.critic, -2.0), (agent.target_critic, 0.0))
    for model, value in values:
        model.set_weights([np.full(w.shape, value, np.float32) for w in model.get_weights()])
    agent.update_target_networks()
    for w in agent.target_actor.get_weights():
        np.testing.assert_allclose(w, 0.1 * 1.0 + 0.9 * 3.0, rtol=1e-6)
    for w in agent.target_critic.get_weights():
        np.testing.assert_allclose(w, 0.1 * -2.0, rtol=1e-6)


def test_soft_update_with_tau_one_is_a_hard_copy():
    agent = DDPGAgent(3, 1, 2.0, hidden_units=(4,))
    agent.actor.set_weights([w + 1.0 for w in agent.actor.get_weights()])
    soft_update(agent.target_actor, agent.actor, 1.0)
    for a, b in zip(agent.actor.get_weights(), agent.target_actor.get_weights()):
        np.testing.assert_array_equal(a, b)


def test_compiled_update_moves_targets_by_tau():
    agent = filled_agent(tau=0.25)
    online_before = agent.actor.get_weights()
    target_before = agent.target_actor.get_weights()
    agent.update(64)
    for online_old, online_new, target_old, target_new in zip(
        online_before, agent.actor.get_weights(), target_before, agent.target_actor.get_weights()
    ):
        assert not np.array_equal(online_old, online_new) or online_old.ndim == 1
        np.testing.assert_allclose(target_new, 0.25 * online_new + 0.75 * target_old, rtol=1e-5, atol=1e-6)


def test_update_of_n_steps_in_one_call_equals_n_single_updates_and_reports_their_mean_losses():
    one_call, single = filled_agent(), filled_agent()
    critic_mean, actor_mean = one_call.update(32, steps=5)
    steps = [single.update(32) for _ in range(5)]  # the same batches and weights, step by step
    for a, b in zip(all_weights(one_call), all_weights(single)):
        np.testing.assert_allclose(a, b, rtol=1e-4, atol=1e-6)
    assert critic_mean == pytest.approx(np.mean([critic for critic, _ in steps]), rel=1e-4)
    assert actor_mean == pytest.approx(np.mean([actor for _, actor in steps]), rel=1e-4)
    assert len({round(critic, 6) for critic, _ in steps}) > 1  # the steps' losses differ, so the mean is a real one


@pytest.mark.parametrize("prioritized", [False, True], ids=["uniform", "prioritized"])
def test_the_update_loop_traces_without_autograph(prioritized):
    """The loop over steps must not need AutoGraph: in a notebook kernel under the tests AutoGraph once
    left ``train_steps`` unconverted, and its ``for i in tf.range(steps)`` stopped the trace."""
    import tensorflow as tf
    from helpers import agent_with_transitions

    from ddpg_tf.algorithms.prioritized_replay import WeightedBatch

    traced, eager = (agent_with_transitions(100, prioritized_replay=prioritized) for _ in range(2))
    batches = traced.buffer.sample_batches(3, 32)
    if prioritized:
        weights = np.full((3, 32, 1), 0.5, np.float32)
        call = lambda agent, rows, w: agent.weighted_train_steps(WeightedBatch(*agent.unpack(rows), w))  # noqa: E731
        args = (batches.packed(), weights)
    else:
        call = lambda agent, rows: agent.train_steps(agent.unpack(rows))  # noqa: E731
        args = (batches.packed(),)
    without_autograph = tf.function(lambda *a: call(traced, *a), autograph=False)(*args)
    for a, b in zip(tf.nest.flatten(without_autograph), tf.nest.flatten(call(eager, *args)), strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-5, atol=1e-6)
    for a, b in zip(all_weights(traced), all_weights(eager), strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-5, atol=1e-6)
    assert float(without_autograph[0][2] if prioritized else without_autograph[2]) == 3  # three actor steps


def test_noise_decays_per_episode_to_a_floor():
    agent = DDPGAgent(3, 1, 2.0, hidden_units=(4,), noise_stddev=0.4, noise_decay=0.5, min_noise_stddev=0.15)
    agent.end_episode()
    assert agent.noise_stddev == pytest.approx(0.2)
    agent.end_episode()
    assert agent.noise_stddev == pytest.approx(0.15)


@pytest.mark.parametrize(
    "action_space, observation_space, message",
    [
        (spaces.Discrete(3), spaces.Box(-1, 1, (3,)), "continuous Box action space"),
        (spaces.Box(-np.inf, np.inf, (1,)), spaces.Box(-1, 1, (3,)), "bounded"),
        (spaces.Box(-1, 1, (1,)), spaces.Box(0, 255, (8, 8, 3)), "flat vector observation"),
        (spaces.Box(-1, 1, (2, 2)), spaces.Box(-1, 1, (3,)), "vector"),
    ],
)
def test_from_env_rejects_spaces_ddpg_cannot_use(action_space, observation_space, message):
    env = gym.make("Pendulum-v1")
    env.action_space, env.observation_space = action_space, observation_space
    with pytest.raises(ValueError, match=message):
        DDPGAgent.from_env(env)


@pytest.mark.parametrize(
    "state, message",
    [(np.zeros(4), r"state must have shape \(3,\)"), (np.array([0.0, np.nan, 0.0]), "NaN")],
)
def test_get_action_rejects_bad_states(state, message):
    with pytest.raises(ValueError, match=message):
        DDPGAgent(3, 1, 2.0, hidden_units=(4,)).get_action(state)


def test_train_rejects_an_env_that_does_not_fit_the_agent(countdown_env):
    agent = DDPGAgent(3, 1, 2.0, hidden_units=(4,))
    with pytest.raises(ValueError, match="states of size 3"):
        train(agent, countdown_env(), num_episodes=1)
    agent = DDPGAgent(2, 1, 1.0, hidden_units=(4,))
    with pytest.raises(ValueError, match="action bounds"):
        train(agent, countdown_env(), num_episodes=1)


def test_nan_reward_from_the_env_is_a_clear_error(countdown_env):
    env = countdown_env()
    env.step = lambda action: (np.zeros(2, np.float32), float("nan"), False, False, {})
    with pytest.raises(ValueError, match="reward from env.step is NaN"):
        train(DDPGAgent.from_env(env, hidden_units=(4,)), env, num_episodes=1)


def test_same_seed_same_history_different_seed_different_history():
    def run(seed: int) -> list[float]:
        env = gym.make("Pendulum-v1")
        agent = DDPGAgent.from_env(env, hidden_units=(64, 64), seed=seed)
        return train(agent, env, num_episodes=3, max_steps=100, batch_size=32, seed=seed, verbose=False)

    first, second, other = run(0), run(0), run(1)
    assert first == second
    assert first != other


def test_save_and_load_round_trip(tmp_path):
    agent = filled_agent(200, noise_decay=0.9)
    for _ in range(5):
        agent.update(32)
    agent.end_episode()
    agent.save(tmp_path / "agent")
    loaded = DDPGAgent.load(tmp_path / "agent")

    assert loaded.hyperparameters == agent.hyperparameters
    assert loaded.noise_stddev == pytest.approx(agent.noise_stddev)
    assert loaded.buffer.size() == agent.buffer.size() == 200
    for a, b in zip(all_weights(agent), all_weights(loaded)):
        np.testing.assert_array_equal(a, b)
    for name in ("actor_optimizer", "critic_optimizer"):
        for a, b in zip(getattr(agent, name).variables, getattr(loaded, name).variables):
            np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
    state = np.array([0.3, -0.1, 0.5], np.float32)
    # The actor also loads on its own, for use without ddpg_tf's agent.
    actor = keras.models.load_model(tmp_path / "agent" / "actor.keras")
    np.testing.assert_allclose(actor(state[None]).numpy(), loaded.actor(state[None]).numpy(), rtol=1e-6)
    np.testing.assert_array_equal(agent.get_action(state), loaded.get_action(state))  # same noise too
    # Training resumes where it stopped: same batches, same optimizer moments, same result.
    assert agent.update(32) == loaded.update(32)
    for a, b in zip(all_weights(agent), all_weights(loaded)):
        np.testing.assert_allclose(a, b, rtol=1e-6, atol=1e-7)


def test_loading_something_else_is_a_clear_error(tmp_path):
    with pytest.raises(ValueError, match="not a saved DDPGAgent"):
        DDPGAgent.load(tmp_path)
    agent = filled_agent(10)
    agent.save(tmp_path / "agent")
    (tmp_path / "agent" / "weights.npz").write_bytes(b"not an npz")
    with pytest.raises(ValueError, match="incomplete or damaged"):
        DDPGAgent.load(tmp_path / "agent")
