"""How far the critic's estimate is from the return the policy really gets: overestimation, measured.

DDPG's critic learns ``Q(s, mu(s))`` by bootstrapping from its own target estimates,
and the actor climbs whatever errors that critic has, so the estimate drifts above
the truth (Fujimoto et al. 2018 measured it; TD3's clipped double-Q removes most of
it). To see it, compare at start states the critic's ``Q(s0, mu(s0))`` with the
discounted return of the noise-free policy actually run from ``s0``.

Time limits cut episodes (Pendulum after 200 steps), but the critic bootstraps
through them, so it estimates the return of an episode that never stops. The true
return is therefore measured on episodes run longer than the limit (``horizon``
steps, default 1000: ``0.99 ** 1000`` is 4e-5, so the rest is negligible).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ddpg_tf.agent import DDPGAgent
from ddpg_tf.analysis.pendulum_rollouts import PendulumBatch
from ddpg_tf.callbacks import Callback
from ddpg_tf.fast.numpy_policy import numpy_forward


def estimate_and_return(
    agent: DDPGAgent,
    env_id: str,
    seeds: Sequence[int],
    horizon: int = 1000,
    env_kwargs: dict | None = None,
    *,
    rollouts: int = 1,
    smoothed: bool = False,
) -> dict[str, Any]:
    """Critic estimate and true discounted return of the noise-free policy from each seed's start state.

    :param agent: the agent whose critic and actor are measured (unchanged by this).
    :param env_id: gymnasium id, made with ``max_episode_steps=horizon`` (and ``env_kwargs``).
    :param seeds: one start state per seed (``env.reset(seed=...)``).
    :param horizon: steps per rollout, beyond the usual time limit (see the module's docstring).
    :param rollouts: rollouts per start state, averaged: the first from the seeded reset, the
        others from the same start state with the environment's randomness reseeded (on
        LunarLander the engines' dispersion is random at every step).
    :param smoothed: also roll out the policy with TD3's target smoothing noise on its actions
        (``target_policy_noise`` clipped to ``target_noise_clip``, fractions of the half-range),
        first action included: the policy whose value the smoothed target teaches the critic.
    :return: see ``_record``; every estimate is the online critics' at the online actor's
        action (the probe asks what the agent believes of its policy now; the Bellman target
        asks the target networks, which trail these by ``tau``).
    """
    import gymnasium as gym

    if rollouts < 1:
        raise ValueError(f"rollouts must be >= 1, got {rollouts}")
    seeds = [int(seed) for seed in seeds]
    envs = [gym.make(env_id, **dict(env_kwargs or {})).unwrapped for _ in range(len(seeds) * rollouts)]
    starts = np.asarray([envs[i * rollouts].reset(seed=seed)[0] for i, seed in enumerate(seeds)], np.float32)
    forward = numpy_forward(agent.actor)  # numpy: rollouts are many small forward passes

    def per_start(values: np.ndarray) -> np.ndarray:  # the mean over each start state's rollouts
        return np.asarray(values, np.float64).reshape(len(seeds), rollouts).mean(axis=1)

    def returns_and_first_actions(perturb: Any = None) -> tuple[np.ndarray, np.ndarray]:
        states = []
        for i, seed in enumerate(seeds):
            for k in range(rollouts):
                env = envs[i * rollouts + k]
                states.append(env.reset(seed=seed)[0])
                if k > 0:  # the same start state, other randomness from here on
                    env.np_random = np.random.default_rng([seed, k])
        totals, first = _discounted_returns(_stepping(envs, states), states, forward, agent.gamma, horizon, perturb)
        return per_start(totals), first

    returns, _ = returns_and_first_actions()
    smoothed_rollouts = None
    if smoothed:
        smoothed_returns, first_actions = returns_and_first_actions(_smoothing(agent, seeds[0] if seeds else 0))
        # the critics at the very actions those rollouts began with, averaged like their returns
        estimates_there = _critic_estimates(agent, np.repeat(starts, rollouts, axis=0), first_actions)
        smoothed_rollouts = smoothed_returns, per_start(estimates_there[1])
    for env in envs:
        env.close()
    record = _record(agent, starts, returns, smoothed_rollouts)
    record.update(estimate=float(np.mean(record["estimates"])),
                  twin_min_estimate=float(np.mean(record["twin_min_estimates"])), rollouts=rollouts)  # fmt: skip
    return record


def _record(agent: DDPGAgent, states: np.ndarray, returns: np.ndarray,
            smoothed: tuple[np.ndarray, np.ndarray] | None) -> dict[str, Any]:  # fmt: skip
    """The probe's record from its states and their true returns (the same keys for both probes).

    ``estimates`` (critic 1's ``Q(s, mu(s))``, one per state), ``returns``, their means'
    difference ``bias`` and its standard error over the states ``bias_se`` (the spread of
    estimate - return over the states, over the square root of their number: how far another
    draw of as many states could move the bias); ``twin_min_estimates``, ``twin_min_bias`` and
    ``twin_min_bias_se`` for the smaller of the online twins (TD3; critic 1 again for DDPG).
    With smoothing: ``smoothed_returns`` (the return of the policy with the target's smoothing
    noise on every action), ``smoothed_estimates`` (the smaller twin at the perturbed first
    actions those rollouts took), ``smoothed_return``, ``smoothed_bias`` and its
    ``smoothed_bias_se``, and ``smoothing_gap`` (return - smoothed return: the part of an
    underestimate that smoothing makes by construction).
    """
    q1, twin_min = _critic_estimates(agent, states)
    returns = np.asarray(returns, np.float64)
    record: dict[str, Any] = {"estimates": [float(q) for q in q1], "returns": [float(r) for r in returns],
                              "return": float(returns.mean()),
                              "twin_min_estimates": [float(q) for q in twin_min]}  # fmt: skip
    for prefix, estimates in (("", q1), ("twin_min_", twin_min)):
        record[f"{prefix}bias"], record[f"{prefix}bias_se"] = mean_and_standard_error(estimates - returns)
    if smoothed is not None:
        smoothed_returns, smoothed_estimates = (np.asarray(v, np.float64) for v in smoothed)
        record.update(smoothed_returns=[float(r) for r in smoothed_returns],
                      smoothed_estimates=[float(q) for q in smoothed_estimates],
                      smoothed_return=float(smoothed_returns.mean()),
                      smoothing_gap=float(returns.mean() - smoothed_returns.mean()))  # fmt: skip
        smoothed_differences = smoothed_estimates - smoothed_returns
        record["smoothed_bias"], record["smoothed_bias_se"] = mean_and_standard_error(smoothed_differences)
    return record


def mean_and_standard_error(differences: np.ndarray) -> tuple[float, float]:
    """The mean of per-state differences and its standard error (sample std / sqrt(n); nan for one state)."""
    n = len(differences)
    error = float(np.std(differences, ddof=1) / np.sqrt(n)) if n > 1 else float("nan")
    return float(np.mean(differences)), error


def _critic_estimates(agent: DDPGAgent, states: np.ndarray,
                      actions: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """Critic 1's ``Q(s, a)`` at each state, and the smaller of the online twins' (critic 1 for DDPG).

    ``a`` is the online actor's ``mu(s)`` unless ``actions`` are given.
    """
    import tensorflow as tf

    states = tf.constant(np.asarray(states, np.float32))
    chosen = agent.actor(states) if actions is None else tf.constant(actions, tf.float32)
    q1 = agent.critic(states, chosen).numpy()[:, 0].astype(np.float64)
    twin = getattr(agent, "critic_2", None)
    return q1, (np.minimum(q1, twin(states, chosen).numpy()[:, 0]) if twin is not None else q1)


def _discounted_returns(step: Any, states: Any, forward: Any, gamma: float, horizon: int,
                        perturb: Any = None) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """Discounted returns of rollouts run side by side from ``states``, and their first actions.

    ``step(actions, running)`` moves every rollout still running one step on and gives back
    the next states, the rewards and which rollouts ended: gymnasium environments one by one
    (``_stepping``) or a task's physics for the whole batch (``BATCH_ROLLOUTS``). One forward
    pass of the actor per step serves every rollout still running: probing tens of states
    costs little more than probing one.
    """
    states = np.array(states, np.float32)
    totals, running, discount = np.zeros(len(states)), np.ones(len(states), bool), 1.0
    first_actions = None
    for _ in range(horizon):
        actions = forward(states)
        if perturb is not None:
            actions = perturb(actions)
        if first_actions is None:
            first_actions = np.array(actions, np.float32)
        states, rewards, ended = step(actions, running)
        totals[running] += discount * rewards[running]
        running &= ~ended
        discount *= gamma
        if not running.any():
            break
    return totals, (first_actions if first_actions is not None else np.array(forward(states), np.float32))


def _stepping(envs: list[Any], states: list[Any]) -> Any:
    """``_discounted_returns``'s step through gymnasium environments, each from its state."""
    states = np.array(states, np.float32)

    def step(actions: np.ndarray, running: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        rewards, ended = np.zeros(len(envs)), np.zeros(len(envs), bool)
        for i in np.flatnonzero(running):
            states[i], rewards[i], terminated, truncated, _ = envs[i].step(actions[i])
            ended[i] = terminated or truncated
        return states, rewards, ended

    return step


def _smoothing(agent: DDPGAgent, seed: int) -> Any:
    """TD3's clipped target smoothing noise, added to a batch of actions (nothing when smoothing is off)."""
    config = agent.config
    half_range = (agent.action_high - agent.action_low) / 2.0
    rng = np.random.default_rng([seed, 1_000_003])

    def perturb(actions: np.ndarray) -> np.ndarray:
        noise = np.clip(rng.normal(0.0, config.target_policy_noise, actions.shape),
                        -config.target_noise_clip, config.target_noise_clip)  # fmt: skip
        return np.clip(actions + noise * half_range, agent.action_low, agent.action_high).astype(np.float32)

    return perturb


# Tasks whose rollouts can start at a replayed state: their physics stepped for a whole batch of
# observations at once (Box2D's bodies cannot be set from an observation: there, start states
# are what one can measure).
BATCH_ROLLOUTS = {"Pendulum-v1": PendulumBatch}


def _check_states_can_be_set(env_id: str) -> None:
    if env_id not in BATCH_ROLLOUTS:
        raise ValueError(f"cannot start a rollout at a replayed state of {env_id}: only {sorted(BATCH_ROLLOUTS)}")


def replayed_states_bias(agent: DDPGAgent, env_id: str, states: np.ndarray, horizon: int = 1000, *,
                         smoothed: bool = False) -> dict[str, Any]:  # fmt: skip
    """The bias at states drawn from the replay buffer, as the TD3 paper measures it.

    Each rollout starts from a replayed state and runs the noise-free policy; the paper
    averages a thousand such states, which ``BATCH_ROLLOUTS`` steps together. The record
    (``_record``'s keys) holds critic 1 and the smaller of the online twins, each bias with
    its standard error over the states. With ``smoothed``, each state is also rolled out
    with TD3's target smoothing noise on every action, and the critics are asked about the
    perturbed first actions those rollouts took.
    """
    _check_states_can_be_set(env_id)
    states = np.asarray(states, np.float32)
    physics = BATCH_ROLLOUTS[env_id]
    forward = numpy_forward(agent.actor)
    returns, _ = _discounted_returns(physics(states).step, states, forward, agent.gamma, horizon)
    smoothed_rollouts = None
    if smoothed:
        smoothed_returns, first_actions = _discounted_returns(physics(states).step, states, forward, agent.gamma,
                                                              horizon, _smoothing(agent, len(states)))  # fmt: skip
        smoothed_rollouts = smoothed_returns, _critic_estimates(agent, states, first_actions)[1]
    return _record(agent, states, returns, smoothed_rollouts)


class BiasProbe(Callback):
    """``estimate_and_return`` every ``every`` training episodes, kept in ``records``.

    With ``replayed``, each record also holds ``replayed``: ``replayed_states_bias`` at that
    many states drawn from the agent's replay buffer (by a generator of the probe's own).
    Like ``train``'s evaluation it uses its own environments and no random stream of
    the training run, so the run is the same with or without it.
    """

    def __init__(self, agent: DDPGAgent, env_id: str, every: int, seeds: Sequence[int] = range(60_000, 60_005),
                 horizon: int = 1000, env_kwargs: dict | None = None, rollouts: int = 1,
                 smoothed: bool = False, replayed: int = 0) -> None:  # fmt: skip
        if every < 1:
            raise ValueError(f"every must be >= 1, got {every}")
        if replayed:
            _check_states_can_be_set(env_id)
        self.agent, self.env_id, self.every, self.seeds, self.horizon = agent, env_id, every, list(seeds), horizon
        self.env_kwargs, self.rollouts, self.smoothed, self.replayed = env_kwargs, rollouts, smoothed, int(replayed)
        self.records: list[dict[str, Any]] = []

    def on_episode_end(self, episode: int, reward: float, info: dict[str, Any]) -> None:
        if (episode + 1) % self.every == 0:
            record = estimate_and_return(self.agent, self.env_id, self.seeds, self.horizon, self.env_kwargs,
                                         rollouts=self.rollouts, smoothed=self.smoothed)  # fmt: skip
            if self.replayed:
                rng = np.random.default_rng([episode, 7_000_001])
                states = self.agent.buffer.uniform_sample(self.replayed, rng=rng).states
                record["replayed"] = replayed_states_bias(self.agent, self.env_id, states, self.horizon,
                                                          smoothed=self.smoothed)  # fmt: skip
            self.records.append({"episode": episode, "steps": info["steps"], **record})
