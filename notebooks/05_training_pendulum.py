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
# # 05 · Training DDPG on Pendulum-v1
#
# The earlier notebooks built the pieces: actor, critic, replay buffer, target networks,
# and the agent that ties them together. Here we run the whole thing the way the tutorial
# does, with its settings unchanged:
#
# * 200 episodes of at most 200 steps on `Pendulum-v1`,
# * a batch of 64 transitions and one gradient step after every environment step,
# * the agent's defaults: actor learning rate 0.001, critic 0.002, discount
#   $\gamma = 0.99$ (`gamma`), soft-update rate $\tau = 0.005$ (`tau`), Gaussian action
#   noise with standard deviation $\sigma = 0.2$,
# * a progress line every 10 episodes with a running average of the episode rewards.
#
# We then compare the run with the sample output the tutorial prints, plot the learning
# curve, and save the trained agent so that the next notebooks (testing it, looking at its
# Q-function) can load it instead of training again.

# %% [markdown]
# ### What a score means on Pendulum
#
# Pendulum's reward per step is between about [-16.3](https://gymnasium.farama.org/environments/classic_control/pendulum/) (hanging down, spinning, full
# torque: $-(\pi^2 + 8^2/10 + 2^2/1000)$) and 0 (upright, still, no torque), so
# an episode of 200 steps scores between about -3255 and 0. Even a policy that swings
# the pendulum up and holds it there does not come near the best score from every start:
# notebook 06 tests the agent trained here from many start states and finds that it
# loses only a few points from some starts near upright and a few hundred from starts
# near hanging down.

# %%
import json
import time

import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Image, display

from ddpg_tf import DDPGAgent, plot_rewards, train
from ddpg_tf.analysis.bias import replayed_states_bias
from ddpg_tf.course import budget, is_quick, run_dir
from ddpg_tf.analysis.diagnostics import LearningDiagnostics

NUM_EPISODES = budget(200, 3)  # the tutorial's 200; 3 when the tests run in quick mode
EVAL_EVERY = budget(10, 1)  # noise-free evaluation episodes every 10 training episodes
OUT = run_dir()
OUT.mkdir(parents=True, exist_ok=True)
print("quick mode:", is_quick(), "| episodes:", NUM_EPISODES, "| artifacts go to", OUT)

# %% [markdown]
# ## The environment and the agent
#
# `DDPGAgent.from_env` reads the sizes and the action bounds from the environment's spaces,
# so nothing about Pendulum is typed in by hand. `seed=0` fixes the networks' initial
# weights, the noise and the replay sampling.

# %%
# NBVAL_CHECK_OUTPUT
env = gym.make("Pendulum-v1")
agent = DDPGAgent.from_env(env, seed=0)

print("State dimension:", agent.state_dim)
print("Action dimension:", agent.action_dim)
print("Action range:", [float(agent.action_low[0]), float(agent.action_high[0])])
for name in ("actor_lr", "critic_lr", "gamma", "tau", "noise_stddev", "buffer_capacity"):
    print(f"{name:>16}: {agent.hyperparameters[name]}")
print("actor parameters: ", agent.actor.count_params())
print("critic parameters:", agent.critic.count_params())

# %% [markdown]
# ## Training
#
# `train` is the tutorial's loop: act with noise, step, store, one update per step. It
# prints `Episode N, Avg Reward: ...` every 10 episodes, the mean over the last 10
# episodes (at episode 0 that is a single episode). In Jupyter and on a terminal a
# progress bar under those lines shows the episodes done, the same average and the
# steps so far (the tests' quick mode leaves it out). We time the whole run.
#
# Two things are measured beside the tutorial's loop, neither of which changes the run
# (they use their own environment and random generator; `tests/` checks that the returns
# stay the same to the last digit):
#
# - an **evaluation** at the same rhythm (`eval_every=10, eval_episodes=5`): episodes
#   *without* exploration noise on a separate Pendulum, from the same start states each
#   time. The training returns are those of noisy episodes; the evaluation says what the
#   policy itself scores, as Spinning Up's test return and Stable-Baselines3's
#   `EvalCallback` do.
# - **learning diagnostics** after every episode (`LearningDiagnostics`): the last
#   update's critic loss (the mean squared error against the Bellman targets) and actor
#   loss ($-\frac{1}{N}\sum_i Q(s_i, \mu(s_i))$ on its batch of $N$), and the critic's mean
#   $Q(s, \mu(s))$ on 256 replayed states.

# %%
diagnostics = LearningDiagnostics(agent)
start = time.perf_counter()
rewards = train(agent, env, num_episodes=NUM_EPISODES, max_steps=200, batch_size=64, seed=0,
                eval_every=EVAL_EVERY, eval_episodes=budget(5, 1), callbacks=[diagnostics])
train_seconds = time.perf_counter() - start
steps = agent.buffer.size()  # every environment step was stored (fewer than the capacity)
print(f"\n{len(rewards)} episodes, {steps} environment steps and about as many gradient steps "
      f"in {train_seconds:.0f} s ({steps / train_seconds:.0f} steps/s)")

# %% [markdown]
# ## Comparing with the tutorial's sample output
#
# The tutorial prints four progress lines of its own run. The table puts this run's
# progress lines at the same episodes beside them.

# %%
def last10(history, episode):
    """The progress line's number: the mean of the 10 episodes ending at `episode`."""
    return float(np.mean(history[max(0, episode - 9): episode + 1]))


tutorial = {0: -1384, 10: -1246, 20: -1032, 190: -198}
print(f"{'episode':>7} | {'tutorial':>8} | {'this run':>8}")
for episode, value in tutorial.items():
    ours = f"{last10(rewards, episode):8.0f}" if episode < len(rewards) else "     n/a"
    print(f"{episode:>7} | {value:>8} | {ours}")

# %% [markdown]
# This run (one seed, on this machine's CPU) starts where the tutorial's does: in the
# table's first two rows both score what a pendulum that is not yet controlled scores.
# Then it pulls ahead: by episode 20 its average is already well above the tutorial's,
# and it is still ahead at episode 190. Both ends agree in kind: the agent learns to
# swing up and hold the pendulum, and finishes in the range of a working policy.
#
# Do not read more into the gap than that. It is one run on each side, and the two runs do
# not train the same thing: this agent uses per-sample Bellman targets, target networks
# that really start as copies, and bootstraps through Pendulum's time limit, where the
# tutorial's code does none of these (notebook 04 shows each fix). With a single seed we
# cannot say how much of the faster rise comes from the fixes and how much from luck.

# %% [markdown]
# ## The learning curve
#
# `plot_rewards` draws the tutorial's figure (reward per episode, title
# `DDPG Training on Pendulum-v1`) with the 10-episode average on top, and saves it. The
# tutorial writes `ddpg_training.png` into the working folder; we put it in the run folder
# so that it stays out of version control.

# %%
figure_path = OUT / "ddpg_training.png"
plot_rewards(rewards, path=figure_path, title="DDPG Training on Pendulum-v1")
display(Image(filename=figure_path))  # the saved file itself

# %% [markdown]
# The curve has three parts. At first the scores are those of a pendulum nobody controls:
# the critic is still learning what the rewards mean and the actor follows a poor guide.
# Then, within a few episodes after the twentieth, good episodes become the rule: the
# 10-episode average first passes -300 at episode 29. From then on the agent keeps the
# skill: from episode 50 onward only one episode falls below -400 (the second cell below
# prints these numbers).
#
# The spread that remains is not the policy getting worse and better. The starting angle
# changes from episode to episode (a start near upright needs almost no work, a start
# hanging down needs a full swing-up), and every training action still carries the
# exploration noise, which never decays here. The green line shows it: the noise-free
# evaluations, always from the same few start states, reach their final level by the
# evaluation after episode 29 and from then on stay in a band far narrower than the
# training curve's spread (the cell below prints each one). The policy itself hardly
# changes after that; the training curve's ups and downs are the noise and the start
# states. The next notebook tests the policy from many more start states.

# %%
evaluations = rewards.evaluations
print("noise-free evaluations (mean of 5 episodes) after episodes:")
print(", ".join(f"{e['episode']}: {e['mean']:.0f}" for e in evaluations))
if len(evaluations) > 3:
    late = evaluations[3:]
    print(f"from episode {late[0]['episode']} on: means from {min(e['mean'] for e in late):.0f} to "
          f"{max(e['mean'] for e in late):.0f}, single episodes from {min(min(e['returns']) for e in late):.0f} "
          f"to {max(max(e['returns']) for e in late):.0f}")

# %%
rewards_array = np.asarray(rewards)
print(f"first 10 episodes: mean {rewards_array[:10].mean():.0f}, worst {rewards_array[:10].min():.0f}")
if len(rewards) >= 50:
    late = rewards_array[50:]
    print(f"episodes 50 onward: mean {late.mean():.0f}, best {late.max():.0f}, worst {late.min():.0f}, "
          f"{(late < -400).sum()} of {len(late)} below -400")
first_good = next((i for i in range(len(rewards)) if last10(rewards, i) > -300 and i >= 9), None)
print("first episode where the 10-episode average is above -300:", first_good)

# %% [markdown]
# ## What the learner reports: losses and mean Q
#
# Returns say whether the policy improved; the learner's own numbers say how. Three of
# them, per episode of the run above:
#
# - the **critic loss**, the squared error between $Q(s, a)$ and the Bellman target
#   $r + \gamma\,Q'(s', \mu'(s'))$ on a batch. It is not expected to go to zero: the
#   targets move as the critic and the policy change;
# - the **actor loss**, $-\frac{1}{N}\sum_i Q(s_i, \mu(s_i))$: minus what the critic thinks the policy
#   earns on the actor's batch. It goes *up* as the critic learns how costly Pendulum is
#   and down as the policy improves, so its level says little on its own;
# - the **mean $Q$** on the replayed states. On Pendulum every reward lies between about
#   [-16.3](https://gymnasium.farama.org/environments/classic_control/pendulum/) and 0, so a discounted value ($\gamma = 0.99$) must lie between about -1630 and 0;
#   a good policy's values from typical states are around -100 or above (notebook 10
#   measures them against the real returns).

# %%
def plot_diagnostics(runs, title):
    """Critic loss, actor loss and mean Q per episode for one or more runs' diagnostics records."""
    figure, axes = plt.subplots(1, 3, figsize=(14, 3.6))
    for label, records in runs.items():
        for ax, key in zip(axes, ("critic_loss", "actor_loss", "mean_q")):
            known = [r for r in records if r[key] is not None]  # None before the first update
            ax.plot([r["episode"] for r in known], [r[key] for r in known], label=label)
    axes[0].set_yscale("log")
    low, high = axes[2].get_ylim()  # the curves' own range: the band must not squash them
    axes[2].axhspan(-1630, 0, color="0.92", label="possible values (-1630 to 0)", zorder=0)
    axes[2].set_ylim(low, high)
    for ax, name, unit in zip(axes, ("critic loss (log scale)", "actor loss = -mean Q on its batch",
                                     "mean Q(s, actor(s)), replayed states"),
                              ("squared error to the Bellman target", "actor loss", "mean Q")):  # fmt: skip
        ax.set_title(name, fontsize=10)
        ax.set_xlabel("episode")
        ax.set_ylabel(unit)
        ax.grid(alpha=0.3)
    axes[2].legend(fontsize=8)
    figure.suptitle(title, fontsize=11)
    figure.tight_layout()
    plt.show()


plot_diagnostics({"tutorial's defaults (tau = 0.005)": diagnostics.records},
                 "Pendulum-v1, seed 0: what the learner reports after each episode")

# %%
print(f"{'episodes':>9} | critic loss (median) | actor loss (mean) | mean Q (mean) | training return (mean)")
for first, last in ((0, 24), (25, 49), (50, 99), (100, 149), (150, 199)):
    block = [r for r in diagnostics.records[first:last + 1] if r["critic_loss"] is not None and r["mean_q"] is not None]
    if block:
        print(f"{first:>4}-{last:<4} | {np.median([r['critic_loss'] for r in block]):20.2f} | "
              f"{np.mean([r['actor_loss'] for r in block]):17.1f} | {np.mean([r['mean_q'] for r in block]):13.1f} | "
              f"{np.mean(rewards[first:last + 1]):22.0f}")
print(f"replay buffer: {agent.buffer.size():,} transitions held of a capacity of {agent.buffer.capacity:,}")

# %% [markdown]
# A healthy run, read from the figure and the table. The **critic loss** is small at first,
# while every value is still close to the first rewards, grows while the policy learns to
# swing up and the values of different states spread apart (its median peaks in the
# table's middle block), then comes down. It never settles at zero: the targets keep
# moving with the critic. The **actor loss** rises to its peak near episode 30, while the
# critic learns how costly the hanging-down states are, then falls as the policy holds the
# pendulum up. **Mean $Q$** mirrors it and stays far inside the possible range. It is
# measured on replayed states, so it follows what the buffer holds as well as the policy.
# Nothing is ever thrown out in this run (the buffer holds every transition, see the last
# line of the table's cell): the hanging-down transitions of the first episodes stay, but
# the upright ones come to outnumber them, so the values it averages rise.

# %% [markdown]
# ### A run that does not learn
#
# Notebook 07 removes the target networks (`tau=1`, $\tau = 1$: the "target" is the online network
# itself, so every update moves its own target) and finds that no seed learns in 60
# episodes. Here is the same run for seed 0, with the same diagnostics, beside the same
# episodes of the healthy run above.

# %%
broken_env = gym.make("Pendulum-v1")
broken = DDPGAgent.from_env(broken_env, seed=0, tau=1.0)
broken_diagnostics = LearningDiagnostics(broken)
start = time.perf_counter()
broken_rewards = train(broken, broken_env, num_episodes=budget(60, 2), max_steps=200, batch_size=64, seed=0,
                       verbose=False, callbacks=[broken_diagnostics])
print(f"tau = 1: last 10 episodes average {np.mean(broken_rewards[-10:]):.0f} "
      f"(tau = 0.005 over episodes 50-59: {np.mean(rewards[50:60]) if len(rewards) >= 60 else float('nan'):.0f}), "
      f"trained in {time.perf_counter() - start:.0f} s")
plot_diagnostics({"tau = 0.005 (healthy)": diagnostics.records[:len(broken_diagnostics.records)],
                  "tau = 1 (no target networks)": broken_diagnostics.records},
                 "Pendulum-v1, seed 0: a run that learns and one that does not")

# %%
for label, records in (("tau = 0.005", diagnostics.records[:len(broken_diagnostics.records)]),
                       ("tau = 1", broken_diagnostics.records)):
    losses = np.array([r["critic_loss"] for r in records if r["critic_loss"] is not None])
    q = np.array([r["mean_q"] for r in records if r["mean_q"] is not None])
    print(f"{label:12s}: critic loss median {np.median(losses):8.2f}, max {losses.max():9.2f} | "
          f"mean Q first {q[0]:7.1f}, last {q[-1]:7.1f}, lowest {q.min():7.1f}, highest {q.max():7.1f}")

# %% [markdown]
# Is that mean $Q$ right about the bad policy? `ddpg_tf.analysis.bias.replayed_states_bias`
# (notebook 10) starts a noise-free rollout of the `tau = 1` agent's policy at each of a batch of
# states from its own buffer, and compares its critic's estimate at those states with the
# discounted return the policy really collects from them:

# %%
replayed = broken.buffer.uniform_sample(budget(100, 8), rng=np.random.default_rng(1)).states
truth = replayed_states_bias(broken, "Pendulum-v1", replayed, horizon=budget(1000, 50))
print(f"tau = 1, {len(replayed)} replayed states: critic's mean Q {np.mean(truth['estimates']):.1f}, "
      f"true discounted return of its policy {truth['return']:.1f} (bias {truth['bias']:+.1f})")

# %% [markdown]
# Without target networks the run fails, but not in the way "divergence" usually means.
# Its critic loss starts in the thousands and comes down, yet stays one to three orders of
# magnitude above the healthy run's over the same episodes (the medians printed above
# differ about a hundredfold): every update moves the target it is fitting. Its mean $Q$
# does not run away: it stays inside the possible range (its lowest and highest are printed
# above). And it is roughly right about the policy it has: at its replayed states its
# estimate is -588.8 against a true return of -518.0 from the same states. The critic has
# learned the value of a bad policy, and the actor does not improve (its last 10 training
# episodes average -1117). So the signs to look for in a run of your own: a critic loss
# that stays orders of magnitude above a healthy run's, and a mean $Q$ that settles at the
# level of a failing policy instead of rising with the returns. A mean $Q$ that leaves the
# grey band (values no reward sequence can produce) is the other sign, a critic that
# diverges.

# %% [markdown]
# ## Saving the agent and the history
#
# `agent.save` writes the four networks, both optimizers' state, the replay buffer and the
# settings into a folder. Notebooks 06 and 08 load it from `run_dir() / "pendulum_agent"`.
# The reward history goes beside it as JSON, with the wall time of the run.

# %%
agent_path = agent.save(OUT / "pendulum_agent")
history_path = OUT / "pendulum_rewards.json"
history_path.write_text(json.dumps({
    "env": "Pendulum-v1", "seed": 0, "episodes": len(rewards), "max_steps": 200, "batch_size": 64,
    "train_seconds": round(train_seconds, 1), "rewards": [float(r) for r in rewards],
}, indent=1))
print("agent saved to", agent_path, "->", sorted(p.name for p in agent_path.iterdir()))
print("history saved to", history_path)

# %% [markdown]
# A reloaded agent must act exactly like the one in memory, or later notebooks would
# study a different policy. The check below compares their noise-free actions on a few
# random states.

# %%
# NBVAL_CHECK_OUTPUT
reloaded = DDPGAgent.load(agent_path)
probe = np.random.default_rng(1).uniform([-1, -1, -8], [1, 1, 8], size=(5, 3)).astype(np.float32)
same = all(np.array_equal(agent.get_action(s, add_noise=False), reloaded.get_action(s, add_noise=False))
           for s in probe)
assert same
print("reloaded agent acts identically:", same)
env.close()

# %% [markdown]
# ## What to take away
#
# * With the tutorial's loop and defaults, seed 0 learns Pendulum in about 30 episodes and
#   keeps it, and ends ahead of the tutorial's sample output (one run on each side).
# * The 200 episodes took 334 s in the run stored here, with the evaluations and the
#   diagnostics, on a 2-core AMD EPYC with little else running (a run on another CPU gives
#   other times and digits: README, "Which digits you will see"). The tutorial's eager code
#   needs over half an hour for the same run on such a machine; the package compiles each
#   update into one XLA call and keeps the replay buffer in a preallocated array.
# * The agent is saved in `run_dir() / "pendulum_agent"`, the rewards in
#   `pendulum_rewards.json` and the figure in `ddpg_training.png`, all in the run folder.
