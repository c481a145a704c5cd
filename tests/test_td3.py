"""TD3Agent: its three changes each alone, all together, and none (then it is plain DDPG)."""

import gymnasium as gym
import numpy as np
import pytest
import tensorflow as tf
from helpers import agent_with_transitions

from ddpg_tf import DDPGAgent, TD3Agent, train
from ddpg_tf.experiments.cli import main
from ddpg_tf.hyperparameters import Hyperparameters

# TD3's logic is the same with or without XLA (the fast and readable agents' XLA programs are
# compared bit for bit in test_fast_agent.py); without it each agent here starts in a fraction of the time.
SMALL = {"hidden_units": (16, 8), "seed": 0, "jit_compile": False}


def filled_agent(**options):
    return agent_with_transitions(64, **{"jit_compile": False, **options})


def shift_output_bias(critic, amount):
    kernel, bias = critic.output_layer.get_weights()
    critic.output_layer.set_weights([kernel, bias + amount])


def test_the_twin_target_takes_the_smaller_target_critic():
    agent = filled_agent(twin_critics=True)
    states, _, rewards, next_states, dones = agent.buffer.sample(32)
    next_actions = agent.target_actor(next_states)
    for lower in ("first", "second"):
        shift_output_bias(agent.target_critic_2, -9.0 if lower == "second" else 6.0)  # net: +6, then -3
        q1 = agent.target_critic(next_states, next_actions).numpy()
        q2 = agent.target_critic_2(next_states, next_actions).numpy()
        expected = rewards + 0.99 * (1 - dones) * np.minimum(q1, q2)
        targets = agent.bellman_targets(rewards, next_states, dones).numpy()
        np.testing.assert_allclose(targets, expected, rtol=1e-5, atol=1e-5)
    # a single-critic target (DDPG's) would use Q1 alone, and here Q2 is the smaller: it differs
    single = rewards + 0.99 * (1 - dones) * agent.target_critic(next_states, next_actions).numpy()
    assert np.all(targets < single - 1.0)


def test_smoothing_noise_is_clipped_and_the_target_action_stays_in_bounds():
    agent = filled_agent(target_policy_noise=50.0, target_noise_clip=0.1)
    next_states = agent.buffer.sample(64)[3]
    plain = agent.target_actor(next_states).numpy()
    smoothed = agent.target_actions(next_states).numpy()
    again = agent.target_actions(next_states).numpy()
    half_range = 2.0
    assert np.all(np.abs(smoothed - plain) <= 0.1 * half_range + 1e-5)  # clipped noise
    at_the_clip = np.isclose(np.abs(smoothed - plain), 0.1 * half_range, atol=1e-4)
    at_a_bound = np.abs(smoothed) >= 2.0 - 1e-6
    assert np.mean(at_the_clip | at_a_bound) > 0.9  # noise of std 50 nearly always hits the clip
    assert not np.allclose(smoothed, again)  # a fresh draw every call
    wide = filled_agent(target_policy_noise=50.0, target_noise_clip=5.0)
    actions = wide.target_actions(wide.buffer.sample(64)[3]).numpy()
    assert np.all((actions >= -2.0) & (actions <= 2.0)) and np.mean(np.abs(actions) == 2.0) > 0.9


def snapshot(model):
    return [w.copy() for w in model.get_weights()]


def changed(before, model):
    return any(not np.array_equal(a, b) for a, b in zip(before, model.get_weights()))


def test_with_delay_d_the_actor_and_targets_move_every_d_critic_steps():
    agent = filled_agent(policy_delay=3, twin_critics=True)
    moved = []
    for _ in range(7):
        parts = {name: snapshot(getattr(agent, name)) for name in ("actor", "critic", "target_actor",
                                                                  "target_critic", "target_critic_2")}  # fmt: skip
        agent.update(16)
        moved.append({name: changed(before, getattr(agent, name)) for name, before in parts.items()})
    assert [m["critic"] for m in moved] == [True] * 7
    for name in ("actor", "target_actor", "target_critic", "target_critic_2"):
        assert [m[name] for m in moved] == [False, False, True, False, False, True, False], name
    grouped = filled_agent(policy_delay=3)  # the same count inside one compiled call of 7 steps
    grouped.update(16, steps=7)
    assert int(grouped.critic_steps.numpy()) == 7


def test_the_reported_actor_loss_is_the_last_real_one_on_steps_that_skip_the_actor():
    agent = filled_agent(policy_delay=2)
    first = agent.update(16)
    assert np.isnan(first[1])  # no actor step yet
    second = agent.update(16)
    third = agent.update(16)
    assert np.isfinite(second[1]) and third[1] == second[1]


def test_twin_critics_that_start_equal_give_exactly_the_ddpg_update():
    ddpg = filled_agent()
    twin = filled_agent(twin_critics=True)
    twin.critic_2.set_weights(twin.critic.get_weights())
    twin.target_critic_2.set_weights(twin.critic.get_weights())
    for model in ("actor", "critic", "target_actor", "target_critic"):
        for a, b in zip(getattr(ddpg, model).get_weights(), getattr(twin, model).get_weights()):
            np.testing.assert_array_equal(a, b)
    for _ in range(3):
        ddpg.update(16)
        twin.update(16)
    ddpg.update(16, steps=5)
    twin.update(16, steps=5)
    for model in ("actor", "critic", "target_actor", "target_critic"):
        for a, b in zip(getattr(ddpg, model).get_weights(), getattr(twin, model).get_weights()):
            np.testing.assert_allclose(a, b, rtol=1e-5, atol=1e-6)


def test_all_options_off_is_the_default_agent_and_trains_identically():
    env = gym.make("Pendulum-v1")
    off = {"twin_critics": False, "target_policy_noise": 0.0, "policy_delay": 1}
    histories = []
    for agent in (DDPGAgent.from_env(env, **SMALL), TD3Agent.from_env(env, **SMALL, **off)):
        histories.append(train(agent, env, 2, 40, batch_size=16, seed=0, verbose=False))
        assert not agent.config.is_td3
    assert histories[0] == histories[1]


def test_a_saved_td3_agent_resumes_exactly(tmp_path):
    options = Hyperparameters.td3(hidden_units=(16, 8), seed=0, jit_compile=False).to_dict()
    agent = filled_agent(**options)
    for _ in range(3):
        agent.update(16)
    agent.save(tmp_path / "td3")
    loaded = DDPGAgent.load(tmp_path / "td3")
    assert int(loaded.critic_steps.numpy()) == 3 and loaded.config.is_td3
    np.testing.assert_array_equal(loaded.smoothing_seed.numpy(), agent.smoothing_seed.numpy())
    for _ in range(3):
        agent.update(16)
        loaded.update(16)
    for name, model in agent.networks().items():
        for a, b in zip(model.get_weights(), loaded.networks()[name].get_weights()):
            np.testing.assert_array_equal(a, b, err_msg=name)


def test_the_command_line_trains_td3(tmp_path, capsys):
    main(["train", "--episodes", "2", "--max-steps", "40", "--batch-size", "16", "--test-episodes", "0", "--no-gif",
          "--hidden-units", "8", "--twin-critics", "--target-policy-noise", "0.2", "--policy-delay", "2",
          "--out", str(tmp_path)])  # fmt: skip
    loaded = DDPGAgent.load(tmp_path / "agent")
    assert loaded.hyperparameters["twin_critics"] is True and loaded.hyperparameters["policy_delay"] == 2
    assert loaded.critic_2 is not None and int(loaded.critic_steps.numpy()) == 80 - 15


@pytest.mark.parametrize("bad", [{"policy_delay": 0}, {"policy_delay": 1.5}, {"target_policy_noise": -0.1}])
def test_bad_td3_settings_are_refused(bad):
    with pytest.raises(ValueError, match="policy_delay|target_policy_noise"):
        DDPGAgent(3, 1, 2.0, **bad)


def test_td3_paper_settings():
    td3 = Hyperparameters.td3()
    assert (td3.twin_critics, td3.target_policy_noise, td3.target_noise_clip, td3.policy_delay) == (True, 0.2, 0.5, 2)
    agent = TD3Agent(3, 1, 2.0, hidden_units=(8,))  # the paper's settings unless told otherwise
    assert agent.config == Hyperparameters.td3(hidden_units=(8,)) and tf.is_tensor(agent.critic_steps)
    alone = TD3Agent(3, 1, 2.0, hidden_units=(8,), target_policy_noise=0.0, policy_delay=1)  # twin critics alone
    assert alone.critic_2 is not None and alone.config.policy_delay == 1


@pytest.mark.parametrize("option", [{"twin_critics": True}, {"policy_delay": 2}, {"target_policy_noise": 0.2}])
def test_ddpg_agent_refuses_td3_options_it_would_ignore(option):
    with pytest.raises(ValueError, match="not an option of DDPGAgent: use TD3Agent"):
        DDPGAgent(3, 1, 2.0, **option)
