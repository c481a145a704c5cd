"""How fast these cores multiply the update's matrices, and whether any other route is faster.

Four fifths of a gradient step is matrix products (``benchmarks/profile_step.py``), so the
step can only get much faster if the products do. This script times the update's largest
product, (64 x 400) @ (400 x 300), as a chain of 200 inside one compiled call (each input
depends on the last, so nothing can be hoisted out of the loop), each setting in a fresh
process:

* XLA (what the agent uses) and TensorFlow's graph executor (oneDNN), in float32 and bfloat16
  (this CPU has AMX and AVX-512 bfloat16 units);
* both in float32 again with the process pinned to one core: how much of each rate the
  second core gives;
* XLA with each product computed as two independent halves (150 output columns each), work
  that XLA could hand to both cores;
* XLA with each of its CPU dot-library flags (oneDNN, XNNPACK, YNNPACK);
* numpy's large float32 product (2048 x 2048) on one and on two threads: how much the second
  core adds.

    python benchmarks/matmul_options.py --json benchmarks/results/matmul_options.json
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

XLA_DOT_FLAGS = [
    "--xla_cpu_use_onednn=true",
    "--xla_cpu_experimental_onednn_custom_call=true",
    "--xla_cpu_experimental_onednn_fusion_type=LIBRARY_FUSION_TYPE_DOT",
    "--xla_cpu_experimental_xnn_fusion_type=LIBRARY_FUSION_TYPE_DOT",
    "--xla_cpu_experimental_ynn_fusion_type=LIBRARY_FUSION_TYPE_DOT",
    "--xla_cpu_use_xnnpack=true",
]


def chain_gflops(dtype_name: str, jit_compile: bool, batch: int = 64, n_in: int = 400, n_out: int = 300,
                 products: int = 200, repeats: int = 5, halves: bool = False) -> float:  # fmt: skip
    """GFLOP/s of ``products`` dependent (batch x n_in) @ (n_in x n_out) products in one compiled call."""
    import numpy as np
    import tensorflow as tf

    dtype = tf.as_dtype(dtype_name)
    x0 = tf.constant(np.random.default_rng(0).normal(size=(batch, n_in)), dtype)
    w = tf.Variable(tf.constant(np.random.default_rng(1).normal(size=(n_in, n_out)) * 0.01, dtype))

    def product(x: tf.Tensor) -> tf.Tensor:
        if not halves:
            return tf.matmul(x, w)
        half = n_out // 2
        return tf.concat([tf.matmul(x, w[:, :half]), tf.matmul(x, w[:, half:])], axis=1)

    @tf.function(jit_compile=jit_compile)
    def chain(x: tf.Tensor) -> tf.Tensor:
        total = tf.zeros([batch, n_out], dtype)
        for _ in tf.range(products):
            x = x + tf.constant(1e-3, dtype)  # a new input each time: the product cannot be hoisted
            total = total + product(x)
        return total

    chain(x0).numpy()
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        chain(x0).numpy()
        best = min(best, time.perf_counter() - start)
    return 2 * batch * n_in * n_out * products / best / 1e9


def numpy_gflops(size: int = 2048, repeats: int = 5) -> float:
    import numpy as np

    a = np.random.default_rng(0).random((size, size), dtype=np.float32)
    b = np.random.default_rng(1).random((size, size), dtype=np.float32)
    a @ b
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        a @ b
        best = min(best, time.perf_counter() - start)
    return 2 * size**3 / best / 1e9


def in_fresh_process(what: list[str], env: dict[str, str], one_core: bool = False) -> float:
    pin = ["--one-core"] if one_core else []
    output = subprocess.run([sys.executable, __file__, *pin, "--one", *what], env={**os.environ, **env},
                            check=True, capture_output=True, text=True).stdout  # fmt: skip
    return float(output.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--json", type=Path, help="also write the results to this file")
    parser.add_argument("--one", nargs="+", help=argparse.SUPPRESS)
    parser.add_argument("--one-core", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one_core:  # before TensorFlow starts, so that its thread pools see one core
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    if args.one:  # a child process: one measurement, printed last
        os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "2")
        kind, *rest = args.one
        if kind == "numpy":
            print(numpy_gflops())
        else:
            print(chain_gflops(rest[0], jit_compile=kind.startswith("xla"), halves=kind == "xla-halves"))
        return

    quiet = {"TF_CPP_MIN_LOG_LEVEL": "2"}
    rows = []

    def measure(label: str, what: list[str], env: dict[str, str], one_core: bool = False) -> None:
        gflops = in_fresh_process(what, {**quiet, **env}, one_core)
        rows.append({"setting": label, "gflops": gflops})
        print(f"{gflops:7.1f} GFLOP/s  {label}", flush=True)

    print("(64 x 400) @ (400 x 300), 200 dependent products per call:", flush=True)
    for kind, label in (("xla", "XLA"), ("graph", "TensorFlow graph (oneDNN)")):
        for dtype in ("float32", "bfloat16"):
            measure(f"{label}, {dtype}", [kind, dtype], {})
    for kind, label in (("xla", "XLA"), ("graph", "TensorFlow graph (oneDNN)")):
        measure(f"{label}, float32, pinned to one core", [kind, "float32"], {}, one_core=True)
    measure("XLA, float32, each product as two halves", ["xla-halves", "float32"], {})
    for flag in XLA_DOT_FLAGS:
        measure(f"XLA, float32, {flag}", ["xla", "float32"], {"XLA_FLAGS": flag})
    measure("XLA, float32 (again, after the flags)", ["xla", "float32"], {})
    print("numpy (2048 x 2048) @ (2048 x 2048), float32:", flush=True)
    for threads in ("1", "2"):
        env = {name: threads for name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")}
        measure(f"numpy, {threads} thread(s)", ["numpy"], env)
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        machine = f"{platform.machine()}, {os.cpu_count()} cores"
        args.json.write_text(json.dumps({"machine": machine, "results": rows}, indent=2) + "\n")


if __name__ == "__main__":
    main()
