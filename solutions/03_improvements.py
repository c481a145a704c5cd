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
# # Exercise 3 · Improvements: prioritized replay, parameter noise, layer normalisation
#
# The tutorial suggests three improvements to plain DDPG. `ddpg_tf` has all three as
# options; in this exercise you write the core of each yourself, small enough to check,
# then compare the package's versions with plain DDPG on the same budget.
#
# * **Prioritized experience replay** (Schaul et al. 2015, proportional variant): sample
#   transition $i$ with probability $P(i) = p_i^\alpha / \sum_k p_k^\alpha$, where $p_i$ is its last
#   TD error plus a small $\epsilon$, and correct the bias with importance weights
#   $w_i = (M\,P(i))^{-\beta} / \max_j w_j$ ($M$ stored transitions), $\beta$ annealed to 1. A **sum tree** makes both
#   sampling and priority updates $O(\log M)$.
# * **Parameter-space noise** (Plappert et al. 2017): explore with a perturbed copy of the
#   actor; adapt the perturbation's scale so that the perturbed actor's actions differ from
#   the actor's by a chosen distance.
# * **Layer normalisation** in the actor and the critic (`layer_norm=True`).
#
# **Your tasks**
#
# 1. `TinySumTree`: `update(index, value)`, `total()` and `find(value)` over a sum tree.
# 2. `importance_weights(probabilities, buffer_size, beta, min_probability)`.
# 3. `adapt_param_stddev(param_stddev, distance, target, adoption)`.
#
# Check cells after each task say whether it is right. The comparison at the end uses the
# package and runs whatever you have done.

# %%
import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np

from ddpg_tf import DDPGAgent, make_agent, moving_average, test_agent, train
from ddpg_tf.course import budget
from ddpg_tf.course.exercise import check, name_the_mistake
from ddpg_tf.course.exercise_agents import check_agent

# %% [markdown]
# ## Task 1: a sum tree
#
# Store the tree in one array `nodes` of length `2 * leaves`, where `leaves` is the
# capacity rounded up to a power of two: node 1 is the root, node `i` has children `2i` and
# `2i + 1`, and leaf `k` is node `leaves + k`. Each internal node holds the sum of its
# children, so the root holds the total.
#
# * `update(index, value)`: set leaf `index` and fix the sums on the way up to the root.
# * `find(value)` for `0 <= value < total()`: walk down from the root; go left if `value`
#   is below the left child's sum, else subtract that sum and go right. Return the leaf index.

# %%
class TinySumTree:
    def __init__(self, capacity: int) -> None:
        self.capacity = capacity
        self.leaves = 1 << (capacity - 1).bit_length()
        self.nodes = np.zeros(2 * self.leaves)

    def total(self) -> float:
        return float(self.nodes[1])

    def update(self, index: int, value: float) -> None:
        ### BEGIN SOLUTION
        node = self.leaves + index
        self.nodes[node] = value
        node //= 2
        while node >= 1:
            self.nodes[node] = self.nodes[2 * node] + self.nodes[2 * node + 1]
            node //= 2
        ### END SOLUTION

    def find(self, value: float) -> int:
        ### BEGIN SOLUTION
        node = 1
        while node < self.leaves:
            left = 2 * node
            if value < self.nodes[left]:
                node = left
            else:
                value -= self.nodes[left]
                node = left + 1
        return node - self.leaves
        ### END SOLUTION


# %%
def check_sum_tree():
    tree = TinySumTree(6)
    priorities = np.array([1.0, 0.0, 2.0, 3.0, 0.5, 1.5])
    for i, p in enumerate(priorities):
        tree.update(i, p)
    leaves = tree.nodes[tree.leaves:tree.leaves + 6]
    assert np.allclose(leaves, priorities), (
        f"after update(i, p) for each leaf, nodes[leaves:leaves + 6] should be {priorities}, got {leaves}: "
        f"leaf k is node leaves + k, with leaves the capacity rounded up to a power of two ({tree.leaves} here, "
        f"not the capacity {tree.capacity})"
    )
    assert np.isclose(tree.total(), priorities.sum()), (
        f"total() (the root, nodes[1]) should be {priorities.sum()}, got {tree.total()}: "
        "does update fix every node on the way up, the root included?"
    )
    internal = np.arange(1, tree.leaves)
    sums = tree.nodes[2 * internal] + tree.nodes[2 * internal + 1]
    assert np.allclose(tree.nodes[internal], sums), (
        f"every internal node should hold the sum of its two children: nodes[1:{tree.leaves}] should be "
        f"{sums}, got {tree.nodes[internal]}"
    )
    tree.update(3, 0.25)
    assert np.isclose(tree.total(), 5.25), (
        f"after update(3, 0.25), replacing 3.0, the total should be 5.25, got {tree.total()}: "
        "update sets the leaf to the new value and recomputes the sums above it"
    )
    cases = {0.0: 0, 0.99: 0, 1.0: 2, 2.99: 2, 3.1: 3, 3.3: 4, 3.8: 5, 5.2: 5}
    found = {v: tree.find(v) for v in cases}
    wrong = {v: found[v] for v in cases if found[v] != cases[v]}
    assert not wrong, (
        f"with leaves {[1.0, 0.0, 2.0, 0.25, 0.5, 1.5]}, find(value) should give {cases}; these differ: {wrong}. "
        "Go down until node reaches the leaves (node < self.leaves); go left when value < the left child's sum, "
        "else subtract that sum and go right; return the leaf index, node - self.leaves (not the node number, "
        "nor node - capacity)"
    )
    rng = np.random.default_rng(0)  # sampling by find(uniform * total) follows the priorities
    draws = np.bincount([tree.find(v) for v in rng.random(20000) * tree.total()], minlength=6)
    expected = np.array([1.0, 0.0, 2.0, 0.25, 0.5, 1.5]) / 5.25
    assert np.allclose(draws / draws.sum(), expected, atol=0.015), (
        f"find(uniform * total) should sample each leaf in proportion to its priority, {np.round(expected, 3)}; "
        f"the frequencies were {np.round(draws / draws.sum(), 3)}"
    )


ok_task1 = check("Task 1: TinySumTree", check_sum_tree)

# %% [markdown]
# ## Task 2: importance-sampling weights
#
# Transitions drawn with probability $P(i)$ from $M$ stored ones (`buffer_size`) are over-represented
# compared with uniform sampling ($1/M$). Weighting each squared TD error by
#
# $$w_i = \big(M\,P(i)\big)^{-\beta}$$
#
# undoes that at $\beta = 1$ (`beta`); dividing by the largest possible weight
# (the one of the least likely transition, `min_probability`) keeps every weight at most 1.

# %%
def importance_weights(probabilities: np.ndarray, buffer_size: int, beta: float,
                       min_probability: float) -> np.ndarray:
    ### BEGIN SOLUTION
    weights = (buffer_size * np.asarray(probabilities)) ** (-beta)
    return weights / (buffer_size * min_probability) ** (-beta)
    ### END SOLUTION


# %%
def check_importance_weights():
    p = np.array([0.1, 0.2, 0.4])
    w = importance_weights(p, buffer_size=5, beta=1.0, min_probability=0.1)
    assert np.shape(w) == (3,), f"one weight per probability: expected shape (3,), got {np.shape(w)}"
    if not np.allclose(w, [1.0, 0.5, 0.25]):
        mistake = name_the_mistake(w, {
            "the power applies to N P(i) together: (buffer_size * probabilities) ** (-beta), with the brackets "
            "(buffer_size * probabilities ** (-beta) raises P(i) alone)": [25.0, 12.5, 6.25],
            "N (buffer_size) multiplies P(i) in the weights but not min_probability in the divisor: divide by "
            "(buffer_size * min_probability) ** (-beta)": [0.2, 0.1, 0.05],
            "N (buffer_size) multiplies min_probability in the divisor but not P(i) in the weights: "
            "(buffer_size * probabilities) ** (-beta)": [5.0, 2.5, 1.25],
            "your weights are divided by the smallest weight, so they are 1 or more: divide by the largest "
            "possible weight, the one of min_probability": [4.0, 2.0, 1.0],
        })
        raise AssertionError(
            f"for probabilities {p}, N = 5, beta = 1 and min_probability 0.1 the weights should be [1, 0.5, 0.25], "
            f"got {w}: " + (mistake or "w_i = (N P(i))^-beta, divided by the weight of min_probability, "
                            "(N min_probability)^-beta")
        )
    w0 = importance_weights(p, buffer_size=5, beta=0.0, min_probability=0.1)
    assert np.allclose(w0, 1.0), f"with beta=0 there is no correction: every weight should be 1, got {w0}"
    w_half = importance_weights(np.array([0.05, 0.4]), buffer_size=10, beta=0.5, min_probability=0.02)
    assert np.allclose(w_half, [np.sqrt(0.4), np.sqrt(0.05)]), (
        f"for probabilities [0.05, 0.4], N = 10, beta = 0.5 and min_probability 0.02 the weights should be "
        f"{np.round([np.sqrt(0.4), np.sqrt(0.05)], 4)}, got {np.round(w_half, 4)}: divide by the weight of "
        "min_probability (the largest possible weight), not by the largest weight in this batch"
    )
    from ddpg_tf import PrioritizedReplayBuffer

    buffer = PrioritizedReplayBuffer(8, state_dim=1, action_dim=1, seed=0, alpha=1.0, beta=0.7)
    for i in range(8):
        buffer.add([i], [0.0], 0.0, [i], False)
    buffer.update_priorities(np.arange(8), np.arange(1.0, 9.0))
    _, package_weights, indices = buffer.sample_prioritized(1, 8)
    probabilities = buffer.tree[indices[0]] / buffer.tree.total
    minimum = buffer.tree[np.arange(8)].min() / buffer.tree.total
    mine = importance_weights(probabilities, 8, 0.7, minimum)
    theirs = package_weights[0, :, 0]
    assert np.allclose(mine, theirs, rtol=1e-5), (
        f"on a batch from the package's PrioritizedReplayBuffer (N = 8, beta = 0.7, min_probability "
        f"{minimum:.4f}, probabilities {np.round(probabilities, 4)}) your weights are {np.round(mine, 4)}, "
        f"the package's {np.round(theirs, 4)}: check the sign of the exponent and what you divide by"
    )


ok_task2 = check("Task 2: importance_weights", check_importance_weights)

# %% [markdown]
# ## Task 3: adapting the parameter noise
#
# A perturbation of the weights by noise from $\mathcal{N}(0, \sigma^2)$, with $\sigma$ = `param_stddev`,
# has no meaning in action units, so
# Plappert et al. measure its effect: the `distance` between the actor's and the perturbed
# actor's actions on replayed states. If that distance is above the `target`, shrink $\sigma$ by
# dividing by `adoption` (1.01); otherwise grow it by multiplying.

# %%
def adapt_param_stddev(param_stddev: float, distance: float, target: float, adoption: float = 1.01) -> float:
    ### BEGIN SOLUTION
    return param_stddev / adoption if distance > target else param_stddev * adoption
    ### END SOLUTION


# %%
def check_adapt():
    far = adapt_param_stddev(0.1, 0.5, 0.2)
    assert np.isclose(far, 0.1 / 1.01), (
        f"distance 0.5 is above the target 0.2, so the scale should shrink: 0.1 / 1.01 = {0.1 / 1.01:.6f}, got {far}"
        + (": divide by adoption; multiplying by 2 - adoption is close, not the same" if np.isclose(far, 0.099) else "")
    )
    close = adapt_param_stddev(0.1, 0.1, 0.2)
    assert np.isclose(close, 0.1 * 1.01), (
        f"distance 0.1 is below the target 0.2, so the scale should grow: 0.1 * 1.01 = {0.1 * 1.01:.6f}, got {close}"
    )
    at_target = adapt_param_stddev(0.1, 0.2, 0.2)
    assert np.isclose(at_target, 0.1 * 1.01), (
        f"distance 0.2 equals the target 0.2, which is not above it, so the scale should grow: 0.1 * 1.01 = "
        f"{0.1 * 1.01:.6f}, got {at_target} (shrink only when distance > target)"
    )
    for distance, wanted, change in [(0.25, 0.1 * 1.01, "grow"), (0.35, 0.1 / 1.01, "shrink")]:
        mine = adapt_param_stddev(0.1, distance, 0.3)
        assert np.isclose(mine, wanted), (
            f"with the target 0.3, distance {distance} should {change} the scale to {wanted:.6f}, got {mine}: "
            "compare the distance with the target argument"
        )
    slow = adapt_param_stddev(0.1, 0.5, 0.2, adoption=1.5)
    assert np.isclose(slow, 0.1 / 1.5), (
        f"with adoption=1.5 the shrunk scale should be 0.1 / 1.5 = {0.1 / 1.5:.6f}, got {slow}: use the argument"
    )
    fast = adapt_param_stddev(0.1, 0.1, 0.2, adoption=1.5)
    assert np.isclose(fast, 0.1 * 1.5), (
        f"with adoption=1.5 the grown scale should be 0.1 * 1.5 = {0.1 * 1.5:.6f}, got {fast}: use the argument "
        "when growing too"
    )
    # Closing the loop on a real agent: a scale far too large (its actions about 2 apart from the actor's) must
    # come down until the distance settles near the target.
    agent = check_agent(3, 1, 2.0, hidden_units=(32, 32), noise_type="parameter", noise_stddev=0.3, seed=0)
    rng = np.random.default_rng(0)
    for _ in range(200):
        agent.buffer.add(rng.normal(size=3), rng.uniform(-2, 2, 1), 0.0, rng.normal(size=3), False)
    sigma = agent.noise.param_stddev = 1.0
    agent.noise.perturb_actor()
    for _ in range(80):
        distance = agent.noise.distance(agent.buffer.uniform_sample(64).states)
        sigma = adapt_param_stddev(sigma, distance, 0.3, adoption=1.1)
        agent.noise.param_stddev = sigma
        agent.noise.perturb_actor()  # a fresh perturbation at the new scale, as at each episode's end
    distance = np.mean([agent.noise.distance(agent.buffer.uniform_sample(64).states) for _ in range(5)])
    assert 0.15 < distance < 0.6, (
        f"after 80 adaptations (adoption 1.1) from param_stddev 1.0 toward the target 0.3 the distance should be "
        f"near 0.3 (0.15 to 0.6), it is {distance:.3f} with param_stddev {sigma:.4g}"
    )


ok_task3 = check("Task 3: adapt_param_stddev", check_adapt)

# %% [markdown]
# ## The comparison
#
# Each variant trains the tutorial's agent on Pendulum-v1 with the tutorial's settings and
# only its own change, on the same seeds and the same budget, then runs five noise-free
# test episodes. This cell uses the package's implementations, so it runs whether or not
# the tasks above are done.
#
# Two variants come from the DDPG paper rather than from the tutorial's list: its small
# output layers (`final_layer_init=3e-3`: the last layer of actor and critic starts in
# $\mathcal{U}(-3 \cdot 10^{-3}, 3 \cdot 10^{-3})$, notebook 07c), alone and together with layer normalisation. OpenAI
# Baselines used that pair, and an earlier run of this notebook found layer norm failing
# with an actor that gave the same action in every state. To see that when it happens,
# every run also records, before training and after each episode, what the actor does on
# 500 fixed Pendulum states: the spread (standard deviation) of its torques, and the share
# of states where it pushes to within 1% of the bound of $\pm 2$.

# %%
VARIANTS = {
    "plain DDPG": {},
    "prioritized replay": {"prioritized_replay": True},
    "parameter noise": {"noise_type": "parameter"},
    "layer norm": {"layer_norm": True},
    "paper's output layers": {"final_layer_init": 3e-3},
    "layer norm + paper's output layers": {"layer_norm": True, "final_layer_init": 3e-3},
}
QUICK_VARIANTS = ["prioritized replay", "parameter noise", "layer norm + paper's output layers"]
VARIANTS = budget(VARIANTS, {name: VARIANTS[name] for name in QUICK_VARIANTS})  # quick mode: every option once
SEEDS = budget([0, 1, 2, 3, 4], [0])
EPISODES = budget(50, 2)
MAX_STEPS = budget(200, 50)

angles = np.random.default_rng(123).uniform(-np.pi, np.pi, 500)
speeds = np.random.default_rng(456).uniform(-8.0, 8.0, 500)
PROBE_STATES = np.stack([np.cos(angles), np.sin(angles), speeds], axis=1).astype(np.float32)


def action_spread(agent):
    """How differently the actor treats the probe states: torque spread, and the share pinned at the bound."""
    torques = agent.actor(PROBE_STATES).numpy()[:, 0]
    return float(torques.std()), float(np.mean(np.abs(torques) > 0.99 * agent.action_high[0]))


results = {}
for name, options in VARIANTS.items():
    for seed in SEEDS:
        env = gym.make("Pendulum-v1")
        agent = make_agent(env, seed=seed, **options)  # the class that implements the options
        spreads = [action_spread(agent)]
        history = train(agent, env, num_episodes=EPISODES, max_steps=MAX_STEPS, seed=seed, verbose=False,
                        on_episode_end=lambda episode, reward, info: spreads.append(action_spread(agent)))
        tests = test_agent(agent, env, episodes=5, max_steps=MAX_STEPS, seed=10_000 + seed, verbose=False)
        results[name, seed] = {"history": history, "test": float(np.mean(tests)), "spreads": np.array(spreads)}
        print(f"{name:>34}, seed {seed}: last-10 average {np.mean(history[-10:]):8.1f}, "
              f"test mean {np.mean(tests):8.1f}, torque spread {spreads[0][0]:.2f} -> {spreads[-1][0]:.2f}")

# %%
fig, (left, right) = plt.subplots(1, 2, figsize=(14, 4.6))
for i, name in enumerate(VARIANTS):
    curves = np.array([moving_average(results[name, s]["history"], 5) for s in SEEDS])
    left.plot(curves.mean(axis=0), color=f"C{i}", label=name)
    left.fill_between(np.arange(curves.shape[1]), curves.min(axis=0), curves.max(axis=0), color=f"C{i}", alpha=0.12)
left.set_title(f"Learning curves: mean and min-max over {len(SEEDS)} seed(s)")
left.set_xlabel("Episode")
left.set_ylabel("Total Reward (5-episode average)")
left.legend(fontsize=8)
left.grid(alpha=0.3)
for i, name in enumerate(VARIANTS):
    tests = [results[name, s]["test"] for s in SEEDS]
    right.scatter([i] * len(tests), tests, color=f"C{i}", zorder=3)
    right.bar(i, np.mean(tests), color=f"C{i}", alpha=0.4)
right.set_xticks(range(len(VARIANTS)), [name.replace(" + ", " +\n") for name in VARIANTS], rotation=20, fontsize=8)
right.set_title("Noise-free test return after training (dots: seeds)")
right.set_ylabel("Mean of 5 test episodes")
right.grid(alpha=0.3, axis="y")
fig.tight_layout()
plt.show()

# %%
def first_episode_above(history, level=-400, window=5):
    average = moving_average(history, window)
    hits = np.nonzero(average > level)[0]
    return int(hits[0]) if len(hits) else None


print(f"{'variant':>34} | mean ± std of the seeds | test mean per seed | first episode whose 5-episode average beats -400")
for name in VARIANTS:
    tests = [round(results[name, s]["test"], 1) for s in SEEDS]
    firsts = [first_episode_above(results[name, s]["history"]) for s in SEEDS]
    print(f"{name:>34} | {np.mean(tests):7.1f} ± {np.std(tests):5.1f} | {tests} | {firsts}")

# %% [markdown]
# ### What the actor does on the 500 probe states
#
# A healthy actor gives different torques in different states. One whose spread falls to
# zero gives one torque everywhere; if that torque sits at the bound, the `tanh` in front of
# it is saturated and the actor's gradient, which passes through that `tanh`, is close to
# zero.

# %%
SPREAD_VARIANTS = [name for name in VARIANTS if name in ("plain DDPG", "layer norm", "paper's output layers",
                                                          "layer norm + paper's output layers")]
fig, (left, right) = plt.subplots(1, 2, figsize=(13, 4.2))
for name in SPREAD_VARIANTS:
    colour = f"C{list(VARIANTS).index(name)}"
    for k, seed in enumerate(SEEDS):
        spreads = results[name, seed]["spreads"]
        left.plot(spreads[:, 0], color=colour, alpha=0.7, label=name if k == 0 else None)
        right.plot(100 * spreads[:, 1], color=colour, alpha=0.7, label=name if k == 0 else None)
left.set_title("Spread of the actor's torques over the probe states (one line per seed)")
left.set_ylabel("standard deviation of the torque")
right.set_title("Probe states where the actor pushes to the bound")
right.set_ylabel("% of states with |torque| > 1.98")
for ax in (left, right):
    ax.set_xlabel("Episodes trained (0: untrained)")
    ax.grid(alpha=0.3)
left.legend(fontsize=8)
fig.tight_layout()
plt.show()

print(f"{'variant':>34} | torque spread untrained -> trained, per seed | % of states at the bound when trained")
for name in SPREAD_VARIANTS:
    before_after = [f"{results[name, s]['spreads'][0, 0]:.2f}->{results[name, s]['spreads'][-1, 0]:.2f}" for s in SEEDS]
    pinned = [f"{100 * results[name, s]['spreads'][-1, 1]:.0f}" for s in SEEDS]
    print(f"{name:>34} | {', '.join(before_after)} | {', '.join(pinned)}")

# %% [markdown] tags=["solution"]
# ## What the run shows
#
# This run: Pendulum-v1, the tutorial's settings (one gradient step per environment step),
# 50 episodes per run, five seeds, one change per variant, on a 2-core CPU beside other
# work; the numbers are in the tables above. Five seeds and a short budget: read these as
# what happened here, not as a ranking.
#
# * **Plain DDPG learned on all five seeds**, its average over five episodes passing -400 by
#   episode 23 at the latest.
# * **Prioritized replay matched it on four seeds and failed on seed 3** (-803.4). Pendulum's
#   reward is dense and every transition is informative; the paper's gains were on Atari,
#   where a few rare transitions matter most.
# * **Parameter noise learned more slowly and less reliably**: it passed -400 only at about
#   episode 34, on three seeds, and its seed 3 collapsed to one torque everywhere (its
#   printed line). The adaptive scale starts from a guess that it has to adapt away from.


# %% [markdown] tags=["solution"]
# ### Layer normalisation and the output layer's initialisation
#
# * **Layer normalisation alone failed on all five seeds**, and the probe states show why:
#   each of its actors ends with a torque spread of 0.00, at the bound in every probe state,
#   the same torque everywhere. In the spread plot most actors of every variant drop to a
#   spread near zero within their first episodes; plain DDPG's all come back, layer norm's
#   never do. With `tanh` saturated the actor's gradient is close to zero: a constant action
#   barely listens to the critic, and layer norm's actors stayed constant to the end of the run.
# * **The DDPG paper's output layers, $\mathcal{U}(-3 \cdot 10^{-3}, 3 \cdot 10^{-3})$, rescue
#   layer norm on four seeds of five**; its seed 2 collapsed as layer norm alone does. The
#   small initial outputs (spread at most 0.04 before training, against at least 0.28 with
#   Keras' initialisation) make the escape possible but do not guarantee it. Alone, without
#   layer norm, the paper's output layers learned on four seeds; on seed 4 the actor escaped
#   the collapse only late (the purple line that jumps in the spread plot) and tested
#   at -1260.2.


# %% [markdown] tags=["solution"]
# ### What to take away
#
# The earlier conclusion "layer norm does not learn" was a conclusion about layer norm
# with Keras' default output layer. With the initialisation that OpenAI Baselines paired
# it with, it learned on most seeds, and what remains is the same failure, now measurable:
# watch the actor's spread on fixed states, and a run that sits at zero spread is lost.
#
# An improvement from a paper is a hypothesis for your task, and a comparison on several
# seeds at equal budget, with a diagnostic that shows *why* a run fails, is how to check it.
