"""Does a seeded run's numbers depend on TensorFlow's intra-op thread count, and what would stop it cost?

On some CPUs (an AMD EPYC with AVX2) the same seeded run gives other last digits
with one intra-op thread than with two; on the Intel machines the suite was written on they
agree. Every setting below runs, each in a fresh Python process (these settings are fixed
when TensorFlow starts), the sweep's tiny trial (``evaluate_config({"tau": 0.005}, 0)``, 2
Pendulum episodes, ``update_every=50``, one test episode) with TensorFlow's default thread
count and with one intra-op thread. Each row says whether one thread gives the digits of
the default count, and whether the setting keeps the default run's digits (the baseline's).

The settings that could be chosen are also timed: a gradient step at batch 64 with 50 and
with 1 step per compiled call (``benchmarks/speed.py``'s ``GradientSteps``, best of three
timings), in ``--rounds`` rounds that each run the baseline and then every timed setting,
so each ratio is to the baseline of its own round (the median of the rounds is kept): a
shared machine's drift cancels out.

    python benchmarks/thread_settings.py --json benchmarks/results/thread_settings.json
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

CHILD = """
import json, os, sys
os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "2")
sys.path.insert(0, {root!r}); sys.path.insert(0, {here!r})
import tensorflow as tf
threads = {threads!r}
if threads is not None:
    tf.config.threading.set_intra_op_parallelism_threads(threads)
    tf.config.threading.set_inter_op_parallelism_threads(threads)
if {determinism!r}:
    tf.config.experimental.enable_op_determinism()
import ddpg_tf
from ddpg_tf.experiments.sweep import evaluate_config
from ddpg_tf.experiments.threads import intra_op_threads
row = {{"package": ddpg_tf.__file__, "intra_op_threads": intra_op_threads()}}
if {run!r}:
    out = evaluate_config({{"tau": 0.005, "jit_compile": {jit!r}}}, 0, episodes=2, test_episodes=1, update_every=50)
    row.update(final_return=out["final_return"], train_rewards=out["train_rewards"])
if {timed!r}:
    from speed import GradientSteps
    timer = GradientSteps({jit!r})
    row["fifty_per_call_ms"] = min(timer.step_ms(50, 1500) for _ in range(3))
    row["one_per_call_ms"] = min(timer.step_ms(1, 500) for _ in range(3))
print(json.dumps(row))
"""

ONEDNN_DOT = "--xla_cpu_use_onednn=true --xla_cpu_experimental_onednn_fusion_type=LIBRARY_FUSION_TYPE_DOT"
XNNPACK_DOT = "--xla_cpu_use_xnnpack=true --xla_cpu_experimental_xnn_fusion_type=LIBRARY_FUSION_TYPE_DOT"
YNNPACK_DOT = "--xla_cpu_experimental_ynn_fusion_type=LIBRARY_FUSION_TYPE_DOT"

# name: (environment additions, enable_op_determinism, jit_compile, timed)
SETTINGS: dict[str, tuple[dict[str, str], bool, bool, bool]] = {
    "baseline (XLA, TensorFlow's defaults)": ({}, False, True, True),
    "tf.config.experimental.enable_op_determinism()": ({}, True, True, False),
    "--xla_cpu_multi_thread_eigen=false": ({"XLA_FLAGS": "--xla_cpu_multi_thread_eigen=false"}, False, True, False),
    "--xla_cpu_use_thunk_runtime=false": ({"XLA_FLAGS": "--xla_cpu_use_thunk_runtime=false"}, False, True, False),
    "--xla_cpu_strict_dot_conv_math=true": ({"XLA_FLAGS": "--xla_cpu_strict_dot_conv_math=true"}, False, True, False),
    f"XLA's dots through XNNPACK ({XNNPACK_DOT})": ({"XLA_FLAGS": XNNPACK_DOT}, False, True, False),
    f"XLA's dots through YNNPACK ({YNNPACK_DOT})": ({"XLA_FLAGS": YNNPACK_DOT}, False, True, False),
    f"XLA's dots through oneDNN ({ONEDNN_DOT})": ({"XLA_FLAGS": ONEDNN_DOT}, False, True, True),
    "jit_compile=False (TensorFlow's graph executor)": ({}, False, False, False),
    "jit_compile=False, enable_op_determinism()": ({}, True, False, False),
}
BASELINE = next(iter(SETTINGS))
ONE_THREAD = "one intra-op and one inter-op thread (the baseline pinned)"


def child(extra_env: dict[str, str], determinism: bool, jit: bool, threads: int | None, run: bool,
          timed: bool) -> dict:  # fmt: skip
    code = CHILD.format(root=str(HERE.parent), here=str(HERE), threads=threads, determinism=determinism, jit=jit,
                        run=run, timed=timed)  # fmt: skip
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(HERE.parent), os.environ.get("PYTHONPATH", "")]),
           **extra_env}  # fmt: skip
    env.pop("TF_NUM_INTRAOP_THREADS", None)
    result = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=900)
    if result.returncode != 0:
        return {"error": result.stderr[-1500:]}
    return json.loads(result.stdout.strip().splitlines()[-1])


def digits(names: list[str]) -> list[dict]:
    """Each setting's tiny run with the default thread count and with one intra-op thread."""
    rows, baseline = [], None
    for name in names:
        extra_env, determinism, jit, _ = SETTINGS[name]
        default = child(extra_env, determinism, jit, None, run=True, timed=False)
        one = child(extra_env, determinism, jit, 1, run=True, timed=False)
        if "error" in default or "error" in one:
            rows.append({"setting": name, "error": default.get("error") or one.get("error")})
            print(f"{name}: failed\n{rows[-1]['error']}", flush=True)
            continue
        numbers = lambda row: (row["final_return"], row["train_rewards"])  # noqa: E731
        baseline = baseline or (numbers(default) if name == BASELINE else None)
        row = {"setting": name, "default_threads": default["intra_op_threads"],
               "final_return_default_threads": default["final_return"],
               "final_return_one_thread": one["final_return"],
               "train_rewards_default_threads": default["train_rewards"],
               "train_rewards_one_thread": one["train_rewards"],
               "one_thread_same_digits": numbers(one) == numbers(default),
               "keeps_the_default_runs_digits": None if baseline is None else numbers(default) == baseline}  # fmt: skip
        rows.append(row)
        print(f"{name:70s} {default['final_return']:.10f} {one['final_return']:.10f}  1 thread same: "
              f"{row['one_thread_same_digits']!s:5s} default digits kept: {row['keeps_the_default_runs_digits']}",
              flush=True)  # fmt: skip
    return rows


def timings(names: list[str], rounds: int) -> list[dict]:
    """Gradient-step times of the timed settings and the pinned baseline, as ratios to each round's baseline."""
    timed = [name for name in names if SETTINGS[name][3] and name != BASELINE] + [ONE_THREAD]
    per_round: dict[str, list[dict]] = {name: [] for name in [BASELINE, *timed]}
    for turn in range(rounds):
        for name in [BASELINE, *timed]:
            extra_env, determinism, jit, _ = SETTINGS[BASELINE if name == ONE_THREAD else name]
            row = child(extra_env, determinism, jit, 1 if name == ONE_THREAD else None, run=False, timed=True)
            if "error" in row:
                raise RuntimeError(f"{name}: {row['error']}")
            per_round[name].append(row)
            print(f"round {turn + 1}: {name:70s} {row['fifty_per_call_ms']:7.3f} ms (50 per call) "
                  f"{row['one_per_call_ms']:7.3f} ms (1 per call)", flush=True)  # fmt: skip
    results = []
    for name, rows in per_round.items():
        base = per_round[BASELINE]
        results.append({
            "setting": name, "intra_op_threads": rows[0]["intra_op_threads"],
            "fifty_per_call_ms": [row["fifty_per_call_ms"] for row in rows],
            "one_per_call_ms": [row["one_per_call_ms"] for row in rows],
            "fifty_per_call_time_ratio": statistics.median(
                row["fifty_per_call_ms"] / b["fifty_per_call_ms"] for row, b in zip(rows, base)),
            "one_per_call_time_ratio": statistics.median(
                row["one_per_call_ms"] / b["one_per_call_ms"] for row, b in zip(rows, base)),
        })  # fmt: skip
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--json", type=Path, help="also write the results to this file")
    parser.add_argument("--only", nargs="+", help="only these settings (names as listed in SETTINGS; the baseline "
                        "always runs)")  # fmt: skip
    parser.add_argument("--rounds", type=int, default=3, help="timing rounds (0: digits only)")
    args = parser.parse_args()
    names = [BASELINE, *[name for name in (args.only or list(SETTINGS)) if name != BASELINE]]
    unknown = set(names) - set(SETTINGS)
    if unknown:
        parser.error(f"unknown settings {sorted(unknown)}; known: {list(SETTINGS)}")
    rows = digits(names)
    timed = timings(names, args.rounds) if args.rounds else []
    for row in timed:
        print(f"{row['setting']:70s} time x{row['fifty_per_call_time_ratio']:.3f} (50 per call), "
              f"x{row['one_per_call_time_ratio']:.3f} (1 per call) of the baseline's", flush=True)  # fmt: skip
    if args.json:
        import tensorflow as tf
        from machine import cpu_model

        args.json.parent.mkdir(parents=True, exist_ok=True)
        machine = {"cpu": cpu_model(), "cores": len(os.sched_getaffinity(0)), "tensorflow": tf.__version__}
        args.json.write_text(json.dumps({"machine": machine, "digits": rows, "timings": timed}, indent=2) + "\n")


if __name__ == "__main__":
    main()
