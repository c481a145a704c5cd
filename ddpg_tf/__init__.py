"""DDPG in TensorFlow 2 / Keras 3, shaped like the tutorial the course follows."""

# First, before anything loads TensorFlow: importing this module loads it with its
# start-up log lines hidden (they look like errors in Jupyter). DDPG_TF_STARTUP_LOG=1
# shows them again; see ddpg_tf/quiet_tensorflow.py.
from ddpg_tf import quiet_tensorflow as _quiet_tensorflow  # noqa: F401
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
