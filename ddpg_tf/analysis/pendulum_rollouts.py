"""Pendulum's physics in numpy, every state of a batch stepped at once.

The TD3 paper measures a critic's bias at a thousand states drawn from the replay buffer,
each rolled out with the current policy. One gymnasium environment per state steps them one
by one in Python, a million calls for a thousand 1 000-step rollouts. Pendulum's physics is
four lines, so here all states take each step together, in the order and dtypes of
gymnasium's ``PendulumEnv.step``; ``tests/test_bias.py`` holds the two to the same returns.
"""

from __future__ import annotations

import numpy as np


class PendulumBatch:
    """Pendulum-v1 from a batch of observations, each row the state it describes.

    :param observations: ``(n, 3)`` rows of ``(cos theta, sin theta, angular speed)``, as the
        environment observes them.
    :param g: gravity, as ``gym.make("Pendulum-v1", g=...)``.
    """

    MASS, LENGTH, DT, MAX_SPEED, MAX_TORQUE = 1.0, 1.0, 0.05, 8, 2.0  # PendulumEnv's constants

    def __init__(self, observations: np.ndarray, g: float = 10.0) -> None:
        observations = np.asarray(observations, np.float32)
        if observations.ndim != 2 or observations.shape[1] != 3:
            raise ValueError(f"Pendulum observations are rows of 3 (cos, sin, speed), got shape {observations.shape}")
        self.theta = np.arctan2(observations[:, 1].astype(np.float64), observations[:, 0].astype(np.float64))
        self.speed = observations[:, 2].astype(np.float64)
        self.g = g

    def step(self, actions: np.ndarray, running: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Every state one step on: the next observations, the rewards, and which ended (none: no time limit)."""
        torque = np.clip(np.asarray(actions, np.float32)[:, 0], -self.MAX_TORQUE, self.MAX_TORQUE)
        costs = _angle_normalize(self.theta) ** 2 + 0.1 * self.speed**2 + 0.001 * (torque**2)
        acceleration = 3 * self.g / (2 * self.LENGTH) * np.sin(self.theta) + 3.0 / (self.MASS * self.LENGTH**2) * torque
        self.speed = np.clip(self.speed + acceleration * self.DT, -self.MAX_SPEED, self.MAX_SPEED)
        self.theta = self.theta + self.speed * self.DT
        observations = np.stack([np.cos(self.theta), np.sin(self.theta), self.speed], axis=1).astype(np.float32)
        return observations, -costs, np.zeros(len(costs), bool)


def _angle_normalize(x: np.ndarray) -> np.ndarray:
    return ((x + np.pi) % (2 * np.pi)) - np.pi
