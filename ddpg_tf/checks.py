"""Input checks shared by the buffer, the agent and the training loop.

DDPG fails quietly when fed the wrong thing: a NaN reward poisons every Q value
that bootstraps from it, and a state of the wrong length broadcasts into garbage.
These helpers turn such inputs into a ValueError that says what was wrong.
"""

from __future__ import annotations

from typing import Any

import numpy as np


def as_vector(value: Any, dim: int, name: str) -> np.ndarray:
    """Return ``value`` as a finite float32 vector of length ``dim``, or raise."""
    array = np.asarray(value, dtype=np.float32)
    if array.shape != (dim,):
        raise ValueError(f"{name} must have shape ({dim},), got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} contains NaN or inf: {array}")
    return array


def as_finite_scalar(value: Any, name: str) -> float:
    """Return ``value`` as a finite Python float, or raise."""
    array = np.asarray(value, dtype=np.float64)
    if array.size != 1:
        raise ValueError(f"{name} must be a scalar, got shape {array.shape}")
    number = float(array.reshape(()))
    if not np.isfinite(number):
        raise ValueError(f"{name} is NaN or inf: {number}")
    return number


def action_bounds(action_dim: int, action_high: Any, action_low: Any = None) -> tuple[np.ndarray, np.ndarray]:
    """Per-dimension ``(low, high)`` float32 arrays; ``low`` defaults to ``-high`` as in the tutorial."""
    if int(action_dim) < 1:
        raise ValueError(f"action_dim must be a positive integer, got {action_dim}")
    high = _bound_array(action_high, action_dim, "action_high")
    low = -high if action_low is None else _bound_array(action_low, action_dim, "action_low")
    if np.any(low >= high):
        raise ValueError(f"every action_low must be below action_high, got low={low}, high={high}")
    return low, high


def _bound_array(value: Any, action_dim: int, name: str) -> np.ndarray:
    array = np.asarray(value, dtype=np.float32)
    if array.ndim > 1 or (array.ndim == 1 and array.shape[0] not in (1, action_dim)):
        raise ValueError(f"{name} must be a scalar or have shape ({action_dim},), got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite, got {array}: DDPG needs a bounded action space")
    return np.broadcast_to(array, (action_dim,)).astype(np.float32)


def check_env_spaces(env: Any) -> tuple[int, int, np.ndarray, np.ndarray]:
    """Check that DDPG can drive ``env`` and return ``(state_dim, action_dim, low, high)``.

    DDPG's actor outputs one real number per action dimension, squashed into a box,
    so it needs a bounded ``Box`` action space and a flat vector observation.
    """
    from gymnasium import spaces

    action_space = env.action_space
    observation_space = env.observation_space
    if not isinstance(action_space, spaces.Box):
        raise ValueError(
            f"DDPG needs a continuous Box action space, got {type(action_space).__name__} "
            f"({action_space}); for discrete actions use a method such as DQN"
        )
    if len(action_space.shape) != 1:
        raise ValueError(f"the action space must be a vector (1-D Box), got shape {action_space.shape}")
    if not (np.all(np.isfinite(action_space.low)) and np.all(np.isfinite(action_space.high))):
        raise ValueError(f"the action space must be bounded, got low={action_space.low}, high={action_space.high}")
    if not isinstance(observation_space, spaces.Box) or len(observation_space.shape) != 1:
        raise ValueError(
            f"DDPG's networks take a flat vector observation (a 1-D Box), got {observation_space}; "
            "flatten it first, e.g. with gymnasium.wrappers.FlattenObservation"
        )
    low, high = action_bounds(action_space.shape[0], action_space.high, action_space.low)
    return observation_space.shape[0], action_space.shape[0], low, high
