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
# # 3. Experience replay
#
# DDPG learns *off-policy*: the critic can learn from any transition
# $(s, a, r, s', d)$ (state, action, reward, next state, and $d$, the `done` flag:
# 1 if the episode terminated at $s'$, else 0; notebook 4 says which endings count),
# whoever chose the action. So instead of learning from the
# step it has just taken, the agent keeps its transitions in a **replay buffer** and
# trains on minibatches drawn at random from it. That does three things:
#
# 1. it **breaks the correlation** between consecutive steps, which otherwise feed
#    the network one slowly drifting region of the state space after another;
# 2. it **reuses** every transition in many updates;
# 3. it **steadies the gradients**, since each batch mixes many situations.
#
# The tutorial's buffer is a `deque` of Python tuples. The course's `ReplayBuffer`
# keeps the tutorial's interface (`add`, `sample`, `size`) but stores transitions in
# one preallocated numpy array used as a ring. This notebook shows how the ring
# works, measures the correlation that sampling removes, and measures the memory of
# both buffers.

# %%
import sys
import time
from pathlib import Path

import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np

from ddpg_tf import ReplayBuffer
from ddpg_tf.course import budget

sys.path.insert(0, str(Path("..", "benchmarks").resolve()))
from speed import bytes_per_transition  # the memory measurement of the speed benchmark
from tutorial_reference import ReferenceReplayBuffer  # the tutorial's deque of tuples

# %% [markdown]
# ## A ring buffer, on a capacity of 5
#
# Every transition fills one row of five float32 arrays, one per field: state, action,
# reward, next state and the done flag. For Pendulum that is $3 + 1 + 1 + 3 + 1 = 9$
# numbers, 36 bytes. The arrays are allocated at once, for the full capacity.

# %%
# NBVAL_CHECK_OUTPUT
tiny = ReplayBuffer(capacity=5, state_dim=1, action_dim=1, seed=0)
print("arrays (rows, columns):", {name: array.shape for name, array in tiny.fields._asdict().items()})
print("allocated bytes:", tiny.nbytes, "= 5 rows x 5 floats x 4 bytes; size:", tiny.size())

# %% [markdown]
# Now add eight transitions numbered $t = 0, \dots, 7$ (state $t$, action $t/10$, reward
# $-t$, next state $t+1$) to a buffer that holds five. The write position moves one
# row per `add` and wraps back to row 0 after row 4; from then on each new
# transition overwrites the oldest one. Nothing is allocated or moved.

# %%
# NBVAL_CHECK_OUTPUT
for t in range(8):
    tiny.add([t], [t / 10], -t, [t + 1], False)
    state = tiny.state_dict()
    print(f"added t={t}: size {int(state['size'])}, next write goes to row {int(state['next'])}")

states, actions, rewards, next_states, dones = tiny.stored()
print("\nrow:        ", list(range(5)))
print("state held: ", states[:, 0].astype(int).tolist())
print("reward held:", rewards[:, 0].astype(int).tolist())

# %% [markdown]
# The first three rows now hold the three newest transitions, the last two rows still hold the
# two before them, and the three oldest are gone: the buffer keeps the latest five. Sampling
# draws row indices uniformly (with replacement) and gathers them in one indexing operation;
# rewards and dones come back as columns, shape `(batch, 1)`, matching the critic's output
# (notebook 4 shows why that shape matters).

# %%
# NBVAL_CHECK_OUTPUT
batch = tiny.sample(4)
for name, array in zip(("states", "actions", "rewards", "next_states", "dones"), batch):
    print(f"{name:<12} shape {array.shape}, dtype {array.dtype}")
print("sampled transitions t =", batch[0][:, 0].astype(int).tolist())

# %% [markdown]
# ## Consecutive steps are strongly correlated
#
# Collect a trajectory on Pendulum with random torques (seeded), ten episodes of 200
# steps in full mode, and store it in a `ReplayBuffer`. Then compare two orders of the
# same data:
#
# * **consecutive**: the order in which the agent lived the steps, which is what an
#   agent that learns from its latest steps would see;
# * **sampled**: the order of uniformly sampled minibatches, which is what DDPG
#   trains on.
#
# For each order we compute the autocorrelation of each state component at lag $k$,
# the correlation between the $i$-th and the $(i+k)$-th element of the sequence.

# %%
episodes = budget(10, 3)
env = gym.make("Pendulum-v1")
env.action_space.seed(0)
buffer = ReplayBuffer(capacity=100000, state_dim=3, action_dim=1, seed=0)
state, _ = env.reset(seed=0)
for _ in range(episodes * 200):
    action = env.action_space.sample()
    next_state, reward, terminated, truncated, _ = env.step(action)
    buffer.add(state, action, reward, next_state, terminated)
    state = env.reset()[0] if terminated or truncated else next_state
print("transitions stored:", buffer.size())

consecutive = buffer.stored().states  # states in the order they were lived
sampled = buffer.sample(buffer.size())[0]  # the same buffer, in sampled order


def autocorrelation(x, lag):
    return float(np.corrcoef(x[:-lag], x[lag:])[0, 1])


names = ("cos θ", "sin θ", "θ̇ (angular velocity)")
print(f"\nlag-1 autocorrelation   {'consecutive':>12} {'sampled':>9}")
for d, name in enumerate(names):
    print(f"  {name:<22} {autocorrelation(consecutive[:, d], 1):>12.3f} {autocorrelation(sampled[:, d], 1):>9.3f}")

# %%
lags = np.arange(1, 61)
fig, axes = plt.subplots(1, 3, figsize=(12, 3.5), dpi=90, sharey=True)
for d, (ax, name) in enumerate(zip(axes, names)):
    ax.plot(lags, [autocorrelation(consecutive[:, d], k) for k in lags], label="consecutive steps")
    ax.plot(lags, [autocorrelation(sampled[:, d], k) for k in lags], label="sampled minibatch order")
    ax.axhline(0, color="k", lw=0.6)
    ax.set(title=name, xlabel="lag (steps)")
axes[0].set_ylabel("autocorrelation")
axes[0].legend()
fig.suptitle(f"Pendulum, random torques, {buffer.size()} transitions: autocorrelation vs lag")
fig.tight_layout()
plt.show()

# %% [markdown]
# In this run (full mode) consecutive states are almost copies of each other: the
# lag-1 autocorrelation printed above is close to 1 for all three state components,
# and it decays only over tens of steps, oscillating with the swing of the pendulum.
# In the sampled order it is zero up to noise at every lag: neighbouring samples in
# a minibatch come from unrelated moments of the trajectory.
#
# What a learner sees in one batch of 64: a window of as many consecutive steps
# follows one path through one episode, a sampled batch mixes all the episodes and
# spreads over the whole visited region. Here in the (angle, angular velocity) plane:

# %%
# angle measured from the hanging position (Pendulum's θ = 0 is upright), so the swing stays in one piece
phi = np.arctan2(-consecutive[:, 1], -consecutive[:, 0])
window = np.arange(400, 464) if len(phi) >= 464 else np.arange(64)
rows = np.random.default_rng(1).integers(0, buffer.size(), 64)
fig, ax = plt.subplots(figsize=(6, 4), dpi=90)
ax.plot(phi, consecutive[:, 2], ".", color="0.85", ms=3, label="all stored states")
ax.plot(phi[window], consecutive[window, 2], "o", ms=4, label="64 consecutive steps")
ax.plot(phi[rows], consecutive[rows, 2], "s", ms=4, label="a sampled batch of 64")
ax.set(title="What one minibatch covers", xlabel="angle from hanging down (rad)", ylabel="angular velocity θ̇ (rad/s)")
ax.legend(fontsize=8)
plt.show()
for label, idx in (("64 consecutive steps", window), ("sampled batch of 64 ", rows)):
    print(f"{label}: from {len(np.unique(idx // 200))} episode(s), "
          f"angular velocity spans [{consecutive[idx, 2].min():+.1f}, {consecutive[idx, 2].max():+.1f}] rad/s")  # fmt: skip

# %% [markdown]
# ## Memory: a deque of tuples against one array
#
# The tutorial appends a tuple `(state, action, reward, next_state, done)` per step.
# Each tuple holds two small numpy arrays for the states, one for the action, a
# Python float and a bool: five Python objects, each with its own header, for nine
# numbers. The speed benchmark's `bytes_per_transition` measures what that costs with
# `tracemalloc`, on real Pendulum transitions, and compares it with the ring buffer's
# array.

# %%
deque_bytes, ring_bytes = bytes_per_transition(budget(20000, 2000))
capacity = 100000
print(f"deque of tuples: {deque_bytes:6.0f} bytes per transition -> {deque_bytes * capacity / 1e6:5.1f} MB at 100k")
print(f"ring buffer:     {ring_bytes:6.0f} bytes per transition -> {ring_bytes * capacity / 1e6:5.1f} MB at 100k")
print(f"ratio: {deque_bytes / ring_bytes:.1f}x")

# %% [markdown]
# The ring buffer's 36 bytes are exact: nine float32 numbers. Its array is allocated
# for the whole capacity up front, so at the tutorial's capacity it holds its 3.6 MB
# from the first `add`, full or not; the deque starts small and grows.

# %%
# NBVAL_CHECK_OUTPUT
print("ReplayBuffer(100000) for Pendulum:", ReplayBuffer(100000, state_dim=3, action_dim=1).nbytes, "bytes")

# %% [markdown]
# ## Sampling speed
#
# Memory is not the only cost of the deque: every `sample` rebuilds five numpy arrays
# from 64 randomly picked tuples, while the ring buffer does one gather per field.
# Timed here on stored Pendulum transitions (on a shared CPU machine, so the numbers
# are indicative):

# %%
stored = buffer.stored()
deque_buffer = ReferenceReplayBuffer(100000)
ring_buffer = ReplayBuffer(100000, state_dim=3, action_dim=1, seed=0)
for i in range(10000):
    row = [field[i % buffer.size()] for field in stored]
    transition = (row[0], row[1], float(row[2][0]), row[3], bool(row[4][0]))
    deque_buffer.add(*transition)
    ring_buffer.add(*transition)


def microseconds_per_call(fn, calls=budget(2000, 200)):
    start = time.perf_counter()
    for _ in range(calls):
        fn()
    return (time.perf_counter() - start) / calls * 1e6


deque_us = microseconds_per_call(lambda: deque_buffer.sample(64))
ring_us = microseconds_per_call(lambda: ring_buffer.sample(64))
print(f"sample(64): deque of tuples {deque_us:.0f} µs, ring buffer {ring_us:.0f} µs ({deque_us / ring_us:.0f}x)")

# %% [markdown]
# In this run the deque took 3 times as long as the ring buffer (timings printed
# above; other jobs shared the machine, so the ratio varies from run to run). Small
# numbers either way, but the agent samples once per update, and the training loop
# does an update after every environment step.

# %% [markdown]
# ## Summary
#
# * The ring buffer writes each transition into the next row of five preallocated
#   arrays and wraps around, overwriting the oldest transition once full.
# * Random sampling takes the strong step-to-step correlation of a trajectory
#   (lag-1 autocorrelation about 0.98 here) down to noise level, and a sampled batch
#   spreads over the visited state space instead of one stretch of one swing.
# * On Pendulum the tutorial's deque of tuples took 12.6 times the ring buffer's
#   memory per transition in this measurement, and its `sample(64)` took 3 times as
#   long in this run.
