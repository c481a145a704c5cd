"""How far a handful of seeds can rank two algorithms: the interquartile mean, its bootstrap interval, and the
probability of improvement, as the field reports them (``rliable``; Agarwal et al. 2021, "Deep Reinforcement
Learning at the Edge of the Statistical Precipice").

A score is one run's result (here: one seed's mean test return); ``scores`` are arranged as rliable's
``(runs, tasks)`` matrix, or given as one list of runs for one task. The intervals are rliable's stratified
bootstrap over runs (percentile, 95 %): they say how much the estimate moves when the same runs are drawn again,
and so how much these seeds can tell. They cannot say what seeds outside the sample would do: with three seeds
that separate completely, every resample separates too, and the interval shrinks to a point.
"""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

REPS = 2_000  # bootstrap replications (rliable's examples use 2 000; its default 50 000 changes the first digit little)
MIN_RUNS = 5  # fewer runs a side and a percentile bootstrap interval is too narrow to rank on


@dataclasses.dataclass(frozen=True)
class Interval:
    """A point estimate and its 95 % bootstrap interval."""

    estimate: float
    low: float
    high: float

    def __str__(self) -> str:
        return f"{self.estimate:.1f} [{self.low:.1f}, {self.high:.1f}]"

    def above(self, value: float) -> bool:
        """The whole interval lies above ``value``."""
        return self.low > value

    def below(self, value: float) -> bool:
        """The whole interval lies below ``value``."""
        return self.high < value


def as_scores(scores: Sequence[float] | Sequence[Sequence[float]] | np.ndarray) -> np.ndarray:
    """``(runs, tasks)``: a flat list is one task's runs. NaNs and fewer than two runs are refused."""
    array = np.asarray(scores, dtype=np.float64)
    if array.ndim == 1:
        array = array[:, None]
    if array.ndim != 2 or array.shape[0] < 2 or array.shape[1] < 1:
        raise ValueError(f"scores must be (runs, tasks) with at least 2 runs, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"scores must be finite, got {array.ravel().tolist()}")
    return array


def _estimate(data: Any, function: Callable[..., Any], reps: int, seed: int) -> Interval:
    from rliable import library

    # rliable 1.2 draws its resamples with numpy's global generator (np.random.choice in its
    # bootstraps' update_indices) and never uses the random_state it passes to arch: seeded
    # alone, the interval moved from call to call. Seed the global generator for the call,
    # and give the caller's state back afterwards.
    outside = np.random.get_state()
    np.random.seed(seed)
    try:
        with warnings.catch_warnings():  # arch, under rliable, warns that a RandomState will one day be refused
            warnings.filterwarnings("ignore", category=FutureWarning, module="arch")
            points, intervals = library.get_interval_estimates({"x": data}, function, reps=reps,
                                                               random_state=np.random.RandomState(seed))  # fmt: skip
    finally:
        np.random.set_state(outside)
    point, bounds = points["x"], intervals["x"]
    return Interval(float(np.ravel(point)[0]), float(np.ravel(bounds[0])[0]), float(np.ravel(bounds[1])[0]))


def iqm(scores: Sequence[float] | np.ndarray, reps: int = REPS, seed: int = 0) -> Interval:
    """The interquartile mean (the mean of the middle half of the runs) with its 95 % interval."""
    return _estimate(as_scores(scores), lambda x: np.array([aggregate_iqm(x)]), reps, seed)


def probability_of_improvement(
    scores_x: Sequence[float] | np.ndarray, scores_y: Sequence[float] | np.ndarray, reps: int = REPS, seed: int = 0
) -> Interval:
    """P(a run of X scores above a run of Y), averaged over tasks, with its 95 % interval (0.5: no difference)."""
    x, y = as_scores(scores_x), as_scores(scores_y)
    if x.shape[1] != y.shape[1]:
        raise ValueError(f"X and Y need the same tasks, got {x.shape[1]} and {y.shape[1]}")
    return _estimate((x, y), improvement_probability, reps, seed)


# The two statistics the bootstrap recomputes on every resample (``REPS`` times per interval). rliable's own
# (``rliable.metrics``) call scipy, whose checks of their input cost more than the arithmetic: a Mann-Whitney U
# test per task for the probability of improvement, ``scipy.stats.trim_mean`` for the IQM. These compute the
# same numbers, bit for bit (tests/test_comparison.py compares them with rliable's), from numpy alone.
def improvement_probability(scores_x: np.ndarray, scores_y: np.ndarray) -> float:
    """rliable's ``probability_of_improvement``: per task, the share of (x, y) pairs with x > y, a tie counting
    a half (the Mann-Whitney U statistic over the number of pairs); 0.5 where both columns are equal; the mean
    over tasks."""
    per_task = []
    for task in range(scores_x.shape[1]):
        x, y = scores_x[:, task], scores_y[:, task]
        if np.array_equal(x, y):
            per_task.append(0.5)
        else:
            pairs_won = np.sum(x[:, None] > y[None, :]) + 0.5 * np.sum(x[:, None] == y[None, :])
            per_task.append(pairs_won / (len(x) * len(y)))
    return np.mean(per_task)


def aggregate_iqm(scores: np.ndarray) -> float:
    """rliable's ``aggregate_iqm`` (``scipy.stats.trim_mean(scores, 0.25, axis=None)``): the mean of the values
    left when a quarter of them (rounded down) is cut from each end, found by the same partition."""
    values = np.asarray(scores).ravel()
    cut = int(0.25 * values.size)
    middle = np.partition(values, (cut, values.size - cut - 1))[cut:values.size - cut]
    return np.mean(middle)


def verdict(x_name: str, y_name: str, improvement: Interval, runs: tuple[int, int]) -> str:
    """What the probability of improvement of X over Y lets one say: a win only where the interval excludes 0.5
    and each side has at least ``MIN_RUNS`` runs (with fewer, resampling the same few runs gives intervals too
    narrow to trust: three seeds that never overlap give [1.0, 1.0])."""
    if min(runs) < MIN_RUNS:
        return f"too few runs to rank ({runs[0]} and {runs[1]}; {MIN_RUNS} a side at least)"
    if improvement.above(0.5):
        return f"{x_name} beats {y_name}"
    if improvement.below(0.5):
        return f"{y_name} beats {x_name}"
    return "no winner: the interval includes 0.5"
