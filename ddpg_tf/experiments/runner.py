"""Independent runs side by side: one worker process per core, each on one core and one thread.

Two runs pinned to one core each do nearly twice the work of the same two runs one after
the other on one core. Whether they also beat one run at a time on all the cores depends on
the step: a tutorial-sized step of one small batch gains little from a second thread, a
compiled loop of larger batches gains about as much as a second worker would;
``benchmarks/parallel_runs.py`` measures it.

Each worker runs TensorFlow on ``threads`` intra-op threads (one by default), and a serial
run through this module (``workers=1``) runs in such a worker too: on CPUs
where the thread count changes a run's digits (``ddpg_tf.experiments.threads``) a seed then gives the
same numbers whichever worker ran it, in whichever order.

``run_jobs(function, jobs)`` calls ``function(**job)`` for every job and returns the results
in the jobs' order. ``function`` must be importable by name (a module-level function, such
as ``ddpg_tf.analysis.evaluation.train_and_test``), because the workers are fresh processes:
TensorFlow cannot be forked once it runs. ``backend="ray"`` sends the same calls to Ray
(``pip install -r requirements-ray.txt``), on this machine or a cluster (``address``).
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import threading
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any

from ddpg_tf.experiments.threads import schedulable_cpus

Job = Mapping[str, Any]
ResultCallback = Callable[[int, Any], None]

# Set in a worker process once Ctrl-C has reached it. A job may turn the KeyboardInterrupt
# into another error (raised inside library code that wraps it) and the worker would then
# take the next queued job; with this the worker stops instead.
_interrupted = threading.Event()


def _on_interrupt(signum: int, frame: Any) -> None:
    _interrupted.set()
    raise KeyboardInterrupt


def _start_worker(cores: Any, threads: int) -> None:
    """In a fresh worker, before TensorFlow loads: take one core of the queue, and the thread count."""
    signal.signal(signal.SIGINT, _on_interrupt)  # Ctrl-C reaches the job (train checkpoints on it)
    core = cores.get()
    if core is not None and hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {core})
    os.environ["TF_NUM_INTRAOP_THREADS"] = os.environ["TF_NUM_INTEROP_THREADS"] = str(threads)
    from ddpg_tf.experiments.threads import use_intra_op_threads

    use_intra_op_threads(threads)


def _call(function: Callable[..., Any], job: Job) -> dict[str, Any]:
    from ddpg_tf.experiments.threads import intra_op_threads

    if _interrupted.is_set():  # a queued job after Ctrl-C: it never starts
        os._exit(130)
    try:
        result = function(**job)
    except KeyboardInterrupt:  # the job has stopped (train has checkpointed): the worker stops too
        os._exit(130)
    finally:
        if _interrupted.is_set():  # Ctrl-C came, whatever the job then raised or returned: stop too
            os._exit(130)
    return {"result": result, "pid": os.getpid(), "threads": intra_op_threads(),
            "cores": sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None}  # fmt: skip


def run_jobs(
    function: Callable[..., Any],
    jobs: Sequence[Job],
    *,
    workers: int | None = None,
    threads: int = 1,
    pin: bool = True,
    backend: str = "process",
    address: str | None = None,
    on_result: ResultCallback | None = None,
    with_worker: bool = False,
) -> list[Any]:
    """``function(**job)`` for every job, ``workers`` at a time; the results in the jobs' order.

    :param workers: processes side by side (default: one per core this process may use).
    :param threads: TensorFlow intra-op threads in each worker; keep it the same to compare digits.
    :param pin: pin each worker to a core of its own (when there are as many cores as workers).
    :param backend: ``"process"`` (a local pool) or ``"ray"`` (one CPU per call, ``address`` as ``ray.init``'s).
    :param on_result: called as ``on_result(index, result)`` when each job finishes (to save it at once).
    :param with_worker: return ``{"result", "pid", "threads", "cores"}`` per job instead of the result.
    """
    if backend not in ("process", "ray"):
        raise ValueError(f'backend must be "process" or "ray", got {backend!r}')
    if not isinstance(threads, int) or threads < 1:
        raise ValueError(f"threads must be a whole number >= 1, got {threads!r}")
    jobs = [dict(job) for job in jobs]
    cores = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else list(range(schedulable_cpus()))
    workers = min(len(cores) if workers is None else int(workers), max(len(jobs), 1))
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    if backend == "ray":
        outcomes = _run_on_ray(function, jobs, threads, address, on_result)
    else:
        outcomes = [None] * len(jobs)
        context = multiprocessing.get_context("spawn")
        queue = context.Queue()
        for i in range(workers):
            queue.put(cores[i] if pin and workers <= len(cores) else None)
        before = set(multiprocessing.active_children())
        pool = ProcessPoolExecutor(workers, mp_context=context, initializer=_start_worker, initargs=(queue, threads))
        try:
            futures = {pool.submit(_call, function, job): i for i, job in enumerate(jobs)}
            for future in as_completed(futures):
                i = futures[future]
                outcomes[i] = future.result()
                if on_result is not None:
                    on_result(i, outcomes[i]["result"])
        except KeyboardInterrupt:
            # Ctrl-C stops every job, not only this process: queued ones never start, and the
            # running ones get it too (train checkpoints on it), then the pool is waited for.
            for worker in set(multiprocessing.active_children()) - before:
                os.kill(worker.pid, signal.SIGINT)
            pool.shutdown(wait=True, cancel_futures=True)  # the workers exit once their job has stopped
            raise
        pool.shutdown(wait=True)
    return outcomes if with_worker else [outcome["result"] for outcome in outcomes]


def _ray_call(function: Callable[..., Any], job: Job, threads: int) -> dict[str, Any]:
    from ddpg_tf.experiments.threads import use_intra_op_threads

    use_intra_op_threads(threads)
    return _call(function, job)


def _run_on_ray(function: Callable[..., Any], jobs: list[dict[str, Any]], threads: int, address: str | None,
                on_result: ResultCallback | None) -> list[dict[str, Any]]:  # fmt: skip
    try:
        import ray
    except ImportError as error:
        raise ImportError('backend="ray" needs Ray: pip install -r requirements-ray.txt') from error
    started_here = not ray.is_initialized()
    if started_here:
        ray.init(address=address, include_dashboard=False, logging_level="ERROR", log_to_driver=False)
    try:
        # A fresh worker per call, so that each sets its own thread count before TensorFlow loads.
        remote = ray.remote(num_cpus=1, max_calls=1)(_ray_call)
        pending = {remote.remote(function, job, threads): i for i, job in enumerate(jobs)}
        outcomes: list[Any] = [None] * len(jobs)
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            i = pending.pop(done[0])
            outcomes[i] = ray.get(done[0])
            if on_result is not None:
                on_result(i, outcomes[i]["result"])
        return outcomes
    finally:
        if started_here:
            ray.shutdown()
