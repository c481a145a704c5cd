"""TensorFlow's intra-op thread count: reported truly, set before TensorFlow runs, alike on both sides of a comparison.

On some CPUs (an AMD EPYC with AVX2) a seeded run's digits depend on the count, so
two runs compared digit for digit must run on the same count; on others they agree anyway,
so these tests check the count itself, which tells on every machine with two or more cores.
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import tensorflow as tf

from ddpg_tf.experiments.sweep import evaluate_config
from ddpg_tf.experiments.threads import intra_op_threads, schedulable_cpus, use_intra_op_threads

ROOT = Path(__file__).resolve().parent.parent
TINY = {"episodes": 1, "test_episodes": 1, "update_every": 50}  # it updates from step 100 on

CHILD = """
import json, os, sys
import tensorflow as tf
from ddpg_tf.experiments.threads import intra_op_threads, use_intra_op_threads
if {threads!r} is not None:
    use_intra_op_threads({threads!r})
row = {{"reported": intra_op_threads()}}
if {run!r}:
    from ddpg_tf.experiments.sweep import evaluate_config
    row.update(evaluate_config({{"tau": 0.005}}, 0, **{tiny!r}))
tf.function(lambda a: tf.matmul(a, a), jit_compile=True)(tf.ones((64, 64))).numpy()
row["xla_threads"] = sum(
    open(f"/proc/self/task/{{task}}/comm").read().strip() == "tf_XLAEigen" for task in os.listdir("/proc/self/task"))
print(json.dumps(row))
"""


def child(threads=None, run=False, env=None):
    """A fresh Python process: its thread count (reported, and XLA's pool counted), and the tiny trial if ``run``."""
    code = CHILD.format(threads=threads, run=run, tiny=TINY)
    environment = {**os.environ, **(env or {})}
    if env is None:
        environment.pop("TF_NUM_INTRAOP_THREADS", None)
    result = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=environment, capture_output=True, text=True,
                            timeout=300)  # fmt: skip
    assert result.returncode == 0, result.stderr[-3000:]
    return json.loads(result.stdout.strip().splitlines()[-1])


linux_only = pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="counts threads through /proc")


@linux_only
@pytest.mark.parametrize("threads", [3, None])
def test_the_reported_count_is_the_number_of_threads_xla_runs_on(threads):
    """Set by ``use_intra_op_threads``, and TensorFlow's default (the count set by ``TF_NUM_INTRAOP_THREADS``
    is the worker test's below, in the same child as its run)."""
    row = child(threads)
    expected = threads or schedulable_cpus()
    assert row["reported"] == row["xla_threads"] == expected


def test_the_count_cannot_change_once_tensorflow_runs():
    tf.constant(1.0) + 1.0  # noqa: B018 - TensorFlow runs in this process now
    here = intra_op_threads()
    assert use_intra_op_threads(here) == here  # the same count: nothing to do
    with pytest.raises(RuntimeError, match=f"already runs on {here} intra-op threads.*not {here + 1}"):
        use_intra_op_threads(here + 1)
    with pytest.raises(ValueError, match="whole number >= 1"):
        use_intra_op_threads(0)


@linux_only
def test_a_worker_on_this_processs_count_gives_this_processs_digits():
    """What a process pool or a Ray trial must do: the count of the run it is compared with, before TensorFlow runs.
    The child gets it as the pool's workers do, ``TF_NUM_INTRAOP_THREADS`` in its environment, and reports it
    truly (XLA's pool counted, as above). (One child where there were two: the environment's count alone was
    a child of the test above.)"""
    here = evaluate_config({"tau": 0.005}, 0, **TINY)
    there = child(env={"TF_NUM_INTRAOP_THREADS": str(intra_op_threads())}, run=True)
    assert there["threads"] == there["reported"] == there["xla_threads"] == here["threads"] == intra_op_threads()
    assert (there["final_return"], there["train_rewards"]) == (here["final_return"], here["train_rewards"])
