"""Small builders the tests share."""

from __future__ import annotations

import numpy as np

from ddpg_tf import DDPGAgent


def agent_with_transitions(transitions: int = 64, hidden_units=(16, 8), data_seed: int = 0, terminal_every: int = 0,
                           **options) -> DDPGAgent:  # fmt: skip
    """A Pendulum-sized agent (3 state numbers, 1 action in [-2, 2], seed 0 unless given) with random transitions."""
    agent = DDPGAgent(3, 1, 2.0, hidden_units=hidden_units, **{"seed": 0, **options})
    rng = np.random.default_rng(data_seed)
    for i in range(transitions):
        done = bool(terminal_every) and i % terminal_every == 0
        agent.buffer.add(rng.normal(size=3), rng.uniform(-2, 2, 1), rng.normal(), rng.normal(size=3), done)
    return agent
