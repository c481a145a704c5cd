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
# 2. tests it on noise-free episodes and sets the results beside the tutorial's,
# 3. tests it from 100 more start states, to show why the same agent's test mean differs
#    between this notebook and the README,
# 4. renders one episode as an animation and plots the pendulum's angle and the torque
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
# the folder is not there, we train an agent with the same settings (the same seed, the
# tutorial's loop and defaults) and save it for the notebooks after this one.

# %%
env = gym.make("Pendulum-v1")
agent = load_or_train_pendulum_agent(AGENT_PATH)
print("transitions in its replay buffer:", agent.buffer.size())

# %% [markdown]
# ## Noise-free test episodes
#
# `test_agent` seeds episode *i* with `seed + i`, so these starting states are fixed
# and differ from the training run's (which used seed 0 for its first reset only).

# %%
TEST_EPISODES = budget(10, 2)
test_rewards = test_agent(agent, env, episodes=TEST_EPISODES, seed=100)
test_rewards = np.asarray(test_rewards)
print(f"\nmean {test_rewards.mean():.1f}, median {np.median(test_rewards):.1f}, std {test_rewards.std():.1f}, "
      f"best {test_rewards.max():.1f}, worst {test_rewards.min():.1f}")

# %% [markdown]
# The tutorial reports five test episodes (listed in the cell below), mean -135.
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
# Seven of the ten noise-free episodes score at the level of the tutorial's five
# results. The other three score about twice as badly or worse (the three low points of
# the plot). So the mean, -166.1, is below the tutorial's, while the median, -125.0, is a
# little above it. The next section traces the spread to the episodes' start states.

# %% [markdown]
# ## One agent, many scores: the start state decides
#
# This same agent (trained by notebook 05) is tested elsewhere in the project too, on
# other start states: `make train` plays five test episodes and the README's learning table
# ten (its seed-0 row), each from environment seeds of its own (the first lines below name
# them). On this machine's CPU `make train`, `benchmarks/learning.py` and notebook 05 train
# it to the same policy, so the cell below, replaying those test sets, gives the
# README's figures exactly, both well above the mean here. Only the start states differ.
# Pendulum starts each episode at an angle drawn uniformly from $[-\pi, \pi]$ and an angular
# velocity from [-1, 1] rad/s. To see how much the start decides, the cell also plays 100
# more noise-free episodes and keeps each one's start angle, start velocity and return.

# %%
def start_state(seed):
    """Pendulum's start angle (0 = upright, ±π = hanging down) and angular velocity for this reset seed."""
    obs, _ = env.reset(seed=seed)
    return float(np.arctan2(obs[1], obs[0])), float(obs[2])


def start_angle(seed):
    return start_state(seed)[0]


def returns_from(first_seed, episodes):
    """Noise-free returns of `episodes` test episodes with seeds first_seed, first_seed + 1, ..."""
    return np.asarray(test_agent(agent, env, episodes=episodes, seed=first_seed, verbose=False))


SWEEP_EPISODES = budget(100, 3)
test_sets = {
    "this notebook (seeds 100-109)": (100, test_rewards),
    "make train (seeds 10 000-10 004)": (10_000, returns_from(10_000, budget(5, 1))),
    "README table (seeds 10 000-10 009)": (10_000, returns_from(10_000, budget(10, 2))),
}
for name, (_, returns) in test_sets.items():
    print(f"{name:<36} mean {returns.mean():8.2f} over {len(returns)} episodes")
sweep_starts = np.array([start_state(seed) for seed in range(SWEEP_EPISODES)])
sweep_returns = returns_from(0, SWEEP_EPISODES)
print(f"\n{SWEEP_EPISODES} more starts (seeds 0-{SWEEP_EPISODES - 1}): mean {sweep_returns.mean():.1f}, "
      f"median {np.median(sweep_returns):.1f}, best {sweep_returns.max():.1f}, worst {sweep_returns.min():.1f}")
far = np.abs(sweep_starts[:, 0])
for low, high in ((0, 0.5), (0.5, 1.5), (1.5, 2.5), (2.5, np.pi)):
    inside = (far >= low) & (far < high)
    if inside.any():
        print(f"  start |angle| in [{low:.1f}, {high:.1f}) rad: {inside.sum():3d} episodes, "
              f"returns {sweep_returns[inside].min():8.1f} to {sweep_returns[inside].max():7.1f}")

# %% [markdown]
# The same starts grouped the other way round, by the level of their return, with the
# start angles each level covers; then the three small test sets episode by episode.

# %%
LEVELS = {"caught at once (above -20)": (-20, 0), "one swing (-200 to -20)": (-200, -20),
          "long swing-up (below -200)": (-np.inf, -200)}
for name, (low, high) in LEVELS.items():
    inside = (sweep_returns > low) & (sweep_returns <= high)
    if inside.any():
        print(f"{name:<28} {inside.sum():3d} starts, |angle| {far[inside].min():.2f} to {far[inside].max():.2f} rad, "
              f"returns {sweep_returns[inside].min():7.1f} to {sweep_returns[inside].max():6.1f}")
for name, (first, returns) in test_sets.items():
    episodes = ", ".join(f"{start_angle(first + i):+.2f} rad: {r:.2f}" for i, r in enumerate(returns))
    print(f"\n{name}\n  {episodes}")

# %%
fig, ax = plt.subplots(figsize=(8, 4), dpi=90)
points = ax.scatter(sweep_starts[:, 0], sweep_returns, c=sweep_starts[:, 1], cmap="coolwarm", vmin=-1, vmax=1,
                    s=22, label=f"{SWEEP_EPISODES} starts, seeds 0-{SWEEP_EPISODES - 1}")
fig.colorbar(points, ax=ax, label="start angular velocity (rad/s)")
# make train's 5 episodes are the first 5 of the README table's 10, so two of the three sets are drawn
drawn = (("this notebook (seeds 100-109)", "s", "k"), ("README table (seeds 10 000-10 009)", "D", "C2"))
for name, marker, colour in drawn:
    first, returns = test_sets[name]
    angles = [start_angle(first + i) for i in range(len(returns))]
    ax.scatter(angles, returns, marker=marker, s=60, facecolors="none", edgecolors=colour, linewidths=1.5,
               label=f"{name}: mean {returns.mean():.1f}")
ax.set_xticks([-np.pi, -np.pi / 2, 0, np.pi / 2, np.pi], ["-π\n(down)", "-π/2", "0\n(upright)", "π/2", "π\n(down)"])
ax.set(title="Noise-free return of one agent against its start angle", xlabel="start angle θ",
       ylabel="Total reward (200 steps)")
ax.grid(alpha=0.3)
ax.legend(fontsize=8, loc="lower center")
plt.show()

# %% [markdown]
# The return is set almost entirely by the start angle, and it comes in three levels (the
# table above the plot):
#
# * **caught at once**: starts within about half a radian of upright, which the agent catches
#   without a swing and loses only a few points. Not every start that close is caught: from
#   about a quarter radian out, some land in the next level;
# * **one swing**: most starts, out to 2.17 rad on either side, at the level of the
#   tutorial's five test results;
# * **long swing-up**: the starts nearer hanging down, from 2.21 rad out, which need a
#   longer swing-up. The agent switches from one swing to the longer one between those
#   two angles; no start of the sweep falls in between.

# %% [markdown]
# ### Why the three small test sets differ
#
# They differ only in how many of their few starts fall in each level (the episode-by-episode
# lines above the plot). This notebook's seeds drew three long swing-up starts (the three
# low squares), so their mean is -166.1. The README's ten (diamonds) hold one such start and
# two near upright, hence -110.76; `make train`'s five are the first five of those ten, with
# one of the near-upright starts but not the long swing-up, hence -99.13. Over the whole
# sweep the same agent averages -141.2. A mean over a handful of test episodes therefore
# says as much about the draw of start states as about the policy: to compare two agents,
# test them on the same start states, and on many.

# %% [markdown]
# ## Watching one episode
#
# The package's `ddpg_tf.record_episode` plays a noise-free episode and writes it to a GIF
# (`make train` uses it), but it returns only the total reward. The plots further down
# also need the angle, the torque and the reward of every step, so this notebook uses a
# small helper of its own: it plays one noise-free episode in an environment made with
# `render_mode="rgb_array"` and keeps the frames, the observations, the actions and the
# rewards.
#
# To show a real swing-up we pick the start: among the sweep's seeds we take the first one
# whose initial angle is within 0.3 rad of hanging straight down. Pendulum's observation is
# $[\cos\theta, \sin\theta, \dot\theta]$ with $\theta = 0$ upright, so the angle is
# $\theta = \operatorname{atan2}(\sin\theta, \cos\theta)$.

# %%
def play_and_keep(agent, env, seed, max_steps=200):
    """Play one noise-free episode; keep its frames and, for the plots, every step's observation, action, reward."""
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


# %%
# NBVAL_CHECK_OUTPUT
swing_seed = next(s for s in range(100) if abs(start_angle(s)) > np.pi - 0.3)
print(f"seed {swing_seed}: starts at {start_angle(swing_seed):+.2f} rad (pi = hanging down)")

# %%
render_env = gym.make("Pendulum-v1", render_mode="rgb_array")
episode = play_and_keep(agent, render_env, seed=swing_seed)
render_env.close()
print("frames:", episode["frames"].shape, "| total reward:", round(float(episode["rewards"].sum()), 1))

# %% [markdown]
# The GIF keeps every second frame (Pendulum steps 0.05 s, so 10 frames per second is
# real time), written with imageio's Pillow plugin (no ffmpeg needed).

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
# The same episode as numbers: the angle ($\theta = 0$ upright, $\theta = \pm\pi$ hanging down), the torque the
# actor chose (bounded by the action space, $\pm 2$), and the reward of each step.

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
    swinging, holding = episode["rewards"][:first_up], episode["rewards"][first_up:]
    if len(swinging):
        print(f"reward per step before: {swinging.min():.2f} to {swinging.max():.2f} (mean {swinging.mean():.2f}); "
              f"after: {holding.min():.2f} to {holding.max():.2f} (mean {holding.mean():.3f})")
print(f"steps at the torque bound (|torque| > 1.99): {(np.abs(torque) > 1.99).sum()} of {len(torque)}")
rewards = episode["rewards"]
dips = [i for i in range(1, len(rewards) - 1) if rewards[i] < -9 and rewards[i] <= rewards[i - 1] and rewards[i] <= rewards[i + 1]]
# Pendulum's reward for a step, from the state before it: -(theta^2 + 0.1 * thetadot^2 + 0.001 * torque^2)
formula = -(angle[:-1] ** 2 + 0.1 * episode["states"][:-1, 2] ** 2 + 0.001 * torque**2)
print(f"reward = -(theta^2 + 0.1 thetadot^2 + 0.001 torque^2): largest difference from the episode's "
      f"rewards {np.abs(formula - rewards).max():.0e}")
print("lowest rewards of each pass through the bottom:", ", ".join(f"{rewards[i]:.1f} (step {i})" for i in dips))
tops = [i for i in range(1, first_up or len(rewards) - 1) if rewards[i] >= rewards[i - 1] and rewards[i] >= rewards[i + 1]]
print(f"reward at the start {rewards[0]:.1f}; highest between the passes:",
      ", ".join(f"{rewards[i]:.1f} (step {i}, angle {angle[i]:+.2f} rad)" for i in tops))
print(f"last 50 steps: angle {angle[-50:].min():+.3f} to {angle[-50:].max():+.3f} rad, "
      f"torque {torque[-50:].min():+.2f} to {torque[-50:].max():+.2f}")

# %% [markdown]
# ### What the plots show: pumping energy
#
# This episode starts almost hanging down. The torque alone (at most 2 N·m) cannot lift
# the pendulum straight up, and the agent does not try. It pushes one way, lets the
# pendulum swing through the bottom (the angle jumps between $+\pi$ and $-\pi$ there) and
# up the other side, and pushes the other way on the swing back, with the torque at a bound
# on 22 steps and chattering between its lower bound and small positive values before it
# settles. After the second pass through the bottom the pendulum rises to upright: it is
# within 0.1 rad after 67 steps. The reward shows the cost: it is lowest as the pendulum
# passes the bottom with speed, highest at the tops of the swings, and far below the
# holding level until the pendulum is up (the lines printed above give the values).

# %% [markdown]
# ### What the plots show: holding
#
# From then on every step stays within 0.1 rad of upright. The torque settles (its mean
# size falls to a small fraction of the swing-up's) to a constant -0.16 over the last 50
# steps, and the pendulum rests at +0.033 rad, not exactly upright: at that angle gravity's
# pull ($15 \sin\theta$ in gymnasium's dynamics) and the torque ($3 \cdot$ torque) cancel.
# Holding there costs almost nothing per step (the mean is printed above), because the
# reward, $-(\theta^2 + 0.1\,\dot\theta^2 + 0.001\,\text{torque}^2)$ (checked against the
# episode's rewards above), charges a small angle and a small torque almost nothing:
# nothing pushes the policy to hold exactly upright. Notebook 08's maps show the policy
# over every state.

# %%
env.close()
