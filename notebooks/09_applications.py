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
#    [-1, 1] and acceleration and braking each in [0, 1]: bounds that are not
#    symmetric, which the tutorial's agent cannot express.
# 3. **Data-centre cooling**: `ddpg_tf/DataCentreCooling-v0`, the tutorial's
#    example (temperature 75.0, power 100.0, fan speed and cooling power in [0, 1])
#    made into a real environment, where DDPG is measured against every fixed
#    setting on a grid.
#
# The two custom environments live in `ddpg_tf/envs.py`; importing it registers
# them with gymnasium. All timings below are from one run on a 2-core CPU machine.

# %%
import time

import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np
from gymnasium.utils.env_checker import check_env
from gymnasium.wrappers import RescaleObservation

from ddpg_tf import DDPGAgent, moving_average, test_agent, train
from ddpg_tf.course import budget
from ddpg_tf.envs import DATA_CENTRE_ID, VEHICLE_ID, DataCentreCoolingEnv, VehicleControlEnv

EVAL_SEEDS = list(range(1000, 1010))  # the same ten held-out episodes for every policy of a task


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


def plot_learning(history, baselines, title, window=10):
    """Episode returns with their moving average, and horizontal lines for baseline policies."""
    figure, axes = plt.subplots(figsize=(8, 4.2), dpi=90)
    axes.plot(history, alpha=0.35, label="training episode (with noise)")
    axes.plot(moving_average(history, window), linewidth=2, label=f"average of last {window}")
    for (name, value), style in zip(baselines.items(), ["--", ":", "-."]):
        axes.axhline(value, linestyle=style, color="k", alpha=0.7, label=f"{name}: {value:.1f}")
    axes.set_title(title)
    axes.set_xlabel("Episode")
    axes.set_ylabel("Total Reward")
    axes.grid(alpha=0.3)
    axes.legend(loc="lower right", fontsize=8)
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
# two torques in [-1, 1], and a reward of minus the fingertip's distance to the
# target minus a small cost on the torques. Each episode is 50 steps with a new
# random target.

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
# In this run (seed 0, 400 episodes, 83 s on a 2-core CPU) the noise-free arm scores
# a mean return of -5.84 on the ten held-out targets (between -3.7 and -8.7 per
# episode), against -11.12 for doing nothing and -42.01 for random torques. The
# zero-action baseline is the one to beat: it is not a bad score, since
# standing still costs no torque and the target is never far away. The training
# curve also shows a dip early on (the average of the last 40 episodes falls to
# -88.5 around episode 40) while the untrained actor swings the arm hard, before the
# critic has learnt what that costs. Later, the training episodes (with noise of
# standard deviation 0.2 on every torque) hover around -11 to -12, no better than
# doing nothing: only the noise-free policy beats the zero action. One seed; other
# seeds will differ in detail.

# %% [markdown]
# ## 2. A car with three controls
#
# The tutorial's self-driving example builds its agent with
# `action_high=np.array([1.0, 1.0, 1.0])` for steering, acceleration and braking.
# Its actor maps tanh onto `[-high, high]`, so that agent believes every control
# ranges over [-1, 1]: it may ask for *negative* acceleration and *negative* braking.
# Our package follows the tutorial when `action_low` is left out, which shows the
# problem directly:

# %%
car_env = RescaleObservation(gym.make(VEHICLE_ID), -1.0, 1.0)
sensors_count = car_env.observation_space.shape[0]
symmetric = DDPGAgent(state_dim=sensors_count, action_dim=3, action_high=np.array([1.0, 1.0, 1.0]), seed=0)
state, _ = car_env.reset(seed=0)
noisy = np.array([symmetric.get_action(state) for _ in range(1000)])
print("assumed low:", symmetric.action_low, " high:", symmetric.action_high)
print("share of 1000 noisy actions below 0 (steering, acceleration, braking):", (noisy < 0).mean(axis=0))

# %% [markdown]
# Half of its exploratory accelerations (49.7 %) and over a third of its brakings
# (36 %) are negative: values the car cannot take (a real controller would clip them, so the critic would learn
# about actions that never happened). `train` refuses the mismatch rather than let
# it pass:

# %%
# NBVAL_CHECK_OUTPUT
try:
    train(symmetric, car_env, num_episodes=1)
except ValueError as error:
    print("ValueError:", error)

# %% [markdown]
# Passing `action_low` gives each dimension its own range; the actor's tanh is then
# mapped onto `[low, high]` dimension by dimension.
#
# One more change from the tutorial: the car reports metres, radians, m/s and
# curvatures in 1/m, quantities whose sizes differ by three orders of magnitude.
# `gymnasium.wrappers.RescaleObservation` (used above) maps each onto [-1, 1] using
# the environment's observation bounds, which the networks handle much better.

# %%
# NBVAL_CHECK_OUTPUT
print("car actions:", car_env.action_space)
print("raw observation bounds:", car_env.unwrapped.observation_space)
print("what the agent sees:", car_env.observation_space)

# %%
car_episodes = budget(150, 2)
car_agent = DDPGAgent(state_dim=sensors_count, action_dim=3, action_high=np.array([1.0, 1.0, 1.0]),
                      action_low=np.array([-1.0, 0.0, 0.0]), seed=0)  # fmt: skip
print("low:", car_agent.action_low, " high:", car_agent.action_high)
start = time.perf_counter()
car_history = train(car_agent, car_env, num_episodes=car_episodes, max_steps=200, seed=0, log_every=15)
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
plot_learning(car_history, {name: r.mean() for name, r in list(car_results.items())[:3]},
              "DDPG on VehicleControl-v0")  # fmt: skip
plt.show()

# %% [markdown]
# With the right bounds the car learns to drive: this run's noise-free policy
# scores 188.14 on average over the ten held-out roads (186 to 192 each), against 14.33 for coasting and 31.66 for random controls. The
# hand-written lane keeper is still better at 198.77, close to the ceiling of 200:
# 150 episodes (103 s here) get DDPG most of the way, not all of it. The curve
# dips first (average 2.65 around episode 15, when the car leaves the road within a
# few steps) and reaches about 180 by episode 75.

# %% [markdown]
# ## 3. Data-centre cooling
#
# The tutorial's third example is a custom environment whose state starts with a
# temperature of 75.0 and a power use of 100.0, and whose two actions are fan speed
# and cooling power, each in [0, 1]. `DataCentreCoolingEnv` fills in the rest:
#
# - one step is 15 minutes, an episode 200 steps (about two days);
# - the servers' heat load follows a daily cycle (±35 % around a random mean) with
#   slow random wobble, and the outside temperature has its own daily cycle;
# - the room heats up with the load, is cooled by `cooling × fan` (cold air has to
#   be blown through the racks), and drifts toward the outside temperature;
# - power use is a base load, plus fan power growing with the **cube** of fan speed,
#   plus chiller power that grows with cooling and with the outside temperature;
# - reward: `-power / 100` minus `0.5 ×` the degrees outside the comfort band
#   72 ± 3 °F.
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

figure, axes = plt.subplots(figsize=(6, 4.8), dpi=90)
image = axes.imshow(np.maximum(fixed_returns, np.percentile(fixed_returns, 20)), origin="lower",
                    extent=(-0.05, 1.05, -0.05, 1.05), cmap="viridis")  # fmt: skip
axes.plot(best_fixed[1], best_fixed[0], "r*", markersize=14, label="best fixed setting")
axes.set_title("Mean return of each fixed setting (low values clipped)")
axes.set_xlabel("cooling power")
axes.set_ylabel("fan speed")
axes.legend(loc="upper right")
figure.colorbar(image, label="mean return")
plt.show()

# %% [markdown]
# The observation mixes degrees, kilowatts and sine waves, so it is rescaled to
# [-1, 1] as for the car. The agent is built from the wrapped environment; its
# bounds come out as [0, 1] for both actions.

# %%
cooling_scaled = RescaleObservation(gym.make(DATA_CENTRE_ID), -1.0, 1.0)
cooling_episodes = budget(150, 2)
cooling_agent = DDPGAgent.from_env(cooling_scaled, seed=0)
print("low:", cooling_agent.action_low, " high:", cooling_agent.action_high)
start = time.perf_counter()
cooling_history = train(cooling_agent, cooling_scaled, num_episodes=cooling_episodes, max_steps=200, seed=0,
                        log_every=15)  # fmt: skip
cooling_seconds = time.perf_counter() - start
print(f"{cooling_episodes} episodes in {cooling_seconds:.0f} s")

# %%
cooling_ddpg = episode_returns(cooling_scaled, agent_policy(cooling_agent))
cooling_best_fixed = episode_returns(cooling_env, constant_policy(best_fixed))
print(f"DDPG (no noise):    mean return {cooling_ddpg.mean():8.1f}   per episode {np.round(cooling_ddpg, 0)}")
print(f"best fixed setting: mean return {cooling_best_fixed.mean():8.1f}   per episode {np.round(cooling_best_fixed, 0)}")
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
def trace(env, policy, seed):
    """Per-step temperature, power, load and action over one episode."""
    observation, info = env.reset(seed=seed)
    rows = []
    done = False
    while not done:
        action = policy(observation)
        observation, reward, terminated, truncated, info = env.step(action)
        rows.append([info["temperature"], info["power"], info["it_load"], action[0], action[1], reward])
        done = terminated or truncated
    return np.array(rows)


ddpg_trace = trace(cooling_scaled, agent_policy(cooling_agent), EVAL_SEEDS[0])
fixed_trace = trace(cooling_env, constant_policy(best_fixed), EVAL_SEEDS[0])
hours = np.arange(len(ddpg_trace)) * 0.25
room = cooling_env.unwrapped

figure, axes = plt.subplots(3, 1, figsize=(9, 8), dpi=90, sharex=True)
band = (room.target_temperature - room.comfort_half_width, room.target_temperature + room.comfort_half_width)
axes[0].axhspan(*band, color="g", alpha=0.12, label="comfort band")
axes[0].plot(hours, ddpg_trace[:, 0], label="DDPG")
axes[0].plot(hours, fixed_trace[:, 0], label="best fixed setting")
axes[0].set_ylabel("temperature (°F)")
axes[0].set_title(f"One held-out episode (seed {EVAL_SEEDS[0]})")
axes[1].plot(hours, ddpg_trace[:, 1], label=f"DDPG (mean {ddpg_trace[:, 1].mean():.0f} kW)")
axes[1].plot(hours, fixed_trace[:, 1], label=f"best fixed (mean {fixed_trace[:, 1].mean():.0f} kW)")
axes[1].set_ylabel("power use (kW)")
axes[2].plot(hours, ddpg_trace[:, 3], label="DDPG fan speed")
axes[2].plot(hours, ddpg_trace[:, 4], label="DDPG cooling power")
axes[2].plot(hours, ddpg_trace[:, 2] / 200, "k:", label="IT heat load / 200 kW")
axes[2].set_ylabel("setting")
axes[2].set_xlabel("hours")
for ax in axes:
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
figure.tight_layout()
plt.show()

# %%
for name, rows in [("DDPG", ddpg_trace), ("best fixed", fixed_trace)]:
    inside = np.mean(np.abs(rows[:, 0] - room.target_temperature) <= room.comfort_half_width)
    print(f"{name:10s}: {inside:5.1%} of steps in the comfort band, mean power {rows[:, 1].mean():5.1f} kW, "
          f"temperature {rows[:, 0].min():.1f} to {rows[:, 0].max():.1f} °F, return {rows[:, 5].sum():.1f}")
print(f"training time: arm {arm_seconds:.0f} s, car {car_seconds:.0f} s, cooling {cooling_seconds:.0f} s")

# %% [markdown]
# Over the ten held-out episodes DDPG's mean return is -183.4, against -637.3 for
# the best of the 121 fixed settings (fan 0.6, cooling 0.6), and it is better on all
# ten. It trained for 150 episodes (120 s here); its training average settled near
# -220 (with noise) by episode 30. In the traced episode it keeps the room in the
# comfort band 99.0 % of the time (69.6 to 75.1 °F) at a mean of 99.5 kW, while the
# best fixed setting lets the room climb to 92.2 °F when the load peaks (20.0 % of
# steps in the band) and still uses 103.7 kW on average.
#
# Look at *how* it wins, though: the learned policy switches fan and cooling
# between full and off almost every 15-minute step. It works here, but it is not
# what an engineer would build: with fan power cubic in speed, a steady medium fan
# would move the same air for less power, and real equipment does not like being
# cycled every quarter hour. The reward never asked for smooth control, so DDPG did
# not bother. A penalty on changes of the settings (or more training) would be the
# next step; a reward says exactly what you want and nothing more.

# %% [markdown]
# ## What to take away
#
# - An application is a choice of environment, bounds and reward; the agent is the
#   same `DDPGAgent` throughout. Three tasks trained in under two minutes each here.
# - Give each action dimension its own range (`action_low`): the tutorial's
#   symmetric `action_high` lets the car "brake negatively".
# - Rescale observations that mix units (`RescaleObservation`) before they reach
#   the networks.
# - Judge a result against baselines: doing nothing, random actions, the best fixed
#   setting, a simple hand-made controller. DDPG beat all of them except the
#   hand-tuned lane keeper, with one seed each.
# - Read the behaviour, not just the return: the cooling policy's on/off chatter is
#   invisible in the learning curve.
