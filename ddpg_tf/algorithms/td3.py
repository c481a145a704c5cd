"""TD3 (Fujimoto et al. 2018): DDPG with three changes against the critic's overestimation.

* clipped double-Q (``twin_critics``): two critics; the Bellman target takes the smaller
  of their target estimates;
* target policy smoothing (``target_policy_noise``, ``target_noise_clip``): clipped noise
  on the target action, so the target averages Q over nearby actions;
* delayed policy updates (``policy_delay``): the actor and the target networks move once
  every ``policy_delay`` critic steps.

``TD3Agent(...)`` starts from the paper's settings (all three on); each can be switched
off alone, as notebook 10 does. The rest is ``DDPGAgent``'s.
"""

from __future__ import annotations

from typing import Any

import tensorflow as tf

from ddpg_tf.agent import DDPGAgent, Losses, soft_update
from ddpg_tf.hyperparameters import TD3_PAPER_SETTINGS
from ddpg_tf.networks import Critic
from ddpg_tf.replay_buffer import Batch

PAPER_SETTINGS = TD3_PAPER_SETTINGS  # defined once, beside the other hyperparameters


class TD3Agent(DDPGAgent):
    """DDPG with TD3's changes; keyword arguments as ``DDPGAgent``'s, TD3's default to ``PAPER_SETTINGS``."""

    handles = DDPGAgent.handles | frozenset(PAPER_SETTINGS)

    def __init__(self, state_dim: int, action_dim: int, action_high: Any, action_low: Any = None,
                 **hyperparameters: Any) -> None:  # fmt: skip
        super().__init__(state_dim, action_dim, action_high, action_low, **{**PAPER_SETTINGS, **hyperparameters})
        self.critic_steps = tf.Variable(0, dtype=tf.int64, trainable=False, name="critic_steps")
        first_seed = int(self.extra_seed.generate_state(1)[0])  # the smoothing noise's stateless seed
        self.smoothing_seed = tf.Variable([first_seed, 0], dtype=tf.int64, trainable=False, name="smoothing_seed")

    def _build_extra_networks(self) -> None:
        # Built after the four DDPG networks, so that theirs start with the same weights as DDPG's.
        self.critic_2: Critic | None = None
        self.target_critic_2: Critic | None = None
        if self.config.twin_critics:
            self.critic_2, self.target_critic_2 = self._new_critic(), self._new_critic()
            self.target_critic_2.set_weights(self.critic_2.get_weights())

    def train_step(self, batch: Batch) -> Losses:
        """The critics' step every time; the actor's and the targets' every ``policy_delay`` steps."""
        critic_loss = self.critic_step(batch)
        if self.config.policy_delay == 1:
            return Losses(critic_loss, self._actor_and_target_step(batch.states))
        actor_due = self.critic_steps.assign_add(1) % self.config.policy_delay == 0
        actor_loss = tf.cond(actor_due, lambda: self._actor_and_target_step(batch.states), lambda: 0.0)
        return Losses(critic_loss, actor_loss, actor_steps=tf.cast(actor_due, tf.float32))

    def _actor_and_target_step(self, states: tf.Tensor) -> tf.Tensor:
        actor_loss = self.actor_step(states)  # through critic 1, as in the paper
        self.update_target_networks()
        return actor_loss

    def target_actions(self, next_states: Any) -> tf.Tensor:
        """``mu'(s')``, plus smoothing noise ``N(0, target_policy_noise)`` clipped to ``+-target_noise_clip``.

        Both are fractions of the action half-range; the result is clipped into the bounds.
        """
        actions = self.target_actor(next_states)
        if self.config.target_policy_noise == 0:
            return actions
        half_range = tf.constant((self.action_high - self.action_low) / 2.0)
        seed = self.smoothing_seed.assign_add(tf.constant([0, 1], tf.int64))
        noise = tf.random.stateless_normal(tf.shape(actions), seed=seed) * self.config.target_policy_noise
        clip = self.config.target_noise_clip
        return tf.clip_by_value(actions + tf.clip_by_value(noise, -clip, clip) * half_range,
                                self.action_low, self.action_high)  # fmt: skip

    def target_q(self, next_states: Any, actions: tf.Tensor) -> tf.Tensor:
        """Clipped double-Q: the smaller of the two target critics' values (one critic: its value)."""
        next_q = self.target_critic(next_states, actions)
        if self.target_critic_2 is not None:
            next_q = tf.minimum(next_q, self.target_critic_2(next_states, actions))
        return next_q

    def critic_loss(self, batch: Batch, targets: tf.Tensor) -> tf.Tensor:
        """Both critics regress on the same (clipped double-Q) target."""
        squared_errors = tf.square(targets - self.critic(batch.states, batch.actions))
        if self.critic_2 is not None:
            squared_errors += tf.square(targets - self.critic_2(batch.states, batch.actions))
        return self._with_weight_decay(tf.reduce_mean(squared_errors))

    def update_target_networks(self) -> None:
        super().update_target_networks()
        if self.critic_2 is not None:
            soft_update(self.target_critic_2, self.critic_2, self._tau)

    def critic_variables(self) -> list[tf.Variable]:
        critics = [self.critic] if self.critic_2 is None else [self.critic, self.critic_2]
        return [variable for critic in critics for variable in critic.trainable_variables]

    def networks(self) -> dict[str, Any]:
        models = super().networks()
        if self.critic_2 is not None:
            models["critic_2"], models["target_critic_2"] = self.critic_2, self.target_critic_2
        return models
