"""The sweep of ``ddpg_tf.experiments.sweep`` on Ray Tune, so the same trials can run on a cluster.

Ray is an optional extra (``pip install -r requirements-ray.txt``); nothing else in
``ddpg_tf`` imports it. Locally, ``tune_sweep`` starts Ray on this machine's cores and
runs ``cpus_per_trial``-core trials side by side; with ``address="auto"`` (on a cluster
node) or ``address="ray://head:10001"`` it joins a running cluster instead and Ray
spreads the trials over its machines, each with ``ddpg_tf`` installed. The trials and
the records are those of the local ``sweep``. Each trial runs TensorFlow on as many intra-op
threads as this process does (``threads``), since on some CPUs that count changes a run's
last digits (``ddpg_tf.experiments.threads``): so a seed gives the local sweep's result digit for digit
on this machine, and on machines with the same CPU model and library versions.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from ddpg_tf.experiments.sweep import Record, evaluate_config, setting_key, sweep_trials


def _run_trial(config: dict[str, Any]) -> None:
    """One Ray Tune trial: a sweep trial, reported to Tune as its final result."""
    from ray import tune

    from ddpg_tf.experiments.threads import use_intra_op_threads

    use_intra_op_threads(int(config["threads"]))  # before TensorFlow runs: the count the local sweep ran with
    trial = config["trial"]
    outcome = evaluate_config({trial["parameter"]: trial["value"]}, trial["seed"], **config["run_settings"])
    tune.report({"final_return": outcome["final_return"], "train_seconds": outcome["train_seconds"],
                 "train_rewards": outcome["train_rewards"], "threads": outcome["threads"]})  # fmt: skip


def tune_sweep(
    values: Mapping[str, Sequence[Any]],
    seeds: Iterable[int] = (0, 1, 2),
    *,
    address: str | None = None,
    cpus_per_trial: int = 1,
    threads: int | None = None,
    storage_path: str | os.PathLike | None = None,
    name: str = "ddpg_sweep",
    **run_settings: Any,
) -> list[Record]:
    """Run the one-at-a-time sweep on Ray Tune; returns the records ``sweep`` would, in its order.

    Each distinct setting runs once, as in ``sweep``. ``address`` joins a running cluster
    (``"auto"``, ``"ray://head:10001"``; ``None`` starts Ray here), ``cpus_per_trial`` is each
    trial's share of cores, ``storage_path`` where Tune keeps its files (default: a
    temporary folder), ``run_settings`` go to ``evaluate_config``.

    ``threads`` is the number of TensorFlow intra-op (and inter-op) threads each trial runs
    on; ``None`` takes this process's count (``ddpg_tf.experiments.threads.intra_op_threads()``, one
    per core unless set), the one the local ``sweep`` runs with here, because on some CPUs
    another count gives other digits. Pass ``threads=cpus_per_trial`` to keep each trial's
    threads to its share of cores, when matching the local sweep's digits matters less.
    Each record's ``threads`` says the count its trial ran with.
    """
    try:
        import ray
        from ray import tune
    except ImportError as error:
        raise ImportError("tune_sweep needs Ray: pip install -r requirements-ray.txt") from error

    from ddpg_tf.experiments.threads import intra_op_threads

    threads = intra_op_threads() if threads is None else int(threads)
    if threads < 1:
        raise ValueError(f"threads must be >= 1, not {threads}")
    trials = sweep_trials(values, seeds)
    distinct = list({setting_key(trial): trial for trial in reversed(trials)}.values())[::-1]  # first of each
    started_here = not ray.is_initialized()
    if started_here:
        ray.init(address=address, include_dashboard=False, logging_level="ERROR", log_to_driver=False)
    storage = os.path.abspath(storage_path) if storage_path is not None else tempfile.mkdtemp(prefix="ddpg_tune_")
    try:
        tuner = tune.Tuner(
            tune.with_resources(_run_trial, {"cpu": cpus_per_trial}),
            param_space={"trial": tune.grid_search(distinct), "threads": threads,
                         "run_settings": dict(run_settings)},  # fmt: skip
            # a trial's worker takes the next trial: TensorFlow loads once per worker, on the same thread count
            tune_config=tune.TuneConfig(metric="final_return", mode="max", reuse_actors=True),
            run_config=tune.RunConfig(name=name, storage_path=storage, verbose=0),
        )
        results = tuner.fit()
        errors = [result.error for result in results if result.error is not None]
        if errors:
            raise RuntimeError(f"{len(errors)} of {len(distinct)} Ray Tune trials failed; the first: {errors[0]}")
        by_setting = {setting_key(result.config["trial"]): result.metrics for result in results}
    finally:
        if started_here:
            ray.shutdown()
    records = []
    for trial in trials:
        metrics = by_setting[setting_key(trial)]
        records.append({**trial, "final_return": float(metrics["final_return"]),
                        "train_seconds": float(metrics["train_seconds"]),
                        "train_rewards": list(metrics["train_rewards"]),
                        "threads": int(metrics["threads"])})  # fmt: skip
    return records
