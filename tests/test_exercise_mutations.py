"""The exercise checks reject wrong answers: each is a slip a learner makes, applied to the solution.

A check that calls a wrong answer ``[correct]`` teaches the wrong thing, so each
task's solution code is mutated here (a sign, an axis, a forgotten argument, a
normalisation, noisy actions, a hard-coded constant ...) and its check must give
another verdict. To stay fast, a mutation runs only the cells it needs (the imports,
the task's code, its check) in this process, in the quick mode; once per exercise the
whole notebook runs with a wrong answer, to show the cells after a failed check wait
instead of crashing (and that the untouched tasks' checks still say ``[correct]``). Each
solution and each exercise as handed out also runs whole, here rather than in a kernel of
its own: every check of the solution says ``[correct]``, every check of the exercise
``[not done yet]``. The runs with a wrong answer and as handed out stop after the last cell
that uses the learner's work (``up_to_the_learners_work``): what follows uses the package
alone (03's comparison of its options), is the solution's own code, and runs in the
solution's whole run.

The list is the spec of what a check must catch: each entry names the slip and a piece
of the hint, which should name that slip rather than a symptom. ``EQUIVALENTS`` are the
other side: correct answers written differently, which a check must call ``[correct]``.
"""

from __future__ import annotations

import ast
import contextlib
import io
from dataclasses import dataclass
from pathlib import Path

import jupytext
import pytest

ROOT = Path(__file__).resolve().parent.parent
SOLUTIONS = ROOT / "solutions"

# Which code cells each task needs, named by a string each cell holds (the import cell comes first).
TASK_CELLS = {
    ("01_hyperparameters", 1): ["def final_test_return(", "def check_final_test_return("],
    ("01_hyperparameters", 2): ["def final_test_return(", "def run_sweep(", "def check_run_sweep("],
    ("02_other_environments", 1): ["def describe(", "def check_describe("],
    ("02_other_environments", 2): ["def mountain_car_settings(", "def check_mountain_car_settings("],
    ("02_other_environments", 3): ["def train_for_steps(", "def check_train_for_steps("],
    ("03_improvements", 1): ["class TinySumTree", "def check_sum_tree("],
    ("03_improvements", 2): ["def importance_weights(", "def check_importance_weights("],
    ("03_improvements", 3): ["def adapt_param_stddev(", "def check_adapt("],
    ("04_visualise_learning", 1): ["def q_curve(", "def check_q_curve("],
    ("04_visualise_learning", 2): ["def q_curve(", "def record_snapshots(", "def check_record_snapshots("],
    ("05_td3_targets", 1): ["def clipped_double_q_target(", "def td3_check_agent(",
                            "def check_clipped_double_q_target("],
    ("05_td3_targets", 2): ["def smoothed_target_actions(", "def td3_check_agent(",
                            "def check_smoothed_target_actions("],
}


@dataclass(frozen=True)
class Mutation:
    exercise: str
    task: int
    slip: str  # what the learner got wrong, as the test's id
    old: str  # replaced once in the task's solution code
    new: str
    says: str  # a piece of the message the check must give, so the learner learns what to fix
    verdict: str = "[not right yet]"


# Exercise 1's test, written as an own loop (with noise: a slip; without: the same as test_agent).
OWN_TEST_LOOP = """    tests = []
    for i in range(TEST_EPISODES):
        state, _ = env.reset(seed=10_000 + seed + i)
        total, done = 0.0, False
        while not done:
            state, reward, terminated, truncated, _ = env.step(agent.get_action(state{noise}))
            total += reward
            done = terminated or truncated
        tests.append(total)"""
EX1_TRAIN = "    train(agent, env, num_episodes=episodes, seed=seed, update_every=50, verbose=False)"
EX1_TEST = "    tests = test_agent(agent, env, episodes=TEST_EPISODES, seed=10_000 + seed, verbose=False)"
EX5_Q1 = "    q1 = agent.target_critic("
EX5_TARGET = "return np.asarray(rewards) + agent.gamma * (1.0 - np.asarray(dones)) * np.minimum(q1, q2)"
EX5_NOISE = "np.clip(np.asarray(standard_noise) * agent.config.target_policy_noise, -clip, clip) * half_range"
EX5_HALF = "half_range = (agent.action_high - agent.action_low) / 2.0"
EX5_ACTIONS = "return np.clip(agent.target_actor(next_states).numpy() + noise, agent.action_low, agent.action_high)"


MUTATIONS = [
    # Exercise 1, task 1: final_test_return
    Mutation("01_hyperparameters", 1, "hyperparameters-not-passed", "seed=seed, **hyperparameters)", "seed=seed)",
             "pass the hyperparameters to the agent"),
    Mutation("01_hyperparameters", 1, "trains-for-the-global-budget", "num_episodes=episodes,",
             "num_episodes=EPISODES,", "num_episodes=episodes"),
    Mutation("01_hyperparameters", 1, "agent-not-seeded", "DDPGAgent.from_env(env, seed=seed, **hyperparameters)",
             "DDPGAgent.from_env(env, **hyperparameters)", "built an agent with seed None"),
    Mutation("01_hyperparameters", 1, "returns-the-list", "return float(np.mean(tests))", "return tests",
             "return a float"),
    # no test at all, a noisy test, tests on the wrong seeds or at the wrong time
    Mutation("01_hyperparameters", 1, "training-returns-no-test", f"{EX1_TRAIN}\n{EX1_TEST}",
             "    tests = train(agent, env, num_episodes=episodes, seed=seed, update_every=50, verbose=False)"
             "[-TEST_EPISODES:]", "is a mean of training returns"),
    Mutation("01_hyperparameters", 1, "own-test-loop-with-noise", EX1_TEST, OWN_TEST_LOOP.format(noise=""),
             "acts without exploration noise"),
    Mutation("01_hyperparameters", 1, "test-on-the-training-seed", "seed=10_000 + seed, verbose", "seed=seed, verbose",
             "seed 3 is one the training used"),
    Mutation("01_hyperparameters", 1, "test-unseeded", "episodes=TEST_EPISODES, seed=10_000 + seed,",
             "episodes=TEST_EPISODES,", "not seeded"),
    Mutation("01_hyperparameters", 1, "test-seed-without-offset", "seed=10_000 + seed, verbose", "seed=10_000, verbose",
             "expected [10003, 10004, 10005] (the training's seed (3) is not added"),
    Mutation("01_hyperparameters", 1, "test-before-training", f"{EX1_TRAIN}\n{EX1_TEST}", f"{EX1_TEST}\n{EX1_TRAIN}",
             "before the training ended"),
    Mutation("01_hyperparameters", 1, "train-not-seeded", "num_episodes=episodes, seed=seed,", "num_episodes=episodes,",
             "train(..., seed=seed, ...)"),
    # Exercise 1, task 2: run_sweep
    Mutation("01_hyperparameters", 2, "no-cache", "if key not in done:", "if True:", "evaluate ran 10 times"),
    Mutation("01_hyperparameters", 2, "default-not-recognised",
             "setting = {} if value == DEFAULTS.get(name) else {name: value}", "setting = {name: value}",
             "evaluate {} for it"),
    Mutation("01_hyperparameters", 2, "record-only-new-runs",
             "done[key] = evaluate(setting, seed)\n                records.append",
             "done[key] = evaluate(setting, seed)\n                    records.append", "records should come as"),
    Mutation("01_hyperparameters", 2, "seeds-outside-values",
             "for value in options:\n            for seed in seeds:",
             "for seed in seeds:\n            for value in options:", "records should come as"),
    # Exercise 2, task 1: describe
    Mutation("02_other_environments", 1, "bounds-as-arrays", '"low": [float(x) for x in env.action_space.low]',
             '"low": env.action_space.low', "should be a list of floats"),
    Mutation("02_other_environments", 1, "shape-tuple", '"state_dim": env.observation_space.shape[0]',
             '"state_dim": env.observation_space.shape', "state_dim and action_dim are 8 and 2"),
    Mutation("02_other_environments", 1, "pendulum-time-limit", '"time_limit": env.spec.max_episode_steps',
             '"time_limit": 200', "cut off at 1600 steps"),
    Mutation("02_other_environments", 1, "env-kwargs-dropped", "gym.make(env_id, **env_kwargs)\n    info",
             "gym.make(env_id)\n    info", "Pass **env_kwargs on to gym.make"),
    # Exercise 2, task 2: mountain_car_settings
    Mutation("02_other_environments", 2, "more-gaussian-noise", '{"noise_type": "ou", "noise_stddev": 0.5}',
             '{"noise_stddev": 0.5}', "needs 1.0 or more"),
    Mutation("02_other_environments", 2, "ou-too-small", '{"noise_type": "ou", "noise_stddev": 0.5}',
             '{"noise_type": "ou", "noise_stddev": 0.05}', "needs 1.0 or more"),
    Mutation("02_other_environments", 2, "large-iid-gaussian", '{"noise_type": "ou", "noise_stddev": 0.5}',
             '{"noise_type": "gaussian", "noise_stddev": 1.0}', "pushes the same way for only"),
    Mutation("02_other_environments", 2, "misspelt-argument", '{"noise_type": "ou", "noise_stddev": 0.5}',
             '{"noise": "ou", "noise_stddev": 0.5}', "unknown hyperparameter(s) ['noise']", verdict="[error]"),
    Mutation("02_other_environments", 2, "ou-at-the-default-scale", '{"noise_type": "ou", "noise_stddev": 0.5}',
             '{"noise_type": "ou"}', "too weak to carry it up the hills: a larger noise_stddev"),
    Mutation("02_other_environments", 2, "parameter-noise", '{"noise_type": "ou", "noise_stddev": 0.5}',
             '{"noise_type": "parameter", "noise_stddev": 0.5}', "it pushes one way for the whole episode"),
    # Exercise 2, task 3: train_for_steps
    Mutation("02_other_environments", 3, "default-200-episodes", "train(agent, env, 10**9, limit,",
             "train(agent, env, max_steps=limit,", "stops after 200 episodes by default"),
    Mutation("02_other_environments", 3, "max-steps-ignored", "limit = max_steps or env.spec.max_episode_steps",
             "limit = env.spec.max_episode_steps", "pass max_steps on to train"),
    Mutation("02_other_environments", 3, "episode-numbers-as-steps", 'counts.append(info["steps"])',
             "counts.append(episode)", "collect info['steps']"),
    Mutation("02_other_environments", 3, "seconds-not-measured", "seconds = time.perf_counter() - start",
             "seconds = 0.0", "wall time, above 0"),
    Mutation("02_other_environments", 3, "steps-as-full-episodes", 'counts.append(info["steps"])',
             "counts.append((episode + 1) * limit)", "(episode + 1) x the time limit"),
    Mutation("02_other_environments", 3, "test-on-the-training-seed", "seed=10_000 + seed, verbose=False)",
             "seed=seed, verbose=False)", "seed 2 is one the training used"),
    Mutation("02_other_environments", 3, "test-mean-from-training", '"test_mean": float(np.mean(tests))',
             '"test_mean": float(np.mean(history[-test_episodes:]))', "is a mean of training returns"),
    # Exercise 3, task 1: TinySumTree
    Mutation("03_improvements", 1, "root-not-updated", "while node >= 1:", "while node > 1:",
             "the root included"),
    Mutation("03_improvements", 1, "no-subtraction-going-right", "value -= self.nodes[left]\n", "",
             "these differ"),
    Mutation("03_improvements", 1, "ties-go-left", "if value < self.nodes[left]:", "if value <= self.nodes[left]:",
             "these differ"),
    Mutation("03_improvements", 1, "node-not-leaf-index", "return node - self.leaves", "return node",
             "not the node number"),
    # Exercise 3, task 2: importance_weights
    Mutation("03_improvements", 2, "exponent-sign", "** (-beta)\n    return", "** beta\n    return",
             "should be [1, 0.5, 0.25]"),
    Mutation("03_improvements", 2, "not-normalised", "return weights / (buffer_size * min_probability) ** (-beta)",
             "return weights", "should be [1, 0.5, 0.25]"),
    Mutation("03_improvements", 2, "batch-max", "return weights / (buffer_size * min_probability) ** (-beta)",
             "return weights / weights.max()", "not by the largest weight in this batch"),
    Mutation("03_improvements", 2, "max-probability", "(buffer_size * min_probability) ** (-beta)",
             "(buffer_size * np.max(probabilities)) ** (-beta)", "should be [1, 0.5, 0.25]"),
    # Exercise 3, task 3: adapt_param_stddev
    Mutation("03_improvements", 3, "inverted",
             "param_stddev / adoption if distance > target else param_stddev * adoption",
             "param_stddev * adoption if distance > target else param_stddev / adoption", "should shrink"),
    Mutation("03_improvements", 3, "hard-coded-adoption", "param_stddev / adoption if",
             "param_stddev / 1.01 if", "use the argument"),
    Mutation("03_improvements", 3, "only-grows", "param_stddev / adoption if distance > target else", "",
             "should shrink"),
    # Exercise 4, task 1: q_curve
    Mutation("04_visualise_learning", 1, "symmetric-bounds", "np.linspace(agent.action_low[0],",
             "np.linspace(-agent.action_high[0],", "bounds [-0.5, 1.5]"),
    Mutation("04_visualise_learning", 1, "noisy-actor", "chosen = agent.get_action(state, add_noise=False)",
             "chosen = agent.get_action(state, add_noise=True)", "noise-free choice"),
    Mutation("04_visualise_learning", 1, "critic-column-kept", "q_values = agent.critic(states, actions).numpy()[:, 0]",
             "q_values = agent.critic(states, actions).numpy()", "take its column 0"),
    Mutation("04_visualise_learning", 1, "zero-other-dims", "actions = np.tile(chosen, (num_points, 1))",
             "actions = np.zeros((num_points, len(chosen)), np.float32)", "noise-free choice"),
    Mutation("04_visualise_learning", 1, "held-at-target-actor", "chosen = agent.get_action(state, add_noise=False)",
             "chosen = agent.target_actor(state[None]).numpy()[0]", "at the target actor's action"),
    Mutation("04_visualise_learning", 1, "target-critic", "q_values = agent.critic(states, actions)",
             "q_values = agent.target_critic(states, actions)", "the target critic's"),
    Mutation("04_visualise_learning", 1, "one-d-sweep",
             "actions = np.tile(chosen, (num_points, 1))\n    actions[:, 0] = np.linspace(",
             "actions = np.linspace(", "a 1-D sweep of shape (11,) is one row"),
    Mutation("04_visualise_learning", 1, "returns-a-tensor", "agent.critic(states, actions).numpy()[:, 0]",
             "agent.critic(states, actions)[:, 0]", "should be a numpy array, got EagerTensor"),
    # Exercise 4, task 2: record_snapshots
    Mutation("04_visualise_learning", 2, "2-d-actions", '"actions": curves[0][0][:, 0],', '"actions": curves[0][0],',
             "take its column 0"),
    Mutation("04_visualise_learning", 2, "off-by-one-episode", "if episode % every:", "if (episode + 1) % every:",
             "should be at episodes [0, 2, 4]"),
    Mutation("04_visualise_learning", 2, "noisy-chosen", "agent.get_action(s, add_noise=False)[0] for s in states",
             "agent.get_action(s, add_noise=True)[0] for s in states", "noise-free choice"),
    Mutation("04_visualise_learning", 2, "one-state-only", '"q": np.stack([q for _, q in curves]),',
             '"q": curves[0][1],', "one curve of 5 points per state"),
    Mutation("04_visualise_learning", 2, "chosen-by-target-actor",
             "agent.get_action(s, add_noise=False)[0] for s in states",
             "agent.target_actor(s[None]).numpy()[0, 0] for s in states", "noise-free choice"),
    # Exercise 5, task 1: clipped_double_q_target
    Mutation("05_td3_targets", 1, "max-not-min", "np.minimum(q1, q2)", "np.maximum(q1, q2)", "larger of the two"),
    Mutation("05_td3_targets", 1, "online-critics",
             "agent.target_critic(next_states, next_actions).numpy()\n    q2 = agent.target_critic_2(",
             "agent.critic(next_states, next_actions).numpy()\n    q2 = agent.critic_2(", "online critics"),
    Mutation("05_td3_targets", 1, "no-terminal-mask", "(1.0 - np.asarray(dones)) * ", "", "multiply by (1 - dones)"),
    Mutation("05_td3_targets", 1, "one-critic", "np.minimum(q1, q2)", "q1", "only the first target critic"),
    # next actions recomputed instead of the ones given, a tensor returned, a wrong mask or discount
    Mutation("05_td3_targets", 1, "own-next-action-online", EX5_Q1,
             f"    next_actions = agent.actor(next_states)\n{EX5_Q1}", "the online actor's action"),
    Mutation("05_td3_targets", 1, "own-next-action-target", EX5_Q1,
             f"    next_actions = agent.target_actor(next_states)\n{EX5_Q1}", "the target actor's own action"),
    Mutation("05_td3_targets", 1, "own-next-action-smoothed", EX5_Q1,
             f"    next_actions = agent.target_actions(next_states)\n{EX5_Q1}", "draws new smoothing noise"),
    Mutation("05_td3_targets", 1, "returns-a-tensor", "return np.asarray(rewards) +", "return tf.constant(rewards) +",
             "should be a numpy array, got EagerTensor"),
    Mutation("05_td3_targets", 1, "reward-discounted", EX5_TARGET,
             "return agent.gamma * (np.asarray(rewards) + (1.0 - np.asarray(dones)) * np.minimum(q1, q2))",
             "discounts the reward too"),
    Mutation("05_td3_targets", 1, "mask-inverted", "(1.0 - np.asarray(dones))", "np.asarray(dones)",
             "instead of (1 - dones)"),
    Mutation("05_td3_targets", 1, "gamma-hard-coded", "agent.gamma *", "0.99 *", "use agent.gamma"),
    Mutation("05_td3_targets", 1, "mean-of-critics", "np.minimum(q1, q2)", "(q1 + q2) / 2", "averages"),
    Mutation("05_td3_targets", 1, "python-min", "np.minimum(q1, q2)", "min(q1, q2)", "np.minimum", verdict="[error]"),
    Mutation("05_td3_targets", 1, "flattened-rewards", "np.asarray(rewards) +", "np.asarray(rewards)[:, 0] +",
             "broadcast them into a square"),
    # Exercise 5, task 2: smoothed_target_actions
    Mutation("05_td3_targets", 2, "noise-unclipped",
             "np.clip(np.asarray(standard_noise) * agent.config.target_policy_noise, -clip, clip)",
             "np.asarray(standard_noise) * agent.config.target_policy_noise", "noise is not clipped"),
    Mutation("05_td3_targets", 2, "action-unclipped",
             "np.clip(agent.target_actor(next_states).numpy() + noise, agent.action_low, agent.action_high)",
             "agent.target_actor(next_states).numpy() + noise", "not clipped into the bounds"),
    Mutation("05_td3_targets", 2, "online-actor", "agent.target_actor(next_states).numpy() + noise",
             "agent.actor(next_states).numpy() + noise", "online actor"),
    Mutation("05_td3_targets", 2, "not-scaled", ", -clip, clip) * half_range", ", -clip, clip)", "half-range"),
    Mutation("05_td3_targets", 2, "no-noise", "+ noise, agent.action_low", "+ 0 * noise, agent.action_low",
             "carry no noise"),
    # each wrong scale or clip named as such, not as "clip the noise before adding it"
    Mutation("05_td3_targets", 2, "scaled-by-high", EX5_HALF, "half_range = agent.action_high",
             "scaled by agent.action_high"),
    Mutation("05_td3_targets", 2, "scaled-by-full-range", EX5_HALF,
             "half_range = agent.action_high - agent.action_low", "scaled by the full range"),
    Mutation("05_td3_targets", 2, "scaled-by-dimension-0", EX5_HALF,
             "half_range = (agent.action_high[0] - agent.action_low[0]) / 2.0", "dimension 0's half-range"),
    Mutation("05_td3_targets", 2, "clip-after-scaling", EX5_NOISE,
             "np.clip(np.asarray(standard_noise) * agent.config.target_policy_noise * half_range, -clip, clip)",
             "clipped after the scaling"),
    Mutation("05_td3_targets", 2, "clip-before-sigma", EX5_NOISE,
             "np.clip(np.asarray(standard_noise), -clip, clip) * agent.config.target_policy_noise * half_range",
             "before multiplying it by target_policy_noise"),
    Mutation("05_td3_targets", 2, "no-sigma", EX5_NOISE,
             "np.clip(np.asarray(standard_noise), -clip, clip) * half_range", "not multiplied by target_policy_noise"),
    Mutation("05_td3_targets", 2, "symmetric-action-clip", "noise, agent.action_low, agent.action_high)",
             "noise, -agent.action_high, agent.action_high)", "low bounds are"),
    Mutation("05_td3_targets", 2, "noise-on-the-state", EX5_ACTIONS,
             "return np.clip(agent.target_actor(next_states + noise).numpy(), agent.action_low, agent.action_high)",
             "not on the state"),
    Mutation("05_td3_targets", 2, "own-noise-drawn", "np.asarray(standard_noise) *",
             "np.random.default_rng(0).normal(size=np.shape(standard_noise)) *", "rather than drawing your own"),
    Mutation("05_td3_targets", 2, "package-target-actions", EX5_ACTIONS,
             "return agent.target_actions(next_states).numpy()", "draws its own noise"),
    Mutation("05_td3_targets", 2, "returns-a-tensor", EX5_ACTIONS, f"return tf.constant({EX5_ACTIONS[7:]})",
             "should be a numpy array, got EagerTensor"),
]

# Near misses: answers that differ from the right one only on some data (a mean and a median agree on one
# test episode, -high and low on symmetric bounds, a ravel and a column on one action dimension ...). The
# checks' data are chosen so that these differ, and each hint names the slip.
OWN_LOOP_CUT_SHORT = """    tests = []
    for i in range(TEST_EPISODES):
        state, _ = env.reset(seed=10_000 + seed + i)
        total = 0.0
        for _ in range(100):
            state, reward, *_ = env.step(agent.get_action(state, add_noise=False))
            total += reward
        tests.append(total)"""
EX1_MEAN = "return float(np.mean(tests))"
EX1_KEY = "key = (tuple(sorted(setting.items())), seed)"
MUTATIONS += [
    # Exercise 1, task 1: three test episodes (also in the quick mode), so a mean differs from the rest
    Mutation("01_hyperparameters", 1, "sum-not-mean", EX1_MEAN, "return float(np.sum(tests))", "the sum of the"),
    Mutation("01_hyperparameters", 1, "median-not-mean", EX1_MEAN, "return float(np.median(tests))",
             "their median (np.median)"),
    Mutation("01_hyperparameters", 1, "best-test-episode", EX1_MEAN, "return float(np.max(tests))", "the maximum"),
    Mutation("01_hyperparameters", 1, "last-test-episode", EX1_MEAN, "return float(tests[-1])",
             "the last test episode's return alone"),
    Mutation("01_hyperparameters", 1, "test-episodes-default", "episodes=TEST_EPISODES, seed", "seed",
             "5 test episode(s) ran after the training, the task asks for 3"),
    Mutation("01_hyperparameters", 1, "one-test-episode", "episodes=TEST_EPISODES,", "episodes=1,",
             "1 test episode(s) ran after the training, the task asks for 3"),
    Mutation("01_hyperparameters", 1, "own-test-loop-cut-short", EX1_TEST, OWN_LOOP_CUT_SHORT,
             "test episodes stopped after 100 steps"),
    Mutation("01_hyperparameters", 1, "update-every-default", "seed=seed, update_every=50, verbose=False)",
             "seed=seed, verbose=False)", "train ran with update_every=1"),
    Mutation("01_hyperparameters", 1, "only-the-sweeps-hyperparameters", "seed=seed, **hyperparameters)",
             'seed=seed, **{k: v for k, v in hyperparameters.items() if k in ("actor_lr", "critic_lr", "tau", '
             '"noise_stddev")})', "pass the hyperparameters to the agent, all of them"),
    # Exercise 1, task 2: a value that is another hyperparameter's default, a value two hyperparameters share,
    # seeds that are not their positions
    Mutation("01_hyperparameters", 2, "key-without-seed", EX1_KEY, "key = tuple(sorted(setting.items()))",
             "the cache key must include the seed"),
    Mutation("01_hyperparameters", 2, "key-by-value-only", EX1_KEY, "key = (value, seed)",
             "the cache key must name the hyperparameter"),
    Mutation("01_hyperparameters", 2, "any-default-value", "if value == DEFAULTS.get(name) else",
             "if value in DEFAULTS.values() else", "the default of tau is 0.005"),
    Mutation("01_hyperparameters", 2, "cache-per-parameter", "for name, options in values.items():",
             "for name, options in values.items():\n        done = {}", "Keep the results in one dict"),
    Mutation("01_hyperparameters", 2, "key-by-name-and-value", EX1_KEY, "key = (name, value, seed)",
             "{} on seed 2 ran 2 times"),
    Mutation("01_hyperparameters", 2, "seeds-by-position", "for seed in seeds:", "for seed in range(len(seeds)):",
             "not the seeds [2, 5]"),
]
EX2_LOW = '"low": [float(x) for x in env.action_space.low]'
EX2_TEST = "tests = test_agent(agent, env, test_episodes, limit,"
MUTATIONS += [
    # Exercise 2, task 1: bounds that are neither symmetric nor equal across dimensions, a time limit set by kwargs
    Mutation("02_other_environments", 1, "low-as-minus-high", EX2_LOW,
             '"low": [-float(x) for x in env.action_space.high]', "low is minus high"),
    Mutation("02_other_environments", 1, "one-high-for-all", '"high": [float(x) for x in env.action_space.high]',
             '"high": [float(env.action_space.high[0])] * env.action_space.shape[0]',
             "high repeats dimension 0's bound"),
    Mutation("02_other_environments", 1, "list-of-numpy-floats", EX2_LOW, '"low": list(env.action_space.low)',
             "list(array) keeps numpy's number types"),
    Mutation("02_other_environments", 1, "registry-time-limit", '"time_limit": env.spec.max_episode_steps',
             '"time_limit": gym.spec(env_id).max_episode_steps', "gym.spec(env_id) is the registry's default"),
    # Exercise 2, task 3: every setting passed on is looked at (agent, seeds, rhythm, warm-up, test limit, mean)
    Mutation("02_other_environments", 3, "agent-settings-dropped", "seed=seed, **agent_settings)", "seed=seed)",
             "pass them on"),
    Mutation("02_other_environments", 3, "agent-not-seeded", "from_env(env, seed=seed, **agent_settings)",
             "from_env(env, **agent_settings)", "built an agent with seed None"),
    Mutation("02_other_environments", 3, "train-not-seeded", "train(agent, env, 10**9, limit, seed=seed,",
             "train(agent, env, 10**9, limit,", "the training's first episode started from seed None, expected 2"),
    Mutation("02_other_environments", 3, "warmup-dropped", "update_every=50, warmup_steps=warmup_steps,",
             "update_every=50,", "pass warmup_steps=warmup_steps on to train"),
    Mutation("02_other_environments", 3, "update-every-default", "seed=seed, update_every=50, warmup",
             "seed=seed, warmup", "train ran with update_every=1"),
    Mutation("02_other_environments", 3, "test-limit-dropped", EX2_TEST,
             "tests = test_agent(agent, env, test_episodes,", "pass the same limit on to test_agent"),
    Mutation("02_other_environments", 3, "test-median", '"test_mean": float(np.mean(tests))',
             '"test_mean": float(np.median(tests))', "their median (np.median)"),
    Mutation("02_other_environments", 3, "test-episodes-hard-coded", EX2_TEST,
             "tests = test_agent(agent, env, 5, limit,",
             "5 test episode(s) ran after the training, the task asks for 3"),
]
EX3_ADAPT = "param_stddev / adoption if distance > target else param_stddev * adoption"
MUTATIONS += [
    # Exercise 3, task 1: a capacity (6) that is not a power of two, so leaves (8) and capacity differ
    Mutation("03_improvements", 1, "update-adds", "self.nodes[node] = value\n", "self.nodes[node] += value\n",
             "update sets the leaf to the new value"),
    Mutation("03_improvements", 1, "update-at-capacity-offset", "node = self.leaves + index",
             "node = self.capacity + index", "not the capacity 6"),
    Mutation("03_improvements", 1, "update-at-node-index", "node = self.leaves + index", "node = index",
             "leaf k is node leaves + k"),
    Mutation("03_improvements", 1, "find-minus-capacity", "return node - self.leaves", "return node - self.capacity",
             "nor node - capacity"),
    Mutation("03_improvements", 1, "find-loop-to-capacity", "while node < self.leaves:", "while node < self.capacity:",
             "node < self.leaves"),
    # Exercise 3, task 2: the slips of brackets and of N, named from the values they give
    Mutation("03_improvements", 2, "power-binds-first", "(buffer_size * np.asarray(probabilities)) ** (-beta)",
             "buffer_size * np.asarray(probabilities) ** (-beta)", "with the brackets"),
    Mutation("03_improvements", 2, "n-only-in-weights", "weights / (buffer_size * min_probability) ** (-beta)",
             "weights / min_probability ** (-beta)", "but not min_probability in the divisor"),
    Mutation("03_improvements", 2, "divided-by-smallest", "weights / (buffer_size * min_probability) ** (-beta)",
             "weights / weights.min()", "divided by the smallest weight"),
    # Exercise 3, task 3: a distance equal to the target, other targets, adoption on both branches
    Mutation("03_improvements", 3, "at-target-shrinks", "if distance > target", "if distance >= target",
             "which is not above it"),
    Mutation("03_improvements", 3, "hard-coded-target", "if distance > target", "if distance > 0.2",
             "compare the distance with the target argument"),
    Mutation("03_improvements", 3, "hard-coded-adoption-on-growth", "else param_stddev * adoption",
             "else param_stddev * 1.01", "use the argument when growing too"),
    Mutation("03_improvements", 3, "shrinks-by-two-minus-adoption", "param_stddev / adoption if",
             "param_stddev * (2 - adoption) if", "multiplying by 2 - adoption"),
]
EX4_SWEEP = "np.linspace(agent.action_low[0], agent.action_high[0], num_points)"
EX4_CHOSEN = "np.array([agent.get_action(s, add_noise=False)[0] for s in states])"
MUTATIONS += [
    # Exercise 4, task 1: three action dimensions with bounds that differ and are not symmetric
    Mutation("04_visualise_learning", 1, "two-columns-only",
             f"actions = np.tile(chosen, (num_points, 1))\n    actions[:, 0] = {EX4_SWEEP}",
             f"actions = np.column_stack([{EX4_SWEEP}, np.full(num_points, chosen[1])])",
             "one column per action dimension, however many"),
    Mutation("04_visualise_learning", 1, "sweep-descending", EX4_SWEEP,
             "np.linspace(agent.action_high[0], agent.action_low[0], num_points)", "from the high bound down"),
    Mutation("04_visualise_learning", 1, "sweep-without-endpoint", EX4_SWEEP,
             "np.linspace(agent.action_low[0], agent.action_high[0], num_points, endpoint=False)",
             "leaves out the high bound"),
    Mutation("04_visualise_learning", 1, "held-at-middle", "actions = np.tile(chosen, (num_points, 1))",
             "actions = np.tile((agent.action_low + agent.action_high) / 2, (num_points, 1))",
             "at the middle of their bounds"),
    # Exercise 4, task 2: an environment with two action dimensions, bounds [-0.5, 1.5] and [0, 1]
    Mutation("04_visualise_learning", 2, "actions-symmetric", '"actions": curves[0][0][:, 0],',
             '"actions": np.linspace(-agent.action_high[0], agent.action_high[0], num_points),',
             "assumes symmetric bounds"),
    Mutation("04_visualise_learning", 2, "actions-pendulum-range", '"actions": curves[0][0][:, 0],',
             '"actions": np.linspace(-2, 2, num_points),', "Pendulum's torque range"),
    Mutation("04_visualise_learning", 2, "actions-ravelled", '"actions": curves[0][0][:, 0],',
             '"actions": curves[0][0].ravel(),', "take its column 0"),
    Mutation("04_visualise_learning", 2, "chosen-ravelled", EX4_CHOSEN,
             "np.ravel([agent.get_action(s, add_noise=False) for s in states])",
             "the first action dimension for each state"),
    Mutation("04_visualise_learning", 2, "chosen-last-dimension", "add_noise=False)[0] for s in states",
             "add_noise=False)[-1] for s in states", "the last dimension"),
    Mutation("04_visualise_learning", 2, "q-transposed", '"q": np.stack([q for _, q in curves]),',
             '"q": np.stack([q for _, q in curves], axis=1),', "one curve of 5 points per state"),
]
MUTATIONS += [
    # Exercise 5, task 1: each critic on its own, and a minimum over the wrong axis
    Mutation("05_td3_targets", 1, "second-critic-online", "q2 = agent.target_critic_2(", "q2 = agent.critic_2(",
             "your second estimate comes from the online agent.critic_2"),
    Mutation("05_td3_targets", 1, "same-target-critic-twice", "q2 = agent.target_critic_2(",
             "q2 = agent.target_critic(", "uses only the first target critic"),
    Mutation("05_td3_targets", 1, "minimum-over-the-batch", "np.minimum(q1, q2)", "np.min([q1, q2])",
             "the smallest over the whole batch"),
    Mutation("05_td3_targets", 1, "mask-on-the-reward-too", EX5_TARGET,
             "return (1.0 - np.asarray(dones)) * (np.asarray(rewards) + agent.gamma * np.minimum(q1, q2))",
             "multiplies the reward too"),
    # Exercise 5, task 2: the two constants swapped, the middle of the range for its half-width
    Mutation("05_td3_targets", 2, "sigma-and-clip-swapped", EX5_NOISE,
             "np.clip(np.asarray(standard_noise) * clip, -agent.config.target_policy_noise, "
             "agent.config.target_policy_noise) * half_range", "swapped"),
    Mutation("05_td3_targets", 2, "middle-for-half-range", EX5_HALF,
             "half_range = (agent.action_high + agent.action_low) / 2.0", "the middle of the range"),
]

# Correct answers written differently: each must be called [correct].
EQUIVALENTS = [
    Mutation("01_hyperparameters", 1, "own-noise-free-test-loop", EX1_TEST,
             OWN_TEST_LOOP.format(noise=", add_noise=False"), "", "[correct]"),
    Mutation("01_hyperparameters", 1, "separate-test-env", "tests = test_agent(agent, env,",
             'tests = test_agent(agent, gym.make("Pendulum-v1"),', "", "[correct]"),
    Mutation("01_hyperparameters", 1, "mean-by-hand", "return float(np.mean(tests))", "return sum(tests) / len(tests)",
             "", "[correct]"),
    Mutation("01_hyperparameters", 2, "frozenset-key", EX1_KEY, "key = (frozenset(setting.items()), seed)", "",
             "[correct]"),
    Mutation("01_hyperparameters", 2, "isclose-default", "if value == DEFAULTS.get(name) else",
             "if name in DEFAULTS and np.isclose(value, DEFAULTS[name]) else", "", "[correct]"),
    Mutation("02_other_environments", 1, "tolist", EX2_LOW, '"low": env.action_space.low.tolist()', "", "[correct]"),
    Mutation("02_other_environments", 1, "dims-from-len", '"state_dim": env.observation_space.shape[0]',
             '"state_dim": len(env.observation_space.low)', "", "[correct]"),
    Mutation("02_other_environments", 2, "dict-call", '{"noise_type": "ou", "noise_stddev": 0.5}',
             'dict(noise_stddev=0.5, noise_type="ou")', "", "[correct]"),
    Mutation("02_other_environments", 2, "larger-ou-scale", '{"noise_type": "ou", "noise_stddev": 0.5}',
             '{"noise_type": "ou", "noise_stddev": 0.8}', "", "[correct]"),
    Mutation("02_other_environments", 3, "separate-test-env", "tests = test_agent(agent, env,",
             "tests = test_agent(agent, gym.make(env_id, **env_kwargs),", "", "[correct]"),
    Mutation("03_improvements", 1, "update-by-difference",
             "self.nodes[node] = value\n        node //= 2\n        while node >= 1:\n"
             "            self.nodes[node] = self.nodes[2 * node] + self.nodes[2 * node + 1]\n",
             "change = value - self.nodes[node]\n        while node >= 1:\n            self.nodes[node] += change\n",
             "", "[correct]"),
    Mutation("03_improvements", 1, "find-to-array-end", "while node < self.leaves:",
             "while 2 * node < len(self.nodes):", "", "[correct]"),
    Mutation("03_improvements", 2, "ratio-form",
             "weights = (buffer_size * np.asarray(probabilities)) ** (-beta)\n"
             "    return weights / (buffer_size * min_probability) ** (-beta)",
             "return (np.asarray(probabilities) / min_probability) ** (-beta)", "", "[correct]"),
    Mutation("03_improvements", 3, "if-statement", EX3_ADAPT,
             "(param_stddev / adoption) if not distance <= target else (adoption * param_stddev)", "", "[correct]"),
    Mutation("04_visualise_learning", 1, "actor-called-directly", "chosen = agent.get_action(state, add_noise=False)",
             "chosen = agent.actor(state[None]).numpy()[0]", "", "[correct]"),
    Mutation("04_visualise_learning", 1, "repeat-and-squeeze",
             "actions = np.tile(chosen, (num_points, 1))", "actions = np.repeat(chosen[None], num_points, axis=0)",
             "", "[correct]"),
    Mutation("04_visualise_learning", 1, "squeezed-q", "agent.critic(states, actions).numpy()[:, 0]",
             "np.squeeze(agent.critic(states, actions).numpy(), axis=1)", "", "[correct]"),
    Mutation("04_visualise_learning", 2, "q-as-array", '"q": np.stack(', '"q": np.array(', "", "[correct]"),
    Mutation("04_visualise_learning", 2, "chosen-from-the-actor", EX4_CHOSEN,
             "agent.actor(np.asarray(states)).numpy()[:, 0]", "", "[correct]"),
    Mutation("05_td3_targets", 1, "tf-minimum", "np.minimum(q1, q2)", "tf.minimum(q1, q2).numpy()", "", "[correct]"),
    Mutation("05_td3_targets", 1, "np-where", "np.minimum(q1, q2)", "np.where(q1 < q2, q1, q2)", "", "[correct]"),
    Mutation("05_td3_targets", 1, "in-tensorflow",
             "q1 = agent.target_critic(next_states, next_actions).numpy()\n"
             "    q2 = agent.target_critic_2(next_states, next_actions).numpy()\n    " + EX5_TARGET,
             "q = tf.minimum(agent.target_critic(next_states, next_actions), "
             "agent.target_critic_2(next_states, next_actions))\n"
             "    return np.asarray(rewards + agent.gamma * (1.0 - dones) * q)", "", "[correct]"),
    Mutation("05_td3_targets", 1, "min-along-an-axis", "np.minimum(q1, q2)",
             "np.min(np.concatenate([q1, q2], axis=1), axis=1, keepdims=True)", "", "[correct]"),
    Mutation("05_td3_targets", 2, "clip-bounds-scaled", EX5_NOISE,
             "np.clip(np.asarray(standard_noise) * agent.config.target_policy_noise * half_range, "
             "-clip * half_range, clip * half_range)", "", "[correct]"),
    Mutation("05_td3_targets", 2, "in-tensorflow", EX5_ACTIONS,
             "return tf.clip_by_value(agent.target_actor(next_states) + tf.constant(noise, tf.float32), "
             "agent.action_low, agent.action_high).numpy()", "", "[correct]"),
    Mutation("05_td3_targets", 2, "minimum-of-maximum", EX5_ACTIONS,
             "return np.minimum(np.maximum(agent.target_actor(next_states).numpy() + noise, agent.action_low), "
             "agent.action_high)", "", "[correct]"),
]

# The wrong answer each whole-notebook run carries (one per exercise).
WHOLE_RUN = {
    "01_hyperparameters": "hyperparameters-not-passed",
    "02_other_environments": "default-200-episodes",
    "03_improvements": "batch-max",
    "04_visualise_learning": "2-d-actions",
    "05_td3_targets": "max-not-min",
}


def code_cells(exercise: str, folder: Path = SOLUTIONS) -> list[str]:
    notebook = jupytext.read(folder / f"{exercise}.py")
    return [cell.source for cell in notebook.cells if cell.cell_type == "code"]


def mutate(source: str, old: str, new: str) -> str:
    assert source.count(old) == 1, f"the mutation's text {old!r} is not in the solution exactly once"
    return source.replace(old, new)


def task_sources(exercise: str, task: int) -> list[str]:
    cells = code_cells(exercise)
    imports = without_magics(cells[0])
    wanted = []
    for marker in TASK_CELLS[exercise, task]:
        holding = [source for source in cells if marker in source]
        assert len(holding) == 1, f"{exercise}: {len(holding)} cells hold {marker!r}"
        wanted += holding
    return [imports, *wanted]


def without_magics(source: str) -> str:
    """A cell without its IPython magics (``%matplotlib inline``): plain Python, as ``exec`` takes it."""
    return "\n".join(line for line in source.splitlines() if not line.lstrip().startswith("%"))


def run_notebook_cells(cells: list[str]) -> str:
    """Every cell in order, in one namespace, as a kernel runs them; what they printed (raises if a cell fails).

    In this process: a kernel would add its start and TensorFlow's import to the cells' own work. The
    figures go to matplotlib's inline backend (conftest.py) and are closed afterwards.
    """
    from IPython.display import display

    try:
        return run_task([without_magics(source) for source in cells], {"display": display})
    finally:
        import matplotlib.pyplot as plt

        plt.close("all")


def learners_work(exercise: str, cells: list[str]) -> list[bool]:
    """Which of the cells use what a learner wrote: a task's function or class, a check's verdict (``ok_taskN``),
    or a name that another such cell bound (a result computed with the learner's function)."""
    names = {f"ok_task{task}" for task in tasks_of(exercise)}
    for task in tasks_of(exercise):
        for source in task_sources(exercise, task)[1:]:
            names |= bound_names(ast.parse(source))
    uses = []
    for source in cells:
        tree = ast.parse(without_magics(source))
        used = {node.id for node in ast.walk(tree) if isinstance(node, ast.Name)}
        uses.append(bool(used & names))
        if uses[-1]:  # the names it binds in the notebook's namespace carry the learner's work on
            names |= bound_names(tree)
    return uses


def bound_names(tree: ast.Module) -> set[str]:
    """The names a cell binds in the notebook's namespace (not a function's locals or a comprehension's)."""
    scopes = (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef, ast.Lambda, ast.ListComp, ast.SetComp,
              ast.DictComp, ast.GeneratorExp)  # fmt: skip
    bound, pending = set(), list(tree.body)
    while pending:
        node = pending.pop()
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
            bound.add(node.name)
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            bound.add(node.id)
        elif isinstance(node, ast.alias):
            bound.add((node.asname or node.name).split(".")[0])
        if not isinstance(node, scopes):
            pending += ast.iter_child_nodes(node)
    return bound


def up_to_the_learners_work(exercise: str, cells: list[str]) -> list[str]:
    """The cells up to the last one that uses the learner's work. The ones after it (03's comparison of the
    package's options) use the package alone and give the same output whatever the tasks hold: they are the
    solution's own cells, and its whole run, which runs every cell, runs them."""
    uses = learners_work(exercise, cells)
    last = max(i for i, used in enumerate(uses) if used)
    rest, solution = cells[last + 1:], code_cells(exercise)
    assert rest == solution[len(solution) - len(rest):], "the cells left out are the solution's"
    return cells[: last + 1]


def tasks_of(exercise: str) -> list[int]:
    return sorted(task for (name, task) in TASK_CELLS if name == exercise)


def verdicts(printed: str) -> list[tuple[int, str]]:
    """Each verdict line's task number and verdict, in order (``[correct] Task 2: ...`` is ``(2, "[correct]")``)."""
    found = [line.split(" Task ", 1) for line in printed.splitlines() if "] Task " in line]
    return [(int(rest.split(":")[0]), verdict) for verdict, rest in found]


def run_task(sources: list[str], names: dict | None = None) -> str:
    """Execute the cells in one namespace, as the kernel would, and return what they printed."""
    namespace: dict = {"__name__": "__main__", **(names or {})}
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        for source in sources:
            exec(compile(source, "<cell>", "exec"), namespace)  # noqa: S102 - the course's own cells
    return printed.getvalue()


def verdict_line(printed: str, task: int) -> str:
    lines = [line for line in printed.splitlines() if f"] Task {task}:" in line]
    assert len(lines) == 1, f"expected one verdict for task {task}, got: {printed!r}"
    return lines[0]


@pytest.fixture(autouse=True)
def quick_mode(monkeypatch):
    monkeypatch.setenv("DDPG_QUICK", "1")


def verdict_of(mutation: Mutation) -> str:
    sources = task_sources(mutation.exercise, mutation.task)
    changed = [i for i, source in enumerate(sources) if mutation.old in source and "def check_" not in source]
    assert len(changed) == 1, f"{mutation.old!r} should be in exactly one solution cell of the task"
    sources[changed[0]] = mutate(sources[changed[0]], mutation.old, mutation.new)
    return verdict_line(run_task(sources), mutation.task)


# The checks run with a learner's defaults (XLA on: a check that tells a dropped jit_compile=False from the
# default needs the default a learner has); their own agents pass jit_compile=False, so nothing compiles.
@pytest.mark.xla
@pytest.mark.parametrize("mutation", MUTATIONS, ids=lambda m: f"{m.exercise[:2]}-task{m.task}-{m.slip}")
def test_a_wrong_answer_is_not_called_correct(mutation):
    line = verdict_of(mutation)
    assert line.startswith(f"{mutation.verdict} Task {mutation.task}:"), line
    assert mutation.says in line, f"the message should say {mutation.says!r}: {line}"
    assert "\x1b" not in line, f"no terminal escape codes in a verdict: {line!r}"


@pytest.mark.xla
@pytest.mark.parametrize("answer", EQUIVALENTS, ids=lambda m: f"{m.exercise[:2]}-task{m.task}-{m.slip}")
def test_a_correct_answer_written_differently_is_called_correct(answer):
    line = verdict_of(answer)
    assert line.startswith(f"[correct] Task {answer.task}"), line


def test_every_task_has_at_least_three_wrong_answers():
    assert all(m.verdict != "[correct]" for m in MUTATIONS) and all(m.verdict == "[correct]" for m in EQUIVALENTS)
    for exercise, task in TASK_CELLS:
        slips = [m.slip for m in MUTATIONS if (m.exercise, m.task) == (exercise, task)]
        assert len(slips) >= 3, f"{exercise} task {task}: {slips}"
    ids = [(m.exercise, m.task, m.slip) for m in MUTATIONS + EQUIVALENTS]
    assert len(ids) == len(set(ids)), "each slip and each equivalent answer needs its own name"


@pytest.mark.parametrize("exercise", sorted(WHOLE_RUN))
def test_the_notebook_runs_to_the_end_with_a_wrong_answer(exercise, tmp_path, monkeypatch):
    """Every cell of the exercise up to the last that uses a task, the solutions in place and one of them wrong
    (``run_notebook_cells``)."""
    monkeypatch.chdir(tmp_path)  # where the notebook would write its files
    mutation = next(m for m in MUTATIONS if m.exercise == exercise and m.slip == WHOLE_RUN[exercise])
    notebook = jupytext.read(SOLUTIONS / f"{exercise}.py")
    cells = [cell.source for cell in notebook.cells
             if cell.cell_type == "code" and "solution" not in cell.metadata.get("tags", [])]  # fmt: skip
    holding = [i for i, source in enumerate(cells) if mutation.old in source and "def check_" not in source]
    assert len(holding) == 1
    cells[holding[0]] = mutate(cells[holding[0]], mutation.old, mutation.new)
    printed = run_notebook_cells(up_to_the_learners_work(exercise, cells))
    # the wrong task is not right yet; the untouched tasks still pass: the notebook, not only this test, judges fairly
    wanted = [(task, "[not right yet]" if task == mutation.task else "[correct]") for task in tasks_of(exercise)]
    assert verdicts(printed) == wanted, printed
    if exercise != "03_improvements":  # 03's comparison uses the package's versions and never waits
        assert "wait" in printed, "the cells that use the wrong task should say they wait for it"


@pytest.mark.parametrize("exercise", sorted(WHOLE_RUN))
def test_the_exercise_runs_to_the_end_as_handed_out(exercise, tmp_path, monkeypatch):
    """The generated exercise, nothing done yet, runs to its end (or to the last cell that uses a task): each
    check says its task is not done and the cells that use a task wait for it. (This replaced the exercises'
    nbval runs, a kernel each for the same cells, none of them with its output compared.)"""
    monkeypatch.chdir(tmp_path)
    printed = run_notebook_cells(up_to_the_learners_work(exercise, code_cells(exercise, ROOT / "exercises")))
    assert verdicts(printed) == [(task, "[not done yet]") for task in tasks_of(exercise)], printed
    if exercise != "03_improvements":  # 03's comparison uses the package's versions and never waits
        assert "wait" in printed, printed


@pytest.mark.parametrize("exercise", sorted(WHOLE_RUN))
def test_the_solution_runs_to_the_end_and_every_check_says_correct(exercise, tmp_path, monkeypatch):
    """The worked solution, every code cell in order, passes each of its own checks and runs to its end.
    (This replaced the solutions' nbval runs, a kernel each for the same cells; none of their cells had its
    output compared. The course notebooks still run in kernels under nbval.)"""
    monkeypatch.chdir(tmp_path)
    printed = run_notebook_cells(code_cells(exercise))
    assert verdicts(printed) == [(task, "[correct]") for task in tasks_of(exercise)], printed
    assert "wait" not in printed, printed
