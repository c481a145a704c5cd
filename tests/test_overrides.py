"""The tutorial's methods are hooks: a subclass that overrides one changes what ``train`` does.

Each override counts its own executions: in a ``tf.Variable`` for the hooks that run
inside the compiled step (a Python counter would only count tracings), in Python for the
rest. Both rhythms are checked: one update per environment step, and ten per call.
"""

import gymnasium as gym
import numpy as np
import pytest
import tensorflow as tf

from ddpg_tf import DDPGAgent, PrioritizedDDPGAgent, TD3Agent, train
from ddpg_tf.agent import Losses
from ddpg_tf.algorithms.prioritized_replay import PrioritizedReplay
from ddpg_tf.fast import FastDDPGAgent, FastPrioritizedDDPGAgent, FastTD3Agent
from ddpg_tf.training import compiled_sizes

EPISODES, STEPS, BATCH = 2, 60, 16
# Which hooks run is fixed when the step is traced, with or without XLA: without it an agent's
# first update compiles in a fraction of the time, and these tests build two dozen agents.
SMALL = {"hidden_units": (8,), "seed": 0, "jit_compile": False}
COMPILED_HOOKS = ("train_step", "critic_step", "actor_step", "bellman_targets", "target_actions", "target_q",
                  "critic_loss", "actor_loss", "update_target_networks")  # fmt: skip
ACTOR_HOOKS = ("actor_step", "actor_loss", "update_target_networks")  # TD3 runs them every policy_delay steps


def counting(base: type) -> type:
    """``base`` with every hook overridden to count its runs and then do what ``base`` does."""

    class Counting(base):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            self.runs = {name: tf.Variable(0, dtype=tf.int64) for name in (*COMPILED_HOOKS, "train_steps")}
            self.python_calls = {"get_action": 0, "update": 0}

        def get_action(self, state, add_noise=True):
            self.python_calls["get_action"] += 1
            return super().get_action(state, add_noise)

        def update(self, batch_size=64, steps=1):
            self.python_calls["update"] += 1
            return super().update(batch_size, steps)

        def train_step(self, batch):
            self.runs["train_step"].assign_add(1)
            return super().train_step(batch)

        def train_steps(self, batches):
            self.runs["train_steps"].assign_add(1)
            return super().train_steps(batches)

        def weighted_train_steps(self, batches):  # prioritized replay's loop: it gathers TD errors too
            self.runs["train_steps"].assign_add(1)
            return super().weighted_train_steps(batches)

        def critic_step(self, batch):
            self.runs["critic_step"].assign_add(1)
            return super().critic_step(batch)

        def actor_step(self, states):
            self.runs["actor_step"].assign_add(1)
            return super().actor_step(states)

        def bellman_targets(self, rewards, next_states, dones):
            self.runs["bellman_targets"].assign_add(1)
            return super().bellman_targets(rewards, next_states, dones)

        def target_actions(self, next_states):
            self.runs["target_actions"].assign_add(1)
            return super().target_actions(next_states)

        def target_q(self, next_states, actions):
            self.runs["target_q"].assign_add(1)
            return super().target_q(next_states, actions)

        def critic_loss(self, batch, targets):
            self.runs["critic_loss"].assign_add(1)
            return super().critic_loss(batch, targets)

        def actor_loss(self, states):
            self.runs["actor_loss"].assign_add(1)
            return super().actor_loss(states)

        def update_target_networks(self):
            self.runs["update_target_networks"].assign_add(1)
            super().update_target_networks()

    if issubclass(base, PrioritizedReplay):
        del Counting.train_steps  # refused there (the test below): its loop is weighted_train_steps
    else:
        del Counting.weighted_train_steps
    return Counting


def expected_counts(update_every):
    """(update calls, calls that learned, gradient steps) in EPISODES episodes of STEPS steps."""
    total = EPISODES * STEPS
    if update_every == "episode":  # the first episode already fills a batch: every call learns
        calls = EPISODES * len(compiled_sizes(STEPS))
        return calls, calls, total
    if update_every == 1:
        return total, total - BATCH + 1, total - BATCH + 1
    return total // update_every, total // update_every - 1, (total // update_every - 1) * update_every


@pytest.mark.parametrize("base", [DDPGAgent, FastDDPGAgent, PrioritizedDDPGAgent, FastPrioritizedDDPGAgent])
@pytest.mark.parametrize("update_every", [1, 10, "episode"])
def test_every_hook_runs_in_train(base, update_every):
    env = gym.make("Pendulum-v1")
    agent = counting(base).from_env(env, **SMALL)
    train(agent, env, EPISODES, max_steps=STEPS, batch_size=BATCH, update_every=update_every, verbose=False)
    calls, learned, gradient_steps = expected_counts(update_every)
    assert agent.python_calls == {"get_action": EPISODES * STEPS, "update": calls}
    runs = {name: int(count.numpy()) for name, count in agent.runs.items()}
    assert runs.pop("train_steps") == learned
    assert runs == dict.fromkeys(COMPILED_HOOKS, gradient_steps)


@pytest.mark.parametrize("base", [TD3Agent, FastTD3Agent])
@pytest.mark.parametrize("update_every", [1, 10])
def test_td3_runs_the_actor_hooks_every_policy_delay_steps(base, update_every):
    env = gym.make("Pendulum-v1")
    agent = counting(base).from_env(env, **SMALL)  # the paper's delay of 2
    train(agent, env, EPISODES, max_steps=STEPS, batch_size=BATCH, update_every=update_every, verbose=False)
    runs = {name: int(count.numpy()) for name, count in agent.runs.items()}
    steps = expected_counts(update_every)[2]
    assert runs.pop("train_steps") == expected_counts(update_every)[1]
    assert runs == {name: steps // 2 if name in ACTOR_HOOKS else steps for name in COMPILED_HOOKS}


@pytest.mark.parametrize("base", [DDPGAgent, FastDDPGAgent])
@pytest.mark.parametrize("update_every", [1, 10])
def test_an_overridden_train_step_is_what_trains(base, update_every):
    class CriticOnly(base):
        def train_step(self, batch):  # the critic learns; the actor and the targets stay as built
            return Losses(self.critic_step(batch), 0.0)

    env = gym.make("Pendulum-v1")
    agent = CriticOnly.from_env(env, **SMALL)
    actor, critic = [w.copy() for w in agent.actor.get_weights()], [w.copy() for w in agent.critic.get_weights()]
    train(agent, env, EPISODES, max_steps=STEPS, batch_size=BATCH, seed=0, update_every=update_every, verbose=False)
    assert all(np.array_equal(a, b) for a, b in zip(actor, agent.actor.get_weights(), strict=True))
    assert not all(np.array_equal(a, b) for a, b in zip(critic, agent.critic.get_weights(), strict=True))


@pytest.mark.parametrize("update_every", [1, 10])
def test_an_override_changes_the_result(update_every):
    """Overrides are not only called: what they return is what trains the networks."""

    class FrozenTargets(DDPGAgent):
        def update_target_networks(self):  # never move the targets
            pass

    class DoubledRewards(DDPGAgent):
        def bellman_targets(self, rewards, next_states, dones):
            return super().bellman_targets(2.0 * rewards, next_states, dones)

    env = gym.make("Pendulum-v1")
    plain, frozen, doubled = (cls.from_env(env, **SMALL) for cls in (DDPGAgent, FrozenTargets,
                                                                                        DoubledRewards))  # fmt: skip
    start = [w.copy() for w in frozen.target_critic.get_weights()]
    runs = [train(agent, env, EPISODES, max_steps=STEPS, batch_size=BATCH, seed=0, update_every=update_every,
                  verbose=False) for agent in (plain, frozen, doubled)]  # fmt: skip
    for before, after in zip(start, frozen.target_critic.get_weights(), strict=True):
        np.testing.assert_array_equal(before, after)
    assert not all(np.array_equal(a, b) for a, b in zip(start, plain.target_critic.get_weights()))
    assert runs[2] != runs[0] and runs[1] != runs[0]


@pytest.mark.parametrize("base", [PrioritizedDDPGAgent, FastPrioritizedDDPGAgent])
def test_prioritized_replay_refuses_an_override_of_the_loop_it_does_not_call(base):
    class OwnLoop(base):
        def train_steps(self, batches):
            return super().train_steps(batches)

    agent = OwnLoop(3, 1, 2.0, hidden_units=(8,), seed=0)
    with pytest.raises(TypeError, match="Override weighted_train_steps instead"):
        agent.update(16)
