"""What the learner itself reports during training: its losses and the value its critic believes in.

The returns say whether the policy got better; these say why or why not. Two signs of
a run in trouble: a critic loss that stays orders of magnitude above a healthy run's
(the critic chasing a target that moves with it), and a mean Q outside the range the
rewards allow (a critic that diverges). Notebook 05 shows a healthy run beside one
without target networks.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ddpg_tf.agent import DDPGAgent
from ddpg_tf.callbacks import Callback, mean_replayed_q


class LearningDiagnostics(Callback):
    """After every episode: the last update's critic and actor losses, and the mean Q on replayed states.

    ``records`` holds one dict per episode (``episode``, ``steps``, ``critic_loss``,
    ``actor_loss``, ``mean_q``; the losses and Q are ``None`` before the first update).
    The actor's loss is ``-mean Q(s, actor(s))`` on its batch, so it mirrors ``mean_q``.
    """

    def __init__(self, agent: DDPGAgent, batch_size: int = 256, seed: int = 0) -> None:
        self.agent, self.batch_size = agent, batch_size
        self.rng = np.random.default_rng(seed)
        self.records: list[dict[str, Any]] = []

    def on_episode_end(self, episode: int, reward: float, info: dict[str, Any]) -> None:
        self.records.append({"episode": episode, "steps": info["steps"], "critic_loss": info["critic_loss"],
                             "actor_loss": info["actor_loss"],
                             "mean_q": mean_replayed_q(self.agent, self.batch_size, self.rng)})  # fmt: skip
