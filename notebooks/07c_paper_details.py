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
# # 07c · The DDPG paper's other details: output-layer initialisation and critic weight decay
#
# The tutorial this course follows builds its networks with Keras' defaults and trains
# the critic on the Bellman error alone. (keras-io's DDPG example, a different code, does
# draw its actor's last kernel from $\mathcal{U}(-3 \cdot 10^{-3}, 3 \cdot 10^{-3})$; the
# [README](../README.md#coming-from-keras-ios-ddpg-example) sets the two side by side.) The DDPG paper (Lillicrap et al. 2015) did two more
# things, and a third that has since gone out of use:
#
# - **Small output layers.** The last layer of the actor and of the critic starts with
#   weights and biases drawn from $\mathcal{U}(-3 \cdot 10^{-3}, 3 \cdot 10^{-3})$, "to ensure the initial outputs for the
#   policy and value estimates were near zero". Keras' default (Glorot uniform weights,
#   zero bias) draws a 300-unit layer's output weights from $\pm\sqrt{6 / (300 + 1)}$, about 47 times the paper's bound.
#   `DDPGAgent(final_layer_init=3e-3)`.
# - **L2 weight decay on the critic**, $10^{-2}$: here a penalty $0.01 \sum w^2$ over the
#   critic's kernel weights $w$ added to its loss, $L_Q + 0.01 \sum w^2$, which keeps its weights small.
#   `DDPGAgent(critic_weight_decay=1e-2)`. The paper does not say how its $10^{-2}$ was
#   applied, and implementations differ by a factor of two: the gradient of our penalty
#   is $2 \cdot 10^{-2}\,w$, while PyTorch's `Adam(weight_decay=1e-2)` (the TD3 authors' copy of the
#   original DDPG) and OpenAI Baselines' `l2_regularizer(1e-2)` (which halves the sum of
#   squares) add $0.01\,w$. The runs below use ours, twice as strong as theirs.
# - **Batch normalisation** of the states and hidden layers, so that one set of settings
#   worked on tasks whose observations have very different scales. The implementations
#   most people use today (Stable-Baselines3, Spinning Up, CleanRL, the TD3 authors' code)
#   leave it out. A reason often given, which this course has not measured: a minibatch
#   from the replay buffer mixes states from many old policies, so its statistics differ
#   from those of the states the current policy acts on one at a time. Layer
#   normalisation (`layer_norm=True`, exercise 3) normalises each sample on its own and
#   has no such gap; OpenAI Baselines offered it as an option.

# %% [markdown]
# ### The paper's other settings
#
# The paper's other settings differ from the tutorial's too, and this notebook keeps the
# tutorial's for all of them, so that each run differs from the default in one detail:
#
# | setting | DDPG paper (section 7) | tutorial, the package's default |
# |---|---|---|
# | actor learning rate (Adam) | $10^{-4}$ | $10^{-3}$ |
# | critic learning rate (Adam) | $10^{-3}$ | $2 \cdot 10^{-3}$ |
# | soft target update $\tau$ | $10^{-3}$ | $5 \cdot 10^{-3}$ |
# | replay buffer | $10^{6}$ transitions | $10^{5}$ transitions |
# | hidden layers' initial weights | $\mathcal{U}(-1/\sqrt{f}, 1/\sqrt{f})$, $f$ the layer's fan-in | Keras' Glorot uniform |
# | exploration noise | Ornstein-Uhlenbeck, $\theta$ = [0.15](https://arxiv.org/abs/1509.02971), $\sigma$ = [0.2](https://arxiv.org/abs/1509.02971) | Gaussian, std [0.2](../ddpg_tf/hyperparameters.py) |
# | where the critic takes the action | its second hidden layer | the same |
#
# (The same in both: the hidden layers' sizes, the minibatch size, the discount $\gamma$.) Notebook 07b
# compares the exploration noises.
#
# The tutorial's defaults stay the package's defaults. This notebook measures what each
# of the first two changes does, alone, on Pendulum and on a MuJoCo arm (MuJoCo: the physics
# simulator behind gymnasium's robot tasks, here `Reacher-v5`).

# %%
import ddpg_tf  # first: importing it hides TensorFlow's start-up log lines

import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np

from ddpg_tf import DDPGAgent, train
from ddpg_tf.course import budget, is_quick, load_or_run, on_step_grid, run_dir
from ddpg_tf.analysis.evaluation import train_and_test
from ddpg_tf.fast import FastDDPGAgent

print("quick mode" if is_quick() else "full mode", "- artifacts in", run_dir())

# %% [markdown]
# ## 1. What the initialisation changes before any training
#
# 1000 random Pendulum states through an untrained actor and critic, with
# Keras' default output layer and with the paper's. The actor's output passes through
# `tanh` and is scaled to Pendulum's torque range. The last line is the size of the
# weight-decay penalty that would be added to this critic's loss.

# %%
# NBVAL_CHECK_OUTPUT
states = np.random.default_rng(0).uniform([-1, -1, -8], [1, 1, 8], size=(1000, 3)).astype(np.float32)
untrained = {"Keras default": DDPGAgent(3, 1, 2.0, seed=0), "paper, U(-3e-3, 3e-3)": DDPGAgent(3, 1, 2.0, seed=0,
                                                                                                final_layer_init=3e-3)}
for name, agent in untrained.items():
    actions = agent.actor(states).numpy()[:, 0]
    q = agent.critic(states, actions[:, None]).numpy()[:, 0]
    print(f"{name:22s}: actions from {actions.min():+.3f} to {actions.max():+.3f} (std {actions.std():.3f}); "
          f"Q from {q.min():+.3f} to {q.max():+.3f}")
kernels = [v for v in untrained["Keras default"].critic.trainable_variables if v.path.endswith("kernel")]
penalty = 1e-2 * sum(float(np.sum(np.square(kernel.numpy()))) for kernel in kernels)
print(f"weight decay's penalty on the untrained critic, 0.01 * sum(w**2) over its kernels: {penalty:.2f}")

# %% [markdown]
# ## 2. The runs
#
# Three settings (the default, the paper's output layers alone, the paper's weight decay
# alone) on two tasks, 5 seeds each, 20 000 environment steps per run, with 50 gradient
# steps every 50 environment steps, noise-free evaluation episodes during training and
# noise-free test episodes at the end (`ddpg_tf.analysis.evaluation.train_and_test`).
# Pendulum-v1 uses the tutorial's settings; Reacher-v5 (a MuJoCo two-joint arm, 50-step
# episodes, notebook 09) uses those of `benchmarks/environments.py` (its noise scale and
# random warm-up steps, in the cell below) at a smaller budget than the benchmark's.

# %%
TASKS = {
    "Pendulum-v1": {"agent": {}, "steps": budget(20_000, 400), "warmup_steps": 0,
                    "eval_every": budget(10, 1), "eval_episodes": budget(5, 1)},
    "Reacher-v5": {"agent": {"noise_stddev": 0.1}, "steps": budget(20_000, 100), "warmup_steps": budget(5_000, 50),
                   "eval_every": budget(40, 1), "eval_episodes": budget(10, 1)},
}
VARIANTS = {"default (Keras init, no decay)": {}, "paper's output layers": {"final_layer_init": 3e-3},
            "critic weight decay 1e-2": {"critic_weight_decay": 1e-2}}
VARIANTS = budget(VARIANTS, dict(list(VARIANTS.items())[1:2]))  # quick mode (tests): one run per task
SEEDS = budget([0, 1, 2, 3, 4], [0])
TEST_EPISODES = budget(10, 1)
SETTINGS = {"tasks": TASKS, "variants": VARIANTS, "seeds": SEEDS, "test_episodes": TEST_EPISODES}
KEYS = [f"{task}|{variant}|{seed}" for task in TASKS for variant in VARIANTS for seed in SEEDS]


def run_one(key):
    task, variant, seed = key.split("|")
    setting = TASKS[task]
    outcome = train_and_test(task, int(seed), hyperparameters={**setting["agent"], **VARIANTS[variant]},
                             max_total_steps=setting["steps"], warmup_steps=setting["warmup_steps"],
                             test_episodes=TEST_EPISODES, eval_every=setting["eval_every"],
                             eval_episodes=setting["eval_episodes"])
    return {"test": outcome["test_rewards"], "evaluations": outcome["evaluations"], "seconds": outcome["train_seconds"]}


def report(key, run):
    print(f"{key.replace('|', ', '):52s}: test {np.mean(run['test']):7.1f}, trained {run['seconds']:.0f} s", flush=True)


runs = load_or_run(run_dir() / "paper_details.json", SETTINGS, KEYS, run_one, report)

# %% [markdown]
# ## 3. Learning curves and final tests
#
# One panel per task and setting: each seed in a colour of its own (the same seed has the
# same colour in every panel, so a seed that fails can be followed across settings), and
# the median over seeds in black. On Pendulum a single seed that never swings up would
# drag a mean far below the other four; the median is not moved by it.

# %%
figure, axes = plt.subplots(len(TASKS), len(VARIANTS), figsize=(5.2 * len(VARIANTS), 3.6 * len(TASKS)),
                            sharey="row", squeeze=False)  # fmt: skip
for row, task in zip(axes, TASKS):
    grid = np.linspace(0, TASKS[task]["steps"], 41)
    for ax, variant in zip(row, VARIANTS):
        values = np.array([on_step_grid(runs[f"{task}|{variant}|{seed}"]["evaluations"], "mean", grid)
                           for seed in SEEDS])  # fmt: skip
        covered = ~np.isnan(values).any(axis=0)
        for seed, curve in zip(SEEDS, values):
            ax.plot(grid[covered] / 1000, curve[covered], color=f"C{seed}", linewidth=1.2, label=f"seed {seed}")
        ax.plot(grid[covered] / 1000, np.median(values[:, covered], axis=0), color="black", linewidth=2.2,
                linestyle="--", label="median over seeds")  # fmt: skip
        ax.set_title(f"{task}: {variant}", fontsize=9)
        ax.set_xlabel("environment steps (thousands)")
        ax.grid(alpha=0.3)
    row[0].set_ylabel("noise-free evaluation return")
axes[0][-1].legend(fontsize=8, loc="lower right")
figure.suptitle(f"The DDPG paper's details, one at a time ({len(SEEDS)} seeds; dashed: their median)", fontsize=11)
figure.tight_layout()
plt.show()

# %%
for task in TASKS:
    print(f"{task} ({TASKS[task]['steps']:,} steps per run, mean of {TEST_EPISODES} test episodes per seed)")
    for variant in VARIANTS:
        chosen = [runs[f"{task}|{variant}|{seed}"] for seed in SEEDS]
        means = np.array([np.mean(r["test"]) for r in chosen])
        print(f"  {variant:31s}: median {np.median(means):7.1f}, mean {means.mean():8.1f} ± {means.std(ddof=1):5.1f} | "
              f"{', '.join(f'{m:.1f}' for m in means)} | {np.mean([r['seconds'] for r in chosen]):.0f} s/run")

# %% [markdown]
# ## 4. Seed 4 up close
#
# On Pendulum this is the seed that fails. Its first evaluations, under each setting, and
# how many different evaluation means its run had:

# %%
FAILING_SEED = budget(4, 0)  # quick mode (tests) has seed 0 only
for variant in VARIANTS:
    evaluations = runs[f"Pendulum-v1|{variant}|{FAILING_SEED}"]["evaluations"]
    first = evaluations[0]
    distinct = len({round(e["mean"], 2) for e in evaluations})
    print(f"seed {FAILING_SEED}, {variant:31s}: first evaluation after {first['steps']:,} steps, returns "
          f"{', '.join(f'{r:.2f}' for r in first['returns'])}; {distinct} distinct means in {len(evaluations)} "
          f"evaluations")  # fmt: skip

# %% [markdown]
# At its first evaluation seed 4 scored the same five returns under all three settings
# (their mean is the flat purple line of the Pendulum panels); under the default and under
# weight decay it never scored anything else, while under the paper's output layers it
# later moved (the counts of distinct means above). Identical returns from different
# networks mean identical actions. Training seed 4 (and seed 0 beside it) again for the
# steps before that first evaluation, with the same settings as the runs above, shows what
# the actor does then on 500 Pendulum states (angles and speeds drawn uniformly): the spread
# of its torques, and the share of states where it pushes to the bound of $\pm 2$.

# %%
angles = np.random.default_rng(123).uniform(-np.pi, np.pi, 500)
speeds = np.random.default_rng(456).uniform(-8.0, 8.0, 500)
probe_states = np.stack([np.cos(angles), np.sin(angles), speeds], axis=1).astype(np.float32)
EARLY_STEPS = budget(2_000, 100)
EARLY_VARIANTS = {"default (Keras init, no decay)": {}, "paper's output layers": {"final_layer_init": 3e-3}}
for variant, options in EARLY_VARIANTS.items():
    for seed in budget((0, 4), (4,)):  # quick mode (tests): seed 4 alone, the same code
        env = gym.make("Pendulum-v1")
        agent = FastDDPGAgent.from_env(env, seed=seed, **options)  # as train_and_test trains
        train(agent, env, 10**9, seed=seed, update_every=50, max_total_steps=EARLY_STEPS, verbose=False)
        torques = agent.actor(probe_states).numpy()[:, 0]
        print(f"{variant:31s} seed {seed}, after {EARLY_STEPS:,} steps: torque spread {torques.std():.3f}, "
              f"mean {torques.mean():+.3f}, at the bound in {np.mean(np.abs(torques) > 1.98):.0%} of states")

# %% [markdown]
# ## 5. What the runs show
#
# Each run ran on one TensorFlow thread on one core of a 2-core AMD EPYC, while another
# notebook trained on the other core (the tables above give each run's training time,
# measured so). Five seeds are enough to see a large effect and too few to rank settings that
# differ by less than their seed spread. Below, ± is the seeds' mean ± the sample std
# of their five test means, as in the table.
#
# **Before training**, the paper's output layers do what the paper says: the untrained
# actor's torques stay within a few hundredths of zero and the critic's $Q$ within
# $\pm 0.011$, where Keras' default already gives torques up to +1.29 and $Q$ up to +0.86.

# %% [markdown]
# ### On Pendulum the three settings learn alike where nothing held them back
#
# Eleven of the fifteen runs test between -110.7 and -148.9, and the three medians lie
# within 12 points of one another (the table above). The settings differ in their
# failures, and five seeds cannot say whether that is chance. Seed 4 never learned under
# the default; with the paper's output layers it was stuck for its first few thousand
# steps, then learned, so all five seeds learned (seed 1 tests lower, at -280.9, from the
# test's start states, though its evaluations reached the others'). With weight decay
# seed 4 never learned, and seed 3 stayed stuck until about 15 000 steps, then got part of
# the way. The means of the table are dominated by these failures (the default's
# -371.1 ± 546.6); the medians are not.

# %% [markdown]
# ### Seed 4's failure is an actor pinned at the bound
#
# After those first steps its actor gives -2.000 in every probe state, under the
# default and under the paper's output layers alike, while seed 0's actors spread their
# torques (the lines above). Starting near zero does not stop the actor from being pushed to the
# bound in the first updates; once `tanh` is saturated its gradient is close to zero. The
# default run never left the bound; with the paper's output layers the actor left it
# a few thousand steps later, in this run (the purple line of the middle Pendulum panel).
# Exercise 3 meets the same failure with layer normalisation.

# %% [markdown]
# ### On Reacher the weight decay hurts
#
# The paper's output layers change nothing measurable (the table above), and **the
# critic's weight decay hurts on every seed**: its mean test return, -8.0, is nearly twice
# as far below zero as the default's -4.3, its best seed is below the default's worst, and its median
# evaluation curve barely rises, where the default's climbs (the figure above). A
# reading we did not test: the penalty is the same whatever the rewards' scale (section 1
# prints its size on the untrained critic), while Reacher's rewards are small (a few points
# per episode), so the penalty can outweigh the Bellman error it is added to and hold the
# critic near zero.

# %% [markdown]
# ### What to take away
#
# The paper's initialisation is harmless and makes the first outputs
# small; in this run it also freed the one seed the default lost, but one seed of five is
# not evidence, and it did not stop that seed's actor from hitting the bound. Its weight decay
# of $10^{-2}$ (in our form, twice the decay of the PyTorch and Baselines versions) is a
# setting for the paper's tasks, not a default to copy: the TD3 authors' own TD3 leaves
# it out. Whether half the decay would still hurt on Reacher, these runs do not say. Both
# stay options (`final_layer_init`, `critic_weight_decay`), off by default.

# %% [markdown]
# ## References
#
# - T. Lillicrap et al. (2015). *Continuous control with deep reinforcement learning.*
#   arXiv:1509.02971 (section 7: the initialisation, the weight decay, batch normalisation).
# - J. L. Ba, J. R. Kiros, G. E. Hinton (2016). *Layer normalization.* arXiv:1607.06450.
