"""rliable's statistics as the course uses them: IQM, bootstrap intervals, probability of improvement, verdicts."""

import numpy as np
import pytest

from ddpg_tf.analysis import comparison
from ddpg_tf.analysis.comparison import as_scores, iqm, probability_of_improvement, verdict

REPS = 300  # enough for the checks below, and quick


def test_iqm_is_the_mean_of_the_middle_half_and_ignores_an_outlier():
    scores = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 1000.0]
    interval = iqm(scores, reps=REPS)
    assert interval.estimate == pytest.approx(np.mean([2.0, 3.0, 4.0, 5.0]))  # the mean would be 127.6
    assert interval.low <= interval.estimate <= interval.high
    assert interval.high > 100  # but a resample that draws the outlier often moves it: the interval says so


def test_the_interval_narrows_with_more_runs():
    rng = np.random.default_rng(0)
    few, many = iqm(rng.normal(size=5), reps=REPS), iqm(rng.normal(size=80), reps=REPS)
    assert many.high - many.low < few.high - few.low
    assert 0.3 < many.high - many.low < 0.8  # about 4 standard errors of the IQM of 80 normal runs


def test_probability_of_improvement_counts_pairs():
    low, high = [1.0, 2.0, 3.0, 4.0, 5.0], [10.0, 11.0, 12.0, 13.0, 14.0]
    assert probability_of_improvement(high, low, reps=REPS).estimate == 1.0
    assert probability_of_improvement(low, high, reps=REPS).estimate == 0.0
    assert probability_of_improvement(low, low, reps=REPS).estimate == 0.5
    # one run of X above one of Y in 3 of the 4 pairs
    assert probability_of_improvement([2.0, 4.0], [1.0, 3.0], reps=REPS).estimate == pytest.approx(0.75)


def test_a_win_needs_an_interval_clear_of_a_half_and_enough_runs():
    rng = np.random.default_rng(1)
    a, b = rng.normal(0.0, 1.0, size=10), rng.normal(5.0, 1.0, size=10)
    assert verdict("B", "A", probability_of_improvement(b, a, reps=REPS), (10, 10)) == "B beats A"
    assert verdict("A", "B", probability_of_improvement(a, b, reps=REPS), (10, 10)) == "B beats A"
    same = rng.normal(0.0, 1.0, size=10)
    assert verdict("A", "C", probability_of_improvement(a, same, reps=REPS), (10, 10)).startswith("no winner")
    separated = probability_of_improvement([10.0, 11.0, 12.0], [1.0, 2.0, 3.0], reps=REPS)
    assert (separated.low, separated.high) == (1.0, 1.0)  # the bootstrap of three separated seeds: a point
    assert verdict("X", "Y", separated, (3, 3)).startswith("too few runs")


def test_bad_scores_are_refused():
    with pytest.raises(ValueError, match="finite"):
        as_scores([1.0, float("nan"), 2.0])
    with pytest.raises(ValueError, match="at least 2 runs"):
        as_scores([1.0])
    with pytest.raises(ValueError, match="same tasks"):
        probability_of_improvement(np.zeros((3, 2)), np.zeros((3, 1)), reps=REPS)


def test_the_same_scores_give_the_same_interval_whatever_numpys_global_state():
    scores = [147.3, 186.4, 104.5, 45.0, 229.4, 12.9, 301.7, 88.8, 160.2, 250.5]  # many distinct resamples
    first = iqm(scores)
    np.random.seed(12345)  # the caller's own use of numpy's global generator must not move it
    again = iqm(scores)
    assert (first.low, first.high) == (again.low, again.high)
    state = np.random.get_state()
    probability_of_improvement(scores, [s - 20 for s in scores])
    after = np.random.get_state()
    assert state[0] == after[0] and np.array_equal(state[1], after[1])  # and it is handed back untouched
    assert iqm(scores, seed=1) != iqm(scores)  # the seed argument still chooses the resamples


def test_the_statistics_are_rliables_own_bit_for_bit():
    """The bootstrap recomputes its statistic on every resample; the course's numpy versions must give the very
    numbers of rliable's (scipy's Mann-Whitney U and trim_mean), ties, equal columns, several tasks and sizes whose
    quarter does not divide included, and so the very intervals."""
    from rliable import metrics

    rng = np.random.default_rng(0)
    for _ in range(400):
        shape_x, shape_y = (rng.integers(2, 12), 3), (rng.integers(2, 12), 3)
        x, y = rng.integers(-3, 3, shape_x).astype(float), rng.integers(-3, 3, shape_y).astype(float)  # many ties
        if len(x) == len(y):
            x[:, 0] = y[:, 0]  # a task on which both sides scored alike
        if rng.random() < 0.5:
            x, y = rng.normal(0.0, 100.0, shape_x), rng.normal(20.0, 100.0, shape_y)
        assert comparison.improvement_probability(x, y) == metrics.probability_of_improvement(x, y)
        assert comparison.aggregate_iqm(x) == metrics.aggregate_iqm(x)
    same = np.array([[1.0], [2.0], [2.0]])
    assert comparison.improvement_probability(same, same) == metrics.probability_of_improvement(same, same) == 0.5
    scores = as_scores([147.3, 186.4, 104.5, 45.0, 229.4, 12.9, 301.7])
    others = as_scores([150.0, 120.2, 104.5, 90.1, 200.4])
    ours = comparison._estimate((scores, others), comparison.improvement_probability, REPS, 0)
    theirs = comparison._estimate((scores, others), metrics.probability_of_improvement, REPS, 0)
    assert ours == theirs == probability_of_improvement(scores, others, reps=REPS)
    theirs = comparison._estimate(scores, lambda x: np.array([metrics.aggregate_iqm(x)]), REPS, 0)
    assert iqm(scores, reps=REPS) == theirs
