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
import json
from pathlib import Path

import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np

from ddpg_tf import DDPGAgent
from ddpg_tf.course import budget, is_quick, load_or_run, on_step_grid, run_dir
from ddpg_tf.fast import policy_snapshot
from ddpg_tf.analysis.evaluation import train_and_test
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
    right.plot(np.arange(49, len(path)), np.convolve(path, np.ones(50) / 50, mode="valid"), label=name)
left.set_title("the noise at each step (sigma = 0.5)", fontsize=10)
right.set_title("mean of the last 50 steps' noise (from step 49 on)", fontsize=10)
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
# a stretch of steps it nearly cancels. The OU process carries each value into the next (correlation
# 0.99): here it stayed on one side of zero for 340 steps in a row, and its strongest mean
# push over a stretch was five times the Gaussian's (the lines above).
#
# Its std of 0.37 is this one path's spread about its own mean, and says little about the
# size of the process. The OU value remembers its past for about $1/(\theta\,\Delta t) = 667$
# steps (with the package's $\theta = 0.15$ and $\Delta t = 0.01$), longer than these paths,
# so one path drifts through only a part of the range the process covers over many
# paths. The size that matters for exploration is the noise's root mean square about zero,
# averaged over paths; the recursion below gives it: 0.669 over the same steps after a
# reset, well above this path's std, and more over a whole MountainCar episode.
#
# At the same $\sigma$ the two kinds of noise are therefore not the same size, which
# matters for any comparison of the two. After a reset the OU value's variance grows from
# $v_0 = 0$ by $v_{t+1} = (1 - \theta \Delta t)^2 v_t + \sigma^2 \Delta t$; its root mean square
# averaged over a whole MountainCar episode, and checked against the package's
# own process on sampled episodes:

# %%
# NBVAL_CHECK_OUTPUT
def ou_rms(stddev, steps, theta=0.15, dt=1e-2):
    """Root mean square of the OU value over ``steps`` steps after a reset, from its variance recursion."""
    variance, total = 0.0, 0.0
    for _ in range(steps):
        variance = (1 - theta * dt) ** 2 * variance + stddev**2 * dt
        total += variance
    return float(np.sqrt(total / steps))


OU_RMS = round(ou_rms(0.5, 999), 2)
process = OrnsteinUhlenbeckNoise(1, stddev=0.5, seed=1)
squares = []
for _ in range(200):
    process.reset()
    squares.append(np.mean([process.sample()[0] ** 2 for _ in range(999)]))
print(f"OU noise, sigma 0.5, over a 999-step episode: RMS {ou_rms(0.5, 999):.3f} from the recursion, "
      f"{np.sqrt(np.mean(squares)):.2f} over 200 sampled episodes")
print(f"OU noise, sigma 0.5, over the 600 steps of the paths above: RMS {ou_rms(0.5, 600):.3f} from the recursion")
print(f"Gaussian noise, sigma 0.5: RMS 0.5 at every step; the control in section 3 uses sigma {OU_RMS}")

# %% [markdown]
# ## 2. How far the car gets while it explores
#
# Before any learning the actor's own action is close to 0, so what the car does is
# almost all noise. For each kind of exploration: 3 untrained agents, 3
# episodes each (999 steps unless the car reaches the flag at position [0.45](https://gymnasium.farama.org/environments/classic_control/mountain_car_continuous/)): the
# highest position reached on the right, the span of positions visited (the valley's bottom
# is near [-0.52](https://gymnasium.farama.org/environments/classic_control/mountain_car_continuous/)), and how many episodes
# reached the flag.
# "uniform random" is what the warm-up steps do.

# %%
def explore_mountain_car(kind, seeds=budget((0, 1, 2), (0,)), episodes=budget(3, 1)):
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
# Gaussian noise rocks it a little; OU noise and uniformly random actions take it
# furthest, about halfway from the bottom to the flag (the table above). None of the
# untrained episodes reached the flag: exploration alone does not solve the task, it only
# decides whether the replay buffer ever holds a transition near the flag for the critic
# to learn from.

# %% [markdown]
# ## 3. The learning runs
#
# Every combination of exploration noise (none, Gaussian, OU) and warm-up (none, or 10
# episodes' worth of uniform random actions) on both tasks, 3 seeds each. The
# noise scale is each task's usual one: the tutorial's 0.2 on Pendulum (torque range
# $[-2, 2]$), 0.5 on the mountain car (the setting `benchmarks/environments.py` uses; action
# range $[-1, 1]$). Everything else is the tutorial's default. Each run trains with 50
# gradient steps every 50 environment steps (as many updates as one per step), runs
# noise-free evaluation episodes during training, and ends with 10 noise-free test
# episodes from start states it never saw (`ddpg_tf.analysis.evaluation.train_and_test`).
#
# On the mountain car a control joins them: Gaussian noise as large as OU's over an
# episode (`sigma` = `OU_RMS`, above), with and without warm-up, on the same seeds. If OU
# wins there only because it is larger, this Gaussian should do as well; if it wins
# because its pushes last, it should not.

# %%
TASKS = {
    "Pendulum-v1": {"noise_stddev": 0.2, "steps": budget(20_000, 400), "warmup_steps": budget(2_000, 200),
                    "eval_every": budget(10, 1), "eval_episodes": budget(5, 1)},
    "MountainCarContinuous-v0": {"noise_stddev": 0.5, "steps": budget(50_000, 999), "warmup_steps": budget(10_000, 500),
                                 "eval_every": budget(5, 1), "eval_episodes": budget(3, 1)},
}
NOISES = {"none": {"noise_stddev": 0.0}, "Gaussian": {"noise_type": "gaussian"}, "OU": {"noise_type": "ou"}}
NOISES = budget(NOISES, {"OU": NOISES["OU"]})  # quick mode (tests): one run per task, the same code
CONTROL = "Gaussian, OU's RMS"  # the mountain car only: Gaussian noise as large as OU's over an episode
if not is_quick():
    NOISES[CONTROL] = {"noise_type": "gaussian", "noise_stddev": OU_RMS}
WARMUPS = budget(["no warm-up", "warm-up"], ["warm-up"])
SEEDS = budget([0, 1, 2], [0])
TEST_EPISODES = budget(10, 1)
SETTINGS = {"tasks": TASKS, "noises": NOISES, "seeds": SEEDS, "test_episodes": TEST_EPISODES}


def noises_for(task):
    """The noises a task is run with: the control on the mountain car only."""
    return [noise for noise in NOISES if noise != CONTROL or task == "MountainCarContinuous-v0"]


KEYS = [f"{task}|{noise}|{warmup}|{seed}" for task in TASKS for noise in noises_for(task) for warmup in WARMUPS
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


NOISE_STYLES = {"none": ("C0", "-"), "Gaussian": ("C1", "-"), "OU": ("C2", "-"), CONTROL: ("C3", "--")}
ZOOM = {"Pendulum-v1": (0.5, 60)}  # a second row: from half-way through, the y range the curves span there


def draw(ax, task, warmup, start=0.0):
    lows, highs = [], []
    for noise in noises_for(task):
        steps, values = curves(task, noise, warmup)
        late = steps >= start * TASKS[task]["steps"] / 1000
        colour, style = NOISE_STYLES[noise]
        ax.plot(steps[late], values.mean(axis=0)[late], style, color=colour, label=f"noise: {noise}")
        ax.fill_between(steps[late], values.min(axis=0)[late], values.max(axis=0)[late], color=colour, alpha=0.15)
        lows.append(values.min(axis=0)[late].min())
        highs.append(values.max(axis=0)[late].max())
    if warmup == "warm-up" and start == 0.0:
        ax.axvline(TASKS[task]["warmup_steps"] / 1000, color="grey", linestyle=":", label="end of warm-up")
    ax.set_xlabel("environment steps (thousands)")
    ax.grid(alpha=0.3)
    return min(lows), max(highs)


for task in TASKS:
    rows = 2 if task in ZOOM else 1
    figure, axes = plt.subplots(rows, len(WARMUPS), figsize=(6 * len(WARMUPS), 3.8 * rows), squeeze=False)
    for column, warmup in enumerate(WARMUPS):
        draw(axes[0][column], task, warmup)
        axes[0][column].set_title(warmup, fontsize=10)
        axes[0][column].legend(fontsize=8)
    if task in ZOOM:
        start, margin = ZOOM[task]
        spans = [draw(axes[1][column], task, warmup, start) for column, warmup in enumerate(WARMUPS)]
        for column, warmup in enumerate(WARMUPS):
            axes[1][column].set_ylim(min(s[0] for s in spans) - margin, max(s[1] for s in spans) + margin)
            axes[1][column].set_title(f"{warmup}: the second half, zoomed", fontsize=10)
    for row in axes:
        row[0].set_ylabel("noise-free evaluation return")
        for ax in row[1:]:
            ax.sharey(row[0])
    figure.suptitle(f"{task}: exploration compared ({len(SEEDS)} seeds, mean and range)", fontsize=11)
    figure.tight_layout()
    plt.show()

# %% [markdown]
# On Pendulum the three kinds of noise end inside one another's seed ranges, with or without
# warm-up (the zoomed second halves). With warm-up the three lines start from one point:
# during the 2 000 warm-up steps the actions are uniform random whatever the noise, so the
# three runs of a seed fill the same replay buffer and make the same updates until the
# warm-up ends. On the mountain car the flat line at 0 is Gaussian noise, with warm-up
# also no noise and the control (red, dashed), all on top of one another; without warm-up
# no noise and the control share the lower flat line at -33.3, each the mean of one seed at
# -99.9 and two standing still. Only OU's band ever rises above 0, and its mean climbs in
# steps because its seeds reach the flag at different times.

# %% [markdown]
# ## 5. Final test returns
#
# The noise-free test episodes of each seed after training, from start states no run
# trained on; the seeds' mean ± the sample standard deviation of their means (± below
# means the same), each seed's mean, and the training time per run.

# %%
for task in TASKS:
    print(f"{task} ({TASKS[task]['steps']:,} steps per run)")
    print(f"  {'noise':18s} | {'warm-up':10s} | test return, mean ± sample std | per seed {'':13s} | training s/run")
    for noise in noises_for(task):
        for warmup in WARMUPS:
            chosen = [runs[f"{task}|{noise}|{warmup}|{seed}"] for seed in SEEDS]
            means = np.array([np.mean(r["test"]) for r in chosen])
            per_seed = ", ".join(f"{m:.1f}" for m in means)
            print(f"  {noise:18s} | {warmup:10s} | {means.mean():8.1f} ± {means.std(ddof=1):5.1f}{'':14s} | "
                  f"{per_seed:21s} | {np.mean([r['seconds'] for r in chosen]):.0f}")

# %% [markdown]
# The comparisons drawn below, computed from the same runs: what the warm-up changed for
# each (noise, seed) pair; where each run's evaluations stood just after the warm-up; on the
# mountain car, when each run first evaluated at the flag and how often it fell back; and
# the three OU runs without warm-up beside the README's MountainCar benchmark
# (`benchmarks/results/environments.json`, the same settings and seeds).

# %%
def test_mean(task, noise, warmup, seed):
    return float(np.mean(runs[f"{task}|{noise}|{warmup}|{seed}"]["test"]))


if len(WARMUPS) == 2:
    for task in TASKS:
        gains = [test_mean(task, noise, "warm-up", seed) - test_mean(task, noise, "no warm-up", seed)
                 for noise in noises_for(task) for seed in SEEDS]
        print(f"{task}: the warm-up changed the test return of the {len(gains)} (noise, seed) pairs by "
              f"{min(gains):+.1f} to {max(gains):+.1f}; higher on {sum(g > 0 for g in gains)}")

for task in TASKS:
    end = TASKS[task]["warmup_steps"]
    print(f"\n{task}: each seed's first evaluation from step {end:,} on (the end of the warm-up)")
    for noise in noises_for(task):
        for warmup in WARMUPS:
            firsts = [next((e for e in runs[f"{task}|{noise}|{warmup}|{seed}"]["evaluations"] if e["steps"] >= end),
                           None) for seed in SEEDS]
            print(f"  {noise:18s} | {warmup:10s} | "
                  + ", ".join(f"{e['mean']:.1f} at {e['steps']:,}" for e in firsts if e is not None))

FLAG = 50  # above 50 the car reached the flag (+100, less what the pushes cost)
task = "MountainCarContinuous-v0"
print(f"\n{task}: each seed's first evaluation above {FLAG} (at the flag), and how many after it fell below")
for noise in noises_for(task):
    for warmup in WARMUPS:
        cells = []
        for seed in SEEDS:
            means = [(e["steps"], e["mean"]) for e in runs[f"{task}|{noise}|{warmup}|{seed}"]["evaluations"]]
            first = next((i for i, (_, mean) in enumerate(means) if mean > FLAG), None)
            if first is None:
                cells.append(f"seed {seed}: never")
            else:
                later = [mean for _, mean in means[first:]]
                cells.append(f"seed {seed}: at {means[first][0]:,}, {sum(m <= FLAG for m in later)} of {len(later)} below")
        print(f"  {noise:18s} | {warmup:10s} | " + "; ".join(cells))

benchmark = json.loads(Path("../benchmarks/results/environments.json").read_text())
stored = {run["seed"]: run["test_mean"] for run in benchmark["runs"]
          if run["env"] == task and run["algorithm"] == "DDPG"}
if "no warm-up" in WARMUPS:
    print(f"\nOU without warm-up, test per seed: here "
          + ", ".join(f"{test_mean(task, 'OU', 'no warm-up', seed):.2f}" for seed in SEEDS)
          + f"; the README's benchmark ({benchmark['machine']}): " + ", ".join(f"{stored[seed]:.2f}" for seed in SEEDS))

# %% [markdown]
# ## 6. What the runs show
#
# From the runs above (each on one TensorFlow thread on one core of a 2-core AMD EPYC: the
# first 25 one at a time beside another notebook's training, the last 17 two at a time, one
# per core; the tables give each run's training time, measured so), the two tasks give
# opposite answers.

# %% [markdown]
# ### On the mountain car, only OU noise ever reached the flag
#
# In its evaluations it got there on five of its six runs, and its test episodes end at
# the flag on four: all three seeds without warm-up, one of three with (the table above).
# Gaussian noise never did, on any seed, with or without warm-up: all six runs test at about
# 0, a car that has learned to stand still, since every push $a$ costs $0.1\,a^2$ and it
# never saw the +100.
#
# **Not because OU's noise is larger.** Over an episode OU at $\sigma = 0.5$ has an RMS of
# 0.755 (section 1), half as large again as the Gaussian's 0.5. The control, Gaussian noise
# with $\sigma = 0.76$, is as large as OU, and none of its six runs reached the flag
# either (five stand still, one pushes at full force).
# What OU has and the Gaussian lacks is persistence: hundreds of steps on one side of
# zero, a push held long enough to rock the car up the slopes, where pushes that change
# direction every step cancel out.
#
# **Without noise the car never reached the flag** either. Without warm-up one seed pushes
# at full force all episode; the other five runs stand still.

# %% [markdown]
# ### OU got there on every seed without warm-up, on one with it
#
# Without warm-up seed 2 reached the flag at 15 412 steps and never fell back; seeds 1
# and 0 got there only late, after 40 000 steps; all three test at about 93. With the
# random warm-up seed 0 never got there, seed 1 did and stayed, and seed 2 got there, fell
# back twice, and tests at -99.9, the cost of pushing at full force for a whole episode
# without arriving (the lines printed above give each seed's first arrival and how often it
# fell back). Three of three against one of three is what three seeds cannot tell from
# chance: these runs suggest that the random warm-up does not help OU here, and cannot
# settle it.
#
# **The same seeds on another CPU.** OU without warm-up is the README's MountainCar
# benchmark, same settings and seeds, which was run on an Intel machine: there seed 2 fails,
# where here it was the first to arrive, and the other two reach the flag with other
# returns (the last line printed above). A seed takes another path on another CPU or thread
# count (the README's "Which digits you will see"); which seeds reach the flag, and when,
# is as much a matter of that path as of the settings.

# %% [markdown]
# ### On Pendulum, exploration barely matters
#
# All six settings end within the seeds' spread (the table above; ± is the sample
# standard deviation of the seeds' means). OU noise cost nothing measurable here (with
# warm-up -123.2 against Gaussian's -123.4; without, -134.1 against -124.7, inside the
# seeds' spread), nor did it help: Pendulum's reward is dense, every
# state says how far from upright the pendulum is, and even the actor's own changing
# actions explore enough (notebook 07 found the same without noise). The warm-up's effect
# is the most consistent one: it raised the test return on 7 of the 9 (noise, seed) pairs,
# and at its end the agents already evaluated far above eight of the nine runs without
# it (the lines printed above). With three
# seeds per setting, and spreads as large as the differences, that is a tendency, not a
# finding.

# %% [markdown]
# The lesson carries over: exploration noise is a model of how an action should be held.
# Where a reward is far away and must be reached by a sustained push, temporally correlated
# noise (OU) is what finds it, and even then not on every seed at this budget; where every
# step's reward points the way, the kind of noise hardly matters.
