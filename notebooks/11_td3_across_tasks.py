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
# # 11 · DDPG against TD3 on harder tasks
#
# Notebook 10 measured the critic's bias on Pendulum: DDPG's critic ended
# [+15.9](10_td3_overestimation.ipynb) above the true discounted return of its own policy at
# states from its replay buffer (the mean of three seeds); clipped double-Q brought that near
# zero, and with all three of TD3's changes the seeds straddled zero. The test returns hardly
# moved, because Pendulum is easy. This notebook asks three questions where the tasks
# are harder:
#
# - **How large is DDPG's bias on LunarLander** (the continuous version, `continuous=True`),
#   and does TD3 remove it there too? Sections 1 and 2.
# - **Does TD3 score better** than DDPG on Pendulum, LunarLander and BipedalWalker, at this
#   package's budgets (sections 3 and 4) and at the zoo's own settings and budgets (sections
#   5 and 6), and how far can three seeds a side tell?
# - **What did the zoo's DDPG run have** that ours does not, when Stable-Baselines3's own
#   DDPG is run beside it? Section 7; the last section draws the chapter's conclusion.
#
# **Terms used below** (from the notebooks before): the *bias* at a start state $s_0$ is the
# critic's estimate $Q(s_0, \mu(s_0))$ minus the discounted return $\sum_t \gamma^t r_t$ that the
# noise-free policy actually collects from $s_0$. An *evaluation* is a handful of episodes
# run without exploration noise during training, on an environment of its own; a *test* is
# the same after training, from start states the run never saw.

# %% [markdown]
# ## Where the runs come from
#
# The runs of sections 1 to 4 take minutes each, so they are the ones the README's results
# table reports: `benchmarks/environments.py` trained them, and wrote everything they
# measured into `benchmarks/results/environments.json`. Each run records, besides its training
# returns and its final test episodes, a bias probe (`ddpg_tf.analysis.bias.BiasProbe`: a few fixed
# start states, every 10 training episodes) and an evaluation (5 noise-free episodes every 20
# training episodes). Neither changes the training run, and their time is kept apart from the
# training time. This notebook reads those records; to make them again (same seeds, same
# numbers):
#
# ```
# python benchmarks/environments.py --envs LunarLander-v3 --algorithms DDPG TD3 --redo
# python benchmarks/environments.py --envs BipedalWalker-v3 --algorithms TD3
# ```

# %%
import ddpg_tf  # first: importing it hides TensorFlow's start-up log lines
import json
from pathlib import Path

import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np

from ddpg_tf.course import on_step_grid

RESULTS_PATH = Path("..") / "benchmarks" / "results" / "environments.json"
if not RESULTS_PATH.is_file():
    raise FileNotFoundError(f"{RESULTS_PATH} is missing: run benchmarks/environments.py first (see above)")
results = json.loads(RESULTS_PATH.read_text())
runs = results["runs"]


def runs_of(env_id, algorithm):
    found = [r for r in runs if r["env"] == env_id and r.get("algorithm", "DDPG") == algorithm]
    return sorted(found, key=lambda r: r["seed"])


print("machine:", results["machine"])
print("gradient steps per call:", results["settings"]["update_every"], "| batch:", results["settings"]["batch_size"])
print("measured during each run:", results["settings"]["measure"])
for env_id in ("Pendulum-v1", "LunarLander-v3", "BipedalWalker-v3"):
    setting = results["settings"]["per_env"][env_id]
    print(f"\n{env_id}: {setting['steps']:,} steps per run; {setting['why']}")
    for algorithm in ("DDPG", "TD3"):
        mine = runs_of(env_id, algorithm)
        if not mine:
            print(f"  {algorithm}: not run yet (see the commands above)")
            continue
        seconds = [r["train_seconds"] for r in mine]
        measured = "with" if all(r.get("probes") for r in mine) else "without"
        print(f"  {algorithm}: seeds {[r['seed'] for r in mine]}, training {np.mean(seconds):.0f} s per run "
              f"({min(seconds):.0f}-{max(seconds):.0f}), {measured} bias probes and evaluations")

# %% [markdown]
# TD3 here is `ddpg_tf`'s DDPG agent with its three changes switched on, as the TD3 paper
# sets them: `twin_critics=True`, `target_policy_noise=0.2`, `target_noise_clip=0.5`,
# `policy_delay=2`. Everything else (networks, learning rates, exploration noise, warm-up)
# is the same as DDPG's for each task.

# %%
print(json.dumps(results["settings"]["algorithms"], indent=1))

# %% [markdown]
# ## 1. The bias on LunarLander
#
# Runs do not take the same number of steps per episode (a lander that crashes ends its
# episode early, one that hovers uses all 1000 steps), so each seed's probes are
# interpolated onto a common grid of environment steps before taking the mean and range
# over seeds.

# %%
LANDER = "LunarLander-v3"
GRID = np.arange(0, results["settings"]["per_env"][LANDER]["steps"] + 1, 2_500)
WARMUP = results["settings"]["per_env"][LANDER]["warmup_steps"]


def across_seeds(env_id, algorithm, records_key, field):
    values = np.array([on_step_grid(r[records_key], field, GRID) for r in runs_of(env_id, algorithm)])
    covered = ~np.isnan(values).any(axis=0)  # grid points every seed reached
    return GRID[covered] / 1000, values[:, covered]


figure, axes = plt.subplots(1, 2, figsize=(11, 3.8), sharey=True)
for ax, algorithm in zip(axes, ("DDPG", "TD3")):
    for field, style, label in (("estimate", "-", "critic's estimate"), ("return", "--", "true return")):
        steps, values = across_seeds(LANDER, algorithm, "probes", field)
        ax.plot(steps, values.mean(axis=0), style, label=label)
        ax.fill_between(steps, values.min(axis=0), values.max(axis=0), alpha=0.2)
    ax.set_title(f"{algorithm}, {len(runs_of(LANDER, algorithm))} seeds", fontsize=10)
    ax.set_xlabel("environment steps (thousands)")
    ax.grid(alpha=0.3)
axes[0].set_ylabel("discounted return from 5 start states")
axes[0].legend(fontsize=8)
figure.suptitle("LunarLander-v3 (continuous): Q(s0, mu(s0)) against the policy's real return "
                "(mean and range over seeds)", fontsize=11)
figure.tight_layout()
plt.show()

# %% [markdown]
# The bias itself, estimate minus truth, for both algorithms on one axis:

# %%
figure, ax = plt.subplots(figsize=(7.5, 4))
for algorithm in ("DDPG", "TD3"):
    steps, estimates = across_seeds(LANDER, algorithm, "probes", "estimate")
    _, returns = across_seeds(LANDER, algorithm, "probes", "return")
    bias = estimates - returns
    ax.plot(steps, bias.mean(axis=0), label=algorithm)
    ax.fill_between(steps, bias.min(axis=0), bias.max(axis=0), alpha=0.2)
ax.axhline(0, color="black", linewidth=0.8)
ax.axvline(WARMUP / 1000, color="grey", linestyle=":", label="end of the random warm-up")
ax.set_xlabel("environment steps (thousands)")
ax.set_ylabel("bias: estimate - true return")
ax.set_title("Critic bias on LunarLander-v3 (mean and range over seeds)")
ax.legend()
ax.grid(alpha=0.3)
figure.tight_layout()
plt.show()

# %% [markdown]
# Per seed: the bias at the last probe and averaged over the second half of training, with
# the true return it is measured against.

# %%
print(f"{'algorithm':9s} | seed | peak bias after the warm-up | final bias | mean bias, 2nd half | final true return | "
      "final estimate | ratio")
for algorithm in ("DDPG", "TD3"):
    finals, lates = [], []
    for run in runs_of(LANDER, algorithm):
        probes = run["probes"]
        late = [p["bias"] for p in probes if p["steps"] >= run["steps"] / 2]
        peak = max(p["bias"] for p in probes if p["steps"] > WARMUP)
        finals.append(probes[-1]["bias"])
        lates.append(np.mean(late))
        print(f"{algorithm:9s} | {run['seed']:4d} | {peak:+26.1f} | {probes[-1]['bias']:+10.1f} | {np.mean(late):+19.1f} | "
              f"{probes[-1]['return']:17.1f} | {probes[-1]['estimate']:14.1f} | "
              f"{probes[-1]['estimate'] / probes[-1]['return']:5.2f}")
    print(f"{algorithm:9s} | mean | {'':26s} | {np.mean(finals):+10.1f} | {np.mean(lates):+19.1f} |")

# %% [markdown]
# During the random warm-up the probes measure actors that have only just begun to learn:

# %%
for algorithm in ("DDPG", "TD3"):
    for run in runs_of(LANDER, algorithm):
        early = [p for p in run["probes"] if p["steps"] <= WARMUP]
        print(f"{algorithm} seed {run['seed']}, first {WARMUP:,} steps: true returns "
              f"{min(p['return'] for p in early):+7.1f} to {max(p['return'] for p in early):+6.1f}, "
              f"estimates {min(p['estimate'] for p in early):+6.1f} to {max(p['estimate'] for p in early):+6.1f}")

# %% [markdown]
# **What the bias plots show.** During the random warm-up the critics already learn, and the
# probe runs actors that have barely begun to: their true returns swing from crashes to
# hovering while the estimates stay near zero (printed above). That is the spike at the left.
# After it the two algorithms part:
#
# - **DDPG's critic overrates its policy by more than the policy's value.** On the three
#   seeds its bias ends +51.4 to +69.3 above the truth, after peaks far higher: its final
#   estimates are 2.39 to 3.14 times the discounted return its policy collects from these
#   start states (the table above).
# - **TD3's critic tracks the truth.** Its bias ends within about a dozen points of zero,
#   after excursions that came back down.
#
# On Pendulum the same start-state measurement ended at [+16.0](10_td3_overestimation.ipynb)
# for DDPG (the mean of three seeds), against a value of about −100 (notebook 10): on LunarLander the bias is larger,
# and far larger relative to the value.

# %% [markdown]
# ## 2. What the policies score while they learn
#
# The evaluation returns of the LunarLander runs (noise-free, 5 episodes from the same
# start states each time), mean and range over seeds:

# %%
figure, ax = plt.subplots(figsize=(7.5, 4))
for algorithm in ("DDPG", "TD3"):
    steps, values = across_seeds(LANDER, algorithm, "evaluations", "mean")
    ax.plot(steps, values.mean(axis=0), label=algorithm)
    ax.fill_between(steps, values.min(axis=0), values.max(axis=0), alpha=0.2)
ax.axhline(200, color="grey", linestyle=":", label="200: the task counts as solved")
lowest = min(e["mean"] for algorithm in ("DDPG", "TD3") for r in runs_of(LANDER, algorithm) for e in r["evaluations"])
ax.set_ylim(-600, 320)  # the first evaluations of some seeds go far lower (printed below)
ax.set_xlabel("environment steps (thousands)")
ax.set_ylabel("noise-free evaluation return")
ax.set_title("LunarLander-v3 (continuous): evaluation during training")
ax.legend(fontsize=8)
ax.grid(alpha=0.3)
figure.tight_layout()
plt.show()
print(f"lowest evaluation (one seed, mean of its 5 episodes): {lowest:.0f}")
for algorithm in ("DDPG", "TD3"):
    last = min(run["evaluations"][-1]["steps"] for run in runs_of(LANDER, algorithm))
    print(f"{algorithm}'s curve stops near {last:,} steps, the last evaluation of its seed with the fewest")
for algorithm in ("DDPG", "TD3"):
    for run in runs_of(LANDER, algorithm):
        means = [e["mean"] for e in run["evaluations"]]
        best = int(np.argmax(means))
        solved = next((e for e in run["evaluations"] if e["mean"] >= 200), None)
        first = f"first >= 200 at {solved['steps']:,} steps ({solved['mean']:.1f})" if solved else "never >= 200"
        print(f"{algorithm} seed {run['seed']}: best evaluation {means[best]:6.1f} at "
              f"{run['evaluations'][best]['steps'] / 1000:.0f}k steps, last {means[-1]:6.1f} "
              f"at {run['evaluations'][-1]['steps']:,} of {run['steps']:,} steps, {first}, "
              f"final test {run['test_mean']:6.1f}")

# %% [markdown]
# The two algorithms' evaluations run close together for most of the budget. Late in it,
# DDPG's seed 0 climbs: it is the only seed of either algorithm that evaluates above 200, and
# it tests at 233.2 (printed above; each algorithm's curve stops near the last evaluation of
# its seed with the fewest, since evaluations come every 20 episodes and episodes differ in
# length).
#
# So at this budget DDPG, whose critics overrate most, gave the one policy that lands, and
# TD3 learned more slowly. Two of TD3's changes plausibly slow it, though
# these runs do not measure them apart: its actor takes one step for every two of the
# critic's, and a target built from the smaller of two critics passes optimistic values on
# more cautiously. Three seeds a side cannot rank the two algorithms; section 5 shows why.

# %% [markdown]
# On BipedalWalker, the noise-free evaluation returns of both algorithms (5 episodes every
# 20 training episodes), one line per seed:

# %%
WALKER = "BipedalWalker-v3"
figure, ax = plt.subplots(figsize=(7.5, 4))
for algorithm, color in (("DDPG", "C0"), ("TD3", "C1")):
    for run in runs_of(WALKER, algorithm):
        steps = np.array([e["steps"] for e in run["evaluations"]]) / 1000
        ax.plot(steps, [e["mean"] for e in run["evaluations"]], color=color, alpha=0.8, marker=".",
                label=f"{algorithm}" if run["seed"] == 0 else None)
ax.set_xlabel("environment steps (thousands)")
ax.set_ylabel("evaluation return (5 noise-free episodes)")
ax.set_title("BipedalWalker-v3: evaluations, 3 seeds each")
ax.legend()
ax.grid(alpha=0.3)
figure.tight_layout()
plt.show()
for algorithm in ("DDPG", "TD3"):
    for run in runs_of(WALKER, algorithm):
        means = [e["mean"] for e in run["evaluations"]]
        print(f"{algorithm} seed {run['seed']}: {len(means)} evaluations, from {min(means):7.1f} to {max(means):7.1f}, "
              f"last {means[-1]:7.1f}")

# %% [markdown]
# Neither algorithm learns to walk in 150 000 steps: every evaluation of every seed lies
# between −181 and −71 (the task charges −100 for a fall; a walker that reaches the end scores
# about 300). DDPG's evaluations swing too much from one to the next to call a trend. TD3's
# seed 1 settles on one behaviour early and repeats it: all its evaluations lie within half
# a point of each other. It has many of them because it falls almost at once, so its
# episodes are short and an evaluation every 20 episodes comes often.
#
# The BipedalWalker runs probed their critics too (every 10 training episodes). One line per
# seed, in each algorithm's colour:

# %%
figure, ax = plt.subplots(figsize=(7.5, 4))
for algorithm, color in (("DDPG", "C0"), ("TD3", "C1")):
    for run, style in zip(runs_of(WALKER, algorithm), ("-", "--", ":")):
        steps = np.array([p["steps"] for p in run["probes"]]) / 1000
        ax.plot(steps, [p["bias"] for p in run["probes"]], style, color=color, label=f"{algorithm} seed {run['seed']}")
ax.axhline(0, color="black", linewidth=0.8)
ax.set_xlabel("environment steps (thousands)")
ax.set_ylabel("bias: estimate - true return")
ax.set_title("Critic bias on BipedalWalker-v3, per seed")
ax.legend(fontsize=7, ncol=2)
ax.grid(alpha=0.3)
figure.tight_layout()
plt.show()
for algorithm in ("DDPG", "TD3"):
    for run in runs_of(WALKER, algorithm):
        biases = [p["bias"] for p in run["probes"]]
        late = [p["bias"] for p in run["probes"] if p["steps"] >= run["steps"] / 2]
        print(f"{algorithm} seed {run['seed']}: {len(biases)} probes, final bias {biases[-1]:+7.1f}, "
              f"mean over the second half {np.mean(late):+7.1f}, true return at the end {run['probes'][-1]['return']:+7.1f}")

# %% [markdown]
# DDPG overestimates on BipedalWalker too, though its policies never walk: its critics end
# +36.5 to +49.3 above the true returns, which are small and negative at the end; TD3's end
# within a few points of theirs (the table above). The same pattern as on LunarLander, on a
# task neither algorithm learns at this budget.

# %% [markdown]
# ## 3. DDPG against TD3 across tasks
#
# The final test: 10 noise-free episodes per seed, from start states no run trained on,
# beside the figures rl-baselines3-zoo publishes for the same algorithm (with its budget,
# larger than ours on LunarLander and BipedalWalker, and its own tuned settings).

# %%
def zoo_figure(env_id, algorithm):
    """rl-baselines3-zoo's published mean ± std (its budget), as benchmarks/environments.py quotes it."""
    settings = results["settings"]
    zoo = settings["per_env"][env_id]["zoo"] if algorithm == "DDPG" else settings["zoo_td3"].get(env_id)
    if zoo is None:
        return "not published"
    steps = f"{zoo['steps'] // 1_000_000}M" if zoo["steps"] >= 1_000_000 else f"{zoo['steps'] // 1000}k"
    return f"{zoo['mean']:g}" + (f" ± {zoo['std']:g}" if zoo["std"] is not None else "") + f" ({steps})"


print(f"{'task':17s} | {'algorithm':9s} | test return, mean ± sample std of the seeds | per seed {'':15s} | budget | "
      "training s/run | rl-zoo")
for env_id in ("Pendulum-v1", "LunarLander-v3", "BipedalWalker-v3"):
    for algorithm in ("DDPG", "TD3"):
        mine = runs_of(env_id, algorithm)
        if not mine:
            continue
        means = np.array([r["test_mean"] for r in mine])
        per_seed = ", ".join(f"{m:.1f}" for m in means)
        budget = f"{results['settings']['per_env'][env_id]['steps'] // 1000}k"
        seconds = np.mean([r["train_seconds"] for r in mine])
        print(f"{env_id:17s} | {algorithm:9s} | {means.mean():8.1f} ± {means.std(ddof=1):5.1f}{'':28s} | "
              f"{per_seed:23s} | {budget:6s} | {seconds:14.0f} | {zoo_figure(env_id, algorithm)}")

# %% [markdown]
# ## 4. What the runs show
#
# From the runs above (three seeds per task and algorithm, at this package's budgets):
#
# - **The bias is real and large on LunarLander.** DDPG's critic ends +51.4 to +69.3 above
#   the true discounted return of its own policy, TD3's within about a dozen points of zero.
#   On Pendulum (notebook 10) DDPG's start-state bias ended at
#   [+16.0](10_td3_overestimation.ipynb); with TD3's three changes the line fell through zero
#   and was still falling at the end ([+2.0](10_td3_overestimation.ipynb) averaged over the
#   second half, [−16.7](10_td3_overestimation.ipynb) at its last probe): a line still moving,
#   not an underestimate TD3 settles on.
# - **No ranking at these budgets.** TD3 tests no higher than DDPG on any of the three tasks
#   (section 3: mean ± sample std of three seeds' test means). Three seeds a side and spreads
#   this wide carry only "TD3 was not better here".
# - **These are not the published budgets and settings.** The zoo's figures come from twice
#   our budget on LunarLander and almost seven times it on BipedalWalker, with the zoo's
#   settings for each task. Section 5 runs those.

# %% [markdown]
# ## 5. At the zoo's budgets and settings
#
# `benchmarks/published_budgets.py` trains DDPG and TD3 with the presets of
# `ddpg_tf.experiments.presets`: rl-baselines3-zoo's published settings for each task (the same for both
# algorithms but for TD3's three changes) at the zoo's step budget, then tests each final
# policy on 100 noise-free episodes. Each finished run is a small file in
# `benchmarks/results/published/`; this section reads them. The zoo's figure is one trained
# agent's mean and standard deviation over its test episodes; each seed here is reported
# the same way, and the seeds together as the mean of their means.

# %%
from ddpg_tf.experiments.presets import preset

PUBLISHED = Path("..") / "benchmarks" / "results" / "published"
everything = [json.loads(path.read_text()) for path in sorted(PUBLISHED.glob("*.json"))]
published = [run for run in everything if not run["train_settings"].get("timeouts_as_terminal")]  # section 7 has the rest
names = sorted({run["preset"] for run in published}, key=lambda name: (name.split("-", 2)[2], name))
print(f"{len(published)} finished runs")
print(f"{'preset':32s} | {'steps':>9s} | per seed: test mean ± std over 100 episodes {'':41s} | seeds: mean ± "
      "sample std of their means | zoo (one agent) | minutes per run")
for name in names:
    mine = sorted((run for run in published if run["preset"] == name), key=lambda run: run["seed"])
    each = "; ".join(f"seed {r['seed']}: {np.mean(r['test_rewards']):6.1f} ± {np.std(r['test_rewards']):5.1f}"
                     for r in mine)
    zoo = preset(name).published
    minutes = ", ".join(f"{r['train_seconds'] / 60:.1f}" for r in mine)
    means = [np.mean(r["test_rewards"]) for r in mine]
    over_seeds = f"{np.mean(means):6.1f} ± {np.std(means, ddof=1):4.1f}" if len(means) > 1 else "one seed"
    print(f"{name:32s} | {mine[0]['train_settings']['max_total_steps']:9,d} | {each:87s} | "
          f"{over_seeds:36s} | {zoo.mean:7.1f} ± {zoo.std:5.1f} | {minutes}")
print("threads per run:", sorted({(run["preset"], run["machine"]["threads"]) for run in published}))
SOLVED = {preset(name).env_id: gym.spec(preset(name).env_id).reward_threshold for name in names}  # None: no line
print("\nTest episodes per seed: median, how many scored the task's solved line (gymnasium's reward_threshold:")
print(", ".join(f"{env_id} {line}" for env_id, line in SOLVED.items() if line is not None) + "; on LunarLander a "
      "landing) or more, how many scored below 0, lowest to highest;")
print("the evaluations (5 episodes each) over the last 100 000 steps, and the lowest after the first evaluation at")
print("the line (the highest, for a run that never reached it)")
for run in published:
    line = SOLVED[preset(run["preset"]).env_id]
    if line is not None:
        tests = np.array(run["test_rewards"])
        evaluations = run["evaluations"]
        late = [e["mean"] for e in evaluations if e["steps"] >= run["train_settings"]["max_total_steps"] - 100_000]
        first = next((i for i, e in enumerate(evaluations) if e["mean"] >= line), None)
        best = max(evaluations, key=lambda e: e["mean"])
        after = (f"lowest after the first at {line} (step {evaluations[first]['steps']:,}): "
                 f"{min(e['mean'] for e in evaluations[first:]):6.1f}" if first is not None else
                 f"none at {line}, the highest {best['mean']:.1f} (step {best['steps']:,})")
        print(f"  {run['preset']} seed {run['seed']}: median {np.median(tests):6.1f}, {int((tests >= line).sum())} of "
              f"{len(tests)} at {line} or more, {int((tests < 0).sum())} below 0, "
              f"{tests.min():6.1f} to {tests.max():5.1f}; last 100 000 steps "
              f"{min(late):5.1f} to {max(late):5.1f}; {after}")

# %%
SEED_STYLES = ("-", "--", ":", "-.", (0, (1, 3)))  # one line style per seed, five seeds told apart
tasks = sorted({name.split("-", 2)[2] for name in names})
figure, axes = plt.subplots(1, len(tasks), figsize=(5.5 * len(tasks), 4.6), squeeze=False)
for ax, task in zip(axes[0], tasks):
    for algorithm, color in (("ddpg", "C0"), ("td3", "C1")):
        mine = sorted((r for r in published if r["preset"] == f"zoo-{algorithm}-{task}"), key=lambda r: r["seed"])
        for run, style in zip(mine, SEED_STYLES):
            steps = np.array([e["steps"] for e in run["evaluations"]]) / 1000
            ax.plot(steps, [e["mean"] for e in run["evaluations"]], linestyle=style, color=color,
                    label=f"{algorithm.upper()} seed {run['seed']}")
        if mine:
            ax.axhline(preset(f"zoo-{algorithm}-{task}").published.mean, color=color, linewidth=0.8, alpha=0.6)
    ax.set_title(f"{task}: evaluations (thin lines: the zoo's figures)", fontsize=10)
    ax.set_xlabel("environment steps (thousands)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.2))
axes[0][0].set_ylabel("evaluation return (5 noise-free episodes)")
figure.tight_layout()
plt.show()

# %% [markdown]
# ### How far a few seeds can rank the two
#
# The field's way to compare algorithms over a few runs is rliable's (Agarwal et al. 2021,
# `ddpg_tf.analysis.comparison`): the interquartile mean (IQM) of the runs' scores, with a 95 %
# stratified-bootstrap interval, and the probability of improvement $P(X > Y)$, the chance
# that a run of X scores above a run of Y, with its interval. Here a run's score is its
# seed's mean test return. A sentence in this course says one algorithm *beats* another
# only where the interval of $P(X > Y)$ lies wholly above 0.5 and each side has at least
# five runs: with fewer, the bootstrap draws from too few runs, and its interval is too
# narrow to trust (three seeds that never overlap give $[1.0, 1.0]$).

# %%
from ddpg_tf.analysis.comparison import iqm, probability_of_improvement, verdict


def seed_means(found):
    return [float(np.mean(run["test_rewards"])) for run in sorted(found, key=lambda run: run["seed"])]


print(f"{'task':22s} | {'DDPG: IQM [95% CI]':24s} | {'TD3: IQM [95% CI]':24s} | {'P(TD3 > DDPG) [95% CI]':22s} | "
      "what it lets one say")
for task in tasks:
    ddpg = seed_means(r for r in published if r["preset"] == f"zoo-ddpg-{task}")
    td3 = seed_means(r for r in published if r["preset"] == f"zoo-td3-{task}")
    improvement = probability_of_improvement(td3, ddpg)
    said = f"{improvement.estimate:.2f} [{improvement.low:.2f}, {improvement.high:.2f}]"  # 0.52 is not 0.5
    print(f"{task:22s} | {str(iqm(ddpg)):24s} | {str(iqm(td3)):24s} | {said:22s} | "
          f"{verdict('TD3', 'DDPG', improvement, (len(td3), len(ddpg)))}")

# %% [markdown]
# **What these runs show.** On Pendulum both algorithms test alike, every seed between
# −139.6 and −136.0, above the zoo's figures. The ± over 100 test episodes is the spread over
# start states, as in the zoo's figure, not over seeds.

# %% [markdown]
# On LunarLander every run learns to land. TD3's five seeds test at 218.3 ± 34.0 (mean ±
# sample std of the seeds' means), level with the zoo's TD3. DDPG's five spread far wider,
# the best of them level with the zoo's DDPG (the table above). DDPG's medians lie far
# above its means: the typical episode lands, and crashes and hovering pull the mean down.
# With five seeds a side, P(TD3 > DDPG) is 0.84 with an interval from 0.52 to 1.00: by the
# course's rule TD3 beats DDPG here, and only just, since the interval's low end barely
# clears one half. What it cannot say: five seeds are five draws of a final test, and a few
# more could move the low end under one half; nor does it say why TD3 wins (section 6 and
# notebook 10 look at that).
# Every run's evaluations also swing widely late in training, so a test at another point
# could reorder single seeds.

# %% [markdown]
# On BipedalWalker TD3 walks on all three seeds (291.3 ± 26.3, beside the zoo's 306.0) and
# DDPG walks on none (−85.5 ± 113.3, against the zoo's 197.5): TD3's lowest seed tests far
# above DDPG's highest. That is the clearest difference in these runs, and still three seeds
# a side: the bootstrap interval $[1.0, 1.0]$ says only that these six runs never overlap,
# not what a fourth seed would do. Walking is learnt and lost: each TD3 seed fell in some
# evaluation after first reaching 300, and each DDPG seed found a gait for an evaluation and
# lost it again (the lines above). DDPG's seed 2 walks from some start states and falls from
# others, hence its wide spread over test episodes.
#
# The minutes per run are in the first table. `benchmarks/README.md` says which runs ran
# alone on two threads, which side by side on one thread each, and which were resumed once
# (a resumed Box2D run is not the uninterrupted run: the physics world is not in a
# checkpoint).

# %% [markdown]
# ## 6. The trained agents' bias, measured as the TD3 paper does
#
# Sections 1 and 2 probed critic 1 from 5 start states with one rollout each. For the runs of
# section 5, `benchmarks/final_bias.py` restores each trained agent from its last checkpoint
# and measures its bias closer to the paper's way (notebook 10 has the details): the smaller
# of TD3's two online critics at the online actor's action (the minimum its Bellman target
# takes, there over the target networks) beside critic 1's, from 20 start states the runs
# never met, against the true return averaged over 10 rollouts per
# state (LunarLander's engines scatter at random); for TD3 also the return of the smoothed
# policy whose value its target teaches. Box2D's states cannot be set from an observation,
# so unlike notebook 10 there are no replayed states.

# %%
from ddpg_tf.analysis.bias import mean_and_standard_error

FINAL_BIAS = Path("..") / "benchmarks" / "results" / "published_bias"
final_bias = [json.loads(path.read_text()) for path in sorted(FINAL_BIAS.glob("*.json"))]


def standard_error(record, key):
    """The bias's standard error over the probe's start states: sample std of estimate - return / sqrt(n)."""
    return mean_and_standard_error(np.array(record[key]) - np.array(record["returns"]))[1]


print(f"{'preset':32s} | seed | states x rollouts | twin min | critic 1 | true return | bias (twin min) ± se | "
      "bias (critic 1) | smoothed return | smoothing gap")
for record in final_bias:
    smoothed = (f"{record['smoothed_return']:15.1f} | {record['smoothing_gap']:+13.1f}" if "smoothing_gap" in record
                else f"{'-':>15s} | {'-':>13s}")
    print(f"{record['preset']:32s} | {record['seed']:4d} | {record['states']:>8d} x {record['rollouts']:<6d} | "
          f"{record['twin_min_estimate']:8.1f} | {record['estimate']:8.1f} | {record['return']:11.1f} | "
          f"{record['twin_min_bias']:+12.1f} ± {standard_error(record, 'twin_min_estimates'):4.1f} | "
          f"{record['bias']:+15.1f} | {smoothed}")
print("se: the standard error over each run's start states (sample std of estimate - return over the states, "
      "over the square root of their number); it holds the start states' sampling, not the training seed's")

# %% [markdown]
# **What the final measurement shows.** On LunarLander DDPG's critics overrate their own
# policies on every seed, by +25.8 to +33.6, and TD3's underrate theirs a little; TD3's twins
# agree within half a point, and smoothing builds in almost nothing. On Pendulum the two
# barely differ: all six seeds lie between +10.0 and +12.3 (the table above). On both Box2D
# tasks every DDPG bias lies at least six standard errors from zero: another draw of 20
# start states would not erase it.

# %% [markdown]
# On BipedalWalker DDPG overrates on every seed, from +18.7 (seed 2, the one that walks from
# some start states) to +50.7 (seed 0, whose critic promises more than TD3's walkers collect).
# TD3's seeds 0 and 2 underrate a little; seed 1, its lowest-testing walker, overrates by
# +12.8, and its smoothed policy collects more than its noise-free one.
#
# On both Box2D tasks, for each algorithm, the seed that overrates most tests lowest. A critic
# that wrong hands its actor a wrong gradient to climb, but three seeds a task show the two
# together, not which causes the other. Notebook 10 adds TD3's changes one at a time, and is
# this course's closest look at the cause.

# %% [markdown]
# ## 7. What the zoo's DDPG run had
#
# Our TD3 is level with the zoo's TD3 on both Box2D tasks; our DDPG's seeds fall short of the
# zoo's DDPG on average on both. The settings are not the difference: the zoo keeps each
# trained agent beside the configuration it was trained with (DLR-RM/rl-trained-agents), and
# those files hold the v1.0 entries that `ddpg_tf.experiments.presets` copies. The LunarLander agent's
# saved model also says what software trained it: Stable-Baselines3's 1.0 release candidate
# on gym's `LunarLanderContinuous-v2`, with `remove_time_limit_termination=False`, so every
# time-limit cut-off went into its buffer as terminal: the tutorial's mistake that
# [notebook 04](04_agent_and_update.ipynb) fixes.
#
# `benchmarks/zoo_agent.py` reads those folders and tests the saved agent the way section 5
# tests ours: 100 noise-free episodes from seeds 10 000 to 10 099. Its table sets the zoo's
# run beside each of ours, then beside each run of Stable-Baselines3's own DDPG (below): the
# last 300 training episodes (with exploration noise), the evaluations of the last 100 000
# steps, and the final policy's test. The zoo's BipedalWalker
# model is kept in Git LFS, which the snapshot read here lacked: for it, the training
# record only.

# %%
import sys

from IPython.display import Markdown, display

sys.path.insert(0, str(Path("..", "benchmarks").resolve()))
import sb3_zoo  # noqa: E402
import zoo_agent  # noqa: E402

ZOO_AGENTS = Path("..") / "benchmarks" / "results" / "zoo_agent"
zoo_runs = {path.stem: json.loads(path.read_text()) for path in sorted(ZOO_AGENTS.glob("*.json"))}
saved = zoo_runs["ddpg-LunarLanderContinuous"]["saved_training"]
print("The zoo's DDPG LunarLander agent, from its saved model:",
      ", ".join(f"{key} {value}" for key, value in saved.items()))
display(Markdown(zoo_agent.table(ZOO_AGENTS)))

# %% [markdown]
# **The zoo's agent on our test.** On gymnasium's `LunarLander-v3`, from our test seeds, the
# zoo's final DDPG policy scores 230.3, its published figure: neither our test nor our version
# of the task makes the gap. Its training, though, looked like ours: the means of its last
# 300 training episodes and of its evaluations in the last 100 000 steps lie inside the range
# of our five seeds (the table above). What it had was a final policy from the good end of
# the swings that every run here shows late in training. Our own seeds show both ends:
# seed 3 trained best of all and its final policy tests at 45.0; seed 4 trained no better
# than the zoo's run and tests at 229.4, level with the zoo's.

# %% [markdown]
# On BipedalWalker the zoo's run trained better than ours until the end: its last 300
# training episodes average 16.9, our default runs' −132.4 to −69.4. Its last evaluation, 293.1, is also
# the highest of its run, so its published figure tests the policy at its best moment. The
# figure below draws each evaluation curve; a single final test is one point on it.

# %%
figure, axes = plt.subplots(1, 2, figsize=(12, 4.6))
for ax, task in zip(axes, ("LunarLanderContinuous", "BipedalWalker")):
    zoo = zoo_runs[f"ddpg-{task}"]
    ax.plot([e["steps"] / 1000 for e in zoo["evaluations"]], [e["mean"] for e in zoo["evaluations"]], color="black",
            linewidth=1.4, label="the zoo's run (10 episodes an evaluation)")  # fmt: skip
    mine = sorted((run for run in published if run["preset"] == f"zoo-ddpg-{task}"), key=lambda run: run["seed"])
    for run, style in zip(mine, SEED_STYLES):
        ax.plot([e["steps"] / 1000 for e in run["evaluations"]], [e["mean"] for e in run["evaluations"]], linestyle=style,
                color="C0", alpha=0.6, linewidth=0.9, label=f"ddpg_tf seed {run['seed']} (5 episodes)")  # fmt: skip
    ax.axhline(preset(f"zoo-ddpg-{task}").published.mean, color="C3", linestyle="--", linewidth=1,
               label="the zoo's published test figure")  # fmt: skip
    ax.set_title(f"DDPG at the zoo's settings, {task}: evaluations", fontsize=10)
    ax.set_xlabel("environment steps (thousands)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.2))
axes[0].set_ylabel("evaluation return (noise-free episodes)")
figure.tight_layout()
plt.show()

# %% [markdown]
# ### Every DDPG at the zoo's settings
#
# The table below sets every DDPG run at the zoo's settings side by side, from
# `benchmarks/sb3_zoo.py --table`: ours as in section 5; ours storing cut-offs as terminal
# (`train(..., timeouts_as_terminal=True)`, run by `benchmarks/published_budgets.py
# --timeouts-as-terminal`); and Stable-Baselines3's own DDPG (`benchmarks/sb3_zoo.py`), with
# each handling of cut-offs and as SB3 1.0 on gym's older task, as its runs land. Each row
# gives the interquartile mean with its 95 % bootstrap interval, and the probability that a
# run of that side tests above one of ours; minutes are training time on one core, threads
# in brackets.

# %%
display(Markdown(sb3_zoo.table()))
for task in ("LunarLanderContinuous", "BipedalWalker"):
    sides = sb3_zoo.zoo_ddpg_sides(task)
    print(f"{task}: the zoo's one run {preset(f'zoo-ddpg-{task}').published.mean:.1f}; runs per side: "
          + ", ".join(f"{side} {len(found)}" for side, found in sides.items()))

# %%
tasks_run = [task for task in ("LunarLanderContinuous", "BipedalWalker") if sb3_zoo.zoo_ddpg_sides(task)]
figure, axes = plt.subplots(1, len(tasks_run), figsize=(6.5 * len(tasks_run), 4.9), squeeze=False)
for ax, task in zip(axes[0], tasks_run):
    sides, labelled = sb3_zoo.zoo_ddpg_sides(task), False
    for x, (side, found) in enumerate(sides.items()):
        means = seed_means(found)
        ax.plot([x] * len(means), means, "o", color="C0", alpha=0.7, label="one seed's test mean" if x == 0 else None)
        if len(means) > 1:
            interval = iqm(means)
            ax.errorbar(x + 0.15, interval.estimate, yerr=[[interval.estimate - interval.low],
                        [interval.high - interval.estimate]], fmt="s", color="black", capsize=4,
                        label=None if labelled else "IQM, 95 % bootstrap interval")  # fmt: skip
            labelled = True
    ax.axhline(preset(f"zoo-ddpg-{task}").published.mean, color="C3", linestyle="--", label="the zoo's one run")
    ax.set_xticks(range(len(sides)), [side.replace(", ", ",\n").replace(" (", "\n(") for side in sides], fontsize=8)
    ax.set_xlim(-0.5, len(sides) - 0.5)
    ax.set_ylabel("test return (mean of 100 noise-free episodes)")
    ax.set_title(f"DDPG at the zoo's settings, {task}", fontsize=10)
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=7, ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.25))  # below: no point hidden
figure.tight_layout()
plt.show()

# %% [markdown]
# **What the table can say so far.** On LunarLander our DDPG storing cut-offs as terminal
# has three runs: their IQM, 119.5, sits below our default runs' 146.1, and the probability
# that one of them tests above one of ours is 0.47 with an interval from 0.00 to 0.87. Three
# runs rank nothing, but they show no lift toward the zoo's 230.2. Stable-Baselines3's own
# DDPG has three runs each way, bootstrapping cut-offs as ours do and storing them as
# terminal as the zoo's SB3 1.0 did, all six inside the range of our five (the table's two
# SB3 rows); one of them, like our seed 4, tests level with the zoo's figure. The three
# stored the zoo's way also trained as the zoo's run did (`benchmarks/README.md` sets their
# last 300 training episodes beside its): what they lack is its final policy. So the answer
# on LunarLander, from these runs: neither the zoo's handling of cut-offs nor our
# implementation explains its figure; one run's good final policy does, as its own agent
# showed above.

# %% [markdown]
# **And on BipedalWalker.** Of our four runs storing cut-offs as terminal, one walks: seed 1
# tests at 183.5, beside the zoo's 197.5; seeds 0, 2 and 3 do not (the table above). Three
# of the four trained better than any default run of ours, the fourth like them, and all
# four below the zoo's run (the training table above). The walking run's last evaluation is
# the best of its final stretch: like the zoo's run, a policy caught at its best. The other
# three's evaluations swing and end low, seed 3's after reaching 203.6 in its final stretch.
# Four runs against three rank nothing (the interval for $P$ runs from 0.33 to 1.00): one of
# four walking where none of three did is a lead for the zoo's handling of cut-offs, not yet
# a finding. The minutes are no speed comparison: the runs marked contended shared their
# core with other work.

# %% [markdown]
# **Stable-Baselines3 on BipedalWalker, the zoo's way.** Its two runs, SB3 2.9 storing
# cut-offs as terminal, test at −102.9 and −64.4: neither walks. They trained like our runs
# stored the same way, not like the zoo's run: their last 300 training episodes average
# −45.1 and −94.8, below the zoo's 16.9 (the training table above). Both walked at times,
# their evaluations swing, and both end low (−108.9 and −91.6). So the field's reference
# DDPG, with the zoo's settings and its handling of cut-offs on today's software, falls short
# of the zoo's figure on both seeds, as three of our four runs stored that way do. Two runs
# against three rank nothing (the table's interval for $P$ runs from 0.00 to 1.00). Their
# minutes are no speed figure: each was resumed twice, and shared its core or was paused.

# %% [markdown]
# **What explains the zoo's DDPG figure, from these runs.** On LunarLander, one run's good
# final policy: the zoo's own agent scores its figure on our test, and its training, ours
# and Stable-Baselines3's looked alike. On BipedalWalker none of the tested differences does:
# not the settings (the zoo's own files), not our implementation (Stable-Baselines3's DDPG,
# stored the zoo's way, does not walk at its end either), and not the handling of cut-offs
# alone (one of our four runs stored that way walks, the other three do not). The zoo's run
# trained better than every run here, and its figure tests its policy at its best moment.
# What else it had, Stable-Baselines3 1.0 on gym's older task or one fortunate seed, these
# runs cannot tell.

# %% [markdown]
# ## 8. What this chapter concludes
#
# - **Pendulum.** TD3's changes neither help nor hurt: every seed of both algorithms tests
#   within a few points of the others, above the zoo's figures.
# - **LunarLander.** With five seeds a side TD3 beats DDPG, by a thin margin (the
#   interval of $P(\text{TD3} > \text{DDPG})$ starts at 0.52): DDPG's wide spread keeps it
#   thin.
# - **BipedalWalker.** TD3 walks on all three seeds and DDPG on none. With three seeds a side
#   the bootstrap interval is $[1.0, 1.0]$: these six runs never overlap, which is not yet a
#   rate a fourth seed would follow.
# - **Why.** DDPG's critics overrate their own policies on both Box2D tasks and TD3's barely
#   do: the TD3 paper's account of an actor led by a critic's errors. These runs show the
#   bias and the poorer policy together, not which causes which; notebook 10 adds TD3's
#   changes one at a time.
# - **The zoo's DDPG.** On LunarLander its figure is one good draw: the zoo's own agent
#   scores its figure on our test, and its training looked like ours. Storing cut-offs as
#   terminal, the zoo's way, does not explain it: three runs of ours tested like ours, and so
#   did Stable-Baselines3's own DDPG, three runs each way. On BipedalWalker the zoo's run
#   trained better than ours until the end, and none of the tested differences explains its
#   figure: of four runs of ours stored the zoo's way one walks and three do not, and
#   Stable-Baselines3's own DDPG stored that way walks on neither of its two runs.
#
# The lesson reaches past DDPG and TD3: a final test is one point on a curve that swings, so
# algorithms are compared on several seeds, with intervals that say how far the seeds
# carry.

# %% [markdown]
# ## References
#
# - S. Fujimoto, H. van Hoof, D. Meger (2018). *Addressing Function Approximation Error in
#   Actor-Critic Methods.* ICML. (TD3, and the bias measurement this notebook repeats.)
# - T. Lillicrap et al. (2015). *Continuous control with deep reinforcement learning.*
#   arXiv:1509.02971. (DDPG.)
# - A. Raffin et al., *RL Baselines3 Zoo* (github.com/DLR-RM/rl-baselines3-zoo): the
#   published figures quoted in the tables, from its v1.0 `benchmark.md`; its trained agents,
#   with their training records, in github.com/DLR-RM/rl-trained-agents.
# - R. Agarwal et al. (2021). *Deep Reinforcement Learning at the Edge of the Statistical
#   Precipice.* NeurIPS. (rliable: the interquartile mean, stratified-bootstrap intervals and
#   the probability of improvement.)
