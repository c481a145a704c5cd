import keras
import numpy as np
import pytest
import tensorflow as tf

from ddpg_tf import Actor, Critic
from ddpg_tf.networks import build_actor, build_critic


def saturate(actor: Actor, sign: float) -> None:
    """Force tanh to +-1 by zeroing the output kernel and setting a huge bias."""
    kernel, bias = actor.output_layer.kernel, actor.output_layer.bias
    kernel.assign(np.zeros(kernel.shape, np.float32))
    bias.assign(np.full(bias.shape, 50.0 * sign, np.float32))


def test_tutorial_layer_sizes_and_parameter_counts():
    actor = build_actor(Actor(1, 2.0), 3)
    critic = build_critic(Critic(), 3, 1)
    # 3*400+400 + 400*300+300 + 300*1+1 ; the critic's second layer sees 400 + 1 action inputs
    assert actor.count_params() == 1600 + 120300 + 301 == 122201
    assert critic.count_params() == 1600 + 401 * 300 + 300 + 301 == 122501
    assert [w.shape for w in actor.get_weights()] == [(3, 400), (400,), (400, 300), (300,), (300, 1), (1,)]


def test_symmetric_actor_is_tanh_times_high():
    actor = build_actor(Actor(2, 2.0), 3)
    states = np.random.default_rng(0).normal(size=(5, 3)).astype(np.float32)
    x = states
    for layer in actor.hidden:
        x = layer(x)
    expected = np.tanh(x @ actor.output_layer.kernel + actor.output_layer.bias) * 2.0
    np.testing.assert_allclose(actor(states).numpy(), expected, rtol=1e-5, atol=1e-6)


@pytest.mark.parametrize(
    "low, high",
    [((0.0, -1.0), (1.0, 3.0)), ((-1.0, 0.0, 0.0), (1.0, 1.0, 1.0)), (-0.5, 2.0)],
)
def test_actor_maps_onto_asymmetric_and_per_dimension_bounds(low, high):
    dim = len(np.atleast_1d(low)) if np.ndim(low) else 2
    actor = build_actor(Actor(dim, high, low), 4)
    states = np.zeros((3, 4), np.float32)
    saturate(actor, +1)
    np.testing.assert_allclose(actor(states).numpy(), np.broadcast_to(high, (3, dim)), rtol=1e-6)
    saturate(actor, -1)
    np.testing.assert_allclose(actor(states).numpy(), np.broadcast_to(low, (3, dim)), rtol=1e-6)


def test_car_example_per_dimension_high():
    actor = build_actor(Actor(3, np.array([1.0, 1.0, 1.0])), 5)
    out = actor(np.random.default_rng(1).normal(size=(64, 5)).astype(np.float32)).numpy()
    assert out.shape == (64, 3) and np.all(np.abs(out) <= 1.0)


def test_critic_takes_states_and_actions_separately():
    critic = Critic()
    q = critic(tf.zeros((7, 3)), tf.zeros((7, 1)))
    assert q.shape == (7, 1)


def test_layer_norm_option_adds_normalisation():
    actor = build_actor(Actor(1, 1.0, layer_norm=True), 3)
    critic = build_critic(Critic(layer_norm=True), 3, 1)
    assert sum(isinstance(layer, keras.layers.LayerNormalization) for layer in actor.hidden) == 2
    assert any(isinstance(layer, keras.layers.LayerNormalization) for layer in critic.state_layers)
    assert critic(tf.zeros((2, 3)), tf.zeros((2, 1))).shape == (2, 1)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"action_high": 1.0, "action_low": 1.0}, "below"),
        ({"action_high": float("inf")}, "finite"),
        ({"action_high": [1.0, 2.0, 3.0]}, "shape"),
    ],
)
def test_bad_bounds_raise(kwargs, message):
    with pytest.raises(ValueError, match=message):
        Actor(2, **kwargs)


def test_actor_saves_and_loads_as_keras_file(tmp_path):
    actor = build_actor(Actor(2, [1.0, 3.0], [0.0, -1.0], hidden_units=(16,)), 3)
    actor.save(tmp_path / "actor.keras")
    loaded = keras.models.load_model(tmp_path / "actor.keras")
    states = np.random.default_rng(0).normal(size=(4, 3)).astype(np.float32)
    np.testing.assert_allclose(loaded(states).numpy(), actor(states).numpy(), rtol=1e-6)
