"""The actor and critic networks, as subclassed Keras models like the tutorial's.

Both are built on their first call; ``DDPGAgent`` calls them once on zeros before
copying weights into the target networks, which is the step the tutorial missed.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import keras
import numpy as np
import tensorflow as tf

from ddpg_tf.checks import action_bounds


def _hidden_stack(units: Sequence[int], layer_norm: bool, prefix: str) -> list[keras.layers.Layer]:
    """Dense + ReLU layers; with ``layer_norm`` the normalisation sits between the two."""
    stack: list[keras.layers.Layer] = []
    for i, width in enumerate(units):
        if layer_norm:
            stack.append(keras.layers.Dense(width, name=f"{prefix}_dense_{i}"))
            stack.append(keras.layers.LayerNormalization(name=f"{prefix}_norm_{i}"))
            stack.append(keras.layers.Activation("relu", name=f"{prefix}_relu_{i}"))
        else:
            stack.append(keras.layers.Dense(width, activation="relu", name=f"{prefix}_dense_{i}"))
    return stack


@keras.saving.register_keras_serializable(package="ddpg_tf")
class Actor(keras.Model):
    """Deterministic policy: state -> action inside ``[action_low, action_high]``.

    The tutorial multiplies ``tanh`` by ``action_high``, which only fits symmetric
    bounds. Here tanh's ``[-1, 1]`` is mapped affinely onto ``[low, high]`` per
    dimension; with ``action_low=None`` that is exactly ``tanh * action_high``.
    """

    def __init__(
        self,
        action_dim: int,
        action_high: Any,
        action_low: Any = None,
        hidden_units: Sequence[int] = (400, 300),
        layer_norm: bool = False,
        **kwargs: Any,
    ) -> None:
        super().__init__(**kwargs)
        self.action_dim = int(action_dim)
        self.action_low, self.action_high = action_bounds(self.action_dim, action_high, action_low)
        self.hidden_units = tuple(int(u) for u in hidden_units)
        self.layer_norm = bool(layer_norm)
        self.hidden = _hidden_stack(self.hidden_units, self.layer_norm, "actor")
        self.output_layer = keras.layers.Dense(self.action_dim, activation="tanh", name="actor_out")
        self._scale = tf.constant((self.action_high - self.action_low) / 2.0)
        self._offset = tf.constant((self.action_high + self.action_low) / 2.0)

    def call(self, states: tf.Tensor) -> tf.Tensor:
        x = states
        for layer in self.hidden:
            x = layer(x)
        return self._offset + self._scale * self.output_layer(x)

    def numpy_forward(self) -> Callable[[np.ndarray], np.ndarray]:
        """This actor's forward pass in plain numpy, frozen at the current weights.

        A compiled TensorFlow call costs about 0.2 ms here, the same tiny forward pass
        in numpy about 10 microseconds. Between two updates the weights do not move,
        so ``train`` acts through such a snapshot when it updates every N > 1 steps.
        """
        steps: list[tuple[str, list[np.ndarray], float]] = []
        for layer in self.hidden:
            if isinstance(layer, keras.layers.Dense):
                kind = "dense_relu" if layer.activation is keras.activations.relu else "dense"
                steps.append((kind, layer.get_weights(), 0.0))
            elif isinstance(layer, keras.layers.LayerNormalization):
                steps.append(("norm", layer.get_weights(), float(layer.epsilon)))
            else:
                steps.append(("relu", [], 0.0))
        kernel, bias = self.output_layer.get_weights()
        scale, offset = self._scale.numpy(), self._offset.numpy()

        def forward(states: np.ndarray) -> np.ndarray:
            x = np.asarray(states, dtype=np.float32)
            for kind, weights, epsilon in steps:
                if kind == "norm":
                    gamma, beta = weights
                    mean = x.mean(axis=-1, keepdims=True)
                    variance = x.var(axis=-1, keepdims=True)
                    x = (x - mean) / np.sqrt(variance + epsilon) * gamma + beta
                elif kind == "relu":
                    x = np.maximum(x, 0.0)
                else:
                    x = x @ weights[0] + weights[1]
                    if kind == "dense_relu":
                        x = np.maximum(x, 0.0)
            return offset + scale * np.tanh(x @ kernel + bias)

        return forward

    def get_config(self) -> dict[str, Any]:
        config = super().get_config()
        config.update(
            action_dim=self.action_dim,
            action_high=self.action_high.tolist(),
            action_low=self.action_low.tolist(),
            hidden_units=list(self.hidden_units),
            layer_norm=self.layer_norm,
        )
        return config


@keras.saving.register_keras_serializable(package="ddpg_tf")
class Critic(keras.Model):
    """Action-value function Q(state, action), called as ``critic(states, actions)``.

    As in the tutorial (and the DDPG paper) the action joins after the first layer.
    """

    def __init__(self, hidden_units: Sequence[int] = (400, 300), layer_norm: bool = False, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        if len(hidden_units) < 1:
            raise ValueError("the critic needs at least one hidden layer before the action joins")
        self.hidden_units = tuple(int(u) for u in hidden_units)
        self.layer_norm = bool(layer_norm)
        stack = _hidden_stack(self.hidden_units, self.layer_norm, "critic")
        per_layer = 3 if self.layer_norm else 1
        self.state_layers = stack[:per_layer]
        self.joint_layers = stack[per_layer:]
        self.output_layer = keras.layers.Dense(1, name="critic_out")

    def call(self, states: tf.Tensor, actions: tf.Tensor) -> tf.Tensor:
        x = states
        for layer in self.state_layers:
            x = layer(x)
        x = tf.concat([x, tf.cast(actions, x.dtype)], axis=-1)
        for layer in self.joint_layers:
            x = layer(x)
        return self.output_layer(x)

    def get_config(self) -> dict[str, Any]:
        config = super().get_config()
        config.update(hidden_units=list(self.hidden_units), layer_norm=self.layer_norm)
        return config


def build_actor(actor: Actor, state_dim: int) -> Actor:
    """Create the actor's weights by calling it once on a zero state."""
    actor(np.zeros((1, state_dim), dtype=np.float32))
    return actor


def build_critic(critic: Critic, state_dim: int, action_dim: int) -> Critic:
    """Create the critic's weights by calling it once on a zero state and action."""
    critic(np.zeros((1, state_dim), dtype=np.float32), np.zeros((1, action_dim), dtype=np.float32))
    return critic
