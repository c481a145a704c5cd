"""Independent runs side by side against the same runs in turn: what ``ddpg_tf.experiments.runner`` gains.

The same jobs (full rl-baselines3-zoo TD3 runs on Pendulum, ``zoo-td3-Pendulum``: 20 000
steps, 10 000 of them with gradient steps) are run three ways, and each way's wall time,
start-up of its processes included, is measured in this one process:

* in turn, here, on TensorFlow's default thread count (one thread per core): how one
  would run them without the runner;
* in turn, in one worker process on one core and one thread (``workers=1``);
* side by side, one worker per core, each on one core and one thread.

The two worker ways must give the same numbers for every seed (same thread count); the
first may differ in its last digits on CPUs where the thread count changes them
(``ddpg_tf.experiments.threads``). Run it alone on the machine: it measures the machine's cores.

    python benchmarks/parallel_runs.py             # seeds 0 and 1, about 5 minutes on 2 cores
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from ddpg_tf.experiments.presets import run_preset  # noqa: E402
from ddpg_tf.experiments.runner import run_jobs  # noqa: E402
from ddpg_tf.experiments.threads import intra_op_threads  # noqa: E402


def numbers(outcome: dict) -> tuple:
    return tuple(outcome["train_rewards"]), tuple(outcome["test_rewards"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--preset", default="zoo-td3-Pendulum")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    parser.add_argument("--json", type=Path, default=Path(__file__).resolve().parent / "results" / "parallel_runs.json")
    args = parser.parse_args()
    from machine import cpu_model

    jobs = [{"name": args.preset, "seed": seed, "test_episodes": 10} for seed in args.seeds]
    cores = len(os.sched_getaffinity(0))
    timings, outcomes = {}, {}

    start = time.perf_counter()
    outcomes["here"] = [run_preset(**job) for job in jobs]
    timings["in turn, this process, default threads"] = time.perf_counter() - start
    here_threads = intra_op_threads()

    start = time.perf_counter()
    outcomes["one worker"] = run_jobs(run_preset, jobs, workers=1)
    timings["in turn, one worker, 1 thread"] = time.perf_counter() - start

    start = time.perf_counter()
    outcomes["side by side"] = run_jobs(run_preset, jobs, workers=cores)
    timings[f"side by side, {cores} workers, 1 thread each"] = time.perf_counter() - start

    same = [numbers(a) == numbers(b) for a, b in zip(outcomes["one worker"], outcomes["side by side"], strict=True)]
    same_as_here = [numbers(a) == numbers(b) for a, b in zip(outcomes["here"], outcomes["side by side"], strict=True)]
    steps = sum(outcome["curve_steps"][-1] for outcome in outcomes["here"])
    reference = timings["in turn, this process, default threads"]
    result = {
        "machine": {"cpu": cpu_model(), "cores": cores, "threads_here": here_threads},
        "jobs": jobs, "env_steps_per_way": steps,
        "seconds": timings,
        "env_steps_per_second": {way: steps / seconds for way, seconds in timings.items()},
        "speed_up_over_in_turn_here": {way: reference / seconds for way, seconds in timings.items()},
        "workers_agree_per_seed": same, "agree_with_this_process_per_seed": same_as_here,
        "test_means": {way: [sum(o["test_rewards"]) / len(o["test_rewards"]) for o in found]
                       for way, found in outcomes.items()},
    }  # fmt: skip
    args.json.write_text(json.dumps(result, indent=1) + "\n")
    for way, seconds in timings.items():
        print(f"{way:45s} {seconds:7.1f} s  {steps / seconds:6.1f} env steps/s  x{reference / seconds:.2f}")
    print(f"same numbers whichever worker ran a seed: {same}; same as in this process ({here_threads} threads): "
          f"{same_as_here}")


if __name__ == "__main__":
    main()
