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
# # 4b. The deterministic policy gradient, and why DDPG is off-policy
#
# Notebook 4 wrote the actor's step as one line: minimise
# $-\frac{1}{N}\sum_i Q(s_i, \mu(s_i))$, minus the mean $Q$ of a minibatch, with
# respect to the actor's weights. This notebook explains why that line is a policy
# gradient, and checks it with numbers:
#
# 1. what the actor maximises, and the **deterministic policy gradient** (Silver
#    et al. 2014) that the line computes;
# 2. a numerical check: the gradient TensorFlow gives for the actor's loss equals
#    the chain rule written out sample by sample;
# 3. why the critic must stay still during the actor's step: the same loss, applied
#    to the critic, raises every $Q$ without changing a single action;
# 4. why DDPG may learn from old transitions without any correction (it is
#    **off-policy**), unlike REINFORCE or PPO;
# 5. the whole algorithm on one page, each line pointing to the code that does it.
#
# Everything uses the package's own `DDPGAgent`, its `actor` and its `critic`.
#
# **Notation.** The symbols of this notebook, used the same way across the course, and
# what each one is in the package (`agent` is a `DDPGAgent`):
#
# | symbol | meaning | in the package |
# |---|---|---|
# | $s, a, r, s'$ | state, action, reward, next state of one transition | `states`, `actions`, `rewards`, `next_states` of a sampled batch |
# | $d$ | 1 if the episode terminated at $s'$, else 0 (a time-limit cut is not a termination) | `dones` (`train` stores `terminated` there) |
# | $\mu_\theta$, $\theta$ | the actor (the deterministic policy) and its weights | `agent.actor`, `agent.actor.trainable_variables` |
# | $Q_\phi$, $\phi$ | the critic and its weights | `agent.critic`, `agent.critic.trainable_variables` |
# | $\mu'$, $Q'$ (weights $\theta'$, $\phi'$) | the target actor and target critic | `agent.target_actor`, `agent.target_critic` |
# | $Q_{\phi_2}$, $Q'_1$, $Q'_2$ | TD3's second critic; its two target critics (notebook 10) | `agent.critic_2`; `agent.target_critic`, `agent.target_critic_2` |
# | $\gamma$ | discount factor | `agent.gamma` (0.99) |
# | $\tau$ | soft-update rate of the targets | `agent.tau` (0.005) |
# | $y_i$ | Bellman target of sample $i$ | `agent.bellman_targets(rewards, next_states, dones)` |
# | $N$ | minibatch size; $i$ indexes its samples | `batch_size` (64) |
# | $L_Q$, $L_\mu$ | the critic's and the actor's loss on a minibatch | `critic_loss`, `actor_loss`, as `agent.update()` returns them |
# | $J(\theta)$ | the expected discounted return of the actor $\mu_\theta$ | no single call; `test_agent` (notebook 6) prints its undiscounted cousin, the total reward of noise-free episodes |
# | $\hat J(\theta)$ | the surrogate the actor climbs: the critic's mean score of the actor's actions at buffer states | `-actor_loss` on a minibatch |
# | $n$, $m$ | the number of actor weights; the action dimension | `agent.actor.count_params()`; `agent.action_dim` |
# | $\sigma$ | exploration noise scale (standard deviation) | `agent.config.noise_stddev` (0.2) |
# | $\tilde\sigma$, $c$ | TD3's target-smoothing noise scale and its clip (notebook 10) | `agent.config.target_policy_noise`, `agent.config.target_noise_clip` (TD3: 0.2, 0.5) |
#
# The pendulum's angle is also called $\theta$ (gymnasium's name, notebooks 01, 06 and 08),
# and so is the pull-back rate of Ornstein-Uhlenbeck noise (notebook 07b); neither is the
# actor's weights, and the context always says which is meant.

# %%
import ddpg_tf  # first: importing it hides TensorFlow's start-up log lines
import inspect

import gymnasium as gym
import keras
import numpy as np
import tensorflow as tf

from ddpg_tf import Actor, Critic, DDPGAgent, train
from ddpg_tf.course import budget
from ddpg_tf.networks import build_actor, build_critic

# %% [markdown]
# ## What the actor maximises
#
# Write $\mu_\theta$ for the actor with weights $\theta$ (all its kernels and biases) and
# $Q_\phi(s, a)$ for the critic with weights $\phi$. The critic estimates the **return**
# (the discounted sum of rewards) of taking action $a$ in state $s$ and following the
# actor afterwards.
#
# What the agent should maximise is the **expected return** of its policy from the
# environment's start states, $J(\theta) = \mathbb{E}\big[\sum_{t \ge 0} \gamma^t r_t\big]$ with
# $a_t = \mu_\theta(s_t)$. The environment's dynamics stand between $\theta$ and those
# rewards, so $J$ cannot be differentiated directly. The actor climbs a **surrogate**
# instead: the critic's score of the actor's own actions, averaged over the states of
# the replay buffer $\mathcal{D}$,
#
# $$\hat J(\theta) = \mathbb{E}_{s \sim \mathcal{D}}\big[\, Q_\phi(s, \mu_\theta(s)) \,\big],$$
#
# estimated on a **minibatch** of $N$ buffer states (notebook 3) by $-L_\mu$, minus the
# actor's loss. $\hat J$ is not $J$; the next section says in what sense climbing one
# climbs the other.
#
# Gradient ascent on $\hat J$ needs $\nabla_\theta \hat J$. The weights $\theta$ reach $Q_\phi$
# only through the action $\mu_\theta(s)$, so the **chain rule** splits the gradient into
# two factors:
#
# $$\nabla_\theta \hat J(\theta) \approx \frac{1}{N} \sum_{i=1}^{N} \nabla_\theta \mu_\theta(s_i)\, \nabla_a Q_\phi(s_i, a)\Big|_{a = \mu_\theta(s_i)}$$
#
# (the $\approx$: a minibatch in place of the whole buffer). With $n$ actor weights and
# $m$ action dimensions:
#
# * $\nabla_a Q_\phi(s_i, a)\big|_{a = \mu_\theta(s_i)}$, a vector of $m$ numbers: how the
#   critic's score changes when the action changes a little, at the action the actor
#   chose;
# * $\nabla_\theta \mu_\theta(s_i)$, the actor's **Jacobian**, written as Silver et al. write
#   it: an $n \times m$ matrix whose column $j$ is the gradient of action component $j$
#   with respect to the weights. The product is a vector of $n$ numbers, one per weight.
#
# Read together: "move the action in the direction in which $Q_\phi$ rises, and move the
# weights so that the action moves that way". This is the **deterministic policy
# gradient** of Silver et al. (2014).

# %% [markdown]
# ## What Silver et al. prove, and what DDPG changes
#
# * **The theorem.** For a deterministic policy $\mu_\theta$ with true action values
#   $Q^{\mu}$,
#
#   $$\nabla_\theta J(\theta) = \int_{\mathcal{S}} \rho^{\mu}(s)\, \nabla_\theta \mu_\theta(s)\, \nabla_a Q^{\mu}(s, a)\big|_{a = \mu_\theta(s)}\, ds, \qquad \rho^{\mu}(s) = \sum_{t \ge 0} \gamma^t\, p_t^{\mu}(s),$$
#
#   where $\mathcal{S}$ is the state space and $p_t^{\mu}$ the probability density of the
#   state at step $t$ under $\mu_\theta$. The **discounted state distribution** $\rho^{\mu}$ is a density (the states
#   are continuous) and it is not normalised: over an infinite horizon it integrates to
#   $\sum_t \gamma^t = 1/(1 - \gamma)$. Silver et al. still write the integral as an
#   expectation $\mathbb{E}_{s \sim \rho^{\mu}}[\cdot]$; with the normalised density
#   $d^{\mu} = (1 - \gamma)\,\rho^{\mu}$ it is $\frac{1}{1 - \gamma}\,\mathbb{E}_{s \sim d^{\mu}}[\cdot]$.
#   States met late in an episode count for less, and no average over random actions
#   is needed, only over states.
# * **Off-policy, a term is dropped.** DDPG's states come from the replay buffer, that
#   is from older, noisy policies, with some density $\rho^{\beta}$ that nobody discounts
#   by time. Silver et al.'s off-policy objective is the current policy's value averaged
#   over those states, $J_\beta(\theta) = \int_{\mathcal{S}} \rho^{\beta}(s)\, Q^{\mu}(s, \mu_\theta(s))\, ds$.
#   Its gradient has a second term, in which $\theta$ changes $Q^{\mu}$ itself; they drop
#   it, following Degris et al. (2012), who prove for tabular policies that a step
#   along the remaining part still improves the policy. What is left is the integral
#   above with $\rho^{\beta}$ in place of $\rho^{\mu}$. $\hat J$ is $J_\beta$ with the buffer's
#   states standing for $\rho^{\beta}$ and the critic for $Q^{\mu}$.

# %% [markdown]
# ### A learned critic in place of the true values
#
# $Q_\phi$ stands in for $Q^{\mu}$. Silver et al.'s Theorem 3 gives
# *sufficient* conditions under which a learned critic $Q^w$ leaves the gradient
# unchanged: its action gradient at the actor's actions is the transposed Jacobian
# times the critic's weights, $\nabla_a Q^w(s, a)\big|_{a = \mu_\theta(s)} = \nabla_\theta \mu_\theta(s)^\top w$, and
# $w$ minimises the mean squared error between that gradient and the true
# $\nabla_a Q^{\mu}$. Every critic of the form
# $Q^w(s, a) = (a - \mu_\theta(s))^\top \nabla_\theta \mu_\theta(s)^\top w + V(s)$ meets the first
# condition, with the features $\nabla_\theta \mu_\theta(s)\,(a - \mu_\theta(s))$ and any
# differentiable baseline $V(s)$ that does not depend on the action. The conditions
# are not necessary: a critic whose action gradient is right at the actor's actions
# gives the true gradient whatever its form. A neural-network critic meets neither
# condition, and nothing makes its action gradient right, so DDPG
# (Lillicrap et al. 2015) follows that gradient, right or wrong: notebook 10 measures
# how wrong the critic's values become.
#
# So three things separate DDPG's step from $\nabla_\theta J$: buffer states in place of
# the policy's own discounted states (which also drops the factor $1/(1 - \gamma)$, a
# mere step size), the dropped term of the off-policy gradient, and the critic's
# action gradient in place of the true one.

# %% [markdown]
# ## The actor's loss is that chain rule
#
# The package's actor step is three lines of `DDPGAgent.actor_step` in
# `ddpg_tf/agent.py` (which `train_step` calls after the critic's step), with the loss
# in a method of its own, `DDPGAgent.actor_loss`. Printed from the package itself, so
# that what you read here is what runs:

# %%
# NBVAL_CHECK_OUTPUT
step_lines, first = inspect.getsourcelines(DDPGAgent.actor_step)
loss_line = next(i for i, line in enumerate(step_lines) if "actor_loss = self.actor_loss" in line)
apply_line = next(i for i, line in enumerate(step_lines) if "actor_optimizer.apply_gradients" in line)
for i in range(loss_line - 1, apply_line + 1):  # from the tape's `with` line to the optimizer's step
    print(f"agent.py {first + i:4d} | {step_lines[i].rstrip()[8:]}")
print()
print(inspect.getsource(DDPGAgent.actor_loss).rstrip())

# %% [markdown]
# The minus sign turns the optimizer's descent into ascent on $\hat J$. The gradient is
# taken with respect to `actor_vars` only. TensorFlow still backpropagates *through*
# the critic (that is how it gets $\nabla_a Q_\phi$), but the critic's weights $\phi$ are treated as
# constants and are not changed: the critic is **held fixed**. Automatic
# differentiation applies the chain rule for us, so `tape.gradient` should give
# exactly the formula above with a minus sign. We check that below.
#
# First some states. A short seeded training run (five episodes of Pendulum,
# 1000 transitions; one episode in quick mode) gives an agent whose critic has
# learned a little, and a buffer to draw the states from.

# %%
env = gym.make("Pendulum-v1")
agent = DDPGAgent.from_env(env, seed=0)
returns = train(agent, env, num_episodes=budget(5, 1), seed=0, verbose=False)
print(f"{len(returns)} training episodes, {agent.buffer.size()} transitions in the buffer")
print("episode returns:", np.round(returns, 1).tolist())

N = 64
batch = agent.buffer.uniform_sample(N, rng=np.random.default_rng(0))  # a generator of our own: training's is untouched
states = tf.constant(batch[0])
actor_vars = agent.actor.trainable_variables
print("states", tuple(states.shape), "| actor:", len(actor_vars), "variables,", agent.actor.count_params(), "weights")
print(f"agent.gamma {agent.gamma}, agent.tau {agent.tau} (the notation table's values)")

# %% [markdown]
# **(a) What `GradientTape` gives** for the package's actor loss (`agent.actor_loss`, the
# method `train_step` calls), with respect to the actor's variables:

# %%
with tf.GradientTape() as tape:
    actor_loss = agent.actor_loss(states)  # the package's own loss, as train_step computes it
tape_gradient = tape.gradient(actor_loss, actor_vars)
print(f"actor loss {float(actor_loss):.4f}")

# %% [markdown]
# **(b) The chain rule, factor by factor.** One tape records the actor's forward
# pass, so that we can ask it later for the Jacobian of the actions with respect to
# the weights. A second tape starts at the actions, which it *watches* as if they
# were variables; its gradient is $\nabla_a Q_\phi(s_i, a)$ at $a = \mu_\theta(s_i)$ for each
# sample separately, because sample $i$'s $Q$ depends only on its own action (the code
# calls it `dq_da`). The symbol $a_i$ is kept for what the notation table says, the
# action stored with sample $i$; here the actions are the actor's, $\mu_\theta(s_i)$.

# %%
with tf.GradientTape() as actor_tape:
    actions = agent.actor(states)
with tf.GradientTape() as critic_tape:
    critic_tape.watch(actions)
    q_values = agent.critic(states, actions)
dq_da = critic_tape.gradient(q_values, actions)  # (N, action_dim): one row per sample
jacobians = actor_tape.jacobian(actions, actor_vars)  # per variable: (N, action_dim, *variable shape)
print("dQ/da:", tuple(dq_da.shape))
for variable, jacobian in zip(actor_vars, jacobians):
    print(f"dmu/dtheta for {variable.path:<26} {tuple(jacobian.shape)}")

# %% [markdown]
# Now combine them as the formula says: for every variable, multiply each sample's
# $\nabla_a Q_\phi$ into its Jacobian, sum over the samples and the action dimensions,
# divide by $N$, and put the minus sign of the loss in front. The tape stores each
# Jacobian action dimension first, $(N, m, \text{variable shape})$, the transpose of the
# $n \times m$ layout of the formula; `einsum` names the action axis, so the sum over it
# is the same product.

# %%
chain_gradient = [-tf.einsum("na,na...->...", dq_da, jacobian) / N for jacobian in jacobians]
largest_gradient = max(float(tf.reduce_max(tf.abs(g))) for g in tape_gradient)
largest_difference = max(float(tf.reduce_max(tf.abs(g - c))) for g, c in zip(tape_gradient, chain_gradient))
print(f"largest |gradient entry|:                 {largest_gradient:.3e}")
print(f"largest |tape - chain rule| difference:   {largest_difference:.3e}")
print(f"relative to the largest gradient entry:   {largest_difference / largest_gradient:.1e}")

# %%
# NBVAL_CHECK_OUTPUT
agree = all(
    np.allclose(g.numpy(), c.numpy(), rtol=1e-4, atol=1e-6 * largest_gradient)
    for g, c in zip(tape_gradient, chain_gradient)
)
print(f"{len(actor_vars)} actor variables; gradients agree to float precision: {agree}")
assert agree

# %% [markdown]
# The two gradients differ only by float32 rounding (the sums are done in a
# different order). So the one-line actor loss *is* the deterministic policy
# gradient: $\nabla_a Q_\phi$ at the actor's action, passed back through the actor's
# Jacobian, averaged over the minibatch.
#
# Only $\nabla_a Q_\phi$ crosses from the critic into the actor: one number per sample and
# action dimension. Automatic differentiation computes more than that. The action
# joins the critic at its second layer, beside the 400 state features, and the
# tape differentiates that layer for all 401 of its inputs, a $(64 \times 300) \cdot (300 \times 401)$
# product of which the actor's step keeps one column. The fast agents' option
# `split_action_gradient=True` (`ddpg_tf/fast/split_gradient.py`) gives the action's
# part its own product, so the rest is never computed: the same gradients up to
# float32 rounding, and a faster gradient step (`benchmarks/README.md` has the
# measured difference). It is off by default, because rounding differently changes
# the digits of every training run.

# %% [markdown]
# ## Why the critic is held fixed
#
# The actor's loss $L_\mu = -\frac{1}{N}\sum_i Q_\phi(s_i, \mu_\theta(s_i))$ depends on the critic's weights $\phi$ too. What if
# we let the optimizer change them as well? The gradient with respect to the
# critic's variables is not zero:

# %%
critic_vars = agent.critic.trainable_variables
with tf.GradientTape() as tape:
    actor_loss = -tf.reduce_mean(agent.critic(states, agent.actor(states)))
critic_gradient = tape.gradient(actor_loss, critic_vars)
for variable, gradient in zip(critic_vars, critic_gradient):
    print(f"{variable.path:<28} gradient norm {float(tf.norm(gradient)):8.4f}")
print("gradient with respect to the output bias itself:", critic_gradient[-1].numpy().round(6).tolist())

# %% [markdown]
# Look at the last line, the critic's output bias: its gradient is exactly -1 (each
# $Q$ is $(\dots) + \text{bias}$, so $L_\mu$, minus the mean $Q$, falls by 1 for every unit the bias rises). The
# cheapest way to lower this loss is to make the critic say "everything is worth
# more". We try it on a **copy** of the critic (the agent stays as it was): Adam
# steps on the actor's loss, with the critic's learning rate, and we measure, after
# one step and after ten,
#
# * the mean $Q$ of the actor's actions on the minibatch, and on 1000 states spread
#   over the whole state space (random angles and angular velocities, seeded);
# * the critic's own regression loss on the minibatch: the mean squared distance
#   to the **Bellman targets** $r + \gamma\,(1 - d)\,Q'(s', \mu'(s'))$ of notebook 4;
# * how far the actor's actions moved.

# %%
rng = np.random.default_rng(1)
angles, velocities = rng.uniform(-np.pi, np.pi, 1000), rng.uniform(-8.0, 8.0, 1000)
spread_states = tf.constant(np.stack([np.cos(angles), np.sin(angles), velocities], axis=1), tf.float32)

critic_copy = build_critic(Critic(agent.config.hidden_units, agent.config.layer_norm), agent.state_dim, agent.action_dim)
critic_copy.set_weights(agent.critic.get_weights())
copy_optimizer = keras.optimizers.Adam(learning_rate=agent.config.critic_lr)
bellman_targets = agent.bellman_targets(batch[2], batch[3], batch[4])


def measure(critic):
    return {
        "mean Q, minibatch": float(tf.reduce_mean(critic(states, agent.actor(states)))),
        "mean Q, 1000 spread states": float(tf.reduce_mean(critic(spread_states, agent.actor(spread_states)))),
        "critic loss on minibatch": float(tf.reduce_mean(tf.square(bellman_targets - critic(batch[0], batch[1])))),
    }


actions_before = agent.actor(spread_states)
q_spread_before = critic_copy(spread_states, actions_before)
rows = {"before": measure(critic_copy)}
for step in range(1, 11):
    with tf.GradientTape() as tape:
        loss = -tf.reduce_mean(critic_copy(states, agent.actor(states)))
    gradients = tape.gradient(loss, critic_copy.trainable_variables)
    copy_optimizer.apply_gradients(zip(gradients, critic_copy.trainable_variables))
    if step in (1, 10):
        rows[f"after {step} step{'s' if step > 1 else ''}"] = measure(critic_copy)
q_rise = (critic_copy(spread_states, agent.actor(spread_states)) - q_spread_before).numpy()
print(f"{'':<28}" + "".join(f"{column:>16}" for column in rows))
for name in rows["before"]:
    print(f"{name:<28}" + "".join(f"{row[name]:>16.3f}" for row in rows.values()))
print(f"after 10 steps, Q rose for {np.mean(q_rise > 0):.0%} of the spread states (by {q_rise.min():.2f} to {q_rise.max():.2f})")

# %% [markdown]
# The loss went down, and nothing got better. In this run (on this machine's CPU) one
# step raised the mean $Q$ of the minibatch from -34.7 to -31.4, and ten steps to -10.4;
# $Q$ rose for every one of the 1000 spread states. But the policy did not change at all
# (by construction: the optimizer held only the critic's variables, so the actor and its
# actions stayed as they were), and the critic's
# loss on its Bellman targets grew from 0.09 to about 635: it has become a far worse
# estimate of the return. Minimising $-Q$ over the critic's weights $\phi$ fools the loss
# instead of improving the policy.
#
# For contrast, one real actor step (the same loss, the actor's variables, the
# actor's learning rate) on a copy of the actor, with the critic fixed: here $Q$
# rises *because the actions change*.

# %%
actor_copy = build_actor(Actor(agent.action_dim, agent.action_high, agent.action_low, agent.config.hidden_units,
                               agent.config.layer_norm), agent.state_dim)  # fmt: skip
actor_copy.set_weights(agent.actor.get_weights())
actor_copy_optimizer = keras.optimizers.Adam(learning_rate=agent.config.actor_lr)
q_before = float(tf.reduce_mean(agent.critic(states, actor_copy(states))))
with tf.GradientTape() as tape:
    loss = -tf.reduce_mean(agent.critic(states, actor_copy(states)))
gradients = tape.gradient(loss, actor_copy.trainable_variables)
actor_copy_optimizer.apply_gradients(zip(gradients, actor_copy.trainable_variables))
moved = tf.abs(actor_copy(states) - agent.actor(states))
print(f"one actor step: mean Q, minibatch {q_before:.3f} -> {float(tf.reduce_mean(agent.critic(states, actor_copy(states)))):.3f}")
print(f"actions moved by {float(tf.reduce_mean(moved)):.3f} on average (largest {float(tf.reduce_max(moved)):.3f})")

# %% [markdown]
# The honest step gains far less: mean $Q$ went from -34.713 to -34.712, with the
# actions moving by 0.014 on average. But that gain is real, as far as the critic
# knows: the actor now picks actions the critic scores higher. The critic's single
# step above "gained" about 3 by rewriting the scores themselves. Left free, the
# optimizer would take the cheap route.
#
# That is why DDPG has two losses with two sets of variables. The critic learns
# only from the Bellman targets (what the environment's rewards say), and the actor
# only climbs the critic. Each is held fixed while the other moves.

# %% [markdown]
# ## Why DDPG is off-policy
#
# The **behaviour policy** is whatever chose the actions stored in the buffer: the
# actor with noise, an older version of the actor, random actions during a warm-up.
# A method is **on-policy** when its updates need data from the policy being
# improved, and **off-policy** when it can learn from data that any behaviour policy
# collected.
#
# **On-policy methods.** REINFORCE (Williams 1992) and PPO (Schulman et al. 2017)
# use a *stochastic* policy $\pi_\theta(a \mid s)$, a probability density over actions. The
# policy gradient theorem (Sutton et al. 2000) writes their gradient as an average over
# the policy's discounted states and over actions drawn *from the current policy*,
#
# $$\nabla_\theta J(\theta) = \mathbb{E}_{s \sim \rho^{\pi},\; a \sim \pi_\theta(\cdot \mid s)}\big[\, \nabla_\theta \log \pi_\theta(a \mid s)\, Q^{\pi}(s, a) \,\big],$$
#
# with $\rho^{\pi}$ the discounted state density of $\pi_\theta$, unnormalised as above.
# REINFORCE estimates it from whole episodes of the current policy by
# $\sum_t \gamma^t\, \nabla_\theta \log \pi_\theta(a_t \mid s_t)\, G_t$, with the return observed
# after step $t$, $G_t = \sum_{k \ge t} \gamma^{k - t} r_k$, in place of $Q^{\pi}(s_t, a_t)$.
# A transition whose action came from
# another policy $b$ is drawn from the wrong distribution. Reusing it needs an
# **importance-sampling ratio**
#
# $$\frac{\pi_\theta(a \mid s)}{b(a \mid s)}$$
#
# as a weight (PPO's
# $\pi_\text{new} / \pi_\text{old}$, clipped). Each update changes $\pi_\theta$, so old data soon carries
# weights far from 1, or is thrown away.
#
# **DDPG.** Neither of its losses needs that correction:
#
# * the critic's loss *is* an average over the behaviour policy's actions (the stored
#   pairs $(s, a)$), and needs no weight for it: $Q(s, a)$ is defined for the given $a$,
#   whoever chose it, and the target $y = r + \gamma\,(1 - d)\,Q'(s', \mu'(s'))$ uses the
#   *target actor's* action at $s'$, not the action that the behaviour policy took
#   next. So a stored $(s, a, r, s')$ is a valid example for the critic, whichever
#   policy produced it; the behaviour policy only decides where the critic gets its
#   examples;
# * the actor's gradient is an average over *states* only; its action $\mu_\theta(s)$ is
#   computed fresh from the current actor.
#
# (The states do still come from older policies. Like the off-policy deterministic
# actor-critic of Silver et al., DDPG accepts that and averages over the buffer's
# states without any correction.)
#
# The package's `bellman_targets` shows this in its signature. There is no argument
# through which the behaviour policy could enter, and not even the stored action:

# %%
# NBVAL_CHECK_OUTPUT
print("DDPGAgent.bellman_targets" + str(inspect.signature(DDPGAgent.bellman_targets)))
source, first_line = inspect.getsourcelines(DDPGAgent.bellman_targets)
module_file = DDPGAgent.__module__.replace(".", "/") + ".py"
for offset, line in enumerate(source):
    if "target_actions(next_states)" in line:
        print(f"{module_file}, line {first_line + offset}: {line.strip()}")

# %% [markdown]
# Now take the 64 transitions of the minibatch. They were really collected by the
# noisy actor during training, and we label them twice, with two behaviour policies
# $b$ that could have produced them: label A, "the current actor with wide Gaussian
# noise, $b = \mathcal{N}(\mu(s), 0.5^2)$", and label B, "uniformly random torques in $[-2, 2]$".
# For each label we compute the weight
# $\pi(a \mid s) / b(a \mid s)$ that an on-policy method would need to use the transition
# for improving the Gaussian policy $\pi(a \mid s) = \mathcal{N}(\mu(s), 0.2^2)$ (the current actor
# with the agent's exploration noise). The densities are compared as logarithms,
# since many of them are far too small for a float.

# %%
def log_gaussian(actions, means, stddev):
    return -0.5 * ((actions - means) / stddev) ** 2 - np.log(stddev * np.sqrt(2 * np.pi))


stored_actions = batch[1][:, 0].astype(np.float64)
current_means = agent.actor(states).numpy()[:, 0].astype(np.float64)
log_pi = log_gaussian(stored_actions, current_means, agent.noise_stddev)  # log π(a | s), the policy to improve
log_behaviour = {
    "A: actor + N(0, 0.5^2) noise": log_gaussian(stored_actions, current_means, 0.5),
    "B: uniform in [-2, 2]": np.full(N, np.log(1 / 4.0)),
}
for label, log_b in log_behaviour.items():
    ratio = np.exp(log_pi - log_b)
    print(f"{label:<29} on-policy weight pi/b: min {ratio.min():.2g}, median {np.median(ratio):.2g}, "
          f"max {ratio.max():.2g}; {np.sum(ratio < 0.01)} of {N} below 0.01")  # fmt: skip

# %% [markdown]
# DDPG's side needs no computation: `bellman_targets(rewards, next_states, dones)` (the
# signature printed above) takes neither the stored action nor anything about who chose
# it, so both labels give the same targets by construction. The
# weights an on-policy method would need differ from label to label, and they are
# spread over many orders of magnitude, because the narrow Gaussian policy gives
# almost no density to the stored torques far from its mean. Weights that uneven make the
# gradient estimate very noisy, which is why on-policy methods collect fresh data
# after every few updates. DDPG replays the same transitions for many updates with
# no correction, which is what makes its replay buffer (notebook 3) possible.
#
# (Prioritized experience replay, `prioritized_replay=True` in the package, does use
# importance-sampling weights, but for a different reason: it draws transitions
# from the buffer non-uniformly, and the weights undo that sampling bias. They have
# nothing to do with the behaviour policy.)

# %% [markdown]
# ## The algorithm in one place
#
# DDPG as in Lillicrap et al.'s Algorithm 1, in our words, with the code that does
# each line (files under `ddpg_tf/`):
#
# 1. Create an actor $\mu_\theta$ and a critic $Q_\phi$ with random weights $\theta$, $\phi$.
#    `networks.py`: `Actor`, `Critic`, `build_actor`, `build_critic`, called by
#    `agent.py` `DDPGAgent.__init__`.
# 2. Create target networks $\mu'$, $Q'$ as exact copies of them ($\theta' = \theta$, $\phi' = \phi$).
#    `agent.py` `DDPGAgent.__init__` (`set_weights` after building).
# 3. Create an empty replay buffer. `replay_buffer.py` `ReplayBuffer`.
# 4. For each episode (`training.py` `train`, its episode loop):
#    1. start the exploration process afresh: `noise.py` `Exploration.end_episode`
#       (reached through `DDPGAgent.end_episode` after each episode). It resets
#       Ornstein-Uhlenbeck noise (the paper's choice: noise correlated from one step
#       to the next) and redraws parameter noise (a randomly perturbed copy of the
#       actor, see below); the default Gaussian noise has nothing to reset;
#    2. observe the first state: `env.reset` in `train`;
#    3. for each step, the eight operations of the next cell.

# %% [markdown]
# ### Each step of an episode
#
# At every step of the episode loop above, in this order:
#
# 1. act with $a = \mu_\theta(s) + \text{noise}$: `agent.py` `DDPGAgent.get_action` (noise
#    from `noise.py` `Exploration.add_to`). **A departure:** the action is then
#    clipped to the bounds; the paper's algorithm has no clip (the environment would clip, or
#    refuse, an action outside them), and the clipped action is the one stored;
# 2. take the action and observe $r$, $s'$ and whether the episode
#    terminated: `env.step` in `train`;
# 3. store $(s, a, r, s', d)$ with $d$ = `terminated`: `replay_buffer.py` `ReplayBuffer.add`;
# 4. draw a random minibatch of $N$ transitions: `replay_buffer.py`
#    `ReplayBuffer.sample` (the update draws the batches of its steps at once with
#    `ReplayBuffer.sample_batches`, in `agent.py` `DDPGAgent.update`). **A
#    departure:** the paper's algorithm samples from the first step on; `update` does nothing
#    until the buffer holds a full minibatch (`DDPGAgent.ready_to_learn`; with
#    `learning_starts=n`, until it holds $n$ transitions, as rl-baselines3-zoo does);
# 5. compute the targets $y_i = r_i + \gamma\,(1 - d_i)\,Q'(s'_i, \mu'(s'_i))$:
#    `agent.py` `DDPGAgent.bellman_targets`, with $\mu'(s'_i)$ from `target_actions` and
#    $Q'$ from `target_q` (the paper's line has no $(1 - d_i)$; notebook 4 shows why it matters);
# 6. update the critic to minimise $L_Q(\phi) = \frac{1}{N} \sum_i \big(y_i - Q_\phi(s_i, a_i)\big)^2$:
#    `agent.py` `DDPGAgent.critic_step`, with the loss from `DDPGAgent.critic_loss`;
# 7. update the actor along the deterministic policy gradient,
#    $\frac{1}{N} \sum_i \nabla_\theta \mu_\theta(s_i)\, \nabla_a Q_\phi(s_i, a)\big|_{a=\mu_\theta(s_i)}$ (this notebook):
#    `agent.py` `DDPGAgent.actor_step`, with the loss from `DDPGAgent.actor_loss`;
# 8. move the target networks a fraction $\tau$ towards the online ones,
#    $\theta' \leftarrow \tau\,\theta + (1 - \tau)\,\theta'$ and $\phi' \leftarrow \tau\,\phi + (1 - \tau)\,\phi'$:
#    `agent.py` `DDPGAgent.update_target_networks` (each network through `soft_update`),
#    called at the end of `train_step`.

# %% [markdown]
# ### One compiled call, and options beyond the paper
#
# Steps 4–8 of the inner loop are one XLA-compiled call, `DDPGAgent.update(batch_size,
# steps=n)` (which runs `train_step` `n` times in that call), and `train` calls it after
# every environment step (`update_every=1`, the tutorial's rhythm) or every `n` steps.
# The fast agents of `ddpg_tf/fast/` give the same numbers faster; in the tutorial's
# rhythm their `update` also computes the updated actor's action for the next state in
# the same call: step 1 of the next pass, with the same result, one call fewer.
#
# The package's options go beyond Algorithm 1, each after a later paper:
#
# * `prioritized_replay=True`: replay transitions with large errors more often
#   (`algorithms/prioritized_replay.py` `PrioritizedReplayBuffer`; Schaul et al. 2015);
# * `noise_type="parameter"`: explore by perturbing the actor's weights instead of
#   its actions (`noise.py` `ParameterNoise`; Plappert et al. 2017);
# * `layer_norm=True`: normalise each hidden layer's activations per sample (Ba et
#   al. 2016), which Plappert et al. use so that weight perturbations act evenly
#   across layers;
# * `twin_critics`, `target_policy_noise` and `policy_delay`: the three changes of
#   TD3, DDPG's successor (Fujimoto et al. 2018).
#
# Every file named above for steps 1-8 sits at the top of `ddpg_tf/`, and none of them
# imports anything from its folders: the variants (`algorithms/`: TD3 and prioritized
# replay as subclasses of `DDPGAgent`), the fast twins (`fast/`), measurement
# (`analysis/`), notebook 09's tasks (`envs/`), tooling for many runs (`experiments/`) and
# the course's own helpers (`course/`). Reading the top level is reading DDPG.

# %% [markdown]
# ## Summary
#
# * The actor climbs the surrogate $\hat J(\theta) = \mathbb{E}_{s \sim \mathcal{D}}[Q_\phi(s, \mu_\theta(s))]$,
#   not the expected return $J(\theta)$; its gradient is
#   $\mathbb{E}_{s \sim \mathcal{D}}\big[\nabla_\theta \mu_\theta(s)\, \nabla_a Q_\phi(s, a)\big|_{a=\mu_\theta(s)}\big]$,
#   Silver et al.'s off-policy gradient with the critic in place of the true $Q^{\mu}$.
#   The loss $-\frac{1}{N}\sum_i Q_\phi(s_i, \mu_\theta(s_i))$ (`-mean Q(s, actor(s))` in code),
#   differentiated with respect to the actor's variables only, computes exactly
#   that: the two gradients above agree to float32 rounding.
# * The critic must stay fixed in that step. Applied to the critic, the same loss
#   raises every $Q$, leaves every action unchanged and ruins the fit to the Bellman
#   targets.
# * The Bellman target uses the target actor's action at $s'$, so it does not depend
#   on who collected the transition: DDPG replays old data without the
#   importance-sampling correction that on-policy methods would need.

# %% [markdown]
# ## References
#
# Policy-gradient theory and the on-policy methods this notebook sets DDPG against:
#
# * D. Silver, G. Lever, N. Heess, T. Degris, D. Wierstra, M. Riedmiller (2014).
#   *Deterministic Policy Gradient Algorithms.* ICML 2014.
# * T. Degris, M. White, R. S. Sutton (2012). *Off-Policy Actor-Critic.* ICML 2012,
#   arXiv:1205.4839.
# * R. S. Sutton, D. McAllester, S. Singh, Y. Mansour (2000). *Policy Gradient Methods
#   for Reinforcement Learning with Function Approximation.* NIPS 12.
# * R. J. Williams (1992). *Simple statistical gradient-following algorithms for
#   connectionist reinforcement learning* (REINFORCE). Machine Learning 8.
# * J. Schulman, F. Wolski, P. Dhariwal, A. Radford, O. Klimov (2017). *Proximal
#   Policy Optimization Algorithms.* arXiv:1707.06347.

# %% [markdown]
# ### DDPG and the later papers behind the package's options
#
# * T. P. Lillicrap, J. J. Hunt, A. Pritzel, N. Heess, T. Erez, Y. Tassa, D. Silver,
#   D. Wierstra (2015). *Continuous control with deep reinforcement learning.*
#   arXiv:1509.02971 (ICLR 2016).
# * T. Schaul, J. Quan, I. Antonoglou, D. Silver (2015). *Prioritized Experience
#   Replay.* arXiv:1511.05952 (ICLR 2016).
# * M. Plappert, R. Houthooft, P. Dhariwal, S. Sidor, R. Y. Chen, X. Chen, T. Asfour,
#   P. Abbeel, M. Andrychowicz (2017). *Parameter Space Noise for Exploration.*
#   arXiv:1706.01905 (ICLR 2018).
# * J. L. Ba, J. R. Kiros, G. E. Hinton (2016). *Layer Normalization.*
#   arXiv:1607.06450.
# * S. Fujimoto, H. van Hoof, D. Meger (2018). *Addressing Function Approximation
#   Error in Actor-Critic Methods* (TD3). ICML 2018, arXiv:1802.09477.
# * OpenAI Spinning Up, *Deep Deterministic Policy Gradient*:
#   https://spinningup.openai.com/en/latest/algorithms/ddpg.html
