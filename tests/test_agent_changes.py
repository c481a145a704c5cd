"""Every change a learner makes to a built agent takes effect, or is refused with what to do instead."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import tensorflow as tf

from ddpg_tf import Actor, DDPGAgent, TD3Agent, train
from ddpg_tf.algorithms.factory import load_any_agent, make_agent
from ddpg_tf.analysis.evaluation import train_and_test
from ddpg_tf.fast import FastDDPGAgent
from ddpg_tf.networks import build_actor
from tests.helpers import agent_with_transitions, weights_of

STATE = np.array([0.3, -0.2, 0.5], dtype=np.float32)


class HalfActor(Actor):
    """The package's actor with its action halved: an overridden ``call`` a learner might write."""

    def call(self, states):
        return 0.5 * super().call(states)


class HalfActorAgent(DDPGAgent):
    def _new_actor(self) -> Actor:
        actor = HalfActor(self.action_dim, self.action_high, self.action_low, self.config.hidden_units)
        return build_actor(actor, self.state_dim)


class FastHalfActorAgent(FastDDPGAgent):
    _new_actor = HalfActorAgent._new_actor


class MarkedAgent(DDPGAgent):
    """A learner's subclass: it marks every agent it builds."""

    built = 0

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        MarkedAgent.built += 1


def replacement(agent: DDPGAgent, seed: int) -> Actor:
    tf.keras.utils.set_random_seed(seed)
    return build_actor(Actor(agent.action_dim, agent.action_high, agent.action_low, agent.config.hidden_units),
                       agent.state_dim)  # fmt: skip


@pytest.mark.parametrize("cls", [DDPGAgent, FastDDPGAgent])
def test_a_replaced_actor_acts_trains_and_is_its_targets_copy(cls):
    agent = agent_with_transitions(fast=cls is FastDDPGAgent)
    agent.update(16)  # compiled once with the first actor
    new = replacement(agent, seed=7)
    agent.actor = new
    assert agent.get_action(STATE, add_noise=False) == pytest.approx(new(STATE[None]).numpy()[0], abs=1e-6)
    assert all(np.array_equal(a, b) for a, b in zip(agent.target_actor.get_weights(), new.get_weights()))
    before = [w.copy() for w in new.get_weights()]
    agent.update(16)
    assert any(not np.array_equal(a, b) for a, b in zip(before, new.get_weights()))  # the new one learned


def test_an_actor_of_another_shape_is_refused_with_what_to_do():
    agent = agent_with_transitions()
    other = build_actor(Actor(1, 2.0, -2.0, (5,)), 3)
    with pytest.raises(ValueError, match="override _new_actor"):
        agent.actor = other


@pytest.fixture(scope="module")
def trained_td3():
    """One TD3 agent after a compiled update, shared: a refused change leaves it as it was (checked)."""
    agent = agent_with_transitions(twin_critics=True, target_policy_noise=0.2, policy_delay=2, jit_compile=False)
    agent.update(16)
    return agent


@pytest.mark.parametrize("field, value", [("policy_delay", 3), ("target_policy_noise", 0.1),
                                          ("critic_weight_decay", 0.01), ("hidden_units", (4,))])  # fmt: skip
def test_a_field_the_built_agent_cannot_follow_is_refused(trained_td3, field, value):
    config = trained_td3.config
    with pytest.raises(ValueError, match=f"{field} cannot change in a built agent"):
        trained_td3.config = config.replace(**{field: value})
    assert trained_td3.config is config


def test_a_field_the_step_reads_afresh_takes_effect():
    agent = agent_with_transitions()
    agent.update(16)
    agent.config = agent.config.replace(gamma=0.5, tau=0.1, critic_lr=0.01)
    assert float(agent._gamma) == 0.5 and float(agent._tau) == pytest.approx(0.1)
    assert float(agent.critic_optimizer.learning_rate) == pytest.approx(0.01)
    agent.gamma = 0.9  # the tutorial's attribute, through the same path
    assert agent.config.gamma == 0.9 and float(agent._gamma) == pytest.approx(0.9)


def test_the_fast_agent_follows_an_overridden_actor_call_between_grouped_updates():
    env = gym.make("Pendulum-v1")
    agent = FastHalfActorAgent.from_env(env, hidden_units=(8,), seed=0)
    train(agent, env, 1, max_steps=40, batch_size=16, seed=0, update_every=20, verbose=False)
    assert not agent.numpy_acting  # the numpy copy would have skipped the halving
    assert agent.get_action(STATE, add_noise=False) == pytest.approx(agent.actor(STATE[None]).numpy()[0], abs=1e-6)


def test_the_fast_agent_and_the_readable_one_act_alike_with_an_overridden_call():
    env = gym.make("Pendulum-v1")
    runs = []
    for cls in (HalfActorAgent, FastHalfActorAgent):
        agent = cls.from_env(env, hidden_units=(8,), seed=0)
        runs.append(train(agent, env, 2, max_steps=30, batch_size=16, seed=0, update_every=10, verbose=False))
    assert runs[0] == pytest.approx(runs[1], rel=1e-4)


def test_a_learners_subclass_goes_through_make_agent_and_train_and_test():
    env = gym.make("Pendulum-v1")
    assert type(make_agent(env, agent_type=MarkedAgent, hidden_units=(8,))) is MarkedAgent
    before = MarkedAgent.built
    outcome = train_and_test("Pendulum-v1", 0, hyperparameters={"hidden_units": (8,)}, episodes=1, test_episodes=1,
                             agent_type=MarkedAgent)  # fmt: skip
    assert MarkedAgent.built == before + 1 and np.isfinite(outcome["final_return"])
    with pytest.raises(TypeError, match="subclass of DDPGAgent"):
        make_agent(env, agent_type=dict)
    with pytest.raises(ValueError, match="twin_critics=True is not an option of MarkedAgent"):
        make_agent(env, agent_type=MarkedAgent, twin_critics=True)


def test_a_saved_td3_agent_loads_where_td3_is_imported(tmp_path):
    # where only the core is imported, loading it names the import it needs: tests/test_package_layout.py's
    # fresh interpreter checks that
    agent = agent_with_transitions(twin_critics=True, target_policy_noise=0.2, policy_delay=2)
    agent.save(tmp_path / "td3")
    assert type(DDPGAgent.load(tmp_path / "td3")) is TD3Agent  # imported here: found
    assert type(load_any_agent(tmp_path / "td3")) is TD3Agent
    restored = load_any_agent(tmp_path / "td3")
    assert all(np.array_equal(a, b) for a, b in zip(weights_of(restored), weights_of(agent)))


def test_the_sweep_and_the_presets_hand_agent_type_on(monkeypatch):
    import ddpg_tf.analysis.evaluation as evaluation
    import ddpg_tf.experiments.sweep as sweep_module
    from ddpg_tf.experiments.presets import run_preset

    seen = []

    def fake_train_and_test(*args, agent_type=None, **kwargs):
        seen.append(agent_type)
        return {"final_return": 0.0, "train_rewards": [0.0], "train_seconds": 0.0, "test_rewards": [0.0]}

    monkeypatch.setattr(sweep_module, "train_and_test", fake_train_and_test)
    monkeypatch.setattr(evaluation, "train_and_test", fake_train_and_test)
    records = sweep_module.sweep({"tau": [0.01, 0.02]}, seeds=[0], verbose=False, agent_type=MarkedAgent)
    assert len(records) == 2 and seen == [MarkedAgent, MarkedAgent]  # each trial of the sweep
    run_preset("zoo-ddpg-Pendulum", 0, agent_type=MarkedAgent)
    assert seen[-1] is MarkedAgent and len(seen) == 3  # and the preset's run
