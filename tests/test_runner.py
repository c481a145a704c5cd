"""Independent runs side by side (``ddpg_tf.experiments.runner``): a seed's numbers whichever worker ran it."""

import os
from pathlib import Path

import pytest

from ddpg_tf.analysis.evaluation import train_and_test
from ddpg_tf.experiments.runner import run_jobs

TINY = {"env_id": "Pendulum-v1", "episodes": 2, "test_episodes": 1, "update_every": 50, "batch_size": 16,
        "hyperparameters": {"hidden_units": (8, 8), "jit_compile": False}}  # fmt: skip


def test_a_seed_gives_the_same_numbers_whichever_worker_ran_it():
    """Two workers side by side give each seed the numbers this process gives it, run after whatever ran here
    before, in the other order. (This process runs on one TensorFlow thread too, conftest.py; it stands in
    for the serial pool this test started before, a third fresh interpreter that added only its start.)"""
    jobs = [{**TINY, "seed": seed} for seed in (0, 1)]
    finished = []
    side_by_side = run_jobs(train_and_test, jobs, workers=2, with_worker=True,
                            on_result=lambda i, result: finished.append(i))  # fmt: skip
    here = [train_and_test(**job) for job in jobs[::-1]][::-1]  # the other order
    assert sorted(finished) == [0, 1]
    for pool, serial in zip(side_by_side, here, strict=True):
        assert pool["result"]["train_rewards"] == serial["train_rewards"]
        assert pool["result"]["test_rewards"] == serial["test_rewards"]
        assert pool["threads"] == 1  # every worker on one TensorFlow thread
    assert side_by_side[0]["result"]["train_rewards"] != side_by_side[1]["result"]["train_rewards"]
    assert os.getpid() not in {outcome["pid"] for outcome in side_by_side}
    if hasattr(os, "sched_getaffinity") and len(os.sched_getaffinity(0)) >= 2:
        assert all(len(outcome["cores"]) == 1 for outcome in side_by_side)  # each worker pinned to one core


def test_one_worker_takes_the_jobs_in_turn_and_a_failing_job_raises_its_error():
    """``workers=1``: one worker process, not this one, runs the jobs in turn; a job's error reaches the caller.
    (``os.getpid`` as the job: its result names the process that ran it, and a keyword it does not take fails.)"""
    finished = {}
    with pytest.raises(TypeError, match="takes no keyword arguments"):
        run_jobs(os.getpid, [{}, {}, {"bad": 1}], workers=1, on_result=lambda i, pid: finished.update({i: pid}))
    assert sorted(finished) == [0, 1]  # the first two finished before the third failed
    assert len(set(finished.values())) == 1 and os.getpid() not in finished.values()


def test_bad_settings_are_refused():
    with pytest.raises(ValueError, match='backend must be "process" or "ray"'):
        run_jobs(train_and_test, [], backend="dask")
    with pytest.raises(ValueError, match="threads must be a whole number >= 1"):
        run_jobs(train_and_test, [], threads=0)


SCRIPT = """
import signal, sys, time
from pathlib import Path
signal.signal(signal.SIGINT, signal.default_int_handler)  # as in a terminal, even when started in the background
from ddpg_tf.analysis.evaluation import train_and_test
from ddpg_tf.experiments.runner import run_jobs


def wrapping_job(marker, seconds):
    Path(marker).touch()
    try:
        time.sleep(seconds)
    except KeyboardInterrupt as interrupt:  # as library code may do: the interrupt becomes another error
        raise RuntimeError("wrapped") from interrupt


if __name__ == "__main__":
    out = sys.argv[1]
    jobs = [{"env_id": "Pendulum-v1", "seed": seed, "episodes": 500, "test_episodes": 1, "update_every": 50,
             "hyperparameters": {"hidden_units": (8, 8), "jit_compile": False},
             "checkpoint_dir": out + f"/seed{seed}", "checkpoint_every": 1} for seed in range(3)]
    try:
        run_jobs(train_and_test, jobs, workers=1)
    except KeyboardInterrupt:
        print("the trainings stopped", flush=True)
    try:
        run_jobs(wrapping_job, [{"marker": out + f"/job{i}", "seconds": 60} for i in range(3)], workers=1)
    except KeyboardInterrupt:
        print("the wrapping jobs stopped", flush=True)
"""


def _interrupt(tmp_path: Path, script: str, started: list[Path]) -> str:
    """Run ``script`` in a process of its own, send it Ctrl-C once each of ``started`` exists, in turn; return
    what it printed."""
    import signal
    import subprocess
    import sys
    import time

    (tmp_path / "run.py").write_text(script)
    root = Path(__file__).resolve().parent.parent
    command = [sys.executable, str(tmp_path / "run.py"), str(tmp_path)]
    process = subprocess.Popen(command, cwd=root, stdout=subprocess.PIPE, text=True,
                               env={**os.environ, "PYTHONPATH": str(root)})  # fmt: skip
    for path in started:
        deadline = time.monotonic() + 120
        while not path.exists() and time.monotonic() < deadline:
            time.sleep(0.2)
        assert path.exists(), f"{path} never appeared"
        process.send_signal(signal.SIGINT)
    output, _ = process.communicate(timeout=300)  # a loaded 2-core machine: checkpointing and pool shutdown take time
    return output


def test_ctrl_c_stops_every_job_and_the_running_one_checkpoints_even_a_job_that_turns_it_into_another_error(tmp_path):
    """Two pools in turn in one process, which pays TensorFlow's import once (they were two tests, a process
    each): Ctrl-C while the first pool's job trains (it checkpoints, and the queued jobs never start), then
    while the second's job turns the interrupt into another error, as library code may (the worker stops
    rather than take the next job)."""
    import json

    progress = tmp_path / "seed0" / "latest" / "progress.json"  # the first job has checkpointed
    output = _interrupt(tmp_path, SCRIPT, [progress, tmp_path / "job0"])
    assert "the trainings stopped" in output and "the wrapping jobs stopped" in output, output
    assert not (tmp_path / "seed1").exists() and not (tmp_path / "seed2").exists()  # the queued jobs never started
    assert 1 <= len(json.loads(progress.read_text())["rewards"]) < 500
    assert not (tmp_path / "job1").exists()  # the worker stopped rather than take the next job
