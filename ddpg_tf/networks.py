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


def _run(layers: Sequence[keras.layers.Layer], x: tf.Tensor) -> tf.Tensor:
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
        self._scale = tf.constant((self.action_high - self.action_low) / 2.0)
        self._offset = tf.constant((self.action_high + self.action_low) / 2.0)

    @property
    def hidden(self) -> list[keras.layers.Layer]:
        """The hidden layers in order, blocks flattened (what parameter noise perturbs)."""
        return [layer for block in self.blocks for layer in block]

    def call(self, states: tf.Tensor) -> tf.Tensor:
        return self._offset + self._scale * self.output_layer(_run(self.hidden, states))

    def numpy_forward(self) -> Callable[[np.ndarray], np.ndarray]:
        """This actor's forward pass in plain numpy, frozen at the current weights.

        A compiled TensorFlow call costs about 0.2 ms here, the same tiny forward pass
        in numpy about 10 microseconds. Between two updates the weights do not move,
        so ``train`` acts through such a snapshot when it updates every N > 1 steps.
        """
        steps = [_numpy_step(layer) for layer in self.hidden]
        if self.output_layer.activation is not keras.activations.tanh:
            raise TypeError(f"numpy_forward mirrors a tanh output layer, got {self.output_layer.activation}")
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
            final_layer_init=self.final_layer_init,
        )
        return config


def _numpy_step(layer: keras.layers.Layer) -> tuple[str, list[np.ndarray], float]:
    """How ``numpy_forward`` mirrors one hidden layer; anything it cannot mirror exactly is refused."""
    if isinstance(layer, keras.layers.Dense):
        if layer.activation is keras.activations.relu:
            return "dense_relu", layer.get_weights(), 0.0
        if layer.activation is keras.activations.linear:
            return "dense", layer.get_weights(), 0.0
        raise TypeError(f"numpy_forward cannot mirror layer {layer.name!r}: activation {layer.activation.__name__}")
    if isinstance(layer, keras.layers.LayerNormalization):
        axes = [layer.axis] if isinstance(layer.axis, int) else list(layer.axis)
        plain = layer.center and layer.scale and not getattr(layer, "rms_scaling", False)
        if not (plain and axes in ([-1], [1])):  # the feature axis of (batch, features)
            raise TypeError(f"numpy_forward mirrors layer norm over the feature axis with centre and scale, "
                            f"got {layer.name!r} (axis {layer.axis})")  # fmt: skip
        return "norm", layer.get_weights(), float(layer.epsilon)
    if isinstance(layer, keras.layers.Activation) and layer.activation is keras.activations.relu:
        return "relu", [], 0.0
    raise TypeError(f"numpy_forward cannot mirror layer {layer.name!r} ({type(layer).__name__})")


def _joined_dense(dense: keras.layers.Dense, features: tf.Tensor, actions: tf.Tensor) -> tf.Tensor:
    """``dense(concat([features, actions]))``, with the gradient at the actions as a product of its own.

    Autodiff differentiates the joined product into one (batch x width) @ (width x
    features + actions) product and slices it. The actor's step needs only the actions'
    slice (one column of 401 in the tutorial's critic), but XLA keeps the whole product,
    15.6 of the step's 156 MFLOP. Here the actions' part is multiplied on its own, so a step
    that uses only it skips the rest: 1.39 against 1.24 ms per grouped step and 2.30
    against 2.07 ms per single-step call in ``benchmarks/results/speed.txt``. The forward
    pass, the kernel's gradient and the features' gradient are autodiff's own operations,
    so the critic's step is bit for bit the default's; the actions' gradient is summed in
    another order, which changes the actor's updates in the last bits.
    """
    n = features.shape[-1]

    @tf.custom_gradient
    def product(features: tf.Tensor, actions: tf.Tensor, kernel: tf.Tensor) -> tuple[tf.Tensor, Callable]:
        joined = tf.concat([features, actions], axis=-1)

        def gradient(upstream: tf.Tensor) -> tuple[tf.Tensor, tf.Tensor, tf.Tensor]:
            joined_gradient = tf.matmul(upstream, kernel, transpose_b=True)  # autodiff's, sliced for the features
            actions_gradient = tf.matmul(upstream, kernel[n:], transpose_b=True)
            return joined_gradient[:, :n], actions_gradient, tf.matmul(joined, upstream, transpose_a=True)

        return tf.matmul(joined, kernel), gradient

    x = product(features, actions, tf.convert_to_tensor(dense.kernel))
    if dense.bias is not None:
        x = keras.ops.add(x, dense.bias)  # as Dense adds it (a BiasAdd, whose gradient sums in its own order)
    return dense.activation(x)


@keras.saving.register_keras_serializable(package="ddpg_tf")
class Critic(keras.Model):
    """Action-value function Q(state, action), called as ``critic(states, actions)``.

    As in the tutorial (and the DDPG paper) the action joins after the first layer.

    :param hidden_units: hidden layer widths; the first sees the state alone, the rest
        the state features and the action together (the tutorial's 400, 300).
    :param layer_norm: layer normalisation between each hidden Dense layer and its ReLU.
    :param final_layer_init: output layer weights and biases from U(-w, w); ``None``: Keras' default.
    :param split_action_gradient: the gradient at the action input as a product of its
        own, which the actor's step needs alone (see ``_joined_dense``); off: autodiff's.
    """

    def __init__(self, hidden_units: Sequence[int] = (400, 300), layer_norm: bool = False,
                 final_layer_init: float | None = None, split_action_gradient: bool = False,
                 **kwargs: Any) -> None:  # fmt: skip
        super().__init__(**kwargs)
        self.final_layer_init = final_layer_init
        self.split_action_gradient = bool(split_action_gradient)
        if len(hidden_units) < 1:
            raise ValueError("the critic needs at least one hidden layer before the action joins")
        self.hidden_units = tuple(int(u) for u in hidden_units)
        self.layer_norm = bool(layer_norm)
        first, *rest = _hidden_stack(self.hidden_units, self.layer_norm, "critic")
        self.state_layers = first  # the state alone
        self.joint_layers = [layer for block in rest for layer in block]  # state features and action together
        self.output_layer = keras.layers.Dense(1, name="critic_out", **_output_initializers(final_layer_init))

    def call(self, states: tf.Tensor, actions: tf.Tensor) -> tf.Tensor:
        x = _run(self.state_layers, states)
        actions = tf.cast(actions, x.dtype)
        # The first call builds the layers through Keras; the split product needs a built kernel.
        if self.split_action_gradient and self.joint_layers and self.joint_layers[0].built:
            first, *rest = self.joint_layers
            return self.output_layer(_run(rest, _joined_dense(first, x, actions)))
        x = tf.concat([x, actions], axis=-1)
        return self.output_layer(_run(self.joint_layers, x))

    def get_config(self) -> dict[str, Any]:
        config = super().get_config()
        config.update(hidden_units=list(self.hidden_units), layer_norm=self.layer_norm,
                      final_layer_init=self.final_layer_init,
                      split_action_gradient=self.split_action_gradient)  # fmt: skip
        return config


def build_actor(actor: Actor, state_dim: int) -> Actor:
    """Create the actor's weights by calling it once on a zero state."""
    actor(np.zeros((1, state_dim), dtype=np.float32))
    return actor


def build_critic(critic: Critic, state_dim: int, action_dim: int) -> Critic:
    """Create the critic's weights by calling it once on a zero state and action."""
    critic(np.zeros((1, state_dim), dtype=np.float32), np.zeros((1, action_dim), dtype=np.float32))
    return critic
