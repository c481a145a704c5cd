"""Speed and memory of ``ddpg_tf`` against the tutorial's eager original, in one process.

Timings on shared machines are noisy, so everything is reported as a ratio to the
reference measured in the same run. Each measurement starts after a warm-up
(compilation, a buffer that already holds a batch), so it counts steady training
steps, the ones that make up a 200-episode run.

    python benchmarks/speed.py            # about 3 minutes on 2 cores
    python benchmarks/speed.py --json benchmarks/results/speed.json
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
import tracemalloc
from collections import deque
from pathlib import Path

os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "2")

import gymnasium as gym  # noqa: E402
import numpy as np  # noqa: E402
import tensorflow as tf  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from tutorial_reference import ReferenceAgent, reference_train  # noqa: E402

from ddpg_tf import DDPGAgent, ReplayBuffer, train  # noqa: E402


def reference_steps_per_second(episodes: int) -> float:
    env = gym.make("Pendulum-v1")
    agent = ReferenceAgent(3, 1, 2.0)
    reference_train(agent, env, 1)  # warm-up: the buffer fills past one batch
    start = time.perf_counter()
    history = reference_train(agent, env, episodes)
    return len(history) * 200 / (time.perf_counter() - start)


def ddpg_tf_steps_per_second(episodes: int, update_every: int) -> float:
    env = gym.make("Pendulum-v1")
    agent = DDPGAgent.from_env(env, seed=0)
    train(agent, env, 1, seed=0, update_every=update_every, verbose=False)  # warm-up and compile
    start = time.perf_counter()
    history = train(agent, env, episodes, update_every=update_every, verbose=False)
    return len(history) * 200 / (time.perf_counter() - start)


def sb3_steps_per_second(episodes: int) -> float:
    """Stable-Baselines3's DDPG (PyTorch) with the tutorial's settings; needs requirements-sb3.txt."""
    from stable_baselines3 import DDPG
    from stable_baselines3.common.noise import NormalActionNoise

    model = DDPG("MlpPolicy", gym.make("Pendulum-v1"), learning_rate=1e-3, buffer_size=100000,
                 learning_starts=64, batch_size=64, tau=0.005, gamma=0.99, train_freq=1, gradient_steps=1,
                 action_noise=NormalActionNoise(np.zeros(1), 0.2 * np.ones(1)),
                 policy_kwargs={"net_arch": [400, 300]}, seed=0, device="cpu")  # fmt: skip
    model.learn(200)  # warm-up, as for the others
    start = time.perf_counter()
    model.learn(episodes * 200, reset_num_timesteps=False)
    return episodes * 200 / (time.perf_counter() - start)


def gradient_step_ms(num_updates: int, steps: int = 1000, repeats: int = 1, jit_compile: bool = True) -> float:
    """Mean time of one gradient step at batch 64 when ``num_updates`` share a call.

    About ``steps`` steps are timed, ``repeats`` times; the best (least disturbed) is kept.
    """
    calls = max(1, steps // num_updates)
    agent = DDPGAgent(3, 1, 2.0, seed=0, jit_compile=jit_compile)
    rng = np.random.default_rng(0)
    for _ in range(1000):
        agent.buffer.add(rng.normal(size=3), rng.uniform(-2, 2, 1), -1.0, rng.normal(size=3), False)
    agent.learn(num_updates, 64)
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(calls):
            agent.learn(num_updates, 64)
        best = min(best, (time.perf_counter() - start) / (calls * num_updates) * 1e3)
    return best


def bytes_per_transition(transitions: int = 20000) -> tuple[float, float]:
    """Memory per stored Pendulum transition: the tutorial's deque of tuples vs the ring buffer."""
    env = gym.make("Pendulum-v1")
    state, _ = env.reset(seed=0)
    samples = []
    for _ in range(200):  # real observations, actions and rewards of the types env.step returns
        action = env.action_space.sample()
        next_state, reward, terminated, truncated, _ = env.step(action)
        samples.append((state, action, reward, next_state, terminated or truncated))
        state = next_state if not (terminated or truncated) else env.reset()[0]

    tracemalloc.start()
    before = tracemalloc.take_snapshot()
    store: deque = deque(maxlen=transitions)
    for i in range(transitions):
        s, a, r, s2, d = samples[i % len(samples)]
        store.append((s.copy(), a.copy(), r, s2.copy(), d))  # the tutorial stores fresh arrays each step
    after = tracemalloc.take_snapshot()
    tracemalloc.stop()
    deque_bytes = sum(stat.size_diff for stat in after.compare_to(before, "filename"))

    ring = ReplayBuffer(capacity=transitions, state_dim=3, action_dim=1)
    for i in range(transitions):
        ring.add(*samples[i % len(samples)])
    return deque_bytes / transitions, ring.nbytes / transitions


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--reference-episodes", type=int, default=2, help="timed episodes of the eager original")
    parser.add_argument("--episodes", type=int, default=10, help="timed episodes of each ddpg_tf setting")
    parser.add_argument("--json", type=Path, help="also write the results to this file")
    parser.add_argument("--sb3", action="store_true", help="also time Stable-Baselines3's DDPG (optional extra)")
    args = parser.parse_args()

    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, TensorFlow {tf.__version__}", flush=True)
    reference = reference_steps_per_second(args.reference_episodes)
    print(f"tutorial's eager original:      {reference:7.1f} env steps/s  (1.0x)", flush=True)
    results = {"reference_steps_per_s": reference}
    for label, update_every in (("default (update_every=1)", 1), ("update_every=50", 50)):
        rate = ddpg_tf_steps_per_second(args.episodes, update_every)
        results[f"update_every_{update_every}_steps_per_s"] = rate
        results[f"update_every_{update_every}_speedup"] = rate / reference
        print(f"ddpg_tf {label:24s}{rate:7.1f} env steps/s  ({rate / reference:.1f}x)", flush=True)
    if args.sb3:
        rate = sb3_steps_per_second(args.episodes)
        results.update(sb3_steps_per_s=rate, sb3_speedup=rate / reference)
        print(f"Stable-Baselines3 DDPG (PyTorch)  {rate:7.1f} env steps/s  ({rate / reference:.1f}x)", flush=True)
    for n in (1, 50):
        ms = gradient_step_ms(n)
        results[f"gradient_step_ms_{n}_per_call"] = ms
        print(f"one gradient step at batch 64, {n:2d} per call: {ms:.2f} ms", flush=True)
    deque_bytes, ring_bytes = bytes_per_transition()
    results.update(deque_bytes_per_transition=deque_bytes, ring_bytes_per_transition=ring_bytes)
    print(f"memory per Pendulum transition: deque of tuples {deque_bytes:.0f} B, "
          f"ring buffer {ring_bytes:.0f} B ({deque_bytes / ring_bytes:.0f}x less)")  # fmt: skip
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        results["machine"] = f"{platform.machine()}, {os.cpu_count()} cores"
        args.json.write_text(json.dumps(results, indent=2) + "\n")


if __name__ == "__main__":
    main()
