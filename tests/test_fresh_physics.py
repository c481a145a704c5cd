"""ddpg_tf.envs.fresh_physics: with a new Box2D world at each reset, a fresh environment repeats a long-lived one."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from ddpg_tf.callbacks import environment_generators, restore_environment_generators
from ddpg_tf.envs.fresh_physics import FreshPhysicsOnReset


def observations_after_history(fresh_physics: bool) -> tuple[np.ndarray, np.ndarray]:
    """A long-lived BipedalWalker and a new one with its generators, driven by the same actions."""
    wrap = FreshPhysicsOnReset if fresh_physics else (lambda env: env)
    old = wrap(gym.make("BipedalWalker-v3"))
    old.reset(seed=0)
    rng = np.random.default_rng(1)
    for _ in range(10):  # a history of short episodes
        for _ in range(100):
            _, _, terminated, truncated, _ = old.step(rng.uniform(-1, 1, 4).astype(np.float32))
            if terminated or truncated:
                break
        old.reset()
    new = wrap(gym.make("BipedalWalker-v3"))
    new.reset(seed=123)
    restore_environment_generators(new, environment_generators(old))
    runs = []
    for env in (old, new):
        observation, _ = env.reset()
        seen = [observation]
        for action in np.random.default_rng(2).uniform(-1, 1, (300, 4)).astype(np.float32):
            observation, _, terminated, truncated, _ = env.step(action)
            seen.append(observation)
            if terminated or truncated:
                break
        runs.append(np.array(seen))
    return runs[0], runs[1]


def test_a_fresh_world_at_each_reset_makes_a_new_environment_repeat_an_old_one():
    old, new = observations_after_history(fresh_physics=True)
    assert old.shape == new.shape and np.array_equal(old, new)


def test_without_it_the_old_worlds_history_shows():
    """Why the wrapper exists: Box2D's world remembers earlier episodes (the reason resuming is not exact)."""
    old, new = observations_after_history(fresh_physics=False)
    assert old.shape != new.shape or not np.array_equal(old, new)


def test_a_task_without_a_box2d_world_is_refused():
    with pytest.raises(ValueError, match="no Box2D world"):
        FreshPhysicsOnReset(gym.make("Pendulum-v1"))
