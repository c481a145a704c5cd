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
# # 7. The key components, one at a time
#
# DDPG is four ideas stacked together: an actor and a critic, target networks that
# follow the online networks slowly, a replay buffer, and noise added to a
# deterministic action. Each one is usually justified with a sentence ("target
# networks stop the target from moving", "replay breaks correlation"). This notebook
# first looks at what each piece does, with small direct checks, and then **removes
# them one by one** and trains on Pendulum-v1 with several seeds, so that every
# claim is weighed against learning curves rather than taken on trust.
#
# The ablations (what is changed, everything else is the tutorial's default):
#
# | variant | change | what it removes |
# |---|---|---|
# | baseline | none (`tau=0.005`, buffer 100 000, noise 0.2) | nothing |
# | tau=1 | `tau=1.0` | target networks: the targets equal the online nets after every step |
# | buffer=64 | `buffer_capacity=64` | replay: batches come from the 64 most recent transitions only |
# | noise=0 | `noise_stddev=0.0` | exploration noise: the agent always takes the actor's action |
# | noise decay | `noise_stddev=0.5, noise_decay=0.97, min_noise_stddev=0.05` | constant noise: large at first, shrinking every episode |

# %%
import ddpg_tf  # first: importing it hides TensorFlow's start-up log lines
import json
import time

import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np
import tensorflow as tf

from ddpg_tf import DDPGAgent, GaussianNoise, ReplayBuffer, moving_average, soft_update, test_agent, train
from ddpg_tf.course import budget, is_quick, run_dir

env = gym.make("Pendulum-v1")
print("quick mode" if is_quick() else "full mode", "- artifacts in", run_dir())

# %% [markdown]
# ## 1. Actor and critic: who does what
#
# The **actor** is the policy: a network from a state to one action, with no
# randomness in it. The **critic** scores a (state, action) pair with an estimate of
# the discounted return, $Q(s, a)$. The critic learns from rewards (a regression on
# Bellman targets); the actor never sees a reward at all: it only learns to output
# actions the critic scores higher, by following the gradient $\partial Q / \partial a$ through its own
# weights. A fresh, untrained agent shows the mechanics:

# %%
# NBVAL_CHECK_OUTPUT
agent = DDPGAgent.from_env(env, seed=0)
state, _ = env.reset(seed=0)
a1 = agent.get_action(state, add_noise=False)
a2 = agent.get_action(state, add_noise=False)
noisy = agent.get_action(state, add_noise=True)
q = agent.critic(state[None].astype(np.float32), a1[None])
print("state shape", state.shape, "-> actor action shape", a1.shape, "-> critic Q shape", tuple(q.shape))
print("actor is deterministic (same state, same action):", bool(np.array_equal(a1, a2)))
print("with exploration noise the action differs:", not np.array_equal(a1, noisy))
print("actions stay inside", [float(agent.action_low[0]), float(agent.action_high[0])])

# %% [markdown]
# The actor's learning signal is the critic's slope with respect to the action at
# the actor's own choice. Below, the untrained critic's $Q$ over all actions for this
# one state, and the direction an actor step would push the action (the sign of
# $\partial Q / \partial a$). Before training these numbers mean nothing about the pendulum; the point
# is only the wiring: the critic proposes a direction, the actor follows it.

# %%
actions = np.linspace(-2, 2, 81, dtype=np.float32)[:, None]
states = np.repeat(state[None].astype(np.float32), len(actions), axis=0)
q_curve = agent.critic(states, actions).numpy().ravel()
with tf.GradientTape() as tape:
    a = tf.constant(a1[None])
    tape.watch(a)
    q_at_a = agent.critic(state[None].astype(np.float32), a)
slope = float(tape.gradient(q_at_a, a)[0, 0])

fig, ax = plt.subplots(figsize=(6, 3.5), dpi=90)
ax.plot(actions[:, 0], q_curve, label="critic Q(s, a), untrained")
ax.axvline(float(a1[0]), color="C1", linestyle="--", label=f"actor's action {a1[0]:.3f}")
ax.set_title("One state: the critic scores every action, the actor picks one")
ax.set_xlabel("Action (torque)")
ax.set_ylabel("Q-value")
ax.legend()
plt.tight_layout()
plt.show()
print(f"dQ/da at the actor's action: {slope:+.4f} -> an actor step moves the action {'up' if slope > 0 else 'down'}")

# %% [markdown]
# ## 2. Target networks and the moving target
#
# The critic is trained towards $r + \gamma\,Q'(s', \mu'(s'))$. If $Q'$ and $\mu'$ were
# the very networks being trained, every gradient step would also move the target
# it is chasing: a regression whose labels change with each fit, which can feed on
# its own errors. DDPG instead keeps *target* copies that trail the online networks:
# after each step
#
# $$\theta' \leftarrow \tau\,\theta + (1 - \tau)\,\theta', \qquad \phi' \leftarrow \tau\,\phi + (1 - \tau)\,\phi'$$
#
# (online weights $\theta$, $\phi$; target weights $\theta'$, $\phi'$). With the tutorial's
# $\tau = 0.005$, the gap between a target and a fixed online network shrinks by a
# factor $(1 - \tau)$ per step, so it halves in about 138 steps. $\tau = 1$ copies the
# online weights every step: no target network at all. Checked on real networks:

# %%
# NBVAL_CHECK_OUTPUT
def weight_gap(a, b):
    return float(np.sqrt(sum(np.sum((x - y) ** 2) for x, y in zip(a.get_weights(), b.get_weights()))))


online = DDPGAgent.from_env(env, seed=1).actor  # stands in for an online actor that has moved away
for tau, steps in [(0.005, 100), (1.0, 1)]:
    target = DDPGAgent.from_env(env, seed=0).target_actor
    gap_before = weight_gap(target, online)
    for _ in range(steps):
        soft_update(target, online, tau)
    ratio = weight_gap(target, online) / gap_before
    assert abs(ratio - (1 - tau) ** steps) < 1e-3
    print(f"tau={tau}: after {steps} update(s) the gap is {ratio:.3f} of what it was (expected {(1 - tau) ** steps:.3f})")
print(f"half-life of the gap with tau=0.005: {np.log(0.5) / np.log(1 - 0.005):.1f} steps")

# %% [markdown]
# ## 3. Replay: decorrelated batches, and reuse
#
# Consecutive transitions of one episode are nearly the same state: the pendulum
# moves a little each step. A batch of the most recent transitions therefore covers
# a thin slice of the state space, and successive batches overlap heavily; a batch
# drawn uniformly from a large buffer mixes many episodes. Below, 10 episodes of
# random actions, then a batch of 64 from each kind of buffer.

# %%
rng_env = gym.make("Pendulum-v1")
big = ReplayBuffer(100_000, 3, 1, seed=0)
small = ReplayBuffer(64, 3, 1, seed=0)
rng_env.action_space.seed(0)
trajectory = []
for episode in range(10):
    s, _ = rng_env.reset(seed=episode)
    for _ in range(200):
        a = rng_env.action_space.sample()
        s2, r, term, trunc, _ = rng_env.step(a)
        for buf in (big, small):
            buf.add(s, a, r, s2, term)
        trajectory.append(s)
        s = s2
trajectory = np.array(trajectory)
# angle measured from hanging down (Pendulum's θ = 0 is upright): random torques keep the pendulum low, and
# measured from upright one stretch of swinging through the bottom would be split between +π and -π
angle = lambda x: np.arctan2(-x[:, 1], -x[:, 0])  # noqa: E731
lag1 = np.corrcoef(trajectory[:-1, 2], trajectory[1:, 2])[0, 1]
batch_big = big.sample(64)[0]
batch_small = small.sample(64)[0]

fig, ax = plt.subplots(figsize=(6, 4), dpi=90)
ax.scatter(angle(trajectory), trajectory[:, 2], s=3, color="0.8", label="all 2000 transitions")
ax.scatter(angle(batch_big), batch_big[:, 2], s=14, color="C0", label="batch from buffer of 100 000")
ax.scatter(angle(batch_small), batch_small[:, 2], s=14, color="C3", marker="x", label="batch from buffer of 64")
ax.set_title("What one batch of 64 states covers (random actions)")
ax.set_xlabel("Angle from hanging down (rad)")
ax.set_ylabel("Angular velocity (rad/s)")
ax.legend(fontsize=8)
plt.tight_layout()
plt.show()

# %%
# NBVAL_CHECK_OUTPUT
print(f"correlation of angular velocity between consecutive steps: {lag1:.3f}")
print(f"spread (std) of angular velocity in a batch: large buffer {batch_big[:, 2].std():.2f}, "
      f"64-transition buffer {batch_small[:, 2].std():.2f}, all data {trajectory[:, 2].std():.2f}")
print(f"distinct transitions in the batch: large buffer {len(np.unique(batch_big, axis=0))}, "
      f"64-transition buffer {len(np.unique(batch_small, axis=0))}")

# %% [markdown]
# Consecutive states are almost the same (correlation 0.989 between one step's
# angular velocity and the next). The batch from the small buffer holds
# only 39 distinct transitions (sampling is with replacement), all from one stretch of one
# episode, and its velocities spread less than the data as a whole; the batch from the
# large buffer has 63 distinct transitions scattered over all episodes, and spreads at
# least as widely as the data (the lines above give each spread).
#
# Reuse is the second effect, and a count shows something easy to miss. With one
# update of 64 samples per environment step, a transition is sampled as many times as a
# batch holds on average, whatever the buffer size (one batch drawn per new transition).
# What the buffer size changes is **when**: in a buffer no larger than the batch each
# transition gets all those uses in the few steps before it is pushed out, and is then forgotten;
# with a large buffer those uses are spread over the rest of training (a
# transition added at step $t$ is drawn about $64 \ln(T / t)$ times by step $T$), so
# early experience keeps informing the critic while the policy changes.

# %% [markdown]
# ## 4. Exploration noise on a deterministic action
#
# A deterministic actor always takes the same action in the same state, so
# without noise the only new experience comes from the actor's own changes and the
# environment's random start states (Pendulum starts at a random angle and
# velocity). The tutorial adds Gaussian noise of standard deviation 0.2 to the
# torque, whose range is [-2, 2]. Its text says that noise is usually reduced as
# training goes on, but its code keeps it constant; the package's `noise_decay`
# multiplies the scale after every episode, down to `min_noise_stddev`. The schedule
# tested below starts at 0.5 and decays by 0.97 per episode:

# %%
# NBVAL_CHECK_OUTPUT
decaying = GaussianNoise(1, stddev=0.5, decay=0.97, min_stddev=0.05, seed=0)
schedule = []
for _ in range(60):
    schedule.append(decaying.stddev)
    decaying.end_episode()
print("noise stddev at episodes 0, 10, 20, 30, 40, 50, 59:", [round(schedule[i], 3) for i in (0, 10, 20, 30, 40, 50, 59)])
print("first episode below the tutorial's 0.2:", next(i for i, s in enumerate(schedule) if s < 0.2))

# %% [markdown]
# Within 60 episodes this schedule never reaches its floor; it explores more than
# the baseline for about the first half of training (until the episode printed
# above) and less afterwards.

# %% [markdown]
# ## 5. The ablation runs
#
# Each variant is trained with three seeds (the seed sets the networks'
# initial weights, the noise, the replay sampling and the environment's first
# reset), for 60 episodes of 200 steps, one gradient step per environment step
# (`update_every=1`, the tutorial's rhythm), batch 64. That is enough for
# the baseline to learn (below), so the runs show whether and when each variant
# learns, not how good it gets in the end.

# %% [markdown]
# ### What each run records
#
# After training, each agent plays
# 5 noise-free test episodes, every agent from the same start states (a fixed test seed).
# Every episode also records the critic's mean estimate $Q(s, \mu(s))$ on 100
# fixed probe states: Pendulum's reward per step lies between [-16.3](https://gymnasium.farama.org/environments/classic_control/pendulum/) and 0, so any true
# discounted value lies in [-1630, 0], and an estimate outside that range is an
# error the critic has made.

# %% [markdown]
# ### Where the results are kept, and how long they took
#
# The raw results go to `runs/full/07_ablations.json`; the training cell reuses that
# file if it holds the same settings (set `FORCE_RETRAIN = True` to train again).
# Quick mode (used by the tests) trains far shorter runs (the `budget` calls below) and
# never reuses.
#
# In the full run shown here the runs took 887 s in all (each one's time is printed
# below) on a 2-core CPU machine that other jobs (another session's test suite and
# notebook runs) were using at the same time, so read the times as upper bounds.

# %%
SEEDS = budget([0, 1, 2], [0])
EPISODES = budget(60, 2)
MAX_STEPS = budget(200, 50)
TEST_EPISODES = budget(5, 1)
TEST_SEED = 10_000
BATCH_SIZE = 64
UPDATE_EVERY = 1
VARIANTS = {
    "baseline": {},
    "tau=1": {"tau": 1.0},
    "buffer=64": {"buffer_capacity": 64},
    "noise=0": {"noise_stddev": 0.0},
    "noise decay": {"noise_stddev": 0.5, "noise_decay": 0.97, "min_noise_stddev": 0.05},
}
LABELS = {
    "baseline": "baseline (tutorial defaults)",
    "tau=1": "no target nets (tau=1)",
    "buffer=64": "tiny buffer (64)",
    "noise=0": "no noise (stddev 0)",
    "noise decay": "noise 0.5 x 0.97/episode, floor 0.05",
}
COLORS = dict(zip(VARIANTS, ["0.3", "C3", "C1", "C2", "C0"]))
SETTINGS = dict(seeds=SEEDS, episodes=EPISODES, max_steps=MAX_STEPS, test_episodes=TEST_EPISODES,
                test_seed=TEST_SEED, batch_size=BATCH_SIZE, update_every=UPDATE_EVERY, variants=VARIANTS)
FORCE_RETRAIN = False
RESULTS_PATH = run_dir() / "07_ablations.json"

probe_rng = np.random.default_rng(123)
probe_angles = probe_rng.uniform(-np.pi, np.pi, 100)
PROBE_STATES = np.stack([np.cos(probe_angles), np.sin(probe_angles), probe_rng.uniform(-1, 1, 100)], 1).astype(np.float32)


def run_variant(name, seed):
    """Train one variant with one seed; return its curves and test returns."""
    run_env = gym.make("Pendulum-v1")
    agent = DDPGAgent.from_env(run_env, seed=seed, **VARIANTS[name])
    q_probe, critic_loss = [], []

    def record(episode, reward, info):
        q_probe.append(float(np.mean(agent.critic(PROBE_STATES, agent.actor(PROBE_STATES)))))
        critic_loss.append(info["critic_loss"])

    start = time.perf_counter()
    rewards = train(agent, run_env, num_episodes=EPISODES, max_steps=MAX_STEPS, batch_size=BATCH_SIZE, seed=seed,
                    update_every=UPDATE_EVERY, verbose=False, on_episode_end=record)
    seconds = time.perf_counter() - start
    tests = test_agent(agent, run_env, episodes=TEST_EPISODES, max_steps=MAX_STEPS, seed=TEST_SEED, verbose=False)
    return dict(rewards=rewards, q_probe=q_probe, critic_loss=critic_loss, test=tests, seconds=seconds,
                final_noise=agent.noise_stddev)


def report(name, seed, run):
    print(f"{name:12s} seed {seed}: last-10 avg {np.mean(run['rewards'][-10:]):8.1f}, "
          f"test mean {np.mean(run['test']):8.1f}, {run['seconds']:.0f} s", flush=True)


def load_or_train():
    if RESULTS_PATH.is_file() and not FORCE_RETRAIN and not is_quick():
        saved = json.loads(RESULTS_PATH.read_text())
        if saved["settings"] == json.loads(json.dumps(SETTINGS)):
            print(f"reusing {RESULTS_PATH}: same settings, trained in {saved['total_seconds']:.0f} s")
            for name in VARIANTS:
                for seed in SEEDS:
                    report(name, seed, saved["runs"][name][str(seed)])
            return saved
    results = dict(settings=SETTINGS, runs={name: {} for name in VARIANTS})
    start = time.perf_counter()
    for name in VARIANTS:
        for seed in SEEDS:
            run = run_variant(name, seed)
            results["runs"][name][str(seed)] = run
            report(name, seed, run)
    results["total_seconds"] = time.perf_counter() - start
    RESULTS_PATH.parent.mkdir(parents=True, exist_ok=True)
    RESULTS_PATH.write_text(json.dumps(results))
    print(f"all runs: {results['total_seconds']:.0f} s, saved to {RESULTS_PATH}")
    return results


results = load_or_train()
runs = results["runs"]

# %% [markdown]
# ### Learning curves
#
# Each panel puts one variant against the baseline. The line is the mean over the
# seeds of each seed's 5-episode moving average of the episode return; the band
# spans the lowest to the highest seed (min-max, not a confidence interval: with 3
# seeds it only shows how far apart the runs were).

# %%
def curves(name, key="rewards", window=5):
    rows = np.array([moving_average(runs[name][str(s)][key], window) for s in SEEDS])
    return rows.mean(0), rows.min(0), rows.max(0)


def draw(ax, name, key="rewards", window=5):
    mean, low, high = curves(name, key, window)
    x = np.arange(len(mean))
    ax.plot(x, mean, color=COLORS[name], label=LABELS[name])
    ax.fill_between(x, low, high, color=COLORS[name], alpha=0.2)


fig, axes = plt.subplots(2, 2, figsize=(11, 7), dpi=80, sharex=True, sharey=True)
for ax, name in zip(axes.flat, [n for n in VARIANTS if n != "baseline"]):
    draw(ax, "baseline")
    draw(ax, name)
    ax.set_title(f"{LABELS[name]} vs baseline")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
for ax in axes[1]:
    ax.set_xlabel("Episode")
for ax in axes[:, 0]:
    ax.set_ylabel("Return (5-episode moving avg)")
fig.suptitle(f"DDPG ablations on Pendulum-v1: mean and min-max over {len(SEEDS)} seed(s)")
plt.tight_layout()
plt.show()

# %% [markdown]
# ### Final test returns
#
# Noise-free test episodes after the last training episode: the mean of each seed's
# test returns, then the mean, lowest and highest over the seeds. The table also
# gives the last 10 training episodes (with noise) and the episode at which each
# seed's moving average first went above -400 (roughly: the pendulum is being
# swung up and held, instead of hanging or spinning).

# %%
def first_above(values, level=-400, window=5):
    hits = np.nonzero(moving_average(values, window) > level)[0]
    return int(hits[0]) if len(hits) else None


summary = {}
print(f"{'variant':12s} {'test mean':>9s} {'min seed':>9s} {'max seed':>9s} {'train last10':>12s} "
      f"{'Q probe end':>11s}  first ep > -400 per seed")
for name in VARIANTS:
    per_seed = [np.mean(runs[name][str(s)]["test"]) for s in SEEDS]
    last10 = np.mean([np.mean(runs[name][str(s)]["rewards"][-10:]) for s in SEEDS])
    q_end = np.mean([runs[name][str(s)]["q_probe"][-1] for s in SEEDS])
    firsts = [first_above(runs[name][str(s)]["rewards"]) for s in SEEDS]
    summary[name] = per_seed
    print(f"{name:12s} {np.mean(per_seed):9.1f} {np.min(per_seed):9.1f} {np.max(per_seed):9.1f} {last10:12.1f} "
          f"{q_end:11.1f}  {firsts}")

fig, ax = plt.subplots(figsize=(8, 3.8), dpi=90)
x = np.arange(len(VARIANTS))
means = [np.mean(summary[n]) for n in VARIANTS]
ax.bar(x, means, color=[COLORS[n] for n in VARIANTS], alpha=0.6, label="mean over seeds")
for i, name in enumerate(VARIANTS):
    ax.scatter([i] * len(SEEDS), summary[name], color="k", s=18, zorder=3, label="one seed (mean of its tests)" if i == 0 else None)
ax.set_xticks(x, [LABELS[n].replace(" (", "\n(").replace(", ", "\n") for n in VARIANTS], fontsize=8)
ax.set_ylabel("Test return (noise-free)")
ax.set_title(f"Final test return per variant ({TEST_EPISODES} test episodes per seed)")
ax.legend(fontsize=8)
ax.grid(axis="y", alpha=0.3)
plt.tight_layout()
plt.show()

# %% [markdown]
# ### What the critic believed
#
# The critic's mean estimate $Q(s, \mu(s))$ on the probe states at the end of every
# episode (mean and min-max over seeds, no smoothing). On the left all five variants,
# with the range a true discounted return can take, [-1630, 0], as a grey strip; on
# that scale the three variants that learned lie on top of each other, so the right
# panel shows them alone, on an axis fitted to their values.

# %%
LEARNING = ["baseline", "noise=0", "noise decay"]  # the variants that learned (table above)
fig, (ax_all, ax_zoom) = plt.subplots(1, 2, figsize=(12, 4.2), dpi=85)
ax_all.axhspan(-1630, 0, color="0.9", label="possible true values")
for name in VARIANTS:
    draw(ax_all, name, key="q_probe", window=1)
ax_all.set_title("All variants, on the range of possible values")
ax_all.legend(fontsize=8, loc="lower left")
for name in LEARNING:
    draw(ax_zoom, name, key="q_probe", window=1)
ax_zoom.axhline(0, color="k", lw=0.8)
ax_zoom.set_title("The three variants that learned (zoomed)")
ax_zoom.legend(fontsize=8, loc="lower left")
for ax in (ax_all, ax_zoom):
    ax.set_xlabel("Episode")
    ax.set_ylabel("Mean Q estimate")
    ax.grid(alpha=0.3)
fig.suptitle("Critic's estimate of Q(s, mu(s)) on 100 fixed probe states: mean and min-max over seeds")
plt.tight_layout()
plt.show()

# %% [markdown]
# ### Why several failed agents score exactly the same
#
# Some failed agents have identical test returns to the decimal, across seeds and
# across variants. A policy that always outputs the same torque would do that: from
# the same start states it produces the same trajectories whatever network
# computed it. The cell below plays the test episodes with a constant torque of
# -2 and of +2 (no network at all) and counts, for every agent, how many of its
# test returns match to within 0.5.

# %%
def constant_torque_returns(torque):
    const_env = gym.make("Pendulum-v1")
    totals = []
    for episode in range(TEST_EPISODES):
        const_env.reset(seed=TEST_SEED + episode)
        total = 0.0
        for _ in range(MAX_STEPS):
            _, reward, terminated, truncated, _ = const_env.step(np.array([torque], dtype=np.float32))
            total += float(reward)
            if terminated or truncated:
                break
        totals.append(total)
    return np.array(totals)


for torque in (-2.0, 2.0):
    reference = constant_torque_returns(torque)
    counts = {f"{name} seed {s}": int(np.sum(np.abs(np.array(runs[name][str(s)]["test"]) - reference) < 0.5))
              for name in VARIANTS for s in SEEDS}
    matches = [f"{agent_name} ({n}/{TEST_EPISODES})" for agent_name, n in counts.items() if n]
    print(f"constant torque {torque:+.0f}: test returns {np.round(reference, 1).tolist()}")
    print(f"   agents with matching test episodes: {matches or 'none'}")

# %% [markdown]
# Since the failed agents act like a constant torque, the true value of what they do
# can be measured without their networks: start the pendulum in each of the probe
# states, hold the torque at either bound, and add up the discounted rewards
# ($\gamma = 0.99$) over 400 steps ($0.99^{400} \approx 2\,\%$: the rest hardly counts). The
# critics' final probe estimates, seed by seed, go beside it.

# %%
def constant_torque_value(torque, gamma=0.99):
    """Mean discounted return of a constant torque from the probe states: the true Q(s, mu(s)) of such a policy."""
    horizon = budget(400, 20)
    value_env = gym.make("Pendulum-v1", max_episode_steps=horizon + 1)
    value_env.reset(seed=0)
    totals = []
    for probe in PROBE_STATES:
        value_env.unwrapped.state = np.array([np.arctan2(probe[1], probe[0]), probe[2]], dtype=np.float64)
        total = 0.0
        for k in range(horizon):
            _, reward, _, _, _ = value_env.step(np.array([torque], dtype=np.float32))
            total += gamma**k * float(reward)
        totals.append(total)
    return float(np.mean(totals))


true_value = {torque: constant_torque_value(torque) for torque in (-2.0, 2.0)}
print("true discounted value from the probe states: "
      + ", ".join(f"constant torque {t:+.0f}: {v:.1f}" for t, v in true_value.items()))  # fmt: skip
for name in ("tau=1", "buffer=64"):
    ends = [runs[name][str(s)]["q_probe"][-1] for s in SEEDS]
    print(f"{name:10s} critic's final probe estimate per seed: {np.round(ends, 1).tolist()}, mean {np.mean(ends):.1f}")

# %% [markdown]
# ## 6. What these runs show
#
# For one seed every variant starts from the same initial weights and meets the same
# sequence of start states (Pendulum's reset draws them from the environment's own
# generator, seeded once), so within a seed the variants differ only by the change made.
# That is also why the baseline, no-noise and noise-decay curves rise and dip at the
# same episodes: a hard start state costs every variant alike.

# %% [markdown]
# ### Target networks ($\tau = 1$)
#
# The largest effect, with the small buffer's. No seed learned, in training or in the test
# (the table above), and all three seeds test at exactly -1282.6. The constant-torque check
# explains the identical numbers: all three agents
# end up applying a torque of -2 from every test start, which swings the pendulum around
# without ever holding it up. The critic did not blow up: its probe estimate stayed inside
# the range of possible values (left panel), and the three critics' final estimates (printed
# above) are of the size of the true value of what these agents do, -709.0 for
# that torque. Compare the baseline (right panel), whose estimate moves down
# slowly over its first few dozen episodes: slow targets also mean slow propagation of value,
# the price paid for stability. Why the actor gets stuck at the bound is not
# measured here; a plausible account is that while targets move with every step the
# early critic is badly wrong, its gradient pushes the actor's tanh output into
# saturation, and there the actor's own gradient is nearly zero, so it cannot come
# back. These runs say nothing about longer training or other learning rates.

# %% [markdown]
# ### Replay (`buffer=64`)
#
# Also no learning (the table above). Two seeds ended at a constant torque, one at each
# bound; seed 2 came closest to learning: its moving average rose to the
# band's upper edge late in training and then fell back, and most of its test episodes
# still match the constant torque at the lower bound. The critics' estimates sank slowly
# and steadily (left panel, orange) to a mean of -204.1 at the end (the table's "Q probe
# end"). For agents that act like a constant torque, that is far too optimistic: the
# true discounted value of a constant torque from the probe states, measured above, is
# -709.0 at the lower bound (about the same at the upper), about three and a half
# times lower, and the actor was trained on that wrong critic. (Why the estimate lags so far
# is not measured here; each critic was only ever fitted to the last 64 steps.) Each
# transition was used about as often as with the big buffer (section 3); what was missing is
# the spread of old and new data in each batch.

# %% [markdown]
# ### No exploration noise
#
# This contradicts the usual claim, on this task: without any noise the agent learned as fast
# as the baseline or slightly faster (the table's last column) and tested at
# -101.9 against the baseline's -110.5. The curves overlap from about episode 20 on; with 3
# seeds the two cannot be told apart. Plausible reasons: Pendulum starts every episode at a
# random angle and velocity, so even a deterministic policy sees varied states; the reward is
# dense (every step says how far from upright the pendulum is), so nothing has to be found by
# chance; and the actor changes after every update, which varies its actions anyway. Tasks
# with sparse rewards, or that need a long push in one direction
# (MountainCarContinuous), are where action noise is expected to matter; they are
# not tested here.

# %% [markdown]
# ### Noise decay
#
# In test and in the last training episodes it does the same as the baseline and the
# no-noise agent within the spread (the table above). Seed 0 learned later than the
# baseline's (the table's last column: episode 29 against 22), plausibly because of the
# larger noise early on; the other two seeds were within two episodes of the baseline's.
# In this budget the schedule neither helped nor hurt measurably.

# %% [markdown]
# **In short**, on Pendulum-v1 in 60 episodes: the two pieces that keep the
# critic's regression steady, slow target networks and a large replay buffer, were
# each indispensable (every seed failed without either, by about 1200 in return);
# the two exploration settings made no difference that three seeds can show. Large,
# all-seeds effects like the first are clear even with so few seeds; differences of 10 or 20
# in return between the learning variants are not.
