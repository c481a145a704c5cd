"""Watch an agent: one noise-free episode written as a GIF, with no ffmpeg needed."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import imageio.v2 as imageio
import numpy as np

from ddpg_tf.agent import DDPGAgent


def record_episode(
    agent: DDPGAgent,
    env: Any,
    path: str | os.PathLike,
    max_steps: int = 200,
    seed: int | None = None,
    fps: int = 30,
    every: int = 1,
) -> float:
    """Play one noise-free episode, save its frames to the GIF ``path``, return its total reward.

    ``env`` must be made with ``render_mode="rgb_array"``; ``every=2`` keeps every
    second frame (a smaller file; the GIF then plays at ``fps / every`` frames of
    simulated time per second of real time, i.e. at the original speed).
    """
    if getattr(env, "render_mode", None) != "rgb_array":
        raise ValueError(
            f"record_episode needs an environment made with render_mode='rgb_array', "
            f"got render_mode={getattr(env, 'render_mode', None)!r}"
        )
    if every < 1 or fps < 1:
        raise ValueError(f"need every >= 1 and fps >= 1, got every={every}, fps={fps}")
    state, _ = env.reset(seed=seed)
    frames = [env.render()]
    total = 0.0
    for step in range(max_steps):
        state, reward, terminated, truncated, _ = env.step(agent.get_action(state, add_noise=False))
        total += float(reward)
        if (step + 1) % every == 0:
            frames.append(env.render())
        if terminated or truncated:
            break
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    imageio.mimsave(path, [np.asarray(frame, dtype=np.uint8) for frame in frames],
                    duration=1000.0 * every / fps, loop=0)  # fmt: skip
    return total
