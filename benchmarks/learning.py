"""The README's learning table: the tutorial's agent on Pendulum-v1 over several seeds.

Each seed trains a fresh agent with the tutorial's defaults (200 episodes of 200
steps, batch 64, one update per step), then runs 10 noise-free test episodes on
environment seeds it never trained on. Runs go one after the other, so the wall
times are comparable.

    python benchmarks/learning.py --seeds 0 1 2 3 4 --json benchmarks/results/learning.json
    python benchmarks/learning.py --split-action-gradient --json benchmarks/results/learning_split.json

Runs train the fast agent (``ddpg_tf.fast``, as the command line does); ``--core`` trains
the readable ``DDPGAgent`` instead, which gives the same numbers bit for bit.
``--split-action-gradient`` trains with that speed option on (the same arithmetic summed
in another order, so each seed's run differs from the default's in its digits).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import gymnasium as gym  # noqa: E402
import numpy as np  # noqa: E402
from machine import cpu_model  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from ddpg_tf import make_agent, moving_average, test_agent, train  # noqa: E402


def run_seed(seed: int, episodes: int, test_episodes: int, update_every: int,
             split_action_gradient: bool = False, core: bool = False) -> dict:  # fmt: skip
    env = gym.make("Pendulum-v1")
    agent = make_agent(env, fast=not core, seed=seed, split_action_gradient=split_action_gradient)
    start = time.perf_counter()
    history = train(agent, env, episodes, seed=seed, update_every=update_every)
    seconds = time.perf_counter() - start
    tests = test_agent(agent, env, test_episodes, seed=10_000 + seed)
    return {"seed": seed, "train_seconds": seconds, "train_rewards": history, "test_rewards": tests,
            "test_mean": float(np.mean(tests)), "test_std": float(np.std(tests))}  # fmt: skip


def plot(runs: list[dict], path: Path, settings: str = "tutorial defaults") -> None:
    figure = Figure(figsize=(8, 4.5))
    axes = figure.subplots()
    for run in runs:
        axes.plot(moving_average(run["train_rewards"], 10), label=f"seed {run['seed']}")
    axes.set_title(f"DDPG on Pendulum-v1, {settings}")
    axes.set_xlabel("Episode")
    axes.set_ylabel("Total reward, average of the last 10 episodes")
    axes.grid(alpha=0.3)
    axes.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=100)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--test-episodes", type=int, default=10)
    parser.add_argument("--update-every", type=int, default=1)
    parser.add_argument("--split-action-gradient", action="store_true", help="train with that speed option on")
    parser.add_argument("--core", action="store_true", help="train the readable DDPGAgent, not its fast twin")
    parser.add_argument("--json", type=Path, default=Path("benchmarks/results/learning.json"))
    args = parser.parse_args()
    runs = []
    for seed in args.seeds:
        print(f"--- seed {seed} ---", flush=True)
        runs.append(run_seed(seed, args.episodes, args.test_episodes, args.update_every, args.split_action_gradient,
                             args.core))  # fmt: skip
    args.json.parent.mkdir(parents=True, exist_ok=True)
    machine = f"{platform.machine()}, {os.cpu_count()} cores, {cpu_model()}"
    args.json.write_text(json.dumps({"machine": machine, "agent": "DDPGAgent" if args.core else "FastDDPGAgent",
                                     "update_every": args.update_every,
                                     "split_action_gradient": args.split_action_gradient, "runs": runs},
                                    indent=2))  # fmt: skip
    settings = "tutorial defaults + split_action_gradient" if args.split_action_gradient else "tutorial defaults"
    plot(runs, args.json.with_suffix(".png"), settings)
    print("\n| seed | test mean ± std (10 episodes) | train wall time |\n|---|---|---|")
    for run in runs:
        print(f"| {run['seed']} | {run['test_mean']:.1f} ± {run['test_std']:.1f} | {run['train_seconds']:.0f} s |")


if __name__ == "__main__":
    main()
