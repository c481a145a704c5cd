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
# # Exercise 1 · Hyperparameters: learning rates, tau and exploration noise
#
# The tutorial's agent uses actor lr 0.001, critic lr 0.002, tau 0.005 and Gaussian action
# noise of standard deviation 0.2. Are those good values for Pendulum-v1, and how much do
# they matter? One training run cannot say: two seeds of the same settings can differ by
# hundreds of reward points. So the experiment here is a **sweep**:
#
# * change **one** hyperparameter at a time, keep the others at the tutorial's defaults;
# * train each value on **several seeds**;
# * score each run by its **final test return**: the mean of noise-free episodes on
#   environment seeds it never trained on, so exploration noise does not blur the score;
# * plot the final return against each value, one dot per seed.
#
# **Your tasks**
#
# 1. `final_test_return(hyperparameters, seed, episodes)`: train a fresh agent, return its test mean.
# 2. `run_sweep(values, seeds, evaluate)`: the one-at-a-time loop, running each distinct
#    setting once (the default value appears in every row of the sweep).
# 3. Read the plot and write down your conclusions.
#
# The budget is short on purpose (40 episodes, where the defaults have learned on every seed
# we tried), so that the sweep runs in minutes and the differences in learning speed show.

# %%
# %matplotlib inline
import gymnasium as gym
import numpy as np
from IPython.display import display

from ddpg_tf import DDPGAgent, test_agent, train
from ddpg_tf.course import budget
from ddpg_tf.course.exercise import check, check_tested, runs_recorded, settings_of, update_every_used
from ddpg_tf.experiments.sweep import plot_sweep, summarise

EPISODES = budget(40, 1)
TEST_EPISODES = budget(5, 3)  # the quick mode's check still needs three: a mean, a median and a sum differ
SEEDS = budget([0, 1, 2], [0])

# %% [markdown]
# ## Task 1: one trial
#
# Make `Pendulum-v1`, build the agent with `DDPGAgent.from_env(env, seed=seed, **hyperparameters)`,
# train it for `episodes` episodes with `train(..., seed=seed, update_every=50, verbose=False)`
# (50 gradient steps every 50 environment steps: as many updates as the tutorial's rhythm,
# faster), then return the mean of `TEST_EPISODES` episodes of
# `test_agent(..., seed=10_000 + seed, verbose=False)`: noise-free episodes of the trained
# agent, from start states the training never saw.

# %%
def final_test_return(hyperparameters: dict, seed: int, episodes: int = EPISODES) -> float:
    ### BEGIN SOLUTION
    env = gym.make("Pendulum-v1")
    agent = DDPGAgent.from_env(env, seed=seed, **hyperparameters)
    train(agent, env, num_episodes=episodes, seed=seed, update_every=50, verbose=False)
    tests = test_agent(agent, env, episodes=TEST_EPISODES, seed=10_000 + seed, verbose=False)
    return float(np.mean(tests))
    ### END SOLUTION


# %%
def check_final_test_return():
    # no XLA compilation, small networks and no gradient step (learning_starts above the run's 400 steps): a quick
    # run, since what it checks (what was built, trained and tested, and how) does not depend on learning
    changed = {"actor_lr": 0.01, "noise_stddev": 0.5, "jit_compile": False, "hidden_units": (32,),
               "learning_starts": 1000}
    with runs_recorded() as run:  # the agents built and every episode run (reset seeds, actions) in the call
        first = final_test_return(changed, seed=3, episodes=2)
    assert isinstance(first, float), f"return a float (float(np.mean(...))), got {type(first).__name__}"
    assert run.agents, "final_test_return should build its own fresh agent, DDPGAgent.from_env(...)"
    agent = run.agents[-1]
    got = settings_of(agent, changed)  # a list given as hidden_units reads as the tuple
    assert got == changed, (
        f"final_test_return({changed}, ...) built an agent with {got}: pass the hyperparameters to the "
        "agent, all of them, DDPGAgent.from_env(env, seed=seed, **hyperparameters)"
    )
    assert agent.config.seed == 3, (
        f"seed=3 built an agent with seed {agent.config.seed}: DDPGAgent.from_env(env, seed=seed, ...)")
    assert len(agent.buffer) == 400, (
        f"episodes=2 should train 2 episodes of 200 steps, but the agent stored {len(agent.buffer)} transitions: "
        "train(..., num_episodes=episodes, ...)"
    )
    training = run.training()
    assert training and training[0].seed == 3, (
        f"the training's first episode started from seed {training[0].seed if training else None}, expected 3 "
        "(the same call should give the same result): train(..., seed=seed, ...)"
    )
    rhythm = update_every_used(agent)
    assert rhythm == [50], (
        f"train ran with update_every={rhythm[0] if len(rhythm) == 1 else rhythm}, the task asks for 50 gradient "
        "steps every 50 environment steps (as many updates, faster): train(..., update_every=50, ...)"
    )
    check_tested(run, agent, first, episodes=TEST_EPISODES, first_seed=10_003,
                 call="test_agent(agent, env, episodes=TEST_EPISODES, seed=10_000 + seed, verbose=False)")
    assert -2000 < first <= 0, f"a Pendulum return lies between about -1700 and 0, got {first}"


ok_task1 = check("Task 1: final_test_return", check_final_test_return)

# %% [markdown]
# ## Task 2: the sweep loop
#
# `values` maps a hyperparameter name to the values to try, e.g. `{"tau": [0.001, 0.005, 0.05]}`.
# Return one record per (name, value, seed), in that order, as a dict
# `{"parameter": name, "value": value, "seed": seed, "final_return": ...}`. Call
# `evaluate(hyperparameters, seed)` only once per distinct setting: a value equal to the
# default (`DEFAULTS[name]`) is the same run as the plain defaults, `{}`, on that seed.

# %%
DEFAULTS = {"actor_lr": 0.001, "critic_lr": 0.002, "tau": 0.005, "noise_stddev": 0.2}


def run_sweep(values: dict, seeds: list, evaluate=final_test_return) -> list[dict]:
    ### BEGIN SOLUTION
    done = {}
    records = []
    for name, options in values.items():
        for value in options:
            for seed in seeds:
                setting = {} if value == DEFAULTS.get(name) else {name: value}
                key = (tuple(sorted(setting.items())), seed)
                if key not in done:
                    done[key] = evaluate(setting, seed)
                records.append({"parameter": name, "value": value, "seed": seed, "final_return": done[key]})
    return records
    ### END SOLUTION


# %%
def check_run_sweep():
    calls = []
    weight = {"tau": 1000.0, "noise_stddev": 3000.0}  # each its own effect: equal values of two names score apart

    def score(hyperparameters, seed):
        return -100.0 * seed - sum(weight[name] * value for name, value in hyperparameters.items())

    def fake_evaluate(hyperparameters, seed):
        calls.append((dict(hyperparameters), seed))
        return score(hyperparameters, seed)

    # tau 0.002 is critic_lr's default, not tau's; tau and noise_stddev share the value 0.05; the seeds 2 and 5 are
    # not their positions 0 and 1: an answer that confuses any of these makes other calls than the right one
    values = {"tau": [0.002, 0.005, 0.05], "noise_stddev": [0.2, 0.05]}
    seeds = [2, 5]
    records = run_sweep(values, seeds, evaluate=fake_evaluate)
    assert isinstance(records, list), f"return a list of records, got {type(records).__name__}"
    keys = {"parameter", "value", "seed", "final_return"}
    assert all(isinstance(r, dict) and set(r) == keys for r in records), (
        f"each record should be a dict with the keys {sorted(keys)}, got {records[:2]}"
    )
    order = [(r["parameter"], r["value"], r["seed"]) for r in records]
    expected = [(name, value, seed) for name, vs in values.items() for value in vs for seed in seeds]
    positions = sorted({key[2] for key in order}) == list(range(len(seeds)))
    assert order == expected, f"records should come as {expected}, got {order}" + (
        f": the records' seeds are the positions 0 to {len(seeds) - 1} in the list, not the seeds {seeds}; loop "
        "over the seeds themselves, for seed in seeds" if positions else "")

    def setting(name, value):
        return {} if value == DEFAULTS[name] else {name: value}

    needed = []  # the distinct runs the records need, in order
    for name, value, seed in order:
        if (setting(name, value), seed) not in needed:
            needed.append((setting(name, value), seed))
    ran = f"evaluate ran {len(calls)} times; the {len(records)} records need {len(needed)} distinct runs"
    as_default = [(h, seed) for h, seed in calls if any(h == {name: DEFAULTS[name]} for name in values)]
    assert not as_default, (
        f"{ran}: evaluate got {as_default[0][0]}, a default value, which is the same run as the plain defaults: "
        "evaluate {} for it (tau=0.005 and noise_stddev=0.2 are both the defaults, {}, on each seed)"
    )
    missing = [run for run in needed if run not in calls]
    if missing:
        wanted, seed = missing[0]
        name, value, _ = next(key for key in order if (setting(*key[:2]), key[2]) == missing[0])
        got = next(r["final_return"] for r in records if (r["parameter"], r["value"], r["seed"]) == (name, value, seed))
        source = next(((h, s) for h, s in calls if score(h, s) == got), None)
        why = (
            "" if source is None else
            f": the cache key must include the seed (it got seed {source[1]}'s result)"
            if source[0] == wanted else
            f": it ran as the plain defaults, {{}}, but the default of {name} is {DEFAULTS[name]}; compare the value "
            f"with DEFAULTS[name], the default of that hyperparameter" if source[0] == {} else
            f": it got the result of {source[0]} on seed {source[1]}; the cache key must name the hyperparameter, "
            "not only its value"
        )
        raise AssertionError(f"{ran}, and {wanted} on seed {seed} (for {name}={value}) never ran{why}")
    repeated = next((run for run in calls if calls.count(run) > 1), None)
    assert repeated is None, (
        f"{ran}: {repeated[0]} on seed {repeated[1]} ran {calls.count(repeated)} times (tau=0.005 and "
        "noise_stddev=0.2 are both the defaults, {}, on each seed). Keep the results in one dict, made before the "
        "loops, keyed on the setting evaluated ({} for a default) and the seed, and call evaluate only for a key "
        "not in it"
    )
    assert len(calls) == len(needed), f"{ran}, and evaluate got {calls}: evaluate only the settings the records need"
    returns = [r["final_return"] for r in records]
    wanted = [score(setting(name, value), seed) for name, value, seed in order]
    assert returns == wanted, (
        f"each record's final_return should be what evaluate returned for its setting and seed: "
        f"expected {wanted}, got {returns}"
    )


ok_task2 = check("Task 2: run_sweep", check_run_sweep)

# %% [markdown]
# ## The sweep
#
# Three values per hyperparameter, spread by factors of about ten around the default (tau
# and the noise by less, since they have natural ranges), on three seeds: 27 distinct runs.
# The whole notebook took about a quarter of an hour on a 2-core CPU here, beside other work.
# In the quick test mode it is one episode on one seed, two values of one of them.

# %%
VALUES = budget(
    {"actor_lr": [0.0001, 0.001, 0.01], "critic_lr": [0.0002, 0.002, 0.02],
     "tau": [0.001, 0.005, 0.05], "noise_stddev": [0.05, 0.2, 0.5]},
    {"actor_lr": [0.001, 0.01]},  # quick mode (tests): two values of one of them, the same code
)
if ok_task1 and ok_task2:
    records = run_sweep(VALUES, SEEDS)
else:
    records = None
    print("Tasks 1 and 2 are not both [correct] yet: the sweep, its table and its plot wait for them.")

# %%
if records is not None:
    print(f"{'hyperparameter':>14} | {'value':>7} | mean ± std over seeds | per seed")
    for row in summarise(records):
        per_seed = [round(r["final_return"]) for r in records
                    if r["parameter"] == row["parameter"] and r["value"] == row["value"]]
        print(f"{row['parameter']:>14} | {row['value']:>7g} | {row['mean']:8.1f} ± {row['std']:6.1f}  | {per_seed}")

# %%
if records is not None:
    figure = plot_sweep(records, f"Pendulum-v1: final test return after {EPISODES} episodes "
                                 f"({len(SEEDS)} seeds; each dot one seed)")
    display(figure)

# %% [markdown]
# ## Task 3: your conclusions
#
# Look at the table and the plot. For each hyperparameter: does the default sit in a good
# range? Which direction hurts, and does it hurt every seed or only some? Which differences
# are larger than the spread between seeds, and which would you not trust from three seeds?
# Write your answer in a markdown cell here.

# %% [markdown] tags=["solution"]
# ## What this sweep measured
#
# Pendulum-v1, three seeds, five noise-free test episodes each: the table and the figure
# above, from one run.
#
# * **The defaults sit in a good range.** No value beat them by more than the spread between
#   seeds: the defaults test at -126.3 ± 23.5 (the table's mean ± std over the seeds), and
#   the best other value, `actor_lr=0.0001`, at -126.2.
# * **Compare seed by seed.** Most of that spread is the test start states, not the
#   training: each seed's test episodes start from the same states whatever the
#   hyperparameter, and the per-seed lists move together. A difference that holds on every
#   seed means more than one in the means.


# %% [markdown] tags=["solution"]
# ### Values too large or too small
#
# * **Too large an actor learning rate breaks learning**: `actor_lr=0.01` failed on all three
#   seeds, the clearest effect in the sweep. The actor follows the critic's gradient, and big
#   steps on a critic that is still wrong throw the policy far off, so it never gathers the
#   data that would fix the critic.
# * **Too slow a critic or target slows learning within this budget**: `critic_lr=0.0002`
#   learned on one seed of three and `tau=0.001` on none (part-way there). Both make the
#   Bellman targets follow the data more slowly; whether they catch up with more episodes
#   needs a longer budget, not a conclusion from this one.
# * **Faster than the defaults cost a seed or two**: `critic_lr=0.02` lost one and
#   `tau=0.05` two (the table's per-seed lists).
# * **The noise barely mattered here**: neither the smaller nor the larger `noise_stddev`
#   lost a seed. With actions in $[-2, 2]$ even 0.5 is small, and Pendulum's reward is dense;
#   exercise 2 shows a task where the noise decides everything.
#
# What three seeds cannot say: anything about differences of a few tens of points, or
# about how the values rank with a larger budget. What they do say: `actor_lr=0.01` is out
# of range, and a slower critic or target needs more episodes than the defaults.

# %% [markdown]
# ## Scaling the sweep out
#
# The loop above runs one trial after another, which is right for a laptop and for
# learning. The same sweep is in the package as `ddpg_tf.experiments.sweep.sweep(VALUES, SEEDS)`, and
# on **Ray Tune** as `ddpg_tf.experiments.tune.tune_sweep(VALUES, SEEDS)`, which returns the same
# records (a seed gives the same result on either). Ray is an optional extra:
#
# ```bash
# pip install -r requirements-ray.txt
# make sweep-ray                       # Ray started on this machine, one trial per core
# make sweep-ray RAY_ADDRESS=auto      # on a node of a running Ray cluster: trials spread over it
# python -m ddpg_tf sweep --engine ray --address ray://head:10001 --param tau=0.001,0.005,0.05
# ```
#
# Each trial is independent, so a cluster with *n* free cores runs *n* of them at once; the
# sweep that takes a quarter of an hour here becomes as long as its slowest trial. Tune
# also offers what a grid cannot: random or Bayesian search over ranges, and schedulers
# such as ASHA that stop poor trials early, which matters once a trial is an hour, not
# half a minute.
