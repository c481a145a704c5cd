"""The actor and critic networks, as subclassed Keras models like the tutorial's.

Both are built on their first call; ``DDPGAgent`` calls them once on zeros before
copying weights into the target networks, which is the step the tutorial missed.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import keras
import numpy as np
import tensorflow as tf

from ddpg_tf.checks import action_bounds


def _hidden_stack(units: Sequence[int], layer_norm: bool, prefix: str) -> list[list[keras.layers.Layer]]:
    """One block of layers per hidden width: Dense + ReLU, with layer norm between the two if asked."""
    blocks: list[list[keras.layers.Layer]] = []
    for i, width in enumerate(units):
        if layer_norm:
            blocks.append([
                keras.layers.Dense(width, name=f"{prefix}_dense_{i}"),
                keras.layers.LayerNormalization(name=f"{prefix}_norm_{i}"),
                keras.layers.Activation("relu", name=f"{prefix}_relu_{i}"),
            ])  # fmt: skip
        else:
            blocks.append([keras.layers.Dense(width, activation="relu", name=f"{prefix}_dense_{i}")])
    return blocks


def _output_initializers(width: float | None) -> dict[str, Any]:
    """Dense keyword arguments for an output layer: U(-width, width) weights and biases, or Keras' default."""
    if width is None:
        return {}
    return {"kernel_initializer": keras.initializers.RandomUniform(-width, width),
            "bias_initializer": keras.initializers.RandomUniform(-width, width)}  # fmt: skip


def run_layers(layers: Sequence[keras.layers.Layer], x: tf.Tensor) -> tf.Tensor:
    for layer in layers:
        x = layer(x)
    return x


@keras.saving.register_keras_serializable(package="ddpg_tf")
class Actor(keras.Model):
    """Deterministic policy: state -> action inside ``[action_low, action_high]``.

    The tutorial multiplies ``tanh`` by ``action_high``, which only fits symmetric
    bounds. Here tanh's ``[-1, 1]`` is mapped affinely onto ``[low, high]`` per
    dimension; with ``action_low=None`` that is exactly ``tanh * action_high``.

    :param action_dim: number of action dimensions.
    :param action_high: upper bound, a scalar or one per dimension.
    :param action_low: lower bound; ``None`` means ``-action_high`` (the tutorial's case).
    :param hidden_units: hidden layer widths (the tutorial's 400, 300).
    :param layer_norm: layer normalisation between each hidden Dense layer and its ReLU.
    :param final_layer_init: draw the output layer's weights and biases from U(-w, w)
        (the DDPG paper's 3e-3, so the first actions and Q values start near zero);
        ``None``: Keras' default, as in the tutorial.
    """

    def __init__(
        self,
        action_dim: int,
        action_high: Any,
        action_low: Any = None,
        hidden_units: Sequence[int] = (400, 300),
        layer_norm: bool = False,
        final_layer_init: float | None = None,
        **kwargs: Any,
    ) -> None:
        super().__init__(**kwargs)
        self.final_layer_init = final_layer_init
        self.action_dim = int(action_dim)
        self.action_low, self.action_high = action_bounds(self.action_dim, action_high, action_low)
        self.hidden_units = tuple(int(u) for u in hidden_units)
        self.layer_norm = bool(layer_norm)
        self.blocks = _hidden_stack(self.hidden_units, self.layer_norm, "actor")
        self.output_layer = keras.layers.Dense(self.action_dim, activation="tanh", name="actor_out",
                                               **_output_initializers(final_layer_init))  # fmt: skip
        self.action_scale = tf.constant((self.action_high - self.action_low) / 2.0)
        self.action_offset = tf.constant((self.action_high + self.action_low) / 2.0)

    @property
    def hidden(self) -> list[keras.layers.Layer]:
        """The hidden layers in order, blocks flattened (what parameter noise perturbs)."""
        return [layer for block in self.blocks for layer in block]

    def call(self, states: tf.Tensor) -> tf.Tensor:
        return self.action_offset + self.action_scale * self.output_layer(run_layers(self.hidden, states))

    def get_config(self) -> dict[str, Any]:
        config = super().get_config()
        config.update(
            action_dim=self.action_dim,
            action_high=self.action_high.tolist(),
            action_low=self.action_low.tolist(),
            hidden_units=list(self.hidden_units),
            layer_norm=self.layer_norm,
            final_layer_init=self.final_layer_init,
        )
        return config


@keras.saving.register_keras_serializable(package="ddpg_tf")
class Critic(keras.Model):
    """Action-value function Q(state, action), called as ``critic(states, actions)``.

    As in the tutorial (and the DDPG paper) the action joins after the first layer by
    default; the TD3 paper and Stable-Baselines3 feed it at the input (``action_layer=0``).

    :param hidden_units: hidden layer widths (the tutorial's 400, 300).
    :param layer_norm: layer normalisation between each hidden Dense layer and its ReLU.
    :param final_layer_init: output layer weights and biases from U(-w, w); ``None``: Keras' default.
    :param action_layer: how many hidden layers see the state alone before the action joins.
    """

    def __init__(self, hidden_units: Sequence[int] = (400, 300), layer_norm: bool = False,
                 final_layer_init: float | None = None, action_layer: int = 1, **kwargs: Any) -> None:  # fmt: skip
        super().__init__(**kwargs)
        self.final_layer_init = final_layer_init
        self.hidden_units = tuple(int(u) for u in hidden_units)
        if not 0 <= int(action_layer) <= len(self.hidden_units):
            raise ValueError(f"action_layer must be from 0 to {len(self.hidden_units)}, got {action_layer}")
        self.action_layer = int(action_layer)
        self.layer_norm = bool(layer_norm)
        blocks = _hidden_stack(self.hidden_units, self.layer_norm, "critic")
        self.state_layers = [layer for block in blocks[: self.action_layer] for layer in block]  # the state alone
        self.joint_layers = [layer for block in blocks[self.action_layer :] for layer in block]  # with the action
        self.output_layer = keras.layers.Dense(1, name="critic_out", **_output_initializers(final_layer_init))

    def call(self, states: tf.Tensor, actions: tf.Tensor) -> tf.Tensor:
        x = run_layers(self.state_layers, states)
        x = tf.concat([x, tf.cast(actions, x.dtype)], axis=-1)
        return self.output_layer(run_layers(self.joint_layers, x))

    def get_config(self) -> dict[str, Any]:
        config = super().get_config()
        config.update(hidden_units=list(self.hidden_units), layer_norm=self.layer_norm,
                      final_layer_init=self.final_layer_init, action_layer=self.action_layer)  # fmt: skip
        return config


def build_actor(actor: Actor, state_dim: int) -> Actor:
    """Create the actor's weights by calling it once on a zero state."""
    actor(np.zeros((1, state_dim), dtype=np.float32))
    return actor


def build_critic(critic: Critic, state_dim: int, action_dim: int) -> Critic:
    """Create the critic's weights by calling it once on a zero state and action."""
    critic(np.zeros((1, state_dim), dtype=np.float32), np.zeros((1, action_dim), dtype=np.float32))
    return critic
