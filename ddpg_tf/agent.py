"""The DDPG agent: four networks, two optimizers, a replay buffer and exploration noise.

The public methods are the tutorial's (``get_action``, ``update``,
``update_target_networks``). What differs is inside ``update``:

* the Bellman target is computed per sample, shape ``(batch, 1)``, outside the
  gradient tape (the tutorial's ``(batch,)`` rewards broadcast it to ``(batch, batch)``);
* ``dones`` mean *terminated*; a time-limit cut-off still bootstraps;
* the targets start as real copies, because the networks are built first;
* the whole step (critic, actor, soft update) is one XLA-compiled TensorFlow call,
  and ``learn(n)`` runs ``n`` such steps in a single call to share its overhead.
"""

from __future__ import annotations

import json
import os
import zipfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import keras
import numpy as np
import tensorflow as tf

from ddpg_tf.checks import action_bounds, as_vector, check_env_spaces
from ddpg_tf.networks import Actor, Critic, build_actor, build_critic
from ddpg_tf.noise import NOISE_TYPES
from ddpg_tf.prioritized_replay import PrioritizedReplayBuffer
from ddpg_tf.replay_buffer import ReplayBuffer

SAVE_FORMAT = "ddpg_tf-agent"
SAVE_VERSION = 1
NETWORKS = ("actor", "critic", "target_actor", "target_critic")
OPTIMIZERS = ("actor_optimizer", "critic_optimizer")


def soft_update(target: keras.Model, online: keras.Model, tau: Any) -> None:
    """``target = tau * online + (1 - tau) * target`` for every variable (works eagerly and in graphs)."""
    for target_var, online_var in zip(target.weights, online.weights, strict=True):
        target_var.assign(tau * online_var + (1.0 - tau) * target_var)


class DDPGAgent:
    """Deep Deterministic Policy Gradient with the tutorial's names and defaults."""

    def __init__(
        self,
        state_dim: int,
        action_dim: int,
        action_high: Any,
        action_low: Any = None,
        *,
        actor_lr: float = 0.001,
        critic_lr: float = 0.002,
        gamma: float = 0.99,
        tau: float = 0.005,
        noise_stddev: float = 0.2,
        noise_type: str = "gaussian",
        noise_decay: float = 1.0,
        min_noise_stddev: float = 0.0,
        buffer_capacity: int = 100000,
        hidden_units: Sequence[int] = (400, 300),
        layer_norm: bool = False,
        prioritized_replay: bool = False,
        per_alpha: float = 0.6,
        per_beta: float = 0.4,
        per_beta_steps: int = 100000,
        jit_compile: bool = True,
        seed: int | None = None,
    ) -> None:
        if int(state_dim) < 1:
            raise ValueError(f"state_dim must be a positive integer, got {state_dim}")
        if noise_type not in NOISE_TYPES:
            raise ValueError(f"noise_type must be one of {sorted(NOISE_TYPES)}, got {noise_type!r}")
        if not 0.0 <= gamma <= 1.0 or not 0.0 < tau <= 1.0:
            raise ValueError(f"need 0 <= gamma <= 1 and 0 < tau <= 1, got gamma={gamma}, tau={tau}")
        self.state_dim = int(state_dim)
        self.action_dim = int(action_dim)
        self.action_low, self.action_high = action_bounds(self.action_dim, action_high, action_low)
        self.gamma = float(gamma)
        self.tau = float(tau)
        self.seed = seed
        self.hyperparameters: dict[str, Any] = dict(
            actor_lr=actor_lr, critic_lr=critic_lr, gamma=gamma, tau=tau, noise_stddev=noise_stddev,
            noise_type=noise_type, noise_decay=noise_decay, min_noise_stddev=min_noise_stddev,
            buffer_capacity=buffer_capacity, hidden_units=list(hidden_units), layer_norm=layer_norm,
            prioritized_replay=prioritized_replay, per_alpha=per_alpha, per_beta=per_beta,
            per_beta_steps=per_beta_steps, jit_compile=jit_compile, seed=seed,
        )  # fmt: skip

        noise_seed, buffer_seed = np.random.SeedSequence(seed).spawn(2) if seed is not None else (None, None)
        if seed is not None:
            keras.utils.set_random_seed(seed)  # the networks' initial weights
        self.actor = build_actor(self._make_actor(hidden_units, layer_norm), self.state_dim)
        self.critic = build_critic(Critic(hidden_units, layer_norm), self.state_dim, self.action_dim)
        self.target_actor = build_actor(self._make_actor(hidden_units, layer_norm), self.state_dim)
        self.target_critic = build_critic(Critic(hidden_units, layer_norm), self.state_dim, self.action_dim)
        # Built above, so get_weights() is not empty and this really copies.
        self.target_actor.set_weights(self.actor.get_weights())
        self.target_critic.set_weights(self.critic.get_weights())

        self.actor_optimizer = keras.optimizers.Adam(learning_rate=actor_lr)
        self.critic_optimizer = keras.optimizers.Adam(learning_rate=critic_lr)
        self.actor_optimizer.build(self.actor.trainable_variables)
        self.critic_optimizer.build(self.critic.trainable_variables)

        if prioritized_replay:
            self.buffer: ReplayBuffer = PrioritizedReplayBuffer(
                buffer_capacity, self.state_dim, self.action_dim, buffer_seed, per_alpha, per_beta, per_beta_steps
            )
        else:
            self.buffer = ReplayBuffer(buffer_capacity, self.state_dim, self.action_dim, seed=buffer_seed)
        self.noise = NOISE_TYPES[noise_type](
            self.action_dim, noise_stddev, decay=noise_decay, min_stddev=min_noise_stddev, seed=noise_seed
        )
        # Parameter noise acts through a perturbed copy of the actor, redrawn each episode.
        self.perturbed_actor: Actor | None = None
        if self.noise.kind == "parameter":
            self.perturbed_actor = build_actor(self._make_actor(hidden_units, layer_norm), self.state_dim)
            self._perturb_actor()
        self._jit_compile = jit_compile
        self._compiled: dict[str, Any] = {}

    def _concrete(self, name: str) -> Any:
        """The compiled policy or learning step, traced once for fixed input signatures.

        Calling a concrete function skips ``tf.function``'s per-call argument
        matching, which on these small networks costs more than the maths
        (about 0.25 ms of a 0.4 ms policy call here).
        """
        if name not in self._compiled:
            width = 2 * self.state_dim + self.action_dim + 2
            batch_spec = [tf.TensorSpec([None, None, width], tf.float32), tf.TensorSpec([2], tf.float32)]
            if name in ("policy", "perturbed_policy"):
                actor = self.actor if name == "policy" else self.perturbed_actor
                function, specs = actor.call, [tf.TensorSpec([None, self.state_dim], tf.float32)]
            elif name == "learn":
                function, specs = self._learn_steps_graph, batch_spec
            else:  # "learn_weighted": prioritized replay's importance weights in, TD errors out
                function = self._learn_weighted_steps_graph
                specs = [*batch_spec, tf.TensorSpec([None, None, 1], tf.float32)]
            compiled = tf.function(function, jit_compile=self._jit_compile)
            self._compiled[name] = compiled.get_concrete_function(*specs)
        return self._compiled[name]

    def _make_actor(self, hidden_units: Sequence[int], layer_norm: bool) -> Actor:
        return Actor(self.action_dim, self.action_high, self.action_low, hidden_units, layer_norm)

    @classmethod
    def from_env(cls, env: Any, **hyperparameters: Any) -> DDPGAgent:
        """An agent sized for ``env``'s spaces (checked: bounded Box actions, vector states)."""
        state_dim, action_dim, low, high = check_env_spaces(env)
        return cls(state_dim, action_dim, high, low, **hyperparameters)

    # --- the exploration noise scale, under the tutorial's attribute name ---
    @property
    def noise_stddev(self) -> float:
        return self.noise.stddev

    @noise_stddev.setter
    def noise_stddev(self, value: float) -> None:
        if value < 0:
            raise ValueError(f"noise_stddev must be >= 0, got {value}")
        self.noise.stddev = float(value)

    # --- acting ---
    def get_action(self, state: Any, add_noise: bool = True) -> np.ndarray:
        """The actor's action for one state, plus noise if asked, clipped to the bounds.

        With ``noise_type="parameter"`` the noisy action comes from the perturbed actor instead.
        """
        state = as_vector(state, self.state_dim, "state")
        perturbed = add_noise and self.perturbed_actor is not None
        policy = self._concrete("perturbed_policy" if perturbed else "policy")
        return self._finish_action(policy(tf.constant(state[None])).numpy()[0], add_noise)

    def policy_snapshot(self, add_noise: bool = True) -> Callable[[Any], np.ndarray]:
        """``get_action`` as a numpy function of the state, frozen at the current weights.

        Faster than ``get_action`` (no TensorFlow call), and exactly as right until
        the actor's weights change: take a new snapshot after every update.
        """
        perturbed = add_noise and self.perturbed_actor is not None
        forward = (self.perturbed_actor if perturbed else self.actor).numpy_forward()

        def act(state: Any) -> np.ndarray:
            return self._finish_action(forward(as_vector(state, self.state_dim, "state")), add_noise)

        return act

    def _finish_action(self, action: np.ndarray, add_noise: bool) -> np.ndarray:
        """Add action noise (not with parameter noise: the perturbed actor explored already) and clip."""
        if add_noise and self.perturbed_actor is None:
            action = action + self.noise.sample()
        return np.clip(action, self.action_low, self.action_high).astype(np.float32)

    # --- learning ---
    def update(self, batch_size: int = 64) -> tuple[float, float] | None:
        """One gradient step on a sampled batch; ``None`` until the buffer holds a batch.

        Returns ``(critic_loss, actor_loss)`` of that step.
        """
        return self.learn(1, batch_size)

    def learn(self, num_updates: int, batch_size: int = 64) -> tuple[float, float] | None:
        """``num_updates`` gradient steps, each on its own batch, in one compiled call.

        Returns the mean ``(critic_loss, actor_loss)`` over the steps, or ``None``
        (and does nothing) while the buffer holds fewer than ``batch_size`` transitions.
        """
        if self.buffer.size() < batch_size:
            return None
        rates = tf.constant(np.array([self.gamma, self.tau], dtype=np.float32))
        if isinstance(self.buffer, PrioritizedReplayBuffer):
            # All n batches are drawn before the call, so within one call the
            # priorities lag by up to n - 1 steps; with update_every=1 they never lag.
            batches, weights, indices = self.buffer.sample_prioritized(num_updates, batch_size)
            learn = self._concrete("learn_weighted")
            critic_loss, actor_loss, td_errors = learn(tf.constant(batches), rates, tf.constant(weights))
            self.buffer.update_priorities(indices, td_errors.numpy())
        else:
            batches = self.buffer.sample_packed(num_updates, batch_size)
            critic_loss, actor_loss = self._concrete("learn")(tf.constant(batches), rates)
        return float(critic_loss), float(actor_loss)

    def bellman_targets(self, rewards: Any, next_states: Any, dones: Any, gamma: Any = None) -> tf.Tensor:
        """``r + gamma * (1 - terminated) * Q'(s', mu'(s'))``, one per sample, shape ``(batch, 1)``."""
        gamma = self.gamma if gamma is None else gamma
        rewards = tf.reshape(tf.cast(rewards, tf.float32), (-1, 1))
        dones = tf.reshape(tf.cast(dones, tf.float32), (-1, 1))
        next_q = self.target_critic(next_states, self.target_actor(next_states))
        return rewards + gamma * (1.0 - dones) * next_q

    def _train_step(self, states, actions, rewards, next_states, dones, gamma, tau, weights=None):
        # The target needs no gradient, so it is computed before the tape starts.
        targets = self.bellman_targets(rewards, next_states, dones, gamma)
        with tf.GradientTape() as tape:
            q_values = self.critic(states, actions)
            squared_errors = tf.square(targets - q_values)
            if weights is not None:  # importance sampling corrects prioritized replay's bias
                squared_errors = weights * squared_errors
            critic_loss = tf.reduce_mean(squared_errors)
        critic_vars = self.critic.trainable_variables
        self.critic_optimizer.apply_gradients(zip(tape.gradient(critic_loss, critic_vars), critic_vars))

        with tf.GradientTape() as tape:
            actor_loss = -tf.reduce_mean(self.critic(states, self.actor(states)))
        actor_vars = self.actor.trainable_variables
        self.actor_optimizer.apply_gradients(zip(tape.gradient(actor_loss, actor_vars), actor_vars))

        soft_update(self.target_actor, self.actor, tau)
        soft_update(self.target_critic, self.critic, tau)
        return critic_loss, actor_loss, targets - q_values

    def _learn_steps_graph(self, batches, rates):
        gamma, tau = rates[0], rates[1]
        num_steps = tf.shape(batches)[0]
        critic_total = tf.constant(0.0)
        actor_total = tf.constant(0.0)
        for i in tf.range(num_steps):
            critic_loss, actor_loss, _ = self._train_step(*self.buffer.split(batches[i]), gamma, tau)
            critic_total += critic_loss
            actor_total += actor_loss
        steps = tf.cast(num_steps, tf.float32)
        return critic_total / steps, actor_total / steps

    def _learn_weighted_steps_graph(self, batches, rates, weights):
        # A twin of the loop above rather than one loop with options: TD-error
        # bookkeeping or an early return in the shared loop doubled the cost of a
        # one-step uniform call under XLA (measured: about 6 ms instead of 3).
        gamma, tau = rates[0], rates[1]
        num_steps = tf.shape(batches)[0]
        critic_total = tf.constant(0.0)
        actor_total = tf.constant(0.0)
        td_errors = tf.TensorArray(tf.float32, size=num_steps)
        for i in tf.range(num_steps):
            critic_loss, actor_loss, td = self._train_step(*self.buffer.split(batches[i]), gamma, tau, weights[i])
            critic_total += critic_loss
            actor_total += actor_loss
            td_errors = td_errors.write(i, td[:, 0])
        steps = tf.cast(num_steps, tf.float32)
        return critic_total / steps, actor_total / steps, td_errors.stack()

    def update_target_networks(self) -> None:
        """Soft update of both target networks with rate ``tau``."""
        soft_update(self.target_actor, self.actor, self.tau)
        soft_update(self.target_critic, self.critic, self.tau)

    def end_episode(self, batch_size: int = 64) -> None:
        """Called by ``train`` after each episode: decays the noise and resets it.

        With parameter noise, this is also where the perturbation scale adapts (on
        ``batch_size`` replayed states) and a new perturbed actor is drawn.
        """
        self.noise.end_episode()
        self.noise.reset()
        if self.perturbed_actor is not None:
            if self.buffer.size() >= batch_size:
                self.noise.adapt(self.perturbation_distance(batch_size))
            self._perturb_actor()

    def perturbation_distance(self, batch_size: int = 64) -> float:
        """RMS difference between the actor's and the perturbed actor's actions on replayed states."""
        if self.perturbed_actor is None:
            raise ValueError("perturbation_distance needs noise_type='parameter'")
        states = tf.constant(self.buffer.sample(batch_size)[0])
        difference = self.actor(states) - self.perturbed_actor(states)
        return float(tf.sqrt(tf.reduce_mean(tf.square(difference))))

    def _perturb_actor(self) -> None:
        """Copy the actor into ``perturbed_actor`` with noise on its Dense layers (not on layer norm)."""
        assert self.perturbed_actor is not None
        source_layers = [*self.actor.hidden, self.actor.output_layer]
        target_layers = [*self.perturbed_actor.hidden, self.perturbed_actor.output_layer]
        for source, target in zip(source_layers, target_layers, strict=True):
            weights = source.get_weights()
            if isinstance(source, keras.layers.Dense):
                weights = self.noise.perturb(weights)
            target.set_weights(weights)

    # --- saving and loading ---
    def _network_names(self) -> tuple[str, ...]:
        return NETWORKS + (("perturbed_actor",) if self.perturbed_actor is not None else ())

    def save(self, path: str | os.PathLike) -> Path:
        """Write the agent to the folder ``path``: networks, optimizers, buffer and settings.

        ``actor.keras`` there can also be loaded on its own with ``keras.models.load_model``.
        """
        folder = Path(path)
        folder.mkdir(parents=True, exist_ok=True)
        arrays: dict[str, np.ndarray] = {}
        for name in self._network_names():
            for i, weight in enumerate(getattr(self, name).get_weights()):
                arrays[f"{name}/{i}"] = weight
        for name in OPTIMIZERS:
            for i, variable in enumerate(getattr(self, name).variables):
                arrays[f"{name}/{i}"] = np.asarray(variable)
        np.savez(folder / "weights.npz", **arrays)
        np.savez(folder / "buffer.npz", **self.buffer.state_dict())
        self.actor.save(folder / "actor.keras")
        config = {
            "format": SAVE_FORMAT,
            "version": SAVE_VERSION,
            "state_dim": self.state_dim,
            "action_dim": self.action_dim,
            "action_high": self.action_high.tolist(),
            "action_low": self.action_low.tolist(),
            "hyperparameters": {**self.hyperparameters, "gamma": self.gamma, "tau": self.tau},
            "noise": self.noise.state(),
            "buffer_rng": self.buffer.rng.bit_generator.state,
        }
        (folder / "config.json").write_text(json.dumps(config, indent=2))
        return folder

    def export_actor(self, path: str | os.PathLike) -> Path:
        """Write the actor as a TensorFlow SavedModel, for use outside Python training code.

        Serve it with ``tf.saved_model.load(path).serve(states)`` (float32, shape
        ``(batch, state_dim)``): it returns the noise-free actions, already inside the bounds.
        """
        self.actor.export(str(path), verbose=False)
        return Path(path)

    @classmethod
    def load(cls, path: str | os.PathLike) -> DDPGAgent:
        """Rebuild an agent saved by ``save``; it acts and trains on exactly where it stopped."""
        config = _read_config(Path(path))
        hyperparameters = dict(config["hyperparameters"])
        hyperparameters["seed"] = None  # the saved weights and RNG states replace seeding
        agent = cls(config["state_dim"], config["action_dim"], config["action_high"], config["action_low"],
                    **hyperparameters)  # fmt: skip
        agent.hyperparameters["seed"] = config["hyperparameters"].get("seed")
        agent._restore(Path(path), config)
        return agent

    def restore(self, path: str | os.PathLike) -> None:
        """Load a saved agent's state into this one (same sizes and bounds), e.g. to resume training."""
        self._restore(Path(path), _read_config(Path(path)))

    def _restore(self, folder: Path, config: dict[str, Any]) -> None:
        saved = (config["state_dim"], config["action_dim"], config["action_low"], config["action_high"])
        mine = (self.state_dim, self.action_dim, self.action_low.tolist(), self.action_high.tolist())
        if saved != mine:
            raise ValueError(f"the agent saved in {folder} has sizes and bounds {saved}, this one {mine}")
        try:
            with np.load(folder / "weights.npz") as arrays:
                for name in self._network_names():
                    model = getattr(self, name)
                    model.set_weights([arrays[f"{name}/{i}"] for i in range(len(model.weights))])
                for name in OPTIMIZERS:
                    for i, variable in enumerate(getattr(self, name).variables):
                        variable.assign(arrays[f"{name}/{i}"])
            with np.load(folder / "buffer.npz") as buffer_state:
                self.buffer.load_state_dict(dict(buffer_state))
        except (OSError, KeyError, ValueError, zipfile.BadZipFile) as error:
            raise ValueError(f"saved agent in {folder} is incomplete or damaged: {error}") from None
        self.noise.load_state(config["noise"])
        self.buffer.rng.bit_generator.state = config["buffer_rng"]


def _read_config(folder: Path) -> dict[str, Any]:
    config_path = folder / "config.json"
    if not config_path.is_file():
        raise ValueError(f"{folder} is not a saved DDPGAgent: {config_path.name} is missing")
    try:
        config = json.loads(config_path.read_text())
    except json.JSONDecodeError as error:
        raise ValueError(f"{config_path} is damaged: {error}") from None
    if config.get("format") != SAVE_FORMAT or config.get("version") != SAVE_VERSION:
        raise ValueError(f"{config_path} is not a version-{SAVE_VERSION} {SAVE_FORMAT} file")
    return config
