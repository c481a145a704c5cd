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
# * the agent's defaults: actor learning rate 0.001, critic 0.002, `gamma = 0.99`,
#   `tau = 0.005`, Gaussian action noise with standard deviation 0.2,
# * a progress line every 10 episodes with the average reward of the last 10 episodes.
#
# We then compare the run with the sample output the tutorial prints, plot the learning
# curve, and save the trained agent so that the next notebooks (testing it, looking at its
# Q-function) can load it instead of training again.
#
# Pendulum's reward per step is between about -16.3 (hanging down, spinning, full torque) and
# 0 (upright, still, no torque), so an episode of 200 steps scores between about -3255
# (200 × -16.27) and 0.
# A policy that swings the pendulum up and holds it there scores anywhere between about 0
# and -370, depending mostly on where the episode starts: notebook 06 tests the agent
# trained here from 100 start states and measures about -2 to -5 from some starts near
# upright, about -115 to -135 from most starts, and -230 to -365 from starts near hanging
# down.

# %%
import json
import time

import gymnasium as gym
import numpy as np
from IPython.display import Image, display

from ddpg_tf import DDPGAgent, plot_rewards, train
from ddpg_tf.course import budget, is_quick, run_dir

NUM_EPISODES = budget(200, 3)  # the tutorial's 200; 3 when the tests run in quick mode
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
# progress bar under those lines shows the episodes done, the same 10-episode average and
# the steps so far (the tests' quick mode leaves it out). We time the whole run.

# %%
start = time.perf_counter()
rewards = train(agent, env, num_episodes=NUM_EPISODES, max_steps=200, batch_size=64, seed=0)
train_seconds = time.perf_counter() - start
steps = agent.buffer.size()  # every environment step was stored (fewer than the capacity)
print(f"\n{len(rewards)} episodes, {steps} environment steps and about as many gradient steps "
      f"in {train_seconds:.0f} s ({steps / train_seconds:.0f} steps/s)")

# %% [markdown]
# ## Comparing with the tutorial's sample output
#
# The tutorial reports these averages of the last 10 episodes: about **-1384** at
# episode 0, **-1246** at 10, **-1032** at 20 and **-198** at 190. The table puts this
# run's numbers beside them.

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
# This run (seed 0) starts where the tutorial's does: about -1354 at episode 0 against its
# -1384, and -1350 at episode 10 against -1246, which is what a pendulum that is not yet
# controlled scores. Then it pulls ahead: at episode 20 the average is already -796
# (tutorial: -1032), at episode 30 it is -188, and at episode 190 it is -128 against the
# tutorial's -198. Both ends agree in kind: the agent learns to swing up and hold the
# pendulum, and finishes in the range of a working policy.
#
# Do not read more into the gap than that. It is one run on each side, and the two runs do
# not train the same thing: this agent uses per-sample Bellman targets, target networks
# that really start as copies, and bootstraps through Pendulum's 200-step time limit,
# where the tutorial's code does none of these (notebook 04 shows each fix). With a single
# seed we cannot say how much of the faster rise comes from the fixes and how much from
# luck.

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
# The curve has three parts. For the first 18 episodes every score lies between about
# -860 and -1850 (the first 10 average -1377): the critic is still learning what the
# rewards mean and the actor follows a poor guide. Episode 18 is the first good one (-9),
# and from episode 20 good episodes become the rule: the 10-episode average first passes
# -300 at episode 27. From then on the agent keeps the skill: from episode 50 onward every
# episode scores between -382 and -1 (mean -158), none below -400 (numbers in the cell
# below).
#
# The spread that remains is not the policy getting worse and better. The starting angle
# changes from episode to episode (a start near upright needs almost no work, a start
# hanging down needs a full swing-up), and every training action still carries noise of
# standard deviation 0.2, which never decays here. Notebook 06 tests the policy without
# noise.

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
#   keeps it: the progress lines from episode 30 to the end read between -124 and -196
#   (-128 at episode 190; the tutorial reports -198).
# * The 200 episodes (40,000 environment steps, one gradient step each) took 205 s in the
#   run stored here, about 200 steps/s, on a 2-core CPU machine that other jobs (other
#   notebooks and training runs) were using at the same time. The previous run of this
#   notebook, with the same rewards to the last digit and nothing else running, took 153 s
#   (about 260 steps/s). The tutorial's eager code needs over half an hour for the same
#   run on such a machine; the package compiles each update into one XLA call
#   and keeps the replay buffer in a preallocated array.
# * The agent is saved in `run_dir() / "pendulum_agent"`, the rewards in
#   `pendulum_rewards.json` and the figure in `ddpg_training.png`, all in the run folder.
