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
# # Exercise 5 · TD3's target, by hand
#
# Notebook 10 measured how DDPG's critic overrates its own policy, and how TD3's three
# changes act on that bias. Two of the three live in one line of the algorithm, the
# Bellman target. Here you write that line yourself and check it against `ddpg_tf`.
#
# **Your tasks**
#
# 1. `clipped_double_q_target(agent, rewards, next_states, dones, next_actions)`: the
#    target $r + \gamma\,(1 - d)\,\min\big(Q'_1(s', a'), Q'_2(s', a')\big)$, one per sample.
# 2. `smoothed_target_actions(agent, next_states, standard_noise)`: the target action $a'$
#    with TD3's smoothing noise, clipped twice (the noise, then the action).
#
# Each task has a check cell below it that says whether your code is right. The last
# part uses both; it runs once both checks say `[correct]`.

# %%
import ddpg_tf  # first: importing it hides TensorFlow's start-up log lines
import gymnasium as gym
import numpy as np
import tensorflow as tf

from ddpg_tf import DDPGAgent, make_agent, train
from ddpg_tf.course import budget
from ddpg_tf.course.exercise import check, name_the_mistake, needs_numpy, shapes_in
from ddpg_tf.course.exercise_agents import check_agent, fill, perturb_targets, stored

# %% [markdown]
# ## Task 1: the clipped double-Q target
#
# With `twin_critics=True` the agent holds two critics, `agent.critic` and
# `agent.critic_2`, each with a slowly following target copy, `agent.target_critic` and
# `agent.target_critic_2`. Both critics regress on the same target, built from the
# **target** critics' estimates at $(s', a')$, taking the **smaller** of the two:
#
# $$y = r + \gamma\,(1 - d)\,\min\big(Q'_1(s', a'),\, Q'_2(s', a')\big)$$
#
# with $Q'_1$ = `agent.target_critic`, $Q'_2$ = `agent.target_critic_2` and $d$ = `dones`
# (1 where the episode terminated). $a'$ is given: use the `next_actions` argument as it is
# (in TD3 they are the smoothed target actions of task 2, so recomputing them from
# `next_states` gives other actions). `rewards` and `dones` come as shape `(batch, 1)` (as
# `agent.buffer.sample` returns them), the critics return `(batch, 1)` tensors; return a
# **numpy array** of shape `(batch, 1)` (the critics' outputs become numpy with
# `.numpy()`). $\gamma$ is `agent.gamma`.

# %%
def clipped_double_q_target(agent: DDPGAgent, rewards, next_states, dones, next_actions) -> np.ndarray:
    """The TD3 Bellman target for each sample, a numpy array of shape (batch, 1)."""
    ### BEGIN SOLUTION
    q1 = agent.target_critic(next_states, next_actions).numpy()
    q2 = agent.target_critic_2(next_states, next_actions).numpy()
    return np.asarray(rewards) + agent.gamma * (1.0 - np.asarray(dones)) * np.minimum(q1, q2)
    ### END SOLUTION


# %% [markdown]
# The checks below test your functions on a small agent whose target networks differ from
# its online ones, as they do after some training, so that using the wrong network shows.

# %%
def td3_check_agent(**options):
    """A small TD3 agent whose target networks differ from its online ones, as after some training.

    Two action dimensions with asymmetric bounds, gamma 0.9 rather than the usual 0.99,
    and smoothing on: an answer that uses the wrong network, bound or constant differs.
    """
    agent = check_agent(3, 2, [2.0, 1.0], [-2.0, 0.0], hidden_units=(16,), seed=0, twin_critics=True, **options)
    return perturb_targets(fill(agent))


# %%
def check_clipped_double_q_target():
    agent = td3_check_agent(gamma=0.9, target_policy_noise=0.2)
    states, actions, rewards, next_states, dones = stored(agent)  # all 64 transitions, 8 of them terminal
    before = agent.smoothing_seed.numpy()
    next_actions = agent.target_actions(next_states).numpy()  # smoothed: not the target actor's own action
    agent.smoothing_seed.assign(before)  # the package's target below draws the same smoothing noise
    expected = agent.bellman_targets(rewards, next_states, dones).numpy()
    seed_at_call = agent.smoothing_seed.numpy()
    mine = clipped_double_q_target(agent, rewards, next_states, dones, next_actions)
    drew_noise = not np.array_equal(agent.smoothing_seed.numpy(), seed_at_call)
    mine = needs_numpy(mine, "the target", "the comparison at the end of this notebook calls .mean() on it")
    assert mine.shape == (64, 1), (
        f"the target should have shape (64, 1), one per sample, got {mine.shape}"
        + (": a (64,) array met a (64, 1) one and numpy broadcast them into a square; keep every term (batch, 1), "
           "as rewards, dones and the critics' outputs come" if mine.shape == (64, 64) else
           ": rewards, dones and the critics' outputs are all (batch, 1) already")
    )
    if np.allclose(mine, expected, atol=1e-5):
        return
    assert not drew_noise, (
        "your function called agent.target_actions (or agent.bellman_targets), which draws new smoothing noise "
        "and so other next actions: use the next_actions given"
    )

    def q(critic, acting=next_actions):
        return critic(next_states, acting).numpy()

    def target(next_q, gamma=agent.gamma):
        return rewards + gamma * (1 - dones) * next_q

    q1, q2 = q(agent.target_critic), q(agent.target_critic_2)
    smaller = np.minimum(q1, q2)
    own_next = {"the target actor's own action, agent.target_actor(next_states), without the smoothing noise "
                "next_actions carry": agent.target_actor(next_states),
                "the online actor's action, agent.actor(next_states)": agent.actor(next_states)}
    mistake = name_the_mistake(mine, {
        "your target takes the larger of the two target critics (np.maximum): the point of clipped double-Q is "
        "the smaller one, np.minimum": target(np.maximum(q1, q2)),
        "your target averages the two target critics: clipped double-Q takes the smaller one, np.minimum":
            target((q1 + q2) / 2),
        "your target uses only the first target critic, agent.target_critic: take the smaller of both target "
        "critics' estimates, np.minimum(Q1', Q2')": target(q1),
        "your target uses only the second target critic, agent.target_critic_2: take the smaller of both target "
        "critics' estimates, np.minimum(Q1', Q2')": target(q2),
        "your target uses the online critics (agent.critic, agent.critic_2); the target uses their slow copies, "
        "agent.target_critic and agent.target_critic_2": target(np.minimum(q(agent.critic), q(agent.critic_2))),
        "your second estimate comes from the online agent.critic_2: both come from the target copies, "
        "agent.target_critic and agent.target_critic_2": target(np.minimum(q1, q(agent.critic_2))),
        "your first estimate comes from the online agent.critic: both come from the target copies, "
        "agent.target_critic and agent.target_critic_2": target(np.minimum(q(agent.critic), q2)),
        "your target takes one number, the smallest over the whole batch (np.min): take the smaller of the two "
        "critics for each sample, elementwise, np.minimum(q1, q2)": target(np.min([q1, q2])),
        **{f"your target ignores the next_actions given and uses {what}: evaluate the target critics at "
           "next_actions": target(np.minimum(q(agent.target_critic, a), q(agent.target_critic_2, a)))
           for what, a in own_next.items()},
        "your target bootstraps at terminal transitions too: multiply by (1 - dones), so that where dones = 1 "
        "the target is the reward alone": rewards + agent.gamma * smaller,
        "your target multiplies by dones instead of (1 - dones): a terminated transition (dones = 1) has no next "
        "value, the others do": rewards + agent.gamma * dones * smaller,
        "your target discounts the reward too, gamma * (r + ...): only the next state's value is discounted, "
        "r + gamma * (1 - dones) * min(...)": agent.gamma * (rewards + (1 - dones) * smaller),
        "your (1 - dones) multiplies the reward too, so a terminal transition's target is 0: it multiplies only "
        "the next value, r + gamma * (1 - dones) * min(...)": (1 - dones) * (rewards + agent.gamma * smaller),
        f"your target uses gamma 0.99, but this agent's agent.gamma is {agent.gamma}: use agent.gamma":
            target(smaller, gamma=0.99),
    })
    assert mistake is None, mistake
    terminal = dones[:, 0] == 1
    assert np.allclose(mine[terminal], rewards[terminal], atol=1e-5), (
        f"where the transition terminated (dones = 1) the target is the reward alone: expected "
        f"{np.round(rewards[terminal][:3, 0], 4)}, got {np.round(mine[terminal][:3, 0], 4)}: multiply the next "
        "value by (1 - dones)"
    )
    raise AssertionError(
        f"your targets differ from the package's agent.bellman_targets: expected {np.round(expected[:4, 0], 4)}, "
        f"got {np.round(mine[:4, 0], 4)}; look at gamma (agent.gamma) and at which critics you use"
    )


ok_task1 = check("Task 1: clipped_double_q_target", check_clipped_double_q_target)

# %% [markdown]
# ## Task 2: target policy smoothing
#
# TD3 does not trust the target actor's action exactly: it adds Gaussian noise, clipped,
# so that the target averages $Q$ over a small neighbourhood of actions. In `ddpg_tf` the
# noise's scale and clip are fractions of the action half-range
# $h = (a_\text{high} - a_\text{low}) / 2$, in code `(agent.action_high - agent.action_low) / 2`
# (one per action dimension):
#
# 1. the noise $\epsilon = \operatorname{clip}(\xi\,\tilde\sigma,\, -c,\, c) \cdot h$, with $\xi$ = `standard_noise`,
#    $\tilde\sigma$ = `agent.config.target_policy_noise` and $c$ = `agent.config.target_noise_clip`;
# 2. $a' = \operatorname{clip}\big(\mu'(s') + \epsilon,\, a_\text{low},\, a_\text{high}\big)$, with $\mu'$ the
#    **target** actor (`agent.target_actor(next_states)`, a tensor of shape `(batch, action_dim)`)
#    and $a_\text{low}$, $a_\text{high}$ = `agent.action_low`, `agent.action_high`.
#
# `standard_noise` is given (draws of $\mathcal{N}(0, 1)$, shape `(batch, action_dim)`), so that your
# result can be compared with the package's to the digit: use it rather than drawing
# your own. Return a numpy array of shape `(batch, action_dim)`.

# %%
def smoothed_target_actions(agent: DDPGAgent, next_states, standard_noise) -> np.ndarray:
    """TD3's smoothed target action for each next state, a numpy array of shape (batch, action_dim)."""
    ### BEGIN SOLUTION
    half_range = (agent.action_high - agent.action_low) / 2.0
    clip = agent.config.target_noise_clip
    noise = np.clip(np.asarray(standard_noise) * agent.config.target_policy_noise, -clip, clip) * half_range
    return np.clip(agent.target_actor(next_states).numpy() + noise, agent.action_low, agent.action_high)
    ### END SOLUTION


# %%
def check_smoothed_target_actions():
    agent = td3_check_agent(target_policy_noise=0.4, target_noise_clip=0.5)
    next_states = tf.random.stateless_normal((256, 3), seed=[3, 4])
    # The package draws its noise statelessly from agent.smoothing_seed (advanced by one per call):
    # the same draws, given to your function, must give the package's actions to the digit.
    standard_noise = tf.random.stateless_normal((256, 2), seed=agent.smoothing_seed + tf.constant([0, 1], tf.int64))
    standard_noise = standard_noise.numpy()
    expected = agent.target_actions(next_states).numpy()
    seed_at_call = agent.smoothing_seed.numpy()
    try:
        mine = smoothed_target_actions(agent, next_states, standard_noise)
    except Exception as error:
        if {(256, 3), (256, 2)} <= shapes_in(error):
            raise AssertionError(
                "something of shape (256, 3), a batch of states, met something of shape (256, 2), the noise (one "
                "value per action dimension): the noise goes on the target actor's action, mu'(s') + noise, not "
                "on the state"
            ) from None
        raise
    drew_noise = not np.array_equal(agent.smoothing_seed.numpy(), seed_at_call)
    mine = needs_numpy(mine, "the smoothed actions")
    assert mine.shape == (256, 2), f"the actions should have shape (256, 2), one row per next state, got {mine.shape}"
    if np.allclose(mine, expected, atol=1e-5):
        return
    assert not drew_noise, (
        "your function called agent.target_actions, which draws its own noise: add the standard_noise given"
    )
    low, high = agent.action_low, agent.action_high
    half_range = (high - low) / 2
    sigma, c = agent.config.target_policy_noise, agent.config.target_noise_clip
    plain = agent.target_actor(next_states).numpy()
    scaled = sigma * standard_noise
    clipped = np.clip(scaled, -c, c)

    def act(start, noise, lower=low, upper=high):
        return np.clip(start + noise, lower, upper)

    mistake = name_the_mistake(mine, {
        "your actions carry no noise: add the clipped, scaled standard_noise": plain,
        "your actions start from the online actor (agent.actor); the target uses its slow copy, agent.target_actor":
            act(agent.actor(next_states).numpy(), clipped * half_range),
        "your noise is not clipped: clip standard_noise * target_policy_noise to +-target_noise_clip "
        "before scaling it by the half-range": act(plain, scaled * half_range),
        "your actions are not clipped into the bounds: clip a' into agent.action_low, agent.action_high":
            plain + clipped * half_range,
        f"your actions are clipped into [-action_high, action_high], but this agent's low bounds are {low}, not "
        f"{-high}: clip into agent.action_low, agent.action_high": act(plain, clipped * half_range, -high),
        f"the noise is not scaled by the action half-range {half_range}: multiply the clipped noise by "
        "(agent.action_high - agent.action_low) / 2": act(plain, clipped),
        f"your noise is scaled by agent.action_high {high}; the scale is the half-range (high - low) / 2 = "
        f"{half_range}, which differs from high where the bounds are not symmetric (here {low} to {high})":
            act(plain, clipped * high),
        f"your noise is scaled by the full range high - low = {high - low}; the scale is half of it, "
        "(agent.action_high - agent.action_low) / 2": act(plain, clipped * (high - low)),
        f"your noise is scaled by dimension 0's half-range {half_range[0]} in every dimension; each dimension has "
        f"its own, {half_range}: use the whole array (agent.action_high - agent.action_low) / 2":
            act(plain, clipped * half_range[0]),
        f"your noise is clipped after the scaling by the half-range, so +-{c} is in action units: clip first "
        "(target_noise_clip is a fraction of the half-range), then multiply by the half-range":
            act(plain, np.clip(scaled * half_range, -c, c)),
        "your noise clips standard_noise before multiplying it by target_policy_noise: the clip applies to "
        "standard_noise * target_policy_noise": act(plain, np.clip(standard_noise, -c, c) * sigma * half_range),
        "your noise is not multiplied by target_policy_noise (agent.config.target_policy_noise)":
            act(plain, np.clip(standard_noise, -c, c) * half_range),
        "your noise has target_policy_noise and target_noise_clip swapped: multiply standard_noise by "
        "target_policy_noise, then clip to +-target_noise_clip":
            act(plain, np.clip(standard_noise * c, -sigma, sigma) * half_range),
        f"your noise is scaled by (high + low) / 2 = {(high + low) / 2}, the middle of the range; the scale is half "
        f"its width, (high - low) / 2 = {half_range}": act(plain, clipped * (high + low) / 2),
    })
    assert mistake is None, mistake
    assert np.all((mine >= low - 1e-6) & (mine <= high + 1e-6)), (
        f"some actions leave the bounds [{low}, {high}] (range of yours: {mine.min(axis=0)} to {mine.max(axis=0)}): "
        "clip a' into agent.action_low, agent.action_high"
    )
    largest = np.abs(mine - plain).max(axis=0)
    allowed = c * half_range
    assert np.all(largest <= allowed + 1e-5), (
        f"the noise moved actions by up to {np.round(largest, 3)} per dimension, but it is clipped to "
        f"target_noise_clip x half-range = {allowed}: clip the noise to +-target_noise_clip before scaling it"
    )
    moved = np.abs(mine - plain) > 1e-6
    follows = np.corrcoef((mine - plain)[moved], np.broadcast_to(standard_noise, mine.shape)[moved])[0, 1]
    assert follows > 0.9, (
        f"your noise does not follow the standard_noise given (correlation {follows:.2f}): build it from "
        "standard_noise rather than drawing your own, so that it can be compared with the package's"
    )
    raise AssertionError(
        f"your smoothed actions differ from the package's agent.target_actions: expected {np.round(expected[:2], 4)}, "
        f"got {np.round(mine[:2], 4)}; look at the scale (target_policy_noise, then x half-range) and at which actor"
    )


ok_task2 = check("Task 2: smoothed_target_actions", check_smoothed_target_actions)

# %% [markdown]
# ## What the minimum does
#
# Once both tasks are right, train a small twin-critic agent on Pendulum for a few
# episodes and compare, on replayed transitions, the clipped double-Q target with the
# target a single critic (DDPG's) would give. The minimum of two estimates is never above
# either of them; how much lower it is says how much the two critics disagree.

# %%
if ok_task1 and ok_task2:
    env = gym.make("Pendulum-v1")
    agent = make_agent(env, seed=0, twin_critics=True, target_policy_noise=0.2)  # a TD3Agent: TD3's options
    train(agent, env, num_episodes=budget(20, 2), seed=0, update_every=50, verbose=False)
    states, actions, rewards, next_states, dones = agent.buffer.sample(budget(1000, 100))
    next_actions = smoothed_target_actions(agent, next_states, np.random.default_rng(0).normal(size=actions.shape))
    twin = clipped_double_q_target(agent, rewards, next_states, dones, next_actions)
    single = rewards + agent.gamma * (1 - dones) * agent.target_critic(next_states, next_actions).numpy()
    print(f"mean target, one critic (DDPG's):         {single.mean():8.2f}")
    print(f"mean target, smaller of two (TD3's):      {twin.mean():8.2f}")
    print(f"share of samples where the minimum is lower: {np.mean(twin < single - 1e-6):.0%}")
else:
    print("Tasks 1 and 2 are not both [correct] yet: this comparison uses them, so it waits.")


# %% [markdown] tags=["solution"]
# **In the full run above** (seed 0, 20 episodes with smoothing on, 1000 replayed
# transitions), the minimum is below the single critic's target on 62 % of the samples,
# and the mean target drops from -71.65 to -71.96: this early in training the two critics,
# for all their different initial weights, still agree closely, so the minimum trims
# little here. Its effect accumulates over training, through every target built from the
# last one: notebook 10 measures it over a whole run, where DDPG's critic ends above the
# true return of its own policy and clipped double-Q brings that bias to about zero.
