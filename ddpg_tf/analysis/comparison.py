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
    from rliable import metrics

    return _estimate(as_scores(scores), lambda x: np.array([metrics.aggregate_iqm(x)]), reps, seed)


def probability_of_improvement(
    scores_x: Sequence[float] | np.ndarray, scores_y: Sequence[float] | np.ndarray, reps: int = REPS, seed: int = 0
) -> Interval:
    """P(a run of X scores above a run of Y), averaged over tasks, with its 95 % interval (0.5: no difference)."""
    from rliable import metrics

    x, y = as_scores(scores_x), as_scores(scores_y)
    if x.shape[1] != y.shape[1]:
        raise ValueError(f"X and Y need the same tasks, got {x.shape[1]} and {y.shape[1]}")
    return _estimate((x, y), metrics.probability_of_improvement, reps, seed)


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
