"""Ray, the optional extra: the runner's Ray backend and the sweep on Ray Tune, in one Ray session.

A Ray trial runs on TensorFlow's intra-op thread count of the process that started the sweep,
the count the local loop runs with: on some CPUs (an AMD EPYC with AVX2) another
count gives other digits, so the trial's own count is checked too, which tells on any machine.

Starting Ray costs seconds before any work, so one test runs both on a session it starts itself,
as a learner who joins a running cluster would, and checks that neither shuts down a session it
did not start. The other half of that rule, a session started inside is shut down inside, is
checked without starting Ray (its start and shutdown replaced by recorders).
"""

import os
from types import SimpleNamespace

import pytest

from ddpg_tf.experiments.runner import run_jobs
from ddpg_tf.experiments.sweep import sweep
from ddpg_tf.experiments.threads import intra_op_threads

ray = pytest.importorskip("ray", reason="Ray is the optional extra: pip install -r requirements-ray.txt")

TINY = {"episodes": 1, "test_episodes": 1, "update_every": 50}  # it updates from step 100 on


def test_the_runners_calls_and_the_tune_sweep_run_on_ray_as_they_do_here(tmp_path):
    from ddpg_tf.experiments.tune import tune_sweep

    # one CPU: the jobs and trials run one at a time, and the second trial runs in the first one's worker
    ray.init(num_cpus=1, include_dashboard=False, logging_level="ERROR", log_to_driver=False)
    try:
        # the runner's Ray backend: the call in a worker of Ray's, not this process, on the thread count given
        # (one job: each worker pays TensorFlow's import, and a second job showed nothing the first does not)
        # (2, where this process and its environment say 1: the count given, not one inherited)
        outcomes = run_jobs(intra_op_threads, [{}], backend="ray", threads=2, with_worker=True)
        assert [outcome["result"] for outcome in outcomes] == [2]
        assert outcomes[0]["pid"] != os.getpid()
        assert ray.is_initialized(), "run_jobs shut down a Ray session it did not start"

        # the sweep on Tune: the local sweep's trials and results
        values = {"tau": [0.005, 0.05]}
        on_ray = tune_sweep(values, [0], cpus_per_trial=1, storage_path=tmp_path, **TINY)
        assert ray.is_initialized(), "tune_sweep shut down a Ray session it did not start"
    finally:
        ray.shutdown()
    local = sweep(values, [0], verbose=False, **TINY)
    assert [(r["parameter"], r["value"], r["seed"]) for r in on_ray] == [("tau", 0.005, 0), ("tau", 0.05, 0)]
    for remote, here in zip(on_ray, local, strict=True):
        assert remote["threads"] == here["threads"] == intra_op_threads()  # each trial ran on the local count
        assert (remote["final_return"], remote["train_rewards"]) == (here["final_return"], here["train_rewards"])
    assert any((tmp_path / "ddpg_sweep").iterdir())  # Tune's own records of the trials


class FakeTuner:
    """Stands in for ``ray.tune.Tuner``: each trial of the grid "runs" at once and returns zeros."""

    def __init__(self, trainable, *, param_space, **settings):
        self.trials = param_space["trial"]["grid_search"]

    def fit(self):
        metrics = {"final_return": 0.0, "train_seconds": 0.0, "train_rewards": [], "threads": 1}
        return [SimpleNamespace(error=None, config={"trial": trial}, metrics=metrics) for trial in self.trials]


def test_a_ray_session_started_inside_is_shut_down_inside(monkeypatch, tmp_path):
    from ray import tune

    from ddpg_tf.experiments.tune import tune_sweep

    calls = []
    monkeypatch.setattr(ray, "is_initialized", lambda: False)
    monkeypatch.setattr(ray, "init", lambda **kwargs: calls.append("init"))
    monkeypatch.setattr(ray, "shutdown", lambda: calls.append("shutdown"))
    monkeypatch.setattr(tune, "Tuner", FakeTuner)
    assert run_jobs(intra_op_threads, [], backend="ray") == []
    assert calls == ["init", "shutdown"]
    assert [record["value"] for record in tune_sweep({"tau": [0.05]}, [0], storage_path=tmp_path, **TINY)] == [0.05]
    assert calls == ["init", "shutdown"] * 2
