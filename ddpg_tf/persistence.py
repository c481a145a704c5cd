"""Saving and loading a whole agent: networks, optimizers, replay buffer, noise and settings.

A saved agent is a folder: ``weights.npz`` (every network's and optimizer's
variables), ``buffer.npz`` (the replay buffer and its position), ``config.json``
(sizes, bounds, hyperparameters, the noise's and the sampler's generator states)
and ``actor.keras``, which ``keras.models.load_model`` can read on its own. Plain
arrays and JSON, no pickle: loading a file never runs code from it.
"""

from __future__ import annotations

import json
import os
import zipfile
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from ddpg_tf.agent import DDPGAgent

class Persistence:
    """The agent's ``save``, ``load``, ``restore`` and ``export_actor`` (``DDPGAgent`` inherits them)."""

    def save(self, path: str | os.PathLike) -> Path:
        """Write the agent to the folder ``path``: networks, optimizers, buffer and settings."""
        return save_agent(self, path)

    @classmethod
    def load(cls, path: str | os.PathLike) -> DDPGAgent:
        """Rebuild an agent saved by ``save``; it acts and trains on exactly where it stopped."""
        return load_agent(cls, path)

    def restore(self, path: str | os.PathLike) -> None:
        """Load a saved agent's state into this one (same sizes and bounds), e.g. to resume training."""
        restore_agent(self, path)

    def export_actor(self, path: str | os.PathLike) -> Path:
        """The actor as a TensorFlow SavedModel: ``tf.saved_model.load(path).serve(states)`` gives its actions."""
        self.actor.export(str(path), verbose=False)
        return Path(path)

    @property
    def hyperparameters(self) -> dict[str, Any]:
        """The agent's settings as a plain dict (what ``config.json`` saves), ``gamma`` and ``tau`` as now set."""
        return self.config.to_dict()


SAVE_FORMAT = "ddpg_tf-agent"
SAVE_VERSION = 1
OPTIMIZERS = ("actor_optimizer", "critic_optimizer")
COUNTERS = ("critic_steps", "smoothing_seed")  # TD3's delay and smoothing-noise state


def save_agent(agent: DDPGAgent, path: str | os.PathLike) -> Path:
    """Write ``agent`` to the folder ``path`` (created if needed) and return it."""
    folder = Path(path)
    folder.mkdir(parents=True, exist_ok=True)
    arrays: dict[str, np.ndarray] = {}
    for name, model in agent.networks().items():
        for i, weight in enumerate(model.get_weights()):
            arrays[f"{name}/{i}"] = weight
    for name in OPTIMIZERS:
        for i, variable in enumerate(getattr(agent, name).variables):
            arrays[f"{name}/{i}"] = np.asarray(variable)
    for name in COUNTERS:
        if hasattr(agent, name):
            arrays[f"counters/{name}"] = np.asarray(getattr(agent, name))
    np.savez(folder / "weights.npz", **arrays)
    np.savez(folder / "buffer.npz", **agent.buffer.state_dict())
    agent.actor.save(folder / "actor.keras")
    config = {
        "format": SAVE_FORMAT,
        "version": SAVE_VERSION,
        "agent_class": type(agent).__name__,
        "state_dim": agent.state_dim,
        "action_dim": agent.action_dim,
        "action_high": agent.action_high.tolist(),
        "action_low": agent.action_low.tolist(),
        "hyperparameters": agent.hyperparameters,
        "noise": agent.noise.state(),
        "buffer_rng": agent.buffer.rng.bit_generator.state,
    }
    (folder / "config.json").write_text(json.dumps(config, indent=2))
    return folder


def load_agent(cls: type[DDPGAgent], path: str | os.PathLike) -> DDPGAgent:
    """Rebuild an agent saved by ``save_agent``; it acts and trains on exactly where it stopped.

    ``cls`` is used if it implements the saved settings; otherwise the imported class that
    does (see ``implementing_class``): ``DDPGAgent.load`` loads a saved TD3 agent too, once
    ``TD3Agent`` has been imported.
    """
    folder = Path(path)
    config = read_config(folder)
    hyperparameters = dict(config["hyperparameters"])
    saved_seed = hyperparameters.get("seed")
    hyperparameters["seed"] = None  # the saved weights and generator states replace any seeding
    cls = implementing_class(cls, hyperparameters, config.get("agent_class", "?"), folder)
    agent = cls(config["state_dim"], config["action_dim"], config["action_high"], config["action_low"],
                **hyperparameters)  # fmt: skip
    agent._config = agent.config.replace(seed=saved_seed)  # a record of how it was built: nothing to redo
    restore_agent(agent, folder, config)
    return agent


def implementing_class(cls: type[DDPGAgent], hyperparameters: dict[str, Any], saved_class: str = "?",
                       folder: Path | None = None) -> type[DDPGAgent]:  # fmt: skip
    """``cls`` if it implements ``hyperparameters``' options, else the imported agent class that does.

    Each class names the options it implements (``handles``); the choice goes to ``cls``
    itself, then its subclasses, then the other agent classes, and among those to one as
    fast as ``cls`` (the fast agents are the ones that handle ``split_action_gradient``)
    with the fewest options. The core imports no variant: a class is found only once its
    module has been imported (``ddpg_tf.algorithms.factory.load_any_agent`` imports them all).
    """
    from ddpg_tf.hyperparameters import Hyperparameters, options_in_use

    needs = set(options_in_use(Hyperparameters.from_mapping(hyperparameters)))
    root = next(c for c in reversed(cls.__mro__) if issubclass(c, Persistence) and c is not Persistence)
    family, queue = [cls], [root]
    while queue:  # every imported agent class, breadth first: the simpler ones come first
        for sub in queue.pop(0).__subclasses__():
            if sub not in family:
                family.append(sub)
                queue.append(sub)
    fast = "split_action_gradient" in cls.handles
    fitting = [c for c in family if needs <= c.handles]
    if not fitting:
        raise ValueError(f"the agent saved in {folder} is a {saved_class} with {', '.join(sorted(needs))}, which "
                         f"{cls.__name__} does not implement and no imported class does: import {saved_class} "
                         f"first (from ddpg_tf import {saved_class}), or load it with "
                         f"ddpg_tf.algorithms.factory.load_any_agent(path)")  # fmt: skip
    return min(fitting, key=lambda c: (not issubclass(c, cls), ("split_action_gradient" in c.handles) != fast,
                                       len(c.handles)))  # fmt: skip


def restore_agent(agent: DDPGAgent, path: str | os.PathLike, config: dict[str, Any] | None = None) -> None:
    """Load a saved agent's state into ``agent`` (same sizes and bounds), e.g. to resume training."""
    folder = Path(path)
    config = read_config(folder) if config is None else config
    saved = (config["state_dim"], config["action_dim"], config["action_low"], config["action_high"])
    mine = (agent.state_dim, agent.action_dim, agent.action_low.tolist(), agent.action_high.tolist())
    if saved != mine:
        raise ValueError(f"the agent saved in {folder} has sizes and bounds {saved}, this one {mine}")
    try:
        with np.load(folder / "weights.npz") as arrays:
            for name, model in agent.networks().items():
                model.set_weights([arrays[f"{name}/{i}"] for i in range(len(model.weights))])
            for name in OPTIMIZERS:
                for i, variable in enumerate(getattr(agent, name).variables):
                    variable.assign(arrays[f"{name}/{i}"])
            for name in COUNTERS:
                if f"counters/{name}" in arrays and hasattr(agent, name):  # TD3's only
                    getattr(agent, name).assign(arrays[f"counters/{name}"])
        with np.load(folder / "buffer.npz") as buffer_state:
            agent.buffer.load_state_dict(dict(buffer_state))
    except (OSError, KeyError, ValueError, zipfile.BadZipFile) as error:
        raise ValueError(f"saved agent in {folder} is incomplete or damaged: {error}") from None
    agent.noise.load_state(config["noise"])
    agent.buffer.rng.bit_generator.state = config["buffer_rng"]


def read_config(folder: Path) -> dict[str, Any]:
    """``config.json`` of a saved agent, checked for format and version."""
    config_path = Path(folder) / "config.json"
    if not config_path.is_file():
        raise ValueError(f"{folder} is not a saved DDPGAgent: {config_path.name} is missing")
    try:
        config = json.loads(config_path.read_text())
    except json.JSONDecodeError as error:
        raise ValueError(f"{config_path} is damaged: {error}") from None
    if config.get("format") != SAVE_FORMAT or config.get("version") != SAVE_VERSION:
        raise ValueError(f"{config_path} is not a version-{SAVE_VERSION} {SAVE_FORMAT} file")
    return config
