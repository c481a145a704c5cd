"""The tutorial's training figure, with a moving average to read the trend."""

from __future__ import annotations

import os
from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure


def moving_average(values: Sequence[float], window: int = 10) -> np.ndarray:
    """Mean of the last ``window`` values at each point (fewer at the start), like the progress line.

    :param values: one number per episode.
    :param window: how many of the latest values each point averages.
    """
    values = np.asarray(values, dtype=np.float64)
    cumulative = np.concatenate([[0.0], np.cumsum(values)])
    ends = np.arange(1, len(values) + 1)
    starts = np.maximum(0, ends - window)
    return (cumulative[ends] - cumulative[starts]) / (ends - starts)


def plot_rewards(
    history: Sequence[float],
    path: str | os.PathLike | None = "ddpg_training.png",
    title: str = "DDPG Training on Pendulum-v1",
    window: int = 10,
    evaluations: Sequence[dict] | None = None,
) -> Figure:
    """Reward per episode (x: Episode, y: Total Reward), saved to ``path`` unless it is None.

    Uses a bare ``Figure`` (not pyplot), so it works without a display and leaves no
    figure open in scripts and loops. Jupyter shows the returned figure inline once
    ``matplotlib.pyplot`` has been imported (that registers the inline formatter).

    :param history: total reward of each episode, as ``train`` returns it.
    :param path: PNG file to write (the tutorial's ``ddpg_training.png``); ``None``: don't save.
    :param title: the figure's title (the tutorial's ``DDPG Training on Pendulum-v1``).
    :param window: episodes in the moving average drawn over the raw curve.
    :param evaluations: noise-free evaluation records to draw beside the training
        returns (mean and the range over their episodes); by default those that
        ``train(..., eval_every=N)`` attached to ``history``, if any.
    """
    figure = Figure(figsize=(8, 4.5))
    axes = figure.subplots()
    episodes = np.arange(len(history))
    axes.plot(episodes, history, alpha=0.5, label="episode reward")
    if len(history):
        axes.plot(episodes, moving_average(history, window), linewidth=2, label=f"average of last {window}")
    evaluations = getattr(history, "evaluations", None) if evaluations is None else evaluations
    if evaluations:
        at = [record["episode"] for record in evaluations]
        axes.fill_between(at, [min(r["returns"]) for r in evaluations], [max(r["returns"]) for r in evaluations],
                          color="tab:green", alpha=0.15, label="noise-free evaluation: range")  # fmt: skip
        axes.plot(at, [r["mean"] for r in evaluations], "o-", color="tab:green", markersize=3,
                  label=f"noise-free evaluation: mean of {len(evaluations[0]['returns'])}")  # fmt: skip
    axes.set_title(title)
    axes.set_xlabel("Episode")
    axes.set_ylabel("Total Reward")
    axes.grid(alpha=0.3)
    axes.legend()
    figure.tight_layout()
    if path is not None:
        figure.savefig(path, dpi=100)
    return figure
