"""The DDPG paper's details as options: final-layer initialisation and critic weight decay."""

import keras
import numpy as np
import tensorflow as tf
from helpers import agent_with_transitions

from ddpg_tf import DDPGAgent


def filled(**options):
    return agent_with_transitions(64, **options)


def test_the_papers_final_layer_initialisation_keeps_first_outputs_near_zero():
    paper = DDPGAgent(3, 1, 2.0, final_layer_init=3e-3, seed=0)
    default = DDPGAgent(3, 1, 2.0, seed=0)
    for agent, inside in ((paper, True), (default, False)):
        for network in (agent.actor, agent.critic, agent.target_actor, agent.target_critic):
            kernel, bias = network.output_layer.get_weights()
            assert bool(np.abs(kernel).max() <= 3e-3) is inside
            assert np.abs(bias).max() <= 3e-3
    assert np.all(default.actor.output_layer.get_weights()[1] == 0)  # Keras' default: zero bias
    assert np.abs(paper.actor.output_layer.get_weights()[1]).max() > 0  # the paper's: uniform bias too
    states = tf.random.stateless_normal((256, 3), seed=[1, 2])
    assert float(tf.reduce_max(tf.abs(paper.actor(states)))) < 0.2  # tanh barely leaves 0
    # the hidden layers stay as they were: same seed, same hidden weights
    np.testing.assert_array_equal(paper.actor.hidden[0].get_weights()[0], default.actor.hidden[0].get_weights()[0])


def test_critic_weight_decay_adds_the_l2_penalty_of_the_kernels_to_the_critic_loss():
    plain, decayed = filled(), filled(critic_weight_decay=0.01)
    plain_loss = plain.update(32)[0]
    penalty = sum(float(np.sum(np.square(v.numpy()))) for v in decayed.critic.trainable_variables
                  if v.path.endswith("kernel"))  # fmt: skip
    decayed_loss = decayed.update(32)[0]  # same batch: both buffers were filled and seeded alike
    np.testing.assert_allclose(decayed_loss, plain_loss + 0.01 * penalty, rtol=1e-4)
    shrink = filled(critic_weight_decay=10.0, critic_lr=0.01)
    before = np.abs(shrink.critic.state_layers[0].kernel.numpy()).sum()
    for _ in range(20):
        shrink.update(32)
    assert np.abs(shrink.critic.state_layers[0].kernel.numpy()).sum() < 0.5 * before


def test_the_options_survive_save_and_load(tmp_path):
    agent = filled(final_layer_init=3e-3, critic_weight_decay=0.01)
    agent.save(tmp_path / "paper")
    loaded = DDPGAgent.load(tmp_path / "paper")
    assert loaded.config.final_layer_init == 3e-3 and loaded.config.critic_weight_decay == 0.01
    actor = keras.models.load_model(tmp_path / "paper" / "actor.keras")
    np.testing.assert_allclose(actor(np.ones((2, 3), np.float32)), agent.actor(np.ones((2, 3), np.float32)))
