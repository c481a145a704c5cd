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
# The tutorial builds its networks with Keras' defaults and trains the critic on the
# Bellman error alone. The DDPG paper (Lillicrap et al. 2015, section 7) did two more
# things, and a third that has since gone out of use:
#
# - **Small output layers.** The last layer of the actor and of the critic starts with
#   weights and biases drawn from `U(-3e-3, 3e-3)`, "to ensure the initial outputs for the
#   policy and value estimates were near zero". Keras' default (Glorot uniform weights,
#   zero bias) gives output weights of about `+-0.14` for a 300-unit layer.
#   `DDPGAgent(final_layer_init=3e-3)`.
# - **L2 weight decay on the critic**, `1e-2`: a penalty `0.01 * sum(w**2)` over the
#   critic's kernels added to its loss, which keeps its weights small.
#   `DDPGAgent(critic_weight_decay=1e-2)`.
# - **Batch normalisation** of the states and hidden layers, so that one set of settings
#   worked on tasks whose observations have very different scales. Later implementations
#   (OpenAI Baselines, Stable-Baselines3, Spinning Up, TD3's authors) dropped it: with a
#   replay buffer the batch statistics during training differ from those of the single
#   states the policy acts on. Layer normalisation (`layer_norm=True`, exercise 3) is the
#   per-sample substitute that Baselines kept.
#
# The tutorial's defaults stay the package's defaults. This notebook measures what each
# of the first two changes does, alone, on Pendulum and on a MuJoCo arm.

# %%
import ddpg_tf  # first: importing it hides TensorFlow's start-up log lines

import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np

from ddpg_tf import DDPGAgent
from ddpg_tf.course import budget, is_quick, load_or_run, on_step_grid, run_dir
from ddpg_tf.evaluation import train_and_test

print("quick mode" if is_quick() else "full mode", "- artifacts in", run_dir())

# %% [markdown]
# ## 1. What the initialisation changes before any training
#
# 1000 random Pendulum states through an untrained actor and critic (seed 0), with
# Keras' default output layer and with the paper's. The actor's output passes through
# `tanh` and is scaled to the torque range [-2, 2].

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

# %% [markdown]
# ## 2. The runs
#
# Three settings (the default, the paper's output layers alone, the paper's weight decay
# alone) on two tasks, 5 seeds each: 30 runs of 20 000 environment steps, with 50 gradient
# steps every 50 environment steps, noise-free evaluation episodes during training and
# 10 noise-free test episodes at the end (`ddpg_tf.evaluation.train_and_test`).
# Pendulum-v1 uses the tutorial's settings; Reacher-v5 (a MuJoCo two-joint arm, 50-step
# episodes, notebook 09) uses those of `benchmarks/environments.py` (noise 0.1, 5 000
# random warm-up steps) at a smaller budget than its 50 000 steps.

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

# %%
figure, axes = plt.subplots(1, len(TASKS), figsize=(6.2 * len(TASKS), 3.8))
for ax, task in zip(axes, TASKS):
    grid = np.linspace(0, TASKS[task]["steps"], 41)
    for variant in VARIANTS:
        values = np.array([on_step_grid(runs[f"{task}|{variant}|{seed}"]["evaluations"], "mean", grid)
                           for seed in SEEDS])
        covered = ~np.isnan(values).any(axis=0)
        ax.plot(grid[covered] / 1000, values[:, covered].mean(axis=0), label=variant)
        ax.fill_between(grid[covered] / 1000, values[:, covered].min(axis=0), values[:, covered].max(axis=0),
                        alpha=0.15)
    ax.set_title(task, fontsize=10)
    ax.set_xlabel("environment steps (thousands)")
    ax.set_ylabel("noise-free evaluation return")
    ax.grid(alpha=0.3)
axes[0].legend(fontsize=8)
figure.suptitle(f"The DDPG paper's details, one at a time ({len(SEEDS)} seeds, mean and range)", fontsize=11)
figure.tight_layout()
plt.show()

# %%
for task in TASKS:
    print(f"{task} ({TASKS[task]['steps']:,} steps per run)")
    for variant in VARIANTS:
        chosen = [runs[f"{task}|{variant}|{seed}"] for seed in SEEDS]
        means = np.array([np.mean(r["test"]) for r in chosen])
        print(f"  {variant:31s}: {means.mean():8.1f} ± {means.std():5.1f} | "
              f"{', '.join(f'{m:.1f}' for m in means)} | {np.mean([r['seconds'] for r in chosen]):.0f} s/run")

# %% [markdown]
# ## 4. What the runs show
#
# (Written from the full runs.)
#
# ## References
#
# - T. Lillicrap et al. (2015). *Continuous control with deep reinforcement learning.*
#   arXiv:1509.02971 (section 7: the initialisation, the weight decay, batch normalisation).
# - J. L. Ba, J. R. Kiros, G. E. Hinton (2016). *Layer normalization.* arXiv:1607.06450.
