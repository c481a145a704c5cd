"""Hyperparameter sweeps: one hyperparameter at a time around the defaults, over seeds.

This is the design of the tutorial's first exercise: change one learning rate, tau or
the noise, keep the rest at the defaults, and run each value on several seeds, since
one seed says little about DDPG. ``sweep`` runs the trials one after the other on this
machine and needs nothing more; ``ddpg_tf.experiments.tune.tune_sweep`` runs the same trials on
Ray Tune, locally or on a cluster. Both return the same records.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from ddpg_tf.analysis.evaluation import train_and_test
from ddpg_tf.hyperparameters import Hyperparameters

Record = dict[str, Any]


def sweep_trials(values: Mapping[str, Sequence[Any]], seeds: Iterable[int]) -> list[Record]:
    """Every (hyperparameter, value, seed) of a one-at-a-time sweep, in run order.

    :param values: hyperparameter name -> the values to try (names: ``Hyperparameters.names()``).
    :param seeds: each value runs once per seed.
    """
    if not values:
        raise ValueError("values is empty: give at least one hyperparameter and its values")
    seeds = list(seeds)
    if not seeds:
        raise ValueError("seeds is empty: give at least one seed")
    known = set(Hyperparameters.names()) - {"seed"}  # the seed is the sweep's own axis
    trials = []
    for name, options in values.items():
        if name not in known:
            raise ValueError(f"{name!r} is not a DDPGAgent hyperparameter; known: {sorted(known)}")
        if len(options) == 0:
            raise ValueError(f"no values given for {name!r}")
        trials += [{"parameter": name, "value": value, "seed": seed} for value in options for seed in seeds]
    return trials


def setting_key(trial: Record) -> tuple[str, str]:
    """What a trial really runs: its changed hyperparameter (none if set to the default) and seed.

    A one-at-a-time sweep tries every hyperparameter's default once per hyperparameter;
    trials with the same key give the same result, so each key needs to run only once.
    """
    default = Hyperparameters.defaults()[trial["parameter"]]
    changed = {} if _is_default(trial["value"], default) else {trial["parameter"]: trial["value"]}
    return repr(sorted(changed.items())), repr(trial["seed"])


def _is_default(value: Any, default: Any) -> bool:
    if isinstance(default, tuple):
        return isinstance(value, list | tuple) and tuple(value) == default
    return type(value) is type(default) and value == default  # True is not 1, 1 is not 1.0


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
    agent_type: type | None = None,
) -> Record:
    """One sweep trial: ``ddpg_tf.analysis.evaluation.train_and_test`` with these DDPGAgent arguments.

    The final return is the mean of ``test_episodes`` noise-free episodes on environment
    seeds the run never trained on (10_000 + seed onwards), so exploration noise does
    not blur the comparison. ``agent_type``: your own agent class (``make_agent``'s).
    Returns the record fields a sweep keeps, with ``threads``: TensorFlow's intra-op
    thread count in this process, which on some CPUs changes the digits
    (``ddpg_tf.experiments.threads``).
    """
    from ddpg_tf.experiments.threads import intra_op_threads

    outcome = train_and_test(env_id, seed, hyperparameters=hyperparameters, env_kwargs=env_kwargs,
                             episodes=episodes, test_episodes=test_episodes, update_every=update_every,
                             batch_size=batch_size, agent_type=agent_type)  # fmt: skip
    return {**{key: outcome[key] for key in ("final_return", "train_rewards", "train_seconds")},
            "threads": intra_op_threads()}  # fmt: skip


def sweep(
    values: Mapping[str, Sequence[Any]],
    seeds: Iterable[int] = (0, 1, 2),
    *,
    verbose: bool = True,
    workers: int | None = None,
    **run_settings: Any,
) -> list[Record]:
    """Run a one-at-a-time sweep locally, each distinct setting once; ``run_settings`` go to ``evaluate_config``.

    Returns one record per trial of ``sweep_trials`` (a default value shared by several
    hyperparameters is trained once and its result recorded under each). ``workers``: run
    the distinct settings side by side in that many worker processes, one core and one
    TensorFlow thread each (``ddpg_tf.experiments.runner``); ``None``: one after the other in this process.
    """
    trials = sweep_trials(values, seeds)
    distinct = list({setting_key(trial): trial for trial in reversed(trials)}.values())[::-1]  # first of each
    jobs = [{"hyperparameters": {trial["parameter"]: trial["value"]}, "seed": trial["seed"], **run_settings}
            for trial in distinct]  # fmt: skip

    def report(i: int, outcome: Record) -> None:
        if verbose:
            name, value, seed = distinct[i]["parameter"], distinct[i]["value"], distinct[i]["seed"]
            print(f"{name}={value!r}, seed {seed}: final return {outcome['final_return']:.1f} "
                  f"({outcome['train_seconds']:.0f} s)", flush=True)  # fmt: skip

    if workers is None:
        outcomes = []
        for i, job in enumerate(jobs):
            outcomes.append(evaluate_config(**job))
            report(i, outcomes[-1])
    else:
        from ddpg_tf.experiments.runner import run_jobs

        outcomes = run_jobs(evaluate_config, jobs, workers=workers, on_result=report)
    done = {setting_key(trial): outcome for trial, outcome in zip(distinct, outcomes, strict=True)}
    return [{**trial, **done[setting_key(trial)]} for trial in trials]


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
