"""The zoo's own trained agent, tested the way ours are: is its published figure the agent's, or its test's?

rl-baselines3-zoo's published DDPG figures come from one trained agent per task, kept in
DLR-RM/rl-trained-agents with what its training left: the saved model, the zoo's
evaluations during training (``evaluations.npz``: 10 noise-free episodes every 10 000
steps), the training episodes (``0.monitor.csv``) and the settings (``config.yml``). Given
such a folder (a clone of that repository, for example ``ddpg/LunarLanderContinuous-v2_1``),
this script

- tests the saved agent as ``published_budgets.py`` tests ours: 100 noise-free episodes from
  seeds 10 000 to 10 099, on gymnasium's task (``LunarLander-v3``, continuous) with
  Stable-Baselines3 2.x, and, with ``--sb3-v1 PYTHON``, on the zoo's own task (gym 0.18's
  ``LunarLanderContinuous-v2``) with SB3 1.0 (``benchmarks/sb3_v1_env.sh`` makes that
  environment; ``sb3_v1_worker.py`` runs there);
- reads what the saved model says of its training (SB3 version, steps, episodes, gradient
  steps, whether time-limit cut-offs were removed from the terminals) and the zoo's
  evaluations, so that the run's curve can be set beside ours.

A folder without the model (the repository keeps BipedalWalker's in Git LFS) gives the
evaluations and settings only. The result is one JSON file in
``benchmarks/results/zoo_agent/``. Nothing is downloaded: the folder is given.

    python benchmarks/zoo_agent.py PATH/rl-trained-agents/ddpg/LunarLanderContinuous-v2_1 \\
        --sb3-v1 .venv-sb3v1/bin/python
    python benchmarks/zoo_agent.py --table   # each zoo agent beside our runs of its preset

``--table`` writes ``benchmarks/results/zoo_agent.md``: for the zoo's run and each of ours,
the last 300 training episodes (with exploration noise; the task's solved line is gymnasium's
``reward_threshold``), how many training episodes the time limit cut off, the evaluations of
the last 100 000 training steps (how a run did late in training, which a single final test
cannot tell), the last evaluation, and the final policy's test.
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import json
import sys
import zipfile
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np  # noqa: E402
from machine import cpu_model  # noqa: E402
from sb3_zoo import PUBLISHED, deterministic_returns, run_name, run_v1_worker  # noqa: E402
from sb3_zoo import RESULTS as SB3_RESULTS  # noqa: E402

from ddpg_tf.analysis.evaluation import TEST_SEED_OFFSET  # noqa: E402
from ddpg_tf.experiments.presets import ZOO_TASKS  # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results" / "zoo_agent"


def task_of(zoo_env_id: str) -> str:
    """Our preset's task name for the zoo's environment id (``LunarLanderContinuous-v2``: ``LunarLanderContinuous``)."""
    for task, (_, _, zoo_name, _) in ZOO_TASKS.items():
        if zoo_name == zoo_env_id:
            return task
    raise ValueError(f"{zoo_env_id!r} is none of the zoo tasks the presets know: {sorted(ZOO_TASKS)}")


def saved_training(model_zip: Path) -> dict[str, Any]:
    """What the saved model's ``data`` records of its training, read without unpickling anything."""
    with zipfile.ZipFile(model_zip) as archive:
        data = json.loads(archive.read("data"))
        version = archive.read("_stable_baselines3_version").decode().strip()
    return {"stable_baselines3": version, "num_timesteps": data["num_timesteps"], "episodes": data["_episode_num"],
            "gradient_steps": data["_n_updates"], "seed": data["seed"],
            "remove_time_limit_termination": data.get("remove_time_limit_termination"),
            "batch_size": data["batch_size"], "tau": data["tau"], "gamma": data["gamma"],
            "policy_delay": data.get("policy_delay"), "target_noise_clip": data.get("target_noise_clip")}  # fmt: skip


def zoo_evaluations(folder: Path) -> list[dict[str, Any]]:
    """The zoo's evaluations during training: steps, and each evaluation's mean over its episodes."""
    data = np.load(folder / "evaluations.npz")
    return [{"steps": int(steps), "episodes": len(returns), "mean": float(np.mean(returns))}
            for steps, returns in zip(data["timesteps"], data["results"])]  # fmt: skip


def monitor(folder: Path) -> dict[str, Any]:
    """The training episodes of ``0.monitor.csv``: how many, their start time, and their returns."""
    with open(folder / "0.monitor.csv") as file:
        header = json.loads(file.readline()[1:])
        rows = list(csv.DictReader(file))
    return {"t_start": header["t_start"], "env_id": header["env_id"], "episodes": len(rows),
            "returns": [float(row["r"]) for row in rows], "lengths": [int(row["l"]) for row in rows]}  # fmt: skip


def test_with_sb3(model_zip: Path, task: str, episodes: int) -> dict[str, Any]:
    """The saved agent on gymnasium's version of the task, with this environment's Stable-Baselines3."""
    import gymnasium as gym
    import stable_baselines3
    import torch
    from stable_baselines3 import DDPG

    torch.set_num_threads(1)
    env_id, env_kwargs, _, _ = ZOO_TASKS[task]
    env = gym.make(env_id, **env_kwargs)
    # the saved spaces and schedules are gym 0.18's pickles: given here instead of unpickled
    model = DDPG.load(model_zip, device="cpu", custom_objects={
        "observation_space": env.observation_space, "action_space": env.action_space, "lr_schedule": lambda _: 0.0,
        "learning_rate": 0.0, "train_freq": 1, "action_noise": None, "replay_buffer_class": None})  # fmt: skip
    tests = deterministic_returns(model, env, range(TEST_SEED_OFFSET, TEST_SEED_OFFSET + episodes))
    return {"env_id": env_id, "env_kwargs": env_kwargs,
            "test_seeds": [TEST_SEED_OFFSET, TEST_SEED_OFFSET + episodes - 1], "test_rewards": tests,
            "machine": {"stable_baselines3": stable_baselines3.__version__, "gymnasium": gym.__version__,
                        "torch": torch.__version__}}  # fmt: skip


def test_with_sb3_v1(model_zip: Path, task: str, episodes: int, python: str) -> dict[str, Any]:
    """The saved agent on the zoo's own task (gym 0.18), with SB3 1.0 in the interpreter ``python``."""
    job = {"model": str(model_zip), "env_id": ZOO_TASKS[task][2], "test_seed": TEST_SEED_OFFSET,
           "test_episodes": episodes}  # fmt: skip
    return run_v1_worker(job, python)


def examine(folder: Path, episodes: int = 100, sb3_v1: str | None = None) -> dict[str, Any]:
    """Everything this script records about one trained agent's folder."""
    folder = Path(folder)
    zoo_env_id = folder.name.rsplit("_", 1)[0]
    task = task_of(zoo_env_id)
    algorithm = folder.parent.name
    model_zip = folder / f"{zoo_env_id}.zip"
    result: dict[str, Any] = {
        "algorithm": algorithm, "task": task, "zoo_env_id": zoo_env_id,
        "source": f"DLR-RM/rl-trained-agents, {algorithm}/{folder.name}",
        "config": (folder / zoo_env_id / "config.yml").read_text(), "evaluations": zoo_evaluations(folder),
        "monitor": monitor(folder), "tests": {}, "cpu": cpu_model()}  # fmt: skip
    if model_zip.exists() and zipfile.is_zipfile(model_zip):
        result["model_sha256"] = hashlib.sha256(model_zip.read_bytes()).hexdigest()
        result["saved_training"] = saved_training(model_zip)
        result["tests"]["sb3-2"] = test_with_sb3(model_zip, task, episodes)
        if sb3_v1:
            result["tests"]["sb3-1.0"] = test_with_sb3_v1(model_zip, task, episodes, sb3_v1)
    return result


LATE_STEPS = 100_000  # "late in training": the evaluations of the last 100 000 steps
LAST_EPISODES = 300  # and the training episodes (with exploration noise) of the last 300
TABLE = Path(__file__).resolve().parent / "results" / "zoo_agent.md"


def late_evaluations(evaluations: list[dict[str, Any]], total_steps: int) -> list[float]:
    """The evaluation means of a run's last ``LATE_STEPS`` steps: how it did late in training, not at one point."""
    return [e["mean"] for e in evaluations if e["steps"] > total_steps - LATE_STEPS]


def table(results: Path = RESULTS, published: Path = PUBLISHED, sb3: Path = SB3_RESULTS) -> str:
    """Each zoo agent beside our runs of the same preset, then Stable-Baselines3's runs of it (``sb3_zoo.py``):
    training, late evaluations, then the final policy's test."""
    import gymnasium as gym

    lines = ["| preset | run | training episodes, the last 300: mean, how many at the solved line or more | "
             "training episodes cut off by the time limit: all, the last 300 | "
             "evaluations in the last 100 000 steps: mean (lowest to highest), count | last evaluation | "
             "final policy: test mean ± std (episodes), task |", "|---|---|---|---|---|---:|---|"]  # fmt: skip

    def training(returns: list[float], task: str) -> str:
        line = gym.spec(ZOO_TASKS[task][0]).reward_threshold
        last = np.asarray(returns[-LAST_EPISODES:])
        return f"{last.mean():.1f}, {int((last >= line).sum())} at {line:g} or more"

    def cut_off(lengths: np.ndarray, task: str) -> str:
        limit = gym.spec(ZOO_TASKS[task][0]).max_episode_steps
        return f"{int((lengths >= limit).sum())} of {len(lengths)}, {int((lengths[-LAST_EPISODES:] >= limit).sum())}"

    def run_row(name: str, task: str, label: str, run: dict[str, Any], total_steps: int, env_id: str) -> str:
        late = late_evaluations(run["evaluations"], total_steps)
        per = len(run["evaluations"][-1]["returns"])
        return (f"| {name} | {label} ({per} episodes an evaluation) | {training(run['train_rewards'], task)} | "
                f"{cut_off(np.diff(run['curve_steps'], prepend=0), task)} | "
                f"{np.mean(late):.1f} ({min(late):.1f} to {max(late):.1f}), {len(late)} | "
                f"{run['evaluations'][-1]['mean']:.1f} | {np.mean(run['test_rewards']):.1f} ± "
                f"{np.std(run['test_rewards']):.1f} ({len(run['test_rewards'])}), {env_id} |")  # fmt: skip

    theirs = [json.loads(path.read_text()) for path in sorted(sb3.glob("*.json"))]
    for path in sorted(results.glob("*.json")):
        zoo = json.loads(path.read_text())
        name, task = f"zoo-{zoo['algorithm']}-{zoo['task']}", zoo["task"]
        late = late_evaluations(zoo["evaluations"], zoo["evaluations"][-1]["steps"])
        tests = "; ".join(f"{np.mean(t['test_rewards']):.1f} ± {np.std(t['test_rewards']):.1f} "
                          f"({len(t['test_rewards'])}), {t['env_id']} with SB3 {t['machine']['stable_baselines3']}"
                          for t in zoo["tests"].values()) or "(model not in the folder)"  # fmt: skip
        per = zoo["evaluations"][-1]["episodes"]
        lines.append(f"| {name} | the zoo's one run ({per} episodes an evaluation) | "
                     f"{training(zoo['monitor']['returns'], task)} | "
                     f"{cut_off(np.asarray(zoo['monitor']['lengths']), task)} | {np.mean(late):.1f} "
                     f"({min(late):.1f} to {max(late):.1f}), {len(late)} | {zoo['evaluations'][-1]['mean']:.1f} | "
                     f"{tests} |")  # fmt: skip
        for run_path in sorted(published.glob(f"{name}*-seed*.json")):
            run = json.loads(run_path.read_text())
            variant = " (cut-offs terminal)" if run["train_settings"].get("timeouts_as_terminal") else ""
            lines.append(run_row(name, task, f"ddpg_tf seed {run['seed']}{variant}", run,
                                 run["train_settings"]["max_total_steps"], ZOO_TASKS[task][0]))  # fmt: skip
        for run in sorted((run for run in theirs if run["preset"] == name), key=lambda run: (run["run"], run["seed"])):
            bootstrapped = run["run"] == run_name(task, timeouts_as_terminal=False)  # as sb3_zoo names its sides
            label = f"SB3 {run['machine']['stable_baselines3']} seed {run['seed']}"
            label += "" if bootstrapped else " (cut-offs terminal)"
            lines.append(run_row(name, task, label, run, run["total_steps"], run["env_id"]))
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("folders", type=Path, nargs="*", help="rl-trained-agents folders, e.g. .../ddpg/X-v2_1")
    parser.add_argument("--test-episodes", type=int, default=100)
    parser.add_argument("--sb3-v1", metavar="PYTHON", default=None, help="also test on gym 0.18's task with SB3 1.0")
    parser.add_argument("--results", type=Path, default=RESULTS)
    parser.add_argument("--table", action="store_true", help=f"only write {TABLE.name} from the results")
    args = parser.parse_args()
    if args.table:
        TABLE.write_text(table(args.results))
        print(TABLE.read_text(), end="")
        return
    args.results.mkdir(parents=True, exist_ok=True)
    for folder in args.folders:
        result = examine(folder, args.test_episodes, args.sb3_v1)
        out = args.results / f"{result['algorithm']}-{result['task']}.json"
        out.write_text(json.dumps(result))
        late = late_evaluations(result["evaluations"], result["evaluations"][-1]["steps"])
        print(f"{result['source']}: the zoo's evaluations over the last 100 000 steps {np.mean(late):.1f} "
              f"({min(late):.1f} to {max(late):.1f}), the last {result['evaluations'][-1]['mean']:.1f}")
        for name, test in result["tests"].items():
            print(f"  tested with {name} on {test['env_id']}: {np.mean(test['test_rewards']):.1f} ± "
                  f"{np.std(test['test_rewards']):.1f} over {len(test['test_rewards'])} episodes")


if __name__ == "__main__":
    main()
