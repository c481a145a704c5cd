"""Hyperparameter sweeps: one hyperparameter at a time around the defaults, over seeds.

This is the design of the tutorial's first exercise: change one learning rate, tau or
the noise, keep the rest at the defaults, and run each value on several seeds, since
one seed says little about DDPG. ``sweep`` runs the trials one after the other on this
machine and needs nothing more; ``ddpg_tf.tune.tune_sweep`` runs the same trials on
Ray Tune, locally or on a cluster. Both return the same records.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure

Record = dict[str, Any]


def sweep_trials(values: Mapping[str, Sequence[Any]], seeds: Iterable[int]) -> list[Record]:
    """Every (hyperparameter, value, seed) of a one-at-a-time sweep, in run order."""
    if not values:
        raise ValueError("values is empty: give at least one hyperparameter and its values")
    seeds = list(seeds)
    if not seeds:
        raise ValueError("seeds is empty: give at least one seed")
    from ddpg_tf.agent import DDPGAgent

    known = DDPGAgent.__init__.__kwdefaults__ or {}
    trials = []
    for name, options in values.items():
        if name not in known:
            raise ValueError(f"{name!r} is not a DDPGAgent hyperparameter; known: {sorted(known)}")
        if len(options) == 0:
            raise ValueError(f"no values given for {name!r}")
        trials += [{"parameter": name, "value": value, "seed": seed} for value in options for seed in seeds]
    return trials


def evaluate_config(
    hyperparameters: Mapping[str, Any],
    seed: int,
    *,
    env_id: str = "Pendulum-v1",
    env_kwargs: Mapping[str, Any] | None = None,
    episodes: int = 40,
    test_episodes: int = 5,
    update_every: int = 50,
    batch_size: int = 64,
) -> Record:
    """Train a fresh agent with these DDPGAgent arguments, then test it without noise.

    The final return is the mean of ``test_episodes`` noise-free episodes on environment
    seeds the run never trained on (10_000 + seed onwards), so exploration noise does
    not blur the comparison.
    """
    import gymnasium as gym

    from ddpg_tf.agent import DDPGAgent
    from ddpg_tf.training import episode_limit, test_agent, train

    env = gym.make(env_id, **dict(env_kwargs or {}))
    limit = episode_limit(env)
    agent = DDPGAgent.from_env(env, seed=seed, **dict(hyperparameters))
    start = time.perf_counter()
    history = train(agent, env, episodes, limit, batch_size, seed=seed, update_every=update_every, verbose=False)
    seconds = time.perf_counter() - start
    tests = test_agent(agent, env, test_episodes, limit, seed=10_000 + seed, verbose=False)
    env.close()
    final = float(np.mean(tests))
    if not math.isfinite(final):
        raise ValueError(f"the test return is {final} for {dict(hyperparameters)}, seed {seed}")
    return {"final_return": final, "train_rewards": history, "train_seconds": seconds}


def sweep(
    values: Mapping[str, Sequence[Any]],
    seeds: Iterable[int] = (0, 1, 2),
    *,
    verbose: bool = True,
    **run_settings: Any,
) -> list[Record]:
    """Run a one-at-a-time sweep locally, trial after trial; ``run_settings`` go to ``evaluate_config``."""
    records = []
    for trial in sweep_trials(values, seeds):
        outcome = evaluate_config({trial["parameter"]: trial["value"]}, trial["seed"], **run_settings)
        records.append({**trial, **outcome})
        if verbose:
            name, value, seed = trial["parameter"], trial["value"], trial["seed"]
            final, seconds = outcome["final_return"], outcome["train_seconds"]
            print(f"{name}={value!r}, seed {seed}: final return {final:.1f} ({seconds:.0f} s)", flush=True)
    return records


def summarise(records: Sequence[Record]) -> list[Record]:
    """Mean, standard deviation and count of the final return for each (hyperparameter, value)."""
    groups: dict[tuple[str, Any], list[float]] = {}
    for record in records:
        groups.setdefault((record["parameter"], record["value"]), []).append(record["final_return"])
    return [{"parameter": name, "value": value, "mean": float(np.mean(returns)), "std": float(np.std(returns)),
             "seeds": len(returns)} for (name, value), returns in groups.items()]  # fmt: skip


def plot_sweep(records: Sequence[Record], title: str = "Final test return against each hyperparameter") -> Figure:
    """One panel per hyperparameter: every seed's final return, and their mean, against the value."""
    names = list(dict.fromkeys(record["parameter"] for record in records))
    if not names:
        raise ValueError("no records to plot")
    figure = Figure(figsize=(3.6 * len(names), 3.4))
    for axes, name in zip(figure.subplots(1, len(names), squeeze=False)[0], names):
        mine = [record for record in records if record["parameter"] == name]
        axes.scatter([r["value"] for r in mine], [r["final_return"] for r in mine], s=14, alpha=0.6, label="one seed")
        rows = sorted(summarise(mine), key=lambda row: row["value"])
        axes.plot([row["value"] for row in rows], [row["mean"] for row in rows], "o-", color="black", label="mean")
        if all(r["value"] > 0 for r in mine) and max(r["value"] for r in mine) / min(r["value"] for r in mine) > 20:
            axes.set_xscale("log")
        axes.set_xlabel(name)
        axes.set_ylabel("Final test return")
        axes.grid(alpha=0.3)
        axes.legend(fontsize=7)
    figure.suptitle(title, fontsize=11)
    figure.tight_layout()
    return figure
