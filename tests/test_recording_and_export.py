import os

import gymnasium as gym
import imageio.v2 as imageio
import numpy as np
import pytest
import tensorflow as tf

from ddpg_tf import DDPGAgent, record_episode, test_agent

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")


def test_record_episode_writes_a_gif_of_a_noise_free_episode(tmp_path):
    env = gym.make("Pendulum-v1", render_mode="rgb_array")
    agent = DDPGAgent.from_env(env, hidden_units=(8,), seed=0)
    total = record_episode(agent, env, tmp_path / "episode.gif", max_steps=20, seed=3, every=2)
    frames = imageio.mimread(tmp_path / "episode.gif")
    assert len(frames) == 1 + 10 and frames[0].shape[:2] == (500, 500)
    assert total == pytest.approx(test_agent(agent, gym.make("Pendulum-v1"), 1, 20, seed=3, verbose=False)[0])


def test_record_episode_needs_rgb_array_rendering(tmp_path):
    env = gym.make("Pendulum-v1")
    with pytest.raises(ValueError, match="render_mode='rgb_array'"):
        record_episode(DDPGAgent.from_env(env, hidden_units=(8,)), env, tmp_path / "x.gif")


def test_exported_actor_serves_the_same_actions(tmp_path):
    agent = DDPGAgent(3, 2, [1.0, 3.0], [0.0, -1.0], hidden_units=(16,), seed=0)
    agent.export_actor(tmp_path / "actor_savedmodel")
    served = tf.saved_model.load(str(tmp_path / "actor_savedmodel"))
    states = np.random.default_rng(0).normal(size=(6, 3)).astype(np.float32)
    expected = np.stack([agent.get_action(s, add_noise=False) for s in states])
    np.testing.assert_allclose(served.serve(states).numpy(), expected, rtol=1e-5, atol=1e-6)
