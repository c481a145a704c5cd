"""Helpers the course notebooks share: the quick mode used by the tests."""

from __future__ import annotations

import json
import os
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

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


def on_step_grid(records: Sequence[Mapping[str, Any]], field: str, grid: np.ndarray) -> np.ndarray:
    """One run's records (each with ``steps``) interpolated onto ``grid``; NaN beyond the run.

    Episodes of different lengths put each seed's evaluations at different step
    counts; on a common grid the seeds can be averaged.
    """
    steps = [record["steps"] for record in records]
    return np.interp(grid, steps, [record[field] for record in records], left=np.nan, right=np.nan)


def load_or_run(path: Path, settings: Mapping[str, Any], keys: Sequence[str], run_one: Callable[[str], dict],
                report: Callable[[str, dict], None]) -> dict[str, dict]:  # fmt: skip
    """``{key: run_one(key)}`` for every key, saved in ``path``; reused in full mode when ``settings`` match.

    A notebook's long comparison then runs once: reopening the notebook, or re-running
    it after a text edit, reads the saved runs (and says so) instead of training again.
    Each run is saved as it finishes, so an interrupted comparison (a kernel stopped, a
    cell's time limit) goes on from the runs it had finished.
    """
    runs: dict[str, dict] = {}
    earlier_seconds = 0.0
    if path.is_file() and not is_quick():
        saved = json.loads(path.read_text())
        if saved["settings"] == json.loads(json.dumps(settings)):
            runs = {key: run for key, run in saved["runs"].items() if key in keys}
            earlier_seconds = saved["total_seconds"]
    if len(runs) == len(keys):
        print(f"reusing {path}: same settings, trained in {earlier_seconds:.0f} s")
    elif runs:
        print(f"going on from {path}: {len(runs)} of {len(keys)} runs saved, {earlier_seconds:.0f} s of training")
    start, total = time.perf_counter(), None
    for key in keys:
        if key not in runs:
            runs[key] = run_one(key)
            path.parent.mkdir(parents=True, exist_ok=True)
            total = earlier_seconds + time.perf_counter() - start
            path.write_text(json.dumps({"settings": settings, "runs": runs, "total_seconds": total}))
        report(key, runs[key])
    if total is not None:
        print(f"all {len(keys)} runs: {total:.0f} s")
    return {key: runs[key] for key in keys}
