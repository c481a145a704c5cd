"""TensorBoard logs written by train(logdir=...), read back from the event files."""

import gymnasium as gym
import numpy as np
import pytest
import tensorflow as tf
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from ddpg_tf import DDPGAgent, train


def run(logdir=None):
    env = gym.make("Pendulum-v1")
    agent = DDPGAgent.from_env(env, hidden_units=(32, 32), seed=0)
    history = train(agent, env, num_episodes=4, max_steps=50, batch_size=32, seed=0, verbose=False, logdir=logdir)
    return history


def scalars(logdir) -> dict[str, list[tuple[int, float]]]:
    events = EventAccumulator(str(logdir), size_guidance={"tensors": 0})
    events.Reload()
    return {
        tag: [(e.step, float(tf.make_ndarray(e.tensor_proto))) for e in events.Tensors(tag)]
        for tag in events.Tags()["tensors"]
    }


def test_train_logs_return_losses_mean_q_and_noise(tmp_path):
    history = run(tmp_path / "logs")
    logged = scalars(tmp_path / "logs")
    assert {"episode/return", "train/critic_loss", "train/actor_loss", "train/mean_q",
            "explore/noise_stddev", "explore/env_steps"} <= set(logged)  # fmt: skip
    assert [step for step, _ in logged["episode/return"]] == [0, 1, 2, 3]
    np.testing.assert_allclose([v for _, v in logged["episode/return"]], history, rtol=1e-5)
    assert [v for _, v in logged["explore/env_steps"]] == [50, 100, 150, 200]
    assert all(v == pytest.approx(0.2) for _, v in logged["explore/noise_stddev"])
    assert [s for s, _ in logged["train/critic_loss"]] == [0, 1, 2, 3]  # updates start at step 32


def test_logging_does_not_change_training(tmp_path):
    assert run(tmp_path / "logs") == run(None)
