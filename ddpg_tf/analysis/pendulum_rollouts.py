"""Pendulum's physics in numpy, every state of a batch stepped at once.

The TD3 paper measures a critic's bias at a thousand states drawn from the replay buffer,
each rolled out with the current policy. One gymnasium environment per state steps them one
by one in Python, a million calls for a thousand 1 000-step rollouts. Pendulum's physics is
four lines, so here all states take each step together, in the order and dtypes of
gymnasium's ``PendulumEnv.step``; ``tests/test_bias.py`` holds the two to the same returns.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

Policy = Callable[[np.ndarray], np.ndarray]


def pendulum_returns(
    observations: np.ndarray,
    policy: Policy,
    gamma: float,
    horizon: int,
    perturb: Policy | None = None,
    g: float = 10.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Discounted returns of ``policy`` from each Pendulum observation, and the first actions it took.

    :param observations: ``(n, 3)`` rows of ``(cos theta, sin theta, angular speed)``, as the
        environment observes them; each rollout starts from the state that row describes.
    :param policy: maps a ``(n, 3)`` float32 batch of observations to ``(n, 1)`` torques.
    :param perturb: applied to every step's actions (TD3's smoothing noise), first one included.
    :param g: gravity, as ``gym.make("Pendulum-v1", g=...)``.
    :return: ``(returns, first_actions)``: the first actions are the ones the rollouts took
        (perturbed, if ``perturb``), so a critic can be asked about exactly those.
    """
    observations = np.asarray(observations, np.float32)
    if observations.ndim != 2 or observations.shape[1] != 3:
        raise ValueError(f"Pendulum observations are rows of 3 (cos, sin, speed), got shape {observations.shape}")
    theta = np.arctan2(observations[:, 1].astype(np.float64), observations[:, 0].astype(np.float64))
    speed = observations[:, 2].astype(np.float64)
    mass, length, dt, max_speed, max_torque = 1.0, 1.0, 0.05, 8, 2.0  # PendulumEnv's constants
    totals, discount, first_actions = np.zeros(len(observations)), 1.0, None
    states = observations
    for _ in range(horizon):
        actions = np.asarray(policy(states), np.float32)
        if perturb is not None:
            actions = np.asarray(perturb(actions), np.float32)
        if first_actions is None:
            first_actions = actions.copy()
        torque = np.clip(actions[:, 0], -max_torque, max_torque)
        costs = _angle_normalize(theta) ** 2 + 0.1 * speed**2 + 0.001 * (torque**2)
        speed = speed + (3 * g / (2 * length) * np.sin(theta) + 3.0 / (mass * length**2) * torque) * dt
        speed = np.clip(speed, -max_speed, max_speed)
        theta = theta + speed * dt
        totals += discount * -costs
        discount *= gamma
        states = np.stack([np.cos(theta), np.sin(theta), speed], axis=1).astype(np.float32)
    if first_actions is None:
        first_actions = np.asarray(policy(observations), np.float32)
    return totals, first_actions


def _angle_normalize(x: np.ndarray) -> np.ndarray:
    return ((x + np.pi) % (2 * np.pi)) - np.pi
