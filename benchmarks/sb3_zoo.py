"""Stable-Baselines3's own DDPG with rl-baselines3-zoo's settings, beside ours at the same budgets.

The field's reference DDPG, run here with the zoo's v1.0 settings for a task (the same
``ddpg_tf.experiments.presets`` entries that our runs use: gamma, buffer, ``learning_starts``, batch 100,
Gaussian noise 0.1, [400, 300], one gradient step per environment step after each episode),
on the same gymnasium task and machine, and measured the way ``published_budgets.py``
measures ours: an evaluation of 5 noise-free episodes every 20 training episodes (from
seeds 50 000 + seed), then 100 deterministic test episodes from seeds 10 000 + seed.

``--timeouts-as-terminal`` stores a time-limit cut-off as terminal
(``handle_timeout_termination=False``), as SB3 1.0 did when the zoo published its runs;
without it SB3 2.x bootstraps from a cut-off, as ``ddpg_tf`` does.

``--sb3-v1 PYTHON`` runs the software the zoo's published run had instead: Stable-Baselines3
1.0 on gym 0.18.0's task (LunarLanderContinuous-v2), in the environment that
``benchmarks/sb3_v1_env.sh`` makes (``sb3_v1_worker.py`` runs there; no resume).

The runs go through ``ddpg_tf.experiments.runner``: one worker per core, one PyTorch thread each. A run
saves its model, replay buffer and record every ``--save-every`` steps under
``runs/sb3/`` (not committed) and resumes from there when started again; a resumed run
records where it resumed (on Box2D it then parts from the uninterrupted run: the physics
world is new). A finished run is one JSON file in ``benchmarks/results/sb3/``.

    pip install -r benchmarks/requirements-sb3.txt
    python benchmarks/sb3_zoo.py --tasks LunarLanderContinuous --seeds 0 1 2
    python benchmarks/sb3_zoo.py --tasks BipedalWalker --seeds 0 1 --timeouts-as-terminal
    bash benchmarks/sb3_v1_env.sh && python benchmarks/sb3_zoo.py --sb3-v1 .venv-sb3v1/bin/python --seeds 0 1
    python benchmarks/sb3_zoo.py --table    # every DDPG run at the zoo's settings, ours and SB3's, side by side

``--table`` writes ``benchmarks/results/zoo_ddpg.md`` from the finished runs: for each task and
side (ours or SB3, each time-limit handling, SB3 1.0), each seed's mean test return, the
interquartile mean with its 95 % stratified-bootstrap interval and the probability that a run
of the side beats a run of ours with cut-offs bootstrapped (rliable, ``ddpg_tf.analysis.comparison``).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np  # noqa: E402

from ddpg_tf.analysis.evaluation import TEST_SEED_OFFSET  # noqa: E402
from ddpg_tf.callbacks import EVAL_SEED_OFFSET  # noqa: E402
from ddpg_tf.experiments.presets import ZOO_TASKS, preset  # noqa: E402
from ddpg_tf.experiments.runner import run_jobs  # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results" / "sb3"
CHECKPOINTS = Path("runs") / "sb3"
EVAL_EVERY, EVAL_EPISODES = 20, 5  # as published_budgets.py evaluates ours
TERMINAL_TIMEOUTS = "terminal-timeouts"


V1_WORKER = Path(__file__).resolve().parent / "sb3_v1_worker.py"


def run_name(task: str, timeouts_as_terminal: bool, v1: bool = False) -> str:
    if v1:  # SB3 1.0 stores every cut-off as terminal
        return f"sb3v1-ddpg-{task}"
    return f"sb3-ddpg-{task}" + (f"+{TERMINAL_TIMEOUTS}" if timeouts_as_terminal else "")


def sb3_settings(task: str, timeouts_as_terminal: bool) -> dict[str, Any]:
    """SB3's DDPG keyword arguments from our zoo preset for ``task``: one source for both sides."""
    chosen = preset(f"zoo-ddpg-{task}")
    h = chosen.hyperparameters
    if h["actor_lr"] != h["critic_lr"] or h["critic_action_layer"] != 0 or chosen.update_every != "episode":
        raise ValueError(f"{chosen.name} has settings SB3's DDPG cannot take (one learning rate, action at the input)")
    return {"learning_rate": h["actor_lr"], "buffer_size": h["buffer_capacity"],
            "learning_starts": h["learning_starts"], "batch_size": chosen.batch_size, "tau": h["tau"],
            "gamma": h["gamma"], "train_freq": (1, "episode"), "gradient_steps": -1,
            "policy_kwargs": {"net_arch": list(h["hidden_units"])},
            "replay_buffer_kwargs": {"handle_timeout_termination": not timeouts_as_terminal}}  # fmt: skip


def noise_sigma(task: str) -> float:
    """SB3 adds the noise to actions scaled to [-1, 1]: the preset's fraction of the half-range as it is."""
    return preset(f"zoo-ddpg-{task}").noise_fraction


def deterministic_returns(model: Any, env: Any, seeds: range) -> list[float]:
    """One noise-free episode from each seed, to the environment's own time limit."""
    returns = []
    for seed in seeds:
        state, _ = env.reset(seed=seed)
        total, done = 0.0, False
        while not done:
            action, _ = model.predict(state, deterministic=True)
            state, reward, terminated, truncated, _ = env.step(action)
            total += float(reward)
            done = terminated or truncated
        returns.append(total)
    return returns


def run_one(task: str, seed: int, timeouts_as_terminal: bool, total_steps: int | None = None,
            test_episodes: int = 100, save_every: int = 50_000, checkpoints: Path = CHECKPOINTS,
            **changes: Any) -> dict[str, Any]:  # fmt: skip
    """One seed, resumed from its last save if there is one (runs in a worker of ``ddpg_tf.experiments.runner``).

    ``changes`` override SB3 settings (for tests: a small ``learning_starts``, smaller networks).
    """
    import gymnasium as gym
    import stable_baselines3
    import torch
    from machine import CpuShare, cpu_model
    from stable_baselines3 import DDPG
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.noise import NormalActionNoise

    torch.set_num_threads(1)
    chosen = preset(f"zoo-ddpg-{task}")
    steps = int(total_steps or chosen.total_steps)
    settings = {**sb3_settings(task, timeouts_as_terminal), **changes}
    folder = Path(checkpoints) / run_name(task, timeouts_as_terminal) / f"seed{seed}"
    make = lambda: gym.make(chosen.env_id, **chosen.env_kwargs)  # noqa: E731
    env, eval_env = make(), make()
    n_actions = env.action_space.shape[0]
    noise = NormalActionNoise(np.zeros(n_actions), noise_sigma(task) * np.ones(n_actions))
    record: dict[str, Any] = {"train_rewards": [], "curve_steps": [], "evaluations": [], "train_seconds": 0.0,
                              "measure_seconds": 0.0, "resumed_from_steps": []}  # fmt: skip
    if (folder / "record.json").exists():
        record = json.loads((folder / "record.json").read_text())
        model = DDPG.load(folder / "model.zip", env=env, device="cpu")
        model.load_replay_buffer(folder / "replay_buffer.pkl")
        model.action_noise = noise
        record["resumed_from_steps"].append(int(model.num_timesteps))
    else:
        model = DDPG("MlpPolicy", env, action_noise=noise, seed=seed, device="cpu", **settings)

    class Measure(BaseCallback):
        """Training returns, evaluations (their time kept apart) and saves at episode boundaries."""

        def __init__(self) -> None:
            super().__init__()
            self.start = time.perf_counter()
            self.measured = 0.0
            self.next_save = (model.num_timesteps // save_every + 1) * save_every

        def _on_step(self) -> bool:
            for info in self.locals["infos"]:
                if "episode" in info:
                    record["train_rewards"].append(float(info["episode"]["r"]))
                    record["curve_steps"].append(int(self.num_timesteps))
                    if len(record["train_rewards"]) % EVAL_EVERY == 0:
                        begin = time.perf_counter()
                        returns = deterministic_returns(model, eval_env, range(EVAL_SEED_OFFSET + seed,
                                                                               EVAL_SEED_OFFSET + seed + EVAL_EPISODES))
                        record["evaluations"].append({"episode": len(record["train_rewards"]) - 1,
                                                      "steps": int(self.num_timesteps), "returns": returns,
                                                      "mean": float(np.mean(returns))})  # fmt: skip
                        self.measured += time.perf_counter() - begin
            return True

        def _on_rollout_start(self) -> None:  # after the last episode's gradient steps: a clean place to save
            if self.num_timesteps >= self.next_save:
                self.save()
                self.next_save += save_every

        def seconds(self) -> tuple[float, float]:
            return time.perf_counter() - self.start - self.measured, self.measured

        def save(self) -> None:
            trained, measured = self.seconds()
            folder.mkdir(parents=True, exist_ok=True)
            model.save(folder / "model.zip")
            model.save_replay_buffer(folder / "replay_buffer.pkl")
            saved = {**record, "train_seconds": record["train_seconds"] + trained,
                     "measure_seconds": record["measure_seconds"] + measured}  # fmt: skip
            (folder / "record.json").write_text(json.dumps(saved))

    measure = Measure()
    with CpuShare() as used:
        model.learn(steps - model.num_timesteps, callback=measure, reset_num_timesteps=False)
    trained, measured = measure.seconds()
    record["train_seconds"] += trained
    record["measure_seconds"] += measured
    first_test = TEST_SEED_OFFSET + seed
    tests = deterministic_returns(model, eval_env, range(first_test, first_test + test_episodes))
    env.close(), eval_env.close()
    return {"run": run_name(task, timeouts_as_terminal), "preset": chosen.name, "seed": seed,
            "sb3_settings": {**settings, "noise_sigma": noise_sigma(task)},
            "env_id": chosen.env_id, "env_kwargs": dict(chosen.env_kwargs), "total_steps": steps,
            "final_return": float(np.mean(tests)), "test_rewards": tests, **record,
            "machine": {"cpu": cpu_model(), "cores": len(os.sched_getaffinity(0)), "threads": torch.get_num_threads(),
                        "cpu_share": used.share,
                        "stable_baselines3": stable_baselines3.__version__, "torch": torch.__version__,
                        "gymnasium": gym.__version__, "python": platform.python_version()}}  # fmt: skip


def run_v1(task: str, seed: int, python: str, total_steps: int | None = None, test_episodes: int = 100,
           **changes: Any) -> dict[str, Any]:  # fmt: skip
    """One seed of SB3 1.0 on the zoo's own gym task, in the interpreter ``python`` (a worker's core and thread)."""
    return run_v1_worker(v1_job(task, seed, total_steps, test_episodes, **changes), python)


def run_v1_worker(job: dict[str, Any], python: str) -> dict[str, Any]:
    """``sb3_v1_worker.py`` run on ``job`` in the interpreter ``python``; the JSON it writes, read back."""
    import subprocess
    import tempfile

    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "result.json"
        subprocess.run([python, str(V1_WORKER), json.dumps(job), str(out)], check=True)
        return json.loads(out.read_text())


def v1_job(task: str, seed: int, total_steps: int | None = None, test_episodes: int = 100,
           **changes: Any) -> dict[str, Any]:  # fmt: skip
    """What ``sb3_v1_worker.py`` is told: the zoo's gym task and the preset's settings, as SB3 1.0 takes them."""
    from machine import cpu_model

    chosen = preset(f"zoo-ddpg-{task}")
    job = {"run": run_name(task, True, v1=True), "preset": chosen.name, "seed": seed, "env_id": ZOO_TASKS[task][2],
           "settings": {**sb3_settings(task, True), **changes}, "noise_sigma": noise_sigma(task),
           "total_steps": int(total_steps or chosen.total_steps), "test_episodes": test_episodes,
           "eval_every": EVAL_EVERY, "eval_episodes": EVAL_EPISODES, "eval_seed": EVAL_SEED_OFFSET + seed,
           "test_seed": TEST_SEED_OFFSET + seed, "cpu": cpu_model()}  # fmt: skip
    del job["settings"]["replay_buffer_kwargs"]  # SB3 1.0 has no handle_timeout_termination: it always stores done
    return job


PUBLISHED = Path(__file__).resolve().parent / "results" / "published"
TABLE = Path(__file__).resolve().parent / "results" / "zoo_ddpg.md"
REFERENCE_SIDE = "ddpg_tf, cut-offs bootstrapped"


def zoo_ddpg_sides(task: str, published: Path = PUBLISHED, sb3: Path = RESULTS) -> dict[str, list[dict[str, Any]]]:
    """Every finished DDPG run at the zoo's settings on ``task``, by implementation and time-limit handling."""
    ours = [json.loads(path.read_text()) for path in sorted(published.glob(f"zoo-ddpg-{task}*-seed*.json"))]
    theirs = [json.loads(path.read_text()) for path in sorted(sb3.glob("*.json"))]
    terminal = lambda run: bool(run["train_settings"].get("timeouts_as_terminal"))  # noqa: E731
    sides = {REFERENCE_SIDE: [run for run in ours if not terminal(run)],
             "ddpg_tf, cut-offs terminal": [run for run in ours if terminal(run)],
             "SB3 2.9, cut-offs bootstrapped": [run for run in theirs if run["run"] == run_name(task, False)],
             "SB3 2.9, cut-offs terminal": [run for run in theirs if run["run"] == run_name(task, True)],
             "SB3 1.0 on gym 0.18 (terminal)": [run for run in theirs if run["run"] == run_name(task, True, v1=True)]}
    return {side: sorted(found, key=lambda run: run["seed"]) for side, found in sides.items() if found}


def resumed_from(run: dict[str, Any]) -> bool | None:
    """Whether a finished run was resumed from a save; None for runs from before the files recorded it."""
    if "resumed_from_episode" in run:
        return bool(run["resumed_from_episode"])
    if "resumed_from_steps" in run:
        return bool(run["resumed_from_steps"])
    return None


CONTENDED = 0.9  # a run that had less of its core than this shared it with other work


def minutes_label(run: dict[str, Any]) -> str:
    """Training minutes and thread count, and the share of its core where other work took some of it."""
    minutes, threads = f"{run['train_seconds'] / 60:.1f}", run["machine"]["threads"]
    share = run["machine"].get("cpu_share")  # recorded from 23 December 2026 on
    if share is None or share >= CONTENDED:
        return f"{minutes} ({threads})"
    return f"{minutes} ({threads}; contended: {share * 100:.0f} % of its core)"


def table(published: Path = PUBLISHED, sb3: Path = RESULTS) -> str:
    """The Markdown table of ``--table``: one row per task and side, with rliable's statistics against ours."""
    from ddpg_tf.analysis.comparison import iqm, probability_of_improvement, verdict

    lines = ["| task | DDPG at the zoo's settings | runs | each seed's test mean (100 episodes) | IQM [95 % CI] | "
             "P(side > ddpg_tf, bootstrapped) [95 % CI] | what that lets one say | train minutes (threads) | resumed |",
             "|---|---|---:|---|---|---|---|---|---|"]  # fmt: skip
    for task in ("LunarLanderContinuous", "BipedalWalker"):  # where our DDPG falls short of the zoo's
        sides = zoo_ddpg_sides(task, published, sb3)
        if not sides:
            continue
        reference = [float(np.mean(run["test_rewards"])) for run in sides.get(REFERENCE_SIDE, [])]
        for side, found in sides.items():
            means = [float(np.mean(run["test_rewards"])) for run in found]
            each = ", ".join(f"{run['seed']}: {m:.1f}" for run, m in zip(found, means))
            interval = str(iqm(means)) if len(means) > 1 else "(one run)"
            if side == REFERENCE_SIDE or len(means) < 2 or len(reference) < 2:
                improvement, said = "", ""
            else:
                found_interval = probability_of_improvement(means, reference)
                improvement = f"{found_interval.estimate:.2f} [{found_interval.low:.2f}, {found_interval.high:.2f}]"
                said = verdict(side, "ddpg_tf", found_interval, (len(means), len(reference)))
            minutes = ", ".join(minutes_label(run) for run in found)
            resumed = ", ".join(f"seed {run['seed']}" + ("" if resumed_from(run) else " not recorded")
                                for run in found if resumed_from(run) is not False) or "none"
            lines.append(f"| {task} | {side} | {len(means)} | {each} | {interval} | {improvement} | {said} | "
                         f"{minutes} | {resumed} |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tasks", nargs="+", default=["LunarLanderContinuous"],
                        choices=["Pendulum", "LunarLanderContinuous", "BipedalWalker"])  # fmt: skip
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--timeouts-as-terminal", action="store_true",
                        help="handle_timeout_termination=False: SB3 1.0's way, the zoo's published runs")
    parser.add_argument("--total-steps", type=int, default=None, help="default: the zoo's budget for the task")
    parser.add_argument("--test-episodes", type=int, default=100)
    parser.add_argument("--save-every", type=int, default=50_000, help="save model and buffer every N steps")
    parser.add_argument("--workers", type=int, default=None, help="runs side by side (default: one per core)")
    parser.add_argument("--sb3-v1", metavar="PYTHON", default=None,
                        help="run SB3 1.0 on gym 0.18's task with this interpreter (benchmarks/sb3_v1_env.sh)")
    parser.add_argument("--results", type=Path, default=RESULTS)
    parser.add_argument("--table", action="store_true", help=f"only write {TABLE.name} from the finished runs")
    args = parser.parse_args()
    if args.table:
        TABLE.write_text(table(sb3=args.results))
        print(TABLE.read_text(), end="")
        return
    terminal, v1 = args.timeouts_as_terminal, args.sb3_v1 is not None
    if v1:
        jobs = [{"task": task, "seed": seed, "python": args.sb3_v1, "total_steps": args.total_steps,
                 "test_episodes": args.test_episodes} for seed in args.seeds for task in args.tasks]  # fmt: skip
    else:
        jobs = [{"task": task, "seed": seed, "timeouts_as_terminal": terminal, "total_steps": args.total_steps,
                 "test_episodes": args.test_episodes, "save_every": args.save_every}
                for seed in args.seeds for task in args.tasks]  # fmt: skip
    jobs = [job for job in jobs
            if not (args.results / f"{run_name(job['task'], terminal, v1)}-seed{job['seed']}.json").exists()]
    args.results.mkdir(parents=True, exist_ok=True)

    def save(i: int, outcome: dict[str, Any]) -> None:
        (args.results / f"{outcome['run']}-seed{outcome['seed']}.json").write_text(json.dumps(outcome))
        print(f"{outcome['run']} seed {outcome['seed']}: test mean {outcome['final_return']:.1f} "
              f"({outcome['train_seconds'] / 60:.1f} min)", flush=True)  # fmt: skip

    print(f"{len(jobs)} runs to do on {args.workers or len(os.sched_getaffinity(0))} workers", flush=True)
    run_jobs(run_v1 if v1 else run_one, jobs, workers=args.workers, threads=1, on_result=save)


if __name__ == "__main__":
    main()
