"""The gradient step under process-wide settings: threads, XLA's CPU flags, XLA or not.

These settings are fixed when TensorFlow starts, so each one runs in a fresh Python
process; the baseline runs first and last, so that drift of a shared machine shows.
Each process reports a gradient step's time at batch 64 with 1 and with 50 steps per
call (``benchmarks/speed.py``'s ``gradient_step_ms``, best of three timings of 1500 steps).

    python benchmarks/speed_settings.py --json benchmarks/results/speed_settings.json
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

MEASURE = """
import json, os, sys
os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "2")
sys.path.insert(0, {root!r}); sys.path.insert(0, {here!r})
import tensorflow as tf
threads = {threads!r}
if threads is not None:
    tf.config.threading.set_intra_op_parallelism_threads(threads)
    tf.config.threading.set_inter_op_parallelism_threads(threads)
from speed import gradient_step_ms
timing = {{n: gradient_step_ms(n, steps=1500, repeats=3, jit_compile={jit!r}) for n in (1, 50)}}
print(json.dumps({{"one_per_call_ms": timing[1], "fifty_per_call_ms": timing[50]}}))
"""

# name: (environment additions, intra/inter-op threads or None, jit_compile)
SETTINGS: dict[str, tuple[dict[str, str], int | None, bool]] = {
    "baseline (XLA, TensorFlow's thread defaults)": ({}, None, True),
    "XLA, 1 intra-op and 1 inter-op thread": ({}, 1, True),
    "XLA, 2 intra-op and 2 inter-op threads": ({}, 2, True),
    "XLA, --xla_cpu_multi_thread_eigen=false": ({"XLA_FLAGS": "--xla_cpu_multi_thread_eigen=false"}, None, True),
    "XLA, --xla_cpu_enable_fast_math=true": ({"XLA_FLAGS": "--xla_cpu_enable_fast_math=true"}, None, True),
    "XLA, glibc malloc keeps large blocks (no mmap, no trim)": (
        {"MALLOC_MMAP_THRESHOLD_": str(32 * 2**20), "MALLOC_TRIM_THRESHOLD_": str(2**30)}, None, True),
    "XLA, dots through YNNPACK (--xla_cpu_experimental_ynn_fusion_type=LIBRARY_FUSION_TYPE_DOT)": (
        {"XLA_FLAGS": "--xla_cpu_experimental_ynn_fusion_type=LIBRARY_FUSION_TYPE_DOT"}, None, True),
    "no XLA (TensorFlow graph, oneDNN)": ({}, None, False),
    "no XLA, oneDNN off": ({"TF_ENABLE_ONEDNN_OPTS": "0"}, None, False),
}


def measure(extra_env: dict[str, str], threads: int | None, jit: bool) -> dict[str, float]:
    code = MEASURE.format(root=str(HERE.parent), here=str(HERE), threads=threads, jit=jit)
    env = {**os.environ, **extra_env}
    result = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=600)
    if result.returncode != 0:
        raise RuntimeError(result.stderr[-2000:])
    return json.loads(result.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--json", type=Path, help="also write the results to this file")
    parser.add_argument("--only", nargs="+", help="only these settings (names as listed in SETTINGS)")
    args = parser.parse_args()
    names = args.only or list(SETTINGS)
    order = [*names, names[0]] if names[0].startswith("baseline") else names
    results = []
    print(f"{'setting':52s} {'1 per call':>11s} {'50 per call':>12s}  (ms per gradient step)", flush=True)
    for name in order:
        extra_env, threads, jit = SETTINGS[name]
        timing = measure(extra_env, threads, jit)
        results.append({"setting": name, **timing})
        print(f"{name:52s} {timing['one_per_call_ms']:11.3f} {timing['fifty_per_call_ms']:12.3f}", flush=True)
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"machine": f"{os.cpu_count()} cores", "results": results}, indent=2) + "\n")


if __name__ == "__main__":
    main()
