"""Faster agents that give the readable agents' numbers: the same ``train_step``, called more cheaply.

``FastAgent`` wraps any agent class of the package (``FastDDPGAgent``, ``FastTD3Agent``):

* its compiled calls are traced once and made through TensorFlow's flat entry point
  (``compiled.py``), with input tensors refilled in place (``staging.py``);
* in the tutorial's rhythm (one update per environment step) ``update`` also computes the
  updated actor's action at the state the environment is in, in the same call, and
  ``get_action`` there uses it instead of a call of its own;
* when ``train`` updates every N > 1 steps, exploring actions come from a numpy copy of
  the actor (``numpy_policy.py``), refreshed after every update;
* ``split_action_gradient=True`` builds critics whose action gradient skips work the
  actor's step does not use (``split_gradient.py``).

Every loss and weight is the same bit for bit as the readable agent's
(``tests/test_fast_agent.py``); the numpy copy's actions can differ in the last bits, so
grouped runs follow their own (equally seeded) course.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import tensorflow as tf

from ddpg_tf.agent import DDPGAgent, Losses
from ddpg_tf.algorithms.prioritized_replay import PrioritizedReplay
from ddpg_tf.algorithms.td3 import TD3Agent
from ddpg_tf.checks import as_vector
from ddpg_tf.fast.compiled import CompiledFunctions
from ddpg_tf.fast.numpy_policy import mirrors, numpy_forward
from ddpg_tf.fast.split_gradient import SplitGradientCritic
from ddpg_tf.fast.staging import InputStaging
from ddpg_tf.networks import Critic, build_critic
from ddpg_tf.replay_buffer import ReplayBuffer


class NewestReplayBuffer(ReplayBuffer):
    """A ``ReplayBuffer`` that remembers the next state of the transition added last."""

    newest_next_state: np.ndarray | None = None

    def add(self, state: Any, action: Any, reward: float, next_state: Any, done: bool) -> None:
        super().add(state, action, reward, next_state, done)
        self.newest_next_state = self.fields.next_states[(self._next - 1) % self.capacity]


class FastAgent:
    """The speed machinery, for ``class FastDDPGAgent(FastAgent, DDPGAgent)`` and its siblings."""

    handles = frozenset({"split_action_gradient"})

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._inputs = InputStaging()
        self.numpy_acting = False  # set by start_training: act through a numpy copy between grouped updates

    def _compile(self) -> None:
        super()._compile()
        self._compiled = CompiledFunctions(self._compiled_table(), self.config.jit_compile)
        self._snapshot: Callable[[np.ndarray], np.ndarray] | None = None
        self._prepared: tuple[np.ndarray, np.ndarray] | None = None  # (state, the updated actor's action there)

    def _new_critic(self) -> Critic:
        if not self.config.split_action_gradient:
            return super()._new_critic()
        config = self.config
        critic = SplitGradientCritic(config.hidden_units, config.layer_norm, config.final_layer_init,
                                     config.critic_action_layer)  # fmt: skip
        return build_critic(critic, self.state_dim, self.action_dim)

    def _new_buffer(self) -> ReplayBuffer:
        return NewestReplayBuffer(self.config.buffer_capacity, self.state_dim, self.action_dim, seed=self.buffer_seed)

    def _compiled_table(self) -> dict[str, tuple[Callable[..., Any], list[tf.TensorSpec]]]:
        """Every compiled function the agent calls, with the input signature it is traced for."""
        states = tf.TensorSpec([None, self.state_dim], tf.float32)
        rows = tf.TensorSpec([None, None, 2 * self.state_dim + self.action_dim + 2], tf.float32)
        return {
            "policy": (self.actor.call, [states]),
            "exploring_policy": (self.noise.acting_actor(self.actor).call, [states]),
            "learn": (lambda rows: tuple(self.train_steps(self.unpack(rows))), [rows]),
            # the tutorial's rhythm: one update, then the updated actor's action at the next state
            "learn_and_act": (lambda rows, states: (*self.train_steps(self.unpack(rows)), self.actor.call(states)),
                              [rows, states]),  # fmt: skip
        }

    def sample_rows(self, num_batches: int, batch_size: int) -> np.ndarray:
        """``num_batches`` sampled batches as packed rows, shape ``(num_batches, batch_size, width)``."""
        return self.buffer.sample_batches(num_batches, batch_size).packed()

    def start_training(self, update_every: int | str) -> None:
        # N steps or "episode": several steps between updates, acted through a numpy copy of the
        # actor, unless that copy would not compute what the actor does (an overridden call)
        self.numpy_acting = update_every != 1 and mirrors(self.noise.acting_actor(self.actor))

    def get_action(self, state: Any, add_noise: bool = True) -> np.ndarray:
        state = as_vector(state, self.state_dim, "state")
        if add_noise and self._prepared is not None and np.array_equal(self._prepared[0], state):
            action = self._prepared[1]  # the fused update already ran the updated actor here
        elif add_noise and self.numpy_acting:
            self._snapshot = self._snapshot or numpy_forward(self.noise.acting_actor(self.actor))
            action = self._snapshot(state)
        else:
            policy = self._compiled["exploring_policy" if add_noise else "policy"]
            action = policy(self._inputs.tensor_of(state[None])).numpy()[0]
        if add_noise:
            action = self.noise.add_to(action)
        return np.clip(action, self.action_low, self.action_high).astype(np.float32)

    def update(self, batch_size: int = 64, steps: int = 1) -> tuple[float, float] | None:
        self._prepared = None
        fuse = steps == 1 and self.perturbed_actor is None and self.buffer.newest_next_state is not None
        if fuse:
            state = self.buffer.newest_next_state.copy()
            states = self._inputs.tensor_of(state[None])
            if not self.ready_to_learn(batch_size):
                self._prepared = (state, self._compiled["policy"](states).numpy()[0])
                return None
            *losses, action = self._compiled["learn_and_act"](self._inputs.tensor_of(self.sample_rows(1, batch_size)),
                                                              states)  # fmt: skip
            self._prepared = (state, action.numpy()[0])
        else:
            if not self.ready_to_learn(batch_size):
                return None
            losses = self._compiled["learn"](self._inputs.tensor_of(self.sample_rows(steps, batch_size)))
        return self._report(Losses(*losses))

    def _report(self, losses: Losses) -> tuple[float, float]:
        self._snapshot = None  # every update, whichever class's update ran, ends here: the weights moved
        return super()._report(losses)

    def end_episode(self, batch_size: int = 64) -> None:
        super().end_episode(batch_size)
        self._snapshot = self._prepared = None  # parameter noise drew a new perturbed actor

    def restore(self, path: Any) -> None:
        super().restore(path)
        self._snapshot = self._prepared = None


class FastDDPGAgent(FastAgent, DDPGAgent):
    """``DDPGAgent``'s numbers, faster (see the module's docstring)."""


class FastTD3Agent(FastAgent, TD3Agent):
    """``TD3Agent``'s numbers, faster."""

    handles = FastAgent.handles | TD3Agent.handles


class FastPrioritizedDDPGAgent(PrioritizedReplay, FastAgent, DDPGAgent):
    """``PrioritizedDDPGAgent``'s numbers; only its acting is faster (its update is the readable one)."""

    handles = FastAgent.handles | PrioritizedReplay.handles
