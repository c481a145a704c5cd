"""Episodes without learning: the tutorial's test loop, and how long an episode may run.

``train`` and its evaluations both run noise-free episodes through ``test_agent``; it
lives here, below both, so that the callbacks that evaluate need nothing from ``training``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ddpg_tf.agent import DDPGAgent
from ddpg_tf.checks import check_env_spaces


def check_agent_fits(agent: DDPGAgent, env: Any) -> None:
    state_dim, action_dim, low, high = check_env_spaces(env)
    if (state_dim, action_dim) != (agent.state_dim, agent.action_dim):
        raise ValueError(
            f"the agent expects states of size {agent.state_dim} and actions of size {agent.action_dim}, "
            f"the environment has {state_dim} and {action_dim}"
        )
    if not (np.allclose(low, agent.action_low) and np.allclose(high, agent.action_high)):
        raise ValueError(
            f"the agent's action bounds [{agent.action_low}, {agent.action_high}] differ from the "
            f"environment's [{low}, {high}]"
        )


def episode_limit(env: Any, requested: int | None = None) -> int:
    """The requested limit, else the environment's own time limit (Pendulum: 200), else 1000."""
    if requested is not None:
        if int(requested) < 1:
            raise ValueError(f"max_steps must be >= 1 or None (the environment's limit), got {requested}")
        return int(requested)
    spec = getattr(env, "spec", None)
    return spec.max_episode_steps if spec is not None and spec.max_episode_steps else 1000


def test_agent(
    agent: DDPGAgent,
    env: Any,
    episodes: int = 5,
    max_steps: int | None = None,
    seed: int | None = None,
    verbose: bool = True,
) -> list[float]:
    """Run noise-free episodes and return their total rewards.

    :param agent: the agent to test (its sizes and bounds must fit ``env``).
    :param env: the environment to test on.
    :param episodes: how many episodes (the tutorial's 5).
    :param max_steps: steps per episode at most; ``None`` means the environment's time limit.
    :param seed: episode ``i`` starts from ``env.reset(seed=seed + i)``; ``None``: unseeded.
    :param verbose: print the tutorial's ``Test Episode 1, Total Reward: ...`` lines.
    """
    check_agent_fits(agent, env)
    max_steps = episode_limit(env, max_steps)
    totals: list[float] = []
    for episode in range(episodes):
        state, _ = env.reset(seed=seed + episode if seed is not None else None)
        total = 0.0
        for _ in range(max_steps):
            state, reward, terminated, truncated, _ = env.step(agent.get_action(state, add_noise=False))
            total += float(reward)
            if terminated or truncated:
                break
        totals.append(total)
        if verbose:
            print(f"Test Episode {episode + 1}, Total Reward: {total:.2f}", flush=True)
    return totals


test_agent.__test__ = False  # not a pytest test, despite its tutorial name
