"""Shared fixtures: small fake environments whose every step is known."""

from __future__ import annotations

import os
import sys
from pathlib import Path

os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "2")

import gymnasium as gym  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from gymnasium import spaces  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))  # the tutorial's original, for the "before" side


class CountdownEnv(gym.Env):
    """Terminates after ``terminate_after`` steps; observations are the step count."""

    metadata: dict = {"render_modes": []}

    def __init__(self, terminate_after: int = 5, low=(-2.0,), high=(2.0,)) -> None:
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(2,), dtype=np.float32)
        self.action_space = spaces.Box(np.array(low, np.float32), np.array(high, np.float32), dtype=np.float32)
        self.terminate_after = terminate_after
        self.t = 0

    def _obs(self) -> np.ndarray:
        return np.array([self.t, 1.0], dtype=np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.t = 0
        return self._obs(), {}

    def step(self, action):
        self.t += 1
        return self._obs(), -float(np.sum(np.square(action))), self.t >= self.terminate_after, False, {}


@pytest.fixture(autouse=True)
def xla_where_marked(request, monkeypatch):
    """The suite's agents skip XLA unless asked (conftest.py); a test marked ``xla`` gets XLA's default back."""
    if request.node.get_closest_marker("xla"):
        from ddpg_tf.hyperparameters import JIT_COMPILE_VARIABLE

        monkeypatch.setenv(JIT_COMPILE_VARIABLE, "1")


@pytest.fixture
def countdown_env():
    return CountdownEnv


@pytest.fixture(scope="session")
def pendulum():
    return lambda: gym.make("Pendulum-v1")


@pytest.fixture
def small_agent_kwargs():
    """Small networks: the tests check logic, not capacity, and stay fast."""
    return {"hidden_units": (32, 32), "seed": 0}
