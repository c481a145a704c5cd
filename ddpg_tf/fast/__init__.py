"""Agents that give the readable agents' numbers faster; see ``ddpg_tf/fast/agent.py``.

The readable core (``ddpg_tf.agent``, ``ddpg_tf.algorithms.td3``) imports nothing from here.
"""

from ddpg_tf.fast.agent import FastAgent, FastDDPGAgent, FastPrioritizedDDPGAgent, FastTD3Agent
from ddpg_tf.fast.numpy_policy import numpy_forward, policy_snapshot

__all__ = ["FastAgent", "FastDDPGAgent", "FastPrioritizedDDPGAgent", "FastTD3Agent", "numpy_forward",
           "policy_snapshot"]  # fmt: skip
