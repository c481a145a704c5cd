"""What ``train`` calls after each episode: progress lines, evaluations, checkpoints, TensorBoard.

The training loop itself stays the tutorial's; everything else a run may want is a
callback with two hooks (the shape of Stable-Baselines3's ``common/callbacks.py``, reduced
to episodes). ``train``'s shortcuts (``eval_every``, ``checkpoint_dir``, ``logdir``,
``on_episode_end``) build them through ``standard_callbacks``; pass your own in
``train(..., callbacks=[...])``.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from ddpg_tf.agent import DDPGAgent
from ddpg_tf.checkpoints import load_checkpoint, save_checkpoint
from ddpg_tf.episodes import test_agent
from ddpg_tf.progress import ProgressBar, progress_bar_wanted

EpisodeCallback = Callable[[int, float, dict[str, Any]], None]
EVAL_SEED_OFFSET = 50_000  # evaluation episodes start from seeds 50_000 + seed: apart from training and tests


class Callback:
    """Something ``train`` calls back: after each episode, and once when the run ends.

    The tutorial's progress lines, the progress bar, TensorBoard logging,
    checkpointing and ``on_episode_end`` are all callbacks of this shape; pass your
    own in ``train(..., callbacks=[...])``. ``info`` holds ``steps`` (environment steps
    so far), ``critic_loss`` and ``actor_loss`` (the last update's, ``None`` before
    the first) and ``rewards`` (every finished episode's return, this one included).
    """

    def on_episode_end(self, episode: int, reward: float, info: dict[str, Any]) -> None:
        """After each episode (``episode`` counts from 0, across a resumed run)."""

    def on_train_end(self, interrupted: bool) -> None:
        """Once at the end, also after Ctrl-C (``interrupted=True``) or an error."""


class EpisodeFunction(Callback):
    """A plain ``function(episode, reward, info)`` as a callback (``train(on_episode_end=...)``)."""

    def __init__(self, function: EpisodeCallback) -> None:
        self.function = function

    def on_episode_end(self, episode: int, reward: float, info: dict[str, Any]) -> None:
        self.function(episode, reward, info)


class ProgressLines(Callback):
    """The tutorial's line every ``every`` episodes: ``Episode 10, Avg Reward: ...`` (last ``every``)."""

    def __init__(self, every: int = 10) -> None:
        self.every = every

    def on_episode_end(self, episode: int, reward: float, info: dict[str, Any]) -> None:
        if episode % self.every == 0:
            print(f"Episode {episode}, Avg Reward: {np.mean(info['rewards'][-self.every :]):.2f}", flush=True)


class ProgressBarCallback(Callback):
    """A progress bar on stderr with the running average return (see ``ddpg_tf.progress``)."""

    def __init__(self, num_episodes: int, done: int, window: int) -> None:
        self.bar = ProgressBar(num_episodes, done, window)

    def on_episode_end(self, episode: int, reward: float, info: dict[str, Any]) -> None:
        self.bar.update(info["rewards"], info["steps"])

    def on_train_end(self, interrupted: bool) -> None:
        self.bar.close()


class Evaluation(Callback):
    """Noise-free test episodes every ``every`` training episodes: what the policy itself scores.

    The training curve is the return of noisy episodes; this is the curve Spinning Up
    logs each epoch and Stable-Baselines3's ``EvalCallback`` records. It runs on an
    environment of its own, from the same start states each time (``seed``, ``seed + 1``,
    ...), so one evaluation compares with the next, and it takes nothing from the
    training run's random streams: the training returns stay exactly as without it.
    """

    def __init__(self, agent: DDPGAgent, env: Any, every: int, episodes: int, seed: int,
                 max_steps: int | None = None, records: Sequence[dict[str, Any]] = ()) -> None:  # fmt: skip
        if every < 1 or episodes < 1:
            raise ValueError(f"eval_every and eval_episodes must be >= 1, got {every} and {episodes}")
        self.agent, self.env, self.every, self.episodes, self.seed = agent, env, every, episodes, seed
        self.max_steps = max_steps
        self.records: list[dict[str, Any]] = list(records)

    def on_episode_end(self, episode: int, reward: float, info: dict[str, Any]) -> None:
        if (episode + 1) % self.every == 0:
            returns = test_agent(self.agent, self.env, self.episodes, self.max_steps, seed=self.seed, verbose=False)
            record = {"episode": episode, "steps": info["steps"], "returns": returns, "mean": float(np.mean(returns))}
            self.records.append(record)
            info["evaluation"] = record
        info["evaluations"] = self.records


def evaluation_env(env: Any) -> Any:
    """A separate instance of ``env`` for evaluation: made again from its spec (wrappers included)."""
    import gymnasium as gym

    spec = getattr(env, "spec", None)
    if spec is None:
        raise ValueError("eval_every needs eval_env= for an environment that gymnasium.make did not make")
    return gym.make(spec)


class Checkpointer(Callback):
    """Checkpoints the agent and the finished episodes every ``every`` episodes, at the end and on Ctrl-C."""

    def __init__(self, agent: DDPGAgent, folder: str | os.PathLike, every: int, num_episodes: int,
                 verbose: bool = True, rewards: Sequence[float] = (), total_steps: int = 0,
                 env: Any = None) -> None:  # fmt: skip
        self.agent, self.folder, self.every, self.num_episodes = agent, folder, every, num_episodes
        self.env = env  # its random generators are saved too (Box2D's physics world cannot be: see train)
        self.verbose = verbose
        self.progress: dict[str, Any] = {"rewards": list(rewards), "total_steps": total_steps}  # where it starts
        self.saved = len(rewards)  # episodes in the checkpoint on disk

    def on_episode_end(self, episode: int, reward: float, info: dict[str, Any]) -> None:
        self.progress = {"rewards": info["rewards"], "total_steps": info["steps"],
                         "evaluations": info.get("evaluations", []), **environment_generators(self.env)}  # fmt: skip
        if (episode + 1) % self.every == 0 or episode + 1 == self.num_episodes:
            self._save()

    def _save(self) -> None:
        save_checkpoint(self.agent, self.folder, self.progress)
        self.saved = len(self.progress["rewards"])

    def on_train_end(self, interrupted: bool) -> None:
        if len(self.progress["rewards"]) > self.saved:  # the step budget ended the run, or Ctrl-C did
            self._save()  # (an episode in progress is dropped)
        if interrupted:
            if self.verbose:
                print(f"Interrupted: {len(self.progress['rewards'])} finished episodes saved in {self.folder}",
                      flush=True)  # fmt: skip


def environment_generators(env: Any) -> dict[str, Any]:
    """The states of ``env``'s random generators (its resets' and its action space's), JSON-ready."""
    try:
        return {"env_generator": env.unwrapped.np_random.bit_generator.state,
                "action_space_generator": env.action_space.np_random.bit_generator.state}  # fmt: skip
    except AttributeError:  # not a gymnasium environment: nothing to save
        return {}


def restore_environment_generators(env: Any, saved: dict[str, Any]) -> None:
    if "env_generator" in saved:
        env.unwrapped.np_random.bit_generator.state = saved["env_generator"]
        env.action_space.np_random.bit_generator.state = saved["action_space_generator"]



def mean_replayed_q(agent: DDPGAgent, batch_size: int, rng: np.random.Generator) -> float | None:
    """``Q(s, actor(s))`` averaged over replayed states: what the critic thinks the policy earns.

    ``rng`` is the caller's own generator, so that measuring never changes the agent's
    replay sampling. ``None`` until the buffer holds ``batch_size`` transitions.
    """
    if agent.buffer.size() < batch_size:
        return None
    states = agent.buffer.uniform_sample(batch_size, rng=rng)[0]
    return float(np.mean(agent.critic(states, agent.actor(states))))


class EpisodeLogger(Callback):
    """Writes one point per episode to TensorBoard event files with ``tf.summary`` (``train(logdir=...)``)."""

    def __init__(self, agent: DDPGAgent, logdir: str | os.PathLike, batch_size: int = 64) -> None:
        import tensorflow as tf

        try:
            import tensorboard  # noqa: F401 - tf.summary only writes when it is installed
        except ImportError:
            raise ValueError("logging to TensorBoard needs the tensorboard package: pip install tensorboard") from None
        self.tf = tf
        self.agent = agent
        self.batch_size = batch_size
        self.writer = tf.summary.create_file_writer(str(logdir))
        self.rng = np.random.default_rng(0)  # its own: logging must not change the replay sampling

    def mean_q(self) -> float | None:
        """Q(s, actor(s)) averaged over replayed states: what the critic thinks the policy earns."""
        return mean_replayed_q(self.agent, self.batch_size, self.rng)

    def on_episode_end(self, episode: int, episode_reward: float, info: dict[str, Any]) -> None:
        values = {
            "episode/return": episode_reward,
            "train/critic_loss": info["critic_loss"],
            "train/actor_loss": info["actor_loss"],
            "train/mean_q": self.mean_q(),
            "eval/return": info["evaluation"]["mean"] if "evaluation" in info else None,
            "explore/noise_stddev": self.agent.noise_stddev,
            "explore/env_steps": info["steps"],
        }
        with self.writer.as_default():
            for name, value in values.items():
                if value is not None and np.isfinite(value):
                    self.tf.summary.scalar(name, value, step=episode)
        self.writer.flush()

    def on_train_end(self, interrupted: bool) -> None:
        self.writer.close()


def resumed_progress(agent: DDPGAgent, env: Any, checkpoint_dir: str | os.PathLike | None, verbose: bool
                     ) -> tuple[list[float], int, list[dict[str, Any]]]:  # fmt: skip
    """Load the checkpoint in ``checkpoint_dir`` into ``agent`` and ``env``: (returns, steps, evaluations) so far."""
    saved = load_checkpoint(agent, checkpoint_dir)
    if saved is None:
        return [], 0, []
    restore_environment_generators(env, saved)
    if verbose:
        print(f"Resuming from {checkpoint_dir}: {len(saved['rewards'])} episodes done", flush=True)
    return list(saved["rewards"]), int(saved["total_steps"]), list(saved.get("evaluations", []))


def standard_callbacks(agent: DDPGAgent, env: Any, num_episodes: int, batch_size: int, seed: int | None,
                       rewards: list[float], total_steps: int, evaluations: list[dict[str, Any]],
                       callbacks: Sequence[Callback], *, log_every: int, verbose: bool, progress: bool | None,
                       on_episode_end: EpisodeCallback | None, logdir: str | os.PathLike | None,
                       checkpoint_dir: str | os.PathLike | None, checkpoint_every: int, eval_every: int | None,
                       eval_episodes: int, eval_env: Any, eval_seed: int | None) -> list[Callback]:  # fmt: skip
    """The callbacks that ``train``'s arguments ask for, in the order they run, the caller's among them."""
    if checkpoint_every < 1:
        raise ValueError(f"checkpoint_every must be >= 1, got {checkpoint_every}")
    everyone: list[Callback] = [ProgressLines(log_every)] if verbose else []
    if progress if progress is not None else (verbose and progress_bar_wanted()):
        everyone.append(ProgressBarCallback(num_episodes, len(rewards), log_every))
    if eval_every is not None:
        everyone.append(Evaluation(agent, evaluation_env(env) if eval_env is None else eval_env, eval_every,
                                   eval_episodes, EVAL_SEED_OFFSET + (seed or 0) if eval_seed is None else eval_seed,
                                   records=evaluations))  # fmt: skip
    if logdir is not None:
        everyone.append(EpisodeLogger(agent, logdir, batch_size))
    if on_episode_end is not None:
        everyone.append(EpisodeFunction(on_episode_end))
    everyone += list(callbacks)
    if checkpoint_dir is not None:  # last, so that it saves what the other callbacks did
        everyone.append(Checkpointer(agent, checkpoint_dir, checkpoint_every, num_episodes, verbose,
                                     rewards, total_steps, env))  # fmt: skip
    return everyone
