"""Small builders the tests share."""

from __future__ import annotations

import numpy as np

from ddpg_tf import DDPGAgent
from ddpg_tf.algorithms.factory import make_agent_for


def agent_with_transitions(transitions: int = 64, hidden_units=(16, 8), data_seed: int = 0, terminal_every: int = 0,
                           fast: bool = False, **options) -> DDPGAgent:  # fmt: skip
    """A Pendulum-sized agent (3 state numbers, 1 action in [-2, 2], seed 0 unless given) with random transitions.

    Its class follows the options (``make_agent``): TD3's options give a ``TD3Agent``, ``fast`` its fast twin.
    """
    agent = make_agent_for(3, 1, 2.0, fast=fast, hidden_units=hidden_units, **{"seed": 0, **options})
    fill(agent, transitions, data_seed, terminal_every)
    return agent


def fill(agent: DDPGAgent, transitions: int, data_seed: int = 0, terminal_every: int = 0) -> DDPGAgent:
    """Add ``transitions`` random Pendulum-sized transitions to ``agent``'s buffer."""
    rng = np.random.default_rng(data_seed)
    for i in range(transitions):
        done = bool(terminal_every) and i % terminal_every == 0
        agent.buffer.add(rng.normal(size=3), rng.uniform(-2, 2, 1), rng.normal(), rng.normal(size=3), done)
    return agent


def weights_of(agent: DDPGAgent) -> list[np.ndarray]:
    """Every network's weights, in a fixed order."""
    return [w for _, model in sorted(agent.networks().items()) for w in model.get_weights()]


def with_flipped_actor_loss(base: type) -> type:
    """``base`` with a broken update: its actor descends the critic's estimate instead of ascending it.

    The learning tests' own mutation test: a run with this update must fail their criteria.
    """

    class FlippedActorLoss(base):
        def actor_loss(self, states):
            return -super().actor_loss(states)

    return FlippedActorLoss
