"""The sweep on Ray Tune (the optional extra): same trials, same results as the local loop."""

import pytest

from ddpg_tf.sweep import sweep

ray = pytest.importorskip("ray", reason="Ray is the optional extra: pip install -r requirements-ray.txt")

TINY = {"episodes": 2, "test_episodes": 1, "update_every": 50}


def test_ray_tune_sweep_gives_the_local_sweeps_records(tmp_path):
    from ddpg_tf.tune import tune_sweep

    values = {"tau": [0.005, 0.05]}
    on_ray = tune_sweep(values, [0], cpus_per_trial=1, storage_path=tmp_path, **TINY)
    local = sweep(values, [0], verbose=False, **TINY)
    assert [(r["parameter"], r["value"], r["seed"]) for r in on_ray] == [("tau", 0.005, 0), ("tau", 0.05, 0)]
    for remote, here in zip(on_ray, local):
        assert remote["final_return"] == pytest.approx(here["final_return"], rel=1e-4)
        assert remote["train_rewards"] == pytest.approx(here["train_rewards"], rel=1e-4)
    assert any((tmp_path / "ddpg_sweep").iterdir())  # Tune's own records of the trials
    assert not ray.is_initialized()  # started here, so shut down here
