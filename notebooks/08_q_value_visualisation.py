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
# # 08 · Looking inside the critic and the actor
#
# The tutorial's last exercise suggests plotting $Q(s, a)$ against the action for one state
# (title `Q-value Function`, x `Action`, y `Q-value`). Its helper sweeps the action over
# `[-action_high, action_high]` using a global variable and assumes one action dimension.
# Here the sweep uses the agent's own bounds, `agent.action_low` and `agent.action_high`,
# so it is right for any box of actions, and it varies one chosen dimension while the
# others stay at the actor's choice.
#
# We look at two things, each before and after training:
#
# 1. **$Q$ against the action** for three hand-picked states (hanging down, upright,
#    sideways), with the actor's own action marked on each curve. If the actor has learned
#    what the critic believes, its mark sits at (or near) the top of the curve.
# 2. **Maps over the whole state space.** A Pendulum state is fixed by the angle $\theta$
#    ($\theta = 0$ upright, $\theta = \pm\pi$ hanging down) and the angular velocity $\dot\theta$ (between -8 and 8 rad/s);
#    the observation is $[\cos\theta, \sin\theta, \dot\theta]$. On a grid of $(\theta, \dot\theta)$ we draw the policy's
#    torque and the value the critic gives that action, $Q(s, \mu(s))$.
#
# The "before" agent is `DDPGAgent.from_env(env, seed=0)`: the same initial weights the
# training run of notebook 05 started from. The "after" agent is the one notebook 05 saved.

# %%

import ddpg_tf  # first: importing it hides TensorFlow's start-up log lines
import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np
import tensorflow as tf

from ddpg_tf import DDPGAgent
from ddpg_tf.course import is_quick, load_or_train_pendulum_agent, run_dir

AGENT_PATH = run_dir() / "pendulum_agent"
env = gym.make("Pendulum-v1")

untrained = DDPGAgent.from_env(env, seed=0)
trained = load_or_train_pendulum_agent(AGENT_PATH)
print("quick mode:", is_quick())

# %% [markdown]
# ## Q against the action, for any action bounds
#
# `q_curve` builds a batch of copies of one state, sets action dimension `dim` to evenly
# spaced values between that dimension's low and high bound (the other dimensions keep the
# actor's action), and asks the critic for all of them in one call.

# %%
def observation(theta, theta_dot):
    """Pendulum's observation [cos θ, sin θ, θ̇] (θ = 0 upright)."""
    return np.array([np.cos(theta), np.sin(theta), theta_dot], dtype=np.float32)


def q_curve(agent, state, dim=0, num=201):
    """Actions along dimension `dim` of the agent's own bounds, and Q(state, action) for each."""
    state = np.asarray(state, dtype=np.float32)
    chosen = agent.get_action(state, add_noise=False)
    values = np.linspace(agent.action_low[dim], agent.action_high[dim], num, dtype=np.float32)
    actions = np.tile(chosen, (num, 1))
    actions[:, dim] = values
    q = agent.critic(np.tile(state, (num, 1)), actions).numpy()[:, 0]
    chosen_q = float(agent.critic(state[None], chosen[None]).numpy()[0, 0])
    return values, q, float(chosen[dim]), chosen_q


STATES = {
    "hanging down, still (θ=π, θ̇=0)": observation(np.pi, 0.0),
    "upright, still (θ=0, θ̇=0)": observation(0.0, 0.0),
    "sideways, still (θ=π/2, θ̇=0)": observation(np.pi / 2, 0.0),
}

# %%
# NBVAL_CHECK_OUTPUT
# The sweep follows the agent's bounds. An agent with lopsided bounds shows it:
lopsided = DDPGAgent(3, 1, action_high=[1.5], action_low=[-0.5], seed=0)
values, _, chosen, _ = q_curve(lopsided, observation(0.0, 0.0), num=5)
print("sweep:", values, "| actor's action inside it:", bool(values[0] <= chosen <= values[-1]))
values, _, _, _ = q_curve(untrained, observation(0.0, 0.0), num=5)
print("Pendulum sweep:", values)

# %%
fig, axes = plt.subplots(2, 3, figsize=(13, 7), dpi=85)
colors = ["tab:blue", "tab:orange", "tab:green"]
for row, (label, agent) in enumerate([("before training", untrained), ("after training", trained)]):
    for col, ((name, state), color) in enumerate(zip(STATES.items(), colors)):
        ax = axes[row, col]
        actions, q, chosen, chosen_q = q_curve(agent, state)
        ax.plot(actions, q, color=color, label="Q(s, a)")
        ax.plot(chosen, chosen_q, "o", color=color, markersize=8, markeredgecolor="black", label="actor's action")
        ax.set_title(f"Q-value Function, {label}\n{name}", fontsize=10)
        ax.set_xlabel("Action")
        ax.set_ylabel("Q-value")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
fig.tight_layout()
plt.show()

# %% [markdown]
# Each panel has its own y-axis: after training the three states differ by about a hundred
# or more in $Q$, while along one curve $Q$ changes by much less. The table gives the
# numbers behind the panels.

# %%
print(f"{'state':<34} {'agent':<9} {'actor a':>8} {'Q(s,a)':>8} {'argmax Q':>9} {'min Q':>8} {'max Q':>8} "
      f"{'Q range':>8}")  # fmt: skip
for name, state in STATES.items():
    for label, agent in [("before", untrained), ("after", trained)]:
        actions, q, chosen, chosen_q = q_curve(agent, state)
        print(f"{name:<34} {label:<9} {chosen:8.2f} {chosen_q:8.2f} {actions[q.argmax()]:9.2f} "
              f"{q.min():8.2f} {q.max():8.2f} {q.max() - q.min():8.2f}")

# %% [markdown]
# **Before training** (top row) the three curves fall almost straight from their highest
# value at action -2 to about 0 at +2 (the table's max Q and min Q): values that say nothing
# about Pendulum, about the same for all states. The actor's actions sit in the middle, not
# at the curves' maximum.

# %% [markdown]
# ### After training
#
# In the bottom row the levels tell the states apart: the actor's action is worth most
# upright and still, less sideways and least hanging down and still (the table above), the
# order of how much work (and negative reward) lies ahead. Along one curve $Q$ changes far
# less, and the shapes differ:
#
# * hanging down, $Q$ is highest at -2 and falls to its lowest at a small positive torque,
#   then climbs part of the way back towards +2; the actor picks that bound, the curve's
#   maximum (a full push to start a swing);
# * sideways, $Q$ rises gently with the torque to its top at +1.22; the actor picks -0.27,
#   which the critic values a little lower than its top (the table above). The actor
#   follows the critic's gradient and has not reached the critic's maximum everywhere;
# * upright, the curve is flat over almost all torques and drops only at the ends; the
#   actor's action sits on the flat part, at the curve's top to two decimals, so the
#   critic barely distinguishes the torques there.

# %% [markdown]
# ### A value above what is possible
#
# Pendulum's rewards are never positive, so the true value
# of every state is at most 0, yet the critic gives the upright state +1.64 (and some
# states on the grid below more still). The trained critic overestimates, here by at least
# that much; overestimation is a known weakness of DDPG's critic (TD3 was designed to
# reduce it).

# %% [markdown]
# ## Maps of the policy and its value over the state space
#
# A 121 × 121 grid of angles in $[-\pi, \pi]$ and angular velocities in $[-8, 8]$ covers every state
# Pendulum can be in. One batched call of the actor gives the torque at each grid point, one
# call of the critic gives $Q(s, \mu(s))$, the value of following the policy from there.

# %%
N = 121
thetas = np.linspace(-np.pi, np.pi, N, dtype=np.float32)
theta_dots = np.linspace(-8.0, 8.0, N, dtype=np.float32)
TH, TD = np.meshgrid(thetas, theta_dots)  # rows: velocity, columns: angle
grid_states = np.stack([np.cos(TH), np.sin(TH), TD], axis=-1).reshape(-1, 3)


def policy_maps(agent):
    """The actor's first action dimension and Q(s, actor(s)) on the grid."""
    states = tf.constant(grid_states)
    actions = agent.actor(states)
    q = agent.critic(states, actions)
    return actions.numpy()[:, 0].reshape(N, N), q.numpy()[:, 0].reshape(N, N)


maps = {label: policy_maps(agent) for label, agent in [("before training", untrained), ("after training", trained)]}

# %%
extent = [-np.pi, np.pi, -8, 8]
fig, axes = plt.subplots(2, 2, figsize=(11, 8.5), dpi=85)
for col, (label, (torque, value)) in enumerate(maps.items()):
    im = axes[0, col].imshow(torque, origin="lower", extent=extent, aspect="auto", cmap="coolwarm",
                             vmin=float(trained.action_low[0]), vmax=float(trained.action_high[0]))
    fig.colorbar(im, ax=axes[0, col], label="torque actor(s) (N·m)")
    axes[0, col].set_title(f"Policy: torque ({label})")
    im = axes[1, col].imshow(value, origin="lower", extent=extent, aspect="auto", cmap="viridis")
    fig.colorbar(im, ax=axes[1, col], label="Q(s, actor(s))")
    axes[1, col].set_title(f"Value of the policy ({label})")
for ax in axes.flat:
    ax.set_xlabel("Angle θ (rad), 0 = upright")
    ax.set_ylabel("Angular velocity θ̇ (rad/s)")
    ax.set_xticks([-np.pi, -np.pi / 2, 0, np.pi / 2, np.pi], ["-π", "-π/2", "0", "π/2", "π"])
fig.tight_layout()
plt.show()

# %% [markdown]
# A few numbers read off the same grids, so that the description below rests on data:

# %%
for label, (torque, value) in maps.items():
    print(f"{label}: torque range [{torque.min():.2f}, {torque.max():.2f}], "
          f"{(np.abs(torque) > 1.9).mean():.0%} of states within 0.1 of a bound; "
          f"Q range [{value.min():.1f}, {value.max():.1f}]")

torque, value = maps["after training"]
i0 = np.argmin(np.abs(theta_dots))  # the row θ̇ ≈ 0
j_up = np.argmin(np.abs(thetas))
best = np.unravel_index(value.argmax(), value.shape)
print(f"\nafter training: highest Q at θ={thetas[best[1]]:+.2f}, θ̇={theta_dots[best[0]]:+.2f}; "
      f"Q upright and still: {value[i0, j_up]:.1f}; Q hanging down and still: {value[i0, 0]:.1f}")
near_up = np.abs(TH) < 0.5
print("near upright (|θ| < 0.5), correlation of torque with θ:",
      f"{np.corrcoef(torque[near_up], TH[near_up])[0, 1]:+.2f},",
      f"with θ̇: {np.corrcoef(torque[near_up], TD[near_up])[0, 1]:+.2f}")
low_half = np.abs(TH) > np.pi / 2
print("lower half (|θ| > π/2), share of states where the torque has the sign of θ̇:",
      f"{(np.sign(torque[low_half]) == np.sign(TD[low_half])).mean():.0%}")

# %% [markdown]
# **Before training** the policy map is a smooth, almost uniform wash of small positive
# torques (their range is printed above) and the value map is nearly flat: the untrained
# networks encode nothing about the pendulum.
#
# **After training**, read from the plots and the numbers above:
#
# * **The policy is mostly bang-bang.** 74 % of the grid's states get a torque within 0.1
#   of $\pm 2$; the map is red and blue regions with sharp edges between them.
# * **Near upright it brakes the motion.** Around $\theta = 0$ a boundary runs diagonally
#   past the origin: above it (spinning with $\dot\theta > 0$) the torque is -2, below it +2.
#   For $\lvert\theta\rvert < 0.5$ the torque's correlation with $\dot\theta$ is -0.87 while
#   with $\theta$ it is only -0.14, so close to the top the policy mainly pushes against the
#   angular velocity. Beside the origin the boundary opens into a pale patch of small
#   torques, where the still, upright state lies (its torque is in the table further up):
#   there the policy changes smoothly instead of switching between the bounds, and
#   [notebook 06's episode](06_testing_agent.ipynb) ends in that patch, holding a small,
#   steady torque.

# %% [markdown]
# ### Pumping below, and the value map
#
# * **In the lower half it pumps energy.** For $\lvert\theta\rvert > \pi/2$, 73 % of the
#   states get a torque with the same sign as $\dot\theta$: the agent pushes along the
#   motion and the swings grow, as in notebook 06's episode. It is not the rule everywhere:
#   at high speeds parts of the lower half get the opposite sign.
# * **The value map has a bright diagonal band** through the upright state, from
#   ($\theta < 0$, $\dot\theta > 0$) to ($\theta > 0$, $\dot\theta < 0$): states moving
#   *towards* upright are worth almost as much as being there. The darkest regions are near
#   hanging down with little speed ($\theta = \pm\pi$, $\dot\theta \approx 0$), the states
#   that need the longest swing-up (the values are printed above). The highest value on the
#   grid is at $\theta = -0.42$, $\dot\theta = +0.80$, on the band, not exactly at upright,
#   and that positive maximum (+3.8) is the overestimation seen in the curves.
#
# One agent, one seed: another run would draw its switching lines differently; the
# pattern of braking near the top and pumping below is what to look for.

# %%
env.close()
