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
# # 9. Applications: an arm, a car and a server room
#
# The tutorial ends with three places where DDPG fits: a robot arm reaching for a
# target, a car with three continuous controls, and the cooling of a data centre.
# It sketches each in a few lines but trains none of them. Here each one is trained
# with `ddpg_tf`, and each result is set against simple baselines, because a
# learning curve that goes up says little until you know where "no skill" and
# "obvious hand-made policy" would sit.
#
# 1. **Robot arm**: MuJoCo's `Reacher-v5`, a two-joint arm that must put its
#    fingertip on a random target.
# 2. **Vehicle**: `ddpg_tf/VehicleControl-v0`, a small car model with steering in
#    $[-1, 1]$ and acceleration and braking each in $[0, 1]$: bounds that are not
#    symmetric, which the tutorial's agent cannot express.
# 3. **Data-centre cooling**: `ddpg_tf/DataCentreCooling-v0`, the tutorial's
#    example made into a real environment, where DDPG is measured against every fixed
#    setting on a grid.
#
# The two custom environments live in `ddpg_tf/envs/applications.py`; importing it registers
# them with gymnasium. All timings below are from one full run (about 24 minutes in
# all, most of it the training runs whose times are printed) on a 2-core AMD EPYC CPU,
# with no other training beside it; as everywhere in the course, the digits are this
# CPU's, and another CPU gives results of the same shape with other digits.

# %%
import time

import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np
from gymnasium.utils.env_checker import check_env

from ddpg_tf import DDPGAgent, moving_average, train
from ddpg_tf.course import budget
from ddpg_tf.envs import DATA_CENTRE_ID, VEHICLE_ID, rescale_observations

EVAL_SEEDS = budget(list(range(1000, 1010)), [1000, 1001])  # ten held-out episodes for every policy (quick mode: two)


def episode_returns(env, policy, seeds=EVAL_SEEDS, max_steps=1000):
    """Total reward of one episode per seed, acting with ``policy(observation) -> action``."""
    totals = []
    for seed in seeds:
        observation, _ = env.reset(seed=seed)
        total = 0.0
        for _ in range(max_steps):
            observation, reward, terminated, truncated, _ = env.step(policy(observation))
            total += float(reward)
            if terminated or truncated:
                break
        totals.append(total)
    return np.array(totals)


def random_policy(env, seed=0):
    """Uniformly random actions from the environment's action space (seeded)."""
    env.action_space.seed(seed)
    return lambda observation: env.action_space.sample()


def constant_policy(action):
    """Always the same action, whatever the observation."""
    action = np.asarray(action, dtype=np.float32)
    return lambda observation: action


def agent_policy(agent):
    """The trained actor without exploration noise."""
    return lambda observation: agent.get_action(observation, add_noise=False)


def plot_learning(history, baselines, title, window=10, zoom=None):
    """Episode returns with their moving average, and horizontal lines for baseline policies.

    The legend sits below the axes and the y range leaves room above the highest line,
    so no baseline hides under the frame or behind the legend. ``zoom=(low, high)`` adds a
    second panel on that range of returns, for baselines too close to tell apart at full scale.
    """
    figure, all_axes = plt.subplots(1, 2 if zoom else 1, figsize=(13 if zoom else 8, 4.8), dpi=90, squeeze=False)
    styles = [("--", "tab:green"), (":", "black"), ("-.", "tab:red"), ((0, (5, 2, 1, 2, 1, 2)), "tab:purple")]
    for panel, axes in enumerate(all_axes[0]):
        axes.plot(history, alpha=0.35, label="training episode (with noise)")
        axes.plot(moving_average(history, window), linewidth=2, label=f"average of last {window}")
        for (name, value), (style, colour) in zip(baselines.items(), styles):
            axes.axhline(value, linestyle=style, color=colour, alpha=0.9, linewidth=1.6, label=f"{name}: {value:.1f}")
        if panel == 0:
            values = np.concatenate([np.asarray(history, float), list(baselines.values())])
            span = values.max() - values.min()
            axes.set_ylim(values.min() - 0.05 * span, values.max() + 0.08 * span)
            axes.set_title(title)
        else:
            axes.set_ylim(*zoom)
            axes.set_title(f"the same, returns {zoom[0]} to {zoom[1]}")
        axes.set_xlabel("Episode")
        axes.set_ylabel("Total Reward")
        axes.grid(alpha=0.3)
    all_axes[0][0].legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, fontsize=8)
    figure.tight_layout()
    return figure


# %% [markdown]
# ## 1. A robot arm reaching a target
#
# The tutorial uses pybullet's `KukaBulletEnv-v0`. That environment is written for
# the old `gym` package (its `reset` returns only an observation and its `step`
# returns four values, with a single `done`), so it does not run under gymnasium 1.x
# without a compatibility shim, and pybullet itself is no longer maintained.
# Gymnasium ships MuJoCo arms instead. `Reacher-v5` is the smallest: two joints,
# two bounded torques (the bounds are printed below), and a reward of minus the
# fingertip's distance to the target minus a small cost on the torques. Each episode is
# 50 steps with a new random target.

# %%
# NBVAL_CHECK_OUTPUT
arm_env = gym.make("Reacher-v5")
print("Observation:", arm_env.observation_space)
print("Action:", arm_env.action_space)
print("Steps per episode:", arm_env.spec.max_episode_steps)

# %% [markdown]
# The observation holds the joint angles (as cos and sin), the target's position,
# the joint velocities and the fingertip-to-target vector. Two baselines first:
# random torques, and no torque at all (the arm stays where it starts and the
# reward is just the starting distance, every step).

# %%
arm_random = episode_returns(arm_env, random_policy(arm_env))
arm_zero = episode_returns(arm_env, constant_policy([0.0, 0.0]))
print(f"random policy: mean return {arm_random.mean():.2f} over {len(EVAL_SEEDS)} episodes")
print(f"zero action:   mean return {arm_zero.mean():.2f}")

# %% [markdown]
# `DDPGAgent.from_env` reads the state size, action size and bounds from the
# environment. The tutorial's settings are kept; only the episode length (50) and
# the number of episodes change.

# %%
arm_episodes = budget(400, 3)
arm_agent = DDPGAgent.from_env(arm_env, seed=0)
start = time.perf_counter()
arm_history = train(arm_agent, arm_env, num_episodes=arm_episodes, max_steps=50, seed=0, log_every=40)
arm_seconds = time.perf_counter() - start
print(f"{arm_episodes} episodes ({arm_episodes * 50} steps) in {arm_seconds:.0f} s")

# %%
arm_test = episode_returns(arm_env, agent_policy(arm_agent))
print(f"DDPG (no noise): mean return {arm_test.mean():.2f}, per episode {np.round(arm_test, 1)}")
plot_learning(arm_history, {"DDPG test (no noise)": arm_test.mean(), "random policy": arm_random.mean(),
                            "zero action": arm_zero.mean()}, "DDPG on Reacher-v5")  # fmt: skip
plt.show()

# %% [markdown]
# In this run the noise-free arm scores a mean return of -5.22 on the ten held-out
# targets, against -11.12 for the zero action; random torques score far worse (the
# lines above). The zero action is the baseline to beat: it is not a bad score, since
# standing still costs no torque and the target is never far away. The training curve
# first dips (the logged averages above) while the untrained actor swings the arm hard,
# before the critic has learnt what that costs; it jumps up at about episode 55. After that
# the training episodes, with the exploration noise on every torque, are no better than
# doing nothing: from episode 120 on the logged averages stay at or below the zero
# action's score. Only the noise-free policy beats the zero action. One seed; other seeds
# will differ in detail.

# %% [markdown]
# ## 2. A car with three controls
#
# The tutorial's self-driving example builds its agent with
# `action_high=np.array([1.0, 1.0, 1.0])` for steering, acceleration and braking.
# Its actor maps $\tanh$ onto $[-\text{high}, \text{high}]$, so that agent believes every control
# ranges over [-1, 1]: it may ask for *negative* acceleration and *negative* braking.
# Our package follows the tutorial when `action_low` is left out, which shows the
# problem directly:

# %%
car_env = rescale_observations(gym.make(VEHICLE_ID))
sensors_count = car_env.observation_space.shape[0]
symmetric = DDPGAgent(state_dim=sensors_count, action_dim=3, action_high=np.array([1.0, 1.0, 1.0]), seed=0)
state, _ = car_env.reset(seed=0)
noisy = np.array([symmetric.get_action(state) for _ in range(1000)])
print("assumed low:", symmetric.action_low, " high:", symmetric.action_high)
print("share of 1000 noisy actions below 0 (steering, acceleration, braking):", (noisy < 0).mean(axis=0))

# %% [markdown]
# Half of its exploratory accelerations and over a third of its brakings are negative
# (the shares printed above): values the car cannot take (a real controller would clip
# them, so the critic would learn about actions that never happened). `train` refuses the
# mismatch rather than let it pass:

# %%
# NBVAL_CHECK_OUTPUT
try:
    train(symmetric, car_env, num_episodes=1)
except ValueError as error:
    print("ValueError:", error)

# %% [markdown]
# Passing `action_low` gives each dimension its own range; the actor's $\tanh$ is then
# mapped onto $[\text{low}, \text{high}]$ dimension by dimension.
#
# One more change from the tutorial: the car reports metres, radians, m/s and
# curvatures in 1/m, quantities whose sizes differ by three orders of magnitude.
# `rescale_observations` (used above) wraps the environment in gymnasium's
# `RescaleObservation`, which maps each quantity onto [-1, 1] using the environment's
# observation bounds; the networks handle that much better. It passes the target
# bounds as float32 like the observations (given plain floats, gymnasium warns that
# it lowered their precision).

# %%
# NBVAL_CHECK_OUTPUT
print("car actions:", car_env.action_space)
print("raw observation bounds:", car_env.unwrapped.observation_space)
print("what the agent sees:", car_env.observation_space)

# %%
car_episodes = budget(250, 2)
# gamma 0.95 and a decaying noise (see "What was tried" below for why, with the numbers)
car_agent = DDPGAgent(state_dim=sensors_count, action_dim=3, action_high=np.array([1.0, 1.0, 1.0]),
                      action_low=np.array([-1.0, 0.0, 0.0]), gamma=0.95, noise_decay=0.98, min_noise_stddev=0.05,
                      seed=0)  # fmt: skip
print("low:", car_agent.action_low, " high:", car_agent.action_high)
start = time.perf_counter()
car_history = train(car_agent, car_env, num_episodes=car_episodes, max_steps=200, seed=0, log_every=25)
car_seconds = time.perf_counter() - start
print(f"{car_episodes} episodes in {car_seconds:.0f} s")

# %% [markdown]
# Baselines for the car: random controls, all controls at zero (the car coasts and
# usually drifts off the road at an early bend), and a hand-written lane keeper: steering
# proportional to offset and heading error plus a term that follows the road's
# curvature, throttle or brake proportional to the speed error. A reward of 1 per
# step is the ceiling, so 200 is the most an episode can give.

# %%
car = car_env.unwrapped


def lane_keeper(observation):
    """Hand-tuned proportional controller on the car's true (unscaled) state."""
    steer = -0.5 * car.offset - 2.0 * car.heading + car.WHEELBASE * car.curvature(car.distance) / car.MAX_STEER
    speed_error = car.target_speed - car.speed
    return np.array([np.clip(steer, -1, 1), np.clip(0.5 * speed_error, 0, 1), np.clip(-0.3 * speed_error, 0, 1)],
                    dtype=np.float32)  # fmt: skip


car_results = {
    "DDPG (no noise)": episode_returns(car_env, agent_policy(car_agent)),
    "lane keeper": episode_returns(car_env, lane_keeper),
    "random policy": episode_returns(car_env, random_policy(car_env)),
    "zero action": episode_returns(car_env, constant_policy([0.0, 0.0, 0.0])),
}
for name, returns in car_results.items():
    print(f"{name:16s} mean return {returns.mean():7.2f}   per episode {np.round(returns, 0)}")
plot_learning(car_history, {name: r.mean() for name, r in car_results.items()}, "DDPG on VehicleControl-v0",
              zoom=(170, 202))
plt.show()

# %% [markdown]
# With the right bounds the car learns to drive: this run's noise-free policy scores
# 195.24 on average over the ten held-out roads, far above coasting and random controls
# (the lines above). The hand-written lane keeper is still better, at 198.77, close to
# the ceiling. The curve first falls below zero (the car leaves the road within a few
# steps), then climbs, and the logged averages level off from episode 75 on (the lines
# printed above); the zoomed panel shows the training episodes, with their noise, still
# swinging until the end. This agent uses $\gamma = 0.95$ and an exploration noise that
# shrinks by 2 % per episode down to a floor (the settings are in the training cell). The
# table further down trains the settings that led there, the tutorial's among them.

# %% [markdown]
# ### Where the points go
#
# The reward has three costs, so the gap can be split: per step, the lane cost
# $0.5\,(\text{offset} / \text{half width})^2$, the speed cost
# $0.4\,\big((\text{speed} - \text{target}) / \text{target}\big)^2$ and the
# effort cost $0.1 \times \operatorname{mean}(a^2)$ over the controls $a$, and beside them how much the controls move from one
# step to the next (mean $\lvert a_t - a_{t-1} \rvert$ per control).


# %%
def car_breakdown(env, policy, seeds=EVAL_SEEDS):
    """Mean per-step lane, speed and effort costs, crashes, and mean |a_t - a_(t-1)| per control."""
    road = env.unwrapped
    costs, changes, crashes = [], [], 0
    for seed in seeds:
        observation, _ = env.reset(seed=seed)
        actions = []
        while True:
            action = np.asarray(policy(observation), dtype=np.float32)
            observation, _, terminated, truncated, info = env.step(action)
            actions.append(action)
            speed_error = (info["speed"] - info["target_speed"]) / info["target_speed"]
            costs.append([0.5 * (info["offset"] / road.road_half_width) ** 2, 0.4 * min(speed_error**2, 1.0),
                          0.1 * np.mean(action**2)])  # fmt: skip
            if terminated or truncated:
                crashes += int(terminated)
                break
        changes.append(np.abs(np.diff(np.array(actions), axis=0)).mean(axis=0))
    return np.mean(costs, axis=0), np.mean(changes, axis=0), crashes


print(f"{'':16s} {'per-step cost:':^26s} | {'mean |a_t - a_(t-1)|:':^22s} |")
print(f"{'':16s} {'lane':>8s} {'speed':>8s} {'effort':>8s} | {'steer':>6s} {'accel':>6s} {'brake':>6s} | crashes")
for name, policy in [("DDPG (no noise)", agent_policy(car_agent)), ("lane keeper", lane_keeper)]:
    costs, change, crashes = car_breakdown(car_env, policy)
    print(f"{name:16s} {costs[0]:8.4f} {costs[1]:8.4f} {costs[2]:8.4f} | {change[0]:6.3f} {change[1]:6.3f} "
          f"{change[2]:6.3f} | {crashes}")  # fmt: skip

# %% [markdown]
# DDPG ends about three and a half points per episode short of the lane keeper. The
# largest part of the gap is effort: over an episode it costs DDPG 2.7 points against the
# lane keeper's 0.7 (the table above gives the costs per step, the attempts table below
# both). Speed errors cost DDPG about three times as much as the lane keeper and its lane
# cost adds the rest; neither car crashed. The effort comes from how the controls move:
# DDPG's steering changes by 0.475 per step on average, on a range of 2, against almost
# nothing for the lane keeper, and its throttle and brake move too. This agent chatters.
# It pays little for that because the reward's effort cost,
# $0.1 \times \operatorname{mean}(a^2)$, charges the size of the controls, not their
# change: steering that jumps by a quarter of its range every step costs little while the
# angles stay small, though no real steering rack would take it.

# %% [markdown]
# ### What was tried
#
# The car's settings above are not the tutorial's. The cell below
# trains the attempts that led to them, seed 0 each, everything not listed as for the
# agent above, and scores each on the same ten held-out roads: its mean return, its
# effort cost, and how much its controls move from step to step.

# %%
CAR_ATTEMPTS = {  # name: episodes, settings that differ from the tutorial's
    "the tutorial's settings": (150, {}),
    "twice the budget": (300, {}),
    "shorter horizon": (150, {"gamma": 0.95}),
    "and shrinking noise": (150, {"gamma": 0.95, "noise_decay": 0.98, "min_noise_stddev": 0.05}),
}
CAR_ATTEMPTS = budget(CAR_ATTEMPTS, dict(list(CAR_ATTEMPTS.items())[:1]))  # quick mode (tests): one attempt


def car_attempt(episodes, settings):
    agent = DDPGAgent(state_dim=sensors_count, action_dim=3, action_high=np.array([1.0, 1.0, 1.0]),
                      action_low=np.array([-1.0, 0.0, 0.0]), seed=0, **settings)  # fmt: skip
    start = time.perf_counter()
    train(agent, car_env, num_episodes=episodes, max_steps=200, seed=0, verbose=False)
    return agent, time.perf_counter() - start


def car_scores(agent):
    """Mean return, effort cost per step and mean |a_t - a_(t-1)| over the three controls."""
    costs, change, _ = car_breakdown(car_env, agent_policy(agent))
    return episode_returns(car_env, agent_policy(agent)).mean(), costs[2], change.mean()


attempts = {}
for name, (episodes, settings) in CAR_ATTEMPTS.items():
    agent, seconds = car_attempt(budget(episodes, 1), settings)
    attempts[name] = (budget(episodes, 1), settings, *car_scores(agent), seconds)
attempts["this notebook's agent (above)"] = (car_episodes, {"gamma": 0.95, "noise_decay": 0.98},
                                              *car_scores(car_agent), car_seconds)  # fmt: skip
lane_effort = car_breakdown(car_env, lane_keeper)[0][2]
print(f"{'attempt':30s} | episodes | gamma | noise                           | mean return | effort cost per step "
      f"(per 200 steps) | mean |a_t - a_(t-1)| | training time")
for name, (episodes, settings, mean_return, effort, change, seconds) in attempts.items():
    noise = "0.2 x 0.98 per episode, >= 0.05" if settings.get("noise_decay") else "0.2"
    print(f"{name:30s} | {episodes:8d} | {settings.get('gamma', 0.99):5.2f} | {noise:31s} | {mean_return:11.2f} | "
          f"{effort:.4f} ({effort * 200:4.1f}){'':19s} | {change:20.3f} | {seconds:.0f} s")
print(f"{'lane keeper':30s} | {'':8s} | {'':5s} | {'':31s} | {car_results['lane keeper'].mean():11.2f} | "
      f"{lane_effort:.4f} ({lane_effort * 200:4.1f})")

# %% [markdown]
# Read down the table (one seed each, so differences of a few points say little):
#
# - **The tutorial's settings** learn to drive but chatter the most: effort costs them
#   8.0 points per episode.
# - **Twice the budget** raises the return and halves the effort, but the controls still
#   move a lot.
# - **A shorter horizon**, $\gamma = 0.95$, does better in 150 episodes than the tutorial's
#   $\gamma$ did in 300, with far calmer controls.
#   A critic that looks about 20 steps ahead instead of 100 has less to learn about the
#   far future and, in this run, a smoother policy.
# - **Adding the shrinking noise** gives the calmest controls of all but the lowest return,
#   at the same budget.
# - **The same for 250 episodes**, the agent above, gives the best return and the chatter
#   back.
#
# So no setting here settles the chatter for good: in this one-seed series it comes and
# goes with the budget, and the return and the calm of the controls rank the attempts
# differently. On these numbers the shorter horizon with the constant noise is the best
# compromise (nearly the best return, calm controls, in the same training time as the
# tutorial's settings). What would hold is in the reward: a cost on the change of the controls,
# which is what the cooling task below adds.

# %% [markdown]
# ## 3. Data-centre cooling
#
# The tutorial's third example is a custom environment whose state starts with a
# temperature of 75.0 and a power use of 100.0, and whose two actions are fan speed
# and cooling power, each in $[0, 1]$. `DataCentreCoolingEnv` fills in the rest:
#
# - one step is 15 minutes, an episode 200 steps (about two days);
# - the servers' heat load follows a daily cycle (±35 % around a random mean) with
#   slow random wobble, and the outside temperature has its own daily cycle;
# - the room heats up with the load, is cooled by $\text{cooling} \times \text{fan}$ (cold air has to
#   be blown through the racks), and drifts toward the outside temperature;
# - power use is a base load, plus fan power growing with the **cube** of fan speed,
#   plus chiller power that grows with cooling and with the outside temperature;
# - reward: $-\text{power} / 100$ minus $0.5 \times$ the degrees outside the comfort band
#   72 ± 3 °F, minus a **switching cost**: $0.5 \times$ the total change of the two
#   settings since the previous step (each counted as a fraction of its range). One
#   unit of reward is 100 kW for a quarter of an hour, so swinging the fan from off to
#   full costs as much as 50 kW for 15 minutes: a stand-in for the wear that cycling
#   fans and chillers causes. The settings in force are part of the observation, so
#   the agent can see what a change would cost. (`switching_cost=0` turns it off;
#   what that does is measured below.)
#
# Because fan power is cubic and the cooling effect is a product, the cheapest fan
# and cooling mix for a given heat load changes with the load. No single fixed
# setting is right all day, which is what gives a learning controller something to
# win. First, gymnasium's own checker:

# %%
# NBVAL_CHECK_OUTPUT
cooling_env = gym.make(DATA_CENTRE_ID)
check_env(cooling_env.unwrapped)
print("check_env passed")
print("Observation:", cooling_env.observation_space)
print("Action:", cooling_env.action_space)
observation, info = cooling_env.reset(seed=0)
print("start: temperature", observation[0], "power", observation[1])

# %% [markdown]
# `check_env` exercises `reset` and `step` with and without seeds, checks that
# observations lie in the declared space with the declared dtype, and that seeding
# makes episodes reproducible; it prints nothing when all is well.
#
# ### The baseline: the best fixed setting
#
# A fair opponent for DDPG is not one arbitrary setting but the best of many. Every
# combination of fan speed and cooling power on a grid is run on the same held-out
# episodes as DDPG will be.

# %%
grid = np.linspace(0.0, 1.0, budget(11, 3))
fixed_returns = np.array([[episode_returns(cooling_env, constant_policy([fan, cool])).mean() for cool in grid]
                          for fan in grid])  # fmt: skip
best_fan_index, best_cool_index = np.unravel_index(np.argmax(fixed_returns), fixed_returns.shape)
best_fixed = np.array([grid[best_fan_index], grid[best_cool_index]], dtype=np.float32)
print(f"best fixed setting: fan {best_fixed[0]:.1f}, cooling {best_fixed[1]:.1f}, "
      f"mean return {fixed_returns.max():.1f}")  # fmt: skip

colour_range = 600  # the scale spans the best 600 points; anything worse gets the darkest colour
floor = fixed_returns.max() - colour_range
step = grid[1] - grid[0]
figure, axes = plt.subplots(figsize=(7.5, 6.2), dpi=90)
image = axes.imshow(fixed_returns, origin="lower", cmap="viridis", vmin=floor, vmax=fixed_returns.max(),
                    extent=(-step / 2, 1 + step / 2, -step / 2, 1 + step / 2))  # fmt: skip
for i, fan in enumerate(grid):
    for j, cool in enumerate(grid):
        value = fixed_returns[i, j]
        axes.text(cool, fan, f"{value:.0f}", ha="center", va="center", fontsize=6.5,
                  color="k" if value > floor + colour_range / 2 else "w")  # fmt: skip
axes.add_patch(plt.Rectangle((best_fixed[1] - step / 2, best_fixed[0] - step / 2), step, step,
                             fill=False, edgecolor="r", linewidth=2.5))  # fmt: skip
axes.set_title("Mean return of each fixed setting (red frame: the best)")
axes.set_xlabel("cooling power")
axes.set_ylabel("fan speed")
figure.colorbar(image, extend="min", label=f"mean return (below {floor:.0f}: darkest colour)")
plt.show()

# %% [markdown]
# The observation mixes degrees, kilowatts and sine waves, so it is rescaled as for
# the car. The agent is built from the wrapped environment; its bounds come out as
# [0, 1] for both actions.

# %%
cooling_scaled = rescale_observations(gym.make(DATA_CENTRE_ID))
cooling_episodes = budget(150, 1)
cooling_agent = DDPGAgent.from_env(cooling_scaled, seed=0)
print("low:", cooling_agent.action_low, " high:", cooling_agent.action_high)
start = time.perf_counter()
cooling_history = train(cooling_agent, cooling_scaled, num_episodes=cooling_episodes, max_steps=200, seed=0,
                        log_every=15)  # fmt: skip
cooling_seconds = time.perf_counter() - start
print(f"{cooling_episodes} episodes in {cooling_seconds:.0f} s")

# %%
def trace(env, policy, seed):
    """Per-step temperature, power, load, fan, cooling, reward and switching cost over one episode."""
    observation, info = env.reset(seed=seed)
    rows = []
    done = False
    while not done:
        action = policy(observation)
        observation, reward, terminated, truncated, info = env.step(action)
        switching = env.unwrapped.switching_cost * info["switching"]
        rows.append([info["temperature"], info["power"], info["it_load"], action[0], action[1], reward, switching])
        done = terminated or truncated
    return np.array(rows)


def summarise(name, traces):
    """Mean return, its switching-cost share, and mean |a_t - a_(t-1)| per setting over the episodes."""
    returns = np.array([rows[:, 5].sum() for rows in traces])
    switching_cost = np.mean([rows[:, 6].sum() for rows in traces])
    change = np.mean([np.abs(np.diff(rows[:, 3:5], axis=0)).mean(axis=0) for rows in traces], axis=0)
    print(f"{name:19s} mean return {returns.mean():7.1f} (of which switching cost {-switching_cost:6.1f}),"
          f" mean |a_t - a_(t-1)|: fan {change[0]:.3f}, cooling {change[1]:.3f}")  # fmt: skip
    return returns


ddpg_traces = [trace(cooling_scaled, agent_policy(cooling_agent), seed) for seed in EVAL_SEEDS]
fixed_traces = [trace(cooling_env, constant_policy(best_fixed), seed) for seed in EVAL_SEEDS]
cooling_ddpg = summarise("DDPG (no noise)", ddpg_traces)
cooling_best_fixed = summarise("best fixed setting", fixed_traces)
print(f"DDPG per episode       {np.round(cooling_ddpg, 0)}")
print(f"best fixed per episode {np.round(cooling_best_fixed, 0)}")
print(f"DDPG better on {np.sum(cooling_ddpg > cooling_best_fixed)} of {len(EVAL_SEEDS)} episodes")
plot_learning(cooling_history, {"DDPG test (no noise)": cooling_ddpg.mean(),
                                "best fixed setting": cooling_best_fixed.mean()},
              "DDPG on DataCentreCooling-v0")  # fmt: skip
plt.show()

# %% [markdown]
# ### One episode, hour by hour
#
# Totals hide *how* a controller wins. The traces below follow one held-out
# episode: the room temperature against its comfort band, the plant's power use,
# and the settings each controller chose, beside the heat load it faced.


# %%
ddpg_trace, fixed_trace = ddpg_traces[0], fixed_traces[0]
hours = np.arange(len(ddpg_trace)) * 0.25
room = cooling_env.unwrapped

figure, axes = plt.subplots(4, 1, figsize=(11.5, 10), dpi=90, sharex=True)
band = (room.target_temperature - room.comfort_half_width, room.target_temperature + room.comfort_half_width)
axes[0].axhspan(*band, color="g", alpha=0.12, label="comfort band")
axes[0].plot(hours, ddpg_trace[:, 0], label="DDPG")
axes[0].plot(hours, fixed_trace[:, 0], label="best fixed setting")
axes[0].set_ylabel("temperature (°F)")
axes[0].set_title(f"One held-out episode (seed {EVAL_SEEDS[0]})")
axes[1].plot(hours, ddpg_trace[:, 1], label=f"DDPG power use (mean {ddpg_trace[:, 1].mean():.0f} kW)")
axes[1].plot(hours, fixed_trace[:, 1], label=f"best fixed power use (mean {fixed_trace[:, 1].mean():.0f} kW)")
axes[1].plot(hours, ddpg_trace[:, 2], "k:", label="IT heat load (kW)")
axes[1].set_ylabel("kW")
for ax, column, name in [(axes[2], 3, "fan speed"), (axes[3], 4, "cooling power")]:
    ax.plot(hours, ddpg_trace[:, column], label=f"DDPG {name}")
    ax.plot(hours, fixed_trace[:, column], label=f"best fixed {name}")
    ax.set_ylim(-0.05, 1.05)
    ax.set_ylabel(name)
axes[3].set_xlabel("hours")
for ax in axes:
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)  # beside the panel, over no curve
figure.tight_layout()
plt.show()

# %%
for name, rows in [("DDPG", ddpg_trace), ("best fixed", fixed_trace)]:
    inside = np.mean(np.abs(rows[:, 0] - room.target_temperature) <= room.comfort_half_width)
    print(f"{name:10s}: {inside:5.1%} of steps in the comfort band, mean power {rows[:, 1].mean():5.1f} kW, "
          f"temperature {rows[:, 0].min():.1f} to {rows[:, 0].max():.1f} °F, return {rows[:, 5].sum():.1f}")
print(f"training time: arm {arm_seconds:.0f} s, car {car_seconds:.0f} s, cooling {cooling_seconds:.0f} s")

# %% [markdown]
# Is DDPG's mix of fan and cooling the cheapest for the cooling it gets? The room is
# cooled by $\text{cooling} \times \text{fan}$, and fan power grows with the cube of its speed.
# Take DDPG's median settings in the traced episode, and the split that gives the same
# product with fan and cooling equal, and compare the plant's power
# (`DataCentreCoolingEnv.plant_power`) on a hot afternoon, 85 °F outside:

# %%
fan, cool = np.median(ddpg_trace[:, 3]), np.median(ddpg_trace[:, 4])
even = np.sqrt(fan * cool)
for name, (f, c) in (("DDPG's median settings", (fan, cool)), ("the same product, split evenly", (even, even))):
    print(f"{name:31s}: fan {f:.2f}, cooling {c:.2f}, cooling x fan {f * c:.3f}, "
          f"power {room.plant_power(f, c, 85.0):6.1f} kW")
print(f"the even split saves {room.plant_power(fan, cool, 85.0) - room.plant_power(even, even, 85.0):.1f} kW")

# %% [markdown]
# Over the ten held-out episodes DDPG's mean return is -241.7, against -637.4 for the
# best of the 121 fixed settings, and it is better on all ten. Its switching cost is
# small: its fan does not move at all and its cooling moves little (the lines above). In
# the traced episode it keeps the room in the comfort band 92.0% of the time, just over
# the band's top at the load's peaks, while the best fixed setting, on less power, lets
# the room climb far above the band when the load peaks (the lines printed above give
# both).

# %% [markdown]
# ### How DDPG cools, and where it could gain
#
# The traces show how: DDPG holds the fan at full speed for the whole episode and moves
# the cooling power slowly with the heat load, higher while the load is high, with no
# step-to-step flipping. It is smooth, but not the cheapest way to cool: a fan at full
# speed costs 50 kW by itself, and with fan power cubic in speed a slower fan with more
# cooling removes the same heat for less power. DDPG's median settings and the even split with
# the same product (the lines printed above) both give
# $\text{cooling} \times \text{fan} = 0.430$, and at 85 °F outside the even split needs
# 11.1 kW less. That is where a better policy would gain.

# %% [markdown]
# **Why the switching cost.** Without it, nothing in the reward speaks against switching
# fan and cooling between off and full from one step to the next. The cell below trains
# the same agent with `switching_cost=0` and scores both on the ten held-out episodes:
# how much the settings move, comfort and power, and the return with and without the cost.

# %%
free_env = rescale_observations(gym.make(DATA_CENTRE_ID, switching_cost=0.0))
free_agent = DDPGAgent.from_env(free_env, seed=0)
start = time.perf_counter()
train(free_agent, free_env, num_episodes=cooling_episodes, max_steps=200, seed=0, verbose=False)
free_seconds = time.perf_counter() - start


def cooling_scores(agent):
    """Mean |a_t - a_(t-1)|, share of steps in the band, mean power, return without and with the cost."""
    traces = [trace(cooling_scaled, agent_policy(agent), seed) for seed in EVAL_SEEDS]
    rows = np.concatenate(traces)
    change = np.mean([np.abs(np.diff(t[:, 3:5], axis=0)).mean() for t in traces])
    inside = np.mean(np.abs(rows[:, 0] - room.target_temperature) <= room.comfort_half_width)
    without = episode_returns(free_env, agent_policy(agent)).mean()
    return change, inside, rows[:, 1].mean(), without, np.mean([t[:, 5].sum() for t in traces])


print(f"{'trained with':22s} | mean |a_t - a_(t-1)| | in comfort band | mean power | return without the cost | "
      "with it (0.5)")
for name, agent in (("switching_cost=0", free_agent), ("switching_cost=0.5", cooling_agent)):
    change, inside, power, without, with_cost = cooling_scores(agent)
    print(f"{name:22s} | {change:20.3f} | {inside:15.1%} | {power:7.1f} kW | {without:23.1f} | {with_cost:.1f}")
print(f"training time without the cost: {free_seconds:.0f} s")

# %% [markdown]
# Trained without the cost, the agent switches: its settings move by 0.743 per step on
# average, on a range of 1, against 0.009 with the cost. And the switching does not hurt
# the room: over the ten episodes it keeps more steps in the comfort band, on less power
# (the table above), and its return without the cost is about 58 points better. Charged
# the cost, its switching makes it the worse of the two by far (the table's last column).
#
# So the switching cost buys calm settings at a price of about 29 kW on average, and
# whether that is worth paying is the designer's decision (how much a real plant's wear
# from cycling costs), not the agent's: the agent optimises the reward it is given. One
# reading of why switching is so cheap here, from the model rather than from a run: the
# room is cooled by $\text{cooling} \times \text{fan}$, so running both at full for a
# share $d$ of the time removes as much heat as holding both at $\sqrt{d}$, while the
# chiller's power, linear in the cooling setting, is smaller for the first ($d$ against
# $\sqrt{d}$ of its full power; the fan's, cubic, is larger: $d$ against $d^{3/2}$).
# Where the chiller's share of the power is the larger, the model favours bang-bang
# control, and the switching cost is what stands in for the wear that makes a real plant
# avoid it.

# %% [markdown]
# ## What to take away
#
# - An application is a choice of environment, bounds and reward; the agent is the
#   same `DDPGAgent` throughout. Each of the three tasks trained in a few minutes here
#   (the times are printed above).
# - Give each action dimension its own range (`action_low`): the tutorial's
#   symmetric `action_high` lets the car "brake negatively".
# - Rescale observations that mix units (`rescale_observations`, gymnasium's
#   `RescaleObservation` with float32 bounds) before they reach the networks.
# - Judge a result against baselines: doing nothing, random actions, the best fixed
#   setting, a simple hand-made controller. DDPG beat all of them except the
#   hand-tuned lane keeper, with one seed each.
# - Read the behaviour, not just the return: chatter is invisible in a learning
#   curve. If smooth control matters, the reward must say so, as the cooling task's
#   switching cost does (with it the settings barely move, without it they switch). The
#   car's effort cost charges the size of its controls, not their change, and its chatter came and
#   went with $\gamma$, the noise and the budget in the attempts above.
