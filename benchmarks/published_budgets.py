"""DDPG and TD3 at rl-baselines3-zoo's budgets and settings, beside the zoo's published figures.

Each (preset, seed) trains with a preset of ``ddpg_tf.experiments.presets`` (the zoo's settings for that
task, its step budget), then tests its noise-free policy on ``--test-episodes`` episodes from
environment seeds it never trained on. The runs go through ``ddpg_tf.experiments.runner``: one worker
per core, each on one core and one TensorFlow thread. A run checkpoints as it goes
(``runs/published/``, not committed) and resumes when started again; a finished run is
one small JSON file in ``benchmarks/results/published/``, and is skipped after that.

    python benchmarks/published_budgets.py --presets zoo-td3-Pendulum zoo-ddpg-Pendulum
    python benchmarks/published_budgets.py --presets zoo-td3-LunarLanderContinuous --seeds 0 1 2
    python benchmarks/published_budgets.py --table      # the table and figure from the files

The zoo's figure is one trained agent's mean and population std over about 150 000 test
steps (benchmark.md); here each seed is reported the same way over its test episodes,
and the seeds together as the mean of their means and the sample std of those means.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np  # noqa: E402

from ddpg_tf.experiments.presets import PRESETS, preset, run_preset  # noqa: E402
from ddpg_tf.experiments.runner import run_jobs  # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results" / "published"
CHECKPOINTS = Path("runs") / "published"
EVAL_EVERY, EVAL_EPISODES = 20, 5  # a learning curve of noise-free episodes every 20 training episodes


TERMINAL_TIMEOUTS = "terminal-timeouts"  # the variant that stores time-limit cut-offs as terminal (SB3 1.0's way)


def label(name: str, timeouts_as_terminal: bool = False) -> str:
    """A preset's name, with the variant's suffix when time-outs are stored as terminal."""
    return f"{name}+{TERMINAL_TIMEOUTS}" if timeouts_as_terminal else name


def run_label(run: dict[str, Any]) -> str:
    return label(run["preset"], bool(run["train_settings"].get("timeouts_as_terminal")))


def result_path(name: str, seed: int, timeouts_as_terminal: bool = False) -> Path:
    return RESULTS / f"{label(name, timeouts_as_terminal)}-seed{seed}.json"


def run_one(name: str, seed: int, test_episodes: int, total_steps: int | None = None,
            timeouts_as_terminal: bool = False) -> dict[str, Any]:  # fmt: skip
    """One seed of one preset, resumed from its checkpoint if it has one (runs in a worker)."""
    import tensorflow as tf
    from machine import CpuShare, cpu_model

    from ddpg_tf.experiments.threads import intra_op_threads

    folder = CHECKPOINTS / label(name, timeouts_as_terminal) / f"seed{seed}"
    with CpuShare() as used:
        outcome = run_preset(name, seed, test_episodes=test_episodes, eval_every=EVAL_EVERY,
                             eval_episodes=EVAL_EPISODES, total_steps=total_steps, checkpoint_dir=str(folder),
                             timeouts_as_terminal=timeouts_as_terminal)  # fmt: skip
    outcome["machine"] = {"cpu": cpu_model(), "cores": len(os.sched_getaffinity(0)), "threads": intra_op_threads(),
                          "cpu_share": used.share,
                          "tensorflow": tf.__version__, "python": platform.python_version()}  # fmt: skip
    return outcome


def summary(runs: list[dict[str, Any]]) -> dict[str, Any]:
    """Per seed: mean and population std over test episodes; over seeds: mean of means, sample std."""
    means = [float(np.mean(run["test_rewards"])) for run in runs]
    return {
        "per_seed": [(run["seed"], float(np.mean(run["test_rewards"])), float(np.std(run["test_rewards"])),
                      len(run["test_rewards"]), run["train_seconds"]) for run in runs],  # fmt: skip
        "mean": float(np.mean(means)),
        "seed_std": float(np.std(means, ddof=1)) if len(means) > 1 else float("nan"),
        "pooled_std": float(np.std([r for run in runs for r in run["test_rewards"]])),
    }


def finished_runs() -> dict[str, list[dict[str, Any]]]:
    runs: dict[str, list[dict[str, Any]]] = {}
    for path in sorted(RESULTS.glob("*.json")):
        run = json.loads(path.read_text())
        runs.setdefault(run_label(run), []).append(run)
    return {name: sorted(found, key=lambda run: run["seed"]) for name, found in runs.items()}


def table(runs: dict[str, list[dict[str, Any]]]) -> str:
    lines = ["| preset | steps | seeds | each seed: test mean +- std (episodes) | over seeds: mean +- std of means "
             "| all test episodes: std | zoo (one agent: mean +- std over its test episodes) | train time per seed |",
             "|---|---:|---:|---|---|---:|---|---|"]  # fmt: skip
    for name in [label(n, terminal) for n in PRESETS for terminal in (False, True)]:
        if name not in runs:
            continue
        found, chosen = runs[name], preset(name.split("+")[0])
        s = summary(found)
        each = "; ".join(f"{mean:.1f} +- {std:.1f} ({n})" for _, mean, std, n, _ in s["per_seed"])
        zoo = f"{chosen.published.mean:.1f} +- {chosen.published.std:.1f}" if chosen.published else "-"
        times = ", ".join(f"{seconds:.0f} s" if seconds < 600 else f"{seconds / 60:.0f} min"
                          for *_, seconds in s["per_seed"])
        steps = found[0]["train_settings"]["max_total_steps"]
        over_seeds = f"{s['mean']:.1f} +- {s['seed_std']:.1f}" if len(found) > 1 else "(one seed)"
        lines.append(f"| {name} | {steps:,} | {len(found)} | {each} | {over_seeds} "
                     f"| {s['pooled_std']:.1f} | {zoo} | {times} |")  # fmt: skip
    return "\n".join(lines)


def plot(runs: dict[str, list[dict[str, Any]]], path: Path) -> None:
    """Noise-free evaluation returns against environment steps, one panel per task, both algorithms."""
    from matplotlib.figure import Figure
    from matplotlib.ticker import FuncFormatter

    tasks = list(dict.fromkeys(name.split("+")[0].split("-", 2)[2] for name in runs))
    figure = Figure(figsize=(5.0 * len(tasks), 4.6), layout="constrained")
    colours = {"ddpg": "tab:blue", "td3": "tab:red"}
    for axes, task in zip(figure.subplots(1, len(tasks), squeeze=False)[0], tasks):
        for algorithm in ("ddpg", "td3"):
            name = f"zoo-{algorithm}-{task}"
            for i, run in enumerate(runs.get(name, [])):
                steps = [record["steps"] for record in run["evaluations"]]
                means = [record["mean"] for record in run["evaluations"]]
                axes.plot(steps, means, color=colours[algorithm], alpha=0.8, lw=1.2,
                          linestyle=["-", "--", ":", "-.", (0, (1, 3))][i % 5],
                          label=f"{algorithm.upper()} seed {run['seed']}")  # fmt: skip
            chosen = PRESETS.get(name)
            if chosen is not None and chosen.published is not None and name in runs:
                axes.axhline(chosen.published.mean, color=colours[algorithm], lw=0.8, alpha=0.5,
                             label=f"zoo's {algorithm.upper()}: {chosen.published.mean:.1f}")  # fmt: skip
        steps = runs[next(n for n in runs if n.endswith(task))][0]["train_settings"]["max_total_steps"]
        axes.set_title(f"{task}, {steps:,} steps", fontsize=10)
        axes.set_xlabel("environment steps")
        axes.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x / 1000:.0f}k"))
        axes.set_ylabel(f"mean return of {EVAL_EPISODES} noise-free episodes")
        axes.legend(fontsize=7, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.2))  # below: no curve hidden
    figure.savefig(path, dpi=110)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--presets", nargs="+", default=[n for n in PRESETS if n.startswith("zoo-")],
                        choices=list(PRESETS))  # fmt: skip
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--test-episodes", type=int, default=100)
    parser.add_argument("--workers", type=int, default=None, help="runs side by side (default: one per core)")
    parser.add_argument("--threads", type=int, default=1,
                        help="TensorFlow threads per run (default: 1); a run resumes on the count it started with")
    parser.add_argument("--timeouts-as-terminal", action="store_true",
                        help="store time-limit cut-offs as terminal, as SB3 1.0 did (results: NAME+terminal-timeouts)")
    parser.add_argument("--table", action="store_true", help="only write the table and figure from the files")
    args = parser.parse_args()
    if not args.table:
        terminal = args.timeouts_as_terminal
        jobs = [{"name": name, "seed": seed, "test_episodes": args.test_episodes, "timeouts_as_terminal": terminal}
                for seed in args.seeds for name in args.presets
                if not result_path(name, seed, terminal).exists()]  # fmt: skip
        RESULTS.mkdir(parents=True, exist_ok=True)

        def save(i: int, outcome: dict[str, Any]) -> None:
            path = result_path(outcome["preset"], outcome["seed"], "timeouts_as_terminal" in outcome["train_settings"])
            path.write_text(json.dumps(outcome))
            mean = np.mean(outcome["test_rewards"])
            print(f"{run_label(outcome)} seed {outcome['seed']}: test mean {mean:.1f} "
                  f"({outcome['train_seconds'] / 60:.1f} min)", flush=True)  # fmt: skip

        print(f"{len(jobs)} runs to do on {args.workers or len(os.sched_getaffinity(0))} workers", flush=True)
        run_jobs(run_one, jobs, workers=args.workers, threads=args.threads, pin=args.threads == 1, on_result=save)
    runs = finished_runs()
    if runs:
        text = table(runs)
        (RESULTS.parent / "published_budgets.md").write_text(text + "\n")
        plot(runs, RESULTS.parent / "published_budgets.png")
        print(text)


if __name__ == "__main__":
    main()
