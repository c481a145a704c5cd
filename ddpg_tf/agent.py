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

import dataclasses
import inspect
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import keras
import numpy as np
import tensorflow as tf
from tensorflow.python.eager import record  # is a gradient tape watching? (see _DirectCall)

from ddpg_tf.checks import action_bounds, as_vector, check_env_spaces
from ddpg_tf.hyperparameters import Hyperparameters
from ddpg_tf.networks import Actor, Critic, build_actor, build_critic
from ddpg_tf.noise import NOISE_TYPES, Exploration, ParameterNoise
from ddpg_tf.persistence import load_agent, restore_agent, save_agent
from ddpg_tf.prioritized_replay import PrioritizedReplayBuffer
from ddpg_tf.replay_buffer import ReplayBuffer
from ddpg_tf.seeding import seed_sequence
from ddpg_tf.staging import InputStaging

NETWORKS = ("actor", "critic", "target_actor", "target_critic")


def soft_update(target: keras.Model, online: keras.Model, tau: Any) -> None:
    """``target = tau * online + (1 - tau) * target`` for every variable (works eagerly and in graphs).

    :param target: the slowly following copy, changed in place.
    :param online: the network being trained (same architecture).
    :param tau: the step towards it: 1 copies, small values follow slowly (the tutorial's 0.005).
    """
    for target_var, online_var in zip(target.weights, online.weights, strict=True):
        target_var.assign(tau * online_var + (1.0 - tau) * target_var)


def _signature_with_hyperparameters(init: Callable[..., None]) -> inspect.Signature:
    """``__init__``'s signature with each hyperparameter as a keyword, for ``help()`` and editors."""
    positional = [p for p in inspect.signature(init).parameters.values() if p.kind is not p.VAR_KEYWORD]
    defaults = Hyperparameters.defaults()
    keywords = [
        inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=defaults[name], annotation=field.type)
        for field in dataclasses.fields(Hyperparameters)
        for name in [field.name]
    ]
    return inspect.Signature(positional + keywords, return_annotation=None)


class _DirectCall:
    """A traced concrete function, called through TensorFlow's flat entry point when it can be.

    ``ConcreteFunction.__call__`` re-checks its arguments and gathers the captured
    variables' handles on every call (56 on the update). The traced signature is fixed,
    so that is done once here; with the ``[gamma, tau]`` tensor kept between calls it cut
    the Python share of a single-step ``learn`` from 0.92 to 0.63 ms under the profiler
    (``benchmarks/results/profile_step.json``). Inside a gradient tape, which must see
    the variables being read, it takes the ordinary path.
    """

    def __init__(self, concrete: Any) -> None:
        self.concrete = concrete
        self._atomic = getattr(concrete, "_inference_function", None)
        captures = getattr(concrete, "_captured_inputs", None)
        # Only plain captured tensors can be cached; a deferred capture is re-read per call.
        plain = captures is not None and not any(callable(c) for c in captures)
        self._captures = list(concrete.captured_inputs) if plain else None

    def __call__(self, *args: tf.Tensor) -> Any:
        if self._atomic is None or self._captures is None or record.could_possibly_record():
            return self.concrete(*args)
        return self._atomic.call_preflattened([*args, *self._captures])


class CompiledFunctions:
    """The agent's compiled TensorFlow functions, from an explicit table, each traced on first use.

    Calling a concrete function skips ``tf.function``'s per-call argument matching,
    which on these small networks costs more than the maths (about 0.25 ms of a
    0.4 ms policy call here), so each entry is traced once for fixed input signatures.
    """

    def __init__(self, table: dict[str, tuple[Callable[..., Any], list[tf.TensorSpec]]], jit_compile: bool) -> None:
        self.table = table
        self.jit_compile = jit_compile
        self._traced: dict[str, Any] = {}

    def __getitem__(self, name: str) -> Any:
        if name not in self._traced:
            if name not in self.table:
                raise KeyError(f"no compiled function {name!r}; the table has {sorted(self.table)}")
            function, specs = self.table[name]
            concrete = tf.function(function, jit_compile=self.jit_compile).get_concrete_function(*specs)
            self._traced[name] = _DirectCall(concrete)
        return self._traced[name]


class DDPGAgent:
    """Deep Deterministic Policy Gradient with the tutorial's names and defaults.

    ``DDPGAgent(state_dim, action_dim, action_high)`` as in the tutorial, or
    ``DDPGAgent.from_env(env)``. Every keyword argument is a field of
    ``ddpg_tf.hyperparameters.Hyperparameters`` (its docstring and
    ``python -m ddpg_tf train --help`` list them with their meaning and defaults).

    :param state_dim: length of the observation vector.
    :param action_dim: number of action dimensions.
    :param action_high: upper action bound, a scalar or one per dimension.
    :param action_low: lower action bound; ``None`` means ``-action_high`` (the tutorial's symmetric case).
    :param hyperparameters: ``actor_lr=0.001, critic_lr=0.002, gamma=0.99, tau=0.005,
        noise_stddev=0.2, noise_type="gaussian", ...``: see ``Hyperparameters``.
    """

    def __init__(
        self,
        state_dim: int,
        action_dim: int,
        action_high: Any,
        action_low: Any = None,
        **hyperparameters: Any,
    ) -> None:
        if int(state_dim) < 1:
            raise ValueError(f"state_dim must be a positive integer, got {state_dim}")
        self.config = config = Hyperparameters.from_mapping(hyperparameters)
        self.state_dim = int(state_dim)
        self.action_dim = int(action_dim)
        self.action_low, self.action_high = action_bounds(self.action_dim, action_high, action_low)
        self.gamma = float(config.gamma)
        self.tau = float(config.tau)
        self.seed = config.seed

        # With no seed, the generators follow numpy's global state (keras.utils.set_random_seed).
        noise_seed, buffer_seed, smoothing_seed = seed_sequence(config.seed).spawn(3)
        if config.seed is not None:
            keras.utils.set_random_seed(config.seed)  # the networks' initial weights
        self.actor = self._new_actor()
        self.critic = build_critic(self._new_critic(), self.state_dim, self.action_dim)
        self.target_actor = self._new_actor()
        self.target_critic = build_critic(self._new_critic(), self.state_dim, self.action_dim)
        # Built above, so get_weights() is not empty and this really copies.
        self.target_actor.set_weights(self.actor.get_weights())
        self.target_critic.set_weights(self.critic.get_weights())
        # TD3's second critic, built after the four DDPG networks so that their weights stay as DDPG's.
        self.critic_2: Critic | None = None
        self.target_critic_2: Critic | None = None
        if config.twin_critics:
            self.critic_2 = build_critic(self._new_critic(), self.state_dim, self.action_dim)
            self.target_critic_2 = build_critic(self._new_critic(), self.state_dim, self.action_dim)
            self.target_critic_2.set_weights(self.critic_2.get_weights())

        self.actor_optimizer = keras.optimizers.Adam(learning_rate=config.actor_lr)
        self.critic_optimizer = keras.optimizers.Adam(learning_rate=config.critic_lr)  # one Adam for both critics
        self.actor_optimizer.build(self.actor.trainable_variables)
        self.critic_optimizer.build(self._critic_variables())
        # TD3's counters: critic steps (for the delay) and the smoothing noise's stateless seed.
        self.critic_steps = tf.Variable(0, dtype=tf.int64, trainable=False, name="critic_steps")
        first_seed = int(smoothing_seed.generate_state(1)[0])
        self.smoothing_seed = tf.Variable([first_seed, 0], dtype=tf.int64, trainable=False, name="smoothing_seed")

        if config.prioritized_replay:
            self.buffer: ReplayBuffer = PrioritizedReplayBuffer(
                config.buffer_capacity, self.state_dim, self.action_dim, buffer_seed,
                config.per_alpha, config.per_beta, config.per_beta_steps,
            )  # fmt: skip
        else:
            self.buffer = ReplayBuffer(config.buffer_capacity, self.state_dim, self.action_dim, seed=buffer_seed)
        self.noise: Exploration = NOISE_TYPES[config.noise_type](
            self.action_dim, config.noise_stddev, decay=config.noise_decay, min_stddev=config.min_noise_stddev,
            seed=noise_seed,
        )  # fmt: skip
        if isinstance(self.noise, ParameterNoise):
            self.noise.bind(self.actor, self._new_actor)  # explores with a perturbed copy, redrawn each episode
        self._compiled = CompiledFunctions(self._compiled_table(), config.jit_compile)
        self._inputs = InputStaging()  # the calls' input tensors, refilled in place (ddpg_tf/staging.py)
        self._last_actor_loss = float("nan")
        self._rates_key: tuple[float, float] | None = None  # the (gamma, tau) that _rates_tensor holds
        self._rates_tensor: tf.Tensor | None = None

    def _new_actor(self) -> Actor:
        actor = Actor(self.action_dim, self.action_high, self.action_low, self.config.hidden_units,
                      self.config.layer_norm, self.config.final_layer_init)  # fmt: skip
        return build_actor(actor, self.state_dim)

    def _new_critic(self) -> Critic:
        return Critic(self.config.hidden_units, self.config.layer_norm, self.config.final_layer_init,
                      self.config.split_action_gradient)  # fmt: skip

    def _compiled_table(self) -> dict[str, tuple[Callable[..., Any], list[tf.TensorSpec]]]:
        """Every compiled function the agent calls, with the input signature it is traced for."""
        states = tf.TensorSpec([None, self.state_dim], tf.float32)
        batches = tf.TensorSpec([None, None, self.buffer.row_width], tf.float32)
        rates = tf.TensorSpec([2], tf.float32)  # gamma, tau
        weights = tf.TensorSpec([None, None, 1], tf.float32)
        table = {
            "policy": (self.actor.call, [states]),
            "learn": (self._learn_steps_graph, [batches, rates]),
            # the tutorial's rhythm: one update, then the updated actor's action at the next state
            "learn_and_act": (self._learn_and_act_graph, [batches, rates, states]),
            # prioritized replay: importance weights in, TD errors out
            "learn_weighted": (self._learn_weighted_steps_graph, [batches, rates, weights]),
        }
        if self.perturbed_actor is not None:
            table["perturbed_policy"] = (self.perturbed_actor.call, [states])
        return table

    @property
    def hyperparameters(self) -> dict[str, Any]:
        """The agent's settings as a plain dict (what ``config.json`` saves); ``gamma``/``tau`` as now set."""
        return {**self.config.to_dict(), "gamma": self.gamma, "tau": self.tau}

    def _critic_variables(self) -> list[tf.Variable]:
        critics = [self.critic] if self.critic_2 is None else [self.critic, self.critic_2]
        return [variable for critic in critics for variable in critic.trainable_variables]

    def networks(self) -> dict[str, keras.Model]:
        """Every network the agent holds, by name (TD3 adds a second critic, parameter noise a perturbed actor)."""
        models = {name: getattr(self, name) for name in NETWORKS}
        if self.critic_2 is not None:
            models["critic_2"], models["target_critic_2"] = self.critic_2, self.target_critic_2
        if self.perturbed_actor is not None:
            models["perturbed_actor"] = self.perturbed_actor
        return models

    @property
    def perturbed_actor(self) -> Actor | None:
        """Parameter noise's perturbed copy of the actor, or ``None`` with action noise."""
        return getattr(self.noise, "perturbed_actor", None)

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
        """The actor's action for one state, plus exploration if asked, clipped to the bounds.

        :param state: one observation, shape ``(state_dim,)``.
        :param add_noise: explore (training) or not (testing). With
            ``noise_type="parameter"`` the exploring action comes from the perturbed actor.
        :return: float32 action of shape ``(action_dim,)`` inside ``[action_low, action_high]``.
        """
        state = as_vector(state, self.state_dim, "state")
        perturbed = add_noise and self.perturbed_actor is not None
        policy = self._compiled["perturbed_policy" if perturbed else "policy"]
        return self._finish_action(policy(self._inputs.tensor_of(state[None])).numpy()[0], add_noise)

    def policy_snapshot(self, add_noise: bool = True) -> Callable[[Any], np.ndarray]:
        """``get_action`` as a numpy function of the state, frozen at the current weights.

        Faster than ``get_action`` (no TensorFlow call), and exactly as right until
        the actor's weights change: take a new snapshot after every update.
        """
        forward = (self.noise.acting_actor(self.actor) if add_noise else self.actor).numpy_forward()

        def act(state: Any) -> np.ndarray:
            return self._finish_action(forward(as_vector(state, self.state_dim, "state")), add_noise)

        return act

    def _finish_action(self, action: np.ndarray, add_noise: bool) -> np.ndarray:
        """Add the exploration's noise (none for parameter noise: its actor explored already) and clip."""
        if add_noise:
            action = self.noise.add_to(action)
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
        batches = self.buffer.sample_for_update(num_updates, batch_size)
        if batches.weights is None:
            critic_loss, actor_loss = self._compiled["learn"](self._inputs.tensor_of(batches.rows), self._rates())
        else:  # the buffer weights the update and wants the TD errors back
            learn = self._compiled["learn_weighted"]
            critic_loss, actor_loss, td_errors = learn(self._inputs.tensor_of(batches.rows), self._rates(),
                                                       self._inputs.tensor_of(batches.weights))  # fmt: skip
            self.buffer.update_priorities(batches.indices, td_errors.numpy())
        return self._losses(critic_loss, actor_loss)

    def learn_and_act(self, next_state: Any, batch_size: int = 64) -> tuple[tuple[float, float] | None, np.ndarray]:
        """``update(batch_size)``, then the updated actor's noise-free action at ``next_state``, in one call.

        The tutorial's loop asks for an action right after every update; doing both in
        one compiled call saves one TensorFlow call per environment step: 409.5 against
        379.5 env steps/s in benchmarks/results/speed.json (11 and 2 per cent in earlier runs).
        ``explore(action)`` then adds the noise ``get_action`` would have added, so a loop
        that uses it draws the same noise.
        Before the buffer holds a batch there is no update: the action comes alone.
        Prioritized replay and parameter noise take the two separate calls.

        :return: ``(losses or None, action)`` with the action of shape ``(action_dim,)``, not clipped.
        """
        state = as_vector(next_state, self.state_dim, "next_state")[None]
        if self.buffer.size() < batch_size or self.config.prioritized_replay or self.perturbed_actor is not None:
            losses = self.learn(1, batch_size)  # None while the buffer holds less than a batch
            return losses, self._compiled["policy"](self._inputs.tensor_of(state)).numpy()[0]
        rows = self._inputs.tensor_of(self.buffer.sample_for_update(1, batch_size).rows)
        learn_and_act = self._compiled["learn_and_act"]
        critic_loss, actor_loss, action = learn_and_act(rows, self._rates(), self._inputs.tensor_of(state))
        return self._losses(critic_loss, actor_loss), action.numpy()[0]

    def explore(self, action: np.ndarray) -> np.ndarray:
        """The exploring action ``get_action(state)`` returns, from the actor's action at that state.

        Only for action noise: with parameter noise the perturbed actor explores (use ``get_action``).
        """
        if self.perturbed_actor is not None:
            raise ValueError("explore() adds action noise; with noise_type='parameter' use get_action(state)")
        return self._finish_action(np.asarray(action, dtype=np.float32), add_noise=True)

    def _rates(self) -> tf.Tensor:
        """``[gamma, tau]`` as the compiled update takes them, rebuilt only when either was changed."""
        key = (self.gamma, self.tau)
        if self._rates_key != key:
            self._rates_key, self._rates_tensor = key, tf.constant(np.array(key, dtype=np.float32))
        return self._rates_tensor

    def _losses(self, critic_loss: tf.Tensor, actor_loss: tf.Tensor) -> tuple[float, float]:
        actor = float(actor_loss)
        if np.isnan(actor):  # a delayed actor (TD3) that did not move in this call: report its last loss
            actor = self._last_actor_loss
        self._last_actor_loss = actor
        return float(critic_loss), actor

    def target_actions(self, next_states: Any) -> tf.Tensor:
        """The action the target uses at ``s'``: ``mu'(s')``, with TD3's smoothing noise if it is on.

        Smoothing adds ``N(0, target_policy_noise)`` clipped to ``+-target_noise_clip`` (both
        as fractions of the action half-range), then clips into the action bounds.
        """
        actions = self.target_actor(next_states)
        if self.config.target_policy_noise > 0:
            half_range = tf.constant((self.action_high - self.action_low) / 2.0)
            seed = self.smoothing_seed.assign_add(tf.constant([0, 1], tf.int64))
            noise = tf.random.stateless_normal(tf.shape(actions), seed=seed) * self.config.target_policy_noise
            clip = self.config.target_noise_clip
            actions = tf.clip_by_value(actions + tf.clip_by_value(noise, -clip, clip) * half_range,
                                       self.action_low, self.action_high)  # fmt: skip
        return actions

    def bellman_targets(self, rewards: Any, next_states: Any, dones: Any, gamma: Any = None) -> tf.Tensor:
        """``r + gamma * (1 - terminated) * Q'(s', mu'(s'))``, one per sample, shape ``(batch, 1)``.

        With ``twin_critics`` (TD3), ``Q'`` is the smaller of the two target critics' estimates.
        """
        gamma = self.gamma if gamma is None else gamma
        rewards = tf.reshape(tf.cast(rewards, tf.float32), (-1, 1))
        dones = tf.reshape(tf.cast(dones, tf.float32), (-1, 1))
        next_actions = self.target_actions(next_states)
        next_q = self.target_critic(next_states, next_actions)
        if self.target_critic_2 is not None:
            next_q = tf.minimum(next_q, self.target_critic_2(next_states, next_actions))
        return rewards + gamma * (1.0 - dones) * next_q

    def _train_step(self, states, actions, rewards, next_states, dones, gamma, tau, weights=None):
        # The target needs no gradient, so it is computed before the tape starts.
        targets = self.bellman_targets(rewards, next_states, dones, gamma)
        with tf.GradientTape() as tape:
            q_values = self.critic(states, actions)
            squared_errors = tf.square(targets - q_values)
            if self.critic_2 is not None:  # both critics regress on the same (clipped double-Q) target
                squared_errors = squared_errors + tf.square(targets - self.critic_2(states, actions))
            if weights is not None:  # importance sampling corrects prioritized replay's bias
                squared_errors = weights * squared_errors
            critic_loss = tf.reduce_mean(squared_errors)
            if self.config.critic_weight_decay > 0:  # the DDPG paper's L2 penalty on the critic's kernels
                kernels = [v for v in self._critic_variables() if v.path.endswith("kernel")]
                penalty = tf.add_n([tf.reduce_sum(tf.square(kernel)) for kernel in kernels])
                critic_loss += self.config.critic_weight_decay * penalty
        critic_vars = self._critic_variables()
        self.critic_optimizer.apply_gradients(zip(tape.gradient(critic_loss, critic_vars), critic_vars))

        if self.config.policy_delay == 1:
            actor_loss = self._actor_and_target_step(states, tau)
        else:  # TD3: the actor and the targets move every policy_delay critic steps (NaN: not this step)
            steps = self.critic_steps.assign_add(1)
            actor_loss = tf.cond(
                steps % self.config.policy_delay == 0,
                lambda: self._actor_and_target_step(states, tau),
                lambda: tf.constant(float("nan")),
            )
        return critic_loss, actor_loss, targets - q_values

    def _actor_and_target_step(self, states: tf.Tensor, tau: tf.Tensor) -> tf.Tensor:
        """The deterministic policy gradient step on the actor (through critic 1), then the soft updates."""
        with tf.GradientTape() as tape:
            actor_loss = -tf.reduce_mean(self.critic(states, self.actor(states)))
        actor_vars = self.actor.trainable_variables
        self.actor_optimizer.apply_gradients(zip(tape.gradient(actor_loss, actor_vars), actor_vars))

        soft_update(self.target_actor, self.actor, tau)
        soft_update(self.target_critic, self.critic, tau)
        if self.critic_2 is not None:
            soft_update(self.target_critic_2, self.critic_2, tau)
        return actor_loss

    def _learn_steps_graph(self, batches, rates):
        gamma, tau = rates[0], rates[1]
        num_steps = tf.shape(batches)[0]
        # The running sums as one vector rather than one scalar each: the same additions,
        # but under XLA here a loop carrying two scalar sums took 0.13 to 0.18 ms longer per
        # gradient step (README, Speed: where the speed comes from).
        totals = tf.zeros([3])
        for i in tf.range(num_steps):
            critic_loss, actor_loss, _ = self._train_step(*self.buffer.split(batches[i]), gamma, tau)
            totals += self._loss_terms(critic_loss, actor_loss)
        return self._mean_losses(totals, num_steps)

    def _loss_terms(self, critic_loss: tf.Tensor, actor_loss: tf.Tensor) -> tf.Tensor:
        """One step's ``[critic loss, actor loss, 1 if the actor moved]``, summed over a call's steps."""
        if self.config.policy_delay == 1:
            return tf.stack([critic_loss, actor_loss, tf.constant(1.0)])
        # TD3: only the steps that moved the actor count in its mean loss
        moved = tf.logical_not(tf.math.is_nan(actor_loss))
        return tf.stack([critic_loss, tf.where(moved, actor_loss, 0.0), tf.cast(moved, tf.float32)])

    @staticmethod
    def _mean_losses(totals: tf.Tensor, num_steps: tf.Tensor) -> tuple[tf.Tensor, tf.Tensor]:
        """The mean critic loss per step and the mean actor loss per actor step (NaN if the actor never moved)."""
        return totals[0] / tf.cast(num_steps, tf.float32), totals[1] / totals[2]

    def _learn_and_act_graph(self, batches, rates, next_states):
        critic_loss, actor_loss = self._learn_steps_graph(batches, rates)
        return critic_loss, actor_loss, self.actor.call(next_states)  # read after the update's writes

    def _learn_weighted_steps_graph(self, batches, rates, weights):
        # A twin of the loop above rather than one loop with options: TD-error
        # bookkeeping or an early return in the shared loop doubled the cost of a
        # one-step uniform call under XLA (measured: about 6 ms instead of 3).
        gamma, tau = rates[0], rates[1]
        num_steps = tf.shape(batches)[0]
        totals = tf.zeros([3])
        td_errors = tf.TensorArray(tf.float32, size=num_steps)
        for i in tf.range(num_steps):
            critic_loss, actor_loss, td = self._train_step(*self.buffer.split(batches[i]), gamma, tau, weights[i])
            totals += self._loss_terms(critic_loss, actor_loss)
            td_errors = td_errors.write(i, td[:, 0])
        return (*self._mean_losses(totals, num_steps), td_errors.stack())

    def update_target_networks(self) -> None:
        """Soft update of every target network with rate ``tau``."""
        soft_update(self.target_actor, self.actor, self.tau)
        soft_update(self.target_critic, self.critic, self.tau)
        if self.critic_2 is not None:
            soft_update(self.target_critic_2, self.critic_2, self.tau)

    def end_episode(self, batch_size: int = 64) -> None:
        """Called by ``train`` after each episode: the exploration decays, resets or adapts.

        Parameter noise adapts its scale on ``batch_size`` replayed states (once the
        buffer holds that many) and draws a new perturbed actor.
        """
        enough = self.buffer.size() >= batch_size
        self.noise.end_episode((lambda: self.buffer.uniform_sample(batch_size)[0]) if enough else None)

    def perturbation_distance(self, batch_size: int = 64) -> float:
        """RMS difference between the actor's and the perturbed actor's actions on replayed states."""
        if not isinstance(self.noise, ParameterNoise):
            raise ValueError("perturbation_distance needs noise_type='parameter'")
        return self.noise.distance(self.buffer.uniform_sample(batch_size)[0])

    # --- saving and loading (ddpg_tf.persistence) ---
    def save(self, path: str | os.PathLike) -> Path:
        """Write the agent to the folder ``path``: networks, optimizers, buffer and settings.

        ``actor.keras`` there can also be loaded on its own with ``keras.models.load_model``.
        """
        return save_agent(self, path)

    @classmethod
    def load(cls, path: str | os.PathLike) -> DDPGAgent:
        """Rebuild an agent saved by ``save``; it acts and trains on exactly where it stopped."""
        return load_agent(cls, path)

    def restore(self, path: str | os.PathLike) -> None:
        """Load a saved agent's state into this one (same sizes and bounds), e.g. to resume training."""
        restore_agent(self, path)

    def export_actor(self, path: str | os.PathLike) -> Path:
        """Write the actor as a TensorFlow SavedModel, for use outside Python training code.

        Serve it with ``tf.saved_model.load(path).serve(states)`` (float32, shape
        ``(batch, state_dim)``): it returns the noise-free actions, already inside the bounds.
        """
        self.actor.export(str(path), verbose=False)
        return Path(path)


DDPGAgent.__init__.__signature__ = _signature_with_hyperparameters(DDPGAgent.__init__)  # type: ignore[attr-defined]
