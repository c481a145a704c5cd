"""The agents the exercise checks test answers on: small, seeded, and different where a mistake would matter.

A check on a freshly built agent cannot tell the actor from its target copy (they
start equal), nor the critic from its target, so an answer that uses the wrong network
passes. The agents here have their target networks moved away from the online ones
(``perturb_targets``), some stored transitions (``fill``), and asymmetric bounds where
the check asks for them.

Every check builds its agents through ``check_agent``: the one place that knows the
agent's constructor (DDPG's, or TD3's with ``twin_critics=True``).

The checks also need an environment whose action bounds are neither symmetric nor the
same in every dimension, which no classic task has (Pendulum's are [-2, 2], LunarLander's
[-1, 1] twice): an answer that writes ``-high`` for ``low``, or uses dimension 0's bound for
all, is right on those. ``UnevenBoundsEnv`` (``gymnasium.make(UNEVEN_BOUNDS_ID)``, registered
on import) is that environment.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import gymnasium
import numpy as np
from gymnasium import spaces

if TYPE_CHECKING:
    import keras

    from ddpg_tf.agent import DDPGAgent


def check_agent(*sizes: Any, env: Any = None, twin_critics: bool = False, **hyperparameters: Any) -> DDPGAgent:
    """``DDPGAgent(state_dim, action_dim, action_high[, action_low], ...)``, or ``from_env(env, ...)`` with ``env``.

    ``twin_critics=True`` (or another TD3 option) makes a ``TD3Agent`` (two critics and their targets):
    ``ddpg_tf.algorithms.factory.make_agent`` picks the class from the options.
    """
    from ddpg_tf.algorithms.factory import make_agent, make_agent_for

    if twin_critics:
        hyperparameters["twin_critics"] = True
    if env is not None:
        return make_agent(env, **hyperparameters)
    return make_agent_for(*sizes, **hyperparameters)


def perturb(model: keras.Model, scale: float, seed: int) -> None:
    """Add ``N(0, scale * std of the weight)`` noise (at least ``scale * 0.1``) to every weight of ``model``."""
    rng = np.random.default_rng(seed)
    model.set_weights([w + rng.normal(0.0, scale * max(float(np.std(w)), 0.1), w.shape).astype(w.dtype)
                       for w in model.get_weights()])  # fmt: skip


def perturb_targets(agent: DDPGAgent, scale: float = 0.5, seed: int = 0) -> DDPGAgent:
    """Move every target network away from its online network, as training does, so that the two differ."""
    targets = [agent.target_actor, agent.target_critic]
    if getattr(agent, "target_critic_2", None) is not None:  # TD3's second target critic
        targets.append(agent.target_critic_2)
    for i, model in enumerate(targets):
        perturb(model, scale, seed + i)
    return agent


def fill(agent: DDPGAgent, transitions: int = 64, terminal_every: int = 8, seed: int = 0) -> DDPGAgent:
    """Store random transitions inside the agent's bounds, every ``terminal_every``-th one terminal."""
    rng = np.random.default_rng(seed)
    for i in range(transitions):
        agent.buffer.add(rng.normal(size=agent.state_dim), rng.uniform(agent.action_low, agent.action_high),
                         rng.normal(), rng.normal(size=agent.state_dim), i % terminal_every == 0)  # fmt: skip
    return agent


def stored(agent: DDPGAgent) -> tuple[np.ndarray, ...]:
    """Every stored transition as ``(states, actions, rewards, next_states, dones)``, rewards and dones ``(n, 1)``."""
    return tuple(agent.buffer.stored())


UNEVEN_BOUNDS_ID = "ddpg_tf/UnevenBounds-v0"
UNEVEN_BOUNDS_STEPS = 30


class UnevenBoundsEnv(gymnasium.Env):
    """Three state numbers, two actions with bounds [-0.5, 1.5] and [0, 1]; episodes of 30 steps.

    Each step the state moves a fifth of the way toward ``(a0, a1, a0 - a1)``, and the
    reward is minus the squared distance of the new state from ``(1, 0.5, 0.5)``, so that a
    critic has something to learn and the best actions lie inside the bounds. It never
    terminates; ``gymnasium.make`` truncates it after 30 steps.
    """

    metadata: dict[str, Any] = {"render_modes": []}
    GOAL = np.array([1.0, 0.5, 0.5])

    def __init__(self) -> None:
        self.action_space = spaces.Box(np.array([-0.5, 0.0], np.float32), np.array([1.5, 1.0], np.float32),
                                       dtype=np.float32)  # fmt: skip
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(3,), dtype=np.float32)
        self.state = np.zeros(3)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        self.state = self.np_random.uniform(-1.0, 1.0, 3)
        return self.state.astype(np.float32), {}

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict]:
        a = np.clip(np.asarray(action, np.float64), self.action_space.low, self.action_space.high)
        self.state = 0.8 * self.state + 0.2 * np.array([a[0], a[1], a[0] - a[1]])
        reward = -float(np.sum(np.square(self.state - self.GOAL)))
        return self.state.astype(np.float32), reward, False, False, {}


if UNEVEN_BOUNDS_ID not in gymnasium.envs.registration.registry:
    gymnasium.register(id=UNEVEN_BOUNDS_ID, entry_point="ddpg_tf.course.exercise_agents:UnevenBoundsEnv",
                       max_episode_steps=UNEVEN_BOUNDS_STEPS)  # fmt: skip
