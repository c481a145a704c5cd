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
# # 07b · Exploration: which noise, and random warm-up steps
#
# DDPG's actor is deterministic: in a given state it always picks the same action. A
# learner that only ever does what it currently believes best never finds out whether
# something else would have been better, so during training DDPG acts with **exploration
# noise** added to the actor's action (notebook 07, section 4). This notebook compares the
# three choices the package offers for it, and one more trick, on two tasks that need
# exploration very differently:
#
# - **Gaussian noise** (the tutorial's, `noise_type="gaussian"`): a fresh draw from
#   $\mathcal{N}(0, \sigma^2)$ at every step, independent of the step before ($\sigma$ is
#   `noise_stddev`).
# - **Ornstein-Uhlenbeck (OU) noise** (the DDPG paper's, `noise_type="ou"`): a
#   *temporally correlated* process,
#
#   $$x_{t+1} = x_t - \theta\, x_t\, \Delta t + \sigma \sqrt{\Delta t}\; \varepsilon_t,
#   \qquad \varepsilon_t \sim \mathcal{N}(0, 1),$$
#
#   with $\theta = 0.15$ (the process's pull-back rate, `theta` in `ddpg_tf/noise.py`; not
#   the actor's weights) and $\Delta t = 10^{-2}$ (`dt`). Each step adds a small shock to the
#   previous value and pulls it a little back towards 0, so the noise wanders: it stays on
#   one side of zero for many steps at a time. It is reset to 0 at the start of each episode.
# - **No noise** (`noise_stddev=0`): the agent only ever takes the actor's own action.
# - **Random warm-up steps** (`train(..., warmup_steps=N)`, Spinning Up's `start_steps`):
#   for the first `N` environment steps of the run the agent ignores its actor and takes
#   actions drawn uniformly from the action space, so that the replay buffer starts with
#   varied experience instead of what an untrained actor does.
#
# The two tasks: **Pendulum-v1** (swing a pendulum up and hold it; a reward every step
# says how far from upright it is) and **MountainCarContinuous-v0** (an underpowered car
# in a valley; it gets +100 only when it reaches the flag on the right hill, and pays
# $0.1\,a^2$ for every push $a$, so doing nothing scores 0 and is what a careless
# learner settles on).

# %%
import ddpg_tf  # first: importing it hides TensorFlow's start-up log lines
import time

import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np

from ddpg_tf import DDPGAgent
from ddpg_tf.course import budget, is_quick, load_or_run, on_step_grid, run_dir
from ddpg_tf.fast import policy_snapshot
from ddpg_tf.evaluation import train_and_test
from ddpg_tf.noise import GaussianNoise, OrnsteinUhlenbeckNoise

print("quick mode" if is_quick() else "full mode", "- artifacts in", run_dir())

# %% [markdown]
# ## 1. Two kinds of noise, side by side
#
# 600 steps of each, with the same scale $\sigma = 0.5$, drawn from the package's own noise
# classes. The right panel is what matters for a car: the mean of 50 consecutive pushes,
# i.e. how hard the noise pushes *in one direction* over a few seconds.

# %%
gaussian = GaussianNoise(1, stddev=0.5, seed=0)
ou = OrnsteinUhlenbeckNoise(1, stddev=0.5, seed=0)
paths = {"Gaussian": np.array([gaussian.sample()[0] for _ in range(600)]),
         "Ornstein-Uhlenbeck": np.array([ou.sample()[0] for _ in range(600)])}

figure, (left, right) = plt.subplots(1, 2, figsize=(12, 3.6))
for name, path in paths.items():
    left.plot(path, label=name, linewidth=0.9)
    right.plot(np.convolve(path, np.ones(50) / 50, mode="valid"), label=name)
left.set_title("the noise at each step (sigma = 0.5)", fontsize=10)
right.set_title("mean of the last 50 steps' noise", fontsize=10)
for ax in (left, right):
    ax.axhline(0, color="black", linewidth=0.6)
    ax.set_xlabel("step")
    ax.set_ylabel("noise added to the action")
    ax.grid(alpha=0.3)
left.legend(fontsize=8)
figure.tight_layout()
plt.show()

# %% [markdown]
# The same paths in numbers: how much each step's noise resembles the step before's, the
# longest stretch the noise stays on one side of zero, and the strongest 50-step mean push.

# %%
# NBVAL_CHECK_OUTPUT
for name, path in paths.items():
    lag1 = np.corrcoef(path[:-1], path[1:])[0, 1]
    changes = np.flatnonzero(np.diff(np.sign(path)) != 0)
    longest = np.diff(np.concatenate([[-1], changes, [len(path) - 1]])).max()
    print(f"{name:18s}: std {path.std():.2f}, correlation with the step before {lag1:+.2f}, "
          f"longest stretch on one side of zero {longest} steps, "
          f"mean of 50 steps up to {np.abs(np.convolve(path, np.ones(50) / 50, mode='valid')).max():.2f}")

# %% [markdown]
# Gaussian noise forgets itself at every step: its correlation with the step before is
# about 0, it never stays on one side of zero for more than a few steps, and averaged over
# 50 steps it nearly cancels. The OU process carries each value into the next (correlation
# 0.99): here it stayed on one side of zero for 340 steps in a row, and its 50-step mean
# reached 0.70, five times the Gaussian's. (Its spread is smaller than the Gaussian's over
# these 600 steps because it starts at 0 and grows slowly, about $\sigma \sqrt{t\,\Delta t}$
# at first.)

# %% [markdown]
# ## 2. How far the car gets while it explores
#
# Before any learning the actor's own action is close to 0, so what the car does is
# almost all noise. For each kind of exploration: 3 untrained agents (seeds 0-2), 3
# episodes each (999 steps unless the car reaches the flag at position [0.45](https://gymnasium.farama.org/environments/classic_control/mountain_car_continuous/)): the
# highest position reached on the right, the span of positions visited (the track runs from
# [-1.2](https://gymnasium.farama.org/environments/classic_control/mountain_car_continuous/) to 0.6, the valley's bottom is near [-0.52](https://gymnasium.farama.org/environments/classic_control/mountain_car_continuous/)), and how many episodes
# reached the flag.
# "uniform random" is what the warm-up steps do.

# %%
def explore_mountain_car(kind, seeds=(0, 1, 2), episodes=budget(3, 1)):
    rightmost, spans, reached = [], [], 0
    for seed in seeds:
        env = gym.make("MountainCarContinuous-v0")
        settings = {"none": {"noise_stddev": 0.0}, "Gaussian": {"noise_stddev": 0.5},
                    "OU": {"noise_type": "ou", "noise_stddev": 0.5}, "uniform random": {}}[kind]
        agent = DDPGAgent.from_env(env, seed=seed, **settings)
        act = policy_snapshot(agent, add_noise=True)  # get_action in numpy: the same actions, faster
        env.action_space.seed(seed)
        for episode in range(episodes):
            state, _ = env.reset(seed=100 * seed + episode)
            agent.noise.reset()
            positions, done = [state[0]], False
            while not done:
                action = env.action_space.sample() if kind == "uniform random" else act(state)
                state, _, terminated, truncated, _ = env.step(action)
                positions.append(state[0])
                done = terminated or truncated
            rightmost.append(max(positions))
            spans.append(max(positions) - min(positions))
            reached += bool(terminated)
        env.close()
    return {"rightmost": np.mean(rightmost), "span": np.mean(spans), "reached": reached, "of": len(spans)}


print(f"{'exploration':15s} | highest position (mean) | span of positions (mean) | episodes at the flag")
for kind in ("none", "Gaussian", "OU", "uniform random"):
    e = explore_mountain_car(kind)
    print(f"{kind:15s} | {e['rightmost']:23.2f} | {e['span']:24.2f} | {e['reached']} of {e['of']}")

# %% [markdown]
# Without noise the car barely leaves the bottom of the valley (its positions span 0.12);
# Gaussian noise rocks it a little (0.50); OU noise and uniformly random actions take it
# furthest (spans 0.83 and 0.91, highest positions -0.10 and -0.05). None of the 36
# untrained episodes reached the flag: exploration alone does not solve the task, it only
# decides whether the replay buffer ever holds a transition near the flag for the critic
# to learn from.

# %% [markdown]
# ## 3. The learning runs
#
# Every combination of exploration noise (none, Gaussian, OU) and warm-up (none, or 10
# episodes' worth of uniform random actions) on both tasks, 3 seeds each: 36 runs. The
# noise scale is each task's usual one: the tutorial's 0.2 on Pendulum (torque range
# [-2, 2]), 0.5 on the mountain car (the setting `benchmarks/environments.py` uses; action
# range [-1, 1]). Everything else is the tutorial's default. Each run trains with 50
# gradient steps every 50 environment steps (as many updates as one per step), runs
# noise-free evaluation episodes during training, and ends with 10 noise-free test
# episodes from start states it never saw (`ddpg_tf.evaluation.train_and_test`).

# %%
TASKS = {
    "Pendulum-v1": {"noise_stddev": 0.2, "steps": budget(20_000, 400), "warmup_steps": budget(2_000, 200),
                    "eval_every": budget(10, 1), "eval_episodes": budget(5, 1)},
    "MountainCarContinuous-v0": {"noise_stddev": 0.5, "steps": budget(50_000, 999), "warmup_steps": budget(10_000, 500),
                                 "eval_every": budget(5, 1), "eval_episodes": budget(3, 1)},
}
NOISES = {"none": {"noise_stddev": 0.0}, "Gaussian": {"noise_type": "gaussian"}, "OU": {"noise_type": "ou"}}
NOISES = budget(NOISES, {"OU": NOISES["OU"]})  # quick mode (tests): one run per task, the same code
WARMUPS = budget(["no warm-up", "warm-up"], ["warm-up"])
SEEDS = budget([0, 1, 2], [0])
TEST_EPISODES = budget(10, 1)
SETTINGS = {"tasks": TASKS, "noises": NOISES, "seeds": SEEDS, "test_episodes": TEST_EPISODES}
KEYS = [f"{task}|{noise}|{warmup}|{seed}" for task in TASKS for noise in NOISES for warmup in WARMUPS
        for seed in SEEDS]


def run_one(key):
    task, noise, warmup, seed = key.split("|")
    setting = TASKS[task]
    hyperparameters = {"noise_stddev": setting["noise_stddev"], **NOISES[noise]}
    outcome = train_and_test(task, int(seed), hyperparameters=hyperparameters, max_total_steps=setting["steps"],
                             warmup_steps=setting["warmup_steps"] if warmup == "warm-up" else 0,
                             test_episodes=TEST_EPISODES, eval_every=setting["eval_every"],
                             eval_episodes=setting["eval_episodes"])
    return {"test": outcome["test_rewards"], "evaluations": outcome["evaluations"],
            "train_rewards": outcome["train_rewards"], "curve_steps": outcome["curve_steps"],
            "seconds": outcome["train_seconds"]}


def report(key, run):
    print(f"{key.replace('|', ', '):45s}: test {np.mean(run['test']):7.1f}, trained {run['seconds']:.0f} s", flush=True)


runs = load_or_run(run_dir() / "exploration.json", SETTINGS, KEYS, run_one, report)

# %% [markdown]
# ## 4. Learning curves
#
# Noise-free evaluation returns during training, mean over the seeds (line) and their
# range (shaded), interpolated onto a common step grid (episodes on the mountain car end
# early once the car reaches the flag).

# %%
def curves(task, noise, warmup):
    grid = np.linspace(0, TASKS[task]["steps"], 41)
    values = np.array([on_step_grid(runs[f"{task}|{noise}|{warmup}|{seed}"]["evaluations"], "mean", grid)
                       for seed in SEEDS])
    covered = ~np.isnan(values).any(axis=0)
    return grid[covered] / 1000, values[:, covered]


for task in TASKS:
    figure, axes = plt.subplots(1, len(WARMUPS), figsize=(6 * len(WARMUPS), 3.8), sharey=True, squeeze=False)
    axes = axes[0]
    for ax, warmup in zip(axes, WARMUPS):
        for noise in NOISES:
            steps, values = curves(task, noise, warmup)
            ax.plot(steps, values.mean(axis=0), label=f"noise: {noise}")
            ax.fill_between(steps, values.min(axis=0), values.max(axis=0), alpha=0.15)
        if warmup == "warm-up":
            ax.axvline(TASKS[task]["warmup_steps"] / 1000, color="grey", linestyle=":", label="end of warm-up")
        ax.set_title(f"{warmup}", fontsize=10)
        ax.set_xlabel("environment steps (thousands)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("noise-free evaluation return")
    axes[0].legend(fontsize=8)
    figure.suptitle(f"{task}: exploration compared ({len(SEEDS)} seeds, mean and range)", fontsize=11)
    figure.tight_layout()
    plt.show()

# %% [markdown]
# On the mountain car with warm-up, the "none" and "Gaussian" lines lie on top of each other
# at 0 (the orange hides the blue): every one of those six runs ends standing still.

# %% [markdown]
# ## 5. Final test returns
#
# 10 noise-free episodes per seed after training, from start states no run trained on;
# the seeds' mean ± the population standard deviation of their means (± below means the
# same), each seed's mean, and the training time per run.

# %%
for task in TASKS:
    print(f"{task} ({TASKS[task]['steps']:,} steps per run)")
    print(f"  {'noise':8s} | {'warm-up':10s} | test return, mean ± std | per seed {'':13s} | training s/run")
    for noise in NOISES:
        for warmup in WARMUPS:
            chosen = [runs[f"{task}|{noise}|{warmup}|{seed}"] for seed in SEEDS]
            means = np.array([np.mean(r["test"]) for r in chosen])
            per_seed = ", ".join(f"{m:.1f}" for m in means)
            print(f"  {noise:8s} | {warmup:10s} | {means.mean():8.1f} ± {means.std():5.1f}{'':8s} | "
                  f"{per_seed:21s} | {np.mean([r['seconds'] for r in chosen]):.0f}")

# %% [markdown]
# ## 6. What the runs show
#
# From the 36 runs above (3 seeds each; 20 000 steps per run on Pendulum, 39 to 56 s each,
# and 50 000 on the mountain car, 98 to 132 s each; 3138 s in all, one run at a time on the
# 2-core CPU machine):
#
# - **On the mountain car, the kind of noise decides everything.** Only Ornstein-Uhlenbeck
#   noise learned reliably: with warm-up it reached the flag on every seed (test 91.2 ±
#   1.5; per seed 92.9, 91.6, 89.2), its mean evaluation climbing from
#   about 14 000 steps on. Gaussian noise of the same scale never did, on any seed, with or
#   without warm-up: all six runs test at 0.0 to -0.1, a car that has learned to stand
#   still, since every push $a$ costs $0.1\,a^2$ and it never saw the +100. Section 1
#   shows why: a push held for hundreds of steps rocks the car up the slopes, pushes that
#   change direction every step cancel out.
# - **OU without warm-up was unstable.** It reached the flag on two seeds (92.0, 63.4) while
#   the third ended at -99.9, the cost of pushing at full force for all 999 steps without
#   arriving; its evaluation curve rises and falls more than once. These are the same
#   three runs as the README's MountainCar benchmark (same settings and seeds), and they
#   test the same to the digit. With 10 000 steps of random warm-up first, all three seeds
#   held on to the flag. Why the warm-up steadies it is not measured here; a plausible
#   account is that 10 episodes of varied actions teach the critic the cost of pushing and
#   the shape of the valley before the actor starts to follow it.
# - **No noise at all got lucky once.** Without noise and without warm-up, seed 0 reached
#   the flag (93.6): its untrained actor's own drifting actions happened to carry the car far
#   enough. Seeds 1 and 2, and all three with warm-up, stand still. One seed of six is luck,
#   not a method.
# - **On Pendulum, exploration barely matters.** All six settings end within the seed
#   spread: from -143.2 ± 11.7 (no noise) to -122.9 ± 9.2 (no noise, with warm-up). OU noise
#   cost nothing measurable here (-134.1 ± 10.4 against Gaussian's -139.7 ± 10.6), nor did
#   it help: Pendulum's reward is dense, every state says how far from upright the pendulum
#   is, and even the actor's own changing actions explore enough (notebook 07 found the same
#   without noise). The one consistent effect is the warm-up: it raised the test return on
#   each of the 9 (noise, seed) pairs, by 2 to 40, and the agents evaluated after the
#   2 000 warm-up steps already scored about -400, where those without had about -900 to
#   -1200 at the same point. Three seeds per setting are too few to call 2 to 40 points more
#   than a tendency.
#
# The lesson carries over: exploration noise is a model of how an action should be held.
# Where a reward is far away and must be reached by a sustained push, temporally correlated
# noise (OU) is what finds it; where every step's reward points the way, the kind of noise
# hardly matters.
