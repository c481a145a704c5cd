"""The tutorial's training loop, with gymnasium 1.x semantics.

Only ``terminated`` is stored as ``done``: Pendulum never terminates, it is cut off
after 200 steps (``truncated``), and that cut-off says nothing about the value of
the state it stopped in, so the critic must still bootstrap from it.

Everything a run does besides acting, storing and updating (progress lines,
evaluations, checkpoints, TensorBoard) is a callback: ``ddpg_tf/callbacks.py``. The
tutorial's test loop, ``test_agent``, is in ``ddpg_tf/episodes.py``.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

import numpy as np

from ddpg_tf.agent import DDPGAgent
from ddpg_tf.callbacks import Callback, EpisodeCallback, Evaluation, resumed_progress, standard_callbacks
from ddpg_tf.checks import as_finite_scalar
from ddpg_tf.episodes import check_agent_fits, episode_limit, test_agent

__all__ = ["History", "compiled_sizes", "test_agent", "train"]


class History(list):
    """The return of every training episode (a plain list), with ``evaluations`` beside it.

    ``evaluations`` holds one record per evaluation of ``train(..., eval_every=N)``:
    ``episode`` (after which training episode, from 0), ``steps`` (environment steps
    so far), ``returns`` (each noise-free episode's return) and ``mean``.
    """

    def __init__(self, rewards: Sequence[float] = (), evaluations: Sequence[dict[str, Any]] = ()) -> None:
        super().__init__(rewards)
        self.evaluations: list[dict[str, Any]] = list(evaluations)


def compiled_sizes(steps: int) -> list[int]:
    """``steps`` as a sum of powers of two, largest first: 1000 -> [512, 256, 128, 64, 32, 8].

    XLA compiles a program for each number of steps per call; episodes of every length
    would each compile one. In these parts at most a dozen sizes are ever compiled, and
    the gradient steps, and the batches they sample, are the same as in one call.
    """
    return [1 << bit for bit in reversed(range(int(steps).bit_length())) if steps >> bit & 1]


def check_arguments(update_every: int | str, max_total_steps: int | None, resume: bool,
                    checkpoint_dir: str | os.PathLike | None) -> None:  # fmt: skip
    """Refuse ``train`` arguments that would otherwise fail late or do something else than asked."""
    if update_every != "episode" and not (isinstance(update_every, int) and update_every >= 1):
        raise ValueError(f'update_every must be a whole number >= 1 or "episode", got {update_every!r}')
    if max_total_steps is not None and max_total_steps < 1:
        raise ValueError(f"max_total_steps must be >= 1 or None, got {max_total_steps}")
    if resume and checkpoint_dir is None:
        raise ValueError("resume=True needs the checkpoint_dir to resume from")


def train(agent: DDPGAgent, env: Any, num_episodes: int = 200, max_steps: int | None = None, batch_size: int = 64,
          seed: int | None = None, *, update_every: int | str = 1, warmup_steps: int = 0,
          max_total_steps: int | None = None, timeouts_as_terminal: bool = False, callbacks: Sequence[Callback] = (),
          log_every: int = 10, verbose: bool = True, progress: bool | None = None,
          on_episode_end: EpisodeCallback | None = None, logdir: str | os.PathLike | None = None,
          checkpoint_dir: str | os.PathLike | None = None, checkpoint_every: int = 10, resume: bool = False,
          eval_every: int | None = None, eval_episodes: int = 5, eval_env: Any = None,
          eval_seed: int | None = None) -> History:  # fmt: skip
    """Train ``agent`` on ``env`` and return the total reward of each episode.

    The tutorial's arguments first: ``num_episodes`` (200), ``max_steps`` per episode (``None``:
    the environment's time limit), ``batch_size`` (64), ``seed`` (the environment's first reset
    and warm-up sampling; the agent's randomness follows its own ``seed``). Then options:
    ``update_every``: ``1`` is the tutorial's rhythm; ``N`` runs N gradient steps in one
    compiled call every N steps; ``"episode"`` runs as many as the episode had steps after it
    ends (Stable-Baselines3's ``train_freq=(1, "episode")``). ``warmup_steps``: uniformly random
    actions first. ``max_total_steps``: stop after the episode that reaches this many steps.
    ``timeouts_as_terminal``: store a time-limit cut-off as terminal, the tutorial's mistake and
    SB3 1.0's habit, kept to measure what it changes. ``callbacks`` run after each episode;
    ``log_every``/``verbose`` print the tutorial's progress lines, ``progress`` a bar. Shortcuts
    for callbacks (``ddpg_tf.callbacks``): ``on_episode_end(episode, reward, info)``; ``logdir``
    (TensorBoard); ``checkpoint_dir``/``checkpoint_every``/``resume`` (resumable runs: exact
    where the environment's state is its generators, as on Pendulum and MuJoCo, not on Box2D
    unless in ``ddpg_tf.envs.fresh_physics.FreshPhysicsOnReset``); ``eval_every``,
    ``eval_episodes``, ``eval_env``, ``eval_seed`` (noise-free evaluations, from seeds
    ``50_000 + seed`` by default). Returns each episode's return, with ``.evaluations``.
    """
    check_arguments(update_every, max_total_steps, resume, checkpoint_dir)
    check_agent_fits(agent, env)
    per_episode = update_every == "episode"
    max_steps = episode_limit(env, max_steps)
    if seed is not None:
        env.action_space.seed(seed)
    rewards_history, total_steps, evaluations = resumed_progress(agent, env, checkpoint_dir, verbose) if resume \
        else ([], 0, [])  # fmt: skip
    everyone = standard_callbacks(agent, env, num_episodes, batch_size, seed, rewards_history, total_steps,
                                  evaluations, callbacks, log_every=log_every, verbose=verbose, progress=progress,
                                  on_episode_end=on_episode_end, logdir=logdir, checkpoint_dir=checkpoint_dir,
                                  checkpoint_every=checkpoint_every, eval_every=eval_every,
                                  eval_episodes=eval_episodes, eval_env=eval_env, eval_seed=eval_seed)  # fmt: skip
    agent.start_training(update_every)
    interrupted = False
    try:
        for episode in range(len(rewards_history), num_episodes):
            if max_total_steps is not None and total_steps >= max_total_steps:
                break
            state, _ = env.reset(seed=seed if episode == 0 else None)
            episode_reward = 0.0
            losses: tuple[float, float] | None = None
            for episode_steps in range(1, max_steps + 1):  # noqa: B007 (the count is read after the loop)
                if total_steps < warmup_steps:
                    action = np.asarray(env.action_space.sample(), dtype=np.float32)
                else:
                    action = agent.get_action(state)
                next_state, reward, terminated, truncated, _ = env.step(action)
                reward = as_finite_scalar(reward, "reward from env.step")
                agent.buffer.add(state, action, reward, next_state, terminated or (timeouts_as_terminal and truncated))
                total_steps += 1
                if not per_episode and total_steps % update_every == 0:
                    losses = agent.update(batch_size, steps=update_every) or losses  # None until a batch is held
                state = next_state
                episode_reward += reward
                if terminated or truncated:
                    break
            if per_episode:
                for steps in compiled_sizes(episode_steps):
                    losses = agent.update(batch_size, steps=steps) or losses
            agent.end_episode(batch_size)
            rewards_history.append(episode_reward)
            info = {"steps": total_steps, "critic_loss": None, "actor_loss": None, "rewards": rewards_history}
            if losses is not None:
                info["critic_loss"], info["actor_loss"] = losses
            for callback in everyone:
                callback.on_episode_end(episode, episode_reward, info)
    except KeyboardInterrupt:
        interrupted = True
        raise
    finally:
        for callback in everyone:
            callback.on_train_end(interrupted)
    evaluations = next((c.records for c in everyone if isinstance(c, Evaluation)), [])
    return History(rewards_history, evaluations)
