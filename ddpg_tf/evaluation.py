"""Train a fresh agent, then test it without noise on start states it never trained on.

One function for every comparison in the package and its benchmarks (the sweep, the
results across environments), so that they all measure the same thing the same way.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from typing import Any

import numpy as np

TEST_SEED_OFFSET = 10_000  # test episodes start from environment seeds 10_000 + seed onwards


def train_and_test(
    env_id: str,
    seed: int,
    *,
    hyperparameters: Mapping[str, Any] | None = None,
    env_kwargs: Mapping[str, Any] | None = None,
    episodes: int | None = None,
    max_total_steps: int | None = None,
    warmup_steps: int = 0,
    test_episodes: int = 5,
    update_every: int = 50,
    batch_size: int = 64,
) -> dict[str, Any]:
    """Train ``DDPGAgent.from_env(env, seed=seed, **hyperparameters)``, then test it.

    :param env_id: a gymnasium id, made with ``env_kwargs``; episodes run to its own time limit.
    :param seed: seeds the agent and the training environment.
    :param hyperparameters: ``DDPGAgent`` keyword arguments (the rest keep their defaults).
    :param episodes: training episodes; ``None`` with ``max_total_steps`` means as many as the budget takes.
    :param max_total_steps: stop after the episode in which this many environment steps were taken.
    :param warmup_steps: uniformly random actions for the first steps.
    :param test_episodes: noise-free episodes from environment seeds ``10_000 + seed`` onwards.
    :param update_every: gradient steps per compiled call, one per environment step on average.
    :param batch_size: transitions per gradient step.
    :return: ``final_return`` (mean test return), ``test_rewards``, ``train_rewards``,
        ``curve_steps`` (environment steps after each training episode), ``train_seconds``.
    """
    import gymnasium as gym

    from ddpg_tf.agent import DDPGAgent
    from ddpg_tf.training import test_agent, train

    if episodes is None and max_total_steps is None:
        raise ValueError("give a budget: episodes, max_total_steps or both")
    env = gym.make(env_id, **dict(env_kwargs or {}))
    agent = DDPGAgent.from_env(env, seed=seed, **dict(hyperparameters or {}))
    curve_steps: list[int] = []

    def remember_steps(episode: int, reward: float, info: dict[str, Any]) -> None:
        curve_steps.append(int(info["steps"]))

    start = time.perf_counter()
    history = train(agent, env, 10**9 if episodes is None else episodes, batch_size=batch_size, seed=seed,
                    update_every=update_every, warmup_steps=warmup_steps, max_total_steps=max_total_steps,
                    on_episode_end=remember_steps, verbose=False)  # fmt: skip
    seconds = time.perf_counter() - start
    tests = test_agent(agent, env, test_episodes, seed=TEST_SEED_OFFSET + seed, verbose=False)
    env.close()
    final = float(np.mean(tests))
    if not np.isfinite(final):
        raise ValueError(f"the test return is {final} for {dict(hyperparameters or {})}, seed {seed}")
    return {"final_return": final, "test_rewards": tests, "train_rewards": history, "curve_steps": curve_steps,
            "train_seconds": seconds}  # fmt: skip
