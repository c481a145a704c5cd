"""Helpers the course notebooks share: the quick mode used by the tests."""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import TYPE_CHECKING, TypeVar

if TYPE_CHECKING:
    from ddpg_tf.agent import DDPGAgent

T = TypeVar("T")


def is_quick() -> bool:
    """True when ``DDPG_QUICK=1``: the tests run every notebook with tiny budgets."""
    return os.environ.get("DDPG_QUICK", "") == "1"


def budget(full: T, quick: T) -> T:
    """``full`` for a real run, ``quick`` under ``DDPG_QUICK=1`` (e.g. ``budget(200, 3)`` episodes)."""
    return quick if is_quick() else full


def run_dir() -> Path:
    """Where notebooks leave artifacts for later notebooks; quick and full runs never mix."""
    return Path("runs") / ("quick" if is_quick() else "full")


def load_or_train_pendulum_agent(path: Path | None = None) -> DDPGAgent:
    """The agent notebook 05 trains and saves; trained (and saved) here with its settings if missing.

    Notebooks 06 and 08 study that agent. Loading it saves a 200-episode run; when
    it is not there (a notebook opened on its own) the same seeded run is repeated.
    """
    import gymnasium as gym

    from ddpg_tf.agent import DDPGAgent
    from ddpg_tf.training import train

    path = run_dir() / "pendulum_agent" if path is None else Path(path)
    if (path / "config.json").is_file():
        print("loaded the agent trained in notebook 05 from", path)
        return DDPGAgent.load(path)
    print("no saved agent found: training one here (seed 0)")
    env = gym.make("Pendulum-v1")
    agent = DDPGAgent.from_env(env, seed=0)
    start = time.perf_counter()
    train(agent, env, num_episodes=budget(200, 3), max_steps=200, batch_size=64, seed=0)
    print(f"trained in {time.perf_counter() - start:.0f} s")
    agent.save(path)
    return agent
