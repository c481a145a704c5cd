"""TensorFlow's intra-op thread count, which on some CPUs changes a seeded run's last digits.

XLA's CPU matrix products (and TensorFlow's own, with ``jit_compile=False``) split their work
by the number of intra-op threads, and on some CPUs the sums then add up in another order:
on an AMD EPYC with AVX2 a seeded run on one thread and the same run on two part
from the first gradient steps on (the first training return in its sixth decimal place),
and after two Pendulum episodes their test returns differ by 9 (-1157.8 and -1148.5). On the
Intel machines the suite was written on the two agree. Of the switches tried (``benchmarks/thread_settings.py``,
results in ``benchmarks/results/thread_settings.json``: ``enable_op_determinism``, XLA's CPU
flags, ``jit_compile=False``), only sending XLA's dots to oneDNN makes the digits independent
of the count, and it changes every run's digits and made a gradient step about 1.7 times as
slow there; one thread for every run made it 1.9 times as slow. So runs that are to agree
digit for digit run under the same count instead: the local sweep and its Ray Tune trials, a
run and its resume, serial runs and a pool's workers.

``intra_op_threads()`` says which count this process uses; ``use_intra_op_threads(n)`` sets
it in a process about to run (a Ray trial, a pool worker) before TensorFlow starts.
"""

from __future__ import annotations

import os

ENVIRONMENT_VARIABLE = "TF_NUM_INTRAOP_THREADS"


def schedulable_cpus() -> int:
    """The CPUs this process may run on: TensorFlow's default thread count."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def intra_op_threads() -> int:
    """How many intra-op threads TensorFlow runs (or will run) in this process.

    ``tf.config.threading``'s setting, else ``TF_NUM_INTRAOP_THREADS``, else TensorFlow's
    default: one thread per CPU this process may run on.
    """
    import tensorflow as tf

    configured = tf.config.threading.get_intra_op_parallelism_threads()
    if configured > 0:
        return configured
    try:
        from_environment = int(os.environ.get(ENVIRONMENT_VARIABLE, "0"))
    except ValueError:
        from_environment = 0
    return from_environment if from_environment > 0 else schedulable_cpus()


def use_intra_op_threads(threads: int) -> int:
    """Run this process's TensorFlow on ``threads`` intra-op threads (and as many inter-op ones).

    Call it before TensorFlow runs anything. Once it has, the count cannot change: if it is
    already ``threads`` this is a no-op, otherwise a ``RuntimeError`` says which count runs.
    Returns the count.
    """
    import tensorflow as tf

    if not isinstance(threads, int) or isinstance(threads, bool) or threads < 1:
        raise ValueError(f"threads must be a whole number >= 1, not {threads!r}")
    try:
        _set(tf, threads)
    except RuntimeError as error:  # TensorFlow runs already: fine if on this very count
        if intra_op_threads() != threads:
            raise RuntimeError(
                f"TensorFlow already runs on {intra_op_threads()} intra-op threads in this process, not {threads}: "
                f"set the count before anything runs on TensorFlow, or start the process with "
                f"{ENVIRONMENT_VARIABLE}={threads}"
            ) from error
    return threads


def _set(tf, threads: int) -> None:  # noqa: ANN001 - the tensorflow module
    tf.config.threading.set_intra_op_parallelism_threads(threads)
    tf.config.threading.set_inter_op_parallelism_threads(threads)
