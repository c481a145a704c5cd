"""The DDPG agent of the tutorial: four networks, two optimizers, a replay buffer and exploration noise.

Read ``update`` and ``train_step`` beside the tutorial's ``update``; what differs:

* the Bellman target is per sample, shape ``(batch, 1)``, and computed outside the
  gradient tape (the tutorial's ``(batch,)`` rewards broadcast it to ``(batch, batch)``);
* ``dones`` mean *terminated*: a time-limit cut-off still bootstraps;
* the targets start as real copies, because the networks are built first;
* the step is compiled with XLA (``tf.function(jit_compile=True)``), and
  ``update(steps=n)`` runs ``n`` steps in one compiled call.

TD3 (``ddpg_tf/algorithms/td3.py``), prioritized replay and the faster agents of ``ddpg_tf/fast/``
are subclasses; ``ddpg_tf.algorithms.factory.make_agent`` picks one from the settings.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import keras
import numpy as np
import tensorflow as tf

from ddpg_tf.checks import action_bounds, as_vector, check_env_spaces
from ddpg_tf.hyperparameters import Hyperparameters, check_options_belong
from ddpg_tf.networks import Actor, Critic, build_actor, build_critic
from ddpg_tf.noise import make_exploration
from ddpg_tf.persistence import Persistence
from ddpg_tf.replay_buffer import Batch, ReplayBuffer
from ddpg_tf.seeding import seed_sequence


class Losses(NamedTuple):
    """What a gradient step reports. ``actor_steps``: 1 if it moved the actor (TD3's delay skips some)."""

    critic: Any
    actor: Any
    actor_steps: Any = 1.0


def soft_update(target: keras.Model, online: keras.Model, tau: Any) -> None:
    """``target = tau * online + (1 - tau) * target`` for every variable (eagerly or compiled)."""
    for target_var, online_var in zip(target.weights, online.weights, strict=True):
        target_var.assign(tau * online_var + (1.0 - tau) * target_var)


class DDPGAgent(Persistence):
    """Deep Deterministic Policy Gradient with the tutorial's names and defaults.

    Every keyword argument is a field of ``ddpg_tf.hyperparameters.Hyperparameters``
    (``actor_lr=0.001, critic_lr=0.002, gamma=0.99, tau=0.005, noise_stddev=0.2, ...``).
    Saving and loading (``save``, ``load``, ``restore``, ``export_actor``): ``ddpg_tf.persistence``.

    :param state_dim: length of the observation vector.
    :param action_dim: number of action dimensions.
    :param action_high: upper action bound, a scalar or one per dimension.
    :param action_low: lower bound; ``None`` means ``-action_high`` (the tutorial's symmetric case).
    """

    handles: frozenset[str] = frozenset()  # options of Hyperparameters that only some subclasses take

    def __init__(self, state_dim: int, action_dim: int, action_high: Any, action_low: Any = None,
                 **hyperparameters: Any) -> None:  # fmt: skip
        if int(state_dim) < 1:
            raise ValueError(f"state_dim must be a positive integer, got {state_dim}")
        self.config = config = Hyperparameters.from_mapping(hyperparameters)
        check_options_belong(config, type(self).__name__, self.handles)
        self.state_dim, self.action_dim = int(state_dim), int(action_dim)
        self.action_low, self.action_high = action_bounds(self.action_dim, action_high, action_low)
        # Variables, so that a compiled step sees a new value without being traced again.
        self._gamma = tf.Variable(config.gamma, dtype=tf.float32, trainable=False, name="gamma")
        self._tau = tf.Variable(config.tau, dtype=tf.float32, trainable=False, name="tau")

        # With no seed, the generators follow numpy's global state (keras.utils.set_random_seed).
        self.noise_seed, self.buffer_seed, self.extra_seed = seed_sequence(config.seed).spawn(3)
        if config.seed is not None:
            keras.utils.set_random_seed(config.seed)  # the networks' initial weights
        self.actor = self._new_actor()
        self.critic = self._new_critic()
        self.target_actor = self._new_actor()
        self.target_critic = self._new_critic()
        # Built above, so get_weights() is not empty and this really copies.
        self.target_actor.set_weights(self.actor.get_weights())
        self.target_critic.set_weights(self.critic.get_weights())
        self._build_extra_networks()

        self.actor_optimizer = keras.optimizers.Adam(learning_rate=config.actor_lr)
        self.critic_optimizer = keras.optimizers.Adam(learning_rate=config.critic_lr)
        self.actor_optimizer.build(self.actor.trainable_variables)
        self.critic_optimizer.build(self.critic_variables())
        self.buffer = self._new_buffer()
        self.noise = make_exploration(config, self.action_dim, self.noise_seed)
        self.noise.bind(self.actor, self._new_actor)  # parameter noise builds its perturbed actor here

        self._compile()
        self._last_actor_loss = float("nan")

    def _compile(self) -> None:
        """The compiled calls, bound to the networks the agent holds now (again when ``actor`` is replaced).

        A batch enters as one tensor of packed rows (``Batch.packed``): XLA's program, and so
        its rounding, is then the one that made the course's stored runs.
        """
        jit, states = self.config.jit_compile, tf.TensorSpec([None, self.state_dim], tf.float32)
        rows = tf.TensorSpec([None, None, 2 * self.state_dim + self.action_dim + 2], tf.float32)
        self._policy = tf.function(self.actor.call, jit_compile=jit, input_signature=[states])
        self._exploring_policy = tf.function(self.noise.acting_actor(self.actor).call, jit_compile=jit,
                                             input_signature=[states])  # fmt: skip
        self._train_steps = tf.function(lambda rows: self.train_steps(self.unpack(rows)), jit_compile=jit,
                                        input_signature=[rows])  # fmt: skip

    def _new_actor(self) -> Actor:
        actor = Actor(self.action_dim, self.action_high, self.action_low, self.config.hidden_units,
                      self.config.layer_norm, self.config.final_layer_init)  # fmt: skip
        return build_actor(actor, self.state_dim)

    def _new_critic(self) -> Critic:
        config = self.config
        critic = Critic(config.hidden_units, config.layer_norm, config.final_layer_init, config.critic_action_layer)
        return build_critic(critic, self.state_dim, self.action_dim)

    def _build_extra_networks(self) -> None:
        """Networks a subclass adds after the four above (TD3's second critic)."""

    def _new_buffer(self) -> ReplayBuffer:
        return ReplayBuffer(self.config.buffer_capacity, self.state_dim, self.action_dim, seed=self.buffer_seed)

    @classmethod
    def from_env(cls, env: Any, **hyperparameters: Any) -> DDPGAgent:
        """An agent sized for ``env``'s spaces (checked: bounded Box actions, vector states)."""
        state_dim, action_dim, low, high = check_env_spaces(env)
        return cls(state_dim, action_dim, high, low, **hyperparameters)

    # --- settings a built agent may change, and the actor it may be given ---
    # Read afresh at every use: variables of the compiled step, the optimizers' rates, a Python
    # check. Every other field shaped the networks, buffer, noise or compiled step when built.
    live_fields = frozenset({"gamma", "tau", "actor_lr", "critic_lr", "learning_starts"})

    @property
    def config(self) -> Hyperparameters:
        """The agent's settings; a new one may change ``live_fields`` only (others are refused)."""
        return self._config

    @config.setter
    def config(self, config: Hyperparameters) -> None:
        if not hasattr(self, "_config"):  # built now
            self._config = config
            return
        fixed = [name for name in Hyperparameters.names()
                 if getattr(config, name) != getattr(self._config, name) and name not in self.live_fields]  # fmt: skip
        if fixed:
            raise ValueError(f"{', '.join(fixed)} cannot change in a built agent: the networks, buffer, noise and "
                             f"compiled step were made with the old value. Build a new agent instead, e.g. "
                             f"type(agent).from_env(env, **{{**agent.hyperparameters, {fixed[0]!r}: ...}}); "
                             f"these may change: {', '.join(sorted(self.live_fields))}")  # fmt: skip
        self._config = config
        self._gamma.assign(config.gamma)
        self._tau.assign(config.tau)
        self.actor_optimizer.learning_rate.assign(config.actor_lr)
        self.critic_optimizer.learning_rate.assign(config.critic_lr)

    @property
    def gamma(self) -> float:
        return self.config.gamma

    @gamma.setter
    def gamma(self, value: float) -> None:
        self.config = self.config.replace(gamma=float(value))

    @property
    def tau(self) -> float:
        return self.config.tau

    @tau.setter
    def tau(self, value: float) -> None:
        self.config = self.config.replace(tau=float(value))

    @property
    def actor(self) -> Actor:
        return self._actor

    @actor.setter
    def actor(self, actor: Actor) -> None:
        """A new actor acts and trains from now on; its target starts as its copy, its optimizer afresh."""
        if not hasattr(self, "_actor"):  # built now
            self._actor = actor
            return
        if not actor.built:
            build_actor(actor, self.state_dim)
        shapes = [w.shape for w in actor.get_weights()]
        if shapes != [w.shape for w in self.target_actor.get_weights()]:
            raise ValueError(f"the new actor's weights are shaped {shapes}, the target actor's differently: for "
                             f"another architecture, override _new_actor, which builds the actor and its target")
        self._actor = actor
        self.target_actor.set_weights(actor.get_weights())
        self.actor_optimizer = keras.optimizers.Adam(learning_rate=self.config.actor_lr)
        self.actor_optimizer.build(actor.trainable_variables)
        self.noise.bind(actor, self._new_actor)
        self._compile()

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
        """The actor's action for one state, plus exploration if asked, clipped to the bounds.

        With ``noise_type="parameter"`` the exploring action comes from the perturbed actor.
        """
        states = as_vector(state, self.state_dim, "state")[None]
        if add_noise:
            action = self.noise.add_to(self._exploring_policy(states).numpy()[0])
        else:
            action = self._policy(states).numpy()[0]
        return np.clip(action, self.action_low, self.action_high).astype(np.float32)

    def start_training(self, update_every: int | str) -> None:
        """Called by ``train`` before its first step: nothing to prepare here (``ddpg_tf.fast``'s agents use it)."""

    # --- learning ---
    def update(self, batch_size: int = 64, steps: int = 1) -> tuple[float, float] | None:
        """``steps`` gradient steps, each on its own sampled batch, in one compiled call.

        Does nothing and returns ``None`` until ``ready_to_learn``; then the mean
        ``(critic_loss, actor_loss)`` of the steps.
        """
        if not self.ready_to_learn(batch_size):
            return None
        batches = self.buffer.sample_batches(steps, batch_size)
        return self._report(self._train_steps(batches.packed()))

    def ready_to_learn(self, batch_size: int) -> bool:
        """A batch is held, and at least ``learning_starts`` transitions (the zoo's wait before learning)."""
        return self.buffer.size() >= max(batch_size, self.config.learning_starts)

    def train_step(self, batch: Batch) -> Losses:
        """One DDPG step on a batch: critic, then actor, then the target networks."""
        critic_loss = self.critic_step(batch)
        actor_loss = self.actor_step(batch.states)
        self.update_target_networks()
        return Losses(critic_loss, actor_loss)

    def critic_step(self, batch: Batch) -> tf.Tensor:
        """One gradient step of the critic towards the Bellman targets; its loss."""
        # The target needs no gradient, so it is computed before the tape starts.
        targets = self.bellman_targets(batch.rewards, batch.next_states, batch.dones)
        with tf.GradientTape() as tape:
            critic_loss = self.critic_loss(batch, targets)
        critic_vars = self.critic_variables()
        self.critic_optimizer.apply_gradients(zip(tape.gradient(critic_loss, critic_vars), critic_vars))
        return critic_loss

    def actor_step(self, states: tf.Tensor) -> tf.Tensor:
        """One gradient step of the actor along the deterministic policy gradient; its loss."""
        with tf.GradientTape() as tape:
            actor_loss = self.actor_loss(states)
        actor_vars = self.actor.trainable_variables
        self.actor_optimizer.apply_gradients(zip(tape.gradient(actor_loss, actor_vars), actor_vars))
        return actor_loss

    def bellman_targets(self, rewards: Any, next_states: Any, dones: Any) -> tf.Tensor:
        """``r + gamma * (1 - terminated) * Q'(s', a')``, ``a' = target_actions(s')``, shape ``(batch, 1)``."""
        rewards = tf.reshape(tf.cast(rewards, tf.float32), (-1, 1))
        dones = tf.reshape(tf.cast(dones, tf.float32), (-1, 1))
        next_q = self.target_q(next_states, self.target_actions(next_states))
        return rewards + self._gamma * (1.0 - dones) * next_q

    def target_actions(self, next_states: Any) -> tf.Tensor:
        """``mu'(s')``, the target actor's action (TD3 adds smoothing noise)."""
        return self.target_actor(next_states)

    def target_q(self, next_states: Any, actions: tf.Tensor) -> tf.Tensor:
        """``Q'(s', a')``, the target critic's value (TD3 takes the smaller of its two)."""
        return self.target_critic(next_states, actions)

    def critic_loss(self, batch: Batch, targets: tf.Tensor) -> tf.Tensor:
        """Mean squared distance of ``Q(s, a)`` from its Bellman target."""
        q_values = self.critic(batch.states, batch.actions)
        return self._with_weight_decay(tf.reduce_mean(tf.square(targets - q_values)))

    def actor_loss(self, states: tf.Tensor) -> tf.Tensor:
        """``-mean Q(s, mu(s))``: descending it moves the actor towards actions the critic rates higher."""
        return -tf.reduce_mean(self.critic(states, self.actor(states)))

    def update_target_networks(self) -> None:
        """Soft update of every target network with rate ``tau``."""
        soft_update(self.target_actor, self.actor, self._tau)
        soft_update(self.target_critic, self.critic, self._tau)

    def train_steps(self, batches: Batch) -> Losses:
        """``train_step`` on each batch in turn (fields shaped ``(steps, batch, width)``); the mean losses.

        The loop is an explicit ``tf.while_loop``, traced the same with or without AutoGraph. A
        ``for i in tf.range(...)`` loop needs AutoGraph to rewrite it; in a notebook kernel under the
        tests AutoGraph once left this method as written, and tracing stopped at "Iterating over a
        symbolic tf.Tensor is not allowed".
        """
        steps = tf.shape(batches.states)[0]

        def one_step(i, critic_sum, actor_sum, actor_steps):
            losses = self.train_step(Batch(*(field[i] for field in batches)))
            # actor 0 where TD3's delay skipped the actor
            return i + 1, critic_sum + losses.critic, actor_sum + losses.actor, actor_steps + losses.actor_steps

        zero = tf.constant(0.0)
        _, critic_sum, actor_sum, actor_steps = tf.while_loop(lambda i, *sums: i < steps, one_step,
                                                              (tf.constant(0), zero, zero, zero))  # fmt: skip
        return Losses(critic_sum / tf.cast(steps, tf.float32), actor_sum / tf.maximum(actor_steps, 1.0), actor_steps)

    def unpack(self, rows: tf.Tensor) -> Batch:
        """Packed rows ``[state, action, reward, next_state, done]`` cut into a ``Batch``."""
        return Batch.unpacked(rows, self.state_dim, self.action_dim)

    def _with_weight_decay(self, loss: tf.Tensor) -> tf.Tensor:
        """``loss`` plus the DDPG paper's L2 penalty on the critics' kernels, if ``critic_weight_decay`` is set."""
        if self.config.critic_weight_decay == 0:
            return loss
        kernels = [v for v in self.critic_variables() if v.path.endswith("kernel")]
        return loss + self.config.critic_weight_decay * tf.add_n([tf.reduce_sum(tf.square(k)) for k in kernels])

    def _report(self, losses: Losses) -> tuple[float, float]:
        """Losses as floats; a call whose steps never moved the actor (TD3) reports its last actor loss."""
        if float(losses.actor_steps) > 0:
            self._last_actor_loss = float(losses.actor)
        return float(losses.critic), self._last_actor_loss

    def critic_variables(self) -> list[tf.Variable]:
        """What the critic optimizer trains (TD3: both critics)."""
        return self.critic.trainable_variables

    def networks(self) -> dict[str, keras.Model]:
        """Every network the agent holds, by name (parameter noise adds its perturbed actor)."""
        models = {"actor": self.actor, "critic": self.critic,
                  "target_actor": self.target_actor, "target_critic": self.target_critic}  # fmt: skip
        if self.perturbed_actor is not None:
            models["perturbed_actor"] = self.perturbed_actor
        return models

    @property
    def perturbed_actor(self) -> Actor | None:
        """Parameter noise's perturbed copy of the actor, or ``None`` with action noise."""
        return getattr(self.noise, "perturbed_actor", None)

    def end_episode(self, batch_size: int = 64) -> None:
        """Called by ``train`` after each episode: the exploration decays, resets or adapts."""
        enough = self.buffer.size() >= batch_size
        self.noise.end_episode((lambda: self.buffer.uniform_sample(batch_size).states) if enough else None)
