"""The sweep on Ray Tune (the optional extra): same trials, same results as the local loop.

A Ray trial runs on TensorFlow's intra-op thread count of the process that started the sweep,
the count the local loop runs with: on some CPUs (an AMD EPYC with AVX2) another
count gives other digits, so the trial's own count is checked too, which tells on any machine.
"""

import pytest

from ddpg_tf.experiments.sweep import sweep
from ddpg_tf.experiments.threads import intra_op_threads

ray = pytest.importorskip("ray", reason="Ray is the optional extra: pip install -r requirements-ray.txt")

TINY = {"episodes": 1, "test_episodes": 1, "update_every": 50}  # it updates from step 100 on


def test_ray_tune_sweep_gives_the_local_sweeps_records(tmp_path):
    from ddpg_tf.experiments.tune import tune_sweep

    values = {"tau": [0.005, 0.05]}
    on_ray = tune_sweep(values, [0], cpus_per_trial=1, storage_path=tmp_path, **TINY)
    local = sweep(values, [0], verbose=False, **TINY)
    assert [(r["parameter"], r["value"], r["seed"]) for r in on_ray] == [("tau", 0.005, 0), ("tau", 0.05, 0)]
    for remote, here in zip(on_ray, local):
        assert remote["threads"] == here["threads"] == intra_op_threads()  # each trial ran on the local count
        assert (remote["final_return"], remote["train_rewards"]) == (here["final_return"], here["train_rewards"])
    assert any((tmp_path / "ddpg_sweep").iterdir())  # Tune's own records of the trials
    assert not ray.is_initialized()  # started here, so shut down here
