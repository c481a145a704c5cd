"""The README's results across environments: DDPG with stated settings, several seeds each.

Each (environment, seed) trains a fresh agent for a budget of environment steps, then
runs 10 noise-free test episodes on environment seeds it never trained on. The
settings below are this package's, chosen for budgets a 2-core machine can run; the
rl-baselines3-zoo figures are quoted for comparison, with their (larger) budgets.

    python benchmarks/environments.py                       # every environment, seeds 0 1 2
    python benchmarks/environments.py --envs Pendulum-v1 --seeds 0

Finished runs are kept in the JSON file as they complete, and a rerun skips them, so
a long benchmark can be stopped and continued. ``--table`` only rewrites the table and
the plot from the JSON file.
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

import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from ddpg_tf import moving_average  # noqa: E402
from ddpg_tf.analysis.evaluation import train_and_test  # noqa: E402
from ddpg_tf.experiments.runner import run_jobs  # noqa: E402

# Common to every run: 50 gradient steps every 50 environment steps (as many updates
# as the tutorial's one-per-step, in one compiled call), batch 64, the tutorial's
# networks (400, 300) and learning rates.
UPDATE_EVERY = 50
BATCH_SIZE = 64
# What each run measures besides its final test: 5 noise-free evaluation episodes every
# 20 training episodes (what the policy scores while it learns; the curves in the plot),
# and the critic's bias from 5 fixed start states every 10 (ddpg_tf.analysis.bias; notebook 11).
# Neither changes the training run; their time is reported apart from the training time.
MEASURE = {"eval_every": 20, "eval_episodes": 5, "probe_every": 10}

SETTINGS: dict[str, dict[str, Any]] = {
    "Pendulum-v1": {
        "why": "the tutorial's defaults",
        "agent": {}, "env_kwargs": {}, "steps": 20_000, "warmup_steps": 0,
        "zoo": {"mean": -152, "std": 94, "steps": 20_000},
    },
    "MountainCarContinuous-v0": {
        "why": "OU noise of 0.5: the car must hold a push for many steps to ever see the reward",
        "agent": {"noise_type": "ou", "noise_stddev": 0.5}, "env_kwargs": {}, "steps": 50_000, "warmup_steps": 0,
        "zoo": {"mean": 93.5, "std": None, "steps": 300_000},
    },
    "LunarLander-v3": {
        "why": "continuous=True; Gaussian noise 0.1 and 10k random warm-up steps",
        "agent": {"noise_stddev": 0.1}, "env_kwargs": {"continuous": True}, "steps": 150_000,
        "warmup_steps": 10_000, "zoo": {"mean": 230, "std": 92, "steps": 300_000},
    },
    "BipedalWalker-v3": {
        "why": "Gaussian noise 0.1 and 10k random warm-up steps",
        "agent": {"noise_stddev": 0.1}, "env_kwargs": {}, "steps": 150_000, "warmup_steps": 10_000,
        "zoo": {"mean": 197, "std": 142, "steps": 1_000_000},
    },
    "Reacher-v5": {
        "why": "Gaussian noise 0.1 and 5k random warm-up steps",
        "agent": {"noise_stddev": 0.1}, "env_kwargs": {}, "steps": 50_000, "warmup_steps": 5_000,
        "zoo": None,
    },
}  # fmt: skip

# The algorithms compared at each task's settings: DDPG as above, and TD3 (its three
# changes on top, as its paper sets them). Published TD3 figures of rl-baselines3-zoo,
# for the tasks that have one.
ALGORITHMS: dict[str, dict[str, Any]] = {
    "DDPG": {},
    "TD3": {"twin_critics": True, "target_policy_noise": 0.2, "target_noise_clip": 0.5, "policy_delay": 2},
}
ZOO_TD3 = {
    "Pendulum-v1": {"mean": -152, "std": 90, "steps": 20_000},
    "LunarLander-v3": {"mean": 207, "std": 68, "steps": 300_000},
    "BipedalWalker-v3": {"mean": 306, "std": 57, "steps": 1_000_000},
}


def algorithm_of(record: dict[str, Any]) -> str:
    return record.get("algorithm", "DDPG")  # runs from before the TD3 rows are DDPG's


def run(env_id: str, seed: int, test_episodes: int, algorithm: str = "DDPG") -> dict[str, Any]:
    setting = SETTINGS[env_id]
    hyperparameters = {**setting["agent"], **ALGORITHMS[algorithm]}
    outcome = train_and_test(env_id, seed, hyperparameters=hyperparameters, env_kwargs=setting["env_kwargs"],
                             max_total_steps=setting["steps"], warmup_steps=setting["warmup_steps"],
                             test_episodes=test_episodes, update_every=UPDATE_EVERY, batch_size=BATCH_SIZE,
                             **MEASURE)  # fmt: skip
    return {"env": env_id, "algorithm": algorithm, "seed": seed, "train_seconds": outcome["train_seconds"],
            "episodes": len(outcome["train_rewards"]), "steps": outcome["curve_steps"][-1],
            "curve_steps": outcome["curve_steps"], "train_rewards": outcome["train_rewards"],
            "test_rewards": outcome["test_rewards"], "test_mean": outcome["final_return"],
            "evaluations": outcome["evaluations"], "probes": outcome["probes"],
            "measure_seconds": outcome["measure_seconds"]}  # fmt: skip


def table(runs: list[dict[str, Any]]) -> str:
    lines = [
        "| environment | algorithm | seeds | final test return, mean ± sample std over seeds (each: 10 episodes) "
        "| per seed | our budget | wall time per seed | rl-zoo, same algorithm (its budget) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for env_id, setting in SETTINGS.items():
        for algorithm in ALGORITHMS:
            mine = [r for r in runs if r["env"] == env_id and algorithm_of(r) == algorithm]
            if not mine:
                continue
            means = np.array([r["test_mean"] for r in mine])
            zoo = setting["zoo"] if algorithm == "DDPG" else ZOO_TD3.get(env_id)
            zoo_text = "not published"
            if zoo is not None:
                spread = f" ± {zoo['std']:g}" if zoo["std"] is not None else ""
                zoo_text = f"{zoo['mean']:g}{spread} ({zoo['steps'] // 1000}k steps)"
            per_seed = ", ".join(f"{m:.1f}" for m in means)
            seconds = np.mean([r["train_seconds"] for r in mine])
            budget = f"{setting['steps'] // 1000}k steps"
            spread = f" ± {means.std(ddof=1):.1f}" if len(means) > 1 else " (one seed)"  # sample std of the means
            lines.append(f"| {env_id} | {algorithm} | {len(mine)} | {means.mean():.1f}{spread} "
                         f"| {per_seed} | {budget} | {seconds:.0f} s | {zoo_text} |")  # fmt: skip
    return "\n".join(lines)


def curve(run: dict[str, Any], evaluated: bool) -> tuple[np.ndarray, np.ndarray]:
    """(steps in thousands, returns): the evaluations, or the training episodes averaged over 10."""
    if evaluated:
        return (np.array([e["steps"] for e in run["evaluations"]]) / 1000,
                np.array([e["mean"] for e in run["evaluations"]]))  # fmt: skip
    return np.array(run["curve_steps"]) / 1000, moving_average(run["train_rewards"], min(10, len(run["train_rewards"])))


SEED_SHADES = {"DDPG": ["#1f77b4", "#6baed6", "#08306b"], "TD3": ["#d62728", "#f4a582", "#67001f"]}


def plot(runs: list[dict[str, Any]], path: Path) -> None:
    """One panel per task. A task whose every run has evaluations shows what the noise-free
    policy scored; one with older runs shows every run's (noisy) training episodes, so that
    the lines of a panel always measure the same thing."""
    env_ids = [env_id for env_id in SETTINGS if any(r["env"] == env_id for r in runs)]
    columns = min(3, len(env_ids))
    rows = -(-len(env_ids) // columns)
    figure = Figure(figsize=(4.8 * columns, 3.7 * rows))
    grid = figure.subplots(rows, columns, squeeze=False).ravel()
    for axes in grid[len(env_ids) :]:
        axes.set_visible(False)
    for axes, env_id in zip(grid, env_ids):
        mine = [r for r in runs if r["env"] == env_id]
        evaluated = all(r.get("evaluations") for r in mine)
        values = []
        for r in sorted(mine, key=lambda r: (algorithm_of(r) != "DDPG", r["seed"])):
            algorithm = algorithm_of(r)
            steps, returns = curve(r, evaluated)
            values.extend(returns)
            # one hue per algorithm (blues: DDPG, reds: TD3), one shade per seed
            shades = SEED_SHADES[algorithm]
            axes.plot(steps, returns, "-" if algorithm == "DDPG" else "--", marker="o" if evaluated else None,
                      markersize=2, linewidth=1.0 if algorithm == "DDPG" else 1.6,
                      color=shades[r["seed"] % len(shades)], label=f"{algorithm} seed {r['seed']}")  # fmt: skip
        for algorithm, zoo, style in (("DDPG", SETTINGS[env_id]["zoo"], "-."), ("TD3", ZOO_TD3.get(env_id), ":")):
            if zoo is not None and any(algorithm_of(r) == algorithm for r in mine):
                axes.axhline(zoo["mean"], color="grey", linestyle=style,
                             label=f"rl-zoo {algorithm} at {zoo['steps'] // 1000}k")  # fmt: skip
        low, high = np.percentile(values, 2), max(values)
        cut = min(values) < low - (high - low)  # a few early outliers would flatten the rest
        if cut:
            axes.set_ylim(bottom=low - 0.1 * (high - low))
        what = "evaluation return (5 noise-free episodes)" if evaluated else "training return (avg of 10 episodes)"
        axes.set_title(env_id + (f" (axis cut at {low - 0.1 * (high - low):.0f})" if cut else ""), fontsize=10)
        axes.set_xlabel("Environment steps (thousands)")
        axes.set_ylabel(what, fontsize=8)
        axes.grid(alpha=0.3)
        axes.legend(fontsize=6.5)
    shown = sorted({algorithm_of(r) for r in runs})
    figure.suptitle(f"{' and '.join(shown)} learning curves (ddpg_tf, settings in benchmarks/environments.py; "
                    "solid blues: DDPG, dashed reds: TD3)", fontsize=11)  # fmt: skip
    figure.tight_layout()
    figure.savefig(path, dpi=90)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--envs", nargs="+", default=list(SETTINGS), choices=list(SETTINGS))
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--algorithms", nargs="+", default=["DDPG"], choices=list(ALGORITHMS))
    parser.add_argument("--test-episodes", type=int, default=10)
    parser.add_argument("--json", type=Path, default=Path("benchmarks/results/environments.json"))
    parser.add_argument("--table", action="store_true", help="only redraw the table and plot from --json")
    parser.add_argument("--workers", type=int, default=None, help="runs side by side (default: one per core)")
    parser.add_argument("--redo", action="store_true",
                        help="run the chosen runs again even if finished (the old test means are printed)")
    args = parser.parse_args()
    results = json.loads(args.json.read_text()) if args.json.exists() else {"runs": []}
    results["machine"] = f"{platform.machine()}, {os.cpu_count()} cores"
    results["settings"] = {"update_every": UPDATE_EVERY, "batch_size": BATCH_SIZE, "per_env": SETTINGS}
    results["settings"]["algorithms"] = ALGORITHMS
    results["settings"]["zoo_td3"] = ZOO_TD3  # the DDPG figures are in per_env
    results["settings"]["measure"] = MEASURE
    todo = [] if args.table else [(e, a, s) for e in args.envs for a in args.algorithms for s in args.seeds]
    if args.redo:
        for old in [r for r in results["runs"] if (r["env"], algorithm_of(r), r["seed"]) in todo]:
            print(f"redoing {old['env']}, {algorithm_of(old)}, seed {old['seed']}: it tested {old['test_mean']:.1f}")
            results["runs"].remove(old)
    done = {(r["env"], algorithm_of(r), r["seed"]) for r in results["runs"]}
    jobs = [{"env_id": env_id, "seed": seed, "test_episodes": args.test_episodes, "algorithm": algorithm}
            for env_id, algorithm, seed in todo if (env_id, algorithm, seed) not in done]  # fmt: skip

    def keep(i: int, outcome: dict[str, Any]) -> None:  # as each run finishes, so a stopped benchmark goes on
        print(f"{outcome['env']}, {outcome['algorithm']}, seed {outcome['seed']}: test mean "
              f"{outcome['test_mean']:.1f} after {outcome['train_seconds']:.0f} s", flush=True)  # fmt: skip
        results["runs"].append(outcome)
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(results, indent=1))

    if jobs:  # side by side, one core and one TensorFlow thread per run (ddpg_tf.experiments.runner)
        print(f"{len(jobs)} runs on {args.workers or 'one per core'} workers", flush=True)
        run_jobs(run, jobs, workers=args.workers, on_result=keep)
    args.json.write_text(json.dumps(results, indent=1))
    plot(results["runs"], args.json.with_suffix(".png"))
    print(table(results["runs"]))


if __name__ == "__main__":
    main()
