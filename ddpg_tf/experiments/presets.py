"""Published settings as named presets: rl-baselines3-zoo's DDPG and TD3, and the TD3 paper's.

A preset is everything a run needs besides the seed: the agent's hyperparameters, the
settings of ``train`` (batch size, update rhythm, random warm-up) and the step budget.
Each number is the source's own; where the source is silent, the default of the library
it ran on (Stable-Baselines3 1.0 for the zoo, PyTorch for the TD3 authors' code), and
``SOURCES`` says which file. ``tests/test_presets.py`` reads every preset against these
documented values. The tutorial's defaults are untouched: a preset is asked for by name.

What a preset cannot copy, and so differs from its source:

* initial weights: Keras' Glorot-uniform, where PyTorch draws U(+-1/sqrt(fan_in));
* Adam's epsilon: Keras' 1e-7, PyTorch's 1e-8;
* time limits: the zoo's v1.0 runs stored a time-limit cut-off as a terminal state
  (SB3 1.0's ``remove_time_limit_termination=False``); this package bootstraps from it;
* task versions: the zoo published LunarLanderContinuous-v2 and Pendulum-v0; gymnasium
  1.x has LunarLander-v3 (``continuous=True``) and Pendulum-v1, with bugs fixed.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

import numpy as np

from ddpg_tf.checks import check_env_spaces

SOURCES = {
    "zoo": "rl-baselines3-zoo v1.0 (github.com/DLR-RM/rl-baselines3-zoo, commit a930f20, 2021-03-11): "
           "hyperparams/ddpg.yml and td3.yml, results in benchmark.md; what they leave out is "
           "Stable-Baselines3 1.0's default (batch_size 100, tau 0.005, TD3's policy_delay 2, "
           "target_policy_noise 0.2, target_noise_clip 0.5)",
    "td3-paper": "Fujimoto, van Hoof and Meger 2018, 'Addressing Function Approximation Error in Actor-Critic "
                 "Methods' (arXiv 1802.09477), as the code published with it runs (github.com/sfujim/TD3, "
                 "commit 32c6d47, 2018-02-22): main.py and TD3.py (Adam at PyTorch's default rate 1e-3)",
    "td3-authors": "The TD3 authors' code as it is now (github.com/sfujim/TD3, commit 34770cc, 2023-07-14): "
                   "main.py and TD3.py, tuned after the paper (its README says so)",
}  # fmt: skip


@dataclasses.dataclass(frozen=True)
class Published:
    """A published result: the mean return and its spread, and what the spread is over."""

    mean: float
    std: float
    spread_over: str


@dataclasses.dataclass(frozen=True)
class Preset:
    """One source's settings for DDPG or TD3 (on one task, or on any when ``env_id`` is ``None``).

    ``noise_fraction`` is the exploration noise's standard deviation as a fraction of the
    action half-range, as both sources state it; ``hyperparameters_for(env)`` turns it
    into the package's ``noise_stddev``, which is in action units.
    """

    name: str
    source: str
    algorithm: str
    hyperparameters: Mapping[str, Any]
    noise_fraction: float
    batch_size: int
    update_every: int | str
    warmup_steps: int
    env_id: str | None = None
    env_kwargs: Mapping[str, Any] = dataclasses.field(default_factory=dict)
    total_steps: int | None = None
    published: Published | None = None

    def hyperparameters_for(self, env: Any) -> dict[str, Any]:
        """The agent's keyword arguments on ``env``, the noise scaled to its action half-range."""
        _, _, low, high = check_env_spaces(env)
        half_ranges = (high - low) / 2.0
        if not np.allclose(half_ranges, half_ranges[0]):
            raise ValueError(f"preset {self.name!r} scales one noise level by the action half-range, and this task's "
                             f"half-ranges differ per dimension: {half_ranges}")  # fmt: skip
        return {**self.hyperparameters, "noise_stddev": self.noise_fraction * float(half_ranges[0])}

    def train_settings(self) -> dict[str, Any]:
        """``train``'s keyword arguments: batch size, update rhythm, warm-up, and the step budget."""
        return {"batch_size": self.batch_size, "update_every": self.update_every,
                "warmup_steps": self.warmup_steps, "max_total_steps": self.total_steps}  # fmt: skip

    def make_env(self) -> Any:
        """The task the preset was published for."""
        import gymnasium as gym

        if self.env_id is None:
            raise ValueError(f"preset {self.name!r} is for any task: make the environment yourself")
        return gym.make(self.env_id, **self.env_kwargs)

    def make_agent(self, env: Any, seed: int | None = None, fast: bool = True, agent_type: type | None = None,
                   **changes: Any) -> Any:  # fmt: skip
        """An agent for ``env`` with these settings (``changes`` override them)."""
        from ddpg_tf.algorithms.factory import make_agent

        return make_agent(env, fast, agent_type, **{**self.hyperparameters_for(env), "seed": seed, **changes})


TD3_CHANGES = {"twin_critics": True, "target_policy_noise": 0.2, "target_noise_clip": 0.5, "policy_delay": 2}

# The zoo's entries for both algorithms are the same on these three tasks (hyperparams/ddpg.yml
# and td3.yml at v1.0); the two algorithms differ only by TD3's three changes.
ZOO_COMMON = {
    "gamma": 0.98, "buffer_capacity": 200_000, "learning_starts": 10_000, "actor_lr": 1e-3, "critic_lr": 1e-3,
    "hidden_units": (400, 300), "critic_action_layer": 0, "tau": 0.005, "noise_type": "gaussian",
}  # fmt: skip
ZOO_TASKS = {  # the preset's task name: our environment id, its keywords, the zoo's id, n_timesteps
    "Pendulum": ("Pendulum-v1", {}, "Pendulum-v0", 20_000),
    "LunarLanderContinuous": ("LunarLander-v3", {"continuous": True}, "LunarLanderContinuous-v2", 300_000),
    "BipedalWalker": ("BipedalWalker-v3", {}, "BipedalWalker-v3", 1_000_000),
}
# benchmark.md at v1.0: one trained agent per row, its deterministic policy run for about
# 150 000 steps; the std is numpy's (population) over those evaluation episodes.
ZOO_PUBLISHED = {
    ("ddpg", "Pendulum"): (-152.099, 94.282, 750), ("td3", "Pendulum"): (-151.855, 90.227, 750),
    ("ddpg", "LunarLanderContinuous"): (230.217, 92.372, 556), ("td3", "LunarLanderContinuous"): (207.451, 67.562, 337),
    ("ddpg", "BipedalWalker"): (197.486, 141.580, 227), ("td3", "BipedalWalker"): (305.990, 56.886, 224),
}  # fmt: skip


def _zoo(algorithm: str, task: str) -> Preset:
    env_id, env_kwargs, zoo_name, steps = ZOO_TASKS[task]
    mean, std, episodes = ZOO_PUBLISHED[(algorithm, task)]
    changes = TD3_CHANGES if algorithm == "td3" else {}
    return Preset(
        name=f"zoo-{algorithm}-{task}", source=SOURCES["zoo"] + f"; the zoo's task: {zoo_name}", algorithm=algorithm,
        hyperparameters={**ZOO_COMMON, **changes}, noise_fraction=0.1, batch_size=100, update_every="episode",
        warmup_steps=10_000,  # SB3 acts uniformly at random until learning_starts
        env_id=env_id, env_kwargs=env_kwargs, total_steps=steps,
        published=Published(mean, std, f"{episodes} test episodes of one trained agent (population std)"),
    )  # fmt: skip


PRESETS: dict[str, Preset] = {
    preset.name: preset for preset in [_zoo(algorithm, task) for task in ZOO_TASKS for algorithm in ("ddpg", "td3")]
}
PRESETS["td3-paper"] = Preset(
    name="td3-paper", source=SOURCES["td3-paper"], algorithm="td3",
    hyperparameters={"gamma": 0.99, "buffer_capacity": 1_000_000, "learning_starts": 0, "actor_lr": 1e-3,
                     "critic_lr": 1e-3, "hidden_units": (400, 300), "critic_action_layer": 0, "tau": 0.005,
                     "noise_type": "gaussian", **TD3_CHANGES},
    # N(0, 0.1) exploration: absolute in that code, a fraction of max_action since its 2018-09 fix (the same on
    # MuJoCo's [-1, 1] actions); it trains after each episode, from the first
    noise_fraction=0.1, batch_size=100, update_every="episode",
    warmup_steps=10_000,  # "start_timesteps": purely random actions first
)  # fmt: skip
PRESETS["td3-authors"] = Preset(
    name="td3-authors", source=SOURCES["td3-authors"], algorithm="td3",
    hyperparameters={"gamma": 0.99, "buffer_capacity": 1_000_000, "learning_starts": 25_000, "actor_lr": 3e-4,
                     "critic_lr": 3e-4, "hidden_units": (256, 256), "critic_action_layer": 0, "tau": 0.005,
                     "noise_type": "gaussian", **TD3_CHANGES},
    noise_fraction=0.1, batch_size=256, update_every=1,  # one gradient step per environment step
    warmup_steps=25_000,  # random actions, and no training, for the first start_timesteps
)  # fmt: skip


def preset(name: str) -> Preset:
    """The preset called ``name`` (``PRESETS`` lists them); an unknown name lists the known ones."""
    if name not in PRESETS:
        raise ValueError(f"unknown preset {name!r}; known: {sorted(PRESETS)}")
    return PRESETS[name]


def run_preset(
    name: str,
    seed: int,
    *,
    test_episodes: int = 100,
    eval_every: int | None = None,
    eval_episodes: int = 10,
    total_steps: int | None = None,
    checkpoint_dir: str | None = None,
    fast: bool = True,
    timeouts_as_terminal: bool = False,
    agent_type: type | None = None,
    **changes: Any,
) -> dict[str, Any]:
    """Train and test one seed with a preset (``ddpg_tf.analysis.evaluation.train_and_test``); picklable.

    :param total_steps: the step budget (default: the preset's).
    :param checkpoint_dir: checkpoint there, and resume from there when called again.
    :param timeouts_as_terminal: store time-limit cut-offs as terminal, as the zoo's SB3 1.0
        runs did (``train``'s option; recorded in the result's ``train_settings``).
    :param agent_type: your own agent class (``make_agent``'s), importable by name for ``run_jobs``.
    :param changes: hyperparameters that override the preset's (for tests and studies).
    :return: ``train_and_test``'s record, with the preset's name, the seed and the settings used.
    """
    from ddpg_tf.analysis.evaluation import train_and_test

    chosen = preset(name)
    env = chosen.make_env()
    hyperparameters = {**chosen.hyperparameters_for(env), **changes}
    env.close()
    settings = chosen.train_settings()
    if total_steps is not None:
        settings["max_total_steps"] = int(total_steps)
    if settings["max_total_steps"] is None:
        raise ValueError(f"preset {name!r} has no step budget: give total_steps")
    if timeouts_as_terminal:
        settings["timeouts_as_terminal"] = True
    outcome = train_and_test(chosen.env_id, seed, hyperparameters=hyperparameters, env_kwargs=chosen.env_kwargs,
                             test_episodes=test_episodes, eval_every=eval_every, eval_episodes=eval_episodes,
                             checkpoint_dir=checkpoint_dir, fast=fast, agent_type=agent_type, **settings)  # fmt: skip
    used = {**hyperparameters, "hidden_units": list(hyperparameters.get("hidden_units", (400, 300)))}
    return {"preset": name, "seed": seed, "hyperparameters": used, "train_settings": settings, **outcome}
