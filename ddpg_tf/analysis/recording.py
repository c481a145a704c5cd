"""Watch an agent: one noise-free episode written as a GIF, with no ffmpeg needed."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import imageio.v2 as imageio
import numpy as np

from ddpg_tf.agent import DDPGAgent
from ddpg_tf.episodes import episode_limit


def render_off_screen_when_headless() -> None:
    """Let pygame (gymnasium's classic-control and Box2D renderers) start quietly without a display.

    ``render_mode="rgb_array"`` draws off-screen, yet ``pygame.init()`` still starts
    SDL's video drivers; with no display, its Wayland driver prints ``error:
    XDG_RUNTIME_DIR is invalid or not set in the environment.`` straight to stderr.
    SDL's ``dummy`` driver renders the same frames without looking for a display.
    Only where there is none (no ``DISPLAY``, no ``WAYLAND_DISPLAY``, so no window
    could open anyway), only if ``SDL_VIDEODRIVER`` is unset, and effective only
    before pygame's video starts (SDL reads the setting then).
    """
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        os.environ.setdefault("SDL_VIDEODRIVER", "dummy")


def record_episode(
    agent: DDPGAgent,
    env: Any,
    path: str | os.PathLike,
    max_steps: int | None = None,
    seed: int | None = None,
    fps: int = 30,
    every: int = 1,
) -> float:
    """Play one noise-free episode, save its frames to the GIF ``path``, return its total reward.

    :param agent: the agent that acts (without noise).
    :param env: an environment made with ``render_mode="rgb_array"``.
    :param path: the GIF file to write.
    :param max_steps: steps at most; ``None`` means the environment's time limit.
    :param seed: seed of the episode's reset.
    :param fps: frames per second of the simulation, as the GIF plays them.
    :param every: keep every ``every``-th frame (a smaller file; the GIF then shows
        ``fps / every`` frames per second, so it still plays at the original speed).
    """
    if getattr(env, "render_mode", None) != "rgb_array":
        raise ValueError(
            f"record_episode needs an environment made with render_mode='rgb_array', "
            f"got render_mode={getattr(env, 'render_mode', None)!r}"
        )
    if every < 1 or fps < 1:
        raise ValueError(f"need every >= 1 and fps >= 1, got every={every}, fps={fps}")
    max_steps = episode_limit(env, max_steps)
    render_off_screen_when_headless()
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
