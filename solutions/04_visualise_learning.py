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
# # Exercise 4 · Visualise learning
#
# The tutorial's last exercise asks for a picture of what the critic has learned: $Q(s, a)$
# against the action for one state. Here you write that sweep for any action bounds, then
# record it *during* training, so you can watch the critic's opinion of each action and
# the actor's choice change as the agent learns.
#
# **Your tasks**
#
# 1. `q_curve(agent, state, num_points)`: $Q(s, a)$ at $s$ = `state` for actions $a$ swept across the bounds
#    of the first action dimension (the other dimensions held at the actor's noise-free choice).
# 2. `record_snapshots(agent, states, every)`: an `on_episode_end` callback for `train` that
#    stores, every `every` episodes, the $Q$ curve and the actor's action for each state.
#
# Each task has a check cell below it that says whether your code is right. The plots at
# the end use your two functions; they run once both checks say `[correct]`.

# %%
import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np

from ddpg_tf import DDPGAgent, train
from ddpg_tf.course import budget
from ddpg_tf.course.exercise import check, name_the_mistake, needs_numpy
from ddpg_tf.course.exercise_agents import UNEVEN_BOUNDS_ID, check_agent, perturb_targets

# %% [markdown]
# ## Task 1: Q against the action
#
# The tutorial's helper sweeps `[-action_high, action_high]` of a global variable and
# assumes one action dimension. Use the agent's own `action_low` and `action_high`
# instead, so that an action range such as `[0, 1]` is swept correctly. The other action
# dimensions stay where the actor puts them without exploration noise,
# `agent.get_action(state, add_noise=False)`. Return two numpy arrays: the swept actions,
# shape `(num_points, action_dim)`, and their $Q$ values, shape `(num_points,)`. Call the
# critic (`agent.critic`, not its target copy) once on the whole batch
# (`agent.critic(states, actions)`, both 2-D: one row per point).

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
    # Three action dimensions with bounds that are asymmetric and differ (so that no answer written for one or two
    # dimensions, or for [-high, high], fits), and target networks that differ from the online ones (as after training).
    agent = perturb_targets(check_agent(3, 3, [1.5, 1.0, 3.0], [-0.5, 0.0, 1.0], hidden_units=(16,), seed=0))
    state = np.array([0.2, -0.4, 1.0], np.float32)
    try:
        actions, q_values = q_curve(agent, state, num_points=11)
    except Exception as error:
        if "Ranks of all input tensors should match" in str(error):  # the critic joins states and actions
            raise AssertionError(
                "the critic refused your input: it takes a 2-D batch of states, shape (num_points, state_dim), "
                "and of actions, shape (num_points, action_dim) = (11, 3) here; a 1-D sweep of shape (11,) is "
                "one row, not 11 actions: build the 2-D array (np.tile the chosen action, then set column 0)"
            ) from None
        if "expected axis -1 of input shape" in str(error):  # the critic's input has too few or too many columns
            raise AssertionError(
                "the critic refused your input: its actions have another number of columns than this agent's "
                "3 action dimensions; build one column per action dimension, however many the agent has "
                "(np.tile the chosen action, then set column 0)"
            ) from None
        raise
    actions = needs_numpy(actions, "the swept actions")
    q_values = needs_numpy(q_values, "the Q values")
    assert np.shape(actions) == (11, 3), (
        f"for num_points=11 and 3 action dimensions, actions should have shape (11, 3), got {np.shape(actions)}: "
        "one column per action dimension, however many the agent has (np.tile the chosen action, then set column 0)"
    )
    assert np.shape(q_values) == (11,), (
        f"Q values should have shape (11,), one per action, got {np.shape(q_values)}: "
        "the critic returns shape (11, 1), take its column 0"
    )
    sweep = actions[:, 0]
    if not np.allclose(sweep, np.linspace(-0.5, 1.5, 11), atol=1e-6):
        mistake = name_the_mistake(sweep, {
            "it runs from the high bound down to the low one: np.linspace(low, high, num_points)":
                np.linspace(1.5, -0.5, 11),
            "np.linspace(..., endpoint=False) leaves out the high bound: keep the default, endpoint=True":
                np.linspace(-0.5, 1.5, 11, endpoint=False),
        })
        raise AssertionError(
            f"this agent's first action dimension has bounds [-0.5, 1.5], your sweep runs over "
            f"[{sweep[0]:g}, {sweep[-1]:g}]" + (f": {mistake}" if mistake else
            ": sweep from agent.action_low[0] to agent.action_high[0] in num_points evenly spaced steps, np.linspace")
        )
    held = agent.get_action(state, add_noise=False)[1:]
    if not np.allclose(actions[:, 1:], held, atol=1e-5):
        low, high = agent.action_low[1:], agent.action_high[1:]
        mistake = name_the_mistake(actions[:, 1:], {
            "at the target actor's action (agent.target_actor), the slow copy the Bellman target uses":
                np.tile(agent.target_actor(state[None]).numpy()[0, 1:], (11, 1)),
            "at 0": np.zeros((11, 2)),
            f"at the low bounds {low}": np.tile(low, (11, 1)),
            f"at the high bounds {high}": np.tile(high, (11, 1)),
            f"at the middle of their bounds {(low + high) / 2}": np.tile((low + high) / 2, (11, 1)),
            "swept across their bounds too": np.linspace(low, high, 11),
        })
        changing = np.ptp(actions[:, 1:], axis=0).max() > 1e-6
        raise AssertionError(
            f"the other action dimensions should stay at the actor's noise-free choice {np.round(held, 4)} "
            f"(agent.get_action(state, add_noise=False)), got {np.round(actions[:2, 1:], 4).tolist()}..."
            + (f": you hold them {mistake}" if mistake else
               ": they change along the sweep, as if each point had its own exploration noise (add_noise=False)"
               if changing else "")
        )
    states = np.tile(state, (11, 1))
    expected = agent.critic(states, np.asarray(actions, np.float32)).numpy()[:, 0]
    if not np.allclose(q_values, expected, atol=1e-5):
        mistake = name_the_mistake(q_values, {
            "the Q values are the target critic's (agent.target_critic); the curve shows the critic the actor "
            "follows, agent.critic": agent.target_critic(states, np.asarray(actions, np.float32)).numpy()[:, 0],
        })
        raise AssertionError(mistake or (
            f"the Q values are not the critic's for the state and your actions: expected "
            f"{np.round(expected[:3], 5)}..., got {np.round(np.ravel(q_values)[:3], 5)}..."
        ))


ok_task1 = check("Task 1: q_curve", check_q_curve)

# %% [markdown]
# ## Task 2: snapshots during training
#
# `train(..., on_episode_end=callback)` calls `callback(episode, reward, info)` after each
# episode. Return such a callback, together with the list it fills: every `every`
# episodes (episode 0 included) append a dict with the keys `"episode"`, `"q"` (one $Q$
# curve per state, shape `(len(states), num_points)`), `"actions"` (the swept actions of
# the first dimension, shape `(num_points,)`) and `"chosen"` (the actor's
# noise-free choice of the first action dimension for each state, shape `(len(states),)`).
# Use your `q_curve`.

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
    # Two action dimensions with bounds [-0.5, 1.5] and [0, 1]: neither symmetric nor one dimension only, so that
    # a sweep over [-high, high], a ravel of all dimensions or the wrong column shows.
    env = gym.make(UNEVEN_BOUNDS_ID)
    agent = check_agent(env=env, hidden_units=(16,), seed=0, jit_compile=False)  # no XLA: starts faster
    states = np.array([[0.5, -0.5, 0.0], [-1.0, 1.0, 0.5]], np.float32)
    callback, snapshots = record_snapshots(agent, states, every=2, num_points=5)
    wanted = {}  # what each snapshot should hold, computed right after the callback ran

    def watched(episode, reward, info):
        callback(episode, reward, info)
        if episode % 2 == 0:
            wanted[episode] = (np.array([agent.get_action(s, add_noise=False) for s in states]),
                               np.stack([q_curve(agent, s, 5)[1] for s in states]))  # fmt: skip

    train(agent, env, num_episodes=5, batch_size=16, seed=0, verbose=False, on_episode_end=watched)
    assert isinstance(snapshots, list) and all(isinstance(s, dict) for s in snapshots), (
        "record_snapshots should return the callback and the list of dicts the callback appends to"
    )
    assert [s.get("episode") for s in snapshots] == [0, 2, 4], (
        f"with every=2 over 5 episodes (0 to 4) the snapshots should be at episodes [0, 2, 4], "
        f"got {[s.get('episode') for s in snapshots]}"
    )
    keys = {"episode", "q", "actions", "chosen"}
    assert all(set(s) == keys for s in snapshots), (
        f"each snapshot should be a dict with the keys {sorted(keys)}, got {sorted(snapshots[0])}"
    )
    first = snapshots[0]
    assert np.shape(first["q"]) == (2, 5), (
        f"'q' should have shape (2, 5): one curve of 5 points per state, got {np.shape(first['q'])}"
    )
    assert np.shape(first["actions"]) == (5,), (
        f"'actions' should have shape (5,): the swept values of the first action dimension only, got "
        f"{np.shape(first['actions'])}: q_curve returns shape (num_points, action_dim), take its column 0"
    )
    sweep = np.linspace(-0.5, 1.5, 5)
    if not np.allclose(first["actions"], sweep):
        mistake = name_the_mistake(first["actions"], {
            "a sweep over [-high, high] assumes symmetric bounds: take the swept actions from q_curve, which uses "
            "agent.action_low": np.linspace(-1.5, 1.5, 5),
            "that is Pendulum's torque range, not this agent's: take the swept actions from q_curve":
                np.linspace(-2.0, 2.0, 5),
        })
        raise AssertionError(
            f"'actions' should be the swept values of the first action dimension, whose bounds are [-0.5, 1.5]: "
            f"{sweep}, got {first['actions']}" + (f"; {mistake}" if mistake else "")
        )
    assert np.shape(first["chosen"]) == (2,), (
        f"'chosen' should have shape (2,): the first action dimension for each state, got {np.shape(first['chosen'])}"
    )
    for snapshot in snapshots:
        every_dimension, curves = wanted[snapshot["episode"]]
        actor = every_dimension[:, 0]
        if not np.allclose(snapshot["chosen"], actor, atol=1e-5):
            other = np.allclose(snapshot["chosen"], every_dimension[:, -1], atol=1e-5)
            raise AssertionError(
                f"'chosen' at episode {snapshot['episode']} should be the actor's noise-free choice of the first "
                f"action dimension {np.round(actor, 4)}, got {np.round(snapshot['chosen'], 4)} "
                "(agent.get_action(state, add_noise=False)[0], taken when the snapshot is)"
                + ("; yours look like the last dimension, [-1]" if other else "")
            )
        assert np.allclose(snapshot["q"], curves, atol=1e-4), (
            f"'q' at episode {snapshot['episode']} should be each state's q_curve {np.round(curves, 3).tolist()}, "
            f"got {np.round(snapshot['q'], 3).tolist()}"
        )
    assert not np.allclose(first["q"], snapshots[-1]["q"]), (
        "the first and last snapshots hold the same Q values: store a new array at each snapshot, "
        "not a reference to one array that changes"
    )


ok_task2 = check("Task 2: record_snapshots", check_record_snapshots)

# %% [markdown]
# ## Watching the critic learn
#
# Three states of the pendulum: hanging down and still, horizontal and falling, and
# upright and still. The run below trains the tutorial's agent (seed 0) and takes a
# snapshot every few episodes; the plot draws each state's $Q$ curve at each snapshot,
# from light (early) to dark (late), with the actor's choice marked. Each curve is drawn
# minus its mean over the actions (the legend gives that mean): the level of $Q$ falls by
# hundreds during training, while the differences between actions, which are what the
# actor follows, are a few units.

# %%
STATES = {
    "hanging down, still": [-1.0, 0.0, 0.0],
    "horizontal, falling": [0.0, 1.0, -2.0],
    "upright, still": [1.0, 0.0, 0.0],
}
EPISODES, EVERY = budget(60, 3), budget(10, 1)

ready = ok_task1 and ok_task2
if ready:
    env = gym.make("Pendulum-v1")
    agent = DDPGAgent.from_env(env, seed=0)
    callback, snapshots = record_snapshots(agent, np.array(list(STATES.values()), np.float32), every=EVERY)
    history = train(agent, env, num_episodes=EPISODES, seed=0, on_episode_end=callback)
else:
    print("Tasks 1 and 2 are not both [correct] yet: this cell and the plots below use them, so they wait.")

# %%
if ready:
    fig, axes = plt.subplots(1, len(STATES), figsize=(14, 4), sharey=False)
    colors = plt.cm.viridis(np.linspace(0.15, 0.95, len(snapshots)))
    for column, (ax, name) in enumerate(zip(axes, STATES)):
        for snapshot, color in zip(snapshots, colors):
            # Q minus its mean over the actions: the level falls by hundreds as training goes on,
            # the dependence on the action is what matters to the actor.
            curve = snapshot["q"][column] - snapshot["q"][column].mean()
            ax.plot(snapshot["actions"], curve, color=color,
                    label=f"episode {snapshot['episode']} (mean Q {snapshot['q'][column].mean():.0f})")
            chosen = snapshot["chosen"][column]
            ax.plot(chosen, np.interp(chosen, snapshot["actions"], curve), "o", color=color, markeredgecolor="black")
        ax.set_title(f"Q(s, a) - mean over a: {name}")
        ax.set_xlabel("Action (torque)")
        ax.set_ylabel("Q-value minus its mean over actions")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    fig.suptitle("Q(s, a) against the action during training, each curve shifted to mean 0 (dots: the actor's action)")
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
# This run: the tutorial's agent, seed 0, 60 episodes, on a CPU machine beside a long
# training run on the same core, so the progress bar's time above is longer than the run
# takes alone.
#
# * **The level of $Q$ is learned first.** The snapshot at episode 0 is taken after the
#   gradient steps on that episode's own transitions (updates start once a batch is stored), so
#   the critic has begun but knows little: its mean $Q$ is no lower than -11 for any of the
#   three states (the legend), and the whole torque range changes $Q$ by less than one. By
#   episode 50 the means have dropped and range from -261 (hanging down) to -19 (upright),
#   the horizontal state in between: the ordering of how much cost is still to come from
#   each state, which is what $Q$ estimates.


# %% [markdown] tags=["solution"]
# ### Across actions, Q varies little
#
# * **Across actions, $Q$ varies little.** At episode 50 the whole torque range changes $Q$ by
#   at most 14.2 (the printed Q ranges), about a tenth of the state's level or less: one step's
#   torque matters little when about $1 / (1 - \gamma) = 100$ discounted steps follow. That is why the
#   plot shows each curve minus its mean: drawn at their levels, the curves look flat.


# %% [markdown] tags=["solution"]
# ### The actor and the critic's slope
#
# * **The actor follows the slope where there is one.** For the hanging and the horizontal
#   states the curves fall from left to right from episode 10 on, and the actor's torque
#   went to full negative torque and stayed there from episode 20 on. The $\arg\max$ of $Q$
#   agrees at most snapshots; where it does not (two snapshots of the hanging state, in the printed
#   lines above) the curve is nearly level between that point and the bound, so the
#   actor's full negative torque gives up almost nothing.
# * **Where the curve is flattest, the two part a little.** For the upright state the curve
#   rose toward the positive bound at episode 10, and the actor chose nearly full positive
#   torque. By episode 50 the curve's span had shrunk to about a quarter of that (the printed
#   Q ranges), the $\arg\max$ of $Q$ had moved to +1.4 and the actor stayed at +1.88. The
#   deterministic policy gradient only follows the critic's slope at the actor's own action,
#   and a nearly flat critic gives it little to follow.
#
# One seed and six snapshots: the numbers describe this run, not DDPG in general. Try
# other states (the tutorial's plot for a state of your choice) and a denser `EVERY`.
