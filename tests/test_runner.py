"""Independent runs side by side (``ddpg_tf.experiments.runner``): a seed's numbers whichever worker ran it."""

import os
from pathlib import Path

import pytest

from ddpg_tf.analysis.evaluation import train_and_test
from ddpg_tf.experiments.runner import run_jobs
from ddpg_tf.experiments.threads import intra_op_threads

TINY = {"env_id": "Pendulum-v1", "episodes": 2, "test_episodes": 1, "update_every": 50, "batch_size": 16,
        "hyperparameters": {"hidden_units": (8, 8), "jit_compile": False}}  # fmt: skip


def test_a_seed_gives_the_same_numbers_whichever_worker_ran_it():
    jobs = [{**TINY, "seed": seed} for seed in (0, 1)]
    finished = []
    side_by_side = run_jobs(train_and_test, jobs, workers=2, with_worker=True,
                            on_result=lambda i, result: finished.append(i))  # fmt: skip
    one_by_one = run_jobs(train_and_test, jobs[::-1], workers=1, with_worker=True)[::-1]  # the other order
    assert sorted(finished) == [0, 1]
    for pool, serial in zip(side_by_side, one_by_one, strict=True):
        assert pool["result"]["train_rewards"] == serial["result"]["train_rewards"]
        assert pool["result"]["test_rewards"] == serial["result"]["test_rewards"]
        assert pool["threads"] == serial["threads"] == 1  # every worker on one TensorFlow thread
    assert side_by_side[0]["result"]["train_rewards"] != side_by_side[1]["result"]["train_rewards"]
    if hasattr(os, "sched_getaffinity") and len(os.sched_getaffinity(0)) >= 2:
        assert all(len(outcome["cores"]) == 1 for outcome in side_by_side)  # each worker pinned to one core
        assert len({outcome["pid"] for outcome in one_by_one}) == 1  # workers=1: one process, in turn


def test_a_failing_job_raises_its_error():
    with pytest.raises(ValueError, match="give a budget"):
        run_jobs(train_and_test, [{"env_id": "Pendulum-v1", "seed": 0}], workers=1)


def test_bad_settings_are_refused():
    with pytest.raises(ValueError, match='backend must be "process" or "ray"'):
        run_jobs(train_and_test, [], backend="dask")
    with pytest.raises(ValueError, match="threads must be a whole number >= 1"):
        run_jobs(train_and_test, [], threads=0)


def test_ray_backend_runs_each_call_on_the_thread_count_given():
    pytest.importorskip("ray", reason="Ray is the optional extra: pip install -r requirements-ray.txt")
    outcomes = run_jobs(intra_op_threads, [{}, {}], backend="ray", threads=1, with_worker=True)
    assert [outcome["result"] for outcome in outcomes] == [1, 1]


SCRIPT = """
import signal, sys
signal.signal(signal.SIGINT, signal.default_int_handler)  # as in a terminal, even when started in the background
from ddpg_tf.analysis.evaluation import train_and_test
from ddpg_tf.experiments.runner import run_jobs
if __name__ == "__main__":
    jobs = [{"env_id": "Pendulum-v1", "seed": seed, "episodes": 500, "test_episodes": 1, "update_every": 50,
             "hyperparameters": {"hidden_units": (8, 8), "jit_compile": False},
             "checkpoint_dir": sys.argv[1] + f"/seed{seed}", "checkpoint_every": 1} for seed in range(3)]
    try:
        run_jobs(train_and_test, jobs, workers=1)
    except KeyboardInterrupt:
        print("stopped")
"""


def _interrupt_once(tmp_path: Path, script: str, started: Path) -> str:
    """Run ``script`` in a process of its own, send it Ctrl-C once ``started`` exists, return what it printed."""
    import signal
    import subprocess
    import sys
    import time

    (tmp_path / "run.py").write_text(script)
    root = Path(__file__).resolve().parent.parent
    command = [sys.executable, str(tmp_path / "run.py"), str(tmp_path)]
    process = subprocess.Popen(command, cwd=root, stdout=subprocess.PIPE, text=True,
                               env={**os.environ, "PYTHONPATH": str(root)})  # fmt: skip
    deadline = time.monotonic() + 120
    while not started.exists() and time.monotonic() < deadline:
        time.sleep(0.2)
    assert started.exists(), f"{started} never appeared"
    process.send_signal(signal.SIGINT)
    output, _ = process.communicate(timeout=300)  # a loaded 2-core machine: checkpointing and pool shutdown take time
    return output


def test_ctrl_c_stops_every_job_and_the_running_one_checkpoints(tmp_path):
    import json

    progress = tmp_path / "seed0" / "latest" / "progress.json"
    output = _interrupt_once(tmp_path, SCRIPT, started=progress)  # the first job has checkpointed
    assert "stopped" in output
    assert not (tmp_path / "seed1").exists() and not (tmp_path / "seed2").exists()  # the queued jobs never started
    assert 1 <= len(json.loads(progress.read_text())["rewards"]) < 500


WRAPPING_SCRIPT = """
import signal, sys, time
from pathlib import Path
signal.signal(signal.SIGINT, signal.default_int_handler)
from ddpg_tf.experiments.runner import run_jobs


def wrapping_job(marker, seconds):
    Path(marker).touch()
    try:
        time.sleep(seconds)
    except KeyboardInterrupt as interrupt:  # as library code may do: the interrupt becomes another error
        raise RuntimeError("wrapped") from interrupt


if __name__ == "__main__":
    jobs = [{"marker": sys.argv[1] + f"/job{i}", "seconds": 60} for i in range(3)]
    try:
        run_jobs(wrapping_job, jobs, workers=1)
    except KeyboardInterrupt:
        print("stopped")
"""


def test_ctrl_c_stops_the_worker_even_when_the_job_turns_it_into_another_error(tmp_path):
    output = _interrupt_once(tmp_path, WRAPPING_SCRIPT, started=tmp_path / "job0")
    assert "stopped" in output
    assert not (tmp_path / "job1").exists()  # the worker stopped rather than take the next job
