"""The published settings: presets read against their sources, and the options they need.

``learning_starts`` (no gradient step before N transitions), the critic's action at its input
layer, the per-episode update rhythm, and resumed runs that go on exactly as they would have.
"""

import gymnasium as gym
import numpy as np
import pytest

from ddpg_tf import train
from ddpg_tf.algorithms.factory import make_agent, make_agent_for
from ddpg_tf.analysis.evaluation import train_and_test
from ddpg_tf.experiments.presets import PRESETS, preset
from ddpg_tf.training import compiled_sizes
from tests.helpers import fill, weights_of

# rl-baselines3-zoo v1.0 (commit a930f20), hyperparams/ddpg.yml and td3.yml: the same entry for
# both algorithms on each of these tasks; and its benchmark.md rows (mean, std, eval episodes).
ZOO_YML = {
    "Pendulum": {"n_timesteps": 20000},
    "LunarLanderContinuous": {"n_timesteps": 300000},
    "BipedalWalker": {"n_timesteps": 1000000},
}
ZOO_ENTRY = {"gamma": 0.98, "buffer_size": 200000, "learning_starts": 10000, "noise_type": "normal",
             "noise_std": 0.1, "gradient_steps": -1, "train_freq": (1, "episode"), "learning_rate": 1e-3,
             "net_arch": [400, 300]}  # fmt: skip
SB3_1_0_DEFAULTS = {"batch_size": 100, "tau": 0.005}
SB3_1_0_TD3 = {"policy_delay": 2, "target_policy_noise": 0.2, "target_noise_clip": 0.5, "n_critics": 2}
ZOO_BENCHMARK = {
    ("ddpg", "BipedalWalker"): (197.486, 141.580), ("ddpg", "LunarLanderContinuous"): (230.217, 92.372),
    ("ddpg", "Pendulum"): (-152.099, 94.282), ("td3", "BipedalWalker"): (305.990, 56.886),
    ("td3", "LunarLanderContinuous"): (207.451, 67.562), ("td3", "Pendulum"): (-151.855, 90.227),
}  # fmt: skip


@pytest.mark.parametrize("algorithm", ["ddpg", "td3"])
@pytest.mark.parametrize("task", sorted(ZOO_YML))
def test_zoo_presets_are_the_zoo_settings(algorithm, task):
    chosen = preset(f"zoo-{algorithm}-{task}")
    h = chosen.hyperparameters
    assert h["gamma"] == ZOO_ENTRY["gamma"] and h["buffer_capacity"] == ZOO_ENTRY["buffer_size"]
    assert h["learning_starts"] == chosen.warmup_steps == ZOO_ENTRY["learning_starts"]  # SB3 acts at random till then
    assert h["actor_lr"] == h["critic_lr"] == ZOO_ENTRY["learning_rate"]
    assert list(h["hidden_units"]) == ZOO_ENTRY["net_arch"] and h["critic_action_layer"] == 0  # SB3: (s, a) at input
    assert h["noise_type"] == "gaussian" and chosen.noise_fraction == ZOO_ENTRY["noise_std"]
    assert ZOO_ENTRY["train_freq"] == (1, "episode") and ZOO_ENTRY["gradient_steps"] == -1
    assert chosen.update_every == "episode"
    assert chosen.batch_size == SB3_1_0_DEFAULTS["batch_size"] and h["tau"] == SB3_1_0_DEFAULTS["tau"]
    assert chosen.total_steps == ZOO_YML[task]["n_timesteps"]
    td3 = algorithm == "td3"
    assert h.get("twin_critics", False) == td3
    assert h.get("policy_delay", 1) == (SB3_1_0_TD3["policy_delay"] if td3 else 1)
    assert h.get("target_policy_noise", 0.0) == (SB3_1_0_TD3["target_policy_noise"] if td3 else 0.0)
    assert (chosen.published.mean, chosen.published.std) == ZOO_BENCHMARK[(algorithm, task)]
    assert "a930f20" in chosen.source


def test_the_zoo_noise_is_a_fraction_of_the_half_range():
    """SB3 adds its noise to actions scaled to [-1, 1]: 0.1 there is 0.2 on Pendulum's [-2, 2]."""
    assert preset("zoo-td3-Pendulum").hyperparameters_for(gym.make("Pendulum-v1"))["noise_stddev"] == pytest.approx(0.2)
    env = gym.make("LunarLander-v3", continuous=True)
    assert preset("zoo-ddpg-LunarLanderContinuous").hyperparameters_for(env)["noise_stddev"] == pytest.approx(0.1)


def test_td3_paper_presets_follow_the_authors_code():
    paper, now = preset("td3-paper"), preset("td3-authors")
    assert paper.hyperparameters["hidden_units"] == (400, 300) and paper.batch_size == 100
    assert paper.hyperparameters["actor_lr"] == 1e-3 and paper.update_every == "episode"
    assert paper.warmup_steps == 10_000 and paper.hyperparameters["learning_starts"] == 0  # trains from episode 1
    assert now.hyperparameters["hidden_units"] == (256, 256) and now.batch_size == 256 and now.update_every == 1
    assert now.hyperparameters["actor_lr"] == 3e-4
    assert now.warmup_steps == now.hyperparameters["learning_starts"] == 25_000
    for chosen in (paper, now):
        assert chosen.hyperparameters["critic_action_layer"] == 0 and chosen.hyperparameters["gamma"] == 0.99


def test_every_preset_makes_an_agent_of_its_algorithm():
    pendulum = gym.make("Pendulum-v1")
    for name, chosen in PRESETS.items():
        agent = chosen.make_agent(pendulum, seed=0, hidden_units=(8, 8))
        assert ("TD3" in type(agent).__name__) == (chosen.algorithm == "td3"), name
    with pytest.raises(ValueError, match="unknown preset 'zoo-td3-Hopper'; known:"):
        preset("zoo-td3-Hopper")


@pytest.mark.parametrize("options", [{}, {"fast": True}, {"policy_delay": 2, "twin_critics": True},
                                     {"prioritized_replay": True}])  # fmt: skip
def test_no_gradient_step_before_learning_starts(options):
    fast = options.pop("fast", False)
    agent = make_agent_for(3, 1, 2.0, fast=fast, hidden_units=(8, 8), seed=0, learning_starts=100, jit_compile=False,
                           **options)  # fmt: skip
    fill(agent, 99)
    before = weights_of(agent)
    assert agent.update(batch_size=16, steps=3) is None
    assert all(np.array_equal(a, b) for a, b in zip(before, weights_of(agent), strict=True))
    fill(agent, 1, data_seed=1)
    assert agent.update(batch_size=16, steps=3) is not None
    assert not all(np.array_equal(a, b) for a, b in zip(before, weights_of(agent), strict=True))


def test_learning_starts_is_checked():
    with pytest.raises(ValueError, match="learning_starts must be a whole number from 0 to buffer_capacity"):
        make_agent_for(3, 1, 2.0, learning_starts=200, buffer_capacity=100)


@pytest.mark.parametrize("fast", [False, True])
def test_the_critic_can_take_the_action_at_its_input(fast):
    tutorial = make_agent_for(3, 1, 2.0, fast=fast, hidden_units=(8, 6), seed=0)
    at_input = make_agent_for(3, 1, 2.0, fast=fast, hidden_units=(8, 6), seed=0, critic_action_layer=0)
    assert tutorial.critic.state_layers[0].kernel.shape == (3, 8)  # the state alone, then the action joins
    assert at_input.critic.state_layers == []
    first = at_input.critic.joint_layers[0]
    assert first.kernel.shape == (3 + 1, 8)  # the first layer sees state and action
    # and the action reaches it: its row of the first kernel gets a gradient
    import tensorflow as tf

    states, actions = tf.random.normal((5, 3)), tf.random.normal((5, 1))
    with tf.GradientTape() as tape:
        q = at_input.critic(states, actions)
    assert np.abs(tape.gradient(q, first.kernel).numpy()[3]).sum() > 0
    # so moving the action moves Q through every layer: Q differs for two actions
    assert not np.allclose(at_input.critic(states, actions), at_input.critic(states, actions + 1.0))


def test_critic_action_layer_is_checked():
    with pytest.raises(ValueError, match="critic_action_layer must be a whole number from 0"):
        make_agent_for(3, 1, 2.0, hidden_units=(8, 8), critic_action_layer=3)


class CountingUpdates:
    """Wraps an agent's ``update`` to record each call's number of steps."""

    def __init__(self, agent):
        self.steps, self.update = [], agent.update
        agent.update = self

    def __call__(self, batch_size=64, steps=1):
        self.steps.append(steps)
        return self.update(batch_size, steps)


@pytest.mark.parametrize("fast", [False, True])
def test_per_episode_rhythm_does_as_many_steps_as_the_episode_had(fast):
    env = gym.make("LunarLander-v3", continuous=True)  # episodes of unequal length
    agent = make_agent(env, fast, hidden_units=(8, 8), seed=0, jit_compile=False)  # XLA would compile each size
    counter = CountingUpdates(agent)
    lengths = []
    train(agent, env, num_episodes=4, batch_size=16, seed=0, update_every="episode", verbose=False,
          on_episode_end=lambda episode, reward, info: lengths.append(info["steps"]))  # fmt: skip
    per_episode = list(np.diff([0, *lengths]))
    assert len(set(per_episode)) > 1
    assert counter.steps == [part for steps in per_episode for part in compiled_sizes(steps)]


def test_an_episode_is_updated_in_power_of_two_calls():
    """One compiled program per call size: these parts keep the sizes to a dozen, and the steps to the episode's."""
    for steps in range(1, 2100):
        parts = compiled_sizes(steps)
        assert sum(parts) == steps and len(set(parts)) == len(parts)
        assert all(part & (part - 1) == 0 for part in parts)
    assert compiled_sizes(1000) == [512, 256, 128, 64, 32, 8]


def test_parts_sample_the_batches_one_call_would():
    one, parts = (make_agent_for(3, 1, 2.0, hidden_units=(8, 8), seed=0, jit_compile=False) for _ in range(2))
    fill(one, 300)
    fill(parts, 300)
    one.update(batch_size=16, steps=7)
    for steps in compiled_sizes(7):
        parts.update(batch_size=16, steps=steps)
    assert all(np.array_equal(a, b) for a, b in zip(weights_of(one), weights_of(parts), strict=True))


def test_update_every_is_checked(pendulum):
    env = pendulum()
    agent = make_agent(env, hidden_units=(8, 8), seed=0)
    with pytest.raises(ValueError, match='update_every must be a whole number >= 1 or "episode"'):
        train(agent, env, num_episodes=1, update_every="episodes", verbose=False)


def test_a_resumed_run_goes_on_as_the_uninterrupted_one(tmp_path):
    """The checkpoint holds the environment's generators too: resuming changes no number."""
    settings = {"hyperparameters": {"hidden_units": (8, 8), "twin_critics": True, "target_policy_noise": 0.2,
                                    "policy_delay": 2, "learning_starts": 100, "jit_compile": False},
                "test_episodes": 1, "update_every": "episode", "batch_size": 16, "warmup_steps": 100}  # fmt: skip
    whole = train_and_test("Pendulum-v1", 0, max_total_steps=600, **settings)
    first = train_and_test("Pendulum-v1", 0, max_total_steps=400, checkpoint_dir=tmp_path, **settings)
    resumed = train_and_test("Pendulum-v1", 0, max_total_steps=600, checkpoint_dir=tmp_path, **settings)
    assert first["train_rewards"] == whole["train_rewards"][:2]
    assert resumed["train_rewards"] == whole["train_rewards"]
    assert resumed["test_rewards"] == whole["test_rewards"]
    assert resumed["curve_steps"] == whole["curve_steps"] == [200, 400, 600]
    assert resumed["train_seconds"] > first["train_seconds"]
    assert (whole["resumed_from_episode"], first["resumed_from_episode"], resumed["resumed_from_episode"]) == (0, 0, 2)


def test_a_preset_can_store_time_outs_as_terminal():
    """The zoo's SB3 1.0 runs' handling, as an option: recorded, and the cut-offs change what the critic learns."""
    from ddpg_tf.experiments.presets import run_preset

    small = {"hidden_units": (8, 8), "learning_starts": 100, "jit_compile": False}
    default = run_preset("zoo-ddpg-Pendulum", 0, total_steps=400, test_episodes=1, **small)
    terminal = run_preset("zoo-ddpg-Pendulum", 0, total_steps=400, test_episodes=1, timeouts_as_terminal=True, **small)
    assert "timeouts_as_terminal" not in default["train_settings"]
    assert terminal["train_settings"]["timeouts_as_terminal"] is True
    assert terminal["train_rewards"] == default["train_rewards"]  # random warm-up actions: the same data
    assert terminal["test_rewards"] != default["test_rewards"]  # but other targets, so another trained actor


@pytest.mark.parametrize("name", ["zoo-td3-Pendulum", "zoo-ddpg-Pendulum"])
def test_the_final_bias_is_the_trained_agents(tmp_path, name):
    """benchmarks/final_bias.py restores the run's last checkpoint: the twins' smaller estimate, not a fresh agent's."""
    import sys
    from pathlib import Path

    from ddpg_tf.analysis.bias import estimate_and_return
    from ddpg_tf.checkpoints import load_checkpoint
    from ddpg_tf.experiments.presets import run_preset

    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))
    import final_bias

    small = {"hidden_units": (8, 8), "learning_starts": 100, "jit_compile": False}
    run_preset(name, 0, total_steps=400, test_episodes=1, checkpoint_dir=str(tmp_path), **small)
    measured = final_bias.measure(name, 0, tmp_path, states=3, rollouts=2, horizon=60, **small)
    env = preset(name).make_env()
    trained, fresh = (preset(name).make_agent(env, seed=0, **small) for _ in range(2))
    load_checkpoint(trained, tmp_path)
    seeds = range(final_bias.START_SEEDS, final_bias.START_SEEDS + 3)
    for agent, same in ((trained, True), (fresh, False)):
        again = estimate_and_return(agent, "Pendulum-v1", seeds, 60)["twin_min_estimates"]
        assert (measured["twin_min_estimates"] == again) is same
    assert measured["episodes_trained"] == 2
    assert ("smoothing_gap" in measured) == name.startswith("zoo-td3")
    with pytest.raises(FileNotFoundError, match="no checkpoint"):
        final_bias.measure(name, 0, tmp_path / "none", **small)
