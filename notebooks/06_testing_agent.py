# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
#       format_version: '1.3'
#       jupytext_version: 1.19.6
#   kernelspec:
#     display_name: Python 3 (ipykernel)
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 06 · Testing the trained agent
#
# During training every action carries Gaussian noise, so the training rewards mix the
# policy's quality with the cost of exploring. To judge the policy itself the tutorial runs
# it **without noise**: `test_agent(agent, env, episodes=5)` plays whole 200-step episodes
# with `get_action(state, add_noise=False)` and prints each total.
#
# This notebook
#
# 1. loads the agent that notebook 05 trained (or trains the same one here if that file is
#    missing, so the notebook also runs on its own),
# 2. tests it on 10 noise-free episodes and sets the results beside the tutorial's five,
# 3. renders one episode as an animation and plots the pendulum's angle and the torque
#    the agent applied, step by step.

# %%
import base64
import os

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")  # pygame renders off-screen, no display needed

import gymnasium as gym
import imageio.v3 as iio
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import HTML, display
from PIL import Image

from ddpg_tf import test_agent
from ddpg_tf.course import budget, is_quick, load_or_train_pendulum_agent, run_dir

OUT = run_dir()
AGENT_PATH = OUT / "pendulum_agent"
print("quick mode:", is_quick(), "| agent folder:", AGENT_PATH)

# %% [markdown]
# ## Getting the agent
#
# Notebook 05 saved its agent with `agent.save`; `DDPGAgent.load` rebuilds it exactly. If
# the folder is not there, we train an agent with the same settings (seed 0, the tutorial's
# loop and defaults, 200 episodes) and save it for the notebooks after this one.

# %%
env = gym.make("Pendulum-v1")
agent = load_or_train_pendulum_agent(AGENT_PATH)
print("transitions in its replay buffer:", agent.buffer.size())

# %% [markdown]
# ## Noise-free test episodes
#
# `test_agent` seeds episode *i* with `seed + i`, so these 10 starting states are fixed
# and differ from the training run's (which used seed 0 for its first reset only).

# %%
TEST_EPISODES = budget(10, 2)
test_rewards = test_agent(agent, env, episodes=TEST_EPISODES, seed=100)
test_rewards = np.asarray(test_rewards)
print(f"\nmean {test_rewards.mean():.1f}, std {test_rewards.std():.1f}, "
      f"best {test_rewards.max():.1f}, worst {test_rewards.min():.1f}")

# %% [markdown]
# The tutorial reports five test episodes: -132, -145, -129, -137 and -132 (mean -135).
# The plot shows both sets of results on the same axis.

# %%
tutorial_tests = np.array([-132, -145, -129, -137, -132])
fig, ax = plt.subplots(figsize=(7, 3.5), dpi=90)
ax.plot(np.arange(1, len(test_rewards) + 1), test_rewards, "o-", label="this run (seed 0, test seeds 100+)")
ax.plot(np.arange(1, 6), tutorial_tests, "s--", label="tutorial's sample output")
ax.set_title("Noise-free test episodes on Pendulum-v1")
ax.set_xlabel("Test episode")
ax.set_ylabel("Total Reward")
ax.grid(alpha=0.3)
ax.legend()
plt.show()

# %% [markdown]
# Seven of the ten noise-free episodes (this run: agent of notebook 05, seed 0, test seeds
# 100-109) score between -119 and -130, the same level as the tutorial's five results
# (-129 to -145, mean -135). Three score clearly worse: -249, -248 and -313. So the mean,
# -167.6, is below the tutorial's, while the median (-125.3) is a little above it. This
# notebook does not trace the three worse episodes to their starts, but the episode below
# gives a hint: a start hanging almost straight down costs -289 even though the swing-up
# works, because the first two or three seconds of swinging are expensive. Five test
# episodes with other starts could land anywhere in this spread.

# %% [markdown]
# ## Watching one episode
#
# The package has no recording helper yet, so here is a small one: it plays one noise-free
# episode in an environment made with `render_mode="rgb_array"` and keeps the frames, the
# observations, the actions and the rewards.
#
# To show a real swing-up we pick the start: among seeds 0-99 we take the first one whose
# initial angle is within 0.3 rad of hanging straight down. Pendulum's observation is
# `[cos(theta), sin(theta), theta_dot]` with `theta = 0` upright, so the angle is
# `atan2(sin, cos)`.

# %%
def record_episode(agent, env, seed, max_steps=200):
    """Play one noise-free episode; return its frames, observations, actions and rewards."""
    state, _ = env.reset(seed=seed)
    frames, states, actions, rewards = [env.render()], [state], [], []
    for _ in range(max_steps):
        action = agent.get_action(state, add_noise=False)
        state, reward, terminated, truncated, _ = env.step(action)
        frames.append(env.render())
        states.append(state)
        actions.append(action)
        rewards.append(float(reward))
        if terminated or truncated:
            break
    return {"frames": np.asarray(frames), "states": np.asarray(states),
            "actions": np.asarray(actions), "rewards": np.asarray(rewards)}


def start_angle(seed):
    obs, _ = env.reset(seed=seed)
    return float(np.arctan2(obs[1], obs[0]))


# %%
# NBVAL_CHECK_OUTPUT
swing_seed = next(s for s in range(100) if abs(start_angle(s)) > np.pi - 0.3)
print(f"seed {swing_seed}: starts at {start_angle(swing_seed):+.2f} rad (pi = hanging down)")

# %%
render_env = gym.make("Pendulum-v1", render_mode="rgb_array")
episode = record_episode(agent, render_env, seed=swing_seed)
render_env.close()
print("frames:", episode["frames"].shape, "| total reward:", round(float(episode["rewards"].sum()), 1))

# %% [markdown]
# The GIF keeps every second frame (Pendulum steps 0.05 s, so 10 frames per second is
# real time) at 200×200 pixels, written with imageio's Pillow plugin (no ffmpeg needed).

# %%
small = [np.asarray(Image.fromarray(f).resize((200, 200), Image.LANCZOS)) for f in episode["frames"][::2]]
gif_path = OUT / "pendulum_swing_up.gif"
iio.imwrite(gif_path, small, extension=".gif", duration=100, loop=0)
gif_bytes = gif_path.read_bytes()
print(f"{gif_path}: {len(small)} frames, {len(gif_bytes) / 1024:.0f} KiB")
assert len(gif_bytes) < 1.5e6
display(HTML(f'<img src="data:image/gif;base64,{base64.b64encode(gif_bytes).decode()}" width="250">'))

# %% [markdown]
# ## Angle and torque over the episode
#
# The same episode as numbers: the angle (0 = upright, ±π = hanging down), the torque the
# actor chose (bounded by the action space, ±2), and the reward of each step.

# %%
angle = np.arctan2(episode["states"][:, 1], episode["states"][:, 0])
torque = episode["actions"][:, 0]
t = np.arange(len(angle)) * 0.05  # Pendulum's time step is 0.05 s

fig, axes = plt.subplots(3, 1, figsize=(8, 6.5), sharex=True, dpi=90)
axes[0].plot(t, angle)
axes[0].axhline(0, color="gray", lw=0.8, ls="--", label="upright")
axes[0].set_ylabel("Angle θ (rad)")
axes[0].set_ylim(-np.pi - 0.2, np.pi + 0.2)
axes[0].legend(loc="best")
axes[1].step(t[1:], torque, where="pre", color="tab:orange")
axes[1].axhline(agent.action_high[0], color="gray", lw=0.8, ls=":", label="torque bounds")
axes[1].axhline(agent.action_low[0], color="gray", lw=0.8, ls=":")
axes[1].set_ylabel("Torque (N·m)")
axes[1].legend(loc="best")
axes[2].plot(t[1:], episode["rewards"], color="tab:green")
axes[2].set_ylabel("Reward per step")
axes[2].set_xlabel("Time (s)")
axes[0].set_title(f"One noise-free episode (seed {swing_seed}), total reward {episode['rewards'].sum():.0f}")
for a in axes:
    a.grid(alpha=0.3)
fig.tight_layout()
plt.show()

# %%
upright = np.abs(angle) < 0.1
first_up = int(np.argmax(upright)) if upright.any() else None
print("first step within 0.1 rad of upright:", first_up,
      f"({first_up * 0.05:.2f} s)" if first_up is not None else "")
if first_up is not None:
    print(f"steps within 0.1 rad from then on: {upright[first_up:].mean():.0%}")
    print(f"mean |torque| before: {np.abs(torque[:first_up]).mean():.2f}, "
          f"after: {np.abs(torque[first_up:]).mean():.2f}")
print(f"steps at the torque bound (|torque| > 1.99): {(np.abs(torque) > 1.99).sum()} of {len(torque)}")

# %% [markdown]
# What the plots show for this episode (start +2.87 rad, almost hanging down):
#
# * **Pumping energy.** The torque alone (at most 2 N·m) cannot lift the pendulum
#   straight up, and the agent does not try. It pushes one way, lets the pendulum swing
#   through the bottom (the angle jumps between +π and -π there) up to about -1.8 rad on
#   the other side, then pushes the other way during the swing back, with the torque near
#   its bounds. On the second swing the pendulum goes over the top: it is within 0.1 rad
#   of upright after 55 steps (2.75 s). The reward shows the cost: about -8 to -13 per
#   step while swinging, almost 0 once upright.
# * **Holding.** From then on 98 % of the steps stay within 0.1 rad of upright; the angle
#   settles slightly to the positive side of 0 rather than exactly on it. The torque
#   does not settle to a small constant: it switches between about +2 and -1.5 from step
#   to step (mean |torque| 1.54 after reaching the top, against 1.78 before). The policy
#   behaves like a bang-bang controller that chatters, and Pendulum's small torque penalty
#   (0.001 · torque²) makes that cheap. A smoother controller would score a little better;
#   notebook 08's maps show where the policy's switching line runs.

# %%
env.close()
