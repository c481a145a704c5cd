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
# In `ddpg_tf` TD3 is `TD3Agent` (`ddpg_tf/algorithms/td3.py`), a `DDPGAgent` that overrides only
# the hooks its changes touch: `target_actions` (smoothing), `target_q` (the smaller of two target
# critics), `critic_loss` (both critics regress), `update_target_networks` (the second target
# critic follows its critic) and `train_step` (the delay). Each change is an option that can be switched on alone:
# `twin_critics=True`, `target_policy_noise=0.2` ($\tilde\sigma$, with `target_noise_clip=0.5`,
# $c$, both as fractions of the action half-range $h$), `policy_delay=2`. With all three off the agent is
# the tutorial's DDPG, to the last digit. `make_agent(env, **options)` picks the class from the
# options; the runs below use the fast twins (`fast=True`, `ddpg_tf/fast/`), which give the same numbers faster.
#
# This notebook first **measures** the bias of DDPG's critic during training, then adds
# the three changes one at a time and measures again.

# %%
import ddpg_tf  # first: importing it hides TensorFlow's start-up log lines
import time

import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np

from ddpg_tf import DDPGAgent, make_agent, test_agent, train
from ddpg_tf.analysis.bias import BiasProbe, estimate_and_return, replayed_states_bias
from ddpg_tf.course import budget, is_quick

print("quick mode" if is_quick() else "full mode")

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
# ($\gamma^{1000}$ is about $4 \cdot 10^{-5}$: what comes after is negligible). `ddpg_tf.analysis.bias` does
# exactly this (`estimate_and_return`), and `BiasProbe` repeats it every few episodes of
# training. Here it is on an untrained agent, whose critic knows nothing yet:

# %%
untrained = DDPGAgent.from_env(gym.make("Pendulum-v1"), seed=0)
probe = estimate_and_return(untrained, "Pendulum-v1", seeds=range(60_000, 60_005), horizon=budget(1000, 50))
print("critic estimates:", np.round(probe["estimates"], 2))
print("true returns:    ", np.round(probe["returns"], 1))
print(f"bias (mean estimate - mean return): {probe['bias']:.1f}")

# %% [markdown]
# The untrained critic says about 0 at every start state, while the untrained policy
# loses several hundred of discounted reward from them: a large positive bias. That is not
# overestimation learned from anything, only a critic that has learned nothing yet; every
# agent starts there. What matters is where the bias settles once the critic has learned,
# and that is what the runs below follow.

# %% [markdown]
# ### The paper's measurement
#
# Fujimoto et al. measure the bias a little differently, and three of their choices matter
# for TD3:
#
# - **The smaller of two critics.** TD3's Bellman target takes the smaller of its two
#   target critics' estimates, so beside critic 1's $Q_1(s, \mu(s))$ the probe reports the
#   smaller of the two *online* critics at the *online* actor's action,
#   $\min(Q_1, Q_2)(s, \mu(s))$ (`twin_min_estimate`, and `twin_min_bias` against the truth).
#   That is what the agent believes of its policy now; the target asks the same question
#   of the target networks, which trail these by $\tau$. For DDPG both are the one critic.
# - **States from the replay buffer, not only start states.** The states the critic learns
#   from are the ones the policy visits; a pendulum hanging at rest is only where episodes
#   begin. `replayed_states_bias` starts a rollout at each of a batch of replayed states
#   (Pendulum's state can be set from its observation, and its physics steps a whole batch
#   at once in numpy; Box2D's cannot, so notebook 11 uses start states).
# - **Many states.** The paper averages the estimate over 1 000 replayed states. The probes
#   during training below use 50, cheap enough to repeat every 10 episodes; at the end of
#   each run a probe at the paper's 1 000 states gives the final bias. Each bias comes with
#   its standard error over the states, $\mathrm{sd}_i(Q_i - G_i)/\sqrt{n}$ for estimates
#   $Q_i$ and returns $G_i$ at $n$ states: how far another draw of as many states could
#   move it. It says nothing about another training seed; the seeds' own spread does that.
# - **Many rollouts.** The paper averages the true return over many episodes. Pendulum's
#   dynamics are deterministic, so one noise-free rollout per state is exact; LunarLander's
#   engines scatter at random, and there `rollouts=` averages several.

# %% [markdown]
# One more effect is TD3's own. With **target smoothing**, the target's action is
# $\mu'(s')$ plus clipped noise, so the critic learns the value of a *noisier* policy than
# the one that acts. A noisier policy collects less, and part of any underestimate is
# therefore built in. To separate it, the probe also rolls out that smoothed policy, with
# the noise on every action including the first (`smoothed=True`): `smoothed_return`, and
# `smoothing_gap` = noise-free return minus smoothed return, the part of the underestimate
# smoothing makes by construction. The critics are asked about the same perturbed first
# actions those rollouts took (`smoothed_estimates`), so `smoothed_bias` compares an
# estimate and a return of the same actions.

# %% [markdown]
# ## 2. Six agents, three seeds each
#
# From plain DDPG to TD3 one change at a time (DDPG, + clipped double-Q, + target
# smoothing, + delayed updates = TD3), and each of the three changes **alone** on top of
# DDPG (clipped double-Q alone is the first step of the chain). Everything else is the
# tutorial's default. Each run trains for 100 episodes (20 000 steps, as in `benchmarks/`)
# with 50 gradient steps every 50 environment steps (the same number of updates as the
# tutorial's one per step, cheaper to run). Every 10 episodes `BiasProbe` measures the bias
# from 5 fixed start states and from 50 states drawn from the replay buffer (for the
# agents with smoothing, also the smoothed policy's return, 4 rollouts per start state),
# and `train(eval_every=10)` runs 5 noise-free evaluation episodes. At the end, 10
# noise-free test episodes from start states the run never saw, and the final probe at
# 1 000 replayed states.

# %%
VARIANTS = {
    "DDPG": {},
    "+ clipped double-Q": {"twin_critics": True},
    "+ target smoothing": {"twin_critics": True, "target_policy_noise": 0.2},
    "+ delayed updates (TD3)": {"twin_critics": True, "target_policy_noise": 0.2, "policy_delay": 2},
    "smoothing alone": {"target_policy_noise": 0.2},
    "delay alone": {"policy_delay": 2},
}
CHAIN = list(VARIANTS)[:4]  # the cumulative path from DDPG to TD3
ALONE = ["+ clipped double-Q", "smoothing alone", "delay alone"]  # each change alone on DDPG
# quick mode (tests): DDPG and TD3, whose runs take every path of the cells below (twins, smoothing, delay)
VARIANTS = budget(VARIANTS, {name: VARIANTS[name] for name in ("DDPG", "+ delayed updates (TD3)")})
SEEDS = budget([0, 1, 2], [0])
EPISODES = budget(100, 1)
SETTINGS = {"episodes": EPISODES, "update_every": 50, "probe_every": budget(10, 1),
            "probe_seeds": list(range(60_000, 60_000 + budget(5, 2))), "probe_horizon": budget(1000, 50),
            "replayed": budget(50, 4), "rollouts": budget(4, 2), "eval_every": budget(10, 1),
            "eval_episodes": budget(5, 1), "test_episodes": budget(10, 2), "final_states": budget(1000, 8)}


def run_variant(name, seed):
    env = gym.make("Pendulum-v1")
    agent = make_agent(env, fast=True, seed=seed, **VARIANTS[name])
    smoothed = agent.config.target_policy_noise > 0
    probe = BiasProbe(agent, "Pendulum-v1", every=SETTINGS["probe_every"], seeds=SETTINGS["probe_seeds"],
                      horizon=SETTINGS["probe_horizon"], replayed=SETTINGS["replayed"],
                      rollouts=SETTINGS["rollouts"] if smoothed else 1, smoothed=smoothed)
    start = time.perf_counter()
    history = train(agent, env, EPISODES, seed=seed, update_every=SETTINGS["update_every"], verbose=False,
                    eval_every=SETTINGS["eval_every"], eval_episodes=SETTINGS["eval_episodes"], callbacks=[probe])
    seconds = time.perf_counter() - start
    tests = test_agent(agent, env, SETTINGS["test_episodes"], seed=10_000 + seed, verbose=False)
    # the final bias at the paper's scale: states drawn from the buffer by a generator of their own
    states = agent.buffer.uniform_sample(SETTINGS["final_states"], rng=np.random.default_rng([seed, 8])).states
    final = replayed_states_bias(agent, "Pendulum-v1", states, SETTINGS["probe_horizon"], smoothed=smoothed)
    return {"rewards": list(history), "evaluations": history.evaluations, "probes": probe.records,
            "final": final, "test": tests, "seconds": seconds}


runs = {name: {} for name in VARIANTS}
start = time.perf_counter()
for name in VARIANTS:
    for seed in SEEDS:
        run = runs[name][seed] = run_variant(name, seed)
        print(f"{name:24s} seed {seed}: test mean {np.mean(run['test']):7.1f}, final bias at "
              f"{SETTINGS['final_states']} replayed states {run['final']['twin_min_bias']:+6.1f} "
              f"± {run['final']['twin_min_bias_se']:.1f} (se), training {run['seconds']:.0f} s", flush=True)
print(f"all {len(VARIANTS) * len(SEEDS)} runs: {time.perf_counter() - start:.0f} s "
      "(training, evaluations, probes, tests and final probes together)")

# %% [markdown]
# ## 3. Estimate against truth, at replayed states
#
# Each panel is one agent: at 50 states drawn from its replay buffer, the smaller of the
# online twins' estimates (solid), critic 1's where there are two (dotted), and the true
# discounted return of the noise-free policy from the same states (dashed); for the agents
# with smoothing, also the smoothed policy's return (dash-dot). Mean over seeds, the range
# of the seeds shaded for the estimate and the true return.

# %%
def series(name, key, where="replayed"):
    """One field of every probe, a row per seed, at replayed states or at the start states."""
    def field(record):
        return (record["replayed"] if where == "replayed" else record)[key]

    per_seed = [[field(record) for record in runs[name][seed]["probes"]] for seed in SEEDS]
    steps = [record["steps"] for record in runs[name][SEEDS[0]]["probes"]]
    return np.array(steps) / 1000, np.array(per_seed)


ESTIMATE = {"replayed": "twin_min_estimates", "start": "twin_min_estimates"}  # min of the online twins, per state
Q1 = {"replayed": "estimates", "start": "estimates"}  # critic 1, per state


def mean_field(name, key, where="replayed"):
    """A per-state field averaged over the states of each probe, a row per seed."""
    steps, values = series(name, key, where)
    return steps, np.array([[np.mean(v) for v in row] for row in values])


figure, axes = plt.subplots(2, 3, figsize=(13, 7), sharey=True)
for ax, name in zip(axes.flat, VARIANTS):
    curves = [(ESTIMATE["replayed"], "-", "estimate: min(Q1, Q2)(s, μ(s)), online"), ("returns", "--", "true return")]
    if VARIANTS[name].get("twin_critics"):
        curves.append((Q1["replayed"], ":", "critic 1's estimate Q1(s, μ(s))"))
    if "smoothed_returns" in runs[name][SEEDS[0]]["probes"][0]["replayed"]:
        curves.append(("smoothed_returns", "-.", "smoothed policy's return"))
    for key, style, label in curves:
        steps, values = mean_field(name, key)
        line, = ax.plot(steps, values.mean(axis=0), style, label=label)
        if style in ("-", "--"):
            ax.fill_between(steps, values.min(axis=0), values.max(axis=0), alpha=0.2, color=line.get_color())
    ax.set_title(name, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
for ax in axes[1]:
    ax.set_xlabel("environment steps (thousands)")
for ax in axes[:, 0]:
    ax.set_ylabel("discounted return from replayed states")
figure.suptitle(f"Pendulum-v1: the critic's estimate against the policy's real return, "
                f"mean (range shaded) over {len(SEEDS)} seeds", fontsize=11)
figure.tight_layout()
plt.show()

# %% [markdown]
# ## 4. The bias, all six agents on one axis
#
# Estimate (the smaller online twin) minus true return. The cumulative path from DDPG to TD3
# in solid lines, each change alone on DDPG dashed (clipped double-Q alone is both). The
# first panel is the whole run at replayed states. Its first probes take most of its
# height: the first comes after 2 000 trained steps, when the critics' estimates are
# already near the values they keep later but the policy still loses several hundred from
# the replayed states (section 3's panels), so the gap there is the poor policy's low
# return. The other two panels zoom in on the second half of training, at replayed states
# and at the 5 start states. Each thick line is the mean of the seeds, each thin line of its
# colour one seed; the table below gives the seeds' own final values at replayed states.

# %%
COLOURS = dict(zip(VARIANTS, plt.cm.tab10.colors))
STYLES = {name: "-" if name in CHAIN else "--" for name in VARIANTS}


def bias(name, where):
    steps, estimates = mean_field(name, ESTIMATE[where], where)
    _, returns = mean_field(name, "returns", where)
    return steps, estimates - returns


figure, axes = plt.subplots(1, 3, figsize=(15, 4.2))
for ax, where, zoom in zip(axes, ("replayed", "replayed", "start"), (False, True, True)):
    late_values = []
    for name in VARIANTS:
        steps, values = bias(name, where)
        ax.plot(steps, values.mean(axis=0), STYLES[name], color=COLOURS[name], linewidth=1.8, label=name)
        for row in values:  # each seed, thin
            ax.plot(steps, row, STYLES[name], color=COLOURS[name], linewidth=0.6, alpha=0.45)
        late_values.append(values[:, steps >= steps.max() / 2])
    if zoom:
        ax.set_xlim(steps.max() / 2, steps.max())
        low, high = min(v.min() for v in late_values), max(v.max() for v in late_values)
        ax.set_ylim(low - 5, high + 5)
    ax.axhline(0, color="black", linewidth=0.8)
    ax.set_xlabel("environment steps (thousands)")
    ax.set_ylabel("bias: estimate - true return")
    ax.set_title(f"{'replayed states' if where == 'replayed' else 'start states'}, "
                 f"{'second half, zoomed' if zoom else 'whole run'}", fontsize=10)
    ax.grid(alpha=0.3)
axes[0].legend(fontsize=8)
figure.suptitle(f"Critic bias during training on Pendulum-v1: mean over {len(SEEDS)} seeds (thick), "
                f"each seed (thin); 50 replayed or 5 start states per probe", fontsize=11)
figure.tight_layout()
plt.show()

# %% [markdown]
# The numbers behind the plot, per agent: the bias at the last probe and averaged over the
# probes of the second half of training, at replayed states (the smaller online twin, and
# critic 1) and at start states; each the mean over the seeds with the sample std over the
# seeds, and for the last probe at replayed states the seeds' own values.

# %%
def late_mean(values, steps):
    return values[:, steps >= steps.max() / 2].mean(axis=1)


def q1_bias(name, where):
    steps, estimates = mean_field(name, Q1[where], where)
    return steps, estimates - mean_field(name, "returns", where)[1]


def mean_sd(values):
    """Mean over seeds ± sample std over seeds (ddof=1), as text."""
    return f"{np.mean(values):+6.1f} ± {np.std(values, ddof=1):4.1f}" if len(values) > 1 else f"{values[0]:+6.1f} (1 seed)"


print("bias at probes of 50 replayed / 5 start states: mean over seeds ± sample std over seeds")
print(f"{'agent':24s} | {'replayed: last probe':>20s} | {'2nd half':>13s} | {'critic 1, 2nd half':>18s} | "
      f"{'start: last probe':>17s} | {'2nd half':>13s} | replayed last probe, per seed")
for name in VARIANTS:
    steps, replayed = bias(name, "replayed")
    _, start_states = bias(name, "start")
    _, first_critic = q1_bias(name, "replayed")
    print(f"{name:24s} | {mean_sd(replayed[:, -1]):>20s} | {mean_sd(late_mean(replayed, steps)):>13s} | "
          f"{mean_sd(late_mean(first_critic, steps)):>18s} | {mean_sd(start_states[:, -1]):>17s} | "
          f"{mean_sd(late_mean(start_states, steps)):>13s} | {', '.join(f'{v:+.1f}' for v in replayed[:, -1])}")

# %% [markdown]
# ### The final bias at the paper's scale
#
# After the last episode each trained agent is probed once more, at 1 000 states drawn from
# its replay buffer as the TD3 paper does. Each point below is one seed, its bar two
# standard errors over the states either side: the bar is what the probe's sampling of
# states leaves open, the scatter of a colour's points what the training seed does.

# %%
figure, ax = plt.subplots(figsize=(9, 4.2))
for position, name in enumerate(VARIANTS):
    finals = [runs[name][seed]["final"] for seed in SEEDS]
    offsets = np.linspace(-0.15, 0.15, len(SEEDS)) if len(SEEDS) > 1 else [0.0]
    ax.errorbar(position + np.asarray(offsets), [f["twin_min_bias"] for f in finals],
                yerr=[2 * f["twin_min_bias_se"] for f in finals], fmt="o", color=COLOURS[name], capsize=3)
ax.axhline(0, color="black", linewidth=0.8)
ax.set_xticks(range(len(VARIANTS)), [n.replace(" (TD3)", "\n(TD3)") for n in VARIANTS], fontsize=8)
ax.set_ylabel("final bias: min(Q1, Q2)(s, μ(s)) - true return")
ax.set_title(f"Pendulum-v1, final bias at {SETTINGS['final_states']} replayed states: "
             "each seed, ± 2 standard errors over the states", fontsize=10)
ax.grid(alpha=0.3, axis="y")
figure.tight_layout()
plt.show()

# %%
print(f"final probe: {SETTINGS['final_states']} replayed states per run; per seed the bias ± its standard error "
      "over the states; the last column the mean over seeds ± sample std over seeds")
for name in VARIANTS:
    finals = [runs[name][seed]["final"] for seed in SEEDS]
    for key, label in (("twin_min_bias", "min of twins"), ("bias", "critic 1"), ("smoothed_bias", "smoothed")):
        if key not in finals[0] or (key == "bias" and not VARIANTS[name].get("twin_critics")):
            continue
        per_seed = ", ".join(f"{f[key]:+6.1f} ± {f[key + '_se']:.1f}" for f in finals)
        print(f"{name:24s} | {label:12s} | {per_seed} | {mean_sd([f[key] for f in finals])}")

# %% [markdown]
# ## 5. How much of the underestimate smoothing builds in
#
# For the three agents with target smoothing: the true return of the noise-free policy,
# the return of the smoothed policy whose value the target teaches, and their gap; the bias
# measured against the noise-free policy (as above), and the bias of the smoothed rollouts:
# the smaller twin at the perturbed first actions those rollouts took, against their
# return. Second half of training, at replayed states and at start states: the means over
# the probes of each seed, then the mean over seeds ± sample std over seeds.

# %%
print(f"{'agent':24s} | states   | true return | smoothed return |           gap |          bias | "
      "bias of the smoothed rollouts")
for name in [n for n in VARIANTS if VARIANTS[n].get("target_policy_noise")]:
    for where in ("replayed", "start"):
        steps, returns = mean_field(name, "returns", where)
        late = {key: late_mean(mean_field(name, key, where)[1], steps)
                for key in ("returns", "smoothed_returns", ESTIMATE[where], "smoothed_estimates")}
        true, noisy = late["returns"], late["smoothed_returns"]
        print(f"{name:24s} | {where:8s} | {true.mean():11.1f} | {noisy.mean():15.1f} | {mean_sd(true - noisy):>13s} | "
              f"{mean_sd(late[ESTIMATE[where]] - true):>13s} | {mean_sd(late['smoothed_estimates'] - noisy)}")

# %% [markdown]
# ## 6. What each agent scores
#
# The noise-free evaluation returns during training (`train(eval_every=10)`), and the 10
# test episodes at the end.

# %%
figure, ax = plt.subplots(figsize=(8, 4.2))
for name in VARIANTS:
    per_seed = np.array([[r["mean"] for r in runs[name][seed]["evaluations"]] for seed in SEEDS])
    at = [r["steps"] / 1000 for r in runs[name][SEEDS[0]]["evaluations"]]
    ax.plot(at, per_seed.mean(axis=0), STYLES[name], marker="o", markersize=3, color=COLOURS[name], label=name)
    for row in per_seed:  # each seed, thin
        ax.plot(at, row, STYLES[name], color=COLOURS[name], linewidth=0.6, alpha=0.4)
ax.set_xlabel("environment steps (thousands)")
ax.set_ylabel("noise-free evaluation return")
ax.set_title(f"Evaluation returns on Pendulum-v1: mean over {len(SEEDS)} seeds (marked), each seed (thin)")
ax.legend(fontsize=8)
ax.grid(alpha=0.3)
figure.tight_layout()
plt.show()

# %%
print(f"{'agent':24s} | test return: mean of the seeds' means ± sample std over seeds | per seed | s per run")
for name in VARIANTS:
    tests = [np.mean(runs[name][seed]["test"]) for seed in SEEDS]
    spread = f"{np.std(tests, ddof=1):5.1f}" if len(tests) > 1 else "  one seed"
    seconds = [runs[name][seed]["seconds"] for seed in SEEDS]
    print(f"{name:24s} | {np.mean(tests):8.1f} ± {spread}{'':41s} | "
          f"{', '.join(f'{t:.1f}' for t in tests)} | {min(seconds):.0f}-{max(seconds):.0f}")

# %% [markdown]
# ## 7. What the runs show
#
# From the full run above: 3 seeds per agent, 100 episodes each, on this machine's CPU, one
# thread, beside a Stable-Baselines3 run on the other core (the first table gives each run's
# training time). "Second half" is the mean over the probes of the second half of training;
# ± is the sample std over the three seeds, and a range is the three seeds' own values. With
# three seeds, a difference between agents whose per-seed values overlap is not established.
# The final probe's standard errors over its 1 000 states are at most 0.6 (section 4): the
# sampling of states is not what limits these comparisons, the seeds are.
#
# ### DDPG overestimates
#
# At the paper's scale DDPG's critic ends above the true return of its own policy on every
# seed, +9.4 to +19.7, each many standard errors from zero. At the first probe every critic is
# far above the truth because its policy is still poor (section 4); the gap closes as the
# policy learns to swing up and its true return rises to meet the estimate, and DDPG's
# estimate then stays above it, at the start states too.

# %% [markdown]
# ### Clipped double-Q brings the bias near zero
#
# Clipped double-Q alone ends at +0.3 to +7.0 at the paper's scale, every seed below DDPG's
# lowest: here three seeds do separate it from DDPG, though not by how much. Taking the
# smaller twin at measurement time matters little (critic 1's own final bias is within a
# point of the twins' minimum, in the same table); what lowers the estimate is training both
# critics on the smaller twin's targets.

# %% [markdown]
# ### Smoothing alone and the delay alone stay in DDPG's range
#
# Their final biases, +6.9 to +12.7 and +1.4 to +18.7, overlap DDPG's: three seeds do not
# separate either from it. The delay alone spreads widest, one seed near zero and one as
# high as DDPG's highest. Delaying the actor also slows early learning: the two agents with
# the delay are the last to leave the lowest evaluation returns (section 6).

# %% [markdown]
# ### With double-Q and smoothing the bias turns negative, partly by construction
#
# Double-Q with smoothing ends below the truth on every seed (−4.4 to −2.8). Part of that is
# built in: the smoothed policy collects less than the noise-free one (the gap in section
# 5), and measured against the smoothed rollouts, the critics asked about the same perturbed
# actions, the final bias is closer to zero (−3.2 to −0.6), though below it on every seed.
# With the delay as well (TD3) the seeds straddle zero (−5.6 to +1.4). At the start states
# TD3's line falls through the whole second half (the right panel of section 4), from a
# second-half mean of +2.0 to −16.7 at the last probe: a bias still moving when the budget
# ends.

# %% [markdown]
# ### Where the bias is measured
#
# A hanging pendulum (the start states, true return about −104) and the mostly upright
# replayed states give biases of different size, and neither is always the smaller. Over the
# second half (section 4's table) the start states give the lower bias for the two double-Q
# agents without the delay and for smoothing alone, the higher for the delay alone (one
# seed's spike), and about the same for DDPG (+11.9 against +13.0). For double-Q alone the
# sign differs. The paper's measure, at replayed states, follows the states the critic
# learns from; the choice of states changes the size of the bias, and can change its sign.

# %% [markdown]
# ### What each agent scores
#
# **On Pendulum the returns barely differ.** The test returns' means lie between −136.3
# (clipped double-Q) and −124.7 (DDPG), the sample std over seeds from 10.1 to 21.7: no agent
# differs from DDPG by more than the spread of three seeds. Pendulum is easy enough that a
# critic a few points too optimistic still leads to a good policy. The TD3 paper measured
# the bias on MuJoCo tasks, where DDPG's estimate rose far above the truth; notebook 11
# measures it on LunarLander and compares DDPG with TD3 on LunarLander and BipedalWalker.

# %% [markdown]
# These runs were made on the 2-core AMD EPYC, one thread each; an earlier run of this
# notebook on the same CPU, alone on both cores, gave other digits (this run replaces it). The
# Pendulum rows of the
# [table across environments](../benchmarks/README.md#across-environments-five-tasks-three-seeds-each)
# were made on another CPU, so the same seeds give other digits there (README, "Which digits
# you will see").
#
# ## References
#
# - S. Fujimoto, H. van Hoof, D. Meger (2018). *Addressing Function Approximation Error in
#   Actor-Critic Methods.* ICML. (TD3.)
# - T. Lillicrap et al. (2015). *Continuous control with deep reinforcement learning.*
#   arXiv:1509.02971. (DDPG.)
# - H. van Hasselt (2010). *Double Q-learning.* NeurIPS. (The idea behind clipped double-Q.)
