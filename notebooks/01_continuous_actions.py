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
# # 1. Continuous actions: why DDPG exists
#
# Q-learning and its tabular ancestors pick an action by looking at the value of
# **every** action and taking the best one: $\arg\max_a Q(s, a)$. That works when
# there are four arrows on a keyboard. It stops working when an action is a real
# number: a motor torque, a steering angle, a joint that may move by a quarter of a radian
# or by a ten-thousandth of a radian more. Between any two torques there are infinitely many others, so
# there is no list of actions to look through.
#
# This notebook makes that concrete:
#
# 1. the spaces of `Pendulum-v1`, the environment the course trains on;
# 2. what happens when you cut a continuous action into bins anyway: you lose
#    precision, and the number of actions grows as $\text{bins}^{\text{joints}}$;
# 3. a measurement of what an argmax over such a grid costs as the number of
#    joints grows, against the single forward pass that DDPG's actor needs
#    (the actor is DDPG's policy network: it maps a state straight to an action;
#    the last section says more).

# %%
import ddpg_tf  # first: importing it hides TensorFlow's start-up log lines
import time

import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np
import tensorflow as tf

from ddpg_tf import Actor, Critic
from ddpg_tf.course import budget
from ddpg_tf.networks import build_actor, build_critic

# %% [markdown]
# ## Pendulum-v1: three numbers in, one number out
#
# The pendulum starts hanging at a random angle; the agent applies a torque to
# swing it up and keep it upright. The observation is $(\cos\theta, \sin\theta, \dot\theta)$, with $\theta$ the
# pendulum's angle ($\theta = 0$ upright) and $\dot\theta$ its angular velocity, and the
# action is one torque, any real value between -2 and 2.

# %%
# NBVAL_CHECK_OUTPUT
env = gym.make("Pendulum-v1")
state_dim = env.observation_space.shape[0]
action_dim = env.action_space.shape[0]
action_low, action_high = env.action_space.low[0], env.action_space.high[0]
print(f"State dimension: {state_dim}")
print(f"Action dimension: {action_dim}")
print(f"Action range: [{action_low}, {action_high}]")

# %% [markdown]
# Both spaces are `Box` spaces: bounded boxes of real numbers. A discrete space
# (`Discrete(n)`) would list its $n$ actions; a `Box` lists only its bounds.

# %%
# NBVAL_CHECK_OUTPUT
print("observation space:", env.observation_space)
print("action space:     ", env.action_space)
print("a discrete space for comparison:", gym.spaces.Discrete(4))

# %% [markdown]
# ## Cutting the torque into bins costs precision
#
# Suppose the best action in some state is a torque of exactly 0.234. A
# discretised agent can only choose among its bin centres. To see the effect
# without any learning involved, take a made-up action value with its peak there,
# $Q(a) = -(a - 0.234)^2$, and ask a grid of $n$ evenly spaced torques in
# [-2, 2] for its best action.

# %%
# NBVAL_CHECK_OUTPUT
best = 0.234


def toy_q(actions):
    return -((actions - best) ** 2)


print(f"{'bins':>6} {'spacing':>9} {'best grid action':>17} {'error':>8}")
for bins in (5, 11, 21, 41, 101, 1001):
    grid = np.linspace(-2.0, 2.0, bins)
    chosen = grid[np.argmax(toy_q(grid))]
    print(f"{bins:>6} {grid[1] - grid[0]:>9.4f} {chosen:>17.4f} {abs(chosen - best):>8.4f}")

# %%
fine = np.linspace(-2.0, 2.0, 801)
fig, ax = plt.subplots(figsize=(7, 3.5), dpi=90)
ax.plot(fine, toy_q(fine), color="0.6", label="Q(a) = -(a - 0.234)²")
for bins, style in ((11, dict(marker="s", ms=5)), (5, dict(marker="o", ms=11, mfc="none", mew=2))):
    grid = np.linspace(-2.0, 2.0, bins)
    ax.plot(grid, toy_q(grid), ls="none", **style, label=f"{bins} bins: best = {grid[np.argmax(toy_q(grid))]:.2f}")
ax.axvline(best, color="k", lw=0.8, ls="--", label="true best action 0.234")
ax.set(title="An argmax over bins only sees the bin centres", xlabel="Action (torque)", ylabel="Q-value")
ax.legend(fontsize=8)
plt.show()

# %% [markdown]
# With 11 bins the best grid action is off by 0.166, and even 101 bins leave an
# error of 0.006 (the table above). Finer bins fix the precision, but every extra bin is one more
# action to evaluate in every state, and in Q-learning one more output to learn.

# %% [markdown]
# ## ... and the number of actions grows exponentially with joints
#
# A robot arm has one torque per joint. With $b$ bins per joint and $j$ joints the
# discretised agent must choose among $b^j$ joint actions, all of them, in every
# state, at every step. (The arm in the tutorial's application section, a Kuka
# iiwa, has 7 joints.)

# %%
# NBVAL_CHECK_OUTPUT
bin_choices = (5, 11, 21, 41)
print(f"{'joints':>6} " + " ".join(f"{f'{b} bins':>14}" for b in bin_choices))
for joints in range(1, 8):
    print(f"{joints:>6} " + " ".join(f"{b**joints:>14,}" for b in bin_choices))

# %% [markdown]
# Eleven bins per joint, a coarse grid already (steps of 0.4 on Pendulum's range),
# give 19 million actions for a 7-joint arm. A tabular method would need a table
# row of that length for every (discretised) state; a DQN-style network would need
# that many outputs. (DQN, "deep Q-network", is Q-learning with a neural network in
# place of the table: the network takes a state and has one output per action, the
# Q-value of that action, and the agent takes the action with the largest output.)

# %% [markdown]
# ## Measured: an argmax over a grid of actions
#
# Even with a critic network $Q(s, a)$ that takes the action as an input (as DDPG's
# critic does; the *critic* is the network that estimates how good an action is in a
# state, notebook 02 builds it), picking the best action by search means scoring every
# grid point.
# Below, the course's `Critic` (the tutorial's 400-300 network) scores every action
# of a grid with 7 bins per joint for one state, for one joint up to `max_joints`, and
# we record the time of that argmax. Beside it, the memory such a search needs at
# least, computed from the array sizes (not measured): the grid of actions, and per
# action the 300 activations of the critic's second layer, where the action enters,
# and its Q-value. The first layer's activations depend only on the
# state, so one copy would serve every action; the code below repeats the state per
# action and computes them per action anyway, so it uses more than that. For
# comparison, the actor answers the same question, "which action?", with a single
# forward pass whatever the number of joints.
#
# These are timings on a shared 2-core CPU machine; read them as orders of
# magnitude. (`budget(full, quick)`, from `ddpg_tf.course`, picks the first number in a
# full run and the second in the *quick mode* the tests run with, `DDPG_QUICK=1`: every
# notebook uses it to shrink its long runs, and the outputs you read are a full run's.)

# %%
bins = 7
max_joints = budget(6, 3)
state_dim_arm = 3  # any fixed-size state; its size does not change the picture


def time_call(fn, repeats):
    fn()  # warm-up (graph tracing)
    start = time.perf_counter()
    for _ in range(repeats):
        fn()
    return (time.perf_counter() - start) / repeats


rows = []
state = tf.zeros((1, state_dim_arm))
for joints in range(1, max_joints + 1):
    axis = np.linspace(-1.0, 1.0, bins, dtype=np.float32)
    grid = np.stack(np.meshgrid(*[axis] * joints, indexing="ij"), axis=-1).reshape(-1, joints)
    critic = build_critic(Critic(), state_dim_arm, joints)
    actor = build_actor(Actor(joints, 1.0), state_dim_arm)
    score = tf.function(lambda g, critic=critic: tf.argmax(critic(tf.repeat(state, tf.shape(g)[0], axis=0), g)[:, 0]))
    act = tf.function(lambda actor=actor: actor(state))
    grid_tensor = tf.constant(grid)
    repeats = 3 if len(grid) > 10_000 else 20
    argmax_s = time_call(lambda: score(grid_tensor), repeats)
    actor_s = time_call(act, 50)
    memory_mb = (grid.nbytes + len(grid) * (300 + 1) * 4) / 1e6  # float32: grid, 2nd-layer activations, Q
    rows.append((joints, len(grid), argmax_s, memory_mb, actor_s))
    print(f"{joints} joints: {len(grid):>7,} actions  argmax {argmax_s * 1e3:9.2f} ms  "
          f"memory {memory_mb:8.2f} MB  actor {actor_s * 1e3:.2f} ms")  # fmt: skip

# %%
joints_axis = [r[0] for r in rows]
fig, (ax_time, ax_mem) = plt.subplots(1, 2, figsize=(10, 3.8), dpi=90)
ax_time.semilogy(joints_axis, [r[2] * 1e3 for r in rows], "o-", label=f"argmax over {bins}^joints grid")
ax_time.semilogy(joints_axis, [r[4] * 1e3 for r in rows], "s-", label="actor: one forward pass")
ax_time.set(title="Choosing one action", xlabel="Joints (action dimensions)", ylabel="Time per state (ms, log)")
ax_time.legend()
ax_mem.semilogy(joints_axis, [r[3] for r in rows], "o-", color="C3", label="grid + activations where the action enters")
ax_mem.set(title="Memory the argmax needs (from the sizes)", xlabel="Joints (action dimensions)", ylabel="MB (log)")
ax_mem.legend()
fig.tight_layout()
plt.show()

# %% [markdown]
# Each extra joint multiplies the number of actions by the number of bins, and so the computed
# memory by exactly that factor. The time grows by less while the fixed cost of a call dominates,
# and by about the number of bins or more once the arithmetic does. The factor of each
# step, and the last one continued for one more joint:

# %%
for before, after in zip(rows, rows[1:]):
    print(f"{before[0]} -> {after[0]} joints: time x{after[2] / before[2]:.1f}, memory x{after[3] / before[3]:.1f}")
growth_time, growth_mem = rows[-1][2] / rows[-2][2], rows[-1][3] / rows[-2][3]
print(f"last measured step ({rows[-2][0]} -> {rows[-1][0]} joints): time x{growth_time:.1f}, memory x{growth_mem:.1f}")
print(f"extrapolated to {rows[-1][0] + 1} joints ({bins ** (rows[-1][0] + 1):,} actions): "
      f"~{rows[-1][2] * growth_time * 1e3:.0f} ms and ~{rows[-1][3] * growth_mem / 1e3:.1f} GB per state")  # fmt: skip

# %% [markdown]
# In this run (full mode, alone on a 2-core AMD EPYC; timings vary from run to run) the rows
# printed above show two regimes. For one to three joints the
# fixed cost of calling the network dominates and the argmax takes a few milliseconds; from
# four joints on, each joint multiplies the time by more and more, up to 526.81 ms and at
# least 144.47 MB for a single state with 6 joints (the last row). The actor's one forward
# pass stays under a millisecond throughout. One more joint would cost seconds and about a
# gigabyte per state, and Q-learning needs such a maximum at every step *and* for every sample
# of every minibatch (the `max` over next actions in its Bellman target).

# %% [markdown]
# ### Two terms: minibatch and Bellman target
#
# A **minibatch** is the small random set of stored
# steps (each a state, action, reward and next state; 64 of them in this course)
# that one gradient step learns from. The **Bellman
# target** $y$ is the number the network's $Q(s, a)$ is trained towards: the reward $r$
# of the step plus the discounted value of the best next action,
#
# $$y = r + \gamma \max_{a'} Q(s', a'),$$
#
# where the discount factor $\gamma < 1$ discounts the future and $s'$ is the next state. The
# $\max$ in it is the search over all actions measured above. Notebook 4 trains DDPG's
# critic on this target with the $\max$ replaced by the actor's choice.

# %% [markdown]
# ## What DDPG does instead
#
# DDPG never searches over actions. It learns two networks:
#
# * an **actor** $\mu(s)$ that outputs the action directly, one real number per
#   joint, squashed into the action bounds (notebook 2);
# * a **critic** $Q(s, a)$ that scores a state-action pair; the actor is trained
#   to move its output in the direction in which the critic's score rises, that is
#   along $\partial Q / \partial a$, instead of looking for the maximum by enumeration (notebook 4).
#
# The price is that the actor is only as good as the critic's gradient, which is
# why DDPG adds a replay buffer (notebook 3) and slowly moving target networks
# (notebook 4) to keep that learning stable.
