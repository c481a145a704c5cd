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
        (``target_policy_noise`` clipped to ``target_noise_clip``, fractions of the half-range):
        the policy whose value the smoothed target teaches the critic.
    :return: ``estimates`` (critic 1) and ``returns`` (one per seed), their means ``estimate``
        and ``return``, and ``bias`` (mean estimate - mean return); ``target_estimates``,
        ``target_estimate`` and ``target_bias`` for the critic the Bellman target uses (the
        smaller of TD3's twins; critic 1 for DDPG); with ``smoothed``, ``smoothed_returns``,
        ``smoothed_return`` and ``smoothing_gap`` (return - smoothed return: the part of an
        underestimate that smoothing makes by construction).
    """
    import gymnasium as gym

    if rollouts < 1:
        raise ValueError(f"rollouts must be >= 1, got {rollouts}")
    seeds = [int(seed) for seed in seeds]
    envs = [gym.make(env_id, **dict(env_kwargs or {})).unwrapped for _ in range(len(seeds) * rollouts)]
    starts = [envs[i * rollouts].reset(seed=seed)[0] for i, seed in enumerate(seeds)]
    estimates, target_estimates = _critic_estimates(agent, np.asarray(starts, np.float32))
    forward = numpy_forward(agent.actor)  # numpy: rollouts are many small forward passes

    def mean_returns(perturb: Any = None) -> list[float]:
        states = []
        for i, seed in enumerate(seeds):
            for k in range(rollouts):
                env = envs[i * rollouts + k]
                states.append(env.reset(seed=seed)[0])
                if k > 0:  # the same start state, other randomness from here on
                    env.np_random = np.random.default_rng([seed, k])
        totals = _discounted_returns(envs, states, forward, agent.gamma, horizon, perturb)
        return [float(np.mean(totals[i * rollouts:(i + 1) * rollouts])) for i in range(len(seeds))]

    returns = mean_returns()
    smoothed_returns = mean_returns(_smoothing(agent, seeds[0] if seeds else 0)) if smoothed else []
    for env in envs:
        env.close()
    estimate, true_return = float(np.mean(estimates)), float(np.mean(returns))
    record = {"estimates": estimates, "returns": returns, "estimate": estimate, "return": true_return,
              "bias": estimate - true_return, "target_estimates": target_estimates,
              "target_estimate": float(np.mean(target_estimates)),
              "target_bias": float(np.mean(target_estimates)) - true_return, "rollouts": rollouts}  # fmt: skip
    if smoothed:
        record.update(smoothed_returns=smoothed_returns, smoothed_return=float(np.mean(smoothed_returns)),
                      smoothing_gap=true_return - float(np.mean(smoothed_returns)))  # fmt: skip
    return record


def _critic_estimates(agent: DDPGAgent, states: np.ndarray) -> tuple[list[float], list[float]]:
    """Critic 1's ``Q(s, mu(s))`` at each state, and the estimate the Bellman target uses (the smaller twin)."""
    import tensorflow as tf

    states = tf.constant(states)
    actions = agent.actor(states)
    q1 = agent.critic(states, actions).numpy()[:, 0]
    twin = getattr(agent, "critic_2", None)
    target_q = np.minimum(q1, twin(states, actions).numpy()[:, 0]) if twin is not None else q1
    return [float(q) for q in q1], [float(q) for q in target_q]


def _discounted_returns(envs: list[Any], states: list[Any], forward: Any, gamma: float, horizon: int,
                        perturb: Any = None) -> list[float]:  # fmt: skip
    """Discounted returns of rollouts run side by side, each in its environment from its state.

    One forward pass of the actor per step serves every rollout still running: probing
    tens of states costs little more than probing one.
    """
    states = np.array(states, np.float32)
    totals, running, discount = np.zeros(len(envs)), np.ones(len(envs), bool), 1.0
    for _ in range(horizon):
        actions = forward(states)
        if perturb is not None:
            actions = perturb(actions)
        for i in np.flatnonzero(running):
            state, reward, terminated, truncated, _ = envs[i].step(actions[i])
            states[i] = state
            totals[i] += discount * float(reward)
            running[i] = not (terminated or truncated)
        discount *= gamma
        if not running.any():
            break
    return [float(total) for total in totals]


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


def _set_pendulum_state(env: Any, observation: np.ndarray) -> None:
    cos, sin, speed = (float(x) for x in observation)
    env.unwrapped.state = np.array([np.arctan2(sin, cos), speed])


# Tasks whose state can be set from an observation, so that a rollout can start at a replayed state.
# (Box2D's bodies cannot be set from an observation: there, start states are what one can measure.)
STATE_SETTERS = {"Pendulum-v1": _set_pendulum_state}


def _check_states_can_be_set(env_id: str) -> None:
    if env_id not in STATE_SETTERS:
        raise ValueError(f"cannot start a rollout at a replayed state of {env_id}: only {sorted(STATE_SETTERS)}")


def replayed_states_bias(agent: DDPGAgent, env_id: str, states: np.ndarray, horizon: int = 1000, *,
                         smoothed: bool = False) -> dict[str, Any]:  # fmt: skip
    """The bias at states drawn from the replay buffer, as the TD3 paper measures it.

    Each rollout starts from a replayed state (set through ``STATE_SETTERS``) and runs the
    noise-free policy; the estimate is the critic the Bellman target uses (the smaller twin
    for TD3) and critic 1. Only for tasks whose state can be set from an observation.
    With ``smoothed``, each state is also rolled out with TD3's target smoothing noise on
    the actions (``smoothed_return``, ``smoothing_gap``), as in ``estimate_and_return``.
    """
    import gymnasium as gym

    _check_states_can_be_set(env_id)
    states = np.asarray(states, np.float32)
    q1, target_q = _critic_estimates(agent, states)
    envs = [gym.make(env_id).unwrapped for _ in states]
    forward = numpy_forward(agent.actor)

    def returns_from_states(perturb: Any = None) -> list[float]:
        for i, (env, start) in enumerate(zip(envs, states)):
            env.reset(seed=i)
            STATE_SETTERS[env_id](env, start)
        return _discounted_returns(envs, list(states), forward, agent.gamma, horizon, perturb)

    returns = returns_from_states()
    true_return = float(np.mean(returns))
    record = {"returns": returns, "return": true_return, "q1_estimates": q1, "estimates": target_q,
              "q1_bias": float(np.mean(q1)) - true_return, "bias": float(np.mean(target_q)) - true_return}  # fmt: skip
    if smoothed:
        smoothed_returns = returns_from_states(_smoothing(agent, len(states)))
        record.update(smoothed_returns=smoothed_returns, smoothed_return=float(np.mean(smoothed_returns)),
                      smoothing_gap=true_return - float(np.mean(smoothed_returns)))  # fmt: skip
    for env in envs:
        env.close()
    return record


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
