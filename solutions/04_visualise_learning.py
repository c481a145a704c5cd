# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3 (ipykernel)
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Exercise 4 · Visualise learning
#
# The tutorial's last exercise asks for a picture of what the critic has learned: Q(s, a)
# against the action for one state. Here you write that sweep for any action bounds, then
# record it *during* training, so you can watch the critic's opinion of each action and
# the actor's choice change as the agent learns.
#
# **Your tasks**
#
# 1. `q_curve(agent, state, num_points)`: Q(state, a) for actions swept across the bounds
#    of the first action dimension (the other dimensions held at the actor's choice).
# 2. `record_snapshots(agent, states, every)`: an `on_episode_end` callback for `train` that
#    stores, every `every` episodes, the Q curve and the actor's action for each state.
#
# Each task has a check cell below it that says whether your code is right. The plots at
# the end use your two functions; they run once both checks pass.

# %%
import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np

from ddpg_tf import DDPGAgent, train
from ddpg_tf.course import budget
from ddpg_tf.exercise import check, is_done

# %% [markdown]
# ## Task 1: Q against the action
#
# The tutorial's helper sweeps `[-action_high, action_high]` of a global variable and
# assumes one action dimension. Use the agent's own `action_low` and `action_high`
# instead, so that an action range such as `[0, 1]` is swept correctly. Return two
# arrays: the swept actions, shape `(num_points, action_dim)`, and their Q values, shape
# `(num_points,)`. Call the critic once on the whole batch (`agent.critic(states, actions)`).

# %%
def q_curve(agent: DDPGAgent, state: np.ndarray, num_points: int = 101) -> tuple[np.ndarray, np.ndarray]:
    """Q(state, a) with a's first dimension swept from its low to its high bound."""
    ### BEGIN SOLUTION
    state = np.asarray(state, dtype=np.float32)
    chosen = agent.get_action(state, add_noise=False)
    actions = np.tile(chosen, (num_points, 1))
    actions[:, 0] = np.linspace(agent.action_low[0], agent.action_high[0], num_points)
    states = np.tile(state, (num_points, 1))
    q_values = agent.critic(states, actions).numpy()[:, 0]
    return actions, q_values
    ### END SOLUTION


# %%
def check_q_curve():
    agent = DDPGAgent(3, 2, action_high=[1.5, 1.0], action_low=[-0.5, 0.0], hidden_units=(16,), seed=0)
    state = np.array([0.2, -0.4, 1.0], np.float32)
    actions, q_values = q_curve(agent, state, num_points=11)
    assert np.shape(actions) == (11, 2), f"actions should have shape (11, 2), got {np.shape(actions)}"
    assert np.shape(q_values) == (11,), f"Q values should have shape (11,), got {np.shape(q_values)}"
    assert np.isclose(actions[0, 0], -0.5) and np.isclose(actions[-1, 0], 1.5), (
        f"the sweep should run over the agent's bounds [-0.5, 1.5], it runs over [{actions[0, 0]}, {actions[-1, 0]}]"
    )
    held = agent.get_action(state, add_noise=False)[1]
    assert np.allclose(actions[:, 1], held), "the other action dimensions should stay at the actor's choice"
    expected = agent.critic(np.tile(state, (11, 1)), np.asarray(actions, np.float32)).numpy()[:, 0]
    assert np.allclose(q_values, expected, atol=1e-5), "the Q values are not the critic's for these actions"


check("Task 1: q_curve", check_q_curve)

# %% [markdown]
# ## Task 2: snapshots during training
#
# `train(..., on_episode_end=callback)` calls `callback(episode, reward, info)` after each
# episode. Return such a callback, together with the list it fills: every `every`
# episodes (episode 0 included) append a dict with the keys `"episode"`, `"q"` (one Q
# curve per state, shape `(len(states), num_points)`), `"actions"` (the swept actions of
# the first dimension, shape `(num_points,)`) and `"chosen"` (the actor's first action
# dimension for each state, shape `(len(states),)`). Use your `q_curve`.

# %%
def record_snapshots(agent: DDPGAgent, states: np.ndarray, every: int = 10, num_points: int = 101):
    """An ``on_episode_end`` callback and the list of snapshots it fills."""
    snapshots: list[dict] = []
    ### BEGIN SOLUTION
    def callback(episode, reward, info):
        if episode % every:
            return
        curves = [q_curve(agent, state, num_points) for state in states]
        snapshots.append({
            "episode": episode,
            "q": np.stack([q for _, q in curves]),
            "actions": curves[0][0][:, 0],
            "chosen": np.array([agent.get_action(s, add_noise=False)[0] for s in states]),
        })
    return callback, snapshots
    ### END SOLUTION


# %%
def check_record_snapshots():
    env = gym.make("Pendulum-v1")
    agent = DDPGAgent.from_env(env, hidden_units=(16,), seed=0)
    states = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]], np.float32)
    callback, snapshots = record_snapshots(agent, states, every=2, num_points=5)
    train(agent, env, num_episodes=5, max_steps=30, batch_size=16, seed=0, verbose=False, on_episode_end=callback)
    assert [s["episode"] for s in snapshots] == [0, 2, 4], (
        f"expected snapshots at episodes [0, 2, 4], got {[s['episode'] for s in snapshots]}"
    )
    first, last = snapshots[0], snapshots[-1]
    assert np.shape(first["q"]) == (2, 5), f"'q' should have shape (2, 5), got {np.shape(first['q'])}"
    assert np.shape(first["chosen"]) == (2,), f"'chosen' should have shape (2,), got {np.shape(first['chosen'])}"
    assert np.allclose(first["actions"], np.linspace(-2, 2, 5)), "'actions' should be the swept torques"
    assert not np.allclose(first["q"], last["q"]), "the snapshots should be copies taken as training goes on"


check("Task 2: record_snapshots", check_record_snapshots)

# %% [markdown]
# ## Watching the critic learn
#
# Three states of the pendulum: hanging down and still, horizontal and falling, and
# upright and still. The run below trains the tutorial's agent (seed 0) and takes a
# snapshot every few episodes; the plot draws each state's Q curve at each snapshot,
# from light (early) to dark (late), with the actor's choice marked.

# %%
STATES = {
    "hanging down, still": [-1.0, 0.0, 0.0],
    "horizontal, falling": [0.0, 1.0, -2.0],
    "upright, still": [1.0, 0.0, 0.0],
}
EPISODES, EVERY = budget(60, 3), budget(10, 1)

ready = is_done(q_curve, DDPGAgent(3, 1, 2.0, hidden_units=(4,)), np.zeros(3, np.float32)) and is_done(
    record_snapshots, DDPGAgent(3, 1, 2.0, hidden_units=(4,)), np.zeros((1, 3), np.float32)
)
if ready:
    env = gym.make("Pendulum-v1")
    agent = DDPGAgent.from_env(env, seed=0)
    callback, snapshots = record_snapshots(agent, np.array(list(STATES.values()), np.float32), every=EVERY)
    history = train(agent, env, num_episodes=EPISODES, seed=0, on_episode_end=callback)
else:
    print("Finish tasks 1 and 2 first: this cell and the next use them.")

# %%
if ready:
    fig, axes = plt.subplots(1, len(STATES), figsize=(14, 4), sharey=False)
    colors = plt.cm.viridis(np.linspace(0.15, 0.95, len(snapshots)))
    for column, (ax, name) in enumerate(zip(axes, STATES)):
        for snapshot, color in zip(snapshots, colors):
            ax.plot(snapshot["actions"], snapshot["q"][column], color=color, label=f"episode {snapshot['episode']}")
            chosen = snapshot["chosen"][column]
            ax.plot(chosen, np.interp(chosen, snapshot["actions"], snapshot["q"][column]), "o", color=color,
                    markeredgecolor="black")
        ax.set_title(f"Q-value Function: {name}")
        ax.set_xlabel("Action")
        ax.set_ylabel("Q-value")
        ax.grid(alpha=0.3)
    axes[-1].legend(fontsize=7, loc="lower right")
    fig.suptitle("Q(s, a) during training (dots: the actor's action)")
    fig.tight_layout()
    plt.show()

# %% [markdown]
# How the actor's choice for each state moved, beside the episode rewards:

# %%
if ready:
    episodes = [s["episode"] for s in snapshots]
    chosen = np.array([s["chosen"] for s in snapshots])
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 3.8))
    for column, name in enumerate(STATES):
        left.plot(episodes, chosen[:, column], marker="o", label=name)
    left.set_title("The actor's torque for each state")
    left.set_xlabel("Episode")
    left.set_ylabel("Torque")
    left.legend(fontsize=8)
    left.grid(alpha=0.3)
    right.plot(history)
    right.set_title("Episode reward")
    right.set_xlabel("Episode")
    right.set_ylabel("Total Reward")
    right.grid(alpha=0.3)
    fig.tight_layout()
    plt.show()
    for snapshot in snapshots:
        best = snapshot["actions"][np.argmax(snapshot["q"], axis=1)]
        print(f"episode {snapshot['episode']:3d}: actor {np.round(snapshot['chosen'], 2)}, "
              f"argmax of Q {np.round(best, 2)}, Q range per state "
              f"{np.round(snapshot['q'].max(axis=1) - snapshot['q'].min(axis=1), 1)}")

# %% [markdown] tags=["solution"]
# ## What the run shows
#
# This run: the tutorial's agent, seed 0, 60 episodes, a snapshot every 10 episodes, on a
# 2-core CPU machine (about 50 s).
#
# * **The level of Q is learned first.** At episode 0 every curve sits near 0 (an untrained
#   critic outputs small numbers). By episode 50 the curves have dropped to about -270
#   (hanging down), -150 (horizontal) and -21 (upright): the ordering of how much cost is
#   still to come from each state, which is what Q estimates.
# * **Across actions, Q varies little.** At episode 50 the whole torque range changes Q by
#   7.3, 11.4 and 0.7 in the three states, against levels in the hundreds: one step's torque
#   matters little when about 100 discounted steps follow (gamma = 0.99). The plots have to
#   be read at the scale of each curve's slope, not of its level.
# * **The actor follows the slope.** From episode 10 on, for the hanging and the horizontal
#   states, the actor's torque agrees with the argmax of Q (full negative torque, -2), and
#   the dots sit at the high end of each curve.
# * **Where the curve is flat, the actor and the argmax disagree.** For the upright state
#   the curve spans only 0.7 at episode 50; the actor chose -2 while the argmax was near 0.
#   The deterministic policy gradient only follows the critic's slope at the actor's own
#   action, and a nearly flat critic gives it little to follow.
#
# One seed and six snapshots: the numbers describe this run, not DDPG in general. Try
# other states (the tutorial's plot for a state of your choice) and a denser `EVERY`.
