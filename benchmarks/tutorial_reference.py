"""The tutorial's DDPG as it was written: eager TensorFlow, a deque of tuples, its bugs kept.

This is the yardstick for ``speed.py`` and the "before" side of the tests that
show each fix. It is deliberately *not* fixed:

* ``ReplayBuffer.sample`` returns rewards and dones shaped ``(batch,)``, so the
  Bellman target broadcasts against the critic's ``(batch, 1)`` to ``(batch, batch)``;
* the training loop stores ``terminated or truncated`` as ``done``;
* the target networks are "copied" before they have weights, which copies nothing;
* every step runs eagerly, op by op, and the target is computed inside the tape.

The only change: the tutorial clips actions with a module-level ``action_high``;
here the agent keeps its own, which costs the same and keeps this module free of globals.
"""

from __future__ import annotations

import random
from collections import deque
from typing import Any

import keras
import numpy as np
import tensorflow as tf


class ReferenceActor(keras.Model):
    def __init__(self, action_dim: int, action_high: float) -> None:
        super().__init__()
        self.hidden_1 = keras.layers.Dense(400, activation="relu")
        self.hidden_2 = keras.layers.Dense(300, activation="relu")
        self.out = keras.layers.Dense(action_dim, activation="tanh")
        self.action_high = action_high

    def call(self, states: Any) -> Any:
        return self.out(self.hidden_2(self.hidden_1(states))) * self.action_high


class ReferenceCritic(keras.Model):
    def __init__(self) -> None:
        super().__init__()
        self.state_layer = keras.layers.Dense(400, activation="relu")
        self.joint_layer = keras.layers.Dense(300, activation="relu")
        self.out = keras.layers.Dense(1)

    def call(self, states: Any, actions: Any) -> Any:
        x = tf.concat([self.state_layer(states), actions], axis=-1)
        return self.out(self.joint_layer(x))


class ReferenceReplayBuffer:
    def __init__(self, capacity: int = 100000) -> None:
        self.buffer: deque = deque(maxlen=capacity)

    def add(self, state: Any, action: Any, reward: float, next_state: Any, done: bool) -> None:
        self.buffer.append((state, action, reward, next_state, done))

    def sample(self, batch_size: int) -> tuple[np.ndarray, ...]:
        batch = random.sample(self.buffer, batch_size)
        states, actions, rewards, next_states, dones = map(np.array, zip(*batch))
        return states, actions, rewards, next_states, dones  # rewards, dones: shape (batch,)

    def size(self) -> int:
        return len(self.buffer)


class ReferenceAgent:
    def __init__(self, state_dim: int, action_dim: int, action_high: float) -> None:
        self.actor = ReferenceActor(action_dim, action_high)
        self.critic = ReferenceCritic()
        self.target_actor = ReferenceActor(action_dim, action_high)
        self.target_critic = ReferenceCritic()
        # The tutorial's copy: none of these models has been called, so this moves [] into [].
        self.target_actor.set_weights(self.actor.get_weights())
        self.target_critic.set_weights(self.critic.get_weights())
        self.actor_optimizer = keras.optimizers.Adam(learning_rate=0.001)
        self.critic_optimizer = keras.optimizers.Adam(learning_rate=0.002)
        self.gamma = 0.99
        self.tau = 0.005
        self.buffer = ReferenceReplayBuffer(100000)
        self.noise_stddev = 0.2
        self.action_high = action_high

    def get_action(self, state: Any, add_noise: bool = True) -> np.ndarray:
        action = self.actor(tf.convert_to_tensor([state], dtype=tf.float32))[0].numpy()
        if add_noise:
            action = action + np.random.normal(0, self.noise_stddev, size=action.shape)
        return np.clip(action, -self.action_high, self.action_high)

    def update(self, batch_size: int = 64) -> None:
        if self.buffer.size() < batch_size:
            return
        states, actions, rewards, next_states, dones = self.buffer.sample(batch_size)
        states = tf.convert_to_tensor(states, dtype=tf.float32)
        actions = tf.convert_to_tensor(actions, dtype=tf.float32)
        rewards = tf.convert_to_tensor(rewards, dtype=tf.float32)
        next_states = tf.convert_to_tensor(next_states, dtype=tf.float32)
        dones = tf.convert_to_tensor(dones, dtype=tf.float32)
        with tf.GradientTape() as tape:
            target_q = self.target_critic(next_states, self.target_actor(next_states))
            targets = rewards + (1 - dones) * self.gamma * target_q  # (batch,) + (batch, 1) -> (batch, batch)
            critic_loss = tf.reduce_mean(tf.square(targets - self.critic(states, actions)))
        grads = tape.gradient(critic_loss, self.critic.trainable_variables)
        self.critic_optimizer.apply_gradients(zip(grads, self.critic.trainable_variables))
        with tf.GradientTape() as tape:
            actor_loss = -tf.reduce_mean(self.critic(states, self.actor(states)))
        grads = tape.gradient(actor_loss, self.actor.trainable_variables)
        self.actor_optimizer.apply_gradients(zip(grads, self.actor.trainable_variables))
        self.update_target_networks()

    def update_target_networks(self) -> None:
        for target, online in ((self.target_actor, self.actor), (self.target_critic, self.critic)):
            for target_var, online_var in zip(target.weights, online.weights):
                target_var.assign(self.tau * online_var + (1 - self.tau) * target_var)


def reference_train(agent: ReferenceAgent, env: Any, num_episodes: int, max_steps: int = 200,
                    batch_size: int = 64) -> list[float]:  # fmt: skip
    """The tutorial's loop, storing ``terminated or truncated`` as done."""
    history = []
    for _ in range(num_episodes):
        state, _ = env.reset()
        total = 0.0
        for _ in range(max_steps):
            action = agent.get_action(state)
            next_state, reward, terminated, truncated, _ = env.step(action)
            done = terminated or truncated
            agent.buffer.add(state, action, reward, next_state, done)
            agent.update(batch_size)
            state = next_state
            total += reward
            if done:
                break
        history.append(total)
    return history
