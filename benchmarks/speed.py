"""Speed and memory of ``ddpg_tf`` against the tutorial's eager original and Stable-Baselines3.

Timings on shared machines are noisy, so the settings are timed in turn, a few rounds
each (the best round is kept, every round stored), and reported as ratios within the run.
Each measurement starts after a warm-up (compilation, a buffer that already holds a
batch), so it counts steady training steps, the ones that make up a 200-episode run.

    python benchmarks/speed.py
    python benchmarks/speed.py --sb3 --time-to-learn --scaling --rounds 5 --json benchmarks/results/speed.json

(the second makes the stored run, ``benchmarks/results/speed.txt``; its run time is there).
Each setting is timed for the fast agent (``ddpg_tf.fast``, the command line's default)
with the tutorial's arithmetic and with ``split_action_gradient=True``, and for the
readable ``DDPGAgent`` that gives the same numbers.

``--sb3`` adds Stable-Baselines3's DDPG (``pip install -r benchmarks/requirements-sb3.txt``),
timed in a process of its own, in turn with ours; ``--time-to-learn`` the seconds until
each learns Pendulum (each run in a fresh process, compilation included); ``--scaling``
the rates for bigger batches and another network, beside the floor their arithmetic sets.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
import tracemalloc
from collections import deque
from collections.abc import Callable
from pathlib import Path
from typing import Any

os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "2")

import gymnasium as gym  # noqa: E402
import numpy as np  # noqa: E402
import tensorflow as tf  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from filled_agent import filled_agent  # noqa: E402
from machine import cpu_model  # noqa: E402
from step_breakdown import arithmetic, matmul_rate  # noqa: E402
from tutorial_reference import ReferenceAgent, reference_train  # noqa: E402

from ddpg_tf import ReplayBuffer, make_agent, train  # noqa: E402
from ddpg_tf.callbacks import Callback  # noqa: E402


def reference_steps_per_second(episodes: int) -> float:
    env = gym.make("Pendulum-v1")
    agent = ReferenceAgent(3, 1, 2.0)
    reference_train(agent, env, 1)  # warm-up: the buffer fills past one batch
    start = time.perf_counter()
    history = reference_train(agent, env, episodes)
    return len(history) * 200 / (time.perf_counter() - start)


class DDPGTFRun:
    """A warmed-up ``ddpg_tf`` training run on Pendulum, timed a few episodes at a time.

    ``core=True`` trains the readable ``DDPGAgent``; otherwise its fast twin (``ddpg_tf.fast``).
    ``split_action_gradient``: the fast agent's option of that name (off: the tutorial's arithmetic).
    """

    def __init__(self, update_every: int = 1, hidden_units: tuple[int, ...] = (400, 300), batch_size: int = 64,
                 core: bool = False, split_action_gradient: bool = False) -> None:  # fmt: skip
        self.env = gym.make("Pendulum-v1")
        self.agent = make_agent(self.env, fast=not core, seed=0, hidden_units=hidden_units,
                                split_action_gradient=split_action_gradient)  # fmt: skip
        self.update_every, self.batch_size = update_every, batch_size
        # warm-up and compilation: until the buffer holds a batch and the updates have begun
        self._train(warmup_episodes(batch_size), seed=0)

    def steps_per_second(self, episodes: int) -> float:
        start = time.perf_counter()
        history = self._train(episodes)
        return len(history) * 200 / (time.perf_counter() - start)

    def _train(self, episodes: int, seed: int | None = None) -> Any:
        return train(self.agent, self.env, episodes, seed=seed, update_every=self.update_every,
                     batch_size=self.batch_size, verbose=False)  # fmt: skip


class SB3Run:
    """Stable-Baselines3's DDPG on Pendulum, warmed up the same way, timed a few episodes at a time."""

    def __init__(self, hidden_units: tuple[int, ...] = (400, 300), batch_size: int = 64) -> None:
        self.model = sb3_model(0, hidden_units, batch_size)
        self.model.learn(warmup_episodes(batch_size) * 200)

    def steps_per_second(self, episodes: int) -> float:
        start = time.perf_counter()
        self.model.learn(episodes * 200, reset_num_timesteps=False)
        return episodes * 200 / (time.perf_counter() - start)


class SB3Process:
    """``SB3Run`` in a process of its own, timed round by round over a pipe.

    PyTorch and TensorFlow then share no process (no thread pools, allocator or garbage
    collector in common), so neither library's numbers carry the other's costs.
    """

    def __init__(self, hidden_units: tuple[int, ...] = (400, 300), batch_size: int = 64) -> None:
        spec = json.dumps({"hidden_units": list(hidden_units), "batch_size": batch_size})
        self.command = [sys.executable, __file__, "--sb3-child", spec]
        self.child = subprocess.Popen(self.command, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                      stderr=subprocess.DEVNULL, text=True)  # fmt: skip
        self._answer()  # "ready" once warmed up

    def steps_per_second(self, episodes: int) -> float:
        assert self.child.stdin is not None
        self.child.stdin.write(f"{episodes}\n")
        self.child.stdin.flush()
        return float(self._answer())

    def _answer(self) -> str:
        assert self.child.stdout is not None
        line = self.child.stdout.readline()
        if not line:
            raise RuntimeError(f"the Stable-Baselines3 process ended; run {' '.join(self.command)!r} to see why")
        return line.strip()

    def close(self) -> None:
        if self.child.stdin is not None:
            self.child.stdin.close()
        self.child.wait()


def sb3_child(spec: str) -> None:
    """The other end of ``SB3Process``: warm up, then one timed round per line read."""
    settings = json.loads(spec)
    run = SB3Run(tuple(settings["hidden_units"]), settings["batch_size"])
    print("ready", flush=True)
    for line in sys.stdin:
        print(run.steps_per_second(int(line)), flush=True)


def interleaved(measurements: dict[str, Callable[[], float]], rounds: int, best: Callable = max) -> dict[str, Any]:
    """Each measurement once per round, in turn, so that the machine's drift falls on all of them alike.

    Each round starts one measurement later than the one before, so none is always first
    (in ``update_variants.py`` a fixed order made the first one look slower).
    ``best`` picks the least disturbed round (``max`` for rates, ``min`` for times).
    """
    names = list(measurements)
    samples: dict[str, list[float]] = {name: [] for name in names}
    for round_index in range(rounds):
        start = round_index % len(names)
        for name in names[start:] + names[:start]:
            samples[name].append(measurements[name]())
    return {name: {"best": best(values), "rounds": values} for name, values in samples.items()}


def warmup_episodes(batch_size: int) -> int:
    """Untimed Pendulum episodes (200 steps) after which a buffer holds a batch and updates have run."""
    return batch_size // 200 + 1


def sb3_model(seed: int = 0, hidden_units: tuple[int, ...] = (400, 300), batch_size: int = 64) -> Any:
    """Stable-Baselines3's DDPG (PyTorch) with the tutorial's settings; needs requirements-sb3.txt.

    One learning rate for both networks (SB3 has one; the tutorial's actor uses 1e-3),
    updates from the 64th step on, one gradient step per environment step, as ours.
    """
    from stable_baselines3 import DDPG
    from stable_baselines3.common.noise import NormalActionNoise

    return DDPG("MlpPolicy", gym.make("Pendulum-v1"), learning_rate=1e-3, buffer_size=100000,
                learning_starts=64, batch_size=batch_size, tau=0.005, gamma=0.99, train_freq=1, gradient_steps=1,
                action_noise=NormalActionNoise(np.zeros(1), 0.2 * np.ones(1)),
                policy_kwargs={"net_arch": list(hidden_units)}, seed=seed, device="cpu")  # fmt: skip


class _Learned(Exception):
    """Raised by ``StopWhenLearned`` to end a run early."""


class StopWhenLearned(Callback):
    """Ends ``train`` once the average return of the last ``window`` episodes reaches ``threshold``."""

    def __init__(self, start: float, threshold: float, window: int) -> None:
        self.start, self.threshold, self.window = start, threshold, window
        self.seconds: float | None = None
        self.episodes: int | None = None

    def on_episode_end(self, episode: int, reward: float, info: dict[str, Any]) -> None:
        rewards = info["rewards"]
        if len(rewards) >= self.window and np.mean(rewards[-self.window:]) >= self.threshold:
            self.seconds, self.episodes = time.perf_counter() - self.start, len(rewards)
            raise _Learned


# Our learners in the time-to-learn table: (update_every, split_action_gradient, core).
OUR_LEARNERS = {"ddpg_tf": (1, False, False), "ddpg_tf_update_every_50": (50, False, False),
                "ddpg_tf_split": (1, True, False), "ddpg_tf_update_every_50_split": (50, True, False),
                "ddpg_tf_core": (1, False, True)}  # fmt: skip


def seconds_to_learn(learner: str, seed: int, threshold: float = -200.0, window: int = 10,
                     max_episodes: int = 150) -> dict[str, Any]:
    """Seconds from building the agent (compilation included) until the ``window``-episode average
    training return first reaches ``threshold`` on Pendulum; ``None`` if not within ``max_episodes``."""
    start = time.perf_counter()
    if learner == "sb3":
        from stable_baselines3.common.callbacks import BaseCallback

        returns: list[float] = []
        result: dict[str, Any] = {"seconds": None, "episodes": None}

        class Stop(BaseCallback):
            def _on_step(self) -> bool:
                for info in self.locals["infos"]:
                    if "episode" in info:  # SB3's Monitor wrapper reports each finished episode
                        returns.append(float(info["episode"]["r"]))
                        if len(returns) >= window and np.mean(returns[-window:]) >= threshold:
                            result.update(seconds=time.perf_counter() - start, episodes=len(returns))
                            return False
                return True

        sb3_model(seed).learn(max_episodes * 200, callback=Stop())
        return result
    update_every, split, core = OUR_LEARNERS[learner]
    env = gym.make("Pendulum-v1")
    stop = StopWhenLearned(start, threshold, window)
    try:
        agent = make_agent(env, fast=not core, seed=seed, split_action_gradient=split)
        train(agent, env, max_episodes, seed=seed, update_every=update_every, verbose=False, callbacks=[stop])
    except _Learned:
        pass
    return {"seconds": stop.seconds, "episodes": stop.episodes}


def time_to_learn_table(learners: list[str], seeds: list[int]) -> dict[str, list[dict[str, Any]]]:
    """``seconds_to_learn`` for each learner and seed, each in a fresh process (so each pays its compilation)."""
    table: dict[str, list[dict[str, Any]]] = {}
    for learner in learners:
        table[learner] = []
        for seed in seeds:
            output = subprocess.run([sys.executable, __file__, "--one-time-to-learn", learner, str(seed)],
                                    check=True, capture_output=True, text=True).stdout  # fmt: skip
            table[learner].append({"seed": seed, **json.loads(output.strip().splitlines()[-1])})
            row = table[learner][-1]
            shown = "not within 150 episodes" if row["seconds"] is None else \
                f"{row['seconds']:6.1f} s ({row['episodes']} episodes)"
            print(f"  time to learn, {learner:30s} seed {seed}: {shown}", flush=True)
    return table


def scaling_table(episodes: int, rounds: int, with_sb3: bool) -> list[dict[str, Any]]:
    """Env steps/s at the tutorial's rhythm for bigger batches and another network, with each one's floor.

    The floor is the dense layers' arithmetic of one gradient step at the rate XLA reaches
    on that step's largest matrix product here, measured just before: no update can be
    faster than that on these cores (acting and the environment come on top).
    """
    rows = []
    for hidden in ((400, 300), (256, 256)):
        for batch in (64, 256, 1024):
            flops = sum(arithmetic(batch, 3, 1, hidden).values())
            split_flops = sum(arithmetic(batch, 3, 1, hidden, split_action_gradient=True).values())
            rate = matmul_rate(batch, hidden[0], hidden[1], steps=50, repeats=3)
            runs = {"ddpg_tf": DDPGTFRun(1, hidden, batch).steps_per_second,
                    "ddpg_tf_split": DDPGTFRun(1, hidden, batch, split_action_gradient=True).steps_per_second}
            sb3_process = SB3Process(hidden, batch) if with_sb3 else None
            if sb3_process is not None:
                runs["sb3"] = sb3_process.steps_per_second
            timed = interleaved({name: (lambda run=run: run(episodes)) for name, run in runs.items()}, rounds)
            if sb3_process is not None:
                sb3_process.close()
            row = {"hidden_units": list(hidden), "batch_size": batch, "mflop_per_step": flops / 1e6,
                   "matmul_gflops": rate / 1e9, "floor_steps_per_s": rate / flops,
                   "split_mflop_per_step": split_flops / 1e6, "split_floor_steps_per_s": rate / split_flops,
                   **{f"{name}_steps_per_s": timed[name]["best"] for name in runs},
                   "rounds": {name: timed[name]["rounds"] for name in runs}}  # fmt: skip
            rows.append(row)
            ours, split = row["ddpg_tf_steps_per_s"], row["ddpg_tf_split_steps_per_s"]
            sb3 = f", SB3 {row['sb3_steps_per_s']:6.1f} ({ours / row['sb3_steps_per_s']:.2f}x)" if with_sb3 else ""
            print(f"  {hidden[0]}-{hidden[1]}, batch {batch:4d}: {flops / 1e6:6.0f} MFLOP/step, floor "
                  f"{row['floor_steps_per_s']:6.1f} steps/s; ddpg_tf {ours:6.1f} "
                  f"({ours / row['floor_steps_per_s']:.0%} of the floor), split {split:6.1f} "
                  f"({split / row['split_floor_steps_per_s']:.0%} of its {split_flops / 1e6:.0f} MFLOP floor){sb3}",
                  flush=True)  # fmt: skip
    return rows


class GradientSteps:
    """An agent with a filled buffer whose ``update`` calls are timed, at batch 64.

    A fast agent's single-step ``update`` also computes the next action (the tutorial's
    rhythm in one call); ``update_and_act_ms`` times that with the ``get_action`` that uses it.
    """

    def __init__(self, jit_compile: bool = True, split_action_gradient: bool = False, core: bool = False) -> None:
        self.agent = filled_agent(seed=0, jit_compile=jit_compile, fast=not core,
                                  split_action_gradient=split_action_gradient)  # fmt: skip
        self.state = np.zeros(3, np.float32)
        self.agent.update(64), self.agent.update(64, steps=50), self.update_and_act_ms(1)  # compile

    def step_ms(self, num_updates: int, steps: int = 1000) -> float:
        """Mean time of one gradient step when ``num_updates`` share an ``update`` call (no action computed)."""
        calls, buffer = max(1, steps // num_updates), self.agent.buffer
        newest = getattr(buffer, "newest_next_state", None)
        buffer.newest_next_state = None  # a fast agent's single step then computes no next action
        start = time.perf_counter()
        for _ in range(calls):
            self.agent.update(64, steps=num_updates)
        seconds = time.perf_counter() - start
        buffer.newest_next_state = newest
        return seconds / (calls * num_updates) * 1e3

    def update_and_act_ms(self, calls: int = 1000) -> float:
        """Mean time of one ``update(64)`` and the ``get_action`` after it: the tutorial's rhythm per env step."""
        buffer, state = self.agent.buffer, self.state
        start = time.perf_counter()
        for _ in range(calls):
            buffer.add(state, [0.0], -1.0, state, False)  # the newest transition's next state is acted on
            self.agent.update(64)
            self.agent.get_action(state)
        return (time.perf_counter() - start) / calls * 1e3


def gradient_step_ms(num_updates: int, steps: int = 1000, repeats: int = 1, jit_compile: bool = True) -> float:
    """Mean time of one gradient step at batch 64 when ``num_updates`` share a call.

    About ``steps`` steps are timed, ``repeats`` times; the best (least disturbed) is kept.
    """
    timer = GradientSteps(jit_compile)
    return min(timer.step_ms(num_updates, steps) for _ in range(repeats))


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
    parser.add_argument("--episodes", type=int, default=4, help="timed episodes of each setting per round")
    parser.add_argument("--rounds", type=int, default=3, help="rounds of the settings in turn; the best is kept")
    parser.add_argument("--json", type=Path, help="also write the results to this file")
    parser.add_argument("--sb3", action="store_true", help="also time Stable-Baselines3's DDPG (optional extra)")
    parser.add_argument("--time-to-learn", action="store_true", help="seconds until Pendulum is learned, seeds 0-2")
    parser.add_argument("--scaling", action="store_true", help="batch 64/256/1024 and 400-300/256-256 networks")
    parser.add_argument("--one-time-to-learn", nargs=2, metavar=("LEARNER", "SEED"), help=argparse.SUPPRESS)
    parser.add_argument("--sb3-child", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.sb3_child:  # SB3Process's child
        sb3_child(args.sb3_child)
        return
    if args.one_time_to_learn:  # a child process of --time-to-learn
        learner, seed = args.one_time_to_learn
        print(json.dumps(seconds_to_learn(learner, int(seed))))
        return

    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, {cpu_model()}, TensorFlow {tf.__version__}",
          flush=True)  # fmt: skip
    print(f"each setting {args.rounds} times in turn, {args.episodes} episodes each; the best round is kept",
          flush=True)  # fmt: skip
    reference = reference_steps_per_second(args.reference_episodes)
    original = "tutorial's eager original"
    print(f"{original:47s}{reference:7.1f} env steps/s  (1.0x)", flush=True)
    results: dict[str, Any] = {"reference_steps_per_s": reference, "rounds": args.rounds, "episodes": args.episodes}
    runs = {"update_every_1": DDPGTFRun(1).steps_per_second,
            "core_update_every_1": DDPGTFRun(1, core=True).steps_per_second,
            "update_every_50": DDPGTFRun(50).steps_per_second,
            "core_update_every_50": DDPGTFRun(50, core=True).steps_per_second,
            "update_every_1_split": DDPGTFRun(1, split_action_gradient=True).steps_per_second,
            "update_every_50_split": DDPGTFRun(50, split_action_gradient=True).steps_per_second}  # fmt: skip
    sb3_process = SB3Process() if args.sb3 else None
    if sb3_process is not None:
        runs["sb3"] = sb3_process.steps_per_second
    rates = interleaved({name: (lambda run=run: run(args.episodes)) for name, run in runs.items()}, args.rounds)
    if sb3_process is not None:
        sb3_process.close()
    labels = {"update_every_1": "FastDDPGAgent (update_every=1)",
              "core_update_every_1": "DDPGAgent, the readable core (update_every=1)",
              "update_every_50": "FastDDPGAgent update_every=50",
              "core_update_every_50": "DDPGAgent update_every=50",
              "update_every_1_split": "FastDDPGAgent, split_action_gradient",
              "update_every_50_split": "FastDDPGAgent update_every=50, split",
              "sb3": "Stable-Baselines3 DDPG (PyTorch)"}  # fmt: skip
    for name, timed in rates.items():
        rate = timed["best"]
        results[f"{name}_steps_per_s"], results[f"{name}_speedup"] = rate, rate / reference
        results[f"{name}_rounds"] = timed["rounds"]
        print(f"{labels[name]:47s}{rate:7.1f} env steps/s  ({rate / reference:.1f}x)", flush=True)

    timers = {"": GradientSteps(), "_split": GradientSteps(split_action_gradient=True),
              "_core": GradientSteps(core=True)}  # fmt: skip
    measurements = {}
    for suffix, timer in timers.items():
        measurements.update({f"1{suffix}": lambda timer=timer: timer.step_ms(1),
                             f"50{suffix}": lambda timer=timer: timer.step_ms(50),
                             f"update_and_act{suffix}": timer.update_and_act_ms})  # fmt: skip
    calls = interleaved(measurements, args.rounds, best=min)
    for suffix, label in (("", " (FastDDPGAgent)"), ("_split", " (FastDDPGAgent, split_action_gradient)"),
                          ("_core", " (DDPGAgent)")):  # fmt: skip
        for n in ("1", "50"):
            results[f"gradient_step_ms_{n}_per_call{suffix}"] = calls[f"{n}{suffix}"]["best"]
            results[f"gradient_step_ms_{n}_per_call{suffix}_rounds"] = calls[f"{n}{suffix}"]["rounds"]
            print(f"one gradient step at batch 64, {n:>2s} per call{label}: {calls[f'{n}{suffix}']['best']:.2f} ms",
                  flush=True)  # fmt: skip
        results[f"update_and_act_ms{suffix}"] = calls[f"update_and_act{suffix}"]["best"]
        print(f"one update and the next action{label}: {calls[f'update_and_act{suffix}']['best']:.2f} ms", flush=True)
    for n in (1, 50):
        core, fast = results[f"core_update_every_{n}_steps_per_s"], results[f"update_every_{n}_steps_per_s"]
        results[f"core_vs_fast_update_every_{n}"] = core / fast
        print(f"DDPGAgent against FastDDPGAgent, update_every={n}: {core / fast:.2f} of its env steps/s "
              f"({1 - core / fast:.0%} slower)", flush=True)  # fmt: skip
    if args.sb3:
        sb3 = results["sb3_steps_per_s"]
        for prefix, suffix, label in (("", "", "FastDDPGAgent"), ("", "_split", "FastDDPGAgent, split_action_gradient"),
                                      ("core_", "", "DDPGAgent")):  # fmt: skip
            for n in (1, 50):
                ratio = results[f"{prefix}update_every_{n}{suffix}_steps_per_s"] / sb3
                results[f"{prefix}update_every_{n}{suffix}_vs_sb3"] = ratio
                print(f"{label}, update_every={n:2d}: {ratio:.2f}x SB3's env steps/s", flush=True)
    if args.time_to_learn:
        learners = list(OUR_LEARNERS) + (["sb3"] if args.sb3 else [])
        results["time_to_learn"] = time_to_learn_table(learners, [0, 1, 2])
    if args.scaling:
        results["scaling"] = scaling_table(2, 2, args.sb3)
    deque_bytes, ring_bytes = bytes_per_transition()
    results.update(deque_bytes_per_transition=deque_bytes, ring_bytes_per_transition=ring_bytes)
    print(f"memory per Pendulum transition: deque of tuples {deque_bytes:.0f} B, "
          f"ring buffer {ring_bytes:.0f} B ({deque_bytes / ring_bytes:.0f}x less)")  # fmt: skip
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        results["machine"] = f"{platform.machine()}, {os.cpu_count()} cores, {cpu_model()}"
        args.json.write_text(json.dumps(results, indent=2) + "\n")


if __name__ == "__main__":
    main()
