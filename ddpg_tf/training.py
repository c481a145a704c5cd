"""The tutorial's training and testing loops, with gymnasium 1.x semantics.

Only ``terminated`` is stored as ``done``: Pendulum never terminates, it is cut off
after 200 steps (``truncated``), and that cut-off says nothing about the value of
the state it stopped in, so the critic must still bootstrap from it.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ddpg_tf.agent import DDPGAgent
from ddpg_tf.checks import as_finite_scalar, check_env_spaces

EpisodeCallback = Callable[[int, float, dict[str, Any]], None]


def _check_agent_fits(agent: DDPGAgent, env: Any) -> None:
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


def train(
    agent: DDPGAgent,
    env: Any,
    num_episodes: int = 200,
    max_steps: int = 200,
    batch_size: int = 64,
    seed: int | None = None,
    *,
    update_every: int = 1,
    warmup_steps: int = 0,
    log_every: int = 10,
    verbose: bool = True,
    on_episode_end: EpisodeCallback | None = None,
) -> list[float]:
    """Train ``agent`` on ``env`` and return the total reward of each episode.

    ``update_every=1`` is the tutorial's rhythm: one gradient step after every
    environment step. ``update_every=N`` does N gradient steps in one compiled call
    every N environment steps: the same number of updates, far less call overhead.
    ``warmup_steps`` takes uniformly random actions for the first steps of the run.
    ``seed`` seeds the environment; the agent's own randomness is seeded by its
    ``seed`` argument. ``on_episode_end(episode, reward, info)`` is called after
    each episode with the losses and step count in ``info``.
    """
    if update_every < 1:
        raise ValueError(f"update_every must be a positive integer, got {update_every}")
    _check_agent_fits(agent, env)
    if seed is not None:
        env.action_space.seed(seed)
    rewards_history: list[float] = []
    total_steps = 0
    # With updates every N > 1 steps the actor is still between updates, so acting
    # goes through a numpy snapshot of it (about 20x cheaper than a TensorFlow call),
    # dropped whenever the weights may have changed.
    snapshot = None
    for episode in range(num_episodes):
        state, _ = env.reset(seed=seed if episode == 0 else None)
        episode_reward = 0.0
        losses: tuple[float, float] | None = None
        for _ in range(max_steps):
            if total_steps < warmup_steps:
                action = np.asarray(env.action_space.sample(), dtype=np.float32)
            elif update_every == 1:
                action = agent.get_action(state)
            else:
                snapshot = snapshot or agent.policy_snapshot()
                action = snapshot(state)
            next_state, reward, terminated, truncated, _ = env.step(action)
            reward = as_finite_scalar(reward, "reward from env.step")
            agent.buffer.add(state, action, reward, next_state, terminated)
            total_steps += 1
            if total_steps % update_every == 0:
                learned = agent.learn(update_every, batch_size)
                if learned is not None:
                    losses, snapshot = learned, None
            state = next_state
            episode_reward += reward
            if terminated or truncated:
                break
        agent.end_episode(batch_size)
        snapshot = None  # a new perturbed actor (parameter noise); the callback may change weights too
        rewards_history.append(episode_reward)
        if verbose and episode % log_every == 0:
            print(f"Episode {episode}, Avg Reward: {np.mean(rewards_history[-log_every:]):.2f}", flush=True)
        if on_episode_end is not None:
            info = {"steps": total_steps, "critic_loss": None, "actor_loss": None}
            if losses is not None:
                info["critic_loss"], info["actor_loss"] = losses
            on_episode_end(episode, episode_reward, info)
    return rewards_history


def test_agent(
    agent: DDPGAgent,
    env: Any,
    episodes: int = 5,
    max_steps: int = 200,
    seed: int | None = None,
    verbose: bool = True,
) -> list[float]:
    """Run noise-free episodes and return their total rewards."""
    _check_agent_fits(agent, env)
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
