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
# # 10 · Beyond DDPG: measuring overestimation, then removing it (TD3)
#
# DDPG's critic learns $Q(s, a)$ from its own target estimates, and its actor is trained
# to pick whatever action the critic scores highest. Both habits push the estimate the
# same way: where the critic happens to overrate an action, the actor moves towards it,
# and the next Bellman targets inherit the overrated value. Fujimoto, van Hoof and Meger
# (2018, *Addressing Function Approximation Error in Actor-Critic Methods*) measured
# this drift and proposed three changes, together called **TD3**:
#
# 1. **clipped double-Q**: two critics learn side by side from the same targets, and the
#    target takes the *smaller* of their two target estimates, so one critic's
#    overrating is not copied into the target;
# 2. **target policy smoothing**: the target action $\mu'(s')$ gets a little clipped
#    Gaussian noise, so the target averages $Q$ over a small neighbourhood of actions
#    instead of trusting a sharp peak;
# 3. **delayed policy updates**: the actor and the target networks move only every
#    second critic step, so the critic is a little more settled each time the actor
#    follows it.
#
# In symbols, changes 1 and 2 rewrite the Bellman target of notebook 04. With two critics
# $Q_{\phi_1}$, $Q_{\phi_2}$ and their target copies $Q'_1$, $Q'_2$, both critics regress on
#
# $$y = r + \gamma\,(1 - d)\,\min_{j = 1, 2} Q'_j(s', a'),$$
#
# where $a'$ is the target actor's action, smoothed by clipped noise:
#
# $$a' = \operatorname{clip}\Big(\mu'(s') + \operatorname{clip}(\tilde\sigma\,\xi,\, -c,\, c)\cdot h,\; a_\text{low},\; a_\text{high}\Big),
# \qquad \xi \sim \mathcal{N}(0, 1),$$
#
# with $h = (a_\text{high} - a_\text{low}) / 2$ the action half-range. Without smoothing
# $a' = \mu'(s')$, and with a single critic the minimum is just $Q'(s', a')$.
#
# In `ddpg_tf` TD3 is `TD3Agent` (`ddpg_tf/td3.py`), a `DDPGAgent` with its own `train_step`,
# `bellman_targets` and `critic_loss`. Each change is an option that can be switched on alone:
# `twin_critics=True`, `target_policy_noise=0.2` ($\tilde\sigma$, with `target_noise_clip=0.5`,
# $c$, both as fractions of the action half-range $h$), `policy_delay=2`. With all three off the agent is
# the tutorial's DDPG, to the last digit. `make_agent(env, **options)` picks the class from the
# options; the runs below use the fast twins (`fast=True`, `ddpg_tf/fast/`), which give the same numbers faster.
#
# This notebook first **measures** the bias of DDPG's critic during training, then adds
# the three changes one at a time and measures again.

# %%
import ddpg_tf  # first: importing it hides TensorFlow's start-up log lines
import json
import time

import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np

from ddpg_tf import DDPGAgent, make_agent, test_agent, train
from ddpg_tf.bias import BiasProbe, estimate_and_return
from ddpg_tf.course import budget, is_quick, run_dir

print("quick mode" if is_quick() else "full mode", "- artifacts in", run_dir())

# %% [markdown]
# ## 1. How to measure the bias
#
# At a state $s_0$ the critic claims that the policy will collect $Q(s_0, \mu(s_0))$ of
# discounted reward. We can check that claim: start an episode at $s_0$, run the current
# policy **without noise**, and add up $\gamma^t r_t$ over its rewards $r_0, r_1, \dots$ The
# difference, estimate minus truth,
#
# $$\text{bias}(s_0) = Q(s_0, \mu(s_0)) - \sum_{t=0}^{T-1} \gamma^t r_t,$$
#
# is the critic's bias at $s_0$; averaged over a few start states it says whether
# the critic overrates (positive) or underrates (negative) its own policy.
#
# One detail matters on Pendulum: its episodes are cut after 200 steps, but the critic
# bootstraps through that cut (notebook 04), so it estimates the return of an episode
# that goes on. The true return is therefore measured on rollouts of $T = 1000$ steps
# ($0.99^{1000}$ is about $4 \cdot 10^{-5}$: what comes after is negligible). `ddpg_tf.bias` does
# exactly this (`estimate_and_return`), and `BiasProbe` repeats it every few episodes of
# training. Here it is on an untrained agent, whose critic knows nothing yet:

# %%
untrained = DDPGAgent.from_env(gym.make("Pendulum-v1"), seed=0)
probe = estimate_and_return(untrained, "Pendulum-v1", seeds=range(60_000, 60_005), horizon=budget(1000, 50))
print("critic estimates:", np.round(probe["estimates"], 2))
print("true returns:    ", np.round(probe["returns"], 1))
print(f"bias (mean estimate - mean return): {probe['bias']:.1f}")

# %% [markdown]
# The untrained critic says about 0.1 at every start state, while the untrained policy
# loses about 690 of discounted reward from them (-608 to -766): a bias of about +690.
# That is not overestimation learned from anything, only a critic that has learned
# nothing yet; every agent starts there. What matters is where the bias settles once the
# critic has learned, and that is what the runs below follow.

# %% [markdown]
# ## 2. Four agents, three seeds each
#
# From plain DDPG to TD3, one change at a time; everything else is the tutorial's
# default. Each run trains for 100 episodes (20 000 steps, as in `benchmarks/`) with
# 50 gradient steps every 50 environment steps (the same number of updates as the
# tutorial's one per step, cheaper to run). Every 5 episodes `BiasProbe` measures the
# bias from 5 fixed start states, and every 10 episodes `train(eval_every=10)` runs 5
# noise-free evaluation episodes. At the end, 10 noise-free test episodes from start
# states the run never saw.

# %%
VARIANTS = {
    "DDPG": {},
    "+ clipped double-Q": {"twin_critics": True},
    "+ target smoothing": {"twin_critics": True, "target_policy_noise": 0.2},
    "+ delayed updates (TD3)": {"twin_critics": True, "target_policy_noise": 0.2, "policy_delay": 2},
}
SEEDS = budget([0, 1, 2], [0])
EPISODES = budget(100, 4)
SETTINGS = {"episodes": EPISODES, "seeds": SEEDS, "update_every": 50, "probe_every": budget(5, 2),
            "probe_seeds": list(range(60_000, 60_000 + budget(5, 2))), "probe_horizon": budget(1000, 50),
            "eval_every": budget(10, 2), "eval_episodes": budget(5, 1), "test_episodes": budget(10, 2),
            "variants": VARIANTS}
RESULTS_PATH = run_dir() / "td3_pendulum.json"


def run_variant(name, seed):
    env = gym.make("Pendulum-v1")
    agent = make_agent(env, fast=True, seed=seed, **VARIANTS[name])
    probe = BiasProbe(agent, "Pendulum-v1", every=SETTINGS["probe_every"], seeds=SETTINGS["probe_seeds"],
                      horizon=SETTINGS["probe_horizon"])
    start = time.perf_counter()
    history = train(agent, env, EPISODES, seed=seed, update_every=SETTINGS["update_every"], verbose=False,
                    eval_every=SETTINGS["eval_every"], eval_episodes=SETTINGS["eval_episodes"], callbacks=[probe])
    seconds = time.perf_counter() - start
    tests = test_agent(agent, env, SETTINGS["test_episodes"], seed=10_000 + seed, verbose=False)
    return {"rewards": list(history), "evaluations": history.evaluations, "probes": probe.records,
            "test": tests, "seconds": seconds}


def report(name, seed, run):
    print(f"{name:24s} seed {seed}: test mean {np.mean(run['test']):7.1f}, "
          f"final bias {run['probes'][-1]['bias']:+7.1f}, {run['seconds']:.0f} s", flush=True)


def load_or_train():
    if RESULTS_PATH.is_file() and not is_quick():
        saved = json.loads(RESULTS_PATH.read_text())
        if saved["settings"] == json.loads(json.dumps(SETTINGS)):
            print(f"reusing {RESULTS_PATH}: same settings, trained in {saved['total_seconds']:.0f} s")
            for name in VARIANTS:
                for seed in SEEDS:
                    report(name, seed, saved["runs"][name][str(seed)])
            return saved
    results = {"settings": SETTINGS, "runs": {name: {} for name in VARIANTS}}
    start = time.perf_counter()
    for name in VARIANTS:
        for seed in SEEDS:
            run = results["runs"][name][str(seed)] = run_variant(name, seed)
            report(name, seed, run)
    results["total_seconds"] = time.perf_counter() - start
    RESULTS_PATH.parent.mkdir(parents=True, exist_ok=True)
    RESULTS_PATH.write_text(json.dumps(results))
    print(f"all {len(VARIANTS) * len(SEEDS)} runs: {results['total_seconds']:.0f} s")
    return results


results = load_or_train()
runs = results["runs"]

# %% [markdown]
# ## 3. Estimate against truth
#
# Each panel is one variant: the critic's mean estimate at the 5 start states (solid)
# and the true discounted return of the noise-free policy from the same states
# (dashed), mean over seeds with the range of the seeds shaded.

# %%
def series(name, key):
    per_seed = [[record[key] for record in runs[name][str(seed)]["probes"]] for seed in SEEDS]
    steps = [record["steps"] for record in runs[name][str(SEEDS[0])]["probes"]]
    return np.array(steps) / 1000, np.array(per_seed)


figure, axes = plt.subplots(1, len(VARIANTS), figsize=(4.2 * len(VARIANTS), 3.6), sharey=True)
for ax, name in zip(axes, VARIANTS):
    for key, style, label in (("estimate", "-", "critic's estimate"), ("return", "--", "true return")):
        steps, values = series(name, key)
        ax.plot(steps, values.mean(axis=0), style, label=label)
        ax.fill_between(steps, values.min(axis=0), values.max(axis=0), alpha=0.2)
    ax.set_title(name, fontsize=10)
    ax.set_xlabel("environment steps (thousands)")
    ax.grid(alpha=0.3)
axes[0].set_ylabel("discounted return from the start states")
axes[0].legend(fontsize=8)
figure.suptitle(f"Pendulum-v1: Q(s0, mu(s0)) against the policy's real return, {len(SEEDS)} seeds", fontsize=11)
figure.tight_layout()
plt.show()

# %% [markdown]
# The bias itself, estimate minus truth, all four variants on one axis. The first few
# thousand steps are the untrained critic catching up (the +690 above); the right panel
# zooms in on the second half of training, where the critics move more slowly (none has
# stopped moving).

# %%
figure, (whole, late) = plt.subplots(1, 2, figsize=(12, 4))
for name in VARIANTS:
    steps, estimates = series(name, "estimate")
    _, returns = series(name, "return")
    bias = estimates - returns
    for ax in (whole, late):
        ax.plot(steps, bias.mean(axis=0), label=name)
        ax.fill_between(steps, bias.min(axis=0), bias.max(axis=0), alpha=0.15)
half = steps.max() / 2
late.set_xlim(half, steps.max())
late_bias = [(series(n, "estimate")[1] - series(n, "return")[1])[:, steps >= half] for n in VARIANTS]
late.set_ylim(min(b.min() for b in late_bias) - 5, max(b.max() for b in late_bias) + 5)
for ax, title in ((whole, "whole run"), (late, "second half, zoomed")):
    ax.axhline(0, color="black", linewidth=0.8)
    ax.set_xlabel("environment steps (thousands)")
    ax.set_ylabel("bias: estimate - true return")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
whole.legend(fontsize=8)
figure.suptitle(f"Critic bias during training on Pendulum-v1 (mean and range over {len(SEEDS)} seeds)", fontsize=11)
figure.tight_layout()
plt.show()

# %% [markdown]
# ## 4. What each agent scores
#
# The noise-free evaluation returns during training (`train(eval_every=10)`), and the
# final table: bias in the last measurement, its mean over the second half of training,
# and the 10 test episodes.

# %%
figure, ax = plt.subplots(figsize=(7.5, 4))
for name in VARIANTS:
    per_seed = np.array([[r["mean"] for r in runs[name][str(seed)]["evaluations"]] for seed in SEEDS])
    at = [r["steps"] / 1000 for r in runs[name][str(SEEDS[0])]["evaluations"]]
    ax.plot(at, per_seed.mean(axis=0), "o-", markersize=3, label=name)
    ax.fill_between(at, per_seed.min(axis=0), per_seed.max(axis=0), alpha=0.15)
ax.set_xlabel("environment steps (thousands)")
ax.set_ylabel("noise-free evaluation return")
ax.set_title(f"Evaluation returns on Pendulum-v1 (mean and range over {len(SEEDS)} seeds)")
ax.legend(fontsize=8)
ax.grid(alpha=0.3)
figure.tight_layout()
plt.show()

# %%
print(f"{'variant':24s} | final bias | mean bias, 2nd half | test return (mean of seeds) | per seed | s per run")
for name in VARIANTS:
    finals = [runs[name][str(s)]["probes"][-1]["bias"] for s in SEEDS]
    halves = [np.mean([r["bias"] for r in runs[name][str(s)]["probes"][len(runs[name][str(s)]["probes"]) // 2:]])
              for s in SEEDS]
    tests = [np.mean(runs[name][str(s)]["test"]) for s in SEEDS]
    seconds = np.mean([runs[name][str(s)]["seconds"] for s in SEEDS])
    print(f"{name:24s} | {np.mean(finals):+10.1f} | {np.mean(halves):+19.1f} | "
          f"{np.mean(tests):8.1f} ± {np.std(tests):5.1f}{'':13s}| "
          f"{', '.join(f'{t:.0f}' for t in tests)} | {seconds:.0f}")

# %% [markdown]
# ## 5. What the runs show
#
# From the full run above (3 seeds per variant, 100 episodes each; the runs took 61-90 s
# each, bias probes and evaluations included, measured while other work shared the two
# cores, so the times say little about the variants' cost):
#
# - **DDPG overestimates, and the overestimation grows.** Every critic starts far above
#   the truth (the untrained +690) and comes down as the policy learns to swing up; DDPG's
#   by about 5 000-7 500 steps (TD3's more slowly, below). DDPG's critic then crosses the
#   truth and keeps climbing above it: its bias is about +2 at 10 000 steps and +23.1 at the end (mean of the seeds'
#   final measurements +16.8, +31.0, +21.4; +15.5 averaged over the second half). Against
#   a true discounted return of about -100 from these start states, that is a critic
#   about a fifth too optimistic about its own policy.
# - **Clipped double-Q removes it.** With the smaller of two target estimates, the final
#   bias is +1.4 (per seed -5.7, +7.4, +2.5; +1.9 over the second half). The one spike,
#   near 17 000 steps, is a single seed whose true return dipped for a moment (the dashed
#   line in its panel) while its estimate did not.
# - **Target smoothing and the delay push the bias below zero.** With smoothing the
#   critic underrates its policy by about 12-15 (final -12.2, second half -15.1); with the
#   delay as well (TD3) the final bias is -17.0, though only -2.6 averaged over the second
#   half: its underestimate is largest at the end. TD3's critic also comes down more slowly
#   (it is still about +28 at 10 000 steps), because its actor and targets move half as
#   often: its evaluation returns lag behind the others' for the first 10 000 steps
#   (-1410 at 2 000 steps against -610 to -970 for the others).
# - **On Pendulum the returns barely differ.** The final test returns are -139.7 ± 10.6
#   (DDPG), -132.7 ± 16.4, -127.2 ± 11.7 and -127.7 ± 14.8 (TD3): all three TD3 stages
#   score a little better than DDPG, but by less than the spread of three seeds. Pendulum
#   is easy enough that a critic 20 % too optimistic still leads to a good policy. The
#   TD3 paper measured the bias on MuJoCo tasks (Hopper and Walker2d), where DDPG's
#   estimate rose well above the truth, and found TD3 ahead of DDPG there; notebook 11
#   makes the same measurement on LunarLander and compares DDPG with TD3 on LunarLander
#   and BipedalWalker.
#
# The DDPG row is the same run as the Pendulum DDPG row of the
# [table across environments](../benchmarks/README.md#across-environments-five-tasks-three-seeds-each)
# (same settings and seeds): its test returns, -127.3, -153.2 and -138.5, match that table to
# the digit.
#
# ## References
#
# - S. Fujimoto, H. van Hoof, D. Meger (2018). *Addressing Function Approximation Error in
#   Actor-Critic Methods.* ICML. (TD3.)
# - T. Lillicrap et al. (2015). *Continuous control with deep reinforcement learning.*
#   arXiv:1509.02971. (DDPG.)
# - H. van Hasselt (2010). *Double Q-learning.* NeurIPS. (The idea behind clipped double-Q.)
