"""Every hyperparameter of ``DDPGAgent``, defined once.

The agent's keyword arguments, the ``config.json`` it saves, the command line's
flags with their ``--help`` text, and the names a sweep may vary are all read from
the ``Hyperparameters`` dataclass below, so adding or renaming one is one edit here.
Defaults are the tutorial's where it has one; the other options are off by default.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Mapping, Sequence
from typing import Any

NOISE_TYPE_CHOICES = ("gaussian", "ou", "parameter")

# Set to 0, the default of ``jit_compile`` is False for the processes that inherit it.
JIT_COMPILE_VARIABLE = "DDPG_TF_JIT_COMPILE"


def default_jit_compile() -> bool:
    """True (XLA) unless ``DDPG_TF_JIT_COMPILE=0``: the test suite's way to skip compiling where it checks logic.

    Compiling an agent's XLA programs takes seconds, the short runs of a test milliseconds,
    so most tests would spend their time in the compiler; ``make test`` turns XLA off by
    default and keeps it on in the tests that check the compiled agents (``pytest.mark.xla``).
    An agent given ``jit_compile=`` explicitly is not affected.
    """
    value = os.environ.get(JIT_COMPILE_VARIABLE, "1")
    if value not in ("0", "1"):
        raise ValueError(f"{JIT_COMPILE_VARIABLE} must be 0 or 1, got {value!r}")
    return value == "1"


def _field(default: Any, help: str, **metadata: Any) -> Any:
    """A dataclass field whose ``help`` documents it here, in ``--help`` and in the docs (a callable: its factory)."""
    if callable(default):
        return dataclasses.field(default_factory=default, metadata={"help": help, **metadata})
    if isinstance(default, list | tuple):
        return dataclasses.field(default_factory=lambda: tuple(default), metadata={"help": help, **metadata})
    return dataclasses.field(default=default, metadata={"help": help, **metadata})


@dataclasses.dataclass(frozen=True)
class Hyperparameters:
    """The settings of a DDPG agent, checked when made.

    Units: learning rates per Adam step; ``gamma`` per environment step; ``tau`` per
    gradient step; noise scales in the action's own units (the tutorial's 0.2 is
    absolute, whatever the action range); capacities in transitions.
    """

    actor_lr: float = _field(0.001, "Adam learning rate of the actor (tutorial: 0.001)")
    critic_lr: float = _field(0.002, "Adam learning rate of the critic (tutorial: 0.002)")
    gamma: float = _field(0.99, "discount per environment step, in [0, 1]")
    tau: float = _field(0.005, "soft target update rate per gradient step, in (0, 1]")
    noise_stddev: float = _field(0.2, "exploration noise scale in action units (parameter noise: its target "
                                 "distance in action space)")  # fmt: skip
    noise_type: str = _field("gaussian", "exploration: gaussian (tutorial), ou (Ornstein-Uhlenbeck, the DDPG "
                             "paper's) or parameter (adaptive parameter-space noise)",
                             choices=NOISE_TYPE_CHOICES)  # fmt: skip
    noise_decay: float = _field(1.0, "noise scale multiplied by this after every episode, in (0, 1]; 1: constant")
    min_noise_stddev: float = _field(0.0, "floor the decaying noise scale never goes below")
    buffer_capacity: int = _field(100000, "replay buffer size in transitions; the oldest are overwritten")
    learning_starts: int = _field(0, "no gradient step before the buffer has received this many transitions "
                                  "(rl-baselines3-zoo: 10000); 0: from the first full batch, "
                                  "the tutorial's")  # fmt: skip
    hidden_units: tuple[int, ...] = _field((400, 300), "hidden layer widths of actor and critic (tutorial: 400 300)")
    critic_action_layer: int = _field(1, "where the action enters the critic: 1 after its first hidden layer "
                                      "(the tutorial's and the DDPG paper's), 0 at its input beside the state "
                                      "(the TD3 paper's and Stable-Baselines3's)")  # fmt: skip
    layer_norm: bool = _field(False, "layer normalisation after each hidden Dense layer (Ba et al. 2016)")
    final_layer_init: float | None = _field(None, "weights and biases of the actor's and the critic's output layers "
                                            "drawn from U(-w, w) (the DDPG paper: 0.003); None: Keras' default "
                                            "(Glorot uniform, zero bias), the tutorial's", type=float)  # fmt: skip
    critic_weight_decay: float = _field(0.0, "L2 penalty critic_weight_decay * sum(w**2) over the critic's kernels, "
                                        "added to its loss (the DDPG paper: 0.01; PyTorch's Adam weight_decay and "
                                        "Baselines' l2_regularizer of the same value decay half as fast); 0: none, "
                                        "the tutorial's")  # fmt: skip
    prioritized_replay: bool = _field(False, "sample by TD error (Schaul et al. 2015) instead of uniformly")
    per_alpha: float = _field(0.6, "prioritized replay: how strongly priorities skew sampling, in [0, 1]")
    per_beta: float = _field(0.4, "prioritized replay: initial importance-weight exponent, annealed to 1")
    per_beta_steps: int = _field(100000, "prioritized replay: batches over which beta anneals to 1")
    twin_critics: bool = _field(False, "TD3's clipped double-Q: two critics, the Bellman target takes the smaller "
                                "of their target estimates (Fujimoto et al. 2018)")  # fmt: skip
    target_policy_noise: float = _field(0.0, "TD3's target policy smoothing (TD3: 0.2): std of Gaussian noise on the "
                                        "target action, as a fraction of the action half-range; 0: off")  # fmt: skip
    target_noise_clip: float = _field(0.5, "that smoothing noise is clipped to +- this fraction of the half-range "
                                      "(TD3: 0.5)")  # fmt: skip
    policy_delay: int = _field(1, "TD3's delayed updates (TD3: 2): the actor and the target networks change every "
                               "this many critic steps; 1: every step, as DDPG")  # fmt: skip
    jit_compile: bool = _field(default_jit_compile, "compile the update and the policy with XLA (the default "
                               f"is False where the environment sets {JIT_COMPILE_VARIABLE}=0)")
    split_action_gradient: bool = _field(False, "speed: the critic's gradient at its action input as a product of "
                                         "its own, so the actor's step skips the rest of the joined input's "
                                         "gradient, which it does not use ((64 x 300) @ (300 x 401) with the "
                                         "tutorial's sizes); the same gradient summed in another order, so runs "
                                         "differ from the default's in their digits")  # fmt: skip
    seed: int | None = _field(None, "seed of weights, noise and replay sampling; None: drawn from numpy's "
                              "global generator, so keras.utils.set_random_seed(n) reproduces a run")  # fmt: skip

    def __post_init__(self) -> None:
        object.__setattr__(self, "hidden_units", tuple(int(units) for units in self.hidden_units))
        problems = []
        if not 0.0 <= self.gamma <= 1.0:
            problems.append(f"gamma must be in [0, 1], got {self.gamma}")
        if not 0.0 < self.tau <= 1.0:
            problems.append(f"tau must be in (0, 1], got {self.tau}")
        if self.actor_lr <= 0 or self.critic_lr <= 0:
            problems.append(f"learning rates must be > 0, got actor_lr={self.actor_lr}, critic_lr={self.critic_lr}")
        if self.noise_type not in NOISE_TYPE_CHOICES:
            problems.append(f"noise_type must be one of {list(NOISE_TYPE_CHOICES)}, got {self.noise_type!r}")
        if self.noise_stddev < 0 or self.min_noise_stddev < 0:
            problems.append(f"noise scales must be >= 0, got {self.noise_stddev} and {self.min_noise_stddev}")
        if not 0.0 < self.noise_decay <= 1.0:
            problems.append(f"noise_decay must be in (0, 1], got {self.noise_decay}")
        if self.buffer_capacity < 1:
            problems.append(f"buffer_capacity must be >= 1, got {self.buffer_capacity}")
        if not self.hidden_units or min(self.hidden_units) < 1:
            problems.append(f"hidden_units needs at least one positive width, got {self.hidden_units}")
        if int(self.critic_action_layer) != self.critic_action_layer or not (
            0 <= self.critic_action_layer <= len(self.hidden_units)
        ):
            problems.append(f"critic_action_layer must be a whole number from 0 (the input) to "
                            f"{len(self.hidden_units)} (after the last hidden layer), "
                            f"got {self.critic_action_layer}")  # fmt: skip
        if int(self.learning_starts) != self.learning_starts or not 0 <= self.learning_starts <= self.buffer_capacity:
            problems.append(f"learning_starts must be a whole number from 0 to buffer_capacity "
                            f"({self.buffer_capacity}), got {self.learning_starts}")  # fmt: skip
        if not (0.0 <= self.per_alpha <= 1.0 and 0.0 <= self.per_beta <= 1.0):
            problems.append(f"per_alpha and per_beta must be in [0, 1], got {self.per_alpha}, {self.per_beta}")
        if self.final_layer_init is not None and not self.final_layer_init > 0:
            problems.append(f"final_layer_init must be > 0 or None, got {self.final_layer_init}")
        if self.critic_weight_decay < 0:
            problems.append(f"critic_weight_decay must be >= 0, got {self.critic_weight_decay}")
        if self.target_policy_noise < 0 or self.target_noise_clip < 0:
            problems.append(f"target_policy_noise and target_noise_clip must be >= 0, got {self.target_policy_noise}, "
                            f"{self.target_noise_clip}")  # fmt: skip
        if int(self.policy_delay) != self.policy_delay or self.policy_delay < 1:
            problems.append(f"policy_delay must be an integer >= 1, got {self.policy_delay}")
        if problems:
            raise ValueError("; ".join(problems))

    @property
    def is_td3(self) -> bool:
        """True when any of TD3's three changes is on."""
        return self.twin_critics or self.target_policy_noise > 0 or self.policy_delay > 1

    @classmethod
    def td3(cls, **changes: Any) -> Hyperparameters:
        """TD3 as its paper sets it (``TD3_PAPER_SETTINGS``), with ``changes``."""
        return cls(**{**TD3_PAPER_SETTINGS, **changes})

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """The hyperparameters' names, in definition order."""
        return tuple(field.name for field in dataclasses.fields(cls))

    @classmethod
    def defaults(cls) -> dict[str, Any]:
        """Each hyperparameter's default value."""
        return dataclasses.asdict(cls())

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> Hyperparameters:
        """Like ``Hyperparameters(**values)``, but an unknown name is a ValueError that lists the known ones."""
        unknown = sorted(set(values) - set(cls.names()))
        if unknown:
            raise ValueError(f"unknown hyperparameter(s) {unknown}; known: {sorted(cls.names())}")
        return cls(**values)

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-ready values (``hidden_units`` as a list), as saved in ``config.json``."""
        values = dataclasses.asdict(self)
        values["hidden_units"] = list(self.hidden_units)
        return values

    def replace(self, **changes: Any) -> Hyperparameters:
        return dataclasses.replace(self, **changes)


# Options that only some agent classes implement, and the class to use for each.
# TD3's three changes as Fujimoto et al. (2018) set them: twin critics, target smoothing noise
# 0.2 clipped at 0.5 (fractions of the action half-range), the actor every second critic step.
TD3_PAPER_SETTINGS = {"twin_critics": True, "target_policy_noise": 0.2, "target_noise_clip": 0.5, "policy_delay": 2}

OPTION_HOMES = {
    "twin_critics": "TD3Agent", "target_policy_noise": "TD3Agent", "target_noise_clip": "TD3Agent",
    "policy_delay": "TD3Agent", "prioritized_replay": "PrioritizedDDPGAgent",
    "split_action_gradient": "FastDDPGAgent (ddpg_tf.fast)",
}  # fmt: skip


def options_in_use(config: Hyperparameters) -> list[str]:
    """The options of ``OPTION_HOMES`` that ``config`` sets away from their defaults: what its class must handle."""
    defaults = Hyperparameters.defaults()
    return [name for name in OPTION_HOMES if getattr(config, name) != defaults[name]]


def check_options_belong(config: Hyperparameters, class_name: str, handles: frozenset[str]) -> None:
    """Refuse a setting the agent class would silently ignore (``handles``: the options it implements)."""
    for name in options_in_use(config):
        if name not in handles:
            raise ValueError(f"{name}={getattr(config, name)!r} is not an option of {class_name}: use "
                             f"{OPTION_HOMES[name]}, or ddpg_tf.make_agent(..., {name}=...), which picks the class "
                             "from the settings")


def _field_named(name: str) -> dataclasses.Field:
    return next(field for field in dataclasses.fields(Hyperparameters) if field.name == name)


def describe(name: str) -> str:
    """The one-line meaning of a hyperparameter, as ``--help`` prints it."""
    return _field_named(name).metadata["help"]


def field_type(name: str) -> type:
    """The type a command-line value of this hyperparameter is read as."""
    return _field_named(name).metadata.get("type") or type(Hyperparameters.defaults()[name])


def field_choices(name: str) -> Sequence[str] | None:
    return _field_named(name).metadata.get("choices")
