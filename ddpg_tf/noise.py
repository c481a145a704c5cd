"""Exploration noise added to the deterministic actor's action.

The tutorial adds ``N(0, 0.2)`` on every step and never changes it, although its
text says the noise is usually reduced as training goes on. Both processes here
keep the tutorial's default (constant scale) and take an optional per-episode
decay towards a floor.
"""

from __future__ import annotations

from typing import Any

import numpy as np


class GaussianNoise:
    """Independent ``N(0, stddev)`` per action dimension, in the action's own units."""

    kind = "gaussian"

    def __init__(
        self,
        action_dim: int,
        stddev: float = 0.2,
        decay: float = 1.0,
        min_stddev: float = 0.0,
        seed: int | np.random.Generator | None = None,
    ) -> None:
        if stddev < 0 or min_stddev < 0:
            raise ValueError(f"noise standard deviations must be >= 0, got {stddev} and {min_stddev}")
        if not 0.0 < decay <= 1.0:
            raise ValueError(f"noise decay must be in (0, 1], got {decay}")
        self.action_dim = int(action_dim)
        self.stddev = float(stddev)
        self.decay = float(decay)
        self.min_stddev = float(min_stddev)
        self.rng = np.random.default_rng(seed)

    def sample(self) -> np.ndarray:
        return self.rng.normal(0.0, self.stddev, size=self.action_dim).astype(np.float32)

    def reset(self) -> None:
        """Start of an episode: Gaussian noise has no memory, so nothing to clear."""

    def end_episode(self) -> None:
        """Shrink the scale by ``decay``, never below ``min_stddev``."""
        self.stddev = max(self.min_stddev, self.stddev * self.decay)

    def state(self) -> dict[str, Any]:
        return {"stddev": self.stddev, "rng": self.rng.bit_generator.state}

    def load_state(self, state: dict[str, Any]) -> None:
        self.stddev = float(state["stddev"])
        self.rng.bit_generator.state = state["rng"]


class OrnsteinUhlenbeckNoise(GaussianNoise):
    """Temporally correlated noise, as in the DDPG paper (theta 0.15, dt 1e-2).

    Consecutive samples drift together, which helps on tasks where a push has to be
    held for many steps (MountainCarContinuous) and matters little on Pendulum.
    """

    kind = "ou"

    def __init__(self, action_dim: int, stddev: float = 0.2, theta: float = 0.15, dt: float = 1e-2, **kwargs: Any):
        super().__init__(action_dim, stddev, **kwargs)
        self.theta = float(theta)
        self.dt = float(dt)
        self.value = np.zeros(self.action_dim, dtype=np.float32)

    def sample(self) -> np.ndarray:
        shock = self.rng.normal(0.0, 1.0, size=self.action_dim)
        self.value = (
            self.value - self.theta * self.value * self.dt + self.stddev * np.sqrt(self.dt) * shock
        ).astype(np.float32)
        return self.value.copy()

    def reset(self) -> None:
        self.value = np.zeros(self.action_dim, dtype=np.float32)

    def state(self) -> dict[str, Any]:
        return {**super().state(), "value": self.value.tolist()}

    def load_state(self, state: dict[str, Any]) -> None:
        super().load_state(state)
        self.value = np.asarray(state["value"], dtype=np.float32)


class ParameterNoise(GaussianNoise):
    """Adaptive parameter-space noise (Plappert et al. 2017): explore with a perturbed actor.

    Instead of adding noise to each action, the agent acts with a copy of the actor
    whose weights carry Gaussian noise of scale ``param_stddev``, drawn anew at each
    episode, so exploration is consistent within an episode. Since a weight scale
    means nothing in action units, it is adapted: after each episode the distance
    ``sqrt(mean((actor(s) - perturbed(s))^2))`` on replayed states is compared with
    the target ``stddev`` (the same knob as Gaussian action noise), and
    ``param_stddev`` is divided or multiplied by ``adoption``.
    """

    kind = "parameter"

    def __init__(self, action_dim: int, stddev: float = 0.2, initial_param_stddev: float = 0.1,
                 adoption: float = 1.01, **kwargs: Any) -> None:  # fmt: skip
        super().__init__(action_dim, stddev, **kwargs)
        if initial_param_stddev <= 0 or adoption <= 1.0:
            raise ValueError("need initial_param_stddev > 0 and adoption > 1")
        self.param_stddev = float(initial_param_stddev)
        self.adoption = float(adoption)
        self.last_distance: float | None = None

    def sample(self) -> np.ndarray:
        raise TypeError("parameter noise perturbs the actor's weights; it has no per-action sample")

    def adapt(self, distance: float) -> None:
        """Move ``param_stddev`` so that the action-space distance approaches ``stddev``."""
        self.last_distance = float(distance)
        if distance > self.stddev:
            self.param_stddev /= self.adoption
        else:
            self.param_stddev *= self.adoption

    def perturb(self, weights: list[np.ndarray]) -> list[np.ndarray]:
        """``weights`` plus fresh ``N(0, param_stddev)`` noise, array by array."""
        return [w + self.rng.normal(0.0, self.param_stddev, size=w.shape).astype(w.dtype) for w in weights]

    def state(self) -> dict[str, Any]:
        return {**super().state(), "param_stddev": self.param_stddev}

    def load_state(self, state: dict[str, Any]) -> None:
        super().load_state(state)
        self.param_stddev = float(state["param_stddev"])


NOISE_TYPES = {cls.kind: cls for cls in (GaussianNoise, OrnsteinUhlenbeckNoise, ParameterNoise)}
