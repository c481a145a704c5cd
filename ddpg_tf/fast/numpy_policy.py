"""The actor's forward pass in plain numpy, for acting between updates.

A compiled TensorFlow call costs a fraction of a millisecond here; the same tiny
forward pass in numpy costs microseconds. Between two grouped updates the weights do
not move, so the fast agents act through such a copy when ``train`` updates every
N > 1 steps. Its sums run in another order than TensorFlow's, so its actions can differ
from ``get_action``'s in the last bits (``tests/test_policy_snapshot.py``).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import keras
import numpy as np

from ddpg_tf.checks import as_vector
from ddpg_tf.networks import Actor


def mirrors(actor: Any) -> bool:
    """True if ``numpy_forward`` computes what ``actor`` does: a package ``Actor`` whose ``call`` is its own."""
    return isinstance(actor, Actor) and type(actor).call is Actor.call


def numpy_forward(actor: Any) -> Callable[[np.ndarray], np.ndarray]:
    """``actor``'s forward pass (a ``ddpg_tf.networks.Actor``) in plain numpy, frozen at its current weights."""
    if not mirrors(actor):
        raise TypeError(f"numpy_forward mirrors ddpg_tf.networks.Actor.call; {type(actor).__name__} is another "
                        f"network or overrides call: run it through TensorFlow instead")  # fmt: skip
    steps = [_numpy_step(layer) for layer in actor.hidden]
    if actor.output_layer.activation is not keras.activations.tanh:
        raise TypeError(f"numpy_forward mirrors a tanh output layer, got {actor.output_layer.activation}")
    kernel, bias = actor.output_layer.get_weights()
    scale, offset = actor.action_scale.numpy(), actor.action_offset.numpy()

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


def policy_snapshot(agent: Any, add_noise: bool = True) -> Callable[[Any], np.ndarray]:
    """``agent.get_action`` as a numpy function of the state, frozen at the current weights.

    Exactly as right as ``get_action`` (up to the last bits) until the actor's weights
    change: take a new snapshot after every update. With ``add_noise`` it explores as
    ``get_action`` does (parameter noise: through the perturbed actor).
    """
    forward = numpy_forward(agent.noise.acting_actor(agent.actor) if add_noise else agent.actor)

    def act(state: Any) -> np.ndarray:
        action = forward(as_vector(state, agent.state_dim, "state"))
        if add_noise:
            action = agent.noise.add_to(action)
        return np.clip(action, agent.action_low, agent.action_high).astype(np.float32)

    return act
