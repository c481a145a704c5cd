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
# # 4. The agent and its update
#
# `DDPGAgent` ties together the pieces of the last notebooks: an actor and a critic,
# a **target copy** of each, two Adam optimizers (Adam: gradient descent with a
# per-weight step size from running averages of the gradient and its square), a replay
# buffer and exploration noise (random changes to the actor's actions, so that it tries
# actions it would not choose). Its `update` does three things on a sampled minibatch:
#
# 1. **critic step**: regress $Q(s, a)$ on the Bellman target
#    $y = r + \gamma\,(1 - d)\,Q'(s', \mu'(s'))$, computed with the *target* networks, the
#    target actor $\mu'$ and the target critic $Q'$ (a prime marks a target network;
#    $d$ is the stored `done` flag);
# 2. **actor step**: move $\mu(s)$ uphill on the critic, i.e. minimise $-Q(s, \mu(s))$
#    (the deterministic policy gradient);
# 3. **soft update**: pull each target network a fraction $\tau$ towards its online
#    network.
#
# We first write these three steps out by hand and check that they match the
# package's compiled `update` exactly. Then we look at three mistakes of the
# tutorial's code, each with data from a run: the Bellman target's shape, time
# limits stored as terminal states, and target networks that are never copied.

# %%
import ddpg_tf  # first: importing it hides TensorFlow's start-up log lines
import sys
from pathlib import Path

import gymnasium as gym
import keras
import matplotlib.pyplot as plt
import numpy as np
import tensorflow as tf

from ddpg_tf import Critic, DDPGAgent, soft_update, train
from ddpg_tf.course import budget
from ddpg_tf.networks import build_critic

sys.path.insert(0, str(Path("..", "benchmarks").resolve()))
from tutorial_reference import ReferenceAgent, ReferenceReplayBuffer, reference_train  # the original, bugs kept

# %% [markdown]
# ## The agent, with the tutorial's defaults

# %%
# NBVAL_CHECK_OUTPUT
env = gym.make("Pendulum-v1")
agent = DDPGAgent.from_env(env, seed=0)
for name in ("actor", "critic", "target_actor", "target_critic"):
    print(f"{name:<14} {getattr(agent, name).count_params():>7} parameters")
print(f"actor lr {float(agent.actor_optimizer.learning_rate):g} | critic lr {float(agent.critic_optimizer.learning_rate):g}")
print("gamma", agent.gamma, "| tau", agent.tau, "| noise_stddev", agent.noise_stddev,
      "| buffer capacity", agent.buffer.capacity)  # fmt: skip

# %% [markdown]
# Some experience to learn from: 500 Pendulum steps with random torques (seeded),
# stored as the training loop stores them, with `done = terminated`.


# %%
def random_transitions(env, steps, seed):
    env.action_space.seed(seed)
    state, _ = env.reset(seed=seed)
    out = []
    for _ in range(steps):
        action = env.action_space.sample()
        next_state, reward, terminated, truncated, _ = env.step(action)
        out.append((state, action, float(reward), next_state, terminated))
        state = env.reset()[0] if terminated or truncated else next_state
    return out


transitions = random_transitions(env, 500, seed=0)
for transition in transitions:
    agent.buffer.add(*transition)
print("buffer size:", agent.buffer.size())

# %% [markdown]
# ## One update, written out
#
# The three steps below are the body of the package's update, in plain *eager*
# TensorFlow (each operation runs as soon as Python reaches it, unlike a compiled
# `tf.function`). The Bellman target needs no gradient, so it is computed before the
# tape starts recording.
#
# Written out for a minibatch of $N$ transitions $(s_i, a_i, r_i, s'_i, d_i)$, with
# $\theta$ the actor's weights and $\phi$ the critic's ($\mu_\theta$, $Q_\phi$), the
# per-sample Bellman targets, the critic's loss and the actor's loss are
#
# $$y_i = r_i + \gamma\,(1 - d_i)\,Q'\big(s'_i, \mu'(s'_i)\big),$$
#
# $$L_Q(\phi) = \frac{1}{N} \sum_{i=1}^{N} \big(y_i - Q_\phi(s_i, a_i)\big)^2,
# \qquad
# L_\mu(\theta) = -\frac{1}{N} \sum_{i=1}^{N} Q_\phi\big(s_i, \mu_\theta(s_i)\big).$$
#
# The critic's step lowers $L_Q$ by changing $\phi$ only, the actor's step lowers
# $L_\mu$ by changing $\theta$ only.


# %%
def critic_step(agent, states, actions, rewards, next_states, dones):
    targets = rewards + agent.gamma * (1.0 - dones) * agent.target_critic(next_states, agent.target_actor(next_states))
    with tf.GradientTape() as tape:
        loss = tf.reduce_mean(tf.square(targets - agent.critic(states, actions)))
    variables = agent.critic.trainable_variables
    agent.critic_optimizer.apply_gradients(zip(tape.gradient(loss, variables), variables))
    return float(loss)


def actor_step(agent, states):
    with tf.GradientTape() as tape:
        loss = -tf.reduce_mean(agent.critic(states, agent.actor(states)))  # maximise Q(s, mu(s))
    variables = agent.actor.trainable_variables
    agent.actor_optimizer.apply_gradients(zip(tape.gradient(loss, variables), variables))
    return float(loss)


def soft_update_step(agent):
    for target, online in ((agent.target_actor, agent.actor), (agent.target_critic, agent.critic)):
        for target_var, online_var in zip(target.weights, online.weights):
            target_var.assign(agent.tau * online_var + (1.0 - agent.tau) * target_var)


def manual_update(agent, batch_size=64):
    states, actions, rewards, next_states, dones = agent.buffer.sample(batch_size)
    critic_loss = critic_step(agent, states, actions, rewards, next_states, dones)
    actor_loss = actor_step(agent, states)
    soft_update_step(agent)
    return critic_loss, actor_loss


# %% [markdown]
# What each step does on one batch: the critic's loss on that batch before and after
# its gradient step, the critic's score of the actor's actions before and after the
# actor's step, and how far the target critic sits from the critic.

# %%
states, actions, rewards, next_states, dones = agent.buffer.sample(64)
targets = agent.bellman_targets(rewards, next_states, dones)
print("rewards", rewards.shape, "dones", dones.shape, "-> Bellman targets", tuple(targets.shape))


def critic_loss_on_batch():
    return float(tf.reduce_mean(tf.square(agent.bellman_targets(rewards, next_states, dones) - agent.critic(states, actions))))


def mean_q_of_actor():
    return float(tf.reduce_mean(agent.critic(states, agent.actor(states))))


def target_gap():
    return max(float(np.max(np.abs(t - o))) for t, o in zip(agent.target_critic.get_weights(), agent.critic.get_weights()))


before = critic_loss_on_batch()
critic_step(agent, states, actions, rewards, next_states, dones)
print(f"critic step: loss on the batch {before:.3f} -> {critic_loss_on_batch():.3f}")
before = mean_q_of_actor()
actor_step(agent, states)
print(f"actor step:  mean Q(s, mu(s)) {before:.4f} -> {mean_q_of_actor():.4f}")
before = target_gap()
soft_update_step(agent)
print(f"soft update: largest |target - online| weight gap {before:.3e} -> {target_gap():.3e}")

# %% [markdown]
# The critic's loss on the batch dropped, the actor's actions score higher on the
# (just updated) critic, and the target critic moved towards the critic. Note the
# target gap before the soft update: it is only the critic's own step, since the
# targets started as exact copies.
#
# **Check against the package.** Two agents with the same seed start with the same
# weights and the same buffer random generator. One runs the hand-written update
# above, the other the package's `update`, compiled with XLA (TensorFlow's compiler, which
# fuses a whole step into one program), five times each on the same
# transitions; then all four networks are compared.

# %%
hand, package = DDPGAgent.from_env(env, seed=1), DDPGAgent.from_env(env, seed=1)
for transition in transitions:
    hand.buffer.add(*transition)
    package.buffer.add(*transition)
for _ in range(5):
    hand_losses = manual_update(hand)
    package_losses = package.update(64)
largest = max(
    float(np.max(np.abs(a - b)))
    for name in ("actor", "critic", "target_actor", "target_critic")
    for a, b in zip(getattr(hand, name).get_weights(), getattr(package, name).get_weights())
)
print("last losses, by hand:", np.round(hand_losses, 4), "package:", np.round(package_losses, 4))
print(f"largest weight difference over the four networks: {largest:.1e}")
assert largest < 1e-4 and np.allclose(hand_losses, package_losses, rtol=1e-3)

# %% [markdown]
# The difference is at the level of float32 rounding (XLA orders some sums
# differently): the package's `update` is these three steps. Here is its own code:
# `update` samples a batch and runs `DDPGAgent.train_step` (in `ddpg_tf/agent.py`),
# compiled with XLA: the critic's step, the actor's step, the soft update. Each step,
# the Bellman target with its target action and target value, and the two losses are
# methods of their own, which a subclass may override (TD3 overrides four of them, and
# `train_step` itself).

# %%
import inspect

print(inspect.getsource(DDPGAgent.train_step))
for hook in (DDPGAgent.critic_step, DDPGAgent.actor_step, DDPGAgent.bellman_targets, DDPGAgent.target_actions,
             DDPGAgent.target_q, DDPGAgent.critic_loss, DDPGAgent.actor_loss, DDPGAgent.update_target_networks):
    print(inspect.getsource(hook))

# %% [markdown]
# ## The soft update, in numbers
#
# The soft update
#
# $$\theta' \leftarrow \tau\,\theta + (1 - \tau)\,\theta', \qquad \phi' \leftarrow \tau\,\phi + (1 - \tau)\,\phi'$$
#
# (the target actor's weights $\theta'$, the target critic's $\phi'$) moves every target
# weight by the fraction $\tau$ of its distance to the online weight. Two small critics with different random
# weights show it: the change of the target divided by its gap to the online
# network is $\tau$ for every weight.

# %%
# NBVAL_CHECK_OUTPUT
keras.utils.set_random_seed(0)
online = build_critic(Critic((8, 8)), 3, 1)
target = build_critic(Critic((8, 8)), 3, 1)
gap_before = np.concatenate([(o - t).ravel() for o, t in zip(online.get_weights(), target.get_weights())])
target_before = target.get_weights()
soft_update(target, online, 0.005)
moved = np.concatenate([(a - b).ravel() for a, b in zip(target.get_weights(), target_before)])
fraction = np.dot(moved, gap_before) / np.dot(gap_before, gap_before)
print(f"{gap_before.size} weights; each moved by {fraction:.4f} of its gap to the online network")
assert np.allclose(moved, 0.005 * gap_before, atol=1e-6)

# %% [markdown]
# Repeated with the online network held still, the gap shrinks by a factor $1 - \tau$
# per update: with $\tau = 0.005$ it halves every $\ln 2 / (-\ln 0.995) \approx 138$ updates. In
# training the online network keeps moving, so the target trails behind it, an
# average of its recent past. That slowness is the point: the critic's regression
# target does not shift with every gradient step.

# %%
updates = budget(1000, 200)
start_gap = np.linalg.norm(gap_before)
gaps = []
for _ in range(updates):
    soft_update(target, online, 0.005)
    gaps.append(np.linalg.norm(np.concatenate([(o - t).ravel() for o, t in zip(online.get_weights(), target.get_weights())])))
n = np.arange(2, updates + 2)  # one soft update was already applied above
fig, ax = plt.subplots(figsize=(6.5, 3.5), dpi=90)
ax.plot(n, np.array(gaps) / start_gap, label="measured gap / initial gap")
ax.plot(n, 0.995**n, "--", label="(1 - τ)^n, τ = 0.005")
ax.axvline(np.log(2) / -np.log(0.995), color="0.5", lw=0.8, label="half-life ≈ 138 updates")
ax.set(title="Soft updates with the online network held still", xlabel="soft updates n", ylabel="relative gap")
ax.legend()
plt.show()

# %% [markdown]
# ## The tutorial's three mistakes
#
# The tutorial's code is kept, unchanged apart from one global, in
# `benchmarks/tutorial_reference.py` (`ReferenceAgent`, `ReferenceReplayBuffer`,
# `reference_train`). It runs eagerly, about 10 to 20 environment steps per second
# with updates on the 2-core machines of the
# [speed benchmark](../benchmarks/README.md#speed-against-the-tutorials-eager-original-and-stable-baselines3),
# so the runs below are kept small.
#
# ### (a) A `(batch, batch)` Bellman target
#
# The tutorial's buffer returns rewards and dones as flat vectors, shape `(batch,)`;
# the target critic returns a column, `(batch, 1)`. NumPy and TensorFlow broadcast a
# row against a column into a matrix:

# %%
# NBVAL_CHECK_OUTPUT
reference_buffer = ReferenceReplayBuffer()
for transition in transitions:
    reference_buffer.add(*transition)
s, a, r, s2, d = (tf.convert_to_tensor(x, dtype=tf.float32) for x in reference_buffer.sample(64))
target_q = agent.target_critic(s2, agent.target_actor(s2))
print("rewards", tuple(r.shape), "dones", tuple(d.shape), "target critic", tuple(target_q.shape))
print("tutorial's r + (1 - d) * gamma * target_q:", tuple((r + (1 - d) * 0.99 * target_q).shape))
print("course's bellman_targets:                 ", tuple(agent.bellman_targets(r, s2, d).shape))

# %% [markdown]
# The loss, the mean of $(\text{targets} - Q)^2$, then compares *every* $Q_i = Q(s_i, a_i)$ with *every*
# sample's target $y_j$: it is
#
# $$\frac{1}{N^2} \sum_{i=1}^{N} \sum_{j=1}^{N} (y_j - Q_i)^2,$$
#
# which is smallest when each
# $Q_i$ equals the mean of all the targets. Each state-action value is pulled
# towards the batch's average instead of its own target.
#
# A test the critic can pass only with per-sample targets: eight **terminal**
# transitions with rewards -3.5, -2.5, ..., 3.5. Terminal means the target is just
# the reward, so after fitting, $Q(s_i, a_i)$ should equal $r_i$. Both agents train
# on batches of all eight (the tutorial's for 150 updates in full mode, eagerly; the
# course's for 300).

# %%
def fit_terminal_rewards(agent, updates):
    states = np.stack([np.linspace(-1, 1, 8), np.ones(8)], axis=1).astype(np.float32)
    actions = np.linspace(-0.5, 0.5, 8, dtype=np.float32)[:, None]
    rewards = np.arange(8, dtype=np.float32) - 3.5
    for s_i, a_i, r_i in zip(states, actions, rewards):
        agent.buffer.add(s_i, a_i, float(r_i), s_i, True)  # terminal: the target is the reward
    for _ in range(updates):
        agent.update(8)
    return agent.critic(states, actions).numpy()[:, 0], rewards


keras.utils.set_random_seed(0)
q_reference, fit_rewards = fit_terminal_rewards(ReferenceAgent(2, 1, 1.0), budget(150, 40))
q_course, _ = fit_terminal_rewards(DDPGAgent(2, 1, 1.0, seed=0), 300)
print("rewards:          ", np.round(fit_rewards, 2).tolist())
print("Q, tutorial's:    ", np.round(q_reference, 2).tolist())
print("Q, course's:      ", np.round(q_course, 2).tolist())
assert np.corrcoef(q_course, fit_rewards)[0, 1] > 0.95 and np.max(np.abs(q_course - fit_rewards)) < 1.0
assert np.std(q_reference) < 0.5 * np.std(fit_rewards)

# %%
fig, ax = plt.subplots(figsize=(5.5, 4), dpi=90)
# The two reference lines are drawn as wide pale bands under the data: each run's points lie on one of them.
ax.plot(fit_rewards, fit_rewards, color="C0", lw=9, alpha=0.25, solid_capstyle="butt",
        label="Q = reward (the right answer)")  # fmt: skip
ax.axhline(fit_rewards.mean(), color="C1", lw=9, alpha=0.25, label=f"mean reward ({fit_rewards.mean():g})")
ax.plot(fit_rewards, q_course, "o-", color="C0", label="DDPGAgent: (batch, 1) targets")
ax.plot(fit_rewards, q_reference, "s-", color="C1", label="tutorial: (batch, batch) targets")
ax.set(title="Fitting 8 terminal transitions", xlabel="reward of the transition", ylabel="learned Q(s, a)")
ax.legend(fontsize=8)
plt.show()

# %% [markdown]
# The course's critic recovers each reward: its points sit on the pale blue band,
# $Q = r$. The tutorial's collapses onto a flat line at the mean reward (0 here,
# the pale orange band), whatever the transition. In a real task, the
# critic then cannot tell good actions from bad ones, and the actor has no useful
# gradient to follow.
#
# **Fix:** keep rewards and dones as columns, `(batch, 1)` (the course's
# `ReplayBuffer.sample` does), or reshape them before the target; `bellman_targets`
# reshapes whatever it is given.

# %% [markdown]
# ### (b) The time limit stored as a terminal state
#
# `Pendulum-v1` never terminates; a `TimeLimit` wrapper cuts each episode off after
# 200 steps and reports that as `truncated`. The tutorial stores
# `done = terminated or truncated`, so the last transition of every episode is
# recorded as terminal. To see the stored flags, both loops run three short episodes
# of Pendulum cut off after 20 steps (too few transitions for any update, so this is
# fast even eagerly).

# %%
# NBVAL_CHECK_OUTPUT
short_env = gym.make("Pendulum-v1", max_episode_steps=20)
keras.utils.set_random_seed(0)
reference = ReferenceAgent(3, 1, 2.0)
short_env.reset(seed=0)
reference_train(reference, short_env, num_episodes=3)
reference_dones = np.array([transition[4] for transition in reference.buffer.buffer], dtype=np.float32)

course = DDPGAgent.from_env(short_env, seed=0)
train(course, short_env, num_episodes=3, seed=0, verbose=False)
course_dones = course.buffer.stored().dones[:, 0]
print("transitions stored:", len(reference_dones), "(tutorial),", len(course_dones), "(course)")
print("stored as done, tutorial: steps", np.flatnonzero(reference_dones).tolist())
print("stored as done, course:   steps", np.flatnonzero(course_dones).tolist())

# %% [markdown]
# At a cut-off the tutorial's target is then just $r$: the critic is told that
# nothing follows. But the pendulum does not stop at step 200; the state at the
# cut-off is an ordinary state with an ordinary future, and its value is the
# discounted sum of the rewards that follow.
#
# How large is that error? We train the course's agent for 30 episodes with the
# tutorial's settings (seed 0), take the cut-off transition of every third episode
# from its buffer, and compare three numbers for each:
#
# * the tutorial's target, $r$ (terminal);
# * the course's target, $r + \gamma\,Q'(s', \mu'(s'))$ (bootstrapped);
# * what actually follows: the pendulum is put back into the cut-off state $s'$ and
#   the trained actor keeps going for 400 more steps, without noise; the target is
#   $r$ plus $\gamma$ times the discounted return of those steps ($\gamma^{400} \approx 2\,\%$, so the
#   rest is negligible). This uses the current actor, not the target actor, so it
#   is an estimate, but an independent one.

# %%
train_episodes = budget(30, 2)
trained = DDPGAgent.from_env(env, seed=0)
history = train(trained, env, num_episodes=train_episodes, seed=0)
stored = trained.buffer.stored()
cutoffs = np.arange(199, train_episodes * 200, 200)[::3 if train_episodes > 3 else 1]
horizon = budget(400, 50)
continuation_env = gym.make("Pendulum-v1", max_episode_steps=horizon + 1)


def discounted_continuation(next_state):
    continuation_env.reset(seed=0)
    continuation_env.unwrapped.state = np.array([np.arctan2(next_state[1], next_state[0]), next_state[2]])
    observation, total = next_state, 0.0
    for k in range(horizon):
        observation, reward, _, _, _ = continuation_env.step(trained.get_action(observation, add_noise=False))
        total += trained.gamma**k * reward
    return total


rows = []
for i in cutoffs:
    r_i, s2_i = float(stored[2][i, 0]), stored[3][i]
    bootstrapped = float(trained.bellman_targets([r_i], s2_i[None], [0.0])[0, 0])
    rows.append((i // 200, r_i, bootstrapped, r_i + trained.gamma * discounted_continuation(s2_i)))
print(f"{'episode':>7} {'tutorial: r':>12} {'course: bootstrapped':>21} {'continuation':>13}")
for episode, terminal, bootstrapped, continued in rows:
    print(f"{episode:>7} {terminal:>12.2f} {bootstrapped:>21.2f} {continued:>13.2f}")

# %%
rows_array = np.array(rows)
fig, ax = plt.subplots(figsize=(7, 3.8), dpi=90)
ax.plot(rows_array[:, 0], rows_array[:, 1], "v", ms=8, label="tutorial: terminal target r")
ax.plot(rows_array[:, 0], rows_array[:, 2], "o", ms=8, label="course: r + γ Q'(s', μ'(s'))")
ax.plot(rows_array[:, 0], rows_array[:, 3], "x", ms=9, mew=2, label="r + γ · return when the pendulum keeps going")
ax.set(title="Bellman target at the 200-step cut-off", xlabel="episode whose cut-off it is", ylabel="target")
ax.legend(fontsize=8)
plt.show()

# %% [markdown]
# In this run (seed 0, 30 training episodes, full mode, digits of this machine's CPU)
# the table shows two groups. In the early episodes (up to 18) the pendulum was still swinging
# or hanging at the cut-off. Letting it carry on under the trained actor is worth a large
# negative return (as low as -281, discounted), and the course's bootstrapped target lands in
# the same range, while the tutorial's terminal target, the single reward $r$ (never below
# -11.15 in these episodes), claims that almost nothing follows.
# From episode 21 on the actor held the pendulum upright by the cut-off; there what
# follows is worth almost nothing, the terminal target happens to be close, and
# the critic, after only 30 episodes, is still too pessimistic (-31).
#
# So the terminal label is most wrong where the value matters most: in the states
# the agent still has to learn its way out of. And since the state carries no
# clock, the critic cannot even tell a cut-off apart: the same state is labelled
# "nothing follows" at step 200 and bootstraps normally at any other step, two
# contradicting targets for one input. (One seed, one run; the numbers are in the
# table above.)

# %% [markdown]
# **Fix:** store `terminated` as `done` and use `terminated or truncated` only to end
# the episode loop. `ddpg_tf.train` does exactly that.

# %% [markdown]
# ### (c) The target copy that copies nothing
#
# The tutorial creates the target networks and immediately copies weights into them
# with `set_weights(get_weights())`. But a subclassed Keras model has no weights
# until it is first called, so `get_weights()` returns an empty list, and
# `set_weights([])` on the unbuilt target silently does nothing. When the targets are
# later called they build themselves with their *own* random weights.

# %%
# NBVAL_CHECK_OUTPUT
keras.utils.set_random_seed(0)
reference = ReferenceAgent(3, 1, 2.0)
print("tutorial: actor.get_weights() right after construction:", reference.actor.get_weights())
probe_states, probe_actions = tf.zeros((1, 3)), tf.zeros((1, 1))
for model in (reference.actor, reference.target_actor):
    model(probe_states)
for model in (reference.critic, reference.target_critic):
    model(probe_states, probe_actions)
course = DDPGAgent(3, 1, 2.0, seed=0)


def identical(a, b):
    wa, wb = a.get_weights(), b.get_weights()
    return len(wa) == len(wb) > 0 and all(np.array_equal(x, y) for x, y in zip(wa, wb))


for label, ag in (("tutorial", reference), ("course  ", course)):
    print(f"{label}: target_actor == actor: {identical(ag.actor, ag.target_actor)}, "
          f"target_critic == critic: {identical(ag.critic, ag.target_critic)}")  # fmt: skip

# %% [markdown]
# What that means for the first target values: on 256 random state-action pairs,
# how far the target critic's $Q'$ is from the critic's $Q$ at the start.

# %%
rng = np.random.default_rng(0)
probe_s = rng.normal(size=(256, 3)).astype(np.float32)
probe_a = rng.uniform(-2, 2, size=(256, 1)).astype(np.float32)
for label, ag in (("tutorial", reference), ("course", course)):
    q, q_target = ag.critic(probe_s, probe_a).numpy(), ag.target_critic(probe_s, probe_a).numpy()
    print(f"{label:<8}: mean |Q - Q'| = {np.mean(np.abs(q - q_target)):.4f}  (mean |Q| = {np.mean(np.abs(q)):.4f})")

# %% [markdown]
# In this run the tutorial's target critic differs from its critic by 0.24 on
# average, more than the typical size of the values themselves (0.15); the
# course's are identical. The tutorial's targets start as unrelated networks, and
# the soft update pulls them towards the online networks only slowly: the initial
# difference shrinks by $(1 - \tau)^n$ after $n$ updates, so half of it is still there after 138 updates
# and a tenth after about 460. Early in training the critic therefore regresses on
# targets produced by a different random network than the one it is learning. The
# soft updates wash this out over the first several hundred updates (the decay plot
# above shows the rate), so it costs less than the other two mistakes, but the
# code does not do what it says.
#
# **Fix:** build the networks first (call them once on zeros, as
# `ddpg_tf.networks.build_actor` and `build_critic` do), *then* copy the weights.

# %% [markdown]
# ## Summary
#
# * One DDPG update is a critic regression on $r + \gamma\,(1 - d)\,Q'(s', \mu'(s'))$
#   with $d$ = `terminated`,
#   an actor step that maximises $Q(s, \mu(s))$, and a soft update by $\tau$; the
#   package's compiled `update` computes exactly the hand-written version.
# * The tutorial's `(batch,)` rewards make the target `(batch, batch)` and pull every
#   $Q$ to the batch mean; its truncation-as-terminal cuts the value of every cut-off
#   state down to one reward; its target copy copies nothing.
