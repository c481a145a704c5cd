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
# # Exercise 2 · Other environments: MountainCar, LunarLander, BipedalWalker
#
# The tutorial's agent learns Pendulum-v1 in a few dozen episodes. The tutorial then
# suggests trying it elsewhere. Three classic continuous-control tasks, each hard in its own way:
#
# | environment | observation, action | what makes it hard |
# |---|---|---|
# | `MountainCarContinuous-v0` | 2, 1 | the reward is **sparse**: +100 only at the hilltop, and every push costs a little, so "do nothing" looks best until the top has been seen once |
# | `LunarLander-v3` with `continuous=True` (the tutorial's `LunarLanderContinuous-v2`) | 8, 2 | episodes end in a crash or a landing; early on, most data is crashes |
# | `BipedalWalker-v3` | 24, 4 | a long task (1,600 steps) with a body to coordinate; published DDPG runs take a million steps |
#
# **Your tasks**
#
# 1. `describe(env_id, **env_kwargs)`: what the agent has to fit: sizes, bounds, time limit.
# 2. `mountain_car_settings()`: exploration that can find the hilltop.
# 3. `train_for_steps(...)`: train on a budget of **environment steps** (episodes differ in length here).
#
# Then the notebook runs the tutorial's defaults and the changed settings on each
# environment, on one seed, and compares them.

# %%
import time

import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np

from ddpg_tf import DDPGAgent, moving_average, test_agent, train
from ddpg_tf.course import budget, is_quick
from ddpg_tf.course.exercise import (check, check_tested, name_the_mistake, runs_recorded, settings_of,
                                     update_every_used)
from ddpg_tf.course.exercise_agents import UNEVEN_BOUNDS_ID, check_agent
from ddpg_tf.fast import policy_snapshot

# %% [markdown]
# ## Task 1: what the agent has to fit
#
# Return a dict with `state_dim`, `action_dim`, `low`, `high` (lists of floats) and
# `time_limit` (the episode length at which gymnasium truncates, from `env.spec`).

# %%
def describe(env_id: str, **env_kwargs) -> dict:
    # YOUR CODE HERE
    raise NotImplementedError()


# %%
def check_describe():
    try:
        lander = describe("LunarLander-v3", continuous=True)
    except IndexError as error:
        raise AssertionError(
            f"describe('LunarLander-v3', continuous=True) failed with IndexError: {error}. Pass **env_kwargs on "
            "to gym.make: without continuous=True LunarLander's actions are discrete, and a Discrete space's "
            "shape is ()"
        ) from None
    assert isinstance(lander, dict), f"return a dict, got {type(lander).__name__}"
    keys = {"state_dim", "action_dim", "low", "high", "time_limit"}
    assert set(lander) == keys, f"the dict should have the keys {sorted(keys)}, got {sorted(lander)}"
    sizes = (lander["state_dim"], lander["action_dim"])
    assert sizes == (8, 2) and all(type(n) is int for n in sizes), (
        f"LunarLander's state_dim and action_dim are 8 and 2 (ints: observation_space.shape[0] and "
        f"action_space.shape[0]), got {sizes!r}"
    )
    for key in ("low", "high"):
        assert isinstance(lander[key], list), (
            f"'{key}' should be a list of floats, e.g. [float(x) for x in env.action_space.{key}], "
            f"got {type(lander[key]).__name__} {lander[key]!r}"
        )
        kinds = sorted({type(x).__name__ for x in lander[key] if not isinstance(x, float) or isinstance(x, np.generic)})
        assert not kinds, (
            f"'{key}' should be a list of Python floats, got one of {kinds} {lander[key]!r}: list(array) keeps "
            f"numpy's number types; [float(x) for x in env.action_space.{key}] (or .tolist()) gives floats"
        )
    bounds = (lander["low"], lander["high"])
    assert bounds == ([-1.0, -1.0], [1.0, 1.0]), (
        f"LunarLander's low and high are [-1.0, -1.0] and [1.0, 1.0] (env.action_space.low and .high), got {bounds}"
    )
    # Bounds that are not symmetric and differ per dimension: -high is not low here, nor high[0] every high.
    uneven = describe(UNEVEN_BOUNDS_ID)
    low, high = [-0.5, 0.0], [1.5, 1.0]
    if (uneven["low"], uneven["high"]) != (low, high):
        mistake = name_the_mistake([uneven["low"], uneven["high"]], {
            "low is minus high, which holds only for symmetric bounds: read env.action_space.low": [[-1.5, -1.0], high],
            "high repeats dimension 0's bound: each dimension has its own, env.action_space.high": [low, [1.5, 1.5]],
            "low repeats dimension 0's bound: each dimension has its own, env.action_space.low": [[-0.5, -0.5], high],
            "low and high are swapped": [high, low],
        }) if np.shape(uneven["low"]) == np.shape(uneven["high"]) == (2,) else None
        raise AssertionError(
            f"{UNEVEN_BOUNDS_ID} (a small environment of the course whose two actions have the bounds [-0.5, 1.5] "
            f"and [0, 1]) has low {low} and high {high}, got {uneven['low']} and {uneven['high']}"
            + (f": {mistake}" if mistake else ": [float(x) for x in env.action_space.low] and .high")
        )
    walker = describe("BipedalWalker-v3")
    assert walker["time_limit"] == 1600, (
        f"BipedalWalker is cut off at 1600 steps (env.spec.max_episode_steps), got {walker['time_limit']!r}"
    )
    car = describe("MountainCarContinuous-v0")
    assert (car["state_dim"], car["time_limit"]) == (2, 999), (
        f"MountainCarContinuous has state_dim 2 and time limit 999, got {car['state_dim']!r} and {car['time_limit']!r}"
    )
    cut = describe("MountainCarContinuous-v0", max_episode_steps=300)
    assert cut["time_limit"] == 300, (
        f"describe('MountainCarContinuous-v0', max_episode_steps=300) makes an environment that gymnasium "
        f"truncates at 300 steps, got time_limit {cut['time_limit']!r}: read the limit from the environment made, "
        "env.spec.max_episode_steps (gym.spec(env_id) is the registry's default, which knows nothing of env_kwargs)"
    )


ok_task1 = check("Task 1: describe", check_describe)

# %%
if ok_task1:
    for env_id, kwargs in [("Pendulum-v1", {}), ("MountainCarContinuous-v0", {}),
                           ("LunarLander-v3", {"continuous": True}), ("BipedalWalker-v3", {})]:
        print(f"{env_id:>26}: {describe(env_id, **kwargs)}")
else:
    print("Task 1 is not [correct] yet: finish it to see the four environments side by side.")

# %% [markdown]
# ## Task 2: exploration for the mountain car
#
# With the tutorial's noise (Gaussian, standard deviation [0.2](../ddpg_tf/hyperparameters.py), drawn afresh each step) the
# car jiggles at the bottom of the valley: pushes that change direction every step cancel
# out. To climb, the car must rock: push one way for tens of steps, then the other.
# Return the `DDPGAgent` keyword arguments that make an untrained agent's exploration
# cover the valley: `noise_type` is one of `"gaussian"` (the tutorial's, drawn afresh each
# step), `"ou"` (Ornstein-Uhlenbeck, temporally correlated: each step's noise drifts from
# the last one) and `"parameter"` (a perturbed copy of the actor's weights), and
# `noise_stddev` is its scale in action units. The check measures, over 5 exploring
# episodes on each of 3 seeds with your settings, how far the car travels and for how
# many steps in a row it pushes one way: larger noise drawn afresh each step still
# changes direction every other step.

# %%
def mountain_car_settings() -> dict:
    # YOUR CODE HERE
    raise NotImplementedError()


# %%
def explore_valley(agent_settings: dict, seeds=(0, 1, 2), episodes: int = 5) -> tuple[float, float]:
    """An untrained, exploring agent on MountainCar: the span of positions it visits (mean over seeds),
    and how many steps in a row it pushes the same way on average."""
    spans, steps, runs = [], 0, 0
    for seed in seeds:
        env = gym.make("MountainCarContinuous-v0")
        agent = check_agent(env=env, seed=seed, **agent_settings)
        act = policy_snapshot(agent, add_noise=True)  # get_action in numpy: the same actions, faster
        positions = []
        for episode in range(episodes):
            state, _ = env.reset(seed=100 * seed + episode)
            agent.noise.reset()
            done, pushes = False, []
            while not done:
                action = act(state)
                state, _, terminated, truncated, _ = env.step(action)
                positions.append(state[0])
                pushes.append(np.sign(action[0]))
                done = terminated or truncated
            steps += len(pushes)
            runs += 1 + int(np.sum(np.diff(pushes) != 0))
        spans.append(max(positions) - min(positions))
    return float(np.mean(spans)), steps / runs


def check_mountain_car_settings():
    settings = mountain_car_settings()
    assert isinstance(settings, dict), f"return a dict of DDPGAgent arguments, got {type(settings).__name__}"
    check_agent(2, 1, 1.0, hidden_units=(4,), **settings)  # a misspelt argument fails here, before the long run
    span, run = explore_valley(settings)
    why = ("it pushes one way for the whole episode (a perturbed actor keeps the sign of its push): it must rock, "
           "tens of steps one way, then the other" if run > 500 else
           f"its pushes keep their direction for {run:.0f} steps in a row, but they are too weak to carry it up the "
           "hills: a larger noise_stddev" if run >= 5 else "noise that keeps pushing one way for many steps")
    assert span >= 1.0, (
        f"with {settings} the car's positions span {span:.2f} of the 1.8 wide track (the tutorial's noise: "
        f"about 0.4); it needs 1.0 or more to rock up the hills: {why}"
    )
    assert run >= 5, (
        f"with {settings} the car spans {span:.2f} of the track, but it pushes the same way for only {run:.1f} "
        "steps in a row on average: noise drawn afresh each step flips the push every other step however large "
        "it is, and those pushes cancel out (this span comes from shaking at full force); the car needs noise "
        "that keeps pushing one way for many steps"
    )


ok_task2 = check("Task 2: mountain_car_settings", check_mountain_car_settings)

# %% [markdown]
# ## Task 3: a budget in environment steps
#
# Train a fresh agent (`DDPGAgent.from_env(env, seed=seed, **agent_settings)`) for
# `steps` environment steps with `train(..., max_total_steps=steps, warmup_steps=warmup_steps,
# update_every=50, seed=seed, verbose=False)`, episodes of at most `max_steps` steps (the
# environment's time limit when `None`), then test it for `test_episodes` noise-free
# episodes on seeds `10_000 + seed` onwards. Return a dict with `history` (the episode
# returns), `steps` (the step count after each episode), `test_mean` and `seconds` (the
# training wall time).
#
# Mind that `train` also stops after `num_episodes` episodes, **200 by default**, whichever
# limit comes first: for a budget in steps, pass a `num_episodes` so large that only
# `max_total_steps` ends the run (e.g. `10**9`). The `info` dict given to `on_episode_end`
# holds the step count so far as `info["steps"]`: count it from there, since episodes end
# early when the lander crashes or the walker falls. `test_mean` is a float, `history` and
# `steps` lists.

# %%
def train_for_steps(env_id: str, env_kwargs: dict, agent_settings: dict, steps: int, warmup_steps: int = 0,
                    seed: int = 0, max_steps: int | None = None, test_episodes: int = 5) -> dict:
    # YOUR CODE HERE
    raise NotImplementedError()


# %%
def check_train_for_steps():
    # no XLA compilation, small networks and no gradient step (learning_starts above the runs' steps): a quick run,
    # since what it checks (what was built, trained and tested, and how) does not depend on learning
    fast = {"jit_compile": False, "hidden_units": (32,), "learning_starts": 1000}
    with runs_recorded() as recorded:  # every episode it runs, with its reset seed, length and actions
        run = train_for_steps("LunarLander-v3", {"continuous": True}, fast, steps=250, warmup_steps=100, seed=2,
                              test_episodes=3)
    assert isinstance(run, dict), f"return a dict, got {type(run).__name__}"
    keys = {"history", "steps", "test_mean", "seconds"}
    assert set(run) == keys, f"the dict should have the keys {sorted(keys)}, got {sorted(run)}"
    assert recorded.agents, "train_for_steps should build its own fresh agent, DDPGAgent.from_env(...)"
    agent = recorded.agents[-1]
    got = settings_of(agent, fast)  # a list given as hidden_units reads as the tuple
    assert got == fast, (
        f"agent_settings={fast} built an agent with {got}: pass them on, "
        "DDPGAgent.from_env(env, seed=seed, **agent_settings)"
    )
    assert agent.config.seed == 2, (
        f"seed=2 built an agent with seed {agent.config.seed}: DDPGAgent.from_env(env, seed=seed, ...)")
    training = recorded.training()
    assert training and training[0].seed == 2, (
        f"the training's first episode started from seed {training[0].seed if training else None}, expected 2: "
        "train(..., seed=seed, ...)"
    )
    rhythm = update_every_used(agent)
    assert rhythm == [50], (
        f"train ran with update_every={rhythm[0] if len(rhythm) == 1 else rhythm}, the task asks for "
        "train(..., update_every=50, ...)"
    )
    space = gym.make("LunarLander-v3", continuous=True).action_space
    space.seed(2)  # train seeds the action space with its seed: the warm-up's actions are these draws
    uniform = np.array([space.sample() for _ in range(100)], np.float64)
    taken = np.concatenate([episode.actions for episode in training])[:100]
    assert taken.shape == uniform.shape and np.allclose(taken, uniform), (
        "with warmup_steps=100 the first 100 training actions should be uniformly random draws "
        "(env.action_space.sample()), but they are not: pass warmup_steps=warmup_steps on to train"
    )
    lengths = [episode.length for episode in training]
    assert sum(lengths) >= 250 and sum(lengths[:-1]) < 250, (
        f"a budget of 250 steps trained episodes of {lengths} steps (train finishes the episode it is in, so the "
        "last one should cross 250): pass max_total_steps=steps"
    )
    returns = [episode.total for episode in training]
    assert np.shape(run["history"]) == np.shape(returns) and np.allclose(run["history"], returns), (
        f"'history' should be the training episodes' returns {np.round(returns, 1).tolist()}, got "
        f"{run['history']!r}: what train returns"
    )
    totals = list(np.cumsum(lengths))
    if list(run["steps"]) != totals:
        limit = 1000  # LunarLander's time limit
        mistake = name_the_mistake(run["steps"], {
            f"(episode + 1) x the time limit counts every episode as {limit} steps, but LunarLander's end when the "
            "lander crashes or lands": [(i + 1) * limit for i in range(len(lengths))],
            "those are the episodes' own lengths, not the running total": lengths,
            "those are episode numbers": list(range(len(lengths))),
            "those are episode numbers counted from 1": list(range(1, len(lengths) + 1)),
        }, atol=0)
        raise AssertionError(
            f"'steps' should be the total step count after each episode, {totals} (episodes of {lengths} steps), "
            f"got {run['steps']}" + (f": {mistake}" if mistake else "") + "; collect info['steps'] in on_episode_end"
        )
    assert isinstance(run["test_mean"], float), f"'test_mean' should be a float, got {type(run['test_mean']).__name__}"
    check_tested(recorded, agent, run["test_mean"], episodes=3, first_seed=10_002, name="test_mean",
                 call="test_agent(agent, env, test_episodes, limit, seed=10_000 + seed, verbose=False)")
    assert run["seconds"] > 0, f"'seconds' should be the training's wall time, above 0, got {run['seconds']!r}"
    with runs_recorded() as recorded:
        short = train_for_steps("Pendulum-v1", {}, fast, steps=230, max_steps=1, test_episodes=1)
    assert len(short["history"]) == 230 and short["steps"][-1] == 230, (
        f"with max_steps=1 a budget of 230 steps is 230 one-step episodes; got {len(short['history'])} episodes "
        f"and {short['steps'][-1] if short['steps'] else 0} steps: pass max_steps on to train, and a num_episodes "
        "large enough (train stops after 200 episodes by default) that max_total_steps ends the run"
    )
    lengths = [episode.length for episode in recorded.tests()]
    assert lengths == [1], (
        f"with max_steps=1 and test_episodes=1 the test should be one episode of 1 step, got episodes of {lengths} "
        "steps: pass the same limit on to test_agent, test_agent(agent, env, test_episodes, limit, ...)"
    )


ok_task3 = check("Task 3: train_for_steps", check_train_for_steps)

# %% [markdown]
# ## Defaults against what it takes
#
# For each environment, two runs on seed 0 with the same budget:
#
# * **defaults**: the tutorial's agent unchanged (Gaussian noise of standard deviation [0.2](../ddpg_tf/hyperparameters.py), no warm-up);
# * **changed**: MountainCar gets the exploration from task 2; LunarLander and
#   BipedalWalker get smaller noise (0.1: these bodies tip over when shaken) and 10,000
#   steps of uniformly random actions first, so the critic starts from varied data instead
#   of one untrained policy's crashes.
#
# Both keep the tutorial's networks, which are the sizes rl-baselines3-zoo uses for DDPG on
# all three; the budget is the real difference. The budgets here (50k, 60k and 60k steps) are
# what a notebook can run in under half an hour on 2 CPU cores; the zoo's published DDPG runs
# took 300k, 300k and 1M steps. `benchmarks/environments.py` runs the
# changed settings on 3 seeds with larger budgets (the README's table).

# %%
def changed_settings(env_id: str) -> tuple[dict, int]:
    """The agent arguments and warm-up steps of the 'changed' runs."""
    if env_id == "MountainCarContinuous-v0":
        return mountain_car_settings(), 0
    return {"noise_stddev": 0.1}, 10_000


RUNS = {
    "MountainCarContinuous-v0": ({}, budget(50_000, 150)),
    "LunarLander-v3": ({"continuous": True}, budget(60_000, 150)),
    "BipedalWalker-v3": ({}, budget(60_000, 150)),
}
# quick mode (tests): two of the tasks, both branches of changed_settings
RUNS = budget(RUNS, {env_id: RUNS[env_id] for env_id in ("MountainCarContinuous-v0", "LunarLander-v3")})
results = {}
if ok_task2 and ok_task3:
    for env_id, (env_kwargs, steps) in RUNS.items():
        settings, warmup = changed_settings(env_id)
        for arm, (agent_settings, warmup_steps) in {"defaults": ({}, 0),
                                                    "changed": (settings, budget(warmup, 100))}.items():
            run = train_for_steps(env_id, env_kwargs, agent_settings, steps, warmup_steps, seed=0,
                                  max_steps=budget(None, 100), test_episodes=budget(5, 1))
            results[env_id, arm] = run
            print(f"{env_id:>26} {arm:>8}: {len(run['history']):4d} episodes, {run['steps'][-1]:6d} steps, "
                  f"{run['seconds']:5.0f} s; last-10 average {np.mean(run['history'][-10:]):8.1f}, "
                  f"test mean {run['test_mean']:8.1f}")
else:
    print("Tasks 2 and 3 are not both [correct] yet: the comparison and its plot wait for them.")

# %%
if results:
    fig, axes = plt.subplots(1, len(RUNS), figsize=(15, 4))
    for ax, env_id in zip(axes, RUNS):
        for arm in ("defaults", "changed"):
            if (env_id, arm) in results:
                run = results[env_id, arm]
                window = min(10, len(run["history"]))
                ax.plot(np.array(run["steps"]) / 1000, moving_average(run["history"], window), label=arm)
        ax.set_title(env_id)
        ax.set_xlabel("Environment steps (thousands)")
        ax.set_ylabel("Episode return (10-episode average)")
        ax.grid(alpha=0.3)
        ax.legend()
    fig.suptitle("Seed 0: the tutorial's defaults against the changed settings" + (" (quick mode)" if is_quick() else ""))
    fig.tight_layout()
    plt.show()

# %% [markdown]
# ## Going further
#
# * Run a second and third seed before believing any of these numbers: on MountainCar in
#   particular, one seed finds the hilltop and another never does.
# * BipedalWalker needs an order of magnitude more steps than fit here. TD3 (twin critics,
#   delayed actor updates, target smoothing) is the usual next step after DDPG on it.
