"""Train a fresh agent, then test it without noise on start states it never trained on.

One function for every comparison in the package and its benchmarks (the sweep, the
results across environments), so that they all measure the same thing the same way.
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from ddpg_tf.callbacks import EVAL_SEED_OFFSET, Callback

TEST_SEED_OFFSET = 10_000  # test episodes start from environment seeds 10_000 + seed onwards


class Timed(Callback):
    """Another callback, with the seconds it takes kept apart, so that a run's training time excludes it."""

    def __init__(self, callback: Callback) -> None:
        self.callback, self.seconds = callback, 0.0

    def on_episode_end(self, episode: int, reward: float, info: dict[str, Any]) -> None:
        start = time.perf_counter()
        self.callback.on_episode_end(episode, reward, info)
        self.seconds += time.perf_counter() - start

    def on_train_end(self, interrupted: bool) -> None:
        self.callback.on_train_end(interrupted)


class RunState(Callback):
    """What ``train_and_test`` measured in the sittings before a resume, kept beside the checkpoint.

    Written after every episode (``recorder``); read back cut to the checkpoint's episodes,
    since the checkpoint is written every few episodes and a resumed run restarts from it.
    """

    FILE = "run_state.json"

    def __init__(self, folder: str | os.PathLike) -> None:
        self.path = os.path.join(folder, self.FILE)
        self.curve_steps: list[int] = []
        self.evaluations: list[dict[str, Any]] = []
        self.probes: list[dict[str, Any]] = []
        self.train_seconds: list[float] = []  # cumulative, after each episode
        self.measure_seconds: list[float] = []
        progress = os.path.join(folder, "latest", "progress.json")
        if os.path.exists(progress) and os.path.exists(self.path):
            with open(progress) as file:
                episodes = len(json.load(file)["rewards"])
            with open(self.path) as file:
                state = json.load(file)
            self.curve_steps = state["curve_steps"][:episodes]
            self.evaluations = [record for record in state["evaluations"] if record["episode"] < episodes]
            self.probes = [record for record in state["probes"] if record["episode"] < episodes]
            self.train_seconds = state["train_seconds"][:episodes]
            self.measure_seconds = state["measure_seconds"][:episodes]

    def seconds_before(self) -> tuple[float, float]:
        """Training and measuring seconds of the earlier sittings, up to the checkpoint."""
        return (self.train_seconds[-1], self.measure_seconds[-1]) if self.train_seconds else (0.0, 0.0)

    def recorder(self, curve_steps: list[int], evaluation: Any, probe: Any, measurements: list[Callback]) -> Callback:
        """The callback that writes the state after each episode (put it after the measurements)."""
        state, start = self, time.perf_counter()
        trained_before, measured_before = self.seconds_before()

        class Recorder(Callback):
            def on_episode_end(self, episode: int, reward: float, info: dict[str, Any]) -> None:
                measured = sum(m.seconds for m in measurements if isinstance(m, Timed))
                state.train_seconds.append(trained_before + time.perf_counter() - start - measured)
                state.measure_seconds.append(measured_before + measured)
                record = {"curve_steps": curve_steps, "train_seconds": state.train_seconds,
                          "measure_seconds": state.measure_seconds,
                          "evaluations": evaluation.records if evaluation is not None else [],
                          "probes": probe.records if probe is not None else []}  # fmt: skip
                os.makedirs(os.path.dirname(state.path), exist_ok=True)
                with open(state.path + ".tmp", "w") as file:
                    json.dump(record, file)
                os.replace(state.path + ".tmp", state.path)

        return Recorder()


def train_and_test(
    env_id: str,
    seed: int,
    *,
    hyperparameters: Mapping[str, Any] | None = None,
    env_kwargs: Mapping[str, Any] | None = None,
    episodes: int | None = None,
    max_total_steps: int | None = None,
    warmup_steps: int = 0,
    test_episodes: int = 5,
    update_every: int = 50,
    batch_size: int = 64,
    eval_every: int | None = None,
    eval_episodes: int = 5,
    probe_every: int | None = None,
    probe_seeds: Sequence[int] = range(60_000, 60_005),
    probe_horizon: int = 1000,
    fast: bool = True,
    checkpoint_dir: str | os.PathLike | None = None,
    checkpoint_every: int = 10,
    timeouts_as_terminal: bool = False,
    agent_type: type | None = None,
) -> dict[str, Any]:
    """Train ``make_agent(env, fast, seed=seed, **hyperparameters)``, then test it.

    :param env_id: a gymnasium id, made with ``env_kwargs``; episodes run to its own time limit.
    :param seed: seeds the agent and the training environment.
    :param hyperparameters: the agent's keyword arguments (the rest keep their defaults; they choose its class).
    :param episodes: training episodes; ``None`` with ``max_total_steps`` means as many as the budget takes.
    :param max_total_steps: stop after the episode in which this many environment steps were taken.
    :param warmup_steps: uniformly random actions for the first steps.
    :param test_episodes: noise-free episodes from environment seeds ``10_000 + seed`` onwards.
    :param update_every: gradient steps per compiled call, one per environment step on average.
    :param batch_size: transitions per gradient step.
    :param eval_every: every this many training episodes, ``eval_episodes`` noise-free
        episodes from seeds ``50_000 + seed`` onwards (``training.Evaluation``); ``None``: none.
    :param probe_every: every this many training episodes, the critic's bias from the
        start states of ``probe_seeds`` (``bias.BiasProbe``, rollouts of ``probe_horizon``
        steps); ``None``: none.
    :param fast: train the ``ddpg_tf.fast`` twin of the agent (same updates, faster).
    :param checkpoint_dir: checkpoint the run there every ``checkpoint_every`` episodes and
        resume from it when called again (``train(..., resume=True)``); the curve, times and
        records of the earlier sittings are kept beside it in ``run_state.json``.
    :param timeouts_as_terminal: ``train``'s option: store time-limit cut-offs as terminal.
    :param agent_type: your own agent class (``make_agent``'s), importable by name when the run
        goes to a worker process.
    :return: ``final_return`` (mean test return), ``test_rewards``, ``train_rewards``,
        ``curve_steps`` (environment steps after each training episode), ``train_seconds``
        (the run without its evaluations and probes), ``evaluations`` and ``probes`` (their
        records, empty when off), ``measure_seconds`` (the time they took) and
        ``resumed_from_episode`` (the checkpoint's episode count a resumed run started from, else 0).
    """
    import gymnasium as gym

    from ddpg_tf.algorithms.factory import make_agent
    from ddpg_tf.analysis.bias import BiasProbe
    from ddpg_tf.callbacks import Evaluation
    from ddpg_tf.episodes import test_agent
    from ddpg_tf.training import train

    if episodes is None and max_total_steps is None:
        raise ValueError("give a budget: episodes, max_total_steps or both")
    env_kwargs = dict(env_kwargs or {})
    env = gym.make(env_id, **env_kwargs)
    agent = make_agent(env, fast, agent_type, seed=seed, **dict(hyperparameters or {}))
    curve_steps: list[int] = []

    def remember_steps(episode: int, reward: float, info: dict[str, Any]) -> None:
        curve_steps.append(int(info["steps"]))

    # Both measurements run on environments of their own and draw on none of the run's
    # random streams, so the training run is the same with or without them.
    evaluation = probe = None
    measurements: list[Timed] = []
    if eval_every is not None:
        evaluation = Evaluation(agent, gym.make(env_id, **env_kwargs), eval_every, eval_episodes,
                                EVAL_SEED_OFFSET + seed)  # fmt: skip
        measurements.append(Timed(evaluation))
    if probe_every is not None:
        probe = BiasProbe(agent, env_id, probe_every, probe_seeds, probe_horizon, env_kwargs)
        measurements.append(Timed(probe))
    earlier = RunState(checkpoint_dir) if checkpoint_dir is not None else None
    trained_before, measured_before = earlier.seconds_before() if earlier is not None else (0.0, 0.0)
    resumed_from = len(earlier.curve_steps) if earlier is not None else 0
    if earlier is not None:  # a resumed run: what its earlier sittings measured, up to its checkpoint
        curve_steps[:] = earlier.curve_steps
        if evaluation is not None:
            evaluation.records[:] = earlier.evaluations
        if probe is not None:
            probe.records[:] = earlier.probes
        measurements.append(earlier.recorder(curve_steps, evaluation, probe, measurements))
    start = time.perf_counter()
    history = train(agent, env, 10**9 if episodes is None else episodes, batch_size=batch_size, seed=seed,
                    update_every=update_every, warmup_steps=warmup_steps, max_total_steps=max_total_steps,
                    on_episode_end=remember_steps, callbacks=measurements, verbose=False,
                    checkpoint_dir=checkpoint_dir, checkpoint_every=checkpoint_every,
                    resume=checkpoint_dir is not None, timeouts_as_terminal=timeouts_as_terminal)  # fmt: skip
    measure_seconds = sum(m.seconds for m in measurements if isinstance(m, Timed))
    seconds = time.perf_counter() - start - measure_seconds
    seconds, measure_seconds = seconds + trained_before, measure_seconds + measured_before
    tests = test_agent(agent, env, test_episodes, seed=TEST_SEED_OFFSET + seed, verbose=False)
    env.close()
    if evaluation is not None:
        evaluation.env.close()
    final = float(np.mean(tests))
    if not np.isfinite(final):
        raise ValueError(f"the test return is {final} for {dict(hyperparameters or {})}, seed {seed}")
    return {"final_return": final, "test_rewards": tests, "train_rewards": list(history), "curve_steps": curve_steps,
            "train_seconds": seconds, "evaluations": evaluation.records if evaluation is not None else [],
            "probes": probe.records if probe is not None else [], "measure_seconds": measure_seconds,
            "resumed_from_episode": resumed_from}  # fmt: skip
