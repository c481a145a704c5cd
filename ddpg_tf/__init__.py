"""DDPG in TensorFlow 2 / Keras 3, shaped like the tutorial the course follows.

The algorithm's own path sits at the top of the package: ``agent`` (``DDPGAgent``),
``networks`` (``Actor``, ``Critic``), ``replay_buffer``, ``noise``, ``training`` (``train``,
``test_agent``), ``callbacks`` and ``hyperparameters``, with the small modules they share
(``checks``, ``seeding``, ``persistence``, ``checkpoints``, ``progress``, ``plotting``).
They import nothing from the folders, which a learner may read in any order, or not at all:

- ``algorithms/``: TD3 and prioritized replay as subclasses, and ``make_agent``;
- ``fast/``: agents that give the same numbers faster;
- ``analysis/``: measuring an agent (tests on held-out starts, bias, diagnostics, rliable);
- ``envs/``: the application tasks of notebook 09, fresh Box2D physics;
- ``experiments/``: presets, runs side by side, sweeps, thread counts, the command line;
- ``course/``: the notebooks' quick mode and the exercises' checks.

The names below are loaded when first used, so ``from ddpg_tf import ReplayBuffer`` loads
the replay buffer's module and not the others.
"""

from __future__ import annotations

import importlib
from typing import Any

# First, before anything loads TensorFlow: importing this module loads it with its
# start-up log lines hidden (they look like errors in Jupyter). DDPG_TF_STARTUP_LOG=1
# shows them again; see ddpg_tf/quiet_tensorflow.py.
from ddpg_tf import quiet_tensorflow as _quiet_tensorflow  # noqa: F401

_HOMES = {  # public name -> the module that defines it
    "Actor": "networks",
    "Batch": "replay_buffer",
    "Critic": "networks",
    "DDPGAgent": "agent",
    "DataCentreCoolingEnv": "envs",
    "GaussianNoise": "noise",
    "OrnsteinUhlenbeckNoise": "noise",
    "ParameterNoise": "noise",
    "PrioritizedDDPGAgent": "algorithms.prioritized_replay",
    "PrioritizedReplayBuffer": "algorithms.prioritized_replay",
    "ReplayBuffer": "replay_buffer",
    "SumTree": "algorithms.prioritized_replay",
    "TD3Agent": "algorithms.td3",
    "VehicleControlEnv": "envs",
    "make_agent": "algorithms.factory",
    "moving_average": "plotting",
    "plot_rewards": "plotting",
    "record_episode": "analysis.recording",
    "soft_update": "agent",
    "test_agent": "training",
    "train": "training",
}
__all__ = sorted(_HOMES)
__version__ = "0.1.0"


def __getattr__(name: str) -> Any:
    """``ddpg_tf.NAME``: import NAME's module on first use (PEP 562)."""
    if name not in _HOMES:
        raise AttributeError(f"module 'ddpg_tf' has no attribute {name!r}")
    value = getattr(importlib.import_module(f"ddpg_tf.{_HOMES[name]}"), name)
    globals()[name] = value  # the next lookup is a plain attribute
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_HOMES))
