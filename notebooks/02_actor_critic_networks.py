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
# # 2. The actor and the critic
#
# DDPG learns two networks, each a small multilayer perceptron:
#
# * the **actor** $\mu(s)$ maps a state $s$ to an action $a$, with no randomness: a
#   deterministic policy;
# * the **critic** $Q(s, a)$ maps a state *and* an action to one number, the
#   expected discounted return of taking that action in that state and following
#   the actor afterwards.
#
# (From notebook 4 on, $\mu_\theta$ and $Q_\phi$ name the networks' weights, $\theta$ and
# $\phi$, where they matter; notebook 4b lists all the symbols of the course.)
#
# Both are written as subclassed Keras models, `Actor(action_dim, action_high)`
# and `Critic()`, with the tutorial's sizes (two hidden layers of 400 and 300 ReLU
# units). This notebook builds them for Pendulum, counts their parameters, looks at
# the shape of every layer, and then studies the one detail of the actor that the
# tutorial gets only half right: how its `tanh` output is put onto the action
# bounds.

# %%
import ddpg_tf  # first: importing it hides TensorFlow's start-up log lines
import sys
from pathlib import Path

import gymnasium as gym
import keras
import matplotlib.pyplot as plt
import numpy as np

from ddpg_tf import Actor, Critic, DDPGAgent
from ddpg_tf.networks import build_actor, build_critic

sys.path.insert(0, str(Path("..", "benchmarks").resolve()))
from tutorial_reference import ReferenceAgent  # the tutorial's original agent, bugs kept

keras.utils.set_random_seed(0)

# %% [markdown]
# ## Building the networks
#
# A subclassed Keras model creates its weights the first time it is called, when
# it finally sees the size of its input. Until then it has no parameters at all
# (notebook 4 shows why that matters for the target networks). `build_actor` and
# `build_critic` call each network once on zeros.

# %%
# NBVAL_CHECK_OUTPUT
env = gym.make("Pendulum-v1")
state_dim = env.observation_space.shape[0]
action_dim = env.action_space.shape[0]
action_high = env.action_space.high

actor = Actor(action_dim, action_high)
critic = Critic()
print("weights before the first call:", len(actor.weights), "(actor),", len(critic.weights), "(critic)")
build_actor(actor, state_dim)
build_critic(critic, state_dim, action_dim)
print(f"actor parameters:  {actor.count_params()}")
print(f"critic parameters: {critic.count_params()}")

# %% [markdown]
# Where those numbers come from: a dense layer from $n$ inputs to $m$ units has
# $n \times m$ weights and $m$ biases. The critic's second layer sees 400 features of
# the state *plus* the action, hence $401 \times 300$.

# %%
# NBVAL_CHECK_OUTPUT
actor_count = (3 * 400 + 400) + (400 * 300 + 300) + (300 * 1 + 1)
critic_count = (3 * 400 + 400) + ((400 + 1) * 300 + 300) + (300 * 1 + 1)
print(actor_count, critic_count)
assert actor_count == actor.count_params() == 122201
assert critic_count == critic.count_params() == 122501

# %% [markdown]
# ## Layer by layer
#
# The weights in order, with their shapes. The critic's state layer has a `(3, 400)`
# kernel, and the layer after it `(401, 300)`: the action joins after the first
# layer, as in the tutorial and the DDPG paper.

# %%
# NBVAL_CHECK_OUTPUT
for name, model in (("Actor", actor), ("Critic", critic)):
    print(name)
    for weight in model.weights:
        print(f"  {weight.path:<32} {str(tuple(weight.shape)):>12}")

# %% [markdown]
# A forward pass on a batch of five Pendulum states: the actor returns one torque
# per state, inside the allowed range (checked below); the critic returns one value
# per state-action pair. Both keep the batch axis, `(5, 1)`.

# %%
# NBVAL_CHECK_OUTPUT
states = np.stack([env.observation_space.sample() for _ in range(5)]).astype(np.float32)
actions = actor(states)
q_values = critic(states, actions)
print("states", states.shape, "-> actions", tuple(actions.shape), "-> Q", tuple(q_values.shape))
print("actions inside [-2, 2]:", bool(np.all(np.abs(actions.numpy()) <= 2.0)))

# %% [markdown]
# ## From `tanh` to the action bounds
#
# The actor's last layer uses `tanh`, which lands in (-1, 1). The tutorial then
# multiplies by `action_high`. That is right for Pendulum, whose torque range
# [-2, 2] is symmetric around zero, but not for an action that only goes one way (a
# fan speed, a throttle), nor for per-dimension bounds such as $\text{low} = [0, -1]$,
# $\text{high} = [1, 3]$: neither is of the form $[-\text{high}, \text{high}]$.
#
# The course's `Actor(action_dim, action_high, action_low=None)` maps the `tanh`
# output *affinely* onto $[\text{low}, \text{high}]$, per dimension:
#
# $$\text{action} = \frac{\text{high} + \text{low}}{2} + \frac{\text{high} - \text{low}}{2} \tanh(z)$$
#
# With $\text{low} = -\text{high}$ that is exactly the tutorial's $\tanh(z) \cdot \text{high}$.
#
# To see the mapping of the real class, we build an actor with no hidden layer and
# a one-number input, and set its output layer to the identity. Then its input *is*
# the pre-activation $z$, and its output is the action the course's scaling gives
# for that $z$.

# %%
def probe_actor(action_high, action_low=None):
    """An Actor whose input is fed straight into tanh, to draw its output mapping."""
    high = np.atleast_1d(np.asarray(action_high, dtype=np.float32))
    probe = build_actor(Actor(len(high), high, action_low, hidden_units=()), 1)
    probe.set_weights([np.ones((1, len(high)), np.float32), np.zeros(len(high), np.float32)])
    return probe


z = np.linspace(-4, 4, 161, dtype=np.float32)[:, None]
symmetric = probe_actor(2.0)(z).numpy()
low, high = np.array([0.0, -1.0], np.float32), np.array([1.0, 3.0], np.float32)
asymmetric = probe_actor(high, low)(z).numpy()
tutorial_asymmetric = np.tanh(z) * high  # what tanh * action_high gives for the same bounds

fig, axes = plt.subplots(1, 3, figsize=(12, 3.6), dpi=90, sharex=True)
panels = [
    ("Pendulum: [-2, 2]", symmetric[:, 0], np.tanh(z[:, 0]) * 2.0, -2.0, 2.0),
    ("dimension 0: [0, 1]", asymmetric[:, 0], tutorial_asymmetric[:, 0], 0.0, 1.0),
    ("dimension 1: [-1, 3]", asymmetric[:, 1], tutorial_asymmetric[:, 1], -1.0, 3.0),
]
for ax, (title, ours, tutorial, lo, hi) in zip(axes, panels):
    ax.axhspan(lo, hi, color="C2", alpha=0.12, label="allowed range")
    ax.plot(z[:, 0], tutorial, "--", color="C3", label="tutorial: tanh(z) * high")
    ax.plot(z[:, 0], ours, color="C0", label="Actor: affine onto [low, high]")
    ax.set(title=title, xlabel="pre-activation z", ylabel="action")
axes[0].legend(fontsize=8, loc="upper left")
fig.suptitle("Mapping the actor's tanh output onto the action bounds")
fig.tight_layout()
plt.show()

# %% [markdown]
# On Pendulum the two curves are one and the same. On the asymmetric box the
# tutorial's curve is centred on zero in both dimensions: in the middle panel it
# spans [-1, 1], so half of its output range is not an allowed action; in the
# right-hand panel it spans [-3, 3], and the third of it below the lower bound is not
# allowed either. The affine map covers each range exactly, and $z = 0$ lands in the
# middle of it. The values at the ends:

# %%
# NBVAL_CHECK_OUTPUT
ends = np.array([[-20.0], [0.0], [20.0]], np.float32)  # tanh(±20) is ±1 in float32
print("z = -20, 0, 20")
print("  tutorial tanh(z) * high:", np.round(np.tanh(ends) * high, 3).tolist())
print("  Actor (low, high)      :", np.round(probe_actor(high, low)(ends).numpy(), 3).tolist())
print("  Pendulum, both         :", np.round(probe_actor(2.0)(ends).numpy()[:, 0], 3).tolist(),
      np.round(np.tanh(ends[:, 0]) * 2.0, 3).tolist())  # fmt: skip

# %% [markdown]
# ## The tutorial's agent on a one-sided action
#
# The same with the networks themselves. The tutorial's agent (`ReferenceAgent`, its
# code kept in `benchmarks/tutorial_reference.py`) and the course's `DDPGAgent`, both
# freshly initialised from the same seed for an action in [0, 1], pick actions in 1,000
# random states: first the actor's raw output, then with the Gaussian exploration
# noise (standard deviation [0.2](../ddpg_tf/agent.py), both agents' default) and each agent's own clipping, as during training.

# %%
# NBVAL_CHECK_OUTPUT
rng = np.random.default_rng(0)
many_states = rng.normal(size=(1000, 3)).astype(np.float32)
keras.utils.set_random_seed(0)
tutorial_agent = ReferenceAgent(3, 1, 1.0)
course_agent = DDPGAgent(3, 1, action_high=1.0, action_low=0.0, seed=0)
for name, ag in (("tutorial", tutorial_agent), ("course", course_agent)):
    raw = ag.actor(many_states).numpy()[:, 0]
    noisy = np.array([ag.get_action(s)[0] for s in many_states])
    print(f"{name:<8} actor output: mean {raw.mean():+.2f}, range [{raw.min():+.2f}, {raw.max():+.2f}] | "
          f"with noise: {np.mean((noisy < 0) | (noisy > 1)):.0%} outside [0, 1], min {noisy.min():+.2f}")  # fmt: skip

# %% [markdown]
# Untrained, the tutorial's actor outputs sit near $\tanh(0) \cdot 1 = 0$, the lower
# *edge* of the allowed range, while the course's start near its middle (the means
# are printed above; one seed). Add the exploration noise and 33% of the tutorial's
# actions fall outside the range: its `get_action` clips to
# $[-\text{high}, \text{high}] = [-1, 1]$, which lets them through. Half of the
# tutorial's output range is not an allowed action, so the more training asks for
# small actions, the more often it leaves the range. The course's actor cannot leave
# the range, and `DDPGAgent.get_action` clips the noisy action to
# $[\text{low}, \text{high}]$ (the course's minimum of 0.00 above is that clip at work).
#
# The same holds for the car example of the tutorial, where `action_high` is an
# array `[1, 1, 1]` (steering, acceleration, braking): if braking and acceleration
# cannot be negative, pass `action_low` too, e.g.
# `Actor(3, action_high=[1, 1, 1], action_low=[-1, 0, 0])`.

# %% [markdown]
# ## Summary
#
# * The actor and the critic each have a little over 122,000 parameters on
#   Pendulum (counted above); almost all of them sit in the 400-to-300 layer.
# * The critic takes the action as an *input*, after its first layer, so it can be
#   differentiated with respect to the action; that gradient is what trains the
#   actor (notebook 4).
# * $\tanh(z) \cdot \text{high}$ only fits symmetric bounds. Mapping $\tanh$ affinely onto
#   $[\text{low}, \text{high}]$ covers any box, per dimension, and reduces to the tutorial's
#   formula when the bounds are symmetric.
