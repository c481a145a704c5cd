"""DDPG in TensorFlow 2 / Keras 3, shaped like the tutorial the course follows."""

import os

# TensorFlow prints a page of C++ start-up notices; keep the course output readable.
# Set TF_CPP_MIN_LOG_LEVEL yourself before importing to see them.
os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "2")

from ddpg_tf.agent import DDPGAgent, soft_update
from ddpg_tf.envs import DataCentreCoolingEnv, VehicleControlEnv
from ddpg_tf.networks import Actor, Critic
from ddpg_tf.noise import GaussianNoise, OrnsteinUhlenbeckNoise, ParameterNoise
from ddpg_tf.plotting import moving_average, plot_rewards
from ddpg_tf.prioritized_replay import PrioritizedReplayBuffer, SumTree
from ddpg_tf.recording import record_episode
from ddpg_tf.replay_buffer import ReplayBuffer
from ddpg_tf.training import test_agent, train

__all__ = [
    "Actor",
    "Critic",
    "DDPGAgent",
    "DataCentreCoolingEnv",
    "GaussianNoise",
    "OrnsteinUhlenbeckNoise",
    "ParameterNoise",
    "PrioritizedReplayBuffer",
    "ReplayBuffer",
    "SumTree",
    "VehicleControlEnv",
    "moving_average",
    "plot_rewards",
    "record_episode",
    "soft_update",
    "test_agent",
    "train",
]
__version__ = "0.1.0"
