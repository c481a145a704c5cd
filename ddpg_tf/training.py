"""The tutorial's training and testing loops, with gymnasium 1.x semantics.

Only ``terminated`` is stored as ``done``: Pendulum never terminates, it is cut off
after 200 steps (``truncated``), and that cut-off says nothing about the value of
the state it stopped in, so the critic must still bootstrap from it.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any

import numpy as np

from ddpg_tf.agent import DDPGAgent
from ddpg_tf.checkpoints import load_checkpoint, save_checkpoint
from ddpg_tf.checks import as_finite_scalar, check_env_spaces
from ddpg_tf.progress import ProgressBar, progress_bar_wanted

EpisodeCallback = Callable[[int, float, dict[str, Any]], None]


def _check_agent_fits(agent: DDPGAgent, env: Any) -> None:
    state_dim, action_dim, low, high = check_env_spaces(env)
    if (state_dim, action_dim) != (agent.state_dim, agent.action_dim):
        raise ValueError(
            f"the agent expects states of size {agent.state_dim} and actions of size {agent.action_dim}, "
            f"the environment has {state_dim} and {action_dim}"
        )
    if not (np.allclose(low, agent.action_low) and np.allclose(high, agent.action_high)):
        raise ValueError(
            f"the agent's action bounds [{agent.action_low}, {agent.action_high}] differ from the "
            f"environment's [{low}, {high}]"
        )


def episode_limit(env: Any, requested: int | None = None) -> int:
    """The requested limit, else the environment's own time limit (Pendulum: 200), else 1000."""
    if requested is not None:
        return requested
    spec = getattr(env, "spec", None)
    return spec.max_episode_steps if spec is not None and spec.max_episode_steps else 1000


def train(
    agent: DDPGAgent,
    env: Any,
    num_episodes: int = 200,
    max_steps: int = 200,
    batch_size: int = 64,
    seed: int | None = None,
    *,
    update_every: int = 1,
    warmup_steps: int = 0,
    log_every: int = 10,
    verbose: bool = True,
    on_episode_end: EpisodeCallback | None = None,
    logdir: str | os.PathLike | None = None,
    checkpoint_dir: str | os.PathLike | None = None,
    checkpoint_every: int = 10,
    resume: bool = False,
    max_total_steps: int | None = None,
    progress: bool | None = None,
) -> list[float]:
    """Train ``agent`` on ``env`` and return the total reward of each episode.

    ``update_every=1`` is the tutorial's rhythm: one gradient step after every
    environment step. ``update_every=N`` does N gradient steps in one compiled call
    every N environment steps: the same number of updates, far less call overhead.
    ``warmup_steps`` takes uniformly random actions for the first steps of the run.
    ``seed`` seeds the environment; the agent's own randomness is seeded by its
    ``seed`` argument. ``on_episode_end(episode, reward, info)`` is called after
    each episode with the losses and step count in ``info``. With ``logdir``, each
    episode's return, last losses, mean Q on replayed states and noise scale are
    written for TensorBoard (``tensorboard --logdir ...``; needs the tensorboard package).
    With ``checkpoint_dir``, the agent and the finished episodes are checkpointed every
    ``checkpoint_every`` episodes, after the last one, and on Ctrl-C; ``resume=True``
    continues from that checkpoint, and the returned history includes the earlier episodes.
    ``max_total_steps`` ends the run after the episode in which that many environment
    steps have been taken, for budgets counted in steps (episodes of LunarLander or
    BipedalWalker vary in length). ``progress`` shows a progress bar with the running
    average return on stderr; by default it is shown on a terminal and in a Jupyter
    kernel, but not under ``DDPG_QUICK=1``, not with ``verbose=False`` and not in a log
    file, where a bar's carriage returns would garble the episode lines.
    """
    if update_every < 1 or checkpoint_every < 1:
        raise ValueError(f"update_every and checkpoint_every must be >= 1, got {update_every}, {checkpoint_every}")
    if max_total_steps is not None and max_total_steps < 1:
        raise ValueError(f"max_total_steps must be >= 1 or None, got {max_total_steps}")
    if resume and checkpoint_dir is None:
        raise ValueError("resume=True needs the checkpoint_dir to resume from")
    _check_agent_fits(agent, env)
    if seed is not None:
        env.action_space.seed(seed)
    rewards_history: list[float] = []
    total_steps = 0
    saved = load_checkpoint(agent, checkpoint_dir) if resume else None
    if saved is not None:
        rewards_history, total_steps = list(saved["rewards"]), int(saved["total_steps"])
        if verbose:
            print(f"Resuming from {checkpoint_dir}: {len(rewards_history)} episodes done", flush=True)
    writer = EpisodeLogger(agent, logdir, batch_size) if logdir is not None else None
    show_progress = progress if progress is not None else (verbose and progress_bar_wanted())
    bar = ProgressBar(num_episodes, len(rewards_history), log_every) if show_progress else None

    def checkpoint() -> None:
        save_checkpoint(agent, checkpoint_dir, {"rewards": rewards_history, "total_steps": total_steps})

    # With updates every N > 1 steps the actor is still between updates, so acting
    # goes through a numpy snapshot of it (about 20x cheaper than a TensorFlow call),
    # dropped whenever the weights may have changed.
    snapshot = None
    try:
        for episode in range(len(rewards_history), num_episodes):
            if max_total_steps is not None and total_steps >= max_total_steps:
                break
            state, _ = env.reset(seed=seed if episode == 0 else None)
            episode_reward = 0.0
            losses: tuple[float, float] | None = None
            for _ in range(max_steps):
                if total_steps < warmup_steps:
                    action = np.asarray(env.action_space.sample(), dtype=np.float32)
                elif update_every == 1:
                    action = agent.get_action(state)
                else:
                    snapshot = snapshot or agent.policy_snapshot()
                    action = snapshot(state)
                next_state, reward, terminated, truncated, _ = env.step(action)
                reward = as_finite_scalar(reward, "reward from env.step")
                agent.buffer.add(state, action, reward, next_state, terminated)
                total_steps += 1
                if total_steps % update_every == 0:
                    learned = agent.learn(update_every, batch_size)
                    if learned is not None:
                        losses, snapshot = learned, None
                state = next_state
                episode_reward += reward
                if terminated or truncated:
                    break
            agent.end_episode(batch_size)
            snapshot = None  # a new perturbed actor (parameter noise); the callback may change weights too
            rewards_history.append(episode_reward)
            if verbose and episode % log_every == 0:
                print(f"Episode {episode}, Avg Reward: {np.mean(rewards_history[-log_every:]):.2f}", flush=True)
            info = {"steps": total_steps, "critic_loss": None, "actor_loss": None}
            if losses is not None:
                info["critic_loss"], info["actor_loss"] = losses
            if bar is not None:
                bar.update(rewards_history, total_steps)
            if writer is not None:
                writer.log(episode, episode_reward, info)
            if on_episode_end is not None:
                on_episode_end(episode, episode_reward, info)
            if checkpoint_dir is not None and ((episode + 1) % checkpoint_every == 0 or episode + 1 == num_episodes):
                checkpoint()
    except KeyboardInterrupt:
        if checkpoint_dir is not None:
            checkpoint()  # the finished episodes are kept; the one in progress is dropped
            if verbose:
                print(f"Interrupted: {len(rewards_history)} finished episodes saved in {checkpoint_dir}", flush=True)
        raise
    finally:
        if writer is not None:
            writer.close()
        if bar is not None:
            bar.close()
    return rewards_history


class EpisodeLogger:
    """Writes one point per episode to TensorBoard event files with ``tf.summary``."""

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
        if self.agent.buffer.size() < self.batch_size:
            return None
        states = self.agent.buffer.sample(self.batch_size, rng=self.rng)[0]
        return float(self.tf.reduce_mean(self.agent.critic(states, self.agent.actor(states))))

    def log(self, episode: int, episode_reward: float, info: dict[str, Any]) -> None:
        values = {
            "episode/return": episode_reward,
            "train/critic_loss": info["critic_loss"],
            "train/actor_loss": info["actor_loss"],
            "train/mean_q": self.mean_q(),
            "explore/noise_stddev": self.agent.noise_stddev,
            "explore/env_steps": info["steps"],
        }
        with self.writer.as_default():
            for name, value in values.items():
                if value is not None:
                    self.tf.summary.scalar(name, value, step=episode)
        self.writer.flush()

    def close(self) -> None:
        self.writer.close()


def test_agent(
    agent: DDPGAgent,
    env: Any,
    episodes: int = 5,
    max_steps: int = 200,
    seed: int | None = None,
    verbose: bool = True,
) -> list[float]:
    """Run noise-free episodes and return their total rewards."""
    _check_agent_fits(agent, env)
    totals: list[float] = []
    for episode in range(episodes):
        state, _ = env.reset(seed=seed + episode if seed is not None else None)
        total = 0.0
        for _ in range(max_steps):
            state, reward, terminated, truncated, _ = env.step(agent.get_action(state, add_noise=False))
            total += float(reward)
            if terminated or truncated:
                break
        totals.append(total)
        if verbose:
            print(f"Test Episode {episode + 1}, Total Reward: {total:.2f}", flush=True)
    return totals


test_agent.__test__ = False  # not a pytest test, despite its tutorial name
