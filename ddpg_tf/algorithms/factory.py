"""Which agent class a set of hyperparameters needs, and an agent made from them.

The classes stay small by each implementing its own changes: ``DDPGAgent`` (the
tutorial's), ``TD3Agent`` (TD3's three changes), ``PrioritizedDDPGAgent`` (prioritized
replay), and their ``ddpg_tf.fast`` twins, which give the same numbers faster. Code that
takes hyperparameters as data (the command line, sweeps, benchmarks) makes its agents here.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ddpg_tf.agent import DDPGAgent
from ddpg_tf.checks import check_env_spaces
from ddpg_tf.hyperparameters import Hyperparameters


def agent_class(hyperparameters: Mapping[str, Any], fast: bool = False) -> type[DDPGAgent]:
    """The class that implements ``hyperparameters``; ``fast``: its ``ddpg_tf.fast`` twin.

    ``split_action_gradient`` exists only in the fast agents, so it implies ``fast``.
    """
    from ddpg_tf.algorithms.prioritized_replay import PrioritizedDDPGAgent
    from ddpg_tf.algorithms.td3 import TD3Agent
    from ddpg_tf.fast import FastDDPGAgent, FastPrioritizedDDPGAgent, FastTD3Agent

    config = Hyperparameters.from_mapping(hyperparameters)
    fast = fast or config.split_action_gradient
    if config.is_td3 and config.prioritized_replay:
        raise ValueError("prioritized replay is not implemented for TD3's options here: choose one of the two")
    if config.is_td3:
        return FastTD3Agent if fast else TD3Agent
    if config.prioritized_replay:
        return FastPrioritizedDDPGAgent if fast else PrioritizedDDPGAgent
    return FastDDPGAgent if fast else DDPGAgent


def make_agent(env: Any, fast: bool = False, agent_type: type[DDPGAgent] | None = None,
               **hyperparameters: Any) -> DDPGAgent:  # fmt: skip
    """An agent sized for ``env`` whose class implements ``hyperparameters`` (see ``agent_class``).

    TD3's options given here keep ``Hyperparameters``' defaults for the others (all off),
    so ``make_agent(env, twin_critics=True)`` has twin critics alone; ``TD3Agent(...)``
    itself starts from the paper's settings. ``agent_type``: your own class (a subclass of
    ``DDPGAgent``) instead of the one the settings choose; ``fast`` is then not consulted,
    and the class itself refuses options it does not implement.
    """
    state_dim, action_dim, low, high = check_env_spaces(env)
    return make_agent_for(state_dim, action_dim, high, low, fast=fast, agent_type=agent_type, **hyperparameters)


def make_agent_for(state_dim: int, action_dim: int, action_high: Any, action_low: Any = None, fast: bool = False,
                   agent_type: type[DDPGAgent] | None = None, **hyperparameters: Any) -> DDPGAgent:  # fmt: skip
    """``make_agent`` with the sizes and bounds given instead of an environment."""
    if agent_type is not None and not (isinstance(agent_type, type) and issubclass(agent_type, DDPGAgent)):
        raise TypeError(f"agent_type must be a subclass of DDPGAgent, got {agent_type!r}")
    cls = agent_class(hyperparameters, fast) if agent_type is None else agent_type
    config = Hyperparameters.from_mapping(hyperparameters)
    options = {name: getattr(config, name) for name in cls.handles if name in Hyperparameters.names()}
    return cls(state_dim, action_dim, action_high, action_low, **{**hyperparameters, **options})


def load_any_agent(path: Any, fast: bool = False) -> DDPGAgent:
    """The agent saved in the folder ``path``, whatever its class (``fast``: as its ``ddpg_tf.fast`` twin).

    ``DDPGAgent.load`` finds only the classes already imported; this imports them all first.
    """
    from ddpg_tf.algorithms.prioritized_replay import PrioritizedDDPGAgent  # noqa: F401 (imported: found)
    from ddpg_tf.algorithms.td3 import TD3Agent  # noqa: F401
    from ddpg_tf.fast import FastDDPGAgent

    return (FastDDPGAgent if fast else DDPGAgent).load(path)
